//! `exoforge.control.simulate(…)`: the scenario's cycloid experiments through the study's one
//! control pipeline (`exoforge_study::control::simulate`, as `exoforge control simulate`),
//! with the CLI's notes and metadata (`exoforge_present::tables::control`: experiments,
//! gravity check, weight support, integration) plus each experiment's full time series.

use crate::{detached, to_json};
use exoforge_present::tables::control::{channel_columns, simulate_metadata, simulate_notes};
use exoforge_study::core::control::config::ExperimentRun;
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// Every recorded sample of a run, one array per column (`time_s`, `<joint>_<channel>`,
/// the command's unit in its name), as the CLI's `--series` columns.
fn series(run: &ExperimentRun) -> Map<String, Value> {
    let log = &run.log;
    let mut m = Map::new();
    m.insert("time_s".into(), json!(log.time_s));
    let values = log.data.iter().flat_map(|channels| channels.iter());
    for (name, values) in channel_columns(log).into_iter().zip(values) {
        m.insert(name, json!(values));
    }
    m
}

/// Runs the scenario's experiments (or one): name, notes, `experiments` (name, outcome,
/// metrics, moves, RMS joint torque, time series), `metadata` (the CLI's), as JSON.
#[pyfunction]
#[pyo3(signature = (config=None, *, experiment=None, force=false))]
pub fn control_simulate(
    py: Python<'_>,
    config: Option<PathBuf>,
    experiment: Option<String>,
    force: bool,
) -> PyResult<String> {
    let run = detached(py, || {
        exoforge_study::control::simulate(config.as_deref(), experiment.as_deref(), force)
    })?;
    let sim = &run.scenario.simulator;
    let experiments: Vec<Value> = run
        .runs
        .iter()
        .zip(&run.rms_joint_torque_nm)
        .map(|(r, rms)| {
            json!({
                "name": r.name,
                "outcome": r.outcome,
                "metrics": r.metrics,
                "moves": r.moves,
                "rms_joint_torque_Nm": rms,
                "series": series(r),
            })
        })
        .collect();
    to_json(&json!({
        "name": run.scenario.name,
        "joints": sim.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "control_rate_Hz": sim.control_rate_hz(),
        "notes": simulate_notes(&run),
        "experiments": experiments,
        "metadata": simulate_metadata(&run),
    }))
}
