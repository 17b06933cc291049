//! Distances between the primitives of two layers: point–triangle and edge–edge.
//!
//! The distance between two primitives is the minimum over their closest features, so it is
//! a different smooth function in each region of configuration space. [`point_triangle_type`]
//! and [`edge_edge_type`] classify a configuration (in plain `f64`, Ericson's region tests,
//! "Real-Time Collision Detection" §5.1.5 and §5.1.9), and [`squared_distance`] evaluates the
//! squared distance of that region's feature pair in any [`DualNum`] scalar: `f64` for
//! values, second-order dual numbers for exact gradients and Hessians
//! ([`squared_distance_derivatives`]). Squared distances avoid a square root at touching
//! features; the barrier takes the root once, where the distance is at least the paper's
//! thickness.
//!
//! Vertex order of a pair: point–triangle `[p, t0, t1, t2]`, edge–edge `[a0, a1, b0, b1]`.

use num_dual::{hessian, Dual2SVec64, DualNum};

use crate::dual::V3;
use crate::energy::{Mat12, Vec12};
use crate::Vec3;

/// Which features of a pair are closest: the region of its distance function.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum DistanceType {
    /// Vertex `i` of the pair against vertex `j` (indices into the pair's four vertices).
    PointPoint(u8, u8),
    /// Vertex `i` against the line through vertices `j`, `k`.
    PointEdge(u8, u8, u8),
    /// Vertex 0 against the plane of vertices 1, 2, 3 (point–triangle interior).
    PointPlane,
    /// The line through vertices 0, 1 against the line through 2, 3 (edge–edge interiors).
    LineLine,
}

/// Below this `|a × b|² / (|a|² |b|²)` (sin² of the angle between two edges) they are
/// treated as parallel: their closest points are taken at an end of one of them, where the
/// line–line formula would lose all precision. On edges that are skew by so little this
/// overestimates the distance by at most `L sin θ`, 10⁻⁷ of the edge length.
const PARALLEL_SIN2: f64 = 1e-14;

/// The closest features of point `p` and triangle `(t0, t1, t2)`.
pub fn point_triangle_type(p: &Vec3, t0: &Vec3, t1: &Vec3, t2: &Vec3) -> DistanceType {
    use DistanceType::*;
    let ab = t1 - t0;
    let ac = t2 - t0;
    let n = ab.cross(&ac);
    if n.norm_squared() <= 1e-24 * ab.norm_squared() * ac.norm_squared() {
        // A collapsed triangle has no interior: the nearest of its edges.
        return nearest_edge_of_triangle(p, [t0, t1, t2]);
    }
    let ap = p - t0;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return PointPoint(0, 1);
    }
    let bp = p - t1;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return PointPoint(0, 2);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return PointEdge(0, 1, 2);
    }
    let cp = p - t2;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return PointPoint(0, 3);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return PointEdge(0, 1, 3);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return PointEdge(0, 2, 3);
    }
    PointPlane
}

fn nearest_edge_of_triangle(p: &Vec3, t: [&Vec3; 3]) -> DistanceType {
    let edges = [(1u8, 2u8), (2, 3), (3, 1)];
    let mut best = (f64::INFINITY, DistanceType::PointPoint(0, 1));
    for (j, k) in edges {
        let ty = point_segment_type(p, t[j as usize - 1], t[k as usize - 1], j, k);
        let d = squared_distance(ty, &[*p, *t[0], *t[1], *t[2]]);
        if d < best.0 {
            best = (d, ty);
        }
    }
    best.1
}

/// Point `p` (pair vertex 0) against segment `(a, b)` (pair vertices `j`, `k`).
fn point_segment_type(p: &Vec3, a: &Vec3, b: &Vec3, j: u8, k: u8) -> DistanceType {
    let e = b - a;
    let s = (p - a).dot(&e);
    let l2 = e.norm_squared();
    if s <= 0.0 || l2 == 0.0 {
        DistanceType::PointPoint(0, j)
    } else if s >= l2 {
        DistanceType::PointPoint(0, k)
    } else {
        DistanceType::PointEdge(0, j, k)
    }
}

/// The closest features of segments `(a0, a1)` and `(b0, b1)`.
pub fn edge_edge_type(a0: &Vec3, a1: &Vec3, b0: &Vec3, b1: &Vec3) -> DistanceType {
    use DistanceType::*;
    let d1 = a1 - a0;
    let d2 = b1 - b0;
    let r = a0 - b0;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let c = d1.dot(&r);
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    // Parameters s on edge a, t on edge b, with where each was clamped.
    let mut s = if denom > PARALLEL_SIN2 * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = (b * s + f) / e;
    if t <= 0.0 {
        t = 0.0;
        s = (-c / a).clamp(0.0, 1.0);
    } else if t >= 1.0 {
        t = 1.0;
        s = ((b - c) / a).clamp(0.0, 1.0);
    }
    let end = |u: f64, lo: u8, hi: u8| -> Option<u8> {
        if u <= 0.0 {
            Some(lo)
        } else if u >= 1.0 {
            Some(hi)
        } else {
            None
        }
    };
    match (end(s, 0, 1), end(t, 2, 3)) {
        (Some(i), Some(j)) => PointPoint(i, j),
        (None, Some(j)) => PointEdge(j, 0, 1),
        (Some(i), None) => PointEdge(i, 2, 3),
        (None, None) => LineLine,
    }
}

/// The squared distance of region `ty` between the pair's four points, in any scalar.
fn squared_distance_of<S: DualNum<Primitive = f64> + Copy>(ty: DistanceType, p: &[V3<S>; 4]) -> S {
    match ty {
        DistanceType::PointPoint(i, j) => p[i as usize].sub(p[j as usize]).norm2(),
        DistanceType::PointEdge(i, j, k) => {
            let (q, a, b) = (p[i as usize], p[j as usize], p[k as usize]);
            let e = b.sub(a);
            q.sub(a).cross(e).norm2() / e.norm2()
        }
        DistanceType::PointPlane => {
            let n = p[2].sub(p[1]).cross(p[3].sub(p[1]));
            let h = p[0].sub(p[1]).dot(n);
            h * h / n.norm2()
        }
        DistanceType::LineLine => {
            let n = p[1].sub(p[0]).cross(p[3].sub(p[2]));
            let h = p[0].sub(p[2]).dot(n);
            h * h / n.norm2()
        }
    }
}

/// The squared distance of region `ty` between the pair's points `x` (vertex order as in the
/// module docs).
pub fn squared_distance(ty: DistanceType, x: &[Vec3; 4]) -> f64 {
    let p = x.map(|v| V3 {
        x: v.x,
        y: v.y,
        z: v.z,
    });
    squared_distance_of(ty, &p)
}

/// Value, gradient and Hessian (12 × 12, vertex-major) of [`squared_distance`].
pub fn squared_distance_derivatives(ty: DistanceType, x: &[Vec3; 4]) -> (f64, Vec12, Mat12) {
    derivatives(x, |p| squared_distance_of(ty, p))
}

/// `|a × b|²` of the pair's two edges (vertices 0–1 and 2–3): what the edge–edge mollifier
/// reads, with its gradient and Hessian.
pub fn edge_cross_squared_derivatives(x: &[Vec3; 4]) -> (f64, Vec12, Mat12) {
    derivatives(x, |p| p[1].sub(p[0]).cross(p[3].sub(p[2])).norm2())
}

/// A function of the pair's four points with its gradient and Hessian, by second-order dual
/// numbers over the 12 coordinates.
fn derivatives(
    x: &[Vec3; 4],
    f: impl Fn(&[V3<Dual2SVec64<12>>; 4]) -> Dual2SVec64<12>,
) -> (f64, Vec12, Mat12) {
    let flat = Vec12::from_fn(|i, _| x[i / 3][i % 3]);
    hessian(
        |v: nalgebra::SVector<Dual2SVec64<12>, 12>| {
            let p = [0, 1, 2, 3].map(|k| V3 {
                x: v[3 * k],
                y: v[3 * k + 1],
                z: v[3 * k + 2],
            });
            f(&p)
        },
        &flat,
    )
}

/// The squared distance between point `p` and triangle `t` (the minimum over its regions).
pub fn point_triangle_squared_distance(p: &Vec3, t: [&Vec3; 3]) -> f64 {
    let ty = point_triangle_type(p, t[0], t[1], t[2]);
    squared_distance(ty, &[*p, *t[0], *t[1], *t[2]])
}

/// The squared distance between segments `a` and `b` (the minimum over their regions).
pub fn edge_edge_squared_distance(a: [&Vec3; 2], b: [&Vec3; 2]) -> f64 {
    let ty = edge_edge_type(a[0], a[1], b[0], b[1]);
    squared_distance(ty, &[*a[0], *a[1], *b[0], *b[1]])
}
