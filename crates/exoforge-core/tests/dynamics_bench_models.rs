//! The dynamics bench's models equal the URDFs Pinocchio times (tools/pinocchio_check/bench.py,
//! bench_models/*.urdf): τ, H, G and forward dynamics at the bench state against Pinocchio 4.1's
//! rnea, crba, computeGeneralizedGravity and aba (tests/data/pinocchio_bench_values.csv, written
//! by `bench.py --values`). This makes the timing comparison one of the same computation.

mod bench_models;

use bench_models::{bench_state, sagittal_leg, seven_joint_chain};
use exoforge_core::dynamics::{crba, forward_dynamics, gravity_torques, rnea};
use exoforge_core::model::Model;
use exoforge_core::Workspace;

/// (quantity, row, column, value) of one model from the committed CSV.
fn pinocchio_values(model: &str) -> Vec<(String, usize, usize, f64)> {
    let text = include_str!("data/pinocchio_bench_values.csv");
    let rows: Vec<_> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("model,"))
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[0] == model)
        .map(|f| {
            (
                f[1].to_string(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect();
    assert!(!rows.is_empty(), "no Pinocchio values for {model}");
    rows
}

fn assert_matches_pinocchio(label: &str, model: &Model) {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let (q, qd, qdd) = bench_state(n);
    let tau = rnea(model, &mut ws, &q, &qd, &qdd, &[]).to_vec();
    let h = crba(model, &mut ws, &q).clone();
    let g = gravity_torques(model, &mut ws, &q).to_vec();
    // Pinocchio's aba(q, v, a) reads its third vector as τ.
    let fd = forward_dynamics(model, &mut ws, &q, &qd, &qdd, &[])
        .unwrap()
        .to_vec();
    let mut checked = 0;
    for (quantity, i, j, expected) in pinocchio_values(label) {
        let ours = match quantity.as_str() {
            "tau_Nm" => tau[i],
            "gravity_Nm" => g[i],
            "aba_qdd_radps2" => fd[i],
            "mass_matrix_kgm2" => h[(i, j)],
            other => panic!("unknown quantity {other}"),
        };
        let tol = 1e-12 * (1.0 + expected.abs());
        assert!(
            (ours - expected).abs() <= tol,
            "{label} {quantity}[{i},{j}]: exoforge {ours:e}, Pinocchio {expected:e}"
        );
        checked += 1;
    }
    assert_eq!(checked, 3 * n + n * n, "{label}: every value checked");
}

#[test]
fn bench_leg_equals_pinocchio_planar_and_3d_paths() {
    assert_matches_pinocchio("leg3", &sagittal_leg(true));
    assert_matches_pinocchio("leg3", &sagittal_leg(false));
}

#[test]
fn bench_chain_equals_pinocchio() {
    assert_matches_pinocchio("chain7", &seven_joint_chain());
}
