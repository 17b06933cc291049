//! Projected (positive-semidefinite) element Hessians for projected Newton, and the θ-form
//! angle unwrapping that keeps hinge energies continuous through ±180°.

use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shell_core::energy::{
    dihedral_angle, hinge_energy_mode, membrane_kernel, unwrap_angle, AngleParam, FaceRest,
    HingeParams, MembraneModel, MembraneParams,
};
use shell_core::{Material, Vec3};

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
            let e1 = membrane_kernel(model, &rest, &p, &x, &mut g1, Some(&mut h1), false);
            let e2 = membrane_kernel(model, &rest, &p, &x, &mut g2, Some(&mut h2), true);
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
        false,
    );
    membrane_kernel(
        MembraneModel::StVenantKirchhoff,
        &rest,
        &p,
        &x,
        &mut g,
        Some(&mut h2),
        true,
    );
    assert_eq!(h1, h2);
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
