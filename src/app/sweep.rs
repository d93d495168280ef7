//! `sweep`: range against launch energy, for each file.

use std::path::PathBuf;

use crate::app::outputs::{check_outputs, Written};
use crate::error::{Error, OutputRole, Result};
use crate::sim::FlightOptions;
use crate::tools::{self, Sweep, SweepOptions};

/// Monte Carlo flights per energy of the gusty (percentile) criterion, by default.
pub const DEFAULT_ROBUST_RUNS: usize = 200;
/// Seed of the gusty criterion's gust fields, by default.
pub const DEFAULT_ROBUST_SEED: u64 = 1;

/// What `sweep` is asked to do; set `files`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepRequest {
    pub files: Vec<PathBuf>,
    /// Grid, tolerance, margin and the gusty criterion ([`SweepOptions::default`]).
    pub options: SweepOptions,
    /// A figure of range and flight time against energy (one file only).
    pub plot: Option<PathBuf>,
}

/// What `sweep` did: one result per file, in order, and the files written.
#[derive(Debug)]
pub struct SweepOutcome {
    pub warnings: Vec<String>,
    pub results: Vec<(PathBuf, Result<Sweep>)>,
    pub written: Vec<Written>,
}

impl SweepRequest {
    pub fn validate(&self) -> Result<()> {
        if self.files.is_empty() {
            return Err(Error::Invalid("sweep: no glider file given".into()));
        }
        if self.plot.is_some() && self.files.len() > 1 {
            return Err(Error::Output {
                role: OutputRole::Figure,
                source: Box::new(Error::Invalid(format!(
                    "draws one file's sweep, and {} files were given",
                    self.files.len()
                ))),
            });
        }
        crate::app::validate::sweep(&self.options)
    }
}

/// Sweep every file. A bad option fails the command; a file that fails is reported in its
/// result.
pub fn sweep(req: &SweepRequest) -> Result<SweepOutcome> {
    req.validate()?;
    if let Some(p) = &req.plot {
        check_outputs(&[req.files[0].as_path()], &[(OutputRole::Figure, p)], &[])?;
    }
    let gliders = crate::app::load_all(&req.files);
    let warnings = crate::app::warnings(&gliders);
    let mut results = Vec::new();
    for (f, g) in req.files.iter().zip(gliders) {
        let result = g.and_then(|g| tools::sweep_with(&g, &req.options, &FlightOptions::default()));
        if let Err(e @ Error::OutOfRange { .. }) = result {
            return Err(e);
        }
        results.push((f.clone(), result));
    }
    let mut written = Vec::new();
    if let (Some(p), Some((_, Ok(sw)))) = (&req.plot, results.first()) {
        crate::io::write_atomic(p, crate::io::sweep_plot_svg(sw)?.as_bytes())?;
        written.push(Written {
            role: OutputRole::Figure,
            path: p.clone(),
        });
    }
    Ok(SweepOutcome {
        warnings,
        results,
        written,
    })
}
