//! The modes: dimensional eigenvalues (item 11), the control anticipation parameter
//! (item 12) and the handling qualities of Table 1 (item 13).

use super::doc::{header2, rows2, Doc};
use super::format::{fixed, legend, opt, sig};
use crate::error::Result;
use crate::io::plot;
use crate::linear::{ModalAnalysis, ModeName, ModeReport};
use crate::tools::{GliderData, Report, Role};

fn level_text(level: Option<u8>) -> String {
    match level {
        Some(l) if l <= 3 => format!("Level {l}"),
        Some(_) => "worse than Level 3".into(),
        None => "not assessed".into(),
    }
}

/// The five modes of the handout, in its order, and the name of each row.
const HANDOUT_MODES: [(&str, ModeName); 5] = [
    ("Short-Period", ModeName::ShortPeriod),
    ("Phugoid", ModeName::Phugoid),
    ("Roll", ModeName::Roll),
    ("Spiral", ModeName::Spiral),
    ("Dutch Roll", ModeName::DutchRoll),
];

/// The mode of that name, or the coupled roll-spiral mode standing in for roll or spiral.
fn find_mode(a: &ModalAnalysis, name: ModeName) -> Option<&ModeReport> {
    let all = || a.longitudinal.modes.iter().chain(&a.lateral.modes);
    all().find(|m| m.name == name).or_else(|| {
        matches!(name, ModeName::Roll | ModeName::Spiral)
            .then(|| all().find(|m| m.name == ModeName::RollSpiral))
            .flatten()
    })
}

fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        sig(re, 5)
    } else {
        format!(
            "{} {} {}i",
            sig(re, 5),
            if im < 0.0 { "-" } else { "+" },
            sig(im.abs(), 5)
        )
    }
}

fn named_modes(r: &Report) -> Vec<ModalAnalysis> {
    r.gliders()
        .iter()
        .filter_map(|g| {
            g.modes.as_ref().ok().map(|m| ModalAnalysis {
                name: legend(g),
                ..m.clone()
            })
        })
        .collect()
}

pub(super) fn eigenvalues(doc: &mut Doc, r: &Report) -> Result<()> {
    doc.section("11. Dimensional eigenvalues");
    for g in r.gliders() {
        if let Err(e) = &g.modes {
            doc.para(format!("{}: no modal analysis: {e}", g.role.label()));
        }
    }
    let analyses = named_modes(r);
    if analyses.is_empty() {
        return Ok(());
    }
    doc.para("The course's linearized model about its reference condition (level flight at CL0, V0 = sqrt(2 W / (rho S CL0)), the file's Cm0), solved as the generalized eigenproblem A x = lambda B x; dimensional eigenvalues [1/s].");
    doc.figure(
        "eigenvalues.svg",
        plot::eigenvalue_plot_svg(&analyses)?,
        "Dimensional eigenvalues of the short period, phugoid, roll, spiral and Dutch roll, both gliders",
    );
    let rows = mode_rows(r);
    doc.table(
        "Modes of both gliders (damping rate sigma = -Re lambda of the pair, or of the slower root of an overdamped mode)",
        &[
            "mode",
            "glider",
            "eigenvalues [1/s]",
            "damping rate [1/s]",
            "time [s]",
            "damped frequency [rad/s]",
            "period [s]",
            "damping ratio",
            "natural frequency [rad/s]",
        ],
        rows,
    );
    Ok(())
}

/// One row per mode of the handout and glider: its eigenvalues and their properties.
fn mode_rows(r: &Report) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for (row_name, name) in HANDOUT_MODES {
        for g in r.gliders() {
            let Ok(a) = &g.modes else { continue };
            let Some(m) = find_mode(a, name) else {
                rows.push(vec![
                    row_name.into(),
                    g.role.label().into(),
                    "not found".into(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                ]);
                continue;
            };
            let p = &m.properties;
            let lambdas = m
                .eigenvalues_per_s
                .iter()
                .filter(|l| l.im >= 0.0)
                .map(|l| {
                    if l.im > 0.0 {
                        format!("{} +/- {}i", sig(l.re, 5), sig(l.im, 5))
                    } else {
                        complex(l.re, 0.0)
                    }
                })
                .collect::<Vec<_>>()
                .join(", ");
            let time = match (p.time_to_99_percent_s, p.doubling_time_s) {
                (Some(t), _) => format!("{} (99% damping)", sig(t, 4)),
                (None, Some(t)) => format!("{} (doubling)", sig(t, 4)),
                _ => "n/a".into(),
            };
            rows.push(vec![
                if m.name == name {
                    row_name.to_string()
                } else {
                    format!("{row_name} ({})", m.label)
                },
                g.role.label().into(),
                lambdas,
                sig(p.damping_rate_per_s, 5),
                time,
                opt(p.damped_frequency_rad_s, |x| sig(x, 5)),
                opt(p.period_s, |x| sig(x, 5)),
                opt(m.damping_ratio, |x| sig(x, 4)),
                opt(m.natural_frequency_rad_s, |x| sig(x, 5)),
            ]);
        }
    }
    rows
}

pub(super) fn cap(doc: &mut Doc, r: &Report) {
    doc.section("12. Control anticipation parameter");
    doc.para("CAP = omega_n,sp^2 / (n/alpha), n/alpha = CL_alpha / CL0 [g/rad] (handout A15); MIL-F-8785C Category B: Level 1 from 0.085 to 3.6 1/s^2, Level 2 from 0.038 to 10.");
    let c = |f: fn(&crate::linear::Cap) -> String| {
        move |g: &GliderData| match g.modes.as_ref().ok().and_then(|m| m.cap.as_ref()) {
            Some(c) => f(c),
            None => "n/a".into(),
        }
    };
    let cap_level = |g: &GliderData| {
        let hq = g.modes.as_ref().ok().and_then(|a| {
            find_mode(a, ModeName::ShortPeriod).and_then(|m| m.handling_quality.clone())
        });
        match hq.and_then(|h| {
            h.criteria
                .into_iter()
                .find(|c| c.criterion.starts_with("CAP"))
        }) {
            Some(c) => level_text(c.level),
            None => "n/a".into(),
        }
    };
    let rows = rows2(
        r,
        &[
            (
                "short-period natural frequency omega_n [rad/s]",
                &c(|c| sig(c.natural_frequency_rad_s, 5)),
            ),
            ("n/alpha [g/rad]", &c(|c| sig(c.n_alpha, 5))),
            ("CAP [1/s^2]", &c(|c| sig(c.cap_per_s2, 5))),
            ("CAP level", &cap_level),
        ],
    );
    doc.table(
        "Control anticipation parameter",
        &header2("quantity", r),
        rows,
    );
    for g in r.gliders() {
        if let Some(c) = g.modes.as_ref().ok().and_then(|m| m.cap.as_ref()) {
            doc.para(format!("{}: {}.", g.role.label(), c.note));
        }
    }
}

pub(super) fn handling(doc: &mut Doc, r: &Report) {
    doc.section("13. Handling qualities (Table 1)");
    let head = |g: &GliderData| {
        let who = match g.role {
            Role::Baseline => "Baseline Glider",
            Role::NewGlider => "New Glider",
        };
        match &g.modes {
            Ok(m) => format!("{who} at Trim (V = {} ft/s)", fixed(m.v0_ft_s, 2)),
            Err(_) => format!("{who} at Trim (no modal analysis)"),
        }
    };
    let [hb, hn] = r.gliders().map(head);
    let quality = |g: &GliderData, name: ModeName| {
        g.modes
            .as_ref()
            .ok()
            .and_then(|a| find_mode(a, name))
            .map(|m| m.handling_quality.clone())
    };
    let rows = HANDOUT_MODES
        .iter()
        .map(|(row_name, name)| {
            let mut row = vec![row_name.to_string()];
            for g in r.gliders() {
                row.push(match quality(g, *name) {
                    Some(Some(h)) => level_text(h.level),
                    Some(None) => "not assessed".into(),
                    None => "mode not found".into(),
                });
            }
            row
        })
        .collect();
    doc.table(
        "Table 1 Handling qualities of both gliders for Category B flight phases (MIL-F-8785C, Class I)",
        &["Mode", &hb, &hn],
        rows,
    );
    let mut rows = Vec::new();
    for (row_name, name) in HANDOUT_MODES {
        for g in r.gliders() {
            let Some(Some(h)) = quality(g, name) else {
                continue;
            };
            for c in &h.criteria {
                rows.push(vec![
                    row_name.to_string(),
                    g.role.label().to_string(),
                    c.criterion.clone(),
                    c.note.clone(),
                    match c.level {
                        Some(_) => level_text(c.level),
                        None => "does not apply".into(),
                    },
                ]);
            }
        }
    }
    doc.table(
        "The criteria behind Table 1: each mode's level is the worst of its criteria",
        &["mode", "glider", "criterion", "value", "level"],
        rows,
    );
}
