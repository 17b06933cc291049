//! A dynamic reference: a 40 × 50 mm sheet of printer paper pinned along its top edge,
//! released at rest [`AMPLITUDE_DEG`]° from the vertical, swinging under gravity (a
//! physical pendulum whose motion bends nothing).
//!
//! The measured quantity is the swing angle θ(t) of the free vertices' centre of mass about
//! the pinned line. A configuration's trajectory is compared with Newmark
//! (average-acceleration) runs at a step `dt_ref` (dt/16 of the step under test, or of the
//! finest step in a matrix) on the same mesh (`temporal` error) and on the mesh refined
//! twice, edge/4 (`total`, the headline; `spatial` is the gap between the two references).
//! Errors are the largest |Δθ| over the horizon divided by the amplitude.
//!
//! A run whose late amplitude falls below half the reference's is too damped.
//!
//! [`run_with`] and [`reference_with`] scale the paper's Young's modulus, for the stability
//! map against stiffness: the membrane's fastest mode (edge over wave speed √(E/ρ)) sets the
//! explicit methods' critical step, while the swing itself is set by gravity.

use super::{pin_where, rectangle, Config, Meter, Outcome, Run};
use crate::{
    step, BendingModel, Integrator, Material, ModelOptions, Pins, Schedule, ShellModel,
    SolverParams, State, Vec3, Workspace,
};
use fold_mesh::Mesh;

/// The sheet's width along the pinned edge (m).
pub const WIDTH: f64 = 0.04;
/// The sheet's height below the pinned edge (m).
pub const HEIGHT: f64 = 0.05;
/// The release angle (degrees).
pub const AMPLITUDE_DEG: f64 = 10.0;
/// The default horizon (s): about two periods.
pub const HORIZON: f64 = 0.8;

/// Swing angle against time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Times (s), increasing, starting at 0.
    pub t: Vec<f64>,
    /// Swing angle (rad).
    pub theta: Vec<f64>,
}

impl Trajectory {
    /// θ at time `t` by linear interpolation (clamped to the ends).
    pub fn at(&self, t: f64) -> f64 {
        let i = self.t.partition_point(|&s| s < t);
        if i == 0 {
            return self.theta[0];
        }
        if i >= self.t.len() {
            return *self.theta.last().expect("non-empty");
        }
        let (t0, t1) = (self.t[i - 1], self.t[i]);
        let a = (t - t0) / (t1 - t0);
        self.theta[i - 1] * (1.0 - a) + self.theta[i] * a
    }

    /// Largest |θ − θ_other| over this trajectory's times, over the amplitude.
    pub fn distance(&self, other: &Trajectory) -> f64 {
        let amp = AMPLITUDE_DEG.to_radians();
        self.t
            .iter()
            .zip(&self.theta)
            .map(|(&t, &th)| (th - other.at(t)).abs() / amp)
            .fold(0.0, f64::max)
    }

    /// Largest |θ| over the second half of the trajectory.
    pub fn late_amplitude(&self) -> f64 {
        let end = self.t.last().copied().unwrap_or(0.0);
        self.t
            .iter()
            .zip(&self.theta)
            .filter(|(&t, _)| t >= 0.5 * end)
            .map(|(_, th)| th.abs())
            .fold(0.0, f64::max)
    }
}

struct Setup {
    mesh: Mesh,
    model: ShellModel,
    state: State,
    pins: Pins,
    free: Vec<usize>,
}

fn setup(edge: f64, youngs_scale: f64, bending: BendingModel) -> Setup {
    let mesh = rectangle(WIDTH, HEIGHT, edge);
    let paper = Material::preset("printer-paper").expect("printer-paper");
    let mat = Material::new(
        paper.youngs_modulus() * youngs_scale,
        paper.poisson_ratio(),
        paper.thickness(),
        paper.density(),
    )
    .expect("scaled printer paper");
    let opts = ModelOptions {
        gravity: Some(Vec3::new(0.0, 0.0, -9.81)),
        bending,
        ..ModelOptions::default()
    };
    let model = ShellModel::new(&mesh, &mat, &opts).expect("model");
    let a = AMPLITUDE_DEG.to_radians();
    let x: Vec<Vec3> = mesh
        .uvs()
        .iter()
        .map(|p| {
            let d = HEIGHT - p[1];
            Vec3::new(p[0], d * a.sin(), HEIGHT - d * a.cos())
        })
        .collect();
    let state = State::at_rest(x);
    let mut pins = pin_where(&mesh, |p| (p[1] - HEIGHT).abs() < 1e-9);
    for v in 0..mesh.n_vertices() {
        if pins.is_pinned(v) {
            pins.pin(v, state.x[v]);
        }
    }
    let free = (0..mesh.n_vertices())
        .filter(|&v| !pins.is_pinned(v))
        .collect();
    Setup {
        mesh,
        model,
        state,
        pins,
        free,
    }
}

fn angle(s: &Setup, state: &State) -> f64 {
    let n = s.free.len() as f64;
    let (y, z) = s.free.iter().fold((0.0, 0.0), |(y, z), &v| {
        (y + state.x[v].y, z + state.x[v].z)
    });
    (y / n).atan2(HEIGHT - z / n)
}

/// Integrates the swing over `horizon` s; returns the trajectory and the error, if any.
fn integrate(
    s: &mut Setup,
    params: &SolverParams,
    dt: f64,
    horizon: f64,
    mut meter: Option<&mut Meter>,
) -> (Trajectory, Option<String>) {
    let mut ws = Workspace::new();
    let sched = Schedule::new();
    let mut state = s.state.clone();
    let mut tr = Trajectory {
        t: vec![0.0],
        theta: vec![angle(s, &state)],
    };
    while state.t < horizon - 1e-9 * dt {
        let h = dt.min(horizon - state.t);
        match step(
            params,
            &mut s.model,
            &mut state,
            &s.pins,
            &sched,
            h,
            &mut ws,
        ) {
            Ok(d) => {
                if let Some(m) = meter.as_deref_mut() {
                    m.add(&d);
                }
            }
            Err(e) => return (tr, Some(e.to_string())),
        }
        tr.t.push(state.t);
        tr.theta.push(angle(s, &state));
    }
    (tr, None)
}

/// The reference trajectory: Newmark (average acceleration) at `dt_ref` on a mesh of edge
/// `edge`, with hinges.
pub fn reference(edge: f64, dt_ref: f64, horizon: f64) -> Trajectory {
    reference_with(edge, dt_ref, horizon, 1.0, BendingModel::Hinge)
}

/// [`reference()`] for paper whose Young's modulus is scaled by `youngs_scale`, bending by
/// `bending`.
pub fn reference_with(
    edge: f64,
    dt_ref: f64,
    horizon: f64,
    youngs_scale: f64,
    bending: BendingModel,
) -> Trajectory {
    let mut s = setup(edge, youngs_scale, bending);
    let params = SolverParams::new(Integrator::NEWMARK);
    let (tr, err) = integrate(&mut s, &params, dt_ref, horizon, None);
    assert!(err.is_none(), "the swing reference failed: {err:?}");
    tr
}

/// Runs the swing at `config` over `horizon` s against `same_mesh` (the reference on the
/// same mesh) and `refined` (on the mesh refined twice), both made with `config`'s bending
/// model. Errors: `total` (the headline),
/// `temporal`, `spatial`, `amplitude` (late amplitude over the reference's, not an error:
/// 1 is perfect).
pub fn run(config: &Config, horizon: f64, same_mesh: &Trajectory, refined: &Trajectory) -> Run {
    run_with(config, horizon, same_mesh, refined, 1.0)
}

/// [`run`] for paper whose Young's modulus is scaled by `youngs_scale` (against references
/// made with the same scale); the scale is recorded as `youngs_scale` among the errors.
pub fn run_with(
    config: &Config,
    horizon: f64,
    same_mesh: &Trajectory,
    refined: &Trajectory,
    youngs_scale: f64,
) -> Run {
    let mut meter = Meter::start();
    let mut s = setup(config.edge_length, youngs_scale, config.bending);
    let (tr, err) = integrate(
        &mut s,
        &config.params(),
        config.dt,
        horizon,
        Some(&mut meter),
    );
    let amp_ratio = tr.late_amplitude() / same_mesh.late_amplitude().max(f64::MIN_POSITIVE);
    let outcome = match err {
        Some(e) => Outcome::Diverged(e),
        None if amp_ratio < 0.5 => Outcome::TooDamped,
        None => Outcome::Stable,
    };
    let errors = vec![
        ("total", tr.distance(refined)),
        ("temporal", tr.distance(same_mesh)),
        ("spatial", same_mesh.distance(refined)),
        ("amplitude", amp_ratio),
        ("youngs_scale", youngs_scale),
    ];
    let (mesh, pins) = (s.mesh, s.pins);
    meter.finish(
        "swing".into(),
        *config,
        outcome,
        errors,
        &["total"],
        &mesh,
        &pins,
    )
}
