//! Library errors as the Python exceptions of `glidersim.errors`, with their parts as
//! attributes (file, field, reason; parameter, value, allowed).

use glidersim::{Error, Parameter};
use pyo3::prelude::*;
use pyo3::types::PyDict;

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
        Parameter::LogRate => "rate",
        Parameter::AlphaGrid => "alpha",
        Parameter::ClMax => "cl_max",
        Parameter::FitClRange => "fit_cl",
        Parameter::Runs => "runs",
        Parameter::Threads => "threads",
        Parameter::EnergyMargin => "margin",
        Parameter::Percentile => "percentile",
        Parameter::Amplitude => "amplitude",
        Parameter::RrdLog => "rrd",
        Parameter::StaticMarginMin => "margin_min",
        Parameter::StaticMarginMax => "margin_max",
        Parameter::SpiralDoublingMin => "spiral_doubling",
        Parameter::CnBetaMin => "cn_beta_min",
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
        Ok(PyErr::from_value(cls.call((message.clone(),), Some(&kwargs))?))
    };
    // Only if the package's own module is missing (a broken install): the error, still raised.
    build().unwrap_or_else(|e| e)
}

/// A ParameterError for a keyword argument of the bindings (an unknown choice, say).
pub fn param_error(py: Python<'_>, parameter: &str, quantity: &str, value: &str, allowed: &str) -> PyErr {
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
        Error::Field { file, path: field, reason } => raise(
            py,
            "InputError",
            message,
            &[("file", path(&file)), ("field", Some(field)), ("reason", Some(reason))],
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
        Error::Flight { file, flight, source } => match *source {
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
        Error::Diverged { .. } | Error::TimeLimit { .. } | Error::Integrator(_) => raise(
            py,
            "FlightError",
            message.clone(),
            &[("file", None), ("flight", None), ("reason", Some(message))],
        ),
        Error::Invalid(text) => raise(py, "Error", text, &[]),
    }
}
