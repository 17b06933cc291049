use fold_mesh::{Mesh, Resolution};
use shell_core::*;
fn main() {
    let mat = Material::preset("kami").unwrap();
    let g = 9.81;
    let w: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let integ = std::env::args().nth(2).map(|s| Integrator::from_name(&s).unwrap()).unwrap_or(Integrator::QuasiStatic);
    let d = mat.bending_stiffness();
    let q = mat.mass_per_area() * g;
    let l = (w * d / q).cbrt();
    println!("L = {l:.4} m");
    for n in [8usize, 12, 16, 20, 24, 28, 32] {
        let h = l / n as f64;
        let b = l / 4.0;
        let mesh = Mesh::rectangle(l + h, b, Resolution::EdgeLength(h)).unwrap();
        let opts = ModelOptions { gravity: Some(Vec3::new(0.0, 0.0, -g)), ..ModelOptions::default() };
        let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
        let mut state = State::flat(&mesh);
        let mut pins = Pins::new(mesh.n_vertices());
        for v in mesh.vertices() { if mesh.uv(v)[0] <= h + 1e-12 { pins.pin(v.idx(), state.x[v.idx()]); } }
        let mut params = SolverParams::new(integ);
        params.max_newton_iterations = 500;
        let mut ws = Workspace::new();
        let t = std::time::Instant::now();
        let r = settle(&params, &mut model, &mut state, &pins, &Schedule::new(), 0.01, 5.0, &mut ws, |_, _| {});
        let tip: Vec<usize> = mesh.vertices().filter(|&v| (mesh.uv(v)[0] - (l + h)).abs() < 1e-12).map(|v| v.idx()).collect();
        let z = tip.iter().map(|&v| state.x[v].z).sum::<f64>() / tip.len() as f64;
        let x = tip.iter().map(|&v| state.x[v].x).sum::<f64>() / tip.len() as f64;
        match r {
            Ok(rep) => println!("n={n} verts {} defl/L {:.5} short/L {:.5} settled {} steps {} newton {} ({:.2}s)", mesh.n_vertices(), -z / l, (l - (x - h)) / l, rep.settled, rep.steps, rep.last.newton_iterations, t.elapsed().as_secs_f64()),
            Err(e) => println!("n={n}: {e}"),
        }
    }
}
