//! Populations: many subjects through segment parameters, joint torques over one motion and
//! actuator requirements; group statistics and the coverage of an actuator set.
//!
//! * [`sample`]: a seeded population model (sex, stature, body mass with their correlation) —
//!   every subject has its own random stream seeded from (seed, index), so the result does not
//!   depend on the number of threads.
//! * [`evaluate_subject`]: one subject's requirements at hip, knee and ankle over a prepared
//!   [`Cycle`] (the trial's scaled ground reaction or the support/swing model, no per-sample
//!   allocation); [`evaluate_subject_by_similarity`]: the same through [`similarity`] (the RNEA
//!   once per table, every proportional person by the exact scaling law).
//! * [`stats`]: streaming, mergeable statistics (count, mean, SD, min, max, percentiles) with
//!   bounded memory; [`stats::PopulationStats`] gathers a whole run (or one shard of it).
//! * [`sketch`]: the mergeable quantile sketch (DDSketch, relative accuracy α) behind the
//!   percentiles of large or merged runs.
//! * [`coverage`]: the share of subjects an actuator set covers, the binding check, and the
//!   requirement that covers a target share.
//!
//! SI units inside: m, kg, N·m, rad/s, W.

pub mod coverage;
pub mod sample;
pub mod similarity;
pub mod sketch;
pub mod stats;

use crate::anthropometry::{segment_parameters, BspTable, Segment, Sex, SubjectInput};
use crate::exoskeleton::Exoskeleton;
use crate::gait::cycle::Cycle;
use crate::gait::phases::LegDynamics;
use crate::spatial::Vec3;
use crate::template::human::leg_chain;
use serde::Serialize;
use similarity::SimilarReference;

/// The three joints, proximal to distal.
pub const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

/// One person of a population.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Subject {
    /// Row number in the subjects file (1 = first data row) or sample index (0-based).
    pub id: u64,
    /// Sex (selects the body-segment table rows).
    pub sex: Sex,
    /// Stature (m).
    pub stature_m: f64,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// Measured thigh, shank and foot lengths (m), each overriding the stature rule.
    pub thigh_m: Option<f64>,
    /// Measured shank length (m), overriding the stature rule.
    pub shank_m: Option<f64>,
    /// Measured foot length (m), overriding the stature rule.
    pub foot_m: Option<f64>,
    /// Group label (a column of the subjects file); `None` = the sex.
    pub group: Option<String>,
}

impl Subject {
    /// A subject with stature rules for every length, counted in its sex's group.
    pub fn new(id: u64, sex: Sex, stature_m: f64, body_mass_kg: f64) -> Self {
        Subject {
            id,
            sex,
            stature_m,
            body_mass_kg,
            thigh_m: None,
            shank_m: None,
            foot_m: None,
            group: None,
        }
    }

    /// The group this subject is counted in (besides "all").
    pub fn group_name(&self) -> &str {
        self.group.as_deref().unwrap_or(self.sex.name())
    }

    fn input(&self) -> SubjectInput {
        let mut input = SubjectInput::new(self.sex, self.stature_m, self.body_mass_kg);
        for (segment, length) in [
            (Segment::Thigh, self.thigh_m),
            (Segment::Shank, self.shank_m),
            (Segment::Foot, self.foot_m),
        ] {
            if let Some(l) = length {
                input = input.with_length_m(segment, l);
            }
        }
        input
    }
}

/// Requirements of one joint over the cycle (assistance 1, safety factor 1): the same
/// definitions as [`crate::sizing::Requirements`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct JointDemand {
    /// max |τ| (N·m).
    pub peak_torque_nm: f64,
    /// Time-weighted RMS torque.
    pub rms_torque_nm: f64,
    /// max |q̇| (rad/s).
    pub peak_speed_radps: f64,
    /// max |τ·q̇|.
    pub peak_power_w: f64,
}

/// One subject's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubjectResult {
    /// The subject.
    pub subject: Subject,
    /// Thigh, shank and foot mass (kg, one side).
    pub segment_mass_kg: [f64; 3],
    /// Hip, knee, ankle.
    pub joints: [JointDemand; 3],
    /// Whether the torques came from the similarity law ([`similarity`]) rather than this
    /// subject's own RNEA.
    pub by_similarity: bool,
}

/// Per-thread scratch: nothing subject-specific survives between subjects, but the torque
/// buffer is reused.
#[derive(Debug, Default)]
pub struct Scratch {
    torques: Vec<[f64; 3]>,
}

/// Segment parameters, leg chain (+ exoskeleton), torques over the cycle (the RNEA at every
/// sample) and requirements of one subject. Errors (impossible input) name the subject.
pub fn evaluate_subject(
    subject: &Subject,
    table: &BspTable,
    exo: Option<&Exoskeleton>,
    cycle: &Cycle,
    scratch: &mut Scratch,
) -> Result<SubjectResult, String> {
    evaluate(subject, table, exo, None, cycle, scratch)
}

/// [`evaluate_subject`] without an exoskeleton, through `reference` (of the same table and
/// cycle): when the subject's leg chain is a scaled copy of the reference's, its torques follow
/// from the similarity law τ = μλ(τₛ + λτᵢ) ([`similarity`]; equal to its own RNEA up to
/// rounding), else from its own RNEA.
pub fn evaluate_subject_by_similarity(
    subject: &Subject,
    table: &BspTable,
    reference: &SimilarReference,
    cycle: &Cycle,
    scratch: &mut Scratch,
) -> Result<SubjectResult, String> {
    evaluate(subject, table, None, Some(reference), cycle, scratch)
}

fn evaluate(
    subject: &Subject,
    table: &BspTable,
    exo: Option<&Exoskeleton>,
    reference: Option<&SimilarReference>,
    cycle: &Cycle,
    scratch: &mut Scratch,
) -> Result<SubjectResult, String> {
    let who = |e: &dyn std::fmt::Display| format!("subject {}: {e}", subject.id);
    let params = segment_parameters(table, &subject.input()).map_err(|e| who(&e))?;
    let mass = |s| params.segment(s).map_or(0.0, |p| p.mass_kg);
    let segment_mass_kg = [
        mass(Segment::Thigh),
        mass(Segment::Shank),
        mass(Segment::Foot),
    ];
    let mut chain = leg_chain(&params, None).map_err(|e| who(&e))?;
    if let Some(exo) = exo {
        exo.apply(&mut chain).map_err(|e| who(&e))?;
    }
    let similar = reference.and_then(|r| {
        r.ratios(&chain, subject.stature_m, subject.body_mass_kg)
            .map(|ratios| (r, ratios))
    });
    match similar {
        Some((r, (mu, lambda))) => r.torques_into(mu, lambda, &mut scratch.torques),
        None => {
            let gravity = Vec3::new(0.0, -crate::model::STANDARD_GRAVITY_MPS2, 0.0);
            let mut leg = LegDynamics::new(&chain, gravity).map_err(|e| who(&e))?;
            let worn_kg = exo.map_or(0.0, Exoskeleton::worn_mass_kg);
            let scaling = cycle.ground_scaling(subject.body_mass_kg + worn_kg, &chain);
            cycle.torques_into(&mut leg, scaling, &mut scratch.torques);
        }
    }
    let joints = demands(&scratch.torques, cycle).map_err(|k| {
        format!(
            "subject {}: the {} torque is not finite",
            subject.id, JOINTS[k]
        )
    })?;
    Ok(SubjectResult {
        subject: subject.clone(),
        segment_mass_kg,
        joints,
        by_similarity: similar.is_some(),
    })
}

/// Peak |τ|, time-weighted RMS τ, peak |q̇| and peak |τ q̇| of each joint over the cycle
/// (the definitions of [`crate::sizing::Requirements`]); `Err(joint)` if a torque is not
/// finite.
fn demands(torques: &[[f64; 3]], cycle: &Cycle) -> Result<[JointDemand; 3], usize> {
    let mut joints = [JointDemand::default(); 3];
    let total_w: f64 = cycle.weight_s.iter().sum();
    for (k, j) in joints.iter_mut().enumerate() {
        let mut sum_t2 = 0.0;
        for ((t, state), w) in torques.iter().zip(&cycle.states).zip(&cycle.weight_s) {
            let tau = t[k];
            let qd = [state.hip.qd, state.knee.qd, state.ankle.qd][k];
            j.peak_torque_nm = j.peak_torque_nm.max(tau.abs());
            j.peak_speed_radps = j.peak_speed_radps.max(qd.abs());
            j.peak_power_w = j.peak_power_w.max((tau * qd).abs());
            sum_t2 += w * tau * tau;
        }
        j.rms_torque_nm = (sum_t2 / total_w).sqrt();
        if !(j.peak_torque_nm.is_finite() && j.rms_torque_nm.is_finite()) {
            return Err(k);
        }
    }
    Ok(joints)
}

/// The names of the per-subject metrics, units in the names, in the order of [`metrics`].
pub const METRIC_NAMES: [&str; 17] = [
    "stature_m",
    "body_mass_kg",
    "thigh_mass_kg",
    "shank_mass_kg",
    "foot_mass_kg",
    "hip_peak_torque_Nm",
    "hip_rms_torque_Nm",
    "hip_peak_speed_radps",
    "hip_peak_power_W",
    "knee_peak_torque_Nm",
    "knee_rms_torque_Nm",
    "knee_peak_speed_radps",
    "knee_peak_power_W",
    "ankle_peak_torque_Nm",
    "ankle_rms_torque_Nm",
    "ankle_peak_speed_radps",
    "ankle_peak_power_W",
];

/// The metrics of one result, in the order of [`METRIC_NAMES`].
pub fn metrics(r: &SubjectResult) -> [f64; 17] {
    let mut m = [0.0; 17];
    m[0] = r.subject.stature_m;
    m[1] = r.subject.body_mass_kg;
    m[2..5].copy_from_slice(&r.segment_mass_kg);
    for (k, j) in r.joints.iter().enumerate() {
        m[5 + 4 * k..9 + 4 * k].copy_from_slice(&[
            j.peak_torque_nm,
            j.rms_torque_nm,
            j.peak_speed_radps,
            j.peak_power_w,
        ]);
    }
    m
}
