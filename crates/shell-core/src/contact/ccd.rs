//! Continuous collision detection: how far along a straight motion a pair can go before its
//! gap closes.
//!
//! Additive CCD (Li, Kaufman, Jiang, "Codimensional Incremental Potential Contact", 2021,
//! Algorithm 1): the distance between two primitives moving linearly shrinks no faster than
//! `l_p`, the sum of the largest speeds of each primitive's vertices relative to the pair's
//! mean motion. Advancing by `τ = (1 − s) g / l_p` from a gap `g` therefore leaves a gap of at
//! least `s g`, whatever happens within `τ`; repeating from the new (measured) gap converges
//! on the time of impact from below. Every value it returns is a time at which the gap is
//! still at least `s` times the starting gap: safe by construction, with no root finding
//! that rounding could push past a crossing.

use super::distance::{edge_edge_type, point_triangle_type, squared_distance};
use crate::Vec3;

/// Which primitives a pair holds (vertex order of [`super::distance`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum PairShape {
    /// Point 0 against triangle 1, 2, 3.
    PointTriangle,
    /// Edge 0–1 against edge 2–3.
    EdgeEdge,
}

impl PairShape {
    /// The distance between the pair's primitives at `x` (the minimum over regions).
    pub fn distance(self, x: &[Vec3; 4]) -> f64 {
        let ty = match self {
            PairShape::PointTriangle => point_triangle_type(&x[0], &x[1], &x[2], &x[3]),
            PairShape::EdgeEdge => edge_edge_type(&x[0], &x[1], &x[2], &x[3]),
        };
        squared_distance(ty, x).sqrt()
    }

    /// The most a straight motion `dx` of the pair's vertices can shorten its distance:
    /// `l_p`, the largest speed of each primitive's vertices relative to the pair's mean
    /// motion, summed.
    pub fn max_approach(self, dx: &[Vec3; 4]) -> f64 {
        let mean = (dx[0] + dx[1] + dx[2] + dx[3]) / 4.0;
        let p = dx.map(|d| d - mean);
        let k = self.split();
        let fastest = |r: &[Vec3]| r.iter().map(|v| v.norm()).fold(0.0, f64::max);
        fastest(&p[..k]) + fastest(&p[k..])
    }

    /// How many of the four vertices belong to the first primitive.
    fn split(self) -> usize {
        match self {
            PairShape::PointTriangle => 1,
            PairShape::EdgeEdge => 2,
        }
    }
}

/// The share of the gap every advance keeps (C-IPC's `s`).
const KEEP: f64 = 0.1;
/// Advances before giving up with the time reached (still safe, only conservative).
const MAX_ADVANCES: usize = 1000;

/// The largest fraction `τ ∈ [0, t_max]` of the motion `x + τ dx` for which the pair keeps a
/// gap (distance minus `thickness`) of at least a tenth of its starting gap. Returns 0 when
/// the pair starts at or below zero gap.
pub fn time_of_impact(
    shape: PairShape,
    x: &[Vec3; 4],
    dx: &[Vec3; 4],
    thickness: f64,
    t_max: f64,
) -> f64 {
    let l_p = shape.max_approach(dx);
    if l_p == 0.0 {
        return t_max;
    }
    let gap0 = shape.distance(x) - thickness;
    if gap0 <= 0.0 {
        return 0.0;
    }
    let target = KEEP * gap0;
    let mut t = 0.0;
    let mut step = (1.0 - KEEP) * gap0 / l_p;
    for _ in 0..MAX_ADVANCES {
        let at = t + step;
        let xs = [0, 1, 2, 3].map(|i| x[i] + at * dx[i]);
        let gap = shape.distance(&xs) - thickness;
        // The bound guarantees the first advance keeps `target`; rounding may not, and a
        // gap at or below zero is never stepped onto.
        if gap <= 0.0 || (t > 0.0 && gap < target) {
            return t.min(t_max);
        }
        t = at;
        if t > t_max {
            return t_max;
        }
        step = 0.9 * gap / l_p;
    }
    t.min(t_max)
}
