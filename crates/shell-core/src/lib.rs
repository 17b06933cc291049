//! # shell-core
//!
//! The discrete-shell physics of a sheet of paper, after Grinspun et al., "Discrete Shells"
//! (SCA 2003) and its origami use by Burgoon, Wood and Grinspun ("Discrete Shells Origami"):
//! elastic energies with closed-form gradients and Hessians over a [`fold_mesh::Mesh`], in SI
//! units (m, kg, s, Pa; energies in J).
//!
//! - [`Material`]: E, ν, t, ρ with presets (`"kami"`, `"printer-paper"`, `"cardstock"`,
//!   `"cloth-like"`) and derived stiffnesses.
//! - [`energy`]: the per-element kernels: [`energy::membrane`] (St. Venant–Kirchhoff or
//!   neo-Hookean constant-strain triangles), [`energy::hinge`] (signed dihedral angle, valley
//!   positive, and the bending hinge in the θ or 2 tan(θ/2) parametrisation),
//!   [`energy::crease`] (crease stiffness models), [`energy::gravity`] (lumped gravity and
//!   point forces).
//! - [`ShellModel`]: the rest data of every element of a mesh; [`ShellModel::eval`] streams
//!   each element's energy, gradient and Hessian into an [`ElementSink`] for a solver to
//!   assemble.
//!
//! Errors are [`CoreError`]s naming the element; energies are never NaN silently, and `+∞`
//! appears only at the documented barriers (a tan-form hinge folded to ±180°, and a collapsed
//! triangle under the optional neo-Hookean membrane).

#![warn(missing_docs)]

pub mod assembly;
mod clamp;
mod constraints;
pub mod contact;
mod diagnostics;
mod dual;
pub mod energy;
mod error;
mod fold_through;
pub mod integrate;
pub mod linsolve;
mod material;
mod model;
#[cfg(feature = "reference")]
pub mod reference;
mod schedule;
pub mod script;
mod simulation;
mod sink;
mod state;

pub use energy::{AngleParam, BendingModel, CreaseModel, MembraneModel};
pub use error::{CoreError, Element};
pub use material::{Material, PAPER_FRICTION, PRESET_NAMES};
pub use model::{EnergyBreakdown, Eval, Hessian, ModelOptions, ShellModel};
pub use sink::{DenseSink, ElementSink, GradientSink, NullSink, TripletSink};

pub use constraints::Pins;
pub use diagnostics::StepDiagnostics;
pub use fold_through::LayerFold;
pub use integrate::{
    settle, step, Convergence, Damping, HessianChoice, Integrator, NewtonFailure, SettleReport,
    SolverParams, StepError, SubstepFailure, Workspace,
};
pub use schedule::{AngleRamp, Ramp, Schedule};
pub use simulation::{CreaseAngles, CreaseLine, SimError, Simulation, SurgeryError};
pub use state::State;

/// A 3D vector (world positions, forces), in SI units.
pub type Vec3 = nalgebra::Vector3<f64>;
