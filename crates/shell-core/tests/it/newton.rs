//! Newton's loop: where it stops (the contraction estimate against the true minimiser), the
//! first iteration's Hessian from a predicted start, the quasi-static secant predictor, and
//! a slow blow-up that Newton solves step by step but the run's energy budget catches.

use fold_mesh::{Crease, InsertOptions, Mesh, Resolution};
use shell_core::reference::{crease, Config, Outcome};
use shell_core::{
    step, AngleRamp, BendingModel, Convergence, Hessian, HessianChoice, Integrator, Material,
    ModelOptions, Pins, Ramp, Schedule, ShellModel, SolverParams, State, StepDiagnostics, Vec3,
    Workspace,
};

/// A 0.1 × 0.05 m kami strip with a valley crease across its middle, the half x < 0.05
/// pinned, the crease ramped to 150° over 0.5 s.
struct Flap {
    model: ShellModel,
    state: State,
    pins: Pins,
    schedule: Schedule,
}

impl Flap {
    fn new() -> Flap {
        let mut mesh = Mesh::rectangle(0.1, 0.05, Resolution::EdgeLength(0.005)).unwrap();
        let id = mesh.new_fold_id();
        mesh.insert_segment(
            [0.05, 0.0],
            [0.05, 0.05],
            Crease::new(id, 150.0),
            &InsertOptions::default(),
        )
        .unwrap();
        let mat = Material::preset("kami").unwrap();
        let model = ShellModel::new(&mesh, &mat, &ModelOptions::default()).unwrap();
        let state = State::flat(&mesh);
        let mut pins = Pins::new(mesh.n_vertices());
        for v in mesh.vertices() {
            if mesh.uv(v)[0] < 0.05 - 1e-9 {
                pins.pin(v.idx(), state.x[v.idx()]);
            }
        }
        let mut schedule = Schedule::new();
        for (h, hinge) in model.hinges().iter().enumerate() {
            if hinge.kind.is_crease() {
                schedule
                    .push(AngleRamp {
                        hinge: h,
                        from: 0.0,
                        to: 150f64.to_radians(),
                        start: 0.0,
                        duration: 0.5,
                        ramp: Ramp::Linear,
                    })
                    .unwrap();
            }
        }
        Flap {
            model,
            state,
            pins,
            schedule,
        }
    }

    /// `n` steps of 1/30 s with `params`.
    fn run(&mut self, params: &SolverParams, n: usize) -> Vec<StepDiagnostics> {
        let mut ws = Workspace::new();
        (0..n).map(|_| self.step(params, &mut ws)).collect()
    }

    fn step(&mut self, params: &SolverParams, ws: &mut Workspace) -> StepDiagnostics {
        step(
            params,
            &mut self.model,
            &mut self.state,
            &self.pins,
            &self.schedule,
            1.0 / 30.0,
            ws,
        )
        .unwrap()
    }
}

fn max_distance(a: &[Vec3], b: &[Vec3]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// From the same state, one step at the default tolerance lands within that tolerance of
/// the step's minimiser (found at a tolerance 10³ times tighter), while the flap rotates.
#[test]
fn newton_stops_within_its_tolerance_of_the_minimiser() {
    let mut flap = Flap::new();
    let params = SolverParams::default();
    assert_eq!(params.convergence, Convergence::Contraction);
    flap.run(&params, 6);
    let tight = SolverParams {
        step_tolerance: 1e-10,
        ..params.clone()
    };
    let mean_edge = 0.005;
    let mut worst: f64 = 0.0;
    for _ in 0..6 {
        let start = flap.state.clone();
        let mut reference = Flap::new();
        reference.state = start.clone();
        reference.run(&tight, 1);
        let d = flap.run(&params, 1);
        assert!(d[0].newton_iterations >= 2, "a step that moves the flap");
        worst = worst.max(max_distance(&flap.state.x, &reference.state.x));
    }
    let tol = params.step_tolerance * mean_edge;
    assert!(
        worst <= 2.0 * tol,
        "a step ended {worst:.3e} m from its minimiser, tolerance {tol:.3e} m"
    );
}

/// The first iteration from the inertial prediction without the membrane's stress term:
/// the flap folds in fewer Newton iterations than with the exact Hessian throughout, and
/// ends in the same place.
#[test]
fn the_first_iteration_without_membrane_stress_saves_iterations_on_a_rotating_flap() {
    let adaptive = SolverParams::default();
    let exact = SolverParams {
        hessian: HessianChoice::Fixed(Hessian::Exact),
        ..adaptive.clone()
    };
    let (mut a, mut b) = (Flap::new(), Flap::new());
    let newton = |d: Vec<StepDiagnostics>| d.iter().map(|s| s.newton_iterations).sum::<usize>();
    let (na, nb) = (newton(a.run(&adaptive, 24)), newton(b.run(&exact, 24)));
    assert!(
        (na as f64) < 0.75 * nb as f64,
        "Newton iterations: {na} adaptive, {nb} exact"
    );
    let apart = max_distance(&a.state.x, &b.state.x);
    assert!(apart < 1e-6, "the two runs end {apart:.3e} m apart");
    let angle = a.model.angles(&a.state.x);
    for (h, _) in a
        .model
        .hinges()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.kind.is_crease())
    {
        let deg = angle[h].to_degrees();
        assert!((deg - 150.0).abs() < 2.0, "crease hinge {h} at {deg}°");
    }
}

/// Quasi-static steps start from the last step's motion again (the secant predictor of path
/// following): the flap folds in a fraction of the Newton iterations it takes from the last
/// equilibrium (a fresh workspace each step has no last motion), to the same equilibria.
#[test]
fn quasi_static_steps_start_from_the_last_motion() {
    let params = SolverParams::new(Integrator::QuasiStatic);
    let (mut a, mut b) = (Flap::new(), Flap::new());
    let mut ws = Workspace::new();
    let (mut na, mut nb) = (0, 0);
    for _ in 0..12 {
        na += a.step(&params, &mut ws).newton_iterations;
        nb += b.step(&params, &mut Workspace::new()).newton_iterations;
    }
    assert!(
        (na as f64) < 0.5 * nb as f64,
        "Newton iterations: {na} from the last motion, {nb} from the last equilibrium"
    );
    let apart = max_distance(&a.state.x, &b.state.x);
    assert!(apart < 1e-7, "the two runs end {apart:.3e} m apart");
}

/// Undamped Newmark on the 90° crease fold gains a little energy in every sub-step, each
/// gain below the per-sub-step blow-up factor, and Newton converges on every step of the
/// climb: the run fails because its energy exceeds what was ever supplied to the sheet.
#[test]
fn a_slow_blow_up_fails_against_the_energy_supplied() {
    let run = crease::run(
        90.0,
        &Config {
            integrator: Integrator::NEWMARK,
            dt: 1.0 / 120.0,
            edge_length: 0.02,
            reuse: true,
            bending: BendingModel::Hinge,
        },
    );
    match &run.outcome {
        Outcome::Diverged(why) => assert!(
            why.contains("exceeds the blow-up factor times") && why.contains("supplied"),
            "{why}"
        ),
        other => panic!("expected a diverged run, got {other:?}"),
    }
    // A run that folds and rings down is within its budget.
    let damped = crease::run(
        90.0,
        &Config {
            integrator: Integrator::NEWMARK_DAMPED,
            dt: 1.0 / 120.0,
            edge_length: 0.02,
            reuse: true,
            bending: BendingModel::Hinge,
        },
    );
    assert_eq!(damped.outcome, Outcome::Stable);
}
