//! `optimize`: the longest simulated competition flight of a design within the rules.

use std::path::{Path, PathBuf};

use crate::app::design::pretty_json;
use crate::app::outputs::{check_outputs, Written};
use crate::error::{OutputRole, Result};
use crate::tools::{self, DeOptions, OptimizeOptions, OptimizeReport};

/// What `optimize` is asked to do; set `file`. Its `Default` holds every default of the
/// search (the CLI's flags read them from here).
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeRequest {
    /// The design file: template and baseline of the search.
    pub file: PathBuf,
    /// Objective, stability constraints, search size and seed, lifting-line grid.
    pub options: OptimizeOptions,
    /// Worker threads; `None`: all cores.
    pub threads: Option<usize>,
    /// The optimum as a design file.
    pub design_output: Option<PathBuf>,
    /// The optimum's course JSON.
    pub course_output: Option<PathBuf>,
    /// The history (objective per generation) as CSV.
    pub history: Option<PathBuf>,
    /// The history as a figure.
    pub plot: Option<PathBuf>,
    /// The last population, best first (a population file).
    pub population_output: Option<PathBuf>,
    /// A population file of an earlier search of the same variables: its points start this
    /// one (before the template and its design-steps placement).
    pub resume: Option<PathBuf>,
}

/// Energy back-off of [`tools::Objective::Backoff`] by default [ft-lbf].
pub const DEFAULT_BACKOFF: f64 = 1.0;
/// Gust flights per candidate of [`tools::Objective::Gusts`] by default.
pub const DEFAULT_GUST_RUNS: usize = 16;
/// Percentile of [`tools::Objective::Gusts`] by default.
pub const DEFAULT_GUST_PERCENTILE: f64 = 10.0;

impl Default for OptimizeRequest {
    fn default() -> Self {
        OptimizeRequest {
            file: PathBuf::new(),
            options: OptimizeOptions::default(),
            threads: None,
            design_output: None,
            course_output: None,
            history: None,
            plot: None,
            population_output: None,
            resume: None,
        }
    }
}

impl OptimizeRequest {
    pub fn validate(&self) -> Result<()> {
        crate::app::validate::optimize(&self.options)?;
        crate::app::validate::threads(self.threads)
    }

    /// The output files and their roles.
    fn outputs(&self) -> Vec<(OutputRole, &Path)> {
        [
            (OutputRole::DesignFile, self.design_output.as_deref()),
            (OutputRole::CourseFile, self.course_output.as_deref()),
            (OutputRole::History, self.history.as_deref()),
            (OutputRole::Figure, self.plot.as_deref()),
            (OutputRole::Population, self.population_output.as_deref()),
        ]
        .into_iter()
        .filter_map(|(r, p)| p.map(|p| (r, p)))
        .collect()
    }

    /// Candidates of the whole search: population x (generations + 1).
    pub fn candidates(&self) -> usize {
        let de: &DeOptions = &self.options.de;
        de.budget()
    }
}

/// What `optimize` did.
#[derive(Debug, Clone)]
pub struct OptimizeOutcome {
    pub report: OptimizeReport,
    pub written: Vec<Written>,
}

/// Search; `progress` is called after each candidate. Every output is checked before the
/// search and written together after it (all or none).
pub fn optimize(req: &OptimizeRequest, progress: &(dyn Fn() + Sync)) -> Result<OptimizeOutcome> {
    req.validate()?;
    let outputs = req.outputs();
    let mut inputs = vec![req.file.as_path()];
    inputs.extend(req.resume.as_deref());
    check_outputs(&inputs, &outputs, &[])?;
    let d = crate::design::load_design(&req.file)?;
    let mut options = req.options.clone();
    if let Some(file) = &req.resume {
        let text = std::fs::read_to_string(file).map_err(|source| crate::error::Error::Io {
            file: file.clone(),
            source,
        })?;
        let variables = tools::GliderProblem::new(d.clone(), options.clone())?.variables();
        let mut points = tools::parse_population(&text, file, &variables)?;
        points.append(&mut options.de.initial);
        options.de.initial = points;
    }
    let pool = crate::app::thread_pool(req.threads)?;
    let r = pool.install(|| tools::optimize(&d, &options, progress))?;
    let mut batch = crate::io::OutputBatch::new();
    for (role, p) in &outputs {
        let bytes = match role {
            OutputRole::DesignFile => pretty_json(&r.design_json),
            OutputRole::CourseFile => pretty_json(&r.course_json),
            OutputRole::History => tools::history_csv(&r.history),
            OutputRole::Population => pretty_json(&r.population_json),
            _ => history_figure(&r)?,
        };
        batch.write_bytes(p, bytes.as_bytes())?;
    }
    batch.commit()?;
    let written = outputs
        .into_iter()
        .map(|(role, p)| Written {
            role,
            path: p.to_path_buf(),
        })
        .collect();
    Ok(OptimizeOutcome { report: r, written })
}

/// Best and median feasible objective against generation.
fn history_figure(r: &OptimizeReport) -> Result<String> {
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
    crate::io::history_plot_svg(
        &format!(
            "{}: objective per generation (seed {})",
            r.optimum.name, r.options.de.seed
        ),
        &series,
    )
}
