//! The closed-loop simulator: energy conservation of the unactuated model (with RK4's
//! fourth-order error), the state reduction against a parallelogram in closed form, rest in
//! zero-impedance mode with gravity compensation, and the safety layer's stops.

use exoforge_core::control::config::ControlConfig;
use exoforge_core::control::reduction::{DependentJoint, ReducedWorkspace, StateReduction};
use exoforge_core::control::safety::TripCause;
use exoforge_core::control::sim::{Hold, Mode, Simulator, SimulatorSpec};
use exoforge_core::model::{Joint, ModelBuilder};
use exoforge_core::spatial::{Mat3, SpatialInertia, Transform, Vec3};

fn example() -> ControlConfig {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/control_limpact_upper_limb.toml"
    );
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The bundled four-joint model (with its parallelogram) without actuators or damping.
fn unactuated(rate_hz: f64) -> Simulator {
    let scenario = example().build(false).unwrap();
    let sim = &scenario.simulator;
    let m = sim.reduction().reduced_dof();
    Simulator::new(SimulatorSpec {
        model: sim.model().clone(),
        reduction: sim.reduction().clone(),
        joints: vec![],
        passive_damping: vec![0.0; m],
        control_rate_hz: rate_hz,
        mode: Mode::Torque,
        velocity_filter_hz: 10.0,
        gravity_compensation: false,
        gravity_compensation_scale: 1.0,
        watchdog_timeout_s: 1.0,
        torque_noise_nm: 0.0,
        noise_seed: 0,
        faults: vec![],
        multibody_steps: 0,
        actuator_substeps: 0,
        support_model: None,
    })
    .unwrap()
}

fn energy_drift(rate_hz: f64) -> f64 {
    let sim = unactuated(rate_hz);
    let mut st = sim.new_state();
    sim.reset(&mut st, &[0.6, 0.4, -0.3, 1.0]).unwrap();
    st.qd.copy_from_slice(&[1.5, -2.0, 3.0, -2.5]);
    let (t0, v0) = sim.multibody_energy(&mut st);
    let e0 = t0 + v0;
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        sim.run(&mut st, &mut Hold(vec![]), 0.1, None);
        let (t, v) = sim.multibody_energy(&mut st);
        worst = worst.max((t + v - e0).abs());
    }
    worst / e0.abs().max(t0)
}

#[test]
fn unactuated_undamped_exoskeleton_conserves_energy_to_rk4_accuracy() {
    let coarse = energy_drift(1000.0);
    let fine = energy_drift(2000.0);
    println!(
        "relative energy drift over 2 s: {coarse:.3e} at 1 kHz, {fine:.3e} at 2 kHz, ratio {:.1}",
        coarse / fine
    );
    assert!(coarse < 1e-6, "{coarse}");
    // Fourth order: halving the step divides the error by ≈ 16.
    assert!(
        coarse / fine > 8.0 && coarse / fine < 40.0,
        "{}",
        coarse / fine
    );
}

#[test]
fn state_reduction_of_a_parallelogram_matches_its_closed_form() {
    // Two cranks of length L from pivots d apart, a coupler joining their tips. Cut at the
    // second crank's tip: crank1 → coupler (q_c = −θ), crank2 (q = θ) on the world.
    let (l, d, g) = (0.3, 0.2, 9.81);
    let (mc, c, ic, mb, ib) = (0.8, 0.12, 0.004, 0.5, 0.01);
    let mut b = ModelBuilder::new("parallelogram", Vec3::new(0.0, -g, 0.0));
    let crank = |b: &mut ModelBuilder, name: &str, joint: &str, at: Vec3| {
        b.add_body(
            name,
            None,
            Joint::revolute(joint, Vec3::z()),
            Transform::from_translation(at),
            SpatialInertia::from_com(mc, Vec3::new(0.0, -c, 0.0), Mat3::identity() * ic),
        )
        .unwrap()
    };
    let c1 = crank(&mut b, "crank1", "theta", Vec3::zeros());
    b.add_body(
        "coupler",
        Some(c1),
        Joint::revolute("coupler_joint", Vec3::z()),
        Transform::from_translation(Vec3::new(0.0, -l, 0.0)),
        SpatialInertia::from_com(mb, Vec3::new(0.5 * d, 0.0, 0.0), Mat3::identity() * ib),
    )
    .unwrap();
    crank(&mut b, "crank2", "crank2_joint", Vec3::new(d, 0.0, 0.0));
    let model = b.build();
    let reduction = StateReduction::new(
        &model,
        &[
            DependentJoint {
                joint: "coupler_joint".into(),
                terms: vec![("theta".into(), -1.0)],
                offset_rad: 0.0,
            },
            DependentJoint {
                joint: "crank2_joint".into(),
                terms: vec![("theta".into(), 1.0)],
                offset_rad: 0.0,
            },
        ],
    )
    .unwrap();
    assert_eq!(reduction.names(), ["theta"]);
    let mut rw = ReducedWorkspace::new(&model, &reduction);
    // The coupler translates: M_r = 2(I_c + m_c c²) + m_b L², G_r = (2 m_c c + m_b L) g sin θ.
    let mr = 2.0 * (ic + mc * c * c) + mb * l * l;
    for theta in [-1.0f64, 0.0, 0.4, 1.3] {
        let m = reduction.mass_matrix(&model, &mut rw, &[theta]);
        assert!((m[(0, 0)] - mr).abs() < 1e-12, "{} vs {mr}", m[(0, 0)]);
        let mut gr = [0.0];
        reduction.gravity(&model, &mut rw, &[theta], &mut gr);
        let want = (2.0 * mc * c + mb * l) * g * theta.sin();
        assert!((gr[0] - want).abs() < 1e-12, "{} vs {want}", gr[0]);
        // Forward dynamics: M_r θ̈ = τ − G_r (no Coriolis: M_r is constant).
        let mut qdd = [0.0];
        reduction
            .forward_dynamics(&model, &mut rw, &[theta], &[2.0], &[1.5], &mut qdd)
            .unwrap();
        assert!(
            (qdd[0] - (1.5 - want) / mr).abs() < 1e-10,
            "{} vs {}",
            qdd[0],
            (1.5 - want) / mr
        );
    }
    // Unknown and non-independent names are refused with the allowed set.
    let err = StateReduction::new(
        &model,
        &[DependentJoint {
            joint: "nope".into(),
            terms: vec![],
            offset_rad: 0.0,
        }],
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("nope") && err.contains("theta, coupler_joint, crank2_joint"),
        "{err}"
    );
}

/// Largest |q − q₀| after 5 s at rest in zero-impedance mode, and G_r(q₀).
fn zero_impedance_drift(quantised: bool) -> (f64, Vec<f64>) {
    let mut cfg = example();
    cfg.control.mode = Mode::ZeroImpedance;
    if !quantised {
        cfg.actuators
            .values_mut()
            .for_each(|a| a.deflection_encoder_counts_per_rev = 0.0);
        cfg.joints
            .values_mut()
            .for_each(|j| j.joint_encoder_counts_per_rev = 0.0);
    }
    let scenario = cfg.build(false).unwrap();
    let sim = &scenario.simulator;
    let pose = [0.7, 0.5, 0.3, 1.1];
    let mut st = sim.new_state();
    sim.reset(&mut st, &pose).unwrap();
    let g = sim.gravity_at(&mut st, &pose);
    let outcome = sim.run(&mut st, &mut Hold(pose.to_vec()), 5.0, None);
    assert!(outcome.trip.is_none(), "{:?}", outcome.trip);
    let drift =
        st.q.iter()
            .zip(&pose)
            .map(|(q, p)| (q - p).abs())
            .fold(0.0, f64::max);
    (drift, g)
}

#[test]
fn zero_impedance_with_gravity_compensation_stays_where_it_is_put() {
    // K = D = 0, τ_ref = G_r(q): with ideal sensors the loaded pose is an exact equilibrium.
    let (ideal, g) = zero_impedance_drift(false);
    // With the 80 000-count encoders the torque reading is good to half a count of
    // 175 N·m/rad × 2π/80 000 = 13.7 mN·m; nothing holds the position, so it creeps (13 mrad
    // in 5 s; 23 mrad with the first fit's valve overlap, in which the integral torque loop
    // hunted).
    let (encoders, _) = zero_impedance_drift(true);
    println!("gravity torques {g:.3?} N·m; drift after 5 s: {ideal:.3e} rad (ideal sensors), {encoders:.3e} rad (encoders)");
    assert!(g[0].abs() > 5.0, "the pose is loaded: {g:?}");
    assert!(ideal < 1e-9, "drift {ideal} rad");
    assert!(encoders < 2e-2, "drift {encoders} rad");
    // Without compensation the same start falls.
    let mut cfg = example();
    cfg.control.mode = Mode::ZeroImpedance;
    cfg.control.gravity_compensation = false;
    let scenario = cfg.build(false).unwrap();
    let sim = &scenario.simulator;
    let pose = [0.7, 0.5, 0.3, 1.1];
    let mut st = sim.new_state();
    sim.reset(&mut st, &pose).unwrap();
    sim.run(&mut st, &mut Hold(pose.to_vec()), 0.5, None);
    let fall: f64 =
        st.q.iter()
            .zip(&pose)
            .map(|(q, p)| (q - p).abs())
            .fold(0.0, f64::max);
    assert!(fall > 0.05, "{fall}");
}

fn first_trip(cfg: &ControlConfig, experiment: usize) -> (f64, Option<String>, TripCause) {
    // Short holds: the stops come within the first moves.
    let mut cfg = cfg.clone();
    cfg.experiments[experiment].hold_s = 0.5;
    let scenario = cfg.build(false).unwrap();
    let run = scenario.run_experiment(experiment, 10).unwrap();
    let trip = run.outcome.trip.expect("a safety stop");
    (trip.time_s, trip.joint, trip.cause)
}

#[test]
fn safety_layer_stops_on_jam_watchdog_range_and_torque_and_says_why() {
    let base = example();
    // A seized elbow motor: the torque error persists → jam.
    let mut cfg = base.clone();
    cfg.faults = toml::from_str::<ControlConfig>(&format!(
        "{}\n[[fault]]\nkind = \"motor_seizure\"\njoint = \"elbow_flexion\"\nat_s = 0.5\n",
        std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/examples/control_limpact_upper_limb.toml"
        ))
        .unwrap()
    ))
    .unwrap()
    .faults;
    // Move the elbow first so that the seized motor matters.
    cfg.experiments[0]
        .amplitude_rad
        .retain(|k, _| k == "elbow_flexion");
    let (t, joint, cause) = first_trip(&cfg, 0);
    assert_eq!(joint.as_deref(), Some("elbow_flexion"));
    assert!(matches!(cause, TripCause::Jam { .. }), "{cause:?}");
    assert!(t > 1.0 && t < 2.5, "{t}");
    // A stalled controller: the watchdog.
    let mut cfg = base.clone();
    cfg.faults = vec![toml::from_str("kind = \"controller_stall\"\nat_s = 0.3").unwrap()];
    let (t, joint, cause) = first_trip(&cfg, 0);
    assert!(joint.is_none());
    assert!(matches!(cause, TripCause::Watchdog { .. }), "{cause:?}");
    // Last heartbeat at 0.299 s, timeout 5 ms.
    assert!((t - 0.3045).abs() < 0.001, "{t}");
    // A reference beyond the range limit.
    let mut cfg = base.clone();
    cfg.experiments[0]
        .amplitude_rad
        .insert("shoulder_abduction".into(), 2.3);
    let (_, joint, cause) = first_trip(&cfg, 0);
    assert_eq!(joint.as_deref(), Some("shoulder_abduction"));
    assert!(matches!(cause, TripCause::RangeLimit { .. }), "{cause:?}");
    // A torque limit below the gravity load of the abduction move.
    let mut cfg = base.clone();
    cfg.joints
        .get_mut("shoulder_abduction")
        .unwrap()
        .max_torque_nm = Some(8.0);
    let (_, joint, cause) = first_trip(&cfg, 0);
    assert_eq!(joint.as_deref(), Some("shoulder_abduction"));
    match cause {
        TripCause::TorqueLimit {
            torque_nm,
            limit_nm,
        } => {
            assert!(torque_nm.abs() > 8.0 && limit_nm == 8.0)
        }
        other => panic!("{other:?}"),
    }
}

/// The reduced forward dynamics (CRBA on the RNEA's transforms, sparse TᵀHT, Cholesky) equal
/// the dense M_r⁻¹(τ_r − Tᵀ(C q̇ + G)) with M_r = TᵀHT from the core's CRBA, with the
/// parallelogram and without it (T = I, against the core's forward dynamics), at several states.
#[test]
fn reduced_forward_dynamics_equals_the_dense_formula_and_the_core() {
    use exoforge_core::dynamics::{forward_dynamics, nonlinear_effects};
    use exoforge_core::workspace::Workspace;
    let scenario = example().build(false).unwrap();
    let (model, reduction) = (scenario.simulator.model(), scenario.simulator.reduction());
    let identity = StateReduction::identity(model);
    let t = reduction.matrix();
    let mut worst = 0.0f64;
    for k in 0..5 {
        let x = k as f64;
        let q_r = [0.3 * x - 0.4, 0.9 - 0.2 * x, 0.5 * (x - 2.0), 0.2 + 0.4 * x];
        let qd_r = [1.5 - x, 0.7 * x, -2.0 + x, 3.0 - 0.5 * x];
        let tau_r = [2.0, -1.0 + x, 0.5 * x, -3.0];
        let mut rw = ReducedWorkspace::new(model, reduction);
        let mut qdd = [0.0; 4];
        reduction
            .forward_dynamics(model, &mut rw, &q_r, &qd_r, &tau_r, &mut qdd)
            .unwrap();
        let m_r = reduction.mass_matrix(model, &mut rw, &q_r);
        let q = &t * nalgebra::DVector::from_column_slice(&q_r);
        let qd = &t * nalgebra::DVector::from_column_slice(&qd_r);
        let mut ws = Workspace::new(model);
        let bias = nalgebra::DVector::from_column_slice(nonlinear_effects(
            model,
            &mut ws,
            q.as_slice(),
            qd.as_slice(),
        ));
        let rhs = nalgebra::DVector::from_column_slice(&tau_r) - t.transpose() * bias;
        let dense = m_r.cholesky().unwrap().solve(&rhs);
        for i in 0..4 {
            worst = worst.max((qdd[i] - dense[i]).abs() / dense.amax());
        }
        // T = I: the six tree joints against the core's forward dynamics.
        let tau: Vec<f64> = (0..6).map(|i| 0.3 * (i as f64) - x).collect();
        let mut rw = ReducedWorkspace::new(model, &identity);
        let mut ours = [0.0; 6];
        identity
            .forward_dynamics(model, &mut rw, q.as_slice(), qd.as_slice(), &tau, &mut ours)
            .unwrap();
        let core =
            forward_dynamics(model, &mut ws, q.as_slice(), qd.as_slice(), &tau, &[]).unwrap();
        let scale = core.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            worst = worst.max((ours[i] - core[i]).abs() / scale);
        }
    }
    assert!(worst < 1e-12, "relative difference {worst:e}");
}
