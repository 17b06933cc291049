//! shell-core's integration tests in one binary (one module per file), so that the suite
//! links once.

mod common;

mod assembly;
mod contact_bases;
mod contact_fold;
mod contact_friction;
mod contact_kernels;
mod cylinder;
mod fd_elements;
mod fold_through;
mod independent;
mod invariance;
mod known_values;
mod material;
mod midedge;
mod model_api;
mod newton;
mod projected;
mod reference;
mod robustness;
mod script;
mod simulation;
mod solver;
