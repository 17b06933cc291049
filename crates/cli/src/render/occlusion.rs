//! Contact darkening: paper lying close over other paper is darkened, so the layers of a
//! flat-folded base read as layers instead of one sheet.
//!
//! For each triangle corner, a line through its vertex along the corner's normal is cast
//! both ways; the nearest triangle it meets within [`RANGE`] (a fraction of the model's
//! bounding radius, so it works at any scale) decides the brightness kept, `1 − DARKEN ·
//! (1 − d / range)²` at distance `d`: [`1 − DARKEN`](DARKEN) at contact, 1 from the range
//! on. Both sides of the paper get the same factor: from either side, where layers
//! overlap the stack looks darker.
//!
//! Only other layers count, not the sheet around the vertex: triangles sharing a vertex
//! with the vertex's one ring are left out, and so are those turned more than 60° from the
//! corner's normal (`|n·n'| ≤ 0.5`). A line along the normal of a flat or gently curved
//! sheet meets the sheet only at the vertex itself, so such a sheet is not darkened at all.
//!
//! Triangles are found with a bounding-volume hierarchy (parry's [`Bvh`]): one thin box
//! query per vertex and normal, `O(n log n)` for `n` triangles. The result depends on the
//! input alone (the nearest hit, whatever order the tree yields candidates in), so frames
//! stay deterministic.

use std::collections::HashMap;

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};

use super::math::{cross, dot, normalize, scale, sub, V3};

/// Reach of the darkening as a fraction of the model's bounding radius: 1 %, about ten
/// paper thicknesses for a 15 cm sheet of 0.1 mm paper folded to half its size, so layers
/// in contact are darkened fully and layers drifting apart fade out quickly.
pub(crate) const RANGE: f64 = 0.01;

/// Share of the brightness taken at contact: 0.35 leaves 0.65.
pub(crate) const DARKEN: f64 = 0.35;

/// Other triangles count when `|n·n'|` exceeds this: roughly parallel layers.
const MIN_FACING: f64 = 0.5;

/// The sheet's triangles, their unit normals and which triangles meet at each vertex.
struct Sheet<'a> {
    positions: &'a [V3],
    triangles: &'a [[u32; 3]],
    unit: Vec<Option<V3>>,
    /// Triangles around vertex `v`: `around[start[v]..start[v + 1]]`.
    start: Vec<usize>,
    around: Vec<u32>,
    tree: Bvh,
}

fn aabb(lo: V3, hi: V3) -> Aabb {
    Aabb::new(
        Vector::new(lo[0], lo[1], lo[2]),
        Vector::new(hi[0], hi[1], hi[2]),
    )
}

fn bounds(points: impl Iterator<Item = V3>) -> (V3, V3) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (lo, hi)
}

impl<'a> Sheet<'a> {
    fn new(positions: &'a [V3], triangles: &'a [[u32; 3]]) -> Sheet<'a> {
        let corners = |t: &[u32; 3]| t.map(|i| positions[i as usize]);
        let unit = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = corners(t);
                normalize(cross(sub(b, a), sub(c, a)))
            })
            .collect();
        let mut start = vec![0; positions.len() + 1];
        for &v in triangles.iter().flatten() {
            start[v as usize + 1] += 1;
        }
        for v in 0..positions.len() {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut around = vec![0; start[positions.len()]];
        for (f, t) in triangles.iter().enumerate() {
            for &v in t {
                around[fill[v as usize]] = f as u32;
                fill[v as usize] += 1;
            }
        }
        let boxes: Vec<Aabb> = triangles
            .iter()
            .map(|t| {
                let (lo, hi) = bounds(corners(t).into_iter());
                aabb(lo, hi)
            })
            .collect();
        Sheet {
            positions,
            triangles,
            unit,
            start,
            around,
            tree: Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes),
        }
    }

    fn faces_at(&self, v: u32) -> &[u32] {
        &self.around[self.start[v as usize]..self.start[v as usize + 1]]
    }

    /// Vertex `v` and its neighbours.
    fn ring(&self, v: u32) -> Vec<u32> {
        let mut ring: Vec<u32> = self
            .faces_at(v)
            .iter()
            .flat_map(|&f| self.triangles[f as usize])
            .collect();
        ring.sort_unstable();
        ring.dedup();
        ring
    }

    /// Distance from vertex `v` along `±n` to the nearest other layer, if within `reach`.
    fn gap(&self, v: u32, n: V3, reach: f64) -> Option<f64> {
        let p = self.positions[v as usize];
        let ring = self.ring(v);
        let (lo, hi) = bounds([sub(p, scale(n, reach)), sub(p, scale(n, -reach))].into_iter());
        let query = aabb(lo, hi);
        self.tree
            .intersect_aabb(&query)
            .filter(|&f| {
                let t = &self.triangles[f as usize];
                let facing = self.unit[f as usize].is_some_and(|m| dot(m, n).abs() > MIN_FACING);
                facing && !t.iter().any(|w| ring.binary_search(w).is_ok())
            })
            .filter_map(|f| self.line_hit(p, n, f as usize))
            .filter(|&d| d < reach)
            .min_by(f64::total_cmp)
    }

    /// Unsigned distance from `p` along the line `p + t n` to where it crosses triangle
    /// `f` (Möller–Trumbore), if it does.
    fn line_hit(&self, p: V3, n: V3, f: usize) -> Option<f64> {
        let [a, b, c] = self.triangles[f].map(|i| self.positions[i as usize]);
        let (e1, e2) = (sub(b, a), sub(c, a));
        let h = cross(n, e2);
        let det = dot(e1, h);
        // Roughly parallel layers only, so the determinant is far from zero.
        if det.abs() <= f64::MIN_POSITIVE {
            return None;
        }
        let s = sub(p, a);
        let u = dot(s, h) / det;
        let q = cross(s, e1);
        let w = dot(n, q) / det;
        (u >= 0.0 && w >= 0.0 && u + w <= 1.0).then(|| (dot(e2, q) / det).abs())
    }
}

/// Brightness kept at a gap `d` within `reach`.
fn brightness(d: f64, reach: f64) -> f32 {
    let near = (1.0 - d / reach).clamp(0.0, 1.0);
    (1.0 - DARKEN * near * near) as f32
}

/// One brightness factor per triangle corner (`3 * face + k`, with `normals` in that
/// order): 1 away from other layers, down to `1 − DARKEN` where one touches. `radius` is
/// the model's bounding radius. Indices must be in range (checked by the caller).
pub(crate) fn corner_occlusion(
    positions: &[V3],
    triangles: &[[u32; 3]],
    normals: &[[f32; 3]],
    radius: f64,
) -> Vec<f32> {
    let reach = RANGE * radius;
    let sheet = Sheet::new(positions, triangles);
    // Corners of one vertex sharing a normal (a smooth panel) are worked out once.
    let mut done: HashMap<(u32, [u32; 3]), f32> = HashMap::new();
    triangles
        .iter()
        .flatten()
        .zip(normals)
        .map(|(&v, n)| {
            *done.entry((v, n.map(f32::to_bits))).or_insert_with(|| {
                let n = normalize(n.map(f64::from));
                n.and_then(|n| sheet.gap(v, n, reach))
                    .map_or(1.0, |d| brightness(d, reach))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::normals::corner_normals;
    use super::*;

    /// An `n`×`n`-cell grid over `[x0, x1]×[-1, 1]` mapped through `f`, its vertices
    /// numbered from `first`.
    fn grid(n: u32, (x0, x1): (f64, f64), f: impl Fn(f64, f64) -> V3, first: u32) -> Sheet2 {
        let id = |i: u32, j: u32| first + j * (n + 1) + i;
        let at = |k: u32| f64::from(k) / f64::from(n);
        let positions = (0..=n)
            .flat_map(|j| (0..=n).map(move |i| (i, j)))
            .map(|(i, j)| f(x0 + (x1 - x0) * at(i), -1.0 + 2.0 * at(j)))
            .collect();
        let triangles = (0..n)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .flat_map(|(i, j)| {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                [[a, b, c], [a, c, d]]
            })
            .collect();
        Sheet2 {
            positions,
            triangles,
        }
    }

    struct Sheet2 {
        positions: Vec<V3>,
        triangles: Vec<[u32; 3]>,
    }

    /// The factor of each vertex (the darkest of its corners), and the bounding radius.
    fn per_vertex(s: &Sheet2) -> Vec<f32> {
        let normals = corner_normals(&s.positions, &s.triangles, &[]);
        let (lo, hi) = bounds(s.positions.iter().copied());
        let radius = 0.5 * crate::render::math::norm(sub(hi, lo));
        let k = corner_occlusion(&s.positions, &s.triangles, &normals, radius);
        let mut out = vec![f32::INFINITY; s.positions.len()];
        for (&v, &f) in s.triangles.iter().flatten().zip(&k) {
            out[v as usize] = out[v as usize].min(f);
        }
        out
    }

    #[test]
    fn flat_and_gently_curved_sheets_are_not_darkened() {
        let flat = grid(12, (-1.0, 1.0), |x, y| [x, y, 0.0], 0);
        assert!(per_vertex(&flat).iter().all(|&f| f == 1.0));
        // Curled into a half cylinder: the far side is beyond reach.
        let curl = grid(24, (-1.0, 1.0), |x, y| [x.sin(), y, 1.0 - x.cos()], 0);
        assert!(per_vertex(&curl).iter().all(|&f| f == 1.0));
    }

    #[test]
    fn parallel_sheets_close_together_darken_where_they_overlap() {
        let mut s = grid(10, (-1.0, 1.0), |x, y| [x, y, 0.0], 0);
        // Over the right half, a gap of a fifth of the reach (radius about 1.41).
        let top = grid(
            6,
            (0.0, 1.0),
            |x, y| [x, y, 0.003],
            s.positions.len() as u32,
        );
        s.positions.extend(&top.positions);
        s.triangles.extend(&top.triangles);
        let f = per_vertex(&s);
        let contact = 1.0 - DARKEN as f32;
        for (p, &f) in s.positions.iter().zip(&f) {
            if p[0] > 0.01 {
                assert!(f < 0.85 && f > contact, "{p:?}: {f}");
            } else if p[0] < -0.01 {
                assert_eq!(f, 1.0, "{p:?}");
            }
        }
    }

    #[test]
    fn brightness_falls_from_one_at_the_range_to_the_contact_value() {
        assert_eq!(brightness(1.0, 1.0), 1.0);
        assert!((brightness(0.0, 1.0) - (1.0 - DARKEN as f32)).abs() < 1e-6);
        assert!(brightness(0.5, 1.0) > brightness(0.2, 1.0));
    }
}
