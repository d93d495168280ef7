//! `glidersim design` on the three-surface course baseline: the whole derivative set (every
//! entry of the course JSON) against one lifting-line solve and the mass properties measured in
//! the same run. Run with `cargo bench --bench design`.

use std::path::Path;

use glidersim::design::{
    derive, load_design, mass_properties, FlightCondition, LiftingLine, LiftingLineOptions,
    Reference,
};

fn main() {
    divan::main();
}

fn baseline() -> glidersim::design::Design {
    load_design(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline-design.json"))
        .unwrap()
}

/// Everything `glidersim design` computes: mass properties, rules, about 30 lifting-line
/// solves (20 elements per semispan, 100 in all), fits, and the course JSON.
#[divan::bench]
fn derivative_set(b: divan::Bencher) {
    let d = baseline();
    b.bench(|| derive(divan::black_box(&d)).unwrap());
}

/// One solve of the baseline at the design state, influence matrices already built.
#[divan::bench]
fn one_lifting_line_solve(b: divan::Bencher) {
    let d = baseline();
    let reference = Reference::from_main_wing(&d.surfaces).unwrap();
    let mut ll = LiftingLine::new(&d.surfaces, LiftingLineOptions::default()).unwrap();
    let cond = FlightCondition {
        airspeed: 15.948,
        alpha: 0.0,
        beta: 0.0,
        rates: [0.0; 3],
        density: 0.0020482,
        reference_point: [-0.0569, 0.0, -0.1387],
        reference,
        ground: None,
    };
    ll.solve(&cond).unwrap();
    b.bench_local(|| ll.solve(divan::black_box(&cond)).unwrap());
}

/// Mass properties of the five parts by the closed forms.
#[divan::bench]
fn mass_properties_only(b: divan::Bencher) {
    let d = baseline();
    b.bench(|| mass_properties(divan::black_box(&d)).unwrap());
}
