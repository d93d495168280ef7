//! Writing the report folder: every file or none, and only over files a report wrote.

use std::path::{Path, PathBuf};

use super::{render_report, REPORT_HTML, REPORT_MARKDOWN, REPORT_MARKER};
use crate::error::{Error, Result};
use crate::io::output::{check_outputs, create_dir, OutputBatch};
use crate::tools::Report;

/// How far into an existing file the marker is looked for [bytes].
const MARKER_WINDOW: usize = 4096;

/// Whether an existing file was written by a report: a regular file whose first bytes hold
/// [`REPORT_MARKER`]. A missing file counts as ours (nothing to lose).
fn ours(path: &Path) -> bool {
    use std::io::Read;
    match std::fs::symlink_metadata(path) {
        Err(_) => true,
        Ok(m) if !m.is_file() => false,
        Ok(_) => {
            let mut head = Vec::new();
            std::fs::File::open(path)
                .and_then(|f| f.take(MARKER_WINDOW as u64).read_to_end(&mut head))
                .is_ok()
                && String::from_utf8_lossy(&head).contains(REPORT_MARKER)
        }
    }
}

/// Check the report's files before writing: [`check_outputs`] (no device, folder, link,
/// input file or duplicate; the folder accepts files), and no existing file that a report
/// did not write.
pub fn check_report_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<()> {
    check_outputs(inputs, outputs)?;
    for p in outputs {
        if !ours(p) {
            return Err(Error::Write {
                file: p.to_path_buf(),
                reason: "exists and was not written by glidersim report; refusing to replace it (remove it or give another folder)".into(),
            });
        }
    }
    Ok(())
}

/// The Markdown and HTML paths of a report folder.
pub fn report_documents(dir: &Path) -> [PathBuf; 2] {
    [dir.join(REPORT_MARKDOWN), dir.join(REPORT_HTML)]
}

/// Render the report and write `dir/report.md`, `dir/report.html` and the figures, all or
/// none (the folder is created). Returns the files written, documents first.
pub fn write_report(r: &Report, dir: &Path, inputs: &[&Path]) -> Result<Vec<PathBuf>> {
    create_dir(dir)?;
    let rendered = render_report(r)?;
    let [md, html] = report_documents(dir);
    let mut files: Vec<(PathBuf, &[u8])> = vec![
        (md, rendered.markdown.as_bytes()),
        (html, rendered.html.as_bytes()),
    ];
    for (name, svg) in &rendered.figures {
        files.push((dir.join(name), svg.as_bytes()));
    }
    let paths: Vec<&Path> = files.iter().map(|(p, _)| p.as_path()).collect();
    check_report_outputs(inputs, &paths)?;
    let mut batch = OutputBatch::new();
    for (p, bytes) in &files {
        batch.write_bytes(p, bytes)?;
    }
    batch.commit()
}
