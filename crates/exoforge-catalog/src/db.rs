//! [`Catalog`]: the SQLite database. Opening checks that the file is an Exoforge catalog (or
//! new/empty) before anything is written, migrates older schemas (after a backup copy), and
//! loads the bundled data into a new database. Every write is one `IMMEDIATE` transaction
//! with foreign keys on, in WAL mode with `synchronous = FULL` and a busy timeout: a killed
//! writer leaves the database as it was, and a second writer waits (then gets
//! [`CatalogError::Busy`]).

use crate::bundled;
use crate::error::{CatalogError, CellProblem, InvalidPart, Result, RowError};
use crate::fields::{canonical_choice, check_rule, parse_cell, validate, Category, Record, Value};
use crate::filter::Filter;
use crate::import::{import_csv, ImportOptions, ImportSummary};
use crate::parts::{Cylinder, Gearbox, Motor, Part, RotaryHydraulic, TorsionSpring};
use crate::schema;
use rusqlite::types::{ToSqlOutput, ValueRef};
use rusqlite::{Connection, ErrorCode, OpenFlags, OptionalExtension, ToSql, TransactionBehavior};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Environment variable naming the catalog file (overridden by `--catalog`).
pub const ENV_CATALOG: &str = "EXOFORGE_CATALOG";
/// How long a writer waits for another one.
pub const DEFAULT_BUSY_TIMEOUT: Duration = Duration::from_secs(5);

/// Where a row came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Origin {
    /// Shipped with Exoforge (`data/actuators/`), possibly edited since.
    Bundled,
    /// Added, imported or edited in by the user.
    User,
}

impl Origin {
    /// The stored text: `bundled` or `user`.
    pub fn as_str(self) -> &'static str {
        match self {
            Origin::Bundled => "bundled",
            Origin::User => "user",
        }
    }
    fn parse(s: &str) -> Option<Origin> {
        match s {
            "bundled" => Some(Origin::Bundled),
            "user" => Some(Origin::User),
            _ => None,
        }
    }
}

/// A table, optionally narrowed to one kind: what `--kind` names (`motor`, `brushless`,
/// `gearbox`, `strain-wave`, `spring`, …).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection {
    /// The table.
    pub category: Category,
    /// One `kind` within it (canonical spelling); `None`: the whole table.
    pub kind: Option<&'static str>,
}

impl Selection {
    /// A whole table.
    pub fn category(category: Category) -> Self {
        Self {
            category,
            kind: None,
        }
    }

    /// A table or a kind by name.
    pub fn parse(text: &str) -> Result<Selection> {
        if let Some(c) = Category::parse(text) {
            return Ok(Selection::category(c));
        }
        for c in Category::ALL {
            if let Some(k) = canonical_choice(c.kinds(), text) {
                return Ok(Selection {
                    category: c,
                    kind: Some(k),
                });
            }
        }
        let kinds: Vec<&str> = Category::ALL
            .iter()
            .flat_map(|c| c.kinds())
            .copied()
            .collect();
        Err(CatalogError::usage(format!(
            "--kind {text:?}: not known; allowed a table ({}) or a kind ({})",
            Category::ALL.map(|c| c.name()).join(", "),
            kinds.join(", ")
        )))
    }

    /// A comma-separated list (`brushless,frameless`).
    pub fn parse_list(text: &str) -> Result<Vec<Selection>> {
        text.split(',')
            .filter(|s| !s.trim().is_empty())
            .map(Selection::parse)
            .collect()
    }

    /// The kind's or the table's name.
    pub fn name(&self) -> &'static str {
        self.kind.unwrap_or(self.category.name())
    }
}

/// What to list or export: tables/kinds (empty: everything) and a filter.
#[derive(Clone, Debug, Default)]
pub struct Query {
    /// Tables or kinds to include; empty: every table.
    pub selections: Vec<Selection>,
    /// Rows must match it; `None`: every row.
    pub filter: Option<Filter>,
}

impl Query {
    /// Everything.
    pub fn all() -> Self {
        Self::default()
    }
    /// One table or kind.
    pub fn of(selection: Selection) -> Self {
        Self {
            selections: vec![selection],
            filter: None,
        }
    }
    /// With a filter.
    pub fn filtered(mut self, filter: Filter) -> Self {
        self.filter = Some(filter);
        self
    }
    /// The tables searched, in catalog order.
    pub fn categories(&self) -> Vec<Category> {
        if self.selections.is_empty() {
            return Category::ALL.to_vec();
        }
        Category::ALL
            .into_iter()
            .filter(|c| self.selections.iter().any(|s| s.category == *c))
            .collect()
    }
    /// The kinds asked for in a table (`None`: all kinds).
    fn kinds(&self, c: Category) -> Option<Vec<&'static str>> {
        let sel: Vec<&Selection> = self.selections.iter().filter(|s| s.category == c).collect();
        if sel.is_empty() || sel.iter().any(|s| s.kind.is_none()) {
            None
        } else {
            Some(sel.iter().filter_map(|s| s.kind).collect())
        }
    }
}

/// One stored row with its registry data.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The row's fields.
    pub record: Record,
    /// Bundled or the user's.
    pub origin: Origin,
    /// UTC, ISO 8601.
    pub added_at: String,
    /// UTC, ISO 8601; set by `edit`.
    pub edited_at: Option<String>,
}

impl Entry {
    /// The typed part.
    pub fn part(&self) -> Result<Part> {
        Part::from_record(&self.record)
    }
}

/// A saved design run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignRun {
    /// Row id in `design_runs`.
    pub id: i64,
    /// The name it was saved under (not empty).
    pub name: String,
    /// UTC, ISO 8601.
    pub created_at: String,
    /// Exoforge's version that saved it.
    pub exoforge_version: String,
    /// The run's inputs as JSON, as given by the caller.
    pub inputs: serde_json::Value,
    /// The run's results as JSON, as given by the caller.
    pub results: serde_json::Value,
    /// Free text.
    pub notes: String,
}

/// What a new database is filled with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NewCatalog {
    /// The bundled data (the default).
    Bundled,
    /// Nothing.
    Empty,
}

/// How to open a catalog.
#[derive(Clone, Debug)]
pub struct OpenOptions {
    /// How long to wait for another writer (default [`DEFAULT_BUSY_TIMEOUT`]).
    pub busy_timeout: Duration,
    /// What a newly created file is filled with (default the bundled data).
    pub new_catalog: NewCatalog,
    /// Open an existing catalog without writing (for commands that only read: list, show,
    /// export, info): works on a read-only file, folder or medium. Writes then fail with
    /// [`CatalogError::Unavailable`]. A missing catalog is still created (which needs a
    /// writable folder); one that needs a migration is refused (open it once for writing).
    pub read_only: bool,
}

impl Default for OpenOptions {
    fn default() -> Self {
        Self {
            busy_timeout: DEFAULT_BUSY_TIMEOUT,
            new_catalog: NewCatalog::Bundled,
            read_only: false,
        }
    }
}

/// `path` as an SQLite URI opened `immutable=1` (no locks, no `-shm` index): how SQLite reads
/// a WAL database in a folder the process cannot write. `None` if the path is not UTF-8.
fn immutable_uri(path: &Path) -> Option<String> {
    let absolute = std::path::absolute(path).ok()?;
    let text = absolute.to_str()?;
    let mut uri = String::from("file:");
    for c in text.chars() {
        match c {
            '%' => uri.push_str("%25"),
            '?' => uri.push_str("%3f"),
            '#' => uri.push_str("%23"),
            c => uri.push(c),
        }
    }
    uri.push_str("?immutable=1");
    Some(uri)
}

/// A migration done when opening.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Migrated {
    /// The file's schema version before.
    pub from: usize,
    /// The schema version after ([`crate::schema::LATEST_VERSION`]).
    pub to: usize,
    /// The copy of the database taken before migrating.
    pub backup: Option<PathBuf>,
}

/// `reset` modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ResetMode {
    /// Everything back to the bundled data: the user's parts and edits are deleted.
    Bundled,
    /// The bundled rows back as shipped; the user's own parts kept.
    KeepUser,
    /// No parts at all.
    Empty,
}

/// Row counts of a table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct TableStats {
    /// Bundled rows present (edited or not).
    pub bundled: usize,
    /// The user's rows.
    pub user: usize,
    /// Bundled rows edited since.
    pub edited: usize,
}

/// Row counts of the catalog.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Counts per table.
    pub tables: BTreeMap<Category, TableStats>,
    /// Saved design runs.
    pub design_runs: usize,
    /// Bundled rows that were removed.
    pub bundled_removed: usize,
}

impl Stats {
    /// Parts in every table, bundled and the user's.
    pub fn total(&self) -> usize {
        self.tables.values().map(|t| t.bundled + t.user).sum()
    }
    /// The user's parts in every table.
    pub fn user(&self) -> usize {
        self.tables.values().map(|t| t.user).sum()
    }
    /// Edited bundled parts in every table.
    pub fn edited(&self) -> usize {
        self.tables.values().map(|t| t.edited).sum()
    }
}

/// Maps SQLite errors to catalog errors with the path.
#[derive(Clone, Debug)]
pub(crate) struct SqlCtx {
    pub path: PathBuf,
    pub timeout_ms: u64,
}

impl SqlCtx {
    pub(crate) fn err(&self, e: rusqlite::Error) -> CatalogError {
        let path = self.path.clone();
        if let rusqlite::Error::SqliteFailure(f, msg) = &e {
            let detail = msg.clone().unwrap_or_else(|| f.to_string());
            return match f.code {
                ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked => CatalogError::Busy {
                    path,
                    timeout_ms: self.timeout_ms,
                },
                ErrorCode::NotADatabase | ErrorCode::DatabaseCorrupt => {
                    CatalogError::Corrupt { path, detail }
                }
                ErrorCode::ReadOnly => CatalogError::Unavailable {
                    path,
                    detail: format!(
                        "the catalog cannot be written (read-only file, directory or medium: {detail}); nothing was changed"
                    ),
                },
                ErrorCode::CannotOpen | ErrorCode::PermissionDenied => {
                    CatalogError::Unavailable {
                        path,
                        detail: format!("cannot open the catalog: {detail}"),
                    }
                }
                ErrorCode::DiskFull => CatalogError::Unavailable {
                    path,
                    detail: "the disk is full; nothing was changed".into(),
                },
                ErrorCode::SystemIoFailure => CatalogError::Unavailable {
                    path,
                    detail: format!("input/output error: {detail}; nothing was changed"),
                },
                _ => CatalogError::Sqlite { path, source: e },
            };
        }
        CatalogError::Sqlite { path, source: e }
    }
}

impl ToSql for Value {
    fn to_sql(&self) -> rusqlite::Result<ToSqlOutput<'_>> {
        Ok(match self {
            Value::Null => ToSqlOutput::Owned(rusqlite::types::Value::Null),
            Value::Real(v) => ToSqlOutput::Owned(rusqlite::types::Value::Real(*v)),
            Value::Integer(v) => ToSqlOutput::Owned(rusqlite::types::Value::Integer(*v)),
            Value::Text(s) => ToSqlOutput::Borrowed(ValueRef::Text(s.as_bytes())),
        })
    }
}

fn value_from(v: ValueRef<'_>) -> Value {
    match v {
        ValueRef::Null => Value::Null,
        ValueRef::Integer(i) => Value::Integer(i),
        ValueRef::Real(r) => Value::Real(r),
        ValueRef::Text(t) | ValueRef::Blob(t) => {
            Value::Text(String::from_utf8_lossy(t).into_owned())
        }
    }
}

fn quoted_columns(c: Category, alias: &str) -> String {
    c.fields()
        .iter()
        .map(|f| format!("{alias}\"{}\"", f.column))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The value stored for a field (`notes` is never NULL).
fn stored(c: Category, i: usize, v: &Value) -> &Value {
    static NO_NOTES: Value = Value::Text(String::new());
    if v.is_null() && c.fields()[i].name == "notes" {
        &NO_NOTES
    } else {
        v
    }
}

/// Inserts a validated record and its registry row.
pub(crate) fn insert_record(
    conn: &Connection,
    ctx: &SqlCtx,
    record: &Record,
    origin: Origin,
) -> Result<()> {
    let c = record.category;
    conn.prepare_cached("INSERT INTO parts (part, category, origin) VALUES (?1, ?2, ?3)")
        .and_then(|mut s| s.execute((record.part(), c.name(), origin.as_str())))
        .map_err(|e| ctx.err(e))?;
    static SQL: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    let sqls = SQL.get_or_init(|| {
        Category::ALL
            .iter()
            .map(|c| {
                let n = c.fields().len();
                format!(
                    "INSERT INTO \"{}\" ({}) VALUES ({})",
                    c.table(),
                    quoted_columns(*c, ""),
                    (1..=n)
                        .map(|i| format!("?{i}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
            .collect()
    });
    let sql = &sqls[Category::ALL.iter().position(|x| *x == c).unwrap_or(0)];
    let params: Vec<&dyn ToSql> = record
        .values
        .iter()
        .enumerate()
        .map(|(i, v)| stored(c, i, v) as &dyn ToSql)
        .collect();
    conn.prepare_cached(sql)
        .and_then(|mut s| s.execute(params.as_slice()))
        .map_err(|e| ctx.err(e))?;
    Ok(())
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub(crate) fn write_file_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e| CatalogError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| CatalogError::usage(format!("{}: not a file name", path.display())))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The catalog database.
pub struct Catalog {
    conn: Connection,
    ctx: SqlCtx,
    migrated: Option<Migrated>,
    created: bool,
}

impl std::fmt::Debug for Catalog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Catalog")
            .field("path", &self.ctx.path)
            .finish_non_exhaustive()
    }
}

/// The default catalog file: `$EXOFORGE_CATALOG`, else `<data dir>/exoforge/catalog.sqlite`
/// (`dirs::data_dir()`: `~/.local/share` on Linux, `~/Library/Application Support` on macOS,
/// `%APPDATA%` on Windows).
pub fn default_path() -> Result<PathBuf> {
    if let Some(p) = std::env::var_os(ENV_CATALOG).filter(|p| !p.is_empty()) {
        return Ok(PathBuf::from(p));
    }
    dirs::data_dir()
        .map(|d| d.join("exoforge").join("catalog.sqlite"))
        .ok_or_else(|| {
            CatalogError::usage(format!(
                "no user data directory is known on this system: pass --catalog PATH or set {ENV_CATALOG}"
            ))
        })
}

const SQLITE_MAGIC: &[u8; 16] = b"SQLite format 3\0";

/// Looks at the file without SQLite: `Ok(false)` if it is missing or empty (a new catalog),
/// `Ok(true)` if it starts like an SQLite database.
fn preflight(path: &Path) -> Result<bool> {
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
            if let Some(dir) = parent {
                if !dir.is_dir() {
                    return Err(CatalogError::Unavailable {
                        path: path.to_path_buf(),
                        detail: format!(
                            "cannot create the catalog: the folder {} does not exist",
                            dir.display()
                        ),
                    });
                }
            }
            return Ok(false);
        }
        Err(e) => {
            return Err(CatalogError::Io {
                path: path.to_path_buf(),
                source: e,
            })
        }
    };
    if meta.is_dir() {
        return Err(CatalogError::NotACatalog {
            path: path.to_path_buf(),
            reason: "is a folder, not a catalog file".into(),
        });
    }
    if meta.len() == 0 {
        return Ok(false);
    }
    let mut head = [0u8; 16];
    let n = std::fs::File::open(path)
        .and_then(|mut f| {
            let mut n = 0;
            while n < head.len() {
                let k = f.read(&mut head[n..])?;
                if k == 0 {
                    break;
                }
                n += k;
            }
            Ok(n)
        })
        .map_err(|e| CatalogError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
    if n < head.len() || &head != SQLITE_MAGIC {
        let shown: String = head[..n]
            .iter()
            .map(|&b| {
                if b.is_ascii_graphic() || b == b' ' {
                    b as char
                } else {
                    '.'
                }
            })
            .collect();
        return Err(CatalogError::NotACatalog {
            path: path.to_path_buf(),
            reason: format!("not an SQLite database (it starts with {shown:?})"),
        });
    }
    Ok(true)
}

impl Catalog {
    /// Opens (or creates, with the bundled data) the catalog at `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Catalog> {
        Self::open_with(path, &OpenOptions::default())
    }

    /// Opens the default catalog ([`default_path`]), creating its folder.
    pub fn open_default() -> Result<Catalog> {
        let path = default_path()?;
        let from_env = std::env::var_os(ENV_CATALOG).is_some_and(|p| !p.is_empty());
        if let Some(dir) = path.parent().filter(|_| !from_env) {
            std::fs::create_dir_all(dir).map_err(|e| CatalogError::Io {
                path: dir.to_path_buf(),
                source: e,
            })?;
        }
        Self::open(path)
    }

    /// An in-memory catalog with the bundled data (for tests and scratch studies).
    pub fn open_in_memory() -> Result<Catalog> {
        let ctx = SqlCtx {
            path: PathBuf::from(":memory:"),
            timeout_ms: 0,
        };
        let conn = Connection::open_in_memory().map_err(|e| ctx.err(e))?;
        let mut cat = Catalog {
            conn,
            ctx,
            migrated: None,
            created: true,
        };
        cat.conn
            .pragma_update(None, "foreign_keys", true)
            .map_err(|e| cat.ctx.err(e))?;
        cat.migrate()?;
        cat.ensure_contents(NewCatalog::Bundled)?;
        Ok(cat)
    }

    /// Opens with options. A file that is not an Exoforge catalog, is damaged, or was written
    /// by a newer Exoforge is reported and left untouched.
    pub fn open_with(path: impl AsRef<Path>, opts: &OpenOptions) -> Result<Catalog> {
        let path = path.as_ref().to_path_buf();
        let ctx = SqlCtx {
            path: path.clone(),
            timeout_ms: opts.busy_timeout.as_millis() as u64,
        };
        let existing = preflight(&path)?;
        let read_only = opts.read_only && existing;
        let mut flags = OpenFlags::SQLITE_OPEN_NO_MUTEX;
        if read_only {
            flags |= OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_URI;
        } else {
            flags |= OpenFlags::SQLITE_OPEN_READ_WRITE;
        }
        if !existing {
            flags |= OpenFlags::SQLITE_OPEN_CREATE;
        }
        let connect = |target: &Path| -> Result<Connection> {
            let mut conn = Connection::open_with_flags(target, flags).map_err(|e| ctx.err(e))?;
            conn.busy_timeout(opts.busy_timeout)
                .map_err(|e| ctx.err(e))?;
            conn.set_transaction_behavior(TransactionBehavior::Immediate);
            conn.set_prepared_statement_cache_capacity(64);
            Ok(conn)
        };
        let mut conn = connect(&path)?;

        // Only reads until the file is known to be ours (or empty), in one read transaction
        // so that another process's first migration is seen whole or not at all.
        let inspect = |conn: &mut Connection| -> rusqlite::Result<(i32, i64, Vec<String>)> {
            let tx = conn.transaction_with_behavior(TransactionBehavior::Deferred)?;
            let names: Vec<String> = tx
                .prepare("SELECT name FROM sqlite_schema ORDER BY name LIMIT 6")?
                .query_map([], |r| r.get::<_, String>(0))?
                .collect::<rusqlite::Result<_>>()?;
            let app: i64 = tx.pragma_query_value(None, "application_id", |r| r.get(0))?;
            let version: i64 = tx.pragma_query_value(None, "user_version", |r| r.get(0))?;
            tx.commit()?;
            Ok((app as i32, version, names))
        };
        let (app, version, names) = match inspect(&mut conn) {
            // A WAL catalog in a folder this process cannot write: SQLite cannot create its
            // -shm index, so read the file as immutable (no one can change it there either).
            Err(rusqlite::Error::SqliteFailure(f, _))
                if read_only && f.code == ErrorCode::CannotOpen =>
            {
                let uri = immutable_uri(&path).ok_or_else(|| CatalogError::Unavailable {
                    path: path.clone(),
                    detail: "cannot open the catalog read-only (its path is not UTF-8)".into(),
                })?;
                conn = connect(Path::new(&uri))?;
                inspect(&mut conn)
            }
            other => other,
        }
        .map_err(|e| ctx.err(e))?;
        let created;
        if app == schema::APPLICATION_ID {
            if version > schema::LATEST_VERSION as i64 {
                return Err(CatalogError::TooNew {
                    path,
                    found: version,
                    known: schema::LATEST_VERSION,
                });
            }
            let mut stmt = conn
                .prepare("PRAGMA quick_check(5)")
                .map_err(|e| ctx.err(e))?;
            let msgs: Vec<String> = stmt
                .query_map([], |r| r.get::<_, String>(0))
                .and_then(|rows| rows.collect())
                .map_err(|e| ctx.err(e))?;
            drop(stmt);
            if msgs != ["ok"] {
                return Err(CatalogError::Corrupt {
                    path,
                    detail: format!("integrity check: {}", msgs.join("; ")),
                });
            }
            // A sound file can still lack a table (dropped by hand): every query would fail.
            if version as usize == schema::LATEST_VERSION {
                let present: Vec<String> = conn
                    .prepare("SELECT name FROM sqlite_schema WHERE type = 'table'")
                    .and_then(|mut st| {
                        st.query_map([], |r| r.get::<_, String>(0))?
                            .collect::<rusqlite::Result<_>>()
                    })
                    .map_err(|e| ctx.err(e))?;
                let missing: Vec<&str> = schema::table_names()
                    .filter(|t| !present.iter().any(|p| p == t))
                    .collect();
                if !missing.is_empty() {
                    return Err(CatalogError::Corrupt {
                        path,
                        detail: format!("table(s) missing: {}", missing.join(", ")),
                    });
                }
            }
            created = false;
        } else if app == 0 {
            if !names.is_empty() {
                return Err(CatalogError::NotACatalog {
                    path,
                    reason: format!(
                        "an SQLite database of another program (it holds {}), not an Exoforge catalog",
                        names.join(", ")
                    ),
                });
            }
            created = true;
        } else {
            return Err(CatalogError::NotACatalog {
                path,
                reason: format!(
                    "an SQLite database of another program (application id {:#010x}), not an Exoforge catalog",
                    app as u32
                ),
            });
        }

        conn.pragma_update(None, "foreign_keys", true)
            .map_err(|e| ctx.err(e))?;
        if read_only {
            let cat = Catalog {
                conn,
                ctx,
                migrated: None,
                created: false,
            };
            if created
                || version as usize != schema::LATEST_VERSION
                || cat.meta("contents")?.is_none()
            {
                return Err(CatalogError::Unavailable {
                    path,
                    detail: format!(
                        "opened read-only, but the catalog needs {} first (schema version {version}, this build uses {}): open it once with write access",
                        if created { "its contents" } else { "a migration" },
                        schema::LATEST_VERSION
                    ),
                });
            }
            return Ok(cat);
        }
        let mode: String = conn
            .pragma_query_value(None, "journal_mode", |r| r.get(0))
            .map_err(|e| ctx.err(e))?;
        if !mode.eq_ignore_ascii_case("wal") {
            // Two processes switching a new file to WAL at once can deadlock on the lock
            // upgrade; SQLite then fails one at once, without its busy handler: retry.
            let start = std::time::Instant::now();
            let mode: String = loop {
                match conn.pragma_update_and_check(None, "journal_mode", "WAL", |r| r.get(0)) {
                    Err(rusqlite::Error::SqliteFailure(f, _))
                        if matches!(
                            f.code,
                            ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked
                        ) && start.elapsed() < opts.busy_timeout =>
                    {
                        std::thread::sleep(Duration::from_millis(10));
                    }
                    other => break other.map_err(|e| ctx.err(e))?,
                }
            };
            if !mode.eq_ignore_ascii_case("wal") {
                return Err(CatalogError::Unavailable {
                    path,
                    detail: format!(
                        "cannot use write-ahead logging here (journal mode stays {mode:?}; network file systems do not support it)"
                    ),
                });
            }
        }
        conn.pragma_update(None, "synchronous", "FULL")
            .map_err(|e| ctx.err(e))?;

        let mut cat = Catalog {
            conn,
            ctx,
            migrated: None,
            created,
        };
        let from = version as usize;
        if (1..schema::LATEST_VERSION).contains(&from) {
            let backup = cat.backup_before_migration(from)?;
            cat.migrate()?;
            cat.migrated = Some(Migrated {
                from,
                to: schema::LATEST_VERSION,
                backup: Some(backup),
            });
        } else {
            cat.migrate()?;
        }
        cat.ensure_contents(opts.new_catalog)?;
        Ok(cat)
    }

    fn backup_before_migration(&self, from: usize) -> Result<PathBuf> {
        let base = self.ctx.path.as_os_str().to_string_lossy().into_owned();
        let mut backup = PathBuf::from(format!("{base}.v{from}.bak"));
        let mut n = 1;
        while backup.exists() {
            backup = PathBuf::from(format!("{base}.v{from}.bak.{n}"));
            n += 1;
        }
        self.conn
            .execute("VACUUM INTO ?1", [backup.to_string_lossy().as_ref()])
            .map_err(|e| self.ctx.err(e))?;
        Ok(backup)
    }

    fn migrate(&mut self) -> Result<()> {
        let migrations = schema::migrations();
        // Two processes may race to migrate a new file: the loser's migration fails (its
        // tables exist) and is rolled back; it then finds the schema current.
        for _ in 0..3 {
            let before: i64 = self
                .conn
                .pragma_query_value(None, "user_version", |r| r.get(0))
                .map_err(|e| self.ctx.err(e))?;
            if before as usize == schema::LATEST_VERSION {
                return Ok(());
            }
            match migrations.to_latest(&mut self.conn) {
                Ok(()) => return Ok(()),
                Err(e) => {
                    let after: i64 = self
                        .conn
                        .pragma_query_value(None, "user_version", |r| r.get(0))
                        .map_err(|e| self.ctx.err(e))?;
                    if after == before {
                        if let rusqlite_migration::Error::RusqliteError { err, .. } = e {
                            return Err(self.ctx.err(err));
                        }
                        return Err(CatalogError::Migration {
                            path: self.ctx.path.clone(),
                            source: Box::new(e),
                        });
                    }
                }
            }
        }
        Err(CatalogError::Internal(format!(
            "{}: the schema kept changing while migrating",
            self.ctx.path.display()
        )))
    }

    fn meta(&self, key: &str) -> Result<Option<String>> {
        self.conn
            .query_row("SELECT value FROM meta WHERE key = ?1", [key], |r| r.get(0))
            .optional()
            .map_err(|e| self.ctx.err(e))
    }

    fn ensure_contents(&mut self, new: NewCatalog) -> Result<()> {
        if self.meta("contents")?.is_some() {
            return Ok(());
        }
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        let present: Option<String> = tx
            .query_row("SELECT value FROM meta WHERE key = 'contents'", [], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| ctx.err(e))?;
        if present.is_none() {
            let contents = match new {
                NewCatalog::Bundled => {
                    load_bundle(&tx, &ctx).map_err(bundle_bug)?;
                    bundled::BUNDLE_ID
                }
                NewCatalog::Empty => "empty",
            };
            tx.execute(
                "INSERT INTO meta (key, value) VALUES ('contents', ?1), ('created_by', ?2)",
                [
                    contents,
                    concat!("exoforge-catalog ", env!("CARGO_PKG_VERSION")),
                ],
            )
            .map_err(|e| ctx.err(e))?;
            self.created = true;
        }
        tx.commit().map_err(|e| ctx.err(e))
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.ctx.path
    }

    /// True if this open created the database (and loaded its contents).
    pub fn was_created(&self) -> bool {
        self.created
    }

    /// The migration done when opening, if any.
    pub fn migrated(&self) -> Option<&Migrated> {
        self.migrated.as_ref()
    }

    /// The schema version (`PRAGMA user_version`).
    pub fn schema_version(&self) -> Result<usize> {
        let v: i64 = self
            .conn
            .pragma_query_value(None, "user_version", |r| r.get(0))
            .map_err(|e| self.ctx.err(e))?;
        Ok(v as usize)
    }

    /// What the catalog was filled with when created (`bundled data …` or `empty`).
    pub fn contents(&self) -> Result<String> {
        Ok(self.meta("contents")?.unwrap_or_default())
    }

    /// Row counts.
    pub fn stats(&self) -> Result<Stats> {
        let mut stats = Stats::default();
        for c in Category::ALL {
            stats.tables.insert(c, TableStats::default());
        }
        let mut stmt = self
            .conn
            .prepare(
                "SELECT category, origin, count(*), count(edited_at) FROM parts GROUP BY category, origin",
            )
            .map_err(|e| self.ctx.err(e))?;
        let rows: Vec<(String, String, i64, i64)> = stmt
            .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
            .and_then(|rows| rows.collect())
            .map_err(|e| self.ctx.err(e))?;
        for (cat, origin, n, edited) in rows {
            let Some(c) = Category::parse(&cat) else {
                continue;
            };
            let t = stats.tables.entry(c).or_default();
            match Origin::parse(&origin) {
                Some(Origin::Bundled) => {
                    t.bundled += n as usize;
                    t.edited += edited as usize;
                }
                _ => t.user += n as usize,
            }
        }
        let bundled_now: usize = stats.tables.values().map(|t| t.bundled).sum();
        if self.contents()? == bundled::BUNDLE_ID {
            stats.bundled_removed = bundled::row_count().saturating_sub(bundled_now);
        }
        stats.design_runs = self
            .conn
            .query_row("SELECT count(*) FROM design_runs", [], |r| {
                r.get::<_, i64>(0)
            })
            .map_err(|e| self.ctx.err(e))? as usize;
        Ok(stats)
    }

    fn select_sql(c: Category) -> String {
        format!(
            "SELECT {}, p.\"origin\", p.\"added_at\", p.\"edited_at\" FROM \"{}\" t JOIN parts p ON p.\"part\" = t.\"part\"",
            quoted_columns(c, "t."),
            c.table()
        )
    }

    fn read_entries(
        &self,
        c: Category,
        where_sql: &str,
        params: &[&dyn ToSql],
    ) -> Result<Vec<Entry>> {
        let sql = format!("{} {where_sql} ORDER BY t.rowid", Self::select_sql(c));
        let n = c.fields().len();
        let mut stmt = self
            .conn
            .prepare_cached(&sql)
            .map_err(|e| self.ctx.err(e))?;
        let rows = stmt
            .query_map(params, |row| {
                let values = (0..n)
                    .map(|i| row.get_ref(i).map(value_from))
                    .collect::<rusqlite::Result<Vec<Value>>>()?;
                let origin: String = row.get(n)?;
                Ok(Entry {
                    record: Record {
                        category: c,
                        values,
                    },
                    origin: Origin::parse(&origin).unwrap_or(Origin::User),
                    added_at: row.get(n + 1)?,
                    edited_at: row.get(n + 2)?,
                })
            })
            .and_then(|rows| rows.collect::<rusqlite::Result<Vec<Entry>>>())
            .map_err(|e| self.ctx.err(e))?;
        Ok(rows)
    }

    /// The rows a query selects, table by table, each in insertion order.
    pub fn entries(&self, query: &Query) -> Result<Vec<Entry>> {
        let cats = query.categories();
        if let Some(f) = &query.filter {
            f.check(&cats)?;
        }
        let mut out = Vec::new();
        for c in cats {
            let mut clauses = Vec::new();
            let mut params: Vec<rusqlite::types::Value> = Vec::new();
            if let Some(kinds) = query.kinds(c) {
                clauses.push(format!(
                    "t.\"kind\" IN ({})",
                    vec!["?"; kinds.len()].join(", ")
                ));
                params.extend(
                    kinds
                        .iter()
                        .map(|k| rusqlite::types::Value::Text(k.to_string())),
                );
            }
            if let Some(f) = &query.filter {
                if !f.applies_to(c) {
                    continue;
                }
                let (sql, p) = f.to_sql(c, "t", "p")?;
                clauses.push(sql);
                params.extend(p);
            }
            let where_sql = if clauses.is_empty() {
                String::new()
            } else {
                format!("WHERE {}", clauses.join(" AND "))
            };
            let refs: Vec<&dyn ToSql> = params.iter().map(|p| p as &dyn ToSql).collect();
            out.extend(self.read_entries(c, &where_sql, &refs)?);
        }
        Ok(out)
    }

    fn typed<T>(
        &self,
        c: Category,
        filter: Option<&Filter>,
        f: fn(Part) -> Option<T>,
    ) -> Result<Vec<T>> {
        let mut q = Query::of(Selection::category(c));
        q.filter = filter.cloned();
        self.entries(&q)?
            .iter()
            .map(|e| e.part().map(|p| f(p).expect("a row of its own table")))
            .collect()
    }

    /// Every motor (matching `filter`).
    pub fn motors(&self, filter: Option<&Filter>) -> Result<Vec<Motor>> {
        self.typed(Category::Motor, filter, |p| match p {
            Part::Motor(m) => Some(m),
            _ => None,
        })
    }
    /// Every gearbox (matching `filter`).
    pub fn gearboxes(&self, filter: Option<&Filter>) -> Result<Vec<Gearbox>> {
        self.typed(Category::Gearbox, filter, |p| match p {
            Part::Gearbox(m) => Some(m),
            _ => None,
        })
    }
    /// Every hydraulic cylinder (matching `filter`).
    pub fn cylinders(&self, filter: Option<&Filter>) -> Result<Vec<Cylinder>> {
        self.typed(Category::Cylinder, filter, |p| match p {
            Part::Cylinder(m) => Some(m),
            _ => None,
        })
    }
    /// Every rotary hydraulic actuator (matching `filter`).
    pub fn rotary_hydraulics(&self, filter: Option<&Filter>) -> Result<Vec<RotaryHydraulic>> {
        self.typed(Category::RotaryHydraulic, filter, |p| match p {
            Part::RotaryHydraulic(m) => Some(m),
            _ => None,
        })
    }
    /// Every torsion spring (matching `filter`).
    pub fn springs(&self, filter: Option<&Filter>) -> Result<Vec<TorsionSpring>> {
        self.typed(Category::Spring, filter, |p| match p {
            Part::Spring(m) => Some(m),
            _ => None,
        })
    }

    /// The row with this key, if any. Keys are compared without surrounding blanks, as they
    /// are stored (`add`, `edit` and `import` trim them).
    pub fn entry(&self, key: &str) -> Result<Option<Entry>> {
        let key = key.trim();
        let cat: Option<String> = self
            .conn
            .query_row("SELECT category FROM parts WHERE part = ?1", [key], |r| {
                r.get(0)
            })
            .optional()
            .map_err(|e| self.ctx.err(e))?;
        let Some(c) = cat.as_deref().and_then(Category::parse) else {
            return Ok(None);
        };
        Ok(self
            .read_entries(c, "WHERE t.\"part\" = ?1", &[&key])?
            .into_iter()
            .next())
    }

    /// The row with this key; the error suggests similar keys.
    pub fn get(&self, key: &str) -> Result<Entry> {
        match self.entry(key)? {
            Some(e) => Ok(e),
            None => Err(CatalogError::UnknownPart {
                key: key.to_string(),
                hint: self.similar(key.trim())?,
                path: self.ctx.path.clone(),
            }),
        }
    }

    /// The typed part with this key, if any.
    pub fn part(&self, key: &str) -> Result<Option<Part>> {
        self.entry(key)?.map(|e| e.part()).transpose()
    }

    fn similar(&self, key: &str) -> Result<String> {
        let probe: String = key.chars().take(40).collect();
        let mut stmt = self
            .conn
            .prepare_cached(
                "SELECT part FROM parts WHERE instr(lower(part), lower(?1)) > 0 \
                 OR instr(lower(?1), lower(part)) > 0 ORDER BY length(part), part LIMIT 6",
            )
            .map_err(|e| self.ctx.err(e))?;
        let names: Vec<String> = stmt
            .query_map([&probe], |r| r.get(0))
            .and_then(|rows| rows.collect())
            .map_err(|e| self.ctx.err(e))?;
        Ok(if names.is_empty() {
            " (see `exoforge catalog list`)".into()
        } else {
            format!("; similar: {}", names.join(", "))
        })
    }

    fn existing(conn: &Connection, ctx: &SqlCtx, key: &str) -> Result<Option<(String, String)>> {
        conn.query_row(
            "SELECT category, origin FROM parts WHERE part = ?1",
            [key],
            |r| Ok((r.get(0)?, r.get(1)?)),
        )
        .optional()
        .map_err(|e| ctx.err(e))
    }

    fn invalid(context: &str, part: &str, problems: Vec<CellProblem>) -> CatalogError {
        CatalogError::Invalid(Box::new(InvalidPart {
            context: context.to_string(),
            row: RowError {
                line: 0,
                row: 0,
                part: (!part.is_empty()).then(|| part.to_string()),
                problems,
            },
        }))
    }

    /// Adds a typed part (validated like an imported row).
    pub fn add(&mut self, part: &Part) -> Result<()> {
        let r = part.to_record();
        self.add_record(r, "add", &[])
    }

    fn add_record(
        &mut self,
        record: Record,
        context: &str,
        given: &[Option<(String, String)>],
    ) -> Result<()> {
        let c = record.category;
        let mut problems: Vec<CellProblem> = validate(&record)
            .into_iter()
            .map(|p| {
                let (column, value) = given.get(p.field).cloned().flatten().unwrap_or_else(|| {
                    (
                        c.fields()[p.field].column.to_string(),
                        record.values[p.field].to_csv(),
                    )
                });
                CellProblem {
                    column,
                    value,
                    message: p.message,
                }
            })
            .collect();
        let key = record.part().to_string();
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        if problems.is_empty() {
            if let Some((cat, origin)) = Self::existing(&tx, &ctx, &key)? {
                problems.push(CellProblem {
                    column: "part".into(),
                    value: key.clone(),
                    message: format!(
                        "duplicate part: already in the catalog ({cat}, {origin}); choose another key"
                    ),
                });
            }
        }
        if !problems.is_empty() {
            return Err(Self::invalid(context, &key, problems));
        }
        insert_record(&tx, &ctx, &record, Origin::User)?;
        tx.commit().map_err(|e| ctx.err(e))
    }

    /// Adds a part from boundary fields (`column=value`, units allowed, as in CSV). `kind`
    /// names the table (and maybe the kind) unless a `category` field does.
    pub fn add_fields(
        &mut self,
        selection: Option<&Selection>,
        fields: &[(String, String)],
        context: &str,
    ) -> Result<Part> {
        let cat_field = fields
            .iter()
            .find(|(k, _)| k == "category")
            .map(|(_, v)| v.trim());
        let category = match (selection, cat_field) {
            (Some(s), Some(v)) if Category::parse(v) != Some(s.category) => {
                return Err(CatalogError::usage(format!(
                    "{context}: category {v:?} contradicts --kind {}",
                    s.name()
                )))
            }
            (Some(s), _) => s.category,
            (None, Some(v)) => Category::parse(v).ok_or_else(|| {
                CatalogError::usage(format!(
                    "{context}: category {v:?} is not known: allowed {}",
                    Category::ALL.map(|c| c.name()).join(", ")
                ))
            })?,
            (None, None) => {
                return Err(CatalogError::usage(format!(
                    "{context}: which table? pass --kind ({}) or a category field",
                    Category::ALL.map(|c| c.name()).join(", ")
                )))
            }
        };
        let mut record = Record::empty(category);
        let mut given: Vec<Option<(String, String)>> = vec![None; category.fields().len()];
        let mut problems = Vec::new();
        for (k, v) in fields.iter().filter(|(k, _)| k != "category") {
            apply_field(&mut record, &mut given, &mut problems, k, v, context)?;
        }
        if let Some(kind) = selection.and_then(|s| s.kind) {
            let ki = category
                .field_index("kind")
                .expect("kinds imply a kind field");
            if record.values[ki].is_null() && given[ki].is_none() {
                record.values[ki] = Value::Text(kind.to_string());
            } else if record.values[ki].as_str().is_some_and(|k| k != kind) {
                problems.push(CellProblem {
                    column: "kind".into(),
                    value: record.values[ki].to_csv(),
                    message: format!("contradicts --kind {kind}"),
                });
            }
        }
        if record.values[0].is_null() && given[0].is_none() {
            if let Some(pn) = record.text("part_number").map(str::to_string) {
                record.values[0] = Value::Text(pn);
            }
        }
        if let Some(si) = category.field_index("source") {
            if record.values[si].is_null() && given[si].is_none() {
                record.values[si] =
                    Value::Text(format!("added by `exoforge catalog add` ({context})"));
            }
        }
        for p in validate(&record) {
            // A value that did not parse already has its problem.
            if given[p.field].is_some() && record.values[p.field].is_null() {
                continue;
            }
            let (column, value) = given[p.field].clone().unwrap_or_else(|| {
                (
                    category.fields()[p.field].column.to_string(),
                    record.values[p.field].to_csv(),
                )
            });
            let column = if p.field == 0 && given[0].is_none() {
                "part (or part_number)".to_string()
            } else {
                column
            };
            problems.push(CellProblem {
                column,
                value,
                message: p.message,
            });
        }
        if !problems.is_empty() {
            return Err(Self::invalid(context, record.part(), problems));
        }
        let part = Part::from_record(&record);
        self.add_record(record, context, &given)?;
        part
    }

    /// Changes fields of a part (`column=value`, units allowed; an empty value clears the
    /// field). Renaming with `part=NEW` keeps the row. The edited row is validated whole.
    pub fn edit(&mut self, key: &str, sets: &[(String, String)]) -> Result<Part> {
        let key = key.trim();
        let context = format!("edit {key}");
        let entry = self.get(key)?;
        let mut record = entry.record;
        let c = record.category;
        let mut given: Vec<Option<(String, String)>> = vec![None; c.fields().len()];
        let mut problems = Vec::new();
        for (k, v) in sets {
            if k == "category" {
                return Err(CatalogError::usage(format!(
                    "{context}: the table of a part cannot be changed (remove it and add it anew)"
                )));
            }
            apply_field(&mut record, &mut given, &mut problems, k, v, &context)?;
        }
        for p in validate(&record) {
            if given[p.field].is_some()
                && record.values[p.field].is_null()
                && !c.fields()[p.field].required
            {
                continue;
            }
            let (column, value) = given[p.field].clone().unwrap_or_else(|| {
                (
                    c.fields()[p.field].column.to_string(),
                    record.values[p.field].to_csv(),
                )
            });
            problems.push(CellProblem {
                column,
                value,
                message: p.message,
            });
        }
        let new_key = record.part().to_string();
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        if new_key != key && problems.is_empty() {
            if let Some((cat, origin)) = Self::existing(&tx, &ctx, &new_key)? {
                problems.push(CellProblem {
                    column: "part".into(),
                    value: new_key.clone(),
                    message: format!("duplicate part: already in the catalog ({cat}, {origin})"),
                });
            }
        }
        if !problems.is_empty() {
            return Err(Self::invalid(&context, key, problems));
        }
        if new_key != key {
            tx.execute(
                "UPDATE parts SET part = ?1 WHERE part = ?2",
                [&new_key, key],
            )
            .map_err(|e| ctx.err(e))?;
        }
        let sets_sql = c
            .fields()
            .iter()
            .enumerate()
            .map(|(i, f)| format!("\"{}\" = ?{}", f.column, i + 1))
            .collect::<Vec<_>>()
            .join(", ");
        let sql = format!(
            "UPDATE \"{}\" SET {sets_sql} WHERE \"part\" = ?{}",
            c.table(),
            c.fields().len() + 1
        );
        let mut params: Vec<&dyn ToSql> = record
            .values
            .iter()
            .enumerate()
            .map(|(i, v)| stored(c, i, v) as &dyn ToSql)
            .collect();
        params.push(&new_key);
        tx.execute(&sql, params.as_slice())
            .map_err(|e| ctx.err(e))?;
        tx.execute(
            "UPDATE parts SET edited_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE part = ?1",
            [&new_key],
        )
        .map_err(|e| ctx.err(e))?;
        tx.commit().map_err(|e| ctx.err(e))?;
        Part::from_record(&record)
    }

    /// Removes a part; returns what was removed.
    pub fn remove(&mut self, key: &str) -> Result<Entry> {
        let ctx = self.ctx.clone();
        let entry = self.get(key)?;
        let key = key.trim();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        let n = tx
            .execute("DELETE FROM parts WHERE part = ?1", [key])
            .map_err(|e| ctx.err(e))?;
        if n != 1 {
            return Err(CatalogError::UnknownPart {
                key: key.to_string(),
                hint: " (removed meanwhile by another process)".into(),
                path: ctx.path.clone(),
            });
        }
        tx.commit().map_err(|e| ctx.err(e))?;
        Ok(entry)
    }

    /// Imports CSV text (all or nothing). `name` is used in messages and as the default
    /// `source`.
    pub fn import_csv_bytes(
        &mut self,
        name: &str,
        bytes: &[u8],
        opts: &ImportOptions,
    ) -> Result<ImportSummary> {
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        let summary = import_csv(&tx, &ctx, name, bytes, opts, Origin::User)?;
        tx.commit().map_err(|e| ctx.err(e))?;
        Ok(summary)
    }

    /// Imports a CSV file (all or nothing).
    pub fn import_csv_file(&mut self, path: &Path, opts: &ImportOptions) -> Result<ImportSummary> {
        let bytes = exoforge_io::input::read_bytes(path).map_err(|e| match e {
            exoforge_io::input::InputError::Io { source, .. } => CatalogError::Io {
                path: path.to_path_buf(),
                source,
            },
            other => CatalogError::usage(other.to_string()),
        })?;
        let name = path.display().to_string();
        self.import_csv_bytes(&name, &bytes, opts)
    }

    /// The CSV columns of an export of these tables: the table's SI columns, or `category`
    /// and the union of the tables' columns.
    pub fn export_columns(categories: &[Category]) -> Vec<&'static str> {
        if let [c] = categories {
            return c.fields().iter().map(|f| f.column).collect();
        }
        let mut cols = vec!["category"];
        for c in categories {
            for f in c.fields() {
                if !cols.contains(&f.column) {
                    cols.push(f.column);
                }
            }
        }
        cols
    }

    /// Writes the query's rows as CSV in SI units (numbers written so they read back exactly).
    pub fn export_csv<W: Write>(&self, query: &Query, out: W) -> Result<usize> {
        let cats = query.categories();
        let cols = Self::export_columns(&cats);
        let entries = self.entries(query)?;
        let mut w = csv::Writer::from_writer(out);
        let csv_err = |e: csv::Error| CatalogError::Io {
            path: PathBuf::from("(export)"),
            source: std::io::Error::other(e.to_string()),
        };
        w.write_record(&cols).map_err(csv_err)?;
        // Per table: the field behind each column (None: `category`, or not in the table).
        let maps: BTreeMap<Category, Vec<Option<usize>>> = cats
            .iter()
            .map(|&c| (c, cols.iter().map(|col| c.field_index(col)).collect()))
            .collect();
        let mut row: Vec<String> = Vec::with_capacity(cols.len());
        for e in &entries {
            let c = e.record.category;
            row.clear();
            for (col, fi) in cols.iter().zip(&maps[&c]) {
                row.push(match fi {
                    Some(i) => e.record.values[*i].to_csv(),
                    None if *col == "category" => c.name().to_string(),
                    None => String::new(),
                });
            }
            w.write_record(&row).map_err(csv_err)?;
        }
        w.flush().map_err(|e| CatalogError::Io {
            path: PathBuf::from("(export)"),
            source: e,
        })?;
        Ok(entries.len())
    }

    /// Exports to a file, atomically (a failure leaves no half-written file). Refuses to
    /// overwrite the catalog itself.
    pub fn export_csv_file(&self, query: &Query, path: &Path) -> Result<usize> {
        let same = |a: &Path, b: &Path| match (a.canonicalize(), b.canonicalize()) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        };
        if same(path, &self.ctx.path) {
            return Err(CatalogError::usage(format!(
                "export {}: that is the catalog itself; choose another file",
                path.display()
            )));
        }
        let mut buf = Vec::new();
        let n = self.export_csv(query, &mut buf)?;
        write_file_atomically(path, &buf)?;
        Ok(n)
    }

    /// Restores the bundled data (see [`ResetMode`]); returns the row counts before.
    pub fn reset(&mut self, mode: ResetMode) -> Result<Stats> {
        let before = self.stats()?;
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        match mode {
            ResetMode::Bundled | ResetMode::Empty => {
                tx.execute("DELETE FROM parts", [])
                    .map_err(|e| ctx.err(e))?;
            }
            ResetMode::KeepUser => {
                tx.execute("DELETE FROM parts WHERE origin = 'bundled'", [])
                    .map_err(|e| ctx.err(e))?;
            }
        }
        let contents = if mode == ResetMode::Empty {
            "empty"
        } else {
            if let Err(e) = load_bundle(&tx, &ctx) {
                return Err(match e {
                    CatalogError::Import(ie) if mode == ResetMode::KeepUser => {
                        let keys: Vec<String> =
                            ie.rows.iter().filter_map(|r| r.part.clone()).collect();
                        CatalogError::usage(format!(
                            "cannot restore the bundled data next to your parts: yours use bundled keys ({}); rename them with `edit KEY --set part=NEW`, or reset without --keep-user; nothing was changed",
                            keys.join(", ")
                        ))
                    }
                    other => bundle_bug(other),
                });
            }
            bundled::BUNDLE_ID
        };
        tx.execute(
            "INSERT INTO meta (key, value) VALUES ('contents', ?1) \
             ON CONFLICT (key) DO UPDATE SET value = excluded.value",
            [contents],
        )
        .map_err(|e| ctx.err(e))?;
        tx.commit().map_err(|e| ctx.err(e))?;
        Ok(before)
    }

    /// Saves a design run; returns its id.
    pub fn save_design_run(
        &mut self,
        name: &str,
        inputs: &serde_json::Value,
        results: &serde_json::Value,
        notes: &str,
    ) -> Result<i64> {
        if name.trim().is_empty() {
            return Err(CatalogError::usage("a design run needs a name"));
        }
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        tx.execute(
            "INSERT INTO design_runs (name, exoforge_version, inputs_json, results_json, notes) \
             VALUES (?1, ?2, ?3, ?4, ?5)",
            (
                name,
                env!("CARGO_PKG_VERSION"),
                inputs.to_string(),
                results.to_string(),
                notes,
            ),
        )
        .map_err(|e| ctx.err(e))?;
        let id = tx.last_insert_rowid();
        tx.commit().map_err(|e| ctx.err(e))?;
        Ok(id)
    }

    fn run_from_row(row: &rusqlite::Row<'_>) -> rusqlite::Result<(DesignRun, String, String)> {
        Ok((
            DesignRun {
                id: row.get(0)?,
                name: row.get(1)?,
                created_at: row.get(2)?,
                exoforge_version: row.get(3)?,
                inputs: serde_json::Value::Null,
                results: serde_json::Value::Null,
                notes: row.get(6)?,
            },
            row.get(4)?,
            row.get(5)?,
        ))
    }

    fn parse_run(
        &self,
        (mut run, inputs, results): (DesignRun, String, String),
    ) -> Result<DesignRun> {
        let parse = |s: &str| {
            serde_json::from_str(s).map_err(|e| CatalogError::Corrupt {
                path: self.ctx.path.clone(),
                detail: format!("design run {}: stored JSON does not parse: {e}", run.id),
            })
        };
        run.inputs = parse(&inputs)?;
        run.results = parse(&results)?;
        Ok(run)
    }

    /// A saved design run.
    pub fn design_run(&self, id: i64) -> Result<Option<DesignRun>> {
        let row = self
            .conn
            .query_row(
                "SELECT id, name, created_at, exoforge_version, inputs_json, results_json, notes \
                 FROM design_runs WHERE id = ?1",
                [id],
                Self::run_from_row,
            )
            .optional()
            .map_err(|e| self.ctx.err(e))?;
        row.map(|r| self.parse_run(r)).transpose()
    }

    /// Every saved design run, oldest first.
    pub fn design_runs(&self) -> Result<Vec<DesignRun>> {
        let mut stmt = self
            .conn
            .prepare(
                "SELECT id, name, created_at, exoforge_version, inputs_json, results_json, notes \
                 FROM design_runs ORDER BY id",
            )
            .map_err(|e| self.ctx.err(e))?;
        let rows: Vec<(DesignRun, String, String)> = stmt
            .query_map([], Self::run_from_row)
            .and_then(|rows| rows.collect())
            .map_err(|e| self.ctx.err(e))?;
        rows.into_iter().map(|r| self.parse_run(r)).collect()
    }

    /// Deletes a saved design run; false if there was none.
    pub fn delete_design_run(&mut self, id: i64) -> Result<bool> {
        let ctx = self.ctx.clone();
        let tx = self.conn.transaction().map_err(|e| ctx.err(e))?;
        let n = tx
            .execute("DELETE FROM design_runs WHERE id = ?1", [id])
            .map_err(|e| ctx.err(e))?;
        tx.commit().map_err(|e| ctx.err(e))?;
        Ok(n == 1)
    }

    /// The underlying connection, for read-only inspection in tests and tools.
    pub fn connection(&self) -> &Connection {
        &self.conn
    }
}

/// Applies one `column=value` (units allowed) to a record.
fn apply_field(
    record: &mut Record,
    given: &mut [Option<(String, String)>],
    problems: &mut Vec<CellProblem>,
    column: &str,
    raw: &str,
    context: &str,
) -> Result<()> {
    let c = record.category;
    let found = c
        .fields()
        .iter()
        .enumerate()
        .find_map(|(i, f)| f.unit_of_column(column).map(|u| (i, f, u)));
    let Some((i, f, u)) = found else {
        let elsewhere = Category::ALL
            .iter()
            .find(|o| {
                o.fields()
                    .iter()
                    .any(|f| f.unit_of_column(column).is_some())
            })
            .map(|o| format!(" (it is a {o} column)"))
            .unwrap_or_default();
        return Err(CatalogError::usage(format!(
            "{context}: unknown {c} column {column:?}{elsewhere}; allowed: {} (or with a datasheet unit, e.g. _mNm, _rpm, _g; see docs/catalog.md)",
            c.fields().iter().map(|f| f.column).collect::<Vec<_>>().join(", ")
        )));
    };
    if let Some((other, _)) = &given[i] {
        problems.push(CellProblem {
            column: column.to_string(),
            value: raw.to_string(),
            message: format!("{} is also given as {other}", f.name),
        });
        return Ok(());
    }
    given[i] = Some((column.to_string(), raw.to_string()));
    match parse_cell(f, u, raw, false) {
        Ok(v) => {
            if let Err(m) = check_rule(f, &v) {
                if !v.is_null() {
                    problems.push(CellProblem {
                        column: column.to_string(),
                        value: raw.to_string(),
                        message: m,
                    });
                    return Ok(());
                }
            }
            record.values[i] = v;
        }
        Err(m) => problems.push(CellProblem {
            column: column.to_string(),
            value: raw.to_string(),
            message: m,
        }),
    }
    Ok(())
}

/// Loads every bundled file into the transaction's database. An import error means a
/// bundled key is taken (reset --keep-user) or the bundled data are broken (a bug).
fn load_bundle(tx: &rusqlite::Transaction<'_>, ctx: &SqlCtx) -> Result<()> {
    for file in bundled::FILES {
        let opts = ImportOptions {
            selection: Some(Selection::category(file.category)),
            ..Default::default()
        };
        import_csv(
            tx,
            ctx,
            file.path,
            file.text.as_bytes(),
            &opts,
            Origin::Bundled,
        )?;
    }
    Ok(())
}

fn bundle_bug(e: CatalogError) -> CatalogError {
    match e {
        CatalogError::Import(ie) => {
            CatalogError::Internal(format!("the bundled data are invalid (a bug): {ie}"))
        }
        other => other,
    }
}
