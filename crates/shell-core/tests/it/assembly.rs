//! The sparse assembly agrees with finite differences of the assembled gradient, with pinned
//! vertices eliminated; the symbolic pattern is reused and the Cholesky solve is exact.

use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shell_core::assembly::{sym_matvec, Assembler, Pattern};
use shell_core::linsolve::{LinearOptions, LinearSolver};
use shell_core::{Eval, Hessian};
use shell_core::{Material, ModelOptions, Pins, ShellModel, Vec3};

fn setup() -> (Mesh, ShellModel, Vec<Vec3>, Pins) {
    let mut mesh = Mesh::rectangle(0.05, 0.04, Resolution::EdgeLength(0.01)).unwrap();
    let id = mesh.new_fold_id();
    mesh.insert_segment(
        [0.0, 0.013],
        [0.05, 0.031],
        Crease::new(id, 90.0),
        &InsertOptions::default(),
    )
    .unwrap();
    let mat = Material::preset("printer-paper").unwrap();
    let mut model = ShellModel::new(
        &mesh,
        &mat,
        &ModelOptions {
            gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
            ..Default::default()
        },
    )
    .unwrap();
    for (i, h) in model.hinges().to_vec().iter().enumerate() {
        if h.kind.is_crease() {
            model.set_rest_angle(i, 0.7).unwrap();
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let x: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| {
            Vec3::new(p[0] * 1.01, p[1] * 0.99, 0.01 * (p[0] * 40.0).sin())
                + Vec3::new(
                    rng.random_range(-1e-3..1e-3),
                    rng.random_range(-1e-3..1e-3),
                    rng.random_range(-1e-3..1e-3),
                )
        })
        .collect();
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() {
        if mesh.uv(v)[0] < 0.011 {
            pins.pin(v.idx(), x[v.idx()]);
        }
    }
    (mesh, model, x, pins)
}

fn assemble(model: &ShellModel, pat: &Pattern, x: &[Vec3]) -> (Vec<f64>, Vec<f64>) {
    let mut vals = vec![0.0; pat.nnz()];
    let mut g = vec![0.0; pat.n];
    let mut asm = Assembler::new(pat, &mut vals, &mut g);
    model
        .eval(x, Eval::Hessian(Hessian::Exact), &mut asm)
        .unwrap();
    (vals, g)
}

#[test]
fn assembled_hessian_matches_finite_differences_of_the_gradient() {
    let (mesh, model, x, pins) = setup();
    let (dof, n) = pins.dof_map(mesh.n_vertices());
    let pat = Pattern::new(&model, &x, dof.clone(), n).unwrap();
    assert!(pat.matches(&model));
    let (vals, _) = assemble(&model, &pat, &x);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut worst: f64 = 0.0;
    for _ in 0..5 {
        let dir: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut hv = vec![0.0; n];
        sym_matvec(&pat, &vals, &dir, &mut hv);
        let eps = 1e-7;
        let shift = |s: f64| -> Vec<Vec3> {
            x.iter()
                .enumerate()
                .map(|(v, p)| {
                    if dof[v] == usize::MAX {
                        *p
                    } else {
                        p + s * Vec3::new(dir[dof[v]], dir[dof[v] + 1], dir[dof[v] + 2])
                    }
                })
                .collect()
        };
        let (_, gp) = assemble(&model, &pat, &shift(eps));
        let (_, gm) = assemble(&model, &pat, &shift(-eps));
        let fd: Vec<f64> = gp
            .iter()
            .zip(&gm)
            .map(|(a, b)| (a - b) / (2.0 * eps))
            .collect();
        let num: f64 = fd
            .iter()
            .zip(&hv)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        let den: f64 = fd.iter().map(|a| a * a).sum::<f64>().sqrt();
        worst = worst.max(num / den);
    }
    eprintln!("assembled Hessian vs FD of gradient: worst relative error {worst:.2e}");
    assert!(worst < 1e-5, "relative error {worst}");
}

#[test]
fn cholesky_solve_is_exact_and_reuses_the_symbolic_factor() {
    let (mesh, model, x, pins) = setup();
    let (dof, n) = pins.dof_map(mesh.n_vertices());
    let pat = Pattern::new(&model, &x, dof, n).unwrap();
    let (mut vals, _) = assemble(&model, &pat, &x);
    // Make it positive definite (diagonally dominant, as a large inertia term would).
    let mut rowsum = vec![0.0; n];
    for j in 0..n {
        let range = pat.col_ptr[j]..pat.col_ptr[j + 1];
        for (&i, &a) in pat.row_idx[range.clone()].iter().zip(&vals[range]) {
            rowsum[i] += a.abs();
            if i != j {
                rowsum[j] += a.abs();
            }
        }
    }
    for j in 0..n {
        vals[pat.diag[j]] += rowsum[j];
    }
    let mut solver = LinearSolver::new(&pat).unwrap();
    let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    for reuse in [false, true, true] {
        let mut xs = vec![0.0; n];
        let opts = LinearOptions {
            reuse_factorization: reuse,
            cg_tolerance: 1e-12,
            ..LinearOptions::default()
        };
        solver.solve(&pat, &vals, &b, &mut xs, &opts).unwrap();
        let mut r = vec![0.0; n];
        sym_matvec(&pat, &vals, &xs, &mut r);
        let err = r
            .iter()
            .zip(&b)
            .map(|(a, c)| (a - c).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-8, "residual {err}");
    }
    assert_eq!(solver.stats.symbolic_factorizations, 1);
    assert_eq!(
        solver.stats.factorizations, 1,
        "the second and third solves reuse the factor"
    );
    assert!(solver.stats.reused >= 2);
}
