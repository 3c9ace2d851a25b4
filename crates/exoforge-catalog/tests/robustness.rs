//! No data loss: foreign and damaged files are reported and never written; older schemas
//! migrate with the user's rows; a second writer waits or gets a clear busy error; SQL
//! injection through part names or filters is impossible; the tables enforce their rules
//! themselves (STRICT, CHECK, foreign keys).

use exoforge_catalog::schema::{APPLICATION_ID, LATEST_VERSION, MIGRATION_SQL};
use exoforge_catalog::{
    Catalog, CatalogError, Category, Filter, ImportOptions, OpenOptions, Query, Selection,
};
use rusqlite::Connection;
use std::path::Path;
use std::time::Duration;

fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

fn assert_refused(path: &Path, expect: &str) {
    let dir = path.parent().unwrap();
    let before = snapshot(dir);
    let e = Catalog::open(path).unwrap_err();
    assert!(e.is_input(), "{e}");
    let text = e.to_string();
    assert!(text.contains(expect), "{text}");
    assert!(text.contains("left untouched"), "{text}");
    assert_eq!(snapshot(dir), before, "{}: files changed", path.display());
}

#[test]
fn foreign_and_damaged_files_are_reported_and_left_untouched() {
    let dir = tempfile::tempdir().unwrap();
    // Not SQLite at all.
    let p = dir.path().join("notes.txt");
    std::fs::write(&p, "motor list\n323772, 90 W\n").unwrap();
    assert_refused(
        &p,
        "not an SQLite database (it starts with \"motor list.32377\")",
    );
    // A short file.
    let p = dir.path().join("short.sqlite");
    std::fs::write(&p, b"SQLite").unwrap();
    assert_refused(&p, "not an SQLite database");

    // Another program's SQLite database.
    let sub = tempfile::tempdir().unwrap();
    let p = sub.path().join("foreign.sqlite");
    let c = Connection::open(&p).unwrap();
    c.execute_batch(
        "CREATE TABLE invoices (id INTEGER, total REAL); INSERT INTO invoices VALUES (1, 9.5);",
    )
    .unwrap();
    drop(c);
    assert_refused(
        &p,
        "an SQLite database of another program (it holds invoices)",
    );
    // Another program's id.
    let sub2 = tempfile::tempdir().unwrap();
    let p = sub2.path().join("other-id.sqlite");
    let c = Connection::open(&p).unwrap();
    c.execute_batch("PRAGMA application_id = 1234; VACUUM;")
        .unwrap();
    drop(c);
    assert_refused(&p, "application id 0x000004d2");

    // Our catalog, damaged: header kept, the rest overwritten.
    let sub3 = tempfile::tempdir().unwrap();
    let p = sub3.path().join("damaged.sqlite");
    drop(Catalog::open(&p).unwrap());
    let mut bytes = std::fs::read(&p).unwrap();
    assert!(bytes.len() > 8192);
    for (i, b) in bytes.iter_mut().enumerate().skip(4096) {
        *b = (i * 7 % 251) as u8;
    }
    std::fs::write(&p, &bytes).unwrap();
    assert_refused(&p, "damaged");
    // Our catalog, truncated.
    let sub4 = tempfile::tempdir().unwrap();
    let p = sub4.path().join("truncated.sqlite");
    drop(Catalog::open(&p).unwrap());
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    assert_refused(&p, "damaged");
    // Our catalog, sound but with a table dropped by hand (the review of stop 25: every
    // query then failed as an internal error).
    let sub5 = tempfile::tempdir().unwrap();
    let p = sub5.path().join("dropped.sqlite");
    drop(Catalog::open(&p).unwrap());
    let c = Connection::open(&p).unwrap();
    c.execute_batch("DROP TABLE motors;").unwrap();
    drop(c);
    assert_refused(&p, "damaged (table(s) missing: motors)");
    // A folder.
    let e = Catalog::open(dir.path()).unwrap_err().to_string();
    assert!(e.contains("is a folder"), "{e}");
    // A folder that does not exist.
    let e = Catalog::open(dir.path().join("no/such/dir/c.sqlite"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not exist"), "{e}");
}

#[test]
fn an_empty_file_or_empty_sqlite_database_becomes_a_catalog() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("empty.sqlite");
    std::fs::write(&p, b"").unwrap();
    let cat = Catalog::open(&p).unwrap();
    assert!(cat.was_created() && cat.stats().unwrap().total() > 100);
    let p = dir.path().join("vacuumed.sqlite");
    Connection::open(&p)
        .unwrap()
        .execute_batch("VACUUM;")
        .unwrap();
    let cat = Catalog::open(&p).unwrap();
    assert!(cat.was_created());
}

#[test]
fn a_newer_schema_is_refused_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.sqlite");
    drop(Catalog::open(&p).unwrap());
    Connection::open(&p)
        .unwrap()
        .execute_batch("PRAGMA user_version = 99;")
        .unwrap();
    assert_refused(
        &p,
        "written by a newer Exoforge (schema version 99; this build knows versions up to 3)",
    );
}

#[test]
fn an_older_schema_migrates_with_the_users_rows_intact() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("v1.sqlite");
    // A catalog as version 1 wrote it, holding the user's own parts.
    {
        let mut c = Connection::open(&p).unwrap();
        c.execute_batch("PRAGMA journal_mode = WAL;").unwrap();
        let tx = c.transaction().unwrap();
        tx.execute_batch(MIGRATION_SQL[0]).unwrap();
        tx.execute_batch(
            "PRAGMA user_version = 1;
             INSERT INTO meta VALUES ('contents', 'empty');
             INSERT INTO parts (part, category, origin) VALUES ('my-motor', 'motor', 'user'), ('my-gear', 'gearbox', 'user');
             INSERT INTO motors (part, kind, nominal_torque_Nm, rotor_inertia_kgm2, mass_kg, source, notes)
                 VALUES ('my-motor', 'frameless', 1.25, 2.5e-5, 0.4, 'bench test 2023', 'measured');
             INSERT INTO gearboxes (part, kind, ratio, rated_torque_Nm, source)
                 VALUES ('my-gear', 'cycloidal', 59, 120, 'quote');",
        )
        .unwrap();
        tx.commit().unwrap();
    }
    let app: i32 = Connection::open(&p)
        .unwrap()
        .pragma_query_value(None, "application_id", |r| r.get(0))
        .unwrap();
    assert_eq!(app, APPLICATION_ID);

    let mut cat = Catalog::open(&p).unwrap();
    let m = cat.migrated().cloned().expect("migrated");
    assert_eq!((m.from, m.to), (1, LATEST_VERSION));
    assert_eq!(cat.schema_version().unwrap(), LATEST_VERSION);
    // The user's rows, untouched; no bundled rows added to a catalog created empty.
    let motors = cat.motors(None).unwrap();
    assert_eq!(motors.len(), 1);
    assert_eq!(motors[0].part, "my-motor");
    assert_eq!(motors[0].nominal_torque.unwrap().si(), 1.25);
    assert_eq!(motors[0].rotor_inertia.unwrap().si(), 2.5e-5);
    assert_eq!(motors[0].notes, "measured");
    let gears = cat.gearboxes(None).unwrap();
    assert_eq!((gears[0].part.as_str(), gears[0].ratio), ("my-gear", 59.0));
    // The new table works.
    cat.save_design_run(
        "after upgrade",
        &serde_json::json!({}),
        &serde_json::json!({}),
        "",
    )
    .unwrap();
    // The backup is the old database, at version 1.
    let backup = m.backup.unwrap();
    let b = Connection::open(&backup).unwrap();
    let v: i64 = b
        .pragma_query_value(None, "user_version", |r| r.get(0))
        .unwrap();
    let n: i64 = b
        .query_row("SELECT count(*) FROM parts", [], |r| r.get(0))
        .unwrap();
    assert_eq!((v, n), (1, 2));
    // Opening again migrates nothing.
    drop(cat);
    assert!(Catalog::open(&p).unwrap().migrated().is_none());
}

#[test]
fn a_second_writer_waits_or_gets_a_clear_busy_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.sqlite");
    let holder = Catalog::open(&p).unwrap();
    let short = OpenOptions {
        busy_timeout: Duration::from_millis(200),
        ..Default::default()
    };
    let mut other = Catalog::open_with(&p, &short).unwrap();
    holder
        .connection()
        .execute_batch("BEGIN IMMEDIATE;")
        .unwrap();
    let t0 = std::time::Instant::now();
    let e = other.remove("200142").unwrap_err();
    assert!(t0.elapsed() >= Duration::from_millis(190));
    assert!(matches!(e, CatalogError::Busy { .. }), "{e}");
    assert!(e.is_input());
    assert!(e.to_string().contains("the catalog is busy"), "{e}");
    // Readers are not blocked by a writer (WAL).
    assert!(other.entry("200142").unwrap().is_some());
    holder.connection().execute_batch("ROLLBACK;").unwrap();
    other.remove("200142").unwrap();

    // Two writers at once, each importing: both succeed (the second waits).
    let csv = |prefix: &str| {
        let mut s = String::from("part,kind,nominal_torque_Nm,source\n");
        for i in 0..3000 {
            s += &format!("{prefix}-{i},brushless,0.5,thread\n");
        }
        s
    };
    let handles: Vec<_> = ["a", "b"]
        .into_iter()
        .map(|prefix| {
            let p = p.clone();
            let text = csv(prefix);
            std::thread::spawn(move || {
                let mut c = Catalog::open(&p).unwrap();
                c.import_csv_bytes(
                    prefix,
                    text.as_bytes(),
                    &ImportOptions {
                        selection: Some(Selection::category(Category::Motor)),
                        ..Default::default()
                    },
                )
                .map(|s| s.rows)
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap().unwrap(), 3000);
    }
    assert_eq!(Catalog::open(&p).unwrap().stats().unwrap().user(), 6000);
}

#[test]
fn new_catalogs_created_by_racing_processes_are_loaded_once() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("race.sqlite");
    let handles: Vec<_> = (0..4)
        .map(|_| {
            let p = p.clone();
            std::thread::spawn(move || Catalog::open(&p).map(|c| c.stats().unwrap().total()))
        })
        .collect();
    let totals: Vec<usize> = handles
        .into_iter()
        .map(|h| h.join().unwrap().unwrap())
        .collect();
    let expect = exoforge_catalog::bundled::row_count();
    assert!(totals.iter().all(|&t| t == expect), "{totals:?}");
}

#[test]
fn sql_injection_through_part_names_and_filters_is_inert() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let total = cat.stats().unwrap().total();
    let evil = [
        "x'); DROP TABLE motors; --",
        "Robert\"; DELETE FROM parts; --",
        "1 OR 1=1",
        "%",
        "_",
    ];
    for name in evil {
        cat.add_fields(
            Some(&Selection::parse("brushed").unwrap()),
            &[
                ("part".into(), name.into()),
                ("family".into(), "'; DROP TABLE parts; --".into()),
            ],
            "add",
        )
        .unwrap();
        let e = cat.get(name).unwrap();
        assert_eq!(e.record.part(), name);
        cat.edit(
            name,
            &[("notes".into(), "\"); DELETE FROM motors; --".into())],
        )
        .unwrap();
    }
    assert_eq!(cat.stats().unwrap().total(), total + evil.len());
    // Filters bind values; their text never reaches SQL.
    let q = |f: &str| {
        cat.entries(&Query::all().filtered(Filter::parse(f).unwrap()))
            .map(|v| v.len())
    };
    assert_eq!(q("part = \"x'); DROP TABLE motors; --\"").unwrap(), 1);
    assert_eq!(q("part = '1 OR 1=1'").unwrap(), 1);
    assert_eq!(q("part ~ '%'").unwrap(), 1, "no LIKE wildcards");
    assert_eq!(
        q("family = \"'; DROP TABLE parts; --\"").unwrap(),
        evil.len()
    );
    for bad in [
        "mass_kg > 0; DROP TABLE motors",
        "mass_kg > 0 -- comment",
        "mass_kg > (SELECT 1)",
        "\"mass_kg\" > 0",
        "mass_kg > 0 union select * from parts",
        "sqlite_schema.name = 'x'",
        "motors.mass_kg > 0",
    ] {
        let r = Filter::parse(bad).and_then(|f| cat.entries(&Query::all().filtered(f)));
        let e = r.expect_err(bad);
        assert!(matches!(e, CatalogError::Usage(_)), "{bad}: {e}");
    }
    for name in evil {
        cat.remove(name).unwrap();
    }
    assert_eq!(cat.stats().unwrap().total(), total);
}

#[test]
fn the_tables_enforce_their_rules_themselves() {
    let dir = tempfile::tempdir().unwrap();
    let cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let c = cat.connection();
    let mode: String = c
        .pragma_query_value(None, "journal_mode", |r| r.get(0))
        .unwrap();
    let fk: i64 = c
        .pragma_query_value(None, "foreign_keys", |r| r.get(0))
        .unwrap();
    assert_eq!((mode.as_str(), fk), ("wal", 1));
    let strict: i64 = c
        .query_row(
            "SELECT count(*) FROM pragma_table_list WHERE strict = 1 AND schema = 'main'",
            [],
            |r| r.get(0),
        )
        .unwrap();
    assert_eq!(
        strict, 8,
        "parts, meta, design_runs and the five part tables"
    );
    let fails = |sql: &str| {
        let e = c.execute_batch(&format!("BEGIN; {sql}; ROLLBACK;"));
        let _ = c.execute_batch("ROLLBACK;");
        e.is_err()
    };
    let reg = "INSERT INTO parts (part, category, origin) VALUES ('t', 'motor', 'user');";
    assert!(!fails(&format!(
        "{reg} INSERT INTO motors (part, kind, mass_kg, source) VALUES ('t', 'brushed', 1, 's')"
    )));
    assert!(fails(&format!(
        "{reg} INSERT INTO motors (part, kind, mass_kg, source) VALUES ('t', 'brushed', -1, 's')"
    )));
    assert!(fails(&format!("{reg} INSERT INTO motors (part, kind, mass_kg, source) VALUES ('t', 'brushed', 'heavy', 's')")));
    assert!(fails(&format!(
        "{reg} INSERT INTO motors (part, kind, source) VALUES ('t', 'stepper', 's')"
    )));
    assert!(fails(&format!(
        "{reg} INSERT INTO motors (part, kind, nominal_torque_Nm, stall_torque_Nm, source) VALUES ('t', 'brushed', 1, 0.5, 's')"
    )));
    // No component row without its registry row, nor under another table's key.
    assert!(fails(
        "INSERT INTO motors (part, kind, source) VALUES ('orphan', 'brushed', 's')"
    ));
    assert!(fails(
        "INSERT INTO gearboxes (part, kind, ratio, source) VALUES ('200142', 'planetary', 5, 's')"
    ));
    assert!(fails(&format!("{reg} INSERT INTO gearboxes (part, category, kind, ratio, source) VALUES ('t', 'motor', 'planetary', 5, 's')")));
    assert!(fails(
        "INSERT INTO parts (part, category, origin) VALUES ('323772', 'gearbox', 'user')"
    ));
    assert!(fails(
        "INSERT INTO gearboxes (part, kind, ratio, source) VALUES ('x', 'planetary', 0.5, 's')"
    ));
    assert!(fails("INSERT INTO design_runs (name, exoforge_version, inputs_json, results_json) VALUES ('r', '0', '{not json', '{}')"));
}

fn user_motor(name: &str) -> Vec<(String, String)> {
    vec![
        ("part".into(), name.into()),
        ("kind".into(), "frameless".into()),
        ("nominal_torque_mNm".into(), "100".into()),
        ("no_load_speed_rpm".into(), "3000".into()),
    ]
}

/// Issue 17 item 8: `add` stored '  spaces  ' as 'spaces', and show / edit / remove with the
/// name as typed then failed.
#[test]
fn a_name_added_with_blanks_is_found_by_the_same_text() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let motor = Selection::parse("motor").unwrap();
    cat.add_fields(Some(&motor), &user_motor("  spaces  "), "add")
        .unwrap();
    assert_eq!(cat.get("  spaces  ").unwrap().record.part(), "spaces");
    assert!(cat.get("spaces").is_ok());
    cat.edit("  spaces  ", &[("notes".into(), "edited".into())])
        .unwrap();
    assert_eq!(cat.remove("  spaces  ").unwrap().record.part(), "spaces");
    let e = cat.get("  spaces  ").unwrap_err().to_string();
    assert!(e.contains("no part") && e.contains("c.sqlite"), "{e}");
}

/// Issue 17 item 8: in a read-only directory even `catalog list` failed; a read-only open
/// reads and never writes.
#[test]
fn a_read_only_open_reads_and_never_writes() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.sqlite");
    drop(Catalog::open(&path).unwrap());
    let before = std::fs::read(&path).unwrap();
    let opts = OpenOptions {
        read_only: true,
        ..Default::default()
    };
    let mut cat = Catalog::open_with(&path, &opts).unwrap();
    assert!(cat.stats().unwrap().total() > 0);
    let motor = Selection::parse("motor").unwrap();
    let e = cat
        .add_fields(Some(&motor), &user_motor("ro"), "add")
        .unwrap_err();
    assert!(matches!(e, CatalogError::Unavailable { .. }), "{e}");
    assert!(e.to_string().contains("c.sqlite"), "{e}");
    drop(cat);
    assert_eq!(std::fs::read(&path).unwrap(), before);
    // In a folder this process cannot write (not testable as root, who can write anyway).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o555)).unwrap();
        let writable = std::fs::File::create(dir.path().join("probe")).is_ok();
        if !writable {
            let e = Catalog::open(&path)
                .and_then(|mut c| c.add_fields(Some(&motor), &user_motor("x"), "add"));
            assert!(e.is_err());
            let cat = Catalog::open_with(&path, &opts).unwrap();
            assert!(cat.stats().unwrap().total() > 0);
        }
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    // A catalog at a path given by the environment (run by hand on a read-only mount, see
    // docs/robustness.md).
    if let Some(p) = std::env::var_os("EXOFORGE_READ_ONLY_CATALOG") {
        let cat = Catalog::open_with(Path::new(&p), &opts).unwrap();
        assert!(cat.stats().unwrap().total() > 0);
    }
}

/// Issue 17 item 7: a CSV cut inside its last quoted field stored the truncated text.
#[test]
fn an_import_cut_inside_a_quoted_field_is_refused_with_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let mut cat = Catalog::open(dir.path().join("c.sqlite")).unwrap();
    let before = cat.stats().unwrap().total();
    let opts = ImportOptions {
        selection: Some(Selection::parse("motor").unwrap()),
        ..Default::default()
    };
    let text = "part,kind,nominal_torque_mNm,no_load_speed_rpm,notes\nm1,frameless,100,3000,\"ok\"\nm2,frameless,100,3000,\"cut he";
    let e = cat
        .import_csv_bytes("cut.csv", text.as_bytes(), &opts)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cut.csv") && e.contains("line 3, column 5") && e.contains("not closed"),
        "{e}"
    );
    assert_eq!(cat.stats().unwrap().total(), before);
    // The whole file, closed, imports.
    cat.import_csv_bytes("ok.csv", format!("{text}re\"\n").as_bytes(), &opts)
        .unwrap();
    assert_eq!(
        cat.get("m2")
            .unwrap()
            .record
            .get("notes")
            .map(|v| v.to_csv()),
        Some("cut here".into())
    );
    // A device is refused by name, not read until memory runs out.
    #[cfg(unix)]
    {
        let e = cat
            .import_csv_file(Path::new("/dev/zero"), &opts)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/dev/zero") && e.contains("not a regular file"),
            "{e}"
        );
    }
}
