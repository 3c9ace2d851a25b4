//! A command's result as a table with a title, notes and metadata, rendered as an aligned
//! terminal table, CSV or JSON, to stdout or atomically to a file.

use crate::error::CliError;
use clap::ValueEnum;
use serde_json::{json, Map, Value};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// One cell: a number (printed with `digits` significant decimals in tables) or text.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    Number(f64),
    Integer(i64),
    Text(String),
    Empty,
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Cell::Number(v)
    }
}
impl From<Option<f64>> for Cell {
    fn from(v: Option<f64>) -> Self {
        v.map_or(Cell::Empty, Cell::Number)
    }
}
impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Cell::Text(v.to_string())
    }
}
impl From<String> for Cell {
    fn from(v: String) -> Self {
        Cell::Text(v)
    }
}
impl From<usize> for Cell {
    fn from(v: usize) -> Self {
        Cell::Integer(v as i64)
    }
}

impl Cell {
    fn csv(&self) -> String {
        match self {
            // Shortest round-trip form; exponent notation for very small or large magnitudes.
            Cell::Number(v) if *v != 0.0 && (v.abs() < 1e-6 || v.abs() >= 1e15) => format!("{v:e}"),
            Cell::Number(v) => format!("{v}"),
            Cell::Integer(v) => v.to_string(),
            Cell::Text(s) => s.clone(),
            Cell::Empty => String::new(),
        }
    }
    fn table(&self) -> String {
        match self {
            Cell::Number(v) if *v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) => {
                format!("{v:.4e}")
            }
            Cell::Number(v) => format!("{v:.4}"),
            other => other.csv(),
        }
    }
    fn json(&self) -> Value {
        match self {
            Cell::Number(v) => json!(v),
            Cell::Integer(v) => json!(v),
            Cell::Text(s) => json!(s),
            Cell::Empty => Value::Null,
        }
    }
}

/// The result of a command.
#[derive(Debug, Default)]
pub struct Report {
    pub title: String,
    /// Conventions, sources, assumptions: printed above a table, kept in JSON, sent to stderr
    /// with CSV.
    pub notes: Vec<String>,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
    /// Extra structured results (JSON only; summarised in notes for the other formats).
    pub metadata: Map<String, Value>,
    /// Files staged besides the output (`--report`, `--stream`), renamed into place with it.
    pub files: Vec<Staged>,
}

impl Report {
    pub fn new(title: impl Into<String>, columns: Vec<String>) -> Self {
        Self {
            title: title.into(),
            columns,
            ..Default::default()
        }
    }

    pub fn note(&mut self, note: impl Into<String>) {
        self.notes.push(note.into());
    }

    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    pub fn render(&self, format: Format) -> String {
        match format {
            Format::Table => self.render_table(),
            Format::Csv => self.render_csv(),
            Format::Json => {
                let rows: Vec<Value> = self
                    .rows
                    .iter()
                    .map(|r| {
                        Value::Object(
                            self.columns
                                .iter()
                                .cloned()
                                .zip(r.iter().map(Cell::json))
                                .collect(),
                        )
                    })
                    .collect();
                let doc = json!({
                    "title": self.title,
                    "notes": self.notes,
                    "metadata": self.metadata,
                    "columns": self.columns,
                    "rows": rows,
                });
                serde_json::to_string_pretty(&doc).expect("JSON of plain values") + "\n"
            }
        }
    }

    /// The columns and the rows `keep` accepts as an HTML `<table>`, cells as in the terminal
    /// table (for the `--report` pages: the same rows as the command's output).
    pub fn html_table(&self, keep: impl Fn(&[Cell]) -> bool) -> String {
        let escape = exoforge_present::escape;
        let mut out = String::from("<div style=\"overflow-x: auto\"><table><tr>");
        for c in &self.columns {
            out += &format!("<th>{}</th>", escape(c));
        }
        out += "</tr>";
        for row in self.rows.iter().filter(|r| keep(r)) {
            out += "<tr>";
            for cell in row {
                out += &format!("<td>{}</td>", escape(&cell.table()));
            }
            out += "</tr>";
        }
        out + "</table></div>"
    }

    fn render_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.columns).expect("in-memory CSV");
        for row in &self.rows {
            w.write_record(row.iter().map(Cell::csv))
                .expect("in-memory CSV");
        }
        String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("UTF-8 CSV")
    }

    fn render_table(&self) -> String {
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| r.iter().map(Cell::table).collect())
            .collect();
        let widths: Vec<usize> = (0..self.columns.len())
            .map(|c| {
                cells
                    .iter()
                    .map(|r| r[c].chars().count())
                    .chain([self.columns[c].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = format!("{}\n", self.title);
        for note in &self.notes {
            out += &format!("  · {note}\n");
        }
        out.push('\n');
        let line = |values: &[String]| {
            values
                .iter()
                .zip(&widths)
                .map(|(v, w)| format!("{v:>w$}"))
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
                + "\n"
        };
        out += &line(&self.columns);
        out += &line(&widths.iter().map(|w| "-".repeat(*w)).collect::<Vec<_>>());
        for row in &cells {
            out += &line(row);
        }
        out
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
                Ok(path.to_path_buf())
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
        let tmp = dir.join(format!(
            ".{}.tmp{}",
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

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Report {
        let mut r = Report::new("t", vec!["a_m".into(), "b".into()]);
        r.note("n");
        r.push(vec![1.5.into(), "x,y".into()]);
        r.push(vec![Cell::Empty, 2usize.into()]);
        r
    }

    /// The page's table: the kept rows only, cells as in the terminal, text escaped.
    #[test]
    fn html_table_keeps_the_chosen_rows_and_escapes() {
        let mut r = sample();
        r.push(vec![0.25.into(), "<b>&".into()]);
        let html = r.html_table(|row| row[0] != Cell::Empty);
        assert_eq!(
            html,
            "<div style=\"overflow-x: auto\"><table><tr><th>a_m</th><th>b</th></tr>\
             <tr><td>1.5000</td><td>x,y</td></tr>\
             <tr><td>0.2500</td><td>&lt;b&gt;&amp;</td></tr></table></div>"
        );
    }

    #[test]
    fn csv_quotes_and_json_keeps_types() {
        let r = sample();
        assert_eq!(r.render(Format::Csv), "a_m,b\n1.5,\"x,y\"\n,2\n");
        let v: Value = serde_json::from_str(&r.render(Format::Json)).unwrap();
        assert_eq!(v["rows"][0]["a_m"], json!(1.5));
        assert_eq!(v["rows"][1]["a_m"], Value::Null);
        assert_eq!(v["notes"][0], json!("n"));
        assert!(r.render(Format::Table).contains("1.5000"));
    }
}
