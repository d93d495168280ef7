//! One panel drawn: grid, data, labels, frame, ticks and axis labels, and the panels of a
//! figure stacked top to bottom.

use std::fmt::Write;

use super::data::{draw_bars, draw_marks, draw_outlines, draw_reflines, draw_series};
use super::geometry::{Map, Rect};
use super::labels::{label_marks, label_reflines};
use super::text::{esc, text, wrap};
use super::ticks::{format_tick, Resolved};
use super::{Panel, Series, LABEL_FONT, TEXT_FONT, TICK_FONT};

/// A panel drawn, with what the legend placement needs to know of it.
pub(super) struct PanelOut<'a> {
    pub(super) svg: String,
    /// Data positions and label boxes [px]: a legend covers none of them.
    pub(super) obstacles: Vec<(f64, f64)>,
    pub(super) placed: Vec<Rect>,
    pub(super) plot: Rect,
    /// Bottom of the axis label [px].
    pub(super) bottom: f64,
    /// Data points outside the axes.
    pub(super) off: usize,
    /// Legend entries of the panel (none when it has no legend).
    pub(super) entries: Vec<&'a Series>,
}

/// The panels drawn one under the other from `top`, each followed by its title and then
/// `reserve` [px] (room for a legend below it).
pub(super) fn stack_panels<'a>(
    panels: &'a [Panel],
    res: &[Resolved],
    top: f64,
    left: f64,
    plot_w: f64,
    reserve: &[f64],
) -> Vec<PanelOut<'a>> {
    let mut y = top;
    let mut outs = Vec::new();
    for (k, (p, r)) in panels.iter().zip(res).enumerate() {
        let mut head = String::new();
        if let Some(t) = &p.title {
            for l in wrap(t, TEXT_FONT, plot_w) {
                y += 1.2 * TEXT_FONT;
                text(
                    &mut head,
                    "panel-title",
                    left + plot_w / 2.0,
                    y,
                    TEXT_FONT,
                    "middle",
                    "black",
                    &l,
                );
            }
            y += 0.4 * TEXT_FONT;
        } else {
            y += 0.3 * TICK_FONT;
        }
        let map = Map {
            plot: Rect {
                x0: left,
                y0: y,
                x1: left + plot_w,
                y1: y + p.height,
            },
            x: r.x,
            y: r.y,
            y_down: p.y.inverted,
        };
        let mut out = draw_panel(p, r, &map);
        out.svg = head + &out.svg;
        y = out.bottom + reserve[k];
        outs.push(out);
    }
    outs
}

/// Draw one panel; returns its SVG, the y below it [px] and how many data points fell
/// outside its axes.
fn draw_panel<'a>(p: &'a Panel, r: &Resolved, map: &Map) -> PanelOut<'a> {
    let plot = map.plot;
    let mut s = String::from("<g class=\"panel\">\n");
    draw_grid(&mut s, p, r, map);
    // Obstacles for labels and the legend: every drawn data position.
    let mut obstacles: Vec<(f64, f64)> = Vec::new();
    draw_bars(&mut s, p, r, map, &mut obstacles);
    draw_outlines(&mut s, p, map);
    draw_reflines(&mut s, p, map);
    let (legend_entries, off) = draw_series(&mut s, p, map, &mut obstacles);
    let mark_at = draw_marks(&mut s, p, map, &mut obstacles);
    // Labels of marks and reference lines, greedily; drawn last, over the frame.
    let mut placed: Vec<Rect> = Vec::new();
    let mut labels = String::new();
    label_marks(&mut labels, p, &mark_at, &plot, &mut placed, &obstacles);
    label_reflines(&mut labels, p, map, &mut placed, &obstacles);
    let ty = draw_frame_and_ticks(&mut s, r, map);
    let ly = draw_axis_labels(&mut s, p, &plot, ty);
    s += &labels;
    s += "</g>\n";
    PanelOut {
        svg: s,
        obstacles,
        placed,
        plot,
        bottom: ly + 0.35 * LABEL_FONT + 4.0,
        off,
        entries: if p.legend { legend_entries } else { Vec::new() },
    }
}

/// The grid lines at the ticks and, when asked, the x = 0 and y = 0 lines.
fn draw_grid(s: &mut String, p: &Panel, r: &Resolved, map: &Map) {
    let plot = map.plot;
    *s += "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
    for &v in &r.xt.0 {
        let x = map.px((v, r.y.0)).0;
        vertical(s, x, &plot);
    }
    for &v in &r.yt.0 {
        let y = map.px((r.x.0, v)).1;
        horizontal(s, y, &plot);
    }
    *s += "</g>\n";
    if p.zero_lines {
        *s += "<g class=\"zero\" stroke=\"#9a9a9a\" stroke-width=\"1\">\n";
        if r.x.0 < 0.0 && r.x.1 > 0.0 {
            let x = map.px((0.0, 0.0)).0;
            vertical(s, x, &plot);
        }
        if r.y.0 < 0.0 && r.y.1 > 0.0 {
            let y = map.px((0.0, 0.0)).1;
            horizontal(s, y, &plot);
        }
        *s += "</g>\n";
    }
}

/// A line at x over the plot's height (styled by its group).
fn vertical(s: &mut String, x: f64, plot: &Rect) {
    let _ = writeln!(
        s,
        "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\"/>",
        plot.y0, plot.y1
    );
}

/// A line at y over the plot's width (styled by its group).
fn horizontal(s: &mut String, y: f64, plot: &Rect) {
    let _ = writeln!(
        s,
        "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/>",
        plot.x0, plot.x1
    );
}

/// The frame, the tick marks and the tick labels; returns the baseline of the x tick
/// labels [px].
fn draw_frame_and_ticks(s: &mut String, r: &Resolved, map: &Map) -> f64 {
    let plot = map.plot;
    plot.svg(
        s,
        "frame",
        "fill=\"none\" stroke=\"black\" stroke-width=\"1\"",
    );
    *s += "<g class=\"ticks\" stroke=\"black\" stroke-width=\"1\">\n";
    for &v in &r.xt.0 {
        let x = map.px((v, 0.0)).0;
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\"/>",
            plot.y1,
            plot.y1 + 5.0
        );
    }
    for &v in &r.yt.0 {
        let y = map.px((0.0, v)).1;
        let _ = writeln!(
            s,
            "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/>",
            plot.x0 - 5.0,
            plot.x0
        );
    }
    *s += "</g>\n";
    let ty = plot.y1 + 7.0 + TICK_FONT;
    for &v in &r.xt.0 {
        let x = map.px((v, 0.0)).0;
        text(
            s,
            "tick x",
            x,
            ty,
            TICK_FONT,
            "middle",
            "black",
            &format_tick(v, r.xt.1),
        );
    }
    for (&v, l) in r.yt.0.iter().zip(&r.ylabels) {
        let y = map.px((0.0, v)).1;
        text(
            s,
            "tick y",
            plot.x0 - 7.0,
            y + 0.35 * TICK_FONT,
            TICK_FONT,
            "end",
            "black",
            l,
        );
    }
    ty
}

/// The x axis label under the tick labels at `ty` and the rotated y label (on several
/// lines when long); returns the baseline of the x label [px].
fn draw_axis_labels(s: &mut String, p: &Panel, plot: &Rect, ty: f64) -> f64 {
    let ly = ty + 6.0 + LABEL_FONT;
    text(
        s,
        "axis-label x",
        (plot.x0 + plot.x1) / 2.0,
        ly,
        LABEL_FONT,
        "middle",
        "black",
        &p.x.label,
    );
    let lx = 8.0 + 0.9 * LABEL_FONT;
    let cy = (plot.y0 + plot.y1) / 2.0;
    let lines = ylabel_lines(p);
    let spans: String = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            format!(
                "<tspan x=\"0\" y=\"{:.1}\">{}{}</tspan>",
                i as f64 * 1.2 * LABEL_FONT,
                esc(l),
                if i + 1 < lines.len() { " " } else { "" }
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "<text class=\"axis-label y\" transform=\"translate({lx:.1},{cy:.1}) rotate(-90)\" x=\"0\" y=\"0\" font-size=\"{LABEL_FONT}\" text-anchor=\"middle\" fill=\"black\">{spans}</text>"
    );
    ly
}

/// The y-axis label in lines no longer than the panel is high.
pub(super) fn ylabel_lines(p: &Panel) -> Vec<String> {
    wrap(&p.y.label, LABEL_FONT, p.height + 16.0)
}
