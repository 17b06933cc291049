//! Paper–paper contact at the level of a whole simulation: a sheet of kami folded in half.
//!
//! The checks use the geometry of [`crate::independent`], written independently of
//! `shell_core::contact` and unit-tested here (section 1): triangle–triangle crossing on
//! hand-made pairs (also rotated, where coplanar becomes coplanar only to within rounding)
//! and against a second segment–triangle test (Möller–Trumbore) on random pairs;
//! point–triangle and segment–segment distances on pairs with known distances.
//!
//! Which pairs must keep the paper's thickness `t` apart: every vertex against every face
//! not holding it, every edge against every edge sharing no vertex, leaving out the pairs
//! already closer than `t + ĝ` (the barrier's reach) in the flat sheet (there the membrane,
//! not contact, holds them apart; on these meshes no such pair exists, checked below).
//!
//! The fold of the sheet: 0.1 × 0.05 m, near-equilateral triangles of 5 mm edges, a crease
//! across the middle (u = 0.05), ramped to 180° in 1 s and settled 0.5 s at dt = 0.01 s.
//! The mesh is mirror-symmetric about the crease, and every crease hinge has its two
//! opposite vertices mirror images of each other at the same distance `h` (2.5 mm: the
//! crease cuts the offset rows' triangles in half) from the crease line; the test checks
//! that before deriving bounds from it.
//!
//! What the fold does, and so what is checked: the crease closes until the vertices next to
//! it meet the other layer (≈ 177.6°, the bound of `shell_core::contact`'s doc for h =
//! 2.5 mm and a gap in the barrier's range), and the rest of each half, unloaded, stays
//! flat: the halves form a V whose far edges are ≈ 2 mm (30 t) apart, not layers lying on
//! each other (nothing presses them together; this crease model has no plastic set). The
//! same fold without contact ends at 180° with the layers 8 nm to 1 µm apart, its halves
//! flat and meeting only at the crease, so its mid-surfaces do not cross: what shows that
//! contact matters is the thickness check and the crease bound, both of which that run
//! fails.

use std::sync::OnceLock;

use fold_mesh::{Mesh, Resolution};
use nalgebra::{Rotation3, Unit, Vector3};
use shell_core::contact::ContactParams;
use shell_core::{
    energy::AngleParam, CreaseLine, Integrator, Material, ModelOptions, Ramp, SimError, Simulation,
    SolverParams, StepDiagnostics, StepError, Vec3,
};

use crate::common::{rand_rotation, rand_vec, rng};

use crate::independent::*;

// ---------------------------------------------------------------------------------------
// The fold in half
// ---------------------------------------------------------------------------------------

const WIDTH: f64 = 0.1;
const HEIGHT: f64 = 0.05;
const EDGE: f64 = 0.005;
const CREASE_U: f64 = 0.05;
/// The crease across the middle.
const MIDDLE: [[f64; 2]; 2] = [[CREASE_U, 0.0], [CREASE_U, HEIGHT]];

fn kami() -> Material {
    Material::preset("kami").unwrap()
}

/// The sheet with its crease cut and ramped to 180° over `duration`.
fn folding_sheet(contact: bool, duration: f64, crease: [[f64; 2]; 2]) -> Simulation {
    let mut p = SolverParams::new(Integrator::BackwardEuler);
    if contact {
        p.contact = Some(ContactParams::default());
    }
    folding_sheet_with(p, duration, crease)
}

fn folding_sheet_with(params: SolverParams, duration: f64, crease: [[f64; 2]; 2]) -> Simulation {
    let mesh = Mesh::rectangle(WIDTH, HEIGHT, Resolution::EdgeLength(EDGE)).unwrap();
    let mut s = Simulation::new(mesh, kami(), ModelOptions::default(), params).unwrap();
    s.fold(
        &[CreaseLine {
            from: crease[0],
            to: crease[1],
            angle_deg: 180.0,
        }],
        duration,
        Ramp::Linear,
        AngleParam::Theta,
    )
    .unwrap();
    s
}

/// The sheet of the self-intersection tests: with contact, without sub-step halving and
/// with at most 20 Newton iterations. The refusal comes before any sub-step, so these
/// change nothing there; with them a step that is not refused fails (or succeeds) after
/// one short sub-step instead of ten halvings of 100 iterations.
fn refusing_sheet(crease: [[f64; 2]; 2]) -> Simulation {
    let mut p = SolverParams::new(Integrator::BackwardEuler);
    p.contact = Some(ContactParams::default());
    p.adaptive = false;
    p.max_newton_iterations = 20;
    folding_sheet_with(p, FOLD_SECONDS, crease)
}

/// A run: the positions after every step (frame 0 the start), the largest crease angle of
/// each frame (degrees, on the branch the model tracks through ±180°), and each step's
/// diagnostics.
struct Run {
    sim: Simulation,
    frames: Vec<Vec<Vec3>>,
    crease_max: Vec<f64>,
    diags: Vec<StepDiagnostics>,
}

fn max_crease_angle(sim: &Simulation) -> f64 {
    let a = sim.model().angles(&sim.state().x);
    (0..a.len())
        .filter(|&i| sim.model().is_crease(i))
        .map(|i| a[i].to_degrees())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn run(mut sim: Simulation, dt: f64, steps: usize) -> Run {
    let mut frames = vec![sim.state().x.clone()];
    let mut crease_max = vec![max_crease_angle(&sim)];
    let mut diags = Vec::new();
    for i in 0..steps {
        let d = sim
            .step(dt)
            .unwrap_or_else(|e| panic!("step {i} (t = {:.3} s): {e}", sim.state().t));
        frames.push(sim.state().x.clone());
        crease_max.push(max_crease_angle(&sim));
        diags.push(d);
    }
    Run {
        sim,
        frames,
        crease_max,
        diags,
    }
}

const FOLD_SECONDS: f64 = 1.0;
const SETTLE_SECONDS: f64 = 0.5;
const DT: f64 = 0.01;

fn fold_steps() -> usize {
    ((FOLD_SECONDS + SETTLE_SECONDS) / DT).round() as usize
}

/// The fold in half with contact, shared by the tests that look at it.
fn fold_with_contact() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let t0 = std::time::Instant::now();
        let r = run(folding_sheet(true, FOLD_SECONDS, MIDDLE), DT, fold_steps());
        eprintln!(
            "fold in half with contact: {} steps in {:.2} s",
            r.diags.len(),
            t0.elapsed().as_secs_f64()
        );
        r
    })
}

fn thickness() -> f64 {
    kami().thickness()
}

/// The barrier's reach t + ĝ of the default contact options.
fn reach() -> f64 {
    thickness() * (1.0 + ContactParams::default().barrier_fraction)
}

fn pair_set(sim: &Simulation) -> PairSet {
    let ps = PairSet::new(sim.model().faces(), sim.model().rest_positions(), reach());
    // No pair of these meshes is within reach in the flat sheet: every pair counts.
    assert!(
        ps.excluded_pt.is_empty() && ps.excluded_ee.is_empty(),
        "pairs within reach in the flat sheet: {} vertex–face, {} edge–edge",
        ps.excluded_pt.len(),
        ps.excluded_ee.len()
    );
    ps
}

/// Crease hinges with their angle (degrees) and the distances (m, material space) of their
/// two opposite vertices from the crease line.
fn crease_hinges(sim: &Simulation, x: &[Vec3]) -> Vec<(f64, f64, f64)> {
    let angles = sim.model().angles(x);
    let uv = sim.mesh().uvs();
    sim.model()
        .hinges()
        .iter()
        .enumerate()
        .filter(|(i, _)| sim.model().is_crease(*i))
        .map(|(i, h)| {
            let (p, q) = (uv[h.verts[2].idx()], uv[h.verts[3].idx()]);
            // Mirror images across the crease line: same v, opposite sides.
            assert!(
                (p[1] - q[1]).abs() < 1e-12 && (p[0] - CREASE_U) * (q[0] - CREASE_U) < 0.0,
                "crease hinge {i}: opposite vertices {p:?} and {q:?} are not mirror images"
            );
            (
                angles[i].to_degrees(),
                (p[0] - CREASE_U).abs(),
                (q[0] - CREASE_U).abs(),
            )
        })
        .collect()
}

fn all_finite(x: &[Vec3]) -> bool {
    x.iter().all(|p| p.iter().all(|c| c.is_finite()))
}

// ---------------------------------------------------------------------------------------
// 1. The independent geometry
// ---------------------------------------------------------------------------------------

fn v(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [Vec3; 3] {
    [a.into(), b.into(), c.into()]
}

/// `triangles_cross` of both orders, every cyclic and reversed vertex order, and a rigid
/// motion, all agreeing.
fn crosses_every_way(a: &[Vec3; 3], b: &[Vec3; 3]) -> bool {
    let r = triangles_cross(a, b);
    let orders = [
        [0, 1, 2],
        [1, 2, 0],
        [2, 0, 1],
        [0, 2, 1],
        [2, 1, 0],
        [1, 0, 2],
    ];
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(v(0.3, -0.5, 0.8)), 0.7);
    let shift = v(0.1, -2.0, 0.4);
    for oa in orders {
        for ob in orders {
            let a2 = oa.map(|i| a[i]);
            let b2 = ob.map(|i| b[i]);
            assert_eq!(triangles_cross(&a2, &b2), r, "order {oa:?} {ob:?}");
            assert_eq!(triangles_cross(&b2, &a2), r, "swapped, order {oa:?} {ob:?}");
        }
    }
    let a3 = a.map(|p| rot * p + shift);
    let b3 = b.map(|p| rot * p + shift);
    assert_eq!(triangles_cross(&a3, &b3), r, "after a rigid motion");
    r
}

#[test]
fn triangle_crossing_on_hand_made_pairs() {
    let flat = tri([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [3.0, 0.0, 0.0]);
    // Chain links: each passes through the other (the intersection's ends lie on an edge
    // of each).
    let link = tri([1.0, 0.0, -1.0], [1.0, 0.0, 1.0], [-2.0, 0.0, 0.0]);
    assert!(crosses_every_way(&flat, &link));
    // A spike through the middle of a face: only the spike's edges meet the face.
    let spike = tri([1.0, 0.1, -1.0], [1.0, -0.1, -1.0], [1.0, 0.0, 1.0]);
    assert!(crosses_every_way(&flat, &spike));
    // One vertex pushed just through (1 µm).
    let poke = tri([1.0, 0.0, -1e-6], [1.0, 2.0, 1.0], [1.5, -2.0, 1.0]);
    assert!(crosses_every_way(&flat, &poke));
    // The same, stopped 1 µm short.
    let short = tri([1.0, 0.0, 1e-6], [1.0, 2.0, 1.0], [1.5, -2.0, 1.0]);
    assert!(!crosses_every_way(&flat, &short));
    // A parallel layer a paper thickness above: no crossing however much they overlap.
    let above = flat.map(|p| p + v(0.2, 0.1, 7e-5));
    assert!(!crosses_every_way(&flat, &above));
    // The planes' line runs through both triangles but their stretches on it are apart
    // (Möller's interval case): x ∈ [0, 1] on the first (at y = 0 it spans [0, 3]; this one
    // is cut there), x ∈ [3.5, 4] on the second.
    let beyond = tri([4.0, 0.0, -1.0], [4.0, 0.0, 1.0], [3.5, 0.0, 0.0]);
    assert!(!crosses_every_way(&flat, &beyond));
    // Overlapping stretches on the line: crossing.
    let reaching = tri([4.0, 0.0, -1.0], [4.0, 0.0, 1.0], [2.5, 0.0, 0.0]);
    assert!(crosses_every_way(&flat, &reaching));
    // One plane cuts the other triangle, but the second triangle lies wholly on one side.
    let side = tri([1.0, 0.0, 0.5], [1.0, 0.3, 2.0], [1.2, -0.3, 2.0]);
    assert!(!crosses_every_way(&flat, &side));
    // Coplanar: overlapping, edge-crossing without containing a vertex (star of David),
    // and disjoint.
    let inner = tri([0.5, 0.0, 0.0], [1.0, 0.2, 0.0], [1.0, -0.2, 0.0]);
    assert!(crosses_every_way(&flat, &inner));
    let up = tri([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 1.7, 0.0]);
    let down = tri([0.0, 1.1, 0.0], [2.0, 1.1, 0.0], [1.0, -0.6, 0.0]);
    assert!(crosses_every_way(&up, &down));
    let far = tri([5.0, 0.0, 0.0], [6.0, 0.0, 0.0], [5.0, 1.0, 0.0]);
    assert!(!crosses_every_way(&flat, &far));
    // Neighbours of a flat sheet (sharing an edge) touch along it: the sheet-level test
    // skips pairs that share a vertex for that reason.
    let neighbour = tri([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [-3.0, 0.0, 0.0]);
    assert!(crosses_every_way(&flat, &neighbour));
    let faces = [[0, 1, 2], [1, 0, 3]];
    let x = [flat[0], flat[1], flat[2], neighbour[2]];
    assert!(crossing_faces(&faces, &x).is_empty());
    // A face folded under its neighbour (sharing an edge) is not seen either; a third face
    // crossing both is, with each.
    let x = [
        flat[0],
        flat[1],
        flat[2],
        v(2.0, 0.0, -0.1),
        link[0],
        link[1],
        link[2],
    ];
    let faces = [[0, 1, 2], [1, 0, 3], [4, 5, 6]];
    assert_eq!(crossing_faces(&faces, &x), vec![(0, 2), (1, 2)]);
}

#[test]
fn segment_triangle_tests_agree_on_random_pairs() {
    let mut r = rng(71);
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..20_000 {
        let (p, q) = (rand_vec(&mut r, 1.0), rand_vec(&mut r, 1.0));
        let (a, b, c) = (
            rand_vec(&mut r, 1.0),
            rand_vec(&mut r, 1.0),
            rand_vec(&mut r, 1.0),
        );
        let one = segment_meets_triangle(&p, &q, &a, &b, &c, size_of(&[p, q, a, b, c]));
        assert_eq!(
            one,
            segment_meets_triangle_mt(&p, &q, &a, &b, &c),
            "{p:?} {q:?} / {a:?} {b:?} {c:?}"
        );
        if one {
            hits += 1;
        } else {
            misses += 1;
        }
    }
    // Both outcomes are exercised.
    assert!(hits > 1000 && misses > 1000, "{hits} hits, {misses} misses");
    // Triangles: crossing pairs have an edge through the other by the second test too;
    // the others have no such edge and are a positive distance apart (the smallest of the
    // 6 vertex–triangle and 9 edge–edge distances).
    let (mut crossing, mut apart) = (0, 0);
    for _ in 0..5000 {
        let rot = rand_rotation(&mut r);
        let a = [0, 1, 2].map(|_| rand_vec(&mut r, 1.0));
        let b = [0, 1, 2].map(|_| rot * rand_vec(&mut r, 1.0) + rand_vec(&mut r, 0.5));
        let d = (0..3)
            .map(|i| point_triangle_distance(&a[i], &b[0], &b[1], &b[2]))
            .chain((0..3).map(|i| point_triangle_distance(&b[i], &a[0], &a[1], &a[2])))
            .chain((0..9).map(|k| {
                let (i, j) = (k / 3, k % 3);
                segment_distance(&a[i], &a[(i + 1) % 3], &b[j], &b[(j + 1) % 3])
            }))
            .fold(f64::INFINITY, f64::min);
        if triangles_cross(&a, &b) {
            crossing += 1;
            assert!(edge_piercing_exists(&a, &b), "{a:?} {b:?}");
        } else {
            apart += 1;
            assert!(!edge_piercing_exists(&a, &b), "{a:?} {b:?}");
            assert!(d > 0.0, "non-crossing pair at distance {d}");
        }
    }
    assert!(
        crossing > 500 && apart > 500,
        "{crossing} crossing, {apart} apart"
    );
}

/// An edge of one triangle passes through the other, by the second test.
fn edge_piercing_exists(a: &[Vec3; 3], b: &[Vec3; 3]) -> bool {
    (0..3).any(|e| segment_meets_triangle_mt(&a[e], &a[(e + 1) % 3], &b[0], &b[1], &b[2]))
        || (0..3).any(|e| segment_meets_triangle_mt(&b[e], &b[(e + 1) % 3], &a[0], &a[1], &a[2]))
}

#[test]
fn distances_on_hand_made_pairs() {
    let (a, b, c) = (v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0), v(0.0, 2.0, 0.0));
    let eq = |x: f64, y: f64| (x - y).abs() < 1e-14;
    // Over the interior, beyond an edge, beyond a vertex.
    assert!(eq(
        point_triangle_distance(&v(0.5, 0.5, -3.0), &a, &b, &c),
        3.0
    ));
    assert!(eq(
        point_triangle_distance(&v(1.0, -4.0, 3.0), &a, &b, &c),
        5.0
    ));
    assert!(eq(
        point_triangle_distance(&v(2.0, 2.0, 0.0), &a, &b, &c),
        2f64.sqrt()
    ));
    assert!(eq(
        point_triangle_distance(&v(-1.0, -1.0, 1.0), &a, &b, &c),
        3f64.sqrt()
    ));
    assert!(eq(
        point_triangle_distance(&v(3.0, 0.0, 4.0), &a, &b, &c),
        17f64.sqrt()
    ));
    // Crossing, skew, parallel overlapping, parallel apart, end to end.
    let d = segment_distance;
    assert!(eq(
        d(
            &v(-1.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.0, -1.0, 0.0),
            &v(0.0, 1.0, 0.0)
        ),
        0.0
    ));
    assert!(eq(
        d(
            &v(-1.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.0, -1.0, 2.0),
            &v(0.0, 1.0, 2.0)
        ),
        2.0
    ));
    assert!(eq(
        d(
            &v(0.0, 0.0, 0.0),
            &v(2.0, 0.0, 0.0),
            &v(1.0, 3.0, 0.0),
            &v(5.0, 3.0, 0.0)
        ),
        3.0
    ));
    assert!(eq(
        d(
            &v(0.0, 0.0, 0.0),
            &v(2.0, 0.0, 0.0),
            &v(5.0, 4.0, 0.0),
            &v(9.0, 4.0, 0.0)
        ),
        5.0
    ));
    assert!(eq(
        d(
            &v(0.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(2.0, 0.0, 0.0),
            &v(2.0, 1.0, 0.0)
        ),
        1.0
    ));
    // Skew with the closest points at the interiors of both, off the axes.
    let (p1, q1) = (v(0.0, 0.0, 0.0), v(1.0, 1.0, 0.0));
    let (p2, q2) = (v(1.0, 0.0, 1.0), v(0.0, 1.0, 1.0));
    assert!(eq(d(&p1, &q1, &p2, &q2), 1.0));
    // Sampled: no sample pair is closer than the distance, and the best comes near it.
    let mut r = rng(5);
    for _ in 0..200 {
        let s = [0, 1, 2, 3].map(|_| rand_vec(&mut r, 1.0));
        let exact = d(&s[0], &s[1], &s[2], &s[3]);
        let mut best = f64::INFINITY;
        for i in 0..=200 {
            for j in 0..=200 {
                let (u, w) = (i as f64 / 200.0, j as f64 / 200.0);
                let pa = s[0] + (s[1] - s[0]) * u;
                let pb = s[2] + (s[3] - s[2]) * w;
                best = best.min((pa - pb).norm());
            }
        }
        assert!(
            best >= exact - 1e-12 && best <= exact + 0.02,
            "{best} vs {exact}"
        );
        let (p, t) = (
            rand_vec(&mut r, 1.0),
            [0, 1, 2].map(|_| rand_vec(&mut r, 1.0)),
        );
        let exact = point_triangle_distance(&p, &t[0], &t[1], &t[2]);
        let mut best = f64::INFINITY;
        for i in 0..=100 {
            for j in 0..=(100 - i) {
                let (u, w) = (i as f64 / 100.0, j as f64 / 100.0);
                let q = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * w;
                best = best.min((p - q).norm());
            }
        }
        assert!(
            best >= exact - 1e-12 && best <= exact + 0.03,
            "{best} vs {exact}"
        );
    }
}

// ---------------------------------------------------------------------------------------
// 2. Fold in half to 180°
// ---------------------------------------------------------------------------------------

/// The flap (u > crease) against the other half, and the crease, at the end of the fold.
///
/// - Every pair that contact must keep apart is at least 0.9 t apart (the barrier keeps
///   them above t; 0.9 t leaves room only for rounding of the stopping distance).
/// - Over the overlap (the flap beyond one edge length from the crease, where the crease's
///   own radius no longer applies) every flap vertex lies within 2 t of the other half:
///   the layers lie on each other (their mid-surfaces end between t and t + ĝ = 1.5 t apart
///   where the barrier holds them; 2 t allows for the layers' waviness between vertices).
/// - The crease angle. Its two crease-adjacent faces are mirror images whose opposite
///   vertices p, q lie at h from the crease line; folded rigidly to 180° − δ, |p − q| =
///   2 h sin(δ/2), and the point q of the other face is at least dist(p, face) ≥ t from p:
///   δ ≥ 2 asin(t / 2h) (the bound of `shell_core::contact`'s doc). With the 0.9 t slack of
///   the distance check: every crease angle ≤ 180° − 2 asin(0.9 t / 2h) (≈ 178.6° here,
///   h = 2.5 mm). From below: contact stops the crease only once p is within the barrier's
///   reach of the other face, dist(p, face) = h sin δ < t + ĝ; if nothing but contact held
///   it, δ < asin((t + ĝ)/h) ≈ 2.4°. The crease's neighbours bend back to lay the layers
///   flat, and they may hold some of the crease's closing too, so allow twice the reach:
///   the largest crease angle ≥ 180° − asin(2 (t + ĝ)/h) ≈ 175.2°. A crease stuck at 90°, or
///   a contact that stops the layers several thicknesses apart, fails this.
#[test]
fn fold_in_half_keeps_the_layers_a_thickness_apart() {
    let r = fold_with_contact();
    let sim = &r.sim;
    let x = &sim.state().x;
    let t = thickness();
    assert!(all_finite(x));
    let ps = pair_set(sim);

    // Every pair at least 0.9 t apart.
    let (pair, d) = ps.closest(x, 10.0 * t).expect("the layers are in touch");
    eprintln!("closest pair {}: {:.4} t", ps.describe(pair), d / t);
    assert!(
        d >= 0.9 * t,
        "{} are {:.3e} m = {:.3} t apart",
        ps.describe(pair),
        d,
        d / t
    );
    assert!(crossing_faces(&ps.faces, x).is_empty());

    // The crease angle.
    let hinges = crease_hinges(sim, x);
    assert!(hinges.len() >= 10);
    let mut max_angle: f64 = f64::NEG_INFINITY;
    let mut h_min: f64 = f64::INFINITY;
    for &(angle, hp, hq) in &hinges {
        let h = hp.min(hq);
        h_min = h_min.min(h);
        let upper = 180.0 - 2.0 * (0.9 * t / (2.0 * h)).asin().to_degrees();
        assert!(
            angle <= upper,
            "crease at {angle:.3}° closes beyond {upper:.3}° (h = {h:.2e} m)"
        );
        max_angle = max_angle.max(angle);
    }
    let lower = 180.0 - (2.0 * reach() / h_min).asin().to_degrees();
    eprintln!(
        "crease angles up to {max_angle:.3}° (bounds {lower:.3}° .. {:.3}°, h = {h_min:.2e} m)",
        180.0 - 2.0 * (0.9 * t / (2.0 * h_min)).asin().to_degrees()
    );
    assert!(
        max_angle >= lower,
        "the crease stops at {max_angle:.3}°, short of {lower:.3}°"
    );

    // The flap is the straight continuation of its crease: beyond the crease's first row
    // it carries no load (no gravity, no contact there), so its plain hinges stay flat and
    // each of its vertices, at r from the crease line, is r sin δ from the other half,
    // δ = 180° − the crease angle.
    let uv = sim.mesh().uvs();
    let left: Vec<[usize; 3]> = ps
        .faces
        .iter()
        .copied()
        .filter(|f| f.iter().all(|&v| uv[v][0] <= CREASE_U + 1e-12))
        .collect();
    let delta = (180.0 - max_angle).to_radians();
    let mut worst: (usize, f64, f64) = (usize::MAX, 0.0, 0.0);
    let mut flap = 0;
    for (v, p) in x.iter().enumerate() {
        let r = uv[v][0] - CREASE_U;
        if r <= EDGE {
            continue;
        }
        flap += 1;
        let d = left
            .iter()
            .map(|f| point_triangle_distance(p, &x[f[0]], &x[f[1]], &x[f[2]]))
            .fold(f64::INFINITY, f64::min);
        let off = (d - r * delta.sin()).abs();
        if off >= worst.2 {
            worst = (v, d, off);
        }
    }
    eprintln!(
        "{flap} flap vertices over the other half; the farthest from the straight flap: {} at {:.3} t, {:.4} t off",
        worst.0,
        worst.1 / t,
        worst.2 / t
    );
    assert!(flap > 100);
    assert!(
        worst.2 <= 0.5 * t,
        "flap vertex {} (u, v = {:?}) is {:.3} t from the other half, {:.3} t off the straight flap",
        worst.0,
        uv[worst.0],
        worst.1 / t,
        worst.2 / t
    );
}

/// Without contact the same fold ends with the layers far closer than the paper's
/// thickness and the crease at 180°: the checks above fail on it. (Its mid-surfaces do
/// not cross: the halves stay flat and meet at the crease line, 8 nm to 1 µm apart.)
#[test]
fn fold_in_half_without_contact_violates_the_thickness() {
    let r = run(folding_sheet(false, FOLD_SECONDS, MIDDLE), DT, fold_steps());
    let x = &r.sim.state().x;
    let t = thickness();
    assert!(all_finite(x));
    let ps = pair_set(&r.sim);
    let (pair, d) = ps.closest(x, 10.0 * t).expect("the layers are in touch");
    let max_angle = *r.crease_max.last().unwrap();
    let h = crease_hinges(&r.sim, x)
        .iter()
        .map(|c| c.1.max(c.2))
        .fold(0.0, f64::max);
    let upper = 180.0 - 2.0 * (0.9 * t / (2.0 * h)).asin().to_degrees();
    eprintln!(
        "without contact: closest pair {} at {:.2e} t, {} crossing face pairs, crease up to {max_angle:.4}° (contact bound {upper:.3}°)",
        ps.describe(pair),
        d / t,
        crossing_faces(&ps.faces, x).len()
    );
    assert!(d < 0.1 * t, "closest pair {:.3} t", d / t);
    assert!(max_angle > upper, "crease {max_angle:.4}°");
}

// ---------------------------------------------------------------------------------------
// 3. Fast fold, large step
// ---------------------------------------------------------------------------------------

/// A fast fold: the whole ramp (0.05 s) inside the first step of 1/15 s. In every frame no
/// two faces cross, nothing is NaN, every pair that contact must keep apart is at least
/// 0.9 t apart and no crease closes beyond the bound of
/// `fold_in_half_keeps_the_layers_a_thickness_apart`, so the halves never passed through
/// each other between frames either (their flat halves, swapped, would show a crease
/// beyond 180° rather than crossing faces: the same fold without contact does that).
#[test]
fn fast_fold_with_large_steps_never_crosses() {
    let dt = 1.0 / 15.0;
    let duration = 0.05;
    let steps = ((duration + SETTLE_SECONDS) / dt).ceil() as usize;
    let t = thickness();
    let r = run(folding_sheet(true, duration, MIDDLE), dt, steps);
    let ps = pair_set(&r.sim);
    let h = crease_hinges(&r.sim, &r.sim.state().x)
        .iter()
        .map(|c| c.1.max(c.2))
        .fold(0.0, f64::max);
    let upper = 180.0 - 2.0 * (0.9 * t / (2.0 * h)).asin().to_degrees();
    let mut closest = f64::INFINITY;
    for (i, x) in r.frames.iter().enumerate() {
        assert!(all_finite(x), "frame {i} holds NaN");
        let c = crossing_faces(&ps.faces, x);
        assert!(
            c.is_empty(),
            "frame {i}: faces {:?} cross",
            &c[..c.len().min(5)]
        );
        if let Some((pair, d)) = ps.closest(x, t) {
            panic!("frame {i}: {} are {:.3} t apart", ps.describe(pair), d / t);
        }
        if let Some((_, d)) = ps.closest(x, 10.0 * t) {
            closest = closest.min(d);
        }
        assert!(
            r.crease_max[i] <= upper,
            "frame {i}: crease at {:.3}° beyond {upper:.3}°",
            r.crease_max[i]
        );
    }
    let max_angle = *r.crease_max.last().unwrap();
    eprintln!(
        "fast fold: {} frames, crease by frame {:?}°, closest pair {:.3} t, {} rejected sub-steps",
        r.frames.len(),
        r.crease_max.iter().map(|a| a.round()).collect::<Vec<_>>(),
        closest / t,
        r.diags.iter().map(|d| d.rejected).sum::<usize>()
    );
    // It did fold: the crease ends near 180° with the layers in touch.
    assert!(max_angle > 170.0, "crease only reached {max_angle:.3}°");
    assert!(closest < 2.0 * t, "closest pair {:.3} t", closest / t);

    // The same fold without contact swings the halves through each other.
    let off = run(folding_sheet(false, duration, MIDDLE), dt, steps);
    let swing = off
        .crease_max
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    eprintln!("without contact the crease swings to {swing:.3}°");
    assert!(swing > 180.0);
}

// ---------------------------------------------------------------------------------------
// 4. A self-intersecting start
// ---------------------------------------------------------------------------------------

/// The positions of the sheet (crease `crease` cut, nothing stepped) folded rigidly about
/// the crease line to 180° − δ, sin δ = 1.5 t / r for r the distance of the vertex nearest
/// to the line (off it): each vertex of one side is at least 1.5 t from the other side's
/// plane, as after a fold. The side to the right of the line (from → to) turns over.
fn rigidly_folded(sim: &Simulation, crease: [[f64; 2]; 2]) -> Vec<Vec3> {
    let t = thickness();
    let [a, b] = crease;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    // Signed distance from the line, negative on the right.
    let side = |p: [f64; 2]| (dx * (p[1] - a[1]) - dy * (p[0] - a[0])) / len;
    let uv = sim.mesh().uvs();
    let r_min = uv
        .iter()
        .map(|&p| side(p).abs())
        .filter(|&r| r > 1e-9)
        .fold(f64::INFINITY, f64::min);
    let delta = (1.5 * t / r_min).asin();
    let axis = Unit::new_normalize(Vec3::new(dx, dy, 0.0));
    let turn = Rotation3::from_axis_angle(&axis, -(std::f64::consts::PI - delta));
    let origin = Vec3::new(a[0], a[1], 0.0);
    uv.iter()
        .map(|&p| {
            let x = Vec3::new(p[0], p[1], 0.0);
            if side(p) >= -1e-9 {
                x
            } else {
                origin + turn * (x - origin)
            }
        })
        .collect()
}

/// Control: the rigidly folded state crosses nothing, has no pair within t, and a step
/// from it is not refused.
fn assert_folded_state_accepted(crease: [[f64; 2]; 2]) {
    let mut s = refusing_sheet(crease);
    let x = rigidly_folded(&s, crease);
    assert!(x.iter().all(|p| p.z >= 0.0), "the flap turns up");
    assert!(crossing_faces(s.model().faces(), &x).is_empty());
    let ps = pair_set(&s);
    if let Some((pair, d)) = ps.closest(&x, thickness()) {
        panic!(
            "{} are only {:.3} t apart",
            ps.describe(pair),
            d / thickness()
        );
    }
    let n = x.len();
    s.set_state(x, vec![Vec3::zeros(); n]).unwrap();
    if let Err(e) = s.step(1e-3) {
        assert!(
            !matches!(e, SimError::Step(StepError::Intersects { .. })),
            "the rigidly folded state is refused: {e}"
        );
    }
}

/// The vertex of the flap nearest to material point `at`.
fn vertex_near(sim: &Simulation, at: [f64; 2]) -> usize {
    let uv = sim.mesh().uvs();
    (0..uv.len())
        .min_by(|&a, &b| {
            let d = |v: usize| (uv[v][0] - at[0]).powi(2) + (uv[v][1] - at[1]).powi(2);
            d(a).total_cmp(&d(b))
        })
        .unwrap()
}

/// Integers of a message, in order.
fn integers(s: &str) -> Vec<usize> {
    s.split(|c: char| !c.is_ascii_digit())
        .filter(|w| !w.is_empty())
        .map(|w| w.parse().unwrap())
        .collect()
}

/// Steps from `x`, which must cross itself: the step fails naming a pair that is indeed
/// within the thickness, and leaves the state as it was.
fn assert_step_refuses(mut sim: Simulation, x: Vec<Vec3>) {
    let t = thickness();
    let faces = sim.model().faces().to_vec();
    let crossing = crossing_faces(&faces, &x);
    assert!(
        !crossing.is_empty(),
        "the test's state does not cross itself"
    );
    let v: Vec<Vec3> = (0..x.len())
        .map(|i| Vec3::new(0.0, 0.0, 1e-3 * (i % 3) as f64))
        .collect();
    sim.set_state(x, v).unwrap();
    let before = sim.state().clone();
    let err = sim
        .step(1e-3)
        .expect_err("a step from a self-intersecting state");
    let msg = err.to_string();
    let ps = pair_set(&sim);
    let near = ps.closest(&before.x, t);
    eprintln!(
        "{} crossing face pairs, {}; step: {msg}",
        crossing.len(),
        near.map_or("no pair within t".into(), |(p, d)| format!(
            "{} at {:.3} t",
            ps.describe(p),
            d / t
        ))
    );
    // Unchanged, bit for bit, whatever the error.
    let after = sim.state();
    let bits = |s: &shell_core::State| {
        s.x.iter()
            .chain(&s.v)
            .chain(&s.a)
            .flat_map(|p| p.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .chain([s.t.to_bits()])
            .collect::<Vec<u64>>()
    };
    assert!(
        bits(after) == bits(&before),
        "the failed step changed the state"
    );
    assert!(all_finite(&after.x) && all_finite(&after.v));
    let SimError::Step(StepError::Intersects {
        t: at,
        intersection,
    }) = &err
    else {
        panic!("expected StepError::Intersects, got {err:?}");
    };
    assert!(msg.contains("intersects itself"), "{msg}");
    assert_eq!(*at, before.t);
    assert!(intersection.distance <= t && intersection.distance >= 0.0);
    // The named pair: its vertices, and their distance by this file's geometry.
    let n = integers(&intersection.pair);
    let x = &before.x;
    let d = if intersection.pair.starts_with("edge [") {
        // An edge through a face: by this file's own segment–triangle test.
        let (e, fi, f) = ([n[0], n[1]], n[2], [n[3], n[4], n[5]]);
        assert_eq!(faces[fi], f, "{msg}");
        assert!(!shares_vertex(&e, &f));
        let xs = &before.x;
        let size = size_of(&[xs[e[0]], xs[e[1]], xs[f[0]], xs[f[1]], xs[f[2]]]);
        assert!(
            segment_meets_triangle(&xs[e[0]], &xs[e[1]], &xs[f[0]], &xs[f[1]], &xs[f[2]], size),
            "{msg}"
        );
        0.0
    } else if intersection.pair.starts_with("vertex") {
        assert!(msg.contains("vertex") && msg.contains("face"), "{msg}");
        let (p, f) = (n[0], [n[2], n[3], n[4]]);
        assert_eq!(faces[n[1]], f, "{msg}");
        assert!(!f.contains(&p));
        point_triangle_distance(&x[p], &x[f[0]], &x[f[1]], &x[f[2]])
    } else {
        assert!(intersection.pair.starts_with("edges"), "{msg}");
        let (a, b) = ([n[0], n[1]], [n[2], n[3]]);
        assert!(!shares_vertex(&a, &b));
        segment_distance(&x[a[0]], &x[a[1]], &x[b[0]], &x[b[1]])
    };
    assert!(
        d <= t && (d - intersection.distance).abs() <= 1e-9 * t,
        "the named pair is {d:.3e} m apart by this file's measure, {:.3e} m by the error",
        intersection.distance
    );
}

/// Folded flat, with one flap vertex pushed 0.3 mm (≈ 4 t) through the other layer. The
/// mesh is mirror-symmetric about the crease, so the pushed vertex's edges pass through the
/// other layer's edges beneath them.
#[test]
fn step_refuses_a_vertex_pushed_through_the_other_layer() {
    assert_folded_state_accepted(MIDDLE);
    let sim = refusing_sheet(MIDDLE);
    let mut x = rigidly_folded(&sim, MIDDLE);
    let p = vertex_near(&sim, [0.08, 0.025]);
    x[p].z = -3e-4;
    assert_step_refuses(sim, x);
}

/// The same about a slanted crease, so the layers' meshes do not line up: the pushed
/// vertex (1 mm through) crosses the other layer's faces away from their edges and
/// vertices, a crossing that no vertex–face or edge–edge pair within the thickness shows
/// (checked).
#[test]
fn step_refuses_a_deep_crossing() {
    let crease = [[0.043, 0.0], [0.049, HEIGHT]];
    assert_folded_state_accepted(crease);
    let sim = refusing_sheet(crease);
    let mut x = rigidly_folded(&sim, crease);
    let p = vertex_near(&sim, [0.08, 0.025]);
    x[p].z = -1e-3;
    let ps = pair_set(&sim);
    if let Some((pair, d)) = ps.closest(&x, thickness()) {
        panic!(
            "not a deep crossing: {} are {:.3} t apart",
            ps.describe(pair),
            d / thickness()
        );
    }
    assert_step_refuses(sim, x);
}

// ---------------------------------------------------------------------------------------
// 5. Determinism
// ---------------------------------------------------------------------------------------

#[test]
fn reruns_with_contact_are_bit_identical() {
    // A 0.2 s fold: the layers meet within the 30 steps.
    let go = || run(folding_sheet(true, 0.2, MIDDLE), DT, 30);
    let (a, b) = (go(), go());
    assert!(
        a.diags.iter().any(|d| d.contact_pairs > 0),
        "contact never engaged: the test would prove nothing"
    );
    for (i, (fa, fb)) in a.frames.iter().zip(&b.frames).enumerate() {
        for (v, (pa, pb)) in fa.iter().zip(fb).enumerate() {
            for k in 0..3 {
                assert_eq!(
                    pa[k].to_bits(),
                    pb[k].to_bits(),
                    "frame {i}, vertex {v}, coordinate {k}: {} vs {}",
                    pa[k],
                    pb[k]
                );
            }
        }
    }
    for (da, db) in a.diags.iter().zip(&b.diags) {
        assert_eq!(
            (da.contact_pairs, da.contact_caps, da.newton_iterations),
            (db.contact_pairs, db.contact_caps, db.newton_iterations)
        );
        assert_eq!(da.contact_min_gap.to_bits(), db.contact_min_gap.to_bits());
        assert_eq!(da.contact_energy.to_bits(), db.contact_energy.to_bits());
    }
}

// ---------------------------------------------------------------------------------------
// 6. Diagnostics
// ---------------------------------------------------------------------------------------

/// Each step's contact diagnostics against this file's closest pair at the step's end:
/// while no pair is within the barrier's reach t + ĝ there are no active pairs and no
/// energy; once one is, there are active pairs, energy, and the smallest gap is that pair's
/// distance − t, in (0, ĝ].
#[test]
fn diagnostics_report_contact() {
    let r = fold_with_contact();
    let ps = pair_set(&r.sim);
    let t = thickness();
    let g_hat = reach() - t;
    let (mut apart, mut touching) = (0, 0);
    for (i, d) in r.diags.iter().enumerate() {
        let x = &r.frames[i + 1];
        let closest = ps.closest(x, 2.0 * reach());
        let at = format!("step {i} (t = {:.2} s)", d.t);
        match closest {
            Some((pair, dist)) if dist < reach() => {
                touching += 1;
                assert!(
                    d.contact_pairs > 0,
                    "{at}: {} within reach, no pairs",
                    ps.describe(pair)
                );
                assert!(d.contact_energy > 0.0, "{at}: no contact energy");
                assert!(
                    d.contact_min_gap > 0.0 && d.contact_min_gap <= g_hat,
                    "{at}: min gap {:.3e} m outside (0, ĝ = {g_hat:.3e} m]",
                    d.contact_min_gap
                );
                assert!(
                    (d.contact_min_gap - (dist - t)).abs() <= 1e-9 * t,
                    "{at}: min gap {:.6e} m, but {} is {:.6e} m − t = {:.6e} m",
                    d.contact_min_gap,
                    ps.describe(pair),
                    dist,
                    dist - t
                );
            }
            _ => {
                let dist = closest.map_or(f64::INFINITY, |c| c.1);
                if dist >= reach() * (1.0 + 1e-9) {
                    apart += 1;
                    assert_eq!(d.contact_pairs, 0, "{at}: pairs, closest {:.3} t", dist / t);
                    assert_eq!(d.contact_energy, 0.0, "{at}");
                    assert!(
                        d.contact_min_gap > g_hat,
                        "{at}: min gap {:.3e}",
                        d.contact_min_gap
                    );
                }
            }
        }
    }
    eprintln!("{apart} steps apart, {touching} in touch");
    // Both phases are seen: the first half second is far from contact, the end in it.
    assert!(apart >= 50, "{apart} steps apart");
    assert!(touching >= 30, "{touching} steps in touch");
    assert!(r.diags[..50].iter().all(|d| d.contact_pairs == 0));
    assert!(r.diags.last().unwrap().contact_pairs > 0);
}

// ---------------------------------------------------------------------------------------
// 6. A crumple
// ---------------------------------------------------------------------------------------

/// A crumple: the sheet (0.1 × 0.03 m, left edge fixed) is wound onto its own right end.
/// The clamp, every vertex within 6 mm of the right edge, is pinned and moved rigidly: it
/// turns about its middle line (along y) at half a turn per second and moves left by its
/// perimeter (12 mm) per turn, so the paper winds onto it, one layer on the next, pressed
/// against the clamp's sharp edges. Over 2 s (one turn) the run must finish, never hold
/// NaN, never cross itself (every frame checked with the independent triangle test), keep
/// every pair at least `t` apart, and be in contact for real (measured: up to 20 pairs
/// within reach, gaps down to 0.012 t). Winding on to 1.5 turns fails (sub-steps near
/// 2·10⁻⁵ s, Newton does not converge) where the pinched layer's gap falls below 0.01 t.
#[test]
fn a_crumple_between_moving_pins_finishes_without_crossing() {
    let (width, height) = (0.1, 0.03);
    let mesh = Mesh::rectangle(width, height, Resolution::EdgeLength(EDGE)).unwrap();
    let mut p = SolverParams::new(Integrator::BackwardEuler);
    p.contact = Some(ContactParams::default());
    let mut sim = Simulation::new(mesh, kami(), ModelOptions::default(), p).unwrap();
    sim.pin_where(|q| q[0] < 1e-9);
    let core = 0.006;
    let clamp: Vec<(usize, Vec3)> = sim
        .mesh()
        .vertices()
        .filter(|&v| sim.mesh().uv(v)[0] > width - core - 1e-9)
        .map(|v| (v.idx(), sim.state().x[v.idx()]))
        .collect();
    let axis_x = width - core / 2.0;
    let t = thickness();
    let (dt, steps) = (0.01, 200);
    let ps = pair_set(&sim);
    let (mut most_pairs, mut smallest_gap) = (0, f64::INFINITY);
    for i in 1..=steps {
        let theta = std::f64::consts::PI * i as f64 * dt;
        let shift = 2.0 * core * theta / (2.0 * std::f64::consts::PI);
        let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), -theta);
        for &(v, x0) in &clamp {
            let at =
                turn * (x0 - Vec3::new(axis_x, 0.0, 0.0)) + Vec3::new(axis_x - shift, 0.0, 0.0);
            sim.pin_at(v, at).unwrap();
        }
        let d = sim.step(dt).unwrap_or_else(|e| panic!("step {i}: {e}"));
        let x = &sim.state().x;
        assert!(all_finite(x), "step {i}: NaN");
        let c = crossing_faces(&ps.faces, x);
        assert!(
            c.is_empty(),
            "step {i}: faces {:?} cross",
            &c[..c.len().min(5)]
        );
        if let Some((pair, d)) = ps.closest(x, t) {
            panic!("step {i}: {} are {:.3} t apart", ps.describe(pair), d / t);
        }
        most_pairs = most_pairs.max(d.contact_pairs);
        smallest_gap = smallest_gap.min(d.contact_min_gap);
    }
    eprintln!(
        "crumple: up to {most_pairs} pairs within reach, smallest gap {:.3} t",
        smallest_gap / t
    );
    assert!(
        most_pairs >= 10,
        "only {most_pairs} pairs ever came within reach"
    );
    assert!(
        smallest_gap < 0.1 * t,
        "the layers never pressed: gap {:.3} t",
        smallest_gap / t
    );
}
