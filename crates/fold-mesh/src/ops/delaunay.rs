//! Constrained Delaunay flips in material space: after an insertion, plain edges are flipped
//! until every one is locally Delaunay, so folds leave no slivers. Creases and the boundary are
//! constraints and never flip.

use crate::geom::angle_at;
use crate::{EdgeId, Mesh};

/// Decides whether a flip that Delaunay wants may happen. A simulation of curved paper vetoes
/// flips whose quadrilateral is not planar in 3D, because a flip there changes the rest metric.
pub trait FlipFilter {
    /// May `e` be flipped?
    fn allow(&mut self, mesh: &Mesh, e: EdgeId) -> bool;
}

impl<F: FnMut(&Mesh, EdgeId) -> bool> FlipFilter for F {
    fn allow(&mut self, mesh: &Mesh, e: EdgeId) -> bool {
        self(mesh, e)
    }
}

/// A filter that allows every flip.
pub(crate) struct AllowAll;

impl FlipFilter for AllowAll {
    fn allow(&mut self, _: &Mesh, _: EdgeId) -> bool {
        true
    }
}

impl Mesh {
    /// True when plain interior edge `e` violates the Delaunay condition: the angles opposite
    /// it sum to more than π (with a small margin, so co-circular quads do not flip back and
    /// forth).
    pub fn wants_flip(&self, e: EdgeId) -> bool {
        if self.is_boundary_edge(e) || !matches!(self.edge_kind(e), crate::EdgeKind::Plain) {
            return false;
        }
        let h = e.halfedge();
        let ht = h.twin();
        let (a, b) = (self.uv(self.origin(h)), self.uv(self.head(h)));
        let c = self.uv(self.origin(self.next(self.next(h))));
        let d = self.uv(self.origin(self.next(self.next(ht))));
        angle_at(a, c, b) + angle_at(b, d, a) > std::f64::consts::PI + 1e-9
    }

    /// Flips plain edges, starting from `seeds` and spreading to the neighbours of each flip,
    /// until all reached edges are locally Delaunay or the filter refuses. Returns the flipped
    /// edges in order. The work is proportional to the edges reached, not the mesh.
    pub fn make_delaunay(
        &mut self,
        seeds: impl IntoIterator<Item = EdgeId>,
        filter: &mut dyn FlipFilter,
    ) -> Vec<EdgeId> {
        let mut stack: Vec<EdgeId> = seeds.into_iter().collect();
        let mut flipped = Vec::new();
        // Lawson's flips terminate; the cap only guards against rounding pathologies.
        let mut budget = 50 * (stack.len() + 16);
        while let Some(e) = stack.pop() {
            if budget == 0 {
                break;
            }
            budget -= 1;
            if !self.wants_flip(e) || !self.can_flip(e) || !filter.allow(self, e) {
                continue;
            }
            self.flip(e).expect("can_flip checked");
            flipped.push(e);
            let h = e.halfedge();
            for x in [h, h.twin()] {
                let n1 = self.next(x);
                stack.push(n1.edge());
                stack.push(self.next(n1).edge());
            }
        }
        flipped
    }

    /// Makes the whole mesh constrained-Delaunay (used when building sheets).
    pub fn make_delaunay_all(&mut self) -> Vec<EdgeId> {
        let all: Vec<EdgeId> = self.edges().collect();
        self.make_delaunay(all, &mut AllowAll)
    }
}
