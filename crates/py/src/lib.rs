//! Python bindings of shellfold (module `shellfold._shellfold`, built by maturin).
//!
//! For now the module exposes the sheet mesher; the simulation classes come with the engine.

use fold_mesh::{Mesh, Resolution};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Flat mesh as (material coordinates, faces).
type FlatMesh = (Vec<[f64; 2]>, Vec<[u32; 3]>);

/// Material coordinates (N×2) and counter-clockwise faces (M×3) of a `width × height`
/// rectangle, minimal when `edge_length` is None, else near-equilateral at that length.
#[pyfunction]
#[pyo3(signature = (width, height, edge_length=None))]
fn rectangle_mesh(width: f64, height: f64, edge_length: Option<f64>) -> PyResult<FlatMesh> {
    let res = edge_length.map_or(Resolution::Minimal, Resolution::EdgeLength);
    let mesh =
        Mesh::rectangle(width, height, res).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let faces = mesh.triangles().iter().map(|t| t.map(|v| v.0)).collect();
    Ok((mesh.uvs().to_vec(), faces))
}

/// The native part of the `shellfold` package.
#[pymodule]
fn _shellfold(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rectangle_mesh, m)?)?;
    Ok(())
}
