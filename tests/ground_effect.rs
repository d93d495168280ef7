//! Ground effect from glidersim's own lifting line: the table the flights interpolate against
//! direct lifting-line solutions, its limits and smoothness, the universal table it is
//! interpolated from (against direct solves off and at its nodes, its convergence, the range it
//! gives), that it is built only when used, and the baseline flown with each model. (The lifting line's image system itself is checked against a Prandtl-Munk quadrature
//! of an elliptic loading and its image in tests/design_lifting_line.rs.)

mod common;

use glidersim::aero::lifting_line::{straight_wing_ground_effect, LiftingLineOptions};
use glidersim::model::ground_effect_universal::UniversalTable;
use glidersim::model::{
    node_ratios, GroundEffect, GroundEffectModel, GroundEffectTable, NodeRatios, TABLE_ELEMENTS,
};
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
    // h/b = 0.1) and adds lift (4%), so the glider floats further; measured 1,398.4 against
    // 1,358.9 ft (2.7%), 1,344.4 ft without ground effect.
    assert!(ll > mc, "{ll} vs {mc}");
    assert!((ll - none) / none < 0.05, "{ll} vs {none}");
}

/// Largest difference between two sets of node ratios.
fn max_difference(a: &NodeRatios, b: &NodeRatios) -> f64 {
    a.0.iter()
        .zip(&b.0)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The shipped universal table is the current lifting line's: at grid wings in the corners and
/// the middle of the grid its values are the direct solutions to the f32 rounding (6e-8 of
/// ratios below 1.2). This fails after a change to the lifting line: regenerate the table.
#[test]
fn shipped_universal_table_is_the_current_lifting_line() {
    let u = UniversalTable::shipped().expect(
        "src/model/ground_effect_ratios.bin does not fit the code: \
         cargo run --release --example ground_effect_table",
    );
    let g = u.grid;
    let (n, m) = (g.log_aspect_ratio.count - 1, g.sqrt_taper.count - 1);
    for (i, j) in [(0, 0), (0, m), (n, 0), (n, m), (n / 2, m / 2), (7, m)] {
        let (ar, taper) = (g.aspect_ratio(i), g.taper(j));
        let direct = node_ratios(ar, taper, g.elements).unwrap();
        let d = max_difference(&u.at_node(i, j), &direct);
        assert!(
            d < 2e-7,
            "aspect ratio {ar}, taper {taper}: shipped table differs from the lifting line by {d:e}; \
             regenerate it: cargo run --release --example ground_effect_table"
        );
    }
}

/// The Lebesgue function of the table's quadratic in alpha, sum_k |L_k(alpha_e)| over the
/// three fitted angles, at the effective (saturated) angle of `alpha_deg`: how much an error
/// in the node ratios can grow in the ratios at that angle (1 at the fitted angles, 7.6 at
/// 12 deg).
fn lebesgue(alpha_deg: f64) -> f64 {
    let (lo, hi, w) = (-2.0, 12.0, 4.0);
    let soft = |x: f64| x / (1.0 + x * x).sqrt();
    let a = if alpha_deg > hi {
        hi + w * soft((alpha_deg - hi) / w)
    } else if alpha_deg < lo {
        lo + w * soft((alpha_deg - lo) / w)
    } else {
        alpha_deg
    };
    let n = [0.5, 4.0, 8.0];
    (0..3)
        .map(|k| {
            (0..3)
                .filter(|&m| m != k)
                .map(|m| (a - n[m]) / (n[k] - n[m]))
                .product::<f64>()
                .abs()
        })
        .sum()
}

/// Wings off the grid's nodes (the course baseline, the shipped optimum, wings near the grid's
/// edges and between nodes in both coordinates): the interpolated node ratios against direct
/// lifting-line solves of the same wing, and the tables built from them at heights and angles
/// between the table's nodes and beyond its fitted angles (times the quadratic's
/// amplification [`lebesgue`], relative to ratios above 1). The interpolation must stay an order of magnitude below the
/// table's own interpolation in h/b and alpha (1e-3 above) and the lifting line's
/// discretization (12 against 20 elements: up to 8.7e-3 at the nodes): 3e-4 (measured
/// 1.8e-4 at worst, on a nearly pointed wing of aspect ratio 3.3). The grid's half (every other
/// node) must be worse by more than 4 (4-point Lagrange: the error falls as the spacing^4, 16;
/// measured 4.5 to 14 per wing).
#[test]
fn universal_table_matches_direct_solutions_off_its_nodes_and_converges() {
    let fine = UniversalTable::shipped().unwrap();
    let coarse = fine.coarsened().unwrap();
    let wings = [
        (12.0, 1.0),
        (28.62, 0.313),
        (3.3, 0.03),
        (55.0, 0.97),
        (6.3, 0.55),
        (18.7, 0.19),
        (69.2, 0.55),
        (110.0, 0.3),
    ];
    let (mut worst_fine, mut worst_coarse) = (0.0f64, 0.0f64);
    for (ar, taper) in wings {
        let direct = node_ratios(ar, taper, TABLE_ELEMENTS).unwrap();
        let (f, c) = (
            max_difference(&fine.node_ratios(ar, taper).unwrap(), &direct),
            max_difference(&coarse.node_ratios(ar, taper).unwrap(), &direct),
        );
        eprintln!(
            "aspect ratio {ar}, taper {taper}: node ratios within {f:.2e} (half grid {c:.2e})"
        );
        (worst_fine, worst_coarse) = (worst_fine.max(f), worst_coarse.max(c));
        let (t, d) = (
            GroundEffectTable::for_wing(ar, taper).unwrap(),
            GroundEffectTable::direct(ar, taper).unwrap(),
        );
        for alpha_deg in [-3.0, 0.0, 2.0, 5.5, 9.0, 14.0] {
            for h in [0.005, 0.013, 0.04, 0.11, 0.37, 1.3, 2.9, 3.5, 20.0] {
                let (a, b) = (t.ratios(h, alpha_deg * DEG), d.ratios(h, alpha_deg * DEG));
                // The node error times the quadratic's amplification at this angle, relative
                // to the ratio where it exceeds 1 (lift ratios up to 2 at h/b 0.01).
                let tol = 3e-4 * lebesgue(alpha_deg);
                let close = |x: f64, y: f64| (x - y).abs() < tol * y.max(1.0);
                assert!(
                    close(a.0, b.0) && close(a.1, b.1),
                    "AR {ar}, taper {taper}, alpha {alpha_deg}, h/b {h}: {a:?} vs {b:?}"
                );
            }
        }
    }
    assert!(worst_fine < 3e-4, "{worst_fine:e}");
    assert!(
        worst_coarse > 4.0 * worst_fine,
        "{worst_coarse:e} vs {worst_fine:e}"
    );
}

/// Outside the grid (aspect ratio below 3 or above 126.9, taper above 1) a wing's table is the
/// direct solution.
#[test]
fn wings_outside_the_universal_grid_are_solved_directly() {
    for (ar, taper) in [(2.5, 0.5), (150.0, 0.5), (12.0, 1.2)] {
        assert!(UniversalTable::shipped()
            .unwrap()
            .node_ratios(ar, taper)
            .is_none());
        assert_eq!(
            GroundEffectTable::for_wing(ar, taper).unwrap(),
            GroundEffectTable::direct(ar, taper).unwrap()
        );
    }
}

/// The baseline's range at 8 ft-lbf with its interpolated table against the same flight with
/// the direct table it replaces. The lifting-line ground effect adds 54 ft to the flight
/// against none, from ratios that depart from 1 by up to 0.4; an error below 3e-4 in them
/// moves the range by about 54 * 3e-4 / 0.4 = 0.04 ft: allowed 0.05 ft.
#[test]
fn baseline_range_with_the_universal_table_against_the_direct_one() {
    let g = glidersim::load(&common::repo().join("scenarios/baseline.json")).unwrap();
    let (ar, taper) = (g.aspect_ratio(), 1.0);
    let range = |table: GroundEffectTable| {
        let mut g = g.clone();
        g.aero.ground_effect = Some(GroundEffect::with_table(ar, taper, table));
        glidersim::competition_flight(&g, 8.0, &FlightOptions::default())
            .unwrap()
            .1
            .range_ft
    };
    let universal = range(GroundEffectTable::for_wing(ar, taper).unwrap());
    let direct = range(GroundEffectTable::direct(ar, taper).unwrap());
    let twelve = range(GroundEffectTable::from_node_ratios(
        &node_ratios(ar, taper, 12).unwrap(),
    ));
    eprintln!(
        "baseline at 8 ft-lbf: universal table {universal:.4} ft, direct {direct:.4} ft, \
         direct at 12 elements (the table before) {twelve:.4} ft"
    );
    assert!((universal - direct).abs() < 0.05, "{universal} vs {direct}");
}

/// The table is built only by a flight that uses it: not on reading, not by a flight with
/// ground effect off or McCormick's model; the first lifting-line flight builds it once for
/// every clone of the glider.
#[test]
fn the_table_is_built_only_when_a_flight_uses_it() {
    let g = glidersim::load(&common::repo().join("scenarios/baseline.json")).unwrap();
    let built = |g: &glidersim::Glider| g.aero.ground_effect.as_ref().unwrap().is_tabulated();
    assert!(!built(&g));
    let fly = |ground_effect, ground_model| {
        let o = FlightOptions {
            ground_effect,
            ground_model,
            ..Default::default()
        };
        glidersim::competition_flight(&g, 8.0, &o).unwrap();
    };
    fly(false, GroundEffectModel::LiftingLine);
    fly(true, GroundEffectModel::McCormick);
    assert!(!built(&g));
    let clone = g.clone();
    fly(true, GroundEffectModel::LiftingLine);
    assert!(built(&g) && built(&clone));
}
