//! `shellfold.Material`.

use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::value_error;

/// An isotropic sheet material: Young's modulus (Pa), Poisson ratio, thickness (m) and
/// density (kg/m³). `Material.preset(name)` gives the named presets.
#[pyclass(module = "shellfold._shellfold", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct Material {
    pub(crate) inner: shell_core::Material,
}

#[pymethods]
impl Material {
    #[new]
    fn new(youngs_modulus: f64, poisson: f64, thickness: f64, density: f64) -> PyResult<Self> {
        shell_core::Material::new(youngs_modulus, poisson, thickness, density)
            .map(|inner| Material { inner })
            .map_err(|e| value_error(e.to_string()))
    }

    /// A named preset: "kami", "printer-paper", "cardstock" or "cloth-like".
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        shell_core::Material::preset(name)
            .map(|inner| Material { inner })
            .map_err(|e| value_error(e.to_string()))
    }

    /// The preset names `preset` knows.
    #[staticmethod]
    fn preset_names(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, shell_core::PRESET_NAMES)
    }

    /// Young's modulus E (Pa).
    #[getter]
    fn youngs_modulus(&self) -> f64 {
        self.inner.youngs_modulus()
    }
    /// Poisson ratio ν.
    #[getter]
    fn poisson(&self) -> f64 {
        self.inner.poisson_ratio()
    }
    /// Thickness (m).
    #[getter]
    fn thickness(&self) -> f64 {
        self.inner.thickness()
    }
    /// Density (kg/m³).
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }
    /// Bending stiffness D = E t³ / (12 (1 − ν²)) (N·m).
    #[getter]
    fn bending_stiffness(&self) -> f64 {
        self.inner.bending_stiffness()
    }
    /// Stretching stiffness E t / (1 − ν²) (N/m).
    #[getter]
    fn stretching_stiffness(&self) -> f64 {
        self.inner.stretching_stiffness()
    }
    /// Mass per area ρ t (kg/m²).
    #[getter]
    fn mass_per_area(&self) -> f64 {
        self.inner.mass_per_area()
    }

    fn __repr__(&self) -> String {
        format!(
            "Material(youngs_modulus={:?}, poisson={:?}, thickness={:?}, density={:?})",
            self.inner.youngs_modulus(),
            self.inner.poisson_ratio(),
            self.inner.thickness(),
            self.inner.density()
        )
    }
}
