//! `exoforge.design(…)`: the study's `design_from_file`, the call `exoforge design` makes,
//! presented by the CLI's table (`exoforge_present::tables::design::summary`: its rows, notes
//! and metadata).

use crate::{detached, input_err, to_json};
use exoforge_present::tables::design::summary;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::core::sizing::RankBy;
use exoforge_study::design::design_from_file;
use exoforge_study::io::design_toml::DesignFile;
use exoforge_study::StudyError;
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;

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
    let table = summary(&d);
    to_json(&json!({
        "title": table.title,
        "notes": table.notes,
        "rows": table.json_rows(),
        "metadata": table.metadata,
    }))
}
