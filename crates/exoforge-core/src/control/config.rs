//! The control scenario description: model, actuators, controllers, experiments. The CLI reads
//! it from TOML (`data/examples/control_*.toml`, every unit in the key name); this module
//! validates it and builds the [`Simulator`]. Every check names the key, the value and what is
//! allowed; unknown keys are errors.

use super::actuator::{Actuator, Drive, Electric, Hydraulic, Orifice, Spring};
use super::bench_rig::TorqueBench;
use super::experiment::CycloidSchedule;
use super::filters::LeadLagParams;
use super::ident::PrbsSettings;
use super::lti::ContinuousSs;
use super::metrics::{tracking_metrics, JointMetrics, MetricSettings, MoveMetrics};
use super::reduction::{DependentJoint, StateReduction};
use super::safety::{JointSafety, SafetyTrip, TripCause};
use super::sim::{Fault, JointControl, Mode, RunOutcome, SimulationLog, Simulator, SimulatorSpec};
use super::torque_loop::{SmithPredictor, TorqueLoop};
use super::weight_support::WeightSupport;
use super::ControlError;
use crate::anthropometry::{
    bundled_table, segment_parameters, BspModel, Segment, Sex, SubjectInput,
};
use crate::model::{Joint, JointLimits, ModelBuilder};
use crate::spatial::{rpy, Mat3, SpatialInertia, Transform, Vec3};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn default_true() -> bool {
    true
}
fn one() -> f64 {
    1.0
}

/// The whole file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Scenario name (reports only).
    #[serde(default)]
    pub name: String,
    /// Gravity acceleration in the world frame (m/s²), each component within ±100.
    #[serde(deserialize_with = "crate::exact_array::array")]
    pub gravity_mps2: [f64; 3],
    /// The `[control]` table: rate, mode and controller-wide settings.
    pub control: ControlSection,
    /// The `[[body]]` tables: the kinematic tree, parents first.
    #[serde(rename = "body")]
    pub bodies: Vec<BodyConfig>,
    /// The `[[dependent]]` tables: joints driven as linear functions of independent joints.
    #[serde(default, rename = "dependent")]
    pub dependents: Vec<DependentConfig>,
    /// The `[[load]]` tables: rigid masses welded to bodies.
    #[serde(default, rename = "load")]
    pub loads: Vec<LoadConfig>,
    /// The `[limb]` table: the human limb strapped to the exoskeleton, if any.
    pub limb: Option<LimbConfig>,
    /// The `[actuator.NAME]` tables: actuator types, referenced by `[joint.NAME].actuator`.
    #[serde(rename = "actuator")]
    pub actuators: BTreeMap<String, ActuatorConfig>,
    /// The `[joint.NAME]` tables: the actuated joints and their controller gains.
    #[serde(rename = "joint")]
    pub joints: BTreeMap<String, JointConfig>,
    /// The `[[experiment]]` tables: cycloid position experiments.
    #[serde(default, rename = "experiment")]
    pub experiments: Vec<ExperimentConfig>,
    /// The `[bandwidth]` table: the PRBS bandwidth experiment, if any.
    pub bandwidth: Option<BandwidthConfig>,
    /// The `[gravity_check]` table: static poses held to check the gravity compensation, if any.
    pub gravity_check: Option<GravityCheckConfig>,
    /// The `[weight_support]` table: the spring linkage of Fig. 4, if any.
    pub weight_support: Option<WeightSupportConfig>,
    /// Target bandwidths of `exoforge control fit` (Table III).
    pub fit: Option<FitConfig>,
    /// The `[[fault]]` tables: faults injected during a run.
    #[serde(default, rename = "fault")]
    pub faults: Vec<FaultConfig>,
}

/// The `[control]` table: settings shared by every joint controller.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSection {
    /// Controller sample rate (Hz), 100–10⁵; default 1000.
    #[serde(rename = "rate_Hz", default = "default_rate")]
    pub rate_hz: f64,
    /// Control law: impedance, zero impedance or torque ([`Mode`]).
    pub mode: Mode,
    /// Cut-off of the filtered derivative that estimates joint velocity (Hz); default 10.
    #[serde(rename = "velocity_filter_Hz", default = "default_velocity_filter")]
    pub velocity_filter_hz: f64,
    /// Add the model gravity torque G_r(q) to the torque reference; default true.
    #[serde(default = "default_true")]
    pub gravity_compensation: bool,
    /// Factor on the gravity compensation (1 = the exact model); default 1.
    #[serde(default = "one")]
    pub gravity_compensation_scale: f64,
    /// Safety trip when the controller gives no heartbeat for this long (s); default 5 ms.
    #[serde(default = "default_watchdog")]
    pub watchdog_timeout_s: f64,
    /// Standard deviation of white noise on each measured torque (N·m), 0–10; default 0.
    #[serde(rename = "torque_noise_Nm", default)]
    pub torque_noise_nm: f64,
    /// Seed of the torque-noise generator.
    #[serde(default)]
    pub noise_seed: u64,
    /// Simulate K ≥ k_spring anyway.
    #[serde(default)]
    pub allow_nonpassive_gains: bool,
    /// Multibody steps per controller sample (0: automatic).
    #[serde(default)]
    pub multibody_steps: usize,
    /// Actuator sub-steps per multibody step (0: automatic).
    #[serde(default)]
    pub actuator_substeps: usize,
}

fn default_rate() -> f64 {
    1000.0
}
fn default_velocity_filter() -> f64 {
    10.0
}
fn default_watchdog() -> f64 {
    0.005
}

/// A rigid body and the revolute joint to its parent.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// Body name (unique; referenced by children, loads and limb segments).
    pub name: String,
    /// "world" or the name of an earlier body.
    pub parent: String,
    /// Name of the revolute joint to the parent (referenced by `[joint.NAME]`).
    pub joint: String,
    /// Joint axis in the body frame (normalised).
    #[serde(deserialize_with = "crate::exact_array::array")]
    pub axis: [f64; 3],
    /// Joint frame position in the parent frame at q = 0 (m).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub origin_m: [f64; 3],
    /// Joint frame orientation relative to the parent, roll-pitch-yaw (rad).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub origin_rpy_rad: [f64; 3],
    /// Body mass (kg), 0–200.
    pub mass_kg: f64,
    /// Centre of mass in the body frame (m).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub com_m: [f64; 3],
    /// Moments of inertia about the CoM along the body axes (kg·m²).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub inertia_kgm2: [f64; 3],
    /// Products of inertia (xy, xz, yz) about the CoM (kg·m²).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub inertia_products_kgm2: [f64; 3],
    /// Armature inertia added to the joint (kg·m²), 0–100; a stiff drive's reflected rotor inertia
    /// is added on top.
    #[serde(default)]
    pub armature_kgm2: f64,
    /// Viscous damping of the joint (N·m·s/rad).
    #[serde(rename = "damping_Nms_per_rad", default)]
    pub damping_nms_per_rad: f64,
    /// Allowed range of the joint (rad): the safety layer's range limit.
    #[serde(default, deserialize_with = "crate::exact_array::option")]
    pub range_rad: Option<[f64; 2]>,
    /// Angle of the joint at the start of every run (rad).
    #[serde(default)]
    pub initial_rad: f64,
}

/// A dependent joint: q_dep = Σ coefficient·q_indep + offset ([`DependentJoint`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DependentConfig {
    /// Name of the dependent joint (a joint of the `[[body]]` tables).
    pub joint: String,
    /// Independent joint name → coefficient.
    pub terms: BTreeMap<String, f64>,
    /// Constant offset of the dependent joint angle (rad); default 0.
    #[serde(default)]
    pub offset_rad: f64,
}

/// A rigid mass welded to a body (a dummy arm, a payload).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadConfig {
    /// Load name (reports only).
    pub name: String,
    /// Name of the body the load is welded to.
    pub body: String,
    /// Load mass (kg), 0–200.
    pub mass_kg: f64,
    /// Centre of mass in the body frame (m).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub com_m: [f64; 3],
    /// Principal moments of inertia about the CoM along the body axes (kg·m²).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub inertia_kgm2: [f64; 3],
}

/// The human limb strapped in, from a bundled body-segment table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimbConfig {
    /// "male"/"m" or "female"/"f".
    pub sex: String,
    /// Stature of the subject (m), 0.5–2.5.
    pub stature_m: f64,
    /// Body mass of the subject (kg), 10–300.
    pub mass_kg: f64,
    /// "dempster" or "de-leva".
    #[serde(default = "default_bsp")]
    pub bsp: String,
    /// The `[[limb.segment]]` tables: which body each limb segment is attached to.
    #[serde(rename = "segment")]
    pub segments: Vec<LimbSegmentConfig>,
}

fn default_bsp() -> String {
    "dempster".into()
}

/// A limb segment attached to an exoskeleton body; its mass and inertia come from the table.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimbSegmentConfig {
    /// upper_arm, forearm, hand, thigh, shank or foot.
    pub segment: String,
    /// Name of the exoskeleton body the segment moves with.
    pub body: String,
    /// The segment's proximal joint in body coordinates (m).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub proximal_m: [f64; 3],
    /// Unit direction proximal → distal in body coordinates.
    #[serde(deserialize_with = "crate::exact_array::array")]
    pub direction: [f64; 3],
}

/// The drive of an actuator type.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// Hydraulic series-elastic actuator: servo valve, rotary hydraulic motor, spring.
    HydraulicSea,
    /// Electric series-elastic actuator: geared motor with current loop, spring.
    ElectricSea,
    /// Stiff electric drive without spring or torque sensor: the command is the torque reference.
    Stiff,
}

/// Flow characteristic of the servo valve ([`Orifice`]).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OrificeConfig {
    /// Turbulent orifice flow, Q = Q_r x_v √((p_s − sgn(x_v) p)/p_s).
    SquareRoot,
    /// Linear flow, Q = Q_r x_v (the linearisation about p = 0).
    Linear,
}

/// An actuator type; keys not used by its kind are errors.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorConfig {
    /// Which drive this type is; decides which keys are required.
    pub kind: ActuatorKind,
    /// Transport delay t_d of the command (s), 0–[`MAX_DELAY_S`]; default 0.
    #[serde(default)]
    pub delay_s: f64,
    // Spring (SEA).
    /// Spring stiffness of an SEA (N·m/rad), 1–10⁵; required for SEA kinds.
    #[serde(rename = "spring_stiffness_Nm_per_rad")]
    pub spring_stiffness_nm_per_rad: Option<f64>,
    /// Viscous damping of the SEA spring (N·m·s/rad), 0–100; default 0.
    #[serde(rename = "spring_damping_Nms_per_rad", default)]
    pub spring_damping_nms_per_rad: f64,
    /// Deflection encoder counts per revolution, 0–10⁹; 0 = ideal (no quantisation).
    #[serde(default)]
    pub deflection_encoder_counts_per_rev: f64,
    // Hydraulic.
    /// Hydraulic motor inertia (kg·m²), 1e-7–1; required for `hydraulic_sea`.
    pub motor_inertia_kgm2: Option<f64>,
    /// Hydraulic motor viscous damping (N·m·s/rad), 0–100; default 0.
    #[serde(rename = "motor_damping_Nms_per_rad")]
    pub motor_damping_nms_per_rad: Option<f64>,
    /// Servo-valve bandwidth (Hz), 1–2000; required for `hydraulic_sea`.
    #[serde(rename = "valve_bandwidth_Hz")]
    pub valve_bandwidth_hz: Option<f64>,
    /// Servo-valve damping ratio, 0.05–5; default 0.7.
    pub valve_damping_ratio: Option<f64>,
    /// Valve command for full spool opening (V), 0.01–100; default 10.
    #[serde(rename = "valve_full_scale_V")]
    pub valve_full_scale_v: Option<f64>,
    /// Rated valve flow Q_r at full opening (m³/s), 1e-7–1e-2; required for `hydraulic_sea`.
    pub valve_rated_flow_m3_per_s: Option<f64>,
    /// Spool overlap as a fraction of the stroke (a deadband of the flow), 0–0.5.
    pub valve_overlap: Option<f64>,
    /// Valve flow characteristic; default square root.
    pub orifice: Option<OrificeConfig>,
    /// Supply pressure p_s (Pa), 1e5–5e7; required for `hydraulic_sea`.
    #[serde(rename = "supply_pressure_Pa")]
    pub supply_pressure_pa: Option<f64>,
    /// Highest load pressure (Pa), 1e5–p_s; default p_s.
    #[serde(rename = "max_pressure_Pa")]
    pub max_pressure_pa: Option<f64>,
    /// Hydraulic motor displacement D (m³/rad), 1e-8–1e-3; required for `hydraulic_sea`.
    pub displacement_m3_per_rad: Option<f64>,
    /// Effective bulk modulus of the oil (Pa), 1e7–2.5e9; required for `hydraulic_sea`.
    #[serde(rename = "bulk_modulus_Pa")]
    pub bulk_modulus_pa: Option<f64>,
    /// Oil volume under compression (m³), 1e-7–0.1; required for `hydraulic_sea`.
    pub volume_m3: Option<f64>,
    /// Leakage coefficient (m³/s per Pa), 0–1e-9; default 0.
    #[serde(rename = "leakage_m3_per_s_per_Pa")]
    pub leakage_m3_per_s_per_pa: Option<f64>,
    /// Pressure lost in the lines between valve and motor at the rated flow (Pa), turbulent
    /// (∝ Q²), 0–1e9; default 0.
    #[serde(rename = "line_pressure_drop_at_rated_flow_Pa")]
    pub line_pressure_drop_pa: Option<f64>,
    // Electric.
    /// Gearbox ratio n, 1–1000; required for electric kinds.
    pub gear_ratio: Option<f64>,
    /// Rotor inertia at the motor (kg·m²), 1e-9–1e-2; reflected to the output as n² times this.
    pub rotor_inertia_kgm2: Option<f64>,
    /// Motor torque constant (N·m/A), 1e-4–10; required for electric kinds.
    #[serde(rename = "torque_constant_Nm_per_A")]
    pub torque_constant_nm_per_a: Option<f64>,
    /// Current limit (A), 0.01–500; the output torque limit is k_t·I_max·n·η.
    #[serde(rename = "current_limit_A")]
    pub current_limit_a: Option<f64>,
    /// Gearbox efficiency η, 0.01–1; default 1.
    pub gear_efficiency: Option<f64>,
    /// Current-loop bandwidth (Hz), 1–2·10⁴; required for electric kinds.
    #[serde(rename = "current_loop_bandwidth_Hz")]
    pub current_loop_bandwidth_hz: Option<f64>,
    /// Viscous friction at the output (N·m·s/rad), 0–100; default 0.
    #[serde(rename = "viscous_friction_Nms_per_rad")]
    pub viscous_friction_nms_per_rad: Option<f64>,
    /// Coulomb friction at the output (N·m), 0–100; default 0.
    #[serde(rename = "coulomb_friction_Nm")]
    pub coulomb_friction_nm: Option<f64>,
    /// Velocity scale of the smoothed Coulomb friction (rad/s), 1e-3–100; default 0.05.
    pub friction_smoothing_rad_per_s: Option<f64>,
    /// The `[actuator.NAME.torque_controller]` table: required for an SEA, refused for a stiff
    /// drive.
    pub torque_controller: Option<TorqueControllerConfig>,
}

/// The plant model of the Smith predictor.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum EstimatedPlantConfig {
    /// "linearised": the actuator's own blocked-output linear model.
    Named(String),
    /// A transfer function in descending powers of s (torque per command unit).
    TransferFunction {
        /// Numerator coefficients, highest power first.
        numerator: Vec<f64>,
        /// Denominator coefficients, highest power first.
        denominator: Vec<f64>,
    },
}

/// The lead-lag torque controller with optional Smith predictor ([`LeadLagParams`], eq. (12) of
/// Otten et al. (2015)).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TorqueControllerConfig {
    /// k_i·k in command units per N·m (V/N·m for a valve).
    #[serde(rename = "gain_per_Nm")]
    pub gain_per_nm: f64,
    /// Lag time constant T_i (s), 1e-5–10.
    pub lag_time_constant_s: f64,
    /// Lead time constant T (s), 1e-5–10.
    pub lead_time_constant_s: f64,
    /// Lead ratio α, 0 < α < 1.
    pub lead_alpha: f64,
    /// Use a Smith predictor for the transport delay; default true.
    #[serde(default = "default_true")]
    pub smith_predictor: bool,
    /// Defaults to the actuator's delay.
    pub estimated_delay_s: Option<f64>,
    /// Cut-off of the Smith predictor's disturbance filter (Hz), 0.1 Hz to half the sample
    /// rate; default 100.
    #[serde(
        rename = "disturbance_filter_Hz",
        default = "default_disturbance_filter"
    )]
    pub disturbance_filter_hz: f64,
    /// Plant model of the Smith predictor; default "linearised".
    pub estimated_plant: Option<EstimatedPlantConfig>,
    /// Factor on the predictor's plant output (model-error studies), 0.1–10; default 1.
    #[serde(default = "one")]
    pub estimated_plant_gain_scale: f64,
}

fn default_disturbance_filter() -> f64 {
    100.0
}

/// One actuated joint.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointConfig {
    /// Name of the actuator type (`[actuator.NAME]`).
    pub actuator: String,
    /// Virtual stiffness K of the impedance law (N·m/rad), 0–10⁵; below the spring stiffness unless
    /// `allow_nonpassive_gains`.
    #[serde(rename = "stiffness_Nm_per_rad", default)]
    pub stiffness_nm_per_rad: f64,
    /// Virtual damping D of the impedance law (N·m·s/rad), 0–10³.
    #[serde(rename = "damping_Nms_per_rad", default)]
    pub damping_nms_per_rad: f64,
    /// Joint encoder counts per revolution, 0–10⁹; 0 = ideal (no quantisation).
    #[serde(default)]
    pub joint_encoder_counts_per_rev: f64,
    /// Safety trip when |τ_meas| exceeds this (N·m).
    #[serde(rename = "max_torque_Nm")]
    pub max_torque_nm: Option<f64>,
    /// Safety trip when |τ_meas · q̇| exceeds this (W).
    #[serde(rename = "max_power_W")]
    pub max_power_w: Option<f64>,
    /// Jam trip: |τ_ref − τ_meas| above this (N·m) for longer than `jam_time_s`.
    #[serde(rename = "jam_torque_error_Nm")]
    pub jam_torque_error_nm: Option<f64>,
    /// Duration of the torque error that counts as a jam (s), 0–60; default 0.25.
    #[serde(default = "default_jam_time")]
    pub jam_time_s: f64,
}

fn default_jam_time() -> f64 {
    0.25
}

/// Sequential cycloids: each joint moves by its amplitude and back.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentConfig {
    /// Experiment name (reports, file names).
    pub name: String,
    /// Rest before the first move (s), 0–60; default 1.
    #[serde(default = "one")]
    pub settle_s: f64,
    /// Hold after each ramp (s), 0 < hold ≤ 60.
    pub hold_s: f64,
    /// Amplitude of each joint's move (rad), by actuated joint name; 0 skips the joint.
    pub amplitude_rad: BTreeMap<String, f64>,
    /// Duration of each joint's cycloidal ramp (s), 0.01–60, by actuated joint name; required for
    /// every joint in `amplitude_rad`.
    pub ramp_period_s: BTreeMap<String, f64>,
}

/// The PRBS torque-bandwidth experiment of one joint ([`super::ident`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BandwidthConfig {
    /// Name of the actuated joint tested.
    pub joint: String,
    /// PRBS register order (period 2^order − 1 samples); default 14.
    #[serde(default = "default_prbs_order")]
    pub prbs_order: u32,
    /// Periods recorded and averaged, 1–100; default 5.
    #[serde(default = "default_periods")]
    pub periods: usize,
    /// Periods run first and discarded; default 1.
    #[serde(default = "default_transient")]
    pub transient_periods: usize,
    /// PRBS amplitudes, one run each (N·m).
    #[serde(rename = "amplitudes_Nm")]
    pub amplitudes_nm: Vec<f64>,
    /// Highest frequency kept in the estimate (Hz); default half the sample rate.
    #[serde(rename = "max_frequency_Hz")]
    pub max_frequency_hz: Option<f64>,
    /// Standard deviation of white noise on the measured torque in the bandwidth runs (N·m), 0–10.
    #[serde(rename = "torque_noise_Nm", default)]
    pub torque_noise_nm: f64,
}

fn default_prbs_order() -> u32 {
    14
}
fn default_periods() -> usize {
    5
}
fn default_transient() -> usize {
    1
}

/// Static poses held to check the gravity compensation.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityCheckConfig {
    /// Poses, each a map joint → angle (rad); joints not given stay at their initial angle.
    pub poses: Vec<BTreeMap<String, f64>>,
    /// How long each pose is held (s), 0 < hold ≤ 60.
    pub hold_s: f64,
}

/// The targets of the plant identification ([`super::fit`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitConfig {
    /// Where the targets come from (cited in the report).
    #[serde(default)]
    pub source: String,
    /// The target bandwidths to fit.
    pub targets: Vec<super::fit::BandwidthTarget>,
    /// Parameters held at the file's values (names of [`super::fit::PARAMETERS`]), e.g.
    /// `valve_overlap` to keep a zero overlap.
    #[serde(default)]
    pub fixed: Vec<String>,
}

impl FitConfig {
    /// Checks every target row and the `fixed` names, so that a bad `[fit]` table is refused
    /// by every command that reads the file, not only by `control fit`.
    pub fn validate(&self) -> Result<(), ControlError> {
        if self.targets.len() > MAX_FIT_TARGETS {
            return Err(ControlError::invalid(
                "fit.targets",
                format!("{} rows", self.targets.len()),
                format!("at most {MAX_FIT_TARGETS} (the paper's Table III has 5)"),
            ));
        }
        for (row, t) in self.targets.iter().enumerate() {
            t.validate(row)?;
        }
        if !self.targets.is_empty() && self.targets.iter().all(|t| t.weight == 0.0) {
            return Err(ControlError::invalid(
                "fit.targets[].weight",
                "0 in every row",
                "at least one row with a positive weight (a cost of zero weights fits nothing)",
            ));
        }
        super::fit::free_parameters(&self.fixed).map(|_| ())
    }
}

/// The weight-support linkage of Fig. 4 ([`super::weight_support`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightSupportConfig {
    /// a: spring anchor above the Link-1 pivot (m), 0.01–1.
    pub anchor_height_m: f64,
    /// r₂: Link 1 from the pivot to the endpoint (m), 0.05–2.
    pub link_length_m: f64,
    /// k of the zero-length spring (N/m), 1–10⁶.
    #[serde(rename = "spring_stiffness_N_per_m")]
    pub spring_stiffness_n_per_m: f64,
    /// [r₁,min, r₁,max] of the spindle drive (m), within (0, r₂].
    #[serde(deserialize_with = "crate::exact_array::array")]
    pub attachment_range_m: [f64; 2],
    /// r₁ (m); or give `carried_mass_kg` and r₁ = m|g| r₂/(k a) is chosen.
    pub attachment_m: Option<f64>,
    /// The mass whose weight the linkage carries (kg), 0–500.
    pub carried_mass_kg: Option<f64>,
    /// Where the endpoint force acts: "world" (the base frame, as on the LIMPACT: it relieves
    /// the wearer's shoulder, not the motors) or a body name (then it relieves the motors).
    pub body: String,
    /// Point of the body where the force acts, in body coordinates (m).
    #[serde(default, deserialize_with = "crate::exact_array::array")]
    pub point_m: [f64; 3],
}

/// The weight support as built: the linkage, its r₁ range and the force it carries.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct WeightSupportPlan {
    /// a: spring anchor above the Link-1 pivot (m).
    pub anchor_height_m: f64,
    /// r₂: Link 1 from the pivot to the endpoint (m).
    pub link_length_m: f64,
    /// k of the zero-length spring (N/m).
    pub spring_stiffness_n_per_m: f64,
    /// r₁ as built (m): given, or chosen for the carried mass.
    pub attachment_m: f64,
    /// [r₁,min, r₁,max] of the spindle drive (m).
    pub attachment_range_m: [f64; 2],
    /// F_g = k a r₁ / r₂ (N).
    pub force_n: f64,
    /// F_g at r₁,min and r₁,max (N).
    pub force_range_n: [f64; 2],
    /// Where the force acts: "world" or a body name.
    pub body: String,
}

impl WeightSupportConfig {
    fn build(&self, g: f64) -> Result<WeightSupportPlan, ControlError> {
        let a = Check::range(
            "weight_support.anchor_height_m",
            self.anchor_height_m,
            0.01,
            1.0,
        )?;
        let r2 = Check::range(
            "weight_support.link_length_m",
            self.link_length_m,
            0.05,
            2.0,
        )?;
        let k = Check::range(
            "weight_support.spring_stiffness_N_per_m",
            self.spring_stiffness_n_per_m,
            1.0,
            1e6,
        )?;
        let [lo, hi] = self.attachment_range_m;
        Check::positive("weight_support.attachment_range_m", lo, r2)?;
        Check::range("weight_support.attachment_range_m", hi, lo, r2)?;
        let mut linkage = WeightSupport {
            anchor_height_m: a,
            attachment_m: lo,
            link_length_m: r2,
            stiffness_n_per_m: k,
        };
        linkage.attachment_m = match (self.attachment_m, self.carried_mass_kg) {
            (Some(r1), None) => Check::range("weight_support.attachment_m", r1, lo, hi)?,
            (None, Some(m)) => linkage.attachment_for(
                Check::range("weight_support.carried_mass_kg", m, 0.0, 500.0)? * g,
                [lo, hi],
            )?,
            _ => {
                return Err(ControlError::invalid(
                    "weight_support",
                    "attachment_m and carried_mass_kg",
                    "exactly one of attachment_m (r1) or carried_mass_kg",
                ))
            }
        };
        let force = |r1: f64| {
            WeightSupport {
                attachment_m: r1,
                ..linkage.clone()
            }
            .support_force_n()
        };
        Ok(WeightSupportPlan {
            anchor_height_m: a,
            link_length_m: r2,
            spring_stiffness_n_per_m: k,
            attachment_m: linkage.attachment_m,
            attachment_range_m: [lo, hi],
            force_n: linkage.support_force_n(),
            force_range_n: [force(lo), force(hi)],
            body: self.body.clone(),
        })
    }
}

impl WeightSupportPlan {
    fn describe(&self, body: &str) -> String {
        format!(
            "weight support (Fig. 4): k = {:.0} N/m, a = {:.0} mm, r2 = {:.0} mm, r1 = {:.1} mm (range {:.0}–{:.0} mm) → F_g = k a r1 / r2 = {:.1} N (range {:.1}–{:.1} N), acting on {body}",
            self.spring_stiffness_n_per_m,
            1e3 * self.anchor_height_m,
            1e3 * self.link_length_m,
            1e3 * self.attachment_m,
            1e3 * self.attachment_range_m[0],
            1e3 * self.attachment_range_m[1],
            self.force_n,
            self.force_range_n[0],
            self.force_range_n[1],
        )
    }
}

/// A fault to inject.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// The motor side of a joint locks.
    MotorSeizure,
    /// The controller stops updating its outputs (a hung real-time task).
    ControllerStall,
}

/// A fault injected at a given time of every run ([`Fault`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultConfig {
    /// Which fault.
    pub kind: FaultKind,
    /// Name of the seized joint (required for `motor_seizure`).
    pub joint: Option<String>,
    /// Time of the fault from the start of the run (s), 0–3600.
    pub at_s: f64,
}

/// A named cycloid experiment.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// Experiment name.
    pub name: String,
    /// The position references of every actuated joint.
    pub schedule: CycloidSchedule,
}

/// The bandwidth experiment.
#[derive(Clone, Debug)]
pub struct BandwidthPlan {
    /// Index of the actuated joint.
    pub joint: usize,
    /// PRBS order, periods and frequency range.
    pub settings: PrbsSettings,
    /// PRBS amplitudes, one run each (N·m).
    pub amplitudes_nm: Vec<f64>,
    /// Standard deviation of white noise on the measured torque (N·m).
    pub noise_nm: f64,
    /// Actuator sub-steps per controller sample of the bench.
    pub substeps_per_sample: usize,
}

impl BandwidthPlan {
    /// Actuator sub-steps of one amplitude's experiment with the PRBS `settings`.
    pub fn work_per_amplitude(&self, settings: &PrbsSettings) -> f64 {
        bench_work(settings, self.substeps_per_sample, 1)
    }
}

/// Largest PRBS amplitude of a torque bench (N·m).
pub const MAX_BENCH_AMPLITUDE_NM: f64 = 1e3;

/// Actuator sub-steps of `experiments` bench experiments with the PRBS `settings` at
/// `substeps_per_sample`: samples (2^order − 1)·(periods + transient) × sub-steps × experiments.
pub fn bench_work(settings: &PrbsSettings, substeps_per_sample: usize, experiments: usize) -> f64 {
    settings.duration_s()
        * settings.sample_rate_hz
        * substeps_per_sample as f64
        * experiments as f64
}

/// [`bench_work`], refused above [`super::sim::MAX_RUN_WORK`] as an error naming `key`.
pub fn check_bench_work(
    key: &str,
    settings: &PrbsSettings,
    substeps_per_sample: usize,
    amplitudes: usize,
) -> Result<(), ControlError> {
    let work = bench_work(settings, substeps_per_sample, amplitudes);
    if work > super::sim::MAX_RUN_WORK {
        return Err(ControlError::invalid(
            key,
            format!(
                "{amplitudes} amplitudes × (2^{} − 1) samples × {} periods × {substeps_per_sample} sub-steps = {work:.3e}",
                settings.order,
                settings.periods + settings.transient_periods,
            ),
            format!(
                "at most {:e} actuator sub-steps (fewer amplitudes, a lower prbs_order or fewer periods)",
                super::sim::MAX_RUN_WORK
            ),
        ));
    }
    Ok(())
}

/// Everything built from a [`ControlConfig`].
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// The validated simulator.
    pub simulator: Simulator,
    /// Initial angles of the independent coordinates.
    pub initial_rad: Vec<f64>,
    /// The cycloid experiments, in file order.
    pub experiments: Vec<Experiment>,
    /// The bandwidth experiment, if the file has one.
    pub bandwidth: Option<BandwidthPlan>,
    /// Poses (independent coordinates) of the gravity check and its hold time.
    pub gravity_check: Option<(Vec<Vec<f64>>, f64)>,
    /// The weight-support linkage, if the file has one.
    pub weight_support: Option<WeightSupportPlan>,
    /// Derived values worth reporting (sub-steps, spring vs K, masses).
    pub notes: Vec<String>,
}

/// A run of one experiment.
#[derive(Clone, Debug)]
pub struct ExperimentRun {
    /// Experiment name.
    pub name: String,
    /// The recorded signals.
    pub log: SimulationLog,
    /// How the run ended (a safety trip, if any).
    pub outcome: RunOutcome,
    /// Tracking metrics of each move.
    pub moves: Vec<MoveMetrics>,
    /// Tracking metrics of each actuated joint (Table V rows).
    pub metrics: Vec<JointMetrics>,
}

use crate::number::compact;

/// Most `[[experiment]]` tables of a scenario (every run's log is kept for the report).
pub const MAX_EXPERIMENTS: usize = 20;
/// Most poses of a gravity check.
pub const MAX_GRAVITY_POSES: usize = 100;
/// Most rows of `[fit] targets` (each is an experiment of every fit evaluation).
pub const MAX_FIT_TARGETS: usize = 100;

struct Check;

impl Check {
    /// lo ≤ v ≤ hi (the physical range documented next to the key).
    fn range(key: &str, v: f64, lo: f64, hi: f64) -> Result<f64, ControlError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(v)
        } else {
            Err(ControlError::invalid(
                key,
                compact(v),
                format!("{} to {}", compact(lo), compact(hi)),
            ))
        }
    }
    /// 0 < v ≤ hi.
    fn positive(key: &str, v: f64, hi: f64) -> Result<f64, ControlError> {
        if v.is_finite() && v > 0.0 && v <= hi {
            Ok(v)
        } else {
            Err(ControlError::invalid(
                key,
                compact(v),
                format!("above 0, at most {}", compact(hi)),
            ))
        }
    }
    /// |v| ≤ hi for every component.
    fn vec3(key: &str, v: [f64; 3], hi: f64) -> Result<Vec3, ControlError> {
        for x in v {
            Self::range(key, x, -hi, hi)?;
        }
        Ok(Vec3::from(v))
    }
    fn required(key: &str, v: Option<f64>, kind: &str) -> Result<f64, ControlError> {
        v.ok_or_else(|| {
            ControlError::invalid(
                key,
                "missing",
                format!("a value (required by kind = \"{kind}\")"),
            )
        })
    }
}

/// Names of the keys that `kind` does not use but were given.
fn unused_keys(a: &ActuatorConfig) -> Vec<&'static str> {
    let hydraulic = [
        ("motor_inertia_kgm2", a.motor_inertia_kgm2.is_some()),
        (
            "motor_damping_Nms_per_rad",
            a.motor_damping_nms_per_rad.is_some(),
        ),
        ("valve_bandwidth_Hz", a.valve_bandwidth_hz.is_some()),
        ("valve_damping_ratio", a.valve_damping_ratio.is_some()),
        ("valve_full_scale_V", a.valve_full_scale_v.is_some()),
        (
            "valve_rated_flow_m3_per_s",
            a.valve_rated_flow_m3_per_s.is_some(),
        ),
        ("orifice", a.orifice.is_some()),
        ("valve_overlap", a.valve_overlap.is_some()),
        ("supply_pressure_Pa", a.supply_pressure_pa.is_some()),
        ("max_pressure_Pa", a.max_pressure_pa.is_some()),
        (
            "displacement_m3_per_rad",
            a.displacement_m3_per_rad.is_some(),
        ),
        ("bulk_modulus_Pa", a.bulk_modulus_pa.is_some()),
        ("volume_m3", a.volume_m3.is_some()),
        (
            "leakage_m3_per_s_per_Pa",
            a.leakage_m3_per_s_per_pa.is_some(),
        ),
        (
            "line_pressure_drop_at_rated_flow_Pa",
            a.line_pressure_drop_pa.is_some(),
        ),
    ];
    let electric = [
        ("gear_ratio", a.gear_ratio.is_some()),
        ("rotor_inertia_kgm2", a.rotor_inertia_kgm2.is_some()),
        (
            "torque_constant_Nm_per_A",
            a.torque_constant_nm_per_a.is_some(),
        ),
        ("current_limit_A", a.current_limit_a.is_some()),
        ("gear_efficiency", a.gear_efficiency.is_some()),
        (
            "current_loop_bandwidth_Hz",
            a.current_loop_bandwidth_hz.is_some(),
        ),
        (
            "viscous_friction_Nms_per_rad",
            a.viscous_friction_nms_per_rad.is_some(),
        ),
        ("coulomb_friction_Nm", a.coulomb_friction_nm.is_some()),
        (
            "friction_smoothing_rad_per_s",
            a.friction_smoothing_rad_per_s.is_some(),
        ),
    ];
    let spring = [
        (
            "spring_stiffness_Nm_per_rad",
            a.spring_stiffness_nm_per_rad.is_some(),
        ),
        (
            "spring_damping_Nms_per_rad",
            a.spring_damping_nms_per_rad != 0.0,
        ),
        (
            "deflection_encoder_counts_per_rev",
            a.deflection_encoder_counts_per_rev != 0.0,
        ),
    ];
    let mut out = Vec::new();
    let mut add = |list: &[(&'static str, bool)]| {
        out.extend(list.iter().filter(|(_, given)| *given).map(|(k, _)| *k));
    };
    match a.kind {
        ActuatorKind::HydraulicSea => add(&electric),
        ActuatorKind::ElectricSea => add(&hydraulic),
        ActuatorKind::Stiff => {
            add(&hydraulic);
            add(&spring);
        }
    }
    out
}

impl ActuatorConfig {
    fn build(&self, name: &str) -> Result<Actuator, ControlError> {
        let key = |k: &str| format!("actuator.{name}.{k}");
        let unused = unused_keys(self);
        if !unused.is_empty() {
            return Err(ControlError::invalid(
                key("kind"),
                format!("{:?}", self.kind),
                format!(
                    "a kind that uses the keys given ({}); remove them or change the kind",
                    unused.join(", ")
                ),
            ));
        }
        let kind = match self.kind {
            ActuatorKind::HydraulicSea => "hydraulic_sea",
            ActuatorKind::ElectricSea => "electric_sea",
            ActuatorKind::Stiff => "stiff",
        };
        // Required keys with their physical range (docs/control.md §7 lists them).
        let req = |k: &str, v: Option<f64>, lo: f64, hi: f64| {
            Check::required(&key(k), v, kind).and_then(|v| Check::range(&key(k), v, lo, hi))
        };
        let opt = |k: &str, v: Option<f64>, default: f64, lo: f64, hi: f64| {
            Check::range(&key(k), v.unwrap_or(default), lo, hi)
        };
        let spring = || -> Result<Spring, ControlError> {
            Ok(Spring {
                stiffness_nm_per_rad: req(
                    "spring_stiffness_Nm_per_rad",
                    self.spring_stiffness_nm_per_rad,
                    1.0,
                    1e5,
                )?,
                damping_nms_per_rad: Check::range(
                    &key("spring_damping_Nms_per_rad"),
                    self.spring_damping_nms_per_rad,
                    0.0,
                    100.0,
                )?,
                encoder_counts_per_rev: Check::range(
                    &key("deflection_encoder_counts_per_rev"),
                    self.deflection_encoder_counts_per_rev,
                    0.0,
                    1e9,
                )?,
            })
        };
        let electric = || -> Result<Electric, ControlError> {
            let n = req("gear_ratio", self.gear_ratio, 1.0, 1000.0)?;
            let efficiency = opt("gear_efficiency", self.gear_efficiency, 1.0, 0.01, 1.0)?;
            Ok(Electric {
                reflected_inertia_kgm2: req(
                    "rotor_inertia_kgm2",
                    self.rotor_inertia_kgm2,
                    1e-9,
                    1e-2,
                )? * n
                    * n,
                torque_limit_nm: req(
                    "torque_constant_Nm_per_A",
                    self.torque_constant_nm_per_a,
                    1e-4,
                    10.0,
                )? * req("current_limit_A", self.current_limit_a, 0.01, 500.0)?
                    * n
                    * efficiency,
                current_loop_bandwidth_hz: req(
                    "current_loop_bandwidth_Hz",
                    self.current_loop_bandwidth_hz,
                    1.0,
                    2e4,
                )?,
                viscous_friction_nms_per_rad: opt(
                    "viscous_friction_Nms_per_rad",
                    self.viscous_friction_nms_per_rad,
                    0.0,
                    0.0,
                    100.0,
                )?,
                coulomb_friction_nm: opt(
                    "coulomb_friction_Nm",
                    self.coulomb_friction_nm,
                    0.0,
                    0.0,
                    100.0,
                )?,
                friction_smoothing_rad_per_s: opt(
                    "friction_smoothing_rad_per_s",
                    self.friction_smoothing_rad_per_s,
                    0.05,
                    1e-3,
                    100.0,
                )?,
            })
        };
        let drive = match self.kind {
            ActuatorKind::HydraulicSea => {
                let supply = req("supply_pressure_Pa", self.supply_pressure_pa, 1e5, 5e7)?;
                let max_p = req(
                    "max_pressure_Pa",
                    self.max_pressure_pa.or(Some(supply)),
                    1e5,
                    supply,
                )?;
                Drive::SeaHydraulic {
                    spring: spring()?,
                    motor_inertia_kgm2: req(
                        "motor_inertia_kgm2",
                        self.motor_inertia_kgm2,
                        1e-7,
                        1.0,
                    )?,
                    motor_damping_nms_per_rad: opt(
                        "motor_damping_Nms_per_rad",
                        self.motor_damping_nms_per_rad,
                        0.0,
                        0.0,
                        100.0,
                    )?,
                    hydraulic: Hydraulic {
                        valve_bandwidth_hz: req(
                            "valve_bandwidth_Hz",
                            self.valve_bandwidth_hz,
                            1.0,
                            2000.0,
                        )?,
                        valve_damping_ratio: opt(
                            "valve_damping_ratio",
                            self.valve_damping_ratio,
                            0.7,
                            0.05,
                            5.0,
                        )?,
                        command_full_scale_v: opt(
                            "valve_full_scale_V",
                            self.valve_full_scale_v,
                            10.0,
                            0.01,
                            100.0,
                        )?,
                        rated_flow_m3_per_s: req(
                            "valve_rated_flow_m3_per_s",
                            self.valve_rated_flow_m3_per_s,
                            1e-7,
                            1e-2,
                        )?,
                        overlap: opt("valve_overlap", self.valve_overlap, 0.0, 0.0, 0.5)?,
                        orifice: match self.orifice.unwrap_or(OrificeConfig::SquareRoot) {
                            OrificeConfig::SquareRoot => Orifice::SquareRoot,
                            OrificeConfig::Linear => Orifice::Linear,
                        },
                        supply_pressure_pa: supply,
                        max_pressure_pa: max_p,
                        displacement_m3_per_rad: req(
                            "displacement_m3_per_rad",
                            self.displacement_m3_per_rad,
                            1e-8,
                            1e-3,
                        )?,
                        bulk_modulus_pa: req("bulk_modulus_Pa", self.bulk_modulus_pa, 1e7, 2.5e9)?,
                        volume_m3: req("volume_m3", self.volume_m3, 1e-7, 0.1)?,
                        leakage_m3_per_s_per_pa: opt(
                            "leakage_m3_per_s_per_Pa",
                            self.leakage_m3_per_s_per_pa,
                            0.0,
                            0.0,
                            1e-9,
                        )?,
                        line_pressure_drop_pa: opt(
                            "line_pressure_drop_at_rated_flow_Pa",
                            self.line_pressure_drop_pa,
                            0.0,
                            0.0,
                            1e9,
                        )?,
                    },
                }
            }
            ActuatorKind::ElectricSea => Drive::SeaElectric {
                spring: spring()?,
                electric: electric()?,
            },
            ActuatorKind::Stiff => Drive::Stiff {
                electric: electric()?,
            },
        };
        Ok(Actuator::new(
            drive,
            Check::range(&key("delay_s"), self.delay_s, 0.0, MAX_DELAY_S)?,
        ))
    }
}

/// Longest transport delay accepted (s): 0.1 s is 30 m of hose; the delay buffers are sized
/// from it.
pub const MAX_DELAY_S: f64 = 0.1;

fn parse_sex(s: &str) -> Result<Sex, ControlError> {
    match s.to_ascii_lowercase().as_str() {
        "male" | "m" => Ok(Sex::Male),
        "female" | "f" => Ok(Sex::Female),
        _ => Err(ControlError::invalid("limb.sex", s, "male or female")),
    }
}

fn parse_bsp(s: &str) -> Result<BspModel, ControlError> {
    BspModel::ALL
        .into_iter()
        .find(|m| m.name() == s)
        .ok_or_else(|| {
            ControlError::invalid("limb.bsp", s, BspModel::ALL.map(|m| m.name()).join(" or "))
        })
}

fn parse_segment(s: &str) -> Result<Segment, ControlError> {
    const LIMB: [Segment; 6] = [
        Segment::UpperArm,
        Segment::Forearm,
        Segment::Hand,
        Segment::Thigh,
        Segment::Shank,
        Segment::Foot,
    ];
    LIMB.into_iter().find(|g| g.name() == s).ok_or_else(|| {
        ControlError::invalid("limb.segment.segment", s, LIMB.map(|g| g.name()).join(", "))
    })
}

impl ControlConfig {
    /// Validates the configuration and builds the scenario. `force` allows virtual stiffnesses
    /// at or above the spring stiffness (otherwise refused, with the passivity reason).
    pub fn build(&self, force: bool) -> Result<Scenario, ControlError> {
        let c = &self.control;
        let rate = Check::range("control.rate_Hz", c.rate_hz, 100.0, 1e5)?;
        let gravity = Check::vec3("gravity_mps2", self.gravity_mps2, 100.0)?;
        if let Some(fit) = &self.fit {
            fit.validate()?;
        }
        let mut notes = Vec::new();

        // Actuators by type.
        let mut actuator_types = BTreeMap::new();
        for (name, a) in &self.actuators {
            actuator_types.insert(name.clone(), a.build(name)?);
        }
        let type_names = || {
            self.actuators
                .keys()
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        };

        // Model.
        let mut builder = ModelBuilder::new(
            if self.name.is_empty() {
                "control model".to_string()
            } else {
                self.name.clone()
            },
            gravity,
        );
        let mut ids: BTreeMap<String, usize> = BTreeMap::new();
        // (name, parent, joint, placement) of every body, for the weight support's model.
        let mut tree = Vec::new();
        for b in &self.bodies {
            let key = |k: &str| format!("body '{}': {k}", b.name);
            for (field, value) in [("name", &b.name), ("joint", &b.joint)] {
                if value.trim().is_empty() {
                    return Err(ControlError::invalid(
                        format!("body '{}': {field}", b.name),
                        "\"\" (empty)",
                        "a non-empty name",
                    ));
                }
            }
            let parent = if b.parent == "world" {
                None
            } else {
                Some(*ids.get(&b.parent).ok_or_else(|| {
                    ControlError::Unknown {
                        what: format!("body '{}'", b.name),
                        kind: "parent body (declare parents first, or \"world\")",
                        name: b.parent.clone(),
                        allowed: std::iter::once("world".to_string())
                            .chain(ids.keys().cloned())
                            .collect::<Vec<_>>()
                            .join(", "),
                    }
                })?)
            };
            let o = Check::vec3(&key("origin_m"), b.origin_m, 5.0)?;
            let r = Check::vec3(&key("origin_rpy_rad"), b.origin_rpy_rad, 2.0 * PI)?;
            // ʲX_parent: the joint frame sits at o with orientation E = rpy: X = (Eᵀ, o).
            let placement = Transform::from_pose(rpy(r.x, r.y, r.z), o);
            Check::range(&key("mass_kg"), b.mass_kg, 0.0, 200.0)?;
            let i = Check::vec3(&key("inertia_kgm2"), b.inertia_kgm2, 100.0)?;
            let p = Check::vec3(
                &key("inertia_products_kgm2"),
                b.inertia_products_kgm2,
                100.0,
            )?;
            #[rustfmt::skip]
            let inertia = Mat3::new(
                i.x, p.x, p.y,
                p.x, i.y, p.z,
                p.y, p.z, i.z,
            );
            let com = Check::vec3(&key("com_m"), b.com_m, 5.0)?;
            let stiff_armature = self
                .joints
                .get(&b.joint)
                .and_then(|j| actuator_types.get(&j.actuator))
                .map_or(0.0, Actuator::joint_armature_kgm2);
            let armature = Check::range(&key("armature_kgm2"), b.armature_kgm2, 0.0, 100.0)?;
            let mut joint = Joint::revolute(&b.joint, Check::vec3(&key("axis"), b.axis, 1e3)?)
                .with_armature(armature + stiff_armature);
            if let Some([lo, hi]) = b.range_rad {
                if !(lo.is_finite()
                    && hi.is_finite()
                    && lo < hi
                    && lo >= -2.0 * PI
                    && hi <= 2.0 * PI)
                {
                    return Err(ControlError::invalid(
                        key("range_rad"),
                        format!("[{}, {}]", compact(lo), compact(hi)),
                        "[lower, upper] with −2π ≤ lower < upper ≤ 2π",
                    ));
                }
                joint = joint.with_limits(JointLimits {
                    lower: Some(lo),
                    upper: Some(hi),
                    ..Default::default()
                });
            }
            tree.push((b.name.clone(), parent, joint.clone(), placement));
            let id = builder.add_body(
                &b.name,
                parent,
                joint,
                placement,
                SpatialInertia::from_com(b.mass_kg, com, inertia),
            )?;
            ids.insert(b.name.clone(), id);
        }
        let body_id = |what: String, name: &str| {
            ids.get(name).copied().ok_or_else(|| ControlError::Unknown {
                what,
                kind: "body",
                name: name.to_string(),
                allowed: ids.keys().cloned().collect::<Vec<_>>().join(", "),
            })
        };
        for l in &self.loads {
            let key = |k: &str| format!("load '{}': {k}", l.name);
            let id = body_id(format!("load '{}'", l.name), &l.body)?;
            Check::range(&key("mass_kg"), l.mass_kg, 0.0, 200.0)?;
            let i = Check::vec3(&key("inertia_kgm2"), l.inertia_kgm2, 100.0)?;
            builder.add_fixed(
                &l.name,
                Some(id),
                Transform::identity(),
                SpatialInertia::from_com(
                    l.mass_kg,
                    Check::vec3(&key("com_m"), l.com_m, 5.0)?,
                    Mat3::from_diagonal(&i),
                ),
            )?;
        }
        if let Some(limb) = &self.limb {
            let sex = parse_sex(&limb.sex)?;
            let table = bundled_table(parse_bsp(&limb.bsp)?, sex);
            Check::range("limb.stature_m", limb.stature_m, 0.5, 2.5)?;
            Check::range("limb.mass_kg", limb.mass_kg, 10.0, 300.0)?;
            let subject = segment_parameters(
                &table,
                &SubjectInput::new(sex, limb.stature_m, limb.mass_kg),
            )?;
            for s in &limb.segments {
                let seg = parse_segment(&s.segment)?;
                let id = body_id(format!("limb segment '{}'", s.segment), &s.body)?;
                let p = subject.segment(seg).ok_or_else(|| {
                    ControlError::invalid(
                        "limb.segment",
                        s.segment.as_str(),
                        "a segment of the table",
                    )
                })?;
                let d = Check::vec3("limb.segment.direction", s.direction, 1e3)?;
                if d.norm() < 1e-9 {
                    return Err(ControlError::invalid(
                        "limb.segment.direction",
                        format!("{:?}", s.direction),
                        "a non-zero vector",
                    ));
                }
                let d = d.normalize();
                let origin = Check::vec3("limb.segment.proximal_m", s.proximal_m, 5.0)?;
                let com = origin + d * p.com_from_proximal_m;
                let transverse = p.inertia_ml_kgm2.or(p.inertia_ap_kgm2).unwrap_or(0.0);
                let long = p.inertia_long_kgm2.unwrap_or(0.0);
                let dd = d * d.transpose();
                let inertia = (Mat3::identity() - dd) * transverse + dd * long;
                builder.add_fixed(
                    format!("human {} on {}", seg.name(), s.body),
                    Some(id),
                    Transform::identity(),
                    SpatialInertia::from_com(p.mass_kg, com, inertia),
                )?;
                notes.push(format!(
                    "human {} ({} {} {} m {} kg): {:.3} kg, CoM {:.3} m from the proximal joint",
                    seg.name(),
                    table.name,
                    sex.name(),
                    limb.stature_m,
                    limb.mass_kg,
                    p.mass_kg,
                    p.com_from_proximal_m
                ));
            }
        }
        let model = builder.build();
        let (weight_support, support_model) = match &self.weight_support {
            None => (None, None),
            Some(w) => {
                let built = w.build(gravity.norm())?;
                let point = Check::vec3("weight_support.point_m", w.point_m, 5.0)?;
                let support_model = if w.body == "world" {
                    None
                } else {
                    let id = body_id("weight_support.body".into(), &w.body)?;
                    let mut sb = ModelBuilder::new("weight support", gravity);
                    for (name, parent, joint, placement) in &tree {
                        sb.add_body(
                            name,
                            *parent,
                            joint.clone(),
                            *placement,
                            SpatialInertia::from_com(0.0, Vec3::zeros(), Mat3::zeros()),
                        )?;
                    }
                    // A constant upward force F_g at the point is the gravity of F_g/|g| there,
                    // reversed: G_s(q) of this model is the joint-torque relief.
                    sb.add_fixed(
                        "weight support force",
                        Some(id),
                        Transform::identity(),
                        SpatialInertia::from_com(
                            built.force_n / gravity.norm(),
                            point,
                            Mat3::zeros(),
                        ),
                    )?;
                    Some(sb.build())
                };
                notes.push(built.describe(&w.body));
                (Some(built), support_model)
            }
        };

        // Closed chains.
        let dependents: Vec<DependentJoint> = self
            .dependents
            .iter()
            .map(|d| DependentJoint {
                joint: d.joint.clone(),
                terms: d.terms.iter().map(|(k, v)| (k.clone(), *v)).collect(),
                offset_rad: d.offset_rad,
            })
            .collect();
        let reduction = StateReduction::new(&model, &dependents)?;
        let names = reduction.names().to_vec();
        let m = names.len();
        let body_of = |name: &str| self.bodies.iter().find(|b| b.joint == name);

        // Actuated joints, in model order.
        for name in self.joints.keys() {
            if reduction.index(name).is_none() {
                let dependent = model.joint_index(name).is_some();
                return Err(ControlError::Unknown {
                    what: format!("[joint.{name}]"),
                    kind: if dependent {
                        "independent joint (it is declared dependent: actuate an independent joint)"
                    } else {
                        "joint"
                    },
                    name: name.clone(),
                    allowed: names.join(", "),
                });
            }
        }
        let mut joints = Vec::new();
        for (coordinate, name) in names.iter().enumerate() {
            let Some(jc) = self.joints.get(name) else {
                continue;
            };
            let key = |k: &str| format!("joint.{name}.{k}");
            let actuator =
                actuator_types
                    .get(&jc.actuator)
                    .cloned()
                    .ok_or_else(|| ControlError::Unknown {
                        what: format!("[joint.{name}]"),
                        kind: "actuator",
                        name: jc.actuator.clone(),
                        allowed: type_names(),
                    })?;
            let k_virtual = Check::range(
                &key("stiffness_Nm_per_rad"),
                jc.stiffness_nm_per_rad,
                0.0,
                1e5,
            )?;
            Check::range(
                &key("damping_Nms_per_rad"),
                jc.damping_nms_per_rad,
                0.0,
                1e3,
            )?;
            if let Some(spring) = actuator.spring() {
                if k_virtual >= spring.stiffness_nm_per_rad {
                    if !(force || c.allow_nonpassive_gains) {
                        return Err(ControlError::Passivity {
                            joint: name.clone(),
                            virtual_stiffness: k_virtual,
                            spring_stiffness: spring.stiffness_nm_per_rad,
                        });
                    }
                    notes.push(format!(
                        "joint {name}: K = {k_virtual} N·m/rad ≥ spring {} N·m/rad simulated on request (not passive)",
                        spring.stiffness_nm_per_rad
                    ));
                }
            }
            if let Drive::SeaHydraulic { hydraulic, .. } = &actuator.drive {
                if rate < 2.0 * hydraulic.valve_bandwidth_hz {
                    return Err(ControlError::SampleRate {
                        rate_hz: rate,
                        joint: name.clone(),
                        valve_bandwidth_hz: hydraulic.valve_bandwidth_hz,
                    });
                }
            }
            let (torque_loop, model_unit_state) = match (&actuator.spring(), &self.actuators[&jc.actuator].torque_controller) {
                (Some(_), Some(tc)) => {
                    let (l, x) = build_torque_loop(&actuator, tc, rate, &format!("actuator.{}.torque_controller", jc.actuator))?;
                    (Some(l), x)
                }
                (Some(_), None) => {
                    return Err(ControlError::invalid(
                        format!("actuator.{}.torque_controller", jc.actuator),
                        "missing",
                        "a [actuator.NAME.torque_controller] table: a series-elastic actuator needs its torque loop",
                    ))
                }
                (None, Some(_)) => {
                    return Err(ControlError::invalid(
                        format!("actuator.{}.torque_controller", jc.actuator),
                        "given",
                        "none for a stiff drive (it has no torque sensor: the command is the torque reference)",
                    ))
                }
                (None, None) => (None, None),
            };
            let range = body_of(name)
                .and_then(|b| b.range_rad)
                .map(|[lo, hi]| (lo, hi));
            let opt_pos = |k: &str, v: Option<f64>, hi: f64| {
                v.map(|v| Check::positive(&key(k), v, hi)).transpose()
            };
            joints.push(JointControl {
                name: name.clone(),
                coordinate,
                actuator,
                torque_loop,
                model_unit_state,
                stiffness_nm_per_rad: k_virtual,
                damping_nms_per_rad: jc.damping_nms_per_rad,
                joint_encoder_counts_per_rev: Check::range(
                    &key("joint_encoder_counts_per_rev"),
                    jc.joint_encoder_counts_per_rev,
                    0.0,
                    1e9,
                )?,
                safety: JointSafety {
                    max_torque_nm: opt_pos("max_torque_Nm", jc.max_torque_nm, 1e4)?,
                    max_power_w: opt_pos("max_power_W", jc.max_power_w, 1e6)?,
                    range_rad: range,
                    jam_torque_error_nm: opt_pos(
                        "jam_torque_error_Nm",
                        jc.jam_torque_error_nm,
                        1e4,
                    )?,
                    jam_time_s: Check::range(&key("jam_time_s"), jc.jam_time_s, 0.0, 60.0)?,
                },
            });
        }
        if joints.is_empty() {
            return Err(ControlError::invalid(
                "joint",
                "none",
                format!(
                    "at least one [joint.NAME] table; independent joints: {}",
                    names.join(", ")
                ),
            ));
        }
        let actuated_names: Vec<String> = joints.iter().map(|j| j.name.clone()).collect();
        let actuated_index = |what: String, name: &str| {
            actuated_names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| ControlError::Unknown {
                    what,
                    kind: "actuated joint",
                    name: name.to_string(),
                    allowed: actuated_names.join(", "),
                })
        };

        let passive_damping = names
            .iter()
            .map(|n| {
                body_of(n).map_or(Ok(0.0), |b| {
                    Check::range(
                        &format!("body '{}': damping_Nms_per_rad", b.name),
                        b.damping_nms_per_rad,
                        0.0,
                        100.0,
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let initial_rad = names
            .iter()
            .map(|n| {
                body_of(n).map_or(Ok(0.0), |b| {
                    let [lo, hi] = b.range_rad.unwrap_or([-2.0 * PI, 2.0 * PI]);
                    Check::range(
                        &format!("body '{}': initial_rad (within its range_rad)", b.name),
                        b.initial_rad,
                        lo,
                        hi,
                    )
                })
            })
            .collect::<Result<Vec<_>, _>>()?;

        let mut faults = Vec::new();
        for f in &self.faults {
            let at_s = Check::range("fault.at_s", f.at_s, 0.0, 3600.0)?;
            faults.push(match f.kind {
                FaultKind::ControllerStall => Fault::ControllerStall { at_s },
                FaultKind::MotorSeizure => {
                    let name = f.joint.as_deref().ok_or_else(|| {
                        ControlError::invalid("fault.joint", "missing", "the seized joint's name")
                    })?;
                    Fault::MotorSeizure {
                        joint: actuated_index("fault".into(), name)?,
                        at_s,
                    }
                }
            });
        }
        let simulator = Simulator::new(SimulatorSpec {
            model,
            reduction,
            joints,
            passive_damping,
            control_rate_hz: rate,
            mode: c.mode,
            velocity_filter_hz: Check::positive(
                "control.velocity_filter_Hz",
                c.velocity_filter_hz,
                0.5 * rate,
            )?,
            gravity_compensation: c.gravity_compensation,
            gravity_compensation_scale: Check::range(
                "control.gravity_compensation_scale",
                c.gravity_compensation_scale,
                0.0,
                2.0,
            )?,
            watchdog_timeout_s: Check::positive(
                "control.watchdog_timeout_s",
                c.watchdog_timeout_s,
                1.0,
            )?,
            torque_noise_nm: Check::range("control.torque_noise_Nm", c.torque_noise_nm, 0.0, 10.0)?,
            noise_seed: c.noise_seed,
            faults,
            multibody_steps: c.multibody_steps,
            actuator_substeps: c.actuator_substeps,
            support_model,
        })?;
        let (_, _, n_sub) = simulator.integration_steps();
        notes.push(format!(
            "integration: multibody step {:.3} ms ({:.3} ms controller sample; RK4 on the joints' residual from their path), {n_sub} actuator RK4 sub-steps per multibody step (the joints coupled in them)",
            1e3 * simulator.multibody_step_s(),
            1e3 / rate
        ));
        notes.push(format!(
            "model: {} tree joints, {} independent ({}), moving mass {:.3} kg",
            simulator.model().dof(),
            m,
            names.join(", "),
            simulator.model().total_mass_kg()
        ));

        // Experiments.
        let actuated_initial: Vec<f64> = simulator
            .joints()
            .iter()
            .map(|j| initial_rad[j.coordinate])
            .collect();
        let mut experiments = Vec::new();
        if self.experiments.len() > MAX_EXPERIMENTS {
            return Err(ControlError::invalid(
                "[[experiment]]",
                format!("{} tables", self.experiments.len()),
                format!(
                    "at most {MAX_EXPERIMENTS} experiments per scenario (each keeps its whole log)"
                ),
            ));
        }
        for (k, e) in self.experiments.iter().enumerate() {
            let what = |k: &str| format!("experiment '{}': {k}", e.name);
            if e.name.trim().is_empty() {
                return Err(ControlError::invalid(
                    format!("experiment {}: name", k + 1),
                    "\"\" (empty)",
                    "a non-empty name",
                ));
            }
            if self.experiments[..k].iter().any(|x| x.name == e.name) {
                return Err(ControlError::invalid(
                    what("name"),
                    "given twice",
                    "one [[experiment]] per name (--experiment NAME picks one)",
                ));
            }
            let mut amplitudes = vec![0.0; actuated_names.len()];
            let mut periods = vec![1.0; actuated_names.len()];
            for (name, a) in &e.amplitude_rad {
                amplitudes[actuated_index(what("amplitude_rad"), name)?] = Check::range(
                    &what(&format!("amplitude_rad.{name}")),
                    *a,
                    -2.0 * PI,
                    2.0 * PI,
                )?;
            }
            for (name, t) in &e.ramp_period_s {
                periods[actuated_index(what("ramp_period_s"), name)?] =
                    Check::range(&what(&format!("ramp_period_s.{name}")), *t, 0.01, 60.0)?;
            }
            for (name, _) in e.amplitude_rad.iter().filter(|(_, a)| **a != 0.0) {
                if !e.ramp_period_s.contains_key(name) {
                    return Err(ControlError::invalid(
                        what(&format!("ramp_period_s.{name}")),
                        "missing",
                        "a ramp period for every joint with an amplitude",
                    ));
                }
            }
            let schedule = CycloidSchedule::sequential(
                actuated_initial.clone(),
                &amplitudes,
                &periods,
                Check::range(&what("settle_s"), e.settle_s, 0.0, 60.0)?,
                Check::positive(&what("hold_s"), e.hold_s, 60.0)?,
            )?;
            simulator.check_run(
                schedule.duration_s,
                &what("duration (settle_s + ramps + holds)"),
            )?;
            experiments.push(Experiment {
                name: e.name.clone(),
                schedule,
            });
        }
        let bandwidth = match &self.bandwidth {
            None => None,
            Some(b) => {
                let joint = actuated_index("bandwidth.joint".into(), &b.joint)?;
                for a in &b.amplitudes_nm {
                    Check::positive("bandwidth.amplitudes_Nm", *a, MAX_BENCH_AMPLITUDE_NM)?;
                }
                let settings = PrbsSettings {
                    order: b.prbs_order,
                    periods: b.periods,
                    transient_periods: b.transient_periods,
                    sample_rate_hz: rate,
                    max_frequency_hz: Check::positive(
                        "bandwidth.max_frequency_Hz",
                        b.max_frequency_hz.unwrap_or(0.5 * rate),
                        0.5 * rate,
                    )?,
                };
                settings.validate()?;
                Check::range("bandwidth.periods", b.periods as f64, 1.0, 100.0)?;
                Check::range(
                    "bandwidth.transient_periods",
                    b.transient_periods as f64,
                    0.0,
                    100.0,
                )?;
                let j = &simulator.joints()[joint];
                let h = 1.0 / rate;
                let per_sample = super::sim::actuator_substeps_for(
                    j.actuator.fastest_mode_rad_per_s(),
                    h,
                    &j.name,
                )?;
                check_bench_work(
                    "bandwidth.prbs_order, periods, transient_periods, amplitudes_Nm",
                    &settings,
                    per_sample,
                    b.amplitudes_nm.len(),
                )?;
                Some(BandwidthPlan {
                    joint,
                    settings,
                    amplitudes_nm: b.amplitudes_nm.clone(),
                    noise_nm: Check::range(
                        "bandwidth.torque_noise_Nm",
                        b.torque_noise_nm,
                        0.0,
                        10.0,
                    )?,
                    substeps_per_sample: per_sample,
                })
            }
        };
        let gravity_check = match &self.gravity_check {
            None => None,
            Some(g) => {
                if g.poses.len() > MAX_GRAVITY_POSES {
                    return Err(ControlError::invalid(
                        "gravity_check.poses",
                        format!("{} poses", g.poses.len()),
                        format!("at most {MAX_GRAVITY_POSES}"),
                    ));
                }
                let mut poses = Vec::new();
                for pose in &g.poses {
                    let mut q = initial_rad.clone();
                    for (name, v) in pose {
                        let r = names.iter().position(|n| n == name).ok_or_else(|| {
                            ControlError::Unknown {
                                what: "gravity_check.poses".into(),
                                kind: "independent joint",
                                name: name.clone(),
                                allowed: names.join(", "),
                            }
                        })?;
                        let [lo, hi] = body_of(name)
                            .and_then(|b| b.range_rad)
                            .unwrap_or([-2.0 * PI, 2.0 * PI]);
                        q[r] = Check::range(
                            &format!("gravity_check.poses.{name} (within its range_rad)"),
                            *v,
                            lo,
                            hi,
                        )?;
                    }
                    poses.push(q);
                }
                let hold = Check::positive("gravity_check.hold_s", g.hold_s, 60.0)?;
                simulator.check_run(hold, "gravity_check.hold_s")?;
                Some((poses, hold))
            }
        };
        Ok(Scenario {
            name: self.name.clone(),
            simulator,
            initial_rad,
            experiments,
            bandwidth,
            gravity_check,
            weight_support,
            notes,
        })
    }
}

/// The torque loop of an actuator and the unit steady state of its estimated plant.
fn build_torque_loop(
    actuator: &Actuator,
    tc: &TorqueControllerConfig,
    rate: f64,
    prefix: &str,
) -> Result<(TorqueLoop, Option<Vec<f64>>), ControlError> {
    let key = |k: &str| format!("{prefix}.{k}");
    let params = LeadLagParams {
        gain: Check::positive(&key("gain_per_Nm"), tc.gain_per_nm, 100.0)?,
        lag_time_constant_s: Check::range(
            &key("lag_time_constant_s"),
            tc.lag_time_constant_s,
            1e-5,
            10.0,
        )?,
        lead_time_constant_s: Check::range(
            &key("lead_time_constant_s"),
            tc.lead_time_constant_s,
            1e-5,
            10.0,
        )?,
        alpha: tc.lead_alpha,
    };
    params
        .validate()
        .map_err(|e| ControlError::invalid(key(e.name), e.value, e.allowed))?;
    let mut unit = None;
    let smith = if tc.smith_predictor {
        let plant: ContinuousSs = match &tc.estimated_plant {
            None => actuator.blocked_linear_model(),
            Some(EstimatedPlantConfig::Named(n)) if n == "linearised" || n == "linearized" => {
                actuator.blocked_linear_model()
            }
            Some(EstimatedPlantConfig::Named(n)) => {
                return Err(ControlError::invalid(
                    key("estimated_plant"),
                    n,
                    "\"linearised\" or { numerator = [...], denominator = [...] } (descending powers of s, torque per command unit)",
                ))
            }
            Some(EstimatedPlantConfig::TransferFunction {
                numerator,
                denominator,
            }) => ContinuousSs::from_transfer_function(numerator, denominator)?,
        };
        let scale = Check::range(
            &key("estimated_plant_gain_scale"),
            tc.estimated_plant_gain_scale,
            0.1,
            10.0,
        )?;
        let mut discrete = plant.zoh(1.0 / rate);
        discrete.scale_output(scale);
        unit = plant
            .unit_steady_state()
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .map(|x| x.iter().copied().collect());
        let delay = Check::range(
            &key("estimated_delay_s"),
            tc.estimated_delay_s.unwrap_or(actuator.delay_s),
            0.0,
            MAX_DELAY_S,
        )?;
        Some(SmithPredictor::new(
            discrete,
            delay,
            // From 0.1 Hz: a lower cut-off makes the discrete Butterworth degenerate (its
            // poles round to 1 and the loop diverges).
            Check::range(
                &key("disturbance_filter_Hz"),
                tc.disturbance_filter_hz,
                0.1,
                0.5 * rate,
            )?,
            rate,
        )?)
    } else {
        None
    };
    let l = TorqueLoop::new(params, rate, smith, actuator.command_limit())?;
    Ok((l, unit))
}

impl Scenario {
    /// Runs experiment `index` from rest at the initial pose.
    pub fn run_experiment(
        &self,
        index: usize,
        record_every: usize,
    ) -> Result<ExperimentRun, ControlError> {
        let e = &self.experiments[index];
        let sim = &self.simulator;
        let mut st = sim.new_state();
        sim.reset(&mut st, &self.initial_rad)?;
        let mut log = SimulationLog::for_run(sim, e.schedule.duration_s, record_every);
        let mut source = e.schedule.clone();
        let outcome = sim.run(&mut st, &mut source, e.schedule.duration_s, Some(&mut log));
        if let Some(SafetyTrip {
            time_s,
            cause: TripCause::NumericalFailure { message },
            ..
        }) = &outcome.trip
        {
            return Err(ControlError::Diverged {
                experiment: e.name.clone(),
                time_s: *time_s,
                message: message.clone(),
            });
        }
        let (moves, metrics) = tracking_metrics(&log, &e.schedule, MetricSettings::default());
        Ok(ExperimentRun {
            name: e.name.clone(),
            log,
            outcome,
            moves,
            metrics,
        })
    }

    /// The blocked-output torque bench of the bandwidth joint (or of `joint`).
    pub fn torque_bench(&self, joint: usize, noise_nm: f64) -> Result<TorqueBench, ControlError> {
        let j = &self.simulator.joints()[joint];
        TorqueBench::new(
            j.actuator.clone(),
            j.torque_loop.clone(),
            self.simulator.control_rate_hz(),
            noise_nm,
            0x5EED,
        )
    }
}
