//! What the bindings need around the library's command layer (`glidersim::app`): the Python
//! spelling of its choices (strings for enums), the input file of a glider argument, and the
//! course report's result as JSON. The work of every command is `app::<command>`; nothing of
//! it is repeated here.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use glidersim::design::{self, Design};
use glidersim::sim::DensityChoice;
use glidersim::{Glider, Result};
use pyo3::prelude::*;
use serde_json::Value;

use crate::errors::param_error;

/// A course or design file's text as a glider, keeping the design (`design::load_any` reads
/// a path and drops it; a dict has no path). The design is converted with the library's
/// defaults, as `fly design.json`.
pub fn load(text: &str, path: &Path) -> Result<(Glider, Option<Design>)> {
    match design::parse_input(text, path)? {
        design::Input::Design(d) => Ok((design::to_glider(&d)?, Some(d))),
        design::Input::Course(g) => Ok((g, None)),
    }
}

/// The input file of a glider argument for a request of the command layer (which reads
/// files): the file it was loaded from while it is unchanged (same size and modification
/// time), else the document written to a temporary file (a dict, a derived course file, an
/// optimum, or a file changed since), named by the glider's label so that a name taken from
/// the file stem stays the same. The temporary folder is removed when this is dropped.
pub struct InputFile {
    pub path: PathBuf,
    temp_dir: Option<PathBuf>,
    /// The glider's own file label (`<dict>`, `<design of ...>`), when `path` is a copy.
    label: Option<PathBuf>,
}

impl Drop for InputFile {
    fn drop(&mut self) {
        if let Some(dir) = &self.temp_dir {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

impl InputFile {
    pub fn of(g: &crate::Glider) -> PyResult<InputFile> {
        let file = &g.glider.file;
        let unchanged = g.stamp.is_some() && g.stamp == stamp(file);
        if unchanged {
            return Ok(InputFile {
                path: file.clone(),
                temp_dir: None,
                label: None,
            });
        }
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir().join(format!(
            "glidersim-py-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        let stem = file
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "glider".into())
            .replace(['/', '\\'], "_");
        let path = dir.join(format!("{stem}.json"));
        let text = serde_json::to_string_pretty(&g.source).expect("JSON serializes");
        std::fs::create_dir_all(&dir)
            .and_then(|_| std::fs::write(&path, text))
            .map_err(|e| {
                pyo3::exceptions::PyOSError::new_err(format!(
                    "cannot write the temporary input file {}: {e}",
                    path.display()
                ))
            })?;
        Ok(InputFile {
            path,
            temp_dir: Some(dir),
            label: Some(file.clone()),
        })
    }

    /// The glider's label where an error names the temporary copy.
    pub fn relabel_err(&self, e: glidersim::Error) -> glidersim::Error {
        use glidersim::Error as E;
        let Some(label) = &self.label else { return e };
        let fix = |f: PathBuf| if f == self.path { label.clone() } else { f };
        match e {
            E::Io { file, source } => E::Io {
                file: fix(file),
                source,
            },
            E::Field { file, path, reason } => E::Field {
                file: fix(file),
                path,
                reason,
            },
            E::Flight {
                file,
                flight,
                source,
            } => E::Flight {
                file: fix(file),
                flight,
                source: Box::new(self.relabel_err(*source)),
            },
            E::Invalid(text) => E::Invalid(text.replace(
                &self.path.display().to_string(),
                &label.display().to_string(),
            )),
            e => e,
        }
    }

    /// The glider's label where a result names the temporary copy (a `file` field).
    pub fn relabel(&self, v: &mut Value) {
        let Some(label) = &self.label else { return };
        let temp = self.path.display().to_string();
        match v {
            Value::String(s) if *s == temp => *s = label.display().to_string(),
            Value::Array(items) => items.iter_mut().for_each(|x| self.relabel(x)),
            Value::Object(map) => map.values_mut().for_each(|x| self.relabel(x)),
            _ => {}
        }
    }
}

/// A file's size and modification time.
pub type Stamp = (u64, std::time::SystemTime);

pub fn stamp(path: &Path) -> Option<Stamp> {
    let m = std::fs::metadata(path).ok()?;
    Some((m.len(), m.modified().ok()?))
}

/// `atmosphere` with `density`: a given density is a constant-density model.
pub fn density_choice(
    py: Python<'_>,
    atmosphere: Option<&str>,
    density: Option<f64>,
) -> PyResult<DensityChoice> {
    match (atmosphere, density) {
        (Some("standard"), Some(rho)) => Err(param_error(
            py,
            "density",
            "density [slug/ft^3]",
            &rho.to_string(),
            "gives a constant density; it cannot go with atmosphere=\"standard\"",
        )),
        (Some("constant") | None, Some(rho)) => Ok(DensityChoice::Given(rho)),
        (Some("standard"), None) => Ok(DensityChoice::Standard),
        (Some("constant"), None) => Ok(DensityChoice::Constant),
        (None, None) => Ok(DensityChoice::FromFile),
        (Some(other), _) => Err(param_error(
            py,
            "atmosphere",
            "density model",
            other,
            "must be \"standard\" or \"constant\"",
        )),
    }
}

/// A keyword's string among its choices, or a ParameterError listing them.
pub fn choice<T: Copy>(
    py: Python<'_>,
    keyword: &str,
    quantity: &str,
    value: &str,
    choices: &[(&str, T)],
) -> PyResult<T> {
    match choices.iter().find(|(name, _)| *name == value) {
        Some((_, v)) => Ok(*v),
        None => {
            let names: Vec<String> = choices.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            Err(param_error(
                py,
                keyword,
                quantity,
                value,
                &format!("must be one of {}", names.join(", ")),
            ))
        }
    }
}

/// `margin`: a number of ft-lbf, or a string "N%" (percent of the cliff energy) or "N".
pub fn margin(py: Python<'_>, m: &Bound<'_, PyAny>) -> PyResult<glidersim::tools::Margin> {
    use glidersim::tools::Margin;
    if let Ok(x) = m.extract::<f64>() {
        return Ok(Margin::FtLbf(x));
    }
    let text: String = m.extract()?;
    let t = text.trim();
    let (num, percent) = match t.strip_suffix('%') {
        Some(n) => (n.trim(), true),
        None => (t, false),
    };
    let v: f64 = num.parse().map_err(|_| {
        param_error(
            py,
            "margin",
            "energy margin below the cliff",
            &text,
            "is not a number of ft-lbf or a percentage such as \"5%\"",
        )
    })?;
    Ok(if percent {
        Margin::Percent(v)
    } else {
        Margin::FtLbf(v)
    })
}

/// A file argument of `report`: a path, or a Glider read from a file (the report names its
/// gliders' files).
pub fn file_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    if let Ok(g) = obj.cast::<crate::Glider>() {
        let file = g.get().glider.file.clone();
        if file.as_os_str() == "<dict>" || !file.is_file() {
            return Err(param_error(
                py,
                "baseline/design",
                "",
                &file.display().to_string(),
                "the report reads its gliders from files: pass a path, or a Glider loaded from a file",
            ));
        }
        return Ok(file);
    }
    obj.extract::<PathBuf>()
}

/// The result of `app::report` as a JSON object: the folder, the files written and each
/// glider's competition flight.
pub fn report_json(outcome: &glidersim::app::ReportOutcome, dir: &Path) -> Value {
    let gliders: Vec<Value> = outcome
        .report
        .gliders()
        .iter()
        .map(|g| {
            let mut o = serde_json::json!({
                "role": g.role.label(),
                "name": g.glider.name,
                "file": g.file.display().to_string(),
            });
            match &g.flight {
                Ok(c) => {
                    o["energy_ft_lbf"] = c.energy.energy.into();
                    o["range_ft"] = c.summary.range_ft.into();
                    o["flight_time_s"] = c.summary.flight_time_s.into();
                    o["stalled"] = c.summary.stalled.into();
                }
                Err(e) => o["error"] = e.clone().into(),
            }
            o
        })
        .collect();
    serde_json::json!({
        "output": dir.display().to_string(),
        "files": outcome.written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "gliders": gliders,
    })
}
