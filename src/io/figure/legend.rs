//! Legends: where they go (a free corner of a panel, else below it), their layout and
//! their SVG.

use std::fmt::Write;

use super::geometry::Rect;
use super::panel::PanelOut;
use super::style::{dash_attr, marker_el, marker_group_open, MARKER_R};
use super::text::{esc, text, text_width, wrap};
use super::{Markers, Series, TEXT_FONT, WIDTH};

/// Width of a legend box beyond its text [px]: the left inset, the line sample, the gap
/// before the text and the right inset (see [`legend_layout`]).
const LEGEND_EXTRA: f64 = 6.0 + LEGEND_SAMPLE + 6.0 + 8.0;

/// Text width of a legend below its panel [px]: the figure less its 8 px margins, the
/// box's width beyond its text and 14 px.
const BELOW_TEXT_W: f64 = WIDTH - 16.0 - LEGEND_EXTRA - 14.0;

/// Where a panel's legend goes: inside panel `j` with the text width and the offset of the
/// box from that plot's corner, or below its own panel.
pub(super) enum Place {
    Inside(usize, f64, f64, f64),
    Below,
}

/// A place for the legend of every drawn panel that has one, and the height to reserve
/// below each panel for the legends that go there [px].
pub(super) fn place_legends(outs: &[PanelOut], plot_w: f64) -> (Vec<Option<Place>>, Vec<f64>) {
    let n = outs.len();
    let mut places: Vec<Option<Place>> = (0..n).map(|_| None).collect();
    let mut taken: Vec<Vec<Rect>> = vec![Vec::new(); n];
    let mut reserve = vec![0.0; n];
    for i in 0..n {
        if outs[i].entries.is_empty() {
            continue;
        }
        // Wider boxes first; narrower ones wrap the entries onto more lines.
        let widths = [
            plot_w - 10.0 - LEGEND_EXTRA,
            0.6 * plot_w - LEGEND_EXTRA,
            0.42 * plot_w - LEGEND_EXTRA,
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
            let (_, h, _) = legend_layout(&outs[i].entries, BELOW_TEXT_W, true);
            reserve[i] = h + 6.0;
            Place::Below
        }));
    }
    (places, reserve)
}

/// Draw the legends at their places, over the panels.
pub(super) fn draw_legends(body: &mut String, outs: &[PanelOut], places: &[Option<Place>]) {
    for (i, place) in places.iter().enumerate() {
        let entries = &outs[i].entries;
        let (bw, bh, items, x0, y0) = match place {
            Some(Place::Inside(j, tw, dx, dy)) => {
                let (bw, bh, items) = legend_layout(entries, *tw, false);
                let (x0, y0) = (outs[*j].plot.x0 + dx, outs[*j].plot.y0 + dy);
                (bw, bh, items, x0, y0)
            }
            Some(Place::Below) => {
                let (bw, bh, items) = legend_layout(entries, BELOW_TEXT_W, true);
                let x0 = ((WIDTH - bw) / 2.0).max(8.0);
                (bw, bh, items, x0, outs[i].bottom + 6.0)
            }
            None => continue,
        };
        let b = Rect {
            x0,
            y0,
            x1: x0 + bw,
            y1: y0 + bh,
        };
        draw_legend(body, &b, &items);
    }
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
    s.push_str("<g class=\"legend\">\n");
    b.svg(
        s,
        "legend-box",
        "fill=\"white\" fill-opacity=\"0.92\" stroke=\"#888888\" stroke-width=\"1\"",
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
