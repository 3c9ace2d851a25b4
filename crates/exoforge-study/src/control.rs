//! The control simulation of a scenario file (`control simulate`, the web page, Python): the
//! file read and built once ([`exoforge_core::control::config`]), its cycloid experiments run,
//! the RMS torque on each joint, the same runs without the weight support where the scenario
//! has one (the support's relief), and the gravity-compensation residual; the torque-loop
//! bandwidth (`control bandwidth`) and the plant's identification against target bandwidths
//! (`control fit`). docs/control.md.

use crate::error::StudyError;
use exoforge_core::control::config::{
    check_bench_work, ActuatorKind, BandwidthPlan, ControlConfig, ExperimentRun, Scenario,
    MAX_BENCH_AMPLITUDE_NM,
};
use exoforge_core::control::fit::{bandwidths, fit, BandwidthTarget, FitResult, PlantParameters};
use exoforge_core::control::ident::{prbs_experiment, BandwidthResult, PrbsSettings};
use exoforge_core::control::metrics::{gravity_residual, GravityResidual};
use exoforge_core::control::sim::MAX_FIT_WORK;
use exoforge_core::control::ControlError;
use std::path::Path;

fn input(e: ControlError) -> StudyError {
    StudyError::input(e.to_string())
}

/// The bundled LIMPACT upper-limb scenario (`data/examples/control_limpact_upper_limb.toml`).
pub const LIMPACT_EXAMPLE: (&str, &str) = (
    "data/examples/control_limpact_upper_limb.toml",
    include_str!("../../../data/examples/control_limpact_upper_limb.toml"),
);

/// A scenario's text and the name its messages give it: the file at `path` (bounded read,
/// [`exoforge_io::input::read_text`]), or without a path the bundled LIMPACT example
/// ([`LIMPACT_EXAMPLE`], named "bundled data/examples/…").
pub fn scenario_text(path: Option<&Path>) -> Result<(String, String), StudyError> {
    match path {
        Some(path) => {
            let text = exoforge_io::input::read_text(path)
                .map_err(|e| StudyError::input(format!("--config {e}")))?;
            Ok((path.display().to_string(), text))
        }
        None => {
            let (name, text) = LIMPACT_EXAMPLE;
            Ok((format!("bundled {name}"), text.to_string()))
        }
    }
}

/// A scenario's text parsed; `source` names it in messages.
fn parse_config(source: &str, text: &str) -> Result<ControlConfig, StudyError> {
    toml::from_str(text).map_err(|e| StudyError::input(format!("{source}: {e}")))
}

/// A scenario parsed: `(source, config)` ([`scenario_text`]).
pub fn read_config(path: Option<&Path>) -> Result<(String, ControlConfig), StudyError> {
    let (source, text) = scenario_text(path)?;
    let config = parse_config(&source, &text)?;
    Ok((source, config))
}

/// A scenario parsed and built: `(source, scenario)` ([`scenario_text`]; `force`: accept a
/// configuration the stiffness check refuses).
pub fn load_scenario(path: Option<&Path>, force: bool) -> Result<(String, Scenario), StudyError> {
    let (source, text) = scenario_text(path)?;
    let scenario = scenario_from_text(&source, &text, force)?;
    Ok((source, scenario))
}

/// A scenario from its text; `source` names it in messages.
pub fn scenario_from_text(source: &str, text: &str, force: bool) -> Result<Scenario, StudyError> {
    parse_config(source, text)?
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
    /// The scenario the runs come from (simulator, experiments, checks).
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

/// Runs the experiment named `experiment` of the scenario file at `path` (without a path, the
/// bundled LIMPACT example), or all of them.
pub fn simulate(
    path: Option<&Path>,
    experiment: Option<&str>,
    force: bool,
) -> Result<ControlRun, StudyError> {
    let (source, scenario) = load_scenario(path, force)?;
    simulate_scenario(scenario, &source, experiment)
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
                    "--experiment {name}: unknown in {source}; it has: {}",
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
    /// The scenario the experiment comes from.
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
                "--joint {name}: unknown actuated joint in {source}; it has: {}",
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
    let given = amplitudes_nm.is_some();
    let amplitudes = amplitudes_nm.unwrap_or_else(|| plan.amplitudes_nm.clone());
    if amplitudes.is_empty() {
        return Err(StudyError::input(if given {
            "--amplitudes-Nm: give at least one amplitude (N·m)".to_string()
        } else {
            format!("{source}: bandwidth.amplitudes_Nm = []; allowed: at least one positive amplitude (N·m), or --amplitudes-Nm")
        }));
    }
    for a in &amplitudes {
        if !(a.is_finite() && *a > 0.0) {
            return Err(StudyError::input(format!(
                "--amplitudes-Nm {a}; allowed: positive amplitudes (N·m)"
            )));
        }
    }
    // The file's bench was checked for its joint and amplitudes; --joint and --amplitudes-Nm
    // can change both.
    for a in &amplitudes {
        if *a > MAX_BENCH_AMPLITUDE_NM {
            return Err(StudyError::input(format!(
                "amplitude {a} N·m; allowed: above 0, at most {MAX_BENCH_AMPLITUDE_NM} N·m"
            )));
        }
    }
    let substeps = scenario
        .torque_bench(joint, plan.noise_nm)
        .map_err(input)?
        .substeps();
    check_bench_work(
        &format!("{source}: the bench (--joint, --amplitudes-Nm)"),
        &plan.settings,
        substeps,
        amplitudes.len(),
    )
    .map_err(input)?;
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

/// A plant identification (`control fit`): what was fitted, against which targets, and the
/// bandwidths the fitted plant gives with the file's own PRBS.
#[derive(Debug)]
pub struct PlantFit {
    /// The scenario's `name`.
    pub scenario_name: String,
    /// The `[actuator.X]` fitted (the `[bandwidth]` joint's).
    pub actuator: String,
    /// The `[fit] targets`: PRBS amplitude (N·m), measured −3 dB and −90° bandwidths (Hz).
    pub targets: Vec<BandwidthTarget>,
    /// Where the targets come from (the file's `[fit] source`, may be empty).
    pub targets_source: String,
    /// The fitted plant parameters, their cost, the experiments spent and the bandwidths they give.
    pub result: FitResult,
    /// The search's PRBS: order `prbs_order`, 2 periods (1 transient), else the file's settings.
    pub search: PrbsSettings,
    /// The verification's PRBS: the file's `[bandwidth]` settings.
    pub verification: PrbsSettings,
    /// With the fitted parameters, one per target, the file's PRBS.
    pub verified: Vec<BandwidthResult>,
}

/// Identifies the hydraulic plant of the scenario file `path` (without a path, the bundled
/// LIMPACT example) against its `[fit]` targets (`core::control::fit`: Nelder–Mead over the
/// logarithms of the [`exoforge_core::control::fit::PARAMETERS`] not listed in `[fit] fixed`:
/// the effective delay, the Smith predictor's delay and gain, the valve's full scale, rated
/// flow and overlap, the lines' pressure drop), searching with PRBS order `prbs_order` and 2
/// periods, at most `max_evaluations` experiments, from the file's values; verified with the
/// file's PRBS. docs/control.md §5.1.
pub fn fit_plant(
    path: Option<&Path>,
    prbs_order: u32,
    max_evaluations: usize,
) -> Result<PlantFit, StudyError> {
    let (source, config) = read_config(path)?;
    let in_file = |e: ControlError| StudyError::input(format!("{source}: {e}"));
    let scenario = config.build(true).map_err(in_file)?;
    let (Some(plan), Some(fit_cfg)) = (&scenario.bandwidth, &config.fit) else {
        return Err(StudyError::input(format!(
            "{source}: control fit needs a [bandwidth] table (the joint) and a [fit] table of targets"
        )));
    };
    if fit_cfg.targets.is_empty() {
        return Err(StudyError::input(format!(
            "{source}: fit.targets is empty; give rows {{ amplitude_Nm, bandwidth_3dB_Hz, bandwidth_90deg_Hz }}"
        )));
    }
    if !(4..=plan.settings.order).contains(&prbs_order) {
        return Err(StudyError::input(format!(
            "--prbs-order {prbs_order}; allowed: 4 to the file's bandwidth.prbs_order ({})",
            plan.settings.order
        )));
    }
    if !(5..=2000).contains(&max_evaluations) {
        return Err(StudyError::input(format!(
            "--max-evaluations {max_evaluations}; allowed: 5 to 2000"
        )));
    }
    let joint = &scenario.simulator.joints()[plan.joint].name;
    let actuator = config.joints[joint].actuator.clone();
    if config.actuators.get(&actuator).map(|a| a.kind) != Some(ActuatorKind::HydraulicSea) {
        return Err(StudyError::input(format!(
            "{source}: control fit identifies a hydraulic series-elastic plant (valve, oil column, spring); bandwidth.joint '{joint}' has actuator '{actuator}', which is not kind = \"hydraulic_sea\""
        )));
    }
    let start = PlantParameters::from_config(&config, &actuator)
        .ok_or_else(|| StudyError::input(format!("{source}: no actuator '{actuator}'")))?;
    let search = PrbsSettings {
        order: prbs_order,
        periods: 2,
        transient_periods: 1,
        ..plan.settings
    };
    search.validate().map_err(|e| {
        StudyError::input(format!(
            "{source}: the search's PRBS (--prbs-order {prbs_order}): {e}"
        ))
    })?;
    // The search (every evaluation runs each target at the search's PRBS) and the
    // verification (each target once at the file's PRBS).
    let targets_count = fit_cfg.targets.len() as f64;
    let work = max_evaluations as f64 * targets_count * plan.work_per_amplitude(&search)
        + targets_count * plan.work_per_amplitude(&plan.settings);
    if work > MAX_FIT_WORK {
        return Err(StudyError::input(format!(
            "{source}: control fit: --max-evaluations {max_evaluations} × {} targets × {:.3e} actuator sub-steps per experiment (PRBS order {prbs_order}, {} sub-steps per sample), plus the verification at the file's PRBS = {work:.3e}; allowed: at most {MAX_FIT_WORK:e} (lower --max-evaluations or --prbs-order, fewer targets, or soften the actuator's stiffest mode)",
            fit_cfg.targets.len(),
            plan.work_per_amplitude(&search),
            plan.substeps_per_sample,
        )));
    }
    let targets = fit_cfg.targets.clone();
    let result = fit(
        &config,
        &actuator,
        &targets,
        start,
        &fit_cfg.fixed,
        &search,
        max_evaluations,
    )
    .map_err(in_file)?;
    let verified = bandwidths(
        &result.parameters.apply(&config, &actuator),
        &targets,
        &plan.settings,
    )
    .map_err(in_file)?;
    Ok(PlantFit {
        scenario_name: scenario.name.clone(),
        actuator,
        targets,
        targets_source: fit_cfg.source.clone(),
        result,
        search,
        verification: plan.settings,
        verified,
    })
}
