//! Plot geometry: pixel rectangles, the data-to-pixel map, clipping and the polylines,
//! sampled points and marker positions along them.

use std::fmt::Write;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// The rectangle as a `<rect>` of that class and paint (fill and stroke attributes).
    pub(super) fn svg(&self, out: &mut String, class: &str, paint: &str) {
        let _ = writeln!(
            out,
            "<rect class=\"{class}\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" {paint}/>",
            self.x0,
            self.y0,
            self.x1 - self.x0,
            self.y1 - self.y0
        );
    }
    pub(super) fn contains(&self, p: (f64, f64)) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
    pub(super) fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    pub(super) fn inflate(&self, d: f64) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }
    pub(super) fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }
}

/// Data-to-pixel map of a panel.
#[derive(Debug, Clone, Copy)]
pub(super) struct Map {
    pub(super) plot: Rect,
    pub(super) x: (f64, f64),
    pub(super) y: (f64, f64),
    pub(super) y_down: bool,
}

impl Map {
    pub(super) fn px(&self, p: (f64, f64)) -> (f64, f64) {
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
pub(super) fn polylines(map: &Map, pts: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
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
pub(super) fn sample_lines(lines: &[Vec<(f64, f64)>], spacing: f64, out: &mut Vec<(f64, f64)>) {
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
pub(super) fn spaced(lines: &[Vec<(f64, f64)>], n: usize, phase: f64) -> Vec<(f64, f64)> {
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

pub(super) fn path_d(l: &[(f64, f64)]) -> String {
    let mut d = String::new();
    for (i, p) in l.iter().enumerate() {
        let _ = write!(d, "{}{:.1},{:.1}", if i == 0 { "M" } else { "L" }, p.0, p.1);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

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
