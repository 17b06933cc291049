//! Gradients and Hessians against central finite differences: per element and globally, on
//! seeded random configurations. Step h = 1e-5 × the element size: the truncation error
//! (~(h/L)² ≈ 1e-10) and the rounding error (~ε L/h ≈ 1e-11) are both far below the 1e-6
//! tolerance. Run with `--nocapture` to see the worst errors measured.

use crate::common::*;
use fold_mesh::{Crease, EdgeKind, InsertOptions, Mesh, Resolution};
use nalgebra::{Rotation3, Unit};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use shell_core::energy::*;
use shell_core::{
    AngleParam, CreaseModel, DenseSink, Material, MembraneModel, ModelOptions, ShellModel, Vec3,
};
use shell_core::{Eval, Hessian};

const TOL: f64 = 1e-6;
const TRIALS: usize = 300;

fn paper() -> Material {
    Material::preset("printer-paper").unwrap()
}

/// A membrane configuration: rest triangle and a strained, rotated, translated placement.
fn rand_face(r: &mut ChaCha8Rng, scale: f64) -> (FaceRest, [Vec3; 3]) {
    let uv = rand_rest_triangle(r, scale);
    let rest = FaceRest::new(uv).unwrap();
    let rot = rand_rotation(r);
    let t = rand_vec(r, scale);
    // A random deformation gradient near a rotation: up to ±30% strain.
    let mut x = [Vec3::zeros(); 3];
    let f = nalgebra::Matrix3x2::from_fn(|i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        id + r.random_range(-0.3..0.3)
    });
    for a in 0..3 {
        let u = nalgebra::Vector2::new(uv[a][0], uv[a][1]);
        x[a] = rot * (f * u) + t;
    }
    (rest, x)
}

fn check_membrane(model: MembraneModel, seed: u64) -> (f64, f64) {
    let mut r = rng(seed);
    let p = MembraneParams::from_material(&paper());
    let (mut worst_g, mut worst_h) = (0.0f64, 0.0f64);
    for _ in 0..TRIALS {
        let scale = 0.01;
        let (rest, x) = rand_face(&mut r, scale);
        let energy = |v: &[f64]| {
            let xs = unflatten(v);
            let mut g = Vec9::zeros();
            membrane_kernel(
                model,
                &rest,
                &p,
                &[xs[0], xs[1], xs[2]],
                &mut g,
                None,
                Hessian::Exact,
            )
        };
        let grad = |v: &[f64]| {
            let xs = unflatten(v);
            let mut g = Vec9::zeros();
            membrane_kernel(
                model,
                &rest,
                &p,
                &[xs[0], xs[1], xs[2]],
                &mut g,
                None,
                Hessian::Exact,
            );
            g.as_slice().to_vec()
        };
        let mut g = Vec9::zeros();
        let mut h = Mat9::zeros();
        let e = membrane_kernel(model, &rest, &p, &x, &mut g, Some(&mut h), Hessian::Exact);
        assert!(e.is_finite());
        let xf = flatten(&x);
        let step = 1e-5 * scale;
        let eg = rel_err(g.as_slice(), &fd_gradient(&energy, &xf, step));
        let eh = rel_err(h.as_slice(), &fd_jacobian(&grad, &xf, step));
        assert!(
            eg < TOL && eh < TOL,
            "{model:?}: gradient {eg:e}, Hessian {eh:e} at {x:?}"
        );
        worst_g = worst_g.max(eg);
        worst_h = worst_h.max(eh);
    }
    (worst_g, worst_h)
}

#[test]
fn membrane_stvk_derivatives_match_finite_differences() {
    let (g, h) = check_membrane(MembraneModel::StVenantKirchhoff, 1);
    eprintln!("StVK membrane: worst relative error gradient {g:.2e}, Hessian {h:.2e}");
}

#[test]
fn membrane_neo_hookean_derivatives_match_finite_differences() {
    let (g, h) = check_membrane(MembraneModel::NeoHookean, 2);
    eprintln!("neo-Hookean membrane: worst relative error gradient {g:.2e}, Hessian {h:.2e}");
}

/// A hinge with rest quad (edge length `scale`), placed in 3D with dihedral angle near
/// `theta`, noise and a random rigid motion; returns the rest data pieces and positions.
fn rand_hinge(r: &mut ChaCha8Rng, scale: f64, theta: f64) -> ([[f64; 2]; 4], [Vec3; 4]) {
    let s2 = r.random_range(-0.3..1.3);
    let s3 = r.random_range(-0.3..1.3);
    let h2 = r.random_range(0.3..1.2);
    let h3 = r.random_range(0.3..1.2);
    let uv = [
        [0.0, 0.0],
        [scale, 0.0],
        [s2 * scale, h2 * scale],
        [s3 * scale, -h3 * scale],
    ];
    let mut x = uv.map(|p| Vec3::new(p[0], p[1], 0.0));
    // Valley positive: x3 (at negative y) lifted to +z, i.e. rotated about +x by −θ.
    let rot_b = Rotation3::from_axis_angle(&Vec3::x_axis(), -theta);
    x[3] = rot_b * x[3];
    let rot = rand_rotation(r);
    let t = rand_vec(r, scale);
    for v in x.iter_mut() {
        *v = rot * (*v + rand_vec(r, 0.02 * scale)) + t;
    }
    (uv, x)
}

fn hinge_stiffness(uv: &[[f64; 2]; 4]) -> f64 {
    let a = |p: [f64; 2], q: [f64; 2], s: [f64; 2]| {
        0.5 * ((q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0] - p[0])).abs()
    };
    let l = (uv[1][0] - uv[0][0]).hypot(uv[1][1] - uv[0][1]);
    bending_coefficient(
        paper().bending_stiffness(),
        l,
        a(uv[0], uv[1], uv[2]),
        a(uv[1], uv[0], uv[3]),
    )
}

#[test]
fn dihedral_angle_matches_construction_and_its_derivatives_match_fd() {
    let mut r = rng(3);
    let (mut wg, mut wh) = (0.0f64, 0.0f64);
    for _ in 0..TRIALS {
        let scale = 0.01;
        let theta = r.random_range(-2.8..2.8);
        let (_, x) = rand_hinge(&mut r, scale, theta);
        let f = |v: &[f64]| {
            let xs = unflatten(v);
            dihedral_angle(&[xs[0], xs[1], xs[2], xs[3]])
        };
        let gf = |v: &[f64]| {
            let xs = unflatten(v);
            let mut g = Vec12::zeros();
            dihedral_angle_derivatives(&[xs[0], xs[1], xs[2], xs[3]], &mut g, None).unwrap();
            g.as_slice().to_vec()
        };
        let mut g = Vec12::zeros();
        let mut h = Mat12::zeros();
        let th = dihedral_angle_derivatives(&x, &mut g, Some(&mut h)).unwrap();
        assert!((th - dihedral_angle(&x)).abs() < 1e-12);
        // The noise moves θ a little from the construction angle.
        assert!((th - theta).abs() < 0.25, "θ = {th}, constructed {theta}");
        let xf = flatten(&x);
        let step = 1e-5 * scale;
        let eg = rel_err(g.as_slice(), &fd_gradient(&f, &xf, step));
        let eh = rel_err(h.as_slice(), &fd_jacobian(&gf, &xf, step));
        assert!(eg < TOL && eh < TOL, "θ: gradient {eg:e}, Hessian {eh:e}");
        wg = wg.max(eg);
        wh = wh.max(eh);
    }
    eprintln!("dihedral angle: worst relative error gradient {wg:.2e}, Hessian {wh:.2e}");
}

fn check_hinge(param: AngleParam, seed: u64, max_theta: f64, crease: Option<f64>) -> (f64, f64) {
    let mut r = rng(seed);
    let (mut wg, mut wh) = (0.0f64, 0.0f64);
    for _ in 0..TRIALS {
        let scale = 0.01;
        let theta = r.random_range(-max_theta..max_theta);
        let (uv, x) = rand_hinge(&mut r, scale, theta);
        let rest = r.random_range(-max_theta..max_theta);
        let c = match crease {
            None => hinge_stiffness(&uv),
            Some(kappa) => CreaseModel::Torsional { kappa }.coefficient(&paper(), scale, 1.0, 1.0),
        };
        let p = HingeParams::new(c, rest, param).unwrap();
        let f = |v: &[f64]| {
            let xs = unflatten(v);
            hinge_energy_only(&p, &[xs[0], xs[1], xs[2], xs[3]]).unwrap()
        };
        let gf = |v: &[f64]| {
            let xs = unflatten(v);
            let mut g = Vec12::zeros();
            hinge_energy(&p, &[xs[0], xs[1], xs[2], xs[3]], &mut g, None).unwrap();
            g.as_slice().to_vec()
        };
        let mut g = Vec12::zeros();
        let mut h = Mat12::zeros();
        let e = hinge_energy(&p, &x, &mut g, Some(&mut h)).unwrap();
        assert!((e - f(&flatten(&x))).abs() <= 1e-12 * e.abs().max(1e-300));
        let xf = flatten(&x);
        let step = 1e-5 * scale;
        let eg = rel_err(g.as_slice(), &fd_gradient(&f, &xf, step));
        let eh = rel_err(h.as_slice(), &fd_jacobian(&gf, &xf, step));
        assert!(
            eg < TOL && eh < TOL,
            "{param:?}: gradient {eg:e}, Hessian {eh:e}"
        );
        wg = wg.max(eg);
        wh = wh.max(eh);
    }
    (wg, wh)
}

#[test]
fn hinge_theta_form_derivatives_match_finite_differences() {
    let (g, h) = check_hinge(AngleParam::Theta, 4, 2.8, None);
    eprintln!("hinge θ form: worst relative error gradient {g:.2e}, Hessian {h:.2e}");
}

#[test]
fn hinge_tan_form_derivatives_match_finite_differences() {
    let (g, h) = check_hinge(AngleParam::Tan, 5, 2.6, None);
    eprintln!("hinge tan form: worst relative error gradient {g:.2e}, Hessian {h:.2e}");
}

#[test]
fn crease_derivatives_match_finite_differences() {
    let (g, h) = check_hinge(AngleParam::Theta, 6, 2.8, Some(0.05));
    eprintln!("crease (torsional, θ form): worst relative error gradient {g:.2e}, Hessian {h:.2e}");
    let (g, h) = check_hinge(AngleParam::Tan, 7, 2.6, Some(0.05));
    eprintln!(
        "crease (torsional, tan form): worst relative error gradient {g:.2e}, Hessian {h:.2e}"
    );
}

/// A small creased sheet with every kind of element.
fn small_model(crease: CreaseModel, membrane: MembraneModel) -> (ShellModel, Mesh) {
    let mut mesh = Mesh::rectangle(0.03, 0.02, Resolution::EdgeLength(0.008)).unwrap();
    let fold = mesh.new_fold_id();
    mesh.insert_segment(
        [0.0, 0.004],
        [0.03, 0.017],
        Crease::new(fold, 90.0),
        &InsertOptions::default(),
    )
    .unwrap();
    let opts = ModelOptions {
        membrane,
        crease,
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        point_forces: vec![
            (1, Vec3::new(0.01, -0.02, 0.03)),
            (3, Vec3::new(0.0, 0.0, -0.01)),
        ],
        ..ModelOptions::default()
    };
    (ShellModel::new(&mesh, &paper(), &opts).unwrap(), mesh)
}

fn check_global(crease: CreaseModel, membrane: MembraneModel, seed: u64) -> (f64, f64) {
    let (mut model, mesh) = small_model(crease, membrane);
    assert!(mesh
        .hinges()
        .iter()
        .any(|h| matches!(h.kind, EdgeKind::Crease(_))));
    let min_edge = mesh
        .edges()
        .map(|e| mesh.edge_length(e))
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "small mesh: {} faces, shortest edge {min_edge:.2e} m",
        mesh.n_faces()
    );
    let mut r = rng(seed);
    let (mut wg, mut wh) = (0.0f64, 0.0f64);
    for trial in 0..20 {
        // Mixed parametrisations and random rest angles.
        for i in 0..model.hinges().len() {
            let p = if (i + trial) % 3 == 0 {
                AngleParam::Tan
            } else {
                AngleParam::Theta
            };
            model.set_rest_angle(i, 0.0).unwrap();
            model.set_angle_param(i, p).unwrap();
            model.set_rest_angle(i, r.random_range(-2.0..2.0)).unwrap();
        }
        // A bent, noisy, rigidly moved configuration.
        let rot = rand_rotation(&mut r);
        let kappa = r.random_range(-40.0..40.0);
        let axis = Unit::new_normalize(Vec3::new(r.random_range(-1.0..1.0), 1.0, 0.0));
        let x: Vec<Vec3> = model
            .rest_positions()
            .iter()
            .map(|p| {
                let along = p.dot(&axis);
                let across = p - axis.into_inner() * along;
                let bent = Rotation3::from_axis_angle(&axis, kappa * across.norm() * 0.1) * p;
                rot * (bent + rand_vec(&mut r, 1e-4))
            })
            .collect();
        let xf = flatten(&x);
        let f = |v: &[f64]| model.energy(&unflatten(v)).unwrap().total();
        let gf = |v: &[f64]| model.gradient(&unflatten(v)).unwrap().1;
        let mut sink = DenseSink::new(model.n_vertices());
        let e = model
            .eval(&x, Eval::Hessian(Hessian::Exact), &mut sink)
            .unwrap();
        let (e2, g) = model.gradient(&x).unwrap();
        assert!((e.total() - e2.total()).abs() <= 1e-12 * e.total().abs());
        assert_eq!(g, sink.grad);
        let step = 1e-5 * min_edge;
        let eg = rel_err(&sink.grad, &fd_gradient(&f, &xf, step));
        let eh = rel_err(&sink.hess, &fd_jacobian(&gf, &xf, step));
        assert!(
            eg < TOL && eh < TOL,
            "global: gradient {eg:e}, Hessian {eh:e}"
        );
        wg = wg.max(eg);
        wh = wh.max(eh);
    }
    (wg, wh)
}

#[test]
fn global_model_derivatives_match_finite_differences() {
    for (crease, membrane, seed) in [
        (CreaseModel::default(), MembraneModel::StVenantKirchhoff, 8),
        (CreaseModel::HingeFactor(3.0), MembraneModel::NeoHookean, 9),
        (
            CreaseModel::Torsional { kappa: 0.1 },
            MembraneModel::StVenantKirchhoff,
            10,
        ),
    ] {
        let (g, h) = check_global(crease, membrane, seed);
        eprintln!(
            "global ({crease:?}, {membrane:?}): worst relative error gradient {g:.2e}, Hessian {h:.2e}"
        );
    }
}
