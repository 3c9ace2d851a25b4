//! The selection's summarised candidates (motor checks per combination, each gearbox's own checks
//! once per joint) equal the full evaluation of every combination, check by check: on the
//! bundled catalog at every joint of the default design, both demands (without actuators and
//! with the design on the model).

use exoforge_catalog::DataPolicy;
use exoforge_io::design_toml::DesignFile;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::core::sizing::{
    evaluate, select_joint, GearboxSpec, MotorDemand, RankBy, SearchOrder,
};
use exoforge_study::design::{design_from_file, DesignRun};

/// The default design on the bundled catalog.
fn default_design() -> DesignRun {
    design_from_file(
        &DesignFile::default(),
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
fn every_summarised_candidate_equals_its_full_evaluation() {
    let d = default_design();
    let (motors, gearboxes) = (&d.parts.motor_specs, &d.parts.gearbox_specs);
    let mut compared = 0;
    let (mut passed, mut rejected) = (0, 0);
    for profiles in [&d.without_actuators, &d.with_design] {
        for p in profiles {
            let sel = select_joint(p, motors, gearboxes, &d.settings, RankBy::Mass);
            // The mass loop's pruned search finds the same best, by every ranking.
            for by in [RankBy::Mass, RankBy::Price, RankBy::Margin] {
                let order = SearchOrder::new(motors, gearboxes, &d.settings, by);
                let full = select_joint(p, motors, gearboxes, &d.settings, by);
                assert_eq!(
                    order.best(p, motors, gearboxes, &d.settings),
                    full.best().copied(),
                    "{} {by:?}",
                    p.joint
                );
            }
            let extreme = MotorDemand::of(p).extreme_samples();
            eprintln!("{}: maxima over {extreme} of {} samples", p.joint, p.len());
            assert!(extreme < p.len());
            let req = p.requirements();
            for c in &sel.candidates {
                let e = evaluate(
                    p,
                    &req,
                    &motors[c.motor],
                    c.gearbox.map(|k| &gearboxes[k]),
                    &d.settings,
                );
                let mask = e
                    .checks
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| x.rejects())
                    .fold(0u32, |m, (k, _)| m | 1 << k);
                let what = format!("{} {:?}", p.joint, (c.motor, c.gearbox));
                assert_eq!(c.rejected_by, mask, "{what}");
                assert_eq!(c.passed, e.passed(), "{what}");
                assert_eq!(c.min_margin.to_bits(), e.min_margin().to_bits(), "{what}");
                assert_eq!(c.mass_kg, e.mass_kg, "{what}");
                assert_eq!(c.price, e.price, "{what}");
                assert_eq!(c.ratio, e.ratio, "{what}");
                assert_eq!(
                    c.rms_motor_torque_nm.to_bits(),
                    e.rms_motor_torque_nm.to_bits(),
                    "{what}"
                );
                compared += 1;
                if c.passed {
                    passed += 1;
                } else {
                    rejected += 1;
                }
            }
        }
    }
    // Three joints × two demands × every combination; both outcomes occur.
    assert!(compared >= 6 * 7000, "{compared}");
    assert!(passed > 0 && rejected > passed, "{passed} / {rejected}");
}

/// Every ratio inside each motor's band (through an ideal gear of the default efficiency, as the
/// study assumes) passes every motor check, and just outside an edge inside the range one fails:
/// the band is one interval, as the ratio study's end-to-end scan takes it to be.
#[test]
fn every_ratio_inside_a_band_passes_and_just_outside_fails() {
    let d = default_design();
    let o = &d.options.ratio_study;
    let motor_checks_pass =
        |p: &exoforge_study::core::sizing::JointProfile, key: &str, ratio: f64| {
            let m = d.parts.motor_specs.iter().find(|m| m.key == key).unwrap();
            // The ratio study's ideal gear: the default efficiency, no input inertia, no limits.
            let ideal = GearboxSpec {
                key: "ideal".into(),
                ratio,
                efficiency: Some(d.settings.default_gear_efficiency),
                input_inertia_kgm2: Some(0.0),
                ..Default::default()
            };
            let e = evaluate(p, &p.requirements(), m, Some(&ideal), &d.settings);
            !e.checks.iter().any(|c| c.id.is_motor() && c.rejects())
        };
    let (mut bands, mut edges) = (0, 0);
    for (p, studies) in d.with_design.iter().zip(&d.ratio_studies) {
        for st in studies {
            let Some((a, b)) = st.band else { continue };
            bands += 1;
            for k in 0..=24 {
                let r = a * (b / a).powf(k as f64 / 24.0);
                assert!(
                    motor_checks_pass(p, &st.motor, r),
                    "{} {} at {r}",
                    p.joint,
                    st.motor
                );
            }
            for (edge, outside, inside_range) in [
                (a, a * (1.0 - 1e-6), a > o.min_ratio * (1.0 + 1e-9)),
                (b, b * (1.0 + 1e-6), b < o.max_ratio * (1.0 - 1e-9)),
            ] {
                if inside_range {
                    edges += 1;
                    assert!(
                        !motor_checks_pass(p, &st.motor, outside),
                        "{} {}: passes just outside the edge {edge}",
                        p.joint,
                        st.motor
                    );
                }
            }
        }
    }
    assert!(
        bands >= 10 && edges >= bands,
        "{bands} bands, {edges} edges"
    );
    // No point of the study's grid outside a band passes (the band's edges are found by
    // bisection from a passing ratio: a passing grid point it skipped would show here), and a
    // motor without a band passes at none.
    let mut outside = 0;
    for (p, studies) in d.with_design.iter().zip(&d.ratio_studies) {
        for st in studies {
            for r in (0..o.grid_points()).map(|k| o.grid_ratio(k)) {
                if !st.contains(r) {
                    outside += 1;
                    assert!(
                        !motor_checks_pass(p, &st.motor, r),
                        "{} {}: the grid point {r} passes outside the band {:?}",
                        p.joint,
                        st.motor,
                        st.band
                    );
                }
            }
        }
    }
    assert!(outside > 1000, "{outside} grid points outside the bands");
}

/// The JSON spells every check as the tables and messages do (`CheckId::name`; the L10 life was
/// "gear-life" in JSON and "gear-life-L10" in the tables).
#[test]
fn a_check_serialises_as_its_name() {
    use exoforge_study::core::sizing::checks::CheckId;
    for id in CheckId::ALL {
        assert_eq!(
            serde_json::to_value(id).unwrap(),
            serde_json::Value::String(id.name().into())
        );
    }
    assert_eq!(
        serde_json::to_value(CheckId::GearLife).unwrap(),
        "gear-life-L10"
    );
}
