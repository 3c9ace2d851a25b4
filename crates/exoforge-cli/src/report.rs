//! A command's result as a table with a title, notes and metadata, rendered as an aligned
//! terminal table, CSV or JSON, to stdout or atomically to a file.

use crate::error::CliError;
use clap::ValueEnum;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

pub use exoforge_present::table::{Cell, Table};

/// The result of a command: its table and the files it writes besides its output.
#[derive(Debug, Default)]
pub struct Report {
    /// What is printed (or written by `--out`).
    pub table: Table,
    /// Files staged besides the output (`--report`, `--stream`), renamed into place with it.
    pub files: Vec<Staged>,
}

impl From<Table> for Report {
    fn from(table: Table) -> Self {
        Self {
            table,
            files: Vec::new(),
        }
    }
}

impl std::ops::Deref for Report {
    type Target = Table;
    fn deref(&self) -> &Table {
        &self.table
    }
}

impl std::ops::DerefMut for Report {
    fn deref_mut(&mut self) -> &mut Table {
        &mut self.table
    }
}

impl Report {
    pub fn new(title: impl Into<String>, columns: Vec<String>) -> Self {
        Table::new(title, columns).into()
    }

    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Table => self.table.to_text(),
            Format::Csv => self.table.to_csv(),
            Format::Json => self.table.to_json_text(),
        }
    }
}

/// A file a command writes besides its output (`--report`, `--stream`): staged in a temporary
/// file beside its target and renamed into place only when the whole command has succeeded.
#[derive(Debug)]
pub struct Staged {
    /// The flag that named it (for messages).
    pub flag: &'static str,
    pub target: PathBuf,
    tmp: PathBuf,
}

impl Drop for Staged {
    /// A staged file never committed (the command failed) is removed.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}

/// Where an output named by `flag` may go: a regular file (existing or new; a symlink is
/// followed and its target replaced), never a device, FIFO, socket or folder.
pub fn output_target(flag: &str, path: &Path) -> Result<PathBuf, CliError> {
    let shown = path.display();
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => {
            Ok(std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()))
        }
        Ok(m) => {
            let kind = if m.is_dir() {
                "a folder"
            } else {
                "not a regular file (a device, FIFO or socket)"
            };
            Err(CliError::input(format!(
                "{flag} {shown}: is {kind}; allowed: a regular file (new or to be replaced){}",
                if flag == "--out" {
                    ", or no --out for stdout"
                } else {
                    ""
                }
            )))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            if dir.is_dir() {
                // One spelling per file (`./a.csv` and `a.csv`), so that two outputs naming
                // the same file are recognised.
                Ok(match (std::fs::canonicalize(dir), path.file_name()) {
                    (Ok(dir), Some(name)) => dir.join(name),
                    _ => path.to_path_buf(),
                })
            } else {
                Err(CliError::input(format!(
                    "{flag} {shown}: the folder {} does not exist",
                    dir.display()
                )))
            }
        }
        Err(e) => Err(CliError::input(format!("{flag} {shown}: {e}"))),
    }
}

impl Staged {
    /// A temporary file for the output named by `flag` at `path`, created empty; write it
    /// through [`Staged::file`].
    pub fn new(flag: &'static str, path: &Path) -> Result<Self, CliError> {
        let target = output_target(flag, path)?;
        let dir = target
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let name = target.file_name().ok_or_else(|| {
            CliError::input(format!("{flag} {}: not a file name", path.display()))
        })?;
        // The process and a counter: two staged files never share a temporary file.
        static STAGED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = STAGED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = dir.join(format!(
            ".{}.tmp{}-{k}",
            name.to_string_lossy(),
            std::process::id()
        ));
        std::fs::File::create(&tmp).map_err(|e| {
            CliError::input(format!("{flag} {}: cannot write: {e}", path.display()))
        })?;
        Ok(Staged { flag, target, tmp })
    }

    /// Stages `text` for `path`.
    pub fn text(flag: &'static str, path: &Path, text: &str) -> Result<Self, CliError> {
        let staged = Self::new(flag, path)?;
        std::fs::write(&staged.tmp, text).map_err(|e| staged.error(e))?;
        Ok(staged)
    }

    /// The temporary file, to write into.
    pub fn file(&self) -> Result<std::fs::File, CliError> {
        std::fs::OpenOptions::new()
            .write(true)
            .truncate(true)
            .open(&self.tmp)
            .map_err(|e| self.error(e))
    }

    fn error(&self, e: std::io::Error) -> CliError {
        CliError::input(format!(
            "{} {}: cannot write: {e}",
            self.flag,
            self.target.display()
        ))
    }

    /// Flushes the file to disk and renames it into place.
    fn commit(self) -> Result<(), CliError> {
        std::fs::File::open(&self.tmp)
            .and_then(|f| f.sync_all())
            .and_then(|_| std::fs::rename(&self.tmp, &self.target))
            .map_err(|e| self.error(e))
    }
}

/// Renames every staged file into place (all were written: only a rename can still fail).
pub fn commit_all(staged: Vec<Staged>) -> Result<(), CliError> {
    staged.into_iter().try_for_each(Staged::commit)
}
