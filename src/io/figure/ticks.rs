//! Axis ranges from the data, tick steps and tick labels.

use super::text::text_width;
use super::{Axis, Panel, TICK_FONT};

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

/// Everything a panel needs laid out before drawing.
pub(super) struct Resolved {
    pub(super) x: (f64, f64),
    pub(super) y: (f64, f64),
    pub(super) xt: (Vec<f64>, f64),
    pub(super) yt: (Vec<f64>, f64),
    pub(super) ylabels: Vec<String>,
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

pub(super) fn resolve_panel(p: &Panel, plot_width: f64) -> Resolved {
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
}
