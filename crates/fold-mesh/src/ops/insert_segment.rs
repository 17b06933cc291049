//! The fold line: cut a straight segment of the flat sheet into the mesh (the paper's "edge
//! making"), then restore a constrained Delaunay triangulation around it.

use crate::geom::{cross, dist, dot, lerp, norm, point_segment, sub, P2};
use crate::ops::delaunay::AllowAll;
use crate::ops::{FlipFilter, Location, MoveFilter};
use crate::{
    check_finite, Crease, EdgeId, EdgeKind, HalfedgeId, Mesh, MeshError, Transfer, VertexId,
};

/// Options of [`Mesh::insert_segment`].
#[derive(Copy, Clone, Debug)]
pub struct InsertOptions {
    /// Snap tolerance, relative to the local edge length: a fold end within it of a vertex (or
    /// an edge) uses that vertex (or a point of that edge), and the line reuses a vertex it
    /// passes within this distance of instead of splitting an edge next to it. The crease
    /// runs straight between its (snapped) ends and may bend by up to this distance at a
    /// reused vertex that cannot move, so it lies within twice the tolerance of the requested
    /// line. Default 0.05.
    pub snap_rel: f64,
    /// Move tolerance, relative to the mean edge length at a vertex: a plain interior vertex
    /// (no crease at it) within this distance of the line, or of a fold end, moves onto it
    /// when the move filter agrees and the faces around it stay well shaped (their smallest
    /// angle keeps at least 60 % of min(its old value, 30°)). This is what keeps a fold from
    /// leaving slivers next to vertices it passes closely; 0 turns it off. Default 0.25.
    pub move_rel: f64,
    /// Flip plain edges afterwards to restore a constrained Delaunay triangulation. Default on.
    pub delaunay: bool,
}

impl Default for InsertOptions {
    fn default() -> Self {
        InsertOptions {
            snap_rel: 0.05,
            move_rel: 0.25,
            delaunay: true,
        }
    }
}

/// What [`Mesh::insert_segment`] made.
#[derive(Clone, Debug)]
pub struct Insertion {
    /// The crease edges from p to q, in order.
    pub chain: Vec<EdgeId>,
    /// The vertices along the crease from p to q (one more than `chain`).
    pub vertices: Vec<VertexId>,
    /// Largest distance of a crease vertex from the requested segment p–q.
    pub max_deviation: f64,
    /// Crease edges of earlier folds that this one took over, with their old kind.
    pub overwritten: Vec<(EdgeId, EdgeKind)>,
    /// Every mutation made, for attribute transfer.
    pub transfer: Transfer,
}

impl Mesh {
    /// Cuts the straight segment `p`–`q` (material coordinates) into the mesh and marks its
    /// edges with `crease`; see [`Mesh::insert_segment_with`].
    ///
    /// # Errors
    /// As [`Mesh::insert_segment_with`].
    pub fn insert_segment(
        &mut self,
        p: P2,
        q: P2,
        crease: Crease,
        opts: &InsertOptions,
    ) -> Result<Insertion, MeshError> {
        self.insert_segment_with(p, q, crease, opts, &mut AllowAll, &mut AllowAll)
    }

    /// Cuts the straight segment `p`–`q` into the mesh: creates `p` and `q` as vertices when
    /// they are not (inside a face, on an edge or on the outline), walks from `p` to `q`
    /// through the faces the segment crosses, splitting each crossed edge at the intersection,
    /// reusing edges that lie on the line and vertices within the snap tolerance, moving onto
    /// the line the plain vertices within the move tolerance that `moves` allows, marks the
    /// chain with `crease`, then flips plain edges that `filter` allows back to constrained
    /// Delaunay. The work grows with the faces crossed (plus the outline's length for the
    /// validity check), not with the size of the mesh.
    ///
    /// # Errors
    /// Checked before anything changes: [`MeshError::NotFinite`] for NaN/infinite coordinates,
    /// [`MeshError::OutsideSheet`] naming a point off the sheet, [`MeshError::ZeroLength`] when
    /// p and q coincide (or snap to one vertex), [`MeshError::BadSegment`] when the segment
    /// leaves the sheet or runs along its outline.
    pub fn insert_segment_with(
        &mut self,
        p: P2,
        q: P2,
        crease: Crease,
        opts: &InsertOptions,
        filter: &mut dyn FlipFilter,
        moves: &mut dyn MoveFilter,
    ) -> Result<Insertion, MeshError> {
        check_finite(|| "fold start".into(), p)?;
        check_finite(|| "fold end".into(), q)?;
        let snap = opts.snap_rel.max(0.0);
        let seg_err = |why: &str| MeshError::BadSegment {
            x0: p[0],
            y0: p[1],
            x1: q[0],
            y1: q[1],
            why: why.into(),
        };
        // Everything that can be wrong with the input is found before the mesh changes.
        let fp = self.find_face(p)?;
        let lp = self.classify(fp, p, snap);
        let saved_hint = self.locate_hint;
        self.locate_hint = fp;
        let fq = self.find_face(q);
        self.locate_hint = saved_hint;
        let fq = fq?;
        let lq = self.classify(fq, q, snap);
        let tol_len = snap * 0.5 * (self.face_scale(fp) + self.face_scale(fq));
        let same_vertex = matches!((lp, lq), (Location::Vertex(a), Location::Vertex(b)) if a == b);
        if dist(p, q) <= tol_len.max(f64::EPSILON * norm(p).max(norm(q))) || same_vertex {
            return Err(zero_length(p, q, tol_len));
        }
        // Judge the segment between the points it will really join, after snapping.
        let (sp, sq) = (self.location_point(lp, p), self.location_point(lq, q));
        self.check_against_outline(sp, sq, tol_len)
            .map_err(|w| seg_err(&w))?;

        self.begin_journal();
        let out = self.insert_checked(p, q, lp, crease, opts, filter, moves, tol_len);
        match out {
            Ok(_) => self.commit_journal(),
            Err(_) => self.rollback_journal(),
        }
        out
    }

    /// The mutating part of [`Mesh::insert_segment_with`], run under the undo journal.
    #[allow(clippy::too_many_arguments)]
    fn insert_checked(
        &mut self,
        p: P2,
        q: P2,
        lp: Location,
        crease: Crease,
        opts: &InsertOptions,
        filter: &mut dyn FlipFilter,
        moves: &mut dyn MoveFilter,
        tol_len: f64,
    ) -> Result<Insertion, MeshError> {
        let snap = opts.snap_rel.max(0.0);
        let mrel = opts.move_rel.max(0.0);
        let seg_err = |why: &str| MeshError::BadSegment {
            x0: p[0],
            y0: p[1],
            x1: q[0],
            y1: q[1],
            why: why.into(),
        };
        let mut tr = Transfer::default();
        let vp = match self.move_to_end(lp, p, None, mrel, moves, &mut tr) {
            Some(v) => v,
            None => self.materialize(lp, &mut tr)?,
        };
        if let Some(f) = self.any_face_at(vp) {
            self.locate_hint = f;
        }
        let fq = self.find_face(q)?;
        let lq = self.classify(fq, q, snap);
        let vq = match self.move_to_end(lq, q, Some(vp), mrel, moves, &mut tr) {
            Some(v) => v,
            None => self.materialize(lq, &mut tr)?,
        };
        if vq == vp {
            return Err(zero_length(p, q, tol_len));
        }

        let Chain {
            edges: chain,
            vertices,
        } = self
            .walk(vp, vq, snap, mrel, moves, &mut tr)
            .map_err(|w| seg_err(&w))?;
        let overwritten = self.mark_chain(&chain, crease);
        if opts.delaunay {
            let flipped = self.delaunay_around(&vertices, &tr.new_edges, filter);
            tr.flipped_edges.extend(flipped);
        }
        if let Some(f) = self.any_face_at(vq) {
            self.locate_hint = f;
        }
        let max_deviation = vertices
            .iter()
            .map(|&v| point_segment(self.uv(v), p, q).0)
            .fold(0.0, f64::max);
        Ok(Insertion {
            chain,
            vertices,
            max_deviation,
            overwritten,
            transfer: tr,
        })
    }

    /// Marks the chain's edges with `crease`; the crease edges of earlier folds it took over,
    /// with their old kind.
    fn mark_chain(&mut self, chain: &[EdgeId], crease: Crease) -> Vec<(EdgeId, EdgeKind)> {
        let mut overwritten = Vec::new();
        for &e in chain {
            let old = self.edge_kind(e);
            if old.is_crease() {
                overwritten.push((e, old));
            }
            self.set_kind(e, EdgeKind::Crease(crease));
        }
        self.next_fold = self.next_fold.max(crease.fold.0 + 1);
        overwritten
    }

    /// Flips plain edges that `filter` allows back to constrained Delaunay, starting from the
    /// new edges and the edges around the crease's vertices; the flipped edges.
    fn delaunay_around(
        &mut self,
        vertices: &[VertexId],
        new_edges: &[EdgeId],
        filter: &mut dyn FlipFilter,
    ) -> Vec<EdgeId> {
        let mut seeds: Vec<EdgeId> = new_edges.to_vec();
        for &v in vertices {
            for h in self.outgoing(v) {
                seeds.push(h.edge());
                seeds.push(self.next(h).edge());
            }
        }
        self.make_delaunay(seeds, filter)
    }

    /// Rejects segments that cross the outline or run along it (for a non-convex sheet or
    /// a sheet with holes, the segment may leave the paper even when both ends are on it).
    fn check_against_outline(&self, p: P2, q: P2, tol: f64) -> Result<(), String> {
        let d = sub(q, p);
        let len = norm(d);
        for &s in &self.boundary_loops {
            for h in self.boundary_loop(s) {
                let (a, b) = (self.uv(self.origin(h)), self.uv(self.head(h)));
                let da = cross(d, sub(a, p)) / len;
                let db = cross(d, sub(b, p)) / len;
                if da.abs() <= tol && db.abs() <= tol {
                    // Collinear: overlapping the outline by more than the tolerance is a fold
                    // along the paper's edge, which folds nothing.
                    let sa = dot(sub(a, p), d) / len;
                    let sb = dot(sub(b, p), d) / len;
                    let overlap = sa.max(sb).min(len) - sa.min(sb).max(0.0);
                    if overlap > tol {
                        return Err("runs along the edge of the sheet".into());
                    }
                    continue;
                }
                let e = sub(b, a);
                let elen = norm(e);
                let dp = cross(e, sub(p, a)) / elen;
                let dq = cross(e, sub(q, a)) / elen;
                if ((da > tol && db < -tol) || (da < -tol && db > tol))
                    && ((dp > tol && dq < -tol) || (dp < -tol && dq > tol))
                {
                    let t = dp / (dp - dq);
                    let x = lerp(p, q, t);
                    return Err(format!("leaves the sheet near ({:.6}, {:.6})", x[0], x[1]));
                }
            }
        }
        Ok(())
    }

    /// Where a located point will be once it is a vertex.
    fn location_point(&self, loc: Location, p: P2) -> P2 {
        match loc {
            Location::Vertex(v) => self.uv(v),
            Location::Edge(e, t) => {
                let [a, b] = self.edge_vertices(e);
                lerp(self.uv(a), self.uv(b), t)
            }
            Location::Face(..) => p,
        }
    }

    /// Makes a located point a vertex.
    fn materialize(&mut self, loc: Location, tr: &mut Transfer) -> Result<VertexId, MeshError> {
        Ok(match loc {
            Location::Vertex(v) => v,
            Location::Edge(e, t) => {
                let (m, t2) = self.split_edge(e, t)?;
                tr.extend(t2);
                m
            }
            Location::Face(f, w) => {
                let (m, t2) = self.split_face(f, w)?;
                tr.extend(t2);
                m
            }
        })
    }

    /// Walks from `vp` to `vq` along the straight line between them; returns the chain.
    fn walk(
        &mut self,
        vp: VertexId,
        vq: VertexId,
        snap: f64,
        mrel: f64,
        moves: &mut dyn MoveFilter,
        tr: &mut Transfer,
    ) -> Result<Chain, String> {
        let mut w = Walk {
            line: Line::new(self.uv(vp), self.uv(vq)),
            end: vq,
            snap,
            mrel,
            moves,
            tr,
        };
        let mut chain = Chain {
            edges: Vec::new(),
            vertices: vec![vp],
        };
        let mut cur = vp;
        for _ in 0..self.n_edges() + 64 {
            if cur == vq {
                return Ok(chain);
            }
            let here = Here {
                v: cur,
                p: self.uv(cur),
                s: w.line.s(self.uv(cur)),
                tol: snap * self.vertex_scale(cur),
            };
            let h = match self.edge_along_line(&here, &mut w) {
                Some(h) => h,
                None => self.cross_face(&here, &mut w)?,
            };
            chain.edges.push(h.edge());
            cur = self.head(h);
            chain.vertices.push(cur);
        }
        Err(format!(
            "walk from {vp} to {vq} did not arrive (internal error)"
        ))
    }

    /// Walk step (a): an existing edge from `here` along the line, to the end or to a vertex
    /// ahead near the line (moved onto it when it may move).
    fn edge_along_line(&mut self, here: &Here, w: &mut Walk<'_>) -> Option<HalfedgeId> {
        let mut best: Option<(f64, HalfedgeId)> = None;
        for h in self.outgoing(here.v) {
            if let Some(score) = self.along_score(here, h, w) {
                if best.is_none_or(|(b, _)| score > b) {
                    best = Some((score, h));
                }
            }
        }
        let (_, h) = best?;
        let v = self.head(h);
        if v != w.end {
            // On the line exactly when it can move there (else within the snap).
            let pv = self.uv(v);
            self.snap_onto(v, w.line.foot(pv), w.mrel, w.moves, w.tr);
        }
        Some(h)
    }

    /// How well the interior edge `h` from `here` follows the line (2 for the end, else the
    /// cosine of its angle to the line), when its head may join the crease.
    fn along_score(&self, here: &Here, h: HalfedgeId, w: &mut Walk<'_>) -> Option<f64> {
        let v = self.head(h);
        let pv = self.uv(v);
        let line = w.line;
        // Strictly between here and the end (which sits at s = 1).
        let ahead = line.s(pv) > here.s + 1e-12 && line.s(pv) < 1.0;
        // The outline is never part of a crease, and only the end may be reached on it:
        // snapping to an outline vertex where the line grazes the outline would leave the
        // rest of the line running off or along the paper's edge.
        let interior =
            !self.is_boundary_edge(h.edge()) && (v == w.end || !self.is_boundary_vertex(v));
        if !interior {
            return None;
        }
        // The end, or a vertex near the line ahead (the move checks last: they are the costly
        // part).
        let candidate = v == w.end
            || (ahead
                && (line.off(pv) <= here.tol
                    || (line.off(pv) <= w.mrel * self.vertex_scale(v)
                        && self.may_move(v, line.foot(pv), w.moves))));
        if !candidate {
            return None;
        }
        let dir = sub(pv, here.p);
        let cosang = dot(dir, line.d) / (norm(dir) * line.len);
        let score = if v == w.end { 2.0 } else { cosang };
        (cosang > 0.0).then_some(score)
    }

    /// Walk step (b): through the face whose corner at `here` the line enters, to a corner of
    /// the opposite edge (moved onto the line, or within the snap) or to a new vertex split
    /// into that edge.
    fn cross_face(&mut self, here: &Here, w: &mut Walk<'_>) -> Result<HalfedgeId, String> {
        let x = self.crossing(here, w)?;
        let hn = match self.move_corner_onto_line(here, &x, w) {
            Some(hh) => hh,
            None if x.u * x.elen <= x.etol && self.snappable(here, x.to_a, x.etol, w) => x.to_a,
            None if (1.0 - x.u) * x.elen <= x.etol && self.snappable(here, x.to_b, x.etol, w) => {
                x.to_b
            }
            None => self.split_crossed_edge(here, &x, w)?,
        };
        if self.face_of(hn).is_none() || self.face_of(hn.twin()).is_none() {
            return Err("runs along the edge of the sheet".into());
        }
        Ok(hn)
    }

    /// Where the line from `here` leaves the face it enters: the opposite edge and the
    /// parameter of the crossing on it.
    fn crossing(&self, here: &Here, w: &Walk<'_>) -> Result<Crossing, String> {
        // Aim from `here` at the end: after a snap `here` lies off the line by up to the
        // tolerance, and near the outline the line's own direction could point off the sheet.
        let dl = sub(w.line.b, here.p);
        let h = self.entered_corner(here, dl)?;
        let opp = self.next(h); // a -> b, opposite `here`
        let va = self.origin(opp);
        let (pa, pb) = (self.uv(va), self.uv(self.head(opp)));
        let ab = sub(pb, pa);
        let denom = cross(dl, ab);
        let u = if denom.abs() > 0.0 {
            (cross(dl, sub(here.p, pa)) / denom).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let elen = norm(ab);
        Ok(Crossing {
            opp,
            va,
            u,
            elen,
            etol: w.snap * elen,
            to_a: h,
            to_b: self.next(opp).twin(),
        })
    }

    /// The outgoing halfedge at `here` whose face's corner contains the direction `dl`
    /// (or comes closest to it, within rounding).
    fn entered_corner(&self, here: &Here, dl: P2) -> Result<HalfedgeId, String> {
        let dlen = norm(dl);
        let mut wedge: Option<(f64, HalfedgeId)> = None;
        for h in self.outgoing(here.v) {
            if self.face_of(h).is_none() {
                continue;
            }
            let pa = self.uv(self.head(h));
            let pb = self.uv(self.origin(self.next(self.next(h))));
            let (ua, ub) = (sub(pa, here.p), sub(pb, here.p));
            let sa = cross(ua, dl) / (norm(ua) * dlen);
            let sb = cross(dl, ub) / (norm(ub) * dlen);
            let score = sa.min(sb);
            if wedge.is_none_or(|(b, _)| score > b) {
                wedge = Some((score, h));
            }
        }
        let Some((score, h)) = wedge else {
            return Err(format!("leaves the sheet at vertex {}", here.v));
        };
        if score < -1e-9 {
            let pc = here.p;
            return Err(format!(
                "leaves the sheet near ({:.6}, {:.6})",
                pc[0], pc[1]
            ));
        }
        Ok(h)
    }

    /// A corner of the crossed edge that lies ahead close to the line moves onto it rather
    /// than leave a sliver beside it; the halfedge to the first one that moved.
    fn move_corner_onto_line(
        &mut self,
        here: &Here,
        x: &Crossing,
        w: &mut Walk<'_>,
    ) -> Option<HalfedgeId> {
        [x.to_a, x.to_b].into_iter().find(|&hh| {
            let v = self.head(hh);
            let pv = self.uv(v);
            v != w.end
                && !self.is_boundary_edge(hh.edge())
                && w.line.ahead(here.s, pv)
                && w.line.off(pv) <= w.mrel * self.vertex_scale(v)
                && self.snap_onto(v, w.line.foot(pv), w.mrel, w.moves, w.tr)
        })
    }

    /// Whether the head of `hh` may take the crossing's place: the end, or an interior vertex
    /// ahead within the snap of the requested line. Snapping is judged against the requested
    /// line, so that snaps cannot accumulate into a drift along a lattice direction.
    fn snappable(&self, here: &Here, hh: HalfedgeId, etol: f64, w: &Walk<'_>) -> bool {
        let v = self.head(hh);
        !self.is_boundary_edge(hh.edge())
            && (v == w.end
                || (!self.is_boundary_vertex(v)
                    && w.line.off(self.uv(v)) <= here.tol.max(etol)
                    && w.line.ahead(here.s, self.uv(v))))
    }

    /// Splits the crossed edge at the crossing; the halfedge from `here` to the new vertex.
    /// When the split would make a rounding-level sliver the line passes (nearly) through a
    /// corner, and that corner is taken if it lies ahead.
    fn split_crossed_edge(
        &mut self,
        here: &Here,
        x: &Crossing,
        w: &mut Walk<'_>,
    ) -> Result<HalfedgeId, String> {
        let e = x.opp.edge();
        let t = if self.edge_vertices(e)[0] == x.va {
            x.u
        } else {
            1.0 - x.u
        };
        if let Ok((m, t2)) = self.split_edge(e, t) {
            w.tr.extend(t2);
            return Ok(self
                .halfedge_between(here.v, m)
                .ok_or("split lost the new edge")?);
        }
        let near = if x.u < 0.5 { x.to_a } else { x.to_b };
        let v = self.head(near);
        if v == w.end || w.line.ahead(here.s, self.uv(v)) {
            return Ok(near);
        }
        let pv = self.uv(v);
        Err(format!(
            "passes too close to the vertex at ({:.6}, {:.6}) to be cut cleanly (move it by a little more than {:.3e})",
            pv[0], pv[1], x.etol
        ))
    }

    /// Whether `v` may move to `to`: a plain interior vertex (no crease at it), within its
    /// star, keeping the faces around it well shaped, and allowed by the filter.
    fn may_move(&self, v: VertexId, to: P2, moves: &mut dyn MoveFilter) -> bool {
        if self.is_boundary_vertex(v)
            || self
                .outgoing(v)
                .any(|h| self.edge_kind(h.edge()).is_crease())
        {
            return false;
        }
        let before = self.star_min_angle(v, self.uv(v));
        let after = self.star_min_angle(v, to);
        after >= 0.6 * before.min(30f64.to_radians())
            && self.check_move(v, to).is_ok()
            && moves.allow_move(self, v, to)
    }

    /// Moves `v` to `to` when [`Mesh::may_move`] agrees and `to` is within the move tolerance;
    /// true when `v` is now there.
    fn snap_onto(
        &mut self,
        v: VertexId,
        to: P2,
        mrel: f64,
        moves: &mut dyn MoveFilter,
        tr: &mut Transfer,
    ) -> bool {
        let d = dist(self.uv(v), to);
        let scale = self.vertex_scale(v);
        if d <= 1e-12 * scale {
            return true;
        }
        if d > mrel * scale || !self.may_move(v, to, moves) {
            return false;
        }
        match self.move_vertex(v, to) {
            Ok(t) => {
                tr.extend(t);
                true
            }
            Err(_) => false,
        }
    }

    /// For a fold end that is not at a vertex: the nearest corner of its face (or edge) moved
    /// onto it, when one (other than `keep`) is within the move tolerance and may move.
    fn move_to_end(
        &mut self,
        loc: Location,
        p: P2,
        keep: Option<VertexId>,
        mrel: f64,
        moves: &mut dyn MoveFilter,
        tr: &mut Transfer,
    ) -> Option<VertexId> {
        let corners: Vec<VertexId> = match loc {
            Location::Vertex(_) => return None,
            Location::Edge(e, _) => self.edge_vertices(e).to_vec(),
            Location::Face(f, _) => self.face_vertices(f).to_vec(),
        };
        let mut by_distance: Vec<(f64, VertexId)> = corners
            .into_iter()
            .filter(|&v| Some(v) != keep)
            .map(|v| (dist(self.uv(v), p), v))
            .collect();
        by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_distance
            .into_iter()
            .find(|&(_, v)| self.snap_onto(v, p, mrel, moves, tr))
            .map(|(_, v)| v)
    }
}

fn zero_length(p: P2, q: P2, tol: f64) -> MeshError {
    MeshError::ZeroLength {
        x0: p[0],
        y0: p[1],
        x1: q[0],
        y1: q[1],
        tol,
    }
}

/// The crease a walk made: its edges in order, and the vertices along it (one more).
struct Chain {
    edges: Vec<EdgeId>,
    vertices: Vec<VertexId>,
}

/// The straight line of a walk, from `a` (s = 0) to `b` (s = 1).
#[derive(Copy, Clone)]
struct Line {
    a: P2,
    b: P2,
    /// `b - a`.
    d: P2,
    /// The length of `d`.
    len: f64,
}

impl Line {
    fn new(a: P2, b: P2) -> Line {
        let d = sub(b, a);
        Line {
            a,
            b,
            d,
            len: norm(d),
        }
    }

    /// The parameter of the foot of `x` on the line.
    fn s(&self, x: P2) -> f64 {
        dot(sub(x, self.a), self.d) / (self.len * self.len)
    }

    /// Whether `x` lies strictly between the parameter `s` and the end: a vertex past the end
    /// would make the crease turn back to it.
    fn ahead(&self, s: f64, x: P2) -> bool {
        let sx = self.s(x);
        sx > s + 1e-9 && sx < 1.0
    }

    /// The distance of `x` from the line.
    fn off(&self, x: P2) -> f64 {
        (cross(self.d, sub(x, self.a)) / self.len).abs()
    }

    /// The foot of `x` on the line, kept strictly inside the segment.
    fn foot(&self, x: P2) -> P2 {
        lerp(self.a, self.b, self.s(x).clamp(1e-9, 1.0 - 1e-9))
    }
}

/// What a walk knows throughout: the line, its end vertex, the tolerances, the move filter
/// and the record of mutations.
struct Walk<'a> {
    line: Line,
    end: VertexId,
    snap: f64,
    mrel: f64,
    moves: &'a mut dyn MoveFilter,
    tr: &'a mut Transfer,
}

/// The vertex a walk has reached: where it is, its parameter on the line and its snap
/// tolerance.
struct Here {
    v: VertexId,
    p: P2,
    s: f64,
    tol: f64,
}

/// The edge opposite the walk's vertex in the face it enters, and where the line crosses it.
struct Crossing {
    /// The crossed edge, from corner a to corner b.
    opp: HalfedgeId,
    /// Corner a.
    va: VertexId,
    /// The crossing's parameter from a to b.
    u: f64,
    /// The crossed edge's length.
    elen: f64,
    /// The snap distance along the crossed edge.
    etol: f64,
    /// From the walk's vertex to corner a.
    to_a: HalfedgeId,
    /// From the walk's vertex to corner b.
    to_b: HalfedgeId,
}
