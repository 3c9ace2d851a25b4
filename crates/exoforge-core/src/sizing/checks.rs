//! Every check of one motor + gearbox combination against one joint's demand, sample by sample.
//!
//! Drivetrain model (N ratio, η efficiency, J = J_rotor + J_gear,input at the motor shaft):
//!
//! ```text
//! τ_m = τ/(N·η) + J·N·q̈   when the motor drives the joint (τ·q̇ ≥ 0, holding included)
//! τ_m = τ·η/N  + J·N·q̈   when the joint back-drives the motor (τ·q̇ < 0)
//! ω_m = N·q̇
//! ```
//!
//! The rotor's inertia is counted here, on the motor side, and **not** as joint armature in the
//! multibody model (it would be counted twice); the gearbox output torque is the joint demand τ.
//!
//! The torque–speed envelope at the supply voltage U is the line from the stall torque
//! T_s(U) = T_s·U/U_n to the no-load speed ω₀(U) = ω₀·U/U_n: the voltage a point needs is
//! U·(τ_m/T_s(U) + ω_m/ω₀(U)) (signed: braking points need less), so every sample must satisfy
//! |τ_m/T_s(U) + ω_m/ω₀(U)| ≤ 1 (friction and no-load current neglected). Where the catalog lacks
//! the stall torque it is k_t·U/R, else (conservatively) the peak torque; where it lacks the
//! no-load speed, U/k_t.
//!
//! Winding temperature (maxon's steady-state formula with copper's α = 0.0039 /K, R at 25 °C):
//! T_w = (T_a + k·(1 − α·T₂₅)) / (1 − α·k), k = (R_th,wh + R_th,ha)·R·I², I = τ_m,rms/k_t; a
//! denominator ≤ 0 is thermal runaway.
//!
//! Gearbox (Harmonic Drive's selection rules): average load torque T_av = (Σ|n|t|T|³/Σ|n|t)^⅓ ≤
//! the limit for average torque; peak ≤ the limit for repeated peak torque; impact torque =
//! impact factor × peak ≤ the momentary peak limit; N·max|q̇| ≤ the maximum input speed;
//! N·mean|q̇| ≤ the limit for average input speed; L10 = L10,rated·(T_rated/T_av)³·(n_rated/n_av)
//! ≥ the required hours (an L50 rating is converted with L10 = L50/5, Harmonic Drive's ratio).

use super::profile::{JointProfile, Requirements};
use super::{check_range, SizingError};
use serde::{Deserialize, Serialize};

/// Temperature coefficient of copper's resistance (1/K).
pub const ALPHA_COPPER_PER_K: f64 = 0.0039;
/// The temperature terminal resistances are given at (K).
pub const T_25C_K: f64 = 298.15;
/// 0 °C (K).
const T_0C_K: f64 = 273.15;
/// L50 / L10 of Harmonic Drive's rated lives.
pub const L50_OVER_L10: f64 = 5.0;

/// What a rated life means.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LifeConvention {
    /// 90 % of the units reach it.
    L10,
    /// The average (median) life.
    L50,
}

/// A motor as the sizing sees it. For a geared actuator with an integrated gear the figures are
/// at its output (torques, speeds, k_t·N_int, J·N_int²) and `needs_gearbox` is false.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct MotorSpec {
    /// The part's catalog key.
    pub key: String,
    /// Motor kind as the catalog names it (`brushless`, `brushed`, `frameless`,
    /// `quasi-direct-drive`); for the record, no check reads it.
    pub kind: String,
    /// Nominal voltage U_n (V): the voltage the stall torque and no-load speed are given at.
    pub nominal_voltage_v: Option<f64>,
    /// No-load speed ω₀ at the nominal voltage (rad/s).
    pub no_load_speed_radps: Option<f64>,
    /// Max. continuous torque (nominal, else continuous stall torque).
    pub continuous_torque_nm: Option<f64>,
    /// Stall torque T_s at the nominal voltage (N·m).
    pub stall_torque_nm: Option<f64>,
    /// Rated peak (momentary) torque.
    pub peak_torque_nm: Option<f64>,
    /// Maximum permissible (mechanical) speed.
    pub max_speed_radps: Option<f64>,
    /// Torque constant k_t (N·m/A); also taken as the back-EMF constant (V·s/rad).
    pub torque_constant_nm_per_a: Option<f64>,
    /// Terminal resistance R at 25 °C (Ω, phase to phase).
    pub terminal_resistance_ohm: Option<f64>,
    /// Rotor moment of inertia J_rotor (kg·m²).
    pub rotor_inertia_kgm2: Option<f64>,
    /// Thermal resistance winding–housing R_th,wh (K/W).
    pub thermal_resistance_winding_housing_k_per_w: Option<f64>,
    /// Thermal resistance housing–ambient R_th,ha (K/W).
    pub thermal_resistance_housing_ambient_k_per_w: Option<f64>,
    /// Maximum permissible winding temperature (K).
    pub max_winding_temperature_k: Option<f64>,
    /// Mass (kg).
    pub mass_kg: Option<f64>,
    /// Price in `currency`, as printed.
    pub price: Option<f64>,
    /// ISO 4217 code of the price.
    pub currency: Option<String>,
    /// False for an actuator with an integrated gear (evaluated without an external gearbox).
    pub needs_gearbox: bool,
}

/// A gearbox as the sizing sees it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GearboxSpec {
    /// The part's catalog key.
    pub key: String,
    /// Gearbox kind as the catalog names it (`strain-wave`, `planetary`, `cycloidal`); for the
    /// record, no check reads it.
    pub kind: String,
    /// Input speed / output speed, ≥ 1.
    pub ratio: f64,
    /// Fraction; `None`: [`Settings::default_gear_efficiency`] is assumed.
    pub efficiency: Option<f64>,
    /// Limit for the average load torque T_av (N·m).
    pub average_torque_limit_nm: Option<f64>,
    /// Limit for repeated peak torque, start and stop (N·m).
    pub repeated_peak_torque_nm: Option<f64>,
    /// Limit for momentary peak torque, collision or emergency stop (N·m).
    pub momentary_peak_torque_nm: Option<f64>,
    /// Maximum input speed (rad/s).
    pub max_input_speed_radps: Option<f64>,
    /// Limit for the average input speed (rad/s).
    pub average_input_speed_radps: Option<f64>,
    /// Moment of inertia at the input J_gear,in (kg·m²); `None` is treated like a missing rotor
    /// inertia ([`Settings::rotor_inertia_policy`]: rejected, or taken as 0 and flagged).
    pub input_inertia_kgm2: Option<f64>,
    /// Rated output torque T_rated (N·m): the torque of the rated life, and the limit for
    /// average torque where that is missing.
    pub rated_torque_nm: Option<f64>,
    /// Input speed n_rated of the rated life (rad/s).
    pub rated_input_speed_radps: Option<f64>,
    /// Rated life at the rated torque and input speed (h), as `life_convention` defines it.
    pub rated_life_h: Option<f64>,
    /// What `rated_life_h` means; `None` is taken as L10.
    pub life_convention: Option<LifeConvention>,
    /// The rated life is an assumption of the caller, not the part's datasheet.
    pub life_assumed: bool,
    /// Mass (kg).
    pub mass_kg: Option<f64>,
    /// Price in `currency`, as printed.
    pub price: Option<f64>,
    /// ISO 4217 code of the price.
    pub currency: Option<String>,
}

/// What to do with a motor whose rotor inertia is unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RotorInertiaPolicy {
    /// Reject it: J·N·q̈ cannot be computed (default; the honest choice).
    Reject,
    /// Take J_rotor = 0 (optimistic), flagged in the check.
    Ignore,
}

/// Drive-wide settings of the checks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Settings {
    /// Supply (DC bus) voltage (V).
    pub supply_voltage_v: f64,
    /// The driver's peak current limit (A).
    pub driver_current_limit_a: f64,
    /// Fraction of the stall torque allowed as peak motor torque, (0, 1].
    pub stall_torque_fraction: f64,
    /// Ambient temperature (K).
    pub ambient_temperature_k: f64,
    /// Impact (fall, collision) torque at the output = this × the cycle's peak torque.
    pub impact_factor: f64,
    /// Required gearbox life, L10 (h), > 0.
    pub required_life_l10_h: f64,
    /// Gear efficiency where the catalog gives none (fraction).
    pub default_gear_efficiency: f64,
    /// What to do with a motor whose rotor inertia is unknown (default: reject it).
    pub rotor_inertia_policy: RotorInertiaPolicy,
    /// Housing, bearings, fasteners added to motor + gearbox mass (kg).
    pub housing_mass_kg: f64,
    /// Largest reflected drive inertia (J_rotor + J_gear,in)·N² as a multiple of the limb's own
    /// inertia about the joint (transparency: what the wearer back-drives). Default 1: the
    /// drive at most doubles the inertia the wearer swings, so the limb's pendulum frequency
    /// (∝ 1/√I) falls by at most 1/√2 ≈ 29 % — beyond that the wearer must work against the
    /// device in every swing, and an impact reaches the joint through a drive heavier than the
    /// limb (docs/design.md).
    pub max_reflected_inertia_ratio: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            supply_voltage_v: 48.0,
            driver_current_limit_a: 20.0,
            stall_torque_fraction: 0.7,
            ambient_temperature_k: 298.15,
            impact_factor: 1.5,
            required_life_l10_h: 2500.0,
            default_gear_efficiency: 0.7,
            rotor_inertia_policy: RotorInertiaPolicy::Reject,
            housing_mass_kg: 0.0,
            max_reflected_inertia_ratio: 1.0,
        }
    }
}

impl Settings {
    /// Every setting within its allowed range and finite, else the first that is not, as
    /// [`SizingError::OutOfRange`] with the field's input key (`supply_voltage_V`, …).
    pub fn validate(&self) -> Result<(), SizingError> {
        let w = "drive settings";
        let s = self;
        check_range(
            w,
            "supply_voltage_V",
            s.supply_voltage_v,
            s.supply_voltage_v > 0.0 && s.supply_voltage_v <= 1000.0,
            "(0, 1000] V",
        )?;
        check_range(
            w,
            "driver_current_limit_A",
            s.driver_current_limit_a,
            s.driver_current_limit_a > 0.0 && s.driver_current_limit_a <= 1000.0,
            "(0, 1000] A",
        )?;
        check_range(
            w,
            "peak_torque_fraction_of_stall",
            s.stall_torque_fraction,
            s.stall_torque_fraction > 0.0 && s.stall_torque_fraction <= 1.0,
            "(0, 1]",
        )?;
        check_range(
            w,
            "ambient_temperature_degC",
            s.ambient_temperature_k - T_0C_K,
            (173.15..=373.15).contains(&s.ambient_temperature_k),
            "−100 to 100",
        )?;
        check_range(
            w,
            "impact_factor",
            s.impact_factor,
            (1.0..=20.0).contains(&s.impact_factor),
            "1 to 20",
        )?;
        check_range(
            w,
            "required_life_L10_h",
            s.required_life_l10_h,
            s.required_life_l10_h > 0.0 && s.required_life_l10_h <= 1e7,
            "(0, 1e7] h: a life of 0 h requires nothing",
        )?;
        check_range(
            w,
            "default_gear_efficiency",
            s.default_gear_efficiency,
            s.default_gear_efficiency > 0.0 && s.default_gear_efficiency <= 1.0,
            "(0, 1]",
        )?;
        check_range(
            w,
            "housing_mass_kg",
            s.housing_mass_kg,
            (0.0..=50.0).contains(&s.housing_mass_kg),
            "0 to 50 kg",
        )?;
        check_range(
            w,
            "max_reflected_inertia_ratio",
            s.max_reflected_inertia_ratio,
            s.max_reflected_inertia_ratio > 0.0 && s.max_reflected_inertia_ratio <= 1000.0,
            "(0, 1000] × the limb's own inertia about the joint",
        )
    }
}

/// Every check, in report order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CheckId {
    /// Reflected drive inertia (J_rotor + J_gear,in)·N² at the joint (kg·m²) ≤
    /// [`Settings::max_reflected_inertia_ratio`] × the limb's own inertia about the joint;
    /// reported without a limit when no limb inertia is given or the drive goes slack in swing.
    /// Catalog: `rotor_inertia_kgm2` and the gearbox's `input_inertia_kgm2` (required under
    /// [`RotorInertiaPolicy::Reject`]).
    RotorInertia,
    /// RMS motor torque over the cycle (N·m) ≤ the max. continuous torque
    /// (`nominal_torque_Nm`, else `continuous_stall_torque_Nm`; required).
    MotorRmsTorque,
    /// Peak motor torque max |τ_m| (N·m) ≤ the smaller of [`Settings::stall_torque_fraction`] ×
    /// catalog `stall_torque_Nm` and the rated `peak_torque_Nm` (either alone where the other
    /// is missing; one required).
    MotorPeakTorque,
    /// Peak motor torque max |τ_m| (N·m) ≤ [`Settings::driver_current_limit_a`] × k_t
    /// (catalog `torque_constant_Nm_per_A`; not checked without it).
    DriverCurrentLimit,
    /// Voltage needed over the supply voltage, max |τ_m/T_s(U) + ω_m/ω₀(U)| (V/V), ≤ 1: the
    /// stall-torque–no-load-speed line scaled to the supply voltage (`nominal_voltage_V` with
    /// `stall_torque_Nm` and `no_load_speed_radps`, else k_t·U/R and U/k_t; required).
    TorqueSpeedEnvelope,
    /// Peak motor speed N·max |q̇| (rad/s) ≤ the maximum permissible speed
    /// (`max_speed_radps`; not checked without it).
    MotorMaxSpeed,
    /// Steady winding temperature at the RMS current τ_m,rms/k_t (K; maxon's formula with
    /// copper's α, [`winding_temperature_k`]) ≤ `max_winding_temperature_K`; thermal runaway
    /// fails. Not checked without k_t, R, both thermal resistances and the maximum.
    WindingTemperature,
    /// Motor torque holding the static posture |τ_h|/(N·η) (N·m) ≤ the max. continuous torque
    /// (required, as for [`CheckId::MotorRmsTorque`]).
    HoldTorque,
    /// Steady winding temperature at the holding current |τ_h|/(N·η·k_t) (K) ≤
    /// `max_winding_temperature_K` (figures as for [`CheckId::WindingTemperature`]).
    HoldWindingTemperature,
    /// Motor + gearbox + housing mass (kg): known, no limit (`mass_kg` of each part required:
    /// the mass-feedback loop needs it).
    Mass,
    /// Harmonic Drive's average load torque T_av, the cube mean of the output torque (N·m) ≤
    /// `average_torque_limit_Nm`, else `rated_torque_Nm` (required).
    GearAverageTorque,
    /// Peak output torque max |τ| (N·m) ≤ `repeated_peak_torque_Nm` (required).
    GearRepeatedPeakTorque,
    /// Impact torque [`Settings::impact_factor`] × peak output torque (N·m) ≤ catalog
    /// `momentary_peak_torque_Nm` (not checked without it).
    GearMomentaryPeakTorque,
    /// Peak input speed N·max |q̇| (rad/s) ≤ `max_input_speed_radps` (not checked without it).
    GearMaxInputSpeed,
    /// Mean input speed N·mean |q̇| (rad/s) ≤ `average_input_speed_radps` (not checked without
    /// it).
    GearAverageInputSpeed,
    /// L10 life by Harmonic Drive's cube law, L10 = L10,rated·(T_rated/T_av)³·(n_rated/n_av)
    /// with n_av = N·mean |q̇| (h; an L50 rating ÷ 5; 10¹² h cap) ≥
    /// [`Settings::required_life_l10_h`].
    /// Not checked without `rated_life_s`, `rated_torque_Nm` and `rated_input_speed_radps`.
    GearLife,
}

/// Number of checks (the length of [`CheckId::ALL`]).
pub const CHECK_COUNT: usize = 16;

/// Serialised as its [`CheckId::name`] (one spelling in the JSON and the tables).
impl Serialize for CheckId {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl CheckId {
    /// Every check in report order; `id as usize` is its index.
    pub const ALL: [CheckId; CHECK_COUNT] = [
        CheckId::RotorInertia,
        CheckId::MotorRmsTorque,
        CheckId::MotorPeakTorque,
        CheckId::DriverCurrentLimit,
        CheckId::TorqueSpeedEnvelope,
        CheckId::MotorMaxSpeed,
        CheckId::WindingTemperature,
        CheckId::HoldTorque,
        CheckId::HoldWindingTemperature,
        CheckId::Mass,
        CheckId::GearAverageTorque,
        CheckId::GearRepeatedPeakTorque,
        CheckId::GearMomentaryPeakTorque,
        CheckId::GearMaxInputSpeed,
        CheckId::GearAverageInputSpeed,
        CheckId::GearLife,
    ];

    /// The check's name in reports, error messages and JSON (`motor-rms-torque`, …).
    pub const fn name(self) -> &'static str {
        match self {
            CheckId::RotorInertia => "rotor-inertia",
            CheckId::MotorRmsTorque => "motor-rms-torque",
            CheckId::MotorPeakTorque => "motor-peak-torque",
            CheckId::DriverCurrentLimit => "driver-current-limit",
            CheckId::TorqueSpeedEnvelope => "torque-speed-envelope",
            CheckId::MotorMaxSpeed => "motor-max-speed",
            CheckId::WindingTemperature => "winding-temperature",
            CheckId::HoldTorque => "hold-torque",
            CheckId::HoldWindingTemperature => "hold-winding-temperature",
            CheckId::Mass => "mass",
            CheckId::GearAverageTorque => "gear-average-torque",
            CheckId::GearRepeatedPeakTorque => "gear-repeated-peak-torque",
            CheckId::GearMomentaryPeakTorque => "gear-momentary-peak-torque",
            CheckId::GearMaxInputSpeed => "gear-max-input-speed",
            CheckId::GearAverageInputSpeed => "gear-average-input-speed",
            CheckId::GearLife => "gear-life-L10",
        }
    }

    /// What is compared with what.
    pub fn doc(self) -> &'static str {
        match self {
            CheckId::RotorInertia => "reflected inertia (J_rotor + J_gear,in)·N² at the joint ≤ max_reflected_inertia_ratio × the limb's own inertia about the joint (transparency); known?",
            CheckId::MotorRmsTorque => "RMS motor torque over the cycle ≤ max. continuous (nominal) torque",
            CheckId::MotorPeakTorque => "peak motor torque ≤ fraction × stall torque (and ≤ rated peak torque)",
            CheckId::DriverCurrentLimit => "peak motor torque ≤ driver current limit × k_t",
            CheckId::TorqueSpeedEnvelope => "needed voltage / supply voltage at every (τ_m, ω_m) ≤ 1 (stall-torque–no-load-speed line at the supply voltage)",
            CheckId::MotorMaxSpeed => "peak motor speed ≤ maximum permissible speed",
            CheckId::WindingTemperature => "steady winding temperature from the RMS current ≤ maximum",
            CheckId::HoldTorque => "motor torque holding the static posture ≤ max. continuous torque",
            CheckId::HoldWindingTemperature => "winding temperature holding the static posture ≤ maximum",
            CheckId::Mass => "motor + gearbox (+ housing) mass: known?",
            CheckId::GearAverageTorque => "cube-mean output torque (Harmonic Drive T_av) ≤ limit for average torque",
            CheckId::GearRepeatedPeakTorque => "peak output torque ≤ limit for repeated peak torque",
            CheckId::GearMomentaryPeakTorque => "impact torque (impact factor × peak) ≤ momentary peak limit",
            CheckId::GearMaxInputSpeed => "peak input speed ≤ maximum input speed",
            CheckId::GearAverageInputSpeed => "mean input speed ≤ limit for average input speed",
            CheckId::GearLife => "L10 life at T_av and the mean input speed ≥ required hours",
        }
    }

    /// A check of the motor alone (what the ratio study judges through an ideal gear), as
    /// opposed to the combination's mass and the gearbox's checks.
    pub const fn is_motor(self) -> bool {
        use CheckId::*;
        match self {
            RotorInertia
            | MotorRmsTorque
            | MotorPeakTorque
            | DriverCurrentLimit
            | TorqueSpeedEnvelope
            | MotorMaxSpeed
            | WindingTemperature
            | HoldTorque
            | HoldWindingTemperature => true,
            Mass
            | GearAverageTorque
            | GearRepeatedPeakTorque
            | GearMomentaryPeakTorque
            | GearMaxInputSpeed
            | GearAverageInputSpeed
            | GearLife => false,
        }
    }

    /// The unit of the check's value and limit.
    pub const fn unit(self) -> &'static str {
        match self {
            CheckId::RotorInertia => "kg·m²",
            CheckId::MotorMaxSpeed
            | CheckId::GearMaxInputSpeed
            | CheckId::GearAverageInputSpeed => "rad/s",
            CheckId::TorqueSpeedEnvelope => "V/V",
            CheckId::WindingTemperature | CheckId::HoldWindingTemperature => "K",
            CheckId::Mass => "kg",
            CheckId::GearLife => "h",
            _ => "N·m",
        }
    }
}

/// The outcome of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckStatus {
    /// The value is within its limit.
    Pass,
    /// The value exceeds its limit (or the winding runs away thermally): rejected.
    Fail,
    /// The catalog lacks a figure this (optional) check needs: not checked, not rejected.
    NotChecked,
    /// The catalog lacks a figure this check needs and the candidate cannot be judged without
    /// it: rejected.
    MissingData,
    /// Does not apply (no external gearbox).
    NotApplicable,
}

/// One check: value, limit, margin, unit, status; `missing` names the catalog fields it lacks,
/// `note` any assumption it made.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Which check.
    pub id: CheckId,
    /// `id`'s [`CheckId::name`].
    pub name: &'static str,
    /// The figure checked, in `unit` (`None` where it could not be computed).
    pub value: Option<f64>,
    /// The limit it is compared with, in `unit` (`None`: no limit).
    pub limit: Option<f64>,
    /// Fraction of the limit left ([the conventions](super)): (limit − value)/limit, for the
    /// life (value − limit)/limit, for temperatures of the allowed rise over ambient; −∞ on
    /// thermal runaway.
    pub margin: Option<f64>,
    /// Unit of `value` and `limit` ([`CheckId::unit`]).
    pub unit: &'static str,
    /// The outcome.
    pub status: CheckStatus,
    /// The catalog fields it lacks (column names; empty if none).
    pub missing: &'static str,
    /// Any assumption it made or why it has no limit (empty if none).
    pub note: &'static str,
}

/// Every check blank, in [`CheckId::ALL`] order (built at compile time: an evaluation starts
/// from a copy).
pub(crate) const BLANK_CHECKS: [Check; CHECK_COUNT] = {
    let mut out = [Check::blank(CheckId::RotorInertia); CHECK_COUNT];
    let mut k = 0;
    while k < CHECK_COUNT {
        out[k] = Check::blank(CheckId::ALL[k]);
        k += 1;
    }
    out
};

impl Check {
    /// A check that did not apply (yet): the starting point of every evaluation.
    pub(crate) const fn blank(id: CheckId) -> Self {
        Check {
            id,
            name: id.name(),
            value: None,
            limit: None,
            margin: None,
            unit: id.unit(),
            status: CheckStatus::NotApplicable,
            missing: "",
            note: "",
        }
    }

    /// Rejects the candidate.
    pub fn rejects(&self) -> bool {
        matches!(self.status, CheckStatus::Fail | CheckStatus::MissingData)
    }
}

/// value ≤ limit.
fn upper(id: CheckId, value: f64, limit: f64) -> Check {
    let margin = (limit - value) / limit;
    Check {
        value: Some(value),
        limit: Some(limit),
        margin: Some(margin),
        status: if value <= limit {
            CheckStatus::Pass
        } else {
            CheckStatus::Fail
        },
        ..Check::blank(id)
    }
}

/// Temperature ≤ limit; margin = share of the allowed rise over ambient left.
fn temperature(id: CheckId, value: Option<f64>, limit: f64, ambient: f64) -> Check {
    match value {
        // A limit at or below ambient leaves no rise: any loss fails it.
        Some(t) => Check {
            margin: Some(if limit > ambient {
                (limit - t) / (limit - ambient)
            } else if t <= limit {
                0.0
            } else {
                f64::NEG_INFINITY
            }),
            ..upper(id, t, limit)
        },
        None => Check {
            limit: Some(limit),
            margin: Some(f64::NEG_INFINITY),
            status: CheckStatus::Fail,
            note: "thermal runaway: the copper losses grow faster than the heat flows away",
            ..Check::blank(id)
        },
    }
}

fn missing(id: CheckId, fields: &'static str, required: bool) -> Check {
    Check {
        status: if required {
            CheckStatus::MissingData
        } else {
            CheckStatus::NotChecked
        },
        missing: fields,
        ..Check::blank(id)
    }
}

/// Steady winding temperature (K) at RMS current `i` (A), `None` on thermal runaway.
pub fn winding_temperature_k(
    i_a: f64,
    r25_ohm: f64,
    rth_k_per_w: f64,
    ambient_k: f64,
) -> Option<f64> {
    let k = rth_k_per_w * r25_ohm * i_a * i_a;
    let den = 1.0 - ALPHA_COPPER_PER_K * k;
    (den > 0.0).then(|| (ambient_k + k * (1.0 - ALPHA_COPPER_PER_K * T_25C_K)) / den)
}

/// The checks of one candidate, in [`CheckId::ALL`] order (fixed size: no allocation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Evaluation {
    /// Every check, at index `id as usize`.
    pub checks: [Check; CHECK_COUNT],
    /// External ratio (1 without a gearbox).
    pub ratio: f64,
    /// Efficiency used.
    pub efficiency: f64,
    /// The gearbox gives no efficiency: [`Settings::default_gear_efficiency`] was used.
    pub efficiency_assumed: bool,
    /// (J_rotor + J_gear,in)·N² at the joint (kg·m²), if known.
    pub reflected_inertia_kgm2: Option<f64>,
    /// Motor + gearbox + housing mass (kg); `None` if a part's mass is unknown.
    pub mass_kg: Option<f64>,
    /// Motor + gearbox price where both are known (and in one currency).
    pub price: Option<f64>,
    /// RMS motor torque over the cycle, √(Σ wᵢ τ_m,i² / Σ wᵢ) (N·m).
    pub rms_motor_torque_nm: f64,
    /// Peak motor torque max |τ_m| over the samples (N·m).
    pub peak_motor_torque_nm: f64,
    /// Peak motor speed N·max |q̇| (rad/s).
    pub peak_motor_speed_radps: f64,
}

impl Evaluation {
    /// The check `id`.
    pub fn check(&self, id: CheckId) -> &Check {
        &self.checks[id as usize]
    }
    /// No check failed and none lacks required data.
    pub fn passed(&self) -> bool {
        !self.checks.iter().any(Check::rejects)
    }
    /// The smallest margin of the checks that ran (+∞ if none).
    pub fn min_margin(&self) -> f64 {
        self.checks
            .iter()
            .filter(|c| matches!(c.status, CheckStatus::Pass | CheckStatus::Fail))
            .filter_map(|c| c.margin)
            .fold(f64::INFINITY, f64::min)
    }
    /// The check with the smallest margin.
    pub fn limiting(&self) -> Option<&Check> {
        self.checks
            .iter()
            .filter(|c| matches!(c.status, CheckStatus::Pass | CheckStatus::Fail))
            .filter(|c| c.margin.is_some())
            .min_by(|a, b| a.margin.unwrap().total_cmp(&b.margin.unwrap()))
    }
    /// The checks that reject the candidate ([`Check::rejects`]), in [`CheckId::ALL`] order.
    pub fn failed(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| c.rejects())
    }
}

/// Motor-side figures at one ratio (allocation-free pass over the samples).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct MotorSide {
    pub rms_torque_nm: f64,
    pub peak_torque_nm: f64,
    pub peak_speed_radps: f64,
    /// max |τ_m/T_s + ω_m/ω₀| (NaN without an envelope).
    pub envelope: f64,
    pub hold_torque_nm: f64,
}

/// Envelope intercepts at the supply voltage: (T_s(U), ω₀(U), note).
fn envelope(m: &MotorSpec, u: f64) -> Option<(f64, f64, &'static str)> {
    let scale = m.nominal_voltage_v.map(|un| u / un);
    let kt_r = m
        .torque_constant_nm_per_a
        .zip(m.terminal_resistance_ohm)
        .map(|(kt, r)| kt * u / r);
    let mut note = "";
    let ts = match (m.stall_torque_nm, scale, kt_r) {
        (Some(ts), Some(s), _) => ts * s,
        (_, _, Some(ts)) => ts,
        (None, Some(s), None) => {
            note = "stall torque not in the catalog: the envelope runs from the rated peak torque (conservative)";
            m.peak_torque_nm? * s
        }
        _ => return None,
    };
    let w0 = match (m.no_load_speed_radps, scale, m.torque_constant_nm_per_a) {
        (Some(w0), Some(s), _) => w0 * s,
        (_, _, Some(kt)) => u / kt,
        _ => return None,
    };
    Some((ts, w0, note))
}

/// Samples per [`SampleLanes`]: the width of the independent maxima in [`MotorDemand::side`].
const LANES: usize = 4;

/// Four consecutive samples side by side, one per lane, so that the per-sample pass runs as
/// packed arithmetic with its maxima in registers. Past the last sample the lanes are zero: a
/// zero sample adds |0| to maxima that start at 0, so the padding changes nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SampleLanes {
    /// Joint torque where the motor drives it (τq̇ ≥ 0), else 0 (N·m).
    driving_nm: [f64; LANES],
    /// Joint torque where the joint back-drives the motor (τq̇ < 0), else 0 (N·m).
    driven_nm: [f64; LANES],
    acceleration_radps2: [f64; LANES],
    velocity_radps: [f64; LANES],
}

impl SampleLanes {
    /// `samples` (τᵈ, τᵇ, q̈, q̇) four to a lane, the last lane padded with zeros.
    fn pack(samples: impl ExactSizeIterator<Item = [f64; 4]>) -> Vec<SampleLanes> {
        let mut lanes = vec![SampleLanes::default(); samples.len().div_ceil(LANES)];
        for (i, [td, tb, a, v]) in samples.enumerate() {
            let (lane, k) = (&mut lanes[i / LANES], i % LANES);
            lane.driving_nm[k] = td;
            lane.driven_nm[k] = tb;
            lane.acceleration_radps2[k] = a;
            lane.velocity_radps[k] = v;
        }
        lanes
    }
}

/// The samples at which the maxima of [`MotorDemand::side`] can occur. Both maxima are of
/// |u·x| with nonnegative weights u over the points x = (τᵈ, q̈, q̇) of the driving samples —
/// |τ_m| = |d·τᵈ + I·q̈| and |τ_m/T_s + ω_m/ω₀| = |(d/T_s)·τᵈ + (I/T_s)·q̈ + (N/ω₀)·q̇|, every
/// weight ≥ 0 — and of x = (τᵇ, q̈, q̇) over the back-driven ones. max u·x over a set, u ≥ 0, is
/// attained at a point no other point dominates (≥ in every coordinate, > in one: among the
/// maximisers, one undominated by the others is undominated by all), and max −u·x at one
/// dominating none; so only those samples are kept, and the maxima over them are the maxima
/// over all, exactly (the same products of the same numbers). Returns indices in sample order.
fn undominated(points: &[[f64; 3]]) -> Vec<usize> {
    let dominates = |q: &[f64; 3], p: &[f64; 3]| {
        q.iter().zip(p).all(|(a, b)| a >= b) && q.iter().zip(p).any(|(a, b)| a > b)
    };
    (0..points.len())
        .filter(|&i| {
            let p = &points[i];
            !points.iter().any(|q| dominates(q, p)) || !points.iter().any(|q| dominates(p, q))
        })
        .collect()
}

/// What the motor checks need of a joint's demand, prepared once per demand so that each
/// motor × gearbox costs one branch-free pass over the few samples where its maxima can occur.
/// With the driving/back-driven split fixed by the joint (τq̇ ≥ 0 drives the motor), the motor
/// torque is τ_m,i = d·τᵈᵢ + e·τᵇᵢ + I·q̈ᵢ (d = 1/(Nη), e = η/N, I = J·N; τᵈ, τᵇ the driving
/// and back-driven parts of τ, disjoint), so its mean square is a quadratic form in (d, e, I)
/// over six sums, and the peak speed is N·max|q̇|.
#[derive(Clone, Debug, PartialEq)]
pub struct MotorDemand {
    /// Every sample.
    all: Vec<SampleLanes>,
    /// The samples where the maxima can occur for nonnegative weights ([`undominated`]).
    extreme: Vec<SampleLanes>,
    extreme_count: usize,
    /// The samples of largest |τᵈ|, |τᵇ|, |q̈| and |q̇|: the maxima over them bound the
    /// maxima from below ([`MotorDemand::maxima_bounds`]).
    witnesses: SampleLanes,
    /// Per set (driving, back-driven): max |τ| (N·m), max |q̈| (rad/s²), max |q̇| (rad/s).
    set_maxima: [[f64; 3]; 2],
    /// Σw, Σwτᵈ², Σwτᵇ², Σwq̈², Σwτᵈq̈, Σwτᵇq̈.
    sums: [f64; 6],
    max_speed_radps: f64,
    hold_torque_nm: f64,
    limb_inertia_kgm2: Option<f64>,
    backdriven_in_swing: bool,
}

impl MotorDemand {
    /// `p` prepared: each sample split into driving (τ·q̇ ≥ 0) and back-driven parts, the six
    /// weighted sums, the undominated and witness samples, the maxima per set.
    pub fn of(p: &JointProfile) -> Self {
        let n = p.len();
        let mut samples = Vec::with_capacity(n);
        let mut sums = [0.0; 6];
        let mut max_speed_radps = 0.0f64;
        for i in 0..n {
            let (t, v, a, w) = (
                p.torque_nm[i],
                p.velocity_radps[i],
                p.acceleration_radps2[i],
                p.weight_s[i],
            );
            let (td, tb) = if t * v >= 0.0 { (t, 0.0) } else { (0.0, t) };
            samples.push([td, tb, a, v]);
            sums[0] += w;
            sums[1] += w * td * td;
            sums[2] += w * tb * tb;
            sums[3] += w * a * a;
            sums[4] += w * td * a;
            sums[5] += w * tb * a;
            max_speed_radps = max_speed_radps.max(v.abs());
        }
        // Undominated within each of the two sets (driving, back-driven), in sample order.
        let driving = |x: &[f64; 4]| x[1] == 0.0;
        let mut keep = Vec::new();
        for side in [true, false] {
            let members: Vec<usize> = (0..n).filter(|&i| driving(&samples[i]) == side).collect();
            let points: Vec<[f64; 3]> = members
                .iter()
                .map(|&i| {
                    let [td, tb, a, v] = samples[i];
                    [if side { td } else { tb }, a, v]
                })
                .collect();
            keep.extend(undominated(&points).into_iter().map(|k| members[k]));
        }
        keep.sort_unstable();
        let mut set_maxima = [[0.0f64; 3]; 2];
        for &[td, tb, a, v] in &samples {
            let (set, t) = if tb == 0.0 { (0, td) } else { (1, tb) };
            let m = &mut set_maxima[set];
            (m[0], m[1], m[2]) = (m[0].max(t.abs()), m[1].max(a.abs()), m[2].max(v.abs()));
        }
        // One sample of largest |τᵈ|, |τᵇ|, |q̈|, |q̇| each, one to a lane (zeros without samples).
        let mut witnesses = SampleLanes::default();
        for k in 0..LANES {
            let abs = |i: usize| samples[i][k].abs();
            if let Some(i) = (0..n).max_by(|&i, &j| abs(i).total_cmp(&abs(j))) {
                let [td, tb, a, v] = samples[i];
                witnesses.driving_nm[k] = td;
                witnesses.driven_nm[k] = tb;
                witnesses.acceleration_radps2[k] = a;
                witnesses.velocity_radps[k] = v;
            }
        }
        MotorDemand {
            witnesses,
            set_maxima,
            all: SampleLanes::pack(samples.iter().copied()),
            extreme: SampleLanes::pack(keep.iter().map(|&i| samples[i])),
            extreme_count: keep.len(),
            sums,
            max_speed_radps,
            hold_torque_nm: p.hold_torque_nm,
            limb_inertia_kgm2: p.limb_inertia_kgm2,
            backdriven_in_swing: p.backdriven_in_swing,
        }
    }

    /// How many samples the maxima are taken over (of [`JointProfile::len`]).
    pub fn extreme_samples(&self) -> usize {
        self.extreme_count
    }

    /// (Σw, Σw c², Σw q̈²) with cᵢ = τᵢ/η driving, τᵢη back-driven: the ratio study's moments.
    pub(crate) fn ratio_moments(&self, eta: f64) -> (f64, f64, f64) {
        let [sw, s_dd, s_bb, s_aa, _, _] = self.sums;
        (sw, s_dd / (eta * eta) + s_bb * eta * eta, s_aa)
    }

    /// Motor-side figures at ratio `n`, efficiency `eta`, inertia `j_total` (rotor + gear input)
    /// and envelope intercepts `env` = (T_s, ω₀): τ_m = τ/(Nη) when driving, τη/N when
    /// back-driven, + J·N·q̈; ω_m = N·q̇.
    #[cfg(test)]
    pub(crate) fn side(
        &self,
        n: f64,
        eta: f64,
        j_total: f64,
        env: Option<(f64, f64)>,
    ) -> MotorSide {
        let mut side = self.side_without_maxima(n, eta, j_total);
        let w = MaximaWeights::new(n, eta, j_total, env);
        (side.peak_torque_nm, side.envelope) = self.maxima(&w, env.is_some());
        side
    }

    /// The motor's mean square torque at ratio `n` is computed without heavy cancellation: its
    /// sum is at least 10⁻³ of the sum of its terms' magnitudes, so its relative rounding error
    /// stays near 10⁻¹². Only the cross term 2J·(Σwτᵈq̈/η + ηΣwτᵇq̈) can be negative, and it does
    /// not depend on N, so a demand well conditioned at one ratio is so at every ratio nearer
    /// the extremes of A/N² + C·N².
    pub(crate) fn mean_square_well_conditioned(&self, n: f64, eta: f64, j_total: f64) -> bool {
        let (squares, cross) = self.weighted_square_terms(n, eta, j_total);
        squares + cross >= 1e-3 * (squares + cross.abs())
    }

    /// Σw·τ_m² = (d²Σwτᵈ² + e²Σwτᵇ² + I²Σwq̈²) + 2I(dΣwτᵈq̈ + eΣwτᵇq̈), as (squares, cross
    /// term), d = 1/(Nη), e = η/N, I = J·N.
    fn weighted_square_terms(&self, n: f64, eta: f64, j_total: f64) -> (f64, f64) {
        let (d, e, inertial) = (1.0 / (n * eta), eta / n, j_total * n);
        let [_, s_dd, s_bb, s_aa, s_da, s_ba] = self.sums;
        (
            d * d * s_dd + e * e * s_bb + inertial * inertial * s_aa,
            2.0 * inertial * (d * s_da + e * s_ba),
        )
    }

    /// [`MotorDemand::side`] but for the two maxima (NaN): the figures from the sums alone.
    fn side_without_maxima(&self, n: f64, eta: f64, j_total: f64) -> MotorSide {
        let (squares, cross) = self.weighted_square_terms(n, eta, j_total);
        MotorSide {
            rms_torque_nm: ((squares + cross).max(0.0) / self.sums[0]).sqrt(),
            peak_torque_nm: f64::NAN,
            peak_speed_radps: n * self.max_speed_radps,
            envelope: f64::NAN,
            hold_torque_nm: self.hold_torque_nm.abs() / (n * eta),
        }
    }

    /// (max |τ_m|, max |τ_m/T_s + ω_m/ω₀|) over the samples — the one pass over them; the
    /// second NaN without an envelope.
    fn maxima(&self, w: &MaximaWeights, with_envelope: bool) -> (f64, f64) {
        // Every weight ≥ 0 (as it is for any physical drive): the undominated samples suffice.
        let lanes = if w.nonnegative() {
            &self.extreme
        } else {
            &self.all
        };
        w.maxima_over(lanes, with_envelope)
    }

    /// Bounds of [`MotorDemand::maxima`] without the pass over the samples, for nonnegative
    /// weights (else `None`): ((peak low, peak high), (envelope low, envelope high)). Low: the
    /// maxima over the witness samples (a subset). High, per set: |d·τ + I·q̈| ≤ d·max|τ| +
    /// I·max|q̈| (τᵇ = 0 on the driving samples, τᵈ = 0 on the others; e in place of d) and
    /// |a·τ_m + b·q̇| ≤ a·that + b·max|q̇|. Each rounded operation is monotone, so the
    /// computed bounds hold for the computed maxima, not only for the exact ones.
    fn maxima_bounds(&self, w: &MaximaWeights) -> Option<((f64, f64), (f64, f64))> {
        if !w.nonnegative() || !w.finite() {
            return None;
        }
        let (peak_low, envelope_low) = w.maxima_over(std::slice::from_ref(&self.witnesses), true);
        let (mut peak_high, mut envelope_high) = (0.0f64, 0.0f64);
        for (weight, [tau, acc, vel]) in [w.driving, w.driven].into_iter().zip(self.set_maxima) {
            let peak = weight * tau + w.inertial * acc;
            peak_high = peak_high.max(peak);
            envelope_high = envelope_high.max(w.torque * peak + w.speed * vel);
        }
        Some(((peak_low, peak_high), (envelope_low, envelope_high)))
    }
}

/// The weights of the motor torque τ_m = d·τᵈ + e·τᵇ + I·q̈ and of the envelope's
/// |a·τ_m + b·q̇| (a = 1/T_s, b = N/ω₀; both 0 without an envelope) at one drivetrain.
#[derive(Clone, Copy)]
struct MaximaWeights {
    /// d = 1/(Nη) (1/1).
    driving: f64,
    /// e = η/N.
    driven: f64,
    /// I = J·N (kg·m²).
    inertial: f64,
    /// a = 1/T_s (1/(N·m)).
    torque: f64,
    /// b = N/ω₀ (s/rad).
    speed: f64,
}

impl MaximaWeights {
    fn new(n: f64, eta: f64, j_total: f64, env: Option<(f64, f64)>) -> Self {
        // |τ_m/T_s + ω_m/ω₀| with ω_m = N q̇: b = N/ω₀.
        let (torque, speed) = env.map_or((0.0, 0.0), |(ts, w0)| (1.0 / ts, n / w0));
        MaximaWeights {
            driving: 1.0 / (n * eta),
            driven: eta / n,
            inertial: j_total * n,
            torque,
            speed,
        }
    }

    fn finite(&self) -> bool {
        [
            self.driving,
            self.driven,
            self.inertial,
            self.torque,
            self.speed,
        ]
        .iter()
        .all(|w| w.is_finite())
    }

    fn nonnegative(&self) -> bool {
        self.driving >= 0.0
            && self.driven >= 0.0
            && self.inertial >= 0.0
            && self.torque >= 0.0
            && self.speed >= 0.0
    }

    /// (max |τ_m|, max |a·τ_m + b·q̇|) over `lanes`; the second NaN unless `with_envelope`.
    fn maxima_over(&self, lanes: &[SampleLanes], with_envelope: bool) -> (f64, f64) {
        let (d, e, inertial, a, b) = (
            self.driving,
            self.driven,
            self.inertial,
            self.torque,
            self.speed,
        );
        // Independent maxima per lane (no loop-carried chain through one accumulator);
        // `bigger` is one maxpd (the inputs are finite: JointProfile::new checks them).
        let bigger = |m: f64, x: f64| if x > m { x } else { m };
        let (mut peak, mut envelope) = ([0.0f64; LANES], [0.0f64; LANES]);
        for s in lanes {
            for k in 0..LANES {
                let tm =
                    d * s.driving_nm[k] + e * s.driven_nm[k] + inertial * s.acceleration_radps2[k];
                peak[k] = bigger(peak[k], tm.abs());
                envelope[k] = bigger(envelope[k], (a * tm + b * s.velocity_radps[k]).abs());
            }
        }
        let max4 = |v: [f64; LANES]| bigger(bigger(v[0], v[1]), bigger(v[2], v[3]));
        (
            max4(peak),
            if with_envelope {
                max4(envelope)
            } else {
                f64::NAN
            },
        )
    }
}

/// A check's limit with its note, or the check itself when the catalog lacks the figures.
type LimitOrMissing = Result<(f64, &'static str), Check>;

/// The catalog fields the torque–speed envelope needs.
const ENVELOPE_FIELDS: &str = "nominal_voltage_V with stall_torque_Nm (or peak_torque_Nm) and no_load_speed_radps, or torque_constant_Nm_per_A and terminal_resistance_ohm";

/// A check of value ≤ limit whose value is known only within bounds that settle it: whether it
/// rejects (certain), and a lower bound of its margin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoundedCheck {
    id: CheckId,
    rejects: bool,
    margin_at_least: f64,
}

impl BoundedCheck {
    /// The check `id` of a value within `(low, high)` against `limit` (> 0): settled when the
    /// whole range passes (high ≤ limit) or fails (low > limit), else `None`. The margin
    /// (limit − value)/limit is then ≥ (limit − high)/limit (rounding is monotone).
    fn upper(id: CheckId, (low, high): (f64, f64), limit: f64) -> Option<Self> {
        if !(limit > 0.0 && limit.is_finite()) {
            return None;
        }
        let rejects = if high <= limit {
            false
        } else if low > limit {
            true
        } else {
            return None;
        };
        Some(BoundedCheck {
            id,
            rejects,
            margin_at_least: (limit - high) / limit,
        })
    }
}

/// Where checks go as they are made: every [`Check`] in full (an evaluation, a report), only
/// what a ranking needs of them (a [`Verdict`]), or only whether one rejects ([`Rejected`]).
/// One set of rules feeds them all; the lean ones never store the text.
pub(crate) trait CheckSink {
    fn put(&mut self, c: Check);
    /// Nothing still to come can change what this sink holds: the checks that need the pass
    /// over the samples are then skipped.
    fn settled(&self) -> bool {
        false
    }
    /// Takes checks known only within bounds (`None`: a check without a limit, put
    /// separately) if what this sink holds does not depend on their exact values, and returns
    /// true; else changes nothing and returns false (the caller then puts the exact checks).
    fn put_bounded(&mut self, _checks: &[Option<BoundedCheck>; 3]) -> bool {
        false
    }
}

/// Two sinks fed the same checks (settled when both are).
impl<A: CheckSink, B: CheckSink> CheckSink for (A, B) {
    #[inline]
    fn put(&mut self, c: Check) {
        self.0.put(c);
        self.1.put(c);
    }
    fn settled(&self) -> bool {
        self.0.settled() && self.1.settled()
    }
}

/// Whether any check put into it rejects — settled by the first that does.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Rejected(pub bool);

impl CheckSink for Rejected {
    #[inline]
    fn put(&mut self, c: Check) {
        self.0 |= c.rejects();
    }
    fn settled(&self) -> bool {
        self.0
    }
    fn put_bounded(&mut self, checks: &[Option<BoundedCheck>; 3]) -> bool {
        self.0 |= checks.iter().flatten().any(|c| c.rejects);
        true
    }
}

impl CheckSink for [Check; CHECK_COUNT] {
    #[inline]
    fn put(&mut self, c: Check) {
        self[c.id as usize] = c;
    }
}

impl CheckSink for Verdict {
    #[inline]
    fn put(&mut self, c: Check) {
        *self = self.and(Verdict::single(c.id as usize, &c));
    }
    /// Taken when no bounded margin can be below the smallest so far: the smallest margin only
    /// falls as checks come, so a margin at or above it now never is the smallest.
    fn put_bounded(&mut self, checks: &[Option<BoundedCheck>; 3]) -> bool {
        let checks = checks.iter().flatten();
        if checks.clone().any(|c| c.margin_at_least < self.min_margin) {
            return false;
        }
        for c in checks {
            if c.rejects {
                self.rejected_by |= 1 << c.id as usize;
            }
        }
        true
    }
}

/// Every motor check ([`CheckId::is_motor`]), each put into `sink` once (those from the sums
/// first, then those needing the pass over the samples unless the sink is settled or takes
/// them settled by bounds), at ratio `n`, efficiency `eta` and gearbox input inertia `j_gear`;
/// returns the motor-side figures (the peak and the envelope NaN when the pass was skipped)
/// and the reflected inertia.
pub(crate) fn motor_checks(
    p: &MotorDemand,
    m: &MotorSpec,
    n: f64,
    eta: f64,
    j_gear: Option<f64>,
    s: &Settings,
    sink: &mut impl CheckSink,
) -> (MotorSide, Option<f64>) {
    use CheckId::*;
    let rotor = m.rotor_inertia_kgm2;
    let j_total = rotor.unwrap_or(0.0) + j_gear.unwrap_or(0.0);
    let reflected = rotor.zip(j_gear).map(|(j, jg)| (j + jg) * n * n);
    // What is missing of J_rotor + J_gear,in (the policy treats either alike).
    let lacking = match (rotor, j_gear) {
        (None, None) => "rotor_inertia_kgm2 and the gearbox's input_inertia_kgm2",
        (None, _) => "rotor_inertia_kgm2",
        _ => "the gearbox's input_inertia_kgm2",
    };
    sink.put(match (reflected, s.rotor_inertia_policy) {
        // A transmission slack in swing is never back-driven by the wearer: no limit then,
        // whether or not the limb's inertia is known.
        (Some(r), _) => match p.limb_inertia_kgm2.filter(|_| p.backdriven_in_swing) {
            Some(limb) => Check {
                note: "limit = max_reflected_inertia_ratio × the limb's own inertia about the joint (everything distal, limb straight)",
                ..upper(RotorInertia, r, s.max_reflected_inertia_ratio * limb)
            },
            None => Check {
                value: Some(r),
                status: CheckStatus::Pass,
                note: if p.backdriven_in_swing {
                    "no limb inertia given: known, not limited"
                } else {
                    "the transmission goes slack in swing (backdriven_in_swing = false): the wearer never back-drives it, so no transparency limit; J·N·q̈ still loads the motor"
                },
                ..Check::blank(RotorInertia)
            },
        },
        (None, RotorInertiaPolicy::Reject) => Check {
            note: "without the rotor and gearbox input inertias the inertial torque J·N·q̈ is unknown (policy: reject)",
            ..missing(RotorInertia, lacking, true)
        },
        (None, RotorInertiaPolicy::Ignore) => Check {
            note: "missing rotor or gearbox input inertia taken as 0 (policy: ignore): optimistic",
            ..missing(RotorInertia, lacking, false)
        },
    });
    let env = envelope(m, s.supply_voltage_v);
    let mut side = p.side_without_maxima(n, eta, j_total);
    sink.put(match m.continuous_torque_nm {
        Some(limit) => upper(MotorRmsTorque, side.rms_torque_nm, limit),
        None => missing(
            MotorRmsTorque,
            "nominal_torque_Nm or continuous_stall_torque_Nm",
            true,
        ),
    });
    sink.put(match m.max_speed_radps {
        Some(limit) => upper(MotorMaxSpeed, side.peak_speed_radps, limit),
        None => Check {
            note: "no maximum permissible speed in the catalog (the envelope bounds the speed by the no-load speed)",
            ..missing(MotorMaxSpeed, "max_speed_radps", false)
        },
    });
    sink.put(match m.continuous_torque_nm {
        Some(limit) => upper(HoldTorque, side.hold_torque_nm, limit),
        None => missing(
            HoldTorque,
            "nominal_torque_Nm or continuous_stall_torque_Nm",
            true,
        ),
    });
    let thermal = (|| {
        Some((
            m.torque_constant_nm_per_a?,
            m.terminal_resistance_ohm?,
            m.thermal_resistance_winding_housing_k_per_w?
                + m.thermal_resistance_housing_ambient_k_per_w?,
            m.max_winding_temperature_k?,
        ))
    })();
    let thermal_fields = "torque_constant_Nm_per_A, terminal_resistance_ohm, thermal_resistance_winding_housing_K_per_W, thermal_resistance_housing_ambient_K_per_W, max_winding_temperature_K";
    match thermal {
        Some((kt, r, rth, tmax)) => {
            let ta = s.ambient_temperature_k;
            let t = winding_temperature_k(side.rms_torque_nm / kt, r, rth, ta);
            sink.put(temperature(WindingTemperature, t, tmax, ta));
            let t = winding_temperature_k(side.hold_torque_nm / kt, r, rth, ta);
            sink.put(temperature(HoldWindingTemperature, t, tmax, ta));
        }
        None => {
            sink.put(missing(WindingTemperature, thermal_fields, false));
            sink.put(missing(HoldWindingTemperature, thermal_fields, false));
        }
    }
    // The peak and the envelope need the pass over the samples: skipped when the sink is
    // already settled (their figures are then NaN in the returned side), or when their bounds
    // settle every check that needs them for this sink.
    if !sink.settled() {
        // Each check's limit (with its note), or the check it is without the figures.
        let stall_limit = m.stall_torque_nm.map(|t| s.stall_torque_fraction * t);
        let limits: [(CheckId, LimitOrMissing); 3] = [
            (
                MotorPeakTorque,
                match (stall_limit, m.peak_torque_nm) {
                    (Some(a), Some(b)) => Ok((a.min(b), "")),
                    (Some(a), None) => Ok((a, "")),
                    (None, Some(b)) => Ok((b, "no stall torque: against the rated peak torque")),
                    (None, None) => Err(missing(
                        MotorPeakTorque,
                        "stall_torque_Nm or peak_torque_Nm",
                        true,
                    )),
                },
            ),
            (
                DriverCurrentLimit,
                m.torque_constant_nm_per_a
                    .map(|kt| (s.driver_current_limit_a * kt, ""))
                    .ok_or_else(|| missing(DriverCurrentLimit, "torque_constant_Nm_per_A", false)),
            ),
            (
                TorqueSpeedEnvelope,
                env.map(|(_, _, note)| (1.0, note))
                    .ok_or_else(|| missing(TorqueSpeedEnvelope, ENVELOPE_FIELDS, true)),
            ),
        ];
        // The envelope's figure for its check, the peak torque's for the other two.
        fn figure_of<T>(id: CheckId, peak: T, envelope: T) -> T {
            if id == CheckId::TorqueSpeedEnvelope {
                envelope
            } else {
                peak
            }
        }
        let weights = MaximaWeights::new(n, eta, j_total, env.map(|(t, w, _)| (t, w)));
        // Every check with a limit settled by the bounds (a check without one needs no value).
        let bounded = p.maxima_bounds(&weights).and_then(|(peak, envelope)| {
            let [a, b, c] = limits.map(|(id, limit)| match limit {
                Ok((l, _)) => BoundedCheck::upper(id, figure_of(id, peak, envelope), l).map(Some),
                Err(_) => Some(None),
            });
            Some([a?, b?, c?])
        });
        let settled_by_bounds = bounded.is_some_and(|b| sink.put_bounded(&b));
        if !settled_by_bounds {
            (side.peak_torque_nm, side.envelope) = p.maxima(&weights, env.is_some());
        }
        for (id, limit) in limits {
            match limit {
                Err(without_figures) => sink.put(without_figures),
                Ok((limit, note)) if !settled_by_bounds => sink.put(Check {
                    note,
                    ..upper(id, figure_of(id, side.peak_torque_nm, side.envelope), limit)
                }),
                Ok(_) => {}
            }
        }
    }
    (side, reflected)
}

/// Every check of `motor` (through `gearbox`, or alone when it has an integrated gear) against
/// the demand `p` with its requirements `req`. Evaluating many candidates against one demand:
/// [`evaluate_with`] and one [`MotorDemand`].
pub fn evaluate(
    p: &JointProfile,
    req: &Requirements,
    motor: &MotorSpec,
    gearbox: Option<&GearboxSpec>,
    s: &Settings,
) -> Evaluation {
    evaluate_with(&MotorDemand::of(p), req, motor, gearbox, s)
}

/// The drivetrain through `gearbox` (or a motor's integrated gear): ratio, efficiency (with
/// whether it was assumed) and the gearbox's input inertia (`None` if the catalog lacks it).
fn drivetrain(gearbox: Option<&GearboxSpec>, s: &Settings) -> (f64, f64, bool, Option<f64>) {
    match gearbox {
        Some(g) => (
            g.ratio,
            g.efficiency.unwrap_or(s.default_gear_efficiency),
            g.efficiency.is_none(),
            g.input_inertia_kgm2,
        ),
        None => (1.0, 1.0, false, Some(0.0)),
    }
}

/// The mass check: known or not (the mass-feedback loop needs it).
fn mass_check(mass_kg: Option<f64>) -> Check {
    match mass_kg {
        Some(m) => Check {
            value: Some(m),
            status: CheckStatus::Pass,
            ..Check::blank(CheckId::Mass)
        },
        None => Check {
            note: "the mass-feedback loop needs the actuator's mass",
            ..missing(CheckId::Mass, "mass_kg (motor or gearbox)", true)
        },
    }
}

/// [`evaluate`] against a demand prepared once ([`MotorDemand::of`] the same profile as `req`).
pub fn evaluate_with(
    p: &MotorDemand,
    req: &Requirements,
    motor: &MotorSpec,
    gearbox: Option<&GearboxSpec>,
    s: &Settings,
) -> Evaluation {
    use CheckId::*;
    let mut checks = BLANK_CHECKS;
    let (n, eta, eta_assumed, j_gear) = drivetrain(gearbox, s);
    let (side, reflected) = motor_checks(p, motor, n, eta, j_gear, s, &mut checks);
    let mass = combination_mass_kg(motor, gearbox, s);
    checks.put(mass_check(mass));
    if let Some(g) = gearbox {
        gear_checks(req, g, s, &mut checks);
        if eta_assumed {
            let c = &mut checks[MotorRmsTorque as usize];
            if c.note.is_empty() {
                c.note = "gear efficiency not in the catalog: default_gear_efficiency assumed";
            }
        }
    }
    let price = combination_price(motor, gearbox);
    Evaluation {
        checks,
        ratio: n,
        efficiency: eta,
        efficiency_assumed: eta_assumed,
        reflected_inertia_kgm2: reflected,
        mass_kg: mass,
        price,
        rms_motor_torque_nm: side.rms_torque_nm,
        peak_motor_torque_nm: side.peak_torque_nm,
        peak_motor_speed_radps: side.peak_speed_radps,
    }
}

/// What a ranking needs of a set of checks: which rejected the candidate (bit k:
/// `CheckId::ALL[k]`) and the smallest margin of those that ran. Verdicts of disjoint sets of
/// checks combine with [`Verdict::and`] into the candidate's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Verdict {
    pub rejected_by: u32,
    /// +∞ when no check of the set ran.
    pub min_margin: f64,
}

impl Verdict {
    /// Of no check.
    pub(crate) const NONE: Verdict = Verdict {
        rejected_by: 0,
        min_margin: f64::INFINITY,
    };

    /// Of every check in `checks` (blank ones add nothing).
    pub(crate) fn of(checks: &[Check; CHECK_COUNT]) -> Self {
        checks
            .iter()
            .enumerate()
            .fold(Self::NONE, |v, (k, c)| v.and(Self::single(k, c)))
    }

    /// Of the one check `c`, at index `k` of [`CheckId::ALL`].
    fn single(k: usize, c: &Check) -> Self {
        Verdict {
            rejected_by: if c.rejects() { 1 << k } else { 0 },
            min_margin: match (c.status, c.margin) {
                (CheckStatus::Pass | CheckStatus::Fail, Some(m)) => m,
                _ => f64::INFINITY,
            },
        }
    }

    /// Both sets' checks together.
    pub(crate) fn and(self, other: Verdict) -> Verdict {
        Verdict {
            rejected_by: self.rejected_by | other.rejected_by,
            min_margin: self.min_margin.min(other.min_margin),
        }
    }
}

/// The verdict of `gearbox`'s own checks against the joint's requirements. They depend on the
/// gearbox alone, so a selection computes them once per gearbox, not per motor × gearbox.
pub(crate) fn gear_verdict(req: &Requirements, gearbox: &GearboxSpec, s: &Settings) -> Verdict {
    let mut checks = BLANK_CHECKS;
    gear_checks(req, gearbox, s, &mut checks);
    Verdict::of(&checks)
}

/// One candidate as a ranking sees it: [`evaluate_with`] reduced to its verdict and figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Summary {
    pub ratio: f64,
    pub mass_kg: Option<f64>,
    pub price: Option<f64>,
    pub rms_motor_torque_nm: f64,
    pub verdict: Verdict,
}

/// [`evaluate_with`] summarised — the same checks, made by the same rules, kept only as their
/// verdict; the gearbox's come as its [`gear_verdict`].
pub(crate) fn summarise_with(
    p: &MotorDemand,
    motor: &MotorSpec,
    gearbox: Option<(&GearboxSpec, Verdict)>,
    s: &Settings,
) -> Summary {
    let g = gearbox.map(|(g, _)| g);
    let (n, eta, _, j_gear) = drivetrain(g, s);
    let mut verdict = gearbox.map_or(Verdict::NONE, |(_, v)| v);
    let (side, _) = motor_checks(p, motor, n, eta, j_gear, s, &mut verdict);
    let mass_kg = combination_mass_kg(motor, g, s);
    verdict.put(mass_check(mass_kg));
    Summary {
        ratio: n,
        mass_kg,
        price: combination_price(motor, g),
        rms_motor_torque_nm: side.rms_torque_nm,
        verdict,
    }
}

/// [`summarise_with`]'s pass or fail alone: the same rules, stopped at the first rejection
/// (the gearbox's, the mass, the checks from the sums) before the pass over the samples.
pub(crate) fn passes_with(
    p: &MotorDemand,
    motor: &MotorSpec,
    gearbox: Option<(&GearboxSpec, Verdict)>,
    s: &Settings,
) -> bool {
    let g = gearbox.map(|(g, _)| g);
    let mut rejected = Rejected(gearbox.is_some_and(|(_, v)| v.rejected_by != 0));
    rejected.put(mass_check(combination_mass_kg(motor, g, s)));
    if !rejected.settled() {
        let (n, eta, _, j_gear) = drivetrain(g, s);
        motor_checks(p, motor, n, eta, j_gear, s, &mut rejected);
    }
    !rejected.0
}

/// Mass of a motor with its gearbox (or alone) and the housing (kg); `None` if a part's is unknown.
pub(crate) fn combination_mass_kg(
    motor: &MotorSpec,
    gearbox: Option<&GearboxSpec>,
    s: &Settings,
) -> Option<f64> {
    match gearbox {
        Some(g) => motor.mass_kg.zip(g.mass_kg).map(|(a, b)| a + b),
        None => motor.mass_kg,
    }
    .map(|m| m + s.housing_mass_kg)
}

/// Price of a motor with its gearbox (or alone); `None` if unknown, or if the two are not in
/// one known currency.
pub(crate) fn combination_price(motor: &MotorSpec, gearbox: Option<&GearboxSpec>) -> Option<f64> {
    match gearbox {
        Some(g) => match (motor.price, g.price) {
            (Some(a), Some(b)) if motor.currency.is_some() && motor.currency == g.currency => {
                Some(a + b)
            }
            _ => None,
        },
        None => motor.price,
    }
}

/// The currencies of the priced parts and how many parts have a price in each, sorted by code
/// (`None`: a price without a currency). Prices can be ranked only when there is one.
pub fn price_currencies(
    motors: &[MotorSpec],
    gearboxes: &[GearboxSpec],
) -> Vec<(Option<String>, usize)> {
    let mut counts = std::collections::BTreeMap::<Option<String>, usize>::new();
    let priced = motors
        .iter()
        .filter(|m| m.price.is_some())
        .map(|m| &m.currency)
        .chain(
            gearboxes
                .iter()
                .filter(|g| g.price.is_some())
                .map(|g| &g.currency),
        );
    for currency in priced {
        *counts.entry(currency.clone()).or_default() += 1;
    }
    counts.into_iter().collect()
}

fn gear_checks(
    req: &Requirements,
    g: &GearboxSpec,
    s: &Settings,
    checks: &mut [Check; CHECK_COUNT],
) {
    use CheckId::*;
    let n = g.ratio;
    let t_av = req.cube_mean_torque_nm;
    checks[GearAverageTorque as usize] = match (g.average_torque_limit_nm, g.rated_torque_nm) {
        (Some(limit), _) => upper(GearAverageTorque, t_av, limit),
        (None, Some(limit)) => Check {
            note: "no limit for average torque: against the rated torque",
            ..upper(GearAverageTorque, t_av, limit)
        },
        (None, None) => missing(
            GearAverageTorque,
            "average_torque_limit_Nm or rated_torque_Nm",
            true,
        ),
    };
    checks[GearRepeatedPeakTorque as usize] = match g.repeated_peak_torque_nm {
        Some(limit) => upper(GearRepeatedPeakTorque, req.peak_torque_nm, limit),
        None => missing(GearRepeatedPeakTorque, "repeated_peak_torque_Nm", true),
    };
    checks[GearMomentaryPeakTorque as usize] = match g.momentary_peak_torque_nm {
        Some(limit) => upper(
            GearMomentaryPeakTorque,
            s.impact_factor * req.peak_torque_nm,
            limit,
        ),
        None => missing(GearMomentaryPeakTorque, "momentary_peak_torque_Nm", false),
    };
    checks[GearMaxInputSpeed as usize] = match g.max_input_speed_radps {
        Some(limit) => upper(GearMaxInputSpeed, n * req.peak_speed_radps, limit),
        None => missing(GearMaxInputSpeed, "max_input_speed_radps", false),
    };
    let n_av = n * req.mean_speed_radps;
    checks[GearAverageInputSpeed as usize] = match g.average_input_speed_radps {
        Some(limit) => upper(GearAverageInputSpeed, n_av, limit),
        None => missing(GearAverageInputSpeed, "average_input_speed_radps", false),
    };
    checks[GearLife as usize] = match (g.rated_life_h, g.rated_torque_nm, g.rated_input_speed_radps)
    {
        (Some(life), Some(tr), Some(nr)) => {
            let l10_rated = match g.life_convention.unwrap_or(LifeConvention::L10) {
                LifeConvention::L10 => life,
                LifeConvention::L50 => life / L50_OVER_L10,
            };
            // No load or no motion: no wear (capped for the report).
            let l10 = if t_av > 0.0 && n_av > 0.0 {
                (l10_rated * (tr / t_av).powi(3) * (nr / n_av)).min(1e12)
            } else {
                1e12
            };
            let need = s.required_life_l10_h;
            Check {
                value: Some(l10),
                limit: Some(need),
                margin: Some((l10 - need) / need),
                status: if l10 >= need {
                    CheckStatus::Pass
                } else {
                    CheckStatus::Fail
                },
                note: if g.life_assumed {
                    "rated life not in the catalog: the assumed rated L10 life for this kind of gear is used"
                } else {
                    ""
                },
                ..Check::blank(GearLife)
            }
        }
        _ => missing(
            GearLife,
            "rated_life_s (with life_convention), rated_torque_Nm, rated_input_speed_radps",
            false,
        ),
    };
}

/// Motor operating points (ω_m rad/s, τ_m N·m) of every sample at ratio `n`, efficiency `eta`
/// and motor-side inertia `j_total` (for plots; the same model as the checks).
pub fn operating_points(p: &JointProfile, n: f64, eta: f64, j_total: f64) -> Vec<(f64, f64)> {
    (0..p.len())
        .map(|i| {
            let (t, v, acc) = (
                p.torque_nm[i],
                p.velocity_radps[i],
                p.acceleration_radps2[i],
            );
            let through = if t * v >= 0.0 {
                t / (n * eta)
            } else {
                t * eta / n
            };
            (n * v, through + j_total * n * acc)
        })
        .collect()
}

/// The envelope's intercepts (T_s(U) N·m, ω₀(U) rad/s) of `m` at supply voltage `u`, if known.
pub fn envelope_at(m: &MotorSpec, u: f64) -> Option<(f64, f64)> {
    envelope(m, u).map(|(t, w, _)| (t, w))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ambient temperature is refused in the unit and under the key the design file uses.
    #[test]
    fn a_bad_ambient_temperature_is_named_in_degrees_celsius() {
        let s = Settings {
            ambient_temperature_k: 423.15,
            ..Settings::default()
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(
            e.contains("ambient_temperature_degC") && e.contains("150") && !e.contains("423"),
            "{e}"
        );
    }

    /// A winding limit at or below ambient leaves no rise: a loss fails with margin −∞, not a
    /// positive margin from (limit − T)/(limit − ambient) with both signs flipped.
    #[test]
    fn a_winding_limit_below_ambient_fails_with_no_margin() {
        let c = temperature(CheckId::WindingTemperature, Some(320.0), 300.0, 310.0);
        assert_eq!(c.status, CheckStatus::Fail);
        assert_eq!(c.margin, Some(f64::NEG_INFINITY));
        let c = temperature(CheckId::WindingTemperature, Some(340.0), 360.0, 300.0);
        assert_eq!(c.status, CheckStatus::Pass);
        assert!((c.margin.unwrap() - 20.0 / 60.0).abs() < 1e-15);
    }

    /// The prepared demand's closed-form RMS and unrolled maxima equal the direct per-sample
    /// sums (τ_m = τ/(Nη) driving, τη/N back-driven, + J N q̈; ω_m = N q̇) on a demand with
    /// both signs of power, at ratios from direct drive to 400:1.
    #[test]
    fn the_prepared_demand_equals_the_per_sample_sums() {
        let n = 67; // not a multiple of the four lanes
        let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.015).collect();
        let torque: Vec<f64> = (0..n)
            .map(|i| 40.0 * (0.21 * i as f64).sin() + 5.0)
            .collect();
        let velocity: Vec<f64> = (0..n)
            .map(|i| 3.0 * (0.13 * i as f64 + 0.4).cos())
            .collect();
        let acceleration: Vec<f64> = (0..n).map(|i| 60.0 * (0.29 * i as f64).sin()).collect();
        let p = JointProfile::new(
            "knee",
            time,
            &torque,
            velocity,
            acceleration,
            Some(1.02),
            7.0,
            1.0,
            1.0,
        )
        .unwrap();
        let d = MotorDemand::of(&p);
        // The maxima are taken over the undominated samples only: fewer than all of them.
        assert!(d.extreme_samples() < n, "{}", d.extreme_samples());
        let mut cases = Vec::new();
        for ratio in [1.0, 3.0, 9.0, 30.0, 160.0, 400.0] {
            for eta in [0.6, 0.9, 1.0] {
                for j in [0.0, 1e-6, 6e-5, 3.06e-4, 5e-4] {
                    for env in [
                        None,
                        Some((60.0, 40.0)),
                        Some((2.0, 300.0)),
                        Some((0.5, 900.0)),
                    ] {
                        cases.push((ratio, eta, j, env));
                    }
                }
            }
        }
        for (ratio, eta, j, env) in cases {
            let (mut sw, mut s2, mut peak, mut speed, mut envelope) =
                (0.0, 0.0, 0.0f64, 0.0f64, 0.0f64);
            for i in 0..n {
                let (t, v, a, w) = (
                    p.torque_nm[i],
                    p.velocity_radps[i],
                    p.acceleration_radps2[i],
                    p.weight_s[i],
                );
                let tm = if t * v >= 0.0 {
                    t / (ratio * eta)
                } else {
                    t * eta / ratio
                } + j * ratio * a;
                let wm = ratio * v;
                sw += w;
                s2 += w * tm * tm;
                peak = peak.max(tm.abs());
                speed = speed.max(wm.abs());
                if let Some((ts, w0)) = env {
                    envelope = envelope.max((tm / ts + wm / w0).abs());
                }
            }
            let side = d.side(ratio, eta, j, env);
            let rms = (s2 / sw).sqrt();
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-9);
            assert!(
                close(side.rms_torque_nm, rms),
                "{ratio}: {} vs {rms}",
                side.rms_torque_nm
            );
            assert!(close(side.peak_torque_nm, peak), "{ratio}");
            assert!(close(side.peak_speed_radps, speed), "{ratio}");
            match env {
                Some(_) => assert!(close(side.envelope, envelope), "{ratio}"),
                None => assert!(side.envelope.is_nan()),
            }
            assert!(close(side.hold_torque_nm, 7.0 / (ratio * eta)));
            // The bounds that let a lean sink skip the pass hold for the computed maxima (the
            // same floating-point values, not within a tolerance), and are not vacuous.
            let ((peak_low, peak_high), (env_low, env_high)) = d
                .maxima_bounds(&MaximaWeights::new(ratio, eta, j, env))
                .unwrap();
            // Not vacuous on this demand: low ≥ 0.44·peak, high ≤ 1.04·peak (envelope: 0.51, 1.25).
            let within = |low: f64, x: f64, high: f64, below: f64, above: f64| {
                low <= x && x <= high && low >= below * x && high <= above * x
            };
            assert!(
                within(peak_low, side.peak_torque_nm, peak_high, 0.4, 1.1),
                "{ratio} {eta} {j}"
            );
            if env.is_some() {
                assert!(
                    within(env_low, side.envelope, env_high, 0.45, 1.3),
                    "{ratio} {eta} {j} {env:?}"
                );
            }
        }
    }
}
