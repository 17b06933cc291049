//! Cost of implicit steps during a fold: ms per step and per Newton iteration, split into
//! assembly / numeric factorisation / solve, for sheets of about 1k, 4k and 16k vertices,
//! each implicit integrator, with and without factorisation reuse.
//!
//! `cargo bench -p shell-core --bench solver_step [-- max_vertices]` prints a table and writes
//! `bench/results/solver_step.json`.

#[path = "../../../bench/machine.rs"]
mod machine;

use std::time::Instant;

use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use shell_core::{
    step, AngleRamp, Integrator, Material, ModelOptions, Pins, Ramp, Schedule, ShellModel,
    SolverParams, State, Workspace,
};

struct Row {
    vertices: usize,
    integrator: &'static str,
    reuse: bool,
    steps: usize,
    wall: f64,
    newton: usize,
    assembly: f64,
    factor: f64,
    solve: f64,
    factorizations: usize,
    cg: usize,
    rejected: usize,
}

fn main() {
    let max_v: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(16_000);
    let side = 0.15;
    let mat = Material::preset("kami").expect("preset");
    let mut rows = Vec::new();
    println!(
        "{:>6} {:>15} {:>5} {:>5} {:>9} {:>7} {:>10} {:>9} {:>9} {:>9} {:>6} {:>6} {:>4}",
        "verts",
        "integrator",
        "reuse",
        "steps",
        "ms/step",
        "newton",
        "ms/newton",
        "asm_ms",
        "fact_ms",
        "solve_ms",
        "facts",
        "cg",
        "rej"
    );
    for target in [1_000usize, 4_000, 16_000] {
        if target > max_v {
            continue;
        }
        let h = (side * side / (target as f64 * 3f64.sqrt() / 2.0)).sqrt();
        let mut mesh = Mesh::rectangle(side, side, Resolution::EdgeLength(h)).expect("sheet");
        let id = mesh.new_fold_id();
        mesh.insert_segment(
            [0.0, 0.0],
            [side, side],
            Crease::new(id, 170.0),
            &InsertOptions::default(),
        )
        .expect("fold");
        let model0 = ShellModel::new(&mesh, &mat, &ModelOptions::default()).expect("model");
        let mut sched = Schedule::new();
        for (i, hg) in model0.hinges().iter().enumerate() {
            if hg.kind.is_crease() {
                sched
                    .push(AngleRamp {
                        hinge: i,
                        from: 0.0,
                        to: 170f64.to_radians(),
                        start: 0.0,
                        duration: 1.0,
                        ramp: Ramp::Linear,
                    })
                    .expect("ramp");
            }
        }
        let steps = if target >= 16_000 { 4 } else { 10 };
        for integ in [
            Integrator::BackwardEuler,
            Integrator::NEWMARK,
            Integrator::QuasiStatic,
        ] {
            for reuse in [false, true] {
                let mut model = model0.clone();
                let mut state = State::flat(&mesh);
                let mut pins = Pins::new(mesh.n_vertices());
                for v in mesh.vertices() {
                    let p = mesh.uv(v);
                    if p[1] < 0.2 * p[0] {
                        pins.pin(v.idx(), state.x[v.idx()]);
                    }
                }
                let mut params = SolverParams::new(integ);
                params.linear.reuse_factorization = reuse;
                let mut ws = Workspace::new();
                let mut r = Row {
                    vertices: mesh.n_vertices(),
                    integrator: integ.name(),
                    reuse,
                    steps: 0,
                    wall: 0.0,
                    newton: 0,
                    assembly: 0.0,
                    factor: 0.0,
                    solve: 0.0,
                    factorizations: 0,
                    cg: 0,
                    rejected: 0,
                };
                let t0 = Instant::now();
                for _ in 0..steps {
                    match step(
                        &params,
                        &mut model,
                        &mut state,
                        &pins,
                        &sched,
                        1.0 / 60.0,
                        &mut ws,
                    ) {
                        Ok(d) => {
                            r.steps += 1;
                            r.newton += d.newton_iterations;
                            r.assembly += d.assembly_seconds;
                            r.factor += d.factor_seconds;
                            r.solve += d.solve_seconds;
                            r.factorizations += d.factorizations;
                            r.cg += d.cg_iterations;
                            r.rejected += d.rejected;
                        }
                        Err(e) => {
                            eprintln!("{} vertices, {}: {e}", mesh.n_vertices(), integ.name());
                            break;
                        }
                    }
                }
                r.wall = t0.elapsed().as_secs_f64();
                let ms = |s: f64| 1e3 * s / r.steps.max(1) as f64;
                println!(
                    "{:>6} {:>15} {:>5} {:>5} {:>9.1} {:>7.1} {:>10.2} {:>9.1} {:>9.1} {:>9.1} {:>6} {:>6} {:>4}",
                    r.vertices,
                    r.integrator,
                    r.reuse,
                    r.steps,
                    ms(r.wall),
                    r.newton as f64 / r.steps.max(1) as f64,
                    1e3 * r.wall / r.newton.max(1) as f64,
                    ms(r.assembly),
                    ms(r.factor),
                    ms(r.solve),
                    r.factorizations,
                    r.cg,
                    r.rejected
                );
                rows.push(r);
            }
        }
    }
    let commit = machine::commit();
    let cpu = machine::cpu();
    let body: Vec<String> = rows
        .iter()
        .map(|r| {
            format!(
                "{{\"vertices\":{},\"integrator\":\"{}\",\"reuse\":{},\"steps\":{},\"wall_s\":{:.4},\"newton\":{},\"assembly_s\":{:.4},\"factor_s\":{:.4},\"solve_s\":{:.4},\"factorizations\":{},\"cg\":{},\"rejected\":{}}}",
                r.vertices, r.integrator, r.reuse, r.steps, r.wall, r.newton, r.assembly, r.factor, r.solve, r.factorizations, r.cg, r.rejected
            )
        })
        .collect();
    let json = format!(
        "{{\"bench\":\"solver_step\",\"commit\":\"{}\",\"cpu\":\"{}\",\"dt\":{},\"fold\":\"diagonal valley 170° over 1 s, kami 0.15 m\",\"rows\":[{}]}}\n",
        commit,
        cpu.replace('"', "'"),
        1.0 / 60.0,
        body.join(",")
    );
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../bench/results");
    if std::fs::create_dir_all(dir).is_ok() {
        let _ = std::fs::write(format!("{dir}/solver_step.json"), json);
    }
}
