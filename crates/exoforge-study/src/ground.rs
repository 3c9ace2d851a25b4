//! The ground reaction of a stride recorded without a force plate (IMU files, joint-angle CSVs,
//! normative cycles): estimated from the motion's kinematics for the person performing it
//! ([`exoforge_core::gait::ground_estimate`], docs/ground_estimate.md), then carried over to
//! anyone by the same rule as a measured reaction ([`exoforge_core::gait::cycle`]).

use crate::error::StudyError;
use crate::person::{subject_parameters, Person, PersonSpec};
use exoforge_core::anthropometry::{Segment, Sex};
use exoforge_core::gait::cycle::leg_length_m;
use exoforge_core::gait::ground_estimate::{
    estimate_ground_reactions, EstimateOptions, GroundEstimate, HipSource, Sole, WholeBody,
};
use exoforge_core::model::STANDARD_GRAVITY_MPS2;
use exoforge_core::motion::Motion;
use exoforge_core::template::human::{upper_body_parts, FootGeometry};

/// What the estimate was measured to reach against force plates (docs/ground_estimate.md,
/// tests in `crates/exoforge-io/tests/ground_estimate.rs`): said in every result built on it.
pub const ESTIMATE_ACCURACY: &str = "estimated ground reaction, measured against force plates (docs/ground_estimate.md): Winter's walking from its angles and hip path — vertical force RMS error 25.9 % of body weight, horizontal 8.0 %, joint moments RMS error 30 / 33 / 14 % of peak (hip / knee / ankle) against Winter's Table A.5; peak moments against the same trials' measured ground reaction: running +22 / +95 / +21 %, OpenSim walking −34 / +97 / +27 % (the knee is over-estimated: read knee requirements from an estimate as an upper bound)";

/// Thigh + shank length as a fraction of stature, 0.245 + 0.246 (Drillis & Contini 1966, via
/// Winter 2009 Fig. 4.1): the stature of a trial subject whose source gives only segment lengths.
pub const LEG_LENGTH_FRACTION_OF_STATURE: f64 = 0.245 + 0.246;

/// The reaction estimated for one body over the whole motion.
#[derive(Clone, Debug)]
pub struct EstimatedGround {
    /// The estimate: the motion as analysed, each foot's reaction per sample, the gait events.
    pub estimate: GroundEstimate,
    /// Mass of the body the estimate carries (kg): the reaction's supported mass.
    pub body_mass_kg: f64,
    /// Thigh + shank of that body (m): the reaction's length scale.
    pub leg_length_m: f64,
}

impl EstimatedGround {
    /// Whether the hip trajectory was reconstructed from the feet (the motion had none).
    pub fn hip_reconstructed(&self) -> bool {
        self.estimate.hip_source == HipSource::FloorContact
    }
}

/// The whole body of `person` for the estimate: their leg (both sides alike) and the upper body
/// (trunk, head, arms) of their segment table — for a trial subject with marker-based legs, the
/// male table at the trial's stature and mass (a stature not given follows from the leg,
/// [`LEG_LENGTH_FRACTION_OF_STATURE`]) with its masses scaled to the body mass the legs leave,
/// the sole from the table's foot.
pub fn whole_body(person: &Person) -> Result<WholeBody, StudyError> {
    let table_person;
    let parameters = match &person.parameters {
        Some(p) => p,
        None => {
            let stature_m = person
                .stature_m
                .unwrap_or_else(|| leg_length_m(&person.leg) / LEG_LENGTH_FRACTION_OF_STATURE);
            table_person = subject_parameters(
                &PersonSpec::default(),
                person.sex.unwrap_or(Sex::Male),
                stature_m,
                person.body_mass_kg,
            )?
            .0;
            &table_person
        }
    };
    let foot_length_m = parameters
        .segment(Segment::Foot)
        .map(|f| f.length_m)
        .ok_or_else(|| StudyError::input(format!("table '{}' has no foot", parameters.model)))?;
    let mut upper = upper_body_parts(parameters, "leg")?;
    if person.parameters.is_none() {
        // The trial's legs are its own: the table's upper body takes the rest of the body mass
        // (masses and inertias × one factor, positions kept).
        let legs_kg: f64 = 2.0
            * person.leg.segments[1..]
                .iter()
                .map(|s| s.mass_kg())
                .sum::<f64>();
        let upper_kg: f64 = upper.iter().map(|p| p.mass_kg).sum();
        let factor = (person.body_mass_kg - legs_kg) / upper_kg;
        if !(factor.is_finite() && factor > 0.0) {
            return Err(StudyError::input(format!(
                "the trial subject's legs ({legs_kg:.2} kg) weigh more than its body ({} kg)",
                person.body_mass_kg
            )));
        }
        for p in &mut upper {
            p.mass_kg *= factor;
            p.inertia_com_kgm2 = p.inertia_com_kgm2.map(|i| i * factor);
        }
    }
    let sole = Sole::from_foot(
        FootGeometry::from_stature(parameters.stature_m, foot_length_m),
        foot_length_m,
    );
    Ok(WholeBody::new(&upper, &person.leg, sole)?)
}

/// The ground reactions of `motion` (differentiated, every sample) estimated for `person`.
pub fn estimate(motion: &Motion, person: &Person) -> Result<EstimatedGround, StudyError> {
    let body = whole_body(person)?;
    let options = EstimateOptions {
        gravity_mps2: STANDARD_GRAVITY_MPS2,
        ..Default::default()
    };
    let estimate = estimate_ground_reactions(&body, motion, &options)?;
    Ok(EstimatedGround {
        estimate,
        body_mass_kg: body.mass_kg(),
        leg_length_m: leg_length_m(&person.leg),
    })
}
