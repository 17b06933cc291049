//! Engine errors as Python exceptions: bad input is a `ValueError`, a failing simulation a
//! `shellfold.SimulationError`, an interrupted run `KeyboardInterrupt`.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use shell_core::{SimError, StepError};

pyo3::create_exception!(
    shellfold,
    SimulationError,
    PyRuntimeError,
    "The simulation failed (it diverged and smaller sub-steps did not help). The sheet keeps \
     the last good state."
);

/// The Python exception for an engine error, with the engine's message (the one the CLI
/// prints, which names the crease, the point or the time of the failure).
pub(crate) fn sim_error(e: &SimError) -> PyErr {
    sim_error_with(e, e.to_string())
}

/// The Python exception for an engine error, with `message` (the error's own, with context).
pub(crate) fn sim_error_with(e: &SimError, message: String) -> PyErr {
    match e {
        SimError::Step(StepError::Diverged { .. } | StepError::Model(_) | StepError::Linear(_)) => {
            SimulationError::new_err(message)
        }
        SimError::Interrupted => PyKeyboardInterrupt::new_err(message),
        SimError::Surgery { .. }
        | SimError::Vertex { .. }
        | SimError::Invalid(_)
        | SimError::Model(_)
        | SimError::Step(StepError::Invalid(_) | StepError::Intersects { .. }) => {
            PyValueError::new_err(message)
        }
    }
}

/// A `ValueError` with this message.
pub(crate) fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// Runs `f`, turning a panic (a bug: inputs are validated before they reach the engine) into
/// a `SimulationError` instead of letting it unwind into Python.
pub(crate) fn no_panic<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| {
        let what = p
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        SimulationError::new_err(format!(
            "internal error (a bug in shellfold, please report it): {what}"
        ))
    })
}
