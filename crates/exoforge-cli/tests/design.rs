//! `exoforge design` end to end: the default run, --explain, JSON, the mass loop, the HTML
//! report, the replication mode and bad input (exit 2).

mod common;
use common::{exoforge, exoforge_with_catalog, stderr};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn json(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let out = exoforge(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn default_design_converges_and_its_parts_pass_every_check() {
    let v = json(&["design"]);
    let mf = &v["metadata"]["mass_feedback"];
    assert_eq!(mf["status"]["status"], "converged", "{mf}");
    assert_eq!(mf["verified"], true);
    let joints = v["metadata"]["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 3, "hip, knee and ankle are actuated");
    for j in joints {
        let chosen = &j["chosen"];
        assert!(chosen.is_object(), "{}: nothing chosen", j["joint"]);
        for c in chosen["checks"].as_array().unwrap() {
            let s = c["status"].as_str().unwrap();
            assert!(
                ["pass", "not-checked", "not-applicable"].contains(&s),
                "{} {}: {c}",
                j["joint"],
                c["name"]
            );
            if s == "pass" && !c["margin"].is_null() {
                assert!(c["margin"].as_f64().unwrap() >= 0.0, "{c}");
            }
        }
        assert!(j["passed"].as_u64().unwrap() >= 1);
        assert!(!j["top"].as_array().unwrap().is_empty());
        assert!(!j["pareto_front"].as_array().unwrap().is_empty());
        assert!(!j["ratio_study"].as_array().unwrap().is_empty());
    }
}

#[test]
fn hip_requirement_rises_with_the_chosen_actuators_on_the_model() {
    let v = json(&["design"]);
    let hip = &v["metadata"]["joints"][0];
    assert_eq!(hip["joint"], "hip");
    let with = hip["requirements"]["peak_torque_Nm"].as_f64().unwrap();
    let without = hip["requirements_without_actuators"]["peak_torque_Nm"]
        .as_f64()
        .unwrap();
    let bare = hip["requirements_without_exoskeleton"]["peak_torque_Nm"]
        .as_f64()
        .unwrap();
    assert!(with > without + 1.0, "with {with} vs without {without} N·m");
    assert!(
        without > bare,
        "exoskeleton frame {without} vs none {bare} N·m"
    );
    let rms_with = hip["requirements"]["rms_torque_Nm"].as_f64().unwrap();
    let rms_without = hip["requirements_without_actuators"]["rms_torque_Nm"]
        .as_f64()
        .unwrap();
    assert!(rms_with > rms_without);
    // Winter's subject walking: a hip peak of 1 N·m/kg × 56.7 kg ≈ 59 N·m bare.
    assert!((50.0..70.0).contains(&bare), "{bare}");
}

#[test]
fn explain_a_rejected_part_shows_the_failing_checks() {
    // 200142 (EC 45 flat) has no rotor inertia in the catalog and is far too weak.
    let out = exoforge(&["design", "--explain", "200142"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("REJECTED by rotor-inertia"), "{text}");
    assert!(
        text.contains("motor-rms-torque") && text.contains("FAIL"),
        "{text}"
    );
    assert!(text.contains("MISSING DATA"), "{text}");
    // A pair, as JSON: every check listed, with value, limit, margin, unit.
    // A row of uncertain identity is left out unless asked for.
    let out = exoforge(&["design", "--explain", "353297@pastebin+CSG-14-100"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("identity is uncertain"),
        "{}",
        stderr(&out)
    );
    let v = json(&[
        "design",
        "--allow-uncertain-identity",
        "--explain",
        "353297@pastebin+CSG-14-100",
    ]);
    let e = &v["metadata"]["explain"][0];
    assert_eq!(e["passed"], false);
    assert_eq!(e["checks"].as_array().unwrap().len(), 16);
    let failed: Vec<&str> = e["failed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert!(failed.contains(&"gear-repeated-peak-torque"), "{failed:?}");
}

#[test]
fn html_report_has_the_three_plots() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("report.html");
    let out = exoforge(&["design", "--report", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    let html = std::fs::read_to_string(&path).unwrap();
    for id in ["plot-torque", "plot-operating-points", "plot-mass-margin"] {
        let at = html
            .find(&format!("id=\"{id}\""))
            .unwrap_or_else(|| panic!("no #{id}"));
        let end = html[at..].find("</figure>").unwrap() + at;
        assert!(html[at..end].contains("<svg"), "#{id} has no SVG");
    }
    assert!(!html.contains("class=\"err\""), "a plot failed");
    assert!(
        !html.contains("<link") && !html.contains("src=\"http"),
        "not self-contained"
    );
    // Headless Chromium, where installed (CI installs it: tools/report_check/check.sh).
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/report_check/check.sh");
    let have_chromium = Command::new("sh")
        .args(["-c", "command -v chromium || command -v chromium-browser"])
        .output()
        .is_ok_and(|o| o.status.success());
    if have_chromium {
        let out = Command::new("bash")
            .arg(&script)
            .arg(&path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            stderr(&out)
        );
    } else if std::env::var_os("CI").is_some() {
        panic!("CI must install chromium (apt-get install -y chromium) for the report check");
    }
}

#[test]
fn kavalieros2022_side_by_side() {
    // The paper's tables scale from sex and stature, which Winter's subject lacks: refused.
    let out = exoforge(&["design", "--method", "kavalieros2022"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("[person]"), "{}", stderr(&out));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(
        &path,
        "[person]\nsex = \"male\"\nstature_m = 1.75\nmass_kg = 78.0\n",
    )
    .unwrap();
    let v = json(&[
        "design",
        "--method",
        "kavalieros2022",
        "--config",
        path.to_str().unwrap(),
    ]);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let peak = r["paper_peak_NmN"].as_f64().unwrap();
        let sd = r["paper_sd_NmN"].as_f64().unwrap();
        let req = r["paper_requirement_NmN"].as_f64().unwrap();
        assert!((peak + sd - req).abs() < 1e-9);
        assert!(r["dynamic_peak_torque_Nm"].as_f64().unwrap() > 0.0);
        assert!(r["dynamic_choice"].is_string());
    }
}

fn config_error(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("design.toml");
    std::fs::write(&path, text).unwrap();
    let out = exoforge(&["design", "--config", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{text}: {}", stderr(&out));
    stderr(&out)
}

#[test]
fn bad_input_is_a_clear_error_with_exit_2() {
    let e = config_error("[drive]\nsupply_voltage = 48\n");
    assert!(
        e.contains("unknown field `supply_voltage`") && e.contains("supply_voltage_V"),
        "{e}"
    );
    let e = config_error("[joints.hip]\nassistance_fraction = -0.5\n");
    assert!(
        e.contains("assistance_fraction = -0.5") && e.contains("0 to 1"),
        "{e}"
    );
    let e = config_error("[joints.shoulder]\nassistance_fraction = 1.0\n");
    assert!(
        e.contains("no joint 'shoulder'") && e.contains("hip, knee, ankle"),
        "{e}"
    );
    let e = config_error("[drive]\nrequired_life_L10_h = 0\n");
    assert!(e.contains("required_life_L10_h = 0"), "{e}");
    // An empty catalog.
    let dir = tempfile::tempdir().unwrap();
    let cat = dir.path().join("empty.sqlite");
    let out = Command::new(env!("CARGO_BIN_EXE_exoforge"))
        .args(["catalog", "reset", "--empty", "--yes", "--catalog"])
        .arg(&cat)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let out = exoforge(&["design", "--catalog", cat.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("no motors"), "{}", stderr(&out));
    // An unknown part for --explain.
    let out = exoforge(&["design", "--explain", "no-such-part"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("no such motor or gearbox"));
}

#[test]
fn the_example_config_runs_and_assistance_lowers_the_demand() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/examples/design.toml");
    let v = json(&["design", "--config", example.to_str().unwrap()]);
    assert_eq!(v["metadata"]["mass_feedback"]["verified"], true);
    let full = v["metadata"]["joints"][0]["requirements_without_actuators"]["peak_torque_Nm"]
        .as_f64()
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("assist.toml");
    std::fs::write(
        &path,
        "[joints.hip]\nassistance_fraction = 0.3\n[joints.knee]\nassistance_fraction = 1.0\n",
    )
    .unwrap();
    let v = json(&["design", "--config", path.to_str().unwrap()]);
    let hip = &v["metadata"]["joints"][0];
    let part = hip["requirements_without_actuators"]["peak_torque_Nm"]
        .as_f64()
        .unwrap();
    assert!(
        (part - 0.3 * full).abs() < 1e-6 * full,
        "{part} vs 0.3 × {full}"
    );
    assert_eq!(hip["assistance_fraction"], 0.3);
}

#[test]
fn a_part_added_to_the_catalog_is_a_design_candidate_without_extra_flags() {
    // One catalog for every command: `catalog add` writes the user catalog ($EXOFORGE_CATALOG
    // here), and `design` and `--explain` read it.
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("user.sqlite");
    let part = dir.path().join("part.toml");
    std::fs::write(
        &part,
        "part = \"ACME-FL-60\"\nkind = \"frameless\"\nmanufacturer = \"ACME\"\n\
         continuous_stall_torque_mNm = 800\npeak_torque_Nm = 2.4\nrotor_inertia_gcm2 = 250\n\
         mass_g = 420\nsource = \"test part\"\n",
    )
    .unwrap();
    let run = |args: &[&str]| exoforge_with_catalog(&db, args);
    let before = run(&["design", "--format", "json"]);
    assert!(before.status.success(), "{}", stderr(&before));
    let before: Value = serde_json::from_slice(&before.stdout).unwrap();
    let out = run(&[
        "catalog",
        "add",
        "--kind",
        "motor",
        "--from",
        part.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let after = run(&["design", "--format", "json"]);
    assert!(after.status.success(), "{}", stderr(&after));
    let after: Value = serde_json::from_slice(&after.stdout).unwrap();
    let gearboxes = after["notes"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|n| {
            let n = n.as_str()?;
            let rest = n.split(" motors, ").nth(1)?;
            rest.split(' ').next()?.parse::<u64>().ok()
        })
        .expect("catalog note with the gearbox count");
    for (b, a) in before["metadata"]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .zip(after["metadata"]["joints"].as_array().unwrap())
    {
        // The new motor is paired with every gearbox.
        assert_eq!(
            a["candidates"].as_u64().unwrap(),
            b["candidates"].as_u64().unwrap() + gearboxes
        );
    }
    let out = run(&["design", "--explain", "ACME-FL-60"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("ACME-FL-60"));
    // --bundled: the pristine rows, without the user's part.
    let out = run(&["design", "--bundled", "--explain", "ACME-FL-60"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

/// `--compare` of the chosen design itself reproduces the run's own figures (an identity: the
/// one pass with a fixed design's mass on the model is the loop's converged state), the paper's
/// design (EC 90 flat + 160:1 strain-wave) lists the checks it fails, and an unknown part is
/// exit 2 naming it.
#[test]
fn compare_checks_given_designs_beside_the_chosen_one() {
    let design = json(&["design"]);
    let chosen = design["metadata"]["joints"][0]["chosen"]["name"]
        .as_str()
        .unwrap()
        .replace(" + ", "+");
    let v = json(&[
        "design",
        "--compare",
        &chosen,
        "--compare",
        "323772@maxon-2006+CSG-20-160",
    ]);
    let comparisons = v["metadata"]["comparisons"].as_array().unwrap();
    assert_eq!(comparisons.len(), 2);
    for (k, joint) in design["metadata"]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let same = &comparisons[0]["joints"][k];
        if same["chosen"].as_str().map(|c| c.replace(" + ", "+")) == Some(chosen.clone()) {
            assert_eq!(same["passed"], true);
            let m = same["min_margin"].as_f64().unwrap();
            let m0 = same["chosen_min_margin"].as_f64().unwrap();
            assert!((m - m0).abs() < 1e-12, "{m} {m0}");
            let mass = joint["chosen"]["mass_kg"].as_f64().unwrap();
            assert!((same["mass_kg"].as_f64().unwrap() - mass).abs() < 1e-12);
        }
        let paper = &comparisons[1]["joints"][k];
        assert_eq!(paper["passed"], false);
        let failing: Vec<&str> = paper["failing"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["check"].as_str().unwrap())
            .collect();
        // 90 W EC 90 flat through 160:1: the reflected rotor inertia (J·N² ≈ 8.3 kg·m²) dwarfs
        // the limb's (not limited at the ankle: its cable goes slack in swing) and the motor is
        // too weak for the RMS torque.
        assert_eq!(
            failing.contains(&"rotor-inertia"),
            joint["joint"] != "ankle",
            "{failing:?}"
        );
        assert!(failing.contains(&"motor-rms-torque"), "{failing:?}");
    }
    let bad = exoforge(&["design", "--compare", "NO-SUCH-MOTOR+CSG-20-160"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("no motor 'NO-SUCH-MOTOR'"),
        "{}",
        stderr(&bad)
    );
}

/// `--sensitivity --report`: the grid has one cell per joint and wearer, each showing the
/// smallest margin of the table's row; `--compare` with `--report` is refused (it has no report).
#[test]
fn sensitivity_report_grid_shows_the_tables_margins() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sensitivity.html");
    let v = json(&[
        "design",
        "--sensitivity",
        "--report",
        path.to_str().unwrap(),
    ]);
    let rows = v["metadata"]["sensitivity"]["rows"].as_array().unwrap();
    // Winter's trial has measured GRF: five size variants × three joints, no cadence variants.
    assert_eq!(rows.len(), 15);
    let html = std::fs::read_to_string(&path).unwrap();
    assert_eq!(html.matches("class=\"cell\"").count(), rows.len());
    for r in rows {
        let m = r["min_margin"].as_f64().unwrap();
        assert!(html.contains(&format!("{m:+.3}")), "margin {m} in the grid");
    }
    let out = exoforge(&[
        "design",
        "--compare",
        "323772@maxon-2006+CSG-20-160",
        "--report",
        dir.path().join("c.html").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--report"));
    assert!(!dir.path().join("c.html").exists());
}

#[test]
fn ranking_by_price_with_two_currencies_is_refused_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("user.sqlite");
    let run = |args: &[&str]| exoforge_with_catalog(&db, args);
    // The bundled catalog prices in EUR only: ranking by price runs.
    let eur = run(&["design", "--rank-by", "price", "--format", "json"]);
    assert!(eur.status.success(), "{}", stderr(&eur));
    let out = run(&[
        "catalog",
        "edit",
        "HFUS-11-50",
        "--set",
        "price=300",
        "--set",
        "currency=USD",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let mixed = run(&["design", "--rank-by", "price"]);
    assert_eq!(mixed.status.code(), Some(2), "{}", stderr(&mixed));
    let msg = stderr(&mixed);
    assert!(
        msg.contains("EUR (20 parts) and USD (1 part)") && msg.contains("user.sqlite"),
        "{msg}"
    );
    // By mass the prices are not compared: it runs.
    assert!(run(&["design"]).status.success());
}
