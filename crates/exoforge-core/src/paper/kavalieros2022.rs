//! Kavalieros D, Kapothanasis E, Kakarountas A, Loukopoulos T (2022) *Methodology for Selecting
//! the Appropriate Electric Motor for Robotic Modular Systems for Lower Extremities*.
//! Healthcare 10:2054, doi:10.3390/healthcare10102054, section 2.4: the mass rule, eq. (1), and
//! the joint-torque equations (2)–(4), replicated **exactly as printed**, next to Exoforge's own
//! model of the same person wearing the same exoskeleton. `docs/kavalieros2022.md` lists, term
//! by term, where the printed equations and tables are dimensionally or physically wrong.
//!
//! # The printed method
//!
//! Eq. (1), for every segment mass: `m = t_m + m_ex × Coef`, with t_m the total body mass,
//! m_ex = "total mass robotic exoskeleton − mass actuator" and Coef the segment's coefficient of
//! Table 4 (Dempster per Plagenhoef) or Table 5 (Zatsiorsky as modified by de Leva). Segment
//! lengths l = "length relative to height" × stature. Then, with g = 9.81 m/s²:
//!
//! ```text
//! T1 = m_hip g sin θ1 + m1 g sin θ1 (l1/2) + (m4 + m_knee) g sin θ1 l1
//!    + m2 g (sin θ1 l1 + sin θ2 l2/2) + m3 g (sin θ1 l1 + sin θ2 l2 + cos θ3 (l3/2))
//!    + (m3 + m_Ankle) g (sin θ1 l1 + sin θ2 l2)                                        (2)
//! T2 = m_knee g sin θ2 + m2 g sin θ2 (l2/2) + (m3 + m_Ankle) g (sin θ1 l1 + sin θ2 l2)
//!    + m3 g (sin θ2 l2 + cos θ3 (l3/2))                                                (3)
//! T3 = m_Ankle g sin θ3 + m3 g cos θ3 (l3/2)                                           (4)
//! ```
//!
//! m1 thigh, m2 shank ("lower leg"), m3 foot, m4 the "knee" row of Tables 4/5 (thigh + shank),
//! m_hip, m_knee, m_Ankle the actuator masses; l1 thigh, l2 shank, l3 foot length.
//!
//! # Readings (the paper leaves these open)
//!
//! - **Angles.** The paper calls them the angles of the joints (θ_hip, θ_knee, θ_ankle) but does
//!   not define them, and the GitHub code it cites (its reference 19) was not available to us. The
//!   equations are only geometry if θ1 and θ2 are the *absolute* angles of the thigh and the
//!   shank from the vertical (the knee sits l1 sin θ1 ahead of the hip, the ankle
//!   l1 sin θ1 + l2 sin θ2), forward positive, and θ3 is the foot's angle from the horizontal
//!   (its CoM lever is (l3/2) cos θ3), toes up positive. That is the reading used here
//!   ([`PaperAngles`]); with the pelvis upright, θ1 = hip flexion, θ2 = hip − knee flexion and
//!   θ3 = hip − knee + ankle dorsiflexion ([`PaperAngles::from_joint_angles`]).
//! - **m_ex** = exoskeleton total mass − (m_hip + m_knee + m_Ankle): the frame without the three
//!   actuators of the leg.
//! - **Table 4 has no shank row**: its shank mass fraction is taken as "Knee" − "Thigh" and its
//!   shank length as 0.246 × stature (Drillis & Contini via Winter 2009, as Exoforge's Dempster
//!   table); both are marked as fill-ins in [`PaperCoefficients`].
//! - **Table 5's lengths** are printed in a column "Length relative to height" but are de Leva's
//!   mean lengths in metres; *as printed* they are multiplied by the stature (0.422 × 1.80 m =
//!   0.76 m for a male thigh).
//! - Units: the actuator terms m·g·sin θ are forces (N) added to moments (N·m). They are kept
//!   apart in [`PaperJointTorque`] and summed only in `printed_sum_nm_plus_n` (a number, not a
//!   quantity).
//!
//! # Exoforge's side
//!
//! The same person from Exoforge's own body-segment table ([`ExoforgeOptions::bsp`]; by default
//! de Leva 1996 for Table 5 and Dempster/Winter for Table 4), [`leg_chain`], and an
//! [`Exoskeleton`] built as the paper's rule intends: the frame mass m_ex is spread over the
//! segments in proportion to the body's own mass distribution — each leg segment carries
//! m_ex × (segment mass / body mass), placed at the segment's CoM with the segment's radius of
//! gyration (a scaled copy of the segment), and the rest of m_ex sits on the pelvis at the hip
//! (it exerts no torque on the swinging leg) — and each actuator is a point mass at its joint
//! centre, on the proximal segment by default ([`ExoforgeOptions::actuator_mount`]), with no
//! reflected inertia. Torques are those of the swing leg hanging from a fixed, upright pelvis
//! ([`LegDynamics::support_swing`] without a support share), static (gravity only) and dynamic
//! (with the given joint velocities and accelerations), in Exoforge's convention: hip flexion,
//! knee flexion, ankle dorsiflexion positive. The paper's T1, T2 and T3 are the moments holding
//! the leg up when it is in front of the body: compare T1 with τ_hip, **T2 with −τ_knee** (an
//! extensor moment) and T3 with τ_ankle.

use crate::anthropometry::{
    bundled_table, segment_parameters, AnthropometryError, BspModel, Segment, Sex, SubjectInput,
    SubjectParameters,
};
use crate::exoskeleton::{Actuator, Exoskeleton, ExoskeletonError, MassElement, Mount};
use crate::gait::phases::{
    Coordinate, DynamicsMode, LegDynamics, LegDynamicsError, LegState, LegTorques,
};
use crate::spatial::Vec3;
use crate::template::human::{leg_chain, HumanChainError};
use crate::template::SagittalChain;
use serde::Serialize;
use thiserror::Error;

/// Gravitational acceleration the paper uses (m/s²), also used for Exoforge's side.
pub const G_MPS2: f64 = 9.81;

/// Shank length fraction of stature filled in for Table 4, which has no shank row: Drillis &
/// Contini (1966) via Winter (2009) Fig. 4.1, knee height 0.285 − ankle height 0.039.
pub const TABLE4_SHANK_LENGTH_FILL_IN: f64 = 0.246;

/// The paper's body-segment coefficient tables, as printed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PaperBspTable {
    /// Table 4, "Dempster", based on Plagenhoef et al. (1983): thigh, knee (thigh + shank) and
    /// foot rows only.
    Table4Dempster,
    /// Table 5, "Zatsiorsky, as modified by de Leva": thigh, shank, knee and foot rows, with its
    /// errors (lengths in m under "relative to height", knee row's sexes swapped, shank CoM of
    /// the KJC–LMAL shank).
    Table5ZatsiorskyDeLeva,
}

impl PaperBspTable {
    /// Exoforge's bundled table closest to this one.
    pub fn exoforge_counterpart(self) -> BspModel {
        match self {
            PaperBspTable::Table4Dempster => BspModel::DempsterWinter2009,
            PaperBspTable::Table5ZatsiorskyDeLeva => BspModel::DeLeva1996,
        }
    }
}

/// One sex column of a paper table, as printed (fractions; lengths as "relative to height").
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperCoefficients {
    /// Thigh mass / body mass.
    pub thigh_mass_fraction: f64,
    /// Shank ("lower leg") mass / body mass.
    pub shank_mass_fraction: f64,
    /// True if the shank mass fraction is not printed but derived ("Knee" − "Thigh", Table 4).
    pub shank_mass_fraction_derived: bool,
    /// The "Knee" row (thigh + shank), used for m4.
    pub knee_mass_fraction: f64,
    /// Foot mass / body mass.
    pub foot_mass_fraction: f64,
    /// "Centre of mass / segment length" (the torque equations never use them: they put every
    /// CoM at mid-segment).
    pub thigh_com_fraction: Option<f64>,
    /// Shank "centre of mass / segment length", if printed.
    pub shank_com_fraction: Option<f64>,
    /// Foot "centre of mass / segment length", if printed.
    pub foot_com_fraction: Option<f64>,
    /// "Length relative to height" as printed (Table 5: absolute lengths in m).
    pub thigh_length_coef: f64,
    /// Shank "length relative to height" (Table 4: the fill-in [`TABLE4_SHANK_LENGTH_FILL_IN`]).
    pub shank_length_coef: f64,
    /// True if the shank length is not printed but filled in ([`TABLE4_SHANK_LENGTH_FILL_IN`]).
    pub shank_length_filled_in: bool,
    /// Foot "length relative to height" as printed.
    pub foot_length_coef: f64,
}

/// The coefficients of `table` for `sex`, exactly as printed in the paper.
pub fn coefficients(table: PaperBspTable, sex: Sex) -> PaperCoefficients {
    match (table, sex) {
        // Table 4: Thigh 0.1050 / 0.1175, Knee 0.1525 / 0.1710, Foot 0.0143 / 0.0133
        // (female / male); CoM 0.428 / 0.433 and 0.500 / 0.500; length 0.242 / 0.245 and
        // 0.151 / 0.152.
        (PaperBspTable::Table4Dempster, Sex::Female) => PaperCoefficients {
            thigh_mass_fraction: 0.1050,
            shank_mass_fraction: 0.1525 - 0.1050,
            shank_mass_fraction_derived: true,
            knee_mass_fraction: 0.1525,
            foot_mass_fraction: 0.0143,
            thigh_com_fraction: Some(0.428),
            shank_com_fraction: None,
            foot_com_fraction: Some(0.500),
            thigh_length_coef: 0.242,
            shank_length_coef: TABLE4_SHANK_LENGTH_FILL_IN,
            shank_length_filled_in: true,
            foot_length_coef: 0.151,
        },
        (PaperBspTable::Table4Dempster, Sex::Male) => PaperCoefficients {
            thigh_mass_fraction: 0.1175,
            shank_mass_fraction: 0.1710 - 0.1175,
            shank_mass_fraction_derived: true,
            knee_mass_fraction: 0.1710,
            foot_mass_fraction: 0.0133,
            thigh_com_fraction: Some(0.433),
            shank_com_fraction: None,
            foot_com_fraction: Some(0.500),
            thigh_length_coef: 0.245,
            shank_length_coef: TABLE4_SHANK_LENGTH_FILL_IN,
            shank_length_filled_in: true,
            foot_length_coef: 0.152,
        },
        // Table 5: Thigh 0.1478 / 0.1416, Shank 0.0481 / 0.0433, knee 0.1849 / 0.1959, Foot
        // 0.0129 / 0.0137; CoM 0.3612 / 0.4095, 0.4416 / 0.4459, 0.4014 / 0.4415; "length
        // relative to height" 0.3685 / 0.422, 0.4323 / 0.434, 0.2283 / 0.258.
        (PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Female) => PaperCoefficients {
            thigh_mass_fraction: 0.1478,
            shank_mass_fraction: 0.0481,
            shank_mass_fraction_derived: false,
            knee_mass_fraction: 0.1849,
            foot_mass_fraction: 0.0129,
            thigh_com_fraction: Some(0.3612),
            shank_com_fraction: Some(0.4416),
            foot_com_fraction: Some(0.4014),
            thigh_length_coef: 0.3685,
            shank_length_coef: 0.4323,
            shank_length_filled_in: false,
            foot_length_coef: 0.2283,
        },
        (PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Male) => PaperCoefficients {
            thigh_mass_fraction: 0.1416,
            shank_mass_fraction: 0.0433,
            shank_mass_fraction_derived: false,
            knee_mass_fraction: 0.1959,
            foot_mass_fraction: 0.0137,
            thigh_com_fraction: Some(0.4095),
            shank_com_fraction: Some(0.4459),
            foot_com_fraction: Some(0.4415),
            thigh_length_coef: 0.422,
            shank_length_coef: 0.434,
            shank_length_filled_in: false,
            foot_length_coef: 0.258,
        },
    }
}

/// θ1, θ2, θ3 of eq. (2)–(4) (rad), read as absolute segment angles: θ1 thigh and θ2 shank from
/// the vertical, forward positive; θ3 foot from the horizontal, toes up positive (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PaperAngles {
    /// θ1: thigh from the vertical, forward positive (rad).
    pub theta1_rad: f64,
    /// θ2: shank from the vertical, forward positive (rad).
    pub theta2_rad: f64,
    /// θ3: foot from the horizontal, toes up positive (rad).
    pub theta3_rad: f64,
}

impl PaperAngles {
    /// From Exoforge joint angles (rad; hip flexion, knee flexion, ankle dorsiflexion) with the
    /// pelvis upright: θ1 = hip, θ2 = hip − knee, θ3 = hip − knee + ankle.
    pub fn from_joint_angles(hip_rad: f64, knee_rad: f64, ankle_rad: f64) -> Self {
        Self {
            theta1_rad: hip_rad,
            theta2_rad: hip_rad - knee_rad,
            theta3_rad: hip_rad - knee_rad + ankle_rad,
        }
    }

    /// The Exoforge joint angles (hip, knee, ankle; rad) of these segment angles, pelvis upright.
    pub fn joint_angles_rad(&self) -> [f64; 3] {
        [
            self.theta1_rad,
            self.theta1_rad - self.theta2_rad,
            self.theta3_rad - self.theta2_rad,
        ]
    }
}

/// The inputs of the paper's method for one person, one exoskeleton and one posture.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PaperInputs {
    /// Sex column of the table used.
    pub sex: Sex,
    /// Stature (m), in (0.5, 2.5].
    pub stature_m: f64,
    /// Total body mass t_m (kg), in (10, 400].
    pub body_mass_kg: f64,
    /// Total exoskeleton mass (kg), actuators included, in [0, 200].
    pub exo_total_mass_kg: f64,
    /// m_hip, m_knee, m_Ankle (kg), each in [0, 50], together at most the exoskeleton's mass.
    pub actuator_hip_kg: f64,
    /// m_knee (kg).
    pub actuator_knee_kg: f64,
    /// m_Ankle (kg).
    pub actuator_ankle_kg: f64,
    /// Table 4 or Table 5.
    pub table: PaperBspTable,
    /// The posture.
    pub angles: PaperAngles,
}

/// Input errors; each names the field, the value and the allowed range.
#[derive(Debug, Error, PartialEq)]
pub enum PaperError {
    /// A number outside its allowed range (or not finite).
    #[error("{field} = {} is out of range: allowed {allowed}", crate::number::compact(*value))]
    OutOfRange {
        /// Name of the input field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// m_hip + m_knee + m_Ankle exceed the exoskeleton's total mass (m_ex would be negative).
    #[error(
        "actuator masses hip {hip_kg} + knee {knee_kg} + ankle {ankle_kg} kg exceed \
         exo_total_mass_kg = {total_kg} kg: allowed at most the exoskeleton's total mass \
         (m_ex = total − actuators ≥ 0)"
    )]
    ActuatorsExceedExoMass {
        /// m_hip (kg).
        hip_kg: f64,
        /// m_knee (kg).
        knee_kg: f64,
        /// m_Ankle (kg).
        ankle_kg: f64,
        /// Total exoskeleton mass (kg).
        total_kg: f64,
    },
    /// The subject's body-segment parameters could not be computed.
    #[error(transparent)]
    Anthropometry(#[from] AnthropometryError),
    /// The leg chain could not be built.
    #[error(transparent)]
    HumanChain(#[from] HumanChainError),
    /// The exoskeleton could not be applied to the leg chain.
    #[error(transparent)]
    Exoskeleton(#[from] ExoskeletonError),
    /// The swing-leg dynamics failed.
    #[error(transparent)]
    LegDynamics(#[from] LegDynamicsError),
}

fn check(
    field: &'static str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    allowed: &'static str,
) -> Result<(), PaperError> {
    if value.is_finite() && ok(value) {
        Ok(())
    } else {
        Err(PaperError::OutOfRange {
            field,
            value,
            allowed,
        })
    }
}

const ANGLE_RANGE: &str = "[−2π, 2π] rad, finite";

fn check_angle(field: &'static str, value: f64) -> Result<(), PaperError> {
    let two_pi = 2.0 * std::f64::consts::PI;
    check(field, value, |v| v.abs() <= two_pi, ANGLE_RANGE)
}

impl PaperAngles {
    fn validate(&self) -> Result<(), PaperError> {
        check_angle("theta1_rad", self.theta1_rad)?;
        check_angle("theta2_rad", self.theta2_rad)?;
        check_angle("theta3_rad", self.theta3_rad)
    }
}

impl PaperInputs {
    /// Check every field's range (see the field docs).
    pub fn validate(&self) -> Result<(), PaperError> {
        // The anthropometry's ranges.
        use crate::anthropometry::{
            MAX_BODY_MASS_KG, MAX_STATURE_M, MIN_BODY_MASS_KG, MIN_STATURE_M,
        };
        check(
            "stature_m",
            self.stature_m,
            |v| v > MIN_STATURE_M && v <= MAX_STATURE_M,
            "(0.5, 2.5] m, finite",
        )?;
        check(
            "body_mass_kg",
            self.body_mass_kg,
            |v| v > MIN_BODY_MASS_KG && v <= MAX_BODY_MASS_KG,
            "(10, 400] kg, finite",
        )?;
        check(
            "exo_total_mass_kg",
            self.exo_total_mass_kg,
            |v| (0.0..=200.0).contains(&v),
            "[0, 200] kg, finite",
        )?;
        let actuator = |v: f64| (0.0..=50.0).contains(&v);
        const ACTUATOR: &str = "[0, 50] kg, finite";
        check("actuator_hip_kg", self.actuator_hip_kg, actuator, ACTUATOR)?;
        check(
            "actuator_knee_kg",
            self.actuator_knee_kg,
            actuator,
            ACTUATOR,
        )?;
        check(
            "actuator_ankle_kg",
            self.actuator_ankle_kg,
            actuator,
            ACTUATOR,
        )?;
        if self.exo_frame_mass_kg() < 0.0 {
            return Err(PaperError::ActuatorsExceedExoMass {
                hip_kg: self.actuator_hip_kg,
                knee_kg: self.actuator_knee_kg,
                ankle_kg: self.actuator_ankle_kg,
                total_kg: self.exo_total_mass_kg,
            });
        }
        self.angles.validate()
    }

    /// m_ex = exoskeleton total mass − the three actuator masses (kg).
    pub fn exo_frame_mass_kg(&self) -> f64 {
        self.exo_total_mass_kg
            - self.actuator_hip_kg
            - self.actuator_knee_kg
            - self.actuator_ankle_kg
    }
}

/// Segment masses by eq. (1) as printed and segment lengths as printed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperSegmentValues {
    /// m_ex (kg).
    pub exo_frame_mass_kg: f64,
    /// m1 = t_m + m_ex × Coef_thigh (kg).
    pub m1_thigh_kg: f64,
    /// m2 = t_m + m_ex × Coef_shank (kg).
    pub m2_shank_kg: f64,
    /// m3 = t_m + m_ex × Coef_foot (kg).
    pub m3_foot_kg: f64,
    /// m4 = t_m + m_ex × Coef_knee (kg).
    pub m4_knee_kg: f64,
    /// l = "length relative to height" × stature (m).
    pub l1_thigh_m: f64,
    /// l2 shank (m).
    pub l2_shank_m: f64,
    /// l3 foot (m).
    pub l3_foot_m: f64,
}

/// Eq. (1) exactly as printed, m = t_m + m_ex × Coef, for m1…m4, and the printed lengths.
pub fn paper_segment_values(inputs: &PaperInputs) -> Result<PaperSegmentValues, PaperError> {
    inputs.validate()?;
    let c = coefficients(inputs.table, inputs.sex);
    let t_m = inputs.body_mass_kg;
    let m_ex = inputs.exo_frame_mass_kg();
    let eq1 = |coef: f64| t_m + m_ex * coef;
    let h = inputs.stature_m;
    Ok(PaperSegmentValues {
        exo_frame_mass_kg: m_ex,
        m1_thigh_kg: eq1(c.thigh_mass_fraction),
        m2_shank_kg: eq1(c.shank_mass_fraction),
        m3_foot_kg: eq1(c.foot_mass_fraction),
        m4_knee_kg: eq1(c.knee_mass_fraction),
        l1_thigh_m: c.thigh_length_coef * h,
        l2_shank_m: c.shank_length_coef * h,
        l3_foot_m: c.foot_length_coef * h,
    })
}

/// Everything eq. (2)–(4) takes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Eq2to4Terms {
    /// m1 thigh (kg).
    pub m1_thigh_kg: f64,
    /// m2 shank (kg).
    pub m2_shank_kg: f64,
    /// m3 foot (kg).
    pub m3_foot_kg: f64,
    /// m4, the "knee" row (thigh + shank) (kg).
    pub m4_knee_kg: f64,
    /// m_hip, the hip actuator (kg).
    pub m_hip_kg: f64,
    /// m_knee, the knee actuator (kg).
    pub m_knee_kg: f64,
    /// m_Ankle, the ankle actuator (kg).
    pub m_ankle_kg: f64,
    /// l1 thigh length (m).
    pub l1_thigh_m: f64,
    /// l2 shank length (m).
    pub l2_shank_m: f64,
    /// l3 foot length (m).
    pub l3_foot_m: f64,
    /// θ1, θ2, θ3 of the posture.
    pub angles: PaperAngles,
    /// g (m/s²).
    pub g_mps2: f64,
}

impl Eq2to4Terms {
    /// The terms of `inputs` with its eq. (1) masses and printed lengths.
    pub fn as_printed(inputs: &PaperInputs) -> Result<Self, PaperError> {
        let v = paper_segment_values(inputs)?;
        Ok(Self {
            m1_thigh_kg: v.m1_thigh_kg,
            m2_shank_kg: v.m2_shank_kg,
            m3_foot_kg: v.m3_foot_kg,
            m4_knee_kg: v.m4_knee_kg,
            m_hip_kg: inputs.actuator_hip_kg,
            m_knee_kg: inputs.actuator_knee_kg,
            m_ankle_kg: inputs.actuator_ankle_kg,
            l1_thigh_m: v.l1_thigh_m,
            l2_shank_m: v.l2_shank_m,
            l3_foot_m: v.l3_foot_m,
            angles: inputs.angles,
            g_mps2: G_MPS2,
        })
    }

    fn validate(&self) -> Result<(), PaperError> {
        const MASS: &str = "[0, 1000] kg, finite";
        let mass = |v: f64| (0.0..=1000.0).contains(&v);
        check("m1_thigh_kg", self.m1_thigh_kg, mass, MASS)?;
        check("m2_shank_kg", self.m2_shank_kg, mass, MASS)?;
        check("m3_foot_kg", self.m3_foot_kg, mass, MASS)?;
        check("m4_knee_kg", self.m4_knee_kg, mass, MASS)?;
        check("m_hip_kg", self.m_hip_kg, mass, MASS)?;
        check("m_knee_kg", self.m_knee_kg, mass, MASS)?;
        check("m_ankle_kg", self.m_ankle_kg, mass, MASS)?;
        const LENGTH: &str = "(0, 5] m, finite";
        let length = |v: f64| v > 0.0 && v <= 5.0;
        check("l1_thigh_m", self.l1_thigh_m, length, LENGTH)?;
        check("l2_shank_m", self.l2_shank_m, length, LENGTH)?;
        check("l3_foot_m", self.l3_foot_m, length, LENGTH)?;
        check(
            "g_mps2",
            self.g_mps2,
            |v| v > 0.0 && v <= 100.0,
            "(0, 100] m/s², finite",
        )?;
        self.angles.validate()
    }
}

/// One of T1, T2, T3 as printed, split by units.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PaperJointTorque {
    /// The terms that are moments, mass × g × lever (N·m).
    pub moment_terms_nm: f64,
    /// The leading actuator term m_actuator × g × sin θ: a force (N), no lever arm.
    pub actuator_force_term_n: f64,
    /// moment_terms_nm + actuator_force_term_n, as the paper sums them (N·m + N: not a
    /// quantity; numerically the moment the actuator's weight would have at a 1 m lever).
    pub printed_sum_nm_plus_n: f64,
}

impl PaperJointTorque {
    fn new(force_n: f64, moments_nm: f64) -> Self {
        Self {
            moment_terms_nm: moments_nm,
            actuator_force_term_n: force_n,
            printed_sum_nm_plus_n: force_n + moments_nm,
        }
    }
}

/// T1 (hip), T2 (knee), T3 (ankle) of eq. (2)–(4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PaperTorques {
    /// T1, eq. (2).
    pub t1_hip: PaperJointTorque,
    /// T2, eq. (3).
    pub t2_knee: PaperJointTorque,
    /// T3, eq. (4).
    pub t3_ankle: PaperJointTorque,
}

/// Eq. (2), (3) and (4) exactly as printed (term order kept), including T1's
/// `m_hip g sin θ1`, T2's `m_knee g sin θ2` and T3's `m_Ankle g sin θ3` (forces, N), the foot
/// m3 counted twice in T1 (once with its l3/2 lever, once with m_Ankle at the ankle), m3 and
/// m_Ankle levered from the hip (l1 sin θ1) in the knee equation T2, and the foot's cos θ3.
pub fn torques_eq2_4(t: &Eq2to4Terms) -> Result<PaperTorques, PaperError> {
    t.validate()?;
    let g = t.g_mps2;
    let (s1, s2) = (t.angles.theta1_rad.sin(), t.angles.theta2_rad.sin());
    let (s3, c3) = (t.angles.theta3_rad.sin(), t.angles.theta3_rad.cos());
    let (l1, l2, l3) = (t.l1_thigh_m, t.l2_shank_m, t.l3_foot_m);
    let (m1, m2, m3, m4) = (t.m1_thigh_kg, t.m2_shank_kg, t.m3_foot_kg, t.m4_knee_kg);
    let (m_hip, m_knee, m_ankle) = (t.m_hip_kg, t.m_knee_kg, t.m_ankle_kg);
    // (2)
    let t1 = PaperJointTorque::new(
        m_hip * g * s1,
        m1 * g * s1 * (l1 / 2.0)
            + (m4 + m_knee) * g * s1 * l1
            + m2 * g * (s1 * l1 + s2 * l2 / 2.0)
            + m3 * g * (s1 * l1 + s2 * l2 + c3 * (l3 / 2.0))
            + (m3 + m_ankle) * g * (s1 * l1 + s2 * l2),
    );
    // (3)
    let t2 = PaperJointTorque::new(
        m_knee * g * s2,
        m2 * g * s2 * (l2 / 2.0)
            + (m3 + m_ankle) * g * (s1 * l1 + s2 * l2)
            + m3 * g * (s2 * l2 + c3 * (l3 / 2.0)),
    );
    // (4)
    let t3 = PaperJointTorque::new(m_ankle * g * s3, m3 * g * c3 * (l3 / 2.0));
    Ok(PaperTorques {
        t1_hip: t1,
        t2_knee: t2,
        t3_ankle: t3,
    })
}

/// The paper's method end to end as printed: eq. (1) masses, printed lengths, eq. (2)–(4).
pub fn paper_torques_as_printed(inputs: &PaperInputs) -> Result<PaperTorques, PaperError> {
    torques_eq2_4(&Eq2to4Terms::as_printed(inputs)?)
}

/// How Exoforge builds its side of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ExoforgeOptions {
    /// Exoforge's own body-segment table.
    pub bsp: BspModel,
    /// Which segment of each joint carries the actuator's point mass (at the joint centre).
    pub actuator_mount: Mount,
}

impl ExoforgeOptions {
    /// The counterpart of the paper's table, actuators on the proximal segment.
    pub fn matching(table: PaperBspTable) -> Self {
        Self {
            bsp: table.exoforge_counterpart(),
            actuator_mount: Mount::Proximal,
        }
    }
}

/// Exoforge's model of the paper's case: the subject's parameters, the exoskeleton and the leg
/// chain with the exoskeleton applied.
#[derive(Clone, Debug)]
pub struct ExoforgeLeg {
    /// The subject's body-segment parameters from Exoforge's table.
    pub subject: SubjectParameters,
    /// The exoskeleton: frame shares on the segments and point-mass actuators.
    pub exoskeleton: Exoskeleton,
    /// The leg chain with the exoskeleton applied.
    pub chain: SagittalChain,
}

/// Builds Exoforge's leg + exoskeleton for `inputs` (the module docs say how the frame mass and
/// the actuators are placed).
pub fn exoforge_leg(
    inputs: &PaperInputs,
    options: &ExoforgeOptions,
) -> Result<ExoforgeLeg, PaperError> {
    inputs.validate()?;
    let table = bundled_table(options.bsp, inputs.sex);
    let subject_input = SubjectInput::new(inputs.sex, inputs.stature_m, inputs.body_mass_kg);
    let subject = segment_parameters(&table, &subject_input)?;
    let mut chain = leg_chain(&subject, None)?;
    let share = inputs.exo_frame_mass_kg() / inputs.body_mass_kg;
    let mut frames = Vec::new();
    let mut leg_frame_kg = 0.0;
    for name in ["thigh", "shank", "foot"] {
        let segment = chain
            .segment(name)
            .expect("a leg chain has thigh, shank and foot");
        let label = format!("human {name}");
        let human = segment
            .parts
            .iter()
            .find(|p| p.label == label)
            .expect("a leg segment holds its human part");
        // The segment's own axes, as `Exoskeleton::apply` reads `along_m` / `normal_m`.
        let d = segment.distal_joint_m;
        let (u, n) = if d.norm() > 0.0 {
            let u = d.normalize();
            (u, Vec3::z().cross(&u))
        } else {
            (Vec3::x(), Vec3::y())
        };
        let com = Vec3::from(human.com_m);
        let frame = MassElement {
            mass_kg: share * human.mass_kg,
            along_m: com.dot(&u),
            normal_m: com.dot(&n),
            inertia_kgm2: share * human.inertia_com_kgm2[2],
        };
        leg_frame_kg += frame.mass_kg;
        frames.push((name.to_string(), frame));
    }
    let rest = MassElement {
        mass_kg: (inputs.exo_frame_mass_kg() - leg_frame_kg).max(0.0),
        along_m: 0.0,
        normal_m: 0.0,
        inertia_kgm2: 0.0,
    };
    frames.insert(0, ("pelvis".to_string(), rest));
    let actuator = |joint: &str, mass_kg: f64| Actuator {
        joint: joint.to_string(),
        body: MassElement {
            mass_kg,
            along_m: 0.0,
            normal_m: 0.0,
            inertia_kgm2: 0.0,
        },
        mount: options.actuator_mount,
        reflected_inertia_kgm2: 0.0,
        role: Default::default(),
    };
    let exoskeleton = Exoskeleton {
        name: "kavalieros2022 case: frame spread like body mass, point-mass actuators".into(),
        frames,
        actuators: vec![
            actuator("hip", inputs.actuator_hip_kg),
            actuator("knee", inputs.actuator_knee_kg),
            actuator("ankle", inputs.actuator_ankle_kg),
        ],
        payload: None,
    };
    exoskeleton.apply(&mut chain)?;
    Ok(ExoforgeLeg {
        subject,
        exoskeleton,
        chain,
    })
}

/// Mass of one segment of Exoforge's model, by origin (kg).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SegmentMassBreakdown {
    /// Human segment mass (kg).
    pub human_kg: f64,
    /// Exoskeleton frame share (kg).
    pub exo_frame_kg: f64,
    /// Actuator point masses on the segment (kg).
    pub actuators_kg: f64,
    /// Sum of all parts of the segment (kg).
    pub total_kg: f64,
}

/// Exoforge's masses of the leg segments; the pelvis entry holds only the exoskeleton parts on
/// it (frame rest, and the hip actuator when mounted proximally).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ExoforgeMasses {
    /// Thigh masses.
    pub thigh: SegmentMassBreakdown,
    /// Shank masses.
    pub shank: SegmentMassBreakdown,
    /// Foot masses.
    pub foot: SegmentMassBreakdown,
    /// Exoskeleton frame rest and proximally mounted hip actuator on the pelvis (kg).
    pub pelvis_exo_kg: f64,
}

fn breakdown(chain: &SagittalChain, name: &str) -> SegmentMassBreakdown {
    let mut b = SegmentMassBreakdown::default();
    for part in &chain.segment(name).expect("leg segment").parts {
        if part.label.starts_with("human") {
            b.human_kg += part.mass_kg;
        } else if part.label.starts_with("exo frame") {
            b.exo_frame_kg += part.mass_kg;
        } else if part.label.starts_with("actuator") {
            b.actuators_kg += part.mass_kg;
        }
        b.total_kg += part.mass_kg;
    }
    b
}

/// Eq. (1) as printed next to the physically meaningful masses of Exoforge's model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MassComparison {
    /// Eq. (1) masses and printed lengths.
    pub paper_eq1: PaperSegmentValues,
    /// Exoforge's segment masses.
    pub exoforge: ExoforgeMasses,
}

/// Eq. (1) exactly as printed (m = t_m + m_ex × Coef: the whole body mass in every segment)
/// and, side by side, Exoforge's segment masses (own BSP table, frame share, actuators).
pub fn mass_rule_eq1(
    inputs: &PaperInputs,
    options: &ExoforgeOptions,
) -> Result<MassComparison, PaperError> {
    let paper_eq1 = paper_segment_values(inputs)?;
    let leg = exoforge_leg(inputs, options)?;
    Ok(MassComparison {
        paper_eq1,
        exoforge: exoforge_masses(&leg.chain),
    })
}

fn exoforge_masses(chain: &SagittalChain) -> ExoforgeMasses {
    let pelvis = breakdown(chain, "pelvis");
    ExoforgeMasses {
        thigh: breakdown(chain, "thigh"),
        shank: breakdown(chain, "shank"),
        foot: breakdown(chain, "foot"),
        pelvis_exo_kg: pelvis.exo_frame_kg + pelvis.actuators_kg,
    }
}

/// Joint velocities (rad/s) and accelerations (rad/s²), hip flexion, knee flexion, ankle
/// dorsiflexion; zero for a held posture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct JointRates {
    /// Hip flexion velocity (rad/s), within ±100.
    pub hip_rad_s: f64,
    /// Knee flexion velocity (rad/s), within ±100.
    pub knee_rad_s: f64,
    /// Ankle dorsiflexion velocity (rad/s), within ±100.
    pub ankle_rad_s: f64,
    /// Hip flexion acceleration (rad/s²), within ±10⁴.
    pub hip_rad_s2: f64,
    /// Knee flexion acceleration (rad/s²), within ±10⁴.
    pub knee_rad_s2: f64,
    /// Ankle dorsiflexion acceleration (rad/s²), within ±10⁴.
    pub ankle_rad_s2: f64,
}

impl JointRates {
    fn validate(&self) -> Result<(), PaperError> {
        const RATE: &str = "[−100, 100] rad/s, finite";
        const ACCELERATION: &str = "[−10000, 10000] rad/s², finite";
        let rate = |v: f64| v.abs() <= 100.0;
        let acceleration = |v: f64| v.abs() <= 10_000.0;
        check("hip_rad_s", self.hip_rad_s, rate, RATE)?;
        check("knee_rad_s", self.knee_rad_s, rate, RATE)?;
        check("ankle_rad_s", self.ankle_rad_s, rate, RATE)?;
        check("hip_rad_s2", self.hip_rad_s2, acceleration, ACCELERATION)?;
        check("knee_rad_s2", self.knee_rad_s2, acceleration, ACCELERATION)?;
        check(
            "ankle_rad_s2",
            self.ankle_rad_s2,
            acceleration,
            ACCELERATION,
        )
    }
}

/// The paper's torques and Exoforge's for the same person, exoskeleton and posture.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Exoforge joint angles of the posture (pelvis upright).
    pub hip_flexion_deg: f64,
    /// Knee flexion of the posture (deg).
    pub knee_flexion_deg: f64,
    /// Ankle dorsiflexion of the posture (deg).
    pub ankle_dorsiflexion_deg: f64,
    /// The paper's angles (module docs).
    pub theta1_deg: f64,
    /// θ2 (deg).
    pub theta2_deg: f64,
    /// θ3 (deg).
    pub theta3_deg: f64,
    /// Eq. (2)–(4) with eq. (1) masses and the printed lengths: the paper's method as printed.
    pub paper_as_printed: PaperTorques,
    /// Eq. (2)–(4) fed Exoforge's masses and lengths (m1, m2, m3 = human + frame share of the
    /// thigh, shank, foot; m4 = m1 + m2, the "knee" row; l1, l2, l3 = Exoforge's thigh, shank and
    /// foot lengths): what is left is the error of the equations themselves.
    pub paper_equations_exoforge_inputs: PaperTorques,
    /// Exoforge, swing leg from a fixed upright pelvis, gravity only (N·m; flexion /
    /// dorsiflexion positive: the paper's T2 corresponds to −knee_nm).
    pub exoforge_static: LegTorques,
    /// The same with the joint velocities and accelerations of the sample (N·m).
    pub exoforge_dynamic: LegTorques,
    /// Eq. (1) masses next to Exoforge's.
    pub masses: MassComparison,
}

/// Side-by-side torques for one person and posture: the paper's eq. (2)–(4) as printed and with
/// Exoforge's inputs, and Exoforge's static and dynamic swing-leg torques.
pub fn compare(
    inputs: &PaperInputs,
    options: &ExoforgeOptions,
    rates: &JointRates,
) -> Result<Comparison, PaperError> {
    inputs.validate()?;
    rates.validate()?;
    let paper_as_printed = paper_torques_as_printed(inputs)?;
    let leg = exoforge_leg(inputs, options)?;
    let masses = MassComparison {
        paper_eq1: paper_segment_values(inputs)?,
        exoforge: exoforge_masses(&leg.chain),
    };
    let length = |segment: Segment| {
        leg.subject
            .segment(segment)
            .expect("the leg chain was built, so the segment exists")
            .length_m
    };
    let human_and_frame = |b: &SegmentMassBreakdown| b.human_kg + b.exo_frame_kg;
    let (m1, m2) = (
        human_and_frame(&masses.exoforge.thigh),
        human_and_frame(&masses.exoforge.shank),
    );
    let paper_equations_exoforge_inputs = torques_eq2_4(&Eq2to4Terms {
        m1_thigh_kg: m1,
        m2_shank_kg: m2,
        m3_foot_kg: human_and_frame(&masses.exoforge.foot),
        m4_knee_kg: m1 + m2,
        m_hip_kg: inputs.actuator_hip_kg,
        m_knee_kg: inputs.actuator_knee_kg,
        m_ankle_kg: inputs.actuator_ankle_kg,
        l1_thigh_m: length(Segment::Thigh),
        l2_shank_m: length(Segment::Shank),
        l3_foot_m: length(Segment::Foot),
        angles: inputs.angles,
        g_mps2: G_MPS2,
    })?;
    let mut dynamics = LegDynamics::new(&leg.chain, Vec3::new(0.0, -G_MPS2, 0.0))?;
    let [hip, knee, ankle] = inputs.angles.joint_angles_rad();
    let state = LegState {
        hip: Coordinate {
            q: hip,
            qd: rates.hip_rad_s,
            qdd: rates.hip_rad_s2,
        },
        knee: Coordinate {
            q: knee,
            qd: rates.knee_rad_s,
            qdd: rates.knee_rad_s2,
        },
        ankle: Coordinate {
            q: ankle,
            qd: rates.ankle_rad_s,
            qdd: rates.ankle_rad_s2,
        },
        ..LegState::default()
    };
    let exoforge_static = dynamics.support_swing(&state, None, DynamicsMode::Static);
    let exoforge_dynamic = dynamics.support_swing(&state, None, DynamicsMode::Dynamic);
    let a = inputs.angles;
    Ok(Comparison {
        hip_flexion_deg: hip.to_degrees(),
        knee_flexion_deg: knee.to_degrees(),
        ankle_dorsiflexion_deg: ankle.to_degrees(),
        theta1_deg: a.theta1_rad.to_degrees(),
        theta2_deg: a.theta2_rad.to_degrees(),
        theta3_deg: a.theta3_rad.to_degrees(),
        paper_as_printed,
        paper_equations_exoforge_inputs,
        exoforge_static,
        exoforge_dynamic,
        masses,
    })
}

/// Kind of motor in the paper's Figure 10 database.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotorKind {
    /// Brushless DC motor.
    Brushless,
    /// Brushed DC motor.
    Brushed,
}

/// A row of the paper's Figure 10 ("Characteristics of motors from database"), as printed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Figure10Motor {
    /// Brushless or brushed.
    pub kind: MotorKind,
    /// Part number as printed.
    pub part_number: u32,
    /// Torque column as printed (mN·m).
    pub torque_mnm: f64,
    /// Mass as printed (g).
    pub mass_g: f64,
    /// The column headed "Power(W)" (for the brushless rows it holds speeds: see the docs).
    pub printed_power_column: f64,
    /// The column headed "Speed(rpm)" (for the brushless rows it holds powers).
    pub printed_speed_column: f64,
    /// Voltage as printed (V).
    pub voltage_v: f64,
    /// Price as printed (EUR).
    pub price_eur: f64,
}

#[allow(clippy::too_many_arguments)]
const fn motor(
    kind: MotorKind,
    part_number: u32,
    torque_mnm: f64,
    mass_g: f64,
    printed_power_column: f64,
    printed_speed_column: f64,
    voltage_v: f64,
    price_eur: f64,
) -> Figure10Motor {
    Figure10Motor {
        kind,
        part_number,
        torque_mnm,
        mass_g,
        printed_power_column,
        printed_speed_column,
        voltage_v,
        price_eur,
    }
}

/// Figure 10 as printed (transcribed; the same rows as the reference data file
/// `shared/data/actuators/kavalieros2022_figure10_motors.csv`).
pub const FIGURE_10_MOTORS: [Figure10Motor; 20] = {
    use MotorKind::{Brushed as D, Brushless as L};
    [
        motor(L, 500269, 1010.0, 985.0, 2110.0, 260.0, 18.0, 217.27),
        motor(L, 597974, 1560.0, 988.0, 2080.0, 600.0, 30.0, 234.28),
        motor(L, 597975, 1490.0, 988.0, 1960.0, 600.0, 48.0, 234.28),
        motor(L, 597976, 1500.0, 988.0, 1980.0, 600.0, 60.0, 234.28),
        motor(L, 607325, 1010.0, 985.0, 2100.0, 260.0, 18.0, 223.0),
        motor(L, 607930, 1260.0, 964.0, 2080.0, 400.0, 30.0, 228.0),
        motor(L, 607931, 1210.0, 964.0, 1960.0, 400.0, 48.0, 228.0),
        motor(L, 607932, 1220.0, 964.0, 1980.0, 400.0, 60.0, 228.0),
        motor(L, 607933, 1300.0, 964.0, 2080.0, 400.0, 18.0, 234.73),
        motor(L, 607934, 1260.0, 964.0, 2080.0, 400.0, 30.0, 234.73),
        motor(D, 353295, 501.0, 2100.0, 250.0, 4090.0, 24.0, 789.74),
        motor(D, 353296, 751.0, 2100.0, 250.0, 3970.0, 36.0, 789.74),
        motor(D, 353297, 800.0, 2100.0, 250.0, 3670.0, 48.0, 789.74),
        motor(D, 353298, 813.0, 2100.0, 250.0, 3680.0, 60.0, 789.74),
        motor(D, 353299, 832.0, 2100.0, 250.0, 3440.0, 70.0, 789.74),
        motor(D, 353300, 839.0, 2100.0, 250.0, 3190.0, 70.0, 789.74),
        motor(D, 353301, 836.0, 2100.0, 250.0, 2690.0, 70.0, 789.74),
        motor(D, 388986, 684.0, 2100.0, 250.0, 3960.0, 36.0, 789.74),
        motor(D, 388987, 742.0, 2100.0, 250.0, 3660.0, 48.0, 789.74),
        motor(D, 388988, 754.0, 2100.0, 250.0, 3670.0, 60.0, 789.74),
    ]
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::template::human::FootGeometry;
    use std::fmt::Write as _;

    const G: f64 = 9.81;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    fn person(sex: Sex, table: PaperBspTable, angles: PaperAngles) -> PaperInputs {
        let (stature_m, body_mass_kg) = match sex {
            Sex::Male => (1.80, 80.0),
            Sex::Female => (1.65, 60.0),
        };
        PaperInputs {
            sex,
            stature_m,
            body_mass_kg,
            exo_total_mass_kg: 20.0,
            actuator_hip_kg: 1.0,
            actuator_knee_kg: 1.0,
            actuator_ankle_kg: 1.0,
            table,
            angles,
        }
    }

    fn joints(hip_deg: f64, knee_deg: f64, ankle_deg: f64) -> PaperAngles {
        PaperAngles::from_joint_angles(deg(hip_deg), deg(knee_deg), deg(ankle_deg))
    }

    #[test]
    fn paper_angles_round_trip_joint_angles() {
        let a = joints(30.0, 40.0, 10.0);
        assert!((a.theta1_rad - deg(30.0)).abs() < 1e-15);
        assert!((a.theta2_rad - deg(-10.0)).abs() < 1e-15);
        assert!((a.theta3_rad - deg(0.0)).abs() < 1e-15);
        let [h, k, an] = a.joint_angles_rad();
        for (got, want) in [(h, 30.0), (k, 40.0), (an, 10.0)] {
            assert!((got - deg(want)).abs() < 1e-15);
        }
    }

    #[test]
    fn printed_equations_reproduce_hand_arithmetic() {
        // θ1 = θ2 = 30° (sin 0.5), θ3 = 60° (sin √3/2, cos 0.5).
        let terms = Eq2to4Terms {
            m1_thigh_kg: 10.0,
            m2_shank_kg: 4.0,
            m3_foot_kg: 1.0,
            m4_knee_kg: 14.0,
            m_hip_kg: 2.0,
            m_knee_kg: 1.5,
            m_ankle_kg: 0.5,
            l1_thigh_m: 0.4,
            l2_shank_m: 0.42,
            l3_foot_m: 0.26,
            angles: PaperAngles {
                theta1_rad: deg(30.0),
                theta2_rad: deg(30.0),
                theta3_rad: deg(60.0),
            },
            g_mps2: 9.81,
        };
        let t = torques_eq2_4(&terms).unwrap();
        let t1: f64 = 2.0 * 9.81 * 0.5
            + 10.0 * 9.81 * 0.5 * (0.4 / 2.0)
            + (14.0 + 1.5) * 9.81 * 0.5 * 0.4
            + 4.0 * 9.81 * (0.5 * 0.4 + 0.5 * 0.42 / 2.0)
            + 1.0 * 9.81 * (0.5 * 0.4 + 0.5 * 0.42 + 0.5 * (0.26 / 2.0))
            + (1.0 + 0.5) * 9.81 * (0.5 * 0.4 + 0.5 * 0.42);
        let t2: f64 = 1.5 * 9.81 * 0.5
            + 4.0 * 9.81 * 0.5 * (0.42 / 2.0)
            + (1.0 + 0.5) * 9.81 * (0.5 * 0.4 + 0.5 * 0.42)
            + 1.0 * 9.81 * (0.5 * 0.42 + 0.5 * (0.26 / 2.0));
        let t3: f64 = 0.5 * 9.81 * 0.866_025_403_784_438_6 + 1.0 * 9.81 * 0.5 * (0.26 / 2.0);
        // The same sums evaluated by hand: 72.6921, 20.2086, 4.885 504 6.
        assert!((t1 - 72.6921).abs() < 1e-9 && (t2 - 20.2086).abs() < 1e-9);
        assert!((t3 - 4.885_504_605_562_671).abs() < 1e-12);
        assert!(
            (t.t1_hip.printed_sum_nm_plus_n - t1).abs() < 1e-12,
            "{:?}",
            t.t1_hip
        );
        assert!(
            (t.t2_knee.printed_sum_nm_plus_n - t2).abs() < 1e-12,
            "{:?}",
            t.t2_knee
        );
        assert!(
            (t.t3_ankle.printed_sum_nm_plus_n - t3).abs() < 1e-12,
            "{:?}",
            t.t3_ankle
        );
        // The force terms (N), kept apart: m_hip g sin θ1, m_knee g sin θ2, m_Ankle g sin θ3.
        assert!((t.t1_hip.actuator_force_term_n - 9.81).abs() < 1e-12);
        assert!((t.t2_knee.actuator_force_term_n - 7.3575).abs() < 1e-12);
        assert!((t.t3_ankle.actuator_force_term_n - 4.247_854_605_562_671).abs() < 1e-12);
        assert!((t.t1_hip.moment_terms_nm - (t1 - 9.81)).abs() < 1e-12);
    }

    #[test]
    fn eq1_as_printed_puts_the_whole_body_mass_in_every_segment() {
        let inputs = person(
            Sex::Male,
            PaperBspTable::Table5ZatsiorskyDeLeva,
            joints(0.0, 0.0, 0.0),
        );
        let options = ExoforgeOptions::matching(inputs.table);
        let m = mass_rule_eq1(&inputs, &options).unwrap();
        let p = m.paper_eq1;
        // m_ex = 20 − 3 × 1 = 17 kg; m = 80 + 17 × Coef.
        assert!((p.exo_frame_mass_kg - 17.0).abs() < 1e-12);
        assert!((p.m1_thigh_kg - (80.0 + 17.0 * 0.1416)).abs() < 1e-12);
        assert!((p.m2_shank_kg - (80.0 + 17.0 * 0.0433)).abs() < 1e-12);
        assert!((p.m3_foot_kg - (80.0 + 17.0 * 0.0137)).abs() < 1e-12);
        assert!((p.m4_knee_kg - (80.0 + 17.0 * 0.1959)).abs() < 1e-12);
        // Table 5 lengths "relative to height" × 1.80 m: a 0.76 m thigh.
        assert!((p.l1_thigh_m - 0.422 * 1.80).abs() < 1e-12);
        assert!((p.l2_shank_m - 0.434 * 1.80).abs() < 1e-12);
        assert!((p.l3_foot_m - 0.258 * 1.80).abs() < 1e-12);
        // Exoforge: de Leva male thigh 0.1416 × 80 kg, plus its share 17 × 0.1416 of the frame,
        // plus the knee actuator (proximal mount: on the thigh).
        let thigh = m.exoforge.thigh;
        assert!((thigh.human_kg - 0.1416 * 80.0).abs() < 1e-12);
        assert!((thigh.exo_frame_kg - 0.1416 * 17.0).abs() < 1e-12);
        assert!((thigh.actuators_kg - 1.0).abs() < 1e-12);
        assert!((thigh.total_kg - (0.1416 * 97.0 + 1.0)).abs() < 1e-12);
        assert!((m.exoforge.foot.actuators_kg).abs() < 1e-12);
        // The frame rest and the hip actuator on the pelvis; the whole exoskeleton is carried.
        let leg_frame = (0.1416 + 0.0433 + 0.0137) * 17.0;
        assert!((m.exoforge.pelvis_exo_kg - (17.0 - leg_frame + 1.0)).abs() < 1e-12);
        let leg = exoforge_leg(&inputs, &options).unwrap();
        assert!((leg.chain.mass_kg() - 100.0).abs() < 1e-9);
        assert!((leg.exoskeleton.mass_kg() - 20.0).abs() < 1e-12);
    }

    #[test]
    fn table4_fills_in_the_missing_shank_row() {
        let c = coefficients(PaperBspTable::Table4Dempster, Sex::Male);
        assert!(c.shank_mass_fraction_derived && c.shank_length_filled_in);
        assert!((c.shank_mass_fraction - 0.0535).abs() < 1e-12);
        let c = coefficients(PaperBspTable::Table4Dempster, Sex::Female);
        assert!((c.shank_mass_fraction - 0.0475).abs() < 1e-12);
        assert!(c.shank_com_fraction.is_none());
        // Table 5's knee row as printed is not thigh + shank of its own column.
        let f = coefficients(PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Female);
        let m = coefficients(PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Male);
        assert!(
            (f.thigh_mass_fraction + f.shank_mass_fraction - m.knee_mass_fraction).abs() < 1e-12
        );
        assert!(
            (m.thigh_mass_fraction + m.shank_mass_fraction - f.knee_mass_fraction).abs() < 1e-12
        );
    }

    #[test]
    fn exoforge_static_torque_equals_moment_of_the_segment_weights() {
        let (h, k, a) = (deg(30.0), deg(40.0), deg(10.0));
        let inputs = person(
            Sex::Male,
            PaperBspTable::Table5ZatsiorskyDeLeva,
            PaperAngles::from_joint_angles(h, k, a),
        );
        let options = ExoforgeOptions::matching(inputs.table);
        let c = compare(&inputs, &options, &JointRates::default()).unwrap();
        let leg = exoforge_leg(&inputs, &options).unwrap();
        let seg = |s: Segment| leg.subject.segment(s).unwrap();
        let (thigh, shank, foot) = (seg(Segment::Thigh), seg(Segment::Shank), seg(Segment::Foot));
        let geometry = FootGeometry::from_stature(1.80, foot.length_m);
        // Absolute angles of thigh, shank and foot (counter-clockwise seen from the right).
        let (pt, ps, pf) = (h, h - k, h - k + a);
        // Horizontal position of a point at (x, y) in a segment turned by φ.
        let x_of = |phi: f64, x: f64, y: f64| x * phi.cos() - y * phi.sin();
        let knee_x = x_of(pt, 0.0, -thigh.length_m);
        let ankle_x = knee_x + x_of(ps, 0.0, -shank.length_m);
        let thigh_x = x_of(pt, 0.0, -thigh.com_from_proximal_m);
        let shank_x = knee_x + x_of(ps, 0.0, -shank.com_from_proximal_m);
        let foot_x = ankle_x
            + x_of(
                pf,
                foot.com_from_proximal_m - geometry.heel_to_ankle_m,
                -geometry.ankle_height_m,
            );
        // Human segment + its frame share 17/80 at the segment CoM; the knee actuator (1 kg) at
        // the knee on the thigh, the ankle actuator (1 kg) at the ankle on the shank, the hip
        // actuator on the pelvis.
        let with_frame = |m: f64| m * (1.0 + 17.0 / 80.0);
        let (mt, ms, mf) = (
            with_frame(thigh.mass_kg),
            with_frame(shank.mass_kg),
            with_frame(foot.mass_kg),
        );
        let hip = G * (mt * thigh_x + 1.0 * knee_x + ms * shank_x + 1.0 * ankle_x + mf * foot_x);
        let knee =
            -G * (ms * (shank_x - knee_x) + 1.0 * (ankle_x - knee_x) + mf * (foot_x - knee_x));
        let ankle = G * mf * (foot_x - ankle_x);
        let got = c.exoforge_static;
        assert!(
            (got.hip_nm - hip).abs() < 1e-10,
            "hip {} vs {hip}",
            got.hip_nm
        );
        assert!(
            (got.knee_nm - knee).abs() < 1e-10,
            "knee {} vs {knee}",
            got.knee_nm
        );
        assert!(
            (got.ankle_nm - ankle).abs() < 1e-10,
            "ankle {} vs {ankle}",
            got.ankle_nm
        );
        // Held posture: dynamic = static.
        assert_eq!(c.exoforge_dynamic, c.exoforge_static);
    }

    #[test]
    fn an_actuator_at_a_joint_centre_changes_the_paper_torque_but_not_the_physical_one() {
        // Hip 30°, knee 40°, ankle 30°: θ1 = 30°, θ2 = −10°, θ3 = 20°; with swing rates (Winter
        // 2009 Appendix A frame 9) so that the dynamic torques are checked too.
        let angles = joints(30.0, 40.0, 30.0);
        let rates = JointRates {
            hip_rad_s: 2.48,
            knee_rad_s: -1.66,
            ankle_rad_s: 2.38,
            hip_rad_s2: -33.55,
            knee_rad_s2: -75.17,
            ankle_rad_s2: -30.23,
        };
        for mount in [Mount::Proximal, Mount::Distal] {
            let options = ExoforgeOptions {
                bsp: BspModel::DeLeva1996,
                actuator_mount: mount,
            };
            let base = person(Sex::Male, PaperBspTable::Table5ZatsiorskyDeLeva, angles);
            // 2 kg more at the ankle and 2 kg more in total: m_ex, hence m1…m4, unchanged.
            let heavier_ankle = PaperInputs {
                actuator_ankle_kg: 3.0,
                exo_total_mass_kg: 22.0,
                ..base.clone()
            };
            let heavier_hip = PaperInputs {
                actuator_hip_kg: 3.0,
                exo_total_mass_kg: 22.0,
                ..base.clone()
            };
            let c0 = compare(&base, &options, &rates).unwrap();
            let ca = compare(&heavier_ankle, &options, &rates).unwrap();
            let ch = compare(&heavier_hip, &options, &rates).unwrap();
            assert_eq!(c0.masses.paper_eq1, ca.masses.paper_eq1);
            // Paper: T3 grows by Δm g sin θ3, a force added to a moment.
            let dt3 = ca.paper_as_printed.t3_ankle.printed_sum_nm_plus_n
                - c0.paper_as_printed.t3_ankle.printed_sum_nm_plus_n;
            let want = 2.0 * G * deg(20.0).sin();
            assert!((dt3 - want).abs() < 1e-12, "{dt3} vs {want}");
            assert!(dt3 > 6.7);
            // Physics: a point mass on the ankle axis exerts no ankle torque, static or dynamic.
            let d_static = ca.exoforge_static.ankle_nm - c0.exoforge_static.ankle_nm;
            let d_dynamic = ca.exoforge_dynamic.ankle_nm - c0.exoforge_dynamic.ankle_nm;
            assert!(
                d_static.abs() < 1e-12 && d_dynamic.abs() < 1e-12,
                "{mount:?}: {d_static} {d_dynamic}"
            );
            // It does load the hip (and the knee) through their lever arms.
            assert!(ca.exoforge_static.hip_nm - c0.exoforge_static.hip_nm > 1.0);
            // Same at the hip: the paper's T1 grows by Δm g sin θ1 = 9.81 "N·m"; Exoforge's hip
            // torque does not change at all (nor does any other joint's: the pelvis is fixed).
            let dt1 = ch.paper_as_printed.t1_hip.printed_sum_nm_plus_n
                - c0.paper_as_printed.t1_hip.printed_sum_nm_plus_n;
            assert!((dt1 - 2.0 * G * 0.5).abs() < 1e-12, "{dt1}");
            for (x, y) in [
                (ch.exoforge_static, c0.exoforge_static),
                (ch.exoforge_dynamic, c0.exoforge_dynamic),
            ] {
                assert!(
                    (x.hip_nm - y.hip_nm).abs() < 1e-12,
                    "{mount:?}: {x:?} {y:?}"
                );
                assert!((x.knee_nm - y.knee_nm).abs() < 1e-12);
                assert!((x.ankle_nm - y.ankle_nm).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn table9_male_masses_are_coef_times_body_mass_with_table5_female_coefficients() {
        // Table 9, male: total mass, thigh m1, knee m4, lower leg m2, foot m3 (mean, SD, min, max).
        let total = [79.141, 15.151, 60.640, 108.800];
        let thigh = [11.697, 2.239, 8.960, 16.080];
        let knee = [15.504, 2.967, 11.880, 21.310];
        let lower_leg = [3.806, 0.728, 2.920, 5.230];
        let foot = [3.806, 0.728, 2.920, 5.230];
        let f = coefficients(PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Female);
        let m = coefficients(PaperBspTable::Table5ZatsiorskyDeLeva, Sex::Male);
        // Mean and SD printed to 3 decimals, min and max to 2 (shown with a trailing 0).
        let tol = [0.0015, 0.0015, 0.005, 0.005];
        for i in 0..4 {
            assert!(
                (f.thigh_mass_fraction * total[i] - thigh[i]).abs() < tol[i],
                "thigh {i}"
            );
            // 0.1959, printed in the *male* column, is the female thigh + shank.
            assert!(
                (m.knee_mass_fraction * total[i] - knee[i]).abs() < tol[i],
                "knee {i}"
            );
            assert!(
                (f.shank_mass_fraction * total[i] - lower_leg[i]).abs() < tol[i],
                "shank {i}"
            );
            // The male coefficients do not fit, nor does eq. (1) as printed (≥ t_m).
            assert!((m.thigh_mass_fraction * total[i] - thigh[i]).abs() > 0.03 * thigh[i]);
            assert!(total[i] > thigh[i]);
        }
        // The foot column repeats the lower-leg column; the foot coefficient gives ~1 kg.
        assert_eq!(foot, lower_leg);
        assert!((f.foot_mass_fraction * total[0] - 1.021).abs() < 0.001);
        // Female extremes: each fits a printed coefficient × the extreme total mass (47.59 kg,
        // 63.65 kg), from three different columns.
        let t4f = coefficients(PaperBspTable::Table4Dempster, Sex::Female);
        let fits = |coef: f64, mass: f64, printed: f64| (coef * mass - printed).abs() < 0.005;
        assert!(fits(t4f.thigh_mass_fraction, 47.59, 5.00));
        assert!(fits(m.thigh_mass_fraction, 63.65, 9.01));
        assert!(fits(t4f.knee_mass_fraction, 47.59, 7.26));
        assert!(fits(f.knee_mass_fraction, 63.65, 11.77));
        assert!(fits(m.shank_mass_fraction, 47.59, 2.06));
        assert!(fits(m.shank_mass_fraction, 63.65, 2.76));
    }

    #[test]
    fn figure10_brushless_power_and_speed_columns_are_swapped() {
        let rpm = std::f64::consts::PI / 30.0;
        let mut out = String::from(concat!(
            "| kind | part | T (N·m) | T·n_printed / P_printed | T·n / P, columns swapped |\n",
            "| --- | --- | --- | --- | --- |\n"
        ));
        for m in FIGURE_10_MOTORS {
            let t = m.torque_mnm / 1000.0;
            let as_printed = t * m.printed_speed_column * rpm / m.printed_power_column;
            let swapped = t * m.printed_power_column * rpm / m.printed_speed_column;
            writeln!(
                out,
                "| {:?} | {} | {:.3} | {:.3} | {:.3} |",
                m.kind, m.part_number, t, as_printed, swapped
            )
            .unwrap();
            match m.kind {
                // Torque × printed speed is 1–5 % of the printed "power"; swapped, 51–86 %.
                MotorKind::Brushless => {
                    assert!(as_printed < 0.06 && (0.5..0.9).contains(&swapped), "{m:?}");
                }
                // Brushed rows are of order 1 as printed (86–125 %).
                MotorKind::Brushed => assert!((0.8..1.3).contains(&as_printed), "{m:?}"),
            }
        }
        println!("{out}");
        // Table 7's brushless "Power (W)" and "Speed (rpm)" means are the means of Figure 10's
        // speed and power columns: Table 7 has them the right way round.
        let mean = |kind: MotorKind, f: fn(&Figure10Motor) -> f64| {
            let rows: Vec<f64> = FIGURE_10_MOTORS
                .iter()
                .filter(|m| m.kind == kind)
                .map(f)
                .collect();
            rows.iter().sum::<f64>() / rows.len() as f64
        };
        assert!((mean(MotorKind::Brushless, |m| m.printed_speed_column) - 432.0).abs() < 1e-9);
        assert!((mean(MotorKind::Brushless, |m| m.printed_power_column) - 2041.0).abs() < 1e-9);
        assert!((mean(MotorKind::Brushless, |m| m.torque_mnm) - 1282.0).abs() < 1e-9);
        // Table 7's brushed torque mean 1282.00 (SD 190.42) is the brushless row copied: the
        // brushed torques (501–839 mN·m) average 755.2.
        assert!((mean(MotorKind::Brushed, |m| m.torque_mnm) - 755.2).abs() < 1e-9);
        assert!((mean(MotorKind::Brushed, |m| m.printed_speed_column) - 3602.0).abs() < 1e-9);
    }

    #[test]
    fn bad_inputs_name_field_value_and_range() {
        let good = person(
            Sex::Female,
            PaperBspTable::Table4Dempster,
            joints(10.0, 0.0, 0.0),
        );
        let options = ExoforgeOptions::matching(good.table);
        let err = compare(
            &PaperInputs {
                body_mass_kg: 0.0,
                ..good.clone()
            },
            &options,
            &JointRates::default(),
        )
        .unwrap_err();
        assert_eq!(
            err,
            PaperError::OutOfRange {
                field: "body_mass_kg",
                value: 0.0,
                allowed: "(10, 400] kg, finite"
            }
        );
        assert_eq!(
            err.to_string(),
            "body_mass_kg = 0 is out of range: allowed (10, 400] kg, finite"
        );
        let err = paper_segment_values(&PaperInputs {
            actuator_knee_kg: -1.0,
            ..good.clone()
        })
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("actuator_knee_kg = -1") && err.contains("[0, 50] kg"),
            "{err}"
        );
        let err = paper_segment_values(&PaperInputs {
            exo_total_mass_kg: 2.0,
            ..good.clone()
        })
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("exo_total_mass_kg = 2") && err.contains("m_ex"),
            "{err}"
        );
        let err = paper_segment_values(&PaperInputs {
            angles: PaperAngles {
                theta2_rad: f64::NAN,
                ..good.angles
            },
            ..good.clone()
        })
        .unwrap_err()
        .to_string();
        assert!(err.contains("theta2_rad = NaN"), "{err}");
        let rates = JointRates {
            knee_rad_s: 1e3,
            ..JointRates::default()
        };
        let err = compare(&good, &options, &rates).unwrap_err().to_string();
        assert!(
            err.contains("knee_rad_s = 1000") && err.contains("rad/s"),
            "{err}"
        );
        let mut terms = Eq2to4Terms::as_printed(&good).unwrap();
        terms.l3_foot_m = 0.0;
        let err = torques_eq2_4(&terms).unwrap_err().to_string();
        assert!(
            err.contains("l3_foot_m = 0") && err.contains("(0, 5] m"),
            "{err}"
        );
    }

    /// The numbers of `docs/kavalieros2022.md` (run with `--nocapture`).
    #[test]
    fn side_by_side_tables_for_the_doc() {
        let postures: [(&str, f64, f64, f64); 3] = [
            ("standing", 0.0, 0.0, 0.0),
            ("hip 30°", 30.0, 0.0, 0.0),
            ("hip 90°, knee 90°", 90.0, 90.0, 0.0),
        ];
        // Swing samples of Winter (2009) Appendix A, Table A.4 (frame: hip, knee, ankle angle
        // in deg, velocity in rad/s, acceleration in rad/s²), applied with the pelvis upright.
        let swing: [(&str, [f64; 3], JointRates); 3] = [
            (
                "early swing (A.4 frame 3)",
                [2.3, 56.9, -16.5],
                JointRates {
                    hip_rad_s: 3.3,
                    knee_rad_s: 5.41,
                    ankle_rad_s: 0.54,
                    hip_rad_s2: 24.37,
                    knee_rad_s2: -65.29,
                    ankle_rad_s2: 84.63,
                },
            ),
            (
                "mid swing (A.4 frame 9)",
                [19.0, 66.4, -4.8],
                JointRates {
                    hip_rad_s: 2.48,
                    knee_rad_s: -1.66,
                    ankle_rad_s: 2.38,
                    hip_rad_s2: -33.55,
                    knee_rad_s2: -75.17,
                    ankle_rad_s2: -30.23,
                },
            ),
            (
                "terminal swing (A.4 frame 21)",
                [19.4, 11.5, 1.6],
                JointRates {
                    hip_rad_s: -1.34,
                    knee_rad_s: -6.27,
                    ankle_rad_s: 0.36,
                    hip_rad_s2: -1.66,
                    knee_rad_s2: 53.59,
                    ankle_rad_s2: 3.83,
                },
            ),
        ];
        let mut out = String::new();
        let row = |out: &mut String, label: &str, method: &str, v: [f64; 3]| {
            writeln!(
                out,
                "| {label} | {method} | {:.2} | {:.2} | {:.2} |",
                v[0], v[1], v[2]
            )
            .unwrap();
        };
        let printed = |t: &PaperTorques| {
            [
                t.t1_hip.printed_sum_nm_plus_n,
                t.t2_knee.printed_sum_nm_plus_n,
                t.t3_ankle.printed_sum_nm_plus_n,
            ]
        };
        let forces = |t: &PaperTorques| {
            [
                t.t1_hip.actuator_force_term_n,
                t.t2_knee.actuator_force_term_n,
                t.t3_ankle.actuator_force_term_n,
            ]
        };
        // Exoforge in the paper's sense: hip flexor, knee extensor, ankle dorsiflexor moment.
        let held = |t: &LegTorques| [t.hip_nm, -t.knee_nm, t.ankle_nm];
        for table in [
            PaperBspTable::Table5ZatsiorskyDeLeva,
            PaperBspTable::Table4Dempster,
        ] {
            let options = ExoforgeOptions::matching(table);
            for sex in [Sex::Male, Sex::Female] {
                let base = person(sex, table, joints(0.0, 0.0, 0.0));
                let m = mass_rule_eq1(&base, &options).unwrap();
                let p = m.paper_eq1;
                let e = m.exoforge;
                let leg = exoforge_leg(&base, &options).unwrap();
                let len = |s: Segment| leg.subject.segment(s).unwrap().length_m;
                let human_frame = |b: SegmentMassBreakdown| b.human_kg + b.exo_frame_kg;
                writeln!(
                    out,
                    "\n### {}, {sex} {:.2} m / {} kg; Exoforge table {}\n",
                    match table {
                        PaperBspTable::Table5ZatsiorskyDeLeva => "Table 5 (Zatsiorsky/de Leva)",
                        PaperBspTable::Table4Dempster => "Table 4 (Dempster/Plagenhoef)",
                    },
                    base.stature_m,
                    base.body_mass_kg,
                    options.bsp
                )
                .unwrap();
                writeln!(
                    out,
                    "| quantity | eq. (1) / printed lengths | Exoforge (human + frame share) |"
                )
                .unwrap();
                writeln!(out, "| --- | --- | --- |").unwrap();
                for (name, paper, exo) in [
                    ("m1 thigh (kg)", p.m1_thigh_kg, human_frame(e.thigh)),
                    ("m2 shank (kg)", p.m2_shank_kg, human_frame(e.shank)),
                    ("m3 foot (kg)", p.m3_foot_kg, human_frame(e.foot)),
                    (
                        "m4 knee (kg)",
                        p.m4_knee_kg,
                        human_frame(e.thigh) + human_frame(e.shank),
                    ),
                    ("l1 thigh (m)", p.l1_thigh_m, len(Segment::Thigh)),
                    ("l2 shank (m)", p.l2_shank_m, len(Segment::Shank)),
                    ("l3 foot (m)", p.l3_foot_m, len(Segment::Foot)),
                ] {
                    writeln!(out, "| {name} | {paper:.3} | {exo:.3} |").unwrap();
                }
                writeln!(
                    out,
                    "\n| posture | method | hip | knee | ankle |\n| --- | --- | --- | --- | --- |"
                )
                .unwrap();
                for (label, h, k, a) in postures {
                    let inputs = person(sex, table, joints(h, k, a));
                    let c = compare(&inputs, &options, &JointRates::default()).unwrap();
                    row(
                        &mut out,
                        label,
                        "paper (2)–(4) as printed",
                        printed(&c.paper_as_printed),
                    );
                    row(
                        &mut out,
                        label,
                        "… of which force terms (N)",
                        forces(&c.paper_as_printed),
                    );
                    row(
                        &mut out,
                        label,
                        "paper (2)–(4), Exoforge masses + lengths",
                        printed(&c.paper_equations_exoforge_inputs),
                    );
                    row(&mut out, label, "Exoforge static", held(&c.exoforge_static));
                    assert_eq!(c.exoforge_static, c.exoforge_dynamic);
                }
                if table != PaperBspTable::Table5ZatsiorskyDeLeva {
                    continue;
                }
                writeln!(out, "\n| swing sample | method | hip | knee | ankle |").unwrap();
                writeln!(out, "| --- | --- | --- | --- | --- |").unwrap();
                for (label, [h, k, a], rates) in swing {
                    let inputs = person(sex, table, joints(h, k, a));
                    let c = compare(&inputs, &options, &rates).unwrap();
                    row(
                        &mut out,
                        label,
                        "paper (2)–(4) as printed",
                        printed(&c.paper_as_printed),
                    );
                    row(
                        &mut out,
                        label,
                        "paper (2)–(4), Exoforge masses + lengths",
                        printed(&c.paper_equations_exoforge_inputs),
                    );
                    row(&mut out, label, "Exoforge static", held(&c.exoforge_static));
                    row(
                        &mut out,
                        label,
                        "Exoforge dynamic",
                        held(&c.exoforge_dynamic),
                    );
                }
            }
        }
        println!("{out}");
        assert!(out.contains("Exoforge dynamic"));
    }

    /// Eq. (2)–(4) term by term, fed Exoforge's masses and lengths (male 1.80 m / 80 kg, de
    /// Leva), for `docs/kavalieros2022.md` (run with `--nocapture`).
    #[test]
    fn term_by_term_for_the_doc() {
        let mut out = String::new();
        for (label, h, k) in [("hip 30°", 30.0, 0.0), ("hip 90°, knee 90°", 90.0, 90.0)] {
            let inputs = person(
                Sex::Male,
                PaperBspTable::Table5ZatsiorskyDeLeva,
                joints(h, k, 0.0),
            );
            let options = ExoforgeOptions::matching(inputs.table);
            let c = compare(&inputs, &options, &JointRates::default()).unwrap();
            let leg = exoforge_leg(&inputs, &options).unwrap();
            let len = |s: Segment| leg.subject.segment(s).unwrap().length_m;
            let e = c.masses.exoforge;
            let hf = |b: SegmentMassBreakdown| b.human_kg + b.exo_frame_kg;
            let (m1, m2, m3) = (hf(e.thigh), hf(e.shank), hf(e.foot));
            let m4 = m1 + m2;
            let (l1, l2, l3) = (len(Segment::Thigh), len(Segment::Shank), len(Segment::Foot));
            let a = inputs.angles;
            let (s1, s2, c3) = (a.theta1_rad.sin(), a.theta2_rad.sin(), a.theta3_rad.cos());
            let s3 = a.theta3_rad.sin();
            let (mh, mk, ma) = (1.0, 1.0, 1.0);
            let terms: [(&str, f64); 12] = [
                ("T1 m_hip g sin θ1 (N)", mh * G * s1),
                ("T1 m1 g sin θ1 l1/2", m1 * G * s1 * l1 / 2.0),
                ("T1 (m4 + m_knee) g sin θ1 l1", (m4 + mk) * G * s1 * l1),
                (
                    "T1 m2 g (sin θ1 l1 + sin θ2 l2/2)",
                    m2 * G * (s1 * l1 + s2 * l2 / 2.0),
                ),
                (
                    "T1 m3 g (sin θ1 l1 + sin θ2 l2 + cos θ3 l3/2)",
                    m3 * G * (s1 * l1 + s2 * l2 + c3 * l3 / 2.0),
                ),
                (
                    "T1 (m3 + m_Ankle) g (sin θ1 l1 + sin θ2 l2)",
                    (m3 + ma) * G * (s1 * l1 + s2 * l2),
                ),
                ("T2 m_knee g sin θ2 (N)", mk * G * s2),
                ("T2 m2 g sin θ2 l2/2", m2 * G * s2 * l2 / 2.0),
                (
                    "T2 (m3 + m_Ankle) g (sin θ1 l1 + sin θ2 l2)",
                    (m3 + ma) * G * (s1 * l1 + s2 * l2),
                ),
                (
                    "T2 m3 g (sin θ2 l2 + cos θ3 l3/2)",
                    m3 * G * (s2 * l2 + c3 * l3 / 2.0),
                ),
                ("T3 m_Ankle g sin θ3 (N)", ma * G * s3),
                ("T3 m3 g cos θ3 l3/2", m3 * G * c3 * l3 / 2.0),
            ];
            writeln!(out, "\n{label}: m1 {m1:.3}, m2 {m2:.3}, m3 {m3:.3}, m4 {m4:.3} kg; l1 {l1:.3}, l2 {l2:.3}, l3 {l3:.3} m\n").unwrap();
            writeln!(out, "| term | value |\n| --- | --- |").unwrap();
            let mut sums = [0.0; 3];
            for (name, v) in terms {
                let joint = usize::from(name.as_bytes()[1] - b'1');
                sums[joint] += v;
                writeln!(out, "| {name} | {v:.2} |").unwrap();
            }
            let p = c.paper_equations_exoforge_inputs;
            let want = [
                p.t1_hip.printed_sum_nm_plus_n,
                p.t2_knee.printed_sum_nm_plus_n,
                p.t3_ankle.printed_sum_nm_plus_n,
            ];
            for (got, want) in sums.iter().zip(want) {
                assert!((got - want).abs() < 1e-12, "{got} vs {want}");
            }
            let s = c.exoforge_static;
            writeln!(
                out,
                "| Exoforge static τ_hip, −τ_knee, τ_ankle | {:.2}, {:.2}, {:.2} |",
                s.hip_nm, -s.knee_nm, s.ankle_nm
            )
            .unwrap();
        }
        println!("{out}");
    }
}
