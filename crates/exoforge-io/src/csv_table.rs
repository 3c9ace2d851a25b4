//! A small column-oriented CSV reader: named columns of text or numbers, with the file, line
//! and column in every error. Used for the bundled tables and for user files.
//!
//! **One discipline for every table input** (motion, states, IMU, subjects, BSP tables and the
//! catalog import): a column named twice (case-insensitively), a column without a name, a row
//! with more or fewer fields than the header and a quoted field still open at the end of the
//! file are errors naming the file, the line and the column; readers with a fixed set of
//! columns also reject unknown columns ([`CsvTable::check_columns`]). The `csv` crate on its
//! own silently accepts a file cut inside a quoted field (it ends the field at the end of the
//! file), so [`check_quotes`] scans for that first.

use std::collections::HashMap;
use thiserror::Error;

/// Errors while reading a table.
#[derive(Debug, Error)]
pub enum TableError {
    /// The `csv` crate could not read the text.
    #[error("{file}: {source}")]
    Csv {
        /// The file's name.
        file: String,
        /// The `csv` crate's error (carries the position).
        #[source]
        source: csv::Error,
    },
    /// A quoted field is still open at the end of the file ([`check_quotes`]).
    #[error("{file} line {line}, column {column}: the quoted field opened here is not closed before the end of the file (a cut or truncated file?)")]
    UnterminatedQuote {
        /// The file's name.
        file: String,
        /// Line (1-based) where the quote opens.
        line: u64,
        /// Field number (1-based) where the quote opens.
        column: usize,
    },
    /// A row with more or fewer fields than the header.
    #[error("{file} line {line}: {found} fields, the header (line {header_line}) has {expected}")]
    Ragged {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
        /// The header's line (1-based).
        header_line: u64,
    },
    /// Two header names equal ignoring ASCII case.
    #[error("{file} line {line}, column {second}: column '{column}' appears twice (columns {first} and {second})")]
    DuplicateColumn {
        /// The file's name.
        file: String,
        /// The header's line (1-based).
        line: u64,
        /// The repeated name.
        column: String,
        /// Column number (1-based) of its first occurrence.
        first: usize,
        /// Column number (1-based) of the repeat.
        second: usize,
    },
    /// A header field that is empty.
    #[error("{file} line {line}, column {column}: the header has no name for this column")]
    EmptyColumnName {
        /// The file's name.
        file: String,
        /// The header's line (1-based).
        line: u64,
        /// Column number (1-based).
        column: usize,
    },
    /// A column the reader does not know ([`CsvTable::check_columns`]).
    #[error("{file} line {line}, column {index}: unknown column '{column}'; allowed: {allowed}")]
    UnknownColumn {
        /// The file's name.
        file: String,
        /// The header's line (1-based).
        line: u64,
        /// Column number (1-based).
        index: usize,
        /// The unknown name.
        column: String,
        /// The allowed names, for the message.
        allowed: String,
    },
    /// A required column is absent.
    #[error("{file}: no column '{column}'")]
    MissingColumn {
        /// The file's name.
        file: String,
        /// The column asked for.
        column: String,
    },
    /// A cell that is empty, not a number, or not finite where a number is required.
    #[error("{file} line {line}, column '{column}': '{value}' is not a finite number")]
    BadNumber {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// The column's name.
        column: String,
        /// The cell's text.
        value: String,
    },
    /// A table with a different number of data rows than another of the same trial.
    #[error("{file}: {found} data rows, expected {expected}")]
    RowCount {
        /// The file's name.
        file: String,
        /// Rows in the reference table.
        expected: usize,
        /// Rows in this table.
        found: usize,
    },
    /// A cell that differs from the reference table's ([`CsvTable::check_same_column`]).
    #[error(transparent)]
    Mismatch(Box<CellMismatch>),
    /// A text cell outside a fixed set of values.
    #[error("{file} line {line}, column '{column}': unknown value '{value}' (allowed: {allowed})")]
    UnknownValue {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// The column's name.
        column: String,
        /// The cell's text.
        value: String,
        /// The allowed values, for the message.
        allowed: &'static str,
    },
}

/// A cell that differs from the same row of another table of the same trial (frame numbers,
/// times, events).
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[error("{file} line {line}, column '{column}': {found}, expected {expected} (as in {reference})")]
pub struct CellMismatch {
    /// The file's name.
    pub file: String,
    /// The row's line (1-based).
    pub line: u64,
    /// The column's name in this file.
    pub column: String,
    /// This file's cell.
    pub found: String,
    /// The reference file's cell in the same row.
    pub expected: String,
    /// The reference file's name.
    pub reference: String,
}

/// A CSV file read into named columns of text cells (header on the first line).
#[derive(Clone, Debug, PartialEq)]
pub struct CsvTable {
    file: String,
    headers: Vec<String>,
    /// Column index of each header (exact case).
    index: HashMap<String, usize>,
    columns: Vec<Vec<String>>,
    lines: Vec<u64>,
    header_line: u64,
}

/// Checks a header: every column named, no name twice (ignoring ASCII case); `line` is the
/// header's line in the file. Linear in the number of columns (a million-column header is read,
/// and refused or accepted, in well under a second).
pub fn check_header(file: &str, line: u64, headers: &[String]) -> Result<(), TableError> {
    let mut seen: HashMap<String, usize> = HashMap::with_capacity(headers.len());
    for (i, h) in headers.iter().enumerate() {
        if h.trim().is_empty() {
            return Err(TableError::EmptyColumnName {
                file: file.to_string(),
                line,
                column: i + 1,
            });
        }
        let key = h.trim().to_ascii_lowercase();
        if let Some(&j) = seen.get(&key) {
            return Err(TableError::DuplicateColumn {
                file: file.to_string(),
                line,
                column: h.clone(),
                first: j + 1,
                second: i + 1,
            });
        }
        seen.insert(key, i);
    }
    Ok(())
}

/// Line numbers (1-based) of records in a CSV text. The `csv` crate's own `Position::line`
/// counts a CRLF file's lines one short, and its byte offset of a record can point at the line
/// break, blank lines or comment lines before it; so the line is counted from the record's
/// first byte: the offset moved past line breaks and comment lines, then the line feeds before
/// it.
#[derive(Clone, Debug)]
pub struct LineIndex<'a> {
    bytes: &'a [u8],
    comment: Option<u8>,
    line_feeds: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    /// The index of `bytes`, read with the comment byte `comment` (if any).
    pub fn new(bytes: &'a [u8], comment: Option<u8>) -> Self {
        Self {
            bytes,
            comment,
            line_feeds: bytes
                .iter()
                .enumerate()
                .filter_map(|(i, &b)| (b == b'\n').then_some(i))
                .collect(),
        }
    }

    /// The line of a record (or error) at `position`; 0 where the reader gives none.
    pub fn line(&self, position: Option<&csv::Position>) -> u64 {
        let Some(p) = position else { return 0 };
        let mut at = usize::try_from(p.byte())
            .unwrap_or(usize::MAX)
            .min(self.bytes.len());
        loop {
            match self.bytes.get(at) {
                Some(b'\r' | b'\n') => at += 1,
                Some(&c) if Some(c) == self.comment => {
                    at = self.bytes[at..]
                        .iter()
                        .position(|&b| b == b'\n')
                        .map_or(self.bytes.len(), |k| at + k + 1);
                }
                _ => break,
            }
        }
        1 + self.line_feeds.partition_point(|&n| n < at) as u64
    }
}

/// Fails if a quoted field of the CSV `bytes` is still open at the end of the file, naming the
/// line and column (field number, 1-based) where it opens. Follows the `csv` crate's default
/// rules: a field is quoted when `"` is its first byte, `""` inside it is a literal quote, and
/// `comment` (if any) as the first byte of a record makes the line a comment.
pub fn check_quotes(
    file: &str,
    bytes: &[u8],
    delimiter: u8,
    comment: Option<u8>,
) -> Result<(), TableError> {
    let (mut line, mut field) = (1u64, 1usize);
    let (mut record_start, mut field_start) = (true, true);
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        if record_start && Some(b) == comment {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if field_start && b == b'"' {
            let (open_line, open_field) = (line, field);
            i += 1;
            loop {
                match bytes.get(i) {
                    None => {
                        return Err(TableError::UnterminatedQuote {
                            file: file.to_string(),
                            line: open_line,
                            column: open_field,
                        })
                    }
                    Some(b'"') if bytes.get(i + 1) == Some(&b'"') => i += 2,
                    Some(b'"') => {
                        i += 1;
                        break;
                    }
                    Some(b'\n') => {
                        line += 1;
                        i += 1;
                    }
                    Some(_) => i += 1,
                }
            }
            record_start = false;
            field_start = false;
            continue;
        }
        match b {
            b'\n' => {
                line += 1;
                field = 1;
                record_start = true;
                field_start = true;
            }
            b'\r' => {
                field = 1;
                record_start = true;
                field_start = true;
            }
            _ if b == delimiter => {
                field += 1;
                record_start = false;
                field_start = true;
            }
            _ => {
                record_start = false;
                field_start = false;
            }
        }
        i += 1;
    }
    Ok(())
}

impl CsvTable {
    /// Parses `text`; `file` names it in errors. Lines starting with `#` are comments. Every
    /// row must have as many fields as the header, header names must be present and unique
    /// (ignoring case), and no quoted field may be left open (see the module documentation).
    pub fn parse(file: impl Into<String>, text: &str) -> Result<Self, TableError> {
        let file = file.into();
        check_quotes(&file, text.as_bytes(), b',', Some(b'#'))?;
        let csv_err = |source| TableError::Csv {
            file: file.clone(),
            source,
        };
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .flexible(true)
            .from_reader(text.as_bytes());
        let header = reader.headers().map_err(csv_err)?.clone();
        // The csv crate reports the header at line 1 even after comment lines.
        let header_line = text
            .lines()
            .position(|l| !l.trim_end_matches('\r').is_empty() && !l.starts_with('#'))
            .map_or(1, |i| i as u64 + 1);
        let headers: Vec<String> = header.iter().map(str::to_string).collect();
        check_header(&file, header_line, &headers)?;
        let mut columns = vec![Vec::new(); headers.len()];
        let mut lines = Vec::new();
        let line_index = LineIndex::new(text.as_bytes(), Some(b'#'));
        for record in reader.records() {
            let record = record.map_err(csv_err)?;
            let line = line_index.line(record.position());
            if record.len() != headers.len() {
                return Err(TableError::Ragged {
                    file,
                    line,
                    found: record.len(),
                    expected: headers.len(),
                    header_line,
                });
            }
            lines.push(line);
            for (column, cell) in columns.iter_mut().zip(record.iter()) {
                column.push(cell.to_string());
            }
        }
        let index = headers
            .iter()
            .enumerate()
            .map(|(i, h)| (h.clone(), i))
            .collect();
        Ok(Self {
            file,
            headers,
            index,
            columns,
            lines,
            header_line,
        })
    }

    /// Rejects every column for which `known` is false, naming it and `allowed` (the allowed
    /// names, for the message).
    pub fn check_columns(
        &self,
        known: impl Fn(&str) -> bool,
        allowed: &str,
    ) -> Result<(), TableError> {
        match self.headers.iter().position(|h| !known(h)) {
            Some(i) => Err(TableError::UnknownColumn {
                file: self.file.clone(),
                line: self.header_line,
                index: i + 1,
                column: self.headers[i].clone(),
                allowed: allowed.to_string(),
            }),
            None => Ok(()),
        }
    }

    /// Parses an embedded file.
    pub fn from_bundled(csv: &crate::bundled::BundledCsv) -> Result<Self, TableError> {
        Self::parse(csv.name, csv.text)
    }

    /// The name given to [`CsvTable::parse`].
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The column names, in file order.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.lines.len()
    }

    /// True when the table has no data rows.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// The line in the file of every data row.
    pub fn lines(&self) -> &[u64] {
        &self.lines
    }

    /// Line in the file (1-based, header = line 1) of data row `row`.
    pub fn line(&self, row: usize) -> u64 {
        self.lines.get(row).copied().unwrap_or(0)
    }

    /// True when the header has `column` (exact case).
    pub fn has_column(&self, column: &str) -> bool {
        self.index.contains_key(column)
    }

    /// The text cells of `column`.
    pub fn text(&self, column: &str) -> Result<&[String], TableError> {
        self.index
            .get(column)
            .map(|&i| self.columns[i].as_slice())
            .ok_or_else(|| TableError::MissingColumn {
                file: self.file.clone(),
                column: column.to_string(),
            })
    }

    /// `column` as numbers; an empty or non-numeric cell is an error.
    pub fn numbers(&self, column: &str) -> Result<Vec<f64>, TableError> {
        self.optional_numbers(column)?
            .into_iter()
            .enumerate()
            .map(|(row, value)| value.ok_or_else(|| self.bad_number(row, column, "")))
            .collect()
    }

    /// `column` as numbers, an empty cell giving `None`.
    pub fn optional_numbers(&self, column: &str) -> Result<Vec<Option<f64>>, TableError> {
        self.text(column)?
            .iter()
            .enumerate()
            .map(|(row, cell)| {
                if cell.is_empty() {
                    return Ok(None);
                }
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    _ => Err(self.bad_number(row, column, cell)),
                }
            })
            .collect()
    }

    /// `column` as numbers times `scale` (a unit conversion).
    pub fn scaled_numbers(&self, column: &str, scale: f64) -> Result<Vec<f64>, TableError> {
        let mut v = self.numbers(column)?;
        v.iter_mut().for_each(|x| *x *= scale);
        Ok(v)
    }

    /// The error for a cell of `column` in data row `row` that is not a valid number.
    pub fn bad_number(&self, row: usize, column: &str, value: &str) -> TableError {
        TableError::BadNumber {
            file: self.file.clone(),
            line: self.line(row),
            column: column.to_string(),
            value: value.to_string(),
        }
    }

    /// Checks that `column` holds the same cells as `reference`'s `reference_column`, row for
    /// row (same frame numbers, times or events in every table of one trial).
    pub fn check_same_column(
        &self,
        column: &str,
        reference: &CsvTable,
        reference_column: &str,
    ) -> Result<(), TableError> {
        let mine = self.text(column)?;
        let theirs = reference.text(reference_column)?;
        if mine.len() != theirs.len() {
            return Err(TableError::RowCount {
                file: self.file.clone(),
                expected: theirs.len(),
                found: mine.len(),
            });
        }
        for (row, (a, b)) in mine.iter().zip(theirs).enumerate() {
            let same =
                a == b || matches!((a.parse::<f64>(), b.parse::<f64>()), (Ok(x), Ok(y)) if x == y);
            if !same {
                return Err(TableError::Mismatch(Box::new(CellMismatch {
                    file: self.file.clone(),
                    line: self.line(row),
                    column: column.to_string(),
                    found: a.clone(),
                    expected: b.clone(),
                    reference: reference.file.clone(),
                })));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_table_reports_bad_cells() {
        let t = CsvTable::parse("t.csv", "a,b\n1,x\n2,\n").unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.line(0), 2);
        match t.numbers("b") {
            Err(TableError::BadNumber { line, value, .. }) => {
                assert_eq!((line, value.as_str()), (2, "x"))
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            t.numbers("c"),
            Err(TableError::MissingColumn { .. })
        ));
        let e = CsvTable::parse("t.csv", "a,b\n1\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.csv line 2") && e.contains("1 fields"), "{e}");
        let t = CsvTable::parse("t.csv", "a\n1\n\n").unwrap();
        assert_eq!(t.optional_numbers("a").unwrap(), vec![Some(1.0)]);
    }

    #[test]
    fn duplicate_empty_and_unknown_columns_and_open_quotes_are_named() {
        let e = CsvTable::parse("t.csv", "# c\na,b,A\n1,2,3\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv line 2, column 3") && e.contains("twice"),
            "{e}"
        );
        let e = CsvTable::parse("t.csv", "a,,b\n1,2,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("column 2") && e.contains("no name"), "{e}");
        let e = CsvTable::parse("t.csv", "a,b\n1,\"x\n2,3\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("t.csv line 2, column 2") && e.contains("not closed"),
            "{e}"
        );
        // Escaped quotes, quoted delimiters and quoted line breaks are fine.
        let t = CsvTable::parse("t.csv", "a,b\n\"x,\"\"y\"\"\",\"1\n2\"\n").unwrap();
        assert_eq!(t.text("a").unwrap()[0], "x,\"y\"");
        let t = CsvTable::parse("t.csv", "a,b\n1,2\n3,4\n").unwrap();
        let e = t.check_columns(|c| c == "a", "a").unwrap_err().to_string();
        assert!(
            e.contains("column 2") && e.contains("unknown column 'b'"),
            "{e}"
        );
        assert!(check_quotes("f", b"#\"comment\na\n", b',', Some(b'#')).is_ok());
        assert!(check_quotes("f", b"a;\"b", b';', None).is_err());
    }
}

#[cfg(test)]
mod line_tests {
    use super::*;

    /// CRLF and LF files number their lines alike (the review of stop 25: the `csv` crate's
    /// own line numbers were one short in CRLF files).
    #[test]
    fn crlf_and_lf_files_number_lines_alike() {
        for (text, expected) in [
            ("a,b\n1,2\nx,3\n", [2, 3]),
            ("a,b\r\n1,2\r\nx,3\r\n", [2, 3]),
            ("# c\r\na,b\r\n1,2\r\n\r\nx,3\r\n", [3, 5]),
            ("# c\na,b\n1,2\n# d\n\nx,3\n", [3, 6]),
            ("# c\r\na,b\r\n1,2\r\n# d\r\n\r\nx,3", [3, 6]),
        ] {
            let t = CsvTable::parse("t.csv", text).unwrap();
            assert_eq!(t.lines(), expected, "{text:?}");
        }
    }
}
