use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use shell_core::*;
fn main() {
    let mut mesh = Mesh::rectangle(0.1, 0.1, Resolution::EdgeLength(0.005)).unwrap();
    let id = mesh.new_fold_id();
    mesh.insert_segment([0.0, 0.0], [0.1, 0.1], Crease::new(id, 170.0), &InsertOptions::default()).unwrap();
    let mat = Material::preset("kami").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let dur: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(0.0);
    let mut sched = Schedule::new();
    let creases: Vec<usize> = model.hinges().iter().enumerate().filter(|(_, h)| h.kind.is_crease()).map(|(i, _)| i).collect();
    if std::env::var("TAN").is_ok() { for &i in &creases { model.set_angle_param(i, AngleParam::Tan).unwrap(); } }
    for &i in &creases { sched.push(AngleRamp { hinge: i, from: 0.0, to: 170f64.to_radians(), start: 0.0, duration: dur, ramp: Ramp::Linear }).unwrap(); }
    let mut state = State::flat(&mesh);
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() { let p = mesh.uv(v); if p[1] < 0.3 * p[0] { pins.pin(v.idx(), state.x[v.idx()]); } }
    let params = SolverParams::new(Integrator::BackwardEuler);
    let mut ws = Workspace::new();
    for i in 0..60 {
        let d = step(&params, &mut model, &mut state, &pins, &sched, 1.0 / 60.0, &mut ws).unwrap();
        let a = model.angles(&state.x);
        let mean = creases.iter().map(|&h| a[h]).sum::<f64>() / creases.len() as f64;
        let (mn, mx) = creases.iter().map(|&h| a[h]).fold((9.0f64, -9.0f64), |(l, u), x| (l.min(x), u.max(x)));
        if i % 5 == 0 || i == 59 { println!("t {:.3} mean {:.1} min {:.1} max {:.1} newton {} sub {} rej {} E {:.3e} zmax {:.4}", state.t, mean.to_degrees(), mn.to_degrees(), mx.to_degrees(), d.newton_iterations, d.substeps, d.rejected, d.total_energy(), state.x.iter().map(|p| p.z).fold(-1.0, f64::max)); }
    }
}
