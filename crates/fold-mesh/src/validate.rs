//! Every invariant of a sheet mesh, checked in one place (the geometry-central
//! `validateConnectivity()` model): tests call it after each operation.

use std::collections::HashSet;

use crate::mesh::NONE;
use crate::{EdgeKind, FaceId, HalfedgeId, Mesh, VertexId};

/// Tolerances for [`Mesh::validate_with`].
#[derive(Copy, Clone, Debug)]
pub struct ValidateOptions {
    /// A face whose area is below `min_area_rel × (its longest edge)²` is a sliver error.
    pub min_area_rel: f64,
    /// Relative tolerance on the sum of face areas against the sheet's area.
    pub area_rel_tol: f64,
}

impl Default for ValidateOptions {
    fn default() -> Self {
        ValidateOptions {
            min_area_rel: 1e-9,
            area_rel_tol: 1e-9,
        }
    }
}

impl Mesh {
    /// Checks every invariant with default tolerances; see [`Mesh::validate_with`].
    ///
    /// # Errors
    /// A message naming the first broken invariant and the element where it breaks.
    pub fn validate(&self) -> Result<(), String> {
        self.validate_with(&ValidateOptions::default())
    }

    /// Checks every invariant: twin/next/origin consistency, every face a triangle, a single
    /// fan per vertex (manifold with boundary), no duplicate edges, edge kinds that agree with
    /// the boundary, counter-clockwise faces above a minimum area, face areas summing to the
    /// sheet's area and to the area inside the boundary loops, boundary loops closed.
    ///
    /// # Errors
    /// A message naming the first broken invariant and the element where it breaks.
    pub fn validate_with(&self, opts: &ValidateOptions) -> Result<(), String> {
        let nh = self.he_origin.len();
        let nv = self.uv.len();
        let nf = self.f_he.len();
        if self.he_next.len() != nh || self.he_face.len() != nh || nh != 2 * self.e_kind.len() {
            return Err("array lengths disagree".into());
        }
        if self.v_he.len() != nv {
            return Err("vertex arrays disagree".into());
        }
        for (v, p) in self.uv.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(format!("vertex {v} has non-finite coordinates {p:?}"));
            }
        }
        for h in 0..nh {
            let hh = HalfedgeId(h as u32);
            let n = self.he_next[h];
            if n.idx() >= nh {
                return Err(format!("{hh}: next out of range"));
            }
            if self.he_origin[h].idx() >= nv {
                return Err(format!("{hh}: origin out of range"));
            }
            if self.origin(n) != self.head(hh) {
                return Err(format!("{hh}: next does not start where it ends"));
            }
            if self.he_face[h] != NONE && self.he_face[h] as usize >= nf {
                return Err(format!("{hh}: face out of range"));
            }
            if self.he_face[h] != self.he_face[n.idx()] {
                return Err(format!("{hh}: next lies in another face"));
            }
            if self.origin(hh) == self.head(hh) {
                return Err(format!("{hh}: a loop edge"));
            }
            if self.he_face[h] == NONE && self.he_face[h ^ 1] == NONE {
                return Err(format!("{}: both sides are boundary", hh.edge()));
            }
        }
        for f in 0..nf {
            let ff = FaceId(f as u32);
            let h0 = self.f_he[f];
            if self.he_face[h0.idx()] != f as u32 {
                return Err(format!("{ff}: its half-edge belongs elsewhere"));
            }
            let h1 = self.next(h0);
            let h2 = self.next(h1);
            if self.next(h2) != h0 {
                return Err(format!("{ff}: not a triangle"));
            }
        }
        // Face half-edge counts: every face-side half-edge is reached from its face.
        let mut per_face = vec![0u8; nf];
        for h in 0..nh {
            if self.he_face[h] != NONE {
                per_face[self.he_face[h] as usize] += 1;
            }
        }
        if let Some(f) = per_face.iter().position(|&c| c != 3) {
            return Err(format!("f{f}: has {} half-edges", per_face[f]));
        }
        // Manifold: one fan per vertex, at most one boundary gap.
        let mut total = vec![0usize; nv];
        for o in &self.he_origin {
            total[o.idx()] += 1;
        }
        for (v, &count) in total.iter().enumerate() {
            let vv = VertexId(v as u32);
            let h = self.v_he[v];
            if h.idx() >= nh || self.origin(h) != vv {
                return Err(format!("{vv}: its half-edge starts elsewhere"));
            }
            let fan: Vec<HalfedgeId> = self.outgoing(vv).collect();
            if fan.len() != count {
                return Err(format!(
                    "{vv}: non-manifold ({} of {count} outgoing half-edges in its fan)",
                    fan.len()
                ));
            }
            let bnd = fan.iter().filter(|h| self.he_face[h.idx()] == NONE).count();
            if bnd > 1 {
                return Err(format!("{vv}: {bnd} boundary gaps (bow-tie)"));
            }
            let mut heads = HashSet::new();
            for &o in &fan {
                if !heads.insert(self.head(o)) {
                    return Err(format!("{vv}: two edges to {}", self.head(o)));
                }
            }
        }
        for (e, kind) in self.e_kind.iter().enumerate() {
            let ee = crate::EdgeId(e as u32);
            let b = self.is_boundary_edge(ee);
            match kind {
                EdgeKind::Boundary if !b => {
                    return Err(format!("{ee}: marked boundary but interior"))
                }
                EdgeKind::Plain | EdgeKind::Crease(_) if b => {
                    return Err(format!("{ee}: on the boundary but marked {kind:?}"))
                }
                _ => {}
            }
        }
        // Geometry: counter-clockwise, no slivers, area kept.
        let mut sum = 0.0;
        for f in self.faces() {
            let a = self.face_area(f);
            let longest = self
                .face_halfedges(f)
                .iter()
                .map(|h| self.edge_length(h.edge()))
                .fold(0.0, f64::max);
            if a <= opts.min_area_rel * longest * longest {
                return Err(format!(
                    "{f}: area {a:e} is not above {:e} (clockwise or sliver), vertices {:?}",
                    opts.min_area_rel * longest * longest,
                    self.face_vertices(f)
                ));
            }
            sum += a;
        }
        let tol = opts.area_rel_tol * self.area.abs().max(f64::MIN_POSITIVE);
        if (sum - self.area).abs() > tol {
            return Err(format!(
                "face areas sum to {sum}, the sheet's area is {}",
                self.area
            ));
        }
        let ba = self.boundary_area();
        if (sum - ba).abs() > tol {
            return Err(format!(
                "face areas sum to {sum}, the boundary encloses {ba}"
            ));
        }
        // Boundary loops: closed, and every boundary half-edge in one of the recorded loops.
        let mut in_loops = 0usize;
        for &s in &self.boundary_loops {
            if self.he_face[s.idx()] != NONE {
                return Err(format!("boundary loop start {s} has a face"));
            }
            let mut c = s;
            let mut n = 0;
            loop {
                n += 1;
                if n > nh {
                    return Err(format!("boundary loop from {s} does not close"));
                }
                c = self.next(c);
                if c == s {
                    break;
                }
            }
            in_loops += n;
        }
        let nb = self.he_face.iter().filter(|&&f| f == NONE).count();
        if nb != in_loops {
            return Err(format!(
                "{nb} boundary half-edges, but the recorded loops hold {in_loops}"
            ));
        }
        if self.locate_hint.idx() >= nf {
            return Err("location hint out of range".into());
        }
        Ok(())
    }
}
