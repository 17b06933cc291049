//! Picking: what lies under a window pixel. A ray through the pixel is cast against the
//! current triangles (parry's BVH ray cast); the face it hits first is refined to a vertex
//! or an edge of that face when one is drawn within a few pixels of the cursor, and the
//! hit's material point (flat-sheet coordinates) is interpolated from the face's corners.

use parry3d_f64::math::Vector;
use parry3d_f64::query::{Ray as PRay, RayCast};
use parry3d_f64::shape::TriMesh;

use crate::render::Projector;

/// How close (pixels) the cursor must be to a drawn vertex to pick it.
pub const VERTEX_PIXELS: f64 = 10.0;
/// How close (pixels) the cursor must be to a drawn edge to pick it.
pub const EDGE_PIXELS: f64 = 6.0;

/// What a pick found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hit {
    /// A vertex (index).
    Vertex(u32),
    /// A point on the edge from vertex `a` to vertex `b`, at `t` ∈ (0, 1) from `a`.
    Edge {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
        /// Where along it, from `a`.
        t: f64,
    },
    /// The inside of a face (index).
    Face(usize),
}

/// A pick: what was hit, where in space and where on the flat sheet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pick {
    /// The vertex, edge or face.
    pub hit: Hit,
    /// The face the ray hit.
    pub face: usize,
    /// The picked point in model space (on the vertex or edge when one was picked).
    pub point: [f64; 3],
    /// The picked point on the flat sheet.
    pub material: [f64; 2],
}

/// A mesh to pick on: current positions, triangles, and each vertex's material point.
pub struct Picker {
    shape: TriMesh,
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    uv: Vec<[f64; 2]>,
}

fn vector(p: [f64; 3]) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

fn lerp<const N: usize>(a: [f64; N], b: [f64; N], t: f64) -> [f64; N] {
    std::array::from_fn(|k| a[k] + t * (b[k] - a[k]))
}

impl Picker {
    /// A picker on these arrays (`uv` one per position). `None` when they make no pickable
    /// mesh (no triangles, an index out of range).
    pub fn new(
        positions: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        uv: Vec<[f64; 2]>,
    ) -> Option<Picker> {
        let n = positions.len();
        if triangles.is_empty()
            || uv.len() != n
            || triangles.iter().flatten().any(|&v| v as usize >= n)
        {
            return None;
        }
        let shape = TriMesh::new(
            positions.iter().map(|&p| vector(p)).collect(),
            triangles.clone(),
        )
        .ok()?;
        Some(Picker {
            shape,
            positions,
            triangles,
            uv,
        })
    }

    /// What is under image point `(x, y)` of `projector`'s view.
    pub fn pick(&self, projector: &Projector, x: f64, y: f64) -> Option<Pick> {
        let ray = projector.ray(x, y);
        let r = PRay::new(vector(ray.origin), vector(ray.dir));
        let hit = self
            .shape
            .cast_local_ray_and_get_normal(&r, f64::MAX, false)?;
        let face = hit.subshape as usize;
        let tri = *self.triangles.get(face)?;
        let point: [f64; 3] =
            std::array::from_fn(|k| ray.origin[k] + hit.time_of_impact * ray.dir[k]);
        let corners = tri.map(|v| self.positions[v as usize]);
        let w = barycentric(point, corners);
        let material = [0, 1].map(|k| (0..3).map(|i| w[i] * self.uv[tri[i] as usize][k]).sum());
        let cursor = [x, y];
        if let Some(v) = self.vertex_near(projector, cursor, point, corners) {
            return Some(Pick {
                hit: Hit::Vertex(v),
                face,
                point: self.positions[v as usize],
                material: self.uv[v as usize],
            });
        }
        let drawn = tri.map(|v| projector.to_pixel(self.positions[v as usize]).map(|p| p.0));
        let near_edge = (0..3)
            .filter_map(|i| {
                let j = (i + 1) % 3;
                let (pa, pb) = (drawn[i]?, drawn[j]?);
                let (d, t) = fold_mesh::point_segment(cursor, pa, pb);
                (d <= EDGE_PIXELS && t > 0.0 && t < 1.0).then_some((i, j, t, d))
            })
            .min_by(|a, b| a.3.total_cmp(&b.3));
        if let Some((i, j, t, _)) = near_edge {
            let (a, b) = (tri[i], tri[j]);
            return Some(Pick {
                hit: Hit::Edge { a, b, t },
                face,
                point: lerp(self.positions[a as usize], self.positions[b as usize], t),
                material: lerp(self.uv[a as usize], self.uv[b as usize], t),
            });
        }
        Some(Pick {
            hit: Hit::Face(face),
            face,
            point,
            material,
        })
    }
}

impl Picker {
    /// The vertex drawn nearest `cursor` within [`VERTEX_PIXELS`] that is not hidden: no
    /// farther from the eye than the hit `point` by more than the hit face's size (so a
    /// vertex of the layer hit, or of the one beside it, and never one far behind).
    fn vertex_near(
        &self,
        projector: &Projector,
        cursor: [f64; 2],
        point: [f64; 3],
        corners: [[f64; 3]; 3],
    ) -> Option<u32> {
        let size = (0..3)
            .map(|i| dist(corners[i], corners[(i + 1) % 3]))
            .fold(0.0, f64::max);
        let (_, hit_depth) = projector.to_pixel(point)?;
        self.positions
            .iter()
            .enumerate()
            .filter_map(|(v, &p)| {
                let (q, depth) = projector.to_pixel(p)?;
                let d = (q[0] - cursor[0]).hypot(q[1] - cursor[1]);
                (d <= VERTEX_PIXELS && depth <= hit_depth + size).then_some((v as u32, d))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(v, _)| v)
    }
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Barycentric weights of `p` (on the triangle's plane) for corners `c`.
fn barycentric(p: [f64; 3], c: [[f64; 3]; 3]) -> [f64; 3] {
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (e0, e1, d) = (sub(c[1], c[0]), sub(c[2], c[0]), sub(p, c[0]));
    let (a, b, cc) = (dot(e0, e0), dot(e0, e1), dot(e1, e1));
    let (p0, p1) = (dot(d, e0), dot(d, e1));
    let det = a * cc - b * b;
    if det.abs() <= f64::MIN_POSITIVE {
        return [1.0, 0.0, 0.0];
    }
    let v = (cc * p0 - b * p1) / det;
    let w = (a * p1 - b * p0) / det;
    [1.0 - v - w, v, w]
}
