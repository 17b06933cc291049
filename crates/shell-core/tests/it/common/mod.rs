//! Shared helpers: seeded random configurations and finite differences.
#![allow(dead_code)]

use nalgebra::{Rotation3, Unit};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shell_core::Vec3;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

pub fn rand_vec(r: &mut ChaCha8Rng, scale: f64) -> Vec3 {
    Vec3::new(
        r.random_range(-1.0..1.0),
        r.random_range(-1.0..1.0),
        r.random_range(-1.0..1.0),
    ) * scale
}

/// A uniformly random rotation (axis uniform on the sphere, angle uniform in [0, π)).
pub fn rand_rotation(r: &mut ChaCha8Rng) -> Rotation3<f64> {
    loop {
        let v = rand_vec(r, 1.0);
        let n = v.norm();
        if n > 0.1 && n < 1.0 {
            let angle = r.random_range(0.0..std::f64::consts::PI);
            return Rotation3::from_axis_angle(&Unit::new_normalize(v), angle);
        }
    }
}

/// Central finite-difference gradient of `f` at `x` (flattened) with step `h`.
pub fn fd_gradient(f: &dyn Fn(&[f64]) -> f64, x: &[f64], h: f64) -> Vec<f64> {
    let mut xp = x.to_vec();
    (0..x.len())
        .map(|i| {
            xp[i] = x[i] + h;
            let fp = f(&xp);
            xp[i] = x[i] - h;
            let fm = f(&xp);
            xp[i] = x[i];
            (fp - fm) / (2.0 * h)
        })
        .collect()
}

/// Central finite-difference Jacobian of `g` (column j = ∂g/∂x_j), column-major.
pub fn fd_jacobian(g: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    let mut xp = x.to_vec();
    let mut out = Vec::with_capacity(n * n);
    for j in 0..n {
        xp[j] = x[j] + h;
        let gp = g(&xp);
        xp[j] = x[j] - h;
        let gm = g(&xp);
        xp[j] = x[j];
        out.extend(gp.iter().zip(&gm).map(|(a, b)| (a - b) / (2.0 * h)));
    }
    out
}

/// max |a − b| / max |b| (the error of `a` relative to the reference `b`'s scale).
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(scale > 0.0, "reference is identically zero");
    diff / scale
}

pub fn flatten(x: &[Vec3]) -> Vec<f64> {
    x.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
}

pub fn unflatten(x: &[f64]) -> Vec<Vec3> {
    x.chunks(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}

/// A "random" material-space triangle, counter-clockwise, not too thin, edge ~ `scale`.
pub fn rand_rest_triangle(r: &mut ChaCha8Rng, scale: f64) -> [[f64; 2]; 3] {
    loop {
        let p: Vec<[f64; 2]> = (0..3)
            .map(|_| {
                [
                    r.random_range(-1.0..1.0) * scale,
                    r.random_range(-1.0..1.0) * scale,
                ]
            })
            .collect();
        let o =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        let l2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        let lmax = l2(p[0], p[1]).max(l2(p[1], p[2])).max(l2(p[0], p[2]));
        if o > 0.3 * lmax {
            return [p[0], p[1], p[2]];
        }
    }
}

/// A grid of `nx` × `ny` cells of `cell` metres with lower-left corner at `origin`, appended
/// to `uv` and `tris`.
pub fn grid(
    uv: &mut Vec<[f64; 2]>,
    tris: &mut Vec<[u32; 3]>,
    origin: [f64; 2],
    nx: usize,
    ny: usize,
    cell: f64,
) {
    let base = uv.len() as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            uv.push([origin[0] + i as f64 * cell, origin[1] + j as f64 * cell]);
        }
    }
    let id = |i: usize, j: usize| base + (j * (nx + 1) + i) as u32;
    for j in 0..ny {
        for i in 0..nx {
            tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
}
