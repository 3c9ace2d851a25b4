//! Hydraulic actuation of a sagittal chain: linear cylinders between points fixed on two
//! segments, and rotary vane motors on a joint.
//!
//! - [`geometry`]: cylinder length L(q), rate L̇ and moment arm ∂L/∂q by planar forward
//!   kinematics of a [`crate::template::SagittalChain`], for any two segments of the chain.
//! - [`cylinder`]: double-acting single-rod cylinder physics (force, required pressure, flow,
//!   power), the evaluation of a cylinder over a motion, checks and bore sizing.
//! - [`rotary`]: rotary hydraulic actuators (displacement per radian).
//! - [`template`]: the bundled leg layout after Glowinski et al. 2020 (hip, knee, ankle
//!   cylinders), scaled from the subject's segment lengths.
//!
//! Units are SI throughout (m, rad, N, N·m, Pa, m³/s, W).

pub mod cylinder;
pub mod geometry;
pub mod rotary;
pub mod template;

use thiserror::Error;

/// Errors from hydraulic geometry, physics and sizing (all caused by the input).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HydraulicsError {
    /// A cylinder end names a segment the chain does not have.
    #[error(
        "cylinder '{cylinder}': segment '{segment}' is not in the chain (segments: {available})"
    )]
    UnknownSegment {
        /// Name of the cylinder.
        cylinder: String,
        /// The segment named.
        segment: String,
        /// The chain's segments, comma-separated.
        available: String,
    },
    /// A cylinder names a joint the chain does not have.
    #[error("cylinder '{cylinder}': joint '{joint}' is not in the chain (joints: {available})")]
    UnknownJoint {
        /// Name of the cylinder.
        cylinder: String,
        /// The joint named.
        joint: String,
        /// The chain's joints, comma-separated.
        available: String,
    },
    /// Both cylinder ends on one segment.
    #[error(
        "cylinder '{cylinder}': both ends are on segment '{segment}': its length never changes"
    )]
    SameSegment {
        /// Name of the cylinder.
        cylinder: String,
        /// The segment of both ends.
        segment: String,
    },
    /// The cylinder's joint is not on the chain path between its two segments.
    #[error("cylinder '{cylinder}': joint '{joint}' does not lie between segments '{base}' and '{rod}', so the cylinder cannot move it")]
    JointNotSpanned {
        /// Name of the cylinder.
        cylinder: String,
        /// The joint named.
        joint: String,
        /// Segment of the base (barrel pin) end.
        base: String,
        /// Segment of the rod end.
        rod: String,
    },
    /// A parameter outside its allowed range or not finite.
    #[error("{what} = {}: {allowed}", crate::number::compact(*value))]
    Invalid {
        /// Name of the parameter.
        what: String,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// The number of joint angles differs from the chain's joint count.
    #[error("joint angles: {given} given, the chain has {joints} joints")]
    AngleCount {
        /// Angles given.
        given: usize,
        /// Joints of the chain.
        joints: usize,
    },
    /// The pin-to-pin length is zero or negative at a motion sample.
    #[error("cylinder '{cylinder}': its attachment points coincide (length {length_m:.3e} m ≤ 0) at sample {sample}: the cylinder would need a zero or negative length")]
    ZeroLength {
        /// Name of the cylinder.
        cylinder: String,
        /// Pin-to-pin length at the sample (m).
        length_m: f64,
        /// Index of the motion sample.
        sample: usize,
    },
    /// Stroke + dead length exceed the shortest pin-to-pin length over the motion.
    #[error("cylinder '{cylinder}': stroke {stroke_m:.4} m + dead length {dead_length_m:.4} m = {needed_m:.4} m exceeds the shortest pin-to-pin length {min_length_m:.4} m: the cylinder body would need a negative length ({margin_m:.4} m)")]
    NegativeBody {
        /// Name of the cylinder.
        cylinder: String,
        /// Stroke (m).
        stroke_m: f64,
        /// Dead length (m).
        dead_length_m: f64,
        /// Stroke + dead length (m).
        needed_m: f64,
        /// Shortest pin-to-pin length over the motion (m).
        min_length_m: f64,
        /// Shortest length − needed length (m), negative.
        margin_m: f64,
    },
    /// Other bad input (a non-finite attachment point, a segment the leg layout needs), with
    /// its message.
    #[error("{0}")]
    Input(String),
}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive(what: &str, value: f64) -> Result<f64, HydraulicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(HydraulicsError::Invalid {
            what: what.into(),
            value,
            allowed: "must be finite and > 0".into(),
        })
    }
}
