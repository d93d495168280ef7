//! Competition tools: the rules, scoring a field, the launch-energy sweep, gust Monte Carlo and
//! the steady-flight polar. Depends on [`crate::model`] and [`crate::sim`].

pub(crate) mod competition;
pub(crate) mod optimizer;
pub(crate) mod polar;

pub use competition::{
    check_sweep, check_threads, collect_files, flight_at, gust_flight, montecarlo, montecarlo_with,
    percentile, point, rule_checks, run_seed, score, score_csv, sweep, sweep_with, Cliff, Entry,
    GustCriterion, GustyBest, Margin, MonteCarlo, RuleCheck, Run, RunFailure, Stats, Status, Sweep,
    SweepFailure, SweepOptions, SweepPoint, GUST_HORIZON, MAX_SWEEP_POINTS, MAX_THREADS_PER_CORE,
    MIN_SWEEP_TOLERANCE, MONTECARLO_TOLERANCE, SPIRAL_BANK_LIMIT_DEG,
};
pub use optimizer::{
    better, differential_evolution, energy_search, evaluate_for_report, history_csv, optimize,
    Assessment, ConstraintMargin, DeOptions, DeResult, EnergyChoice, Evaluated, Generation,
    GliderProblem, ModeSummary, Objective, OptimizeOptions, OptimizeReport, Outcome, Problem,
    Scored, Stability, Stage, Variable, ENERGY_VARIABLE, MIN_SEARCH_ENERGY, VARIABLES,
};
pub use polar::{
    polar, simulated_range, to_csv, AerodynamicCenter, DragPolar, PolarOptions, PolarReport,
    SteadyFlight,
};
