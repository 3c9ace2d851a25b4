//! `exoforge.control.simulate(…)`: the scenario's cycloid experiments through the study's one
//! control pipeline (`exoforge_study::control::simulate`, as `exoforge control simulate`), in
//! the CLI's JSON layout (`metadata`: experiments,
//! gravity check, weight support, integration) plus each experiment's full time series.

use crate::{detached, to_json};
use exoforge_study::core::control::config::ExperimentRun;
use exoforge_study::core::control::sim::CHANNELS;
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

/// Every recorded sample of a run, one array per column (`time_s`, `<joint>_<channel>`,
/// the command's unit in its name), as the CLI's `--series` columns.
fn series(run: &ExperimentRun) -> Map<String, Value> {
    let log = &run.log;
    let mut m = Map::new();
    m.insert("time_s".into(), json!(log.time_s));
    for (j, d) in log.data.iter().enumerate() {
        for (ch, values) in CHANNELS.iter().zip(d) {
            let ch = if *ch == "command" {
                format!("command_{}", log.command_units[j])
            } else {
                ch.to_string()
            };
            m.insert(format!("{}_{ch}", log.joint_names[j]), json!(values));
        }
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
    let exoforge_study::control::ControlRun {
        scenario,
        runs,
        rms_joint_torque_nm: rms,
        rms_joint_torque_without_support_nm: rms_unsupported,
        gravity,
    } = detached(py, || {
        exoforge_study::control::simulate(config.as_deref(), experiment.as_deref(), force)
    })?;
    let sim = &scenario.simulator;
    let mut metadata = Map::new();
    metadata.insert(
        "experiments".into(),
        Value::Array(
            runs.iter()
                .map(|r| {
                    json!({
                        "name": r.name,
                        "outcome": r.outcome,
                        "metrics": r.metrics,
                        "moves": r.moves,
                    })
                })
                .collect(),
        ),
    );
    if let Some(g) = &gravity {
        metadata.insert("gravity_check".into(), json!(g));
    }
    if let Some(w) = &scenario.weight_support {
        metadata.insert(
            "weight_support".into(),
            json!({"linkage": w, "rms_joint_torque_without_support_Nm": rms_unsupported,
                   "rms_joint_torque_Nm": rms}),
        );
    }
    let (n_mb, span, n_sub) = sim.integration_steps();
    metadata.insert(
        "integration".into(),
        json!({"multibody_steps_per_sample": n_mb, "samples_per_multibody_step": span,
               "actuator_substeps_per_multibody_step": n_sub, "multibody_step_s": sim.multibody_step_s()}),
    );
    let experiments: Vec<Value> = runs
        .iter()
        .zip(&rms)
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
        "name": scenario.name,
        "joints": sim.joints().iter().map(|j| j.name.clone()).collect::<Vec<_>>(),
        "control_rate_Hz": sim.control_rate_hz(),
        "notes": scenario.notes,
        "experiments": experiments,
        "metadata": metadata,
    }))
}
