//! Series styles (colour, dash, marker shape) and the SVG of markers.

use std::fmt::Write;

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
pub(super) const MARKER_R: f64 = 4.5;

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

pub(super) fn marker_el(out: &mut String, m: Marker, p: (f64, f64), r: f64) {
    let _ = writeln!(
        out,
        "<path class=\"marker\" transform=\"translate({:.1},{:.1})\" d=\"{}\"/>",
        p.0,
        p.1,
        m.path(r)
    );
}

pub(super) fn marker_group_open(out: &mut String, s: &Style) {
    let fill = if s.marker.open() { "none" } else { "white" };
    let _ = writeln!(
        out,
        "<g class=\"markers\" fill=\"{fill}\" stroke=\"{}\" stroke-width=\"1.6\">",
        s.color
    );
}

pub(super) fn dash_attr(dash: &str) -> String {
    if dash.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{dash}\"")
    }
}
