//! Gusty flights longer than the first gust horizon ([`GUST_HORIZON`], 128 s) run to
//! touchdown, and the optimizer's gust and back-off objectives on such a glider. The glider is
//! `tests/data/long-glide.json` (a former shipped optimum, 232 s calm at its 2.70 ft-lbf; its
//! design file beside it): every one of its Monte Carlo flights once failed with "did not
//! reach the ground within the time limit of 128 s".

mod common;

use std::sync::Arc;

use glidersim::model::{GustField, Wind};
use glidersim::sim::{fly_in_wind, launch_state, FlightOptions, SCORED_TIME_CAP};
use glidersim::tools::{gust_flight, montecarlo, run_seed, GUST_HORIZON, MONTECARLO_METHOD};

fn long_glide() -> glidersim::Glider {
    glidersim::load(&common::repo().join("tests/data/long-glide.json")).unwrap()
}

fn mc_opts() -> FlightOptions {
    FlightOptions {
        method: MONTECARLO_METHOD,
        ..Default::default()
    }
}

/// The energy of the file (the optimum's own launch energy).
fn energy(g: &glidersim::Glider) -> f64 {
    g.launch_energy.expect("the optimum names its energy")
}

#[test]
fn a_gusty_flight_longer_than_the_first_horizon_lands_and_equals_one_drawn_to_the_cap() {
    let g = long_glide();
    assert!(g.aero.gust_magnitude > 0.0);
    let e = energy(&g);
    let opts = mc_opts();
    let seed = run_seed(1, 0);
    let (f, s) = gust_flight(&g, e, seed, &opts).unwrap();
    assert!(
        s.flight_time_s > GUST_HORIZON,
        "the test needs a flight longer than the first horizon: {} s",
        s.flight_time_s
    );
    // The same flight through the field drawn to the scored cap at once: the lazily drawn
    // field is a prefix of it, so the flight is the same to the last bit.
    let full = Arc::new(GustField::generate(
        g.aero.gust_magnitude,
        SCORED_TIME_CAP,
        seed,
    ));
    let start = launch_state(&g, e, opts.gravity);
    let direct = fly_in_wind(
        &g,
        &start,
        &FlightOptions {
            time_limit: Some(SCORED_TIME_CAP),
            ..opts
        },
        Some(full as Arc<dyn Wind>),
    )
    .unwrap();
    assert_eq!(
        f.solution.trajectory.last(),
        direct.solution.trajectory.last()
    );
    let s2 = direct.summary(&g, Some(e.into()));
    assert_eq!(s.range_ft, s2.range_ft);
    assert_eq!(s.flight_time_s, s2.flight_time_s);
}

#[test]
fn a_gust_field_drawn_further_starts_with_the_same_events() {
    for seed in [1u64, 7, 123_456_789] {
        let short = GustField::generate(2.0, GUST_HORIZON, seed);
        let long = short.extended(4.0 * GUST_HORIZON);
        let direct = GustField::generate(2.0, SCORED_TIME_CAP, seed);
        for k in 0..3 {
            let (a, b, c) = (short.events(k), long.events(k), direct.events(k));
            assert!(b.len() > a.len() && c.len() > b.len(), "axis {k}");
            assert_eq!(a, &b[..a.len()], "axis {k}, seed {seed}");
            assert_eq!(b, &c[..b.len()], "axis {k}, seed {seed}");
            // Drawn to the cap, the field has gusts until the cap.
            assert!(c.last().unwrap().start > SCORED_TIME_CAP - 10.0);
        }
    }
}

#[test]
fn montecarlo_of_a_232_s_glide_lands_every_flight() {
    let g = long_glide();
    let e = energy(&g);
    let mc = montecarlo(&g, e, 6, 1, &mc_opts(), &|| {}).unwrap();
    assert!(mc.failures.is_empty(), "{:?}", mc.failures);
    assert_eq!(mc.runs.len(), 6);
    assert!(
        mc.flight_time_s.min > GUST_HORIZON,
        "{:?}",
        mc.flight_time_s
    );
}

#[test]
fn with_zero_gust_magnitude_the_gusty_flight_is_the_calm_flight() {
    let mut g = long_glide();
    g.aero.gust_magnitude = 0.0;
    let e = energy(&g);
    let opts = mc_opts();
    let (_, calm) = glidersim::competition_flight(&g, e, &opts).unwrap();
    assert!(calm.flight_time_s > GUST_HORIZON);
    let (_, gusty) = gust_flight(&g, e, run_seed(3, 5), &opts).unwrap();
    assert!(
        (gusty.range_ft - calm.range_ft).abs() < 1e-9 * calm.range_ft,
        "{} against {}",
        gusty.range_ft,
        calm.range_ft
    );
    assert!((gusty.flight_time_s - calm.flight_time_s).abs() < 1e-9 * calm.flight_time_s);
}

#[test]
fn montecarlo_runs_are_the_replays_of_their_seeds_whatever_the_first_horizon() {
    // The Monte Carlo draws its fields first to 1.25 times the calm flight's time (290 s here)
    // instead of 128 s; each replay below starts at 128 s and flies again with a longer field.
    // The outcomes must not depend on it: same flights to the last bit.
    let g = long_glide();
    let e = energy(&g);
    let opts = mc_opts();
    let mc = montecarlo(&g, e, 4, 9, &opts, &|| {}).unwrap();
    for run in &mc.runs {
        let (_, replay) = gust_flight(&g, e, run.seed, &opts).unwrap();
        assert!(replay.flight_time_s > GUST_HORIZON);
        assert_eq!(run.range_ft, replay.range_ft, "run {}", run.index);
        assert_eq!(run.flight_time_s, replay.flight_time_s, "run {}", run.index);
    }
}

/// The optimizer's problem on the long glide's design file, one objective.
fn assess(objective: glidersim::tools::Objective) -> glidersim::tools::Assessment {
    use glidersim::tools::{GliderProblem, Grid, OptimizeOptions};
    let d =
        glidersim::design::load_design(&common::repo().join("tests/data/long-glide-design.json"))
            .unwrap();
    let p = GliderProblem::new(
        d.clone(),
        OptimizeOptions {
            objective,
            ..Default::default()
        },
    )
    .unwrap();
    let a = p.assess_design(&d, Grid::Search);
    assert_eq!(a.violation, 0.0, "{:?} {:?}", a.error, a.constraints);
    a
}

/// The search's flights: Dop853 at the optimizer's rtol = atol.
fn search_opts() -> FlightOptions {
    let rtol = glidersim::tools::OptimizeOptions::default().rtol;
    FlightOptions {
        method: glidersim::sim::Method::Dop853 { rtol, atol: rtol },
        ..Default::default()
    }
}

#[test]
fn the_gust_objective_on_a_long_glide_is_the_percentile_of_its_replayed_flights() {
    use glidersim::tools::{percentile, Objective};
    let (runs, p, seed) = (8, 25.0, 3);
    let a = assess(Objective::Gusts {
        runs,
        percentile: p,
        seed,
    });
    let g = a.glider.as_ref().unwrap();
    let e = a.energy.unwrap().energy_ft_lbf;
    // Each flight flown alone from its seed (first horizon 128 s, flown again to land).
    let mut ranges: Vec<f64> = (0..runs)
        .map(|i| {
            let (_, s) = gust_flight(g, e, run_seed(seed, i), &search_opts()).unwrap();
            assert!(s.flight_time_s > GUST_HORIZON || s.stalled);
            s.range_ft
        })
        .collect();
    ranges.sort_by(f64::total_cmp);
    assert_eq!(a.objective, percentile(&ranges, p));
}

#[test]
fn the_backoff_objective_on_a_long_glide_is_the_best_range_a_dense_grid_finds_below_its_cliff() {
    use glidersim::tools::{sweep, Objective};
    let backoff = 0.5;
    let a = assess(Objective::Backoff {
        backoff_ft_lbf: backoff,
    });
    let g = a.glider.as_ref().unwrap();
    let choice = a.energy.unwrap();
    // The cliff by the sweep (a 0.05 ft-lbf grid refined to 1e-4), independent of the
    // objective's step-down and bisection.
    let opts = search_opts();
    let s = sweep(g, (0.5, 20.0, 0.05), 1e-4, &opts).unwrap();
    let cliff = s.cliff.expect("the optimum has a cliff").last_clean_ft_lbf;
    let top = cliff - backoff;
    assert!(
        choice.energy_ft_lbf <= top + 0.05,
        "{choice:?} against {top}"
    );
    // The longest clean flight on a 0.01 ft-lbf grid over the objective's interval [top/2,
    // top] and at top, lowest searched energy 1 ft-lbf; the golden section stops at 0.25
    // ft-lbf, so the objective may fall short by the range's slope over that (about 10 ft per
    // ft-lbf here). It may also lie between the grid's energies, above the grid's best by the range's
    // curvature over half a step (measured 1.8e-6 relative): 1e-5 allows for that.
    let lo = (0.5 * top).max(glidersim::tools::MIN_SEARCH_ENERGY);
    // The interval's top is a grid point too: where the range still rises there (about 70 ft
    // per ft-lbf on this glider), the grid's last step short of it would miss up to 0.7 ft.
    let best = (0..=((top - lo) / 0.01) as usize)
        .map(|k| lo + 0.01 * k as f64)
        .chain([top])
        .map(|e| glidersim::competition_flight(g, e, &opts).unwrap().1)
        .filter(|f| !f.stalled)
        .map(|f| f.range_ft)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        a.objective <= best + 1e-5 * best && a.objective >= best - 0.005 * best,
        "objective {} against the grid's {best}",
        a.objective
    );
    assert!(!choice.stalled);
}

#[test]
fn the_range_objective_flies_the_clean_edge_of_the_cliff_a_sweep_finds() {
    use glidersim::tools::{highest_clean_energy, sweep, Objective, CLIFF_TOLERANCE};
    let a = assess(Objective::Range);
    let g = a.glider.as_ref().unwrap();
    let choice = a.energy.unwrap();
    let opts = search_opts();
    let s = sweep(g, (0.5, 20.0, 0.05), 1e-4, &opts).unwrap();
    let cliff = s.cliff.expect("the long glide stalls at 20 ft-lbf");
    // Within the objective's tolerance below the sweep's clean edge, clean, and its range the
    // flight at that energy.
    assert!(
        choice.energy_ft_lbf <= cliff.energy_ft_lbf
            && choice.energy_ft_lbf >= cliff.last_clean_ft_lbf - CLIFF_TOLERANCE,
        "{choice:?} against {cliff:?}"
    );
    assert!(!choice.stalled);
    let (_, f) = glidersim::competition_flight(g, choice.energy_ft_lbf, &opts).unwrap();
    assert_eq!(a.objective, f.range_ft);
    // A glider that flies clean at 20 ft-lbf (a heavy glider, no cliff in its sweep): its
    // probe and its whole flight, there.
    let d =
        glidersim::design::load_design(&common::repo().join("tests/data/heavy-glider-design.json"))
            .unwrap();
    let best = glidersim::design::derive(&d)
        .unwrap()
        .glider(&d.file)
        .unwrap();
    let (_, at20) = glidersim::competition_flight(&best, 20.0, &opts).unwrap();
    assert!(!at20.stalled);
    let top = highest_clean_energy(&best, CLIFF_TOLERANCE, &opts).unwrap();
    assert_eq!((top.energy_ft_lbf, top.flights), (20.0, 2));
    assert_eq!(top.range_ft, at20.range_ft);
}

/// The range objective asks "does it stall" of launch probes flown for
/// [`PROBE_HORIZON_S`]: on the long glide and an earlier light optimum, at every energy from
/// 1 to 20 ft-lbf and on a fine grid across each one's cliff, the probe's answer is the whole
/// flight's (a stall comes in the launch's first pull-up), and a probe that lands was the
/// whole flight.
#[test]
fn a_launch_probe_says_what_the_whole_flight_says_about_stalling() {
    use glidersim::sim::{competition_flight, launch_probe};
    use glidersim::tools::PROBE_HORIZON_S;
    let opts = FlightOptions {
        method: glidersim::sim::Method::Dop853 {
            rtol: 1e-6,
            atol: 1e-6,
        },
        ..Default::default()
    };
    for file in [
        "tests/data/long-glide.json",
        "tests/data/light-optimum.json",
    ] {
        let g = glidersim::load(&common::repo().join(file)).unwrap();
        let cliff = glidersim::tools::highest_clean_energy(&g, 0.01, &opts).unwrap();
        let mut energies: Vec<f64> = (1..=20).map(f64::from).collect();
        energies.extend((-5..=5).map(|k| cliff.energy_ft_lbf + 0.02 * f64::from(k)));
        let (mut stalled, mut clean) = (0, 0);
        for e in energies.into_iter().filter(|e| (1.0..=20.0).contains(e)) {
            let p = launch_probe(&g, e, PROBE_HORIZON_S, &opts).unwrap();
            let (_, whole) = competition_flight(&g, e, &opts).unwrap();
            assert_eq!(p.stalled, whole.stalled, "{file} at {e} ft-lbf");
            assert_eq!(p.landed, whole.flight_time_s <= PROBE_HORIZON_S);
            if whole.stalled {
                stalled += 1;
            } else {
                clean += 1;
            }
        }
        // Both answers are exercised.
        assert!(
            stalled > 3 && clean > 3,
            "{file}: {stalled} stalled, {clean} clean"
        );
        // An energy above the rule's 20 ft-lbf and a horizon that is not a positive time are
        // refused with their parameter, before any flight.
        for (e, h) in [(20.5, 8.0), (5.0, 0.0), (5.0, f64::NAN)] {
            let err = launch_probe(&g, e, h, &opts).unwrap_err();
            assert!(
                matches!(err, glidersim::Error::OutOfRange { .. }),
                "{e} ft-lbf, {h} s: {err}"
            );
        }
    }
}
