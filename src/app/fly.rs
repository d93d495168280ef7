//! `fly`: every file at every energy (or its own), with trajectories, figures and logs.

use std::path::{Path, PathBuf};

use crate::app::outputs::{check_outputs, run_labels, slug, Written};
use crate::domain::{check, check_opt};
use crate::error::{Error, OutputRole, Parameter, Result};
use crate::io::{self as gio, LogRequest};
use crate::model::{Glider, GroundEffectModel};
use crate::sim::{self, DensityChoice, Flight, FlightOptions, FlightSummary, Method};

/// Most flights of one `fly` command: each is kept with its dense trajectory (about 1 MB)
/// until the outputs are written.
pub const MAX_FLIGHTS: usize = 100;

/// The integration method of a flight, its tolerances given apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    Rk4,
    Dopri5,
    #[default]
    Dop853,
}

/// What `fly` is asked to do. `Default` is the competition flight of each file at its own
/// energy with the simulator's defaults; set `files`.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyRequest {
    /// Glider files (course or design).
    pub files: Vec<PathBuf>,
    /// Launch energies [ft-lbf], each flown for every file; empty: each file's own (the
    /// file's, else the 20 ft-lbf rule maximum).
    pub energies: Vec<f64>,
    pub integrator: Integrator,
    /// RK4 step [s]; `None`: the file's `time_step[sec]`, else [`sim::DEFAULT_RK4_STEP`].
    pub dt: Option<f64>,
    /// Relative tolerance; `None`: [`sim::DEFAULT_TOLERANCE`], or the Monte Carlo's with a
    /// gust seed (so that the flight replays that run).
    pub rtol: Option<f64>,
    /// Absolute tolerance; `None`: as `rtol`.
    pub atol: Option<f64>,
    /// Fly through the file's gusts drawn from this Monte Carlo run seed.
    pub gust_seed: Option<u64>,
    pub density: DensityChoice,
    pub stall: bool,
    pub ground_effect: bool,
    pub ground_model: GroundEffectModel,
    /// Gravity [ft/s^2].
    pub gravity: f64,
    /// Time limit [s]; `None`: to touchdown (scored) or the file's total time (free flight).
    pub time_limit: Option<f64>,
    /// Fly the file's `initial` block instead of the competition launch (not scored).
    pub initial_from_file: bool,
    /// The trajectory table; several flights write one file each, PATH's stem plus the run.
    pub csv: Option<PathBuf>,
    /// A folder for the trajectory figures.
    pub plot: Option<PathBuf>,
    /// A folder for one MCAP and one rerun log per flight (`Some("logs")` on the CLI).
    pub log_folder: Option<PathBuf>,
    /// The MCAP log of the one flight.
    pub mcap: Option<PathBuf>,
    /// The rerun log of the one flight.
    pub rrd: Option<PathBuf>,
    /// Sample rate of logs, tables and figures [Hz].
    pub log_rate: f64,
}

impl Default for FlyRequest {
    fn default() -> Self {
        let flight = FlightOptions::default();
        FlyRequest {
            files: Vec::new(),
            energies: Vec::new(),
            integrator: Integrator::default(),
            dt: None,
            rtol: None,
            atol: None,
            gust_seed: None,
            density: flight.density,
            stall: flight.stall,
            ground_effect: flight.ground_effect,
            ground_model: flight.ground_model,
            gravity: flight.gravity,
            time_limit: None,
            initial_from_file: false,
            csv: None,
            plot: None,
            log_folder: None,
            mcap: None,
            rrd: None,
            log_rate: sim::DEFAULT_LOG_RATE,
        }
    }
}

/// One flown flight of `fly`.
#[derive(Debug, Clone)]
pub struct FlownRun {
    /// Index into [`FlyOutcome::gliders`] (and the request's files).
    pub file: usize,
    /// Legend and table label: "stem @ E ft-lbf".
    pub label: String,
    pub flight: Flight,
    pub summary: FlightSummary,
    /// Flew backwards at a step, or landed behind the launch point.
    pub looped: bool,
}

/// What `fly` did.
#[derive(Debug, Clone)]
pub struct FlyOutcome {
    pub gliders: Vec<Glider>,
    pub runs: Vec<FlownRun>,
    /// Every file written, in order (CSV, logs, then figures).
    pub written: Vec<Written>,
    /// The figures written into the plot folder, by file name.
    pub figures: Vec<String>,
}

/// A planned flight: a file at one launch energy (none for a free flight).
struct Planned {
    file: usize,
    energy: Option<sim::LaunchEnergy>,
    label: String,
    slug: String,
}

impl FlyRequest {
    /// The request's numbers against their domains.
    pub fn validate(&self) -> Result<()> {
        if self.files.is_empty() {
            return Err(Error::Invalid("fly: no glider file given".into()));
        }
        for &e in &self.energies {
            check(Parameter::LaunchEnergy, e)?;
        }
        check_opt(Parameter::TimeStep, self.dt)?;
        check_opt(Parameter::RelativeTolerance, self.rtol)?;
        check_opt(Parameter::AbsoluteTolerance, self.atol)?;
        check(Parameter::Gravity, self.gravity)?;
        check_opt(Parameter::TimeLimit, self.time_limit)?;
        check(Parameter::LogRate, self.log_rate)?;
        if let DensityChoice::Given(rho) = self.density {
            check(Parameter::Density, rho)?;
        }
        // The library refuses what the CLI's argument parser already does: a free flight
        // starts from the file's `initial` block, with no launch and no gust run to replay.
        if self.initial_from_file && !self.energies.is_empty() {
            return Err(Error::out_of_range(
                Parameter::LaunchEnergy,
                format!("{:?}", self.energies),
                "a flight from the file's initial state has no launch energy: give one or the other",
            ));
        }
        if let (true, Some(seed)) = (self.initial_from_file, self.gust_seed) {
            return Err(Error::Invalid(format!(
                "fly: gust seed {seed} replays a competition flight of montecarlo, not a flight from the file's initial state"
            )));
        }
        let flights = if self.initial_from_file {
            self.files.len()
        } else {
            self.files.len() * self.energies.len().max(1)
        };
        if flights > MAX_FLIGHTS {
            return Err(Error::out_of_range(
                Parameter::LaunchEnergy,
                format!("{} energies x {} files", self.energies.len(), self.files.len()),
                format!("at most {MAX_FLIGHTS} flights in one command (each is kept with its trajectory); a sweep covers a range of energies"),
            ));
        }
        if flights > 1 && (self.mcap.is_some() || self.rrd.is_some()) {
            let role = if self.mcap.is_some() {
                OutputRole::Mcap
            } else {
                OutputRole::Rrd
            };
            return Err(Error::Output {
                role,
                source: Box::new(Error::Invalid(format!(
                    "writes one flight's log, and {flights} flights were asked for (files x energies); write one log per flight into a log folder instead"
                ))),
            });
        }
        Ok(())
    }

    /// The flight options of `glider`'s flights.
    fn flight_options(&self, glider: &Glider) -> FlightOptions {
        // A gusty replay defaults to the Monte Carlo's tolerance, so it flies the run exactly.
        let default_tol = if self.gust_seed.is_some() {
            crate::tools::MONTECARLO_TOLERANCE
        } else {
            sim::DEFAULT_TOLERANCE
        };
        let rtol = self.rtol.unwrap_or(default_tol);
        let atol = self.atol.unwrap_or(rtol);
        let method = match self.integrator {
            Integrator::Rk4 => Method::Rk4 {
                dt: self
                    .dt
                    .or(glider.simulation.time_step)
                    .unwrap_or(sim::DEFAULT_RK4_STEP),
            },
            Integrator::Dopri5 => Method::Dopri5 { rtol, atol },
            Integrator::Dop853 => Method::Dop853 { rtol, atol },
        };
        FlightOptions {
            method,
            gravity: self.gravity,
            density: self.density,
            stall: self.stall,
            ground_effect: self.ground_effect,
            ground_model: self.ground_model,
            time_limit: self.time_limit,
        }
    }

    /// Every file at every energy (file-major), or at its own; energies checked before any
    /// flight.
    fn plan(&self, gliders: &[Glider]) -> Result<Vec<Planned>> {
        let names = run_labels(&self.files);
        let mut runs = Vec::new();
        for (k, (g, name)) in gliders.iter().zip(&names).enumerate() {
            if self.initial_from_file {
                runs.push(Planned {
                    file: k,
                    energy: None,
                    label: format!("{name} (initial state)"),
                    slug: slug(name),
                });
                continue;
            }
            let given: Vec<Option<f64>> = if self.energies.is_empty() {
                vec![None]
            } else {
                self.energies.iter().map(|&e| Some(e)).collect()
            };
            for e in given {
                let energy = sim::resolve_energy(e, g)?;
                let seed = self
                    .gust_seed
                    .map(|s| format!(", gust seed {s}"))
                    .unwrap_or_default();
                runs.push(Planned {
                    file: k,
                    energy: Some(energy),
                    label: format!("{name} @ {} ft-lbf{seed}", energy.energy),
                    slug: format!("{}_{}ftlbf", slug(name), energy.energy),
                });
            }
        }
        Ok(runs)
    }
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

/// The output plan of a fly request: log requests per run, CSV paths, figure paths.
struct OutputPlan {
    logs: Vec<LogRequest>,
    csv: Vec<PathBuf>,
    figures: Vec<PathBuf>,
}

fn output_plan(req: &FlyRequest, runs: &[Planned]) -> OutputPlan {
    let several = runs.len() > 1;
    let names = run_labels(&req.files);
    let logs = runs
        .iter()
        .map(|run| {
            let mut logs = match &req.log_folder {
                Some(dir) => {
                    let name = if several {
                        run.slug.clone()
                    } else {
                        slug(&names[run.file])
                    };
                    LogRequest::default_paths(dir, &name, req.log_rate)
                }
                None => LogRequest {
                    mcap: None,
                    rrd: None,
                    rate: req.log_rate,
                    folder: None,
                },
            };
            if req.mcap.is_some() {
                logs.mcap = req.mcap.clone();
            }
            if req.rrd.is_some() {
                logs.rrd = req.rrd.clone();
            }
            logs
        })
        .collect();
    let csv = match &req.csv {
        Some(p) if several => runs.iter().map(|r| per_run_path(p, &r.slug)).collect(),
        Some(p) => vec![p.clone()],
        None => Vec::new(),
    };
    let figures = req
        .plot
        .iter()
        .flat_map(|d| gio::TRAJECTORY_FIGURES.iter().map(move |n| d.join(n)))
        .collect();
    OutputPlan { logs, csv, figures }
}

/// The role of one of a log request's paths: a file named in the log folder, or the MCAP or
/// rerun log the caller named.
fn log_role(logs: &LogRequest, p: &Path) -> OutputRole {
    if logs.folder_paths().contains(&p) {
        OutputRole::LogFolder
    } else if logs.mcap.as_deref() == Some(p) {
        OutputRole::Mcap
    } else {
        OutputRole::Rrd
    }
}

impl OutputPlan {
    /// Every output checked, and every folder created and probed, before any flight.
    fn check(&self, req: &FlyRequest) -> Result<()> {
        let inputs: Vec<&Path> = req.files.iter().map(|f| f.as_path()).collect();
        let mut given: Vec<(OutputRole, &Path)> = Vec::new();
        let mut owned: Vec<(OutputRole, &Path)> = Vec::new();
        for logs in &self.logs {
            for p in logs.paths() {
                match log_role(logs, p) {
                    OutputRole::LogFolder => owned.push((OutputRole::LogFolder, p)),
                    role => given.push((role, p)),
                }
            }
        }
        given.extend(
            self.csv
                .iter()
                .map(|p| (OutputRole::TrajectoryCsv, p.as_path())),
        );
        owned.extend(
            self.figures
                .iter()
                .map(|p| (OutputRole::FigureFolder, p.as_path())),
        );
        if !given.is_empty() || !owned.is_empty() {
            check_outputs(&inputs, &given, &owned)?;
        }
        for logs in &self.logs {
            // The .rrd feature and the sample rate (also the rate of the CSV and figures).
            if !logs.paths().is_empty() || req.csv.is_some() || req.plot.is_some() {
                logs.check()?;
            }
        }
        Ok(())
    }
}

/// Fly the request: load every file, plan and check every output, fly, and write every CSV,
/// log and figure in one batch (all or none).
pub fn fly(req: &FlyRequest) -> Result<FlyOutcome> {
    req.validate()?;
    let gliders = req
        .files
        .iter()
        .map(|f| crate::design::load_any(f))
        .collect::<Result<Vec<_>>>()?;
    fly_gliders(req, gliders)
}

/// [`fly`] on gliders already in memory (a face that holds them, as the Python package does):
/// `gliders[k]` stands for `req.files[k]`, which names it in labels and is checked against the
/// outputs; no file is read.
pub fn fly_loaded(req: &FlyRequest, gliders: Vec<Glider>) -> Result<FlyOutcome> {
    req.validate()?;
    if gliders.len() != req.files.len() {
        return Err(Error::Invalid(format!(
            "fly: {} gliders for {} files",
            gliders.len(),
            req.files.len()
        )));
    }
    fly_gliders(req, gliders)
}

fn fly_gliders(req: &FlyRequest, gliders: Vec<Glider>) -> Result<FlyOutcome> {
    let planned = req.plan(&gliders)?;
    let plan = output_plan(req, &planned);
    plan.check(req)?;
    let mut runs = Vec::new();
    for p in planned {
        let glider = &gliders[p.file];
        let opts = req.flight_options(glider);
        let (flight, summary) = fly_one(glider, p.energy, req.gust_seed, &opts)?;
        let looped = flight.flew_backwards() || summary.landed_behind_launch;
        runs.push((
            p.slug,
            FlownRun {
                file: p.file,
                label: p.label,
                flight,
                summary,
                looped,
            },
        ));
    }
    let (written, figures) = write_outputs(req, &plan, &runs, &gliders)?;
    Ok(FlyOutcome {
        gliders,
        runs: runs.into_iter().map(|(_, r)| r).collect(),
        written,
        figures,
    })
}

/// One flight: free from the file's state, gusty from a seed, or the calm competition flight.
fn fly_one(
    glider: &Glider,
    energy: Option<sim::LaunchEnergy>,
    gust_seed: Option<u64>,
    opts: &FlightOptions,
) -> Result<(Flight, FlightSummary)> {
    match (energy, gust_seed) {
        (None, _) => {
            let flight = sim::fly(glider, &sim::file_start(glider)?, opts)?;
            let summary = flight.summary(glider, None);
            Ok((flight, summary))
        }
        (Some(energy), Some(seed)) => {
            let (flight, mut summary) =
                crate::tools::gust_flight(glider, energy.energy, seed, opts)?;
            summary.launch_energy_source = Some(energy.source);
            summary.notes.push(sim::Note::new(sim::NoteKind::Gusts, format!(
                "gusts: the file's {} ft/s gust model drawn from gust seed {seed} (a montecarlo run seed; same energy and tolerance replay that run)",
                glider.aero.gust_magnitude
            )));
            Ok((flight, summary))
        }
        (Some(energy), None) => sim::competition_flight(glider, energy, opts),
    }
}

/// Every CSV, log and figure of the command, or none of them.
fn write_outputs(
    req: &FlyRequest,
    plan: &OutputPlan,
    runs: &[(String, FlownRun)],
    gliders: &[Glider],
) -> Result<(Vec<Written>, Vec<String>)> {
    let mut batch = gio::OutputBatch::new();
    let mut written = Vec::new();
    let sampled = req.csv.is_some() || req.plot.is_some();
    let mut samples = Vec::new();
    for (k, (_, run)) in runs.iter().enumerate() {
        let glider = &gliders[run.file];
        if sampled {
            samples.push(sim::sample(&run.flight, req.log_rate)?);
        }
        if let Some(p) = plan.csv.get(k) {
            let text = gio::trajectory_csv(&run.flight, glider, &samples[k]);
            batch.write_bytes(p, text.as_bytes())?;
            written.push(Written {
                role: OutputRole::TrajectoryCsv,
                path: p.clone(),
            });
        }
        let logs = &plan.logs[k];
        if !logs.paths().is_empty() {
            for p in gio::stage_flight_logs(&mut batch, logs, glider, &run.flight, &run.summary)? {
                let role = log_role(logs, &p);
                written.push(Written { role, path: p });
            }
        }
    }
    let mut figures = Vec::new();
    if let Some(dir) = &req.plot {
        let traj: Vec<gio::TrajectoryRun> = runs
            .iter()
            .zip(&samples)
            .map(|((_, run), s)| gio::TrajectoryRun {
                label: run.label.clone(),
                samples: s,
                ground_altitude_ft: gliders[run.file].simulation.ground_altitude,
            })
            .collect();
        for (name, svg) in gio::trajectory_plots_svg(&traj)? {
            let p = dir.join(&name);
            batch.write_bytes(&p, svg.as_bytes())?;
            batch.own(&p);
            figures.push(name);
        }
    }
    batch.commit()?;
    Ok((written, figures))
}
