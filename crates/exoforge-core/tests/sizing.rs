//! Drivetrain sizing on hand-computed cases: every number below is worked out in the comments.

use exoforge_core::sizing::paper::{paper_sufficient, peak_plus_sd};
use exoforge_core::sizing::{
    evaluate, mass_feedback, pareto_front, price_currencies, ratio_study, select_joint, Candidate,
    CheckId, CheckStatus, GearboxSpec, JointProfile, LifeConvention, LoopStatus, MotorDemand,
    MotorSpec, RankBy, RatioStudyOptions, RotorInertiaPolicy, SearchOrder, Settings,
};

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (± {tol})");
}

/// Four samples of 0.25 s over a 1 s cycle:
/// τ = 10, 20, −10, 0 N·m; q̇ = 1, 2, 1, 0 rad/s; q̈ = 100, 0, 0, 0 rad/s²; power τ·q̇ = 10, 40,
/// −10, 0 W (sample 2 back-drives the motor). Holding torque 8 N·m.
fn profile() -> JointProfile {
    JointProfile::new(
        "hip",
        vec![0.0, 0.25, 0.5, 0.75],
        &[10.0, 20.0, -10.0, 0.0],
        vec![1.0, 2.0, 1.0, 0.0],
        vec![100.0, 0.0, 0.0, 0.0],
        Some(1.0),
        8.0,
        1.0,
        1.0,
    )
    .unwrap()
}

/// k_t 0.1 N·m/A, R 1 Ω, 24 V, stall 2.4 N·m, no-load 240 rad/s, continuous 0.2 N·m,
/// J 1e-5 kg·m², R_th 4 + 6 K/W, 125 °C, 0.5 kg.
fn motor() -> MotorSpec {
    MotorSpec {
        key: "M".into(),
        kind: "brushless".into(),
        nominal_voltage_v: Some(24.0),
        no_load_speed_radps: Some(240.0),
        continuous_torque_nm: Some(0.2),
        stall_torque_nm: Some(2.4),
        torque_constant_nm_per_a: Some(0.1),
        terminal_resistance_ohm: Some(1.0),
        rotor_inertia_kgm2: Some(1e-5),
        thermal_resistance_winding_housing_k_per_w: Some(4.0),
        thermal_resistance_housing_ambient_k_per_w: Some(6.0),
        max_winding_temperature_k: Some(398.15),
        mass_kg: Some(0.5),
        price: Some(100.0),
        currency: Some("EUR".into()),
        needs_gearbox: true,
        ..Default::default()
    }
}

/// 100:1, η 0.8, limits: average 20, repeated 30, momentary 40 N·m; input 300 max, 150 average
/// rad/s; rated 10 N·m at 200 rad/s for 10 000 h L10; 0.3 kg.
fn gearbox() -> GearboxSpec {
    GearboxSpec {
        key: "G".into(),
        kind: "strain-wave".into(),
        ratio: 100.0,
        efficiency: Some(0.8),
        average_torque_limit_nm: Some(20.0),
        repeated_peak_torque_nm: Some(30.0),
        momentary_peak_torque_nm: Some(40.0),
        max_input_speed_radps: Some(300.0),
        average_input_speed_radps: Some(150.0),
        input_inertia_kgm2: Some(0.0),
        rated_torque_nm: Some(10.0),
        rated_input_speed_radps: Some(200.0),
        rated_life_h: Some(10_000.0),
        life_convention: Some(LifeConvention::L10),
        mass_kg: Some(0.3),
        ..Default::default()
    }
}

fn settings() -> Settings {
    Settings {
        supply_voltage_v: 24.0,
        driver_current_limit_a: 5.0,
        stall_torque_fraction: 0.7,
        ambient_temperature_k: 298.15,
        impact_factor: 1.5,
        required_life_l10_h: 2000.0,
        default_gear_efficiency: 0.8,
        rotor_inertia_policy: RotorInertiaPolicy::Reject,
        housing_mass_kg: 0.1,
        max_reflected_inertia_ratio: 1.0,
    }
}

#[test]
fn reflected_inertia_is_limited_relative_to_the_limb() {
    // Reflected (1e-5 + 0)·100² = 0.1 kg·m²; against a limb of 0.08 kg·m² × ratio 1: fails by
    // 25 %; at ratio 2 (limit 0.16) passes with margin (0.16 − 0.1)/0.16 = 0.375.
    let p = profile().with_limb_inertia(0.08);
    let req = p.requirements();
    let e = evaluate(&p, &req, &motor(), Some(&gearbox()), &settings());
    let c = e.check(CheckId::RotorInertia);
    assert_eq!(c.status, CheckStatus::Fail);
    close(c.value.unwrap(), 0.1, 1e-12);
    close(c.limit.unwrap(), 0.08, 1e-12);
    close(c.margin.unwrap(), -0.25, 1e-12);
    let relaxed = Settings {
        max_reflected_inertia_ratio: 2.0,
        ..settings()
    };
    let e = evaluate(&p, &req, &motor(), Some(&gearbox()), &relaxed);
    let c = e.check(CheckId::RotorInertia);
    assert_eq!(c.status, CheckStatus::Pass);
    close(c.margin.unwrap(), 0.375, 1e-12);
    // Without the limb's inertia the check only asks that the inertia be known.
    let e = evaluate(&profile(), &req, &motor(), Some(&gearbox()), &settings());
    assert_eq!(e.check(CheckId::RotorInertia).status, CheckStatus::Pass);
    assert!(e.check(CheckId::RotorInertia).limit.is_none());
    // A drive that goes slack in swing has no transparency limit, whichever order the demand
    // was given the limb's inertia and the slack transmission.
    for p in [
        profile().with_limb_inertia(0.08).decoupled_in_swing(),
        profile().decoupled_in_swing().with_limb_inertia(0.08),
    ] {
        let e = evaluate(&p, &req, &motor(), Some(&gearbox()), &settings());
        let c = e.check(CheckId::RotorInertia);
        assert_eq!(c.status, CheckStatus::Pass);
        assert!(c.limit.is_none() && c.note.contains("slack"), "{}", c.note);
    }
}

#[test]
fn requirements_of_a_synthetic_profile() {
    let r = profile().requirements();
    close(r.cycle_duration_s, 1.0, 1e-12);
    close(r.peak_torque_nm, 20.0, 1e-12);
    // √((100 + 400 + 100 + 0)/4) = √150
    close(r.rms_torque_nm, 150f64.sqrt(), 1e-12);
    // Weights |q̇|·Δt = 0.25, 0.5, 0.25, 0: (0.25·1000 + 0.5·8000 + 0.25·1000)/1 = 4500
    close(r.cube_mean_torque_nm, 4500f64.cbrt(), 1e-9);
    close(r.peak_speed_radps, 2.0, 1e-12);
    close(r.mean_speed_radps, 1.0, 1e-12);
    close(r.peak_power_w, 40.0, 1e-12);
    close(r.mean_abs_power_w, 15.0, 1e-12);
    close(r.mean_power_w, 10.0, 1e-12);
    close(r.positive_work_j, 12.5, 1e-12);
    close(r.negative_work_j, -2.5, 1e-12);
    close(r.hold_torque_nm, 8.0, 1e-12);
}

#[test]
fn assistance_and_safety_factor_scale_the_torque_only() {
    let p = JointProfile::new(
        "knee",
        vec![0.0, 0.5],
        &[10.0, -20.0],
        vec![1.0, 2.0],
        vec![0.0, 0.0],
        None,
        4.0,
        0.3,
        1.5,
    )
    .unwrap();
    assert_eq!(p.weight_s, vec![0.5, 0.5]);
    close(p.torque_nm[1], -20.0 * 0.45, 1e-12);
    close(p.hold_torque_nm, 4.0 * 0.45, 1e-12);
    close(p.requirements().peak_speed_radps, 2.0, 1e-12);
    let err = JointProfile::new(
        "knee",
        vec![0.0, 0.5],
        &[1.0, 1.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        None,
        0.0,
        -0.2,
        1.0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("assistance_fraction = -0.2") && err.contains("0 to 1"),
        "{err}"
    );
}

#[test]
fn motor_and_gearbox_margins_by_hand() {
    let p = profile();
    let req = p.requirements();
    let e = evaluate(&p, &req, &motor(), Some(&gearbox()), &settings());
    let c = |id: CheckId| *e.check(id);
    // τ_m: 10/(100·0.8) + 1e-5·100·100 = 0.225; 20/80 = 0.25; back-driven −10·0.8/100 = −0.08; 0.
    let rms = ((0.225f64.powi(2) + 0.25f64.powi(2) + 0.08f64.powi(2)) / 4.0).sqrt();
    close(rms, 0.172_861_939_130_625_3, 1e-12);
    let k = c(CheckId::MotorRmsTorque);
    close(k.value.unwrap(), rms, 1e-12);
    close(k.margin.unwrap(), (0.2 - rms) / 0.2, 1e-12); // 0.1357
    assert_eq!(k.status, CheckStatus::Pass);
    // Peak 0.25 against 0.7·2.4 = 1.68.
    let k = c(CheckId::MotorPeakTorque);
    close(k.limit.unwrap(), 1.68, 1e-12);
    close(k.margin.unwrap(), (1.68 - 0.25) / 1.68, 1e-12);
    // Driver: 5 A · 0.1 = 0.5 N·m.
    close(c(CheckId::DriverCurrentLimit).margin.unwrap(), 0.5, 1e-12);
    // Envelope at 24 V: worst at sample 1, 0.25/2.4 + 200/240 = 0.9375.
    let k = c(CheckId::TorqueSpeedEnvelope);
    close(k.value.unwrap(), 0.9375, 1e-12);
    close(k.margin.unwrap(), 0.0625, 1e-12);
    // Winding: I = rms/0.1, k = 10·1·I², T = (298.15 + k(1 − 0.0039·298.15))/(1 − 0.0039k).
    let kk = 10.0 * (rms / 0.1).powi(2);
    let tw = (298.15 + kk * (1.0 - 0.0039 * 298.15)) / (1.0 - 0.0039 * kk);
    close(tw, 331.972_860_461_776_5, 1e-9);
    let k = c(CheckId::WindingTemperature);
    close(k.value.unwrap(), tw, 1e-9);
    close(k.margin.unwrap(), (398.15 - tw) / 100.0, 1e-9); // 0.6618
                                                           // Holding: 8/(100·0.8) = 0.1 N·m → margin 0.5; I = 1 A → k = 10 → 308.56 K.
    close(c(CheckId::HoldTorque).margin.unwrap(), 0.5, 1e-12);
    close(
        c(CheckId::HoldWindingTemperature).value.unwrap(),
        308.555_827_263_267_4,
        1e-9,
    );
    assert_eq!(c(CheckId::MotorMaxSpeed).status, CheckStatus::NotChecked);
    // Mass 0.5 + 0.3 + 0.1 housing; inertia reflected 1e-5·100².
    close(e.mass_kg.unwrap(), 0.9, 1e-12);
    close(e.reflected_inertia_kgm2.unwrap(), 0.1, 1e-12);
    assert_eq!(e.price, None, "the gearbox has no price");
    // Gearbox: T_av = 4500^⅓ = 16.51 ≤ 20; peak 20 ≤ 30; impact 30 ≤ 40; input 200 ≤ 300, 100 ≤ 150.
    close(
        c(CheckId::GearAverageTorque).margin.unwrap(),
        (20.0 - 4500f64.cbrt()) / 20.0,
        1e-12,
    );
    close(
        c(CheckId::GearRepeatedPeakTorque).margin.unwrap(),
        1.0 / 3.0,
        1e-12,
    );
    close(
        c(CheckId::GearMomentaryPeakTorque).margin.unwrap(),
        0.25,
        1e-12,
    );
    close(
        c(CheckId::GearMaxInputSpeed).margin.unwrap(),
        1.0 / 3.0,
        1e-12,
    );
    close(
        c(CheckId::GearAverageInputSpeed).margin.unwrap(),
        1.0 / 3.0,
        1e-12,
    );
    // L10 = 10 000 · (10³/4500) · (200/100) = 4444.4 h against 2000 h.
    let k = c(CheckId::GearLife);
    close(k.value.unwrap(), 40_000.0 / 9.0, 1e-6);
    close(k.margin.unwrap(), (40_000.0 / 9.0 - 2000.0) / 2000.0, 1e-9);
    assert!(e.passed());
    // The smallest margin is the envelope's.
    close(e.min_margin(), 0.0625, 1e-12);
    assert_eq!(e.limiting().unwrap().id, CheckId::TorqueSpeedEnvelope);
}

#[test]
fn a_rejected_candidate_lists_every_failing_check() {
    let p = profile();
    let req = p.requirements();
    // 20 V supply: T_s = 2.0, ω₀ = 200 → sample 1: 0.25/2 + 200/200 = 1.125 > 1.
    // L50 5000 h = L10 1000 h → 444.4 h < 2000 h.
    let s = Settings {
        supply_voltage_v: 20.0,
        ..settings()
    };
    let g = GearboxSpec {
        rated_life_h: Some(5000.0),
        life_convention: Some(LifeConvention::L50),
        ..gearbox()
    };
    let e = evaluate(&p, &req, &motor(), Some(&g), &s);
    let failed: Vec<&str> = e.failed().map(|c| c.name).collect();
    assert_eq!(failed, ["torque-speed-envelope", "gear-life-L10"]);
    close(
        e.check(CheckId::TorqueSpeedEnvelope).value.unwrap(),
        1.125,
        1e-12,
    );
    close(
        e.check(CheckId::GearLife).value.unwrap(),
        4000.0 / 9.0,
        1e-6,
    );
    // Unknown rotor inertia: rejected by default, tolerated (flagged) with the ignore policy.
    let m = MotorSpec {
        rotor_inertia_kgm2: None,
        ..motor()
    };
    let e = evaluate(&p, &req, &m, Some(&gearbox()), &settings());
    assert_eq!(
        e.check(CheckId::RotorInertia).status,
        CheckStatus::MissingData
    );
    assert!(!e.passed());
    let s = Settings {
        rotor_inertia_policy: RotorInertiaPolicy::Ignore,
        ..settings()
    };
    let e = evaluate(&p, &req, &m, Some(&gearbox()), &s);
    assert_eq!(
        e.check(CheckId::RotorInertia).status,
        CheckStatus::NotChecked
    );
    assert!(e.passed());
    // A gearbox without its input inertia is treated alike (it used to count as 0 silently);
    // the check names what is missing.
    let g = GearboxSpec {
        input_inertia_kgm2: None,
        ..gearbox()
    };
    let e = evaluate(&p, &req, &motor(), Some(&g), &settings());
    let c = e.check(CheckId::RotorInertia);
    assert_eq!(c.status, CheckStatus::MissingData);
    assert!(c.missing.contains("gearbox's input_inertia_kgm2"), "{c:?}");
    assert!(!e.passed());
    let e = evaluate(&p, &req, &motor(), Some(&g), &s);
    assert_eq!(
        e.check(CheckId::RotorInertia).status,
        CheckStatus::NotChecked
    );
    assert!(e.passed());
    // Without a gearbox (an integrated gear) nothing is missing.
    let e = evaluate(&p, &req, &motor(), None, &settings());
    assert_ne!(
        e.check(CheckId::RotorInertia).status,
        CheckStatus::MissingData
    );
}

#[test]
fn ratio_band_and_inertia_matched_optimum_by_hand() {
    let p = profile();
    let o = RatioStudyOptions {
        min_ratio: 1.0,
        max_ratio: 400.0,
        points: 200,
    };
    let st = ratio_study(&MotorDemand::of(&p), &motor(), &settings(), &o);
    // Lower edge, RMS: 211.3125/N² + 0.00625 + 2.5e-7·N² = 0.2² → N = 81.1297.
    // Upper edge, envelope at sample 1: 20/(0.8·N·2.4) + 2N/240 = 1 → N² − 120N + 1250 = 0 →
    // N = 108.4768.
    let (a, b) = st.band.unwrap();
    close(a, 81.129_663_859_33, 1e-6);
    close(b, 108.476_798_574_16, 1e-6);
    assert_eq!(st.limiting_below, Some("motor-rms-torque"));
    assert_eq!(st.limiting_above, Some("torque-speed-envelope"));
    // N* = (⟨c²⟩/⟨q̈²⟩)^¼/√J with ⟨c²⟩ = (12.5² + 25² + 8²)/4, ⟨q̈²⟩ = 2500: 170.51 — outside
    // the band (the envelope caps it).
    close(st.optimum_ratio, 170.508_602_481_555_9, 1e-9);
    assert!(!st.optimum_passes);
    assert!(st.contains(100.0) && !st.contains(120.0));
}

fn candidate(mass: f64, price: Option<f64>, margin: f64, motor: usize) -> Candidate {
    Candidate {
        motor,
        gearbox: None,
        ratio: 1.0,
        passed: true,
        mass_kg: Some(mass),
        price,
        min_margin: margin,
        rejected_by: 0,
        rms_motor_torque_nm: 0.0,
    }
}

#[test]
fn ranking_and_pareto_front() {
    let p = profile();
    let light = motor();
    // Twice the stall torque and no-load speed: envelope 0.25/4.8 + 200/480 = 0.469.
    let heavy = MotorSpec {
        key: "H".into(),
        mass_kg: Some(2.0),
        continuous_torque_nm: Some(0.4),
        stall_torque_nm: Some(4.8),
        no_load_speed_radps: Some(480.0),
        ..motor()
    };
    let slow = MotorSpec {
        key: "S".into(),
        no_load_speed_radps: Some(100.0),
        ..motor()
    };
    let motors = [heavy, light, slow];
    let gears = [gearbox()];
    let s = settings();
    let sel = select_joint(&p, &motors, &gears, &s, RankBy::Mass);
    assert_eq!(sel.candidates.len(), 3);
    assert_eq!(sel.passed(), 2);
    assert_eq!(sel.best().unwrap().motor, 1, "the lighter motor");
    assert_eq!(
        sel.rejected_counts[CheckId::TorqueSpeedEnvelope as usize],
        1
    );
    let sel = select_joint(&p, &motors, &gears, &s, RankBy::Margin);
    // Light: smallest margin 0.0625 (envelope); heavy: 0.1745 (the gearbox's average torque).
    assert_eq!(
        sel.best().unwrap().motor,
        0,
        "the heavier motor has the larger smallest margin"
    );
    close(
        sel.best().unwrap().min_margin,
        (20.0 - 4500f64.cbrt()) / 20.0,
        1e-12,
    );
    // Pareto: a (1 kg, 10, 0.1) and b (2 kg, 5, 0.1) both survive; c (2 kg, 20, 0.05) is dominated.
    let c = [
        candidate(1.0, Some(10.0), 0.1, 0),
        candidate(2.0, Some(5.0), 0.1, 1),
        candidate(2.0, Some(20.0), 0.05, 2),
        candidate(3.0, None, 0.5, 3),
    ];
    assert_eq!(pareto_front(&c, &[0, 1, 2, 3]), vec![0, 1, 3]);
}

/// The mass loop's pruned search (visit in key order, stop past the best key) returns exactly
/// the full selection's best, for every ranking, on a catalog with ties in mass and price,
/// unknown masses and prices, and demands from easy to impossible.
#[test]
fn pruned_best_equals_the_full_selections_best() {
    let mut seed = 12345u64;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let motors: Vec<MotorSpec> = (0..40)
        .map(|i| {
            let scale = 0.5 + 3.0 * next();
            MotorSpec {
                key: format!("M{i}"),
                // Masses on a 0.1 kg grid (ties), one in ten unknown.
                mass_kg: (i % 10 != 3).then(|| (1.0 + 10.0 * next()).round() / 10.0),
                price: (i % 4 != 1).then(|| (10.0 * next()).round()),
                currency: Some("EUR".into()),
                continuous_torque_nm: Some(0.2 * scale),
                stall_torque_nm: Some(2.4 * scale),
                no_load_speed_radps: Some(240.0 + 200.0 * next()),
                needs_gearbox: i % 7 != 0,
                ..motor()
            }
        })
        .collect();
    let gears: Vec<GearboxSpec> = [50.0, 80.0, 100.0, 120.0]
        .iter()
        .enumerate()
        .map(|(k, &ratio)| GearboxSpec {
            key: format!("G{k}"),
            ratio,
            mass_kg: Some(0.3 + 0.1 * (k % 2) as f64),
            price: Some(5.0),
            currency: Some("EUR".into()),
            ..gearbox()
        })
        .collect();
    let s = settings();
    let mut passing_seen = 0;
    for scale in [0.2, 0.6, 1.0, 1.6, 3.0, 50.0] {
        let base = profile();
        let p = JointProfile {
            torque_nm: base.torque_nm.iter().map(|t| t * scale).collect(),
            ..base
        };
        for rank_by in [RankBy::Mass, RankBy::Price, RankBy::Margin] {
            let full = select_joint(&p, &motors, &gears, &s, rank_by);
            passing_seen += full.passed();
            assert_eq!(
                SearchOrder::new(&motors, &gears, &s, rank_by).best(&p, &motors, &gears, &s),
                full.best().copied(),
                "scale {scale}, {rank_by:?}"
            );
        }
    }
    assert!(
        passing_seen > 20,
        "the cases must include passing candidates: {passing_seen}"
    );
}

#[test]
fn mass_feedback_converges_and_detects_oscillation() {
    let motors = [
        motor(),
        MotorSpec {
            key: "big".into(),
            mass_kg: Some(3.0),
            continuous_torque_nm: Some(1.0),
            stall_torque_nm: Some(20.0),
            ..motor()
        },
    ];
    let gears = [gearbox()];
    let s = settings();
    // Demand grows by 3 N·m per kg carried: with the 0.9 kg actuator, τ×(1 + 0.03·0.9).
    let base = profile();
    let demand = |carried: &[Option<Candidate>]| -> Result<Vec<JointProfile>, String> {
        let m: f64 = carried.iter().flatten().filter_map(|c| c.mass_kg).sum();
        let mut p = base.clone();
        for t in &mut p.torque_nm {
            *t *= 1.0 + 0.03 * m;
        }
        Ok(vec![p])
    };
    let out = mass_feedback(demand, &motors, &gears, &s, RankBy::Mass, 10, |_, _| {}).unwrap();
    assert_eq!(out.status, LoopStatus::Converged);
    assert_eq!(out.iterations.len(), 2);
    assert!(out.verified);
    assert_eq!(out.design[0].unwrap().motor, 0);
    // One pass only: its choice is the design (it used to be empty), not verified, since the
    // demand it was chosen from did not carry it.
    let one = mass_feedback(demand, &motors, &gears, &s, RankBy::Mass, 1, |_, _| {}).unwrap();
    assert_eq!(one.status, LoopStatus::MaxIterations);
    assert_eq!((one.iterations.len(), one.verified_in), (1, 0));
    assert_eq!(one.design[0].unwrap().motor, 0);
    assert!(one.design[0].unwrap().passed && !one.verified);
    // A demand that is 30 % higher only while the small actuator (0.9 kg) is carried: the small
    // motor's RMS torque √((0.2625² + 0.325² + 0.104²)/4) = 0.215 > 0.2 then fails (through a
    // gearbox with a 30 N·m average limit, T_av = 21.46, L10 2023 h), so the big one is chosen; carrying the big one the demand is back to 1× and the
    // small one is chosen again: small → big → small, a cycle of period 2.
    let demand = |carried: &[Option<Candidate>]| -> Result<Vec<JointProfile>, String> {
        let m: f64 = carried.iter().flatten().filter_map(|c| c.mass_kg).sum();
        let mut p = base.clone();
        let k = if (m - 0.9).abs() < 1e-9 { 1.3 } else { 1.0 };
        for t in &mut p.torque_nm {
            *t *= k;
        }
        Ok(vec![p])
    };
    let gears = [GearboxSpec {
        average_torque_limit_nm: Some(30.0),
        ..gearbox()
    }];
    let out = mass_feedback(demand, &motors, &gears, &s, RankBy::Mass, 10, |_, _| {}).unwrap();
    assert_eq!(out.status, LoopStatus::Oscillating { period: 2 });
    // The heaviest state of the cycle (the big motor) is the design, checked with itself on.
    assert_eq!(out.design[0].unwrap().motor, 1);
    assert!(out.verified);
}

#[test]
fn paper_peak_plus_one_sd() {
    // |T| = 1, 3 → mean 2, SD 1 → 3 + 1 = 4.
    let r = peak_plus_sd(&[1.0, -3.0]);
    close(r.peak_nm, 3.0, 1e-12);
    close(r.sd_nm, 1.0, 1e-12);
    close(r.requirement_nm, 4.0, 1e-12);
    // The paper: 1.56 N·m × 160 = 249.6 N·m ≥ 150 N·m.
    assert!(paper_sufficient(1.56, 160.0, 150.0));
    assert!(!paper_sufficient(0.227, 160.0, 44.0));
}

#[test]
fn settings_reject_a_zero_life() {
    let s = Settings {
        required_life_l10_h: 0.0,
        ..Settings::default()
    };
    let err = s.validate().unwrap_err().to_string();
    assert!(err.contains("required_life_L10_h = 0"), "{err}");
    Settings::default().validate().unwrap();
}

#[test]
fn limb_inertia_about_each_joint_is_the_parallel_axis_sum() {
    use exoforge_core::anthropometry::SubjectInput;
    use exoforge_core::anthropometry::{bundled_table, segment_parameters, BspModel, Sex};
    use exoforge_core::template::human::leg_chain;
    let params = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, Sex::Male),
        &SubjectInput::new(Sex::Male, 1.80, 80.0),
    )
    .unwrap();
    let chain = leg_chain(&params, None).unwrap();
    // Straight limb: every distal part about joint k is I_zz + m·|r|², r its CoM from the joint
    // (the joints of the segments in between summed along the zero pose).
    let about = |k: usize| -> f64 {
        let mut origin = exoforge_core::spatial::Vec3::zeros();
        let mut total = 0.0;
        for s in &chain.segments[k + 1..] {
            for p in &s.parts {
                let r = origin + exoforge_core::spatial::Vec3::new(p.com_m[0], p.com_m[1], 0.0);
                total += p.inertia_com_kgm2[2] + p.mass_kg * (r.x * r.x + r.y * r.y);
            }
            origin += s.distal_joint_m;
        }
        total
    };
    let h = chain.distal_inertia_kgm2().unwrap();
    for (k, h) in h.iter().enumerate() {
        close(*h, about(k), 1e-12);
    }
    // An 80 kg man's straight leg about the hip ≈ 3 kg·m² (thigh 0.5, shank 1.4, foot 0.9 by
    // their masses and distances); the foot alone about the ankle ≈ 0.015 kg·m².
    let h = chain.distal_inertia_kgm2().unwrap();
    assert!((2.5..3.5).contains(&h[0]) && h[2] < 0.03, "{h:?}");
}

#[test]
fn prices_add_only_within_one_known_currency() {
    let p = profile();
    let req = p.requirements();
    let s = settings();
    let m = |c: Option<&str>| MotorSpec {
        price: Some(100.0),
        currency: c.map(String::from),
        ..motor()
    };
    let g = |c: Option<&str>| GearboxSpec {
        price: Some(50.0),
        currency: c.map(String::from),
        ..gearbox()
    };
    for (mc, gc, want) in [
        (Some("EUR"), Some("EUR"), Some(150.0)),
        (Some("EUR"), Some("USD"), None),
        (Some("EUR"), None, None),
        (None, None, None),
    ] {
        let e = evaluate(&p, &req, &m(mc), Some(&g(gc)), &s);
        assert_eq!(e.price, want, "{mc:?} + {gc:?}");
    }
    // A part alone keeps its price.
    assert_eq!(evaluate(&p, &req, &m(None), None, &s).price, Some(100.0));
    let counts = price_currencies(
        &[
            m(Some("EUR")),
            m(Some("USD")),
            MotorSpec {
                price: None,
                ..motor()
            },
        ],
        &[g(Some("EUR")), g(None)],
    );
    assert_eq!(
        counts,
        vec![(None, 1), (Some("EUR".into()), 2), (Some("USD".into()), 1)]
    );
}
