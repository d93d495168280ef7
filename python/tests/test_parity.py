"""Every function against the CLI's --json output for the same inputs: identical numbers
(the bindings hand back the library's own serde output, and JSON round-trips every f64)."""

from __future__ import annotations

import csv
import json
import io
import struct

import numpy as np
import pytest

import glidersim
from conftest import BASELINE, BASELINE_10, BASELINE_DESIGN, SCENARIOS


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({}, []),
        ({"energy": 8.0}, ["--energy", "8"]),
        ({"energy": 9.5, "integrator": "rk4", "dt": 0.005}, ["-e", "9.5", "--integrator", "rk4", "--dt", "0.005"]),
        ({"energy": 12.0, "integrator": "dopri5", "rtol": 1e-8}, ["-e", "12", "--integrator", "dopri5", "--rtol", "1e-8"]),
        ({"energy": 10.0, "gust_seed": 7}, ["-e", "10", "--gust-seed", "7"]),
        ({"atmosphere": "standard", "stall": False}, ["--atmosphere", "standard", "--no-stall"]),
        ({"density": 0.0021, "ground_effect_model": "mccormick"}, ["--density", "0.0021", "--ground-effect-model", "mccormick"]),
        ({"ground_effect": False, "gravity": 32.17}, ["--no-ground-effect", "--gravity", "32.17"]),
        ({"initial_from_file": True}, ["--initial-from-file"]),
    ],
)
def test_fly_matches_cli(cli, kwargs, flags):
    f = glidersim.fly(BASELINE_10 if "gust_seed" in kwargs else BASELINE, **kwargs)
    expected = cli("fly", BASELINE_10 if "gust_seed" in kwargs else BASELINE, *flags)
    assert f.to_dict() == expected
    assert f.summary.to_dict() == expected
    assert f.range_ft == expected["range_ft"]
    assert f.flight_time_s == expected["flight_time_s"]


def test_fly_of_a_design_file_matches_cli(cli):
    assert glidersim.fly(BASELINE_DESIGN, energy=5.0).to_dict() == cli("fly", BASELINE_DESIGN, "-e", "5")


def test_fly_from_a_dict_matches_the_file(cli):
    g = glidersim.load(glidersim.load(BASELINE).to_dict())
    d = glidersim.fly(g, energy=8.0).to_dict()
    expected = cli("fly", BASELINE, "-e", "8")
    # Only the file's name differs (a dict has none).
    assert d["range_ft"] == expected["range_ft"]
    assert {k: v for k, v in d.items() if k != "notes"} == {k: v for k, v in expected.items() if k != "notes"}


def test_samples_match_cli_csv(cli, tmp_path):
    out = tmp_path / "traj.csv"
    cli("fly", BASELINE, "-e", "8", "--csv", out, "--log-rate", "50", json_out=False)
    rows = list(csv.reader(io.StringIO(out.read_text())))
    header, values = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    s = glidersim.fly(BASELINE, energy=8.0).samples(rate=50.0)
    assert list(s) == header
    for k, name in enumerate(header):
        assert s[name].shape == (len(values),)
        np.testing.assert_array_equal(s[name], values[:, k], err_msg=name)


@pytest.mark.parametrize("kwargs, flags", [({}, []), ({"cm0": "zero", "gravity": 32.17, "density": 0.0022}, ["--cm0", "zero", "--gravity", "32.17", "--density", "0.0022"])])
def test_modes_matches_cli(cli, kwargs, flags):
    assert glidersim.modes(BASELINE, **kwargs).to_dict() == cli("modes", BASELINE, *flags)[0]


@pytest.mark.parametrize(
    "kwargs, flags",
    [({}, []), ({"alpha": (-4.0, 12.0, 2.0), "stall": False, "cl_max": 1.1, "fit_cl": (0.1, 0.8)}, ["--alpha", "-4:12:2", "--no-stall", "--cl-max", "1.1", "--fit-cl", "0.1:0.8"])],
)
def test_polar_matches_cli(cli, kwargs, flags):
    p = glidersim.polar(BASELINE, **kwargs)
    assert p.to_dict() == cli("polar", BASELINE, *flags)[0]
    # The simulated competition flight the CLI prints beside the table.
    text = cli("polar", BASELINE, *flags, json_out=False).stdout
    assert f"range {p.simulated_range_ft:.3f} ft" in text
    assert p.simulated_range_ft == glidersim.fly(BASELINE).range_ft
    assert glidersim.polar(BASELINE, flight=False).simulated_range_ft is None


def test_crosscheck_matches_cli(cli):
    c = glidersim.crosscheck(BASELINE)
    expected = cli("crosscheck", BASELINE)
    assert c.to_dict() == expected
    assert c.passed is expected["pass"] is True


def test_score_matches_cli(cli):
    entries = glidersim.score([SCENARIOS])
    expected = cli("score", SCENARIOS)
    assert [e.to_dict() for e in entries] == expected
    assert [e.rank for e in entries] == [e["rank"] for e in expected]


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({"energy": (4.0, 14.0, 1.0)}, ["--energy", "4:14:1"]),
        ({"energy": (6.0, 12.0, 0.5), "tol": 1e-3, "margin": 0.3}, ["--energy", "6:12:0.5", "--tol", "1e-3", "--margin", "0.3"]),
        ({"energy": (8.0, 11.0, 1.0), "robust_percentile": 10.0, "robust_runs": 12, "seed": 3}, ["--energy", "8:11:1", "--robust-percentile", "10", "--robust-runs", "12", "--seed", "3"]),
    ],
)
def test_sweep_matches_cli(cli, kwargs, flags):
    sw = glidersim.sweep(BASELINE, **kwargs)
    expected = cli("sweep", BASELINE, *flags)[0]
    assert sw.to_dict() == expected
    np.testing.assert_array_equal(sw.energy, [p["energy_ft_lbf"] for p in expected["points"]])
    np.testing.assert_array_equal(sw.range, [p["range_ft"] for p in expected["points"]])


def test_montecarlo_matches_cli_on_any_thread_count(cli):
    expected = cli("montecarlo", BASELINE_10, "-n", "24", "-s", "5")[0]
    assert glidersim.montecarlo(BASELINE_10, runs=24, seed=5).to_dict() == expected
    assert glidersim.montecarlo(BASELINE_10, runs=24, seed=5, threads=1).to_dict() == expected
    other = cli("montecarlo", BASELINE_10, "-n", "10", "-s", "2", "-e", "9", "--rtol", "1e-7", "--bank-limit", "45")[0]
    assert glidersim.montecarlo(BASELINE_10, runs=10, seed=2, energy=9.0, rtol=1e-7, bank_limit=45.0).to_dict() == other


def test_montecarlo_run_seed_replays_in_fly(cli):
    mc = glidersim.montecarlo(BASELINE_10, runs=4, seed=5)
    run = mc.runs[2]
    f = glidersim.fly(BASELINE_10, energy=mc.launch_energy_ft_lbf, gust_seed=run["seed"])
    assert f.range_ft == run["range_ft"]


@pytest.mark.parametrize("kwargs, flags", [({}, []), ({"elements": 12}, ["--elements", "12"]), ({"steps": True, "target_margin": 0.15}, ["--steps", "--target-margin", "0.15"])])
def test_design_matches_cli(cli, tmp_path, kwargs, flags):
    r = glidersim.design(BASELINE_DESIGN, **kwargs)
    assert r.to_dict() == cli("design", BASELINE_DESIGN, *flags)
    # The derived course file flies as the CLI's written one does.
    course = tmp_path / "course.json"
    cli("design", BASELINE_DESIGN, *flags, "-o", course, json_out=False)
    assert glidersim.fly(r.glider, energy=6.0).range_ft == cli("fly", course, "-e", "6")["range_ft"]
    assert r.broken_rules == []
    assert (r.placed_design is not None) == bool(kwargs.get("steps"))


def test_optimize_matches_cli(cli):
    kwargs = dict(population=6, generations=2, elements=6, seed=4)
    r = glidersim.optimize(BASELINE_DESIGN, **kwargs)
    expected = cli("optimize", BASELINE_DESIGN, "-p", "6", "-g", "2", "--elements", "6", "-s", "4")

    def without_wall_time(d):
        # Wall times differ from run to run; everything else is the seed's.
        d = dict(d, elapsed_s=None)
        d["history"] = [dict(h, elapsed_s=None) for h in d["history"]]
        return d

    assert without_wall_time(r.to_dict()) == without_wall_time(expected)
    assert r.design.is_design and not r.glider.is_design
    assert r.evaluations == expected["evaluations"]


def test_report_matches_cli(cli, tmp_path):
    r = glidersim.report(BASELINE, BASELINE_DESIGN, tmp_path / "py")
    printed = cli("report", BASELINE, BASELINE_DESIGN, "-o", tmp_path / "cli", json_out=False).stdout
    names = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.split("/")[-1] for p in r.files) == names
    for name in ["report.md", "report.html"]:
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text()
    for g in r.gliders:
        line = f"  {g['role']}: {g['name']} at {g['energy_ft_lbf']:.3f} ft-lbf: range {g['range_ft']:.2f} ft in {g['flight_time_s']:.2f} s"
        assert line in printed


def mcap_data(path):
    """An MCAP file's data section (every message, byte for byte) and its size. The summary
    after it lists the schemas in hash-map order, which differs from run to run."""
    b = path.read_bytes()
    assert b[:8] == b[-8:] == b"\x89MCAP0\r\n"
    footer = b[-8 - 29 :]  # opcode 0x02, length 20, summary_start, summary_offset_start, crc
    assert footer[0] == 0x02
    summary_start = struct.unpack("<Q", footer[9:17])[0]
    return b[:summary_start], len(b)


def test_mcap_log_matches_cli(cli, tmp_path):
    cli("fly", BASELINE, "-e", "8", "--mcap", tmp_path / "cli.mcap", "--log-rate", "25", json_out=False)
    f = glidersim.fly(BASELINE, energy=8.0)
    assert f.write_mcap(tmp_path / "py.mcap", rate=25.0) == str(tmp_path / "py.mcap")
    expected = mcap_data(tmp_path / "cli.mcap")
    assert len(expected[0]) > 100_000
    assert mcap_data(tmp_path / "py.mcap") == expected
    # Written during the flight, as with the CLI's flags.
    glidersim.fly(BASELINE, energy=8.0, mcap=tmp_path / "fly.mcap", log_rate=25.0)
    assert mcap_data(tmp_path / "fly.mcap") == expected


@pytest.mark.skipif(not glidersim.RERUN_AVAILABLE, reason="built without the rerun feature")
def test_rrd_log_is_written(cli, tmp_path):
    f = glidersim.fly(BASELINE, energy=8.0)
    written = glidersim.write_logs(f, mcap=tmp_path / "a.mcap", rrd=tmp_path / "a.rrd", rate=25.0)
    assert written == [str(tmp_path / "a.mcap"), str(tmp_path / "a.rrd")]
    cli("fly", BASELINE, "-e", "8", "--rrd", tmp_path / "cli.rrd", "--log-rate", "25", json_out=False)
    py_rrd, cli_rrd = (tmp_path / "a.rrd").read_bytes(), (tmp_path / "cli.rrd").read_bytes()
    # rerun's encoding starts with its magic; the recording ids differ per run, the size barely.
    assert py_rrd[:4] == cli_rrd[:4] == b"RRF2"
    assert abs(len(py_rrd) - len(cli_rrd)) < 0.01 * len(cli_rrd)


def test_sweep_without_a_clean_energy_has_no_robust_energy(cli):
    # Every energy of the grid stalls: no robust energy (None), as the CLI's null.
    sw = glidersim.sweep(BASELINE, energy=(16.0, 20.0, 1.0))
    expected = cli("sweep", BASELINE, "--energy", "16:20:1")[0]
    assert sw.to_dict() == expected
    assert sw.robust is None and expected["robust"] is None


def test_a_dict_glider_is_named_as_loaded(cli):
    # The command layer reads files: a dict is flown from a temporary copy, which no result
    # or error names.
    g = glidersim.load(glidersim.load(BASELINE).to_dict())
    m = glidersim.modes(g).to_dict()
    expected = cli("modes", BASELINE)[0]
    assert m["file"] == "<dict>"
    assert {k: v for k, v in m.items() if k != "file"} == {k: v for k, v in expected.items() if k != "file"}
    with pytest.raises(glidersim.FlightError) as e:
        glidersim.fly(g, energy=8.0, time_limit=0.5)
    assert "glidersim-py-" not in str(e.value)


def test_a_glider_flies_as_loaded_after_its_file_changes(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(BASELINE.read_text())
    g = glidersim.load(path)
    before = glidersim.fly(g, energy=8.0).to_dict()
    doc = g.to_dict()
    doc["aircraft"]["weight[lbf]"] *= 1.5
    path.write_text(json.dumps(doc))
    # The Glider is the document as read; the changed file is a new glider.
    assert glidersim.fly(g, energy=8.0).to_dict() == before
    assert glidersim.fly(path, energy=8.0).range_ft != before["range_ft"]
