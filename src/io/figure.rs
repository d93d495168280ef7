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

use std::fmt::Write;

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

/// Advance widths of DejaVu Sans (the widest of the common sans-serif faces) for ASCII 32 to
/// 126, in its units of 1/2048 em, read from its hmtx table: text measured with them is
/// never narrower than drawn.
const ADVANCE: [u16; 95] = [
    651, 821, 942, 1716, 1303, 1946, 1597, 563, 799, 799, 1024, 1716, 651, 739, 651, 690, 1303,
    1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 1303, 690, 690, 1716, 1716, 1716, 1087, 2048,
    1401, 1405, 1430, 1577, 1294, 1178, 1587, 1540, 604, 604, 1343, 1141, 1767, 1532, 1612, 1235,
    1612, 1423, 1300, 1251, 1499, 1401, 2025, 1403, 1251, 1403, 799, 690, 799, 1716, 1024, 1024,
    1255, 1300, 1126, 1300, 1260, 721, 1300, 1298, 569, 569, 1186, 569, 1995, 1298, 1253, 1300,
    1300, 842, 1067, 803, 1298, 1212, 1675, 1212, 1212, 1075, 1303, 690, 1303, 1716,
];

/// Width of `s` drawn at `size` px [px]: DejaVu Sans advances; the minus and multiplication
/// signs 1716/2048 em, Greek letters 1351, the degree sign 1024, anything else 1640 (0.8 em).
pub(crate) fn text_width(s: &str, size: f64) -> f64 {
    s.chars()
        .map(|c| match c as u32 {
            32..=126 => ADVANCE[c as usize - 32],
            0x2212 | 0xD7 => 1716,
            0x391..=0x3C9 => 1351,
            0xB0 | 0x2013 => 1024,
            _ => 1640,
        } as f64)
        .sum::<f64>()
        * size
        / 2048.0
}

/// Okabe-Ito colours (distinguishable with the common colour-vision deficiencies), black and
/// a wine red in place of the yellow, which does not show on white.
const COLORS: [&str; 8] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#882255",
];
/// Dash patterns [px], solid first.
const DASHES: [&str; 8] = [
    "",
    "7 4",
    "2 3",
    "10 3 2 3",
    "4 2",
    "12 3 3 3 3 3",
    "1 2",
    "6 2 1 2 1 2",
];

/// Marker shapes of the series; the star is kept for marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Marker {
    Circle,
    Square,
    TriangleUp,
    Diamond,
    TriangleDown,
    Cross,
    Plus,
    Pentagon,
    Star,
}

const MARKERS: [Marker; 8] = [
    Marker::Circle,
    Marker::Square,
    Marker::TriangleUp,
    Marker::Diamond,
    Marker::TriangleDown,
    Marker::Cross,
    Marker::Plus,
    Marker::Pentagon,
];

/// Marker radius [px].
const MARKER_R: f64 = 4.5;

impl Marker {
    /// Path of the shape centred on the origin, of radius `r` [px].
    fn path(self, r: f64) -> String {
        let polygon = |n: usize, r_out: f64, r_in: f64, turn: f64| {
            let mut d = String::new();
            let k = if r_in > 0.0 { 2 * n } else { n };
            for i in 0..k {
                let rr = if r_in > 0.0 && i % 2 == 1 {
                    r_in
                } else {
                    r_out
                };
                let a = turn + std::f64::consts::TAU * i as f64 / k as f64;
                let _ = write!(
                    d,
                    "{}{:.2},{:.2}",
                    if i == 0 { "M" } else { "L" },
                    rr * a.sin(),
                    -rr * a.cos()
                );
            }
            d + "Z"
        };
        match self {
            Marker::Circle => format!(
                "M{r:.2},0A{r:.2},{r:.2} 0 1,1 {:.2},0A{r:.2},{r:.2} 0 1,1 {r:.2},0Z",
                -r
            ),
            Marker::Square => {
                let s = 0.85 * r;
                format!("M{:.2},{:.2}H{s:.2}V{s:.2}H{:.2}Z", -s, -s, -s)
            }
            Marker::TriangleUp => polygon(3, 1.25 * r, 0.0, 0.0),
            Marker::TriangleDown => polygon(3, 1.25 * r, 0.0, std::f64::consts::PI),
            Marker::Diamond => polygon(4, 1.25 * r, 0.0, 0.0),
            Marker::Pentagon => polygon(5, 1.1 * r, 0.0, 0.0),
            Marker::Star => polygon(5, 1.45 * r, 0.6 * r, 0.0),
            Marker::Cross => {
                let s = 0.9 * r;
                format!(
                    "M{:.2},{:.2}L{s:.2},{s:.2}M{:.2},{s:.2}L{s:.2},{:.2}",
                    -s, -s, -s, -s
                )
            }
            Marker::Plus => {
                let s = 1.15 * r;
                format!("M{:.2},0H{s:.2}M0,{:.2}V{s:.2}", -s, -s)
            }
        }
    }

    /// Stroke-only shapes (no fill).
    fn open(self) -> bool {
        matches!(self, Marker::Cross | Marker::Plus)
    }
}

/// Colour, dash and marker of one series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Style {
    pub color: &'static str,
    /// SVG dash array, empty for solid.
    pub dash: &'static str,
    pub marker: Marker,
}

/// The k-th series style: colour, dash and marker all change together, so series stay
/// apart in black and white (eight styles, then they repeat).
pub(crate) fn style(k: usize) -> Style {
    Style {
        color: COLORS[k % COLORS.len()],
        dash: DASHES[k % DASHES.len()],
        marker: MARKERS[k % MARKERS.len()],
    }
}

/// Colour of the k-th style.
pub(crate) fn color(k: usize) -> &'static str {
    COLORS[k % COLORS.len()]
}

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

/// `s` with the XML special characters escaped.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A tick label: `v` to the decimals of the step, trailing zeros dropped, zero unsigned,
/// negative numbers with a minus sign (U+2212).
pub(crate) fn format_tick(v: f64, step: f64) -> String {
    let decimals = (-(step.abs().log10() - 1e-9).floor()).max(0.0) as usize;
    let mut s = format!("{:.*}", decimals.min(12), v);
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s.trim_start_matches('-').chars().all(|c| c == '0') {
        return "0".into();
    }
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// Step 1, 2 or 5 x 10^k giving at most `n` intervals over `span`.
fn nice_step(span: f64, n: usize) -> f64 {
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * mag >= raw * (1.0 - 1e-9) {
            return m * mag;
        }
    }
    10.0 * mag
}

fn tick_values(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    (k0..=k1).map(|k| k as f64 * step).collect()
}

/// The axis range: fixed, or the data's (robust if asked) with the included values, at
/// least `min_span` wide, padded 4% each side.
fn resolve(axis: &Axis, values: &[f64]) -> (f64, f64) {
    if let Some(r) = axis.range {
        return r;
    }
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if let Some(m) = axis.max {
        v.retain(|&x| x <= m);
    }
    if axis.robust && v.len() >= 8 {
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        let q = |f: f64| s[((s.len() - 1) as f64 * f).round() as usize];
        let (p10, p90) = (q(0.1), q(0.9));
        let span = (p90 - p10).max(1e-9 * p10.abs().max(p90.abs()));
        v.retain(|&x| x >= p10 - 1.5 * span && x <= p90 + 1.5 * span);
    }
    v.extend(axis.include.iter().copied());
    let (mut lo, mut hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let min_span = axis.min_span.max(1e-9 * lo.abs().max(hi.abs()).max(1e-12));
    if hi - lo < min_span {
        let c = 0.5 * (lo + hi);
        let half = if axis.min_span > 0.0 {
            0.5 * axis.min_span
        } else {
            0.5 * c.abs().max(1.0)
        };
        lo = c - half;
        hi = c + half;
    }
    let pad = 0.04 * (hi - lo);
    let (mut lo, mut hi) = (lo - pad, hi + pad);
    if let Some(m) = axis.max {
        hi = hi.min(m);
        lo = lo.min(hi - min_span);
    }
    (lo, hi)
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    fn inflate(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
    fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }
}

/// Data-to-pixel map of a panel.
#[derive(Debug, Clone, Copy)]
struct Map {
    plot: Rect,
    x: (f64, f64),
    y: (f64, f64),
    y_down: bool,
}

impl Map {
    fn px(&self, p: (f64, f64)) -> (f64, f64) {
        let fy = (p.1 - self.y.0) / (self.y.1 - self.y.0) * (self.plot.y1 - self.plot.y0);
        (
            self.plot.x0 + (p.0 - self.x.0) / (self.x.1 - self.x.0) * (self.plot.x1 - self.plot.x0),
            if self.y_down {
                self.plot.y0 + fy
            } else {
                self.plot.y1 - fy
            },
        )
    }
}

/// The visible part of segment a-b inside r (Liang-Barsky), if any.
fn clip(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Pixel polylines of a series: clipped to the plot, vertices closer than 0.5 px to the
/// last one kept dropped (invisible), non-finite points breaking the line.
fn polylines(map: &Map, pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut pending: Option<(f64, f64)> = None;
    let flush = |cur: &mut Vec<(f64, f64)>,
                 pending: &mut Option<(f64, f64)>,
                 out: &mut Vec<Vec<(f64, f64)>>| {
        if let Some(p) = pending.take() {
            cur.push(p);
        }
        if cur.len() >= 2 {
            out.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    // Whether the last segment ended inside the plot, so the next one continues its line.
    let mut open = false;
    let mut prev: Option<(f64, f64)> = None;
    for &p in pts {
        if !(p.0.is_finite() && p.1.is_finite()) {
            flush(&mut cur, &mut pending, &mut out);
            open = false;
            prev = None;
            continue;
        }
        let b = map.px(p);
        if let Some(a) = prev {
            match clip(a, b, &map.plot) {
                None => {
                    flush(&mut cur, &mut pending, &mut out);
                    open = false;
                }
                Some((c0, c1)) => {
                    if !open || c0 != a {
                        flush(&mut cur, &mut pending, &mut out);
                        cur.push(c0);
                    }
                    let exiting = c1 != b;
                    let last = *cur.last().expect("started");
                    if exiting || (last.0 - c1.0).hypot(last.1 - c1.1) >= 0.5 {
                        cur.push(c1);
                        pending = None;
                    } else {
                        pending = Some(c1);
                    }
                    open = !exiting;
                    if exiting {
                        flush(&mut cur, &mut pending, &mut out);
                    }
                }
            }
        }
        prev = Some(b);
    }
    flush(&mut cur, &mut pending, &mut out);
    out
}

/// Points every `spacing` px along the polylines (obstacles for legends and labels).
fn sample_lines(lines: &[Vec<(f64, f64)>], spacing: f64, out: &mut Vec<(f64, f64)>) {
    for l in lines {
        for w in l.windows(2) {
            let len = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            let n = (len / spacing).ceil().max(1.0) as usize;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                out.push((
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                ));
            }
        }
    }
}

/// Positions of about `n` markers spaced evenly by arc length, shifted by `phase` of a
/// spacing so that series sharing a path do not put markers on the same spot.
fn spaced(lines: &[Vec<(f64, f64)>], n: usize, phase: f64) -> Vec<(f64, f64)> {
    let total: f64 = lines
        .iter()
        .flat_map(|l| l.windows(2))
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum();
    if total <= 0.0 || n == 0 {
        return lines.iter().filter_map(|l| l.first().copied()).collect();
    }
    let gap = total / n as f64;
    let mut out = Vec::new();
    let mut next = gap * (0.5 + phase);
    let mut run = 0.0;
    for l in lines {
        for w in l.windows(2) {
            let len = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
            while next <= run + len && len > 0.0 {
                let t = (next - run) / len;
                out.push((
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                ));
                next += gap;
            }
            run += len;
        }
    }
    out
}

fn path_d(l: &[(f64, f64)]) -> String {
    let mut d = String::new();
    for (i, p) in l.iter().enumerate() {
        let _ = write!(d, "{}{:.1},{:.1}", if i == 0 { "M" } else { "L" }, p.0, p.1);
    }
    d
}

/// `<text>` with the content on its own line (whitespace outside the content is dropped by
/// SVG rendering).
// Position, size, anchor, colour and content: one SVG element's attributes.
#[allow(clippy::too_many_arguments)]
fn text(
    out: &mut String,
    class: &str,
    x: f64,
    y: f64,
    size: f64,
    anchor: &str,
    fill: &str,
    s: &str,
) {
    let _ = write!(
        out,
        "<text class=\"{class}\" x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"{size}\" text-anchor=\"{anchor}\" fill=\"{fill}\">\n{}\n</text>\n",
        esc(s)
    );
}

/// Words of `s` in lines no wider than `width` at `size`.
pub(crate) fn wrap(s: &str, size: f64, width: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for w in s.split_whitespace() {
        let cand = if cur.is_empty() {
            w.to_string()
        } else {
            format!("{cur} {w}")
        };
        if text_width(&cand, size) > width && !cur.is_empty() {
            lines.push(std::mem::replace(&mut cur, w.to_string()));
        } else {
            cur = cand;
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// Greedy placement of a label of width w near one of the anchors: the first candidate box
/// inside `bounds` that meets no placed box and no obstacle point, else the one meeting the
/// fewest. Candidates: right, left, above and below each anchor and the diagonals, at two
/// distances; then every position of an 8 px grid within 120 px of the middle anchor,
/// nearest first. Returns the box, its anchor and whether it needs a leader line.
fn place(
    anchors: &[(f64, f64)],
    w: f64,
    size: f64,
    bounds: &Rect,
    placed: &[Rect],
    obstacles: &[(f64, f64)],
) -> (Rect, (f64, f64), bool) {
    let h = 1.05 * size;
    let mut cands: Vec<(Rect, (f64, f64), bool)> = Vec::new();
    for ring in 1..=2 {
        let g = 3.0 + MARKER_R + (ring - 1) as f64 * 0.9 * size;
        let offsets = [
            (g, -0.5 * h),
            (-g - w, -0.5 * h),
            (-0.5 * w, -g - h),
            (-0.5 * w, g),
            (0.7 * g, -0.7 * g - h),
            (-0.7 * g - w, -0.7 * g - h),
            (0.7 * g, 0.7 * g),
            (-0.7 * g - w, 0.7 * g),
        ];
        for &a in anchors {
            for (dx, dy) in offsets {
                let r = Rect {
                    x0: a.0 + dx,
                    y0: a.1 + dy,
                    x1: a.0 + dx + w,
                    y1: a.1 + dy + h,
                };
                cands.push((r, a, ring > 1));
            }
        }
    }
    let a = anchors[anchors.len() / 2];
    let mut grid = Vec::new();
    let reach = 120.0;
    // Box corners from reach + w left of the anchor to reach right of it, and likewise
    // vertically: every box whose nearest point is within reach.
    let (nx, ny) = (
        ((2.0 * reach + w) / 8.0) as i32,
        ((2.0 * reach + h) / 8.0) as i32,
    );
    for i in 0..=nx {
        for j in 0..=ny {
            let (x0, y0) = (
                a.0 - reach - w + i as f64 * 8.0,
                a.1 - reach - h + j as f64 * 8.0,
            );
            let r = Rect {
                x0,
                y0,
                x1: x0 + w,
                y1: y0 + h,
            };
            let dx = (a.0 - a.0.clamp(r.x0, r.x1)).abs();
            let dy = (a.1 - a.1.clamp(r.y0, r.y1)).abs();
            let d = dx.hypot(dy);
            if d > 2.0 && d <= reach {
                grid.push((d, r));
            }
        }
    }
    grid.sort_by(|p, q| p.0.total_cmp(&q.0));
    cands.extend(grid.into_iter().map(|(_, r)| (r, a, true)));
    let near: Vec<(f64, f64)> = obstacles
        .iter()
        .copied()
        .filter(|q| {
            anchors.iter().any(|a| {
                (q.0 - a.0).abs() <= reach + w + 4.0 && (q.1 - a.1).abs() <= reach + h + 4.0
            })
        })
        .collect();
    let mut best: Option<(usize, Rect, (f64, f64), bool)> = None;
    for (r, a, far) in cands {
        if !r.inside(bounds) {
            continue;
        }
        let grown = r.inflate(1.5);
        let hits = placed.iter().filter(|p| p.overlaps(&grown)).count() * 100
            + near.iter().filter(|&&p| grown.contains(p)).count();
        if hits == 0 {
            return (r, a, far);
        }
        if best.as_ref().is_none_or(|b| hits < b.0) {
            best = Some((hits, r, a, far));
        }
    }
    match best {
        Some((_, r, a, far)) => (r, a, far),
        None => {
            let a = anchors[0];
            (
                Rect {
                    x0: a.0 + 6.0,
                    y0: a.1 - h,
                    x1: a.0 + 6.0 + w,
                    y1: a.1,
                },
                a,
                false,
            )
        }
    }
}

fn marker_el(out: &mut String, m: Marker, p: (f64, f64), r: f64) {
    let _ = writeln!(
        out,
        "<path class=\"marker\" transform=\"translate({:.1},{:.1})\" d=\"{}\"/>",
        p.0,
        p.1,
        m.path(r)
    );
}

fn marker_group_open(out: &mut String, s: &Style) {
    let fill = if s.marker.open() { "none" } else { "white" };
    let _ = writeln!(
        out,
        "<g class=\"markers\" fill=\"{fill}\" stroke=\"{}\" stroke-width=\"1.6\">",
        s.color
    );
}

fn dash_attr(dash: &str) -> String {
    if dash.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{dash}\"")
    }
}

/// Everything a panel needs laid out before drawing.
struct Resolved {
    x: (f64, f64),
    y: (f64, f64),
    xt: (Vec<f64>, f64),
    yt: (Vec<f64>, f64),
    ylabels: Vec<String>,
}

/// (x, y) of everything drawn; NaN where a coordinate does not apply.
fn panel_values(p: &Panel) -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for s in &p.series {
        v.extend(s.points.iter().copied());
    }
    for b in &p.bars {
        v.extend([(b.x0, 0.0), (b.x1, b.h)]);
    }
    v.extend(p.marks.iter().map(|m| m.at));
    v.extend(p.lines.iter().map(|l| (l.x, f64::NAN)));
    for o in &p.outlines {
        v.extend([(o.x.0, o.y.0), (o.x.1, o.y.1)]);
    }
    v
}

fn resolve_panel(p: &Panel, plot_width: f64) -> Resolved {
    let v = panel_values(p);
    let xs: Vec<f64> = v.iter().map(|q| q.0).collect();
    // The x range from the x data; y from the points whose x is shown.
    let x = resolve(&p.x, &xs);
    let shown: Vec<f64> = v
        .iter()
        .filter(|q| !q.0.is_finite() || (q.0 >= x.0 && q.0 <= x.1))
        .map(|q| q.1)
        .collect();
    let y = resolve(&p.y, &shown);
    let ny = ((p.height / (2.4 * TICK_FONT)).floor() as usize).clamp(2, 8);
    let ystep = nice_step(y.1 - y.0, ny);
    let yt = tick_values(y.0, y.1, ystep);
    let ylabels = yt.iter().map(|&v| format_tick(v, ystep)).collect();
    // Fewer x ticks until their labels fit with a gap of 0.8 em.
    let mut xt = (Vec::new(), 1.0);
    for n in (2..=8).rev() {
        let step = nice_step(x.1 - x.0, n);
        let t = tick_values(x.0, x.1, step);
        let wmax = t
            .iter()
            .map(|&v| text_width(&format_tick(v, step), TICK_FONT))
            .fold(0.0, f64::max);
        xt = (t, step);
        if step / (x.1 - x.0) * plot_width >= wmax + 0.8 * TICK_FONT {
            break;
        }
    }
    Resolved {
        x,
        y,
        xt,
        yt: (yt, ystep),
        ylabels,
    }
}

impl Figure {
    /// The SVG document.
    pub fn to_svg(&self) -> String {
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
        let layout = |reserve: &[f64]| -> Vec<PanelOut> {
            let mut y = top;
            let mut outs = Vec::new();
            for (k, (p, r)) in self.panels.iter().zip(&res).enumerate() {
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
        };
        // Legends: in a free corner of their own panel, else of another panel of the
        // figure, else below their panel (which moves the panels under it down).
        let n = self.panels.len();
        let extra = 6.0 + LEGEND_SAMPLE + 6.0 + 8.0;
        let mut outs = layout(&vec![0.0; n]);
        enum Place {
            Inside(usize, f64, f64, f64),
            Below,
        }
        let mut places: Vec<Option<Place>> = (0..n).map(|_| None).collect();
        let mut taken: Vec<Vec<Rect>> = vec![Vec::new(); n];
        let mut reserve = vec![0.0; n];
        for i in 0..n {
            if outs[i].entries.is_empty() {
                continue;
            }
            // Wider boxes first; narrower ones wrap the entries onto more lines.
            let widths = [
                plot_w - 10.0 - extra,
                0.6 * plot_w - extra,
                0.42 * plot_w - extra,
            ];
            let order = std::iter::once(i).chain(i + 1..n).chain(0..i);
            let mut found = None;
            'search: for j in order {
                let o = &outs[j];
                for (w, tw) in widths.into_iter().enumerate() {
                    let (bw, bh, items) = legend_layout(&outs[i].entries, tw, false);
                    // A short entry (16 characters or fewer) is never broken: below the
                    // plot reads better than a stack of single words.
                    let broken = items
                        .iter()
                        .any(|it| it.lines.len() > 1 && it.series.label.chars().count() <= 16);
                    if w > 0 && broken {
                        continue;
                    }
                    for b in legend_candidates(&o.plot, bw, bh) {
                        let grown = b.inflate(2.0);
                        if b.inside(&o.plot)
                            && !o.obstacles.iter().any(|&q| grown.contains(q))
                            && !o.placed.iter().chain(&taken[j]).any(|l| l.overlaps(&b))
                        {
                            taken[j].push(b);
                            found = Some(Place::Inside(j, tw, b.x0 - o.plot.x0, b.y0 - o.plot.y0));
                            break 'search;
                        }
                    }
                }
            }
            places[i] = Some(found.unwrap_or_else(|| {
                let (_, h, _) = legend_layout(&outs[i].entries, WIDTH - 16.0 - extra - 14.0, true);
                reserve[i] = h + 6.0;
                Place::Below
            }));
        }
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
        for (i, place) in places.iter().enumerate() {
            let entries = &outs[i].entries;
            match place {
                Some(Place::Inside(j, tw, dx, dy)) => {
                    let (bw, bh, items) = legend_layout(entries, *tw, false);
                    let (x0, y0) = (outs[*j].plot.x0 + dx, outs[*j].plot.y0 + dy);
                    let b = Rect {
                        x0,
                        y0,
                        x1: x0 + bw,
                        y1: y0 + bh,
                    };
                    draw_legend(&mut body, &b, &items);
                }
                Some(Place::Below) => {
                    let (bw, bh, items) = legend_layout(entries, WIDTH - 16.0 - extra - 14.0, true);
                    let x0 = ((WIDTH - bw) / 2.0).max(8.0);
                    let y0 = outs[i].bottom + 6.0;
                    let b = Rect {
                        x0,
                        y0,
                        x1: x0 + bw,
                        y1: y0 + bh,
                    };
                    draw_legend(&mut body, &b, &items);
                }
                None => {}
            }
        }
        let mut y = outs
            .last()
            .map(|o| o.bottom + reserve[n - 1])
            .unwrap_or(top);
        if off_scale > 0 {
            let note = format!(
                "{off_scale} point{} outside the axes not shown.",
                if off_scale == 1 { "" } else { "s" }
            );
            for l in wrap(&note, TEXT_FONT, w - 16.0) {
                y += 1.2 * TEXT_FONT;
                text(&mut body, "note", 8.0, y, TEXT_FONT, "start", "#333333", &l);
            }
        }
        for n in &self.notes {
            for l in wrap(n, TEXT_FONT, w - 16.0) {
                y += 1.2 * TEXT_FONT;
                text(&mut body, "note", 8.0, y, TEXT_FONT, "start", "#333333", &l);
            }
        }
        let h = (y + 10.0).ceil();
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT_FAMILY}\">\n<rect class=\"background\" x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{body}</svg>\n"
        )
    }
}

/// Draw one panel; returns its SVG, the y below it [px] and how many data points fell
/// outside its axes.
fn draw_panel<'a>(p: &'a Panel, r: &Resolved, map: &Map) -> PanelOut<'a> {
    let plot = map.plot;
    let mut s = String::from("<g class=\"panel\">\n");
    // Grid.
    s += "<g class=\"grid\" stroke=\"#e3e3e3\" stroke-width=\"1\">\n";
    for &v in &r.xt.0 {
        let x = map.px((v, r.y.0)).0;
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\"/>",
            plot.y0, plot.y1
        );
    }
    for &v in &r.yt.0 {
        let y = map.px((r.x.0, v)).1;
        let _ = writeln!(
            s,
            "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/>",
            plot.x0, plot.x1
        );
    }
    s += "</g>\n";
    if p.zero_lines {
        s += "<g class=\"zero\" stroke=\"#9a9a9a\" stroke-width=\"1\">\n";
        if r.x.0 < 0.0 && r.x.1 > 0.0 {
            let x = map.px((0.0, 0.0)).0;
            let _ = writeln!(
                s,
                "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\"/>",
                plot.y0, plot.y1
            );
        }
        if r.y.0 < 0.0 && r.y.1 > 0.0 {
            let y = map.px((0.0, 0.0)).1;
            let _ = writeln!(
                s,
                "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\"/>",
                plot.x0, plot.x1
            );
        }
        s += "</g>\n";
    }
    // Obstacles for labels and the legend: every drawn data position.
    let mut obstacles: Vec<(f64, f64)> = Vec::new();
    let mut off = 0usize;
    let inside = |q: (f64, f64)| plot.contains(q);
    // Bars.
    if !p.bars.is_empty() {
        let st = style(0);
        let _ = writeln!(
            s,
            "<g class=\"bars\" fill=\"{}\" fill-opacity=\"0.35\" stroke=\"{}\" stroke-width=\"1\">",
            st.color, st.color
        );
        for b in &p.bars {
            let a = map.px((b.x0, b.h.min(r.y.1)));
            let c = map.px((b.x1, r.y.0.max(0.0)));
            let (x0, x1) = (a.0.max(plot.x0), c.0.min(plot.x1));
            let (y0, y1) = (a.1.max(plot.y0), c.1.min(plot.y1));
            if x1 > x0 && y1 > y0 {
                let _ = writeln!(
                    s,
                    "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{:.1}\"/>",
                    x1 - x0,
                    y1 - y0
                );
                // The whole bar is data: labels and legends keep off it.
                let mut k = x0;
                while k <= x1 {
                    let mut j = y0;
                    while j <= y1 {
                        obstacles.push((k, j));
                        j += 4.0;
                    }
                    k += 4.0;
                }
            }
        }
        s += "</g>\n";
    }
    // Zoom outlines.
    for o in &p.outlines {
        let a = map.px((o.x.0, o.y.1));
        let c = map.px((o.x.1, o.y.0));
        let _ = writeln!(
            s,
            "<rect class=\"outline\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#555555\" stroke-width=\"1\" stroke-dasharray=\"3 2\"/>",
            a.0.max(plot.x0),
            a.1.max(plot.y0),
            (c.0.min(plot.x1) - a.0.max(plot.x0)).max(1.0),
            (c.1.min(plot.y1) - a.1.max(plot.y0)).max(1.0)
        );
    }
    // Reference lines.
    for l in &p.lines {
        let x = map.px((l.x, 0.0)).0;
        if x >= plot.x0 && x <= plot.x1 {
            let _ = writeln!(
                s,
                "<line class=\"refline\" x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"1.2\" stroke-dasharray=\"1 3\"/>",
                plot.y0, plot.y1, l.color
            );
        }
    }
    // Series.
    let n_series = p.series.len().max(1);
    let mut legend_entries: Vec<&'a Series> = Vec::new();
    for (k, se) in p.series.iter().enumerate() {
        let lines = polylines(map, &se.points);
        let _ = writeln!(s, "<g class=\"series\" data-label=\"{}\">", esc(&se.label));
        if se.line {
            for l in &lines {
                let _ = writeln!(
                    s,
                    "<path class=\"line\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" stroke-linejoin=\"round\"{}/>",
                    path_d(l),
                    se.style.color,
                    dash_attr(se.style.dash)
                );
            }
            sample_lines(&lines, 4.0, &mut obstacles);
        }
        let finite: Vec<(f64, f64)> = se
            .points
            .iter()
            .copied()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .collect();
        off += finite.iter().filter(|&&q| !inside(map.px(q))).count();
        let at: Vec<(f64, f64)> = match &se.markers {
            Markers::All => finite
                .iter()
                .map(|&q| map.px(q))
                .filter(|&q| inside(q))
                .collect(),
            Markers::At(idx) => idx
                .iter()
                .filter_map(|&i| se.points.get(i).copied())
                .filter(|q| q.0.is_finite() && q.1.is_finite())
                .map(|q| map.px(q))
                .filter(|&q| inside(q))
                .collect(),
            Markers::Spaced(n) => spaced(&lines, *n, k as f64 / n_series as f64),
            Markers::None => Vec::new(),
        };
        marker_group_open(&mut s, &se.style);
        for &q in &at {
            marker_el(&mut s, se.style.marker, q, MARKER_R);
            for d in [
                (-MARKER_R, 0.0),
                (MARKER_R, 0.0),
                (0.0, -MARKER_R),
                (0.0, MARKER_R),
                (0.0, 0.0),
            ] {
                obstacles.push((q.0 + d.0, q.1 + d.1));
            }
        }
        s += "</g>\n</g>\n";
        if !se.label.is_empty() {
            legend_entries.push(se);
        }
    }
    // Marks.
    let mut mark_at = Vec::new();
    for m in &p.marks {
        let q = map.px(m.at);
        mark_at.push(q);
        if m.star && inside(q) {
            let _ = writeln!(
                s,
                "<g class=\"mark-marker\" fill=\"{}\" stroke=\"black\" stroke-width=\"1\">",
                m.color
            );
            marker_el(&mut s, Marker::Star, q, MARKER_R);
            s += "</g>\n";
            for d in [(-6.0, 0.0), (6.0, 0.0), (0.0, -6.0), (0.0, 6.0), (0.0, 0.0)] {
                obstacles.push((q.0 + d.0, q.1 + d.1));
            }
        }
    }
    // Labels of marks and reference lines, greedily.
    let mut placed: Vec<Rect> = Vec::new();
    let mut labels = String::new();
    for (m, &q) in p.marks.iter().zip(&mark_at) {
        if !inside(q) {
            continue;
        }
        let wl = text_width(&m.label, TEXT_FONT);
        let (b, a, far) = place(&[q], wl, TEXT_FONT, &plot, &placed, &obstacles);
        emit_label(&mut labels, &b, a, far, &m.label, m.color);
        placed.push(b);
    }
    for l in &p.lines {
        let x = map.px((l.x, 0.0)).0;
        if x < plot.x0 || x > plot.x1 {
            continue;
        }
        // Along the line first (rotated text beside it, at the top, bottom or middle),
        // then horizontal text near it.
        let wl = text_width(&l.label, TEXT_FONT);
        let bw = 1.05 * TEXT_FONT;
        let mut rotated = None;
        'found: for (y0, y1) in [
            (plot.y0 + 4.0, plot.y0 + 4.0 + wl),
            (plot.y1 - 4.0 - wl, plot.y1 - 4.0),
            (
                0.5 * (plot.y0 + plot.y1 - wl),
                0.5 * (plot.y0 + plot.y1 + wl),
            ),
        ] {
            for x0 in [x + 3.0, x - 3.0 - bw] {
                let b = Rect {
                    x0,
                    y0,
                    x1: x0 + bw,
                    y1,
                };
                let grown = b.inflate(1.5);
                if b.inside(&plot)
                    && !placed.iter().any(|p| p.overlaps(&grown))
                    && !obstacles.iter().any(|&q| grown.contains(q))
                {
                    rotated = Some(b);
                    break 'found;
                }
            }
        }
        if let Some(b) = rotated {
            let _ = writeln!(
                labels,
                "<g class=\"label\">\n<text class=\"annotation\" transform=\"translate({:.1},{:.1}) rotate(-90)\" x=\"0\" y=\"0\" font-size=\"{TEXT_FONT}\" text-anchor=\"middle\" fill=\"{}\">\n{}\n</text>\n</g>",
                b.x0 + 0.8 * TEXT_FONT,
                0.5 * (b.y0 + b.y1),
                l.color,
                esc(&l.label)
            );
            placed.push(b);
            continue;
        }
        let anchors: Vec<(f64, f64)> = (0..7)
            .map(|i| {
                (
                    x,
                    plot.y0 + 12.0 + i as f64 * (plot.y1 - plot.y0 - 24.0) / 6.0,
                )
            })
            .collect();
        let (b, a, far) = place(&anchors, wl, TEXT_FONT, &plot, &placed, &obstacles);
        emit_label(
            &mut labels,
            &b,
            a,
            far && (b.x0 > x || b.x1 < x),
            &l.label,
            l.color,
        );
        placed.push(b);
    }
    // Frame, ticks and axis labels.
    let _ = writeln!(
        s,
        "<rect class=\"frame\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"black\" stroke-width=\"1\"/>",
        plot.x0,
        plot.y0,
        plot.x1 - plot.x0,
        plot.y1 - plot.y0
    );
    s += "<g class=\"ticks\" stroke=\"black\" stroke-width=\"1\">\n";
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
    s += "</g>\n";
    let ty = plot.y1 + 7.0 + TICK_FONT;
    for &v in &r.xt.0 {
        let x = map.px((v, 0.0)).0;
        text(
            &mut s,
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
            &mut s,
            "tick y",
            plot.x0 - 7.0,
            y + 0.35 * TICK_FONT,
            TICK_FONT,
            "end",
            "black",
            l,
        );
    }
    let ly = ty + 6.0 + LABEL_FONT;
    text(
        &mut s,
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

/// The y-axis label in lines no longer than the panel is high.
fn ylabel_lines(p: &Panel) -> Vec<String> {
    wrap(&p.y.label, LABEL_FONT, p.height + 16.0)
}

/// A panel drawn, with what the legend placement needs to know of it.
struct PanelOut<'a> {
    svg: String,
    /// Data positions and label boxes [px]: a legend covers none of them.
    obstacles: Vec<(f64, f64)>,
    placed: Vec<Rect>,
    plot: Rect,
    /// Bottom of the axis label [px].
    bottom: f64,
    /// Data points outside the axes.
    off: usize,
    /// Legend entries of the panel (none when it has no legend).
    entries: Vec<&'a Series>,
}

/// Candidate legend positions of a bw x bh box in a plot: the corners, the middles of the
/// top and bottom edges and of the sides, then every position of a 6 px grid, nearest a
/// corner first.
fn legend_candidates(plot: &Rect, bw: f64, bh: f64) -> Vec<Rect> {
    let inset = 5.0;
    let at = |x: f64, y: f64| Rect {
        x0: x,
        y0: y,
        x1: x + bw,
        y1: y + bh,
    };
    let (l, r) = (plot.x0 + inset, plot.x1 - inset - bw);
    let (t, b) = (plot.y0 + inset, plot.y1 - inset - bh);
    if r < l || b < t {
        return Vec::new();
    }
    let (cx, cy) = (
        (plot.x0 + plot.x1 - bw) / 2.0,
        (plot.y0 + plot.y1 - bh) / 2.0,
    );
    let mut out = vec![
        at(r, t),
        at(l, t),
        at(r, b),
        at(l, b),
        at(cx, t),
        at(cx, b),
        at(r, cy),
        at(l, cy),
    ];
    let mut grid = Vec::new();
    let nx = ((r - l) / 6.0).floor() as usize;
    let ny = ((b - t) / 6.0).floor() as usize;
    for i in 0..=nx {
        for j in 0..=ny {
            let (x, y) = (l + i as f64 * 6.0, t + j as f64 * 6.0);
            let d = (x - l).min(r - x) + (y - t).min(b - y);
            grid.push((d, at(x, y)));
        }
    }
    grid.sort_by(|p, q| p.0.total_cmp(&q.0));
    out.extend(grid.into_iter().map(|g| g.1));
    out
}

/// Length of the line sample in a legend entry [px].
const LEGEND_SAMPLE: f64 = 34.0;

/// A legend entry laid out: its series, its text lines and its offset in the box.
struct LegendItem<'a> {
    series: &'a Series,
    lines: Vec<String>,
    at: (f64, f64),
}

/// Entries with their text wrapped to `text_w`, in one column or flowing in rows no wider
/// than the figure; returns the box width and height and the entries placed in it.
fn legend_layout<'a>(
    entries: &[&'a Series],
    text_w: f64,
    rows: bool,
) -> (f64, f64, Vec<LegendItem<'a>>) {
    let line_h = 1.2 * TEXT_FONT;
    let pad = 5.0;
    let mut items: Vec<LegendItem> = entries
        .iter()
        .map(|e| LegendItem {
            series: e,
            lines: wrap(&e.label, TEXT_FONT, text_w.max(4.0 * TEXT_FONT)),
            at: (0.0, 0.0),
        })
        .collect();
    let width_of = |it: &LegendItem| {
        LEGEND_SAMPLE
            + 6.0
            + it.lines
                .iter()
                .map(|l| text_width(l, TEXT_FONT))
                .fold(0.0, f64::max)
    };
    let (mut x, mut y, mut row_h, mut box_w) = (6.0, pad, 0.0f64, 0.0f64);
    let avail = WIDTH - 16.0;
    for it in items.iter_mut() {
        let w = width_of(it);
        let h = line_h * it.lines.len() as f64;
        if rows && x > 6.0 && x + w + 8.0 > avail {
            x = 6.0;
            y += row_h;
            row_h = 0.0;
        }
        it.at = (x, y);
        box_w = box_w.max(x + w + 8.0);
        if rows {
            x += w + 20.0;
            row_h = row_h.max(h);
        } else {
            y += h;
        }
    }
    if rows {
        y += row_h;
    }
    (box_w, y + pad, items)
}

fn draw_legend(s: &mut String, b: &Rect, items: &[LegendItem]) {
    let _ = writeln!(
        s,
        "<g class=\"legend\">\n<rect class=\"legend-box\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"white\" fill-opacity=\"0.92\" stroke=\"#888888\" stroke-width=\"1\"/>",
        b.x0,
        b.y0,
        b.x1 - b.x0,
        b.y1 - b.y0
    );
    let line_h = 1.2 * TEXT_FONT;
    for it in items {
        let e = it.series;
        let (x, y) = (b.x0 + it.at.0, b.y0 + it.at.1);
        let ym = y + 0.5 * line_h;
        let _ = writeln!(
            s,
            "<g class=\"legend-entry\" data-label=\"{}\">",
            esc(&e.label)
        );
        if e.line {
            let _ = writeln!(
                s,
                "<path class=\"line\" d=\"M{:.1},{ym:.1}L{:.1},{ym:.1}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>",
                x,
                x + LEGEND_SAMPLE,
                e.style.color,
                dash_attr(e.style.dash)
            );
        }
        if e.markers != Markers::None {
            marker_group_open(s, &e.style);
            marker_el(s, e.style.marker, (x + LEGEND_SAMPLE / 2.0, ym), MARKER_R);
            s.push_str("</g>\n");
        }
        for (i, l) in it.lines.iter().enumerate() {
            text(
                s,
                "legend-text",
                x + LEGEND_SAMPLE + 6.0,
                ym + 0.35 * TEXT_FONT + i as f64 * line_h,
                TEXT_FONT,
                "start",
                "black",
                l,
            );
        }
        s.push_str("</g>\n");
    }
    s.push_str("</g>\n");
}

fn emit_label(
    out: &mut String,
    b: &Rect,
    anchor: (f64, f64),
    leader: bool,
    label: &str,
    color: &str,
) {
    let _ = writeln!(out, "<g class=\"label\">");
    if leader {
        // From the anchor to the nearest point of the box.
        let cx = anchor.0.clamp(b.x0, b.x1);
        let cy = anchor.1.clamp(b.y0, b.y1);
        let _ = writeln!(
            out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{cx:.1}\" y2=\"{cy:.1}\" stroke=\"{color}\" stroke-width=\"0.8\"/>",
            anchor.0, anchor.1
        );
    }
    text(
        out,
        "annotation",
        b.x0,
        b.y1 - 0.25 * TEXT_FONT,
        TEXT_FONT,
        "start",
        color,
        label,
    );
    out.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_the_shortest_decimal() {
        assert_eq!(format_tick(1400.0, 200.0), "1400");
        assert_eq!(format_tick(-0.0, 0.5), "0");
        assert_eq!(format_tick(-1e-17, 0.1), "0");
        assert_eq!(format_tick(1.5, 0.5), "1.5");
        assert_eq!(format_tick(1.0, 0.5), "1");
        assert_eq!(format_tick(-0.25, 0.05), "\u{2212}0.25");
        assert_eq!(format_tick(0.3, 0.1), "0.3");
        assert_eq!(format_tick(0.015, 0.005), "0.015");
    }

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(1400.0, 6), 500.0);
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(0.07, 6), 0.02);
    }

    #[test]
    fn clipping_keeps_the_inside_part() {
        let r = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 10.0,
            y1: 10.0,
        };
        let (a, b) = clip((-5.0, 5.0), (5.0, 5.0), &r).unwrap();
        assert_eq!((a, b), ((0.0, 5.0), (5.0, 5.0)));
        assert!(clip((-5.0, -5.0), (-1.0, 20.0), &r).is_none());
    }
}
