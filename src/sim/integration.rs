//! Time integration of the 13-state equations of motion, with exact event location.
//!
//! Three methods: fixed-step classical RK4 and the adaptive error-controlled Dormand-Prince
//! pairs Dop853 (8(5,3), our own stepper in `dop853.rs`) and Dopri5 (5(4), `ode_solvers`). A terminal event g(y) = 0 (ground contact: height above ground) is
//! located inside the step where g changes sign by a safeguarded Newton iteration on
//! the sub-step length h, each iterate being the integrator's own solution from the
//! start of that step over h: the contact state is the method's solution at the contact
//! time, not the nearest step or an interpolant of lower order.

use std::cell::Cell;

use ode_solvers::dop_shared::{IntegrationError, Stats as SolverStats};
use ode_solvers::{Dopri5, OutputType, System};

use crate::error::{Error, Parameter, Result};
use crate::sim::dynamics::{normalize_quaternion, State};

/// Default fixed step of RK4 when neither the caller nor the file gives one [s].
pub const DEFAULT_RK4_STEP: f64 = 0.01;

/// Most steps of one integration (RK4, and each adaptive run): the trajectory is kept in
/// memory, about 110 bytes a step, so this bounds a flight at about 110 MB.
pub const MAX_STEPS: u64 = 1_000_000;

/// Loosest relative or absolute tolerance accepted: beyond it the adaptive methods take steps
/// so large that the solution is not the model's (a backwards 26 ft flight at rtol 1).
pub const MAX_TOLERANCE: f64 = 1e-3;

/// Integration method and its accuracy settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Classical 4th-order Runge-Kutta with fixed step `dt` [s].
    Rk4 { dt: f64 },
    /// Dormand-Prince 5(4), adaptive, scalar tolerances.
    Dopri5 { rtol: f64, atol: f64 },
    /// Dormand-Prince 8(5,3), adaptive, scalar tolerances.
    Dop853 { rtol: f64, atol: f64 },
}

impl Method {
    /// Short name as used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Dopri5 { .. } => "dopri5",
            Method::Dop853 { .. } => "dop853",
        }
    }
}

/// Work done by one integration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IntegrationStats {
    /// Accepted steps (event location not included).
    pub steps: u64,
    /// Rejected steps of the adaptive methods.
    pub rejected_steps: u64,
    /// Every right-hand-side evaluation, event location included.
    pub rhs_evaluations: u64,
}

/// Why an integration ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Termination {
    /// The event function reached zero at the last recorded point.
    Event,
    /// The time limit was reached first.
    TimeLimit,
}

/// Step-end states of one integration, starting with the initial state and ending
/// with the located event state (or the state at the time limit).
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    pub times: Vec<f64>,
    pub states: Vec<State>,
}

impl Trajectory {
    fn push(&mut self, t: f64, y: State) {
        self.times.push(t);
        self.states.push(y);
    }

    /// Time and state of the last point.
    pub fn last(&self) -> (f64, State) {
        (
            *self
                .times
                .last()
                .expect("trajectory starts with the initial state"),
            *self
                .states
                .last()
                .expect("trajectory starts with the initial state"),
        )
    }
}

/// Result of [`integrate`].
#[derive(Debug, Clone)]
pub struct Solution {
    pub trajectory: Trajectory,
    pub stats: IntegrationStats,
    pub termination: Termination,
}

/// A terminal event: `value` is positive before the event and crosses zero at it;
/// `rate` is its time derivative given the state and the state derivative.
pub trait Event {
    fn value(&self, y: &State) -> f64;
    fn rate(&self, y: &State, dy: &State) -> f64;
    /// |value| below which the event counts as located.
    fn tolerance(&self) -> f64;
}

/// One classical RK4 step.
#[inline]
pub fn rk4_step<F: Fn(f64, &State) -> State>(f: &F, t: f64, y: &State, h: f64) -> State {
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &(y + k1 * (0.5 * h)));
    let k3 = f(t + 0.5 * h, &(y + k2 * (0.5 * h)));
    let k4 = f(t + h, &(y + k3 * h));
    y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// Integrate y' = f(t, y) from (t0, y0) until `event` fires or
/// `t_max` is reached. The quaternion is renormalized after every RK4 step and in
/// every recorded state of the adaptive methods (their right-hand side uses the
/// normalized quaternion, so the physics never sees the drift).
pub fn integrate<F, E>(
    f: &F,
    y0: State,
    t0: f64,
    t_max: f64,
    method: Method,
    event: &E,
) -> Result<Solution>
where
    F: Fn(f64, &State) -> State,
    E: Event,
{
    integrate_with_breaks(f, y0, t0, t_max, method, event, &[])
}

/// [`integrate`] across known discontinuities of f in time (`breaks`, e.g. where gust events
/// start and end): no step straddles one. RK4 shortens the step that would cross a break;
/// the adaptive methods restart there, so their error control never fights a kink.
pub fn integrate_with_breaks<F, E>(
    f: &F,
    y0: State,
    t0: f64,
    t_max: f64,
    method: Method,
    event: &E,
    breaks: &[f64],
) -> Result<Solution>
where
    F: Fn(f64, &State) -> State,
    E: Event,
{
    let mut stops: Vec<f64> = breaks
        .iter()
        .copied()
        .filter(|&b| b > t0 && b < t_max)
        .collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    stops.push(t_max);
    let evals = Cell::new(0u64);
    let counted = |t: f64, y: &State| {
        evals.set(evals.get() + 1);
        f(t, y)
    };
    if !y0.iter().all(|v| v.is_finite()) {
        return Err(Error::Diverged {
            time: t0,
            what: "initial state is not finite".into(),
        });
    }
    let mut traj = Trajectory::default();
    traj.push(t0, y0);
    let mut stats = IntegrationStats::default();

    let crossed = match method {
        Method::Rk4 { dt } => {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(Error::out_of_range(
                    Parameter::TimeStep,
                    dt,
                    "must be positive",
                ));
            }
            let mut t = t0;
            let mut y = y0;
            let mut crossed = false;
            let mut next_stop = 0;
            while t < t_max {
                while stops[next_stop] <= t {
                    next_stop += 1;
                }
                let h = dt.min(stops[next_stop] - t);
                if stats.steps >= MAX_STEPS || t + h <= t {
                    return Err(Error::Integrator(format!(
                        "RK4 took {} steps of {dt:e} s and reached only t = {t:.6} s without ground contact: the time step is too small for this flight (or the flight does not come down)",
                        stats.steps
                    )));
                }
                let mut next = rk4_step(&counted, t, &y, h);
                normalize_quaternion(&mut next);
                stats.steps += 1;
                let t_next = t + h;
                check_finite(t_next, &next)?;
                traj.push(t_next, next);
                if event.value(&next) <= 0.0 {
                    crossed = true;
                    break;
                }
                t = t_next;
                y = next;
            }
            crossed
        }
        Method::Dopri5 { rtol, atol } | Method::Dop853 { rtol, atol } => {
            check_tolerances(rtol, atol)?;
            let mut rec = Recorder {
                f: &counted,
                event,
                traj: &mut traj,
                crossed: false,
                diverged: None,
                window: (f64::NEG_INFINITY, f64::INFINITY),
            };
            let mut start = (t0, y0);
            // Warm start after a break: half the last step the controller chose freely (the
            // final step of a segment is cut to the break), instead of a fresh initial-step
            // estimate and the rejections that follow it; half, because a gust event starting
            // at the break usually needs shorter steps (6% fewer evaluations than the full
            // step on 300 gusty flights). Zero asks for the estimate (first segment).
            let mut h_guess = 0.0;
            let mut segment_start = t0;
            for &stop in &stops {
                let first = rec.traj.times.len();
                let (lo, hi) = (segment_start.next_up(), stop.next_down());
                // Breaks an ulp apart leave no open interval: clamp to the closed one.
                rec.window = if lo <= hi {
                    (lo, hi)
                } else {
                    (segment_start, stop)
                };
                segment_start = stop;
                let res = run_adaptive(
                    method, &mut rec, start.0, stop, start.1, rtol, atol, h_guess,
                );
                if let Some(t) = rec.diverged {
                    return Err(Error::Diverged {
                        time: t,
                        what: "state became non-finite".into(),
                    });
                }
                let s = res.map_err(|e| {
                    Error::Integrator(explain_adaptive(&e.to_string(), rec.traj.last().0, rtol))
                })?;
                stats.steps += s.accepted_steps as u64;
                stats.rejected_steps += s.rejected_steps as u64;
                if rec.crossed {
                    break;
                }
                let times = &rec.traj.times;
                if times.len() >= first + 2 {
                    h_guess = 0.5 * (times[times.len() - 2] - times[times.len() - 3]);
                }
                start = rec.traj.last();
            }
            rec.crossed
        }
    };

    let termination = if crossed {
        let n = traj.times.len();
        let (ta, ya) = (traj.times[n - 2], traj.states[n - 2]);
        let (tb, yb) = (traj.times[n - 1], traj.states[n - 1]);
        let step_to = |h: f64| advance(&counted, method, ta, &ya, h);
        let (h, y) = locate(&counted, event, ta, tb - ta, &ya, &yb, step_to)?;
        traj.times[n - 1] = ta + h;
        traj.states[n - 1] = y;
        Termination::Event
    } else {
        Termination::TimeLimit
    };
    stats.rhs_evaluations = evals.get();
    Ok(Solution {
        trajectory: traj,
        stats,
        termination,
    })
}

/// The method's own solution from (ta, ya) over a step of length h > 0: one RK4 step, or a
/// fresh adaptive run to ta + h with the same tolerances. Used for event location and for
/// dense sampling of a finished integration.
pub fn advance<F: Fn(f64, &State) -> State>(
    f: &F,
    method: Method,
    ta: f64,
    ya: &State,
    h: f64,
) -> Result<State> {
    let mut y = match method {
        Method::Rk4 { .. } => rk4_step(f, ta, ya, h),
        Method::Dopri5 { rtol, atol } | Method::Dop853 { rtol, atol } => {
            let mut sub = Trajectory::default();
            let mut rec = Recorder {
                f,
                event: &Never,
                traj: &mut sub,
                crossed: false,
                diverged: None,
                window: (f64::NEG_INFINITY, f64::INFINITY),
            };
            run_adaptive(method, &mut rec, ta, ta + h, *ya, rtol, atol, 0.0)
                .map_err(|e| Error::Integrator(e.to_string()))?;
            if let Some(t) = rec.diverged {
                return Err(Error::Diverged {
                    time: t,
                    what: "state became non-finite".into(),
                });
            }
            sub.last().1
        }
    };
    normalize_quaternion(&mut y);
    Ok(y)
}

/// The state of a finished integration at time t (between its first and last point): the
/// recorded state where t is a step end, else [`advance`] from the step end before t.
pub fn state_at<F: Fn(f64, &State) -> State>(
    f: &F,
    method: Method,
    traj: &Trajectory,
    t: f64,
) -> Result<State> {
    let tol = 1e-12 * t.abs().max(1.0);
    let i = traj.times.partition_point(|&ti| ti <= t).saturating_sub(1);
    // A step end within rounding of t (accumulated step times drift by ulps) is t itself.
    if let Some(&tn) = traj.times.get(i + 1) {
        if (tn - t).abs() <= tol {
            return Ok(traj.states[i + 1]);
        }
    }
    let (ti, yi) = (traj.times[i], traj.states[i]);
    let h = t - ti;
    if h <= tol {
        return Ok(yi);
    }
    advance(f, method, ti, &yi, h)
}

fn check_finite(t: f64, y: &State) -> Result<()> {
    if y.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::Diverged {
            time: t,
            what: "state became non-finite".into(),
        })
    }
}

fn check_tolerances(rtol: f64, atol: f64) -> Result<()> {
    let ok = |x: f64| x > 0.0 && x <= MAX_TOLERANCE;
    let allowed = format!("must be in (0, {MAX_TOLERANCE:e}]");
    if !ok(rtol) {
        return Err(Error::out_of_range(
            Parameter::RelativeTolerance,
            rtol,
            allowed,
        ));
    }
    if !ok(atol) {
        return Err(Error::out_of_range(
            Parameter::AbsoluteTolerance,
            atol,
            allowed,
        ));
    }
    Ok(())
}

/// The adaptive integrator's own message ("Stopped at x = 0. Step size underflow", "Need more
/// than 1000000 steps") with the time reached and the likely cause.
fn explain_adaptive(message: &str, time: f64, rtol: f64) -> String {
    let cause = if message.contains("underflow") {
        "the step size fell below what the time resolves: the model is singular or non-finite here (an atmosphere outside its range, a state the aerodynamics cannot evaluate)"
    } else if message.contains("steps") {
        "more than a million steps: the flight does not come down within the time limit, or the model is stiff at this tolerance"
    } else if message.contains("stiff") {
        "the problem became stiff: try the RK4 integrator with a small step, or check the inertias"
    } else {
        "see the integrator's message"
    };
    format!("{message} (at t = {time:.6} s, rtol {rtol:e}): {cause}")
}

/// Safeguarded Newton iteration for g(y(ta + h)) = 0 on 0 < h <= step, with g(ya) > 0 >= g(yb).
fn locate<F, E, A>(
    f: &F,
    event: &E,
    ta: f64,
    step: f64,
    ya: &State,
    yb: &State,
    advance: A,
) -> Result<(f64, State)>
where
    F: Fn(f64, &State) -> State,
    E: Event,
    A: Fn(f64) -> Result<State>,
{
    let (ga, gb) = (event.value(ya), event.value(yb));
    let (mut lo, mut hi) = (0.0, step);
    if gb == 0.0 {
        return Ok((step, *yb));
    }
    let mut h = step * ga / (ga - gb);
    let mut best = (step, *yb, gb.abs());
    for _ in 0..60 {
        let y = advance(h)?;
        let g = event.value(&y);
        if g.abs() < best.2 {
            best = (h, y, g.abs());
        }
        if g.abs() <= event.tolerance() {
            return Ok((h, y));
        }
        if g > 0.0 {
            lo = h;
        } else {
            hi = h;
        }
        let rate = event.rate(&y, &f(ta + h, &y));
        let newton = h - g / rate;
        h = if rate.is_finite() && rate != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 4.0 * f64::EPSILON * step.max(1.0) {
            break;
        }
    }
    Ok((best.0, best.1))
}

/// An event that never fires: integrate to the time limit.
pub struct Never;

impl Event for Never {
    fn value(&self, _: &State) -> f64 {
        1.0
    }
    fn rate(&self, _: &State, _: &State) -> f64 {
        0.0
    }
    fn tolerance(&self) -> f64 {
        0.0
    }
}

/// Bridges our right-hand side and event into the adaptive integrators (`ode_solvers`'
/// `System` for Dopri5, [`Recorder::accept`] for our Dop853): records every accepted step
/// and stops at the first step whose end is past the event.
struct Recorder<'a, F, E> {
    f: &'a F,
    event: &'a E,
    traj: &'a mut Trajectory,
    crossed: bool,
    diverged: Option<f64>,
    /// Times handed to f are clamped into this window, the open interval between two breaks,
    /// so f is evaluated on the segment's own side of each break: a stage at the break itself
    /// (or an ulp past it) sees the limit from inside, not the field after the jump, which
    /// would wreck the error estimate of the steps next to it.
    window: (f64, f64),
}

/// The state handed to `ode_solvers` (only its Dopri5 now): ours plus time as a 14th
/// component with t' = 1.
///
/// It was introduced because ode_solvers 0.6.2's Dop853 tableau has c12 = 0 instead of 1
/// (its 12th stage at the wrong time in a flight through gusts); Dop853 is now our own
/// (`dop853.rs`), which needs none of this. Dopri5 keeps it so that its steps, whose error
/// norm counts the 14th component, stay those of the published figures.
type Augmented = nalgebra::SVector<f64, 14>;

fn augment(y: &State, t: f64) -> Augmented {
    Augmented::from_iterator(y.iter().copied().chain([t]))
}

fn split_time(y: &Augmented) -> (State, f64) {
    (y.fixed_rows::<13>(0).into_owned(), y[13])
}

impl<F, E> System<f64, Augmented> for &mut Recorder<'_, F, E>
where
    F: Fn(f64, &State) -> State,
    E: Event,
{
    fn system(&self, _x: f64, y: &Augmented, dy: &mut Augmented) {
        let (state, t) = split_time(y);
        let d = (self.f)(t.clamp(self.window.0, self.window.1), &state);
        dy.fixed_rows_mut::<13>(0).copy_from(&d);
        dy[13] = 1.0;
    }

    fn solout(&mut self, t: f64, y: &Augmented, _dy: &Augmented) -> bool {
        if !y[13].is_finite() {
            self.diverged = Some(t);
            return true;
        }
        self.accept(t, &split_time(y).0)
    }
}

impl<F, E> Recorder<'_, F, E>
where
    E: Event,
{
    /// Record an accepted step end; true stops the run (non-finite state, or past the event).
    fn accept(&mut self, t: f64, y: &State) -> bool {
        if !y.iter().all(|v| v.is_finite()) {
            self.diverged = Some(t);
            return true;
        }
        let mut y = *y;
        normalize_quaternion(&mut y);
        self.traj.push(t, y);
        if self.event.value(&y) <= 0.0 {
            self.crossed = true;
            return true;
        }
        false
    }
}

#[allow(clippy::too_many_arguments)]
fn run_adaptive<F, E>(
    method: Method,
    rec: &mut Recorder<'_, F, E>,
    t0: f64,
    t1: f64,
    y0: State,
    rtol: f64,
    atol: f64,
    h0: f64,
) -> std::result::Result<SolverStats, IntegrationError>
where
    F: Fn(f64, &State) -> State,
    E: Event,
{
    // The library's defaults, except that its stiffness test is off: near-zero airspeed in a
    // stall makes steps small for a while, which is not stiffness, and the run must go on.
    let h_max = t1 - t0;
    let y0a = augment(&y0, t0);
    match method {
        Method::Dopri5 { .. } => {
            let mut s = Dopri5::from_param(
                rec,
                t0,
                t1,
                h_max,
                y0a,
                rtol,
                atol,
                0.9,
                0.04,
                0.2,
                10.0,
                h_max,
                h0.min(h_max),
                MAX_STEPS as u32,
                u32::MAX,
                OutputType::Sparse,
            );
            s.integrate()
        }
        Method::Dop853 { .. } => {
            let (f, window) = (rec.f, rec.window);
            let mut rhs = |t: f64, y: &State| f(t.clamp(window.0, window.1), y);
            let mut accepted = |t: f64, y: &State| rec.accept(t, y);
            crate::sim::dop853::integrate(
                &mut rhs,
                t0,
                t1,
                y0,
                rtol,
                atol,
                h0,
                MAX_STEPS,
                &mut accepted,
            )
            .map(|s| SolverStats {
                num_eval: s.evaluations as u32,
                accepted_steps: s.accepted as u32,
                rejected_steps: s.rejected as u32,
            })
            .map_err(|e| match e {
                crate::sim::dop853::Failure::TooManySteps { t, steps } => {
                    IntegrationError::MaxNumStepReached {
                        x: t,
                        n_step: steps as u32,
                    }
                }
                crate::sim::dop853::Failure::StepUnderflow { t } => {
                    IntegrationError::StepSizeUnderflow { x: t }
                }
            })
        }
        Method::Rk4 { .. } => unreachable!("RK4 is integrated directly"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Event: component 0 (a "height") reaches zero.
    struct Zero0;
    impl Event for Zero0 {
        fn value(&self, y: &State) -> f64 {
            y[0]
        }
        fn rate(&self, _: &State, dy: &State) -> f64 {
            dy[0]
        }
        fn tolerance(&self) -> f64 {
            1e-13
        }
    }

    fn harmonic(_t: f64, y: &State) -> State {
        // y0' = y1, y1' = -y0 (height oscillates as cos t); quaternion at rest.
        let mut d = State::zeros();
        d[0] = y[1];
        d[1] = -y[0];
        d
    }

    fn start() -> State {
        let mut y = State::zeros();
        y[0] = 1.0;
        y[9] = 1.0;
        y
    }

    #[test]
    fn events_are_located_at_the_exact_root() {
        // cos t first reaches zero at pi/2.
        for method in [
            Method::Rk4 { dt: 0.01 },
            Method::Dopri5 {
                rtol: 1e-12,
                atol: 1e-12,
            },
            Method::Dop853 {
                rtol: 1e-12,
                atol: 1e-12,
            },
        ] {
            let s = integrate(&harmonic, start(), 0.0, 10.0, method, &Zero0).unwrap();
            assert_eq!(s.termination, Termination::Event);
            let (t, y) = s.trajectory.last();
            // RK4 at dt = 0.01: global error ~ dt^4/120 ~ 1e-10.
            let tol = if let Method::Rk4 { .. } = method {
                1e-9
            } else {
                1e-10
            };
            assert!(
                (t - std::f64::consts::FRAC_PI_2).abs() < tol,
                "{}: {t}",
                method.name()
            );
            assert!(y[0].abs() <= 1e-13);
        }
    }

    #[test]
    fn time_dependent_systems_are_integrated_at_the_right_stage_times() {
        // y' = cos t gives sin t; ode_solvers' Dop853 alone gets this wrong (see Augmented).
        let f = |t: f64, _y: &State| {
            let mut d = State::zeros();
            d[0] = t.cos();
            d
        };
        let mut y0 = State::zeros();
        y0[9] = 1.0;
        for m in [
            Method::Rk4 { dt: 0.01 },
            Method::Dopri5 {
                rtol: 1e-10,
                atol: 1e-10,
            },
            Method::Dop853 {
                rtol: 1e-10,
                atol: 1e-10,
            },
        ] {
            let s = integrate(&f, y0, 0.0, 60.0, m, &Never).unwrap();
            let (t, y) = s.trajectory.last();
            assert!(
                (y[0] - t.sin()).abs() < 1e-8,
                "{}: {} vs {}",
                m.name(),
                y[0],
                t.sin()
            );
            if !matches!(m, Method::Rk4 { .. }) {
                assert!(
                    s.stats.steps < 2000,
                    "{}: {} steps",
                    m.name(),
                    s.stats.steps
                );
            }
        }
    }

    #[test]
    fn time_limit_is_reported() {
        let s = integrate(
            &harmonic,
            start(),
            0.0,
            1.0,
            Method::Rk4 { dt: 0.1 },
            &Zero0,
        )
        .unwrap();
        assert_eq!(s.termination, Termination::TimeLimit);
        assert!((s.trajectory.last().0 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn divergence_is_reported_with_its_time() {
        let blow_up = |_t: f64, y: &State| {
            let mut d = State::zeros();
            d[1] = y[1] * y[1];
            d
        };
        let mut y0 = start();
        y0[1] = 1.0; // y1 = 1/(1 - t) blows up at t = 1
        let e = integrate(&blow_up, y0, 0.0, 5.0, Method::Rk4 { dt: 0.01 }, &Zero0).unwrap_err();
        match e {
            Error::Diverged { time, .. } => assert!(time > 0.9 && time < 1.2, "{time}"),
            other => panic!("{other}"),
        }
    }
}
