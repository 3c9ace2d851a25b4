//! `exoforge.control.simulate(…)`: the scenario's cycloid experiments, the calls `exoforge
//! control simulate` makes (`Scenario::run_experiment`, `gravity_residual` of
//! `exoforge_study::core::control`), in the CLI's JSON layout (`metadata`: experiments,
//! gravity check, weight support, integration) plus each experiment's full time series.

use crate::{detached, to_json};
use exoforge_study::core::control::config::{ControlConfig, ExperimentRun, Scenario};
use exoforge_study::core::control::metrics::gravity_residual;
use exoforge_study::core::control::sim::CHANNELS;
use exoforge_study::StudyError;
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

fn load(path: &Path, force: bool) -> Result<Scenario, StudyError> {
    let text = exoforge_study::io::input::read_text(path)
        .map_err(|e| StudyError::input(format!("--config {e}")))?;
    let config: ControlConfig =
        toml::from_str(&text).map_err(|e| StudyError::input(format!("{}: {e}", path.display())))?;
    config
        .build(force)
        .map_err(|e| StudyError::input(format!("{}: {e}", path.display())))
}

/// RMS of the torque on the joint (N·m) over a run, per actuated joint (as the CLI).
fn rms_joint_torque(run: &ExperimentRun) -> Vec<f64> {
    (0..run.log.data.len())
        .map(|j| {
            let v = run.log.channel(j, 5);
            (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
        })
        .collect()
}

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
#[pyo3(signature = (config, *, experiment=None, force=false))]
pub fn control_simulate(
    py: Python<'_>,
    config: PathBuf,
    experiment: Option<String>,
    force: bool,
) -> PyResult<String> {
    let (scenario, runs, rms, rms_unsupported, gravity) = detached(py, || {
        let scenario = load(&config, force)?;
        let indices: Vec<usize> = match &experiment {
            Some(name) => vec![scenario
                .experiments
                .iter()
                .position(|e| &e.name == name)
                .ok_or_else(|| {
                    StudyError::input(format!(
                        "--experiment {name}: unknown; the file has: {}",
                        scenario
                            .experiments
                            .iter()
                            .map(|e| e.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                })?],
            None => (0..scenario.experiments.len()).collect(),
        };
        if indices.is_empty() {
            return Err(StudyError::input(format!(
                "{}: no [[experiment]] to simulate",
                config.display()
            )));
        }
        let input =
            |e: exoforge_study::core::control::ControlError| StudyError::input(e.to_string());
        let runs: Vec<ExperimentRun> = indices
            .iter()
            .map(|&i| scenario.run_experiment(i, 1))
            .collect::<Result<_, _>>()
            .map_err(input)?;
        let rms: Vec<Vec<f64>> = runs.iter().map(rms_joint_torque).collect();
        let sim = &scenario.simulator;
        let rms_unsupported = if sim.has_support() {
            let mut bare = scenario.clone();
            bare.simulator = sim.without_support();
            Some(
                indices
                    .iter()
                    .map(|&i| bare.run_experiment(i, 1).map(|r| rms_joint_torque(&r)))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(input)?,
            )
        } else {
            None
        };
        let gravity = match &scenario.gravity_check {
            Some((poses, hold)) => Some(gravity_residual(sim, poses, *hold).map_err(input)?),
            None => None,
        };
        Ok((scenario, runs, rms, rms_unsupported, gravity))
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
