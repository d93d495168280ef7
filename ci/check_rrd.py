"""Independent check of a glidersim .rrd with rerun's own reader (the `rerun` CLI).

`rerun rrd verify` must load the file; `rerun rrd print` must then show, beside the
recording, a blueprint store of the same application id, activated as the active and
default blueprint, with a viewport, a 3D view that tracks the glider, a 2D side view with its
bounds, time plots on `sim_time`, and the flight's range and flight time as recording
properties. Exit 1 on any failure.

Usage: check_rrd.py RERUN_EXECUTABLE FILE.rrd APPLICATION_ID
"""
import re
import subprocess
import sys


def main(rerun: str, path: str, app_id: str) -> int:
    failures = []
    verify = subprocess.run([rerun, "rrd", "verify", path], capture_output=True, text=True)
    if verify.returncode != 0:
        failures.append(f"rerun rrd verify: {verify.stdout}{verify.stderr}".strip())
    printed = subprocess.run([rerun, "rrd", "print", path], capture_output=True, text=True)
    if printed.returncode != 0:
        failures.append(f"rerun rrd print failed: {printed.stderr.strip()}")
    text = printed.stdout
    stores = re.findall(r'StoreId\(\s*(Recording|Blueprint),\s*"([^"]*)",\s*"([^"]*)"', text)
    kinds = {(kind, app) for kind, app, _ in stores}
    for kind in ["Recording", "Blueprint"]:
        if (kind, app_id) not in kinds:
            failures.append(f"no {kind} store with application id {app_id!r} (stores: {sorted(kinds)})")
    blueprint_ids = {rid for kind, _, rid in stores if kind == "Blueprint"}
    activation = re.search(r'BlueprintActivationCommand\(StoreId\(Blueprint, "[^"]*", "([^"]*)"\), '
                           r'make_active: true, make_default: true\)', text)
    if not activation or activation.group(1) not in blueprint_ids:
        failures.append("the blueprint is not activated as active and default")
    required = {
        "viewport with a root container": r"- /viewport - .*ViewportBlueprint:root_container",
        "3D view tracking an entity": r"/EyeControls3D - .*EyeControls3D:tracking_entity",
        "2D view bounds": r"/VisualBounds2D - .*VisualBounds2D:range",
        "time plot axes": r"/TimeAxis - .*TimeAxis:view_range",
        "time panel on a timeline": r"- /time_panel - .*TimePanelBlueprint:timeline",
        "range and flight time properties": r"- /__properties/flight - .*flight_time_s.*range_ft",
        "recording name": r"- /__properties - .*RecordingInfo:name",
        "series names": r"- /plots/\S+ - .*SeriesLines:names",
        "glider transforms": r"- /world/glider - .*Transform3D:translation",
    }
    for what, pattern in required.items():
        if not re.search(pattern, text):
            failures.append(f"missing: {what}")
    views = len(re.findall(r"- /view/[0-9a-f-]+ - .*ViewBlueprint:class_identifier", text))
    if views < 6:
        failures.append(f"only {views} views in the blueprint")
    for msg in failures:
        print("FAIL:", msg)
    print(f"rrd check: verified by rerun, blueprint with {views} views, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
