//! Differential evolution of our own: L-SHADE (success-history adaptation of F and CR, an
//! archive of replaced parents, linear population size reduction) on current-to-pbest/1/bin,
//! Deb's feasibility rules, then a local stage about the best point (CMA-ES, [`super::cma`]); a
//! cancellation token and a wall-time budget checked between evaluations.
//!
//! Why differential evolution: selection only compares candidates, so the stall cliff of range
//! against energy (a drop from ~1,400 to ~110 ft) and failed or infeasible candidates cost
//! nothing but their rank; the constraints enter by Deb's rules (feasible beats infeasible,
//! less violation beats more, then the objective), with no penalty weights to tune; a
//! generation is one batch of independent evaluations, parallel with rayon. Its population
//! finds a basin; inside one, CMA-ES (ours, on the nalgebra the crate has: the `cmaes` crate
//! would bring a second) learns the correlated directions that a coordinate search crawled
//! along: on the glider, the last 90% of the budget as CMA-ES gave 83.8-97.6% (mean 91.7%) of
//! the then best known design (3,983.9 ft) on the bench's five seeds, where the former 15% of
//! pattern search gave 77.8-89.0% (mean 84.0%); against today's (4,097.1 ft) the same runs are
//! 81.5-94.9% (mean 89.2%), and with the washer balanced inside the margin limits 85.9-95.3%
//! (mean 89.5%; README).
//!
//! Reproducibility: every random number of candidate i in generation g comes from its own
//! SplitMix64 stream seeded by (seed, g, i), evaluations are collected in candidate order and
//! every reduction (memory update, archive, population reduction, the local stage's update) is serial, so a
//! seed gives the same result on any thread count. A search stopped early (the token, the time
//! limit) depends on when it stopped.

use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::SplitMix64;
use crate::tools::competition::percentile;
pub use crate::tools::control::Control;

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
    /// Score one point near one already scored (its parent): a problem may start an inner
    /// search of its own from what that one found. The default is [`Problem::evaluate`].
    fn evaluate_near(&self, x: &[f64], _near: &Scored<Self::Detail>) -> Scored<Self::Detail> {
        self.evaluate(x)
    }
}

/// Deb's rules: is `a` better than `b`?
///
/// A NaN objective ranks below every number and a NaN violation above every number, so that
/// the order stays total (a sort with an intransitive order may panic).
pub fn better<D>(a: &Scored<D>, b: &Scored<D>) -> bool {
    let low = |x: f64| if x.is_nan() { f64::NEG_INFINITY } else { x };
    let high = |x: f64| if x.is_nan() { f64::INFINITY } else { x };
    let (va, vb) = (high(a.violation), high(b.violation));
    let (oa, ob) = (low(a.objective), low(b.objective));
    if va > 0.0 || vb > 0.0 {
        va < vb || (va == vb && oa > ob)
    } else {
        oa > ob
    }
}

/// Why a search ended before its budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The token was set (Ctrl-C).
    Cancelled,
    /// The wall-time budget ran out.
    TimeLimit,
}

/// Options of [`differential_evolution`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DeOptions {
    /// Candidates of the initial population (at least 4).
    pub population: usize,
    /// The budget, in generations of the initial population: population x (generations + 1)
    /// evaluations in all, the local stage's included.
    pub generations: usize,
    /// Initial mutation factor F and crossover rate CR of every memory slot.
    pub f: f64,
    pub cr: f64,
    /// Slots of the success-history memory of F and CR (L-SHADE's H).
    pub memory: usize,
    /// Share of the population the "pbest" donor is drawn from.
    pub p_best: f64,
    /// Population at the end of the evolution (linear reduction from `population`; equal to
    /// `population`: no reduction).
    pub final_population: usize,
    /// Share of the budget left to the local stage (CMA-ES about the evolution's best point).
    pub polish: f64,
    pub seed: u64,
    /// Points placed in the initial population (clamped to the bounds), e.g. a baseline or a
    /// previous run's population.
    pub initial: Vec<Vec<f64>>,
    /// Wall-time budget [s] (None: the evaluation budget only).
    pub time_limit_s: Option<f64>,
    #[serde(skip)]
    pub control: Control,
}

impl Default for DeOptions {
    fn default() -> Self {
        DeOptions {
            population: 60,
            generations: 70,
            f: 0.5,
            cr: 0.5,
            memory: 6,
            p_best: 0.15,
            final_population: 8,
            polish: 0.9,
            seed: 1,
            initial: Vec::new(),
            time_limit_s: None,
            control: Control::default(),
        }
    }
}

impl DeOptions {
    /// Evaluations of the whole search: population x (generations + 1).
    pub fn budget(&self) -> usize {
        self.population
            .saturating_mul(self.generations.saturating_add(1))
    }
}

/// One generation of the history: of the evolution, or of the local stage (its samples).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Generation {
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: usize,
    /// Wall time since the search began [s].
    pub elapsed_s: f64,
    pub population: usize,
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
    /// The last population, best first (what a later run can start from).
    pub population: Vec<Vec<f64>>,
    /// Set when the search ended before its budget.
    pub stopped: Option<StopReason>,
}

/// The random stream of candidate `i` in generation `g`.
pub(super) fn stream(seed: u64, g: usize, i: usize) -> SplitMix64 {
    let mut h = SplitMix64::new(seed ^ 0x6A09_E667_F3BC_C908);
    let a = h.next_u64() ^ (g as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut h = SplitMix64::new(a);
    SplitMix64::new(h.next_u64() ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
}

fn index_below(rng: &mut SplitMix64, n: usize) -> usize {
    ((rng.uniform() * n as f64) as usize).min(n - 1)
}

pub(super) fn normal(rng: &mut SplitMix64) -> f64 {
    let u = 1.0 - rng.uniform();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * rng.uniform()).cos()
}

/// Tell the watchers of `control` the best candidate so far, if it is feasible.
fn publish<D>(control: &Control, s: &Scored<D>) {
    if s.violation == 0.0 {
        control.publish(s.objective);
    }
}

/// Order of indices, best first by Deb's rules, ties by index.
pub(super) fn ranking<D>(scores: &[Scored<D>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| {
        if better(&scores[a], &scores[b]) {
            std::cmp::Ordering::Less
        } else if better(&scores[b], &scores[a]) {
            std::cmp::Ordering::Greater
        } else {
            a.cmp(&b)
        }
    });
    order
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

/// The evaluation of a batch with the stop checks: `None` for a point not evaluated.
pub(super) struct Evaluator<'a, P: Problem> {
    problem: &'a P,
    control: &'a Control,
    deadline: Option<Instant>,
    progress: &'a (dyn Fn() + Sync),
}

impl<P: Problem> Evaluator<'_, P> {
    pub(super) fn halted(&self) -> Option<StopReason> {
        if self.control.is_stopped() {
            Some(StopReason::Cancelled)
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            Some(StopReason::TimeLimit)
        } else {
            None
        }
    }
    /// Score a batch, point k near `near[k]` where there is one ([`Problem::evaluate_near`]).
    pub(super) fn eval(
        &self,
        xs: &[Vec<f64>],
        near: &[&Scored<P::Detail>],
    ) -> Vec<Option<Scored<P::Detail>>> {
        xs.par_iter()
            .enumerate()
            .map(|(k, x)| {
                if self.halted().is_some() {
                    return None;
                }
                let s = match near.get(k) {
                    Some(n) => self.problem.evaluate_near(x, n),
                    None => self.problem.evaluate(x),
                };
                (self.progress)();
                Some(s)
            })
            .collect()
    }
}

/// Maximize a [`Problem`]: L-SHADE on current-to-pbest/1/bin, then CMA-ES about its best.
///
/// Each trial: v = x_i + F (x_pbest - x_i) + F (x_r1 - x_r2), x_pbest drawn from the best
/// `p_best` share, x_r2 from the population and the archive of replaced parents, each variable
/// taken from v with probability CR (one always), a bound crossed by v repaired to the midpoint
/// between the bound and x_i (so a search converges onto an active bound); F and CR drawn per
/// trial (Cauchy and normal, scale 0.1) about a random slot of the memory, whose slot of the
/// generation takes the improvement-weighted Lehmer means of the successful values. The trial
/// replaces x_i unless x_i is better (Deb's rules). The population shrinks linearly with the
/// evaluations from `population` to `final_population` (the worst leave). The last `polish`
/// share of the budget is CMA-ES started at the best point, its initial spread per variable
/// the last population's ([`super::cma::polish`]). A trial is scored near its parent and a
/// local sample near the best point ([`Problem::evaluate_near`]). `progress` is called once
/// per evaluation, from worker threads.
pub fn differential_evolution<P: Problem>(
    problem: &P,
    opts: &DeOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<DeResult<P::Detail>> {
    let start = Instant::now();
    let bounds = problem.bounds();
    let n = bounds.len();
    let np0 = opts.population;
    if np0 < 4 {
        return Err(Error::Invalid(format!(
            "differential evolution needs a population of at least 4, got {np0}"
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
    let np_min = opts.final_population.clamp(4, np0);
    let budget = opts.budget();
    // The local stage's share, if it allows a few generations (2 n points, at least one
    // population of it, n the free variables); else the evolution uses it.
    let free = super::cma::free_variables(&bounds);
    let polish_budget = Some(
        ((opts.polish.clamp(0.0, 1.0) * budget as f64) as usize).min(budget.saturating_sub(np0)),
    )
    .filter(|&b| free > 0 && b >= (2 * free).max(super::cma::population(free)))
    .unwrap_or(0);
    let de_budget = budget - polish_budget;
    let ev = Evaluator {
        problem,
        control: &opts.control,
        deadline: opts
            .time_limit_s
            .filter(|t| t.is_finite() && *t >= 0.0)
            .map(|t| start + Duration::from_secs_f64(t)),
        progress,
    };
    let clamp = |x: &mut Vec<f64>| {
        for (v, (a, b)) in x.iter_mut().zip(&bounds) {
            *v = v.clamp(*a, *b);
        }
    };
    let mut pop: Vec<Vec<f64>> = (0..np0)
        .map(|i| {
            let mut rng = stream(opts.seed, 0, i);
            bounds.iter().map(|(a, b)| rng.range(*a, *b)).collect()
        })
        .collect();
    for (k, x) in opts.initial.iter().take(np0).enumerate() {
        if x.len() != n {
            return Err(Error::Invalid(format!(
                "initial point {k} has {} variables, the problem {n}",
                x.len()
            )));
        }
        pop[k] = x.clone();
        clamp(&mut pop[k]);
    }
    let first = ev.eval(&pop, &[]);
    let mut scores = Vec::with_capacity(np0);
    let mut kept = Vec::with_capacity(np0);
    for (x, s) in pop.into_iter().zip(first) {
        if let Some(s) = s {
            kept.push(x);
            scores.push(s);
        }
    }
    let mut pop = kept;
    let mut evaluations = pop.len();
    if pop.is_empty() {
        return Err(Error::Invalid(
            "the search was stopped before any candidate was evaluated".into(),
        ));
    }
    let mut history: Vec<Generation> = Vec::new();
    let record = |g: usize,
                  evals: usize,
                  pop_len: usize,
                  best: &Scored<P::Detail>,
                  scores: &[Scored<P::Detail>]| {
        let mut feas: Vec<f64> = scores
            .iter()
            .filter(|s| s.violation == 0.0)
            .map(|s| s.objective)
            .collect();
        feas.sort_by(f64::total_cmp);
        Generation {
            generation: g,
            evaluations: evals,
            elapsed_s: start.elapsed().as_secs_f64(),
            population: pop_len,
            best_objective: best.objective,
            best_violation: best.violation,
            feasible_share: feas.len() as f64 / scores.len().max(1) as f64,
            median_feasible_objective: if feas.is_empty() {
                f64::NAN
            } else {
                percentile(&feas, 50.0)
            },
        }
    };
    let b = best_index(&scores);
    publish(&opts.control, &scores[b]);
    history.push(record(0, evaluations, pop.len(), &scores[b], &scores));
    let h = opts.memory.max(1);
    let mut m_f = vec![opts.f.clamp(0.05, 1.0); h];
    let mut m_cr = vec![opts.cr.clamp(0.0, 1.0); h];
    let mut slot = 0;
    let mut archive: Vec<Vec<f64>> = Vec::new();
    let mut stopped = ev.halted().filter(|_| evaluations < np0);
    let mut g = 0;
    while stopped.is_none() && evaluations < de_budget && pop.len() >= 4 {
        g += 1;
        let np = pop.len();
        let order = ranking(&scores);
        let n_best = ((opts.p_best * np as f64).ceil() as usize).clamp(2, np);
        let batch = np.min(de_budget - evaluations);
        let mut params = Vec::with_capacity(batch);
        let trials: Vec<Vec<f64>> = (0..batch)
            .map(|i| {
                let mut rng = stream(opts.seed, g, i);
                let k = index_below(&mut rng, h);
                let cr = (m_cr[k] + 0.1 * normal(&mut rng)).clamp(0.0, 1.0);
                let mut f = 0.0;
                for _ in 0..16 {
                    f = m_f[k] + 0.1 * (std::f64::consts::PI * (rng.uniform() - 0.5)).tan();
                    if f > 0.0 {
                        break;
                    }
                }
                let f = if f > 0.0 { f.min(1.0) } else { 0.5 * m_f[k] };
                params.push((f, cr));
                let pb = order[index_below(&mut rng, n_best)];
                let mut r1 = index_below(&mut rng, np);
                while r1 == i {
                    r1 = index_below(&mut rng, np);
                }
                let mut r2 = index_below(&mut rng, np + archive.len());
                while r2 == i || r2 == r1 {
                    r2 = index_below(&mut rng, np + archive.len());
                }
                let x2 = if r2 < np { &pop[r2] } else { &archive[r2 - np] };
                let jr = index_below(&mut rng, n);
                let x = &pop[i];
                (0..n)
                    .map(|j| {
                        if j == jr || rng.uniform() < cr {
                            let v = x[j] + f * (pop[pb][j] - x[j]) + f * (pop[r1][j] - x2[j]);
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
        let parents: Vec<&Scored<P::Detail>> = scores.iter().take(trials.len()).collect();
        let trial_scores = ev.eval(&trials, &parents);
        let mut success: Vec<(f64, f64, f64)> = Vec::new();
        let mut arch_rng = stream(opts.seed, g, usize::MAX);
        for (i, (t, s)) in trials.into_iter().zip(trial_scores).enumerate() {
            let Some(s) = s else {
                continue;
            };
            evaluations += 1;
            if better(&s, &scores[i]) {
                let p = &scores[i];
                let w = if p.violation > 0.0 {
                    p.violation - s.violation
                } else {
                    s.objective - p.objective
                };
                if w.is_finite() && w > 0.0 {
                    success.push((params[i].0, params[i].1, w));
                }
                let old = std::mem::replace(&mut pop[i], t);
                if archive.len() < np0 {
                    archive.push(old);
                } else {
                    let k = index_below(&mut arch_rng, archive.len());
                    archive[k] = old;
                }
                scores[i] = s;
            } else if !better(&scores[i], &s) {
                pop[i] = t;
                scores[i] = s;
            }
        }
        if !success.is_empty() {
            let sw: f64 = success.iter().map(|s| s.2).sum();
            let lehmer = |v: &dyn Fn(&(f64, f64, f64)) -> f64| {
                let num: f64 = success.iter().map(|s| s.2 / sw * v(s) * v(s)).sum();
                let den: f64 = success.iter().map(|s| s.2 / sw * v(s)).sum();
                if den > 0.0 {
                    num / den
                } else {
                    0.0
                }
            };
            m_f[slot] = lehmer(&|s| s.0).clamp(0.05, 1.0);
            m_cr[slot] = lehmer(&|s| s.1).clamp(0.0, 1.0);
            slot = (slot + 1) % h;
        }
        // Linear population size reduction: the worst leave.
        let target = (np0 as f64
            - (np0 - np_min) as f64 * evaluations as f64 / de_budget.max(1) as f64)
            .round()
            .max(np_min as f64) as usize;
        if target < pop.len() {
            let order = ranking(&scores);
            let mut keep: Vec<usize> = order[..target].to_vec();
            keep.sort_unstable();
            pop = keep.iter().map(|&k| pop[k].clone()).collect();
            scores = keep.iter().map(|&k| scores[k].clone()).collect();
            archive.truncate(target);
        }
        let b = best_index(&scores);
        publish(&opts.control, &scores[b]);
        history.push(record(g, evaluations, pop.len(), &scores[b], &scores));
        stopped = ev.halted();
    }
    // The local stage: CMA-ES about the best member, its initial spread the population's.
    let b = best_index(&scores);
    let mut best_x = pop[b].clone();
    let mut best = scores[b].clone();
    if stopped.is_none() && evaluations < budget {
        let local = super::cma::polish(
            &ev,
            &bounds,
            best_x.clone(),
            best.clone(),
            &spread(&pop, &bounds),
            budget - evaluations,
            opts.seed,
            g,
            &mut |s, generation, gen, evals| {
                publish(&opts.control, s);
                history.push(record(
                    gen,
                    evaluations + evals,
                    generation.len(),
                    s,
                    generation,
                ));
            },
        );
        evaluations += local.evaluations;
        best_x = local.x;
        best = local.score;
        stopped = local.stopped;
    }
    // The last population, best first, with the polished point in front.
    let order = ranking(&scores);
    let mut population: Vec<Vec<f64>> = vec![best_x.clone()];
    population.extend(order.iter().map(|&k| pop[k].clone()));
    Ok(DeResult {
        best_x,
        best,
        history,
        evaluations,
        population,
        stopped,
    })
}

/// The standard deviation of each variable over a population, as a share of its range (0 for
/// a fixed variable).
fn spread(pop: &[Vec<f64>], bounds: &[(f64, f64)]) -> Vec<f64> {
    let m = pop.len().max(1) as f64;
    bounds
        .iter()
        .enumerate()
        .map(|(j, (lo, hi))| {
            let w = hi - lo;
            if w <= 0.0 {
                return 0.0;
            }
            let mean = pop.iter().map(|x| x[j]).sum::<f64>() / m;
            let var = pop.iter().map(|x| (x[j] - mean).powi(2)).sum::<f64>() / m;
            var.sqrt() / w
        })
        .collect()
}
