//! The locus of aerodynamic centers (handout A21) against a hand computation from the course
//! model, and against the defining property of the aerodynamic center.

mod common;

use glidersim::model::{AeroSwitches, GroundEffectModel};
use glidersim::tools::{polar, PolarOptions, SteadyFlight};
use serde_json::Value;

fn coef(v: &Value, block: &str, key: &str) -> f64 {
    v["aerodynamics"][block][key]
        .as_f64()
        .unwrap_or_else(|| panic!("{block}.{key}"))
}

/// The course model at qbar = beta = 0 without stall or ground effect (handout Eqs. 11-17),
/// written out in closed form from the file's coefficients.
struct Model {
    cl0: f64,
    cl_a: f64,
    cd_l0: f64,
    cd_l: f64,
    cd_l2: f64,
    cm_a: f64,
}

impl Model {
    fn from_file(v: &Value) -> Self {
        Model {
            cl0: coef(v, "CL", "0"),
            cl_a: coef(v, "CL", "alpha"),
            cd_l0: coef(v, "CD", "L0"),
            cd_l: coef(v, "CD", "L"),
            cd_l2: coef(v, "CD", "L2"),
            cm_a: coef(v, "Cm", "alpha"),
        }
    }

    /// Aerodynamic center (x, z) [mean chords] from the CG, body axes, with every derivative
    /// taken by hand:
    /// CL = CL0 + CL_a a, CL' = CL_a, CL'' = 0;
    /// CD = CD_L0 + CD_L CL + CD_L2 CL^2, CD' = (CD_L + 2 CD_L2 CL) CL_a, CD'' = 2 CD_L2 CL_a^2;
    /// Cm = Cm0 + Cm_a a, Cm' = Cm_a, Cm'' = 0;
    /// CN = CL cos a + CD sin a, CA = CD cos a - CL sin a and their derivatives by the
    /// product rule. The moment about (x, z), Cm - x CN + z CA, has zero first and second
    /// derivatives there: two linear equations in x and z, solved by Cramer's rule.
    fn aero_center(&self, a: f64) -> (f64, f64) {
        let (s, c) = a.sin_cos();
        let cl = self.cl0 + self.cl_a * a;
        let (cl1, cl2) = (self.cl_a, 0.0);
        let cd = self.cd_l0 + self.cd_l * cl + self.cd_l2 * cl * cl;
        let cd1 = (self.cd_l + 2.0 * self.cd_l2 * cl) * self.cl_a;
        let cd2 = 2.0 * self.cd_l2 * self.cl_a * self.cl_a;
        let (cm1, cm2) = (self.cm_a, 0.0);
        let cn1 = cl1 * c - cl * s + cd1 * s + cd * c;
        let cn2 = cl2 * c - 2.0 * cl1 * s - cl * c + cd2 * s + 2.0 * cd1 * c - cd * s;
        let ca1 = cd1 * c - cd * s - cl1 * s - cl * c;
        let ca2 = cd2 * c - 2.0 * cd1 * s - cd * c - cl2 * s - 2.0 * cl1 * c + cl * s;
        // [CN'  -CA'] [x]   [Cm' ]
        // [CN'' -CA''] [z] = [Cm'']
        let det = -cn1 * ca2 + ca1 * cn2;
        let x = (-cm1 * ca2 + ca1 * cm2) / det;
        let z = (cn1 * cm2 - cn2 * cm1) / det;
        (x, z)
    }
}

fn options(stall: bool) -> PolarOptions {
    PolarOptions {
        alpha_deg: (-6.0, 14.0, 2.0),
        density: 0.0020482,
        stall,
        cl_max: None,
        fit_cl: None,
    }
}

#[test]
fn aerodynamic_center_matches_the_hand_computation_of_the_course_model() {
    let v = common::baseline_value();
    let g = common::glider(&v);
    let m = Model::from_file(&v);
    let chord = v["aircraft"]["wing_area[ft^2]"].as_f64().unwrap()
        / v["aircraft"]["wing_span[ft]"].as_f64().unwrap();
    let report = polar(&g, &options(false)).unwrap();
    assert_eq!(report.points.len(), 11);
    let mut worst = 0.0f64;
    for p in &report.points {
        let ac = p
            .aerodynamic_center
            .unwrap_or_else(|| panic!("no AC at {} deg", p.alpha_deg));
        let (x, z) = m.aero_center(p.alpha_deg.to_radians());
        // Five-point differences of step 1e-3 rad: truncation h^4/30 |f^(5)| ~ 1e-13 and
        // rounding ~ eps/h^2 ~ 2e-10 in the second derivatives, against a determinant of
        // about 48 and numerators of about 10: errors near 1e-10 chord. 1e-8 ft leaves a
        // factor of 100 (a wrong sign, chord or derivative is of order 0.1 ft).
        let err = (ac.x_ft - x * chord).abs().max((ac.z_ft - z * chord).abs());
        worst = worst.max(err);
        assert!(
            err < 1e-8,
            "alpha {} deg: code ({}, {}) ft, hand ({}, {}) ft",
            p.alpha_deg,
            ac.x_ft,
            ac.z_ft,
            x * chord,
            z * chord
        );
    }
    eprintln!("largest difference from the hand computation: {worst:.3e} ft");
}

#[test]
fn aerodynamic_center_of_a_linear_model_is_the_static_margin_aft_of_the_cg() {
    // With CL and Cm linear in alpha the AC lies CN_a/CL_a ... about the static margin behind
    // the CG: x_ac = -SM c (1 + O(CD/CL_a, CD_L2 CL_a, CL CD'/CL_a^2)), terms of 0.5-1% on the
    // baseline at |alpha| <= 2 deg; 2% allows them, while the wrong sign (200%), the span in
    // place of the chord (1100%) or a moment reference other than the CG fail.
    let v = common::baseline_value();
    let g = common::glider(&v);
    let sm = -coef(&v, "Cm", "alpha") / coef(&v, "CL", "alpha");
    let chord = g.mean_chord();
    let mut o = options(false);
    o.alpha_deg = (-2.0, 2.0, 1.0);
    for p in &polar(&g, &o).unwrap().points {
        let ac = p.aerodynamic_center.unwrap();
        let expect = -sm * chord;
        let rel = (ac.x_ft - expect).abs() / expect.abs();
        eprintln!(
            "alpha {:+.0} deg: x_ac {:.5} ft, -SM c {:.5} ft ({:.3}%), z_ac {:.5} ft",
            p.alpha_deg,
            ac.x_ft,
            expect,
            100.0 * rel,
            ac.z_ft
        );
        assert!(rel < 0.02, "alpha {} deg: {rel}", p.alpha_deg);
        // The vertical offset is small beside the chord (the forces turn little over a few
        // degrees): within 5% of c.
        assert!(ac.z_ft.abs() < 0.05 * chord, "z_ac {} ft", ac.z_ft);
    }
}

#[test]
fn moment_about_the_aerodynamic_center_is_stationary_to_second_order() {
    // The defining property, checked by a second method: about the returned point the
    // moment's first difference shrinks as delta^3 and its second difference as delta^4
    // (halving delta: ratios 8 and 16, or more where the delta^4 term is itself small and
    // delta^6 shows), where about any other point they shrink as delta and delta^2 (ratios 2
    // and 4). Stall model on, in attached flow.
    let v = common::baseline_value();
    let g = common::glider(&v);
    let sf = SteadyFlight {
        glider: &g,
        density: 0.0020482,
        switches: AeroSwitches {
            stall: true,
            ground_effect: false,
            ground_model: GroundEffectModel::LiftingLine,
        },
    };
    let chord = g.mean_chord();
    for alpha_deg in [-6.0, -3.0, 0.0, 2.0, 4.0] {
        let a = f64::to_radians(alpha_deg);
        let ac = sf.aerodynamic_center(a).unwrap();
        let (x, z) = (ac.x_ft / chord, ac.z_ft / chord);
        let cm_p = |a: f64| {
            let (cl, cd, cm) = sf.coefficients(a);
            let (s, c) = a.sin_cos();
            cm - x * (cl * c + cd * s) + z * (cd * c - cl * s)
        };
        let diffs = |d: f64| {
            (
                cm_p(a + d) - cm_p(a - d),
                cm_p(a + d) + cm_p(a - d) - 2.0 * cm_p(a),
            )
        };
        let (f1, s1) = diffs(0.02);
        let (f2, s2) = diffs(0.01);
        let (r1, r2) = (f1 / f2, s1 / s2);
        eprintln!(
            "alpha {alpha_deg:+} deg: first-difference ratio {r1:.3}, second {r2:.3} (first {f2:.2e}, second {s2:.2e})"
        );
        assert!((6.0..10.0).contains(&r1), "first difference ratio {r1}");
        assert!(r2 > 12.0, "second difference ratio {r2}");
        // About the CG the moment changes at first order.
        let (cm_hi, cm_lo) = (sf.coefficients(a + 0.01).2, sf.coefficients(a - 0.01).2);
        assert!(f2.abs() < 1e-3 * (cm_hi - cm_lo).abs());
    }
}

#[test]
fn polar_csv_and_json_carry_the_aerodynamic_center() {
    let file = common::repo().join("scenarios/baseline.json");
    let file = file.to_str().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(["polar", file, "--no-flight", "--csv", "--no-stall"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let xi = header.iter().position(|h| *h == "x_ac_ft").unwrap();
    let zi = header.iter().position(|h| *h == "z_ac_ft").unwrap();
    let ai = header.iter().position(|h| *h == "alpha_deg").unwrap();
    let json = common::run_json(&["polar", file, "--no-flight", "--json", "--no-stall"]);
    let points = json[0]["points"].as_array().unwrap();
    let m = Model::from_file(&common::baseline_value());
    let chord = 6.75 / 9.0;
    for (line, p) in lines.zip(points) {
        let cells: Vec<&str> = line.split(',').collect();
        let alpha: f64 = cells[ai].parse().unwrap();
        let x: f64 = cells[xi].parse().unwrap();
        let z: f64 = cells[zi].parse().unwrap();
        let (hx, hz) = m.aero_center(alpha.to_radians());
        // CSV cells carry 11 significant digits.
        assert!((x - hx * chord).abs() < 1e-8 && (z - hz * chord).abs() < 1e-8);
        assert_eq!(p["alpha_deg"].as_f64().unwrap(), alpha);
        let ac = &p["aerodynamic_center"];
        assert!((ac["x_ft"].as_f64().unwrap() - x).abs() < 1e-10 * x.abs().max(1.0));
        assert!((ac["z_ft"].as_f64().unwrap() - z).abs() < 1e-10 * z.abs().max(1.0));
    }
}
