//! `montecarlo`: competition flights through each file's seeded gust model.

use std::path::PathBuf;

use crate::app::outputs::{check_outputs, Written};
use crate::error::{Error, OutputRole, Result};
use crate::sim::{FlightOptions, Method};
use crate::tools::{self, MonteCarlo};

/// What `montecarlo` is asked to do; set `files`.
#[derive(Debug, Clone, PartialEq)]
pub struct MontecarloRequest {
    pub files: Vec<PathBuf>,
    /// Flights per file.
    pub runs: usize,
    /// Seed of the gust fields (same seed, same numbers, on any thread count).
    pub seed: u64,
    /// Launch energy [ft-lbf]; `None`: each file's, else 20.
    pub energy: Option<f64>,
    /// Worker threads; `None`: all cores.
    pub threads: Option<usize>,
    /// Relative and absolute tolerance of the Dop853 integrator.
    pub rtol: f64,
    /// Bank angle past which a flight counts as spiralled [deg].
    pub bank_limit_deg: f64,
    /// A histogram of the ranges (one file only).
    pub histogram: Option<PathBuf>,
    /// Stops the run when set (from another thread): no flight starts after it, and the
    /// command ends with [`Error::Cancelled`].
    pub control: tools::Control,
}

impl Default for MontecarloRequest {
    fn default() -> Self {
        MontecarloRequest {
            files: Vec::new(),
            runs: 1000,
            seed: 1,
            energy: None,
            threads: None,
            rtol: tools::MONTECARLO_TOLERANCE,
            bank_limit_deg: tools::SPIRAL_BANK_LIMIT_DEG,
            histogram: None,
            control: tools::Control::default(),
        }
    }
}

/// What `montecarlo` did: one result per file, in order, and the files written.
#[derive(Debug)]
pub struct MontecarloOutcome {
    /// Warnings of the files read (unknown keys).
    pub warnings: Vec<String>,
    pub results: Vec<(PathBuf, Result<MonteCarlo>)>,
    pub written: Vec<Written>,
}

impl MontecarloRequest {
    pub fn validate(&self) -> Result<()> {
        if self.files.is_empty() {
            return Err(Error::Invalid("montecarlo: no glider file given".into()));
        }
        crate::app::validate::montecarlo(self.runs, self.energy, self.rtol, self.bank_limit_deg)?;
        crate::app::validate::threads(self.threads)?;
        if self.histogram.is_some() && self.files.len() > 1 {
            return Err(Error::Output {
                role: OutputRole::Figure,
                source: Box::new(Error::Invalid(format!(
                    "draws one file's histogram, and {} files were given",
                    self.files.len()
                ))),
            });
        }
        Ok(())
    }
}

/// Fly every file's Monte Carlo; `progress(file index)` is called after each flight. A bad
/// option fails the command; a file that fails is reported in its result.
pub fn montecarlo(
    req: &MontecarloRequest,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<MontecarloOutcome> {
    req.validate()?;
    if let Some(p) = &req.histogram {
        check_outputs(&[req.files[0].as_path()], &[(OutputRole::Figure, p)], &[])?;
    }
    let gliders = crate::app::load_all(&req.files);
    let warnings = crate::app::warnings(&gliders);
    let pool = crate::app::thread_pool(req.threads)?;
    let opts = FlightOptions {
        method: Method::Dop853 {
            rtol: req.rtol,
            atol: req.rtol,
        },
        ..Default::default()
    };
    let mut results = Vec::new();
    for (k, (f, g)) in req.files.iter().zip(gliders).enumerate() {
        let tick = || progress(k);
        let result = g.and_then(|g| {
            let e = crate::sim::resolve_energy(req.energy, &g)?;
            pool.install(|| {
                tools::montecarlo_until(
                    &g,
                    e.energy,
                    req.runs,
                    req.seed,
                    req.bank_limit_deg,
                    &opts,
                    &req.control,
                    &tick,
                )
            })
        });
        if let Err(e @ (Error::OutOfRange { .. } | Error::Cancelled { .. })) = result {
            return Err(e);
        }
        results.push((f.clone(), result));
    }
    let mut written = Vec::new();
    if let (Some(p), Some((_, Ok(mc)))) = (&req.histogram, results.first()) {
        let ranges: Vec<f64> = mc.runs.iter().map(|r| r.range_ft).collect();
        let svg = crate::io::histogram_svg(
            &format!(
                "{}: range through gusts ({} flights, seed {})",
                mc.name, req.runs, req.seed
            ),
            "range [ft]",
            &ranges,
            40,
        )?;
        crate::io::write_atomic(p, svg.as_bytes())?;
        written.push(Written {
            role: OutputRole::Figure,
            path: p.clone(),
        });
    }
    Ok(MontecarloOutcome {
        warnings,
        results,
        written,
    })
}
