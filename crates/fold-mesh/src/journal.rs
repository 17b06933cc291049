//! An undo log, so that a composed operation that fails half-way leaves the mesh exactly as it
//! was. It records only writes to elements that existed when it began (new elements are
//! dropped by truncation), so its cost follows the work done, not the mesh size.

use crate::{EdgeKind, FaceId, HalfedgeId, Mesh, VertexId};

#[derive(Clone, Debug)]
pub(crate) enum Undo {
    Next(u32, HalfedgeId),
    Face(u32, u32),
    Origin(u32, VertexId),
    VertexHe(u32, HalfedgeId),
    FaceHe(u32, HalfedgeId),
    Kind(u32, EdgeKind),
    Uv(u32, [f64; 2]),
}

#[derive(Clone, Debug)]
pub(crate) struct Journal {
    nv: usize,
    ne: usize,
    nf: usize,
    next_fold: u32,
    locate_hint: FaceId,
    log: Vec<Undo>,
}

impl Mesh {
    /// Starts recording (nesting is not supported: the caller owns the journal).
    pub(crate) fn begin_journal(&mut self) {
        debug_assert!(self.journal.is_none());
        self.journal = Some(Journal {
            nv: self.uv.len(),
            ne: self.e_kind.len(),
            nf: self.f_he.len(),
            next_fold: self.next_fold,
            locate_hint: self.locate_hint,
            log: Vec::new(),
        });
    }

    /// Keeps every change since [`Mesh::begin_journal`].
    pub(crate) fn commit_journal(&mut self) {
        self.journal = None;
    }

    /// Undoes every change since [`Mesh::begin_journal`].
    pub(crate) fn rollback_journal(&mut self) {
        let Some(j) = self.journal.take() else { return };
        for u in j.log.into_iter().rev() {
            match u {
                Undo::Next(h, x) => self.he_next[h as usize] = x,
                Undo::Face(h, x) => self.he_face[h as usize] = x,
                Undo::Origin(h, x) => self.he_origin[h as usize] = x,
                Undo::VertexHe(v, x) => self.v_he[v as usize] = x,
                Undo::FaceHe(f, x) => self.f_he[f as usize] = x,
                Undo::Kind(e, x) => self.e_kind[e as usize] = x,
                Undo::Uv(v, x) => self.uv[v as usize] = x,
            }
        }
        self.uv.truncate(j.nv);
        self.v_he.truncate(j.nv);
        self.e_kind.truncate(j.ne);
        self.he_origin.truncate(2 * j.ne);
        self.he_next.truncate(2 * j.ne);
        self.he_face.truncate(2 * j.ne);
        self.f_he.truncate(j.nf);
        self.next_fold = j.next_fold;
        self.locate_hint = j.locate_hint;
    }

    #[inline]
    fn log(&mut self, old_len: impl Fn(&Journal) -> usize, idx: usize, u: impl FnOnce() -> Undo) {
        if let Some(j) = &mut self.journal {
            if idx < old_len(j) {
                j.log.push(u());
            }
        }
    }

    pub(crate) fn set_next(&mut self, h: HalfedgeId, n: HalfedgeId) {
        let old = self.he_next[h.idx()];
        self.log(|j| 2 * j.ne, h.idx(), || Undo::Next(h.0, old));
        self.he_next[h.idx()] = n;
    }

    pub(crate) fn set_face(&mut self, h: HalfedgeId, f: u32) {
        let old = self.he_face[h.idx()];
        self.log(|j| 2 * j.ne, h.idx(), || Undo::Face(h.0, old));
        self.he_face[h.idx()] = f;
    }

    pub(crate) fn set_origin(&mut self, h: HalfedgeId, v: VertexId) {
        let old = self.he_origin[h.idx()];
        self.log(|j| 2 * j.ne, h.idx(), || Undo::Origin(h.0, old));
        self.he_origin[h.idx()] = v;
    }

    pub(crate) fn set_vertex_he(&mut self, v: VertexId, h: HalfedgeId) {
        let old = self.v_he[v.idx()];
        self.log(|j| j.nv, v.idx(), || Undo::VertexHe(v.0, old));
        self.v_he[v.idx()] = h;
    }

    pub(crate) fn set_face_he(&mut self, f: FaceId, h: HalfedgeId) {
        let old = self.f_he[f.idx()];
        self.log(|j| j.nf, f.idx(), || Undo::FaceHe(f.0, old));
        self.f_he[f.idx()] = h;
    }

    pub(crate) fn set_kind(&mut self, e: crate::EdgeId, k: EdgeKind) {
        let old = self.e_kind[e.idx()];
        self.log(|j| j.ne, e.idx(), || Undo::Kind(e.0, old));
        self.e_kind[e.idx()] = k;
    }

    pub(crate) fn set_uv(&mut self, v: VertexId, p: [f64; 2]) {
        let old = self.uv[v.idx()];
        self.log(|j| j.nv, v.idx(), || Undo::Uv(v.0, old));
        self.uv[v.idx()] = p;
    }
}
