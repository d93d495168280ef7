"""Long runs: the progress callback, Ctrl-C (KeyboardInterrupt within seconds, the Rust
threads stopped; a search's best so far on it), and the GIL released while they work."""

from __future__ import annotations

import _thread
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import glidersim
from conftest import BASELINE, BASELINE_10, BASELINE_DESIGN, REPO

# A search far longer than any test (40 x 81 candidates, minutes on two cores).
LONG = dict(population=40, generations=80, elements=10)


def test_progress_is_called_with_counts():
    calls = []
    r = glidersim.optimize(BASELINE_DESIGN, population=6, generations=2, elements=6, seed=4,
                           progress=lambda done, total: calls.append((done, total)))
    assert calls and all(total == 6 * 3 for _, total in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    # The last call reports every candidate the search evaluated.
    assert calls[-1][0] == 6 * 3
    assert r.evaluations >= 6 * 3


def test_ctrl_c_during_optimize_returns_the_best_so_far_on_keyboard_interrupt():
    timer = threading.Timer(1.0, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    with pytest.raises(glidersim.SearchInterrupted) as caught:
        glidersim.optimize(BASELINE_DESIGN, **LONG)
    elapsed = time.monotonic() - start
    timer.join()
    # A KeyboardInterrupt, so a script stops as on any Ctrl-C.
    assert isinstance(caught.value, KeyboardInterrupt)
    r = caught.value.result
    assert r.stopped_early == "cancelled"
    # Stopped after its current generation, far short of the 40 x 81 budget.
    assert 40 <= r.evaluations < 40 * 81 / 4
    # The best so far is a design of its own: it passes the rules, and its course file flies
    # the range the search reports (the same check as a finished search's).
    assert all(rule["passed"] for rule in r.optimum["rules"])
    energy = r.design.launch_energy
    assert glidersim.fly(r.glider, energy=energy).range_ft == pytest.approx(
        r.optimum["at_launch_energy"]["range_ft"], rel=1e-6)
    assert elapsed < 1.0 + 5.0, f"stopped {elapsed - 1.0:.2f} s after Ctrl-C"
    # The workers are gone and nothing is left half done: the next call works as ever.
    assert glidersim.fly(BASELINE, energy=8.0).range_ft > 0


def test_an_exception_in_progress_stops_the_run():
    class Enough(Exception):
        pass

    def progress(done, total):
        if done > 0:
            raise Enough(done)

    start = time.monotonic()
    with pytest.raises(Enough):
        glidersim.optimize(BASELINE_DESIGN, progress=progress, **LONG)
    assert time.monotonic() - start < 10.0


def test_ctrl_c_during_montecarlo_stops_it_within_the_flights_in_the_air():
    # The run's token is set on Ctrl-C: no flight starts after it (1,500 flights take several
    # seconds; each lands within milliseconds), then KeyboardInterrupt instead of a result.
    calls = []
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt) as caught:
        glidersim.montecarlo(BASELINE_10, runs=1500, progress=lambda d, t: calls.append((time.monotonic(), d)))
    elapsed = time.monotonic() - start
    timer.join()
    assert "of 1500 flights" in str(caught.value)
    assert calls and calls[-1][1] < 1500
    assert elapsed < 0.5 + 1.0, f"stopped {elapsed - 0.5:.2f} s after Ctrl-C"
    # The next run is whole.
    assert glidersim.montecarlo(BASELINE_10, runs=4).flights == 4


def test_sigint_to_a_python_process_running_optimize(tmp_path):
    # A real SIGINT, after the process has written a log: the library installs no signal
    # handler (that is the CLI binary's policy), so Ctrl-C stays Python's KeyboardInterrupt.
    script = tmp_path / "long_optimize.py"
    script.write_text(textwrap.dedent(f"""
        import sys, time, glidersim
        glidersim.fly({str(BASELINE)!r}, energy=8.0).write_mcap({str(tmp_path / 'x.mcap')!r})
        def progress(done, total):
            if done:
                print("running", flush=True)
        try:
            glidersim.optimize({str(BASELINE_DESIGN)!r}, progress=progress, population=40, generations=80)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(3)
    """))
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO)
    assert p.stdout.readline().strip() == "running"
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=30)
    assert p.returncode == 3, err  # KeyboardInterrupt caught, not 130 (the library's exit)
    assert "interrupted" in out
    assert time.monotonic() - sent < 3.0


def test_the_gil_is_released_during_work():
    # While a sweep runs on another thread, this thread keeps running Python code.
    done = threading.Event()
    count = 0

    def work():
        # About 200 energies: long enough to tell on an idle machine too (0.5 s here).
        glidersim.sweep(BASELINE, energy=(0.5, 20.0, 0.1))
        done.set()

    t = threading.Thread(target=work)
    t.start()
    start = time.monotonic()
    while not done.is_set():
        count += 1
        time.sleep(0)
    t.join()
    elapsed = time.monotonic() - start
    assert elapsed > 0.1, "the sweep was too short to tell"
    # Held GIL: this loop would stall for the whole sweep (a few iterations in all).
    assert count > 1000 * elapsed
