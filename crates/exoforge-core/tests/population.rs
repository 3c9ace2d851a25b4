//! Population: sampling reproducibility, statistics against a direct computation, coverage.

use exoforge_core::anthropometry::{bundled_table, BspModel, Sex};
use exoforge_core::gait::cycle::Cycle;
use exoforge_core::gait::phases::{Coordinate, DynamicsMode, GaitEvents, LegState};
use exoforge_core::population::coverage::{wilson_interval, Capability, CoverageCounter};
use exoforge_core::population::sample::{PopulationModel, Sampling, SexModel, SplitMix64};
use exoforge_core::population::stats::{percentile_sorted, Accumulator};
use exoforge_core::population::{evaluate_subject, Scratch, Subject};
use exoforge_core::sizing::{JointProfile, Requirements};

fn model(sampling: Sampling) -> PopulationModel {
    let mut rng = SplitMix64::new(7);
    let rows = |h0: f64, m0: f64, rng: &mut SplitMix64| {
        (0..500)
            .map(|_| {
                let (a, b) = rng.normal_pair();
                (h0 + 0.07 * a, m0 * (0.2 * (0.5 * a + 0.8 * b)).exp())
            })
            .collect::<Vec<_>>()
    };
    let male = SexModel::fit("m", rows(1.75, 85.0, &mut rng)).unwrap();
    let female = SexModel::fit("f", rows(1.61, 74.0, &mut rng)).unwrap();
    PopulationModel::new(Some(male), Some(female), 0.5, sampling).unwrap()
}

#[test]
fn sampling_is_reproducible_and_order_independent() {
    for sampling in [Sampling::LogNormal, Sampling::Empirical] {
        let m = model(sampling);
        let forward: Vec<Subject> = (0..200).map(|i| m.sample(42, i)).collect();
        let backward: Vec<Subject> = (0..200).rev().map(|i| m.sample(42, i)).collect();
        for (a, b) in forward.iter().zip(backward.iter().rev()) {
            assert_eq!(a, b);
        }
        let other: Vec<Subject> = (0..200).map(|i| m.sample(43, i)).collect();
        assert_ne!(forward, other);
    }
}

#[test]
fn lognormal_sampling_reproduces_the_fit() {
    let m = model(Sampling::LogNormal);
    let male = m.male.clone().unwrap();
    let subjects: Vec<Subject> = (0..40_000)
        .map(|i| m.sample(1, i))
        .filter(|s| s.sex == Sex::Male)
        .collect();
    let rows: Vec<(f64, f64)> = subjects
        .iter()
        .map(|s| (s.stature_m, s.body_mass_kg))
        .collect();
    let n = rows.len() as f64;
    assert!(
        (n / 40_000.0 - 0.5).abs() < 0.02,
        "male share {}",
        n / 40_000.0
    );
    let fit = SexModel::fit("sampled", rows).unwrap();
    assert!((fit.stature_mean_m - male.stature_mean_m).abs() < 0.002);
    assert!((fit.stature_sd_m / male.stature_sd_m - 1.0).abs() < 0.03);
    assert!((fit.ln_mass_mean - male.ln_mass_mean).abs() < 0.005);
    assert!((fit.ln_mass_sd / male.ln_mass_sd - 1.0).abs() < 0.03);
    assert!((fit.correlation - male.correlation).abs() < 0.03);
    // Log-normal mass: right-skewed, mean above median.
    let mut masses: Vec<f64> = subjects.iter().map(|s| s.body_mass_kg).collect();
    masses.sort_by(f64::total_cmp);
    let mean = masses.iter().sum::<f64>() / masses.len() as f64;
    assert!(mean > percentile_sorted(&masses, 0.5));
}

#[test]
fn accumulator_matches_direct_computation() {
    let values = [3.0, 1.5, 7.25, 2.0, 9.0, 4.5, 4.5, 0.75];
    let mut a = Accumulator::new();
    values.iter().for_each(|&v| a.push(v));
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let s = a.summary(&[0.0, 0.25, 0.5, 0.9, 1.0]);
    assert_eq!(s.n, 8);
    assert!((s.mean - mean).abs() < 1e-12);
    assert!((s.sd - sd).abs() < 1e-12);
    assert_eq!((s.min, s.max), (0.75, 9.0));
    // Sorted: 0.75 1.5 2 3 4.5 4.5 7.25 9; type 7: h = p (n − 1).
    let expected = [0.75, 1.875, 3.75, 7.775, 9.0];
    for (got, want) in s.percentiles.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
}

#[test]
fn histogram_percentiles_beyond_the_exact_cap_are_within_a_bin() {
    let mut a = Accumulator::new();
    let n = exoforge_core::population::stats::EXACT_CAP + 50_000;
    let mut rng = SplitMix64::new(3);
    let mut all = Vec::with_capacity(n);
    for _ in 0..n {
        let v = 50.0 * (0.3 * rng.normal_pair().0).exp();
        a.push(v);
        all.push(v);
    }
    assert!(!a.is_exact());
    all.sort_by(f64::total_cmp);
    for p in [0.05, 0.5, 0.95, 0.99] {
        let exact = percentile_sorted(&all, p);
        let approx = a.percentile(p);
        assert!(
            (approx / exact - 1.0).abs() < 0.002,
            "P{p}: {approx} vs {exact}"
        );
    }
}

fn synthetic_cycle() -> (Cycle, Vec<f64>) {
    let n = 60;
    let period = 1.1;
    let time: Vec<f64> = (0..n).map(|i| period * i as f64 / n as f64).collect();
    let w = std::f64::consts::TAU / period;
    let c = |amp: f64, t: f64, ph: f64| Coordinate {
        q: amp * (w * t + ph).sin(),
        qd: amp * w * (w * t + ph).cos(),
        qdd: -amp * w * w * (w * t + ph).sin(),
    };
    let states = time
        .iter()
        .map(|&t| LegState {
            hip: c(0.4, t, 0.0),
            knee: Coordinate {
                q: 0.5 + c(0.5, t, 1.0).q,
                ..c(0.5, t, 1.0)
            },
            ankle: c(0.2, t, 2.0),
            ..Default::default()
        })
        .collect();
    let events = GaitEvents {
        heel_strike: 0.0,
        toe_off: 0.6,
    };
    let cycle = Cycle::new(
        "synthetic",
        states,
        &time,
        Some(period),
        events,
        DynamicsMode::Dynamic,
    )
    .unwrap();
    (cycle, time)
}

#[test]
fn subject_requirements_equal_the_sizing_requirements() {
    let (cycle, time) = synthetic_cycle();
    let table = bundled_table(BspModel::DeLeva1996, Sex::Male);
    let subject = Subject::new(0, Sex::Male, 1.78, 82.0);
    let r = evaluate_subject(&subject, &table, None, &cycle, &mut Scratch::default()).unwrap();
    // Recompute hip torques sample by sample with the same model and compare with sizing.
    let params = exoforge_core::anthropometry::segment_parameters(
        &table,
        &exoforge_core::anthropometry::SubjectInput::new(Sex::Male, 1.78, 82.0),
    )
    .unwrap();
    let chain = exoforge_core::template::human::leg_chain(&params, None).unwrap();
    let g =
        exoforge_core::spatial::Vec3::new(0.0, -exoforge_core::model::STANDARD_GRAVITY_MPS2, 0.0);
    let mut leg = exoforge_core::gait::phases::LegDynamics::new(&chain, g).unwrap();
    let mut torques = [vec![], vec![], vec![]];
    for (s, share) in cycle.states.iter().zip(&cycle.shares) {
        let t = leg.support_swing(s, *share, DynamicsMode::Dynamic);
        torques[0].push(t.hip_nm);
        torques[1].push(t.knee_nm);
        torques[2].push(t.ankle_nm);
    }
    for k in 0..3 {
        let qd: Vec<f64> = cycle
            .states
            .iter()
            .map(|s| [s.hip.qd, s.knee.qd, s.ankle.qd][k])
            .collect();
        let p = JointProfile::new(
            "j",
            time.clone(),
            &torques[k],
            qd,
            vec![0.0; time.len()],
            Some(1.1),
            0.0,
            1.0,
            1.0,
        )
        .unwrap();
        let req = Requirements::of(&p);
        let d = r.joints[k];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(d.peak_torque_nm, req.peak_torque_nm));
        assert!(close(d.rms_torque_nm, req.rms_torque_nm));
        assert!(close(d.peak_speed_radps, req.peak_speed_radps));
        assert!(close(d.peak_power_w, req.peak_power_w));
    }
    assert!(
        (r.segment_mass_kg[0]
            - params
                .segment(exoforge_core::anthropometry::Segment::Thigh)
                .unwrap()
                .mass_kg)
            .abs()
            < 1e-12
    );
}

#[test]
fn coverage_of_a_median_set_is_partial_and_the_scale_reaches_the_target() {
    let (cycle, _) = synthetic_cycle();
    let m = model(Sampling::LogNormal);
    let tables = [
        bundled_table(BspModel::DeLeva1996, Sex::Male),
        bundled_table(BspModel::DeLeva1996, Sex::Female),
    ];
    let mut scratch = Scratch::default();
    let results: Vec<_> = (0..2000)
        .map(|i| {
            let s = m.sample(5, i);
            let t = &tables[usize::from(s.sex == Sex::Female)];
            evaluate_subject(&s, t, None, &cycle, &mut scratch).unwrap()
        })
        .collect();
    let median = Subject::new(0, Sex::Male, 1.75, 85.0);
    let r50 = evaluate_subject(&median, &tables[0], None, &cycle, &mut scratch).unwrap();
    let cap = Capability::from_demands(&r50.joints, 1.0);
    let mut counter = CoverageCounter::new(cap);
    results.iter().for_each(|r| counter.push(r));
    let rep = counter.report(0.95);
    assert!(rep.share > 0.2 && rep.share < 0.9, "share {}", rep.share);
    assert!(rep.ci95_low < rep.share && rep.share < rep.ci95_high);
    assert!(rep.binding_check.is_some());
    // Scaling the set by the reported factor covers ≥ 95 %.
    let mut scaled =
        CoverageCounter::new(Capability::from_demands(&r50.joints, rep.scale_for_target));
    results.iter().for_each(|r| scaled.push(r));
    let share = scaled.report(0.95).share;
    assert!((0.949..=0.96).contains(&share), "scaled share {share}");
}

#[test]
fn wilson_interval_known_values() {
    // 50 of 100 at z = 1.96: 0.4038 – 0.5962.
    let (lo, hi) = wilson_interval(50, 100, 1.959_963_984_540_054);
    assert!((lo - 0.4038).abs() < 1e-4 && (hi - 0.5962).abs() < 1e-4);
    let (lo, hi) = wilson_interval(0, 10, 1.96);
    assert_eq!(lo, 0.0);
    assert!(hi > 0.2 && hi < 0.35);
}

#[test]
fn impossible_subjects_are_errors_not_panics() {
    let (cycle, _) = synthetic_cycle();
    let table = bundled_table(BspModel::DeLeva1996, Sex::Male);
    for (h, m) in [(0.0, 80.0), (1.8, -1.0), (f64::NAN, 80.0), (3.0, 80.0)] {
        let s = Subject::new(9, Sex::Male, h, m);
        let e = evaluate_subject(&s, &table, None, &cycle, &mut Scratch::default()).unwrap_err();
        assert!(e.contains("subject 9"), "{e}");
    }
}

/// Data the log-normal fit cannot sample from are refused, or sampled without a hang: statures
/// in centimetres are refused by row with the allowed range (every draw would have fallen outside
/// it and the sampler looped for ever); rows without spread (a correlation of 0/0) give their
/// one value.
#[test]
fn degenerate_or_mis_scaled_population_data_neither_hang_nor_pass_silently() {
    let cm = SexModel::fit("cm.csv", vec![(175.0, 80.0), (180.0, 85.0), (165.0, 60.0)]);
    let e = cm.unwrap_err();
    assert!(
        e.contains("cm.csv") && e.contains("row 0") && e.contains("0.5 to 2.5 m"),
        "{e}"
    );
    let same = SexModel::fit("same", vec![(1.8, 80.0); 5]).unwrap();
    assert_eq!(same.correlation, 0.0);
    let model = PopulationModel::new(Some(same), None, 1.0, Sampling::LogNormal).unwrap();
    for index in 0..100 {
        let s = model.sample(7, index);
        assert!((s.stature_m - 1.8).abs() < 1e-12 && (s.body_mass_kg - 80.0).abs() < 1e-9);
    }
}
