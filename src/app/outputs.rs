//! Output paths of a command: checked before any work against the inputs and each other,
//! tagged with their role; labels of the runs.

use std::path::{Path, PathBuf};

use crate::error::{Error, OutputRole, Result};

/// A file a command wrote, and what it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    pub role: OutputRole,
    pub path: PathBuf,
}

/// [`crate::io::check_outputs`] of a command's outputs, an error naming the output's role;
/// `owned` are the files glidersim names in an output folder ([`crate::io::check_owned`]).
pub fn check_outputs(
    inputs: &[&Path],
    outputs: &[(OutputRole, &Path)],
    owned: &[(OutputRole, &Path)],
) -> Result<()> {
    let paths: Vec<&Path> = outputs.iter().chain(owned).map(|(_, p)| *p).collect();
    let tag = |e: Error| {
        let Error::Write { file, .. } = &e else {
            return e;
        };
        // The output itself (the later of two spellings of one file: the duplicate is
        // reported for it), else the output in a folder that failed.
        let all = || outputs.iter().chain(owned);
        let role = all()
            .rfind(|(_, p)| *p == file.as_path())
            .or_else(|| all().find(|(_, p)| p.starts_with(file)));
        match role {
            Some((role, _)) => Error::Output {
                role: *role,
                source: Box::new(e),
            },
            None => e,
        }
    };
    crate::io::check_outputs(inputs, &paths).map_err(tag)?;
    let owned_paths: Vec<&Path> = owned.iter().map(|(_, p)| *p).collect();
    crate::io::check_owned(&owned_paths).map_err(tag)
}

/// The label of each input file in tables, legends and file names: its stem, or, where two
/// inputs share a stem (`a/good.json b/good.json`), its path without the extension.
pub fn run_labels(files: &[PathBuf]) -> Vec<String> {
    let stem = |f: &Path| {
        f.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| f.display().to_string())
    };
    files
        .iter()
        .map(|f| {
            let s = stem(f);
            let shared = files.iter().filter(|g| stem(g) == s).count() > 1;
            if shared {
                f.with_extension("").display().to_string()
            } else {
                s
            }
        })
        .collect()
}

/// A label as a file-name part: a stem as it is; a path's separators become `_`
/// (`a/good` -> `a_good`, `../b/good` -> `b_good`).
pub(crate) fn slug(label: &str) -> String {
    if !label.contains(['/', '\\']) {
        return label.to_string();
    }
    label
        .replace(['/', '\\'], "_")
        .trim_start_matches(['.', '_'])
        .to_string()
}
