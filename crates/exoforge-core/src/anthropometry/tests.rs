//! Tests of the anthropometry module. Expected values are computed from the published numbers
//! typed here as literals (de Leva 1996 Table 4; Winter 2009 Table 4.1 and Fig. 4.1), not from
//! the module's constants.

#![allow(clippy::approx_constant)] // de Leva's 0.318 is data, not 1/π

use super::*;

fn close(actual: f64, expected: f64, rel: f64, what: &str) {
    let tol = rel * expected.abs().max(1e-12);
    assert!(
        (actual - expected).abs() <= tol,
        "{what}: got {actual}, expected {expected} (tolerance {tol})"
    );
}

/// (segment, mass fraction, CoM fraction, r_sagittal, r_transverse, r_longitudinal,
/// Table 4 mean length mm).
type Lit = (Segment, f64, f64, f64, f64, f64, f64);

const DE_LEVA_MALE: [Lit; 8] = [
    (Segment::Head, 0.0694, 0.5976, 0.362, 0.376, 0.312, 203.3),
    (Segment::Trunk, 0.4346, 0.4486, 0.372, 0.347, 0.191, 531.9),
    (
        Segment::UpperArm,
        0.0271,
        0.5772,
        0.285,
        0.269,
        0.158,
        281.7,
    ),
    (Segment::Forearm, 0.0162, 0.4574, 0.276, 0.265, 0.121, 268.9),
    (Segment::Hand, 0.0061, 0.7900, 0.628, 0.513, 0.401, 86.2),
    (Segment::Thigh, 0.1416, 0.4095, 0.329, 0.329, 0.149, 422.2),
    (Segment::Shank, 0.0433, 0.4395, 0.251, 0.246, 0.102, 440.3),
    (Segment::Foot, 0.0137, 0.4415, 0.257, 0.245, 0.124, 258.1),
];

const DE_LEVA_FEMALE: [Lit; 8] = [
    (Segment::Head, 0.0668, 0.5894, 0.330, 0.359, 0.318, 200.2),
    (Segment::Trunk, 0.4257, 0.4151, 0.357, 0.339, 0.171, 529.3),
    (
        Segment::UpperArm,
        0.0255,
        0.5754,
        0.278,
        0.260,
        0.148,
        275.1,
    ),
    (Segment::Forearm, 0.0138, 0.4559, 0.261, 0.257, 0.094, 264.3),
    (Segment::Hand, 0.0056, 0.7474, 0.531, 0.454, 0.335, 78.0),
    (Segment::Thigh, 0.1478, 0.3612, 0.369, 0.364, 0.162, 368.5),
    (Segment::Shank, 0.0481, 0.4352, 0.267, 0.263, 0.092, 438.7),
    (Segment::Foot, 0.0129, 0.4014, 0.299, 0.279, 0.139, 228.3),
];

fn bilateral(s: Segment) -> f64 {
    match s {
        Segment::Head | Segment::Trunk => 1.0,
        _ => 2.0,
    }
}

fn check_de_leva(sex: Sex, stature_m: f64, mass_kg: f64, lit: &[Lit; 8], stature_mm: f64) {
    let p = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, sex),
        &SubjectInput::new(sex, stature_m, mass_kg),
    )
    .unwrap();
    let sum: f64 = lit.iter().map(|l| bilateral(l.0) * l.1).sum();
    let k = 1.0 / sum;
    close(p.mass_fraction_sum, sum, 1e-12, "mass fraction sum");
    close(p.mass_renormalisation_factor, k, 1e-12, "factor");
    assert_eq!(p.segments.len(), 8);
    for &(seg, m, c, sag, trans, long, mm) in lit {
        let s = p.segment(seg).unwrap();
        let what = format!("{sex} {seg}");
        let length = mm / stature_mm * stature_m;
        let mass = m * mass_kg * k;
        close(s.length_m, length, 1e-12, &format!("{what} length"));
        close(s.mass_kg, mass, 1e-12, &format!("{what} mass"));
        close(
            s.com_fraction_from_proximal,
            c,
            1e-15,
            &format!("{what} com"),
        );
        close(
            s.com_from_proximal_m,
            c * length,
            1e-12,
            &format!("{what} com m"),
        );
        let i = |r: f64| mass * (r * length).powi(2);
        close(
            s.inertia_ap_kgm2.unwrap(),
            i(sag),
            1e-12,
            &format!("{what} I_ap"),
        );
        close(
            s.inertia_ml_kgm2.unwrap(),
            i(trans),
            1e-12,
            &format!("{what} I_ml"),
        );
        close(
            s.inertia_long_kgm2.unwrap(),
            i(long),
            1e-12,
            &format!("{what} I_long"),
        );
        assert_eq!(f64::from(s.count), bilateral(seg));
        assert!(
            s.length_source.contains("de Leva 1996") && s.length_source.contains("Table 4"),
            "{what}"
        );
        assert!(s.length_source.contains(&format!("{mm} mm")), "{what}");
    }
    assert!((p.total_mass_kg() - mass_kg).abs() <= 1e-9);
}

#[test]
fn de_leva_male_180m_80kg_equals_table_times_inputs() {
    check_de_leva(Sex::Male, 1.80, 80.0, &DE_LEVA_MALE, 1741.0);
    // Spot values written out: thigh mass 0.1416 × 80 kg (male fractions sum to 1.0000).
    let p = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, Sex::Male),
        &SubjectInput::new(Sex::Male, 1.80, 80.0),
    )
    .unwrap();
    close(p.mass_renormalisation_factor, 1.0, 1e-12, "male factor");
    let thigh = p.segment(Segment::Thigh).unwrap();
    close(thigh.mass_kg, 11.328, 1e-12, "thigh mass");
    close(thigh.length_m, 0.436507754164273, 1e-12, "thigh length");
}

#[test]
fn de_leva_female_165m_60kg_equals_table_times_inputs() {
    check_de_leva(Sex::Female, 1.65, 60.0, &DE_LEVA_FEMALE, 1735.0);
    let p = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, Sex::Female),
        &SubjectInput::new(Sex::Female, 1.65, 60.0),
    )
    .unwrap();
    // de Leva's female fractions sum to 0.9999: every mass is scaled by 1/0.9999.
    close(p.mass_fraction_sum, 0.9999, 1e-12, "female sum");
    close(
        p.mass_renormalisation_factor,
        1.000100010001,
        1e-12,
        "female factor",
    );
}

#[test]
fn anthropometry_masses_sum_to_body_mass() {
    let cases = [
        (BspModel::DeLeva1996, Sex::Male, TrunkSegmentation::Single),
        (BspModel::DeLeva1996, Sex::Female, TrunkSegmentation::Single),
        (
            BspModel::DeLeva1996,
            Sex::Male,
            TrunkSegmentation::ThreePart,
        ),
        (
            BspModel::DeLeva1996,
            Sex::Female,
            TrunkSegmentation::ThreePart,
        ),
        (
            BspModel::DempsterWinter2009,
            Sex::Male,
            TrunkSegmentation::Single,
        ),
        (
            BspModel::DempsterWinter2009,
            Sex::Female,
            TrunkSegmentation::Single,
        ),
    ];
    for (model, sex, trunk) in cases {
        for (h, m) in [(1.80, 80.0), (1.65, 60.0), (1.20, 23.5), (2.5, 400.0)] {
            let input = SubjectInput::new(sex, h, m).with_trunk_segmentation(trunk);
            let p = segment_parameters(&bundled_table(model, sex), &input).unwrap();
            let total: f64 = p
                .segments
                .iter()
                .map(|s| f64::from(s.count) * s.mass_kg)
                .sum();
            assert!(
                (total - m).abs() <= 1e-9,
                "{model} {sex} {trunk:?} {h} m {m} kg: total {total}"
            );
        }
    }
}

#[test]
fn de_leva_three_part_trunk() {
    // de Leva Table 4, male: (segment, mass, CoM, r_sag, r_trans, r_long, length mm).
    let parts: [Lit; 3] = [
        (
            Segment::UpperTrunk,
            0.1596,
            0.2999,
            0.716,
            0.454,
            0.659,
            170.7,
        ),
        (
            Segment::MiddleTrunk,
            0.1633,
            0.4502,
            0.482,
            0.383,
            0.468,
            215.5,
        ),
        (
            Segment::LowerTrunk,
            0.1117,
            0.6115,
            0.615,
            0.551,
            0.587,
            145.7,
        ),
    ];
    let input = SubjectInput::new(Sex::Male, 1.80, 80.0)
        .with_trunk_segmentation(TrunkSegmentation::ThreePart);
    let p = segment_parameters(&bundled_table(BspModel::DeLeva1996, Sex::Male), &input).unwrap();
    assert!(p.segment(Segment::Trunk).is_none());
    assert_eq!(p.segments.len(), 10);
    close(p.mass_renormalisation_factor, 1.0, 1e-12, "factor");
    let mut mass_sum = 0.0;
    let mut length_sum = 0.0;
    for (seg, m, c, sag, trans, _long, mm) in parts {
        let s = p.segment(seg).unwrap();
        let l = mm / 1741.0 * 1.80;
        close(s.length_m, l, 1e-12, "length");
        close(s.mass_kg, m * 80.0, 1e-12, "mass");
        close(s.com_from_proximal_m, c * l, 1e-12, "com");
        close(
            s.inertia_ap_kgm2.unwrap(),
            m * 80.0 * (sag * l).powi(2),
            1e-12,
            "I_ap",
        );
        close(
            s.inertia_ml_kgm2.unwrap(),
            m * 80.0 * (trans * l).powi(2),
            1e-12,
            "I_ml",
        );
        mass_sum += s.mass_kg;
        length_sum += s.length_m;
    }
    // The parts add up to the whole trunk (0.4346 of body mass, 531.9 mm of 1741 mm).
    close(mass_sum, 0.4346 * 80.0, 1e-12, "trunk mass");
    close(length_sum, 531.9 / 1741.0 * 1.80, 1e-12, "trunk length");
}

#[test]
fn de_leva_trunk_part_lengths_add_up_to_trunk() {
    for l in [
        (170.7 + 215.5 + 145.7, 531.9),
        (142.5 + 205.3 + 181.5, 529.3),
    ] {
        close(l.0, l.1, 1e-12, "literal check");
    }
    for sex in [Sex::Male, Sex::Female] {
        let t = bundled_table(BspModel::DeLeva1996, sex);
        let frac = |seg| {
            t.primary_row(seg, sex)
                .unwrap()
                .unwrap()
                .stature_length
                .as_ref()
                .unwrap()
                .fraction_of_stature
        };
        let parts =
            frac(Segment::UpperTrunk) + frac(Segment::MiddleTrunk) + frac(Segment::LowerTrunk);
        close(parts, frac(Segment::Trunk), 1e-12, "trunk parts");
    }
}

#[test]
fn dempster_fractions_sum_to_one_and_leg_thigh_match_winter() {
    let p = segment_parameters(
        &bundled_table(BspModel::DempsterWinter2009, Sex::Male),
        &SubjectInput::new(Sex::Male, 1.80, 80.0),
    )
    .unwrap();
    // Winter Table 4.1: 2 × (0.006 + 0.016 + 0.028 + 0.0145 + 0.0465 + 0.100) + 0.081 + 0.497.
    assert!((p.mass_fraction_sum - 1.0).abs() <= 1e-12);
    assert!((p.mass_renormalisation_factor - 1.0).abs() <= 1e-12);
    assert_eq!(p.segments.len(), 8);

    // Thigh: 0.100 M, L = 0.245 H, CoM 0.433 L from the greater trochanter, ρ = 0.323 L.
    let thigh = p.segment(Segment::Thigh).unwrap();
    close(thigh.mass_kg, 8.0, 1e-12, "thigh mass");
    close(thigh.length_m, 0.441, 1e-12, "thigh length");
    close(thigh.com_from_proximal_m, 0.190953, 1e-12, "thigh com");
    close(
        thigh.inertia_ml_kgm2.unwrap(),
        0.162320065992,
        1e-9,
        "thigh I",
    );
    assert_eq!(thigh.inertia_ap_kgm2, thigh.inertia_ml_kgm2);
    assert_eq!(thigh.inertia_long_kgm2, None);
    assert_eq!(thigh.proximal_endpoint, "GTR");

    // Leg: 0.0465 M, L = 0.246 H, CoM 0.433 L from the knee, ρ = 0.302 L.
    let leg = p.segment(Segment::Shank).unwrap();
    assert_eq!(leg.label, "Leg");
    close(leg.mass_kg, 3.72, 1e-12, "leg mass");
    close(leg.length_m, 0.4428, 1e-12, "leg length");
    close(leg.com_from_proximal_m, 0.1917324, 1e-12, "leg com");
    close(
        leg.inertia_ml_kgm2.unwrap(),
        0.066523034274739,
        1e-9,
        "leg I",
    );

    // Trunk: 0.497 M, 0.288 H, no radius of gyration tabulated.
    let trunk = p.segment(Segment::Trunk).unwrap();
    close(trunk.mass_kg, 0.497 * 80.0, 1e-12, "trunk mass");
    close(trunk.length_m, 0.288 * 1.80, 1e-12, "trunk length");
    assert_eq!(trunk.inertia_ap_kgm2, None);
    assert_eq!(trunk.inertia_ml_kgm2, None);
    // Head-neck 0.182 H (approximate), CoM at 1.000 of it.
    let head = p.segment(Segment::Head).unwrap();
    close(head.length_m, 0.182 * 1.80, 1e-12, "head length");
    close(head.mass_kg, 0.081 * 80.0, 1e-12, "head mass");
    // Foot 0.152 H, hand 0.108 H, forearm 0.146 H, upper arm 0.186 H.
    for (seg, f) in [
        (Segment::Foot, 0.152),
        (Segment::Hand, 0.108),
        (Segment::Forearm, 0.146),
        (Segment::UpperArm, 0.186),
    ] {
        close(
            p.segment(seg).unwrap().length_m,
            f * 1.80,
            1e-12,
            seg.name(),
        );
    }
}

#[test]
fn dempster_is_sexless() {
    let input_m = SubjectInput::new(Sex::Male, 1.7, 70.0);
    let input_f = SubjectInput::new(Sex::Female, 1.7, 70.0);
    let t = bundled_table_both_sexes(BspModel::DempsterWinter2009);
    let m = segment_parameters(&t, &input_m).unwrap();
    let f = segment_parameters(&t, &input_f).unwrap();
    assert_eq!(m.segments, f.segments);
}

#[test]
fn explicit_length_overrides_stature_rule() {
    let input = SubjectInput::new(Sex::Male, 1.80, 80.0).with_length_m(Segment::Thigh, 0.45);
    let p = segment_parameters(&bundled_table(BspModel::DeLeva1996, Sex::Male), &input).unwrap();
    let thigh = p.segment(Segment::Thigh).unwrap();
    assert_eq!(thigh.length_m, 0.45);
    assert!(thigh.length_source.contains("explicit"));
    close(thigh.com_from_proximal_m, 0.4095 * 0.45, 1e-12, "com");
    close(
        thigh.inertia_ml_kgm2.unwrap(),
        0.1416 * 80.0 * (0.329 * 0.45f64).powi(2),
        1e-12,
        "I_ml",
    );
    // Other segments keep the stature rule.
    close(
        p.segment(Segment::Shank).unwrap().length_m,
        440.3 / 1741.0 * 1.80,
        1e-12,
        "shank",
    );
}

#[test]
fn explicit_length_errors() {
    let t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    for bad in [0.0, -0.1, 1.81, f64::NAN, f64::INFINITY] {
        let input = SubjectInput::new(Sex::Male, 1.80, 80.0).with_length_m(Segment::Foot, bad);
        let e = segment_parameters(&t, &input).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("explicit_lengths_m[foot]"), "{msg}");
        assert!(msg.contains("(0, stature_m = 1.8] m"), "{msg}");
    }
    let dup = SubjectInput::new(Sex::Male, 1.80, 80.0)
        .with_length_m(Segment::Foot, 0.25)
        .with_length_m(Segment::Foot, 0.26);
    assert_eq!(
        segment_parameters(&t, &dup).unwrap_err(),
        AnthropometryError::DuplicateExplicitLength {
            segment: Segment::Foot
        }
    );
    let absent = SubjectInput::new(Sex::Male, 1.80, 80.0).with_length_m(Segment::UpperTrunk, 0.2);
    assert!(matches!(
        segment_parameters(&t, &absent).unwrap_err(),
        AnthropometryError::ExplicitLengthNotInSegmentSet { .. }
    ));
}

#[test]
fn anthropometry_bad_input_errors_name_field_value_range() {
    let t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    for (h, shown) in [
        (0.0, "0"),
        (0.5, "0.5"),
        (1e-300, "1e-300"),
        (2.6, "2.6"),
        (f64::NAN, "NaN"),
        (-1.7, "-1.7"),
    ] {
        let e = segment_parameters(&t, &SubjectInput::new(Sex::Male, h, 80.0)).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&format!("stature_m = {shown}")) && msg.contains("(0.5, 2.5] m"),
            "{msg}"
        );
    }
    for (m, shown) in [
        (0.0, "0"),
        (10.0, "10"),
        (401.0, "401"),
        (f64::INFINITY, "inf"),
    ] {
        let e = segment_parameters(&t, &SubjectInput::new(Sex::Male, 1.8, m)).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&format!("body_mass_kg = {shown}")) && msg.contains("(10, 400] kg"),
            "{msg}"
        );
    }
    // The upper bounds themselves, and values just above the lower ones, are accepted.
    assert!(segment_parameters(&t, &SubjectInput::new(Sex::Male, 2.5, 400.0)).is_ok());
    assert!(segment_parameters(&t, &SubjectInput::new(Sex::Male, 0.51, 10.5)).is_ok());
}

#[test]
fn anthropometry_parse_names() {
    assert_eq!("male".parse::<Sex>().unwrap(), Sex::Male);
    assert_eq!("M".parse::<Sex>().unwrap(), Sex::Male);
    assert_eq!(" Female ".parse::<Sex>().unwrap(), Sex::Female);
    assert_eq!("f".parse::<Sex>().unwrap(), Sex::Female);
    let msg = "x".parse::<Sex>().unwrap_err().to_string();
    assert!(msg.contains("'x'") && msg.contains("\"male\"") && msg.contains("\"female\""));

    assert_eq!("de-leva".parse::<BspModel>().unwrap(), BspModel::DeLeva1996);
    assert_eq!(
        "Dempster".parse::<BspModel>().unwrap(),
        BspModel::DempsterWinter2009
    );
    for m in BspModel::ALL {
        assert_eq!(m.to_string().parse::<BspModel>().unwrap(), m);
    }
    let msg = "zatsiorsky".parse::<BspModel>().unwrap_err().to_string();
    assert!(
        msg.contains("zatsiorsky") && msg.contains("\"de-leva\"") && msg.contains("\"dempster\"")
    );

    for s in Segment::ALL {
        assert_eq!(s.to_string().parse::<Segment>().unwrap(), s);
    }
    assert_eq!(Segment::UpperArm.to_string(), "upper_arm");
    assert_eq!(Segment::Thigh.to_string(), "thigh");
    assert_eq!(parse_segment_label("Head 2").unwrap(), (Segment::Head, 2));
    assert_eq!(
        parse_segment_label("UpperTrunk 2").unwrap(),
        (Segment::UpperTrunk, 2)
    );
    assert_eq!(
        parse_segment_label("Upper arm").unwrap(),
        (Segment::UpperArm, 1)
    );
    assert!(parse_segment_label("Head 0").is_err());
    assert!(parse_segment_label("Head 300").is_err());
    let msg = parse_segment_label("Knee").unwrap_err().to_string();
    assert!(msg.contains("'Knee'") && msg.contains("upper_arm"), "{msg}");

    assert_eq!("any".parse::<RowSex>().unwrap(), RowSex::Any);
    assert_eq!("F".parse::<RowSex>().unwrap(), RowSex::Female);
    assert!("X".parse::<RowSex>().is_err());
}

#[test]
fn bundled_tables_are_consistent() {
    for rows in [DE_LEVA_1996_ROWS, DEMPSTER_WINTER_2009_ROWS] {
        for (i, r) in rows.iter().enumerate() {
            // Labels parse to the typed segment and variant (Winter's "Leg" / "Head neck"
            // are named differently and checked below).
            if let Ok(parsed) = parse_segment_label(r.label) {
                assert_eq!(parsed, (r.segment, r.variant), "{}", r.label);
            }
            assert!(
                !rows[..i]
                    .iter()
                    .any(|o| o.segment == r.segment && o.variant == r.variant && o.sex == r.sex),
                "duplicate {}",
                r.label
            );
        }
    }
    assert_eq!(DE_LEVA_1996_ROWS.len(), 46);
    for model in BspModel::ALL {
        let t = bundled_table_both_sexes(model);
        t.validate().unwrap();
        for sex in [Sex::Male, Sex::Female] {
            for trunk in [TrunkSegmentation::Single, TrunkSegmentation::ThreePart] {
                if model == BspModel::DempsterWinter2009 && trunk == TrunkSegmentation::ThreePart {
                    continue;
                }
                for seg in trunk.whole_body_segments() {
                    let row = t.primary_row(seg, sex).unwrap().unwrap();
                    assert!(row.stature_length.is_some(), "{model} {sex} {seg}");
                }
            }
        }
    }
    let m = bundled_table(BspModel::DeLeva1996, Sex::Male);
    assert!(m.rows.iter().all(|r| r.sex == RowSex::Male));
    assert_eq!(m.rows.len(), 23);
}

#[test]
fn dempster_three_part_trunk_is_missing() {
    let input = SubjectInput::new(Sex::Male, 1.8, 80.0)
        .with_trunk_segmentation(TrunkSegmentation::ThreePart);
    let e = segment_parameters(
        &bundled_table(BspModel::DempsterWinter2009, Sex::Male),
        &input,
    )
    .unwrap_err();
    assert_eq!(
        e,
        AnthropometryError::MissingSegment {
            table: "dempster".into(),
            segment: Segment::UpperTrunk,
            sex: Sex::Male
        }
    );
}

#[test]
fn anthropometry_table_errors() {
    let input_m = SubjectInput::new(Sex::Male, 1.8, 80.0);
    // A female-only table has no male rows.
    let female = bundled_table(BspModel::DeLeva1996, Sex::Female);
    assert!(matches!(
        segment_parameters(&female, &input_m).unwrap_err(),
        AnthropometryError::MissingSegment { .. }
    ));

    // Out-of-range value in a programmatic table.
    let mut t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    t.rows[0].com_fraction_from_proximal = 1.5;
    let msg = segment_parameters(&t, &input_m).unwrap_err().to_string();
    assert!(
        msg.contains("com_fraction_from_proximal = 1.5") && msg.contains("[0, 1]"),
        "{msg}"
    );

    // A missing length rule without explicit length.
    let mut t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    for r in &mut t.rows {
        if r.segment == Segment::Hand {
            r.stature_length = None;
        }
    }
    assert_eq!(
        segment_parameters(&t, &input_m).unwrap_err(),
        AnthropometryError::MissingLength {
            table: "de-leva".into(),
            segment: Segment::Hand
        }
    );
    // … which an explicit length repairs.
    let with_hand = input_m.clone().with_length_m(Segment::Hand, 0.09);
    assert!(segment_parameters(&t, &with_hand).is_ok());

    // Mass fractions far from 1 are rejected rather than rescaled.
    let mut t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    for r in &mut t.rows {
        if r.segment == Segment::Thigh {
            r.mass_fraction_of_body = 0.05;
        }
    }
    assert!(matches!(
        segment_parameters(&t, &input_m).unwrap_err(),
        AnthropometryError::MassFractionSum { .. }
    ));

    // Two primary rows for one segment and sex.
    let mut t = bundled_table(BspModel::DeLeva1996, Sex::Male);
    let dup = t.rows[0].clone();
    t.rows.push(dup);
    assert!(matches!(
        segment_parameters(&t, &input_m).unwrap_err(),
        AnthropometryError::AmbiguousSegment { count: 2, .. }
    ));
}

#[test]
fn de_leva_inertia_axes_follow_segment_shape() {
    // Trunk: wider than deep, larger radius about the AP axis; head: deeper than wide, larger
    // radius about the ML (flexion) axis.
    let p = segment_parameters(
        &bundled_table(BspModel::DeLeva1996, Sex::Male),
        &SubjectInput::new(Sex::Male, 1.8, 80.0),
    )
    .unwrap();
    let trunk = p.segment(Segment::Trunk).unwrap();
    assert!(trunk.inertia_ap_kgm2.unwrap() > trunk.inertia_ml_kgm2.unwrap());
    let head = p.segment(Segment::Head).unwrap();
    assert!(head.inertia_ml_kgm2.unwrap() > head.inertia_ap_kgm2.unwrap());
}
