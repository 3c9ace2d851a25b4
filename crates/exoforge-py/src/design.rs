//! `exoforge.design(…)`: the study's `design_from_file`, the call `exoforge design` makes,
//! presented in the CLI's JSON layout (`rows` as its table; `metadata` from the study's one
//! design JSON, `exoforge_study::design::json`, as the CLI's) so that the two compare
//! structurally.

use crate::{detached, input_err, to_json};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::core::sizing::{Evaluation, RankBy};
use exoforge_study::design::{design_from_file, DesignRun};
use exoforge_study::io::design_toml::DesignFile;
use exoforge_study::StudyError;
use pyo3::prelude::*;
use serde_json::{json, Value};
use std::path::PathBuf;

/// One row per design joint, the CLI's table columns.
fn rows(d: &DesignRun, finals: &[Option<Evaluation>]) -> Vec<Value> {
    let out = &d.outcome;
    d.model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let req = &d.requirements[k].with_design;
            let sel = &out.iterations[out.verified_in].selections[k];
            let c = out.design[k];
            let e = finals[k].as_ref();
            let (motor, gearbox) = match c {
                Some(c) => (
                    json!(d.parts.motor_specs[c.motor].key),
                    json!(c
                        .gearbox
                        .map_or("(integrated)".to_string(), |g| d.parts.gearbox_specs[g]
                            .key
                            .clone())),
                ),
                None => (json!("NONE PASSES"), Value::Null),
            };
            json!({
                "joint": j.name,
                "assistance_fraction": j.assistance_fraction,
                "safety_factor": j.safety_factor,
                "peak_torque_Nm": req.peak_torque_nm,
                "rms_torque_Nm": req.rms_torque_nm,
                "cube_mean_torque_Nm": req.cube_mean_torque_nm,
                "peak_speed_radps": req.peak_speed_radps,
                "mean_speed_radps": req.mean_speed_radps,
                "peak_power_W": req.peak_power_w,
                "positive_work_J": req.positive_work_j,
                "negative_work_J": req.negative_work_j,
                "hold_torque_Nm": req.hold_torque_nm,
                "motor": motor,
                "gearbox": gearbox,
                "ratio": c.map(|c| c.ratio),
                "mass_kg": c.and_then(|c| c.mass_kg),
                "price": c.and_then(|c| c.price),
                "min_margin": e.map(|e| e.min_margin()).filter(|m| m.is_finite()),
                "limiting_check": e.and_then(|e| e.limiting().map(|l| l.name)),
                "candidates": sel.candidates.len(),
                "passed": sel.passed(),
            })
        })
        .collect()
}

/// A drivetrain design (`exoforge design`): title, notes, `rows` (one per joint, the CLI's
/// columns) and `metadata` (the CLI's), as JSON.
#[pyfunction]
#[pyo3(signature = (*, config=None, catalog=None, bundled=false, strict_data=false,
    allow_uncertain_identity=false, rank_by=None, top_k=None))]
#[allow(clippy::too_many_arguments)]
pub fn design(
    py: Python<'_>,
    config: Option<PathBuf>,
    catalog: Option<PathBuf>,
    bundled: bool,
    strict_data: bool,
    allow_uncertain_identity: bool,
    rank_by: Option<&str>,
    top_k: Option<usize>,
) -> PyResult<String> {
    let rank_by = match rank_by {
        None => None,
        Some("mass") => Some(RankBy::Mass),
        Some("price") => Some(RankBy::Price),
        Some("margin") => Some(RankBy::Margin),
        Some(other) => {
            return Err(input_err(format!(
                "rank_by '{other}'; allowed: mass, price, margin"
            )))
        }
    };
    let policy = DataPolicy {
        use_derived: !strict_data,
        allow_identity_uncertain: allow_uncertain_identity,
    };
    let d = detached(py, || {
        let cfg = match &config {
            Some(p) => DesignFile::read(p).map_err(|e| StudyError::input(e.0))?,
            None => DesignFile::default(),
        };
        design_from_file(
            &cfg,
            config.as_deref(),
            CatalogChoice::from_args(catalog.clone(), bundled)?,
            policy,
            rank_by,
            top_k,
            &|_, _, _| {},
        )
    })?;
    let finals = d.final_evaluations();
    to_json(&json!({
        "title": format!(
            "Drivetrain design: {} on {} ({})",
            d.model.exo.name,
            d.model.prepared.motion.motion().name,
            d.model.exo_name
        ),
        "notes": d.model.notes,
        "rows": rows(&d, &finals),
        "metadata": exoforge_study::design::json::metadata(&d),
    }))
}
