//! The practitioner's summary of a design: its mass budget is the worn exoskeleton the dynamics
//! carried, its energy and battery figures follow from the drives' cycle energies by the stated
//! rules, and a joint where nothing passes names its closest candidate.

use exoforge_catalog::DataPolicy;
use exoforge_io::design_toml::{DesignFile, PersonFile};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::design::design_from_file;
use exoforge_study::design::summary::{EnergyOptions, DEFAULT_ENERGY_DENSITY_WH_PER_KG};

fn run(cfg: &DesignFile) -> exoforge_study::design::DesignRun {
    design_from_file(
        cfg,
        None,
        CatalogChoice::Bundled,
        DataPolicy::DEFAULT,
        None,
        None,
        &|_, _, _| {},
    )
    .unwrap()
}

#[test]
fn budget_energy_and_battery_follow_from_their_parts() {
    let d = run(&DesignFile::default());
    let options = EnergyOptions {
        walking_time_h: 2.0,
        regeneration_efficiency: 0.5,
        ..Default::default()
    };
    let s = d.summary(&options);
    // The budget's items add up to the worn mass the dynamics carried.
    let sum: f64 = s.mass_budget.iter().map(|m| m.mass_kg).sum();
    assert!(
        (sum - s.worn_mass_kg).abs() < 1e-12,
        "{sum} {}",
        s.worn_mass_kg
    );
    let finals = d.final_evaluations();
    let masses: Vec<Option<f64>> = finals.iter().map(|e| e.and_then(|e| e.mass_kg)).collect();
    assert!((s.worn_mass_kg - d.model.exo_with(&masses).worn_mass_kg()).abs() < 1e-12);
    // Energy: both legs × every drive's drawn energy; battery = E × strides/h × h / density.
    let per_stride: f64 = s
        .joints
        .iter()
        .map(|j| 2.0 * j.energy.unwrap().drawn_j)
        .sum();
    assert!((s.energy_per_stride_j.unwrap() - per_stride).abs() < 1e-9);
    let stride_s = d.model.prepared.motion.stride.duration_s;
    assert!((s.strides_per_hour - 3600.0 / stride_s).abs() < 1e-9);
    let wh = per_stride * (3600.0 / stride_s) * 2.0 / 3600.0;
    assert!((s.battery_energy_wh.unwrap() - wh).abs() < 1e-9);
    assert!(
        (s.battery_cell_mass_kg.unwrap() - wh / DEFAULT_ENERGY_DENSITY_WH_PER_KG).abs() < 1e-12
    );
    // Each drive's energy: drawn ≥ what it delivers net of regeneration, ≥ 0 copper loss.
    for j in &s.joints {
        let e = j.energy.unwrap();
        assert!(e.copper_loss_j >= 0.0 && e.regenerated_j >= 0.0);
        assert!(e.drawn_j >= e.motor_positive_work_j + e.copper_loss_j - e.regenerated_j - 1e-9);
        assert!(j.verified, "{}", j.joint);
        assert!(!j.sources.is_empty());
        assert!(j.alternatives.iter().any(|a| a.role == "other technology"));
    }
}

/// 1.85 m / 95 kg, hip, knee and ankle: every joint either has a chosen, verified drive or
/// names its closest candidate with the checks it fails.
#[test]
fn a_heavy_wearer_on_three_joints_gets_a_design_or_the_closest_candidates() {
    let cfg = DesignFile {
        exoskeleton: Some(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../data/examples/exo_lower_limb.toml"
            )
            .into(),
        ),
        person: Some(PersonFile {
            sex: Some("male".into()),
            stature_m: Some(1.85),
            mass_kg: Some(95.0),
            ..Default::default()
        }),
        ..Default::default()
    };
    let d = run(&cfg);
    let s = d.summary(&EnergyOptions::default());
    let names: Vec<&str> = s.joints.iter().map(|j| j.joint.as_str()).collect();
    assert_eq!(names, ["hip", "knee", "ankle"]);
    for j in &s.joints {
        match &j.chosen {
            Some(_) => assert!(
                j.verified
                    || d.outcome.status
                        != exoforge_study::core::sizing::feedback::LoopStatus::Converged
            ),
            None => {
                let closest = j.alternatives.iter().find(|a| a.role == "closest").unwrap();
                assert!(!closest.passed);
                assert!(!closest.failing.is_empty());
                println!(
                    "{}: closest {} (margin {:.3}), fails {:?}",
                    j.joint,
                    closest.candidate,
                    closest.min_margin,
                    closest
                        .failing
                        .iter()
                        .map(|f| (f.check, f.margin))
                        .collect::<Vec<_>>()
                );
            }
        }
    }
}

/// Sensitivity: the P50 variant of a design made for a P50 man reproduces the design's own final
/// margins (the same person, the same fixed drives); requirements grow with size; a motion
/// without measured ground reactions is replayed at other cadences with speeds × 1/ratio.
#[test]
fn sensitivity_reproduces_the_design_and_scales_with_size_and_cadence() {
    let person = PersonFile {
        sex: Some("male".into()),
        stature_m: Some(1.738),
        mass_kg: Some(85.0),
        ..Default::default()
    };
    let cfg = DesignFile {
        person: Some(person),
        ..Default::default()
    };
    let d = run(&cfg);
    let s = d.sensitivity(&cfg, None).unwrap();
    let finals = d.final_evaluations();
    let p50: Vec<_> = s
        .rows
        .iter()
        .filter(|r| r.variant == "P50 stature and mass")
        .collect();
    // One row per joint with a chosen drive.
    let chosen = d.outcome.design.iter().filter(|c| c.is_some()).count();
    assert!(chosen > 0);
    assert_eq!(p50.len(), chosen);
    for r in &p50 {
        // NHANES male P50: 1.738 m, 85.0 kg (the design's own person).
        assert!((r.stature_m - 1.738).abs() < 1e-9 && (r.mass_kg - 85.0).abs() < 1e-9);
        let k = d
            .model
            .joints
            .iter()
            .position(|j| j.name == r.joint)
            .unwrap();
        let e = finals[k].unwrap();
        assert!(
            (r.min_margin - e.min_margin()).abs() < 1e-9,
            "{}: {} {}",
            r.joint,
            r.min_margin,
            e.min_margin()
        );
    }
    let peak = |variant: &str, joint: &str| {
        s.rows
            .iter()
            .find(|r| r.variant == variant && r.joint == joint)
            .unwrap()
            .peak_torque_nm
    };
    for r in &p50 {
        let j = r.joint.as_str();
        assert!(peak("P5 stature and mass", j) < peak("P50 stature and mass", j));
        assert!(peak("P50 stature and mass", j) < peak("P95 stature and mass", j));
    }
    // The measured ground reaction fixes the cadence: no cadence variants.
    assert!(s.rows.iter().all(|r| r.duration_ratio == 1.0));

    let cfg = DesignFile {
        motion: Some("winter-walking-angles".into()),
        ..Default::default()
    };
    let d = run(&cfg);
    let s = d.sensitivity(&cfg, None).unwrap();
    let joint = &s.rows.first().expect("a chosen drive").joint;
    let speed = |variant: &str| {
        s.rows
            .iter()
            .find(|r| r.variant == variant && r.joint == *joint)
            .unwrap()
            .peak_speed_radps
    };
    let base = speed("P50 stature and mass");
    assert!((speed("P50, stride × 0.8") - base / 0.8).abs() < 1e-9 * base);
    assert!((speed("P50, stride × 1.25") - base / 1.25).abs() < 1e-9 * base);
}

/// The hydraulic summary on the default design: the supply energy is p_s × the flow volume of
/// every joint (both legs), a load-following supply needs less and the joints' positive work
/// less still; the two legs' mean flow is twice one leg's; the budget adds up.
#[test]
fn hydraulic_summary_energy_flow_and_budget_follow_from_the_evaluation() {
    use exoforge_study::design::DesignModel;
    use exoforge_study::hydraulic::LegInputs;
    let cfg = DesignFile::default();
    let model = DesignModel::new(
        exoforge_study::design::study_from_file(&cfg, None)
            .unwrap()
            .prepare()
            .unwrap(),
        &cfg,
    )
    .unwrap();
    let catalog = CatalogChoice::Bundled.open().unwrap();
    let inputs = LegInputs {
        geometry: None,
        pressure_mpa: None,
        rotary_at_every_joint: false,
    };
    let demand = model.hydraulic_demand().unwrap();
    let leg = model.hydraulic(&demand, &inputs, &catalog).unwrap();
    let w = &model.prepared.cycle.weight_s;
    let rotary = model
        .hydraulic(
            &demand,
            &LegInputs {
                rotary_at_every_joint: true,
                ..inputs
            },
            &catalog,
        )
        .unwrap();
    let s = model.hydraulic_summary(&demand, &leg, Some(&rotary), &EnergyOptions::default());
    // The other technology at every joint: a rotary vane motor for the same demand, its supply
    // energy p_s × D ∮|q̇| dt.
    for (j, r) in s.joints.iter().zip(&rotary.joints) {
        let a = j.alternative.as_ref().unwrap();
        assert_eq!(a.kind, "rotary");
        let d = r.displacement.unwrap();
        let [_, qd, _] = model.prepared.joint_kinematics();
        let k = ["hip", "knee", "ankle"]
            .iter()
            .position(|n| *n == j.joint)
            .unwrap();
        let volume: f64 = qd.iter().zip(w).map(|(v, w)| d * v[k].abs() * w).sum();
        assert!((a.supply_energy_j - leg.supply_pa * volume).abs() < 1e-9 * a.supply_energy_j);
    }
    assert_eq!(s.joints.len(), 3);
    let mut volume = 0.0;
    for j in &leg.joints {
        volume += j.flow_m3ps.iter().zip(w).map(|(q, w)| q * w).sum::<f64>();
    }
    let period: f64 = w.iter().sum();
    assert!((s.supply_energy_per_stride_j - 2.0 * leg.supply_pa * volume).abs() < 1e-9);
    // The other leg is interpolated half a stride later: the mean to interpolation error.
    let one_leg = volume / period;
    assert!(
        (s.mean_flow_m3ps - 2.0 * one_leg).abs() < 2e-3 * one_leg,
        "{} vs {}",
        s.mean_flow_m3ps,
        2.0 * one_leg
    );
    assert!(s.peak_flow_m3ps >= s.mean_flow_m3ps && s.accumulator_volume_m3 > 0.0);
    assert!(s.load_energy_per_stride_j <= s.supply_energy_per_stride_j);
    assert!(s.positive_work_per_stride_j <= s.load_energy_per_stride_j);
    assert!(
        s.positive_work_per_stride_j > 10.0,
        "{}",
        s.positive_work_per_stride_j
    );
    let wh = s.supply_energy_per_stride_j * (3600.0 / period) / 3600.0;
    assert!((s.battery_energy_wh - wh).abs() < 1e-9);
    let sum: f64 = s.mass_budget.iter().map(|m| m.mass_kg).sum();
    assert!((sum - s.known_worn_mass_kg).abs() < 1e-12);
    // Frames 2 × (2.0 + 1.2 + 0.9 + 0.4) kg and payload 2 × 5 kg.
    assert!((s.known_worn_mass_kg - 19.0).abs() < 1e-12);
}
