//! Projected (positive-semidefinite) element Hessians for projected Newton, and the θ-form
//! angle unwrapping that keeps hinge energies continuous through ±180°.

use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shell_core::energy::{
    dihedral_angle, hinge_energy_mode, membrane_kernel, unwrap_angle, AngleParam, FaceRest,
    HingeParams, MembraneModel, MembraneParams,
};
use shell_core::{Hessian, Material, Vec3};

fn min_eig<const N: usize>(h: &SMatrix<f64, N, N>) -> (f64, f64) {
    let d = nalgebra::DMatrix::from_column_slice(N, N, h.as_slice());
    let e = d.symmetric_eigen().eigenvalues;
    (e.min(), e.abs().max())
}

#[test]
fn projected_membrane_hessians_are_psd_and_exact_in_tension() {
    let mat = Material::preset("printer-paper").unwrap();
    let p = MembraneParams::from_material(&mat);
    let rest = FaceRest::new([[0.0, 0.0], [0.01, 0.0], [0.004, 0.009]]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst: f64 = 0.0;
    let mut exact_indefinite = 0;
    for model in [MembraneModel::StVenantKirchhoff, MembraneModel::NeoHookean] {
        for _ in 0..200 {
            // Random compressions, stretches and rotations out of plane.
            let x: [Vec3; 3] = [[0.0, 0.0], [0.01, 0.0], [0.004, 0.009]].map(|q| {
                Vec3::new(
                    q[0] * rng.random_range(0.6..1.3),
                    q[1] * rng.random_range(0.6..1.3),
                    rng.random_range(-0.003..0.003),
                )
            });
            let (mut g1, mut g2) = (SVector::<f64, 9>::zeros(), SVector::<f64, 9>::zeros());
            let (mut h1, mut h2) = (SMatrix::<f64, 9, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
            let e1 = membrane_kernel(model, &rest, &p, &x, &mut g1, Some(&mut h1), Hessian::Exact);
            let e2 = membrane_kernel(
                model,
                &rest,
                &p,
                &x,
                &mut g2,
                Some(&mut h2),
                Hessian::Projected,
            );
            if !e1.is_finite() {
                continue;
            }
            assert_eq!(e1, e2, "projection must not change the energy");
            assert_eq!(g1, g2, "projection must not change the gradient");
            let (m, scale) = min_eig(&h2);
            worst = worst.min(m / scale);
            if min_eig(&h1).0 < -1e-9 * scale {
                exact_indefinite += 1;
            }
        }
    }
    assert!(
        worst > -1e-10,
        "projected membrane Hessian has eigenvalue {worst} (relative)"
    );
    assert!(
        exact_indefinite > 20,
        "the test must include indefinite cases, found {exact_indefinite}"
    );
    // In tension the exact StVK Hessian is already PSD and the projection leaves it alone.
    let x =
        [[0.0, 0.0], [0.01, 0.0], [0.004, 0.009]].map(|q| Vec3::new(1.1 * q[0], 1.05 * q[1], 0.0));
    let (mut g, mut h1, mut h2) = (
        SVector::<f64, 9>::zeros(),
        SMatrix::<f64, 9, 9>::zeros(),
        SMatrix::<f64, 9, 9>::zeros(),
    );
    membrane_kernel(
        MembraneModel::StVenantKirchhoff,
        &rest,
        &p,
        &x,
        &mut g,
        Some(&mut h1),
        Hessian::Exact,
    );
    membrane_kernel(
        MembraneModel::StVenantKirchhoff,
        &rest,
        &p,
        &x,
        &mut g,
        Some(&mut h2),
        Hessian::Projected,
    );
    assert_eq!(h1, h2);
}

/// Without its stress term the membrane Hessian keeps the energy, the gradient and the
/// in-plane (material) stiffness, and loses exactly the stretched membrane's out-of-plane
/// stiffness, which is measured here from energies alone.
#[test]
fn the_membrane_hessian_without_stress_drops_exactly_the_geometric_stiffness() {
    let mat = Material::preset("kami").unwrap();
    let p = MembraneParams::from_material(&mat);
    let rest = FaceRest::new([[0.0, 0.0], [0.01, 0.0], [0.004, 0.009]]).unwrap();
    let flat = |sx: f64, sy: f64| {
        [[0.0, 0.0], [0.01, 0.0], [0.004, 0.009]].map(|q| Vec3::new(sx * q[0], sy * q[1], 0.0))
    };
    let hessians = |model, x: &[Vec3; 3]| {
        let mut out = Vec::new();
        for kind in [Hessian::Exact, Hessian::NoMembraneStress] {
            let (mut g, mut h) = (SVector::<f64, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
            let e = membrane_kernel(model, &rest, &p, x, &mut g, Some(&mut h), kind);
            out.push((e, g, h));
        }
        out
    };
    for model in [MembraneModel::StVenantKirchhoff, MembraneModel::NeoHookean] {
        // At rest there is no stress: both kinds agree.
        let at_rest = hessians(model, &flat(1.0, 1.0));
        assert_eq!(at_rest[0].2, at_rest[1].2, "{model:?} at rest");
        let x = flat(1.02, 1.01);
        let h = hessians(model, &x);
        assert_eq!(h[0].0, h[1].0, "{model:?}: the energy");
        assert_eq!(h[0].1, h[1].1, "{model:?}: the gradient");
        let scale = h[0].2.abs().max();
        for a in 0..3 {
            for c in 0..3 {
                // The stress term of block (a, c) is m I: out of plane it is all there is.
                let m = h[0].2[(3 * a + 2, 3 * c + 2)];
                for i in 0..3 {
                    for j in 0..3 {
                        let (r, k) = (3 * a + i, 3 * c + j);
                        let without = h[1].2[(r, k)];
                        if i == 2 || j == 2 {
                            assert_eq!(without, 0.0, "{model:?} ({r}, {k})");
                        }
                        let expected = if i == j { m } else { 0.0 };
                        assert!(
                            (h[0].2[(r, k)] - without - expected).abs() <= 1e-12 * scale,
                            "{model:?} ({r}, {k}): the difference must be the stress term m I"
                        );
                    }
                }
            }
        }
        // The out-of-plane stiffness of vertex a from energies (second difference along z)
        // is what the exact Hessian has there and the one without stress lacks.
        for a in 0..3 {
            let eps = 1e-6;
            let energy = |dz: f64| {
                let mut y = x;
                y[a].z += dz;
                let (mut g, mut hh) = (SVector::<f64, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
                membrane_kernel(model, &rest, &p, &y, &mut g, Some(&mut hh), Hessian::Exact)
            };
            let fd = (energy(eps) - 2.0 * energy(0.0) + energy(-eps)) / (eps * eps);
            let exact = h[0].2[(3 * a + 2, 3 * a + 2)];
            assert!(exact > 0.0, "{model:?}: tension stiffens out of plane");
            assert!(
                (fd - exact).abs() <= 1e-4 * exact,
                "{model:?} vertex {a}: second difference {fd:e}, exact Hessian {exact:e}"
            );
        }
    }
}

fn hinge_at(theta: f64) -> [Vec3; 4] {
    // Edge along x; x2 in the xy plane on +y, x3 rotated by θ about the edge (valley positive
    // turns x3 up to +z).
    [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.4, 1.0, 0.0),
        Vec3::new(0.6, -theta.cos(), theta.sin()),
    ]
}

#[test]
fn projected_hinge_hessians_are_psd() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut worst: f64 = 0.0;
    for param in [AngleParam::Theta, AngleParam::Tan] {
        for _ in 0..200 {
            let rest = rng.random_range(-3.0..3.0);
            let p = HingeParams::new(1e-3, rest, param).unwrap();
            let mut x = hinge_at(rng.random_range(-3.0..3.0));
            for v in x.iter_mut() {
                *v += Vec3::new(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                );
            }
            let (mut g1, mut g2) = (SVector::<f64, 12>::zeros(), SVector::<f64, 12>::zeros());
            let (mut h1, mut h2) = (
                SMatrix::<f64, 12, 12>::zeros(),
                SMatrix::<f64, 12, 12>::zeros(),
            );
            let e1 = hinge_energy_mode(&p, &x, &mut g1, Some(&mut h1), false).unwrap();
            let e2 = hinge_energy_mode(&p, &x, &mut g2, Some(&mut h2), true).unwrap();
            if !e1.is_finite() {
                continue;
            }
            assert_eq!((e1, g1), (e2, g2));
            let (m, scale) = min_eig(&h2);
            if scale > 0.0 {
                worst = worst.min(m / scale);
            }
        }
    }
    assert!(
        worst > -1e-10,
        "projected hinge Hessian has eigenvalue {worst} (relative)"
    );
}

#[test]
fn theta_form_energy_is_continuous_through_180_degrees_with_branch_tracking() {
    let rest = 170f64.to_radians();
    let mut p = HingeParams::new(1.0, rest, AngleParam::Theta).unwrap();
    let mut g = SVector::<f64, 12>::zeros();
    let mut prev: Option<f64> = None;
    // Fold from 170° through 180° to 190° in small steps, tracking the branch as a solver does.
    for k in 0..=40 {
        let theta = (170.0 + 0.5 * k as f64).to_radians();
        let x = hinge_at(theta);
        let raw = dihedral_angle(&x);
        assert!(raw.abs() <= std::f64::consts::PI + 1e-12);
        let e = hinge_energy_mode(&p, &x, &mut g, None, false).unwrap();
        let want = (theta - rest).powi(2);
        assert!(
            (e - want).abs() < 1e-9,
            "θ = {:.1}°: energy {e}, want {want}",
            theta.to_degrees()
        );
        if let Some(pe) = prev {
            assert!(
                (e - pe).abs() < 0.01,
                "energy jumped at {:.1}°",
                theta.to_degrees()
            );
        }
        prev = Some(e);
        p.set_branch(unwrap_angle(raw, p.branch()));
    }
    // Without tracking (branch 0) the same 190° configuration reads as −170°.
    let fresh = HingeParams::new(1.0, rest, AngleParam::Theta).unwrap();
    let e = hinge_energy_mode(&fresh, &hinge_at(190f64.to_radians()), &mut g, None, false).unwrap();
    assert!((e - (340f64.to_radians()).powi(2)).abs() < 1e-9);
}
