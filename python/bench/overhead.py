"""Python call overhead on a competition flight, measured in one run: the library's own time
(`cargo bench --bench competition -- calm_flight_10ftlbf`, divan's median of 10 samples of
100 flights) against `glidersim.fly` on the same flight (timeit, median of 10 repeats of 100
calls): the calm competition flight of scenarios/baseline-10ftlbf.json at 9.9 ft-lbf, Dop853
at rtol = atol = 1e-5, one thread.

    python python/bench/overhead.py [--check] [--no-rerun]

Prints both times and their ratio; --check exits 1 when the ratio is above 1.10. Run it on a
quiet machine: the two halves run one after the other, and load between them shows as overhead.
"""

from __future__ import annotations

import argparse
import re
import statistics
import subprocess
import sys
import timeit
from pathlib import Path

import glidersim

REPO = Path(__file__).resolve().parents[2]
FLIGHTS = 100  # flights per divan sample (benches/competition.rs FLIGHTS)
UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def seconds(cell: str) -> float:
    m = re.search(r"([0-9.]+)\s*(ns|µs|us|ms|s)\b", cell)
    if not m:
        raise ValueError(f"no time in {cell!r}")
    return float(m.group(1)) * UNITS[m.group(2)]


def library_time(cargo_args: list) -> float:
    """Median time of one flight [s] from the divan benchmark."""
    p = subprocess.run(
        ["cargo", "bench", *cargo_args, "--bench", "competition", "--", "calm_flight_10ftlbf"],
        cwd=REPO, capture_output=True, text=True, check=True,
    )
    for line in p.stdout.splitlines():
        if "calm_flight_10ftlbf" in line and "│" in line:
            # name + fastest │ slowest │ median │ mean │ samples │ iters
            cells = line.split("│")
            return seconds(cells[2]) / FLIGHTS
    raise SystemExit(f"no calm_flight_10ftlbf row in the bench output:\n{p.stdout}")


def python_time() -> float:
    """Median time of one glidersim.fly call [s]."""
    g = glidersim.load(REPO / "scenarios" / "baseline-10ftlbf.json")
    glidersim.fly(g, energy=9.9, rtol=1e-5)  # warm up
    runs = timeit.repeat(lambda: glidersim.fly(g, energy=9.9, rtol=1e-5), number=FLIGHTS, repeat=10)
    return statistics.median(runs) / FLIGHTS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 above a ratio of 1.10")
    parser.add_argument(
        "--no-rerun", action="store_true",
        help="build the bench without the rerun feature (no flight code changes; a much shorter build)",
    )
    args = parser.parse_args()
    lib = library_time(["--no-default-features"] if args.no_rerun else [])
    py = python_time()
    ratio = py / lib
    print(f"library (cargo bench calm_flight_10ftlbf): {lib * 1e3:.3f} ms per flight")
    print(f"python  (timeit glidersim.fly):            {py * 1e3:.3f} ms per flight")
    print(f"ratio python / library: {ratio:.3f} ({(ratio - 1) * 100:+.1f}%)")
    if args.check and ratio > 1.10:
        sys.exit(1)


if __name__ == "__main__":
    main()
