//! `report`: the course report of a baseline and a new glider, in one folder.

use std::path::{Path, PathBuf};

use crate::error::{Error, OutputRole, Result};
use crate::tools::{Report, ReportOptions};

/// What `report` is asked to do.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReportRequest {
    /// The baseline: a course or design file.
    pub baseline: PathBuf,
    /// The new glider: a course or design file.
    pub design: PathBuf,
    /// The report's folder (created; files of an earlier report are replaced, nothing else).
    pub folder: PathBuf,
    pub options: ReportOptions,
}

/// What `report` did: the data behind it, and report.md, report.html and the figures.
#[derive(Debug)]
pub struct ReportOutcome {
    pub report: Report,
    pub written: Vec<PathBuf>,
}

/// Gather both gliders' analyses and write the report in one batch.
pub fn report(req: &ReportRequest) -> Result<ReportOutcome> {
    let inputs = [req.baseline.as_path(), req.design.as_path()];
    let tag = |e: Error| match e {
        Error::Write { .. } => Error::Output {
            role: OutputRole::ReportFolder,
            source: Box::new(e),
        },
        e => e,
    };
    // The documents are checked before any work; the figures with them when written.
    let documents = crate::io::report_documents(&req.folder);
    let paths: Vec<&Path> = documents.iter().map(|p| p.as_path()).collect();
    crate::io::check_report_outputs(&inputs, &paths).map_err(tag)?;
    let report = crate::tools::build_report(&req.baseline, &req.design, &req.options)?;
    let written = crate::io::write_report(&report, &req.folder, &inputs).map_err(tag)?;
    Ok(ReportOutcome { report, written })
}
