//! The assembled model: element streaming, loads, masses, crease coefficients, rest angles,
//! errors.

use fold_mesh::{Crease, EdgeKind, InsertOptions, Mesh, Resolution};
use shell_core::energy::{bending_coefficient, BENDING_CALIBRATION};
use shell_core::{
    AngleParam, CoreError, CreaseModel, DenseSink, ElementSink, Material, ModelOptions, ShellModel,
    TripletSink, Vec3,
};
use shell_core::{Eval, Hessian};

/// Records every element call.
#[derive(Default)]
struct Recorder {
    calls: Vec<(Vec<usize>, f64, usize, bool)>,
}
impl ElementSink for Recorder {
    fn add(&mut self, verts: &[usize], energy: f64, grad: &[f64], hess: Option<&[f64]>) {
        assert_eq!(grad.len(), 3 * verts.len());
        if let Some(h) = hess {
            assert_eq!(h.len(), grad.len() * grad.len());
        }
        self.calls
            .push((verts.to_vec(), energy, grad.len(), hess.is_some()));
    }
}

fn creased_mesh() -> Mesh {
    let mut mesh = Mesh::rectangle(0.05, 0.04, Resolution::EdgeLength(0.01)).unwrap();
    let fold = mesh.new_fold_id();
    mesh.insert_segment(
        [0.0, 0.02],
        [0.05, 0.02],
        Crease::new(fold, 150.0),
        &InsertOptions::default(),
    )
    .unwrap();
    mesh
}

fn deformed(model: &ShellModel) -> Vec<Vec3> {
    model
        .rest_positions()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            p + Vec3::new(
                1e-4 * (i as f64).sin(),
                2e-4 * (i as f64 * 0.7).cos(),
                3e-3 * p.x,
            )
        })
        .collect()
}

#[test]
fn eval_streams_every_element_and_sums_to_the_breakdown() {
    let mesh = creased_mesh();
    let m = Material::preset("kami").unwrap();
    let forces = vec![
        (0, Vec3::new(1.0, 0.0, 0.0)),
        (2, Vec3::new(0.0, 0.0, -2.0)),
    ];
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        point_forces: forces.clone(),
        ..ModelOptions::default()
    };
    let model = ShellModel::new(&mesh, &m, &opts).unwrap();
    let x = deformed(&model);
    for hessian in [false, true] {
        let mut rec = Recorder::default();
        let eval = if hessian {
            Eval::Hessian(Hessian::Exact)
        } else {
            Eval::Gradient
        };
        let e = model.eval(&x, eval, &mut rec).unwrap();
        let nf = mesh.n_faces();
        let nh = model.hinges().len();
        let nv = model.n_vertices();
        assert_eq!(rec.calls.len(), nf + nh + nv + forces.len());
        assert!(rec.calls[..nf]
            .iter()
            .all(|c| c.0.len() == 3 && c.3 == hessian));
        assert!(rec.calls[nf..nf + nh]
            .iter()
            .all(|c| c.0.len() == 4 && c.3 == hessian));
        assert!(rec.calls[nf + nh..].iter().all(|c| c.0.len() == 1 && !c.3));
        let sum: f64 = rec.calls.iter().map(|c| c.1).sum();
        assert!((sum - e.total()).abs() <= 1e-12 * sum.abs().max(e.stretch));
        let stretch: f64 = rec.calls[..nf].iter().map(|c| c.1).sum();
        assert!((stretch - e.stretch).abs() <= 1e-14 * stretch);
        assert!(e.crease > 0.0 && e.bend > 0.0);
        // Loads by hand.
        let masses = model.lumped_masses();
        let grav: f64 = masses.iter().zip(&x).map(|(mv, p)| mv * 9.81 * p.z).sum();
        assert!((e.gravity - grav).abs() <= 1e-14 * grav.abs().max(1e-30));
        let ext: f64 = forces.iter().map(|(v, f)| -f.dot(&x[*v])).sum();
        assert!((e.external - ext).abs() <= 1e-15);
    }
}

#[test]
fn lumped_masses_add_up_to_the_sheet_mass() {
    let mesh = creased_mesh();
    let m = Material::preset("cardstock").unwrap();
    let model = ShellModel::new(&mesh, &m, &ModelOptions::default()).unwrap();
    let masses = model.lumped_masses();
    assert_eq!(masses.len(), model.n_vertices());
    let total: f64 = masses.iter().sum();
    let expected = m.mass_per_area() * 0.05 * 0.04;
    assert!((total - expected).abs() <= 1e-12 * expected);
    assert!(masses.iter().all(|&v| v > 0.0));
}

#[test]
fn gravity_gradient_is_weight_and_point_forces_push() {
    let mesh = Mesh::rectangle(0.02, 0.02, Resolution::Minimal).unwrap();
    let m = Material::preset("printer-paper").unwrap();
    let f = Vec3::new(0.5, -0.25, 1.0);
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        point_forces: vec![(3, f)],
        ..ModelOptions::default()
    };
    let model = ShellModel::new(&mesh, &m, &opts).unwrap();
    let x = model.rest_positions().to_vec();
    let (_, g) = model.gradient(&x).unwrap();
    let masses = model.lumped_masses();
    for v in 0..4 {
        // At rest the elastic gradient vanishes: only the loads remain.
        let mut expect = Vec3::new(0.0, 0.0, 9.81 * masses[v]);
        if v == 3 {
            expect -= f;
        }
        for d in 0..3 {
            assert!((g[3 * v + d] - expect[d]).abs() <= 1e-9 * expect.norm());
        }
    }
    // Lifting the sheet by 1 m costs its weight.
    let up: Vec<Vec3> = x.iter().map(|p| p + Vec3::new(0.0, 0.0, 1.0)).collect();
    let de = model.energy(&up).unwrap().gravity - model.energy(&x).unwrap().gravity;
    let weight = 9.81 * m.mass_per_area() * 0.02 * 0.02;
    assert!((de - weight).abs() <= 1e-12 * weight);
}

#[test]
fn crease_coefficients_follow_the_crease_model() {
    let mesh = creased_mesh();
    let m = Material::preset("kami").unwrap();
    let d = m.bending_stiffness();
    let creases: Vec<usize> = mesh
        .hinges()
        .iter()
        .enumerate()
        .filter(|(_, h)| matches!(h.kind, EdgeKind::Crease(_)))
        .map(|(i, _)| i)
        .collect();
    assert!(!creases.is_empty());
    for crease in [
        CreaseModel::default(),
        CreaseModel::Torsional { kappa: 0.02 },
        CreaseModel::TorsionalFromBending { length_scale: 1e-3 },
        CreaseModel::HingeFactor(4.0),
    ] {
        let opts = ModelOptions {
            crease,
            ..ModelOptions::default()
        };
        let model = ShellModel::new(&mesh, &m, &opts).unwrap();
        for (i, h) in model.hinges().iter().enumerate() {
            let l = mesh.edge_length(h.edge);
            let a = (mesh.face_area(h.faces[0]), mesh.face_area(h.faces[1]));
            let plain = BENDING_CALIBRATION * d * 3.0 * l * l / (a.0 + a.1);
            assert!((bending_coefficient(d, l, a.0, a.1) - plain).abs() <= 1e-15 * plain);
            let expected = if !model.is_crease(i) {
                plain
            } else {
                match crease {
                    CreaseModel::Torsional { kappa } => 0.5 * kappa * l,
                    CreaseModel::TorsionalFromBending { length_scale } => {
                        0.5 * d / length_scale * l
                    }
                    CreaseModel::HingeFactor(f) => f * plain,
                }
            };
            let got = model.hinge_params(i).stiffness();
            assert!(
                (got - expected).abs() <= 1e-14 * expected,
                "hinge {i}: {got} vs {expected}"
            );
        }
        assert_eq!(
            (0..model.hinges().len())
                .filter(|&i| model.is_crease(i))
                .collect::<Vec<_>>(),
            creases
        );
    }
}

#[test]
fn rest_angles_and_targets() {
    let mesh = creased_mesh();
    let mut model = ShellModel::new(
        &mesh,
        &Material::preset("kami").unwrap(),
        &ModelOptions::default(),
    )
    .unwrap();
    assert!(model.rest_angles().iter().all(|&a| a == 0.0));
    let targets = model.crease_target_angles();
    for (i, t) in targets.iter().enumerate() {
        assert_eq!(t.is_some(), model.is_crease(i));
        if let Some(t) = t {
            assert!((t - 150f64.to_radians()).abs() < 1e-15);
        }
    }
    model.set_rest_angle(1, 0.5).unwrap();
    assert_eq!(model.rest_angles()[1], 0.5);
    assert_eq!(model.hinge_params(1).rest_angle(), 0.5);
    let n = model.hinges().len();
    assert!(matches!(
        model.set_rest_angle(n, 0.1),
        Err(CoreError::NoSuchHinge { .. })
    ));
    // A rest angle changes the energy of the flat sheet: (φ(0) − φ(0.5))² c.
    let x = model.rest_positions().to_vec();
    let e = model.energy(&x).unwrap();
    let c = model.hinge_params(1).stiffness();
    let got = if model.is_crease(1) { e.crease } else { e.bend };
    assert!((got - 0.25 * c).abs() <= 1e-12 * c);
    model.set_angle_param(1, AngleParam::Tan).unwrap();
    let e = model.energy(&x).unwrap();
    let got = if model.is_crease(1) { e.crease } else { e.bend };
    let phi = 2.0 * 0.25f64.tan();
    assert!((got - phi * phi * c).abs() <= 1e-12 * c);
}

#[test]
fn triplets_match_the_dense_hessian() {
    let mesh = creased_mesh();
    let model = ShellModel::new(
        &mesh,
        &Material::preset("kami").unwrap(),
        &ModelOptions::default(),
    )
    .unwrap();
    let x = deformed(&model);
    let mut dense = DenseSink::new(model.n_vertices());
    let mut trip = TripletSink::new(model.n_vertices());
    model
        .eval(&x, Eval::Hessian(Hessian::Exact), &mut dense)
        .unwrap();
    model
        .eval(&x, Eval::Hessian(Hessian::Exact), &mut trip)
        .unwrap();
    assert_eq!(dense.grad, trip.grad);
    let n = dense.dim;
    let mut lower = vec![0.0; n * n];
    for &(r, c, v) in &trip.triplets {
        assert!(r >= c);
        lower[c * n + r] += v;
    }
    let hmax = dense.hess.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for c in 0..n {
        for r in c..n {
            assert!((lower[c * n + r] - dense.hess[c * n + r]).abs() <= 1e-12 * hmax);
        }
    }
}

#[test]
fn invalid_options_are_rejected() {
    let mesh = creased_mesh();
    let m = Material::preset("kami").unwrap();
    let bad = [
        ModelOptions {
            crease: CreaseModel::HingeFactor(-1.0),
            ..ModelOptions::default()
        },
        ModelOptions {
            crease: CreaseModel::Torsional { kappa: f64::NAN },
            ..ModelOptions::default()
        },
        ModelOptions {
            crease: CreaseModel::TorsionalFromBending { length_scale: 0.0 },
            ..ModelOptions::default()
        },
        ModelOptions {
            gravity: Some(Vec3::new(0.0, f64::NAN, 0.0)),
            ..ModelOptions::default()
        },
        ModelOptions {
            point_forces: vec![(100_000, Vec3::zeros())],
            ..ModelOptions::default()
        },
        ModelOptions {
            point_forces: vec![(0, Vec3::new(f64::INFINITY, 0.0, 0.0))],
            ..ModelOptions::default()
        },
    ];
    for opts in bad {
        assert!(
            matches!(
                ShellModel::new(&mesh, &m, &opts),
                Err(CoreError::InvalidOption(_))
            ),
            "{opts:?}"
        );
    }
    let mut model = ShellModel::new(&mesh, &m, &ModelOptions::default()).unwrap();
    assert!(model
        .set_gravity(Some(Vec3::new(f64::NAN, 0.0, 0.0)))
        .is_err());
    assert!(model
        .set_point_forces(vec![(model.n_vertices(), Vec3::zeros())])
        .is_err());
    model
        .set_point_forces(vec![(0, Vec3::new(0.0, 0.0, 1.0))])
        .unwrap();
    assert_eq!(model.point_forces().len(), 1);
}
