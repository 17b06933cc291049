//! The Newton loop shared by every implicit integrator: minimise an incremental potential
//!
//! `Φ(x) = W(x) + ½ c_m Σ m_i |x_i − x̂_i|² + ½ c_d Σ m_i |x_i − x̄_i|² + ½ c_k (x − x̄)ᵀ K₀ (x − x̄)`
//!
//! over the free vertices (W the model's energy, x̂ the inertial prediction, x̄ the damping
//! anchor, K₀ the Hessian at the step's start), by Newton steps with Armijo backtracking. A
//! [`StepLimiter`] (the later contact issue's continuous collision check) can cap each step.

use super::params::HessianChoice;
use crate::assembly::{sym_matvec, Assembler, Pattern};
use crate::linsolve::{LinearOptions, LinearSolver};
use crate::{EnergyBreakdown, Hessian, NullSink, ShellModel, Vec3};

/// The quadratic terms that turn the model's energy into an integrator's potential.
#[derive(Clone, Debug)]
pub struct Objective<'a> {
    /// Inertia weight c_m (1/s²): 1/h² for backward Euler, 1/(βh²) for Newmark, 0 static.
    pub inertia: f64,
    /// Inertial prediction x̂.
    pub x_hat: &'a [Vec3],
    /// Mass-damping weight c_d.
    pub mass_damping: f64,
    /// Stiffness-damping weight c_k.
    pub stiffness_damping: f64,
    /// Damping anchor x̄.
    pub x_bar: &'a [Vec3],
    /// K₀ values in the pattern (needed when `stiffness_damping > 0`).
    pub k0: Option<&'a [f64]>,
}

/// Caps the Newton step: `max_step(x, dx)` returns the largest fraction of `dx` that is safe
/// (1 = all). The default limiter allows everything.
pub trait StepLimiter {
    /// Largest safe fraction of the step `dx` from `x`.
    fn max_step(&mut self, x: &[Vec3], dx: &[Vec3]) -> f64;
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
    /// Seconds in assembly.
    pub assembly_seconds: f64,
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
        if let (Some(k0), true) = (obj.k0, obj.stiffness_damping > 0.0) {
            for (val, k) in vals.iter_mut().zip(k0) {
                *val += obj.stiffness_damping * k;
            }
        }
    }
    if let (Some(k0), true) = (obj.k0, obj.stiffness_damping > 0.0) {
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
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum NewtonFailure {
    /// Did not converge within the iteration budget.
    NoConvergence { iterations: usize, last_step: f64 },
    /// The line search found no decrease.
    LineSearch { iteration: usize },
    /// The model could not be evaluated (NaN, degenerate element) at an accepted point.
    Model(String),
    /// The linear solve failed.
    Linear(String),
}

impl std::fmt::Display for NewtonFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NewtonFailure::NoConvergence {
                iterations,
                last_step,
            } => {
                write!(f, "Newton did not converge in {iterations} iterations (last step {last_step:.3e} m)")
            }
            NewtonFailure::LineSearch { iteration } => write!(
                f,
                "line search found no decrease at Newton iteration {iteration}"
            ),
            NewtonFailure::Model(m) => write!(f, "{m}"),
            NewtonFailure::Linear(m) => write!(f, "{m}"),
        }
    }
}

/// Minimises Φ over the free vertices of `x` (pinned ones are held as they are).
#[allow(clippy::too_many_arguments)]
pub(crate) fn minimize(
    model: &ShellModel,
    obj: &Objective,
    masses: &[f64],
    x: &mut [Vec3],
    pat: &Pattern,
    solver: &mut LinearSolver,
    buf: &mut Buffers,
    lin: &LinearOptions,
    max_iter: usize,
    tol_x: f64,
    hessian: HessianChoice,
    limiter: &mut dyn StepLimiter,
) -> Result<NewtonReport, NewtonFailure> {
    let mut rep = NewtonReport::default();
    let mut projected = hessian == HessianChoice::Projected;
    let mut tmp2 = vec![
        0.0;
        if obj.stiffness_damping > 0.0 {
            pat.n
        } else {
            0
        }
    ];
    for it in 0..max_iter {
        rep.iterations = it + 1;
        let t0 = std::time::Instant::now();
        let energy = {
            let mut asm = Assembler::new(pat, &mut buf.values, &mut buf.grad);
            let mode = if projected {
                Hessian::Projected
            } else {
                Hessian::Exact
            };
            model
                .eval_with(x, mode, &mut asm)
                .map_err(|e| NewtonFailure::Model(e.to_string()))?
        };
        rep.assembly_seconds += t0.elapsed().as_secs_f64();
        rep.energy = energy;
        let phi = energy.total()
            + quadratic(
                obj,
                pat,
                masses,
                x,
                Some(&mut buf.grad),
                Some(&mut buf.values),
                &mut buf.tmp,
                &mut tmp2,
            );
        if !phi.is_finite() {
            return Err(NewtonFailure::Model(format!(
                "potential is {phi} at the start of Newton iteration {}",
                it + 1
            )));
        }
        rep.residual = residual(pat, masses, &buf.grad);
        for (r, g) in buf.rhs.iter_mut().zip(&buf.grad) {
            *r = -g;
        }
        let shifted_before = solver.stats.regularized;
        solver
            .solve(pat, &buf.values, &buf.rhs, &mut buf.dx, lin)
            .map_err(|e| NewtonFailure::Linear(e.0))?;
        if hessian == HessianChoice::Adaptive && solver.stats.regularized > shifted_before {
            projected = true;
        }
        let mut slope: f64 = buf.grad.iter().zip(&buf.dx).map(|(g, d)| g * d).sum();
        if slope >= 0.0 || slope.is_nan() {
            // An old factor on an indefinite matrix can give an uphill direction: refactor.
            solver.invalidate();
            let no_reuse = LinearOptions {
                reuse_factorization: false,
                ..*lin
            };
            solver
                .solve(pat, &buf.values, &buf.rhs, &mut buf.dx, &no_reuse)
                .map_err(|e| NewtonFailure::Linear(e.0))?;
            slope = buf.grad.iter().zip(&buf.dx).map(|(g, d)| g * d).sum();
        }
        let step_max = max_abs(&buf.dx);
        if step_max <= tol_x {
            apply(pat, x, &buf.dx, 1.0);
            return Ok(rep);
        }
        if slope >= 0.0 || slope.is_nan() {
            return Err(NewtonFailure::LineSearch { iteration: it + 1 });
        }
        for (v, &d) in pat.dof.iter().enumerate() {
            buf.step3[v] = if d == usize::MAX {
                Vec3::zeros()
            } else {
                Vec3::new(buf.dx[d], buf.dx[d + 1], buf.dx[d + 2])
            };
        }
        let mut alpha = limiter.max_step(x, &buf.step3).clamp(0.0, 1.0);
        let mut accepted = false;
        for _ in 0..40 {
            buf.trial.copy_from_slice(x);
            apply(pat, &mut buf.trial, &buf.dx, alpha);
            let t1 = std::time::Instant::now();
            let e_trial = model
                .eval(&buf.trial, false, &mut NullSink)
                .map(|e| e.total())
                .unwrap_or(f64::INFINITY);
            rep.assembly_seconds += t1.elapsed().as_secs_f64();
            let phi_trial = e_trial
                + quadratic(
                    obj,
                    pat,
                    masses,
                    &buf.trial,
                    None,
                    None,
                    &mut buf.tmp,
                    &mut tmp2,
                );
            if phi_trial.is_finite() && phi_trial <= phi + 1e-4 * alpha * slope {
                accepted = true;
                break;
            }
            // Rounding: near the minimum Φ cannot resolve the decrease; a short step is fine.
            if phi_trial.is_finite()
                && alpha * step_max <= 10.0 * tol_x
                && phi_trial <= phi + 1e-12 * phi.abs().max(f64::MIN_POSITIVE)
            {
                accepted = true;
                break;
            }
            alpha *= 0.5;
            rep.backtracks += 1;
        }
        if !accepted {
            if step_max <= 100.0 * tol_x {
                // Converged to rounding: the direction is below what Φ can resolve.
                return Ok(rep);
            }
            return Err(NewtonFailure::LineSearch { iteration: it + 1 });
        }
        if hessian == HessianChoice::Adaptive && alpha < 1.0 {
            projected = true;
        }
        x.copy_from_slice(&buf.trial);
        // Only a small full Newton step means convergence; a short step after backtracking
        // only means the model is strongly nonlinear here.
        if alpha == 1.0 && step_max <= 10.0 * tol_x {
            return Ok(rep);
        }
    }
    Err(NewtonFailure::NoConvergence {
        iterations: max_iter,
        last_step: max_abs(&buf.dx),
    })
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
