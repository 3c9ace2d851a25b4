//! The person of a study and the one rule that resolves it.
//!
//! # The rule
//! 1. Nothing given and the motion carries its subject's own leg (Winter's trial: segment lengths
//!    from the markers, 56.7 kg): that subject.
//! 2. Otherwise every field not given is taken from the motion's subject where the source gives
//!    it (the OpenSim running trial: 1.80 m, 70 kg); a field neither given nor carried is an
//!    error naming it. There is no silent default adult: the children's data sets carry no
//!    anthropometry, so they need a sex, stature and mass.
//! 3. Segment parameters from the chosen table (de Leva 1996 by default), measured lengths
//!    replacing the stature rule segment by segment.

use crate::error::StudyError;
use exoforge_core::anthropometry::{
    bundled_table, segment_parameters, BspModel, BspTable, Segment, Sex, SubjectInput,
    SubjectParameters, TrunkSegmentation,
};
use exoforge_core::template::human::leg_chain;
use exoforge_core::template::SagittalChain;
use exoforge_io::motions::LoadedMotion;
use serde::Serialize;
use std::path::PathBuf;

/// Which body-segment table.
#[derive(Clone, Debug, PartialEq)]
pub enum BspChoice {
    /// A bundled table.
    Bundled(BspModel),
    /// A user table (CSV in the layout of `data/bsp/deleva1996_adjusted_zatsiorsky.csv`).
    File(PathBuf),
}

impl Default for BspChoice {
    fn default() -> Self {
        BspChoice::Bundled(BspModel::DeLeva1996)
    }
}

/// What the user said about the person; every field optional (see the module's rule).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PersonSpec {
    /// Sex (it selects the body-segment table); `None`: the male table, said in the notes.
    pub sex: Option<Sex>,
    /// Stature (m); `None`: the trial subject's.
    pub stature_m: Option<f64>,
    /// Body mass (kg); `None`: the trial subject's.
    pub body_mass_kg: Option<f64>,
    /// The body-segment table (default de Leva 1996).
    pub bsp: BspChoice,
    /// Measured segment lengths (m), each replacing the stature rule for its segment.
    pub lengths_m: Vec<(Segment, f64)>,
    /// One trunk segment or de Leva's three.
    pub trunk: TrunkSegmentation,
}

impl PersonSpec {
    /// A person by sex, stature and body mass (de Leva 1996, single trunk).
    pub fn new(sex: Sex, stature_m: f64, body_mass_kg: f64) -> Self {
        PersonSpec {
            sex: Some(sex),
            stature_m: Some(stature_m),
            body_mass_kg: Some(body_mass_kg),
            ..Default::default()
        }
    }

    /// True when the user said nothing about the person.
    pub fn is_unspecified(&self) -> bool {
        self.sex.is_none()
            && self.stature_m.is_none()
            && self.body_mass_kg.is_none()
            && self.lengths_m.is_empty()
            && self.bsp == BspChoice::default()
            && self.trunk == TrunkSegmentation::default()
    }
}

/// Where the resolved person came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PersonSource {
    /// The trial's own subject, with the segment lengths measured in the trial.
    TrialSubject,
    /// Segment parameters from a table for the given (or the trial's) sex, stature and mass.
    Table,
}

/// The person as the study uses them.
#[derive(Clone, Debug)]
pub struct Person {
    /// Which rule resolved the person.
    pub source: PersonSource,
    /// `None` for a trial subject whose sex the source does not give.
    pub sex: Option<Sex>,
    /// Stature (m); `None` for a trial subject whose source does not give it.
    pub stature_m: Option<f64>,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// One leg, the rest of the body as the pelvis's load.
    pub leg: SagittalChain,
    /// The segment parameters (table persons).
    pub parameters: Option<SubjectParameters>,
    /// The table's name ("de Leva 1996 …") or the trial's.
    pub model: String,
    /// The bundled table the segment parameters come from (`None`: a user table or the
    /// trial's own segments).
    pub bundled_table: Option<BspModel>,
    /// How the person was resolved (defaults, table renormalisation), in words.
    pub notes: Vec<String>,
}

impl Person {
    /// A one-line description for outputs.
    pub fn describe(&self) -> String {
        match self.source {
            PersonSource::TrialSubject => format!(
                "the trial's own subject ({} kg, segment lengths from the trial)",
                self.body_mass_kg
            ),
            PersonSource::Table => format!(
                "{}, {} m, {} kg ({})",
                self.sex.map_or("sex not given", Sex::name),
                self.stature_m.unwrap_or(f64::NAN),
                self.body_mass_kg,
                self.model
            ),
        }
    }
}

/// The body-segment table of a choice for `sex`.
pub fn bsp_table(choice: &BspChoice, sex: Sex) -> Result<BspTable, StudyError> {
    match choice {
        BspChoice::Bundled(model) => Ok(bundled_table(*model, sex)),
        BspChoice::File(path) => Ok(exoforge_io::bsp_table::read_bsp_table(path)?),
    }
}

/// Segment parameters of a fully specified person.
pub fn subject_parameters(
    spec: &PersonSpec,
    sex: Sex,
    stature_m: f64,
    body_mass_kg: f64,
) -> Result<(SubjectParameters, Vec<String>), StudyError> {
    let mut input =
        SubjectInput::new(sex, stature_m, body_mass_kg).with_trunk_segmentation(spec.trunk);
    for (segment, metres) in &spec.lengths_m {
        input = input.with_length_m(*segment, *metres);
    }
    let table = bsp_table(&spec.bsp, sex)?;
    let subject = segment_parameters(&table, &input)?;
    let mut notes = Vec::new();
    if (subject.mass_renormalisation_factor - 1.0).abs() > 1e-12 {
        notes.push(format!(
            "segment mass fractions of '{}' sum to {:.4}; masses scaled by {:.6} so that they add up to the body mass",
            subject.model, subject.mass_fraction_sum, subject.mass_renormalisation_factor
        ));
    }
    Ok((subject, notes))
}

/// Resolves the person of a study by the module's rule. `flags` names the inputs in the
/// front end's words (e.g. `["--sex", "--stature-m", "--mass-kg"]` or `[person] sex …`).
pub fn resolve(
    spec: &PersonSpec,
    loaded: &LoadedMotion,
    flags: &PersonFlags,
) -> Result<Person, StudyError> {
    if spec.is_unspecified() {
        if let (Some(leg), Some(mass)) = (&loaded.subject_leg, loaded.subject_mass_kg) {
            return Ok(Person {
                source: PersonSource::TrialSubject,
                sex: None,
                stature_m: loaded.subject_stature_m,
                body_mass_kg: mass,
                leg: leg.clone(),
                parameters: None,
                model: "the trial's marker-based segments".into(),
                bundled_table: None,
                notes: vec![format!(
                    "person: the trial's own subject ({mass} kg, segment lengths from the trial); give {} for another",
                    flags.all()
                )],
            });
        }
    }
    let has_trial = loaded.subject_mass_kg.is_some();
    let stature = spec.stature_m.or(loaded.subject_stature_m);
    let mass = spec.body_mass_kg.or(loaded.subject_mass_kg);
    let missing: Vec<&str> = [
        (spec.sex.is_none() && !has_trial, flags.sex),
        (stature.is_none(), flags.stature),
        (mass.is_none(), flags.mass),
    ]
    .iter()
    .filter(|(m, _)| *m)
    .map(|(_, f)| *f)
    .collect();
    let (Some(stature_m), Some(body_mass_kg), true) = (stature, mass, missing.is_empty()) else {
        return Err(StudyError::input(format!(
            "motion '{}' carries no subject to study: give {} (missing: {})",
            loaded.motion.name,
            flags.all(),
            missing.join(", ")
        )));
    };
    let mut notes = Vec::new();
    let sex = match spec.sex {
        Some(s) => s,
        None => {
            notes.push(format!(
                "sex not given and not in the trial's source: the male table is used (give {})",
                flags.sex
            ));
            Sex::Male
        }
    };
    if spec.stature_m.is_none() || spec.body_mass_kg.is_none() {
        notes.push(format!(
            "stature and mass not given are the trial subject's ({stature_m} m, {body_mass_kg} kg)"
        ));
    }
    let (parameters, mut table_notes) = subject_parameters(spec, sex, stature_m, body_mass_kg)?;
    notes.append(&mut table_notes);
    let leg = leg_chain(&parameters, None)?;
    let model = parameters.model.clone();
    notes.insert(
        0,
        format!("person: {sex}, {stature_m} m, {body_mass_kg} kg ({model})"),
    );
    Ok(Person {
        source: PersonSource::Table,
        sex: Some(sex),
        stature_m: Some(stature_m),
        body_mass_kg,
        leg,
        parameters: Some(parameters),
        model,
        bundled_table: match spec.bsp {
            BspChoice::Bundled(table) => Some(table),
            BspChoice::File(_) => None,
        },
        notes,
    })
}

/// How a front end names the person's inputs in its messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PersonFlags {
    /// The name of the sex input (`--sex`, `[person] sex`).
    pub sex: &'static str,
    /// The name of the stature input.
    pub stature: &'static str,
    /// The name of the body-mass input.
    pub mass: &'static str,
}

impl PersonFlags {
    /// The command line's flags.
    pub const CLI: PersonFlags = PersonFlags {
        sex: "--sex",
        stature: "--stature-m",
        mass: "--mass-kg",
    };
    /// A design file's `[person]` keys.
    pub const CONFIG: PersonFlags = PersonFlags {
        sex: "[person] sex",
        stature: "[person] stature_m",
        mass: "[person] mass_kg",
    };

    fn all(&self) -> String {
        format!("{}, {} and {}", self.sex, self.stature, self.mass)
    }
}
