//! A result as a table — title, notes, unit-bearing columns, typed cells and JSON metadata —
//! and its three renderings: an aligned terminal table, CSV and JSON. Every front end presents
//! a result through this one type (the CLI prints it, the Python package returns its JSON, the
//! reports embed its HTML table), so that a column means the same everywhere.

use serde_json::{json, Map, Value};

/// One cell: a number, an integer, text, or nothing (a figure that does not exist).
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// A real number (printed with four decimals in the terminal, in full in CSV and JSON).
    Number(f64),
    /// A count or identifier.
    Integer(i64),
    /// Text.
    Text(String),
    /// No value (empty in CSV, `null` in JSON).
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
    /// A finite number, or [`Cell::Empty`] for ±∞ and NaN (a figure that does not exist, such
    /// as the force of a rotary motor).
    pub fn finite(v: f64) -> Self {
        if v.is_finite() {
            Cell::Number(v)
        } else {
            Cell::Empty
        }
    }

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

    /// The cell as the terminal table prints it (four decimals, exponent notation outside
    /// 10⁻³…10⁶).
    pub fn text(&self) -> String {
        match self {
            Cell::Number(v) if *v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) => {
                format!("{v:.4e}")
            }
            Cell::Number(v) => format!("{v:.4}"),
            other => other.csv(),
        }
    }

    /// The cell as JSON (non-finite numbers become `null`).
    pub fn json(&self) -> Value {
        match self {
            Cell::Number(v) => json!(v),
            Cell::Integer(v) => json!(v),
            Cell::Text(s) => json!(s),
            Cell::Empty => Value::Null,
        }
    }
}

/// A result as a table: title, notes, unit-bearing columns, rows and metadata.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// What the table holds (printed above it).
    pub title: String,
    /// Conventions, sources, assumptions: printed above a table, kept in JSON, sent to stderr
    /// with CSV.
    pub notes: Vec<String>,
    /// Column names, units in the name (`peak_torque_Nm`).
    pub columns: Vec<String>,
    /// One cell per column in each row.
    pub rows: Vec<Vec<Cell>>,
    /// Extra structured results (JSON only; summarised in notes for the other formats).
    pub metadata: Map<String, Value>,
}

impl Table {
    /// An empty table with `title` and `columns`.
    pub fn new(title: impl Into<String>, columns: Vec<String>) -> Self {
        Self {
            title: title.into(),
            columns,
            ..Default::default()
        }
    }

    /// Adds a note.
    pub fn note(&mut self, note: impl Into<String>) {
        self.notes.push(note.into());
    }

    /// Adds a row (one cell per column).
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// The rows as JSON objects keyed by column name.
    pub fn json_rows(&self) -> Vec<Value> {
        self.rows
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
            .collect()
    }

    /// The whole table as one JSON document: title, notes, metadata, columns and rows.
    pub fn json(&self) -> Value {
        json!({
            "title": self.title,
            "notes": self.notes,
            "metadata": self.metadata,
            "columns": self.columns,
            "rows": self.json_rows(),
        })
    }

    /// [`Table::json`] as pretty-printed text with a final line break.
    pub fn to_json_text(&self) -> String {
        serde_json::to_string_pretty(&self.json()).expect("JSON of plain values") + "\n"
    }

    /// The columns and the rows as CSV (notes and metadata are not part of it).
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.columns).expect("in-memory CSV");
        for row in &self.rows {
            w.write_record(row.iter().map(Cell::csv))
                .expect("in-memory CSV");
        }
        String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("UTF-8 CSV")
    }

    /// The title, the notes and the rows as an aligned terminal table.
    pub fn to_text(&self) -> String {
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| r.iter().map(Cell::text).collect())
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

    /// The columns and the rows `keep` accepts as an HTML `<table>`, cells as in the terminal
    /// table (for the reports: the same rows as the command's output).
    pub fn html_table(&self, keep: impl Fn(&[Cell]) -> bool) -> String {
        let escape = crate::escape;
        let mut out = String::from("<div style=\"overflow-x: auto\"><table><tr>");
        for c in &self.columns {
            out += &format!("<th>{}</th>", escape(c));
        }
        out += "</tr>";
        for row in self.rows.iter().filter(|r| keep(r)) {
            out += "<tr>";
            for cell in row {
                out += &format!("<td>{}</td>", escape(&cell.text()));
            }
            out += "</tr>";
        }
        out + "</table></div>"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut r = Table::new("t", vec!["a_m".into(), "b".into()]);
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
        assert_eq!(r.to_csv(), "a_m,b\n1.5,\"x,y\"\n,2\n");
        let v: Value = serde_json::from_str(&r.to_json_text()).unwrap();
        assert_eq!(v["rows"][0]["a_m"], json!(1.5));
        assert_eq!(v["rows"][1]["a_m"], Value::Null);
        assert_eq!(v["notes"][0], json!("n"));
        assert!(r.to_text().contains("1.5000"));
        assert_eq!(Cell::finite(f64::INFINITY), Cell::Empty);
        assert_eq!(Cell::finite(-2.0), Cell::Number(-2.0));
    }
}
