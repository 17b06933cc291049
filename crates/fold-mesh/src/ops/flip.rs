//! Flip an interior edge inside its quadrilateral.

use super::split_edge::well_shaped;
use crate::{EdgeId, FaceId, Mesh, MeshError};

impl Mesh {
    /// True when `e` can be flipped: interior, not a crease, its two faces form a strictly
    /// convex quadrilateral, and the other diagonal is not already an edge.
    pub fn can_flip(&self, e: EdgeId) -> bool {
        self.flip_check(e).is_ok()
    }

    fn flip_check(&self, e: EdgeId) -> Result<(), String> {
        if e.idx() >= self.n_edges() {
            return Err(format!("edge {e} does not exist"));
        }
        if self.is_boundary_edge(e) {
            return Err(format!("edge {e} is on the boundary"));
        }
        if self.edge_kind(e).is_crease() {
            return Err(format!("edge {e} is a crease"));
        }
        let h = e.halfedge();
        let ht = h.twin();
        let (a, b) = (self.origin(h), self.head(h));
        let c = self.origin(self.next(self.next(h)));
        let d = self.origin(self.next(self.next(ht)));
        let (pa, pb, pc, pd) = (self.uv(a), self.uv(b), self.uv(c), self.uv(d));
        if !well_shaped(pd, pb, pc) || !well_shaped(pc, pa, pd) {
            return Err(format!(
                "the quadrilateral around {e} is not strictly convex"
            ));
        }
        if self.halfedge_between(c, d).is_some() {
            return Err(format!("vertices {c} and {d} are already joined"));
        }
        Ok(())
    }

    /// Flips edge `e`: with faces (a, b, c) and (b, a, d) it becomes the edge (c, d), and the
    /// faces become (d, b, c) and (c, a, d), keeping their handles.
    ///
    /// # Errors
    /// [`MeshError::Precondition`] when [`Mesh::can_flip`] is false.
    pub fn flip(&mut self, e: EdgeId) -> Result<(), MeshError> {
        self.flip_check(e)
            .map_err(|why| MeshError::Precondition { op: "flip", why })?;
        let h = e.halfedge();
        let ht = h.twin();
        let f = self.he_face[h.idx()];
        let g = self.he_face[ht.idx()];
        let n1 = self.next(h); // b -> c
        let n2 = self.next(n1); // c -> a
        let m1 = self.next(ht); // a -> d
        let m2 = self.next(m1); // d -> b
        let (a, b) = (self.origin(h), self.origin(ht));
        let c = self.origin(n2);
        let d = self.origin(m2);
        if self.v_he[a.idx()] == h {
            self.set_vertex_he(a, m1);
        }
        if self.v_he[b.idx()] == ht {
            self.set_vertex_he(b, n1);
        }
        self.set_origin(h, c);
        self.set_origin(ht, d);
        self.link(&[h, m2, n1], f);
        self.link(&[ht, n2, m1], g);
        self.set_face_he(FaceId(f), h);
        self.set_face_he(FaceId(g), ht);
        Ok(())
    }
}
