//! Drivetrain sizing: from a joint's torque and speed profile over a cycle to the motor and
//! gearbox that drive it. Pure computation, no catalog: the caller converts its parts into
//! [`MotorSpec`] and [`GearboxSpec`] (the CLI does so from `exoforge-catalog`).
//!
//! - [`profile`]: the actuator's demand per sample ([`JointProfile`], assistance fraction and
//!   safety factor applied) and its [`Requirements`] (peak, RMS, cube-mean torque, speeds, power,
//!   work).
//! - [`checks`]: every motor and gearbox check of one combination at every sample
//!   ([`evaluate`]): motor torque τ/(N·η) driving or τ·η/N back-driven plus
//!   (J_rotor + J_gear,in)·N·q̈, continuous, peak and current-limit torque, the torque–speed
//!   envelope at the supply voltage, winding temperature over the cycle and holding a posture;
//!   Harmonic Drive's gearbox rules (cube-mean average torque, repeated and momentary peak,
//!   maximum and average input speed, L10 life). Each check is data:
//!   `{name, value, limit, margin, unit, status}`.
//! - [`ratio`]: the band of ratios for which a motor passes every motor check, and the ratio
//!   minimising its RMS torque.
//! - [`select`]: every motor × gearbox combination of a joint, ranked by mass, price or margin,
//!   with the Pareto front and failure counts per check.
//! - [`feedback`]: the mass-feedback loop (Kavalieros et al. 2022, steps A → B): chosen
//!   actuators go on the model, torques are recomputed, selection repeats until the choice no
//!   longer changes; oscillation is detected.
//! - [`energy`]: the electrical energy a drive draws over the cycle (mechanical power, copper
//!   losses I²R, a stated regeneration rule).
//! - [`paper`]: the paper's own rule (peak + one standard deviation against nominal torque ×
//!   ratio), for the replication mode.
//!
//! Conventions: SI units inside (N·m, rad/s, rad/s², kg·m², V, A, Ω, K, K/W, kg, s); a torque is
//! the generalised force conjugate to the joint angle, so output power = τ·q̇ (> 0: the motor
//! drives the joint; < 0: the joint back-drives the motor). Margins are fractions of the limit
//! left: (limit − value)/limit for an upper limit, (value − limit)/limit for a lower one, and for
//! temperatures the fraction of the allowed rise over ambient left.

pub mod checks;
pub mod energy;
pub mod feedback;
pub mod paper;
pub mod profile;
pub mod ratio;
pub mod select;

pub use checks::{
    evaluate, evaluate_with, price_currencies, Check, CheckId, CheckStatus, Evaluation,
    GearboxSpec, LifeConvention, MotorDemand, MotorSpec, RotorInertiaPolicy, Settings, CHECK_COUNT,
};
pub use feedback::{mass_feedback, Choice, Iteration, LoopOutcome, LoopStatus};
pub use profile::{JointProfile, Requirements};
pub use ratio::{ratio_study, RatioStudy, RatioStudyOptions};
pub use select::{pareto_front, select_joint, Candidate, JointSelection, RankBy, SearchOrder};

use thiserror::Error;

/// Bad sizing input: each names the field, the value and what is allowed.
#[derive(Debug, Error, PartialEq)]
pub enum SizingError {
    /// A number outside its allowed range (or not finite).
    #[error("{what}: {field} = {}; allowed: {allowed}", crate::number::compact(*value))]
    OutOfRange {
        /// The input it belongs to (`drive settings`, `joint 'knee'`).
        what: String,
        /// The field's key as the input names it (`supply_voltage_V`).
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words with its unit (`(0, 1000] V`).
        allowed: &'static str,
    },
    /// A joint's samples that cannot be used: fewer than two or of unequal lengths, times not
    /// increasing, a value not finite, a period not exceeding the samples' span.
    #[error("{what}: {message}")]
    Invalid {
        /// The input it belongs to (`joint 'knee'`).
        what: String,
        /// What is wrong, with the offending values.
        message: String,
    },
}

pub(crate) fn check_range(
    what: &str,
    field: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), SizingError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SizingError::OutOfRange {
            what: what.to_string(),
            field,
            value,
            allowed,
        })
    }
}
