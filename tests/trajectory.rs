//! `fly --csv` against the MCAP log of the same flight, the wind columns against the gust
//! field, several files and energies in one `fly`, and the next-step text.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn glidersim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = glidersim(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn baseline() -> String {
    common::repo()
        .join("scenarios/baseline.json")
        .to_str()
        .unwrap()
        .to_string()
}

/// The `/glider/state` messages of an MCAP file: (log time [ns], message).
fn states(path: &Path) -> Vec<(u64, Value)> {
    let buf = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&buf)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/glider/state")
        .map(|m| (m.log_time, serde_json::from_slice(&m.data).unwrap()))
        .collect()
}

/// CSV column of each glider.State field.
/// (The wind is not in the MCAP state; it is checked against the gust field below.)
const FIELDS: [(&str, &[&str]); 24] = [
    ("time[s]", &["time_s"]),
    ("north[ft]", &["position_ned_ft", "north"]),
    ("east[ft]", &["position_ned_ft", "east"]),
    ("down[ft]", &["position_ned_ft", "down"]),
    ("height_agl[ft]", &["height_agl_ft"]),
    ("u[ft/s]", &["velocity_body_ft_s", "u"]),
    ("v[ft/s]", &["velocity_body_ft_s", "v"]),
    ("w[ft/s]", &["velocity_body_ft_s", "w"]),
    ("p[deg/s]", &["rates_body_deg_s", "p"]),
    ("q[deg/s]", &["rates_body_deg_s", "q"]),
    ("r[deg/s]", &["rates_body_deg_s", "r"]),
    ("bank[deg]", &["euler_deg", "bank"]),
    ("elevation[deg]", &["euler_deg", "elevation"]),
    ("heading[deg]", &["euler_deg", "heading"]),
    ("airspeed[ft/s]", &["airspeed_ft_s"]),
    ("alpha[deg]", &["alpha_deg"]),
    ("beta[deg]", &["beta_deg"]),
    ("CL", &["coefficients", "CL"]),
    ("CD", &["coefficients", "CD"]),
    ("CS", &["coefficients", "CS"]),
    ("Cl", &["coefficients", "Cl"]),
    ("Cm", &["coefficients", "Cm"]),
    ("Cn", &["coefficients", "Cn"]),
    ("load_factor[g]", &["load_factor"]),
];

#[test]
fn csv_holds_the_mcap_samples_of_the_same_flight_bit_for_bit() {
    let dir = common::temp_dir("mcap");
    let (csv, mcap) = (dir.join("flight.csv"), dir.join("flight.mcap"));
    // The 20 ft-lbf loop (stall, negative velocities and rates, large angles) at 40 Hz.
    ok(&[
        "fly",
        &baseline(),
        "--csv",
        csv.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
        "--log-rate",
        "40",
    ]);
    let (header, rows) = common::read_csv(&csv);
    for unit in ["time[s]", "alpha[deg]", "airspeed[ft/s]", "height_agl[ft]"] {
        assert!(header.iter().any(|h| h == unit), "{unit} not in {header:?}");
    }
    let msgs = states(&mcap);
    assert_eq!(rows.len(), msgs.len());
    assert!(rows.len() > 300, "{} samples", rows.len());
    for (row, (log_time, m)) in rows.iter().zip(&msgs) {
        let t = row[common::column(&header, "time[s]")];
        assert_eq!(*log_time, (t * 1e9).round() as u64);
        for (col, path) in FIELDS {
            let v = path
                .iter()
                .fold(m, |v, k| &v[*k])
                .as_f64()
                .unwrap_or_else(|| panic!("{path:?}"));
            // Both are shortest round-trip decimal forms of the same f64 (serde_json's
            // float_roundtrip parsing), so they compare exactly.
            let c = row[common::column(&header, col)];
            assert!(c == v, "t = {t} s, {col}: CSV {c}, MCAP {v}");
        }
        // Calm air.
        for col in ["wind_north[ft/s]", "wind_east[ft/s]", "wind_down[ft/s]"] {
            assert_eq!(row[common::column(&header, col)], 0.0);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Body-to-earth rotation of Euler angles (bank phi, elevation theta, heading psi) [rad], the
/// 3-2-1 sequence written out: R = Rz(psi) Ry(theta) Rx(phi).
fn body_to_earth(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ]
}

#[test]
fn wind_columns_are_the_gust_field_and_ground_minus_air_velocity() {
    let dir = common::temp_dir("gusts");
    let csv = dir.join("gusty.csv");
    let seed = 5u64;
    ok(&[
        "fly",
        &baseline(),
        "-e",
        "8",
        "--gust-seed",
        &seed.to_string(),
        "--csv",
        csv.to_str().unwrap(),
        "--log-rate",
        "10",
    ]);
    let (h, rows) = common::read_csv(&csv);
    let col = |row: &Vec<f64>, name: &str| row[common::column(&h, name)];
    // The flight is shorter than the first gust horizon, so the field is the one drawn to it.
    let last = rows.last().unwrap();
    assert!(col(last, "time[s]") < glidersim::tools::GUST_HORIZON);
    let g = common::glider(&common::baseline_value());
    let field = glidersim::model::GustField::generate(
        g.aero.gust_magnitude,
        glidersim::tools::GUST_HORIZON,
        seed,
    );
    use glidersim::model::Wind;
    let (mut largest, mut worst) = (0.0f64, 0.0f64);
    for row in &rows {
        let t = col(row, "time[s]");
        let pos = [
            col(row, "north[ft]"),
            col(row, "east[ft]"),
            col(row, "down[ft]"),
        ];
        let wind = [
            col(row, "wind_north[ft/s]"),
            col(row, "wind_east[ft/s]"),
            col(row, "wind_down[ft/s]"),
        ];
        assert_eq!(wind, field.velocity(t, pos), "t = {t} s");
        // Independent relation: earth-relative minus air-relative velocity, both rotated to
        // earth axes, with the air-relative body velocity V (cos a cos b, sin b, sin a cos b)
        // rebuilt from the airspeed and flow angles. Rounding of the trigonometry: about
        // 1e-14 of 30 ft/s; 1e-9 ft/s leaves room and is far below any wind.
        let r = body_to_earth(
            col(row, "bank[deg]").to_radians(),
            col(row, "elevation[deg]").to_radians(),
            col(row, "heading[deg]").to_radians(),
        );
        let (a, b, v) = (
            col(row, "alpha[deg]").to_radians(),
            col(row, "beta[deg]").to_radians(),
            col(row, "airspeed[ft/s]"),
        );
        let air = [v * a.cos() * b.cos(), v * b.sin(), v * a.sin() * b.cos()];
        let ground = [
            col(row, "u[ft/s]"),
            col(row, "v[ft/s]"),
            col(row, "w[ft/s]"),
        ];
        for i in 0..3 {
            let rel: f64 = (0..3).map(|j| r[i][j] * (ground[j] - air[j])).sum();
            worst = worst.max((rel - wind[i]).abs());
        }
        largest = largest.max(wind.iter().map(|w| w.abs()).fold(0.0, f64::max));
    }
    eprintln!(
        "{} samples: largest wind component {largest:.3} ft/s, ground - air vs wind within {worst:.2e} ft/s",
        rows.len()
    );
    assert!(worst < 1e-9, "{worst}");
    // A 2 ft/s field over an 87 s flight: the wind is not zero.
    assert!(largest > 0.5, "{largest}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_files_and_two_energies_give_labelled_series_csvs_and_a_json_array() {
    let dir = common::temp_dir("several");
    let design = dir.join("design.json");
    std::fs::copy(common::repo().join("scenarios/optimized.json"), &design).unwrap();
    let csv = dir.join("t.csv");
    let plots = dir.join("figs");
    let stdout = ok(&[
        "fly",
        &baseline(),
        design.to_str().unwrap(),
        "-e",
        "2.5,8",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
        "--json",
        "--log-rate",
        "20",
    ]);
    let runs: Value = serde_json::from_str(&stdout).unwrap();
    let runs = runs.as_array().expect("several flights print an array");
    assert_eq!(runs.len(), 4);
    let labels = [
        ("baseline", 2.5),
        ("baseline", 8.0),
        ("design", 2.5),
        ("design", 8.0),
    ];
    for ((stem, e), j) in labels.iter().zip(runs) {
        assert_eq!(j["launch_energy_ft_lbf"].as_f64().unwrap(), *e);
        // Each CSV is its flight: last sample at touchdown, at the downrange distance.
        let path = dir.join(format!("t_{stem}_{e}ftlbf.csv"));
        let (h, rows) = common::read_csv(&path);
        let last = rows.last().unwrap();
        assert_eq!(
            last[common::column(&h, "time[s]")],
            j["flight_time_s"].as_f64().unwrap()
        );
        assert_eq!(
            last[common::column(&h, "north[ft]")],
            j["downrange_ft"].as_f64().unwrap()
        );
        assert!(last[common::column(&h, "height_agl[ft]")].abs() < 1e-6);
    }
    // The baseline and the design are different flights.
    assert!(
        (runs[1]["range_ft"].as_f64().unwrap() - runs[3]["range_ft"].as_f64().unwrap()).abs() > 1.0
    );
    let figures: Vec<PathBuf> = std::fs::read_dir(&plots)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    for name in [
        "height_downrange.svg",
        "top_view.svg",
        "airspeed.svg",
        "alpha.svg",
    ] {
        assert!(figures.iter().any(|p| p.ends_with(name)), "{name} missing");
    }
    for f in &figures {
        let svg = std::fs::read_to_string(f).unwrap();
        for (stem, e) in labels {
            let label = format!("{stem} @ {e} ft-lbf");
            assert!(svg.contains(&label), "{}: no series {label}", f.display());
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn one_flight_keeps_its_json_object_and_text_and_says_what_to_do_after_a_stall() {
    let b = baseline();
    let j: Value = serde_json::from_str(&ok(&["fly", &b, "-e", "8", "--json"])).unwrap();
    assert!(j.is_object() && j["range_ft"].as_f64().unwrap() > 1000.0);

    let clean = ok(&["fly", &b, "-e", "8"]);
    let range = j["range_ft"].as_f64().unwrap();
    assert!(
        clean.contains(&format!("  range             {range:.2} ft\n")),
        "{clean}"
    );
    assert!(!clean.contains("next step"), "{clean}");
    // The model notes are one short line unless --verbose.
    assert!(!clean.contains("note: ground effect"), "{clean}");
    assert!(clean.contains("--verbose"), "{clean}");
    let models = clean.lines().find(|l| l.contains("models")).unwrap();
    assert!(models.len() < 140, "{models}");
    let verbose = ok(&["fly", &b, "-e", "8", "--verbose"]);
    assert!(
        verbose.contains("note: ground effect: lifting line"),
        "{verbose}"
    );
    assert!(verbose.contains("note: gusts:"), "{verbose}");

    // The 20 ft-lbf launch loops over the top and stalls: one line says so and names sweep.
    let looped = ok(&["fly", &b]);
    let step: Vec<&str> = looped.lines().filter(|l| l.contains("next step")).collect();
    assert_eq!(step.len(), 1, "{looped}");
    assert!(
        step[0].contains("stalled") && step[0].contains("looped"),
        "{}",
        step[0]
    );
    assert!(
        step[0].contains(&format!("glidersim sweep {b}")),
        "{}",
        step[0]
    );
}

#[test]
fn several_flights_refuse_one_log_path_and_write_one_log_each_with_log() {
    let b = baseline();
    let dir = common::temp_dir("logs");
    let out = glidersim(&[
        "fly",
        &b,
        "-e",
        "6",
        "-e",
        "8",
        "--mcap",
        dir.join("x.mcap").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("--mcap") && err.contains("2 flights"), "{err}");
    assert!(!dir.join("x.mcap").exists());

    let out = Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .current_dir(&dir)
        .args(["fly", &b, "-e", "6,8", "--log", "--log-rate", "5"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for e in ["6", "8"] {
        let p = dir.join(format!("logs/baseline_{e}ftlbf.mcap"));
        assert!(!states(&p).is_empty(), "{}", p.display());
    }
    // The CSV may not replace an input.
    let copy = dir.join("g.json");
    std::fs::copy(&b, &copy).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let out = glidersim(&[
        "fly",
        copy.to_str().unwrap(),
        "--csv",
        copy.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--csv"), "{err}");
    assert_eq!(std::fs::read(&copy).unwrap(), before);
    std::fs::remove_dir_all(&dir).ok();
}
