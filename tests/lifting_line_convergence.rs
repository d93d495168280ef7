//! Grid convergence as a property (issue 22 item 3): every derivative of the course file
//! changes by less than 0.5% (trim alpha by less than 0.05 deg) from the default element count
//! to 8 times it, on straight, tapered and twisted, swept, cranked, flat (no dihedral) and
//! high-aspect-ratio gliders (the designs of `tests/data/machupx/`).
//!
//! The relative change is taken against `max(|value|, floor)`: terms that are zero by symmetry or
//! nearly so (CS_pbar, Cn_pbar, CD_L, ...) have no meaningful relative change; the floor is
//! 0.002 for the force and moment derivatives and the rate derivatives of the drag (the MachUpX
//! comparison's absolute floor; CD_qbar, CD_Lqbar and CD_L2qbar are 0.06-1 in magnitude where
//! they are not near zero), 1e-4 for the drag-polar terms, whose magnitudes are 1e-3 to 1e-2.
//!
//! The reference grid refines every count 8 times and the widest element of a swept main-wing
//! section ([`LiftingLineOptions`]' `swept_element_width`) 8 times. A high-aspect-ratio swept
//! wing (an optimum of the search, aspect ratio 69.5, in `tests/data`) needs that floor: with
//! the span rule alone its CL_qbar changed by 17% from 40 to 320, its trim alpha by 0.10 deg;
//! with it every term is within 0.08% of 8 times the resolution (5,100 elements, 8.7 GB, the
//! ignored test below), and the default run checks it against twice the resolution.
//!
//! The alpha_hat pair (downwash lag) is asserted like every other term: it changed by up to 12%
//! (high aspect ratio) from 20 elements while the tail in the wing's wake plane saw the wing's
//! legs one by one; with the near wake spread into a sheet ([`LiftingLineOptions`]'s
//! `near_wake_spread`) it changes by 0.30% at most. CD_L2qbar (-0.058 on the swept wing, whose
//! tail sits in the wing's wake plane at the fit's middle angle) changed by 1.08% while the
//! spread ended 2 node widths from the legs; with it reaching 5 widths (the near-wake module's
//! doc, `aero::near_wake`) it changed by 0.16%, and by 0.48% since the swept floor gives that
//! wing 49 elements (the tail's count then matters: 0.64 / 0.48 / 0.10% at 18 / 20 / 22 tail
//! elements, 0.19% from 26; README).

mod common;

use glidersim::aero::lifting_line::{
    Coefficients, CoreKernel, FlightCondition, LiftingLine, LiftingLineOptions, Reference,
    DEFAULT_ELEMENTS, DEFAULT_SWEPT_ELEMENT_WIDTH,
};
use glidersim::design::machupx::design_airspeed;
use glidersim::design::{
    derive_with, load_design, mass_properties, DerivativeSet, Design, DesignReport,
};

type Term = (&'static str, fn(&DerivativeSet) -> f64, f64);

/// Every aerodynamic entry of the course JSON and the floor of its relative change.
const TERMS: [Term; 27] = [
    ("CL0", |x| x.cl0, 0.002),
    ("CL_alpha", |x| x.cl_alpha, 0.002),
    ("CL_qbar", |x| x.cl_qbar, 0.002),
    ("CL_alpha_hat", |x| x.cl_alpha_hat, 0.002),
    ("CS_beta", |x| x.cs_beta, 0.002),
    ("CS_pbar", |x| x.cs_pbar, 0.002),
    ("CS_Lpbar", |x| x.cs_lpbar, 0.002),
    ("CS_rbar", |x| x.cs_rbar, 0.002),
    ("CD_L0", |x| x.cd_l0, 1e-4),
    ("CD_L", |x| x.cd_l, 1e-4),
    ("CD_L2", |x| x.cd_l2, 1e-4),
    ("CD_S2", |x| x.cd_s2, 0.002),
    ("CD_qbar", |x| x.cd_qbar, 0.002),
    ("CD_Lqbar", |x| x.cd_lqbar, 0.002),
    ("CD_L2qbar", |x| x.cd_l2qbar, 0.002),
    ("Cl_beta", |x| x.croll_beta, 0.002),
    ("Cl_pbar", |x| x.croll_pbar, 0.002),
    ("Cl_rbar", |x| x.croll_rbar, 0.002),
    ("Cl_Lrbar", |x| x.croll_lrbar, 0.002),
    ("Cm0", |x| x.cm0, 0.002),
    ("Cm_alpha", |x| x.cm_alpha, 0.002),
    ("Cm_qbar", |x| x.cm_qbar, 0.002),
    ("Cm_alpha_hat", |x| x.cm_alpha_hat, 0.002),
    ("Cn_beta", |x| x.cn_beta, 0.002),
    ("Cn_pbar", |x| x.cn_pbar, 0.002),
    ("Cn_Lpbar", |x| x.cn_lpbar, 0.002),
    ("Cn_rbar", |x| x.cn_rbar, 0.002),
];

fn design(case: &str) -> Design {
    let path = common::repo()
        .join("tests/data/machupx")
        .join(case)
        .join("design.json");
    load_design(&path).unwrap()
}

/// The derivation at `refine` times the count `n0` and `1 / refine` of the default widest
/// element of a swept main-wing section.
fn report(d: &Design, n0: usize, refine: usize) -> DesignReport {
    derive_with(
        d,
        LiftingLineOptions {
            elements_per_semispan: refine * n0,
            swept_element_width: DEFAULT_SWEPT_ELEMENT_WIDTH / refine as f64,
            ..Default::default()
        },
    )
    .unwrap()
}

/// Checks every term N0 -> 8 N0 (N0 the default count, or the environment's `N0`; trim alpha
/// < 0.05 deg); returns the failures.
fn check(case: &str) -> Vec<String> {
    check_design(case, &design(case), 8)
}

/// [`check`] of the design `d` against `refine` times the default grid.
fn check_design(case: &str, d: &Design, refine: usize) -> Vec<String> {
    let n0: usize = std::env::var("N0")
        .map(|x| x.parse().unwrap())
        .unwrap_or(DEFAULT_ELEMENTS);
    let (a, b) = (report(d, n0, 1), report(d, n0, refine));
    let mut failures = Vec::new();
    let mut worst = (0.0, "");
    for (name, f, floor) in TERMS {
        let (x, y) = (f(&a.derivatives), f(&b.derivatives));
        let rel = (x - y).abs() / y.abs().max(floor);
        println!("{case:24} {name:14} {x:12.6} {y:12.6} {:8.3}%", 100.0 * rel);
        if rel >= 0.005 {
            failures.push(format!("{case} {name}: {:.3}%", 100.0 * rel));
        }
        if rel > worst.0 {
            worst = (rel, name);
        }
    }
    let trim = (a.trim_alpha_deg.unwrap() - b.trim_alpha_deg.unwrap()).abs();
    println!(
        "{case}: worst {} {:.3}%, trim alpha {trim:.4} deg",
        worst.1,
        100.0 * worst.0
    );
    if trim >= 0.05 {
        failures.push(format!("{case}: trim alpha {trim} deg"));
    }
    failures
}

fn assert_converged(cases: &[&str]) {
    let only = std::env::var("CASES").unwrap_or_default();
    let cases: Vec<&str> = cases
        .iter()
        .copied()
        .filter(|c| only.is_empty() || only.split(',').any(|o| o == *c))
        .collect();
    let failures: Vec<String> = cases.iter().flat_map(|c| check(c)).collect();
    assert!(failures.is_empty(), "{failures:?}");
}

/// [`check_design`] of the high-aspect-ratio swept wing (the search's kind of design) against
/// `refine` times the default resolution.
fn assert_high_aspect_swept_converged(refine: usize) {
    let path = common::repo().join("tests/data/high-aspect-swept-design.json");
    let failures = check_design("high-aspect-swept", &load_design(&path).unwrap(), refine);
    assert!(failures.is_empty(), "{failures:?}");
}

/// The high-aspect-ratio swept wing against twice the default resolution.
#[test]
fn high_aspect_swept_wing_is_grid_converged() {
    assert_high_aspect_swept_converged(2);
}

/// The same against 8 times the default resolution (5,100 elements, 8.7 GB resident, about
/// 2.5 minutes here): `cargo test --release --test lifting_line_convergence -- --ignored`.
#[test]
#[ignore]
fn high_aspect_swept_wing_is_grid_converged_to_8x() {
    assert_high_aspect_swept_converged(8);
}

/// The swept and cranked wings (which did not converge before the general method) and the
/// baseline, in the default test run.
#[test]
fn swept_and_cranked_wings_are_grid_converged() {
    assert_converged(&["swept", "cranked", "baseline", "baseline-tail-lowered"]);
}

/// The other geometries: two-section and high-aspect-ratio wings, a flat wing with a tall fin
/// and a former optimum. At the former default of 20 per semispan (every surface alike, sections
/// by span share) nine terms failed here, up to 3.0% (the optimum's CS_Lpbar); `N0=20` runs it
/// at another count, `CASES=a,b` restricts the geometries.
#[test]
fn all_geometries_are_grid_converged() {
    assert_converged(&[
        "two-section-swept",
        "tapered-twisted",
        "flat-tall-fin",
        "high-aspect",
        "optimized",
    ]);
}

/// Thirteen variants of those geometries, each moving one part into or near another surface's
/// legs (`tests/data/grid-variants/`; they took part in choosing the core, the tail's count
/// and the fin's, so they are a wider test set, not a held-out one): the flat wing and one of
/// 1 deg dihedral with the fin root at x = -2.7 ft over the tail's chord (the fin's share:
/// 0.64-0.67% of the floor with the fin at the wing's count); the baseline's tail lowered 0.05 ft (body z down); the flat wing with a tall
/// fin with its fin 1.0 ft tall, 2.0 ft tall and swept 20 deg, its fin root 0.2 ft aft of the
/// tail's quarter chord (over the tail's root legs just behind their joints), its tail lowered
/// 0.02 ft (into the wing's legs' core), its wing tapered to 0.6 and swept 10 deg; the swept
/// wing swept 25 deg, its tail 0.3 ft further aft; the two-section swept wing's tail with 8 deg
/// of dihedral; and two more (`flatfin-tail-down05`, `-down15`) with that flat wing's tail 0.05
/// and 0.15 ft below the wing's wake plane (item 2's diagnostic distance on this glider). One
/// term exceeds the 0.5%, and the test holds it to that: the flat wing's CS_Lpbar (0.0017-0.0020,
/// below the 0.002 floor) with its tail 0.02 / 0.05 / 0.15 ft below the wing's wake plane,
/// 0.71 / 0.99 / 1.25% of the floor (1.4e-5 to 2.5e-5), set mostly by the wing's count in its
/// inner 0.5 ft, behind which the fin and tail sit (with 20 more elements in the wing's inner
/// 0.3 ft, the 0.02 ft case's wing at 40 is within 0.03% of the floor of the wing at 320, tail
/// and fin held; README, grid convergence); those tails break the join rule (off the tube
/// axis). At the
/// previous default (Scully's core at 0.05 chord, the tail at half the count) the fin over the
/// tail's legs was 1.34% and the tapered swept wing's CD_L2qbar 0.55% (README).
#[test]
fn variant_geometries_are_grid_converged() {
    const KNOWN: [&str; 3] = [
        "flatfin-tail-down05 CS_Lpbar",
        "flatfin-tail-down15 CS_Lpbar",
        "flatfin-tail-near-plane CS_Lpbar",
    ];
    let dir = common::repo().join("tests/data/grid-variants");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter_map(|f| f.strip_suffix(".json").map(str::to_string))
        .collect();
    names.sort();
    assert_eq!(names.len(), 13, "{names:?}");
    let only = std::env::var("CASES").unwrap_or_default();
    let mut failures: Vec<String> = Vec::new();
    for name in names
        .iter()
        .filter(|n| only.is_empty() || only.split(',').any(|o| o == n.as_str()))
    {
        let d = load_design(&dir.join(format!("{name}.json"))).unwrap();
        failures.extend(check_design(name, &d, 8));
    }
    let terms: Vec<&str> = failures
        .iter()
        .map(|f| f.split(':').next().unwrap())
        .collect();
    if only.is_empty() {
        assert_eq!(terms, KNOWN, "{failures:?}");
    } else {
        assert!(terms.iter().all(|t| KNOWN.contains(t)), "{failures:?}");
    }
}

/// `LiftingLine::solve_rate_pairs` (the loads along the solution's tangent in each rate, from
/// the linearized residual and the analytic derivative of the leg kernel) against exact solves
/// at each perturbed rate (a new matrix each), at three angles of attack: the central-difference
/// rate derivatives of all six coefficients agree within 2e-7 relative (floor 1e-3) with exact
/// central differences at a quarter of `derive`'s step (1e-4 in pbar, qbar, rbar). Measured:
/// 5.1e-8 there, 7.0e-7 at the full step, all on the qbar terms: the exact difference's own
/// O(h^2) truncation (14 times smaller at a quarter step, 16 for pure h^2), so the tangent is
/// the zero-step limit and a wrong term of the linearization (a dropped leg derivative, a
/// freestream sign) is an O(1) error. Cases: the baseline, the two-section swept wing (tail in the wing's wake
/// plane) and the shipped optimum, with Vatistas' core; the baseline with Scully's too (each
/// kernel has its own `dK/dh^2`: Scully's kernel with Vatistas' `dK/dh^2` failed this at
/// 9.7e-7).
#[test]
fn rate_pairs_match_exact_solves() {
    let coefficient = |k: &Coefficients, m: usize| k.as_array()[m];
    const STEP: f64 = 1e-4;
    const QUARTER: f64 = 0.25;
    let mut worst: f64 = 0.0;
    for (case, kernel) in [
        ("baseline", CoreKernel::Vatistas),
        ("two-section-swept", CoreKernel::Vatistas),
        ("optimized", CoreKernel::Vatistas),
        ("baseline", CoreKernel::Scully),
    ] {
        let d = design(case);
        let mass = mass_properties(&d).unwrap();
        let reference = Reference::from_main_wing(&d.surfaces).unwrap();
        let v = design_airspeed(&d).unwrap();
        let cg = mass.total.cg;
        let steps = [
            STEP * 2.0 * v / reference.span,
            STEP * 2.0 * v / reference.chord,
            STEP * 2.0 * v / reference.span,
        ];
        let options = LiftingLineOptions {
            core_kernel: kernel,
            ..Default::default()
        };
        let mut ll = LiftingLine::new(&d.surfaces, options).unwrap();
        for alpha in [-5.0f64, 0.0, 5.0] {
            let cond = FlightCondition {
                airspeed: v,
                alpha: alpha.to_radians(),
                beta: 0.0,
                rates: [0.0; 3],
                density: d.density,
                reference_point: [cg.x, cg.y, cg.z],
                reference,
                ground: None,
            };
            let (_, pairs) = ll.solve_rate_pairs(&cond, steps).unwrap();
            for (k, pair) in pairs.iter().enumerate() {
                let mut exact = |sign: f64| {
                    let mut c = cond;
                    c.rates[k] = sign * QUARTER * steps[k];
                    ll.solve(&c).unwrap().coefficients
                };
                let (plus, minus) = (exact(1.0), exact(-1.0));
                for m in 0..6 {
                    let want =
                        (coefficient(&plus, m) - coefficient(&minus, m)) / (2.0 * QUARTER * STEP);
                    let got = (coefficient(&pair[0].coefficients, m)
                        - coefficient(&pair[1].coefficients, m))
                        / (2.0 * STEP);
                    let rel = (got - want).abs() / want.abs().max(1e-3);
                    worst = worst.max(rel);
                    assert!(
                        rel < 2e-7,
                        "{case} alpha {alpha} axis {k} coefficient {m}: {got} vs {want} ({rel:e})"
                    );
                }
            }
        }
    }
    println!("worst relative change of a rate derivative: {worst:e}");
}

/// `LiftingLine::solve_near` (each perturbed state on its own exact matrix, started from the
/// base solution and factorization) gives the solutions of `LiftingLine::solve` to the Newton
/// tolerance: every coefficient at derive's +-0.5 deg states (and at +-5 deg sideslip) within
/// 1e-9 relative (floor 1e-6; measured 2.4e-11), on the baseline, the two-section swept wing and
/// the flat wing with a tall fin.
#[test]
fn solve_near_matches_cold_solves() {
    let coefficient = |k: &Coefficients, m: usize| {
        [
            k.lift,
            k.drag,
            k.side,
            k.roll,
            k.pitch,
            k.yaw,
            k.induced_drag,
        ][m]
    };
    let mut worst: f64 = 0.0;
    for case in ["baseline", "two-section-swept", "flat-tall-fin"] {
        let d = design(case);
        let mass = mass_properties(&d).unwrap();
        let reference = Reference::from_main_wing(&d.surfaces).unwrap();
        let cg = mass.total.cg;
        let at = |alpha_deg: f64, beta_deg: f64| FlightCondition {
            airspeed: design_airspeed(&d).unwrap(),
            alpha: alpha_deg.to_radians(),
            beta: beta_deg.to_radians(),
            rates: [0.0; 3],
            density: d.density,
            reference_point: [cg.x, cg.y, cg.z],
            reference,
            ground: None,
        };
        let near = [
            at(0.5, 0.0),
            at(-0.5, 0.0),
            at(0.0, 0.5),
            at(0.0, -0.5),
            at(0.0, 5.0),
            at(0.0, -5.0),
        ];
        let mut ll = LiftingLine::new(&d.surfaces, LiftingLineOptions::default()).unwrap();
        let (_, warm) = ll.solve_near(&at(0.0, 0.0), &near).unwrap();
        let mut cold = LiftingLine::new(&d.surfaces, LiftingLineOptions::default()).unwrap();
        for (c, w) in near.iter().zip(&warm) {
            let s = cold.solve(c).unwrap();
            println!(
                "{case:20} alpha {:6.3} beta {:6.3}: iterations warm {} cold {}",
                c.alpha.to_degrees(),
                c.beta.to_degrees(),
                w.iterations,
                s.iterations
            );
            for m in 0..7 {
                let (got, want) = (
                    coefficient(&w.coefficients, m),
                    coefficient(&s.coefficients, m),
                );
                let rel = (got - want).abs() / want.abs().max(1e-6);
                worst = worst.max(rel);
                assert!(rel < 1e-9, "{case} {c:?} coefficient {m}: {got} vs {want}");
            }
        }
    }
    println!("worst relative difference: {worst:e}");
}

/// The mirror symmetry of the influence builds ([`LiftingLineOptions`]'s `mirror_symmetry`)
/// changes no derivative beyond rounding: on every geometry of the MachUpX set at the default
/// grid, every term of the course file with and without it agrees within 1e-9 relative (floors
/// as in `check`; measured 1.6e-11) and trim alpha within 1e-9 deg. The matrices agree to
/// rounding (the unit test `mirrored_columns_are_the_computed_ones`); the rate terms divide
/// solutions that meet the Newton tolerance 1e-12 by the rate step 2e-4, hence a bound above
/// rounding.
#[test]
fn mirror_symmetry_changes_no_derivative() {
    let mut worst: f64 = 0.0;
    for case in [
        "baseline",
        "baseline-tail-lowered",
        "swept",
        "cranked",
        "tapered-twisted",
        "two-section-swept",
        "flat-tall-fin",
        "high-aspect",
        "optimized",
    ] {
        let at = |mirror: bool| {
            let o = LiftingLineOptions {
                mirror_symmetry: mirror,
                ..Default::default()
            };
            derive_with(&design(case), o).unwrap()
        };
        let (a, b) = (at(true), at(false));
        for (name, f, floor) in TERMS {
            let (x, y) = (f(&a.derivatives), f(&b.derivatives));
            let floor = if floor < 0.0 { 0.002 } else { floor };
            let rel = (x - y).abs() / y.abs().max(floor);
            worst = worst.max(rel);
            assert!(
                rel < 1e-9,
                "{case} {name}: {x} with, {y} without the mirror"
            );
        }
        let trim = (a.trim_alpha_deg.unwrap() - b.trim_alpha_deg.unwrap()).abs();
        assert!(trim < 1e-9, "{case}: trim alpha {trim} deg");
    }
    println!("worst relative difference with and without the mirror: {worst:e}");
}

/// The near wake changes the coarse grid, not the answer it converges to: at 8 times the
/// default count, with and without the spread, every term agrees within 0.1% (floors as in
/// `check`; trim alpha within 0.005 deg) on the geometries where the tail or the fin sits in
/// another surface's legs. And at the default count it is what brings the tail's terms to
/// that answer: the high-aspect wing's alpha_hat pair at 20 elements is within a quarter of the
/// discrete legs' distance from the 160-element value (measured 0.15% against 12%).
#[test]
fn near_wake_spread_vanishes_with_refinement() {
    let at = |case: &str, n: usize, spread: bool| {
        let o = LiftingLineOptions {
            elements_per_semispan: n,
            near_wake_spread: spread,
            ..Default::default()
        };
        derive_with(&design(case), o).unwrap()
    };
    let n = 8 * DEFAULT_ELEMENTS;
    let mut reference = f64::NAN;
    for case in ["high-aspect", "two-section-swept", "baseline"] {
        let (a, b) = (at(case, n, true), at(case, n, false));
        if case == "high-aspect" {
            reference = a.derivatives.cl_alpha_hat;
        }
        for (name, f, floor) in TERMS {
            let (x, y) = (f(&a.derivatives), f(&b.derivatives));
            let floor = if floor < 0.0 { 0.002 } else { floor };
            let rel = (x - y).abs() / y.abs().max(floor);
            assert!(
                rel < 1e-3,
                "{case} {name}: {x} with, {y} without the spread"
            );
        }
        let trim = (a.trim_alpha_deg.unwrap() - b.trim_alpha_deg.unwrap()).abs();
        assert!(trim < 0.005, "{case}: trim alpha {trim} deg");
    }
    let spread = at("high-aspect", DEFAULT_ELEMENTS, true)
        .derivatives
        .cl_alpha_hat;
    let discrete = at("high-aspect", DEFAULT_ELEMENTS, false)
        .derivatives
        .cl_alpha_hat;
    assert!(
        (spread - reference).abs() < 0.25 * (discrete - reference).abs(),
        "CL_alpha_hat at 20: {spread} (near wake), {discrete} (discrete legs), at 160: {reference}"
    );
}

/// Eight geometries held out when first checked (made after the model was chosen, by someone
/// who had not seen the tuning; `tools/machupx/cases.py`): a flat-ish wing (1 deg) with its tail
/// and fin up 0.12 ft, a cranked wing with a swept, dihedral outer panel, a swept wing of
/// aspect ratio 32, a forward-swept inner panel, the baseline with tail dihedral and its fin
/// aft, three of them with the tail and fin out of the wing's wake plane. Worst term 0.21%.
#[test]
fn held_out_geometries_are_grid_converged() {
    assert_converged(&common::HELD_OUT_CASES);
}

/// Item 3 on other geometries (a held-out check): every design file `*.json` in the folder
/// `DESIGNS_DIR`, default grid against 8x, as the tests above. Prints the table; fails on any
/// term over the tolerance. `DESIGNS_DIR=dir cargo test --release --test
/// lifting_line_convergence -- --ignored --nocapture other_geometries_are_grid_converged`.
#[test]
#[ignore]
fn other_geometries_are_grid_converged() {
    let dir = std::path::PathBuf::from(std::env::var("DESIGNS_DIR").expect("DESIGNS_DIR"));
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let failures: Vec<String> = files
        .iter()
        .flat_map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            check_design(&name, &load_design(p).unwrap(), 8)
        })
        .collect();
    assert!(failures.is_empty(), "{failures:?}");
}
