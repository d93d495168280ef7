//! The long search behind `scenarios/best-known-design.json`, the best design known for the
//! baseline's design space (issue 23's yardstick for the default `optimize`): three runs of
//! the optimizer's own differential evolution, with the launch energy held in [19.5, 20]
//! ft-lbf (the heavy class that takes the rule's full energy without stalling), each seeded
//! with the previous one's optimum. About 43,000 candidates, 7 to 14 minutes on two cores.
//!
//!     cargo run --release --example best_known_search -- OUTPUT.json

use std::path::Path;

use glidersim::design::{design_json, load_design};
use glidersim::tools::{
    differential_evolution, DeOptions, GliderProblem, OptimizeOptions, Outcome, Problem, Scored,
};

/// The glider problem with the energy variable's lower bound raised.
struct HeavyClass<'a> {
    problem: &'a GliderProblem,
    lowest_energy: f64,
}

impl Problem for HeavyClass<'_> {
    type Detail = Outcome;
    fn bounds(&self) -> Vec<(f64, f64)> {
        let mut b = self.problem.bounds();
        if let Some(energy) = b.last_mut() {
            energy.0 = self.lowest_energy;
        }
        b
    }
    fn evaluate(&self, x: &[f64]) -> Scored<Outcome> {
        self.problem.evaluate(x)
    }
}

fn main() {
    let output = std::env::args()
        .nth(1)
        .expect("usage: best_known_search OUTPUT.json");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let template = load_design(&root.join("scenarios/baseline-design.json")).unwrap();
    let problem = GliderProblem::new(template.clone(), OptimizeOptions::default()).unwrap();
    let heavy = HeavyClass {
        problem: &problem,
        lowest_energy: 19.5,
    };
    // (seed, population, generations, final population) of the three runs.
    let runs = [(1, 60, 70, 8), (7, 120, 250, 20), (11, 60, 150, 8)];
    let mut start = problem.encode(&template).unwrap();
    for (seed, population, generations, final_population) in runs {
        let de = DeOptions {
            seed,
            population,
            generations,
            final_population,
            initial: vec![start.clone()],
            ..Default::default()
        };
        let r = differential_evolution(&heavy, &de, &|| {}).unwrap();
        let mut x = r.best_x.clone();
        // The energy the best candidate flew at (its variable or 20 ft-lbf).
        *x.last_mut().unwrap() = r.best.detail.energy_ft_lbf;
        eprintln!(
            "seed {seed}, {population} x {generations}: {:.1} ft at {:.2} ft-lbf, {} candidates",
            r.best.objective, r.best.detail.energy_ft_lbf, r.evaluations
        );
        start = x;
    }
    let mut design = problem.design(&start);
    design.name = "best known design (examples/best_known_search.rs)".into();
    let text = serde_json::to_string_pretty(&design_json(&design)).unwrap();
    std::fs::write(&output, text + "\n").unwrap();
}
