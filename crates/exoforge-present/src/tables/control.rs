//! The closed-loop simulation (`exoforge control simulate`, `exoforge.control.simulate`): the
//! Table V metrics with the paper's values beside them, and the notes and metadata every
//! presentation of a run carries (outcomes, metrics, gravity check, weight support,
//! integration steps).

use crate::table::{Cell, Table};
use exoforge_study::control::ControlRun;
use exoforge_study::core::control::metrics::JointMetrics;
use exoforge_study::core::control::sim::{SimulationLog, CHANNELS};
use serde_json::{json, Map, Value};

/// Paper values of Table V (Otten et al. 2015, the "Sim" columns), joints 1–4, for the notes.
const PAPER_SIM_TABLE_V: [(&str, [[f64; 4]; 2]); 5] = [
    (
        "tracking_error_mrad",
        [[22.0, 10.0, 3.0, 3.0], [33.0, 56.0, 20.0, 22.0]],
    ),
    (
        "overshoot_pct",
        [[0.0, 0.0, 0.0, 0.0], [1.0, 4.0, 0.0, 0.0]],
    ),
    (
        "static_error_mrad",
        [[0.0, 2.0, 2.0, 3.0], [2.0, 2.0, 2.0, 3.0]],
    ),
    (
        "settling_time_ms",
        [[131.0, 0.0, 0.0, 0.0], [50.0, 290.0, 30.0, 15.0]],
    ),
    (
        "coupling_error_mrad",
        [[4.0, 9.0, 4.0, 4.0], [24.0, 25.0, 20.0, 15.0]],
    ),
];

/// "From joint" of Table V, Sim columns (slow, fast).
const PAPER_COUPLING_FROM: [[u8; 4]; 2] = [[3, 3, 2, 1], [3, 3, 2, 2]];

fn metric_rows(m: &JointMetrics) -> [(&'static str, Cell); 6] {
    [
        ("tracking_error_mrad", (1e3 * m.tracking_error_rad).into()),
        ("overshoot_pct", m.overshoot_pct.into()),
        ("static_error_mrad", (1e3 * m.static_error_rad).into()),
        (
            "settling_time_ms",
            m.settling_time_s
                .map_or(Cell::Text("N.A.".into()), |s| Cell::Number(1e3 * s)),
        ),
        (
            "coupling_error_mrad",
            m.coupling_error_rad.map(|c| 1e3 * c).into(),
        ),
        (
            "coupling_from_joint",
            m.coupling_from.clone().map_or(Cell::Empty, Cell::Text),
        ),
    ]
}

/// The Table V metrics of each run, one row per metric (and the RMS joint torque), with the
/// paper's simulated values beside a four-joint scenario's slow and fast runs.
pub fn metrics(run: &ControlRun) -> Table {
    let ControlRun {
        scenario,
        runs,
        rms_joint_torque_nm: rms,
        ..
    } = run;
    let joints: Vec<String> = scenario
        .simulator
        .joints()
        .iter()
        .map(|j| j.name.clone())
        .collect();
    let paper_columns = joints.len() == 4;
    let mut columns = vec!["experiment".to_string(), "metric".to_string()];
    columns.extend(joints.iter().cloned());
    if paper_columns {
        columns.extend((1..=4).map(|j| format!("paper_sim_joint{j}")));
    }
    let mut r = Table::new(
        format!(
            "{}: Table V metrics (Otten et al. 2015 layout)",
            scenario.name
        ),
        columns,
    );
    for (run, rms) in runs.iter().zip(rms) {
        let mut row: Vec<Cell> = vec![run.name.clone().into(), "rms_joint_torque_Nm".into()];
        row.extend(rms.iter().map(|v| Cell::from(*v)));
        if paper_columns {
            row.extend((0..4).map(|_| Cell::Empty));
        }
        r.push(row);
        let per_joint: Vec<_> = run.metrics.iter().map(metric_rows).collect();
        for k in 0..6 {
            let mut row = vec![run.name.clone().into()];
            let name = per_joint.first().map_or("", |rows| rows[k].0);
            row.push(name.into());
            row.extend(per_joint.iter().map(|rows| rows[k].1.clone()));
            if paper_columns {
                let speed = match run.name.as_str() {
                    "slow" => Some(0),
                    "fast" => Some(1),
                    _ => None,
                };
                let paper = PAPER_SIM_TABLE_V.iter().find(|p| p.0 == name);
                #[allow(clippy::needless_range_loop)]
                for j in 0..4 {
                    row.push(match (speed, paper) {
                        (Some(s), Some(p)) => p.1[s][j].into(),
                        (Some(s), None) if name == "coupling_from_joint" => {
                            format!("joint{}", PAPER_COUPLING_FROM[s][j]).into()
                        }
                        _ => Cell::Empty,
                    });
                }
            }
            r.push(row);
        }
    }
    r
}

/// The names of a log's channels, `<joint>_<channel>` with the command's unit in its name
/// (`elbow_flexion_command_V`), joint by joint in [`CHANNELS`] order.
pub fn channel_columns(log: &SimulationLog) -> Vec<String> {
    let mut columns = Vec::with_capacity(CHANNELS.len() * log.joint_names.len());
    for (name, unit) in log.joint_names.iter().zip(&log.command_units) {
        for ch in CHANNELS {
            if ch == "command" {
                columns.push(format!("{name}_command_{unit}"));
            } else {
                columns.push(format!("{name}_{ch}"));
            }
        }
    }
    columns
}

/// Every `every`-th recorded sample of each experiment: experiment, time and the joints'
/// channels ([`channel_columns`]).
pub fn series(run: &ControlRun, every: usize) -> Table {
    let mut columns = vec!["experiment".to_string(), "time_s".to_string()];
    if let Some(first) = run.runs.first() {
        columns.extend(channel_columns(&first.log));
    }
    let mut t = Table::new(
        format!("{}: closed-loop time series", run.scenario.name),
        columns,
    );
    for experiment in &run.runs {
        let log = &experiment.log;
        for k in (0..log.len()).step_by(every.max(1)) {
            let mut row = Vec::with_capacity(2 + CHANNELS.len() * log.data.len());
            row.push(experiment.name.clone().into());
            row.push(log.time_s[k].into());
            for channels in &log.data {
                row.extend(channels.iter().map(|c| Cell::from(c[k])));
            }
            t.push(row);
        }
    }
    t
}

/// Numbers as "[a, b, …]" with `digits` decimals.
pub fn fmt_list(v: &[f64], digits: usize) -> String {
    format!(
        "[{}]",
        v.iter()
            .map(|x| format!("{x:.digits$}"))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The notes of a run: the scenario's, the controller and units, each experiment's outcome and
/// metrics, the paper's Table V, the gravity check and the weight support's effect.
pub fn simulate_notes(run: &ControlRun) -> Vec<String> {
    let ControlRun {
        scenario,
        runs,
        rms_joint_torque_nm: rms,
        rms_joint_torque_without_support_nm: rms_unsupported,
        gravity,
    } = run;
    let sim = &scenario.simulator;
    let joints: Vec<String> = sim.joints().iter().map(|j| j.name.clone()).collect();
    let mut notes = scenario.notes.clone();
    notes.push(format!(
        "controller {} Hz, mode {:?}; angles rad, torques N·m (tau_ref = outer-loop reference, tau_meas = spring-deflection sensor, tau_joint = torque on the joint)",
        sim.control_rate_hz(),
        sim.mode()
    ));
    for run in runs {
        notes.push(match &run.outcome.trip {
            None => format!(
                "{}: {:.2} s, no safety stop",
                run.name,
                run.log.time_s.last().copied().unwrap_or(0.0)
            ),
            Some(t) => format!("{}: {t}", run.name),
        });
        let line = run
            .metrics
            .iter()
            .map(|m| {
                format!(
                    "{} {:.1} mrad / {:+.1} % / {:.2} mrad / {} / {}",
                    m.joint,
                    1e3 * m.tracking_error_rad,
                    m.overshoot_pct,
                    1e3 * m.static_error_rad,
                    m.settling_time_s
                        .map_or("N.A.".to_string(), |s| format!("{:.0} ms", 1e3 * s)),
                    m.coupling_error_rad.map_or("-".to_string(), |c| format!(
                        "coupling {:.1} mrad from {}",
                        1e3 * c,
                        m.coupling_from.as_deref().unwrap_or("-")
                    ))
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        notes.push(format!(
            "{} (tracking / overshoot / static / settling 2 mrad / coupling): {line}",
            run.name
        ));
    }
    if joints.len() == 4 {
        notes.push("paper, Table V 'Sim' (joints 1–4): slow tracking 22/10/3/3 mrad, fast 33/56/20/22 mrad; comparison and reasons for the differences in docs/control.md".into());
    }
    if let Some(g) = gravity {
        for r in g {
            notes.push(format!(
                "gravity check at {:?} rad: load {} N·m, residual RMS {} N·m, drift {} mrad (zero-impedance, {} s)",
                r.pose_rad.iter().map(|v| (v * 1e3).round() / 1e3).collect::<Vec<_>>(),
                fmt_list(&r.gravity_torque_nm, 2),
                fmt_list(&r.residual_nm, 4),
                fmt_list(&r.drift_rad.iter().map(|d| 1e3 * d).collect::<Vec<_>>(), 2),
                scenario.gravity_check.as_ref().map_or(0.0, |g| g.1)
            ));
        }
    }
    if let Some(w) = &scenario.weight_support {
        match rms_unsupported {
            None => notes.push(format!(
                "weight support on the base: it carries {:.1} N of the exoskeleton and arm (the wearer's shoulder no longer does); the motors' torques are unchanged",
                w.force_n
            )),
            Some(bare) => {
                for ((run, with), without) in runs.iter().zip(rms).zip(bare) {
                    notes.push(format!(
                        "{}: RMS joint torque without → with the weight support (N·m): {}",
                        run.name,
                        with.iter()
                            .zip(without)
                            .zip(&joints)
                            .map(|((a, b), n)| format!("{n} {b:.2} → {a:.2}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
            }
        }
    }
    notes
}

/// The metadata of a run: per experiment its outcome, metrics and moves; the gravity check;
/// the weight support (linkage, RMS joint torques with and without it); the integration steps.
pub fn simulate_metadata(run: &ControlRun) -> Map<String, Value> {
    let sim = &run.scenario.simulator;
    let mut m = Map::new();
    let experiments = run.runs.iter().map(
        |r| json!({"name": r.name, "outcome": r.outcome, "metrics": r.metrics, "moves": r.moves}),
    );
    m.insert("experiments".into(), Value::Array(experiments.collect()));
    if let Some(g) = &run.gravity {
        m.insert("gravity_check".into(), json!(g));
    }
    if let Some(w) = &run.scenario.weight_support {
        m.insert(
            "weight_support".into(),
            json!({"linkage": w,
                   "rms_joint_torque_without_support_Nm": run.rms_joint_torque_without_support_nm,
                   "rms_joint_torque_Nm": run.rms_joint_torque_nm}),
        );
    }
    let (n_mb, span, n_sub) = sim.integration_steps();
    m.insert(
        "integration".into(),
        json!({"multibody_steps_per_sample": n_mb, "samples_per_multibody_step": span,
               "actuator_substeps_per_multibody_step": n_sub, "multibody_step_s": sim.multibody_step_s()}),
    );
    m
}
