//! Stricter input: exactly one top-level object, a byte-order mark skipped, range checks on the
//! stall blend and the ground altitude, and warnings (never errors, never a changed result) for
//! unknown keys in the known blocks.

mod common;

use std::path::Path;
use std::process::Command;

use serde_json::{json, Value};

struct Run {
    ok: bool,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(args)
        .output()
        .unwrap();
    Run {
        ok: out.status.success(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn baseline_text() -> String {
    std::fs::read_to_string(common::repo().join("scenarios/baseline.json")).unwrap()
}

fn edited(edit: impl Fn(&mut Value)) -> String {
    let mut v = common::baseline_value();
    edit(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

/// Fly a file and return its scored range [ft].
fn range(path: &Path) -> f64 {
    let r = run(&["fly", path.to_str().unwrap(), "--json"]);
    assert!(r.ok, "{}: {}", path.display(), r.stderr);
    let j: Value = serde_json::from_str(&r.stdout).unwrap();
    j["range_ft"].as_f64().unwrap()
}

#[test]
fn malformed_files_are_refused_naming_file_field_and_reason() {
    let dir = common::temp_dir("refused");
    let base = baseline_text();
    let trimmed = base.trim_end();
    let cases: Vec<(&str, String, &str, &[&str])> = vec![
        // (case, file text, field path, words of the reason)
        (
            "two concatenated files",
            format!("{base}{base}"),
            ".",
            &["trailing characters", "exactly one object"],
        ),
        (
            "garbage after the object",
            format!("{trimmed}garbage"),
            ".",
            &["trailing characters", "exactly one object"],
        ),
        (
            "top-level array",
            format!("[{base}]"),
            ".",
            &["one JSON object", "an array"],
        ),
        ("top-level number", "42".into(), ".", &["a number"]),
        (
            "top-level string",
            "\"baseline\"".into(),
            ".",
            &["a string"],
        ),
        (
            "alpha blend 1e6 deg",
            edited(|v| v["aerodynamics"]["stall"]["alpha_blend[deg]"] = json!(1e6)),
            "aerodynamics.stall.alpha_blend[deg]",
            &["(0, 90] deg"],
        ),
        (
            "alpha blend 1e-300 deg",
            edited(|v| v["aerodynamics"]["stall"]["alpha_blend[deg]"] = json!(1e-300)),
            "aerodynamics.stall.alpha_blend[deg]",
            &["(0, 90] deg"],
        ),
        (
            "alpha blend 0 deg",
            edited(|v| v["aerodynamics"]["stall"]["alpha_blend[deg]"] = json!(0.0)),
            "aerodynamics.stall.alpha_blend[deg]",
            &["(0, 90] deg"],
        ),
        (
            "alpha blend 90.001 deg",
            edited(|v| v["aerodynamics"]["stall"]["alpha_blend[deg]"] = json!(90.001)),
            "aerodynamics.stall.alpha_blend[deg]",
            &["(0, 90] deg"],
        ),
        (
            "alpha blend given with the stall model off",
            edited(|v| {
                v["aerodynamics"]["stall"]["use_stall_model"] = json!(false);
                v["aerodynamics"]["stall"]["alpha_blend[deg]"] = json!(-3.0);
            }),
            "aerodynamics.stall.alpha_blend[deg]",
            &["(0, 90] deg"],
        ),
        (
            "blending factor zero",
            edited(|v| v["aerodynamics"]["stall"]["blending_factor"] = json!(0.0)),
            "aerodynamics.stall.blending_factor",
            &["positive"],
        ),
        (
            "blending factor overflows",
            base.replacen("\"blending_factor\": 40", "\"blending_factor\": 1e400", 1),
            "aerodynamics.stall.blending_factor",
            &["number out of range"],
        ),
        (
            "ground at 1e6 ft",
            edited(|v| v["simulation"]["ground_altitude[ft]"] = json!(1e6)),
            "simulation.ground_altitude[ft]",
            &["[-16404.2, 281152.2] ft", "1976 standard atmosphere"],
        ),
        (
            "ground below the atmosphere's tables",
            edited(|v| v["simulation"]["ground_altitude[ft]"] = json!(-20000.0)),
            "simulation.ground_altitude[ft]",
            &["[-16404.2, 281152.2] ft", "1976 standard atmosphere"],
        ),
        (
            "initial altitude at 1e6 ft",
            edited(|v| v["initial"]["altitude[ft]"] = json!(1e6)),
            "initial.altitude[ft]",
            &["1976 standard atmosphere"],
        ),
    ];
    for (name, text, field, reasons) in &cases {
        let path = dir.join(format!("{}.json", name.replace(' ', "_")));
        std::fs::write(&path, text).unwrap();
        let r = run(&["fly", path.to_str().unwrap()]);
        assert!(!r.ok, "{name}: should fail");
        let err = &r.stderr;
        assert!(
            err.contains(path.to_str().unwrap()),
            "{name}: `{err}` lacks the file"
        );
        let named = format!("field `{field}`");
        assert!(err.contains(&named), "{name}: `{err}` lacks {named}");
        for reason in *reasons {
            assert!(err.contains(reason), "{name}: `{err}` lacks `{reason}`");
        }
        // The library gives the same path as data.
        match glidersim::model::parse(text, &path) {
            Err(glidersim::Error::Field { path: p, .. }) => assert_eq!(&p, field, "{name}"),
            other => panic!("{name}: expected a field error, got {other:?}"),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_bounds_themselves_are_accepted() {
    let file = Path::new("bounds.json");
    for (what, edit) in [
        ("alpha blend 90 deg", json!({"stall": 90.0})),
        ("alpha blend 1e-3 deg", json!({"stall": 1e-3})),
        ("ground at the top bound", json!({"ground": 281_152.0})),
        ("ground at the bottom bound", json!({"ground": -16_404.0})),
        (
            "ground below sea level (Death Valley)",
            json!({"ground": -282.0}),
        ),
    ] {
        let text = edited(|v| {
            if let Some(ab) = edit.get("stall") {
                v["aerodynamics"]["stall"]["alpha_blend[deg]"] = ab.clone();
            }
            if let Some(h) = edit.get("ground") {
                v["simulation"]["ground_altitude[ft]"] = h.clone();
            }
        });
        let g = glidersim::model::parse(&text, file).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(g.warnings.is_empty(), "{what}: {:?}", g.warnings);
    }
}

/// At the highest ground accepted, the standard atmosphere is still defined over the whole
/// flight, and so thin that the glider flies as a projectile: from h = 50 ft at the launch
/// speed V = sqrt(2 E g / W), range = V sqrt(2 h / g). The aerodynamic forces there are at
/// most q S / W = 0.5 rho V^2 S / W = 4.8e-5 of the weight per unit coefficient (rho =
/// 1.35e-8 slug/ft^3 at 86 km, 1976 table), so with |CL|, |CD| < 2 the range agrees to 1e-4.
/// At 1e6 ft the density was NaN and the flight failed with "step size underflow".
#[test]
fn a_flight_from_the_highest_ground_accepted_is_a_projectile() {
    let dir = common::temp_dir("ceiling");
    let path = dir.join("ceiling.json");
    std::fs::write(
        &path,
        edited(|v| v["simulation"]["ground_altitude[ft]"] = json!(281_152.0)),
    )
    .unwrap();
    let weight = common::baseline_value()["aircraft"]["weight[lbf]"]
        .as_f64()
        .unwrap();
    let (e, g, h) = (20.0, 32.174, 50.0);
    let v = (2.0 * e * g / weight).sqrt();
    let expected = v * (2.0 * h / g).sqrt();
    let got = range(&path);
    assert!(
        ((got - expected) / expected).abs() < 1e-4,
        "range {got} ft, projectile {expected} ft"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The same bytes with and without a UTF-8 byte-order mark fly the same range.
#[test]
fn a_byte_order_mark_is_skipped() {
    let dir = common::temp_dir("bom");
    let plain = dir.join("plain.json");
    let bom = dir.join("bom.json");
    let text = baseline_text();
    std::fs::write(&plain, &text).unwrap();
    let mut bytes = vec![0xEF, 0xBB, 0xBF];
    bytes.extend_from_slice(text.as_bytes());
    std::fs::write(&bom, &bytes).unwrap();
    assert_eq!(&std::fs::read(&bom).unwrap()[3..], text.as_bytes());
    let r = run(&["fly", bom.to_str().unwrap()]);
    assert!(r.ok && !r.stderr.contains("warning"), "{}", r.stderr);
    assert_eq!(range(&bom), range(&plain));
    // A design file too (its own reader), through the library's loader.
    let design =
        std::fs::read_to_string(common::repo().join("scenarios/baseline-design.json")).unwrap();
    let design_bom = dir.join("design-bom.json");
    let mut bytes = vec![0xEF, 0xBB, 0xBF];
    bytes.extend_from_slice(design.as_bytes());
    std::fs::write(&design_bom, &bytes).unwrap();
    let a = glidersim::design::load_any(&design_bom).unwrap();
    let b = glidersim::design::load_any(&common::repo().join("scenarios/baseline-design.json"))
        .unwrap();
    assert_eq!(a.aero.lift.alpha, b.aero.lift.alpha);
    std::fs::remove_dir_all(&dir).ok();
}

/// A misspelt key warns with the full path and the key meant; the result is that of the file
/// without the key (it is ignored, never guessed), and the exit is success.
#[test]
fn unknown_keys_in_known_blocks_warn_with_the_closest_key() {
    let dir = common::temp_dir("warn");
    let rename = |block: &'static [&'static str], from: &'static str, to: &'static str| {
        move |v: &mut Value| {
            let mut node = &mut *v;
            for b in block {
                node = &mut node[*b];
            }
            let obj = node.as_object_mut().unwrap();
            let x = obj.remove(from).unwrap_or_else(|| panic!("no {from}"));
            obj.insert(to.to_string(), x);
        }
    };
    type Edit = Box<dyn Fn(&mut Value)>;
    let cases: Vec<(&str, Edit, &str, &str)> = vec![
        // (case, edit, key path reported, key suggested)
        (
            "q_bar",
            Box::new(rename(&["aerodynamics", "CL"], "qbar", "q_bar")),
            "aerodynamics.CL.q_bar",
            "did you mean `qbar`?",
        ),
        (
            "ground altitude without units",
            Box::new(rename(
                &["simulation"],
                "ground_altitude[ft]",
                "ground_altitude",
            )),
            "simulation.ground_altitude",
            "did you mean `ground_altitude[ft]`?",
        ),
        (
            "wrong units spelling",
            Box::new(rename(&["aircraft"], "Ixz[slug-ft^2]", "Ixz[slug*ft^2]")),
            "aircraft.Ixz[slug*ft^2]",
            "did you mean `Ixz[slug-ft^2]`?",
        ),
        (
            "case of a drag key",
            Box::new(rename(&["aerodynamics", "CD"], "Lqbar", "lqbar")),
            "aerodynamics.CD.lqbar",
            "did you mean `Lqbar`?",
        ),
        (
            "initial state",
            Box::new(rename(&["initial", "state"], "alpha[deg]", "alpah[deg]")),
            "initial.state.alpah[deg]",
            "did you mean `alpha[deg]`?",
        ),
        (
            "initial",
            Box::new(rename(&["initial"], "heading[deg]", "heading")),
            "initial.heading",
            "did you mean `heading[deg]`?",
        ),
        (
            "analysis",
            Box::new(rename(
                &["analysis"],
                "density[slugs/ft^3]",
                "density[slug/ft^3]",
            )),
            "analysis.density[slug/ft^3]",
            "did you mean `density[slugs/ft^3]`?",
        ),
        (
            "aerodynamics",
            Box::new(rename(
                &["aerodynamics"],
                "gust_magnitude[ft/s]",
                "gust[ft/s]",
            )),
            "aerodynamics.gust[ft/s]",
            "`gust_magnitude[ft/s]`",
        ),
        (
            "stall",
            Box::new(rename(
                &["aerodynamics", "stall"],
                "use_stall_model",
                "use_stall",
            )),
            "aerodynamics.stall.use_stall",
            "did you mean `use_stall_model`?",
        ),
        (
            "ground effect",
            Box::new(rename(
                &["aerodynamics", "ground_effect"],
                "taper_ratio",
                "taper_ration",
            )),
            "aerodynamics.ground_effect.taper_ration",
            "did you mean `taper_ratio`?",
        ),
        (
            "CS",
            Box::new(rename(&["aerodynamics", "CS"], "rbar", "r_bar")),
            "aerodynamics.CS.r_bar",
            "did you mean `rbar`?",
        ),
        (
            "Cl",
            Box::new(rename(&["aerodynamics", "Cl"], "Lrbar", "L_rbar")),
            "aerodynamics.Cl.L_rbar",
            "did you mean `Lrbar`?",
        ),
        (
            "Cm",
            Box::new(rename(&["aerodynamics", "Cm"], "alpha_hat", "alphahat")),
            "aerodynamics.Cm.alphahat",
            "did you mean `alpha_hat`?",
        ),
        (
            "Cn",
            Box::new(rename(&["aerodynamics", "Cn"], "pbar", "pbar ")),
            "aerodynamics.Cn.pbar ",
            "did you mean `pbar`?",
        ),
        (
            "misspelt simulation block",
            Box::new(rename(&[], "simulation", "simulaton")),
            "simulaton",
            "did you mean `simulation`?",
        ),
    ];
    let base_range = range(&common::repo().join("scenarios/baseline.json"));
    let mut changed = 0;
    for (name, edit, key, hint) in &cases {
        let path = dir.join(format!("{}.json", name.replace(' ', "_")));
        std::fs::write(&path, edited(edit)).unwrap();
        let r = run(&["fly", path.to_str().unwrap(), "--json"]);
        assert!(r.ok, "{name}: {}", r.stderr);
        let warnings: Vec<&str> = r
            .stderr
            .lines()
            .filter(|l| l.starts_with("warning:"))
            .collect();
        assert_eq!(warnings.len(), 1, "{name}: {}", r.stderr);
        let w = warnings[0];
        assert!(
            w.contains(path.to_str().unwrap()),
            "{name}: `{w}` lacks the file"
        );
        assert!(
            w.contains(&format!("`{key}`")),
            "{name}: `{w}` lacks `{key}`"
        );
        assert!(w.contains(hint), "{name}: `{w}` lacks `{hint}`");
        // Second method: the key deleted instead of misspelt flies the same range.
        let got: f64 = serde_json::from_str::<Value>(&r.stdout).unwrap()["range_ft"]
            .as_f64()
            .unwrap();
        let without = dir.join(format!("{}-without.json", name.replace(' ', "_")));
        let mut v: Value = serde_json::from_str(&edited(edit)).unwrap();
        let mut node = &mut v;
        let parts: Vec<&str> = key.split('.').collect();
        let (last, blocks) = parts.split_last().unwrap();
        for b in blocks {
            node = &mut node[*b];
        }
        node.as_object_mut().unwrap().remove(*last).unwrap();
        std::fs::write(&without, serde_json::to_string(&v).unwrap()).unwrap();
        assert_eq!(
            got,
            range(&without),
            "{name}: the warning changed the result"
        );
        if got != base_range {
            changed += 1;
        }
        // The library carries the same warning as data.
        let g = glidersim::design::load_any(&path).unwrap();
        assert_eq!(g.warnings.len(), 1, "{name}");
        assert!(w.ends_with(&g.warnings[0]), "{name}");
    }
    println!("{changed} of {} misspellings change the range", cases.len());
    // The misspellings matter: most of them change the range (why they warn).
    assert!(
        changed >= 5,
        "only {changed} misspellings changed the range"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The shipped files and what the course files carry that glidersim does not use are silent:
/// MachUp's `tag`, other top-level blocks, control derivatives, control deflections.
#[test]
fn known_but_unused_keys_do_not_warn() {
    for entry in std::fs::read_dir(common::repo().join("scenarios")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let g = glidersim::design::load_any(&path).unwrap();
            assert!(
                g.warnings.is_empty(),
                "{}: {:?}",
                path.display(),
                g.warnings
            );
        }
    }
    let text = edited(|v| {
        v["notes"] = json!({"author": "me", "revision": 3});
        v["tag"] = json!({"generated_by": "MachUp 6"});
        v["aerodynamics"]["CY"] = v["aerodynamics"]["CS"].take();
        v["aerodynamics"].as_object_mut().unwrap().remove("CS");
    });
    let v: Value = serde_json::from_str(&text).unwrap();
    for (block, key) in [
        ("CL", "de"),
        ("CD", "Lde"),
        ("CD", "de2"),
        ("Cl", "da"),
        ("Cn", "Lda"),
        ("CY", "dr"),
    ] {
        assert!(v["aerodynamics"][block].get(key).is_some(), "{block}.{key}");
    }
    for key in ["aileron[deg]", "elevator[deg]", "rudder[deg]", "throttle"] {
        assert!(v["initial"]["state"].get(key).is_some(), "{key}");
    }
    let g = glidersim::model::parse(&text, Path::new("quiet.json")).unwrap();
    assert!(g.warnings.is_empty(), "{:?}", g.warnings);
}
