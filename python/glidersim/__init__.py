"""glidersim: flight dynamics for glider design competitions, from Python.

The Rust library behind the ``glidersim`` command line, with the same defaults: every
function here returns what the matching command prints with ``--json`` (``to_dict()``), as
objects whose fields are attributes. Units are the course's: slug, ft, s, lbf; angles in
degrees unless a name says otherwise.

Quick start::

    import glidersim
    g = glidersim.load("scenarios/baseline.json")
    f = glidersim.fly(g, energy=8.0)
    print(f.range_ft, f.flight_time_s)      # the summary of `glidersim fly --json`
    f.time, f.height, f.airspeed, f.alpha   # NumPy arrays at the integrator's steps

Functions: load, fly, modes, polar, crosscheck, score, sweep, montecarlo, design, optimize,
report, write_logs. Errors: Error and its subclasses InputError, ParameterError, FlightError,
WriteError (see glidersim.errors).
"""

from . import errors
from ._glidersim import (
    G_STANDARD,
    RERUN_AVAILABLE,
    STATE_NAMES,
    Crosscheck,
    DesignResult,
    Flight,
    FlightSummary,
    Glider,
    Modes,
    MonteCarlo,
    OptimizeResult,
    Polar,
    Report,
    ScoreEntry,
    Sweep,
    crosscheck,
    design,
    fly,
    load,
    modes,
    montecarlo,
    optimize,
    polar,
    report,
    score,
    sweep,
    write_logs,
    defaults,
)
from .errors import (
    Error,
    FlightError,
    InputError,
    InputWarning,
    NoFeasibleDesign,
    SearchInterrupted,
    ParameterError,
    WriteError,
)

__version__ = "0.1.0"

__all__ = [
    "G_STANDARD",
    "RERUN_AVAILABLE",
    "STATE_NAMES",
    "Crosscheck",
    "DesignResult",
    "Error",
    "Flight",
    "FlightError",
    "FlightSummary",
    "Glider",
    "InputError",
    "InputWarning",
    "Modes",
    "MonteCarlo",
    "OptimizeResult",
    "ParameterError",
    "Polar",
    "Report",
    "ScoreEntry",
    "Sweep",
    "WriteError",
    "NoFeasibleDesign",
    "SearchInterrupted",
    "defaults",
    "crosscheck",
    "design",
    "errors",
    "fly",
    "load",
    "modes",
    "montecarlo",
    "optimize",
    "polar",
    "report",
    "score",
    "sweep",
    "write_logs",
]
