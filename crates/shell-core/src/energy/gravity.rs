//! Linear (load) terms: gravity and point forces.
//!
//! Gravity is the uniform body force of the sheet's mass ρ t Ā, lumped to the vertices by a
//! third of each adjacent face's rest area: vertex `v` has mass `m_v = ρ t Σ_{f ∋ v} Ā_f / 3`,
//! and energy `−m_v g·x_v`. A point force `f` at vertex `v` has energy `−f·x_v`. Both are
//! linear in the positions: constant gradients and zero Hessians. Energies are relative to the
//! origin of world coordinates.

use crate::Vec3;

/// Lumped vertex masses `ρ t Σ Ā_f / 3` (kg) for `n_vertices` vertices, from each face's
/// vertices and rest area.
pub fn lumped_masses(
    n_vertices: usize,
    faces: impl IntoIterator<Item = ([usize; 3], f64)>,
    mass_per_area: f64,
) -> Vec<f64> {
    let mut m = vec![0.0; n_vertices];
    for (v, area) in faces {
        let third = mass_per_area * area / 3.0;
        for i in v {
            m[i] += third;
        }
    }
    m
}

/// Gravity energy `−m g·x` of a vertex of mass `m` at `x`, with its gradient `−m g`.
#[inline]
pub fn gravity_energy(mass: f64, g: &Vec3, x: &Vec3) -> (f64, Vec3) {
    let f = g * mass;
    (-f.dot(x), -f)
}

/// Point-force energy `−f·x`, with its gradient `−f`.
#[inline]
pub fn point_force_energy(force: &Vec3, x: &Vec3) -> (f64, Vec3) {
    (-force.dot(x), -force)
}
