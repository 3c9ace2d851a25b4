//! A study — person, exoskeleton, motion, options — prepared once: the motion loaded and
//! differentiated, its stride chosen, the person resolved, the trial's ground reaction set up
//! for the one scaling rule ([`exoforge_core::gait::cycle`]). Every question (torques, design,
//! hydraulic sizing, population) is asked of the [`Prepared`] study.

use crate::error::StudyError;
use crate::exoskeleton::{ExoSpec, NamedExoskeleton};
use crate::motion::{prepare_motion, MotionSpec, PreparedMotion};
use crate::person::{resolve, Person, PersonFlags, PersonSource, PersonSpec};
use exoforge_core::exoskeleton::Exoskeleton;
use exoforge_core::gait::cycle::{leg_length_m, Cycle, GroundScaling, TrialGround};
use exoforge_core::gait::phases::{
    ground_reactions, leg_states, DynamicsMode, LegDynamics, LegState,
};
use exoforge_core::model::STANDARD_GRAVITY_MPS2;
use exoforge_core::spatial::Vec3;
use exoforge_core::template::SagittalChain;
use serde::Serialize;

/// How joint torques are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueMethod {
    /// Multibody inverse dynamics: the measured ground reaction if the motion has one, else the
    /// reaction estimated from its kinematics ([`crate::ground`]); the support/swing model only
    /// where no estimate can be made (said in the notes).
    #[default]
    Exoforge,
    /// The support/swing model of the paper's method whatever the motion holds: hip as base in
    /// swing, foot as base in support with the body above the hip as load, shared linearly in
    /// double support.
    SupportSwing,
    /// kavalieros2022 eq. (1)–(4) as printed (static; replication only, docs/kavalieros2022.md).
    Kavalieros2022,
}

/// Options of a study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StudyOptions {
    /// Dynamic (default) or static torques (gravity only: q̇ = q̈ = 0).
    pub mode: DynamicsMode,
    /// How joint torques are computed (default [`TorqueMethod::Exoforge`]).
    pub method: TorqueMethod,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            mode: DynamicsMode::Dynamic,
            method: TorqueMethod::Exoforge,
        }
    }
}

/// What a study is about.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Study {
    /// Who walks the motion (resolved by [`crate::person`]'s rule).
    pub person: PersonSpec,
    /// The exoskeleton worn, if any.
    pub exoskeleton: ExoSpec,
    /// The motion and how its stride is chosen.
    pub motion: MotionSpec,
    /// Dynamics mode and torque method.
    pub options: StudyOptions,
    /// How the front end names the person's inputs in messages.
    pub person_flags: Option<PersonFlags>,
}

/// Where the stride's ground reactions come from.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GroundSource {
    /// The trial's measured reaction on the studied foot, scaled by the one rule.
    Measured {
        /// Mass the trial's stride-mean vertical force carries (kg).
        supported_mass_kg: f64,
        /// Feet the force was measured on (1: the other foot taken half a stride later).
        feet_measured: usize,
        /// Thigh + shank of the trial's subject (m): the reaction's length scale.
        trial_leg_length_m: f64,
    },
    /// No measured reaction: estimated from the motion's kinematics for a body of
    /// `body_mass_kg` ([`crate::ground`]), then scaled by the same rule as a measured one.
    Estimated {
        /// Mass of the body the estimate carries (kg).
        body_mass_kg: f64,
        /// Thigh + shank of that body (m): the reaction's length scale.
        trial_leg_length_m: f64,
        /// The hip trajectory was rebuilt from the feet on the floor (the motion had none).
        hip_reconstructed: bool,
        /// What the estimate was measured to reach ([`crate::ground::ESTIMATE_ACCURACY`]).
        accuracy: &'static str,
    },
    /// The support/swing model (asked for, or no reaction measured and none estimable).
    SupportSwing,
}

/// A study prepared once.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The motion, loaded and differentiated, with its chosen stride.
    pub motion: PreparedMotion,
    /// The person, resolved.
    pub person: Person,
    /// The exoskeleton worn, read and validated, and where it came from.
    pub exoskeleton: Option<NamedExoskeleton>,
    /// The stride's leg states, support shares, sample durations and trial ground reaction.
    pub cycle: Cycle,
    /// Where the stride's ground reaction comes from.
    pub ground: GroundSource,
    /// The study's dynamics mode and torque method.
    pub options: StudyOptions,
    /// Published moments per kg for comparison (hip, knee, ankle per stride sample).
    pub reference_moments_nm_per_kg: Option<[Vec<f64>; 3]>,
    /// The person's own inertia about each leg joint (kg·m², everything distal, limb straight;
    /// [`exoforge_core::template::SagittalChain::distal_inertia_kgm2`]), computed once.
    pub limb_inertia_kgm2: Vec<f64>,
    /// The motion's, person's and ground reaction's notes, in words, for every output.
    pub notes: Vec<String>,
}

/// Gravity in the sagittal model (y up).
pub fn gravity() -> Vec3 {
    Vec3::new(0.0, -STANDARD_GRAVITY_MPS2, 0.0)
}

impl Study {
    /// A study of the bundled defaults: Winter's trial with its subject, no exoskeleton.
    pub fn new(person: PersonSpec, exoskeleton: ExoSpec, motion: MotionSpec) -> Self {
        Study {
            person,
            exoskeleton,
            motion,
            ..Default::default()
        }
    }

    /// Loads and checks everything once.
    pub fn prepare(&self) -> Result<Prepared, StudyError> {
        let flags = self.person_flags.unwrap_or(PersonFlags::CLI);
        let mut motion = prepare_motion(&self.motion)?;
        let person = resolve(&self.person, &motion.loaded, &flags)?;
        let exoskeleton = self.exoskeleton.load()?;
        if let Some(e) = &exoskeleton {
            // The exoskeleton must fit this leg (unknown segments or joints, values out of
            // range are errors naming the file).
            e.exoskeleton
                .apply(&mut person.leg.clone())
                .map_err(|err| StudyError::from(err).context(&e.source))?;
        }
        let trial_leg = trial_leg_length_m(&motion, Some(&person), &flags)?;
        let (cycle, ground, mut notes) =
            self.stride_cycle(&mut motion, trial_leg, || Ok(person.clone()))?;
        for (k, n) in person.notes.iter().enumerate() {
            notes.insert(motion.notes.len() + k, n.clone());
        }
        let reference_moments_nm_per_kg =
            motion.loaded.reference_moments_nm_per_kg.as_ref().map(|r| {
                r.clone()
                    .map(|v| v[motion.stride.start_index..motion.stride.end_index].to_vec())
            });
        let limb_inertia_kgm2 = person.leg.distal_inertia_kgm2()?;
        Ok(Prepared {
            motion,
            person,
            exoskeleton,
            cycle,
            ground,
            options: self.options,
            reference_moments_nm_per_kg,
            limb_inertia_kgm2,
            notes,
        })
    }

    /// The stride as a [`Cycle`] for many people (a population): no person resolved; the
    /// trial's ground reaction is used where the trial's subject is known (its leg length scales
    /// positions), else the support/swing model.
    pub fn prepare_stride(
        &self,
    ) -> Result<(PreparedMotion, Cycle, GroundSource, Vec<String>), StudyError> {
        let flags = self.person_flags.unwrap_or(PersonFlags::CLI);
        let mut motion = prepare_motion(&self.motion)?;
        let trial_leg = trial_leg_length_m(&motion, None, &flags)?;
        let loaded = motion.loaded.clone();
        let (cycle, ground, notes) = self.stride_cycle(&mut motion, trial_leg, || {
            // The trial's own subject where the motion carries one, else the reference person.
            match resolve(&PersonSpec::default(), &loaded, &flags) {
                Ok(p) => Ok(p),
                Err(_) => resolve(&reference_person(), &loaded, &flags),
            }
        })?;
        Ok((motion, cycle, ground, notes))
    }

    /// The stride's cycle; `trial_leg_length_m` `None` when the trial's subject is unknown (its
    /// measured ground reaction cannot be scaled to anyone and is left out). Without a usable
    /// measured reaction the reaction is estimated from the kinematics for `performer` (the
    /// person who walks the motion), whose foot events also cut a motion that has none.
    fn stride_cycle(
        &self,
        motion: &mut PreparedMotion,
        trial_leg_length_m: Option<f64>,
        performer: impl FnOnce() -> Result<Person, StudyError>,
    ) -> Result<(Cycle, GroundSource, Vec<String>), StudyError> {
        let side = motion.stride.side;
        let measured = match self.options.method {
            TorqueMethod::Exoforge => ground_reactions(motion.motion(), side),
            TorqueMethod::SupportSwing | TorqueMethod::Kavalieros2022 => None,
        };
        let mut estimate_notes = Vec::new();
        if measured.is_some() && trial_leg_length_m.is_none() {
            estimate_notes.push("the motion's measured ground reactions are not used: the trial's subject is unknown, so they cannot be scaled to other people".to_string());
        }
        let measured = measured.zip(trial_leg_length_m);
        let estimated = match (self.options.method, &measured) {
            (TorqueMethod::Exoforge, None) => {
                match performer().and_then(|p| crate::ground::estimate(motion.motion(), &p)) {
                    Ok(e) => {
                        if motion.adopt_kinematic_events(&e.estimate.events, &self.motion)? {
                            estimate_notes.push("gait events detected from the foot kinematics (the motion has none; docs/ground_estimate.md)".to_string());
                        }
                        Some(e)
                    }
                    Err(why) => {
                        estimate_notes.push(format!(
                            "torques: the ground reaction could not be estimated from the kinematics ({why}); the support/swing model is used"
                        ));
                        None
                    }
                }
            }
            _ => None,
        };
        let m = motion.motion();
        let stride = &motion.stride;
        let range = stride.start_index..stride.end_index;
        let states: Vec<LegState> = match &estimated {
            Some(e) => e.estimate.states(side)[range.clone()].to_vec(),
            None => leg_states(m, side).map_err(StudyError::input)?[range.clone()].to_vec(),
        };
        let time_s = &m.time_s[range.clone()];
        let mut cycle = Cycle::new(
            &m.name,
            states,
            time_s,
            Some(stride.duration_s),
            stride.events,
            self.options.mode,
        )
        .map_err(StudyError::input)?;
        let mut notes = motion.notes.clone();
        notes.append(&mut estimate_notes);
        let ground = if let Some((reactions, trial_leg_length_m)) = measured {
            let hip = format!("hip_x{}", side.suffix());
            if m.position(&hip).is_none() {
                return Err(StudyError::input(format!(
                    "motion '{}' has ground reactions but no hip-joint trajectory ({hip}, hip_y{}): the ground reaction and the leg must share the lab frame",
                    m.name,
                    side.suffix()
                )));
            }
            let vertical: Vec<Vec<f64>> = m
                .ground
                .iter()
                .map(|g| g.force_n[range.clone()].iter().map(|f| f[1]).collect())
                .collect();
            let feet: Vec<&[f64]> = vertical.iter().map(Vec::as_slice).collect();
            let supported_mass_kg = TrialGround::supported_mass_kg(&feet, &cycle.weight_s);
            cycle = cycle
                .with_ground(TrialGround {
                    reactions: reactions[range.clone()].to_vec(),
                    supported_mass_kg,
                    trial_leg_length_m,
                })
                .map_err(StudyError::input)?;
            notes.push(format!(
                "torques: the trial's measured ground reaction on the foot at the centre of pressure, pelvis driven by the hip trajectory and trunk angle (multibody, Winter's bottom-up method); over the stride the vertical force of {} carries {supported_mass_kg:.2} kg, scaled to the weight carried here (body + worn exoskeleton; docs/study.md)",
                if feet.len() == 1 { "the measured foot and the other taken half a stride later" } else { "both feet" }
            ));
            GroundSource::Measured {
                supported_mass_kg,
                feet_measured: feet.len(),
                trial_leg_length_m,
            }
        } else if let Some(e) = estimated {
            cycle = cycle
                .with_ground(TrialGround {
                    reactions: e.estimate.side(side)[range.clone()].to_vec(),
                    supported_mass_kg: e.body_mass_kg,
                    trial_leg_length_m: e.leg_length_m,
                })
                .map_err(StudyError::input)?;
            notes.push(format!(
                "torques: the ground reaction estimated from the kinematics for a body of {:.2} kg (no force data), multibody inverse dynamics as for a measured one, scaled to the weight carried here (body + worn exoskeleton)",
                e.body_mass_kg
            ));
            notes.extend(
                e.estimate
                    .notes
                    .iter()
                    .map(|n| format!("ground estimate: {n}")),
            );
            notes.push(crate::ground::ESTIMATE_ACCURACY.to_string());
            GroundSource::Estimated {
                body_mass_kg: e.body_mass_kg,
                trial_leg_length_m: e.leg_length_m,
                hip_reconstructed: e.hip_reconstructed(),
                accuracy: crate::ground::ESTIMATE_ACCURACY,
            }
        } else {
            if self.options.method != TorqueMethod::Kavalieros2022 {
                notes.push("torques: support/swing model without force plate (hip as base in swing, foot as base in support with the body above the hip as load, shared linearly in double support)".into());
            }
            GroundSource::SupportSwing
        };
        if self.options.mode == DynamicsMode::Static {
            notes.push("static mode: gravity (and any ground reaction) only, no segment inertia (quasi-static)".into());
        }
        Ok((cycle, ground, notes))
    }
}

/// The person a population's stride is walked by when its motion carries no subject: a
/// 1.75 m, 75 kg man of the default table (the reaction is then scaled to each subject).
pub fn reference_person() -> PersonSpec {
    PersonSpec::new(exoforge_core::anthropometry::Sex::Male, 1.75, 75.0)
}

/// Thigh + shank of the person the measured ground reaction belongs to: the trial's own
/// subject where the motion carries one (its measured leg, or its stature and mass through the
/// table); else the person studied (the recording is theirs), or `None` without one.
fn trial_leg_length_m(
    motion: &PreparedMotion,
    person: Option<&Person>,
    flags: &PersonFlags,
) -> Result<Option<f64>, StudyError> {
    if let Some(p) = person.filter(|p| p.source == PersonSource::TrialSubject) {
        return Ok(Some(leg_length_m(&p.leg)));
    }
    let has_subject =
        motion.loaded.subject_leg.is_some() || motion.loaded.subject_stature_m.is_some();
    if !has_subject {
        return Ok(person.map(|p| leg_length_m(&p.leg)));
    }
    let trial = resolve(&PersonSpec::default(), &motion.loaded, flags)?;
    Ok(Some(leg_length_m(&trial.leg)))
}

impl Prepared {
    /// The person's leg with `exo` strapped on.
    pub fn leg_with(&self, exo: Option<&Exoskeleton>) -> Result<SagittalChain, StudyError> {
        let mut chain = self.person.leg.clone();
        if let Some(e) = exo {
            e.apply(&mut chain)?;
        }
        Ok(chain)
    }

    /// Body + worn exoskeleton (kg): what the feet carry.
    pub fn carried_mass_kg(&self, exo: Option<&Exoskeleton>) -> f64 {
        self.person.body_mass_kg + exo.map_or(0.0, Exoskeleton::worn_mass_kg)
    }

    /// The ground scaling with `exo` worn.
    pub fn ground_scaling(
        &self,
        exo: Option<&Exoskeleton>,
        chain: &SagittalChain,
    ) -> GroundScaling {
        self.cycle.ground_scaling(self.carried_mass_kg(exo), chain)
    }

    /// Hip, knee and ankle torques (N·m) at every stride sample with `exo` worn: the one
    /// evaluation every command uses.
    pub fn joint_torques(&self, exo: Option<&Exoskeleton>) -> Result<Vec<[f64; 3]>, StudyError> {
        let chain = self.leg_with(exo)?;
        let mut leg = LegDynamics::new(&chain, gravity())?;
        let mut out = Vec::with_capacity(self.cycle.len());
        self.cycle
            .torques_into(&mut leg, self.ground_scaling(exo, &chain), &mut out);
        let times = self.motion.stride_time_s();
        for (i, t) in out.iter().enumerate() {
            if let Some(k) = t.iter().position(|v| !v.is_finite()) {
                return Err(StudyError::input(format!(
                    "the {} torque at t = {} s is not finite: check the motion's time steps and values",
                    ["hip", "knee", "ankle"][k],
                    times[i]
                )));
            }
        }
        Ok(out)
    }

    /// The stride's joint angles, velocities and accelerations (rad, rad/s, rad/s²), hip/knee/ankle.
    pub fn joint_kinematics(&self) -> [Vec<[f64; 3]>; 3] {
        let s = &self.cycle.states;
        [
            s.iter().map(|x| [x.hip.q, x.knee.q, x.ankle.q]).collect(),
            s.iter()
                .map(|x| [x.hip.qd, x.knee.qd, x.ankle.qd])
                .collect(),
            s.iter()
                .map(|x| [x.hip.qdd, x.knee.qdd, x.ankle.qdd])
                .collect(),
        ]
    }

    /// Each stride sample's fraction of the gait cycle from the stride's start (0–1).
    pub fn cycle_fractions(&self) -> Vec<f64> {
        let stride = &self.motion.stride;
        self.motion
            .stride_time_s()
            .iter()
            .map(|t| (t - stride.start_s) / stride.duration_s)
            .collect()
    }
}
