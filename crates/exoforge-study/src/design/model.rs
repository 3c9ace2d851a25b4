//! The design's joints, holding posture and the exoskeleton with any set of actuator masses
//! on the model (the mass-feedback loop's step B), over the prepared study's stride.

use crate::error::StudyError;
use crate::study::{gravity, Prepared};
use exoforge_core::exoskeleton::{Actuator, Exoskeleton, MassElement, Mount};
use exoforge_core::gait::phases::{Coordinate, DynamicsMode, LegDynamics, LegState, LEG_JOINTS};
use exoforge_core::sizing::JointProfile;
use exoforge_io::design_toml::{DesignFile, JointFile, DEFAULT_ASSISTANCE, DEFAULT_SAFETY_FACTOR};

/// Default holding posture, hip flexion, knee flexion, ankle dorsiflexion (°): quiet standing
/// with slightly flexed hip and knee, on both feet.
pub const DEFAULT_HOLD_DEG: [f64; 3] = [5.0, 5.0, 0.0];
/// Default share of the load above the hip the holding leg carries: 0.5, standing on both feet.
pub const DEFAULT_HOLD_SUPPORT_SHARE: f64 = 0.5;

/// A joint the design sizes an actuator for.
#[derive(Clone, Debug)]
pub struct DesignJoint {
    /// The joint's name (`hip`, `knee` or `ankle`).
    pub name: String,
    /// 0 hip, 1 knee, 2 ankle.
    pub index: usize,
    /// Share of the joint torque the drive supplies (0–1): the design's `[joints.X]`, else the
    /// drive's role in the exoskeleton file, else 1.
    pub assistance_fraction: f64,
    /// Factor on the torque demand, τ × assistance × factor (1–10; default
    /// [`DEFAULT_SAFETY_FACTOR`]).
    pub safety_factor: f64,
    /// Whether the wearer back-drives the drive in swing (the exoskeleton file's role): the
    /// reflected-inertia limit applies only then.
    pub backdriven_in_swing: bool,
    /// Which segment of the joint carries its actuator's housing (from the exoskeleton file).
    pub mount: Mount,
    /// The housing's centre of mass from the joint centre along the mount segment's axis (m).
    pub along_m: f64,
    /// The housing's centre of mass from the joint centre normal to the mount segment's axis (m).
    pub normal_m: f64,
    /// The housing's moment of inertia about its centre of mass per kg of actuator (kg·m²/kg).
    pub inertia_per_kg_m2: f64,
}

/// The prepared study with the design's joints and holding posture.
#[derive(Clone, Debug)]
pub struct DesignModel {
    /// The prepared study: person, motion and stride, with the exoskeleton.
    pub prepared: Prepared,
    /// The exoskeleton as read; [`DesignModel::exo_with`] replaces its design joints' actuators.
    pub exo: Exoskeleton,
    /// Where the exoskeleton came from (the file path or the example's name).
    pub exo_name: String,
    /// The design joints, proximal to distal.
    pub joints: Vec<DesignJoint>,
    /// The holding posture: the `[hold]` angles (default [`DEFAULT_HOLD_DEG`]), at rest.
    pub hold_state: LegState,
    /// Share of the load above the hip carried at the holding posture (0–1).
    pub hold_share: f64,
    /// The prepared study's notes and the holding posture's, for the summary.
    pub notes: Vec<String>,
}

/// Joint torques per stride sample (hip, knee, ankle) and at the holding posture.
pub struct Torques {
    /// Joint torques (N·m) at each stride sample, `[hip, knee, ankle]`.
    pub per_sample: Vec<[f64; 3]>,
    /// Static joint torques (N·m) at the holding posture, `[hip, knee, ankle]`.
    pub hold: [f64; 3],
}

impl DesignModel {
    /// The design's joints and posture from the design file, over `prepared` (which must have
    /// an exoskeleton).
    pub fn new(prepared: Prepared, cfg: &DesignFile) -> Result<Self, StudyError> {
        let Some(named) = prepared.exoskeleton.clone() else {
            return Err(StudyError::input(
                "a design needs an exoskeleton (its actuators' mounts): none given",
            ));
        };
        let prefix = cfg.prefix();
        let joints = design_joints(cfg, &named.exoskeleton, &prepared)?;
        let h = &cfg.hold;
        let deg = [
            h.hip_flexion_deg.unwrap_or(DEFAULT_HOLD_DEG[0]),
            h.knee_flexion_deg.unwrap_or(DEFAULT_HOLD_DEG[1]),
            h.ankle_dorsiflexion_deg.unwrap_or(DEFAULT_HOLD_DEG[2]),
        ];
        for (name, d) in [
            "hip_flexion_deg",
            "knee_flexion_deg",
            "ankle_dorsiflexion_deg",
        ]
        .iter()
        .zip(deg)
        {
            if !(d.is_finite() && d.abs() <= 150.0) {
                return Err(StudyError::input(format!(
                    "{prefix}[hold] {name} = {d}; allowed: −150 to 150°"
                )));
            }
        }
        let hold_share = h.support_share.unwrap_or(DEFAULT_HOLD_SUPPORT_SHARE);
        if !(0.0..=1.0).contains(&hold_share) {
            return Err(StudyError::input(format!(
                "{prefix}[hold] support_share = {hold_share}; allowed: 0 to 1"
            )));
        }
        let c = |d: f64| Coordinate {
            q: d.to_radians(),
            qd: 0.0,
            qdd: 0.0,
        };
        let hold_state = LegState {
            hip: c(deg[0]),
            knee: c(deg[1]),
            ankle: c(deg[2]),
            ..Default::default()
        };
        let mut notes = prepared.notes.clone();
        notes.push(format!(
            "holding posture: hip {}°, knee {}°, ankle {}°, carrying {:.0} % of the upper body (static, held indefinitely)",
            deg[0], deg[1], deg[2], 100.0 * hold_share
        ));
        Ok(DesignModel {
            exo: named.exoskeleton,
            exo_name: named.source,
            prepared,
            joints,
            hold_state,
            hold_share,
            notes,
        })
    }

    /// The exoskeleton with the design joints' actuators replaced by `masses` (kg, `None`: no
    /// actuator there). Reflected inertia is not put on as armature: the sizing counts it on the
    /// motor side.
    pub fn exo_with(&self, masses: &[Option<f64>]) -> Exoskeleton {
        let mut exo = self.exo.clone();
        exo.actuators
            .retain(|a| !self.joints.iter().any(|j| j.name == a.joint));
        for (j, m) in self.joints.iter().zip(masses) {
            if let Some(m) = m {
                exo.actuators.push(Actuator {
                    joint: j.name.clone(),
                    body: MassElement {
                        mass_kg: *m,
                        along_m: j.along_m,
                        normal_m: j.normal_m,
                        inertia_kgm2: j.inertia_per_kg_m2 * m,
                    },
                    mount: j.mount,
                    reflected_inertia_kgm2: 0.0,
                    role: exoforge_core::exoskeleton::DriveRole {
                        assistance_fraction: Some(j.assistance_fraction),
                        backdriven_in_swing: j.backdriven_in_swing,
                    },
                });
            }
        }
        exo
    }

    /// Joint torques with `exo` (or no exoskeleton) on the leg: the study's one evaluation, and
    /// the static holding torques.
    pub fn torques(&self, exo: Option<&Exoskeleton>) -> Result<Torques, StudyError> {
        let per_sample = self.prepared.joint_torques(exo)?;
        let chain = self.prepared.leg_with(exo)?;
        let mut leg = LegDynamics::new(&chain, gravity())?;
        let h = leg.support_swing(
            &self.hold_state,
            Some(self.hold_share),
            DynamicsMode::Static,
        );
        Ok(Torques {
            per_sample,
            hold: [h.hip_nm, h.knee_nm, h.ankle_nm],
        })
    }

    /// The demand profiles of the design joints from `torques`.
    pub fn profiles(&self, torques: &Torques) -> Result<Vec<JointProfile>, StudyError> {
        let [_, qd, qdd] = self.prepared.joint_kinematics();
        let time = self.prepared.motion.stride_time_s().to_vec();
        let period = Some(self.prepared.motion.stride.duration_s);
        let limb_inertia = &self.prepared.limb_inertia_kgm2;
        self.joints
            .iter()
            .map(|j| {
                let k = j.index;
                let column = |v: &[[f64; 3]]| v.iter().map(|x| x[k]).collect::<Vec<f64>>();
                JointProfile::new(
                    &j.name,
                    time.clone(),
                    &column(&torques.per_sample),
                    column(&qd),
                    column(&qdd),
                    period,
                    torques.hold[k],
                    j.assistance_fraction,
                    j.safety_factor,
                )
                .map(|p| {
                    if j.backdriven_in_swing {
                        p.with_limb_inertia(limb_inertia[k])
                    } else {
                        p.decoupled_in_swing()
                    }
                })
                .map_err(|e| StudyError::input(format!("[joints.{}] {e}", j.name)))
            })
            .collect()
    }
}

fn design_joints(
    cfg: &DesignFile,
    exo: &Exoskeleton,
    prepared: &Prepared,
) -> Result<Vec<DesignJoint>, StudyError> {
    let prefix = cfg.prefix();
    let leg = &prepared.person.leg;
    let available: Vec<&str> = leg.joints.iter().map(|j| j.name.as_str()).collect();
    let mut names: Vec<(String, JointFile)> = if cfg.joints.is_empty() {
        exo.actuators
            .iter()
            .map(|a| (a.joint.clone(), JointFile::default()))
            .collect()
    } else {
        cfg.joints.iter().map(|(k, v)| (k.clone(), *v)).collect()
    };
    if names.is_empty() {
        return Err(StudyError::input(format!(
            "{prefix}no joint to size: the exoskeleton has no actuator and the config no [joints.NAME]"
        )));
    }
    // Proximal to distal.
    names.sort_by_key(|(n, _)| LEG_JOINTS.iter().position(|j| j == n).unwrap_or(usize::MAX));
    names
        .into_iter()
        .map(|(name, f)| {
            let Some(index) = LEG_JOINTS.iter().position(|j| *j == name) else {
                return Err(StudyError::input(format!(
                    "{prefix}[joints.{name}]: the model has no joint '{name}'; it has: {}",
                    available.join(", ")
                )));
            };
            let Some(t) = exo.actuators.iter().find(|x| x.joint == name) else {
                return Err(StudyError::input(format!(
                    "{prefix}[joints.{name}]: the exoskeleton '{}' has no actuator at the {name} (add [actuator.{name}] to the exoskeleton file: its mount, offsets and housing inertia place the chosen drive)",
                    exo.name
                )));
            };
            // The design's [joints.X], else the drive's role in the exoskeleton file, else 1.
            let a = f
                .assistance_fraction
                .or(t.role.assistance_fraction)
                .unwrap_or(DEFAULT_ASSISTANCE);
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(StudyError::input(format!(
                    "{prefix}[joints.{name}] assistance_fraction = {a}; allowed: 0 to 1 (1 = the exoskeleton supplies the whole joint torque, 0.3 = 30 % assistance)"
                )));
            }
            let sf = f.safety_factor.unwrap_or(DEFAULT_SAFETY_FACTOR);
            if !(sf.is_finite() && (1.0..=10.0).contains(&sf)) {
                return Err(StudyError::input(format!(
                    "{prefix}[joints.{name}] safety_factor = {sf}; allowed: 1 to 10"
                )));
            }
            Ok(DesignJoint {
                name,
                index,
                assistance_fraction: a,
                safety_factor: sf,
                backdriven_in_swing: t.role.backdriven_in_swing,
                mount: t.mount,
                along_m: t.body.along_m,
                normal_m: t.body.normal_m,
                inertia_per_kg_m2: if t.body.mass_kg > 0.0 {
                    t.body.inertia_kgm2 / t.body.mass_kg
                } else {
                    0.0
                },
            })
        })
        .collect()
}
