//! `exoforge.Catalog(path)`: list, add, import, export — the `exoforge-catalog` calls of
//! `exoforge catalog …`, on the same file (`path`, else `$EXOFORGE_CATALOG`, else the user's
//! catalog).

use crate::{detached, py_err, to_json};
use exoforge_study::catalog::{self, CatalogChoice};
use exoforge_study::catalog_db::{Catalog, Entry, ImportOptions, Selection, Value};
use exoforge_study::StudyError;
use pyo3::prelude::*;
use serde_json::{json, Map};
use std::path::PathBuf;

fn open(path: Option<PathBuf>, write: bool) -> Result<Catalog, StudyError> {
    let choice = CatalogChoice::from_args(path, false)?;
    if write {
        choice.open_for_writing()
    } else {
        choice.open()
    }
}

fn value(v: &Value) -> serde_json::Value {
    match v {
        Value::Null => serde_json::Value::Null,
        Value::Real(x) => json!(x),
        Value::Integer(i) => json!(i),
        Value::Text(s) if s.is_empty() => serde_json::Value::Null,
        Value::Text(s) => json!(s),
    }
}

/// One part: its category, every column of its table (SI units in the names), its origin.
fn row(e: &Entry) -> serde_json::Value {
    let c = e.record.category;
    let mut m = Map::new();
    m.insert("category".into(), json!(c.name()));
    for col in Catalog::export_columns(&[c]) {
        if col != "category" {
            m.insert(
                col.into(),
                e.record.get(col).map_or(serde_json::Value::Null, value),
            );
        }
    }
    m.insert("origin".into(), json!(e.origin.as_str()));
    serde_json::Value::Object(m)
}

/// The parts of `kind` (tables or kinds, comma-separated) matching `where`: `columns` (every
/// column of the tables searched) and `rows` (each part with its own table's columns).
#[pyfunction]
#[pyo3(signature = (path=None, *, kind=None, r#where=None))]
pub fn catalog_list(
    py: Python<'_>,
    path: Option<PathBuf>,
    kind: Option<String>,
    r#where: Option<String>,
) -> PyResult<String> {
    let (columns, rows) = detached(py, || {
        let cat = open(path, false)?;
        let q = catalog::query(kind.as_deref(), r#where.as_deref())?;
        let mut columns = vec!["category"];
        columns.extend(
            Catalog::export_columns(&q.categories())
                .into_iter()
                .filter(|c| *c != "category"),
        );
        columns.push("origin");
        let rows = cat.entries(&q)?.iter().map(row).collect::<Vec<_>>();
        Ok((columns, rows))
    })?;
    to_json(&json!({"columns": columns, "rows": rows}))
}

/// Adds a part from `fields` (FIELD, VALUE pairs; datasheet units allowed) and/or a TOML
/// file; returns the part as stored.
#[pyfunction]
#[pyo3(signature = (path=None, *, kind=None, fields=Vec::new(), from_file=None))]
pub fn catalog_add(
    py: Python<'_>,
    path: Option<PathBuf>,
    kind: Option<String>,
    fields: Vec<(String, String)>,
    from_file: Option<PathBuf>,
) -> PyResult<String> {
    let stored = detached(py, || {
        let new_part = catalog::NewPart::read(kind.as_deref(), from_file.as_deref(), fields)?;
        let mut cat = open(path, true)?;
        let part = new_part.add_to(&mut cat)?;
        Ok(row(&cat.get(part.key())?))
    })?;
    to_json(&stored)
}

/// Imports a CSV file (every row or none): rows, by category, replaced, layout, blank rows.
#[pyfunction]
#[pyo3(signature = (file, path=None, *, kind=None, delimiter=",", decimal_comma=false,
    defaults=Vec::new(), replace=false))]
#[allow(clippy::too_many_arguments)]
pub fn catalog_import(
    py: Python<'_>,
    file: PathBuf,
    path: Option<PathBuf>,
    kind: Option<String>,
    delimiter: &str,
    decimal_comma: bool,
    defaults: Vec<(String, String)>,
    replace: bool,
) -> PyResult<String> {
    let delimiter = catalog::delimiter(delimiter).map_err(py_err)?;
    let s = detached(py, || {
        let selection = kind.as_deref().map(Selection::parse).transpose()?;
        let opts = ImportOptions {
            selection,
            delimiter,
            decimal_comma,
            defaults,
            replace,
        };
        Ok(open(path, true)?.import_csv_file(&file, &opts)?)
    })?;
    to_json(&json!({
        "rows": s.rows,
        "by_category": s.by_category.iter().map(|(c, n)| (c.name().to_string(), json!(n))).collect::<Map<_, _>>(),
        "replaced": s.replaced,
        "layout": s.layout,
        "blank_rows": s.blank_rows,
    }))
}

/// Exports the parts of `kind` matching `where` to a CSV file in SI units (it imports back to
/// the same rows); returns the number of rows.
#[pyfunction]
#[pyo3(signature = (file, path=None, *, kind=None, r#where=None))]
pub fn catalog_export(
    py: Python<'_>,
    file: PathBuf,
    path: Option<PathBuf>,
    kind: Option<String>,
    r#where: Option<String>,
) -> PyResult<usize> {
    detached(py, || {
        let q = catalog::query(kind.as_deref(), r#where.as_deref())?;
        Ok(open(path, false)?.export_csv_file(&q, &file)?)
    })
}
