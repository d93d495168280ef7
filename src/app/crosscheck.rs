//! `crosscheck`: the linear modes against the nonlinear simulator, with response figures
//! and the perturbation flights' logs.

use std::path::{Path, PathBuf};

use crate::app::outputs::{check_outputs, Written};
use crate::error::{Error, OutputRole, Result};
use crate::io::LogRequest;
use crate::linear::{Crosscheck, CrosscheckOptions};

/// What `crosscheck` is asked to do; set `file`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CrosscheckRequest {
    pub file: PathBuf,
    /// Trim, amplitude, density model and stall ([`CrosscheckOptions::default`]).
    pub options: CrosscheckOptions,
    /// A folder for one response figure per mode.
    pub plot_dir: Option<PathBuf>,
    /// A folder for the perturbation flights' logs (`logs` on the CLI).
    pub log_folder: Option<PathBuf>,
}

/// What `crosscheck` did. `crosscheck.pass` says whether every comparison is within its
/// tolerance.
#[derive(Debug)]
pub struct CrosscheckOutcome {
    pub warnings: Vec<String>,
    pub crosscheck: Crosscheck,
    pub written: Vec<Written>,
}

/// A mode label as a file-name part: `Dutch roll (lateral)` -> `Dutch_roll_lateral`.
fn file_part(label: &str, sep: char) -> String {
    let double: String = [sep, sep].iter().collect();
    label
        .replace([' ', '(', ')'], &sep.to_string())
        .replace(&double, &sep.to_string())
        .trim_matches(sep)
        .to_string()
}

/// Run the cross-check and write its figures and logs in one batch.
pub fn crosscheck(req: &CrosscheckRequest) -> Result<CrosscheckOutcome> {
    crate::app::validate::crosscheck(req.options.amplitude)?;
    if let Some(dir) = &req.plot_dir {
        crate::io::create_dir(dir)?;
        crate::io::check_writable(&dir.join("probe.svg")).map_err(|e| Error::Output {
            role: OutputRole::FigureFolder,
            source: Box::new(e),
        })?;
    }
    let g = crate::design::load_any(&req.file)?;
    let (cc, flights) = crate::linear::crosscheck(&g, &req.options).map_err(|e| match e {
        Error::OutOfRange { .. } => e,
        e => Error::Invalid(format!("{}: {e}", req.file.display())),
    })?;
    let mut svgs = Vec::new();
    if let Some(dir) = &req.plot_dir {
        for (label, p) in &flights {
            let path = dir.join(format!("crosscheck_{}.svg", file_part(label, '_')));
            svgs.push((path, crate::io::response_plot_svg(label, p)?));
        }
    }
    let name = crate::app::run_labels(std::slice::from_ref(&req.file)).remove(0);
    let logs: Vec<(LogRequest, _)> = match &req.log_folder {
        Some(dir) => flights
            .iter()
            .map(|(label, p)| {
                let log_name = format!("{name}-crosscheck-{}", file_part(label, '-'));
                (
                    LogRequest::default_paths(dir, &log_name, crate::sim::DEFAULT_LOG_RATE),
                    p,
                )
            })
            .collect(),
        None => Vec::new(),
    };
    // Every plot and log, or none of them; all are names glidersim gives in its folders.
    let mut owned: Vec<(OutputRole, &Path)> = svgs
        .iter()
        .map(|(p, _)| (OutputRole::FigureFolder, p.as_path()))
        .collect();
    for (log, _) in &logs {
        owned.extend(log.paths().into_iter().map(|p| (OutputRole::LogFolder, p)));
    }
    check_outputs(&[req.file.as_path()], &[], &owned)?;
    let mut batch = crate::io::OutputBatch::new();
    for (path, svg) in &svgs {
        batch.write_bytes(path, svg.as_bytes())?;
        batch.own(path);
    }
    for (log, p) in &logs {
        log.check()?;
        let f = crate::linear::as_flight(p);
        let summary = f.summary(&g, None);
        crate::io::stage_flight_logs(&mut batch, log, &g, &f, &summary)?;
    }
    batch.commit()?;
    let written = owned
        .into_iter()
        .map(|(role, p)| Written {
            role,
            path: p.to_path_buf(),
        })
        .collect();
    Ok(CrosscheckOutcome {
        warnings: g.warnings.clone(),
        crosscheck: cc,
        written,
    })
}
