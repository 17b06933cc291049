//! Point location in material space: a visibility walk from a hint face, so that locating the
//! end of a fold costs the faces between it and the start, not the whole mesh.

use crate::geom::{dist, orient, point_segment, P2};
use crate::{EdgeId, FaceId, Mesh, MeshError, VertexId};

/// Where a point lies in the mesh, after snapping within a tolerance.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Location {
    /// On (within tolerance of) an existing vertex.
    Vertex(VertexId),
    /// On an edge, at parameter `t` along [`Mesh::edge_vertices`].
    Edge(EdgeId, f64),
    /// Strictly inside a face, with barycentric weights of [`Mesh::face_vertices`].
    Face(FaceId, [f64; 3]),
}

impl Mesh {
    /// Locates `p`, snapping to a vertex or an edge closer than `snap_rel` times the local edge
    /// length.
    ///
    /// # Errors
    /// [`MeshError::NotFinite`] for NaN or infinite coordinates, [`MeshError::OutsideSheet`]
    /// when `p` is not on the sheet.
    pub fn locate(&self, p: P2, snap_rel: f64) -> Result<Location, MeshError> {
        crate::check_finite(|| "point".into(), p)?;
        let f = self.find_face(p)?;
        Ok(self.classify(f, p, snap_rel))
    }

    /// The face containing `p` (or the nearest on whose closure it lies within rounding).
    pub(crate) fn find_face(&self, p: P2) -> Result<FaceId, MeshError> {
        let mut f = if self.locate_hint.idx() < self.n_faces() {
            self.locate_hint
        } else {
            FaceId(0)
        };
        let limit = 4 * self.n_faces() + 16;
        'walk: for step in 0..limit {
            let hs = self.face_halfedges(f);
            for k in 0..3 {
                // Rotate the first edge tried so the walk cannot cycle on a non-Delaunay mesh.
                let h = hs[(k + step) % 3];
                let (a, b) = (self.uv(self.origin(h)), self.uv(self.head(h)));
                let scale = dist(a, b);
                if orient(a, b, p) < -1e-12 * scale * scale {
                    match self.face_of(h.twin()) {
                        Some(g) => {
                            f = g;
                            continue 'walk;
                        }
                        // Blocked by the outline: only a non-convex sheet (or a point outside)
                        // gets here, and a full scan decides.
                        None => break 'walk,
                    }
                }
            }
            return Ok(f);
        }
        self.scan_face(p)
    }

    /// Linear scan: the face whose smallest barycentric weight at `p` is largest.
    fn scan_face(&self, p: P2) -> Result<FaceId, MeshError> {
        let mut best = (f64::NEG_INFINITY, FaceId(0));
        for f in self.faces() {
            let w = self.barycentric(f, p);
            let m = w[0].min(w[1]).min(w[2]);
            if m > best.0 {
                best = (m, f);
            }
        }
        if best.0 < -1e-9 {
            return Err(MeshError::OutsideSheet { x: p[0], y: p[1] });
        }
        Ok(best.1)
    }

    /// Barycentric weights of `p` in face `f` (they may be negative outside it).
    pub fn barycentric(&self, f: FaceId, p: P2) -> [f64; 3] {
        let [a, b, c] = self.face_vertices(f).map(|v| self.uv(v));
        let area = orient(a, b, c);
        [
            orient(b, c, p) / area,
            orient(c, a, p) / area,
            orient(a, b, p) / area,
        ]
    }

    /// Classifies a point of face `f` as near a vertex, near an edge, or inside.
    pub(crate) fn classify(&self, f: FaceId, p: P2, snap_rel: f64) -> Location {
        let tol = snap_rel * self.face_scale(f);
        let vs = self.face_vertices(f);
        let (dv, iv) = vs
            .iter()
            .enumerate()
            .map(|(i, &v)| (dist(self.uv(v), p), i))
            .fold((f64::INFINITY, 0), |m, x| if x.0 < m.0 { x } else { m });
        if dv <= tol {
            return Location::Vertex(vs[iv]);
        }
        let mut best_edge: Option<(f64, EdgeId, f64)> = None;
        for h in self.face_halfedges(f) {
            let e = h.edge();
            let [a, b] = self.edge_vertices(e);
            let (d, t) = point_segment(p, self.uv(a), self.uv(b));
            if d <= tol && t > 0.0 && t < 1.0 && best_edge.is_none_or(|(bd, _, _)| d < bd) {
                best_edge = Some((d, e, t));
            }
        }
        if let Some((_, e, t)) = best_edge {
            return Location::Edge(e, t);
        }
        let w = self.barycentric(f, p);
        Location::Face(f, w)
    }
}
