//! The energies of the model, one element type per module. Every kernel is a pub function
//! over fixed-size nalgebra types that writes into caller-provided outputs (no allocation).

pub mod crease;
pub mod gravity;
pub mod hinge;
pub mod membrane;
pub mod midedge;

pub use crease::{CreaseModel, DEFAULT_CREASE_LENGTH_SCALE};
pub use gravity::{gravity_energy, lumped_masses, point_force_energy};
pub use hinge::{
    bending_coefficient, dihedral_angle, dihedral_angle_derivatives, hinge_energy,
    hinge_energy_mode, hinge_energy_only, unwrap_angle, AngleParam, HingeDegeneracy, HingeParams,
    Mat12, Vec12, BENDING_CALIBRATION, TAN_BARRIER_GAP,
};
pub use membrane::{
    green_strain, membrane_kernel, neo_hookean, stvk, stvk_energy, FaceRest, Mat9, MembraneModel,
    MembraneParams, Vec9,
};
pub use midedge::BendingModel;
