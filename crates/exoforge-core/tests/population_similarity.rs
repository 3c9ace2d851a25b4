//! The similarity law of population torques (population::similarity) against each person's own
//! RNEA: with a measured ground reaction (floating base, scaled GRF and hip trajectory) and with
//! the support/swing model, dynamic and static, both BSP tables; a person who is not a scaled
//! copy falls back to the RNEA bit for bit.

use exoforge_core::anthropometry::{bundled_table, BspModel, Sex};
use exoforge_core::gait::cycle::{Cycle, TrialGround};
use exoforge_core::gait::phases::{Coordinate, DynamicsMode, GaitEvents, GroundReaction, LegState};
use exoforge_core::population::sample::SplitMix64;
use exoforge_core::population::similarity::{SimilarReference, REFERENCE_PERSON};
use exoforge_core::population::{
    evaluate_subject, evaluate_subject_by_similarity, Scratch, Subject,
};

/// A walking-like stride: sinusoidal joint angles, a bobbing hip trajectory and trunk, and (if
/// `ground`) a stance-phase ground reaction whose centre of pressure rolls forward.
fn cycle(mode: DynamicsMode, ground: bool) -> Cycle {
    let n = 70;
    let period = 1.05;
    let time: Vec<f64> = (0..n).map(|i| period * i as f64 / n as f64).collect();
    let w = std::f64::consts::TAU / period;
    let c = |offset: f64, amp: f64, t: f64, ph: f64| Coordinate {
        q: offset + amp * (w * t + ph).sin(),
        qd: amp * w * (w * t + ph).cos(),
        qdd: -amp * w * w * (w * t + ph).sin(),
    };
    let states = time
        .iter()
        .map(|&t| LegState {
            hip: c(0.1, 0.4, t, 0.0),
            knee: c(0.5, 0.5, t, 1.0),
            ankle: c(0.0, 0.2, t, 2.0),
            trunk: c(-0.05, 0.03, t, 0.5),
            hip_x: Coordinate {
                q: 1.3 * t + 0.01 * (2.0 * w * t).sin(),
                qd: 1.3 + 0.02 * w * (2.0 * w * t).cos(),
                qdd: -0.04 * w * w * (2.0 * w * t).sin(),
            },
            hip_y: c(0.92, 0.02, t, 0.3),
        })
        .collect();
    let events = GaitEvents {
        heel_strike: 0.0,
        toe_off: 0.62,
    };
    let cycle = Cycle::new("synthetic", states, &time, Some(period), events, mode).unwrap();
    if !ground {
        return cycle;
    }
    let reactions = time
        .iter()
        .map(|&t| {
            let f = t / period;
            (f < 0.62).then(|| GroundReaction {
                force_n: [
                    80.0 * (f * 10.0).sin(),
                    700.0 * (std::f64::consts::PI * f / 0.62).sin() + 5.0,
                ],
                cop_m: [1.3 * 0.31 + 0.25 * f, 0.0],
                free_moment_nm: 1.5 * f,
            })
        })
        .collect();
    cycle
        .with_ground(TrialGround {
            reactions,
            supported_mass_kg: 54.3,
            trial_leg_length_m: 0.73,
        })
        .unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()) + 1e-13
}

#[test]
fn similarity_law_equals_each_persons_own_rnea() {
    let mut rng = SplitMix64::new(21);
    for (mode, ground) in [
        (DynamicsMode::Dynamic, true),
        (DynamicsMode::Static, true),
        (DynamicsMode::Dynamic, false),
        (DynamicsMode::Static, false),
    ] {
        let cycle = cycle(mode, ground);
        for model in BspModel::ALL {
            for sex in [Sex::Male, Sex::Female] {
                let table = bundled_table(model, sex);
                let reference = SimilarReference::new(&table, sex, &cycle).unwrap();
                let mut scratch = Scratch::default();
                for i in 0..60 {
                    let stature = 1.4 + 0.7 * rng.next_f64();
                    let mass = 40.0 + 110.0 * rng.next_f64();
                    let s = Subject::new(i, sex, stature, mass);
                    let fast = evaluate_subject_by_similarity(
                        &s,
                        &table,
                        &reference,
                        &cycle,
                        &mut scratch,
                    )
                    .unwrap();
                    let direct = evaluate_subject(&s, &table, None, &cycle, &mut scratch).unwrap();
                    assert!(fast.by_similarity && !direct.by_similarity);
                    assert_eq!(fast.segment_mass_kg, direct.segment_mass_kg);
                    for (a, b) in fast.joints.iter().zip(&direct.joints) {
                        for (x, y) in [
                            (a.peak_torque_nm, b.peak_torque_nm),
                            (a.rms_torque_nm, b.rms_torque_nm),
                            (a.peak_speed_radps, b.peak_speed_radps),
                            (a.peak_power_w, b.peak_power_w),
                        ] {
                            assert!(close(x, y), "{mode:?} ground {ground} {model:?} {sex}: {x} vs {y} ({stature} m, {mass} kg)");
                        }
                    }
                    // Not a trivial identity: torques differ between people.
                    assert!(direct.joints[0].peak_torque_nm > 0.0);
                }
            }
        }
    }
}

#[test]
fn a_person_who_is_not_a_scaled_copy_gets_their_own_rnea() {
    let cycle = cycle(DynamicsMode::Dynamic, true);
    let table = bundled_table(BspModel::DeLeva1996, Sex::Male);
    let reference = SimilarReference::new(&table, Sex::Male, &cycle).unwrap();
    let mut s = Subject::new(3, Sex::Male, 1.8, 80.0);
    s.thigh_m = Some(0.47);
    let mut scratch = Scratch::default();
    let fast =
        evaluate_subject_by_similarity(&s, &table, &reference, &cycle, &mut scratch).unwrap();
    let direct = evaluate_subject(&s, &table, None, &cycle, &mut scratch).unwrap();
    assert!(!fast.by_similarity);
    assert_eq!(fast.joints, direct.joints);
    // The reference person itself: ratios 1, 1 and their own torques.
    let (h, m) = REFERENCE_PERSON;
    let r = Subject::new(0, Sex::Male, h, m);
    let fast =
        evaluate_subject_by_similarity(&r, &table, &reference, &cycle, &mut scratch).unwrap();
    let direct = evaluate_subject(&r, &table, None, &cycle, &mut scratch).unwrap();
    assert!(fast.by_similarity);
    for (a, b) in fast.joints.iter().zip(&direct.joints) {
        assert!(
            close(a.peak_torque_nm, b.peak_torque_nm) && close(a.rms_torque_nm, b.rms_torque_nm)
        );
    }
    // Errors are the same as the RNEA path's.
    let bad = Subject::new(9, Sex::Male, 3.0, 80.0);
    let e =
        evaluate_subject_by_similarity(&bad, &table, &reference, &cycle, &mut scratch).unwrap_err();
    assert!(e.contains("subject 9"), "{e}");
}
