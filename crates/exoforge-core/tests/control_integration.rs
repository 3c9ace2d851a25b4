//! Convergence of the multi-rate integration on the bundled upper-limb example, slow
//! experiment: its automatic steps (one 4 ms multibody step per four controller samples,
//! 0.5 ms actuator sub-steps) against a reference with a quarter of the multibody step (1 ms,
//! one per sample) and half the actuator sub-step (0.25 ms), which is itself converged
//! (against 0.25 ms / 0.125 ms: tracking errors within 0.01 µrad, coupling errors within
//! 0.001 µrad, slow and fast).
//!
//! The sensors are ideal here: with the 80 000-count encoders every perturbation of the
//! trajectory, even rounding, can flip an encoder count, and the metrics of two runs differ by
//! up to ≈ 1 mrad in tracking and 15 % in coupling for reasons that have nothing to do with the
//! step size (a step-size study on the quantised model measures that noise, not the
//! integration error).

use exoforge_core::control::config::ControlConfig;
use exoforge_core::control::metrics::JointMetrics;

fn ideal_sensors(multibody_steps: usize, actuator_substeps: usize) -> ControlConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/control_limpact_upper_limb.toml"
    );
    let mut cfg: ControlConfig = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    cfg.control.multibody_steps = multibody_steps;
    cfg.control.actuator_substeps = actuator_substeps;
    for a in cfg.actuators.values_mut() {
        a.deflection_encoder_counts_per_rev = 0.0;
    }
    for j in cfg.joints.values_mut() {
        j.joint_encoder_counts_per_rev = 0.0;
    }
    cfg
}

fn metrics(cfg: &ControlConfig, experiment: usize) -> Vec<JointMetrics> {
    let scenario = cfg.build(false).unwrap();
    let run = scenario.run_experiment(experiment, 1).unwrap();
    assert!(run.outcome.trip.is_none(), "{:?}", run.outcome.trip);
    run.metrics
}

#[test]
fn automatic_steps_agree_with_a_finer_reference() {
    let auto = ideal_sensors(0, 0);
    assert_eq!(
        auto.build(false).unwrap().simulator.integration_steps(),
        (1, 4, 8)
    );
    let fine = ideal_sensors(1, 4);
    assert_eq!(
        fine.build(false).unwrap().simulator.integration_steps(),
        (1, 1, 4)
    );
    let (mut tracking, mut coupling, mut overshoot) = (0.0f64, 0.0f64, 0.0f64);
    {
        let experiment = 0;
        let (a, r) = (metrics(&auto, experiment), metrics(&fine, experiment));
        for (a, r) in a.iter().zip(&r) {
            let (ca, cr) = (a.coupling_error_rad.unwrap(), r.coupling_error_rad.unwrap());
            eprintln!(
                "experiment {experiment} {:<18} tracking {:8.3} vs {:8.3} mrad, overshoot {:6.3} vs {:6.3} %, coupling {:7.2} vs {:7.2} mrad",
                a.joint,
                1e3 * a.tracking_error_rad,
                1e3 * r.tracking_error_rad,
                a.overshoot_pct,
                r.overshoot_pct,
                1e3 * ca,
                1e3 * cr
            );
            tracking = tracking.max((a.tracking_error_rad - r.tracking_error_rad).abs());
            overshoot = overshoot.max((a.overshoot_pct - r.overshoot_pct).abs());
            coupling = coupling.max((ca - cr).abs());
        }
    }
    eprintln!(
        "worst: tracking {:.2} µrad, overshoot {overshoot:.5} %-points, coupling {:.2} µrad",
        1e6 * tracking,
        1e6 * coupling
    );
    // Measured: 0.24 µrad (the rotation joint), 0.00000 %-points, 0.05 µrad. (With the
    // valve overlap of the earlier fit the joints hunted in a limit cycle and the same
    // comparison differed by 0.16 mrad and 6.4 mrad: docs/control.md §1.)
    assert!(
        tracking < 2e-6,
        "tracking error differs by {tracking:e} rad"
    );
    assert!(
        overshoot < 1e-3,
        "overshoot differs by {overshoot} %-points"
    );
    assert!(
        coupling < 2e-6,
        "coupling error differs by {coupling:e} rad"
    );
}
