//! Insert a vertex inside a face (three faces replace one).

use super::split_edge::well_shaped;
use crate::{EdgeKind, FaceId, Mesh, MeshError, NewVertex, Transfer, VertexId};

impl Mesh {
    /// Inserts a vertex at barycentric coordinates `bary` (weights of the face's vertices in
    /// [`Mesh::face_vertices`] order) and joins it to the three corners.
    ///
    /// Face `f` keeps the piece opposite its third vertex.
    ///
    /// # Errors
    /// [`MeshError::Precondition`] unless every weight is positive and they sum to one.
    pub fn split_face(
        &mut self,
        f: FaceId,
        bary: [f64; 3],
    ) -> Result<(VertexId, Transfer), MeshError> {
        if f.idx() >= self.n_faces() {
            return Err(MeshError::Precondition {
                op: "split face",
                why: format!("face {f} does not exist"),
            });
        }
        let sum: f64 = bary.iter().sum();
        if !bary.iter().all(|&w| w > 0.0) || (sum - 1.0).abs() > 1e-9 {
            return Err(MeshError::Precondition {
                op: "split face",
                why: format!("weights {bary:?} are not strictly inside the face"),
            });
        }
        let [ha, hb, hc] = self.face_halfedges(f);
        let vs = self.face_vertices(f);
        let [pa, pb, pc] = vs.map(|v| self.uv(v));
        let p = [
            bary[0] * pa[0] + bary[1] * pb[0] + bary[2] * pc[0],
            bary[0] * pa[1] + bary[1] * pb[1] + bary[2] * pc[1],
        ];
        if !well_shaped(pa, pb, p) || !well_shaped(pb, pc, p) || !well_shaped(pc, pa, p) {
            return Err(MeshError::Precondition {
                op: "split face",
                why: format!("point {p:?} is too close to an edge of {f}"),
            });
        }
        let m = self.push_vertex(p);
        let [a, b, c] = vs;
        let ea = self.push_edge(EdgeKind::Plain, a, m);
        let eb = self.push_edge(EdgeKind::Plain, b, m);
        let ec = self.push_edge(EdgeKind::Plain, c, m);
        let (am, ma) = (ea.halfedge(), ea.halfedge().twin());
        let (bm, mb) = (eb.halfedge(), eb.halfedge().twin());
        let (cm, mc) = (ec.halfedge(), ec.halfedge().twin());
        let g = self.push_face(hb);
        let k = self.push_face(hc);
        self.link(&[ha, bm, ma], f.0);
        self.link(&[hb, cm, mb], g.0);
        self.link(&[hc, am, mc], k.0);
        self.set_face_he(f, ha);
        let tr = Transfer {
            new_vertices: vec![NewVertex {
                vertex: m,
                from: vec![(a, bary[0]), (b, bary[1]), (c, bary[2])],
            }],
            new_edges: vec![ea, eb, ec],
            new_faces: vec![g, k],
            ..Transfer::default()
        };
        Ok((m, tr))
    }
}
