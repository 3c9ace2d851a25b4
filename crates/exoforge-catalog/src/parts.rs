//! Typed, unit-checked parts: [`Motor`], [`Gearbox`], [`Cylinder`], [`RotaryHydraulic`],
//! [`TorsionSpring`], and [`Part`] for any of them. Every figure is `Option<quantity>`: `None`
//! where the datasheet gives nothing (never a guess). Each type says which fields a sizing
//! check needs and which of them are missing ([`Motor::missing_for`], …).
//!
//! Conventions: SI everywhere. A motor with an `integrated_ratio` (geared actuators such as
//! CubeMars AK) has its torque and speed ratings at the output flange, as the maker prints them;
//! its electrical constants and rotor inertia are the motor's own.

use crate::error::{CatalogError, Result};
use crate::fields::{Category, Record, Value};
use crate::provenance::{Derived, FieldSources, Provenance};
use crate::units::*;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A field's value in a [`Record`] and back.
pub(crate) trait FieldValue: Sized {
    fn from_value(v: &Value) -> Option<Self>;
    fn to_value(&self) -> Value;
}

impl FieldValue for String {
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Text(s) => Some(s.clone()),
            Value::Null => Some(String::new()),
            _ => None,
        }
    }
    fn to_value(&self) -> Value {
        Value::Text(self.clone())
    }
}

impl FieldValue for Option<String> {
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Text(s) => Some(Some(s.clone())),
            Value::Null => Some(None),
            _ => None,
        }
    }
    fn to_value(&self) -> Value {
        self.as_ref()
            .map_or(Value::Null, |s| Value::Text(s.clone()))
    }
}

impl FieldValue for f64 {
    fn from_value(v: &Value) -> Option<Self> {
        v.as_f64()
    }
    fn to_value(&self) -> Value {
        Value::Real(*self)
    }
}

impl FieldValue for Option<f64> {
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Null => Some(None),
            other => other.as_f64().map(Some),
        }
    }
    fn to_value(&self) -> Value {
        self.map_or(Value::Null, Value::Real)
    }
}

impl FieldValue for Option<u32> {
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Null => Some(None),
            Value::Integer(i) => u32::try_from(*i).ok().map(Some),
            _ => None,
        }
    }
    fn to_value(&self) -> Value {
        self.map_or(Value::Null, |i| Value::Integer(i64::from(i)))
    }
}

/// A flag: empty or 0 is false.
impl FieldValue for bool {
    fn from_value(v: &Value) -> Option<Self> {
        match v {
            Value::Null | Value::Integer(0) => Some(false),
            Value::Integer(1) => Some(true),
            _ => None,
        }
    }
    fn to_value(&self) -> Value {
        if *self {
            Value::Integer(1)
        } else {
            Value::Null
        }
    }
}

macro_rules! json_field {
    ($($t:ty),*) => {$(
        impl FieldValue for $t {
            fn from_value(v: &Value) -> Option<Self> {
                match v {
                    Value::Null => Some(<$t>::default()),
                    Value::Text(s) => <$t>::parse(s).ok(),
                    _ => None,
                }
            }
            fn to_value(&self) -> Value {
                self.to_json().map_or(Value::Null, Value::Text)
            }
        }
    )*};
}
json_field!(Derived, FieldSources);

macro_rules! quantity_field {
    ($($t:ty),*) => {$(
        impl FieldValue for Option<$t> {
            fn from_value(v: &Value) -> Option<Self> {
                match v {
                    Value::Null => Some(None),
                    other => other.as_f64().map(|x| Some(<$t>::new(x))),
                }
            }
            fn to_value(&self) -> Value {
                self.map_or(Value::Null, |q| Value::Real(q.si()))
            }
        }
    )*};
}
quantity_field!(
    Torque,
    AngularVelocity,
    Current,
    Voltage,
    Power,
    Resistance,
    Inductance,
    Inertia,
    TorqueConstant,
    SpeedConstant,
    ThermalResistance,
    Time,
    Temperature,
    Mass,
    Length,
    Pressure,
    Displacement,
    RotationalStiffness,
    Angle
);

macro_rules! choice_enum {
    ($(#[$m:meta])* $name:ident { $($(#[$vm:meta])* $variant:ident => $text:literal),* $(,)? }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum $name { $($(#[$vm])* #[serde(rename = $text)] $variant),* }
        impl $name {
            /// Every value.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];
            /// The stored text.
            pub fn as_str(self) -> &'static str {
                match self { $($name::$variant => $text),* }
            }
            /// From the stored text.
            pub fn parse(text: &str) -> Option<Self> {
                match text { $($text => Some($name::$variant),)* _ => None }
            }
        }
        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
        impl FieldValue for $name {
            fn from_value(v: &Value) -> Option<Self> {
                v.as_str().and_then($name::parse)
            }
            fn to_value(&self) -> Value {
                Value::Text(self.as_str().to_string())
            }
        }
        impl FieldValue for Option<$name> {
            fn from_value(v: &Value) -> Option<Self> {
                match v {
                    Value::Null => Some(None),
                    other => other.as_str().and_then($name::parse).map(Some),
                }
            }
            fn to_value(&self) -> Value {
                self.map_or(Value::Null, |k| Value::Text(k.as_str().to_string()))
            }
        }
    };
}

choice_enum!(
    /// Motor kinds.
    MotorKind {
        /// Brushless motor with housing and bearings (`brushless`).
        Brushless => "brushless",
        /// Brushed DC motor (`brushed`).
        Brushed => "brushed",
        /// Frameless kit, rotor and stator without housing or bearings (`frameless`).
        Frameless => "frameless",
        /// Integrated motor + reducer actuator, ratings at the output flange and
        /// `integrated_ratio` the reducer (`quasi-direct-drive`).
        QuasiDirectDrive => "quasi-direct-drive",
    }
);
choice_enum!(
    /// Gearbox kinds.
    GearboxKind {
        /// Strain-wave (harmonic) gear (`strain-wave`).
        StrainWave => "strain-wave",
        /// Planetary gear (`planetary`).
        Planetary => "planetary",
        /// Cycloidal gear (`cycloidal`).
        Cycloidal => "cycloidal",
    }
);
choice_enum!(
    /// What a rated life means: L10 (90 % of units reach it) or L50 (the average life).
    LifeConvention {
        /// The life 90 % of units reach.
        L10 => "L10",
        /// The life 50 % of units reach (the average life).
        L50 => "L50",
    }
);

/// Columns of which at least one must be present for a check (`a or b`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Missing(pub &'static [&'static str]);

impl fmt::Display for Missing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0.join(" or "))
    }
}

/// One check and what it lacks for one part.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckStatus {
    /// The check's short name, e.g. `continuous-torque`.
    pub check: &'static str,
    /// What the check compares, one line.
    pub doc: &'static str,
    /// Column groups the part lacks, each needing one of its columns.
    pub missing: Vec<Missing>,
}

impl CheckStatus {
    /// True when the part has every column the check needs.
    pub fn available(&self) -> bool {
        self.missing.is_empty()
    }
}

fn missing_in(record: &Record, needs: &'static [&'static [&'static str]]) -> Vec<Missing> {
    needs
        .iter()
        .filter(|any| any.iter().all(|c| record.get(c).is_none_or(Value::is_null)))
        .map(|any| Missing(any))
        .collect()
}

macro_rules! checks_enum {
    ($(#[$m:meta])* $name:ident for $part:ident {
        $($(#[$vm:meta])* $variant:ident => $text:literal, $doc:literal, [$([$($col:literal),+]),+]);* $(;)?
    }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $($(#[$vm])* #[doc = $doc] $variant),* }
        impl $name {
            /// Every check, in report order.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];
            /// Short name.
            pub fn name(self) -> &'static str {
                match self { $($name::$variant => $text),* }
            }
            /// What the check is.
            pub fn doc(self) -> &'static str {
                match self { $($name::$variant => $doc),* }
            }
            /// Groups of columns; each group needs at least one present.
            pub fn needs(self) -> &'static [&'static [&'static str]] {
                match self { $($name::$variant => &[$(&[$($col),+]),+]),* }
            }
        }
        impl $part {
            /// The fields a check needs that this part lacks (empty: the check can run).
            pub fn missing_for(&self, check: $name) -> Vec<Missing> {
                missing_in(&self.to_record(), check.needs())
            }
            /// Every check with what it lacks.
            pub fn checks(&self) -> Vec<CheckStatus> {
                let r = self.to_record();
                $name::ALL
                    .iter()
                    .map(|c| CheckStatus { check: c.name(), doc: c.doc(), missing: missing_in(&r, c.needs()) })
                    .collect()
            }
        }
    };
}

macro_rules! part_struct {
    ($(#[$m:meta])* $name:ident : $cat:path { $($(#[$fm:meta])* $field:ident : $ty:ty,)* }) => {
        $(#[$m])*
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct $name { $($(#[$fm])* pub $field: $ty,)* }

        impl $name {
            /// The table of this type.
            pub const CATEGORY: Category = $cat;
            /// Number of fields (= columns of the table, without `category`).
            pub const FIELD_COUNT: usize = [$(stringify!($field)),*].len();

            /// From a row of its table.
            pub fn from_record(r: &Record) -> Result<Self> {
                if r.category != $cat {
                    return Err(CatalogError::Internal(format!(
                        "a {} row read as a {}", r.category, $cat
                    )));
                }
                Ok(Self {
                    $($field: {
                        let v = r.get(stringify!($field)).ok_or_else(|| {
                            CatalogError::Internal(format!("no field {} in {}", stringify!($field), $cat))
                        })?;
                        <$ty as FieldValue>::from_value(v).ok_or_else(|| {
                            CatalogError::Internal(format!(
                                "{} {:?}: {} holds {:?}", $cat, r.part(), stringify!($field), v
                            ))
                        })?
                    },)*
                })
            }

            /// As a row of its table.
            pub fn to_record(&self) -> Record {
                let mut r = Record::empty($cat);
                $(r.set(stringify!($field), self.$field.to_value());)*
                r
            }
        }

        impl Provenance for $name {
            fn row_source(&self) -> &str {
                &self.source
            }
            fn derived(&self) -> &Derived {
                &self.derived
            }
            fn field_sources(&self) -> &FieldSources {
                &self.field_sources
            }
            fn identity_uncertain(&self) -> bool {
                self.identity_uncertain
            }
            fn without_derived(&self) -> Option<Self> {
                let mut r = self.to_record();
                for column in self.derived.0.keys() {
                    r.set(column, Value::Null);
                }
                r.set("derived", Value::Null);
                Self::from_record(&r).ok()
            }
        }
    };
}

part_struct!(
    /// An electric motor (or an integrated motor + gear actuator).
    Motor: Category::Motor {
        /// The catalog key.
        part: String,
        /// The maker's order number, as printed (not unique: editions of one part share it).
        part_number: Option<String>,
        /// Motor kind (brushless, brushed, frameless, quasi-direct-drive).
        kind: MotorKind,
        /// Manufacturer.
        manufacturer: Option<String>,
        /// Product family (EC 90 flat, EC-i 40, AK80-9, …).
        family: Option<String>,
        /// Variant within the family (sensor, cover, winding, …).
        variant: Option<String>,
        /// Assigned power rating (W; column `assigned_power_W`).
        assigned_power: Option<Power>,
        /// Nominal voltage (V; column `nominal_voltage_V`).
        nominal_voltage: Option<Voltage>,
        /// No-load speed at nominal voltage (rad/s; column `no_load_speed_radps`).
        no_load_speed: Option<AngularVelocity>,
        /// No-load current (A; column `no_load_current_A`).
        no_load_current: Option<Current>,
        /// Nominal speed (rad/s; column `nominal_speed_radps`).
        nominal_speed: Option<AngularVelocity>,
        /// Max. continuous torque.
        nominal_torque: Option<Torque>,
        /// Nominal current, the max. continuous current (A; column `nominal_current_A`).
        nominal_current: Option<Current>,
        /// Stall torque at nominal voltage (N·m; column `stall_torque_Nm`).
        stall_torque: Option<Torque>,
        /// Stall (starting) current (A; column `stall_current_A`).
        stall_current: Option<Current>,
        /// Continuous torque at standstill, as frameless/servo datasheets give it (N·m; column `continuous_stall_torque_Nm`).
        continuous_stall_torque: Option<Torque>,
        /// Continuous current at standstill (A; column `continuous_stall_current_A`).
        continuous_stall_current: Option<Current>,
        /// Peak (momentary, current-limited) torque (N·m; column `peak_torque_Nm`).
        peak_torque: Option<Torque>,
        /// Peak current (A; column `peak_current_A`).
        peak_current: Option<Current>,
        /// Maximum permissible speed (rad/s; column `max_speed_radps`).
        max_speed: Option<AngularVelocity>,
        /// Fraction.
        max_efficiency: Option<f64>,
        /// Torque constant of the motor itself (N·m/A; column `torque_constant_Nm_per_A`).
        torque_constant: Option<TorqueConstant>,
        /// Speed constant (rad/s/V; column `speed_constant_radps_per_V`).
        speed_constant: Option<SpeedConstant>,
        /// Terminal resistance, phase to phase (Ω; column `terminal_resistance_ohm`).
        terminal_resistance: Option<Resistance>,
        /// Terminal inductance, phase to phase (H; column `terminal_inductance_H`).
        terminal_inductance: Option<Inductance>,
        /// Rotor inertia (kg·m²; column `rotor_inertia_kgm2`).
        rotor_inertia: Option<Inertia>,
        /// Thermal resistance winding–housing (K/W; column `thermal_resistance_winding_housing_K_per_W`).
        thermal_resistance_winding_housing: Option<ThermalResistance>,
        /// Thermal resistance housing–ambient (K/W; column `thermal_resistance_housing_ambient_K_per_W`).
        thermal_resistance_housing_ambient: Option<ThermalResistance>,
        /// Thermal time constant of the winding (s; column `thermal_time_constant_winding_s`).
        thermal_time_constant_winding: Option<Time>,
        /// Thermal time constant of the motor (s; column `thermal_time_constant_motor_s`).
        thermal_time_constant_motor: Option<Time>,
        /// Maximum permissible winding temperature (K; column `max_winding_temperature_K`).
        max_winding_temperature: Option<Temperature>,
        /// Number of pole pairs.
        pole_pairs: Option<u32>,
        /// Ratio of a gear built into the actuator; when set, torques and speeds are at its output.
        integrated_ratio: Option<f64>,
        /// Backlash of the integrated gear (rad; column `backlash_rad`).
        backlash: Option<Angle>,
        /// Mass (kg; column `mass_kg`).
        mass: Option<Mass>,
        /// Price in `currency`, as printed.
        price: Option<f64>,
        /// ISO 4217 code of the price.
        currency: Option<String>,
        /// Where the figures come from (document, edition, page, who transcribed them).
        source: String,
        /// Doubts, conventions, figures seen but not stored.
        notes: String,
        /// The row's identity is not established (its notes say why).
        identity_uncertain: bool,
        /// Figures derived by a rule (column → rule and basis).
        derived: Derived,
        /// Figures from another document than `source` (column → source).
        field_sources: FieldSources,
    }
);

checks_enum!(
    /// Sizing checks of a motor.
    MotorCheck for Motor {
        ContinuousTorque => "continuous-torque", "RMS torque against the continuous rating",
            [["nominal_torque_Nm", "continuous_stall_torque_Nm"]];
        PeakTorque => "peak-torque", "peak torque against the peak or stall torque",
            [["peak_torque_Nm", "stall_torque_Nm"]];
        Speed => "speed", "peak speed against the no-load or maximum speed",
            [["no_load_speed_radps", "max_speed_radps"]];
        Electrical => "electrical", "voltage and current needed at the operating points",
            [["nominal_voltage_V"], ["torque_constant_Nm_per_A"], ["terminal_resistance_ohm"]];
        Thermal => "thermal", "steady winding temperature from the copper losses",
            [["thermal_resistance_winding_housing_K_per_W"], ["thermal_resistance_housing_ambient_K_per_W"],
             ["terminal_resistance_ohm"], ["torque_constant_Nm_per_A"], ["max_winding_temperature_K"]];
        ThermalTransient => "thermal-transient", "winding temperature over a duty cycle (two-body model)",
            [["thermal_resistance_winding_housing_K_per_W"], ["thermal_resistance_housing_ambient_K_per_W"],
             ["thermal_time_constant_winding_s"], ["thermal_time_constant_motor_s"],
             ["terminal_resistance_ohm"], ["torque_constant_Nm_per_A"], ["max_winding_temperature_K"]];
        ReflectedInertia => "reflected-inertia", "rotor inertia reflected through the gear (J·N²)",
            [["rotor_inertia_kgm2"]];
        Mass => "mass", "added mass at the joint",
            [["mass_kg"]];
    }
);

impl Motor {
    /// The continuous torque limit: the nominal torque, else the continuous stall torque.
    pub fn continuous_torque(&self) -> Option<Torque> {
        self.nominal_torque.or(self.continuous_stall_torque)
    }
    /// The peak torque limit: the peak torque, else the stall torque.
    pub fn peak_torque_limit(&self) -> Option<Torque> {
        self.peak_torque.or(self.stall_torque)
    }
    /// The speed limit: the maximum permissible speed, else the no-load speed.
    pub fn speed_limit(&self) -> Option<AngularVelocity> {
        self.max_speed.or(self.no_load_speed)
    }
    /// Rotor inertia reflected to the joint through this actuator's integrated gear and an
    /// external reduction `external_ratio` (1 for none): J·(N_int·N_ext)².
    pub fn reflected_inertia(&self, external_ratio: f64) -> Result<Inertia, Vec<Missing>> {
        let n = self.integrated_ratio.unwrap_or(1.0) * external_ratio;
        self.rotor_inertia
            .map(|j| j.reflected_through(n))
            .ok_or_else(|| self.missing_for(MotorCheck::ReflectedInertia))
    }
}

part_struct!(
    /// A gearbox (strain wave, planetary, cycloidal).
    Gearbox: Category::Gearbox {
        /// Exoforge's key of the row: unique over the whole catalog (defaults to part_number).
        part: String,
        /// The maker's order number, as printed (not unique: editions of one part share it).
        part_number: Option<String>,
        /// Gearbox kind (strain-wave, planetary, cycloidal).
        kind: GearboxKind,
        /// Manufacturer.
        manufacturer: Option<String>,
        /// Series (CSG, SHG, CSF-2UH, AF, …).
        series: Option<String>,
        /// Size as printed (14, 20, 042, …).
        size: Option<String>,
        /// Input speed / output speed, ≥ 1.
        ratio: f64,
        /// Rated output torque (N·m; column `rated_torque_Nm`).
        rated_torque: Option<Torque>,
        /// Input speed at which the rated torque is given (rad/s; column `rated_input_speed_radps`).
        rated_input_speed: Option<AngularVelocity>,
        /// Limit for the average load torque (N·m; column `average_torque_limit_Nm`).
        average_torque_limit: Option<Torque>,
        /// Limit for repeated peak torque, start/stop (N·m; column `repeated_peak_torque_Nm`).
        repeated_peak_torque: Option<Torque>,
        /// Limit for momentary peak torque, collision or emergency stop (N·m; column `momentary_peak_torque_Nm`).
        momentary_peak_torque: Option<Torque>,
        /// Maximum input speed (rad/s; column `max_input_speed_radps`).
        max_input_speed: Option<AngularVelocity>,
        /// Limit for the average input speed (rad/s; column `average_input_speed_radps`).
        average_input_speed: Option<AngularVelocity>,
        /// Moment of inertia at the input (kg·m²; column `input_inertia_kgm2`).
        input_inertia: Option<Inertia>,
        /// Torsional stiffness, a single value (N·m/rad; column `torsional_stiffness_Nm_per_rad`).
        torsional_stiffness: Option<RotationalStiffness>,
        /// Strain-wave stiffness curve: end of the K1 region (N·m; column `stiffness_t1_Nm`).
        stiffness_t1: Option<Torque>,
        /// Strain-wave stiffness curve: end of the K2 region (N·m; column `stiffness_t2_Nm`).
        stiffness_t2: Option<Torque>,
        /// Stiffness from 0 to T1 (N·m/rad; column `stiffness_k1_Nm_per_rad`).
        stiffness_k1: Option<RotationalStiffness>,
        /// Stiffness from T1 to T2 (N·m/rad; column `stiffness_k2_Nm_per_rad`).
        stiffness_k2: Option<RotationalStiffness>,
        /// Stiffness above T2 (N·m/rad; column `stiffness_k3_Nm_per_rad`).
        stiffness_k3: Option<RotationalStiffness>,
        /// No-load starting torque at the input (N·m; column `starting_torque_Nm`).
        starting_torque: Option<Torque>,
        /// No-load back-driving torque at the output (N·m; column `backdriving_torque_Nm`).
        backdriving_torque: Option<Torque>,
        /// Backlash (rad; column `backlash_rad`).
        backlash: Option<Angle>,
        /// Fraction.
        efficiency: Option<f64>,
        /// Mass (kg; column `mass_kg`).
        mass: Option<Mass>,
        /// Rated life at the rated torque and input speed (s; column `rated_life_s`).
        rated_life: Option<Time>,
        /// What the rated life means: L10 (90 % survive) or L50 (average life).
        life_convention: Option<LifeConvention>,
        /// Price in `currency`, as printed.
        price: Option<f64>,
        /// ISO 4217 code of the price.
        currency: Option<String>,
        /// Where the figures come from (document, edition, page, who transcribed them).
        source: String,
        /// Doubts, conventions, figures seen but not stored.
        notes: String,
        /// The row's identity is not established (its notes say why).
        identity_uncertain: bool,
        /// Figures derived by a rule (column → rule and basis).
        derived: Derived,
        /// Figures from another document than `source` (column → source).
        field_sources: FieldSources,
    }
);

checks_enum!(
    /// Sizing checks of a gearbox.
    GearboxCheck for Gearbox {
        ContinuousTorque => "continuous-torque", "average output torque against the average torque limit (or rated torque)",
            [["average_torque_limit_Nm", "rated_torque_Nm"]];
        PeakTorque => "peak-torque", "peak output torque against the repeated (or momentary) peak limit",
            [["repeated_peak_torque_Nm", "momentary_peak_torque_Nm"]];
        InputSpeed => "input-speed", "peak input speed against the maximum input speed",
            [["max_input_speed_radps"]];
        AverageInputSpeed => "average-input-speed", "average input speed against its limit",
            [["average_input_speed_radps"]];
        ReflectedInertia => "reflected-inertia", "input inertia added to the motor's",
            [["input_inertia_kgm2"]];
        Stiffness => "stiffness", "joint compliance from the torsional stiffness",
            [["torsional_stiffness_Nm_per_rad", "stiffness_k1_Nm_per_rad"]];
        Efficiency => "efficiency", "motor torque needed through the gear losses",
            [["efficiency"]];
        Life => "life", "life at the load spectrum from the rated life",
            [["rated_life_s"], ["life_convention"], ["rated_torque_Nm"], ["rated_input_speed_radps"]];
        Mass => "mass", "added mass at the joint",
            [["mass_kg"]];
    }
);

/// The torsional stiffness of a gearbox.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stiffness {
    /// One value.
    Linear(RotationalStiffness),
    /// The strain-wave three-slope curve: K1 up to T1, K2 up to T2, K3 above.
    ThreeSlope {
        /// Torque at the end of the K1 region (N·m).
        t1: Torque,
        /// Torque at the end of the K2 region (N·m).
        t2: Torque,
        /// Stiffness from 0 to T1 (N·m/rad).
        k1: RotationalStiffness,
        /// Stiffness from T1 to T2 (N·m/rad).
        k2: RotationalStiffness,
        /// Stiffness above T2 (N·m/rad).
        k3: RotationalStiffness,
    },
}

impl Stiffness {
    /// The wind-up angle at `torque` (magnitude).
    pub fn wind_up(&self, torque: Torque) -> Angle {
        let t = torque.si().abs();
        match *self {
            Stiffness::Linear(k) => Angle::new(t / k.si()),
            Stiffness::ThreeSlope { t1, t2, k1, k2, k3 } => {
                let (t1, t2) = (t1.si(), t2.si());
                let a = if t <= t1 {
                    t / k1.si()
                } else if t <= t2 {
                    t1 / k1.si() + (t - t1) / k2.si()
                } else {
                    t1 / k1.si() + (t2 - t1) / k2.si() + (t - t2) / k3.si()
                };
                Angle::new(a)
            }
        }
    }
}

impl Gearbox {
    /// The stiffness curve if complete, else the single value, else K1 alone (the lowest,
    /// conservative slope).
    pub fn stiffness(&self) -> Option<Stiffness> {
        if let (Some(t1), Some(t2), Some(k1), Some(k2), Some(k3)) = (
            self.stiffness_t1,
            self.stiffness_t2,
            self.stiffness_k1,
            self.stiffness_k2,
            self.stiffness_k3,
        ) {
            return Some(Stiffness::ThreeSlope { t1, t2, k1, k2, k3 });
        }
        self.torsional_stiffness
            .or(self.stiffness_k1)
            .map(Stiffness::Linear)
    }
    /// The continuous output-torque limit: the average torque limit, else the rated torque.
    pub fn continuous_torque(&self) -> Option<Torque> {
        self.average_torque_limit.or(self.rated_torque)
    }
    /// The peak output-torque limit: the repeated peak limit, else the momentary one.
    pub fn peak_torque_limit(&self) -> Option<Torque> {
        self.repeated_peak_torque.or(self.momentary_peak_torque)
    }
}

part_struct!(
    /// A hydraulic cylinder.
    Cylinder: Category::Cylinder {
        /// Exoforge's key of the row: unique over the whole catalog (defaults to part_number).
        part: String,
        /// The maker's order number, as printed (not unique: editions of one part share it).
        part_number: Option<String>,
        /// Manufacturer.
        manufacturer: Option<String>,
        /// Product series, as printed.
        series: Option<String>,
        /// Piston (bore) diameter (m; column `bore_m`).
        bore: Option<Length>,
        /// Rod diameter (m; column `rod_m`).
        rod: Option<Length>,
        /// Stroke (m; column `stroke_m`).
        stroke: Option<Length>,
        /// Length between the mounting points, retracted (m; column `retracted_length_m`).
        retracted_length: Option<Length>,
        /// Maximum working pressure (Pa; column `max_pressure_Pa`).
        max_pressure: Option<Pressure>,
        /// Mass (kg; column `mass_kg`).
        mass: Option<Mass>,
        /// Price in `currency`, as printed.
        price: Option<f64>,
        /// ISO 4217 code of the price.
        currency: Option<String>,
        /// Where the figures come from (document, edition, page, who transcribed them).
        source: String,
        /// Doubts, conventions, figures seen but not stored.
        notes: String,
        /// The row's identity is not established (its notes say why).
        identity_uncertain: bool,
        /// Figures derived by a rule (column → rule and basis).
        derived: Derived,
        /// Figures from another document than `source` (column → source).
        field_sources: FieldSources,
    }
);

checks_enum!(
    /// Sizing checks of a hydraulic cylinder.
    CylinderCheck for Cylinder {
        PushForce => "push-force", "extending force at the maximum pressure",
            [["bore_m"], ["max_pressure_Pa"]];
        PullForce => "pull-force", "retracting force at the maximum pressure (annulus area)",
            [["bore_m"], ["rod_m"], ["max_pressure_Pa"]];
        Stroke => "stroke", "joint range from the stroke and the mounting geometry",
            [["stroke_m"], ["retracted_length_m"]];
        Mass => "mass", "added mass",
            [["mass_kg"]];
    }
);

impl Cylinder {
    /// Extending force at the maximum pressure, p·π·bore²/4, in N.
    pub fn push_force_n(&self) -> Option<f64> {
        let (d, p) = (self.bore?.si(), self.max_pressure?.si());
        Some(p * std::f64::consts::PI * d * d / 4.0)
    }
    /// Retracting force at the maximum pressure, p·π·(bore² − rod²)/4, in N.
    pub fn pull_force_n(&self) -> Option<f64> {
        let (d, r, p) = (self.bore?.si(), self.rod?.si(), self.max_pressure?.si());
        Some(p * std::f64::consts::PI * (d * d - r * r) / 4.0)
    }
}

part_struct!(
    /// A rotary hydraulic actuator (vane motor, rotary motor).
    RotaryHydraulic: Category::RotaryHydraulic {
        /// Exoforge's key of the row: unique over the whole catalog (defaults to part_number).
        part: String,
        /// The maker's order number, as printed (not unique: editions of one part share it).
        part_number: Option<String>,
        /// Manufacturer.
        manufacturer: Option<String>,
        /// Product series, as printed.
        series: Option<String>,
        /// Displaced volume per radian (m³/rad; column `displacement_m3_per_rad`).
        displacement: Option<Displacement>,
        /// Maximum working pressure (Pa; column `max_pressure_Pa`).
        max_pressure: Option<Pressure>,
        /// Maximum output torque (N·m; column `max_torque_Nm`).
        max_torque: Option<Torque>,
        /// Range of rotation of a vane motor (rad; column `rotation_range_rad`).
        rotation_range: Option<Angle>,
        /// Mass (kg; column `mass_kg`).
        mass: Option<Mass>,
        /// Price in `currency`, as printed.
        price: Option<f64>,
        /// ISO 4217 code of the price.
        currency: Option<String>,
        /// Where the figures come from (document, edition, page, who transcribed them).
        source: String,
        /// Doubts, conventions, figures seen but not stored.
        notes: String,
        /// The row's identity is not established (its notes say why).
        identity_uncertain: bool,
        /// Figures derived by a rule (column → rule and basis).
        derived: Derived,
        /// Figures from another document than `source` (column → source).
        field_sources: FieldSources,
    }
);

checks_enum!(
    /// Sizing checks of a rotary hydraulic actuator.
    RotaryHydraulicCheck for RotaryHydraulic {
        Torque => "torque", "peak joint torque against the maximum torque",
            [["max_torque_Nm"]];
        Flow => "flow", "oil flow at the joint speed (displacement × speed)",
            [["displacement_m3_per_rad"]];
        Pressure => "pressure", "supply pressure needed for a torque",
            [["displacement_m3_per_rad"], ["max_pressure_Pa"]];
        Mass => "mass", "added mass",
            [["mass_kg"]];
    }
);

part_struct!(
    /// A torsion spring for a series elastic actuator.
    TorsionSpring: Category::Spring {
        /// Exoforge's key of the row: unique over the whole catalog (defaults to part_number).
        part: String,
        /// The maker's order number, as printed (not unique: editions of one part share it).
        part_number: Option<String>,
        /// Manufacturer.
        manufacturer: Option<String>,
        /// Product series, as printed.
        series: Option<String>,
        /// Nominal torsional stiffness (N·m/rad; column `stiffness_Nm_per_rad`).
        stiffness: Option<RotationalStiffness>,
        /// Lowest stiffness of a printed range (N·m/rad; column `stiffness_min_Nm_per_rad`).
        stiffness_min: Option<RotationalStiffness>,
        /// Highest stiffness of a printed range (N·m/rad; column `stiffness_max_Nm_per_rad`).
        stiffness_max: Option<RotationalStiffness>,
        /// Maximum deflection (rad; column `max_deflection_rad`).
        max_deflection: Option<Angle>,
        /// Maximum torque (N·m; column `max_torque_Nm`).
        max_torque: Option<Torque>,
        /// Mass (kg; column `mass_kg`).
        mass: Option<Mass>,
        /// Price in `currency`, as printed.
        price: Option<f64>,
        /// ISO 4217 code of the price.
        currency: Option<String>,
        /// Where the figures come from (document, edition, page, who transcribed them).
        source: String,
        /// Doubts, conventions, figures seen but not stored.
        notes: String,
        /// The row's identity is not established (its notes say why).
        identity_uncertain: bool,
        /// Figures derived by a rule (column → rule and basis).
        derived: Derived,
        /// Figures from another document than `source` (column → source).
        field_sources: FieldSources,
    }
);

checks_enum!(
    /// Sizing checks of a torsion spring.
    SpringCheck for TorsionSpring {
        Stiffness => "stiffness", "torque resolution and bandwidth from the stiffness (or its range)",
            [["stiffness_Nm_per_rad", "stiffness_min_Nm_per_rad"]];
        Deflection => "deflection", "peak torque against stiffness × maximum deflection",
            [["max_deflection_rad"]];
        Mass => "mass", "added mass",
            [["mass_kg"]];
    }
);

impl TorsionSpring {
    /// The printed stiffness range (min, max); a single value gives (k, k).
    pub fn stiffness_range(&self) -> Option<(RotationalStiffness, RotationalStiffness)> {
        match (self.stiffness_min, self.stiffness_max, self.stiffness) {
            (Some(a), Some(b), _) => Some((a, b)),
            (_, _, Some(k)) => Some((k, k)),
            _ => None,
        }
    }
}

/// Any part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "category", rename_all = "kebab-case")]
pub enum Part {
    /// A row of `motors`.
    Motor(Motor),
    /// A row of `gearboxes`.
    Gearbox(Gearbox),
    /// A row of `hydraulic_cylinders`.
    Cylinder(Cylinder),
    /// A row of `rotary_hydraulic_actuators`.
    RotaryHydraulic(RotaryHydraulic),
    /// A row of `torsion_springs`.
    Spring(TorsionSpring),
}

impl Part {
    /// The table it belongs to.
    pub fn category(&self) -> Category {
        match self {
            Part::Motor(_) => Category::Motor,
            Part::Gearbox(_) => Category::Gearbox,
            Part::Cylinder(_) => Category::Cylinder,
            Part::RotaryHydraulic(_) => Category::RotaryHydraulic,
            Part::Spring(_) => Category::Spring,
        }
    }
    /// The catalog key.
    pub fn key(&self) -> &str {
        match self {
            Part::Motor(p) => &p.part,
            Part::Gearbox(p) => &p.part,
            Part::Cylinder(p) => &p.part,
            Part::RotaryHydraulic(p) => &p.part,
            Part::Spring(p) => &p.part,
        }
    }
    /// From a row of any table, by its category; [`CatalogError::Internal`] if a field is
    /// missing or of the wrong type.
    pub fn from_record(r: &Record) -> Result<Self> {
        Ok(match r.category {
            Category::Motor => Part::Motor(Motor::from_record(r)?),
            Category::Gearbox => Part::Gearbox(Gearbox::from_record(r)?),
            Category::Cylinder => Part::Cylinder(Cylinder::from_record(r)?),
            Category::RotaryHydraulic => Part::RotaryHydraulic(RotaryHydraulic::from_record(r)?),
            Category::Spring => Part::Spring(TorsionSpring::from_record(r)?),
        })
    }
    /// As a row of its table.
    pub fn to_record(&self) -> Record {
        match self {
            Part::Motor(p) => p.to_record(),
            Part::Gearbox(p) => p.to_record(),
            Part::Cylinder(p) => p.to_record(),
            Part::RotaryHydraulic(p) => p.to_record(),
            Part::Spring(p) => p.to_record(),
        }
    }
    /// Every sizing check of the part with what it lacks.
    pub fn checks(&self) -> Vec<CheckStatus> {
        match self {
            Part::Motor(p) => p.checks(),
            Part::Gearbox(p) => p.checks(),
            Part::Cylinder(p) => p.checks(),
            Part::RotaryHydraulic(p) => p.checks(),
            Part::Spring(p) => p.checks(),
        }
    }
}

macro_rules! each_part {
    ($self:expr, $p:ident => $e:expr) => {
        match $self {
            Part::Motor($p) => $e,
            Part::Gearbox($p) => $e,
            Part::Cylinder($p) => $e,
            Part::RotaryHydraulic($p) => $e,
            Part::Spring($p) => $e,
        }
    };
}

impl Provenance for Part {
    fn row_source(&self) -> &str {
        each_part!(self, p => p.row_source())
    }
    fn derived(&self) -> &Derived {
        each_part!(self, p => p.derived())
    }
    fn field_sources(&self) -> &FieldSources {
        each_part!(self, p => p.field_sources())
    }
    fn identity_uncertain(&self) -> bool {
        each_part!(self, p => p.identity_uncertain())
    }
    fn without_derived(&self) -> Option<Self> {
        each_part!(self, p => p.without_derived().map(Part::from))
    }
}

impl From<Motor> for Part {
    fn from(p: Motor) -> Self {
        Part::Motor(p)
    }
}
impl From<Gearbox> for Part {
    fn from(p: Gearbox) -> Self {
        Part::Gearbox(p)
    }
}
impl From<Cylinder> for Part {
    fn from(p: Cylinder) -> Self {
        Part::Cylinder(p)
    }
}
impl From<RotaryHydraulic> for Part {
    fn from(p: RotaryHydraulic) -> Self {
        Part::RotaryHydraulic(p)
    }
}
impl From<TorsionSpring> for Part {
    fn from(p: TorsionSpring) -> Self {
        Part::Spring(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structs_cover_every_column_and_checks_name_real_columns() {
        assert_eq!(Motor::FIELD_COUNT, Category::Motor.fields().len());
        assert_eq!(Gearbox::FIELD_COUNT, Category::Gearbox.fields().len());
        assert_eq!(Cylinder::FIELD_COUNT, Category::Cylinder.fields().len());
        assert_eq!(
            RotaryHydraulic::FIELD_COUNT,
            Category::RotaryHydraulic.fields().len()
        );
        assert_eq!(TorsionSpring::FIELD_COUNT, Category::Spring.fields().len());
        let all: Vec<(Category, &[&[&str]])> = MotorCheck::ALL
            .iter()
            .map(|c| (Category::Motor, c.needs()))
            .chain(
                GearboxCheck::ALL
                    .iter()
                    .map(|c| (Category::Gearbox, c.needs())),
            )
            .chain(
                CylinderCheck::ALL
                    .iter()
                    .map(|c| (Category::Cylinder, c.needs())),
            )
            .chain(
                RotaryHydraulicCheck::ALL
                    .iter()
                    .map(|c| (Category::RotaryHydraulic, c.needs())),
            )
            .chain(
                SpringCheck::ALL
                    .iter()
                    .map(|c| (Category::Spring, c.needs())),
            )
            .collect();
        for (cat, needs) in all {
            for col in needs.iter().flat_map(|g| g.iter()) {
                assert!(
                    cat.fields().iter().any(|f| f.column == *col),
                    "{cat}: {col}"
                );
            }
        }
    }

    #[test]
    fn missing_fields_per_check() {
        let mut r = Record::empty(Category::Motor);
        r.set("part", Value::Text("m".into()));
        r.set("kind", Value::Text("brushless".into()));
        r.set("source", Value::Text("s".into()));
        r.set("notes", Value::Text(String::new()));
        r.set("nominal_torque", Value::Real(0.4));
        r.set("thermal_resistance_winding_housing", Value::Real(2.0));
        let m = Motor::from_record(&r).unwrap();
        assert!(m.missing_for(MotorCheck::ContinuousTorque).is_empty());
        let thermal: Vec<String> = m
            .missing_for(MotorCheck::Thermal)
            .iter()
            .map(|x| x.to_string())
            .collect();
        assert_eq!(
            thermal,
            [
                "thermal_resistance_housing_ambient_K_per_W",
                "terminal_resistance_ohm",
                "torque_constant_Nm_per_A",
                "max_winding_temperature_K"
            ]
        );
        assert_eq!(
            m.reflected_inertia(100.0).unwrap_err()[0].to_string(),
            "rotor_inertia_kgm2"
        );
        assert_eq!(m.to_record(), r);
    }

    #[test]
    fn three_slope_wind_up() {
        let s = Stiffness::ThreeSlope {
            t1: Torque::new(7.0),
            t2: Torque::new(25.0),
            k1: RotationalStiffness::new(1.3e4),
            k2: RotationalStiffness::new(1.8e4),
            k3: RotationalStiffness::new(2.3e4),
        };
        let a = s.wind_up(Torque::new(30.0)).si();
        assert!((a - (7.0 / 1.3e4 + 18.0 / 1.8e4 + 5.0 / 2.3e4)).abs() < 1e-15);
        assert!((s.wind_up(Torque::new(-3.5)).si() - 3.5 / 1.3e4).abs() < 1e-15);
    }
}
