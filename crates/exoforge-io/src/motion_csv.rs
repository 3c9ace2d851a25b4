//! A motion from a plain CSV: a time base and channels whose names carry their unit.
//!
//! Columns (case-sensitive):
//! - time base: `time_s`, or `gait_cycle_pct` (one cycle, 0–100 %; needs the cycle duration;
//!   a final 100 % row repeating 0 % is dropped);
//! - angles `<coordinate>[_r|_l]_<deg|rad>` with the coordinates `hip_flexion`, `knee_flexion`,
//!   `ankle_dorsiflexion`, `shoulder_flexion`, `elbow_flexion`, `wrist_flexion` (sided; without a
//!   side suffix they are the right side) and `trunk_flexion`, `pelvis_tilt` (unsided);
//! - positions `<name>_m`: `hip_x[_r|_l]`, `hip_y[_r|_l]`, `pelvis_tx`, `pelvis_ty`, `pelvis_tz`;
//! - ground reaction on a foot: `grf_x[_r|_l]_N`, `grf_y…_N` (required together), `grf_z…_N`,
//!   `cop_x…_m`, `cop_y…_m`, `cop_z…_m`, `free_moment…_Nm` (optional, default 0).
//!
//! Any other column is an error naming it, so a misspelt unit is never ignored silently.

use crate::csv_table::{CsvTable, TableError};
use exoforge_core::motion::{GroundReactionTrack, Motion, MotionError, Side};
use std::path::Path;

/// Errors reading a motion CSV; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum MotionCsvError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The CSV breaks [`crate::csv_table`]'s rules (unknown column, bad number, …).
    #[error(transparent)]
    Table(#[from] TableError),
    /// The columns do not make a motion: no or two time bases, an incomplete ground reaction,
    /// a loaded foot without CoP, …
    #[error("{file}: {message}")]
    Layout {
        /// The file's name.
        file: String,
        /// What is wrong, naming the column (and line).
        message: String,
    },
    /// A value out of its allowed range (time not increasing, cycle % outside 0–100, angle
    /// beyond ±360°).
    #[error("{file} line {line}, column '{column}': {} {problem}", crate::number::compact(*value))]
    Value {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// The column's name.
        column: String,
        /// The value as read (in the column's unit).
        value: f64,
        /// What is wrong with it and what is allowed.
        problem: String,
    },
    /// The assembled motion fails [`Motion::validate`] (finite values, ≥ 3 samples, …).
    #[error("{file}: {source}")]
    Motion {
        /// The file's name.
        file: String,
        /// The motion's own check.
        source: MotionError,
    },
}

const SIDED_ANGLES: [&str; 6] = [
    "hip_flexion",
    "knee_flexion",
    "ankle_dorsiflexion",
    "shoulder_flexion",
    "elbow_flexion",
    "wrist_flexion",
];
const UNSIDED_ANGLES: [&str; 2] = ["trunk_flexion", "pelvis_tilt"];
const SIDED_POSITIONS: [&str; 2] = ["hip_x", "hip_y"];
const UNSIDED_POSITIONS: [&str; 3] = ["pelvis_tx", "pelvis_ty", "pelvis_tz"];
const GROUND: [(&str, &str); 7] = [
    ("grf_x", "N"),
    ("grf_y", "N"),
    ("grf_z", "N"),
    ("cop_x", "m"),
    ("cop_y", "m"),
    ("cop_z", "m"),
    ("free_moment", "Nm"),
];
const MAX_ANGLE_DEG: f64 = 360.0;

/// What a column holds.
enum Column {
    Angle { channel: String, to_rad: f64 },
    Position { channel: String },
    Ground { side: Side, quantity: usize },
}

/// `stem`, `stem_r` or `stem_l` followed by `_unit`: the side (right if absent).
fn split_side(name: &str, stem: &str, unit: &str) -> Option<Side> {
    let rest = name
        .strip_prefix(stem)?
        .strip_suffix(unit)?
        .strip_suffix('_')?;
    match rest {
        "" | "_r" => Some(Side::Right),
        "_l" => Some(Side::Left),
        _ => None,
    }
}

fn classify(name: &str) -> Option<Column> {
    for stem in SIDED_ANGLES {
        for (unit, to_rad) in [("deg", std::f64::consts::PI / 180.0), ("rad", 1.0)] {
            if let Some(side) = split_side(name, stem, unit) {
                return Some(Column::Angle {
                    channel: format!("{stem}{}", side.suffix()),
                    to_rad,
                });
            }
        }
    }
    for stem in UNSIDED_ANGLES {
        for (unit, to_rad) in [("deg", std::f64::consts::PI / 180.0), ("rad", 1.0)] {
            if name == format!("{stem}_{unit}") {
                return Some(Column::Angle {
                    channel: stem.into(),
                    to_rad,
                });
            }
        }
    }
    for stem in SIDED_POSITIONS {
        if let Some(side) = split_side(name, stem, "m") {
            return Some(Column::Position {
                channel: format!("{stem}{}", side.suffix()),
            });
        }
    }
    if let Some(stem) = UNSIDED_POSITIONS.iter().find(|s| name == format!("{s}_m")) {
        return Some(Column::Position {
            channel: stem.to_string(),
        });
    }
    GROUND
        .iter()
        .enumerate()
        .find_map(|(quantity, (stem, unit))| {
            split_side(name, stem, unit).map(|side| Column::Ground { side, quantity })
        })
}

fn layout(file: &str, message: impl Into<String>) -> MotionCsvError {
    MotionCsvError::Layout {
        file: file.into(),
        message: message.into(),
    }
}

/// Parses a motion CSV. `cycle_duration_s` gives the duration of a `gait_cycle_pct` cycle
/// (default 1 s, enough for static use).
pub fn parse_motion_csv(
    file: &str,
    text: &str,
    cycle_duration_s: Option<f64>,
) -> Result<Motion, MotionCsvError> {
    let table = CsvTable::parse(file, text)?;
    let (mut time_s, period_s, pct) = match (
        table.has_column("time_s"),
        table.has_column("gait_cycle_pct"),
    ) {
        (true, false) => (table.numbers("time_s")?, None, None),
        (false, true) => {
            let pct = table.numbers("gait_cycle_pct")?;
            if let Some(row) = pct.iter().position(|p| !(0.0..=100.0).contains(p)) {
                return Err(MotionCsvError::Value {
                    file: file.into(),
                    line: table.line(row),
                    column: "gait_cycle_pct".into(),
                    value: pct[row],
                    problem: "is outside 0–100 %".into(),
                });
            }
            let duration = cycle_duration_s.unwrap_or(1.0);
            if !(duration.is_finite() && duration > 0.0 && duration <= 60.0) {
                return Err(layout(
                    file,
                    format!(
                        "cycle duration {} s; allowed: 0 < T ≤ 60 s",
                        crate::number::compact(duration)
                    ),
                ));
            }
            (
                pct.iter().map(|p| p / 100.0 * duration).collect::<Vec<_>>(),
                Some(duration),
                Some(pct),
            )
        }
        (true, true) => {
            return Err(layout(
                file,
                "both 'time_s' and 'gait_cycle_pct' given; give one time base",
            ))
        }
        (false, false) => {
            return Err(layout(
                file,
                "no time base: add a 'time_s' or a 'gait_cycle_pct' column",
            ))
        }
    };
    let n = table.len();
    if let Some(row) = (1..n).find(|&i| time_s[i] <= time_s[i - 1]) {
        let (column, value) = match &pct {
            Some(p) => ("gait_cycle_pct", p[row]),
            None => ("time_s", time_s[row]),
        };
        return Err(MotionCsvError::Value {
            file: file.into(),
            line: table.line(row),
            column: column.into(),
            value,
            problem: "does not increase (time must be strictly increasing)".into(),
        });
    }
    // A periodic cycle given from 0 to 100 % repeats its first sample: drop the last one.
    let mut rows = n;
    if let (Some(period), Some(p)) = (period_s, &pct) {
        if n > 1 && p[n - 1] >= 100.0 && p[0] <= 0.0 {
            rows = n - 1;
            time_s.truncate(rows);
        }
        if rows > 0 && time_s[rows - 1] - time_s[0] >= period {
            return Err(layout(
                file,
                "the gait-cycle samples span more than one cycle",
            ));
        }
    }
    let mut motion = Motion {
        name: file.into(),
        source: format!("CSV file {file}"),
        time_s,
        period_s,
        ..Default::default()
    };
    let mut ground: Vec<(Side, [Option<Vec<f64>>; 7])> = Vec::new();
    for header in table.headers() {
        if header == "time_s" || header == "gait_cycle_pct" {
            continue;
        }
        let Some(kind) = classify(header) else {
            return Err(layout(
                file,
                format!("unknown column '{header}': expected <coordinate>[_r|_l]_deg|rad ({}, {}), positions (hip_x_m, hip_y_m, pelvis_tx_m, …) or ground reactions (grf_x_N, grf_y_N, cop_x_m, …)", SIDED_ANGLES.join(", "), UNSIDED_ANGLES.join(", ")),
            ));
        };
        // Ground-reaction cells may be empty where the foot is off the plate (checked below).
        let mut values = match kind {
            Column::Ground { .. } => table
                .optional_numbers(header)?
                .into_iter()
                .map(|v| v.unwrap_or(f64::NAN))
                .collect(),
            _ => table.numbers(header)?,
        };
        values.truncate(rows);
        match kind {
            Column::Angle { channel, to_rad } => {
                if let Some(row) = values
                    .iter()
                    .position(|v| (v * to_rad).to_degrees().abs() > MAX_ANGLE_DEG)
                {
                    return Err(MotionCsvError::Value {
                        file: file.into(),
                        line: table.line(row),
                        column: header.clone(),
                        value: values[row],
                        problem: format!(
                            "is outside ±{MAX_ANGLE_DEG}° (allowed range of a joint angle)"
                        ),
                    });
                }
                values.iter_mut().for_each(|v| *v *= to_rad);
                if motion.angles_rad.insert(channel.clone(), values).is_some() {
                    return Err(layout(
                        file,
                        format!("channel '{channel}' given twice (in degrees and in radians?)"),
                    ));
                }
            }
            Column::Position { channel } => {
                motion.positions_m.insert(channel, values);
            }
            Column::Ground { side, quantity } => {
                let slot = match ground.iter().position(|(s, _)| *s == side) {
                    Some(k) => k,
                    None => {
                        ground.push((side, Default::default()));
                        ground.len() - 1
                    }
                };
                ground[slot].1[quantity] = Some(values);
            }
        }
    }
    for (side, q) in ground {
        let (Some(_), Some(fy)) = (&q[0], &q[1]) else {
            return Err(layout(
                file,
                format!(
                    "ground reaction of the {side:?} foot needs both grf_x…_N and grf_y…_N columns"
                ),
            ));
        };
        let suffix = if side == Side::Left { "_l" } else { "" };
        // An empty cell counts as zero off the plate (vertical force ≤ 0 or empty); in contact
        // the force and the CoP must be given.
        let zero = vec![0.0; rows];
        for i in 0..rows {
            let contact = fy[i] > 0.0;
            for (k, (stem, unit)) in GROUND.iter().enumerate().take(4) {
                let missing =
                    q[k].as_ref().is_some_and(|v| v[i].is_nan()) || (k == 3 && q[3].is_none());
                if contact && missing {
                    return Err(MotionCsvError::Layout {
                        file: file.into(),
                        message: format!("line {}: column '{stem}{suffix}_{unit}' is empty or missing while the foot is loaded (grf_y = {} N)", table.line(i), crate::number::compact(fy[i])),
                    });
                }
            }
        }
        let clean = |v: &Vec<f64>| {
            v.iter()
                .map(|x| if x.is_nan() { 0.0 } else { *x })
                .collect::<Vec<_>>()
        };
        let q: Vec<Vec<f64>> = q
            .iter()
            .map(|c| c.as_ref().map_or_else(|| zero.clone(), clean))
            .collect();
        let (fx, fy, get) = (&q[0], &q[1], |k: usize| &q[k]);
        motion.ground.push(GroundReactionTrack {
            side,
            force_n: (0..rows).map(|i| [fx[i], fy[i], get(2)[i]]).collect(),
            cop_m: (0..rows)
                .map(|i| [get(3)[i], get(4)[i], get(5)[i]])
                .collect(),
            free_moment_nm: get(6).clone(),
        });
    }
    motion.validate().map_err(|source| MotionCsvError::Motion {
        file: file.into(),
        source,
    })?;
    Ok(motion)
}

/// Reads a motion CSV from disk.
pub fn read_motion_csv(
    path: &Path,
    cycle_duration_s: Option<f64>,
) -> Result<Motion, MotionCsvError> {
    let text = crate::input::read_text(path)?;
    parse_motion_csv(&path.display().to_string(), &text, cycle_duration_s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bundled::{EXAMPLE_WALKING, EXAMPLE_WALKING_STRIDE_S};
    use exoforge_core::motion::{fill_derivatives, Differentiation};

    #[test]
    fn periodic_cycle_derivatives_of_a_sine() {
        // hip = 30° sin(2π pct/100) over a 1.2 s cycle, 0..100 % in 2 % steps.
        let mut text = String::from(
            "gait_cycle_pct,hip_flexion_deg,knee_flexion_deg,ankle_dorsiflexion_rad\n",
        );
        for k in 0..=50 {
            let pct = 2.0 * k as f64;
            text += &format!(
                "{pct},{},10,0\n",
                30.0 * (2.0 * std::f64::consts::PI * pct / 100.0).sin()
            );
        }
        let mut m = parse_motion_csv("m.csv", &text, Some(1.2)).unwrap();
        assert_eq!(m.len(), 50, "the 100 % row repeats 0 % and is dropped");
        fill_derivatives(&mut m, Differentiation::FiniteDifferences).unwrap();
        let w = 2.0 * std::f64::consts::PI / 1.2;
        let amp = 30f64.to_radians();
        for (i, t) in m.time_s.iter().enumerate() {
            let [_, qd, qdd] = m.coordinate("hip_flexion_r", i).unwrap();
            assert!(
                (qd - amp * w * (w * t).cos()).abs() < 0.01 * amp * w,
                "q̇ at {t}"
            );
            assert!(
                (qdd + amp * w * w * (w * t).sin()).abs() < 0.02 * amp * w * w,
                "q̈ at {t}"
            );
        }
        // The Fourier low-pass is exact for a pure sine.
        let mut m = parse_motion_csv("m.csv", &text, Some(1.2)).unwrap();
        fill_derivatives(&mut m, Differentiation::LowPass { cutoff_hz: 6.0 }).unwrap();
        for (i, t) in m.time_s.iter().enumerate() {
            let [_, qd, _] = m.coordinate("hip_flexion_r", i).unwrap();
            assert!((qd - amp * w * (w * t).cos()).abs() < 1e-9, "q̇ at {t}");
        }
    }

    #[test]
    fn sides_units_and_ground_columns() {
        let text = "time_s,hip_flexion_l_rad,knee_flexion_r_deg,trunk_flexion_deg,hip_x_m,grf_x_l_N,grf_y_l_N,cop_x_l_m\n\
                    0,0.1,10,5,0.0,1,700,0.1\n0.01,0.2,11,5,0.01,2,710,0.11\n0.02,0.3,12,5,0.02,3,720,0.12\n";
        let m = parse_motion_csv("m.csv", text, None).unwrap();
        assert_eq!(m.angle("hip_flexion_l").unwrap()[2], 0.3);
        assert!((m.angle("knee_flexion_r").unwrap()[0] - 10f64.to_radians()).abs() < 1e-15);
        assert!(m.angle("trunk_flexion").is_some() && m.position("hip_x_r").is_some());
        let g = m.ground(Side::Left).unwrap();
        assert_eq!(g.force_n[1], [2.0, 710.0, 0.0]);
        assert_eq!(g.cop_m[2], [0.12, 0.0, 0.0]);
    }

    #[test]
    fn bundled_example_walking_reads_with_comment_lines() {
        let m = parse_motion_csv(
            EXAMPLE_WALKING.name,
            EXAMPLE_WALKING.text,
            Some(EXAMPLE_WALKING_STRIDE_S),
        )
        .unwrap();
        assert_eq!(m.len(), 69);
        assert!((m.angle("hip_flexion_r").unwrap()[0] - 12.8f64.to_radians()).abs() < 1e-12);
        assert!((m.angle("trunk_flexion").unwrap()[0] + 6.8f64.to_radians()).abs() < 1e-12);
        // Line numbers count the comment lines: a bad cell on data row 1 is on line 5.
        let bad = EXAMPLE_WALKING.text.replacen("0.000,12.8", "0.000,x", 1);
        let e = parse_motion_csv("w.csv", &bad, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 5"), "{e}");
        // With a 6 Hz Fourier low-pass the angles move little and the accelerations follow
        // Winter's own (Table A.4, from his filtered markers).
        let mut f = m.clone();
        fill_derivatives(&mut f, Differentiation::LowPass { cutoff_hz: 6.0 }).unwrap();
        let w = crate::bundled::WinterAppendixA::load().unwrap();
        let a4 = w.joint(crate::bundled::WinterJoint::Knee);
        let mut err2 = 0.0;
        for k in 0..m.len() {
            let [q, _, qdd] = f.coordinate("knee_flexion_r", k).unwrap();
            assert!((m.angle("knee_flexion_r").unwrap()[k] - q).abs() < 3f64.to_radians());
            err2 += (qdd - a4.alpha_radps2[27 + k]).powi(2);
        }
        let rms = (err2 / m.len() as f64).sqrt();
        let peak = a4.alpha_radps2[27..96]
            .iter()
            .fold(0.0f64, |p, a| p.max(a.abs()));
        assert!(
            rms < 0.15 * peak,
            "knee q̈ RMS {rms:.1} rad/s² vs Winter peak {peak:.1}"
        );
    }

    #[test]
    fn bad_files_name_the_problem() {
        let err = |text: &str| {
            parse_motion_csv("m.csv", text, None)
                .unwrap_err()
                .to_string()
        };
        assert!(err("hip_flexion_deg\n1\n").contains("no time base"));
        let e = err("time_s,hip_flexion_deg,knee_flexion_degrees\n0,1,2\n0.1,1,2\n0.2,1,2\n");
        assert!(e.contains("unknown column 'knee_flexion_degrees'"), "{e}");
        let e = err("time_s,hip_flexion_deg\n0,1\n0.1,1\n0.1,1\n");
        assert!(
            e.contains("line 4") && e.contains("strictly increasing"),
            "{e}"
        );
        let e = err("time_s,hip_flexion_deg\n0,1\n0.1,NaN\n0.2,1\n");
        assert!(e.contains("line 3") && e.contains("hip_flexion_deg"), "{e}");
        let e = err("time_s,knee_flexion_deg\n0,1\n0.1,2000\n0.2,1\n");
        assert!(e.contains("2000") && e.contains("±360"), "{e}");
        let e = err("gait_cycle_pct,hip_flexion_deg\n0,1\n50,1\n120,1\n");
        assert!(e.contains("0–100"), "{e}");
        let e = err("gait_cycle_pct,hip_flexion_deg\n0,1\n50,1\n100,1\n");
        assert!(e.contains("2 samples") || e.contains("at least 3"), "{e}");
        let e = err("time_s,hip_flexion_deg,hip_flexion_rad\n0,1,1\n0.1,1,1\n0.2,1,1\n");
        assert!(e.contains("given twice"), "{e}");
        let e = err("time_s,hip_flexion_deg,grf_y_N\n0,1,1\n0.1,1,1\n0.2,1,1\n");
        assert!(e.contains("grf_x"), "{e}");
        // Empty GRF cells off the plate are zero; a loaded row needs its CoP.
        let ok = "time_s,hip_flexion_deg,hip_x_m,hip_y_m,grf_x_N,grf_y_N,cop_x_m\n0,1,0,0.9,,,\n0.1,1,0.1,0.9,5,600,0.2\n0.2,1,0.2,0.9,6,610,0.21\n";
        let m = parse_motion_csv("m.csv", ok, None).unwrap();
        assert_eq!(m.ground(Side::Right).unwrap().force_n[0], [0.0, 0.0, 0.0]);
        let bad = ok.replace("600,0.2", "600,");
        let e = err(&bad);
        assert!(
            e.contains("line 3") && e.contains("cop_x_m") && e.contains("600"),
            "{e}"
        );
    }

    #[test]
    fn duplicate_columns_and_cut_files_are_errors_with_line_and_column() {
        // A second time_s or hip_x_m was ignored or silently replaced the first.
        let err = |text: &str| {
            parse_motion_csv("m.csv", text, None)
                .unwrap_err()
                .to_string()
        };
        let e = err("time_s,hip_flexion_deg,time_s\n0,1,5\n0.1,1,6\n0.2,1,7\n");
        assert!(
            e.contains("m.csv line 1, column 3") && e.contains("twice"),
            "{e}"
        );
        let e = err("time_s,hip_x_m,hip_x_m\n0,1,5\n0.1,1,6\n0.2,1,7\n");
        assert!(
            e.contains("column 3") && e.contains("'hip_x_m' appears twice"),
            "{e}"
        );
        let e = err("time_s,hip_flexion_deg\n0,1\n0.1,1\n0.2,\"1");
        assert!(
            e.contains("m.csv line 4, column 2") && e.contains("not closed"),
            "{e}"
        );
        // Numbers in messages are compact (not a 309-digit decimal).
        let e = err("time_s,hip_flexion_deg\n0,1\n0.1,1e308\n0.2,1\n");
        assert!(
            e.contains("'hip_flexion_deg': 1e308 is outside ±360°"),
            "{e}"
        );
    }
}
