//! Design optimization: a seeded, parallel differential evolution of our own, and the glider
//! problem it solves (maximize the simulated competition range under every rule and the
//! stability constraints the user sets).
//!
//! Why differential evolution (current-to-pbest/1/bin, JADE's mutation with fixed F and CR):
//! selection only compares candidates, so the stall cliff of range against energy (a drop from
//! ~1,400 to ~110 ft) and failed or infeasible candidates cost nothing but their rank; the
//! constraints enter by Deb's feasibility rules (feasible beats infeasible, less violation beats
//! more, then the objective), with no penalty weights to tune; a generation is one batch of
//! independent evaluations, parallel with rayon; and it needs no covariance matrix or
//! eigen-decomposition (CMA-ES would, and the `cmaes` crate brings a second nalgebra).
//!
//! Reproducibility: every random number of candidate i in generation g comes from its own
//! SplitMix64 stream seeded by (seed, g, i), evaluations are collected in candidate order and
//! the reductions (best, median) are serial, so a seed gives the same result on any thread
//! count.

use rayon::prelude::*;
use serde::Serialize;

use crate::design::{
    check_rules, derive_with, design_steps, mass_properties, tail_indices, Airfoil, Ballast,
    Design, DesignPoint, DesignReport, DesignRule, LiftingLineOptions, Section, Side, StepTargets,
    Surface, Tube,
};
use crate::error::{Error, Parameter, Result};
use crate::linear::{analyze, ModeName, ModesOptions};
use crate::model::{Glider, SplitMix64};
use crate::sim::{competition_flight, FlightOptions, Method, MAX_LAUNCH_ENERGY};
use crate::tools::competition::{montecarlo, percentile};

// ---------------------------------------------------------------------------------------------
// Differential evolution
// ---------------------------------------------------------------------------------------------

/// A candidate's score: maximize `objective` among candidates with `violation` 0 (feasible).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scored<D> {
    pub objective: f64,
    /// Total constraint violation (0 = feasible; larger is worse).
    pub violation: f64,
    pub detail: D,
}

/// A maximization problem on a box.
pub trait Problem: Sync {
    type Detail: Send + Sync + Clone;
    /// Lower and upper bound of each variable.
    fn bounds(&self) -> Vec<(f64, f64)>;
    /// Score one point (inside the bounds).
    fn evaluate(&self, x: &[f64]) -> Scored<Self::Detail>;
}

/// Deb's rules: is `a` better than `b`?
pub fn better<D>(a: &Scored<D>, b: &Scored<D>) -> bool {
    let (va, vb) = (a.violation, b.violation);
    if va > 0.0 || vb > 0.0 {
        va < vb || (va == vb && a.objective > b.objective)
    } else {
        a.objective > b.objective
    }
}

/// Options of [`differential_evolution`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeOptions {
    /// Candidates per generation (at least 4).
    pub population: usize,
    /// Generations after the initial population.
    pub generations: usize,
    /// Mutation factor F.
    pub f: f64,
    /// Crossover rate CR.
    pub cr: f64,
    /// Share of the population the "pbest" donor is drawn from.
    pub p_best: f64,
    pub seed: u64,
    /// Points placed in the initial population (clamped to the bounds), e.g. a baseline.
    pub initial: Vec<Vec<f64>>,
}

impl Default for DeOptions {
    fn default() -> Self {
        DeOptions {
            // The search the shipped optimum was made with (the CLI's defaults read these).
            population: 40,
            generations: 80,
            f: 0.6,
            cr: 0.9,
            p_best: 0.2,
            seed: 1,
            initial: Vec::new(),
        }
    }
}

/// One generation of the history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Generation {
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    pub best_objective: f64,
    pub best_violation: f64,
    /// Share of the population that is feasible.
    pub feasible_share: f64,
    /// Median objective of the feasible members (NaN when none).
    pub median_feasible_objective: f64,
}

/// Result of [`differential_evolution`].
#[derive(Debug, Clone)]
pub struct DeResult<D> {
    pub best_x: Vec<f64>,
    pub best: Scored<D>,
    pub history: Vec<Generation>,
    pub evaluations: usize,
}

/// The random stream of candidate `i` in generation `g`.
fn stream(seed: u64, g: usize, i: usize) -> SplitMix64 {
    let mut h = SplitMix64::new(seed ^ 0x6A09_E667_F3BC_C908);
    let a = h.next_u64() ^ (g as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut h = SplitMix64::new(a);
    SplitMix64::new(h.next_u64() ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
}

fn index_below(rng: &mut SplitMix64, n: usize) -> usize {
    ((rng.uniform() * n as f64) as usize).min(n - 1)
}

/// Maximize a [`Problem`] by differential evolution, current-to-pbest/1 with binomial crossover:
/// v = x_i + F (x_pbest - x_i) + F (x_r1 - x_r2), x_pbest drawn from the best `p_best` share,
/// each variable taken from v with probability CR (one always), a bound crossed by v repaired to
/// the midpoint between the bound and x_i; the trial replaces x_i unless x_i is better (Deb's
/// rules). `progress` is called once per evaluation, from worker threads.
pub fn differential_evolution<P: Problem>(
    problem: &P,
    opts: &DeOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<DeResult<P::Detail>> {
    let bounds = problem.bounds();
    let n = bounds.len();
    let np = opts.population;
    if np < 4 {
        return Err(Error::Invalid(format!(
            "differential evolution needs a population of at least 4, got {np}"
        )));
    }
    if bounds
        .iter()
        .any(|(a, b)| !(a.is_finite() && b.is_finite() && a <= b))
    {
        return Err(Error::Invalid(
            "every bound must be finite with lower <= upper".into(),
        ));
    }
    let clamp = |x: &mut Vec<f64>| {
        for (v, (a, b)) in x.iter_mut().zip(&bounds) {
            *v = v.clamp(*a, *b);
        }
    };
    let mut pop: Vec<Vec<f64>> = (0..np)
        .map(|i| {
            let mut rng = stream(opts.seed, 0, i);
            bounds.iter().map(|(a, b)| rng.range(*a, *b)).collect()
        })
        .collect();
    for (k, x) in opts.initial.iter().take(np).enumerate() {
        if x.len() != n {
            return Err(Error::Invalid(format!(
                "initial point {k} has {} variables, the problem {n}",
                x.len()
            )));
        }
        pop[k] = x.clone();
        clamp(&mut pop[k]);
    }
    let eval = |xs: &[Vec<f64>]| -> Vec<Scored<P::Detail>> {
        xs.par_iter()
            .map(|x| {
                let s = problem.evaluate(x);
                progress();
                s
            })
            .collect()
    };
    let mut scores = eval(&pop);
    let mut evaluations = np;
    // Grown as the generations run: a huge count must not allocate up front.
    let mut history = Vec::with_capacity(opts.generations.saturating_add(1).min(1025));
    let record = |g: usize, evals: usize, scores: &[Scored<P::Detail>]| -> Generation {
        let b = best_index(scores);
        let mut feas: Vec<f64> = scores
            .iter()
            .filter(|s| s.violation == 0.0)
            .map(|s| s.objective)
            .collect();
        feas.sort_by(f64::total_cmp);
        Generation {
            generation: g,
            evaluations: evals,
            best_objective: scores[b].objective,
            best_violation: scores[b].violation,
            feasible_share: feas.len() as f64 / scores.len() as f64,
            median_feasible_objective: if feas.is_empty() {
                f64::NAN
            } else {
                percentile(&feas, 50.0)
            },
        }
    };
    history.push(record(0, evaluations, &scores));
    let n_best = ((opts.p_best * np as f64).ceil() as usize).clamp(1, np);
    for g in 1..=opts.generations {
        let mut order: Vec<usize> = (0..np).collect();
        order.sort_by(|&a, &b| {
            if better(&scores[a], &scores[b]) {
                std::cmp::Ordering::Less
            } else if better(&scores[b], &scores[a]) {
                std::cmp::Ordering::Greater
            } else {
                a.cmp(&b)
            }
        });
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| {
                let mut rng = stream(opts.seed, g, i);
                let pb = order[index_below(&mut rng, n_best)];
                let mut r1 = index_below(&mut rng, np);
                while r1 == i {
                    r1 = index_below(&mut rng, np);
                }
                let mut r2 = index_below(&mut rng, np);
                while r2 == i || r2 == r1 {
                    r2 = index_below(&mut rng, np);
                }
                let jr = index_below(&mut rng, n);
                let x = &pop[i];
                (0..n)
                    .map(|j| {
                        if j == jr || rng.uniform() < opts.cr {
                            let v = x[j]
                                + opts.f * (pop[pb][j] - x[j])
                                + opts.f * (pop[r1][j] - pop[r2][j]);
                            let (lo, hi) = bounds[j];
                            if v < lo {
                                0.5 * (lo + x[j])
                            } else if v > hi {
                                0.5 * (hi + x[j])
                            } else {
                                v
                            }
                        } else {
                            x[j]
                        }
                    })
                    .collect()
            })
            .collect();
        let trial_scores = eval(&trials);
        evaluations += np;
        for (i, (t, s)) in trials.into_iter().zip(trial_scores).enumerate() {
            if !better(&scores[i], &s) {
                pop[i] = t;
                scores[i] = s;
            }
        }
        history.push(record(g, evaluations, &scores));
    }
    let b = best_index(&scores);
    Ok(DeResult {
        best_x: pop[b].clone(),
        best: scores[b].clone(),
        history,
        evaluations,
    })
}

/// The best member (the first of equals).
fn best_index<D>(scores: &[Scored<D>]) -> usize {
    let mut b = 0;
    for i in 1..scores.len() {
        if better(&scores[i], &scores[b]) {
            b = i;
        }
    }
    b
}

// ---------------------------------------------------------------------------------------------
// Launch energy
// ---------------------------------------------------------------------------------------------

/// Lowest energy the energy search considers [ft-lbf].
pub const MIN_SEARCH_ENERGY: f64 = 1.0;

/// The energy a search chose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyChoice {
    /// Chosen launch energy [ft-lbf] and its range [ft].
    pub energy_ft_lbf: f64,
    pub range_ft: f64,
    pub stalled: bool,
    /// Lowest energy known to stall above the flying side (20 when nothing stalls) [ft-lbf].
    pub cliff_ft_lbf: f64,
    /// Flights flown.
    pub flights: usize,
}

/// The best launch energy below the stall cliff, backed off by `backoff` [ft-lbf]: the cliff by
/// stepping down from 20 ft-lbf by 2 (and last to the lowest searched energy) to the first
/// energy that flies and bisecting on "stalled or not" above it (to `tol`), then a golden-section
/// search for the longest range on [top/2, top], top = (highest energy that flies) - backoff.
/// The best non-stalling flight flown at or below top is returned (all flights stalled: the
/// best of them). About 15 flights instead of a 60-flight sweep.
pub fn energy_search(
    glider: &Glider,
    backoff: f64,
    tol: f64,
    opts: &FlightOptions,
) -> Result<EnergyChoice> {
    check_backoff(backoff)?;
    let mut flights = 0;
    let mut seen: Vec<(f64, f64, bool)> = Vec::new();
    let mut fly = |e: f64, seen: &mut Vec<(f64, f64, bool)>| -> Result<(f64, bool)> {
        let (_, s) = competition_flight(glider, e, opts)?;
        flights += 1;
        seen.push((e, s.range_ft, s.stalled));
        Ok((s.range_ft, s.stalled))
    };
    let (_, stall_hi) = fly(MAX_LAUNCH_ENERGY, &mut seen)?;
    let mut hi = MAX_LAUNCH_ENERGY;
    let mut flying = MAX_LAUNCH_ENERGY;
    if stall_hi {
        // Slow launches can stall too (alpha rises as the glider sinks), so step down from
        // the top in 2 ft-lbf steps to the first energy that flies, then bisect the cliff.
        flying = f64::NAN;
        // The last step is the lowest energy searched itself, so a glider whose whole clean
        // band lies below the last 2 ft-lbf step (a light one: 1.0-1.68 ft-lbf) is found.
        let mut e = MAX_LAUNCH_ENERGY - 2.0;
        loop {
            let at = e.max(MIN_SEARCH_ENERGY);
            if !fly(at, &mut seen)?.1 {
                flying = at;
                break;
            }
            hi = at;
            if at <= MIN_SEARCH_ENERGY {
                break;
            }
            e -= 2.0;
        }
        if flying.is_finite() {
            let mut lo = flying;
            while hi - lo > tol {
                let mid = 0.5 * (lo + hi);
                if fly(mid, &mut seen)?.1 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            flying = lo;
        }
    }
    if flying.is_finite() {
        let top = (flying - backoff).max(MIN_SEARCH_ENERGY);
        if !seen.iter().any(|p| p.0 == top) {
            fly(top, &mut seen)?;
        }
        let a = (0.5 * top).max(MIN_SEARCH_ENERGY);
        if top - a > 0.25 {
            crate::numeric::golden_section_max(
                |e| fly(e, &mut seen).map(|(r, s)| if s { 0.0 } else { r }),
                a,
                top,
                0.25,
            )?;
        }
        let best = seen
            .iter()
            .filter(|p| !p.2 && p.0 <= top + 1e-12)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.total_cmp(&a.0)));
        if let Some(&(e, r, s)) = best {
            return Ok(EnergyChoice {
                energy_ft_lbf: e,
                range_ft: r,
                stalled: s,
                cliff_ft_lbf: if stall_hi { hi } else { MAX_LAUNCH_ENERGY },
                flights,
            });
        }
    }
    let &(e, r, s) = seen
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("flown");
    Ok(EnergyChoice {
        energy_ft_lbf: e,
        range_ft: r,
        stalled: s,
        cliff_ft_lbf: MIN_SEARCH_ENERGY,
        flights,
    })
}

// ---------------------------------------------------------------------------------------------
// The glider problem
// ---------------------------------------------------------------------------------------------

/// What the optimizer maximizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Objective {
    /// The calm-air competition range at the launch energy, a design variable.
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
}

impl Default for Stability {
    fn default() -> Self {
        Stability {
            static_margin_min: 0.05,
            static_margin_max: 0.40,
            spiral_doubling_min_s: 10.0,
            cn_beta_min: 0.0,
            convergent_modes: true,
        }
    }
}

/// One design variable.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Variable {
    pub name: &'static str,
    pub unit: &'static str,
    pub lower: f64,
    pub upper: f64,
}

const fn var(name: &'static str, unit: &'static str, lower: f64, upper: f64) -> Variable {
    Variable {
        name,
        unit,
        lower,
        upper,
    }
}

/// The design variables: a two-section main wing, a one-section tail and fin, tube, ballast,
/// airfoils (a value below 0.5 is NACA 0012, else 2412) and the launch energy.
pub const VARIABLES: [Variable; 27] = [
    var("wing semispan", "ft", 3.0, 6.0),
    var("wing inner section share of the semispan", "", 0.2, 0.9),
    var("wing root chord", "ft", 0.3, 1.2),
    var("wing break chord / root chord", "", 0.4, 1.0),
    var("wing tip chord / break chord", "", 0.3, 1.0),
    var("wing twist at the break", "deg", -4.0, 2.0),
    var("wing twist at the tip", "deg", -6.0, 2.0),
    var("wing inner dihedral", "deg", 0.0, 15.0),
    var("wing outer dihedral", "deg", 0.0, 25.0),
    var("wing inner sweep", "deg", -5.0, 10.0),
    var("wing outer sweep", "deg", -5.0, 20.0),
    var("wing mounting angle", "deg", 0.0, 8.0),
    var("wing airfoil (<0.5: NACA 0012, else 2412)", "", 0.0, 1.0),
    var("tail semispan", "ft", 0.4, 2.0),
    var("tail root chord", "ft", 0.2, 1.0),
    var("tail taper ratio", "", 0.4, 1.0),
    var("tail root quarter chord x", "ft", -5.5, -1.0),
    var("tail mounting angle", "deg", -4.0, 6.0),
    var("tail airfoil (<0.5: NACA 0012, else 2412)", "", 0.0, 1.0),
    var("fin span", "ft", 0.3, 1.5),
    var("fin root chord", "ft", 0.2, 1.0),
    var("fin taper ratio", "", 0.4, 1.0),
    var("fin root quarter chord x", "ft", -5.5, -1.0),
    var("tube fore end x", "ft", 0.0, 3.0),
    var("ballast outer diameter", "ft", 0.07, 0.4),
    var("ballast thickness", "ft", 0.003, 0.25),
    var(
        "ballast position along the tube (0 aft, 1 fore)",
        "",
        0.0,
        1.0,
    ),
];
/// Index of the launch-energy variable (after [`VARIABLES`]).
pub const ENERGY_VARIABLE: Variable = var("launch energy", "ft-lbf", 1.0, 20.0);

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
            elements: 10,
            final_elements: 20,
            rtol: 1e-6,
        }
    }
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
fn check_backoff(backoff: f64) -> Result<()> {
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
        // the shape of the first.
        let shape = problem.design(&problem.bounds().iter().map(|b| b.0).collect::<Vec<_>>());
        for n in [problem.options.elements, problem.options.final_elements] {
            crate::design::check_elements(
                &shape.surfaces,
                &LiftingLineOptions {
                    elements_per_semispan: n,
                    ..Default::default()
                },
            )?;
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

    fn energy_is_variable(&self) -> bool {
        !matches!(self.options.objective, Objective::Backoff { .. })
    }

    /// The variables in use.
    pub fn variables(&self) -> Vec<Variable> {
        let mut v = VARIABLES.to_vec();
        if self.energy_is_variable() {
            v.push(ENERGY_VARIABLE);
        }
        v
    }

    /// The design of a point (clamped to the bounds).
    pub fn design(&self, x: &[f64]) -> Design {
        let vars = self.variables();
        let x: Vec<f64> = x
            .iter()
            .zip(&vars)
            .map(|(v, b)| v.clamp(b.lower, b.upper))
            .collect();
        let t = &self.template;
        let (ih, iv) = tail_indices(t);
        let name =
            |i: Option<usize>, d: &str| i.map(|i| t.surfaces[i].name.clone()).unwrap_or(d.into());
        let im = t.surfaces.iter().position(|s| s.is_main);
        let (sw, fb, cr) = (x[0], x[1], x[2]);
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
        // A12: the tube's aft end at the aftmost root quarter chord.
        let aft = x[16].min(x[22]);
        let length = x[23] - aft;
        let thickness = x[25];
        let ballast_x = aft + x[26] * (length - thickness);
        let span = 2.0 * sw;
        let area = 2.0 * (sw * fb * 0.5 * (cr + cb) + sw * (1.0 - fb) * 0.5 * (cb + ct));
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

    /// The point of a design of the template's shape (one-section surfaces, as Table 2), if it
    /// has one; values outside the bounds are clamped.
    pub fn encode(&self, d: &Design) -> Option<Vec<f64>> {
        let (ih, iv) = tail_indices(d);
        let (ih, iv) = (ih?, iv?);
        let m = d.surfaces.iter().find(|s| s.is_main)?;
        let (h, v) = (&d.surfaces[ih], &d.surfaces[iv]);
        if m.sections.len() != 1 || h.sections.len() != 1 || v.sections.len() != 1 {
            return None;
        }
        let (w, hs, vs) = (&m.sections[0], &h.sections[0], &v.sections[0]);
        let g = |a: Airfoil| if a == Airfoil::Naca2412 { 0.75 } else { 0.25 };
        let cb = 0.5 * (w.root_chord + w.tip_chord);
        let fore = d.tube.aft_end_x + d.tube.length;
        let aft = h.root_quarter_chord[0].min(v.root_quarter_chord[0]);
        let mut x = vec![
            w.span,
            0.5,
            w.root_chord,
            cb / w.root_chord,
            w.tip_chord / cb,
            0.5 * (w.root_twist + w.tip_twist).to_degrees(),
            w.tip_twist.to_degrees(),
            w.dihedral.to_degrees(),
            w.dihedral.to_degrees(),
            w.sweep.to_degrees(),
            w.sweep.to_degrees(),
            (m.mounting_angle + w.root_twist).to_degrees(),
            g(w.airfoil),
            hs.span,
            hs.root_chord,
            hs.tip_chord / hs.root_chord,
            h.root_quarter_chord[0],
            h.mounting_angle.to_degrees(),
            g(hs.airfoil),
            vs.span,
            vs.root_chord,
            vs.tip_chord / vs.root_chord,
            v.root_quarter_chord[0],
            fore,
            d.ballast.outer_diameter,
            d.ballast.thickness,
            (d.ballast.aft_face_x - aft) / (fore - aft - d.ballast.thickness),
        ];
        if self.energy_is_variable() {
            x.push(d.launch_energy.unwrap_or(8.0));
        }
        for (v, b) in x.iter_mut().zip(self.variables()) {
            *v = v.clamp(b.lower, b.upper);
        }
        Some(x)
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

    /// Rules, derivatives, stability and the objective of a design with `elements` per
    /// semispan.
    pub fn assess_design(&self, d: &Design, elements: usize) -> Assessment {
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
        let options = LiftingLineOptions {
            elements_per_semispan: elements,
            ..Default::default()
        };
        let glider = derive_with(d, options).and_then(|r| {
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
        a.report = Some(report);
        if a.violation > 0.0 {
            a.glider = Some(glider);
            return a;
        }
        a.stage = Stage::Flight;
        let opts = self.flight_options();
        let result: Result<(f64, EnergyChoice)> = match self.options.objective {
            Objective::Range => {
                let e = d.launch_energy.unwrap_or(MAX_LAUNCH_ENERGY);
                competition_flight(&glider, e, &opts).map(|(_, s)| {
                    (
                        s.range_ft,
                        EnergyChoice {
                            energy_ft_lbf: e,
                            range_ft: s.range_ft,
                            stalled: s.stalled,
                            cliff_ft_lbf: f64::NAN,
                            flights: 1,
                        },
                    )
                })
            }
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
        let d = self.design(x);
        let a = self.assess_design(&d, self.options.elements);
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
    /// The optimizer's objective on this design (search elements).
    pub objective: f64,
    pub feasible: bool,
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

/// Everything `glidersim optimize` reports.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeReport {
    pub options: OptimizeOptions,
    pub variables: Vec<Variable>,
    pub best_x: Vec<f64>,
    pub history: Vec<Generation>,
    pub evaluations: usize,
    pub optimum: Evaluated,
    pub baseline: Evaluated,
    /// The optimum as a design file (with its launch energy) and its course JSON.
    pub design_json: serde_json::Value,
    pub course_json: serde_json::Value,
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
    let search = problem.assess_design(d, problem.options.elements);
    let full = problem.assess_design(d, problem.options.final_elements);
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
        feasible: search.violation == 0.0 && full.violation == 0.0,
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
        error: full.error.or(search.error),
    }
}

/// Optimize a design: the template's Table-2 shape (if it has one) and its design-steps
/// placement (if the steps succeed) seed the population; the optimum is re-derived at the
/// final element count and its launch energy set to the search's energy (Range and Gusts
/// objectives) or to the best energy backed off from the cliff (Backoff).
pub fn optimize(
    template: &Design,
    options: &OptimizeOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<OptimizeReport> {
    let mut problem = GliderProblem::new(template.clone(), options.clone())?;
    let mut de = options.de.clone();
    if de.initial.is_empty() {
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
    }
    problem.options.de = de.clone();
    let result = differential_evolution(&problem, &de, progress)?;
    if result.best.violation > 0.0 {
        return Err(Error::NoFeasibleDesign {
            evaluations: result.evaluations,
            blocked: problem.blocked(),
        });
    }
    let mut design = problem.design(&result.best_x);
    // The written energy, at the final element count and the default integrator: the
    // variable's energy if it still flies there without stalling, else (and always for the
    // Backoff objective) the energy search's.
    let full = problem.assess_design(&design, options.final_elements);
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
    let report = derive_with(
        &design,
        LiftingLineOptions {
            elements_per_semispan: options.final_elements,
            ..Default::default()
        },
    )?;
    let optimum = evaluate_for_report(&problem, &design);
    let baseline = evaluate_for_report(&problem, template);
    Ok(OptimizeReport {
        options: problem.options.clone(),
        variables: problem.variables(),
        best_x: result.best_x,
        history: result.history,
        evaluations: result.evaluations,
        optimum,
        baseline,
        design_json: crate::design::design_json(&design),
        course_json: report.course.to_value(),
        design,
    })
}

/// The history as CSV.
pub fn history_csv(history: &[Generation]) -> String {
    let mut s = String::from(
        "generation,evaluations,best_objective,best_violation,feasible_share,median_feasible_objective\n",
    );
    for h in history {
        s += &format!(
            "{},{},{:.6},{:.6e},{:.4},{:.6}\n",
            h.generation,
            h.evaluations,
            h.best_objective,
            h.best_violation,
            h.feasible_share,
            h.median_feasible_objective
        );
    }
    s
}
