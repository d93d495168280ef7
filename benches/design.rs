//! `glidersim design` on the three-surface course baseline: the whole derivative set (every
//! entry of the course JSON) against one lifting-line solve and the mass properties measured in
//! the same run. Run with `cargo bench --bench design`.

use std::path::Path;

use glidersim::design::{
    derive, derive_with, load_design, mass_properties, FlightCondition, LiftingLine,
    LiftingLineOptions, Reference,
};

fn main() {
    divan::main();
}

fn baseline() -> glidersim::design::Design {
    load_design(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline-design.json"))
        .unwrap()
}

/// Everything `glidersim design` computes: mass properties, rules, about 30 lifting-line
/// solves (the default grid: 40 elements per half of the wing, 26 per half of the tail, 56 on
/// the fin, 188 in all), fits, and the course JSON.
#[divan::bench]
fn derivative_set(b: divan::Bencher) {
    let d = baseline();
    b.bench(|| derive(divan::black_box(&d)).unwrap());
}

/// The baseline's derivative set under the default options changed by `change`.
fn derivative_set_with(b: divan::Bencher, change: impl Fn(&mut LiftingLineOptions)) {
    let d = baseline();
    let mut options = LiftingLineOptions::default();
    change(&mut options);
    b.bench(|| derive_with(divan::black_box(&d), options.clone()).unwrap());
}

/// The same at other element counts per semispan of the wing (the tail at 0.65 of it, the fin
/// at 1.4; 20 and 80: 94 and 376 in all).
#[divan::bench(args = [20, 80])]
fn derivative_set_elements(b: divan::Bencher, n: usize) {
    derivative_set_with(b, |o| o.elements_per_semispan = n);
}

/// The former default grid, 20 per half of every surface (100 in all), which measured 10 ms
/// here: the reference of the 20 ms budget, in the same run.
#[divan::bench]
fn derivative_set_former_grid(b: divan::Bencher) {
    derivative_set_with(b, |o| {
        o.elements_per_semispan = 20;
        o.tail_share = 1.0;
        o.fin_share = 1.0;
    });
}

/// The derivative set with the near wake off (discrete legs seen from every surface, as in
/// MachUpX): the baseline of the near wake's cost, in the same run.
#[divan::bench]
fn derivative_set_discrete_legs(b: divan::Bencher) {
    derivative_set_with(b, |o| o.near_wake_spread = false);
}

/// The derivative set with every influence column computed (no mirror symmetry): the baseline
/// of the mirror's saving, in the same run.
#[divan::bench]
fn derivative_set_without_mirror(b: divan::Bencher) {
    derivative_set_with(b, |o| o.mirror_symmetry = false);
}

/// One solve of the baseline at the design state, influence matrices already built: a cold
/// Newton solve each time (the airspeed cycles through 16 values, more than the solutions the
/// lifting line remembers, and the matrix depends only on the freestream's direction).
#[divan::bench]
fn one_lifting_line_solve(b: divan::Bencher) {
    let (mut ll, cond, _) = rate_setup();
    ll.solve(&cond).unwrap();
    let mut k = 0;
    b.bench_local(|| {
        k = (k + 1) % 16;
        let mut c = cond;
        c.airspeed *= 1.0 + 1e-3 * k as f64;
        ll.solve(divan::black_box(&c)).unwrap()
    });
}

/// The baseline's lifting line at the design state (no matrix built yet), its condition and
/// the rate steps of `derive` (1e-4 in pbar, qbar, rbar).
fn rate_setup() -> (LiftingLine, FlightCondition, [f64; 3]) {
    let d = baseline();
    let reference = Reference::from_main_wing(&d.surfaces).unwrap();
    let ll = LiftingLine::new(&d.surfaces, LiftingLineOptions::default()).unwrap();
    let v = 15.948;
    let cond = FlightCondition {
        airspeed: v,
        alpha: 0.0,
        beta: 0.0,
        rates: [0.0; 3],
        density: 0.0020482,
        reference_point: [-0.0569, 0.0, -0.1387],
        reference,
        ground: None,
    };
    let h = 1e-4 * 2.0 * v;
    (
        ll,
        cond,
        [h / reference.span, h / reference.chord, h / reference.span],
    )
}

/// The state and its six rate perturbations by exact solves: seven influence matrices and
/// seven factorizations (`derive` before `solve_rate_pairs`), from an empty cache.
#[divan::bench]
fn rate_pairs_exact(b: divan::Bencher) {
    let (ll, cond, steps) = rate_setup();
    b.with_inputs(|| ll.clone()).bench_local_values(|mut ll| {
        ll.solve(&cond).unwrap();
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut c = cond;
                c.rates[k] = sign * steps[k];
                ll.solve(&c).unwrap();
            }
        }
    });
}

/// The same seven states by `LiftingLine::solve_rate_pairs` (one matrix, one factorization of
/// the Newton Jacobian, the rate derivative's product with the circulation: the perturbed
/// states along the solution's tangent), from an empty cache.
#[divan::bench]
fn rate_pairs_linearized(b: divan::Bencher) {
    let (ll, cond, steps) = rate_setup();
    b.with_inputs(|| ll.clone())
        .bench_local_values(|mut ll| ll.solve_rate_pairs(&cond, steps).unwrap());
}

/// Mass properties of the five parts by the closed forms.
#[divan::bench]
fn mass_properties_only(b: divan::Bencher) {
    let d = baseline();
    b.bench(|| mass_properties(divan::black_box(&d)).unwrap());
}
