"""Type stubs of the Rust extension glidersim._glidersim (re-exported by glidersim).

Units are the course's: slug, ft, s, lbf; angles in degrees unless a name says rad. Every
result's to_dict() is exactly the object the matching CLI command prints with --json; its
top-level keys are also attributes (listed here for the common ones; the rest through
__getattr__).
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]
GliderLike = Union["Glider", PathLike, Mapping[str, Any]]
Progress = Callable[[int, int], Any]

G_STANDARD: float
"""Standard gravity of the course handout [ft/s^2] (32.174)."""
RERUN_AVAILABLE: bool
"""Whether this build writes rerun .rrd logs."""
STATE_NAMES: Tuple[str, ...]
"""Names and units of the 13 columns of Flight.states."""
defaults: Dict[str, Dict[str, Any]]
"""Every function's keyword defaults (by function name, "Flight.samples" for a method), taken
from the library's command layer (each request's Default): the signatures' defaults are these."""

class Glider:
    """A glider read from a course file or a design file (see load)."""

    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str:
        """The file it was read from ("<dict>" for a dict)."""
    @property
    def is_design(self) -> bool:
        """Whether the source is a design file (geometry) rather than a course file."""
    @property
    def wing_area(self) -> float:
        """Reference area S [ft^2]."""
    @property
    def wing_span(self) -> float:
        """Reference span b [ft]."""
    @property
    def weight(self) -> float:
        """Weight W [lbf]."""
    @property
    def mean_chord(self) -> float:
        """Mean chord c = S/b [ft]."""
    @property
    def aspect_ratio(self) -> float: ...
    @property
    def launch_energy(self) -> Optional[float]:
        """The file's launch kinetic energy [ft-lbf], or None (the 20 ft-lbf rule maximum)."""
    @property
    def ground_altitude(self) -> float:
        """Ground altitude above sea level [ft]."""
    @property
    def warnings(self) -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]:
        """The source document (course or design layout) as a dict; change it and load() it."""

class _Result:
    def to_dict(self) -> Dict[str, Any]:
        """Exactly the object the CLI's --json prints for this result."""
    def __getattr__(self, name: str) -> Any: ...

class _SummaryFields(_Result):
    # Stub-only base: the fields FlightSummary and Flight both expose.
    name: str
    range_ft: float
    """Horizontal distance from launch to ground contact [ft]."""
    downrange_ft: float
    crossrange_ft: float
    flight_time_s: float
    launch_energy_ft_lbf: Optional[float]
    launch_energy_source: Optional[str]
    launch_airspeed_ft_s: float
    max_height_agl_ft: float
    min_airspeed_ft_s: float
    max_alpha_deg: float
    stalled: bool
    touchdown_airspeed_ft_s: float
    steps: int
    rhs_evaluations: int
    integrator: str
    density_model: str
    notes: List[str]

class FlightSummary(_SummaryFields):
    """The summary of a flight (glidersim fly --json)."""

class Flight(_SummaryFields):
    """A finished flight: the summary's fields as attributes, the trajectory as arrays."""

    @property
    def summary(self) -> FlightSummary: ...
    @property
    def time(self) -> FloatArray:
        """Time since launch at each integrator step [s], shape (n,)."""
    @property
    def states(self) -> FloatArray:
        """State at each step, shape (n, 13): u, v, w [ft/s]; p, q, r [rad/s]; north, east,
        down [ft]; e0, ex, ey, ez (quaternion)."""
    @property
    def state_names(self) -> Tuple[str, ...]: ...
    @property
    def alpha(self) -> FloatArray:
        """Angle of attack at each step [deg], shape (n,)."""
    @property
    def beta(self) -> FloatArray:
        """Sideslip at each step [deg], shape (n,)."""
    @property
    def airspeed(self) -> FloatArray:
        """Airspeed at each step [ft/s], shape (n,)."""
    @property
    def height(self) -> FloatArray:
        """Height of the CG above the ground at each step [ft], shape (n,)."""
    def samples(self, rate: float = 100.0) -> Dict[str, FloatArray]:
        """The fixed-rate table of glidersim fly --csv at rate [Hz]: column name (units in
        brackets) -> array of shape (m,)."""
    def write_logs(self, *, mcap: Optional[PathLike] = None, rrd: Optional[PathLike] = None, rate: float = 100.0) -> List[str]:
        """Write the MCAP and/or rerun .rrd log sampled at rate [Hz]; returns the paths."""
    def write_mcap(self, path: PathLike, rate: float = 100.0) -> str: ...
    def write_rrd(self, path: PathLike, rate: float = 100.0) -> str: ...
    def __len__(self) -> int: ...

class Modes(_Result):
    """Linear modes (one element of glidersim modes --json)."""

    name: str

class Polar(_Result):
    """Performance and stability against alpha (one element of glidersim polar --json)."""

    name: str
    points: List[Dict[str, Any]]
    @property
    def simulated_range_ft(self) -> Optional[float]:
        """The simulated competition range [ft] the CLI prints beside the table."""

class Crosscheck(_Result):
    """Linear modes against the nonlinear simulator (glidersim crosscheck --json)."""

    name: str
    tolerances: str
    @property
    def passed(self) -> bool:
        """The JSON's "pass": every comparison within the tolerances."""

class ScoreEntry(_Result):
    """One entry of a scored field (an element of glidersim score --json)."""

    rank: Optional[int]
    name: str
    file: str
    disqualified: bool
    reason: Optional[str]
    range_ft: Optional[float]
    flight_time_s: Optional[float]
    launch_energy_ft_lbf: Optional[float]
    launch_airspeed_ft_s: Optional[float]
    rules: List[Dict[str, Any]]

class Sweep(_Result):
    """Range against launch energy (one element of glidersim sweep --json)."""

    name: str
    points: List[Dict[str, Any]]
    best: Dict[str, Any]
    cliff: Optional[Dict[str, Any]]
    robust: Optional[Dict[str, Any]]
    """The robust energy below the cliff; None when no energy of the grid flies clean."""
    gusty: Optional[Dict[str, Any]]
    warning: Optional[str]
    flights: int
    tol: float
    @property
    def energy(self) -> FloatArray:
        """The grid's launch energies [ft-lbf], shape (n,)."""
    @property
    def range(self) -> FloatArray:
        """Range at each grid energy [ft], shape (n,)."""
    @property
    def flight_time(self) -> FloatArray:
        """Flight time at each grid energy [s], shape (n,)."""

class MonteCarlo(_Result):
    """Flights through seeded gusts (one element of glidersim montecarlo --json)."""

    name: str
    runs: List[Dict[str, Any]]
    failures: List[Dict[str, Any]]
    flights: int
    seed: int
    launch_energy_ft_lbf: float
    range_ft: Dict[str, float]
    flight_time_s: Dict[str, float]
    stall_share: float
    spiral_share: float

class DesignResult(_Result):
    """A glider from geometry (glidersim design --json)."""

    name: str
    course_json: Dict[str, Any]
    rules: List[Dict[str, Any]]
    @property
    def glider(self) -> Glider:
        """The derived course file, loaded."""
    @property
    def placed_design(self) -> Optional[Glider]:
        """The design placed by the steps A4-A13 (steps=True), else None."""
    @property
    def broken_rules(self) -> List[str]: ...

class OptimizeResult(_Result):
    """The optimum of a design search (glidersim optimize --json)."""

    evaluations: int
    history: List[Dict[str, Any]]
    optimum: Dict[str, Any]
    baseline: Dict[str, Any]
    design_json: Dict[str, Any]
    course_json: Dict[str, Any]
    @property
    def design(self) -> Glider:
        """The optimum as a design-file Glider."""
    @property
    def glider(self) -> Glider:
        """The optimum's course file, loaded."""

class Report(_Result):
    """The course report written to a folder."""

    output: str
    files: List[str]
    gliders: List[Dict[str, Any]]

def load(source: Union[PathLike, Mapping[str, Any]]) -> Glider:
    """Read a course file or a design file, from a path or a dict (InputError on bad input)."""

def fly(
    glider: GliderLike,
    energy: Optional[float] = None,
    *,
    integrator: str = "dop853",
    dt: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    gust_seed: Optional[int] = None,
    atmosphere: Optional[str] = None,
    density: Optional[float] = None,
    stall: bool = True,
    ground_effect: bool = True,
    ground_effect_model: str = "lifting-line",
    gravity: float = 32.174,
    time_limit: Optional[float] = None,
    initial_from_file: bool = False,
    mcap: Optional[PathLike] = None,
    rrd: Optional[PathLike] = None,
    log_rate: float = 100.0,
) -> Flight:
    """The competition flight at energy [ft-lbf] (glidersim fly --json)."""

def modes(glider: GliderLike, *, gravity: float = 32.174, density: Optional[float] = None, cm0: str = "file") -> Modes: ...
def polar(
    glider: GliderLike,
    *,
    alpha: Tuple[float, float, float] = (-10.0, 10.0, 1.0),
    density: Optional[float] = None,
    stall: bool = True,
    cl_max: Optional[float] = None,
    fit_cl: Optional[Tuple[float, float]] = None,
    flight: bool = True,
) -> Polar: ...
def crosscheck(
    glider: GliderLike, *, trim: str = "glide", amplitude: float = 1e-3, atmosphere: Optional[str] = "constant", stall: bool = False
) -> Crosscheck: ...
def score(paths: Union[PathLike, Sequence[PathLike]]) -> List[ScoreEntry]: ...
def sweep(
    glider: GliderLike,
    *,
    energy: Tuple[float, float, float] = (0.5, 20.0, 0.5),
    tol: float = 1e-4,
    margin: Union[None, float, str] = None,
    robust_percentile: Optional[float] = None,
    robust_runs: int = 200,
    seed: int = 1,
) -> Sweep:
    """Range against launch energy; margin None is the CLI's "5%"."""

def montecarlo(
    glider: GliderLike,
    *,
    runs: int = 1000,
    seed: int = 1,
    energy: Optional[float] = None,
    threads: Optional[int] = None,
    rtol: float = 1e-5,
    bank_limit: float = 60.0,
    progress: Optional[Progress] = None,
) -> MonteCarlo: ...
def design(
    design: GliderLike,
    *,
    elements: int = 40,
    steps: bool = False,
    target_margin: float = 0.2,
    target_cn_beta: float = 0.1,
    target_cl_beta: float = -0.15,
) -> DesignResult: ...
def optimize(
    design: GliderLike,
    *,
    objective: str = "range",
    backoff: float = 1.0,
    gust_runs: int = 16,
    percentile: float = 10.0,
    population: int = 60,
    generations: int = 70,
    seed: int = 1,
    threads: Optional[int] = None,
    margin_min: float = 0.05,
    margin_max: float = 0.4,
    spiral_doubling: float = 10.0,
    cn_beta_min: float = 0.0,
    allow_divergent: bool = False,
    elements: int = 40,
    time_limit: Optional[float] = None,
    robust_constraints: bool = False,
    progress: Optional[Progress] = None,
) -> OptimizeResult:
    """Ctrl-C (or an exception from progress) stops it and raises KeyboardInterrupt."""

def report(baseline: Union[PathLike, Glider], design: Union[PathLike, Glider], output: PathLike) -> Report: ...
def write_logs(flight: Flight, *, mcap: Optional[PathLike] = None, rrd: Optional[PathLike] = None, rate: float = 100.0) -> List[str]: ...
