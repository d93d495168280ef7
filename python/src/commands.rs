//! The commands' work that lives in the CLI today (`src/bin/glidersim/main.rs`), repeated
//! here thinly with the same library calls and defaults so that results are identical to the
//! CLI's `--json`. Each function names the CLI function it mirrors; they go once the library
//! has its command layer (one request type per command), and the bindings call that instead.

use std::path::{Path, PathBuf};

use glidersim::design::{self, Design};
use glidersim::io::{self as gio, LogRequest};
use glidersim::sim::{self, DensityChoice, FlightOptions, Method, DEFAULT_RK4_STEP};
use glidersim::{tools, Error, Glider, Parameter, Result};
use pyo3::prelude::*;
use serde_json::Value;

use crate::errors::param_error;

/// A course or design file's text as a glider, keeping the design (`design::load_any`, which
/// drops it). The design is converted with the library's defaults, as `fly design.json`.
pub fn load(text: &str, path: &Path) -> Result<(Glider, Option<Design>)> {
    if design::is_design(text) {
        let d = design::parse_design(text, path)?;
        Ok((design::to_glider(&d)?, Some(d)))
    } else {
        Ok((glidersim::parse(text, path)?, None))
    }
}

/// `--atmosphere` with `--density` (main.rs `density_choice`).
pub fn density_choice(
    py: Python<'_>,
    atmosphere: Option<&str>,
    density: Option<f64>,
) -> PyResult<DensityChoice> {
    match (atmosphere, density) {
        (Some("standard"), Some(rho)) => Err(param_error(
            py,
            "density",
            "density [slug/ft^3]",
            &rho.to_string(),
            "gives a constant density; it cannot go with atmosphere=\"standard\"",
        )),
        (Some("constant") | None, Some(rho)) => Ok(DensityChoice::Given(rho)),
        (Some("standard"), None) => Ok(DensityChoice::Standard),
        (Some("constant"), None) => Ok(DensityChoice::Constant),
        (None, None) => Ok(DensityChoice::FromFile),
        (Some(other), _) => Err(param_error(
            py,
            "atmosphere",
            "density model",
            other,
            "must be \"standard\" or \"constant\"",
        )),
    }
}

/// `--integrator` (main.rs `args::Integrator`).
#[derive(Clone, Copy)]
pub enum Integrator {
    Rk4,
    Dopri5,
    Dop853,
}

pub fn integrator(py: Python<'_>, name: &str) -> PyResult<Integrator> {
    match name {
        "rk4" => Ok(Integrator::Rk4),
        "dopri5" => Ok(Integrator::Dopri5),
        "dop853" => Ok(Integrator::Dop853),
        other => Err(param_error(
            py,
            "integrator",
            "integration method",
            other,
            "must be \"dop853\", \"dopri5\" or \"rk4\"",
        )),
    }
}

pub fn ground_model(py: Python<'_>, name: &str) -> PyResult<glidersim::model::GroundEffectModel> {
    match name {
        "lifting-line" | "lifting_line" => Ok(glidersim::model::GroundEffectModel::LiftingLine),
        "mccormick" => Ok(glidersim::model::GroundEffectModel::McCormick),
        other => Err(param_error(
            py,
            "ground_effect_model",
            "ground-effect model",
            other,
            "must be \"lifting-line\" or \"mccormick\"",
        )),
    }
}

/// One flight of `fly` (main.rs `FlyArgs` for one file and one energy).
pub struct FlyRequest {
    pub energy: Option<f64>,
    pub integrator: Integrator,
    pub dt: Option<f64>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub gust_seed: Option<u64>,
    pub density: DensityChoice,
    pub stall: bool,
    pub ground_effect: bool,
    pub ground_model: glidersim::model::GroundEffectModel,
    pub gravity: f64,
    pub time_limit: Option<f64>,
    pub initial_from_file: bool,
    pub mcap: Option<PathBuf>,
    pub rrd: Option<PathBuf>,
    pub log_rate: f64,
}

/// main.rs `run_fly` for one file at one energy: the free flight, the gusty replay or the
/// competition flight, then the requested logs.
pub fn fly(g: &Glider, r: &FlyRequest) -> Result<(sim::Flight, sim::FlightSummary)> {
    let energy = if r.initial_from_file {
        None
    } else {
        Some(sim::resolve_energy(r.energy, g)?)
    };
    let logs = LogRequest {
        mcap: r.mcap.clone(),
        rrd: r.rrd.clone(),
        rate: r.log_rate,
    };
    if !logs.paths().is_empty() {
        with_python_signals(|| {
            gio::check_outputs(&[g.file.as_path()], &logs.paths())?;
            logs.check()
        })?;
    }
    // A gusty replay defaults to the Monte Carlo's tolerance, so it flies the run exactly.
    let default_tol = if r.gust_seed.is_some() {
        tools::MONTECARLO_TOLERANCE
    } else {
        sim::DEFAULT_TOLERANCE
    };
    let rtol = r.rtol.unwrap_or(default_tol);
    let atol = r.atol.unwrap_or(rtol);
    let method = match r.integrator {
        Integrator::Rk4 => Method::Rk4 {
            dt: r.dt.or(g.simulation.time_step).unwrap_or(DEFAULT_RK4_STEP),
        },
        Integrator::Dopri5 => Method::Dopri5 { rtol, atol },
        Integrator::Dop853 => Method::Dop853 { rtol, atol },
    };
    let opts = FlightOptions {
        method,
        gravity: r.gravity,
        density: r.density,
        stall: r.stall,
        ground_effect: r.ground_effect,
        ground_model: r.ground_model,
        time_limit: r.time_limit,
    };
    let (flight, summary) = match (energy, r.gust_seed) {
        (None, _) => {
            let flight = sim::fly(g, &sim::file_start(g)?, &opts)?;
            let summary = flight.summary(g, None);
            (flight, summary)
        }
        (Some(energy), Some(seed)) => {
            let (flight, mut summary) = tools::gust_flight(g, energy.energy, seed, &opts)?;
            summary.launch_energy_source = Some(energy.source);
            summary.notes.push(format!(
                "gusts: the file's {} ft/s gust model drawn from gust seed {seed} (a montecarlo run seed; same energy and tolerance replay that run)",
                g.aero.gust_magnitude
            ));
            (flight, summary)
        }
        (Some(energy), None) => sim::competition_flight(g, energy, &opts)?,
    };
    if !logs.paths().is_empty() {
        with_python_signals(|| gio::write_flight_logs(&logs, g, &flight, &summary))?;
    }
    Ok((flight, summary))
}

/// The rows of `fly --csv` (main.rs `run_fly`: `sim::sample` at the log rate, then
/// `gio::trajectory_row`).
pub fn sample_rows(g: &Glider, flight: &sim::Flight, rate: f64) -> Result<Vec<[f64; 27]>> {
    let samples = sim::sample(flight, rate)?;
    Ok(samples
        .iter()
        .map(|s| gio::trajectory_row(flight, g, s))
        .collect())
}

/// A flight's logs, checked first and written all or none (main.rs `run_fly`).
pub fn write_logs(
    g: &Glider,
    flight: &sim::Flight,
    summary: &sim::FlightSummary,
    mcap: Option<&Path>,
    rrd: Option<&Path>,
    rate: f64,
) -> Result<Vec<PathBuf>> {
    let logs = LogRequest {
        mcap: mcap.map(Path::to_path_buf),
        rrd: rrd.map(Path::to_path_buf),
        rate,
    };
    if logs.paths().is_empty() {
        return Err(Error::Invalid(
            "write_logs: give mcap=PATH, rrd=PATH or both".into(),
        ));
    }
    with_python_signals(|| {
        gio::check_outputs(&[g.file.as_path()], &logs.paths())?;
        logs.check()?;
        gio::write_flight_logs(&logs, g, flight, summary)
    })
}

/// The options of `polar` (main.rs `PolarArgs` for one file).
pub struct PolarRequest {
    pub alpha: (f64, f64, f64),
    pub density: Option<f64>,
    pub stall: bool,
    pub cl_max: Option<f64>,
    pub fit_cl: Option<(f64, f64)>,
    /// Also fly the simulated competition flight the CLI prints beside the table.
    pub flight: bool,
}

/// main.rs `run_polar` for one file: the analysis density, the table, the simulated range.
pub fn polar(g: &Glider, r: &PolarRequest) -> Result<(tools::PolarReport, Option<f64>)> {
    let density = glidersim::linear::analysis_density(g, r.density)?;
    let opts = tools::PolarOptions {
        alpha_deg: r.alpha,
        density: density.density,
        stall: r.stall,
        cl_max: r.cl_max,
        fit_cl: r.fit_cl,
    };
    let report = tools::polar(g, &opts)?;
    let range = if r.flight {
        tools::simulated_range(g).ok()
    } else {
        None
    };
    Ok((report, range))
}

/// main.rs `run_score`: the files of the paths, flown with the default options.
pub fn score(paths: &[PathBuf]) -> Result<Vec<tools::Entry>> {
    let files = tools::collect_files(paths)?;
    if files.is_empty() {
        return Err(Error::Invalid("score: no glider files found".into()));
    }
    Ok(tools::score(&files, &FlightOptions::default()))
}

/// `--margin`: a number of ft-lbf, or a string "N%" or "N" (main.rs `parse_margin`).
pub fn margin(py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<tools::Margin> {
    if let Ok(x) = m.extract::<f64>() {
        return Ok(tools::Margin::FtLbf(x));
    }
    let text: String = m.extract()?;
    let t = text.trim();
    let (num, percent) = match t.strip_suffix('%') {
        Some(n) => (n.trim(), true),
        None => (t, false),
    };
    let v: f64 = num.parse().map_err(|_| {
        param_error(
            py,
            "margin",
            "energy margin below the cliff",
            &text,
            "is not a number of ft-lbf or a percentage such as \"5%\"",
        )
    })?;
    Ok(if percent {
        tools::Margin::Percent(v)
    } else {
        tools::Margin::FtLbf(v)
    })
}

/// main.rs `run_sweep` for one file: the grid checked once, then the sweep with the default
/// flight options.
pub fn sweep(g: &Glider, so: &tools::SweepOptions) -> Result<tools::Sweep> {
    tools::check_sweep(so.grid, so.tol)?;
    tools::sweep_with(g, so, &FlightOptions::default())
}

/// The checks main.rs `run_montecarlo` makes before any flight: threads, runs, energy.
pub fn montecarlo_checks(
    g: &Glider,
    runs: usize,
    threads: Option<usize>,
    energy: Option<f64>,
) -> Result<(Option<usize>, f64)> {
    let threads = threads.map(tools::check_threads).transpose()?;
    if runs == 0 {
        return Err(Error::out_of_range(
            Parameter::Runs,
            runs,
            "must be at least 1",
        ));
    }
    Ok((threads, sim::resolve_energy(energy, g)?.energy))
}

/// main.rs `run_montecarlo` for one file (inside the caller's thread pool).
pub fn montecarlo(
    g: &Glider,
    runs: usize,
    seed: u64,
    energy: f64,
    rtol: f64,
    bank_limit: f64,
    tick: &(dyn Fn() + Sync),
) -> Result<tools::MonteCarlo> {
    let opts = FlightOptions {
        method: Method::Dop853 { rtol, atol: rtol },
        ..Default::default()
    };
    tools::montecarlo_with(g, energy, runs, seed, bank_limit, &opts, tick)
}

/// main.rs `run_design` and `run_steps` (without their files): the steps first when asked,
/// then the derivation; returns the report and the placed design's JSON.
pub fn design(
    d: &Design,
    elements: usize,
    targets: Option<(f64, f64, f64)>,
) -> Result<(design::DesignReport, Option<Value>)> {
    let options = design::LiftingLineOptions {
        elements_per_semispan: elements,
        ..Default::default()
    };
    let mut d = d.clone();
    let mut placed = None;
    if let Some((static_margin, cn_beta, cl_beta)) = targets {
        let t = design::StepTargets {
            static_margin,
            cn_beta,
            cl_beta,
            ..Default::default()
        };
        let r = design::design_steps(&d, &t, &options)?;
        placed = Some(design::design_json(&r.design));
        d = r.design;
    }
    Ok((design::derive_with(&d, options)?, placed))
}

/// A file argument of `report`: a path, or a Glider read from a file.
pub fn file_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    if let Ok(g) = obj.cast::<crate::Glider>() {
        let file = g.get().glider.file.clone();
        if file.as_os_str() == "<dict>" || !file.is_file() {
            return Err(param_error(
                py,
                "baseline/design",
                "",
                &file.display().to_string(),
                "the report reads its gliders from files: pass a path, or a Glider loaded from a file",
            ));
        }
        return Ok(file);
    }
    obj.extract::<PathBuf>()
}

/// main.rs `run_report`: check the documents, gather both gliders, write every file.
/// Returns the written files and each glider's competition flight, as a JSON object.
pub fn report(baseline: &Path, new_glider: &Path, dir: &Path) -> Result<Value> {
    let inputs = [baseline, new_glider];
    let documents = gio::report_documents(dir);
    let paths: Vec<&Path> = documents.iter().map(|p| p.as_path()).collect();
    with_python_signals(|| gio::check_report_outputs(&inputs, &paths))?;
    let report = tools::build_report(baseline, new_glider, &tools::ReportOptions::default())?;
    let written = with_python_signals(|| gio::write_report(&report, dir, &inputs))?;
    let gliders: Vec<Value> = report
        .gliders()
        .iter()
        .map(|g| {
            let mut o = serde_json::json!({
                "role": g.role.label(),
                "name": g.glider.name,
                "file": g.file.display().to_string(),
            });
            match &g.flight {
                Ok(c) => {
                    o["energy_ft_lbf"] = c.energy.energy.into();
                    o["range_ft"] = c.summary.range_ft.into();
                    o["flight_time_s"] = c.summary.flight_time_s.into();
                    o["stalled"] = c.summary.stalled.into();
                }
                Err(e) => o["error"] = e.clone().into(),
            }
            o
        })
        .collect();
    Ok(serde_json::json!({
        "output": dir.display().to_string(),
        "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "gliders": gliders,
    }))
}

/// Run `f`, then put back the SIGINT and SIGTERM handlers it found. The library installs its
/// own handlers (remove temporaries, then exit) the first time it writes a file; in Python
/// that would turn a later Ctrl-C into a process exit instead of KeyboardInterrupt. During
/// `f` itself the library's handler is in force, so a Ctrl-C while a file is written still
/// removes the temporaries (and ends the process, as the CLI does).
pub fn with_python_signals<T>(f: impl FnOnce() -> T) -> T {
    const SIGNALS: [libc::c_int; 2] = [libc::SIGINT, libc::SIGTERM];
    // SAFETY: sigaction with a null new action only reads the current one into `saved`.
    let mut saved: [libc::sigaction; 2] = unsafe { std::mem::zeroed() };
    for (sig, old) in SIGNALS.iter().zip(saved.iter_mut()) {
        unsafe {
            libc::sigaction(*sig, std::ptr::null(), old);
        }
    }
    let r = f();
    for (sig, old) in SIGNALS.iter().zip(saved.iter()) {
        // SAFETY: restoring an action read above, unchanged.
        unsafe {
            libc::sigaction(*sig, old, std::ptr::null_mut());
        }
    }
    r
}
