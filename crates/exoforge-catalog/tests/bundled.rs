//! The bundled data: a new catalog holds every row of `data/actuators/*.csv`, and the stored
//! SI values equal the source files (`data/actuators/sources/`) converted independently.

use exoforge_catalog::{
    bundled, Catalog, Category, DataPolicy, DerivationRule, GearboxCheck, GearboxKind,
    LifeConvention, Motor, MotorCheck, MotorKind, Origin, Part, Provenance, Query, Stiffness,
};
use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::PathBuf;

fn source(name: &str) -> Vec<HashMap<String, String>> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/actuators/sources")
        .join(name);
    let mut r = csv::Reader::from_path(&path).unwrap();
    let headers = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            headers
                .iter()
                .zip(rec.iter())
                .map(|(h, v)| (h.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, col: &str) -> f64 {
    row[col]
        .parse()
        .unwrap_or_else(|_| panic!("{col}: {:?}", row[col]))
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1e-30),
        "{what}: {a} vs {b}"
    );
}

fn catalog() -> (tempfile::TempDir, Catalog) {
    let dir = tempfile::tempdir().unwrap();
    let cat = Catalog::open(dir.path().join("catalog.sqlite")).unwrap();
    (dir, cat)
}

const RPM: f64 = PI / 30.0;

#[test]
fn new_catalog_holds_every_bundled_row() {
    let (_d, cat) = catalog();
    assert!(cat.was_created());
    let stats = cat.stats().unwrap();
    let count = |c: Category| stats.tables[&c].bundled;
    assert_eq!(count(Category::Motor), 110);
    assert_eq!(count(Category::Gearbox), 120);
    assert_eq!(count(Category::Cylinder), 0);
    assert_eq!(count(Category::RotaryHydraulic), 1);
    assert_eq!(count(Category::Spring), 1);
    assert_eq!(stats.total(), bundled::row_count());
    assert_eq!(stats.user(), 0);
    assert_eq!(stats.bundled_removed, 0);
    for file in bundled::FILES {
        let n = cat
            .entries(&Query::of(exoforge_catalog::Selection::category(
                file.category,
            )))
            .unwrap()
            .len();
        assert_eq!(n, bundled::rows_in(&file), "{}", file.path);
    }
    // Every row carries its source and its doubts.
    for e in cat.entries(&Query::all()).unwrap() {
        assert_eq!(e.origin, Origin::Bundled);
        let src = e.record.text("source").unwrap();
        let notes = e.record.text("notes").unwrap();
        assert!(src.len() > 20 && notes.len() > 20, "{}", e.record.part());
    }
    // Reopening loads nothing twice.
    let path = cat.path().to_path_buf();
    drop(cat);
    let again = Catalog::open(&path).unwrap();
    assert!(!again.was_created());
    assert_eq!(again.stats().unwrap().total(), bundled::row_count());
}

#[test]
fn maxon_ec_flat_rows_equal_the_source_table() {
    let (_d, cat) = catalog();
    let rows = source("maxon_ec_flat.csv");
    assert_eq!(rows.len(), 34);
    for r in &rows {
        let pn = &r["part_number"];
        let Some(Part::Motor(m)) = cat.part(pn).unwrap() else {
            panic!("{pn} missing")
        };
        assert_eq!(m.kind, MotorKind::Brushless);
        assert_eq!(m.manufacturer.as_deref(), Some("maxon"));
        assert_eq!(m.family.as_deref(), Some(r["family"].as_str()));
        assert_eq!(m.variant.as_deref(), Some(r["variant"].as_str()));
        assert_eq!(m.part_number.as_deref(), Some(pn.as_str()));
        close(
            m.assigned_power.unwrap().si(),
            num(r, "assigned_power_W"),
            "power",
        );
        close(
            m.nominal_voltage.unwrap().si(),
            num(r, "nominal_voltage_V"),
            "U",
        );
        close(
            m.no_load_speed.unwrap().si(),
            num(r, "no_load_speed_rpm") * RPM,
            "n0",
        );
        close(
            m.no_load_current.unwrap().si(),
            num(r, "no_load_current_mA") * 1e-3,
            "I0",
        );
        close(
            m.nominal_speed.unwrap().si(),
            num(r, "nominal_speed_rpm") * RPM,
            "nN",
        );
        close(
            m.nominal_torque.unwrap().si(),
            num(r, "nominal_torque_mNm") * 1e-3,
            "MN",
        );
        close(
            m.nominal_current.unwrap().si(),
            num(r, "nominal_current_A"),
            "IN",
        );
        close(
            m.stall_torque.unwrap().si(),
            num(r, "stall_torque_mNm") * 1e-3,
            "MH",
        );
        close(
            m.stall_current.unwrap().si(),
            num(r, "stall_current_A"),
            "IA",
        );
        close(
            m.max_efficiency.unwrap(),
            num(r, "max_efficiency_pct") * 1e-2,
            "eta",
        );
        close(
            m.torque_constant.unwrap().si(),
            num(r, "torque_constant_mNm_per_A") * 1e-3,
            "kt",
        );
        close(
            m.speed_constant.unwrap().si(),
            num(r, "speed_constant_rpm_per_V") * RPM,
            "kn",
        );
        close(
            m.terminal_resistance.unwrap().si(),
            num(r, "terminal_resistance_ohm"),
            "R",
        );
        close(m.mass.unwrap().si(), num(r, "mass_g") * 1e-3, "mass");
        // Not in the source: NULL, or from another source (field_sources), or derived by a rule
        // (derived); never invented.
        for (column, present) in [
            ("rotor_inertia_kgm2", m.rotor_inertia.is_some()),
            ("terminal_inductance_H", m.terminal_inductance.is_some()),
            (
                "max_winding_temperature_K",
                m.max_winding_temperature.is_some(),
            ),
            ("pole_pairs", m.pole_pairs.is_some()),
            (
                "thermal_time_constant_winding_s",
                m.thermal_time_constant_winding.is_some(),
            ),
        ] {
            assert_eq!(
                present,
                m.is_derived(column) || m.field_sources().0.contains_key(column),
                "{pn} {column}"
            );
        }
        assert!(m.thermal_resistance_winding_housing.is_none() && m.price.is_none());
        assert!(!m.identity_uncertain());
    }
    // 323772's datasheet row in this edition: 444 mN·m nominal. Its rotor inertia and winding
    // limit are the 2006 sheet's (same frame); a strict design sees neither.
    let m = cat.motors(None).unwrap();
    let m = m.iter().find(|m| m.part == "323772").unwrap();
    assert!((m.nominal_torque.unwrap().si() - 0.444).abs() < 1e-15);
    let thermal: Vec<String> = m
        .missing_for(MotorCheck::Thermal)
        .iter()
        .map(|x| x.to_string())
        .collect();
    assert_eq!(
        thermal,
        [
            "thermal_resistance_winding_housing_K_per_W",
            "thermal_resistance_housing_ambient_K_per_W",
        ]
    );
    assert!(m.missing_for(MotorCheck::ReflectedInertia).is_empty());
    let strict = DataPolicy::STRICT.admit(m).unwrap();
    assert!(strict.derived_fields().is_empty());
    assert_eq!(
        strict.missing_for(MotorCheck::ReflectedInertia)[0].to_string(),
        "rotor_inertia_kgm2"
    );
    assert!(strict.max_winding_temperature.is_none() && strict.pole_pairs.is_none());
    assert_eq!(strict.nominal_torque, m.nominal_torque);
}

#[test]
fn figure10_power_and_speed_are_put_right() {
    let (_d, cat) = catalog();
    let rows = source("kavalieros2022_figure10_motors.csv");
    assert_eq!(rows.len(), 20);
    let mut power_sum = 0.0;
    let mut speed_sum = 0.0;
    for r in &rows {
        let pn = &r["part_number"];
        let key = if pn == "500269" {
            "500269@kavalieros2022".to_string()
        } else {
            pn.clone()
        };
        let Some(Part::Motor(m)) = cat.part(&key).unwrap() else {
            panic!("{key} missing")
        };
        let brushless = r["kind"] == "brushless";
        let (power, speed) = if brushless {
            (
                num(r, "printed_speed_column"),
                num(r, "printed_power_column"),
            )
        } else {
            (
                num(r, "printed_power_column"),
                num(r, "printed_speed_column"),
            )
        };
        assert_eq!(
            m.kind,
            if brushless {
                MotorKind::Brushless
            } else {
                MotorKind::Brushed
            }
        );
        close(m.assigned_power.unwrap().si(), power, "power");
        close(m.no_load_speed.unwrap().si(), speed * RPM, "speed");
        close(
            m.nominal_torque.unwrap().si(),
            num(r, "torque_mNm") / 1000.0,
            "torque",
        );
        close(m.mass.unwrap().si(), num(r, "mass_g") / 1000.0, "mass");
        close(
            m.nominal_voltage.unwrap().si(),
            num(r, "voltage_V"),
            "voltage",
        );
        close(m.price.unwrap(), num(r, "price_eur"), "price");
        assert_eq!(m.currency.as_deref(), Some("EUR"));
        if brushless {
            assert!(m.notes.contains("swapped"), "{}", m.notes);
            power_sum += m.assigned_power.unwrap().si();
            speed_sum += m.no_load_speed.unwrap().rpm();
        }
        assert!(m.source.contains("Figure 10"));
    }
    // Table 7 prints the brushless means the right way round: 432 W and 2041 rpm.
    assert!((power_sum / 10.0 - 432.0).abs() < 1e-9);
    assert!((speed_sum / 10.0 - 2041.0).abs() < 1e-6);
    // 500269 appears in both sources: two editions, two rows.
    let fesrobex = cat.part("500269").unwrap().unwrap();
    let Part::Motor(f) = fesrobex else { panic!() };
    close(f.mass.unwrap().si(), 0.98, "500269 mass (maxon table)");
}

#[test]
fn ec90_flat_2006_sheet_has_inertia_and_thermal_figures() {
    let (_d, cat) = catalog();
    let Some(Part::Motor(m)) = cat.part("323772@maxon-2006").unwrap() else {
        panic!()
    };
    close(m.rotor_inertia.unwrap().si(), 3060e-7, "J");
    close(
        m.thermal_resistance_winding_housing.unwrap().si(),
        2.99,
        "Rth1",
    );
    close(
        m.thermal_resistance_housing_ambient.unwrap().si(),
        1.89,
        "Rth2",
    );
    close(m.thermal_time_constant_winding.unwrap().si(), 52.6, "tau_w");
    close(m.thermal_time_constant_motor.unwrap().si(), 281.0, "tau_m");
    close(m.max_winding_temperature.unwrap().celsius(), 125.0, "Tmax");
    close(m.nominal_torque.unwrap().si(), 0.387, "MN 2006");
    close(m.terminal_inductance.unwrap().si(), 0.264e-3, "L");
    close(m.stall_current.unwrap().si(), 66.2, "starting current");
    assert_eq!(m.pole_pairs, Some(12));
    // No mass in this transcription: the current table's (same part number, same frame).
    close(m.mass.unwrap().si(), 0.6, "mass of 323772");
    assert!(m.is_derived("mass_kg") && m.derived_fields().len() == 1);
    assert!(m.missing_for(MotorCheck::ThermalTransient).is_empty());
    let strict = m.without_derived().unwrap();
    assert_eq!(
        strict.missing_for(MotorCheck::Mass)[0].to_string(),
        "mass_kg"
    );
    // The figures are consistent: mechanical time constant J·R/kt² = 22.3 ms as printed.
    let tau = m.rotor_inertia.unwrap().si() * m.terminal_resistance.unwrap().si()
        / m.torque_constant.unwrap().si().powi(2);
    assert!((tau - 22.3e-3).abs() < 0.1e-3, "{tau}");
    // Reflected through a 160:1 gear.
    let j = m.reflected_inertia(160.0).unwrap().si();
    close(j, 3060e-7 * 160.0 * 160.0, "reflected");

    let Some(Part::Motor(p)) = cat.part("353297@pastebin").unwrap() else {
        panic!()
    };
    assert_eq!(p.kind, MotorKind::Brushed);
    close(p.rotor_inertia.unwrap().si(), 1340e-7, "J brushed");
    close(p.mass.unwrap().si(), 2.1, "mass brushed");
}

#[test]
fn figures_seen_motors_are_stored_with_their_conventions() {
    let (_d, cat) = catalog();
    let m = |k: &str| match cat.part(k).unwrap() {
        Some(Part::Motor(m)) => m,
        other => panic!("{k}: {other:?}"),
    };
    let eci = m("488607");
    close(eci.rotor_inertia.unwrap().si(), 44e-7, "EC-i 40 J");
    close(
        eci.thermal_resistance_housing_ambient.unwrap().si(),
        7.17,
        "EC-i Rth2",
    );
    close(eci.stall_torque.unwrap().si(), 2.08, "EC-i stall");
    let ak = m("AK80-9 V3.0 KV100");
    assert_eq!(ak.kind, MotorKind::QuasiDirectDrive);
    assert_eq!(ak.integrated_ratio, Some(9.0));
    close(
        ak.nominal_torque.unwrap().si(),
        9.0,
        "AK80-9 rated (output)",
    );
    close(ak.peak_torque.unwrap().si(), 22.0, "AK80-9 peak");
    close(
        ak.backlash.unwrap().si(),
        15.0 / 60.0 * PI / 180.0,
        "backlash",
    );
    close(
        ak.reflected_inertia(1.0).unwrap().si(),
        1118.3238e-7 * 81.0,
        "AK80-9 through its own 9:1",
    );
    let ak64 = m("AK80-64 KV80");
    // Its speeds are printed "at 48 V": the voltage of the speed, flagged as derived.
    close(ak64.nominal_voltage.unwrap().si(), 48.0, "AK80-64 voltage");
    assert_eq!(
        ak64.derived().0["nominal_voltage_V"].rule,
        DerivationRule::SpeedConditionVoltage
    );
    assert!(ak64.notes.contains("doubtful"));
    let tbm = m("TBM(S)-6051-A");
    assert_eq!(tbm.kind, MotorKind::Frameless);
    assert!(tbm.nominal_torque.is_none());
    close(
        tbm.continuous_torque().unwrap().si(),
        1.16,
        "TBM continuous stall",
    );
    close(tbm.peak_torque_limit().unwrap().si(), 4.53, "TBM peak");
    close(tbm.rotor_inertia.unwrap().si(), 4.75e-5, "TBM J");
    // k_t = continuous stall torque / current, flagged.
    assert!((tbm.torque_constant.unwrap().si() - 1.16 / 7.0).abs() < 1e-6);
    assert!(tbm.is_derived("torque_constant_Nm_per_A"));
    assert!(tbm.missing_for(MotorCheck::ContinuousTorque).is_empty());
}

#[test]
fn harmonic_drive_rows_match_the_selector_table() {
    let (_d, cat) = catalog();
    let rows = source("harmonicdrive_selector_reducers_table.csv");
    let stiff: HashMap<String, HashMap<String, String>> =
        source("harmonicdrive_selector_torsional_CSG_HFUC.csv")
            .into_iter()
            .map(|r| (r["Size"].clone(), r))
            .collect();
    for r in &rows {
        let key = format!(
            "{}-{}-{}",
            r["series_label_as_in_source"], r["size"], r["ratio"]
        );
        let Some(Part::Gearbox(g)) = cat.part(&key).unwrap() else {
            panic!("{key}")
        };
        assert_eq!(g.kind, GearboxKind::StrainWave);
        close(g.ratio, num(r, "ratio"), "ratio");
        close(
            g.rated_torque.unwrap().si(),
            num(r, "rated_torque_at_2000rpm_Nm"),
            "rated",
        );
        close(g.rated_input_speed.unwrap().si(), 2000.0 * RPM, "rated at");
        close(
            g.average_torque_limit.unwrap().si(),
            num(r, "average_torque_limit_Nm"),
            "avg",
        );
        close(
            g.repeated_peak_torque.unwrap().si(),
            num(r, "repeated_peak_torque_limit_Nm"),
            "rep",
        );
        close(
            g.momentary_peak_torque.unwrap().si(),
            num(r, "momentary_peak_torque_limit_Nm"),
            "mom",
        );
        close(
            g.max_input_speed.unwrap().si(),
            num(r, "max_input_speed_rpm") * RPM,
            "nmax",
        );
        close(
            g.input_inertia.unwrap().si(),
            num(r, "moment_of_inertia_1e-4_kgm2") * 1e-4,
            "J",
        );
        close(g.mass.unwrap().si(), num(r, "mass_kg_standard"), "mass");
        assert!(g.efficiency.is_none() && g.rated_life.is_none());
        if r["block_in_source"].starts_with("first") {
            // The doubtful column is left empty; the note keeps the printed value.
            assert!(g.average_input_speed.is_none());
            assert!(g.notes.contains(&format!(
                "printed {} rpm",
                r["average_input_speed_limit_rpm"]
            )));
            assert!(g.stiffness().is_none());
        } else {
            close(
                g.average_input_speed.unwrap().si(),
                num(r, "average_input_speed_limit_rpm") * RPM,
                "navg",
            );
            let s = &stiff[&r["size"]];
            let group = match r["ratio"].as_str() {
                "30" => "i30",
                "50" => "i50",
                _ => "i80",
            };
            let k1 = s[&format!("K1_{group}_1e4_Nm_per_rad")].clone();
            if k1.is_empty() {
                assert!(g.stiffness().is_none());
            } else {
                let k1: f64 = k1.parse().unwrap();
                close(g.stiffness_k1.unwrap().si(), k1 * 1e4, "K1");
                close(g.stiffness_t1.unwrap().si(), num(s, "T1_Nm"), "T1");
                assert!(matches!(g.stiffness(), Some(Stiffness::ThreeSlope { .. })));
            }
        }
    }
    let Some(Part::Gearbox(csf)) = cat.part("CSF-17-100-2UH").unwrap() else {
        panic!()
    };
    assert_eq!(csf.life_convention, Some(LifeConvention::L10));
    close(csf.backdriving_torque.unwrap().si(), 3.3, "backdriving");
    close(csf.stiffness_k3.unwrap().si(), 16000.0, "K3");
    assert_eq!(
        csf.missing_for(GearboxCheck::Stiffness)[0].to_string(),
        "torsional_stiffness_Nm_per_rad or stiffness_k1_Nm_per_rad"
    );
    let Some(Part::Gearbox(apex)) = cat.part("AF042 2-stage ratio 50").unwrap() else {
        panic!()
    };
    assert_eq!(apex.kind, GearboxKind::Planetary);
    close(
        apex.torsional_stiffness.unwrap().si(),
        3.0 * 60.0 * 180.0 / PI,
        "Apex stiffness",
    );
    close(apex.efficiency.unwrap(), 0.94, "Apex efficiency");
    close(apex.input_inertia.unwrap().si(), 0.03e-4, "Apex J");
}

#[test]
fn limpact_hydraulic_motor_and_spring() {
    let (_d, cat) = catalog();
    let rot = cat.rotary_hydraulics(None).unwrap();
    assert_eq!(rot.len(), 1);
    let m = &rot[0];
    close(m.max_torque.unwrap().si(), 50.0, "torque");
    close(m.max_pressure.unwrap().si(), 8e6, "pressure");
    close(m.mass.unwrap().si(), 1.0, "mass");
    assert!(m.displacement.is_none(), "not printed, not derived");
    let springs = cat.springs(None).unwrap();
    let s = &springs[0];
    let (lo, hi) = s.stiffness_range().unwrap();
    close(lo.si(), 170.0, "k min");
    close(hi.si(), 180.0, "k max");
    assert!(s.stiffness.is_none() && s.mass.is_none() && s.max_deflection.is_none());
    assert!(cat.cylinders(None).unwrap().is_empty());
}

fn motor(cat: &Catalog, key: &str) -> Motor {
    match cat.part(key).unwrap() {
        Some(Part::Motor(m)) => m,
        other => panic!("{key}: {other:?}"),
    }
}

fn rel(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol * b.abs(), "{what}: {a} vs {b}");
}

/// The SI value of a motor figure by column name.
fn figure(m: &Motor, column: &str) -> f64 {
    m.to_record()
        .real(column)
        .unwrap_or_else(|| panic!("{} {column}", m.part))
}

#[test]
fn every_derived_value_follows_from_its_rule() {
    let (_d, cat) = catalog();
    let motors = cat.motors(None).unwrap();
    let g1: HashMap<String, HashMap<String, String>> = source("unitree_g1_actuators.csv")
        .into_iter()
        .map(|r| (format!("Unitree G1 {}", r["motor"]), r))
        .collect();
    let myact: HashMap<String, HashMap<String, String>> = source("myactuator_rmd_constants.csv")
        .into_iter()
        .map(|r| (format!("RMD-{}", r["class_name"]), r))
        .collect();
    let cheetah = source("mit_cheetah_software_actuators.csv");
    let cheetah_row = |m: &Motor| {
        let family = m.family.as_deref().unwrap();
        let joint = m.variant.as_deref().unwrap().split(", ").last().unwrap();
        cheetah
            .iter()
            .find(|r| r["robot"] == family && r["joint"] == joint)
            .unwrap()
    };
    let mut count: HashMap<DerivationRule, usize> = HashMap::new();
    for m in &motors {
        for f in m.derived_fields() {
            *count.entry(f.derivation.rule).or_default() += 1;
            let v = figure(m, f.column);
            let what = format!("{} {}", m.part, f.column);
            match f.derivation.rule {
                DerivationRule::SameFrame => {
                    // The sibling's sourced figure, a winding of the same frame.
                    let from = motor(&cat, f.derivation.from.as_deref().unwrap());
                    assert!(!from.is_derived(f.column), "{what}: chained");
                    assert_eq!(m.family, from.family, "{what}");
                    assert_eq!(m.manufacturer.as_deref(), Some("maxon"));
                    close(v, figure(&from, f.column), &what);
                    if f.column != "mass_kg" {
                        close(figure(m, "mass_kg"), figure(&from, "mass_kg"), &what);
                        close(
                            figure(m, "assigned_power_W"),
                            figure(&from, "assigned_power_W"),
                            &what,
                        );
                    } else {
                        assert_eq!(m.part_number, from.part_number, "{what}");
                    }
                    assert!(f.derivation.basis.starts_with("estimated: same frame as"));
                }
                DerivationRule::TorquePerCurrent => {
                    let n = m.integrated_ratio.unwrap_or(1.0);
                    let (t, i) = match (m.nominal_torque, m.nominal_current) {
                        (Some(t), Some(i)) => (t.si(), i.si()),
                        _ => (
                            m.continuous_stall_torque.unwrap().si(),
                            m.continuous_stall_current.unwrap().si(),
                        ),
                    };
                    rel(v, t / (i * n), 1e-5, &what);
                }
                DerivationRule::SpeedConditionVoltage => {
                    let expect = match myact.get(&m.part) {
                        Some(r) => r["no_load_speed_condition"]
                            .trim_matches(|c| c == '@' || c == 'V')
                            .parse::<f64>()
                            .unwrap(),
                        None => {
                            assert!(m.part.starts_with("AK"), "{what}");
                            48.0 // "no_load_speed_output_48V" in actuator_figures_seen.csv
                        }
                    };
                    close(v, expect, &what);
                }
                DerivationRule::StageProduct => {
                    let expect = match g1.get(&m.part) {
                        Some(r) => num(r, "gear_ratio_element2") * num(r, "gear_ratio_element3"),
                        None => 6.0 * 1.5, // Go1: KNEE_GEAR_RATIO = HIP_GEAR_RATIO * 1.5
                    };
                    rel(v, expect, 1e-9, &what);
                }
                DerivationRule::EquivalentRotorInertia => {
                    let r = &g1[&m.part];
                    let (g2, g3) = (num(r, "gear_ratio_element2"), num(r, "gear_ratio_element3"));
                    let reflected = num(r, "inertia_element1_motor_rotor_kgm2") * (g2 * g3).powi(2)
                        + num(r, "inertia_element2_kgm2") * g3 * g3
                        + num(r, "inertia_element3_kgm2");
                    rel(
                        m.reflected_inertia(1.0).unwrap().si(),
                        reflected,
                        1e-5,
                        &what,
                    );
                }
                DerivationRule::DqTorqueConstant => {
                    let r = cheetah_row(m);
                    close(v, 1.5 * num(r, "motor_kt_as_in_source_Nm_per_A"), &what);
                }
                DerivationRule::OutputTorqueLimit => {
                    let r = cheetah_row(m);
                    rel(
                        v,
                        num(r, "motor_tau_max_Nm") * num(r, "gear_ratio"),
                        1e-12,
                        &what,
                    );
                }
                other => panic!("{what}: rule {other} not used by the bundled data"),
            }
        }
    }
    let n = |r: DerivationRule| count.get(&r).copied().unwrap_or(0);
    // 17 maxon rotor inertias, 3 winding limits, 3 pole-pair counts, 2 masses.
    assert_eq!(n(DerivationRule::SameFrame), 25);
    assert_eq!(n(DerivationRule::TorquePerCurrent), 28); // 25 RMD-X + 3 TBM(S)
    assert_eq!(n(DerivationRule::SpeedConditionVoltage), 6); // 4 RMD-X V2 + 2 AK
    assert_eq!(n(DerivationRule::StageProduct), 5);
    assert_eq!(n(DerivationRule::EquivalentRotorInertia), 4);
    assert_eq!(n(DerivationRule::DqTorqueConstant), 5);
    assert_eq!(n(DerivationRule::OutputTorqueLimit), 5);
    assert_eq!(n(DerivationRule::MechanicalTimeConstant), 0);
    assert_eq!(n(DerivationRule::InsulationClass), 0);
}

#[test]
fn mechanical_time_constant_rule_reproduces_printed_inertias() {
    // J = τ_m·k_t²/R against every source that prints all four figures; no bundled row needs
    // the rule (each source with τ_m also prints J), so it is checked, not applied.
    use exoforge_catalog::provenance::inertia_from_mechanical_time_constant as j_of;
    let mut checked = 0;
    for r in source("maxon_rotor_inertia_found.csv") {
        if r["mechanical_time_constant_ms"].is_empty() || r["part_number"] == "339276" {
            continue; // 339276: its own file is doubtful (speed constant does not fit)
        }
        let j = j_of(
            num(&r, "mechanical_time_constant_ms") * 1e-3,
            num(&r, "torque_constant_mNm_per_A") * 1e-3,
            num(&r, "terminal_resistance_ohm"),
        );
        rel(j, num(&r, "rotor_inertia_kgm2"), 0.02, &r["part_number"]);
        checked += 1;
    }
    assert_eq!(checked, 6); // 339285 and the five EC-4pole 22 windings
    let (_d, cat) = catalog();
    for (key, tau_ms) in [("323772@maxon-2006", 22.3), ("353297@pastebin", 0.0)] {
        let m = motor(&cat, key);
        let tau_ms = if tau_ms > 0.0 {
            tau_ms
        } else {
            // The pastebin sheet's printed mechanical time constant, kept in its notes.
            let figs = source("actuator_figures_seen.csv");
            let f = figs
                .iter()
                .find(|f| {
                    f["part"].starts_with("variant 353297")
                        && f["parameter"] == "mechanical_time_constant"
                })
                .unwrap();
            num(f, "value")
        };
        let j = j_of(
            tau_ms * 1e-3,
            m.torque_constant.unwrap().si(),
            m.terminal_resistance.unwrap().si(),
        );
        rel(j, m.rotor_inertia.unwrap().si(), 0.02, key);
    }
}

#[test]
fn added_sources_equal_the_bundled_rows() {
    let (_d, cat) = catalog();
    // Merged figures from other documents, named per field.
    let found = source("maxon_rotor_inertia_found.csv");
    let found_for = |match_part: &str| {
        found
            .iter()
            .find(|r| {
                r["part_in_maxon_ec_flat_csv"] == match_part && !r["rotor_inertia_gcm2"].is_empty()
            })
            .unwrap()
    };
    for part in ["339285", "500267"] {
        let m = motor(&cat, part);
        let r = found_for(part);
        close(
            m.rotor_inertia.unwrap().si(),
            num(r, "rotor_inertia_gcm2") * 1e-7,
            part,
        );
        close(
            m.terminal_inductance.unwrap().si(),
            num(r, "terminal_inductance_mH") * 1e-3,
            part,
        );
        assert!(m.source_of("rotor_inertia_kgm2").contains(&r["source"]));
        assert!(m.derived_fields().is_empty());
    }
    let seasize: HashMap<String, HashMap<String, String>> = source("seasize_actuatordata.csv")
        .into_iter()
        .map(|r| (r["name_in_source"].clone(), r))
        .collect();
    for (name, part) in [("EC60 200W", "614949"), ("EC60 150W", "625858")] {
        let (m, r) = (motor(&cat, part), &seasize[name]);
        close(
            m.rotor_inertia.unwrap().si(),
            num(r, "rotor_inertia_kgm2"),
            part,
        );
        close(
            m.thermal_time_constant_winding.unwrap().si(),
            num(r, "winding_thermal_time_constant_s"),
            part,
        );
        assert!(m
            .source_of("thermal_time_constant_winding_s")
            .contains("seasize"));
        close(
            m.torque_constant.unwrap().si(),
            num(r, "torque_constant_Nm_per_A"),
            part,
        );
    }
    // New maxon rows: 411812 and the EC-4pole 22 windings (primary datasheet).
    for r in found.iter().filter(|r| {
        r["part_number"] == "411812" || r["family_as_in_source"].starts_with("EC-4pole")
    }) {
        let m = motor(&cat, &r["part_number"]);
        let pn = &r["part_number"];
        close(
            m.rotor_inertia.unwrap().si(),
            num(r, "rotor_inertia_gcm2") * 1e-7,
            pn,
        );
        close(
            m.nominal_torque.unwrap().si(),
            num(r, "nominal_torque_mNm") * 1e-3,
            pn,
        );
        close(
            m.stall_torque.unwrap().si(),
            num(r, "stall_torque_mNm") * 1e-3,
            pn,
        );
        close(
            m.torque_constant.unwrap().si(),
            num(r, "torque_constant_mNm_per_A") * 1e-3,
            pn,
        );
        close(
            m.terminal_resistance.unwrap().si(),
            num(r, "terminal_resistance_ohm"),
            pn,
        );
        close(m.mass.unwrap().si(), num(r, "mass_g") * 1e-3, pn);
        close(m.max_speed.unwrap().si(), num(r, "max_speed_rpm") * RPM, pn);
        if pn != "411812" {
            close(
                m.max_winding_temperature.unwrap().celsius(),
                num(r, "max_winding_temperature_C"),
                pn,
            );
            close(
                m.thermal_resistance_winding_housing.unwrap().si(),
                num(r, "thermal_resistance_winding_housing_K_per_W"),
                pn,
            );
            assert!(
                m.missing_for(MotorCheck::ThermalTransient).is_empty(),
                "{pn}"
            );
        }
        assert!(m.derived_fields().is_empty() && !m.identity_uncertain());
    }
    // seasize rows that match no catalogue part: kept, identity uncertain.
    for name in ["EC90_220W", "EC90_400W", "EC45_80W"] {
        let (m, r) = (motor(&cat, &format!("{name}@seasize")), &seasize[name]);
        assert!(m.identity_uncertain(), "{name}");
        close(
            m.rotor_inertia.unwrap().si(),
            num(r, "rotor_inertia_kgm2"),
            name,
        );
        close(
            m.nominal_torque.unwrap().si(),
            num(r, "nominal_torque_Nm"),
            name,
        );
        close(
            m.no_load_speed.unwrap().si(),
            num(r, "no_load_speed_rpm") * RPM,
            name,
        );
    }
    // MyActuator RMD-X: ratings at the output; V2/V3 rotor inertias kept, 2024 ones not.
    for r in source("myactuator_rmd_constants.csv") {
        let key = format!("RMD-{}", r["class_name"]);
        let m = motor(&cat, &key);
        assert_eq!(m.kind, MotorKind::QuasiDirectDrive);
        close(m.integrated_ratio.unwrap(), num(&r, "reducer_ratio"), &key);
        close(
            m.nominal_torque.unwrap().si(),
            num(&r, "rated_torque_Nm"),
            &key,
        );
        close(
            m.nominal_current.unwrap().si(),
            num(&r, "rated_current_A"),
            &key,
        );
        close(
            m.nominal_speed.unwrap().si(),
            num(&r, "rated_speed_rpm") * RPM,
            &key,
        );
        close(
            m.assigned_power.unwrap().si(),
            num(&r, "rated_power_W"),
            &key,
        );
        if r["generation"].starts_with("2024") {
            assert!(m.rotor_inertia.is_none(), "{key}");
        } else {
            close(
                m.rotor_inertia.unwrap().si(),
                num(&r, "rotor_inertia_gcm2") * 1e-7,
                &key,
            );
        }
        assert!(m.mass.is_none() && m.peak_torque.is_none() && m.terminal_resistance.is_none());
    }
    // Unitree and MIT Cheetah: simulation/control constants.
    for r in source("unitree_go1_actuators.csv") {
        let joint = if r["actuator_name_in_source"].starts_with("HIP") {
            "hip"
        } else {
            "knee"
        };
        let m = motor(&cat, &format!("Unitree Go1 {joint} actuator"));
        close(
            m.rotor_inertia.unwrap().si(),
            num(&r, "rotor_inertia_kgm2"),
            joint,
        );
        close(
            m.peak_torque.unwrap().si(),
            num(&r, "effort_limit_Nm"),
            joint,
        );
        close(
            m.max_speed.unwrap().si(),
            num(&r, "velocity_limit_rad_per_s"),
            joint,
        );
    }
    let mini = motor(&cat, "Mini Cheetah abad/hip actuator");
    close(mini.rotor_inertia.unwrap().si(), 6.3e-5, "Mini Cheetah Izz");
    close(mini.nominal_voltage.unwrap().si(), 24.0, "battery");
    assert!(
        mini.terminal_resistance.is_none(),
        "dq-model resistance not stored"
    );
}

#[test]
fn rows_of_uncertain_identity_are_flagged_and_skipped_by_default() {
    let (_d, cat) = catalog();
    let parts: Vec<Part> = cat
        .entries(&Query::all())
        .unwrap()
        .iter()
        .map(|e| e.part().unwrap())
        .collect();
    let mut uncertain: Vec<&str> = parts
        .iter()
        .filter(|p| p.identity_uncertain())
        .map(|p| p.key())
        .collect();
    uncertain.sort();
    assert_eq!(
        uncertain,
        [
            "353297@pastebin",
            "EC45_80W@seasize",
            "EC90_220W@seasize",
            "EC90_400W@seasize"
        ]
    );
    let pastebin = motor(&cat, "353297@pastebin");
    assert!(pastebin.notes.starts_with("Identity uncertain"));
    assert!(DataPolicy::DEFAULT.admit(&pastebin).is_none());
    let allow = DataPolicy {
        allow_identity_uncertain: true,
        ..DataPolicy::DEFAULT
    };
    assert_eq!(allow.admit(&pastebin), Some(pastebin));
    // Strict: the derived figures go, the sourced ones stay.
    let sibling = motor(&cat, "500266");
    let strict = DataPolicy::STRICT.admit(&sibling).unwrap();
    assert!(sibling.rotor_inertia.is_some() && strict.rotor_inertia.is_none());
    assert_eq!(strict.torque_constant, sibling.torque_constant);
    let sourced = motor(&cat, "500267");
    assert_eq!(DataPolicy::STRICT.admit(&sourced), Some(sourced));
    // Every derived figure is listed with its rule and basis, and says so as its source.
    let f = &sibling.derived_fields()[0];
    assert_eq!(
        f.to_string(),
        "rotor_inertia_kgm2: estimated: same frame as 500267 (same-frame)"
    );
    assert!(sibling
        .source_of("rotor_inertia_kgm2")
        .starts_with("derived (same-frame)"));
    assert_eq!(sibling.source_of("mass_kg"), sibling.source);
}

/// Motors a design can size without assumptions: continuous and peak torque, the torque-speed
/// envelope (k_t and R), rotor inertia and mass.
fn design_ready(m: &Motor) -> bool {
    m.rotor_inertia.is_some()
        && m.mass.is_some()
        && m.torque_constant.is_some()
        && m.terminal_resistance.is_some()
        && m.continuous_torque().is_some()
        && m.peak_torque_limit().is_some()
}

#[test]
fn motors_with_every_figure_the_design_needs() {
    let (_d, cat) = catalog();
    let motors = cat.motors(None).unwrap();
    let count = |policy: DataPolicy| {
        let mut by_family: std::collections::BTreeMap<String, usize> = Default::default();
        for m in motors.iter().filter_map(|m| policy.admit(m)) {
            if design_ready(&m) {
                *by_family
                    .entry(format!(
                        "{} {}",
                        m.family.as_deref().unwrap_or("?"),
                        m.assigned_power
                            .map_or(String::new(), |p| format!("{} W", p.si()))
                    ))
                    .or_default() += 1;
            }
        }
        by_family
    };
    let all = DataPolicy {
        allow_identity_uncertain: true,
        ..DataPolicy::DEFAULT
    };
    let default = count(DataPolicy::DEFAULT);
    let expect: Vec<(&str, usize)> = vec![
        ("EC 45 flat 50 W", 4),
        ("EC 45 flat 70 W", 5),
        ("EC 60 flat 150 W", 3),
        ("EC 60 flat 200 W", 3),
        ("EC 90 flat 260 W", 4),
        ("EC 90 flat 90 W", 5),
        ("EC-4pole 22 90 W", 5),
    ];
    assert_eq!(
        default
            .iter()
            .map(|(k, v)| (k.as_str(), *v))
            .collect::<Vec<_>>(),
        expect
    );
    // Sourced figures only: the rows whose inertia and mass a source gives for that part.
    let strict = count(DataPolicy::STRICT);
    assert_eq!(
        strict
            .iter()
            .map(|(k, v)| (k.as_str(), *v))
            .collect::<Vec<_>>(),
        [
            ("EC 45 flat 50 W", 1),
            ("EC 45 flat 70 W", 1),
            ("EC 60 flat 150 W", 1),
            ("EC 60 flat 200 W", 1),
            ("EC 90 flat 260 W", 1),
            ("EC-4pole 22 90 W", 5),
        ]
    );
    // Allowing uncertain identities adds the brushed pastebin sheet only.
    assert_eq!(count(all).values().sum::<usize>(), 30);
}

#[test]
fn a_version_2_catalog_migrates_with_the_users_rows_and_takes_the_new_bundle_on_reset() {
    use exoforge_catalog::schema::{LATEST_VERSION, MIGRATION_SQL};
    use exoforge_catalog::ResetMode;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("v2.sqlite");
    {
        let mut c = rusqlite::Connection::open(&p).unwrap();
        c.execute_batch("PRAGMA journal_mode = WAL;").unwrap();
        let tx = c.transaction().unwrap();
        tx.execute_batch(MIGRATION_SQL[0]).unwrap();
        tx.execute_batch(MIGRATION_SQL[1]).unwrap();
        tx.execute_batch(
            "PRAGMA user_version = 2;
             INSERT INTO meta VALUES ('contents', 'bundled data v1 (data/actuators)');
             INSERT INTO parts (part, category, origin) VALUES ('my-motor', 'motor', 'user'), ('500267', 'motor', 'bundled');
             INSERT INTO motors (part, kind, nominal_torque_Nm, rotor_inertia_kgm2, mass_kg, source, notes)
                 VALUES ('my-motor', 'frameless', 1.25, 2.5e-5, 0.4, 'bench test 2023', 'measured'),
                        ('500267', 'brushless', 0.964, NULL, 0.98, 'old bundle', '');",
        )
        .unwrap();
        tx.commit().unwrap();
    }
    let mut cat = Catalog::open(&p).unwrap();
    let m = cat.migrated().cloned().expect("migrated");
    assert_eq!((m.from, m.to), (2, LATEST_VERSION));
    assert_eq!(LATEST_VERSION, 3);
    let mine = motor(&cat, "my-motor");
    assert_eq!(mine.nominal_torque.unwrap().si(), 1.25);
    assert_eq!(mine.notes, "measured");
    assert!(!mine.identity_uncertain() && mine.derived_fields().is_empty());
    assert!(mine.field_sources().is_empty());
    // The old bundled row stays as it was until the bundle is reloaded.
    assert!(motor(&cat, "500267").rotor_inertia.is_none());
    cat.reset(ResetMode::KeepUser).unwrap();
    assert_eq!(cat.contents().unwrap(), bundled::BUNDLE_ID);
    assert_eq!(motor(&cat, "my-motor"), mine);
    close(
        motor(&cat, "500267").rotor_inertia.unwrap().si(),
        5060e-7,
        "new bundle",
    );
    // The new columns refuse what their rules refuse, in SQL as in the importer.
    let conn = cat.connection();
    for bad in [
        "UPDATE motors SET identity_uncertain = 2 WHERE part = 'my-motor'",
        "UPDATE motors SET derived = '[1]' WHERE part = 'my-motor'",
        "UPDATE motors SET field_sources = 'x' WHERE part = 'my-motor'",
    ] {
        assert!(conn.execute(bad, []).is_err(), "{bad}");
    }
}

#[test]
fn a_users_derived_figures_are_validated() {
    use exoforge_catalog::ImportOptions;
    let (_d, mut cat) = catalog();
    let opts = ImportOptions {
        selection: Some(exoforge_catalog::Selection::category(Category::Motor)),
        ..Default::default()
    };
    let csv = |derived: &str| {
        format!(
            "part,kind,rotor_inertia_gcm2,mass_g,source,derived\nmine,brushless,100,,bench,\"{}\"\n",
            derived.replace('"', "\"\"")
        )
    };
    let mut err = |d: &str| {
        cat.import_csv_bytes("mine.csv", csv(d).as_bytes(), &opts)
            .unwrap_err()
            .to_string()
    };
    let e = err(r#"{"mass_kg": {"rule": "other", "basis": "guess"}}"#);
    assert!(
        e.contains("names mass_kg, which is empty in this row"),
        "{e}"
    );
    let e = err(r#"{"rotor_inertia": {"rule": "other", "basis": "x"}}"#);
    assert!(e.contains("not a column of motors"), "{e}");
    let e = err(r#"{"rotor_inertia_kgm2": {"rule": "guess", "basis": "x"}}"#);
    assert!(e.contains("rules: same-frame"), "{e}");
    let ok = r#"{"rotor_inertia_kgm2": {"rule": "mechanical-time-constant", "basis": "J = 10 ms x kt^2/R"}}"#;
    cat.import_csv_bytes("mine.csv", csv(ok).as_bytes(), &opts)
        .unwrap();
    let m = motor(&cat, "mine");
    assert_eq!(
        m.derived().0["rotor_inertia_kgm2"].rule,
        DerivationRule::MechanicalTimeConstant
    );
    assert!(DataPolicy::STRICT
        .admit(&m)
        .unwrap()
        .rotor_inertia
        .is_none());
}

/// An integrated actuator whose gear ratio is only derived (the product of the source's stage
/// ratios) is left out under the strict policy — not shown as a bare motor that needs a gearbox.
#[test]
fn a_derived_integrated_ratio_leaves_the_actuator_out_under_the_strict_policy() {
    let (_d, cat) = catalog();
    let motors = cat.motors(None).unwrap();
    let derived: Vec<_> = motors
        .iter()
        .filter(|m| m.derived.0.contains_key("integrated_ratio"))
        .collect();
    assert!(!derived.is_empty());
    for m in derived {
        assert!(DataPolicy::STRICT.admit(m).is_none(), "{}", m.part);
        let kept = DataPolicy::DEFAULT.admit(m).unwrap();
        assert!(kept.integrated_ratio.is_some_and(|n| n > 1.0), "{}", m.part);
    }
    // A sourced integrated ratio stays under the strict policy.
    let sourced = motors
        .iter()
        .find(|m| m.integrated_ratio.is_some() && !m.derived.0.contains_key("integrated_ratio"))
        .unwrap();
    assert_eq!(
        DataPolicy::STRICT.admit(sourced).unwrap().integrated_ratio,
        sourced.integrated_ratio
    );
}
