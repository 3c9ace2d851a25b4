//! CSV import: all or nothing. The file is read in one transaction; every row is validated and
//! every bad row is listed (file, line, row, part, column, value, rule). If any row is bad the
//! transaction is rolled back and nothing is written. The CSV rules are Exoforge's one table
//! discipline (`exoforge_io::csv_table`): unknown or duplicate columns, rows with more or fewer
//! cells than the header and a quoted field left open at the end of the file are errors naming
//! the file, line and column.
//!
//! Columns are the catalog's column names, in SI or with a datasheet unit
//! (`nominal_torque_mNm`, `no_load_speed_rpm`, `mass_g`, `rotor_inertia_gcm2`, …, converted to SI
//! here), plus an optional `category` column (for files mixing tables, as `export` writes
//! them). One known foreign layout is recognised by its header: the maxon web table saved by
//! the FesRobex project (`Power [W];Part Number;Type;…`).

use crate::db::{insert_record, Origin, Selection, SqlCtx};
use crate::error::{CatalogError, CellProblem, ImportError, Result, RowError};
use crate::fields::{parse_cell, validate, Category, FieldSpec, Record, UnitDef, Value};
use rusqlite::{OptionalExtension, Transaction};
use std::collections::{BTreeMap, HashMap};

/// How to read a CSV file.
#[derive(Clone, Debug)]
pub struct ImportOptions {
    /// The table (and optionally the kind) of every row; `None`: from a `category` column.
    pub selection: Option<Selection>,
    /// Field delimiter (`,` or `;`, `\t`, …).
    pub delimiter: u8,
    /// Numbers are written with a decimal comma (`2,14`).
    pub decimal_comma: bool,
    /// Values for columns the file lacks or leaves empty (`manufacturer=maxon`).
    pub defaults: Vec<(String, String)>,
    /// Replace parts that already exist (same key, same table) instead of rejecting the row.
    pub replace: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            selection: None,
            delimiter: b',',
            decimal_comma: false,
            defaults: Vec::new(),
            replace: false,
        }
    }
}

/// What an import did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImportSummary {
    /// Rows written.
    pub rows: usize,
    /// Rows written per table.
    pub by_category: BTreeMap<Category, usize>,
    /// Existing parts replaced (`replace`).
    pub replaced: usize,
    /// A recognised foreign layout.
    pub layout: Option<&'static str>,
    /// Rows that were entirely empty and skipped.
    pub blank_rows: usize,
}

/// The maxon web table as saved by FesRobex (`maxon_ec_flat_as_found.csv`).
const FESROBEX_LAYOUT: &str = "maxon web table as saved by FesRobex";
const FESROBEX: &[(&str, &str)] = &[
    ("Power [W]", "assigned_power_W"),
    ("Part Number", "part_number"),
    ("Type", "variant"),
    ("Nom. V [V]", "nominal_voltage_V"),
    ("No-load rpm", "no_load_speed_rpm"),
    ("No-load mA", "no_load_current_mA"),
    ("Nom. rpm", "nominal_speed_rpm"),
    ("Nom. Torque [mNm]", "nominal_torque_mNm"),
    ("Nom. I [A]", "nominal_current_A"),
    ("Stall T [mNm]", "stall_torque_mNm"),
    ("Stall I [A]", "stall_current_A"),
    ("Eff. [%]", "max_efficiency_pct"),
    ("Kt [mNm/A]", "torque_constant_mNm_per_A"),
    ("Kn [rpm/V]", "speed_constant_rpm_per_V"),
    ("R ph-ph [Ω]", "terminal_resistance_ohm"),
    ("Weight [g]", "mass_g"),
    ("Family", "family"),
];

/// The header aliases of a recognised layout, and a per-column fix of the values.
fn layout_of(header: &[String]) -> Option<(&'static str, Vec<String>)> {
    if header.len() != FESROBEX.len() {
        return None;
    }
    let mapped: Option<Vec<String>> = header
        .iter()
        .map(|h| {
            FESROBEX
                .iter()
                .find(|(a, _)| a == h)
                .map(|(_, c)| c.to_string())
        })
        .collect();
    mapped.map(|m| (FESROBEX_LAYOUT, m))
}

/// Per table: the field (index) and unit a column maps to.
type ColumnMap = BTreeMap<Category, (usize, &'static UnitDef)>;

/// One column of the file.
#[derive(Clone)]
struct Column {
    /// As written.
    name: String,
    map: ColumnMap,
    is_category: bool,
    /// Remove this suffix from values (FesRobex's "Details" link text in Family).
    strip_suffix: Option<&'static str>,
}

fn resolve_column(cat: Category, name: &str) -> Option<(usize, &'static UnitDef)> {
    cat.fields()
        .iter()
        .enumerate()
        .find_map(|(i, f)| f.unit_of_column(name).map(|u| (i, u)))
}

fn suggest(cats: &[Category], name: &str) -> String {
    let lower = name.to_lowercase();
    for &c in cats {
        for f in c.fields() {
            for (col, _) in f.accepted_columns() {
                if col.to_lowercase() == lower {
                    return format!(" (did you mean {col}? units are case-sensitive)");
                }
            }
        }
    }
    let near = crate::filter::similar_columns(cats, name);
    if !near.is_empty() {
        return format!(" (did you mean {}?)", near.join(" or "));
    }
    let base: Vec<&str> = cats
        .iter()
        .flat_map(|c| c.fields().iter().map(|f| f.column))
        .collect();
    let mut uniq: Vec<&str> = Vec::new();
    for b in base {
        if !uniq.contains(&b) {
            uniq.push(b);
        }
    }
    format!(
        "; allowed: category, {} (or the same with a datasheet unit, e.g. _mNm, _rpm, _g, _gcm2, _pct; see docs/catalog.md)",
        uniq.join(", ")
    )
}

/// Reads `bytes` (a CSV file called `name`) into the catalog inside `tx`. On error nothing is
/// written by this call (the caller drops the transaction).
pub(crate) fn import_csv(
    tx: &Transaction<'_>,
    ctx: &SqlCtx,
    name: &str,
    bytes: &[u8],
    opts: &ImportOptions,
    origin: Origin,
) -> Result<ImportSummary> {
    let file_error = |problems: Vec<String>| {
        CatalogError::Import(Box::new(ImportError {
            file: name.to_string(),
            file_problems: problems,
            rows: Vec::new(),
            bad_rows: 0,
            rows_read: 0,
        }))
    };
    if opts.decimal_comma && opts.delimiter == b',' {
        return Err(file_error(vec![
            "--decimal-comma needs another delimiter than ',' (e.g. --delimiter ';')".into(),
        ]));
    }
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if let Err(e) = std::str::from_utf8(bytes) {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        return Err(file_error(vec![format!(
            "line {line}: not UTF-8 text (save the file as UTF-8)"
        )]));
    }
    // The csv crate ends a quoted field silently at the end of the file: a file cut inside
    // one would store the truncated text.
    if let Err(exoforge_io::csv_table::TableError::UnterminatedQuote { line, column, .. }) =
        exoforge_io::csv_table::check_quotes(name, bytes, opts.delimiter, None)
    {
        return Err(file_error(vec![format!(
            "line {line}, column {column}: the quoted field opened here is not closed before the end of the file (a cut or truncated file?)"
        )]));
    }
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(opts.delimiter)
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    let lines = exoforge_io::csv_table::LineIndex::new(bytes, None);
    let mut records = reader.records();
    let header: Vec<String> = match records.next() {
        None => {
            return Err(file_error(
                vec!["the file is empty (no header line)".into()],
            ))
        }
        Some(Err(e)) => return Err(file_error(vec![format!("cannot read the header: {e}")])),
        Some(Ok(r)) => r.iter().map(|h| h.trim().to_string()).collect(),
    };

    // Which tables the rows may go to.
    let has_category_column = header.iter().any(|h| h == "category");
    let cats: Vec<Category> = match (&opts.selection, has_category_column) {
        (Some(s), _) => vec![s.category],
        (None, true) => Category::ALL.to_vec(),
        (None, false) => {
            return Err(file_error(vec![format!(
                "which table? pass --kind ({}) or add a category column",
                Category::ALL.map(|c| c.name()).join(", ")
            )]))
        }
    };

    let layout = layout_of(&header);
    let names: Vec<String> = match &layout {
        Some((_, mapped)) => mapped.clone(),
        None => header.clone(),
    };
    let mut problems = Vec::new();
    if header.len() == 1 && opts.delimiter != b';' && header[0].contains(';') {
        problems.push(format!(
            "the header is one column containing ';': pass --delimiter ';' (header: {:?})",
            header[0]
        ));
        return Err(file_error(problems));
    }
    let mut columns = Vec::with_capacity(names.len());
    for (i, n) in names.iter().enumerate() {
        let mut col = Column {
            name: header[i].clone(),
            map: BTreeMap::new(),
            is_category: n == "category",
            strip_suffix: None,
        };
        if n.is_empty() {
            problems.push(format!("column {}: the header has no name", i + 1));
        } else if !col.is_category {
            for &c in &cats {
                if let Some(m) = resolve_column(c, n) {
                    col.map.insert(c, m);
                }
            }
            if col.map.is_empty() {
                let known_elsewhere = Category::ALL
                    .iter()
                    .find(|&&c| resolve_column(c, n).is_some());
                let hint = match known_elsewhere {
                    Some(c) if cats.len() == 1 => {
                        format!(" (it is a {c} column, not a {} one)", cats[0])
                    }
                    // Suggestions for the first few unknown columns; the rest are listed.
                    _ if problems.len() < 10 => suggest(&cats, n),
                    _ => String::new(),
                };
                problems.push(format!("column {} {n:?}: unknown column{hint}", i + 1));
            }
        }
        if layout.is_some() && n == "family" {
            col.strip_suffix = Some(" Details");
        }
        columns.push(col);
    }
    // The same field and unit twice is ambiguous. Only known columns can clash (at most the
    // catalog's fields, each column compared until its first clash), so a wide header of
    // unknown columns costs nothing here.
    let known: Vec<&Column> = columns
        .iter()
        .filter(|c| c.is_category || !c.map.is_empty())
        .collect();
    for (i, a) in known.iter().enumerate() {
        if let Some(b) = known[..i].iter().find(|b| {
            (a.is_category && b.is_category) || a.map.iter().any(|(c, m)| b.map.get(c) == Some(m))
        }) {
            problems.push(if a.is_category && b.is_category {
                "the category column appears twice".into()
            } else {
                format!("column {:?} appears twice", a.name)
            });
        }
    }
    // Defaults.
    let mut defaults: Vec<(String, ColumnMap, String)> = Vec::new();
    for (k, v) in &opts.defaults {
        let map: ColumnMap = cats
            .iter()
            .filter_map(|&c| resolve_column(c, k).map(|m| (c, m)))
            .collect();
        if map.is_empty() {
            problems.push(format!(
                "--default {k}={v}: unknown column{}",
                suggest(&cats, k)
            ));
        }
        defaults.push((format!("--default {k}"), map, v.clone()));
    }
    if !problems.is_empty() {
        return Err(file_error(problems));
    }

    let mut summary = ImportSummary {
        layout: layout.as_ref().map(|l| l.0),
        ..Default::default()
    };
    let mut seen: HashMap<String, u64> = HashMap::new();
    let mut bad: Vec<RowError> = Vec::new();
    let mut bad_rows = 0usize;
    let mut rows_read = 0usize;
    let source_default = format!("imported from {name}");

    for (row_index, rec) in records.enumerate() {
        let row = row_index + 1;
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                let line = lines.line(e.position());
                bad_rows += 1;
                rows_read += 1;
                if bad.len() < ImportError::MAX_LISTED {
                    bad.push(RowError {
                        line,
                        row,
                        part: None,
                        problems: vec![CellProblem {
                            column: "(row)".into(),
                            value: String::new(),
                            message: format!("unreadable CSV: {e}"),
                        }],
                    });
                }
                continue;
            }
        };
        let line = lines.line(rec.position());
        if rec.iter().all(|c| c.trim().is_empty()) {
            summary.blank_rows += 1;
            continue;
        }
        rows_read += 1;
        let mut cell_problems: Vec<CellProblem> = Vec::new();
        if rec.len() != columns.len() {
            cell_problems.push(CellProblem {
                column: "(row)".into(),
                value: String::new(),
                message: format!(
                    "has {} cells, the header has {} (delimiter {:?})",
                    rec.len(),
                    columns.len(),
                    opts.delimiter as char
                ),
            });
        }
        // The row's table.
        let category = match &opts.selection {
            Some(s) => {
                let cell = columns
                    .iter()
                    .position(|c| c.is_category)
                    .and_then(|i| rec.get(i))
                    .map(str::trim)
                    .unwrap_or("");
                if !cell.is_empty() && Category::parse(cell) != Some(s.category) {
                    cell_problems.push(CellProblem {
                        column: "category".into(),
                        value: cell.into(),
                        message: format!("contradicts --kind {}", s.name()),
                    });
                }
                Some(s.category)
            }
            None => {
                let cell = columns
                    .iter()
                    .position(|c| c.is_category)
                    .and_then(|i| rec.get(i))
                    .map(str::trim)
                    .unwrap_or("");
                match Category::parse(cell) {
                    Some(c) => Some(c),
                    None => {
                        cell_problems.push(CellProblem {
                            column: "category".into(),
                            value: cell.into(),
                            message: format!(
                                "{}: allowed {}",
                                if cell.is_empty() {
                                    "is required"
                                } else {
                                    "is not known"
                                },
                                Category::ALL.map(|c| c.name()).join(", ")
                            ),
                        });
                        None
                    }
                }
            }
        };
        let Some(category) = category else {
            bad_rows += 1;
            if bad.len() < ImportError::MAX_LISTED {
                bad.push(RowError {
                    line,
                    row,
                    part: None,
                    problems: cell_problems,
                });
            }
            continue;
        };
        let fields = category.fields();
        let mut record = Record::empty(category);
        // Which column gave each field (for messages).
        let mut given: Vec<Option<(&str, &str)>> = vec![None; fields.len()];
        for (i, col) in columns.iter().enumerate() {
            if col.is_category {
                continue;
            }
            let raw = rec.get(i).unwrap_or("").trim();
            let raw = match col.strip_suffix {
                Some(s) => raw.strip_suffix(s).unwrap_or(raw),
                None => raw,
            };
            let Some(&(fi, unit)) = col.map.get(&category) else {
                if !raw.is_empty() {
                    cell_problems.push(CellProblem {
                        column: col.name.clone(),
                        value: raw.into(),
                        message: format!("does not apply to a {category}"),
                    });
                }
                continue;
            };
            if raw.is_empty() {
                continue;
            }
            set_cell(
                &mut record,
                &mut given,
                &mut cell_problems,
                &fields[fi],
                fi,
                unit,
                col.name.as_str(),
                raw,
                opts.decimal_comma,
            );
        }
        for (label, map, v) in &defaults {
            if let Some(&(fi, unit)) = map.get(&category) {
                if record.values[fi].is_null() && given[fi].is_none() && !v.trim().is_empty() {
                    set_cell(
                        &mut record,
                        &mut given,
                        &mut cell_problems,
                        &fields[fi],
                        fi,
                        unit,
                        label.as_str(),
                        v.as_str(),
                        false,
                    );
                }
            }
        }
        // --kind brushless fills (and checks) the kind.
        if let Some(kind) = opts.selection.as_ref().and_then(|s| s.kind) {
            let ki = category
                .field_index("kind")
                .expect("a table with kinds has a kind column");
            match &record.values[ki] {
                Value::Null if given[ki].is_none() => {
                    record.values[ki] = Value::Text(kind.to_string());
                }
                Value::Text(k) if k != kind => cell_problems.push(CellProblem {
                    column: given[ki].map_or("kind".into(), |g| g.0.to_string()),
                    value: k.clone(),
                    message: format!("contradicts --kind {kind}"),
                }),
                _ => {}
            }
        }
        let pi = 0; // `part` is the first field of every table.
        debug_assert_eq!(fields[pi].name, "part");
        if record.values[pi].is_null() && given[pi].is_none() {
            if let Some(pn) = record.text("part_number").map(str::to_string) {
                record.values[pi] = Value::Text(pn);
            }
        }
        if let Some(si) = category.field_index("source") {
            if record.values[si].is_null() && given[si].is_none() {
                record.values[si] = Value::Text(source_default.clone());
            }
        }
        for p in validate(&record) {
            // A field that failed to parse already has its problem.
            if given[p.field].is_some() && record.values[p.field].is_null() {
                continue;
            }
            let (column, value) = match given[p.field] {
                Some((c, v)) => (c.to_string(), v.to_string()),
                None => (
                    fields[p.field].column.to_string(),
                    record.values[p.field].to_csv(),
                ),
            };
            let column = if p.field == pi && given[pi].is_none() {
                "part (or part_number)".to_string()
            } else {
                column
            };
            cell_problems.push(CellProblem {
                column,
                value,
                message: p.message,
            });
        }
        let key = record.part().to_string();
        let mut replace_existing = false;
        if !key.is_empty() {
            if let Some(&first) = seen.get(&key) {
                cell_problems.push(CellProblem {
                    column: "part".into(),
                    value: key.clone(),
                    message: format!("duplicate part: also on line {first} of this file"),
                });
            } else {
                seen.insert(key.clone(), line);
                let existing: Option<(String, String)> = tx
                    .prepare_cached("SELECT category, origin FROM parts WHERE part = ?1")
                    .and_then(|mut s| {
                        s.query_row([&key], |r| Ok((r.get(0)?, r.get(1)?)))
                            .optional()
                    })
                    .map_err(|e| ctx.err(e))?;
                if let Some((cat, org)) = existing {
                    if !opts.replace {
                        cell_problems.push(CellProblem {
                            column: "part".into(),
                            value: key.clone(),
                            message: format!(
                                "duplicate part: already in the catalog ({cat}, {org}); choose \
                                 another part key (e.g. {key}@source) or import with --replace"
                            ),
                        });
                    } else if cat != category.name() {
                        cell_problems.push(CellProblem {
                            column: "part".into(),
                            value: key.clone(),
                            message: format!(
                                "is a {cat} in the catalog; --replace cannot turn it into a {category}"
                            ),
                        });
                    } else {
                        replace_existing = true;
                    }
                }
            }
        }
        if !cell_problems.is_empty() {
            bad_rows += 1;
            if bad.len() < ImportError::MAX_LISTED {
                bad.push(RowError {
                    line,
                    row,
                    part: (!key.is_empty()).then_some(key),
                    problems: cell_problems,
                });
            }
            continue;
        }
        if bad_rows > 0 {
            // Nothing will be written: keep validating only.
            continue;
        }
        if replace_existing {
            tx.prepare_cached("DELETE FROM parts WHERE part = ?1")
                .and_then(|mut s| s.execute([&key]))
                .map_err(|e| ctx.err(e))?;
            summary.replaced += 1;
        }
        insert_record(tx, ctx, &record, origin)?;
        summary.rows += 1;
        *summary.by_category.entry(category).or_default() += 1;
    }

    if bad_rows > 0 {
        return Err(CatalogError::Import(Box::new(ImportError {
            file: name.to_string(),
            file_problems: Vec::new(),
            rows: bad,
            bad_rows,
            rows_read,
        })));
    }
    Ok(summary)
}

#[allow(clippy::too_many_arguments)]
fn set_cell<'a>(
    record: &mut Record,
    given: &mut [Option<(&'a str, &'a str)>],
    problems: &mut Vec<CellProblem>,
    field: &FieldSpec,
    fi: usize,
    unit: &UnitDef,
    column: &'a str,
    raw: &'a str,
    decimal_comma: bool,
) {
    if let Some((other, _)) = given[fi] {
        problems.push(CellProblem {
            column: column.to_string(),
            value: raw.to_string(),
            message: format!("{} is also given in {other}: give one of them", field.name),
        });
        return;
    }
    given[fi] = Some((column, raw));
    match parse_cell(field, unit, raw, decimal_comma) {
        Ok(v) => record.values[fi] = v,
        Err(message) => problems.push(CellProblem {
            column: column.to_string(),
            value: raw.to_string(),
            message,
        }),
    }
}

/// The fields of one part from a TOML file (`key = value` at the top level; keys are catalog
/// columns, with datasheet units allowed: `nominal_torque_mNm = 444`). `file` names the file in
/// messages.
pub fn fields_from_toml(text: &str, file: &str) -> Result<Vec<(String, String)>> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        CatalogError::usage(format!("{file}: not valid TOML: {}", e.message()))
    })?;
    let mut out = Vec::new();
    for (k, v) in table {
        let s = match v {
            toml::Value::String(s) => s,
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Float(f) if f.is_finite() => format!("{f}"),
            toml::Value::Float(f) => {
                return Err(CatalogError::usage(format!(
                    "{file}: {k} = {f}: must be a finite number"
                )))
            }
            other => {
                return Err(CatalogError::usage(format!(
                    "{file}: {k}: a {} is not a catalog value (use a number or a \"string\"; one part per file, keys at the top level)",
                    other.type_str()
                )))
            }
        };
        out.push((k, s));
    }
    Ok(out)
}
