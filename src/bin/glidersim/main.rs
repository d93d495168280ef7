//! The `glidersim` command line: parses arguments, resolves them into library options,
//! calls the library and renders the results. No physics here.

mod args;
mod render;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{CommandFactory, Parser};

use args::{
    Atmosphere, Cli, Cm0Arg, Command, FlyArgs, GroundModelArg, Integrator, PolarArgs, TrimArg,
};
use glidersim::io::{self as gio, LogRequest};
use glidersim::linear::{self, Cm0Convention, ModesOptions};
use glidersim::sim::{self, DensityChoice, FlightOptions, Method, DEFAULT_RK4_STEP};
use glidersim::tools;
use glidersim::{Error, Parameter};

fn main() -> ExitCode {
    // A closed pipe (`glidersim fly ... | head`) ends the program quietly, as for any Unix
    // filter, instead of panicking in println!.
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", describe(&e));
            ExitCode::FAILURE
        }
    }
}

/// The command-line flag of a library parameter.
fn flag(p: Parameter) -> &'static str {
    match p {
        Parameter::LaunchEnergy | Parameter::EnergyGrid => "--energy",
        Parameter::SweepTolerance => "--tol",
        Parameter::Gravity => "--gravity",
        Parameter::Density => "--density",
        Parameter::TimeStep => "--dt",
        Parameter::RelativeTolerance => "--rtol",
        Parameter::AbsoluteTolerance => "--atol",
        Parameter::TimeLimit => "--time-limit",
        Parameter::LogRate => "--log-rate",
        Parameter::AlphaGrid => "--alpha",
        Parameter::ClMax => "--cl-max",
        Parameter::FitClRange => "--fit-cl",
        Parameter::Runs => "--runs",
        Parameter::Threads => "--threads",
        Parameter::EnergyMargin => "--margin",
        Parameter::Percentile => "--robust-percentile",
        Parameter::Amplitude => "--amplitude",
        Parameter::RrdLog => "--rrd",
        Parameter::StaticMarginMin => "--margin-min",
        Parameter::StaticMarginMax => "--margin-max",
        Parameter::SpiralDoublingMin => "--spiral-doubling",
        Parameter::CnBetaMin => "--cn-beta-min",
    }
}

/// An error of one of several input files, naming the file when the error does not.
fn in_file(file: &Path, e: &Error) -> String {
    let text = describe(e);
    let name = file.display().to_string();
    if text.contains(&name) {
        text
    } else {
        format!("{name}: {text}")
    }
}

/// After a command over several files: report the files that failed (the others' results are
/// already out) and fail the command if any did.
fn some_failed(failed: &[String], total: usize) -> Result<(), Error> {
    if failed.is_empty() {
        return Ok(());
    }
    for f in failed {
        eprintln!("error: {f}");
    }
    Err(Error::Invalid(format!(
        "{} of {total} file(s) failed (their errors are above)",
        failed.len()
    )))
}

/// The error as the user reads it: a parameter error names its flag.
fn describe(e: &Error) -> String {
    match e {
        Error::OutOfRange { parameter, .. } => format!("{}: {e}", flag(*parameter)),
        _ => e.to_string(),
    }
}

/// [`gio::check_outputs`] before any work, an error naming the output's flag.
fn check_outputs(inputs: &[&Path], outputs: &[(&str, &Path)]) -> Result<(), Error> {
    let paths: Vec<&Path> = outputs.iter().map(|(_, p)| *p).collect();
    gio::check_outputs(inputs, &paths).map_err(|e| {
        let Error::Write { file, .. } = &e else {
            return e;
        };
        // The output itself, else the output in a folder that failed.
        let flag = outputs
            .iter()
            .find(|(_, p)| *p == file.as_path())
            .or_else(|| outputs.iter().find(|(_, p)| p.starts_with(file)));
        match flag {
            Some((flag, _)) => Error::Invalid(format!("{flag}: {e}")),
            None => e,
        }
    })
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Command::Fly(a) => run_fly(a),
        Command::Modes {
            files,
            gravity,
            density,
            cm0,
            plot,
            json,
        } => run_modes(files, gravity, density, cm0, plot, json),
        Command::Polar(args) => run_polar(args),
        Command::Score { paths, csv, json } => run_score(&paths, csv, json),
        Command::Crosscheck {
            file,
            trim,
            amplitude,
            atmosphere,
            stall,
            plot_dir,
            log,
            json,
        } => run_crosscheck(
            &file,
            trim,
            amplitude.0,
            atmosphere,
            stall,
            plot_dir,
            log,
            json,
        ),
        Command::Sweep {
            files,
            energy,
            tol,
            margin,
            robust_percentile,
            robust_runs,
            seed,
            plot,
            json,
        } => run_sweep(
            &files,
            tools::SweepOptions {
                grid: energy,
                tol: tol.0,
                margin: margin.0,
                gust: robust_percentile.map(|p| tools::GustCriterion {
                    percentile: p,
                    runs: robust_runs,
                    seed,
                    method: tools::MONTECARLO_METHOD,
                }),
            },
            plot,
            json,
        ),
        Command::Montecarlo {
            files,
            runs,
            seed,
            energy,
            threads,
            rtol,
            bank_limit,
            hist,
            json,
        } => run_montecarlo(
            &files, runs, seed, energy, threads, rtol.0, bank_limit, hist, json,
        ),
        Command::Design {
            file,
            output,
            elements,
            json,
            export_machupx,
            steps,
            steps_output,
        } => run_design(
            &file,
            output,
            elements,
            json,
            steps,
            steps_output.design_output,
            export_machupx,
        ),
        Command::Optimize(a) => run_optimize(a),
        Command::Report {
            baseline,
            design,
            output,
        } => run_report(&baseline, &design, &output),
        Command::Completions { shell } => {
            clap_complete::generate(
                shell,
                &mut Cli::command(),
                "glidersim",
                &mut std::io::stdout(),
            );
            Ok(())
        }
        Command::Man { output } => {
            let mut page = Vec::new();
            clap_mangen::Man::new(Cli::command())
                .render(&mut page)
                .map_err(|e| Error::Invalid(format!("cannot render the man page: {e}")))?;
            match output {
                Some(p) => {
                    check_outputs(&[], &[("--output", &p)])?;
                    gio::write_atomic(&p, &page)
                }
                None => {
                    use std::io::Write;
                    std::io::stdout()
                        .write_all(&page)
                        .map_err(|e| Error::Invalid(format!("cannot print the man page: {e}")))
                }
            }
        }
    }
}

/// Read a course or design file, printing its warnings (unknown keys) to stderr once.
fn load(path: &Path) -> Result<glidersim::Glider, Error> {
    let g = glidersim::design::load_any(path)?;
    for w in &g.warnings {
        eprintln!("warning: {w}");
    }
    Ok(g)
}

/// The file's stem, for default log names.
fn stem(file: &Path, fallback: &str) -> String {
    file.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| fallback.to_string())
}

/// `--atmosphere` with `--density`: a given density is a constant-density model.
fn density_choice(
    atmosphere: Option<Atmosphere>,
    density: Option<f64>,
) -> Result<DensityChoice, Error> {
    match (atmosphere, density) {
        (Some(Atmosphere::Standard), Some(_)) => Err(Error::Invalid(
            "--density gives a constant density; it cannot go with --atmosphere standard".into(),
        )),
        (_, Some(rho)) => Ok(DensityChoice::Given(rho)),
        (Some(Atmosphere::Standard), None) => Ok(DensityChoice::Standard),
        (Some(Atmosphere::Constant), None) => Ok(DensityChoice::Constant),
        (None, None) => Ok(DensityChoice::FromFile),
    }
}

/// One flight of `fly`: a file at one launch energy (none for a free flight).
struct FlyRun {
    /// Index into the files and gliders.
    file: usize,
    energy: Option<sim::LaunchEnergy>,
    /// Legend and table label: "stem @ E ft-lbf".
    label: String,
    /// File-name part: "stem_Eftlbf".
    slug: String,
}

/// The flights of `fly`: every file at every `--energy` (file-major order), or at its own
/// energy when none is given; energies are checked before anything is flown.
fn fly_runs(a: &FlyArgs, gliders: &[glidersim::Glider]) -> Result<Vec<FlyRun>, Error> {
    let mut runs = Vec::new();
    for (k, (file, g)) in a.files.iter().zip(gliders).enumerate() {
        let name = stem(file, &g.name);
        if a.initial_from_file {
            runs.push(FlyRun {
                file: k,
                energy: None,
                label: format!("{name} (initial state)"),
                slug: name,
            });
            continue;
        }
        let given: Vec<Option<f64>> = if a.energy.is_empty() {
            vec![None]
        } else {
            a.energy.iter().map(|&e| Some(e)).collect()
        };
        for e in given {
            let energy = sim::resolve_energy(e, g)?;
            let seed = a
                .gust_seed
                .map(|s| format!(", gust seed {s}"))
                .unwrap_or_default();
            runs.push(FlyRun {
                file: k,
                energy: Some(energy),
                label: format!("{name} @ {} ft-lbf{seed}", energy.energy),
                slug: format!("{name}_{}ftlbf", energy.energy),
            });
        }
    }
    Ok(runs)
}

/// `--csv PATH` of one of several flights: PATH's stem, `_`, the flight's slug, PATH's
/// extension (`traj.csv` -> `traj_baseline_8ftlbf.csv`).
fn per_run_path(path: &Path, slug: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}_{slug}.{}", ext.to_string_lossy()),
        None => format!("{stem}_{slug}"),
    };
    path.with_file_name(name)
}

fn run_fly(a: FlyArgs) -> Result<(), Error> {
    let gliders = a
        .files
        .iter()
        .map(|f| load(f))
        .collect::<Result<Vec<_>, Error>>()?;
    let runs = fly_runs(&a, &gliders)?;
    let several = runs.len() > 1;
    if several {
        for (flag, given) in [("--mcap", a.mcap.is_some()), ("--rrd", a.rrd.is_some())] {
            if given {
                return Err(Error::Invalid(format!(
                    "{flag}: writes one flight's log, and {} flights were asked for (files x energies); use --log for one log per flight under logs/",
                    runs.len()
                )));
            }
        }
    }
    let inputs: Vec<&Path> = a.files.iter().map(|f| f.as_path()).collect();
    // Every run's logs, checked before anything is flown.
    let mcap_flag = if a.mcap.is_some() { "--mcap" } else { "--log" };
    let rrd_flag = if a.rrd.is_some() { "--rrd" } else { "--log" };
    let mut requests = Vec::new();
    for run in &runs {
        let mut logs = if a.log {
            let dir = PathBuf::from("logs");
            gio::create_dir(&dir)?;
            let name = if several {
                run.slug.clone()
            } else {
                stem(&a.files[run.file], &gliders[run.file].name)
            };
            LogRequest::default_paths(&dir, &name, a.log_rate)
        } else {
            LogRequest {
                mcap: None,
                rrd: None,
                rate: a.log_rate,
            }
        };
        if a.mcap.is_some() {
            logs.mcap = a.mcap.clone();
        }
        if a.rrd.is_some() {
            logs.rrd = a.rrd.clone();
        }
        requests.push(logs);
    }
    let csv_paths: Vec<PathBuf> = match &a.csv {
        Some(p) if several => runs.iter().map(|r| per_run_path(p, &r.slug)).collect(),
        Some(p) => vec![p.clone()],
        None => Vec::new(),
    };
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    for logs in &requests {
        outputs.extend(logs.mcap.as_deref().map(|p| (mcap_flag, p)));
        outputs.extend(logs.rrd.as_deref().map(|p| (rrd_flag, p)));
    }
    outputs.extend(csv_paths.iter().map(|p| ("--csv", p.as_path())));
    if !outputs.is_empty() {
        check_outputs(&inputs, &outputs)?;
    }
    for logs in &requests {
        // The .rrd feature and the sample rate (also the rate of --csv and --plot).
        if !logs.paths().is_empty() || a.csv.is_some() || a.plot.is_some() {
            logs.check()?;
        }
    }
    if let Some(dir) = &a.plot {
        gio::create_dir(dir)
            .and_then(|()| gio::check_writable(&dir.join("height_downrange.svg")))
            .map_err(|e| Error::Invalid(format!("--plot: {e}")))?;
    }
    // A gusty replay defaults to the Monte Carlo's tolerance, so it flies the run exactly.
    let default_tol = if a.gust_seed.is_some() {
        tools::MONTECARLO_TOLERANCE
    } else {
        sim::DEFAULT_TOLERANCE
    };
    let rtol = a.rtol.map_or(default_tol, |n| n.0);
    let atol = a.atol.map_or(rtol, |n| n.0);
    let density = density_choice(a.air.atmosphere, a.air.density)?;
    let mut flights = Vec::new();
    for run in &runs {
        let glider = &gliders[run.file];
        let method = match a.integrator {
            Integrator::Rk4 => Method::Rk4 {
                dt: a
                    .dt
                    .or(glider.simulation.time_step)
                    .unwrap_or(DEFAULT_RK4_STEP),
            },
            Integrator::Dopri5 => Method::Dopri5 { rtol, atol },
            Integrator::Dop853 => Method::Dop853 { rtol, atol },
        };
        let opts = FlightOptions {
            method,
            gravity: a.gravity,
            density,
            stall: !a.no_stall,
            ground_effect: !a.no_ground_effect,
            ground_model: match a.ground_effect_model {
                GroundModelArg::LiftingLine => glidersim::model::GroundEffectModel::LiftingLine,
                GroundModelArg::Mccormick => glidersim::model::GroundEffectModel::McCormick,
            },
            time_limit: a.time_limit,
        };
        let (flight, summary) = match (run.energy, a.gust_seed) {
            (None, _) => {
                let flight = sim::fly(glider, &sim::file_start(glider)?, &opts)?;
                let summary = flight.summary(glider, None);
                (flight, summary)
            }
            (Some(energy), Some(seed)) => {
                let (flight, mut summary) = tools::gust_flight(glider, energy.energy, seed, &opts)?;
                summary.launch_energy_source = Some(energy.source);
                summary.notes.push(format!(
                    "gusts: the file's {} ft/s gust model drawn from gust seed {seed} (a montecarlo run seed; same energy and tolerance replay that run)",
                    glider.aero.gust_magnitude
                ));
                (flight, summary)
            }
            (Some(energy), None) => sim::competition_flight(glider, energy, &opts)?,
        };
        flights.push((flight, summary));
    }
    // Every CSV, log and figure of the command, or none of them.
    let mut batch = gio::OutputBatch::new();
    let mut written = Vec::new();
    let sampled = a.csv.is_some() || a.plot.is_some();
    let mut samples = Vec::new();
    for (k, (run, (flight, summary))) in runs.iter().zip(&flights).enumerate() {
        let glider = &gliders[run.file];
        if sampled {
            samples.push(sim::sample(flight, a.log_rate)?);
        }
        if let Some(p) = csv_paths.get(k) {
            let text = gio::trajectory_csv(flight, glider, &samples[k]);
            batch.write_bytes(p, text.as_bytes())?;
            written.push(("CSV", p.clone()));
        }
        if !requests[k].paths().is_empty() {
            for p in gio::stage_flight_logs(&mut batch, &requests[k], glider, flight, summary)? {
                written.push(("log", p));
            }
        }
    }
    let mut figures_line = None;
    if let Some(dir) = &a.plot {
        let traj: Vec<gio::TrajectoryRun> = runs
            .iter()
            .zip(&samples)
            .map(|(run, s)| gio::TrajectoryRun {
                label: run.label.clone(),
                samples: s,
                ground_altitude_ft: gliders[run.file].simulation.ground_altitude,
            })
            .collect();
        let figures = gio::trajectory_plots_svg(&traj)?;
        let paths: Vec<PathBuf> = figures.iter().map(|(name, _)| dir.join(name)).collect();
        let mut all: Vec<(&str, &Path)> = outputs.clone();
        all.extend(paths.iter().map(|p| ("--plot", p.as_path())));
        check_outputs(&inputs, &all)?;
        for (p, (_, svg)) in paths.iter().zip(&figures) {
            batch.write_bytes(p, svg.as_bytes())?;
        }
        let names: Vec<&str> = figures.iter().map(|(n, _)| n.as_str()).collect();
        figures_line = Some(format!(
            "  figures written to {}: {}",
            dir.display(),
            names.join(", ")
        ));
    }
    batch.commit()?;
    if a.log && !gio::RERUN_AVAILABLE && !a.json {
        println!("note: built without the `rerun` feature, no .rrd written");
    }
    if a.json {
        if several {
            let all: Vec<&sim::FlightSummary> = flights.iter().map(|(_, s)| s).collect();
            println!("{}", to_json(&all));
        } else {
            println!("{}", to_json(&flights[0].1));
        }
        return Ok(());
    }
    for (run, (flight, summary)) in runs.iter().zip(&flights) {
        let looped = flight.flew_backwards() || summary.landed_behind_launch;
        render::flight_summary(
            summary,
            &render::FlyContext {
                file: &a.files[run.file],
                looped,
                verbose: a.verbose,
                gust_seed: a.gust_seed,
            },
        );
        if several {
            println!();
        }
    }
    if several {
        let rows: Vec<(&str, &sim::FlightSummary, bool)> = runs
            .iter()
            .zip(&flights)
            .map(|(r, (f, s))| {
                (
                    r.label.as_str(),
                    s,
                    f.flew_backwards() || s.landed_behind_launch,
                )
            })
            .collect();
        render::fly_comparison(&rows);
    }
    for (what, p) in &written {
        println!("  {what} written to {}", p.display());
    }
    if let Some(line) = figures_line {
        println!("{line}");
    }
    Ok(())
}

fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("results serialize")
}

fn run_modes(
    files: Vec<PathBuf>,
    gravity: f64,
    density: Option<f64>,
    cm0: Cm0Arg,
    plot: Option<PathBuf>,
    json: bool,
) -> Result<(), Error> {
    if let Some(p) = &plot {
        let inputs: Vec<&Path> = files.iter().map(|f| f.as_path()).collect();
        check_outputs(&inputs, &[("--plot", p)])?;
    }
    let opts = ModesOptions {
        gravity,
        density,
        cm0: match cm0 {
            Cm0Arg::File => Cm0Convention::File,
            Cm0Arg::Zero => Cm0Convention::Zero,
        },
    };
    let mut all = Vec::new();
    let mut failed = Vec::new();
    for f in &files {
        match load(f).and_then(|g| linear::analyze(&g, &opts)) {
            Ok(a) => all.push(a),
            Err(e) => failed.push(in_file(f, &e)),
        }
    }
    if json {
        println!("{}", to_json(&all));
    } else {
        for a in &all {
            println!("{}", a.render_text());
        }
    }
    if let Some(p) = &plot {
        let svg = gio::eigenvalue_plot_svg(&all)?;
        gio::write_atomic(p, svg.as_bytes())?;
        if !json {
            println!("eigenvalue plot written to {}", p.display());
        }
    }
    some_failed(&failed, files.len())
}

fn run_polar(a: PolarArgs) -> Result<(), Error> {
    let plot_file = |dir: &Path, q: &gio::PolarQuantity| dir.join(format!("polar_{}.svg", q.key));
    if let Some(dir) = &a.plot_dir {
        gio::create_dir(dir)?;
        let plots: Vec<PathBuf> = gio::polar_quantities()
            .iter()
            .map(|q| plot_file(dir, q))
            .chain([dir.join("polar_aero_center.svg")])
            .collect();
        let inputs: Vec<&Path> = a.files.iter().map(|f| f.as_path()).collect();
        let outputs: Vec<(&str, &Path)> =
            plots.iter().map(|p| ("--plot-dir", p.as_path())).collect();
        check_outputs(&inputs, &outputs)?;
    }
    let mut reports = Vec::new();
    let mut ranges = Vec::new();
    let mut failed = Vec::new();
    for f in &a.files {
        let report = load(f).and_then(|g| {
            let density = linear::analysis_density(&g, a.density)?;
            let opts = tools::PolarOptions {
                alpha_deg: a.alpha,
                density: density.density,
                stall: !a.no_stall,
                cl_max: a.cl_max,
                fit_cl: a.fit_cl,
            };
            Ok((tools::polar(&g, &opts)?, g))
        });
        match report {
            Ok((r, g)) => {
                reports.push(r);
                ranges.push(if a.no_flight {
                    None
                } else {
                    Some(tools::simulated_range(&g))
                });
            }
            // A bad option fails every file alike: say it once.
            Err(e @ Error::OutOfRange { .. }) => return Err(e),
            Err(e) => failed.push(in_file(f, &e)),
        }
    }
    if a.csv {
        print!("{}", tools::to_csv(&reports));
    } else if a.json {
        println!("{}", to_json(&reports));
    } else {
        for (r, range) in reports.iter().zip(&ranges) {
            print!("{}", r.render_text());
            match range {
                Some(Ok(x)) => println!(
                    "  simulated competition flight (6-DOF, launch rules): range {x:.3} ft"
                ),
                Some(Err(e)) => println!("  simulated competition flight failed: {}", describe(e)),
                None => {}
            }
            println!();
        }
    }
    if let Some(dir) = &a.plot_dir {
        let mut batch = gio::OutputBatch::new();
        for q in gio::polar_quantities() {
            let svg = gio::polar_plot_svg(&reports, &q)?;
            batch.write_bytes(&plot_file(dir, &q), svg.as_bytes())?;
        }
        // The locus of aerodynamic centers (handout A21), where the table defines one.
        match gio::aero_center_plot_svg(&reports) {
            Ok(svg) => batch.write_bytes(&dir.join("polar_aero_center.svg"), svg.as_bytes())?,
            Err(e) => eprintln!("{}", describe(&e)),
        }
        batch.commit()?;
        if !a.json && !a.csv {
            println!("plots written to {}", dir.display());
        }
    }
    some_failed(&failed, a.files.len())
}

#[allow(clippy::too_many_arguments)]
fn run_crosscheck(
    file: &Path,
    trim: TrimArg,
    amplitude: f64,
    atmosphere: Option<Atmosphere>,
    stall: bool,
    plot_dir: Option<PathBuf>,
    log: bool,
    json: bool,
) -> Result<(), Error> {
    if let Some(dir) = &plot_dir {
        gio::create_dir(dir)?;
        gio::check_writable(&dir.join("probe.svg"))?;
    }
    let g = load(file)?;
    let opts = linear::CrosscheckOptions {
        trim: match trim {
            TrimArg::Glide => sim::TrimKind::Glide,
            TrimArg::Level => sim::TrimKind::LevelWithThrust,
        },
        amplitude,
        density: match atmosphere {
            Some(Atmosphere::Standard) => DensityChoice::Standard,
            Some(Atmosphere::Constant) | None => DensityChoice::Constant,
        },
        stall,
        ..Default::default()
    };
    let name = stem(file, &g.name);
    let (cc, flights) = linear::crosscheck(&g, &opts).map_err(|e| match e {
        Error::OutOfRange { .. } => e,
        e => Error::Invalid(in_file(file, &e)),
    })?;
    if json {
        println!("{}", to_json(&cc));
    } else {
        print!("{}", linear::render_text(&cc));
    }
    let mut svgs = Vec::new();
    if let Some(dir) = &plot_dir {
        for (label, p) in &flights {
            let svg = gio::response_plot_svg(label, p)?;
            let file_name = label.replace([' ', '(', ')'], "_").replace("__", "_");
            let path = dir.join(format!("crosscheck_{}.svg", file_name.trim_matches('_')));
            svgs.push((path, svg));
        }
    }
    let mut reqs = Vec::new();
    if log {
        let dir = PathBuf::from("logs");
        gio::create_dir(&dir)?;
        for (label, p) in &flights {
            let log_name = format!(
                "{name}-crosscheck-{}",
                label
                    .replace([' ', '(', ')'], "-")
                    .replace("--", "-")
                    .trim_matches('-')
            );
            reqs.push((
                LogRequest::default_paths(&dir, &log_name, sim::DEFAULT_LOG_RATE),
                p,
            ));
        }
    }
    // Every plot and log, or none of them.
    let mut outputs: Vec<(&str, &Path)> = svgs
        .iter()
        .map(|(p, _)| ("--plot-dir", p.as_path()))
        .collect();
    for (req, _) in &reqs {
        outputs.extend(req.paths().into_iter().map(|p| ("--log", p)));
    }
    check_outputs(&[file], &outputs)?;
    let mut batch = gio::OutputBatch::new();
    for (path, svg) in &svgs {
        batch.write_bytes(path, svg.as_bytes())?;
    }
    for (req, p) in &reqs {
        req.check()?;
        let f = linear::as_flight(p);
        let summary = f.summary(&g, None);
        gio::stage_flight_logs(&mut batch, req, &g, &f, &summary)?;
    }
    batch.commit()?;
    if !cc.pass {
        return Err(Error::Invalid(format!(
            "cross-check failed: a comparison is outside the tolerances ({})",
            cc.tolerances
        )));
    }
    Ok(())
}

fn run_score(paths: &[PathBuf], csv: bool, json: bool) -> Result<(), Error> {
    let files = tools::collect_files(paths)?;
    if files.is_empty() {
        return Err(Error::Invalid("score: no glider files found".into()));
    }
    let entries = tools::score(&files, &FlightOptions::default());
    if csv {
        print!("{}", tools::score_csv(&entries));
    } else if json {
        println!("{}", to_json(&entries));
    } else {
        render::score_table(&entries);
    }
    Ok(())
}

fn run_sweep(
    files: &[PathBuf],
    so: tools::SweepOptions,
    plot: Option<PathBuf>,
    json: bool,
) -> Result<(), Error> {
    if let Some(p) = &plot {
        if files.len() > 1 {
            return Err(Error::Invalid(format!(
                "--plot: draws one file's sweep, and {} files were given",
                files.len()
            )));
        }
        check_outputs(&[files[0].as_path()], &[("--plot", p)])?;
    }
    // Refuse a bad grid, tolerance or margin once, before any file is flown.
    tools::check_sweep(so.grid, so.tol)?;
    let mut all = Vec::new();
    let mut failed = Vec::new();
    for f in files {
        match load(f).and_then(|g| tools::sweep_with(&g, &so, &FlightOptions::default())) {
            Ok(sw) => {
                if !json {
                    render::sweep(&sw);
                }
                all.push(sw);
            }
            Err(e @ Error::OutOfRange { .. }) => return Err(e),
            Err(e) => failed.push(in_file(f, &e)),
        }
    }
    if json {
        println!("{}", to_json(&all));
    } else if all.len() > 1 {
        render::sweep_comparison(&all);
    }
    if let (Some(p), Some(sw)) = (&plot, all.first()) {
        gio::write_atomic(p, gio::sweep_plot_svg(sw)?.as_bytes())?;
    }
    some_failed(&failed, files.len())
}

#[allow(clippy::too_many_arguments)]
fn run_montecarlo(
    files: &[PathBuf],
    runs: usize,
    seed: u64,
    energy: Option<f64>,
    threads: Option<usize>,
    rtol: f64,
    bank_limit: f64,
    hist: Option<PathBuf>,
    json: bool,
) -> Result<(), Error> {
    if let Some(p) = &hist {
        if files.len() > 1 {
            return Err(Error::Invalid(format!(
                "--hist: draws one file's histogram, and {} files were given",
                files.len()
            )));
        }
        check_outputs(&[files[0].as_path()], &[("--hist", p)])?;
    }
    let threads = threads.map(tools::check_threads).transpose()?;
    if runs == 0 {
        return Err(Error::out_of_range(
            Parameter::Runs,
            runs,
            "must be at least 1",
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|err| {
            Error::out_of_range(Parameter::Threads, threads.unwrap_or(0), err.to_string())
        })?;
    let opts = FlightOptions {
        method: Method::Dop853 { rtol, atol: rtol },
        ..Default::default()
    };
    let mut all = Vec::new();
    let mut failed = Vec::new();
    for f in files {
        let bar = indicatif::ProgressBar::new(runs as u64);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} flights {eta}")
        {
            bar.set_style(style);
        }
        let tick = || bar.inc(1);
        let result = load(f).and_then(|g| {
            let e = sim::resolve_energy(energy, &g)?;
            pool.install(|| {
                tools::montecarlo_with(&g, e.energy, runs, seed, bank_limit, &opts, &tick)
            })
        });
        bar.finish_and_clear();
        match result {
            Ok(mc) => {
                if !json {
                    render::montecarlo(&mc, f, rtol);
                }
                all.push(mc);
            }
            Err(e @ Error::OutOfRange { .. }) => return Err(e),
            Err(e) => failed.push(in_file(f, &e)),
        }
    }
    if json {
        println!("{}", to_json(&all));
    } else if all.len() > 1 {
        render::montecarlo_comparison(&all);
    }
    if let (Some(p), Some(mc)) = (&hist, all.first()) {
        let ranges: Vec<f64> = mc.runs.iter().map(|r| r.range_ft).collect();
        let svg = gio::histogram_svg(
            &format!(
                "{}: range through gusts ({runs} flights, seed {seed})",
                mc.name
            ),
            "range [ft]",
            &ranges,
            40,
        )?;
        gio::write_atomic(p, svg.as_bytes())?;
    }
    some_failed(&failed, files.len())
}

fn run_design(
    file: &Path,
    output: Option<PathBuf>,
    elements: usize,
    json: bool,
    steps: args::StepsArgs,
    design_output: Option<PathBuf>,
    export_machupx: Option<PathBuf>,
) -> Result<(), Error> {
    if let Some(p) = &output {
        check_outputs(&[file], &[("--output", p)])?;
    }
    let mut d = glidersim::design::load_design_any(file)?;
    let options = glidersim::design::LiftingLineOptions {
        elements_per_semispan: elements,
        ..Default::default()
    };
    if steps.steps {
        d = run_steps(&d, &options, steps, json, design_output.as_deref())?;
    }
    let report = glidersim::design::derive_with(&d, options.clone())?;
    if let Some(p) = &output {
        let text = serde_json::to_string_pretty(&report.course_json).expect("JSON serializes");
        gio::write_atomic(p, format!("{text}\n").as_bytes())?;
    }
    if let Some(dir) = &export_machupx {
        let f = glidersim::design::export_machupx(&d, dir, elements)?;
        if !json {
            println!(
                "MachUpX files: {} {}",
                f.airplane.display(),
                f.scene.display()
            );
        }
    }
    if json {
        println!("{}", to_json(&report));
    } else {
        render::design(&report);
        let spread = glidersim::design::spread::ModelSpread::derive(&d, &options)?;
        print!("{}", glidersim::design::spread::render_spread(&spread));
        if let Some(p) = &output {
            println!("  course JSON written to {}", p.display());
        }
    }
    let broken: Vec<&str> = report
        .rules
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.rule.as_str())
        .collect();
    if broken.is_empty() {
        Ok(())
    } else {
        Err(Error::Invalid(format!(
            "{}: the design breaks {} rule(s): {}",
            file.display(),
            broken.len(),
            broken.join("; ")
        )))
    }
}

/// `design --steps`: the handout's steps A4-A13 on the file's surfaces, printed (not with
/// `--json`); the placed design continues through `design`.
fn run_steps(
    d: &glidersim::design::Design,
    options: &glidersim::design::LiftingLineOptions,
    steps: args::StepsArgs,
    json: bool,
    design_output: Option<&Path>,
) -> Result<glidersim::design::Design, Error> {
    if let Some(p) = design_output {
        check_outputs(&[d.file.as_path()], &[("--design-output", p)])?;
    }
    let targets = glidersim::design::StepTargets {
        static_margin: steps.target_margin,
        cn_beta: steps.target_cn_beta,
        cl_beta: steps.target_cl_beta,
        ..Default::default()
    };
    let r = glidersim::design::design_steps(d, &targets, options)?;
    if let Some(p) = design_output {
        let text = serde_json::to_string_pretty(&glidersim::design::design_json(&r.design))
            .expect("JSON serializes");
        gio::write_atomic(p, format!("{text}\n").as_bytes())?;
    }
    if !json {
        render::design_steps(&r);
        if let Some(p) = design_output {
            println!("  placed design written to {}", p.display());
        }
        println!();
    }
    Ok(r.design)
}

fn run_optimize(a: args::OptimizeArgs) -> Result<(), Error> {
    let outputs: Vec<(&str, &Path)> = [
        ("--output", a.output.as_deref()),
        ("--course", a.course.as_deref()),
        ("--history", a.history.as_deref()),
        ("--plot", a.plot.as_deref()),
    ]
    .into_iter()
    .filter_map(|(f, p)| p.map(|p| (f, p)))
    .collect();
    check_outputs(&[a.file.as_path()], &outputs)?;
    let d = glidersim::design::load_design(&a.file)?;
    let options = tools::OptimizeOptions {
        objective: match a.objective {
            args::ObjectiveArg::Range => tools::Objective::Range,
            args::ObjectiveArg::Backoff => tools::Objective::Backoff {
                backoff_ft_lbf: a.backoff,
            },
            args::ObjectiveArg::Gusts => tools::Objective::Gusts {
                runs: a.gust_runs,
                percentile: a.percentile,
                seed: a.seed,
            },
        },
        stability: tools::Stability {
            static_margin_min: a.margin_min,
            static_margin_max: a.margin_max,
            spiral_doubling_min_s: a.spiral_doubling,
            cn_beta_min: a.cn_beta_min,
            convergent_modes: !a.allow_divergent,
        },
        de: tools::DeOptions {
            population: a.population,
            generations: a.generations,
            seed: a.seed,
            ..Default::default()
        },
        elements: a.elements,
        ..Default::default()
    };
    let total = (a.population * (a.generations + 1)) as u64;
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} candidates {eta}")
    {
        bar.set_style(style);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
        .map_err(|err| {
            Error::out_of_range(Parameter::Threads, a.threads.unwrap_or(0), err.to_string())
        })?;
    let tick = || bar.inc(1);
    let r = pool.install(|| tools::optimize(&d, &options, &tick))?;
    bar.finish_and_clear();
    let pretty = |v: &serde_json::Value| {
        format!(
            "{}\n",
            serde_json::to_string_pretty(v).expect("JSON serializes")
        )
    };
    if let Some(p) = &a.output {
        gio::write_atomic(p, pretty(&r.design_json).as_bytes())?;
    }
    if let Some(p) = &a.course {
        gio::write_atomic(p, pretty(&r.course_json).as_bytes())?;
    }
    if let Some(p) = &a.history {
        gio::write_atomic(p, tools::history_csv(&r.history).as_bytes())?;
    }
    if let Some(p) = &a.plot {
        let series: Vec<(f64, f64, f64)> = r
            .history
            .iter()
            .map(|h| {
                (
                    h.generation as f64,
                    h.best_objective,
                    h.median_feasible_objective,
                )
            })
            .collect();
        let svg = gio::history_plot_svg(
            &format!(
                "{}: objective per generation (seed {})",
                r.optimum.name, a.seed
            ),
            &series,
        )?;
        gio::write_atomic(p, svg.as_bytes())?;
    }
    if a.json {
        println!("{}", to_json(&r));
    } else {
        render::optimize(&r);
        for (f, p) in &outputs {
            println!("  {f} written to {}", p.display());
        }
    }
    Ok(())
}

/// `report`: both gliders' analyses into DIR/report.md, DIR/report.html and the figures.
fn run_report(baseline: &Path, design: &Path, dir: &Path) -> Result<(), Error> {
    let inputs = [baseline, design];
    let flagged = |e: Error| match e {
        Error::Write { .. } => Error::Invalid(format!("--output: {e}")),
        e => e,
    };
    // The documents are checked before any work; the figures with them when written.
    let documents = gio::report_documents(dir);
    let paths: Vec<&Path> = documents.iter().map(|p| p.as_path()).collect();
    gio::check_report_outputs(&inputs, &paths).map_err(flagged)?;
    let report = tools::build_report(baseline, design, &tools::ReportOptions::default())?;
    for g in report.gliders() {
        for w in &g.glider.warnings {
            eprintln!("warning: {w}");
        }
    }
    let written = gio::write_report(&report, dir, &inputs).map_err(flagged)?;
    for g in report.gliders() {
        match &g.flight {
            Ok(c) => println!(
                "  {}: {} at {:.3} ft-lbf: range {:.2} ft in {:.2} s{}",
                g.role.label(),
                g.glider.name,
                c.energy.energy,
                c.summary.range_ft,
                c.summary.flight_time_s,
                if c.summary.stalled { " (stalled)" } else { "" }
            ),
            Err(e) => println!(
                "  {}: {}: competition flight failed: {e}",
                g.role.label(),
                g.glider.name
            ),
        }
    }
    println!(
        "report written to {} and {} with {} figures",
        written[0].display(),
        written[1].display(),
        written.len() - 2
    );
    Ok(())
}
