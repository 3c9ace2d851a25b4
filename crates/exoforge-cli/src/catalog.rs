//! `exoforge catalog …`: the actuator catalog (SQLite) — list, show, add, edit, remove,
//! import, export, reset, info, runs. The database is `--catalog PATH`, else
//! `$EXOFORGE_CATALOG`, else `<user data dir>/exoforge/catalog.sqlite`; a new one is filled with
//! the bundled data. Units are SI in every column name; datasheet units are accepted on input
//! (`nominal_torque_mNm`, `no_load_speed_rpm`, `mass_g`, …). Exit codes: 0, 2 (bad input, a
//! file that is not a catalog, a busy catalog), 1 (internal error).

use crate::error::CliError;
use crate::report::{Cell, Report};
use clap::{Args, Subcommand};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::fields::{display_value, FieldType};
use exoforge_study::catalog_db::{
    Catalog, CatalogError, Category, Entry, Filter, ImportOptions, Query, ResetMode, Selection,
    Value,
};
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

impl From<CatalogError> for CliError {
    /// As the study classifies it (input or internal).
    fn from(e: CatalogError) -> Self {
        exoforge_study::StudyError::from(e).into()
    }
}

#[derive(Args, Debug)]
pub struct CatalogArgs {
    /// The catalog database file (default: $EXOFORGE_CATALOG, else
    /// <user data dir>/exoforge/catalog.sqlite). A new file gets the bundled data.
    #[arg(long, global = true, value_name = "PATH")]
    catalog: Option<PathBuf>,
    #[command(subcommand)]
    command: CatalogCommand,
}

#[derive(Subcommand, Debug)]
enum CatalogCommand {
    /// List parts: every table, or --kind (motor, gearbox, cylinder, rotary-hydraulic, spring,
    /// or a kind such as brushless, strain-wave), filtered with --where.
    List(ListArgs),
    /// Every figure of one part (SI and datasheet units), its source and doubts, and which
    /// sizing checks it lacks fields for.
    Show(PartArg),
    /// Add a part from a TOML file (--from) and/or --set FIELD=VALUE.
    Add(AddArgs),
    /// Change fields of a part: --set FIELD=VALUE (empty VALUE clears; part=NEW renames).
    Edit(EditArgs),
    /// Remove a part (prints what was removed).
    Remove(PartArg),
    /// Import a CSV file: every row or none; every bad row is listed.
    Import(ImportArgs),
    /// Export parts to a CSV file in SI units (it imports back to the same rows).
    Export(ExportArgs),
    /// Restore the bundled data. Asks first; without a terminal, pass --yes.
    Reset(ResetArgs),
    /// The catalog file, its schema version and row counts.
    Info,
    /// Saved design runs: the list, or one run's inputs and results.
    Runs(RunsArgs),
}

#[derive(Args, Debug)]
struct ListArgs {
    /// Tables or kinds, comma-separated (motor, gearbox, cylinder, rotary-hydraulic, spring,
    /// brushless, brushed, frameless, quasi-direct-drive, strain-wave, planetary, cycloidal).
    #[arg(long)]
    kind: Option<String>,
    /// Filter, e.g. 'nominal_torque_Nm > 0.5 and mass_kg < 1' (operators = != < <= > >= ~ !~,
    /// and, or, not, is null, in (…); datasheet units allowed: nominal_torque_mNm > 500).
    #[arg(long = "where", value_name = "EXPR")]
    filter: Option<String>,
    /// Columns: a comma-separated list, or `all` (default: a summary).
    #[arg(long)]
    columns: Option<String>,
}

#[derive(Args, Debug)]
struct PartArg {
    /// The part's key (see `catalog list`).
    part: String,
}

#[derive(Args, Debug)]
struct AddArgs {
    /// The table (motor, gearbox, cylinder, rotary-hydraulic, spring) or a kind (brushless, …).
    #[arg(long)]
    kind: Option<String>,
    /// A TOML file with one part: `part = "…"`, `nominal_torque_mNm = 444`, `source = "…"`, …
    #[arg(long, value_name = "FILE")]
    from: Option<PathBuf>,
    /// FIELD=VALUE (repeatable; overrides the file).
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    set: Vec<String>,
}

#[derive(Args, Debug)]
struct EditArgs {
    /// The part's key.
    part: String,
    /// FIELD=VALUE (repeatable).
    #[arg(long = "set", value_name = "FIELD=VALUE", required = true)]
    set: Vec<String>,
}

#[derive(Args, Debug)]
struct ImportArgs {
    /// The CSV file.
    file: PathBuf,
    /// The table or kind of every row (else the file needs a `category` column).
    #[arg(long)]
    kind: Option<String>,
    /// Field delimiter: ',' (default), ';', 'tab' or any single character.
    #[arg(long, default_value = ",")]
    delimiter: String,
    /// Numbers use a decimal comma (2,14); needs another delimiter than ','.
    #[arg(long)]
    decimal_comma: bool,
    /// FIELD=VALUE for rows that leave the field empty (repeatable), e.g. manufacturer=maxon.
    #[arg(long = "default", value_name = "FIELD=VALUE")]
    defaults: Vec<String>,
    /// Replace parts that exist already (same key and table) instead of rejecting the rows.
    #[arg(long)]
    replace: bool,
}

#[derive(Args, Debug)]
struct ExportArgs {
    /// The CSV file to write (atomically).
    file: PathBuf,
    /// Tables or kinds, comma-separated (default: everything, with a category column).
    #[arg(long)]
    kind: Option<String>,
    /// Filter, as for `list`.
    #[arg(long = "where", value_name = "EXPR")]
    filter: Option<String>,
}

#[derive(Args, Debug)]
struct ResetArgs {
    /// Do not ask.
    #[arg(long)]
    yes: bool,
    /// Restore only the bundled rows; keep the parts you added.
    #[arg(long, conflicts_with = "empty")]
    keep_user: bool,
    /// Leave the catalog with no parts at all.
    #[arg(long)]
    empty: bool,
}

#[derive(Args, Debug)]
struct RunsArgs {
    /// A run's id: its inputs and results (default: the list).
    id: Option<i64>,
}

pub fn run(args: &CatalogArgs) -> Result<Report, CliError> {
    let choice = CatalogChoice::from_args(args.catalog.clone(), false)?;
    let reads_only = matches!(
        args.command,
        CatalogCommand::List(_)
            | CatalogCommand::Show(_)
            | CatalogCommand::Export(_)
            | CatalogCommand::Info
            | CatalogCommand::Runs(_)
    );
    let mut cat = if reads_only {
        choice.open()?
    } else {
        choice.open_for_writing()?
    };
    let mut report = match &args.command {
        CatalogCommand::List(a) => list(&cat, a)?,
        CatalogCommand::Show(a) => show(&cat, &cat.get(&a.part)?, "")?,
        CatalogCommand::Add(a) => add(&mut cat, a)?,
        CatalogCommand::Edit(a) => {
            let sets = pairs(&a.set, "--set")?;
            let part = cat.edit(&a.part, &sets)?;
            show(&cat, &cat.get(part.key())?, "Edited ")?
        }
        CatalogCommand::Remove(a) => {
            let gone = cat.remove(&a.part)?;
            let mut r = show(&cat, &gone, "Removed ")?;
            r.note(match gone.origin {
                exoforge_study::catalog_db::Origin::Bundled => {
                    "a bundled part: `exoforge catalog reset --keep-user` brings it back"
                }
                exoforge_study::catalog_db::Origin::User => {
                    "the figures above are all it held (`catalog add --set …` to add it back)"
                }
            });
            r
        }
        CatalogCommand::Import(a) => import(&mut cat, a)?,
        CatalogCommand::Export(a) => export(&cat, a)?,
        CatalogCommand::Reset(a) => reset(&mut cat, a)?,
        CatalogCommand::Info => info(&cat)?,
        CatalogCommand::Runs(a) => runs(&cat, a)?,
    };
    report.note(format!("catalog: {}", cat.path().display()));
    if cat.was_created() {
        report.note(format!(
            "created {} with {}",
            cat.path().display(),
            cat.contents()?
        ));
    }
    if let Some(m) = cat.migrated() {
        report.note(format!(
            "migrated the catalog from schema version {} to {}{}",
            m.from,
            m.to,
            m.backup
                .as_ref()
                .map(|b| format!("; the old file was copied to {}", b.display()))
                .unwrap_or_default()
        ));
    }
    report
        .metadata
        .insert("catalog".into(), json!(cat.path().display().to_string()));
    Ok(report)
}

/// `FIELD=VALUE` pairs.
fn pairs(items: &[String], flag: &str) -> Result<Vec<(String, String)>, CliError> {
    items
        .iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok((k.trim().to_string(), v.to_string())),
            _ => Err(CliError::input(format!(
                "{flag} {s:?}: expected FIELD=VALUE, e.g. {flag} nominal_torque_mNm=444"
            ))),
        })
        .collect()
}

fn query(kind: Option<&str>, filter: Option<&str>) -> Result<Query, CliError> {
    Ok(exoforge_study::catalog::query(kind, filter)?)
}

fn cell(v: &Value) -> Cell {
    match v {
        Value::Null => Cell::Empty,
        Value::Real(x) => Cell::Number(*x),
        Value::Integer(i) => Cell::Integer(*i),
        Value::Text(s) if s.is_empty() => Cell::Empty,
        Value::Text(s) => Cell::Text(s.clone()),
    }
}

const MIXED_SUMMARY: &[&str] = &[
    "category",
    "part",
    "kind",
    "manufacturer",
    "family",
    "series",
    "part_number",
    "mass_kg",
    "origin",
];

fn list(cat: &Catalog, a: &ListArgs) -> Result<Report, CliError> {
    let q = query(a.kind.as_deref(), a.filter.as_deref())?;
    let cats = q.categories();
    let entries = cat.entries(&q)?;
    // The tables actually searched: a filter skips those that lack one of its columns.
    let searched: Vec<Category> = cats
        .iter()
        .copied()
        .filter(|c| q.filter.as_ref().is_none_or(|f| f.applies_to(*c)))
        .collect();
    let single = searched.len() == 1;
    let cats = if single { searched } else { cats };
    let columns: Vec<String> = match a.columns.as_deref().map(str::trim) {
        Some("all") => {
            let mut c: Vec<String> = Catalog::export_columns(&cats)
                .into_iter()
                .map(String::from)
                .collect();
            c.push("origin".into());
            c
        }
        Some(list) => {
            let allowed: Vec<&str> = Catalog::export_columns(&cats);
            let mut out = Vec::new();
            for c in list.split(',').map(str::trim).filter(|c| !c.is_empty()) {
                if c != "origin" && c != "category" && !allowed.contains(&c) {
                    return Err(CliError::input(format!(
                        "--columns {c:?}: not a column of {}; allowed: all, origin, {}",
                        cats.iter().map(|c| c.name()).collect::<Vec<_>>().join(", "),
                        allowed.join(", ")
                    )));
                }
                out.push(c.to_string());
            }
            if out.is_empty() {
                return Err(CliError::input("--columns: empty"));
            }
            out
        }
        None if single => {
            let mut c: Vec<String> = cats[0]
                .summary_columns()
                .iter()
                .map(|s| s.to_string())
                .collect();
            c.push("origin".into());
            c
        }
        None => MIXED_SUMMARY.iter().map(|s| s.to_string()).collect(),
    };
    let what = match &q.selections[..] {
        [] => "parts".to_string(),
        s => s.iter().map(|s| s.name()).collect::<Vec<_>>().join(", "),
    };
    let mut r = Report::new(
        format!("Catalog: {} {what}", entries.len()),
        columns.clone(),
    );
    for e in &entries {
        let row = columns
            .iter()
            .map(|c| match c.as_str() {
                "category" => Cell::Text(e.record.category.name().into()),
                "origin" => Cell::Text(e.origin.as_str().into()),
                col => e.record.get(col).map_or(Cell::Empty, cell),
            })
            .collect();
        r.push(row);
    }
    r.note("SI units (column names); an empty cell: not given by the source");
    if let Some(f) = &q.filter {
        r.note(format!("filter: {}", f.text()));
        let skipped: Vec<&str> = cats
            .iter()
            .filter(|c| !f.applies_to(**c))
            .map(|c| c.name())
            .collect();
        if !skipped.is_empty() && q.selections.is_empty() {
            r.note(format!(
                "not searched (they lack a column of the filter): {}",
                skipped.join(", ")
            ));
        }
    }
    if a.columns.is_none() {
        r.note("`--columns all` for every column, `catalog show PART` for one part");
    }
    r.metadata.insert("rows".into(), json!(entries.len()));
    Ok(r)
}

fn show(cat: &Catalog, e: &Entry, verb: &str) -> Result<Report, CliError> {
    let part = e.part()?;
    let c = e.record.category;
    let mut r = Report::new(
        format!("{verb}{} {}", c.name(), e.record.part()),
        ["field", "value", "unit", "datasheet_units"]
            .map(String::from)
            .to_vec(),
    );
    let mut empty = Vec::new();
    for (f, v) in c.fields().iter().zip(&e.record.values) {
        if f.name == "source" || f.name == "notes" {
            continue;
        }
        if v.is_null() {
            empty.push(f.column);
            continue;
        }
        let (unit, datasheet) = match (f.ty, v) {
            (FieldType::Real(q), Value::Real(x)) => (
                q.si().symbol.to_string(),
                q.datasheet(*x)
                    .map(|u| format!("{} {}", display_value(u.from_si(*x)), u.symbol))
                    .unwrap_or_default(),
            ),
            _ => (String::new(), String::new()),
        };
        r.push(vec![
            f.column.into(),
            cell(v),
            unit.into(),
            if datasheet.is_empty() {
                Cell::Empty
            } else {
                Cell::Text(datasheet)
            },
        ]);
    }
    r.note(format!(
        "origin: {} (added {}{})",
        e.origin.as_str(),
        e.added_at,
        e.edited_at
            .as_ref()
            .map(|t| format!(", edited {t}"))
            .unwrap_or_default()
    ));
    if let Some(s) = e.record.text("source") {
        r.note(format!("source: {s}"));
    }
    if let Some(n) = e.record.text("notes").filter(|n| !n.is_empty()) {
        r.note(format!("notes: {n}"));
    }
    if !empty.is_empty() {
        r.note(format!("not given (NULL): {}", empty.join(", ")));
    }
    let checks = part.checks();
    let ok: Vec<&str> = checks
        .iter()
        .filter(|c| c.available())
        .map(|c| c.check)
        .collect();
    if !ok.is_empty() {
        r.note(format!("checks possible: {}", ok.join(", ")));
    }
    for ch in checks.iter().filter(|c| !c.available()) {
        r.note(format!(
            "check {} ({}) needs: {}",
            ch.check,
            ch.doc,
            ch.missing
                .iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    // Other editions of the same maker's part number.
    if let Some(pn) = e.record.text("part_number") {
        let f = Filter::parse(&format!("part_number = {}", quote(pn)))?;
        let others: Vec<String> = cat
            .entries(&Query::of(Selection::category(c)).filtered(f))?
            .into_iter()
            .map(|o| o.record.part().to_string())
            .filter(|k| k != e.record.part())
            .collect();
        if !others.is_empty() {
            r.note(format!(
                "other rows with part number {pn}: {}",
                others.join(", ")
            ));
        }
    }
    r.metadata.insert("part".into(), json!(e.record.part()));
    r.metadata.insert("category".into(), json!(c.name()));
    r.metadata.insert("origin".into(), json!(e.origin.as_str()));
    r.metadata.insert(
        "source".into(),
        json!(e.record.text("source").unwrap_or_default()),
    );
    r.metadata.insert(
        "notes".into(),
        json!(e.record.text("notes").unwrap_or_default()),
    );
    r.metadata.insert(
        "checks".into(),
        json!(checks
            .iter()
            .map(|c| json!({
                "check": c.check,
                "doc": c.doc,
                "available": c.available(),
                "missing": c.missing.iter().map(|m| m.to_string()).collect::<Vec<_>>(),
            }))
            .collect::<Vec<_>>()),
    );
    Ok(r)
}

/// A filter literal for arbitrary text.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "''"))
}

fn add(cat: &mut Catalog, a: &AddArgs) -> Result<Report, CliError> {
    let set = pairs(&a.set, "--set")?;
    let part = exoforge_study::catalog::NewPart::read(a.kind.as_deref(), a.from.as_deref(), set)?
        .add_to(cat)?;
    show(cat, &cat.get(part.key())?, "Added ")
}

fn import(cat: &mut Catalog, a: &ImportArgs) -> Result<Report, CliError> {
    let selection = a.kind.as_deref().map(Selection::parse).transpose()?;
    let opts = ImportOptions {
        selection,
        delimiter: exoforge_study::catalog::delimiter(&a.delimiter)?,
        decimal_comma: a.decimal_comma,
        defaults: pairs(&a.defaults, "--default")?,
        replace: a.replace,
    };
    let t0 = Instant::now();
    let s = cat.import_csv_file(&a.file, &opts)?;
    let elapsed = t0.elapsed();
    let mut r = Report::new(
        format!("Imported {} rows from {}", s.rows, a.file.display()),
        ["category", "rows"].map(String::from).to_vec(),
    );
    for (c, n) in &s.by_category {
        r.push(vec![c.name().into(), (*n).into()]);
    }
    if let Some(l) = s.layout {
        r.note(format!(
            "recognised layout: {l} (headers mapped to catalog columns)"
        ));
    }
    if s.replaced > 0 {
        r.note(format!(
            "replaced {} existing parts (--replace)",
            s.replaced
        ));
    }
    if s.blank_rows > 0 {
        r.note(format!("skipped {} empty rows", s.blank_rows));
    }
    r.note(format!(
        "imported in {:.3} s (one transaction)",
        elapsed.as_secs_f64()
    ));
    r.metadata.insert("rows".into(), json!(s.rows));
    r.metadata.insert("replaced".into(), json!(s.replaced));
    r.metadata
        .insert("seconds".into(), json!(elapsed.as_secs_f64()));
    Ok(r)
}

fn export(cat: &Catalog, a: &ExportArgs) -> Result<Report, CliError> {
    let q = query(a.kind.as_deref(), a.filter.as_deref())?;
    let n = cat.export_csv_file(&q, &a.file)?;
    let mut r = Report::new(
        format!(
            "Exported {n} row{} to {}",
            if n == 1 { "" } else { "s" },
            a.file.display()
        ),
        ["category", "rows"].map(String::from).to_vec(),
    );
    let entries = cat.entries(&q)?;
    for c in q.categories() {
        let k = entries.iter().filter(|e| e.record.category == c).count();
        r.push(vec![c.name().into(), k.into()]);
    }
    r.note("SI units; `exoforge catalog import FILE` reads it back to the same rows");
    r.metadata.insert("rows".into(), json!(n));
    Ok(r)
}

fn reset(cat: &mut Catalog, a: &ResetArgs) -> Result<Report, CliError> {
    let mode = if a.empty {
        ResetMode::Empty
    } else if a.keep_user {
        ResetMode::KeepUser
    } else {
        ResetMode::Bundled
    };
    let s = cat.stats()?;
    let mut loss = Vec::new();
    if mode != ResetMode::KeepUser && s.user() > 0 {
        loss.push(format!("delete the {} parts you added", s.user()));
    }
    if s.edited() > 0 && mode != ResetMode::Empty {
        loss.push(format!("undo {} edits of bundled parts", s.edited()));
    }
    if mode == ResetMode::Empty {
        loss.push(format!("delete all {} parts", s.total()));
    }
    if s.bundled_removed > 0 && mode != ResetMode::Empty {
        loss.push(format!(
            "restore {} removed bundled parts",
            s.bundled_removed
        ));
    }
    let what = if loss.is_empty() {
        "rewrite the bundled rows (no changes of yours are in the catalog)".to_string()
    } else {
        loss.join(", ")
    };
    if !a.yes {
        if !std::io::stdin().is_terminal() {
            return Err(CliError::input(format!(
                "reset would {what} in {}; stdin is not a terminal, so confirm with --yes",
                cat.path().display()
            )));
        }
        eprint!(
            "Reset {}: this will {what}. Continue? [y/N] ",
            cat.path().display()
        );
        let mut answer = String::new();
        std::io::stdin()
            .read_line(&mut answer)
            .map_err(|e| CliError::input(format!("reading the answer: {e}")))?;
        if !matches!(answer.trim().to_lowercase().as_str(), "y" | "yes") {
            let mut r = Report::new("Reset cancelled: nothing changed", vec![]);
            r.note("answer y to reset");
            return Ok(r);
        }
    }
    let before = cat.reset(mode)?;
    let after = cat.stats()?;
    let mut r = Report::new(
        match mode {
            ResetMode::Empty => "Reset: the catalog is empty".to_string(),
            ResetMode::KeepUser => "Reset: bundled data restored, your parts kept".to_string(),
            ResetMode::Bundled => "Reset: bundled data restored".to_string(),
        },
        ["category", "rows_before", "rows_after"]
            .map(String::from)
            .to_vec(),
    );
    for c in Category::ALL {
        let b = before.tables[&c];
        let a = after.tables[&c];
        r.push(vec![
            c.name().into(),
            (b.bundled + b.user).into(),
            (a.bundled + a.user).into(),
        ]);
    }
    r.note(format!("did: {what}"));
    Ok(r)
}

fn info(cat: &Catalog) -> Result<Report, CliError> {
    let s = cat.stats()?;
    let mut r = Report::new(
        "Catalog",
        ["category", "bundled", "user", "edited"]
            .map(String::from)
            .to_vec(),
    );
    for (c, t) in &s.tables {
        r.push(vec![
            c.name().into(),
            t.bundled.into(),
            t.user.into(),
            t.edited.into(),
        ]);
    }
    let version = cat.schema_version()?;
    r.note(format!(
        "schema version {version}; contents: {}; {} saved design runs",
        cat.contents()?,
        s.design_runs
    ));
    if s.bundled_removed > 0 {
        r.note(format!(
            "{} bundled parts were removed (`reset --keep-user` restores them)",
            s.bundled_removed
        ));
    }
    r.metadata.insert("schema_version".into(), json!(version));
    r.metadata
        .insert("stats".into(), serde_json::to_value(&s).unwrap_or_default());
    Ok(r)
}

fn runs(cat: &Catalog, a: &RunsArgs) -> Result<Report, CliError> {
    match a.id {
        None => {
            let mut r = Report::new(
                "Saved design runs",
                ["id", "name", "created_at", "exoforge_version", "notes"]
                    .map(String::from)
                    .to_vec(),
            );
            for run in cat.design_runs()? {
                r.push(vec![
                    Cell::Integer(run.id),
                    run.name.into(),
                    run.created_at.into(),
                    run.exoforge_version.into(),
                    run.notes.into(),
                ]);
            }
            Ok(r)
        }
        Some(id) => {
            let run = cat.design_run(id)?.ok_or_else(|| {
                CliError::input(format!("no design run {id} (see `catalog runs`)"))
            })?;
            let mut r = Report::new(
                format!("Design run {id}: {}", run.name),
                ["section", "json"].map(String::from).to_vec(),
            );
            r.push(vec!["inputs".into(), run.inputs.to_string().into()]);
            r.push(vec!["results".into(), run.results.to_string().into()]);
            r.note(format!(
                "saved {} by exoforge {}",
                run.created_at, run.exoforge_version
            ));
            r.metadata.insert("inputs".into(), run.inputs);
            r.metadata.insert("results".into(), run.results);
            Ok(r)
        }
    }
}
