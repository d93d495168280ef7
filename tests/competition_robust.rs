//! The robust launch energy and the Monte Carlo that explains itself: the cliff against a
//! brute-force grid, the margin below it, and a replayed run bit for bit.

mod common;

use glidersim::sim::FlightOptions;
use glidersim::tools::{
    self, flight_at, gust_flight, montecarlo, point, run_seed, sweep_with, Margin, SweepOptions,
    MONTECARLO_METHOD,
};
use serde_json::Value;

fn scenario(name: &str) -> std::path::PathBuf {
    common::repo().join("scenarios").join(name)
}

fn mc_opts() -> FlightOptions {
    FlightOptions {
        method: MONTECARLO_METHOD,
        ..Default::default()
    }
}

#[test]
fn the_cliff_is_located_within_the_tolerance_of_a_brute_force_grid() {
    let g = common::glider(&common::baseline_value());
    let opts = FlightOptions::default();
    let tol = 1e-4;
    let sw = sweep_with(
        &g,
        &SweepOptions {
            tol,
            ..Default::default()
        },
        &opts,
    )
    .unwrap();
    let cliff = sw.cliff.expect("the baseline loops at 20 ft-lbf");
    assert!(cliff.energy_ft_lbf - cliff.last_clean_ft_lbf <= tol);
    assert!(cliff.last_clean_ft_lbf >= sw.best.energy_ft_lbf - tol);
    // Brute force: every 0.001 ft-lbf from the best energy to 0.1 past the cliff; the first
    // flight that stalls or loops.
    let step = 1e-3;
    let first_unclean = (0..)
        .map(|k| sw.best.energy_ft_lbf + k as f64 * step)
        .take_while(|&e| e <= cliff.energy_ft_lbf + 0.1)
        .find(|&e| !point(&g, e, &opts).unwrap().clean())
        .expect("the grid reaches past the cliff");
    // The brute force brackets the edge to one grid step: (first_unclean - step, first_unclean].
    assert!(
        cliff.energy_ft_lbf <= first_unclean + tol
            && cliff.energy_ft_lbf > first_unclean - step - tol,
        "cliff {} vs brute force {first_unclean}",
        cliff.energy_ft_lbf
    );
}

#[test]
fn the_robust_energy_keeps_the_margin_below_the_cliff() {
    let g = common::glider(&common::baseline_value());
    let opts = FlightOptions::default();
    for margin in [
        Margin::FtLbf(0.5),
        Margin::Percent(10.0),
        Margin::FtLbf(0.0),
    ] {
        let sw = sweep_with(
            &g,
            &SweepOptions {
                margin,
                ..Default::default()
            },
            &opts,
        )
        .unwrap();
        let cliff = sw.cliff.unwrap();
        let m = sw.margin_ft_lbf.unwrap();
        let robust = sw.robust.expect("the baseline flies clean below its cliff");
        assert_eq!(m, margin.ft_lbf(cliff.last_clean_ft_lbf));
        assert!(
            robust.energy_ft_lbf <= cliff.last_clean_ft_lbf - m + 1e-12,
            "{margin:?}: {} vs cliff {} - {m}",
            robust.energy_ft_lbf,
            cliff.last_clean_ft_lbf
        );
        assert!(robust.clean());
        // The reported range is the flight's.
        let again = flight_at(&g, robust.energy_ft_lbf, &opts).unwrap();
        assert_eq!(again.range_ft, robust.range_ft);
        // No grid energy under the limit flies further than the robust one.
        for p in sw
            .points
            .iter()
            .filter(|p| p.energy_ft_lbf <= cliff.last_clean_ft_lbf - m)
        {
            assert!(p.range_ft <= robust.range_ft + 1e-9);
        }
        // The best calm energy is within 0.5 ft-lbf of the cliff: a margin of that size warns.
        assert_eq!(
            sw.warning.is_some(),
            sw.best.energy_ft_lbf > cliff.last_clean_ft_lbf - m,
            "{margin:?}"
        );
    }
}

#[test]
fn a_replayed_seed_reproduces_the_monte_carlo_run_bit_for_bit() {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(scenario("baseline-10ftlbf.json")).unwrap())
            .unwrap();
    let g = common::glider(&v);
    let opts = mc_opts();
    let mc = montecarlo(&g, 9.9, 12, 7, &opts, &|| {}).unwrap();
    for r in &mc.runs {
        assert_eq!(r.seed, run_seed(7, r.index));
        let (_, s) = gust_flight(&g, 9.9, r.seed, &opts).unwrap();
        assert_eq!(s.range_ft.to_bits(), r.range_ft.to_bits());
        assert_eq!(s.crossrange_ft.to_bits(), r.crossrange_ft.to_bits());
        assert_eq!(s.flight_time_s.to_bits(), r.flight_time_s.to_bits());
        assert_eq!(s.stalled, r.stalled);
    }
    // The command line: the seed that montecarlo prints, given to fly, prints the same range.
    let file = scenario("baseline-10ftlbf.json");
    let run = common::run_json;
    let cli = run(&[
        "montecarlo",
        file.to_str().unwrap(),
        "--runs",
        "4",
        "--seed",
        "7",
        "--json",
    ]);
    let runs = cli[0]["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for r in runs {
        let seed = r["seed"].as_u64().unwrap().to_string();
        let fly = run(&[
            "fly",
            file.to_str().unwrap(),
            "--gust-seed",
            &seed,
            "--json",
        ]);
        assert_eq!(
            fly["range_ft"].as_f64().unwrap().to_bits(),
            r["range_ft"].as_f64().unwrap().to_bits(),
            "seed {seed}"
        );
        // The library's run of the same index agrees with the command line.
        let i = r["index"].as_u64().unwrap() as usize;
        assert_eq!(
            mc.runs.iter().find(|x| x.index == i).map(|x| x.range_ft),
            r["range_ft"].as_f64()
        );
    }
}

#[test]
fn monte_carlo_diagnostics_are_consistent_with_the_runs() {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(scenario("baseline-10ftlbf.json")).unwrap())
            .unwrap();
    let g = common::glider(&v);
    let mc = montecarlo(&g, 9.9, 60, 3, &mc_opts(), &|| {}).unwrap();
    let n = mc.runs.len() as f64;
    for r in &mc.runs {
        // Range is the hypotenuse of downrange and crossrange (Pythagoras on the summary).
        assert!((r.range_ft - r.downrange_ft.hypot(r.crossrange_ft)).abs() < 1e-9);
        assert!(r.final_heading_deg > -180.0 && r.final_heading_deg <= 180.0);
        assert_eq!(r.spiralled, r.max_bank_deg > mc.spiral_bank_limit_deg);
        assert_eq!(r.landed_behind, r.downrange_ft < 0.0);
    }
    let share = |f: fn(&tools::Run) -> bool| mc.runs.iter().filter(|r| f(r)).count() as f64 / n;
    assert_eq!(mc.stall_share, share(|r| r.stalled));
    assert_eq!(mc.spiral_share, share(|r| r.spiralled));
    assert_eq!(mc.behind_share, share(|r| r.landed_behind));
    // Gusts are symmetric east-west: the mean crossrange is within 4 standard errors of 0.
    let se = mc.crossrange_ft.std_dev / n.sqrt();
    assert!(mc.crossrange_ft.mean.abs() < 4.0 * se + 1e-9);
    assert!(mc.crossrange_ft.std_dev > 0.0);
}

#[test]
fn sweep_and_montecarlo_compare_several_files_as_a_json_array() {
    let files = [scenario("baseline.json"), scenario("long-tail.json")];
    let run = |args: Vec<&str>| common::run_json(&args);
    let f: Vec<&str> = files.iter().map(|p| p.to_str().unwrap()).collect();
    let mut args = vec!["montecarlo"];
    args.extend(&f);
    args.extend(["--runs", "3", "--json"]);
    let mc = run(args);
    let mut args = vec!["sweep"];
    args.extend(&f);
    args.extend(["--energy", "5:20:5", "--json"]);
    let sw = run(args);
    for out in [&mc, &sw] {
        let a = out.as_array().unwrap();
        assert_eq!(a.len(), 2);
        // One object per file, in the order given, each the single-file result.
        for (obj, file) in a.iter().zip(&files) {
            let g = glidersim::load(file).unwrap();
            assert_eq!(obj["name"].as_str().unwrap(), g.name);
        }
    }
    // The sweep's best point is the single-file library sweep's.
    let g = glidersim::load(&files[1]).unwrap();
    let alone = sweep_with(
        &g,
        &SweepOptions {
            grid: (5.0, 20.0, 5.0),
            ..Default::default()
        },
        &FlightOptions::default(),
    )
    .unwrap();
    assert_eq!(
        sw[1]["best"]["range_ft"].as_f64().unwrap(),
        alone.best.range_ft
    );
}
