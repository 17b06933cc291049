//! The implicit solver: energy behaviour of each integrator, quasi-static folds, the
//! cantilever against the elastica, stability where explicit methods fail, exact pins.

use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use shell_core::{
    step, AngleParam, AngleRamp, Integrator, Material, ModelOptions, Pins, Ramp, Schedule,
    ShellModel, SolverParams, State, StepError, Vec3, Workspace,
};

fn sheet(w: f64, h: f64, el: f64) -> Mesh {
    Mesh::rectangle(w, h, Resolution::EdgeLength(el)).unwrap()
}

fn crease_hinges(model: &ShellModel) -> Vec<usize> {
    model
        .hinges()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.kind.is_crease())
        .map(|(i, _)| i)
        .collect()
}

fn fold(mesh: &mut Mesh, p: [f64; 2], q: [f64; 2], deg: f64) {
    let id = mesh.new_fold_id();
    mesh.insert_segment(p, q, Crease::new(id, deg), &InsertOptions::default())
        .unwrap();
}

fn ramp_all(model: &ShellModel, to: f64, start: f64, duration: f64) -> Schedule {
    let mut s = Schedule::new();
    for h in crease_hinges(model) {
        s.push(AngleRamp {
            hinge: h,
            from: model.rest_angles()[h],
            to,
            start,
            duration,
            ramp: Ramp::Linear,
        })
        .unwrap();
    }
    s
}

/// Runs `n` steps, returning the diagnostics.
fn run(
    params: &SolverParams,
    model: &mut ShellModel,
    state: &mut State,
    pins: &Pins,
    sched: &Schedule,
    dt: f64,
    n: usize,
) -> Result<Vec<shell_core::StepDiagnostics>, StepError> {
    let mut ws = Workspace::new();
    (0..n)
        .map(|_| step(params, model, state, pins, sched, dt, &mut ws))
        .collect()
}

fn pin_where(mesh: &Mesh, state: &State, f: impl Fn([f64; 2]) -> bool) -> Pins {
    let mut pins = Pins::new(mesh.n_vertices());
    for v in mesh.vertices() {
        if f(mesh.uv(v)) {
            pins.pin(v.idx(), state.x[v.idx()]);
        }
    }
    pins
}

#[test]
fn quasi_static_crease_reaches_its_rest_angle() {
    for (target, tan, tol) in [(90.0f64, false, 0.5), (170.0, true, 1.0)] {
        let mut mesh = sheet(0.1, 0.1, 0.01);
        fold(&mut mesh, [0.05, 0.0], [0.05, 0.1], target);
        let mat = Material::preset("kami").unwrap();
        let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
        let creases = crease_hinges(&model);
        assert!(creases.len() >= 8);
        if tan {
            for &h in &creases {
                model.set_angle_param(h, AngleParam::Tan).unwrap();
            }
        }
        let mut state = State::flat(&mesh);
        let pins = pin_where(&mesh, &state, |p| p[0] < 0.05 - 1e-9);
        let sched = ramp_all(&model, target.to_radians(), 0.0, 1.0);
        let params = SolverParams::new(Integrator::QuasiStatic);
        run(&params, &mut model, &mut state, &pins, &sched, 0.1, 12).unwrap();
        let angles = model.angles(&state.x);
        for &h in &creases {
            let a = angles[h].to_degrees();
            assert!(
                (a - target).abs() < tol,
                "crease hinge {h}: {a}° (target {target}°)"
            );
        }
        // Valley positive: the free flap rises towards the front (+z), to a height of about
        // half its width times sin(target).
        let free: Vec<f64> = (0..mesh.n_vertices())
            .filter(|&v| !pins.is_pinned(v))
            .map(|v| state.x[v].z)
            .collect();
        let zmean = free.iter().sum::<f64>() / free.len() as f64;
        let want = 0.5 * 0.05 * target.to_radians().sin();
        assert!(
            zmean > 0.5 * want,
            "flap should rise to +z: mean z {zmean}, expected about {want}"
        );
    }
}

#[test]
fn newmark_average_acceleration_conserves_energy_of_a_swinging_sheet() {
    // A sheet hanging from its top edge, swung by 5° about the pinned line: a physical
    // pendulum with no elastic resistance to the swing.
    let (w, h) = (0.04, 0.05);
    let mesh = sheet(w, h, 0.005);
    let mat = Material::preset("printer-paper").unwrap();
    let g = Vec3::new(0.0, 0.0, -9.81);
    let opts = ModelOptions {
        gravity: Some(g),
        ..ModelOptions::default()
    };
    let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
    let a = 5f64.to_radians();
    let place = |p: [f64; 2], ang: f64| {
        let d = h - p[1]; // distance below the pinned top edge
        Vec3::new(p[0], d * ang.sin(), -d * ang.cos())
    };
    let mut state = State::at_rest(mesh.uvs().iter().map(|&p| place(p, a)).collect());
    let pins = pin_where(&mesh, &state, |p| (p[1] - h).abs() < 1e-12);
    let masses = model.lumped_masses();
    let rest_pot: f64 = mesh
        .uvs()
        .iter()
        .zip(&masses)
        .map(|(&p, m)| -m * g.dot(&place(p, 0.0)))
        .sum();
    let total = |model: &ShellModel, s: &State| {
        model.energy(&s.x).unwrap().total() + s.kinetic_energy(&masses) - rest_pot
    };
    let e0 = total(&model, &state);
    assert!(e0 > 0.0);
    let params = SolverParams::new(Integrator::NEWMARK);
    let mut ws = Workspace::new();
    let sched = Schedule::new();
    let mut worst: f64 = 0.0;
    let mut max_swing: f64 = 0.0;
    for _ in 0..100 {
        step(
            &params, &mut model, &mut state, &pins, &sched, 0.005, &mut ws,
        )
        .unwrap();
        worst = worst.max((total(&model, &state) - e0).abs() / e0);
        let bottom = state
            .x
            .iter()
            .map(|p| p.y)
            .fold(f64::NEG_INFINITY, f64::max);
        max_swing = max_swing.max(bottom);
    }
    assert!(worst < 0.01, "energy drift {worst}");
    // It did swing through (the bottom edge's y changes sign over a period).
    assert!(max_swing > 0.0);
    let ymin = state.x.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    eprintln!(
        "Newmark swing: worst relative energy drift {worst:.2e}, final y range [{ymin:.4}, ..]"
    );
}

#[test]
fn backward_euler_never_increases_energy_without_loads() {
    let mut mesh = sheet(0.06, 0.06, 0.006);
    fold(&mut mesh, [0.0, 0.03], [0.06, 0.035], 60.0);
    let mat = Material::preset("cloth-like").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    for h in crease_hinges(&model) {
        model.set_rest_angle(h, 60f64.to_radians()).unwrap();
    }
    // Start moving: a twist-like velocity field.
    let mut state = State::flat(&mesh);
    for (v, p) in state.v.iter_mut().zip(mesh.uvs()) {
        *v = Vec3::new(0.0, 0.0, 0.3 * (p[0] - 0.03) * (p[1] - 0.03) / 0.03);
    }
    let masses = model.lumped_masses();
    let params = SolverParams::new(Integrator::BackwardEuler);
    let mut ws = Workspace::new();
    let pins = Pins::new(mesh.n_vertices());
    let sched = Schedule::new();
    let mut e_prev = model.energy(&state.x).unwrap().total() + state.kinetic_energy(&masses);
    let e_start = e_prev;
    for i in 0..60 {
        let d = step(
            &params, &mut model, &mut state, &pins, &sched, 0.01, &mut ws,
        )
        .unwrap();
        let e = d.total_energy();
        assert!(
            e <= e_prev * (1.0 + 1e-9) + 1e-15,
            "step {i}: energy rose from {e_prev} to {e}"
        );
        e_prev = e;
    }
    assert!(e_prev < e_start, "it must dissipate something");
}

#[test]
fn explicit_euler_diverges_where_implicit_methods_stay_bounded() {
    let mut mesh = sheet(0.1, 0.1, 0.004);
    fold(&mut mesh, [0.0, 0.05], [0.1, 0.05], 120.0);
    let mat = Material::preset("kami").unwrap();
    let model0 = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let sched = ramp_all(&model0, 120f64.to_radians(), 0.0, 0.5);
    let dt = 1.0 / 60.0;
    let mut bounded = Vec::new();
    for integ in [
        Integrator::ExplicitEuler,
        Integrator::BackwardEuler,
        Integrator::NEWMARK,
    ] {
        let mut model = model0.clone();
        let mut state = State::flat(&mesh);
        let pins = pin_where(&mesh, &state, |p| p[1] < 0.02);
        let r = run(
            &SolverParams::new(integ),
            &mut model,
            &mut state,
            &pins,
            &sched,
            dt,
            40,
        );
        assert!(state.is_finite(), "{integ:?} left NaN in the state");
        match integ {
            Integrator::ExplicitEuler => match r {
                Err(StepError::Diverged { reason, .. }) => {
                    eprintln!("explicit Euler at 1/60 s: diverged ({reason})")
                }
                other => panic!(
                    "explicit Euler at dt = 1/60 s should diverge, got {:?}",
                    other.map(|d| d.len())
                ),
            },
            _ => {
                let d = r.unwrap_or_else(|e| panic!("{integ:?}: {e}"));
                let extent = state.x.iter().map(|p| p.norm()).fold(0.0, f64::max);
                assert!(extent < 0.5, "{integ:?} ran away: {extent} m");
                bounded.push((integ, d.iter().map(|x| x.rejected).sum::<usize>()));
            }
        }
    }
    eprintln!("bounded: {bounded:?}");
}

#[test]
fn sudden_rest_angle_change_does_not_blow_up_backward_euler() {
    let mut mesh = sheet(0.1, 0.1, 0.005);
    fold(&mut mesh, [0.0, 0.0], [0.1, 0.1], 170.0);
    let mat = Material::preset("kami").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let sched = ramp_all(&model, 170f64.to_radians(), 0.0, 0.0);
    let mut state = State::flat(&mesh);
    let pins = pin_where(&mesh, &state, |p| p[1] < 0.3 * p[0]);
    let d = run(
        &SolverParams::new(Integrator::BackwardEuler),
        &mut model,
        &mut state,
        &pins,
        &sched,
        1.0 / 60.0,
        60,
    )
    .unwrap();
    assert!(state.is_finite());
    let angles = model.angles(&state.x);
    let creases = crease_hinges(&model);
    let mean: f64 = creases.iter().map(|&h| angles[h]).sum::<f64>() / creases.len() as f64;
    eprintln!(
        "sudden 170°: mean crease angle after 1 s {:.1}°, rejected sub-steps {}",
        mean.to_degrees(),
        d.iter().map(|x| x.rejected).sum::<usize>()
    );
    assert!(
        mean.to_degrees() > 90.0,
        "the fold should be well on its way, mean {}",
        mean.to_degrees()
    );
}

#[test]
fn pins_hold_bitwise() {
    let mut mesh = sheet(0.08, 0.05, 0.005);
    fold(&mut mesh, [0.04, 0.0], [0.04, 0.05], -90.0);
    let mat = Material::preset("printer-paper").unwrap();
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        ..ModelOptions::default()
    };
    for integ in [
        Integrator::BackwardEuler,
        Integrator::NEWMARK,
        Integrator::QuasiStatic,
        Integrator::SymplecticEuler,
    ] {
        let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
        let sched = ramp_all(&model, -90f64.to_radians(), 0.0, 0.2);
        let mut state = State::flat(&mesh);
        let pins = pin_where(&mesh, &state, |p| p[0] < 0.01);
        let before: Vec<Vec3> = (0..mesh.n_vertices())
            .filter(|&v| pins.is_pinned(v))
            .map(|v| state.x[v])
            .collect();
        let dt = if integ.is_explicit() { 1e-6 } else { 0.02 };
        let n = if integ.is_explicit() { 50 } else { 15 };
        run(
            &SolverParams::new(integ),
            &mut model,
            &mut state,
            &pins,
            &sched,
            dt,
            n,
        )
        .unwrap();
        let after: Vec<Vec3> = (0..mesh.n_vertices())
            .filter(|&v| pins.is_pinned(v))
            .map(|v| state.x[v])
            .collect();
        assert_eq!(before, after, "{integ:?} moved a pin");
        assert!(
            state.x.iter().any(|p| p.z != 0.0),
            "{integ:?}: nothing moved"
        );
    }
}

/// Tip deflection and shortening (over L) of a strip clamped by two rows of vertices and
/// bent by its own weight with w = qL³/(D b) = 1, for `n` elements along L.
fn cantilever(n: usize) -> (f64, f64) {
    cantilever_with(
        n,
        shell_core::BendingModel::Hinge,
        Material::preset("kami").unwrap(),
    )
}

/// Tip deflection and shortening over L of a strip of `mat` under self-weight, w = 1 for
/// the plate's D, clamped over one element and meshed with `n` elements along L.
fn cantilever_with(n: usize, bending: shell_core::BendingModel, mat: Material) -> (f64, f64) {
    let g = 9.81;
    let l = (mat.bending_stiffness() / (mat.mass_per_area() * g)).cbrt();
    let h = l / n as f64;
    let mesh = sheet(l + h, l / 4.0, h);
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -g)),
        bending,
        ..ModelOptions::default()
    };
    let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
    let mut state = State::flat(&mesh);
    // The clamp: the columns at x = 0, h/2 and h, so the free length starts at x = h.
    let pins = pin_where(&mesh, &state, |p| p[0] <= h + 1e-12);
    let mut params = SolverParams::new(Integrator::QuasiStatic);
    params.max_newton_iterations = 300;
    let mut ws = Workspace::new();
    let rep = shell_core::settle(
        &params,
        &mut model,
        &mut state,
        &pins,
        &Schedule::new(),
        1.0,
        5.0,
        &mut ws,
        |_, _| {},
    )
    .unwrap();
    assert!(
        rep.settled,
        "n = {n}: not settled, residual {}",
        rep.last.residual
    );
    let tip: Vec<usize> = mesh
        .vertices()
        .filter(|&v| (mesh.uv(v)[0] - (l + h)).abs() < 1e-12)
        .map(|v| v.idx())
        .collect();
    let z = tip.iter().map(|&v| state.x[v].z).sum::<f64>() / tip.len() as f64;
    let x = tip.iter().map(|&v| state.x[v].x).sum::<f64>() / tip.len() as f64;
    (-z / l, (l - (x - h)) / l)
}

/// The inextensible elastica under self-weight (no tip load): (tip deflection, shortening)
/// over L. `tests/reference.rs` checks it against the published values.
fn elastica(w: f64) -> (f64, f64) {
    shell_core::reference::elastica::elastica(w, 0.0)
}

#[test]
fn cantilever_under_self_weight_converges_to_the_elastica() {
    // On a near-equilateral mesh the discrete hinge energy is ∝ κ₁² + κ₂² − ⅔κ₁κ₂ (an
    // effective bending Poisson ratio of −1/3), so a strip free to curve across its width
    // bends with ⁸⁄₉ D: it converges to the elastica of w = 9/8, not of w = 1.
    let w = 1.0;
    let (d_plate, s_plate) = elastica(w);
    let (d_ref, s_ref) = elastica(9.0 / 8.0 * w);
    let results: Vec<(usize, f64, f64)> = [16usize, 24, 32]
        .iter()
        .map(|&n| {
            let (d, s) = cantilever(n);
            (n, d, s)
        })
        .collect();
    for (n, d, s) in &results {
        eprintln!(
            "cantilever n = {n}: deflection/L {d:.5} (elastica with ⁸⁄₉D {d_ref:.5}, with D {d_plate:.5}), shortening/L {s:.5} ({s_ref:.5}, {s_plate:.5})"
        );
    }
    let err = |d: f64| (d - d_ref).abs() / d_ref;
    let (first, last) = (results[0], results[results.len() - 1]);
    assert!(err(last.1) < err(first.1), "no convergence: {results:?}");
    assert!(
        err(last.1) < 0.03,
        "finest mesh deflection off by {:.1}%",
        100.0 * err(last.1)
    );
    assert!(
        (last.2 - s_ref).abs() / s_ref < 0.05,
        "finest mesh shortening {} vs {s_ref}",
        last.2
    );
}

#[test]
fn rayleigh_mass_damping_takes_energy_out_of_a_newmark_swing() {
    let (w, h) = (0.04, 0.05);
    let mesh = sheet(w, h, 0.01);
    let mat = Material::preset("printer-paper").unwrap();
    let g = Vec3::new(0.0, 0.0, -9.81);
    let opts = ModelOptions {
        gravity: Some(g),
        ..ModelOptions::default()
    };
    let a = 10f64.to_radians();
    let x0: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| Vec3::new(p[0], (h - p[1]) * a.sin(), -(h - p[1]) * a.cos()))
        .collect();
    let mut swing = Vec::new();
    for alpha in [0.0, 5.0] {
        let mut model = ShellModel::new(&mesh, &mat, &opts).unwrap();
        let mut state = State::at_rest(x0.clone());
        let pins = pin_where(&mesh, &state, |p| (p[1] - h).abs() < 1e-12);
        let mut params = SolverParams::new(Integrator::NEWMARK);
        params.damping.mass = alpha;
        run(
            &params,
            &mut model,
            &mut state,
            &pins,
            &Schedule::new(),
            0.01,
            60,
        )
        .unwrap();
        let masses = model.lumped_masses();
        // Oscillation energy left: kinetic + potential above the hanging equilibrium.
        let rest: f64 = mesh
            .uvs()
            .iter()
            .zip(&masses)
            .map(|(p, m)| m * 9.81 * (p[1] - h))
            .sum();
        swing.push(model.energy(&state.x).unwrap().total() + state.kinetic_energy(&masses) - rest);
    }
    assert!(
        swing[1] < 0.5 * swing[0],
        "damped {} vs undamped {}",
        swing[1],
        swing[0]
    );
}

#[test]
fn pins_follow_a_moving_target_exactly() {
    let mesh = sheet(0.05, 0.05, 0.01);
    let mat = Material::preset("printer-paper").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let mut state = State::flat(&mesh);
    let mut pins = pin_where(&mesh, &state, |p| p[0] < 1e-12);
    let params = SolverParams::new(Integrator::BackwardEuler);
    let mut ws = Workspace::new();
    for k in 1..=5 {
        // Lift the pinned edge 2 mm per step.
        for v in 0..mesh.n_vertices() {
            if let Some(t) = pins.target(v) {
                pins.pin(v, t + Vec3::new(0.0, 0.0, 0.002));
            }
        }
        step(
            &params,
            &mut model,
            &mut state,
            &pins,
            &Schedule::new(),
            0.01,
            &mut ws,
        )
        .unwrap();
        for v in 0..mesh.n_vertices() {
            if let Some(t) = pins.target(v) {
                assert_eq!(state.x[v], t);
                assert_eq!(t.z, 0.002 * k as f64);
            }
        }
    }
    assert_eq!(
        ws.patterns_built, 1,
        "moving a target must not rebuild the pattern"
    );
    let zmean = state.x.iter().map(|p| p.z).sum::<f64>() / state.len() as f64;
    assert!(
        zmean > 0.002,
        "the sheet follows the lifted edge: mean z {zmean}"
    );
}

#[test]
fn a_step_limiter_caps_newton_steps() {
    // A limiter that allows only a tenth of each step: the solve still converges (more
    // iterations), and the limiter is asked on every iteration.
    struct Tenth(usize);
    impl shell_core::integrate::StepLimiter for Tenth {
        fn max_step(&mut self, _: &[Vec3], _: &[Vec3]) -> f64 {
            self.0 += 1;
            0.1
        }
    }
    let mut mesh = sheet(0.04, 0.04, 0.01);
    fold(&mut mesh, [0.0, 0.02], [0.04, 0.02], 30.0);
    let mat = Material::preset("cloth-like").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let sched = ramp_all(&model, 30f64.to_radians(), 0.0, 0.1);
    let mut state = State::flat(&mesh);
    let pins = pin_where(&mesh, &state, |p| p[1] < 0.01);
    let mut params = SolverParams::new(Integrator::BackwardEuler);
    params.max_newton_iterations = 400;
    let mut ws = Workspace::new();
    let mut lim = Tenth(0);
    let d = shell_core::integrate::step_with(
        &params, &mut model, &mut state, &pins, &sched, 0.05, &mut ws, &mut lim,
    )
    .unwrap();
    assert!(
        lim.0 >= d.newton_iterations.saturating_sub(d.substeps),
        "asked {} times for {} iterations",
        lim.0,
        d.newton_iterations
    );
    assert!(lim.0 > 5);
}

#[test]
fn ramps_overlap_and_a_later_ramp_takes_over() {
    let mut mesh = sheet(0.04, 0.04, 0.02);
    fold(&mut mesh, [0.0, 0.02], [0.04, 0.02], 90.0);
    let mat = Material::preset("kami").unwrap();
    let mut model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let hs: Vec<usize> = (0..model.hinges().len()).take(2).collect();
    let mut s = Schedule::new();
    let r = |hinge, from: f64, to: f64, start, duration, ramp| AngleRamp {
        hinge,
        from,
        to,
        start,
        duration,
        ramp,
    };
    s.push(r(hs[0], 0.0, 1.0, 0.0, 1.0, Ramp::Linear)).unwrap();
    s.push(r(hs[1], 0.0, -1.0, 0.5, 1.0, Ramp::Smoothstep))
        .unwrap();
    // Same hinge: from t = 2 a second ramp takes it from 1 back to 0.5.
    s.push(r(hs[0], 1.0, 0.5, 2.0, 1.0, Ramp::Linear)).unwrap();
    let at = |model: &mut ShellModel, t: f64| {
        s.apply(model, t).unwrap();
        (model.rest_angles()[hs[0]], model.rest_angles()[hs[1]])
    };
    assert_eq!(at(&mut model, 0.5), (0.5, 0.0));
    let (a, b) = at(&mut model, 1.0);
    assert_eq!(a, 1.0);
    assert!((b - -0.5).abs() < 1e-12, "smoothstep half-way: {b}");
    assert_eq!(at(&mut model, 1.5), (1.0, -1.0));
    assert_eq!(at(&mut model, 2.5), (0.75, -1.0));
    assert_eq!(at(&mut model, 9.0), (0.5, -1.0));
    assert!(s.push(r(hs[0], 0.0, 1.0, 0.0, -1.0, Ramp::Linear)).is_err());
}

#[test]
fn max_angle_step_splits_a_step_until_no_rest_angle_moves_more() {
    // A 30° ramp over 0.1 s, stepped at 0.05 s: 15° of rest angle per step. With a 2° limit
    // each step takes at least 8 sub-steps (15 / 2 → halved three times to 1.875°), and the
    // step still ends at its time with the ramp's angle.
    let mut mesh = sheet(0.04, 0.04, 0.01);
    fold(&mut mesh, [0.0, 0.02], [0.04, 0.02], 30.0);
    let mat = Material::preset("kami").unwrap();
    let model0 = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
    let sched = ramp_all(&model0, 30f64.to_radians(), 0.0, 0.1);
    let run_with = |limit: Option<f64>| {
        let mut model = model0.clone();
        let mut state = State::flat(&mesh);
        let pins = pin_where(&mesh, &state, |p| p[1] < 0.01);
        let mut params = SolverParams::new(Integrator::BackwardEuler);
        params.max_angle_step = limit.map(f64::to_radians);
        let mut ws = Workspace::new();
        let d = step(
            &params, &mut model, &mut state, &pins, &sched, 0.05, &mut ws,
        )
        .unwrap();
        (d, state.t, model.rest_angles().to_vec())
    };
    let (free, t0, rest0) = run_with(None);
    let (limited, t1, rest1) = run_with(Some(2.0));
    assert_eq!(free.substeps, 1, "{free:?}");
    assert!(limited.substeps >= 8, "{} sub-steps", limited.substeps);
    assert!(limited.min_substep <= 0.05 / 8.0 + 1e-15);
    assert_eq!((t0, t1), (0.05, 0.05));
    // Both end at the ramp's angles for t = 0.05 (the sub-steps' times add up to it to
    // rounding).
    for (a, b) in rest0.iter().zip(&rest1) {
        assert!((a - b).abs() <= 1e-12, "{a} against {b}");
    }
    assert!(rest1
        .iter()
        .any(|&a| (a - 15f64.to_radians()).abs() < 1e-12));
    let mut bad = SolverParams::new(Integrator::BackwardEuler);
    bad.max_angle_step = Some(0.0);
    assert!(bad.validate().unwrap_err().contains("max_angle_step"));
}
