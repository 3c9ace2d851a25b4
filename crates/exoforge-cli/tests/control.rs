//! `exoforge control simulate | bandwidth | fit` end to end: outputs with units in the column
//! names, the HTML report, and bad input refused with exit code 2 and a message that names
//! the key, the value and what is allowed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exoforge(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exoforge"))
        .args(args)
        .output()
        .expect("run exoforge")
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
        .to_string_lossy()
        .into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

const KNEE: &str = "data/examples/control_knee_lower_limb.toml";
const LIMPACT: &str = "data/examples/control_limpact_upper_limb.toml";

/// The LIMPACT example with one line replaced, written to a temporary file.
fn edited(dir: &tempfile::TempDir, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo(LIMPACT)).unwrap();
    assert!(text.contains(from), "{from}");
    let path = dir.path().join("edited.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path
}

#[test]
fn simulate_writes_the_time_series_as_csv_with_units_and_an_html_report() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    let html = dir.path().join("run.html");
    let o = exoforge(&[
        "control",
        "simulate",
        "--config",
        &repo(KNEE),
        "--experiment",
        "slow",
        "--series",
        "--series-interval-s",
        "0.01",
        "--format",
        "csv",
        "--out",
        csv.to_str().unwrap(),
        "--report",
        html.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "experiment,time_s,knee_q_rad,knee_ref_rad,knee_qd_rad_per_s,knee_tau_ref_Nm,knee_tau_meas_Nm,knee_tau_joint_Nm,knee_command_Nm"
    );
    // 8 s at 100 Hz.
    assert_eq!(lines.count(), 800);
    // Notes (metrics, gravity check) go to stderr with CSV.
    let err = stderr(&o);
    assert!(
        err.contains("slow (tracking") && err.contains("gravity check"),
        "{err}"
    );
    let page = std::fs::read_to_string(&html).unwrap();
    // One joint: its tracking error, angles and torques; the page has the Table V metrics
    // (the output's rows without --series) although the output is the time series.
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert_eq!(page.matches("<svg").count(), 3);
    assert!(page.contains("reference vs response") && page.contains("tracking error q_ref − q"));
    assert!(
        page.contains("<td>tracking_error_mrad</td>")
            && page.contains("<td>rms_joint_torque_Nm</td>")
    );
}

#[test]
fn simulate_metrics_of_the_upper_limb_example_sit_next_to_the_paper() {
    let v = json(&exoforge(&[
        "control",
        "simulate",
        "--config",
        &repo(LIMPACT),
        "--experiment",
        "slow",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 7);
    assert_eq!(rows[0]["metric"], "rms_joint_torque_Nm");
    let tracking = &rows[1];
    assert_eq!(tracking["metric"], "tracking_error_mrad");
    assert_eq!(tracking["paper_sim_joint1"], 22.0);
    // Within 30 % of the paper's 3 mrad (docs/control.md §5.2: 2.4 mrad).
    let te = tracking["shoulder_rotation"].as_f64().unwrap();
    assert!((te / 3.0 - 1.0).abs() < 0.3, "{te}");
    assert_eq!(rows[6]["metric"], "coupling_from_joint");
    // The base-mounted weight support of Fig. 4 is reported with its force.
    let w = &v["metadata"]["weight_support"]["linkage"];
    assert!((w["force_n"].as_f64().unwrap() - 98.1).abs() < 1e-9, "{w}");
    let metrics = &v["metadata"]["experiments"][0]["metrics"];
    assert_eq!(metrics.as_array().unwrap().len(), 4);
    assert!(v["metadata"]["experiments"][0]["outcome"]["trip"].is_null());
}

/// Without --config every control command runs the bundled LIMPACT example: the same numbers
/// as with the file given.
#[test]
fn without_config_the_commands_run_the_bundled_limpact_example() {
    let limpact = repo(LIMPACT);
    for args in [
        vec!["control", "simulate", "--experiment", "slow"],
        vec!["control", "bandwidth", "--amplitudes-Nm", "10"],
        vec![
            "control",
            "fit",
            "--max-evaluations",
            "5",
            "--prbs-order",
            "10",
        ],
    ] {
        let bundled = json(&exoforge(&[&args[..], &["--format", "json"]].concat()));
        let file = json(&exoforge(
            &[&args[..], &["--config", &limpact, "--format", "json"]].concat(),
        ));
        assert_eq!(bundled["rows"], file["rows"], "{args:?}");
        assert_eq!(
            bundled["metadata"]["parameters"], file["metadata"]["parameters"],
            "{args:?}"
        );
        assert!(!bundled["rows"].as_array().unwrap().is_empty());
    }
    // A message about the bundled scenario names it.
    let o = exoforge(&["control", "simulate", "--experiment", "sideways"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "--experiment sideways: unknown in bundled data/examples/control_limpact_upper_limb.toml; it has: slow, fast"
        ),
        "{}",
        stderr(&o)
    );
}

#[test]
fn bandwidth_prints_table_iii_for_the_requested_amplitudes() {
    let v = json(&exoforge(&[
        "control",
        "bandwidth",
        "--config",
        &repo(KNEE),
        "--amplitudes-Nm",
        "1,5",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["amplitude_Nm"], 1.0);
    assert_eq!(rows[1]["paper_bandwidth_3dB_Hz"], 138.0);
    // A stiff drive's torque "loop" is its 300 Hz current loop: sampled at 1 kHz its gain is
    // still −2.7 dB at Nyquist (no −3 dB point), while the 1 ms dead time brings −90° at
    // ≈ 116 Hz.
    assert!(rows[1]["bandwidth_3dB_Hz"].is_null(), "{}", rows[1]);
    let b = rows[1]["bandwidth_90deg_Hz"].as_f64().unwrap();
    assert!(b > 100.0 && b < 130.0, "{b}");
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("bode.html");
    let o = exoforge(&[
        "control",
        "bandwidth",
        "--config",
        &repo(KNEE),
        "--amplitudes-Nm",
        "5",
        "--response",
        "--report",
        html.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("phase") && page.matches("<svg").count() == 3);
    assert!(String::from_utf8_lossy(&o.stdout).contains("gain_dB"));
    // The page has Table III's rows although the output is the response, and the notes.
    assert!(page.contains("<th>paper_bandwidth_3dB_Hz</th>") && page.contains("<td>138.0000</td>"));
    assert!(page.contains("<li>PRBS of order"));
}

fn refused(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let err = stderr(o);
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
}

#[test]
fn bad_input_is_refused_with_exit_code_2_and_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    // K above the spring stiffness: the passivity reason, unless forced.
    let path = edited(
        &dir,
        "stiffness_Nm_per_rad = 90",
        "stiffness_Nm_per_rad = 200",
    );
    let p = path.to_str().unwrap();
    refused(
        &exoforge(&["control", "simulate", "--config", p]),
        &["elbow_flexion", "K = 200", "k = 175", "passive", "--force"],
    );
    refused(
        &exoforge(&["control", "bandwidth", "--config", p]),
        &["passive"],
    );
    // A controller slower than twice the valve bandwidth.
    let path = edited(&dir, "rate_Hz = 1000", "rate_Hz = 400");
    refused(
        &exoforge(&["control", "simulate", "--config", path.to_str().unwrap()]),
        &["400 Hz", "valve bandwidth", "600"],
    );
    // Unknown joint names.
    let path = edited(&dir, "[joint.shoulder_rotation]", "[joint.shoulder_twist]");
    refused(
        &exoforge(&["control", "simulate", "--config", path.to_str().unwrap()]),
        &[
            "shoulder_twist",
            "shoulder_abduction, shoulder_flexion, shoulder_rotation, elbow_flexion",
        ],
    );
    refused(
        &exoforge(&[
            "control",
            "bandwidth",
            "--config",
            &repo(LIMPACT),
            "--joint",
            "wrist",
        ]),
        &["--joint wrist", "elbow_flexion"],
    );
    refused(
        &exoforge(&[
            "control",
            "simulate",
            "--config",
            &repo(KNEE),
            "--experiment",
            "medium",
        ]),
        &["medium", "slow, fast"],
    );
    refused(
        &exoforge(&[
            "control",
            "bandwidth",
            "--config",
            &repo(KNEE),
            "--amplitudes-Nm",
            "0,5",
        ]),
        &["--amplitudes-Nm 0"],
    );
    // --amplitudes-Nm replaces the file's amplitudes after the file's bench was checked: the
    // override is held to the same work cap (the review of stop 25: 100 amplitudes passed).
    let many = vec!["10"; 200].join(",");
    refused(
        &exoforge(&["control", "bandwidth", "--amplitudes-Nm", &many]),
        &["200 amplitudes", "at most 3e7"],
    );
    refused(
        &exoforge(&["control", "simulate", "--config", "/nonexistent/c.toml"]),
        &["cannot read"],
    );
    let path = edited(&dir, "valve_damping_ratio = 0.7", "valve_damping = 0.7");
    refused(
        &exoforge(&["control", "simulate", "--config", path.to_str().unwrap()]),
        &["valve_damping"],
    );
}

#[test]
fn forced_nonpassive_gains_are_accepted() {
    // K equal to the spring stiffness: refused without --force (above), simulated with it.
    let dir = tempfile::tempdir().unwrap();
    let path = edited(
        &dir,
        "stiffness_Nm_per_rad = 90",
        "stiffness_Nm_per_rad = 175",
    );
    let o = exoforge(&[
        "control",
        "bandwidth",
        "--config",
        path.to_str().unwrap(),
        "--amplitudes-Nm",
        "5",
        "--force",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["rows"].as_array().unwrap().len(), 1);
}

#[test]
fn simulate_prints_the_metrics_by_default_and_the_series_only_on_request() {
    let o = exoforge(&[
        "control",
        "simulate",
        "--config",
        &repo(KNEE),
        "--experiment",
        "slow",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    // Table V layout: 7 metric rows (with the RMS torque), not 8001 samples.
    assert!(
        text.contains("tracking_error_mrad") && text.lines().count() < 40,
        "{text}"
    );
    let v = json(&exoforge(&[
        "control",
        "simulate",
        "--config",
        &repo(KNEE),
        "--experiment",
        "slow",
        "--series",
        "--series-interval-s",
        "0.1",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 80);
    assert!(rows[0]["knee_q_rad"].is_number());
    // --series-interval-s without --series is a usage error.
    let o = exoforge(&[
        "control",
        "simulate",
        "--config",
        &repo(KNEE),
        "--series-interval-s",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn fit_reports_the_bandwidths_reached_against_the_targets() {
    let v = json(&exoforge(&[
        "control",
        "fit",
        "--config",
        &repo(LIMPACT),
        "--max-evaluations",
        "5",
        "--prbs-order",
        "10",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[1]["target_3dB_Hz"], 138.0);
    let p = &v["metadata"]["parameters"];
    assert!(p["delay_s"].as_f64().unwrap() > 0.0 && p["delay_s"].as_f64().unwrap() < 0.02);
    // The example holds the overlap at exactly 0 ([fit] fixed); the other six are searched.
    assert_eq!(p["valve_overlap"], 0.0);
    let free = v["metadata"]["free_parameters"].as_array().unwrap();
    assert_eq!(free.len(), 6);
    assert!(!free.contains(&serde_json::json!("valve_overlap")));
    // A name that is not a fitted parameter: exit 2 naming the key, the value and the names.
    let dir = tempfile::tempdir().unwrap();
    let bad = edited(
        &dir,
        r#"fixed = ["valve_overlap"]"#,
        r#"fixed = ["valve_gain"]"#,
    );
    // Every command that reads the file refuses its bad [fit] table.
    for command in ["fit", "simulate"] {
        let o = exoforge(&["control", command, "--config", bad.to_str().unwrap()]);
        refused(
            &o,
            &[
                "fit.fixed",
                "valve_gain",
                "line_pressure_drop_at_rated_flow_Pa",
            ],
        );
    }
    // Without a [fit] table: exit 2 naming what is missing.
    let o = exoforge(&["control", "fit", "--config", &repo(KNEE)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("[fit]"), "{}", stderr(&o));
}

#[test]
fn stiff_or_huge_inputs_exit_2_with_the_key_and_range() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key) in [
        ("rate_Hz = 1000", "rate_Hz = 1e308", "control.rate_Hz"),
        (
            "spring_stiffness_Nm_per_rad = 175",
            "spring_stiffness_Nm_per_rad = 1e9",
            "spring_stiffness_Nm_per_rad",
        ),
        ("settle_s = 1.0", "settle_s = 1e9", "settle_s"),
        ("gain_per_Nm = 0.06", "gain_per_Nm = 1e308", "gain_per_Nm"),
    ] {
        let path = edited(&dir, from, to);
        let o = exoforge(&["control", "simulate", "--config", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{to}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(key) && stderr(&o).contains("allowed"),
            "{}",
            stderr(&o)
        );
    }
}
