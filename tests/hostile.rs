//! Hostile input, walked from the command line's own definition: every numeric option of
//! every subcommand (found through clap's `Command::get_arguments`, so a new flag is covered
//! the day it is added) with NaN, infinities, -1, 0, 1e300 and the type's maximum, and a
//! table of hostile design and glider files, each run on the release binary under a memory
//! bound (`ulimit -v`) and a time bound. Each run must end without a panic or a signal and
//! either exit non-zero with the flag (or field) named, or succeed with finite numbers.

#[allow(dead_code)]
#[path = "../src/bin/glidersim/args.rs"]
mod args;
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use clap::CommandFactory;

/// Memory bound of one run [KiB]: 4 GiB of address space (rayon's thread stacks and the
/// allocator's arenas need a few hundred MiB; a count that allocates up front needs far more).
const MEMORY_KIB: u64 = 4 << 20;
/// Time bound of one run: a refusal takes milliseconds, the small valid runs a second.
const TIME_LIMIT: Duration = Duration::from_secs(60);

/// The values tried on every numeric option.
const HOSTILE: [&str; 8] = [
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e300",
    "1.7976931348623157e308",
    "18446744073709551615",
];

#[derive(Debug)]
struct Outcome {
    code: Option<i32>,
    signal: Option<i32>,
    stdout: String,
    stderr: String,
    timed_out: bool,
}

/// Run the binary in `dir` under the memory and time bounds.
fn run(dir: &Path, args: &[String]) -> Outcome {
    let exe = env!("CARGO_BIN_EXE_glidersim");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_KIB}; exec \"$0\" \"$@\""))
        .arg(exe)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Read the pipes on threads so a chatty run cannot block on a full pipe.
    let mut out_pipe = child.stdout.take().unwrap();
    let mut err_pipe = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut out_pipe, &mut s).ok();
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut err_pipe, &mut s).ok();
        s
    });
    let mut timed_out = false;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIME_LIMIT {
            timed_out = true;
            let _ = child.kill();
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    use std::os::unix::process::ExitStatusExt;
    Outcome {
        code: status.code(),
        signal: status.signal(),
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
        timed_out,
    }
}

/// The base arguments of a subcommand: a valid input and settings that keep the valid runs
/// small, keyed by flag so the option under test replaces its base value.
fn base(sub: &str, repo: &Path) -> (Vec<String>, Vec<(&'static str, &'static str)>) {
    let s = |p: &str| repo.join("scenarios").join(p).display().to_string();
    match sub {
        "fly" => (
            vec![s("baseline.json")],
            vec![("--energy", "8"), ("--no-ground-effect", "")],
        ),
        "modes" => (vec![s("baseline.json")], vec![]),
        "polar" => (
            vec![s("baseline.json")],
            vec![("--no-flight", ""), ("--alpha", "-4:8:4")],
        ),
        "crosscheck" => (vec![s("baseline.json")], vec![]),
        "sweep" => (
            vec![s("baseline.json")],
            vec![("--energy", "4:12:4"), ("--tol", "0.05")],
        ),
        "montecarlo" => (vec![s("baseline-10ftlbf.json")], vec![("--runs", "3")]),
        "design" => (vec![s("baseline-design.json")], vec![("--elements", "6")]),
        "optimize" => (
            vec![s("baseline-design.json")],
            vec![
                ("--population", "4"),
                ("--generations", "1"),
                ("--elements", "4"),
            ],
        ),
        _ => (Vec::new(), Vec::new()),
    }
}

/// Options that only count with another (clap's `requires`), and what they need.
fn needs(sub: &str, flag: &str) -> Vec<(&'static str, &'static str)> {
    match (sub, flag) {
        ("design", f) if f.starts_with("--target") => vec![("--steps", "")],
        ("sweep", "--robust-runs" | "--seed") => {
            vec![("--robust-percentile", "10"), ("--energy", "8:12:4")]
        }
        ("sweep", "--robust-percentile") => vec![("--robust-runs", "2"), ("--energy", "8:12:4")],
        ("optimize", "--backoff") => vec![("--objective", "backoff")],
        ("optimize", "--gust-runs" | "--percentile") => {
            vec![("--objective", "gusts"), ("--gust-runs", "2")]
        }
        _ => Vec::new(),
    }
}

/// A value-taking option whose value is a number (not a path, a name or a choice).
fn numeric(a: &clap::Arg) -> bool {
    let parser = format!("{:?}", a.get_value_parser());
    a.get_action().takes_values()
        && !a.is_positional()
        && a.get_possible_values().is_empty()
        && !parser.contains("path_buf")
        && !parser.contains("ValueParser::string")
}

fn cases(repo: &Path) -> Vec<(String, String, Vec<String>)> {
    let cli = args::Cli::command();
    let mut out = Vec::new();
    for sub in cli.get_subcommands() {
        let name = sub.get_name().to_string();
        let (inputs, base_flags) = base(&name, repo);
        if inputs.is_empty() {
            continue;
        }
        for a in sub.get_arguments().filter(|a| numeric(a)) {
            let flag = format!("--{}", a.get_long().unwrap());
            for value in HOSTILE {
                let mut flags: Vec<(&str, &str)> = base_flags.clone();
                for (f, v) in needs(&name, &flag) {
                    flags.retain(|(g, _)| *g != f);
                    flags.push((f, v));
                }
                flags.retain(|(g, _)| *g != flag);
                let mut args = vec![name.clone()];
                args.extend(inputs.iter().cloned());
                for (f, v) in flags {
                    args.push(f.to_string());
                    if !v.is_empty() {
                        args.push(v.to_string());
                    }
                }
                args.push(flag.clone());
                args.push(value.to_string());
                out.push((name.clone(), flag.clone(), args));
            }
        }
    }
    out
}

/// A run is acceptable: bounded, no panic or signal, and a named refusal or finite output.
fn judge(flag_or_field: &str, args: &[String], o: &Outcome) -> Option<String> {
    let what = format!("{args:?}");
    if o.timed_out {
        return Some(format!("{what}: still running after {TIME_LIMIT:?}"));
    }
    if let Some(sig) = o.signal {
        return Some(format!("{what}: killed by signal {sig}: {}", o.stderr));
    }
    if o.stderr.contains("panicked") || o.stderr.contains("memory allocation") {
        return Some(format!("{what}: {}", o.stderr));
    }
    match o.code {
        Some(0) => {
            let bad = o
                .stdout
                .split(|c: char| !c.is_alphanumeric())
                .find(|w| matches!(w.to_ascii_lowercase().as_str(), "nan" | "inf" | "infinity"));
            bad.map(|w| format!("{what}: exit 0 with `{w}` in its output"))
        }
        _ if o.stderr.contains(flag_or_field) => None,
        _ => Some(format!(
            "{what}: exit {:?} without naming {flag_or_field}: {}",
            o.code, o.stderr
        )),
    }
}

/// Run `cases` on two threads; the failures.
fn run_all(dir: &Path, cases: Vec<(String, Vec<String>)>) -> Vec<String> {
    let cases = std::sync::Mutex::new(cases.into_iter());
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut failures = Vec::new();
                    loop {
                        let next = cases.lock().unwrap().next();
                        let Some((named, args)) = next else {
                            return failures;
                        };
                        let o = run(dir, &args);
                        failures.extend(judge(&named, &args, &o));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect()
    })
}

#[test]
fn every_numeric_option_refuses_hostile_values_by_name() {
    let repo = common::repo();
    let dir = common::temp_dir("hostile-flags");
    let all = cases(&repo);
    // Every subcommand with inputs has numeric options, so the walk found them.
    for sub in [
        "fly",
        "modes",
        "polar",
        "crosscheck",
        "sweep",
        "montecarlo",
        "design",
        "optimize",
    ] {
        assert!(
            all.iter().any(|(s, _, _)| s == sub),
            "no numeric option found for {sub}"
        );
    }
    let n = all.len();
    let failures = run_all(
        &dir,
        all.into_iter()
            .map(|(_, flag, args)| (flag, args))
            .collect(),
    );
    assert!(
        failures.is_empty(),
        "{} of {n} hostile runs failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A design file edited by `edit`, written into `dir`.
fn design_variant(dir: &Path, name: &str, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let text =
        std::fs::read_to_string(common::repo().join("scenarios/baseline-design.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    edit(&mut v);
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p
}

#[test]
fn hostile_files_and_streams_end_cleanly() {
    let dir = common::temp_dir("hostile-files");
    let repo = common::repo();
    let baseline = repo.join("scenarios/baseline.json").display().to_string();
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    // A FIFO as input: refused by name, not read (a FIFO with no writer blocks forever).
    let fifo = dir.join("pipe.json");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let fifo_s = fifo.display().to_string();
    for sub in ["fly", "modes", "polar", "sweep", "design"] {
        cases.push(("pipe.json".into(), vec![sub.into(), fifo_s.clone()]));
    }
    // A folder with a FIFO among its gliders: that entry is refused, the rest scored.
    let field = dir.join("field");
    std::fs::create_dir_all(&field).unwrap();
    std::fs::copy(repo.join("scenarios/baseline.json"), field.join("a.json")).unwrap();
    Command::new("mkfifo")
        .arg(field.join("b.json"))
        .status()
        .unwrap();
    cases.push((
        "b.json".into(),
        vec!["score".into(), field.display().to_string(), "--json".into()],
    ));
    // Negative values parse and are refused by their flag.
    cases.push((
        "--dt".into(),
        vec![
            "fly".into(),
            baseline.clone(),
            "--integrator".into(),
            "rk4".into(),
            "--dt".into(),
            "-0.01".into(),
        ],
    ));
    // Absurd geometry is refused by its field before any solver runs.
    for (name, path, key, value) in [
        (
            "span",
            "/surfaces/0/sections/0",
            "span[ft]",
            serde_json::json!(1e30),
        ),
        (
            "dihedral",
            "/surfaces/0/sections/0",
            "dihedral[deg]",
            serde_json::json!(180.0),
        ),
        (
            "chord",
            "/surfaces/1/sections/0",
            "root_chord[ft]",
            serde_json::json!(-0.5),
        ),
        (
            "twist",
            "/surfaces/0/sections/0",
            "tip_twist[deg]",
            serde_json::json!(90.0),
        ),
    ] {
        let p = design_variant(&dir, name, |v| {
            v.pointer_mut(path).unwrap()[key] = value.clone();
        });
        cases.push((key.into(), vec!["design".into(), p.display().to_string()]));
    }
    let failures = run_all(&dir, cases);
    assert!(failures.is_empty(), "{}", failures.join("\n"));

    // A full standard output: non-zero exit and one line on standard error, for every
    // command's text and for --help and --version.
    for args in [
        vec!["fly", baseline.as_str(), "--no-ground-effect"],
        vec!["modes", baseline.as_str()],
        vec!["--version"],
        vec!["--help"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_glidersim"))
            .args(&args)
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("cannot write to standard output: no space left on device")
                && !err.contains("panicked")
                && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
}

/// Two inputs with the same file stem (`a/good.json b/good.json`) are told apart by their
/// paths in tables, legends, file names and the gliders' names.
#[test]
fn inputs_with_one_stem_are_labelled_by_path() {
    let dir = common::temp_dir("same-stem");
    for sub in ["a", "b"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
        std::fs::copy(
            common::repo().join("scenarios/baseline.json"),
            dir.join(sub).join("good.json"),
        )
        .unwrap();
    }
    let args: Vec<String> = [
        "fly",
        "a/good.json",
        "b/good.json",
        "-e",
        "8",
        "--no-ground-effect",
        "--csv",
        "t.csv",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let o = run(&dir, &args);
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    assert!(
        o.stdout.contains("a/good @ 8 ft-lbf") && o.stdout.contains("b/good @ 8 ft-lbf"),
        "{}",
        o.stdout
    );
    assert!(dir.join("t_a_good_8ftlbf.csv").exists() && dir.join("t_b_good_8ftlbf.csv").exists());
    let args: Vec<String> = [
        "sweep",
        "a/good.json",
        "b/good.json",
        "--energy",
        "4:8:4",
        "--json",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let o = run(&dir, &args);
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    let names: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["a/good", "b/good"]);
    std::fs::remove_dir_all(&dir).ok();
}
