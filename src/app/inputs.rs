//! The input files of a command: read once by the one loader of both file kinds.

use std::path::PathBuf;

use crate::error::Result;
use crate::model::Glider;

/// Every file read (course or design file); gliders that share a name (`a/good.json
/// b/good.json`) are named by their paths, so tables and legends tell them apart.
pub fn load_all(files: &[PathBuf]) -> Vec<Result<Glider>> {
    let mut all: Vec<Result<Glider>> = files.iter().map(|f| crate::design::load_any(f)).collect();
    let names: Vec<Option<String>> = all
        .iter()
        .map(|g| g.as_ref().ok().map(|g| g.name.clone()))
        .collect();
    for (k, g) in all.iter_mut().enumerate() {
        if let Ok(g) = g {
            let shared = names
                .iter()
                .filter(|n| n.as_deref() == Some(g.name.as_str()))
                .count()
                > 1;
            if shared {
                g.name = files[k].with_extension("").display().to_string();
            }
        }
    }
    all
}

/// The warnings (unknown keys) of the gliders read, in file order.
pub fn warnings(gliders: &[Result<Glider>]) -> Vec<String> {
    gliders
        .iter()
        .flatten()
        .flat_map(|g| g.warnings.iter().cloned())
        .collect()
}
