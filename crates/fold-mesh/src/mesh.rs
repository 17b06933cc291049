//! Storage of the sheet: half-edge connectivity plus flat material coordinates.

use std::collections::HashMap;

use crate::geom::{orient, polygon_area, P2};
use crate::{check_finite, EdgeId, EdgeKind, FaceId, FoldId, HalfedgeId, MeshError, VertexId};

/// Marks a boundary half-edge (no face) in `he_face`.
pub(crate) const NONE: u32 = u32::MAX;

/// A manifold triangle mesh with boundary, in flat material coordinates.
///
/// Connectivity is half-edge based: edge `e` owns half-edges `2e` and `2e + 1`; every half-edge
/// has an origin vertex, a `next` in its face (or along its boundary loop) and a face, or none
/// on the boundary. Faces are counter-clockwise in material space. World positions are not
/// stored here: every mutation reports how new vertices interpolate from old ones
/// ([`crate::Transfer`]) so a simulation can carry its own attributes along.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub(crate) uv: Vec<P2>,
    pub(crate) v_he: Vec<HalfedgeId>,
    pub(crate) he_origin: Vec<VertexId>,
    pub(crate) he_next: Vec<HalfedgeId>,
    pub(crate) he_face: Vec<u32>,
    pub(crate) f_he: Vec<HalfedgeId>,
    pub(crate) e_kind: Vec<EdgeKind>,
    /// One boundary half-edge per boundary loop.
    pub(crate) boundary_loops: Vec<HalfedgeId>,
    /// The sheet's area when it was built; surgery must keep it.
    pub(crate) area: f64,
    pub(crate) next_fold: u32,
    /// A face near the last insertion: the start of the next point-location walk.
    pub(crate) locate_hint: FaceId,
    /// Undo log of the composed operation in progress, if any.
    pub(crate) journal: Option<crate::journal::Journal>,
}

impl Mesh {
    /// Builds a mesh from material coordinates and counter-clockwise triangles.
    ///
    /// Edges on the outline become [`EdgeKind::Boundary`], all others [`EdgeKind::Plain`].
    ///
    /// # Errors
    /// [`MeshError`] when a coordinate is not finite, an index is out of range, a triangle is
    /// degenerate or clockwise, an edge has more than two faces or inconsistent orientation, a
    /// vertex is unused or non-manifold (bow-tie), or there are no triangles.
    pub fn from_triangles(uv: Vec<P2>, tris: &[[u32; 3]]) -> Result<Mesh, MeshError> {
        if tris.is_empty() {
            return Err(MeshError::Invalid("no triangles".into()));
        }
        for (i, p) in uv.iter().enumerate() {
            check_finite(|| format!("vertex {i}"), *p)?;
        }
        let nv = uv.len();
        let mut directed: HashMap<(u32, u32), HalfedgeId> = HashMap::new();
        let mut he_origin = Vec::new();
        let mut he_next = Vec::new();
        let mut he_face = Vec::new();
        let mut f_he = Vec::with_capacity(tris.len());
        let mut e_kind = Vec::new();
        let mut v_he = vec![HalfedgeId(NONE); nv];
        for (fi, t) in tris.iter().enumerate() {
            for &v in t {
                if v as usize >= nv {
                    return Err(MeshError::Invalid(format!(
                        "triangle {fi} uses vertex {v}, but there are only {nv} vertices"
                    )));
                }
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(MeshError::Invalid(format!(
                    "triangle {fi} repeats a vertex: {t:?}"
                )));
            }
            let o = orient(uv[t[0] as usize], uv[t[1] as usize], uv[t[2] as usize]);
            if o <= 0.0 {
                return Err(MeshError::Invalid(format!(
                    "triangle {fi} {t:?} is {} in material space",
                    if o < 0.0 { "clockwise" } else { "degenerate" }
                )));
            }
            let mut hs = [HalfedgeId(0); 3];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if directed.contains_key(&(a, b)) {
                    return Err(MeshError::Invalid(format!(
                        "edge ({a}, {b}) is used twice in the same direction (non-manifold or inconsistent orientation), second time by triangle {fi}"
                    )));
                }
                let h = if let Some(&tw) = directed.get(&(b, a)) {
                    tw.twin()
                } else {
                    let e = e_kind.len() as u32;
                    e_kind.push(EdgeKind::Boundary);
                    he_origin.extend([VertexId(a), VertexId(b)]);
                    he_next.extend([HalfedgeId(NONE), HalfedgeId(NONE)]);
                    he_face.extend([NONE, NONE]);
                    HalfedgeId(2 * e)
                };
                directed.insert((a, b), h);
                if he_face[h.idx()] != NONE {
                    unreachable!("directed map guards this");
                }
                he_face[h.idx()] = fi as u32;
                // Both half-edges of an edge seen from two faces: interior.
                if he_face[h.twin().idx()] != NONE {
                    e_kind[h.edge().idx()] = EdgeKind::Plain;
                }
                v_he[a as usize] = h;
                hs[k] = h;
            }
            for k in 0..3 {
                he_next[hs[k].idx()] = hs[(k + 1) % 3];
            }
            f_he.push(hs[0]);
        }
        if let Some(v) = v_he.iter().position(|h| h.0 == NONE) {
            return Err(MeshError::Invalid(format!(
                "vertex {v} is not used by any triangle"
            )));
        }
        // Link boundary half-edges into loops: the boundary half-edge leaving v is unique on a
        // manifold sheet.
        let mut bnd_out: Vec<u32> = vec![NONE; nv];
        for h in 0..he_origin.len() {
            if he_face[h] == NONE {
                let v = he_origin[h].idx();
                if bnd_out[v] != NONE {
                    return Err(MeshError::Invalid(format!(
                        "vertex {v} is non-manifold (two boundary fans meet there)"
                    )));
                }
                bnd_out[v] = h as u32;
            }
        }
        for h in 0..he_origin.len() {
            if he_face[h] == NONE {
                let head = he_origin[h ^ 1].idx();
                he_next[h] = HalfedgeId(bnd_out[head]);
            }
        }
        let mut mesh = Mesh {
            uv,
            v_he,
            he_origin,
            he_next,
            he_face,
            f_he,
            e_kind,
            boundary_loops: Vec::new(),
            area: 0.0,
            next_fold: 0,
            locate_hint: FaceId(0),
            journal: None,
        };
        let mut seen = vec![false; mesh.he_origin.len()];
        for h in 0..mesh.he_origin.len() {
            if mesh.he_face[h] == NONE && !seen[h] {
                let start = HalfedgeId(h as u32);
                let mut c = start;
                loop {
                    seen[c.idx()] = true;
                    c = mesh.next(c);
                    if c == start {
                        break;
                    }
                }
                mesh.boundary_loops.push(start);
            }
        }
        mesh.area = mesh.boundary_area();
        // Every vertex must have a single fan.
        let mut total = vec![0usize; nv];
        for o in &mesh.he_origin {
            total[o.idx()] += 1;
        }
        for (v, &total) in total.iter().enumerate() {
            let v = VertexId(v as u32);
            let fan = mesh.outgoing(v).count();
            if fan != total {
                return Err(MeshError::Invalid(format!(
                    "vertex {} is non-manifold (its faces form more than one fan)",
                    v.0
                )));
            }
        }
        Ok(mesh)
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.uv.len()
    }
    /// Number of edges.
    pub fn n_edges(&self) -> usize {
        self.e_kind.len()
    }
    /// Number of faces.
    pub fn n_faces(&self) -> usize {
        self.f_he.len()
    }
    /// Number of half-edges (twice the edges).
    pub fn n_halfedges(&self) -> usize {
        self.he_origin.len()
    }

    /// All vertex handles.
    pub fn vertices(&self) -> impl ExactSizeIterator<Item = VertexId> {
        (0..self.uv.len() as u32).map(VertexId)
    }
    /// All edge handles.
    pub fn edges(&self) -> impl ExactSizeIterator<Item = EdgeId> {
        (0..self.e_kind.len() as u32).map(EdgeId)
    }
    /// All face handles.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = FaceId> {
        (0..self.f_he.len() as u32).map(FaceId)
    }

    /// Material coordinates of a vertex.
    #[inline]
    pub fn uv(&self, v: VertexId) -> P2 {
        self.uv[v.idx()]
    }
    /// Material coordinates of all vertices, indexed by vertex.
    pub fn uvs(&self) -> &[P2] {
        &self.uv
    }

    /// Origin vertex of a half-edge.
    #[inline]
    pub fn origin(&self, h: HalfedgeId) -> VertexId {
        self.he_origin[h.idx()]
    }
    /// Head vertex of a half-edge.
    #[inline]
    pub fn head(&self, h: HalfedgeId) -> VertexId {
        self.he_origin[h.twin().idx()]
    }
    /// Next half-edge in the face (or along the boundary loop).
    #[inline]
    pub fn next(&self, h: HalfedgeId) -> HalfedgeId {
        self.he_next[h.idx()]
    }
    /// The face of a half-edge, `None` on the boundary.
    #[inline]
    pub fn face_of(&self, h: HalfedgeId) -> Option<FaceId> {
        let f = self.he_face[h.idx()];
        (f != NONE).then_some(FaceId(f))
    }
    /// One half-edge of a face.
    #[inline]
    pub fn face_halfedge(&self, f: FaceId) -> HalfedgeId {
        self.f_he[f.idx()]
    }
    /// The three half-edges of a face, counter-clockwise.
    #[inline]
    pub fn face_halfedges(&self, f: FaceId) -> [HalfedgeId; 3] {
        let a = self.f_he[f.idx()];
        let b = self.next(a);
        [a, b, self.next(b)]
    }
    /// The three vertices of a face, counter-clockwise.
    #[inline]
    pub fn face_vertices(&self, f: FaceId) -> [VertexId; 3] {
        self.face_halfedges(f).map(|h| self.origin(h))
    }
    /// Both vertices of an edge (origin and head of its first half-edge).
    #[inline]
    pub fn edge_vertices(&self, e: EdgeId) -> [VertexId; 2] {
        let h = e.halfedge();
        [self.origin(h), self.head(h)]
    }
    /// The kind of an edge.
    #[inline]
    pub fn edge_kind(&self, e: EdgeId) -> EdgeKind {
        self.e_kind[e.idx()]
    }
    /// True when the edge lies on the sheet's outline.
    #[inline]
    pub fn is_boundary_edge(&self, e: EdgeId) -> bool {
        let h = e.halfedge();
        self.he_face[h.idx()] == NONE || self.he_face[h.twin().idx()] == NONE
    }
    /// One outgoing half-edge of a vertex.
    #[inline]
    pub fn vertex_halfedge(&self, v: VertexId) -> HalfedgeId {
        self.v_he[v.idx()]
    }

    /// The half-edges leaving `v`, rotating clockwise, each once (boundary ones included).
    pub fn outgoing(&self, v: VertexId) -> Outgoing<'_> {
        let start = self.v_he[v.idx()];
        Outgoing {
            mesh: self,
            start,
            cur: Some(start),
            left: self.he_origin.len(),
        }
    }

    /// The half-edge from `a` to `b`, if they are joined by an edge.
    pub fn halfedge_between(&self, a: VertexId, b: VertexId) -> Option<HalfedgeId> {
        self.outgoing(a).find(|&h| self.head(h) == b)
    }

    /// Some face around `v`.
    pub fn any_face_at(&self, v: VertexId) -> Option<FaceId> {
        self.outgoing(v).find_map(|h| self.face_of(h))
    }

    /// True when `v` is on the sheet's outline.
    pub fn is_boundary_vertex(&self, v: VertexId) -> bool {
        self.outgoing(v).any(|h| self.face_of(h).is_none())
    }

    /// Length of an edge in material space.
    pub fn edge_length(&self, e: EdgeId) -> f64 {
        let [a, b] = self.edge_vertices(e);
        crate::geom::dist(self.uv(a), self.uv(b))
    }

    /// Area of a face in material space (positive: faces are counter-clockwise).
    pub fn face_area(&self, f: FaceId) -> f64 {
        let [a, b, c] = self.face_vertices(f);
        0.5 * orient(self.uv(a), self.uv(b), self.uv(c))
    }

    /// The sheet's area when it was built (surgery keeps it).
    pub fn sheet_area(&self) -> f64 {
        self.area
    }

    /// One boundary half-edge per boundary loop (the outline first, then holes if any).
    pub fn boundary_loops(&self) -> &[HalfedgeId] {
        &self.boundary_loops
    }

    /// The boundary half-edges of the loop that `start` belongs to, in order.
    pub fn boundary_loop(&self, start: HalfedgeId) -> impl Iterator<Item = HalfedgeId> + '_ {
        let mut cur = Some(start);
        std::iter::from_fn(move || {
            let h = cur?;
            let n = self.next(h);
            cur = (n != start).then_some(n);
            Some(h)
        })
    }

    /// Area enclosed by the boundary loops (boundary half-edges run clockwise around the sheet,
    /// so the signed area of each loop is negated).
    pub fn boundary_area(&self) -> f64 {
        self.boundary_loops
            .iter()
            .map(|&s| {
                let pts: Vec<P2> = self
                    .boundary_loop(s)
                    .map(|h| self.uv(self.origin(h)))
                    .collect();
                -polygon_area(&pts)
            })
            .sum()
    }

    /// Reserves room for `vertices` more vertices (and the edges and faces that splits make
    /// with them), so the next operations do not reallocate the arrays. Growth is amortised
    /// anyway; this only matters when one operation's latency counts.
    pub fn reserve(&mut self, vertices: usize) {
        self.uv.reserve(vertices);
        self.v_he.reserve(vertices);
        // Each new vertex brings at most 3 edges (6 half-edges) and 2 faces.
        self.e_kind.reserve(3 * vertices);
        self.he_origin.reserve(6 * vertices);
        self.he_next.reserve(6 * vertices);
        self.he_face.reserve(6 * vertices);
        self.f_he.reserve(2 * vertices);
    }

    /// Moves the whole sheet by `d` in material coordinates (a rigid motion of the flat
    /// sheet: lengths, areas and orientation are kept).
    pub fn translate(&mut self, d: P2) {
        for p in &mut self.uv {
            p[0] += d[0];
            p[1] += d[1];
        }
    }

    /// The lower-left and upper-right corners of the flat sheet's bounding box.
    pub fn uv_bounds(&self) -> (P2, P2) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in &self.uv {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }

    /// A fresh fold id, distinct from every id this mesh handed out or imported.
    pub fn new_fold_id(&mut self) -> FoldId {
        let id = FoldId(self.next_fold);
        self.next_fold += 1;
        id
    }

    /// Sets the kind of an interior edge (crease or plain).
    ///
    /// # Errors
    /// [`MeshError::Precondition`] when the edge is on the boundary or `kind` is
    /// [`EdgeKind::Boundary`] for an interior edge.
    pub fn set_edge_kind(&mut self, e: EdgeId, kind: EdgeKind) -> Result<(), MeshError> {
        if e.idx() >= self.n_edges() {
            return Err(MeshError::Precondition {
                op: "set edge kind",
                why: format!("edge {e} does not exist"),
            });
        }
        let boundary = self.is_boundary_edge(e);
        if boundary != matches!(kind, EdgeKind::Boundary) {
            return Err(MeshError::Precondition {
                op: "set edge kind",
                why: format!(
                    "edge {e} is {}a boundary edge",
                    if boundary { "" } else { "not " }
                ),
            });
        }
        if let EdgeKind::Crease(c) = kind {
            self.next_fold = self.next_fold.max(c.fold.0 + 1);
        }
        self.set_kind(e, kind);
        Ok(())
    }

    /// Mean length of the edges of a face: the local scale for tolerances.
    pub(crate) fn face_scale(&self, f: FaceId) -> f64 {
        self.face_halfedges(f)
            .iter()
            .map(|h| self.edge_length(h.edge()))
            .sum::<f64>()
            / 3.0
    }

    /// Mean length of the edges at a vertex.
    pub(crate) fn vertex_scale(&self, v: VertexId) -> f64 {
        let (s, n) = self.outgoing(v).fold((0.0, 0usize), |(s, n), h| {
            (s + self.edge_length(h.edge()), n + 1)
        });
        s / n.max(1) as f64
    }
}

/// Iterator over the half-edges leaving a vertex; see [`Mesh::outgoing`].
pub struct Outgoing<'a> {
    mesh: &'a Mesh,
    start: HalfedgeId,
    cur: Option<HalfedgeId>,
    /// Guards against endless rotation on a corrupted mesh.
    left: usize,
}

impl Iterator for Outgoing<'_> {
    type Item = HalfedgeId;
    fn next(&mut self) -> Option<HalfedgeId> {
        let h = self.cur?;
        let n = self.mesh.next(h.twin());
        self.left = self.left.saturating_sub(1);
        self.cur = (n != self.start && self.left > 0).then_some(n);
        Some(h)
    }
}
