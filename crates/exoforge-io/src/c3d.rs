//! C3D motion-capture files (c3d.org) → [`C3dTrial`] (points, analog channels, force plates,
//! events as stored) → Exoforge [`Motion`] (model-output joint angles in rad, ground reaction per
//! foot in the Exoforge lab frame).
//!
//! # Reading: `c3dio` 0.8, wrapped
//!
//! The bytes are decoded by the `c3dio` crate, which is known to panic on some corrupt files and
//! to read truncated ones silently (it clamps the frame count to the data present, and may
//! allocate from corrupt header counts). [`parse_c3d`] therefore:
//! 1. checks the header itself first: the C3D key (0x50), the parameter and data start blocks,
//!    the processor type, first ≤ last frame, a positive finite frame rate, a non-empty frame, and
//!    that the file holds every frame the header announces (data start + frames × bytes per
//!    frame; [`C3dError::Truncated`] otherwise) — so no count from a corrupt header reaches an
//!    allocation;
//! 2. walks the parameter section with bounds checks and checks it against the header:
//!    POINT:USED = header points, ANALOG:USED × samples per frame = header analog words,
//!    POINT:FRAMES and TRIAL:ACTUAL_START/END_FIELD = header frame count (c3dio would take
//!    those instead);
//! 3. runs `c3dio::C3d::from_bytes` inside `std::panic::catch_unwind`, with the panic hook's
//!    output silenced on this thread for that call and the previous hook restored afterwards
//!    (a panic becomes [`C3dError::Panic`]);
//! 4. checks what c3dio read: as many point and analog frames as the header announces, every
//!    value finite.
//!
//! The EVENT group is read by the parameter walk of step 2 (c3dio 0.8 reads event times from the
//! header's 18 slots only, and indexes past the header block beyond 52 events), and c3dio is
//! given a copy of the file with EVENT:USED set to 0, the padding after the last frame dropped
//! and the parameter section moved to block 2 (c3dio assumes it there). Not supported (an error, never a wrong read): more than 65535 frames,
//! unsigned integer analog data, force plates of TYPE other than 2 in [`C3dTrial::to_motion`].
//!
//! # Conventions of the conversion to [`Motion`]
//!
//! * Time of frame k (0-based in the file): `(first_frame − 1 + k) / rate` (the C3D frame
//!   numbers count from 1 at the start of the capture; event times use the same origin).
//! * Angles: model-output "points" whose X, Y, Z are angles, by default the Plug-in Gait outputs
//!   ([`plug_in_gait_angles`]): X of `RHipAngles` → `hip_flexion_r` (flexion +), of
//!   `RKneeAngles` → `knee_flexion_r` (flexion +), of `RAnkleAngles` → `ankle_dorsiflexion_r`
//!   (dorsiflexion +), likewise `L…` → `…_l`, and X of `RPelvisAngles` (else `LPelvisAngles`) →
//!   `pelvis_tilt` (anterior tilt +). These are Plug-in Gait's own signs, the same as Exoforge's,
//!   so no sign change is applied. Units: POINT:ANGLE_UNITS (`deg` default, or `rad`). Labels
//!   match exactly or after a `Subject:` prefix. A sample with a negative residual (invalid) is an
//!   error naming the point and frame.
//! * Lab frame: the C3D lab axes that point forward (walking direction) and up are options
//!   ([`C3dOptions::forward`], default +X; [`C3dOptions::up`], default +Z). Exoforge's lab frame
//!   is x = forward, y = up, z = forward × up (to the right; −Y for the defaults).
//! * Force plates (TYPE 2: Fx, Fy, Fz, Mx, My, Mz about the plate origin, plate frame; analog
//!   units N and N·mm or N·m): the plate axes in the lab come from FORCE_PLATFORM:CORNERS
//!   (corners 1–4 in the plate quadrants +x+y, −x+y, −x−y, +x−y; x̂ ∥ c1 + c4 − c2 − c3, ŷ ∥
//!   c1 + c2 − c3 − c4 orthogonalised, ẑ = x̂ × ŷ), FORCE_PLATFORM:ORIGIN is the vector from the
//!   plate origin O to the centre of the top surface in plate coordinates (z < 0 for an origin
//!   below the surface, z axis down). With c = ORIGIN_z (the surface's plate z), the load of the
//!   foot on the plate F at P = (p_x, p_y, c) with free moment T_z about ẑ gives M = P × F +
//!   T_z ẑ, so p_x = (c F_x − M_y)/F_z, p_y = (M_x + c F_y)/F_z, T_z = M_z − (p_x F_y − p_y F_x).
//!   The ground reaction on the foot is −F, at P, with free moment −T_z ẑ (its component about
//!   the lab up axis is reported). A frame with |F · ẑ| < [`C3dOptions::contact_threshold_n`]
//!   (default 20 N) has no contact: force, centre of pressure and free moment are zero. The
//!   analog sample at the start of each point frame is used (no averaging of the sub-frames).
//! * Plate → foot: [`PlateAssignment::Fixed`] (per plate), or by default
//!   [`PlateAssignment::NearestHeel`]: each contact (a run of contact frames on one plate) goes to
//!   the foot whose heel marker (`RHEE` / `LHEE`, else `RANK` / `LANK`), averaged over the
//!   contact, is horizontally nearer to the contact's mean centre of pressure. Several plates
//!   loaded by one foot at once are combined exactly for plates in one plane: total force, CoP
//!   = Σ F_v,i P_i / Σ F_v,i, free moment = Σ T_i + Σ ((P_i − CoP) × F_i) · up.
//! * Positions: `RHJC` / `LHJC` (if present) → `hip_x_r`, `hip_y_r` / `…_l` (m, forward and up).
//! * Events: EVENT labels `Foot Strike` / `Foot Off` with context `Right` / `Left` → heel strike
//!   / toe off; others are ignored.

use exoforge_core::motion::{
    GaitEvent, GaitEventKind, GroundReactionTrack, Motion, MotionError, Side,
};
use std::cell::Cell;
use std::ops::Range;
use std::panic::{AssertUnwindSafe, PanicHookInfo};
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError};

/// Errors while reading a C3D file or converting it to a [`Motion`].
#[derive(Debug, thiserror::Error)]
pub enum C3dError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The header or parameter section breaks the C3D format (key, blocks, processor, frames,
    /// rate, bounds).
    #[error("{file}: not a valid C3D file: {message}")]
    Format {
        /// The file's name.
        file: String,
        /// What is wrong and where (byte offset or header word).
        message: String,
    },
    /// The file ends before all the data the header announces.
    #[error("{file}: truncated: {what} needs {expected} bytes, the file has {found}")]
    Truncated {
        /// The file's name.
        file: String,
        /// The part that is cut, e.g. the frames the header announces.
        what: String,
        /// File length (bytes) needed to hold that part.
        expected: usize,
        /// Bytes the file has.
        found: usize,
    },
    /// A parameter whose value is out of range or disagrees with the header.
    #[error("{file}: parameter {group}:{name}: {message}")]
    Parameter {
        /// The file's name.
        file: String,
        /// The parameter's group, e.g. `POINT`.
        group: String,
        /// The parameter's name, e.g. `USED`.
        name: String,
        /// What is wrong with its value.
        message: String,
    },
    /// `c3dio` returned an error.
    #[error("{file}: c3dio rejected the file: {message}")]
    Parse {
        /// The file's name.
        file: String,
        /// `c3dio`'s error, debug-printed.
        message: String,
    },
    /// `c3dio` panicked (caught); the file is probably corrupt.
    #[error("{file}: c3dio panicked while parsing the file (corrupt?): {message}")]
    Panic {
        /// The file's name.
        file: String,
        /// The panic's message.
        message: String,
    },
    /// What `c3dio` read or the trial's content cannot be used: counts that differ from the
    /// header, non-finite or invalid samples, unsupported units, plates or channels.
    #[error("{file}: {message}")]
    Content {
        /// The file's name.
        file: String,
        /// What is wrong, naming the point, channel, plate or frame.
        message: String,
    },
    /// The converted motion fails [`Motion::validate`].
    #[error("{file}: {source}")]
    Motion {
        /// The file's name.
        file: String,
        /// The motion's own check.
        source: MotionError,
    },
}

/// A point (marker or model output) as stored: X, Y, Z in file units (POINT:UNITS for markers,
/// POINT:ANGLE_UNITS for angles), per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dPoint {
    /// POINT:LABELS entry (`POINTk`, 1-based, where empty).
    pub label: String,
    /// (X, Y, Z) per frame as stored: lab coordinates of a marker, or a model output's angles.
    pub values: Vec<[f64; 3]>,
    /// `false` where the residual is negative (no data).
    pub valid: Vec<bool>,
}

/// An analog channel in physical units ((raw − OFFSET) · SCALE · GEN_SCALE), at the analog rate.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dAnalog {
    /// ANALOG:LABELS entry.
    pub label: String,
    /// ANALOG:UNITS entry as written (e.g. `N`, `Nmm`, `V`).
    pub unit: String,
    /// Samples in physical units, [`C3dTrial::analog_samples_per_frame`] per point frame.
    pub values: Vec<f64>,
}

/// A force plate's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dForcePlate {
    /// FORCE_PLATFORM:TYPE (1–4).
    pub plate_type: u8,
    /// Corners in the lab (file length units), in the plate quadrants +x+y, −x+y, −x−y, +x−y.
    pub corners: [[f64; 3]; 4],
    /// FORCE_PLATFORM:ORIGIN (file length units, plate frame).
    pub origin: [f64; 3],
    /// Analog channel indices (0-based into [`C3dTrial::analog`]) of the plate's outputs (Fx, Fy,
    /// Fz, Mx, My, Mz for TYPE 2), `None` where FORCE_PLATFORM:CHANNEL is 0.
    pub channels: [Option<usize>; 8],
}

/// An EVENT group entry.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dEvent {
    /// EVENT:LABELS entry, e.g. `Foot Strike`, `Foot Off`.
    pub label: String,
    /// EVENT:CONTEXTS entry, e.g. `Right`, `Left`.
    pub context: String,
    /// From the start of the capture (s).
    pub time_s: f64,
}

/// A C3D file's content as stored.
#[derive(Clone, Debug, PartialEq)]
pub struct C3dTrial {
    /// The file's name, for messages.
    pub file: String,
    /// Point frame rate (Hz), from the header.
    pub frame_rate_hz: f64,
    /// C3D number of the first frame (1-based).
    pub first_frame: usize,
    /// Number of point frames.
    pub frames: usize,
    /// POINT:UNITS (`mm`, `cm`, `m`).
    pub length_unit: String,
    /// POINT:ANGLE_UNITS (`deg` if absent).
    pub angle_unit: String,
    /// Markers and model outputs, in POINT order.
    pub points: Vec<C3dPoint>,
    /// Analog samples per channel per point frame.
    pub analog_samples_per_frame: usize,
    /// Analog channels, in ANALOG order.
    pub analog: Vec<C3dAnalog>,
    /// Force plates of the FORCE_PLATFORM group, in its order.
    pub plates: Vec<C3dForcePlate>,
    /// The EVENT group's entries.
    pub events: Vec<C3dEvent>,
}

// ---------------------------------------------------------------------------------------------
// Byte-level checks (header, parameter walk)

#[derive(Clone, Copy, Debug, PartialEq)]
enum Processor {
    Intel,
    Dec,
    Mips,
}

impl Processor {
    fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Processor::Intel | Processor::Dec => u16::from_le_bytes(b),
            Processor::Mips => u16::from_be_bytes(b),
        }
    }

    fn u16_bytes(self, v: u16) -> [u8; 2] {
        match self {
            Processor::Intel | Processor::Dec => v.to_le_bytes(),
            Processor::Mips => v.to_be_bytes(),
        }
    }

    fn i16(self, b: [u8; 2]) -> i16 {
        self.u16(b) as i16
    }

    fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            // DEC VAX F-float: word-swapped, exponent bias 2 higher (as c3dio decodes it).
            Processor::Dec => f32::from_le_bytes([b[2], b[3], b[0], b[1].saturating_sub(1)]),
            Processor::Mips => f32::from_be_bytes(b),
        }
    }
}

/// A parameter found by the walk: its data bytes in the file.
#[derive(Clone, Debug)]
struct RawParameter {
    group: String,
    name: String,
    /// −1 char, 1 byte, 2 integer, 4 float.
    kind: i8,
    dims: Vec<usize>,
    /// Offset of the first data byte in the file.
    data: Range<usize>,
}

#[derive(Debug)]
struct Layout {
    processor: Processor,
    points: usize,
    analog_words: usize,
    first_frame: usize,
    frames: usize,
    float: bool,
    rate: f64,
    samples_per_frame: usize,
    parameter_start: usize,
    data_start: usize,
    bytes_per_frame: usize,
    parameters: Vec<RawParameter>,
}

impl Layout {
    fn find(&self, group: &str, name: &str) -> Option<&RawParameter> {
        self.parameters
            .iter()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }
}

struct Reader<'a> {
    file: &'a str,
    bytes: &'a [u8],
    processor: Processor,
}

impl Reader<'_> {
    fn format(&self, message: impl Into<String>) -> C3dError {
        C3dError::Format {
            file: self.file.into(),
            message: message.into(),
        }
    }

    fn parameter_error(&self, p: &RawParameter, message: impl Into<String>) -> C3dError {
        C3dError::Parameter {
            file: self.file.into(),
            group: p.group.clone(),
            name: p.name.clone(),
            message: message.into(),
        }
    }

    fn ints(&self, p: &RawParameter) -> Option<Vec<i16>> {
        (p.kind == 2).then(|| {
            self.bytes[p.data.clone()]
                .chunks_exact(2)
                .map(|c| self.processor.i16([c[0], c[1]]))
                .collect()
        })
    }

    fn floats(&self, p: &RawParameter) -> Option<Vec<f32>> {
        (p.kind == 4).then(|| {
            self.bytes[p.data.clone()]
                .chunks_exact(4)
                .map(|c| self.processor.f32([c[0], c[1], c[2], c[3]]))
                .collect()
        })
    }

    /// The first value of a numeric parameter (integers as unsigned 16-bit words).
    fn count(&self, p: &RawParameter) -> Option<f64> {
        match p.kind {
            1 => self.bytes[p.data.clone()].first().map(|&b| b as f64),
            2 => self.ints(p)?.first().map(|&v| v as u16 as f64),
            4 => self.floats(p)?.first().map(|&v| v as f64),
            _ => None,
        }
    }

    /// A character parameter as strings: dims (width, count…), trimmed.
    fn strings(&self, p: &RawParameter) -> Option<Vec<String>> {
        if p.kind != -1 {
            return None;
        }
        let data = &self.bytes[p.data.clone()];
        let width = p.dims.first().copied().unwrap_or(data.len()).max(1);
        Some(
            data.chunks(width)
                .map(|c| {
                    c.iter()
                        .map(|&b| b as char)
                        .collect::<String>()
                        .trim()
                        .to_string()
                })
                .collect(),
        )
    }
}

/// Checks the header and walks the parameter section.
fn layout(file: &str, bytes: &[u8]) -> Result<Layout, C3dError> {
    let format = |m: String| C3dError::Format {
        file: file.into(),
        message: m,
    };
    if bytes.len() < 512 {
        return Err(C3dError::Truncated {
            file: file.into(),
            what: "the header block".into(),
            expected: 512,
            found: bytes.len(),
        });
    }
    if bytes[1] != 0x50 {
        return Err(format(format!(
            "header byte 2 is {:#04x}, the C3D key is 0x50",
            bytes[1]
        )));
    }
    let parameter_block = bytes[0] as usize;
    if parameter_block < 2 {
        return Err(format(format!(
            "parameter section at block {parameter_block}; it must follow the header (block ≥ 2)"
        )));
    }
    let parameter_start = (parameter_block - 1) * 512;
    if bytes.len() < parameter_start + 512 {
        return Err(C3dError::Truncated {
            file: file.into(),
            what: "the parameter section".into(),
            expected: parameter_start + 512,
            found: bytes.len(),
        });
    }
    let processor = match bytes[parameter_start + 3] {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        other => {
            return Err(format(format!(
            "processor type {other} in the parameter section (allowed: 84 Intel, 85 DEC, 86 MIPS)"
        )))
        }
    };
    let word = |k: usize| processor.u16([bytes[2 * k], bytes[2 * k + 1]]) as usize;
    let float = |k: usize| {
        processor.f32([
            bytes[2 * k],
            bytes[2 * k + 1],
            bytes[2 * k + 2],
            bytes[2 * k + 3],
        ]) as f64
    };
    let (points, analog_words, first_frame, last_frame) = (word(1), word(2), word(3), word(4));
    let scale = float(6);
    let data_block = word(8);
    let samples_per_frame = word(9);
    let rate = float(10);
    if data_block <= parameter_block {
        return Err(format(format!("data section at block {data_block}, not after the parameter section (block {parameter_block})")));
    }
    let data_start = (data_block - 1) * 512;
    if bytes.len() < data_start {
        return Err(C3dError::Truncated {
            file: file.into(),
            what: format!(
                "the parameter section (blocks {parameter_block}–{})",
                data_block - 1
            ),
            expected: data_start,
            found: bytes.len(),
        });
    }
    if !scale.is_finite() {
        return Err(format(format!("point scale factor {scale} in the header")));
    }
    if !(rate.is_finite() && rate > 0.0 && rate <= 1e6) {
        return Err(format(format!(
            "frame rate {rate} Hz in the header (allowed: 0 < rate ≤ 10⁶)"
        )));
    }
    if first_frame == 0 || last_frame < first_frame {
        return Err(format(format!(
            "frames {first_frame}–{last_frame} in the header (first must be ≥ 1 and ≤ last)"
        )));
    }
    let frames = last_frame - first_frame + 1;
    let is_float = scale <= 0.0;
    let bytes_per_frame =
        points * if is_float { 16 } else { 8 } + analog_words * if is_float { 4 } else { 2 };
    if bytes_per_frame == 0 {
        return Err(format(
            "the header announces neither points nor analog samples".into(),
        ));
    }
    if analog_words > 0 && (samples_per_frame == 0 || analog_words % samples_per_frame != 0) {
        return Err(format(format!("{analog_words} analog samples per frame is not a multiple of {samples_per_frame} samples per channel")));
    }
    let expected = data_start + frames * bytes_per_frame;
    if bytes.len() < expected {
        return Err(C3dError::Truncated {
            file: file.into(),
            what: format!("{frames} frames of {bytes_per_frame} bytes from block {data_block}"),
            expected,
            found: bytes.len(),
        });
    }
    let parameters = walk_parameters(file, &bytes[..data_start], parameter_start, processor)?;
    Ok(Layout {
        processor,
        points,
        analog_words,
        first_frame,
        frames,
        float: is_float,
        rate,
        samples_per_frame,
        parameter_start,
        data_start,
        bytes_per_frame,
        parameters,
    })
}

/// The groups and parameters of the section starting at `start` (bounded by `bytes.len()`).
fn walk_parameters(
    file: &str,
    bytes: &[u8],
    start: usize,
    processor: Processor,
) -> Result<Vec<RawParameter>, C3dError> {
    let end = bytes.len();
    let bad = |at: usize, what: &str| C3dError::Format {
        file: file.into(),
        message: format!(
            "parameter section: {what} at byte {at} runs past the section's end (byte {end})"
        ),
    };
    let mut groups: Vec<(i16, String)> = Vec::new();
    let mut found: Vec<(i8, RawParameter)> = Vec::new();
    let mut i = start + 4;
    // The next-item offsets only point forward (≥ 2 bytes on), so the walk ends.
    while i + 1 < end {
        let id = bytes[i + 1] as i8;
        if id == 0 {
            break;
        }
        let n = (bytes[i] as i8).unsigned_abs() as usize;
        let offset_at = i + 2 + n;
        if offset_at + 2 > end {
            return Err(bad(i, "a group or parameter name"));
        }
        let name: String = bytes[i + 2..offset_at]
            .iter()
            .map(|&b| b as char)
            .collect::<String>()
            .to_ascii_uppercase();
        let offset = processor.u16([bytes[offset_at], bytes[offset_at + 1]]) as usize;
        if id < 0 {
            groups.push((-(id as i16), name));
        } else {
            if offset_at + 4 > end {
                return Err(bad(i, "a parameter header"));
            }
            let kind = bytes[offset_at + 2] as i8;
            let size = match kind {
                -1 | 1 => 1,
                2 => 2,
                4 => 4,
                other => {
                    return Err(C3dError::Format {
                        file: file.into(),
                        message: format!(
                            "parameter '{name}': data type {other} (allowed: −1, 1, 2, 4)"
                        ),
                    })
                }
            };
            let ndims = bytes[offset_at + 3] as usize;
            let dims_at = offset_at + 4;
            if dims_at + ndims > end {
                return Err(bad(i, "a parameter's dimensions"));
            }
            let dims: Vec<usize> = bytes[dims_at..dims_at + ndims]
                .iter()
                .map(|&d| d as usize)
                .collect();
            let count = dims
                .iter()
                .try_fold(1usize, |acc, &d| acc.checked_mul(d))
                .unwrap_or(usize::MAX);
            let data_at = dims_at + ndims;
            let data_end = count
                .checked_mul(size)
                .and_then(|b| b.checked_add(data_at))
                .unwrap_or(usize::MAX);
            if data_end > end {
                return Err(bad(i, &format!("the data of parameter '{name}'")));
            }
            found.push((
                id,
                RawParameter {
                    group: String::new(),
                    name,
                    kind,
                    dims,
                    data: data_at..data_end,
                },
            ));
        }
        if offset == 0 {
            break;
        }
        i = offset_at + offset;
    }
    Ok(found
        .into_iter()
        .map(|(id, mut p)| {
            p.group = groups
                .iter()
                .find(|(g, _)| *g == id as i16)
                .map_or_else(|| id.to_string(), |(_, n)| n.clone());
            p
        })
        .collect())
}

/// Checks the parameters that decide how many frames and channels c3dio reads.
fn check_parameters(reader: &Reader, layout: &Layout) -> Result<(), C3dError> {
    let expect = |group: &str, name: &str, want: usize, what: &str| -> Result<(), C3dError> {
        if let Some(p) = layout.find(group, name) {
            let got = reader
                .count(p)
                .ok_or_else(|| reader.parameter_error(p, "is not a number"))?;
            if got != want as f64 {
                return Err(
                    reader.parameter_error(p, format!("is {got}, the header's {what} is {want}"))
                );
            }
        }
        Ok(())
    };
    expect("POINT", "USED", layout.points, "point count")?;
    if layout.last_frame_saturated() {
        return Err(
            reader.format("more than 65535 frames (header last frame 65535) are not supported")
        );
    }
    expect("POINT", "FRAMES", layout.frames, "frame count")?;
    match layout.find("ANALOG", "USED") {
        Some(p) => {
            let used = reader
                .count(p)
                .ok_or_else(|| reader.parameter_error(p, "is not a number"))?
                as usize;
            if used * layout.samples_per_frame != layout.analog_words
                && !(used == 0 && layout.analog_words == 0)
            {
                return Err(reader.parameter_error(p, format!("{used} channels × {} samples per frame ≠ the header's {} analog samples per frame", layout.samples_per_frame, layout.analog_words)));
            }
        }
        None if layout.analog_words > 0 => {
            return Err(reader
                .format("the header announces analog data but there is no ANALOG:USED parameter"))
        }
        None => {}
    }
    if let (Some(start), Some(end)) = (
        layout.find("TRIAL", "ACTUAL_START_FIELD"),
        layout.find("TRIAL", "ACTUAL_END_FIELD"),
    ) {
        let field = |p: &RawParameter| {
            reader
                .ints(p)
                .filter(|v| v.len() == 2)
                .map(|v| v[0] as u16 as usize + ((v[1] as u16 as usize) << 16))
        };
        if let (Some(a), Some(b)) = (field(start), field(end)) {
            if b < a || b - a + 1 != layout.frames {
                return Err(reader.parameter_error(
                    end,
                    format!(
                        "TRIAL fields {a}–{b} disagree with the header's {} frames",
                        layout.frames
                    ),
                ));
            }
        }
    }
    if !layout.float && layout.analog_words > 0 {
        if let Some(p) = layout.find("ANALOG", "FORMAT") {
            if reader
                .strings(p)
                .and_then(|s| s.first().cloned())
                .is_some_and(|s| s.eq_ignore_ascii_case("UNSIGNED"))
            {
                return Err(reader.parameter_error(p, "UNSIGNED integer analog data are not supported (c3dio 0.8 reads them as signed)"));
            }
        }
    }
    Ok(())
}

impl Layout {
    fn last_frame_saturated(&self) -> bool {
        self.first_frame + self.frames - 1 == 65535
    }
}

fn read_events(reader: &Reader, layout: &Layout) -> Result<Vec<C3dEvent>, C3dError> {
    let Some(used) = layout.find("EVENT", "USED") else {
        return Ok(Vec::new());
    };
    let n = reader
        .count(used)
        .ok_or_else(|| reader.parameter_error(used, "is not a number"))? as usize;
    if n == 0 {
        return Ok(Vec::new());
    }
    let times_p = layout
        .find("EVENT", "TIMES")
        .ok_or_else(|| reader.parameter_error(used, format!("{n} events but no EVENT:TIMES")))?;
    let times = reader
        .floats(times_p)
        .filter(|t| t.len() >= 2 * n)
        .ok_or_else(|| {
            reader.parameter_error(times_p, format!("needs 2 × {n} floats (minutes, seconds)"))
        })?;
    let text = |name: &str| {
        layout
            .find("EVENT", name)
            .and_then(|p| reader.strings(p))
            .unwrap_or_default()
    };
    let (labels, contexts) = (text("LABELS"), text("CONTEXTS"));
    (0..n)
        .map(|k| {
            let time_s = times[2 * k] as f64 * 60.0 + times[2 * k + 1] as f64;
            if !time_s.is_finite() {
                return Err(
                    reader.parameter_error(times_p, format!("event {} has time {time_s}", k + 1))
                );
            }
            Ok(C3dEvent {
                label: labels.get(k).cloned().unwrap_or_default(),
                context: contexts.get(k).cloned().unwrap_or_default(),
                time_s,
            })
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Running c3dio

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
}
static HOOK: Mutex<()> = Mutex::new(());

type Hook = Box<dyn Fn(&PanicHookInfo<'_>) + Sync + Send + 'static>;

/// Runs `f`, turning a panic into `Err(message)`; while it runs, the panic hook prints nothing
/// for this thread (other threads' panics still reach the previous hook, which is restored).
fn catch_quietly<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    let _serialised = HOOK.lock().unwrap_or_else(PoisonError::into_inner);
    let previous: Arc<Hook> = Arc::new(std::panic::take_hook());
    let inner = Arc::clone(&previous);
    std::panic::set_hook(Box::new(move |info| {
        if !QUIET.with(Cell::get) {
            inner(info)
        }
    }));
    QUIET.with(|q| q.set(true));
    let result = std::panic::catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(false));
    drop(std::panic::take_hook());
    match Arc::try_unwrap(previous) {
        Ok(hook) => std::panic::set_hook(hook),
        Err(shared) => std::panic::set_hook(Box::new(move |info| shared(info))),
    }
    result.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic payload".into())
    })
}

/// Parses a C3D file's bytes (`file` names it in errors).
pub fn parse_c3d(file: &str, bytes: &[u8]) -> Result<C3dTrial, C3dError> {
    let layout = layout(file, bytes)?;
    let reader = Reader {
        file,
        bytes,
        processor: layout.processor,
    };
    check_parameters(&reader, &layout)?;
    let events = read_events(&reader, &layout)?;
    let angle_unit = layout
        .find("POINT", "ANGLE_UNITS")
        .and_then(|p| reader.strings(p))
        .and_then(|s| s.first().cloned())
        .unwrap_or_else(|| "deg".into());
    // The copy given to c3dio: the parameter section moved to block 2 (c3dio ignores the
    // header's pointer to it), no padding, and the events hidden (c3dio reads their times from
    // the header's 18 slots and indexes past the header block beyond 52 events).
    let end = layout.data_start + layout.frames * layout.bytes_per_frame;
    let shift = layout.parameter_start - 512;
    let mut copy = Vec::with_capacity(end - shift);
    copy.extend_from_slice(&bytes[..512]);
    copy.extend_from_slice(&bytes[layout.parameter_start..end]);
    if shift > 0 {
        copy[0] = 2;
        let data_block = (layout.data_start - shift) / 512 + 1;
        copy[16..18].copy_from_slice(&layout.processor.u16_bytes(data_block as u16));
    }
    if let Some(p) = layout
        .find("EVENT", "USED")
        .filter(|p| p.kind == 2 && p.data.len() >= 2)
    {
        copy[p.data.start - shift] = 0;
        copy[p.data.start + 1 - shift] = 0;
    }
    let c3d = match catch_quietly(|| c3dio::C3d::from_bytes(&copy).map_err(|e| format!("{e:?}"))) {
        Ok(Ok(c3d)) => c3d,
        Ok(Err(message)) => {
            return Err(C3dError::Parse {
                file: file.into(),
                message,
            })
        }
        Err(message) => {
            return Err(C3dError::Panic {
                file: file.into(),
                message,
            })
        }
    };
    let content = |m: String| C3dError::Content {
        file: file.into(),
        message: m,
    };
    let frames = layout.frames;
    // What c3dio read must be what the header announces.
    let (rows, cols) = (c3d.points.rows(), c3d.points.cols());
    if layout.points > 0 && (rows != frames || cols != layout.points) {
        return Err(content(format!("c3dio read {rows} frames of {cols} points; the header announces {frames} frames of {} points", layout.points)));
    }
    let channels = layout
        .analog_words
        .checked_div(layout.samples_per_frame)
        .unwrap_or(0);
    let (arows, acols) = (c3d.analog.rows(), c3d.analog.cols());
    if channels > 0 && (arows != frames * layout.samples_per_frame || acols != channels) {
        return Err(content(format!("c3dio read {arows} analog samples of {acols} channels; the header announces {} of {channels}", frames * layout.samples_per_frame)));
    }
    let mut points = Vec::with_capacity(layout.points);
    for k in 0..layout.points {
        let label = c3d
            .points
            .labels
            .get(k)
            .filter(|l| !l.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("POINT{}", k + 1));
        let mut values = Vec::with_capacity(frames);
        let mut valid = Vec::with_capacity(frames);
        for i in 0..frames {
            let p = c3d.points.get(i, k).ok_or_else(|| {
                content(format!(
                    "point {label} frame {} missing",
                    layout.first_frame + i
                ))
            })?;
            let v = [p.point[0] as f64, p.point[1] as f64, p.point[2] as f64];
            let ok = p.residual >= 0.0;
            if ok && v.iter().any(|x| !x.is_finite()) {
                return Err(content(format!(
                    "point '{label}' frame {}: value {v:?} is not finite",
                    layout.first_frame + i
                )));
            }
            values.push(if ok { v } else { [0.0; 3] });
            valid.push(ok);
        }
        points.push(C3dPoint {
            label,
            values,
            valid,
        });
    }
    let mut analog = Vec::with_capacity(channels);
    for k in 0..channels {
        let label = c3d
            .analog
            .labels
            .get(k)
            .filter(|l| !l.is_empty())
            .cloned()
            .unwrap_or_else(|| format!("ANALOG{}", k + 1));
        let unit = c3d.analog.units.get(k).cloned().unwrap_or_default();
        let values: Vec<f64> = (0..arows)
            .map(|r| c3d.analog.get(r, k).copied().unwrap_or(f64::NAN))
            .collect();
        if let Some(r) = values.iter().position(|v| !v.is_finite()) {
            return Err(content(format!(
                "analog channel '{label}' sample {r}: value {} is not finite",
                values[r]
            )));
        }
        analog.push(C3dAnalog {
            label,
            unit,
            values,
        });
    }
    if channels > 0 {
        let rate = c3d.analog.rate as f64;
        let want = layout.rate * layout.samples_per_frame as f64;
        if (rate - want).abs() > 1e-3 * want {
            return Err(content(format!("ANALOG:RATE is {rate} Hz, the header's frame rate × samples per frame is {want} Hz")));
        }
    }
    let mut plates = Vec::with_capacity(c3d.forces.len());
    for (k, fp) in c3d.forces.iter().enumerate() {
        let plate_type = match fp.plate_type {
            c3dio::ForcePlatformType::Type1 => 1,
            c3dio::ForcePlatformType::Type2 => 2,
            c3dio::ForcePlatformType::Type3 => 3,
            c3dio::ForcePlatformType::Type4 => 4,
        };
        let corners = [0, 1, 2, 3].map(|c| fp.corners[c].map(|x| x as f64));
        let origin = fp.origin.map(|x| x as f64);
        if corners
            .iter()
            .flatten()
            .chain(&origin)
            .any(|x| !x.is_finite())
        {
            return Err(content(format!(
                "force plate {}: corners or origin not finite",
                k + 1
            )));
        }
        let mut chans = [None; 8];
        for (slot, &c) in chans.iter_mut().zip(&fp.channels) {
            if c > 0 {
                if c as usize > channels {
                    return Err(content(format!("force plate {}: FORCE_PLATFORM:CHANNEL {c} but only {channels} analog channels", k + 1)));
                }
                *slot = Some(c as usize - 1);
            }
        }
        plates.push(C3dForcePlate {
            plate_type,
            corners,
            origin,
            channels: chans,
        });
    }
    let length_unit: String = c3d
        .points
        .units
        .iter()
        .collect::<String>()
        .trim()
        .trim_matches('\0')
        .to_string();
    Ok(C3dTrial {
        file: file.into(),
        frame_rate_hz: layout.rate,
        first_frame: layout.first_frame,
        frames,
        length_unit,
        angle_unit,
        points,
        analog_samples_per_frame: if channels > 0 {
            layout.samples_per_frame
        } else {
            0
        },
        analog,
        plates,
        events,
    })
}

/// Reads a C3D file from disk.
pub fn read_c3d(path: &Path) -> Result<C3dTrial, C3dError> {
    let bytes = crate::input::read_bytes(path)?;
    parse_c3d(&path.display().to_string(), &bytes)
}

/// Reads a C3D file and converts it to a [`Motion`].
pub fn read_c3d_motion(path: &Path, options: &C3dOptions) -> Result<Motion, C3dError> {
    read_c3d(path)?.to_motion(options)
}

// ---------------------------------------------------------------------------------------------
// Conversion to a Motion

/// A C3D lab axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabAxis {
    /// +X.
    PlusX,
    /// −X.
    MinusX,
    /// +Y.
    PlusY,
    /// −Y.
    MinusY,
    /// +Z.
    PlusZ,
    /// −Z.
    MinusZ,
}

impl LabAxis {
    /// The axis as a unit vector in the C3D lab frame.
    pub fn vector(self) -> [f64; 3] {
        match self {
            LabAxis::PlusX => [1.0, 0.0, 0.0],
            LabAxis::MinusX => [-1.0, 0.0, 0.0],
            LabAxis::PlusY => [0.0, 1.0, 0.0],
            LabAxis::MinusY => [0.0, -1.0, 0.0],
            LabAxis::PlusZ => [0.0, 0.0, 1.0],
            LabAxis::MinusZ => [0.0, 0.0, -1.0],
        }
    }
}

/// An angle channel taken from a component of a point.
#[derive(Clone, Debug, PartialEq)]
pub struct AngleSource {
    /// Point label (matched exactly or after a `Subject:` prefix).
    pub point: String,
    /// 0 = X, 1 = Y, 2 = Z.
    pub component: usize,
    /// Motion channel.
    pub channel: String,
    /// Factor applied after the unit conversion (±1: the sign convention).
    pub sign: f64,
}

/// A hip-joint-centre (or other) position: forward and up components in m.
#[derive(Clone, Debug, PartialEq)]
pub struct PositionSource {
    /// Point label (matched exactly or after a `Subject:` prefix), e.g. `RHJC`.
    pub point: String,
    /// Motion channel of the forward component, e.g. `hip_x_r`.
    pub forward_channel: String,
    /// Motion channel of the up component, e.g. `hip_y_r`.
    pub up_channel: String,
}

/// Which foot loads which plate.
#[derive(Clone, Debug, PartialEq)]
pub enum PlateAssignment {
    /// Every contact on plate k goes to `sides[k]` (`None`: ignore the plate).
    Fixed(Vec<Option<Side>>),
    /// Each contact goes to the foot whose heel marker is nearer (module docs).
    NearestHeel,
}

/// Options of [`C3dTrial::to_motion`].
#[derive(Clone, Debug, PartialEq)]
pub struct C3dOptions {
    /// Angle channels; the first source found for a channel wins, missing points are skipped.
    pub angles: Vec<AngleSource>,
    /// Position channels (default `RHJC`/`LHJC` → `hip_x_r`, `hip_y_r`, …); missing points are
    /// skipped.
    pub positions: Vec<PositionSource>,
    /// The C3D lab axis along the walking direction.
    pub forward: LabAxis,
    /// The C3D lab axis pointing up.
    pub up: LabAxis,
    /// Which foot loads which plate (default [`PlateAssignment::NearestHeel`]).
    pub plates: PlateAssignment,
    /// Contact when the force normal to the plate exceeds this (N).
    pub contact_threshold_n: f64,
}

impl Default for C3dOptions {
    fn default() -> Self {
        Self {
            angles: plug_in_gait_angles(),
            positions: ["r", "l"]
                .map(|s| PositionSource {
                    point: format!("{}HJC", s.to_uppercase()),
                    forward_channel: format!("hip_x_{s}"),
                    up_channel: format!("hip_y_{s}"),
                })
                .to_vec(),
            forward: LabAxis::PlusX,
            up: LabAxis::PlusZ,
            plates: PlateAssignment::NearestHeel,
            contact_threshold_n: 20.0,
        }
    }
}

/// The Plug-in Gait model outputs (X components, Plug-in Gait signs = Exoforge signs).
pub fn plug_in_gait_angles() -> Vec<AngleSource> {
    let mut v = Vec::new();
    for (prefix, suffix) in [("R", "_r"), ("L", "_l")] {
        for (point, channel) in [
            ("HipAngles", "hip_flexion"),
            ("KneeAngles", "knee_flexion"),
            ("AnkleAngles", "ankle_dorsiflexion"),
        ] {
            v.push(AngleSource {
                point: format!("{prefix}{point}"),
                component: 0,
                channel: format!("{channel}{suffix}"),
                sign: 1.0,
            });
        }
    }
    for point in ["RPelvisAngles", "LPelvisAngles"] {
        v.push(AngleSource {
            point: point.into(),
            component: 0,
            channel: "pelvis_tilt".into(),
            sign: 1.0,
        });
    }
    v
}

/// The ground reaction under one plate per point frame, in the C3D lab frame: force on the foot
/// (N), centre of pressure (m), free moment about the up axis (N·m), zero without contact.
#[derive(Clone, Debug, PartialEq)]
pub struct PlateReaction {
    /// Ground reaction force on the foot per frame (N, lab frame).
    pub force_n: Vec<[f64; 3]>,
    /// Centre of pressure per frame (m, lab frame).
    pub cop_m: Vec<[f64; 3]>,
    /// Free moment on the foot about the lab up axis per frame (N·m).
    pub free_moment_nm: Vec<f64>,
    /// Whether the frame's normal force exceeds the contact threshold.
    pub contact: Vec<bool>,
}

type V3 = nalgebra::Vector3<f64>;

fn v3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

impl C3dTrial {
    /// Time of each frame (s from the start of the capture).
    pub fn time_s(&self) -> Vec<f64> {
        (0..self.frames)
            .map(|k| (self.first_frame + k).saturating_sub(1) as f64 / self.frame_rate_hz)
            .collect()
    }

    /// The point labelled `label` (exactly, or after a `Subject:` prefix).
    pub fn point(&self, label: &str) -> Option<&C3dPoint> {
        self.points.iter().find(|p| p.label == label).or_else(|| {
            self.points
                .iter()
                .find(|p| p.label.rsplit(':').next() == Some(label))
        })
    }

    /// The analog channel labelled `label` (exactly).
    pub fn analog_channel(&self, label: &str) -> Option<&C3dAnalog> {
        self.analog.iter().find(|a| a.label == label)
    }

    fn content(&self, message: String) -> C3dError {
        C3dError::Content {
            file: self.file.clone(),
            message,
        }
    }

    /// Metres per POINT:UNITS unit.
    pub fn length_scale(&self) -> Result<f64, C3dError> {
        match self.length_unit.as_str() {
            "mm" => Ok(1e-3),
            "cm" => Ok(1e-2),
            "m" => Ok(1.0),
            other => Err(self.content(format!("POINT:UNITS '{other}' (allowed: mm, cm, m)"))),
        }
    }

    /// Radians per POINT:ANGLE_UNITS unit.
    pub fn angle_scale(&self) -> Result<f64, C3dError> {
        match self.angle_unit.to_ascii_lowercase().as_str() {
            "deg" | "degrees" => Ok(std::f64::consts::PI / 180.0),
            "rad" | "radians" => Ok(1.0),
            other => Err(self.content(format!("POINT:ANGLE_UNITS '{other}' (allowed: deg, rad)"))),
        }
    }

    /// A point's values scaled by `scale`, every frame valid.
    fn complete(&self, point: &C3dPoint, scale: f64) -> Result<Vec<V3>, C3dError> {
        point
            .values
            .iter()
            .zip(&point.valid)
            .enumerate()
            .map(|(i, (v, ok))| {
                if *ok {
                    Ok(v3(*v) * scale)
                } else {
                    Err(self.content(format!("point '{}' has no data at frame {} (negative residual): fill the gap or trim the trial", point.label, self.first_frame + i)))
                }
            })
            .collect()
    }

    /// The reaction on the foot under plate `plate` (TYPE 2 only); `up` is the lab's up axis.
    pub fn plate_reaction(
        &self,
        plate: usize,
        up: LabAxis,
        threshold_n: f64,
    ) -> Result<PlateReaction, C3dError> {
        let fp = self
            .plates
            .get(plate)
            .ok_or_else(|| self.content(format!("no force plate {}", plate + 1)))?;
        let name = format!("force plate {}", plate + 1);
        if fp.plate_type != 2 {
            return Err(self.content(format!(
                "{name}: TYPE {} is not supported (TYPE 2: Fx, Fy, Fz, Mx, My, Mz)",
                fp.plate_type
            )));
        }
        let length = self.length_scale()?;
        let mut channels = Vec::with_capacity(6);
        for (k, slot) in fp.channels[..6].iter().enumerate() {
            let index = slot.ok_or_else(|| {
                self.content(format!("{name}: no analog channel for output {}", k + 1))
            })?;
            let channel = &self.analog[index];
            let unit: String = channel
                .unit
                .chars()
                .filter(|c| !matches!(c, '.' | ' ' | '·' | '*'))
                .collect::<String>()
                .to_ascii_lowercase();
            let scale = match (k < 3, unit.as_str()) {
                (true, "n") => 1.0,
                (false, "nmm") => 1e-3,
                (false, "nm") => 1.0,
                _ => return Err(self.content(format!("{name}: analog channel '{}' has unit '{}' (allowed: N for forces, Nmm or Nm for moments)", channel.label, channel.unit))),
            };
            channels.push((&channel.values, scale));
        }
        // Plate axes in the lab from the corners.
        let c = fp.corners.map(|p| v3(p) * length);
        let x = (c[0] + c[3] - c[1] - c[2]).try_normalize(1e-9);
        let y_raw = c[0] + c[1] - c[2] - c[3];
        let (Some(x), Some(_)) = (x, y_raw.try_normalize(1e-9)) else {
            return Err(self.content(format!(
                "{name}: degenerate FORCE_PLATFORM:CORNERS {:?}",
                fp.corners
            )));
        };
        let y = (y_raw - x * y_raw.dot(&x))
            .try_normalize(1e-9)
            .ok_or_else(|| self.content(format!("{name}: corners do not span a plane")))?;
        let z = x.cross(&y);
        let rotation = nalgebra::Matrix3::from_columns(&[x, y, z]);
        let origin = v3(fp.origin) * length;
        let centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
        let plate_origin = centre - rotation * origin;
        let up = v3(up.vector());
        let height = origin.z;
        let n = self.frames;
        let step = self.analog_samples_per_frame.max(1);
        let mut out = PlateReaction {
            force_n: vec![[0.0; 3]; n],
            cop_m: vec![[0.0; 3]; n],
            free_moment_nm: vec![0.0; n],
            contact: vec![false; n],
        };
        for i in 0..n {
            let s = |k: usize| channels[k].0[i * step] * channels[k].1;
            let (f, m) = (V3::new(s(0), s(1), s(2)), V3::new(s(3), s(4), s(5)));
            if f.z.abs() < threshold_n || f.z == 0.0 {
                continue;
            }
            let px = (height * f.x - m.y) / f.z;
            let py = (m.x + height * f.y) / f.z;
            let tz = m.z - (px * f.y - py * f.x);
            let cop = plate_origin + rotation * V3::new(px, py, height);
            let force = -(rotation * f);
            let free = -tz * z.dot(&up);
            if cop.iter().chain(force.iter()).any(|v| !v.is_finite()) || !free.is_finite() {
                return Err(self.content(format!(
                    "{name}: frame {}: non-finite reaction",
                    self.first_frame + i
                )));
            }
            out.force_n[i] = force.into();
            out.cop_m[i] = cop.into();
            out.free_moment_nm[i] = free;
            out.contact[i] = true;
        }
        Ok(out)
    }

    /// The trial as a [`Motion`] (conventions in the module docs).
    pub fn to_motion(&self, options: &C3dOptions) -> Result<Motion, C3dError> {
        let (fwd, up) = (v3(options.forward.vector()), v3(options.up.vector()));
        if fwd.dot(&up) != 0.0 {
            return Err(self.content(format!(
                "forward axis {:?} and up axis {:?} must be perpendicular",
                options.forward, options.up
            )));
        }
        let right = fwd.cross(&up);
        let to_exo = |v: &V3| [fwd.dot(v), up.dot(v), right.dot(v)];
        let mut motion = Motion {
            name: self.file.clone(),
            source: format!(
                "C3D file {} ({} frames at {} Hz from frame {}; read by c3dio 0.8)",
                self.file, self.frames, self.frame_rate_hz, self.first_frame
            ),
            time_s: self.time_s(),
            ..Default::default()
        };
        for source in &options.angles {
            if motion.angles_rad.contains_key(&source.channel) {
                continue;
            }
            let Some(point) = self.point(&source.point) else {
                continue;
            };
            if source.component > 2 {
                return Err(self.content(format!(
                    "angle source '{}': component {} (allowed 0, 1, 2)",
                    source.point, source.component
                )));
            }
            let values = self.complete(point, self.angle_scale()? * source.sign)?;
            motion.angles_rad.insert(
                source.channel.clone(),
                values.iter().map(|v| v[source.component]).collect(),
            );
        }
        for source in &options.positions {
            let Some(point) = self.point(&source.point) else {
                continue;
            };
            let values = self.complete(point, self.length_scale()?)?;
            motion.positions_m.insert(
                source.forward_channel.clone(),
                values.iter().map(|v| fwd.dot(v)).collect(),
            );
            motion.positions_m.insert(
                source.up_channel.clone(),
                values.iter().map(|v| up.dot(v)).collect(),
            );
        }
        motion.ground = self.ground(options, &up, &to_exo)?;
        motion.events = self
            .events
            .iter()
            .filter_map(|e| {
                let kind = match e.label.to_ascii_lowercase().as_str() {
                    "foot strike" => GaitEventKind::HeelStrike,
                    "foot off" => GaitEventKind::ToeOff,
                    _ => return None,
                };
                let side = match e.context.to_ascii_lowercase().as_str() {
                    "right" => Side::Right,
                    "left" => Side::Left,
                    _ => return None,
                };
                Some(GaitEvent {
                    side,
                    kind,
                    time_s: e.time_s,
                })
            })
            .collect();
        motion.events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        motion.validate().map_err(|source| C3dError::Motion {
            file: self.file.clone(),
            source,
        })?;
        Ok(motion)
    }

    fn ground(
        &self,
        options: &C3dOptions,
        up: &V3,
        to_exo: &dyn Fn(&V3) -> [f64; 3],
    ) -> Result<Vec<GroundReactionTrack>, C3dError> {
        if self.plates.is_empty() {
            return Ok(Vec::new());
        }
        let up_axis = options.up;
        let reactions: Vec<PlateReaction> = (0..self.plates.len())
            .map(|k| self.plate_reaction(k, up_axis, options.contact_threshold_n))
            .collect::<Result<_, _>>()?;
        let n = self.frames;
        // Contacts: (plate, frames, side).
        let mut contacts: Vec<(usize, Range<usize>, Side)> = Vec::new();
        let heels = |side: Side| -> Option<&C3dPoint> {
            let names: [&str; 2] = if side == Side::Right {
                ["RHEE", "RANK"]
            } else {
                ["LHEE", "LANK"]
            };
            names.iter().find_map(|l| self.point(l))
        };
        for (k, r) in reactions.iter().enumerate() {
            let mut i = 0;
            while i < n {
                if !r.contact[i] {
                    i += 1;
                    continue;
                }
                let start = i;
                while i < n && r.contact[i] {
                    i += 1;
                }
                let frames = start..i;
                let side = match &options.plates {
                    PlateAssignment::Fixed(sides) => match sides.get(k) {
                        Some(Some(side)) => *side,
                        Some(None) => continue,
                        None => {
                            return Err(self.content(format!(
                                "plate assignment gives {} plates, the file has {}",
                                sides.len(),
                                self.plates.len()
                            )))
                        }
                    },
                    PlateAssignment::NearestHeel => {
                        let mean_cop = frames.clone().map(|f| v3(r.cop_m[f])).sum::<V3>()
                            / frames.len() as f64;
                        let scale = self.length_scale()?;
                        let mut best: Option<(f64, Side)> = None;
                        for side in [Side::Right, Side::Left] {
                            let heel = heels(side).ok_or_else(|| {
                                self.content(format!("no {} heel marker ({}) to assign force plate {} by the nearest heel: give the plate → foot assignment", if side == Side::Right { "right" } else { "left" }, if side == Side::Right { "RHEE or RANK" } else { "LHEE or LANK" }, k + 1))
                            })?;
                            let valid: Vec<V3> = frames
                                .clone()
                                .filter(|&f| heel.valid[f])
                                .map(|f| v3(heel.values[f]) * scale)
                                .collect();
                            if valid.is_empty() {
                                return Err(self.content(format!("marker '{}' has no data during the contact on force plate {} (frames {}–{})", heel.label, k + 1, self.first_frame + frames.start, self.first_frame + frames.end - 1)));
                            }
                            let d = valid.iter().sum::<V3>() / valid.len() as f64 - mean_cop;
                            let horizontal = (d - up * d.dot(up)).norm();
                            if best.is_none_or(|(b, _)| horizontal < b) {
                                best = Some((horizontal, side));
                            }
                        }
                        best.map(|(_, s)| s).unwrap_or(Side::Right)
                    }
                };
                contacts.push((k, frames, side));
            }
        }
        let mut sides: Vec<Side> = match &options.plates {
            PlateAssignment::Fixed(s) => s.iter().flatten().copied().collect(),
            PlateAssignment::NearestHeel => contacts.iter().map(|c| c.2).collect(),
        };
        sides.sort();
        sides.dedup();
        let mut tracks = Vec::new();
        for side in sides {
            let mut track = GroundReactionTrack {
                side,
                force_n: vec![[0.0; 3]; n],
                cop_m: vec![[0.0; 3]; n],
                free_moment_nm: vec![0.0; n],
            };
            for i in 0..n {
                // (force, CoP, free moment) in the Exoforge frame of every plate this foot loads.
                let parts: Vec<(V3, V3, f64)> = contacts
                    .iter()
                    .filter(|(_, frames, s)| *s == side && frames.contains(&i))
                    .map(|(k, _, _)| {
                        let r = &reactions[*k];
                        (
                            v3(to_exo(&v3(r.force_n[i]))),
                            v3(to_exo(&v3(r.cop_m[i]))),
                            r.free_moment_nm[i],
                        )
                    })
                    .collect();
                if parts.is_empty() {
                    continue;
                }
                let force: V3 = parts.iter().map(|p| p.0).sum();
                let vertical: f64 = parts.iter().map(|p| p.0.y).sum();
                let cop = if vertical.abs() > 1e-9 {
                    parts.iter().map(|p| p.1 * p.0.y).sum::<V3>() / vertical
                } else {
                    parts.iter().map(|p| p.1).sum::<V3>() / parts.len() as f64
                };
                let free = parts.iter().map(|(f, c, t)| t + (c - cop).cross(f).y).sum();
                track.force_n[i] = force.into();
                track.cop_m[i] = cop.into();
                track.free_moment_nm[i] = free;
            }
            tracks.push(track);
        }
        Ok(tracks)
    }
}
