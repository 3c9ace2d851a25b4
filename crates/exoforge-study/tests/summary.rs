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
                "/../../data/examples/exo_hip_knee_ankle.toml"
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
