//! Reader of user body-segment-parameter tables (CSV), e.g. tables for children, the elderly or
//! other populations, in the layout of the bundled `data/bsp/deleva1996_adjusted_zatsiorsky.csv`:
//!
//! ```text
//! segment,proximal_or_cranial_endpoint,distal_or_caudal_endpoint,sex,mass_fraction_of_body,com_from_origin_endpoint_frac,rg_sagittal_frac,rg_transverse_frac,rg_longitudinal_frac[,length_fraction_of_stature]
//! Thigh,HJC,KJC,M,0.1416,0.4095,0.3290,0.3290,0.1490
//! ```
//!
//! - `segment`: a segment name (`Thigh`, `UpperArm`, `upper_arm`, `Upper arm`, …, see
//!   [`exoforge_core::anthropometry::Segment`]), optionally followed by a variant number
//!   (`Head 2`) for an alternative endpoint definition; only variant-1 rows are used by
//!   [`exoforge_core::anthropometry::segment_parameters`].
//! - endpoints: non-empty names (the CoM is measured from the first one);
//! - `sex`: `M`, `F` or `any` (also `male`, `female`; case-insensitive);
//! - `mass_fraction_of_body` in (0, 1]; `com_from_origin_endpoint_frac` in [0, 1];
//! - radii of gyration as fractions of length, in [0, 1], or empty (unknown). `rg_sagittal` is
//!   about the antero-posterior axis, `rg_transverse` about the medio-lateral (flexion) axis;
//! - optional column `length_fraction_of_stature` in (0, 1] or empty: the stature rule of the
//!   segment's length. When the file has **no such column** (as the bundled de Leva file
//!   itself), a row whose segment, variant, endpoints and sex are those of a bundled table row
//!   (de Leva 1996, Dempster via Winter 2009) gets that row's stature rule, its source saying
//!   so ([`BUNDLED_RULE_NOTE`]); other rows need lengths given explicitly per subject. So the
//!   file that `--bsp-table` names as the layout loads and runs as is.
//!
//! Columns may come in any order; unknown columns are rejected (a misspelt optional column would
//! otherwise be ignored silently). Blank lines and lines starting with `#` are skipped. At most one
//! row per segment, variant and sex (an `any` row conflicts with an `M` or `F` row). Every error
//! names the file, the line, the column, the value and the allowed range; nothing panics.

use exoforge_core::anthropometry::{
    bundled_table_both_sexes, parse_segment_label, BspModel, BspTable, RowSex, SegmentRow,
    StatureLengthRule,
};
use std::path::Path;
use thiserror::Error;

/// Required columns, in the bundled file's order.
pub const REQUIRED_COLUMNS: [&str; 9] = [
    "segment",
    "proximal_or_cranial_endpoint",
    "distal_or_caudal_endpoint",
    "sex",
    "mass_fraction_of_body",
    "com_from_origin_endpoint_frac",
    "rg_sagittal_frac",
    "rg_transverse_frac",
    "rg_longitudinal_frac",
];
/// Optional column: segment length / stature.
pub const LENGTH_COLUMN: &str = "length_fraction_of_stature";
/// Appended to the source of a stature rule taken from a bundled table.
pub const BUNDLED_RULE_NOTE: &str =
    "taken from the bundled table row with the same segment, variant, endpoints and sex, because the file has no length_fraction_of_stature column";

const SEGMENT_ALLOWED: &str = "a segment name (head, trunk, upper_trunk, middle_trunk, \
     lower_trunk, torso, pelvis, upper_arm, forearm, hand, thigh, shank, foot; also CamelCase or \
     spaced), optionally followed by a variant number 1-255 (\"Head 2\")";

/// Error reading a BSP table.
#[derive(Debug, Error)]
pub enum BspTableError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The `csv` crate could not read a record (e.g. a row of the wrong length).
    #[error("{file}: line {line}: {message}")]
    Csv {
        /// The file's name.
        file: String,
        /// Line (1-based) of the record.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A column of [`REQUIRED_COLUMNS`] is absent from the header.
    #[error(
        "{file}: line {line}: missing column '{column}' (the header has: {found}); required \
         columns: {}", REQUIRED_COLUMNS.join(", ")
    )]
    MissingColumn {
        /// The file's name.
        file: String,
        /// The header's line (1-based).
        line: u64,
        /// The absent column.
        column: &'static str,
        /// The header's columns, comma-separated.
        found: String,
    },
    /// A header name that is neither required nor [`LENGTH_COLUMN`].
    #[error(
        "{file}: line {line}, column {column_index}: unknown column '{column}': allowed columns \
         are {}, and optionally {LENGTH_COLUMN}", REQUIRED_COLUMNS.join(", ")
    )]
    UnknownColumn {
        /// The file's name.
        file: String,
        /// The header's line (1-based).
        line: u64,
        /// Column number (1-based).
        column_index: usize,
        /// The unknown name.
        column: String,
    },
    /// A header name given twice.
    #[error("{file}: line {line}: column '{column}' appears twice (columns {first} and {second})")]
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
    /// A cell outside its column's allowed values or range.
    #[error(
        "{file}: line {line}, column {column_index} ({column}): value '{value}' is invalid: \
         allowed {allowed}"
    )]
    InvalidValue {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// Column number (1-based).
        column_index: usize,
        /// The column's name.
        column: &'static str,
        /// The cell's text.
        value: String,
        /// The allowed values or range.
        allowed: String,
    },
    /// A second row for the same segment, variant and overlapping sex.
    #[error(
        "{file}: line {line}: row '{label}' (sex {sex}) duplicates the row on line {first_line} \
         (at most one row per segment, variant and sex; 'any' overlaps M and F)"
    )]
    DuplicateRow {
        /// The file's name.
        file: String,
        /// The duplicate row's line (1-based).
        line: u64,
        /// Line of the row it duplicates.
        first_line: u64,
        /// The duplicate row's segment label as written.
        label: String,
        /// The duplicate row's sex.
        sex: RowSex,
    },
    /// The file has no header line (empty or only comments).
    #[error("{file}: no header line")]
    NoHeader {
        /// The file's name.
        file: String,
    },
    /// An unterminated quoted field ([`crate::csv_table::check_quotes`]).
    #[error(transparent)]
    Table(#[from] crate::csv_table::TableError),
    /// A header but no data rows.
    #[error("{file}: no data rows after the header")]
    NoRows {
        /// The file's name.
        file: String,
    },
}

/// Read a BSP table from a CSV file. The table's name is the file stem, its source the path.
pub fn read_bsp_table(path: impl AsRef<Path>) -> Result<BspTable, BspTableError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = crate::input::read_text(path)?;
    let mut table = parse_bsp_table(&text, &file)?;
    if let Some(stem) = path.file_stem() {
        table.name = stem.to_string_lossy().into_owned();
    }
    Ok(table)
}

/// Parse a BSP table from CSV text; `file` names it in errors (and is the table's name and
/// source).
pub fn parse_bsp_table(text: &str, file: &str) -> Result<BspTable, BspTableError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    crate::csv_table::check_quotes(file, text.as_bytes(), b',', Some(b'#'))?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(false)
        .from_reader(text.as_bytes());

    let lines = crate::csv_table::LineIndex::new(text.as_bytes(), Some(b'#'));
    let line_of = |r: &csv::StringRecord| lines.line(r.position());
    let reader_error = |e: csv::Error| csv_error(file, lines.line(e.position()), e);
    let mut records = reader.records();
    let header = match records.next() {
        None => {
            return Err(BspTableError::NoHeader {
                file: file.to_string(),
            })
        }
        Some(r) => r.map_err(reader_error)?,
    };
    let header_line = line_of(&header);
    let columns = Columns::from_header(&header, header_line, file)?;

    let mut rows: Vec<SegmentRow> = Vec::new();
    let mut row_lines: Vec<u64> = Vec::new();
    for record in records {
        let record = record.map_err(reader_error)?;
        let line = line_of(&record);
        let row = parse_row(&record, line, &columns, file)?;
        if let Some(i) = rows.iter().position(|o| {
            o.segment == row.segment
                && o.variant == row.variant
                && (o.sex == row.sex || o.sex == RowSex::Any || row.sex == RowSex::Any)
        }) {
            return Err(BspTableError::DuplicateRow {
                file: file.to_string(),
                line,
                first_line: row_lines[i],
                label: row.label,
                sex: row.sex,
            });
        }
        rows.push(row);
        row_lines.push(line);
    }
    if rows.is_empty() {
        return Err(BspTableError::NoRows {
            file: file.to_string(),
        });
    }
    if columns.length.is_none() {
        fill_bundled_length_rules(&mut rows);
    }
    Ok(BspTable {
        name: file.to_string(),
        source: file.to_string(),
        rows,
    })
}

/// Gives every row without a stature rule the rule of the bundled row with the same segment,
/// variant, endpoints and sex, if there is one.
fn fill_bundled_length_rules(rows: &mut [SegmentRow]) {
    let bundled: Vec<SegmentRow> = [BspModel::DeLeva1996, BspModel::DempsterWinter2009]
        .into_iter()
        .flat_map(|m| bundled_table_both_sexes(m).rows)
        .collect();
    for row in rows.iter_mut().filter(|r| r.stature_length.is_none()) {
        let same = bundled.iter().find(|b| {
            b.segment == row.segment
                && b.variant == row.variant
                && b.sex == row.sex
                && b.proximal_endpoint
                    .eq_ignore_ascii_case(&row.proximal_endpoint)
                && b.distal_endpoint.eq_ignore_ascii_case(&row.distal_endpoint)
        });
        if let Some(rule) = same.and_then(|b| b.stature_length.as_ref()) {
            row.stature_length = Some(StatureLengthRule {
                fraction_of_stature: rule.fraction_of_stature,
                source: format!("{} ({BUNDLED_RULE_NOTE})", rule.source),
            });
        }
    }
}

/// The reader's error `e` at `line` of `file`.
fn csv_error(file: &str, line: u64, e: csv::Error) -> BspTableError {
    let message = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("the row has {len} fields, the header has {expected_len}"),
        csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 in field {}", err.field() + 1),
        _ => e.to_string(),
    };
    BspTableError::Csv {
        file: file.to_string(),
        line,
        message,
    }
}

/// Index of each known column in the file.
struct Columns {
    required: [usize; 9],
    length: Option<usize>,
}

impl Columns {
    fn from_header(
        header: &csv::StringRecord,
        line: u64,
        file: &str,
    ) -> Result<Columns, BspTableError> {
        let names: Vec<String> = header.iter().map(|h| h.to_ascii_lowercase()).collect();
        for (i, name) in names.iter().enumerate() {
            if !REQUIRED_COLUMNS.contains(&name.as_str()) && name != LENGTH_COLUMN {
                return Err(BspTableError::UnknownColumn {
                    file: file.to_string(),
                    line,
                    column_index: i + 1,
                    column: header[i].to_string(),
                });
            }
            if let Some(first) = names[..i].iter().position(|n| n == name) {
                return Err(BspTableError::DuplicateColumn {
                    file: file.to_string(),
                    line,
                    column: header[i].to_string(),
                    first: first + 1,
                    second: i + 1,
                });
            }
        }
        let find = |c: &str| names.iter().position(|n| n == c);
        let mut required = [0usize; 9];
        for (slot, column) in required.iter_mut().zip(REQUIRED_COLUMNS) {
            *slot = find(column).ok_or_else(|| BspTableError::MissingColumn {
                file: file.to_string(),
                line,
                column,
                found: header.iter().collect::<Vec<_>>().join(", "),
            })?;
        }
        Ok(Columns {
            required,
            length: find(LENGTH_COLUMN),
        })
    }
}

/// One cell with its position, for error messages.
struct Cell<'a> {
    file: &'a str,
    line: u64,
    index: usize,
    column: &'static str,
    value: &'a str,
}

impl Cell<'_> {
    fn invalid(&self, allowed: &str) -> BspTableError {
        BspTableError::InvalidValue {
            file: self.file.to_string(),
            line: self.line,
            column_index: self.index + 1,
            column: self.column,
            value: self.value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    fn text(&self, allowed: &str) -> Result<String, BspTableError> {
        if self.value.is_empty() {
            Err(self.invalid(allowed))
        } else {
            Ok(self.value.to_string())
        }
    }

    /// A number in the range; `lower_open` excludes 0.
    fn number(&self, lower_open: bool) -> Result<f64, BspTableError> {
        let allowed = if lower_open {
            "a number in (0, 1]"
        } else {
            "a number in [0, 1]"
        };
        let v: f64 = self.value.parse().map_err(|_| self.invalid(allowed))?;
        let ok = v.is_finite() && v <= 1.0 && if lower_open { v > 0.0 } else { v >= 0.0 };
        if ok {
            Ok(v)
        } else {
            Err(self.invalid(allowed))
        }
    }

    fn optional_number(&self, lower_open: bool) -> Result<Option<f64>, BspTableError> {
        if self.value.is_empty() {
            return Ok(None);
        }
        self.number(lower_open).map(Some).map_err(|e| match e {
            BspTableError::InvalidValue { .. } => self.invalid(if lower_open {
                "empty or a number in (0, 1]"
            } else {
                "empty or a number in [0, 1]"
            }),
            other => other,
        })
    }
}

fn parse_row(
    record: &csv::StringRecord,
    line: u64,
    columns: &Columns,
    file: &str,
) -> Result<SegmentRow, BspTableError> {
    let cell = |k: usize| {
        let index = columns.required[k];
        Cell {
            file,
            line,
            index,
            column: REQUIRED_COLUMNS[k],
            value: record.get(index).unwrap_or(""),
        }
    };

    let segment_cell = cell(0);
    let label = segment_cell.text(SEGMENT_ALLOWED)?;
    let (segment, variant) =
        parse_segment_label(&label).map_err(|_| segment_cell.invalid(SEGMENT_ALLOWED))?;
    let proximal_endpoint = cell(1).text("a non-empty endpoint name")?;
    let distal_endpoint = cell(2).text("a non-empty endpoint name")?;
    let sex_cell = cell(3);
    let sex: RowSex = sex_cell
        .value
        .parse()
        .map_err(|_| sex_cell.invalid("M, F or any (also male, female)"))?;
    let mass_fraction_of_body = cell(4).number(true)?;
    let com_fraction_from_proximal = cell(5).number(false)?;
    let rg_ap_fraction = cell(6).optional_number(false)?;
    let rg_ml_fraction = cell(7).optional_number(false)?;
    let rg_long_fraction = cell(8).optional_number(false)?;
    let stature_length = match columns.length {
        None => None,
        Some(index) => {
            let c = Cell {
                file,
                line,
                index,
                column: LENGTH_COLUMN,
                value: record.get(index).unwrap_or(""),
            };
            c.optional_number(true)?.map(|f| StatureLengthRule {
                fraction_of_stature: f,
                source: format!("{file} line {line}: {LENGTH_COLUMN} = {}", c.value),
            })
        }
    };
    Ok(SegmentRow {
        segment,
        variant,
        label,
        proximal_endpoint,
        distal_endpoint,
        sex,
        mass_fraction_of_body,
        com_fraction_from_proximal,
        rg_ap_fraction,
        rg_ml_fraction,
        rg_long_fraction,
        stature_length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use exoforge_core::anthropometry::{
        bundled_table, bundled_table_both_sexes, segment_parameters, BspModel, Segment, Sex,
        SubjectInput, DEMPSTER_WINTER_2009_ROWS, DE_LEVA_1996_ROWS,
    };

    const DE_LEVA_CSV: &str = include_str!("../../../data/bsp/deleva1996_adjusted_zatsiorsky.csv");
    const DEMPSTER_CSV: &str = include_str!("../../../data/bsp/dempster_winter2009_table4_1.csv");
    const HEADER: &str = "segment,proximal_or_cranial_endpoint,distal_or_caudal_endpoint,sex,\
        mass_fraction_of_body,com_from_origin_endpoint_frac,rg_sagittal_frac,rg_transverse_frac,\
        rg_longitudinal_frac";

    /// A made-up sexless table whose whole-body set sums to 1 (not real data).
    fn user_table() -> String {
        format!(
            "# made-up test table\n{HEADER},length_fraction_of_stature\n\
             Head,VERT,C7,any,0.08,0.5,0.3,0.3,0.3,0.15\n\
             Trunk,SUPR,MIDH,any,0.46,0.45,0.35,0.33,0.17,0.30\n\
             \n\
             UpperArm,SJC,EJC,any,0.025,0.57,0.28,0.27,0.15,0.17\n\
             Forearm,EJC,WJC,any,0.015,0.45,0.27,0.26,0.11,0.15\n\
             Hand,WJC,MET3,any,0.005,0.75,0.55,0.48,0.35,0.05\n\
             Thigh,HJC,KJC,any,0.12,0.41,0.33,0.33,0.15,0.24\n\
             Shank,KJC,AJC,any,0.05,0.44,0.25,0.25,,0.25\n\
             Foot,HEEL,TTIP,any,0.015,0.44,0.26,0.25,0.12,\n"
        )
    }

    fn err(text: &str) -> String {
        parse_bsp_table(text, "user.csv").unwrap_err().to_string()
    }

    fn one_row(row: &str) -> String {
        format!("{HEADER}\n{row}\n")
    }

    #[test]
    fn bsp_bundled_de_leva_csv_equals_core_table() {
        let mut parsed =
            parse_bsp_table(DE_LEVA_CSV, "deleva1996_adjusted_zatsiorsky.csv").unwrap();
        let bundled = bundled_table_both_sexes(BspModel::DeLeva1996);
        // The file has no length column: the bundled stature rules are filled in, labelled.
        for (p, b) in parsed.rows.iter().zip(&bundled.rows) {
            match (&p.stature_length, &b.stature_length) {
                (Some(p), Some(b)) => {
                    assert_eq!(p.fraction_of_stature, b.fraction_of_stature);
                    assert!(
                        p.source.starts_with(&b.source) && p.source.contains(BUNDLED_RULE_NOTE)
                    );
                }
                (None, None) => {}
                other => panic!("{}: {other:?}", p.label),
            }
        }
        for r in &mut parsed.rows {
            r.stature_length = None;
        }
        let core: Vec<SegmentRow> = DE_LEVA_1996_ROWS.iter().map(SegmentRow::from).collect();
        assert_eq!(parsed.rows.len(), 46);
        assert_eq!(parsed.rows, core);
    }

    #[test]
    fn bsp_bundled_dempster_csv_matches_core_table() {
        let mut reader = csv::Reader::from_reader(DEMPSTER_CSV.as_bytes());
        let headers = reader.headers().unwrap().clone();
        let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
        let (seg, mass, com, rg) = (
            col("segment"),
            col("mass_fraction_of_body"),
            col("com_from_proximal_frac"),
            col("rg_about_com_frac"),
        );
        let records: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
        for row in DEMPSTER_WINTER_2009_ROWS {
            let rec = records
                .iter()
                .find(|r| r[seg] == *row.label)
                .unwrap_or_else(|| panic!("{} not in the CSV", row.label));
            assert_eq!(rec[mass].parse::<f64>().unwrap(), row.mass_fraction_of_body);
            assert_eq!(
                rec[com].parse::<f64>().unwrap(),
                row.com_fraction_from_proximal
            );
            let rg_csv = (!rec[rg].is_empty()).then(|| rec[rg].parse::<f64>().unwrap());
            assert_eq!(rg_csv, row.rg_ml_fraction, "{}", row.label);
            assert_eq!(row.rg_ap_fraction, row.rg_ml_fraction);
        }
    }

    #[test]
    fn bsp_parsed_de_leva_gives_bundled_results_with_explicit_lengths() {
        let parsed = parse_bsp_table(DE_LEVA_CSV, "deleva.csv").unwrap();
        let bundled = bundled_table(BspModel::DeLeva1996, Sex::Female);
        let from_bundled =
            segment_parameters(&bundled, &SubjectInput::new(Sex::Female, 1.65, 60.0)).unwrap();
        // Without a length column the CSV needs every length explicitly.
        let mut input = SubjectInput::new(Sex::Female, 1.65, 60.0);
        for s in &from_bundled.segments {
            input = input.with_length_m(s.segment, s.length_m);
        }
        let from_csv = segment_parameters(&parsed, &input).unwrap();
        for (a, b) in from_csv.segments.iter().zip(&from_bundled.segments) {
            assert_eq!(a.mass_kg, b.mass_kg);
            assert_eq!(a.inertia_ml_kgm2, b.inertia_ml_kgm2);
            assert_eq!(a.com_from_proximal_m, b.com_from_proximal_m);
        }
        assert_eq!(
            from_csv.mass_renormalisation_factor,
            from_bundled.mass_renormalisation_factor
        );
    }

    #[test]
    fn bsp_good_user_table() {
        let t = parse_bsp_table(&user_table(), "children.csv").unwrap();
        assert_eq!(t.name, "children.csv");
        assert_eq!(t.rows.len(), 8);
        let shank = &t.rows[6];
        assert_eq!(shank.segment, Segment::Shank);
        assert_eq!(shank.sex, RowSex::Any);
        assert_eq!(shank.rg_long_fraction, None);
        let rule = shank.stature_length.as_ref().unwrap();
        assert_eq!(rule.fraction_of_stature, 0.25);
        assert!(
            rule.source.contains("children.csv line 10"),
            "{}",
            rule.source
        );
        assert_eq!(t.rows[7].stature_length, None);

        let input = SubjectInput::new(Sex::Female, 1.20, 23.0).with_length_m(Segment::Foot, 0.18);
        let p = segment_parameters(&t, &input).unwrap();
        assert!((p.mass_fraction_sum - 1.0).abs() < 1e-12);
        assert!((p.total_mass_kg() - 23.0).abs() < 1e-9);
        let thigh = p.segment(Segment::Thigh).unwrap();
        assert!((thigh.length_m - 0.24 * 1.20).abs() < 1e-12);
        assert!((thigh.mass_kg - 0.12 * 23.0).abs() < 1e-12);
        assert_eq!(p.segment(Segment::Shank).unwrap().inertia_long_kgm2, None);
    }

    #[test]
    fn bsp_columns_in_any_order_and_case() {
        let text = "SEX,segment,mass_fraction_of_body,com_from_origin_endpoint_frac,\
            proximal_or_cranial_endpoint,distal_or_caudal_endpoint,rg_sagittal_frac,\
            rg_transverse_frac,rg_longitudinal_frac\nF,Thigh,0.1478,0.3612,HJC,KJC,0.369,0.364,0.162\n";
        let t = parse_bsp_table(text, "x.csv").unwrap();
        assert_eq!(t.rows[0].sex, RowSex::Female);
        assert_eq!(t.rows[0].mass_fraction_of_body, 0.1478);
        assert_eq!(t.rows[0].proximal_endpoint, "HJC");
    }

    #[test]
    fn bsp_missing_column() {
        let text = HEADER.replace(",rg_transverse_frac", "") + "\n";
        let msg = err(&text);
        assert!(
            msg.contains("user.csv: line 1") && msg.contains("missing column 'rg_transverse_frac'"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_unknown_and_duplicate_column() {
        let msg = err(&format!("{HEADER},length_fraction_of_statue\n"));
        assert!(
            msg.contains("line 1, column 10")
                && msg.contains("unknown column 'length_fraction_of_statue'"),
            "{msg}"
        );
        let msg = err(&format!("{HEADER},sex\n"));
        assert!(
            msg.contains("'sex' appears twice (columns 4 and 10)"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_non_numeric_value() {
        let msg = err(&one_row("Thigh,HJC,KJC,M,0.14x,0.4095,0.329,0.329,0.149"));
        assert!(
            msg.contains("user.csv: line 2, column 5 (mass_fraction_of_body)")
                && msg.contains("value '0.14x'")
                && msg.contains("allowed a number in (0, 1]"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_out_of_range_values() {
        let cases = [
            (
                "Thigh,HJC,KJC,M,0,0.4095,0.329,0.329,0.149",
                "column 5 (mass_fraction_of_body): value '0'",
                "(0, 1]",
            ),
            (
                "Thigh,HJC,KJC,M,1.2,0.4095,0.329,0.329,0.149",
                "column 5 (mass_fraction_of_body): value '1.2'",
                "(0, 1]",
            ),
            (
                "Thigh,HJC,KJC,M,0.14,1.2,0.329,0.329,0.149",
                "column 6 (com_from_origin_endpoint_frac): value '1.2'",
                "[0, 1]",
            ),
            (
                "Thigh,HJC,KJC,M,0.14,0.4,-0.1,0.329,0.149",
                "column 7 (rg_sagittal_frac): value '-0.1'",
                "empty or a number in [0, 1]",
            ),
            (
                "Thigh,HJC,KJC,M,0.14,0.4,0.3,NaN,0.149",
                "column 8 (rg_transverse_frac): value 'NaN'",
                "empty or a number in [0, 1]",
            ),
            (
                "Thigh,HJC,KJC,M,0.14,0.4,0.3,0.3,inf",
                "column 9 (rg_longitudinal_frac): value 'inf'",
                "empty or a number in [0, 1]",
            ),
        ];
        for (row, expected, range) in cases {
            let msg = err(&one_row(row));
            assert!(
                msg.contains("line 2") && msg.contains(expected) && msg.contains(range),
                "{msg}"
            );
        }
        let msg = err(&format!(
            "{HEADER},{LENGTH_COLUMN}\nThigh,HJC,KJC,M,0.14,0.4,0.3,0.3,0.1,1.5\n"
        ));
        assert!(
            msg.contains("column 10 (length_fraction_of_stature): value '1.5'")
                && msg.contains("(0, 1]"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_unknown_sex_and_segment() {
        let msg = err(&one_row("Thigh,HJC,KJC,X,0.14,0.4095,0.329,0.329,0.149"));
        assert!(
            msg.contains("line 2, column 4 (sex): value 'X'") && msg.contains("M, F or any"),
            "{msg}"
        );
        let msg = err(&one_row("Knee,HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149"));
        assert!(
            msg.contains("line 2, column 1 (segment): value 'Knee'") && msg.contains("upper_arm"),
            "{msg}"
        );
        let msg = err(&one_row(",HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149"));
        assert!(msg.contains("column 1 (segment): value ''"), "{msg}");
        let msg = err(&one_row("Thigh,,KJC,M,0.14,0.4095,0.329,0.329,0.149"));
        assert!(
            msg.contains("column 2 (proximal_or_cranial_endpoint)") && msg.contains("non-empty"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_wrong_field_count_names_line() {
        let text = format!(
            "{HEADER}\nThigh,HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149\nShank,KJC,AJC,M,0.04\n"
        );
        let msg = err(&text);
        assert!(
            msg.contains("user.csv: line 3") && msg.contains("5 fields") && msg.contains("9"),
            "{msg}"
        );
    }

    #[test]
    fn bsp_duplicate_rows() {
        let text = format!(
            "{HEADER}\nThigh,HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149\n\
             Thigh,HJC,KJC,any,0.14,0.4095,0.329,0.329,0.149\n"
        );
        let msg = err(&text);
        assert!(msg.contains("line 3") && msg.contains("line 2"), "{msg}");
        // Same segment, different sexes or variants: fine.
        let text = format!(
            "{HEADER}\nThigh,HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149\n\
             Thigh,HJC,KJC,F,0.14,0.4095,0.329,0.329,0.149\n\
             Thigh 2,HJC,KJC,M,0.14,0.4095,0.329,0.329,0.149\n"
        );
        assert_eq!(parse_bsp_table(&text, "x").unwrap().rows.len(), 3);
    }

    #[test]
    fn bsp_empty_files() {
        assert!(err("").contains("no header"));
        assert!(err(&format!("{HEADER}\n")).contains("no data rows"));
    }

    #[test]
    fn bsp_read_file_and_missing_file() {
        let dir = std::env::temp_dir().join(format!("exoforge-bsp-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("children_table.csv");
        std::fs::write(&path, user_table()).unwrap();
        let t = read_bsp_table(&path).unwrap();
        assert_eq!(t.name, "children_table");
        assert_eq!(t.source, path.display().to_string());
        std::fs::remove_dir_all(&dir).unwrap();

        let missing = dir.join("nope.csv");
        let msg = read_bsp_table(&missing).unwrap_err().to_string();
        assert!(
            msg.contains("nope.csv") && msg.contains("cannot read"),
            "{msg}"
        );
    }

    #[test]
    fn the_layout_file_named_by_the_help_runs_as_is() {
        // Issue 17 item 10: the file `--bsp-table`'s help names as the layout failed with
        // "segment head has no length rule"; now it gives the bundled de Leva parameters.
        let table = parse_bsp_table(DE_LEVA_CSV, "deleva1996_adjusted_zatsiorsky.csv").unwrap();
        for sex in [Sex::Male, Sex::Female] {
            let input = SubjectInput::new(sex, 1.75, 70.0);
            let from_file = segment_parameters(&table, &input).unwrap();
            let bundled =
                segment_parameters(&bundled_table(BspModel::DeLeva1996, sex), &input).unwrap();
            assert_eq!(from_file.segments.len(), bundled.segments.len());
            for (a, b) in from_file.segments.iter().zip(&bundled.segments) {
                assert!(
                    (a.length_m - b.length_m).abs() < 1e-12
                        && (a.mass_kg - b.mass_kg).abs() < 1e-12
                );
            }
        }
        // A row the bundled tables do not have keeps no rule (lengths must be given), and a
        // file with the column keeps its own values.
        let t = parse_bsp_table(&one_row("Thigh,GTR,KJC,M,0.1,0.4,0.3,0.3,0.1"), "u.csv").unwrap();
        assert!(t.rows[0].stature_length.is_none());
        let t = parse_bsp_table(
            &format!("{HEADER},{LENGTH_COLUMN}\nThigh,HJC,KJC,M,0.1,0.4,0.3,0.3,0.1,\n"),
            "u.csv",
        )
        .unwrap();
        assert!(t.rows[0].stature_length.is_none());
        // A cut quoted field is an error naming the line and column.
        let e = err(&format!(
            "{HEADER}\nThigh,HJC,KJC,M,0.1,0.4,0.3,0.3,\"0.1\n"
        ));
        assert!(
            e.contains("user.csv line 2, column 9") && e.contains("not closed"),
            "{e}"
        );
    }
}
