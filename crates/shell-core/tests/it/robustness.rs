//! Degenerate and extreme configurations give finite values or a clear error, never a silent
//! NaN.

use std::f64::consts::PI;

use fold_mesh::Mesh;
use shell_core::energy::{
    hinge_energy, stvk, AngleParam, FaceRest, HingeParams, Mat12, Mat9, MembraneParams, Vec12, Vec9,
};
use shell_core::{
    CoreError, Element, ElementSink, Material, MembraneModel, ModelOptions, ShellModel, Vec3,
};
use shell_core::{Eval, Hessian};

/// A sink that fails on any NaN it is handed.
struct NanCheck(usize);
impl ElementSink for NanCheck {
    fn add(&mut self, verts: &[usize], energy: f64, grad: &[f64], hess: Option<&[f64]>) {
        assert!(!energy.is_nan(), "NaN energy at {verts:?}");
        assert!(
            grad.iter().all(|v| v.is_finite()),
            "bad gradient at {verts:?}"
        );
        if let Some(h) = hess {
            assert!(h.iter().all(|v| v.is_finite()), "bad Hessian at {verts:?}");
        }
        self.0 += 1;
    }
}

fn two_faces(membrane: MembraneModel, param: AngleParam) -> ShellModel {
    let mesh = Mesh::from_triangles(
        vec![[0.0, 0.0], [0.01, 0.0], [0.005, 0.01], [0.005, -0.01]],
        &[[0, 1, 2], [1, 0, 3]],
    )
    .unwrap();
    let opts = ModelOptions {
        membrane,
        angle_param: param,
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        ..ModelOptions::default()
    };
    ShellModel::new(&mesh, &Material::preset("kami").unwrap(), &opts).unwrap()
}

fn base() -> Vec<Vec3> {
    vec![
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.01, 0.0, 0.0),
        Vec3::new(0.005, 0.01, 0.0),
        Vec3::new(0.005, -0.01, 0.0),
    ]
}

#[test]
fn near_zero_area_faces_are_finite() {
    for param in [AngleParam::Theta, AngleParam::Tan] {
        let model = two_faces(MembraneModel::StVenantKirchhoff, param);
        for height in [1e-6, 1e-10, 1e-14, 1e-18] {
            let mut x = base();
            x[2] = Vec3::new(0.005, height, 0.3 * height);
            let mut sink = NanCheck(0);
            let e = model
                .eval(&x, Eval::Hessian(Hessian::Exact), &mut sink)
                .unwrap();
            assert!(e.total().is_finite(), "height {height}: {e:?}");
            assert_eq!(sink.0, 2 + 1 + 4);
        }
    }
}

#[test]
fn zero_area_face_is_a_clear_error_for_the_hinge_and_finite_for_the_membrane() {
    let model = two_faces(MembraneModel::StVenantKirchhoff, AngleParam::Theta);
    let mut x = base();
    x[2] = Vec3::new(0.02, 0.0, 0.0); // on the edge's line
    let err = model.gradient(&x).unwrap_err();
    match &err {
        CoreError::Degenerate {
            element: Element::Hinge { index: 0, verts },
            ..
        } => {
            assert_eq!(verts.len(), 4)
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("hinge 0"), "{err}");
    assert!(err.to_string().contains("zero area"), "{err}");
    assert!(model.energy(&x).is_err());
    // The membrane kernel alone is a polynomial: finite.
    let m = Material::preset("kami").unwrap();
    let rest = FaceRest::new([[0.0, 0.0], [0.01, 0.0], [0.005, 0.01]]).unwrap();
    let mut g = Vec9::zeros();
    let mut h = Mat9::zeros();
    let e = stvk(
        &rest,
        &MembraneParams::from_material(&m),
        &[x[0], x[1], x[2]],
        &mut g,
        Some(&mut h),
    );
    assert!(e.is_finite() && g.iter().all(|v| v.is_finite()) && h.iter().all(|v| v.is_finite()));
}

#[test]
fn coincident_vertices() {
    let model = two_faces(MembraneModel::StVenantKirchhoff, AngleParam::Theta);
    // Edge ends coincide.
    let mut x = base();
    x[1] = x[0];
    let err = model
        .eval(&x, Eval::Hessian(Hessian::Exact), &mut NanCheck(0))
        .unwrap_err();
    assert!(err.to_string().contains("zero length"), "{err}");
    // All four vertices at one point.
    let x = vec![Vec3::new(1.0, 2.0, 3.0); 4];
    assert!(matches!(
        model.energy(&x),
        Err(CoreError::Degenerate { .. })
    ));
    // The kernel reports degeneracy and leaves finite outputs.
    let p = HingeParams::new(1.0, 0.5, AngleParam::Tan).unwrap();
    let mut g = Vec12::zeros();
    let mut h = Mat12::zeros();
    assert!(hinge_energy(&p, &[x[0], x[1], x[2], x[3]], &mut g, Some(&mut h)).is_err());
    assert!(g.iter().chain(h.iter()).all(|v| v.is_finite()));
}

#[test]
fn collapsed_face_is_the_neo_hookean_barrier() {
    let model = two_faces(MembraneModel::NeoHookean, AngleParam::Theta);
    // The kernel: a triangle collapsed onto a line is +∞ with zero derivatives.
    let m = Material::preset("kami").unwrap();
    let rest = FaceRest::new([[0.0, 0.0], [0.01, 0.0], [0.005, 0.01]]).unwrap();
    let mut g = Vec9::zeros();
    let mut h = Mat9::zeros();
    let x = [
        Vec3::zeros(),
        Vec3::new(0.01, 0.0, 0.0),
        Vec3::new(0.03, 0.0, 0.0),
    ];
    let e = shell_core::energy::neo_hookean(
        &rest,
        &MembraneParams::from_material(&m),
        &x,
        &mut g,
        Some(&mut h),
    );
    assert_eq!(e, f64::INFINITY);
    assert!(g.iter().chain(h.iter()).all(|&v| v == 0.0));
    // Through the model: a tiny but nonzero area is finite and large.
    let mut xs = base();
    xs[2] = Vec3::new(0.005, 1e-9, 0.0);
    let e = model.energy(&xs).unwrap();
    assert!(e.stretch.is_finite() && e.stretch > 0.0);
}

#[test]
fn theta_through_plus_minus_pi() {
    // V3 rotated about the edge through 180° and beyond (the flaps pass through each other).
    let d = Material::preset("kami").unwrap().bending_stiffness();
    for param in [AngleParam::Theta, AngleParam::Tan] {
        let model = two_faces(MembraneModel::StVenantKirchhoff, param);
        let mut prev: Option<f64> = None;
        for i in 0..=400 {
            let deg: f64 = 170.0 + 20.0 * i as f64 / 400.0;
            let t = deg.to_radians();
            let mut x = base();
            x[3] = Vec3::new(0.005, -0.01 * t.cos(), -0.01 * t.sin());
            let a = model.angles(&x)[0];
            assert!(a.abs() <= PI && a.is_finite());
            // Mountain side before 180°, wrapped to the valley side after.
            if deg < 179.99 {
                assert!(a < 0.0 && (a + t).abs() < 1e-9, "{deg}: {a}");
            } else if deg > 180.01 {
                assert!(a > 0.0 && (a - (2.0 * PI - t)).abs() < 1e-9, "{deg}: {a}");
            }
            let mut sink = NanCheck(0);
            match model.eval(&x, Eval::Hessian(Hessian::Exact), &mut sink) {
                Ok(e) => {
                    assert!(!e.total().is_nan());
                    if param == AngleParam::Theta {
                        assert!(e.bend.is_finite());
                        assert!((e.bend - 0.5 * d * a * a).abs() <= 1e-9 * e.bend.max(d));
                    } else if e.bend.is_finite() {
                        let phi = 2.0 * (a / 2.0).tan();
                        assert!((e.bend - 0.5 * d * phi * phi).abs() <= 1e-9 * e.bend);
                    } else {
                        assert!(PI - a.abs() <= 1e-12, "+∞ away from the barrier at {deg}°");
                    }
                    if let Some(p) = prev {
                        // The tan form's energy rises monotonically towards 180°.
                        if param == AngleParam::Tan && deg < 180.0 {
                            assert!(e.bend >= p);
                        }
                    }
                    prev = Some(e.bend);
                }
                Err(e) => panic!("{deg}°: {e}"),
            }
        }
    }
}

#[test]
fn bad_positions_are_errors() {
    let model = two_faces(MembraneModel::StVenantKirchhoff, AngleParam::Theta);
    let mut x = base();
    x[2].y = f64::NAN;
    assert!(matches!(
        model.energy(&x),
        Err(CoreError::NonFinitePosition { vertex: 2, .. })
    ));
    x[2].y = f64::INFINITY;
    assert!(matches!(
        model.gradient(&x),
        Err(CoreError::NonFinitePosition { vertex: 2, .. })
    ));
    assert!(matches!(
        model.energy(&base()[..3]),
        Err(CoreError::PositionCount {
            expected: 4,
            got: 3
        })
    ));
}

#[test]
fn overflowing_positions_are_reported_not_nan() {
    // Positions so large that squared lengths overflow: the first element evaluated (face 0)
    // reports a non-finite energy by name instead of passing NaN on.
    let model = two_faces(MembraneModel::StVenantKirchhoff, AngleParam::Theta);
    let x: Vec<Vec3> = base().iter().map(|p| p * 1e160).collect();
    for result in [
        model.eval(&x, Eval::Hessian(Hessian::Exact), &mut NanCheck(0)),
        model.energy(&x),
    ] {
        match result {
            Err(CoreError::NotFinite {
                element: Element::Face { index: 0, .. },
                what,
            }) => {
                assert_eq!(what, "energy")
            }
            other => panic!("unexpected {other:?}"),
        }
    }
}
