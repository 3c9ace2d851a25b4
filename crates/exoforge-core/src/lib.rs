//! Exoforge physics core: body-segment parameters, the human + exoskeleton multibody model and
//! its kinematics and dynamics. Pure computation: no files, no printing.
//!
//! Conventions (stated once, used everywhere): SI units inside; joint angles positive in
//! flexion / dorsiflexion; a joint torque is the generalised force conjugate to its angle, so
//! joint power = τ·q̇.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod anthropometry;
pub mod control;
pub mod dynamics;
pub mod exact_array;
pub mod exoskeleton;
pub mod gait;
pub mod hydraulics;
pub mod kinematics;
pub mod model;
pub mod motion;
pub mod number;
pub mod paper;
mod planar_model;
pub mod population;
pub mod sizing;
pub mod spatial;
pub mod template;
pub mod workspace;

pub use model::{Joint, JointKind, Model, ModelBuilder};
pub use workspace::Workspace;
