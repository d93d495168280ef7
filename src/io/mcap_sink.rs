//! MCAP output with JSON messages and jsonschema schemas, readable by Foxglove.
//!
//! Channels: `/glider/state` (glider.State), `/tf` (foxglove.FrameTransform, world to
//! glider), `/glider/pose` (foxglove.PoseInFrame), `/glider/events` (glider.Event),
//! `/glider/summary` (glider.Summary). The input file is attached, and metadata
//! `glidersim` records the version and input file name. Lengths are in feet; the world
//! frame is z-up (x north, y west), the glider frame forward-left-up.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use serde_json::{json, Value};

use super::logs::{nanos, z_up};
use crate::error::{Error, Result};
use crate::model::aircraft::Glider;
use crate::sim::dynamics::{idx, unit_quaternion};
use crate::sim::flight::FlightSummary;
use crate::sim::sampling::{FlightEvent, Sample};

fn number() -> Value {
    json!({"type": "number"})
}

fn object(props: &[(&str, Value)]) -> Value {
    let p: serde_json::Map<String, Value> = props
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    json!({"type": "object", "properties": p, "required": props.iter().map(|(k, _)| *k).collect::<Vec<_>>()})
}

fn vec3(names: [&str; 3]) -> Value {
    object(&[
        (names[0], number()),
        (names[1], number()),
        (names[2], number()),
    ])
}

fn time_schema() -> Value {
    json!({"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn quaternion_schema() -> Value {
    json!({"title": "foxglove.Quaternion", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}})
}

fn vector3_schema() -> Value {
    json!({"title": "foxglove.Vector3", "type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}})
}

/// jsonschema of foxglove.FrameTransform (the layout of Foxglove's published schema).
pub fn frame_transform_schema() -> Value {
    json!({"title": "foxglove.FrameTransform",
        "description": "A transform between two reference frames in 3D space",
        "type": "object", "properties": {
            "timestamp": time_schema(),
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": vector3_schema(),
            "rotation": quaternion_schema()}})
}

/// jsonschema of foxglove.PoseInFrame.
pub fn pose_in_frame_schema() -> Value {
    json!({"title": "foxglove.PoseInFrame",
        "description": "A timestamped pose for an object or reference frame in 3D space",
        "type": "object", "properties": {
            "timestamp": time_schema(),
            "frame_id": {"type": "string"},
            "pose": {"title": "foxglove.Pose", "type": "object", "properties": {
                "position": vector3_schema(), "orientation": quaternion_schema()}}}})
}

/// jsonschema of glider.State.
pub fn state_schema() -> Value {
    let mut s = object(&[
        ("time_s", number()),
        ("position_ned_ft", vec3(["north", "east", "down"])),
        ("altitude_ft", number()),
        ("height_agl_ft", number()),
        ("velocity_body_ft_s", vec3(["u", "v", "w"])),
        ("rates_body_deg_s", vec3(["p", "q", "r"])),
        (
            "quaternion",
            object(&[
                ("w", number()),
                ("x", number()),
                ("y", number()),
                ("z", number()),
            ]),
        ),
        ("euler_deg", vec3(["bank", "elevation", "heading"])),
        ("airspeed_ft_s", number()),
        ("alpha_deg", number()),
        ("beta_deg", number()),
        (
            "coefficients",
            object(&[
                ("CL", number()),
                ("CD", number()),
                ("CS", number()),
                ("Cl", number()),
                ("Cm", number()),
                ("Cn", number()),
            ]),
        ),
        ("force_body_lbf", vec3(["x", "y", "z"])),
        ("moment_body_ft_lbf", vec3(["l", "m", "n"])),
        ("load_factor", number()),
        ("lift_to_drag", number()),
    ]);
    s["title"] = json!("glider.State");
    s
}

/// jsonschema of glider.Event.
pub fn event_schema() -> Value {
    let mut s = object(&[
        (
            "kind",
            json!({"type": "string", "enum": ["launch", "apex", "stall_onset", "stall_recovery", "touchdown"]}),
        ),
        ("time_s", number()),
        ("height_agl_ft", number()),
        ("detail", json!({"type": "string"})),
    ]);
    s["title"] = json!("glider.Event");
    s
}

/// jsonschema of glider.Summary (the `fly --json` object).
pub fn summary_schema() -> Value {
    let mut s = object(&[
        ("range_ft", number()),
        ("flight_time_s", number()),
        ("name", json!({"type": "string"})),
    ]);
    s["title"] = json!("glider.Summary");
    s
}

fn stamp(t: f64) -> Value {
    let ns = nanos(t);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

/// The glider.State message of a sample.
pub fn state_message(s: &Sample, glider: &Glider) -> Value {
    let y = &s.state;
    let e = unit_quaternion(y);
    let eu = s.euler();
    let c = &s.eval.coefficients;
    let ld = &s.eval.loads;
    json!({
        "time_s": s.time,
        "position_ned_ft": {"north": y[idx::X], "east": y[idx::Y], "down": y[idx::Z]},
        "altitude_ft": -y[idx::Z],
        "height_agl_ft": s.height_agl(glider.simulation.ground_altitude),
        "velocity_body_ft_s": {"u": y[idx::U], "v": y[idx::V], "w": y[idx::W]},
        "rates_body_deg_s": {"p": y[idx::P].to_degrees(), "q": y[idx::Q].to_degrees(), "r": y[idx::R].to_degrees()},
        "quaternion": {"w": e[0], "x": e[1], "y": e[2], "z": e[3]},
        "euler_deg": {"bank": eu[0].to_degrees(), "elevation": eu[1].to_degrees(), "heading": eu[2].to_degrees()},
        "airspeed_ft_s": s.eval.airspeed,
        "alpha_deg": s.eval.flow.alpha.to_degrees(),
        "beta_deg": s.eval.flow.beta.to_degrees(),
        "coefficients": {"CL": c.cl, "CD": c.cd, "CS": c.cs, "Cl": c.croll, "Cm": c.cm, "Cn": c.cn},
        "force_body_lbf": {"x": ld.force[0], "y": ld.force[1], "z": ld.force[2]},
        "moment_body_ft_lbf": {"l": ld.moment[0], "m": ld.moment[1], "n": ld.moment[2]},
        "load_factor": s.load_factor(glider.mass.weight, glider.wing_area),
        "lift_to_drag": if c.cd != 0.0 { c.cl / c.cd } else { 0.0 },
    })
}

fn mcap_err(path: &Path) -> impl Fn(mcap::McapError) -> Error + '_ {
    move |e| Error::Write {
        file: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Write the MCAP file of a flight into `batch`.
pub fn write(
    batch: &mut crate::io::output::OutputBatch,
    path: &Path,
    glider: &Glider,
    samples: &[Sample],
    events: &[FlightEvent],
    summary: &FlightSummary,
) -> Result<()> {
    batch.write(path, |tmp| {
        let file = File::create(tmp).map_err(|source| Error::Write {
            file: path.to_path_buf(),
            reason: source.to_string(),
        })?;
        write_to(BufWriter::new(file), path, glider, samples, events, summary)
    })
}

fn write_to(
    out: BufWriter<File>,
    path: &Path,
    glider: &Glider,
    samples: &[Sample],
    events: &[FlightEvent],
    summary: &FlightSummary,
) -> Result<()> {
    let err = mcap_err(path);
    let mut w = mcap::Writer::new(out).map_err(&err)?;
    let none = BTreeMap::new();
    let channel =
        |w: &mut mcap::Writer<BufWriter<File>>, topic: &str, schema: Value| -> Result<u16> {
            let name = schema["title"]
                .as_str()
                .expect("every schema has a title")
                .to_string();
            let sid = w
                .add_schema(&name, "jsonschema", schema.to_string().as_bytes())
                .map_err(&err)?;
            w.add_channel(sid, topic, "json", &none).map_err(&err)
        };
    let state = channel(&mut w, "/glider/state", state_schema())?;
    let tf = channel(&mut w, "/tf", frame_transform_schema())?;
    let pose = channel(&mut w, "/glider/pose", pose_in_frame_schema())?;
    let ev = channel(&mut w, "/glider/events", event_schema())?;
    let sum = channel(&mut w, "/glider/summary", summary_schema())?;
    let ground = glider.simulation.ground_altitude;
    let mut seq = [0u32; 5];
    let mut put = |w: &mut mcap::Writer<BufWriter<File>>,
                   k: usize,
                   id: u16,
                   t: f64,
                   msg: &Value|
     -> Result<()> {
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: seq[k],
            log_time: nanos(t),
            publish_time: nanos(t),
        };
        seq[k] += 1;
        w.write_to_known_channel(&header, msg.to_string().as_bytes())
            .map_err(&err)
    };
    let mut ei = 0;
    for s in samples {
        // Events go in time order with the states.
        while ei < events.len() && events[ei].time_s <= s.time {
            put(
                &mut w,
                3,
                ev,
                events[ei].time_s,
                &serde_json::to_value(&events[ei]).expect("event serializes"),
            )?;
            ei += 1;
        }
        put(&mut w, 0, state, s.time, &state_message(s, glider))?;
        let y = &s.state;
        let (p, q) = z_up(
            [y[idx::X], y[idx::Y], y[idx::Z] + ground],
            unit_quaternion(y),
        );
        let translation = json!({"x": p[0], "y": p[1], "z": p[2]});
        let rotation = json!({"x": q[1], "y": q[2], "z": q[3], "w": q[0]});
        put(
            &mut w,
            1,
            tf,
            s.time,
            &json!({"timestamp": stamp(s.time), "parent_frame_id": "world", "child_frame_id": "glider",
                    "translation": translation, "rotation": rotation}),
        )?;
        put(
            &mut w,
            2,
            pose,
            s.time,
            &json!({"timestamp": stamp(s.time), "frame_id": "world",
                    "pose": {"position": translation, "orientation": rotation}}),
        )?;
    }
    for e in &events[ei..] {
        put(
            &mut w,
            3,
            ev,
            e.time_s,
            &serde_json::to_value(e).expect("event serializes"),
        )?;
    }
    let t_end = samples.last().map(|s| s.time).unwrap_or(0.0);
    put(
        &mut w,
        4,
        sum,
        t_end,
        &serde_json::to_value(summary).expect("summary serializes"),
    )?;
    let file_name = glider
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "input.json".into());
    w.attach(&mcap::Attachment {
        log_time: 0,
        create_time: 0,
        name: file_name.clone(),
        media_type: "application/json".into(),
        data: std::borrow::Cow::Borrowed(glider.source_text.as_bytes()),
    })
    .map_err(&err)?;
    let mut meta = BTreeMap::new();
    meta.insert(
        "glidersim_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    meta.insert("input_file".to_string(), glider.file.display().to_string());
    meta.insert("glider".to_string(), glider.name.clone());
    meta.insert(
        "units".to_string(),
        "ft, s, lbf, deg; world z-up (x north, y west)".to_string(),
    );
    w.write_metadata(&mcap::records::Metadata {
        name: "glidersim".into(),
        metadata: meta,
    })
    .map_err(&err)?;
    w.finish().map_err(&err)?;
    let mut inner = w.into_inner();
    use std::io::Write;
    inner.flush().map_err(|source| Error::Write {
        file: path.to_path_buf(),
        reason: source.to_string(),
    })?;
    inner.get_ref().sync_all().map_err(|source| Error::Write {
        file: path.to_path_buf(),
        reason: source.to_string(),
    })?;
    Ok(())
}
