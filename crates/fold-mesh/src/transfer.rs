//! What a mutation did, so that per-vertex and per-edge attributes can follow the surgery
//! (geometry-central's split callbacks, Rabbit Ear's remap tables).

use crate::{EdgeId, FaceId, VertexId};

/// A vertex created (or moved) by a mutation, as a weighted combination of vertices as they
/// were before it. Weights are barycentric in material space and sum to one; apply the same
/// weights to world positions or velocities. A moved vertex may be one of its own sources.
#[derive(Clone, Debug, PartialEq)]
pub struct NewVertex {
    /// The new vertex.
    pub vertex: VertexId,
    /// `(source, weight)` pairs: two for an edge split, three for a face split.
    pub from: Vec<(VertexId, f64)>,
}

/// The record of one or more mutations, in the order they happened.
///
/// Sources of a [`NewVertex`] may be vertices created earlier in the same record: process
/// `new_vertices` in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Transfer {
    /// Created vertices, and moved ones (which keep their handle), in the order it happened.
    pub new_vertices: Vec<NewVertex>,
    /// Vertices that moved in material space (a fold line snapping a near vertex onto
    /// itself); each also has its entry in `new_vertices`. Every edge at such a vertex has a
    /// new length and, for a simulation, a new hinge.
    pub moved_vertices: Vec<VertexId>,
    /// `(old, new)`: edge `old` was split; it keeps the piece at its first vertex and `new` is
    /// the other piece. Both inherit the old edge's kind and (for a simulation) its rest angle.
    pub split_edges: Vec<(EdgeId, EdgeId)>,
    /// Edges created inside a face (by a split): they lie flat within an old triangle.
    pub new_edges: Vec<EdgeId>,
    /// Edges that were flipped: each now joins two other vertices, so its hinge is new.
    pub flipped_edges: Vec<EdgeId>,
    /// Faces created by splits. Old faces keep their handle and shrink to one piece.
    pub new_faces: Vec<FaceId>,
}

impl Transfer {
    /// Appends another record after this one.
    pub fn extend(&mut self, other: Transfer) {
        self.new_vertices.extend(other.new_vertices);
        self.moved_vertices.extend(other.moved_vertices);
        self.split_edges.extend(other.split_edges);
        self.new_edges.extend(other.new_edges);
        self.flipped_edges.extend(other.flipped_edges);
        self.new_faces.extend(other.new_faces);
    }

    /// Carries a per-vertex attribute (positions, velocities, …) across the recorded surgery:
    /// `values` held one entry per old vertex; afterwards it holds one per vertex (moved
    /// vertices are overwritten in place).
    ///
    /// `lerp(acc, x, w)` must return `acc + w·x` for the attribute's type.
    pub fn apply_to_vertices<T: Clone>(
        &self,
        values: &mut Vec<T>,
        zero: T,
        lerp: impl Fn(&T, &T, f64) -> T,
    ) {
        for nv in &self.new_vertices {
            let mut acc = zero.clone();
            for &(src, w) in &nv.from {
                acc = lerp(&acc, &values[src.idx()], w);
            }
            if nv.vertex.idx() == values.len() {
                values.push(acc);
            } else {
                values[nv.vertex.idx()] = acc;
            }
        }
    }
}
