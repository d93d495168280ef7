//! MCAP and rrd logs read back with their own readers; atomic writing.

mod common;

use std::path::PathBuf;
use std::process::Command;

use glidersim::io::{write_flight_logs, LogRequest};
use glidersim::sim::{competition_start, launch_airspeed};
use glidersim::sim::{fly, FlightOptions};
use glidersim::sim::{idx, initial_state, State};
use glidersim::sim::{integrate, Method, Never};

fn flight(method: Method) -> (glidersim::model::Glider, glidersim::sim::Flight) {
    let g = common::glider(&common::baseline_value());
    let start = competition_start(&g, launch_airspeed(6.0, g.mass.weight, 32.174));
    let f = fly(
        &g,
        &start,
        &FlightOptions {
            method,
            ..Default::default()
        },
    )
    .unwrap();
    (g, f)
}

fn messages(path: &PathBuf) -> Vec<(String, String, u64, serde_json::Value)> {
    let buf = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&buf)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            let schema = m
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default();
            (
                m.channel.topic.clone(),
                schema,
                m.log_time,
                serde_json::from_slice(&m.data).unwrap(),
            )
        })
        .collect()
}

#[test]
fn mcap_reads_back_with_the_right_channels_counts_times_and_values() {
    // RK4 at dt = 0.01 s and a 100 Hz log: every sample but touchdown is a step end.
    let dir = common::temp_dir("mcap");
    let (g, f) = flight(Method::Rk4 { dt: 0.01 });
    let summary = f.summary(&g, None);
    let req = LogRequest {
        mcap: Some(dir.join("flight.mcap")),
        rrd: None,
        rate: 100.0,
        folder: None,
    };
    write_flight_logs(&req, &g, &f, &summary).unwrap();
    let msgs = messages(req.mcap.as_ref().unwrap());

    let expect = [
        ("/glider/state", "glider.State"),
        ("/tf", "foxglove.FrameTransform"),
        ("/glider/pose", "foxglove.PoseInFrame"),
        ("/glider/events", "glider.Event"),
        ("/glider/summary", "glider.Summary"),
    ];
    for (topic, schema) in expect {
        assert!(
            msgs.iter().any(|m| m.0 == topic && m.1 == schema),
            "{topic} as {schema}"
        );
    }
    let t_end = summary.flight_time_s;
    // Samples at k/100 s for k = 0..floor(100 T), plus the touchdown state.
    let n_expected = (t_end * 100.0).floor() as usize + 1 + 1;
    let states: Vec<_> = msgs.iter().filter(|m| m.0 == "/glider/state").collect();
    assert_eq!(states.len(), n_expected);
    assert_eq!(msgs.iter().filter(|m| m.0 == "/tf").count(), n_expected);
    assert_eq!(msgs.iter().filter(|m| m.0 == "/glider/summary").count(), 1);
    for topic in ["/glider/state", "/tf", "/glider/pose", "/glider/events"] {
        let times: Vec<u64> = msgs.iter().filter(|m| m.0 == topic).map(|m| m.2).collect();
        assert!(
            times.windows(2).all(|w| w[0] < w[1]),
            "{topic} log times increase"
        );
    }
    let first = &states[0].3;
    let last = &states.last().unwrap().3;
    assert_eq!(first["time_s"].as_f64().unwrap(), 0.0);
    assert!((last["time_s"].as_f64().unwrap() - t_end).abs() < 1e-12);
    assert!(
        last["height_agl_ft"].as_f64().unwrap().abs() < 1e-9,
        "touchdown on the ground"
    );

    // Values: step ends of the flight at the same times.
    let traj = &f.solution.trajectory;
    for (k, m) in states.iter().enumerate().take(n_expected - 1) {
        let y = traj.states[k];
        assert!((traj.times[k] - m.3["time_s"].as_f64().unwrap()).abs() < 1e-9);
        let v = &m.3["velocity_body_ft_s"];
        let p = &m.3["position_ned_ft"];
        assert_eq!(v["u"].as_f64().unwrap(), y[idx::U]);
        assert_eq!(v["w"].as_f64().unwrap(), y[idx::W]);
        assert_eq!(p["north"].as_f64().unwrap(), y[idx::X]);
        assert_eq!(p["down"].as_f64().unwrap(), y[idx::Z]);
        assert_eq!(
            m.3["rates_body_deg_s"]["q"].as_f64().unwrap(),
            y[idx::Q].to_degrees()
        );
    }
    // The summary message is the scored result.
    let s = &msgs.iter().find(|m| m.0 == "/glider/summary").unwrap().3;
    assert_eq!(s["range_ft"].as_f64().unwrap(), summary.range_ft);
    // Launch and touchdown events bracket the others.
    let events: Vec<_> = msgs.iter().filter(|m| m.0 == "/glider/events").collect();
    assert_eq!(events[0].3["kind"], "launch");
    assert_eq!(events.last().unwrap().3["kind"], "touchdown");
    assert!(events.iter().any(|e| e.3["kind"] == "apex"));
    std::fs::remove_dir_all(&dir).ok();
}

fn stamp_seconds(t: &serde_json::Value) -> f64 {
    t["sec"].as_u64().unwrap() as f64 + t["nsec"].as_u64().unwrap() as f64 * 1e-9
}

#[test]
fn mcap_scene_and_log_channels_match_the_flight() {
    // RK4 at dt = 0.01 s and a 100 Hz log, so the sample count is known in closed form.
    let dir = common::temp_dir("scene");
    let v = common::baseline_value();
    let (g, f) = flight(Method::Rk4 { dt: 0.01 });
    let summary = f.summary(&g, None);
    let req = LogRequest {
        mcap: Some(dir.join("flight.mcap")),
        rrd: None,
        rate: 100.0,
        folder: None,
    };
    write_flight_logs(&req, &g, &f, &summary).unwrap();
    let msgs = messages(req.mcap.as_ref().unwrap());

    // The scene is written once, at launch, under Foxglove's schema name.
    let scenes: Vec<_> = msgs.iter().filter(|m| m.0 == "/glider/scene").collect();
    assert_eq!(scenes.len(), 1, "one SceneUpdate, at launch");
    assert_eq!(scenes[0].1, "foxglove.SceneUpdate");
    assert_eq!(scenes[0].2, 0);
    let entities = scenes[0].3["entities"].as_array().unwrap();
    let entity = |id: &str| {
        entities
            .iter()
            .find(|e| e["id"] == id)
            .unwrap_or_else(|| panic!("entity {id}"))
    };
    for id in ["ground", "launch_platform", "glider", "trajectory"] {
        entity(id);
    }

    // The glider: boxes in its own frame, locked to it; the wing is the file's span by the
    // mean chord S/b.
    let glider = entity("glider");
    assert_eq!(glider["frame_id"], "glider");
    assert_eq!(glider["frame_locked"], true);
    let span = v["aircraft"]["wing_span[ft]"].as_f64().unwrap();
    let chord = v["aircraft"]["wing_area[ft^2]"].as_f64().unwrap() / span;
    assert!(
        glider["cubes"].as_array().unwrap().iter().any(|c| {
            (c["size"]["y"].as_f64().unwrap() - span).abs() < 1e-12
                && (c["size"]["x"].as_f64().unwrap() - chord).abs() < 1e-12
        }),
        "a {span} ft x {chord} ft wing"
    );

    // The trajectory: one point per sample (k/100 s for k = 0..floor(100 T), then
    // touchdown), in the z-up world (north, west, height above ground).
    let traj = entity("trajectory");
    assert_eq!(traj["frame_id"], "world");
    let line = &traj["lines"][0];
    assert_eq!(line["type"], 0, "a line strip");
    let points = line["points"].as_array().unwrap();
    let n_expected = (summary.flight_time_s * 100.0).floor() as usize + 2;
    assert_eq!(points.len(), n_expected);
    assert_eq!(
        points.len(),
        msgs.iter().filter(|m| m.0 == "/glider/state").count()
    );
    let ground = v["simulation"]["ground_altitude[ft]"].as_f64().unwrap();
    let solution = &f.solution.trajectory;
    for (point, y) in [
        (&points[0], solution.states[0]),
        (points.last().unwrap(), solution.last().1),
    ] {
        // NED (x north, y east, z down, from sea level) to z-up above the ground.
        let want = [y[idx::X], -y[idx::Y], -y[idx::Z] - ground];
        let got = [
            point["x"].as_f64().unwrap(),
            point["y"].as_f64().unwrap(),
            point["z"].as_f64().unwrap(),
        ];
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-9, "{got:?} vs {want:?}");
        }
    }
    assert!(
        (points[0]["z"].as_f64().unwrap() - 50.0).abs() < 1e-9,
        "launched 50 ft up"
    );
    assert!(
        points.last().unwrap()["z"].as_f64().unwrap().abs() < 1e-9,
        "lands on the ground"
    );
    assert!(
        (points.last().unwrap()["x"].as_f64().unwrap() - summary.downrange_ft).abs() < 1e-9,
        "ends at the scored downrange"
    );

    // One foxglove.Log per event, at the event's time (1 ns stamps).
    let events: Vec<_> = msgs.iter().filter(|m| m.0 == "/glider/events").collect();
    let logs: Vec<_> = msgs.iter().filter(|m| m.0 == "/glider/log").collect();
    assert!(logs.iter().all(|l| l.1 == "foxglove.Log"));
    assert_eq!(logs.len(), events.len());
    assert!(events.len() >= 3, "launch, an apex, touchdown");
    for (log, event) in logs.iter().zip(&events) {
        let t = event.3["time_s"].as_f64().unwrap();
        assert!((stamp_seconds(&log.3["timestamp"]) - t).abs() <= 0.5e-9);
        assert_eq!(log.2, event.2, "same log time");
        let kind = event.3["kind"].as_str().unwrap();
        assert!(log.3["message"].as_str().unwrap().starts_with(kind));
        let level = if kind == "stall_onset" { 3 } else { 2 };
        assert_eq!(log.3["level"], level, "WARNING for a stall, else INFO");
    }
    assert_eq!(stamp_seconds(&logs[0].3["timestamp"]), 0.0);
    let t_last = stamp_seconds(&logs.last().unwrap().3["timestamp"]);
    assert!(
        (t_last - summary.flight_time_s).abs() <= 0.5e-9,
        "touchdown last"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn adaptive_samples_are_the_solution_at_their_times() {
    // Samples between Dop853 steps are the method advanced from the step before: compare
    // with an independent integration from launch straight to each time, at tight tolerance.
    let dir = common::temp_dir("adaptive");
    let m = Method::Dop853 {
        rtol: 1e-11,
        atol: 1e-11,
    };
    let (g, f) = flight(m);
    let summary = f.summary(&g, None);
    let req = LogRequest {
        mcap: Some(dir.join("a.mcap")),
        rrd: None,
        rate: 7.0,
        folder: None,
    };
    write_flight_logs(&req, &g, &f, &summary).unwrap();
    let rhs = |t: f64, y: &State| f.model.derivative(t, y);
    let y0 = initial_state(&f.start);
    let msgs = messages(req.mcap.as_ref().unwrap());
    let mut checked = 0;
    for msg in msgs.iter().filter(|m| m.0 == "/glider/state").step_by(37) {
        let t = msg.3["time_s"].as_f64().unwrap();
        if t == 0.0 {
            continue;
        }
        let reference = integrate(
            &rhs,
            y0,
            0.0,
            t,
            Method::Dop853 {
                rtol: 1e-13,
                atol: 1e-13,
            },
            &Never,
        )
        .unwrap()
        .trajectory
        .last()
        .1;
        let north = msg.3["position_ned_ft"]["north"].as_f64().unwrap();
        let u = msg.3["velocity_body_ft_s"]["u"].as_f64().unwrap();
        // Both are converged solutions: they agree to the tolerance accumulated over the flight.
        assert!(
            (north - reference[idx::X]).abs() < 1e-6 * reference[idx::X].abs().max(1.0),
            "t {t}"
        );
        assert!(
            (u - reference[idx::U]).abs() < 1e-6 * reference[idx::U].abs(),
            "t {t}"
        );
        checked += 1;
    }
    assert!(checked >= 5);
    std::fs::remove_dir_all(&dir).ok();
}

fn glidersim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_glidersim"))
}

#[test]
fn an_unwritable_output_path_fails_before_flying() {
    let baseline = common::repo().join("scenarios/baseline.json");
    // A folder that cannot exist: its parent is a regular file (root may create any other).
    let dir = common::temp_dir("unwritable");
    let blocker = dir.join("not-a-folder");
    std::fs::write(&blocker, b"x").unwrap();
    let target = blocker.join("x.mcap");
    // A time limit the flight cannot meet: had it flown first, that would be the error.
    let out = glidersim()
        .args([
            "fly",
            baseline.to_str().unwrap(),
            "--time-limit",
            "0.5",
            "--mcap",
            target.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("not-a-folder"), "{err}");
    assert!(err.contains("cannot write"), "{err}");
    assert!(!err.contains("cannot read"), "{err}");
    assert!(!err.contains("time limit"), "{err}");
}

#[test]
fn a_missing_output_folder_is_created() {
    let dir = common::temp_dir("created");
    let target = dir.join("new/deeper/flight.mcap");
    let baseline = common::repo().join("scenarios/baseline.json");
    let out = glidersim()
        .args([
            "fly",
            baseline.to_str().unwrap(),
            "--mcap",
            target.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&target).unwrap();
    // MCAP files begin with the magic bytes 0x89 "MCAP0" \r \n.
    assert_eq!(&bytes[..8], b"\x89MCAP0\r\n");
}

#[test]
fn killing_a_run_mid_write_leaves_no_file_under_the_final_name() {
    let dir = common::temp_dir("kill");
    let path = dir.join("big.mcap");
    let baseline = common::repo().join("scenarios/baseline.json");
    // A 6 ft-lbf flight lasts about 83 s: at 1 kHz (the largest rate) that is 83,000
    // samples, so the MCAP and the rerun log take seconds to write. Wait until the MCAP's
    // temporary file appears, then kill the run.
    let mut child = glidersim()
        .args([
            "fly",
            baseline.to_str().unwrap(),
            "--energy",
            "6",
            "--log-rate",
            "1000",
        ])
        .arg("--mcap")
        .arg(&path)
        .arg("--rrd")
        .arg(dir.join("big.rrd"))
        .spawn()
        .unwrap();
    let partial = glidersim::io::temp_path(&path, child.id());
    let started = std::time::Instant::now();
    while !partial.exists() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let finished_early = child.try_wait().unwrap().is_some();
    child.kill().ok();
    child.wait().unwrap();
    assert!(partial.exists(), "the run never started writing");
    assert!(
        !finished_early,
        "the run finished before it could be killed; make it longer"
    );
    assert!(!path.exists(), "a killed run left {}", path.display());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failed_write_leaves_neither_the_file_nor_its_temporary() {
    let dir = common::temp_dir("fail");
    let path = dir.join("x.svg");
    std::fs::write(&path, b"the previous, complete file").unwrap();
    let e = glidersim::io::write_via_temp(&path, |tmp| {
        std::fs::write(tmp, b"half a fi").unwrap();
        Err(glidersim::Error::Invalid("disk full".into()))
    });
    assert!(e.is_err());
    // What was already written is not lost, and nothing half-written is left behind.
    assert_eq!(
        std::fs::read(&path).unwrap(),
        b"the previous, complete file"
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(feature = "rerun")]
#[test]
fn rrd_is_written_atomically_beside_the_mcap() {
    let dir = common::temp_dir("rrd");
    let (g, f) = flight(Method::Dop853 {
        rtol: 1e-9,
        atol: 1e-9,
    });
    let summary = f.summary(&g, None);
    let req = LogRequest {
        mcap: None,
        rrd: Some(dir.join("f.rrd")),
        rate: 50.0,
        folder: None,
    };
    let written = write_flight_logs(&req, &g, &f, &summary).unwrap();
    assert_eq!(written, vec![dir.join("f.rrd")]);
    let bytes = std::fs::read(dir.join("f.rrd")).unwrap();
    // rerun's file header starts with its magic "RRF2".
    assert_eq!(&bytes[..4], b"RRF2");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name() != "f.rrd")
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Every message of an `.rrd`, decoded by rerun's own reader.
#[cfg(feature = "rerun")]
fn rrd_messages(path: &std::path::Path) -> Vec<rerun::log::LogMsg> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    DecoderApp::decode_eager(file)
        .unwrap()
        .map(|m| m.unwrap())
        .collect()
}

#[cfg(feature = "rerun")]
#[test]
fn rrd_carries_the_blueprint_and_the_flight_properties() {
    use rerun::log::{Chunk, LogMsg};
    use rerun::StoreKind;
    let dir = common::temp_dir("blueprint");
    let (g, f) = flight(Method::Dop853 {
        rtol: 1e-9,
        atol: 1e-9,
    });
    let summary = f.summary(&g, None);
    let req = LogRequest {
        mcap: None,
        rrd: Some(dir.join("f.rrd")),
        rate: 50.0,
        folder: None,
    };
    write_flight_logs(&req, &g, &f, &summary).unwrap();
    let msgs = rrd_messages(req.rrd.as_ref().unwrap());

    // A recording and a blueprint, both under the glider's name; the blueprint activated.
    let stores: Vec<_> = msgs
        .iter()
        .filter_map(|m| match m {
            LogMsg::SetStoreInfo(s) => Some(s.info.store_id.clone()),
            _ => None,
        })
        .collect();
    for kind in [StoreKind::Recording, StoreKind::Blueprint] {
        assert!(
            stores
                .iter()
                .any(|s| s.kind() == kind && s.application_id().as_str() == "baseline"),
            "{kind:?} store of application `baseline` in {stores:?}"
        );
    }
    let activation = msgs
        .iter()
        .find_map(|m| match m {
            LogMsg::BlueprintActivationCommand(c) => Some(c),
            _ => None,
        })
        .expect("a blueprint activation");
    assert!(activation.make_active && activation.make_default);
    assert_eq!(activation.blueprint_id.kind(), StoreKind::Blueprint);

    let chunks: Vec<(StoreKind, Chunk)> = msgs
        .iter()
        .filter_map(|m| match m {
            LogMsg::ArrowMsg(id, a) => Some((id.kind(), Chunk::from_arrow_msg(a).unwrap())),
            _ => None,
        })
        .collect();
    let component = |kind: StoreKind, path_part: &str, field: &str| -> Vec<String> {
        chunks
            .iter()
            .filter(|(k, c)| *k == kind && c.entity_path().to_string().contains(path_part))
            .flat_map(|(_, c)| {
                c.iter_component::<rerun::components::Text>(
                    rerun::ComponentIdentifier::try_new(field).unwrap(),
                )
                .flat_map(|texts| {
                    texts
                        .iter()
                        .map(|t| t.as_str().to_string())
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
            })
            .collect()
    };

    // The 3D view follows an entity that has its own boxes (the viewer tracks an entity by
    // its own bounding box).
    let tracked = component(
        StoreKind::Blueprint,
        "/EyeControls3D",
        "EyeControls3D:tracking_entity",
    );
    assert_eq!(tracked, vec!["/world/glider/body".to_string()]);
    assert!(chunks.iter().any(|(k, c)| *k == StoreKind::Recording
        && c.entity_path().to_string() == "/world/glider/body"
        && c.components()
            .contains_component("Boxes3D:half_sizes".into())));

    // Plots: the lateral channels of this symmetric flight are zero in the data and left out
    // of the plots; the longitudinal ones are shown.
    let shown = component(StoreKind::Blueprint, "/ViewContents", "ViewContents:query");
    for channel in [
        "angles/alpha",
        "angles/theta",
        "rates/q",
        "coefficients/CL",
        "speed/airspeed",
    ] {
        assert!(
            shown.contains(&format!("/plots/{channel}")),
            "{channel} plotted: {shown:?}"
        );
    }
    for channel in [
        "angles/beta",
        "angles/phi",
        "rates/p",
        "rates/r",
        "coefficients/Cn",
    ] {
        assert!(
            !shown.contains(&format!("/plots/{channel}")),
            "{channel} not plotted"
        );
        let values: Vec<f64> = chunks
            .iter()
            .filter(|(k, c)| {
                *k == StoreKind::Recording
                    && c.entity_path().to_string() == format!("/plots/{channel}")
            })
            .flat_map(|(_, c)| {
                c.iter_component::<rerun::components::Scalar>("Scalars:scalars".into())
                    .flat_map(|v| v.iter().map(|s| s.0 .0).collect::<Vec<_>>())
                    .collect::<Vec<_>>()
            })
            .collect();
        assert!(
            !values.is_empty() && values.iter().all(|v| *v == 0.0),
            "{channel} logged, zero"
        );
    }
    // Every series is named with its units in brackets.
    let names = component(StoreKind::Recording, "/plots/", "SeriesLines:names");
    // airspeed, height, four angles, three rates, six coefficients, L/D.
    assert_eq!(names.len(), 16, "{names:?}");
    assert!(
        names.iter().all(|n| n.contains('[') && n.ends_with(']')),
        "{names:?}"
    );

    // Range and flight time as recording properties, the recording named after the glider.
    let property = |field: &str| -> f64 {
        chunks
            .iter()
            .filter(|(k, c)| {
                *k == StoreKind::Recording && c.entity_path().to_string() == "/__properties/flight"
            })
            .flat_map(|(_, c)| {
                c.iter_component::<rerun::components::Scalar>(
                    rerun::ComponentIdentifier::try_new(field).unwrap(),
                )
                .flat_map(|v| v.iter().map(|s| s.0 .0).collect::<Vec<_>>())
                .collect::<Vec<_>>()
            })
            .next()
            .unwrap_or_else(|| panic!("property {field}"))
    };
    assert_eq!(property("range_ft"), summary.range_ft);
    assert_eq!(property("flight_time_s"), summary.flight_time_s);
    let name = component(StoreKind::Recording, "/__properties", "RecordingInfo:name");
    assert!(name.iter().any(|n| n.starts_with("baseline")), "{name:?}");
    std::fs::remove_dir_all(&dir).ok();
}
