//! The whole drivetrain selection for one person: every bundled motor × gearbox
//! (data/actuators, parsed here without the catalog crate), at both actuated joints, with the
//! mass-feedback loop (torques recomputed with the chosen actuators on the model) — the work of
//! `exoforge design` minus start-up, I/O and the ratio study (timed separately).
//!
//! Person: 1.75 m, 78 kg male (de Leva), Winter's walking angles (data/examples/
//! winter_walking_angles.csv, 0.987 s stride), support/swing model, the example exoskeleton's
//! frames and payload.

use criterion::{criterion_group, criterion_main, Criterion};
use exoforge_core::anthropometry::{
    bundled_table, segment_parameters, BspModel, Sex, SubjectInput,
};
use exoforge_core::exoskeleton::{Actuator, Exoskeleton, MassElement, Mount};
use exoforge_core::gait::phases::{
    support_share, Coordinate, DynamicsMode, GaitEvents, LegDynamics, LegState,
};
use exoforge_core::motion::derivative;
use exoforge_core::sizing::{
    mass_feedback, ratio_study, Candidate, GearboxSpec, JointProfile, MotorDemand, MotorSpec,
    RankBy, RatioStudyOptions, Settings,
};
use exoforge_core::spatial::Vec3;
use exoforge_core::template::human::leg_chain;
use exoforge_core::template::SagittalChain;
use std::collections::HashMap;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");

/// RFC 4180 fields of one line (quotes, doubled quotes, commas inside quotes).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

fn table(file: &str) -> Vec<HashMap<String, String>> {
    let text =
        std::fs::read_to_string(format!("{ROOT}data/actuators/{file}")).expect("bundled CSV");
    let mut lines = text.lines();
    let header = fields(lines.next().unwrap());
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| header.iter().cloned().zip(fields(l)).collect())
        .collect()
}

/// The first non-empty of `cols` (name, factor to SI).
fn get(row: &HashMap<String, String>, cols: &[(&str, f64)]) -> Option<f64> {
    cols.iter().find_map(|(c, k)| {
        row.get(*c)
            .filter(|v| !v.is_empty())
            .and_then(|v| v.parse::<f64>().ok())
            .map(|v| v * k)
    })
}

const RPM: f64 = std::f64::consts::PI / 30.0;

fn motors() -> Vec<MotorSpec> {
    table("motors.csv")
        .iter()
        .map(|r| {
            let n = get(r, &[("integrated_ratio", 1.0)]);
            let k = n.unwrap_or(1.0);
            MotorSpec {
                key: r["part"].clone(),
                kind: r["kind"].clone(),
                nominal_voltage_v: get(r, &[("nominal_voltage_V", 1.0)]),
                no_load_speed_radps: get(r, &[("no_load_speed_rpm", RPM)]),
                continuous_torque_nm: get(
                    r,
                    &[
                        ("nominal_torque_mNm", 1e-3),
                        ("continuous_stall_torque_mNm", 1e-3),
                    ],
                ),
                stall_torque_nm: get(r, &[("stall_torque_mNm", 1e-3)]),
                peak_torque_nm: get(r, &[("peak_torque_mNm", 1e-3)]),
                max_speed_radps: get(r, &[("max_speed_rpm", RPM)]),
                torque_constant_nm_per_a: get(r, &[("torque_constant_mNm_per_A", 1e-3)])
                    .map(|v| v * k),
                terminal_resistance_ohm: get(r, &[("terminal_resistance_ohm", 1.0)]),
                rotor_inertia_kgm2: get(r, &[("rotor_inertia_gcm2", 1e-7)]).map(|v| v * k * k),
                thermal_resistance_winding_housing_k_per_w: get(
                    r,
                    &[("thermal_resistance_winding_housing_K_per_W", 1.0)],
                ),
                thermal_resistance_housing_ambient_k_per_w: get(
                    r,
                    &[("thermal_resistance_housing_ambient_K_per_W", 1.0)],
                ),
                max_winding_temperature_k: get(r, &[("max_winding_temperature_degC", 1.0)])
                    .map(|c| c + 273.15),
                mass_kg: get(r, &[("mass_g", 1e-3)]),
                price: get(r, &[("price", 1.0)]),
                currency: None,
                needs_gearbox: n.is_none(),
            }
        })
        .collect()
}

fn gearboxes() -> Vec<GearboxSpec> {
    table("gearboxes.csv")
        .iter()
        .map(|r| GearboxSpec {
            key: r["part"].clone(),
            kind: r["kind"].clone(),
            ratio: get(r, &[("ratio", 1.0)]).unwrap(),
            efficiency: get(r, &[("efficiency_pct", 0.01)]),
            average_torque_limit_nm: get(r, &[("average_torque_limit_Nm", 1.0)]),
            repeated_peak_torque_nm: get(r, &[("repeated_peak_torque_Nm", 1.0)]),
            momentary_peak_torque_nm: get(r, &[("momentary_peak_torque_Nm", 1.0)]),
            max_input_speed_radps: get(r, &[("max_input_speed_rpm", RPM)]),
            average_input_speed_radps: get(r, &[("average_input_speed_rpm", RPM)]),
            input_inertia_kgm2: get(r, &[("input_inertia_kgcm2", 1e-4)]),
            rated_torque_nm: get(r, &[("rated_torque_Nm", 1.0)]),
            rated_input_speed_radps: get(r, &[("rated_input_speed_rpm", RPM)]),
            rated_life_h: Some(7000.0),
            life_convention: None,
            life_assumed: true,
            mass_kg: get(r, &[("mass_kg", 1.0)]),
            price: None,
            currency: None,
        })
        .collect()
}

struct Case {
    chain: SagittalChain,
    time: Vec<f64>,
    states: Vec<LegState>,
    events: GaitEvents,
    exo: Exoskeleton,
}

fn element(mass_kg: f64, along_m: f64, normal_m: f64, inertia_kgm2: f64) -> MassElement {
    MassElement {
        mass_kg,
        along_m,
        normal_m,
        inertia_kgm2,
    }
}

fn case() -> Case {
    let text =
        std::fs::read_to_string(format!("{ROOT}data/examples/winter_walking_angles.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = fields(lines.next().unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| fields(l).iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let period = 0.987;
    let time: Vec<f64> = rows
        .iter()
        .map(|r| r[col("gait_cycle_pct")] / 100.0 * period)
        .collect();
    let series = |name: &str, sign: f64| -> [Vec<f64>; 3] {
        let q: Vec<f64> = rows
            .iter()
            .map(|r| sign * r[col(name)].to_radians())
            .collect();
        let mut qd = vec![0.0; q.len()];
        let mut qdd = vec![0.0; q.len()];
        derivative(&time, &q, Some(period), &mut qd);
        derivative(&time, &qd, Some(period), &mut qdd);
        [q, qd, qdd]
    };
    let (h, k, a, t) = (
        series("hip_flexion_deg", 1.0),
        series("knee_flexion_deg", 1.0),
        series("ankle_dorsiflexion_deg", 1.0),
        series("trunk_flexion_deg", -1.0),
    );
    let c = |s: &[Vec<f64>; 3], i: usize| Coordinate {
        q: s[0][i],
        qd: s[1][i],
        qdd: s[2][i],
    };
    let states = (0..time.len())
        .map(|i| LegState {
            hip: c(&h, i),
            knee: c(&k, i),
            ankle: c(&a, i),
            trunk: c(&t, i),
            ..Default::default()
        })
        .collect();
    let subject = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, Sex::Male),
        &SubjectInput::new(Sex::Male, 1.75, 78.0),
    )
    .unwrap();
    let exo = Exoskeleton {
        name: "example".into(),
        frames: vec![
            ("pelvis".into(), element(2.0, 0.05, -0.08, 0.02)),
            ("thigh".into(), element(1.2, 0.18, 0.06, 0.012)),
            ("shank".into(), element(0.9, 0.16, 0.05, 0.008)),
            ("foot".into(), element(0.4, 0.05, -0.03, 0.0)),
        ],
        actuators: vec![],
        payload: Some(element(5.0, 0.30, -0.15, 0.05)),
    };
    Case {
        chain: leg_chain(&subject, None).unwrap(),
        time,
        states,
        events: GaitEvents {
            heel_strike: 0.0,
            toe_off: 0.6089,
        },
        exo,
    }
}

fn demand(case: &Case, carried: &[Option<Candidate>]) -> Result<Vec<JointProfile>, String> {
    let mut exo = case.exo.clone();
    for (joint, c) in ["hip", "knee"].iter().zip(carried) {
        if let Some(m) = c.and_then(|c| c.mass_kg) {
            exo.actuators.push(Actuator {
                joint: joint.to_string(),
                body: element(m, 0.0, 0.0, 0.0015 * m),
                mount: Mount::Proximal,
                reflected_inertia_kgm2: 0.0,
                role: Default::default(),
            });
        }
    }
    let mut chain = case.chain.clone();
    exo.apply(&mut chain).map_err(|e| e.to_string())?;
    let mut leg =
        LegDynamics::new(&chain, Vec3::new(0.0, -9.81, 0.0)).map_err(|e| e.to_string())?;
    let period = 0.987;
    let (mut hip, mut knee) = (Vec::new(), Vec::new());
    for (i, s) in case.states.iter().enumerate() {
        let share = support_share((case.time[i] / period).rem_euclid(1.0), case.events);
        let t = leg.support_swing(s, share, DynamicsMode::Dynamic);
        hip.push(t.hip_nm);
        knee.push(t.knee_nm);
    }
    let profile = |name: &str, tau: &[f64], pick: fn(&LegState) -> Coordinate| {
        let (qd, qdd) = case
            .states
            .iter()
            .map(|s| (pick(s).qd, pick(s).qdd))
            .unzip();
        JointProfile::new(
            name,
            case.time.clone(),
            tau,
            qd,
            qdd,
            Some(period),
            0.0,
            1.0,
            1.0,
        )
        .map_err(|e| e.to_string())
    };
    Ok(vec![
        profile("hip", &hip, |s| s.hip)?,
        profile("knee", &knee, |s| s.knee)?,
    ])
}

fn bench(c: &mut Criterion) {
    let (motors, gears, case) = (motors(), gearboxes(), case());
    let s = Settings::default();
    let combos: usize = motors
        .iter()
        .map(|m| if m.needs_gearbox { gears.len() } else { 1 })
        .sum();
    let out = mass_feedback(
        |x: &[Option<Candidate>]| demand(&case, x),
        &motors,
        &gears,
        &s,
        RankBy::Mass,
        10,
        |_, _| {},
    )
    .unwrap();
    eprintln!(
        "sizing bench: {} motors, {} gearboxes, {combos} combinations per joint, {} samples, {} mass-loop iterations ({:?})",
        motors.len(),
        gears.len(),
        case.time.len(),
        out.iterations.len(),
        out.status
    );
    c.bench_function("design_one_person_all_combinations_with_mass_loop", |b| {
        b.iter(|| {
            mass_feedback(
                |x: &[Option<Candidate>]| demand(&case, x),
                &motors,
                &gears,
                &s,
                RankBy::Mass,
                10,
                |_, _| {},
            )
            .unwrap()
        })
    });
    let profiles = demand(&case, &[None, None]).unwrap();
    let o = RatioStudyOptions::default();
    c.bench_function("ratio_study_all_motors_both_joints", |b| {
        b.iter(|| {
            profiles
                .iter()
                .flat_map(|p| {
                    let demand = MotorDemand::of(p);
                    motors
                        .iter()
                        .filter(|m| m.needs_gearbox)
                        .map(|m| ratio_study(&demand, m, &s, &o))
                        .collect::<Vec<_>>()
                })
                .count()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
