//! Hot-path benchmarks: RNEA, CRBA and gravity torques for the 3-joint sagittal leg and a
//! 7-joint spatial chain (models in `tests/bench_models/`, the same as Pinocchio's reference
//! timing `tools/pinocchio_check/bench.py`). Figures go in the README.

use criterion::{criterion_group, criterion_main, Criterion};
use exoforge_core::dynamics::{crba, forward_dynamics, gravity_torques, rnea};
use exoforge_core::model::Model;
use exoforge_core::Workspace;
use std::hint::black_box;

#[path = "../tests/bench_models/mod.rs"]
mod bench_models;
use bench_models::{bench_state, sagittal_leg, seven_joint_chain};

fn bench_model(c: &mut Criterion, label: &str, model: &Model) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let (q, qd, qdd) = bench_state(n);
    c.bench_function(&format!("rnea/{label}"), |b| {
        b.iter(|| {
            rnea(
                model,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &[],
            )[0]
        })
    });
    c.bench_function(&format!("crba/{label}"), |b| {
        b.iter(|| crba(model, &mut ws, black_box(&q))[(0, 0)])
    });
    c.bench_function(&format!("gravity/{label}"), |b| {
        b.iter(|| gravity_torques(model, &mut ws, black_box(&q))[0])
    });
    c.bench_function(&format!("forward_dynamics/{label}"), |b| {
        b.iter(|| {
            forward_dynamics(
                model,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &[],
            )
            .unwrap()[0]
        })
    });
}

fn benches(c: &mut Criterion) {
    bench_model(c, "leg3", &sagittal_leg(true));
    bench_model(c, "leg3_3d", &sagittal_leg(false));
    bench_model(c, "chain7", &seven_joint_chain());
}

criterion_group!(dynamics, benches);
criterion_main!(dynamics);
