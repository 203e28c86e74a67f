//! `seatdyn._seatdyn`: the Python bindings, a second thin shell over the seatdyn library beside the CLI.
//!
//! Every function parses its arguments, calls the same library functions the CLI calls, and converts the
//! result to Python (numpy arrays, dicts shaped as the CLI's JSON). Long calls run without the GIL; a Rust
//! panic becomes a `RuntimeError` instead of aborting the interpreter. The pure-Python package around this
//! module (python/seatdyn/) adds the docstrings' stubs and the warnings' category.

use pyo3::exceptions::{PyRuntimeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

mod calls;
mod posture;

pyo3::create_exception!(
    seatdyn,
    LoadError,
    PyValueError,
    "A posture, assembly or URDF that does not load (or has no static equilibrium); the message is the \
     CLI's: `file:line:col: what` and a hint."
);
pyo3::create_exception!(
    seatdyn,
    SeatdynWarning,
    PyUserWarning,
    "What the CLI prints as `warning: ...` on stderr (joints outside their limits, a body leaving the \
     seat, an unstable linear model that is simulated anyway)."
);

/// Runs `f` with the GIL released; a panic inside becomes a `RuntimeError` (the interpreter survives).
pub(crate) fn detached<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> T + Send,
{
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|payload| {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            PyRuntimeError::new_err(format!(
                "internal error in seatdyn (a bug: please report it with the input): {what}"
            ))
        })
}

/// A `ValueError` with the error's whole chain, as the CLI prints it after `error: `.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A `RuntimeError` (a computation that failed on valid input), with the library's message.
pub(crate) fn runtime_error(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(e.to_string())
}

/// Issues each message as a `seatdyn.SeatdynWarning` (the CLI's `warning: ...` lines).
pub(crate) fn warn(py: Python<'_>, messages: &[String]) -> PyResult<()> {
    if messages.is_empty() {
        return Ok(());
    }
    let warnings = py.import("warnings")?;
    let category = py.get_type::<SeatdynWarning>();
    for m in messages {
        warnings.call_method1("warn", (m.as_str(), &category, 2))?;
    }
    Ok(())
}

/// A JSON value as the Python object `json.loads` would make of the CLI's output.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(json_to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(o) => {
            let dict = PyDict::new(py);
            for (k, x) in o {
                dict.set_item(k, json_to_py(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// The native module.
#[pymodule]
fn _seatdyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("SeatdynWarning", py.get_type::<SeatdynWarning>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<posture::Posture>()?;
    m.add_function(wrap_pyfunction!(posture::load, m)?)?;
    m.add_function(wrap_pyfunction!(calls::exposure, m)?)?;
    m.add_function(wrap_pyfunction!(calls::ride, m)?)?;
    m.add_function(wrap_pyfunction!(calls::validate, m)?)?;
    Ok(())
}
