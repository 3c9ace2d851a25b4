//! The ground reaction of motions without force data (issue 16): estimated from the kinematics
//! by default, the support/swing model on request, foot events cutting a multi-stride recording,
//! and the estimate's accuracy carried into every result built on it.

use exoforge_core::motion::GaitEventKind;
use exoforge_io::design_toml::DesignFile;
use exoforge_study::design::DesignModel;
use exoforge_study::ground::ESTIMATE_ACCURACY;
use exoforge_study::motion::{EventsSource, StrideSource};
use exoforge_study::population::PopulationSetup;
use exoforge_study::study::GroundSource;
use exoforge_study::{MotionSpec, Study, StudyOptions, TorqueMethod};

fn prepared(motion: MotionSpec, method: TorqueMethod) -> exoforge_study::Prepared {
    Study {
        motion,
        options: StudyOptions {
            method,
            ..Default::default()
        },
        ..Default::default()
    }
    .prepare()
    .unwrap()
}

fn peaks(t: &[[f64; 3]]) -> [f64; 3] {
    std::array::from_fn(|j| t.iter().map(|x| x[j].abs()).fold(0.0, f64::max))
}

/// RMS difference per joint as % of the reference's peak.
fn rms_percent_of_peak(got: &[[f64; 3]], want: &[[f64; 3]]) -> [f64; 3] {
    let p = peaks(want);
    std::array::from_fn(|j| {
        let sum: f64 = got
            .iter()
            .zip(want)
            .map(|(g, w)| (g[j] - w[j]).powi(2))
            .sum();
        100.0 * (sum / got.len() as f64).sqrt() / p[j]
    })
}

/// Winter's stride as angles only (no hip path, no force plate) against the same stride with its
/// measured ground reaction. The estimate's figures (docs/ground_estimate.md) are asserted at the
/// values reached; the support/swing model's, which the review found implausible, beside them.
#[test]
fn angle_only_winter_stride_uses_the_estimate_and_stays_near_the_measured_result() {
    let measured = Study::default().prepare().unwrap();
    assert!(matches!(measured.ground, GroundSource::Measured { .. }));
    let reference = measured.joint_torques(None).unwrap();

    let angles = MotionSpec::named("winter-walking-angles");
    let estimated = prepared(angles.clone(), TorqueMethod::Exoforge);
    match &estimated.ground {
        GroundSource::Estimated {
            body_mass_kg,
            hip_reconstructed,
            ..
        } => {
            // Winter's own legs and the table's upper body scaled to the rest of 56.7 kg.
            assert!((body_mass_kg - 56.7).abs() < 1e-9, "{body_mass_kg}");
            assert!(hip_reconstructed);
        }
        other => panic!("{other:?}"),
    }
    assert!(estimated.notes.iter().any(|n| n == ESTIMATE_ACCURACY));
    let got = estimated.joint_torques(None).unwrap();
    assert_eq!(got.len(), reference.len());
    let e = rms_percent_of_peak(&got, &reference);
    let (pg, pr) = (peaks(&got), peaks(&reference));
    println!("estimate vs measured: RMS % of peak {e:.1?}, peaks {pg:.1?} vs {pr:.1?}");
    // Reached: RMS 31.3 / 34.2 / 19.1 % of peak; peaks 38.0 / 54.5 / 69.5 against 60.9 / 41.5 /
    // 82.1 N·m (support/swing: 99 / 246 / 185 %, peaks 138 / 283 / 472 N·m).
    assert!(e[0] < 33.0 && e[1] < 36.0 && e[2] < 21.0, "{e:?}");
    for (j, bound) in [(0, 0.45), (1, 0.40), (2, 0.20)] {
        assert!(
            ((pg[j] - pr[j]) / pr[j]).abs() < bound,
            "{j}: {pg:?} {pr:?}"
        );
    }

    let support_swing = prepared(angles, TorqueMethod::SupportSwing);
    assert_eq!(support_swing.ground, GroundSource::SupportSwing);
    let ss = support_swing.joint_torques(None).unwrap();
    let es = rms_percent_of_peak(&ss, &reference);
    println!(
        "support/swing vs measured: RMS % of peak {es:.1?}, peaks {:.1?}",
        peaks(&ss)
    );
    // The estimate is closer at every joint.
    for j in 0..3 {
        assert!(e[j] < es[j], "{j}: {e:?} vs {es:?}");
    }
}

/// `--method support-swing` ignores even a measured reaction; the default uses it.
#[test]
fn support_swing_is_the_papers_model_whatever_the_motion_holds() {
    let p = prepared(MotionSpec::default(), TorqueMethod::SupportSwing);
    assert_eq!(p.ground, GroundSource::SupportSwing);
    assert!(p.cycle.ground.is_none());
    assert!(p.notes.iter().any(|n| n.contains("support/swing model")));
}

/// A recording of three strides with no events and no declared cycle: the foot events detected
/// from the kinematics cut its first stride (Winter's 0.987 s), instead of the whole recording.
#[test]
fn foot_events_cut_a_multi_stride_recording_without_events() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/examples/winter_walking_angles.csv"
    ))
    .unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    let period_s = 0.987;
    let n = rows.len();
    let mut csv = String::from(
        "time_s,hip_flexion_deg,knee_flexion_deg,ankle_dorsiflexion_deg,trunk_flexion_deg\n",
    );
    for stride in 0..3 {
        for (i, row) in rows.iter().enumerate() {
            let (_, angles) = row.split_once(',').unwrap();
            let t = (stride * n + i) as f64 * period_s / n as f64;
            csv.push_str(&format!("{t:.6},{angles}\n"));
        }
    }
    let dir = std::env::temp_dir().join(format!("exoforge-ground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("three_strides.csv");
    std::fs::write(&path, csv).unwrap();
    let study = Study {
        motion: MotionSpec::named(path.display().to_string()),
        person: exoforge_study::PersonSpec::new(
            exoforge_core::anthropometry::Sex::Male,
            1.75,
            75.0,
        ),
        ..Default::default()
    };
    let p = study.prepare().unwrap();
    let s = &p.motion.stride;
    assert_eq!(s.source, StrideSource::HeelStrikes);
    assert_eq!(s.events_source, EventsSource::FootKinematics);
    assert!((s.duration_s - period_s).abs() < 0.03, "{}", s.duration_s);
    assert!(
        (s.events.toe_off - 0.61).abs() < 0.05,
        "toe off {}",
        s.events.toe_off
    );
    let strikes = p
        .motion
        .motion()
        .events
        .iter()
        .filter(|e| e.kind == GaitEventKind::HeelStrike)
        .count();
    assert!(strikes >= 4, "{strikes}");
    assert!(p
        .notes
        .iter()
        .any(|n| n.contains("from the foot kinematics")));
    assert!(matches!(p.ground, GroundSource::Estimated { .. }));
    std::fs::remove_dir_all(&dir).ok();
}

/// Design and population carry the estimate's accuracy into their notes.
#[test]
fn design_and_population_say_their_ground_reaction_is_estimated() {
    let cfg = DesignFile {
        motion: Some("winter-walking-angles".into()),
        ..Default::default()
    };
    let study = exoforge_study::design::study_from_file(&cfg, None).unwrap();
    let model = DesignModel::new(study.prepare().unwrap(), &cfg).unwrap();
    assert!(model.prepared.notes.iter().any(|n| n == ESTIMATE_ACCURACY));

    let setup = PopulationSetup::new(
        &Study::new(
            Default::default(),
            Default::default(),
            MotionSpec::named("winter-walking-angles"),
        ),
        exoforge_core::anthropometry::BspModel::DeLeva1996,
    )
    .unwrap();
    assert!(matches!(setup.ground, GroundSource::Estimated { .. }));
    assert!(setup.notes.iter().any(|n| n == ESTIMATE_ACCURACY));
}

/// A measured ground reaction in the wrong unit is refused, not scaled away (the review of stop
/// 25: a GRF of 1e300 N became "ground reaction × 0.0000"); the trial's own one is accepted.
#[test]
fn an_implausible_measured_ground_reaction_is_refused() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/gait/opensim_gait2354_subject01_walk1");
    let spec = |grf: std::path::PathBuf| MotionSpec {
        grf: Some(grf),
        external_loads: Some(dir.join("subject01_walk1_grf.xml")),
        ..MotionSpec::named(dir.join("subject01_walk1_ik.mot").display().to_string())
    };
    let study = |grf| Study {
        motion: spec(grf),
        person: exoforge_study::person::PersonSpec {
            sex: Some(exoforge_core::anthropometry::Sex::Male),
            stature_m: Some(1.8),
            body_mass_kg: Some(72.6),
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(study(dir.join("subject01_walk1_grf.mot")).prepare().is_ok());
    let text = std::fs::read_to_string(dir.join("subject01_walk1_grf.mot")).unwrap();
    // The right foot's vertical force 1000 times too large (a unit error) in every row.
    let rows: Vec<String> = text
        .lines()
        .map(|line| {
            let mut cells: Vec<String> = line.split('\t').map(str::to_string).collect();
            if let Some(vy) = cells.get(2).and_then(|c| c.parse::<f64>().ok()) {
                if cells[0].parse::<f64>().is_ok() {
                    cells[2] = format!("{}", vy * 1000.0);
                }
            }
            cells.join("\t")
        })
        .collect();
    let tmp = std::env::temp_dir().join(format!("exoforge-grf-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let huge = tmp.join("grf_too_large.mot");
    std::fs::write(&huge, rows.join("\n") + "\n").unwrap();
    let e = study(huge).prepare().unwrap_err().to_string();
    std::fs::remove_dir_all(&tmp).unwrap();
    assert!(
        e.contains("foot's ground reaction at t = ") && e.contains("at most 2e4 N"),
        "{e}"
    );
}
