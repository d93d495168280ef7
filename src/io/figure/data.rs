//! The data of a panel drawn: bars, zoom outlines, reference lines, series and marks. Each
//! adds the positions it draws to the obstacles that labels and legends keep off.

use std::fmt::Write;

use super::geometry::{path_d, polylines, sample_lines, spaced, Map};
use super::style::{dash_attr, marker_el, marker_group_open, style, Marker, MARKER_R};
use super::text::esc;
use super::ticks::Resolved;
use super::{Markers, Panel, Series};

/// The histogram bars, clipped to the plot.
pub(super) fn draw_bars(
    s: &mut String,
    p: &Panel,
    r: &Resolved,
    map: &Map,
    obstacles: &mut Vec<(f64, f64)>,
) {
    if p.bars.is_empty() {
        return;
    }
    let plot = map.plot;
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
    *s += "</g>\n";
}

/// The zoom outlines, clipped to the plot.
pub(super) fn draw_outlines(s: &mut String, p: &Panel, map: &Map) {
    let plot = map.plot;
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
}

/// The reference lines inside the plot (their labels come with the other labels).
pub(super) fn draw_reflines(s: &mut String, p: &Panel, map: &Map) {
    let plot = map.plot;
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
}

/// Every series: its clipped lines and its markers. Returns the series with a label (the
/// legend's entries) and how many finite points fell outside the axes.
pub(super) fn draw_series<'a>(
    s: &mut String,
    p: &'a Panel,
    map: &Map,
    obstacles: &mut Vec<(f64, f64)>,
) -> (Vec<&'a Series>, usize) {
    let inside = |q: (f64, f64)| map.plot.contains(q);
    let mut off = 0usize;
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
            sample_lines(&lines, 4.0, obstacles);
        }
        let finite: Vec<(f64, f64)> = se
            .points
            .iter()
            .copied()
            .filter(|q| q.0.is_finite() && q.1.is_finite())
            .collect();
        off += finite.iter().filter(|&&q| !inside(map.px(q))).count();
        let phase = k as f64 / n_series as f64;
        let at = marker_positions(se, &finite, &lines, map, phase);
        marker_group_open(s, &se.style);
        for &q in &at {
            marker_el(s, se.style.marker, q, MARKER_R);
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
        *s += "</g>\n</g>\n";
        if !se.label.is_empty() {
            legend_entries.push(se);
        }
    }
    (legend_entries, off)
}

/// Where a series' markers go [px], inside the plot: `finite` are its finite points,
/// `lines` its drawn polylines, `phase` the shift of spaced markers.
fn marker_positions(
    se: &Series,
    finite: &[(f64, f64)],
    lines: &[Vec<(f64, f64)>],
    map: &Map,
    phase: f64,
) -> Vec<(f64, f64)> {
    let inside = |q: (f64, f64)| map.plot.contains(q);
    match &se.markers {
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
        Markers::Spaced(n) => spaced(lines, *n, phase),
        Markers::None => Vec::new(),
    }
}

/// The marks' stars (those that have one and are inside the plot); returns every mark's
/// position [px], inside or not.
pub(super) fn draw_marks(
    s: &mut String,
    p: &Panel,
    map: &Map,
    obstacles: &mut Vec<(f64, f64)>,
) -> Vec<(f64, f64)> {
    let mut mark_at = Vec::new();
    for m in &p.marks {
        let q = map.px(m.at);
        mark_at.push(q);
        if m.star && map.plot.contains(q) {
            let _ = writeln!(
                s,
                "<g class=\"mark-marker\" fill=\"{}\" stroke=\"black\" stroke-width=\"1\">",
                m.color
            );
            marker_el(s, Marker::Star, q, MARKER_R);
            *s += "</g>\n";
            for d in [(-6.0, 0.0), (6.0, 0.0), (0.0, -6.0), (0.0, 6.0), (0.0, 0.0)] {
                obstacles.push((q.0 + d.0, q.1 + d.1));
            }
        }
    }
    mark_at
}
