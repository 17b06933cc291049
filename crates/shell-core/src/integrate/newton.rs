//! The Newton loop shared by every implicit integrator: minimise an incremental potential
//!
//! `Φ(x) = W(x) + ½ c_m Σ m_i |x_i − x̂_i|² + ½ c_d Σ m_i |x_i − x̄_i|² + ½ c_k (x − x̄)ᵀ K₀ (x − x̄)`
//!
//! over the free vertices (W the model's energy, x̂ the inertial prediction, x̄ the damping
//! anchor, K₀ the Hessian at the step's start), by Newton steps with Armijo backtracking. A
//! [`StepLimiter`] can cap each step (continuous collision detection plugs in there).

use super::params::{Convergence, HessianChoice};
use crate::assembly::{sym_matvec, Assembler, Pattern};
use crate::contact::{ContactEval, ContactSet};
use crate::linsolve::{LinearOptions, LinearSolver, SolveError};
use crate::{CoreError, EnergyBreakdown, Eval, Hessian, NullSink, ShellModel, Vec3};

/// The quadratic terms that turn the model's energy into an integrator's potential.
#[derive(Clone, Debug)]
pub struct Objective {
    /// Inertia weight c_m (1/s²): 1/h² for backward Euler, 1/(βh²) for Newmark, 0 static.
    pub inertia: f64,
    /// Inertial prediction x̂.
    pub x_hat: Vec<Vec3>,
    /// Mass-damping weight c_d.
    pub mass_damping: f64,
    /// Stiffness-damping weight c_k.
    pub stiffness_damping: f64,
    /// Damping anchor x̄.
    pub x_bar: Vec<Vec3>,
    /// K₀ values in the pattern (needed when `stiffness_damping > 0`).
    pub k0: Option<Vec<f64>>,
}

/// Caps the Newton step: `max_step(x, dx)` returns the largest fraction of `dx` that is safe
/// (1 = all). The default limiter allows everything.
pub trait StepLimiter {
    /// Largest safe fraction of the step `dx` from `x`.
    fn max_step(&mut self, x: &[Vec3], dx: &[Vec3]) -> f64;
}

/// What caps a Newton step: the caller's limiter and the contact's collision detection.
struct Guards<'a> {
    limiter: &'a mut dyn StepLimiter,
    contact: Option<&'a mut ContactSet>,
}

/// Allows every step.
pub struct NoLimit;

impl StepLimiter for NoLimit {
    fn max_step(&mut self, _: &[Vec3], _: &[Vec3]) -> f64 {
        1.0
    }
}

/// What one minimisation did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NewtonReport {
    /// Newton iterations.
    pub iterations: usize,
    /// Line-search backtracks.
    pub backtracks: usize,
    /// Model energy at the end.
    pub energy: EnergyBreakdown,
    /// Largest |∇Φ_i| / m_i over free vertices at the last assembly (m/s²).
    pub residual: f64,
    /// Seconds assembling gradients and Hessians (the start of each iteration).
    pub assembly_seconds: f64,
    /// Seconds evaluating the potential at line-search trial points.
    pub line_search_seconds: f64,
    /// Contact at the last assembly (zeros without contact).
    pub contact: ContactEval,
    /// Line searches whose first trial continuous collision detection shortened.
    pub contact_caps: usize,
    /// Contact Hessian entries the sparsity pattern had no room for (dropped).
    pub contact_dropped: usize,
}

/// Buffers of the Newton loop, sized for one pattern.
pub(crate) struct Buffers {
    pub values: Vec<f64>,
    pub grad: Vec<f64>,
    pub dx: Vec<f64>,
    pub rhs: Vec<f64>,
    pub tmp: Vec<f64>,
    pub trial: Vec<Vec3>,
    pub step3: Vec<Vec3>,
}

impl Buffers {
    pub(crate) fn new(pat: &Pattern, nv: usize) -> Buffers {
        Buffers {
            values: vec![0.0; pat.nnz()],
            grad: vec![0.0; pat.n],
            dx: vec![0.0; pat.n],
            rhs: vec![0.0; pat.n],
            tmp: vec![0.0; pat.n],
            trial: vec![Vec3::zeros(); nv],
            step3: vec![Vec3::zeros(); nv],
        }
    }
}

/// Quadratic part of Φ and its gradient/Hessian over free dofs (added into the buffers).
#[allow(clippy::too_many_arguments)] // split borrows of the Newton buffers
fn quadratic(
    obj: &Objective,
    pat: &Pattern,
    masses: &[f64],
    x: &[Vec3],
    grad: Option<&mut [f64]>,
    values: Option<&mut [f64]>,
    tmp: &mut [f64],
    tmp2: &mut [f64],
) -> f64 {
    let mut phi = 0.0;
    let mut grad = grad;
    for (v, &d) in pat.dof.iter().enumerate() {
        if d == usize::MAX {
            continue;
        }
        let m = masses[v];
        let a = x[v] - obj.x_hat[v];
        let b = x[v] - obj.x_bar[v];
        phi += 0.5 * m * (obj.inertia * a.norm_squared() + obj.mass_damping * b.norm_squared());
        if let Some(g) = grad.as_deref_mut() {
            for c in 0..3 {
                g[d + c] += m * (obj.inertia * a[c] + obj.mass_damping * b[c]);
            }
        }
    }
    if let Some(vals) = values {
        for (v, &d) in pat.dof.iter().enumerate() {
            if d != usize::MAX {
                let w = masses[v] * (obj.inertia + obj.mass_damping);
                for c in 0..3 {
                    vals[pat.diag[d + c]] += w;
                }
            }
        }
        if let (Some(k0), true) = (&obj.k0, obj.stiffness_damping > 0.0) {
            for (val, k) in vals.iter_mut().zip(k0) {
                *val += obj.stiffness_damping * k;
            }
        }
    }
    if let (Some(k0), true) = (&obj.k0, obj.stiffness_damping > 0.0) {
        // ½ c_k bᵀ K₀ b with b = x − x̄ over free dofs.
        for (v, &d) in pat.dof.iter().enumerate() {
            if d != usize::MAX {
                for c in 0..3 {
                    tmp[d + c] = x[v][c] - obj.x_bar[v][c];
                }
            }
        }
        sym_matvec(pat, k0, tmp, tmp2);
        let mut q = 0.0;
        for i in 0..pat.n {
            q += tmp[i] * tmp2[i];
        }
        phi += 0.5 * obj.stiffness_damping * q;
        if let Some(g) = grad {
            for i in 0..pat.n {
                g[i] += obj.stiffness_damping * tmp2[i];
            }
        }
    }
    phi
}

/// Why a minimisation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NewtonFailure {
    /// Did not converge within the iteration budget.
    #[error("Newton did not converge in {iterations} iterations (last step {last_step:.3e} m)")]
    NoConvergence {
        /// The budget.
        iterations: usize,
        /// The largest vertex move of the last iteration (m).
        last_step: f64,
    },
    /// The line search found no decrease.
    #[error("line search found no decrease at Newton iteration {iteration}")]
    LineSearch {
        /// The iteration (1-based).
        iteration: usize,
    },
    /// Contact pairs became active whose couplings the sparsity pattern has no room for
    /// (the step driver grows the pattern and goes on from the last accepted point).
    #[error("the Hessian's pattern has no room for {dropped} contact entries at Newton iteration {iteration}")]
    ContactRoom {
        /// The iteration (1-based).
        iteration: usize,
        /// Entries without room.
        dropped: usize,
    },
    /// The model could not be evaluated (NaN, degenerate element) at an accepted point.
    #[error(transparent)]
    Model(#[from] CoreError),
    /// The potential is NaN or infinite where the model evaluated.
    #[error("the potential is {value} at the start of Newton iteration {iteration}")]
    NonFinitePotential {
        /// The iteration (1-based).
        iteration: usize,
        /// Its value.
        value: f64,
    },
    /// The linear solve failed.
    #[error("{source}{}", vertex_context(.vertex, .material))]
    Linear {
        /// The solver's error.
        source: SolveError,
        /// The vertex of the failing dof, when the solver named one.
        vertex: Option<usize>,
        /// That vertex's material (flat-sheet) coordinates (m).
        material: Option<[f64; 2]>,
    },
}

fn vertex_context(vertex: &Option<usize>, material: &Option<[f64; 2]>) -> String {
    match (vertex, material) {
        (Some(v), Some([u, w])) => format!(", at vertex {v} (u, v) = ({u:.5}, {w:.5}) m"),
        (Some(v), None) => format!(", at vertex {v}"),
        _ => String::new(),
    }
}

impl NewtonFailure {
    /// A solver error with the vertex of its dof (found through the pattern's dof map) and
    /// that vertex's material coordinates.
    fn linear(source: SolveError, pat: &Pattern, model: &ShellModel) -> NewtonFailure {
        let vertex = match source {
            SolveError::NotPositiveDefinite { dof, .. } => pat
                .dof
                .iter()
                .position(|&d| d != usize::MAX && d <= dof && dof < d + 3),
            SolveError::Symbolic { .. } => None,
        };
        let material = vertex.map(|v| {
            let p = model.rest_positions()[v];
            [p.x, p.y]
        });
        NewtonFailure::Linear {
            source,
            vertex,
            material,
        }
    }
}

/// The minimisation problem of one sub-step: the model's energy plus the integrator's
/// quadratic terms, over the free dofs of `pattern`.
pub(crate) struct Problem<'a> {
    pub model: &'a ShellModel,
    pub objective: &'a Objective,
    pub masses: &'a [f64],
    pub pattern: &'a Pattern,
}

/// The Newton loop's settings.
#[derive(Copy, Clone, Debug)]
pub(crate) struct NewtonSettings {
    pub linear: LinearOptions,
    pub max_iterations: usize,
    /// Newton's tolerance (m), as [`Convergence`] judges it.
    pub tolerance: f64,
    /// The mean rest edge length (m), the length scale of the step-size rules.
    pub length: f64,
    /// When Newton stops.
    pub convergence: Convergence,
    pub hessian: HessianChoice,
    /// The start is a prediction, a straight-line extrapolation (inertial, `x + h v (+ …)`,
    /// or quasi-static, the last sub-step's motion again) that stretches every rotating flap
    /// at second order. That stretch is gone after the first iteration, but its tension's
    /// geometric stiffness would make the first step resist the very rotation it has to
    /// make, so the first iteration drops the membrane's stress term
    /// ([`Hessian::NoMembraneStress`]).
    pub predicted_start: bool,
    /// Stop with [`NewtonFailure::ContactRoom`] when a contact Hessian does not fit the
    /// pattern (else its entries without room are dropped and counted).
    pub contact_room: bool,
}

/// The linear solver and buffers the loop works in.
pub(crate) struct LinearSystem<'a> {
    pub solver: &'a mut LinearSolver,
    pub buffers: &'a mut Buffers,
}

/// Minimises Φ over the free vertices of `x` (pinned ones are held as they are).
pub(crate) fn minimize(
    p: &Problem,
    set: &NewtonSettings,
    x: &mut [Vec3],
    sys: &mut LinearSystem,
    limiter: &mut dyn StepLimiter,
    contact: Option<&mut ContactSet>,
) -> Result<NewtonReport, NewtonFailure> {
    let mut guards = Guards { limiter, contact };
    let mut rep = NewtonReport::default();
    let damping_rows = if p.objective.stiffness_damping > 0.0 {
        p.pattern.n
    } else {
        0
    };
    let mut tmp2 = vec![0.0; damping_rows];
    let tol = set.tolerance;
    let mut kinds = HessianKinds::new(set);
    // The largest vertex move of the last iteration's full step, when it was taken whole.
    let mut last_full_step = None;
    for it in 0..set.max_iterations {
        rep.iterations = it + 1;
        let mut eval = IterationEval {
            p,
            set,
            x: &*x,
            iteration: it + 1,
            tmp2: &mut tmp2,
        };
        let mut phi = eval.assemble(kinds.kind(it), sys.buffers, &mut guards, &mut rep)?;
        let direction = match newton_direction(p, &set.linear, sys) {
            // Not even a shifted factorisation: the projected Hessian is positive
            // semidefinite by construction.
            Err(NewtonFailure::Linear {
                source: SolveError::NotPositiveDefinite { .. },
                ..
            }) if kinds.can_project() => {
                kinds.projecting = true;
                phi = eval.assemble(Hessian::Projected, sys.buffers, &mut guards, &mut rep)?;
                newton_direction(p, &set.linear, sys)?
            }
            other => other?,
        };
        kinds.solved(direction.shifted);
        let buf = &mut *sys.buffers;
        let step_max = max_abs(&buf.dx);
        // Converged: the last, tiny step is taken whole unless it would close a contact gap
        // (then it goes through the line search, which caps it).
        if step_max <= tol && full_step_is_free(p.pattern, x, buf, guards.contact.as_deref_mut()) {
            apply(p.pattern, x, &buf.dx, 1.0);
            return Ok(rep);
        }
        let slope = direction.slope;
        if slope >= 0.0 || slope.is_nan() {
            return Err(NewtonFailure::LineSearch { iteration: it + 1 });
        }
        let search = LineSearch {
            phi,
            slope,
            step_max,
            tol,
        };
        let Some(alpha) = search.run(p, x, buf, &mut tmp2, &mut guards, &mut rep) else {
            if step_max <= 100.0 * tol {
                // Converged to rounding: the direction is below what Φ can resolve.
                return Ok(rep);
            }
            return Err(NewtonFailure::LineSearch { iteration: it + 1 });
        };
        x.copy_from_slice(&buf.trial);
        if step_max <= tol {
            return Ok(rep);
        }
        // Only a full Newton step tells how far the minimum is; a short step after
        // backtracking only means the model is strongly nonlinear here.
        if alpha == 1.0 && converged(set.convergence, step_max, last_full_step, tol) {
            return Ok(rep);
        }
        last_full_step = (alpha == 1.0).then_some(step_max);
        kinds.stepped(alpha == 1.0 && step_max <= EXACT_AGAIN * set.length);
    }
    Err(NewtonFailure::NoConvergence {
        iterations: set.max_iterations,
        last_step: max_abs(&sys.buffers.dx),
    })
}

/// [`HessianChoice::Adaptive`] goes back from projected to exact Hessians once a full step
/// moves no vertex by more than this fraction of the mean rest edge length.
const EXACT_AGAIN: f64 = 1e-3;

/// Which element Hessians each iteration takes ([`HessianChoice`]).
struct HessianKinds {
    adaptive: bool,
    /// The start is an inertial prediction ([`NewtonSettings::predicted_start`]).
    predicted_start: bool,
    /// Projected Hessians now.
    projecting: bool,
}

impl HessianKinds {
    fn new(set: &NewtonSettings) -> HessianKinds {
        HessianKinds {
            adaptive: set.hessian == HessianChoice::Adaptive,
            predicted_start: set.predicted_start,
            projecting: set.hessian == HessianChoice::Fixed(Hessian::Projected),
        }
    }

    /// The kind iteration `it` (0-based) assembles.
    fn kind(&self, it: usize) -> Hessian {
        if self.projecting {
            Hessian::Projected
        } else if it == 0 && self.predicted_start && self.adaptive {
            // The membrane's stress at an inertial prediction comes from the straight-line
            // extrapolation, not from the physics.
            Hessian::NoMembraneStress
        } else {
            Hessian::Exact
        }
    }

    /// Whether an iteration whose matrix cannot be factored may take projected Hessians.
    fn can_project(&self) -> bool {
        self.adaptive && !self.projecting
    }

    /// After the solve: an indefinite exact Hessian (the factorisation needed a `shifted`
    /// diagonal) means projected ones until the steps are short again.
    fn solved(&mut self, shifted: bool) {
        if self.adaptive && shifted {
            self.projecting = true;
        }
    }

    /// After the step: close to a stable minimum (a `short` full step) the exact Hessian is
    /// positive definite again, and converges quadratically where the projected one
    /// converges linearly.
    fn stepped(&mut self, short: bool) {
        if self.adaptive && short {
            self.projecting = false;
        }
    }
}

/// Whether Newton may stop after taking a full step of largest vertex move `step`, the full
/// step before it having been `last` ([`Convergence`] says how each rule judges).
fn converged(rule: Convergence, step: f64, last: Option<f64>, tol: f64) -> bool {
    match rule {
        Convergence::StepSize => step <= 10.0 * tol,
        Convergence::Contraction => last.is_some_and(|last| {
            let theta = step / last;
            theta < 1.0 && step * theta / (1.0 - theta) <= tol
        }),
    }
}

/// What one Newton iteration assembles: the model's and the integrator's terms, and the
/// contact's when it is on.
struct IterationEval<'a, 'p> {
    p: &'a Problem<'p>,
    set: &'a NewtonSettings,
    x: &'a [Vec3],
    /// 1-based, for the errors.
    iteration: usize,
    tmp2: &'a mut [f64],
}

impl IterationEval<'_, '_> {
    /// Assembles Φ, its gradient and its Hessian of kind `hessian` at `x` into `buf`,
    /// and records the residual; returns Φ.
    fn assemble(
        &mut self,
        hessian: Hessian,
        buf: &mut Buffers,
        guards: &mut Guards,
        rep: &mut NewtonReport,
    ) -> Result<f64, NewtonFailure> {
        let mut phi = assemble(self.p, self.x, hessian, buf, self.tmp2, rep)?;
        if let Some(c) = guards.contact.as_deref_mut() {
            let before = rep.contact_dropped;
            phi += assemble_contact(self.p.pattern, c, self.x, hessian, buf, rep);
            if self.set.contact_room && rep.contact_dropped > before {
                return Err(NewtonFailure::ContactRoom {
                    iteration: self.iteration,
                    dropped: rep.contact_dropped - before,
                });
            }
        }
        if !phi.is_finite() {
            return Err(NewtonFailure::NonFinitePotential {
                iteration: self.iteration,
                value: phi,
            });
        }
        rep.residual = residual(self.p.pattern, self.p.masses, &buf.grad);
        Ok(phi)
    }
}

/// Assembles Φ's gradient and Hessian at `x` into the buffers; returns Φ.
fn assemble(
    p: &Problem,
    x: &[Vec3],
    hessian: Hessian,
    buf: &mut Buffers,
    tmp2: &mut [f64],
    rep: &mut NewtonReport,
) -> Result<f64, NewtonFailure> {
    let t0 = std::time::Instant::now();
    let energy = {
        let mut asm = Assembler::new(p.pattern, &mut buf.values, &mut buf.grad);
        p.model.eval(x, Eval::Hessian(hessian), &mut asm)?
    };
    rep.assembly_seconds += t0.elapsed().as_secs_f64();
    rep.energy = energy;
    Ok(energy.total()
        + quadratic(
            p.objective,
            p.pattern,
            p.masses,
            x,
            Some(&mut buf.grad),
            Some(&mut buf.values),
            &mut buf.tmp,
            tmp2,
        ))
}

/// Adds the contact barrier's and friction's gradient and Hessian at `x` into the buffers;
/// returns their energy. Contact Hessians are always the projected (positive-semidefinite) kind under
/// [`Hessian::Projected`], exact otherwise.
fn assemble_contact(
    pat: &Pattern,
    contact: &mut ContactSet,
    x: &[Vec3],
    hessian: Hessian,
    buf: &mut Buffers,
    rep: &mut NewtonReport,
) -> f64 {
    let t0 = std::time::Instant::now();
    let mut dropped = 0;
    let (values, grad) = (&mut buf.values, &mut buf.grad);
    let ce = contact.eval(x, Some(hessian), |verts, g, h| {
        dropped += pat.add_element(values, grad, &verts, g.as_slice(), h.as_slice());
    });
    rep.assembly_seconds += t0.elapsed().as_secs_f64();
    rep.contact = ce;
    rep.contact_dropped += dropped;
    ce.energy + ce.friction
}

/// The Newton direction of one iteration.
struct Direction {
    /// Φ's directional derivative along it (negative for a descent direction).
    slope: f64,
    /// The factorisation needed a diagonal shift (the Hessian was indefinite).
    shifted: bool,
}

/// Solves `H dx = −g` into `buffers.dx`. An old factor on an indefinite matrix can give an
/// uphill direction: then the matrix is refactored and solved again.
fn newton_direction(
    p: &Problem,
    lin: &LinearOptions,
    sys: &mut LinearSystem,
) -> Result<Direction, NewtonFailure> {
    let buf = &mut *sys.buffers;
    for (r, g) in buf.rhs.iter_mut().zip(&buf.grad) {
        *r = -g;
    }
    let fail = |e| NewtonFailure::linear(e, p.pattern, p.model);
    let shifted_before = sys.solver.stats.regularized;
    sys.solver
        .solve(p.pattern, &buf.values, &buf.rhs, &mut buf.dx, lin)
        .map_err(fail)?;
    let shifted = sys.solver.stats.regularized > shifted_before;
    let mut slope: f64 = buf.grad.iter().zip(&buf.dx).map(|(g, d)| g * d).sum();
    if slope >= 0.0 || slope.is_nan() {
        sys.solver.invalidate();
        let no_reuse = LinearOptions {
            reuse_factorization: false,
            ..*lin
        };
        sys.solver
            .solve(p.pattern, &buf.values, &buf.rhs, &mut buf.dx, &no_reuse)
            .map_err(fail)?;
        slope = buf.grad.iter().zip(&buf.dx).map(|(g, d)| g * d).sum();
    }
    Ok(Direction { slope, shifted })
}

/// Armijo backtracking along `buffers.dx` from Φ(x) = `phi`.
struct LineSearch {
    phi: f64,
    slope: f64,
    /// The largest vertex move of the full step (m).
    step_max: f64,
    /// Newton's tolerance (m).
    tol: f64,
}

impl LineSearch {
    /// The accepted step fraction, with the trial point left in `buf.trial`; `None` when 40
    /// halvings found no decrease.
    fn run(
        &self,
        p: &Problem,
        x: &[Vec3],
        buf: &mut Buffers,
        tmp2: &mut [f64],
        guards: &mut Guards,
        rep: &mut NewtonReport,
    ) -> Option<f64> {
        per_vertex(p.pattern, &buf.dx, &mut buf.step3);
        let mut alpha = guards.limiter.max_step(x, &buf.step3).clamp(0.0, 1.0);
        if let Some(c) = guards.contact.as_deref_mut() {
            let cap = contact_cap(p.pattern, x, buf, c);
            if cap < alpha {
                alpha = cap;
                rep.contact_caps += 1;
            }
            if alpha == 0.0 {
                return None;
            }
        }
        for _ in 0..40 {
            buf.trial.copy_from_slice(x);
            apply(p.pattern, &mut buf.trial, &buf.dx, alpha);
            let t1 = std::time::Instant::now();
            // The same kernels as Φ(x) (not the energy-only ones), so that both sides of the
            // comparison round alike.
            let e_trial = p
                .model
                .eval(&buf.trial, Eval::Gradient, &mut NullSink)
                .map(|e| e.total())
                .unwrap_or(f64::INFINITY)
                + guards.contact.as_deref_mut().map_or(0.0, |c| {
                    let ce = c.eval(&buf.trial, None, |_, _, _| {});
                    ce.energy + ce.friction
                });
            rep.line_search_seconds += t1.elapsed().as_secs_f64();
            let phi_trial = e_trial
                + quadratic(
                    p.objective,
                    p.pattern,
                    p.masses,
                    &buf.trial,
                    None,
                    None,
                    &mut buf.tmp,
                    tmp2,
                );
            if self.accepts(alpha, phi_trial) {
                return Some(alpha);
            }
            alpha *= 0.5;
            rep.backtracks += 1;
        }
        None
    }

    /// Armijo's sufficient decrease, or, for a step already below what Φ can resolve near
    /// the minimum, no increase beyond rounding.
    fn accepts(&self, alpha: f64, phi_trial: f64) -> bool {
        phi_trial.is_finite()
            && (phi_trial <= self.phi + 1e-4 * alpha * self.slope
                || alpha * self.step_max <= 10.0 * self.tol
                    && phi_trial <= self.phi + 1e-12 * self.phi.abs().max(f64::MIN_POSITIVE))
    }
}

/// The free-dof vector `dx` as one 3-vector per vertex (zero for pinned ones).
fn per_vertex(pat: &Pattern, dx: &[f64], out: &mut [Vec3]) {
    for (v, &d) in pat.dof.iter().enumerate() {
        out[v] = if d == usize::MAX {
            Vec3::zeros()
        } else {
            Vec3::new(dx[d], dx[d + 1], dx[d + 2])
        };
    }
}

/// True when the full step `buf.dx` from `x` keeps every contact pair apart (always without
/// contact).
fn full_step_is_free(
    pat: &Pattern,
    x: &[Vec3],
    buf: &mut Buffers,
    contact: Option<&mut ContactSet>,
) -> bool {
    let Some(c) = contact else {
        return true;
    };
    per_vertex(pat, &buf.dx, &mut buf.step3);
    contact_cap(pat, x, buf, c) >= 1.0
}

/// The largest fraction of the step `buf.step3` (per vertex) from `x` that keeps every pair
/// apart. The candidates found for the whole step serve its collision check, its trial
/// points and the next iteration's assembly (which lies on this segment).
fn contact_cap(pat: &Pattern, x: &[Vec3], buf: &mut Buffers, c: &mut ContactSet) -> f64 {
    buf.trial.copy_from_slice(x);
    apply(pat, &mut buf.trial, &buf.dx, 1.0);
    c.update(x, &buf.trial);
    c.max_step(x, &buf.step3)
}

fn apply(pat: &Pattern, x: &mut [Vec3], dx: &[f64], alpha: f64) {
    for (v, &d) in pat.dof.iter().enumerate() {
        if d != usize::MAX {
            x[v] += alpha * Vec3::new(dx[d], dx[d + 1], dx[d + 2]);
        }
    }
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Largest |g_i| / m_i over free vertices.
pub(crate) fn residual(pat: &Pattern, masses: &[f64], grad: &[f64]) -> f64 {
    let mut r: f64 = 0.0;
    for (v, &d) in pat.dof.iter().enumerate() {
        if d != usize::MAX {
            let g = Vec3::new(grad[d], grad[d + 1], grad[d + 2]).norm();
            r = r.max(g / masses[v]);
        }
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Material, ModelOptions, Pins};
    use fold_mesh::{Mesh, Resolution};

    #[test]
    fn a_failed_factorisation_names_the_vertex_and_its_material_point() {
        let mesh = Mesh::rectangle(0.1, 0.05, Resolution::EdgeLength(0.02)).unwrap();
        let model = ShellModel::new(
            &mesh,
            &Material::preset("kami").unwrap(),
            &ModelOptions::default(),
        )
        .unwrap();
        let x = model.rest_positions().to_vec();
        let mut pins = Pins::new(model.n_vertices());
        pins.pin(0, x[0]);
        pins.pin(1, x[1]);
        let (dof, n) = pins.dof_map(model.n_vertices());
        let pat = Pattern::new(&model, &x, dof, n).unwrap();
        // Dof 7 is the second component of the third free vertex: vertex 4, as 0 and 1 are
        // pinned.
        let source = SolveError::NotPositiveDefinite { dof: 7, shift: 1e3 };
        let failure = NewtonFailure::linear(source, &pat, &model);
        let NewtonFailure::Linear {
            vertex, material, ..
        } = &failure
        else {
            panic!("expected a linear failure, got {failure:?}");
        };
        assert_eq!(*vertex, Some(4));
        let p = x[4];
        assert_eq!(*material, Some([p.x, p.y]));
        let message = failure.to_string();
        assert!(
            message.contains("not positive definite at free dof 7")
                && message.contains(&format!("vertex 4 (u, v) = ({:.5}, {:.5}) m", p.x, p.y)),
            "{message}"
        );
    }
}
