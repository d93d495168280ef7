//! Ground effect from glidersim's own lifting line: the table the flights interpolate against
//! direct lifting-line solutions, its limits and smoothness, and the baseline flown with each
//! model. (The lifting line's image system itself is checked against a Prandtl-Munk quadrature
//! of an elliptic loading and its image in tests/design_lifting_line.rs.)

mod common;

use glidersim::aero::lifting_line::{straight_wing_ground_effect, LiftingLineOptions};
use glidersim::model::{GroundEffectModel, GroundEffectTable};
use glidersim::FlightOptions;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn direct(span: f64, area: f64, taper: f64, alpha: f64, h: f64) -> (f64, f64) {
    let o = LiftingLineOptions {
        elements_per_semispan: 20,
        ..Default::default()
    };
    let r = straight_wing_ground_effect(span, area, taper, alpha, h, &o).unwrap();
    (r.lift, r.induced_drag)
}

/// Between and beyond the nodes, and at angles the table was not fitted at (1, 2, 5.5 and 6.5
/// deg; it fits 0.5, 4 and 8), the table reproduces the lifting line: below 1.5e-3 inside the table
/// (the linear-in-alpha model; interpolation in h/b alone is below 2e-4 at the fitted angles),
/// far-field form within 1e-3 above it.
#[test]
fn table_matches_the_lifting_line_between_nodes_and_beyond() {
    for (span, area, taper) in [(9.0, 6.75, 1.0), (8.0, 8.0, 0.4)] {
        let t = GroundEffectTable::new(span, area, taper).unwrap();
        for alpha_deg in [0.5, 1.0, 2.0, 4.0, 5.5, 6.5, 8.0] {
            let a = alpha_deg * DEG;
            let tol = if [1.0, 2.0, 5.5, 6.5].contains(&alpha_deg) {
                1.5e-3
            } else {
                1e-3
            };
            for h in [0.027, 0.05, 0.11, 0.31, 0.7, 1.5, 2.5, 4.0, 8.0] {
                let (l, d) = direct(span, area, taper, a, h);
                let (tl, td) = t.ratios(h, a);
                assert!(
                    (tl - l).abs() < tol && (td - d).abs() < tol,
                    "AR {}, alpha {alpha_deg}, h/b {h}: ({tl}, {td}) vs ({l}, {d})",
                    span * span / area
                );
            }
        }
    }
}

/// Far from the ground both ratios tend to 1; toward it the drag ratio falls monotonically
/// and the lift ratio rises down to h/b = 0.1 (closer still, the image of the bound vortex,
/// which slows the flow, wins: the lift ratio turns down again), without a jump in value or
/// slope anywhere (the adaptive integrators see a C1 function).
#[test]
fn ratios_tend_to_one_and_are_monotone_and_smooth() {
    let t = GroundEffectTable::new(9.0, 6.75, 1.0).unwrap();
    let a = 3.0 * DEG;
    let (l, d) = t.ratios(50.0, a);
    assert!((l - 1.0).abs() < 1e-4 && (d - 1.0).abs() < 1e-4, "{l} {d}");
    let hs: Vec<f64> = (0..4000)
        .map(|k| 0.02 * (500f64).powf(k as f64 / 3999.0))
        .collect();
    let r: Vec<(f64, f64, f64)> = hs
        .iter()
        .map(|&h| (h, t.ratios(h, a).0, t.ratios(h, a).1))
        .collect();
    for w in r.windows(2) {
        assert!(
            w[1].2 >= w[0].2 - 1e-15,
            "drag ratio not increasing at h/b {}",
            w[0].0
        );
        if w[0].0 >= 0.1 {
            assert!(
                w[1].1 <= w[0].1 + 1e-15,
                "lift ratio not decreasing at h/b {}",
                w[0].0
            );
        }
    }
    // Slope continuity: centred difference quotients in ln(h/b) just left and right of every
    // node and of the far-field join agree within a tenth of the slope's scale.
    let slope = |h: f64, e: f64| {
        let (p, m) = (t.ratios(h * e.exp(), a), t.ratios(h * (-e).exp(), a));
        ((p.0 - m.0) / (2.0 * e), (p.1 - m.1) / (2.0 * e))
    };
    for k in 1..81 {
        let h = (0.316_227_766_016_837_94
            + k as f64 * (1.316_074_012_952_492_5 - 0.316_227_766_016_837_94) / 80.0f64)
            .powi(4);
        let (left, right) = (
            slope(h * (-1e-4f64).exp(), 1e-6),
            slope(h * (1e-4f64).exp(), 1e-6),
        );
        assert!(
            (left.1 - right.1).abs() < 0.1 * left.1.abs().max(1e-3),
            "drag slope jumps at h/b {h}: {left:?} {right:?}"
        );
        assert!(
            (left.0 - right.0).abs() < 0.1 * left.0.abs().max(1e-3),
            "lift slope jumps at h/b {h}: {left:?} {right:?}"
        );
    }
}

/// The baseline at 8 ft-lbf with each model. Ground effect acts only in the last feet of a
/// 1,359 ft glide, so the models differ by little; both lengthen the flight against no ground
/// effect (less induced drag; the lifting line also adds lift).
#[test]
fn baseline_with_each_ground_effect_model() {
    let g = glidersim::load(&common::repo().join("scenarios/baseline.json")).unwrap();
    let fly = |ground_effect: bool, ground_model: GroundEffectModel| {
        let o = FlightOptions {
            ground_effect,
            ground_model,
            ..Default::default()
        };
        glidersim::competition_flight(&g, 8.0, &o)
            .unwrap()
            .1
            .range_ft
    };
    let none = fly(false, GroundEffectModel::LiftingLine);
    let ll = fly(true, GroundEffectModel::LiftingLine);
    let mc = fly(true, GroundEffectModel::McCormick);
    eprintln!(
        "baseline at 8 ft-lbf: no ground effect {none:.3} ft, McCormick {mc:.3} ft, lifting line {ll:.3} ft"
    );
    assert!(ll > none && mc > none, "{none} {mc} {ll}");
    // The lifting line reduces induced drag more than McCormick (0.59 against 0.72 at
    // h/b = 0.1) and adds lift (4%), so the glider floats further; measured 1,398.5 against
    // 1,358.9 ft (2.7%), 1,344.4 ft without ground effect.
    assert!(ll > mc, "{ll} vs {mc}");
    assert!((ll - none) / none < 0.05, "{ll} vs {none}");
}
