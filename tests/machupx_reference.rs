//! glidersim's lifting line against MachUpX 2.7.2 (issue 22 item 4) and the MachUpX export /
//! import (item 6).
//!
//! The reference numbers in `tests/data/machupx/<case>/reference.json` were computed by
//! `tools/machupx/reference.py` (MachUpX 2.7.2, commit 21e75d8, its default model) from the
//! committed `airplane.json` / `scene.json`, which are glidersim's own export of `design.json`
//! (checked below, so that the references belong to exactly these geometries). No test needs
//! MachUpX.

mod common;

use std::path::Path;

use glidersim::aero::lifting_line::{FlightCondition, LiftingLine, LiftingLineOptions, Reference};
use glidersim::design::machupx::{design_airspeed, machupx_airplane, machupx_scene};
use glidersim::design::{design_from_machupx, load_design, mass_properties, Design};
use serde_json::{json, Value};

const CASES: [&str; 9] = [
    "baseline",
    "baseline-tail-lowered",
    "tapered-twisted",
    "swept",
    "cranked",
    "two-section-swept",
    "flat-tall-fin",
    "high-aspect",
    "optimized",
];

/// The committed cases and the eight held out when first checked.
fn all_cases() -> impl Iterator<Item = &'static str> {
    CASES.iter().chain(&common::HELD_OUT_CASES).copied()
}
/// Elements per semispan of the committed export (MachUpX's grid factor 1).
const EXPORT_ELEMENTS: usize = 20;
const ANGLE: f64 = 0.5 * std::f64::consts::PI / 180.0;
const RATE: f64 = 0.005;

fn case_dir(case: &str) -> std::path::PathBuf {
    common::repo().join("tests/data/machupx").join(case)
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// The derivative set of `tools/machupx/reference.py`, by glidersim's lifting line.
pub fn derivative_set(d: &Design, options: LiftingLineOptions) -> Vec<(&'static str, f64)> {
    let mass = mass_properties(d).unwrap();
    let reference = Reference::from_main_wing(&d.surfaces).unwrap();
    let v = design_airspeed(d).unwrap();
    let mut ll = LiftingLine::new(&d.surfaces, options).unwrap();
    let cg = mass.total.cg;
    let mut f = |a: f64, b: f64, r: [f64; 3]| {
        let cond = FlightCondition {
            airspeed: v,
            alpha: a,
            beta: b,
            rates: [
                r[0] * 2.0 * v / reference.span,
                r[1] * 2.0 * v / reference.chord,
                r[2] * 2.0 * v / reference.span,
            ],
            density: d.density,
            reference_point: [cg.x, cg.y, cg.z],
            reference,
            ground: None,
        };
        ll.solve(&cond).unwrap().coefficients
    };
    let base = f(0.0, 0.0, [0.0; 3]);
    let (ap, am) = (f(ANGLE, 0.0, [0.0; 3]), f(-ANGLE, 0.0, [0.0; 3]));
    let (bp, bm) = (f(0.0, ANGLE, [0.0; 3]), f(0.0, -ANGLE, [0.0; 3]));
    let (pp, pm) = (
        f(0.0, 0.0, [RATE, 0.0, 0.0]),
        f(0.0, 0.0, [-RATE, 0.0, 0.0]),
    );
    let (qp, qm) = (
        f(0.0, 0.0, [0.0, RATE, 0.0]),
        f(0.0, 0.0, [0.0, -RATE, 0.0]),
    );
    let (rp, rm) = (
        f(0.0, 0.0, [0.0, 0.0, RATE]),
        f(0.0, 0.0, [0.0, 0.0, -RATE]),
    );
    let polar: Vec<_> = [-5.0f64, 0.0, 5.0]
        .iter()
        .map(|x| f(x.to_radians(), 0.0, [0.0; 3]))
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = polar.iter().map(|c| (c.lift, c.drag)).unzip();
    let d01 = (y[1] - y[0]) / (x[1] - x[0]);
    let d12 = (y[2] - y[1]) / (x[2] - x[1]);
    let l2 = (d12 - d01) / (x[2] - x[0]);
    let l1 = d01 - l2 * (x[0] + x[1]);
    let l0 = y[0] - l1 * x[0] - l2 * x[0] * x[0];
    let c = |p: f64, m: f64, h: f64| (p - m) / (2.0 * h);
    let cm_alpha = c(ap.pitch, am.pitch, ANGLE);
    vec![
        ("CL0", base.lift),
        ("CD0", base.drag),
        ("Cm0", base.pitch),
        ("CL_alpha", c(ap.lift, am.lift, ANGLE)),
        ("Cm_alpha", cm_alpha),
        ("CS_beta", c(bp.side, bm.side, ANGLE)),
        ("Cl_beta", c(bp.roll, bm.roll, ANGLE)),
        ("Cn_beta", c(bp.yaw, bm.yaw, ANGLE)),
        ("CS_pbar", c(pp.side, pm.side, RATE)),
        ("Cl_pbar", c(pp.roll, pm.roll, RATE)),
        ("Cn_pbar", c(pp.yaw, pm.yaw, RATE)),
        ("CL_qbar", c(qp.lift, qm.lift, RATE)),
        ("Cm_qbar", c(qp.pitch, qm.pitch, RATE)),
        ("CS_rbar", c(rp.side, rm.side, RATE)),
        ("Cl_rbar", c(rp.roll, rm.roll, RATE)),
        ("Cn_rbar", c(rp.yaw, rm.yaw, RATE)),
        ("CD_L0", l0),
        ("CD_L", l1),
        ("CD_L2", l2),
        ("trim_alpha_deg", (-base.pitch / cm_alpha).to_degrees()),
    ]
}

/// Writes the committed exports (run by hand after changing a case's design.json:
/// `cargo test --release --test machupx_reference -- --ignored write_machupx_exports`).
#[test]
#[ignore]
fn write_machupx_exports() {
    for case in all_cases() {
        let d = load_design(&case_dir(case).join("design.json")).unwrap();
        glidersim::design::export_machupx(&d, &case_dir(case), EXPORT_ELEMENTS).unwrap();
    }
}

fn assert_json_close(a: &Value, b: &Value, at: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                "{at}: {x} vs {y}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (k, (p, q)) in x.iter().zip(y).enumerate() {
                assert_json_close(p, q, &format!("{at}[{k}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (k, p) in x {
                assert_json_close(p, &y[k], &format!("{at}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// The references were computed for exactly the geometry, CG and design point of today's
/// export of each case's design.
#[test]
fn committed_exports_are_current() {
    for case in all_cases() {
        let dir = case_dir(case);
        let d = load_design(&dir.join("design.json")).unwrap();
        let plane = machupx_airplane(&d, EXPORT_ELEMENTS).unwrap();
        let scene = machupx_scene(&d, "airplane.json").unwrap();
        assert_json_close(&plane, &read_json(&dir.join("airplane.json")), case);
        assert_json_close(&scene, &read_json(&dir.join("scene.json")), case);
    }
}

/// Export, read back: the same surfaces (to rounding of the deg/rad conversions), mass
/// properties and derivatives.
#[test]
fn machupx_round_trip() {
    for case in ["baseline", "two-section-swept", "optimized"] {
        let d = load_design(&case_dir(case).join("design.json")).unwrap();
        let dir = common::temp_dir(&format!("machupx-{case}"));
        let files = glidersim::design::export_machupx(&d, &dir, EXPORT_ELEMENTS).unwrap();
        let text = std::fs::read_to_string(&files.airplane).unwrap();
        let back = design_from_machupx(&text, &files.airplane).unwrap();
        assert_eq!(back.surfaces.len(), d.surfaces.len());
        for (s, t) in d.surfaces.iter().zip(&back.surfaces) {
            assert_eq!(
                (s.name.as_str(), s.side, s.is_main),
                (t.name.as_str(), t.side, t.is_main)
            );
            assert!((s.mounting_angle - t.mounting_angle).abs() < 1e-14);
            assert_eq!(s.root_quarter_chord, t.root_quarter_chord);
            for (a, b) in s.sections.iter().zip(&t.sections) {
                let pairs = [
                    (a.span, b.span),
                    (a.root_chord, b.root_chord),
                    (a.tip_chord, b.tip_chord),
                    (a.sweep, b.sweep),
                    (a.dihedral, b.dihedral),
                    (a.root_twist, b.root_twist),
                    (a.tip_twist, b.tip_twist),
                ];
                for (x, y) in pairs {
                    assert!((x - y).abs() < 1e-14, "{case}: {x} vs {y}");
                }
                assert_eq!(a.airfoil, b.airfoil);
            }
        }
        let (m0, m1) = (
            mass_properties(&d).unwrap(),
            mass_properties(&back).unwrap(),
        );
        assert!((m0.total.mass - m1.total.mass).abs() < 1e-15);
        assert!((m0.total.cg - m1.total.cg).norm() < 1e-14);
        let a = derivative_set(&d, LiftingLineOptions::default());
        let b = derivative_set(&back, LiftingLineOptions::default());
        for ((k, x), (_, y)) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(1e-3),
                "{case} {k}: {x} vs {y}"
            );
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// Prints the derivative set of each case (env `CASES`, comma-separated; default all) at 1, 2,
/// 4 and 8 times the default elements (env `CORE` sets `core_fraction`): the grid study of
/// the README.
#[test]
#[ignore]
fn print_grid_study() {
    let list = std::env::var("CASES").unwrap_or_else(|_| all_cases().collect::<Vec<_>>().join(","));
    let core: f64 = std::env::var("CORE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    for case in list.split(',') {
        let d = load_design(&case_dir(case).join("design.json")).unwrap();
        for f in [1, 2, 4, 8] {
            let o = LiftingLineOptions {
                elements_per_semispan: f * EXPORT_ELEMENTS,
                core_fraction: core,
                ..Default::default()
            };
            let set = derivative_set(&d, o);
            let row: Vec<String> = set.iter().map(|(k, v)| format!("{k} {v:.5}")).collect();
            println!("{case} x{f}: {}", row.join(", "));
        }
    }
}

/// Terms outside the tolerance today (README, MachUpX table), each one MachUpX has not
/// converged: its model run in glidersim reproduces its three grids and moves by 2% at the
/// next (the two-section wing, whose tail sits in the wing's wake plane; the high-aspect wing's
/// CS_pbar, a fin root in the tail's root legs). The baseline's CS_beta and the two-section
/// wing's CD_L2 were outside at the former default of 20 per semispan.
const KNOWN_DISAGREEMENTS: [&str; 4] = [
    "two-section-swept Cm_alpha",
    "two-section-swept Cn_rbar",
    "two-section-swept trim_alpha_deg",
    "high-aspect CS_pbar",
];

/// Terms of the polar: compared with an absolute floor of 1e-4 instead of 0.002.
const DRAG_TERMS: [&str; 4] = ["CD0", "CD_L0", "CD_L", "CD_L2"];

/// Every term of `case` (in the folder `dir`) where MachUpX is grid-converged (its 2x -> 4x
/// change below 0.5% of the value, floor as in [`agrees_with_machupx`]), printed as a README
/// table row: returns (terms compared, the terms outside the tolerance), or None without a
/// reference.
fn compare_case(dir: &Path, case: &str) -> Option<(usize, Vec<String>)> {
    let path = dir.join(case).join("reference.json");
    if !path.exists() {
        return None;
    }
    let r = read_json(&path);
    let grids = r["grids"].as_array().unwrap();
    let (fine, prev) = (
        &grids[grids.len() - 1]["values"],
        &grids[grids.len() - 2]["values"],
    );
    let d = load_design(&dir.join(case).join("design.json")).unwrap();
    let (mut compared, mut failures) = (0, Vec::new());
    for (k, ours) in derivative_set(&d, LiftingLineOptions::default()) {
        let (m, p) = match (fine[k].as_f64(), prev[k].as_f64()) {
            (Some(m), Some(p)) => (m, p),
            _ => {
                println!("| {case} | {k} | {ours:.5} | MachUpX failed | |");
                continue;
            }
        };
        let floor = if DRAG_TERMS.contains(&k) { 1e-4 } else { 0.002 };
        let (tol, conv) = if k == "trim_alpha_deg" {
            (0.05, 0.025)
        } else {
            (0.01 * m.abs().max(floor), 0.005 * m.abs().max(floor))
        };
        let diff = ours - m;
        if (m - p).abs() > conv {
            println!("| {case} | {k} | {ours:.5} | {m:.5} (x2: {p:.5}) | MachUpX not converged |");
            continue;
        }
        println!(
            "| {case} | {k} | {ours:.5} | {m:.5} | {:+.2}% |",
            100.0 * diff / m.abs().max(floor)
        );
        if diff.abs() > tol {
            failures.push(format!("{case} {k}"));
        }
        compared += 1;
    }
    Some((compared, failures))
}

/// Agreement with MachUpX 2.7.2 at its finest grid (4 x 20 elements per semispan), on every
/// term where MachUpX is grid-converged (its 2x -> 4x change below 0.5% of the value, floor as
/// below): within 1% (absolute floor 0.002; 1e-4 for the polar terms), trim alpha within
/// 0.05 deg. glidersim runs at its default grid and model (the 0.08-chord core between surfaces
/// included: on the diagnostic, where MachUpX converges to four digits, every term is within
/// 0.32% of it). Prints the README table.
#[test]
fn agrees_with_machupx() {
    let dir = common::repo().join("tests/data/machupx");
    let (mut compared, mut cases, mut failures) = (0, 0, Vec::new());
    for case in all_cases() {
        if let Some((n, f)) = compare_case(&dir, case) {
            cases += 1;
            compared += n;
            failures.extend(f);
        }
    }
    println!("{compared} terms compared on {cases} cases; outside the tolerance: {failures:?}");
    let known: Vec<String> = KNOWN_DISAGREEMENTS.iter().map(|s| s.to_string()).collect();
    assert_eq!(failures, known, "disagreements changed");
    assert!(
        cases >= 4 && compared >= 60,
        "{cases} cases, {compared} terms"
    );
}

/// The comparison of [`agrees_with_machupx`] on other geometries (a held-out check): every
/// case folder in `MACHUPX_DIR` (each with `design.json` and the `reference.json` of
/// `tools/machupx/reference.py`), or those `CASES` names. Prints the table and the terms
/// outside the tolerance; fails if any.
#[test]
#[ignore]
fn print_machupx_comparison() {
    let dir = std::path::PathBuf::from(std::env::var("MACHUPX_DIR").expect("MACHUPX_DIR"));
    let mut names: Vec<String> = match std::env::var("CASES") {
        Ok(list) => list.split(',').map(str::to_string).collect(),
        Err(_) => std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.path().join("reference.json").exists())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect(),
    };
    names.sort();
    let (mut compared, mut failures) = (0, Vec::new());
    for case in &names {
        if let Some((n, f)) = compare_case(&dir, case) {
            compared += n;
            failures.extend(f);
        }
    }
    println!(
        "{compared} terms compared on {} cases; outside the tolerance: {failures:?}",
        names.len()
    );
    assert!(failures.is_empty(), "{failures:?}");
}

/// Reading the airplane `v` (as the file `path`) fails on the field `field` with `text` in its
/// reason (`what` names the case).
fn assert_field_error(v: &Value, path: &Path, what: &str, field: &str, text: &str) {
    match design_from_machupx(&v.to_string(), path) {
        Err(glidersim::Error::Field {
            path: p, reason, ..
        }) => {
            assert_eq!(p, field, "{what}: {reason}");
            assert!(reason.contains(text), "{what}: `{reason}` lacks `{text}`");
        }
        other => panic!("{what}: expected a field error, got {other:?}"),
    }
}

/// A MachUpX airplane that asks for what glidersim's surfaces or lifting line cannot be is
/// refused, naming the field and the value, instead of being read as another glider: other
/// units, offsets at a tip joint, a `y_offset`, model settings of the grid off MachUpX's
/// defaults, keys that move the lifting line, IDs MachUpX itself refuses. Each mutation of the
/// committed two-section export: (what, JSON pointer to change, new value or None to remove,
/// the field path the error must name, text it must contain).
#[test]
fn machupx_reader_refuses_what_it_cannot_represent() {
    let path = case_dir("two-section-swept").join("airplane.json");
    let base = read_json(&path);
    let cases: [(&str, &str, Option<Value>, &str, &str); 14] = [
        ("SI units", "/units", Some(json!("SI")), "units", "\"SI\""),
        (
            "an offset at a tip joint",
            "/wings/main wing section 2/connect_to/dx",
            Some(json!(0.5)),
            "wings.main wing section 2.connect_to.dx",
            "0.5",
        ),
        (
            "a y_offset",
            "/wings/main wing/connect_to/y_offset",
            Some(json!(0.3)),
            "wings.main wing.connect_to.y_offset",
            "0.3",
        ),
        (
            "another joint length",
            "/wings/main wing/grid/joint_length",
            Some(json!(0.4)),
            "wings.main wing.grid.joint_length",
            "0.15",
        ),
        (
            "no Reid corrections",
            "/wings/main wing/grid/reid_corrections",
            Some(json!(false)),
            "wings.main wing.grid.reid_corrections",
            "false",
        ),
        (
            "a lifting-line offset",
            "/wings/main wing/ll_offset",
            Some(json!(0.2)),
            "wings.main wing.ll_offset",
            "not read",
        ),
        (
            "quarter-chord points",
            "/wings/main wing/quarter_chord_locs",
            Some(json!([[0.0, 4.0, 0.0]])),
            "wings.main wing.quarter_chord_locs",
            "not read",
        ),
        (
            "ID 0",
            "/wings/main wing/ID",
            Some(json!(0)),
            "wings.main wing.ID",
            "0: must be a positive integer",
        ),
        (
            "a repeated ID",
            "/wings/main wing/ID",
            Some(json!(3)),
            "wings.main wing.ID",
            "horizontal tail",
        ),
        (
            "an airfoil distribution",
            "/wings/main wing/airfoil",
            Some(json!([[0.0, "NACA_2412"], [1.0, "NACA_0012"]])),
            "wings.main wing.airfoil",
            "one airfoil",
        ),
        (
            "no airfoil",
            "/wings/main wing/airfoil",
            None,
            "wings.main wing.airfoil",
            "required",
        ),
        (
            "a continuation on another side",
            "/wings/main wing section 2/side",
            Some(json!("right")),
            "wings.main wing section 2.side",
            "the side of the segment it continues",
        ),
        (
            "a chord distribution",
            "/wings/main wing/chord",
            Some(json!([[0.0, 0.8], [0.5, 0.7], [1.0, 0.5]])),
            "wings.main wing.chord",
            "[[0, root], [1, tip]]",
        ),
        (
            "a root connected at a root",
            "/wings/main wing section 2/connect_to/location",
            Some(json!("root")),
            "wings.main wing section 2.connect_to.location",
            "tip",
        ),
    ];
    for (what, pointer, value, field, text) in cases {
        let mut v = base.clone();
        let (parent, key) = pointer.rsplit_once('/').unwrap();
        let obj = v.pointer_mut(parent).unwrap().as_object_mut().unwrap();
        match value {
            Some(x) => obj.insert(key.to_string(), x),
            None => obj.remove(key),
        };
        assert_field_error(&v, &path, what, field, text);
    }
    // More segments than any design holds: refused before the pairing, whatever they are.
    let mut v = base.clone();
    let seg = v["wings"]["main wing section 2"].clone();
    for k in 0..300 {
        v["wings"][format!("extra {k}")] = seg.clone();
    }
    assert_field_error(&v, &path, "300 extra segments", "wings", "304 segments");
    // Two segments at the same tip would branch the surface.
    let mut v = base.clone();
    let mut branch = v["wings"]["main wing section 2"].clone();
    branch["ID"] = json!(9);
    v["wings"]["branch"] = branch;
    assert_field_error(
        &v,
        &path,
        "a branch",
        "wings.branch.connect_to.ID",
        "already continues it",
    );
    // What MachUpX defaults or ignores reads as before: no `side` (MachUpX's "both" on the
    // wing and tail), English units named, an undeflected control surface.
    let mut v = base.clone();
    for name in ["main wing", "main wing section 2", "horizontal tail"] {
        v["wings"][name].as_object_mut().unwrap().remove("side");
    }
    v["units"] = json!("English");
    v["wings"]["main wing"]["control_surface"] = json!({ "root_span": 0.5 });
    let a = design_from_machupx(&base.to_string(), &path).unwrap();
    let b = design_from_machupx(&v.to_string(), &path).unwrap();
    assert_eq!(format!("{:?}", a.surfaces), format!("{:?}", b.surfaces));
}
