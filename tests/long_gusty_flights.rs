//! Gusty flights longer than the first gust horizon ([`GUST_HORIZON`], 128 s) run to
//! touchdown: the shipped optimum glides about 218 s, and every one of its Monte Carlo flights
//! used to fail with "did not reach the ground within the time limit of 128 s".

mod common;

use std::sync::Arc;

use glidersim::model::{GustField, Wind};
use glidersim::sim::{fly_in_wind, launch_state, FlightOptions, SCORED_TIME_CAP};
use glidersim::tools::{gust_flight, montecarlo, run_seed, GUST_HORIZON, MONTECARLO_METHOD};

fn optimized() -> glidersim::Glider {
    glidersim::load(&common::repo().join("scenarios/optimized.json")).unwrap()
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
    let g = optimized();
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
fn montecarlo_of_a_218_s_glide_lands_every_flight() {
    let g = optimized();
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
    let mut g = optimized();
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
