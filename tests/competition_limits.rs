//! Limits of the competition tools: inputs that used to hang, exhaust memory or abort a whole
//! run are refused with the flag and the reason, or flown in bounded time and memory, and a
//! failing flight is reported without stopping the others.

mod common;

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use glidersim::sim::FlightOptions;
use glidersim::tools::{montecarlo, sweep, MAX_SWEEP_POINTS, MIN_SWEEP_TOLERANCE};
use glidersim::{Error, Parameter};
use serde_json::{json, Value};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_glidersim")
}

fn scenario(name: &str) -> PathBuf {
    common::repo().join("scenarios").join(name)
}

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Run a command, killing it (and failing the test) if it has not finished within `limit`.
fn run_bounded(mut cmd: Command, limit: Duration) -> Outcome {
    let start = Instant::now();
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if start.elapsed() > limit {
            child.kill().ok();
            child.wait().ok();
            panic!("{cmd:?} did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().expect("output");
    Outcome {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        elapsed: start.elapsed(),
    }
}

fn glidersim(args: &[&str]) -> Command {
    let mut c = Command::new(bin());
    c.args(args);
    c
}

/// The same command under a 2 GB address-space limit (`ulimit -v` counts virtual memory; the
/// 152 TB grid and the 3 GB gust field of the old code both fail under it).
fn glidersim_in_2gb(args: &[&str]) -> Command {
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    let mut c = Command::new("sh");
    c.arg("-c").arg(format!(
        "ulimit -v 2000000; exec '{}' {}",
        bin(),
        quoted.join(" ")
    ));
    c
}

fn assert_refused(o: &Outcome, flag: &str, reason: &str) {
    assert_eq!(o.code, Some(1), "stderr: {}", o.stderr);
    assert!(
        o.stderr.contains(&format!("error: {flag}")) && o.stderr.contains(reason),
        "expected {flag} and '{reason}' in: {}",
        o.stderr
    );
}

#[test]
fn sweep_refuses_tolerances_that_never_close_or_mean_nothing() {
    let file = scenario("baseline.json");
    let file = file.to_str().unwrap();
    for tol in ["0", "-1e-3", "1e-300", "nan", "inf", "1e-7"] {
        let flag = format!("--tol={tol}");
        let o = run_bounded(glidersim(&["sweep", file, &flag]), Duration::from_secs(20));
        assert_refused(
            &o,
            "--tol",
            "must be a finite number of at least 1e-6 ft-lbf",
        );
        // Refused before flying anything.
        assert!(o.elapsed < Duration::from_secs(5), "{tol}: {:?}", o.elapsed);
    }
    // The floor itself is accepted by the library (and the search closes).
    let g = common::glider(&common::baseline_value());
    let sw = sweep(
        &g,
        (9.5, 10.5, 0.5),
        MIN_SWEEP_TOLERANCE,
        &FlightOptions::default(),
    )
    .unwrap();
    assert!(sw.best.range_ft > 1000.0);
}

#[test]
fn sweep_refuses_a_grid_beyond_ten_thousand_energies_in_bounded_memory() {
    let file = scenario("baseline.json");
    let o = run_bounded(
        glidersim_in_2gb(&["sweep", file.to_str().unwrap(), "--energy", "1:20:1e-12"]),
        Duration::from_secs(20),
    );
    assert_refused(&o, "--energy", "at most 10000");
    assert!(o.stderr.contains("19000000000001 energies"), "{}", o.stderr);
    // The cap itself: MAX_SWEEP_POINTS energies pass the check, one more does not.
    let step = 19.0 / (MAX_SWEEP_POINTS - 1) as f64;
    assert_eq!(
        glidersim::tools::check_sweep((1.0, 20.0, step), 1e-4)
            .unwrap()
            .len(),
        MAX_SWEEP_POINTS
    );
    let e = glidersim::tools::check_sweep((1.0, 20.0, 19.0 / MAX_SWEEP_POINTS as f64), 1e-4)
        .unwrap_err();
    assert!(matches!(
        e,
        Error::OutOfRange {
            parameter: Parameter::EnergyGrid,
            ..
        }
    ));
}

#[test]
fn montecarlo_with_a_huge_file_time_runs_in_bounded_time_and_memory() {
    // total_time 1e9 s: the old code drew the gusts for the whole of it (3 GB in 2 s).
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string(scenario("baseline-10ftlbf.json")).unwrap())
            .unwrap();
    v["simulation"]["total_time[sec]"] = json!(1e9);
    let dir = std::env::temp_dir().join(format!("glidersim-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("long-time.json");
    std::fs::write(&file, v.to_string()).unwrap();
    let o = run_bounded(
        glidersim_in_2gb(&[
            "montecarlo",
            file.to_str().unwrap(),
            "--runs",
            "20",
            "--json",
        ]),
        Duration::from_secs(60),
    );
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let out: Value = serde_json::from_str(&o.stdout).unwrap();
    let mc = &out[0];
    // Every flight lands (about 50 s), far inside the 3600 s cap that replaces the file's time.
    assert_eq!(mc["runs"].as_array().unwrap().len(), 20);
    assert!(mc["flight_time_s"]["max"].as_f64().unwrap() < 200.0);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn montecarlo_caps_threads_at_a_multiple_of_the_cores() {
    let file = scenario("baseline.json");
    let cores = std::thread::available_parallelism().unwrap().get();
    for t in ["20000", "0"] {
        let o = run_bounded(
            glidersim_in_2gb(&["montecarlo", file.to_str().unwrap(), "--threads", t]),
            Duration::from_secs(20),
        );
        assert_refused(
            &o,
            "--threads",
            &format!("must be between 1 and {}", 8 * cores),
        );
    }
}

#[test]
fn a_failing_flight_is_reported_and_the_others_still_count() {
    let g = common::glider(&common::baseline_value());
    // A 30 s limit: the long glides (about 87 s) fail, the looping launches (about 9 s) land.
    let opts = FlightOptions {
        time_limit: Some(30.0),
        ..Default::default()
    };
    let sw = sweep(&g, (4.0, 20.0, 2.0), 1e-3, &opts).unwrap();
    assert!(!sw.failures.is_empty() && !sw.points.is_empty());
    // Every grid energy is either a point or a failure (refinement flights may add failures).
    let on_grid = |e: f64| (e / 2.0).fract() == 0.0;
    let grid_failures = sw
        .failures
        .iter()
        .filter(|f| on_grid(f.energy_ft_lbf))
        .count();
    assert_eq!(
        sw.points
            .iter()
            .filter(|p| on_grid(p.energy_ft_lbf))
            .count()
            + grid_failures,
        9
    );
    for f in &sw.failures {
        assert!(
            f.error.contains("time limit"),
            "{}: {}",
            f.energy_ft_lbf,
            f.error
        );
        // Independent check: that energy's flight really takes longer than the limit.
        let calm =
            glidersim::tools::flight_at(&g, f.energy_ft_lbf, &FlightOptions::default()).unwrap();
        assert!(calm.flight_time_s > 30.0);
    }
    for p in &sw.points {
        assert!(p.flight_time_s <= 30.0);
    }

    // Monte Carlo at 9.9 ft-lbf in 2 ft/s gusts: flights last 8-72 s, so a 50 s limit fails
    // some of them; each failure names its run and seed, the statistics are of the rest.
    let ten: Value =
        serde_json::from_str(&std::fs::read_to_string(scenario("baseline-10ftlbf.json")).unwrap())
            .unwrap();
    let g = common::glider(&ten);
    let limited = FlightOptions {
        time_limit: Some(50.0),
        ..Default::default()
    };
    let mc = montecarlo(&g, 9.9, 40, 5, &limited, &|| {}).unwrap();
    let free = montecarlo(&g, 9.9, 40, 5, &FlightOptions::default(), &|| {}).unwrap();
    assert!(!mc.failures.is_empty() && !mc.runs.is_empty());
    assert_eq!(mc.runs.len() + mc.failures.len(), 40);
    assert_eq!(mc.flights, 40);
    for f in &mc.failures {
        assert_eq!(f.seed, glidersim::tools::run_seed(5, f.index));
        assert!(f.error.contains("time limit"), "{}", f.error);
        // The same run without the limit lands after it.
        assert!(free.runs[f.index].flight_time_s > 50.0);
    }
    // The landed runs are exactly the unlimited runs that land within 50 s.
    let expect: Vec<usize> = free
        .runs
        .iter()
        .filter(|r| r.flight_time_s <= 50.0)
        .map(|r| r.index)
        .collect();
    let got: Vec<usize> = mc.runs.iter().map(|r| r.index).collect();
    assert_eq!(got, expect);
    let mean = mc.runs.iter().map(|r| r.range_ft).sum::<f64>() / mc.runs.len() as f64;
    assert!((mc.range_ft.mean - mean).abs() < 1e-9);
}
