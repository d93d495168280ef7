//! SVG plots (plotters, SVG backend: no fonts or system libraries needed).

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::linear::modes::{Character, ModeName};
use crate::linear::report::ModalAnalysis;

/// A plotting backend error as ours.
fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("plot: {e}"))
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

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

/// Complex-plane plot of the dimensional eigenvalues of the five modes (handout A14), one
/// colour per analysed file, each point labelled with its mode.
pub fn eigenvalue_plot_svg(analyses: &[ModalAnalysis]) -> Result<String> {
    let mut points = Vec::new();
    for (k, a) in analyses.iter().enumerate() {
        for m in a.longitudinal.modes.iter().chain(&a.lateral.modes) {
            if m.character == Character::Neutral {
                continue;
            }
            for l in m.lambdas() {
                points.push((k, m.name, l.re, l.im));
            }
        }
    }
    let (mut x0, mut x1, mut y0, mut y1) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for &(_, _, x, y) in &points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad_x = 0.08 * (x1 - x0).max(1e-3);
    let pad_y = 0.12 * (y1 - y0).max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 700)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Dimensional eigenvalues", ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((x0 - pad_x)..(x1 + pad_x), (y0 - pad_y)..(y1 + pad_y))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("real part [1/s]")
            .y_desc("imaginary part [rad/s]")
            .draw()
            .map_err(plot_err)?;
        for (k, a) in analyses.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let mine: Vec<_> = points.iter().filter(|p| p.0 == k).collect();
            chart
                .draw_series(
                    mine.iter()
                        .map(|&&(_, _, x, y)| Cross::new((x, y), 6, color.stroke_width(2))),
                )
                .map_err(plot_err)?
                .label(format!("{} (V0 = {:.2} ft/s)", a.name, a.v0_ft_s))
                .legend(move |(x, y)| Cross::new((x, y), 6, color.stroke_width(2)));
            chart
                .draw_series(mine.iter().filter(|p| p.3 >= 0.0).map(|&&(_, name, x, y)| {
                    Text::new(
                        short(name).to_string(),
                        (x, y),
                        ("sans-serif", 14).into_font().color(&color),
                    )
                }))
                .map_err(plot_err)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// One quantity of the polar table, for plotting against velocity.
pub struct PolarQuantity {
    /// File-name stem.
    pub key: &'static str,
    /// Axis label with units.
    pub label: &'static str,
    pub value: fn(&crate::tools::polar::PolarPoint) -> Option<f64>,
}

/// The quantities of handout A19 / report item 8.
pub fn polar_quantities() -> Vec<PolarQuantity> {
    vec![
        PolarQuantity {
            key: "cl",
            label: "CL",
            value: |p| Some(p.cl),
        },
        PolarQuantity {
            key: "cd",
            label: "CD",
            value: |p| Some(p.cd),
        },
        PolarQuantity {
            key: "cm",
            label: "Cm",
            value: |p| Some(p.cm),
        },
        PolarQuantity {
            key: "lift_to_drag",
            label: "L/D",
            value: |p| Some(p.lift_to_drag),
        },
        PolarQuantity {
            key: "drag",
            label: "drag [lbf]",
            value: |p| p.drag_lbf,
        },
        PolarQuantity {
            key: "power",
            label: "power required [ft-lbf/s]",
            value: |p| p.power_ft_lbf_s,
        },
        PolarQuantity {
            key: "static_margin",
            label: "static margin [fraction of chord]",
            value: |p| Some(p.static_margin),
        },
        PolarQuantity {
            key: "glide_ratio",
            label: "no-wind glide ratio",
            value: |p| Some(p.glide_ratio),
        },
        PolarQuantity {
            key: "sink_rate",
            label: "sink rate [ft/s]",
            value: |p| p.sink_rate_ft_s,
        },
        PolarQuantity {
            key: "cm_alpha",
            label: "pitch stability Cm_alpha [1/rad]",
            value: |p| Some(p.cm_alpha),
        },
        PolarQuantity {
            key: "cl_beta",
            label: "roll stability Cl_beta [1/rad]",
            value: |p| Some(p.cl_beta),
        },
        PolarQuantity {
            key: "cn_beta",
            label: "yaw stability Cn_beta [1/rad]",
            value: |p| Some(p.cn_beta),
        },
    ]
}

/// One SVG of a quantity against velocity, every report on the same axes with a legend.
pub fn polar_plot_svg(
    reports: &[crate::tools::polar::PolarReport],
    q: &PolarQuantity,
) -> Result<String> {
    let series: Vec<Vec<(f64, f64)>> = reports
        .iter()
        .map(|r| {
            r.points
                .iter()
                .filter_map(|p| Some((p.velocity_ft_s?, (q.value)(p)?)))
                .collect()
        })
        .collect();
    let all = series.iter().flatten();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        return Err(Error::Invalid(format!(
            "plot {}: no point with positive lift",
            q.key
        )));
    }
    let pad = |lo: f64, hi: f64| {
        let d = (hi - lo).abs().max(1e-9 * hi.abs().max(1.0));
        (lo - 0.05 * d, hi + 0.05 * d)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0, y1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{} against velocity", q.label), ("sans-serif", 22))
            .margin(20)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("velocity for lift = weight [ft/s]")
            .y_desc(q.label)
            .draw()
            .map_err(plot_err)?;
        for (k, (r, s)) in reports.iter().zip(&series).enumerate() {
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(LineSeries::new(s.iter().copied(), color.stroke_width(2)))
                .map_err(plot_err)?
                .label(r.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// Range and flight time against launch energy (two panels), with the optimum marked.
pub fn sweep_plot_svg(sweep: &crate::tools::competition::Sweep) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let (top, bottom) = root.split_vertically(400);
        let e0 = sweep.points.first().map(|p| p.energy_ft_lbf).unwrap_or(0.0);
        let e1 = sweep
            .points
            .last()
            .map(|p| p.energy_ft_lbf)
            .unwrap_or(20.0)
            .max(e0 + 1e-6);
        let panels: [(
            &DrawingArea<SVGBackend, plotters::coord::Shift>,
            &str,
            fn(&crate::tools::competition::SweepPoint) -> f64,
        ); 2] = [
            (&top, "range [ft]", |p| p.range_ft),
            (&bottom, "flight time [s]", |p| p.flight_time_s),
        ];
        for (area, label, f) in panels {
            let ys: Vec<f64> = sweep.points.iter().map(f).collect();
            let (y0, y1) = ys
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
                    (a.min(y), b.max(y))
                });
            let pad = 0.05 * (y1 - y0).max(1e-6);
            let mut chart = ChartBuilder::on(area)
                .caption(
                    format!("{}: {label} against launch energy", sweep.name),
                    ("sans-serif", 20),
                )
                .margin(15)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(e0..e1, (y0 - pad)..(y1 + pad))
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc("launch kinetic energy [ft-lbf]")
                .y_desc(label)
                .draw()
                .map_err(plot_err)?;
            chart
                .draw_series(LineSeries::new(
                    sweep.points.iter().map(|p| (p.energy_ft_lbf, f(p))),
                    COLORS[0].stroke_width(2),
                ))
                .map_err(plot_err)?;
            let b = sweep.best;
            chart
                .draw_series([EmptyElement::at((b.energy_ft_lbf, f(&b)))
                    + Cross::new((0, 0), 7, COLORS[1].stroke_width(3))
                    + Text::new(
                        format!("best {:.3} ft-lbf", b.energy_ft_lbf),
                        (8, -16),
                        ("sans-serif", 14).into_font().color(&COLORS[1]),
                    )])
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// Histogram of Monte Carlo ranges.
pub fn histogram_svg(title: &str, xlabel: &str, data: &[f64], bins: usize) -> Result<String> {
    let (lo, hi) = data
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let width = ((hi - lo) / bins as f64).max(1e-9);
    let mut counts = vec![0usize; bins];
    for &x in data {
        let k = (((x - lo) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    let top = *counts.iter().max().unwrap_or(&1) as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(lo..(lo + width * bins as f64), 0.0..(top * 1.1))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc(xlabel)
            .y_desc("flights")
            .draw()
            .map_err(plot_err)?;
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &c)| {
                let x0 = lo + k as f64 * width;
                Rectangle::new(
                    [(x0, 0.0), (x0 + width, c as f64)],
                    COLORS[0].mix(0.7).filled(),
                )
            }))
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// A perturbation response (every channel, normalized) with its linear prediction.
pub fn response_plot_svg(
    label: &str,
    p: &crate::linear::crosscheck::Perturbation,
) -> Result<String> {
    let t_end = *p.times.last().unwrap_or(&1.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{label}: nonlinear response (lines), linear prediction (dots)"),
                ("sans-serif", 18),
            )
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, -1.1..1.1)
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("time [s]")
            .y_desc("deviation / largest deviation")
            .draw()
            .map_err(plot_err)?;
        let lam = p.predicted;
        for (k, ch) in p.channels.iter().enumerate() {
            let mx = ch.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            if mx == 0.0 {
                continue;
            }
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    p.times.iter().zip(ch).map(|(&t, &v)| (t, v / mx)),
                    color.stroke_width(2),
                ))
                .map_err(plot_err)?;
            // Linear prediction: the Jacobian's root through the first two samples of the channel.
            let (a0, a1) = (ch[0] / mx, ch[1] / mx);
            let dt = p.times[1] - p.times[0];
            let z = (lam * dt).exp();
            // x_k = Re(c z^k): solve c from x_0 = Re(c), x_1 = Re(c z).
            let c = if lam.im.abs() > 0.0 {
                let im_c = (a0 * z.re - a1) / z.im;
                num_complex::Complex64::new(a0, im_c)
            } else {
                num_complex::Complex64::new(a0, 0.0)
            };
            chart
                .draw_series(p.times.iter().step_by(6).map(|&t| {
                    let v = (c * (lam * t).exp()).re;
                    Circle::new((t, v.clamp(-1.1, 1.1)), 2, color.filled())
                }))
                .map_err(plot_err)?;
        }
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}

/// An optimizer's history: the best objective and the median feasible objective (NaN points
/// left out) against generation; `series` holds (generation, best, median).
pub fn history_plot_svg(title: &str, series: &[(f64, f64, f64)]) -> Result<String> {
    let finite = |v: f64| v.is_finite();
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|p| [p.1, p.2])
        .filter(|v| finite(*v))
        .collect();
    let (y0, y1) = ys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
            (a.min(y), b.max(y))
        });
    let (y0, y1) = if y0.is_finite() { (y0, y1) } else { (0.0, 1.0) };
    let pad = 0.05 * (y1 - y0).max(1e-6);
    let x1 = series.last().map(|p| p.0).unwrap_or(1.0).max(1.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x1, (y0 - pad)..(y1 + pad))
            .map_err(plot_err)?;
        chart
            .configure_mesh()
            .x_desc("generation")
            .y_desc("objective [ft]")
            .draw()
            .map_err(plot_err)?;
        for (k, label) in [(0usize, "best"), (1, "median feasible")] {
            let color = COLORS[k];
            chart
                .draw_series(LineSeries::new(
                    series
                        .iter()
                        .map(|p| (p.0, if k == 0 { p.1 } else { p.2 }))
                        .filter(|p| finite(p.1)),
                    color.stroke_width(2),
                ))
                .map_err(plot_err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
        root.present().map_err(plot_err)?;
    }
    Ok(svg)
}
