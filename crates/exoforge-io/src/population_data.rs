//! Population data: the bundled NHANES 2017–March 2020 adult body measurements (male, female)
//! and the ANSUR II (2012) public female file (`data/anthropometry/`, provenance in its README),
//! and the reader of a subjects file for `exoforge population --subjects`.

use crate::csv_table::{CsvTable, TableError};
use crate::number::compact;
use exoforge_core::anthropometry::Sex;
use exoforge_core::population::Subject;
use std::path::Path;

const NHANES_MALE: &str =
    include_str!("../../../data/anthropometry/nhanes_adult_male_bmx_2020.csv");
const NHANES_FEMALE: &str =
    include_str!("../../../data/anthropometry/nhanes_adult_female_bmx_2020.csv");
const ANSUR_FEMALE: &[u8] =
    include_bytes!("../../../data/anthropometry/ANSUR_II_FEMALE_Public.csv");

/// Where the stature/mass rows come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PopulationSource {
    /// NHANES 2017–March 2020, adults ≥ 18 y, unweighted (male and female).
    Nhanes,
    /// ANSUR II 2012 public female file (female only; no male file is bundled).
    AnsurII,
}

impl PopulationSource {
    /// The source and bundled file of `sex`'s rows, for reports.
    pub fn describe(self, sex: Sex) -> String {
        match self {
            PopulationSource::Nhanes => format!(
                "NHANES 2017–Mar 2020 adult {} BMX (data/anthropometry/nhanes_adult_{}_bmx_2020.csv, unweighted)",
                sex.name(),
                sex.name()
            ),
            PopulationSource::AnsurII => {
                "ANSUR II 2012 public female file (data/anthropometry/ANSUR_II_FEMALE_Public.csv)"
                    .into()
            }
        }
    }
}

/// (stature m, body mass kg) rows of one sex from a bundled file.
pub fn stature_mass_rows(source: PopulationSource, sex: Sex) -> Result<Vec<(f64, f64)>, String> {
    match (source, sex) {
        (PopulationSource::Nhanes, Sex::Male) => nhanes(NHANES_MALE, "nhanes male"),
        (PopulationSource::Nhanes, Sex::Female) => nhanes(NHANES_FEMALE, "nhanes female"),
        (PopulationSource::AnsurII, Sex::Female) => ansur(&String::from_utf8_lossy(ANSUR_FEMALE)),
        (PopulationSource::AnsurII, Sex::Male) => {
            Err("ANSUR II: only the female file is bundled (no male file could be obtained); use --source nhanes for men".into())
        }
    }
}

fn nhanes(text: &str, what: &str) -> Result<Vec<(f64, f64)>, String> {
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    columns(&body, what, "BMXHT", 0.01, "BMXWT", 1.0)
}

fn ansur(text: &str) -> Result<Vec<(f64, f64)>, String> {
    columns(text, "ansur II female", "stature", 0.001, "weightkg", 0.1)
}

fn columns(
    text: &str,
    what: &str,
    stature: &str,
    stature_to_m: f64,
    mass: &str,
    mass_to_kg: f64,
) -> Result<Vec<(f64, f64)>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .flexible(true)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| format!("{what}: {e}"))?
        .clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| format!("{what}: no column '{name}'"))
    };
    let (ih, im) = (col(stature)?, col(mass)?);
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("{what}: {e}"))?;
        let num = |k: usize| record.get(k).and_then(|v| v.trim().parse::<f64>().ok());
        match (num(ih), num(im)) {
            (Some(h), Some(m)) if h > 0.0 && m > 0.0 => {
                rows.push((h * stature_to_m, m * mass_to_kg))
            }
            _ => {
                return Err(format!(
                    "{what}: data row {} has no valid {stature}/{mass}",
                    i + 1
                ))
            }
        }
    }
    Ok(rows)
}

/// One rejected row of a subjects file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadRow {
    /// Line in the file (1 = header).
    pub line: u64,
    /// What is wrong with it: the column, the value and what is allowed.
    pub message: String,
}

/// Errors reading a subjects file.
#[derive(Debug, thiserror::Error)]
pub enum SubjectsError {
    /// A problem with the whole file: a required column missing or ambiguous, an unknown
    /// `--group-by` column, no valid rows.
    #[error("{file}: {message}")]
    File {
        /// The file's name.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Input(#[from] crate::input::InputError),
    /// The CSV breaks [`crate::csv_table`]'s rules.
    #[error(transparent)]
    Table(#[from] TableError),
    /// Rows with bad values, without `skip_invalid`; nothing is processed.
    #[error("{file}: {} bad row(s), none processed (--skip-invalid skips them):\n{}", rows.len(), rows.iter().map(|r| format!("  line {}: {}", r.line, r.message)).collect::<Vec<_>>().join("\n"))]
    BadRows {
        /// The file's name.
        file: String,
        /// Every bad row.
        rows: Vec<BadRow>,
    },
}

/// A subjects file read: the valid subjects and the rows skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct SubjectsFile {
    /// The valid rows as subjects, in file order.
    pub subjects: Vec<Subject>,
    /// The bad rows skipped (empty unless `skip_invalid`).
    pub skipped: Vec<BadRow>,
}

/// The optional segment-length columns of a subjects file (m).
const LENGTH_COLUMNS: [&str; 3] = ["thigh_length_m", "shank_length_m", "foot_length_m"];

/// Read a subjects CSV: columns `sex` (male/female/m/f), `stature_m`, `body_mass_kg` (or
/// `mass_kg`, not both), optional `thigh_length_m`, `shank_length_m`, `foot_length_m`;
/// `group_by` names a column whose text is the subject's group; other columns are allowed (and
/// ignored). Column names are case-insensitive. The file follows the CSV rules of
/// [`crate::csv_table`] (no column twice, every row as long as the header, no open quote): a
/// breach is an error for the whole file. Every bad row is listed; with `skip_invalid` they are
/// skipped instead. Subject ids are data-row numbers (1 = first data row).
pub fn read_subjects(
    path: &Path,
    group_by: Option<&str>,
    skip_invalid: bool,
) -> Result<SubjectsFile, SubjectsError> {
    let text = crate::input::read_text(path)?;
    parse_subjects(&path.display().to_string(), &text, group_by, skip_invalid)
}

/// [`read_subjects`] on text.
pub fn parse_subjects(
    file: &str,
    text: &str,
    group_by: Option<&str>,
    skip_invalid: bool,
) -> Result<SubjectsFile, SubjectsError> {
    let err = |message: String| SubjectsError::File {
        file: file.to_string(),
        message,
    };
    let table = CsvTable::parse(file, text)?;
    let headers = table.headers();
    let col = |name: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(name));
    let need = |names: &[&str]| {
        let found: Vec<usize> = names.iter().filter_map(|n| col(n)).collect();
        match found.as_slice() {
            [i] => Ok(*i),
            [] => Err(err(format!(
                "no column '{}' (columns: {})",
                names.join("' or '"),
                headers.join(", ")
            ))),
            _ => Err(err(format!(
                "columns '{}' are all given: give one (they mean the same)",
                names.join("' and '")
            ))),
        }
    };
    let i_sex = need(&["sex"])?;
    let i_h = need(&["stature_m"])?;
    let i_m = need(&["body_mass_kg", "mass_kg"])?;
    let lengths = LENGTH_COLUMNS.map(col);
    let i_group = match group_by {
        Some(g) => Some(col(g).ok_or_else(|| err(format!("--group-by: no column '{g}'")))?),
        None => None,
    };
    let cells: Vec<&[String]> = headers
        .iter()
        .map(|h| table.text(h))
        .collect::<Result<_, _>>()?;
    let mut subjects = Vec::new();
    let mut bad = Vec::new();
    for (row, &line) in table.lines().iter().enumerate() {
        let cell = |i: usize| cells[i][row].as_str();
        match subject_of(cell, row as u64 + 1, i_sex, i_h, i_m, lengths, i_group) {
            Ok(s) => subjects.push(s),
            Err(message) => bad.push(BadRow { line, message }),
        }
    }
    if !bad.is_empty() && !skip_invalid {
        return Err(SubjectsError::BadRows {
            file: file.to_string(),
            rows: bad,
        });
    }
    if subjects.is_empty() {
        return Err(err("no valid subject rows".into()));
    }
    if let (Some(g), Some(_)) = (group_by, i_group) {
        let groups: std::collections::BTreeSet<&str> =
            subjects.iter().filter_map(|s| s.group.as_deref()).collect();
        if groups.len() > MAX_GROUPS {
            return Err(err(format!(
                "--group-by {g}: {} distinct values; allowed: at most {MAX_GROUPS} groups (each holds its own statistics of every metric)",
                groups.len()
            )));
        }
    }
    Ok(SubjectsFile {
        subjects,
        skipped: bad,
    })
}

/// Most distinct values of a subjects file's `--group-by` column: each group keeps its own
/// accumulators of every metric (≈ 60 kB), so 10⁵ one-subject groups took 5.7 GB.
pub const MAX_GROUPS: usize = 1000;

fn subject_of<'a>(
    cell: impl Fn(usize) -> &'a str,
    id: u64,
    i_sex: usize,
    i_h: usize,
    i_m: usize,
    lengths: [Option<usize>; 3],
    i_group: Option<usize>,
) -> Result<Subject, String> {
    let mut problems = Vec::new();
    let sex = match cell(i_sex).to_ascii_lowercase().as_str() {
        "male" | "m" => Some(Sex::Male),
        "female" | "f" => Some(Sex::Female),
        "" => {
            problems.push("sex missing".to_string());
            None
        }
        other => {
            problems.push(format!("sex '{other}' (allowed: male, female, m, f)"));
            None
        }
    };
    let mut number = |name: &str, i: usize, lo: f64, hi: f64, unit: &str| -> Option<f64> {
        let v = cell(i);
        if v.is_empty() {
            problems.push(format!("{name} missing"));
            return None;
        }
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() && x > lo && x <= hi => Some(x),
            Ok(x) => {
                problems.push(format!(
                    "{name} {} {unit} (allowed: {} < value ≤ {})",
                    compact(x),
                    compact(lo),
                    compact(hi)
                ));
                None
            }
            Err(_) => {
                problems.push(format!("{name} '{v}' is not a number"));
                None
            }
        }
    };
    use exoforge_core::anthropometry::{
        MAX_BODY_MASS_KG, MAX_STATURE_M, MIN_BODY_MASS_KG, MIN_STATURE_M,
    };
    let h = number("stature_m", i_h, MIN_STATURE_M, MAX_STATURE_M, "m");
    let m = number(
        "body_mass_kg",
        i_m,
        MIN_BODY_MASS_KG,
        MAX_BODY_MASS_KG,
        "kg",
    );
    let mut ls = [None; 3];
    for (k, (i, name)) in lengths.iter().zip(LENGTH_COLUMNS).enumerate() {
        if let Some(i) = *i {
            if !cell(i).is_empty() {
                ls[k] = number(name, i, 0.0, h.unwrap_or(2.5), "m");
            }
        }
    }
    match (sex, h, m) {
        (Some(sex), Some(h), Some(m)) if problems.is_empty() => {
            let mut s = Subject::new(id, sex, h, m);
            [s.thigh_m, s.shank_m, s.foot_m] = ls;
            s.group = i_group.map(|i| cell(i).to_string());
            Ok(s)
        }
        _ => Err(problems.join("; ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean(rows: &[(f64, f64)]) -> (f64, f64) {
        let n = rows.len() as f64;
        (
            rows.iter().map(|r| r.0).sum::<f64>() / n,
            rows.iter().map(|r| r.1).sum::<f64>() / n,
        )
    }

    #[test]
    fn bundled_files_read_in_si_units() {
        let male = stature_mass_rows(PopulationSource::Nhanes, Sex::Male).unwrap();
        let female = stature_mass_rows(PopulationSource::Nhanes, Sex::Female).unwrap();
        let ansur = stature_mass_rows(PopulationSource::AnsurII, Sex::Female).unwrap();
        assert_eq!((male.len(), female.len(), ansur.len()), (4081, 4221, 1986));
        // anthropometry_summary.csv: ANSUR II women 162.85 cm, 67.76 kg (weightkg in 0.1 kg).
        let (h, m) = mean(&ansur);
        assert!(
            (h - 1.6285).abs() < 0.002 && (m - 67.76).abs() < 0.1,
            "{h} {m}"
        );
        let (h, m) = mean(&male);
        assert!(
            (1.70..1.78).contains(&h) && (80.0..95.0).contains(&m),
            "{h} {m}"
        );
        assert!(stature_mass_rows(PopulationSource::AnsurII, Sex::Male).is_err());
    }

    #[test]
    fn subjects_file_lengths_groups_and_bad_rows() {
        let text = "sex,stature_m,mass_kg,thigh_length_m,team\nF,1.6,60,0.4,a\nm,1.8,80,,b\n";
        let f = parse_subjects("t.csv", text, Some("team"), false).unwrap();
        assert_eq!(f.subjects.len(), 2);
        assert_eq!(f.subjects[0].thigh_m, Some(0.4));
        assert_eq!(f.subjects[1].thigh_m, None);
        assert_eq!(f.subjects[1].group.as_deref(), Some("b"));
        let bad = "sex,stature_m,body_mass_kg\nmale,1.8,80\nmale,x,80\n,1.7,\n";
        match parse_subjects("b.csv", bad, None, false) {
            Err(SubjectsError::BadRows { rows, .. }) => {
                assert_eq!(rows.iter().map(|r| r.line).collect::<Vec<_>>(), [3, 4]);
                assert!(rows[1].message.contains("sex missing"));
                assert!(rows[1].message.contains("body_mass_kg missing"));
            }
            other => panic!("{other:?}"),
        }
        let f = parse_subjects("b.csv", bad, None, true).unwrap();
        assert_eq!((f.subjects.len(), f.skipped.len()), (1, 2));
        assert!(parse_subjects("c.csv", "sex,stature\n", None, false).is_err());
    }

    #[test]
    fn subjects_file_structure_errors_name_file_line_and_column() {
        // Issue 17 item 7: a second stature_m (first won), a row with an extra field and both
        // mass columns were all accepted.
        let e = parse_subjects(
            "s.csv",
            "sex,stature_m,mass_kg,stature_m\nm,1.8,80,1.2\n",
            None,
            false,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("s.csv line 1, column 4") && e.contains("'stature_m' appears twice"),
            "{e}"
        );
        let e = parse_subjects(
            "s.csv",
            "sex,stature_m,mass_kg\nm,1.8,80\nf,1.6,60,7\n",
            None,
            true,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("s.csv line 3") && e.contains("4 fields") && e.contains("has 3"),
            "{e}"
        );
        let e = parse_subjects(
            "s.csv",
            "sex,stature_m,mass_kg,body_mass_kg\nm,1.8,80,81\n",
            None,
            false,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("s.csv") && e.contains("'body_mass_kg' and 'mass_kg'"),
            "{e}"
        );
        let e = parse_subjects("s.csv", "sex,stature_m,mass_kg\nm,1.8,\"80\n", None, false)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.csv line 2, column 3") && e.contains("not closed"),
            "{e}"
        );
        // Numbers in the row messages are compact.
        let e = parse_subjects("s.csv", "sex,stature_m,mass_kg\nm,1.8,1e308\n", None, false)
            .unwrap_err()
            .to_string();
        assert!(e.contains("body_mass_kg 1e308 kg"), "{e}");
    }
}
