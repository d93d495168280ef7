//! The cancellation token of the long runs.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

/// A long run's cancellation token (an optimizer search, a Monte Carlo) and a search's best
/// feasible objective so far, shared between the run and whoever watches it (a signal
/// handler's thread, a progress bar, Python). Clones
/// share one token. Tokens compare equal: they are not part of what a search computes.
#[derive(Debug, Clone)]
pub struct Control(Arc<ControlState>);

#[derive(Debug)]
struct ControlState {
    stop: AtomicBool,
    /// f64 bits of the best feasible objective (NaN: none yet).
    best: AtomicU64,
}

impl Default for Control {
    fn default() -> Self {
        Control(Arc::new(ControlState {
            stop: AtomicBool::new(false),
            best: AtomicU64::new(f64::NAN.to_bits()),
        }))
    }
}

impl PartialEq for Control {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Control {
    /// Ask the run to stop: a search evaluates no further candidate and returns its best; a
    /// Monte Carlo flies no further flight and ends with [`crate::Error::Cancelled`].
    pub fn stop(&self) {
        self.0.stop.store(true, Ordering::Relaxed);
    }
    pub fn is_stopped(&self) -> bool {
        self.0.stop.load(Ordering::Relaxed)
    }
    /// The best feasible objective found so far (after each generation), if any.
    pub fn best_objective(&self) -> Option<f64> {
        let v = f64::from_bits(self.0.best.load(Ordering::Relaxed));
        v.is_finite().then_some(v)
    }
    /// Record a search's best feasible objective (a non-finite one is not recorded).
    pub(crate) fn publish(&self, objective: f64) {
        if objective.is_finite() {
            self.0.best.store(objective.to_bits(), Ordering::Relaxed);
        }
    }
}
