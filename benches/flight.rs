//! Benchmarks of the flight core: one right-hand-side evaluation and whole baseline
//! competition flights at 20 ft-lbf. Run with `cargo bench --bench flight`.

use std::path::Path;

use glidersim::sim::Method;
use glidersim::sim::{competition_start, launch_airspeed};
use glidersim::sim::{fly, rigid_body, FlightOptions};
use glidersim::sim::{initial_state, State};

fn main() {
    divan::main();
}

fn baseline() -> glidersim::model::Glider {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline.json");
    glidersim::model::load(&path).unwrap()
}

fn start_state(g: &glidersim::model::Glider) -> glidersim::model::InitialState {
    competition_start(
        g,
        launch_airspeed(20.0, g.mass.weight, glidersim::G_STANDARD),
    )
}

/// One evaluation of the equations of motion (aerodynamics, atmosphere, rigid body).
#[divan::bench]
fn rhs_evaluation(b: divan::Bencher) {
    let g = baseline();
    let model = rigid_body(&g, &FlightOptions::default());
    let mut y: State = initial_state(&start_state(&g));
    y[glidersim::sim::idx::W] = 1.0;
    y[glidersim::sim::idx::Q] = 0.1;
    b.bench(|| model.derivative(0.0, divan::black_box(&y)));
}

/// The whole baseline competition flight, launch to located ground contact.
#[divan::bench(args = ["dop853 1e-6", "dop853 1e-9", "dopri5 1e-8", "rk4 0.01"])]
fn baseline_flight(b: divan::Bencher, method: &str) {
    let g = baseline();
    let start = start_state(&g);
    let (name, x) = method.split_once(' ').unwrap();
    let x: f64 = x.parse().unwrap();
    let method = match name {
        "dop853" => Method::Dop853 { rtol: x, atol: x },
        "dopri5" => Method::Dopri5 { rtol: x, atol: x },
        _ => Method::Rk4 { dt: x },
    };
    let opts = FlightOptions {
        method,
        ..Default::default()
    };
    b.bench(|| {
        fly(&g, divan::black_box(&start), &opts)
            .unwrap()
            .solution
            .stats
    });
}

/// Flight options with the ground-effect model named "none", "mccormick" or "lifting-line".
fn ground_effect_options(model: &str) -> FlightOptions {
    use glidersim::model::GroundEffectModel;
    FlightOptions {
        ground_effect: model != "none",
        ground_model: if model == "mccormick" {
            GroundEffectModel::McCormick
        } else {
            GroundEffectModel::LiftingLine
        },
        ..Default::default()
    }
}

/// One evaluation in ground effect (CG 1 ft above the ground, h/b = 0.11) with each
/// ground-effect model, and with none: the cost of the lifting-line table's interpolation.
#[divan::bench(args = ["none", "mccormick", "lifting-line"])]
fn rhs_in_ground_effect(b: divan::Bencher, model: &str) {
    let g = baseline();
    let opts = ground_effect_options(model);
    let body = rigid_body(&g, &opts);
    let mut y: State = initial_state(&start_state(&g));
    y[glidersim::sim::idx::Z] = -(g.simulation.ground_altitude + 1.0);
    y[glidersim::sim::idx::W] = 1.0;
    y[glidersim::sim::idx::Q] = 0.1;
    b.bench(|| body.derivative(0.0, divan::black_box(&y)));
}

/// Reading the course baseline (its lifting-line ground-effect table is built later, by the
/// first flight that uses it).
#[divan::bench]
fn read_glider_file(b: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline.json");
    let text = std::fs::read_to_string(&path).unwrap();
    b.bench(|| glidersim::model::parse(divan::black_box(&text), &path).unwrap());
}

/// The same file with ground effect off: reading without the table.
#[divan::bench]
fn read_glider_file_without_ground_effect(b: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline.json");
    let text = std::fs::read_to_string(&path).unwrap().replace(
        "\"use_ground_effect\": true",
        "\"use_ground_effect\": false",
    );
    b.bench(|| glidersim::model::parse(divan::black_box(&text), &path).unwrap());
}

/// The baseline competition flight at 8 ft-lbf (about 85 s, the last seconds in ground
/// effect) with each ground-effect model: what the interpolation costs a whole flight.
#[divan::bench(args = ["none", "mccormick", "lifting-line"])]
fn flight_8ftlbf_ground_effect(b: divan::Bencher, model: &str) {
    let g = baseline();
    let opts = ground_effect_options(model);
    b.bench(|| {
        glidersim::competition_flight(&g, 8.0, &opts)
            .unwrap()
            .1
            .steps
    });
}

/// What `glidersim fly scenarios/baseline.json` does besides printing: read the file and fly
/// one competition flight (20 ft-lbf, the file gives no energy: a loop and about 104 ft; and
/// 8 ft-lbf, the 1,399 ft glide), with the lifting-line ground effect and without
/// (`--no-ground-effect`). Issue 22 item 7 asks for a ratio of at most 1.5.
#[divan::bench(args = ["20 lifting-line", "20 none", "8 lifting-line", "8 none"])]
fn read_and_fly(b: divan::Bencher, case: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let (energy, model) = case.split_once(' ').unwrap();
    let energy: f64 = energy.parse().unwrap();
    let opts = ground_effect_options(model);
    b.bench(|| {
        let g = glidersim::model::parse(divan::black_box(&text), &path).unwrap();
        glidersim::competition_flight(&g, energy, &opts)
            .unwrap()
            .1
            .range_ft
    });
}

/// The lifting-line ground-effect ratios alone, at h/b = 0.11 and 2 deg.
#[divan::bench]
fn ground_effect_ratios(b: divan::Bencher) {
    let t = glidersim::model::GroundEffectTable::new(9.0, 6.75, 1.0).unwrap();
    b.bench(|| t.ratios(divan::black_box(0.11), divan::black_box(0.035)));
}
