//! A strip of kami clamped at one end, bent by its own weight, solved quasi-statically at a
//! few mesh resolutions: the library used from Rust, end to end.
//!
//! `cargo run --release -p shell-core --example cantilever [w] [integrator]` with
//! w = qL³/D (default 1) and an integrator name (default quasi-static).

use fold_mesh::{Mesh, Resolution};
use shell_core::{
    settle, Integrator, Material, ModelOptions, Pins, Schedule, ShellModel, SolverParams, State,
    Vec3, Workspace,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mat = Material::preset("kami")?;
    let g = 9.81;
    let w: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1.0);
    let integrator = match std::env::args().nth(2) {
        Some(name) => Integrator::from_name(&name)?,
        None => Integrator::QuasiStatic,
    };
    let l = (w * mat.bending_stiffness() / (mat.mass_per_area() * g)).cbrt();
    println!("kami strip, w = {w}: L = {l:.4} m, width L/4, clamped over one element");
    for n in [8usize, 16, 24, 32] {
        let h = l / n as f64;
        let mesh = Mesh::rectangle(l + h, l / 4.0, Resolution::EdgeLength(h))?;
        let opts = ModelOptions {
            gravity: Some(Vec3::new(0.0, 0.0, -g)),
            ..ModelOptions::default()
        };
        let mut model = ShellModel::new(&mesh, &mat, &opts)?;
        let mut state = State::flat(&mesh);
        let mut pins = Pins::new(mesh.n_vertices());
        for v in mesh.vertices() {
            if mesh.uv(v)[0] <= h + 1e-12 {
                pins.pin(v.idx(), state.x[v.idx()]);
            }
        }
        let params = SolverParams::new(integrator);
        let mut ws = Workspace::new();
        let t = std::time::Instant::now();
        let rep = settle(
            &params,
            &mut model,
            &mut state,
            &pins,
            &Schedule::new(),
            0.01,
            5.0,
            &mut ws,
            |_, _| {},
        )?;
        let tip: Vec<usize> = mesh
            .vertices()
            .filter(|&v| (mesh.uv(v)[0] - (l + h)).abs() < 1e-12)
            .map(|v| v.idx())
            .collect();
        let z = tip.iter().map(|&v| state.x[v].z).sum::<f64>() / tip.len() as f64;
        let x = tip.iter().map(|&v| state.x[v].x).sum::<f64>() / tip.len() as f64;
        println!(
            "n = {n:>2} ({:>4} vertices): tip deflection/L {:.5}, shortening/L {:.5}, settled {} in {} steps, {:.2} s",
            mesh.n_vertices(),
            -z / l,
            (l - (x - h)) / l,
            rep.settled,
            rep.steps,
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
