//! IMU recordings as CSV → segment orientations → joint angles as a [`Motion`]
//! (computation in [`exoforge_core::motion::imu`]; conventions there).
//!
//! Columns (case-sensitive), after `time_s` (strictly increasing; an optional `frame` column is
//! ignored), per segment `<seg>` = `pelvis`, `trunk`, `thigh_r`, `shank_r`, `foot_r`, `thigh_l`,
//! `shank_l`, `foot_l`, one of:
//! - orientation as a unit quaternion (sensor → navigation frame, w first): `<seg>_qw`, `<seg>_qx`,
//!   `<seg>_qy`, `<seg>_qz` (its norm must be 1 ± 0.01; it is normalised);
//! - orientation as Euler angles `<seg>_roll_<u>`, `<seg>_pitch_<u>`, `<seg>_yaw_<u>` (`u` = `deg`
//!   or `rad`; φ about x, θ about y, ψ about z) composed in [`ImuOptions::euler`] order (default the
//!   paper's eq. 1, `Rx(φ)·Ry(θ)·Rz(ψ)`);
//! - raw streams: `<seg>_gyro_{x,y,z}_<radps|degps>`, `<seg>_acc_{x,y,z}_<mps2|g>` (specific force:
//!   +1 g up at rest), optionally `<seg>_mag_{x,y,z}_<uT|nT|mT|G>` (only the direction is used),
//!   filtered by [`ImuOptions::filter`] (Madgwick or Mahony, NWU navigation frame) from an initial
//!   orientation given by the first sample's accelerometer (and magnetometer); orientation `k` is
//!   the estimate after the sample at `time_s[k]`: one filter step with Δt = `time_s[k] −
//!   time_s[k−1]`, the mean of the gyroscope samples k − 1 and k (trapezoidal rule) and the
//!   accelerometer (magnetometer) sample k.
//!
//! Any other column is an error naming it. Joint angles (`hip_flexion_r` …, `trunk_flexion`,
//! `pelvis_tilt`, rad) are computed for every joint whose two segments are present; by default
//! after a standing calibration over the first 0.5 s ([`ImuOptions::standing`]) with the walking
//! direction taken from the pelvis sensor's x axis ([`Heading`]). All orientations must share one
//! navigation frame; raw streams without a magnetometer do not, and need a
//! [`HeadingAlignment`] per segment (else the file is refused).

use crate::csv_table::{CsvTable, TableError};
use crate::number::compact;
use exoforge_core::motion::imu::{
    angle_channels, heading_correction, initial_orientation, mean_orientation, rotation_from_euler,
    standing_frame, Calibration, EulerSequence, Madgwick, Mahony, Orientation, SEGMENTS,
};
use exoforge_core::motion::{Motion, MotionError};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

/// Errors reading an IMU CSV; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ImuCsvError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The CSV breaks [`crate::csv_table`]'s rules (unknown column, bad number, …).
    #[error(transparent)]
    Table(#[from] TableError),
    /// The columns or options do not make orientations: no `time_s`, a segment with mixed or
    /// incomplete column sets, an unusable heading or standing window, a missing alignment.
    #[error("{file}: {message}")]
    Layout {
        /// The file's name.
        file: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// A value out of its allowed range (time not increasing, quaternion norm not 1 ± 0.01).
    #[error("{file} line {line}, column '{column}': {value} {problem}")]
    Value {
        /// The file's name.
        file: String,
        /// The row's line (1-based).
        line: u64,
        /// The column's name.
        column: String,
        /// The value as printed in the message.
        value: String,
        /// What is wrong with it and what is allowed.
        problem: String,
    },
    /// The joint-angle motion fails [`Motion::validate`].
    #[error("{file}: {source}")]
    Motion {
        /// The file's name.
        file: String,
        /// The motion's own check.
        source: MotionError,
    },
}

/// The anatomical walking direction (the x axis of the standing frame).
#[derive(Clone, Debug, PartialEq)]
pub enum Heading {
    /// The horizontal part of this sensor axis of this segment (in the standing window, or at
    /// the first sample without a standing calibration).
    SensorAxis {
        /// The segment whose sensor gives the direction (e.g. `pelvis`).
        segment: String,
        /// The sensor-frame axis (x, y, z), e.g. (1, 0, 0) for the sensor's x axis.
        axis: [f64; 3],
    },
    /// The horizontal direction at this angle (rad) from the navigation x axis, counter-clockwise
    /// about up (for NWU: 0 = north, π/2 = west).
    Azimuth(f64),
}

/// The orientation filter for raw streams.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OrientationFilter {
    /// Gain β (rad/s).
    Madgwick {
        /// Gradient-descent gain β (rad/s; default 0.1).
        beta: f64,
    },
    /// Gains K_p (rad/s), K_i (rad/s²).
    Mahony {
        /// Proportional gain K_p (rad/s).
        kp: f64,
        /// Integral gain K_i (rad/s²).
        ki: f64,
    },
}

/// Options of [`parse_imu_csv`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImuOptions {
    /// Order of Euler-angle columns.
    pub euler: EulerSequence,
    /// Standing trial: samples from `.0` to `.1` seconds after the first sample (inclusive).
    /// `None`: the orientations are already anatomical segment frames (x anterior, y superior,
    /// z right) and are used as they are.
    pub standing: Option<(f64, f64)>,
    /// The walking direction (default: the pelvis sensor's x axis).
    pub heading: Heading,
    /// The navigation frame's up axis (z for NWU and ENU; raw streams are filtered in NWU).
    pub nav_up: [f64; 3],
    /// Filter for raw streams (default Madgwick, β = 0.1 rad/s).
    pub filter: OrientationFilter,
    /// Use magnetometer columns when present.
    pub use_magnetometer: bool,
    /// Heading alignment of sensors without a common heading reference, by segment (required for
    /// raw streams without a magnetometer, except the [`Heading::SensorAxis`] segment, whose
    /// navigation frame is the reference).
    pub align_headings: BTreeMap<String, HeadingAlignment>,
}

/// A sensor axis whose direction during the standing trial is known in anatomical coordinates
/// (x anterior, y superior, z right; only the horizontal part matters), e.g. a sensor strapped
/// to the lateral side of the right thigh with its z axis pointing out: axis (0, 0, 1),
/// direction (0, 0, 1).
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingAlignment {
    /// The sensor-frame axis (x, y, z).
    pub sensor_axis: [f64; 3],
    /// Its direction in anatomical coordinates during the standing trial.
    pub anatomical_direction: [f64; 3],
}

impl Default for ImuOptions {
    fn default() -> Self {
        Self {
            euler: EulerSequence::XyzPaper,
            standing: Some((0.0, 0.5)),
            heading: Heading::SensorAxis {
                segment: "pelvis".into(),
                axis: [1.0, 0.0, 0.0],
            },
            nav_up: [0.0, 0.0, 1.0],
            filter: OrientationFilter::Madgwick { beta: 0.1 },
            use_magnetometer: true,
            align_headings: BTreeMap::new(),
        }
    }
}

/// Segment orientations (sensor → navigation frame) on a time base.
#[derive(Clone, Debug, PartialEq)]
pub struct ImuOrientations {
    /// Sample times (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Orientation per sample of each segment present (`pelvis`, `thigh_r`, …).
    pub segments: BTreeMap<String, Vec<Orientation>>,
    /// How each segment's orientation was obtained (for the Motion's provenance).
    pub kinds: BTreeMap<String, &'static str>,
}

/// One segment's columns: quaternion (w, x, y, z), Euler (φ, θ, ψ) with their factor to rad,
/// gyroscope, accelerometer, magnetometer (x, y, z) with their factor to SI.
#[derive(Default)]
struct Columns {
    quaternion: [Option<String>; 4],
    euler: [Option<(String, f64)>; 3],
    gyro: [Option<(String, f64)>; 3],
    acc: [Option<(String, f64)>; 3],
    mag: [Option<(String, f64)>; 3],
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn layout(file: &str, message: impl Into<String>) -> ImuCsvError {
    ImuCsvError::Layout {
        file: file.into(),
        message: message.into(),
    }
}

/// Files a column under its segment, or says what is allowed.
fn classify(
    file: &str,
    header: &str,
    segments: &mut BTreeMap<String, Columns>,
) -> Result<(), ImuCsvError> {
    let unknown = || {
        layout(
            file,
            format!(
                "unknown column '{header}': expected time_s, frame or <segment>_qw|qx|qy|qz, <segment>_roll|pitch|yaw_deg|rad, \
                 <segment>_gyro_x|y|z_radps|degps, <segment>_acc_x|y|z_mps2|g, <segment>_mag_x|y|z_uT|nT|mT|G with <segment> one of {}",
                SEGMENTS.join(", ")
            ),
        )
    };
    let Some(segment) = SEGMENTS
        .iter()
        .find(|s| header.strip_prefix(**s).is_some_and(|r| r.starts_with('_')))
    else {
        return Err(unknown());
    };
    let rest = &header[segment.len() + 1..];
    let c = segments.entry(segment.to_string()).or_default();
    let twice = || {
        layout(
            file,
            format!("column '{header}' given twice (in two units?)"),
        )
    };
    let put = |slot: &mut Option<(String, f64)>, scale: f64| {
        if slot.is_some() {
            return Err(twice());
        }
        *slot = Some((header.to_string(), scale));
        Ok(())
    };
    if let Some(k) = ["qw", "qx", "qy", "qz"].iter().position(|q| *q == rest) {
        if c.quaternion[k].is_some() {
            return Err(twice());
        }
        c.quaternion[k] = Some(header.to_string());
        return Ok(());
    }
    let parts: Vec<&str> = rest.split('_').collect();
    match parts.as_slice() {
        [angle, unit] => {
            let k = ["roll", "pitch", "yaw"]
                .iter()
                .position(|a| a == angle)
                .ok_or_else(unknown)?;
            let scale = match *unit {
                "deg" => PI / 180.0,
                "rad" => 1.0,
                _ => {
                    return Err(layout(
                        file,
                        format!("column '{header}': unit '{unit}' (allowed: deg, rad)"),
                    ))
                }
            };
            put(&mut c.euler[k], scale)
        }
        [stream, axis, unit] => {
            let k = AXES.iter().position(|a| a == axis).ok_or_else(unknown)?;
            let (slot, scale) = match (*stream, *unit) {
                ("gyro", "radps") => (&mut c.gyro[k], 1.0),
                ("gyro", "degps") => (&mut c.gyro[k], PI / 180.0),
                ("acc", "mps2") => (&mut c.acc[k], 1.0),
                ("acc", "g") => (&mut c.acc[k], 9.80665),
                ("mag", "uT" | "nT" | "mT" | "G") => (&mut c.mag[k], 1.0),
                ("gyro", _) => {
                    return Err(layout(
                        file,
                        format!("column '{header}': unit '{unit}' (allowed: radps, degps)"),
                    ))
                }
                ("acc", _) => {
                    return Err(layout(
                        file,
                        format!("column '{header}': unit '{unit}' (allowed: mps2, g)"),
                    ))
                }
                ("mag", _) => {
                    return Err(layout(
                        file,
                        format!("column '{header}': unit '{unit}' (allowed: uT, nT, mT, G)"),
                    ))
                }
                _ => return Err(unknown()),
            };
            put(slot, scale)
        }
        _ => Err(unknown()),
    }
}

/// The complete set of a group of columns, `None` if all absent, an error if some are missing.
fn complete<T: Clone>(
    file: &str,
    segment: &str,
    what: &str,
    names: &[String],
    slots: &[Option<T>],
) -> Result<Option<Vec<T>>, ImuCsvError> {
    let present = slots.iter().filter(|s| s.is_some()).count();
    if present == 0 {
        return Ok(None);
    }
    if present < slots.len() {
        let missing: Vec<&str> = names
            .iter()
            .zip(slots)
            .filter(|(_, s)| s.is_none())
            .map(|(n, _)| n.as_str())
            .collect();
        return Err(layout(
            file,
            format!(
                "segment '{segment}': {what} incomplete, missing {}",
                missing.join(", ")
            ),
        ));
    }
    Ok(Some(slots.iter().flatten().cloned().collect()))
}

fn vectors(table: &CsvTable, columns: &[(String, f64)]) -> Result<Vec<Vector3<f64>>, TableError> {
    let v: Vec<Vec<f64>> = columns
        .iter()
        .map(|(c, s)| table.scaled_numbers(c, *s))
        .collect::<Result<_, _>>()?;
    Ok((0..table.len())
        .map(|i| Vector3::new(v[0][i], v[1][i], v[2][i]))
        .collect())
}

/// Parses the columns into segment orientations (sensor → navigation frame).
pub fn parse_imu_orientations(
    file: &str,
    text: &str,
    options: &ImuOptions,
) -> Result<ImuOrientations, ImuCsvError> {
    let table = CsvTable::parse(file, text)?;
    if !table.has_column("time_s") {
        return Err(layout(file, "no 'time_s' column"));
    }
    let time_s = table.numbers("time_s")?;
    if let Some(row) = (1..time_s.len()).find(|&i| time_s[i] <= time_s[i - 1]) {
        return Err(ImuCsvError::Value {
            file: file.into(),
            line: table.line(row),
            column: "time_s".into(),
            value: time_s[row].to_string(),
            problem: format!(
                "is not after the previous sample ({} s): time must strictly increase",
                time_s[row - 1]
            ),
        });
    }
    let mut columns: BTreeMap<String, Columns> = BTreeMap::new();
    for header in table.headers() {
        if header != "time_s" && header != "frame" {
            classify(file, header, &mut columns)?;
        }
    }
    let mut segments = BTreeMap::new();
    let mut kinds = BTreeMap::new();
    for (segment, c) in &columns {
        let names = |stem: &str, parts: &[&str]| {
            parts
                .iter()
                .map(|p| format!("{segment}_{stem}{p}"))
                .collect::<Vec<_>>()
        };
        let quaternion = complete(
            file,
            segment,
            "quaternion",
            &names("q", &["w", "x", "y", "z"]),
            &c.quaternion,
        )?;
        let euler = complete(
            file,
            segment,
            "Euler angles",
            &names("", &["roll_<u>", "pitch_<u>", "yaw_<u>"]),
            &c.euler,
        )?;
        let gyro = complete(
            file,
            segment,
            "gyroscope",
            &names("gyro_", &["x_<u>", "y_<u>", "z_<u>"]),
            &c.gyro,
        )?;
        let acc = complete(
            file,
            segment,
            "accelerometer",
            &names("acc_", &["x_<u>", "y_<u>", "z_<u>"]),
            &c.acc,
        )?;
        let mag = complete(
            file,
            segment,
            "magnetometer",
            &names("mag_", &["x_<u>", "y_<u>", "z_<u>"]),
            &c.mag,
        )?;
        let raw = gyro.is_some() || acc.is_some() || mag.is_some();
        let (qs, kind) = match (quaternion, euler, raw) {
            (Some(q), None, false) => {
                let v: Vec<Vec<f64>> = q.iter().map(|c| table.numbers(c)).collect::<Result<_, _>>()?;
                let qs = (0..table.len())
                    .map(|i| {
                        let quat = Quaternion::new(v[0][i], v[1][i], v[2][i], v[3][i]);
                        let norm = quat.norm();
                        if (norm - 1.0).abs() > 0.01 {
                            return Err(ImuCsvError::Value {
                                file: file.into(),
                                line: table.line(i),
                                column: format!("{}…{}", q[0], q[3]),
                                value: format!("({}, {}, {}, {})", compact(v[0][i]), compact(v[1][i]), compact(v[2][i]), compact(v[3][i])),
                                problem: format!("has norm {}: a unit quaternion needs 1 ± 0.01", compact(norm)),
                            });
                        }
                        Ok(UnitQuaternion::new_unchecked(quat / norm))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                (qs, "quaternions")
            }
            (None, Some(e), false) => {
                let v: Vec<Vec<f64>> = e.iter().map(|(c, s)| table.scaled_numbers(c, *s)).collect::<Result<_, _>>()?;
                ((0..table.len()).map(|i| rotation_from_euler(options.euler, [v[0][i], v[1][i], v[2][i]])).collect(), "Euler angles")
            }
            (None, None, true) => {
                let (Some(gyro), Some(acc)) = (gyro, acc) else {
                    return Err(layout(file, format!("segment '{segment}': raw streams need the gyroscope and the accelerometer")));
                };
                let (g, a) = (vectors(&table, &gyro)?, vectors(&table, &acc)?);
                let m = match (&mag, options.use_magnetometer) {
                    (Some(mag), true) => Some(vectors(&table, mag)?),
                    _ => None,
                };
                (filter(&time_s, &g, &a, m.as_deref(), options.filter), if m.is_some() { "gyroscope, accelerometer and magnetometer" } else { NO_HEADING })
            }
            (None, None, false) => continue,
            _ => return Err(layout(file, format!("segment '{segment}' has more than one of quaternion, Euler-angle and raw-stream columns"))),
        };
        segments.insert(segment.clone(), qs);
        kinds.insert(segment.clone(), kind);
    }
    Ok(ImuOrientations {
        time_s,
        segments,
        kinds,
    })
}

/// Runs the orientation filter over one sensor's streams.
fn filter(
    time_s: &[f64],
    gyro: &[Vector3<f64>],
    acc: &[Vector3<f64>],
    mag: Option<&[Vector3<f64>]>,
    choice: OrientationFilter,
) -> Vec<Orientation> {
    let n = time_s.len();
    let mag_at = |i: usize| mag.map(|m| &m[i]);
    // The first sample with a usable accelerometer gives the start; else the identity.
    let start = (0..n)
        .find_map(|i| initial_orientation(&acc[i], mag_at(i)))
        .unwrap_or_else(UnitQuaternion::identity);
    let mut out = Vec::with_capacity(n);
    let (mut madgwick, mut mahony) = match choice {
        OrientationFilter::Madgwick { beta } => {
            (Some(Madgwick::with_orientation(beta, start)), None)
        }
        OrientationFilter::Mahony { kp, ki } => {
            (None, Some(Mahony::with_orientation(kp, ki, start)))
        }
    };
    for i in 0..n {
        if i > 0 {
            let dt = time_s[i] - time_s[i - 1];
            // The mean rate over the step (trapezoidal rule: second order in Δt).
            let rate = (gyro[i - 1] + gyro[i]) * 0.5;
            if let Some(f) = madgwick.as_mut() {
                f.update(&rate, &acc[i], mag_at(i), dt);
            }
            if let Some(f) = mahony.as_mut() {
                f.update(&rate, &acc[i], mag_at(i), dt);
            }
        }
        out.push(
            madgwick
                .map(|f| f.orientation())
                .or(mahony.map(|f| f.orientation()))
                .unwrap_or(start),
        );
    }
    out
}

/// Raw-stream kind without a magnetometer (no common heading).
const NO_HEADING: &str = "gyroscope and accelerometer";

/// The standing frame and calibration of `imu` by `options`, after turning the navigation frames
/// of the sensors in [`ImuOptions::align_headings`] onto the common one.
pub fn calibrate(
    file: &str,
    imu: &mut ImuOrientations,
    options: &ImuOptions,
) -> Result<Calibration, ImuCsvError> {
    let up = Vector3::from(options.nav_up);
    let t0 = imu.time_s.first().copied().unwrap_or(0.0);
    let window = match options.standing {
        Some((from, to)) => {
            let rows: Vec<usize> = (0..imu.time_s.len())
                .filter(|&i| (from..=to).contains(&(imu.time_s[i] - t0)))
                .collect();
            match (rows.first(), rows.last()) {
                (Some(&a), Some(&b)) => a..b + 1,
                _ => {
                    return Err(layout(
                        file,
                        format!(
                            "no sample in the standing window {from}–{to} s after the first sample"
                        ),
                    ))
                }
            }
        }
        None => 0..1.min(imu.time_s.len()),
    };
    let standing_mean = |imu: &ImuOrientations, segment: &str| {
        imu.segments
            .get(segment)
            .and_then(|qs| mean_orientation(&qs[window.clone()]))
    };
    let (forward, reference) = match &options.heading {
        Heading::Azimuth(a) => {
            // Rotate a horizontal reference (the navigation x, or y if x is vertical) about up.
            let reference = [Vector3::x(), Vector3::y()]
                .into_iter()
                .map(|v| v - up * v.dot(&up) / up.norm_squared())
                .find(|v| v.norm() > 0.1)
                .unwrap_or_else(Vector3::x);
            (
                UnitQuaternion::from_scaled_axis(up.normalize() * *a) * reference,
                None,
            )
        }
        Heading::SensorAxis { segment, axis } => {
            let mean = standing_mean(imu, segment)
                .ok_or_else(|| layout(file, format!("heading from segment '{segment}', which the file does not have: choose another segment or an azimuth")))?;
            (mean * Vector3::from(*axis), Some(segment.as_str()))
        }
    };
    let standing = standing_frame(&forward, &up).ok_or_else(|| layout(file, format!("the heading direction {forward:?} is (nearly) vertical or zero: choose another sensor axis")))?;
    for (segment, kind) in &imu.kinds {
        if *kind == NO_HEADING
            && Some(segment.as_str()) != reference
            && !options.align_headings.contains_key(segment)
        {
            return Err(layout(
                file,
                format!("segment '{segment}' has no magnetometer, so its heading is unrelated to the other sensors': give its heading alignment (a sensor axis of known anatomical direction in the standing trial)"),
            ));
        }
    }
    for (segment, align) in &options.align_headings {
        if Some(segment.as_str()) == reference {
            continue;
        }
        let Some(mean) = standing_mean(imu, segment) else {
            return Err(layout(
                file,
                format!("heading alignment for segment '{segment}', which the file does not have"),
            ));
        };
        let correction = heading_correction(
            &(mean * Vector3::from(align.sensor_axis)),
            &(standing * Vector3::from(align.anatomical_direction)),
            &up,
        )
        .ok_or_else(|| {
            layout(
                file,
                format!(
                    "segment '{segment}': the alignment axis or direction is (nearly) vertical"
                ),
            )
        })?;
        if let Some(qs) = imu.segments.get_mut(segment) {
            qs.iter_mut().for_each(|q| *q = correction * *q);
        }
    }
    match options.standing {
        Some(_) => Calibration::from_standing(&imu.segments, window, standing)
            .ok_or_else(|| layout(file, "empty standing window")),
        None => Ok(Calibration {
            standing,
            segments: BTreeMap::new(),
        }),
    }
}

/// Parses an IMU CSV into a Motion of joint angles.
pub fn parse_imu_csv(file: &str, text: &str, options: &ImuOptions) -> Result<Motion, ImuCsvError> {
    let mut imu = parse_imu_orientations(file, text, options)?;
    let calibration = calibrate(file, &mut imu, options)?;
    let angles_rad = angle_channels(&imu.segments, &calibration);
    if angles_rad.is_empty() {
        return Err(layout(
            file,
            format!("no joint angle can be computed from the segments {:?}: a joint needs both its segments (pelvis + thigh, thigh + shank, shank + foot), a lean trunk or pelvis", imu.segments.keys().collect::<Vec<_>>()),
        ));
    }
    let kinds: Vec<String> = imu.kinds.iter().map(|(s, k)| format!("{s}: {k}")).collect();
    let filter = match options.filter {
        OrientationFilter::Madgwick { beta } => format!("Madgwick β = {beta} rad/s"),
        OrientationFilter::Mahony { kp, ki } => format!("Mahony K_p = {kp}, K_i = {ki}"),
    };
    let calibration = match options.standing {
        Some((a, b)) => format!("standing calibration {a}–{b} s"),
        None => "anatomical orientations, no calibration".into(),
    };
    let motion = Motion {
        name: file.into(),
        source: format!(
            "IMU CSV {file} ({}; {calibration}; raw streams by {filter})",
            kinds.join(", ")
        ),
        time_s: imu.time_s,
        angles_rad,
        ..Default::default()
    };
    motion.validate().map_err(|source| ImuCsvError::Motion {
        file: file.into(),
        source,
    })?;
    Ok(motion)
}

/// Reads an IMU CSV from disk.
pub fn read_imu_csv(path: &Path, options: &ImuOptions) -> Result<Motion, ImuCsvError> {
    let text = crate::input::read_text(path)?;
    parse_imu_csv(&path.display().to_string(), &text, options)
}
