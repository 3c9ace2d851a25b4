//! The `exoforge` binary end to end: outputs, units in column names, exit codes (0 success,
//! 2 bad input with a message naming field, value and allowed range), no half-written files.

mod common;
use common::{exoforge, repo, stderr, stdout};
use std::process::Output;

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

#[test]
fn subject_json_masses_add_up_to_the_body_mass() {
    let v = json(&exoforge(&[
        "subject",
        "--sex",
        "female",
        "--stature-m",
        "1.65",
        "--mass-kg",
        "60",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    let total: f64 = rows
        .iter()
        .map(|r| r["mass_kg"].as_f64().unwrap() * r["count"].as_f64().unwrap())
        .sum();
    assert!((total - 60.0).abs() < 1e-9, "{total}");
    let thigh = rows.iter().find(|r| r["segment"] == "thigh").unwrap();
    // de Leva female thigh: 0.1478 × 60 kg / 0.9999 (renormalised); length 368.5/1735 × 1.65 m.
    assert!(
        (thigh["mass_kg"].as_f64().unwrap()
            - 0.1478 * 60.0
                / v["metadata"]["subject"]["mass_fraction_sum"]
                    .as_f64()
                    .unwrap())
        .abs()
            < 1e-9
    );
    assert!((thigh["length_m"].as_f64().unwrap() - 368.5 / 1735.0 * 1.65).abs() < 1e-12);
    assert!(v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n.as_str().unwrap().contains("scaled")));
}

#[test]
fn subject_csv_has_units_in_every_numeric_column() {
    let o = exoforge(&[
        "subject",
        "--sex",
        "m",
        "--stature-m",
        "1.8",
        "--mass-kg",
        "80",
        "--bsp",
        "dempster",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let header = stdout(&o).lines().next().unwrap().to_string();
    assert!(
        header.contains("length_m")
            && header.contains("mass_kg")
            && header.contains("inertia_ml_kgm2"),
        "{header}"
    );
}

#[test]
fn bad_person_input_exits_2_naming_field_value_and_range() {
    for (args, needles) in [
        (
            vec!["--sex", "male", "--stature-m", "0", "--mass-kg", "80"],
            vec!["stature", "0", "2.5"],
        ),
        (
            vec!["--sex", "male", "--stature-m", "2.6", "--mass-kg", "80"],
            vec!["stature", "2.6", "2.5"],
        ),
        (
            vec!["--sex", "male", "--stature-m", "1.8", "--mass-kg", "0"],
            vec!["mass", "0", "400"],
        ),
        (
            vec!["--sex", "male", "--stature-m", "1.8", "--mass-kg", "401"],
            vec!["mass", "401", "400"],
        ),
        (
            vec!["--sex", "robot", "--stature-m", "1.8", "--mass-kg", "80"],
            vec!["sex", "robot", "female"],
        ),
        (
            vec![
                "--sex",
                "male",
                "--stature-m",
                "1.8",
                "--mass-kg",
                "80",
                "--bsp",
                "hanavan",
            ],
            vec!["hanavan", "dempster"],
        ),
        (
            vec!["--sex", "male", "--stature-m", "NaN", "--mass-kg", "80"],
            vec!["stature", "NaN"],
        ),
    ] {
        let mut full = vec!["subject"];
        full.extend(args.iter());
        let o = exoforge(&full);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for n in needles {
            assert!(e.contains(n), "{args:?}: '{e}' lacks '{n}'");
        }
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn inverse_dynamics_on_a_urdf_matches_pinocchio_fixture() {
    let urdf = repo("crates/exoforge-io/tests/data/pinocchio/robot_001.urdf");
    let states = repo("crates/exoforge-io/tests/data/pinocchio/robot_001_states.csv");
    let meta = std::fs::read_to_string(repo(
        "crates/exoforge-io/tests/data/pinocchio/robot_001_meta.csv",
    ))
    .unwrap();
    let g: Vec<&str> = meta.lines().nth(1).unwrap().split(',').collect();
    let gravity = g.join(",");
    let o = exoforge(&[
        "inverse-dynamics",
        "--urdf",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
        "--gravity-mps2",
        &gravity,
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let expected = std::fs::read_to_string(repo(
        "crates/exoforge-io/tests/data/pinocchio/robot_001_expected.csv",
    ))
    .unwrap();
    let out = stdout(&o);
    let (got_lines, want_lines): (Vec<&str>, Vec<&str>) =
        (out.lines().collect(), expected.lines().collect());
    assert_eq!(
        got_lines[0], want_lines[0],
        "same columns in URDF joint order"
    );
    for (g, w) in got_lines[1..].iter().zip(&want_lines[1..]) {
        for (a, b) in g.split(',').zip(w.split(',')) {
            let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
    // Mass matrix and gravity variants run and keep one row per state.
    for q in ["mass-matrix", "gravity"] {
        let o = exoforge(&[
            "inverse-dynamics",
            "--urdf",
            urdf.to_str().unwrap(),
            "--states",
            states.to_str().unwrap(),
            "--quantity",
            q,
            "--format",
            "csv",
        ]);
        assert!(o.status.success(), "{q}: {}", stderr(&o));
        assert_eq!(stdout(&o).lines().count(), want_lines.len());
    }
}

#[test]
fn bad_states_and_urdf_exit_2_and_write_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("crates/exoforge-io/tests/data/urdf/planar_2link.urdf");
    let out = dir.path().join("tau.csv");
    std::fs::write(&out, "previous result\n").unwrap();
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        ("q_shoulder,qd_shoulder,qdd_shoulder\n0,0,0\n".into(), "missing", vec!["q_elbow"]),
        ("q_shoulder,qd_shoulder,qdd_shoulder,q_elbow,qd_elbow,qdd_elbow\n0,0,0,0,0,0\n0,NaN,0,0,0,0\n".into(), "nan", vec!["line 3", "qd_shoulder", "NaN"]),
    ];
    for (text, name, needles) in cases {
        let states = dir.path().join(format!("{name}.csv"));
        std::fs::write(&states, text).unwrap();
        let o = exoforge(&[
            "inverse-dynamics",
            "--urdf",
            urdf.to_str().unwrap(),
            "--states",
            states.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        for n in needles {
            assert!(stderr(&o).contains(n), "{name}: {} lacks {n}", stderr(&o));
        }
        assert_eq!(
            std::fs::read_to_string(&out).unwrap(),
            "previous result\n",
            "an error leaves --out untouched"
        );
    }
    let bad = repo("crates/exoforge-io/tests/data/urdf/malformed.urdf");
    let states = dir.path().join("nan.csv");
    let o = exoforge(&[
        "inverse-dynamics",
        "--urdf",
        bad.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("malformed.urdf"), "{}", stderr(&o));
    // The directory holds no temporary leftovers.
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn out_is_replaced_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("subject.csv");
    std::fs::write(&out, "old\n").unwrap();
    let args = [
        "subject",
        "--sex",
        "male",
        "--stature-m",
        "1.8",
        "--mass-kg",
        "80",
        "--format",
        "csv",
        "--out",
    ];
    let mut ok = args.to_vec();
    ok.push(out.to_str().unwrap());
    assert!(exoforge(&ok).status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("segment,count") && text.lines().count() == 9,
        "{text}"
    );
    // A target that is not a regular file (a folder): bad input, exit 2, no temporary file left.
    let blocked = dir.path().join("blocked");
    std::fs::create_dir(&blocked).unwrap();
    std::fs::write(blocked.join("x"), "x").unwrap();
    let mut fail = args.to_vec();
    fail.push(blocked.to_str().unwrap());
    let o = exoforge(&fail);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--out") && stderr(&o).contains("a folder"),
        "{}",
        stderr(&o)
    );
    // --out and --report naming one file (two spellings) are refused before anything is
    // written (the review of stop 25: both used one temporary file, and the table was left).
    let same = dir.path().join("same.txt");
    let other_spelling = dir.path().join(".").join("same.txt");
    let o = exoforge(&[
        "control",
        "simulate",
        "--experiment",
        "slow",
        "--report",
        same.to_str().unwrap(),
        "--out",
        other_spelling.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("name the same file") && stderr(&o).contains("--report"),
        "{}",
        stderr(&o)
    );
    assert!(!same.exists());
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn torques_default_run_is_winter_trial_and_matches_table_a5_peaks() {
    let v = json(&exoforge(&["torques", "--format", "json"]));
    let peaks = &v["metadata"]["peak_abs_torque_Nm"];
    // Table A.5 peaks: ankle 89.8, knee 37.8, hip 54.4 N·m; the angle-driven model is within
    // 8 / 10 / 12 % RMS of peak, so its peaks lie within ±15 % of these.
    for (joint, table) in [("ankle", 89.8), ("knee", 37.8), ("hip", 54.4)] {
        let p = peaks[joint].as_f64().unwrap();
        assert!((p - table).abs() < 0.15 * table, "{joint}: {p} vs {table}");
    }
    // One stride, heel contact (frame 28) to heel contact (frame 97): 69 samples, 0.987 s.
    assert_eq!(v["rows"].as_array().unwrap().len(), 69);
    let stride = &v["metadata"]["stride"];
    assert_eq!(stride["start_index"], 27);
    assert_eq!(stride["end_index"], 96);
    assert!((stride["duration_s"].as_f64().unwrap() - 0.987).abs() < 1e-9);
    assert!(v["columns"].as_array().unwrap().iter().all(|c| {
        let c = c.as_str().unwrap();
        ["phase", "support_share"].contains(&c)
            || c.ends_with("_s")
            || c.ends_with("_pct")
            || c.ends_with("_deg")
            || c.ends_with("_Nm")
            || c.ends_with("_W")
    }));
}

#[test]
fn torques_with_exoskeleton_and_static_mode() {
    let exo = repo("data/examples/exo_lower_limb.toml");
    let base = [
        "torques",
        "--sex",
        "male",
        "--stature-m",
        "1.8",
        "--mass-kg",
        "80",
        "--mode",
        "static",
        "--format",
        "json",
    ];
    let without = json(&exoforge(&base));
    let mut with_args = base.to_vec();
    with_args.extend(["--exo", exo.to_str().unwrap()]);
    let with = json(&exoforge(&with_args));
    // The exoskeleton's parts add weight below the hip: the swing-phase static hip torque grows.
    let swing_hip = |v: &serde_json::Value| -> f64 {
        v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["phase"] == "swing")
            .map(|r| r["hip_torque_Nm"].as_f64().unwrap().abs())
            .fold(0.0, f64::max)
    };
    assert!(
        swing_hip(&with) > swing_hip(&without) + 1.0,
        "{} vs {}",
        swing_hip(&with),
        swing_hip(&without)
    );
    // Example exoskeleton: frames 2.0 + 1.2 + 0.9 + 0.4, actuators 1.0 + 1.0 + 1.0, payload 5.0 kg.
    assert!((with["metadata"]["leg_chain_mass_kg"].as_f64().unwrap() - 80.0 - 12.5).abs() < 1e-9);
}

#[test]
fn torques_bad_inputs_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("m.csv");
    std::fs::write(
        &motion,
        "time_s,hip_flexion_deg,knee_flexion_deg\n0,1,2\n0.1,1,2\n0.2,1,2\n",
    )
    .unwrap();
    let o = exoforge(&["torques", "--motion", motion.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    // The file carries no subject: the person must be given (no silent default adult).
    assert!(
        stderr(&o).contains("carries no subject") && stderr(&o).contains("--mass-kg"),
        "{}",
        stderr(&o)
    );
    let o = exoforge(&[
        "torques",
        "--motion",
        motion.to_str().unwrap(),
        "--sex",
        "male",
        "--stature-m",
        "1.8",
        "--mass-kg",
        "80",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("ankle_dorsiflexion"), "{}", stderr(&o));
    let exo = dir.path().join("e.toml");
    std::fs::write(&exo, "[frame.forearm]\nmass_kg = 1\n").unwrap();
    let o = exoforge(&["torques", "--exo", exo.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("forearm") && stderr(&o).contains("thigh"),
        "{}",
        stderr(&o)
    );
    let o = exoforge(&[
        "torques",
        "--motion",
        "winter-walking-angles",
        "--toe-off-pct",
        "120",
        "--sex",
        "f",
        "--stature-m",
        "1.6",
        "--mass-kg",
        "55",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("120"), "{}", stderr(&o));
}

#[test]
fn kavalieros_method_reproduces_the_printed_equations() {
    use exoforge_core::anthropometry::Sex;
    use exoforge_core::paper::kavalieros2022::{
        paper_torques_as_printed, PaperAngles, PaperBspTable, PaperInputs,
    };
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("m.csv");
    std::fs::write(&motion, "time_s,hip_flexion_deg,knee_flexion_deg,ankle_dorsiflexion_deg\n0,30,10,5\n0.1,31,11,5\n0.2,32,12,5\n").unwrap();
    let v = json(&exoforge(&[
        "torques",
        "--method",
        "kavalieros2022",
        "--sex",
        "female",
        "--stature-m",
        "1.65",
        "--mass-kg",
        "60",
        "--motion",
        motion.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let row = &v["rows"][0];
    let inputs = PaperInputs {
        sex: Sex::Female,
        stature_m: 1.65,
        body_mass_kg: 60.0,
        exo_total_mass_kg: 0.0,
        actuator_hip_kg: 0.0,
        actuator_knee_kg: 0.0,
        actuator_ankle_kg: 0.0,
        table: PaperBspTable::Table5ZatsiorskyDeLeva,
        angles: PaperAngles::from_joint_angles(
            30f64.to_radians(),
            10f64.to_radians(),
            5f64.to_radians(),
        ),
    };
    let t = paper_torques_as_printed(&inputs).unwrap();
    assert!((row["hip_torque_Nm"].as_f64().unwrap() - t.t1_hip.printed_sum_nm_plus_n).abs() < 1e-9);
    assert!(
        (row["knee_torque_Nm"].as_f64().unwrap() + t.t2_knee.printed_sum_nm_plus_n).abs() < 1e-9
    );
    assert!(
        (row["ankle_torque_Nm"].as_f64().unwrap() - t.t3_ankle.printed_sum_nm_plus_n).abs() < 1e-9
    );
}

#[test]
fn motion_list_and_show_bundled_motions() {
    let v = json(&exoforge(&["motion", "list", "--format", "json"]));
    let names: Vec<&str> = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    for n in ["winter-walking", "children-walking-free"] {
        assert!(names.contains(&n), "{names:?}");
    }
    let v = json(&exoforge(&[
        "motion",
        "show",
        "winter-walking",
        "--format",
        "json",
    ]));
    let first = &v["rows"][0];
    // Table A.4, frame 1: knee 46.7°, ω 6.74 rad/s (tabulated, not re-differentiated).
    assert!((first["knee_flexion_r_deg"].as_f64().unwrap() - 46.7).abs() < 1e-9);
    assert!(
        (first["knee_flexion_r_velocity_degps"].as_f64().unwrap() - 6.74f64.to_degrees()).abs()
            < 1e-9
    );
    assert_eq!(v["metadata"]["events"].as_array().unwrap().len(), 4);
    let o = exoforge(&["motion", "show", "no-such-motion"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("winter-walking"), "{}", stderr(&o));
}

#[test]
fn motion_show_normalises_one_cycle_and_time_scale_divides_velocities() {
    let v = json(&exoforge(&[
        "motion",
        "show",
        "winter-walking",
        "--cycle-points",
        "101",
        "--format",
        "json",
    ]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 101);
    assert_eq!(rows[0]["gait_cycle_pct"].as_f64().unwrap(), 0.0);
    assert!((rows[100]["gait_cycle_pct"].as_f64().unwrap() - 100.0).abs() < 1e-9);
    // The stride runs heel contact (frame 28) to heel contact (frame 97): 0.987 s.
    assert!((rows[100]["time_s"].as_f64().unwrap() - 0.987).abs() < 1e-9);
    // Playing the bundled cycle twice as slowly halves every angular velocity.
    let base = [
        "torques",
        "--motion",
        "winter-walking-angles",
        "--format",
        "json",
    ];
    let normal = json(&exoforge(&base));
    let mut slow_args = base.to_vec();
    slow_args.extend(["--time-scale", "2"]);
    let slow = json(&exoforge(&slow_args));
    let power = |v: &serde_json::Value, i: usize| {
        v["rows"][i]["knee_power_W"].as_f64().unwrap()
            / v["rows"][i]["knee_torque_Nm"].as_f64().unwrap()
    };
    assert!(
        (power(&slow, 30) - 0.5 * power(&normal, 30)).abs()
            < 1e-9 * power(&normal, 30).abs().max(1.0)
    );
    let o = exoforge(&["torques", "--time-scale", "2"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "the GRF trial cannot be rescaled: {}",
        stderr(&o)
    );
}

#[test]
fn a_bad_opensim_file_exits_2_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let mot = dir.path().join("bad.mot");
    std::fs::write(&mot, "Coordinates\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\thip_flexion_r\n0\t1\n0.1\t2\n").unwrap();
    let o = exoforge(&["torques", "--motion", mot.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("bad.mot line 3") && stderr(&o).contains("3 rows"),
        "{}",
        stderr(&o)
    );
}

/// Only regular files are written: a device or FIFO given as an output is refused with exit 2
/// and left as it was (as root, `--out /dev/null` used to replace /dev/null with a file).
#[test]
fn outputs_are_regular_files_and_a_failed_command_writes_nothing() {
    use std::os::unix::fs::FileTypeExt;
    let subject = [
        "subject",
        "--sex",
        "male",
        "--stature-m",
        "1.8",
        "--mass-kg",
        "80",
    ];
    let mut args = subject.to_vec();
    args.extend(["--out", "/dev/null"]);
    let o = exoforge(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let mut args = subject.to_vec();
        args.extend(["--out", fifo.to_str().unwrap()]);
        let o = exoforge(&args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
    // A design whose --out cannot be written writes no --report either; an existing report
    // file is left untouched.
    let report = dir.path().join("report.html");
    std::fs::write(&report, "previous").unwrap();
    let o = exoforge(&[
        "design",
        "--report",
        report.to_str().unwrap(),
        "--out",
        dir.path().join("no/such/folder/out.txt").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&report).unwrap(), "previous");
    // An unwritable --report is named as --report.
    let o = exoforge(&["design", "--report", "/dev/null"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--report /dev/null"), "{}", stderr(&o));
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

/// Issue 17's papercuts, each as a new user hit it.
#[test]
fn papercuts_a_new_user_hit() {
    // A negative stature is a range error, not clap's "unexpected argument '-1'".
    let o = exoforge(&[
        "subject",
        "--sex",
        "male",
        "--stature-m",
        "-1",
        "--mass-kg",
        "80",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("stature_m = -1"), "{}", stderr(&o));
    // Gravity printed as a vector, not [[…]].
    let urdf = repo("crates/exoforge-io/tests/data/urdf/planar_2link.urdf");
    let dir = tempfile::tempdir().unwrap();
    let states = dir.path().join("s.csv");
    std::fs::write(&states, "q_shoulder,q_elbow\n0,0\n").unwrap();
    let o = exoforge(&[
        "inverse-dynamics",
        "--urdf",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
        "--quantity",
        "gravity",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("gravity [0, 0, -9.81] m/s²"),
        "{}",
        stdout(&o)
    );
    // The design's drive note says "reject", not the enum's Debug form; no empty top list.
    let o = exoforge(&["design"]);
    let text = stdout(&o);
    assert!(text.contains("missing rotor inertia: reject"), "{text}");
    assert!(
        !text.contains("by Mass:") && !text.contains(": \n"),
        "{text}"
    );
    // --report is not silently ignored with --explain.
    let o = exoforge(&[
        "design",
        "--explain",
        "AK80-64 KV80",
        "--report",
        "/tmp/x.html",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--explain") && stderr(&o).contains("--report"),
        "{}",
        stderr(&o)
    );
    // A cycle-normalised motion without a duration is refused by `motion show` as by `torques`.
    let o = exoforge(&["motion", "show", "children-walking-free"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cycle duration"), "{}", stderr(&o));
    // Counts are whole numbers in the population table.
    let subjects = dir.path().join("p.csv");
    std::fs::write(
        &subjects,
        "sex,stature_m,body_mass_kg\nmale,1.8,80\nfemale,1.65,60\n",
    )
    .unwrap();
    let o = exoforge(&[
        "population",
        "--subjects",
        subjects.to_str().unwrap(),
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let n_row = stdout(&o)
        .lines()
        .find(|l| l.starts_with("all,N,"))
        .unwrap_or_default()
        .to_string();
    assert!(
        n_row.starts_with("all,N,2,") && !n_row.contains("2.0"),
        "{n_row}"
    );
    // "Exported 1 row", not "1 rows".
    let db = dir.path().join("c.sqlite");
    let part = dir.path().join("part.toml");
    std::fs::write(
        &part,
        "part = \"ONE\"\nkind = \"brushless\"\nsource = \"test\"\n",
    )
    .unwrap();
    let reset = exoforge(&[
        "catalog",
        "reset",
        "--empty",
        "--yes",
        "--catalog",
        db.to_str().unwrap(),
    ]);
    assert!(reset.status.success(), "{}", stderr(&reset));
    let add = exoforge(&[
        "catalog",
        "add",
        "--kind",
        "motor",
        "--from",
        part.to_str().unwrap(),
        "--catalog",
        db.to_str().unwrap(),
    ]);
    assert!(add.status.success(), "{}", stderr(&add));
    let out = dir.path().join("e.csv");
    let o = exoforge(&[
        "catalog",
        "export",
        out.to_str().unwrap(),
        "--catalog",
        db.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("Exported 1 row to"), "{}", stdout(&o));
}

/// A value out of range in any input file is an error naming the file (issue 17, item 8).
#[test]
fn range_errors_in_files_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let exo = write(
        "exo.toml",
        "[frame.thigh]\nmass_kg = -1\nalong_m = 0.1\nnormal_m = 0\ninertia_kgm2 = 0\n",
    );
    let design = write("design.toml", "[drive]\nsupply_voltage_V = -5\n");
    let geometry = write("geometry.toml", "pressure_MPa = -3\n");
    let control_text =
        std::fs::read_to_string(repo("data/examples/control_limpact_upper_limb.toml"))
            .unwrap()
            .lines()
            .map(|l| {
                if l.starts_with("rate_Hz") {
                    "rate_Hz = 1e308".to_string()
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
    let control = write("control.toml", &control_text);
    for (args, file) in [
        (vec!["torques", "--exo", exo.as_str()], &exo),
        (
            vec!["population", "--sample", "3", "--exo", exo.as_str()],
            &exo,
        ),
        (vec!["design", "--config", design.as_str()], &design),
        (
            vec!["hydraulic", "--geometry", geometry.as_str()],
            &geometry,
        ),
        (
            vec!["control", "simulate", "--config", control.as_str()],
            &control,
        ),
    ] {
        let o = exoforge(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(file.as_str()),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

/// A design file that is a device is refused by name (it used to be read until memory ran out):
/// exit 2, the path and what to give instead.
#[test]
fn a_device_as_the_design_file_is_refused_by_name() {
    let o = exoforge(&["design", "--config", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("/dev/zero") && e.contains("not a regular file"),
        "{e}"
    );
}
