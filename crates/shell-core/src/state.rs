//! The dynamic state of a sheet: positions, velocities, accelerations and time.

use crate::Vec3;

/// Positions (m), velocities (m/s) and accelerations (m/s², kept for Newmark) of every
/// vertex, and the simulation time (s).
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// World positions.
    pub x: Vec<Vec3>,
    /// Velocities.
    pub v: Vec<Vec3>,
    /// Accelerations of the last step (Newmark needs them; others keep them for output).
    pub a: Vec<Vec3>,
    /// Simulation time.
    pub t: f64,
}

impl State {
    /// At rest at positions `x`, time 0.
    pub fn at_rest(x: Vec<Vec3>) -> State {
        let n = x.len();
        State {
            x,
            v: vec![Vec3::zeros(); n],
            a: vec![Vec3::zeros(); n],
            t: 0.0,
        }
    }

    /// The flat sheet of a mesh at rest: material coordinates at z = 0.
    pub fn flat(mesh: &fold_mesh::Mesh) -> State {
        State::at_rest(
            mesh.uvs()
                .iter()
                .map(|p| Vec3::new(p[0], p[1], 0.0))
                .collect(),
        )
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True for a state without vertices.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Kinetic energy `½ Σ m |v|²` (J) for lumped masses `m`.
    pub fn kinetic_energy(&self, masses: &[f64]) -> f64 {
        self.v
            .iter()
            .zip(masses)
            .map(|(v, m)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        let ok = |w: &[Vec3]| w.iter().all(|p| p.iter().all(|c| c.is_finite()));
        ok(&self.x) && ok(&self.v) && ok(&self.a) && self.t.is_finite()
    }
}
