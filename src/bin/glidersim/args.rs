//! The command line: argument definitions only. Everything here is parsed by clap and turned
//! into library options in `main.rs`; the library never sees a flag.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

use glidersim::app::{
    DesignRequest, MontecarloRequest, DEFAULT_BACKOFF, DEFAULT_GUST_PERCENTILE, DEFAULT_GUST_RUNS,
    DEFAULT_ROBUST_RUNS, DEFAULT_ROBUST_SEED,
};
use glidersim::design::StepTargets;
use glidersim::linear::{CrosscheckOptions, ModesOptions};
use glidersim::sim::DEFAULT_LOG_RATE;
use glidersim::tools::{DeOptions, OptimizeOptions, Stability, SweepOptions};
use glidersim::G_STANDARD;

#[derive(Parser)]
#[command(
    name = "glidersim",
    version,
    about = "Flight dynamics for glider design competitions"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// A number whose default prints the way a person writes it (`1e-9`, not `0.000000001`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e6) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

impl std::str::FromStr for Num {
    type Err = std::num::ParseFloatError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        s.trim().parse().map(Num)
    }
}

/// A flag's spelling of a library choice, mapped both ways: the flag's value becomes the
/// library's, and the library's default becomes the flag's (no default spelled twice).
macro_rules! choice {
    ($cli:ident <=> $lib:path { $($v:ident <=> $l:path),* $(,)? }) => {
        impl From<$cli> for $lib {
            fn from(c: $cli) -> $lib {
                match c { $($cli::$v => $l),* }
            }
        }
        impl From<$lib> for $cli {
            fn from(l: $lib) -> $cli {
                match l { $($l => $cli::$v),* }
            }
        }
    };
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Integrator {
    Rk4,
    Dopri5,
    Dop853,
}

/// The density model; its value is `--density` (or the file's).
#[derive(Clone, Copy, ValueEnum)]
pub enum Atmosphere {
    /// U.S. Standard Atmosphere 1976 at the flight's altitude.
    Standard,
    /// One density throughout: `--density`, else the file's analysis density.
    Constant,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum GroundModelArg {
    LiftingLine,
    Mccormick,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TrimArg {
    Glide,
    Level,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Cm0Arg {
    File,
    Zero,
}

choice!(Integrator <=> glidersim::app::Integrator {
    Rk4 <=> glidersim::app::Integrator::Rk4,
    Dopri5 <=> glidersim::app::Integrator::Dopri5,
    Dop853 <=> glidersim::app::Integrator::Dop853,
});
choice!(GroundModelArg <=> glidersim::model::GroundEffectModel {
    LiftingLine <=> glidersim::model::GroundEffectModel::LiftingLine,
    Mccormick <=> glidersim::model::GroundEffectModel::McCormick,
});
choice!(TrimArg <=> glidersim::sim::TrimKind {
    Glide <=> glidersim::sim::TrimKind::Glide,
    Level <=> glidersim::sim::TrimKind::LevelWithThrust,
});
choice!(Cm0Arg <=> glidersim::linear::Cm0Convention {
    File <=> glidersim::linear::Cm0Convention::File,
    Zero <=> glidersim::linear::Cm0Convention::Zero,
});

/// MIN:MAX:STEP, printed as it is written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid(pub (f64, f64, f64));

impl std::fmt::Display for Grid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (a, b, c) = self.0;
        write!(f, "{}:{}:{}", Num(a), Num(b), Num(c))
    }
}

/// `--atmosphere` and `--density`, the same in every command that has them.
#[derive(Args, Clone, Copy)]
pub struct AirArgs {
    /// Density model [default: the file's choice; `--density` alone implies constant].
    #[arg(long, value_enum, ignore_case = true)]
    pub atmosphere: Option<Atmosphere>,
    /// Density [slug/ft^3] of the constant-density model.
    #[arg(long)]
    pub density: Option<f64>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Fly a competition flight (50 ft platform, 0 deg alpha and elevation) and score its range.
    Fly(FlyArgs),
    /// Linearized eigenmode analysis: [A], [B], every mode, approximations, handling qualities.
    Modes {
        /// Glider files in the course JSON layout (all go on the same plot).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Gravity [ft/s^2] (the course's published results used 32.17).
        #[arg(long, default_value_t = G_STANDARD)]
        gravity: f64,
        /// Density [slug/ft^3] [default: the file's analysis.density, else the 1976 standard
        /// atmosphere at the launch altitude].
        #[arg(long)]
        density: Option<f64>,
        /// Pitching moment in A31: the file's Cm.0 (course convention) or zero (trim).
        #[arg(long, value_enum, ignore_case = true,
              default_value_t = Cm0Arg::from(ModesOptions::default().cm0))]
        cm0: Cm0Arg,
        /// Write a complex-plane SVG of the dimensional eigenvalues of every file.
        #[arg(short = 'o', long)]
        plot: Option<PathBuf>,
        /// Print JSON (an array, one object per file).
        #[arg(short, long)]
        json: bool,
    },
    /// Static performance and stability table against angle of attack, drag polar, speeds, plots.
    Polar(PolarArgs),
    /// Fly a field of gliders under the competition rules and rank them by range.
    Score {
        /// Glider files, or folders of *.json files.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Print the table as CSV.
        #[arg(long, conflicts_with = "json")]
        csv: bool,
        /// Print JSON (an array, one object per entry).
        #[arg(short, long)]
        json: bool,
    },
    /// Range against launch energy, and the energy of the longest range.
    Sweep {
        /// Glider files in the course JSON layout (compared side by side).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Energy grid MIN:MAX:STEP [ft-lbf], within the 20 ft-lbf rule (at most 10,000
        /// energies).
        #[arg(short, long, value_parser = parse_grid,
              default_value_t = Grid(SweepOptions::default().grid))]
        energy: Grid,
        /// Tolerance of the refined optimum and of the cliff [ft-lbf] (at least 1e-6).
        #[arg(long, default_value_t = Num(SweepOptions::default().tol))]
        tol: Num,
        /// Margin of the robust energy below the cliff: ft-lbf, or percent with a % sign.
        #[arg(long, value_parser = parse_margin,
              default_value_t = MarginArg(SweepOptions::default().margin))]
        margin: MarginArg,
        /// Also find the energy that maximizes this percentile of the gusty Monte Carlo range
        /// (e.g. 10).
        #[arg(long)]
        robust_percentile: Option<f64>,
        /// Monte Carlo flights per energy of the percentile search (the same seeds at every
        /// energy).
        #[arg(long, default_value_t = DEFAULT_ROBUST_RUNS, requires = "robust_percentile")]
        robust_runs: usize,
        /// Seed of the percentile search's gust fields.
        #[arg(long, default_value_t = DEFAULT_ROBUST_SEED, requires = "robust_percentile")]
        seed: u64,
        /// Write an SVG of range and flight time against energy (one file only).
        #[arg(short = 'o', long)]
        plot: Option<PathBuf>,
        /// Print JSON (an array, one object per file).
        #[arg(short, long)]
        json: bool,
    },
    /// Cross-check the linear modes against the nonlinear simulator: trims, Jacobian, flights.
    Crosscheck {
        /// Glider file in the course JSON layout.
        file: PathBuf,
        /// Reference trim: the steady glide, or level flight with thrust equal to drag.
        #[arg(long, value_enum, ignore_case = true,
              default_value_t = TrimArg::from(CrosscheckOptions::default().trim))]
        trim: TrimArg,
        /// Perturbation size (largest angle in rad, or relative speed).
        #[arg(long, default_value_t = Num(CrosscheckOptions::default().amplitude))]
        amplitude: Num,
        /// Density model [default: constant, the linear model's assumption].
        #[arg(long, value_enum, ignore_case = true)]
        atmosphere: Option<Atmosphere>,
        /// Keep the stall blend in the model.
        #[arg(long)]
        stall: bool,
        /// Write an SVG per mode overlaying the response and its linear prediction here.
        #[arg(short = 'o', long)]
        plot_dir: Option<PathBuf>,
        /// Write the perturbation flights as logs/<name>-crosscheck-<mode>.mcap/.rrd.
        #[arg(long)]
        log: bool,
        /// Print JSON.
        #[arg(short, long)]
        json: bool,
    },
    /// Competition flights through the file's seeded gust model: statistics of range and time.
    Montecarlo {
        /// Glider files in the course JSON layout (compared side by side).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Number of flights.
        #[arg(short = 'n', long, default_value_t = MontecarloRequest::default().runs)]
        runs: usize,
        /// Seed of the gust fields (same seed, same numbers, on any thread count).
        #[arg(short, long, default_value_t = MontecarloRequest::default().seed)]
        seed: u64,
        /// Launch energy [ft-lbf] [default: the file's, else 20].
        #[arg(short, long)]
        energy: Option<f64>,
        /// Worker threads [default: all cores; at most 8 per core].
        #[arg(short, long)]
        threads: Option<usize>,
        /// Relative and absolute tolerance of the Dop853 integrator (at this default the range
        /// is within 0.1 ft of a 1e-10 solution, against a spread of about 110 ft).
        #[arg(long, default_value_t = Num(MontecarloRequest::default().rtol))]
        rtol: Num,
        /// Bank angle past which a flight counts as spiralled [deg].
        #[arg(long, default_value_t = MontecarloRequest::default().bank_limit_deg)]
        bank_limit: f64,
        /// Write a histogram of the ranges as SVG (one file only).
        #[arg(short = 'o', long)]
        hist: Option<PathBuf>,
        /// Print JSON (an array, one object per file, with every run).
        #[arg(short, long)]
        json: bool,
    },
    /// A glider from geometry and materials: mass properties, rule checks, derivatives, and
    /// the course JSON that fly, modes and polar read.
    Design {
        /// Design file (surfaces, tube, ballast, design point; see README), or a MachUpX
        /// airplane file written by --export-machupx.
        file: PathBuf,
        /// Write the course JSON here.
        #[arg(short = 'o', long)]
        output: Option<PathBuf>,
        /// Lifting-line elements per semispan of the main wing (a horizontal tail gets 0.65 of
        /// it, a fin 1.4; a short section of a multi-section surface at least half; a swept
        /// section of the main wing at least enough that none is wider than 0.2 of its chord).
        #[arg(long, default_value_t = DesignRequest::default().elements)]
        elements: usize,
        /// Print JSON (the report, with the course JSON inside).
        #[arg(short, long)]
        json: bool,
        /// Also write the design as a MachUpX 2.7 airplane and scene file in DIR
        /// (airplane.json, scene.json).
        #[arg(long, value_name = "DIR")]
        export_machupx: Option<PathBuf>,
        #[command(flatten)]
        steps: StepsArgs,
        #[command(flatten)]
        steps_output: StepsOutput,
    },
    /// Maximize the simulated competition range of a design over its geometry, ballast and
    /// launch energy, under every rule and the stability constraints.
    Optimize(OptimizeArgs),
    /// The course report (handout IV.B, items 2-13) of a baseline and a new glider: Markdown,
    /// HTML and SVG figures in one folder.
    Report {
        /// The baseline: a course JSON or a design file.
        baseline: PathBuf,
        /// The new glider: a course JSON or a design file.
        design: PathBuf,
        /// Folder of report.md, report.html and the figures (created; files of an earlier
        /// report are replaced, nothing else).
        #[arg(short = 'o', long)]
        output: PathBuf,
    },
    /// Print shell completions for glidersim.
    Completions {
        /// The shell.
        #[arg(value_enum, ignore_case = true)]
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff), or write it with -o.
    Man {
        /// Write the page here instead of printing it.
        #[arg(short = 'o', long)]
        output: Option<PathBuf>,
    },
}

impl Command {
    /// The subcommand's name on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Fly(_) => "fly",
            Command::Modes { .. } => "modes",
            Command::Polar(_) => "polar",
            Command::Score { .. } => "score",
            Command::Sweep { .. } => "sweep",
            Command::Crosscheck { .. } => "crosscheck",
            Command::Montecarlo { .. } => "montecarlo",
            Command::Design { .. } => "design",
            Command::Optimize(_) => "optimize",
            Command::Report { .. } => "report",
            Command::Completions { .. } => "completions",
            Command::Man { .. } => "man",
        }
    }
}

#[derive(Args)]
pub struct FlyArgs {
    /// Glider files in the course JSON layout (several: one flight per file and energy,
    /// compared on the same figures).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Launch kinetic energy [ft-lbf]; several as 8,10 or repeated -e [default: the file's,
    /// else the 20 ft-lbf rule maximum].
    #[arg(short, long, value_delimiter = ',', allow_negative_numbers = true)]
    pub energy: Vec<f64>,
    /// Integration method.
    #[arg(long, value_enum, ignore_case = true,
          default_value_t = Integrator::from(glidersim::app::Integrator::default()))]
    pub integrator: Integrator,
    /// RK4 time step [s] [default: the file's time_step, else 0.01].
    #[arg(long)]
    pub dt: Option<f64>,
    /// Relative tolerance of the adaptive integrators [default: 1e-9; with --gust-seed the
    /// Monte Carlo's 1e-6].
    #[arg(long)]
    pub rtol: Option<Num>,
    /// Absolute tolerance of the adaptive integrators [default: as --rtol].
    #[arg(long)]
    pub atol: Option<Num>,
    /// Fly through the file's gusts drawn from this seed: a run seed that `montecarlo`
    /// prints, which this flight replays exactly (same energy and tolerance).
    #[arg(long, conflicts_with = "initial_from_file")]
    pub gust_seed: Option<u64>,
    #[command(flatten)]
    pub air: AirArgs,
    /// Switch the stall model off.
    #[arg(long)]
    pub no_stall: bool,
    /// Switch ground effect off.
    #[arg(long)]
    pub no_ground_effect: bool,
    /// Ground-effect model: glidersim's lifting line (lift and induced drag) or McCormick's
    /// induced-drag factor.
    #[arg(long, value_enum, ignore_case = true,
          default_value_t = GroundModelArg::from(glidersim::FlightOptions::default().ground_model))]
    pub ground_effect_model: GroundModelArg,
    /// Gravity [ft/s^2].
    #[arg(long, default_value_t = G_STANDARD)]
    pub gravity: f64,
    /// Time limit [s] [default: a scored flight runs to touchdown (safety cap 3600 s); a free
    /// flight stops at the file's total_time, else 600].
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Fly the file's own `initial` block (a free simulation, not a scored flight).
    #[arg(long, conflicts_with = "energy")]
    pub initial_from_file: bool,
    /// Print JSON instead of the summary: one object, or an array for several flights.
    #[arg(short, long)]
    pub json: bool,
    /// Write the samples (at --log-rate) as CSV here; several flights write PATH's stem
    /// plus _<file stem>_<E>ftlbf per flight.
    #[arg(long, value_name = "PATH")]
    pub csv: Option<PathBuf>,
    /// Write the trajectory figures (height against downrange, top view, airspeed, alpha,
    /// theta, phi against time; every flight on each) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Print the model notes (ground effect, gusts, time limit) in full.
    #[arg(short, long)]
    pub verbose: bool,
    /// Write logs/<name>.mcap and logs/<name>.rrd (several flights: logs/<name>_<E>ftlbf.*).
    #[arg(long)]
    pub log: bool,
    /// Write the MCAP (Foxglove) log here.
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Write the rerun .rrd log here.
    #[arg(long)]
    pub rrd: Option<PathBuf>,
    /// Sample rate of the logs and of --csv and --plot [Hz].
    #[arg(long, default_value_t = DEFAULT_LOG_RATE)]
    pub log_rate: f64,
}

#[derive(Args)]
pub struct PolarArgs {
    /// Glider files in the course JSON layout (side by side on the plots).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Angle-of-attack grid MIN:MAX:STEP [deg].
    #[arg(long, value_parser = parse_grid, allow_hyphen_values = true,
          default_value_t = Grid(glidersim::app::PolarRequest::default().alpha_deg))]
    pub alpha: Grid,
    /// Density [slug/ft^3] [default: the file's analysis.density, else the 1976 standard
    /// atmosphere at the launch altitude].
    #[arg(long)]
    pub density: Option<f64>,
    /// Leave the stall blend out of the coefficients.
    #[arg(long)]
    pub no_stall: bool,
    /// Aircraft CLmax for the stall speed [default: CL at the stall model's blend angle].
    #[arg(long)]
    pub cl_max: Option<f64>,
    /// CL range MIN:MAX of the drag-polar fit [default: the attached-flow points].
    #[arg(long, value_parser = parse_interval, allow_hyphen_values = true)]
    pub fit_cl: Option<(f64, f64)>,
    /// Print the table as CSV.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,
    /// Print JSON (an array, one object per file).
    #[arg(short, long)]
    pub json: bool,
    /// Write one SVG per quantity against velocity into this folder.
    #[arg(short = 'o', long)]
    pub plot_dir: Option<PathBuf>,
    /// Skip the simulated competition flight shown beside the steady-glide distance.
    #[arg(long)]
    pub no_flight: bool,
}

/// `design --steps`: the handout's design steps A4-A13 on the file's surfaces.
#[derive(Args, Clone, Copy)]
pub struct StepsArgs {
    /// Place and trim the file's surfaces by the handout's design steps A4-A13 first
    /// (positions, mountings and dihedral of the file are starting points only).
    #[arg(long)]
    pub steps: bool,
    /// Static margin target of step A8.
    #[arg(long, default_value_t = StepTargets::default().static_margin, requires = "steps")]
    pub target_margin: f64,
    /// Cn_beta target of step A9 [1/rad].
    #[arg(long, default_value_t = StepTargets::default().cn_beta, requires = "steps")]
    pub target_cn_beta: f64,
    /// Cl_beta target of step A10 [1/rad].
    #[arg(long, default_value_t = StepTargets::default().cl_beta, requires = "steps", allow_hyphen_values = true)]
    pub target_cl_beta: f64,
}

/// Where `design --steps` writes the placed design file.
#[derive(Args, Clone)]
pub struct StepsOutput {
    /// Write the design the steps produce as a design file here.
    #[arg(long, requires = "steps")]
    pub design_output: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ObjectiveArg {
    /// Calm-air range at the highest energy that does not stall (20 ft-lbf, else the design's stall cliff).
    Range,
    /// Range at the best energy below the stall cliff, backed off by --backoff.
    Backoff,
    /// A low percentile (--percentile) of the range through --gust-runs seeded gust fields.
    Gusts,
}

#[derive(Args)]
pub struct OptimizeArgs {
    /// Design file: the template (and baseline) of the search.
    pub file: PathBuf,
    /// What to maximize.
    #[arg(long, value_enum, ignore_case = true, default_value = "range")]
    pub objective: ObjectiveArg,
    /// Energy back-off from the stall cliff of `--objective backoff` [ft-lbf].
    #[arg(long, default_value_t = DEFAULT_BACKOFF)]
    pub backoff: f64,
    /// Gust flights per candidate of `--objective gusts`.
    #[arg(long, default_value_t = DEFAULT_GUST_RUNS)]
    pub gust_runs: usize,
    /// Percentile of the gust ranges of `--objective gusts`.
    #[arg(long, default_value_t = DEFAULT_GUST_PERCENTILE)]
    pub percentile: f64,
    /// Candidates per generation.
    #[arg(short = 'p', long, default_value_t = DeOptions::default().population)]
    pub population: usize,
    /// Generations.
    #[arg(short = 'g', long, default_value_t = DeOptions::default().generations)]
    pub generations: usize,
    /// Seed (same seed, same result on any thread count).
    #[arg(short, long, default_value_t = DeOptions::default().seed)]
    pub seed: u64,
    /// Worker threads [default: all cores].
    #[arg(short, long)]
    pub threads: Option<usize>,
    /// Smallest static margin allowed.
    #[arg(long, default_value_t = Stability::default().static_margin_min)]
    pub margin_min: f64,
    /// Largest static margin allowed.
    #[arg(long, default_value_t = Stability::default().static_margin_max)]
    pub margin_max: f64,
    /// Shortest spiral doubling time allowed [s].
    #[arg(long, default_value_t = Stability::default().spiral_doubling_min_s)]
    pub spiral_doubling: f64,
    /// Smallest yaw stability derivative Cn_beta allowed [1/rad].
    #[arg(long, default_value_t = Stability::default().cn_beta_min, allow_negative_numbers = true)]
    pub cn_beta_min: f64,
    /// Allow divergent short period, phugoid, Dutch roll or roll modes.
    #[arg(long)]
    pub allow_divergent: bool,
    /// Require the static-margin floor, --cn-beta-min and --spiral-doubling under every
    /// modelling choice of the lifting line too (its model spread; about 7 derivations more
    /// per candidate that meets them).
    #[arg(long)]
    pub robust_constraints: bool,
    /// Lifting-line elements per semispan during the search, by the span rule alone (the
    /// result is re-derived on `design`'s grid, which also resolves swept sections).
    #[arg(long, default_value_t = OptimizeOptions::default().elements)]
    pub elements: usize,
    /// Wall-time budget [s]: the search stops there and reports the best design so far
    /// (marked as stopped early), as on the first Ctrl-C.
    #[arg(long, value_name = "SECONDS")]
    pub time_limit: Option<f64>,
    /// Start from the population file of an earlier search (see --population-output).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
    /// Write the last population (best first) here, for --resume.
    #[arg(long, value_name = "FILE")]
    pub population_output: Option<PathBuf>,
    /// Write the optimum as a design file here.
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Write the optimum's course JSON here.
    #[arg(long)]
    pub course: Option<PathBuf>,
    /// Write the history (objective per generation) as CSV here.
    #[arg(long)]
    pub history: Option<PathBuf>,
    /// Write the history as SVG here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Print JSON.
    #[arg(short, long)]
    pub json: bool,
}

/// Parse MIN:MAX:STEP.
fn parse_grid(s: &str) -> Result<Grid, String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("expected MIN:MAX:STEP, got `{s}`"));
    }
    let n = |x: &str| x.trim().parse::<f64>().map_err(|e| format!("`{x}`: {e}"));
    Ok(Grid((n(parts[0])?, n(parts[1])?, n(parts[2])?)))
}

/// Parse MIN:MAX.
fn parse_interval(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("expected MIN:MAX, got `{s}`"))?;
    let n = |x: &str| x.trim().parse::<f64>().map_err(|e| format!("`{x}`: {e}"));
    Ok((n(a)?, n(b)?))
}

/// `--margin`: ft-lbf, or percent with a trailing %.
#[derive(Clone, Copy, Debug)]
pub struct MarginArg(pub glidersim::tools::Margin);

impl std::fmt::Display for MarginArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            glidersim::tools::Margin::Percent(v) => write!(f, "{v}%"),
            glidersim::tools::Margin::FtLbf(v) => write!(f, "{v}"),
        }
    }
}

pub fn parse_margin(s: &str) -> Result<MarginArg, String> {
    let t = s.trim();
    let (num, percent) = match t.strip_suffix('%') {
        Some(n) => (n.trim(), true),
        None => (t, false),
    };
    let v: f64 = num
        .parse()
        .map_err(|_| format!("'{s}' is not a number of ft-lbf or a percentage such as 5%"))?;
    Ok(MarginArg(if percent {
        glidersim::tools::Margin::Percent(v)
    } else {
        glidersim::tools::Margin::FtLbf(v)
    }))
}
