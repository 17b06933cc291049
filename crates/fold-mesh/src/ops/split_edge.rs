//! Split an edge at a parameter: both adjacent faces split too (the paper's Figures 9–10).

use crate::geom::lerp;
use crate::mesh::NONE;
use crate::{EdgeId, EdgeKind, FaceId, HalfedgeId, Mesh, MeshError, NewVertex, Transfer, VertexId};

impl Mesh {
    /// Splits edge `e` = (a, b) at `a + t (b − a)` (a and b as in [`Mesh::edge_vertices`]),
    /// joining the new vertex to the opposite vertex of each adjacent face.
    ///
    /// Edge `e` keeps the piece (a, m); the returned record names the new piece (m, b), the
    /// connecting edges and faces. Each old face keeps its handle for the piece at `a`.
    ///
    /// # Errors
    /// [`MeshError::Precondition`] unless `0 < t < 1`, or when a resulting face would not be
    /// counter-clockwise.
    pub fn split_edge(&mut self, e: EdgeId, t: f64) -> Result<(VertexId, Transfer), MeshError> {
        if e.idx() >= self.n_edges() {
            return Err(MeshError::Precondition {
                op: "split edge",
                why: format!("edge {e} does not exist"),
            });
        }
        if !(t > 0.0 && t < 1.0) {
            return Err(MeshError::Precondition {
                op: "split edge",
                why: format!("parameter {t} is not inside (0, 1)"),
            });
        }
        let h = e.halfedge();
        let ht = h.twin();
        let [a, b] = self.edge_vertices(e);
        let m_uv = lerp(self.uv(a), self.uv(b), t);
        // Both new faces of each side must stay counter-clockwise.
        for side in [h, ht] {
            if self.face_of(side).is_some() {
                let c = self.origin(self.next(self.next(side)));
                let (p, q) = (self.uv(self.origin(side)), self.uv(self.head(side)));
                let cc = self.uv(c);
                if !well_shaped(p, m_uv, cc) || !well_shaped(m_uv, q, cc) {
                    return Err(MeshError::Precondition {
                        op: "split edge",
                        why: format!("splitting {e} at {t} would make a degenerate face"),
                    });
                }
            }
        }
        // The boundary predecessor of ht must be found before ht changes origin.
        let ht_prev = if self.face_of(ht).is_none() {
            Some(self.boundary_prev(ht))
        } else {
            None
        };
        let kind = self.edge_kind(e);
        let m = self.push_vertex(m_uv);
        let e2 = self.push_edge(kind, m, b);
        let (h2, ht2) = (e2.halfedge(), e2.halfedge().twin());
        let mut tr = Transfer {
            new_vertices: vec![NewVertex {
                vertex: m,
                from: vec![(a, 1.0 - t), (b, t)],
            }],
            split_edges: vec![(e, e2)],
            ..Transfer::default()
        };
        // ht now runs m -> a; ht2 runs b -> m.
        self.set_origin(ht, m);
        if self.v_he[b.idx()] == ht {
            self.set_vertex_he(b, ht2);
        }
        self.set_vertex_he(m, h2);

        // Side of h (a -> m, m -> b).
        if let Some(f) = self.face_of(h) {
            let n1 = self.next(h); // b -> c
            let n2 = self.next(n1); // c -> a
            let c = self.origin(n2);
            let d = self.push_edge(EdgeKind::Plain, m, c);
            let (dh, dt) = (d.halfedge(), d.halfedge().twin());
            let g = self.push_face(h2);
            self.link(&[h, dh, n2], f.0);
            self.link(&[h2, n1, dt], g.0);
            self.set_face_he(f, h);
            tr.new_edges.push(d);
            tr.new_faces.push(g);
        } else {
            let after = self.next(h);
            self.set_next(h, h2);
            self.set_next(h2, after);
            self.set_face(h2, NONE);
        }
        // Side of ht (b -> m, m -> a).
        if let Some(k) = self.face_of(ht) {
            let p1 = self.next(ht); // a -> x
            let p2 = self.next(p1); // x -> b
            let x = self.origin(p2);
            let d = self.push_edge(EdgeKind::Plain, m, x);
            let (eh, et) = (d.halfedge(), d.halfedge().twin());
            let l = self.push_face(ht2);
            self.link(&[ht, p1, et], k.0);
            self.link(&[ht2, eh, p2], l.0);
            self.set_face_he(k, ht);
            tr.new_edges.push(d);
            tr.new_faces.push(l);
        } else {
            let prev = ht_prev.expect("found above");
            self.set_next(prev, ht2);
            self.set_next(ht2, ht);
            self.set_face(ht2, NONE);
        }
        Ok((m, tr))
    }

    /// The boundary half-edge whose `next` is the boundary half-edge `h`.
    pub(crate) fn boundary_prev(&self, h: HalfedgeId) -> HalfedgeId {
        self.outgoing(self.origin(h))
            .map(|o| o.twin())
            .find(|&i| self.he_face[i.idx()] == NONE && self.next(i) == h)
            .expect("a boundary half-edge has a boundary predecessor")
    }

    pub(crate) fn push_vertex(&mut self, uv: [f64; 2]) -> VertexId {
        self.uv.push(uv);
        self.v_he.push(HalfedgeId(NONE));
        VertexId(self.uv.len() as u32 - 1)
    }

    /// A new edge a -> b, its half-edges not yet linked.
    pub(crate) fn push_edge(&mut self, kind: EdgeKind, a: VertexId, b: VertexId) -> EdgeId {
        let e = EdgeId(self.e_kind.len() as u32);
        self.e_kind.push(kind);
        self.he_origin.extend([a, b]);
        self.he_next.extend([HalfedgeId(NONE), HalfedgeId(NONE)]);
        self.he_face.extend([NONE, NONE]);
        e
    }

    pub(crate) fn push_face(&mut self, h: HalfedgeId) -> FaceId {
        self.f_he.push(h);
        FaceId(self.f_he.len() as u32 - 1)
    }

    /// Links three half-edges into face `f` and points their origins at them where needed.
    pub(crate) fn link(&mut self, hs: &[HalfedgeId; 3], f: u32) {
        for k in 0..3 {
            self.set_next(hs[k], hs[(k + 1) % 3]);
            self.set_face(hs[k], f);
            let o = self.he_origin[hs[k].idx()];
            if self.v_he[o.idx()].0 == NONE {
                self.set_vertex_he(o, hs[k]);
            }
        }
    }
}

/// Minimum of twice a new face's area over its longest edge squared. Far below any useful
/// triangle, far above rounding: a split that would go below it is refused, so that no
/// operation produces a face that [`Mesh::validate`] calls a sliver.
pub(crate) const MIN_SHAPE: f64 = 1e-8;

/// True when triangle (a, b, c) is counter-clockwise and not a rounding-level sliver.
pub(crate) fn well_shaped(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    use crate::geom::{dist, orient};
    let l = dist(a, b).max(dist(b, c)).max(dist(c, a));
    orient(a, b, c) > MIN_SHAPE * l * l
}
