//! `score`: a field of gliders flown under the competition rules and ranked by range.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::sim::FlightOptions;
use crate::tools::{self, Entry};

/// What `score` is asked to do: glider files, or folders of `*.json` files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScoreRequest {
    pub paths: Vec<PathBuf>,
}

/// Fly and rank the field. Entries that share a name are named by their files, so the
/// table tells them apart.
pub fn score(req: &ScoreRequest) -> Result<Vec<Entry>> {
    let files = tools::collect_files(&req.paths)?;
    if files.is_empty() {
        return Err(Error::Invalid("score: no glider files found".into()));
    }
    let mut entries = tools::score(&files, &FlightOptions::default());
    let names: Vec<String> = entries.iter().map(|e| e.name.clone()).collect();
    for e in &mut entries {
        if names.iter().filter(|n| **n == e.name).count() > 1 {
            e.name = Path::new(&e.file).with_extension("").display().to_string();
        }
    }
    Ok(entries)
}
