//! The complete modal analysis of one glider (handout Section IV.A): matrices, modes,
//! approximations, CAP and handling qualities, assembled for output.

use serde::Serialize;

use crate::error::Result;
use crate::linear::approximations::{approximations, Approximation};
use crate::linear::handling::{assess, Cap, HandlingQuality};
use crate::linear::model::{analysis_density, Cm0Convention, DensitySource, LinearModel};
use crate::linear::modes::{lateral, longitudinal, GroupModes, Mode};
use crate::model::aircraft::Glider;

/// A mode with what the later analyses say of it: its closed-form approximation and its
/// MIL-F-8785C level.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeReport {
    #[serde(flatten)]
    pub mode: Mode,
    /// The closed-form approximation beside it, where there is one.
    pub approximation: Option<Approximation>,
    /// MIL-F-8785C Category B level, where assessed.
    pub handling_quality: Option<HandlingQuality>,
}

impl std::ops::Deref for ModeReport {
    type Target = Mode;
    fn deref(&self) -> &Mode {
        &self.mode
    }
}

/// One group's matrices and mode reports.
pub type GroupReport = GroupModes<ModeReport>;

impl GroupReport {
    fn new(
        group: GroupModes,
        approximations: &[Approximation],
        qualities: &[HandlingQuality],
    ) -> Self {
        let modes = group
            .modes
            .into_iter()
            .map(|mode| ModeReport {
                approximation: approximations.iter().find(|a| a.mode == mode.name).cloned(),
                handling_quality: qualities.iter().find(|h| h.mode == mode.name).cloned(),
                mode,
            })
            .collect();
        GroupModes {
            a: group.a,
            b: group.b,
            states: group.states,
            time_scale_per_s: group.time_scale_per_s,
            modes,
            max_residual: group.max_residual,
        }
    }
}

/// Options of `glidersim modes`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModesOptions {
    /// Gravity [ft/s^2] (the course's published results used 32.17).
    pub gravity: f64,
    /// Density [slug/ft^3]; none takes the file's analysis density.
    pub density: Option<f64>,
    pub cm0: Cm0Convention,
}

impl Default for ModesOptions {
    fn default() -> Self {
        ModesOptions {
            gravity: crate::model::G_STANDARD,
            density: None,
            cm0: Cm0Convention::File,
        }
    }
}

/// Everything `glidersim modes` reports for one file.
#[derive(Debug, Clone, Serialize)]
pub struct ModalAnalysis {
    pub name: String,
    pub file: String,
    #[serde(rename = "V0_ft_s")]
    pub v0_ft_s: f64,
    pub density: DensitySource,
    pub gravity_ft_s2: f64,
    pub cm0_convention: Cm0Convention,
    pub model: LinearModel,
    pub cap: Option<Cap>,
    pub longitudinal: GroupReport,
    pub lateral: GroupReport,
}

/// Run the analysis.
pub fn analyze(glider: &Glider, opts: &ModesOptions) -> Result<ModalAnalysis> {
    if !(opts.gravity.is_finite() && opts.gravity > 0.0) {
        return Err(crate::error::Error::out_of_range(
            crate::error::Parameter::Gravity,
            opts.gravity,
            "must be positive",
        ));
    }
    let density = analysis_density(glider, opts.density)?;
    let model = LinearModel::course(glider, density.density, opts.gravity, opts.cm0)?;
    analyze_model(glider, &model, density, opts)
}

/// Run the analysis on a given linear model (any reference condition).
pub fn analyze_model(
    glider: &Glider,
    model: &LinearModel,
    density: DensitySource,
    opts: &ModesOptions,
) -> Result<ModalAnalysis> {
    let long = longitudinal(model)?;
    let lat = lateral(model)?;
    let approx = approximations(model, &long, &lat);
    let (cap, hq) = assess(model, &long, &lat);
    Ok(ModalAnalysis {
        name: glider.name.clone(),
        file: glider.file.display().to_string(),
        v0_ft_s: model.reference.airspeed,
        density,
        gravity_ft_s2: opts.gravity,
        cm0_convention: opts.cm0,
        model: *model,
        cap,
        longitudinal: GroupReport::new(long, &approx, &hq),
        lateral: GroupReport::new(lat, &approx, &hq),
    })
}

fn fmt_opt(x: Option<f64>, unit: &str) -> String {
    match x {
        Some(v) => format!("{v:.6} {unit}"),
        None => "n/a".into(),
    }
}

fn matrix_text(title: &str, m: &[[f64; 6]; 6], states: &[&str; 6]) -> String {
    let mut s = format!("  {title}\n           ");
    for st in states {
        s += &format!("{st:>14}");
    }
    s += "\n";
    for (row, st) in m.iter().zip(states) {
        s += &format!("    {st:>6} ");
        for x in row {
            s += &format!("{x:>14.6e}");
        }
        s += "\n";
    }
    s
}

impl ModalAnalysis {
    /// The clearly labelled text report.
    pub fn render_text(&self) -> String {
        let mut s = format!(
            "glidersim modes: {} ({})\n  reference: V0 = {:.6} ft/s, density {:.7} slug/ft^3 ({}), g = {} ft/s^2, Cm0 in A31: {}\n",
            self.name,
            self.file,
            self.v0_ft_s,
            self.density.density,
            self.density.source,
            self.gravity_ft_s2,
            match self.cm0_convention {
                crate::linear::model::Cm0Convention::File => "the file's Cm.0",
                crate::linear::model::Cm0Convention::Zero => "zero (trim)",
            }
        );
        for (title, g) in [
            ("LONGITUDINAL", &self.longitudinal),
            ("LATERAL", &self.lateral),
        ] {
            s += &format!(
                "\n{title} (dimensional eigenvalue = dimensionless x {:.6} 1/s; max residual {:.2e})\n",
                g.time_scale_per_s, g.max_residual
            );
            s += &matrix_text("[A]", &g.a, &g.states);
            s += &matrix_text("[B]", &g.b, &g.states);
            for m in &g.modes {
                s += &format!("\n  {} ({:?}): {}\n", m.label, m.character, m.identified_by);
                for (r, vector) in m.roots.iter().zip(&m.eigenvectors) {
                    s += &format!(
                        "    eigenvalue {:+.8e} {:+.8e}i (dimensionless), {:+.8e} {:+.8e}i 1/s\n",
                        r.eigenvalue.re,
                        r.eigenvalue.im,
                        r.eigenvalue_per_s.re,
                        r.eigenvalue_per_s.im
                    );
                    s += &format!(
                        "      eigenvector (scaled by {}; phase relative to {}):\n",
                        r.reference_component, r.reference_component
                    );
                    for c in vector {
                        s += &format!(
                            "        {:>6} {:+.6e} {:+.6e}i   amplitude {:.6e}  phase {:+9.3} deg\n",
                            c.state, c.re, c.im, c.amplitude, c.phase_deg
                        );
                    }
                }
                if m.character == crate::linear::modes::Character::Neutral {
                    continue;
                }
                let p = &m.properties;
                s += &format!(
                    "    damping rate          {:.6} 1/s\n",
                    p.damping_rate_per_s
                );
                if let Some(t) = p.time_to_99_percent_s {
                    s += &format!("    99% damping time      {t:.6} s\n");
                }
                if let Some(t) = p.doubling_time_s {
                    s += &format!("    doubling time         {t:.6} s\n");
                }
                s += &format!(
                    "    damped frequency      {}\n",
                    fmt_opt(p.damped_frequency_rad_s, "rad/s")
                );
                s += &format!("    period                {}\n", fmt_opt(p.period_s, "s"));
                s += &format!(
                    "    natural frequency     {}\n",
                    fmt_opt(m.natural_frequency_rad_s, "rad/s")
                );
                s += &format!(
                    "    damping ratio         {}\n",
                    match m.damping_ratio {
                        Some(z) => format!("{z:.6}"),
                        None if m.character == crate::linear::modes::Character::Overdamped =>
                            "n/a (overdamped: two real roots)".into(),
                        None => "n/a".into(),
                    }
                );
                if m.character == crate::linear::modes::Character::Overdamped {
                    s +=
                        "    (two real roots: the scalar properties above are the slower root's)\n";
                }
                if let Some(a) = &m.approximation {
                    s += &format!("    approximation: {}\n", a.formula);
                    let e = &a.percent_error;
                    s += &format!(
                        "      damping rate {:.6} 1/s ({}), damped frequency {} ({})\n",
                        a.properties.damping_rate_per_s,
                        fmt_opt(e.damping_rate, "% error"),
                        fmt_opt(a.properties.damped_frequency_rad_s, "rad/s"),
                        fmt_opt(e.damped_frequency, "% error"),
                    );
                }
                if let Some(h) = &m.handling_quality {
                    s += &format!(
                        "    handling quality (MIL-F-8785C, Category B): {}\n",
                        match h.level {
                            Some(l) => crate::linear::handling::level_name(l),
                            None => "not assessed".into(),
                        }
                    );
                    for c in &h.criteria {
                        s += &format!("      {}: {}\n", c.criterion, c.note);
                    }
                }
            }
        }
        if let Some(c) = &self.cap {
            s += &format!(
                "\nCAP = {:.6} 1/s^2 (omega_n,sp = {:.6} rad/s, n/alpha = {:.6}; {})\n",
                c.cap_per_s2, c.natural_frequency_rad_s, c.n_alpha, c.note
            );
        }
        s
    }
}
