//! `polar`: the steady-flight table, drag polar and speeds of each file, and their figures.

use std::path::{Path, PathBuf};

use crate::app::outputs::{check_outputs, Written};
use crate::error::{Error, OutputRole, Result};
use crate::tools::{self, PolarReport};

/// What `polar` is asked to do; set `files`.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarRequest {
    pub files: Vec<PathBuf>,
    /// Angle-of-attack grid: first, last, step [deg].
    pub alpha_deg: (f64, f64, f64),
    /// Density [slug/ft^3]; `None`: the file's analysis density, else the standard atmosphere
    /// at the launch altitude.
    pub density: Option<f64>,
    /// Include the stall blend.
    pub stall: bool,
    /// Aircraft CLmax for the stall speed; `None`: CL at the stall model's blend angle.
    pub cl_max: Option<f64>,
    /// CL range of the drag-polar fit; `None`: the attached-flow points.
    pub fit_cl: Option<(f64, f64)>,
    /// Also fly each file's competition flight, beside the steady-glide distance.
    pub flight: bool,
    /// A folder for one figure per quantity.
    pub plot_dir: Option<PathBuf>,
}

impl Default for PolarRequest {
    fn default() -> Self {
        PolarRequest {
            files: Vec::new(),
            alpha_deg: (-10.0, 10.0, 1.0),
            density: None,
            stall: true,
            cl_max: None,
            fit_cl: None,
            flight: true,
            plot_dir: None,
        }
    }
}

/// One file's polar and, when asked, its competition range [ft].
#[derive(Debug)]
pub struct PolarResult {
    pub report: PolarReport,
    pub range_ft: Option<Result<f64>>,
}

/// What `polar` did.
#[derive(Debug)]
pub struct PolarOutcome {
    pub warnings: Vec<String>,
    pub results: Vec<(PathBuf, Result<PolarResult>)>,
    pub written: Vec<Written>,
    /// Why the aerodynamic-center figure was left out, when it was.
    pub aero_center_skipped: Option<Error>,
}

impl PolarOutcome {
    /// The polars that succeeded, in file order.
    pub fn reports(&self) -> Vec<&PolarReport> {
        self.results
            .iter()
            .filter_map(|(_, r)| r.as_ref().ok().map(|r| &r.report))
            .collect()
    }
}

/// The figure files of a plot folder: one per quantity, then the aerodynamic centers.
fn figure_paths(dir: &Path) -> Vec<PathBuf> {
    crate::io::polar_quantities()
        .iter()
        .map(|q| dir.join(format!("polar_{}.svg", q.key)))
        .chain([dir.join("polar_aero_center.svg")])
        .collect()
}

/// Compute every file's polar; the figures of those that succeeded go into the folder in
/// one batch.
pub fn polar(req: &PolarRequest) -> Result<PolarOutcome> {
    crate::app::validate::polar(req.alpha_deg, req.density, req.cl_max, req.fit_cl)?;
    let figures = req
        .plot_dir
        .as_deref()
        .map(figure_paths)
        .unwrap_or_default();
    let inputs: Vec<&Path> = req.files.iter().map(|f| f.as_path()).collect();
    let owned: Vec<(OutputRole, &Path)> = figures
        .iter()
        .map(|p| (OutputRole::FigureFolder, p.as_path()))
        .collect();
    if !owned.is_empty() {
        check_outputs(&inputs, &[], &owned)?;
    }
    let gliders = crate::app::load_all(&req.files);
    let warnings = crate::app::warnings(&gliders);
    let mut results = Vec::new();
    for (f, g) in req.files.iter().zip(gliders) {
        let result = g.and_then(|g| {
            let density = crate::linear::analysis_density(&g, req.density)?;
            let opts = tools::PolarOptions {
                alpha_deg: req.alpha_deg,
                density: density.density,
                stall: req.stall,
                cl_max: req.cl_max,
                fit_cl: req.fit_cl,
            };
            let report = tools::polar(&g, &opts)?;
            let range_ft = req.flight.then(|| tools::simulated_range(&g));
            Ok(PolarResult { report, range_ft })
        });
        // A bad option fails every file alike: say it once.
        if let Err(e @ Error::OutOfRange { .. }) = result {
            return Err(e);
        }
        results.push((f.clone(), result));
    }
    let mut outcome = PolarOutcome {
        warnings,
        results,
        written: Vec::new(),
        aero_center_skipped: None,
    };
    if let Some(dir) = &req.plot_dir {
        write_figures(&mut outcome, dir)?;
    }
    Ok(outcome)
}

fn write_figures(outcome: &mut PolarOutcome, dir: &Path) -> Result<()> {
    let reports: Vec<PolarReport> = outcome.reports().into_iter().cloned().collect();
    let mut batch = crate::io::OutputBatch::new();
    let mut staged = Vec::new();
    // The paths checked before the work: one per quantity, then the aerodynamic centers.
    let mut paths = figure_paths(dir).into_iter();
    for (q, p) in crate::io::polar_quantities().iter().zip(paths.by_ref()) {
        batch.write_bytes(&p, crate::io::polar_plot_svg(&reports, q)?.as_bytes())?;
        staged.push(p);
    }
    // The locus of aerodynamic centers (handout A21), where the table defines one.
    match (crate::io::aero_center_plot_svg(&reports), paths.next()) {
        (Ok(svg), Some(p)) => {
            batch.write_bytes(&p, svg.as_bytes())?;
            staged.push(p);
        }
        (Err(e), _) => outcome.aero_center_skipped = Some(e),
        (Ok(_), None) => unreachable!("figure_paths ends with the aerodynamic centers"),
    }
    for p in &staged {
        batch.own(p);
    }
    batch.commit()?;
    outcome.written = staged
        .into_iter()
        .map(|path| Written {
            role: OutputRole::FigureFolder,
            path,
        })
        .collect();
    Ok(())
}
