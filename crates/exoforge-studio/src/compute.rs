//! The studio's questions, each one library call: torques (`Prepared::torques`, with and
//! without the exoskeleton) and the drivetrain design (`design::design_from_file`, the same
//! call as `exoforge design`).

use crate::form::{field_of_message, FieldError, StudyForm};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::design::{design_from_file, study_from_file, DesignRun};
use exoforge_study::torques::TorqueResult;
use exoforge_study::ExoSpec;
use std::path::Path;
use std::time::Instant;

/// One evaluated study: the inputs and everything the panels show.
pub struct Evaluated {
    /// The inputs as typed.
    pub form: StudyForm,
    /// The drivetrain design (`design::design_from_file`, as `exoforge design`).
    pub design: DesignRun,
    /// Torques with the exoskeleton (its actuators as in the exoskeleton file).
    pub torques: TorqueResult,
    /// The person alone, without the exoskeleton.
    pub torques_bare: TorqueResult,
    /// Wall time of the whole recompute on the server (ms).
    pub recompute_ms: f64,
}

fn study_error(e: impl std::fmt::Display) -> FieldError {
    let message = e.to_string();
    FieldError {
        field: field_of_message(&message).unwrap_or("study"),
        message,
    }
}

/// Evaluates `form` against `catalog`; uploads are kept in `dir`.
pub fn evaluate(
    form: &StudyForm,
    catalog: &CatalogChoice,
    dir: &Path,
) -> Result<Evaluated, FieldError> {
    let start = Instant::now();
    let cfg = form.design_file(dir)?;
    let study = study_from_file(&cfg, None).map_err(study_error)?;
    let torques = study
        .prepare()
        .map_err(study_error)?
        .torques()
        .map_err(study_error)?;
    let bare_study = exoforge_study::Study {
        exoskeleton: ExoSpec::None,
        ..study
    };
    let torques_bare = bare_study
        .prepare()
        .map_err(study_error)?
        .torques()
        .map_err(study_error)?;
    let design = design_from_file(
        &cfg,
        None,
        catalog.clone(),
        DataPolicy::DEFAULT,
        None,
        None,
        &|_, _, _| {},
    )
    .map_err(study_error)?;
    let mut form = form.clone();
    if form.person == "trial" && form.mass_kg.trim().is_empty() {
        // Shown in the field as the starting point of an edit (ignored for the trial subject).
        form.mass_kg = torques.masses.body_kg.to_string();
    }
    Ok(Evaluated {
        form,
        design,
        torques,
        torques_bare,
        recompute_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}
