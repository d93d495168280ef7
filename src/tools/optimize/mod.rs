//! Design optimization: a seeded, parallel differential evolution of our own ([`de`]), the
//! launch-energy search ([`energy`]) and the glider problem they solve (maximize the simulated
//! competition range under every rule and the stability constraints the user sets).
//!
//! The variables carry the rules where a rule is a bound: the wing's size is its aspect ratio
//! as a share of its Eq. 1 limit (the limit does not depend on the span: the wing's weight grows
//! with it), the tube runs from the aftmost tail root to a share of what the 6 ft rule leaves
//! beyond the wing root, the energy is at most 20 ft-lbf. The static margin is a variable
//! between its floor and ceiling, and the ballast slides along the tube to give it
//! ([`crate::design::balance_for_margin`]): the margin floor, active at the best designs, is
//! then a bound too. A search meets those rules at a bound, where the midpoint repair of the
//! evolution converges, instead of on a constraint surface it can only approach.

mod cma;
pub mod de;
pub mod energy;

pub use de::{
    better, differential_evolution, Control, DeOptions, DeResult, Generation, Problem, Scored,
    StopReason,
};
pub use energy::{
    energy_search, highest_clean_energy, highest_clean_energy_near, EnergyChoice, CLIFF_TOLERANCE,
    MIN_SEARCH_ENERGY, PROBE_HORIZON_S,
};

use serde::Serialize;

use crate::design::{
    balance_for_margin, check_rules, derive_balanced, derive_with, design_steps, margin_line,
    mass_properties, planform_area, structural_checks, tail_indices, Airfoil, Ballast, Design,
    DesignPoint, DesignReport, DesignRule, LiftingLineOptions, Section, Side, StepTargets, Surface,
    Tube, MAX_TUBE_LENGTH,
};
use crate::error::{Error, Parameter, Result};
use crate::linear::{analyze, ModeName, ModesOptions};
use crate::model::Glider;
use crate::sim::{competition_flight, FlightOptions, Method, MAX_LAUNCH_ENERGY};
use crate::tools::competition::{montecarlo, percentile};

// ---------------------------------------------------------------------------------------------
// The glider problem
// ---------------------------------------------------------------------------------------------

/// What the optimizer maximizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Objective {
    /// The calm-air competition range at the highest launch energy that does not stall: 20
    /// ft-lbf when the design flies there, else the clean edge of its stall cliff to
    /// [`CLIFF_TOLERANCE`] ([`highest_clean_energy`]). Resolving the energy per candidate
    /// turns the cliff into a fold: a change that makes a design stall at 20 ft-lbf costs it
    /// the range lost down to its new cliff, not all of it.
    Range,
    /// The range at the best energy below the stall cliff backed off by `backoff_ft_lbf`,
    /// found per candidate by [`energy_search`] (0: the best energy).
    Backoff { backoff_ft_lbf: f64 },
    /// A low percentile of the range through seeded gusts at the energy variable (the same
    /// `runs` gust fields for every candidate).
    Gusts {
        runs: usize,
        percentile: f64,
        seed: u64,
    },
}

/// Stability constraints.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// Static margin range -Cm_alpha/CL_alpha.
    pub static_margin_min: f64,
    pub static_margin_max: f64,
    /// A divergent spiral may not double faster than this [s].
    pub spiral_doubling_min_s: f64,
    /// Smallest yaw stability derivative Cn_beta [1/rad]: weathercock stability (the
    /// handout's design step A9 targets 0.10; without a floor the search traded it away).
    pub cn_beta_min: f64,
    /// Short period, phugoid, Dutch roll and roll must be convergent.
    pub convergent_modes: bool,
    /// The static-margin floor, the Cn_beta floor and the spiral doubling time must also hold
    /// under every modelling choice of the lifting line (`design::ModelSpread`), checked on
    /// each candidate that meets them with the default model (about seven derivations more).
    pub over_model_spread: bool,
}

impl Default for Stability {
    fn default() -> Self {
        Stability {
            static_margin_min: 0.05,
            static_margin_max: 0.40,
            spiral_doubling_min_s: 10.0,
            cn_beta_min: 0.0,
            convergent_modes: true,
            over_model_spread: false,
        }
    }
}

/// One design variable and where each of its bounds comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Variable {
    pub name: &'static str,
    pub unit: &'static str,
    pub lower: f64,
    pub upper: f64,
    /// Why the lower bound is where it is: a rule of the handout (section named) or a stated
    /// physical or search limit.
    pub lower_reason: &'static str,
    pub upper_reason: &'static str,
}

const fn var(
    name: &'static str,
    unit: &'static str,
    (lower, lower_reason): (f64, &'static str),
    (upper, upper_reason): (f64, &'static str),
) -> Variable {
    Variable {
        name,
        unit,
        lower,
        upper,
        lower_reason,
        upper_reason,
    }
}

/// How far inside its limits the washer is balanced [static margin]: the balance meets its
/// target to rounding (1e-16 to 1e-14 measured on 24 random designs, test
/// `designs_balanced_onto_the_margin_floor_meet_it`; within 1e-6 asserted by
/// `the_balanced_ballast_gives_its_static_margin_when_derived`), so a design balanced onto the
/// floor itself lands on either side of it, and the half below it ranked as infeasible (the
/// best known design re-encoded: 2.9e-15 below the floor, so a warm start from it was dropped).
pub const MARGIN_INSET: f64 = 1e-6;

const SEARCH: &str = "search range, not a rule (`active` reports a design that ends on it)";
const FIN_CHORD_FLOOR: &str = "search range, not a rule: no structural rule applies to the fin \
     (Eq. 1 is the wing's and the tail's), and searches have ended on it";
const NO_INVERSE_TAPER: &str = "search range, not a rule: no inverse taper";
const AIRFOILS: &str = "NACA 2412 or 0012 only (I.B): the variable picks one";
const TAIL_X_AFT: &str =
    "rule: the tube (at most 6 ft, I.A) joins this root and the wing's at the origin (I.B)";
const TAIL_X_FORE: &str = "search range, not a rule: behind a 1.2 ft wing chord";

/// The design variables: a two-section main wing, a one-section tail and fin, tube, ballast
/// size, airfoils (a value below 0.5 is NACA 0012, else 2412) and the static margin (the
/// ballast's place on the tube is solved for it); [`ENERGY_VARIABLE`] follows for the gust
/// objective.
pub const VARIABLES: [Variable; 27] = [
    var(
        "wing aspect ratio / its Eq. 1 limit",
        "",
        (0.2, "search range, not a rule (the baseline has 0.26)"),
        (1.0, "rule: Eq. 1 structural limit of the main wing (I.B)"),
    ),
    var(
        "wing inner section share of the semispan",
        "",
        (
            0.1,
            "search range: a section at least a tenth of the semispan",
        ),
        (
            0.9,
            "search range: a section at least a tenth of the semispan",
        ),
    ),
    var(
        "wing area / the foam the tail and fin leave",
        "",
        (0.05, "search range, not a rule"),
        (1.0, "rule: all surfaces from one 9 ft^2 foam sheet (I.A)"),
    ),
    var(
        "wing break chord / root chord",
        "",
        (0.3, SEARCH),
        (1.0, NO_INVERSE_TAPER),
    ),
    var(
        "wing tip chord / break chord",
        "",
        (0.3, SEARCH),
        (1.0, NO_INVERSE_TAPER),
    ),
    var(
        "wing twist at the break",
        "deg",
        (-6.0, SEARCH),
        (4.0, SEARCH),
    ),
    var(
        "wing twist at the tip",
        "deg",
        (-8.0, SEARCH),
        (4.0, SEARCH),
    ),
    var("wing inner dihedral", "deg", (0.0, SEARCH), (20.0, SEARCH)),
    var("wing outer dihedral", "deg", (0.0, SEARCH), (30.0, SEARCH)),
    var("wing inner sweep", "deg", (-10.0, SEARCH), (15.0, SEARCH)),
    var("wing outer sweep", "deg", (-10.0, SEARCH), (25.0, SEARCH)),
    var("wing mounting angle", "deg", (-2.0, SEARCH), (10.0, SEARCH)),
    var(
        "wing airfoil (<0.5: NACA 0012, else 2412)",
        "",
        (0.0, AIRFOILS),
        (1.0, AIRFOILS),
    ),
    var("tail semispan", "ft", (0.3, SEARCH), (2.5, SEARCH)),
    var("tail root chord", "ft", (0.15, SEARCH), (1.0, SEARCH)),
    var(
        "tail taper ratio",
        "",
        (0.3, SEARCH),
        (1.0, NO_INVERSE_TAPER),
    ),
    var(
        "tail root quarter chord x",
        "ft",
        (-MAX_TUBE_LENGTH, TAIL_X_AFT),
        (-1.0, TAIL_X_FORE),
    ),
    var("tail mounting angle", "deg", (-6.0, SEARCH), (8.0, SEARCH)),
    var(
        "tail airfoil (<0.5: NACA 0012, else 2412)",
        "",
        (0.0, AIRFOILS),
        (1.0, AIRFOILS),
    ),
    var("fin span", "ft", (0.2, SEARCH), (2.0, SEARCH)),
    var(
        "fin root chord",
        "ft",
        (0.15, FIN_CHORD_FLOOR),
        (1.0, SEARCH),
    ),
    var(
        "fin taper ratio",
        "",
        (0.3, SEARCH),
        (1.0, NO_INVERSE_TAPER),
    ),
    var(
        "fin root quarter chord x",
        "ft",
        (-MAX_TUBE_LENGTH, TAIL_X_AFT),
        (-1.0, TAIL_X_FORE),
    ),
    var(
        "tube beyond the wing root: share of what the 6 ft rule leaves",
        "",
        (
            0.0,
            "rule: the tube reaches the wing's root quarter chord (joins, I.B)",
        ),
        (1.0, "rule: tube at most 6 ft (I.A)"),
    ),
    var(
        "ballast outer diameter",
        "ft",
        (0.07, "rule: above the 3/4 in bore (I.A; 0.84 in)"),
        (0.4, SEARCH),
    ),
    var(
        "ballast thickness",
        "ft",
        (0.003, "physical: a washer at least 0.036 in thick"),
        (0.25, SEARCH),
    ),
    var(
        "static margin: share from its floor to its ceiling (the ballast slides to it)",
        "",
        (
            0.0,
            "constraint: the smallest static margin allowed (Stability)",
        ),
        (
            1.0,
            "constraint: the largest static margin allowed (Stability)",
        ),
    ),
];
/// Index of the launch-energy variable (after [`VARIABLES`]).
pub const ENERGY_VARIABLE: Variable = var(
    "launch energy",
    "ft-lbf",
    (
        MIN_SEARCH_ENERGY,
        "the energy search's lowest (physical: below it the launch barely flies)",
    ),
    (MAX_LAUNCH_ENERGY, "rule: at most 20 ft-lbf (I.C)"),
);

fn airfoil(x: f64) -> Airfoil {
    if x < 0.5 {
        Airfoil::Naca0012
    } else {
        Airfoil::Naca2412
    }
}

fn section(
    span: f64,
    c0: f64,
    c1: f64,
    t0: f64,
    t1: f64,
    sweep: f64,
    dih: f64,
    a: Airfoil,
) -> Section {
    Section {
        span,
        root_chord: c0,
        tip_chord: c1,
        sweep: sweep.to_radians(),
        dihedral: dih.to_radians(),
        root_twist: t0.to_radians(),
        tip_twist: t1.to_radians(),
        airfoil: a,
    }
}

/// The Eq. 1 limit of a design's main wing (None when its mass properties fail).
fn main_wing_limit(d: &Design) -> Option<f64> {
    let mass = mass_properties(d).ok()?;
    let main = d.surfaces.iter().find(|s| s.is_main)?;
    structural_checks(d, &mass)
        .into_iter()
        .find(|c| c.surface == main.name)
        .map(|c| c.limit)
}

/// Options of the glider optimization.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimizeOptions {
    pub objective: Objective,
    pub stability: Stability,
    pub de: DeOptions,
    /// Lifting-line elements per semispan during the search (the result is re-derived at
    /// `final_elements`).
    pub elements: usize,
    pub final_elements: usize,
    /// Integrator tolerance of the candidates' flights (Dop853 rtol = atol).
    pub rtol: f64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            objective: Objective::Range,
            stability: Stability::default(),
            de: DeOptions::default(),
            // The grid `design` derives with: the search ranks with the model that scores.
            elements: LiftingLineOptions::default().elements_per_semispan,
            final_elements: LiftingLineOptions::default().elements_per_semispan,
            rtol: 1e-6,
        }
    }
}

/// Which lifting-line grid an assessment uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Grid {
    /// The search's: [`OptimizeOptions::elements`] per semispan by the span rule alone (no
    /// floor for swept sections: a candidate costs what a 40-element derivation costs, and the
    /// best range of the shipped optimum and of the former best known design moves by +0.17%
    /// and -0.77% to the final grid; README), and the fin at the tail's share of the count,
    /// not its own 1.4: in the calm, symmetric competition flight the fin carries no load, so
    /// the range moves by at most 4e-5 of itself on five designs (2.5e-7 on the former best
    /// known design) and Cn_beta by at most 2e-6 (0.02% on the baseline; README), and a
    /// derivation costs a third less (24 against 16 ms on the former best known design). The
    /// stability constraints are checked again on the final grid.
    Search,
    /// The written optimum's: [`OptimizeOptions::final_elements`] and the default grid of
    /// `design` (swept main-wing sections resolved to 0.2 chord).
    Final,
}

/// Where a candidate ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// A geometric rule is broken (no aerodynamics computed).
    Rules,
    /// The derivatives could not be computed.
    Derivatives,
    /// A stability constraint is broken (not flown).
    Stability,
    /// The flight failed.
    Flight,
    /// Flown.
    Flown,
}

/// A candidate's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outcome {
    pub stage: Stage,
    pub range_ft: f64,
    pub energy_ft_lbf: f64,
    pub static_margin: f64,
    pub flights: usize,
}

/// The glider design problem on a template design (name, density, ground altitude and, for the
/// baseline member, the surfaces: a main wing, a horizontal tail and a fin).
pub struct GliderProblem {
    pub template: Design,
    pub options: OptimizeOptions,
    /// What blocked the infeasible candidates (see [`GliderProblem::blocked`]).
    blocked: std::sync::Mutex<std::collections::HashMap<String, usize>>,
}

pub use crate::domain::{MAX_EVALUATIONS, MAX_GENERATIONS, MAX_GUST_RUNS, MAX_POPULATION};

/// Check an objective's parameters: a back-off in [0, 20 - 1] ft-lbf (the energy search's
/// range), gust runs in 1..=[`MAX_GUST_RUNS`] and a percentile in [0, 100].
pub fn check_objective(objective: &Objective) -> Result<()> {
    match *objective {
        Objective::Range => Ok(()),
        Objective::Backoff { backoff_ft_lbf } => check_backoff(backoff_ft_lbf),
        Objective::Gusts {
            runs, percentile, ..
        } => {
            if runs == 0 || runs > MAX_GUST_RUNS {
                return Err(Error::out_of_range(
                    Parameter::GustRuns,
                    runs,
                    format!("must be 1..={MAX_GUST_RUNS} (every candidate flies them all)"),
                ));
            }
            if !(percentile.is_finite() && (0.0..=100.0).contains(&percentile)) {
                return Err(Error::out_of_range(
                    Parameter::ObjectivePercentile,
                    percentile,
                    "must be a percentile in [0, 100]",
                ));
            }
            Ok(())
        }
    }
}

/// A back-off below the cliff in [0, 20 - [`MIN_SEARCH_ENERGY`]] ft-lbf.
pub(super) fn check_backoff(backoff: f64) -> Result<()> {
    let max = MAX_LAUNCH_ENERGY - MIN_SEARCH_ENERGY;
    if backoff.is_finite() && (0.0..=max).contains(&backoff) {
        Ok(())
    } else {
        Err(Error::out_of_range(
            Parameter::Backoff,
            crate::design::domains::number(backoff),
            format!(
                "must be in [0, {max}] ft-lbf (an energy below the cliff, within the searched {MIN_SEARCH_ENERGY}..{MAX_LAUNCH_ENERGY} ft-lbf)"
            ),
        ))
    }
}

/// Check a search's size: population 4..=[`MAX_POPULATION`], generations at most
/// [`MAX_GENERATIONS`], and at most [`MAX_EVALUATIONS`] evaluations in all.
pub fn check_search(de: &DeOptions) -> Result<()> {
    if de.population < 4 || de.population > MAX_POPULATION {
        return Err(Error::out_of_range(
            Parameter::Population,
            de.population,
            format!("must be 4..={MAX_POPULATION} candidates per generation"),
        ));
    }
    if de.generations > MAX_GENERATIONS {
        return Err(Error::out_of_range(
            Parameter::Generations,
            de.generations,
            format!("must be at most {MAX_GENERATIONS}"),
        ));
    }
    let evaluations = de.population * (de.generations + 1);
    if evaluations > MAX_EVALUATIONS {
        return Err(Error::out_of_range(
            Parameter::Generations,
            de.generations,
            format!(
                "with a population of {} gives {evaluations} evaluations; at most {MAX_EVALUATIONS} (about half an hour on two cores)",
                de.population
            ),
        ));
    }
    Ok(())
}

/// A stability constraint's value, limit and margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintMargin {
    pub constraint: String,
    pub value: f64,
    pub limit: f64,
    /// Positive inside.
    pub margin: f64,
}

impl GliderProblem {
    pub fn new(template: Design, options: OptimizeOptions) -> Result<Self> {
        if tail_indices(&template).0.is_none() || tail_indices(&template).1.is_none() {
            return Err(Error::Invalid(format!(
                "{}: the template needs a horizontal tail and a fin",
                template.file.display()
            )));
        }
        let st = &options.stability;
        if !st.static_margin_min.is_finite() {
            return Err(Error::out_of_range(
                Parameter::StaticMarginMin,
                st.static_margin_min,
                "must be finite",
            ));
        }
        if !(st.static_margin_max.is_finite() && st.static_margin_max > st.static_margin_min) {
            return Err(Error::out_of_range(
                Parameter::StaticMarginMax,
                st.static_margin_max,
                "must be finite and above the smallest static margin",
            ));
        }
        if !(st.spiral_doubling_min_s > 0.0 && st.spiral_doubling_min_s.is_finite()) {
            return Err(Error::out_of_range(
                Parameter::SpiralDoublingMin,
                st.spiral_doubling_min_s,
                "must be a positive time [s]",
            ));
        }
        if !st.cn_beta_min.is_finite() {
            return Err(Error::out_of_range(
                Parameter::CnBetaMin,
                st.cn_beta_min,
                "must be finite [1/rad]",
            ));
        }
        check_objective(&options.objective)?;
        check_search(&options.de)?;
        let rtol = options.rtol;
        if !(rtol > 0.0 && rtol <= crate::sim::integration::MAX_TOLERANCE) {
            return Err(Error::out_of_range(
                Parameter::RelativeTolerance,
                rtol,
                format!(
                    "must be in (0, {:e}]",
                    crate::sim::integration::MAX_TOLERANCE
                ),
            ));
        }
        let problem = GliderProblem {
            template,
            options,
            blocked: Default::default(),
        };
        // Every candidate has the optimizer's three surfaces: check both element counts on
        // the shape of the first, before any lifting line is built (the balanced design
        // would build one at the count being checked).
        let (shape, _) =
            problem.unbalanced(&problem.bounds().iter().map(|b| b.0).collect::<Vec<_>>());
        for grid in [Grid::Search, Grid::Final] {
            crate::design::check_elements(&shape.surfaces, &problem.grid(grid))?;
        }
        Ok(problem)
    }

    /// What blocked the candidates evaluated so far: each broken rule, stability constraint
    /// or failed stage and how many candidates it blocked, most first.
    pub fn blocked(&self) -> Vec<(String, usize)> {
        let map = self.blocked.lock().expect("no panics hold it");
        let mut v: Vec<(String, usize)> = map.iter().map(|(k, n)| (k.clone(), *n)).collect();
        v.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        v
    }

    /// Count what blocked an infeasible candidate.
    fn tally(&self, a: &Assessment) {
        if a.violation == 0.0 {
            return;
        }
        let mut reasons: Vec<String> = a
            .rules
            .iter()
            .filter(|r| !r.passed)
            .map(|r| format!("rule: {}", r.rule))
            .chain(
                a.constraints
                    .iter()
                    .filter(|c| c.margin < 0.0)
                    .map(|c| format!("stability: {}", c.constraint)),
            )
            .collect();
        if reasons.is_empty() {
            reasons.push(match a.stage {
                Stage::Rules => "mass properties failed".to_string(),
                Stage::Derivatives => "derivatives failed".to_string(),
                Stage::Stability => "modes failed".to_string(),
                Stage::Flight | Stage::Flown => "flight failed".to_string(),
            });
        }
        let mut map = self.blocked.lock().expect("no panics hold it");
        for r in reasons {
            *map.entry(r).or_insert(0) += 1;
        }
    }

    /// Only the gust objective searches the energy (the others resolve it per candidate).
    fn energy_is_variable(&self) -> bool {
        matches!(self.options.objective, Objective::Gusts { .. })
    }

    /// The variables in use.
    pub fn variables(&self) -> Vec<Variable> {
        let mut v = VARIABLES.to_vec();
        if self.energy_is_variable() {
            v.push(ENERGY_VARIABLE);
        }
        v
    }

    /// The design of a point (clamped to the bounds), balanced on the search grid.
    pub fn design(&self, x: &[f64]) -> Design {
        self.design_on(x, Grid::Search)
    }

    /// The design of a point with its ballast mid-tube, and the static margin share it is to
    /// be balanced to.
    fn unbalanced(&self, x: &[f64]) -> (Design, f64) {
        let vars = self.variables();
        let x: Vec<f64> = x
            .iter()
            .zip(&vars)
            .map(|(v, b)| v.clamp(b.lower, b.upper))
            .collect();
        // The wing's shape at a unit semispan and root chord: its planform area 2 k (k the mean
        // chord over the root chord) and its Eq. 1 limit lambda. At semispan s and root chord
        // c the area is S = 2 s k c, R_A = 2 s / (k c), and the limit lambda c^2 (the wing's
        // weight goes as s c^2, the tube and ballast do not change). S = u F (F the foam the
        // tail and fin leave) and R_A = r lambda c^2 give c^4 = u F / (k^2 r lambda) and
        // s = u F / (2 k c).
        let unit = self.design_with_wing(&x, 1.0, 1.0);
        let k = 0.5 * planform_area(&unit.surfaces[0]);
        let tails: f64 = unit.surfaces[1..].iter().map(planform_area).sum();
        let foam = (crate::design::FOAM_SHEET_AREA - tails).max(1e-3);
        let lambda = main_wing_limit(&unit).unwrap_or(10.0);
        let area = x[2] * foam;
        let c = (area / (k * k * x[0] * lambda)).powf(0.25);
        let s = area / (2.0 * k * c);
        let d = if c.is_finite() && s.is_finite() && c > 0.0 && s > 0.0 {
            self.design_with_wing(&x, s, c)
        } else {
            unit
        };
        (d, x[26])
    }

    /// The lifting-line options of `grid`.
    pub fn grid(&self, grid: Grid) -> LiftingLineOptions {
        match grid {
            Grid::Search => {
                let d = LiftingLineOptions::default();
                LiftingLineOptions {
                    elements_per_semispan: self.options.elements,
                    swept_element_width: 0.0,
                    fin_share: d.tail_share,
                    ..d
                }
            }
            Grid::Final => LiftingLineOptions {
                elements_per_semispan: self.options.final_elements,
                ..Default::default()
            },
        }
    }

    /// The design of a point with its washer slid along the tube to its static margin
    /// ([`balance_for_margin`] on `grid`; unchanged where the lifting line fails, which the
    /// assessment then reports). The written optimum is balanced on the final grid, so that
    /// `design` reads the margin it was balanced to.
    pub fn design_on(&self, x: &[f64], grid: Grid) -> Design {
        let (d, share) = self.unbalanced(x);
        balance_for_margin(&d, self.margin_of_share(share), &self.grid(grid)).unwrap_or(d)
    }

    /// The static margin of a share of [floor + inset, ceiling - inset] ([`MARGIN_INSET`]; the
    /// middle where the two limits are closer than twice it).
    fn margin_of_share(&self, share: f64) -> f64 {
        let (lo, hi) = self.balanced_margins();
        lo + share * (hi - lo)
    }

    /// The static margins the washer is balanced to: the limits moved inward by
    /// [`MARGIN_INSET`].
    fn balanced_margins(&self) -> (f64, f64) {
        let st = &self.options.stability;
        let (lo, hi) = (st.static_margin_min, st.static_margin_max);
        if hi - lo > 2.0 * MARGIN_INSET {
            (lo + MARGIN_INSET, hi - MARGIN_INSET)
        } else {
            (0.5 * (lo + hi), 0.5 * (lo + hi))
        }
    }

    /// The design of a clamped point with the given wing semispan and root chord.
    fn design_with_wing(&self, x: &[f64], sw: f64, cr: f64) -> Design {
        let t = &self.template;
        let (ih, iv) = tail_indices(t);
        let name =
            |i: Option<usize>, d: &str| i.map(|i| t.surfaces[i].name.clone()).unwrap_or(d.into());
        let im = t.surfaces.iter().position(|s| s.is_main);
        let fb = x[1];
        let cb = cr * x[3];
        let ct = cb * x[4];
        let af = airfoil(x[12]);
        let wing = Surface {
            name: name(im, "main wing"),
            side: Side::Both,
            root_quarter_chord: [0.0; 3],
            mounting_angle: x[11].to_radians(),
            sections: vec![
                section(sw * fb, cr, cb, 0.0, x[5], x[9], x[7], af),
                section(sw * (1.0 - fb), cb, ct, x[5], x[6], x[10], x[8], af),
            ],
            is_main: true,
        };
        let tail = Surface {
            name: name(ih, "horizontal tail"),
            side: Side::Both,
            root_quarter_chord: [x[16], 0.0, 0.0],
            mounting_angle: x[17].to_radians(),
            sections: vec![section(
                x[13],
                x[14],
                x[14] * x[15],
                0.0,
                0.0,
                0.0,
                0.0,
                airfoil(x[18]),
            )],
            is_main: false,
        };
        let fin = Surface {
            name: name(iv, "vertical tail"),
            side: Side::Right,
            root_quarter_chord: [x[22], 0.0, 0.0],
            mounting_angle: 0.0,
            sections: vec![section(
                x[19],
                x[20],
                x[20] * x[21],
                0.0,
                0.0,
                0.0,
                90.0,
                Airfoil::Naca0012,
            )],
            is_main: false,
        };
        // A12: the tube's aft end at the aftmost root quarter chord; its fore end at a share
        // of what the 6 ft rule leaves beyond the wing root (at the origin).
        let aft = x[16].min(x[22]);
        let length = -aft + x[23] * (MAX_TUBE_LENGTH + aft).max(0.0);
        let thickness = x[25];
        // Provisionally mid-tube; [`GliderProblem::design`] slides it to the static margin.
        let ballast_x = aft + 0.5 * (length - thickness);
        let span = 2.0 * sw;
        let area = planform_area(&wing);
        let s = StepTargets::default();
        let cl_d = (s.cd0 * std::f64::consts::PI * s.oswald * span * span / area).sqrt();
        Design {
            name: format!("{} (optimized)", t.name.trim_end_matches(" (optimized)")),
            file: t.file.clone(),
            surfaces: vec![wing, tail, fin],
            tube: Tube {
                length,
                aft_end_x: aft,
            },
            ballast: Ballast {
                outer_diameter: x[24],
                thickness,
                aft_face_x: ballast_x,
            },
            design_point: DesignPoint::LiftCoefficient(cl_d),
            density: t.density,
            viscosity: t.viscosity,
            ground_altitude: t.ground_altitude,
            launch_energy: if self.energy_is_variable() {
                Some(x[27])
            } else {
                None
            },
        }
    }

    /// The point of a design with a main wing, a horizontal tail and a fin, of any number of
    /// sections: the main wing's first section is the inner one and the others merge into
    /// the outer one (span-weighted sweep and dihedral, the last tip's chord and twist); a
    /// tail or fin of several sections is read as one from its root to its last tip. Values
    /// outside the bounds are clamped. `design(encode(d))` is `d` for the optimizer's own
    /// designs.
    pub fn encode(&self, d: &Design) -> Option<Vec<f64>> {
        let (ih, iv) = tail_indices(d);
        let (ih, iv) = (ih?, iv?);
        let m = d.surfaces.iter().find(|s| s.is_main)?;
        let (h, v) = (&d.surfaces[ih], &d.surfaces[iv]);
        let (w0, wl) = (m.sections.first()?, m.sections.last()?);
        let (h0, hl) = (h.sections.first()?, h.sections.last()?);
        let (v0, vl) = (v.sections.first()?, v.sections.last()?);
        let g = |a: Airfoil| if a == Airfoil::Naca2412 { 0.75 } else { 0.25 };
        let sw: f64 = m.sections.iter().map(|s| s.span).sum();
        let outer = &m.sections[1.min(m.sections.len() - 1)..];
        let outer_span: f64 = outer.iter().map(|s| s.span).sum();
        let mean = |f: &dyn Fn(&Section) -> f64| {
            outer.iter().map(|s| s.span * f(s)).sum::<f64>() / outer_span
        };
        let twist0 = w0.root_twist;
        let (fb, cb, tb, di, dio, swi, swo) = if m.sections.len() == 1 {
            (
                0.5,
                0.5 * (w0.root_chord + w0.tip_chord),
                0.5 * (w0.root_twist + w0.tip_twist),
                w0.dihedral,
                w0.dihedral,
                w0.sweep,
                w0.sweep,
            )
        } else {
            (
                w0.span / sw,
                w0.tip_chord,
                w0.tip_twist,
                w0.dihedral,
                mean(&|s| s.dihedral),
                w0.sweep,
                mean(&|s| s.sweep),
            )
        };
        let wing_ratio = {
            let mass = mass_properties(d).ok()?;
            let c = structural_checks(d, &mass)
                .into_iter()
                .find(|c| d.surfaces.iter().any(|s| s.is_main && s.name == c.surface))?;
            c.aspect_ratio / c.limit
        };
        let fore = d.tube.aft_end_x + d.tube.length;
        let aft = h.root_quarter_chord[0].min(v.root_quarter_chord[0]);
        let hspan: f64 = h.sections.iter().map(|s| s.span).sum();
        let vspan: f64 = v.sections.iter().map(|s| s.span).sum();
        let foam = crate::design::FOAM_SHEET_AREA - planform_area(h) - planform_area(v);
        let mut x = vec![
            wing_ratio,
            fb,
            planform_area(m) / foam,
            cb / w0.root_chord,
            wl.tip_chord / cb,
            (tb - twist0).to_degrees(),
            (wl.tip_twist - twist0).to_degrees(),
            di.to_degrees(),
            dio.to_degrees(),
            swi.to_degrees(),
            swo.to_degrees(),
            (m.mounting_angle + twist0).to_degrees(),
            g(w0.airfoil),
            hspan,
            h0.root_chord,
            hl.tip_chord / h0.root_chord,
            h.root_quarter_chord[0],
            (h.mounting_angle + h0.root_twist).to_degrees(),
            g(h0.airfoil),
            vspan,
            v0.root_chord,
            vl.tip_chord / v0.root_chord,
            v.root_quarter_chord[0],
            fore / (MAX_TUBE_LENGTH + aft),
            d.ballast.outer_diameter,
            d.ballast.thickness,
            self.share_of_margin(d),
        ];
        if self.energy_is_variable() {
            x.push(d.launch_energy.unwrap_or(8.0));
        }
        for (v, b) in x.iter_mut().zip(self.variables()) {
            *v = if v.is_finite() {
                v.clamp(b.lower, b.upper)
            } else {
                0.5 * (b.lower + b.upper)
            };
        }
        Some(x)
    }

    /// A design's static margin as a share of [floor + inset, ceiling - inset] (the inverse of
    /// `margin_of_share`; NaN when the lifting line fails: `encode` then takes the middle).
    fn share_of_margin(&self, d: &Design) -> f64 {
        let (lo, hi) = self.balanced_margins();
        margin_line(d, &self.grid(Grid::Search))
            .map(|l| (l.static_margin - lo) / (hi - lo))
            .unwrap_or(f64::NAN)
    }

    fn flight_options(&self) -> FlightOptions {
        FlightOptions {
            method: Method::Dop853 {
                rtol: self.options.rtol,
                atol: self.options.rtol,
            },
            ..Default::default()
        }
    }

    /// The static margin floor, the Cn_beta floor and the spiral doubling time under every
    /// modelling choice of the lifting line: each the worst case over the choices.
    fn spread_constraints(
        &self,
        d: &Design,
        options: &LiftingLineOptions,
    ) -> Result<Vec<ConstraintMargin>> {
        use crate::design::spread::{worst_case, ModelSpread};
        let st = &self.options.stability;
        let spread = ModelSpread::derive(d, options)?;
        let lowest = |f: &dyn Fn(&DesignReport) -> f64| {
            spread
                .reports
                .iter()
                .map(|(_, r)| f(r))
                .fold(f64::INFINITY, f64::min)
        };
        let spiral = |r: &DesignReport| -> f64 {
            let Ok(g) = r.glider(&d.file) else {
                return 0.0;
            };
            let Ok(m) = analyze(&g, &ModesOptions::default()) else {
                return 0.0;
            };
            m.lateral
                .modes
                .iter()
                .filter(|x| x.name == ModeName::Spiral)
                .map(|x| x.properties.doubling_time_s.unwrap_or(f64::INFINITY))
                .fold(f64::INFINITY, f64::min)
        };
        let sm_floor = st.static_margin_min;
        let cn_floor = st.cn_beta_min;
        let sp_floor = st.spiral_doubling_min_s;
        Ok(vec![
            ConstraintMargin {
                constraint: "static margin at least the minimum over the model spread".into(),
                value: lowest(&|r| r.derivatives.static_margin),
                limit: sm_floor,
                margin: -worst_case(&spread, |r| {
                    (sm_floor - r.derivatives.static_margin).max(0.0)
                }),
            },
            ConstraintMargin {
                constraint:
                    "yaw stability Cn_beta [1/rad] at least the minimum over the model spread"
                        .into(),
                value: lowest(&|r| r.derivatives.cn_beta),
                limit: cn_floor,
                margin: -worst_case(&spread, |r| (cn_floor - r.derivatives.cn_beta).max(0.0)),
            },
            ConstraintMargin {
                constraint: "spiral doubling time at least the minimum over the model spread [s]"
                    .into(),
                value: lowest(&spiral),
                limit: sp_floor,
                margin: -worst_case(&spread, |r| ((sp_floor - spiral(r)) / sp_floor).max(0.0)),
            },
        ])
    }

    /// Rules, derivatives, stability and the objective of a design on `grid`.
    pub fn assess_design(&self, d: &Design, grid: Grid) -> Assessment {
        self.assess(d, grid, None, None)
    }

    /// [`Self::assess_design`], with the derivation given when it was made already.
    /// `near_energy`: a parent's clean energy [ft-lbf], where the `range` objective's cliff
    /// search starts ([`highest_clean_energy_near`]).
    fn assess(
        &self,
        d: &Design,
        grid: Grid,
        derived: Option<DesignReport>,
        near_energy: Option<f64>,
    ) -> Assessment {
        let mut a = Assessment {
            stage: Stage::Rules,
            objective: f64::NAN,
            violation: 0.0,
            rules: Vec::new(),
            constraints: Vec::new(),
            energy: None,
            report: None,
            glider: None,
            error: None,
        };
        let mass = match mass_properties(d) {
            Ok(m) => m,
            Err(e) => {
                a.violation = 1e6;
                a.error = Some(e.to_string());
                return a;
            }
        };
        a.rules = check_rules(d, &mass);
        a.violation = a.rules.iter().map(|r| r.violation()).sum();
        if a.violation > 0.0 {
            return a;
        }
        a.stage = Stage::Derivatives;
        let options = self.grid(grid);
        let glider = match derived {
            Some(r) => Ok(r),
            None => derive_with(d, options.clone()),
        }
        .and_then(|r| {
            let g = r.glider(&d.file)?;
            Ok((r, g))
        });
        let (report, glider) = match glider {
            Ok(x) => x,
            Err(e) => {
                a.violation = 1e3;
                a.error = Some(e.to_string());
                return a;
            }
        };
        a.stage = Stage::Stability;
        let st = &self.options.stability;
        let sm = report.derivatives.static_margin;
        a.constraints.push(ConstraintMargin {
            constraint: "static margin at least the minimum".into(),
            value: sm,
            limit: st.static_margin_min,
            margin: sm - st.static_margin_min,
        });
        a.constraints.push(ConstraintMargin {
            constraint: "static margin at most the maximum".into(),
            value: sm,
            limit: st.static_margin_max,
            margin: st.static_margin_max - sm,
        });
        let cn_beta = report.derivatives.cn_beta;
        a.constraints.push(ConstraintMargin {
            constraint: "yaw stability Cn_beta [1/rad] at least the minimum".into(),
            value: cn_beta,
            limit: st.cn_beta_min,
            margin: cn_beta - st.cn_beta_min,
        });
        match analyze(&glider, &ModesOptions::default()) {
            Ok(m) => {
                for mode in m.longitudinal.modes.iter().chain(&m.lateral.modes) {
                    let sigma = mode.properties.damping_rate_per_s;
                    match mode.name {
                        ModeName::Spiral => {
                            let doubling = mode.properties.doubling_time_s.unwrap_or(f64::INFINITY);
                            a.constraints.push(ConstraintMargin {
                                constraint: "spiral doubling time at least the minimum [s] (convergent: infinite)".into(),
                                value: doubling,
                                limit: st.spiral_doubling_min_s,
                                margin: if doubling.is_finite() {
                                    (doubling - st.spiral_doubling_min_s) / st.spiral_doubling_min_s
                                } else {
                                    f64::INFINITY
                                },
                            });
                        }
                        ModeName::ShortPeriod
                        | ModeName::Phugoid
                        | ModeName::DutchRoll
                        | ModeName::Roll
                        | ModeName::RollSpiral
                            if st.convergent_modes =>
                        {
                            a.constraints.push(ConstraintMargin {
                                constraint: format!(
                                    "{} convergent: damping rate [1/s] above 0",
                                    mode.label
                                ),
                                value: sigma,
                                limit: 0.0,
                                margin: sigma,
                            });
                        }
                        _ => {}
                    }
                }
            }
            Err(e) => {
                a.violation = 1e3;
                a.error = Some(e.to_string());
                a.report = Some(report);
                return a;
            }
        }
        a.violation = a.constraints.iter().map(|c| (-c.margin).max(0.0)).sum();
        if a.violation == 0.0 && st.over_model_spread {
            match self.spread_constraints(d, &options) {
                Ok(c) => a.constraints.extend(c),
                Err(e) => {
                    a.violation = 1e3;
                    a.error = Some(e.to_string());
                }
            }
            a.violation += a
                .constraints
                .iter()
                .map(|c| (-c.margin).max(0.0))
                .sum::<f64>();
        }
        a.report = Some(report);
        if a.violation > 0.0 {
            a.glider = Some(glider);
            return a;
        }
        a.stage = Stage::Flight;
        let opts = self.flight_options();
        let result: Result<(f64, EnergyChoice)> = match self.options.objective {
            Objective::Range => match near_energy {
                Some(e) => highest_clean_energy_near(&glider, CLIFF_TOLERANCE, &opts, e),
                None => highest_clean_energy(&glider, CLIFF_TOLERANCE, &opts),
            }
            .map(|c| (c.range_ft, c)),
            Objective::Backoff { backoff_ft_lbf } => {
                energy_search(&glider, backoff_ft_lbf, 0.05, &opts).map(|c| (c.range_ft, c))
            }
            Objective::Gusts {
                runs,
                percentile: p,
                seed,
            } => {
                let e = d.launch_energy.unwrap_or(MAX_LAUNCH_ENERGY);
                montecarlo(&glider, e, runs, seed, &opts, &|| {}).map(|mc| {
                    let mut r: Vec<f64> = mc.runs.iter().map(|r| r.range_ft).collect();
                    r.sort_by(f64::total_cmp);
                    let q = percentile(&r, p);
                    (
                        q,
                        EnergyChoice {
                            energy_ft_lbf: e,
                            range_ft: q,
                            stalled: mc.stall_share > 0.0,
                            cliff_ft_lbf: f64::NAN,
                            flights: runs,
                        },
                    )
                })
            }
        };
        a.glider = Some(glider);
        match result {
            Ok((obj, c)) => {
                a.stage = Stage::Flown;
                a.objective = obj;
                a.energy = Some(c);
            }
            Err(e) => {
                a.violation = 1.0;
                a.error = Some(e.to_string());
            }
        }
        a
    }
}

/// A design's rules, constraints, derivatives and objective.
#[derive(Debug, Clone)]
pub struct Assessment {
    pub stage: Stage,
    pub objective: f64,
    pub violation: f64,
    pub rules: Vec<DesignRule>,
    pub constraints: Vec<ConstraintMargin>,
    pub energy: Option<EnergyChoice>,
    pub report: Option<DesignReport>,
    pub glider: Option<Glider>,
    pub error: Option<String>,
}

impl Problem for GliderProblem {
    type Detail = Outcome;
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.variables()
            .iter()
            .map(|v| (v.lower, v.upper))
            .collect()
    }
    fn evaluate(&self, x: &[f64]) -> Scored<Outcome> {
        self.evaluate_from(x, None)
    }
    /// The parent's clean energy starts the cliff search (2-4 probes where the search from 20
    /// ft-lbf takes 7-15).
    fn evaluate_near(&self, x: &[f64], near: &Scored<Outcome>) -> Scored<Outcome> {
        let e = near.detail.energy_ft_lbf;
        self.evaluate_from(
            x,
            (e.is_finite() && near.detail.stage == Stage::Flown).then_some(e),
        )
    }
}

impl GliderProblem {
    /// [`Problem::evaluate`], the cliff search started at `near_energy` where one is given.
    fn evaluate_from(&self, x: &[f64], near_energy: Option<f64>) -> Scored<Outcome> {
        // Balanced and derived on one lifting line, once the rules pass (they do not depend
        // on where the washer sits in the tube): a design that breaks one costs no solve.
        let (d, share) = self.unbalanced(x);
        let rules_pass = mass_properties(&d)
            .map(|m| check_rules(&d, &m).iter().all(|r| r.passed))
            .unwrap_or(false);
        let derived = rules_pass
            .then(|| {
                derive_balanced(&d, self.margin_of_share(share), &self.grid(Grid::Search)).ok()
            })
            .flatten();
        let a = match derived {
            Some((d, report)) => self.assess(&d, Grid::Search, Some(report), near_energy),
            None => self.assess_design(&d, Grid::Search),
        };
        self.tally(&a);
        Scored {
            objective: if a.objective.is_finite() {
                a.objective
            } else {
                f64::NEG_INFINITY
            },
            violation: a.violation,
            detail: Outcome {
                stage: a.stage,
                range_ft: a.energy.map(|e| e.range_ft).unwrap_or(f64::NAN),
                energy_ft_lbf: a.energy.map(|e| e.energy_ft_lbf).unwrap_or(f64::NAN),
                static_margin: a
                    .report
                    .as_ref()
                    .map(|r| r.derivatives.static_margin)
                    .unwrap_or(f64::NAN),
                flights: a.energy.map(|e| e.flights).unwrap_or(0),
            },
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The optimization and its report
// ---------------------------------------------------------------------------------------------

/// A design as reported beside the optimum: rules, constraints, the range at its best energy
/// (the same energy search for both), and its modes.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluated {
    pub name: String,
    /// The optimizer's objective on this design (search elements; NaN where a rule or
    /// constraint fails on that grid, which `search_violation` then measures).
    pub objective: f64,
    /// Every rule and constraint holds on `design`'s grid (the grid the written design is
    /// balanced and derived on, and what `glidersim design` reports).
    pub feasible: bool,
    /// The Deb violation of the same design on the search grid (0 where it is feasible there;
    /// the written optimum is balanced on `design`'s grid, and the search grid can read its
    /// margin lower: the shipped optimum 0.0479 there against 0.0500).
    pub search_violation: f64,
    pub rules: Vec<DesignRule>,
    pub constraints: Vec<ConstraintMargin>,
    /// Range at the best energy below the cliff (full elements, default integrator).
    pub best_energy: Option<EnergyChoice>,
    /// The flight at the design's own launch energy (full elements, default integrator).
    pub at_launch_energy: Option<EnergyChoice>,
    pub weight_lbf: f64,
    pub static_margin: f64,
    pub modes: Vec<ModeSummary>,
    pub error: Option<String>,
}

/// One mode of the linear analysis.
#[derive(Debug, Clone, Serialize)]
pub struct ModeSummary {
    pub mode: String,
    pub damping_rate_per_s: f64,
    pub time_to_99_percent_s: Option<f64>,
    pub doubling_time_s: Option<f64>,
    pub period_s: Option<f64>,
    pub damping_ratio: Option<f64>,
    /// MIL-F-8785C Category B level.
    pub level: Option<u8>,
}

/// A bound, rule or constraint the optimum sits on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Active {
    /// "variable", "rule" or "constraint".
    pub kind: &'static str,
    pub name: String,
    /// For a variable: "lower" or "upper"; else empty.
    pub side: &'static str,
    /// Where the bound comes from (a variable's reason), or the rule's or constraint's detail.
    pub reason: String,
}

/// The calm optimum's robustness: its sweep (cliff, robust energy) and its gusty Monte Carlo
/// at the written energy.
#[derive(Debug, Clone, Serialize)]
pub struct Robustness {
    /// The best calm energy of the default sweep, its cliff and its robust energy (the
    /// sweep's default margin below the cliff).
    pub best: crate::tools::SweepPoint,
    pub cliff: Option<crate::tools::Cliff>,
    pub robust: Option<crate::tools::SweepPoint>,
    pub warning: Option<String>,
    /// Gusty flights at the written energy.
    pub gust_runs: usize,
    pub gust_seed: u64,
    pub gust_energy_ft_lbf: f64,
    pub gust_mean_ft: f64,
    pub gust_p10_ft: f64,
    pub gust_stall_share: f64,
}

/// Gusty flights of the optimum's report (the `montecarlo` default is 400).
pub const REPORT_GUST_RUNS: usize = 200;

/// Everything `glidersim optimize` reports.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    pub options: OptimizeOptions,
    pub variables: Vec<Variable>,
    pub best_x: Vec<f64>,
    pub history: Vec<Generation>,
    pub evaluations: usize,
    /// Wall time of the search [s].
    pub elapsed_s: f64,
    /// Set when the search ended before its budget (Ctrl-C, the time limit): the optimum is
    /// the best design found so far.
    pub stopped_early: Option<StopReason>,
    pub optimum: Evaluated,
    pub baseline: Evaluated,
    /// The bounds, rules and constraints the optimum sits on.
    pub active: Vec<Active>,
    /// The optimum's sweep and gusty Monte Carlo (None if they failed).
    pub robustness: Option<Robustness>,
    /// The optimum as a design file (with its launch energy) and its course JSON.
    pub design_json: serde_json::Value,
    pub course_json: serde_json::Value,
    /// The last population, best first, as a population file (`--resume` reads it).
    pub population_json: serde_json::Value,
    #[serde(skip)]
    pub design: Design,
}

fn modes_of(g: &Glider) -> Vec<ModeSummary> {
    let Ok(m) = analyze(g, &ModesOptions::default()) else {
        return Vec::new();
    };
    m.longitudinal
        .modes
        .iter()
        .chain(&m.lateral.modes)
        .filter(|x| {
            !matches!(
                x.name,
                ModeName::RigidBodyLateral | ModeName::RigidBodyLongitudinal
            )
        })
        .map(|x| ModeSummary {
            mode: x.label.to_string(),
            damping_rate_per_s: x.properties.damping_rate_per_s,
            time_to_99_percent_s: x.properties.time_to_99_percent_s,
            doubling_time_s: x.properties.doubling_time_s,
            period_s: x.properties.period_s,
            damping_ratio: x.damping_ratio,
            level: x.handling_quality.as_ref().and_then(|h| h.level),
        })
        .collect()
}

/// Assess a design for the report at the full element count: the search's objective, and
/// the range at the best energy below the cliff with the default integrator.
pub fn evaluate_for_report(problem: &GliderProblem, d: &Design) -> Evaluated {
    evaluate_with(problem, d, &problem.assess_design(d, Grid::Final))
}

/// [`evaluate_for_report`] given the design's assessment on the final grid (`full`; its
/// launch energy may differ from `d`'s: the flights here take theirs explicitly).
fn evaluate_with(problem: &GliderProblem, d: &Design, full: &Assessment) -> Evaluated {
    let search = problem.assess_design(d, Grid::Search);
    let best_energy = full
        .glider
        .as_ref()
        .and_then(|g| energy_search(g, 0.0, 0.01, &FlightOptions::default()).ok());
    let at_launch_energy = match (&full.glider, d.launch_energy) {
        (Some(g), Some(e)) => competition_flight(g, e, &FlightOptions::default())
            .ok()
            .map(|(_, s)| EnergyChoice {
                energy_ft_lbf: e,
                range_ft: s.range_ft,
                stalled: s.stalled,
                cliff_ft_lbf: f64::NAN,
                flights: 1,
            }),
        _ => None,
    };
    Evaluated {
        at_launch_energy,
        name: d.name.clone(),
        objective: search.objective,
        feasible: full.violation == 0.0,
        search_violation: search.violation,
        rules: full.rules.clone(),
        constraints: full.constraints.clone(),
        best_energy,
        weight_lbf: full
            .report
            .as_ref()
            .map(|r| r.total.weight_lbf)
            .unwrap_or(f64::NAN),
        static_margin: full
            .report
            .as_ref()
            .map(|r| r.derivatives.static_margin)
            .unwrap_or(f64::NAN),
        modes: full.glider.as_ref().map(modes_of).unwrap_or_default(),
        error: full.error.clone().or(search.error),
    }
}

/// The population file of a search: the variables' names and the points.
pub fn population_json(variables: &[Variable], points: &[Vec<f64>]) -> serde_json::Value {
    serde_json::json!({
        "variables": variables.iter().map(|v| v.name).collect::<Vec<_>>(),
        "population": points,
    })
}

/// The points of a population file written by [`population_json`] for the same variables.
pub fn parse_population(
    text: &str,
    file: &std::path::Path,
    variables: &[Variable],
) -> Result<Vec<Vec<f64>>> {
    #[derive(serde::Deserialize)]
    struct PopulationFile {
        variables: Vec<String>,
        population: Vec<Vec<f64>>,
    }
    let field = |path: &str, reason: String| Error::Field {
        file: file.to_path_buf(),
        path: path.into(),
        reason,
    };
    let p: PopulationFile = serde_json::from_str(text).map_err(|e| field(".", e.to_string()))?;
    let names: Vec<&str> = variables.iter().map(|v| v.name).collect();
    if p.variables != names {
        return Err(field(
            "variables",
            format!(
                "the population is of other variables ({} of them) than this search's {} (another objective or version)",
                p.variables.len(),
                names.len()
            ),
        ));
    }
    for (i, x) in p.population.iter().enumerate() {
        if x.len() != names.len() || x.iter().any(|v| !v.is_finite()) {
            return Err(field(
                &format!("population[{i}]"),
                format!("must be {} finite numbers", names.len()),
            ));
        }
    }
    if p.population.is_empty() {
        return Err(field("population", "is empty".into()));
    }
    Ok(p.population)
}

/// What the optimum sits on: variables within 1e-4 of their range from a bound, rules within
/// 2% of their scale (Eq. 1: of its limit; foam: of the sheet; lengths within 0.01 ft; the
/// joins, true by construction, left out), constraints within 2% of their limit (at least 0.05).
pub fn active_set(variables: &[Variable], x: &[f64], e: &Evaluated) -> Vec<Active> {
    let mut out = Vec::new();
    for (v, &x) in variables.iter().zip(x) {
        let w = (v.upper - v.lower).max(1e-300);
        for (side, bound, reason) in [
            ("lower", v.lower, v.lower_reason),
            ("upper", v.upper, v.upper_reason),
        ] {
            if (x - bound).abs() <= 1e-4 * w {
                out.push(Active {
                    kind: "variable",
                    name: v.name.into(),
                    side,
                    reason: reason.into(),
                });
            }
        }
    }
    use crate::design::RuleId;
    for r in &e.rules {
        // The joins hold by construction (every root on the tube axis): not a choice.
        if matches!(r.id, RuleId::Joins | RuleId::MainWingAtOrigin) || !r.margin.is_finite() {
            continue;
        }
        let is_eq1 = matches!(r.id, RuleId::Structure);
        if is_eq1 || !r.unit.is_empty() {
            // Eq. 1 within 2% of its limit (the margin is limit - R_A), the foam within 2% of
            // the sheet, lengths within 0.01 ft (0.12 in).
            let scale = if is_eq1 {
                0.02 * parse_limit(&r.detail).unwrap_or(1.0)
            } else if r.unit == "ft^2" {
                0.02 * crate::design::FOAM_SHEET_AREA
            } else {
                0.01
            };
            if r.margin.abs() <= scale {
                out.push(Active {
                    kind: "rule",
                    name: r.rule.clone(),
                    side: "",
                    reason: r.detail.clone(),
                });
            }
        }
    }
    for c in &e.constraints {
        if c.margin.is_finite() && c.margin.abs() <= 0.02 * c.limit.abs().max(0.05) {
            out.push(Active {
                kind: "constraint",
                name: c.constraint.clone(),
                side: "",
                reason: format!("{:.4} against {:.4}", c.value, c.limit),
            });
        }
    }
    out
}

/// The limit in an Eq. 1 rule's detail ("R_A 30.000 against a limit of 30.050").
fn parse_limit(detail: &str) -> Option<f64> {
    detail.rsplit(' ').next()?.parse().ok()
}

/// The optimum's sweep and gusty Monte Carlo.
fn robustness(g: &Glider, energy: f64) -> Result<Robustness> {
    let sw = crate::tools::sweep_with(
        g,
        &crate::tools::SweepOptions::default(),
        &FlightOptions::default(),
    )?;
    let opts = FlightOptions {
        method: crate::tools::MONTECARLO_METHOD,
        ..Default::default()
    };
    let seed = 1;
    let mc = montecarlo(g, energy, REPORT_GUST_RUNS, seed, &opts, &|| {})?;
    Ok(Robustness {
        best: sw.best,
        cliff: sw.cliff,
        robust: sw.robust,
        warning: sw.warning,
        gust_runs: REPORT_GUST_RUNS,
        gust_seed: seed,
        gust_energy_ft_lbf: energy,
        gust_mean_ft: mc.range_ft.mean,
        gust_p10_ft: mc.range_ft.p10,
        gust_stall_share: mc.stall_share,
    })
}

/// Optimize a design: the given initial points (a previous run's population), the template
/// (a design of any shape with a main wing, a tail and a fin) and its design-steps placement
/// (if the steps succeed) seed the population; the optimum is re-derived at the final element
/// count and its launch energy set to the gust search's energy variable (Gusts, if it still
/// flies clean there), else to the best energy below the cliff (Range) backed off as asked
/// (Backoff), found again at the final grid. A search stopped early (the options'
/// control token, the time limit) reports the best design so far, marked so.
pub fn optimize(
    template: &Design,
    options: &OptimizeOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<OptimizeReport> {
    let start = std::time::Instant::now();
    let mut problem = GliderProblem::new(template.clone(), options.clone())?;
    let mut de = options.de.clone();
    if let Some(x) = problem.encode(template) {
        de.initial.push(x);
    }
    if let Ok(s) = design_steps(
        template,
        &StepTargets::default(),
        &LiftingLineOptions::default(),
    ) {
        let mut d = s.design;
        d.launch_energy = template.launch_energy;
        if let Some(x) = problem.encode(&d) {
            de.initial.push(x);
        }
    }
    problem.options.de = de.clone();
    let result = differential_evolution(&problem, &de, progress)?;
    if result.best.violation > 0.0 {
        return Err(Error::NoFeasibleDesign {
            evaluations: result.evaluations,
            blocked: problem.blocked(),
        });
    }
    let mut best_x = result.best_x.clone();
    if problem.energy_is_variable() && result.best.detail.energy_ft_lbf.is_finite() {
        // The energy the best candidate's objective was flown at (its variable).
        if let Some(e) = best_x.last_mut() {
            *e = result.best.detail.energy_ft_lbf;
        }
    }
    let mut design = problem.design_on(&best_x, Grid::Final);
    // The written energy, at the final element count and the default integrator: the
    // variable's energy if it still flies there without stalling, else (and always for the
    // Backoff objective) the energy search's.
    let full = problem.assess_design(&design, Grid::Final);
    if let Some(g) = &full.glider {
        let flies = |e: f64| {
            competition_flight(g, e, &FlightOptions::default())
                .map(|(_, s)| !s.stalled)
                .unwrap_or(false)
        };
        let backoff = match options.objective {
            Objective::Backoff { backoff_ft_lbf } => Some(backoff_ft_lbf),
            _ => None,
        };
        let keep = design
            .launch_energy
            .filter(|&e| backoff.is_none() && flies(e));
        if keep.is_none() {
            design.launch_energy =
                energy_search(g, backoff.unwrap_or(0.0), 0.01, &FlightOptions::default())
                    .ok()
                    .map(|c| c.energy_ft_lbf);
        }
    }
    // The final derivation is `full`'s: the launch energy only fills the course file.
    let report = match &full.report {
        Some(r) => r.clone().with_launch_energy(design.launch_energy),
        None => derive_with(&design, problem.grid(Grid::Final))?,
    };
    let optimum = evaluate_with(&problem, &design, &full);
    let baseline = evaluate_for_report(&problem, template);
    let variables = problem.variables();
    let active = active_set(&variables, &best_x, &optimum);
    let robustness = match (&full.glider, design.launch_energy) {
        (Some(g), Some(e)) => robustness(g, e).ok(),
        _ => None,
    };
    // The options as asked (the seeding points are not part of them).
    let mut options = problem.options.clone();
    options.de.initial.clear();
    Ok(OptimizeReport {
        population_json: population_json(&variables, &result.population),
        options,
        variables,
        best_x,
        history: result.history,
        evaluations: result.evaluations,
        elapsed_s: start.elapsed().as_secs_f64(),
        stopped_early: result.stopped,
        optimum,
        baseline,
        active,
        robustness,
        design_json: crate::design::design_json(&design),
        course_json: report.course.to_value(),
        design,
    })
}

/// The history as CSV.
pub fn history_csv(history: &[Generation]) -> String {
    let mut s = String::from(
        "generation,evaluations,elapsed_s,population,best_objective,best_violation,feasible_share,median_feasible_objective\n",
    );
    for h in history {
        s += &format!(
            "{},{},{:.3},{},{:.6},{:.6e},{:.4},{:.6}\n",
            h.generation,
            h.evaluations,
            h.elapsed_s,
            h.population,
            h.best_objective,
            h.best_violation,
            h.feasible_share,
            h.median_feasible_objective
        );
    }
    s
}
