//! Model uncertainty of the derivatives: the same design derived under each defensible
//! modelling choice of the lifting line (issue 22 item 5), and the spread of every derivative
//! over them. The choices are those whose effect was measured (README, "Lifting line:
//! modelling choices"): where the trailing legs go, whether their direction includes the
//! rotation, swept or streamwise sections, a vortex core between surfaces.
//!
//! `design` prints the spread beside each lateral derivative; [`worst_case`] lets a caller
//! (the optimizer) require a constraint to hold under every choice.

use serde::Serialize;

use crate::design::derive::{derive_with, DerivativeSet, DesignReport};
use crate::design::file::Design;
use crate::design::lifting_line::{CoreKernel, LiftingLineOptions, SectionModel, WakeModel};
use crate::error::Result;

/// One modelling choice: a name and the options that make it, from a base.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChoice {
    pub name: &'static str,
    pub options: LiftingLineOptions,
}

/// The alternatives to `base` (each changes one choice of the default model):
/// - legs in the body x-y plane (MachUpX `constrain_vortex_sheet`),
/// - legs perpendicular to the local span (glidersim's former constrained wake: they do not
///   follow the sideslip on a flat surface),
/// - leg direction without the rotation term (MachUpX `match_machup_pro`),
/// - streamwise sections (no swept-section model),
/// - a core of 0.03 or 0.3 mean chord between surfaces (the default is 0.08),
/// - Scully's core of 0.05 chord instead of Vatistas' (the default before it).
pub fn model_choices(base: &LiftingLineOptions) -> Vec<ModelChoice> {
    let with = |f: &dyn Fn(&mut LiftingLineOptions)| {
        let mut o = base.clone();
        f(&mut o);
        o
    };
    vec![
        ModelChoice {
            name: "legs in the body x-y plane",
            options: with(&|o| o.wake = WakeModel::BodyPlane),
        },
        ModelChoice {
            name: "legs perpendicular to the span",
            options: with(&|o| o.wake = WakeModel::Constrained),
        },
        ModelChoice {
            name: "leg direction without rotation",
            options: with(&|o| o.wake_rotation = false),
        },
        ModelChoice {
            name: "streamwise sections",
            options: with(&|o| o.section_model = SectionModel::Streamwise),
        },
        ModelChoice {
            name: "core 0.03 chord between surfaces",
            options: with(&|o| o.core_fraction = 0.03),
        },
        ModelChoice {
            name: "core 0.3 chord between surfaces",
            options: with(&|o| o.core_fraction = 0.3),
        },
        ModelChoice {
            name: "Scully's core of 0.05 chord",
            options: with(&|o| {
                o.core_kernel = CoreKernel::Scully;
                o.core_fraction = 0.05;
            }),
        },
    ]
}

/// The spread of one derivative: the default model's value and the extremes over all choices
/// (the default included).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

/// The derivatives `design` reports with their spread.
pub const SPREAD_TERMS: [(&str, fn(&DerivativeSet) -> f64); 10] = [
    ("CS_beta", |x| x.cs_beta),
    ("Cl_beta", |x| x.croll_beta),
    ("Cn_beta", |x| x.cn_beta),
    ("CS_pbar", |x| x.cs_pbar),
    ("Cl_pbar", |x| x.croll_pbar),
    ("Cn_pbar", |x| x.cn_pbar),
    ("CS_rbar", |x| x.cs_rbar),
    ("Cl_rbar", |x| x.croll_rbar),
    ("Cn_rbar", |x| x.cn_rbar),
    ("static_margin", |x| x.static_margin),
];

/// A design derived under the default model and every alternative choice.
#[derive(Debug, Clone)]
pub struct ModelSpread {
    /// `(choice name, report)`, the default model first (named "default").
    pub reports: Vec<(&'static str, DesignReport)>,
}

impl ModelSpread {
    /// Derives `d` under `base` and each of [`model_choices`]`(base)`.
    pub fn derive(d: &Design, base: &LiftingLineOptions) -> Result<Self> {
        let mut reports = vec![("default", derive_with(d, base.clone())?)];
        for c in model_choices(base) {
            reports.push((c.name, derive_with(d, c.options)?));
        }
        Ok(ModelSpread { reports })
    }

    /// The spread of `f` over the choices.
    pub fn spread(&self, f: fn(&DerivativeSet) -> f64) -> Spread {
        let vals: Vec<f64> = self
            .reports
            .iter()
            .map(|(_, r)| f(&r.derivatives))
            .collect();
        Spread {
            value: vals[0],
            min: vals.iter().copied().fold(f64::INFINITY, f64::min),
            max: vals.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// `(name, spread)` of every [`SPREAD_TERMS`] entry.
    pub fn table(&self) -> Vec<(&'static str, Spread)> {
        SPREAD_TERMS
            .iter()
            .map(|(n, f)| (*n, self.spread(*f)))
            .collect()
    }
}

/// The largest violation of a constraint over the choices: `violation(report)` is zero when the
/// constraint holds (e.g. `max(0, 0.05 - Cn_beta)`); a design meets it over the spread when
/// this is zero.
pub fn worst_case(spread: &ModelSpread, violation: impl Fn(&DesignReport) -> f64) -> f64 {
    spread
        .reports
        .iter()
        .map(|(_, r)| violation(r))
        .fold(0.0, f64::max)
}

/// The spread as text: each term's value and its range over the choices, then the choices.
pub fn render_spread(spread: &ModelSpread) -> String {
    let mut out =
        String::from("Model uncertainty (range over the lifting line's modelling choices):\n");
    for (name, s) in spread.table() {
        out += &format!(
            "  {name:14} {:10.5}   [{:10.5}, {:10.5}]\n",
            s.value, s.min, s.max
        );
    }
    let names: Vec<&str> = spread.reports.iter().skip(1).map(|(n, _)| *n).collect();
    out += &format!("  choices: {}\n", names.join("; "));
    out
}
