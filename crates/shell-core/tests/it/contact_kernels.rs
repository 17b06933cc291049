//! The contact kernels of `shell_core::contact` against references written independently in
//! this file, on seeded random configurations:
//!
//! - distances: the classified squared distances against a brute force over every feature
//!   pair (7 point–triangle, 9 edge–edge, each projected and clamped) and against dense
//!   sampling of the primitives, which can only over-estimate;
//! - derivatives: the exact gradients and Hessians of each distance region, and of the
//!   barrier energy of a pair (plain and mollified), against central finite differences;
//!   the projected Hessian against its definition (eigenvalues clamped at zero);
//! - the scalar barrier: derivatives, C² decay at the range, `+∞` at zero gap;
//! - continuous collision detection: every returned step fraction is free of contact when
//!   the motion is sampled densely, crossings are stopped before they happen, motions that
//!   cannot close a gap are not cut;
//! - the broad phase: every pair within reach at some time of the motion is a candidate.
//!
//! Finite-difference steps are set against the length ℓ over which the function is smooth.
//! Squared distance: ℓ the shortest edge of the pair, steps `1e-5 ℓ` for first differences
//! (truncation ~1e-10, rounding ~ε|x|/h ≈ 1e-10), and `1e-3 ℓ` for second differences,
//! Richardson-extrapolated from `h` and `h/2` (truncation ~1e-12, rounding ~ε(ℓ/h)² ≈ 1e-9).
//! Barrier energy: `1e-4 ×` the smaller of the gap g and ĝ − g, the lengths over which its
//! derivatives vary (truncation ~(h/g)² = 1e-8, rounding ~ε|x|/h ≈ 2e-9 for 5 mm
//! configurations). Edges at a small angle θ (L the shorter) are smooth on shorter lengths,
//! as their lines' closest points slide fast when the edges turn: measured errors of central
//! differences fall as h² with ℓ ≈ 0.3 L sin θ for the squared distance and
//! ℓ ≈ 0.3 (L sin θ)² / d for the distance d itself, and those steps use that ℓ. The worst
//! errors stay well below the 1e-6 tolerance; run with `--nocapture` to see them.

use crate::common::*;
use fold_mesh::{Mesh, Resolution};
use nalgebra::{Rotation3, SymmetricEigen, Vector2};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use shell_core::contact::barrier::{pair_energy, project_psd, Barrier, Mollifier};
use shell_core::contact::broad::{BroadPhase, Candidates, Pair};
use shell_core::contact::ccd::{time_of_impact, PairShape};
use shell_core::contact::distance::{self, DistanceType};
use shell_core::energy::Mat12;
use shell_core::Vec3;

const TOL: f64 = 1e-6;

/// The paper of the barrier tests: 0.1 mm thick, barrier range half of that.
const THICKNESS: f64 = 1e-4;
const RANGE: f64 = 5e-5;
/// Edge length of the configurations of the barrier and CCD tests (a fine sheet mesh).
const EDGE: f64 = 5e-3;

fn barrier() -> Barrier {
    Barrier {
        stiffness: 1.0,
        range: RANGE,
        thickness: THICKNESS,
    }
}

/// A pair's four points, vertex order of `shell_core::contact::distance`.
type Quad = [Vec3; 4];

fn quad(v: &[f64]) -> Quad {
    let u = unflatten(v);
    [u[0], u[1], u[2], u[3]]
}

// ---------------------------------------------------------------------------------------
// Independent distance references.

/// Squared distance from `p` to segment `ab` (projection clamped to the segment).
fn bf_point_segment(p: &Vec3, a: &Vec3, b: &Vec3) -> f64 {
    let e = b - a;
    let l2 = e.norm_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(&e) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + s * e)).norm_squared()
}

/// Squared point–triangle distance: the minimum over the 7 feature pairs (3 vertices,
/// 3 edges, the face when the projection falls inside), each a distance to an actual point of
/// the triangle.
fn bf_point_triangle(p: &Vec3, t: &[Vec3; 3]) -> f64 {
    let mut best = f64::INFINITY;
    for k in 0..3 {
        best = best.min((p - t[k]).norm_squared());
        best = best.min(bf_point_segment(p, &t[k], &t[(k + 1) % 3]));
    }
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let n2 = n.norm_squared();
    if n2 > 0.0 {
        let q = p - n * ((p - t[0]).dot(&n) / n2);
        // Barycentric coordinates of the projection from signed sub-areas.
        let w = [
            (t[1] - q).cross(&(t[2] - q)).dot(&n) / n2,
            (t[2] - q).cross(&(t[0] - q)).dot(&n) / n2,
            (t[0] - q).cross(&(t[1] - q)).dot(&n) / n2,
        ];
        if w.iter().all(|&c| c >= 0.0) {
            best = best.min((p - q).norm_squared());
        }
    }
    best
}

/// Squared segment–segment distance: the minimum over the 9 feature pairs (4 end–end and
/// 4 end–segment through the clamped projections, and the two interiors when the lines'
/// closest points fall inside both).
fn bf_segment_segment(a0: &Vec3, a1: &Vec3, b0: &Vec3, b1: &Vec3) -> f64 {
    let mut best = f64::INFINITY;
    for (p, q0, q1) in [(a0, b0, b1), (a1, b0, b1), (b0, a0, a1), (b1, a0, a1)] {
        best = best.min(bf_point_segment(p, q0, q1));
    }
    let (u, w, r) = (a1 - a0, b1 - b0, a0 - b0);
    let (uu, uw, ww, ur, wr) = (u.dot(&u), u.dot(&w), w.dot(&w), u.dot(&r), w.dot(&r));
    let det = uu * ww - uw * uw;
    if det > 0.0 {
        let s = (uw * wr - ww * ur) / det;
        let t = (uu * wr - uw * ur) / det;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            best = best.min((a0 + s * u - b0 - t * w).norm_squared());
        }
    }
    best
}

/// The smallest squared distance from `p` to `(n+1)(n+2)/2` points of a barycentric grid
/// on the triangle: an upper bound of the true distance.
fn sampled_point_triangle(p: &Vec3, t: &[Vec3; 3], n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..=n {
        for j in 0..=n - i {
            let (a, b) = (i as f64 / n as f64, j as f64 / n as f64);
            let q = t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]);
            best = best.min((p - q).norm_squared());
        }
    }
    best
}

/// The smallest squared distance between `(n+1)²` pairs of points on the two segments: an
/// upper bound of the true distance.
fn sampled_segment_segment(x: &Quad, n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..=n {
        let p = x[0] + (i as f64 / n as f64) * (x[1] - x[0]);
        for j in 0..=n {
            let q = x[2] + (j as f64 / n as f64) * (x[3] - x[2]);
            best = best.min((p - q).norm_squared());
        }
    }
    best
}

/// The brute-force distance of a pair (not squared).
fn bf_distance(shape: PairShape, x: &Quad) -> f64 {
    match shape {
        PairShape::PointTriangle => bf_point_triangle(&x[0], &[x[1], x[2], x[3]]).sqrt(),
        PairShape::EdgeEdge => bf_segment_segment(&x[0], &x[1], &x[2], &x[3]).sqrt(),
    }
}

/// The largest squared distance between two of the points: the configuration's scale².
fn size2(x: &[Vec3]) -> f64 {
    let mut m = 0.0f64;
    for a in x {
        for b in x {
            m = m.max((a - b).norm_squared());
        }
    }
    m
}

// ---------------------------------------------------------------------------------------
// Configurations inside a chosen distance region.

/// A random rigid placement of a local frame.
struct Frame {
    rot: Rotation3<f64>,
    origin: Vec3,
}

impl Frame {
    fn random(r: &mut ChaCha8Rng, scale: f64) -> Frame {
        Frame {
            rot: rand_rotation(r),
            origin: rand_vec(r, 0.5 * scale),
        }
    }
    fn at(&self, x: f64, y: f64, z: f64) -> Vec3 {
        self.rot * Vec3::new(x, y, z) + self.origin
    }
    fn dir(&self, x: f64, y: f64, z: f64) -> Vec3 {
        self.rot * Vec3::new(x, y, z)
    }
}

fn rand_unit(r: &mut ChaCha8Rng) -> Vec3 {
    loop {
        let v = rand_vec(r, 1.0);
        let n = v.norm();
        if n > 0.1 && n < 1.0 {
            return v / n;
        }
    }
}

/// Closest features of a point–triangle pair: the face, edge `k` (triangle vertices `k`,
/// `k+1`), or vertex `k`.
#[derive(Copy, Clone, Debug)]
enum PtRegion {
    Face,
    Edge(usize),
    Vertex(usize),
}

const PT_REGIONS: [PtRegion; 7] = [
    PtRegion::Face,
    PtRegion::Edge(0),
    PtRegion::Edge(1),
    PtRegion::Edge(2),
    PtRegion::Vertex(0),
    PtRegion::Vertex(1),
    PtRegion::Vertex(2),
];

/// A pair at a known distance in a known region.
struct Case {
    x: Quad,
    /// The region the kernels should classify it in.
    ty: DistanceType,
    /// Unit vector from the first primitive's closest point to the second's (point–triangle:
    /// from the triangle to the point).
    toward: Vec3,
}

/// A well-shaped triangle with edges ~`scale` and a point at distance `dist` from it, closest
/// to the feature `region` (strictly inside that feature's Voronoi region).
fn pt_case(r: &mut ChaCha8Rng, scale: f64, region: PtRegion, dist: f64) -> Case {
    let uv = rand_rest_triangle(r, scale);
    let f = Frame::random(r, scale);
    let u2 = |k: usize| Vector2::new(uv[k % 3][0], uv[k % 3][1]);
    // The outward in-plane normal of edge k (k → k+1) of the counter-clockwise triangle.
    let outward = |k: usize| {
        let e = u2(k + 1) - u2(k);
        Vector2::new(e.y, -e.x).normalize()
    };
    let tilt = |r: &mut ChaCha8Rng, n: Vector2<f64>| {
        let a: f64 = r.random_range(-1.2..1.2);
        (n * a.cos(), a.sin())
    };
    let (q, (n, nz), ty) = match region {
        PtRegion::Face => {
            let w: [f64; 3] = [0, 1, 2].map(|_| r.random_range(0.15..1.0));
            let sum = w[0] + w[1] + w[2];
            let q = (0..3).fold(Vector2::zeros(), |acc, k| acc + u2(k) * (w[k] / sum));
            let side = if r.random_bool(0.5) { 1.0 } else { -1.0 };
            (q, (Vector2::zeros(), side), DistanceType::PointPlane)
        }
        PtRegion::Edge(k) => {
            let s = r.random_range(0.15..0.85);
            let q = u2(k) + s * (u2(k + 1) - u2(k));
            let ty = match k {
                0 => DistanceType::PointEdge(0, 1, 2),
                1 => DistanceType::PointEdge(0, 2, 3),
                _ => DistanceType::PointEdge(0, 1, 3),
            };
            (q, tilt(r, outward(k)), ty)
        }
        PtRegion::Vertex(k) => {
            // The bisector of the two adjacent edges' outward normals: inside the vertex's
            // normal cone.
            let n = (outward(k) + outward(k + 2)).normalize();
            (u2(k), tilt(r, n), DistanceType::PointPoint(0, k as u8 + 1))
        }
    };
    let t = uv.map(|p| f.at(p[0], p[1], 0.0));
    let toward = f.dir(n.x, n.y, nz).normalize();
    let p = f.at(q.x, q.y, 0.0) + dist * toward;
    Case {
        x: [p, t[0], t[1], t[2]],
        ty,
        toward,
    }
}

/// Closest features of an edge–edge pair.
#[derive(Copy, Clone, Debug)]
enum EeRegion {
    /// Both interiors, the edges at `angle` (radians) to each other.
    Interiors { angle: f64 },
    /// End `v` of one edge (pair vertex 0–3) against the other's interior; the edges at
    /// about `angle` to each other.
    EndOnEdge { v: usize, angle: f64 },
    /// End `i` of edge a against end `j` of edge b.
    Ends(usize, usize),
}

/// Two edges with lengths ~`scale` at distance `dist`, closest in `region` (strictly inside:
/// the squared distance over the two segments' parameters is convex, and its minimum is
/// placed where its gradient points into the parameter square).
fn ee_case(r: &mut ChaCha8Rng, scale: f64, region: EeRegion, dist: f64) -> Case {
    let f = Frame::random(r, scale);
    let c = f.origin;
    let la = scale * r.random_range(0.5..1.5);
    let lb = scale * r.random_range(0.5..1.5);
    match region {
        EeRegion::Interiors { angle } => {
            let u = f.dir(1.0, 0.0, 0.0);
            let w = f.dir(angle.cos(), angle.sin(), 0.0);
            let side = if r.random_bool(0.5) { 1.0 } else { -1.0 };
            let n = f.dir(0.0, 0.0, side);
            let (s, t) = (r.random_range(0.15..0.85), r.random_range(0.15..0.85));
            let a0 = c - s * la * u;
            let b0 = c + dist * n - t * lb * w;
            Case {
                x: [a0, a0 + la * u, b0, b0 + lb * w],
                ty: DistanceType::LineLine,
                toward: n,
            }
        }
        EeRegion::EndOnEdge { v, angle } => {
            // Built as an end of b on a's interior, then the edges swapped if v is an end of a.
            let u = f.dir(1.0, 0.0, 0.0);
            let beta: f64 = r.random_range(0.0..std::f64::consts::TAU);
            let nrm = f.dir(0.0, beta.cos(), beta.sin());
            let side = u.cross(&nrm);
            let gamma: f64 = r.random_range(-1.0..1.0);
            // Away from a's line: w · nrm = sin(angle) cos(gamma) > 0.
            let w = angle.cos() * u + angle.sin() * (gamma.cos() * nrm + gamma.sin() * side);
            let s = r.random_range(0.15..0.85);
            let a0 = c - s * la * u;
            let a = [a0, a0 + la * u];
            let end = c + dist * nrm;
            let other = end + lb * w;
            let b = if v % 2 == 0 {
                [end, other]
            } else {
                [other, end]
            };
            if v >= 2 {
                Case {
                    x: [a[0], a[1], b[0], b[1]],
                    ty: DistanceType::PointEdge(v as u8, 0, 1),
                    toward: nrm,
                }
            } else {
                Case {
                    x: [b[0], b[1], a[0], a[1]],
                    ty: DistanceType::PointEdge(v as u8, 2, 3),
                    toward: -nrm,
                }
            }
        }
        EeRegion::Ends(i, j) => {
            let nrm = rand_unit(r);
            let pick = |r: &mut ChaCha8Rng, sign: f64| loop {
                let d = rand_unit(r);
                if sign * d.dot(&nrm) > 0.3 {
                    return d;
                }
            };
            // Each edge leaves its closest end away from the other edge's.
            let u = pick(r, -1.0);
            let w = pick(r, 1.0);
            let (ea, eb) = (c, c + dist * nrm);
            let a = if i == 0 {
                [ea, ea + la * u]
            } else {
                [ea + la * u, ea]
            };
            let b = if j == 2 {
                [eb, eb + lb * w]
            } else {
                [eb + lb * w, eb]
            };
            Case {
                x: [a[0], a[1], b[0], b[1]],
                ty: DistanceType::PointPoint(i as u8, j as u8),
                toward: nrm,
            }
        }
    }
}

/// Every edge–edge region, generic angles.
fn ee_regions(r: &mut ChaCha8Rng) -> Vec<EeRegion> {
    let mut out = vec![EeRegion::Interiors {
        angle: r.random_range(0.4..std::f64::consts::PI - 0.4),
    }];
    for v in 0..4 {
        out.push(EeRegion::EndOnEdge {
            v,
            angle: r.random_range(0.3..2.8),
        });
    }
    for i in 0..2 {
        for j in 2..4 {
            out.push(EeRegion::Ends(i, j));
        }
    }
    out
}

fn classify(shape: PairShape, x: &Quad) -> DistanceType {
    match shape {
        PairShape::PointTriangle => distance::point_triangle_type(&x[0], &x[1], &x[2], &x[3]),
        PairShape::EdgeEdge => distance::edge_edge_type(&x[0], &x[1], &x[2], &x[3]),
    }
}

// ---------------------------------------------------------------------------------------
// 1. Distances against brute force.

/// A random point–triangle configuration of size ~1: any triangle shape (thin and obtuse
/// ones included), the point anywhere around it or close to its plane.
fn rand_pt(r: &mut ChaCha8Rng) -> Quad {
    let t = [rand_vec(r, 1.0), rand_vec(r, 1.0), rand_vec(r, 1.0)];
    let p = if r.random_bool(0.5) {
        rand_vec(r, 2.0)
    } else {
        let (a, b) = (r.random_range(-0.5..1.5), r.random_range(-0.5..1.5));
        let n = (t[1] - t[0]).cross(&(t[2] - t[0])).normalize();
        t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]) + r.random_range(-0.05..0.05) * n
    };
    [p, t[0], t[1], t[2]]
}

/// A random edge–edge configuration of size ~1.
fn rand_ee(r: &mut ChaCha8Rng) -> Quad {
    [0, 1, 2, 3].map(|_| rand_vec(r, 1.0))
}

/// Checks the kernel's squared distance of `x` against the feature brute force (closeness)
/// and the sampled one (the kernel may not exceed a distance actually attained); returns the
/// error relative to the configuration's squared size.
fn check_distance(shape: PairShape, x: &Quad, samples: usize) -> f64 {
    let (kernel, exact, sampled) = match shape {
        PairShape::PointTriangle => {
            let t = [x[1], x[2], x[3]];
            (
                distance::point_triangle_squared_distance(&x[0], [&x[1], &x[2], &x[3]]),
                bf_point_triangle(&x[0], &t),
                (samples > 0).then(|| sampled_point_triangle(&x[0], &t, samples)),
            )
        }
        PairShape::EdgeEdge => (
            distance::edge_edge_squared_distance([&x[0], &x[1]], [&x[2], &x[3]]),
            bf_segment_segment(&x[0], &x[1], &x[2], &x[3]),
            (samples > 0).then(|| sampled_segment_segment(x, samples)),
        ),
    };
    let scale = size2(x);
    let err = (kernel - exact).abs() / scale;
    assert!(
        kernel >= 0.0 && err < 1e-12,
        "{shape:?} {:?}: kernel d² {kernel:e}, brute force {exact:e} (error {err:.2e} of size²) at {x:?}",
        classify(shape, x)
    );
    if let Some(s) = sampled {
        assert!(
            exact <= s + 1e-14 * scale && kernel <= s + 1e-12 * scale,
            "{shape:?}: kernel d² {kernel:e}, brute force {exact:e}, above the sampled minimum {s:e} at {x:?}"
        );
    }
    err
}

#[test]
fn point_triangle_distance_matches_brute_force() {
    let mut r = rng(101);
    let mut worst = 0.0f64;
    for trial in 0..20_000 {
        let x = rand_pt(&mut r);
        let samples = if trial % 20 == 0 { 120 } else { 0 };
        worst = worst.max(check_distance(PairShape::PointTriangle, &x, samples));
    }
    // Every region, at well-separated and at near-touching distances.
    for region in PT_REGIONS {
        for _ in 0..200 {
            let dist = 10f64.powf(r.random_range(-6.0..0.0));
            let c = pt_case(&mut r, 1.0, region, dist);
            worst = worst.max(check_distance(PairShape::PointTriangle, &c.x, 0));
            assert_eq!(classify(PairShape::PointTriangle, &c.x), c.ty, "{region:?}");
        }
    }
    eprintln!("point–triangle distance: worst error {worst:.2e} of size²");
}

#[test]
fn edge_edge_distance_matches_brute_force() {
    let mut r = rng(102);
    let mut worst = 0.0f64;
    for trial in 0..20_000 {
        let x = rand_ee(&mut r);
        let samples = if trial % 20 == 0 { 300 } else { 0 };
        worst = worst.max(check_distance(PairShape::EdgeEdge, &x, samples));
    }
    for _ in 0..100 {
        for region in ee_regions(&mut r) {
            let dist = 10f64.powf(r.random_range(-6.0..0.0));
            let c = ee_case(&mut r, 1.0, region, dist);
            worst = worst.max(check_distance(PairShape::EdgeEdge, &c.x, 0));
            assert_eq!(classify(PairShape::EdgeEdge, &c.x), c.ty, "{region:?}");
        }
    }
    // Exactly parallel edges (collinear-offset copies), overlapping or not.
    for _ in 0..2_000 {
        let a0 = rand_vec(&mut r, 1.0);
        let d = rand_vec(&mut r, 1.0);
        let off = rand_vec(&mut r, 0.5);
        let (s0, s1) = (r.random_range(-1.5..1.5), r.random_range(-1.5..1.5));
        let x = [a0, a0 + d, a0 + off + s0 * d, a0 + off + s1 * d];
        worst = worst.max(check_distance(PairShape::EdgeEdge, &x, 0));
    }
    eprintln!("edge–edge distance: worst error {worst:.2e} of size²");
}

/// Nearly parallel edges (angles 1e-7 to 1e-3 rad), overlapping along their length: the lines'
/// common perpendicular is the frame's y axis and their projections along it cross inside
/// both segments, so the true distance is the offset between them, exactly. The kernel's
/// distance may differ from it by no more than rounding allows: 1e-12 of the edge length plus
/// 10 ε / sin θ, the error of any line–line distance computed from the coordinates (the
/// normal `a × b` loses digits as 1 / sin θ).
#[test]
fn nearly_parallel_edge_edge_distance_is_exact_to_rounding() {
    let mut r = rng(103);
    // (error / tolerance, error, angle, offset, points)
    let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64, Quad::default());
    for _ in 0..5_000 {
        let f = Frame::random(&mut r, 1.0);
        let angle = 10f64.powf(r.random_range(-7.0..-3.0));
        let offset = 10f64.powf(r.random_range(-3.0..-1.0));
        let (s, t) = (r.random_range(0.05..0.95), r.random_range(0.05..0.95));
        let u = f.dir(1.0, 0.0, 0.0);
        let w = f.dir(angle.cos(), 0.0, angle.sin());
        let n = f.dir(0.0, 1.0, 0.0);
        let a0 = f.origin - s * u;
        let b0 = f.origin + offset * n - t * w;
        let x = [a0, a0 + u, b0, b0 + w];
        let kernel = distance::edge_edge_squared_distance([&x[0], &x[1]], [&x[2], &x[3]]).sqrt();
        let brute = bf_segment_segment(&x[0], &x[1], &x[2], &x[3]).sqrt();
        // The feature brute force is no reference here (its interior solve is as ill
        // conditioned as any), but every value it takes is attained: an upper bound.
        assert!(
            brute >= offset - 1e-12,
            "brute force {brute:e} below {offset:e}"
        );
        let err = (kernel - offset).abs();
        let tol = 1e-12 + 10.0 * f64::EPSILON / angle.sin();
        if err / tol > worst.0 {
            worst = (err / tol, err, angle, offset, x);
        }
    }
    let (ratio, err, angle, offset, x) = worst;
    eprintln!(
        "nearly parallel edges: worst distance error {err:.2e} = {ratio:.2} × tolerance (edges of length 1, angle {angle:.2e}, offset {offset:.2e})"
    );
    assert!(
        ratio <= 1.0,
        "nearly parallel edges of length 1 at angle {angle:.2e}, distance {offset:.3e}: kernel distance off by {err:.3e}, {ratio:.1} × the rounding tolerance, at {x:?} (classified {:?})",
        classify(PairShape::EdgeEdge, &x)
    );
}

// ---------------------------------------------------------------------------------------
// 2. Squared-distance derivatives per region.

/// Central second differences of `f` at `x` with step `h` (column-major).
fn fd_hessian(f: &dyn Fn(&[f64]) -> f64, x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    let mut out = vec![0.0; n * n];
    let mut xp = x.to_vec();
    let mut at = |di: (usize, f64), dj: (usize, f64)| {
        xp.copy_from_slice(x);
        xp[di.0] += di.1;
        xp[dj.0] += dj.1;
        f(&xp)
    };
    for i in 0..n {
        for j in i..n {
            let v = (at((i, h), (j, h)) - at((i, h), (j, -h)) - at((i, -h), (j, h))
                + at((i, -h), (j, -h)))
                / (4.0 * h * h);
            out[i + n * j] = v;
            out[j + n * i] = v;
        }
    }
    out
}

/// `L sin θ` of an edge–edge pair: the shorter edge's length times the sine of the angle
/// between the edges (the length scale of nearly parallel edges, see the module docs).
fn edge_sin_length(x: &Quad) -> f64 {
    let (a, b) = (x[1] - x[0], x[3] - x[2]);
    a.norm().min(b.norm()) * a.cross(&b).norm() / (a.norm() * b.norm())
}

/// The shortest edge of a pair's primitives.
fn shortest_edge(shape: PairShape, x: &Quad) -> f64 {
    match shape {
        PairShape::PointTriangle => (1..4)
            .map(|k| (x[1 + k % 3] - x[k]).norm())
            .fold(f64::INFINITY, f64::min),
        PairShape::EdgeEdge => (x[1] - x[0]).norm().min((x[3] - x[2]).norm()),
    }
}

/// Second differences at steps `h` and `h/2`, Richardson-extrapolated: error O(h⁴), so that a
/// step large against rounding is still accurate.
fn fd_hessian_extrapolated(f: &dyn Fn(&[f64]) -> f64, x: &[f64], h: f64) -> Vec<f64> {
    let coarse = fd_hessian(f, x, h);
    let fine = fd_hessian(f, x, 0.5 * h);
    fine.iter()
        .zip(&coarse)
        .map(|(a, b)| (4.0 * a - b) / 3.0)
        .collect()
}

/// Errors of the region's value, gradient, Hessian (against FD of the gradient, and against
/// extrapolated second differences of the value); `ell` the length over which it is smooth
/// (steps `1e-5 ell`, `1e-3 ell`).
fn check_squared_distance(ty: DistanceType, x: &Quad, ell: f64) -> [f64; 3] {
    let (s, g, h) = distance::squared_distance_derivatives(ty, x);
    let s0 = distance::squared_distance(ty, x);
    assert!(
        (s - s0).abs() <= 1e-14 * size2(x),
        "{ty:?}: {s:e} vs {s0:e}"
    );
    let f = |v: &[f64]| distance::squared_distance(ty, &quad(v));
    let grad = |v: &[f64]| {
        distance::squared_distance_derivatives(ty, &quad(v))
            .1
            .as_slice()
            .to_vec()
    };
    let xf = flatten(x);
    let eg = rel_err(g.as_slice(), &fd_gradient(&f, &xf, 1e-5 * ell));
    let eh = rel_err(h.as_slice(), &fd_jacobian(&grad, &xf, 1e-5 * ell));
    let eh2 = rel_err(h.as_slice(), &fd_hessian_extrapolated(&f, &xf, 1e-3 * ell));
    [eg, eh, eh2]
}

fn check_region_derivatives(shape: PairShape, seed: u64) -> [f64; 3] {
    let mut r = rng(seed);
    let scale = 0.01;
    let mut worst = [0.0f64; 3];
    for _ in 0..40 {
        let cases: Vec<(String, Case)> = match shape {
            PairShape::PointTriangle => PT_REGIONS
                .iter()
                .map(|&reg| {
                    let dist = scale * r.random_range(0.02..0.3);
                    (format!("{reg:?}"), pt_case(&mut r, scale, reg, dist))
                })
                .collect(),
            PairShape::EdgeEdge => {
                let mut regs = ee_regions(&mut r);
                regs.push(EeRegion::Interiors {
                    angle: r.random_range(0.003..0.03),
                });
                regs.into_iter()
                    .map(|reg| {
                        let dist = scale * r.random_range(0.02..0.3);
                        (format!("{reg:?}"), ee_case(&mut r, scale, reg, dist))
                    })
                    .collect()
            }
        };
        for (name, c) in cases {
            assert_eq!(classify(shape, &c.x), c.ty, "{name} at {:?}", c.x);
            let ell = match shape {
                PairShape::PointTriangle => shortest_edge(shape, &c.x),
                PairShape::EdgeEdge => shortest_edge(shape, &c.x).min(edge_sin_length(&c.x)),
            };
            let e = check_squared_distance(c.ty, &c.x, ell);
            assert!(
                e.iter().all(|&v| v < TOL),
                "{:?} ({name}): gradient {:.2e}, Hessian {:.2e}, Hessian by second differences {:.2e} at {:?}",
                c.ty,
                e[0],
                e[1],
                e[2],
                c.x
            );
            for k in 0..3 {
                worst[k] = worst[k].max(e[k]);
            }
        }
    }
    worst
}

#[test]
fn point_triangle_distance_derivatives_match_finite_differences() {
    let w = check_region_derivatives(PairShape::PointTriangle, 201);
    eprintln!(
        "point–triangle d² regions: worst gradient {:.2e}, Hessian {:.2e} (second differences {:.2e})",
        w[0], w[1], w[2]
    );
}

#[test]
fn edge_edge_distance_derivatives_match_finite_differences() {
    let w = check_region_derivatives(PairShape::EdgeEdge, 202);
    eprintln!(
        "edge–edge d² regions: worst gradient {:.2e}, Hessian {:.2e} (second differences {:.2e})",
        w[0], w[1], w[2]
    );
}

// ---------------------------------------------------------------------------------------
// 3. The scalar barrier.

#[test]
fn barrier_scalar_derivatives_decay_and_blow_up() {
    let b = barrier();
    let k = b.stiffness;
    let r = b.range;
    let (mut worst1, mut worst2) = (0.0f64, 0.0f64);
    for i in 1..200 {
        let g = r * i as f64 / 200.0;
        let (v, d1, d2) = b.scalar(g);
        // The documented formula, written out here.
        let reference = -k * (g - r).powi(2) * (g / r).ln();
        assert!((v - reference).abs() <= 1e-14 * reference.abs(), "b({g:e})");
        // Positive, decreasing, convex on (0, ĝ).
        assert!(
            v > 0.0 && d1 < 0.0 && d2 > 0.0,
            "b({g:e}) = ({v:e}, {d1:e}, {d2:e})"
        );
        let h = 1e-6 * g;
        let fd1 = (b.scalar(g + h).0 - b.scalar(g - h).0) / (2.0 * h);
        let fd2 = (b.scalar(g + h).1 - b.scalar(g - h).1) / (2.0 * h);
        // Second differences of b, extrapolated; the step small against g and ĝ − g, the
        // lengths over which b is smooth in (0, ĝ).
        let h2 = 1e-2 * g.min(r - g);
        let at = |v: f64| b.scalar(v).0;
        let d2h = |h: f64| (at(g + h) - 2.0 * v + at(g - h)) / (h * h);
        let fd2b = (4.0 * d2h(0.5 * h2) - d2h(h2)) / 3.0;
        let e1 = (d1 - fd1).abs() / d1.abs();
        let e2 = ((d2 - fd2).abs().max((d2 - fd2b).abs())) / d2.abs();
        assert!(
            e1 < TOL && e2 < TOL,
            "g = {g:e}: b' {d1:e} vs {fd1:e}, b'' {d2:e} vs {fd2:e} / {fd2b:e}"
        );
        worst1 = worst1.max(e1);
        worst2 = worst2.max(e2);
    }
    // C² at the range: b ~ κĝ²δ³, b' ~ −3κĝδ², b'' ~ 6κδ at g = ĝ(1 − δ).
    for e in 3..9 {
        let delta = 10f64.powi(-e);
        let (v, d1, d2) = b.scalar(r * (1.0 - delta));
        let ratios = [
            v / (k * r * r * delta.powi(3)),
            d1 / (-3.0 * k * r * delta * delta),
            d2 / (6.0 * k * delta),
        ];
        assert!(
            ratios.iter().all(|q| (q - 1.0).abs() < 1e-2),
            "at ĝ(1 − {delta:e}): (b, b', b'') = ({v:e}, {d1:e}, {d2:e}), ratios to the asymptotes {ratios:?}"
        );
    }
    for g in [r, r * (1.0 + 1e-12), 2.0 * r, 1.0] {
        assert_eq!(b.scalar(g), (0.0, 0.0, 0.0), "beyond the range, g = {g:e}");
    }
    // Unbounded as the gap closes, +∞ at and below zero.
    let mut last = 0.0;
    for e in 1..15 {
        let v = b.scalar(r * 10f64.powi(-e)).0;
        assert!(v.is_finite() && v > last, "b(ĝ·1e-{e}) = {v:e}");
        last = v;
    }
    for g in [0.0, -1e-12, -r] {
        assert_eq!(b.scalar(g).0, f64::INFINITY, "b({g:e})");
    }
    eprintln!("barrier scalar: worst relative error b' {worst1:.2e}, b'' {worst2:.2e}");
}

/// The closed-form derivatives of `contact::closed_form` against the dual-number ones of
/// `contact::distance` (an independent derivation: the chain rule written out against
/// automatic differentiation), in every region, and the mollifier's `|a × b|²`.
#[test]
fn closed_form_distance_derivatives_match_dual_numbers() {
    use shell_core::contact::closed_form;
    let mut r = rng(603);
    let mut worst: f64 = 0.0;
    let mut regions = std::collections::BTreeSet::new();
    for k in 0..4000 {
        let x: Quad = std::array::from_fn(|_| rand_vec(&mut r, 1e-2));
        let shape = if k % 2 == 0 {
            PairShape::PointTriangle
        } else {
            PairShape::EdgeEdge
        };
        let ty = classify(shape, &x);
        regions.insert(format!("{shape:?} {ty:?}"));
        let (s0, g0, h0) = distance::squared_distance_derivatives(ty, &x);
        let (s1, g1, h1) = closed_form::squared_distance_derivatives(ty, &x);
        let e = ((s0 - s1).abs() / s0)
            .max((g0 - g1).norm() / g0.norm())
            .max((h0 - h1).norm() / h0.norm());
        worst = worst.max(e);
        assert!(e < 1e-9, "case {k} {ty:?}: relative difference {e:.2e}");
        let (w0, gw0, hw0) = distance::edge_cross_squared_derivatives(&x);
        let (w1, gw1, hw1) = closed_form::edge_cross_squared_derivatives(&x);
        let e = ((w0 - w1).abs() / w0)
            .max((gw0 - gw1).norm() / gw0.norm())
            .max((hw0 - hw1).norm() / hw0.norm());
        assert!(e < 1e-9, "case {k}: |a × b|² relative difference {e:.2e}");
    }
    // All 7 point–triangle and 9 edge–edge regions.
    assert_eq!(regions.len(), 16, "regions seen: {regions:?}");
    eprintln!("closed-form derivatives: worst relative difference {worst:.2e}");
}

/// The penalty baseline: `½ k (ĝ − g)²` inside the range (derivatives by central
/// differences), zero beyond, finite through zero and negative gaps (nothing stops a
/// crossing), with `k` the barrier's curvature at half its range.
#[test]
fn penalty_law_is_a_spring_of_the_barriers_stiffness_at_rest() {
    use shell_core::contact::barrier::GapLaw;
    use shell_core::contact::penalty::Penalty;
    let b = barrier();
    let p = Penalty::matching(&b);
    let r = b.range;
    // b″(ĝ/2) = κ (4 + 2 ln 2 + 1), from b″(g) = −κ (2 ln(g/ĝ) + 4 (g − ĝ)/g − (g − ĝ)²/g²).
    let expected = b.stiffness * (5.0 + 2.0 * 2f64.ln());
    assert!(
        (p.stiffness - expected).abs() <= 1e-12 * expected,
        "{} vs {expected}",
        p.stiffness
    );
    assert_eq!((p.range(), p.thickness()), (b.range, b.thickness));
    for i in -100..100 {
        let g = r * i as f64 / 100.0 + 1e-3 * r;
        let (v, d1, d2) = p.scalar(g);
        let u = r - g;
        assert!(
            (v - 0.5 * p.stiffness * u * u).abs() <= 1e-14 * v.abs().max(1e-300),
            "p({g:e})"
        );
        let h = 1e-6 * r;
        let fd1 = (p.scalar(g + h).0 - p.scalar(g - h).0) / (2.0 * h);
        let fd2 = (p.scalar(g + h).1 - p.scalar(g - h).1) / (2.0 * h);
        assert!(
            (d1 - fd1).abs() <= 1e-6 * d1.abs(),
            "p'({g:e}) {d1:e} vs {fd1:e}"
        );
        assert!(
            (d2 - fd2).abs() <= 1e-6 * d2.abs(),
            "p''({g:e}) {d2:e} vs {fd2:e}"
        );
        assert!(v.is_finite());
    }
    for g in [r, 2.0 * r, 1.0] {
        assert_eq!(p.scalar(g), (0.0, 0.0, 0.0), "beyond the range, g = {g:e}");
    }
}

// ---------------------------------------------------------------------------------------
// 4. Pair energies.

/// Errors of a pair's gradient and Hessian (exact, unprojected) against FD, and checks of the
/// projected Hessian; `gap` the gap the configuration was built with, `ell` the length over
/// which its distance is smooth. The step is `1e-4 ×` the smallest of the gap, the distance
/// to the range (near ĝ, b′ vanishes as (ĝ − g)² while b‴ does not) and `ell`.
fn check_pair_energy(
    ty: DistanceType,
    m: Option<Mollifier>,
    x: &Quad,
    gap: f64,
    ell: f64,
) -> (f64, f64) {
    let b = barrier();
    let pe = pair_energy(&b, ty, m, x, true, false).expect("within reach");
    assert!(
        (pe.gap - gap).abs() < 1e-9 * b.range,
        "{ty:?}: gap {:e}, built at {gap:e}",
        pe.gap
    );
    assert!(pe.energy > 0.0 && pe.energy.is_finite());
    let e = |v: &[f64]| {
        pair_energy(&b, ty, m, &quad(v), false, false)
            .unwrap()
            .energy
    };
    let g = |v: &[f64]| {
        pair_energy(&b, ty, m, &quad(v), false, false)
            .unwrap()
            .grad
            .as_slice()
            .to_vec()
    };
    let xf = flatten(x);
    let h = 1e-4 * gap.min(barrier().range - gap).min(ell);
    let eg = rel_err(pe.grad.as_slice(), &fd_gradient(&e, &xf, h));
    let eh = rel_err(pe.hess.as_slice(), &fd_jacobian(&g, &xf, h));

    let pp = pair_energy(&b, ty, m, x, true, true).unwrap();
    assert_eq!(pp.energy, pe.energy);
    assert_eq!(pp.grad, pe.grad);
    check_projection(&pe.hess, &pp.hess);
    (eg, eh)
}

/// `proj` is the eigenvalue-clamped projection of symmetric `h`: positive semidefinite, equal
/// to `h` on its eigenvectors of positive eigenvalue and zero on the others.
fn check_projection(h: &Mat12, proj: &Mat12) {
    let eig = SymmetricEigen::new(*h);
    let big = eig.eigenvalues.amax();
    let tol = 1e-9 * big;
    assert!(
        (proj - proj.transpose()).amax() <= tol,
        "projected Hessian not symmetric"
    );
    let pe = SymmetricEigen::new(*proj);
    assert!(
        pe.eigenvalues.min() >= -tol,
        "projected Hessian has eigenvalue {:e} (largest {big:e})",
        pe.eigenvalues.min()
    );
    for (l, v) in eig.eigenvalues.iter().zip(eig.eigenvectors.column_iter()) {
        let v = v.into_owned();
        let want = l.max(0.0) * v;
        assert!(
            (proj * v - want).amax() <= tol,
            "projection wrong on eigenvalue {l:e}: |P v − max(λ, 0) v| = {:e}",
            (proj * v - want).amax()
        );
    }
    if eig.eigenvalues.min() >= 0.0 {
        assert_eq!(proj, h, "an already PSD Hessian was changed");
    }
}

fn rand_gap_distance(r: &mut ChaCha8Rng) -> (f64, f64) {
    let gap = RANGE * r.random_range(0.1..0.9);
    (gap, THICKNESS + gap)
}

#[test]
fn point_triangle_pair_energy_matches_finite_differences() {
    let mut r = rng(401);
    let mut worst = [0.0f64; 2];
    for _ in 0..30 {
        for region in PT_REGIONS {
            let (gap, dist) = rand_gap_distance(&mut r);
            let c = pt_case(&mut r, EDGE, region, dist);
            assert_eq!(classify(PairShape::PointTriangle, &c.x), c.ty);
            let (eg, eh) = check_pair_energy(c.ty, None, &c.x, gap, f64::INFINITY);
            assert!(
                eg < TOL && eh < TOL,
                "{region:?} at gap {gap:e}: gradient {eg:.2e}, Hessian {eh:.2e} at {:?}",
                c.x
            );
            worst = [worst[0].max(eg), worst[1].max(eh)];
        }
    }
    eprintln!(
        "point–triangle pair energy: worst gradient {:.2e}, Hessian {:.2e}",
        worst[0], worst[1]
    );
}

#[test]
fn edge_edge_pair_energy_matches_finite_differences() {
    let mut r = rng(402);
    let mut worst = [0.0f64; 2];
    let mut mollified = 0;
    for _ in 0..30 {
        let mut regions = ee_regions(&mut r);
        // Nearly parallel: sin² of the angle ≤ 4e-4 < 1e-3, so the mollifier is active.
        regions.push(EeRegion::Interiors {
            angle: r.random_range(0.003..0.02),
        });
        for v in 0..4 {
            regions.push(EeRegion::EndOnEdge {
                v,
                angle: r.random_range(0.003..0.02),
            });
        }
        for region in regions {
            let (gap, dist) = rand_gap_distance(&mut r);
            let c = ee_case(&mut r, EDGE, region, dist);
            assert_eq!(classify(PairShape::EdgeEdge, &c.x), c.ty, "{region:?}");
            let x = &c.x;
            // Rest lengths: the current ones, ±10%.
            let la = (x[1] - x[0]).norm() * r.random_range(0.9..1.1);
            let lb = (x[3] - x[2]).norm() * r.random_range(0.9..1.1);
            let m = Mollifier::from_rest_lengths(la, lb);
            let cross2 = (x[1] - x[0]).cross(&(x[3] - x[2])).norm_squared();
            let ell = 0.3 * edge_sin_length(x).powi(2) / dist;
            let near_parallel = match region {
                EeRegion::Interiors { angle } | EeRegion::EndOnEdge { angle, .. } => angle < 0.05,
                EeRegion::Ends(..) => false,
            };
            if near_parallel {
                assert!(cross2 < m.epsilon, "{region:?}: mollifier inactive");
                mollified += 1;
            }
            if cross2 >= m.epsilon {
                // Beyond ε the mollifier is 1: the same pair without it.
                let plain = pair_energy(&barrier(), c.ty, None, x, true, false).unwrap();
                let with = pair_energy(&barrier(), c.ty, Some(m), x, true, false).unwrap();
                assert_eq!(
                    (plain.energy, plain.grad, plain.hess),
                    (with.energy, with.grad, with.hess)
                );
            }
            for mol in [None, Some(m)] {
                let (eg, eh) = check_pair_energy(c.ty, mol, x, gap, ell);
                assert!(
                    eg < TOL && eh < TOL,
                    "{region:?} (mollifier {:?}, |a×b|²/ε = {:.3}) at gap {gap:e}: gradient {eg:.2e}, Hessian {eh:.2e} at {x:?}",
                    mol.is_some(),
                    cross2 / m.epsilon
                );
                worst = [worst[0].max(eg), worst[1].max(eh)];
            }
        }
    }
    assert!(mollified >= 150);
    eprintln!(
        "edge–edge pair energy ({mollified} mollified): worst gradient {:.2e}, Hessian {:.2e}",
        worst[0], worst[1]
    );
}

/// The projection leaves positive-semidefinite matrices as they are (pair Hessians of a
/// barrier are never PSD: b′ < 0 times the indefinite Hessian of the distance), and maps
/// indefinite ones to the clamped spectrum.
#[test]
fn psd_projection_keeps_psd_and_clamps_the_rest() {
    let mut r = rng(403);
    for trial in 0..200 {
        let rank = 1 + trial % 12;
        let a = nalgebra::DMatrix::from_fn(rank, 12, |_, _| r.random_range(-1.0..1.0));
        let g = a.transpose() * &a;
        let mut h = Mat12::from_fn(|i, j| g[(i, j)]);
        // Shift by a multiple of the identity large enough that no rounding makes an
        // eigenvalue negative.
        h += Mat12::identity() * 1e-3;
        assert!(SymmetricEigen::new(h).eigenvalues.min() > 0.0);
        assert_eq!(project_psd(&h), h);
        let ind = h - Mat12::identity() * r.random_range(0.0..3.0);
        check_projection(&ind, &project_psd(&ind));
    }
}

// ---------------------------------------------------------------------------------------
// 5. Continuous collision detection.

/// The smallest gap (brute-force distance minus thickness) over `n + 1` samples of
/// `x + s dx` for `s` in `[0, tau]`.
fn min_gap_on(shape: PairShape, x: &Quad, dx: &Quad, tau: f64, n: usize) -> f64 {
    (0..=n)
        .map(|i| {
            let s = tau * i as f64 / n as f64;
            bf_distance(shape, &[0, 1, 2, 3].map(|k| x[k] + s * dx[k])) - THICKNESS
        })
        .fold(f64::INFINITY, f64::min)
}

/// A pair within a few thicknesses of contact, in any region.
fn near_case(r: &mut ChaCha8Rng, shape: PairShape) -> (Case, f64) {
    let gap0 = THICKNESS * 10f64.powf(r.random_range(-2.0..0.5));
    let dist = THICKNESS + gap0;
    let case = match shape {
        PairShape::PointTriangle => {
            let region = PT_REGIONS[r.random_range(0..PT_REGIONS.len())];
            pt_case(r, EDGE, region, dist)
        }
        PairShape::EdgeEdge => {
            let regions = ee_regions(r);
            let region = regions[r.random_range(0..regions.len())];
            ee_case(r, EDGE, region, dist)
        }
    };
    (case, gap0)
}

/// Moves the second primitive straight through the first (along the line between their
/// closest points, `extra` beyond), with a common translation `common` of all four points:
/// the gap closes linearly, reaching zero at `gap0 / (dist + extra)`.
fn head_on(shape: PairShape, c: &Case, dist: f64, extra: f64, common: Vec3) -> Quad {
    let v = c.toward * -(dist + extra);
    let mut dx = [common; 4];
    let moving: &[usize] = match shape {
        PairShape::PointTriangle => &[0],
        PairShape::EdgeEdge => &[2, 3],
    };
    for &k in moving {
        dx[k] += v;
    }
    dx
}

#[test]
fn ccd_steps_are_contact_free() {
    let mut r = rng(501);
    let mut worst_frac = f64::INFINITY;
    let mut cut = 0;
    for shape in [PairShape::PointTriangle, PairShape::EdgeEdge] {
        for trial in 0..1_500 {
            let (c, gap0) = near_case(&mut r, shape);
            let dist = THICKNESS + gap0;
            let dx: Quad = if trial % 2 == 0 {
                // Random motions of every vertex, from a tenth of a thickness to an edge.
                let s = THICKNESS * 10f64.powf(r.random_range(-1.0..1.7));
                [0, 1, 2, 3].map(|_| rand_vec(&mut r, s))
            } else {
                let extra = THICKNESS * r.random_range(0.5..20.0);
                let common = rand_vec(&mut r, EDGE) * r.random_range(0.0..1.0);
                head_on(shape, &c, dist, extra, common)
            };
            let tau = time_of_impact(shape, &c.x, &dx, THICKNESS, 1.0);
            assert!((0.0..=1.0).contains(&tau), "{shape:?}: τ = {tau}");
            assert!(tau > 0.0, "{shape:?}: τ = 0 from gap {gap0:e}");
            let m = min_gap_on(shape, &c.x, &dx, tau, 2000);
            assert!(
                m > 0.0,
                "{shape:?} from gap {gap0:e}: gap {m:e} within τ = {tau} of {dx:?} from {:?}",
                c.x
            );
            worst_frac = worst_frac.min(m / gap0);
            if tau < 1.0 {
                cut += 1;
            }
        }
    }
    eprintln!(
        "CCD: {cut} of 3000 motions cut; smallest gap within a step {worst_frac:.3} of the starting gap"
    );
}

#[test]
fn ccd_stops_crossings_before_contact() {
    let mut r = rng(502);
    let mut worst = f64::INFINITY;
    for shape in [PairShape::PointTriangle, PairShape::EdgeEdge] {
        for trial in 0..1_000 {
            let (c, gap0) = near_case(&mut r, shape);
            let dist = THICKNESS + gap0;
            // To the other side of the slab |d| < t around the other primitive.
            let extra = THICKNESS * r.random_range(1.5..20.0);
            let common = if trial % 2 == 0 {
                Vec3::zeros()
            } else {
                rand_vec(&mut r, EDGE)
            };
            let dx = head_on(shape, &c, dist, extra, common);
            let t_hit = gap0 / (dist + extra);
            // The reference: the gap reaches zero at t_hit, and is negative just after.
            let after = [0, 1, 2, 3].map(|k| c.x[k] + (t_hit * 1.01) * dx[k]);
            assert!(bf_distance(shape, &after) < THICKNESS);
            let tau = time_of_impact(shape, &c.x, &dx, THICKNESS, 1.0);
            assert!(
                tau < t_hit && tau < 1.0,
                "{shape:?}: τ = {tau} for a crossing at {t_hit}"
            );
            // Additive CCD closes in on the impact when the motion is all approach.
            assert!(
                tau >= 0.5 * t_hit,
                "{shape:?}: τ = {tau}, only {:.3} of the time of impact {t_hit}",
                tau / t_hit
            );
            worst = worst.min(tau / t_hit);
        }
    }
    eprintln!("CCD crossings: τ at least {worst:.3} of the time of impact");
}

#[test]
fn ccd_pure_translation_is_never_cut() {
    let mut r = rng(503);
    let mut cut = Vec::new();
    for shape in [PairShape::PointTriangle, PairShape::EdgeEdge] {
        for _ in 0..2_000 {
            let (c, gap0) = near_case(&mut r, shape);
            let scale = EDGE * 10f64.powf(r.random_range(-2.0..1.0));
            let d = rand_vec(&mut r, scale);
            let tau = time_of_impact(shape, &c.x, &[d; 4], THICKNESS, 1.0);
            if tau != 1.0 {
                cut.push((shape, tau, gap0, d));
            }
        }
        assert_eq!(
            time_of_impact(
                shape,
                &near_case(&mut r, shape).0.x,
                &[Vec3::zeros(); 4],
                THICKNESS,
                1.0
            ),
            1.0
        );
    }
    assert!(
        cut.is_empty(),
        "{} of 4000 pure translations cut, e.g. {:?}",
        cut.len(),
        &cut[..cut.len().min(3)]
    );
}

#[test]
fn ccd_sliding_is_not_stopped() {
    let mut r = rng(504);
    for _ in 0..1_000 {
        // A point sliding over a face parallel to it, at a small gap.
        let gap0 = THICKNESS * 10f64.powf(r.random_range(-3.0..0.0));
        let c = pt_case(&mut r, EDGE, PtRegion::Face, THICKNESS + gap0);
        let n = c.toward;
        let scale = EDGE * r.random_range(0.01..0.5);
        let slide = rand_vec(&mut r, scale);
        let slide = slide - n * n.dot(&slide);
        let dx = [slide, Vec3::zeros(), Vec3::zeros(), Vec3::zeros()];
        let tau = time_of_impact(PairShape::PointTriangle, &c.x, &dx, THICKNESS, 1.0);
        assert!(tau > 0.0, "point sliding at gap {gap0:e}: τ = 0");
        assert!(min_gap_on(PairShape::PointTriangle, &c.x, &dx, tau, 200) > 0.0);

        // An edge sliding along a parallel edge.
        let gap0 = THICKNESS * 10f64.powf(r.random_range(-3.0..0.0));
        let f = Frame::random(&mut r, EDGE);
        let u = f.dir(1.0, 0.0, 0.0);
        let a0 = f.origin;
        let b0 = a0 + f.dir(0.0, 0.0, THICKNESS + gap0) + u * EDGE * r.random_range(-0.5..0.5);
        let x = [
            a0,
            a0 + EDGE * u,
            b0,
            b0 + EDGE * r.random_range(0.5..1.5) * u,
        ];
        let d = u * EDGE * r.random_range(-1.0..1.0);
        let dx = [Vec3::zeros(), Vec3::zeros(), d, d];
        let tau = time_of_impact(PairShape::EdgeEdge, &x, &dx, THICKNESS, 1.0);
        assert!(tau > 0.0, "parallel edge sliding at gap {gap0:e}: τ = 0");
        assert!(min_gap_on(PairShape::EdgeEdge, &x, &dx, tau, 200) > 0.0);
    }
    // At or below zero gap nothing moves.
    let mut r = rng(505);
    for _ in 0..100 {
        let dist = THICKNESS * r.random_range(0.1..1.0);
        let c = pt_case(&mut r, EDGE, PtRegion::Face, dist);
        let dx = [
            rand_vec(&mut r, EDGE),
            Vec3::zeros(),
            Vec3::zeros(),
            Vec3::zeros(),
        ];
        assert_eq!(
            time_of_impact(PairShape::PointTriangle, &c.x, &dx, THICKNESS, 1.0),
            0.0
        );
    }
}

/// The documented guarantee: the returned fraction keeps at least a tenth of the starting
/// gap.
#[test]
fn ccd_returned_step_keeps_a_tenth_of_the_gap() {
    let mut r = rng(506);
    let mut bad = Vec::new();
    let mut worst = f64::INFINITY;
    for shape in [PairShape::PointTriangle, PairShape::EdgeEdge] {
        for _ in 0..3_000 {
            let (c, gap0) = near_case(&mut r, shape);
            let s = THICKNESS * 10f64.powf(r.random_range(-1.0..1.7));
            let dx = [0, 1, 2, 3].map(|_| rand_vec(&mut r, s));
            let tau = time_of_impact(shape, &c.x, &dx, THICKNESS, 1.0);
            let end = [0, 1, 2, 3].map(|k| c.x[k] + tau * dx[k]);
            let frac = (bf_distance(shape, &end) - THICKNESS) / gap0;
            worst = worst.min(frac);
            if frac < 0.1 * (1.0 - 1e-6) {
                bad.push((shape, tau, frac));
            }
        }
    }
    eprintln!("CCD: gap at the returned τ at least {worst:.4} of the starting gap");
    assert!(
        bad.is_empty(),
        "{} of 6000 motions end below a tenth of the starting gap, e.g. {:?}",
        bad.len(),
        &bad[..bad.len().min(5)]
    );
}

// ---------------------------------------------------------------------------------------
// 6. Broad phase.

/// A triangle soup: the faces and edges of `meshes` (indices offset), and their placements.
struct Soup {
    faces: Vec<[usize; 3]>,
    edges: Vec<[usize; 2]>,
    x: Vec<Vec3>,
}

/// Two sheets stacked within about a barrier's reach of each other, with noise.
fn two_sheets(r: &mut ChaCha8Rng, sheets: &[(f64, f64, f64)]) -> Soup {
    let mut soup = Soup {
        faces: Vec::new(),
        edges: Vec::new(),
        x: Vec::new(),
    };
    for (layer, &(w, h, e)) in sheets.iter().enumerate() {
        let mesh = Mesh::rectangle(w, h, Resolution::EdgeLength(e)).unwrap();
        let off = soup.x.len();
        let shift = Vec3::new(0.001, 0.0007, 1.3e-4) * layer as f64;
        for p in mesh.uvs() {
            let noise = Vec3::new(
                r.random_range(-0.1..0.1) * e,
                r.random_range(-0.1..0.1) * e,
                r.random_range(-6e-5..6e-5),
            );
            soup.x.push(Vec3::new(p[0], p[1], 0.0) + shift + noise);
        }
        soup.faces
            .extend(mesh.triangles().iter().map(|f| f.map(|v| v.idx() + off)));
        soup.edges.extend(
            mesh.edges()
                .map(|ed| mesh.edge_vertices(ed).map(|v| v.idx() + off)),
        );
    }
    soup
}

/// The pairs sharing no vertex whose brute-force distance is below `reach` at some sampled
/// time of the motion `x0 → x1`.
fn brute_candidates(s: &Soup, x0: &[Vec3], x1: &[Vec3], reach: f64) -> Candidates {
    let times: Vec<f64> = (0..=8).map(|i| i as f64 / 8.0).collect();
    let xs: Vec<Vec<Vec3>> = times
        .iter()
        .map(|&t| x0.iter().zip(x1).map(|(a, b)| a + t * (b - a)).collect())
        .collect();
    let mut out = Candidates::default();
    for v in 0..x0.len() {
        for (fi, f) in s.faces.iter().enumerate() {
            if f.contains(&v) {
                continue;
            }
            if xs
                .iter()
                .any(|x| bf_point_triangle(&x[v], &[x[f[0]], x[f[1]], x[f[2]]]) < reach * reach)
            {
                out.point_triangle.push((v, fi));
            }
        }
    }
    for (a, ea) in s.edges.iter().enumerate() {
        for (b, eb) in s.edges.iter().enumerate().skip(a + 1) {
            if ea.iter().any(|v| eb.contains(v)) {
                continue;
            }
            if xs.iter().any(|x| {
                bf_segment_segment(&x[ea[0]], &x[ea[1]], &x[eb[0]], &x[eb[1]]) < reach * reach
            }) {
                out.edge_edge.push((a, b));
            }
        }
    }
    out
}

/// Checks the broad phase's answer: sorted, without repeats or shared vertices, and holding
/// every pair of the brute force.
fn check_candidates(s: &Soup, got: &Candidates, want: &Candidates, what: &str) {
    assert!(
        got.point_triangle.windows(2).all(|w| w[0] < w[1])
            && got.edge_edge.windows(2).all(|w| w[0] < w[1]),
        "{what}: not sorted or repeated"
    );
    for &(v, f) in &got.point_triangle {
        assert!(!s.faces[f].contains(&v), "{what}: vertex {v} in face {f}");
    }
    for &(a, b) in &got.edge_edge {
        assert!(a < b, "{what}: edge pair ({a}, {b}) unordered");
        assert!(
            !s.edges[a].iter().any(|v| s.edges[b].contains(v)),
            "{what}: edges {a}, {b} share a vertex"
        );
    }
    let missing_pt: Vec<_> = want
        .point_triangle
        .iter()
        .filter(|p| got.point_triangle.binary_search(p).is_err())
        .collect();
    let missing_ee: Vec<_> = want
        .edge_edge
        .iter()
        .filter(|p| got.edge_edge.binary_search(p).is_err())
        .collect();
    assert!(
        missing_pt.is_empty() && missing_ee.is_empty(),
        "{what}: missing {} point–triangle pairs (e.g. {:?}) and {} edge–edge pairs (e.g. {:?})",
        missing_pt.len(),
        missing_pt.first(),
        missing_ee.len(),
        missing_ee.first()
    );
}

#[test]
fn broad_phase_finds_every_pair_within_reach() {
    let mut r = rng(601);
    let reach = barrier().reach();
    let mut bp = BroadPhase::new();
    let mut report = Vec::new();
    let sheets = [(0.02, 0.015, 0.004), (0.015, 0.012, 0.003)];
    let soup = two_sheets(&mut r, &sheets);
    // The same broad phase over successive motions (refitted trees), then a new mesh
    // (rebuilt trees).
    let mut x0 = soup.x.clone();
    for round in 0..4 {
        let amp = [2e-4, 1e-3, 4e-3, 1e-4][round];
        let x1: Vec<Vec3> = x0
            .iter()
            .map(|p| {
                p + Vec3::new(
                    r.random_range(-amp..amp),
                    r.random_range(-amp..amp),
                    r.random_range(-1e-4..1e-4),
                )
            })
            .collect();
        let got = bp.candidates(&soup.faces, &soup.edges, &x0, &x1, reach, |_| true);
        let want = brute_candidates(&soup, &x0, &x1, reach);
        assert!(
            want.len() > 20,
            "round {round}: too few pairs within reach to test"
        );
        check_candidates(&soup, &got, &want, &format!("round {round}"));
        report.push((want.len(), got.len()));
        // The filter sees every candidate and drops exactly what it rejects.
        let odd = bp.candidates(&soup.faces, &soup.edges, &x0, &x1, reach, |p| match p {
            Pair::PointTriangle { vertex, face } => (vertex + face) % 2 == 0,
            Pair::EdgeEdge { a, b } => (a + b) % 2 == 0,
        });
        assert_eq!(
            odd.point_triangle,
            got.point_triangle
                .iter()
                .copied()
                .filter(|(v, f)| (v + f) % 2 == 0)
                .collect::<Vec<_>>()
        );
        assert_eq!(
            odd.edge_edge,
            got.edge_edge
                .iter()
                .copied()
                .filter(|(a, b)| (a + b) % 2 == 0)
                .collect::<Vec<_>>()
        );
        x0 = x1;
    }
    let soup2 = two_sheets(&mut r, &[(0.01, 0.01, 0.003), (0.012, 0.008, 0.002)]);
    let x1: Vec<Vec3> = soup2.x.iter().map(|p| p + rand_vec(&mut r, 5e-4)).collect();
    let got = bp.candidates(&soup2.faces, &soup2.edges, &soup2.x, &x1, reach, |_| true);
    let want = brute_candidates(&soup2, &soup2.x, &x1, reach);
    check_candidates(&soup2, &got, &want, "new mesh");
    report.push((want.len(), got.len()));
    eprintln!("broad phase: (pairs within reach, candidates) per round {report:?}");
}

/// `ContactSet::update` takes its candidates from a cover of an earlier motion when the new
/// one stays inside: they must be those of a fresh set (whose first query has no cover),
/// pair for pair and in order, for motions inside the cover and outside it.
#[test]
fn contact_set_candidates_do_not_depend_on_the_cover() {
    use shell_core::contact::{ContactParams, ContactSet};
    use shell_core::{Material, ModelOptions, ShellModel};
    let mut r = rng(602);
    let (mut uv, mut tris) = (Vec::new(), Vec::new());
    grid(&mut uv, &mut tris, [0.0, 0.0], 8, 6, 0.003);
    let n_lower = uv.len();
    grid(&mut uv, &mut tris, [0.05, 0.0], 6, 5, 0.003);
    let mesh = Mesh::from_triangles(uv.clone(), &tris).unwrap();
    let kami = Material::preset("kami").unwrap();
    let model = ShellModel::new(&mesh, &kami, &ModelOptions::default()).unwrap();
    let t = kami.thickness();
    // The second grid lies on the first, 1.3 t above it, turned a little.
    let x0: Vec<Vec3> = uv
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i < n_lower {
                Vec3::new(p[0], p[1], 0.0)
            } else {
                let (u, v) = (p[0] - 0.05 + 0.002, p[1] + 0.001);
                Vec3::new(0.995 * u - 0.1 * v, 0.1 * u + 0.995 * v, 1.3 * t)
            }
        })
        .collect();
    let params = ContactParams::default();
    let mut kept = ContactSet::new(&model, &params).unwrap();
    let noise = |r: &mut ChaCha8Rng, x: &[Vec3], amp: f64| -> Vec<Vec3> {
        x.iter().map(|p| p + rand_vec(r, amp)).collect()
    };
    let mut x = x0.clone();
    let mut inside = 0;
    for round in 0..30 {
        // Every fifth motion is large (a new cover), the others small (mostly inside).
        let amp = if round % 5 == 0 { 2.0 * t } else { 0.05 * t };
        let y = noise(&mut r, &x, amp);
        kept.update(&x, &y);
        let mut fresh = ContactSet::new(&model, &params).unwrap();
        fresh.update(&x, &y);
        assert_eq!(kept.candidates(), fresh.candidates(), "round {round}");
        if !kept.candidates().is_empty() {
            inside += 1;
        }
        x = if round % 2 == 0 { y } else { x };
    }
    assert!(
        inside > 10,
        "only {inside} rounds had candidates to compare"
    );
    let queries = kept.tree_queries();
    assert!(
        (6..=20).contains(&queries),
        "{queries} tree queries for 30 motions: the covers were not used, or always"
    );
}
