"""Independent check of a glidersim MCAP log with Python's `mcap` reader.

Reads every message, decodes its JSON, validates it against the channel's jsonschema,
and checks channel/schema names, counts and monotone log times. Then the Foxglove
channels' content: the foxglove.SceneUpdate (entity ids, the glider locked to its frame,
one trajectory point per state sample starting and ending at the first and last sample's
position in the z-up world) and one foxglove.Log per event at the event's time. The
Foxglove schemas are also checked to require the fields Foxglove's published schemas
require (listed here from Foxglove's documentation). Given a Foxglove layout as a second
argument, every topic and message path it names must exist in the log. Exit 1 on any failure.

Usage: check_mcap.py FILE.mcap [LAYOUT.json]
"""
import json
import sys

import jsonschema
from mcap.reader import make_reader

EXPECTED = {
    "/glider/state": "glider.State",
    "/tf": "foxglove.FrameTransform",
    "/glider/pose": "foxglove.PoseInFrame",
    "/glider/events": "glider.Event",
    "/glider/log": "foxglove.Log",
    "/glider/scene": "foxglove.SceneUpdate",
    "/glider/summary": "glider.Summary",
}

# Required fields of Foxglove's published schemas (foxglove.dev message schemas).
ENTITY_FIELDS = {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
                 "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}
LINE_FIELDS = {"type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"}
CUBE_FIELDS = {"pose", "size", "color"}
LOG_FIELDS = {"timestamp", "level", "message", "name", "file", "line"}
SCENE_IDS = {"ground", "launch_platform", "glider", "trajectory"}


def seconds(stamp):
    return stamp["sec"] + stamp["nsec"] * 1e-9


def schema_failures(name, schema):
    """The published required fields that a schema does not require."""
    out = []
    if name == "foxglove.Log":
        missing = LOG_FIELDS - set(schema.get("required", []))
        if missing:
            out.append(f"foxglove.Log schema does not require {sorted(missing)}")
    if name == "foxglove.SceneUpdate":
        entity = schema["properties"]["entities"]["items"]
        for what, item, fields in [
            ("SceneEntity", entity, ENTITY_FIELDS),
            ("LinePrimitive", entity["properties"]["lines"]["items"], LINE_FIELDS),
            ("CubePrimitive", entity["properties"]["cubes"]["items"], CUBE_FIELDS),
        ]:
            missing = fields - set(item.get("required", []))
            if missing:
                out.append(f"foxglove.{what} schema does not require {sorted(missing)}")
        if set(schema.get("required", [])) != {"deletions", "entities"}:
            out.append("foxglove.SceneUpdate schema must require deletions and entities")
    return out


def content_failures(docs):
    """Foxglove channel content against the state and event channels of the same file."""
    out = []
    states, events, logs, scenes = (docs[t] for t in
                                    ["/glider/state", "/glider/events", "/glider/log", "/glider/scene"])
    if len(scenes) != 1:
        return [f"{len(scenes)} SceneUpdate messages, expected 1 (written once at launch)"]
    entities = {e["id"]: e for e in scenes[0]["entities"]}
    if set(entities) != SCENE_IDS:
        out.append(f"scene entity ids {sorted(entities)} != {sorted(SCENE_IDS)}")
    glider = entities.get("glider")
    if glider and not (glider["frame_id"] == "glider" and glider["frame_locked"] and len(glider["cubes"]) >= 3):
        out.append("glider entity: not frame-locked boxes in the glider frame")
    traj = entities.get("trajectory")
    if traj:
        if traj["frame_id"] != "world" or len(traj["lines"]) != 1 or traj["lines"][0]["type"] != 0:
            out.append("trajectory: not one line strip in the world frame")
        else:
            points = traj["lines"][0]["points"]
            if len(points) != len(states):
                out.append(f"trajectory has {len(points)} points, {len(states)} state samples")
            for point, state, which in [(points[0], states[0], "first"), (points[-1], states[-1], "last")]:
                # z-up world: (north, west, height above ground).
                want = (state["position_ned_ft"]["north"], -state["position_ned_ft"]["east"],
                        state["height_agl_ft"])
                got = (point["x"], point["y"], point["z"])
                if max(abs(a - b) for a, b in zip(got, want)) > 1e-9:
                    out.append(f"{which} trajectory point {got} != {which} sample {want}")
    if len(logs) != len(events):
        out.append(f"{len(logs)} Log messages for {len(events)} events")
    for log, event in zip(logs, events):
        if abs(seconds(log["timestamp"]) - event["time_s"]) > 1e-9 or not log["message"].startswith(event["kind"]):
            out.append(f"log {log['message']!r} at {seconds(log['timestamp'])} s != event {event['kind']} at {event['time_s']} s")
    return out


def field(doc, dotted):
    """The value at a dotted field path of a message, or None."""
    for key in dotted.split("."):
        if not isinstance(doc, dict) or key not in doc:
            return None
        doc = doc[key]
    return doc


def layout_failures(layout_path, docs):
    """Every topic and message path the shipped Foxglove layout names exists in this log."""
    out = []
    with open(layout_path) as f:
        layout = json.load(f)
    for panel, config in layout["configById"].items():
        kind = panel.split("!")[0]
        topics = []
        if kind == "Plot":
            for p in config["paths"] + ([config["xAxisPath"]] if "xAxisPath" in config else []):
                topic, _, dotted = p["value"].partition(".")
                topics.append(topic)
                if topic in docs and docs[topic] and not isinstance(field(docs[topic][0], dotted), (int, float)):
                    out.append(f"layout {panel}: {p['value']} is not a number in the log")
        elif kind == "RosOut":
            topics.append(config["topicToRender"])
        elif kind == "3D":
            topics += list(config["topics"])
            if config["followTf"] not in ("world", "glider"):
                out.append(f"layout {panel}: follows unknown frame {config['followTf']}")
        for topic in topics:
            if topic not in EXPECTED:
                out.append(f"layout {panel}: topic {topic} is not in the log")
    return out


def main(path: str, layout: str = None) -> int:
    failures = []
    counts = {t: 0 for t in EXPECTED}
    docs = {t: [] for t in EXPECTED}
    last_time = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        if topics != EXPECTED:
            failures.append(f"channels {topics} != {EXPECTED}")
        for schema in summary.schemas.values():
            failures += schema_failures(schema.name, json.loads(schema.data))
        validators = {}
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding != "json" or schema.encoding != "jsonschema":
                failures.append(f"{channel.topic}: encodings {channel.message_encoding}/{schema.encoding}")
            v = validators.setdefault(schema.id, jsonschema.Draft7Validator(json.loads(schema.data)))
            doc = json.loads(message.data)
            errors = list(v.iter_errors(doc))
            if errors:
                failures.append(f"{channel.topic}: {errors[0].message}")
            counts[channel.topic] += 1
            if channel.topic != "/tf" and channel.topic != "/glider/pose":
                docs[channel.topic].append(doc)
            if channel.topic in last_time and message.log_time < last_time[channel.topic]:
                failures.append(f"{channel.topic}: log time goes back at {message.log_time}")
            last_time[channel.topic] = message.log_time
        attachments = list(reader.iter_attachments())
        metadata = list(reader.iter_metadata())
    n = counts["/glider/state"]
    if n < 2 or counts["/tf"] != n or counts["/glider/pose"] != n:
        failures.append(f"state/tf/pose counts {counts}")
    if counts["/glider/summary"] != 1 or counts["/glider/events"] < 2:
        failures.append(f"summary/events counts {counts}")
    if not attachments or not any(m.name == "glidersim" for m in metadata):
        failures.append("input-file attachment or glidersim metadata missing")
    failures += content_failures(docs)
    if layout:
        failures += layout_failures(layout, docs)
    for msg in failures:
        print("FAIL:", msg)
    print(f"mcap check: {sum(counts.values())} messages decoded and validated "
          f"({counts['/glider/scene']} scene, {counts['/glider/log']} log), {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
