//! Solver parameters: integrator, damping, tolerances, sub-step control.

use crate::contact::ContactParams;
use crate::linsolve::LinearOptions;
use crate::Hessian;

/// The time integrator.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Integrator {
    /// Backward (implicit) Euler as minimisation of `½‖x − x̃‖²_M / h² + W(x)`: robust, damps
    /// high frequencies numerically. The default.
    BackwardEuler,
    /// Newmark (β, γ), implicit, solved by Newton: the paper's integrator. β = 1/4, γ = 1/2 is
    /// the average-acceleration rule (no numerical damping); γ > 1/2 damps.
    Newmark {
        /// β ∈ (0, 1/2].
        beta: f64,
        /// γ ∈ [1/2, 1].
        gamma: f64,
    },
    /// The equilibrium under pins and loads (no inertia): minimises `W(x)` each step.
    QuasiStatic,
    /// Explicit (forward) Euler: a baseline that fails above its critical step.
    ExplicitEuler,
    /// Symplectic (semi-implicit) Euler: the explicit baseline with bounded energy error.
    SymplecticEuler,
}

impl Integrator {
    /// Average-acceleration Newmark (β = 1/4, γ = 1/2).
    pub const NEWMARK: Integrator = Integrator::Newmark {
        beta: 0.25,
        gamma: 0.5,
    };
    /// Damped Newmark (γ = 0.6, β = (γ + 1/2)²/4, the usual choice that keeps it
    /// unconditionally stable).
    pub const NEWMARK_DAMPED: Integrator = Integrator::Newmark {
        beta: 0.3025,
        gamma: 0.6,
    };

    /// Parses a name: `backward-euler`, `newmark`, `newmark-damped`, `quasi-static`,
    /// `explicit-euler`, `symplectic-euler`.
    ///
    /// # Errors
    /// A message listing the known names.
    pub fn from_name(name: &str) -> Result<Integrator, String> {
        Ok(match name {
            "backward-euler" => Integrator::BackwardEuler,
            "newmark" => Integrator::NEWMARK,
            "newmark-damped" => Integrator::NEWMARK_DAMPED,
            "quasi-static" => Integrator::QuasiStatic,
            "explicit-euler" => Integrator::ExplicitEuler,
            "symplectic-euler" => Integrator::SymplecticEuler,
            other => {
                return Err(format!(
                    "unknown integrator \"{other}\"; known: backward-euler, newmark, newmark-damped, quasi-static, explicit-euler, symplectic-euler"
                ))
            }
        })
    }

    /// The name [`Integrator::from_name`] reads.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::BackwardEuler => "backward-euler",
            Integrator::Newmark { gamma, .. } if *gamma > 0.5 => "newmark-damped",
            Integrator::Newmark { .. } => "newmark",
            Integrator::QuasiStatic => "quasi-static",
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::SymplecticEuler => "symplectic-euler",
        }
    }

    /// True for the explicit baselines.
    pub fn is_explicit(&self) -> bool {
        matches!(
            self,
            Integrator::ExplicitEuler | Integrator::SymplecticEuler
        )
    }
}

/// Rayleigh damping `C = α M + β K`.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Damping {
    /// Mass-proportional coefficient α (1/s).
    pub mass: f64,
    /// Stiffness-proportional coefficient β (s); K is the Hessian at the start of the step.
    /// Implicit integrators only.
    pub stiffness: f64,
}

/// Everything the step driver needs besides the model and state.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverParams {
    /// The integrator.
    pub integrator: Integrator,
    /// Rayleigh damping.
    pub damping: Damping,
    /// Newton iterations allowed per sub-step before it is rejected.
    pub max_newton_iterations: usize,
    /// Newton's tolerance, as a fraction of the mean rest edge length: how far from the
    /// minimum a free vertex may be left, as [`SolverParams::convergence`] judges it.
    pub step_tolerance: f64,
    /// How Newton decides it has converged.
    pub convergence: Convergence,
    /// Halve the sub-step on failure and grow it back after easy steps. Default on for the
    /// implicit integrators; the explicit baselines run at the given dt and report divergence.
    pub adaptive: bool,
    /// Smallest sub-step, as a fraction of the requested dt, before giving up.
    pub min_substep_fraction: f64,
    /// Path following for folds: the largest change of any rest angle within one sub-step
    /// (radians). Sub-steps are halved until the schedule moves no rest angle by more (down
    /// to the smallest sub-step), so that a large step cannot land the sheet on another
    /// folding branch. `None`: no limit.
    pub max_angle_step: Option<f64>,
    /// A sub-step whose elastic + kinetic energy grows by more than this factor (beyond the
    /// work of loads and rest-angle changes) is a blow-up; so is one whose energy exceeds
    /// this factor times all the energy supplied to the sheet since the workspace's first
    /// sub-step (a slow blow-up that gains a little in every sub-step).
    pub blowup_factor: f64,
    /// Which element Hessians Newton uses: [`HessianChoice::Adaptive`] (the default) takes
    /// the exact Hessian (without the membrane's stress term in the first iteration from a
    /// predicted start) and the projected (positive-semidefinite) one after an iteration
    /// needed a diagonal shift, until the steps are short again.
    pub hessian: HessianChoice,
    /// The linear solver.
    pub linear: LinearOptions,
    /// Paper–paper contact ([`crate::contact`]): `None` lets layers pass through each other.
    /// Implicit integrators only.
    pub contact: Option<ContactParams>,
}

/// When Newton stops.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Convergence {
    /// When a full step moves no free vertex by more than the tolerance, or by more than ten
    /// times it after a step the line search did not shorten. Under linear convergence
    /// (rate θ) this leaves an error of about θ/(1 − θ) times the last step, up to tens of
    /// tolerances; in the quadratic phase it asks for one iteration more than needed.
    StepSize,
    /// When the error left after a full step, estimated from the contraction of the last
    /// two full steps, is below the tolerance: with θ = |Δxₖ| / |Δxₖ₋₁| < 1 the iterates
    /// that follow move at most |Δxₖ| θ / (1 − θ) more if the contraction holds (its rate
    /// only falls once Newton converges quadratically). The tolerance then bounds the error
    /// itself, in the linear phase as in the quadratic one.
    #[default]
    Contraction,
}

/// How Newton picks the element Hessians ([`crate::Hessian`]) of a sub-step.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum HessianChoice {
    /// Always this kind: [`Hessian::Exact`] converges quadratically near the solution but may
    /// need regularisation; [`Hessian::Projected`] is robust far from equilibrium and
    /// converges linearly where hinges stay far from their rest angle.
    Fixed(Hessian),
    /// Exact (the first iteration from a predicted start, inertial or the quasi-static
    /// secant, without the membrane's stress term, [`Hessian::NoMembraneStress`]) until an
    /// iteration needs a diagonal shift (the matrix was indefinite), then projected until a
    /// full step moves no vertex by more than 10⁻³ mean edge lengths, then exact again:
    /// projected Hessians converge linearly where hinges are far from their rest angles,
    /// and near a stable minimum the exact one is positive definite. A backtrack alone keeps the exact Hessian: it means the step
    /// went past the quadratic model's range, which the projected Hessian does not widen
    /// (measured in docs/solver.md).
    #[default]
    Adaptive,
}

impl SolverParams {
    /// Defaults for an integrator.
    pub fn new(integrator: Integrator) -> SolverParams {
        SolverParams {
            integrator,
            damping: Damping::default(),
            // Flaps of stiff paper rotating under a crease torque take Newton tens of
            // iterations (the quadratic model of a rotation holds only over a tiny range when
            // membrane stiffness dwarfs bending); the equilibrium from a flat start, more.
            max_newton_iterations: if integrator == Integrator::QuasiStatic {
                300
            } else {
                100
            },
            step_tolerance: 1e-7,
            convergence: Convergence::default(),
            adaptive: !integrator.is_explicit(),
            min_substep_fraction: 1.0 / 1024.0,
            max_angle_step: None,
            blowup_factor: 100.0,
            hessian: HessianChoice::default(),
            linear: LinearOptions::default(),
            contact: None,
        }
    }

    /// Checks ranges.
    ///
    /// # Errors
    /// A message naming the bad parameter.
    pub fn validate(&self) -> Result<(), String> {
        if let Integrator::Newmark { beta, gamma } = self.integrator {
            if !(beta > 0.0 && beta <= 0.5 && (0.5..=1.0).contains(&gamma)) {
                return Err(format!(
                    "Newmark needs 0 < β ≤ 1/2 and 1/2 ≤ γ ≤ 1, got β = {beta}, γ = {gamma}"
                ));
            }
        }
        let d = &self.damping;
        if !(d.mass >= 0.0 && d.stiffness >= 0.0 && d.mass.is_finite() && d.stiffness.is_finite()) {
            return Err(format!(
                "damping must be finite and non-negative, got α = {}, β = {}",
                d.mass, d.stiffness
            ));
        }
        if let Some(a) = self.max_angle_step {
            if !(a > 0.0 && a.is_finite()) {
                return Err(format!(
                    "max_angle_step must be positive and finite, got {a} rad"
                ));
            }
        }
        if let Some(c) = &self.contact {
            c.validate()?;
            if self.integrator.is_explicit() {
                return Err(format!(
                    "contact needs an implicit integrator, not {}",
                    self.integrator.name()
                ));
            }
        }
        if self.max_newton_iterations == 0 {
            return Err("max_newton_iterations must be at least 1".into());
        }
        if !(self.step_tolerance > 0.0
            && self.min_substep_fraction > 0.0
            && self.min_substep_fraction <= 1.0
            && self.blowup_factor > 1.0)
        {
            return Err(
                "tolerances must be positive (min_substep_fraction ≤ 1, blowup_factor > 1)".into(),
            );
        }
        Ok(())
    }
}

impl Default for SolverParams {
    fn default() -> Self {
        SolverParams::new(Integrator::BackwardEuler)
    }
}
