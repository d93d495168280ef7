//! Competition tools: the rules, scoring a field, the launch-energy sweep, gust Monte Carlo and
//! the steady-flight polar. Depends on [`crate::model`] and [`crate::sim`].

pub(crate) mod competition;
pub(crate) mod optimizer;
pub(crate) mod polar;

pub use competition::{
    collect_files, flight_at, montecarlo, percentile, rule_checks, run_seed, score, score_csv,
    sweep, Entry, MonteCarlo, RuleCheck, Run, Status, Sweep, SweepPoint,
};
pub use polar::{
    polar, simulated_range, to_csv, DragPolar, PolarOptions, PolarReport, SteadyFlight,
};
pub use optimizer::{
    better, differential_evolution, energy_search, evaluate_for_report, history_csv, optimize,
    Assessment, ConstraintMargin, DeOptions, DeResult, EnergyChoice, Evaluated, Generation,
    GliderProblem, ModeSummary, Objective, OptimizeOptions, OptimizeReport, Outcome, Problem,
    Scored, Stability, Stage, Variable, ENERGY_VARIABLE, MIN_SEARCH_ENERGY, VARIABLES,
};
