//! One answer per question: the same person, exoskeleton and motion give the same joint torques
//! in `torques`, the requirements of `design`, the torques inside `hydraulic` and a one-person
//! `population` — to 1e-9 — for every bundled motion with measured ground reactions, two persons,
//! with and without the example exoskeleton (without its drives: the design replaces them).

mod common;
use common::{exoforge, repo, stderr};
use serde_json::Value;
use std::path::Path;

fn json(args: &[&str]) -> Value {
    let out = exoforge(args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-9 * b.abs().max(1.0),
        "{what}: {a} vs {b} (difference {:e})",
        a - b
    );
}

/// The example exoskeleton without its `[actuator.*]` tables (frames and payload only).
fn exo_without_drives(dir: &Path) -> String {
    let text = std::fs::read_to_string(repo("data/examples/exo_lower_limb.toml")).unwrap();
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.starts_with("[actuator.");
        }
        if !skipping {
            out += line;
            out.push('\n');
        }
    }
    let path = dir.join("exo_frame_only.toml");
    std::fs::write(&path, out).unwrap();
    path.display().to_string()
}

struct Person {
    sex: &'static str,
    stature: &'static str,
    mass: &'static str,
}

const PERSONS: [Person; 2] = [
    Person {
        sex: "male",
        stature: "1.80",
        mass: "80",
    },
    Person {
        sex: "female",
        stature: "1.65",
        mass: "60",
    },
];

const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

/// Per joint: (peak |τ|, time-weighted RMS τ) from a torques table, computed here from its
/// rows: sample i stands for t[i+1] − t[i], the last for the stride's end − t[last].
fn peak_and_rms(v: &Value) -> [(f64, f64); 3] {
    let rows = v["rows"].as_array().unwrap();
    let stride = &v["metadata"]["stride"];
    let end = stride["start_s"].as_f64().unwrap() + stride["duration_s"].as_f64().unwrap();
    let t: Vec<f64> = rows.iter().map(|r| r["time_s"].as_f64().unwrap()).collect();
    let w: Vec<f64> = (0..t.len())
        .map(|i| t.get(i + 1).copied().unwrap_or(end) - t[i])
        .collect();
    let total: f64 = w.iter().sum();
    JOINTS.map(|j| {
        let tau: Vec<f64> = rows
            .iter()
            .map(|r| r[format!("{j}_torque_Nm")].as_f64().unwrap())
            .collect();
        let peak = tau.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let rms = (tau.iter().zip(&w).map(|(x, w)| w * x * x).sum::<f64>() / total).sqrt();
        (peak, rms)
    })
}

#[test]
fn every_front_end_gives_the_same_torques() {
    let dir = tempfile::tempdir().unwrap();
    let frame_only = exo_without_drives(dir.path());
    let example = repo("data/examples/exo_lower_limb.toml")
        .display()
        .to_string();
    for motion in ["winter-walking", "running"] {
        for (pi, p) in PERSONS.iter().enumerate() {
            let person = [
                "--sex",
                p.sex,
                "--stature-m",
                p.stature,
                "--mass-kg",
                p.mass,
            ];
            // The design of this person on this motion (example exoskeleton: its drives are
            // replaced, so "without actuators" is the frame-only exoskeleton).
            let config = dir.path().join(format!("design_{motion}_{pi}.toml"));
            std::fs::write(
                &config,
                format!(
                    "motion = \"{motion}\"\nexoskeleton = \"{example}\"\n[person]\nsex = \"{}\"\nstature_m = {}\nmass_kg = {}\n",
                    p.sex, p.stature, p.mass
                ),
            )
            .unwrap();
            let design = json(&[
                "design",
                "--config",
                config.to_str().unwrap(),
                "--format",
                "json",
            ]);
            for exo in [None, Some(frame_only.as_str())] {
                let what = format!(
                    "{motion}, {} {} m {} kg, exo {exo:?}",
                    p.sex, p.stature, p.mass
                );
                let mut args = vec!["torques", "--motion", motion, "--format", "json"];
                args.extend(person);
                if let Some(e) = exo {
                    args.extend(["--exo", e]);
                }
                let torques = json(&args);
                let reference = peak_and_rms(&torques);
                // design: the requirement with or without the exoskeleton's frame.
                let key = if exo.is_some() {
                    "requirements_without_actuators"
                } else {
                    "requirements_without_exoskeleton"
                };
                for j in design["metadata"]["joints"].as_array().unwrap() {
                    let k = JOINTS.iter().position(|n| *n == j["joint"]).unwrap();
                    let req = &j[key];
                    // The drive's share of the joint torque (the example's ankle: 0.3).
                    let share = j["assistance_fraction"].as_f64().unwrap()
                        * j["safety_factor"].as_f64().unwrap();
                    close(
                        req["peak_torque_Nm"].as_f64().unwrap(),
                        share * reference[k].0,
                        &format!("{what}: design {} peak", JOINTS[k]),
                    );
                    close(
                        req["rms_torque_Nm"].as_f64().unwrap(),
                        share * reference[k].1,
                        &format!("{what}: design {} RMS", JOINTS[k]),
                    );
                }
                // hydraulic: its per-sample joint torques.
                let mut args = vec![
                    "hydraulic",
                    "--series",
                    "--motion",
                    motion,
                    "--format",
                    "json",
                ];
                args.extend(person);
                if let Some(e) = exo {
                    args.extend(["--exo", e]);
                }
                let hydraulic = json(&args);
                let rows_h = hydraulic["rows"].as_array().unwrap();
                let rows_t = torques["rows"].as_array().unwrap();
                assert_eq!(rows_h.len(), rows_t.len(), "{what}");
                for (rh, rt) in rows_h.iter().zip(rows_t) {
                    for j in JOINTS {
                        close(
                            rh[format!("{j}_torque_Nm")].as_f64().unwrap(),
                            rt[format!("{j}_torque_Nm")].as_f64().unwrap(),
                            &format!("{what}: hydraulic {j}"),
                        );
                    }
                }
                // population of one.
                let subjects = dir.path().join(format!("one_{pi}.csv"));
                std::fs::write(
                    &subjects,
                    format!(
                        "sex,stature_m,body_mass_kg\n{},{},{}\n",
                        p.sex, p.stature, p.mass
                    ),
                )
                .unwrap();
                let mut args = vec![
                    "population",
                    "--subjects",
                    subjects.to_str().unwrap(),
                    "--motion",
                    motion,
                    "--format",
                    "json",
                ];
                if let Some(e) = exo {
                    args.extend(["--exo", e]);
                }
                let pop = json(&args);
                let stats = &pop["metadata"]["statistics"]["all"];
                for (k, j) in JOINTS.iter().enumerate() {
                    close(
                        stats["mean"][format!("{j}_peak_torque_Nm")]
                            .as_f64()
                            .unwrap(),
                        reference[k].0,
                        &format!("{what}: population {j} peak"),
                    );
                    close(
                        stats["mean"][format!("{j}_rms_torque_Nm")]
                            .as_f64()
                            .unwrap(),
                        reference[k].1,
                        &format!("{what}: population {j} RMS"),
                    );
                }
            }
        }
    }
}
