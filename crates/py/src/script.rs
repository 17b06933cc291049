//! `fold_script`: a fold script or FOLD crease pattern loaded as `shellfold run` loads it and
//! run in this process, returning the sheet in its final state (what `shellfold.sweep`
//! measures). It runs the same steps through the same engine calls as the command line, so
//! the final state is the command line's bit for bit.

use std::ops::ControlFlow;
use std::path::PathBuf;

use pyo3::exceptions::PyBaseException;
use pyo3::prelude::*;
use shell_core::script::{apply, load_input, Input, PatternRun, ScriptEvent};

use crate::errors::{no_panic, sim_error_with, value_error};
use crate::sheet::{Sheet, SignalPoll, Tally};

/// Loads the fold script or FOLD crease pattern at `path` as `shellfold run PATH` does (a
/// pattern with `--fold-percent`, `--size` and `--fold-duration` set to `fold_percent`,
/// `size` and `fold_duration`) and runs every step of it with the GIL released. Returns the
/// sheet in its final state and None, or, when a step failed, the sheet in the last good
/// state and the error: `SimulationError` when the simulation failed, `ValueError` when
/// the step could not be carried out (the messages name the file, the step and the time,
/// as the command line's do).
///
/// Raises `ValueError` when the input cannot be read or is malformed. Ctrl-C raises
/// `KeyboardInterrupt`; `poll`, when given, is called (with the GIL) about every 0.1 s
/// and an exception it raises stops the run and propagates.
#[pyfunction]
#[pyo3(signature = (path, *, fold_percent=100.0, size=None, fold_duration=2.0, poll=None))]
pub fn fold_script(
    py: Python<'_>,
    path: PathBuf,
    fold_percent: f64,
    size: Option<f64>,
    fold_duration: f64,
    poll: Option<Py<PyAny>>,
) -> PyResult<(Sheet, Option<Py<PyBaseException>>)> {
    let run = PatternRun {
        size,
        percent: fold_percent,
        duration: fold_duration,
        ..PatternRun::default()
    };
    let Input {
        name,
        script,
        mut sim,
        ..
    } = load_input(&path, &run).map_err(value_error)?;
    let mut tally = Tally::default();
    let mut signals = SignalPoll::with_callback(poll);
    let result = py.detach(|| {
        no_panic(|| {
            apply(&script, &mut sim, |_, e| {
                if let ScriptEvent::Stepped(d) = e {
                    tally.record(d);
                }
                match signals.poll() {
                    Ok(()) => ControlFlow::Continue(()),
                    Err(_) => ControlFlow::Break(()),
                }
            })
        })
    })?;
    if let Some(e) = signals.err {
        return Err(e);
    }
    let failure = result.err().map(|(k, e)| {
        let message = format!("{name}: step {}: {e} at t = {:.4} s", k + 1, sim.state().t);
        sim_error_with(&e, message).into_value(py)
    });
    Ok((Sheet::of_simulation(sim, script.solver.dt, tally), failure))
}
