//! Issue 17, items 1–3 and the control part of 7: each reproducer (a bundled example with one
//! value changed) is refused with an error naming the input and its range — no panic (index
//! out of bounds in the delay buffer), no allocation abort, no hour-long run, no NaN.

use exoforge_core::control::config::ControlConfig;
use std::time::Instant;

fn text(name: &str) -> String {
    let path = format!("{}/../../data/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

/// The example with the first line starting with `key =` given `value`; the build's error.
fn refused(file: &str, key: &str, value: &str) -> String {
    let t = text(file);
    let start = t
        .find(&format!("\n{key} = "))
        .unwrap_or_else(|| panic!("{file}: no key {key}"))
        + 1;
    let end = start + t[start..].find('\n').unwrap();
    let edited = format!("{}{key} = {value}{}", &t[..start], &t[end..]);
    let cfg: ControlConfig = toml::from_str(&edited).unwrap();
    let t0 = Instant::now();
    let result = cfg.build(false);
    assert!(
        t0.elapsed().as_secs_f64() < 5.0,
        "{key} = {value}: slow build"
    );
    match result {
        Err(e) => e.to_string(),
        Ok(s) => {
            // Whatever builds must run without a NaN in its metrics, or be refused when run.
            let mut msgs = String::new();
            for i in 0..s.experiments.len() {
                match s.run_experiment(i, 1) {
                    Err(e) => msgs += &e.to_string(),
                    Ok(run) => {
                        for m in &run.metrics {
                            assert!(m.tracking_error_rad.is_finite(), "{key} = {value}: NaN");
                        }
                    }
                }
            }
            assert!(!msgs.is_empty(), "{key} = {value} was accepted");
            msgs
        }
    }
}

const LIMPACT: &str = "control_limpact_upper_limb.toml";
const KNEE: &str = "control_knee_lower_limb.toml";

#[test]
fn item_1_huge_rates_delays_and_stiffness_are_range_errors_not_index_panics() {
    for (key, value, names) in [
        ("rate_Hz", "1e308", "control.rate_Hz"),
        ("delay_s", "1e308", "actuator.limpact_motor.delay_s"),
        (
            "spring_stiffness_Nm_per_rad",
            "1e308",
            "actuator.limpact_motor.spring_stiffness_Nm_per_rad",
        ),
    ] {
        let msg = refused(LIMPACT, key, value);
        assert!(msg.contains(names) && msg.contains("to"), "{key}: {msg}");
        // Compact numbers, not a 309-digit decimal.
        assert!(msg.len() < 400, "{msg}");
    }
    let msg = refused(KNEE, "rate_Hz", "1e308");
    assert!(msg.contains("control.rate_Hz"), "{msg}");
}

#[test]
fn item_2_unbounded_durations_rates_and_sizes_are_refused_before_allocating() {
    for (key, value) in [
        ("rate_Hz", "1e9"),
        ("delay_s", "1e9"),
        ("estimated_delay_s", "1e9"),
        ("settle_s", "1e9"),
        ("hold_s", "1e9"),
        ("valve_damping_ratio", "1e9"),
        ("displacement_m3_per_rad", "1e9"),
    ] {
        let msg = refused(LIMPACT, key, value);
        assert!(msg.contains(key), "{key}: {msg}");
    }
    let t = text(LIMPACT).replace(
        "shoulder_abduction = 1.0, shoulder_flexion = 1.0",
        "shoulder_abduction = 1e5, shoulder_flexion = 1.0",
    );
    let cfg: ControlConfig = toml::from_str(&t).unwrap();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(msg.contains("ramp_period_s.shoulder_abduction"), "{msg}");
}

#[test]
fn item_3_stiff_configurations_are_refused_with_the_inputs_that_make_them_stiff() {
    for (file, key, value) in [
        (LIMPACT, "spring_stiffness_Nm_per_rad", "1e9"),
        (LIMPACT, "bulk_modulus_Pa", "1e308"),
        (LIMPACT, "valve_rated_flow_m3_per_s", "1e308"),
        (LIMPACT, "displacement_m3_per_rad", "1e308"),
        (LIMPACT, "settle_s", "1e308"),
        (KNEE, "current_loop_bandwidth_Hz", "4294967296"),
        (KNEE, "viscous_friction_Nms_per_rad", "4294967296"),
    ] {
        let t0 = Instant::now();
        let msg = refused(file, key, value);
        assert!(msg.contains(key), "{key}: {msg}");
        assert!(t0.elapsed().as_secs_f64() < 5.0);
    }
    // In range but stiff: a tiny motor inertia behind the stiffest spring allowed needs more
    // sub-steps than allowed; the error says which mode and which inputs.
    let t = text(LIMPACT)
        .replace("motor_inertia_kgm2 = 1.0e-4", "motor_inertia_kgm2 = 1e-7")
        .replace(
            "displacement_m3_per_rad = 6.25e-6",
            "displacement_m3_per_rad = 1e-3",
        )
        .replace("volume_m3 = 4.0e-4", "volume_m3 = 1e-7")
        .replace("bulk_modulus_Pa = 5.0e8", "bulk_modulus_Pa = 2.5e9");
    let cfg: ControlConfig = toml::from_str(&t).unwrap();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("stiff configuration") && msg.contains("motor_inertia_kgm2"),
        "{msg}"
    );
}

#[test]
fn item_7_values_that_printed_nan_are_refused_with_their_range() {
    for (file, key, value) in [
        (LIMPACT, "mass_kg", "1e308"),
        (LIMPACT, "gravity_compensation_scale", "1e308"),
        (LIMPACT, "gain_per_Nm", "1e308"),
        (LIMPACT, "valve_damping_ratio", "1e308"),
        (LIMPACT, "damping_Nms_per_rad", "1e308"),
        (KNEE, "mass_kg", "1e308"),
    ] {
        let msg = refused(file, key, value);
        assert!(msg.contains(key) && msg.contains("1e308"), "{key}: {msg}");
    }
}

/// The example with each `(old, new)` replaced (each `old` must occur).
fn edited(file: &str, edits: &[(&str, &str)]) -> String {
    let mut t = text(file);
    for (old, new) in edits {
        assert!(t.contains(old), "{file}: no {old:?}");
        t = t.replacen(old, new, 1);
    }
    t
}

/// The build's error of the example with `edits`.
fn build_error(file: &str, edits: &[(&str, &str)]) -> String {
    let cfg: ControlConfig = toml::from_str(&edited(file, edits)).unwrap();
    match cfg.build(false) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("{edits:?} was accepted"),
    }
}

/// Stop 25's review of the control inputs: each was accepted (truncated, unchecked, run for
/// minutes, or printed NaN) and is now refused, naming the key, the value and what is allowed.
#[test]
fn arrays_of_another_length_are_refused_not_truncated() {
    for (old, new) in [
        (
            "gravity_mps2 = [0.0, 0.0, -9.81]",
            "gravity_mps2 = [0.0, 0.0, -9.81, 1234.0]",
        ),
        (
            "com_m = [-0.06, -0.10, 0.06]",
            "com_m = [-0.06, -0.10, 0.06, 99.0]",
        ),
        ("range_rad = [-0.35, 2.1]", "range_rad = [-0.35, 2.1, 77]"),
        (
            "attachment_range_m = [0.075, 0.158]",
            "attachment_range_m = [0.075, 0.158, 5]",
        ),
    ] {
        let e = toml::from_str::<ControlConfig>(&edited(LIMPACT, &[(old, new)]))
            .unwrap_err()
            .to_string();
        let key = old.split(" =").next().unwrap();
        assert!(
            e.contains(key) && e.contains("invalid length"),
            "{new}: {e}"
        );
        assert!(e.contains("exactly"), "{e}");
    }
}

#[test]
fn initial_angles_and_poses_outside_the_joints_range_are_refused() {
    let msg = build_error(LIMPACT, &[("initial_rad = 0.3", "initial_rad = 3.0")]);
    assert!(
        msg.contains("body 'forearm_link': initial_rad") && msg.contains("-0.1 to 2.4"),
        "{msg}"
    );
    let msg = build_error(
        LIMPACT,
        &[("{ shoulder_abduction = 0.5,", "{ shoulder_abduction = 3.0,")],
    );
    assert!(
        msg.contains("gravity_check.poses.shoulder_abduction") && msg.contains("-0.35 to 2.1"),
        "{msg}"
    );
}

#[test]
fn duplicate_or_empty_names_and_zero_weights_are_refused() {
    let msg = build_error(LIMPACT, &[("name = \"fast\"", "name = \"slow\"")]);
    assert!(
        msg.contains("experiment 'slow': name") && msg.contains("given twice"),
        "{msg}"
    );
    let msg = build_error(LIMPACT, &[("name = \"forearm_link\"", "name = \"\"")]);
    assert!(msg.contains("name") && msg.contains("non-empty"), "{msg}");
    let t = text(LIMPACT);
    let start = t.find("targets = [").unwrap();
    let end = start + t[start..].find("\n]").unwrap();
    let zero = t[start..end]
        .replace("weight = 0.035", "weight = 0.0")
        .replace(
            "bandwidth_90deg_Hz = 74.0 }",
            "bandwidth_90deg_Hz = 74.0, weight = 0.0 }",
        );
    let zero = zero
        .replace("56.0 }", "56.0, weight = 0.0 }")
        .replace("54.0 }", "54.0, weight = 0.0 }");
    let cfg: ControlConfig =
        toml::from_str(&format!("{}{zero}{}", &t[..start], &t[end..])).unwrap();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("fit.targets[].weight") && msg.contains("positive weight"),
        "{msg}"
    );
}

#[test]
fn an_unused_support_point_must_still_be_finite() {
    let msg = build_error(
        LIMPACT,
        &[("point_m = [0.0, 0.0, 0.0]", "point_m = [nan, 0.0, 0.0]")],
    );
    assert!(
        msg.contains("weight_support.point_m") && msg.contains("NaN"),
        "{msg}"
    );
}

#[test]
fn a_degenerate_disturbance_filter_is_refused_not_diverged() {
    let msg = refused(LIMPACT, "disturbance_filter_Hz", "1e-300");
    assert!(
        msg.contains("disturbance_filter_Hz")
            && msg.contains("1e-300")
            && msg.contains("0.1 to 500"),
        "{msg}"
    );
}

#[test]
fn an_analysis_band_below_the_prbs_lowest_frequency_is_refused() {
    // 1 kHz, order 14: the lowest line is 1000/16383 = 0.061 Hz.
    let msg = build_error(
        LIMPACT,
        &[("max_frequency_Hz = 500", "max_frequency_Hz = 0.01")],
    );
    assert!(
        msg.contains("max_frequency_Hz = 0.01") && msg.contains("0.0610 Hz"),
        "{msg}"
    );
}

#[test]
fn a_stiff_but_allowed_actuator_is_refused_before_a_minute_long_run() {
    // The spring and motor of the review (1e5 N·m/rad on 1e-7 kg·m²: a 1.6e5 Hz mode, ≈ 1000
    // sub-steps per sample and joint): the experiments would take ≈ 25 s, the bench longer.
    let t0 = Instant::now();
    let msg = build_error(
        LIMPACT,
        &[
            (
                "spring_stiffness_Nm_per_rad = 175",
                "spring_stiffness_Nm_per_rad = 100000",
            ),
            ("motor_inertia_kgm2 = 1.0e-4", "motor_inertia_kgm2 = 1e-7"),
            ("stiffness_Nm_per_rad = 160", "stiffness_Nm_per_rad = 90"),
        ],
    );
    assert!(t0.elapsed().as_secs_f64() < 5.0);
    assert!(msg.contains("3e7 actuator sub-steps"), "{msg}");
}

#[test]
fn too_many_experiments_are_refused() {
    let t = text(LIMPACT);
    let start = t.find("[[experiment]]").unwrap();
    let end = t[start..].find("[bandwidth]").unwrap() + start;
    let block = &t[start..end];
    let many: String = (0..21)
        .map(|k| block.replacen("name = \"slow\"", &format!("name = \"slow{k}\""), 1))
        .map(|b| b.replacen("name = \"fast\"", "name = \"fast_x\"", 1))
        .enumerate()
        .map(|(k, b)| b.replace("fast_x", &format!("fast{k}")))
        .collect();
    let cfg: ControlConfig =
        toml::from_str(&format!("{}{many}{}", &t[..start], &t[end..])).unwrap();
    let msg = cfg.build(false).unwrap_err().to_string();
    assert!(
        msg.contains("[[experiment]]") && msg.contains("at most 20"),
        "{msg}"
    );
}
