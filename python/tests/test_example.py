"""The example design study, run end to end as a user runs it; its numbers against the CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from conftest import BASELINE_DESIGN, REPO


def test_design_study_example(cli, tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run(
        [sys.executable, str(REPO / "python" / "examples" / "design_study.py"), "--output", str(tmp_path)],
        capture_output=True, text=True, env=env, timeout=600,
    )
    assert p.returncode == 0, p.stderr
    png = tmp_path / "design_study.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    rows = json.loads((tmp_path / "design_study.json").read_text())
    # The study's ranges are the CLI's sweeps of the same two design files.
    for row, path in [(rows[0], BASELINE_DESIGN), (rows[1], tmp_path / "variant-design.json")]:
        expected = cli("sweep", path, "--energy", "1:20:0.5")[0]
        assert row["best_range_ft"] == expected["best"]["range_ft"]
        # The robust energy is optional (null when nothing flies clean).
        assert row["robust_range_ft"] == (expected["robust"] or {}).get("range_ft")
    assert rows[0]["best_range_ft"] != rows[1]["best_range_ft"]
    assert "changes the best range by" in p.stdout
