//! OpenSim storage files (`.mot`, `.sto`): reader and writer, coordinates mapped to Exoforge
//! channels, ground reactions assigned to the feet by an ExternalLoads XML (or, for files
//! without one, by `R_`/`L_` column prefixes). Mapping table and signs: `docs/motion_signal.md`.
//!
//! **Format read** ([`Storage::parse`]). A header, a line `endheader`, a line of column labels
//! (tab-separated; whitespace-separated when the line has no tab), then one row of numbers per
//! line (tabs or spaces). Header lines:
//! * version 1 (OpenSim 3 `Storage`): the first line is the name (`Coordinates`, a file name),
//!   then `version=1`, `nRows=…`, `nColumns=…`, `inDegrees=yes|no` and free text;
//! * version 2/3 (OpenSim 4 `STOFileAdapter`): `key=value` lines only, e.g. `inDegrees=yes`,
//!   `DataType=double`, `version=3`, `OpenSimVersion=4.5`;
//! * the older `name …`, `datacolumns N`, `datarows N`, `range t0 t1` lines (`range` is not
//!   checked).
//!
//! Checked, each error naming the file and line (and the column for a cell): `inDegrees` is
//! `yes` or `no` (any other value is an unknown unit); `DataType` is `double`; labels are
//! unique and the first is `time`; every row has one number per label; every number is finite
//! (`nan`, `inf` are errors); time strictly increases.
//!
//! **Lenient where OpenSim is** (opensim-core 4.x: `STOFileAdapter`/`DelimFileAdapter` keep
//! `nRows`, `nColumns` and `range` as metadata and read every row up to the end of the data;
//! the version-1 `Storage` reader only logs "Inconsistent headers" for a wrong `nColumns`): a
//! header count (`nRows`/`datarows`, `nColumns`/`datacolumns`) or a `range` that disagrees
//! with the data is accepted with a warning in [`Storage::warnings`] naming the file, the line
//! and both values; the data rows present are read. What OpenSim refuses stays an error: a row
//! whose length differs from the labels (`RowLengthMismatch`), a first label other than
//! `time`, a `DataType` other than `double`, a cell that is not a number. Other `key=value` lines are kept in [`Storage::metadata`], other text
//! lines in [`Storage::comments`]; blank lines are skipped. Line ends may be `\n` or `\r\n`.
//!
//! **Lab frame.** OpenSim's ground frame is x forward, y up, z to the right: the same as
//! Exoforge's lab frame, so positions, forces and centres of pressure are copied unchanged.

use crate::number::compact;
use exoforge_core::motion::cycle::{resample, Interpolation};
use exoforge_core::motion::events::EventDetector;
use exoforge_core::motion::{GroundReactionTrack, Motion, Side};
use std::collections::BTreeMap;
use std::path::Path;
use thiserror::Error;

/// Errors of the OpenSim readers and writer; each names the file, and the line (1-based) and
/// column (1-based, with its label) where there is one.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum OpenSimError {
    /// A bad header or XML line (unknown unit, unsupported data type, malformed element, …).
    #[error("{file} line {line}: {message}")]
    Line {
        /// The file's name.
        file: String,
        /// The line (1-based).
        line: u64,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A data cell that is not a finite number, a time not after the previous one, or an angle
    /// beyond ±[`MAX_ANGLE_DEG`].
    #[error("{file} line {line}, column {column} '{label}': '{value}' {problem}")]
    Cell {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// Column number (1-based).
        column: usize,
        /// The column's label.
        label: String,
        /// The cell's text.
        value: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A problem with the file as a whole (first column not `time`, no data, a force that
    /// cannot be assigned to a foot, …).
    #[error("{file}: {message}")]
    File {
        /// The file's name.
        file: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// The file could not be read ([`crate::input`]); the message names it.
    #[error("{0}")]
    Input(String),
}

fn read_input(path: &Path) -> Result<String, OpenSimError> {
    crate::input::read_text(path).map_err(|e| OpenSimError::Input(e.to_string()))
}

fn line_error(file: &str, line: u64, message: impl Into<String>) -> OpenSimError {
    OpenSimError::Line {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

fn file_error(file: &str, message: impl Into<String>) -> OpenSimError {
    OpenSimError::File {
        file: file.to_string(),
        message: message.into(),
    }
}

/// An OpenSim storage table: header and named columns, the first being `time`.
///
/// Equality compares the content (name, metadata, comments, `inDegrees`, labels, values), not
/// the file name or the line numbers.
#[derive(Clone, Debug)]
pub struct Storage {
    /// The file name used in errors.
    pub file: String,
    /// The first header line when it is a name (version-1 files), or the `name …` line.
    pub name: Option<String>,
    /// `key=value` header lines other than `nRows`, `nColumns`, `inDegrees`, in file order
    /// (e.g. `version=1`, `DataType=double`, `OpenSimVersion=4.5`).
    pub metadata: Vec<(String, String)>,
    /// Other non-blank header lines, in order.
    pub comments: Vec<String>,
    /// `inDegrees=yes` → `Some(true)`, `no` → `Some(false)`, absent → `None`.
    pub in_degrees: Option<bool>,
    /// Column labels; `labels[0]` is `time`.
    pub labels: Vec<String>,
    /// One vector per label, all as long as the time column.
    pub columns: Vec<Vec<f64>>,
    /// What was accepted although the header disagrees with the data (see the module
    /// documentation), each naming the file and line. Not part of equality.
    pub warnings: Vec<String>,
    lines: Vec<u64>,
}

impl PartialEq for Storage {
    fn eq(&self, other: &Self) -> bool {
        (
            &self.name,
            &self.metadata,
            &self.comments,
            self.in_degrees,
            &self.labels,
            &self.columns,
        ) == (
            &other.name,
            &other.metadata,
            &other.comments,
            other.in_degrees,
            &other.labels,
            &other.columns,
        )
    }
}

/// Header keywords of the oldest storage files (`name`, `datacolumns`, `datarows`, `range`).
const LEGACY_KEYS: [&str; 4] = ["name", "datacolumns", "datarows", "range"];

fn legacy(line: &str) -> Option<(&str, &str)> {
    let (key, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    LEGACY_KEYS.contains(&key).then(|| (key, rest.trim()))
}

impl Storage {
    /// A storage from columns (e.g. to write one); `file` names it in errors. Checks that the
    /// first label is `time`, the columns match the labels and have equal lengths, values are
    /// finite and time strictly increases. The metadata is `version=1`.
    pub fn from_columns(
        file: impl Into<String>,
        name: Option<String>,
        labels: Vec<String>,
        columns: Vec<Vec<f64>>,
        in_degrees: Option<bool>,
    ) -> Result<Self, OpenSimError> {
        let file = file.into();
        if labels.len() != columns.len() {
            return Err(file_error(
                &file,
                format!("{} labels for {} columns", labels.len(), columns.len()),
            ));
        }
        if labels.first().map(String::as_str) != Some("time") {
            return Err(file_error(&file, "the first column must be 'time'"));
        }
        let rows = columns[0].len();
        for (label, column) in labels.iter().zip(&columns) {
            if column.len() != rows {
                return Err(file_error(
                    &file,
                    format!(
                        "column '{label}' has {} values, 'time' {rows}",
                        column.len()
                    ),
                ));
            }
            if let Some(i) = column.iter().position(|v| !v.is_finite()) {
                return Err(file_error(
                    &file,
                    format!(
                        "column '{label}' row {} is {}: values must be finite",
                        i + 1,
                        column[i]
                    ),
                ));
            }
        }
        if let Some(i) = columns[0].windows(2).position(|w| w[1] <= w[0]) {
            return Err(file_error(
                &file,
                format!(
                    "time row {} ({} s) is not after row {} ({} s): time must strictly increase",
                    i + 2,
                    compact(columns[0][i + 1]),
                    i + 1,
                    compact(columns[0][i])
                ),
            ));
        }
        Ok(Self {
            file,
            name,
            metadata: vec![("version".into(), "1".into())],
            comments: Vec::new(),
            in_degrees,
            labels,
            columns,
            warnings: Vec::new(),
            lines: vec![0; rows],
        })
    }

    /// Reads and parses a file; errors name `path`.
    pub fn read(path: &Path) -> Result<Self, OpenSimError> {
        let file = path.display().to_string();
        let text = read_input(path)?;
        Self::parse(file, &text)
    }

    /// Parses the text of a `.mot` / `.sto` file (see the module documentation); `file` names
    /// it in errors. Never panics.
    pub fn parse(file: impl Into<String>, text: &str) -> Result<Self, OpenSimError> {
        let file = file.into();
        let mut lines = text.lines().enumerate().map(|(i, l)| (i as u64 + 1, l));
        let (mut name, mut metadata, mut comments, mut in_degrees) =
            (None, Vec::new(), Vec::new(), None);
        // (count, header line) of nRows / datarows and nColumns / datacolumns.
        let mut expected_rows: Option<(usize, u64)> = None;
        let mut expected_columns: Option<(usize, u64)> = None;
        // (text, header line) of `range t0 t1`.
        let mut range: Option<(String, u64)> = None;
        let mut warnings = Vec::new();
        let count = |value: &str, line: u64, what: &str| -> Result<usize, OpenSimError> {
            value.trim().parse::<usize>().map_err(|_| {
                line_error(&file, line, format!("'{value}' is not a number of {what}"))
            })
        };
        let mut first = true;
        let mut ended = false;
        for (no, raw) in lines.by_ref() {
            let line = raw.trim();
            if line.eq_ignore_ascii_case("endheader") {
                ended = true;
                break;
            }
            if line.is_empty() {
                continue;
            }
            let is_first = std::mem::replace(&mut first, false);
            if let Some((key, value)) = line.split_once('=') {
                let (key, value) = (key.trim(), value.trim());
                match key {
                    "nRows" => expected_rows = Some((count(value, no, "rows")?, no)),
                    "nColumns" => expected_columns = Some((count(value, no, "columns")?, no)),
                    "inDegrees" => {
                        in_degrees = Some(match value.to_ascii_lowercase().as_str() {
                            "yes" => true,
                            "no" => false,
                            _ => return Err(line_error(&file, no, format!("inDegrees={value}: unknown angle unit (inDegrees must be yes or no)"))),
                        })
                    }
                    "DataType" if !value.eq_ignore_ascii_case("double") => {
                        return Err(line_error(&file, no, format!("DataType={value}: only columns of double are supported (not Vec3, Quaternion, …)")))
                    }
                    "version" if value.parse::<u32>().is_err() => return Err(line_error(&file, no, format!("version={value}: not a version number"))),
                    _ => metadata.push((key.to_string(), value.to_string())),
                }
            } else if let Some((key, value)) = legacy(line) {
                match key {
                    "name" => name = Some(value.to_string()),
                    "datarows" => expected_rows = Some((count(value, no, "rows")?, no)),
                    "datacolumns" => expected_columns = Some((count(value, no, "columns")?, no)),
                    _ => range = Some((value.to_string(), no)),
                }
            } else if is_first {
                name = Some(line.to_string());
            } else {
                comments.push(line.to_string());
            }
        }
        if !ended {
            return Err(file_error(
                &file,
                "no 'endheader' line: not an OpenSim storage (.mot/.sto) file",
            ));
        }
        let Some((label_line, raw)) = lines.by_ref().find(|(_, l)| !l.trim().is_empty()) else {
            return Err(file_error(&file, "no column labels after 'endheader'"));
        };
        let mut labels: Vec<String> = if raw.contains('\t') {
            raw.split('\t').map(|s| s.trim().to_string()).collect()
        } else {
            raw.split_whitespace().map(str::to_string).collect()
        };
        while labels.last().is_some_and(String::is_empty) {
            labels.pop();
        }
        if let Some(i) = labels.iter().position(String::is_empty) {
            return Err(line_error(
                &file,
                label_line,
                format!("column {} has an empty label", i + 1),
            ));
        }
        if !labels
            .first()
            .is_some_and(|l| l.eq_ignore_ascii_case("time"))
        {
            return Err(line_error(
                &file,
                label_line,
                format!(
                    "the first column is '{}': expected 'time'",
                    labels.first().map_or("", String::as_str)
                ),
            ));
        }
        let mut first_of: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, label) in labels.iter().enumerate() {
            if let Some(&j) = first_of.get(label.as_str()) {
                return Err(line_error(
                    &file,
                    label_line,
                    format!(
                        "columns {} and {} are both labelled '{label}'",
                        j + 1,
                        i + 1
                    ),
                ));
            }
            first_of.insert(label, i);
        }
        labels[0] = "time".to_string();
        if let Some((n, line)) = expected_columns {
            if n != labels.len() {
                warnings.push(format!("{file} line {line}: the header says {n} columns, the column labels (line {label_line}) name {}: the labels are used (OpenSim accepts this too)", labels.len()));
            }
        }
        let mut columns = vec![Vec::new(); labels.len()];
        let mut row_lines = Vec::new();
        for (no, raw) in lines {
            if raw.trim().is_empty() {
                continue;
            }
            let mut found = 0;
            for (column, cell) in raw.split_whitespace().enumerate() {
                found += 1;
                if column >= labels.len() {
                    continue;
                }
                let cell_error = |problem: String| OpenSimError::Cell {
                    file: file.clone(),
                    line: no,
                    column: column + 1,
                    label: labels[column].clone(),
                    value: cell.to_string(),
                    problem,
                };
                let value: f64 = cell
                    .parse()
                    .map_err(|_| cell_error("is not a number".into()))?;
                if !value.is_finite() {
                    return Err(cell_error(
                        "is not finite: every value must be a finite number".into(),
                    ));
                }
                if column == 0 {
                    if let (Some(&previous), Some(&previous_line)) =
                        (columns[0].last(), row_lines.last())
                    {
                        if value <= previous {
                            return Err(cell_error(format!("is not after the previous time {} (line {previous_line}): time must strictly increase", compact(previous))));
                        }
                    }
                }
                columns[column].push(value);
            }
            if found != labels.len() {
                return Err(line_error(
                    &file,
                    no,
                    format!(
                        "{found} values, but the column labels (line {label_line}) name {} columns",
                        labels.len()
                    ),
                ));
            }
            row_lines.push(no);
        }
        if let Some((n, line)) = expected_rows {
            if n != row_lines.len() {
                let span = match (row_lines.first(), row_lines.last()) {
                    (Some(a), Some(b)) => format!(" (lines {a}–{b})"),
                    _ => String::new(),
                };
                warnings.push(format!(
                    "{file} line {line}: the header says {n} rows, the file has {} data rows{span}: the {} rows present are read (OpenSim reads them too)",
                    row_lines.len(),
                    row_lines.len()
                ));
            }
        }
        if let Some((text, line)) = range {
            let time = &columns[0];
            let bounds: Vec<f64> = text
                .split_whitespace()
                .filter_map(|t| t.parse().ok())
                .collect();
            let agrees = match (bounds.as_slice(), time.first(), time.last()) {
                ([t0, t1], Some(a), Some(b)) => {
                    let tolerance = 1e-6 * (1.0 + a.abs().max(b.abs()));
                    (t0 - a).abs() <= tolerance && (t1 - b).abs() <= tolerance
                }
                _ => false,
            };
            if !agrees {
                let data = match (time.first(), time.last()) {
                    (Some(a), Some(b)) => format!("{}–{} s", compact(*a), compact(*b)),
                    _ => "no rows".to_string(),
                };
                warnings.push(format!(
                    "{file} line {line}: the header's range '{text}' disagrees with the data's time ({data}): the data's times are used (OpenSim ignores range too)"
                ));
            }
        }
        Ok(Self {
            file,
            name,
            metadata,
            comments,
            in_degrees,
            labels,
            columns,
            warnings,
            lines: row_lines,
        })
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when the storage has no data rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The time column (s).
    pub fn time(&self) -> &[f64] {
        self.columns.first().map_or(&[], Vec::as_slice)
    }

    /// The column labelled `label`.
    pub fn column(&self, label: &str) -> Option<&[f64]> {
        self.labels
            .iter()
            .position(|l| l == label)
            .map(|i| self.columns[i].as_slice())
    }

    /// Line in the file of data row `row` (0 for a storage not read from text).
    pub fn line(&self, row: usize) -> u64 {
        self.lines.get(row).copied().unwrap_or(0)
    }

    /// The file as text: version-1 layout (name line, metadata, `nRows`, `nColumns`,
    /// `inDegrees`, comments, `endheader`), tab-separated labels and values, each value in the
    /// shortest form that reads back to the same `f64` (so [`Storage::parse`] of the text
    /// equals `self`). Refuses headers that would read back differently (a name or comment with
    /// `=`, a line break or a header keyword; a label with a tab, a line break or nothing).
    pub fn to_text(&self) -> Result<String, OpenSimError> {
        let bad_line = |s: &str| {
            s.is_empty()
                || s.contains(['\n', '\r'])
                || s.trim() != s
                || s.eq_ignore_ascii_case("endheader")
        };
        if let Some(name) = &self.name {
            if bad_line(name) || name.contains('=') || legacy(name).is_some() {
                return Err(file_error(&self.file, format!("name '{name}' cannot be written as a header line (no '=', line break, surrounding blanks or header keyword)")));
            }
        }
        for c in &self.comments {
            if bad_line(c) || c.contains('=') || legacy(c).is_some() {
                return Err(file_error(
                    &self.file,
                    format!("comment '{c}' cannot be written as a header line"),
                ));
            }
        }
        for (k, v) in &self.metadata {
            if bad_line(k)
                || k.contains('=')
                || v.contains(['\n', '\r'])
                || v.trim() != v
                || ["nRows", "nColumns", "inDegrees"].contains(&k.as_str())
            {
                return Err(file_error(
                    &self.file,
                    format!("metadata '{k}={v}' cannot be written as a header line"),
                ));
            }
        }
        if let Some(l) = self
            .labels
            .iter()
            .find(|l| l.is_empty() || l.contains(['\t', '\n', '\r']) || l.trim() != l.as_str())
        {
            return Err(file_error(
                &self.file,
                format!("column label '{l}' cannot be written"),
            ));
        }
        let mut out = String::new();
        if let Some(name) = &self.name {
            out.push_str(name);
            out.push('\n');
        }
        for (k, v) in &self.metadata {
            out.push_str(&format!("{k}={v}\n"));
        }
        out.push_str(&format!(
            "nRows={}\nnColumns={}\n",
            self.len(),
            self.labels.len()
        ));
        if let Some(d) = self.in_degrees {
            out.push_str(if d {
                "inDegrees=yes\n"
            } else {
                "inDegrees=no\n"
            });
        }
        for c in &self.comments {
            out.push_str(c);
            out.push('\n');
        }
        out.push_str("endheader\n");
        out.push_str(&self.labels.join("\t"));
        out.push('\n');
        for row in 0..self.len() {
            let cells: Vec<String> = self.columns.iter().map(|c| compact(c[row])).collect();
            out.push_str(&cells.join("\t"));
            out.push('\n');
        }
        Ok(out)
    }
}

/// Sign convention of an OpenSim model's `knee_angle_*` coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KneeSign {
    /// `knee_angle` negative in flexion (gait2354, gait2392: range −120°…10°; the bundled
    /// subject01 walk reaches −70°): `knee_flexion = −knee_angle`.
    FlexionNegative,
    /// `knee_angle` positive in flexion (Rajagopal 2015: range 0°…120°; the bundled running
    /// trial reaches +97°): `knee_flexion = knee_angle`.
    FlexionPositive,
}

impl KneeSign {
    fn factor(self) -> f64 {
        match self {
            KneeSign::FlexionNegative => -1.0,
            KneeSign::FlexionPositive => 1.0,
        }
    }
}

/// Coordinates copied with a fixed sign: (OpenSim coordinate, Exoforge channel, sign). Angles
/// are converted to rad when the file is in degrees.
pub const COORDINATE_MAP: [(&str, &str, f64); 9] = [
    // Rotation about the ground/pelvis z axis (to the right): positive lifts the front of the
    // pelvis = posterior tilt. Exoforge's pelvis_tilt is anterior-positive (forward, as the
    // clinical convention of the bundled Schwartz data).
    ("pelvis_tilt", "pelvis_tilt", -1.0),
    ("hip_flexion_r", "hip_flexion_r", 1.0),
    ("hip_flexion_l", "hip_flexion_l", 1.0),
    ("ankle_angle_r", "ankle_dorsiflexion_r", 1.0),
    ("ankle_angle_l", "ankle_dorsiflexion_l", 1.0),
    // Full-body models (Rajagopal 2015, Hamner 2010): shoulder flexion about the same z axis as
    // the hip; the elbow flexes positive (70–128° in the bundled running trial).
    ("arm_flex_r", "shoulder_flexion_r", 1.0),
    ("arm_flex_l", "shoulder_flexion_l", 1.0),
    ("elbow_flex_r", "elbow_flexion_r", 1.0),
    ("elbow_flex_l", "elbow_flexion_l", 1.0),
];

/// Knee coordinates: (OpenSim, Exoforge); the sign is the model's [`KneeSign`].
pub const KNEE_MAP: [(&str, &str); 2] = [
    ("knee_angle_r", "knee_flexion_r"),
    ("knee_angle_l", "knee_flexion_l"),
];

/// Translations copied unchanged (m; `inDegrees` never applies to them).
pub const POSITION_MAP: [&str; 3] = ["pelvis_tx", "pelvis_ty", "pelvis_tz"];

/// How a coordinates file is read.
#[derive(Clone, Debug, PartialEq)]
pub struct ReadOptions {
    /// The model's knee sign; `None`: from the data — the sign of the larger knee excursion is
    /// flexion (knees hardly hyperextend), which needs an excursion above 20° and the other
    /// sign below half of it, else it is an error asking for the sign.
    pub knee: Option<KneeSign>,
    /// Angle unit when the header has no `inDegrees` line (`Some(true)` degrees); `None`: such
    /// a file is an error, the unit is never guessed.
    pub in_degrees_if_unspecified: Option<bool>,
    /// Gait events from the vertical ground reaction (at the force file's own rate); `None`:
    /// no events.
    pub events: Option<EventDetector>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            knee: None,
            in_degrees_if_unspecified: None,
            events: Some(EventDetector::default()),
        }
    }
}

/// A motion read from OpenSim files.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenSimMotion {
    /// The imported motion (angles in rad, hip trajectory, ground reactions, events).
    pub motion: Motion,
    /// The knee sign used; `None` when there was no knee column.
    pub knee: Option<KneeSign>,
    /// Columns not imported, as `file: label` (e.g. `hip_adduction_r`, `subtalar_angle_r`,
    /// unassigned force columns): listed, never guessed.
    pub unmapped: Vec<String>,
    /// The files' [`Storage::warnings`] (header counts or range that disagree with the data).
    pub warnings: Vec<String>,
}

/// The error for a storage with fewer than 3 rows, with the header's warnings (a header that
/// promised more rows says where the rest went).
fn too_short(storage: &Storage) -> OpenSimError {
    let mut message = format!("{} data rows: at least 3 are needed", storage.len());
    for w in &storage.warnings {
        message.push_str("; ");
        message.push_str(w);
    }
    file_error(&storage.file, message)
}

/// Largest joint angle accepted (degrees), as in the motion CSV reader.
pub const MAX_ANGLE_DEG: f64 = 360.0;

/// Checks that every value of the angle column `label` of `storage` (in rad after `to_rad`)
/// is within ±[`MAX_ANGLE_DEG`].
fn check_angle(storage: &Storage, label: &str, to_rad: f64) -> Result<(), OpenSimError> {
    let Some(column) = storage.labels.iter().position(|l| l == label) else {
        return Ok(());
    };
    let values = &storage.columns[column];
    match values.iter().position(|v| {
        let degrees = (v * to_rad).to_degrees().abs();
        degrees.is_nan() || degrees > MAX_ANGLE_DEG
    }) {
        Some(row) => Err(OpenSimError::Cell {
            file: storage.file.clone(),
            line: storage.line(row),
            column: column + 1,
            label: label.to_string(),
            value: compact(values[row]),
            problem: format!(
                "is outside ±{MAX_ANGLE_DEG}° (allowed range of a joint angle; {})",
                if to_rad == 1.0 { "radians" } else { "degrees" }
            ),
        }),
        None => Ok(()),
    }
}

fn decide_knee(ik: &Storage, to_rad: f64) -> Result<Option<KneeSign>, OpenSimError> {
    let values: Vec<f64> = KNEE_MAP
        .iter()
        .filter_map(|(os, _)| ik.column(os))
        .flatten()
        .map(|v| v * to_rad)
        .collect();
    if values.is_empty() {
        return Ok(None);
    }
    let most_positive = values.iter().copied().fold(0.0, f64::max);
    let most_negative = -values.iter().copied().fold(0.0, f64::min);
    let (larger, smaller) = (
        most_positive.max(most_negative),
        most_positive.min(most_negative),
    );
    if larger < 20f64.to_radians() || smaller > 0.5 * larger {
        return Err(file_error(
            &ik.file,
            format!(
                "cannot tell the model's knee sign from the data (knee_angle from {:.1}° to {:.1}°): set ReadOptions::knee (gait2354/gait2392: FlexionNegative, Rajagopal 2015: FlexionPositive)",
                -most_negative.to_degrees(),
                most_positive.to_degrees()
            ),
        ));
    }
    Ok(Some(if most_negative > most_positive {
        KneeSign::FlexionNegative
    } else {
        KneeSign::FlexionPositive
    }))
}

/// The motion of a coordinates file (inverse kinematics `.mot`, states `.sto` with coordinate
/// labels), with, if given, the ground reactions of a force file and its ExternalLoads
/// mapping. Channels: [`COORDINATE_MAP`], [`KNEE_MAP`], [`POSITION_MAP`], and `trunk_flexion`
/// = −(pelvis_tilt + lumbar_extension) (the torso's forward lean from the vertical in the
/// sagittal plane, OpenSim's two z rotations added; −lumbar_extension without pelvis_tilt).
/// Ground reactions and their events are on the force file's time base first, then the tracks
/// are interpolated linearly onto the coordinates' times (the force file must cover them) and
/// only the events inside the coordinates' span are kept.
pub fn read_motion(
    coordinates: &Storage,
    ground: Option<(&Storage, &ExternalLoads)>,
    options: &ReadOptions,
) -> Result<OpenSimMotion, OpenSimError> {
    let ik = coordinates;
    if ik.len() < 3 {
        return Err(too_short(ik));
    }
    let degrees = match (ik.in_degrees, options.in_degrees_if_unspecified) {
        (Some(d), _) | (None, Some(d)) => d,
        (None, None) => return Err(file_error(&ik.file, "no inDegrees line in the header: the angle unit is unknown (set ReadOptions::in_degrees_if_unspecified)")),
    };
    let to_rad = if degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let angle_labels = COORDINATE_MAP
        .iter()
        .map(|(os, _, _)| *os)
        .chain(KNEE_MAP.iter().map(|(os, _)| *os))
        .chain(["lumbar_extension"]);
    for label in angle_labels {
        check_angle(ik, label, to_rad)?;
    }
    let knee = match options.knee {
        Some(k) => KNEE_MAP
            .iter()
            .any(|(os, _)| ik.column(os).is_some())
            .then_some(k),
        None => decide_knee(ik, to_rad)?,
    };
    let angle = |label: &str| {
        ik.column(label).map(|c| {
            c.iter()
                .map(|v| if degrees { v.to_radians() } else { *v })
                .collect::<Vec<f64>>()
        })
    };
    let mut angles = BTreeMap::new();
    let mut used: Vec<&str> = vec!["time"];
    for (os, channel, sign) in COORDINATE_MAP {
        if let Some(values) = angle(os) {
            angles.insert(
                channel.to_string(),
                values.iter().map(|v| sign * v).collect::<Vec<f64>>(),
            );
            used.push(os);
        }
    }
    if let Some(k) = knee {
        for (os, channel) in KNEE_MAP {
            if let Some(values) = angle(os) {
                angles.insert(
                    channel.to_string(),
                    values.iter().map(|v| k.factor() * v).collect(),
                );
                used.push(os);
            }
        }
    }
    if let Some(lumbar) = angle("lumbar_extension") {
        let trunk = match angle("pelvis_tilt") {
            Some(pelvis) => pelvis.iter().zip(&lumbar).map(|(p, l)| -(p + l)).collect(),
            None => lumbar.iter().map(|l| -l).collect(),
        };
        angles.insert("trunk_flexion".to_string(), trunk);
        used.push("lumbar_extension");
    }
    let mut positions = BTreeMap::new();
    for label in POSITION_MAP {
        if let Some(values) = ik.column(label) {
            positions.insert(label.to_string(), values.to_vec());
            used.push(label);
        }
    }
    let mut unmapped: Vec<String> = ik
        .labels
        .iter()
        .filter(|l| !used.contains(&l.as_str()))
        .map(|l| format!("{}: {l}", ik.file))
        .collect();
    let mut warnings = ik.warnings.clone();
    let mut motion = Motion {
        name: ik.name.clone().unwrap_or_else(|| file_stem(&ik.file)),
        source: format!("OpenSim storage '{}'", ik.file),
        time_s: ik.time().to_vec(),
        angles_rad: angles,
        positions_m: positions,
        ..Default::default()
    };
    if let Some((grf, loads)) = ground {
        let g = read_ground(grf, loads, options)?;
        let (start, end) = (motion.time_s[0], motion.time_s[motion.len() - 1]);
        let (g0, g1) = (g.motion.time_s[0], g.motion.time_s[g.motion.len() - 1]);
        if g0 > start || g1 < end {
            return Err(file_error(&grf.file, format!("the forces cover {}–{} s, the coordinates of '{}' {}–{} s: the force file must cover them", compact(g0), compact(g1), ik.file, compact(start), compact(end))));
        }
        let on_ik_times = |values: &[f64]| {
            resample(
                &g.motion.time_s,
                values,
                &motion.time_s,
                Interpolation::Linear,
            )
        };
        for track in &g.motion.ground {
            let component =
                |xs: &[[f64; 3]], k: usize| xs.iter().map(|x| x[k]).collect::<Vec<f64>>();
            let vec3 = |xs: &[[f64; 3]]| -> Result<Vec<[f64; 3]>, OpenSimError> {
                let c: Vec<Vec<f64>> = (0..3)
                    .map(|k| on_ik_times(&component(xs, k)))
                    .collect::<Result<_, _>>()
                    .map_err(|e| file_error(&grf.file, e.to_string()))?;
                Ok((0..motion.len())
                    .map(|i| [c[0][i], c[1][i], c[2][i]])
                    .collect())
            };
            motion.ground.push(GroundReactionTrack {
                side: track.side,
                force_n: vec3(&track.force_n)?,
                cop_m: vec3(&track.cop_m)?,
                free_moment_nm: on_ik_times(&track.free_moment_nm)
                    .map_err(|e| file_error(&grf.file, e.to_string()))?,
            });
        }
        motion.events = g
            .motion
            .events
            .into_iter()
            .filter(|e| e.time_s >= start && e.time_s <= end)
            .collect();
        motion.source = format!("{} with forces from {}", motion.source, g.motion.source);
        unmapped.extend(g.unmapped);
        warnings.extend(g.warnings);
    }
    motion
        .validate()
        .map_err(|e| file_error(&ik.file, e.to_string()))?;
    Ok(OpenSimMotion {
        motion,
        knee,
        unmapped,
        warnings,
    })
}

fn file_stem(file: &str) -> String {
    Path::new(file)
        .file_stem()
        .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned())
}

/// The ground reactions of a force file as a [`Motion`] on the file's own time base (no angle
/// channels), with the events detected by `options.events`. `inDegrees` does not apply to
/// forces, points or torques and is ignored.
pub fn read_ground(
    grf: &Storage,
    loads: &ExternalLoads,
    options: &ReadOptions,
) -> Result<OpenSimMotion, OpenSimError> {
    if grf.len() < 3 {
        return Err(too_short(grf));
    }
    let (ground, unmapped) = ground_reactions(grf, loads)?;
    let mut motion = Motion {
        name: grf.name.clone().unwrap_or_else(|| file_stem(&grf.file)),
        source: format!("OpenSim storage '{}' mapped by '{}'", grf.file, loads.file),
        time_s: grf.time().to_vec(),
        ground,
        ..Default::default()
    };
    if let Some(detector) = &options.events {
        motion.events = detector
            .detect_motion(&motion)
            .map_err(|e| file_error(&grf.file, e.to_string()))?;
    }
    motion
        .validate()
        .map_err(|e| file_error(&grf.file, e.to_string()))?;
    Ok(OpenSimMotion {
        motion,
        knee: None,
        unmapped,
        warnings: grf.warnings.clone(),
    })
}

/// One force of an ExternalLoads file: which columns (`identifier` + `x`/`y`/`z`) act on which
/// foot.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce {
    /// The `<ExternalForce name=…>` attribute (inferred: the force identifier).
    pub name: String,
    /// `calcn_r`, `toes_l`, …: the `_r` / `_l` suffix gives the side.
    pub applied_to_body: String,
    /// The foot it acts on.
    pub side: Side,
    /// Force columns: `force_identifier` + `x`, `y`, `z` (N, ground frame).
    pub force_identifier: String,
    /// Point (centre of pressure) columns: `point_identifier` + `x`, `y`, `z` (m, ground).
    pub point_identifier: String,
    /// Torque columns: `torque_identifier` + `x`, `y`, `z` (N·m, ground); the free moment is
    /// the `y` (vertical) one. `None`: no torque columns, free moment 0.
    pub torque_identifier: Option<String>,
    /// Line of the `<ExternalForce>` element (0 when inferred from column names).
    pub line: u64,
}

/// The feet's force assignments of an OpenSim ExternalLoads file.
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalLoads {
    /// The XML file (or the force file, when inferred from its column names).
    pub file: String,
    /// `<datafile>`, as written (not opened).
    pub datafile: Option<String>,
    /// The forces, at most one per foot.
    pub forces: Vec<ExternalForce>,
}

impl ExternalLoads {
    /// Reads and parses an ExternalLoads XML file.
    pub fn read(path: &Path) -> Result<Self, OpenSimError> {
        let file = path.display().to_string();
        let text = read_input(path)?;
        Self::parse(file, &text)
    }

    /// Parses an ExternalLoads XML document: every enabled `<ExternalForce>` (anywhere in the
    /// document) with `applied_to_body` ending in `_r` or `_l`, `force_identifier` and
    /// `point_identifier` (required), `torque_identifier` (optional), and
    /// `force_expressed_in_body` / `point_expressed_in_body` `ground` (the default; other
    /// frames are refused). Two forces on one foot are refused. A small tolerant XML reader:
    /// comments, processing instructions, CDATA, attributes in either quote; no DTD entities.
    pub fn parse(file: impl Into<String>, text: &str) -> Result<Self, OpenSimError> {
        let file = file.into();
        let root = xml::parse(&file, text)?;
        let mut found = Vec::new();
        root.find_all("ExternalForce", &mut found);
        let mut forces: Vec<ExternalForce> = Vec::new();
        for e in found {
            let name = e.attribute("name").unwrap_or("").to_string();
            let child = |tag: &str| e.child_text(tag).filter(|s| !s.is_empty());
            if child("isDisabled").is_some_and(|d| d.eq_ignore_ascii_case("true")) {
                continue;
            }
            let what = format!("ExternalForce '{name}'");
            let required = |tag: &str| {
                child(tag)
                    .map(str::to_string)
                    .ok_or_else(|| line_error(&file, e.line, format!("{what} has no <{tag}>")))
            };
            let body = required("applied_to_body")?;
            let side = if body.ends_with("_r") {
                Side::Right
            } else if body.ends_with("_l") {
                Side::Left
            } else {
                return Err(line_error(&file, e.line, format!("{what} is applied to body '{body}': only a foot body ending in _r or _l (calcn_r, toes_l, …) maps to a side")));
            };
            for tag in ["force_expressed_in_body", "point_expressed_in_body"] {
                if let Some(frame) = child(tag) {
                    if !frame.eq_ignore_ascii_case("ground") {
                        return Err(line_error(
                            &file,
                            e.line,
                            format!("{what}: <{tag}> is '{frame}': only ground is supported"),
                        ));
                    }
                }
            }
            if let Some(other) = forces.iter().find(|f| f.side == side) {
                return Err(line_error(&file, e.line, format!("{what} and ExternalForce '{}' (line {}) both act on the {side:?} foot: combine them first", other.name, other.line)));
            }
            forces.push(ExternalForce {
                name,
                applied_to_body: body,
                side,
                force_identifier: required("force_identifier")?,
                point_identifier: required("point_identifier")?,
                torque_identifier: child("torque_identifier").map(str::to_string),
                line: e.line,
            });
        }
        if forces.is_empty() {
            return Err(file_error(
                &file,
                "no enabled <ExternalForce> on a foot: the force columns cannot be assigned",
            ));
        }
        let datafile = {
            let mut d = Vec::new();
            root.find_all("datafile", &mut d);
            d.first()
                .map(|e| e.text.trim().to_string())
                .filter(|s| !s.is_empty())
        };
        Ok(Self {
            file,
            datafile,
            forces,
        })
    }

    /// The assignment for a force file without an ExternalLoads XML, from its column names:
    /// every `…force_vx` column must start with `R_` or `L_` (any case), as `grf_run.mot`'s
    /// `R_ground_force_vx`; its point and torque columns are the same name with `force_v`
    /// replaced by `force_p` and `torque_`. Otherwise an error naming the file: give the XML.
    pub fn from_column_names(grf: &Storage) -> Result<Self, OpenSimError> {
        let mut forces: Vec<ExternalForce> = Vec::new();
        for label in grf.labels.iter().filter(|l| l.ends_with("force_vx")) {
            let id = &label[..label.len() - 1];
            let side = match id.get(..2).map(str::to_ascii_uppercase).as_deref() {
                Some("R_") => Side::Right,
                Some("L_") => Side::Left,
                _ => {
                    return Err(file_error(&grf.file, format!("no ExternalLoads mapping given, and column '{label}' does not say which foot it acts on (expected an R_ or L_ prefix, as R_ground_force_vx): give the ExternalLoads XML")))
                }
            };
            if forces.iter().any(|f| f.side == side) {
                return Err(file_error(&grf.file, format!("column '{label}': a second force on the {side:?} foot: give the ExternalLoads XML")));
            }
            let stem = &id[..id.len() - "force_v".len()];
            forces.push(ExternalForce {
                name: id.to_string(),
                applied_to_body: String::new(),
                side,
                force_identifier: id.to_string(),
                point_identifier: format!("{stem}force_p"),
                torque_identifier: Some(format!("{stem}torque_")),
                line: 0,
            });
        }
        if forces.is_empty() {
            return Err(file_error(
                &grf.file,
                "no ground-reaction force columns (…force_vx, …force_vy, …force_vz)",
            ));
        }
        Ok(Self {
            file: grf.file.clone(),
            datafile: None,
            forces,
        })
    }
}

/// The tracks of the feet assigned by `loads` on `grf`'s time base, and the force-file columns
/// no force uses (as `file: label`). A column an identifier names but the file lacks is an
/// error naming both files. Torque x and z (zero when the point is the centre of pressure; in
/// subject01_walk1_grf.mot up to 2 and 7 N·m, where the vertical force is small) are not kept.
pub fn ground_reactions(
    grf: &Storage,
    loads: &ExternalLoads,
) -> Result<(Vec<GroundReactionTrack>, Vec<String>), OpenSimError> {
    let mut used = vec!["time".to_string()];
    let mut tracks = Vec::new();
    for f in &loads.forces {
        let origin = if f.line > 0 {
            format!(
                "ExternalForce '{}' in {} line {}",
                f.name, loads.file, f.line
            )
        } else {
            format!("force '{}' inferred from the column names", f.name)
        };
        let mut triple = |id: &str, what: &str| -> Result<[&[f64]; 3], OpenSimError> {
            let mut out: [&[f64]; 3] = [&[]; 3];
            for (k, axis) in ["x", "y", "z"].iter().enumerate() {
                let label = format!("{id}{axis}");
                out[k] = grf.column(&label).ok_or_else(|| {
                    file_error(
                        &grf.file,
                        format!("no column '{label}' for the {what} of {origin}"),
                    )
                })?;
                used.push(label);
            }
            Ok(out)
        };
        let force = triple(&f.force_identifier, "force")?;
        let point = triple(&f.point_identifier, "point")?;
        let free_moment = match &f.torque_identifier {
            Some(id) => triple(id, "torque")?[1].to_vec(),
            None => vec![0.0; grf.len()],
        };
        let zip3 = |c: [&[f64]; 3]| {
            (0..grf.len())
                .map(|i| [c[0][i], c[1][i], c[2][i]])
                .collect::<Vec<[f64; 3]>>()
        };
        tracks.push(GroundReactionTrack {
            side: f.side,
            force_n: zip3(force),
            cop_m: zip3(point),
            free_moment_nm: free_moment,
        });
    }
    let unmapped = grf
        .labels
        .iter()
        .filter(|l| !used.contains(l))
        .map(|l| format!("{}: {l}", grf.file))
        .collect();
    Ok((tracks, unmapped))
}

/// How a [`Motion`] is written as an OpenSim coordinates file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WriteOptions {
    /// The target model's knee sign.
    pub knee: KneeSign,
    /// Angles in degrees (`inDegrees=yes`, as OpenSim's own IK output); `false`: radians, so
    /// the file reads back to exactly the same motion.
    pub in_degrees: bool,
}

impl Default for WriteOptions {
    fn default() -> Self {
        Self {
            knee: KneeSign::FlexionNegative,
            in_degrees: false,
        }
    }
}

/// A motion as an OpenSim storage, and the channels that have no OpenSim coordinate here.
#[derive(Clone, Debug, PartialEq)]
pub struct StorageExport {
    /// The storage to write (`.mot`/`.sto`).
    pub storage: Storage,
    /// Angle and position channels not written (e.g. `hip_x_r`, `wrist_flexion_r`).
    /// Velocities, accelerations, ground reactions and events are never written.
    pub skipped: Vec<String>,
}

/// `motion` as an OpenSim coordinates storage (the inverse of [`read_motion`]): columns
/// `time`, `pelvis_tilt`, `pelvis_tx/ty/tz`, `hip_flexion_r`, `knee_angle_r`, `ankle_angle_r`,
/// the same for `_l`, `lumbar_extension`, `arm_flex_*`, `elbow_flex_*`, those present, with
/// the signs of the reader. `lumbar_extension` = −trunk_flexion − pelvis_tilt(OpenSim),
/// adjusted by at most a few ulps so that the reader's −(pelvis_tilt + lumbar_extension) gives
/// back `trunk_flexion` exactly. Written in radians unless `options.in_degrees`.
pub fn motion_to_storage(
    motion: &Motion,
    options: &WriteOptions,
) -> Result<StorageExport, OpenSimError> {
    let file = if motion.name.is_empty() {
        "motion".to_string()
    } else {
        motion.name.clone()
    };
    motion
        .validate()
        .map_err(|e| file_error(&file, e.to_string()))?;
    let unit = |v: f64| {
        if options.in_degrees {
            v.to_degrees()
        } else {
            v
        }
    };
    let pelvis_os: Option<Vec<f64>> = motion
        .angle("pelvis_tilt")
        .map(|p| p.iter().map(|v| -v).collect());
    let mut labels = vec!["time".to_string()];
    let mut columns = vec![motion.time_s.clone()];
    let mut written: Vec<String> = Vec::new();
    let mut push = |label: &str, channel: &str, values: Vec<f64>| {
        labels.push(label.to_string());
        columns.push(values);
        written.push(channel.to_string());
    };
    let mapped = |os: &str| {
        COORDINATE_MAP
            .iter()
            .find(|(o, _, _)| *o == os)
            .map(|&(_, channel, sign)| (channel.to_string(), sign))
    };
    if let Some(p) = &pelvis_os {
        push(
            "pelvis_tilt",
            "pelvis_tilt",
            p.iter().map(|v| unit(*v)).collect(),
        );
    }
    for label in POSITION_MAP {
        if let Some(v) = motion.position(label) {
            push(label, label, v.to_vec());
        }
    }
    for side in ["_r", "_l"] {
        let knee = (format!("knee_flexion{side}"), options.knee.factor());
        for (os, (channel, sign)) in [
            (
                format!("hip_flexion{side}"),
                mapped(&format!("hip_flexion{side}")),
            ),
            (format!("knee_angle{side}"), Some(knee)),
            (
                format!("ankle_angle{side}"),
                mapped(&format!("ankle_angle{side}")),
            ),
        ]
        .into_iter()
        .filter_map(|(os, m)| m.map(|m| (os, m)))
        {
            if let Some(v) = motion.angle(&channel) {
                push(&os, &channel, v.iter().map(|x| unit(sign * x)).collect());
            }
        }
    }
    if let Some(trunk) = motion.angle("trunk_flexion") {
        let lumbar: Vec<f64> = match &pelvis_os {
            Some(p) => trunk
                .iter()
                .zip(p)
                .map(|(t, p)| lumbar_for(*t, *p))
                .collect(),
            None => trunk.iter().map(|t| -t).collect(),
        };
        push(
            "lumbar_extension",
            "trunk_flexion",
            lumbar.into_iter().map(unit).collect(),
        );
    }
    for os in ["arm_flex_r", "elbow_flex_r", "arm_flex_l", "elbow_flex_l"] {
        if let Some((channel, sign)) = mapped(os) {
            if let Some(v) = motion.angle(&channel) {
                push(os, &channel, v.iter().map(|x| unit(sign * x)).collect());
            }
        }
    }
    let skipped = motion
        .angles_rad
        .keys()
        .chain(motion.positions_m.keys())
        .filter(|k| !written.contains(k))
        .cloned()
        .collect();
    let name = Some(motion.name.clone()).filter(|n| !n.is_empty());
    let storage = Storage::from_columns(file, name, labels, columns, Some(options.in_degrees))?;
    Ok(StorageExport { storage, skipped })
}

/// The lumbar_extension l with −(p + l) == trunk exactly in floating point (p the OpenSim
/// pelvis tilt), searched within a few ulps of −trunk − p.
fn lumbar_for(trunk: f64, pelvis: f64) -> f64 {
    let guess = -trunk - pelvis;
    let mut candidates = vec![guess];
    let (mut up, mut down) = (guess, guess);
    for _ in 0..4 {
        up = up.next_up();
        down = down.next_down();
        candidates.extend([up, down]);
    }
    candidates
        .into_iter()
        .find(|l| -(pelvis + l) == trunk)
        .unwrap_or(guess)
}

/// [`motion_to_storage`] as text ([`Storage::to_text`]).
pub fn write_motion(motion: &Motion, options: &WriteOptions) -> Result<String, OpenSimError> {
    motion_to_storage(motion, options)?.storage.to_text()
}

/// A small tolerant XML reader for the few elements of OpenSim setup files: elements with
/// attributes and text; comments, processing instructions, DOCTYPE and CDATA; the five
/// predefined entities and numeric character references. Never panics; errors name the line.
mod xml {
    use super::{file_error, line_error, OpenSimError};

    #[derive(Debug, Default)]
    pub struct Element {
        pub name: String,
        pub attributes: Vec<(String, String)>,
        pub text: String,
        pub children: Vec<Element>,
        pub line: u64,
    }

    impl Element {
        pub fn find_all<'a>(&'a self, name: &str, out: &mut Vec<&'a Element>) {
            for c in &self.children {
                if c.name == name {
                    out.push(c);
                }
                c.find_all(name, out);
            }
        }

        pub fn attribute(&self, name: &str) -> Option<&str> {
            self.attributes
                .iter()
                .find(|(k, _)| k == name)
                .map(|(_, v)| v.as_str())
        }

        pub fn child_text(&self, name: &str) -> Option<&str> {
            self.children
                .iter()
                .find(|c| c.name == name)
                .map(|c| c.text.trim())
        }
    }

    const MAX_DEPTH: usize = 64;

    fn decode(file: &str, line: u64, s: &str) -> Result<String, OpenSimError> {
        let mut out = String::with_capacity(s.len());
        let mut rest = s;
        while let Some(i) = rest.find('&') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let end = after
                .find(';')
                .ok_or_else(|| line_error(file, line, "'&' without ';'"))?;
            let entity = &after[..end];
            let c = match entity {
                "lt" => '<',
                "gt" => '>',
                "amp" => '&',
                "quot" => '"',
                "apos" => '\'',
                _ => {
                    let code = if let Some(hex) = entity.strip_prefix("#x") {
                        u32::from_str_radix(hex, 16).ok()
                    } else {
                        entity.strip_prefix('#').and_then(|d| d.parse().ok())
                    };
                    code.and_then(char::from_u32).ok_or_else(|| {
                        line_error(file, line, format!("unknown entity '&{entity};'"))
                    })?
                }
            };
            out.push(c);
            rest = &after[end + 1..];
        }
        out.push_str(rest);
        Ok(out)
    }

    pub fn parse(file: &str, text: &str) -> Result<Element, OpenSimError> {
        let mut stack = vec![Element::default()];
        let mut pos = 0;
        let mut line = 1u64;
        let advance = |from: usize, to: usize, line: &mut u64| {
            *line += text[from..to].matches('\n').count() as u64
        };
        while pos < text.len() {
            let Some(lt) = text[pos..].find('<').map(|i| pos + i) else {
                let tail = decode(file, line, &text[pos..])?;
                if let Some(top) = stack.last_mut() {
                    top.text.push_str(&tail);
                }
                break;
            };
            let chunk = decode(file, line, &text[pos..lt])?;
            if let Some(top) = stack.last_mut() {
                top.text.push_str(&chunk);
            }
            advance(pos, lt, &mut line);
            let rest = &text[lt..];
            let skip_to = |end: &str, what: &str| {
                rest.find(end)
                    .map(|i| lt + i + end.len())
                    .ok_or_else(|| line_error(file, line, format!("{what} is not closed")))
            };
            if rest.starts_with("<!--") {
                let end = skip_to("-->", "comment")?;
                advance(lt, end, &mut line);
                pos = end;
            } else if rest.starts_with("<![CDATA[") {
                let end = skip_to("]]>", "CDATA section")?;
                if let Some(top) = stack.last_mut() {
                    top.text.push_str(&text[lt + 9..end - 3]);
                }
                advance(lt, end, &mut line);
                pos = end;
            } else if rest.starts_with("<?") {
                let end = skip_to("?>", "processing instruction")?;
                advance(lt, end, &mut line);
                pos = end;
            } else if rest.starts_with("<!") {
                let end = skip_to(">", "declaration")?;
                advance(lt, end, &mut line);
                pos = end;
            } else if let Some(close) = rest.strip_prefix("</") {
                let end = close
                    .find('>')
                    .ok_or_else(|| line_error(file, line, "closing tag is not closed"))?;
                let name = close[..end].trim();
                let open = stack
                    .pop()
                    .filter(|_| !stack.is_empty())
                    .ok_or_else(|| line_error(file, line, format!("</{name}> closes nothing")))?;
                if open.name != name {
                    return Err(line_error(
                        file,
                        line,
                        format!(
                            "</{name}> does not close <{}> (line {})",
                            open.name, open.line
                        ),
                    ));
                }
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(open);
                }
                pos = lt + 2 + end + 1;
            } else {
                // Start tag: find its '>' outside quotes.
                let bytes = rest.as_bytes();
                let (mut i, mut quote) = (1, None);
                while i < bytes.len() {
                    match (quote, bytes[i]) {
                        (None, b'"' | b'\'') => quote = Some(bytes[i]),
                        (Some(q), c) if c == q => quote = None,
                        (None, b'>') => break,
                        _ => {}
                    }
                    i += 1;
                }
                if i >= bytes.len() {
                    return Err(line_error(file, line, "tag is not closed"));
                }
                let inner = &rest[1..i];
                let (inner, self_closing) = match inner.strip_suffix('/') {
                    Some(s) => (s, true),
                    None => (inner, false),
                };
                let name_end = inner
                    .find(|c: char| c.is_whitespace())
                    .unwrap_or(inner.len());
                let name = &inner[..name_end];
                if name.is_empty() || name.contains(['<', '/', '=', '"', '\'']) {
                    return Err(line_error(file, line, format!("malformed tag '<{inner}>'")));
                }
                let mut element = Element {
                    name: name.to_string(),
                    line,
                    ..Default::default()
                };
                let mut attrs = inner[name_end..].trim();
                while !attrs.is_empty() {
                    let eq = attrs.find('=').ok_or_else(|| {
                        line_error(file, line, format!("attribute without value in <{name}>"))
                    })?;
                    let key = attrs[..eq].trim().to_string();
                    let value_part = attrs[eq + 1..].trim_start();
                    let q = value_part
                        .chars()
                        .next()
                        .filter(|c| *c == '"' || *c == '\'')
                        .ok_or_else(|| {
                            line_error(
                                file,
                                line,
                                format!("attribute '{key}' of <{name}> is not quoted"),
                            )
                        })?;
                    let close = value_part[1..].find(q).ok_or_else(|| {
                        line_error(
                            file,
                            line,
                            format!("attribute '{key}' of <{name}> is not closed"),
                        )
                    })?;
                    element
                        .attributes
                        .push((key, decode(file, line, &value_part[1..1 + close])?));
                    attrs = value_part[close + 2..].trim_start();
                }
                advance(lt, lt + i, &mut line);
                pos = lt + i + 1;
                if self_closing {
                    if let Some(parent) = stack.last_mut() {
                        parent.children.push(element);
                    }
                } else {
                    if stack.len() > MAX_DEPTH {
                        return Err(line_error(
                            file,
                            line,
                            format!("elements nested deeper than {MAX_DEPTH}"),
                        ));
                    }
                    stack.push(element);
                }
            }
        }
        if stack.len() > 1 {
            let open = stack
                .last()
                .map_or((String::new(), 0), |e| (e.name.clone(), e.line));
            return Err(file_error(
                file,
                format!(
                    "<{}> (line {}) is not closed at the end of the file",
                    open.0, open.1
                ),
            ));
        }
        Ok(stack.pop().unwrap_or_default())
    }
}
