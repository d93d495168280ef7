//! Quality and throughput of the optimizer: the default search from 5 seeds (best range found
//! against wall time, a convergence table on stderr), the candidate evaluation (rules,
//! derivatives, modes, energy choice, competition flight) on 2 threads, and the split between
//! the lifting line and the flights. Run with `cargo bench --bench optimize`; each seed's
//! share is of `scenarios/best-known-design.json`'s range in the same build.

use std::path::Path;

use glidersim::design::{derive_with, load_design, LiftingLineOptions};
use glidersim::sim::{competition_flight, FlightOptions, Method};
use glidersim::tools::{
    differential_evolution, energy_search, optimize, DeOptions, GliderProblem, Grid, Objective,
    OptimizeOptions, Problem,
};

fn main() {
    divan::main();
}

fn problem(objective: Objective) -> (GliderProblem, Vec<Vec<f64>>) {
    let d =
        load_design(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline-design.json"))
            .unwrap();
    let p = GliderProblem::new(
        d.clone(),
        OptimizeOptions {
            objective,
            ..Default::default()
        },
    )
    .unwrap();
    // 64 candidates around the baseline (a generation of a run that has found the feasible
    // region): the baseline plus DE-style perturbations, all in the bounds.
    let x0 = p.encode(&d).unwrap();
    let bounds = p.bounds();
    let mut rng = glidersim::model::SplitMix64::new(5);
    let xs = (0..CANDIDATES)
        .map(|_| {
            x0.iter()
                .zip(&bounds)
                .map(|(x, (a, b))| (x + 0.05 * (b - a) * (rng.uniform() - 0.5)).clamp(*a, *b))
                .collect()
        })
        .collect();
    (p, xs)
}

const CANDIDATES: usize = 64;

/// 64 candidates near the baseline, energy a design variable (one flight each), 2 threads.
#[divan::bench(args = ["range", "best-energy"], sample_count = 5)]
fn candidates(b: divan::Bencher, objective: &str) {
    let obj = match objective {
        "range" => Objective::Range,
        _ => Objective::Backoff {
            backoff_ft_lbf: 0.0,
        },
    };
    let (p, xs) = problem(obj);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    b.counter(divan::counter::ItemsCount::new(CANDIDATES))
        .bench(|| {
            pool.install(|| {
                use rayon::prelude::*;
                xs.par_iter().map(|x| p.evaluate(x).objective).sum::<f64>()
            })
        });
}

/// The default search (`glidersim optimize scenarios/baseline-design.json -s SEED`) on 2
/// threads, one run per seed. Prints the convergence table: the best range (search objective:
/// the default grid, Dop853 rtol 1e-6 at the energy variable) reached by each wall time, the
/// final optimum's range as `fly` gives it, candidates and candidates/s, and the load average.
#[divan::bench(args = [1, 2, 3, 4, 5], sample_count = 1, sample_size = 1)]
fn default_search(b: divan::Bencher, seed: u64) {
    let d =
        load_design(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/baseline-design.json"))
            .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let opts = OptimizeOptions {
        de: DeOptions {
            seed,
            ..Default::default()
        },
        ..Default::default()
    };
    let best_known = Some(best_known_range());
    b.bench(|| {
        let r = pool.install(|| optimize(&d, &opts, &|| {})).unwrap();
        let at = |t: f64| {
            r.history
                .iter()
                .filter(|h| h.elapsed_s <= t && h.best_violation == 0.0)
                .map(|h| h.best_objective)
                .fold(f64::NAN, f64::max)
        };
        let last = r.history.last().unwrap();
        let fly = r.optimum.at_launch_energy.map(|e| e.range_ft).unwrap_or(f64::NAN);
        let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
        let share = |x: f64| {
            best_known
                .map(|k| format!(" ({:.1}%)", 100.0 * x / k))
                .unwrap_or_default()
        };
        eprintln!(
            "seed {seed}: best by 10 s {:.1}, 20 s {:.1}, 30 s {:.1}, 45 s {:.1}, 60 s {:.1}; final {:.1} ft{} at {:.1} s, fly {:.1} ft{} at {:.3} ft-lbf; {} candidates, {:.1}/s; load {}",
            at(10.0),
            at(20.0),
            at(30.0),
            at(45.0),
            at(60.0),
            last.best_objective,
            share(last.best_objective),
            last.elapsed_s,
            fly,
            share(fly),
            r.design.launch_energy.unwrap_or(f64::NAN),
            r.evaluations,
            r.evaluations as f64 / last.elapsed_s,
            load.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
        );
        r.evaluations
    });
}

/// The range of `scenarios/best-known-design.json` in this build: derived at `design`'s grid
/// and flown at its launch energy as `fly` flies it (the yardstick of each seed's share).
fn best_known_range() -> f64 {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let d = load_design(&root.join("scenarios/best-known-design.json")).unwrap();
    let g = derive_with(&d, LiftingLineOptions::default())
        .unwrap()
        .glider(&d.file)
        .unwrap();
    let e = d.launch_energy.expect("the file names its energy");
    let range = competition_flight(&g, e, &FlightOptions::default())
        .unwrap()
        .1
        .range_ft;
    eprintln!("best known design: {range:.1} ft at {e:.3} ft-lbf");
    range
}

/// The lifting-line part of one candidate: the derivatives at the search's grid.
#[divan::bench(sample_count = 20)]
fn derivatives_search_grid(b: divan::Bencher) {
    let (p, _) = problem(Objective::Range);
    let d = p.design(&p.encode(&p.template).unwrap());
    let grid = p.grid(Grid::Search);
    b.bench(|| derive_with(&d, grid.clone()).unwrap().derivatives.cl0);
}

/// The course JSON of the template candidate at the search's grid.
fn search_course_json() -> String {
    let (p, _) = problem(Objective::Range);
    let d = p.design(&p.encode(&p.template).unwrap());
    let r = derive_with(&d, p.grid(Grid::Search)).unwrap();
    r.course.to_json_text()
}

fn search_glider() -> glidersim::Glider {
    glidersim::model::parse(&search_course_json(), Path::new("b.json")).unwrap()
}

fn search_flight() -> FlightOptions {
    FlightOptions {
        method: Method::Dop853 {
            rtol: 1e-6,
            atol: 1e-6,
        },
        ..Default::default()
    }
}

/// The flight part of a `range` candidate: one competition flight (Dop853 rtol 1e-6).
#[divan::bench(sample_count = 20)]
fn one_flight(b: divan::Bencher) {
    let g = search_glider();
    b.bench(|| {
        competition_flight(&g, 8.0, &search_flight())
            .unwrap()
            .1
            .range_ft
    });
}

/// A flown `range` candidate from its course JSON: reading it (where the lifting-line
/// ground effect of its wing is set up) and one competition flight.
#[divan::bench(sample_count = 20)]
fn read_and_fly(b: divan::Bencher) {
    let text = search_course_json();
    b.bench(|| {
        let g = glidersim::model::parse(divan::black_box(&text), Path::new("b.json")).unwrap();
        competition_flight(&g, 8.0, &search_flight())
            .unwrap()
            .1
            .range_ft
    });
}

/// The flight part of a `best-energy` candidate: the cliff bisection and golden search.
#[divan::bench(sample_count = 10)]
fn energy_choice(b: divan::Bencher) {
    let g = search_glider();
    b.bench(|| {
        energy_search(&g, 0.0, 0.05, &search_flight())
            .unwrap()
            .range_ft
    });
}

/// A whole small run: 16 x 8 generations (144 candidates), 2 threads.
#[divan::bench(sample_count = 3)]
fn small_run(b: divan::Bencher) {
    let (p, _) = problem(Objective::Range);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let opts = DeOptions {
        population: 16,
        generations: 8,
        initial: vec![p.encode(&p.template).unwrap()],
        ..Default::default()
    };
    b.counter(divan::counter::ItemsCount::new(144usize))
        .bench(|| {
            pool.install(|| {
                differential_evolution(&p, &opts, &|| {})
                    .unwrap()
                    .best
                    .objective
            })
        });
}
