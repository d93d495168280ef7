//! Errors that name the file, the JSON path of the field and the reason.

use std::path::PathBuf;

/// Everything that can go wrong between reading an input file and a finished flight.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read at all.
    #[error("{file}: cannot read file: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid JSON, or a field has the wrong type or is missing.
    /// `path` is the JSON path of the field (`.` for the document root).
    #[error("{file}: field `{path}`: {reason}")]
    Field {
        file: PathBuf,
        path: String,
        reason: String,
    },
    /// A request that breaks a rule or cannot be flown.
    #[error("{0}")]
    Invalid(String),
    /// A run option outside its allowed range. The library names the quantity, never a
    /// command-line flag: the CLI maps [`Parameter`] to its flag.
    #[error("{parameter} {value}: {allowed}")]
    OutOfRange {
        parameter: Parameter,
        /// The value as given (a number, or a grid like `1:20:0`).
        value: String,
        /// What is allowed, as a sentence fragment ("must be positive").
        allowed: String,
    },
    /// An output file could not be written.
    #[error("cannot write {file}: {reason}")]
    Write { file: PathBuf, reason: String },
    /// The state became non-finite during a flight.
    #[error("flight diverged at t = {time:.6} s: {what}")]
    Diverged { time: f64, what: String },
    /// The flight did not reach the ground before its time limit.
    #[error("flight did not reach the ground within the time limit of {limit} s (height above ground {height_agl:.3} ft)")]
    TimeLimit { limit: f64, height_agl: f64 },
    /// The integrator gave up.
    #[error("integrator failed: {0}")]
    Integrator(String),
    /// An output of a command cannot be written: which output, then why. The faces name
    /// the role in their own spelling (a flag, a keyword).
    #[error("{source}")]
    Output {
        role: OutputRole,
        #[source]
        source: Box<Error>,
    },
    /// A long run stopped by its [`crate::tools::Control`] token before it was done.
    #[error("stopped after {done} of {total} flights")]
    Cancelled { done: usize, total: usize },
    /// Every flight of a Monte Carlo failed; the first failure says why.
    #[error("all {flights} flights failed; {first}")]
    AllFlightsFailed { flights: usize, first: String },
    /// A flight of a glider file failed: which file and which flight, then why.
    #[error("{file}: {flight}: {source}")]
    Flight {
        file: PathBuf,
        /// "competition flight at 8 ft-lbf", "free flight from the file's initial state", ...
        flight: String,
        #[source]
        source: Box<Error>,
    },
    // Issue 20, library side: keep this block together.
    /// The optimizer found no candidate that meets every rule and constraint: which
    /// constraints blocked how many candidates (a candidate counts once per broken
    /// constraint), most first.
    #[error("{}", infeasible_message(*evaluations, blocked))]
    NoFeasibleDesign {
        evaluations: usize,
        blocked: Vec<(String, usize)>,
    },
}

fn infeasible_message(evaluations: usize, blocked: &[(String, usize)]) -> String {
    let list: Vec<String> = blocked
        .iter()
        .map(|(c, n)| format!("{c}: {n} of {evaluations}"))
        .collect();
    format!(
        "no feasible design among {evaluations} candidates, so there is no optimum; the constraints that blocked them: {}",
        if list.is_empty() {
            "none recorded".to_string()
        } else {
            list.join("; ")
        }
    )
}

/// What an output file of a command is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputRole {
    /// A flight's trajectory table.
    TrajectoryCsv,
    /// A folder of figures.
    FigureFolder,
    /// One figure.
    Figure,
    /// The logs/ folder of `--log`.
    LogFolder,
    /// An MCAP log at a given path.
    Mcap,
    /// A rerun log at a given path.
    Rrd,
    /// A course JSON file.
    CourseFile,
    /// A design file.
    DesignFile,
    /// A design file placed by the design steps.
    PlacedDesign,
    /// The optimizer's history table.
    History,
    /// The optimizer's last population (what a later search resumes from).
    Population,
    /// The folder of a report.
    ReportFolder,
    /// A man page.
    ManPage,
    /// The folder of a MachUpX airplane and scene.
    MachUpXFolder,
}

/// A run option of the library, by the physical quantity or setting it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Parameter {
    /// Launch kinetic energy [ft-lbf].
    LaunchEnergy,
    /// Launch-energy grid of a sweep [ft-lbf].
    EnergyGrid,
    /// Refinement tolerance of a sweep's optimum [ft-lbf].
    SweepTolerance,
    /// Gravity [ft/s^2].
    Gravity,
    /// Air density [slug/ft^3].
    Density,
    /// Fixed integration step [s].
    TimeStep,
    /// Relative tolerance of an adaptive integrator.
    RelativeTolerance,
    /// Absolute tolerance of an adaptive integrator.
    AbsoluteTolerance,
    /// Time limit of a flight [s].
    TimeLimit,
    /// Log sample rate [Hz].
    LogRate,
    /// Angle-of-attack grid [deg].
    AlphaGrid,
    /// Aircraft maximum lift coefficient.
    ClMax,
    /// CL range of a drag-polar fit.
    FitClRange,
    /// Number of Monte Carlo flights.
    Runs,
    /// Worker threads.
    Threads,
    /// Margin of a robust launch energy below the cliff [ft-lbf or percent].
    EnergyMargin,
    /// Percentile of the gusty range a sweep maximizes.
    Percentile,
    /// Perturbation amplitude of the cross-check (rad or relative speed).
    Amplitude,
    /// The `.rrd` log, which needs the `rerun` feature.
    RrdLog,
    /// Smallest static margin of the optimizer's stability constraints.
    StaticMarginMin,
    /// Largest static margin of the optimizer's stability constraints.
    StaticMarginMax,
    /// Shortest spiral doubling time of the optimizer's stability constraints [s].
    SpiralDoublingMin,
    /// Smallest yaw stability Cn_beta of the optimizer's stability constraints [1/rad].
    CnBetaMin,
    /// Bank angle past which a gusty flight counts as spiralled [deg].
    BankLimit,
    /// Candidates per generation of the optimizer.
    Population,
    /// Generations of the optimizer.
    Generations,
    /// Candidates of a whole search: population x (generations + 1).
    Candidates,
    /// Wall-time budget of a search [s].
    SearchTimeLimit,
    /// Energy back-off below the stall cliff [ft-lbf].
    Backoff,
    /// Gust flights per optimizer candidate (and per energy of the sweep's gusty criterion).
    GustRuns,
    /// Percentile of the gusty range the optimizer's `Gusts` objective maximizes.
    ObjectivePercentile,
    /// Lifting-line elements per semispan.
    Elements,
    /// Static-margin target of the design steps.
    TargetMargin,
    /// Cn_beta target of the design steps [1/rad].
    TargetCnBeta,
    /// Cl_beta target of the design steps [1/rad].
    TargetClBeta,
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Parameter::LaunchEnergy => "launch energy [ft-lbf]",
            Parameter::EnergyGrid => "energy grid [ft-lbf]",
            Parameter::SweepTolerance => "sweep tolerance [ft-lbf]",
            Parameter::Gravity => "gravity [ft/s^2]",
            Parameter::Density => "density [slug/ft^3]",
            Parameter::TimeStep => "time step [s]",
            Parameter::RelativeTolerance => "relative tolerance",
            Parameter::AbsoluteTolerance => "absolute tolerance",
            Parameter::TimeLimit => "time limit [s]",
            Parameter::LogRate => "log rate [Hz]",
            Parameter::AlphaGrid => "angle-of-attack grid [deg]",
            Parameter::ClMax => "CLmax",
            Parameter::FitClRange => "CL range of the polar fit",
            Parameter::Runs => "number of flights",
            Parameter::Threads => "threads",
            Parameter::EnergyMargin => "energy margin below the cliff",
            Parameter::Percentile => "percentile of the gusty range",
            Parameter::Amplitude => "perturbation amplitude",
            Parameter::RrdLog => "rerun log",
            Parameter::StaticMarginMin => "smallest static margin",
            Parameter::StaticMarginMax => "largest static margin",
            Parameter::SpiralDoublingMin => "shortest spiral doubling time [s]",
            Parameter::CnBetaMin => "smallest Cn_beta [1/rad]",
            Parameter::BankLimit => "spiral bank limit [deg]",
            Parameter::Population => "population",
            Parameter::Generations => "generations",
            Parameter::Candidates => "candidates (population x (generations + 1))",
            Parameter::SearchTimeLimit => "search time limit [s]",
            Parameter::Backoff => "energy back-off [ft-lbf]",
            Parameter::GustRuns => "gust flights per candidate",
            Parameter::ObjectivePercentile => "percentile of the gusty range (objective)",
            Parameter::Elements => "elements per semispan",
            Parameter::TargetMargin => "static-margin target",
            Parameter::TargetCnBeta => "Cn_beta target [1/rad]",
            Parameter::TargetClBeta => "Cl_beta target [1/rad]",
        })
    }
}

impl Error {
    /// An [`Error::OutOfRange`].
    pub fn out_of_range(
        parameter: Parameter,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Error::OutOfRange {
            parameter,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Result alias for glidersim.
pub type Result<T> = std::result::Result<T, Error>;
