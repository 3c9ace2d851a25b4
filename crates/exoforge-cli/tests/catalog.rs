//! `exoforge catalog` end to end: listings in every format, show/add/edit/remove, import and
//! export between catalogs (including the FesRobex semicolon/decimal-comma file), exit codes
//! and messages, reset confirmation, and the no-data-loss guarantees with real processes
//! (SIGKILL in the middle of a large import, two writers at once, a held lock, foreign files).

use exoforge_catalog::{bundled, Catalog};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn exoforge() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_exoforge"));
    // Never touch the user's own catalog.
    c.env_remove("EXOFORGE_CATALOG")
        .env_remove("EXOFORGE_CATALOG_BUSY_TIMEOUT_MS")
        .stdin(Stdio::null());
    c
}

fn run(db: &Path, args: &[&str]) -> Output {
    exoforge()
        .arg("catalog")
        .arg("--catalog")
        .arg(db)
        .args(args)
        .output()
        .expect("run exoforge")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: Output) -> Output {
    assert!(
        o.status.success(),
        "exit {:?}\nstderr: {}",
        o.status.code(),
        stderr(&o)
    );
    o
}

fn json(o: Output) -> serde_json::Value {
    serde_json::from_str(&stdout(&ok(o))).expect("valid JSON")
}

fn input_error(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(2),
        "stdout: {}\nstderr: {}",
        stdout(o),
        stderr(o)
    );
    stderr(o)
}

fn sources(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/actuators/sources")
        .join(name)
}

fn empty_catalog(db: &Path) {
    ok(run(db, &["reset", "--empty", "--yes"]));
}

fn user_rows(db: &Path) -> u64 {
    let v = json(run(db, &["info", "--format", "json"]));
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["user"].as_u64().unwrap())
        .sum()
}

#[test]
fn list_json_holds_every_bundled_row_in_si_columns() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let v = json(run(&db, &["list", "--format", "json"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), bundled::row_count());
    assert!(v["notes"].to_string().contains("created"));
    let v = json(run(
        &db,
        &[
            "list",
            "--kind",
            "motor",
            "--columns",
            "all",
            "--format",
            "json",
        ],
    ));
    let cols: Vec<&str> = v["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    for c in [
        "nominal_torque_Nm",
        "no_load_speed_radps",
        "rotor_inertia_kgm2",
        "mass_kg",
        "thermal_resistance_winding_housing_K_per_W",
        "source",
        "notes",
        "origin",
    ] {
        assert!(cols.contains(&c), "{c}");
    }
    let rows = v["rows"].as_array().unwrap();
    // 110 bundled motors (data/actuators/motors.csv).
    assert_eq!(rows.len(), 110);
    let m = rows.iter().find(|r| r["part"] == "323772").unwrap();
    assert!((m["nominal_torque_Nm"].as_f64().unwrap() - 0.444).abs() < 1e-12);
    assert!(
        (m["no_load_speed_radps"].as_f64().unwrap() - 3190.0 * std::f64::consts::PI / 30.0).abs()
            < 1e-9
    );
    assert!((m["mass_kg"].as_f64().unwrap() - 0.6).abs() < 1e-12);
    // Not in the row's source: filled from its 2006 sibling of the same frame, flagged as derived.
    assert!((m["rotor_inertia_kgm2"].as_f64().unwrap() - 3.06e-4).abs() < 1e-12);
    // CSV and table render the same rows.
    let csv = stdout(&ok(run(
        &db,
        &["list", "--kind", "spring", "--format", "csv"],
    )));
    assert!(csv.starts_with("part,manufacturer,stiffness_Nm_per_rad,stiffness_min_Nm_per_rad,stiffness_max_Nm_per_rad,max_deflection_rad,mass_kg,origin\n"), "{csv}");
    assert!(csv.contains("LIMPACT torsion spring,\"University of Twente (in-house, LIMPACT)\",,170,180,,,bundled"), "{csv}");
    let table = stdout(&ok(run(&db, &["list", "--kind", "rotary-hydraulic"])));
    assert!(
        table.contains("LIMPACT rotary motor") && table.contains("8.0000e6"),
        "{table}"
    );
}

#[test]
fn where_filters_in_si_and_datasheet_units() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let count = |args: &[&str]| {
        json(run(&db, &[&["list", "--format", "json"], args].concat()))["rows"]
            .as_array()
            .unwrap()
            .len()
    };
    let si = count(&["--where", "nominal_torque_Nm>0.5"]);
    let mnm = count(&["--kind", "motor", "--where", "nominal_torque_mNm > 500"]);
    assert_eq!(si, mnm);
    assert!(si > 10);
    assert_eq!(
        count(&["--kind", "brushed", "--where", "no_load_speed_rpm >= 3670"]),
        7
    );
    assert_eq!(
        count(&[
            "--where",
            "kind = strain-wave and ratio = 160 and series = CSG"
        ]),
        8
    );
    assert_eq!(count(&["--kind", "frameless,quasi-direct-drive"]), 43);
    // A filter column that no table has, a typo, a type error: exit 2 with the reason.
    let e = input_error(&run(&db, &["list", "--where", "torque > 1"]));
    assert!(e.contains("unknown column \"torque\""), "{e}");
    let e = input_error(&run(
        &db,
        &["list", "--kind", "motor", "--where", "ratio > 1"],
    ));
    assert!(e.contains("it is a gearbox column"), "{e}");
    let e = input_error(&run(&db, &["list", "--where", "mass_kg > heavy"]));
    assert!(e.contains("numeric"), "{e}");
    let e = input_error(&run(&db, &["list", "--kind", "stepper"]));
    assert!(e.contains("allowed a table"), "{e}");
}

#[test]
fn where_and_part_names_cannot_inject_sql() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    for bad in [
        "mass_kg > 0; DROP TABLE motors",
        "mass_kg > 0) OR (1=1",
        "mass_kg > 0 -- x",
        "1=1",
        "part = 'x' union select * from parts",
    ] {
        let e = input_error(&run(&db, &["list", "--where", bad]));
        assert!(e.contains("--where"), "{bad}: {e}");
    }
    let evil = "x'); DROP TABLE motors; --";
    ok(run(
        &db,
        &[
            "add",
            "--kind",
            "brushed",
            "--set",
            &format!("part={evil}"),
            "--set",
            "source=test",
        ],
    ));
    let v = json(run(&db, &["show", evil, "--format", "json"]));
    assert_eq!(v["metadata"]["part"], evil);
    let v = json(run(
        &db,
        &[
            "list",
            "--where",
            &format!("part = \"{evil}\""),
            "--format",
            "json",
        ],
    ));
    assert_eq!(v["rows"].as_array().unwrap().len(), 1);
    ok(run(&db, &["remove", evil]));
    let v = json(run(&db, &["list", "--format", "json"]));
    assert_eq!(v["rows"].as_array().unwrap().len(), bundled::row_count());
}

#[test]
fn show_names_the_fields_each_check_lacks() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let v = json(run(&db, &["show", "323772", "--format", "json"]));
    let checks = v["metadata"]["checks"].as_array().unwrap();
    let thermal = checks.iter().find(|c| c["check"] == "thermal").unwrap();
    assert_eq!(thermal["available"], false);
    let missing: Vec<&str> = thermal["missing"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(
        missing,
        [
            "thermal_resistance_winding_housing_K_per_W",
            "thermal_resistance_housing_ambient_K_per_W"
        ]
    );
    let inertia = checks
        .iter()
        .find(|c| c["check"] == "reflected-inertia")
        .unwrap();
    // The rotor inertia is derived (same frame as its sibling row): the check is possible.
    assert_eq!(inertia["available"], true, "{inertia}");
    assert!(v["notes"]
        .to_string()
        .contains("other rows with part number 323772: 323772@maxon-2006"));
    // The 2006 sheet has them: value and datasheet unit side by side.
    let table = stdout(&ok(run(&db, &["show", "323772@maxon-2006"])));
    assert!(
        table.contains("rotor_inertia_kgm2") && table.contains("3060 g·cm²"),
        "{table}"
    );
    assert!(table.contains("checks possible: continuous-torque, peak-torque, speed, electrical, thermal, thermal-transient, reflected-inertia"), "{table}");
    let e = input_error(&run(&db, &["show", "32377"]));
    assert!(
        e.contains("no part \"32377\" in the catalog; similar: 323772"),
        "{e}"
    );
}

#[test]
fn add_from_toml_edit_and_remove() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let toml = dir.path().join("part.toml");
    std::fs::write(
        &toml,
        "part = \"ACME-FL-60\"\nkind = \"frameless\"\nmanufacturer = \"ACME\"\n\
         continuous_stall_torque_mNm = 800\npeak_torque_Nm = 2.4\nrotor_inertia_gcm2 = 250\n\
         mass_g = 420\nsource = \"ACME TBF-60 datasheet rev. C, p. 3\"\n",
    )
    .unwrap();
    let v = json(run(
        &db,
        &[
            "add",
            "--kind",
            "motor",
            "--from",
            toml.to_str().unwrap(),
            "--format",
            "json",
        ],
    ));
    assert_eq!(v["title"], "Added motor ACME-FL-60");
    let row = |v: &serde_json::Value, f: &str| {
        v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["field"] == f)
            .map(|r| r["value"].clone())
    };
    assert!((row(&v, "rotor_inertia_kgm2").unwrap().as_f64().unwrap() - 2.5e-5).abs() < 1e-18);
    assert!(
        (row(&v, "continuous_stall_torque_Nm")
            .unwrap()
            .as_f64()
            .unwrap()
            - 0.8)
            .abs()
            < 1e-15
    );
    // Flags only.
    ok(run(
        &db,
        &[
            "add",
            "--kind",
            "cycloidal",
            "--set",
            "part=my-rv",
            "--set",
            "ratio=81",
            "--set",
            "rated_torque_Nm=412",
            "--set",
            "source=quote 2024",
        ],
    ));
    // Bad values: exit 2, nothing added, every field named with value and rule.
    let o = run(
        &db,
        &[
            "add",
            "--kind",
            "gearbox",
            "--set",
            "part=bad",
            "--set",
            "kind=planetary",
            "--set",
            "ratio=0.5",
            "--set",
            "mass_kg=-1",
        ],
    );
    let e = input_error(&o);
    assert!(e.contains("ratio = \"0.5\": must be ≥ 1"), "{e}");
    assert!(e.contains("mass_kg = \"-1\": must be > 0"), "{e}");
    let e = input_error(&run(
        &db,
        &["add", "--kind", "motor", "--from", toml.to_str().unwrap()],
    ));
    assert!(e.contains("duplicate part"), "{e}");
    let e = input_error(&run(&db, &["add", "--kind", "motor", "--set", "bogus=1"]));
    assert!(e.contains("unknown motor column \"bogus\""), "{e}");
    // Edit with a datasheet unit; a rule between fields; rename.
    let v = json(run(
        &db,
        &[
            "edit",
            "ACME-FL-60",
            "--set",
            "peak_torque_mNm=3000",
            "--format",
            "json",
        ],
    ));
    assert!((row(&v, "peak_torque_Nm").unwrap().as_f64().unwrap() - 3.0).abs() < 1e-15);
    let e = input_error(&run(
        &db,
        &["edit", "ACME-FL-60", "--set", "peak_torque_Nm=0.5"],
    ));
    assert!(
        e.contains("peak_torque_Nm = \"0.5\": must be ≥ continuous_stall_torque_Nm (0.8 N·m)"),
        "{e}"
    );
    ok(run(
        &db,
        &["edit", "ACME-FL-60", "--set", "part=ACME-FL-60b"],
    ));
    let e = input_error(&run(
        &db,
        &["edit", "ACME-FL-60b", "--set", "nominal_torque"],
    ));
    assert!(e.contains("expected FIELD=VALUE"), "{e}");
    assert_eq!(user_rows(&db), 2);
    let v = json(run(&db, &["remove", "ACME-FL-60b", "--format", "json"]));
    assert_eq!(v["title"], "Removed motor ACME-FL-60b");
    ok(run(&db, &["remove", "my-rv"]));
    assert_eq!(user_rows(&db), 0);
    input_error(&run(&db, &["remove", "my-rv"]));
}

#[test]
fn a_bad_import_writes_nothing_and_lists_every_bad_row() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let csv = dir.path().join("parts.csv");
    std::fs::write(
        &csv,
        "part,kind,nominal_voltage_V,nominal_torque_mNm,stall_torque_mNm,mass_g,source\n\
         good,brushless,24,400,4000,600,t\n\
         m1,brushless,24,400,4000,0,t\n\
         m2,brushless,0,400,4000,600,t\n\
         m3,brushless,24,400,40,600,t\n\
         m4,servo,24,400,4000,600,t\n\
         good,brushless,24,400,4000,600,t\n",
    )
    .unwrap();
    let o = run(&db, &["import", csv.to_str().unwrap(), "--kind", "motor"]);
    let e = input_error(&o);
    assert!(e.contains("nothing imported: 5 of 6 rows are bad"), "{e}");
    for x in [
        ":3: row 2 (part \"m1\"): mass_g = \"0\": must be > 0",
        ":4: row 3 (part \"m2\"): nominal_voltage_V = \"0\": must be > 0",
        ":5: row 4 (part \"m3\"): stall_torque_mNm = \"40\": must be ≥ nominal_torque_Nm",
        ":6: row 5 (part \"m4\"): kind = \"servo\": is not known: allowed brushless",
        ":7: row 6 (part \"good\"): part = \"good\": duplicate part: also on line 2",
    ] {
        assert!(e.contains(x), "{x}\n{e}");
    }
    assert_eq!(user_rows(&db), 0);
    // An unknown column refuses the file.
    std::fs::write(&csv, "part,kind,torque_Nm\nx,brushless,1\n").unwrap();
    let e = input_error(&run(
        &db,
        &["import", csv.to_str().unwrap(), "--kind", "motor"],
    ));
    assert!(e.contains("column 3 \"torque_Nm\": unknown column"), "{e}");
    // No table given.
    let e = input_error(&run(&db, &["import", csv.to_str().unwrap()]));
    assert!(e.contains("which table?"), "{e}");
    let e = input_error(&run(
        &db,
        &["import", "/no/such/file.csv", "--kind", "motor"],
    ));
    assert!(e.contains("/no/such/file.csv"), "{e}");
    assert_eq!(user_rows(&db), 0);
}

fn export(db: &Path, file: &Path, extra: &[&str]) -> String {
    ok(run(
        db,
        &[&["export", file.to_str().unwrap()], extra].concat(),
    ));
    std::fs::read_to_string(file).unwrap()
}

#[test]
fn export_then_import_into_another_catalog_gives_the_same_rows() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.sqlite");
    let b = dir.path().join("b.sqlite");
    ok(run(
        &a,
        &[
            "add",
            "--kind",
            "spring",
            "--set",
            "part=mine",
            "--set",
            "stiffness_Nm_per_deg=3.3",
            "--set",
            "notes=a \"quoted\", note",
        ],
    ));
    let fa = dir.path().join("a.csv");
    let text_a = export(&a, &fa, &[]);
    empty_catalog(&b);
    let v = json(run(
        &b,
        &["import", fa.to_str().unwrap(), "--format", "json"],
    ));
    assert_eq!(
        v["metadata"]["rows"].as_u64().unwrap() as usize,
        bundled::row_count() + 1
    );
    let text_b = export(&b, &dir.path().join("b.csv"), &[]);
    assert_eq!(text_a, text_b, "same rows, bit for bit");
    // One table with a filter.
    let fm = dir.path().join("m.csv");
    let t = export(
        &a,
        &fm,
        &["--kind", "gearbox", "--where", "kind = planetary"],
    );
    assert!(
        t.starts_with("part,part_number,kind,manufacturer,series,size,ratio,"),
        "{t}"
    );
    assert_eq!(t.lines().count(), 3);
}

#[test]
fn the_fesrobex_file_imports_to_the_same_values_as_the_clean_csv() {
    let dir = tempfile::tempdir().unwrap();
    let clean = dir.path().join("clean.sqlite");
    let raw = dir.path().join("raw.sqlite");
    empty_catalog(&clean);
    empty_catalog(&raw);
    ok(run(
        &clean,
        &[
            "import",
            sources("maxon_ec_flat.csv").to_str().unwrap(),
            "--kind",
            "brushless",
            "--default",
            "source=FesRobex",
        ],
    ));
    let o = ok(run(
        &raw,
        &[
            "import",
            sources("maxon_ec_flat_as_found.csv").to_str().unwrap(),
            "--kind",
            "brushless",
            "--delimiter",
            ";",
            "--decimal-comma",
            "--default",
            "source=FesRobex",
        ],
    ));
    assert!(stdout(&o).contains("recognised layout: maxon web table as saved by FesRobex"));
    let a = export(&clean, &dir.path().join("a.csv"), &[]);
    let b = export(&raw, &dir.path().join("b.csv"), &[]);
    assert_eq!(a, b);
    assert_eq!(a.lines().count(), 35);
    assert!(
        a.contains(
            "\nmotor,200142,200142,brushless,,EC 45 flat,Hall,30,12,457.6253298729132,0.151,"
        ),
        "{a}"
    );
    assert!(
        a.contains(",0.0753,"),
        "75.3 mA stored as the double nearest to 0.0753 A: {a}"
    );
}

#[test]
fn reset_asks_first_and_needs_yes_without_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    ok(run(
        &db,
        &[
            "add",
            "--kind",
            "spring",
            "--set",
            "part=mine",
            "--set",
            "stiffness_Nm_per_rad=100",
        ],
    ));
    ok(run(&db, &["remove", "200142"]));
    let e = input_error(&run(&db, &["reset"]));
    assert!(
        e.contains("delete the 1 parts you added")
            && e.contains("restore 1 removed bundled parts")
            && e.contains("--yes"),
        "{e}"
    );
    assert_eq!(user_rows(&db), 1, "nothing changed");
    let v = json(run(
        &db,
        &["reset", "--keep-user", "--yes", "--format", "json"],
    ));
    assert!(v["title"].as_str().unwrap().contains("your parts kept"));
    assert_eq!(user_rows(&db), 1);
    ok(run(&db, &["show", "200142"]));
    ok(run(&db, &["reset", "--yes"]));
    assert_eq!(user_rows(&db), 0);
    let v = json(run(&db, &["list", "--format", "json"]));
    assert_eq!(v["rows"].as_array().unwrap().len(), bundled::row_count());
}

#[test]
fn the_catalog_is_chosen_by_flag_env_or_the_user_data_dir() {
    let dir = tempfile::tempdir().unwrap();
    let env_db = dir.path().join("env.sqlite");
    let flag_db = dir.path().join("flag.sqlite");
    let o = ok(exoforge()
        .args(["catalog", "info", "--format", "json"])
        .env("EXOFORGE_CATALOG", &env_db)
        .output()
        .unwrap());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["metadata"]["catalog"], env_db.display().to_string());
    assert!(env_db.exists());
    let o = ok(exoforge()
        .args([
            "catalog",
            "--catalog",
            flag_db.to_str().unwrap(),
            "info",
            "--format",
            "json",
        ])
        .env("EXOFORGE_CATALOG", &env_db)
        .output()
        .unwrap());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["metadata"]["catalog"], flag_db.display().to_string());
    // Neither: <data dir>/exoforge/catalog.sqlite (XDG_DATA_HOME on Linux), folder created.
    if cfg!(target_os = "linux") {
        let data = dir.path().join("xdg");
        let o = ok(exoforge()
            .args(["catalog", "info", "--format", "json"])
            .env("XDG_DATA_HOME", &data)
            .output()
            .unwrap());
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let expect = data.join("exoforge").join("catalog.sqlite");
        assert_eq!(v["metadata"]["catalog"], expect.display().to_string());
        assert!(expect.exists());
    }
}

#[test]
fn a_corrupt_or_foreign_file_is_reported_and_never_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let text = dir.path().join("motors.csv");
    std::fs::write(&text, "part,kind\n").unwrap();
    let sqlite = dir.path().join("other.db");
    {
        // Another program's database, made through the catalog's own connection type.
        let cat = Catalog::open(dir.path().join("tmp.sqlite")).unwrap();
        cat.connection()
            .execute("VACUUM INTO ?1", [sqlite.to_str().unwrap()])
            .unwrap();
    }
    // Make it foreign: a different application id, written by plain SQLite via the same file.
    let mut bytes = std::fs::read(&sqlite).unwrap();
    bytes[68..72].copy_from_slice(&0x1234_5678u32.to_be_bytes());
    std::fs::write(&sqlite, &bytes).unwrap();
    for (path, expect) in [
        (&text, "not an SQLite database"),
        (&sqlite, "another program"),
    ] {
        let before = std::fs::read(path).unwrap();
        for args in [
            &["list"][..],
            &["add", "--kind", "spring", "--set", "part=x"],
            &["reset", "--yes"],
            &["import", "x.csv", "--kind", "motor"],
        ] {
            let e = input_error(&run(path, args));
            assert!(e.contains(expect) && e.contains("left untouched"), "{e}");
        }
        assert_eq!(std::fs::read(path).unwrap(), before);
        let wal = PathBuf::from(format!("{}-wal", path.display()));
        assert!(!wal.exists());
    }
}

fn big_csv(path: &Path, rows: usize) {
    use std::io::Write;
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(f, "part,kind,manufacturer,nominal_voltage_V,no_load_speed_rpm,nominal_torque_mNm,stall_torque_mNm,rotor_inertia_gcm2,mass_g,source,notes").unwrap();
    for i in 0..rows {
        writeln!(
            f,
            "gen-{i:08},brushless,ACME,48,{},{},{},{},{},generated for the SIGKILL test,row {i}",
            3000 + i % 500,
            100 + i % 400,
            5000 + i % 100,
            100 + i % 50,
            300 + i % 200
        )
        .unwrap();
    }
}

#[cfg(unix)]
#[test]
fn sigkill_in_the_middle_of_a_large_import_leaves_the_catalog_as_it_was() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    ok(run(
        &db,
        &[
            "add",
            "--kind",
            "spring",
            "--set",
            "part=kept",
            "--set",
            "stiffness_Nm_per_rad=100",
        ],
    ));
    let before = export(&db, &dir.path().join("before.csv"), &[]);
    let wal = PathBuf::from(format!("{}-wal", db.display()));
    let csv = dir.path().join("big.csv");
    let mut rows = 60_000;
    let mut killed = false;
    for _attempt in 0..4 {
        big_csv(&csv, rows);
        let mut child = exoforge()
            .args([
                "catalog",
                "--catalog",
                db.to_str().unwrap(),
                "import",
                csv.to_str().unwrap(),
                "--kind",
                "motor",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Wait until the transaction has written well into the WAL, then SIGKILL.
        let t0 = Instant::now();
        let mut finished = None;
        while t0.elapsed() < Duration::from_secs(120) {
            if let Some(status) = child.try_wait().unwrap() {
                finished = Some(status);
                break;
            }
            if std::fs::metadata(&wal).map(|m| m.len()).unwrap_or(0) > 2 << 20 {
                break;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        if finished.is_some() {
            // Too fast to catch (an optimised build): undo and try a bigger file.
            ok(run(&db, &["reset", "--yes"]));
            ok(run(
                &db,
                &[
                    "add",
                    "--kind",
                    "spring",
                    "--set",
                    "part=kept",
                    "--set",
                    "stiffness_Nm_per_rad=100",
                ],
            ));
            rows *= 4;
            continue;
        }
        child.kill().unwrap(); // SIGKILL
        let status = child.wait().unwrap();
        assert_eq!(status.signal(), Some(9), "{status:?}");
        killed = true;
        break;
    }
    assert!(
        killed,
        "the import always finished before it could be killed"
    );
    assert!(
        std::fs::metadata(&wal).unwrap().len() > 2 << 20,
        "killed mid-transaction"
    );
    // The next open recovers: same rows, intact database.
    let after = export(&db, &dir.path().join("after.csv"), &[]);
    assert_eq!(before, after);
    let cat = Catalog::open(&db).unwrap();
    let check: String = cat
        .connection()
        .query_row("PRAGMA integrity_check", [], |r| r.get(0))
        .unwrap();
    assert_eq!(check, "ok");
    assert_eq!(cat.stats().unwrap().user(), 1);
    drop(cat);
    // And the import, run again to the end, goes in whole.
    let o = ok(run(
        &db,
        &[
            "import",
            csv.to_str().unwrap(),
            "--kind",
            "motor",
            "--format",
            "json",
        ],
    ));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["metadata"]["rows"].as_u64().unwrap() as usize, rows);
    println!("rows {rows}: imported in {} s", v["metadata"]["seconds"]);
}

#[test]
fn two_processes_writing_at_once_both_succeed_or_one_is_busy() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    ok(run(&db, &["info"]));
    let mut children = Vec::new();
    for prefix in ["a", "b"] {
        let csv = dir.path().join(format!("{prefix}.csv"));
        let mut text = String::from("part,kind,nominal_torque_Nm,source\n");
        for i in 0..15_000 {
            text += &format!("{prefix}-{i},brushless,0.5,concurrency test\n");
        }
        std::fs::write(&csv, text).unwrap();
        children.push(
            exoforge()
                .args([
                    "catalog",
                    "--catalog",
                    db.to_str().unwrap(),
                    "import",
                    csv.to_str().unwrap(),
                    "--kind",
                    "motor",
                ])
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap(),
        );
    }
    let mut succeeded = 0;
    for c in children {
        let o = c.wait_with_output().unwrap();
        if o.status.success() {
            succeeded += 1;
        } else {
            let e = input_error(&o);
            assert!(
                e.contains("the catalog is busy") && e.contains("nothing was changed"),
                "{e}"
            );
        }
    }
    assert!(succeeded >= 1);
    assert_eq!(user_rows(&db), 15_000 * succeeded);
}

#[test]
fn a_held_write_lock_gives_a_clear_busy_error() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let holder = Catalog::open(&db).unwrap();
    holder
        .connection()
        .execute_batch("BEGIN IMMEDIATE;")
        .unwrap();
    let t0 = Instant::now();
    let o = exoforge()
        .args([
            "catalog",
            "--catalog",
            db.to_str().unwrap(),
            "remove",
            "200142",
        ])
        .env("EXOFORGE_CATALOG_BUSY_TIMEOUT_MS", "300")
        .output()
        .unwrap();
    assert!(t0.elapsed() >= Duration::from_millis(300));
    let e = input_error(&o);
    assert!(e.contains("the catalog is busy: another process held its write lock for more than 300 ms; nothing was changed, try again"), "{e}");
    // Reading is not blocked by a writer.
    ok(run(&db, &["show", "200142"]));
    holder.connection().execute_batch("ROLLBACK;").unwrap();
    ok(run(&db, &["remove", "200142"]));
}

#[test]
fn design_runs_are_listed_and_shown() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let id = {
        let mut cat = Catalog::open(&db).unwrap();
        cat.save_design_run(
            "knee",
            &serde_json::json!({"motor": "488607"}),
            &serde_json::json!({"peak_Nm": 33.98}),
            "",
        )
        .unwrap()
    };
    let v = json(run(&db, &["runs", "--format", "json"]));
    assert_eq!(v["rows"][0]["name"], "knee");
    let v = json(run(&db, &["runs", &id.to_string(), "--format", "json"]));
    assert_eq!(v["metadata"]["results"]["peak_Nm"], 33.98);
    input_error(&run(&db, &["runs", "999"]));
}

/// `reset` on a terminal asks first (a pseudo-terminal through util-linux `script`, if there).
#[cfg(target_os = "linux")]
#[test]
fn reset_on_a_terminal_asks_and_no_means_nothing_changes() {
    if !Path::new("/usr/bin/script").exists() {
        eprintln!("skipped: no /usr/bin/script");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    ok(run(
        &db,
        &[
            "add",
            "--kind",
            "spring",
            "--set",
            "part=mine",
            "--set",
            "stiffness_Nm_per_rad=100",
        ],
    ));
    let on_tty = |answer: &str| {
        use std::io::Write;
        let cmd = format!(
            "{} catalog --catalog {} reset",
            env!("CARGO_BIN_EXE_exoforge"),
            db.display()
        );
        let mut child = Command::new("/usr/bin/script")
            .args(["-q", "-e", "-c", &cmd, "/dev/null"])
            .env_remove("EXOFORGE_CATALOG")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(answer.as_bytes())
            .unwrap();
        let o = child.wait_with_output().unwrap();
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let out = on_tty("n\n");
    assert!(
        out.contains("this will delete the 1 parts you added. Continue? [y/N]"),
        "{out}"
    );
    assert!(out.contains("Reset cancelled: nothing changed"), "{out}");
    assert_eq!(user_rows(&db), 1);
    let out = on_tty("y\n");
    assert!(out.contains("Reset: bundled data restored"), "{out}");
    assert_eq!(user_rows(&db), 0);
}

#[test]
fn a_misspelt_column_gets_a_did_you_mean() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let e = input_error(&run(&db, &["list", "--where", "torqe_Nm > 1"]));
    assert!(
        e.contains("did you mean") && e.contains("peak_torque_Nm"),
        "{e}"
    );
    let csv = dir.path().join("m.csv");
    std::fs::write(&csv, "part,torqe_Nm,source\nX,1,test\n").unwrap();
    let e = input_error(&run(
        &db,
        &["import", csv.to_str().unwrap(), "--kind", "motor"],
    ));
    assert!(
        e.contains("did you mean") && e.contains("peak_torque_Nm"),
        "{e}"
    );
}

/// A command that changes the catalog checks `--out` first: an unwritable `--out` is refused
/// and the catalog is left as it was (the review of stop 25: `reset --empty --yes --out
/// /nonexist/x` emptied the catalog, then failed).
#[test]
fn an_unwritable_out_is_refused_before_the_catalog_changes() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let listed = json(run(&db, &["list", "--format", "json"]));
    let before = listed["rows"].as_array().unwrap().len();
    let part = listed["rows"][0]["part"].as_str().unwrap().to_string();
    let nowhere = dir.path().join("no/such/folder/out.txt");
    for args in [
        vec!["reset", "--empty", "--yes"],
        vec!["remove", part.as_str()],
    ] {
        let mut args = args.clone();
        args.extend(["--out", nowhere.to_str().unwrap()]);
        let o = run(&db, &args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("--out"), "{}", stderr(&o));
    }
    let export = dir.path().join("export.csv");
    let o = run(
        &db,
        &[
            "export",
            export.to_str().unwrap(),
            "--out",
            nowhere.to_str().unwrap(),
        ],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!export.exists());
    let after = json(run(&db, &["list", "--format", "json"]))["rows"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(after, before);
}
