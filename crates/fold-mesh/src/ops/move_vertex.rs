//! Move a vertex inside its star: how a fold line snaps a nearby vertex onto itself instead of
//! passing it at a sliver's distance.

use super::split_edge::well_shaped;
use crate::geom::{angle_at, orient};
use crate::{Mesh, MeshError, NewVertex, Transfer, VertexId, P2};

/// Decides whether a vertex may move in material space. A simulation refuses vertices whose
/// neighbourhood is not at rest in its current shape, because moving one changes rest lengths.
pub trait MoveFilter {
    /// May `v` move to `to`?
    fn allow_move(&mut self, mesh: &Mesh, v: VertexId, to: P2) -> bool;
}

impl<F: FnMut(&Mesh, VertexId, P2) -> bool> MoveFilter for F {
    fn allow_move(&mut self, mesh: &Mesh, v: VertexId, to: P2) -> bool {
        self(mesh, v, to)
    }
}

impl Mesh {
    /// Moves interior vertex `v` to `to` (material coordinates). Connectivity is unchanged.
    ///
    /// The record lists `v` in `new_vertices`, weighted by the barycentric coordinates of
    /// `to` in the old face that contains it (so attributes follow the old piecewise-linear
    /// map), and in `moved_vertices`.
    ///
    /// # Errors
    /// [`MeshError::Precondition`] when `v` does not exist, is on the outline, `to` is not
    /// finite or lies outside the faces around `v`, or a face around `v` would become
    /// degenerate or turn over.
    pub fn move_vertex(&mut self, v: VertexId, to: P2) -> Result<Transfer, MeshError> {
        let from = self.check_move(v, to)?;
        self.set_uv(v, to);
        Ok(Transfer {
            new_vertices: vec![NewVertex {
                vertex: v,
                from: from.into_iter().filter(|&(_, w)| w != 0.0).collect(),
            }],
            moved_vertices: vec![v],
            ..Transfer::default()
        })
    }

    /// The checks of [`Mesh::move_vertex`], without moving: the weights of `to` in the face
    /// around `v` that holds it.
    pub(crate) fn check_move(
        &self,
        v: VertexId,
        to: P2,
    ) -> Result<[(VertexId, f64); 3], MeshError> {
        let fail = |why: String| MeshError::Precondition {
            op: "move vertex",
            why,
        };
        if v.idx() >= self.n_vertices() {
            return Err(fail(format!("vertex {v} does not exist")));
        }
        if self.is_boundary_vertex(v) {
            return Err(fail(format!("vertex {v} is on the outline")));
        }
        if !(to[0].is_finite() && to[1].is_finite()) {
            return Err(fail(format!("target {to:?} is not finite")));
        }
        let mut host = None;
        for h in self.outgoing(v) {
            let (a, b) = (self.head(h), self.origin(self.next(self.next(h))));
            let (pa, pb) = (self.uv(a), self.uv(b));
            if !well_shaped(to, pa, pb) {
                return Err(fail(format!(
                    "moving vertex {v} to ({:.6}, {:.6}) would flatten or turn a face",
                    to[0], to[1]
                )));
            }
            if host.is_none() {
                let pv = self.uv(v);
                let area = orient(pv, pa, pb);
                let w = [
                    orient(to, pa, pb) / area,
                    orient(pv, to, pb) / area,
                    orient(pv, pa, to) / area,
                ];
                if w.iter().all(|&x| x >= -1e-12) {
                    host = Some([(v, w[0]), (a, w[1]), (b, w[2])]);
                }
            }
        }
        host.ok_or_else(|| {
            fail(format!(
                "({:.6}, {:.6}) is outside the faces around vertex {v}",
                to[0], to[1]
            ))
        })
    }

    /// The smallest interior angle of the faces around `v` if it stood at `at`.
    pub(crate) fn star_min_angle(&self, v: VertexId, at: P2) -> f64 {
        let mut m = std::f64::consts::PI;
        for h in self.outgoing(v) {
            if self.face_of(h).is_none() {
                continue;
            }
            let (pa, pb) = (
                self.uv(self.head(h)),
                self.uv(self.origin(self.next(self.next(h)))),
            );
            m = m
                .min(angle_at(pb, at, pa))
                .min(angle_at(at, pa, pb))
                .min(angle_at(pa, pb, at));
        }
        m
    }
}

impl MoveFilter for super::delaunay::AllowAll {
    fn allow_move(&mut self, _: &Mesh, _: VertexId, _: P2) -> bool {
        true
    }
}
