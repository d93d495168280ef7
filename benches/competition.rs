//! Throughput of the competition tools: Monte Carlo flights through gusts on 1 and 2 threads,
//! the gusty competition-energy flight against the calm one of the same glider (the baseline
//! of the same run), 10,000 gusty flights of `baseline-10ftlbf.json` on 2 threads, and the
//! launch-energy sweep. Run with `cargo bench --bench competition`.

use std::path::Path;

use glidersim::sim::FlightOptions;
use glidersim::tools::{flight_at, gust_flight, montecarlo, run_seed, sweep, MONTECARLO_METHOD};

fn main() {
    divan::main();
}

fn scenario(name: &str) -> glidersim::model::Glider {
    glidersim::model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

fn mc_opts() -> FlightOptions {
    FlightOptions {
        method: MONTECARLO_METHOD,
        ..Default::default()
    }
}

/// A rayon pool of `threads` workers.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

const RUNS: usize = 400;

/// 400 baseline flights at 20 ft-lbf through 2 ft/s gusts (Dop853 at the Monte Carlo default).
#[divan::bench(args = [1, 2], sample_count = 10)]
fn montecarlo_flights(b: divan::Bencher, threads: usize) {
    let g = scenario("baseline.json");
    let opts = mc_opts();
    let pool = pool(threads);
    b.counter(divan::counter::ItemsCount::new(RUNS)).bench(|| {
        pool.install(|| {
            montecarlo(&g, 20.0, RUNS, 1, &opts, &|| {})
                .unwrap()
                .range_ft
                .mean
        })
    });
}

/// Flights per sample of the single-flight benchmarks (seeds 0..N of Monte Carlo seed 1).
const FLIGHTS: usize = 100;

/// Baseline of the ratio: the calm competition flight of `baseline-10ftlbf.json` at its 9.9
/// ft-lbf (an 87 s glide), with the Monte Carlo's integrator, one thread.
#[divan::bench(sample_count = 10)]
fn calm_flight_10ftlbf(b: divan::Bencher) {
    let g = scenario("baseline-10ftlbf.json");
    let opts = mc_opts();
    b.counter(divan::counter::ItemsCount::new(FLIGHTS))
        .bench(|| {
            (0..FLIGHTS)
                .map(|_| flight_at(&g, 9.9, &opts).unwrap().range_ft)
                .sum::<f64>()
        });
}

/// The same launch through 2 ft/s gusts (about 50 s flights), one thread: the CPU cost of a
/// gusty Monte Carlo flight.
#[divan::bench(sample_count = 10)]
fn gusty_flight_10ftlbf(b: divan::Bencher) {
    let g = scenario("baseline-10ftlbf.json");
    let opts = mc_opts();
    b.counter(divan::counter::ItemsCount::new(FLIGHTS))
        .bench(|| {
            (0..FLIGHTS)
                .map(|i| {
                    gust_flight(&g, 9.9, run_seed(1, i), &opts)
                        .unwrap()
                        .1
                        .range_ft
                })
                .sum::<f64>()
        });
}

/// 10,000 gusty flights of `baseline-10ftlbf.json` on 2 threads, as
/// `glidersim montecarlo scenarios/baseline-10ftlbf.json --runs 10000` flies them.
#[divan::bench(sample_count = 2, sample_size = 1)]
fn montecarlo_10000_gusty_10ftlbf(b: divan::Bencher) {
    let g = scenario("baseline-10ftlbf.json");
    let opts = mc_opts();
    let pool = pool(2);
    b.counter(divan::counter::ItemsCount::new(10_000usize))
        .bench(|| {
            pool.install(|| {
                montecarlo(&g, 9.9, 10_000, 1, &opts, &|| {})
                    .unwrap()
                    .range_ft
                    .mean
            })
        });
}

/// The default sweep grid (0.5 to 20 ft-lbf by 0.5, refined to 1e-4 ft-lbf, the cliff
/// bisected and the robust energy found) on 2 threads.
#[divan::bench(sample_count = 5)]
fn sweep_baseline(b: divan::Bencher) {
    let g = scenario("baseline.json");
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

/// Gust flights per sample of the long-glide pair below.
const LONG_RUNS: usize = 16;

/// The long glide of the tests (a former shipped optimum, 232 s calm at its 2.70 ft-lbf).
fn long_glide() -> glidersim::model::Glider {
    glidersim::model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/long-glide.json"),
    )
    .unwrap()
}

/// The Monte Carlo of the long glide (2 threads),
/// as the optimizer's gust objective flies it: fields first drawn to 1.25 times the calm
/// flight's time.
#[divan::bench(sample_count = 5)]
fn long_glide_montecarlo(b: divan::Bencher) {
    let g = long_glide();
    let e = g.launch_energy.unwrap();
    let opts = mc_opts();
    let pool = pool(2);
    b.counter(divan::counter::ItemsCount::new(LONG_RUNS))
        .bench(|| pool.install(|| montecarlo(&g, e, LONG_RUNS, 1, &opts, &|| {}).unwrap()));
}

/// Baseline of the ratio: the same 16 flights replayed one by one from their seeds (fields
/// first drawn to 128 s and every flight flown again with a longer one: what the Monte Carlo
/// did before its first horizon followed the calm flight), 2 threads.
#[divan::bench(sample_count = 5)]
fn long_glide_replays(b: divan::Bencher) {
    use rayon::prelude::*;
    let g = long_glide();
    let e = g.launch_energy.unwrap();
    let opts = mc_opts();
    let pool = pool(2);
    b.counter(divan::counter::ItemsCount::new(LONG_RUNS))
        .bench(|| {
            pool.install(|| {
                (0..LONG_RUNS)
                    .into_par_iter()
                    .map(|i| {
                        gust_flight(&g, e, run_seed(1, i), &opts)
                            .unwrap()
                            .1
                            .range_ft
                    })
                    .sum::<f64>()
            })
        });
}
