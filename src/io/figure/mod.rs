//! A small SVG figure writer for report-grade plots: stacked panels of line and marker
//! series, bars, reference lines and labelled marks, written as plain SVG elements.
//!
//! Sizes are chosen for a 3.5 in (252 pt) report column: a figure is [`WIDTH`] px wide, so a
//! font of s px prints at s 252/[`WIDTH`] pt; the smallest font here (15 px) prints at 9.45 pt.
//! Every series carries its own colour, dash pattern and marker shape ([`style`]), legends go
//! in the corner of the plot that holds no data (else below it), labels are placed greedily
//! where their boxes meet no other label, marker or line, and tick labels are the shortest
//! decimal of the tick (no "-0", no trailing ".0").
//!
//! The SVG is structured so that a reader can check it: each series is a `<g class="series">`
//! with its `path.line` (dash in `stroke-dasharray`) and `path.marker` elements (the shape in
//! `d`, the position in `transform="translate(x,y)"`), the legend box is `rect.legend-box`.
//! Every coordinate drawn for data lies inside its plot area: lines are clipped here, not by
//! the renderer.

mod data;
mod geometry;
mod labels;
mod legend;
mod panel;
mod style;
mod text;
mod ticks;

pub(crate) use style::{color, style, Style};
pub(crate) use text::{text_width, wrap};
pub(crate) use ticks::format_tick;

// Crate-visible before the split, so kept at these paths.
#[expect(unused_imports, reason = "nothing outside the figure uses them yet")]
pub(crate) use {geometry::Rect, style::Marker};

use legend::{draw_legends, place_legends};
use panel::{stack_panels, ylabel_lines};
use text::text;
use ticks::{resolve_panel, Resolved};

/// Figure width [px].
pub(crate) const WIDTH: f64 = 400.0;
/// Tick labels [px]: 9.45 pt at 3.5 in.
pub(crate) const TICK_FONT: f64 = 15.0;
/// Axis labels and titles [px]: 10.1 pt at 3.5 in.
pub(crate) const LABEL_FONT: f64 = 16.0;
/// Legend, annotations and notes [px]: 9.45 pt at 3.5 in.
pub(crate) const TEXT_FONT: f64 = 15.0;
const FONT_FAMILY: &str = "DejaVu Sans, Verdana, Arial, sans-serif";
/// Default plot-area height [px].
pub(crate) const PLOT_HEIGHT: f64 = 230.0;

/// Where a series draws its markers.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Markers {
    /// At every point (computed points).
    All,
    /// About n markers spaced evenly along the drawn line (dense samples).
    Spaced(usize),
    /// At the points of these indices.
    At(Vec<usize>),
    /// None (a line only).
    None,
}

/// One legend entry: a polyline (non-finite points break it) with markers.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Draw the line (else markers only).
    pub line: bool,
    pub markers: Markers,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            line: true,
            markers: Markers::Spaced(7),
        }
    }
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            line: false,
            markers: Markers::All,
        }
    }
    pub fn markers(mut self, m: Markers) -> Self {
        self.markers = m;
        self
    }
}

/// A labelled point (an optimum, a mode's root). With a marker it is drawn as a filled star.
#[derive(Debug, Clone)]
pub(crate) struct Mark {
    pub at: (f64, f64),
    pub label: String,
    pub color: &'static str,
    pub star: bool,
}

/// A vertical reference line over the whole plot height, labelled.
#[derive(Debug, Clone)]
pub(crate) struct RefLine {
    pub x: f64,
    pub label: String,
    pub color: &'static str,
}

/// A histogram bar from x0 to x1, of height h.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bar {
    pub x0: f64,
    pub x1: f64,
    pub h: f64,
}

/// An axis: its label (with units) and how its range is found.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub label: String,
    /// Fixed range; otherwise the data's, padded by 4% each side.
    pub range: Option<(f64, f64)>,
    /// Values the range must include (0 for a ground line).
    pub include: Vec<f64>,
    /// Smallest span [axis units]: a constant series is drawn as the flat line it is, not
    /// stretched over rounding noise.
    pub min_span: f64,
    /// Range from the data within 1.5 times the 10-90 percentile span beyond those
    /// percentiles (with 8 points or more): singular outliers go off scale and are counted
    /// in a note, while a trend that only a fifth of the points follow stays in.
    pub robust: bool,
    /// Upper limit on the range (data beyond it off scale).
    pub max: Option<f64>,
    /// Values increasing downward (a vertical axis only).
    pub inverted: bool,
}

impl Axis {
    pub fn new(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            range: None,
            include: Vec::new(),
            min_span: 0.0,
            robust: false,
            max: None,
            inverted: false,
        }
    }
    pub fn include(mut self, v: f64) -> Self {
        self.include.push(v);
        self
    }
    pub fn min_span(mut self, s: f64) -> Self {
        self.min_span = s;
        self
    }
    pub fn robust(mut self) -> Self {
        self.robust = true;
        self
    }
    pub fn range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    pub fn max(mut self, m: f64) -> Self {
        self.max = Some(m);
        self
    }
    pub fn inverted(mut self) -> Self {
        self.inverted = true;
        self
    }
}

/// A rectangle in data coordinates drawn as a dashed outline (the zoom region of another panel).
#[derive(Debug, Clone)]
pub(crate) struct Outline {
    pub x: (f64, f64),
    pub y: (f64, f64),
}

/// One plot area with its axes and contents.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    pub title: Option<String>,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub bars: Vec<Bar>,
    pub marks: Vec<Mark>,
    pub lines: Vec<RefLine>,
    pub outlines: Vec<Outline>,
    /// Draw the x = 0 and y = 0 lines (complex plane, deviations).
    pub zero_lines: bool,
    pub legend: bool,
    /// Plot-area height [px].
    pub height: f64,
    /// Count the data outside the axes in the figure's note (not for a zoomed view).
    pub count_off_scale: bool,
}

impl Panel {
    pub fn new(x: Axis, y: Axis) -> Self {
        Panel {
            title: None,
            x,
            y,
            series: Vec::new(),
            bars: Vec::new(),
            marks: Vec::new(),
            lines: Vec::new(),
            outlines: Vec::new(),
            zero_lines: false,
            legend: true,
            height: PLOT_HEIGHT,
            count_off_scale: true,
        }
    }
}

/// A figure: a title, panels stacked top to bottom, and notes under them.
#[derive(Debug, Clone, Default)]
pub(crate) struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
    pub notes: Vec<String>,
}

impl Figure {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let w = WIDTH;
        let (left, plot_w, res) = self.resolve_panels();
        let mut body = String::new();
        let mut y = 8.0;
        let title_lines = wrap(&self.title, LABEL_FONT, w - 16.0);
        for l in &title_lines {
            y += 1.2 * LABEL_FONT;
            text(
                &mut body,
                "title",
                w / 2.0,
                y,
                LABEL_FONT,
                "middle",
                "black",
                l,
            );
        }
        y += 0.5 * LABEL_FONT;
        let top = y;
        let layout = |reserve: &[f64]| stack_panels(&self.panels, &res, top, left, plot_w, reserve);
        // Legends: in a free corner of their own panel, else of another panel of the
        // figure, else below their panel (which moves the panels under it down).
        let n = self.panels.len();
        let mut outs = layout(&vec![0.0; n]);
        let (places, reserve) = place_legends(&outs, plot_w);
        if reserve.iter().any(|&r| r > 0.0) {
            outs = layout(&reserve);
        }
        let mut off_scale = 0usize;
        for (p, o) in self.panels.iter().zip(&outs) {
            body += &o.svg;
            if p.count_off_scale {
                off_scale += o.off;
            }
        }
        draw_legends(&mut body, &outs, &places);
        let y = outs
            .last()
            .map(|o| o.bottom + reserve[n - 1])
            .unwrap_or(top);
        let y = self.draw_notes(&mut body, y, off_scale);
        let h = (y + 10.0).ceil();
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT_FAMILY}\">\n<rect class=\"background\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{body}</svg>\n"
        )
    }

    /// The left margin, the plot width and every panel's axes resolved for that width.
    fn resolve_panels(&self) -> (f64, f64, Vec<Resolved>) {
        let w = WIDTH;
        let margin_right = 14.0;
        // A first pass for the tick labels' width, which sets the left margin of every panel
        // (aligned axes); then the x ticks for the plot width that leaves.
        let pre: Vec<Resolved> = self
            .panels
            .iter()
            .map(|p| resolve_panel(p, w * 0.7))
            .collect();
        let ytick_w = pre
            .iter()
            .flat_map(|r| r.ylabels.iter())
            .map(|s| text_width(s, TICK_FONT))
            .fold(0.0, f64::max);
        // A y label longer than its panel is high goes on more lines, each moving the axes right.
        let ylines = self
            .panels
            .iter()
            .map(|p| ylabel_lines(p).len())
            .max()
            .unwrap_or(1)
            .max(1);
        let left = 8.0 + (1.25 + 1.2 * (ylines - 1) as f64) * LABEL_FONT + ytick_w + 7.0;
        // The right margin holds half the last x tick label when it sits at the edge.
        let mut margin_right = margin_right;
        let mut plot_w = w - left - margin_right;
        let mut res: Vec<Resolved> = Vec::new();
        for _ in 0..2 {
            res = self
                .panels
                .iter()
                .map(|p| resolve_panel(p, plot_w))
                .collect();
            let need = res
                .iter()
                .filter_map(|r| {
                    let last = *r.xt.0.last()?;
                    let at = (last - r.x.0) / (r.x.1 - r.x.0) * plot_w;
                    let half = 0.5 * text_width(&format_tick(last, r.xt.1), TICK_FONT);
                    Some(at + half + 4.0 - plot_w)
                })
                .fold(margin_right, f64::max);
            if need <= margin_right {
                break;
            }
            margin_right = need;
            plot_w = w - left - margin_right;
        }
        (left, plot_w, res)
    }

    /// The off-scale count and the notes under the panels from `y` down; returns the y of
    /// the last line [px].
    fn draw_notes(&self, body: &mut String, mut y: f64, off_scale: usize) -> f64 {
        let w = WIDTH;
        if off_scale > 0 {
            let note = format!(
                "{off_scale} point{} outside the axes not shown.",
                if off_scale == 1 { "" } else { "s" }
            );
            for l in wrap(&note, TEXT_FONT, w - 16.0) {
                y += 1.2 * TEXT_FONT;
                text(body, "note", 8.0, y, TEXT_FONT, "start", "#333333", &l);
            }
        }
        for n in &self.notes {
            for l in wrap(n, TEXT_FONT, w - 16.0) {
                y += 1.2 * TEXT_FONT;
                text(body, "note", 8.0, y, TEXT_FONT, "start", "#333333", &l);
            }
        }
        y
    }
}
