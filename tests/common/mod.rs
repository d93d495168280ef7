//! Helpers shared by the integration tests: the course baseline and variants of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glidersim::model::Glider;
use serde_json::Value;

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The NASA NESC check-case data vendored under `tests/data/nesc` (see its README).
pub fn nesc_dir() -> PathBuf {
    repo().join("tests/data/nesc")
}

/// A fresh, empty scratch folder `glidersim-TAG-PID-N` in the system's temporary folder: N
/// counts the calls, so two tests of one binary that pick the same tag never share a folder.
pub fn temp_dir(tag: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let d = std::env::temp_dir().join(format!("glidersim-{tag}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run the glidersim binary, require success, and parse its standard output as JSON.
pub fn run_json(args: &[&str]) -> Value {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

pub fn baseline_value() -> Value {
    let text = std::fs::read_to_string(repo().join("scenarios/baseline.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

pub fn glider(v: &Value) -> Glider {
    glidersim::model::parse(&v.to_string(), Path::new("test.json")).unwrap()
}

/// Set every aerodynamic coefficient of every block to zero.
pub fn zero_all_coefficients(v: &mut Value) {
    for block in ["CL", "CS", "CD", "Cl", "Cm", "Cn"] {
        if let Some(obj) = v["aerodynamics"][block].as_object_mut() {
            for (_, c) in obj.iter_mut() {
                *c = Value::from(0.0);
            }
        }
    }
}

/// Stall, ground effect off and constant density: the clean model of the analytic checks.
pub fn clean_model(v: &mut Value) {
    v["aerodynamics"]["stall"]["use_stall_model"] = Value::Bool(false);
    v["aerodynamics"]["ground_effect"]["use_ground_effect"] = Value::Bool(false);
    v["simulation"]["constant_density"] = Value::Bool(true);
}

/// Parse a CSV with a header row into (header, rows).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|x| x.trim().parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

pub fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// The eight MachUpX cases held out when first checked (made after the lifting line's model
/// was chosen, by someone who had not seen the tuning; `tools/machupx/cases.py`), committed
/// since: `tests/data/machupx/<case>/`.
pub const HELD_OUT_CASES: [&str; 8] = [
    "dihedral1-tail-up",
    "cranked-dihedral",
    "high-aspect-swept-lite",
    "forward-swept-inner",
    "tail-dihedral-aft-fin",
    "cranked-dihedral-tail-up",
    "forward-swept-inner-tail-up",
    "high-aspect-swept-lite-tail-up",
];
