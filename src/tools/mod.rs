//! Competition tools: the rules, scoring a field, the launch-energy sweep, gust Monte Carlo and
//! the steady-flight polar. Depends on [`crate::model`] and [`crate::sim`].

pub(crate) mod competition;
pub(crate) mod polar;

pub use competition::{
    collect_files, flight_at, montecarlo, percentile, rule_checks, run_seed, score, score_csv,
    sweep, Entry, MonteCarlo, RuleCheck, Run, Status, Sweep, SweepPoint,
};
pub use polar::{
    polar, simulated_range, to_csv, DragPolar, PolarOptions, PolarReport, SteadyFlight,
};
