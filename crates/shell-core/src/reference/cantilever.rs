//! A strip clamped at one end and bent by its own weight or by a tip load, against the
//! inextensible [`elastica`](super::elastica::elastica()) with the plate's stiffness,
//! `EI = D·b`.
//!
//! The strip: kami, length L (free, from the clamp's edge to the tip), width about L/4 (in
//! whole edges), meshed with its rows across it ([`super::strip_rows_across`], edge length
//! `config.edge_length`), so that the clamp's edge and the tip are straight columns of
//! edges. The clamp is the row before L: its faces are pinned rigid
//! ([`crate::ShellModel::clamp_pinned_faces`], which holds the slope at the clamp's edge for
//! either bending model). Self-weight: L is chosen so that `w = qL³/(D b)` holds for the
//! given w with `q = ρ t g b`. Tip load: L is the length of the self-weight strip at w = 1,
//! gravity is off, and `P = k D b / L²` is spread evenly over the tip vertices, staying
//! vertical.
//!
//! Kami's Poisson ratio is 0.3, so a strip this narrow is not quite the wide plate that
//! `D·b` assumes: where it bends gently it relieves its curvature across near its free
//! sides and is softer (the beam's `E t³ b / 12 = (1 − ν²) D b` is its narrow limit). The
//! hinge model, whose bending Poisson ratio comes from the mesh, has no such response on
//! these meshes.
//!
//! Quasi-static runs ramp the load linearly over the first second of pseudo-time in steps
//! of dt and then settle; dynamic runs drop the sheet under the full load and settle
//! (within [`MAX_TIME`] s).

use super::elastica::elastica;
use super::{pin_where, rel, strip_rows_across, Config, Meter, Outcome, Run};
use crate::{step, Workspace};
use crate::{Integrator, Material, Schedule, ShellModel, State, Vec3};

/// Simulated time a dynamic run may take to come to rest (s).
pub const MAX_TIME: f64 = 6.0;

/// The load on the cantilever.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Load {
    /// Self-weight with `w = qL³/EI`.
    Weight(f64),
    /// A vertical tip load with `k = PL²/EI`.
    Tip(f64),
}

impl Load {
    /// The problem's name: `cantilever-weight-w5`, `cantilever-tip-k4`.
    pub fn name(&self) -> String {
        match self {
            Load::Weight(w) => format!("cantilever-weight-w{w}"),
            Load::Tip(k) => format!("cantilever-tip-k{k}"),
        }
    }
}

const G: f64 = 9.81;

/// The free length L of the strip for a load (m).
pub fn length(load: Load) -> f64 {
    let mat = Material::preset("kami").expect("kami");
    let w = match load {
        Load::Weight(w) => w,
        Load::Tip(_) => 1.0,
    };
    (w * mat.bending_stiffness() / (mat.mass_per_area() * G)).cbrt()
}

/// Tip deflection and shortening over L: the elastica with the plate stiffness D.
pub fn reference(load: Load) -> (f64, f64) {
    match load {
        Load::Weight(w) => elastica(w, 0.0),
        Load::Tip(k) => elastica(0.0, k),
    }
}

/// Runs the cantilever at `config`. Errors: `deflection` (the headline) and `shortening`
/// against the elastica with D.
pub fn run(load: Load, config: &Config) -> Run {
    let meter = Meter::start();
    let mat = Material::preset("kami").expect("kami");
    let l = length(load);
    let (mesh, h) = strip_rows_across(l, l / 4.0, config.edge_length, 1);
    let b = mesh.uv_bounds().1[1];
    let gravity = Vec3::new(0.0, 0.0, -G);
    let tip: Vec<usize> = mesh
        .vertices()
        .filter(|&v| (mesh.uv(v)[0] - (l + h)).abs() < 1e-9 * l)
        .map(|v| v.idx())
        .collect();
    let tip_force = |scale: f64| -> Vec<(usize, Vec3)> {
        match load {
            Load::Weight(_) => Vec::new(),
            Load::Tip(k) => {
                let p = k * mat.bending_stiffness() * b / (l * l);
                let f = Vec3::new(0.0, 0.0, -scale * p / tip.len() as f64);
                tip.iter().map(|&v| (v, f)).collect()
            }
        }
    };
    let weight = matches!(load, Load::Weight(_));
    let mut model = ShellModel::new(&mesh, &mat, &config.model_options()).expect("model");
    let mut state = State::flat(&mesh);
    let pins = pin_where(&mesh, |p| p[0] <= h + 1e-9 * l);
    model.clamp_pinned_faces(&pins);
    let params = config.params();
    let mut ws = Workspace::new();
    let sched = Schedule::new();
    let mut meter = meter;
    let apply = |model: &mut ShellModel, scale: f64| {
        model
            .set_gravity(weight.then_some(gravity * scale))
            .expect("gravity");
        model.set_point_forces(tip_force(scale)).expect("forces");
    };
    let quasi = config.integrator == Integrator::QuasiStatic;
    let mut outcome = Outcome::Stable;
    if quasi {
        // Ramp the load over one second of pseudo-time.
        while state.t < 1.0 - 1e-9 && outcome == Outcome::Stable {
            let dt = config.dt.min(1.0 - state.t);
            apply(&mut model, ((state.t + dt) / 1.0).min(1.0));
            match step(&params, &mut model, &mut state, &pins, &sched, dt, &mut ws) {
                Ok(d) => meter.add(&d),
                Err(e) => outcome = Outcome::Diverged(e.to_string()),
            }
        }
    } else {
        apply(&mut model, 1.0);
    }
    if outcome == Outcome::Stable {
        let max_time = if quasi { 5.0 } else { MAX_TIME };
        let dt = if quasi { 1.0 } else { config.dt };
        outcome = meter.settle(
            &params, &mut model, &mut state, &pins, &sched, dt, max_time, &mut ws,
        );
    }
    let z = tip.iter().map(|&v| state.x[v].z).sum::<f64>() / tip.len() as f64;
    let x = tip.iter().map(|&v| state.x[v].x).sum::<f64>() / tip.len() as f64;
    let (d, s) = (-z / l, (l - (x - h)) / l);
    let (d_ref, s_ref) = reference(load);
    let errors = vec![("deflection", rel(d, d_ref)), ("shortening", rel(s, s_ref))];
    meter.finish(
        load.name(),
        *config,
        outcome,
        errors,
        &["deflection"],
        &mesh,
        &pins,
    )
}
