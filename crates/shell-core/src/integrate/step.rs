//! The step driver: advances a state by dt in one or more sub-steps, rejecting any sub-step
//! that diverges (NaN, Newton failure, energy blow-up), halving and retrying, growing the
//! sub-step back after easy steps, and giving up with a clear error below a minimum.

use std::borrow::Cow;

use super::explicit::explicit_substep;
use super::newton::{
    minimize, Buffers, LinearSystem, NewtonFailure, NewtonReport, NewtonSettings, NoLimit,
    Objective, Problem, StepLimiter,
};
use super::params::{Integrator, SolverParams};
use crate::assembly::{Assembler, Pattern};
use crate::constraints::Pins;
use crate::contact::{ContactSet, Intersection};
use crate::diagnostics::StepDiagnostics;
use crate::linsolve::{LinearSolver, SolveError};
use crate::schedule::Schedule;
use crate::{CoreError, Eval, GradientSink, Hessian, ShellModel, State, Vec3};

/// Why a step could not be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The simulation diverged and halving the sub-step did not help (or adaptivity is off).
    #[error("simulation diverged at t = {t:.6} s with sub-step {substep:.3e} s: {reason}")]
    Diverged {
        /// Time of the last good state.
        t: f64,
        /// The last sub-step tried.
        substep: f64,
        /// What went wrong in that sub-step.
        reason: SubstepFailure,
    },
    /// Bad parameters or inputs.
    #[error("{0}")]
    Invalid(String),
    /// The model cannot be evaluated at the state (building the pattern, or the step's
    /// final diagnostics).
    #[error(transparent)]
    Model(#[from] CoreError),
    /// The linear solver could not be set up for the pattern.
    #[error(transparent)]
    Linear(#[from] SolveError),
    /// The state at the start of the step already passes through itself (contact on).
    #[error("the state at t = {t:.6} s intersects itself: {intersection}")]
    Intersects {
        /// Its time.
        t: f64,
        /// The first offending pair.
        intersection: Intersection,
    },
}

/// Why one sub-step was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubstepFailure {
    /// The implicit solve failed.
    #[error(transparent)]
    Newton(#[from] NewtonFailure),
    /// The model rejected the state or the schedule's rest angles.
    #[error(transparent)]
    Model(#[from] CoreError),
    /// Positions or velocities became NaN or infinite.
    #[error("the state became NaN or infinite")]
    NotFinite,
    /// The energy after the sub-step is not finite.
    #[error("energy is {energy} after the sub-step")]
    EnergyNotFinite {
        /// The energy (J).
        energy: f64,
    },
    /// Pins moved to their new targets would take the sheet through itself.
    #[error("moving the pins to their targets would pass the sheet through itself")]
    PinsCross,
    /// Elastic + kinetic energy grew by more than the blow-up factor allows.
    #[error("energy grew from {before:.3e} J to {after:.3e} J in one sub-step (blow-up)")]
    BlowUp {
        /// Before the sub-step (J).
        before: f64,
        /// After it (J).
        after: f64,
    },
    /// Elastic + kinetic energy exceeds the blow-up factor times all the energy the run has
    /// supplied to the sheet.
    #[error(
        "energy {after:.3e} J exceeds the blow-up factor times the {supplied:.3e} J supplied \
         to the sheet since the run began (the integration gains energy)"
    )]
    EnergyRunaway {
        /// Energy supplied since the first sub-step (J).
        supplied: f64,
        /// After the sub-step (J).
        after: f64,
    },
}

/// Everything the driver keeps between steps: the sparsity pattern and symbolic
/// factorisation (rebuilt only when the elements or pins change), numeric buffers, and the
/// adaptive sub-step.
#[derive(Default)]
pub struct Workspace {
    pattern: Option<Pattern>,
    pinned: Vec<bool>,
    solver: Option<LinearSolver>,
    buffers: Option<Buffers>,
    masses: Vec<f64>,
    substep: Option<f64>,
    contact: Option<ContactSet>,
    /// The contact set was made anew for a cut mesh in this step's preparation: the vertex
    /// count before the cut (new vertices are numbered from it).
    contact_cut_from: Option<usize>,
    /// Vertex pairs the pattern has room for beyond the model's elements (contact).
    couplings: Vec<(usize, usize)>,
    /// Energy supplied to the sheet since the first sub-step.
    budget: Option<EnergyBudget>,
    /// The last quasi-static sub-step's motion (the secant predictor's).
    last_motion: Option<Motion>,
    /// Patterns built so far (each new topology or pin set builds one).
    pub patterns_built: usize,
}

impl Workspace {
    /// An empty workspace.
    pub fn new() -> Workspace {
        Workspace::default()
    }

    /// Drops the pattern (call after surgery; the driver also notices by itself).
    pub fn invalidate(&mut self) {
        self.pattern = None;
        self.solver = None;
        self.buffers = None;
    }

    fn prepare(
        &mut self,
        params: &SolverParams,
        model: &ShellModel,
        pins: &Pins,
        x: &[Vec3],
    ) -> Result<(), StepError> {
        let n = model.n_vertices();
        let pinned: Vec<bool> = (0..n).map(|v| pins.is_pinned(v)).collect();
        let same_model = match &self.pattern {
            Some(p) => p.dof.len() == n && p.matches(model),
            None => false,
        };
        if !same_model {
            self.couplings.clear();
        }
        self.contact_cut_from = None;
        match (&params.contact, &self.contact) {
            (None, _) => self.contact = None,
            (Some(c), Some(set)) if set.matches(model) && set.params() == c => {}
            (Some(c), old) => {
                // A set for a mesh with fewer vertices, with the same parameters: the mesh
                // was cut.
                let cut_from = old
                    .as_ref()
                    .filter(|o| o.params() == c && o.n_vertices() < n)
                    .map(ContactSet::n_vertices);
                self.contact = Some(ContactSet::new(model, c).map_err(StepError::Invalid)?);
                self.contact_cut_from = cut_from;
            }
        }
        if !(same_model && pinned == self.pinned) {
            self.build_pattern(model, pins, x)?;
        }
        self.masses = model.lumped_masses();
        Ok(())
    }

    /// Makes room in the pattern for every coupling of `needed` it lacks (rebuilding it and
    /// the symbolic factorisation, keeping the couplings it had unless they outnumber the
    /// needed ones twice).
    fn ensure_couplings(
        &mut self,
        model: &ShellModel,
        pins: &Pins,
        x: &[Vec3],
        needed: &[(usize, usize)],
    ) -> Result<(), StepError> {
        let pat = self.pattern.as_ref().expect("prepared");
        if needed.iter().all(|&(a, b)| pat.couples(a, b)) {
            return Ok(());
        }
        if self.couplings.len() > 2 * needed.len() {
            self.couplings.clear();
        }
        self.couplings.extend_from_slice(needed);
        self.couplings.sort_unstable();
        self.couplings.dedup();
        self.build_pattern(model, pins, x)
    }

    fn build_pattern(
        &mut self,
        model: &ShellModel,
        pins: &Pins,
        x: &[Vec3],
    ) -> Result<(), StepError> {
        let n = model.n_vertices();
        {
            let (dof, nd) = pins.dof_map(n);
            let pat = Pattern::with_couplings(model, x, dof, nd, &self.couplings)?;
            let mut solver = LinearSolver::new(&pat)?;
            // Counters run on across patterns, so a step's diagnostics (differences of them)
            // stay right when contact grows the pattern within the step.
            if let Some(old) = &self.solver {
                let symbolic = solver.stats.symbolic_factorizations;
                solver.stats = old.stats;
                solver.stats.symbolic_factorizations += symbolic;
            }
            self.buffers = Some(Buffers::new(&pat, n));
            self.pattern = Some(pat);
            self.solver = Some(solver);
            self.pinned = (0..n).map(|v| pins.is_pinned(v)).collect();
            self.patterns_built += 1;
        }
        Ok(())
    }
}

/// One accepted sub-step's motion: free vertices went from `from` to `to` in `h`.
struct Motion {
    from: Vec<Vec3>,
    to: Vec<Vec3>,
    h: f64,
}

impl Motion {
    /// The secant prediction of a quasi-static sub-step of length `h` from `x` (pinned
    /// vertices `pins` at their targets): the last sub-step's motion again, scaled to `h`,
    /// when the free vertices are where that sub-step left them (else `None`: surgery, a
    /// state set from outside, or a rejected sub-step in between).
    fn predict(&self, x: &[Vec3], pins: &Pins, h: f64) -> Option<Vec<Vec3>> {
        let free = |v: &usize| !pins.is_pinned(*v);
        if self.to.len() != x.len() || (0..x.len()).filter(free).any(|v| self.to[v] != x[v]) {
            return None;
        }
        let r = h / self.h;
        Some(
            (0..x.len())
                .map(|v| {
                    if pins.is_pinned(v) {
                        x[v]
                    } else {
                        x[v] + r * (self.to[v] - self.from[v])
                    }
                })
                .collect(),
        )
    }
}

/// The energy supplied to the sheet over the whole run, the bound a slow blow-up crosses:
/// a run that gains a little energy in every sub-step passes the per-sub-step test
/// ([`SolverParams::blowup_factor`]) while its energy grows without limit (an unstable
/// integrator, Newmark without damping, can do that).
#[derive(Copy, Clone, Debug)]
struct EnergyBudget {
    /// Elastic + kinetic energy the sheet started with, plus all that rest-angle changes,
    /// pin moves, surgery, states set from outside (each an increase of the energy between
    /// the end of one sub-step and the start of the next) and loads have supplied since (J).
    supplied: f64,
    /// Elastic + kinetic energy at the end of the last accepted sub-step (J).
    last: f64,
}

impl EnergyBudget {
    /// The budget with what a sub-step starting at energy `start` (after its rest angles and
    /// pins) was given, its loads releasing `released`.
    fn supply(budget: Option<EnergyBudget>, start: f64, released: f64) -> f64 {
        match budget {
            Some(b) => b.supplied + (start - b.last).max(0.0) + released,
            None => start + released,
        }
    }
}

/// Advances `state` by `dt`: applies the rest-angle `schedule`, holds `pins`, integrates with
/// `params`. Returns the step's diagnostics.
///
/// On error the state is the last good one (never NaN) and the rest angles match its time.
///
/// # Errors
/// [`StepError::Diverged`] when a sub-step fails at the minimum sub-step (or at all, with
/// adaptivity off); [`StepError::Invalid`] for bad parameters, a non-positive dt, or a state
/// whose size does not match the model.
pub fn step(
    params: &SolverParams,
    model: &mut ShellModel,
    state: &mut State,
    pins: &Pins,
    schedule: &Schedule,
    dt: f64,
    ws: &mut Workspace,
) -> Result<StepDiagnostics, StepError> {
    step_with(params, model, state, pins, schedule, dt, ws, &mut NoLimit)
}

/// [`step`] with a [`StepLimiter`] that caps every Newton step of the implicit integrators
/// (the hook for continuous collision detection).
///
/// # Errors
/// As [`step`].
#[allow(clippy::too_many_arguments)]
pub fn step_with(
    params: &SolverParams,
    model: &mut ShellModel,
    state: &mut State,
    pins: &Pins,
    schedule: &Schedule,
    dt: f64,
    ws: &mut Workspace,
    limiter: &mut dyn StepLimiter,
) -> Result<StepDiagnostics, StepError> {
    params.validate().map_err(StepError::Invalid)?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(StepError::Invalid(format!(
            "time step {dt} must be positive and finite"
        )));
    }
    if state.len() != model.n_vertices()
        || pins.len() > model.n_vertices()
            && pins.count() > 0
            && (model.n_vertices()..pins.len()).any(|v| pins.is_pinned(v))
    {
        return Err(StepError::Invalid(format!(
            "state has {} vertices, pins {}, the model {}",
            state.len(),
            pins.len(),
            model.n_vertices()
        )));
    }
    if !state.is_finite() {
        return Err(StepError::Invalid(
            "the state holds NaN or infinite values".into(),
        ));
    }
    ws.prepare(params, model, pins, &state.x)?;
    if let Some(c) = ws.contact.as_mut() {
        c.rebuild_trees();
        // A state the last step ended in was kept free of crossings by the collision
        // checks; any other (the first, one set from outside, one after surgery) is checked.
        if !c.is_verified(&state.x) {
            if let Some(first_new) = ws.contact_cut_from.take() {
                c.exempt_close_pairs(&state.x, first_new);
            }
            c.update(&state.x, &state.x);
            if let Some(intersection) = c.intersection(&state.x) {
                return Err(StepError::Intersects {
                    t: state.t,
                    intersection,
                });
            }
        }
    }
    let t_end = state.t + dt;
    let min_h = dt * params.min_substep_fraction;
    let mut h = ws.substep.unwrap_or(dt).min(dt);
    let mut diag = StepDiagnostics {
        dt,
        min_substep: f64::INFINITY,
        contact_min_gap: f64::INFINITY,
        ..StepDiagnostics::default()
    };
    // Pins moved since the last step travel to their targets over the step, in proportion
    // to the time each sub-step reaches: a halved sub-step moves them half as far.
    let (t_start, pins_from) = (state.t, pins.moves(&state.x).then(|| state.x.clone()));
    let times0 = ws.contact.as_ref().map(|c| c.times).unwrap_or_default();
    let stats0 = ws.solver.as_ref().map(|s| s.stats).unwrap_or_default();
    let floor = 1e-6 * model.material().bending_stiffness();
    while state.t < t_end - 1e-12 * dt {
        h = h.min(t_end - state.t);
        if let Some(limit) = params.max_angle_step {
            while h / 2.0 >= min_h && schedule.max_change(state.t, state.t + h) > limit {
                h /= 2.0;
            }
        }
        let saved = state.clone();
        let sub_pins = match &pins_from {
            Some(from) if state.t + h < t_end - 1e-12 * dt => {
                Cow::Owned(pins.toward(from, (state.t + h - t_start) / dt))
            }
            _ => Cow::Borrowed(pins),
        };
        let outcome = substep(
            params, model, state, &sub_pins, schedule, h, ws, floor, limiter,
        );
        match outcome {
            Ok(rep) => {
                model.update_angle_branches(&state.x);
                diag.substeps += 1;
                diag.min_substep = diag.min_substep.min(h);
                diag.newton_iterations += rep.iterations;
                diag.line_search_steps += rep.backtracks;
                diag.assembly_seconds += rep.assembly_seconds;
                diag.line_search_seconds += rep.line_search_seconds;
                diag.contact_caps += rep.contact_caps;
                diag.contact_dropped += rep.contact_dropped;
                if params.adaptive && rep.iterations <= 4 {
                    h = (2.0 * h).min(dt);
                }
            }
            Err(reason) => {
                *state = saved;
                diag.rejected += 1;
                // The rest angles of the restored time were accepted before.
                schedule.apply(model, state.t)?;
                if !params.adaptive || h / 2.0 < min_h {
                    return Err(StepError::Diverged {
                        t: state.t,
                        substep: h,
                        reason,
                    });
                }
                h /= 2.0;
            }
        }
    }
    state.t = t_end;
    ws.substep = Some(h);
    let stats = ws.solver.as_ref().map(|s| s.stats).unwrap_or_default();
    diag.factorizations = stats.factorizations - stats0.factorizations;
    diag.cg_iterations = stats.cg_iterations - stats0.cg_iterations;
    diag.regularized = stats.regularized - stats0.regularized;
    diag.factor_seconds = stats.factor_seconds - stats0.factor_seconds;
    diag.solve_seconds = stats.solve_seconds - stats0.solve_seconds;
    diag.t = state.t;
    let mut g = GradientSink::new(state.len());
    diag.energy = model.eval(&state.x, Eval::Gradient, &mut g)?;
    // The physical residual: net force per mass on free vertices.
    diag.residual = (0..state.len())
        .filter(|&v| !pins.is_pinned(v))
        .map(|v| {
            Vec3::new(g.grad[3 * v], g.grad[3 * v + 1], g.grad[3 * v + 2]).norm() / ws.masses[v]
        })
        .fold(0.0, f64::max);
    diag.kinetic = state.kinetic_energy(&ws.masses);
    if let Some(c) = ws.contact.as_mut() {
        c.set_verified(&state.x);
        let ce = c.eval(&state.x, None, |_, _, _| {});
        diag.contact_pairs = ce.active;
        diag.contact_min_gap = ce.min_gap;
        diag.contact_energy = ce.energy;
        let t = c.times;
        diag.broad_seconds = t.broad - times0.broad;
        diag.barrier_seconds = t.barrier - times0.barrier;
        diag.ccd_seconds = t.ccd - times0.ccd;
    }
    Ok(diag)
}

/// Elastic + kinetic energy, and the potential of loads.
fn energies(model: &ShellModel, state: &State, masses: &[f64]) -> (f64, f64) {
    match model.energy(&state.x) {
        Ok(e) => (
            e.stretch + e.bend + e.crease + state.kinetic_energy(masses),
            e.gravity + e.external,
        ),
        Err(_) => (f64::NAN, f64::NAN),
    }
}

/// One sub-step of length `h`; returns what its solve did (one iteration for the explicit
/// integrators).
#[allow(clippy::too_many_arguments)]
fn substep(
    params: &SolverParams,
    model: &mut ShellModel,
    state: &mut State,
    pins: &Pins,
    schedule: &Schedule,
    h: f64,
    ws: &mut Workspace,
    floor: f64,
    limiter: &mut dyn StepLimiter,
) -> Result<NewtonReport, SubstepFailure> {
    let t1 = state.t + h;
    // Rest angles of the step's end: what the implicit methods solve for. Their work on the
    // sheet shows up as elastic energy at the old positions.
    schedule.apply(model, t1)?;
    // Pins jump to this sub-step's targets now (a prescribed displacement, not motion to
    // integrate); pinned vertices carry no velocity. With
    // contact, the jump must not pass the sheet through itself.
    let before_pins = ws.contact.is_some().then(|| state.x.clone());
    for v in 0..state.len() {
        if let Some(t) = pins.target(v) {
            state.x[v] = t;
            state.v[v] = Vec3::zeros();
            state.a[v] = Vec3::zeros();
        }
    }
    if let (Some(x0), Some(c)) = (before_pins, ws.contact.as_mut()) {
        if x0 != state.x {
            let dx: Vec<Vec3> = state.x.iter().zip(&x0).map(|(a, b)| a - b).collect();
            c.update(&x0, &state.x);
            if c.max_step(&x0, &dx) < 1.0 {
                state.x = x0;
                return Err(SubstepFailure::PinsCross);
            }
        }
    }
    let masses = ws.masses.clone();
    let (e0, v0) = energies(model, state, &masses);
    let out = match params.integrator {
        Integrator::ExplicitEuler | Integrator::SymplecticEuler => {
            explicit_substep(
                model,
                &masses,
                pins,
                state,
                h,
                params.damping.mass,
                params.integrator == Integrator::SymplecticEuler,
            )?;
            NewtonReport {
                iterations: 1,
                ..NewtonReport::default()
            }
        }
        _ => implicit_substep(params, model, state, pins, h, ws, limiter)?,
    };
    state.t = t1;
    if !state.is_finite() {
        return Err(SubstepFailure::NotFinite);
    }
    let (e1, v1) = energies(model, state, &masses);
    if !e1.is_finite() {
        return Err(SubstepFailure::EnergyNotFinite { energy: e1 });
    }
    // Loads can release energy (falling under gravity); allow that plus the blow-up factor,
    // within the sub-step and over the run.
    let released = (v0 - v1).max(0.0);
    let supplied = EnergyBudget::supply(ws.budget, e0, released);
    if e1 > params.blowup_factor * (e0 + released) + floor {
        return Err(SubstepFailure::BlowUp {
            before: e0,
            after: e1,
        });
    }
    if e1 > params.blowup_factor * supplied + floor {
        return Err(SubstepFailure::EnergyRunaway {
            supplied,
            after: e1,
        });
    }
    ws.budget = Some(EnergyBudget { supplied, last: e1 });
    Ok(out)
}

/// The integrator's quadratic terms for a sub-step of length `h` from `state`.
fn objective(
    params: &SolverParams,
    model: &ShellModel,
    state: &State,
    pat: &Pattern,
    h: f64,
) -> Result<Objective, CoreError> {
    let n = state.len();
    let d = params.damping;
    let mut obj = match params.integrator {
        Integrator::BackwardEuler => Objective {
            inertia: 1.0 / (h * h),
            x_hat: x_hat(params, state, h),
            mass_damping: d.mass / h,
            stiffness_damping: d.stiffness / h,
            x_bar: state.x.clone(),
            k0: None,
        },
        Integrator::Newmark { beta, gamma } => {
            let xh = x_hat(params, state, h);
            let xb: Vec<Vec3> = (0..n)
                .map(|v| {
                    let vstar = state.v[v] + h * (1.0 - gamma) * state.a[v];
                    xh[v] - (beta * h / gamma) * vstar
                })
                .collect();
            let c = gamma / (beta * h);
            Objective {
                inertia: 1.0 / (beta * h * h),
                x_hat: xh,
                mass_damping: d.mass * c,
                stiffness_damping: d.stiffness * c,
                x_bar: xb,
                k0: None,
            }
        }
        Integrator::QuasiStatic => Objective {
            inertia: 0.0,
            x_hat: x_hat(params, state, h),
            mass_damping: 0.0,
            stiffness_damping: 0.0,
            x_bar: state.x.clone(),
            k0: None,
        },
        _ => unreachable!("explicit handled by the caller"),
    };
    // K₀: the Hessian at the step's start, for stiffness damping.
    if obj.stiffness_damping > 0.0 {
        let mut vals = vec![0.0; pat.nnz()];
        let mut g = vec![0.0; pat.n];
        let mut asm = Assembler::new(pat, &mut vals, &mut g);
        model.eval(&state.x, Eval::Hessian(Hessian::Exact), &mut asm)?;
        obj.k0 = Some(vals);
    }
    Ok(obj)
}

fn implicit_substep(
    params: &SolverParams,
    model: &ShellModel,
    state: &mut State,
    pins: &Pins,
    h: f64,
    ws: &mut Workspace,
    limiter: &mut dyn StepLimiter,
) -> Result<NewtonReport, SubstepFailure> {
    let n = state.len();
    let x_old = state.x.clone();
    // Start from the inertial prediction (static: the last sub-step's motion again, or the
    // current shape); pins at their targets.
    let quasi_static = params.integrator == Integrator::QuasiStatic;
    let secant = quasi_static
        .then(|| ws.last_motion.as_ref()?.predict(&state.x, pins, h))
        .flatten();
    let predicted_start = !quasi_static || secant.is_some();
    let mut x = secant.unwrap_or_else(|| x_hat(params, state, h));
    for (v, xv) in x.iter_mut().enumerate() {
        if let Some(t) = pins.target(v) {
            *xv = t;
        }
    }
    if ws.contact.is_some() {
        x = contact_start(ws, model, pins, &x_old, x, h)?;
    }
    let length = mean_rest_edge(model);
    let tolerance = params.step_tolerance * length;
    let mut rep = NewtonReport::default();
    // Contact pairs that appear far from where the sub-step started may need room the
    // pattern lacks: grow it (a few times per sub-step) and go on from the last accepted
    // point; past that, such entries are dropped from the Hessian.
    let mut growths = 0;
    let obj = loop {
        let pat = ws.pattern.as_ref().expect("prepared");
        let obj = objective(params, model, state, pat, h)?;
        let problem = Problem {
            model,
            objective: &obj,
            masses: &ws.masses,
            pattern: pat,
        };
        let settings = NewtonSettings {
            linear: params.linear,
            max_iterations: params
                .max_newton_iterations
                .saturating_sub(rep.iterations)
                .max(1),
            tolerance,
            length,
            convergence: params.convergence,
            hessian: params.hessian,
            predicted_start,
            contact_room: growths < MAX_PATTERN_GROWTHS,
        };
        let mut system = LinearSystem {
            solver: ws.solver.as_mut().expect("prepared"),
            buffers: ws.buffers.as_mut().expect("prepared"),
        };
        let result = minimize(
            &problem,
            &settings,
            &mut x,
            &mut system,
            limiter,
            ws.contact.as_mut(),
        );
        match result {
            Ok(r) => {
                rep = merge(rep, r);
                break obj;
            }
            Err(NewtonFailure::ContactRoom { iteration, .. }) => {
                rep.iterations += iteration;
                growths += 1;
                let c = ws.contact.as_ref().expect("contact on");
                let couplings = c.couplings(&x, &x, 2.0 * c.barrier().reach());
                ws.ensure_couplings(model, pins, &x, &couplings)
                    .map_err(substep_failure)?;
            }
            Err(e) => return Err(e.into()),
        }
    };
    // Velocities and accelerations from the new positions.
    for v in 0..n {
        let (vn, an) = match params.integrator {
            Integrator::BackwardEuler => {
                let vn = (x[v] - x_old[v]) / h;
                (vn, (vn - state.v[v]) / h)
            }
            Integrator::Newmark { beta, gamma } => {
                let an = (x[v] - obj.x_hat[v]) / (beta * h * h);
                (
                    state.v[v] + h * ((1.0 - gamma) * state.a[v] + gamma * an),
                    an,
                )
            }
            _ => (Vec3::zeros(), Vec3::zeros()),
        };
        if pins.is_pinned(v) {
            state.v[v] = Vec3::zeros();
            state.a[v] = Vec3::zeros();
        } else {
            state.v[v] = vn;
            state.a[v] = an;
        }
    }
    if quasi_static {
        ws.last_motion = Some(Motion {
            from: x_old,
            to: x.clone(),
            h,
        });
    }
    state.x = x;
    Ok(rep)
}

/// Times a sub-step may grow the pattern for new contact couplings before it drops them.
const MAX_PATTERN_GROWTHS: usize = 4;

/// A failure to rebuild the pattern, as a sub-step failure.
fn substep_failure(e: StepError) -> SubstepFailure {
    match e {
        StepError::Model(m) => SubstepFailure::Model(m),
        StepError::Linear(source) => SubstepFailure::Newton(NewtonFailure::Linear {
            source,
            vertex: None,
            material: None,
        }),
        other => SubstepFailure::Model(CoreError::InvalidOption(other.to_string())),
    }
}

/// Two Newton reports of one sub-step as one: work added up, the state of the last.
fn merge(a: NewtonReport, b: NewtonReport) -> NewtonReport {
    NewtonReport {
        iterations: a.iterations + b.iterations,
        backtracks: a.backtracks + b.backtracks,
        assembly_seconds: a.assembly_seconds + b.assembly_seconds,
        line_search_seconds: a.line_search_seconds + b.line_search_seconds,
        contact_caps: a.contact_caps + b.contact_caps,
        contact_dropped: a.contact_dropped + b.contact_dropped,
        ..b
    }
}

/// The inertial prediction x̂ of the integrator (the current shape for quasi-static).
fn x_hat(params: &SolverParams, state: &State, h: f64) -> Vec<Vec3> {
    let n = state.len();
    match params.integrator {
        Integrator::Newmark { beta, .. } => (0..n)
            .map(|v| state.x[v] + h * state.v[v] + h * h * (0.5 - beta) * state.a[v])
            .collect(),
        Integrator::QuasiStatic => state.x.clone(),
        _ => (0..n).map(|v| state.x[v] + h * state.v[v]).collect(),
    }
}

/// Newton's start under contact: the prediction `x_pred`, or as far towards it from the
/// current (collision-free) positions `x0` as keeps every pair apart. The candidates found
/// here cover a motion twice as long, and the pattern gets room for their couplings.
/// Friction is lagged at `x0` for the sub-step of length `h`.
fn contact_start(
    ws: &mut Workspace,
    model: &ShellModel,
    pins: &Pins,
    x0: &[Vec3],
    x_pred: Vec<Vec3>,
    h: f64,
) -> Result<Vec<Vec3>, SubstepFailure> {
    let c = ws.contact.as_mut().expect("contact on");
    let dx: Vec<Vec3> = x_pred.iter().zip(x0).map(|(a, b)| a - b).collect();
    let far: Vec<Vec3> = x0.iter().zip(&dx).map(|(a, d)| a + 2.0 * d).collect();
    c.update(x0, &far);
    c.lag_friction(x0, h);
    let alpha = c.max_step(x0, &dx);
    let couplings = c.couplings(x0, &x_pred, 2.0 * c.barrier().reach());
    ws.ensure_couplings(model, pins, x0, &couplings)
        .map_err(substep_failure)?;
    if alpha >= 1.0 {
        return Ok(x_pred);
    }
    Ok(x0.iter().zip(&dx).map(|(a, d)| a + alpha * d).collect())
}

/// Mean rest edge length of the model's faces (the length scale of tolerances).
pub(crate) fn mean_rest_edge(model: &ShellModel) -> f64 {
    let rp = model.rest_positions();
    let (mut s, mut k) = (0.0, 0usize);
    for f in model.faces() {
        for i in 0..3 {
            s += (rp[f[i]] - rp[f[(i + 1) % 3]]).norm();
            k += 1;
        }
    }
    if k == 0 {
        1.0
    } else {
        s / k as f64
    }
}

/// [`settle`]'s speed limit, in sheet diagonals per second.
pub const SETTLE_SPEED: f64 = 1e-3;
/// [`settle`]'s limit on the net force per mass of a free vertex (m/s²).
pub const SETTLE_RESIDUAL: f64 = 1e-3;

/// [`settle`]'s equilibrium test after a step with diagnostics `last`: the schedule has
/// finished, every vertex is slower than [`SETTLE_SPEED`] sheet diagonals per second (any
/// speed for quasi-static), and the largest net force per mass on a free vertex is below
/// [`SETTLE_RESIDUAL`].
pub fn is_settled(
    params: &SolverParams,
    model: &ShellModel,
    state: &State,
    schedule: &Schedule,
    last: &StepDiagnostics,
) -> bool {
    let rp = model.rest_positions();
    let (lo, hi) = rp.iter().fold(
        (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let size = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let vmax = state.v.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let done = state.t >= schedule.end_time();
    let still = params.integrator == Integrator::QuasiStatic || vmax < SETTLE_SPEED * size;
    done && still && last.residual < SETTLE_RESIDUAL
}

/// What [`settle`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SettleReport {
    /// True when the equilibrium test passed (else the duration ran out).
    pub settled: bool,
    /// Simulated time spent (s).
    pub time: f64,
    /// Steps taken.
    pub steps: usize,
    /// Diagnostics of the last step.
    pub last: StepDiagnostics,
}

/// Steps until equilibrium or until `max_time` has passed. Equilibrium: the schedule has
/// finished, every vertex is slower than [`SETTLE_SPEED`] sheet diagonals per second, and the
/// largest net force per mass on a free vertex is below [`SETTLE_RESIDUAL`] (m/s²; gravity is
/// 9.81). The `on_step` callback sees every step (recording).
///
/// # Errors
/// As [`step`].
#[allow(clippy::too_many_arguments)]
pub fn settle(
    params: &SolverParams,
    model: &mut ShellModel,
    state: &mut State,
    pins: &Pins,
    schedule: &Schedule,
    dt: f64,
    max_time: f64,
    ws: &mut Workspace,
    mut on_step: impl FnMut(&State, &StepDiagnostics),
) -> Result<SettleReport, StepError> {
    let t0 = state.t;
    let mut steps = 0;
    let mut last = StepDiagnostics::default();
    while state.t - t0 < max_time - 1e-12 * dt {
        let h = dt.min(max_time - (state.t - t0));
        last = step(params, model, state, pins, schedule, h, ws)?;
        steps += 1;
        on_step(state, &last);
        if is_settled(params, model, state, schedule, &last) {
            return Ok(SettleReport {
                settled: true,
                time: state.t - t0,
                steps,
                last,
            });
        }
    }
    Ok(SettleReport {
        settled: false,
        time: state.t - t0,
        steps,
        last,
    })
}
