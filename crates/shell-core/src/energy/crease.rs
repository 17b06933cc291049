//! Crease hinges: the stiffness of edges that are part of a fold line.
//!
//! A crease uses the same dihedral angle, parametrisations and kernel as a plain hinge
//! ([`crate::energy::hinge`]); only its coefficient `c_e` in `W = c_e (φ(θ) − φ(θ̄))²` differs.
//!
//! # Why the default is a torsional spring per unit length
//! The plain-hinge coefficient `k·3|ē|²/(Ā₁+Ā₂)` ∝ |ē|/h̄ discretises a *distributed* curvature:
//! the same fold angle spread over a narrower strip costs more. A crease in paper is the
//! opposite: a line of damaged fibres that behaves like a hinge with a rotational stiffness per
//! unit length, `½ κ |ē| (θ − θ̄)²`, independent of the triangles beside it (Lechenault, Thiria
//! and Adda-Bedia, "Mechanical response of a creased sheet", PRL 112, 244301 (2014), who also
//! introduce the length `L* = D/κ`). With the 1/h factor a crease would stiffen as the mesh
//! beside it is refined, and the thin slivers that fold-line surgery leaves would give the huge
//! forces that the seed paper's conclusion reports (it suggests dropping the height term for
//! creases for that reason). [`CreaseModel::HingeFactor`] keeps the Discrete Shells form,
//! multiplied by a factor, for comparison with that model.

use crate::{CoreError, Material};

/// How crease edges are stiffened. The energy of every variant is `c_e (φ(θ) − φ(θ̄))²`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum CreaseModel {
    /// The plain Discrete Shells hinge times `factor`: `c_e = factor · (D/6) · 3|ē|²/(Ā₁+Ā₂)`.
    HingeFactor(f64),
    /// Torsional spring with stiffness per unit length `kappa` (N, i.e. J/m per rad²):
    /// `c_e = ½ κ |ē|`.
    Torsional {
        /// κ in N per rad².
        kappa: f64,
    },
    /// Torsional spring with `κ = D / length_scale` (Lechenault et al.'s `L* = D/κ`, in m).
    TorsionalFromBending {
        /// `L*` in metres.
        length_scale: f64,
    },
}

/// The default `L*` = 5 mm: of the order of the paper-like sheets of
/// Lechenault et al., not a measurement for any particular paper.
pub const DEFAULT_CREASE_LENGTH_SCALE: f64 = 5e-3;

impl Default for CreaseModel {
    fn default() -> Self {
        CreaseModel::TorsionalFromBending {
            length_scale: DEFAULT_CREASE_LENGTH_SCALE,
        }
    }
}

impl CreaseModel {
    /// Checks the parameter: finite and ≥ 0 (factor, κ), or > 0 (length scale).
    ///
    /// # Errors
    /// [`CoreError::InvalidOption`] naming the parameter.
    pub fn validate(&self) -> Result<(), CoreError> {
        let (name, v, ok) = match *self {
            CreaseModel::HingeFactor(f) => ("crease hinge factor", f, f >= 0.0),
            CreaseModel::Torsional { kappa } => ("crease stiffness kappa", kappa, kappa >= 0.0),
            CreaseModel::TorsionalFromBending { length_scale } => {
                ("crease length scale", length_scale, length_scale > 0.0)
            }
        };
        if v.is_finite() && ok {
            Ok(())
        } else {
            Err(CoreError::InvalidOption(format!(
                "{name} = {v} must be finite and {}",
                if matches!(self, CreaseModel::TorsionalFromBending { .. }) {
                    "> 0"
                } else {
                    ">= 0"
                }
            )))
        }
    }

    /// The coefficient `c_e` of a crease of rest length `edge_length` between rest faces of
    /// areas `area1`, `area2`.
    pub fn coefficient(
        &self,
        material: &Material,
        edge_length: f64,
        area1: f64,
        area2: f64,
    ) -> f64 {
        match *self {
            CreaseModel::HingeFactor(f) => {
                f * super::hinge::bending_coefficient(
                    material.bending_stiffness(),
                    edge_length,
                    area1,
                    area2,
                )
            }
            CreaseModel::Torsional { kappa } => 0.5 * kappa * edge_length,
            CreaseModel::TorsionalFromBending { length_scale } => {
                0.5 * material.bending_stiffness() / length_scale * edge_length
            }
        }
    }
}
