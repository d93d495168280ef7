//! The long search behind `scenarios/best-known-design.json`, the best design known for the
//! baseline's design space (issue 23's yardstick for the default `optimize`): the default
//! search (the `range` objective) from five seeds, then one larger run whose initial population
//! holds the five optima and the two designs the repository ships as the best so far (the
//! shipped optimum and the previous best known design, re-encoded), and a last one from its
//! population. About 40,000 candidates, 8 minutes on two cores.
//!
//! It found the former best known design (3,983.9 ft, now
//! `tests/data/former-best-known-design.json`). The present one (4,097.1 ft) came from a scratch
//! variant of the default search. Before the washer was balanced inside the margin limits
//! (`MARGIN_INSET`), this search from it ended at 3,800.2 ft: that design, re-encoded onto the
//! margin floor, came out 2.9e-15 below it and the evolution dropped it as infeasible (README,
//! "glidersim optimize"); not re-run since.
//!
//!     cargo run --release --example best_known_search -- OUTPUT.json

use std::path::Path;

use glidersim::design::{derive, design_json, load_design};
use glidersim::sim::FlightOptions;
use glidersim::tools::{
    differential_evolution, energy_search, DeOptions, GliderProblem, OptimizeOptions,
};

fn main() {
    let output = std::env::args()
        .nth(1)
        .expect("usage: best_known_search OUTPUT.json");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let template = load_design(&root.join("scenarios/baseline-design.json")).unwrap();
    let problem = GliderProblem::new(template.clone(), OptimizeOptions::default()).unwrap();
    let start = problem.encode(&template).unwrap();
    let mut starts = Vec::new();
    for seed in 1..=5 {
        let de = DeOptions {
            seed,
            initial: vec![start.clone()],
            ..Default::default()
        };
        let r = differential_evolution(&problem, &de, &|| {}).unwrap();
        eprintln!(
            "seed {seed}, default search: {:.1} ft at {:.4} ft-lbf, {} candidates",
            r.best.objective, r.best.detail.energy_ft_lbf, r.evaluations
        );
        starts.push(r.best_x);
    }
    // The best designs known so far, so that the yardstick never falls behind them.
    for file in [
        "scenarios/optimized-design.json",
        "scenarios/best-known-design.json",
    ] {
        let d = load_design(&root.join(file)).unwrap();
        starts.push(
            problem
                .encode(&d)
                .expect("a design of the baseline's space"),
        );
    }
    // (seed, population, generations, final population) of the runs from the seven starts.
    let mut best = Vec::new();
    for (seed, population, generations, final_population) in [(7, 100, 120, 16), (11, 60, 120, 8)] {
        let de = DeOptions {
            seed,
            population,
            generations,
            final_population,
            initial: starts.clone(),
            ..Default::default()
        };
        let r = differential_evolution(&problem, &de, &|| {}).unwrap();
        eprintln!(
            "seed {seed}, {population} x {generations} (from the seven starts, then from the last population): {:.1} ft at {:.4} ft-lbf, {} candidates",
            r.best.objective, r.best.detail.energy_ft_lbf, r.evaluations
        );
        starts = r.population.clone();
        best = r.best_x;
    }
    let mut design = problem.design(&best);
    // Its launch energy as `optimize` writes one: the best energy below the cliff to 0.01
    // ft-lbf with the default integrator.
    let glider = derive(&design).unwrap().glider(&design.file).unwrap();
    let choice = energy_search(&glider, 0.0, 0.01, &FlightOptions::default()).unwrap();
    eprintln!(
        "written: {:.1} ft at {:.4} ft-lbf",
        choice.range_ft, choice.energy_ft_lbf
    );
    design.launch_energy = Some(choice.energy_ft_lbf);
    design.name = "best known design (examples/best_known_search.rs)".into();
    let text = serde_json::to_string_pretty(&design_json(&design)).unwrap();
    std::fs::write(&output, text + "\n").unwrap();
}
