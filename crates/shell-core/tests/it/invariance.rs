//! Rigid-motion invariance: energy unchanged under rotation + translation, forces sum to
//! zero, zero net torque, translations in the Hessian's null space.

use crate::common::*;
use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use rand::Rng;
use shell_core::{AngleParam, DenseSink, Material, MembraneModel, ModelOptions, ShellModel, Vec3};
use shell_core::{Eval, Hessian};

fn creased_model(membrane: MembraneModel) -> ShellModel {
    let mut mesh = Mesh::rectangle(0.04, 0.03, Resolution::EdgeLength(0.006)).unwrap();
    let fold = mesh.new_fold_id();
    mesh.insert_segment(
        [0.005, 0.0],
        [0.03, 0.03],
        Crease::new(fold, -120.0),
        &InsertOptions::default(),
    )
    .unwrap();
    let opts = ModelOptions {
        membrane,
        ..ModelOptions::default()
    };
    ShellModel::new(&mesh, &Material::preset("kami").unwrap(), &opts).unwrap()
}

#[test]
fn energy_and_forces_are_rigid_motion_invariant() {
    let mut r = rng(11);
    for (trial, membrane) in (0..12).zip(
        [MembraneModel::StVenantKirchhoff, MembraneModel::NeoHookean]
            .iter()
            .cycle(),
    ) {
        let mut model = creased_model(*membrane);
        for i in 0..model.hinges().len() {
            if i % 2 == trial % 2 {
                model.set_angle_param(i, AngleParam::Tan).unwrap();
            }
            model.set_rest_angle(i, r.random_range(-2.0..2.0)).unwrap();
        }
        // A random deformed state: rest + 5% noise of an edge, bent a little.
        let x: Vec<Vec3> = model
            .rest_positions()
            .iter()
            .map(|p| p + Vec3::new(0.0, 0.0, 5.0 * p.x * p.x) + rand_vec(&mut r, 3e-4))
            .collect();
        let rot = rand_rotation(&mut r);
        let t = rand_vec(&mut r, 1.0);
        let y: Vec<Vec3> = x.iter().map(|p| rot * p + t).collect();
        let (ex, gx) = model.gradient(&x).unwrap();
        let (ey, gy) = model.gradient(&y).unwrap();
        for (a, b, what) in [
            (ex.stretch, ey.stretch, "stretch"),
            (ex.bend, ey.bend, "bend"),
            (ex.crease, ey.crease, "crease"),
        ] {
            assert!((a - b).abs() <= 1e-9 * a.abs(), "{what}: {a} vs {b}");
        }
        assert!(ex.crease > 0.0 && ex.bend > 0.0 && ex.stretch > 0.0);
        // The gradient rotates with the sheet.
        let gy_back: Vec<f64> = unflatten(&gy)
            .iter()
            .flat_map(|g| {
                let v = rot.inverse() * g;
                [v.x, v.y, v.z]
            })
            .collect();
        assert!(rel_err(&gy_back, &gx) < 1e-8);
        // Net force and net torque of the internal forces vanish.
        for (pos, g) in [(&x, &gx), (&y, &gy)] {
            let gs = unflatten(g);
            let sum: Vec3 = gs.iter().sum();
            let torque: Vec3 = pos.iter().zip(&gs).map(|(p, f)| p.cross(f)).sum();
            let gabs: f64 = gs.iter().map(|v| v.norm()).sum();
            let tabs: f64 = pos.iter().zip(&gs).map(|(p, f)| p.norm() * f.norm()).sum();
            assert!(
                sum.norm() <= 1e-12 * gabs,
                "net force {sum:?} vs scale {gabs}"
            );
            assert!(
                torque.norm() <= 1e-12 * tabs,
                "net torque {torque:?} vs scale {tabs}"
            );
        }
        // Translations are in the Hessian's null space.
        let mut sink = DenseSink::new(model.n_vertices());
        model
            .eval(&y, Eval::Hessian(Hessian::Exact), &mut sink)
            .unwrap();
        let n = sink.dim;
        let hmax = sink.hess.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for d in 0..3 {
            for row in 0..n {
                let s: f64 = (0..model.n_vertices())
                    .map(|v| sink.hess[(3 * v + d) * n + row])
                    .sum();
                assert!(s.abs() <= 1e-9 * hmax, "H·t ≠ 0: {s} vs {hmax}");
            }
        }
        // And the Hessian is symmetric.
        for c in 0..n {
            for rr in 0..c {
                assert!((sink.hess[c * n + rr] - sink.hess[rr * n + c]).abs() <= 1e-12 * hmax);
            }
        }
    }
}
