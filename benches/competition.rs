//! Throughput of the competition tools: Monte Carlo flights through gusts on 1 and 2 threads,
//! and the launch-energy sweep. Run with `cargo bench --bench competition`.

use std::path::Path;

use glidersim::sim::FlightOptions;
use glidersim::sim::Method;
use glidersim::tools::{montecarlo, sweep};

fn main() {
    divan::main();
}

fn baseline() -> glidersim::model::Glider {
    glidersim::model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline.json"))
        .unwrap()
}

const RUNS: usize = 400;

/// 400 baseline flights at 20 ft-lbf through 2 ft/s gusts (Dop853, rtol 1e-7, the CLI default).
#[divan::bench(args = [1, 2], sample_count = 10)]
fn montecarlo_flights(b: divan::Bencher, threads: usize) {
    let g = baseline();
    let opts = FlightOptions {
        method: Method::Dop853 {
            rtol: 1e-7,
            atol: 1e-7,
        },
        ..Default::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    b.counter(divan::counter::ItemsCount::new(RUNS)).bench(|| {
        pool.install(|| {
            montecarlo(&g, 20.0, RUNS, 1, &opts, &|| {})
                .unwrap()
                .range_ft
                .mean
        })
    });
}

/// The default sweep grid (0.5 to 20 ft-lbf by 0.5, refined to 1e-4 ft-lbf) on 2 threads.
#[divan::bench(sample_count = 5)]
fn sweep_baseline(b: divan::Bencher) {
    let g = baseline();
    let opts = FlightOptions::default();
    let flights = sweep(&g, (0.5, 20.0, 0.5), 1e-4, &opts).unwrap().flights;
    b.counter(divan::counter::ItemsCount::new(flights))
        .bench(|| {
            sweep(&g, (0.5, 20.0, 0.5), 1e-4, &opts)
                .unwrap()
                .best
                .range_ft
        });
}
