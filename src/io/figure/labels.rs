//! Labels of marks and reference lines: greedy boxes that meet no other label, marker or
//! line, with a leader line when placed far from their anchor.

use std::fmt::Write;

use super::geometry::{Map, Rect};
use super::style::MARKER_R;
use super::text::{esc, text, text_width};
use super::{Panel, TEXT_FONT};

/// The labels of the marks inside the plot, placed in turn (`mark_at` are the marks'
/// positions [px]).
pub(super) fn label_marks(
    labels: &mut String,
    p: &Panel,
    mark_at: &[(f64, f64)],
    plot: &Rect,
    placed: &mut Vec<Rect>,
    obstacles: &[(f64, f64)],
) {
    for (m, &q) in p.marks.iter().zip(mark_at) {
        if !plot.contains(q) {
            continue;
        }
        let wl = text_width(&m.label, TEXT_FONT);
        let (b, a, far) = place(&[q], wl, TEXT_FONT, plot, placed, obstacles);
        emit_label(labels, &b, a, far, &m.label, m.color);
        placed.push(b);
    }
}

/// The labels of the reference lines inside the plot: along the line first (rotated text
/// beside it, at the top, bottom or middle), then horizontal text near it.
pub(super) fn label_reflines(
    labels: &mut String,
    p: &Panel,
    map: &Map,
    placed: &mut Vec<Rect>,
    obstacles: &[(f64, f64)],
) {
    let plot = map.plot;
    for l in &p.lines {
        let x = map.px((l.x, 0.0)).0;
        if x < plot.x0 || x > plot.x1 {
            continue;
        }
        let wl = text_width(&l.label, TEXT_FONT);
        if let Some(b) = along_line(x, wl, &plot, placed, obstacles) {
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
        let (b, a, far) = place(&anchors, wl, TEXT_FONT, &plot, placed, obstacles);
        emit_label(
            labels,
            &b,
            a,
            far && (b.x0 > x || b.x1 < x),
            &l.label,
            l.color,
        );
        placed.push(b);
    }
}

/// The box of a rotated label of length `wl` beside the line at x: at the top, bottom or
/// middle, right or left of it, the first meeting no placed box and no obstacle.
fn along_line(
    x: f64,
    wl: f64,
    plot: &Rect,
    placed: &[Rect],
    obstacles: &[(f64, f64)],
) -> Option<Rect> {
    let bw = 1.05 * TEXT_FONT;
    for (y0, y1) in [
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
            if b.inside(plot)
                && !placed.iter().any(|p| p.overlaps(&grown))
                && !obstacles.iter().any(|&q| grown.contains(q))
            {
                return Some(b);
            }
        }
    }
    None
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
    let cands = label_candidates(anchors, w, size);
    let reach = LABEL_REACH;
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

/// How far from its middle anchor a label may go [px].
const LABEL_REACH: f64 = 120.0;

/// Candidate boxes of a label of width w at `size` px, in the order [`place`] tries them,
/// each with its anchor and whether it is far from it (needs a leader line).
fn label_candidates(anchors: &[(f64, f64)], w: f64, size: f64) -> Vec<(Rect, (f64, f64), bool)> {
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
    let reach = LABEL_REACH;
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
    cands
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
