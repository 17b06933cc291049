//! What each step did, as plain numbers (they go to the recording's diagnostics channel).

use crate::EnergyBreakdown;

/// Diagnostics of one call to [`crate::integrate::step`] (which may take several sub-steps).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepDiagnostics {
    /// Time at the end of the step (s).
    pub t: f64,
    /// The step's length (s).
    pub dt: f64,
    /// Smallest sub-step taken (s).
    pub min_substep: f64,
    /// Accepted sub-steps.
    pub substeps: usize,
    /// Rejected sub-step attempts (divergence, Newton failure, energy blow-up).
    pub rejected: usize,
    /// Newton iterations over all sub-steps.
    pub newton_iterations: usize,
    /// Line-search backtracks over all sub-steps.
    pub line_search_steps: usize,
    /// Conjugate-gradient iterations (factorisation reuse).
    pub cg_iterations: usize,
    /// Numeric factorisations.
    pub factorizations: usize,
    /// Linear solves that needed a diagonal shift (indefinite Hessian).
    pub regularized: usize,
    /// Final residual: largest force on a free vertex divided by its weight (m/s²).
    pub residual: f64,
    /// Energies at the end of the step (J).
    pub energy: EnergyBreakdown,
    /// Kinetic energy at the end (J).
    pub kinetic: f64,
    /// Seconds in assembly (energy, gradient, Hessian) at the start of Newton iterations.
    pub assembly_seconds: f64,
    /// Seconds evaluating the potential at line-search trial points.
    pub line_search_seconds: f64,
    /// Seconds in numeric factorisation.
    pub factor_seconds: f64,
    /// Seconds in triangular solves and CG.
    pub solve_seconds: f64,
    /// Contact pairs within the barrier's reach at the end of the step.
    pub contact_pairs: usize,
    /// The smallest gap (distance minus thickness) among the candidate contact pairs at the
    /// end of the step (m); `+∞` with contact off or no candidates.
    pub contact_min_gap: f64,
    /// Contact barrier energy at the end of the step (J).
    pub contact_energy: f64,
    /// Newton steps shortened by continuous collision detection.
    pub contact_caps: usize,
    /// Contact Hessian entries the sparsity pattern had no room for (their iteration used a
    /// Hessian without them; the pattern grows at the next sub-step).
    pub contact_dropped: usize,
    /// Seconds in the contact broad phase.
    pub broad_seconds: f64,
    /// Seconds in contact barrier energies and derivatives.
    pub barrier_seconds: f64,
    /// Seconds in continuous collision detection.
    pub ccd_seconds: f64,
}

impl StepDiagnostics {
    /// Total energy including kinetic (J).
    pub fn total_energy(&self) -> f64 {
        self.energy.total() + self.kinetic
    }
}
