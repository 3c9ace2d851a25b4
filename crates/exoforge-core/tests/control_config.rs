//! Scenario files: the bundled examples build and run (Table V metrics guarded against
//! regression), and bad input is refused with the key, the value and what is allowed.

use exoforge_core::control::config::ControlConfig;
use exoforge_core::control::ident::{prbs_experiment, BandwidthResult};
use exoforge_core::control::ControlError;

fn text(name: &str) -> String {
    let path = format!("{}/../../data/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

fn config(name: &str) -> ControlConfig {
    toml::from_str(&text(name)).unwrap()
}

#[test]
fn virtual_stiffness_above_the_spring_is_refused_unless_forced() {
    let mut cfg = config("control_limpact_upper_limb.toml");
    cfg.joints
        .get_mut("shoulder_flexion")
        .unwrap()
        .stiffness_nm_per_rad = 180.0;
    let err = cfg.build(false).unwrap_err();
    assert!(matches!(err, ControlError::Passivity { .. }), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("shoulder_flexion")
            && msg.contains("K = 180")
            && msg.contains("k = 175")
            && msg.contains("passive"),
        "{msg}"
    );
    let scenario = cfg.build(true).unwrap();
    assert!(scenario.notes.iter().any(|n| n.contains("not passive")));
    cfg.control.allow_nonpassive_gains = true;
    assert!(cfg.build(false).is_ok());
}

#[test]
fn sample_rate_below_twice_the_valve_bandwidth_is_refused() {
    let mut cfg = config("control_limpact_upper_limb.toml");
    cfg.control.rate_hz = 500.0;
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("500 Hz") && msg.contains("300 Hz") && msg.contains("600"),
        "{msg}"
    );
}

#[test]
fn unknown_joint_actuator_and_key_names_are_refused_with_the_known_ones() {
    let t =
        text("control_limpact_upper_limb.toml").replace("[joint.elbow_flexion]", "[joint.elbow]");
    let cfg: ControlConfig = toml::from_str(&t).unwrap();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("'elbow'")
            && msg
                .contains("shoulder_abduction, shoulder_flexion, shoulder_rotation, elbow_flexion"),
        "{msg}"
    );
    // A dependent joint cannot be actuated.
    let t = text("control_limpact_upper_limb.toml")
        .replace("[joint.elbow_flexion]", "[joint.flexion_crank_joint]");
    let msg = toml::from_str::<ControlConfig>(&t)
        .unwrap()
        .build(false)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("declared dependent"), "{msg}");
    let mut cfg = config("control_limpact_upper_limb.toml");
    cfg.joints.get_mut("elbow_flexion").unwrap().actuator = "limpact".into();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("'limpact'") && msg.contains("limpact_motor"),
        "{msg}"
    );
    // Unknown keys, and keys of another actuator kind.
    let t = text("control_limpact_upper_limb.toml").replacen(
        "\ndelay_s = 0.000635 ",
        "\ndelay_ms = 1.17 ",
        1,
    );
    let msg = toml::from_str::<ControlConfig>(&t).unwrap_err().to_string();
    assert!(msg.contains("delay_ms"), "{msg}");
    let t = text("control_limpact_upper_limb.toml").replacen(
        "\ndelay_s = 0.000635 ",
        "\ngear_ratio = 100\ndelay_s = 0.000635 ",
        1,
    );
    let msg = toml::from_str::<ControlConfig>(&t)
        .unwrap()
        .build(false)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("gear_ratio"), "{msg}");
    // Bad numbers name their key.
    let mut cfg = config("control_limpact_upper_limb.toml");
    cfg.actuators.get_mut("limpact_motor").unwrap().volume_m3 = Some(-1.0);
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("actuator.limpact_motor.volume_m3") && msg.contains("-1"),
        "{msg}"
    );
    let mut cfg = config("control_limpact_upper_limb.toml");
    cfg.experiments[0].amplitude_rad.insert("wrist".into(), 0.3);
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(msg.contains("'wrist'"), "{msg}");
}

#[test]
fn bundled_upper_limb_example_runs_slow_and_fast_cycloids_with_table_v_metrics() {
    // Table V's "Sim" condition: no arm, no added mass or damping, the plant fitted to
    // Table III; both runs complete without a safety stop (the no-arm model with the 12 ms
    // dead time tripped at 8.6 s). Within 30 % of the paper: slow J2–J4, fast J2 and J4; J1
    // (both) and J3 (fast) track better than the paper's model (docs/control.md §5.2).
    let within_30_pct = [[false, true, true, true], [false, true, false, true]];
    let scenario = config("control_limpact_upper_limb.toml")
        .build(false)
        .unwrap();
    for (i, name, tracking_mrad, paper) in [
        (0, "slow", [10.0, 10.1, 2.40, 3.25], [22.0, 10.0, 3.0, 3.0]),
        (1, "fast", [18.5, 42.8, 9.0, 18.9], [33.0, 56.0, 20.0, 22.0]),
    ] {
        let run = scenario.run_experiment(i, 1).unwrap();
        assert_eq!(run.name, name);
        assert!(run.outcome.trip.is_none(), "{:?}", run.outcome.trip);
        println!("{name}:");
        for (m, want) in run.metrics.iter().zip(tracking_mrad) {
            println!(
                "  {:<18} tracking {:6.1} mrad  overshoot {:+5.1} %  static {:5.2} mrad  settling {:>8}  coupling {:5.1} mrad from {}",
                m.joint,
                1e3 * m.tracking_error_rad,
                m.overshoot_pct,
                1e3 * m.static_error_rad,
                m.settling_time_s.map_or("N.A.".into(), |s| format!("{:.0} ms", 1e3 * s)),
                1e3 * m.coupling_error_rad.unwrap(),
                m.coupling_from.as_deref().unwrap()
            );
            // Regression guard (±10 %) on the values documented in docs/control.md.
            let got = 1e3 * m.tracking_error_rad;
            let p = paper[run.metrics.iter().position(|x| x.joint == m.joint).unwrap()];
            println!("    paper Sim {p} mrad: {:+.0} %", 100.0 * (got / p - 1.0));
            let j = run.metrics.iter().position(|x| x.joint == m.joint).unwrap();
            assert_eq!(
                (got / p - 1.0).abs() < 0.3,
                within_30_pct[i][j],
                "{name} {}",
                m.joint
            );
            assert!(
                (got - want).abs() < 0.1 * want,
                "{name} {}: {got} vs {want}",
                m.joint
            );
            assert!(m.static_error_rad < 5e-3);
        }
    }
}

#[test]
fn bundled_knee_example_tracks_slowly_and_trips_the_torque_limit_when_fast() {
    let scenario = config("control_knee_lower_limb.toml").build(false).unwrap();
    let slow = scenario.run_experiment(0, 1).unwrap();
    assert!(slow.outcome.trip.is_none());
    let m = &slow.metrics[0];
    assert!(
        m.tracking_error_rad < 0.1 && m.static_error_rad < 1e-3,
        "{m:?}"
    );
    // 1.1 rad in 0.8 s: peak acceleration 2π·1.1/0.8² = 10.8 rad/s² on ≈ 8.1 kg·m² (the
    // reflected rotor inertia 7.8 kg·m²) needs ≈ 88 N·m, above the 55 N·m limit.
    let fast = scenario.run_experiment(1, 1).unwrap();
    let trip = fast.outcome.trip.unwrap();
    assert_eq!(trip.joint.as_deref(), Some("knee"));
    assert!(trip.to_string().contains("torque limit"), "{trip}");
}

/// The knee example with a spring between a 100:1 gear and the joint and a torque loop.
fn electric_sea_knee(
    gain: f64,
    ti: f64,
    t: f64,
    alpha: f64,
    spring: f64,
    k: f64,
    d: f64,
) -> ControlConfig {
    let text = text("control_knee_lower_limb.toml")
        .replace(
            "kind = \"stiff\"\ngear_ratio = 160",
            &format!("kind = \"electric_sea\"\ngear_ratio = 100\nspring_stiffness_Nm_per_rad = {spring}\ndeflection_encoder_counts_per_rev = 524288"),
        )
        .replace(
            "[joint.knee]",
            &format!("[actuator.ec90_160.torque_controller]\ngain_per_Nm = {gain}\nlag_time_constant_s = {ti}\nlead_time_constant_s = {t}\nlead_alpha = {alpha}\nsmith_predictor = false\n\n[joint.knee]"),
        )
        .replace("stiffness_Nm_per_rad = 400", &format!("stiffness_Nm_per_rad = {k}"))
        .replace("damping_Nms_per_rad = 60", &format!("damping_Nms_per_rad = {d}"));
    toml::from_str(&text).unwrap()
}

#[test]
fn electric_sea_torque_loop_on_the_bench_matches_its_discrete_closed_loop() {
    // Spring 1500 N·m/rad behind a 100:1 gear (J = 3.06 kg·m²), no Coulomb friction and no
    // quantisation so that the plant is linear; a 1 ms dead time. Identified by PRBS against
    // T(z) = C(z)P(z)z⁻ᵈ / (1 + C(z)P(z)z⁻ᵈ) computed from the ZOH model and eq. 12.
    let mut cfg = electric_sea_knee(3.0, 0.05, 0.1, 0.2, 1500.0, 300.0, 40.0);
    let a = cfg.actuators.get_mut("ec90_160").unwrap();
    a.coulomb_friction_nm = Some(0.0);
    a.deflection_encoder_counts_per_rev = 0.0;
    let scenario = cfg.build(false).unwrap();
    let joint = &scenario.simulator.joints()[0];
    let plan = scenario.bandwidth.as_ref().unwrap();
    let mut bench = scenario.torque_bench(0, 0.0).unwrap();
    let r = prbs_experiment(&mut bench, 5.0, &plan.settings).unwrap();
    let fs = 1000.0;
    let plant = joint.actuator.blocked_linear_model().zoh(1.0 / fs);
    let controller = joint.torque_loop.as_ref().unwrap().controller();
    let mut worst: f64 = 0.0;
    for f in [0.5, 2.0, 5.0, 10.0, 20.0, 50.0] {
        let z1 = nalgebra::Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * f / fs);
        let l = controller.response(f, fs) * plant.response(f) * z1;
        let t = l / (nalgebra::Complex::from(1.0) + l);
        let k = r.frequency_hz.partition_point(|x| *x < f);
        let (fk, gk) = (r.frequency_hz[k], r.gain[k]);
        let zk = nalgebra::Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * fk / fs);
        let lk = controller.response(fk, fs) * plant.response(fk) * zk;
        let tk = (lk / (nalgebra::Complex::from(1.0) + lk)).norm();
        worst = worst.max((gk - tk).abs() / tk);
        assert!(t.norm().is_finite());
    }
    println!("electric SEA bench: worst gain error vs the discrete closed loop {worst:.2e}");
    assert!(worst < 0.02, "{worst}");
    let b = BandwidthResult::from_response(5.0, r);
    assert!(
        b.bandwidth_3db_hz.unwrap() > 5.0,
        "{:?}",
        b.bandwidth_3db_hz
    );
}
