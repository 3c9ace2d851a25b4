//! Rigid-body dynamics of a [`crate::model::Model`]: τ = H(q)q̈ + C(q,q̇)q̇ + G(q) − Σ Jᵀf_ext.
//!
//! Free functions over `(&Model, &mut Workspace, inputs)`, one file each; results are returned
//! as borrows of workspace buffers, so nothing allocates per call.

mod axis_transform;
mod checks;
mod crba;
mod energy;
mod forward;
mod planar;
mod rnea;

pub use checks::{check_external_forces, DynamicsError};
pub use crba::{crba, crba_on_transforms};
pub use energy::{kinetic_energy, potential_energy};
pub use forward::forward_dynamics;
pub use rnea::{gravity_torques, nonlinear_effects, rnea, ExternalForce};
