//! Scoring, the energy sweep and the Monte Carlo flights.

mod common;

use glidersim::model::{GustField, Wind};
use glidersim::sim::FlightOptions;
use glidersim::tools::{self, flight_at, montecarlo, score, sweep, Status};
use serde_json::{json, Value};

fn write(dir: &std::path::Path, name: &str, v: &Value) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p
}

#[test]
fn score_ranks_by_range_breaks_ties_and_disqualifies_with_reasons() {
    let dir = std::env::temp_dir().join(format!("glidersim-score-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = common::baseline_value();
    let mut slow = base.clone();
    slow["aircraft"]["launch_kinetic_energy[ft-lbf]"] = json!(8.0);
    let mut tie_b = slow.clone();
    tie_b["aircraft"]["name"] = json!("b-twin");
    let mut tie_a = slow.clone();
    tie_a["aircraft"]["name"] = json!("a-twin");
    let mut over = base.clone();
    over["aircraft"]["name"] = json!("overpowered");
    over["aircraft"]["launch_kinetic_energy[ft-lbf]"] = json!(25.0);
    let mut controls = base.clone();
    controls["aircraft"]["name"] = json!("elevator");
    controls["aerodynamics"]["Cm"]["de"] = json!(-0.8);
    let mut files = vec![
        write(&dir, "1-base.json", &base),
        write(&dir, "2-b.json", &tie_b),
        write(&dir, "3-a.json", &tie_a),
        write(&dir, "4-over.json", &over),
        write(&dir, "5-controls.json", &controls),
    ];
    let broken = dir.join("6-broken.json");
    std::fs::write(
        &broken,
        serde_json::to_string(&base)
            .unwrap()
            .replace("\"weight[lbf]\":1.100913202", "\"weight[lbf]\":\"heavy\""),
    )
    .unwrap();
    files.push(broken);
    let entries = score(
        &tools::collect_files(std::slice::from_ref(&dir)).unwrap(),
        &FlightOptions::default(),
    );
    assert_eq!(entries.len(), 6);
    let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
    // The twins fly identically: the tie goes to the name, deterministically.
    assert_eq!(&names[..3], &["a-twin", "b-twin", "baseline"]);
    assert_eq!(entries[0].range_ft, entries[1].range_ft);
    assert!(entries[1].range_ft.unwrap() > entries[2].range_ft.unwrap());
    assert_eq!(
        entries.iter().map(|e| e.rank).collect::<Vec<_>>(),
        vec![Some(1), Some(2), Some(3), None, None, None]
    );
    let dq = |name: &str| {
        entries
            .iter()
            .find(|e| e.name == name || e.file.ends_with(name))
            .unwrap()
    };
    assert!(
        dq("overpowered").disqualified
            && dq("overpowered")
                .reason
                .as_ref()
                .unwrap()
                .contains("25 ft-lbf")
    );
    assert!(dq("elevator")
        .reason
        .as_ref()
        .unwrap()
        .contains("aerodynamics.Cm.de"));
    let b = dq("6-broken.json");
    assert!(
        b.disqualified && b.reason.as_ref().unwrap().contains("aircraft.weight[lbf]"),
        "{:?}",
        b.reason
    );
    // Rules the file cannot show are unchecked, not passed.
    let r = &entries[2].rules;
    assert!(r
        .iter()
        .any(|c| c.rule.contains("airfoils") && c.status == Status::Unchecked));
    assert!(r
        .iter()
        .any(|c| c.rule.contains("Eq. 1") && c.status == Status::Unchecked));
    // The scored range is the fly command's.
    let g = common::glider(&base);
    let alone = flight_at(&g, 20.0, &FlightOptions::default()).unwrap();
    assert_eq!(entries[2].range_ft.unwrap(), alone.range_ft);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sweep_finds_the_optimum_of_a_brute_force_fine_grid() {
    let g = common::glider(&common::baseline_value());
    let opts = FlightOptions::default();
    let sw = sweep(&g, (0.5, 20.0, 0.5), 1e-4, &opts).unwrap();
    // Brute force: 0.05 ft-lbf over the whole range, then 0.001 ft-lbf around its best.
    let range = |e: f64| flight_at(&g, e, &opts).unwrap().range_ft;
    let coarse: Vec<(f64, f64)> = (10..=400)
        .map(|k| k as f64 * 0.05)
        .map(|e| (e, range(e)))
        .collect();
    let (e0, _) = coarse
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let fine: Vec<(f64, f64)> = (-100..=100)
        .map(|k| e0 + k as f64 * 0.001)
        .filter(|&e| e > 0.0 && e <= 20.0)
        .map(|e| (e, range(e)))
        .collect();
    let (e_best, r_best) = fine
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        (sw.best.energy_ft_lbf - e_best).abs() < 0.01,
        "{} vs {e_best}",
        sw.best.energy_ft_lbf
    );
    assert!(sw.best.range_ft >= r_best - 1e-6);
    // The baseline flies further below the 20 ft-lbf maximum.
    assert!(sw.best.energy_ft_lbf < 19.0 && sw.best.range_ft > 5.0 * range(20.0));
}

#[test]
fn montecarlo_without_gusts_is_the_calm_flight_and_seeds_are_thread_independent() {
    let mut v = common::baseline_value();
    v["aircraft"]["launch_kinetic_energy[ft-lbf]"] = json!(8.0);
    v["aerodynamics"]["gust_magnitude[ft/s]"] = json!(0.0);
    let calm_glider = common::glider(&v);
    let opts = FlightOptions::default();
    let calm = flight_at(&calm_glider, 8.0, &opts).unwrap();
    let mc = montecarlo(&calm_glider, 8.0, 6, 3, &opts, &|| {}).unwrap();
    for r in &mc.runs {
        assert_eq!(r.range_ft, calm.range_ft, "run {}", r.index);
        assert_eq!(r.flight_time_s, calm.flight_time_s);
    }
    v["aerodynamics"]["gust_magnitude[ft/s]"] = json!(2.0);
    let g = common::glider(&v);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| montecarlo(&g, 8.0, 8, 11, &opts, &|| {}).unwrap())
    };
    let (one, two) = (on(1), on(2));
    for (a, b) in one.runs.iter().zip(&two.runs) {
        assert_eq!(a.range_ft, b.range_ft);
        assert_eq!(a.seed, b.seed);
    }
    assert_eq!(one.range_ft, two.range_ft);
    // Gusts change the flights, and differently for each run.
    assert!(one.runs.iter().all(|r| r.range_ft != calm.range_ft));
    assert!(one.range_ft.std_dev > 0.0);
}

#[test]
fn gust_velocity_averages_to_zero_within_its_statistical_bound() {
    // Amplitudes are symmetric about zero, so each event's integral has mean zero and the
    // time average over T is sum(I_k)/T with standard error sqrt(n) s_I / T.
    let duration = 200_000.0;
    let g = GustField::generate(2.0, duration, 2024);
    for axis in 0..3 {
        let integrals: Vec<f64> = g
            .events(axis)
            .iter()
            .map(|e| {
                // Closed form of A e^(-d s) sin(w s) over [0, ln(100)/d].
                let (w, d) = (2.0 * std::f64::consts::PI / e.period, e.decay);
                let s1 = 100f64.ln() / d;
                let f = |s: f64| {
                    -e.amplitude * (-d * s).exp() * (d * (w * s).sin() + w * (w * s).cos())
                        / (d * d + w * w)
                };
                f(s1) - f(0.0)
            })
            .collect();
        let n = integrals.len() as f64;
        let mean_i = integrals.iter().sum::<f64>() / n;
        let s_i = (integrals.iter().map(|x| (x - mean_i).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        // Check the closed form against sampling the field itself (1 ms steps over about
        // 2,000 s, ending in a gap between events: gaps last at least 1 s).
        let t_check = g
            .events(axis)
            .iter()
            .map(|e| e.end())
            .filter(|&t| t < 2000.0)
            .fold(0.0, f64::max)
            + 0.5;
        let samples = (t_check * 1e3) as usize;
        let sampled: f64 = (0..samples)
            .map(|k| g.velocity(k as f64 * 1e-3, [0.0; 3])[axis] * 1e-3)
            .sum();
        let exact: f64 = g
            .events(axis)
            .iter()
            .zip(&integrals)
            .filter(|(e, _)| e.end() < t_check)
            .map(|(_, i)| i)
            .sum();
        assert!(
            (sampled - exact).abs() < 1e-3 * (1.0 + exact.abs()),
            "axis {axis}: {sampled} vs {exact}"
        );
        let mean_velocity = integrals.iter().sum::<f64>() / duration;
        let bound = 4.0 * n.sqrt() * s_i / duration;
        assert!(
            mean_velocity.abs() < bound,
            "axis {axis}: mean {mean_velocity} beyond 4 sigma {bound}"
        );
        assert!(n > 10_000.0);
    }
}

#[test]
fn a_monte_carlo_stopped_by_its_token_flies_no_further_flight() {
    use glidersim::tools::{montecarlo_until, Control, SPIRAL_BANK_LIMIT_DEG};
    let g = glidersim::load(&common::repo().join("scenarios/baseline-10ftlbf.json")).unwrap();
    let opts = FlightOptions::default();
    let (runs, stop_at) = (400, 10);
    let control = Control::default();
    let flown = std::sync::atomic::AtomicUsize::new(0);
    let progress = || {
        if flown.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1 == stop_at {
            control.stop();
        }
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let err = pool
        .install(|| {
            montecarlo_until(
                &g,
                9.9,
                runs,
                1,
                SPIRAL_BANK_LIMIT_DEG,
                &opts,
                &control,
                &progress,
            )
        })
        .unwrap_err();
    let flown = flown.into_inner();
    // The flights in the air when it stopped land (at most one per other thread); none starts.
    assert!((stop_at..=stop_at + 1).contains(&flown), "{flown} flights");
    match err {
        glidersim::Error::Cancelled { done, total } => {
            assert_eq!((done, total), (flown, runs));
        }
        other => panic!("{other}"),
    }
    // Not stopped, the same call flies every flight.
    let mc = montecarlo_until(
        &g,
        9.9,
        6,
        1,
        SPIRAL_BANK_LIMIT_DEG,
        &opts,
        &Control::default(),
        &|| {},
    )
    .unwrap();
    assert_eq!(mc.runs.len(), 6);
}
