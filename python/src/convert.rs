//! Rust values to Python: serde output to dicts and lists, f64 slices to NumPy arrays.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict, PyList};
use pyo3::IntoPyObjectExt;
use serde_json::Value;

/// A library result as the JSON value the CLI prints (`serde_json::to_value`, so every f64 is
/// kept exactly; a NaN becomes null, as in the CLI's output).
pub fn to_value<T: serde::Serialize>(value: &T) -> PyResult<Value> {
    serde_json::to_value(value)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot convert a result: {e}")))
}

/// A JSON value as Python objects: dict, list, str, int, float, bool, None.
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// A writable float64 NumPy array holding `values` (one copy through a bytearray, so the
/// package needs no rust-numpy: that crate's `ndarray` turns on a feature of `num-integer`
/// that rebuilds the whole rerun tree in the shared target directory).
pub fn array<'py>(
    py: Python<'py>,
    values: &[f64],
    shape: Option<(usize, usize)>,
) -> PyResult<Bound<'py, PyAny>> {
    // SAFETY: f64 has no padding and every byte pattern is a valid u8; the slice covers
    // exactly the values' memory and does not outlive them.
    let bytes: &[u8] = unsafe {
        std::slice::from_raw_parts(values.as_ptr().cast::<u8>(), std::mem::size_of_val(values))
    };
    let buffer = PyByteArray::new(py, bytes);
    let np = py.import("numpy")?;
    let array = np.call_method1("frombuffer", (buffer, "float64"))?;
    match shape {
        Some((rows, cols)) => array.call_method1("reshape", ((rows, cols),)),
        None => Ok(array),
    }
}
