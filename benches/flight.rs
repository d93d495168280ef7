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
