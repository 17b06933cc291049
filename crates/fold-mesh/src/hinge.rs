//! The hinge list: what the bending energy consumes.

use crate::{EdgeId, EdgeKind, FaceId, Mesh, VertexId};

/// An interior edge with its two faces: `verts = [x0, x1, x2, x3]` where the edge runs
/// x0 → x1 in face `faces[0]` = (x0, x1, x2) and x1 → x0 in `faces[1]` = (x1, x0, x3).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Hinge {
    /// The shared edge.
    pub edge: EdgeId,
    /// Edge ends, then the vertex opposite in each face.
    pub verts: [VertexId; 4],
    /// The two faces.
    pub faces: [FaceId; 2],
    /// The edge's kind (plain or crease).
    pub kind: EdgeKind,
}

impl Mesh {
    /// The hinge of interior edge `e`, `None` on the boundary.
    pub fn hinge(&self, e: EdgeId) -> Option<Hinge> {
        let h = e.halfedge();
        let f0 = self.face_of(h)?;
        let f1 = self.face_of(h.twin())?;
        let x0 = self.origin(h);
        let x1 = self.head(h);
        let x2 = self.origin(self.next(self.next(h)));
        let x3 = self.origin(self.next(self.next(h.twin())));
        Some(Hinge {
            edge: e,
            verts: [x0, x1, x2, x3],
            faces: [f0, f1],
            kind: self.edge_kind(e),
        })
    }

    /// Every interior edge's hinge, in edge order (stable across runs; new edges come last).
    pub fn hinges(&self) -> Vec<Hinge> {
        self.edges().filter_map(|e| self.hinge(e)).collect()
    }

    /// The faces as vertex triples, counter-clockwise, in face order.
    pub fn triangles(&self) -> Vec<[VertexId; 3]> {
        self.faces().map(|f| self.face_vertices(f)).collect()
    }
}
