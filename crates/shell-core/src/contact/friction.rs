//! Friction between layers: lagged, smoothed Coulomb friction (Li et al. 2020,
//! "Incremental Potential Contact", §5).
//!
//! Each pair the barrier pushes apart at the start of a sub-step, `x⁰`, becomes a friction
//! pair with what it had there held fixed ("lagged"): the normal force `λ = −m b′(g)` (the
//! barrier's push, with the edge–edge mollifier `m`), the weights `w` of the closest points
//! (`Σ wᵢ xᵢ` is the vector between them: `[1, −β₀, −β₁, −β₂]` for a point and a triangle's
//! point of barycentric coordinates β, `[1 − s, s, −(1 − r), −r]` for two edges' points at
//! parameters `s`, `r`), and the projector `P = I − n nᵀ` onto the tangent plane, `n` the unit
//! vector between the closest points. The pair's tangential slip over the sub-step is then
//! linear in the positions,
//!
//! `u(x) = P Σ wᵢ (xᵢ − xᵢ⁰)`,
//!
//! and friction is the dissipation potential `D(x) = μ λ f₀(|u|)` added to the incremental
//! potential: its force `−∇D = −μ λ f₁(|u|) Wᵀ û` (W the 3 × 12 map `x ↦ P Σ wᵢ xᵢ`) has the
//! Coulomb magnitude `μ λ` once the slip exceeds `ε`, and grows from zero below it, where
//! `f₁(y) = 2y/ε − y²/ε²` and `f₀(y) = y²/ε − y³/(3ε²) + ε/3` (`f₀(y) = y` beyond `ε`, so
//! `f₀′ = f₁` and both are C¹). `ε = v_s h`, the stick speed `v_s` times the sub-step: sliding
//! slower than `v_s` is the smoothed stand-in for sticking.
//!
//! Derivatives, with `y = |u|`: `∇D = μ λ Wᵀ (f₁(y)/y) u` and
//! `∇²D = μ λ Wᵀ [ (f₁/y) I + (f₁/y)′ u uᵀ / y ] W`, i.e. below `ε`
//! `μ λ Wᵀ [ (2/ε − y/ε²) I − u uᵀ/(ε² y) ] W` and beyond it `μ λ Wᵀ (I − û ûᵀ) W / y`: both
//! positive-semidefinite (eigenvalues `2/ε − 2y/ε²` and `2/ε − y/ε²` below `ε`; 0 and `1/y`
//! beyond), and finite at `y = 0`, where the first is `2/ε I`.
//!
//! Lagging makes friction one sub-step late: a pair that comes into contact during a
//! sub-step feels friction from the next one on, with the normal force it had at that
//! sub-step's start.

use nalgebra::Matrix3;

use super::distance::DistanceType;
use crate::energy::{Mat12, Vec12};
use crate::Vec3;

/// One pair's friction, lagged at the start of a sub-step.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionPair {
    /// The pair's four vertices (vertex order of [`super::distance`]).
    pub vertices: [usize; 4],
    /// Closest-point weights `w`.
    pub weights: [f64; 4],
    /// The projector onto the tangent plane, `I − n nᵀ`.
    pub tangent: Matrix3<f64>,
    /// `P Σ wᵢ xᵢ⁰`: the slip is measured from it.
    pub origin: Vec3,
    /// `μ λ`: the sliding friction force (N).
    pub force: f64,
}

/// The weights `w` of a pair's closest points at `x` for the region `ty`: `Σ wᵢ xᵢ` is the
/// vector from the second primitive's closest point to the first's.
pub fn closest_weights(ty: DistanceType, x: &[Vec3; 4]) -> [f64; 4] {
    let mut w = [0.0; 4];
    match ty {
        DistanceType::PointPoint(i, j) => {
            w[i as usize] = 1.0;
            w[j as usize] = -1.0;
        }
        DistanceType::PointEdge(i, j, k) => {
            let (i, j, k) = (i as usize, j as usize, k as usize);
            let e = x[k] - x[j];
            let l2 = e.norm_squared();
            let s = if l2 > 0.0 {
                ((x[i] - x[j]).dot(&e) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            // The point is the first primitive's unless it is an end of the second edge.
            let sign = if i >= 2 { -1.0 } else { 1.0 };
            w[i] = sign;
            w[j] = -sign * (1.0 - s);
            w[k] = -sign * s;
        }
        DistanceType::PointPlane => {
            let (e1, e2, r) = (x[2] - x[1], x[3] - x[1], x[0] - x[1]);
            let [b1, b2] = solve2(
                [e1.dot(&e1), e1.dot(&e2), e2.dot(&e2)],
                [e1.dot(&r), e2.dot(&r)],
            );
            w = [1.0, -(1.0 - b1 - b2), -b1, -b2];
        }
        DistanceType::LineLine => {
            // a0 + s da and b0 + r db closest: (a − b)·da = 0 = (a − b)·db, symmetric in
            // (s, −r).
            let (da, db, r0) = (x[1] - x[0], x[3] - x[2], x[0] - x[2]);
            let [s, minus_r] = solve2(
                [da.dot(&da), da.dot(&db), db.dot(&db)],
                [-da.dot(&r0), -db.dot(&r0)],
            );
            w = [1.0 - s, s, -(1.0 + minus_r), minus_r];
        }
    }
    w
}

/// Solves the symmetric 2 × 2 system `[a b; b c] z = r`, given as `[a, b, c]` (zeros when
/// singular: a degenerate pair's closest points are its first vertices).
fn solve2(m: [f64; 3], r: [f64; 2]) -> [f64; 2] {
    let [a, b, c] = m;
    let det = a * c - b * b;
    if det.abs() <= f64::MIN_POSITIVE {
        return [0.0, 0.0];
    }
    [(r[0] * c - b * r[1]) / det, (a * r[1] - b * r[0]) / det]
}

impl FrictionPair {
    /// The friction pair of a pair at `x0` in region `ty`, pushed apart with force `normal`
    /// (N), for the coefficient `mu`.
    pub fn lag(
        vertices: [usize; 4],
        ty: DistanceType,
        x0: &[Vec3; 4],
        normal: f64,
        mu: f64,
    ) -> FrictionPair {
        let weights = closest_weights(ty, x0);
        let gap: Vec3 = (0..4).map(|i| weights[i] * x0[i]).sum();
        let n = gap / gap.norm();
        let tangent = Matrix3::identity() - n * n.transpose();
        FrictionPair {
            vertices,
            weights,
            tangent,
            origin: tangent * gap,
            force: mu * normal,
        }
    }

    /// The slip `u` at `x` (the pair's four positions).
    pub fn slip(&self, x: &[Vec3; 4]) -> Vec3 {
        let s: Vec3 = (0..4).map(|i| self.weights[i] * x[i]).sum();
        self.tangent * s - self.origin
    }

    /// `D`, and with `derivatives` its gradient and Hessian, at `x` for the slip scale `eps`.
    pub fn eval(&self, x: &[Vec3; 4], eps: f64, derivatives: bool) -> (f64, Vec12, Mat12) {
        let u = self.slip(x);
        let y = u.norm();
        let k = self.force;
        let energy = k * f0(y, eps);
        if !derivatives {
            return (energy, Vec12::zeros(), Mat12::zeros());
        }
        // (f₁/y) and the coefficient of u uᵀ in the 3 × 3 Hessian.
        let (a, b) = if y < eps {
            (
                2.0 / eps - y / (eps * eps),
                if y > 0.0 { -1.0 / (eps * eps * y) } else { 0.0 },
            )
        } else {
            (1.0 / y, -1.0 / (y * y * y))
        };
        let g3 = k * a * u;
        let h3 = k * (a * Matrix3::identity() + b * u * u.transpose());
        // W = P ⊗ wᵀ: the gradient block of vertex i is wᵢ P g3 (= wᵢ g3, g3 being tangent),
        // the Hessian block (i, j) is wᵢ wⱼ P h3 P.
        let ph = self.tangent * h3 * self.tangent;
        let mut grad = Vec12::zeros();
        let mut hess = Mat12::zeros();
        for i in 0..4 {
            let gi = self.weights[i] * (self.tangent * g3);
            grad.fixed_rows_mut::<3>(3 * i).copy_from(&gi);
            for j in 0..4 {
                let block = self.weights[i] * self.weights[j] * ph;
                hess.fixed_view_mut::<3, 3>(3 * i, 3 * j).copy_from(&block);
            }
        }
        (energy, grad, hess)
    }
}

/// `f₀(y)`: `y²/ε − y³/(3ε²) + ε/3` below `ε`, `y` beyond.
pub fn f0(y: f64, eps: f64) -> f64 {
    if y < eps {
        y * y / eps - y * y * y / (3.0 * eps * eps) + eps / 3.0
    } else {
        y
    }
}
