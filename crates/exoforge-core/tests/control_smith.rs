//! The Smith predictor with an exact model and delay gives the delay-free closed loop, shifted
//! by the delay: exactly for a discrete plant, to the integration error for the continuous
//! hydraulic series-elastic actuator on the fixed-output bench.

use exoforge_core::control::actuator::{Actuator, Drive, Hydraulic, Orifice, Spring};
use exoforge_core::control::bench_rig::TorqueBench;
use exoforge_core::control::filters::LeadLagParams;
use exoforge_core::control::ident::SisoSystem;
use exoforge_core::control::lti::{ContinuousSs, DiscreteSs};
use exoforge_core::control::torque_loop::{SmithPredictor, TorqueLoop};

const FS: f64 = 1000.0;

fn lead_lag(gain: f64) -> LeadLagParams {
    LeadLagParams {
        gain,
        lag_time_constant_s: 0.008,
        lead_time_constant_s: 0.069,
        alpha: 0.15,
    }
}

/// A second-order plant torque/command (N·m per V), ZOH-discretised.
fn plant() -> DiscreteSs {
    let wn = 2.0 * std::f64::consts::PI * 40.0;
    ContinuousSs::from_transfer_function(&[800.0 * wn * wn], &[1.0, 2.0 * 0.3 * wn, wn * wn])
        .unwrap()
        .zoh(1.0 / FS)
}

/// Step response of the loop: r = 1 N·m from sample 0; the plant output delayed by `delay`
/// samples is what is measured.
fn closed_loop(delay: usize, smith: bool, n: usize) -> Vec<f64> {
    let predictor =
        smith.then(|| SmithPredictor::new(plant(), delay as f64 / FS, 100.0, FS).unwrap());
    let mut controller = TorqueLoop::new(lead_lag(0.002), FS, predictor, 10.0).unwrap();
    let mut p = plant();
    let mut line = vec![0.0; delay + 1];
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        // Measured = plant output delay samples ago (input dead time = output dead time for
        // an LTI plant at rest).
        let y = p.output();
        line[k % (delay + 1)] = y;
        let measured = line[(k + 1) % (delay + 1)];
        out.push(measured);
        let u = controller.step(1.0, measured);
        p.update(u);
    }
    out
}

#[test]
fn exact_smith_predictor_is_the_delay_free_loop_shifted_by_the_delay() {
    let n = 600;
    let d = 12;
    let free = closed_loop(0, false, n);
    let delayed = closed_loop(d, true, n);
    let mut worst: f64 = 0.0;
    for k in 0..n - d {
        worst = worst.max((delayed[k + d] - free[k]).abs());
    }
    assert!(delayed[..d].iter().all(|v| *v == 0.0));
    assert!(worst < 1e-12, "largest difference {worst}");
    // The loop does something: it settles at the reference (integral action).
    assert!((free[n - 1] - 1.0).abs() < 1e-3, "{}", free[n - 1]);
    // Without the predictor the same gains on the delayed plant are much worse.
    let plain = closed_loop(d, false, n);
    let error: f64 = (0..n - d)
        .map(|k| (plain[k + d] - free[k]).abs())
        .fold(0.0, f64::max);
    assert!(error > 0.1, "{error}");
}

fn linear_hydraulic(delay_s: f64) -> Actuator {
    Actuator::new(
        Drive::SeaHydraulic {
            spring: Spring {
                stiffness_nm_per_rad: 175.0,
                damping_nms_per_rad: 0.0,
                encoder_counts_per_rev: 0.0,
            },
            motor_inertia_kgm2: 1e-4,
            motor_damping_nms_per_rad: 0.05,
            hydraulic: Hydraulic {
                overlap: 0.0,
                valve_bandwidth_hz: 300.0,
                valve_damping_ratio: 0.7,
                command_full_scale_v: 100.0, // no saturation in this test
                rated_flow_m3_per_s: 4.3e-2,
                orifice: Orifice::Linear,
                supply_pressure_pa: 8e8,
                max_pressure_pa: 8e8,
                displacement_m3_per_rad: 6.25e-6,
                bulk_modulus_pa: 5e8,
                volume_m3: 4e-4,
                leakage_m3_per_s_per_pa: 1e-12,
                line_pressure_drop_pa: 0.0,
            },
        },
        delay_s,
    )
}

fn bench_step(delay_s: f64, smith: bool, n: usize) -> Vec<f64> {
    let actuator = linear_hydraulic(delay_s);
    let model = actuator.blocked_linear_model().zoh(1.0 / FS);
    let predictor = smith.then(|| SmithPredictor::new(model, delay_s, 100.0, FS).unwrap());
    let tl = TorqueLoop::new(lead_lag(0.0006), FS, predictor, 100.0).unwrap();
    let mut bench = TorqueBench::new(actuator, Some(tl), FS, 0.0, 1).unwrap();
    (0..n).map(|_| bench.sample(10.0)).collect()
}

#[test]
fn smith_predictor_on_the_linear_hydraulic_actuator_shifts_the_delay_free_response() {
    let n = 400;
    let free = bench_step(0.0, false, n);
    let delayed = bench_step(0.012, true, n);
    let d = 12;
    let mut worst: f64 = 0.0;
    for k in 0..n - d {
        worst = worst.max((delayed[k + d] - free[k]).abs());
    }
    println!("hydraulic SEA: largest difference {worst:.3e} N·m on a 10 N·m step");
    // Only the actuator's RK4 sub-step error separates the continuous plant from its exact
    // ZOH model.
    assert!(worst < 1e-3 * 10.0, "{worst}");
    // The loop follows the step (it is not a trivially zero response).
    assert!(free[n - 1] > 8.0 && free[n - 1] < 13.0, "{}", free[n - 1]);
}
