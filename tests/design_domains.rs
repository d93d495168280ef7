//! Every number of a design file has a domain, checked on reading before any solver runs:
//! a value outside it is refused with the file, the field's JSON path, the value and the
//! allowed range. The lifting line's element counts are bounded the same way, the foam rule
//! does not fail by rounding, and overlapping surfaces are refused with both names.

mod common;

use std::path::Path;

use glidersim::design::{
    check_elements, derive, design_steps, load_design, parse_design, LiftingLineOptions,
    StepTargets,
};
use glidersim::{Error, Parameter};
use serde_json::{json, Value};

fn baseline_design() -> Value {
    let text =
        std::fs::read_to_string(common::repo().join("scenarios/baseline-design.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn read(v: &Value) -> glidersim::Result<glidersim::design::Design> {
    parse_design(&v.to_string(), Path::new("hostile.json"))
}

fn edited(edit: impl Fn(&mut Value)) -> Value {
    let mut v = baseline_design();
    edit(&mut v);
    v
}

#[test]
fn numbers_outside_their_domain_are_refused_by_field_value_and_range() {
    type Edit = Box<dyn Fn(&mut Value)>;
    let sec = |i: usize, key: &'static str, x: Value| -> Edit {
        Box::new(move |v: &mut Value| v["surfaces"][i]["sections"][0][key] = x.clone())
    };
    let top =
        |key: &'static str, x: Value| -> Edit { Box::new(move |v: &mut Value| v[key] = x.clone()) };
    let cases: Vec<(Edit, &str, &str)> = vec![
        (
            sec(1, "root_chord[ft]", json!(1e30)),
            "surfaces[1].sections[0].root_chord[ft]",
            "1e30 ft",
        ),
        (
            sec(0, "span[ft]", json!(1e6)),
            "surfaces[0].sections[0].span[ft]",
            "1e6 ft",
        ),
        (
            sec(1, "span[ft]", json!(0.0)),
            "surfaces[1].sections[0].span[ft]",
            "0 ft",
        ),
        (
            sec(0, "tip_chord[ft]", json!(-0.5)),
            "surfaces[0].sections[0].tip_chord[ft]",
            "-0.5 ft",
        ),
        (
            sec(0, "dihedral[deg]", json!(180.0)),
            "surfaces[0].sections[0].dihedral[deg]",
            "180 deg",
        ),
        (
            sec(2, "dihedral[deg]", json!(-90.5)),
            "surfaces[2].sections[0].dihedral[deg]",
            "-90.5 deg",
        ),
        (
            sec(0, "tip_twist[deg]", json!(90.0)),
            "surfaces[0].sections[0].tip_twist[deg]",
            "90 deg",
        ),
        (
            sec(1, "root_twist[deg]", json!(-31.0)),
            "surfaces[1].sections[0].root_twist[deg]",
            "-31 deg",
        ),
        (
            sec(0, "sweep[deg]", json!(85.0)),
            "surfaces[0].sections[0].sweep[deg]",
            "85 deg",
        ),
        (
            Box::new(|v: &mut Value| v["surfaces"][1]["mounting_angle[deg]"] = json!(45.0)),
            "surfaces[1].mounting_angle[deg]",
            "45 deg",
        ),
        (
            Box::new(|v: &mut Value| {
                v["surfaces"][2]["root_quarter_chord[ft]"] = json!([-1e30, 0, 0])
            }),
            "surfaces[2].root_quarter_chord[ft][0]",
            "-1e30 ft",
        ),
        (
            Box::new(|v: &mut Value| v["tube"]["length[ft]"] = json!(1e30)),
            "tube.length[ft]",
            "1e30 ft",
        ),
        (
            Box::new(|v: &mut Value| v["tube"]["aft_end_x[ft]"] = json!(-1e30)),
            "tube.aft_end_x[ft]",
            "-1e30 ft",
        ),
        (
            Box::new(|v: &mut Value| v["ballast"]["thickness[ft]"] = json!(1e30)),
            "ballast.thickness[ft]",
            "1e30 ft",
        ),
        (
            Box::new(|v: &mut Value| v["ballast"]["outer_diameter[ft]"] = json!(100.0)),
            "ballast.outer_diameter[ft]",
            "100 ft",
        ),
        (
            Box::new(|v: &mut Value| v["ballast"]["aft_face_x[ft]"] = json!(1e30)),
            "ballast.aft_face_x[ft]",
            "1e30 ft",
        ),
        (
            top("ground_altitude[ft]", json!(1e300)),
            "ground_altitude[ft]",
            "1e300 ft",
        ),
        (
            top("ground_altitude[ft]", json!(-20000.0)),
            "ground_altitude[ft]",
            "-20000 ft",
        ),
        (
            top("density[slugs/ft^3]", json!(1e-300)),
            "density[slugs/ft^3]",
            "1e-300 slug/ft^3",
        ),
        (
            top("density[slugs/ft^3]", json!(1.0)),
            "density[slugs/ft^3]",
            "1 slug/ft^3",
        ),
        (
            top("viscosity[slugs/ft/s]", json!(1.0)),
            "viscosity[slugs/ft/s]",
            "1 slug/(ft s)",
        ),
        (
            top("launch_kinetic_energy[ft-lbf]", json!(25.0)),
            "launch_kinetic_energy[ft-lbf]",
            "25 ft-lbf",
        ),
        (
            top("launch_kinetic_energy[ft-lbf]", json!(0.0)),
            "launch_kinetic_energy[ft-lbf]",
            "0 ft-lbf",
        ),
        (
            top("launch_kinetic_energy[ft-lbf]", json!(-3.0)),
            "launch_kinetic_energy[ft-lbf]",
            "-3 ft-lbf",
        ),
        (
            Box::new(|v: &mut Value| v["design"] = json!({"airspeed[ft/s]": 0.0})),
            "design.airspeed[ft/s]",
            "0 ft/s",
        ),
        (
            Box::new(|v: &mut Value| v["design"] = json!({"airspeed[ft/s]": 1e9})),
            "design.airspeed[ft/s]",
            "1e9 ft/s",
        ),
        (
            Box::new(|v: &mut Value| v["design"] = json!({"CL": 0.0})),
            "design.CL",
            "0 ",
        ),
        // A CL that keeps its own domain but gives a design airspeed of thousands of ft/s.
        (
            Box::new(|v: &mut Value| v["design"] = json!({"CL": 1e-6})),
            "design.CL",
            "design airspeed of",
        ),
    ];
    for (edit, path, value) in cases {
        let v = edited(edit);
        let err = read(&v).expect_err(path);
        let text = err.to_string();
        match &err {
            Error::Field { file, path: p, .. } => {
                assert_eq!(file, Path::new("hostile.json"), "{text}");
                assert_eq!(p, path, "{text}");
            }
            other => panic!("{path}: not a field error: {other}"),
        }
        assert!(
            text.contains(value),
            "{path}: the value `{value}` is not in: {text}"
        );
        assert!(
            text.contains("allowed"),
            "{path}: no allowed range in: {text}"
        );
    }
}

#[test]
fn the_domains_keep_the_rule_checks_with_their_margins() {
    // A 6.5 ft tube and a 0.8 ft chord break rules but are numbers of the kit: read, and the
    // rules report them (tests/design.rs checks the margins).
    for edit in [
        Box::new(|v: &mut Value| v["tube"]["length[ft]"] = json!(6.5)) as Box<dyn Fn(&mut Value)>,
        Box::new(|v: &mut Value| v["surfaces"][0]["sections"][0]["root_chord[ft]"] = json!(0.8)),
    ] {
        let d = read(&edited(edit)).unwrap();
        assert!(derive(&d).unwrap().rules.iter().any(|r| !r.passed));
    }
}

#[test]
fn too_many_surfaces_or_sections_are_refused_before_any_solver() {
    // 100 extra surfaces (4,100 lifting-line elements at the default 20 per semispan).
    let v = edited(|v| {
        let tail = v["surfaces"][1].clone();
        let list = v["surfaces"].as_array_mut().unwrap();
        for k in 0..100 {
            let mut t = tail.clone();
            t["name"] = json!(format!("extra {k}"));
            list.push(t);
        }
    });
    let t0 = std::time::Instant::now();
    let err = read(&v).unwrap_err().to_string();
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    assert!(
        err.contains("field `surfaces`") && err.contains("103 surfaces") && err.contains("1..=8"),
        "{err}"
    );
    let v = edited(|v| {
        let s = v["surfaces"][0]["sections"][0].clone();
        v["surfaces"][0]["sections"] = json!(vec![s; 40]);
    });
    let err = read(&v).unwrap_err().to_string();
    assert!(
        err.contains("surfaces[0].sections")
            && err.contains("40 sections")
            && err.contains("1..=32"),
        "{err}"
    );
}

fn elements_error(e: Error, value: &str) {
    match &e {
        Error::OutOfRange {
            parameter: Parameter::Elements,
            value: v,
            allowed,
        } => {
            assert_eq!(v, value, "{e}");
            assert!(
                allowed.contains("1..=200") || allowed.contains("at most 1000"),
                "{e}"
            );
        }
        other => panic!("not an element-count error: {other}"),
    }
}

#[test]
fn element_counts_are_bounded_with_a_typed_error() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let opts = |n: usize| LiftingLineOptions {
        elements_per_semispan: n,
        ..Default::default()
    };
    for n in [0usize, 201, 100_000, usize::MAX] {
        elements_error(
            check_elements(&d.surfaces, &opts(n)).unwrap_err(),
            &n.to_string(),
        );
        // The design steps refuse them before any solve.
        elements_error(
            design_steps(&d, &StepTargets::default(), &opts(n)).unwrap_err(),
            &n.to_string(),
        );
    }
    // A per-surface override is checked too.
    let o = LiftingLineOptions {
        surface_elements: vec![None, Some(0)],
        ..Default::default()
    };
    elements_error(check_elements(&d.surfaces, &o).unwrap_err(), "0");
    // 142 per semispan on the baseline (wing halves 142 each, the tail's 92 at its share of
    // 0.65, the fin 199 at its 1.4) is 667 in all: allowed; 150 gives the fin 210 a half,
    // refused naming it; with every surface at 200 it is 1,000: allowed.
    check_elements(&d.surfaces, &opts(142)).unwrap();
    let e = check_elements(&d.surfaces, &opts(150)).unwrap_err();
    assert!(
        e.to_string()
            .contains("210 elements per half of `vertical tail`"),
        "{e}"
    );
    elements_error(e, "150");
    let every = LiftingLineOptions {
        surface_elements: vec![Some(200); 3],
        ..opts(200)
    };
    check_elements(&d.surfaces, &every).unwrap();
    // Five more tails at 92 per half make 1,587: refused by the total.
    let mut many = d.surfaces.clone();
    for k in 0..5 {
        let mut t = d.surfaces[1].clone();
        t.name = format!("extra {k}");
        many.push(t);
    }
    let e = check_elements(&many, &opts(142)).unwrap_err();
    assert!(e.to_string().contains("1587 lifting-line elements"), "{e}");
    // A high-aspect swept wing at 100 per semispan: the swept floor's share is named (its two
    // panels 120 + 307 a half against 50 + 63 by the span rule: 628 of the 1,124, the tail's
    // halves 65 each and the fin 140).
    let swept =
        load_design(&common::repo().join("tests/data/former-best-known-design.json")).unwrap();
    let e = check_elements(&swept.surfaces, &opts(100)).unwrap_err();
    let text = e.to_string();
    elements_error(e, "100");
    assert!(
        text.contains("1124 lifting-line elements")
            && text.contains("628 of them from the main wing's swept sections"),
        "{text}"
    );
    check_elements(&swept.surfaces, &opts(40)).unwrap();
    // The optimizer refuses them up front.
    for n in [0usize, 100_000] {
        for (elements, final_elements) in [(n, 20), (10, n)] {
            let o = glidersim::tools::OptimizeOptions {
                elements,
                final_elements,
                ..Default::default()
            };
            elements_error(
                glidersim::tools::optimize(&d, &o, &|| {}).unwrap_err(),
                &n.to_string(),
            );
        }
    }
}

#[test]
fn design_step_targets_are_checked_before_any_root_finding() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let ll = LiftingLineOptions::default();
    for (targets, parameter, value) in [
        (
            StepTargets {
                static_margin: f64::NAN,
                ..Default::default()
            },
            Parameter::TargetMargin,
            "NaN",
        ),
        (
            StepTargets {
                static_margin: -0.1,
                ..Default::default()
            },
            Parameter::TargetMargin,
            "-0.1",
        ),
        (
            StepTargets {
                cn_beta: 1e300,
                ..Default::default()
            },
            Parameter::TargetCnBeta,
            "1e300",
        ),
        (
            StepTargets {
                cl_beta: 0.15,
                ..Default::default()
            },
            Parameter::TargetClBeta,
            "0.15",
        ),
    ] {
        let value = glidersim::design::domains::number(value.parse::<f64>().unwrap());
        match design_steps(&d, &targets, &ll).unwrap_err() {
            Error::OutOfRange {
                parameter: p,
                value: v,
                ..
            } => {
                assert_eq!(p, parameter);
                assert_eq!(v, value);
            }
            other => panic!("{parameter:?}: {other}"),
        }
    }
}

/// The rules a design's derivation finds broken.
fn broken_rules(d: &glidersim::design::Design) -> Vec<glidersim::design::DesignRule> {
    derive(d)
        .unwrap()
        .rules
        .into_iter()
        .filter(|r| !r.passed)
        .collect()
}

/// The baseline wing split into `n` equal sections: the same wing.
fn split_wing(n: usize) -> Value {
    edited(|v| {
        let mut s = v["surfaces"][0]["sections"][0].clone();
        s["span[ft]"] = json!(4.5 / n as f64);
        v["surfaces"][0]["sections"] = json!(vec![s; n]);
    })
}

fn foam_rule(v: &Value) -> glidersim::design::DesignRule {
    let d = read(v).unwrap();
    let mass = glidersim::design::mass_properties(&d).unwrap();
    glidersim::design::check_rules(&d, &mass)
        .into_iter()
        .find(|r| r.rule.contains("9 ft^2 foam sheet"))
        .unwrap()
}

#[test]
fn the_foam_rule_does_not_fail_by_rounding() {
    // The baseline uses exactly 6.75 + 1.5 + 0.75 = 9 ft^2 of the sheet; splitting its wing
    // into equal sections sums the same area with other roundings (14 gives 9 + 1.8e-15).
    let mut rounded = 0;
    for n in 1..=32 {
        let r = foam_rule(&split_wing(n));
        assert!(r.passed, "{n} sections: {r:?}");
        assert!(r.margin.abs() < 1e-12, "{n} sections: {r:?}");
        rounded += usize::from(r.margin != 0.0);
    }
    assert!(
        rounded > 0,
        "no split rounds: the test would not test the tolerance"
    );
    // The tolerance is far below anything cut: 1e-7 ft^2 (0.014 in^2) too much fails.
    let over = edited(|v| {
        v["surfaces"][0]["sections"][0]["root_chord[ft]"] = json!(0.75 + 1e-7 / 9.0);
        v["surfaces"][0]["sections"][0]["tip_chord[ft]"] = json!(0.75 + 1e-7 / 9.0);
    });
    let r = foam_rule(&over);
    assert!(!r.passed && (r.margin + 1e-7).abs() < 1e-13, "{r:?}");
    // And the split wing flies as the whole one: the derivation's rules all pass.
    let failed = broken_rules(&read(&split_wing(14)).unwrap());
    assert!(failed.is_empty(), "{failed:?}");
}

#[test]
fn overlapping_surfaces_are_refused_with_both_names() {
    // A second fin inside the first.
    let v = edited(|v| {
        let mut fin = v["surfaces"][2].clone();
        fin["name"] = json!("second fin");
        v["surfaces"].as_array_mut().unwrap().push(fin);
    });
    let err = read(&v).unwrap_err().to_string();
    assert!(
        err.contains("surfaces[3]")
            && err.contains("`second fin`")
            && err.contains("`vertical tail`"),
        "{err}"
    );
    // A second fin shifted 0.3 ft along the first one's chord still overlaps it.
    let v = edited(|v| {
        let mut fin = v["surfaces"][2].clone();
        fin["name"] = json!("second fin");
        fin["root_quarter_chord[ft]"] = json!([-3.0481, 0.0, 0.0]);
        v["surfaces"].as_array_mut().unwrap().push(fin);
    });
    assert!(read(&v)
        .unwrap_err()
        .to_string()
        .contains("`second fin` overlaps `vertical tail`"));
    // The tail at the wing's root, at 10.25 deg to it.
    let v = edited(|v| v["surfaces"][1]["root_quarter_chord[ft]"] = json!([0.0, 0.0, 0.0]));
    let err = read(&v).unwrap_err().to_string();
    assert!(
        err.contains("surfaces[1]") && err.contains("`horizontal tail` overlaps `main wing`"),
        "{err}"
    );
    // The fin standing on the tail's root (a cruciform tail) is a joint, not an overlap.
    let v = edited(|v| v["surfaces"][2]["root_quarter_chord[ft]"] = json!([-1.9453, 0.0, 0.0]));
    read(&v).unwrap();
    // The tail's leading edge 0.05 ft behind the wing's trailing edge, nearer than the foam's
    // thickness, is beside the wing, not over it: no overlap either.
    let v = edited(|v| v["surfaces"][1]["root_quarter_chord[ft]"] = json!([-0.8, 0.0, 0.0]));
    read(&v).unwrap();
}

#[test]
fn the_shipped_designs_pass_every_check() {
    let dir = common::repo().join("scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        if p.extension().is_some_and(|x| x == "json")
            && glidersim::design::file_kind(&text) == glidersim::design::FileKind::Design
        {
            let d = load_design(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let (overlaps, clearance) = glidersim::design::surface_overlaps(&d.surfaces);
            assert!(
                overlaps.is_empty() && clearance > 0.0,
                "{}: {clearance}",
                p.display()
            );
            let failed = broken_rules(&d);
            assert!(failed.is_empty(), "{}: {failed:?}", p.display());
            n += 1;
        }
    }
    assert!(n >= 2, "only {n} designs found");
}
