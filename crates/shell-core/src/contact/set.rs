//! The contact pairs of one sheet: its primitives, the candidates of the current motion, and
//! their energy, derivatives and collision-free step.

use std::collections::BTreeSet;

use super::barrier::{pair_energy, Barrier, GapLaw, Mollifier};
use super::broad::{BroadPhase, Candidates, Pair};
use super::ccd::{time_of_impact, PairShape};
use super::distance::{edge_edge_type, point_triangle_type, squared_distance, DistanceType};
use super::friction::FrictionPair;
use super::params::{ContactMethod, ContactParams};
use super::penalty::Penalty;
use crate::energy::{Mat12, Vec12};
use crate::{Hessian, Material, ShellModel, Vec3};

/// Two primitives closer than the paper's thickness (or crossing) where none may be.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{pair} are {distance:.3e} m apart, closer than the paper's thickness {thickness:.3e} m (the sheet intersects itself)")]
pub struct Intersection {
    /// The pair, in words (vertex and face, or two edges, with their vertices).
    pub pair: String,
    /// Their distance (m).
    pub distance: f64,
    /// The thickness (m).
    pub thickness: f64,
}

/// What one evaluation of the contact energy found.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct ContactEval {
    /// The barrier energy (J).
    pub energy: f64,
    /// The friction dissipation potential of the lagged friction pairs (J).
    pub friction: f64,
    /// Pairs within the barrier's reach.
    pub active: usize,
    /// The smallest gap (distance minus thickness) among the candidates (m); `+∞` without
    /// candidates.
    pub min_gap: f64,
}

/// Seconds spent by part.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct ContactTimes {
    /// Broad phase (box fitting and tree queries).
    pub broad: f64,
    /// Barrier energies, gradients, Hessians.
    pub barrier: f64,
    /// Continuous collision detection.
    pub ccd: f64,
}

/// The sheet's primitives and the current candidate pairs.
#[derive(Clone)]
pub struct ContactSet {
    params: ContactParams,
    barrier: Barrier,
    /// The law pairs' energies follow: the barrier, or the penalty baseline.
    law: Law,
    faces: Vec<[usize; 3]>,
    edges: Vec<[usize; 2]>,
    rest: Vec<Vec3>,
    /// Pairs left out because a cut brought them within the thickness
    /// ([`ContactSet::exempt_close_pairs`]).
    exempt: BTreeSet<Pair>,
    broad: BroadPhase,
    /// Pairs whose primitives come within reach for some positions inside `cover` (a box per
    /// vertex): every motion inside it takes its candidates from these, without a tree query.
    cached: Candidates,
    cover: Option<Cover>,
    tree_queries: usize,
    candidates: Candidates,
    /// Time spent so far, by part.
    pub times: ContactTimes,
    /// The last positions known to be free of crossings.
    verified: Vec<Vec3>,
    /// Friction coefficient μ.
    mu: f64,
    /// Friction pairs lagged at the start of the sub-step, and their slip scale `ε` (m).
    friction: Vec<FrictionPair>,
    slip_scale: f64,
}

impl ContactSet {
    /// The primitives of `model`'s faces, with the barrier of `params` for `material`.
    ///
    /// # Errors
    /// A message naming a bad parameter.
    pub fn new(model: &ShellModel, params: &ContactParams) -> Result<ContactSet, String> {
        let barrier = params.barrier(model.material())?;
        let faces = model.faces().to_vec();
        let mut edges = BTreeSet::new();
        for f in &faces {
            for i in 0..3 {
                let (a, b) = (f[i], f[(i + 1) % 3]);
                edges.insert([a.min(b), a.max(b)]);
            }
        }
        let law = match params.method {
            ContactMethod::Barrier => Law::Barrier(barrier),
            ContactMethod::Penalty => Law::Penalty(Penalty::matching(&barrier)),
        };
        Ok(ContactSet {
            params: *params,
            barrier,
            law,
            faces,
            edges: edges.into_iter().collect(),
            rest: model.rest_positions().to_vec(),
            exempt: BTreeSet::new(),
            broad: BroadPhase::new(),
            cached: Candidates::default(),
            cover: None,
            tree_queries: 0,
            candidates: Candidates::default(),
            times: ContactTimes::default(),
            verified: Vec::new(),
            mu: params.friction_for(model.material()),
            friction: Vec::new(),
            slip_scale: 0.0,
        })
    }

    /// The options it was built with.
    pub fn params(&self) -> &ContactParams {
        &self.params
    }

    /// Records `x` as free of crossings (a state the solver reached through collision-free
    /// steps).
    pub fn set_verified(&mut self, x: &[Vec3]) {
        self.verified.clear();
        self.verified.extend_from_slice(x);
    }

    /// True when `x` is, bit for bit, the last state recorded by
    /// [`ContactSet::set_verified`].
    pub fn is_verified(&self, x: &[Vec3]) -> bool {
        self.verified.len() == x.len()
            && self
                .verified
                .iter()
                .zip(x)
                .all(|(a, b)| (0..3).all(|k| a[k].to_bits() == b[k].to_bits()))
    }

    /// The barrier in use.
    pub fn barrier(&self) -> &Barrier {
        &self.barrier
    }

    /// The number of vertices of the mesh this set was made for.
    pub fn n_vertices(&self) -> usize {
        self.rest.len()
    }

    /// True when this set was built for `model`'s faces.
    pub fn matches(&self, model: &ShellModel) -> bool {
        self.faces == model.faces() && self.rest.len() == model.n_vertices()
    }

    /// How many [`ContactSet::update`] calls queried the trees (the others took their
    /// candidates from a cover).
    pub fn tree_queries(&self) -> usize {
        self.tree_queries
    }

    /// The current candidates.
    pub fn candidates(&self) -> &Candidates {
        &self.candidates
    }

    /// Forgets the trees' layout: the next [`ContactSet::update`] builds them anew (once per
    /// step, as a folding sheet changes shape too much for refitting alone to stay tight).
    pub fn rebuild_trees(&mut self) {
        self.broad.rebuild();
    }

    /// Finds the pairs that can come within reach during the straight motion `x0 → x1`:
    /// those whose swept boxes overlap and whose distance at `x0`, less the most the motion
    /// can shorten it (the additive-CCD bound), is below the reach.
    ///
    /// Pairs within reach in the flat sheet (neighbours that share no vertex, or the two
    /// sides of a cut) are left out: the membrane, not contact, keeps those apart.
    ///
    /// The trees are queried for a cover of the motion (each vertex's box over it grown by
    /// the reach), and the pairs found there serve every later motion that stays inside it,
    /// each filtered as above: the candidates are the same as a fresh query's, in the same
    /// order. A sub-step's first query covers twice the predicted motion, and its Newton
    /// iterations mostly stay inside, so the trees are queried about once per sub-step
    /// rather than once per iteration.
    pub fn update(&mut self, x0: &[Vec3], x1: &[Vec3]) {
        let t0 = std::time::Instant::now();
        let reach = self.barrier.reach();
        if !self.cover.as_ref().is_some_and(|c| c.contains(x0, x1)) {
            let cover = Cover::around(x0, x1, reach);
            let (faces, edges, rest) = (&self.faces, &self.edges, &self.rest);
            let exempt = &self.exempt;
            self.cached =
                self.broad
                    .candidates_within(faces, edges, &cover.lo, &cover.hi, reach, |pair| {
                        let v = pair_vertices(faces, edges, pair);
                        shape_of(pair).distance(&v.map(|i| rest[i])) >= reach
                            && !exempt.contains(&pair)
                    });
            self.cover = Some(cover);
            self.tree_queries += 1;
        }
        let (faces, edges) = (&self.faces, &self.edges);
        let within = |pair: Pair| {
            let shape = shape_of(pair);
            let v = pair_vertices(faces, edges, pair);
            let a = v.map(|i| x0[i]);
            let d = v.map(|i| x1[i] - x0[i]);
            swept_boxes_meet(shape, &v, x0, x1, reach)
                && shape.distance(&a) - shape.max_approach(&d) < reach
        };
        let c = &self.cached;
        self.candidates = Candidates {
            point_triangle: c
                .point_triangle
                .iter()
                .copied()
                .filter(|&(vertex, face)| within(Pair::PointTriangle { vertex, face }))
                .collect(),
            edge_edge: c
                .edge_edge
                .iter()
                .copied()
                .filter(|&(a, b)| within(Pair::EdgeEdge { a, b }))
                .collect(),
        };
        self.times.broad += t0.elapsed().as_secs_f64();
    }

    /// Leaves out, for as long as this set lives (one topology), every pair closer than the
    /// thickness at `x` that has a vertex numbered `first_new` or higher; returns how many.
    /// For the first state after a cut only, with `first_new` the vertex count before it:
    /// the state before was free of such pairs and the cut carried the shape over, so these
    /// are pairs of the cut's new vertices beside a sharp crease folded towards 180°, whose
    /// two sides are closer than `t` within about `t / δ` of it (δ = 180° − its angle);
    /// there the hinge, not contact, holds them apart. Pairs of old vertices only, and an
    /// edge through a face, are still found by [`ContactSet::intersection`].
    pub fn exempt_close_pairs(&mut self, x: &[Vec3], first_new: usize) -> usize {
        self.update(x, x);
        let t = self.barrier.thickness;
        let close: Vec<Pair> = self
            .pairs()
            .filter(|&p| {
                let v = self.pair_vertices(p);
                v.iter().any(|&i| i >= first_new) && pair_distance(p, &v.map(|i| x[i])) <= t
            })
            .collect();
        let n = close.len();
        if n > 0 {
            self.exempt.extend(close);
            // The cover's pairs were filtered without them.
            self.cover = None;
            self.update(x, x);
        }
        n
    }

    fn pairs(&self) -> impl Iterator<Item = Pair> + '_ {
        let c = &self.candidates;
        c.point_triangle
            .iter()
            .map(|&(vertex, face)| Pair::PointTriangle { vertex, face })
            .chain(c.edge_edge.iter().map(|&(a, b)| Pair::EdgeEdge { a, b }))
    }

    /// The four vertices of a pair (vertex order of [`super::distance`]).
    pub fn pair_vertices(&self, pair: Pair) -> [usize; 4] {
        pair_vertices(&self.faces, &self.edges, pair)
    }

    /// Vertex couplings (`a < b`) of the candidates that come within `limit` of each other
    /// at `x` or at `y` (the pairs likely to be active in a step between them) and of the
    /// friction pairs: what a sparse Hessian needs room for.
    pub fn couplings(&self, x: &[Vec3], y: &[Vec3], limit: f64) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut couple = |v: [usize; 4]| {
            for i in 0..4 {
                for j in i + 1..4 {
                    out.push((v[i].min(v[j]), v[i].max(v[j])));
                }
            }
        };
        for pair in self.pairs() {
            let v = self.pair_vertices(pair);
            let near = |p: &[Vec3]| pair_distance(pair, &v.map(|i| p[i])) < limit;
            if near(x) || near(y) {
                couple(v);
            }
        }
        for f in &self.friction {
            couple(f.vertices);
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The barrier energy of the candidates at `x`, and the friction potential of the
    /// lagged friction pairs. With `hessian` `Some`, each active pair and each friction pair
    /// is handed to `sink` with its vertices, gradient and Hessian (the barrier's projected
    /// kind made positive-semidefinite; friction's is so by construction); with `None` only
    /// energies are computed and `sink` is not called.
    pub fn eval(
        &mut self,
        x: &[Vec3],
        hessian: Option<Hessian>,
        mut sink: impl FnMut([usize; 4], &Vec12, &Mat12),
    ) -> ContactEval {
        let t0 = std::time::Instant::now();
        let mut out = ContactEval {
            min_gap: f64::INFINITY,
            ..ContactEval::default()
        };
        for pair in self.pairs() {
            let v = self.pair_vertices(pair);
            let xs = v.map(|i| x[i]);
            let (ty, mollifier) = self.region(pair, &v, &xs);
            let gap = squared_distance(ty, &xs).sqrt() - self.barrier.thickness;
            out.min_gap = out.min_gap.min(gap);
            if gap >= self.barrier.range {
                continue;
            }
            let Some(kind) = hessian else {
                let m = mollifier.map_or(1.0, |m| m.value(edge_cross_squared(&xs)));
                out.energy += m * self.law.scalar(gap).0;
                out.active += 1;
                continue;
            };
            let project = kind == Hessian::Projected;
            if let Some(pe) = pair_energy(&self.law, ty, mollifier, &xs, true, project) {
                out.energy += pe.energy;
                out.active += 1;
                sink(v, &pe.grad, &pe.hess);
            }
        }
        for f in &self.friction {
            let xs = f.vertices.map(|i| x[i]);
            let (d, g, h) = f.eval(&xs, self.slip_scale, hessian.is_some());
            out.friction += d;
            if hessian.is_some() {
                sink(f.vertices, &g, &h);
            }
        }
        self.times.barrier += t0.elapsed().as_secs_f64();
        out
    }

    /// Lags friction at `x0`, the start of a sub-step of length `h`: every candidate pair
    /// the barrier pushes apart there becomes a friction pair ([`super::friction`]). The
    /// candidates must cover `x0` ([`ContactSet::update`] from `x0`). Without friction
    /// (μ = 0) there are none.
    pub fn lag_friction(&mut self, x0: &[Vec3], h: f64) {
        let t0 = std::time::Instant::now();
        self.slip_scale = self.params.stick_speed * h;
        let mut pairs = Vec::new();
        if self.mu > 0.0 {
            for pair in self.pairs() {
                let v = self.pair_vertices(pair);
                let xs = v.map(|i| x0[i]);
                let (ty, mollifier) = self.region(pair, &v, &xs);
                let gap = squared_distance(ty, &xs).sqrt() - self.law.thickness();
                if gap >= self.law.range() {
                    continue;
                }
                let push = -self.law.scalar(gap).1;
                let m = mollifier.map_or(1.0, |m| m.value(edge_cross_squared(&xs)));
                if push.is_finite() && push * m > 0.0 {
                    pairs.push(FrictionPair::lag(v, ty, &xs, m * push, self.mu));
                }
            }
        }
        self.friction = pairs;
        self.times.barrier += t0.elapsed().as_secs_f64();
    }

    /// The distance region and (edge–edge) mollifier of a pair at `xs`.
    fn region(
        &self,
        pair: Pair,
        v: &[usize; 4],
        xs: &[Vec3; 4],
    ) -> (DistanceType, Option<Mollifier>) {
        match pair {
            Pair::PointTriangle { .. } => {
                (point_triangle_type(&xs[0], &xs[1], &xs[2], &xs[3]), None)
            }
            Pair::EdgeEdge { .. } => {
                let la = (self.rest[v[1]] - self.rest[v[0]]).norm();
                let lb = (self.rest[v[3]] - self.rest[v[2]]).norm();
                (
                    edge_edge_type(&xs[0], &xs[1], &xs[2], &xs[3]),
                    Some(Mollifier::from_rest_lengths(la, lb)),
                )
            }
        }
    }

    /// The largest fraction of the step `dx` from `x` (1 at most) that keeps every candidate
    /// pair apart (continuous collision detection over the candidates, which must cover the
    /// motion: [`ContactSet::update`] with `x` and `x + dx`). Under the penalty baseline
    /// nothing is capped (1).
    pub fn max_step(&mut self, x: &[Vec3], dx: &[Vec3]) -> f64 {
        if matches!(self.law, Law::Penalty(_)) {
            return 1.0;
        }
        let t0 = std::time::Instant::now();
        let mut t: f64 = 1.0;
        for pair in self.pairs() {
            let v = self.pair_vertices(pair);
            let shape = match pair {
                Pair::PointTriangle { .. } => PairShape::PointTriangle,
                Pair::EdgeEdge { .. } => PairShape::EdgeEdge,
            };
            let xs = v.map(|i| x[i]);
            let ds = v.map(|i| dx[i]);
            t = t.min(time_of_impact(shape, &xs, &ds, self.barrier.thickness, t));
            if t == 0.0 {
                break;
            }
        }
        self.times.ccd += t0.elapsed().as_secs_f64();
        t
    }

    /// The first candidate pair at `x` whose distance is not above the thickness, or else
    /// the first edge that passes through a face (between whose primitives every distance
    /// can exceed the thickness), if any. `x` must be where the candidates were last found
    /// ([`ContactSet::update`] with `x` and `x`).
    pub fn intersection(&self, x: &[Vec3]) -> Option<Intersection> {
        self.close_pair(x).or_else(|| self.edge_through_face(x))
    }

    /// The first edge that passes through a face at `x` (primitives sharing a vertex left
    /// out), if any: the sheet crosses itself. As [`ContactSet::intersection`], after
    /// [`ContactSet::update`] with `x` and `x`.
    pub fn edge_through_face(&self, x: &[Vec3]) -> Option<Intersection> {
        for (e, f) in self.broad.edge_face_overlaps() {
            let (ev, fv) = (self.edges[e], self.faces[f]);
            if ev.iter().any(|v| fv.contains(v)) {
                continue;
            }
            let (p, q) = (x[ev[0]], x[ev[1]]);
            let (a, b, c) = (x[fv[0]], x[fv[1]], x[fv[2]]);
            if segment_crosses_triangle(&p, &q, &a, &b, &c) {
                return Some(Intersection {
                    pair: format!("edge {ev:?} and face {f} {fv:?}"),
                    distance: 0.0,
                    thickness: self.barrier.thickness,
                });
            }
        }
        None
    }

    fn close_pair(&self, x: &[Vec3]) -> Option<Intersection> {
        for pair in self.pairs() {
            let xs = self.pair_vertices(pair).map(|i| x[i]);
            let d = pair_distance(pair, &xs);
            if d <= self.barrier.thickness {
                return Some(Intersection {
                    pair: self.describe(pair),
                    distance: d,
                    thickness: self.barrier.thickness,
                });
            }
        }
        None
    }

    /// A pair in words, for errors.
    pub fn describe(&self, pair: Pair) -> String {
        match pair {
            Pair::PointTriangle { vertex, face } => {
                format!("vertex {vertex} and face {face} {:?}", self.faces[face])
            }
            Pair::EdgeEdge { a, b } => {
                format!("edges {:?} and {:?}", self.edges[a], self.edges[b])
            }
        }
    }
}

/// The law of the pairs' energies.
#[derive(Copy, Clone, Debug)]
enum Law {
    Barrier(Barrier),
    Penalty(Penalty),
}

impl GapLaw for Law {
    fn scalar(&self, g: f64) -> (f64, f64, f64) {
        match self {
            Law::Barrier(b) => b.scalar(g),
            Law::Penalty(p) => p.scalar(g),
        }
    }
    fn range(&self) -> f64 {
        match self {
            Law::Barrier(b) => b.range,
            Law::Penalty(p) => p.range,
        }
    }
    fn thickness(&self) -> f64 {
        match self {
            Law::Barrier(b) => b.thickness,
            Law::Penalty(p) => p.thickness,
        }
    }
}

/// A box per vertex that motions may move inside without a new tree query.
#[derive(Clone)]
struct Cover {
    lo: Vec<Vec3>,
    hi: Vec<Vec3>,
}

impl Cover {
    /// The boxes of the motion `x0 → x1`, each grown by `slack`.
    fn around(x0: &[Vec3], x1: &[Vec3], slack: f64) -> Cover {
        let grow = Vec3::repeat(slack);
        Cover {
            lo: x0.iter().zip(x1).map(|(a, b)| a.inf(b) - grow).collect(),
            hi: x0.iter().zip(x1).map(|(a, b)| a.sup(b) + grow).collect(),
        }
    }

    /// True when every vertex of `x0` and `x1` lies in its box.
    fn contains(&self, x0: &[Vec3], x1: &[Vec3]) -> bool {
        let inside = |x: &[Vec3]| {
            x.len() == self.lo.len()
                && x.iter()
                    .zip(self.lo.iter().zip(&self.hi))
                    .all(|(p, (l, h))| (0..3).all(|k| p[k] >= l[k] && p[k] <= h[k]))
        };
        inside(x0) && inside(x1)
    }
}

/// True when the pair's primitives' boxes over the motion `x0 → x1`, each grown by half the
/// reach, overlap (the broad phase's test, for one pair).
fn swept_boxes_meet(
    shape: PairShape,
    v: &[usize; 4],
    x0: &[Vec3],
    x1: &[Vec3],
    reach: f64,
) -> bool {
    let split = match shape {
        PairShape::PointTriangle => 1,
        PairShape::EdgeEdge => 2,
    };
    let bounds = |vs: &[usize]| {
        let (mut lo, mut hi) = (x0[vs[0]].inf(&x1[vs[0]]), x0[vs[0]].sup(&x1[vs[0]]));
        for &i in &vs[1..] {
            lo = lo.inf(&x0[i].inf(&x1[i]));
            hi = hi.sup(&x0[i].sup(&x1[i]));
        }
        (lo, hi)
    };
    let ((la, ha), (lb, hb)) = (bounds(&v[..split]), bounds(&v[split..]));
    (0..3).all(|k| {
        la[k] - 0.5 * reach <= hb[k] + 0.5 * reach && lb[k] - 0.5 * reach <= ha[k] + 0.5 * reach
    })
}

fn edge_cross_squared(x: &[Vec3; 4]) -> f64 {
    (x[1] - x[0]).cross(&(x[3] - x[2])).norm_squared()
}

fn pair_vertices(faces: &[[usize; 3]], edges: &[[usize; 2]], pair: Pair) -> [usize; 4] {
    match pair {
        Pair::PointTriangle { vertex, face } => {
            let f = faces[face];
            [vertex, f[0], f[1], f[2]]
        }
        Pair::EdgeEdge { a, b } => {
            let (ea, eb) = (edges[a], edges[b]);
            [ea[0], ea[1], eb[0], eb[1]]
        }
    }
}

/// Six times the signed volume of the tetrahedron `(a, b, c, d)`.
fn orient(a: &Vec3, b: &Vec3, c: &Vec3, d: &Vec3) -> f64 {
    (b - a).cross(&(c - a)).dot(&(d - a))
}

/// True when segment `pq` passes through the interior of triangle `abc` (strictly: touching
/// configurations are the distance test's business).
fn segment_crosses_triangle(p: &Vec3, q: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> bool {
    let (sp, sq) = (orient(a, b, c, p), orient(a, b, c, q));
    if sp * sq >= 0.0 {
        return false;
    }
    let (u, v, w) = (orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a));
    (u > 0.0 && v > 0.0 && w > 0.0) || (u < 0.0 && v < 0.0 && w < 0.0)
}

fn shape_of(pair: Pair) -> PairShape {
    match pair {
        Pair::PointTriangle { .. } => PairShape::PointTriangle,
        Pair::EdgeEdge { .. } => PairShape::EdgeEdge,
    }
}

fn pair_distance(pair: Pair, x: &[Vec3; 4]) -> f64 {
    shape_of(pair).distance(x)
}

/// The default barrier stiffness of a material: `κ = D / ĝ²` (D the bending stiffness), so a
/// pair at half the range stores about a sixth of `D`, the energy scale of the folds that press
/// layers together.
pub fn default_stiffness(material: &Material, range: f64) -> f64 {
    material.bending_stiffness() / (range * range)
}
