//! Throughput of the energy kernels: energy + gradient + Hessian for 10k and 100k faces,
//! single thread.
//!
//! `cargo bench -p shell-core --bench energy` (release profile). Prints a table and writes
//! `bench/results/energy.json` and `bench/results/energy.csv` at the workspace root.
//!
//! Rows: the hinge kernel alone (12×12 Hessian into a stack matrix), the membrane kernel alone
//! (9×9), each also without the Hessian, and the whole `ShellModel::eval` with a sink that
//! scatters the gradient into a global vector and reads every Hessian entry (a stand-in for
//! a solver's assembly). Each figure is the median of repeated passes over the mesh.

#[path = "../../../bench/machine.rs"]
mod machine;

use std::hint::black_box;
use std::time::Instant;

use fold_mesh::{Mesh, Resolution};
use shell_core::energy::{
    hinge_energy, membrane_kernel, HingeParams, Mat12, Mat9, MembraneModel, MembraneParams, Vec12,
    Vec9,
};
use shell_core::{ElementSink, Material, ModelOptions, ShellModel, Vec3};
use shell_core::{Eval, Hessian};

/// Scatters gradients into the global vector and adds every Hessian entry into a slot of a
/// fixed buffer (independent adds, like a scatter into a sparse matrix with a precomputed
/// index map but without its cache misses), so nothing is optimised away.
struct ScatterSink {
    grad: Vec<f64>,
    hacc: [f64; 144],
    e: f64,
}

impl ElementSink for ScatterSink {
    #[inline]
    fn add(&mut self, verts: &[usize], energy: f64, grad: &[f64], hess: Option<&[f64]>) {
        self.e += energy;
        for (a, &v) in verts.iter().enumerate() {
            for d in 0..3 {
                self.grad[3 * v + d] += grad[3 * a + d];
            }
        }
        if let Some(h) = hess {
            for (a, v) in self.hacc.iter_mut().zip(h) {
                *a += v;
            }
        }
    }
}

/// Median of `reps` timings of `f`, in nanoseconds.
fn median_ns(reps: usize, mut f: impl FnMut()) -> f64 {
    f(); // warm-up
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_nanos() as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

/// A deterministic bent, slightly rippled state.
fn state(model: &ShellModel) -> Vec<Vec3> {
    model
        .rest_positions()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let a = 2.0 * (p.y - 0.5);
            let r = 1e-4 * ((i as f64) * 1.618).sin();
            Vec3::new(p.x + r, a.sin() / 2.0 + 0.5, (1.0 - a.cos()) / 2.0 + r)
        })
        .collect()
}

struct Row {
    faces: usize,
    hinges: usize,
    what: &'static str,
    ns_total: f64,
    per: &'static str,
    ns_per: f64,
}

fn main() {
    let material = Material::preset("printer-paper").unwrap();
    let mut rows = Vec::new();
    for (target, edge) in [(10_000usize, 1.0 / 66.0), (100_000, 1.0 / 208.0)] {
        let mesh = Mesh::rectangle(1.0, 1.0, Resolution::EdgeLength(edge)).unwrap();
        let mut model = ShellModel::new(&mesh, &material, &ModelOptions::default()).unwrap();
        for i in 0..model.hinges().len() {
            model
                .set_rest_angle(i, 0.01 * ((i % 7) as f64 - 3.0))
                .unwrap();
        }
        let x = state(&model);
        let nf = mesh.n_faces();
        let nh = model.hinges().len();
        eprintln!(
            "~{target} faces: {nf} faces, {nh} hinges, {} vertices",
            model.n_vertices()
        );
        let reps = if nf < 50_000 { 101 } else { 21 };

        // Gather each element's positions once, so the kernel loops measure the kernels.
        let hx: Vec<[Vec3; 4]> = model
            .hinges()
            .iter()
            .map(|h| h.verts.map(|v| x[v.idx()]))
            .collect();
        let hp: Vec<HingeParams> = (0..nh).map(|i| *model.hinge_params(i)).collect();
        let fx: Vec<[Vec3; 3]> = model.faces().iter().map(|f| f.map(|v| x[v])).collect();
        let mp = MembraneParams::from_material(&material);
        let rest = model.face_rest().to_vec();

        for hess in [true, false] {
            let t = median_ns(reps, || {
                let mut g = Vec12::zeros();
                let mut h = Mat12::zeros();
                let mut acc = 0.0;
                for (p, xs) in hp.iter().zip(&hx) {
                    let e = hinge_energy(p, xs, &mut g, hess.then_some(&mut h)).unwrap();
                    acc += e + g[0] + h[(3, 7)];
                }
                black_box(acc);
            });
            rows.push(Row {
                faces: nf,
                hinges: nh,
                what: if hess {
                    "hinge kernel E+g+H"
                } else {
                    "hinge kernel E+g"
                },
                ns_total: t,
                per: "hinge",
                ns_per: t / nh as f64,
            });
            let t = median_ns(reps, || {
                let mut g = Vec9::zeros();
                let mut h = Mat9::zeros();
                let mut acc = 0.0;
                for (r, xs) in rest.iter().zip(&fx) {
                    let e = membrane_kernel(
                        MembraneModel::StVenantKirchhoff,
                        r,
                        &mp,
                        xs,
                        &mut g,
                        hess.then_some(&mut h),
                        Hessian::Exact,
                    );
                    acc += e + g[0] + h[(2, 5)];
                }
                black_box(acc);
            });
            rows.push(Row {
                faces: nf,
                hinges: nh,
                what: if hess {
                    "StVK kernel E+g+H"
                } else {
                    "StVK kernel E+g"
                },
                ns_total: t,
                per: "face",
                ns_per: t / nf as f64,
            });
        }
        let mut sink = ScatterSink {
            grad: vec![0.0; 3 * model.n_vertices()],
            hacc: [0.0; 144],
            e: 0.0,
        };
        let t = median_ns(reps, || {
            sink.grad.fill(0.0);
            model
                .eval(&x, Eval::Hessian(Hessian::Exact), &mut sink)
                .unwrap();
            black_box(sink.hacc[7]);
        });
        rows.push(Row {
            faces: nf,
            hinges: nh,
            what: "ShellModel::eval E+g+H (scatter sink)",
            ns_total: t,
            per: "face",
            ns_per: t / nf as f64,
        });
        rows.push(Row {
            faces: nf,
            hinges: nh,
            what: "ShellModel::eval E+g+H (scatter sink)",
            ns_total: t,
            per: "element",
            ns_per: t / (nf + nh) as f64,
        });
        let t = median_ns(reps, || {
            black_box(model.energy(&x).unwrap());
        });
        rows.push(Row {
            faces: nf,
            hinges: nh,
            what: "ShellModel::energy",
            ns_total: t,
            per: "element",
            ns_per: t / (nf + nh) as f64,
        });
        black_box(sink.e);
    }

    println!(
        "{:>7} {:>7}  {:<40} {:>12} {:>10}",
        "faces", "hinges", "measurement", "total ms", "ns/unit"
    );
    for r in &rows {
        println!(
            "{:>7} {:>7}  {:<40} {:>12.3} {:>7.1}/{}",
            r.faces,
            r.hinges,
            r.what,
            r.ns_total * 1e-6,
            r.ns_per,
            r.per
        );
    }

    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    let commit = machine::commit();
    let cpu = machine::cpu();
    let json_rows: Vec<String> = rows
        .iter()
        .map(|r| {
            format!(
                "{{\"faces\":{},\"hinges\":{},\"measurement\":\"{}\",\"median_ms\":{:.4},\"per\":\"{}\",\"ns_per\":{:.2}}}",
                r.faces,
                r.hinges,
                r.what,
                r.ns_total * 1e-6,
                r.per,
                r.ns_per
            )
        })
        .collect();
    let json = format!(
        "{{\"bench\":\"energy\",\"commit\":\"{commit}\",\"cpu\":\"{cpu}\",\"threads\":1,\"rows\":[{}]}}\n",
        json_rows.join(",")
    );
    let mut csv = String::from("faces,hinges,measurement,median_ms,per,ns_per\n");
    for r in &rows {
        csv.push_str(&format!(
            "{},{},{},{:.4},{},{:.2}\n",
            r.faces,
            r.hinges,
            r.what,
            r.ns_total * 1e-6,
            r.per,
            r.ns_per
        ));
    }
    if std::fs::create_dir_all(root).is_ok() {
        let _ = std::fs::write(format!("{root}/energy.json"), json);
        let _ = std::fs::write(format!("{root}/energy.csv"), csv);
        eprintln!("wrote {root}/energy.json and energy.csv");
    }
}
