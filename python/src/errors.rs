//! Library errors as the Python exceptions of `glidersim.errors`, with their parts as
//! attributes (file, field, reason; parameter, value, allowed).

use glidersim::app::OutputRole;
use glidersim::{Error, Parameter};
use pyo3::prelude::*;
use pyo3::types::PyDict;

thread_local! {
    /// The function being run on this thread, for the keywords that differ between functions
    /// (as the CLI's flags depend on its subcommand).
    static FUNCTION: std::cell::Cell<&'static str> = const { std::cell::Cell::new("") };
}

/// Name the function being run on this thread until the guard drops.
pub struct Running(&'static str);

impl Running {
    pub fn function(name: &'static str) -> Running {
        Running(FUNCTION.with(|f| f.replace(name)))
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        FUNCTION.with(|f| f.set(self.0));
    }
}

fn function() -> &'static str {
    FUNCTION.with(|f| f.get())
}

/// The keyword argument of a library parameter (as the CLI maps it to a flag).
pub fn keyword(p: Parameter) -> &'static str {
    match p {
        Parameter::LaunchEnergy | Parameter::EnergyGrid => "energy",
        Parameter::SweepTolerance => "tol",
        Parameter::Gravity => "gravity",
        Parameter::Density => "density",
        Parameter::TimeStep => "dt",
        Parameter::RelativeTolerance => "rtol",
        Parameter::AbsoluteTolerance => "atol",
        Parameter::TimeLimit => "time_limit",
        Parameter::LogRate if function() == "fly" => "log_rate",
        Parameter::LogRate => "rate",
        Parameter::AlphaGrid => "alpha",
        Parameter::ClMax => "cl_max",
        Parameter::FitClRange => "fit_cl",
        Parameter::Runs => "runs",
        Parameter::GustRuns if function() == "sweep" => "robust_runs",
        Parameter::GustRuns => "gust_runs",
        Parameter::ObjectivePercentile => "percentile",
        Parameter::BankLimit => "bank_limit",
        Parameter::Population => "population",
        Parameter::SearchTimeLimit => "time_limit",
        Parameter::Generations => "generations",
        Parameter::Candidates => "population * (generations + 1)",
        Parameter::Backoff => "backoff",
        Parameter::Elements => "elements",
        Parameter::TargetMargin => "target_margin",
        Parameter::TargetCnBeta => "target_cn_beta",
        Parameter::TargetClBeta => "target_cl_beta",
        Parameter::Threads => "threads",
        Parameter::EnergyMargin => "margin",
        Parameter::Percentile => "robust_percentile",
        Parameter::Amplitude => "amplitude",
        Parameter::RrdLog => "rrd",
        Parameter::StaticMarginMin => "margin_min",
        Parameter::StaticMarginMax => "margin_max",
        Parameter::SpiralDoublingMin => "spiral_doubling",
        Parameter::CnBetaMin => "cn_beta_min",
    }
}

/// The keyword argument of an output (as the CLI maps an output role to its flag).
pub fn output_keyword(role: OutputRole) -> &'static str {
    match role {
        OutputRole::TrajectoryCsv => "csv",
        OutputRole::FigureFolder => "plot_dir",
        OutputRole::Figure => "plot",
        OutputRole::LogFolder => "log_folder",
        OutputRole::Mcap => "mcap",
        OutputRole::Rrd => "rrd",
        OutputRole::CourseFile => "course",
        OutputRole::DesignFile | OutputRole::ReportFolder => "output",
        OutputRole::PlacedDesign => "design_output",
        OutputRole::History => "history",
        OutputRole::Population => "population_output",
        OutputRole::ManPage => "man",
        OutputRole::MachUpXFolder => "export_machupx",
    }
}

/// An instance of `glidersim.errors.<class>(message, **attributes)` as a PyErr.
fn raise(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Option<String>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("glidersim.errors")?.getattr(class)?;
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(*k, v.as_deref())?;
        }
        Ok(PyErr::from_value(
            cls.call((message.clone(),), Some(&kwargs))?,
        ))
    };
    // Only if the package's own module is missing (a broken install): the error, still raised.
    build().unwrap_or_else(|e| e)
}

/// A ParameterError for a keyword argument of the bindings (an unknown choice, say).
pub fn param_error(
    py: Python<'_>,
    parameter: &str,
    quantity: &str,
    value: &str,
    allowed: &str,
) -> PyErr {
    raise(
        py,
        "ParameterError",
        format!("{parameter} {value}: {allowed}"),
        &[
            ("parameter", Some(parameter.to_string())),
            ("quantity", Some(quantity.to_string())),
            ("value", Some(value.to_string())),
            ("allowed", Some(allowed.to_string())),
        ],
    )
}

/// The Python exception of a library error.
pub fn to_py_err(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    let path = |p: &std::path::Path| Some(p.display().to_string());
    match e {
        Error::Io { file, source } => raise(
            py,
            "InputError",
            message,
            &[
                ("file", path(&file)),
                ("field", None),
                ("reason", Some(format!("cannot read file: {source}"))),
            ],
        ),
        Error::Field {
            file,
            path: field,
            reason,
        } => raise(
            py,
            "InputError",
            message,
            &[
                ("file", path(&file)),
                ("field", Some(field)),
                ("reason", Some(reason)),
            ],
        ),
        Error::OutOfRange {
            parameter,
            value,
            allowed,
        } => {
            let kw = keyword(parameter);
            raise(
                py,
                "ParameterError",
                // The keyword first, as the CLI puts its flag first.
                format!("{kw}: {message}"),
                &[
                    ("parameter", Some(kw.to_string())),
                    ("quantity", Some(parameter.to_string())),
                    ("value", Some(value)),
                    ("allowed", Some(allowed)),
                ],
            )
        }
        Error::Write { file, reason } => raise(
            py,
            "WriteError",
            message,
            &[("file", path(&file)), ("reason", Some(reason))],
        ),
        Error::Flight {
            file,
            flight,
            source,
        } => match *source {
            // A file's field named inside a flight's error is still an input error.
            inner @ (Error::Field { .. } | Error::Io { .. }) => to_py_err(py, inner),
            inner => raise(
                py,
                "FlightError",
                message,
                &[
                    ("file", path(&file)),
                    ("flight", Some(flight)),
                    ("reason", Some(inner.to_string())),
                ],
            ),
        },
        Error::Diverged { .. }
        | Error::TimeLimit { .. }
        | Error::Integrator(_)
        | Error::AllFlightsFailed { .. } => raise(
            py,
            "FlightError",
            message.clone(),
            &[("file", None), ("flight", None), ("reason", Some(message))],
        ),
        Error::Output { role, source } => {
            let kw = output_keyword(role);
            match *source {
                Error::Write { file, reason } => raise(
                    py,
                    "WriteError",
                    format!("{kw}: {message}"),
                    &[
                        ("file", path(&file)),
                        ("reason", Some(reason)),
                        ("output", Some(kw.to_string())),
                    ],
                ),
                inner => raise(py, "Error", format!("{kw}: {inner}"), &[]),
            }
        }
        Error::NoFeasibleDesign {
            evaluations,
            blocked,
        } => {
            let build = || -> PyResult<PyErr> {
                let cls = py.import("glidersim.errors")?.getattr("NoFeasibleDesign")?;
                let kwargs = PyDict::new(py);
                kwargs.set_item("evaluations", evaluations)?;
                kwargs.set_item("blocked", blocked)?;
                Ok(PyErr::from_value(
                    cls.call((message.clone(),), Some(&kwargs))?,
                ))
            };
            build().unwrap_or_else(|e| e)
        }
        Error::Invalid(text) => raise(py, "Error", text, &[]),
        // Only a Ctrl-C sets a run's token here.
        Error::Cancelled { .. } => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
    }
}
