//! Report figures as SVG (see [`super::figure`] for the layout rules): eigenvalues, the polar,
//! the energy sweep, Monte Carlo histograms, cross-check responses, optimizer histories,
//! flight trajectories and the locus of aerodynamic centers. No fonts or system libraries
//! are needed: the SVG names a font list and sizes its boxes with DejaVu Sans metrics.

use super::figure::{
    color, style, Axis, Bar, Figure, Mark, Markers, Outline, Panel, RefLine, Series, Style,
};
use crate::error::{Error, Result};
use crate::linear::analysis::ModalAnalysis;
use crate::linear::modes::{Character, ModeName};
use crate::tools::polar::{PolarPoint, PolarReport};

fn short(name: ModeName) -> &'static str {
    match name {
        ModeName::ShortPeriod => "SP",
        ModeName::Phugoid => "Ph",
        ModeName::Roll => "Roll",
        ModeName::Spiral => "Spiral",
        ModeName::DutchRoll => "DR",
        ModeName::RollSpiral => "Roll-spiral",
        _ => "",
    }
}

/// The slow modes drawn again in the zoomed panel.
fn slow(name: ModeName) -> bool {
    matches!(
        name,
        ModeName::Phugoid | ModeName::Spiral | ModeName::RollSpiral
    )
}

/// Complex-plane plot of the dimensional eigenvalues of the five modes (handout A14): one
/// marker shape and colour per analysed file, each root of the upper half plane (and each
/// real root) labelled with its mode. A second panel zooms on the slow modes (phugoid,
/// spiral) near the origin, outlined in the first, where they are labelled instead.
pub fn eigenvalue_plot_svg(analyses: &[ModalAnalysis]) -> Result<String> {
    struct Root {
        file: usize,
        name: ModeName,
        re: f64,
        im: f64,
    }
    let mut roots = Vec::new();
    for (k, a) in analyses.iter().enumerate() {
        for m in a.longitudinal.modes.iter().chain(&a.lateral.modes) {
            if m.character == Character::Neutral {
                continue;
            }
            for l in m.lambdas() {
                roots.push(Root {
                    file: k,
                    name: m.name,
                    re: l.re,
                    im: l.im,
                });
            }
        }
    }
    if roots.is_empty() {
        return Err(Error::Invalid(
            "eigenvalue plot: no analysis with a non-neutral mode".into(),
        ));
    }
    let im_max = roots.iter().fold(0.0f64, |a, r| a.max(r.im.abs()));
    // The zoom box: the slow roots and the origin, padded by a quarter of the span.
    let zoom = {
        let s: Vec<&Root> = roots.iter().filter(|r| slow(r.name)).collect();
        (!s.is_empty()).then(|| {
            let (x0, x1) = s
                .iter()
                .fold((0.0f64, 0.0f64), |(a, b), r| (a.min(r.re), b.max(r.re)));
            let y = s.iter().fold(0.0f64, |a, r| a.max(r.im.abs()));
            let px = 0.25 * (x1 - x0).max(0.2 * y).max(1e-3);
            let py = 0.25 * y.max(0.5 * (x1 - x0)).max(1e-3);
            ((x0 - px, x1 + px), (-y - py, y + py))
        })
    };
    let in_zoom = |r: &Root| {
        zoom.is_some_and(|((x0, x1), (y0, y1))| {
            r.re >= x0 && r.re <= x1 && r.im >= y0 && r.im <= y1
        })
    };
    let series: Vec<Series> = analyses
        .iter()
        .enumerate()
        .map(|(k, a)| {
            Series::points(
                format!("{} (V0 = {:.2} ft/s)", a.name, a.v0_ft_s),
                roots
                    .iter()
                    .filter(|r| r.file == k)
                    .map(|r| (r.re, r.im))
                    .collect(),
                style(k),
            )
        })
        .collect();
    let mark = |r: &Root| Mark {
        at: (r.re, r.im),
        label: short(r.name).to_string(),
        color: color(r.file),
        star: false,
    };
    let mut full = Panel::new(
        Axis::new("real part [1/s]").include(0.0),
        Axis::new("imaginary part [rad/s]")
            .include(-im_max)
            .include(im_max)
            .min_span(1.0),
    );
    full.zero_lines = true;
    full.series = series.clone();
    full.marks = roots
        .iter()
        .filter(|r| r.im >= 0.0 && !in_zoom(r))
        .map(mark)
        .collect();
    let mut fig = Figure {
        title: "Dimensional eigenvalues".into(),
        ..Default::default()
    };
    if let Some((zx, zy)) = zoom {
        full.outlines.push(Outline { x: zx, y: zy });
        let mut z = Panel::new(
            Axis::new("real part [1/s]").range(zx.0, zx.1),
            Axis::new("imaginary part [rad/s]").range(zy.0, zy.1),
        );
        z.title = Some("Slow modes (dashed box above)".into());
        z.zero_lines = true;
        z.series = series;
        z.legend = false;
        z.count_off_scale = false;
        z.marks = roots
            .iter()
            .filter(|r| r.im >= 0.0 && in_zoom(r))
            .map(mark)
            .collect();
        fig.panels = vec![full, z];
    } else {
        fig.panels = vec![full];
    }
    fig.notes.push(
        "SP short period, Ph phugoid, DR Dutch roll; roots below the real axis are the conjugates of those labelled."
            .into(),
    );
    Ok(fig.to_svg())
}

/// The abscissa of a polar figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolarAxis {
    /// Velocity for lift = weight [ft/s].
    Velocity,
    /// Angle of attack [deg].
    Alpha,
    /// Lift coefficient (the drag polar, with its fit).
    Lift,
}

/// An optimum or characteristic speed marked on a polar figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolarMark {
    /// Best glide ratio (PolarReport.best_glide).
    BestGlide,
    /// Minimum sink rate (PolarReport.min_sink).
    MinSink,
    /// Minimum-drag speed V_MD of the fitted polar, as a line.
    MinDrag,
    /// Minimum-power speed V_MDV of the fitted polar, as a line.
    MinPower,
}

/// One figure of the polar: a quantity of the table against velocity, angle of attack or CL.
pub struct PolarQuantity {
    /// File-name stem (`polar_<key>.svg`).
    pub key: &'static str,
    /// Axis label with units.
    pub label: &'static str,
    pub x: PolarAxis,
    pub value: fn(&PolarPoint) -> Option<f64>,
    pub mark: Option<PolarMark>,
}

/// The polar figures: CL-alpha, CD-CL with the fitted polar and Cm-alpha (handout A17), then
/// the quantities of handout A19 / report item 8 against velocity, with V_stall on each.
/// Left out: the no-wind glide ratio (it equals L/D) and Cl_beta, Cn_beta (constant in this
/// model: the file's derivatives; they stay in the table).
pub fn polar_quantities() -> Vec<PolarQuantity> {
    use PolarAxis::*;
    let q = |key, label, x, value: fn(&PolarPoint) -> Option<f64>, mark| PolarQuantity {
        key,
        label,
        x,
        value,
        mark,
    };
    vec![
        q(
            "cl_alpha",
            "lift coefficient CL",
            Alpha,
            |p| Some(p.cl),
            None,
        ),
        q("cd_cl", "drag coefficient CD", Lift, |p| Some(p.cd), None),
        q(
            "cm_alpha",
            "pitching moment coefficient Cm",
            Alpha,
            |p| Some(p.cm),
            None,
        ),
        q("cl", "lift coefficient CL", Velocity, |p| Some(p.cl), None),
        q("cd", "drag coefficient CD", Velocity, |p| Some(p.cd), None),
        q(
            "cm",
            "pitching moment coefficient Cm",
            Velocity,
            |p| Some(p.cm),
            None,
        ),
        q(
            "lift_to_drag",
            "L/D (= no-wind glide ratio)",
            Velocity,
            |p| Some(p.lift_to_drag),
            Some(PolarMark::BestGlide),
        ),
        q(
            "drag",
            "drag [lbf]",
            Velocity,
            |p| p.drag_lbf,
            Some(PolarMark::MinDrag),
        ),
        q(
            "power",
            "power required [ft-lbf/s]",
            Velocity,
            |p| p.power_ft_lbf_s,
            Some(PolarMark::MinPower),
        ),
        q(
            "static_margin",
            "static margin [fraction of chord]",
            Velocity,
            |p| Some(p.static_margin),
            None,
        ),
        q(
            "sink_rate",
            "sink rate [ft/s]",
            Velocity,
            |p| p.sink_rate_ft_s,
            Some(PolarMark::MinSink),
        ),
        q(
            "pitch_stability",
            "pitch stability Cm_α [1/rad]",
            Velocity,
            |p| Some(p.cm_alpha),
            None,
        ),
    ]
}

/// Velocity axes end at this multiple of the largest stall speed: beyond it CL is below
/// CLmax/9 and the curves only flatten out (drag and power grow without showing more).
const VELOCITY_AXIS_STALL_MULTIPLE: f64 = 3.0;

/// One polar figure, every report on the same axes (one colour, marker and dash each), with
/// the optimum of the quantity marked and, against velocity, each report's V_stall.
pub fn polar_plot_svg(reports: &[PolarReport], q: &PolarQuantity) -> Result<String> {
    let x_of = |p: &PolarPoint| match q.x {
        PolarAxis::Velocity => p.velocity_ft_s,
        PolarAxis::Alpha => Some(p.alpha_deg),
        PolarAxis::Lift => Some(p.cl),
    };
    let data: Vec<Vec<(f64, f64)>> = reports
        .iter()
        .map(|r| {
            let v: Vec<(f64, f64)> = r
                .points
                .iter()
                .filter_map(|p| Some((x_of(p)?, (q.value)(p)?)))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            // In the table's (alpha) order: past the stall the speed rises again.
            v
        })
        .collect();
    if data.iter().all(|d| d.is_empty()) {
        return Err(Error::Invalid(format!(
            "plot {}: no point to draw{}",
            q.key,
            if q.x == PolarAxis::Velocity {
                " (no point with positive lift)"
            } else {
                ""
            }
        )));
    }
    let xlabel = match q.x {
        PolarAxis::Velocity => "velocity for lift = weight [ft/s]",
        PolarAxis::Alpha => "angle of attack α [deg]",
        PolarAxis::Lift => "lift coefficient CL",
    };
    let mut x = Axis::new(xlabel);
    let mut notes = Vec::new();
    let mut capped = false;
    let vmax_stall = reports
        .iter()
        .filter_map(|r| r.stall_speed.as_ref().map(|s| s.velocity_ft_s))
        .fold(f64::NAN, f64::max);
    if q.x == PolarAxis::Velocity && vmax_stall.is_finite() {
        let cap = VELOCITY_AXIS_STALL_MULTIPLE * vmax_stall;
        let beyond = data.iter().flatten().filter(|p| p.0 > cap).count();
        if beyond > 0 {
            x = x.max(cap);
            capped = true;
            notes.push(format!(
                "{beyond} point{} above {VELOCITY_AXIS_STALL_MULTIPLE} V_stall ({cap:.1} ft/s, CL below CLmax/9) left out.",
                if beyond == 1 { "" } else { "s" }
            ));
        }
    }
    let mut panel = Panel::new(x, Axis::new(q.label));
    // The capped velocity axis says itself what it leaves out.
    panel.count_off_scale = !capped;
    for (k, (r, d)) in reports.iter().zip(&data).enumerate() {
        if q.x == PolarAxis::Lift {
            // Model points as markers, the fitted polar as a line over its fitted CL range.
            let st = style(k);
            panel
                .series
                .push(Series::points(r.name.clone(), d.clone(), st));
            if let Some(f) = &r.drag_polar {
                let n = 40;
                let fit: Vec<(f64, f64)> = (0..=n)
                    .map(|i| {
                        let cl = f.cl_min + (f.cl_max - f.cl_min) * i as f64 / n as f64;
                        (cl, f.cd0 + f.cd1 * cl + f.cd2 * cl * cl)
                    })
                    .collect();
                panel
                    .series
                    .push(Series::line(format!("{} fit", r.name), fit, st).markers(Markers::None));
                notes.push(format!(
                    "{}: CD = {:.5} {} {:.5} CL + {:.5} CL², e = {:.3}, fitted over CL {:.2} to {:.2}.",
                    r.name,
                    f.cd0,
                    if f.cd1 < 0.0 { "−" } else { "+" },
                    f.cd1.abs(),
                    f.cd2,
                    f.oswald_efficiency,
                    f.cl_min,
                    f.cl_max
                ));
            }
        } else {
            panel
                .series
                .push(Series::line(r.name.clone(), d.clone(), style(k)).markers(Markers::All));
        }
        let c = color(k);
        match q.mark {
            Some(PolarMark::BestGlide) => {
                if let Some(o) = r.best_glide {
                    panel.marks.push(Mark {
                        at: (o.velocity_ft_s, o.value),
                        label: format!("best L/D {:.1}", o.value),
                        color: c,
                        star: true,
                    });
                }
            }
            Some(PolarMark::MinSink) => {
                if let Some(o) = r.min_sink {
                    panel.marks.push(Mark {
                        at: (o.velocity_ft_s, o.value),
                        label: format!("min sink {:.2} ft/s", o.value),
                        color: c,
                        star: true,
                    });
                }
            }
            Some(PolarMark::MinDrag) => {
                if let Some(s) = r.min_drag {
                    panel.lines.push(RefLine {
                        x: s.velocity_ft_s,
                        label: format!("V_MD {:.1}", s.velocity_ft_s),
                        color: c,
                    });
                }
            }
            Some(PolarMark::MinPower) => {
                if let Some(s) = r.min_power {
                    panel.lines.push(RefLine {
                        x: s.velocity_ft_s,
                        label: format!("V_MDV {:.1}", s.velocity_ft_s),
                        color: c,
                    });
                }
            }
            None => {}
        }
        if q.x == PolarAxis::Velocity {
            if let Some(s) = &r.stall_speed {
                panel.lines.push(RefLine {
                    x: s.velocity_ft_s,
                    label: format!("V_stall {:.1}", s.velocity_ft_s),
                    color: c,
                });
            }
        }
    }
    if q.x == PolarAxis::Velocity {
        notes.push("Dotted lines: speeds [ft/s] of the same colour's glider.".into());
    }
    if q.key == "pitch_stability" {
        let values: Vec<String> = reports
            .iter()
            .filter_map(|r| {
                let p = r.points.first()?;
                Some(format!(
                    "{} {}, {}",
                    r.name,
                    minus(format!("{:.4}", p.cl_beta)),
                    minus(format!("{:.4}", p.cn_beta))
                ))
            })
            .collect();
        notes.push(format!(
            "Cl_β and Cn_β [1/rad] are the same at every angle of attack in this model (the file's derivatives), so they are tabulated, not drawn: {}.",
            values.join("; ")
        ));
    }
    let title = match q.x {
        PolarAxis::Velocity => format!("{} against velocity", capitalize(strip_units(q.label))),
        PolarAxis::Alpha => format!(
            "{} against angle of attack",
            capitalize(strip_units(q.label))
        ),
        PolarAxis::Lift => "Drag polar: CD against CL, with the fitted polar".into(),
    };
    Ok(Figure {
        title,
        panels: vec![panel],
        notes,
    }
    .to_svg())
}

/// A number's hyphen-minus as the minus sign (U+2212), as on the axes.
fn minus(s: String) -> String {
    s.replace('-', "\u{2212}")
}

fn strip_units(label: &str) -> &str {
    label.split(" [").next().unwrap_or(label)
}

fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// Range and flight time against launch energy (two panels): every computed flight as a
/// marker on the line, flights that stalled or looped with their own marker, the refined
/// best and the robust energy as stars, the cliff as a dotted line.
pub fn sweep_plot_svg(sweep: &crate::tools::competition::Sweep) -> Result<String> {
    if sweep.points.is_empty() {
        return Err(Error::Invalid(format!(
            "sweep plot {}: no flight to draw",
            sweep.name
        )));
    }
    let mut pts = sweep.points.clone();
    pts.sort_by(|a, b| a.energy_ft_lbf.total_cmp(&b.energy_ft_lbf));
    let clean: Vec<usize> = (0..pts.len()).filter(|&i| pts[i].clean()).collect();
    let bad: Vec<usize> = (0..pts.len()).filter(|&i| !pts[i].clean()).collect();
    type Quantity = fn(&crate::tools::competition::SweepPoint) -> f64;
    let panels: [(&str, Quantity); 2] = [
        ("range [ft]", |p| p.range_ft),
        ("flight time [s]", |p| p.flight_time_s),
    ];
    let mut fig = Figure {
        title: format!(
            "{}: range and flight time against launch energy",
            sweep.name
        ),
        ..Default::default()
    };
    for (i, (label, f)) in panels.into_iter().enumerate() {
        let mut p = Panel::new(
            Axis::new("launch kinetic energy [ft-lbf]"),
            Axis::new(label).min_span(1.0),
        );
        p.height = 200.0;
        p.legend = i == 0;
        p.series.push(
            Series::line(
                "clean flight",
                pts.iter().map(|p| (p.energy_ft_lbf, f(p))).collect(),
                style(0),
            )
            .markers(Markers::At(clean.clone())),
        );
        if !bad.is_empty() {
            p.series.push(Series::points(
                "stalls or loops",
                bad.iter()
                    .map(|&k| (pts[k].energy_ft_lbf, f(&pts[k])))
                    .collect(),
                style(1),
            ));
        }
        let b = sweep.best;
        p.marks.push(Mark {
            at: (b.energy_ft_lbf, f(&b)),
            label: format!("best {:.3}", b.energy_ft_lbf),
            color: color(6),
            star: true,
        });
        // No mark when no energy flies clean: none is recommended.
        if let Some(r) = sweep
            .robust
            .filter(|r| (r.energy_ft_lbf - b.energy_ft_lbf).abs() > 1e-9)
        {
            p.marks.push(Mark {
                at: (r.energy_ft_lbf, f(&r)),
                label: format!("robust {:.3}", r.energy_ft_lbf),
                color: color(2),
                star: true,
            });
        }
        if let Some(c) = &sweep.cliff {
            p.lines.push(RefLine {
                x: c.energy_ft_lbf,
                label: format!("cliff {:.3}", c.energy_ft_lbf),
                color: color(1),
            });
        }
        fig.panels.push(p);
    }
    fig.notes.push("Energies in ft-lbf. Stars: the refined best and the robust energy; dotted: the first energy that stalls or loops.".into());
    if !sweep.failures.is_empty() {
        fig.notes.push(format!(
            "{} flight{} failed and {} not drawn.",
            sweep.failures.len(),
            if sweep.failures.len() == 1 { "" } else { "s" },
            if sweep.failures.len() == 1 {
                "is"
            } else {
                "are"
            }
        ));
    }
    Ok(fig.to_svg())
}

/// Histogram of Monte Carlo ranges, with the median as a dotted line.
pub fn histogram_svg(title: &str, xlabel: &str, data: &[f64], bins: usize) -> Result<String> {
    let data: Vec<f64> = data.iter().copied().filter(|x| x.is_finite()).collect();
    if data.is_empty() || bins == 0 {
        return Err(Error::Invalid(format!("histogram {title}: no data")));
    }
    let (lo, hi) = data
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let width = ((hi - lo) / bins as f64).max(1e-9 * hi.abs().max(1.0));
    let mut counts = vec![0usize; bins];
    for &x in &data {
        let k = (((x - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let mut sorted = data.clone();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len();
    let median = if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    };
    let mut p = Panel::new(
        Axis::new(xlabel),
        Axis::new("number of flights").include(0.0),
    );
    p.bars = counts
        .iter()
        .enumerate()
        .map(|(k, &c)| Bar {
            x0: lo + k as f64 * width,
            x1: lo + (k + 1) as f64 * width,
            h: c as f64,
        })
        .collect();
    p.lines.push(RefLine {
        x: median,
        label: format!("median {}", significant(median, 4)),
        color: color(1),
    });
    Ok(Figure {
        title: title.to_string(),
        panels: vec![p],
        notes: vec![format!(
            "{n} flights in {bins} bins of {}.",
            significant(width, 3)
        )],
    }
    .to_svg())
}

/// `v` to `digits` significant digits, without trailing zeros.
fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A perturbation response: each channel (normalized by its largest deviation) from the
/// nonlinear flight as a line, and the linear prediction from the Jacobian's root as thin
/// dotted lines, with a legend naming the channels.
pub fn response_plot_svg(
    label: &str,
    p: &crate::linear::crosscheck::Perturbation,
) -> Result<String> {
    use crate::sim::idx;
    if p.times.len() < 2 {
        return Err(Error::Invalid(format!(
            "response plot {label}: fewer than two samples"
        )));
    }
    // A symmetric flight keeps side velocity, roll and yaw rate at zero: the channels are the
    // longitudinal block (V, alpha, q, theta), else the lateral one (beta, p, r, phi).
    let lateral = p
        .solution
        .trajectory
        .states
        .iter()
        .any(|y| y[idx::V] != 0.0 || y[idx::P] != 0.0 || y[idx::R] != 0.0);
    let names: [&str; 4] = if lateral {
        ["sideslip β", "roll rate p", "yaw rate r", "bank angle φ"]
    } else {
        [
            "airspeed V",
            "angle of attack α",
            "pitch rate q",
            "elevation θ",
        ]
    };
    let lam = p.predicted;
    let dt = p.times[1] - p.times[0];
    let mut panel = Panel::new(
        Axis::new("time [s]"),
        Axis::new("deviation / largest deviation").range(-1.15, 1.15),
    );
    panel.zero_lines = true;
    let mut predicted: Vec<(f64, f64)> = Vec::new();
    for (k, ch) in p.channels.iter().enumerate() {
        let mx = ch.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if mx == 0.0 || ch.len() < 2 {
            continue;
        }
        panel.series.push(Series::line(
            names.get(k).copied().unwrap_or("channel"),
            p.times.iter().zip(ch).map(|(&t, &v)| (t, v / mx)).collect(),
            style(k),
        ));
        // Linear prediction: x(t) = Re(c e^(lambda t)) through the first two samples.
        let (a0, a1) = (ch[0] / mx, ch[1] / mx);
        let z = (lam * dt).exp();
        let c = if lam.im.abs() > 0.0 && z.im != 0.0 {
            num_complex::Complex64::new(a0, (a0 * z.re - a1) / z.im)
        } else {
            num_complex::Complex64::new(a0, 0.0)
        };
        predicted.extend(p.times.iter().map(|&t| (t, (c * (lam * t).exp()).re)));
        predicted.push((f64::NAN, f64::NAN));
    }
    if panel.series.is_empty() {
        return Err(Error::Invalid(format!(
            "response plot {label}: every channel is zero"
        )));
    }
    panel.series.push(
        Series::line(
            "linear prediction",
            predicted,
            Style {
                color: "#555555",
                dash: "1 2",
                marker: style(5).marker,
            },
        )
        .markers(Markers::None),
    );
    panel.height = 250.0;
    Ok(Figure {
        title: format!("{label}: nonlinear response and linear prediction"),
        panels: vec![panel],
        notes: vec![format!(
            "Deviations from trim; linear prediction from the Jacobian root {} {} {:.4}i 1/s.",
            minus(format!("{:.4}", lam.re)),
            if lam.im < 0.0 { "−" } else { "+" },
            lam.im.abs()
        )],
    }
    .to_svg())
}

/// An optimizer's history: the best objective and the median feasible objective (NaN points
/// left out) against generation; `series` holds (generation, best, median).
pub fn history_plot_svg(title: &str, series: &[(f64, f64, f64)]) -> Result<String> {
    let pick = |f: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        series
            .iter()
            .map(|p| (p.0, f(p)))
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let best = pick(|p| p.1);
    let median = pick(|p| p.2);
    if best.is_empty() && median.is_empty() {
        return Err(Error::Invalid(format!(
            "history plot {title}: no finite objective"
        )));
    }
    let mut p = Panel::new(
        Axis::new("generation"),
        Axis::new("objective [ft]").min_span(1.0),
    );
    p.series.push(Series::line("best", best, style(0)));
    p.series
        .push(Series::line("median feasible", median, style(1)));
    Ok(Figure {
        title: title.to_string(),
        panels: vec![p],
        notes: Vec::new(),
    }
    .to_svg())
}

/// One flight for the trajectory figures: its samples and the ground altitude they fly over.
pub struct TrajectoryRun<'a> {
    /// Legend entry (file name, energy).
    pub label: String,
    pub samples: &'a [crate::sim::Sample],
    /// Ground altitude [ft], for the height above ground.
    pub ground_altitude_ft: f64,
}

/// Downrange and crossrange [ft] from the first sample, along and to the right of its heading:
/// (dx cos psi0 + dy sin psi0, -dx sin psi0 + dy cos psi0) with x north, y east.
fn ground_track(samples: &[crate::sim::Sample]) -> Vec<(f64, f64)> {
    use crate::sim::idx;
    let Some(first) = samples.first() else {
        return Vec::new();
    };
    let (s, c) = first.euler()[2].sin_cos();
    let (x0, y0) = (first.state[idx::X], first.state[idx::Y]);
    samples
        .iter()
        .map(|p| {
            let (dx, dy) = (p.state[idx::X] - x0, p.state[idx::Y] - y0);
            (dx * c + dy * s, -dx * s + dy * c)
        })
        .collect()
}

/// The trajectory figures of one or more flights (one colour, marker and dash each), as
/// (file name, SVG) pairs: `height_downrange.svg` (height above ground against downrange,
/// the vertical axis scaled to the height flown, not 1:1), `top_view.svg` (crossrange
/// against downrange, seen from above: right of the launch heading downward), and
/// `airspeed.svg`, `alpha.svg`, `theta.svg`, `phi.svg` against time. Downrange and crossrange
/// are measured from the first sample along and across its heading.
/// The files of [`trajectory_plots_svg`], in its order.
pub const TRAJECTORY_FIGURES: [&str; 6] = [
    "height_downrange.svg",
    "top_view.svg",
    "airspeed.svg",
    "alpha.svg",
    "theta.svg",
    "phi.svg",
];

pub fn trajectory_plots_svg(runs: &[TrajectoryRun]) -> Result<Vec<(String, String)>> {
    if runs.is_empty() || runs.iter().any(|r| r.samples.is_empty()) {
        return Err(Error::Invalid(
            "trajectory plots: a flight without samples".into(),
        ));
    }
    let tracks: Vec<Vec<(f64, f64)>> = runs.iter().map(|r| ground_track(r.samples)).collect();
    let series = |f: &dyn Fn(usize, usize) -> (f64, f64)| -> Vec<Series> {
        runs.iter()
            .enumerate()
            .map(|(k, r)| {
                Series::line(
                    r.label.clone(),
                    (0..r.samples.len()).map(|i| f(k, i)).collect(),
                    style(k),
                )
            })
            .collect()
    };
    let figure = |title: &str, x: Axis, y: Axis, s: Vec<Series>| {
        let mut p = Panel::new(x, y);
        p.series = s;
        Figure {
            title: title.into(),
            panels: vec![p],
            notes: Vec::new(),
        }
        .to_svg()
    };
    let downrange_span = tracks
        .iter()
        .flatten()
        .fold((0.0f64, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let downrange_span = downrange_span.1 - downrange_span.0;
    let mut out = vec![
        (
            "height_downrange.svg".to_string(),
            figure(
                "Height above ground against downrange",
                Axis::new("downrange [ft]"),
                Axis::new("height above ground [ft]").include(0.0),
                series(&|k, i| {
                    let r = &runs[k];
                    (
                        tracks[k][i].0,
                        r.samples[i].height_agl(r.ground_altitude_ft),
                    )
                }),
            ),
        ),
        (
            "top_view.svg".to_string(),
            figure(
                "Top view (launch heading to the right)",
                Axis::new("downrange [ft]"),
                // A tenth of the downrange at least: a straight flight is the flat line it is.
                Axis::new("crossrange, right [ft]")
                    .min_span((0.1 * downrange_span).max(2.0))
                    .inverted(),
                series(&|k, i| tracks[k][i]),
            ),
        ),
    ];
    type Channel = fn(&crate::sim::Sample) -> f64;
    let time_series: [(&str, &str, &str, f64, Channel); 4] = [
        ("airspeed", "Airspeed", "airspeed [ft/s]", 1.0, |s| {
            s.eval.airspeed
        }),
        (
            "alpha",
            "Angle of attack",
            "angle of attack α [deg]",
            2.0,
            |s| s.eval.flow.alpha.to_degrees(),
        ),
        (
            "theta",
            "Elevation angle",
            "elevation angle θ [deg]",
            2.0,
            |s| s.euler()[1].to_degrees(),
        ),
        ("phi", "Bank angle", "bank angle φ [deg]", 2.0, |s| {
            s.euler()[0].to_degrees()
        }),
    ];
    for (key, title, label, span, f) in time_series {
        let mut s = series(&|k, i| {
            let s = &runs[k].samples[i];
            (s.time, f(s))
        });
        if key == "phi" {
            // The bank angle jumps by 180 deg where a loop passes theta = 90 deg (with the
            // heading: the Euler angles' singularity) and by 360 deg where it wraps at
            // +-180: break the line there rather than draw a stroke across the plot.
            for se in &mut s {
                se.points = break_wraps(&se.points, 90.0);
            }
        }
        out.push((
            format!("{key}.svg"),
            figure(
                &format!("{title} against time"),
                Axis::new("time [s]"),
                Axis::new(label).min_span(span),
                s,
            ),
        ));
    }
    debug_assert!(out.iter().map(|(n, _)| n.as_str()).eq(TRAJECTORY_FIGURES));
    Ok(out)
}

/// The points with a gap (NaN) wherever y jumps by more than `jump` between samples.
fn break_wraps(points: &[(f64, f64)], jump: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(points.len());
    for (i, &p) in points.iter().enumerate() {
        if i > 0 && (p.1 - points[i - 1].1).abs() > jump {
            out.push((f64::NAN, f64::NAN));
        }
        out.push(p);
    }
    out
}

/// The locus of aerodynamic centers against angle of attack (handout A21, report item 9):
/// x_ac and z_ac [ft, body axes from the CG, x forward, z down] in two panels, every report
/// on both. Points without an aerodynamic center are skipped; none at all is an error. The
/// vertical axes leave out singular outliers (where the forces barely turn with alpha and
/// the center runs off), counted in a note.
pub fn aero_center_plot_svg(reports: &[PolarReport]) -> Result<String> {
    let loci: Vec<Vec<(f64, f64, f64)>> = reports
        .iter()
        .map(|r| {
            r.points
                .iter()
                .filter_map(|p| {
                    p.aerodynamic_center
                        .map(|ac| (p.alpha_deg, ac.x_ft, ac.z_ft))
                })
                .filter(|p| p.1.is_finite() && p.2.is_finite())
                .collect()
        })
        .collect();
    if loci.iter().all(|l| l.is_empty()) {
        return Err(Error::Invalid(
            "aerodynamic-center plot: no polar point has an aerodynamic center".into(),
        ));
    }
    let panel = |label: &str, f: fn(&(f64, f64, f64)) -> f64, legend: bool| {
        let mut p = Panel::new(
            Axis::new("angle of attack α [deg]"),
            Axis::new(label).robust().min_span(0.02),
        );
        p.height = 190.0;
        p.legend = legend;
        p.zero_lines = true;
        p.series = reports
            .iter()
            .zip(&loci)
            .enumerate()
            .filter(|(_, (_, l))| !l.is_empty())
            .map(|(k, (r, l))| {
                Series::line(
                    r.name.clone(),
                    l.iter().map(|p| (p.0, f(p))).collect(),
                    style(k),
                )
                .markers(Markers::All)
            })
            .collect();
        p
    };
    Ok(Figure {
        title: "Locus of aerodynamic centers".into(),
        panels: vec![
            panel("x_ac, ahead of CG [ft]", |p| p.1, true),
            panel("z_ac, below CG [ft]", |p| p.2, false),
        ],
        notes: vec![
            "Body axes from the CG; angles where the center is undefined are left out.".into(),
        ],
    }
    .to_svg())
}
