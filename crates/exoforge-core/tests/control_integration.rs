//! The multi-rate integration of the bundled upper-limb example is converged: its automatic
//! steps (one 4 ms multibody RK4 step per four controller samples, 0.5 ms actuator sub-steps)
//! give the same Table V metrics as a reference with sixteen times finer multibody steps
//! (H = T_c/4 = 0.25 ms) and four times finer actuator sub-steps (0.125 ms), to 0.1 mrad.

use exoforge_core::control::config::ControlConfig;
use exoforge_core::control::metrics::JointMetrics;

fn config() -> ControlConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/control_limpact_upper_limb.toml"
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn metrics(cfg: &ControlConfig, experiment: usize) -> Vec<JointMetrics> {
    let scenario = cfg.build(false).unwrap();
    let run = scenario.run_experiment(experiment, 1).unwrap();
    assert!(run.outcome.trip.is_none(), "{:?}", run.outcome.trip);
    run.metrics
}

#[test]
fn automatic_steps_match_a_sixteen_times_finer_reference_to_a_tenth_of_a_mrad() {
    let auto = config();
    let scenario = auto.build(false).unwrap();
    assert_eq!(scenario.simulator.integration_steps(), (1, 4, 8));
    let mut fine = config();
    fine.control.multibody_steps = 4;
    fine.control.actuator_substeps = 2;
    let reference = fine.build(false).unwrap();
    assert_eq!(reference.simulator.integration_steps(), (4, 1, 2));
    let mut worst = 0.0f64;
    for experiment in 0..2 {
        let (a, r) = (metrics(&auto, experiment), metrics(&fine, experiment));
        for (a, r) in a.iter().zip(&r) {
            let pairs = [
                (a.tracking_error_rad, r.tracking_error_rad),
                (a.static_error_rad, r.static_error_rad),
                (
                    a.coupling_error_rad.unwrap_or(0.0),
                    r.coupling_error_rad.unwrap_or(0.0),
                ),
            ];
            for (x, y) in pairs {
                eprintln!(
                    "experiment {experiment} {:<18} {:9.4} vs {:9.4} mrad",
                    a.joint,
                    1e3 * x,
                    1e3 * y
                );
                worst = worst.max((x - y).abs());
            }
            // The overshoot in % of the amplitude: 0.1 mrad of 0.8 rad is 0.0125 %.
            assert!(
                (a.overshoot_pct - r.overshoot_pct).abs() < 0.02,
                "{} overshoot {} vs {} %",
                a.joint,
                a.overshoot_pct,
                r.overshoot_pct
            );
        }
    }
    eprintln!("worst difference {:.4} mrad", 1e3 * worst);
    assert!(worst < 1e-4, "worst metric difference {worst:e} rad");
}
