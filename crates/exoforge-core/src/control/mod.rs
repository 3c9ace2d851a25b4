//! Control simulation of an actuated exoskeleton: series-elastic and stiff actuator plants
//! coupled to the multibody model, closed chains by state reduction, the LIMPACT controllers
//! (Otten et al., "LIMPACT: a hydraulically powered self-aligning upper limb exoskeleton",
//! IEEE/ASME Trans. Mechatronics 2015, §§III–V) and the paper's experiments and metrics.
//!
//! - [`reduction`]: q = T q_r + q₀, M_r = TᵀMT, C_r, G_r, τ_r = Tᵀτ (eqs. 1–11).
//! - [`actuator`]: hydraulic and electric series-elastic actuators, stiff drives.
//! - [`filters`], [`lti`]: the discrete lead-lag of eq. 12, Butterworth, filtered derivative,
//!   delay lines, ZOH-discretised state space.
//! - [`torque_loop`]: lead-lag + Smith predictor + filtered disturbance estimate (Fig. 9).
//! - [`sim`]: the closed loop with the impedance controller (eq. 13, Fig. 10), gravity
//!   compensation, zero-impedance mode and the [`safety`] layer.
//! - [`experiment`], [`metrics`]: cycloid references, Table V metrics, gravity residual.
//! - [`ident`], [`bench_rig`]: PRBS torque-bandwidth identification (Table III).
//! - [`fit`]: the hydraulic plant identified against Table III's bandwidths.
//! - [`weight_support`]: the passive parallelogram and zero-length spring of Fig. 4.
//! - [`config`]: the scenario description (deserialised from TOML by the CLI) and its
//!   validation (passivity K < k_spring, sample rate ≥ 2 × valve bandwidth, joint names).
//!
//! Units: SI everywhere (rad, N·m, s, Pa, m³); commands in V for a servo valve and N·m for an
//! electric motor. Equations, discretisation and the comparison with the paper are in
//! `docs/control.md`.

pub mod actuator;
pub mod bench_rig;
pub mod config;
pub mod experiment;
pub mod filters;
pub mod fit;
pub mod ident;
pub mod lti;
pub mod metrics;
pub mod reduction;
pub mod safety;
pub mod sim;
pub mod torque_loop;
pub mod weight_support;

pub use actuator::{Actuator, Drive};
pub use config::{ControlConfig, Scenario};
pub use sim::{Mode, SimState, SimulationLog, Simulator};

use thiserror::Error;

/// Every error of building or running a control scenario; all of them come from the input.
#[derive(Debug, Error)]
pub enum ControlError {
    /// A value outside its allowed range, or a missing or contradictory key.
    #[error("{key} = {value}; allowed: {allowed}")]
    Invalid {
        /// The key (TOML path).
        key: String,
        /// The value given, as text.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A reference to a name (body, joint, actuator, segment) that does not exist.
    #[error("{what}: unknown {kind} '{name}'; known: {allowed}")]
    Unknown {
        /// Where the name was given.
        what: String,
        /// What kind of thing was named.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The known names.
        allowed: String,
    },
    /// Virtual stiffness K not below the SEA spring stiffness k (not passive).
    #[error(
        "joint '{joint}': virtual stiffness K = {virtual_stiffness} N·m/rad is not below the \
         spring stiffness k = {spring_stiffness} N·m/rad. An impedance controller on a \
         series-elastic actuator renders a passive coupling only if K < k (Vallery et al. 2008; \
         Otten et al. 2015 §IV-D): above it the loop can inject energy and lose contact \
         stability. Lower K, or set allow_nonpassive_gains = true (CLI: --force) to simulate it \
         anyway"
    )]
    Passivity {
        /// Name of the joint.
        joint: String,
        /// K (N·m/rad).
        virtual_stiffness: f64,
        /// k (N·m/rad).
        spring_stiffness: f64,
    },
    /// Control rate below twice a servo valve's bandwidth.
    #[error(
        "control rate {rate_hz} Hz is below twice the valve bandwidth of joint '{joint}' \
         ({valve_bandwidth_hz} Hz): the controller cannot represent the valve dynamics it \
         drives (Nyquist); raise control.rate_Hz to at least {} Hz",
        2.0 * valve_bandwidth_hz
    )]
    SampleRate {
        /// Control rate (Hz).
        rate_hz: f64,
        /// Name of the joint.
        joint: String,
        /// Valve bandwidth (Hz).
        valve_bandwidth_hz: f64,
    },
    /// A mode too fast for the explicit RK4 step within the allowed number of sub-steps.
    #[error(
        "stiff configuration: the fastest {what} mode is {mode_rad_per_s:e} rad/s; the explicit \
         RK4 step must keep |λ|h ≤ 1, which needs {needed:e} sub-steps per {step_s:e} s step, \
         more than the {allowed} allowed. It comes from {inputs}: soften that mode"
    )]
    Stiff {
        /// The subsystem: "multibody" or an actuator.
        what: String,
        /// |λ| of the fastest mode (rad/s).
        mode_rad_per_s: f64,
        /// The step to be divided (s).
        step_s: f64,
        /// Sub-steps needed.
        needed: f64,
        /// Sub-steps allowed.
        allowed: usize,
        /// The inputs that set the mode.
        inputs: String,
    },
    /// A run stopped by a numerical failure (a plant step failed or a measurement is not finite).
    #[error(
        "experiment '{experiment}' diverged at t = {time_s:.4} s ({message}): the configuration \
         is numerically or physically unstable; no metrics are reported"
    )]
    Diverged {
        /// Name of the experiment.
        experiment: String,
        /// Time of the failure (s).
        time_s: f64,
        /// What failed.
        message: String,
    },
    /// The actuator states for rest at the initial pose cannot be found.
    #[error(
        "joint '{joint}': cannot start at rest at the initial pose: {reason} (the load comes \
         from the bodies' mass_kg and com_m, the [[dependent]] terms and initial_rad; the \
         actuator's capacity from max_pressure_Pa × displacement_m3_per_rad, or its torque \
         limit)"
    )]
    Equilibrium {
        /// Name of the joint.
        joint: String,
        /// Why.
        reason: String,
    },
    /// Building the multibody model failed.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The state reduction of the closed chains failed.
    #[error(transparent)]
    Reduction(#[from] reduction::ReductionError),
    /// A filter parameter is invalid.
    #[error(transparent)]
    Filter(#[from] filters::FilterError),
    /// An experiment schedule is invalid.
    #[error(transparent)]
    Experiment(#[from] experiment::ExperimentError),
    /// The PRBS identification failed.
    #[error(transparent)]
    Ident(#[from] ident::IdentError),
    /// A state-space model is invalid.
    #[error(transparent)]
    Lti(#[from] lti::LtiError),
    /// The limb's body-segment parameters could not be computed.
    #[error(transparent)]
    Anthropometry(#[from] crate::anthropometry::AnthropometryError),
}

impl ControlError {
    /// An [`ControlError::Invalid`] for `key`, `value` and what is `allowed`.
    pub fn invalid(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        ControlError::Invalid {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
