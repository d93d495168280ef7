//! The one place that decides what an input file is: a course file (derivatives), a design
//! file (geometry and materials) or a MachUpX airplane of the subset glidersim exports, and
//! reads it as such. Every command reads its gliders through here.

use std::path::Path;

use crate::design::course::to_glider;
use crate::design::file::{parse_design, Design};
use crate::design::machupx::design_from_machupx;
use crate::error::Result;
use crate::model::Glider;

/// The kinds of input file, told apart by their first JSON value's top-level keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// The course layout (anything that is neither of the others; its reader reports what
    /// is wrong with it).
    Course,
    /// A design file: a top-level `surfaces` list.
    Design,
    /// A MachUpX airplane: a top-level `wings` object.
    MachUpXAirplane,
}

/// What a file holds, read as its kind.
#[derive(Debug, Clone)]
pub enum Input {
    Course(Glider),
    /// A design file or a MachUpX airplane, as a design (not yet derived).
    Design(Design),
}

/// The kind of a file's text. Only the first JSON value decides, so that trailing data is
/// reported by the reader of its kind; text that is not JSON is a course file's problem.
pub fn file_kind(text: &str) -> FileKind {
    let first = serde_json::Deserializer::from_str(text.trim_start_matches('\u{feff}'))
        .into_iter::<serde_json::Value>()
        .next()
        .and_then(|v| v.ok());
    match first {
        Some(v) if v.get("surfaces").is_some_and(|s| s.is_array()) => FileKind::Design,
        Some(v) if v.get("wings").is_some_and(|w| w.is_object()) => FileKind::MachUpXAirplane,
        _ => FileKind::Course,
    }
}

/// Read a file's text as its kind; `file` names it in errors.
pub fn parse_input(text: &str, file: &Path) -> Result<Input> {
    Ok(match file_kind(text) {
        FileKind::Course => Input::Course(crate::model::parse(text, file)?),
        FileKind::Design => Input::Design(parse_design(text, file)?),
        FileKind::MachUpXAirplane => Input::Design(design_from_machupx(text, file)?),
    })
}

/// Read a glider from a course file, a design file or a MachUpX airplane (converted in
/// memory with the library's default lifting line).
pub fn load_any(path: &Path) -> Result<Glider> {
    match parse_input(&crate::model::read_input(path)?, path)? {
        Input::Course(g) => Ok(g),
        Input::Design(d) => to_glider(&d),
    }
}

/// Read a design file, or a MachUpX airplane file written by
/// [`crate::design::export_machupx`] (or of the same subset, with its `glidersim` block).
/// Anything else is read as a design file, whose reader says what is missing.
pub fn load_design_any(path: &Path) -> Result<Design> {
    let text = crate::model::read_input(path)?;
    match file_kind(&text) {
        FileKind::MachUpXAirplane => design_from_machupx(&text, path),
        _ => parse_design(&text, path),
    }
}
