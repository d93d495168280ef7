"""Shared helpers: the repository's scenarios and the release CLI, whose `--json` output every
binding is compared against (same inputs, identical numbers)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"
BASELINE = SCENARIOS / "baseline.json"
BASELINE_10 = SCENARIOS / "baseline-10ftlbf.json"
BASELINE_DESIGN = SCENARIOS / "baseline-design.json"


def cli_binary() -> Path:
    """The release `glidersim` binary: $GLIDERSIM_BIN, else the cargo target directory's."""
    if os.environ.get("GLIDERSIM_BIN"):
        return Path(os.environ["GLIDERSIM_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "glidersim"


@pytest.fixture(scope="session")
def cli():
    """Run the CLI: cli(*args, json=True, ok=True) -> parsed JSON (or the CompletedProcess)."""
    binary = cli_binary()
    if not binary.is_file():
        pytest.fail(
            f"the release CLI {binary} is missing: build it with `cargo build --release` "
            "(or set GLIDERSIM_BIN); every binding is checked against its --json output"
        )

    def run(*args, json_out=True, ok=True, cwd=None):
        cmd = [str(binary), *map(str, args)] + (["--json"] if json_out else [])
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd or REPO, timeout=600)
        if ok and p.returncode != 0:
            raise AssertionError(f"{cmd} failed ({p.returncode}): {p.stderr}")
        return json.loads(p.stdout) if json_out else p

    return run
