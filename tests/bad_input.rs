//! Malformed input files: each gives a non-zero exit and a message naming the field.

mod common;

use std::process::Command;

use serde_json::{json, Value};

fn run(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn edited(edit: impl Fn(&mut Value)) -> String {
    let mut v = common::baseline_value();
    edit(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

#[test]
fn malformed_files_are_refused_with_the_field_named() {
    let dir = std::env::temp_dir().join(format!("glidersim-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let baseline = edited(|_| {});
    let cases: Vec<(&str, String, &str)> = vec![
        // (case, file text, text the message must contain)
        (
            "syntax error",
            baseline.replacen(
                "\"wing_area[ft^2]\": 6.75,",
                "\"wing_area[ft^2]\": 6.75,,",
                1,
            ),
            "aircraft",
        ),
        (
            "missing required field",
            edited(|v| {
                v["aircraft"].as_object_mut().unwrap().remove("weight[lbf]");
            }),
            "weight[lbf]",
        ),
        (
            "wrong type",
            edited(|v| v["aircraft"]["wing_area[ft^2]"] = json!("large")),
            "aircraft.wing_area[ft^2]",
        ),
        (
            "NaN",
            baseline.replacen("\"weight[lbf]\": 1.100913202", "\"weight[lbf]\": NaN", 1),
            "aircraft.weight[lbf]",
        ),
        (
            "negative weight",
            edited(|v| v["aircraft"]["weight[lbf]"] = json!(-1.1)),
            "aircraft.weight[lbf]",
        ),
        (
            "zero span",
            edited(|v| v["aircraft"]["wing_span[ft]"] = json!(0.0)),
            "aircraft.wing_span[ft]",
        ),
        (
            "singular inertia",
            edited(|v| {
                v["aircraft"]["Ixx[slug-ft^2]"] = json!(0.1);
                v["aircraft"]["Izz[slug-ft^2]"] = json!(0.1);
                v["aircraft"]["Ixz[slug-ft^2]"] = json!(0.1);
            }),
            "not positive definite",
        ),
        (
            "energy 25 ft-lbf in the file",
            edited(|v| v["aircraft"]["launch_kinetic_energy[ft-lbf]"] = json!(25.0)),
            "aircraft.launch_kinetic_energy[ft-lbf]",
        ),
        (
            "missing coefficient block",
            edited(|v| {
                v["aerodynamics"].as_object_mut().unwrap().remove("Cm");
            }),
            "Cm",
        ),
    ];
    for (name, text, expect) in &cases {
        assert_ne!(text, &baseline, "{name}: the edit must change the file");
        let path = dir.join(format!("{}.json", name.replace(' ', "_")));
        std::fs::write(&path, text).unwrap();
        let (ok, err) = run(&["fly", path.to_str().unwrap()]);
        assert!(!ok, "{name}: should fail");
        assert!(
            err.contains(expect),
            "{name}: message `{err}` lacks `{expect}`"
        );
        assert!(
            err.contains(path.to_str().unwrap()),
            "{name}: message `{err}` lacks the file name"
        );
    }
    // Energy on the command line: above the rule limit, and not positive.
    let good = dir.join("good.json");
    std::fs::write(&good, &baseline).unwrap();
    for e in ["25", "0", "-3"] {
        let (ok, err) = run(&["fly", good.to_str().unwrap(), &format!("--energy={e}")]);
        assert!(!ok && err.contains("--energy"), "--energy {e}: {err}");
    }
    let (ok, err) = run(&["fly", dir.join("absent.json").to_str().unwrap()]);
    assert!(!ok && err.contains("absent.json"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Run the binary under a wall-clock limit and an address-space limit, so that a hang or a
/// runaway allocation fails the test instead of the machine: (exited in time, success, stderr).
fn run_bounded(args: &[&str], seconds: u64, memory_kb: u64) -> (bool, bool, String) {
    let script = format!("ulimit -v {memory_kb}; exec \"$0\" \"$@\"",);
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_glidersim"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            use std::io::Read;
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (true, status.success(), err);
        }
        if start.elapsed().as_secs() >= seconds {
            child.kill().ok();
            child.wait().ok();
            return (false, false, String::new());
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Hostile numbers are refused quickly and within a modest memory limit (2 GB of address
/// space: a normal run needs about 200 MB), with the flag or file and the reason.
#[test]
fn hostile_numbers_are_bounded_in_time_and_memory() {
    let dir = common::temp_dir("bounded");
    let baseline = common::repo().join("scenarios/baseline.json");
    let b = baseline.to_str().unwrap();
    let tiny = dir.join("tiny-wing.json");
    std::fs::write(
        &tiny,
        edited(|v| v["aircraft"]["wing_area[ft^2]"] = json!(1e-300)),
    )
    .unwrap();
    let t = tiny.to_str().unwrap();
    let tiny_step = dir.join("tiny-step.json");
    std::fs::write(
        &tiny_step,
        edited(|v| v["simulation"]["time_step[sec]"] = json!(1e-300)),
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        // (arguments, texts the message must contain)
        (vec!["modes", t], vec![t, "wing_area[ft^2]"]),
        (vec!["crosscheck", t], vec![t]),
        (
            vec!["fly", b, "--integrator", "rk4", "--dt", "1e-300"],
            vec![b, "RK4", "time step is too small"],
        ),
        (
            vec!["fly", tiny_step.to_str().unwrap(), "--integrator", "rk4"],
            vec!["RK4", "too small"],
        ),
        (
            vec![
                "fly",
                b,
                "--log-rate",
                "5e6",
                "--mcap",
                "/tmp/glidersim-never.mcap",
            ],
            vec!["--log-rate", "(0, 1000]"],
        ),
    ];
    for (args, expect) in &cases {
        let (finished, ok, err) = run_bounded(args, 60, 2_000_000);
        assert!(finished, "{args:?}: still running after 60 s");
        assert!(!ok, "{args:?}: should fail");
        for e in expect {
            assert!(err.contains(e), "{args:?}: `{err}` lacks `{e}`");
        }
    }
    assert!(!Path::new("/tmp/glidersim-never.mcap").exists());
    std::fs::remove_dir_all(&dir).ok();
}

use std::path::Path;

/// A glider without thrust cannot gain energy in calm air: an RK4 step far too large for the
/// glider (0.3 s against a short period of about 0.3 s) gains it, and is refused with the
/// reason and a hint, instead of the 2,280,808 ft range it used to print.
#[test]
fn an_absurd_rk4_step_is_refused_by_the_energy_budget() {
    let b = common::repo().join("scenarios/baseline.json");
    let (ok, err) = run(&[
        "fly",
        b.to_str().unwrap(),
        "--integrator",
        "rk4",
        "--dt",
        "0.3",
    ]);
    assert!(!ok);
    assert!(
        err.contains("total energy grew") && err.contains("RK4 step of 0.3 s"),
        "{err}"
    );
    assert!(err.contains("baseline.json"), "{err}");
    // The same integrator at a sensible step flies the same flight within a foot of Dop853
    // (energy budget kept): the check does not refuse good flights.
    let b = b.to_str().unwrap();
    let fine = common::run_json(&["fly", b, "--integrator", "rk4", "--dt", "0.01", "--json"]);
    let reference = common::run_json(&["fly", b, "--json"]);
    let (x, r) = (
        fine["range_ft"].as_f64().unwrap(),
        reference["range_ft"].as_f64().unwrap(),
    );
    assert!((x - r).abs() < 1.0, "rk4 {x} against dop853 {r}");
}

#[test]
fn loose_tolerances_are_refused() {
    let b = common::repo().join("scenarios/baseline.json");
    for (flag, v) in [
        ("--rtol", "1"),
        ("--atol", "0.5"),
        ("--rtol", "0"),
        ("--rtol", "nan"),
    ] {
        let (ok, err) = run(&["fly", b.to_str().unwrap(), flag, v]);
        assert!(
            !ok && err.contains(flag) && err.contains("[1e-14, 0.001]"),
            "{flag} {v}: {err}"
        );
    }
}

/// Scored flights run to touchdown: a file whose total time (50 s) is shorter than the
/// 85 s flight at 8 ft-lbf is still scored, with a note; a free flight from the file's
/// initial state keeps the file's limit.
#[test]
fn scored_flights_run_to_touchdown_past_the_files_total_time() {
    let dir = common::temp_dir("total-time");
    let f = dir.join("short-total.json");
    std::fs::write(
        &f,
        edited(|v| v["simulation"]["total_time[sec]"] = json!(50.0)),
    )
    .unwrap();
    let j = common::run_json(&["fly", f.to_str().unwrap(), "-e", "8", "--json"]);
    assert!(j["flight_time_s"].as_f64().unwrap() > 50.0);
    assert!(j["notes"].as_array().unwrap().iter().any(|n| n
        .as_str()
        .unwrap()
        .contains("total_time[sec] of 50 s is not applied")));
    let (ok, err) = run(&["fly", f.to_str().unwrap(), "--initial-from-file"]);
    assert!(!ok && err.contains("time limit of 50 s"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn polar_options_that_leave_nothing_to_fit_are_refused() {
    let b = common::repo().join("scenarios/baseline.json");
    for (args, expect) in [
        // In the CL domain, but beyond what the glider reaches.
        (vec!["--fit-cl", "4:5"], "needs 3"),
        (vec!["--fit-cl", "5:6"], "-5 <= MIN < MAX <= 5"),
        (vec!["--fit-cl", "1:0"], "MIN < MAX"),
        (vec!["--fit-cl", "nan:1"], "MIN < MAX"),
        (vec!["--cl-max", "0"], "(0, 5]"),
    ] {
        let mut a = vec!["polar", b.to_str().unwrap()];
        a.extend(args.iter());
        let (ok, err) = run(&a);
        assert!(
            !ok && err.contains(args[0]) && err.contains(expect),
            "{args:?}: {err}"
        );
    }
}

/// With one good and one bad file, `modes` and `polar` print the good one's results and
/// exit non-zero naming the bad file.
#[test]
fn one_bad_file_does_not_hide_the_good_ones() {
    let dir = common::temp_dir("mixed");
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        edited(|v| {
            v["aerodynamics"].as_object_mut().unwrap().remove("Cm");
        }),
    )
    .unwrap();
    let good = common::repo().join("scenarios/baseline.json");
    for cmd in ["modes", "polar"] {
        let out = Command::new(env!("CARGO_BIN_EXE_glidersim"))
            .args([cmd, good.to_str().unwrap(), bad.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{cmd}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("bad.json"), "{cmd}: {err}");
        let j: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(
            j.as_array().map(Vec::len),
            Some(1),
            "{cmd}: the good file's result"
        );
        assert_eq!(j[0]["name"], "baseline");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A strong nose-down moment (Cm0 = -0.3) drives alpha negative: the summary reports the
/// largest |alpha|, not the signed maximum (which printed 0 deg beside "stalled yes").
#[test]
fn max_alpha_is_the_largest_magnitude() {
    let mut v = common::baseline_value();
    v["aerodynamics"]["Cm"]["0"] = json!(-0.3);
    let g = common::glider(&v);
    let (flight, s) =
        glidersim::competition_flight(&g, 8.0, &glidersim::FlightOptions::default()).unwrap();
    // Independent: atan2(w, u) over the steps (calm air: air- and ground-relative agree).
    let alphas: Vec<f64> = flight
        .solution
        .trajectory
        .states
        .iter()
        .map(|y| y[2].atan2(y[0]).to_degrees())
        .collect();
    let max_abs = alphas.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    let max_signed = alphas.iter().fold(f64::NEG_INFINITY, |m, &a| m.max(a));
    assert!(
        (s.max_alpha_deg - max_abs).abs() < 1e-9,
        "{} vs {max_abs}",
        s.max_alpha_deg
    );
    assert!(
        max_abs > max_signed + 1.0,
        "the test needs a negative extreme: {max_abs} {max_signed}"
    );
    assert_eq!(s.landed_behind_launch, s.downrange_ft < 0.0);
}

/// `score` ranks a glider that lands behind the launch point below every forward flight, with
/// its range negative and the reason, instead of by |range|.
#[test]
fn a_backwards_flight_scores_below_the_forward_ones() {
    let dir = common::temp_dir("backwards");
    // Strongly unstable in pitch and nose-down: it pitches over and flies backwards.
    let back = edited(|v| {
        v["aerodynamics"]["Cm"]["alpha"] = json!(2.0);
        v["aerodynamics"]["Cm"]["0"] = json!(-0.5);
        v["aircraft"]["name"] = json!("backwards");
    });
    std::fs::write(dir.join("backwards.json"), back).unwrap();
    std::fs::copy(
        common::repo().join("scenarios/baseline.json"),
        dir.join("baseline.json"),
    )
    .unwrap();
    let files = vec![dir.join("backwards.json"), dir.join("baseline.json")];
    let entries = glidersim::tools::score(&files, &glidersim::FlightOptions::default());
    let b = entries.iter().find(|e| e.name == "backwards").unwrap();
    let (_, s) = glidersim::competition_flight(
        &glidersim::load(&dir.join("backwards.json")).unwrap(),
        20.0,
        &glidersim::FlightOptions::default(),
    )
    .unwrap();
    if s.landed_behind_launch {
        assert_eq!(b.range_ft, Some(-s.range_ft));
        assert!(b
            .reason
            .as_deref()
            .unwrap()
            .contains("behind the launch point"));
        assert_eq!(entries.last().unwrap().name, "backwards");
    } else {
        // The edit must produce a backwards flight for this test to mean anything.
        panic!("the edited glider landed {} ft downrange", s.downrange_ft);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The command layer refuses what the CLI's parser refuses for it: a free flight from the
/// file's initial state with a launch energy or a gust replay (a library or Python caller has
/// no argument parser in front of it).
#[test]
fn free_flight_refuses_launch_energy_and_gust_seed() {
    use glidersim::app::{fly, FlyRequest};
    let base = FlyRequest {
        files: vec![common::repo().join("scenarios/baseline.json")],
        initial_from_file: true,
        ..FlyRequest::default()
    };
    let err = fly(&FlyRequest {
        energies: vec![8.0],
        ..base.clone()
    })
    .unwrap_err();
    assert!(
        matches!(
            err,
            glidersim::Error::OutOfRange {
                parameter: glidersim::Parameter::LaunchEnergy,
                ..
            }
        ),
        "{err}"
    );
    let err = fly(&FlyRequest {
        gust_seed: Some(3),
        ..base.clone()
    })
    .unwrap_err();
    assert!(err.to_string().contains("gust seed 3"), "{err}");
    // Without either, the free flight flies.
    assert_eq!(fly(&base).unwrap().runs.len(), 1);
}
