//! Python bindings of shellfold: the native module `shellfold._shellfold`, built by maturin.
//!
//! The Python package `shellfold` (in `python/shellfold`) re-exports these classes and adds
//! `run_script`, which calls `run_cli` (the `shellfold` command line as a library), and
//! `fold_script` and `sweep`, built on `script::fold_script`. Every
//! array that goes to Python is a fresh copy; every array that comes in is checked for shape,
//! dtype and finiteness before it reaches the engine, so no Rust panic crosses the boundary
//! (a panic would be a bug; long calls still catch one and raise `SimulationError`).

#![warn(missing_docs)]

use pyo3::prelude::*;

mod arrays;
mod errors;
mod material;
mod script;
mod sheet;

pub use errors::SimulationError;
pub use material::Material;
pub use sheet::Sheet;

/// Runs the `shellfold` command line with `args` (without the program name), with the GIL
/// released: returns `(exit status, stdout, stderr)`. `shellfold.run_script` is built on it.
#[pyfunction]
fn run_cli(py: Python<'_>, args: Vec<String>) -> PyResult<(u8, String, String)> {
    let (status, out, err) = py.detach(|| {
        errors::no_panic(|| {
            let mut out = Vec::new();
            let mut err = Vec::new();
            let argv = std::iter::once("shellfold".to_string()).chain(args);
            let status = shellfold_cli::run(argv, &mut out, &mut err);
            (status, out, err)
        })
    })?;
    Ok((
        status,
        String::from_utf8_lossy(&out).into_owned(),
        String::from_utf8_lossy(&err).into_owned(),
    ))
}

/// The native part of the `shellfold` package.
#[pymodule]
fn _shellfold(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // The array conversions need numpy; importing it here turns a missing numpy into an
    // ImportError instead of a panic on first use.
    m.py().import("numpy")?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_class::<Material>()?;
    m.add_class::<Sheet>()?;
    m.add_function(wrap_pyfunction!(run_cli, m)?)?;
    m.add_function(wrap_pyfunction!(script::fold_script, m)?)?;
    m.add(
        "MATERIAL_PRESETS",
        pyo3::types::PyTuple::new(m.py(), shell_core::PRESET_NAMES)?,
    )?;
    Ok(())
}
