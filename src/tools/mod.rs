//! Competition tools: the rules, scoring a field, the launch-energy sweep, gust Monte Carlo,
//! the steady-flight polar, the design optimizer and the data of the course report. Depends on
//! [`crate::model`], [`crate::design`], [`crate::sim`] and [`crate::linear`].

pub(crate) mod competition;
pub(crate) mod control;
pub(crate) mod optimize;
pub(crate) mod polar;
pub(crate) mod report_data;

pub use competition::{
    check_sweep, collect_files, flight_at, gust_flight, montecarlo, montecarlo_until,
    montecarlo_with, percentile, point, run_seed, score, score_csv, sweep, sweep_with,
    sweep_with_budget, Cliff, Entry, GustCriterion, GustyBest, Margin, MonteCarlo, RuleCheck, Run,
    RunFailure, SampleStats, Status, Sweep, SweepFailure, SweepOptions, SweepPoint, GUST_HORIZON,
    MAX_RUNS, MAX_SWEEP_POINTS, MIN_SWEEP_TOLERANCE, MONTECARLO_METHOD, SPIRAL_BANK_LIMIT_DEG,
    SWEEP_EVALUATION_BUDGET,
};
pub(crate) use competition::{check_threads, MONTECARLO_TOLERANCE};
pub use optimize::{
    active_set, better, check_objective, check_search, differential_evolution, energy_search,
    evaluate_for_report, highest_clean_energy, highest_clean_energy_near, history_csv, optimize,
    parse_population, population_json, Active, Assessment, ConstraintMargin, Control, DeOptions,
    DeResult, EnergyChoice, Evaluated, Generation, GliderProblem, Grid, ModeSummary, Objective,
    OptimizeOptions, OptimizeReport, Outcome, Problem, Robustness, Scored, Stability, Stage,
    StopReason, Variable, CLIFF_TOLERANCE, ENERGY_VARIABLE, MARGIN_INSET, MAX_EVALUATIONS,
    MAX_GENERATIONS, MAX_GUST_RUNS, MAX_POPULATION, MIN_SEARCH_ENERGY, PROBE_HORIZON_S,
    REPORT_GUST_RUNS, VARIABLES,
};
pub use polar::{
    polar, simulated_range, to_csv, AerodynamicCenter, DragPolar, PolarOptions, PolarReport,
    SteadyFlight,
};

pub use report_data::{
    build_report, CompetitionRun, DesignData, GliderData, PlanformArea, Report, ReportOptions, Role,
};
