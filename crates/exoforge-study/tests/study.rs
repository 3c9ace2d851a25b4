//! The study pipeline's rules: the stride, the person, the ground-reaction scaling, the torque
//! split — each against a computation done here from the inputs.

use exoforge_core::anthropometry::Sex;
use exoforge_core::model::STANDARD_GRAVITY_MPS2;
use exoforge_io::design_toml::DesignFile;
use exoforge_study::design::DesignModel;
use exoforge_study::motion::StrideSource;
use exoforge_study::study::GroundSource;
use exoforge_study::{ExoSpec, MotionSpec, PersonSpec, Study};

/// Winter's Table A.5 vertical ground reaction (N) and sample times (s), all 106 frames.
fn winter_a5() -> (Vec<f64>, Vec<f64>) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/gait/winter2009_appendix_A/winter_A5_reaction_forces_moments.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, fy) = (col("time_s"), col("foot_ground_Ry_N"));
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[t].parse::<f64>().unwrap(), v[fy].parse::<f64>().unwrap())
        })
        .unzip()
}

#[test]
fn winter_stride_is_heel_contact_to_heel_contact_and_its_work_and_rms_are_the_hand_sums() {
    let p = Study::default().prepare().unwrap();
    let s = &p.motion.stride;
    assert_eq!(s.source, StrideSource::HeelStrikes);
    // Frames 28 → 97 (1-based): samples 27..96, 69 of them, 0.987 s.
    assert_eq!((s.start_index, s.end_index), (27, 96));
    assert!((s.duration_s - 0.987).abs() < 1e-12, "{}", s.duration_s);
    let (t, _) = winter_a5();
    assert!((p.motion.stride_time_s()[0] - t[27]).abs() < 1e-12);
    assert!((s.duration_s - (t[96] - t[27])).abs() < 1e-12);
    // Requirements over that window equal the sums done here from the same torques.
    let m = DesignModel::new(
        Study {
            exoskeleton: ExoSpec::Example,
            ..Default::default()
        }
        .prepare()
        .unwrap(),
        &DesignFile::default(),
    )
    .unwrap();
    let torques = m.torques(None).unwrap();
    let profiles = m.profiles(&torques).unwrap();
    let [_, qd, _] = m.prepared.joint_kinematics();
    let time = m.prepared.motion.stride_time_s();
    let end = time[0] + s.duration_s;
    let w: Vec<f64> = (0..time.len())
        .map(|i| time.get(i + 1).copied().unwrap_or(end) - time[i])
        .collect();
    for (j, profile) in m.joints.iter().zip(&profiles) {
        let k = j.index;
        // The drive's share (the example's ankle assists at 0.3).
        let share = j.assistance_fraction * j.safety_factor;
        let (mut pos, mut neg, mut sq) = (0.0, 0.0, 0.0);
        for i in 0..time.len() {
            let torque = share * torques.per_sample[i][k];
            let power = torque * qd[i][k];
            if power > 0.0 {
                pos += w[i] * power;
            } else {
                neg += w[i] * power;
            }
            sq += w[i] * torque.powi(2);
        }
        let rms = (sq / s.duration_s).sqrt();
        let r = profile.requirements();
        assert!(
            (r.positive_work_j - pos).abs() < 1e-9,
            "{}: {} vs {pos}",
            j.name,
            r.positive_work_j
        );
        assert!(
            (r.negative_work_j - neg).abs() < 1e-9,
            "{}: {} vs {neg}",
            j.name,
            r.negative_work_j
        );
        assert!(
            (r.rms_torque_nm - rms).abs() < 1e-9,
            "{}: {} vs {rms}",
            j.name,
            r.rms_torque_nm
        );
        assert!((r.cycle_duration_s - 0.987).abs() < 1e-12);
    }
    // Hip positive work over one stride (J): about half of what all 106 frames (≈ 1.5 strides)
    // would give.
    let hip = profiles[0].requirements();
    assert!(
        (8.0..14.0).contains(&hip.positive_work_j),
        "{}",
        hip.positive_work_j
    );
}

/// Stride-mean vertical force of both feet as the study applies it (N): the scaled reactions
/// on the measured foot, and the other foot — measured (running) or that foot half a stride
/// later (Winter) — scaled by the same factor.
fn carried_weight_n(p: &exoforge_study::Prepared, exo: bool) -> f64 {
    let e = p
        .exoskeleton
        .as_ref()
        .filter(|_| exo)
        .map(|e| &e.exoskeleton);
    let chain = p.leg_with(e).unwrap();
    let k = p.ground_scaling(e, &chain).force_factor;
    let m = p.motion.motion();
    let s = &p.motion.stride;
    let w = &p.cycle.weight_s;
    let impulse: f64 = m
        .ground
        .iter()
        .map(|g| {
            g.force_n[s.start_index..s.end_index]
                .iter()
                .zip(w)
                .map(|(f, w)| k * f[1] * w)
                .sum::<f64>()
        })
        .sum();
    let feet = if m.ground.len() == 1 { 2.0 } else { 1.0 };
    feet * impulse / s.duration_s
}

#[test]
fn the_scaled_trial_carries_body_and_worn_exoskeleton() {
    // Winter's own stride carries 0.958 of its subject's weight as measured.
    let (t, fy) = winter_a5();
    let w: Vec<f64> = (27..96).map(|i| t[i + 1] - t[i]).collect();
    let measured = 2.0 * (27..96).zip(&w).map(|(i, w)| fy[i] * w).sum::<f64>() / (t[96] - t[27]);
    let weight = 56.7 * STANDARD_GRAVITY_MPS2;
    assert!(
        (measured / weight - 0.958).abs() < 0.001,
        "{}",
        measured / weight
    );
    for (motion, person) in [
        ("winter-walking", PersonSpec::default()),
        ("winter-walking", PersonSpec::new(Sex::Male, 1.85, 95.0)),
        ("running", PersonSpec::new(Sex::Female, 1.65, 60.0)),
    ] {
        for exo in [false, true] {
            let p = Study {
                person: person.clone(),
                exoskeleton: if exo { ExoSpec::Example } else { ExoSpec::None },
                motion: MotionSpec::named(motion),
                ..Default::default()
            }
            .prepare()
            .unwrap();
            assert!(matches!(p.ground, GroundSource::Measured { .. }));
            let worn = if exo {
                p.exoskeleton.as_ref().unwrap().exoskeleton.worn_mass_kg()
            } else {
                0.0
            };
            let expected = (p.person.body_mass_kg + worn) * STANDARD_GRAVITY_MPS2;
            let got = carried_weight_n(&p, exo);
            assert!(
                (got / expected - 1.0).abs() < 0.01,
                "{motion}, exo {exo}: {got} N vs {expected} N"
            );
        }
    }
}

#[test]
fn the_torque_split_adds_up_and_the_drive_part_is_the_reflected_inertia() {
    let p = Study {
        exoskeleton: ExoSpec::Example,
        ..Default::default()
    }
    .prepare()
    .unwrap();
    let t = p.torques().unwrap();
    let split = t.split.as_ref().unwrap();
    let [_, _, qdd] = p.joint_kinematics();
    let exo = &p.exoskeleton.as_ref().unwrap().exoskeleton;
    for (k, joint) in ["hip", "knee", "ankle"].iter().enumerate() {
        // N²·J of the file's drive at this joint (3.06e-4 kg·m² × 160² at hip and knee).
        let reflected: f64 = exo
            .actuators
            .iter()
            .filter(|a| a.joint == *joint)
            .map(|a| a.reflected_inertia_kgm2)
            .sum();
        for (i, qdd) in qdd.iter().enumerate() {
            let sum = split.limb_nm[i][k] + split.structure_nm[i][k] + split.drive_nm[i][k];
            assert!((sum - t.torque_nm[i][k]).abs() < 1e-9);
            // The armature adds exactly J_reflected·q̈ to the joint torque.
            let drive = reflected * qdd[k];
            assert!(
                (split.drive_nm[i][k] - drive).abs() < 1e-8 * drive.abs().max(1.0),
                "{joint} sample {i}: {} vs {drive}",
                split.drive_nm[i][k]
            );
        }
    }
    let hip = exo.actuators.iter().find(|a| a.joint == "hip").unwrap();
    assert!((hip.reflected_inertia_kgm2 - 3.06e-4 * 160.0 * 160.0).abs() < 1e-9);
}

#[test]
fn persons_come_from_the_motion_or_must_be_given() {
    // Winter's angle cycle is the same stride: the same subject.
    let p = Study {
        motion: MotionSpec::named("winter-walking-angles"),
        ..Default::default()
    }
    .prepare()
    .unwrap();
    assert_eq!(p.person.body_mass_kg, 56.7);
    assert_eq!(p.motion.stride.source, StrideSource::DeclaredCycle);
    assert!((p.motion.stride.events.toe_off - 0.6089).abs() < 1e-9);
    // The children's means carry no anthropometry: refused, naming what to give.
    let e = Study {
        motion: MotionSpec {
            cycle_duration_s: Some(1.0),
            ..MotionSpec::named("children-walking-free")
        },
        ..Default::default()
    }
    .prepare()
    .unwrap_err();
    assert!(
        e.message().contains("--sex") && e.message().contains("--mass-kg"),
        "{e}"
    );
    // Without a stride duration either: the duration is asked for first.
    let e = Study {
        person: PersonSpec::new(Sex::Female, 1.4, 35.0),
        motion: MotionSpec::named("children-walking-free"),
        ..Default::default()
    }
    .prepare()
    .unwrap_err();
    assert!(e.message().contains("cycle duration"), "{e}");
    // The running trial's subject (1.80 m, 70 kg) fills what is not given.
    let p = Study {
        person: PersonSpec {
            body_mass_kg: Some(90.0),
            sex: Some(Sex::Male),
            ..Default::default()
        },
        motion: MotionSpec::named("running"),
        ..Default::default()
    }
    .prepare()
    .unwrap();
    assert_eq!(
        (p.person.stature_m, p.person.body_mass_kg),
        (Some(1.80), 90.0)
    );
}
