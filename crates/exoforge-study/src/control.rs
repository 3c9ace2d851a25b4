//! The control simulation of a scenario file (`control simulate`, the web page, Python): the
//! file read and built once ([`exoforge_core::control::config`]), its cycloid experiments run,
//! the RMS torque on each joint, the same runs without the weight support where the scenario
//! has one (the support's relief), and the gravity-compensation residual. docs/control.md.

use crate::error::StudyError;
use exoforge_core::control::config::{BandwidthPlan, ControlConfig, ExperimentRun, Scenario};
use exoforge_core::control::ident::{prbs_experiment, BandwidthResult};
use exoforge_core::control::metrics::{gravity_residual, GravityResidual};
use exoforge_core::control::ControlError;
use std::path::Path;

fn input(e: ControlError) -> StudyError {
    StudyError::input(e.to_string())
}

/// A scenario file parsed (bounded read, [`exoforge_io::input::read_text`]).
pub fn read_config(path: &Path) -> Result<ControlConfig, StudyError> {
    let text = exoforge_io::input::read_text(path)
        .map_err(|e| StudyError::input(format!("--config {e}")))?;
    toml::from_str(&text).map_err(|e| StudyError::input(format!("{}: {e}", path.display())))
}

/// A scenario file parsed and built (`force`: accept a configuration the stiffness check
/// refuses).
pub fn load_scenario(path: &Path, force: bool) -> Result<Scenario, StudyError> {
    read_config(path)?
        .build(force)
        .map_err(|e| StudyError::input(format!("{}: {e}", path.display())))
}

/// The bundled LIMPACT upper-limb scenario (`data/examples/control_limpact_upper_limb.toml`).
pub const LIMPACT_EXAMPLE: (&str, &str) = (
    "data/examples/control_limpact_upper_limb.toml",
    include_str!("../../../data/examples/control_limpact_upper_limb.toml"),
);

/// A scenario from its text; `source` names it in messages.
pub fn scenario_from_text(source: &str, text: &str, force: bool) -> Result<Scenario, StudyError> {
    let config: ControlConfig =
        toml::from_str(text).map_err(|e| StudyError::input(format!("{source}: {e}")))?;
    config
        .build(force)
        .map_err(|e| StudyError::input(format!("{source}: {e}")))
}

/// RMS of the torque on each actuated joint (N·m) over a run.
pub fn rms_joint_torque(run: &ExperimentRun) -> Vec<f64> {
    (0..run.log.data.len())
        .map(|j| {
            let v = run.log.channel(j, 5);
            (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
        })
        .collect()
}

/// A scenario's experiments, run.
#[derive(Clone, Debug)]
pub struct ControlRun {
    pub scenario: Scenario,
    /// The experiments run, every sample recorded (the metrics need them).
    pub runs: Vec<ExperimentRun>,
    /// Per run, per joint (N·m).
    pub rms_joint_torque_nm: Vec<Vec<f64>>,
    /// The same runs without the weight support, where the scenario has one on a moving body.
    pub rms_joint_torque_without_support_nm: Option<Vec<Vec<f64>>>,
    /// Per pose of the scenario's gravity check.
    pub gravity: Option<Vec<GravityResidual>>,
}

/// Runs the experiment named `experiment` of the scenario file at `path`, or all of them.
pub fn simulate(
    path: &Path,
    experiment: Option<&str>,
    force: bool,
) -> Result<ControlRun, StudyError> {
    let scenario = load_scenario(path, force)?;
    simulate_scenario(scenario, &path.display().to_string(), experiment)
}

/// Runs the experiment named `experiment` of `scenario` (from `source`), or all of them.
pub fn simulate_scenario(
    scenario: Scenario,
    source: &str,
    experiment: Option<&str>,
) -> Result<ControlRun, StudyError> {
    let indices: Vec<usize> = match experiment {
        Some(name) => vec![scenario
            .experiments
            .iter()
            .position(|e| e.name == name)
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
            "{source}: no [[experiment]] to simulate"
        )));
    }
    let runs: Vec<ExperimentRun> = indices
        .iter()
        .map(|&i| scenario.run_experiment(i, 1))
        .collect::<Result<_, _>>()
        .map_err(input)?;
    let rms_joint_torque_nm = runs.iter().map(rms_joint_torque).collect();
    let sim = &scenario.simulator;
    let rms_joint_torque_without_support_nm = if sim.has_support() {
        let mut bare = scenario.clone();
        bare.simulator = sim.without_support();
        Some(
            indices
                .iter()
                .map(|&i| bare.run_experiment(i, 1).map(|r| rms_joint_torque(&r)))
                .collect::<Result<_, _>>()
                .map_err(input)?,
        )
    } else {
        None
    };
    let gravity = match &scenario.gravity_check {
        Some((poses, hold)) => Some(gravity_residual(sim, poses, *hold).map_err(input)?),
        None => None,
    };
    Ok(ControlRun {
        scenario,
        runs,
        rms_joint_torque_nm,
        rms_joint_torque_without_support_nm,
        gravity,
    })
}

/// A scenario's torque-loop bandwidth identification (`control bandwidth`).
#[derive(Clone, Debug)]
pub struct BandwidthRun {
    pub scenario: Scenario,
    /// The actuated joint identified (index into the simulator's joints).
    pub joint: usize,
    /// The scenario's `[bandwidth]` plan (PRBS settings, noise).
    pub plan: BandwidthPlan,
    /// One PRBS experiment per amplitude, the output fixed.
    pub results: Vec<BandwidthResult>,
}

/// Identifies the torque loop of `joint` (default: the scenario's `[bandwidth]` joint) of
/// `scenario` (from `source`) at `amplitudes_nm` (default: the table's), one PRBS experiment
/// each (`core::control::ident`).
pub fn bandwidth(
    scenario: Scenario,
    source: &str,
    joint: Option<&str>,
    amplitudes_nm: Option<Vec<f64>>,
) -> Result<BandwidthRun, StudyError> {
    let sim = &scenario.simulator;
    let plan = scenario.bandwidth.clone();
    let joint = match (joint, &plan) {
        (Some(name), _) => sim.joint_index(name).ok_or_else(|| {
            StudyError::input(format!(
                "--joint {name}: unknown actuated joint; the file has: {}",
                sim.joints()
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?,
        (None, Some(p)) => p.joint,
        (None, None) => {
            return Err(StudyError::input(format!(
                "{source}: no [bandwidth] table; give --joint"
            )))
        }
    };
    let Some(plan) = plan else {
        return Err(StudyError::input(format!(
            "{source}: no [bandwidth] table (PRBS order, periods, amplitudes)"
        )));
    };
    let amplitudes = amplitudes_nm.unwrap_or_else(|| plan.amplitudes_nm.clone());
    if amplitudes.is_empty() {
        return Err(StudyError::input(
            "--amplitudes-Nm: give at least one amplitude (N·m)",
        ));
    }
    for a in &amplitudes {
        if !(a.is_finite() && *a > 0.0) {
            return Err(StudyError::input(format!(
                "--amplitudes-Nm {a}; allowed: positive amplitudes (N·m)"
            )));
        }
    }
    let mut results = Vec::new();
    for &a in &amplitudes {
        let mut bench = scenario.torque_bench(joint, plan.noise_nm).map_err(input)?;
        let response = prbs_experiment(&mut bench, a, &plan.settings)
            .map_err(|e| StudyError::input(e.to_string()))?;
        results.push(BandwidthResult::from_response(a, response));
    }
    Ok(BandwidthRun {
        scenario,
        joint,
        plan,
        results,
    })
}
