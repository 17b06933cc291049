//! Closed-form gradients and Hessians of the squared distances of [`super::distance`], in
//! the few difference vectors each region depends on.
//!
//! Every region's squared distance is a function of two or three differences of the pair's
//! points, `y = A x` (A a constant map of ±1 blocks): a point–point distance of `d = pᵢ − pⱼ`,
//! a point–edge distance of `q = pᵢ − pⱼ` and `e = pₖ − pⱼ`, and the plane and line–line
//! distances of `u`, `a`, `b` (below). Derivatives in `y` are written out and mapped back,
//! `∇ₓs = Aᵀ ∇ᵧs`, `∇²ₓs = Aᵀ ∇²ᵧs A`: a 9 × 9 Hessian at most instead of dual numbers over
//! all 12 coordinates.
//!
//! - Point–point: `s = |d|²`, `∇s = 2d`, `∇²s = 2I`.
//! - Point–edge: `s = w/m`, `c = q × e`, `w = |c|²`, `m = |e|²`; with `[v]×` the cross-product
//!   matrix, `∂c/∂q = −[e]×`, `∂c/∂e = [q]×`, so `∇w = 2 (e × c, c × q)`, and
//!   `∇²w = 2 [[|e|²I − eeᵀ, qeᵀ − (q·e)I − [c]×], [·ᵀ, |q|²I − qqᵀ]]`;
//!   `∇m = (0, 2e)`, `∇²m = (0, 2I)`; then the quotient rule.
//! - Plane and line–line: `s = h²/m`, `n = a × b`, `h = u·n` (a triple product), `m = |n|²`:
//!   `∇h = (n, b × u, u × a)`, `∇²h` has the blocks `∂²h/∂u∂a = −[b]×`, `∂²h/∂u∂b = [a]×`,
//!   `∂²h/∂a∂b = −[u]×`; `∇m = (0, 2 b × n, 2 n × a)` and `∇²m` as `∇²w` above with `(q, e)
//!   → (a, b)`. Point–plane: `u = p₀ − p₁`, `a = p₂ − p₁`, `b = p₃ − p₁`; line–line:
//!   `u = p₀ − p₂`, `a = p₁ − p₀`, `b = p₃ − p₂`.
//!
//! The edge–edge mollifier's `|a × b|²` is `m` of the two edges.

use nalgebra::{Matrix3, SMatrix, SVector};

use super::distance::DistanceType;
use crate::energy::{Mat12, Vec12};
use crate::Vec3;

/// A difference vector: `Σ sign · p[vertex]` over its terms.
type Difference = [(usize, f64); 2];

fn diff(x: &[Vec3; 4], d: &Difference) -> Vec3 {
    d.iter().map(|&(v, s)| s * x[v]).sum()
}

/// `∇ₓ = Aᵀ ∇ᵧ` and `∇²ₓ = Aᵀ ∇²ᵧ A` for `K` difference vectors.
fn map_back<const N: usize>(
    diffs: &[Difference],
    grad: &SVector<f64, N>,
    hess: &SMatrix<f64, N, N>,
) -> (Vec12, Mat12) {
    let mut g = Vec12::zeros();
    let mut h = Mat12::zeros();
    for (r, dr) in diffs.iter().enumerate() {
        for &(v, s) in dr {
            for k in 0..3 {
                g[3 * v + k] += s * grad[3 * r + k];
            }
            for (c, dc) in diffs.iter().enumerate() {
                let block = hess.fixed_view::<3, 3>(3 * r, 3 * c);
                for &(w, t) in dc {
                    let mut target = h.fixed_view_mut::<3, 3>(3 * v, 3 * w);
                    target += (s * t) * block;
                }
            }
        }
    }
    (g, h)
}

/// `|a × b|²` with its gradient and Hessian in `(a, b)`.
fn cross_squared(a: &Vec3, b: &Vec3) -> (f64, SVector<f64, 6>, SMatrix<f64, 6, 6>) {
    let n = a.cross(b);
    let mut g = SVector::<f64, 6>::zeros();
    g.fixed_rows_mut::<3>(0).copy_from(&(2.0 * b.cross(&n)));
    g.fixed_rows_mut::<3>(3).copy_from(&(2.0 * n.cross(a)));
    let i = Matrix3::identity();
    let aa = 2.0 * (b.norm_squared() * i - b * b.transpose());
    let bb = 2.0 * (a.norm_squared() * i - a * a.transpose());
    let ab = 2.0 * (a * b.transpose() - a.dot(b) * i) - 2.0 * n.cross_matrix();
    let mut h = SMatrix::<f64, 6, 6>::zeros();
    h.fixed_view_mut::<3, 3>(0, 0).copy_from(&aa);
    h.fixed_view_mut::<3, 3>(3, 3).copy_from(&bb);
    h.fixed_view_mut::<3, 3>(0, 3).copy_from(&ab);
    h.fixed_view_mut::<3, 3>(3, 0).copy_from(&ab.transpose());
    (n.norm_squared(), g, h)
}

/// `h²/m` for `h = u·(a × b)`, `m = |a × b|²`, in `(u, a, b)`.
fn plane_squared(u: &Vec3, a: &Vec3, b: &Vec3) -> (f64, SVector<f64, 9>, SMatrix<f64, 9, 9>) {
    let n = a.cross(b);
    let h = u.dot(&n);
    let mut dh = SVector::<f64, 9>::zeros();
    dh.fixed_rows_mut::<3>(0).copy_from(&n);
    dh.fixed_rows_mut::<3>(3).copy_from(&b.cross(u));
    dh.fixed_rows_mut::<3>(6).copy_from(&u.cross(a));
    let mut ddh = SMatrix::<f64, 9, 9>::zeros();
    let (ua, ub, ab) = (-b.cross_matrix(), a.cross_matrix(), -u.cross_matrix());
    ddh.fixed_view_mut::<3, 3>(0, 3).copy_from(&ua);
    ddh.fixed_view_mut::<3, 3>(3, 0).copy_from(&ua.transpose());
    ddh.fixed_view_mut::<3, 3>(0, 6).copy_from(&ub);
    ddh.fixed_view_mut::<3, 3>(6, 0).copy_from(&ub.transpose());
    ddh.fixed_view_mut::<3, 3>(3, 6).copy_from(&ab);
    ddh.fixed_view_mut::<3, 3>(6, 3).copy_from(&ab.transpose());
    let (m, dm6, ddm6) = cross_squared(a, b);
    let mut dm = SVector::<f64, 9>::zeros();
    dm.fixed_rows_mut::<6>(3).copy_from(&dm6);
    let mut ddm = SMatrix::<f64, 9, 9>::zeros();
    ddm.fixed_view_mut::<6, 6>(3, 3).copy_from(&ddm6);
    quotient(
        h * h,
        2.0 * h * dh,
        2.0 * (dh * dh.transpose() + h * ddh),
        m,
        dm,
        ddm,
    )
}

/// `w/m` with its gradient and Hessian from those of `w` and `m`.
fn quotient<const N: usize>(
    w: f64,
    dw: SVector<f64, N>,
    ddw: SMatrix<f64, N, N>,
    m: f64,
    dm: SVector<f64, N>,
    ddm: SMatrix<f64, N, N>,
) -> (f64, SVector<f64, N>, SMatrix<f64, N, N>) {
    let s = w / m;
    let g = (dw - s * dm) / m;
    // ∇²(w/m) = (∇²w − ∇s ∇mᵀ − ∇m ∇sᵀ − s ∇²m) / m.
    let h = (ddw - g * dm.transpose() - dm * g.transpose() - s * ddm) / m;
    (s, g, h)
}

/// A squared distance with its derivatives in the region's difference vectors (zero-padded
/// to 9 coordinates: `d` alone, `(q, e)`, or `(u, a, b)`).
#[derive(Clone, Debug)]
pub struct Reduced {
    /// The squared distance.
    pub value: f64,
    /// Its gradient in the differences.
    pub grad: SVector<f64, 9>,
    /// Its Hessian in the differences.
    pub hess: SMatrix<f64, 9, 9>,
    diffs: [Difference; 3],
    used: usize,
}

impl Reduced {
    /// A gradient and Hessian in the differences, as the pair's 12 coordinates see them:
    /// `Aᵀ g`, `Aᵀ H A`.
    pub fn map_back(&self, g: &SVector<f64, 9>, h: &SMatrix<f64, 9, 9>) -> (Vec12, Mat12) {
        map_back(&self.diffs[..self.used], g, h)
    }
}

/// The squared distance of region `ty` at `x` in its differences.
pub fn reduced(ty: DistanceType, x: &[Vec3; 4]) -> Reduced {
    const NONE: Difference = [(0, 0.0), (0, 0.0)];
    let pad = |value: f64, g: &[f64], h: &dyn Fn(usize, usize) -> f64, n: usize| {
        let mut grad = SVector::<f64, 9>::zeros();
        let mut hess = SMatrix::<f64, 9, 9>::zeros();
        for i in 0..n {
            grad[i] = g[i];
            for j in 0..n {
                hess[(i, j)] = h(i, j);
            }
        }
        (value, grad, hess)
    };
    match ty {
        DistanceType::PointPoint(i, j) => {
            let dd = [(i as usize, 1.0), (j as usize, -1.0)];
            let d = diff(x, &dd);
            let g = 2.0 * d;
            let (value, grad, hess) = pad(
                d.norm_squared(),
                g.as_slice(),
                &|r, c| if r == c { 2.0 } else { 0.0 },
                3,
            );
            Reduced {
                value,
                grad,
                hess,
                diffs: [dd, NONE, NONE],
                used: 1,
            }
        }
        DistanceType::PointEdge(i, j, k) => {
            let dq = [(i as usize, 1.0), (j as usize, -1.0)];
            let de = [(k as usize, 1.0), (j as usize, -1.0)];
            let (q, e) = (diff(x, &dq), diff(x, &de));
            let (w, dw, ddw) = cross_squared(&q, &e);
            let m = e.norm_squared();
            let mut dm = SVector::<f64, 6>::zeros();
            dm.fixed_rows_mut::<3>(3).copy_from(&(2.0 * e));
            let mut ddm = SMatrix::<f64, 6, 6>::zeros();
            ddm.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(2.0 * Matrix3::identity()));
            let (s, g, h) = quotient(w, dw, ddw, m, dm, ddm);
            let (value, grad, hess) = pad(s, g.as_slice(), &|r, c| h[(r, c)], 6);
            Reduced {
                value,
                grad,
                hess,
                diffs: [dq, de, NONE],
                used: 2,
            }
        }
        DistanceType::PointPlane => plane(
            x,
            [
                [(0, 1.0), (1, -1.0)],
                [(2, 1.0), (1, -1.0)],
                [(3, 1.0), (1, -1.0)],
            ],
        ),
        DistanceType::LineLine => plane(
            x,
            [
                [(0, 1.0), (2, -1.0)],
                [(1, 1.0), (0, -1.0)],
                [(3, 1.0), (2, -1.0)],
            ],
        ),
    }
}

fn plane(x: &[Vec3; 4], diffs: [Difference; 3]) -> Reduced {
    let (u, a, b) = (diff(x, &diffs[0]), diff(x, &diffs[1]), diff(x, &diffs[2]));
    let (value, grad, hess) = plane_squared(&u, &a, &b);
    Reduced {
        value,
        grad,
        hess,
        diffs,
        used: 3,
    }
}

/// Value, gradient and Hessian of the squared distance of region `ty` at `x`.
pub fn squared_distance_derivatives(ty: DistanceType, x: &[Vec3; 4]) -> (f64, Vec12, Mat12) {
    let r = reduced(ty, x);
    let (g, h) = r.map_back(&r.grad, &r.hess);
    (r.value, g, h)
}

/// `|a × b|²` of the pair's two edges (vertices 0–1 and 2–3), with gradient and Hessian.
pub fn edge_cross_squared_derivatives(x: &[Vec3; 4]) -> (f64, Vec12, Mat12) {
    let dd: [Difference; 2] = [[(1, 1.0), (0, -1.0)], [(3, 1.0), (2, -1.0)]];
    let (a, b) = (diff(x, &dd[0]), diff(x, &dd[1]));
    let (w, g, h) = cross_squared(&a, &b);
    let (gx, hx) = map_back(&dd, &g, &h);
    (w, gx, hx)
}
