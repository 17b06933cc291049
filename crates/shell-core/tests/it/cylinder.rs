//! Calibration of the bending energy: a sheet wrapped isometrically onto a cylinder of
//! curvature κ must have the plate energy (D/2) κ² A (the Gaussian-curvature term vanishes on
//! a cylinder). With `k = D/6` (see `shell_core::energy::hinge::BENDING_CALIBRATION` for the
//! derivation) the measured ratios are about 1; `k = D/4` would give about 1.5.
//!
//! The default mesh: a 0.2 m square, `Mesh::rectangle` with edge length 0.2/30 (30 columns,
//! 35 rows of near-equilateral triangles). Boundary edges carry no hinge in Discrete Shells,
//! so the total energy misses a strip along the outline: O(ℓ/L), vanishing under refinement.
//! The tests check the energy against (D/2)κ² times
//! - the area the hinges represent, Σ_e (Ā₁+Ā₂)/3 (the calibration proper), and
//! - the whole sheet area A, on the default mesh and under refinement.

use fold_mesh::{Mesh, Resolution};
use shell_core::{Material, ModelOptions, ShellModel, Vec3};

#[derive(Copy, Clone, Debug, PartialEq)]
enum Axis {
    /// Cylinder axis parallel to the sheet's x side (the rows of the mesh).
    X,
    /// Cylinder axis parallel to the y side.
    Y,
}

struct Wrapped {
    /// Energy / ((D/2) κ² A) with A the sheet area.
    sheet_ratio: f64,
    /// Energy / ((D/2) κ² Σ_e (Ā₁+Ā₂)/3).
    dual_ratio: f64,
    /// Number of triangle rows of the mesh.
    rows: usize,
}

/// A `side × side` sheet with edge length `side / n`, wrapped onto a cylinder of curvature
/// `kappa` about an axis parallel to `axis` through the sheet's centre line.
fn wrapped(side: f64, n: f64, kappa: f64, axis: Axis) -> Wrapped {
    let mesh = Mesh::rectangle(side, side, Resolution::EdgeLength(side / n)).unwrap();
    let mat = Material::preset("printer-paper").unwrap();
    let model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let x: Vec<Vec3> = model
        .rest_positions()
        .iter()
        .map(|p| {
            let (along, across) = match axis {
                Axis::X => (p.x, p.y - 0.5 * side),
                Axis::Y => (p.y, p.x - 0.5 * side),
            };
            let a = kappa * across;
            let (s, z) = (a.sin() / kappa, (1.0 - a.cos()) / kappa);
            match axis {
                Axis::X => Vec3::new(along, s, z),
                Axis::Y => Vec3::new(s, along, z),
            }
        })
        .collect();
    let e = model.energy(&x).unwrap();
    assert_eq!(e.crease, 0.0);
    // The chords of the wrap are shortened by O(κ²ℓ²), so there is some membrane energy too;
    // the comparison is of the bending term alone.
    let dual: f64 = model
        .hinges()
        .iter()
        .map(|h| (mesh.face_area(h.faces[0]) + mesh.face_area(h.faces[1])) / 3.0)
        .sum();
    let mut ys: Vec<f64> = mesh.uvs().iter().map(|p| p[1]).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let plate = 0.5 * mat.bending_stiffness() * kappa * kappa;
    Wrapped {
        sheet_ratio: e.bend / (plate * mesh.sheet_area()),
        dual_ratio: e.bend / (plate * dual),
        rows: ys.len() - 1,
    }
}

const SIDE: f64 = 0.2;
const KAPPA: f64 = 5.0; // one radian of turning across the sheet

#[test]
fn calibration_k_equals_d_over_6_on_the_default_mesh() {
    for axis in [Axis::X, Axis::Y] {
        let w = wrapped(SIDE, 30.0, KAPPA, axis);
        eprintln!(
            "default mesh (ℓ = L/30, {} rows), axis ∥ {axis:?}: E / ((D/2)κ²A) = {:.4}, E / ((D/2)κ² A_hinges) = {:.4}",
            w.rows, w.sheet_ratio, w.dual_ratio
        );
        assert!(
            (w.dual_ratio - 1.0).abs() < 0.02,
            "axis {axis:?}: energy per hinge area is {:.4} of the plate energy",
            w.dual_ratio
        );
    }
}

#[test]
fn axis_along_the_rows_misses_exactly_one_row_of_boundary_energy() {
    // With the axis parallel to the rows, only the row-parallel edges bend (the ±60° edges have
    // θ = κℓ(1 + 2cos 2ψ)/(2√3) = 0 at leading order). A row-parallel edge between rows of
    // height h has θ = κh and coefficient (D/6)·3ℓ²/(ℓh) = Dℓ/(2h): energy (D/2)κ²·ℓh, exactly
    // the plate energy of the two half-triangles it spans. The top and bottom boundary rows of
    // edges have no hinge, so the energy is (D/2)κ²A·(rows − 1)/rows.
    for n in [15.0, 30.0, 60.0] {
        let w = wrapped(SIDE, n, KAPPA, Axis::X);
        let expected = (w.rows as f64 - 1.0) / w.rows as f64;
        assert!(
            (w.sheet_ratio / expected - 1.0).abs() < 2e-3,
            "n = {n}: ratio {:.5}, predicted {expected:.5}",
            w.sheet_ratio
        );
    }
}

#[test]
fn cylinder_energy_converges_to_the_plate_energy() {
    let default_y = wrapped(SIDE, 30.0, KAPPA, Axis::Y);
    assert!(
        (default_y.sheet_ratio - 1.0).abs() < 0.02,
        "axis ∥ y on the default mesh: {:.4}",
        default_y.sheet_ratio
    );
    let mut last = [f64::INFINITY; 2];
    for n in [30.0, 60.0, 120.0] {
        for (i, axis) in [Axis::X, Axis::Y].into_iter().enumerate() {
            let w = wrapped(SIDE, n, KAPPA, axis);
            let err = (w.sheet_ratio - 1.0).abs();
            eprintln!(
                "ℓ = L/{n}, axis ∥ {axis:?}: E / ((D/2)κ²A) = {:.4}",
                w.sheet_ratio
            );
            if n >= 60.0 {
                assert!(err < 0.02, "ℓ = L/{n}, axis {axis:?}: {:.4}", w.sheet_ratio);
            }
            if n >= 120.0 {
                assert!(err < last[i], "no convergence along {axis:?}");
            }
            last[i] = err;
        }
    }
}

#[test]
fn cylinder_energy_is_quadratic_in_curvature() {
    for axis in [Axis::X, Axis::Y] {
        let a = wrapped(SIDE, 30.0, 1.0, axis).sheet_ratio;
        let b = wrapped(SIDE, 30.0, 10.0, axis).sheet_ratio;
        assert!((a / b - 1.0).abs() < 2e-3, "{axis:?}: {a} vs {b}");
    }
}
