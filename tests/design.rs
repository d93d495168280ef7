//! `glidersim design`: the baseline as a design against the course file it should reproduce,
//! and designs that break each rule.

mod common;

use std::path::Path;

use glidersim::design::{derive, load_design, parse_design, to_glider};
use glidersim::linear::{analyze, ModesOptions};
use glidersim::sim::competition_flight;
use glidersim::FlightOptions;
use serde_json::Value;

fn baseline_design() -> Value {
    let text =
        std::fs::read_to_string(common::repo().join("scenarios/baseline-design.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn baseline_design_mass_matches_the_course_file() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let r = derive(&d).unwrap();
    // baseline.json (MachUp 6): weight 1.100913202 lbf, Ixx 0.0707756, Iyy 0.05264092,
    // Izz 0.11945926, Ixz 0.00227187 slug ft^2.
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(
        rel(r.total.weight_lbf, 1.100913202) < 1e-5,
        "{}",
        r.total.weight_lbf
    );
    assert!(rel(r.total.ixx_slug_ft2, 0.0707756) < 1e-4);
    assert!(rel(r.total.iyy_slug_ft2, 0.05264092) < 1e-4);
    assert!(rel(r.total.izz_slug_ft2, 0.11945926) < 1e-4);
    assert!(rel(r.total.ixz_slug_ft2, 0.00227187) < 1e-4);
    // Hand computation of each part (g = 32.174): foam wing m = rho b t c^2 u0 with
    // u0 = 0.68508, tube and washer rho pi (ro^2 - ri^2) L.
    let g = 32.174;
    let pi = std::f64::consts::PI;
    let wing = |b: f64, c: f64| 0.025 * b * 0.12 * c * c * 0.68508 * g;
    let hand = [
        ("main wing", wing(9.0, 0.75)),
        ("horizontal tail", wing(2.0, 0.75)),
        ("vertical tail", wing(1.0, 0.75)),
        (
            "tube",
            0.75 * pi * ((0.375f64 / 12.0).powi(2) - (0.28125f64 / 12.0).powi(2)) * 6.0 * g,
        ),
        (
            "ballast",
            37.3 * pi * ((0.75f64 / 12.0).powi(2) - (0.375f64 / 12.0).powi(2)) * (0.5 / 12.0) * g,
        ),
    ];
    for (name, w) in hand {
        let p = r.parts.iter().find(|p| p.name == name).unwrap();
        // u0 is given to 5 digits: 1e-5 relative.
        assert!(
            rel(p.weight_lbf, w) < 1e-5,
            "{name}: {} vs {w}",
            p.weight_lbf
        );
    }
    // design.md section 3: CG (-0.0569, 0, -0.1387) ft.
    assert!((r.total.cg_ft[0] + 0.0569).abs() < 5e-5 && (r.total.cg_ft[2] + 0.1387).abs() < 5e-5);
    // Handout Eq. 9 figures of design.md section 4 at 15.948 ft/s: tube 0.001356 + ballast 0.002080.
    assert!((r.derivatives.cylinder_cd0 - 0.003436).abs() < 2e-6);
}

#[test]
fn derived_baseline_flies_like_the_course_file_and_has_the_same_modes() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let designed = to_glider(&d).unwrap();
    let file = glidersim::load(&common::repo().join("scenarios/baseline.json")).unwrap();
    let opts = FlightOptions::default();
    let (_, a) = competition_flight(&designed, 8.0, &opts).unwrap();
    let (_, b) = competition_flight(&file, 8.0, &opts).unwrap();
    // Measured: 1385.8 ft against 1399.0 ft (-0.94%, the general lifting line), from the
    // few-percent differences of the lifting line and MachUp 6 in CL_alpha and Cm_alpha.
    // Bound: 1.5%.
    assert!(
        ((a.range_ft - b.range_ft) / b.range_ft).abs() < 0.015,
        "{} vs {}",
        a.range_ft,
        b.range_ft
    );
    assert!(!a.stalled && !b.stalled);
    // Names agree; the spiral's character need not: the lifting line's Cl_beta (-0.165) is 15%
    // larger than MachUp 6's (-0.143) (see README).
    let m = ModesOptions::default();
    let (ma, mb) = (analyze(&designed, &m).unwrap(), analyze(&file, &m).unwrap());
    for (ga, gb) in [
        (&ma.longitudinal, &mb.longitudinal),
        (&ma.lateral, &mb.lateral),
    ] {
        let names =
            |g: &glidersim::linear::GroupReport| g.modes.iter().map(|m| m.name).collect::<Vec<_>>();
        assert_eq!(names(ga), names(gb));
    }
}

#[test]
fn longitudinal_derivatives_are_near_machup() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let x = derive(&d).unwrap().derivatives;
    // baseline.json (MachUp 6) values; design.md section 5 expects a few percent.
    for (name, ours, machup, tol) in [
        ("CL0", x.cl0, 0.632167282023632, 0.03),
        ("CL_alpha", x.cl_alpha, 5.47271555777417, 0.05),
        ("Cm_alpha", x.cm_alpha, -1.29421013907939, 0.08),
        ("Cm_qbar", x.cm_qbar, -9.7225187285533, 0.03),
        ("Cl_pbar", x.croll_pbar, -0.630845820666205, 0.03),
        ("CD_L0", x.cd_l0, 0.01377287831078688, 0.03),
        ("CD_L2", x.cd_l2, 0.03874104369226941, 0.05),
    ] {
        assert!(
            ((ours - machup) / machup).abs() < tol,
            "{name}: {ours} vs MachUp 6 {machup}"
        );
    }
}

/// Apply `edit` to the baseline design and return its rules (or the read error).
fn with(edit: impl Fn(&mut Value)) -> Result<Vec<glidersim::design::DesignRule>, String> {
    let mut v = baseline_design();
    edit(&mut v);
    let d = parse_design(&v.to_string(), Path::new("edited.json")).map_err(|e| e.to_string())?;
    derive(&d).map(|r| r.rules).map_err(|e| e.to_string())
}

#[test]
fn designs_that_break_a_rule_are_refused_with_the_rule_and_margin() {
    let broken = |edit: &dyn Fn(&mut Value), rule: &str, margin: f64| {
        let rules = with(edit).unwrap();
        let r = rules
            .iter()
            .find(|r| r.rule.contains(rule))
            .unwrap_or_else(|| panic!("no rule {rule}"));
        assert!(!r.passed, "{rule} passed: {r:?}");
        assert!(
            (r.margin - margin).abs() < 1e-9,
            "{rule}: margin {} expected {margin}",
            r.margin
        );
        // Every other rule still passes: the edit breaks only this one.
        let others: Vec<_> = rules
            .iter()
            .filter(|x| !x.passed && !x.rule.contains(rule))
            .collect();
        assert!(others.is_empty(), "{rule}: also broken {others:?}");
    };
    // Main-wing chord 0.8 ft: 7.2 + 1.5 + 0.75 = 9.45 ft^2, 0.45 over.
    broken(
        &|v| {
            v["surfaces"][0]["sections"][0]["root_chord[ft]"] = 0.8.into();
            v["surfaces"][0]["sections"][0]["tip_chord[ft]"] = 0.8.into();
        },
        "foam sheet",
        -0.45,
    );
    // A 6.5 ft tube (aft end kept at the fin): 0.5 ft over.
    broken(
        &|v| v["tube"]["length[ft]"] = 6.5.into(),
        "tube at most",
        -0.5,
    );
    // Ballast aft face at 2.7 ft: its fore face 2.741667 passes the tube's 2.6519 end.
    broken(
        &|v| v["ballast"]["aft_face_x[ft]"] = 2.7.into(),
        "ballast within",
        2.6519 - (2.7 + 0.5 / 12.0),
    );
    // Horizontal tail 0.2 ft below the tube axis: it does not join the tube.
    broken(
        &|v| v["surfaces"][1]["root_quarter_chord[ft]"] = serde_json::json!([-1.9453, 0.0, 0.2]),
        "horizontal tail joins",
        1e-3 / 12.0 - 0.2,
    );
    // Eq. 1: a 20 ft span of 0.2 ft chord at 0.1 ft tail chords keeps the sheet but not the spar.
    let rules = with(|v| {
        v["surfaces"][0]["sections"][0]["span[ft]"] = 10.0.into();
        v["surfaces"][0]["sections"][0]["root_chord[ft]"] = 0.2.into();
        v["surfaces"][0]["sections"][0]["tip_chord[ft]"] = 0.2.into();
        v["ballast"]["outer_diameter[ft]"] = 0.5.into();
    })
    .unwrap();
    let eq1 = rules
        .iter()
        .find(|r| r.rule.contains("main wing: aspect-ratio"))
        .unwrap();
    // R_A = 20^2/4 = 100; the limit falls with the heavier ballast and the lighter wing.
    assert!(!eq1.passed && eq1.detail.contains("R_A 100.000"), "{eq1:?}");
}

#[test]
fn impossible_designs_name_the_field_and_the_reason() {
    for (edit, field, reason) in [
        (
            Box::new(|v: &mut Value| {
                v["surfaces"][0]["sections"][0]["airfoil"] = "NACA 4412".into()
            }) as Box<dyn Fn(&mut Value)>,
            "surfaces[0].sections[0].airfoil",
            "NACA 2412 and NACA 0012 only",
        ),
        (
            Box::new(|v: &mut Value| v["surfaces"][1]["sections"][0]["span[ft]"] = 0.0.into()),
            "surfaces[1].sections[0].span[ft]",
            "0 ft is outside the allowed 0.01..=900 ft",
        ),
        (
            Box::new(|v: &mut Value| v["tube"]["lenght[ft]"] = 6.0.into()),
            "tube",
            "unknown field",
        ),
        (
            Box::new(|v: &mut Value| v["ballast"]["outer_diameter[ft]"] = (0.7 / 12.0).into()),
            "ballast.outer_diameter[ft]",
            "bore",
        ),
        (
            Box::new(|v: &mut Value| v["surfaces"][0]["main"] = false.into()),
            "surfaces",
            "exactly one",
        ),
        (
            Box::new(|v: &mut Value| v["design"]["CL"] = 0.6.into()),
            "design",
            "exactly one",
        ),
    ] {
        let err = with(edit).unwrap_err();
        assert!(
            err.contains("edited.json") && err.contains(field) && err.contains(reason),
            "{err}"
        );
    }
}

/// The derivatives converge as the element count doubles (D/2, D, 2D, 4D per semispan of the
/// wing and fin, D the default 40, the tail at half), and the default is within 0.3% of 4D (the
/// grid-convergence property of the README is 0.5% at 8D; at the former default of 20 the
/// largest change here was Cn_beta, 0.235% from 20 to 80).
#[test]
fn derivatives_converge_with_the_element_count() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let at = |n: usize| {
        let o = glidersim::design::LiftingLineOptions {
            elements_per_semispan: n,
            ..Default::default()
        };
        let x = glidersim::design::derive_with(&d, o).unwrap().derivatives;
        [
            x.cl_alpha,
            x.cm_alpha,
            x.croll_beta,
            x.cn_beta,
            x.croll_pbar,
            x.cm_qbar,
        ]
    };
    let n = glidersim::aero::lifting_line::DEFAULT_ELEMENTS;
    let runs: Vec<[f64; 6]> = [n / 2, n, 2 * n, 4 * n].iter().map(|&n| at(n)).collect();
    for k in 0..6 {
        let d1 = (runs[1][k] - runs[0][k]).abs();
        let d2 = (runs[2][k] - runs[1][k]).abs();
        let d3 = (runs[3][k] - runs[2][k]).abs();
        // Each difference smaller than the last, unless already below 0.05% (where the
        // cosine clustering's element placement, not the count, sets the last digits).
        let floor = 5e-4 * runs[3][k].abs();
        assert!(
            (d2 < d1 || d2 < floor) && (d3 < d2 || d3 < floor),
            "derivative {k}: differences {d1:e} {d2:e} {d3:e}"
        );
        let rel = ((runs[1][k] - runs[3][k]) / runs[3][k]).abs();
        assert!(
            rel < 3e-3,
            "derivative {k}: {n} vs {} elements {rel:e}",
            4 * n
        );
    }
}

/// The trim `glidersim design` reports (the linear model's Cm = 0) against the simulator's own
/// trim of the derived glider in level flight with thrust equal to drag (Newton on the full
/// nonlinear force and moment equations, constant density, stall and ground effect off): with
/// rates zero the two must agree to the Newton tolerance in alpha, and in speed to the
/// thrust's share of the lift (T sin(alpha) against W, below 1e-4 here).
#[test]
fn reported_trim_matches_the_simulators_trim() {
    use glidersim::sim::{rigid_body, trim, DensityChoice, TrimKind};
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let r = derive(&d).unwrap();
    let g = to_glider(&d).unwrap();
    let opts = FlightOptions {
        density: DensityChoice::Given(r.density_slug_ft3),
        stall: false,
        ground_effect: false,
        ..Default::default()
    };
    let t = trim(&rigid_body(&g, &opts), TrimKind::LevelWithThrust, 4761.0).unwrap();
    let alpha = r.trim_alpha_deg.unwrap();
    let v = r.trim_airspeed_ft_s.unwrap();
    assert!(
        (t.alpha.to_degrees() - alpha).abs() < 1e-6,
        "{} vs {alpha}",
        t.alpha.to_degrees()
    );
    assert!(((t.airspeed - v) / v).abs() < 1e-4, "{} vs {v}", t.airspeed);
}

/// The course layout is one definition for reading and writing: a designed glider built in
/// memory is the glider its written course file reads back as (every model field, no
/// unknown-key warning), on the baseline and on a two-section swept wing.
#[test]
fn designed_glider_is_its_written_course_file() {
    let mut two = baseline_design();
    two["surfaces"][0]["sections"] = serde_json::json!([
        {"span[ft]": 2.5, "root_chord[ft]": 0.8, "tip_chord[ft]": 0.7, "sweep[deg]": 0,
         "dihedral[deg]": 4, "root_twist[deg]": 0, "tip_twist[deg]": -1, "airfoil": "NACA 2412"},
        {"span[ft]": 1.8, "root_chord[ft]": 0.7, "tip_chord[ft]": 0.45, "sweep[deg]": 12,
         "dihedral[deg]": 9, "root_twist[deg]": -1, "tip_twist[deg]": -2.5, "airfoil": "NACA 2412"}
    ]);
    for (name, value) in [("baseline", baseline_design()), ("two-section", two)] {
        let file = Path::new("d.json");
        let d = parse_design(&value.to_string(), file).unwrap();
        let report = derive(&d).unwrap();
        let built = report.glider(file).unwrap();
        let text = built.source_json().into_owned();
        let read = glidersim::parse(&text, file).unwrap();
        assert!(read.warnings.is_empty(), "{name}: {:?}", read.warnings);
        // Every model field; the source differs in kind (built layout against read text).
        let model = |g: &glidersim::Glider| {
            format!(
                "{} {} {} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                g.name,
                g.wing_area,
                g.wing_span,
                g.mass,
                g.aero,
                g.simulation,
                g.initial,
                g.analysis_density,
                g.launch_energy,
                g.control_derivatives
            )
        };
        assert_eq!(model(&built), model(&read), "{name}");
    }
}

/// `balance_for_margin` slides the washer to a static margin by the moment transfer along the
/// body x axis (dCm = dx CZ / c). The independent check is the whole derivative set at the
/// balanced design's own CG: its static margin -Cm_alpha / CL_alpha is the target to 1e-6
/// (the transfer is exact for a CG moved along x at fixed mass; the lifting-line solution does
/// not depend on the reference point, so what is left is the Newton tolerance, 1e-8 measured).
/// Where the washer would leave the tube it stops at the tube's end, on the target's side.
#[test]
fn the_balanced_ballast_gives_its_static_margin_when_derived() {
    use glidersim::design::{balance_for_margin, LiftingLineOptions};
    let options = LiftingLineOptions::default();
    for file in [
        "scenarios/baseline-design.json",
        "scenarios/best-known-design.json",
        "scenarios/optimized-design.json",
        "tests/data/long-glide-design.json",
        "tests/data/heavy-glider-design.json",
    ] {
        let d = load_design(&common::repo().join(file)).unwrap();
        let before = derive(&d).unwrap().derivatives.static_margin;
        for target in [0.05, 0.12, 0.3] {
            let b = balance_for_margin(&d, target, &options).unwrap();
            assert_eq!(b.ballast.thickness, d.ballast.thickness);
            let sm = derive(&b).unwrap().derivatives.static_margin;
            let (aft, fore) = (
                b.tube.aft_end_x,
                b.tube.aft_end_x + b.tube.length - b.ballast.thickness,
            );
            let x = b.ballast.aft_face_x;
            if x > aft + 1e-12 && x < fore - 1e-12 {
                assert!(
                    (sm - target).abs() < 1e-6,
                    "{file}: margin {sm} for the target {target}"
                );
            } else {
                // At a tube end: nearer the target than before, and short of it.
                assert!(
                    (sm - target).abs() <= (before - target).abs() + 1e-9
                        && (sm - target).signum() == (before - target).signum(),
                    "{file}: margin {sm} at the tube's end for {target} (from {before})"
                );
            }
        }
    }
}

/// Per-surface element counts equal to the default rule's (the wing at the default, the tail
/// and fin at their shares) reproduce the default derivation exactly, the downwash-lag pair included:
/// the tail-alone solve behind it takes the tail's own override (it took the wing's, the
/// override list's first entry, when the tail was solved alone).
#[test]
fn explicit_counts_equal_to_the_rule_give_the_default_derivation() {
    use glidersim::aero::lifting_line::DEFAULT_ELEMENTS;
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let default = glidersim::design::derive(&d).unwrap().derivatives;
    let n = DEFAULT_ELEMENTS;
    let rule = glidersim::design::LiftingLineOptions::default();
    let (tail, fin) = (
        rule.semispan_elements(1, &d.surfaces[1]),
        rule.semispan_elements(2, &d.surfaces[2]),
    );
    let explicit = glidersim::design::derive_with(
        &d,
        glidersim::design::LiftingLineOptions {
            surface_elements: vec![Some(n), Some(tail), Some(fin)],
            ..Default::default()
        },
    )
    .unwrap()
    .derivatives;
    assert_eq!(default.cl_alpha_hat, explicit.cl_alpha_hat);
    assert_eq!(default.cm_alpha_hat, explicit.cm_alpha_hat);
    assert_eq!(default.cn_beta, explicit.cn_beta);
}
