//! `glidersim._glidersim`: the Python face of the glidersim library (PyO3).
//!
//! Every function here is "build the command's request of the library's command layer
//! (`glidersim::app`) from keyword arguments -> run it with the GIL released -> convert the
//! typed outcome". Results are the library's own serde output, so `to_dict()` holds exactly the
//! numbers of the CLI's `--json`. The keyword defaults are the requests' `Default`s
//! (`glidersim.defaults`, built below and compared with every signature by the tests);
//! `commands.rs` holds only the Python spelling of the requests' choices and the input file of a
//! glider argument.

use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

use glidersim::app;
use pyo3::exceptions::{PyAttributeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use pyo3::IntoPyObjectExt;
use serde_json::Value;

mod commands;
mod convert;
mod errors;
mod interrupt;

use convert::{json_to_py, to_value};
use errors::{param_error, to_py_err};

/// Run `f` without the GIL and turn a library error into the Python exception.
fn detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    F: FnOnce() -> glidersim::Result<T> + Send,
    T: Send,
{
    py.detach(f).map_err(|e| to_py_err(py, e))
}

// ---------------------------------------------------------------------------------------
// Gliders
// ---------------------------------------------------------------------------------------

/// A glider read from a course file (derivatives) or a design file (geometry and materials,
/// turned into derivatives by the lifting line as `glidersim fly design.json` does).
///
/// Made by :func:`load`; every function that takes a glider also takes a path or a dict and
/// loads it. Units are the course's: slug, ft, s, lbf.
#[pyclass(frozen, module = "glidersim")]
pub struct Glider {
    pub(crate) glider: Arc<glidersim::Glider>,
    /// Present when the source is a design file: `design` and `optimize` need it.
    pub(crate) design: Option<Arc<glidersim::design::Design>>,
    /// The source document as read (course or design layout), for `to_dict()`.
    pub(crate) source: Value,
    /// Size and modification time of the file when it was read (None: not read from a file),
    /// so that a request can name the file while it is unchanged.
    pub(crate) stamp: Option<commands::Stamp>,
}

#[pymethods]
impl Glider {
    /// `aircraft.name` (course file) or `name` (design file), else the file stem.
    #[getter]
    fn name(&self) -> &str {
        &self.glider.name
    }
    /// The file it was read from (``"<dict>"`` for a dict).
    #[getter]
    fn file(&self) -> String {
        self.glider.file.display().to_string()
    }
    /// Whether the source is a design file (geometry) rather than a course file.
    #[getter]
    fn is_design(&self) -> bool {
        self.design.is_some()
    }
    /// Reference (wing) area S [ft^2].
    #[getter]
    fn wing_area(&self) -> f64 {
        self.glider.wing_area
    }
    /// Reference span b [ft].
    #[getter]
    fn wing_span(&self) -> f64 {
        self.glider.wing_span
    }
    /// Weight W [lbf].
    #[getter]
    fn weight(&self) -> f64 {
        self.glider.mass.weight
    }
    /// Mean chord c = S/b [ft].
    #[getter]
    fn mean_chord(&self) -> f64 {
        self.glider.mean_chord()
    }
    /// Aspect ratio b^2/S.
    #[getter]
    fn aspect_ratio(&self) -> f64 {
        self.glider.aspect_ratio()
    }
    /// The file's launch kinetic energy [ft-lbf], or None (then flights use the 20 ft-lbf
    /// rule maximum).
    #[getter]
    fn launch_energy(&self) -> Option<f64> {
        self.glider.launch_energy
    }
    /// Ground altitude above sea level [ft].
    #[getter]
    fn ground_altitude(&self) -> f64 {
        self.glider.simulation.ground_altitude
    }
    /// Warnings about the file (unknown keys); also issued as :class:`InputWarning` on load.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.glider.warnings.clone()
    }
    /// The source document as a dict (course or design layout, as read). Change it and pass
    /// it to :func:`load` for a variant of this glider.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.source)
    }
    fn __repr__(&self) -> String {
        let g = &self.glider;
        format!(
            "Glider({:?}, file={:?}, {}wing_area={:?} ft^2, wing_span={:?} ft, weight={:?} lbf)",
            g.name,
            g.file.display().to_string(),
            if self.design.is_some() {
                "design, "
            } else {
                ""
            },
            g.wing_area,
            g.wing_span,
            g.mass.weight
        )
    }
}

/// What a function given as "a glider" received: a Glider, or a path or dict to load.
pub(crate) fn glider_arg(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Py<Glider>> {
    if let Ok(g) = obj.cast::<Glider>() {
        return Ok(g.clone().unbind());
    }
    Py::new(py, load_glider(py, obj)?)
}

/// Read a path (str or os.PathLike) or a dict into a [`Glider`].
fn load_glider(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Glider> {
    let (text, path, stamp) = if source.cast::<PyDict>().is_ok() {
        let json = py.import("json")?;
        let text: String = json.call_method1("dumps", (source,))?.extract()?;
        (text, PathBuf::from("<dict>"), None)
    } else if let Ok(path) = source.extract::<PathBuf>() {
        // Before the read: a change after it then shows as a different stamp.
        let stamp = commands::stamp(&path);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            to_py_err(
                py,
                glidersim::Error::Io {
                    file: path.clone(),
                    source: e,
                },
            )
        })?;
        (text, path, stamp)
    } else {
        return Err(PyTypeError::new_err(format!(
            "a glider is a glidersim.Glider, a path (str or os.PathLike) or a dict, not {}",
            source.get_type().name()?
        )));
    };
    let glider = py
        .detach(|| commands::load(&text, &path))
        .map_err(|e| to_py_err(py, e))?;
    if !glider.0.warnings.is_empty() {
        let warnings = py.import("warnings")?;
        let category = py.import("glidersim.errors")?.getattr("InputWarning")?;
        for w in &glider.0.warnings {
            warnings.call_method1("warn", (w.as_str(), &category, 2))?;
        }
    }
    // The document itself; it parsed as JSON above, so this cannot fail.
    let source = serde_json::from_str(&text).unwrap_or(Value::Null);
    Ok(Glider {
        glider: Arc::new(glider.0),
        design: glider.1.map(Arc::new),
        source,
        stamp,
    })
}

/// Read a glider: a course file (derivatives) or a design file (geometry; derived with the
/// lifting line at its default grid, as the CLI does), from a path or from a dict in
/// either layout.
///
/// Raises InputError (with .file, .field, .reason) for a file that cannot be read or a field
/// that is missing, mistyped or out of its domain; unknown keys are InputWarning warnings.
#[pyfunction]
#[pyo3(signature = (source))]
fn load(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Glider> {
    load_glider(py, source)
}

// ---------------------------------------------------------------------------------------
// Results: the library's serde output behind attributes
// ---------------------------------------------------------------------------------------

/// The attribute `name` of a result's data, or AttributeError.
fn data_attr<'py>(
    py: Python<'py>,
    data: &Value,
    class: &str,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    match data.get(name) {
        Some(v) => json_to_py(py, v),
        None => Err(PyAttributeError::new_err(format!(
            "'{class}' object has no attribute '{name}'"
        ))),
    }
}

/// `Class(key=value, ...)` over the listed keys that are scalars.
fn data_repr(class: &str, data: &Value, keys: &[&str]) -> String {
    let parts: Vec<String> = keys
        .iter()
        .filter_map(|k| {
            let v = data.get(*k)?;
            let text = match v {
                Value::String(s) => format!("{s:?}"),
                Value::Number(n) => n.to_string(),
                Value::Bool(b) => if *b { "True" } else { "False" }.to_string(),
                Value::Null => "None".to_string(),
                Value::Array(a) => format!("[{} items]", a.len()),
                Value::Object(_) => "{...}".to_string(),
            };
            Some(format!("{k}={text}"))
        })
        .collect();
    format!("{class}({})", parts.join(", "))
}

/// `dir()` of a result: its class's methods and properties, then its data's keys (which
/// `__getattr__` serves), so that completion in a notebook offers both.
fn dir_with(obj: &Bound<'_, PyAny>, data: &Value) -> PyResult<Vec<String>> {
    let mut names: Vec<String> = obj.get_type().dir()?.extract()?;
    if let Some(o) = data.as_object() {
        names.extend(o.keys().cloned());
    }
    names.sort();
    names.dedup();
    Ok(names)
}

/// A result class: the JSON the CLI prints for the command (`to_dict()`), its top-level keys
/// as attributes, a short `repr` over `repr_keys`, and any extra fields and methods.
macro_rules! result_class {
    (
        $(#[$meta:meta])*
        $name:ident, repr = [$($key:literal),*],
        fields { $($field:ident : $fty:ty),* $(,)? },
        methods { $($methods:tt)* }
    ) => {
        $(#[$meta])*
        #[pyclass(frozen, module = "glidersim")]
        pub struct $name {
            pub(crate) data: Value,
            $(pub(crate) $field: $fty,)*
        }

        #[pymethods]
        impl $name {
            /// The result as a dict: exactly the object the CLI's `--json` prints for it.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                json_to_py(py, &self.data)
            }
            fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
                data_attr(py, &self.data, stringify!($name), name)
            }
            fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
                dir_with(slf.as_any(), &slf.get().data)
            }
            fn __repr__(&self) -> String {
                data_repr(stringify!($name), &self.data, &[$($key),*])
            }
            $($methods)*
        }
    };
}

result_class! {
    /// The summary of a flight, as `glidersim fly --json` prints it: range_ft, downrange_ft,
    /// crossrange_ft [ft], flight_time_s [s], launch_energy_ft_lbf [ft-lbf],
    /// launch_airspeed_ft_s, min_airspeed_ft_s, touchdown_airspeed_ft_s [ft/s],
    /// max_height_agl_ft [ft], max_alpha_deg [deg], stalled, notes, ...
    FlightSummary, repr = ["name", "range_ft", "flight_time_s", "launch_energy_ft_lbf", "stalled"],
    fields {},
    methods {}
}

result_class! {
    /// One glider's linear modes, as one element of `glidersim modes --json`: the [A] and [B]
    /// matrices, every mode (eigenvalue [1/s], damping, frequency [rad/s], period [s], time to
    /// half or double [s]), the closed-form approximations and the handling qualities.
    Modes, repr = ["name", "density_slug_ft3"],
    fields {},
    methods {}
}

result_class! {
    /// The static performance and stability table against angle of attack, as one element of
    /// `glidersim polar --json`: points (alpha [deg], CL, CD, Cm, velocity [ft/s], ...), the
    /// drag polar fit, stall speed and best glide. `simulated_range_ft` (not in the CLI's JSON)
    /// is the 6-DOF competition range [ft] the CLI prints beside the table.
    Polar, repr = ["name", "density"],
    fields { simulated_range: Option<f64> },
    methods {
        /// Range of the simulated competition flight [ft] (None with flight=False or when it
        /// failed).
        #[getter]
        fn simulated_range_ft(&self) -> Option<f64> {
            self.simulated_range
        }
    }
}

result_class! {
    /// The cross-check of the linear modes against the nonlinear simulator, as
    /// `glidersim crosscheck --json` prints it. `passed` is the JSON's `pass` (a Python keyword).
    Crosscheck, repr = ["name", "pass", "tolerances"],
    fields {},
    methods {
        /// Whether every comparison is within the tolerances (the CLI exits 1 otherwise).
        #[getter]
        fn passed(&self) -> bool {
            self.data.get("pass").and_then(Value::as_bool).unwrap_or(false)
        }
    }
}

result_class! {
    /// One entry of a scored field, as one element of `glidersim score --json`: rank, name,
    /// file, range_ft [ft], flight_time_s [s], status, disqualified, reason, rules.
    ScoreEntry, repr = ["rank", "name", "range_ft", "flight_time_s", "disqualified"],
    fields {},
    methods {}
}

result_class! {
    /// Range against launch energy, as one element of `glidersim sweep --json`: points
    /// (energy_ft_lbf [ft-lbf], range_ft [ft], flight_time_s [s], stalled, looped), best,
    /// cliff, robust, gusty. The arrays `energy`, `range`, `flight_time` are the points as
    /// NumPy arrays, for plotting.
    Sweep, repr = ["name", "flights", "tol"],
    fields {},
    methods {
        /// The grid's launch energies [ft-lbf], shape (n,).
        #[getter]
        fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            point_column(py, &self.data, "energy_ft_lbf")
        }
        /// Range at each grid energy [ft], shape (n,).
        #[getter]
        fn range<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            point_column(py, &self.data, "range_ft")
        }
        /// Flight time at each grid energy [s], shape (n,).
        #[getter]
        fn flight_time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            point_column(py, &self.data, "flight_time_s")
        }
    }
}

/// One numeric field of a sweep's points as a float64 array.
fn point_column<'py>(py: Python<'py>, data: &Value, key: &str) -> PyResult<Bound<'py, PyAny>> {
    let column: Vec<f64> = data
        .get("points")
        .and_then(Value::as_array)
        .map(|points| {
            points
                .iter()
                .map(|p| p.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN))
                .collect()
        })
        .unwrap_or_default();
    convert::array(py, &column, None)
}

result_class! {
    /// Competition flights through the file's seeded gusts, as one element of
    /// `glidersim montecarlo --json`: runs (seed, range_ft [ft], flight_time_s [s], stalled,
    /// spiralled, ...), statistics of range and time, failures.
    MonteCarlo, repr = ["name", "energy_ft_lbf", "seed"],
    fields {},
    methods {}
}

result_class! {
    /// A glider from geometry, as `glidersim design --json` prints it: parts and mass
    /// properties, rule checks, design trim, derivatives and `course_json` (the course file).
    /// `glider` is that course file loaded, ready to fly; `steps` is the design steps' placed
    /// design (a Glider) when steps=True, else None.
    DesignResult, repr = ["name"],
    fields { glider_: Py<Glider>, steps_design: Option<Py<Glider>> },
    methods {
        /// The derived course file, loaded (what `design -o x.json` then `fly x.json` flies).
        #[getter]
        fn glider(&self, py: Python<'_>) -> Py<Glider> {
            self.glider_.clone_ref(py)
        }
        /// The design the steps A4-A13 placed (a design-file Glider), or None without steps.
        #[getter]
        fn placed_design(&self, py: Python<'_>) -> Option<Py<Glider>> {
            self.steps_design.as_ref().map(|g| g.clone_ref(py))
        }
        /// Rules the design breaks (the CLI exits 1 when any), as their descriptions.
        #[getter]
        fn broken_rules(&self) -> Vec<String> {
            self.data
                .get("rules")
                .and_then(Value::as_array)
                .map(|rules| {
                    rules
                        .iter()
                        .filter(|r| r.get("passed").and_then(Value::as_bool) == Some(false))
                        .filter_map(|r| r.get("rule").and_then(Value::as_str).map(String::from))
                        .collect()
                })
                .unwrap_or_default()
        }
    }
}

result_class! {
    /// The optimum of a design search, as `glidersim optimize --json` prints it: options,
    /// variables, best_x, history (per generation), evaluations, optimum and baseline
    /// (assessments with range [ft] and stability), design_json and course_json. `design` and
    /// `glider` are those two documents loaded.
    OptimizeResult, repr = ["evaluations"],
    fields { design_: Py<Glider>, glider_: Py<Glider> },
    methods {
        /// The optimum as a design-file Glider (what `optimize -o` writes).
        #[getter]
        fn design(&self, py: Python<'_>) -> Py<Glider> {
            self.design_.clone_ref(py)
        }
        /// The optimum's course file, loaded (what `optimize --course` writes).
        #[getter]
        fn glider(&self, py: Python<'_>) -> Py<Glider> {
            self.glider_.clone_ref(py)
        }
    }
}

result_class! {
    /// The course report of a baseline and a new glider: `files` written (report.md,
    /// report.html, the figures) and, per glider, its competition flight (role, name,
    /// energy_ft_lbf [ft-lbf], range_ft [ft], flight_time_s [s], stalled; or error).
    Report, repr = ["output"],
    fields {},
    methods {}
}

// ---------------------------------------------------------------------------------------
// Flights
// ---------------------------------------------------------------------------------------

/// Names and units of the 13 columns of `Flight.states`.
const STATE_NAMES: [&str; 13] = [
    "u[ft/s]",
    "v[ft/s]",
    "w[ft/s]",
    "p[rad/s]",
    "q[rad/s]",
    "r[rad/s]",
    "north[ft]",
    "east[ft]",
    "down[ft]",
    "e0",
    "ex",
    "ey",
    "ez",
];

/// Per-step quantities of a flight, computed on first access.
struct Steps {
    alpha_deg: Vec<f64>,
    beta_deg: Vec<f64>,
    airspeed: Vec<f64>,
}

/// A finished flight: its summary (the fields of `glidersim fly --json` are attributes, and
/// `to_dict()` is that JSON) and its trajectory at the integrator's steps as NumPy arrays.
///
/// Arrays (n = number of integrator steps, launch and touchdown included):
///   time      (n,)     time since launch [s]
///   states    (n, 13)  the state: u, v, w [ft/s] body velocity; p, q, r [rad/s] body rates;
///                      north, east, down [ft] position of the CG; e0, ex, ey, ez quaternion
///                      (columns named in `state_names`)
///   alpha     (n,)     angle of attack [deg]
///   beta      (n,)     sideslip [deg]
///   airspeed  (n,)     airspeed [ft/s]
///   height    (n,)     height of the CG above the ground [ft]
/// `samples(rate)` gives the fixed-rate table of `glidersim fly --csv` instead.
#[pyclass(frozen, module = "glidersim")]
pub struct Flight {
    pub(crate) glider: Arc<glidersim::Glider>,
    pub(crate) flight: glidersim::Flight,
    pub(crate) summary: glidersim::FlightSummary,
    pub(crate) data: Value,
    steps: OnceLock<Steps>,
}

impl Flight {
    pub(crate) fn new(
        glider: Arc<glidersim::Glider>,
        flight: glidersim::Flight,
        summary: glidersim::FlightSummary,
    ) -> PyResult<Self> {
        let data = to_value(&summary)?;
        Ok(Flight {
            glider,
            flight,
            summary,
            data,
            steps: OnceLock::new(),
        })
    }

    fn steps(&self) -> &Steps {
        self.steps.get_or_init(|| {
            let traj = &self.flight.solution.trajectory;
            let mut s = Steps {
                alpha_deg: Vec::with_capacity(traj.times.len()),
                beta_deg: Vec::with_capacity(traj.times.len()),
                airspeed: Vec::with_capacity(traj.times.len()),
            };
            for (t, y) in traj.times.iter().zip(&traj.states) {
                let e = self.flight.model.evaluate(*t, y);
                s.alpha_deg.push(e.flow.alpha.to_degrees());
                s.beta_deg.push(e.flow.beta.to_degrees());
                s.airspeed.push(e.airspeed);
            }
            s
        })
    }
}

#[pymethods]
impl Flight {
    /// The summary (as `glidersim fly --json` prints it).
    #[getter]
    fn summary(&self, py: Python<'_>) -> PyResult<Py<FlightSummary>> {
        Py::new(
            py,
            FlightSummary {
                data: self.data.clone(),
            },
        )
    }
    /// Time since launch at each integrator step [s], shape (n,).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::array(py, &self.flight.solution.trajectory.times, None)
    }
    /// The state at each step, shape (n, 13): u, v, w [ft/s], p, q, r [rad/s], north, east,
    /// down [ft], e0, ex, ey, ez (see `state_names`).
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let states = &self.flight.solution.trajectory.states;
        let flat: Vec<f64> = states.iter().flat_map(|y| y.iter().copied()).collect();
        convert::array(py, &flat, Some((states.len(), 13)))
    }
    /// Names and units of the columns of `states`.
    #[getter]
    fn state_names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, STATE_NAMES)
    }
    /// Angle of attack at each step [deg], shape (n,).
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::array(py, &self.steps().alpha_deg, None)
    }
    /// Sideslip angle at each step [deg], shape (n,).
    #[getter]
    fn beta<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::array(py, &self.steps().beta_deg, None)
    }
    /// Airspeed at each step [ft/s], shape (n,).
    #[getter]
    fn airspeed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        convert::array(py, &self.steps().airspeed, None)
    }
    /// Height of the CG above the ground at each step [ft], shape (n,).
    #[getter]
    fn height<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let ground = self.glider.simulation.ground_altitude;
        let h: Vec<f64> = self
            .flight
            .solution
            .trajectory
            .states
            .iter()
            .map(|y| -y[glidersim::sim::idx::Z] - ground)
            .collect();
        convert::array(py, &h, None)
    }
    /// The flight at a fixed rate, as `glidersim fly --csv` writes it: a dict from the CSV's
    /// column names (units in brackets: "time[s]", "height_agl[ft]", "alpha[deg]", ...) to
    /// arrays of shape (m,), m = samples at `rate` [Hz] plus touchdown.
    #[pyo3(signature = (rate = 100.0))]
    fn samples<'py>(&self, py: Python<'py>, rate: f64) -> PyResult<Bound<'py, PyDict>> {
        let _running = errors::Running::function("samples");
        let rows = detached(py, || {
            let samples = glidersim::sim::sample(&self.flight, rate)?;
            Ok(samples
                .iter()
                .map(|s| glidersim::io::trajectory_row(&self.flight, &self.glider, s))
                .collect::<Vec<_>>())
        })?;
        let out = PyDict::new(py);
        for (k, name) in glidersim::io::TRAJECTORY_COLUMNS.iter().enumerate() {
            let column: Vec<f64> = rows.iter().map(|r| r[k]).collect();
            out.set_item(name, convert::array(py, &column, None)?)?;
        }
        Ok(out)
    }
    /// Write the flight's logs: an MCAP (Foxglove) file and/or a rerun .rrd file, sampled at
    /// `rate` [Hz], as `glidersim fly --mcap/--rrd --log-rate` writes them. Returns the paths
    /// written. Outputs are checked first and written all or none.
    #[pyo3(signature = (*, mcap = None, rrd = None, rate = 100.0))]
    fn write_logs(
        &self,
        py: Python<'_>,
        mcap: Option<PathBuf>,
        rrd: Option<PathBuf>,
        rate: f64,
    ) -> PyResult<Vec<String>> {
        let _running = errors::Running::function("write_logs");
        // The logs of a flight already flown: `app::fly` writes them only during its flight.
        let logs = glidersim::io::LogRequest {
            mcap,
            rrd,
            rate,
            folder: None,
        };
        if logs.paths().is_empty() {
            return Err(to_py_err(
                py,
                glidersim::Error::Invalid("write_logs: give mcap=PATH, rrd=PATH or both".into()),
            ));
        }
        let outputs: Vec<(app::OutputRole, &std::path::Path)> = [
            (app::OutputRole::Mcap, logs.mcap.as_deref()),
            (app::OutputRole::Rrd, logs.rrd.as_deref()),
        ]
        .into_iter()
        .filter_map(|(r, p)| p.map(|p| (r, p)))
        .collect();
        let written = detached(py, || {
            app::check_outputs(&[self.glider.file.as_path()], &outputs, &[])?;
            logs.check()?;
            glidersim::io::write_flight_logs(&logs, &self.glider, &self.flight, &self.summary)
        })?;
        Ok(written.iter().map(|p| p.display().to_string()).collect())
    }
    /// Write the MCAP (Foxglove) log at `rate` [Hz]; returns its path.
    #[pyo3(signature = (path, rate = 100.0))]
    fn write_mcap(&self, py: Python<'_>, path: PathBuf, rate: f64) -> PyResult<String> {
        Ok(self.write_logs(py, Some(path), None, rate)?.remove(0))
    }
    /// Write the rerun .rrd log at `rate` [Hz]; returns its path.
    #[pyo3(signature = (path, rate = 100.0))]
    fn write_rrd(&self, py: Python<'_>, path: PathBuf, rate: f64) -> PyResult<String> {
        Ok(self.write_logs(py, None, Some(path), rate)?.remove(0))
    }
    /// The summary as a dict: exactly the object `glidersim fly --json` prints.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.data)
    }
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        data_attr(py, &self.data, "Flight", name)
    }
    fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
        dir_with(slf.as_any(), &slf.get().data)
    }
    fn __len__(&self) -> usize {
        self.flight.solution.trajectory.times.len()
    }
    fn __repr__(&self) -> String {
        let s = &self.summary;
        format!(
            "Flight({:?}, range_ft={:?}, flight_time_s={:?}, launch_energy_ft_lbf={}, stalled={}, steps={})",
            s.name,
            s.range_ft,
            s.flight_time_s,
            s.launch_energy_ft_lbf
                .map_or("None".to_string(), |e| format!("{e:?}")),
            if s.stalled { "True" } else { "False" },
            self.flight.solution.trajectory.times.len()
        )
    }
}

// Commands: each builds its request of the command layer (`glidersim::app`) from the keyword
// arguments, runs it without the GIL and converts the typed outcome. The keyword defaults are
// the requests' `Default`s (`glidersim.defaults`, checked against every signature by the
// tests).
// ---------------------------------------------------------------------------------------

/// The input file of a glider argument, for a request (see [`commands::InputFile`]).
fn input_file(py: Python<'_>, glider: &Bound<'_, PyAny>) -> PyResult<commands::InputFile> {
    let g = glider_arg(py, glider)?;
    commands::InputFile::of(g.get())
}

/// The file label of a design-file glider argument, or an InputError saying a design file is
/// needed (the library's design reader would report the course file's missing `surfaces`).
fn design_label(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<String> {
    let g = glider_arg(py, obj)?;
    let file = g.get().glider.file.clone();
    if g.get().design.is_none() {
        return Err(to_py_err(
            py,
            glidersim::Error::Field {
                file,
                path: ".".into(),
                reason: "a course file (derivatives); this needs a design file (surfaces, tube, ballast)".into(),
            },
        ));
    }
    Ok(file.display().to_string())
}

/// The one result of a single-file command, or its error.
fn only<T>(
    py: Python<'_>,
    input: &commands::InputFile,
    results: Vec<(PathBuf, glidersim::Result<T>)>,
) -> PyResult<T> {
    let (_, r) = results.into_iter().next().expect("one file, one result");
    r.map_err(|e| to_py_err(py, input.relabel_err(e)))
}

/// A result's JSON, naming the glider by its own label where the command read a copy.
fn result_value<T: serde::Serialize>(input: &commands::InputFile, value: &T) -> PyResult<Value> {
    let mut v = to_value(value)?;
    input.relabel(&mut v);
    Ok(v)
}

const INTEGRATORS: [(&str, app::Integrator); 3] = [
    ("dop853", app::Integrator::Dop853),
    ("dopri5", app::Integrator::Dopri5),
    ("rk4", app::Integrator::Rk4),
];
const GROUND_MODELS: [(&str, glidersim::model::GroundEffectModel); 3] = [
    (
        "lifting-line",
        glidersim::model::GroundEffectModel::LiftingLine,
    ),
    (
        "lifting_line",
        glidersim::model::GroundEffectModel::LiftingLine,
    ),
    ("mccormick", glidersim::model::GroundEffectModel::McCormick),
];
const CM0: [(&str, glidersim::linear::Cm0Convention); 2] = [
    ("file", glidersim::linear::Cm0Convention::File),
    ("zero", glidersim::linear::Cm0Convention::Zero),
];
const TRIMS: [(&str, glidersim::sim::TrimKind); 2] = [
    ("glide", glidersim::sim::TrimKind::Glide),
    ("level", glidersim::sim::TrimKind::LevelWithThrust),
];

/// The name of a choice's value (for `glidersim.defaults`).
fn name_of<T: PartialEq>(choices: &[(&'static str, T)], v: &T) -> &'static str {
    choices
        .iter()
        .find(|(_, c)| c == v)
        .map(|(n, _)| *n)
        .unwrap_or("")
}

/// Fly a glider: the scored competition flight (50 ft platform, 0 deg alpha and elevation,
/// launch speed from the energy) to ground contact, as `glidersim fly FILE --json`.
///
/// Args:
///     glider: a Glider, or a path or dict to load.
///     energy: launch kinetic energy [ft-lbf]; default the file's, else the 20 ft-lbf rule
///         maximum.
///     integrator: "dop853" (default), "dopri5" or "rk4".
///     dt: RK4 time step [s]; default the file's time_step, else 0.01.
///     rtol, atol: tolerances of the adaptive integrators; default 1e-9 (with gust_seed the
///         Monte Carlo's 1e-5), atol defaults to rtol.
///     gust_seed: fly through the file's gusts drawn from this seed (a montecarlo run seed,
///         which this flight replays exactly).
///     atmosphere: "standard" or "constant"; default the file's choice (density alone
///         implies constant).
///     density: constant density [slug/ft^3].
///     stall, ground_effect: switch the stall model or ground effect off with False.
///     ground_effect_model: "lifting-line" (default) or "mccormick".
///     gravity: [ft/s^2], default 32.174.
///     time_limit: [s]; default a scored flight runs to touchdown (cap 3600 s), a free
///         flight stops at the file's total_time, else 600.
///     initial_from_file: fly the file's own `initial` block (a free flight, not scored).
///     mcap, rrd: write the flight's logs here (sampled at log_rate [Hz]).
///
/// Returns a Flight: summary fields as attributes, trajectory arrays (see Flight).
#[pyfunction]
#[pyo3(signature = (
    glider, energy = None, *, integrator = "dop853", dt = None, rtol = None, atol = None,
    gust_seed = None, atmosphere = None, density = None, stall = true, ground_effect = true,
    ground_effect_model = "lifting-line", gravity = 32.174, time_limit = None,
    initial_from_file = false, mcap = None, rrd = None, log_rate = 100.0
))]
#[allow(clippy::too_many_arguments)]
fn fly(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    energy: Option<f64>,
    integrator: &str,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    gust_seed: Option<u64>,
    atmosphere: Option<&str>,
    density: Option<f64>,
    stall: bool,
    ground_effect: bool,
    ground_effect_model: &str,
    gravity: f64,
    time_limit: Option<f64>,
    initial_from_file: bool,
    mcap: Option<PathBuf>,
    rrd: Option<PathBuf>,
    log_rate: f64,
) -> PyResult<Flight> {
    let _running = errors::Running::function("fly");
    // The command layer refuses these together too; checked here first so that the error
    // names the keyword (a gust seed has no parameter of its own in the library's errors).
    if initial_from_file && (energy.is_some() || gust_seed.is_some()) {
        return Err(param_error(
            py,
            if energy.is_some() {
                "energy"
            } else {
                "gust_seed"
            },
            "",
            "given",
            "cannot go with initial_from_file=True (a free flight from the file's initial state)",
        ));
    }
    // The glider in memory, named by its own file label: no file is written or read per call.
    let held = glider_arg(py, glider)?.get().glider.clone();
    let request = app::FlyRequest {
        files: vec![held.file.clone()],
        energies: energy.into_iter().collect(),
        integrator: commands::choice(
            py,
            "integrator",
            "integration method",
            integrator,
            &INTEGRATORS,
        )?,
        dt,
        rtol,
        atol,
        gust_seed,
        density: commands::density_choice(py, atmosphere, density)?,
        stall,
        ground_effect,
        ground_model: commands::choice(
            py,
            "ground_effect_model",
            "ground-effect model",
            ground_effect_model,
            &GROUND_MODELS,
        )?,
        gravity,
        time_limit,
        initial_from_file,
        mcap,
        rrd,
        log_rate,
        ..Default::default()
    };
    let outcome = detached(py, || app::fly_loaded(&request, vec![(*held).clone()]))?;
    let glider = outcome.gliders.into_iter().next().expect("one file");
    let run = outcome.runs.into_iter().next().expect("one flight");
    Flight::new(Arc::new(glider), run.flight, run.summary)
}

/// The linearized eigenmode analysis, as one element of `glidersim modes FILE --json`.
///
/// Args:
///     gravity: [ft/s^2], default 32.174 (the course's published results used 32.17).
///     density: [slug/ft^3]; default the file's analysis.density, else the 1976 standard
///         atmosphere at the launch altitude.
///     cm0: "file" (the file's Cm.0 in A31, the course convention) or "zero" (trim).
#[pyfunction]
#[pyo3(signature = (glider, *, gravity = 32.174, density = None, cm0 = "file"))]
fn modes(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    gravity: f64,
    density: Option<f64>,
    cm0: &str,
) -> PyResult<Modes> {
    let _running = errors::Running::function("modes");
    let input = input_file(py, glider)?;
    let request = app::ModesRequest {
        files: vec![input.path.clone()],
        options: glidersim::linear::ModesOptions {
            gravity,
            density,
            cm0: commands::choice(py, "cm0", "Cm0 convention", cm0, &CM0)?,
        },
        ..Default::default()
    };
    let outcome = detached(py, || {
        app::modes(&request).map_err(|e| input.relabel_err(e))
    })?;
    let a = only(py, &input, outcome.results)?;
    Ok(Modes {
        data: result_value(&input, &a)?,
    })
}

/// The static performance and stability table against angle of attack, as one element of
/// `glidersim polar FILE --json`.
///
/// Args:
///     alpha: angle-of-attack grid (min, max, step) [deg], default (-10, 10, 1).
///     density: [slug/ft^3]; default the file's analysis.density, else the 1976 standard
///         atmosphere at the launch altitude.
///     stall: False leaves the stall blend out of the coefficients.
///     cl_max: aircraft CLmax for the stall speed; default CL at the stall blend angle.
///     fit_cl: (min, max) CL range of the drag-polar fit; default the attached-flow points.
///     flight: False skips the simulated competition flight (`simulated_range_ft`).
#[pyfunction]
#[pyo3(signature = (
    glider, *, alpha = (-10.0, 10.0, 1.0), density = None, stall = true, cl_max = None,
    fit_cl = None, flight = true
))]
#[allow(clippy::too_many_arguments)]
fn polar(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    alpha: (f64, f64, f64),
    density: Option<f64>,
    stall: bool,
    cl_max: Option<f64>,
    fit_cl: Option<(f64, f64)>,
    flight: bool,
) -> PyResult<Polar> {
    let _running = errors::Running::function("polar");
    let input = input_file(py, glider)?;
    let request = app::PolarRequest {
        files: vec![input.path.clone()],
        alpha_deg: alpha,
        density,
        stall,
        cl_max,
        fit_cl,
        flight,
        ..Default::default()
    };
    let outcome = detached(py, || {
        app::polar(&request).map_err(|e| input.relabel_err(e))
    })?;
    let r = only(py, &input, outcome.results)?;
    Ok(Polar {
        data: result_value(&input, &r.report)?,
        // A failed flight leaves the range out, as the CLI prints the table without it.
        simulated_range: r.range_ft.and_then(|r| r.ok()),
    })
}

/// Cross-check the linear modes against the nonlinear simulator (trims, Jacobian,
/// perturbation flights), as `glidersim crosscheck FILE --json`. Does not raise when a
/// comparison fails: check `passed`.
///
/// Args:
///     trim: "glide" (default, the steady glide) or "level" (level flight, thrust = drag).
///     amplitude: perturbation size (largest angle [rad], or relative speed), default 1e-3.
///     atmosphere: "constant" (default, the linear model's assumption) or "standard".
///     stall: keep the stall blend in the model.
#[pyfunction]
#[pyo3(signature = (glider, *, trim = "glide", amplitude = 1e-3, atmosphere = "constant", stall = false))]
fn crosscheck(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    trim: &str,
    amplitude: f64,
    atmosphere: Option<&str>,
    stall: bool,
) -> PyResult<Crosscheck> {
    let _running = errors::Running::function("crosscheck");
    let input = input_file(py, glider)?;
    let density = commands::choice(
        py,
        "atmosphere",
        "density model",
        atmosphere.unwrap_or("constant"),
        &[
            ("constant", glidersim::sim::DensityChoice::Constant),
            ("standard", glidersim::sim::DensityChoice::Standard),
        ],
    )?;
    let request = app::CrosscheckRequest {
        file: input.path.clone(),
        options: glidersim::linear::CrosscheckOptions {
            trim: commands::choice(py, "trim", "trim", trim, &TRIMS)?,
            amplitude,
            density,
            stall,
            ..Default::default()
        },
        ..Default::default()
    };
    let outcome = detached(py, || {
        app::crosscheck(&request).map_err(|e| input.relabel_err(e))
    })?;
    Ok(Crosscheck {
        data: result_value(&input, &outcome.crosscheck)?,
    })
}

/// Fly a field of gliders under the competition rules and rank them by range, as
/// `glidersim score PATHS --json`: a list of ScoreEntry, best first, disqualified last.
///
/// Args:
///     paths: glider files, or folders of *.json files (a single path is accepted too).
#[pyfunction]
#[pyo3(signature = (paths))]
fn score(py: Python<'_>, paths: &Bound<'_, PyAny>) -> PyResult<Vec<ScoreEntry>> {
    let _running = errors::Running::function("score");
    let paths: Vec<PathBuf> = match paths.extract::<PathBuf>() {
        Ok(p) => vec![p],
        Err(_) => paths.extract()?,
    };
    let entries = detached(py, || app::score(&app::ScoreRequest { paths }))?;
    entries
        .iter()
        .map(|e| Ok(ScoreEntry { data: to_value(e)? }))
        .collect()
}

/// Gust flights per energy and seed of the sweep's gusty criterion by default: the CLI's
/// `--robust-runs` and `--seed` (the command layer's SweepRequest has no default criterion).
const ROBUST_RUNS: usize = glidersim::app::DEFAULT_ROBUST_RUNS;
const ROBUST_SEED: u64 = glidersim::app::DEFAULT_ROBUST_SEED;

/// Range against launch energy, and the energy of the longest range, as one element of
/// `glidersim sweep FILE --json`. `robust` is None when no energy of the grid flies clean.
///
/// Args:
///     energy: grid (min, max, step) [ft-lbf], default (0.5, 20, 0.5); at most 10,000 points.
///     tol: tolerance of the refined optimum and of the cliff [ft-lbf], default 1e-4.
///     margin: margin of the robust energy below the cliff: a float in ft-lbf, or a string
///         with a % sign for percent of the cliff energy; None: the default, "5%"
///         (glidersim.defaults["sweep"]["margin"]).
///     robust_percentile: also find the energy maximizing this percentile of the gusty range.
///     robust_runs: Monte Carlo flights per energy of that search, default 200.
///     seed: seed of its gust fields, default 1.
#[pyfunction]
#[pyo3(signature = (
    glider, *, energy = (0.5, 20.0, 0.5), tol = 1e-4, margin = None, robust_percentile = None,
    robust_runs = 200, seed = 1
))]
#[allow(clippy::too_many_arguments)]
fn sweep(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    energy: (f64, f64, f64),
    tol: f64,
    margin: Option<&Bound<'_, PyAny>>,
    robust_percentile: Option<f64>,
    robust_runs: usize,
    seed: u64,
) -> PyResult<Sweep> {
    let _running = errors::Running::function("sweep");
    let input = input_file(py, glider)?;
    let request = app::SweepRequest {
        files: vec![input.path.clone()],
        options: glidersim::tools::SweepOptions {
            grid: energy,
            tol,
            margin: match margin {
                Some(m) => commands::margin(py, m)?,
                None => app::SweepRequest::default().options.margin,
            },
            gust: robust_percentile.map(|p| glidersim::tools::GustCriterion {
                percentile: p,
                runs: robust_runs,
                seed,
                method: glidersim::tools::MONTECARLO_METHOD,
            }),
        },
        ..Default::default()
    };
    let outcome = detached(py, || {
        app::sweep(&request).map_err(|e| input.relabel_err(e))
    })?;
    let sw = only(py, &input, outcome.results)?;
    Ok(Sweep {
        data: result_value(&input, &sw)?,
    })
}

/// Competition flights through the file's seeded gust model, as one element of
/// `glidersim montecarlo FILE --json`. Runs on the Rust threads. Ctrl-C raises
/// KeyboardInterrupt once the flights in the air have landed (no further flight starts).
///
/// Args:
///     runs: number of flights, default 1000.
///     seed: seed of the gust fields (same seed, same numbers, on any thread count).
///     energy: launch energy [ft-lbf]; default the file's, else 20.
///     threads: worker threads; default all cores (at most 8 per core).
///     rtol: relative and absolute tolerance of the Dop853 integrator, default 1e-5.
///     bank_limit: bank angle past which a flight counts as spiralled [deg], default 60.
///     progress: called as progress(done, total) on the calling thread about every 0.1 s
///         and at the end; an exception it raises stops the run and propagates.
#[pyfunction]
#[pyo3(signature = (
    glider, *, runs = 1000, seed = 1, energy = None, threads = None,
    rtol = 1e-5,
    bank_limit = 60.0, progress = None
))]
#[allow(clippy::too_many_arguments)]
fn montecarlo(
    py: Python<'_>,
    glider: &Bound<'_, PyAny>,
    runs: usize,
    seed: u64,
    energy: Option<f64>,
    threads: Option<usize>,
    rtol: f64,
    bank_limit: f64,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<MonteCarlo> {
    let _running = errors::Running::function("montecarlo");
    let input = input_file(py, glider)?;
    let request = app::MontecarloRequest {
        files: vec![input.path.clone()],
        runs,
        seed,
        energy,
        threads,
        rtol,
        bank_limit_deg: bank_limit,
        ..Default::default()
    };
    // Refused before any flight, on the calling thread.
    request.validate().map_err(|e| to_py_err(py, e))?;
    // The first Ctrl-C sets the run's token: no flight starts after it, and the library's
    // Error::Cancelled becomes KeyboardInterrupt.
    let control = request.control.clone();
    let outcome = interrupt::run(py, progress.as_ref(), runs as u64, Some(&control), |tick| {
        app::montecarlo(&request, &|_| tick()).map_err(|e| input.relabel_err(e))
    })?;
    let mc = only(py, &input, outcome.results)?;
    Ok(MonteCarlo {
        data: result_value(&input, &mc)?,
    })
}

/// Load a JSON document the library produced (a course or design file) as a Glider.
fn glider_from_json(py: Python<'_>, doc: &Value, label: &str) -> PyResult<Py<Glider>> {
    let text = serde_json::to_string_pretty(doc).expect("JSON serializes");
    let path = PathBuf::from(label);
    let (glider, design) = py
        .detach(|| commands::load(&text, &path))
        .map_err(|e| to_py_err(py, e))?;
    Py::new(
        py,
        Glider {
            glider: Arc::new(glider),
            design: design.map(Arc::new),
            source: doc.clone(),
            stamp: None,
        },
    )
}

/// A glider from geometry and materials: mass properties, rule checks, derivatives and the
/// course JSON, as `glidersim design FILE --json`. Does not raise when a rule is broken:
/// check `broken_rules`.
///
/// Args:
///     design: a design-file Glider, or a path or dict of a design file.
///     elements: lifting-line elements per semispan of the main wing (a horizontal tail
///         gets 0.65 of it, a fin 1.4; a swept main-wing section at least enough that none
///         is wider than 0.2 of its chord), default 40.
///     steps: place and trim the surfaces by the handout's design steps A4-A13 first.
///     target_margin: static margin target of step A8, default 0.20.
///     target_cn_beta: Cn_beta target of step A9 [1/rad], default 0.10.
///     target_cl_beta: Cl_beta target of step A10 [1/rad], default -0.15.
#[pyfunction]
#[pyo3(signature = (
    design, *, elements = 40, steps = false, target_margin = 0.20, target_cn_beta = 0.10,
    target_cl_beta = -0.15
))]
fn design(
    py: Python<'_>,
    design: &Bound<'_, PyAny>,
    elements: usize,
    steps: bool,
    target_margin: f64,
    target_cn_beta: f64,
    target_cl_beta: f64,
) -> PyResult<DesignResult> {
    let _running = errors::Running::function("design");
    let label = design_label(py, design)?;
    let input = input_file(py, design)?;
    let request = app::DesignRequest {
        file: input.path.clone(),
        elements,
        steps: steps.then(|| glidersim::design::StepTargets {
            static_margin: target_margin,
            cn_beta: target_cn_beta,
            cl_beta: target_cl_beta,
            ..Default::default()
        }),
        // The result does not carry the model-choice spread yet: skip its derivations.
        spread: false,
        ..Default::default()
    };
    let outcome = detached(py, || {
        app::design(&request).map_err(|e| input.relabel_err(e))
    })?;
    let data = result_value(&input, &outcome.report)?;
    let glider_ = glider_from_json(
        py,
        &outcome.report.course.to_value(),
        &format!("<design of {label}>"),
    )?;
    let steps_design = match &outcome.steps {
        Some(s) => Some(glider_from_json(
            py,
            &glidersim::design::design_json(&s.design),
            &format!("<placed {label}>"),
        )?),
        None => None,
    };
    Ok(DesignResult {
        data,
        glider_,
        steps_design,
    })
}

/// Maximize the simulated competition range of a design over its geometry, ballast and
/// launch energy, under every rule and the stability constraints, as
/// `glidersim optimize FILE --json` (same defaults: population 60, generations 70).
///
/// Runs on the Rust threads with the GIL released. The first Ctrl-C stops the search after its
/// current generation, as the CLI's does, and raises SearchInterrupted (a KeyboardInterrupt)
/// whose ``result`` is the best design so far (``stopped_early`` "cancelled"); a second
/// Ctrl-C while it is being reported stops at once (a plain KeyboardInterrupt), as does an
/// exception raised by `progress`, which then propagates.
/// `time_limit` returns the best so far, marked ``stopped_early``. Raises NoFeasibleDesign when no candidate meets every
/// constraint.
///
/// Args:
///     design: a design-file Glider, or a path or dict of a design file.
///     objective: "range" (calm-air range at the highest energy that does not
///         stall: 20 ft-lbf, else the design's stall cliff), "backoff" (range at the best
///         energy below the stall cliff less `backoff` [ft-lbf]) or "gusts" (the `percentile`
///         of the range through `gust_runs` gust fields).
///     population, generations: the initial population and the budget in its generations
///         (60, 70: 4,260 candidates).
///     seed: seed of the search (same seed, same result on any thread count).
///     threads: worker threads, default all cores.
///     margin_min, margin_max: static margin bounds (0.05, 0.40).
///     spiral_doubling: shortest spiral doubling time allowed [s], default 10.
///     cn_beta_min: smallest Cn_beta allowed [1/rad], default 0.
///     allow_divergent: allow divergent short period, phugoid, Dutch roll or roll modes.
///     elements: lifting-line elements per semispan during the search, by the span rule
///         alone, default 40 (the result is re-derived on `design`'s grid).
///     time_limit: wall-time budget [s]: the search stops there and returns its best design
///         so far (``stopped_early`` is "time_limit"); default None.
///     robust_constraints: require the static-margin floor, cn_beta_min and spiral_doubling
///         under every modelling choice of the lifting line too.
///     progress: called as progress(done, total) with candidates evaluated, on the calling
///         thread about every 0.1 s and at the end.
#[pyfunction]
#[pyo3(signature = (
    design, *, objective = "range", backoff = 1.0, gust_runs = 16, percentile = 10.0,
    population = 60, generations = 70, seed = 1, threads = None, margin_min = 0.05,
    margin_max = 0.40, spiral_doubling = 10.0, cn_beta_min = 0.0, allow_divergent = false,
    elements = 40, time_limit = None, robust_constraints = false, progress = None
))]
#[allow(clippy::too_many_arguments)]
fn optimize(
    py: Python<'_>,
    design: &Bound<'_, PyAny>,
    objective: &str,
    backoff: f64,
    gust_runs: usize,
    percentile: f64,
    population: usize,
    generations: usize,
    seed: u64,
    threads: Option<usize>,
    margin_min: f64,
    margin_max: f64,
    spiral_doubling: f64,
    cn_beta_min: f64,
    allow_divergent: bool,
    elements: usize,
    time_limit: Option<f64>,
    robust_constraints: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<OptimizeResult> {
    use glidersim::tools::Objective;
    let _running = errors::Running::function("optimize");
    let label = design_label(py, design)?;
    let objective = match objective {
        "range" => Objective::Range,
        "backoff" => Objective::Backoff {
            backoff_ft_lbf: backoff,
        },
        "gusts" => Objective::Gusts {
            runs: gust_runs,
            percentile,
            seed,
        },
        other => {
            return Err(param_error(
                py,
                "objective",
                "",
                other,
                "must be \"range\", \"backoff\" or \"gusts\"",
            ))
        }
    };
    let input = input_file(py, design)?;
    let defaults = app::OptimizeRequest::default();
    let request = app::OptimizeRequest {
        file: input.path.clone(),
        options: glidersim::tools::OptimizeOptions {
            objective,
            stability: glidersim::tools::Stability {
                static_margin_min: margin_min,
                static_margin_max: margin_max,
                spiral_doubling_min_s: spiral_doubling,
                cn_beta_min,
                convergent_modes: !allow_divergent,
                over_model_spread: robust_constraints,
            },
            de: glidersim::tools::DeOptions {
                population,
                generations,
                seed,
                time_limit_s: time_limit,
                ..defaults.options.de.clone()
            },
            elements,
            ..defaults.options.clone()
        },
        threads,
        ..defaults
    };
    request.validate().map_err(|e| to_py_err(py, e))?;
    let total = request.candidates() as u64;
    let control = request.options.de.control.clone();
    let outcome = interrupt::run(py, progress.as_ref(), total, Some(&control), |tick| {
        app::optimize(&request, tick).map_err(|e| input.relabel_err(e))
    });
    let outcome = match outcome {
        // Stopped by Ctrl-C with nothing to report (e.g. before a single candidate was
        // scored): a KeyboardInterrupt that says why.
        Err(e) if control.is_stopped() => {
            return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(format!(
                "optimize: stopped by Ctrl-C: {}",
                e.value(py)
            )))
        }
        other => other?,
    };
    let r = &outcome.report;
    let data = result_value(&input, r)?;
    let label = format!("<optimum of {label}>");
    let design_ = glider_from_json(py, &r.design_json, &label)?;
    let glider_ = glider_from_json(py, &r.course_json, &label)?;
    let result = OptimizeResult {
        data,
        design_,
        glider_,
    };
    if !control.is_stopped() {
        return Ok(result);
    }
    // The first Ctrl-C stopped the search softly: KeyboardInterrupt as Python expects, with
    // the best design so far on it (the CLI writes that one as the optimum).
    let message = format!(
        "optimize: stopped by Ctrl-C after {} candidates; the best design so far is this exception's .result",
        r.evaluations
    );
    let cls = py
        .import("glidersim.errors")?
        .getattr("SearchInterrupted")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("result", Py::new(py, result)?)?;
    Err(PyErr::from_value(cls.call((message,), Some(&kwargs))?))
}

/// The course report (handout IV.B, items 2-13) of a baseline and a new glider, as
/// `glidersim report BASELINE DESIGN -o OUTPUT`: report.md, report.html and the SVG figures
/// in the folder `output` (created; files of an earlier report are replaced, nothing else).
///
/// Args:
///     baseline, design: course or design files (paths, or Gliders loaded from files).
///     output: the report's folder.
#[pyfunction]
#[pyo3(signature = (baseline, design, output))]
fn report(
    py: Python<'_>,
    baseline: &Bound<'_, PyAny>,
    design: &Bound<'_, PyAny>,
    output: PathBuf,
) -> PyResult<Report> {
    let _running = errors::Running::function("report");
    let request = app::ReportRequest {
        baseline: commands::file_arg(py, baseline)?,
        design: commands::file_arg(py, design)?,
        folder: output.clone(),
        ..Default::default()
    };
    let outcome = detached(py, || app::report(&request))?;
    Ok(Report {
        data: commands::report_json(&outcome, &output),
    })
}

/// Write a flight's logs (MCAP and/or rerun .rrd) sampled at `rate` [Hz]; the same as
/// `flight.write_logs(...)`. Returns the paths written.
#[pyfunction]
#[pyo3(signature = (flight, *, mcap = None, rrd = None, rate = 100.0))]
fn write_logs(
    py: Python<'_>,
    flight: &Bound<'_, Flight>,
    mcap: Option<PathBuf>,
    rrd: Option<PathBuf>,
    rate: f64,
) -> PyResult<Vec<String>> {
    flight.get().write_logs(py, mcap, rrd, rate)
}

/// Every function's keyword defaults, from the command layer's requests (`Default`): the one
/// source of the signatures' defaults, which the tests compare with them.
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use glidersim::sim::DensityChoice;
    let out = PyDict::new(py);
    let put = |name: &str, items: Vec<(&str, Bound<'_, PyAny>)>| -> PyResult<()> {
        let d = PyDict::new(py);
        for (k, v) in items {
            d.set_item(k, v)?;
        }
        out.set_item(name, d)
    };
    macro_rules! v {
        ($e:expr) => {
            $e.into_bound_py_any(py)?
        };
    }
    let f = app::FlyRequest::default();
    let (atmosphere, density) = match f.density {
        DensityChoice::FromFile => (None, None),
        DensityChoice::Standard => (Some("standard"), None),
        DensityChoice::Constant => (Some("constant"), None),
        DensityChoice::Given(rho) => (None, Some(rho)),
    };
    put(
        "fly",
        vec![
            ("energy", v!(f.energies.first().copied())),
            ("integrator", v!(name_of(&INTEGRATORS, &f.integrator))),
            ("dt", v!(f.dt)),
            ("rtol", v!(f.rtol)),
            ("atol", v!(f.atol)),
            ("gust_seed", v!(f.gust_seed)),
            ("atmosphere", v!(atmosphere)),
            ("density", v!(density)),
            ("stall", v!(f.stall)),
            ("ground_effect", v!(f.ground_effect)),
            (
                "ground_effect_model",
                v!(name_of(&GROUND_MODELS, &f.ground_model)),
            ),
            ("gravity", v!(f.gravity)),
            ("time_limit", v!(f.time_limit)),
            ("initial_from_file", v!(f.initial_from_file)),
            ("mcap", v!(f.mcap.as_ref().map(|p| p.display().to_string()))),
            ("rrd", v!(f.rrd.as_ref().map(|p| p.display().to_string()))),
            ("log_rate", v!(f.log_rate)),
        ],
    )?;
    let rate = vec![("rate", v!(f.log_rate))];
    put("write_logs", rate.clone())?;
    put("Flight.samples", rate.clone())?;
    put("Flight.write_logs", rate.clone())?;
    put("Flight.write_mcap", rate.clone())?;
    put("Flight.write_rrd", rate)?;
    let m = app::ModesRequest::default().options;
    put(
        "modes",
        vec![
            ("gravity", v!(m.gravity)),
            ("density", v!(m.density)),
            ("cm0", v!(name_of(&CM0, &m.cm0))),
        ],
    )?;
    let p = app::PolarRequest::default();
    put(
        "polar",
        vec![
            ("alpha", v!(p.alpha_deg)),
            ("density", v!(p.density)),
            ("stall", v!(p.stall)),
            ("cl_max", v!(p.cl_max)),
            ("fit_cl", v!(p.fit_cl)),
            ("flight", v!(p.flight)),
        ],
    )?;
    let c = app::CrosscheckRequest::default().options;
    put(
        "crosscheck",
        vec![
            ("trim", v!(name_of(&TRIMS, &c.trim))),
            ("amplitude", v!(c.amplitude)),
            (
                "atmosphere",
                v!(match c.density {
                    DensityChoice::Standard => "standard",
                    _ => "constant",
                }),
            ),
            ("stall", v!(c.stall)),
        ],
    )?;
    let s = app::SweepRequest::default().options;
    put(
        "sweep",
        vec![
            ("energy", v!(s.grid)),
            ("tol", v!(s.tol)),
            (
                "margin",
                match s.margin {
                    glidersim::tools::Margin::Percent(p) => v!(format!("{p}%")),
                    glidersim::tools::Margin::FtLbf(x) => v!(x),
                },
            ),
            (
                "robust_percentile",
                v!(s.gust.as_ref().map(|g| g.percentile)),
            ),
            (
                "robust_runs",
                v!(s.gust.as_ref().map_or(ROBUST_RUNS, |g| g.runs)),
            ),
            ("seed", v!(s.gust.as_ref().map_or(ROBUST_SEED, |g| g.seed))),
        ],
    )?;
    let mc = app::MontecarloRequest::default();
    put(
        "montecarlo",
        vec![
            ("runs", v!(mc.runs)),
            ("seed", v!(mc.seed)),
            ("energy", v!(mc.energy)),
            ("threads", v!(mc.threads)),
            ("rtol", v!(mc.rtol)),
            ("bank_limit", v!(mc.bank_limit_deg)),
        ],
    )?;
    let d = app::DesignRequest::default();
    let t = d.steps.clone().unwrap_or_default();
    put(
        "design",
        vec![
            ("elements", v!(d.elements)),
            ("steps", v!(d.steps.is_some())),
            ("target_margin", v!(t.static_margin)),
            ("target_cn_beta", v!(t.cn_beta)),
            ("target_cl_beta", v!(t.cl_beta)),
        ],
    )?;
    let o = app::OptimizeRequest::default();
    let objective = match o.options.objective {
        glidersim::tools::Objective::Range => "range",
        glidersim::tools::Objective::Backoff { .. } => "backoff",
        glidersim::tools::Objective::Gusts { .. } => "gusts",
    };
    put(
        "optimize",
        vec![
            ("objective", v!(objective)),
            ("backoff", v!(app::DEFAULT_BACKOFF)),
            ("gust_runs", v!(app::DEFAULT_GUST_RUNS)),
            ("percentile", v!(app::DEFAULT_GUST_PERCENTILE)),
            ("population", v!(o.options.de.population)),
            ("generations", v!(o.options.de.generations)),
            ("seed", v!(o.options.de.seed)),
            ("threads", v!(o.threads)),
            ("margin_min", v!(o.options.stability.static_margin_min)),
            ("margin_max", v!(o.options.stability.static_margin_max)),
            (
                "spiral_doubling",
                v!(o.options.stability.spiral_doubling_min_s),
            ),
            ("cn_beta_min", v!(o.options.stability.cn_beta_min)),
            ("allow_divergent", v!(!o.options.stability.convergent_modes)),
            ("elements", v!(o.options.elements)),
            ("time_limit", v!(o.options.de.time_limit_s)),
            (
                "robust_constraints",
                v!(o.options.stability.over_model_spread),
            ),
        ],
    )?;
    Ok(out)
}

#[pymodule]
fn _glidersim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Glider>()?;
    m.add_class::<Flight>()?;
    m.add_class::<FlightSummary>()?;
    m.add_class::<Modes>()?;
    m.add_class::<Polar>()?;
    m.add_class::<Crosscheck>()?;
    m.add_class::<ScoreEntry>()?;
    m.add_class::<Sweep>()?;
    m.add_class::<MonteCarlo>()?;
    m.add_class::<DesignResult>()?;
    m.add_class::<OptimizeResult>()?;
    m.add_class::<Report>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(fly, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(polar, m)?)?;
    m.add_function(wrap_pyfunction!(crosscheck, m)?)?;
    m.add_function(wrap_pyfunction!(score, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(design, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(report, m)?)?;
    m.add_function(wrap_pyfunction!(write_logs, m)?)?;
    m.add("defaults", defaults(m.py())?)?;
    m.add("G_STANDARD", glidersim::G_STANDARD)?;
    m.add("RERUN_AVAILABLE", glidersim::io::RERUN_AVAILABLE)?;
    m.add("STATE_NAMES", PyTuple::new(m.py(), STATE_NAMES)?)?;
    Ok(())
}
