//! `modes`: the linear modes of each file.

use std::path::PathBuf;

use crate::app::outputs::{check_outputs, Written};
use crate::error::{Error, OutputRole, Result};
use crate::linear::{ModalAnalysis, ModesOptions};

/// What `modes` is asked to do; set `files`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModesRequest {
    pub files: Vec<PathBuf>,
    /// Gravity, density override and the Cm0 convention ([`ModesOptions::default`]).
    pub options: ModesOptions,
    /// The eigenvalue figure of every file.
    pub plot: Option<PathBuf>,
}

/// What `modes` did: one analysis per file, in order.
#[derive(Debug)]
pub struct ModesOutcome {
    pub warnings: Vec<String>,
    pub results: Vec<(PathBuf, Result<ModalAnalysis>)>,
    pub written: Vec<Written>,
}

impl ModesRequest {
    pub fn validate(&self) -> Result<()> {
        if self.files.is_empty() {
            return Err(Error::Invalid("modes: no glider file given".into()));
        }
        crate::app::validate::modes(self.options.gravity, self.options.density)
    }
}

/// Analyse every file; the figure holds the files that succeeded.
pub fn modes(req: &ModesRequest) -> Result<ModesOutcome> {
    req.validate()?;
    let inputs: Vec<&std::path::Path> = req.files.iter().map(|f| f.as_path()).collect();
    if let Some(p) = &req.plot {
        check_outputs(&inputs, &[(OutputRole::Figure, p)], &[])?;
    }
    let gliders = crate::app::load_all(&req.files);
    let warnings = crate::app::warnings(&gliders);
    let results: Vec<(PathBuf, Result<ModalAnalysis>)> = req
        .files
        .iter()
        .zip(gliders)
        .map(|(f, g)| {
            (
                f.clone(),
                g.and_then(|g| crate::linear::analyze(&g, &req.options)),
            )
        })
        .collect();
    let mut written = Vec::new();
    if let Some(p) = &req.plot {
        let ok: Vec<ModalAnalysis> = results
            .iter()
            .filter_map(|(_, r)| r.as_ref().ok().cloned())
            .collect();
        let svg = crate::io::eigenvalue_plot_svg(&ok)?;
        crate::io::write_atomic(p, svg.as_bytes())?;
        written.push(Written {
            role: OutputRole::Figure,
            path: p.clone(),
        });
    }
    Ok(ModesOutcome {
        warnings,
        results,
        written,
    })
}
