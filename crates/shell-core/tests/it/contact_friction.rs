//! Friction between layers (`shell_core::contact::friction`).
//!
//! - the closest-point weights against brute-force closest points (their combination is the
//!   vector between the closest points, so its length is the pair's distance);
//! - the friction potential's gradient and Hessian against central finite differences,
//!   sticking (slip below ε) and sliding (beyond), and the Coulomb bound: once sliding, the
//!   force on the point of a point–triangle pair has magnitude μλ, tangent to the contact;
//! - a flap of kami resting on a pinned, tilted sheet under gravity: below the friction
//!   angle it stays (creep under the stated bound over 1 s), above it slides as the closed
//!   form of a block on an incline does (the backward-Euler sum of it, as the sliding
//!   motion is uniformly accelerated), and without friction it slides at `g sin θ`.

use fold_mesh::Mesh;
use nalgebra::{Rotation3, Vector3};
use rand::Rng;
use shell_core::contact::distance::{edge_edge_type, point_triangle_type, squared_distance};
use shell_core::contact::friction::{closest_weights, f0, FrictionPair};
use shell_core::contact::ContactParams;
use shell_core::{Integrator, Material, ModelOptions, Simulation, SolverParams, Vec3};

use crate::common::{grid, rng};

/// Distance between a point and a triangle by dense sampling of the triangle (an upper bound
/// that converges on the distance).
fn sampled_pt(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3, n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..=n {
        for j in 0..=n - i {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            let q = a + u * (b - a) + v * (c - a);
            best = best.min((p - q).norm());
        }
    }
    best
}

fn sampled_ee(x: &[Vec3; 4], n: usize) -> f64 {
    let mut best = f64::INFINITY;
    for i in 0..=n {
        for j in 0..=n {
            let (s, r) = (i as f64 / n as f64, j as f64 / n as f64);
            let a = x[0] + s * (x[1] - x[0]);
            let b = x[2] + r * (x[3] - x[2]);
            best = best.min((a - b).norm());
        }
    }
    best
}

fn rand_v(r: &mut impl Rng, s: f64) -> Vec3 {
    Vec3::new(
        r.random_range(-s..s),
        r.random_range(-s..s),
        r.random_range(-s..s),
    )
}

#[test]
fn closest_weights_span_the_distance_between_closest_points() {
    let mut r = rng(41);
    for k in 0..400 {
        let x: [Vec3; 4] = std::array::from_fn(|_| rand_v(&mut r, 1.0));
        let point_triangle = k % 2 == 0;
        let ty = if point_triangle {
            point_triangle_type(&x[0], &x[1], &x[2], &x[3])
        } else {
            edge_edge_type(&x[0], &x[1], &x[2], &x[3])
        };
        let w = closest_weights(ty, &x);
        let v: Vec3 = (0..4).map(|i| w[i] * x[i]).sum();
        let d = squared_distance(ty, &x).sqrt();
        assert!(
            (v.norm() - d).abs() <= 1e-9 * (1.0 + d),
            "case {k}: {} vs {d}",
            v.norm()
        );
        // The weights are closest points: each primitive's weights are a convex combination.
        let split = if point_triangle { 1 } else { 2 };
        let (first, second) = w.split_at(split);
        assert!(
            (first.iter().sum::<f64>() - 1.0).abs() < 1e-12,
            "case {k}: {w:?}"
        );
        assert!(
            (second.iter().sum::<f64>() + 1.0).abs() < 1e-12,
            "case {k}: {w:?}"
        );
        assert!(
            first.iter().all(|&a| a >= -1e-12) && second.iter().all(|&a| a <= 1e-12),
            "case {k}: {w:?}"
        );
        // And closest: no sampled pair of points is nearer.
        let sampled = if point_triangle {
            sampled_pt(&x[0], &x[1], &x[2], &x[3], 200)
        } else {
            sampled_ee(&x, 400)
        };
        assert!(d <= sampled + 1e-12, "case {k}: {d} > sampled {sampled}");
        assert!(
            sampled - d < 2e-2,
            "case {k}: {d} far below sampled {sampled}"
        );
    }
}

/// A point 1 mm above a triangle of 5 mm edges, or two crossing edges 1 mm apart; the pair
/// pushed apart with 1 N.
fn contact_pair(r: &mut impl Rng, point_triangle: bool) -> ([Vec3; 4], FrictionPair) {
    let e = 5e-3;
    let x: [Vec3; 4] = if point_triangle {
        [
            Vec3::new(1e-3, 1e-3, 1e-3),
            Vec3::zeros(),
            Vec3::new(e, 0.0, 0.0),
            Vec3::new(0.0, e, 0.0),
        ]
    } else {
        [
            Vec3::new(-e / 2.0, 0.0, 1e-3),
            Vec3::new(e / 2.0, 0.0, 1e-3),
            Vec3::new(0.0, -e / 2.0, 0.0),
            Vec3::new(0.0, e / 2.0, 0.0),
        ]
    };
    let rot = Rotation3::from_euler_angles(r.random(), r.random(), r.random());
    let x = x.map(|p| rot * p + Vec3::new(0.01, -0.02, 0.03));
    let ty = if point_triangle {
        point_triangle_type(&x[0], &x[1], &x[2], &x[3])
    } else {
        edge_edge_type(&x[0], &x[1], &x[2], &x[3])
    };
    (x, FrictionPair::lag([0, 1, 2, 3], ty, &x, 1.0, 0.4))
}

fn flat(x: &[Vec3; 4]) -> Vec<f64> {
    x.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

fn quad(v: &[f64]) -> [Vec3; 4] {
    std::array::from_fn(|i| Vec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]))
}

#[test]
fn friction_derivatives_match_finite_differences_sticking_and_sliding() {
    let mut r = rng(42);
    let eps = 1e-6;
    let mut worst: f64 = 0.0;
    for k in 0..40 {
        let (x0, f) = contact_pair(&mut r, k % 2 == 0);
        // Slips of 0.3 ε (sticking) and 5 ε (sliding), in a random direction.
        let scale = if k % 4 < 2 { 0.3 * eps } else { 5.0 * eps };
        let dir = rand_v(&mut r, 1.0).normalize();
        let x: [Vec3; 4] = std::array::from_fn(|i| x0[i] + scale * dir * (i as f64 - 1.5));
        let y = f.slip(&x).norm();
        assert!(y > 0.0, "case {k}: no slip");
        let (_, g, h) = f.eval(&x, eps, true);
        let xv = flat(&x);
        let step = 1e-4 * y.min(eps);
        let energy = |v: &[f64]| f.eval(&quad(v), eps, false).0;
        let grad = |v: &[f64]| f.eval(&quad(v), eps, true).1;
        let gscale = g.norm().max(1e-300);
        let hscale = h.norm().max(1e-300);
        for i in 0..12 {
            let (mut p, mut m) = (xv.clone(), xv.clone());
            p[i] += step;
            m[i] -= step;
            let fd = (energy(&p) - energy(&m)) / (2.0 * step);
            let err = (fd - g[i]).abs() / gscale;
            worst = worst.max(err);
            assert!(
                err < 1e-6,
                "case {k} grad {i}: {fd} vs {} (slip {y:.2e})",
                g[i]
            );
            let fd_col = (grad(&p) - grad(&m)) / (2.0 * step);
            let err = (fd_col - h.column(i)).norm() / hscale;
            worst = worst.max(err);
            assert!(
                err < 1e-6,
                "case {k} Hessian column {i}: error {err:.2e} (slip {y:.2e})"
            );
        }
        // Positive-semidefinite.
        let min_eig = h.symmetric_eigen().eigenvalues.min();
        assert!(min_eig >= -1e-9 * hscale, "case {k}: eigenvalue {min_eig}");
    }
    println!("friction derivatives: worst relative error {worst:.2e}");
}

#[test]
fn sliding_friction_has_the_coulomb_magnitude_and_opposes_the_slip() {
    let mut r = rng(43);
    let eps = 1e-6;
    for k in 0..20 {
        let (x0, f) = contact_pair(&mut r, true);
        let dir = rand_v(&mut r, 1.0);
        let mut x = x0;
        x[0] += 10.0 * eps * dir.normalize();
        let u = f.slip(&x);
        let (d, g, _) = f.eval(&x, eps, true);
        let force = -Vec3::new(g[0], g[1], g[2]);
        assert!(
            (force.norm() - 0.4).abs() < 1e-12,
            "case {k}: |F| = {}",
            force.norm()
        );
        assert!(
            (force.normalize() + u.normalize()).norm() < 1e-9,
            "case {k}"
        );
        assert!((d - 0.4 * u.norm()).abs() < 1e-15, "case {k}");
        // The smoothing is C¹ at ε.
        assert!((f0(eps * (1.0 - 1e-9), eps) - eps).abs() < 1e-14);
    }
}

// ---------------------------------------------------------------------------------------
// A flap on a tilted sheet
// ---------------------------------------------------------------------------------------

const G: f64 = 9.81;
const DT: f64 = 0.01;
/// The base: 24 × 4 cells of 1 cm along the slope (x) and across it; the flap 3 × 3 cells,
/// at u > 0.4 in the flat sheet.
const CELL: f64 = 0.01;
const BASE: (usize, usize) = (24, 4);
const FLAP: usize = 3;
const FLAP_U: f64 = 0.4;

/// The flap's down-slope travel (m) after each of `steps` steps of `DT` (0 first) on a sheet
/// tilted by `tilt_deg` (about the y axis, so that x runs down the slope), with friction
/// coefficient `mu` (`None`: the material's).
fn flap_travel(tilt_deg: f64, mu: Option<f64>, steps: usize) -> Vec<f64> {
    let mut uv = Vec::new();
    let mut tris = Vec::new();
    grid(&mut uv, &mut tris, [0.0, 0.0], BASE.0, BASE.1, CELL);
    let n_base = uv.len();
    // Far from the base in the flat sheet, so that its pairs with the base count.
    grid(&mut uv, &mut tris, [FLAP_U, 0.0], FLAP, FLAP, CELL);
    let mesh = Mesh::from_triangles(uv.clone(), &tris).unwrap();
    let material = Material::preset("kami").unwrap();
    let t = material.thickness();
    let mut params = SolverParams::new(Integrator::BackwardEuler);
    params.contact = Some(ContactParams {
        friction: mu,
        ..ContactParams::default()
    });
    let options = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -G)),
        ..ModelOptions::default()
    };
    let mut sim = Simulation::new(mesh, material, options, params).unwrap();
    // The flap, turned by 30° about the normal (its edges not parallel to the base's), is
    // laid on the flat base near one end, 1.4 t above it (inside the barrier's range), and
    // settles there for 0.2 s; then the whole scene is tilted about y, so that x runs
    // downhill, and let go from rest.
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
    let flap_centre = Vec3::new(FLAP_U + 1.5 * CELL, 1.5 * CELL, 0.0);
    let seat = Vec3::new(3.0 * CELL, 2.0 * CELL, 1.4 * t);
    let x: Vec<Vec3> = uv
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = Vec3::new(p[0], p[1], 0.0);
            if i < n_base {
                q
            } else {
                turn * (q - flap_centre) + seat
            }
        })
        .collect();
    let n = x.len();
    sim.set_state(x, vec![Vec3::zeros(); n]).unwrap();
    let on_base = |p: [f64; 2]| p[0] < FLAP_U - CELL;
    sim.pin_where(on_base);
    for i in 0..20 {
        sim.step(DT)
            .unwrap_or_else(|e| panic!("settling step {i}: {e}"));
    }
    let tilt = Rotation3::from_axis_angle(&Vector3::y_axis(), tilt_deg.to_radians());
    let x: Vec<Vec3> = sim.state().x.iter().map(|p| tilt * p).collect();
    sim.set_state(x, vec![Vec3::zeros(); n]).unwrap();
    sim.pin_where(on_base);
    let downhill = tilt * Vec3::x();
    let centre = |sim: &Simulation| -> Vec3 {
        sim.state().x[n_base..].iter().sum::<Vec3>() / (n - n_base) as f64
    };
    let start = centre(&sim);
    let mut travel = vec![0.0];
    for i in 0..steps {
        sim.step(DT)
            .unwrap_or_else(|e| panic!("step {i} at {tilt_deg}°: {e}"));
        travel.push((centre(&sim) - start).dot(&downhill));
    }
    travel
}

#[test]
fn a_flap_below_the_friction_angle_stays_put() {
    // μ = 0.4: the friction angle is 21.8°. At 10° the flap would slide 0.85 m in 1 s
    // without friction; the stated bound on creep is the stick speed times the time,
    // 10⁻⁴ m/s × 1 s = 0.1 mm (the smoothing lets a layer held by a share r < 1 of its
    // sliding friction creep at (1 − √(1 − r)) times the stick speed).
    for tilt in [10.0f64, 20.0] {
        let travel = *flap_travel(tilt, None, 100).last().unwrap();
        println!("flap at {tilt}°, μ = 0.4, 1 s: travel {travel:.3e} m");
        assert!(
            travel.abs() < 1e-4,
            "at {tilt}° the flap crept {travel:.3e} m in 1 s"
        );
    }
}

/// A block on an incline slides with `a = g (sin θ − μ cos θ)`. The flap's acceleration is
/// measured over steps 5–20 (velocities from positions, as backward Euler defines them):
/// the release from rest is left out, as in its first step the flap, let go where it sat
/// on a level sheet, presses on the base with up to twice its weight's normal component (the
/// barrier's force varies by that much within the Newton tolerance of its position, 10⁻⁸ m,
/// so the first lagged normal force is that uncertain).
#[test]
fn a_flap_above_the_friction_angle_slides_as_a_block_on_an_incline() {
    let (first, last) = (5, 20);
    for (tilt, mu) in [(25.0f64, 0.4f64), (35.0, 0.4), (50.0, 0.4), (35.0, 0.0)] {
        let x = flap_travel(tilt, Some(mu), last);
        let v = |k: usize| (x[k] - x[k - 1]) / DT;
        let a = (v(last) - v(first)) / ((last - first) as f64 * DT);
        let th = tilt.to_radians();
        let expected = G * (th.sin() - mu * th.cos());
        println!("flap at {tilt}°, μ = {mu}: acceleration {a:.4} m/s², block {expected:.4} m/s²");
        assert!(
            (a - expected).abs() < 0.05 * expected,
            "μ = {mu} at {tilt}°: acceleration {a:.4} m/s², a block's {expected:.4} m/s²"
        );
    }
}
