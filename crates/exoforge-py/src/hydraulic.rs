//! `exoforge.hydraulic(…)`: `Prepared::hydraulic`, the call `exoforge hydraulic` makes, and
//! the CLI's tables (`exoforge_present::tables::hydraulic`): `rows` (the per-joint summary),
//! `series` (the `--series` rows) and `metadata`.

use crate::study_args::StudyArgs;
use crate::{detached, input_err, to_json};
use exoforge_present::tables::hydraulic::{series, summary};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::hydraulic::LegInputs;
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;

/// Hydraulic actuators on hip, knee and ankle (`exoforge hydraulic`): title, notes, `rows`,
/// `series` and `metadata`, as JSON.
#[pyfunction]
#[pyo3(signature = (study, *, geometry=None, pressure_mpa=None, catalog=None, bundled=false))]
pub fn hydraulic(
    py: Python<'_>,
    study: &StudyArgs,
    geometry: Option<PathBuf>,
    pressure_mpa: Option<f64>,
    catalog: Option<PathBuf>,
    bundled: bool,
) -> PyResult<String> {
    if study.study.motion.time_scaling.is_some() {
        return Err(input_err(
            "hydraulic: time_scale / walking_speed_mps are not supported (give a motion at the wanted speed)",
        ));
    }
    let (prepared, leg) = detached(py, || {
        let prepared = study.study.prepare()?;
        let catalog = CatalogChoice::from_args(catalog.clone(), bundled)?.open()?;
        let inputs = LegInputs {
            geometry: geometry.as_ref(),
            pressure_mpa,
            rotary_at_every_joint: false,
        };
        let (leg, _) = prepared.hydraulic(&inputs, &catalog)?;
        Ok((prepared, leg))
    })?;
    let mut notes = prepared.notes.clone();
    notes.extend(leg.notes.iter().cloned());
    let title = format!("Hydraulic actuation: {}", study.study.motion.name_or_path);
    let rows = summary(&title, &leg);
    to_json(&json!({
        "title": rows.title,
        "supply_MPa": leg.supply_pa / 1e6,
        "notes": notes,
        "rows": rows.json_rows(),
        "series": series(&title, prepared.motion.stride_time_s(), &leg).json_rows(),
        "metadata": rows.metadata,
    }))
}
