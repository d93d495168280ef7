//! One function per command: run its request through the command layer and render the
//! result. No physics and no decisions here beyond what to print.

use std::path::{Path, PathBuf};

use glidersim::app;
use glidersim::io as gio;
use glidersim::linear;
use glidersim::sim;
use glidersim::tools;
use glidersim::Error;

use crate::args::{self, FlyArgs, PolarArgs};
use crate::render;
use crate::requests;
use crate::{describe, role_flag};

/// An error of one of several input files, naming the file when the error does not.
pub fn in_file(file: &Path, e: &Error) -> String {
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
pub fn some_failed(failed: &[String], total: usize) -> Result<(), Error> {
    if failed.is_empty() {
        return Ok(());
    }
    for f in failed {
        errln!("error: {f}");
    }
    Err(Error::Invalid(format!(
        "{} of {total} file(s) failed (their errors are above)",
        failed.len()
    )))
}

/// A glider's warnings (unknown keys), on standard error.
pub fn warn(g: &glidersim::Glider) {
    for w in &g.warnings {
        errln!("warning: {w}");
    }
}

pub fn run_fly(a: FlyArgs) -> Result<(), Error> {
    let outcome = app::fly(&requests::fly_request(&a)?)?;
    for g in &outcome.gliders {
        warn(g);
    }
    let several = outcome.runs.len() > 1;
    if a.log && !gio::RERUN_AVAILABLE && !a.json {
        outln!("note: built without the `rerun` feature, no .rrd written");
    }
    if a.json {
        if several {
            let all: Vec<&sim::FlightSummary> = outcome.runs.iter().map(|r| &r.summary).collect();
            outln!("{}", to_json(&all));
        } else {
            outln!("{}", to_json(&outcome.runs[0].summary));
        }
        return Ok(());
    }
    for run in &outcome.runs {
        render::flight_summary(
            &run.summary,
            &render::FlyContext {
                file: &a.files[run.file],
                looped: run.looped,
                verbose: a.verbose,
                gust_seed: a.gust_seed,
            },
        );
        if several {
            outln!();
        }
    }
    if several {
        let rows: Vec<(&str, &sim::FlightSummary, bool)> = outcome
            .runs
            .iter()
            .map(|r| (r.label.as_str(), &r.summary, r.looped))
            .collect();
        render::fly_comparison(&rows);
    }
    for w in outcome
        .written
        .iter()
        .filter(|w| w.role != app::OutputRole::FigureFolder)
    {
        let what = if w.role == app::OutputRole::TrajectoryCsv {
            "CSV"
        } else {
            "log"
        };
        outln!("  {what} written to {}", w.path.display());
    }
    if let (Some(dir), false) = (&a.plot, outcome.figures.is_empty()) {
        outln!(
            "  figures written to {}: {}",
            dir.display(),
            outcome.figures.join(", ")
        );
    }
    Ok(())
}

/// The results of a command over several files: warnings printed, the successes (with
/// their files) and the failures as messages.
fn split<'a, T>(
    warnings: &[String],
    results: &'a [(PathBuf, Result<T, Error>)],
) -> (Vec<(&'a Path, &'a T)>, Vec<String>) {
    for w in warnings {
        errln!("warning: {w}");
    }
    let mut ok = Vec::new();
    let mut failed = Vec::new();
    for (f, r) in results {
        match r {
            Ok(x) => ok.push((f.as_path(), x)),
            Err(e) => failed.push(in_file(f, e)),
        }
    }
    (ok, failed)
}

pub fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("results serialize")
}

pub fn run_modes(req: app::ModesRequest, json: bool) -> Result<(), Error> {
    let outcome = app::modes(&req)?;
    let (ok, failed) = split(&outcome.warnings, &outcome.results);
    let all: Vec<_> = ok.into_iter().map(|(_, a)| a).collect();
    if json {
        outln!("{}", to_json(&all));
    } else {
        for a in &all {
            outln!("{}", a.render_text());
        }
    }
    if let (Some(p), false) = (&req.plot, json) {
        outln!("eigenvalue plot written to {}", p.display());
    }
    some_failed(&failed, req.files.len())
}

pub fn run_polar(a: PolarArgs) -> Result<(), Error> {
    let req = app::PolarRequest {
        files: a.files,
        alpha_deg: a.alpha.0,
        density: a.density,
        stall: !a.no_stall,
        cl_max: a.cl_max,
        fit_cl: a.fit_cl,
        flight: !a.no_flight,
        plot_dir: a.plot_dir,
    };
    let outcome = app::polar(&req)?;
    for w in &outcome.warnings {
        errln!("warning: {w}");
    }
    let failed: Vec<String> = outcome
        .results
        .iter()
        .filter_map(|(f, r)| r.as_ref().err().map(|e| in_file(f, e)))
        .collect();
    let reports = outcome.reports();
    if a.csv {
        let owned: Vec<tools::PolarReport> = reports.iter().map(|r| (*r).clone()).collect();
        out!("{}", tools::to_csv(&owned));
    } else if a.json {
        outln!("{}", to_json(&reports));
    } else {
        for r in outcome.results.iter().filter_map(|(_, r)| r.as_ref().ok()) {
            out!("{}", r.report.render_text());
            match &r.range_ft {
                Some(Ok(x)) => {
                    outln!("  simulated competition flight (6-DOF, launch rules): range {x:.3} ft")
                }
                Some(Err(e)) => outln!("  simulated competition flight failed: {}", describe(e)),
                None => {}
            }
            outln!();
        }
    }
    if let Some(e) = &outcome.aero_center_skipped {
        errln!("{}", describe(e));
    }
    if let (Some(dir), false) = (&req.plot_dir, a.json || a.csv) {
        outln!("plots written to {}", dir.display());
    }
    some_failed(&failed, req.files.len())
}

pub fn run_crosscheck(req: app::CrosscheckRequest, json: bool) -> Result<(), Error> {
    let outcome = app::crosscheck(&req)?;
    for w in &outcome.warnings {
        errln!("warning: {w}");
    }
    let cc = &outcome.crosscheck;
    if json {
        outln!("{}", to_json(cc));
    } else {
        out!("{}", linear::render_text(cc));
    }
    if !cc.pass {
        return Err(Error::Invalid(format!(
            "cross-check failed: a comparison is outside the tolerances ({})",
            cc.tolerances
        )));
    }
    Ok(())
}

pub fn run_score(paths: Vec<PathBuf>, csv: bool, json: bool) -> Result<(), Error> {
    let entries = app::score(&app::ScoreRequest { paths })?;
    if csv {
        out!("{}", tools::score_csv(&entries));
    } else if json {
        outln!("{}", to_json(&entries));
    } else {
        render::score_table(&entries);
    }
    Ok(())
}

pub fn run_sweep(req: app::SweepRequest, json: bool) -> Result<(), Error> {
    let outcome = app::sweep(&req)?;
    let (ok, failed) = split(&outcome.warnings, &outcome.results);
    let all: Vec<tools::Sweep> = ok.into_iter().map(|(_, sw)| sw.clone()).collect();
    if !json {
        all.iter().for_each(render::sweep);
    }
    if json {
        outln!("{}", to_json(&all));
    } else if all.len() > 1 {
        render::sweep_comparison(&all);
    }
    some_failed(&failed, req.files.len())
}

pub fn run_montecarlo(req: app::MontecarloRequest, json: bool) -> Result<(), Error> {
    req.validate()?;
    let bar = indicatif::ProgressBar::new((req.runs * req.files.len()) as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} flights {eta}")
    {
        bar.set_style(style);
    }
    let outcome = app::montecarlo(&req, &|_| bar.inc(1));
    bar.finish_and_clear();
    let outcome = outcome?;
    let (ok, failed) = split(&outcome.warnings, &outcome.results);
    if !json {
        for (f, mc) in &ok {
            render::montecarlo(mc, f, req.rtol);
        }
    }
    let all: Vec<_> = ok.into_iter().map(|(_, mc)| mc).collect();
    if json {
        outln!("{}", to_json(&all));
    } else if all.len() > 1 {
        render::montecarlo_comparison(&all);
    }
    some_failed(&failed, req.files.len())
}

pub fn run_design(req: app::DesignRequest, json: bool) -> Result<(), Error> {
    let outcome = app::design(&req)?;
    if let (Some(r), false) = (&outcome.steps, json) {
        render::design_steps(r);
        if let Some(p) = &req.design_output {
            outln!("  placed design written to {}", p.display());
        }
        outln!();
    }
    let machupx: Vec<String> = outcome
        .written
        .iter()
        .filter(|w| w.role == app::OutputRole::MachUpXFolder)
        .map(|w| w.path.display().to_string())
        .collect();
    if !json && !machupx.is_empty() {
        outln!("MachUpX files: {}", machupx.join(" "));
    }
    if json {
        outln!("{}", to_json(&outcome.report));
    } else {
        render::design(&outcome.report);
        if let Some(spread) = &outcome.spread {
            out!("{}", glidersim::design::spread::render_spread(spread));
        }
        if let Some(p) = &req.course_output {
            outln!("  course JSON written to {}", p.display());
        }
    }
    let broken = outcome.broken_rules();
    if broken.is_empty() {
        Ok(())
    } else {
        Err(Error::Invalid(format!(
            "{}: the design breaks {} rule(s): {}",
            req.file.display(),
            broken.len(),
            broken.join("; ")
        )))
    }
}

pub fn run_optimize(a: args::OptimizeArgs) -> Result<(), Error> {
    let json = a.json;
    let req = requests::optimize_request(a);
    req.validate()?;
    // The first Ctrl-C stops the search, which reports its best design so far.
    let control = req.options.de.control.clone();
    crate::signals::stop_on_first_interrupt(control.clone());
    let bar = indicatif::ProgressBar::new(req.candidates() as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} candidates {msg} {eta}")
    {
        bar.set_style(style);
    }
    let shown = std::sync::atomic::AtomicU64::new(f64::NAN.to_bits());
    let outcome = app::optimize(&req, &|| {
        bar.inc(1);
        if let Some(b) = control.best_objective() {
            let was = shown.swap(b.to_bits(), std::sync::atomic::Ordering::Relaxed);
            if was != b.to_bits() {
                bar.set_message(format!("best {b:.1} ft"));
            }
        }
    });
    bar.finish_and_clear();
    let outcome = outcome?;
    if json {
        outln!("{}", to_json(&outcome.report));
    } else {
        render::optimize(&outcome.report);
        for w in &outcome.written {
            outln!("  {} written to {}", role_flag(w.role), w.path.display());
        }
    }
    Ok(())
}

/// `report`: both gliders' analyses into DIR/report.md, DIR/report.html and the figures.
pub fn run_report(baseline: PathBuf, design: PathBuf, folder: PathBuf) -> Result<(), Error> {
    let outcome = app::report(&app::ReportRequest {
        baseline,
        design,
        folder,
        ..Default::default()
    })?;
    let (report, written) = (&outcome.report, &outcome.written);
    for g in report.gliders() {
        for w in &g.glider.warnings {
            errln!("warning: {w}");
        }
    }
    for g in report.gliders() {
        match &g.flight {
            Ok(c) => outln!(
                "  {}: {} at {:.3} ft-lbf: range {:.2} ft in {:.2} s{}",
                g.role.label(),
                g.glider.name,
                c.energy.energy,
                c.summary.range_ft,
                c.summary.flight_time_s,
                if c.summary.stalled { " (stalled)" } else { "" }
            ),
            Err(e) => outln!(
                "  {}: {}: competition flight failed: {e}",
                g.role.label(),
                g.glider.name
            ),
        }
    }
    outln!(
        "report written to {} and {} with {} figures",
        written[0].display(),
        written[1].display(),
        written.len() - 2
    );
    Ok(())
}
