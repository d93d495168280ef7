//! `glidersim design --steps`: the handout's design steps A4-A13 on Table 2 (the surfaces of
//! `scenarios/baseline-design.json`). Each step's target is re-evaluated here on its partial
//! configuration with the lifting line called directly; the placement is compared with the
//! one recovered from the MachUp 6 baseline (design.md section 3).

mod common;

use glidersim::design::{
    derive, design_json, design_steps, load_design, mass_properties, parse_design, Design,
    FlightCondition, LiftingLine, LiftingLineOptions, Reference, StepTargets, Surface,
};

const H: f64 = 0.5 * std::f64::consts::PI / 180.0;

fn table2() -> Design {
    load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap()
}

/// Coefficients (CL, Cl, Cm, Cn) of `surfaces` at (alpha, beta) about (x_cg, 0, 0).
fn coefficients(d: &Design, surfaces: &[Surface], v: f64, x_cg: f64, a: f64, b: f64) -> [f64; 4] {
    let mut ll = LiftingLine::new(surfaces, LiftingLineOptions::default()).unwrap();
    let s = ll
        .solve(&FlightCondition {
            airspeed: v,
            alpha: a,
            beta: b,
            rates: [0.0; 3],
            density: d.density,
            reference_point: [x_cg, 0.0, 0.0],
            reference: Reference::from_main_wing(&d.surfaces).unwrap(),
            ground: None,
        })
        .unwrap()
        .coefficients;
    [s.lift, s.roll, s.pitch, s.yaw]
}

#[test]
fn steps_hit_their_targets_on_the_partial_configurations() {
    let t = StepTargets::default();
    let r = design_steps(&table2(), &t, &LiftingLineOptions::default()).unwrap();
    let d = &r.design;
    let step = |k: &str| r.steps.iter().find(|s| s.step == k).unwrap().value;
    // A4 in closed form: R_A = 9^2/6.75 = 12, CL = sqrt(0.013 pi 0.8 12) = 0.626156 (design.md
    // gives 0.62616 and 15.948 ft/s).
    let cl_d = (0.013 * std::f64::consts::PI * 0.8 * 12.0f64).sqrt();
    assert!((r.design_cl - cl_d).abs() < 1e-12);
    let w = mass_properties(d).unwrap().total.weight(32.174);
    let v = (2.0 * w / (0.0020482 * 6.75 * cl_d)).sqrt();
    assert!((r.design_airspeed_ft_s - v).abs() < 1e-9);
    assert!((v - 15.948).abs() < 1e-3, "{v}");
    let (wing, tail, fin) = (&d.surfaces[0], &d.surfaces[1], &d.surfaces[2]);
    let x_cg = r.cg_x_ft;
    let tol = 1e-8;
    // A6: the wing alone, without dihedral, at the design CL.
    let mut w0 = wing.clone();
    for s in &mut w0.sections {
        s.dihedral = 0.0;
    }
    let c = coefficients(d, std::slice::from_ref(&w0), v, 0.0, 0.0, 0.0);
    assert!((c[0] - cl_d).abs() < tol, "A6 CL {}", c[0]);
    // A7: zero pitching moment of that wing about the CG.
    let c = coefficients(d, std::slice::from_ref(&w0), v, x_cg, 0.0, 0.0);
    assert!(c[2].abs() < tol, "A7 Cm {}", c[2]);
    // A8: wing + tail at zero tail mounting: the static margin.
    let mut t0 = tail.clone();
    t0.mounting_angle = 0.0;
    let two = [w0.clone(), t0.clone()];
    let (p, m) = (
        coefficients(d, &two, v, x_cg, H, 0.0),
        coefficients(d, &two, v, x_cg, -H, 0.0),
    );
    let sm = -(p[2] - m[2]) / (p[0] - m[0]);
    assert!((sm - t.static_margin).abs() < tol, "A8 margin {sm}");
    // A9: + fin: Cn_beta.
    let three = [w0, t0.clone(), fin.clone()];
    let (p, m) = (
        coefficients(d, &three, v, x_cg, 0.0, H),
        coefficients(d, &three, v, x_cg, 0.0, -H),
    );
    let cn_beta = (p[3] - m[3]) / (2.0 * H);
    assert!((cn_beta - t.cn_beta).abs() < tol, "A9 Cn_beta {cn_beta}");
    // A10: + dihedral: Cl_beta.
    let three = [wing.clone(), t0, fin.clone()];
    let (p, m) = (
        coefficients(d, &three, v, x_cg, 0.0, H),
        coefficients(d, &three, v, x_cg, 0.0, -H),
    );
    let cl_beta = (p[1] - m[1]) / (2.0 * H);
    assert!((cl_beta - t.cl_beta).abs() < tol, "A10 Cl_beta {cl_beta}");
    // A11: the tail mounting trims the whole set at alpha 0.
    let c = coefficients(
        d,
        &[wing.clone(), tail.clone(), fin.clone()],
        v,
        x_cg,
        0.0,
        0.0,
    );
    assert!(c[2].abs() < tol, "A11 Cm {}", c[2]);
    // A12: the tube's aft end at the fin's root quarter chord (the aftmost), 6 ft long.
    assert_eq!(
        d.tube.aft_end_x,
        fin.root_quarter_chord[0].min(tail.root_quarter_chord[0])
    );
    assert_eq!(d.tube.length, 6.0);
    // A13: the CG x of the finished glider, by hand: sum of part weights times part CG x
    // (the ballast's centroid half its thickness ahead of its aft face).
    let m = mass_properties(d).unwrap();
    let moment: f64 = m.parts.iter().map(|p| p.props.mass * p.props.cg.x).sum();
    let mass: f64 = m.parts.iter().map(|p| p.props.mass).sum();
    assert!(
        (moment / mass - x_cg).abs() < 1e-10,
        "A13 CG x {}",
        moment / mass
    );
    let b = m.parts.iter().find(|p| p.name == "ballast").unwrap();
    assert!((b.props.cg.x - (d.ballast.aft_face_x + 0.5 * d.ballast.thickness)).abs() < 1e-12);
    assert!((step("A13") - d.ballast.aft_face_x).abs() < 1e-15);
}

#[test]
fn steps_reproduce_the_baseline_placement() {
    let r = design_steps(
        &table2(),
        &StepTargets::default(),
        &LiftingLineOptions::default(),
    )
    .unwrap();
    let step = |k: &str| r.steps.iter().find(|s| s.step == k).unwrap().value;
    // design.md section 3 (MachUp 6) and the allowed distance. Our lifting line is 3% low on
    // CL_alpha, 5% on Cm_alpha, 10% on Cn_beta and 30% high on Cl_beta (README), so the
    // longitudinal placement is close and the lateral one is not: the fin moves aft for the
    // weaker Cn_beta and the dihedral drops by about Cl_beta's excess.
    // Measured: 0.006 deg, 7e-5 ft, 0.004 ft, 0.048 ft, 2.43 deg, 0.022 deg, 0.023 ft.
    for (k, reference, allowed) in [
        ("A6", 4.86, 0.05),     // wing mounting [deg]
        ("A7", -0.0569, 0.002), // CG x [ft]
        ("A8", -1.9453, 0.02),  // tail x [ft]
        ("A9", -3.3481, 0.10),  // fin x [ft]
        ("A10", 10.25, 3.0),    // dihedral [deg]
        ("A11", 2.28, 0.1),     // tail mounting [deg]
        ("A13", 0.699, 0.05),   // ballast aft face [ft]
    ] {
        let d = (step(k) - reference).abs();
        assert!(
            d < allowed,
            "{k}: {} against {reference}: {d} > {allowed}",
            step(k)
        );
    }
    // The targets were met on partial configurations: the finished glider reads a larger
    // margin, a smaller Cn_beta and a smaller |Cl_beta| (MachUp 6: 23.65%, 0.085, -0.143).
    let x = derive(&r.design).unwrap().derivatives;
    assert!(
        x.static_margin > 0.20 && x.static_margin < 0.25,
        "{}",
        x.static_margin
    );
    assert!(x.cn_beta < 0.10 && x.cn_beta > 0.07, "{}", x.cn_beta);
    assert!(
        x.croll_beta > -0.15 && x.croll_beta < -0.13,
        "{}",
        x.croll_beta
    );
}

#[test]
fn targets_are_options() {
    // A smaller margin needs less tail arm: the tail moves forward and the target is hit.
    let t = StepTargets {
        static_margin: 0.10,
        cn_beta: 0.05,
        ..Default::default()
    };
    let base = design_steps(
        &table2(),
        &StepTargets::default(),
        &LiftingLineOptions::default(),
    )
    .unwrap();
    let r = design_steps(&table2(), &t, &LiftingLineOptions::default()).unwrap();
    let v = |r: &glidersim::design::StepsReport, k: &str| {
        r.steps.iter().find(|s| s.step == k).unwrap().clone()
    };
    assert!(v(&r, "A8").value > v(&base, "A8").value);
    assert!(v(&r, "A9").value > v(&base, "A9").value);
    assert!((v(&r, "A8").achieved - 0.10).abs() < 1e-8);
    assert!((v(&r, "A9").achieved - 0.05).abs() < 1e-8);
}

#[test]
fn design_json_reads_back_as_the_same_design() {
    let r = design_steps(
        &table2(),
        &StepTargets::default(),
        &LiftingLineOptions::default(),
    )
    .unwrap();
    let text = design_json(&r.design).to_string();
    let back = parse_design(&text, &r.design.file).unwrap();
    // Angles go through degrees: equal to round-off.
    let (a, b) = (derive(&r.design).unwrap(), derive(&back).unwrap());
    assert!((a.derivatives.cm_alpha - b.derivatives.cm_alpha).abs() < 1e-12);
    assert!((a.total.weight_lbf - b.total.weight_lbf).abs() < 1e-15);
    assert_eq!(a.course.aircraft.wing_area, b.course.aircraft.wing_area);
}
