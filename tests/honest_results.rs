//! Honest results and typed refusals of the library's run options: a sweep where nothing flies
//! clean recommends no energy, an optimization without a feasible design is an error that says
//! what blocked it, and options outside their domain (percentile 150, back-off NaN, bank limit
//! -1, density 1e-300) are refused with the parameter and the value, for every face (CLI,
//! Python) alike.

mod common;

use glidersim::design::load_design;
use glidersim::sim::FlightOptions;
use glidersim::tools::{
    self, energy_search, montecarlo_with, percentile, polar, sweep_with, sweep_with_budget,
    Objective, OptimizeOptions, PolarOptions, SweepOptions, MAX_RUNS,
};
use glidersim::{Error, Parameter};

fn out_of_range(e: Error, parameter: Parameter, value: &str) {
    match &e {
        Error::OutOfRange {
            parameter: p,
            value: v,
            allowed,
        } => {
            assert_eq!(*p, parameter, "{e}");
            assert_eq!(v, value, "{e}");
            assert!(allowed.contains("must"), "{e}");
        }
        other => panic!("{parameter:?} {value}: not out of range: {other}"),
    }
}

#[test]
fn a_sweep_where_every_energy_stalls_or_loops_recommends_none() {
    let g = common::glider(&common::baseline_value());
    let sw = sweep_with(
        &g,
        &SweepOptions {
            // The baseline's cliff is at about 10 ft-lbf: above it every launch loops.
            grid: (15.0, 20.0, 1.0),
            ..Default::default()
        },
        &FlightOptions::default(),
    )
    .unwrap();
    assert!(!sw.points.is_empty() && sw.points.iter().all(|p| !p.clean()));
    assert!(sw.robust.is_none(), "{:?}", sw.robust);
    let w = sw.warning.unwrap();
    assert!(
        w.contains("no energy flies clean") && w.contains("no robust energy"),
        "{w}"
    );
    // Where energies fly clean, the robust one is one of them.
    let sw = sweep_with(&g, &SweepOptions::default(), &FlightOptions::default()).unwrap();
    assert!(sw.robust.unwrap().clean());
}

#[test]
fn a_sweep_stops_at_its_evaluation_budget_with_an_error_that_says_so() {
    let g = common::glider(&common::baseline_value());
    let err = sweep_with_budget(
        &g,
        &SweepOptions::default(),
        &FlightOptions::default(),
        10_000,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("budget of 10000") && err.contains("stiff"),
        "{err}"
    );
    // The default budget leaves the baseline's sweep alone.
    const { assert!(tools::SWEEP_EVALUATION_BUDGET > 10_000_000) };
}

#[test]
fn montecarlo_options_outside_their_domain_are_refused() {
    let g = common::glider(&common::baseline_value());
    let opts = FlightOptions::default();
    for bank in [-1.0, 0.0, 180.0, f64::NAN] {
        out_of_range(
            montecarlo_with(&g, 8.0, 4, 1, bank, &opts, &|| {}).unwrap_err(),
            Parameter::BankLimit,
            &bank.to_string(),
        );
    }
    out_of_range(
        montecarlo_with(&g, 8.0, MAX_RUNS + 1, 1, 60.0, &opts, &|| {}).unwrap_err(),
        Parameter::Runs,
        &(MAX_RUNS + 1).to_string(),
    );
    // A sweep's gusty criterion is checked before any calm flight.
    let t0 = std::time::Instant::now();
    let e = sweep_with(
        &g,
        &SweepOptions {
            gust: Some(tools::GustCriterion {
                percentile: 150.0,
                runs: 10,
                seed: 1,
                method: tools::MONTECARLO_METHOD,
            }),
            ..Default::default()
        },
        &opts,
    )
    .unwrap_err();
    assert!(t0.elapsed().as_secs_f64() < 0.5);
    out_of_range(e, Parameter::Percentile, "150");
}

#[test]
fn the_percentile_of_sorted_data_never_panics() {
    let d = [1.0, 2.0, 3.0];
    assert_eq!(percentile(&d, 150.0), 3.0);
    assert_eq!(percentile(&d, -5.0), 1.0);
    assert!(percentile(&d, f64::NAN).is_nan());
    assert!(percentile(&[], 50.0).is_nan());
    assert_eq!(percentile(&d, 50.0), 2.0);
}

#[test]
fn optimizer_options_outside_their_domain_are_refused() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    let with = |objective: Objective| OptimizeOptions {
        objective,
        ..Default::default()
    };
    let gusts = |runs: usize, percentile: f64| {
        with(Objective::Gusts {
            runs,
            percentile,
            seed: 1,
        })
    };
    let cases: Vec<(OptimizeOptions, Parameter, String)> = vec![
        (
            gusts(16, 150.0),
            Parameter::ObjectivePercentile,
            "150".into(),
        ),
        (
            gusts(16, f64::NAN),
            Parameter::ObjectivePercentile,
            "NaN".into(),
        ),
        (gusts(0, 10.0), Parameter::GustRuns, "0".into()),
        (
            gusts(1_000_000, 10.0),
            Parameter::GustRuns,
            "1000000".into(),
        ),
        (
            with(Objective::Backoff {
                backoff_ft_lbf: f64::NAN,
            }),
            Parameter::Backoff,
            "NaN".into(),
        ),
        (
            with(Objective::Backoff {
                backoff_ft_lbf: 1e300,
            }),
            Parameter::Backoff,
            "1e300".into(),
        ),
        (
            with(Objective::Backoff {
                backoff_ft_lbf: -5.0,
            }),
            Parameter::Backoff,
            "-5".into(),
        ),
        (
            OptimizeOptions {
                de: tools::DeOptions {
                    population: 1_000_000_000,
                    ..Default::default()
                },
                ..Default::default()
            },
            Parameter::Population,
            "1000000000".into(),
        ),
        (
            OptimizeOptions {
                de: tools::DeOptions {
                    generations: usize::MAX,
                    ..Default::default()
                },
                ..Default::default()
            },
            Parameter::Generations,
            usize::MAX.to_string(),
        ),
        (
            OptimizeOptions {
                rtol: f64::NAN,
                ..Default::default()
            },
            Parameter::RelativeTolerance,
            "NaN".into(),
        ),
    ];
    for (o, parameter, value) in cases {
        let t0 = std::time::Instant::now();
        out_of_range(
            tools::optimize(&d, &o, &|| {}).unwrap_err(),
            parameter,
            &value,
        );
        assert!(
            t0.elapsed().as_secs_f64() < 1.0,
            "{parameter:?}: not refused up front"
        );
    }
    // The energy search itself refuses a back-off outside its range.
    let g = common::glider(&common::baseline_value());
    out_of_range(
        energy_search(&g, f64::NAN, 0.05, &FlightOptions::default()).unwrap_err(),
        Parameter::Backoff,
        "NaN",
    );
}

#[test]
fn an_optimization_without_a_feasible_design_is_an_error_naming_the_constraints() {
    let d = load_design(&common::repo().join("scenarios/baseline-design.json")).unwrap();
    // No glider of the kit has a static margin of 5 mean chords.
    let o = OptimizeOptions {
        stability: tools::Stability {
            static_margin_min: 5.0,
            static_margin_max: 6.0,
            ..Default::default()
        },
        de: tools::DeOptions {
            population: 4,
            generations: 1,
            ..Default::default()
        },
        elements: 6,
        ..Default::default()
    };
    let e = tools::optimize(&d, &o, &|| {}).unwrap_err();
    let text = e.to_string();
    let Error::NoFeasibleDesign {
        evaluations,
        blocked,
    } = e
    else {
        panic!("not an infeasibility error: {text}")
    };
    assert_eq!(evaluations, 8);
    let margin = blocked
        .iter()
        .find(|(c, _)| c == "stability: static margin at least the minimum")
        .unwrap_or_else(|| panic!("{blocked:?}"));
    assert!(margin.1 >= 1, "{blocked:?}");
    // Every candidate was blocked by something.
    assert!(
        blocked.iter().map(|b| b.1).sum::<usize>() >= evaluations,
        "{blocked:?}"
    );
    assert!(
        text.contains("no feasible design among 8 candidates")
            && text.contains("static margin at least the minimum: "),
        "{text}"
    );
}

#[test]
fn a_polar_refuses_a_density_outside_any_atmosphere() {
    let g = common::glider(&common::baseline_value());
    for rho in [1e-300, 0.0, 1.0, f64::NAN] {
        let o = PolarOptions {
            alpha_deg: (-4.0, 10.0, 2.0),
            density: rho,
            stall: true,
            cl_max: None,
            fit_cl: None,
        };
        out_of_range(
            polar(&g, &o).unwrap_err(),
            Parameter::Density,
            &glidersim::design::domains::number(rho),
        );
    }
}
