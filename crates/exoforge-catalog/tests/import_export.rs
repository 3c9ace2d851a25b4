//! Import and export: round trips between catalogs, the FesRobex file, all-or-nothing
//! validation with every bad row listed, add/edit/remove, design runs.

use exoforge_catalog::{
    Catalog, CatalogError, Category, ImportOptions, MotorKind, NewCatalog, OpenOptions, Part,
    Query, Selection, Value,
};
use std::path::{Path, PathBuf};

fn sources(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/actuators/sources")
        .join(name)
}

fn empty_catalog(dir: &Path, name: &str) -> Catalog {
    Catalog::open_with(
        dir.join(name),
        &OpenOptions {
            new_catalog: NewCatalog::Empty,
            ..Default::default()
        },
    )
    .unwrap()
}

fn kind(text: &str) -> Option<Selection> {
    Some(Selection::parse(text).unwrap())
}

fn import_error(e: CatalogError) -> exoforge_catalog::ImportError {
    match e {
        CatalogError::Import(ie) => *ie,
        other => panic!("expected an import error, got {other}"),
    }
}

#[test]
fn export_then_import_into_another_catalog_gives_the_same_rows() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = Catalog::open(dir.path().join("a.sqlite")).unwrap();
    // A user row with awkward text and a datasheet-unit value, too.
    a.add_fields(
        kind("motor").as_ref(),
        &[
            ("part".into(), "my, \"odd\" motor\nline".into()),
            ("kind".into(), "frameless".into()),
            ("nominal_torque_mNm".into(), "123.456789".into()),
            ("no_load_speed_rpm".into(), "3333.3".into()),
            (
                "notes".into(),
                "quoted \"notes\", commas; semicolons".into(),
            ),
        ],
        "test",
    )
    .unwrap_err(); // the newline is a control character: rejected
    a.add_fields(
        kind("motor").as_ref(),
        &[
            ("part".into(), "my, \"odd\" motor".into()),
            ("kind".into(), "frameless".into()),
            ("nominal_torque_mNm".into(), "123.456789".into()),
            ("no_load_speed_rpm".into(), "3333.3".into()),
            (
                "notes".into(),
                "quoted \"notes\", commas; semicolons".into(),
            ),
        ],
        "test",
    )
    .unwrap();
    let file = dir.path().join("all.csv");
    let n = a.export_csv_file(&Query::all(), &file).unwrap();
    assert_eq!(n, a.stats().unwrap().total());

    let mut b = empty_catalog(dir.path(), "b.sqlite");
    assert_eq!(b.stats().unwrap().total(), 0);
    let summary = b.import_csv_file(&file, &ImportOptions::default()).unwrap();
    assert_eq!(summary.rows, n);
    let ea = a.entries(&Query::all()).unwrap();
    let eb = b.entries(&Query::all()).unwrap();
    assert_eq!(ea.len(), eb.len());
    for (x, y) in ea.iter().zip(&eb) {
        // Bit-for-bit the same values (f64 written in shortest round-trip form).
        assert_eq!(x.record, y.record, "{}", x.record.part());
    }

    // Per table, too.
    for c in Category::ALL {
        let f = dir.path().join(format!("{c}.csv"));
        a.export_csv_file(&Query::of(Selection::category(c)), &f)
            .unwrap();
        let mut d = empty_catalog(dir.path(), &format!("{c}.sqlite"));
        let opts = ImportOptions {
            selection: Some(Selection::category(c)),
            ..Default::default()
        };
        d.import_csv_file(&f, &opts).unwrap();
        let q = Query::of(Selection::category(c));
        let ra: Vec<_> = a
            .entries(&q)
            .unwrap()
            .into_iter()
            .map(|e| e.record)
            .collect();
        let rb: Vec<_> = d
            .entries(&q)
            .unwrap()
            .into_iter()
            .map(|e| e.record)
            .collect();
        assert_eq!(ra, rb, "{c}");
    }
    // The export refuses to overwrite the catalog itself.
    assert!(a
        .export_csv_file(&Query::all(), &dir.path().join("a.sqlite"))
        .unwrap_err()
        .to_string()
        .contains("the catalog itself"));
}

#[test]
fn fesrobex_semicolon_decimal_comma_file_imports_like_the_clean_csv() {
    let dir = tempfile::tempdir().unwrap();
    let mut clean = empty_catalog(dir.path(), "clean.sqlite");
    let mut raw = empty_catalog(dir.path(), "raw.sqlite");
    let s1 = clean
        .import_csv_file(
            &sources("maxon_ec_flat.csv"),
            &ImportOptions {
                selection: kind("brushless"),
                ..Default::default()
            },
        )
        .unwrap();
    let s2 = raw
        .import_csv_file(
            &sources("maxon_ec_flat_as_found.csv"),
            &ImportOptions {
                selection: kind("brushless"),
                delimiter: b';',
                decimal_comma: true,
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!((s1.rows, s2.rows), (34, 34));
    assert_eq!(s1.layout, None);
    assert!(s2.layout.unwrap().contains("FesRobex"));
    let a = clean.entries(&Query::all()).unwrap();
    let b = raw.entries(&Query::all()).unwrap();
    let src = Category::Motor.field_index("source").unwrap();
    for (x, y) in a.iter().zip(&b) {
        let mut x = x.record.clone();
        let mut y = y.record.clone();
        // Only the default source (the file name) differs.
        assert!(x.values[src]
            .as_str()
            .unwrap()
            .contains("maxon_ec_flat.csv"));
        assert!(y.values[src]
            .as_str()
            .unwrap()
            .contains("maxon_ec_flat_as_found.csv"));
        x.values[src] = Value::Null;
        y.values[src] = Value::Null;
        assert_eq!(x, y);
    }
    let m = raw.motors(None).unwrap();
    let m = m.iter().find(|m| m.part == "200142").unwrap();
    assert_eq!(
        m.family.as_deref(),
        Some("EC 45 flat"),
        "'Details' link text removed"
    );
    assert!((m.nominal_current.unwrap().si() - 2.14).abs() < 1e-15);
    assert!((m.terminal_resistance.unwrap().si() - 1.2).abs() < 1e-15);

    // Without --decimal-comma the semicolon file is refused row by row, naming the fix.
    let mut other = empty_catalog(dir.path(), "other.sqlite");
    let e = import_error(
        other
            .import_csv_file(
                &sources("maxon_ec_flat_as_found.csv"),
                &ImportOptions {
                    selection: kind("brushless"),
                    delimiter: b';',
                    ..Default::default()
                },
            )
            .unwrap_err(),
    );
    assert_eq!(e.bad_rows, 34);
    assert!(e.to_string().contains("--decimal-comma"), "{e}");
    // And with the default delimiter the header is one column: the error says so.
    let e = import_error(
        other
            .import_csv_file(
                &sources("maxon_ec_flat_as_found.csv"),
                &ImportOptions {
                    selection: kind("brushless"),
                    ..Default::default()
                },
            )
            .unwrap_err(),
    );
    assert!(e.to_string().contains("--delimiter ';'"), "{e}");
    assert_eq!(other.stats().unwrap().total(), 0);

    // Into the bundled catalog: every row is a duplicate unless --replace.
    let mut bundled = Catalog::open(dir.path().join("bundled.sqlite")).unwrap();
    let opts = ImportOptions {
        selection: kind("brushless"),
        delimiter: b';',
        decimal_comma: true,
        ..Default::default()
    };
    let e = import_error(
        bundled
            .import_csv_file(&sources("maxon_ec_flat_as_found.csv"), &opts)
            .unwrap_err(),
    );
    assert_eq!(e.bad_rows, 34);
    assert!(e
        .to_string()
        .contains("duplicate part: already in the catalog (motor, bundled)"));
    let before: Vec<_> = bundled.motors(None).unwrap();
    let s = bundled
        .import_csv_file(
            &sources("maxon_ec_flat_as_found.csv"),
            &ImportOptions {
                replace: true,
                defaults: vec![("manufacturer".into(), "maxon".into())],
                ..opts
            },
        )
        .unwrap();
    assert_eq!(s.replaced, 34);
    let after = bundled.motors(None).unwrap();
    assert_eq!(after.len(), before.len());
    for b in &before {
        let a = after.iter().find(|a| a.part == b.part).unwrap();
        assert_eq!(a.nominal_torque, b.nominal_torque);
        assert_eq!(a.manufacturer, b.manufacturer);
    }
}

const MOTOR_HEADER: &str =
    "part,kind,nominal_voltage_V,nominal_torque_mNm,stall_torque_mNm,rotor_inertia_gcm2,mass_g,source";

#[test]
fn each_validation_rule_names_row_field_value_and_rule() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let before = cat.stats().unwrap();
    let csv = format!(
        "{MOTOR_HEADER}\n\
         ok-1,brushless,24,400,4000,3000,600,test\n\
         neg-mass,brushless,24,400,4000,3000,-5,test\n\
         zero-torque,brushless,24,0,4000,3000,600,test\n\
         neg-voltage,brushless,-24,400,4000,3000,600,test\n\
         zero-inertia,brushless,24,400,4000,0,600,test\n\
         stall-low,brushless,24,400,300,3000,600,test\n\
         bad-kind,stepper,24,400,4000,3000,600,test\n\
         ok-1,brushless,24,400,4000,3000,600,test\n\
         200142,brushless,24,400,4000,3000,600,test\n\
         not-a-number,brushless,24,4o0,4000,3000,600,test\n"
    );
    let e = import_error(
        cat.import_csv_bytes(
            "bad.csv",
            csv.as_bytes(),
            &ImportOptions {
                selection: kind("motor"),
                ..Default::default()
            },
        )
        .unwrap_err(),
    );
    let text = e.to_string();
    println!("{text}");
    assert_eq!(e.bad_rows, 9, "every bad row is listed");
    assert_eq!(e.rows_read, 10);
    let expect = [
        "bad.csv:3: row 2 (part \"neg-mass\"): mass_g = \"-5\": must be > 0 (a mass is > 0)",
        "bad.csv:4: row 3 (part \"zero-torque\"): nominal_torque_mNm = \"0\": must be > 0 (a torque rating is > 0)",
        "bad.csv:5: row 4 (part \"neg-voltage\"): nominal_voltage_V = \"-24\": must be > 0 (a voltage rating is > 0)",
        "bad.csv:6: row 5 (part \"zero-inertia\"): rotor_inertia_gcm2 = \"0\": must be > 0 (an inertia is > 0)",
        "bad.csv:7: row 6 (part \"stall-low\"): stall_torque_mNm = \"300\": must be ≥ nominal_torque_Nm (0.4 N·m): stall torque below nominal torque",
        "bad.csv:8: row 7 (part \"bad-kind\"): kind = \"stepper\": is not known: allowed brushless, brushed, frameless, quasi-direct-drive",
        "bad.csv:9: row 8 (part \"ok-1\"): part = \"ok-1\": duplicate part: also on line 2 of this file",
        "bad.csv:10: row 9 (part \"200142\"): part = \"200142\": duplicate part: already in the catalog (motor, bundled)",
        "bad.csv:11: row 10 (part \"not-a-number\"): nominal_torque_mNm = \"4o0\": must be a number",
    ];
    for x in expect {
        assert!(text.contains(x), "missing {x:?} in\n{text}");
    }
    // All or nothing: not even the good first row was written.
    assert_eq!(cat.stats().unwrap(), before);
    assert!(cat.entry("ok-1").unwrap().is_none());

    // Ratios below 1, zero or negative.
    let csv = "part,kind,ratio,mass_kg,source\n\
               g1,planetary,0.5,1,t\n\
               g2,planetary,0,1,t\n\
               g3,planetary,-3,1,t\n\
               g4,planetary,,1,t\n\
               g5,harmonic,50,0,t\n";
    let e = import_error(
        cat.import_csv_bytes(
            "gears.csv",
            csv.as_bytes(),
            &ImportOptions {
                selection: kind("gearbox"),
                ..Default::default()
            },
        )
        .unwrap_err(),
    );
    let text = e.to_string();
    assert_eq!(e.bad_rows, 5, "{text}");
    assert!(text.contains("gears.csv:2: row 1 (part \"g1\"): ratio = \"0.5\": must be ≥ 1 (input speed / output speed"));
    assert!(text.contains("row 2 (part \"g2\"): ratio = \"0\": must be ≥ 1"));
    assert!(text.contains("row 3 (part \"g3\"): ratio = \"-3\": must be ≥ 1"));
    assert!(text.contains("row 4 (part \"g4\"): ratio (empty): is required"));
    assert!(
        text.contains("row 5 (part \"g5\"): mass_kg = \"0\": must be > 0"),
        "{text}"
    );

    // Unknown column: the whole file is refused, naming the column and what is allowed.
    let e = import_error(
        cat.import_csv_bytes(
            "cols.csv",
            b"part,kind,torque,Nominal_Torque_Nm,ratio,source\nx,brushless,1,1,2,t\n",
            &ImportOptions {
                selection: kind("motor"),
                ..Default::default()
            },
        )
        .unwrap_err(),
    );
    let text = e.to_string();
    assert!(
        text.contains("column 3 \"torque\": unknown column; allowed: category, part,"),
        "{text}"
    );
    assert!(
        text.contains(
            "column 4 \"Nominal_Torque_Nm\": unknown column (did you mean nominal_torque_Nm?"
        ),
        "{text}"
    );
    assert!(
        text.contains(
            "column 5 \"ratio\": unknown column (it is a gearbox column, not a motor one)"
        ),
        "{text}"
    );
    // Unknown kind of table.
    let e = Selection::parse("stepper").unwrap_err().to_string();
    assert!(
        e.contains("allowed a table (motor, gearbox, cylinder, rotary-hydraulic, spring)"),
        "{e}"
    );
    assert_eq!(cat.stats().unwrap(), before);
}

#[test]
fn one_bad_row_in_a_large_file_imports_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let before = cat.stats().unwrap();
    let mut csv = String::from(MOTOR_HEADER);
    csv.push('\n');
    for i in 0..5000 {
        let mass = if i == 3210 { "-1" } else { "500" };
        csv += &format!(
            "gen-{i},brushless,48,{},{},100,{mass},generated\n",
            100 + i % 50,
            5000
        );
    }
    let e = import_error(
        cat.import_csv_bytes(
            "big.csv",
            csv.as_bytes(),
            &ImportOptions {
                selection: kind("motor"),
                ..Default::default()
            },
        )
        .unwrap_err(),
    );
    assert_eq!((e.bad_rows, e.rows_read), (1, 5000));
    assert_eq!(e.rows[0].line, 3212);
    assert_eq!(e.rows[0].part.as_deref(), Some("gen-3210"));
    assert_eq!(cat.stats().unwrap(), before);
    // Fixed, it goes in whole.
    let fixed = csv.replace(",-1,generated", ",500,generated");
    let s = cat
        .import_csv_bytes(
            "big.csv",
            fixed.as_bytes(),
            &ImportOptions {
                selection: kind("motor"),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(s.rows, 5000);
    assert_eq!(cat.stats().unwrap().user(), 5000);
}

#[test]
fn mixed_files_defaults_and_units() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = empty_catalog(dir.path(), "c.sqlite");
    let csv = "category,part,kind,ratio,nominal_torque_Nm,mass_g,max_pressure_bar,bore_mm\n\
               motor,m1,brushed,,0.5,250,,\n\
               gearbox,g1,cycloidal,81,,1200,,\n\
               cylinder,c1,,,,900,210,32\n\
               gearbox,g2,planetary,10,0.5,100,,\n\
               ,x,,,,,,\n";
    let e = import_error(
        cat.import_csv_bytes("mixed.csv", csv.as_bytes(), &ImportOptions::default())
            .unwrap_err(),
    );
    let text = e.to_string();
    assert_eq!(e.bad_rows, 2, "{text}");
    assert!(
        text.contains(
            "row 4 (part \"g2\"): nominal_torque_Nm = \"0.5\": does not apply to a gearbox"
        ),
        "{text}"
    );
    assert!(
        text.contains("row 5: category (empty): is required: allowed motor, gearbox"),
        "{text}"
    );
    let good: String = csv.lines().take(4).map(|l| format!("{l}\n")).collect();
    let s = cat
        .import_csv_bytes(
            "mixed.csv",
            good.as_bytes(),
            &ImportOptions {
                defaults: vec![
                    ("manufacturer".into(), "ACME".into()),
                    ("source".into(), "test bench".into()),
                ],
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!(s.rows, 3);
    let c = cat.cylinders(None).unwrap();
    assert!((c[0].max_pressure.unwrap().si() - 21e6).abs() < 1e-6);
    assert!((c[0].bore.unwrap().si() - 0.032).abs() < 1e-15);
    assert!(
        (c[0].push_force_n().unwrap() - 21e6 * std::f64::consts::PI * 0.032f64.powi(2) / 4.0).abs()
            < 1e-6
    );
    assert_eq!(c[0].manufacturer.as_deref(), Some("ACME"));
    assert_eq!(c[0].source, "test bench");
}

#[test]
fn add_edit_remove() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let fields = |pairs: &[(&str, &str)]| -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    };
    let p = cat
        .add_fields(
            kind("brushless").as_ref(),
            &fields(&[
                ("part_number", "999001"),
                ("manufacturer", "ACME"),
                ("nominal_torque_mNm", "500"),
                ("stall_torque_Nm", "5"),
                ("rotor_inertia_gcm2", "1500"),
                ("max_winding_temperature_degC", "155"),
                ("mass_kg", "0.8"),
                ("source", "ACME datasheet rev. B"),
            ]),
            "add",
        )
        .unwrap();
    let Part::Motor(m) = p else { panic!() };
    assert_eq!(m.part, "999001", "part defaults to the part number");
    assert_eq!(m.kind, MotorKind::Brushless);
    assert!((m.max_winding_temperature.unwrap().si() - 428.15).abs() < 1e-9);
    // Duplicate key.
    let e = cat
        .add_fields(
            kind("motor").as_ref(),
            &fields(&[("part", "999001"), ("kind", "brushed")]),
            "add",
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("part = \"999001\": duplicate part: already in the catalog (motor, user)"),
        "{e}"
    );
    // Several problems at once, each named.
    let e = cat
        .add_fields(
            kind("motor").as_ref(),
            &fields(&[
                ("part", "bad"),
                ("mass_g", "-3"),
                ("nominal_torque_Nm", "1"),
                ("stall_torque_Nm", "0.5"),
            ]),
            "add",
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("mass_g = \"-3\": must be > 0"), "{e}");
    assert!(
        e.contains("kind (empty): is required: allowed brushless"),
        "{e}"
    );
    assert!(
        e.contains("stall_torque_Nm = \"0.5\": must be ≥ nominal_torque_Nm (1 N·m)"),
        "{e}"
    );

    // Edit with units; clear a field; rename.
    let p = cat
        .edit(
            "999001",
            &fields(&[
                ("nominal_torque_mNm", "600"),
                ("rotor_inertia_gcm2", ""),
                ("part", "acme-1"),
            ]),
        )
        .unwrap();
    let Part::Motor(m) = p else { panic!() };
    assert!((m.nominal_torque.unwrap().si() - 0.6).abs() < 1e-15);
    assert!(m.rotor_inertia.is_none());
    assert!(cat.entry("999001").unwrap().is_none());
    let e = cat.entry("acme-1").unwrap().unwrap();
    assert!(e.edited_at.is_some());
    // An edit that breaks a rule changes nothing.
    let err = cat
        .edit("acme-1", &fields(&[("stall_torque_mNm", "100")]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("edit acme-1: nothing changed"), "{err}");
    assert!(
        err.contains("stall_torque_mNm = \"100\": must be ≥ nominal_torque_Nm (0.6 N·m)"),
        "{err}"
    );
    let err = cat
        .edit("acme-1", &fields(&[("ratio", "3")]))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("unknown motor column \"ratio\" (it is a gearbox column)"),
        "{err}"
    );
    // Edit a bundled row.
    cat.edit("323772", &fields(&[("notes", "checked against rev. 2024")]))
        .unwrap();
    assert_eq!(cat.stats().unwrap().edited(), 1);
    // Remove.
    let gone = cat.remove("acme-1").unwrap();
    assert_eq!(gone.record.part(), "acme-1");
    let e = cat.remove("acme-1").unwrap_err().to_string();
    assert!(e.contains("no part \"acme-1\""), "{e}");
    let e = cat.get("50026").unwrap_err().to_string();
    assert!(e.contains("similar: 500266, 500267, 500268, 500269"), "{e}");
}

#[test]
fn design_runs_are_saved_and_reopened() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.sqlite");
    let mut cat = Catalog::open(&path).unwrap();
    let inputs =
        serde_json::json!({"motor": "323772@maxon-2006", "gear": "CSG-20-160", "mass_kg": 80.0});
    let results = serde_json::json!({"hip_peak_Nm": 145.743, "ok": true});
    let id = cat
        .save_design_run("hip study", &inputs, &results, "first try")
        .unwrap();
    drop(cat);
    let mut cat = Catalog::open(&path).unwrap();
    let run = cat.design_run(id).unwrap().unwrap();
    assert_eq!(run.name, "hip study");
    assert_eq!(run.inputs, inputs);
    assert_eq!(run.results, results);
    assert!(run.created_at.ends_with('Z'));
    assert_eq!(cat.design_runs().unwrap().len(), 1);
    assert!(cat.delete_design_run(id).unwrap());
    assert!(cat.design_run(id).unwrap().is_none());
}

#[test]
fn reset_modes() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let total = cat.stats().unwrap().total();
    cat.add_fields(
        kind("spring").as_ref(),
        &[
            ("part".into(), "my spring".into()),
            ("stiffness_Nm_per_deg".into(), "3".into()),
        ],
        "add",
    )
    .unwrap();
    cat.remove("500269").unwrap();
    cat.edit("200142", &[("mass_g".into(), "97".into())])
        .unwrap();
    let s = cat.stats().unwrap();
    assert_eq!((s.user(), s.bundled_removed, s.edited()), (1, 1, 1));
    cat.reset(exoforge_catalog::ResetMode::KeepUser).unwrap();
    let s = cat.stats().unwrap();
    assert_eq!(
        (s.user(), s.bundled_removed, s.edited(), s.total()),
        (1, 0, 0, total + 1)
    );
    let Some(Part::Motor(m)) = cat.part("200142").unwrap() else {
        panic!()
    };
    assert!((m.mass.unwrap().si() - 0.096).abs() < 1e-15);
    // A user part under a bundled key blocks --keep-user, naming the key; nothing changes.
    cat.remove("200142").unwrap();
    cat.add_fields(
        kind("brushed").as_ref(),
        &[("part".into(), "200142".into())],
        "add",
    )
    .unwrap();
    let e = cat
        .reset(exoforge_catalog::ResetMode::KeepUser)
        .unwrap_err()
        .to_string();
    assert!(e.contains("yours use bundled keys (200142)"), "{e}");
    assert_eq!(cat.stats().unwrap().user(), 2);
    cat.reset(exoforge_catalog::ResetMode::Bundled).unwrap();
    assert_eq!(cat.stats().unwrap().total(), total);
    cat.reset(exoforge_catalog::ResetMode::Empty).unwrap();
    assert_eq!(cat.stats().unwrap().total(), 0);
    assert_eq!(cat.contents().unwrap(), "empty");
}

#[test]
fn bom_crlf_blank_rows_and_multiline_notes() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = empty_catalog(dir.path(), "c.sqlite");
    let csv = "\u{feff}part,kind,ratio,notes\r\ng1,planetary,5,\"two\r\nlines, and a comma\"\r\n,,,\r\n\r\ng2,cycloidal,81,\r\n";
    let s = cat
        .import_csv_bytes(
            "win.csv",
            csv.as_bytes(),
            &ImportOptions {
                selection: kind("gearbox"),
                ..Default::default()
            },
        )
        .unwrap();
    assert_eq!((s.rows, s.blank_rows), (2, 1));
    let g = cat.gearboxes(None).unwrap();
    assert_eq!(g[0].notes, "two\r\nlines, and a comma");
    assert_eq!(g[1].ratio, 81.0);
    // The notes survive an export and re-import.
    let mut out = Vec::new();
    cat.export_csv(&Query::all(), &mut out).unwrap();
    let mut other = empty_catalog(dir.path(), "d.sqlite");
    other
        .import_csv_bytes("x.csv", &out, &ImportOptions::default())
        .unwrap();
    assert_eq!(other.gearboxes(None).unwrap(), g);
    // Not UTF-8: refused, naming the line.
    let e = cat
        .import_csv_bytes(
            "latin1.csv",
            b"part,kind,ratio\ng3,planetary,5\nMotor \xe9,planetary,5\n",
            &ImportOptions {
                selection: kind("gearbox"),
                ..Default::default()
            },
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3: not UTF-8"), "{e}");
}

/// CRLF files number their lines as LF files do, a column given twice is named, and a header
/// of 50 000 unknown columns is refused at once (the review of stop 25: CRLF line numbers were
/// one short, and the duplicate check compared every pair of columns).
#[test]
fn crlf_lines_duplicate_columns_and_wide_headers() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let opts = ImportOptions {
        selection: kind("motor"),
        ..Default::default()
    };
    let lf = format!(
        "{MOTOR_HEADER}\nok-a,brushless,24,400,4000,3000,600,test\nneg-mass,brushless,24,400,4000,3000,-5,test\n"
    );
    for (name, text) in [
        ("lf.csv", lf.clone()),
        ("crlf.csv", lf.replace('\n', "\r\n")),
    ] {
        let e = import_error(
            cat.import_csv_bytes(name, text.as_bytes(), &opts)
                .unwrap_err(),
        );
        assert!(e.to_string().contains(&format!("{name}:3: row 2")), "{e}");
    }
    let twice = format!("{MOTOR_HEADER},mass_g\nok-a,brushless,24,400,4000,3000,600,test,600\n");
    let e = cat
        .import_csv_bytes("twice.csv", twice.as_bytes(), &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("column \"mass_g\" appears twice"), "{e}");
    let wide: String = (0..50_000).map(|i| format!(",x{i}")).collect();
    let t0 = std::time::Instant::now();
    let e = cat
        .import_csv_bytes(
            "wide.csv",
            format!("{MOTOR_HEADER}{wide}\n").as_bytes(),
            &opts,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown column"), "{}", &e[..200.min(e.len())]);
    assert!(t0.elapsed().as_secs_f64() < 5.0, "{:?}", t0.elapsed());
}
