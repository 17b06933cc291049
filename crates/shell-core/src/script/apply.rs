//! Building a simulation from a script and running its steps: a loop over
//! [`crate::Simulation`] calls, shared by the CLI and the Python package.

use std::ops::ControlFlow;

use fold_mesh::{FoldId, Mesh, Resolution};

use super::parse::{fold_creases, material, resolve};
use super::types::{FoldStep, MeshSpec, PinSpec, Script, Step};
use crate::energy::AngleParam;
use crate::{
    CreaseLine, Integrator, ModelOptions, SimError, Simulation, SolverParams, StepDiagnostics, Vec3,
};

/// What [`apply`] reports as it goes.
#[derive(Debug)]
pub enum ScriptEvent<'a> {
    /// A step of the script begins (0-based index).
    Begin(usize),
    /// The creases of a fold were cut (the topology changed).
    Surgery,
    /// One time step was taken.
    Stepped(&'a StepDiagnostics),
}

/// The flat sheet, model and solver a script describes (the script must have passed
/// [`super::parse_script`]).
///
/// # Errors
/// [`SimError`] when the mesh or model cannot be built.
pub fn build(script: &Script) -> Result<Simulation, SimError> {
    let p = &script.paper;
    let res = match &p.mesh {
        MeshSpec::Default => Resolution::EdgeLength(super::types::default_edge_length(
            p.width, p.height, p.gravity,
        )),
        MeshSpec::Named(_) => Resolution::Minimal,
        MeshSpec::EdgeLength { edge_length } => Resolution::EdgeLength(*edge_length),
    };
    let mesh =
        Mesh::rectangle(p.width, p.height, res).map_err(|e| SimError::Invalid(e.to_string()))?;
    simulation_of(mesh, script)
}

/// A simulation of `mesh` with the material, gravity and solver of `script`.
pub(crate) fn simulation_of(mesh: Mesh, script: &Script) -> Result<Simulation, SimError> {
    let p = &script.paper;
    let mat = material(&p.material).map_err(SimError::Invalid)?;
    let opts = ModelOptions {
        gravity: p.gravity.then(|| Vec3::new(0.0, 0.0, -9.81)),
        bending: p.bending_model().map_err(SimError::Invalid)?,
        ..ModelOptions::default()
    };
    let integrator = Integrator::from_name(&script.solver.integrator).map_err(SimError::Invalid)?;
    let mut params = SolverParams::new(integrator);
    params.contact = script
        .contact
        .params(&integrator)
        .map_err(|m| SimError::Invalid(format!("contact: {m}")))?;
    params.damping.mass = script.solver.mass_damping;
    params.damping.stiffness = script.solver.stiffness_damping;
    params.max_angle_step = script.solver.max_angle_step.map(f64::to_radians);
    Simulation::new(mesh, mat, opts, params)
}

/// Runs every step of `script` on `sim` at the script's dt, calling `on_event` with the
/// simulation after each event; `on_event` returning [`ControlFlow::Break`] stops the run
/// (Ctrl-C) with [`SimError::Interrupted`]. A fold steps through its duration; a settle
/// steps until equilibrium or its duration.
///
/// # Errors
/// `(step index, error)` for the first step that fails or is interrupted; the simulation
/// keeps the last good state (so output written so far stays valid).
pub fn apply(
    script: &Script,
    sim: &mut Simulation,
    mut on_event: impl FnMut(&Simulation, ScriptEvent) -> ControlFlow<()>,
) -> Result<(), (usize, SimError)> {
    for k in 0..script.steps.len() {
        let fail = |e: SimError| (k, e);
        let mut event = |sim: &Simulation, e: ScriptEvent| match on_event(sim, e) {
            ControlFlow::Continue(()) => Ok(()),
            ControlFlow::Break(()) => Err(SimError::Interrupted),
        };
        event(sim, ScriptEvent::Begin(k)).map_err(fail)?;
        let mut run = begin_step(script, k, sim).map_err(fail)?;
        if run.surgery {
            event(sim, ScriptEvent::Surgery).map_err(fail)?;
        }
        while let Some(d) = run.advance(sim).map_err(fail)? {
            event(sim, ScriptEvent::Stepped(&d)).map_err(fail)?;
        }
    }
    Ok(())
}

/// Begins step `k` of `script` on `sim`: does what takes no time (cutting a fold's creases,
/// scheduling ramps, pins, new vertices) and returns the time steps that follow, for the
/// caller to take with [`StepRun::advance`]. [`apply`] is this for every step in turn; the
/// interactive window drives the same calls with pauses between time steps, so what it
/// shows is what `shellfold run` computes.
///
/// # Errors
/// [`SimError`] for a step that cannot begin (a crease that cannot be cut, a point off the
/// sheet, an index out of range).
pub fn begin_step(script: &Script, k: usize, sim: &mut Simulation) -> Result<StepRun, SimError> {
    let (w, h) = (script.paper.width, script.paper.height);
    let dt = script.solver.dt;
    let st = script
        .steps
        .get(k)
        .ok_or_else(|| SimError::Invalid(format!("the script has no step {k}")))?;
    Ok(match st {
        Step::Fold(f) => {
            cut_fold(sim, f, w, h)?;
            StepRun {
                surgery: true,
                ..StepRun::for_duration(dt, f.duration, false)
            }
        }
        Step::FoldAll(f) => {
            sim.fold_pattern(f.percent / 100.0, f.duration, f.ramp, param_of(f.tan))?;
            StepRun::for_duration(dt, f.duration, false)
        }
        Step::FoldThrough(f) => {
            let fold = crate::LayerFold {
                from: resolve(&f.from, w, h).map_err(SimError::Invalid)?,
                to: resolve(&f.to, w, h).map_err(SimError::Invalid)?,
                angle_deg: f.angle,
                layers: f.layers,
            };
            sim.fold_through(&fold, f.duration, f.ramp, param_of(f.tan))?;
            StepRun {
                surgery: true,
                ..StepRun::for_duration(dt, f.duration, false)
            }
        }
        Step::FoldCreases(f) => {
            let angles = f.crease_angles().map_err(SimError::Invalid)?;
            let folds: Vec<FoldId> = f.folds.iter().map(|&i| FoldId(i)).collect();
            sim.fold_creases(&folds, &angles, f.duration, f.ramp, param_of(f.tan))?;
            StepRun::for_duration(dt, f.duration, false)
        }
        Step::Pin(p) => {
            pin(sim, p, w, h, true)?;
            StepRun::none()
        }
        Step::Unpin(p) => {
            pin(sim, p, w, h, false)?;
            StepRun::none()
        }
        Step::AddVertex(a) => {
            for q in &a.at {
                sim.add_vertex(resolve(q, w, h).map_err(SimError::Invalid)?)?;
            }
            StepRun {
                surgery: true,
                ..StepRun::none()
            }
        }
        Step::Settle(s) => match s.steps {
            Some(n) => StepRun::steps(dt, n),
            None => StepRun::for_duration(dt, s.duration, s.until_rest),
        },
    })
}

/// The time steps of one script step, taken one at a time by [`StepRun::advance`].
#[derive(Clone, Debug)]
pub struct StepRun {
    /// The step changed the mesh's topology as it began.
    pub surgery: bool,
    dt: f64,
    /// Simulated time still to run (for a duration).
    left: f64,
    /// The tolerance below which `left` counts as nothing.
    eps: f64,
    /// Steps still to take (for a count of steps).
    count: Option<u64>,
    until_rest: bool,
    done: bool,
}

impl StepRun {
    /// No time steps.
    fn none() -> StepRun {
        StepRun {
            surgery: false,
            dt: 0.0,
            left: 0.0,
            eps: 0.0,
            count: None,
            until_rest: false,
            done: true,
        }
    }

    /// Steps for `duration` at `dt`, the last shorter so that exactly `duration` passes;
    /// with `until_rest`, stopping early at equilibrium.
    pub fn for_duration(dt: f64, duration: f64, until_rest: bool) -> StepRun {
        StepRun {
            dt,
            left: duration,
            eps: 1e-12 * dt.max(duration),
            until_rest,
            done: false,
            ..StepRun::none()
        }
    }

    /// Exactly `n` steps of `dt`.
    pub fn steps(dt: f64, n: u64) -> StepRun {
        StepRun {
            dt,
            count: Some(n),
            done: n == 0,
            ..StepRun::none()
        }
    }

    /// Whether every step has been taken (or equilibrium reached).
    pub fn is_done(&self) -> bool {
        self.done || self.count.is_none() && self.left <= self.eps
    }

    /// Whether the run stopped early at equilibrium.
    pub fn at_rest(&self) -> bool {
        self.done && self.until_rest
    }

    /// Takes the next time step and returns its diagnostics; `None` once done.
    ///
    /// # Errors
    /// The step's [`SimError`] (the simulation keeps its last good state).
    pub fn advance(&mut self, sim: &mut Simulation) -> Result<Option<StepDiagnostics>, SimError> {
        if self.is_done() {
            return Ok(None);
        }
        let h = match self.count {
            Some(_) => self.dt,
            None => self.dt.min(self.left),
        };
        let d = sim.step(h)?;
        match &mut self.count {
            Some(n) => {
                *n -= 1;
                self.done = *n == 0;
            }
            None => {
                self.left -= h;
                self.done = self.until_rest && sim.is_settled(&d);
            }
        }
        Ok(Some(d))
    }
}

fn param_of(tan: bool) -> AngleParam {
    if tan {
        AngleParam::Tan
    } else {
        AngleParam::Theta
    }
}

/// Cuts a fold step's creases and schedules their ramps (no time passes).
fn cut_fold(sim: &mut Simulation, f: &FoldStep, w: f64, h: f64) -> Result<usize, SimError> {
    let creases = fold_lines(f, w, h).map_err(SimError::Invalid)?;
    sim.fold(&creases, f.duration, f.ramp, param_of(f.tan))?;
    Ok(creases.len())
}

/// Cuts the creases of every fold step without simulating (`shellfold check` and
/// `crease`); pins and settles are skipped. Returns the number of crease lines.
///
/// # Errors
/// `(step index, error)` for the first fold that cannot be cut.
pub fn cut_all_folds(script: &Script, sim: &mut Simulation) -> Result<usize, (usize, SimError)> {
    let (w, h) = (script.paper.width, script.paper.height);
    let mut n = 0;
    for (k, st) in script.steps.iter().enumerate() {
        if let Step::Fold(f) = st {
            n += cut_fold(sim, f, w, h).map_err(|e| (k, e))?;
        }
    }
    Ok(n)
}

/// The crease lines of a fold step on a `w × h` sheet, named points resolved.
///
/// # Errors
/// A message for a malformed step (see [`super::parse_script`], which checks this first).
pub fn fold_lines(f: &FoldStep, w: f64, h: f64) -> Result<Vec<CreaseLine>, String> {
    fold_creases(f)?
        .into_iter()
        .map(|(a, b, angle)| {
            Ok(CreaseLine {
                from: resolve(&a, w, h)?,
                to: resolve(&b, w, h)?,
                angle_deg: angle,
            })
        })
        .collect()
}

/// Steps for `duration` at `dt` (the last step shorter, so that exactly `duration` passes),
/// stopping early at equilibrium when `until_rest`: the loop of a script's fold and settle
/// steps, public so that other drivers (Python) step exactly as scripts do. Returns whether
/// it stopped at equilibrium.
///
/// # Errors
/// The first failing step's [`SimError`], or `on_event`'s error (which stops the loop).
pub fn run_for(
    sim: &mut Simulation,
    dt: f64,
    duration: f64,
    until_rest: bool,
    on_event: &mut impl FnMut(&Simulation, ScriptEvent) -> Result<(), SimError>,
) -> Result<bool, SimError> {
    let mut run = StepRun::for_duration(dt, duration, until_rest);
    while let Some(d) = run.advance(sim)? {
        on_event(sim, ScriptEvent::Stepped(&d))?;
    }
    Ok(run.at_rest())
}

fn pin(sim: &mut Simulation, p: &PinSpec, w: f64, h: f64, on: bool) -> Result<(), SimError> {
    let scale = w.max(h);
    if let Some(at) = &p.at {
        let xy = at
            .iter()
            .map(|q| resolve(q, w, h))
            .collect::<Result<Vec<_>, _>>()
            .map_err(SimError::Invalid)?;
        pin_points(sim, &xy, scale, on)?;
    }
    if let Some(s) = &p.segment {
        let a = resolve(&s.from, w, h).map_err(SimError::Invalid)?;
        let b = resolve(&s.to, w, h).map_err(SimError::Invalid)?;
        pin_segment(sim, a, b, scale, on);
    }
    if let Some(r) = &p.region {
        pin_region(sim, r.min, r.max, scale, on);
    }
    Ok(())
}

/// Pins (`on`) or releases the material points `points` as a script's `pin`/`unpin` with
/// `at` does: each point becomes a vertex (or snaps to one), then every vertex within
/// 10⁻⁹ `scale` of it (`scale`: the sheet's larger side) is pinned where it is now, or
/// released. Returns how many vertices were selected.
///
/// # Errors
/// [`SimError::Surgery`] for a point off the sheet or not finite (earlier points of the
/// call stay done).
pub fn pin_points(
    sim: &mut Simulation,
    points: &[[f64; 2]],
    scale: f64,
    on: bool,
) -> Result<usize, SimError> {
    let tol = 1e-9 * scale;
    let mut k = 0;
    for &xy in points {
        let v = sim.add_vertex(xy)?;
        let uv = sim.mesh().uv(v);
        let sel = move |u: [f64; 2]| (u[0] - uv[0]).abs() <= tol && (u[1] - uv[1]).abs() <= tol;
        k += set_pinned(sim, sel, on);
    }
    Ok(k)
}

/// Pins (`on`, where they are now) or releases the vertices `sel` selects; how many it
/// selected.
fn set_pinned(sim: &mut Simulation, sel: impl Fn([f64; 2]) -> bool, on: bool) -> usize {
    if on {
        sim.pin_where(sel)
    } else {
        sim.unpin_where(sel)
    }
}

/// Pins (`on`) or releases every vertex within 10⁻⁶ `scale` of the segment `a`–`b` of the
/// flat sheet (a script's `segment`). Returns how many vertices were selected.
pub fn pin_segment(sim: &mut Simulation, a: [f64; 2], b: [f64; 2], scale: f64, on: bool) -> usize {
    // Within a small fraction of the local mesh size of the segment.
    let band = 1e-6 * scale;
    let sel = move |u: [f64; 2]| fold_mesh::point_segment(u, a, b).0 <= band;
    set_pinned(sim, sel, on)
}

/// Pins (`on`) or releases every vertex in the axis-aligned rectangle `lo`–`hi` of the flat
/// sheet, boundary included within 10⁻⁹ `scale` (a script's `region`). Returns how many
/// vertices were selected.
pub fn pin_region(sim: &mut Simulation, lo: [f64; 2], hi: [f64; 2], scale: f64, on: bool) -> usize {
    let tol = 1e-9 * scale;
    let sel = move |u: [f64; 2]| {
        u[0] >= lo[0] - tol && u[0] <= hi[0] + tol && u[1] >= lo[1] - tol && u[1] <= hi[1] + tol
    };
    set_pinned(sim, sel, on)
}
