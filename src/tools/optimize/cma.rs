//! The local stage of the search: CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial",
//! 2016: weighted recombination of the best half, cumulative step-size adaptation, rank-one
//! and rank-mu covariance updates) about the evolution's best point, in coordinates scaled to
//! each variable's range, with the candidates ranked by Deb's rules; restarted about the best
//! point with twice the population when its step has collapsed (IPOP).
//!
//! Why CMA-ES after the evolution: the evolution's last population sits in one basin whose
//! directions of improvement are correlated (a wing that grows wants the tail to follow); a
//! coordinate search moves along one variable at a time, CMA-ES learns those directions from
//! its samples. It only compares candidates, as the evolution does, so the stall fold and the
//! constraints enter the same way.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::de::{better, normal, ranking, stream, Evaluator, Problem, Scored, StopReason};

/// Smallest and largest initial spread of a variable (shares of its range): the evolution's
/// population can have collapsed along a variable; a uniform one spreads 0.29, and the local
/// stage starts within a basin of its best. On the glider, five seeds each (README; the
/// ceiling and the local share were varied together, on this stage's first version, before
/// its weights for odd lambda and the cap on projected steps were corrected): 0.2 with 90% of the budget local gave a
/// mean of 91.6% of the then best known design, 0.3 with 97% 85.1%, 0.1 with 75% 89.8%.
const SPREAD_FLOOR: f64 = 0.005;
const SPREAD_CEILING: f64 = 0.2;

/// A step (times the largest axis of the covariance, in shares of the ranges) below which a
/// run has converged and restarts.
const STEP_FLOOR: f64 = 1e-5;

/// Called after every generation with the best so far, the generation's scores (its
/// population), the generation's number and the evaluations the stage has made.
pub(crate) type Record<'a, D> = dyn FnMut(&Scored<D>, &[Scored<D>], usize, usize) + 'a;

/// What the local stage found and spent.
pub(crate) struct Local<D> {
    pub x: Vec<f64>,
    pub score: Scored<D>,
    pub evaluations: usize,
    pub stopped: Option<StopReason>,
}

/// The free variables of `bounds` (upper above lower): the dimensions of the local stage.
pub(crate) fn free_variables(bounds: &[(f64, f64)]) -> usize {
    bounds.iter().filter(|(a, b)| b > a).count()
}

/// Hansen's default population for `n` variables, 4 + floor(3 ln n) (13 for 27).
pub(crate) fn population(n: usize) -> usize {
    4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
}

/// The strategy's constants for `n` variables and `lambda` samples (Hansen's defaults).
struct Constants {
    mu: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    /// E|N(0, I)|.
    chi_n: f64,
    /// The Mahalanobis length a projected sample's step is capped to, sqrt(n) + 2n/(n + 2).
    c_y: f64,
}

impl Constants {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| (0.5 * (lambda as f64 + 1.0)).ln() - ((i + 1) as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        Constants {
            c_y: nf.sqrt() + 2.0 * nf / (nf + 2.0),
            mu,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }
}

/// CMA-ES from the point `x0` (scored `s0`) with an initial spread per variable (`spread`,
/// shares of its range, clamped to [`SPREAD_FLOOR`], [`SPREAD_CEILING`]) for at most `budget`
/// evaluations. A sample outside the box is evaluated and recombined at its projection onto
/// the box (its step capped to the Mahalanobis length sqrt(n) + 2n/(n + 2), n the free
/// variables), so that a run settles onto an active bound. `record(best, scores, generation,
/// evaluations)` is called after every generation; the generations are numbered on from
/// `first_generation`, and the random numbers of sample i of generation g come from the
/// stream of (seed, g, i).
#[allow(clippy::too_many_arguments)]
pub(crate) fn polish<P: Problem>(
    ev: &Evaluator<'_, P>,
    bounds: &[(f64, f64)],
    x0: Vec<f64>,
    s0: Scored<P::Detail>,
    spread: &[f64],
    budget: usize,
    seed: u64,
    first_generation: usize,
    record: &mut Record<'_, P::Detail>,
) -> Local<P::Detail> {
    let n = bounds.len();
    let mut out = Local {
        x: x0,
        score: s0,
        evaluations: 0,
        stopped: None,
    };
    let width: Vec<f64> = bounds.iter().map(|(a, b)| b - a).collect();
    // The strategy's constants count the free variables only: a fixed one (lower == upper)
    // has no axis in C, and counting it would size the step-size path for a space it lacks.
    let free = free_variables(bounds);
    if free == 0 {
        return out;
    }
    let to_unit = |x: &[f64]| -> DVector<f64> {
        DVector::from_iterator(
            n,
            x.iter()
                .zip(bounds)
                .zip(&width)
                .map(|((v, (a, _)), w)| if *w > 0.0 { (v - a) / w } else { 0.0 }),
        )
    };
    let from_unit = |u: &DVector<f64>| -> Vec<f64> {
        u.iter()
            .zip(bounds)
            .zip(&width)
            .map(|((v, (a, _)), w)| a + v.clamp(0.0, 1.0) * w)
            .collect()
    };
    let spread: Vec<f64> = spread
        .iter()
        .zip(&width)
        .map(|(s, w)| {
            if *w > 0.0 {
                s.clamp(SPREAD_FLOOR, SPREAD_CEILING)
            } else {
                0.0
            }
        })
        .collect();
    let mut lambda = population(free);
    let mut g = first_generation;
    'restarts: while out.stopped.is_none() && out.evaluations + lambda <= budget {
        let k = Constants::new(free, lambda);
        let mut mean = to_unit(&out.x);
        let mut sigma = 1.0;
        let mut c =
            DMatrix::from_diagonal(&DVector::from_iterator(n, spread.iter().map(|s| s * s)));
        let mut p_sigma = DVector::zeros(n);
        let mut p_c = DVector::zeros(n);
        let mut generations_of_run = 0usize;
        while out.stopped.is_none() && out.evaluations + lambda <= budget {
            g += 1;
            generations_of_run += 1;
            // C = B diag(d^2) B^T; a sample is m + sigma B diag(d) z.
            let eig = SymmetricEigen::new(c.clone());
            let b = eig.eigenvectors;
            let d = eig.eigenvalues.map(|e| e.max(0.0).sqrt());
            let samples: Vec<DVector<f64>> = (0..lambda)
                .map(|i| {
                    let mut rng = stream(seed, g, i);
                    let z = DVector::from_fn(n, |_, _| normal(&mut rng));
                    let u = &mean + sigma * (&b * d.component_mul(&z));
                    // A fixed variable stays at 0 exactly: its axis of C is zero only up to
                    // the eigensolver's rounding where free variables lie on both sides of it.
                    DVector::from_fn(n, |j, _| {
                        if width[j] > 0.0 {
                            u[j].clamp(0.0, 1.0)
                        } else {
                            0.0
                        }
                    })
                })
                .collect();
            let points: Vec<Vec<f64>> = samples.iter().map(&from_unit).collect();
            let near = vec![&out.score; points.len()];
            let scores = ev.eval(&points, &near);
            let (mut kept, mut kept_scores) = (Vec::with_capacity(lambda), Vec::new());
            for ((u, x), s) in samples.into_iter().zip(points).zip(scores) {
                let Some(s) = s else {
                    continue;
                };
                out.evaluations += 1;
                if better(&s, &out.score) {
                    out.score = s.clone();
                    out.x = x;
                }
                kept.push(u);
                kept_scores.push(s);
            }
            if !kept_scores.is_empty() {
                record(&out.score, &kept_scores, g, out.evaluations);
            }
            out.stopped = ev.halted();
            if kept.len() < lambda {
                break 'restarts;
            }
            let order = ranking(&kept_scores);
            // C^(-1/2) y = B diag(1/d) B^T y (axes of zero length contribute nothing).
            let inv_d = d.map(|v| if v > 0.0 { 1.0 / v } else { 0.0 });
            let whiten = |y: &DVector<f64>| &b * inv_d.component_mul(&(b.transpose() * y));
            // The selected steps y = (u - m) / sigma of the projected samples, each capped to
            // the Mahalanobis length c_y (Hansen's handling of repaired samples): a projection
            // along a short axis of C would otherwise read as a long step and inflate sigma.
            let ys: Vec<DVector<f64>> = order[..k.mu]
                .iter()
                .map(|&i| {
                    let y = (&kept[i] - &mean) / sigma;
                    let length = whiten(&y).norm();
                    if length > k.c_y {
                        y * (k.c_y / length)
                    } else {
                        y
                    }
                })
                .collect();
            let mut step = DVector::zeros(n);
            for (w, y) in k.weights.iter().zip(&ys) {
                step += *w * y;
            }
            mean += sigma * &step;
            let whitened = whiten(&step);
            p_sigma = (1.0 - k.c_sigma) * &p_sigma
                + (k.c_sigma * (2.0 - k.c_sigma) * k.mu_eff).sqrt() * whitened;
            let norm_ps = p_sigma.norm();
            let decay = 1.0 - (1.0 - k.c_sigma).powi(2 * generations_of_run as i32);
            let h_sigma = norm_ps / decay.sqrt() < (1.4 + 2.0 / (free as f64 + 1.0)) * k.chi_n;
            let h = if h_sigma { 1.0 } else { 0.0 };
            p_c = (1.0 - k.c_c) * &p_c + h * (k.c_c * (2.0 - k.c_c) * k.mu_eff).sqrt() * &step;
            let mut rank_mu = DMatrix::zeros(n, n);
            for (w, y) in k.weights.iter().zip(&ys) {
                rank_mu += *w * y * y.transpose();
            }
            c = (1.0 - k.c_1 - k.c_mu) * &c
                + k.c_1 * (&p_c * p_c.transpose() + (1.0 - h) * k.c_c * (2.0 - k.c_c) * &c)
                + k.c_mu * rank_mu;
            c = 0.5 * (&c + c.transpose());
            sigma *= ((k.c_sigma / k.d_sigma) * (norm_ps / k.chi_n - 1.0)).exp();
            let largest = c.diagonal().max().max(0.0).sqrt();
            // Converged, or the step is no number (a NaN compares false): restart.
            let step_size = sigma * largest;
            if step_size.is_nan() || step_size <= STEP_FLOOR || !sigma.is_finite() {
                break;
            }
        }
        lambda *= 2;
    }
    out
}
