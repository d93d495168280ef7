//! `design`: a glider from geometry and materials (optionally placed by the design steps),
//! its course JSON and the placed design file.

use std::path::PathBuf;

use crate::app::outputs::{check_outputs, Written};
use crate::design::{DesignReport, LiftingLineOptions, StepTargets, StepsReport};
use crate::error::{OutputRole, Result};

/// What `design` is asked to do; set `file`.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRequest {
    /// The design file.
    pub file: PathBuf,
    /// Lifting-line elements per semispan of the main wing (a horizontal tail gets 0.65 of it,
    /// a fin 1.4: `LiftingLineOptions::semispan_elements`).
    pub elements: usize,
    /// Place and trim the surfaces by the handout's design steps A4-A13 first.
    pub steps: Option<StepTargets>,
    /// Write the course JSON here.
    pub course_output: Option<PathBuf>,
    /// Write the placed design (of the steps) here.
    pub design_output: Option<PathBuf>,
    /// Write the design as a MachUpX 2.7 airplane and scene file (`airplane.json`,
    /// `scene.json`) into this folder.
    pub machupx_folder: Option<PathBuf>,
    /// Also derive the lateral terms' spread over the modelling choices measured
    /// ([`crate::design::spread::ModelSpread`]; six more derivations).
    pub spread: bool,
}

impl Default for DesignRequest {
    fn default() -> Self {
        DesignRequest {
            file: PathBuf::new(),
            elements: LiftingLineOptions::default().elements_per_semispan,
            steps: None,
            course_output: None,
            design_output: None,
            machupx_folder: None,
            spread: true,
        }
    }
}

/// What `design` did.
#[derive(Debug, Clone)]
pub struct DesignOutcome {
    /// The design steps, when asked for.
    pub steps: Option<StepsReport>,
    pub report: DesignReport,
    /// The spread of the derivatives over the modelling choices, when asked for.
    pub spread: Option<crate::design::spread::ModelSpread>,
    pub written: Vec<Written>,
}

impl DesignOutcome {
    /// The rules the design breaks (empty: it qualifies).
    pub fn broken_rules(&self) -> Vec<&str> {
        self.report
            .rules
            .iter()
            .filter(|r| !r.passed)
            .map(|r| r.rule.as_str())
            .collect()
    }
}

impl DesignRequest {
    pub fn validate(&self) -> Result<()> {
        crate::app::validate::design(self.elements, self.steps.as_ref())
    }
}

/// Derive the design; both outputs are checked against the input and each other before any
/// work and written together (all or none).
pub fn design(req: &DesignRequest) -> Result<DesignOutcome> {
    req.validate()?;
    let outputs: Vec<(OutputRole, &std::path::Path)> = [
        (OutputRole::CourseFile, req.course_output.as_deref()),
        (
            OutputRole::PlacedDesign,
            req.design_output.as_deref().filter(|_| req.steps.is_some()),
        ),
    ]
    .into_iter()
    .filter_map(|(r, p)| p.map(|p| (r, p)))
    .collect();
    let machupx: Vec<PathBuf> = req
        .machupx_folder
        .iter()
        .flat_map(|dir| [dir.join("airplane.json"), dir.join("scene.json")])
        .collect();
    let owned: Vec<(OutputRole, &std::path::Path)> = machupx
        .iter()
        .map(|p| (OutputRole::MachUpXFolder, p.as_path()))
        .collect();
    check_outputs(&[req.file.as_path()], &outputs, &owned)?;
    let mut d = crate::design::load_design_any(&req.file)?;
    let options = LiftingLineOptions {
        elements_per_semispan: req.elements,
        ..Default::default()
    };
    // Every surface's grid, and all of them together, within the solver's bound.
    crate::design::check_elements(&d.surfaces, &options)?;
    let steps = match &req.steps {
        Some(t) => {
            let r = crate::design::design_steps(&d, t, &options)?;
            d = r.design.clone();
            Some(r)
        }
        None => None,
    };
    let report = crate::design::derive_with(&d, options.clone())?;
    let spread = if req.spread {
        Some(crate::design::spread::ModelSpread::derive(&d, &options)?)
    } else {
        None
    };
    let mut batch = crate::io::OutputBatch::new();
    let mut written = Vec::new();
    if let [airplane, scene] = machupx.as_slice() {
        let a = crate::design::machupx_airplane(&d, req.elements)?;
        let s = crate::design::machupx_scene(&d, "airplane.json")?;
        for (p, v) in [(airplane, a), (scene, s)] {
            batch.write_bytes(p, pretty_json(&v).as_bytes())?;
            batch.own(p);
            written.push(Written {
                role: OutputRole::MachUpXFolder,
                path: p.clone(),
            });
        }
    }
    if let (Some(p), Some(r)) = (&req.design_output, &steps) {
        batch.write_bytes(
            p,
            pretty_json(&crate::design::design_json(&r.design)).as_bytes(),
        )?;
        written.push(Written {
            role: OutputRole::PlacedDesign,
            path: p.clone(),
        });
    }
    if let Some(p) = &req.course_output {
        batch.write_bytes(p, report.course.to_json_text().as_bytes())?;
        written.push(Written {
            role: OutputRole::CourseFile,
            path: p.clone(),
        });
    }
    batch.commit()?;
    Ok(DesignOutcome {
        steps,
        report,
        spread,
        written,
    })
}

/// Pretty JSON with a final newline, as every JSON file is written.
pub(crate) fn pretty_json(v: &serde_json::Value) -> String {
    format!(
        "{}\n",
        serde_json::to_string_pretty(v).expect("a JSON value serializes")
    )
}
