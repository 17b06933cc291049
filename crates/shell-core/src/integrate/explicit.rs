//! The explicit baselines: forward Euler and symplectic Euler. No safety net: above the
//! critical step they diverge, and the driver reports it.

use crate::constraints::Pins;
use crate::{CoreError, Eval, GradientSink, ShellModel, State, Vec3};

/// One explicit sub-step of length `h`; `symplectic` updates velocity first.
#[allow(clippy::needless_range_loop)] // four per-vertex arrays advance together
pub(crate) fn explicit_substep(
    model: &ShellModel,
    masses: &[f64],
    pins: &Pins,
    state: &mut State,
    h: f64,
    mass_damping: f64,
    symplectic: bool,
) -> Result<(), CoreError> {
    let mut g = GradientSink::new(state.len());
    model.eval(&state.x, Eval::Gradient, &mut g)?;
    for v in 0..state.len() {
        if let Some(target) = pins.target(v) {
            state.v[v] = Vec3::zeros();
            state.x[v] = target;
            state.a[v] = Vec3::zeros();
            continue;
        }
        let f = -Vec3::new(g.grad[3 * v], g.grad[3 * v + 1], g.grad[3 * v + 2])
            - mass_damping * masses[v] * state.v[v];
        let a = f / masses[v];
        if symplectic {
            state.v[v] += h * a;
            state.x[v] += h * state.v[v];
        } else {
            state.x[v] += h * state.v[v];
            state.v[v] += h * a;
        }
        state.a[v] = a;
    }
    Ok(())
}
