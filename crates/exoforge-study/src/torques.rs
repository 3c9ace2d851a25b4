//! Joint torques and powers over the stride, split into what the limb, the exoskeleton's
//! structure and its drives need.
//!
//! # The split
//! With the exoskeleton worn, τ = τ_limb + τ_structure + τ_drive:
//! - τ_limb: the person alone (the trial's reaction scaled to the body's weight);
//! - τ_structure: frames, housings and payload as masses (and their weight on the feet): the
//!   torque with the exoskeleton but no reflected inertia, less τ_limb;
//! - τ_drive: the drives' reflected rotor and gear inertia N²J·q̈ (joint armature): the full
//!   torque less the two above. Drive friction is not modelled (0).

use crate::error::StudyError;
use crate::motion::Stride;
use crate::study::{GroundSource, Prepared, TorqueMethod};
use exoforge_core::anthropometry::BspModel;
use exoforge_core::exoskeleton::Exoskeleton;
use exoforge_core::gait::cycle::GroundScaling;
use exoforge_core::gait::phases::DynamicsMode;
use exoforge_core::paper::kavalieros2022::{
    paper_torques_as_printed, PaperAngles, PaperBspTable, PaperInputs,
};
use serde::Serialize;

/// Joint names in result order.
pub const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

/// The three parts of each joint torque (N·m per sample, hip/knee/ankle).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorqueSplit {
    /// τ_limb: the person alone (no exoskeleton).
    pub limb_nm: Vec<[f64; 3]>,
    /// τ_structure: the exoskeleton without reflected inertia, less τ_limb.
    pub structure_nm: Vec<[f64; 3]>,
    /// τ_drive: the full torque less the exoskeleton without reflected inertia (N²J·q̈).
    pub drive_nm: Vec<[f64; 3]>,
}

/// One joint's figures over the stride.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointTorqueSummary {
    /// The joint's name (one of [`JOINTS`]).
    pub joint: &'static str,
    /// max |τ| over the stride (N·m).
    pub peak_abs_torque_nm: f64,
    /// Time-weighted RMS over the stride.
    pub rms_torque_nm: f64,
    /// max |τ·q̇| over the stride (W); `None` for the paper's static equations (no power).
    pub peak_abs_power_w: Option<f64>,
    /// Peak |τ_limb| (N·m), when the exoskeleton is worn; each part's own peak.
    pub limb_peak_abs_torque_nm: Option<f64>,
    /// Peak |τ_structure| (N·m), when the exoskeleton is worn.
    pub structure_peak_abs_torque_nm: Option<f64>,
    /// Peak |τ_drive| (N·m), when the exoskeleton is worn.
    pub drive_peak_abs_torque_nm: Option<f64>,
    /// The drives' reflected inertia at the joint (kg·m²), when the exoskeleton has a drive
    /// there.
    pub reflected_inertia_kgm2: Option<f64>,
    /// The limb's own inertia about the joint (kg·m², everything distal, limb straight), beside
    /// `reflected_inertia_kgm2`.
    pub limb_inertia_kgm2: Option<f64>,
}

/// Masses of the model (kg).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Masses {
    /// The person's body mass.
    pub body_kg: f64,
    /// The exoskeleton file's side (0 without one).
    pub exoskeleton_one_side_kg: f64,
    /// The whole worn exoskeleton, both sides (twice the file's side).
    pub exoskeleton_worn_kg: f64,
    /// One leg chain with its exoskeleton parts (the pelvis carrying the rest of the body).
    pub leg_chain_kg: f64,
}

/// Joint torques over the stride.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TorqueResult {
    /// The motion's name.
    pub motion: String,
    /// The stride evaluated.
    pub stride: Stride,
    /// The person, in one line ([`crate::person::Person::describe`]).
    pub person: String,
    /// The exoskeleton's name and source, `name (source)`.
    pub exoskeleton: Option<String>,
    /// Dynamic or static torques.
    pub mode: DynamicsMode,
    /// How the torques were computed.
    pub method: TorqueMethod,
    /// Where the stride's ground reaction comes from.
    pub ground: GroundSource,
    /// Forces × k, positions × s applied to the trial's reaction (measured reactions only).
    pub ground_scaling: Option<GroundScaling>,
    /// Body, exoskeleton and leg-chain masses.
    pub masses: Masses,
    /// Time of each stride sample (s, the motion's clock).
    pub time_s: Vec<f64>,
    /// Each sample's place in the gait cycle (%, 0 at the stride's start).
    pub gait_cycle_pct: Vec<f64>,
    /// "stance" or "swing" per sample ("—" for the paper's static equations).
    pub phase: Vec<&'static str>,
    /// Share of the upper body carried (support/swing model).
    pub support_share: Vec<Option<f64>>,
    /// Joint angles per sample, hip/knee/ankle (rad; + = flexion, dorsiflexion).
    pub angle_rad: Vec<[f64; 3]>,
    /// Joint angular velocities per sample, hip/knee/ankle (rad/s).
    pub velocity_radps: Vec<[f64; 3]>,
    /// Joint torques per sample, hip/knee/ankle (N·m; the generalised force conjugate to the
    /// angle, on the distal segment; + = flexion, dorsiflexion).
    pub torque_nm: Vec<[f64; 3]>,
    /// τ·q̇ (W); `None` for the paper's static equations.
    pub power_w: Option<Vec<[f64; 3]>>,
    /// τ = τ_limb + τ_structure + τ_drive (module docs), when the exoskeleton is worn.
    pub split: Option<TorqueSplit>,
    /// The source's published moments (per kg × body mass, Exoforge's sign).
    pub published_nm: Option<Vec<[f64; 3]>>,
    /// Per joint, hip/knee/ankle: peaks, RMS and the split's peaks.
    pub joints: Vec<JointTorqueSummary>,
    /// The study's notes and the method, split, scaling and sign convention, in words.
    pub notes: Vec<String>,
}

fn peak_abs(v: &[[f64; 3]], k: usize) -> f64 {
    v.iter().map(|t| t[k].abs()).fold(0.0, f64::max)
}

fn rms(v: &[[f64; 3]], k: usize, weight_s: &[f64]) -> f64 {
    let total: f64 = weight_s.iter().sum();
    (v.iter()
        .zip(weight_s)
        .map(|(t, w)| w * t[k] * t[k])
        .sum::<f64>()
        / total)
        .sqrt()
}

fn minus(a: &[[f64; 3]], b: &[[f64; 3]]) -> Vec<[f64; 3]> {
    a.iter()
        .zip(b)
        .map(|(x, y)| [x[0] - y[0], x[1] - y[1], x[2] - y[2]])
        .collect()
}

impl Prepared {
    /// Joint torques and powers over the stride with the study's exoskeleton, split when one
    /// is worn.
    pub fn torques(&self) -> Result<TorqueResult, StudyError> {
        let exo = self.exoskeleton.as_ref().map(|e| &e.exoskeleton);
        let [angle_rad, velocity_radps, _] = self.joint_kinematics();
        let mut notes = self.notes.clone();
        let (torque_nm, power_w, split, phase) = match self.options.method {
            TorqueMethod::Kavalieros2022 => {
                notes.push("method: kavalieros2022 eq. (1)–(4) as printed, static, θ1..θ3 read as thigh/shank angle from vertical and foot angle from horizontal (replication only: the sums mix N·m and N, see docs/kavalieros2022.md); knee = −T2 (T2 is an extensor torque)".into());
                (
                    self.paper_torques(exo, &angle_rad)?,
                    None,
                    None,
                    vec!["—"; angle_rad.len()],
                )
            }
            TorqueMethod::Exoforge | TorqueMethod::SupportSwing => {
                let total = self.joint_torques(exo)?;
                let split = match exo {
                    Some(e) => {
                        let limb = self.joint_torques(None)?;
                        let structure = self.joint_torques(Some(&e.without_reflected_inertia()))?;
                        Some(TorqueSplit {
                            drive_nm: minus(&total, &structure),
                            structure_nm: minus(&structure, &limb),
                            limb_nm: limb,
                        })
                    }
                    None => None,
                };
                let power: Vec<[f64; 3]> = total
                    .iter()
                    .zip(&velocity_radps)
                    .map(|(t, w)| [t[0] * w[0], t[1] * w[1], t[2] * w[2]])
                    .collect();
                let phase = match &self.cycle.ground {
                    Some(g) => g
                        .reactions
                        .iter()
                        .map(|r| if r.is_some() { "stance" } else { "swing" })
                        .collect(),
                    None => self
                        .cycle
                        .shares
                        .iter()
                        .map(|s| if s.is_some() { "stance" } else { "swing" })
                        .collect(),
                };
                (total, Some(power), split, phase)
            }
        };
        let chain = self.leg_with(exo)?;
        let limb_inertia = &self.limb_inertia_kgm2;
        let joints = (0..3)
            .map(|k| {
                let reflected = exo.and_then(|e| {
                    e.actuators
                        .iter()
                        .filter(|a| a.joint == JOINTS[k])
                        .map(|a| a.reflected_inertia_kgm2)
                        .reduce(|a, b| a + b)
                });
                JointTorqueSummary {
                    joint: JOINTS[k],
                    peak_abs_torque_nm: peak_abs(&torque_nm, k),
                    rms_torque_nm: rms(&torque_nm, k, &self.cycle.weight_s),
                    peak_abs_power_w: power_w.as_ref().map(|p| peak_abs(p, k)),
                    limb_peak_abs_torque_nm: split.as_ref().map(|s| peak_abs(&s.limb_nm, k)),
                    structure_peak_abs_torque_nm: split
                        .as_ref()
                        .map(|s| peak_abs(&s.structure_nm, k)),
                    drive_peak_abs_torque_nm: split.as_ref().map(|s| peak_abs(&s.drive_nm, k)),
                    reflected_inertia_kgm2: reflected,
                    limb_inertia_kgm2: reflected.map(|_| limb_inertia[k]),
                }
            })
            .collect::<Vec<_>>();
        if split.is_some() {
            let parts: Vec<String> = joints
                .iter()
                .map(|j| {
                    format!(
                        "{} {:.1} = limb {:.1} + structure {:.1} + drive {:.1}",
                        j.joint,
                        j.peak_abs_torque_nm,
                        j.limb_peak_abs_torque_nm.unwrap_or(0.0),
                        j.structure_peak_abs_torque_nm.unwrap_or(0.0),
                        j.drive_peak_abs_torque_nm.unwrap_or(0.0)
                    )
                })
                .collect();
            notes.push(format!(
                "split of the peak |torque| (N·m; each part's own peak): {}; drive = reflected rotor and gear inertia N²J·q̈, friction not modelled",
                parts.join("; ")
            ));
            for j in joints.iter().filter(|j| j.reflected_inertia_kgm2.is_some()) {
                notes.push(format!(
                    "{}: reflected drive inertia {:.4} kg·m² = {:.1} × the limb's own inertia about the joint ({:.4} kg·m², everything distal, limb straight)",
                    j.joint,
                    j.reflected_inertia_kgm2.unwrap_or(0.0),
                    j.reflected_inertia_kgm2.unwrap_or(0.0) / j.limb_inertia_kgm2.unwrap_or(f64::NAN),
                    j.limb_inertia_kgm2.unwrap_or(0.0)
                ));
            }
        }
        let body = self.person.body_mass_kg;
        let published_nm = self.reference_moments_nm_per_kg.as_ref().map(|r| {
            (0..r[0].len())
                .map(|i| [r[0][i] * body, r[1][i] * body, r[2][i] * body])
                .collect()
        });
        if published_nm.is_some() {
            notes.push("published_Nm: the source's mean joint moments per kg × body mass, in Exoforge's sign (for comparison)".into());
        }
        notes.push("sign convention: torque = generalised force conjugate to the angle, applied to the distal segment; + = flexion (hip, knee) / dorsiflexion (ankle); power = torque × angular velocity".into());
        let ground_scaling = match self.ground {
            GroundSource::Measured { .. } | GroundSource::Estimated { .. } => {
                Some(self.ground_scaling(exo, &chain))
            }
            GroundSource::SupportSwing => None,
        };
        if let Some(g) = ground_scaling {
            notes.push(format!(
                "ground reaction × {:.4} (body {} kg + worn exoskeleton {:.3} kg), positions × {:.4} (leg length ratio)",
                g.force_factor,
                body,
                exo.map_or(0.0, Exoskeleton::worn_mass_kg),
                g.length_factor
            ));
        }
        Ok(TorqueResult {
            motion: self.motion.motion().name.clone(),
            stride: self.motion.stride.clone(),
            person: self.person.describe(),
            exoskeleton: self
                .exoskeleton
                .as_ref()
                .map(|e| format!("{} ({})", e.exoskeleton.name, e.source)),
            mode: self.options.mode,
            method: self.options.method,
            ground: self.ground.clone(),
            ground_scaling,
            masses: Masses {
                body_kg: body,
                exoskeleton_one_side_kg: exo.map_or(0.0, Exoskeleton::mass_kg),
                exoskeleton_worn_kg: exo.map_or(0.0, Exoskeleton::worn_mass_kg),
                leg_chain_kg: chain.mass_kg(),
            },
            time_s: self.motion.stride_time_s().to_vec(),
            gait_cycle_pct: self.cycle_fractions().iter().map(|f| 100.0 * f).collect(),
            phase,
            support_share: self.cycle.shares.clone(),
            angle_rad,
            velocity_radps,
            torque_nm,
            power_w,
            split,
            published_nm,
            joints,
            notes,
        })
    }

    /// The paper's printed equations at each sample (hip, −T2, ankle).
    fn paper_torques(
        &self,
        exo: Option<&Exoskeleton>,
        angle_rad: &[[f64; 3]],
    ) -> Result<Vec<[f64; 3]>, StudyError> {
        let (Some(sex), Some(stature_m)) = (self.person.sex, self.person.stature_m) else {
            return Err(StudyError::input(
                "the kavalieros2022 equations scale their tables from sex, stature and mass: give --sex, --stature-m and --mass-kg",
            ));
        };
        // The paper's own table of the person's: Dempster's (Table 4) for the Dempster person,
        // else Zatsiorsky–de Leva (Table 5).
        let table = match self.person.bundled_table {
            Some(BspModel::DempsterWinter2009) => PaperBspTable::Table4Dempster,
            _ => PaperBspTable::Table5ZatsiorskyDeLeva,
        };
        let actuator = |joint: &str| {
            exo.map_or(0.0, |e| {
                e.actuators
                    .iter()
                    .filter(|a| a.joint == joint)
                    .map(|a| a.body.mass_kg)
                    .sum()
            })
        };
        let base = PaperInputs {
            sex,
            stature_m,
            body_mass_kg: self.person.body_mass_kg,
            exo_total_mass_kg: exo.map_or(0.0, Exoskeleton::mass_kg),
            actuator_hip_kg: actuator("hip"),
            actuator_knee_kg: actuator("knee"),
            actuator_ankle_kg: actuator("ankle"),
            table,
            angles: PaperAngles::from_joint_angles(0.0, 0.0, 0.0),
        };
        base.validate()
            .map_err(|e| StudyError::input(e.to_string()))?;
        angle_rad
            .iter()
            .map(|q| {
                let inputs = PaperInputs {
                    angles: PaperAngles::from_joint_angles(q[0], q[1], q[2]),
                    ..base.clone()
                };
                let t = paper_torques_as_printed(&inputs)
                    .map_err(|e| StudyError::input(e.to_string()))?;
                Ok([
                    t.t1_hip.printed_sum_nm_plus_n,
                    -t.t2_knee.printed_sum_nm_plus_n,
                    t.t3_ankle.printed_sum_nm_plus_n,
                ])
            })
            .collect()
    }
}
