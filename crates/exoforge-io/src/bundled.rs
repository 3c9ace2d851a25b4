//! Reference data compiled into the binary, and the readers that turn it into typed tables.
//!
//! - [`BundledCsv`]: one embedded CSV file (name, path in the repository, text);
//!   [`WINTER_APPENDIX_A_FILES`] lists the Winter files.
//! - [`WinterAppendixA`]: Winter (2009) Appendix A, one walking stride of the right side in the
//!   sagittal plane, Tables A.1–A.5 (markers, segment and joint kinematics, reactions and
//!   moments). Provenance in `data/gait/winter2009_appendix_A/README.md`.
//!
//! Even though the data are bundled, every reader returns a [`TableError`] instead of
//! panicking.

pub use crate::csv_table::{CellMismatch, CsvTable, TableError};

/// An embedded CSV file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BundledCsv {
    /// File name, e.g. `winter_A1_raw_coords_cm.csv`.
    pub name: &'static str,
    /// Path of the original in the repository, relative to its root.
    pub path: &'static str,
    /// The file's text.
    pub text: &'static str,
}

macro_rules! winter_csv {
    ($file:literal) => {
        BundledCsv {
            name: $file,
            path: concat!("data/gait/winter2009_appendix_A/", $file),
            text: include_str!(concat!("../../../data/gait/winter2009_appendix_A/", $file)),
        }
    };
}

/// Table A.1: raw marker coordinates (cm).
pub const WINTER_A1: BundledCsv = winter_csv!("winter_A1_raw_coords_cm.csv");
/// Table A.2: filtered marker positions, velocities and accelerations (SI).
pub const WINTER_A2: BundledCsv = winter_csv!("winter_A2_filtered_marker_kinematics.csv");
/// Table A.3: segment angles, angular velocities and accelerations; CoM kinematics.
pub const WINTER_A3: BundledCsv = winter_csv!("winter_A3_segment_kinematics.csv");
/// Table A.4: joint angles (deg), angular velocities and accelerations.
pub const WINTER_A4: BundledCsv = winter_csv!("winter_A4_joint_angular_kinematics.csv");
/// Table A.5: ground reaction, centre of pressure, joint reaction forces and moments.
pub const WINTER_A5: BundledCsv = winter_csv!("winter_A5_reaction_forces_moments.csv");
/// Table A.7: joint muscle powers and power transfers (W), frames 2–70, with the segment
/// angular velocities used for them.
pub const WINTER_A7: BundledCsv = winter_csv!("winter_A7_joint_power.csv");

/// Every bundled Winter Appendix A file.
pub const WINTER_APPENDIX_A_FILES: [BundledCsv; 6] = [
    WINTER_A1, WINTER_A2, WINTER_A3, WINTER_A4, WINTER_A5, WINTER_A7,
];

/// Example leg motion for `exoforge torques` without `--motion`: Winter's stride (A.4 angles
/// and the ½ HAT angle as trunk flexion) from heel contact to heel contact, on a 0–100 % grid.
pub const EXAMPLE_WALKING: BundledCsv = BundledCsv {
    name: "winter_walking_angles.csv",
    path: "data/examples/winter_walking_angles.csv",
    text: include_str!("../../../data/examples/winter_walking_angles.csv"),
};
/// Stride duration of [`EXAMPLE_WALKING`] (s): heel contact frame 28 → 97.
pub const EXAMPLE_WALKING_STRIDE_S: f64 = 0.987;
/// Toe off of [`EXAMPLE_WALKING`] (% of the cycle from heel contact).
pub const EXAMPLE_WALKING_TOE_OFF_PCT: f64 = 60.89;

/// Body mass of Winter's subject (kg). One caption says 55.7 kg; the segment forces of Table A.5
/// fit 56.7 kg.
pub const WINTER_BODY_MASS_KG: f64 = 56.7;

/// Markers of Winter's trial (Table A.1; A.2 holds the first six).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WinterMarker {
    /// Rib cage (columns `rib_…`).
    Rib,
    /// Greater trochanter, the hip marker (`hip_…`).
    GreaterTrochanter,
    /// Knee (`knee_…`).
    Knee,
    /// Head of the fibula (`fibula_…`).
    FibulaHead,
    /// Lateral malleolus, the ankle marker (`ankle_…`).
    LateralMalleolus,
    /// Heel (`heel_…`).
    Heel,
    /// Fifth metatarsal (`mt5_…`; raw coordinates only).
    FifthMetatarsal,
    /// Toe (`toe_…`; raw coordinates only).
    Toe,
}

impl WinterMarker {
    /// Every marker, in the column order of Table A.1.
    pub const ALL: [Self; 8] = [
        Self::Rib,
        Self::GreaterTrochanter,
        Self::Knee,
        Self::FibulaHead,
        Self::LateralMalleolus,
        Self::Heel,
        Self::FifthMetatarsal,
        Self::Toe,
    ];

    /// Prefix of the marker's columns in the CSV files (`hip_x_cm`, `ankle_vx_mps`, …).
    pub fn column_prefix(self) -> &'static str {
        match self {
            Self::Rib => "rib",
            Self::GreaterTrochanter => "hip",
            Self::Knee => "knee",
            Self::FibulaHead => "fibula",
            Self::LateralMalleolus => "ankle",
            Self::Heel => "heel",
            Self::FifthMetatarsal => "mt5",
            Self::Toe => "toe",
        }
    }

    /// Whether Table A.2 (filtered kinematics) holds this marker.
    pub fn is_filtered(self) -> bool {
        !matches!(self, Self::FifthMetatarsal | Self::Toe)
    }
}

/// Segments of Table A.3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WinterSegment {
    /// Lateral malleolus → 5th metatarsal.
    Foot,
    /// Shank: knee → lateral malleolus.
    Leg,
    /// Greater trochanter → knee.
    Thigh,
    /// Half of head, arms and trunk.
    HalfHat,
}

/// Segment definition and parameters that reproduce Table A.5.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WinterSegmentParameters {
    /// Marker at the segment's proximal end (the CoM is measured from it).
    pub proximal: WinterMarker,
    /// Marker at the segment's distal end.
    pub distal: WinterMarker,
    /// Segment mass / body mass: 0.014 / 0.047 / 0.100 for foot / leg / thigh, as used in A.5
    /// (Table 4.1 of the book, after Dempster, prints 0.0145 / 0.0465 / 0.100).
    pub mass_fraction: f64,
    /// CoM distance from the proximal marker / segment length.
    pub com_from_proximal_fraction: f64,
    /// Radius of gyration about the CoM / segment length (Table 4.1).
    pub radius_of_gyration_fraction: f64,
}

impl WinterSegment {
    /// Every segment, in Table A.3's order.
    pub const ALL: [Self; 4] = [Self::Foot, Self::Leg, Self::Thigh, Self::HalfHat];

    /// Prefix of the segment's columns in Table A.3 (`foot_theta_deg`, `foot_com_x_m`, …).
    pub fn column_prefix(self) -> &'static str {
        match self {
            Self::Foot => "foot",
            Self::Leg => "leg",
            Self::Thigh => "thigh",
            Self::HalfHat => "halfHAT",
        }
    }

    /// The parameters of the lower-limb segments (foot = lateral malleolus → 5th metatarsal,
    /// leg = knee → lateral malleolus, thigh = greater trochanter → knee); `None` for ½ HAT.
    pub fn a5_parameters(self) -> Option<WinterSegmentParameters> {
        use WinterMarker as M;
        let p = |proximal, distal, mass_fraction, com_from_proximal_fraction, rho| {
            Some(WinterSegmentParameters {
                proximal,
                distal,
                mass_fraction,
                com_from_proximal_fraction,
                radius_of_gyration_fraction: rho,
            })
        };
        match self {
            Self::Foot => p(M::LateralMalleolus, M::FifthMetatarsal, 0.014, 0.5, 0.475),
            Self::Leg => p(M::Knee, M::LateralMalleolus, 0.047, 0.433, 0.302),
            Self::Thigh => p(M::GreaterTrochanter, M::Knee, 0.100, 0.433, 0.323),
            Self::HalfHat => None,
        }
    }
}

/// Joints of Table A.4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum WinterJoint {
    /// Positive in dorsiflexion (heel → 5th metatarsal line against the leg).
    Ankle,
    /// Positive in flexion (fibula head → malleolus line against the thigh).
    Knee,
    /// Positive in flexion.
    Hip,
}

impl WinterJoint {
    /// Every joint, in Table A.4's order.
    pub const ALL: [Self; 3] = [Self::Ankle, Self::Knee, Self::Hip];

    /// Prefix of the joint's columns in Table A.4 (`knee_theta_deg`, …).
    pub fn column_prefix(self) -> &'static str {
        match self {
            Self::Ankle => "ankle",
            Self::Knee => "knee",
            Self::Hip => "hip",
        }
    }
}

/// A gait event of the right foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GaitEventKind {
    /// `TOR`.
    ToeOffRight,
    /// `HCR`.
    HeelContactRight,
}

impl GaitEventKind {
    /// The code in the tables' event column (`TOR`, `HCR`).
    pub fn code(self) -> &'static str {
        match self {
            Self::ToeOffRight => "TOR",
            Self::HeelContactRight => "HCR",
        }
    }

    /// The event of a table code; `None` for any other text (case-sensitive).
    pub fn from_code(code: &str) -> Option<Self> {
        match code {
            "TOR" => Some(Self::ToeOffRight),
            "HCR" => Some(Self::HeelContactRight),
            _ => None,
        }
    }
}

/// One event of the trial (from the tables' event column).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitEvent {
    /// Toe off or heel contact of the right foot.
    pub kind: GaitEventKind,
    /// Frame number as printed (1-based).
    pub frame: u32,
    /// Index into the per-frame vectors (0-based).
    pub index: usize,
    /// Time of the frame (s).
    pub time_s: f64,
}

/// A planar point trajectory (m).
#[derive(Clone, Debug, PartialEq)]
pub struct PointTrack {
    /// Horizontal coordinate per frame (m; forward positive).
    pub x_m: Vec<f64>,
    /// Vertical coordinate per frame (m; up positive).
    pub y_m: Vec<f64>,
}

/// Position, velocity and acceleration along one axis (m, m/s, m/s²).
#[derive(Clone, Debug, PartialEq)]
pub struct AxisKinematics {
    /// Position per frame (m).
    pub position: Vec<f64>,
    /// Velocity per frame (m/s).
    pub velocity: Vec<f64>,
    /// Acceleration per frame (m/s²).
    pub acceleration: Vec<f64>,
}

/// A filtered marker (Table A.2) or a segment CoM (Table A.3).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarKinematics {
    /// Along the horizontal (forward) axis.
    pub x: AxisKinematics,
    /// Along the vertical (up) axis.
    pub y: AxisKinematics,
}

/// Angle (deg), angular velocity (rad/s), angular acceleration (rad/s²).
#[derive(Clone, Debug, PartialEq)]
pub struct AngularKinematics {
    /// Angle per frame (deg).
    pub angle_deg: Vec<f64>,
    /// Angular velocity per frame (rad/s).
    pub omega_radps: Vec<f64>,
    /// Angular acceleration per frame (rad/s²).
    pub alpha_radps2: Vec<f64>,
}

/// One segment of Table A.3: absolute angle counter-clockwise from +x, and its CoM.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentTrack {
    /// The segment's absolute angle, counter-clockwise from +x.
    pub angle: AngularKinematics,
    /// The segment's centre of mass.
    pub com: PlanarKinematics,
}

/// A planar force (N).
#[derive(Clone, Debug, PartialEq)]
pub struct ForceTrack {
    /// Horizontal component per frame (N; forward positive).
    pub x_n: Vec<f64>,
    /// Vertical component per frame (N; up positive).
    pub y_n: Vec<f64>,
}

/// Table A.5. Every force and moment acts **on the named segment** at the named joint, moments
/// counter-clockwise positive (x forward, y up, viewed from the right): e.g.
/// `foot_ankle_moment_nm` = −`leg_ankle_moment_nm`.
#[derive(Clone, Debug, PartialEq)]
pub struct WinterReactions {
    /// Ground reaction on the foot.
    pub ground_force: ForceTrack,
    /// Centre of pressure x (m); it lies on the floor, y = 0. Zero in swing.
    pub cop_x_m: Vec<f64>,
    /// Joint reaction force on the foot at the ankle (N).
    pub foot_ankle_force: ForceTrack,
    /// Moment on the foot at the ankle (N·m, CCW +).
    pub foot_ankle_moment_nm: Vec<f64>,
    /// Joint reaction force on the leg (shank) at the ankle (N).
    pub leg_ankle_force: ForceTrack,
    /// Moment on the leg at the ankle (N·m, CCW +).
    pub leg_ankle_moment_nm: Vec<f64>,
    /// Joint reaction force on the leg at the knee (N).
    pub leg_knee_force: ForceTrack,
    /// Moment on the leg at the knee (N·m, CCW +).
    pub leg_knee_moment_nm: Vec<f64>,
    /// Joint reaction force on the thigh at the knee (N).
    pub thigh_knee_force: ForceTrack,
    /// Moment on the thigh at the knee (N·m, CCW +).
    pub thigh_knee_moment_nm: Vec<f64>,
    /// Joint reaction force on the thigh at the hip (N).
    pub thigh_hip_force: ForceTrack,
    /// Moment on the thigh at the hip (N·m, CCW +).
    pub thigh_hip_moment_nm: Vec<f64>,
}

/// Winter (2009) Appendix A, Tables A.1–A.5: 106 frames at ~69.9 frames/s, toe-off right at
/// frames 1 and 70, heel contact right at 28 and 97. Per-frame vectors all have
/// [`WinterAppendixA::len`] entries.
#[derive(Clone, Debug, PartialEq)]
pub struct WinterAppendixA {
    frames: Vec<u32>,
    time_s: Vec<f64>,
    events: Vec<GaitEvent>,
    raw_markers: Vec<PointTrack>,
    filtered_markers: Vec<PlanarKinematics>,
    segments: Vec<SegmentTrack>,
    joints: Vec<AngularKinematics>,
    reactions: WinterReactions,
}

fn axis(table: &CsvTable, prefix: &str, axis: &str) -> Result<AxisKinematics, TableError> {
    Ok(AxisKinematics {
        position: table.numbers(&format!("{prefix}_{axis}_m"))?,
        velocity: table.numbers(&format!("{prefix}_v{axis}_mps"))?,
        acceleration: table.numbers(&format!("{prefix}_a{axis}_mps2"))?,
    })
}

fn planar(table: &CsvTable, prefix: &str) -> Result<PlanarKinematics, TableError> {
    Ok(PlanarKinematics {
        x: axis(table, prefix, "x")?,
        y: axis(table, prefix, "y")?,
    })
}

fn angular(table: &CsvTable, prefix: &str) -> Result<AngularKinematics, TableError> {
    Ok(AngularKinematics {
        angle_deg: table.numbers(&format!("{prefix}_theta_deg"))?,
        omega_radps: table.numbers(&format!("{prefix}_omega_radps"))?,
        alpha_radps2: table.numbers(&format!("{prefix}_alpha_radps2"))?,
    })
}

fn force(table: &CsvTable, prefix: &str) -> Result<ForceTrack, TableError> {
    Ok(ForceTrack {
        x_n: table.numbers(&format!("{prefix}_Rx_N"))?,
        y_n: table.numbers(&format!("{prefix}_Ry_N"))?,
    })
}

impl WinterAppendixA {
    /// Reads the bundled tables: parsed once per process (the web page and populations ask
    /// for them on every study), a copy returned.
    pub fn load() -> Result<Self, TableError> {
        static PARSED: std::sync::OnceLock<Option<WinterAppendixA>> = std::sync::OnceLock::new();
        let parse = || {
            Self::parse(
                WINTER_A1.text,
                WINTER_A2.text,
                WINTER_A3.text,
                WINTER_A4.text,
                WINTER_A5.text,
            )
        };
        match PARSED.get_or_init(|| parse().ok()) {
            Some(w) => Ok(w.clone()),
            // Not reached with the tested bundled files; parsing again gives the typed error.
            None => parse(),
        }
    }

    /// Reads Tables A.1–A.5 from CSV texts laid out as the bundled files. Checks that every
    /// table has the frames and times of A.1 and that A.2–A.5 mark the same events.
    pub fn parse(a1: &str, a2: &str, a3: &str, a4: &str, a5: &str) -> Result<Self, TableError> {
        let t1 = CsvTable::parse(WINTER_A1.name, a1)?;
        let t2 = CsvTable::parse(WINTER_A2.name, a2)?;
        let t3 = CsvTable::parse(WINTER_A3.name, a3)?;
        let t4 = CsvTable::parse(WINTER_A4.name, a4)?;
        let t5 = CsvTable::parse(WINTER_A5.name, a5)?;

        let frame_numbers = t1.numbers("frame")?;
        let mut frames = Vec::with_capacity(frame_numbers.len());
        for (row, f) in frame_numbers.iter().enumerate() {
            if f.fract() != 0.0 || *f < 0.0 || *f > f64::from(u32::MAX) {
                return Err(t1.bad_number(row, "frame", &t1.text("frame")?[row]));
            }
            frames.push(*f as u32);
        }
        let time_s = t1.numbers("time_s")?;
        for t in [&t2, &t3, &t4, &t5] {
            t.check_same_column("frame", &t1, "frame")?;
            t.check_same_column("time_s", &t1, "time_s")?;
        }
        t5.check_same_column("time2_s", &t1, "time_s")?;
        for t in [&t3, &t4, &t5] {
            t.check_same_column("event", &t2, "event")?;
        }
        let mut events = Vec::new();
        for (index, code) in t2.text("event")?.iter().enumerate() {
            if code.is_empty() {
                continue;
            }
            let kind = GaitEventKind::from_code(code).ok_or_else(|| TableError::UnknownValue {
                file: t2.file().to_string(),
                column: "event".into(),
                allowed: "TOR, HCR or empty",
                line: t2.line(index),
                value: code.clone(),
            })?;
            events.push(GaitEvent {
                kind,
                frame: frames[index],
                index,
                time_s: time_s[index],
            });
        }

        let raw_markers = WinterMarker::ALL
            .iter()
            .map(|m| {
                let p = m.column_prefix();
                Ok(PointTrack {
                    x_m: t1.scaled_numbers(&format!("{p}_x_cm"), 0.01)?,
                    y_m: t1.scaled_numbers(&format!("{p}_y_cm"), 0.01)?,
                })
            })
            .collect::<Result<Vec<_>, TableError>>()?;
        let filtered_markers = WinterMarker::ALL
            .iter()
            .filter(|m| m.is_filtered())
            .map(|m| planar(&t2, m.column_prefix()))
            .collect::<Result<Vec<_>, _>>()?;
        let segments = WinterSegment::ALL
            .iter()
            .map(|s| {
                let p = s.column_prefix();
                Ok(SegmentTrack {
                    angle: angular(&t3, p)?,
                    com: planar(&t3, &format!("{p}_com"))?,
                })
            })
            .collect::<Result<Vec<_>, TableError>>()?;
        let joints = WinterJoint::ALL
            .iter()
            .map(|j| angular(&t4, j.column_prefix()))
            .collect::<Result<Vec<_>, _>>()?;
        let reactions = WinterReactions {
            ground_force: force(&t5, "foot_ground")?,
            cop_x_m: t5.numbers("ground_CoP_x_m")?,
            foot_ankle_force: force(&t5, "foot_ankle")?,
            foot_ankle_moment_nm: t5.numbers("foot_ankle_moment_Nm")?,
            leg_ankle_force: force(&t5, "leg_ankle")?,
            leg_ankle_moment_nm: t5.numbers("leg_ankle_moment_Nm")?,
            leg_knee_force: force(&t5, "leg_knee")?,
            leg_knee_moment_nm: t5.numbers("leg_knee_moment_Nm")?,
            thigh_knee_force: force(&t5, "thigh_knee")?,
            thigh_knee_moment_nm: t5.numbers("thigh_knee_moment_Nm")?,
            thigh_hip_force: force(&t5, "thigh_hip")?,
            thigh_hip_moment_nm: t5.numbers("thigh_hip_moment_Nm")?,
        };
        Ok(Self {
            frames,
            time_s,
            events,
            raw_markers,
            filtered_markers,
            segments,
            joints,
            reactions,
        })
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// True when the trial has no frames (never for the bundled tables).
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// Frame numbers as printed (1-based).
    pub fn frames(&self) -> &[u32] {
        &self.frames
    }

    /// Time of every frame (s).
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Events in frame order.
    pub fn events(&self) -> &[GaitEvent] {
        &self.events
    }

    /// [`WINTER_BODY_MASS_KG`].
    pub fn body_mass_kg(&self) -> f64 {
        WINTER_BODY_MASS_KG
    }

    /// Table A.1 raw coordinates, converted from cm to m.
    pub fn raw_marker(&self, marker: WinterMarker) -> &PointTrack {
        &self.raw_markers[marker as usize]
    }

    /// Table A.2 filtered kinematics; `None` for the markers A.2 does not hold (5th metatarsal,
    /// toe).
    pub fn filtered_marker(&self, marker: WinterMarker) -> Option<&PlanarKinematics> {
        // A.2's markers are the first ones of `WinterMarker::ALL`, in order.
        marker
            .is_filtered()
            .then(|| &self.filtered_markers[marker as usize])
    }

    /// Table A.3.
    pub fn segment(&self, segment: WinterSegment) -> &SegmentTrack {
        &self.segments[segment as usize]
    }

    /// Table A.4.
    pub fn joint(&self, joint: WinterJoint) -> &AngularKinematics {
        &self.joints[joint as usize]
    }

    /// Table A.5.
    pub fn reactions(&self) -> &WinterReactions {
        &self.reactions
    }

    /// Mean length (m) over the trial of a lower-limb segment, between the raw (Table A.1)
    /// markers of its definition; `None` for ½ HAT.
    pub fn mean_segment_length_m(&self, segment: WinterSegment) -> Option<f64> {
        let p = segment.a5_parameters()?;
        let (a, b) = (self.raw_marker(p.proximal), self.raw_marker(p.distal));
        let n = self.len().max(1) as f64;
        let sum: f64 = (0..self.len())
            .map(|i| (a.x_m[i] - b.x_m[i]).hypot(a.y_m[i] - b.y_m[i]))
            .sum();
        Some(sum / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winter_parse_rejects_inconsistent_tables() {
        let a1 = WINTER_A1.text.replacen("\n2,0.014,", "\n3,0.014,", 1);
        let err = WinterAppendixA::parse(
            &a1,
            WINTER_A2.text,
            WINTER_A3.text,
            WINTER_A4.text,
            WINTER_A5.text,
        )
        .unwrap_err();
        assert!(matches!(err, TableError::Mismatch(_)), "{err}");
        let a5 = WINTER_A5.text.replacen("TOR,", "XYZ,", 1);
        assert!(WinterAppendixA::parse(
            WINTER_A1.text,
            WINTER_A2.text,
            WINTER_A3.text,
            WINTER_A4.text,
            &a5
        )
        .is_err());
    }
}
