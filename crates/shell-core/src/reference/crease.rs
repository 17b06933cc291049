//! A single crease folded to a target angle: a 0.1 m kami square with a valley crease down
//! the middle, one half pinned flat, the crease's rest angle ramped from 0 to the target
//! over [`RAMP`] s, no gravity. With nothing loading the free flap its equilibrium dihedral
//! angle is the target itself, so the error is the solver's alone.
//!
//! Measured: the final mean crease angle (error over the target, the headline), and the
//! simulated time after which the mean crease angle stays within 1° of the target
//! (`settle_time`, s; a run that never gets there within [`MAX_TIME`] is too damped, or
//! unsettled if it still oscillates).

use super::{pin_where, rectangle, Config, Meter, Outcome, Run};
use crate::{step, AngleRamp, Material, Ramp, Schedule, ShellModel, State, Workspace};
use fold_mesh::{Crease, InsertOptions};

/// The sheet's side (m).
pub const SIDE: f64 = 0.1;
/// Duration of the rest-angle ramp (s).
pub const RAMP: f64 = 0.5;
/// Simulated time of a run (s).
pub const MAX_TIME: f64 = 3.0;

/// Runs the fold to `target_deg` degrees at `config`. Errors: `angle` (final mean crease
/// angle against the target, relative; the headline) and `settle_time` (s, not relative;
/// infinite when it never settled within 1°).
pub fn run(target_deg: f64, config: &Config) -> Run {
    let mut meter = Meter::start();
    let mut mesh = rectangle(SIDE, SIDE, config.edge_length);
    let id = mesh.new_fold_id();
    mesh.insert_segment(
        [SIDE / 2.0, 0.0],
        [SIDE / 2.0, SIDE],
        Crease::new(id, target_deg),
        &InsertOptions::default(),
    )
    .expect("crease");
    let mat = Material::preset("kami").expect("kami");
    let mut model = ShellModel::new(&mesh, &mat, &config.model_options()).expect("model");
    let creases: Vec<usize> = (0..model.hinges().len())
        .filter(|&h| model.is_crease(h))
        .collect();
    let target = target_deg.to_radians();
    let mut sched = Schedule::new();
    for &h in &creases {
        sched
            .push(AngleRamp {
                hinge: h,
                from: model.rest_angles()[h],
                to: target,
                start: 0.0,
                duration: RAMP,
                ramp: Ramp::Linear,
            })
            .expect("ramp");
    }
    let mut state = State::flat(&mesh);
    let pins = pin_where(&mesh, |p| p[0] < SIDE / 2.0 - 1e-9);
    let params = config.params();
    let mut ws = Workspace::new();
    let mean = |model: &ShellModel, state: &State| {
        let a = model.angles(&state.x);
        creases.iter().map(|&h| a[h]).sum::<f64>() / creases.len() as f64
    };
    let mut outcome = Outcome::Stable;
    let mut last_out = 0.0f64; // last time the angle was more than 1° off
    let mut max_dev_late = 0.0f64; // swing about the target over the last second
    while state.t < MAX_TIME - 1e-9 {
        let dt = config.dt.min(MAX_TIME - state.t);
        match step(&params, &mut model, &mut state, &pins, &sched, dt, &mut ws) {
            Ok(d) => meter.add(&d),
            Err(e) => {
                outcome = Outcome::Diverged(e.to_string());
                break;
            }
        }
        let dev = (mean(&model, &state) - target).abs();
        if dev > 1f64.to_radians() {
            last_out = state.t;
        }
        if state.t > MAX_TIME - 1.0 {
            max_dev_late = max_dev_late.max(dev);
        }
    }
    let angle = mean(&model, &state);
    let settled = last_out < MAX_TIME - 1e-9;
    let settle_time = if settled && outcome == Outcome::Stable {
        last_out
    } else {
        f64::INFINITY
    };
    if outcome == Outcome::Stable && !settled {
        // Still oscillating about the target, or stuck short of it.
        let short = (angle - target).abs() > 1f64.to_radians()
            && max_dev_late < 2.0 * (angle - target).abs();
        outcome = if short {
            Outcome::TooDamped
        } else {
            Outcome::Unsettled
        };
    }
    let errors = vec![
        ("angle", ((angle - target) / target).abs()),
        ("settle_time", settle_time),
    ];
    meter.finish(
        format!("crease-{target_deg:.0}deg"),
        *config,
        outcome,
        errors,
        &["angle"],
        &mesh,
        &pins,
    )
}
