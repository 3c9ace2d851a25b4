//! Closed-loop simulation speed: 10 s of the bundled four-joint upper-limb exoskeleton
//! (`data/examples/control_limpact_upper_limb.toml`: four hydraulic series-elastic actuators,
//! torque loops with Smith predictors, impedance control with gravity compensation, the
//! parallelogram reduced by q = T q_r) at 1 kHz, the slow cycloid experiment; and the same
//! model without the parallelogram (T = I). Target (issue 15): ≤ 10 ms, 1000× real time.
//! `reference_core_forward_dynamics_20000` times code the control module does not touch (20 000
//! calls of the core's `forward_dynamics` on the example's six-joint tree, as many as the
//! 2 ms multibody RK4 steps of a 10 s run made before the 4 ms step): the ratio of a simulation to it compares
//! runs made under different machine loads.

use criterion::{criterion_group, criterion_main, Criterion};
use exoforge_core::control::config::ControlConfig;
use std::hint::black_box;

fn config() -> ControlConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/control_limpact_upper_limb.toml"
    );
    let text = std::fs::read_to_string(path).expect("bundled example");
    toml::from_str(&text).expect("valid example")
}

fn simulate_10s(c: &mut Criterion) {
    let full = config();
    let mut plain = full.clone();
    plain.dependents.clear();
    plain.bodies.retain(|b| !b.name.starts_with("flexion_c"));
    let mut group = c.benchmark_group("control");
    group.sample_size(20);
    for (label, cfg) in [
        ("limpact_4_joints_10s", &full),
        ("limpact_4_joints_no_parallelogram_10s", &plain),
    ] {
        let scenario = cfg.build(false).expect("example builds");
        let sim = &scenario.simulator;
        let mut state = sim.new_state();
        let mut schedule = scenario.experiments[0].schedule.clone();
        group.bench_function(label, |b| {
            b.iter(|| {
                sim.reset(&mut state, &scenario.initial_rad).expect("rest");
                let outcome = sim.run(&mut state, &mut schedule, 10.0, None);
                black_box(outcome.samples)
            })
        });
    }
    let scenario = full.build(false).expect("example builds");
    let model = scenario.simulator.model();
    let mut ws = exoforge_core::workspace::Workspace::new(model);
    let n = model.dof();
    group.bench_function("reference_core_forward_dynamics_20000", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for k in 0..20_000 {
                let x = 1e-4 * k as f64;
                let q: [f64; 6] = std::array::from_fn(|i| (x + 0.1 * i as f64).sin());
                let qd: [f64; 6] = std::array::from_fn(|i| (x - 0.2 * i as f64).cos());
                let tau = [1.0; 6];
                let qdd = exoforge_core::dynamics::forward_dynamics(
                    model,
                    &mut ws,
                    &q[..n],
                    &qd[..n],
                    &tau[..n],
                    &[],
                )
                .expect("regular");
                sum += qdd[0];
            }
            black_box(sum)
        })
    });
    group.finish();
}

criterion_group!(benches, simulate_10s);
criterion_main!(benches);
