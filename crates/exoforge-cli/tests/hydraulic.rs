//! `exoforge hydraulic` end to end: peak piston velocities with the bundled layout against the
//! orders of magnitude of Glowinski et al. 2020 (sec. 3), series output, sizing and bad input.

mod common;
use common::{exoforge, repo, stderr};
use std::io::Write;
use std::process::Output;

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

/// Per-joint rows of the summary, keyed by joint name.
fn row<'a>(v: &'a serde_json::Value, joint: &str) -> &'a serde_json::Value {
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["joint"] == joint)
        .unwrap_or_else(|| panic!("no row for {joint}"))
}

fn num(r: &serde_json::Value, key: &str) -> f64 {
    r[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key}: {}", r[key]))
}

fn geometry(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f
}

#[test]
fn peak_velocities_are_of_the_papers_order() {
    // Paper (sec. 3, fig. 8): knee 0.3 m/s walking, 0.4 m/s running; hip 0.12 / 0.09 m/s.
    let mut peaks = Vec::new();
    for motion in ["winter-walking", "running"] {
        let v = json(&exoforge(&[
            "hydraulic",
            "--motion",
            motion,
            "--format",
            "json",
        ]));
        let p: Vec<f64> = ["hip", "knee", "ankle"]
            .iter()
            .map(|j| num(row(&v, j), "peak_velocity_mps"))
            .collect();
        eprintln!(
            "{motion}: peak piston velocity hip {:.3}, knee {:.3}, ankle {:.3} m/s",
            p[0], p[1], p[2]
        );
        assert!(
            p[1] > p[0] && p[1] > p[2],
            "{motion}: the knee is the fastest: {p:?}"
        );
        peaks.push(p);
    }
    let (walk, run) = (&peaks[0], &peaks[1]);
    assert!((0.2..0.6).contains(&walk[1]), "knee walking {}", walk[1]);
    assert!((0.05..0.25).contains(&walk[0]), "hip walking {}", walk[0]);
    // The bundled running trial is ≈ 2.7 m/s (faster than the paper's subjects): same order,
    // faster than walking.
    assert!(run[1] > walk[1] && run[1] < 1.5, "knee running {}", run[1]);
}

#[test]
fn summary_sizes_the_bore_to_the_supply_pressure() {
    let v = json(&exoforge(&[
        "hydraulic",
        "--motion",
        "winter-walking",
        "--pressure-MPa",
        "10",
        "--format",
        "json",
    ]));
    for j in ["hip", "knee", "ankle"] {
        let r = row(&v, j);
        // Continuous sizing: the peak required pressure equals the supply (the bore from the
        // forces) or is below it (the bore from the rod that Euler buckling needs).
        let p = num(r, "peak_pressure_MPa");
        let buckling_bound = r["checks"].as_str().unwrap().contains("rod buckling ok");
        assert!(
            (p - 10.0).abs() < 1e-6 || (p < 10.0 && buckling_bound),
            "{j}: {r}"
        );
        assert!((num(r, "rod_mm") - 0.5 * num(r, "bore_mm")).abs() < 1e-9);
        assert!(num(r, "stroke_motion_mm") <= num(r, "stroke_rom_mm") + 1e-9);
        assert!(
            (num(r, "max_length_mm") - num(r, "min_length_mm") - num(r, "stroke_motion_mm")).abs()
                < 1e-9
        );
        assert!(num(r, "peak_flow_Lpmin") > 0.0 && num(r, "peak_power_W") > 0.0);
    }
    let v20 = json(&exoforge(&[
        "hydraulic",
        "--motion",
        "winter-walking",
        "--pressure-MPa",
        "20",
        "--format",
        "json",
    ]));
    // Twice the pressure: the force bore ÷ √2, unless the rod for buckling (the same at both
    // pressures: same push, same length) then sets it, at a pressure below the supply.
    for j in ["hip", "knee", "ankle"] {
        let (b10, b20) = (num(row(&v, j), "bore_mm"), num(row(&v20, j), "bore_mm"));
        let p20 = num(row(&v20, j), "peak_pressure_MPa");
        if (num(row(&v, j), "peak_pressure_MPa") - 10.0).abs() < 1e-6 {
            assert!(b20 >= b10 / 2f64.sqrt() - 1e-9, "{j}: {b10} {b20}");
            assert!(
                (b10 / b20 - 2f64.sqrt()).abs() < 1e-9 || p20 < 20.0 - 1e-6,
                "{j}: {b10} {b20} {p20}"
            );
        } else {
            // Buckling-bound at 10 MPa: the same rod at 20 MPa.
            assert!((b10 - b20).abs() < 1e-9, "{j}: {b10} {b20}");
        }
    }
}

#[test]
fn series_rate_matches_the_length_derivative() {
    let o = exoforge(&[
        "hydraulic",
        "--motion",
        "winter-walking",
        "--series",
        "--format",
        "json",
    ]);
    let v = json(&o);
    let rows = v["rows"].as_array().unwrap();
    assert!(rows.len() > 50);
    for c in [
        "knee_length_mm",
        "knee_velocity_mps",
        "knee_moment_arm_mm",
        "knee_pressure_MPa",
        "knee_flow_Lpmin",
    ] {
        assert!(rows[0][c].is_number(), "{c}");
    }
    // Central differences of L against L̇ (the motion is smooth; loose tolerance).
    let mut worst: f64 = 0.0;
    for w in rows.windows(3) {
        let dt = w[2]["time_s"].as_f64().unwrap() - w[0]["time_s"].as_f64().unwrap();
        let dl = (w[2]["knee_length_mm"].as_f64().unwrap()
            - w[0]["knee_length_mm"].as_f64().unwrap())
            / 1000.0;
        worst = worst.max((dl / dt - w[1]["knee_velocity_mps"].as_f64().unwrap()).abs());
    }
    assert!(worst < 0.05, "worst |ΔL/Δt − L̇| = {worst} m/s");
    // The continuously sized cylinder can deliver every sample's torque in its direction.
    for j in ["hip", "knee", "ankle"] {
        for r in rows {
            let t = r[format!("{j}_torque_Nm")].as_f64().unwrap();
            let key = if t >= 0.0 {
                "max_flexion_torque_Nm"
            } else {
                "max_extension_torque_Nm"
            };
            let cap = r[format!("{j}_{key}")].as_f64().unwrap();
            assert!(
                cap >= t.abs() * (1.0 - 1e-9),
                "{j}: capacity {cap} < |τ| {}",
                t.abs()
            );
        }
    }
}

#[test]
fn example_geometry_runs_with_a_rotary_motor() {
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        repo("data/examples/hydraulic_leg.toml").to_str().unwrap(),
        "--format",
        "json",
    ]));
    let knee = row(&v, "knee");
    assert_eq!(knee["size_source"], "given");
    assert!((num(knee, "bore_mm") - 20.0).abs() < 1e-12);
    let text = std::fs::read_to_string(repo("data/examples/hydraulic_leg.toml")).unwrap()
        + "\n[[rotary]]\njoint = \"hip\"\n";
    let g = geometry(&text);
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        g.path().to_str().unwrap(),
        "--format",
        "json",
    ]));
    let hip = row(&v, "hip");
    assert_eq!(hip["actuator"], "rotary");
    // Winter's hip peak ≈ 59 N·m > LIMPACT's 50 N·m at 8 MPa less 10 % loss: continuous sizing.
    let d = num(hip, "displacement_cm3_per_rad");
    assert!(
        (d - num(hip, "peak_torque_Nm") / (8e6 * 0.9) * 1e6).abs() < 1e-9,
        "{d}"
    );
}

fn fails_with(args: &[&str], needle: &str) {
    let o = exoforge(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "args {args:?}: stderr {}",
        stderr(&o)
    );
    assert!(
        stderr(&o).contains(needle),
        "expected '{needle}' in: {}",
        stderr(&o)
    );
}

#[test]
fn bad_input_exits_2_with_a_clear_message() {
    fails_with(&["hydraulic", "--pressure-MPa", "0"], "pressure_Pa = 0");
    fails_with(
        &["hydraulic", "--pressure-MPa=-3"],
        "must be finite and > 0",
    );
    let g = geometry("[[cylinder]]\njoint = \"knee\"\nbore_mm = 10.0\nrod_mm = 10.0\n");
    fails_with(
        &["hydraulic", "--geometry", g.path().to_str().unwrap()],
        "smaller than the bore",
    );
    let g = geometry(
        "[[cylinder]]\njoint = \"knee\"\nbase_segment = \"tail\"\nbase_point_m = [0.0, -0.1]\nrod_segment = \"shank\"\nrod_point_m = [-0.04, -0.05]\n",
    );
    fails_with(
        &["hydraulic", "--geometry", g.path().to_str().unwrap()],
        "segment 'tail' is not in the chain",
    );
    // Coincident attachment points (both at the hip centre): zero length.
    let g = geometry(
        "[[cylinder]]\njoint = \"hip\"\nbase_segment = \"pelvis\"\nbase_point_m = [0.0, 0.0]\nrod_segment = \"thigh\"\nrod_point_m = [0.0, 0.0]\n",
    );
    fails_with(
        &["hydraulic", "--geometry", g.path().to_str().unwrap()],
        "zero or negative length",
    );
    // Stroke + dead length longer than the pins' shortest distance: the design fails its fit
    // check (a result about the design, not a bad input).
    let g = geometry("[[cylinder]]\njoint = \"knee\"\nstroke_mm = 150.0\ndead_length_mm = 80.0\n");
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        g.path().to_str().unwrap(),
        "--format",
        "json",
    ]));
    let checks = row(&v, "knee")["checks"].as_str().unwrap().to_string();
    assert!(
        checks.contains("FAIL") && checks.contains("negative length"),
        "{checks}"
    );
    let g = geometry("bore_m = 0.02\n");
    fails_with(
        &["hydraulic", "--geometry", g.path().to_str().unwrap()],
        "unknown field",
    );
}

#[test]
fn design_with_hydraulic_actuation_plots_length_velocity_pressure() {
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("report.html");
    let o = exoforge(&[
        "design",
        "--actuation",
        "hydraulic",
        "--quiet",
        "--report",
        html.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v = json(&o);
    let rows = v["rows"].as_array().unwrap();
    assert!(!rows.is_empty());
    for r in rows {
        assert!(
            num(r, "bore_mm") > 0.0 && num(r, "peak_velocity_mps") > 0.0,
            "{r}"
        );
    }
    let text = std::fs::read_to_string(&html).unwrap();
    for id in ["plot-length", "plot-velocity", "plot-pressure"] {
        assert!(text.contains(id), "{id}");
    }
    assert_eq!(text.matches("<svg").count(), 3);
    // The practitioner's summary: in the JSON (both legs: twice each joint's supply energy) and
    // in the report.
    let s = &v["metadata"]["summary"];
    let per_joint: f64 = s["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["supply_energy_j"].as_f64().unwrap())
        .sum();
    let total = s["supply_energy_per_stride_j"].as_f64().unwrap();
    assert!(
        (total - 2.0 * per_joint).abs() < 1e-9 * total,
        "{total} {per_joint}"
    );
    assert!(s["accumulator_volume_m3"].as_f64().unwrap() > 0.0);
    assert!(text.contains("id=\"practitioner\"") && text.contains("accumulator"));
    fails_with(
        &["design", "--quiet", "--pressure-MPa", "8"],
        "go with --actuation hydraulic",
    );
    fails_with(
        &[
            "design",
            "--quiet",
            "--actuation",
            "hydraulic",
            "--pressure-MPa",
            "0",
        ],
        "pressure_Pa = 0",
    );
}

#[test]
fn catalog_cylinders_are_chosen_when_they_deliver() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("cylinders.csv");
    std::fs::write(
        &csv,
        "part,part_number,manufacturer,series,bore_mm,rod_mm,stroke_mm,retracted_length_mm,max_pressure_MPa,mass_kg,price,currency,source,notes\n\
         T16,,Test,,16,8,150,,16,0.3,,,test,\n\
         T25,,Test,,25,12,150,,16,0.5,,,test,\n\
         T40,,Test,,40,20,150,,16,0.9,,,test,\n",
    )
    .unwrap();
    let db = dir.path().join("cat.sqlite");
    let o = exoforge(&[
        "catalog",
        "import",
        "--catalog",
        db.to_str().unwrap(),
        "--kind",
        "cylinder",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&exoforge(&[
        "hydraulic",
        "--catalog",
        db.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let continuous = json(&exoforge(&["hydraulic", "--format", "json"]));
    for j in ["hip", "knee", "ankle"] {
        let r = row(&v, j);
        let src = r["size_source"].as_str().unwrap();
        assert!(src.starts_with("catalog: T"), "{j}: {src}");
        // The smallest catalog bore at or above the continuous minimum.
        let need = num(row(&continuous, j), "bore_mm");
        let bore = num(r, "bore_mm");
        let smallest = [16.0, 25.0, 40.0].into_iter().find(|b| *b >= need).unwrap();
        assert_eq!(bore, smallest, "{j}: need {need} mm");
        assert!(num(r, "peak_pressure_MPa") <= 8.0 + 1e-9);
    }
}

/// Issue 12: the example knee cylinder (100 mm stroke, 155 mm retracted, 50 mm dead length)
/// over the knee's full 0–110° range needs 108.7 mm of stroke and a shorter body: both checks
/// fail (over the walking motion alone it fits, which is what used to be checked).
#[test]
fn a_stroke_shorter_than_the_range_of_motion_fails() {
    let text = std::fs::read_to_string(repo("data/examples/hydraulic_leg.toml"))
        .unwrap()
        .replace("knee = [0.0, 75.0]", "knee = [0.0, 110.0]")
        .replace("retracted_length_mm = 150.0", "retracted_length_mm = 155.0");
    let g = geometry(&text);
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        g.path().to_str().unwrap(),
        "--format",
        "json",
    ]));
    let knee = row(&v, "knee");
    assert!((num(knee, "stroke_rom_mm") - 108.65).abs() < 0.05, "{knee}");
    assert!(num(knee, "stroke_motion_mm") < 100.0);
    let checks = knee["checks"].as_str().unwrap();
    assert!(checks.contains("FAIL stroke does not fit"), "{checks}");
    assert!(checks.contains("negative length"), "{checks}");
    // The bundled example (knee stop at 75°, 150 mm retracted) fits.
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        repo("data/examples/hydraulic_leg.toml").to_str().unwrap(),
        "--format",
        "json",
    ]));
    let checks = row(&v, "knee")["checks"].as_str().unwrap().to_string();
    assert!(
        checks.contains("stroke fits") && !checks.contains("FAIL"),
        "{checks}"
    );
}

/// Every sized rod carries its peak push force without buckling (Euler, pinned–pinned, S = 3.5),
/// and a rod that is too slender fails the check.
#[test]
fn rods_are_checked_and_sized_against_euler_buckling() {
    let admissible = |checks: &str| -> (f64, f64) {
        let s = checks.split("push ").nth(1).unwrap();
        let push: f64 = s.split(" N").next().unwrap().parse().unwrap();
        let rest = s.split(" N ").nth(1).unwrap();
        let limit: f64 = rest
            .trim_start_matches(|c: char| !c.is_ascii_digit())
            .split(" N")
            .next()
            .unwrap()
            .parse()
            .unwrap();
        (push, limit)
    };
    let v = json(&exoforge(&["hydraulic", "--format", "json"]));
    for j in ["hip", "knee", "ankle"] {
        let checks = row(&v, j)["checks"].as_str().unwrap().to_string();
        assert!(checks.contains("rod buckling ok"), "{j}: {checks}");
        let (push, limit) = admissible(&checks);
        assert!(push <= limit, "{j}: {checks}");
    }
    // A 4 mm rod on the knee: I = π·0.004⁴/64 = 1.2566e-11 m⁴ over ≈ 0.25 m: ≈ 120 N admissible.
    let text = std::fs::read_to_string(repo("data/examples/hydraulic_leg.toml"))
        .unwrap()
        .replace("rod_mm = 10.0", "rod_mm = 4.0");
    let g = geometry(&text);
    let v = json(&exoforge(&[
        "hydraulic",
        "--geometry",
        g.path().to_str().unwrap(),
        "--format",
        "json",
    ]));
    let checks = row(&v, "knee")["checks"].as_str().unwrap().to_string();
    assert!(checks.contains("FAIL rod buckling"), "{checks}");
    let (_, limit) = admissible(checks.split("FAIL rod buckling").nth(1).unwrap());
    let expected = std::f64::consts::PI.powi(2) * 210e9 * std::f64::consts::PI * 0.004f64.powi(4)
        / 64.0
        / (0.25f64.powi(2) * 3.5);
    assert!(
        (limit / expected - 1.0).abs() < 0.01,
        "{limit} vs {expected}"
    );
}
