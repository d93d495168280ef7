//! The competition flights with their trajectory figures, and the energy sweeps.

use super::doc::{header2, rows2, Doc};
use super::format::{fixed, legend, opt, sig, yes_no};
use crate::error::Result;
use crate::io::plot;
use crate::tools::{GliderData, Report, Role};

fn file_key(role: Role) -> &'static str {
    match role {
        Role::Baseline => "baseline",
        Role::NewGlider => "new_glider",
    }
}

pub(super) fn flights(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("Competition flights");
    doc.para("The competition launch (50 ft platform, 0 deg angle of attack and elevation) at each file's launch energy (else the 20 ft-lbf rule maximum), flown by the 6-DOF model to ground contact in calm air.");
    let f = |x: fn(&crate::tools::CompetitionRun) -> String| {
        move |g: &GliderData| match &g.flight {
            Ok(run) => x(run),
            Err(_) => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            ("launch energy [ft-lbf]", &f(|c| fixed(c.energy.energy, 4))),
            (
                "energy from",
                &f(|c| match c.energy.source {
                    crate::sim::EnergySource::File => "the file".into(),
                    crate::sim::EnergySource::RuleMaximum => "the 20 ft-lbf rule maximum".into(),
                    crate::sim::EnergySource::Given => "given".into(),
                }),
            ),
            (
                "launch airspeed [ft/s]",
                &f(|c| fixed(c.summary.launch_airspeed_ft_s, 3)),
            ),
            ("range [ft]", &f(|c| fixed(c.summary.range_ft, 2))),
            ("downrange [ft]", &f(|c| fixed(c.summary.downrange_ft, 2))),
            ("crossrange [ft]", &f(|c| fixed(c.summary.crossrange_ft, 2))),
            ("flight time [s]", &f(|c| fixed(c.summary.flight_time_s, 2))),
            (
                "highest point above ground [ft]",
                &f(|c| fixed(c.summary.max_height_agl_ft, 2)),
            ),
            (
                "lowest airspeed [ft/s]",
                &f(|c| fixed(c.summary.min_airspeed_ft_s, 3)),
            ),
            (
                "largest angle of attack [deg]",
                &f(|c| fixed(c.summary.max_alpha_deg, 2)),
            ),
            ("stalled", &f(|c| yes_no(c.summary.stalled))),
            ("looped (flew backwards)", &f(|c| yes_no(c.looped))),
        ],
    );
    doc.table("Competition flights", &header2("quantity", r), rows);
    let runs = trajectory_runs(doc, r);
    if runs.is_empty() {
        return Ok(());
    }
    for (file, svg) in plot::trajectory_plots_svg(&runs)? {
        let what = match file.trim_end_matches(".svg") {
            "height_downrange" => "Height above ground against downrange".to_string(),
            "top_view" => "Top view: crossrange against downrange".to_string(),
            other => format!("{} against time", other.replace('_', " ")),
        };
        doc.figure(&file, svg, &format!("{what}, the competition flights"));
    }
    Ok(())
}

/// The flights drawn on the trajectory figures: each glider's competition flight and its
/// flight at the sweep's robust energy; what failed or stalls is said in the text.
fn trajectory_runs<'a>(doc: &mut Doc, r: &'a Report) -> Vec<plot::TrajectoryRun<'a>> {
    let mut runs = Vec::new();
    for g in r.gliders() {
        match &g.flight {
            Ok(c) => {
                if c.summary.stalled || c.looped {
                    doc.para(format!(
                        "{}: the flight at {} ft-lbf stalls or loops; the energy sweep below finds the energy of the longest clean flight.",
                        g.role.label(),
                        fixed(c.energy.energy, 3)
                    ));
                }
                runs.push(plot::TrajectoryRun {
                    label: format!("{} ({} ft-lbf)", legend(g), fixed(c.energy.energy, 2)),
                    samples: &c.samples,
                    ground_altitude_ft: g.glider.simulation.ground_altitude,
                });
                match &g.robust_flight {
                    Some(Ok(rc)) => {
                        doc.para(format!(
                            "{}: at the sweep's robust energy {} ft-lbf it flies {} ft in {} s{} (drawn in the figures below too).",
                            g.role.label(),
                            fixed(rc.energy.energy, 3),
                            fixed(rc.summary.range_ft, 2),
                            fixed(rc.summary.flight_time_s, 2),
                            if rc.summary.stalled || rc.looped {
                                ", stalling or looping"
                            } else {
                                " without stalling"
                            }
                        ));
                        runs.push(plot::TrajectoryRun {
                            label: format!(
                                "{} (robust {} ft-lbf)",
                                legend(g),
                                fixed(rc.energy.energy, 2)
                            ),
                            samples: &rc.samples,
                            ground_altitude_ft: g.glider.simulation.ground_altitude,
                        });
                    }
                    Some(Err(e)) => doc.para(format!(
                        "{}: the flight at the sweep's robust energy failed: {e}",
                        g.role.label()
                    )),
                    None => {
                        if matches!(&g.sweep, Ok(sw) if sw.robust.is_none()) {
                            doc.para(format!(
                                "{}: no energy of the sweep flies clean (every one stalls or loops), so no robust energy is recommended.",
                                g.role.label()
                            ));
                        }
                    }
                }
            }
            Err(e) => doc.para(format!(
                "{}: the competition flight failed: {e}",
                g.role.label()
            )),
        }
    }
    runs
}

pub(super) fn sweeps(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("Energy sweep");
    let s = r.options.sweep;
    doc.para(format!(
        "Range against launch energy on the grid {} to {} ft-lbf by {}, the best energy refined by golden section to {} ft-lbf; the cliff is where the flight starts to stall or loop, and the robust energy keeps the margin below it.",
        fixed(s.grid.0, 2), fixed(s.grid.1, 2), fixed(s.grid.2, 2), sig(s.tol, 2)
    ));
    let w = |x: fn(&crate::tools::Sweep) -> String| {
        move |g: &GliderData| match &g.sweep {
            Ok(s) => x(s),
            Err(_) => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            (
                "best energy [ft-lbf]",
                &w(|s| fixed(s.best.energy_ft_lbf, 4)),
            ),
            ("best range [ft]", &w(|s| fixed(s.best.range_ft, 2))),
            (
                "flight time at best [s]",
                &w(|s| fixed(s.best.flight_time_s, 2)),
            ),
            (
                "cliff: first stalling energy [ft-lbf]",
                &w(|s| opt(s.cliff.map(|c| c.energy_ft_lbf), |x| fixed(x, 4))),
            ),
            (
                "cliff: last clean energy [ft-lbf]",
                &w(|s| opt(s.cliff.map(|c| c.last_clean_ft_lbf), |x| fixed(x, 4))),
            ),
            (
                "robust energy [ft-lbf]",
                &w(|s| match s.robust {
                    Some(p) => fixed(p.energy_ft_lbf, 4),
                    None => "none: no energy flies clean".into(),
                }),
            ),
            (
                "robust range [ft]",
                &w(|s| opt(s.robust.map(|p| p.range_ft), |x| fixed(x, 2))),
            ),
            ("flights flown", &w(|s| s.flights.to_string())),
            ("failed flights", &w(|s| s.failures.len().to_string())),
        ],
    );
    doc.table("Energy sweep", &header2("quantity", r), rows);
    for g in r.gliders() {
        match &g.sweep {
            Ok(sw) => {
                if let Some(w) = &sw.warning {
                    doc.para(format!("{}: {w}", g.role.label()));
                }
                let named = crate::tools::Sweep {
                    name: format!("{}: {}", g.role.label(), sw.name),
                    ..sw.clone()
                };
                doc.figure(
                    &format!("sweep_{}.svg", file_key(g.role)),
                    plot::sweep_plot_svg(&named)?,
                    &format!(
                        "{}: range and flight time against launch energy",
                        g.role.label()
                    ),
                );
            }
            Err(e) => doc.para(format!("{}: the sweep failed: {e}", g.role.label())),
        }
    }
    Ok(())
}
