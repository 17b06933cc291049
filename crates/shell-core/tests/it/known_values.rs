//! Closed-form energies computed by hand: flat sheet, uniform stretch and shear of a unit
//! square, and the single hinge rotated about its edge.

use std::f64::consts::PI;

use fold_mesh::{Mesh, Resolution};
use shell_core::{
    AngleParam, CoreError, Material, MembraneModel, ModelOptions, NullSink, ShellModel, Vec3,
};
use shell_core::{Eval, Hessian};

fn paper() -> Material {
    Material::preset("printer-paper").unwrap()
}

#[test]
fn flat_sheet_has_zero_energy_and_gradient() {
    let mesh = Mesh::rectangle(0.2, 0.1, Resolution::EdgeLength(0.01)).unwrap();
    let m = paper();
    let model = ShellModel::new(&mesh, &m, &ModelOptions::default()).unwrap();
    let x = model.rest_positions().to_vec();
    let (e, g) = model.gradient(&x).unwrap();
    assert_eq!(e.bend, 0.0);
    assert_eq!(e.crease, 0.0);
    // Rounding in FᵀF gives strains of ~1e-16: energies ~ E t A 1e-32.
    let scale = m.stretching_stiffness() * mesh.sheet_area();
    assert!(e.stretch.abs() <= 1e-24 * scale, "stretch {}", e.stretch);
    let gmax = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(
        gmax <= 1e-12 * m.stretching_stiffness() * 0.01,
        "gradient {gmax}"
    );
    assert!(model.angles(&x).iter().all(|&a| a == 0.0));
}

/// The unit square (two triangles) deformed by the affine map `x ↦ f·x` in the plane.
fn unit_square_energy(f: [[f64; 2]; 2], membrane: MembraneModel) -> (f64, f64) {
    let mesh = Mesh::rectangle(1.0, 1.0, Resolution::Minimal).unwrap();
    let opts = ModelOptions {
        membrane,
        ..ModelOptions::default()
    };
    let model = ShellModel::new(&mesh, &paper(), &opts).unwrap();
    let x: Vec<Vec3> = model
        .rest_positions()
        .iter()
        .map(|p| {
            Vec3::new(
                f[0][0] * p.x + f[0][1] * p.y,
                f[1][0] * p.x + f[1][1] * p.y,
                0.0,
            )
        })
        .collect();
    let e = model.energy(&x).unwrap();
    assert_eq!(e.bend, 0.0);
    (e.stretch, e.total())
}

/// St. Venant–Kirchhoff energy t·A·[α/2 tr(E)² + β tr(E²)] of a unit square with Green strain
/// `e` (symmetric 2×2), by hand.
fn stvk_by_hand(e: [[f64; 2]; 2]) -> f64 {
    let m = paper();
    let tr = e[0][0] + e[1][1];
    let tr_e2 = e[0][0] * e[0][0] + e[1][1] * e[1][1] + 2.0 * e[0][1] * e[1][0];
    m.thickness() * 1.0 * (0.5 * m.lame_alpha() * tr * tr + m.lame_beta() * tr_e2)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(a.abs())
}

#[test]
fn uniform_stretch_of_a_unit_square() {
    // x' = 1.1 x (both directions): F = 1.1 I, E = (1.21 − 1)/2 I = 0.105 I.
    let (s, total) = unit_square_energy([[1.1, 0.0], [0.0, 1.1]], MembraneModel::StVenantKirchhoff);
    let expected = stvk_by_hand([[0.105, 0.0], [0.0, 0.105]]);
    assert!(close(s, expected, 1e-12), "{s} vs {expected}");
    assert_eq!(s, total);
    // x' = 1.1 x, y' = y: E = diag(0.105, 0).
    let (s, _) = unit_square_energy([[1.1, 0.0], [0.0, 1.0]], MembraneModel::StVenantKirchhoff);
    let expected = stvk_by_hand([[0.105, 0.0], [0.0, 0.0]]);
    assert!(close(s, expected, 1e-12), "{s} vs {expected}");
}

#[test]
fn shear_of_a_unit_square() {
    // x' = x + 0.1 y: F = [[1, 0.1], [0, 1]], C = FᵀF = [[1, 0.1], [0.1, 1.01]],
    // E = [[0, 0.05], [0.05, 0.005]].
    let (s, _) = unit_square_energy([[1.0, 0.1], [0.0, 1.0]], MembraneModel::StVenantKirchhoff);
    let expected = stvk_by_hand([[0.0, 0.05], [0.05, 0.005]]);
    assert!(close(s, expected, 1e-12), "{s} vs {expected}");
}

#[test]
fn neo_hookean_stretch_of_a_unit_square() {
    // F = 1.1 I: tr C = 2.42, J = 1.21: W = t[β/2 (tr C − 2) − β ln J + α/2 (ln J)²].
    let m = paper();
    let (s, _) = unit_square_energy([[1.1, 0.0], [0.0, 1.1]], MembraneModel::NeoHookean);
    let lj = 1.21f64.ln();
    let expected = m.thickness()
        * (0.5 * m.lame_beta() * 0.42 - m.lame_beta() * lj + 0.5 * m.lame_alpha() * lj * lj);
    assert!(close(s, expected, 1e-12), "{s} vs {expected}");
}

/// The single hinge: faces (0,1,2), (1,0,3), V0 = (0,0,0), V1 = (1,0,0), V2 = (0.5,1,0), rest
/// V3 = (0.5,−1,0).
fn single_hinge(param: AngleParam) -> ShellModel {
    let mesh = Mesh::from_triangles(
        vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1.0], [0.5, -1.0]],
        &[[0, 1, 2], [1, 0, 3]],
    )
    .unwrap();
    let opts = ModelOptions {
        angle_param: param,
        ..ModelOptions::default()
    };
    let model = ShellModel::new(&mesh, &paper(), &opts).unwrap();
    assert_eq!(model.hinges().len(), 1);
    model
}

/// V3 rotated about the x axis to (0.5, −cos θ, −sin θ): it sinks to −z, away from the front,
/// while V2 stays in the plane: a mountain fold, so the valley-positive angle is −θ.
fn rotated(theta: f64) -> Vec<Vec3> {
    vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.5, 1.0, 0.0),
        Vec3::new(0.5, -theta.cos(), -theta.sin()),
    ]
}

#[test]
fn single_hinge_closed_form_theta() {
    let model = single_hinge(AngleParam::Theta);
    let d = paper().bending_stiffness();
    // k = D/6, |ē| = 1, Ā₁ = Ā₂ = 1/2: W = (D/6)·3·1²/1·θ² = (D/2) θ².
    for deg in [30.0f64, 90.0, 150.0, 179.0] {
        let t = deg.to_radians();
        let x = rotated(t);
        let a = model.angles(&x)[0];
        assert!((a + t).abs() < 1e-12, "{deg}°: angle {a}, expected {}", -t);
        let e = model.energy(&x).unwrap();
        let expected = 0.5 * d * t * t;
        assert!(
            close(e.bend, expected, 1e-12),
            "{deg}°: {} vs {expected}",
            e.bend
        );
        // Face B only rotates: no stretching beyond rounding.
        assert!(e.stretch.abs() < 1e-20 * paper().stretching_stiffness());
        // The valley fold the other way round: V3 rising to +z gives +θ.
        let mut xv = x.clone();
        xv[3].z = -xv[3].z;
        assert!((model.angles(&xv)[0] - t).abs() < 1e-12);
    }
}

#[test]
fn single_hinge_closed_form_with_rest_angle() {
    let mut model = single_hinge(AngleParam::Theta);
    let d = paper().bending_stiffness();
    model.set_rest_angle(0, (-60f64).to_radians()).unwrap();
    for deg in [30.0f64, 90.0, 150.0, 179.0] {
        let t = deg.to_radians();
        let e = model.energy(&rotated(t)).unwrap();
        let dt = -t - (-60f64).to_radians();
        assert!(close(e.bend, 0.5 * d * dt * dt, 1e-12), "{deg}°");
    }
}

#[test]
fn single_hinge_closed_form_tan() {
    let mut model = single_hinge(AngleParam::Tan);
    let d = paper().bending_stiffness();
    for deg in [30.0f64, 90.0, 150.0, 179.0, 179.9] {
        let t = deg.to_radians();
        let e = model.energy(&rotated(t)).unwrap();
        let phi = 2.0 * (-t / 2.0).tan();
        let expected = 0.5 * d * phi * phi;
        assert!(
            close(e.bend, expected, 1e-9),
            "{deg}°: {} vs {expected}",
            e.bend
        );
    }
    // With the rest angle at the current angle, the energy vanishes even at 179.9°.
    for deg in [179.0f64, 179.9] {
        let t = deg.to_radians();
        model.set_rest_angle(0, -t).unwrap();
        let e = model.energy(&rotated(t)).unwrap();
        assert!(e.bend.abs() < 1e-12 * d, "{deg}°: {}", e.bend);
    }
}

#[test]
fn tan_form_at_and_near_180_degrees() {
    let mut model = single_hinge(AngleParam::Tan);
    // Rest angles: 179° and 179.9° are accepted, ±180° rejected with a clear error.
    for deg in [179.0f64, 179.9, -179.9] {
        model.set_rest_angle(0, deg.to_radians()).unwrap();
    }
    for deg in [180.0f64, -180.0, 181.0] {
        let err = model.set_rest_angle(0, deg.to_radians()).unwrap_err();
        assert!(
            matches!(err, CoreError::InvalidRestAngle { hinge: 0, .. }),
            "{err}"
        );
        assert!(err.to_string().contains("tan"), "{err}");
    }
    assert!(model.set_rest_angle(0, f64::NAN).is_err());
    // The last accepted value is kept.
    assert!((model.rest_angles()[0] - (-179.9f64).to_radians()).abs() < 1e-15);
    model.set_rest_angle(0, 0.0).unwrap();

    // Current angle: huge but finite at 179° and 179.9°, growing like tan²(θ/2) …
    let d = paper().bending_stiffness();
    let e179 = model.energy(&rotated(179f64.to_radians())).unwrap().total();
    let e1799 = model
        .energy(&rotated(179.9f64.to_radians()))
        .unwrap()
        .total();
    assert!(e179.is_finite() && e1799.is_finite());
    assert!(e179 > 1e4 * d && e1799 > 50.0 * e179, "{e179} {e1799}");
    // … and +∞ (the barrier) exactly at 180°, with zero, finite derivatives.
    let x180 = rotated(PI);
    let e = model.energy(&x180).unwrap();
    assert_eq!(e.bend, f64::INFINITY);
    assert_eq!(e.total(), f64::INFINITY);
    let (eg, g) = model.gradient(&x180).unwrap();
    assert_eq!(eg.bend, f64::INFINITY);
    assert!(g.iter().all(|v| v.is_finite()));
    let mut sink = NullSink;
    assert_eq!(
        model
            .eval(&x180, Eval::Hessian(Hessian::Exact), &mut sink)
            .unwrap()
            .bend,
        f64::INFINITY
    );

    // The θ form accepts ±180° as a rest angle and is finite there.
    let mut theta = single_hinge(AngleParam::Theta);
    theta.set_rest_angle(0, PI).unwrap();
    assert!(theta.set_rest_angle(0, 3.2).is_err());
    let e = theta.energy(&x180).unwrap();
    assert!(e.bend.is_finite());
    // Switching a hinge at 180° rest to the tan form is refused.
    assert!(theta.set_angle_param(0, AngleParam::Tan).is_err());
    assert_eq!(theta.angle_param(0), AngleParam::Theta);
}

#[test]
fn tan_form_stiffness_near_180_degrees() {
    // At θ = θ̄ the energy Hessian is 2c φ'(θ̄)² ∇θ∇θᵀ with φ' = 1/cos²(θ/2), whose Frobenius
    // norm is 2c φ'² |∇θ|². With ∇θ from `single_hinge_angle_gradient_by_hand`,
    // |∇θ|² = 3 + cos t, so the norm grows by (3 + cos t)/(4 cos⁴(t/2)) against the flat sheet.
    struct HingeHessian(f64);
    impl shell_core::ElementSink for HingeHessian {
        fn add(&mut self, verts: &[usize], _: f64, _: &[f64], hess: Option<&[f64]>) {
            if verts.len() == 4 {
                self.0 = hess.unwrap().iter().map(|v| v * v).sum::<f64>().sqrt();
            }
        }
    }
    let hess_norm = |deg: f64| {
        let mut model = single_hinge(AngleParam::Tan);
        let t = deg.to_radians();
        model.set_rest_angle(0, -t).unwrap();
        let mut sink = HingeHessian(f64::NAN);
        model
            .eval(&rotated(t), Eval::Hessian(Hessian::Exact), &mut sink)
            .unwrap();
        sink.0
    };
    let flat = hess_norm(0.0);
    for deg in [179.0f64, 179.9] {
        let t = deg.to_radians();
        let expected = (3.0 + t.cos()) / (4.0 * (t / 2.0).cos().powi(4));
        let ratio = hess_norm(deg) / flat;
        assert!(
            (ratio / expected - 1.0).abs() < 1e-3,
            "{deg}°: {ratio:e} vs {expected:e}"
        );
    }
}

#[test]
fn single_hinge_angle_gradient_by_hand() {
    use shell_core::energy::{dihedral_angle_derivatives, Vec12};
    // θ = −t (a mountain fold). g_A = L n_A/|n_A|² = (0, 0, 1), g_B̃ = (0, sin t, −cos t),
    // s_A = s_B = ½, so ∇θ = [½(0, sin t, −1 − cos t), the same, (0, 0, 1), (0, −sin t, cos t)]:
    // lifting x2 makes the fold less of a mountain (∂θ/∂z2 = +1).
    for deg in [30.0f64, 90.0, 150.0, 179.0] {
        let t = deg.to_radians();
        let x = rotated(t);
        let mut g = Vec12::zeros();
        let theta = dihedral_angle_derivatives(&[x[0], x[1], x[2], x[3]], &mut g, None).unwrap();
        assert!((theta + t).abs() < 1e-12);
        let (st, ct) = t.sin_cos();
        let expected = [
            0.0,
            0.5 * st,
            0.5 * (-1.0 - ct),
            0.0,
            0.5 * st,
            0.5 * (-1.0 - ct),
            0.0,
            0.0,
            1.0,
            0.0,
            -st,
            ct,
        ];
        for (i, e) in expected.iter().enumerate() {
            assert!(
                (g[i] - e).abs() < 1e-12,
                "{deg}°: ∂θ[{i}] = {}, expected {e}",
                g[i]
            );
        }
    }
}
