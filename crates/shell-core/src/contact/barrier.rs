//! The contact energy of one pair: a log barrier on the gap between two layers.
//!
//! Two layers of paper of thickness `t` touch when their mid-surfaces are `t` apart. With `d`
//! the distance between a pair's primitives, the gap is `g = d − t` and the pair's energy is
//! the incremental-potential-contact barrier (Li et al. 2020; the thickness offset of
//! Li et al. 2021, "Codimensional IPC")
//!
//! `b(g) = −κ (g − ĝ)² ln(g / ĝ)` for `0 < g < ĝ`, 0 beyond,
//!
//! which is C² at `g = ĝ` and grows without bound as `g → 0`: no minimiser that starts with
//! positive gaps and keeps every step free of crossings (continuous collision detection) can
//! bring two layers closer than `t`. Edge–edge pairs are multiplied by the mollifier
//! `m(c) = (2 − c/ε) c/ε` for `c = |a × b|² < ε`, 1 beyond, with `ε = 10⁻³ |ā|² |b̄|²` from the
//! rest lengths: the distance between nearly parallel edges jumps between regions, the
//! mollified energy is C¹ across them.
//!
//! Derivatives: by the chain rule over `d = √s` on the squared distance `s` and its exact
//! derivatives ([`super::closed_form`], checked against the dual numbers of
//! [`super::distance`]),
//! `∇d = ∇s / 2d`, `∇²d = ∇²s / 2d − ∇d ∇dᵀ / d`, `∇E = b′ ∇d`, `∇²E = b″ ∇d ∇dᵀ + b′ ∇²d`.

use nalgebra::SymmetricEigen;

use super::closed_form::{edge_cross_squared_derivatives, squared_distance_derivatives};
use super::distance::DistanceType;
use crate::energy::{Mat12, Vec12};
use crate::Vec3;

/// The barrier's constants.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Barrier {
    /// Stiffness κ (J/m²).
    pub stiffness: f64,
    /// The range ĝ of gaps it acts on (m).
    pub range: f64,
    /// The distance two mid-surfaces keep: the paper's thickness (m).
    pub thickness: f64,
}

/// An energy of a pair's gap `g`: the barrier, or the penalty baseline
/// ([`super::penalty::Penalty`]).
pub trait GapLaw {
    /// The energy and its first two derivatives at gap `g`; zeros at or beyond the range.
    fn scalar(&self, g: f64) -> (f64, f64, f64);
    /// The range of gaps it acts on (m).
    fn range(&self) -> f64;
    /// The distance the gap is measured from (m).
    fn thickness(&self) -> f64;
}

impl GapLaw for Barrier {
    fn scalar(&self, g: f64) -> (f64, f64, f64) {
        Barrier::scalar(self, g)
    }
    fn range(&self) -> f64 {
        self.range
    }
    fn thickness(&self) -> f64 {
        self.thickness
    }
}

impl Barrier {
    /// `b(g)`, `b′(g)`, `b″(g)`; `+∞` at or below zero gap, zeros at or beyond the range.
    pub fn scalar(&self, g: f64) -> (f64, f64, f64) {
        let (k, r) = (self.stiffness, self.range);
        if g >= r {
            return (0.0, 0.0, 0.0);
        }
        if g <= 0.0 {
            return (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        }
        let l = (g / r).ln();
        let u = g - r;
        let b = -k * u * u * l;
        let db = -k * (2.0 * u * l + u * u / g);
        let ddb = -k * (2.0 * l + 4.0 * u / g - u * u / (g * g));
        (b, db, ddb)
    }

    /// The distance within which a pair is active: `t + ĝ`.
    pub fn reach(&self) -> f64 {
        self.thickness + self.range
    }
}

/// The mollifier of an edge–edge pair, `ε` from its rest edges.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Mollifier {
    /// `ε = 10⁻³ |ā|² |b̄|²` (m⁴).
    pub epsilon: f64,
}

impl Mollifier {
    /// The mollifier of two edges with rest lengths `la`, `lb`.
    pub fn from_rest_lengths(la: f64, lb: f64) -> Mollifier {
        Mollifier {
            epsilon: 1e-3 * la * la * lb * lb,
        }
    }

    /// `m(c)`.
    pub fn value(&self, c: f64) -> f64 {
        self.scalar(c).0
    }

    /// `m(c)`, `m′(c)`, `m″(c)`.
    fn scalar(&self, c: f64) -> (f64, f64, f64) {
        let e = self.epsilon;
        if c >= e {
            (1.0, 0.0, 0.0)
        } else {
            let q = c / e;
            ((2.0 - q) * q, 2.0 / e - 2.0 * c / (e * e), -2.0 / (e * e))
        }
    }
}

/// One pair's energy and derivatives ([`pair_energy`]).
pub struct PairEnergy {
    /// The energy (J).
    pub energy: f64,
    /// Its gradient.
    pub grad: Vec12,
    /// Its Hessian (zero unless asked for).
    pub hess: Mat12,
    /// The pair's gap `d − t` (m).
    pub gap: f64,
}

/// One pair's energy under `law` (the barrier, or the penalty baseline), gradient and (when
/// asked for) Hessian at `x` (vertex order of [`super::distance`]); `None` when the pair is
/// beyond the law's reach. Under the barrier the gap must be positive (the caller's
/// continuous collision detection keeps it so); at or below zero the energy is `+∞` with
/// zero derivatives. Primitives that touch (distance 0, where the distance has no
/// gradient) get the law's energy with zero derivatives.
///
/// `project`: replace the Hessian by its nearest positive-semidefinite matrix (eigenvalues
/// clamped at zero), as the barrier's curvature along the distance is positive but the
/// curvature of the distance itself is not.
pub fn pair_energy(
    law: &impl GapLaw,
    ty: DistanceType,
    mollifier: Option<Mollifier>,
    x: &[Vec3; 4],
    hessian: bool,
    project: bool,
) -> Option<PairEnergy> {
    let (s, ds, dds) = squared_distance_derivatives(ty, x);
    let d = s.sqrt();
    let gap = d - law.thickness();
    if gap >= law.range() {
        return None;
    }
    let (b, db, ddb) = law.scalar(gap);
    if !b.is_finite() || d == 0.0 {
        return Some(PairEnergy {
            energy: b,
            grad: Vec12::zeros(),
            hess: Mat12::zeros(),
            gap,
        });
    }
    let dd = ds / (2.0 * d);
    let mut energy = b;
    let mut grad = db * dd;
    let mut hess = if hessian {
        let ddd = dds / (2.0 * d) - dd * dd.transpose() / d;
        ddb * dd * dd.transpose() + db * ddd
    } else {
        Mat12::zeros()
    };
    if let Some(m) = mollifier {
        let (c, dc, ddc) = edge_cross_squared_derivatives(x);
        let (mv, dm, ddm) = m.scalar(c);
        if mv < 1.0 {
            let gm = dm * dc;
            if hessian {
                let hm = ddm * dc * dc.transpose() + dm * ddc;
                hess = mv * hess + gm * grad.transpose() + grad * gm.transpose() + b * hm;
            }
            grad = mv * grad + b * gm;
            energy = mv * b;
        }
    }
    if hessian && project {
        hess = project_psd(&hess);
    }
    Some(PairEnergy {
        energy,
        grad,
        hess,
        gap,
    })
}

/// The nearest positive-semidefinite matrix: eigenvalues clamped at zero.
pub fn project_psd(h: &Mat12) -> Mat12 {
    let eig = SymmetricEigen::new(*h);
    if eig.eigenvalues.iter().all(|&l| l >= 0.0) {
        return *h;
    }
    let clamped = eig.eigenvalues.map(|l| l.max(0.0));
    eig.eigenvectors * Mat12::from_diagonal(&clamped) * eig.eigenvectors.transpose()
}
