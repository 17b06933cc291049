//! Broad phase: which pairs of primitives can come within reach of each other during a
//! motion, from bounding-volume hierarchies (parry's [`Bvh`]) over the faces and edges.
//!
//! Each primitive's box bounds its vertices at both ends of a straight motion (so every
//! point in between), inflated by half the barrier's reach. Boxes are refitted in place
//! between queries (a tree's topology is built once, and again after
//! [`BroadPhase::rebuild`]), and overlapping leaves are found by traversing two trees at
//! once (vertices against faces, edges against edges): `O(n log n)` for `n` primitives when
//! boxes overlap only locally.

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::bounding_volume::BoundingVolume;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode, BvhWorkspace};

use crate::Vec3;

/// The two trees and the boxes last fitted.
#[derive(Clone, Default)]
pub struct BroadPhase {
    faces: Option<Bvh>,
    edges: Option<Bvh>,
    vertices: Option<Bvh>,
    workspace: BvhWorkspace,
    face_boxes: Vec<Aabb>,
    edge_boxes: Vec<Aabb>,
    vertex_boxes: Vec<Aabb>,
    vertex_ids: Vec<usize>,
    /// Each vertex's bounds over the motion.
    lo: Vec<Vec3>,
    hi: Vec<Vec3>,
}

/// Candidate pairs, each sorted (vertex, face) and (edge, edge) with the first edge the lower.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Candidates {
    /// Vertex against face.
    pub point_triangle: Vec<(usize, usize)>,
    /// Edge against edge (first < second).
    pub edge_edge: Vec<(usize, usize)>,
}

impl Candidates {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.point_triangle.len() + self.edge_edge.len()
    }
    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The box of `verts`, from each vertex's swept bounds, inflated by `inflate`.
fn swept_box(verts: &[usize], lo: &[Vec3], hi: &[Vec3], inflate: f64) -> Aabb {
    let (mut l, mut h) = (lo[verts[0]], hi[verts[0]]);
    for &v in &verts[1..] {
        l = l.inf(&lo[v]);
        h = h.sup(&hi[v]);
    }
    Aabb::new(
        Vector::new(l.x - inflate, l.y - inflate, l.z - inflate),
        Vector::new(h.x + inflate, h.y + inflate, h.z + inflate),
    )
}

impl BroadPhase {
    /// An empty broad phase (trees are built on the first query).
    pub fn new() -> BroadPhase {
        BroadPhase::default()
    }

    /// Forgets the trees' layout: the next query builds them anew for the current boxes.
    pub fn rebuild(&mut self) {
        self.faces = None;
        self.edges = None;
        self.vertices = None;
    }

    /// Pairs whose primitives' swept boxes overlap over the motion from `x0` to `x1`, each
    /// box inflated by `reach / 2` (so two primitives closer than `reach` at some point of
    /// the motion always overlap). Pairs that share a vertex are left out; `keep` filters
    /// the rest (point–triangle, edge–edge).
    pub fn candidates(
        &mut self,
        faces: &[[usize; 3]],
        edges: &[[usize; 2]],
        x0: &[Vec3],
        x1: &[Vec3],
        reach: f64,
        keep: impl FnMut(Pair) -> bool,
    ) -> Candidates {
        let lo: Vec<Vec3> = x0.iter().zip(x1).map(|(a, b)| a.inf(b)).collect();
        let hi: Vec<Vec3> = x0.iter().zip(x1).map(|(a, b)| a.sup(b)).collect();
        self.candidates_within(faces, edges, &lo, &hi, reach, keep)
    }

    /// As [`BroadPhase::candidates`] for vertices anywhere in the boxes `lo`–`hi` (one per
    /// vertex).
    pub fn candidates_within(
        &mut self,
        faces: &[[usize; 3]],
        edges: &[[usize; 2]],
        lo: &[Vec3],
        hi: &[Vec3],
        reach: f64,
        mut keep: impl FnMut(Pair) -> bool,
    ) -> Candidates {
        let r = 0.5 * reach;
        self.lo.clear();
        self.lo.extend_from_slice(lo);
        self.hi.clear();
        self.hi.extend_from_slice(hi);
        let (lo, hi) = (&self.lo, &self.hi);
        self.face_boxes.clear();
        self.face_boxes
            .extend(faces.iter().map(|f| swept_box(f, lo, hi, r)));
        self.edge_boxes.clear();
        self.edge_boxes
            .extend(edges.iter().map(|e| swept_box(e, lo, hi, r)));
        // Vertices of faces only (a vertex outside every face touches nothing), indexed by
        // their position in `self.vertex_ids`.
        let mut used = vec![false; lo.len()];
        for f in faces {
            for &v in f {
                used[v] = true;
            }
        }
        self.vertex_ids.clear();
        self.vertex_ids.extend((0..lo.len()).filter(|&v| used[v]));
        self.vertex_boxes.clear();
        let ids = &self.vertex_ids;
        self.vertex_boxes
            .extend(ids.iter().map(|&v| swept_box(&[v], lo, hi, r)));
        refit(&mut self.faces, &self.face_boxes, &mut self.workspace);
        refit(&mut self.edges, &self.edge_boxes, &mut self.workspace);
        refit(&mut self.vertices, &self.vertex_boxes, &mut self.workspace);
        let mut out = Candidates::default();
        let (vt, ft, et) = (
            self.vertices.as_ref().expect("fitted"),
            self.faces.as_ref().expect("fitted"),
            self.edges.as_ref().expect("fitted"),
        );
        let overlap = |a: &BvhNode, b: &BvhNode| a.intersects(b);
        for (i, f) in vt.leaf_pairs(ft, overlap) {
            let (v, f) = (self.vertex_ids[i as usize], f as usize);
            let (vb, fb) = (&self.vertex_boxes[i as usize], &self.face_boxes[f]);
            if vb.intersects(fb)
                && !faces[f].contains(&v)
                && keep(Pair::PointTriangle { vertex: v, face: f })
            {
                out.point_triangle.push((v, f));
            }
        }
        // The tree against itself visits each overlapping pair of leaves once.
        let edge_boxes = &self.edge_boxes;
        et.traverse_bvtt_single_tree::<false>(&mut self.workspace, &mut |a, b| {
            let (a, b) = (a.min(b) as usize, a.max(b) as usize);
            if a == b || !edge_boxes[a].intersects(&edge_boxes[b]) {
                return;
            }
            let (ea, eb) = (edges[a], edges[b]);
            let shared = ea.iter().any(|v| eb.contains(v));
            if !shared && keep(Pair::EdgeEdge { a, b }) {
                out.edge_edge.push((a, b));
            }
        });
        // Traversal order depends on the trees: sorting makes the sums that follow, and so
        // every result, independent of it.
        out.point_triangle.sort_unstable();
        out.edge_edge.sort_unstable();
        out.edge_edge.dedup();
        out
    }
}

/// One candidate pair, by primitive index.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pair {
    /// Vertex against face.
    PointTriangle {
        /// The vertex.
        vertex: usize,
        /// The face.
        face: usize,
    },
    /// Edge against edge.
    EdgeEdge {
        /// The first edge.
        a: usize,
        /// The second edge.
        b: usize,
    },
}

impl BroadPhase {
    /// Edge–face pairs whose boxes overlapped at the last [`BroadPhase::candidates`] query
    /// (`(edge, face)`, sorted; pairs sharing a vertex included): where to look for an edge
    /// that passes through a face.
    pub fn edge_face_overlaps(&self) -> Vec<(usize, usize)> {
        let (Some(et), Some(ft)) = (&self.edges, &self.faces) else {
            return Vec::new();
        };
        let mut out: Vec<(usize, usize)> = et
            .leaf_pairs(ft, |a: &BvhNode, b: &BvhNode| a.intersects(b))
            .map(|(e, f)| (e as usize, f as usize))
            .filter(|&(e, f)| self.edge_boxes[e].intersects(&self.face_boxes[f]))
            .collect();
        out.sort_unstable();
        out
    }
}

fn refit(tree: &mut Option<Bvh>, boxes: &[Aabb], ws: &mut BvhWorkspace) {
    match tree {
        Some(t) if t.leaf_count() as usize == boxes.len() => {
            for (i, b) in boxes.iter().enumerate() {
                t.insert_or_update_partially(*b, i as u32, 0.0);
            }
            t.refit(ws);
        }
        _ => *tree = Some(Bvh::from_leaves(BvhBuildStrategy::Binned, boxes)),
    }
}
