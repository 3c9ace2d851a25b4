//! Errors. [`CatalogError::is_input`] separates the user's mistakes and the environment
//! (bad file, bad row, busy or unwritable database: exit code 2 in the CLI) from Exoforge's own
//! failures (exit code 1).

use std::fmt;
use std::path::PathBuf;

/// One bad value of one row.
#[derive(Clone, Debug, PartialEq)]
pub struct CellProblem {
    /// The column as written in the input (`nominal_torque_mNm`), or the SI column.
    pub column: String,
    /// The value as written (empty: no value).
    pub value: String,
    /// The rule that failed and what is allowed.
    pub message: String,
}

/// The problems of one row of an import (or of one `add`/`edit`).
#[derive(Clone, Debug, PartialEq)]
pub struct RowError {
    /// 1-based line of the file where the row starts (0 when not from a file).
    pub line: u64,
    /// 1-based data row (the header is row 0).
    pub row: usize,
    /// The row's part key, if it has one.
    pub part: Option<String>,
    /// Every bad value of the row.
    pub problems: Vec<CellProblem>,
}

impl RowError {
    fn write_lines(&self, f: &mut fmt::Formatter<'_>, file: &str) -> fmt::Result {
        for p in &self.problems {
            let at = if self.line > 0 {
                format!("{file}:{}: row {}", self.line, self.row)
            } else {
                file.to_string()
            };
            let part = match &self.part {
                Some(k) => format!(" (part {k:?})"),
                None => String::new(),
            };
            let value = if p.value.is_empty() {
                " (empty)".to_string()
            } else {
                format!(" = {:?}", p.value)
            };
            writeln!(f, "  {at}{part}: {}{value}: {}", p.column, p.message)?;
        }
        Ok(())
    }
}

/// Why an import wrote nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    /// The input's name (file name).
    pub file: String,
    /// Problems of the whole file (header, delimiter, encoding).
    pub file_problems: Vec<String>,
    /// Bad rows (at most [`ImportError::MAX_LISTED`] are kept).
    pub rows: Vec<RowError>,
    /// Bad rows in total.
    pub bad_rows: usize,
    /// Data rows read.
    pub rows_read: usize,
}

impl ImportError {
    /// Rows listed in full; the rest are counted.
    pub const MAX_LISTED: usize = 10_000;
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.file_problems.is_empty() {
            writeln!(f, "{}: nothing imported:", self.file)?;
            for p in &self.file_problems {
                writeln!(f, "  {p}")?;
            }
            return Ok(());
        }
        writeln!(
            f,
            "{}: nothing imported: {} of {} rows are bad (an import is all or nothing):",
            self.file, self.bad_rows, self.rows_read
        )?;
        for r in &self.rows {
            r.write_lines(f, &self.file)?;
        }
        if self.bad_rows > self.rows.len() {
            writeln!(
                f,
                "  … and {} more bad rows not listed",
                self.bad_rows - self.rows.len()
            )?;
        }
        Ok(())
    }
}

/// A rejected `add` or `edit`.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidPart {
    /// What was being done (`add`, `edit 323772`, `TOML file part.toml`).
    pub context: String,
    /// The row's problems.
    pub row: RowError,
}

impl fmt::Display for InvalidPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}: nothing changed:", self.context)?;
        self.row.write_lines(f, &self.context)
    }
}

/// Every error of the catalog; [`CatalogError::is_input`] tells the user's from Exoforge's.
#[derive(Debug, thiserror::Error)]
pub enum CatalogError {
    /// The file is not an Exoforge catalog (not SQLite, or another program's database).
    #[error(
        "{path}: {reason}; the file was left untouched (pass another --catalog, or move it away)"
    )]
    NotACatalog {
        /// The file.
        path: PathBuf,
        /// Why it is not one (a folder, not SQLite, another program's database).
        reason: String,
    },
    /// Our database, damaged.
    #[error("{path}: the catalog is damaged ({detail}); the file was left untouched (restore a backup, or pass another --catalog)")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// SQLite's or the integrity check's finding.
        detail: String,
    },
    /// Written by a newer Exoforge.
    #[error("{path}: written by a newer Exoforge (schema version {found}; this build knows versions up to {known}); the file was left untouched")]
    TooNew {
        /// The file.
        path: PathBuf,
        /// Its schema version.
        found: i64,
        /// The newest version this build knows.
        known: usize,
    },
    /// Another process holds the write lock longer than the busy timeout.
    #[error("{path}: the catalog is busy: another process held its write lock for more than {timeout_ms} ms; nothing was changed, try again")]
    Busy {
        /// The file.
        path: PathBuf,
        /// How long it waited (ms).
        timeout_ms: u64,
    },
    /// The database cannot be opened or written (permissions, read-only medium, disk full).
    #[error("{path}: {detail}")]
    Unavailable {
        /// The file.
        path: PathBuf,
        /// What the system refused, and how to fix it.
        detail: String,
    },
    /// An import that wrote nothing.
    #[error("{0}")]
    Import(Box<ImportError>),
    /// A rejected add or edit.
    #[error("{0}")]
    Invalid(Box<InvalidPart>),
    /// No such part.
    #[error("no part {key:?} in the catalog{hint} (catalog file {})", path.display())]
    UnknownPart {
        /// The key asked for.
        key: String,
        /// Appended to the message: similar keys, or why the part is gone (may be empty).
        hint: String,
        /// The catalog file searched.
        path: PathBuf,
    },
    /// A bad `--where`, `--kind`, `--set`, TOML file, …
    #[error("{0}")]
    Usage(String),
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An SQLite failure that is Exoforge's fault.
    #[error("catalog database error ({path}): {source}")]
    Sqlite {
        /// The catalog file.
        path: PathBuf,
        /// SQLite's error.
        source: rusqlite::Error,
    },
    /// A failing migration.
    #[error("catalog migration failed ({path}): {source}")]
    Migration {
        /// The catalog file.
        path: PathBuf,
        /// The migration library's error.
        source: Box<rusqlite_migration::Error>,
    },
    /// A broken invariant (a bug).
    #[error("{0}")]
    Internal(String),
}

impl CatalogError {
    /// True if the user or the environment can fix it (CLI exit code 2); false for Exoforge's
    /// own failures (exit code 1).
    pub fn is_input(&self) -> bool {
        !matches!(
            self,
            CatalogError::Sqlite { .. }
                | CatalogError::Migration { .. }
                | CatalogError::Internal(_)
        )
    }

    pub(crate) fn usage(msg: impl Into<String>) -> Self {
        CatalogError::Usage(msg.into())
    }
}

/// The catalog's result type.
pub type Result<T, E = CatalogError> = std::result::Result<T, E>;
