//! MCAP output with JSON messages and jsonschema schemas, readable by Foxglove.
//!
//! Channels: `/glider/state` (glider.State), `/tf` (foxglove.FrameTransform, world to
//! glider), `/glider/pose` (foxglove.PoseInFrame), `/glider/events` (glider.Event),
//! `/glider/log` (foxglove.Log, one per event), `/glider/scene` (foxglove.SceneUpdate, once
//! at launch: ground, launch platform, the glider locked to its frame, the trajectory),
//! `/glider/summary` (glider.Summary). The input file is attached, and metadata
//! `glidersim` records the version and input file name. Lengths are in feet; the world
//! frame is z-up (x north, y west), the glider frame forward-left-up.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use serde_json::{json, Value};

use super::log_scene::{nanos, z_up};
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
    titled("foxglove.Quaternion", &numbers(&["x", "y", "z", "w"]))
}

fn vector3_schema() -> Value {
    titled("foxglove.Vector3", &numbers(&["x", "y", "z"]))
}

/// An object schema with a title and every property required (the layout of Foxglove's
/// published jsonschemas).
fn titled(title: &str, props: &[(&str, Value)]) -> Value {
    let mut s = object(props);
    s["title"] = json!(title);
    s
}

fn numbers<'a>(names: &[&'a str]) -> Vec<(&'a str, Value)> {
    names.iter().map(|n| (*n, number())).collect()
}

fn typed(t: &str) -> Value {
    json!({"type": t})
}

fn array_of(items: Value) -> Value {
    json!({"type": "array", "items": items})
}

/// A Foxglove enum: an integer that is one of the named constants.
fn enumeration(title: &str, values: &[(&str, u32)]) -> Value {
    let one_of: Vec<Value> = values
        .iter()
        .map(|(name, v)| json!({"title": name, "const": v}))
        .collect();
    json!({"title": title, "oneOf": one_of})
}

fn duration_schema() -> Value {
    json!({"type": "object", "title": "duration", "properties": {
        "sec": {"type": "integer"},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn color_schema() -> Value {
    titled("foxglove.Color", &numbers(&["r", "g", "b", "a"]))
}

fn pose_schema() -> Value {
    titled(
        "foxglove.Pose",
        &[
            ("position", vector3_schema()),
            ("orientation", quaternion_schema()),
        ],
    )
}

fn indices_schema() -> Value {
    array_of(json!({"type": "integer", "minimum": 0}))
}

/// jsonschema of foxglove.SceneUpdate: the structure, types and required fields of Foxglove's
/// published schema (descriptions left out), every primitive kind included.
pub fn scene_update_schema() -> Value {
    let point3 = titled("foxglove.Point3", &numbers(&["x", "y", "z"]));
    let pose = pose_schema;
    let color = color_schema;
    let arrow = titled(
        "foxglove.ArrowPrimitive",
        &[
            ("pose", pose()),
            ("shaft_length", number()),
            ("shaft_diameter", number()),
            ("head_length", number()),
            ("head_diameter", number()),
            ("color", color()),
        ],
    );
    let cube = titled(
        "foxglove.CubePrimitive",
        &[
            ("pose", pose()),
            ("size", vector3_schema()),
            ("color", color()),
        ],
    );
    let sphere = titled(
        "foxglove.SpherePrimitive",
        &[
            ("pose", pose()),
            ("size", vector3_schema()),
            ("color", color()),
        ],
    );
    let cylinder = titled(
        "foxglove.CylinderPrimitive",
        &[
            ("pose", pose()),
            ("size", vector3_schema()),
            ("bottom_scale", number()),
            ("top_scale", number()),
            ("color", color()),
        ],
    );
    let line = titled(
        "foxglove.LinePrimitive",
        &[
            (
                "type",
                enumeration(
                    "foxglove.LineType",
                    &[("LINE_STRIP", 0), ("LINE_LOOP", 1), ("LINE_LIST", 2)],
                ),
            ),
            ("pose", pose()),
            ("thickness", number()),
            ("scale_invariant", typed("boolean")),
            ("points", array_of(point3.clone())),
            ("color", color()),
            ("colors", array_of(color())),
            ("indices", indices_schema()),
        ],
    );
    let triangles = titled(
        "foxglove.TriangleListPrimitive",
        &[
            ("pose", pose()),
            ("points", array_of(point3)),
            ("color", color()),
            ("colors", array_of(color())),
            ("indices", indices_schema()),
        ],
    );
    let text = titled(
        "foxglove.TextPrimitive",
        &[
            ("pose", pose()),
            ("billboard", typed("boolean")),
            ("font_size", number()),
            ("scale_invariant", typed("boolean")),
            ("color", color()),
            ("text", typed("string")),
        ],
    );
    let model = titled(
        "foxglove.ModelPrimitive",
        &[
            ("pose", pose()),
            ("scale", vector3_schema()),
            ("color", color()),
            ("override_color", typed("boolean")),
            ("url", typed("string")),
            ("media_type", typed("string")),
            (
                "data",
                json!({"type": "string", "contentEncoding": "base64"}),
            ),
        ],
    );
    let key_value = titled(
        "foxglove.KeyValuePair",
        &[("key", typed("string")), ("value", typed("string"))],
    );
    let entity = titled(
        "foxglove.SceneEntity",
        &[
            ("timestamp", time_schema()),
            ("frame_id", typed("string")),
            ("id", typed("string")),
            ("lifetime", duration_schema()),
            ("frame_locked", typed("boolean")),
            ("metadata", array_of(key_value)),
            ("arrows", array_of(arrow)),
            ("cubes", array_of(cube)),
            ("spheres", array_of(sphere)),
            ("cylinders", array_of(cylinder)),
            ("lines", array_of(line)),
            ("triangles", array_of(triangles)),
            ("texts", array_of(text)),
            ("models", array_of(model)),
        ],
    );
    let deletion = titled(
        "foxglove.SceneEntityDeletion",
        &[
            ("timestamp", time_schema()),
            (
                "type",
                enumeration(
                    "foxglove.SceneEntityDeletionType",
                    &[("MATCHING_ID", 0), ("ALL", 1)],
                ),
            ),
            ("id", typed("string")),
        ],
    );
    let mut s = titled(
        "foxglove.SceneUpdate",
        &[
            ("deletions", array_of(deletion)),
            ("entities", array_of(entity)),
        ],
    );
    s["description"] = json!("An update to the entities displayed in a 3D scene");
    s
}

/// Foxglove log levels used for flight events.
const LOG_INFO: u32 = 2;
const LOG_WARNING: u32 = 3;

/// jsonschema of foxglove.Log (the published schema's fields: timestamp, level, message,
/// name, file, line).
pub fn log_schema() -> Value {
    let mut s = titled(
        "foxglove.Log",
        &[
            ("timestamp", time_schema()),
            (
                "level",
                enumeration(
                    "foxglove.LogLevel",
                    &[
                        ("UNKNOWN", 0),
                        ("DEBUG", 1),
                        ("INFO", LOG_INFO),
                        ("WARNING", LOG_WARNING),
                        ("ERROR", 4),
                        ("FATAL", 5),
                    ],
                ),
            ),
            ("message", typed("string")),
            ("name", typed("string")),
            ("file", typed("string")),
            ("line", json!({"type": "integer", "minimum": 0})),
        ],
    );
    s["description"] = json!("A log message");
    s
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

fn xyz(p: [f64; 3]) -> Value {
    json!({"x": p[0], "y": p[1], "z": p[2]})
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({"r": r, "g": g, "b": b, "a": a})
}

/// A pose at `p` with the identity orientation.
fn at(p: [f64; 3]) -> Value {
    json!({"position": xyz(p), "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}})
}

fn cube(center: [f64; 3], size: [f64; 3], color: Value) -> Value {
    json!({"pose": at(center), "size": xyz(size), "color": color})
}

fn label(p: [f64; 3], text: &str) -> Value {
    json!({"pose": at(p), "billboard": true, "font_size": 14.0, "scale_invariant": true,
           "color": rgba(1.0, 1.0, 1.0, 1.0), "text": text})
}

/// A scene entity with every primitive list present (empty unless given), shown from time
/// `t` [s] until replaced (zero lifetime).
fn entity(t: f64, id: &str, frame_id: &str, frame_locked: bool, parts: &[(&str, Value)]) -> Value {
    let mut e = json!({"timestamp": stamp(t), "frame_id": frame_id, "id": id,
        "lifetime": {"sec": 0, "nsec": 0}, "frame_locked": frame_locked, "metadata": [],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [], "lines": [],
        "triangles": [], "texts": [], "models": []});
    for (k, v) in parts {
        e[*k] = v.clone();
    }
    e
}

/// The world position of a sample in the z-up world frame [ft]: (north, west, height above
/// ground).
fn world_z_up(s: &Sample, ground: f64) -> [f64; 3] {
    let y = &s.state;
    z_up(
        [y[idx::X], y[idx::Y], y[idx::Z] + ground],
        unit_quaternion(y),
    )
    .0
}

/// The foxglove.SceneUpdate written once at launch. Entities (ids): `ground` (the field at
/// ground level), `launch_platform` (50 ft, behind the launch point, labelled), `glider`
/// (wing, tail, fuselage and fin boxes to scale in the `glider` frame, frame-locked so they
/// move with `/tf`) and `trajectory` (the whole flight as a line strip in the world frame,
/// one point per sample, with the touchdown labelled).
pub fn scene_update_message(glider: &Glider, samples: &[Sample], summary: &FlightSummary) -> Value {
    let ground = glider.simulation.ground_altitude;
    let f = super::log_scene::field(samples);
    // World z-up is (north, west, up): east bounds change sign.
    let ground_cube = cube(
        [
            0.5 * (f.north.0 + f.north.1),
            -0.5 * (f.east.0 + f.east.1),
            -0.05,
        ],
        [f.north.1 - f.north.0, f.east.1 - f.east.0, 0.1],
        rgba(0.43, 0.63, 0.35, 1.0),
    );
    let h = crate::sim::launch::PLATFORM_HEIGHT;
    let platform = cube(
        [-2.0, 0.0, h / 2.0],
        [4.0, 4.0, h],
        rgba(0.59, 0.47, 0.35, 1.0),
    );
    // Body (x forward, y right, z down) to the glider frame (forward, left, up).
    let parts: Vec<Value> = super::log_scene::glider_parts(glider.wing_span, glider.mean_chord())
        .iter()
        .map(|p| {
            cube(
                [p.center[0], -p.center[1], -p.center[2]],
                [
                    2.0 * p.half_size[0],
                    2.0 * p.half_size[1],
                    2.0 * p.half_size[2],
                ],
                rgba(0.9, 0.9, 0.94, 1.0),
            )
        })
        .collect();
    let points: Vec<Value> = samples.iter().map(|s| xyz(world_z_up(s, ground))).collect();
    let last = samples
        .last()
        .map(|s| world_z_up(s, ground))
        .unwrap_or([0.0; 3]);
    let strip = json!({"type": 0, "pose": at([0.0; 3]), "thickness": 2.0, "scale_invariant": true,
        "points": points, "color": rgba(1.0, 0.6, 0.1, 1.0), "colors": [], "indices": []});
    let touchdown = format!(
        "touchdown: range {:.2} ft at {:.2} s",
        summary.range_ft, summary.flight_time_s
    );
    let metadata = json!([
        {"key": "span_ft", "value": format!("{}", glider.wing_span)},
        {"key": "mean_chord_ft", "value": format!("{}", glider.mean_chord())},
        {"key": "drawing", "value": "wing b x c to scale; tail, fin and fuselage in proportion to b"}
    ]);
    let t0 = samples.first().map(|s| s.time).unwrap_or(0.0);
    json!({"deletions": [], "entities": [
        entity(t0, "ground", "world", false, &[("cubes", json!([ground_cube]))]),
        entity(t0, "launch_platform", "world", false, &[
            ("cubes", json!([platform])),
            ("texts", json!([label([-2.0, 0.0, h / 2.0], "launch platform (50 ft)")])),
        ]),
        entity(t0, "glider", "glider", true, &[("cubes", json!(parts)), ("metadata", metadata)]),
        entity(t0, "trajectory", "world", false, &[
            ("lines", json!([strip])),
            ("texts", json!([label([last[0], last[1], last[2] + 3.0], &touchdown)])),
        ]),
    ]})
}

/// The foxglove.Log message of a flight event: at the event's time, INFO (a stall onset is a
/// WARNING), "kind: detail", from `glidersim`, naming the input file (no line: 0).
pub fn log_message(e: &FlightEvent, input_file: &str) -> Value {
    let kind = serde_json::to_value(e.kind).expect("event kind serializes");
    let level = if e.kind == crate::sim::sampling::EventKind::StallOnset {
        LOG_WARNING
    } else {
        LOG_INFO
    };
    json!({"timestamp": stamp(e.time_s), "level": level,
        "message": format!("{}: {}", kind.as_str().unwrap_or("event"), e.detail),
        "name": "glidersim", "file": input_file, "line": 0})
}

fn mcap_err(path: &Path) -> impl Fn(mcap::McapError) -> Error + '_ {
    move |e| Error::Write {
        file: path.to_path_buf(),
        reason: crate::io::output::error_reason(&e),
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
            reason: crate::io::output::io_reason(&source),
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
    let log = channel(&mut w, "/glider/log", log_schema())?;
    let scene = channel(&mut w, "/glider/scene", scene_update_schema())?;
    let ground = glider.simulation.ground_altitude;
    let file_name = glider
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "input.json".into());
    let mut seq = [0u32; 7];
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
    let t0 = samples.first().map(|s| s.time).unwrap_or(0.0);
    put(
        &mut w,
        6,
        scene,
        t0,
        &scene_update_message(glider, samples, summary),
    )?;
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
            put(
                &mut w,
                5,
                log,
                events[ei].time_s,
                &log_message(&events[ei], &file_name),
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
        put(&mut w, 5, log, e.time_s, &log_message(e, &file_name))?;
    }
    let t_end = samples.last().map(|s| s.time).unwrap_or(0.0);
    put(
        &mut w,
        4,
        sum,
        t_end,
        &serde_json::to_value(summary).expect("summary serializes"),
    )?;
    w.attach(&mcap::Attachment {
        log_time: 0,
        create_time: 0,
        name: file_name.clone(),
        media_type: "application/json".into(),
        data: std::borrow::Cow::Owned(glider.source_json().into_owned().into_bytes()),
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
        reason: crate::io::output::io_reason(&source),
    })?;
    inner.get_ref().sync_all().map_err(|source| Error::Write {
        file: path.to_path_buf(),
        reason: crate::io::output::io_reason(&source),
    })?;
    Ok(())
}
