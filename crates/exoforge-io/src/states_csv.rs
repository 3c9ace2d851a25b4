//! Joint states for inverse dynamics: a CSV with, for every movable joint `J` of the model,
//! columns `q_J`, `qd_J`, `qdd_J` (rad, rad/s, rad/s² for revolute joints; m, m/s, m/s² for
//! prismatic ones), one row per state, and optionally `time_s`. Any other column (a misspelt
//! joint, a joint the model does not have) is an error naming it, and so is a column given
//! twice (the rules of [`crate::csv_table`]).

use crate::csv_table::{CsvTable, TableError};
use std::path::Path;

/// The states of one file, row-major: `q[row][joint]` in the order of the joint names given.
#[derive(Clone, Debug, PartialEq)]
pub struct JointStates {
    /// Joint positions per row (rad or m), from the `q_J` columns.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities per row (rad/s or m/s), from `qd_J`; zero where the column is absent.
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations per row (rad/s² or m/s²), from `qdd_J`; zero where absent.
    pub qdd: Vec<Vec<f64>>,
}

impl JointStates {
    /// Number of states (rows).
    pub fn len(&self) -> usize {
        self.q.len()
    }
    /// True when the file has no rows.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }
}

/// Errors reading a states file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum StatesError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The CSV breaks [`crate::csv_table`]'s rules (unknown or repeated column, bad number).
    #[error(transparent)]
    Table(#[from] TableError),
    /// A needed `q_J`/`qd_J`/`qdd_J` column is absent.
    #[error("{file}: missing column(s) {}; the model's joints need q_J, qd_J, qdd_J for each of: {}", missing.join(", "), joints.join(", "))]
    MissingColumns {
        /// The file's name.
        file: String,
        /// The absent column names.
        missing: Vec<String>,
        /// The model's movable joints.
        joints: Vec<String>,
    },
    /// The file has a header but no data rows.
    #[error("{file}: no data rows")]
    Empty {
        /// The file's name.
        file: String,
    },
}

/// Which columns a computation needs: positions only (gravity, mass matrix) or full states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Needed {
    /// Only `q_J` is required; `qd_J`/`qdd_J` default to zero.
    Positions,
    /// `q_J`, `qd_J` and `qdd_J` are all required.
    States,
}

/// Reads the states of `joints` from the CSV text `text` (`file` names it in errors). With
/// [`Needed::Positions`] the `qd_J`/`qdd_J` columns are optional (zero when absent).
pub fn parse_states(
    file: &str,
    text: &str,
    joints: &[&str],
    needed: Needed,
) -> Result<JointStates, StatesError> {
    let table = CsvTable::parse(file, text)?;
    let column = |prefix: &str, joint: &str| format!("{prefix}_{joint}");
    let known = |name: &str| {
        name == "time_s"
            || ["q", "qd", "qdd"]
                .iter()
                .any(|p| joints.iter().any(|j| name == column(p, j)))
    };
    table.check_columns(
        known,
        &format!(
            "time_s and q_J, qd_J, qdd_J for the model's joints J: {}",
            joints.join(", ")
        ),
    )?;
    let prefixes: &[&str] = match needed {
        Needed::Positions => &["q"],
        Needed::States => &["q", "qd", "qdd"],
    };
    let missing: Vec<String> = joints
        .iter()
        .flat_map(|j| prefixes.iter().map(move |p| column(p, j)))
        .filter(|c| !table.has_column(c))
        .collect();
    if !missing.is_empty() {
        return Err(StatesError::MissingColumns {
            file: file.into(),
            missing,
            joints: joints.iter().map(|j| j.to_string()).collect(),
        });
    }
    if table.is_empty() {
        return Err(StatesError::Empty { file: file.into() });
    }
    let read = |prefix: &str| -> Result<Vec<Vec<f64>>, StatesError> {
        let columns: Vec<Vec<f64>> = joints
            .iter()
            .map(|j| {
                let name = column(prefix, j);
                if table.has_column(&name) {
                    table.numbers(&name)
                } else {
                    Ok(vec![0.0; table.len()])
                }
            })
            .collect::<Result<_, _>>()?;
        Ok((0..table.len())
            .map(|row| columns.iter().map(|c| c[row]).collect())
            .collect())
    };
    Ok(JointStates {
        q: read("q")?,
        qd: read("qd")?,
        qdd: read("qdd")?,
    })
}

/// Reads a states file from disk.
pub fn read_states(
    path: &Path,
    joints: &[&str],
    needed: Needed,
) -> Result<JointStates, StatesError> {
    let text = crate::input::read_text(path)?;
    parse_states(&path.display().to_string(), &text, joints, needed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_are_read_in_joint_order() {
        let text =
            "qd_b,q_a,q_b,qd_a,qdd_a,qdd_b,time_s\n2,0.1,0.2,1,10,20,0\n3,0.3,0.4,1.5,11,21,0.1\n";
        let s = parse_states("s.csv", text, &["a", "b"], Needed::States).unwrap();
        assert_eq!(s.q, vec![vec![0.1, 0.2], vec![0.3, 0.4]]);
        assert_eq!(s.qd[1], vec![1.5, 3.0]);
        assert_eq!(s.qdd[0], vec![10.0, 20.0]);
    }

    #[test]
    fn missing_columns_and_bad_numbers_are_named() {
        let err = parse_states("s.csv", "q_a,qd_a\n1,2\n", &["a"], Needed::States)
            .unwrap_err()
            .to_string();
        assert!(err.contains("qdd_a") && err.contains("s.csv"), "{err}");
        let err = parse_states(
            "s.csv",
            "q_a,qd_a,qdd_a\n1,2,3\n1,NaN,3\n",
            &["a"],
            Needed::States,
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("line 3") && err.contains("qd_a") && err.contains("NaN"),
            "{err}"
        );
        let err = parse_states("s.csv", "q_a,qd_a,qdd_a\n1,,3\n", &["a"], Needed::States)
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 2"), "{err}");
        let err = parse_states("s.csv", "q_a,qd_a,qdd_a\n", &["a"], Needed::States)
            .unwrap_err()
            .to_string();
        assert!(err.contains("no data rows"), "{err}");
        assert!(parse_states("s.csv", "q_a,qd_a,qdd_a\n1,2\n", &["a"], Needed::States).is_err());
        // Positions only: q is enough.
        let s = parse_states("s.csv", "q_a\n1\n", &["a"], Needed::Positions).unwrap();
        assert_eq!((s.q[0][0], s.qd[0][0]), (1.0, 0.0));
    }

    #[test]
    fn duplicate_and_unknown_columns_are_rejected() {
        // Issue 17 item 7: a second q_joint2 was silently ignored (first wins), and so was a
        // column for a joint the model does not have.
        let names = ["joint1", "joint2"];
        let ok = "q_joint1,q_joint2\n0.1,0.2\n";
        assert!(parse_states("s.csv", ok, &names, Needed::Positions).is_ok());
        let dup = "q_joint1,q_joint2,q_joint2\n0.1,0.2,0.3\n";
        let e = parse_states("s.csv", dup, &names, Needed::Positions)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.csv line 1, column 3") && e.contains("'q_joint2' appears twice"),
            "{e}"
        );
        let unknown = "q_joint1,q_joint2,q_joint3\n0.1,0.2,0.3\n";
        let e = parse_states("s.csv", unknown, &names, Needed::Positions)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("column 3")
                && e.contains("unknown column 'q_joint3'")
                && e.contains("joint1, joint2"),
            "{e}"
        );
    }
}
