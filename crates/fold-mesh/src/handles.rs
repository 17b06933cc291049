//! Copy handles into the mesh's arrays.
//!
//! Mutations only ever append elements (splits) or rewire existing ones (flips), so a handle
//! stays valid across every operation: after a split it names one of the pieces (documented per
//! operation), never a different, unrelated element.

use std::fmt;

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident, $prefix:literal) => {
        $(#[$doc])*
        #[derive(Copy, Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
        pub struct $name(pub u32);

        impl $name {
            /// The index into the mesh's arrays.
            #[inline]
            pub fn idx(self) -> usize {
                self.0 as usize
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, concat!($prefix, "{}"), self.0)
            }
        }
    };
}

handle!(
    /// A vertex of the sheet.
    VertexId,
    "v"
);
handle!(
    /// An undirected edge; its two half-edges are `2e` and `2e + 1`.
    EdgeId,
    "e"
);
handle!(
    /// A triangle of the sheet.
    FaceId,
    "f"
);
handle!(
    /// A directed half-edge. `h ^ 1` is its twin.
    HalfedgeId,
    "h"
);
handle!(
    /// The fold that made a crease edge (one per `insert_segment` call, or per FOLD crease line).
    FoldId,
    "fold"
);

impl HalfedgeId {
    /// The opposite half-edge of the same edge.
    #[inline]
    pub fn twin(self) -> HalfedgeId {
        HalfedgeId(self.0 ^ 1)
    }

    /// The undirected edge this half-edge belongs to.
    #[inline]
    pub fn edge(self) -> EdgeId {
        EdgeId(self.0 >> 1)
    }
}

impl EdgeId {
    /// The edge's first half-edge (the one stored as `2e`).
    #[inline]
    pub fn halfedge(self) -> HalfedgeId {
        HalfedgeId(self.0 << 1)
    }
}
