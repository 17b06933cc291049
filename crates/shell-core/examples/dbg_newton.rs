use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use shell_core::*;
fn main() {
    let mut mesh = Mesh::rectangle(0.08, 0.05, Resolution::EdgeLength(0.005)).unwrap();
    let id = mesh.new_fold_id();
    mesh.insert_segment(
        [0.04, 0.0],
        [0.04, 0.05],
        Crease::new(id, -90.0),
        &InsertOptions::default(),
    )
    .unwrap();
    let mat = Material::preset("printer-paper").unwrap();
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        ..ModelOptions::default()
    };
    let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
    let mut sched = Schedule::new();
    for (i, h) in model.hinges().iter().enumerate() {
        if h.kind.is_crease() {
            sched
                .push(AngleRamp {
                    hinge: i,
                    from: 0.0,
                    to: -90f64.to_radians(),
                    start: 0.0,
                    duration: 0.2,
                    ramp: Ramp::Linear,
                })
                .unwrap();
        }
    }
    let mut state = State::flat(&mesh);
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() {
        if mesh.uv(v)[0] < 0.01 {
            pins.pin(v.idx(), state.x[v.idx()]);
        }
    }
    let integ = std::env::args()
        .nth(1)
        .map(|s| Integrator::from_name(&s).unwrap())
        .unwrap_or(Integrator::BackwardEuler);
    let mut params = SolverParams::new(integ);
    if std::env::var("NOREUSE").is_ok() {
        params.linear.reuse_factorization = false;
    }
    match std::env::var("HESS").as_deref() {
        Ok("exact") => params.hessian = HessianChoice::Exact,
        Ok("projected") => params.hessian = HessianChoice::Projected,
        _ => {}
    }
    if let Ok(n) = std::env::var("MAXIT") {
        params.max_newton_iterations = n.parse().unwrap();
    }
    let mut ws = Workspace::new();
    for i in 0..15 {
        let t = std::time::Instant::now();
        match step(&params, &mut model, &mut state, &pins, &sched, 0.02, &mut ws) {
            Ok(d) => println!("step {i}: reg {} newton {} substeps {} rejected {} fact {} cg {} res {:.3e} E {:.3e} ({:.3}s)", d.regularized, d.newton_iterations, d.substeps, d.rejected, d.factorizations, d.cg_iterations, d.residual, d.total_energy(), t.elapsed().as_secs_f64()),
            Err(e) => { println!("step {i}: {e}"); break; }
        }
    }
}
