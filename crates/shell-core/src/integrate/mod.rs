//! Time integration: implicit methods as minimisation of an incremental potential (Newton
//! with Armijo backtracking, one loop shared by all), explicit baselines, and the step driver
//! that rejects diverging sub-steps and adapts the sub-step length.

mod explicit;
mod newton;
mod params;
mod step;
pub(crate) use step::mean_rest_edge;

pub use newton::{NewtonFailure, NewtonReport, NoLimit, Objective, StepLimiter};
pub use params::{Convergence, Damping, HessianChoice, Integrator, SolverParams};
pub use step::{
    is_settled, settle, step, step_with, SettleReport, StepError, SubstepFailure, Workspace,
    SETTLE_RESIDUAL, SETTLE_SPEED,
};
