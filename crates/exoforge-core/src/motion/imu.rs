//! Inertial measurement units: segment orientations → joint angles, and orientation filters
//! (Madgwick 2010, Mahony et al. 2008) from raw gyroscope / accelerometer / magnetometer streams.
//! Pure computation; the CSV readers are in `exoforge_io::imu_csv`.
//!
//! # Frames and conventions
//!
//! * An orientation is a unit quaternion `q` = the rotation *from* a body frame (sensor or
//!   segment) *to* the navigation frame: `v_nav = q * v_body` (Hamilton product, nalgebra's
//!   `UnitQuaternion`). Rotation matrices likewise map body coordinates to navigation ones.
//! * Navigation frame of the filters: **NWU**, x = magnetic north (horizontal component of the
//!   local field), y = west, z = up; gravity points along −z. Without a magnetometer the heading
//!   about z is not observed (it starts from the initial orientation and drifts with the gyro).
//!   Orientations from elsewhere may use any navigation frame whose "up" is known
//!   ([`standing_frame`] takes it as an argument).
//! * Sensor frame: the right-handed frame of the sensor's axes as printed on it; the gyroscope in
//!   rad/s, the accelerometer as specific force in m/s² (reads +9.81 along the axis pointing up
//!   when at rest: the reaction to gravity), the magnetometer in any unit (only its direction is
//!   used; both accelerometer and magnetometer vectors are normalised).
//! * Anatomical segment frame (pelvis, trunk, thigh, shank, foot; as the ISB, Wu et al. 2002):
//!   x anterior, y superior (along the segment, distal → proximal; for the foot, y is normal to
//!   the sole), z = x × y to the **right** for both sides, so that sagittal rotations are about
//!   +z (the medio-lateral axis) with the same sense for both legs.
//! * Joint rotation `R_joint = R_proximalᵀ · R_distal` (the distal segment's frame in the
//!   proximal one), decomposed as the Cardan sequence **Z-X-Y** (rotating axes; the ISB / Grood &
//!   Suntay 1983 joint coordinate system): `R = Rz(α) · Rx(β) · Ry(γ)`, flexion α first about the
//!   proximal medio-lateral axis, then β about the floating (anterior) axis, then γ about the
//!   distal long axis. Signs ([`joint_angles`]): hip flexion = α, knee flexion = −α (the shank
//!   rotates backward), ankle dorsiflexion = α (toes up); adduction = β and internal rotation = γ
//!   on the right side, −β and −γ on the left.
//! * Forward lean of a single segment (trunk, pelvis) from the standing posture: the segment's
//!   orientation in the standing frame decomposed as Cardan **Y-Z-X**, `R = Ry(h) · Rz(λ) · Rx(μ)`
//!   (heading first, about the vertical, so that walking in any direction gives the same lean):
//!   lean = −λ (forward positive), see [`segment_lean`].
//! * Standing calibration ([`SegmentCalibration::from_standing`]): during a standing trial every
//!   segment's anatomical frame is taken to be one common frame `S` (x forward in the walking
//!   direction, y up; [`standing_frame`]), so the constant sensor-to-segment rotation of a sensor
//!   whose standing orientation is `Q₀` is `Q₀⁻¹ · S`, and the segment orientation at any time is
//!   `Q(t) · Q₀⁻¹ · S`. Then every joint rotation is the identity in the standing trial (zero
//!   joint angles) and the angles are decomposed about the standing frame's anatomical axes.
//!   Taking `S` = the distal sensor's standing orientation gives the plain joint-level offset
//!   `R_joint,0ᵀ · R_joint(t)`.
//! * The calibration removes constant sensor-to-segment rotations (right factors), not differences
//!   between the sensors' navigation frames (left factors): all orientations must share one
//!   navigation frame. A heading (yaw) offset δ between two sensors' frames conjugates the motion
//!   of one about the vertical and mixes flexion with abduction. Orientations fused with a
//!   magnetometer (or by one system) share north; raw streams without a magnetometer do not, and
//!   each sensor's frame is turned about the vertical by [`heading_correction`] so that a sensor
//!   axis of known anatomical direction in the standing trial points that way.
//!
//! # The paper's Euler angles
//!
//! Mikołajczyk et al. (2020), *Kinematic model of a hydraulic lower-limb exoskeleton*, section 2.1,
//! eq. (1): each sensor's orientation from its XYZ Euler angles φ, θ, ψ "about the U, V and W
//! axes" is the matrix whose first row is (cθcψ, −cθsψ, sθ), i.e. `R = Rx(φ) · Ry(θ) · Rz(ψ)`:
//! rotations about the moving x, then y′, then z″ axes (equivalently about the fixed z, y, x).
//! [`EulerSequence::XyzPaper`] implements exactly that; [`EulerSequence::ZyxYawPitchRoll`] is the
//! aerospace yaw-pitch-roll `Rz(ψ) · Ry(θ) · Rx(φ)` used by many IMU vendors (nalgebra's
//! `from_euler_angles(roll, pitch, yaw)`).

use super::Side;
use nalgebra::{
    Matrix3, Matrix3x4, Matrix6x4, Quaternion, Rotation3, UnitQuaternion, Vector3, Vector4, Vector6,
};
use std::collections::BTreeMap;
use std::ops::Range;

/// An orientation: the rotation from a body frame to the navigation frame.
pub type Orientation = UnitQuaternion<f64>;

// ---------------------------------------------------------------------------------------------
// Euler and Cardan angles

/// The order in which three angles (φ about x, θ about y, ψ about z) compose a rotation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EulerSequence {
    /// `R = Rx(φ) · Ry(θ) · Rz(ψ)`: the paper's eq. (1) (intrinsic x-y′-z″).
    #[default]
    XyzPaper,
    /// `R = Rz(ψ) · Ry(θ) · Rx(φ)`: yaw-pitch-roll (intrinsic z-y′-x″, aerospace).
    ZyxYawPitchRoll,
}

fn rx(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), a)
}
fn ry(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), a)
}
fn rz(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::z_axis(), a)
}

/// The orientation given by Euler angles `[φ, θ, ψ]` (rad; about x, y, z) in `sequence`.
pub fn rotation_from_euler(sequence: EulerSequence, [phi, theta, psi]: [f64; 3]) -> Orientation {
    let r = match sequence {
        EulerSequence::XyzPaper => rx(phi) * ry(theta) * rz(psi),
        EulerSequence::ZyxYawPitchRoll => rz(psi) * ry(theta) * rx(phi),
    };
    UnitQuaternion::from_rotation_matrix(&r)
}

/// The Euler angles `[φ, θ, ψ]` (rad) of `q` in `sequence`, with θ in [−π/2, π/2] (gimbal lock
/// at θ = ±π/2, where only φ ± ψ is defined).
pub fn euler_from_rotation(sequence: EulerSequence, q: &Orientation) -> [f64; 3] {
    let r = q.to_rotation_matrix();
    let m = r.matrix();
    match sequence {
        // Eq. (1): m02 = sθ, m12 = −sφ cθ, m22 = cφ cθ, m01 = −cθ sψ, m00 = cθ cψ.
        EulerSequence::XyzPaper => [
            (-m[(1, 2)]).atan2(m[(2, 2)]),
            m[(0, 2)].clamp(-1.0, 1.0).asin(),
            (-m[(0, 1)]).atan2(m[(0, 0)]),
        ],
        // m20 = −sθ, m21 = sφ cθ, m22 = cφ cθ, m10 = cθ sψ, m00 = cθ cψ.
        EulerSequence::ZyxYawPitchRoll => [
            m[(2, 1)].atan2(m[(2, 2)]),
            (-m[(2, 0)]).clamp(-1.0, 1.0).asin(),
            m[(1, 0)].atan2(m[(0, 0)]),
        ],
    }
}

/// Cardan Z-X-Y angles `[α, β, γ]` (rad) of `q`: `R = Rz(α) · Rx(β) · Ry(γ)`, β in [−π/2, π/2].
pub fn cardan_zxy(q: &Orientation) -> [f64; 3] {
    let r = q.to_rotation_matrix();
    let m = r.matrix();
    // m21 = sβ, m01 = −sα cβ, m11 = cα cβ, m20 = −cβ sγ, m22 = cβ cγ.
    [
        (-m[(0, 1)]).atan2(m[(1, 1)]),
        m[(2, 1)].clamp(-1.0, 1.0).asin(),
        (-m[(2, 0)]).atan2(m[(2, 2)]),
    ]
}

/// Cardan Y-Z-X angles `[h, λ, μ]` (rad) of `q`: `R = Ry(h) · Rz(λ) · Rx(μ)`, λ in [−π/2, π/2].
pub fn cardan_yzx(q: &Orientation) -> [f64; 3] {
    let r = q.to_rotation_matrix();
    let m = r.matrix();
    // m10 = sλ, m20 = −sh cλ, m00 = ch cλ, m12 = −cλ sμ, m11 = cλ cμ.
    [
        (-m[(2, 0)]).atan2(m[(0, 0)]),
        m[(1, 0)].clamp(-1.0, 1.0).asin(),
        (-m[(1, 2)]).atan2(m[(1, 1)]),
    ]
}

// ---------------------------------------------------------------------------------------------
// Joint angles

/// A lower-limb joint, with the proximal → distal segment pair of its rotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Pelvis → thigh.
    Hip,
    /// Thigh → shank.
    Knee,
    /// Shank → foot.
    Ankle,
}

/// The three rotations of a joint (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAngles {
    /// Flexion (hip, knee) or dorsiflexion (ankle), positive.
    pub flexion: f64,
    /// Adduction positive (knee: varus), on both sides.
    pub adduction: f64,
    /// Internal rotation positive, on both sides.
    pub internal_rotation: f64,
}

/// `R_proximalᵀ · R_distal`: the distal frame expressed in the proximal one.
pub fn joint_rotation(proximal: &Orientation, distal: &Orientation) -> Orientation {
    proximal.inverse() * distal
}

/// The angles of `joint` on `side` from the anatomical orientations of its proximal and distal
/// segments (Z-X-Y Cardan decomposition of the joint rotation, signs in the module docs).
pub fn joint_angles(
    joint: Joint,
    side: Side,
    proximal: &Orientation,
    distal: &Orientation,
) -> JointAngles {
    let [alpha, beta, gamma] = cardan_zxy(&joint_rotation(proximal, distal));
    let flexion = match joint {
        Joint::Hip | Joint::Ankle => alpha,
        Joint::Knee => -alpha,
    };
    let mirror = match side {
        Side::Right => 1.0,
        Side::Left => -1.0,
    };
    JointAngles {
        flexion,
        adduction: mirror * beta,
        internal_rotation: mirror * gamma,
    }
}

/// Forward lean (rad, positive forward) of a segment whose anatomical orientation is `segment`,
/// relative to the standing frame `standing` (Y-Z-X Cardan: heading removed first).
pub fn segment_lean(standing: &Orientation, segment: &Orientation) -> f64 {
    -cardan_yzx(&(standing.inverse() * segment))[1]
}

// ---------------------------------------------------------------------------------------------
// Standing calibration

/// The anatomical standing frame in navigation coordinates: y = `up`, x = the horizontal part of
/// `forward`, z = x × y (to the right). `None` if `forward` is (nearly) vertical or either vector
/// is zero or not finite.
pub fn standing_frame(forward: &Vector3<f64>, up: &Vector3<f64>) -> Option<Orientation> {
    let y = up.try_normalize(1e-12)?;
    let x = (forward - y * forward.dot(&y)).try_normalize(1e-3 * forward.norm())?;
    let z = x.cross(&y);
    let m = Matrix3::from_columns(&[x, y, z]);
    m.iter()
        .all(|v| v.is_finite())
        .then(|| UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)))
}

/// The rotation about `up` that turns the horizontal part of `from` onto the horizontal part of
/// `to` (navigation coordinates): the correction of a sensor's navigation frame whose heading
/// differs from the others' (no magnetometer). `None` if either is (nearly) vertical.
pub fn heading_correction(
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    up: &Vector3<f64>,
) -> Option<Orientation> {
    let up = up.try_normalize(1e-12)?;
    let horizontal = |v: &Vector3<f64>| (v - up * v.dot(&up)).try_normalize(1e-3 * v.norm());
    let (a, b) = (horizontal(from)?, horizontal(to)?);
    let angle = a.cross(&b).dot(&up).atan2(a.dot(&b));
    angle
        .is_finite()
        .then(|| UnitQuaternion::from_scaled_axis(up * angle))
}

/// The mean of nearby orientations: the normalised sum of the quaternions (signs aligned with the
/// first). `None` for an empty set or a degenerate sum.
pub fn mean_orientation<'a>(
    orientations: impl IntoIterator<Item = &'a Orientation>,
) -> Option<Orientation> {
    let mut iter = orientations.into_iter();
    let first = *iter.next()?.quaternion();
    let mut sum = first;
    for q in iter {
        let q = *q.quaternion();
        sum += if q.dot(&first) < 0.0 { -q } else { q };
    }
    let norm = sum.norm();
    (norm > 1e-9 && norm.is_finite()).then(|| UnitQuaternion::new_unchecked(sum / norm))
}

/// The constant rotation from a segment's anatomical frame to its sensor's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentCalibration {
    /// `sensor_from_segment`: segment orientation = sensor orientation · this.
    pub sensor_from_segment: Orientation,
}

impl SegmentCalibration {
    /// The sensor frame is the anatomical frame.
    pub fn identity() -> Self {
        Self {
            sensor_from_segment: UnitQuaternion::identity(),
        }
    }

    /// From the sensor's orientation in the standing trial and the standing frame (the segment's
    /// anatomical frame then): `Q₀⁻¹ · S`.
    pub fn from_standing(sensor_standing: &Orientation, standing: &Orientation) -> Self {
        Self {
            sensor_from_segment: sensor_standing.inverse() * standing,
        }
    }

    /// The segment's anatomical orientation from its sensor's orientation.
    pub fn segment(&self, sensor: &Orientation) -> Orientation {
        sensor * self.sensor_from_segment
    }
}

/// Segment names of the lower body, as the IMU readers use them.
pub const SEGMENTS: [&str; 8] = [
    "pelvis", "trunk", "thigh_r", "shank_r", "foot_r", "thigh_l", "shank_l", "foot_l",
];

/// A Motion angle channel from a pair of segments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointChannel {
    /// Motion channel name (`hip_flexion_r`, …).
    pub channel: &'static str,
    /// The joint.
    pub joint: Joint,
    /// The body side.
    pub side: Side,
    /// Name of the proximal segment (one of [`SEGMENTS`]).
    pub proximal: &'static str,
    /// Name of the distal segment (one of [`SEGMENTS`]).
    pub distal: &'static str,
}

/// The lower-body joints and their Motion channels (flexion only).
pub const JOINT_CHANNELS: [JointChannel; 6] = [
    JointChannel {
        channel: "hip_flexion_r",
        joint: Joint::Hip,
        side: Side::Right,
        proximal: "pelvis",
        distal: "thigh_r",
    },
    JointChannel {
        channel: "knee_flexion_r",
        joint: Joint::Knee,
        side: Side::Right,
        proximal: "thigh_r",
        distal: "shank_r",
    },
    JointChannel {
        channel: "ankle_dorsiflexion_r",
        joint: Joint::Ankle,
        side: Side::Right,
        proximal: "shank_r",
        distal: "foot_r",
    },
    JointChannel {
        channel: "hip_flexion_l",
        joint: Joint::Hip,
        side: Side::Left,
        proximal: "pelvis",
        distal: "thigh_l",
    },
    JointChannel {
        channel: "knee_flexion_l",
        joint: Joint::Knee,
        side: Side::Left,
        proximal: "thigh_l",
        distal: "shank_l",
    },
    JointChannel {
        channel: "ankle_dorsiflexion_l",
        joint: Joint::Ankle,
        side: Side::Left,
        proximal: "shank_l",
        distal: "foot_l",
    },
];

/// Single-segment lean channels: `trunk_flexion` (trunk) and `pelvis_tilt` (pelvis, anterior
/// positive), both relative to the standing posture.
pub const LEAN_CHANNELS: [(&str, &str); 2] =
    [("trunk_flexion", "trunk"), ("pelvis_tilt", "pelvis")];

/// How sensor orientations become segment orientations.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The standing frame `S` (for the lean channels; identity when the inputs are anatomical).
    pub standing: Orientation,
    /// Per segment; a segment not listed uses the identity.
    pub segments: BTreeMap<String, SegmentCalibration>,
}

impl Calibration {
    /// The inputs are already anatomical segment orientations (x anterior, y superior, z right)
    /// in a navigation frame whose axes are those of the standing posture.
    pub fn identity() -> Self {
        Self {
            standing: UnitQuaternion::identity(),
            segments: BTreeMap::new(),
        }
    }

    /// Standing calibration from the samples `standing_samples` of every segment's sensor
    /// orientations (averaged by [`mean_orientation`]) and the standing frame `standing`.
    /// `None` if the sample range is empty or out of bounds for a segment.
    pub fn from_standing(
        sensors: &BTreeMap<String, Vec<Orientation>>,
        standing_samples: Range<usize>,
        standing: Orientation,
    ) -> Option<Self> {
        let mut segments = BTreeMap::new();
        for (name, qs) in sensors {
            let mean = mean_orientation(qs.get(standing_samples.clone())?)?;
            segments.insert(
                name.clone(),
                SegmentCalibration::from_standing(&mean, &standing),
            );
        }
        Some(Self { standing, segments })
    }

    /// The anatomical orientation of `segment` from its sensor orientation.
    pub fn segment(&self, segment: &str, sensor: &Orientation) -> Orientation {
        self.segments
            .get(segment)
            .map_or(*sensor, |c| c.segment(sensor))
    }
}

/// The Motion angle channels (rad) computable from the sensor orientations present: the joints of
/// [`JOINT_CHANNELS`] whose two segments are given, and the [`LEAN_CHANNELS`] of given segments.
/// Every sequence must have the same length.
pub fn angle_channels(
    sensors: &BTreeMap<String, Vec<Orientation>>,
    calibration: &Calibration,
) -> BTreeMap<String, Vec<f64>> {
    let anatomical: BTreeMap<&str, Vec<Orientation>> = sensors
        .iter()
        .map(|(name, qs)| {
            (
                name.as_str(),
                qs.iter().map(|q| calibration.segment(name, q)).collect(),
            )
        })
        .collect();
    let mut out = BTreeMap::new();
    for j in JOINT_CHANNELS {
        if let (Some(p), Some(d)) = (anatomical.get(j.proximal), anatomical.get(j.distal)) {
            let values = p
                .iter()
                .zip(d)
                .map(|(p, d)| joint_angles(j.joint, j.side, p, d).flexion)
                .collect();
            out.insert(j.channel.to_string(), values);
        }
    }
    for (channel, segment) in LEAN_CHANNELS {
        if let Some(s) = anatomical.get(segment) {
            out.insert(
                channel.to_string(),
                s.iter()
                    .map(|q| segment_lean(&calibration.standing, q))
                    .collect(),
            );
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Orientation filters

/// A unit vector along `v`, or `None` if `v` is zero or not finite.
fn direction(v: &Vector3<f64>) -> Option<Vector3<f64>> {
    let n = v.norm();
    (n.is_finite() && n > 0.0).then(|| v / n)
}

/// The Earth-field reference in NWU from a measured field direction `m` (sensor frame) and the
/// current orientation: its horizontal part turned onto north, `[b_x, 0, b_z]`.
fn field_reference(q: &Orientation, m: &Vector3<f64>) -> (f64, f64) {
    let h = q.transform_vector(m);
    ((h.x * h.x + h.y * h.y).sqrt(), h.z)
}

/// `q ← normalise(q + q̇ dt)`, keeping the previous value if that is not finite.
fn integrate(q: &mut Orientation, qdot: &Quaternion<f64>, dt: f64) {
    let next = q.quaternion() + qdot * dt;
    let n = next.norm();
    if n.is_finite() && n > 0.0 {
        *q = UnitQuaternion::new_unchecked(next / n);
    }
}

/// Whether an update's gyroscope rate and time step are usable.
fn usable(gyro: &Vector3<f64>, dt: f64) -> bool {
    dt.is_finite() && dt > 0.0 && gyro.iter().all(|g| g.is_finite())
}

/// Madgwick's gradient-descent orientation filter (S. O. H. Madgwick, *An efficient orientation
/// filter for inertial and inertial/magnetic sensor arrays*, report, University of Bristol,
/// 2010), without the gyroscope-bias (ζ) extension.
///
/// The filter is `q̇ = ½ q ⊗ (0, ω) − β ∇f / ‖∇f‖`, where ∇f = Jᵀ f is the gradient of the
/// objective `f(q) = q* ⊗ d ⊗ q − s` stacked for gravity (d = (0, 0, 1), up; s = the normalised
/// accelerometer) and, with a magnetometer, for the Earth field (d = (b_x, 0, b_z) from the
/// measured field rotated to the navigation frame, s = the normalised magnetometer) — the
/// report's eqs. (25)–(34), (42)–(44). Each step of Δt: predict `q⁻ = normalise(q + ½ q ⊗ (0, ω)
/// Δt)`, then descend `q = normalise(q⁻ − β Δt ∇f(q⁻)/‖∇f(q⁻)‖)`: the gradient is evaluated at
/// the predicted orientation, the instant of the accelerometer/magnetometer sample, rather than
/// at the previous estimate as in the report's discretisation (a one-sample lag that biases the
/// estimate during fast rotation: 1.2° instead of 0.07° on a 46° hip swing at 0.8 Hz, β = 0.1,
/// 100 Hz). β (rad/s) is the rate at which the accelerometer/magnetometer pull the estimate; the
/// report suggests β = √(3/4)·ω_err with ω_err the gyroscope's error (≈ 0.03–0.1 rad/s for MEMS
/// gyroscopes). The normalised step never vanishes: a ripple of about β Δt remains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Madgwick {
    q: Orientation,
    /// Gain β (rad/s).
    pub beta: f64,
}

impl Madgwick {
    /// Starting at the identity (sensor frame = NWU).
    pub fn new(beta: f64) -> Self {
        Self {
            q: UnitQuaternion::identity(),
            beta,
        }
    }

    /// Starting at orientation `q` (sensor → NWU).
    pub fn with_orientation(beta: f64, q: Orientation) -> Self {
        Self { q, beta }
    }

    /// The estimated orientation (sensor → NWU).
    pub fn orientation(&self) -> Orientation {
        self.q
    }

    /// Replaces the orientation estimate.
    pub fn set_orientation(&mut self, q: Orientation) {
        self.q = q;
    }

    /// The gradient ∇f = Jᵀ f of the gravity objective (`None` without a usable accelerometer)
    /// stacked with the field objective (when `mag` is usable), at the current estimate.
    pub fn gradient(
        &self,
        accel: &Vector3<f64>,
        mag: Option<&Vector3<f64>>,
    ) -> Option<Vector4<f64>> {
        let a = direction(accel)?;
        let (q0, q1, q2, q3) = (self.q.w, self.q.i, self.q.j, self.q.k);
        let f_g = Vector3::new(
            2.0 * (q1 * q3 - q0 * q2) - a.x,
            2.0 * (q0 * q1 + q2 * q3) - a.y,
            2.0 * (0.5 - q1 * q1 - q2 * q2) - a.z,
        );
        #[rustfmt::skip]
        let j_g = Matrix3x4::new(
            -2.0 * q2, 2.0 * q3, -2.0 * q0, 2.0 * q1,
            2.0 * q1, 2.0 * q0, 2.0 * q3, 2.0 * q2,
            0.0, -4.0 * q1, -4.0 * q2, 0.0,
        );
        let Some(m) = mag.and_then(direction) else {
            return Some(j_g.transpose() * f_g);
        };
        let (bx, bz) = field_reference(&self.q, &m);
        let f_b = Vector3::new(
            2.0 * bx * (0.5 - q2 * q2 - q3 * q3) + 2.0 * bz * (q1 * q3 - q0 * q2) - m.x,
            2.0 * bx * (q1 * q2 - q0 * q3) + 2.0 * bz * (q0 * q1 + q2 * q3) - m.y,
            2.0 * bx * (q0 * q2 + q1 * q3) + 2.0 * bz * (0.5 - q1 * q1 - q2 * q2) - m.z,
        );
        #[rustfmt::skip]
        let j = Matrix6x4::new(
            -2.0 * q2, 2.0 * q3, -2.0 * q0, 2.0 * q1,
            2.0 * q1, 2.0 * q0, 2.0 * q3, 2.0 * q2,
            0.0, -4.0 * q1, -4.0 * q2, 0.0,
            -2.0 * bz * q2, 2.0 * bz * q3, -4.0 * bx * q2 - 2.0 * bz * q0, -4.0 * bx * q3 + 2.0 * bz * q1,
            -2.0 * bx * q3 + 2.0 * bz * q1, 2.0 * bx * q2 + 2.0 * bz * q0, 2.0 * bx * q1 + 2.0 * bz * q3, -2.0 * bx * q0 + 2.0 * bz * q2,
            2.0 * bx * q2, 2.0 * bx * q3 - 4.0 * bz * q1, 2.0 * bx * q0 - 4.0 * bz * q2, 2.0 * bx * q1,
        );
        let f = Vector6::new(f_g.x, f_g.y, f_g.z, f_b.x, f_b.y, f_b.z);
        Some(j.transpose() * f)
    }

    /// One step of `dt` seconds: `gyro` (rad/s), `accel` (any unit; ignored when zero or not
    /// finite, and then so is `mag`), `mag` (any unit; ignored when `None`, zero or not finite).
    /// A step with a non-finite gyroscope rate or a non-positive or non-finite `dt` is skipped.
    /// Allocates nothing.
    pub fn update(
        &mut self,
        gyro: &Vector3<f64>,
        accel: &Vector3<f64>,
        mag: Option<&Vector3<f64>>,
        dt: f64,
    ) {
        if !usable(gyro, dt) {
            return;
        }
        // Predict with the gyroscope, then descend the gradient at the predicted orientation
        // (the measurement's instant).
        let qdot = self.q.quaternion() * Quaternion::from_imag(*gyro) * 0.5;
        integrate(&mut self.q, &qdot, dt);
        if let Some(grad) = self.gradient(accel, mag) {
            let n = grad.norm();
            if n.is_finite() && n > 0.0 {
                let step = grad * (self.beta / n);
                // ∇f is ordered (w, x, y, z) as in the report.
                integrate(
                    &mut self.q,
                    &-Quaternion::new(step[0], step[1], step[2], step[3]),
                    dt,
                );
            }
        }
    }
}

/// Mahony's explicit complementary filter (R. Mahony, T. Hamel, J.-M. Pflimlin, *Nonlinear
/// complementary filters on the special orthogonal group*, IEEE Trans. Automatic Control 53(5),
/// 2008, the "explicit complementary filter" with bias estimation), in quaternion form.
///
/// The filter, with the measured up direction v_a (normalised accelerometer) and its estimate
/// v̂_a = R̂ᵀ (0, 0, 1): `ω_mes = v_a × v̂_a + k_m ((v_m × v̂_m) · v_a) v_a`,
/// `b̂̇ = −K_i ω_mes`, `q̇ = ½ q ⊗ (0, ω_gyro − b̂ + K_p ω_mes)`. Each step of Δt: predict with
/// the bias-corrected gyroscope `q⁻ = normalise(q + ½ q ⊗ (0, ω_gyro − b̂) Δt)`, evaluate ω_mes
/// at q⁻ (the sample's instant), `b̂ ← b̂ − K_i ω_mes Δt`, `q = normalise(q⁻ + ½ q⁻ ⊗ (0, K_p
/// ω_mes) Δt)`.
/// The magnetometer enters as the second vectorial measurement of the paper, the horizontal
/// direction of the field v_m = normalise(m − (m · v_a) v_a) (magnetic north in the sensor frame)
/// against its estimate v̂_m = R̂ᵀ (1, 0, 0), and its correction is kept to the vertical axis
/// (heading only, k_m = 1): a magnetic disturbance or the inclination of the field never tilts the
/// estimate, and the heading is corrected as fast as the tilt. K_p (rad/s) sets the crossover of
/// the complementary filter (time constant ≈ 1/K_p), K_i (rad/s²) the gyroscope-bias tracking;
/// K_i = 0 disables the bias estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mahony {
    q: Orientation,
    /// −b̂: the integral term (rad/s, sensor frame).
    integral: Vector3<f64>,
    /// Proportional gain K_p (rad/s).
    pub kp: f64,
    /// Integral (bias-tracking) gain K_i (rad/s²); 0 disables the bias estimate.
    pub ki: f64,
}

impl Mahony {
    /// Starting at the identity (sensor frame = NWU) with zero bias.
    pub fn new(kp: f64, ki: f64) -> Self {
        Self {
            q: UnitQuaternion::identity(),
            integral: Vector3::zeros(),
            kp,
            ki,
        }
    }

    /// Starting at orientation `q` (sensor → NWU) with zero bias.
    pub fn with_orientation(kp: f64, ki: f64, q: Orientation) -> Self {
        Self {
            q,
            ..Self::new(kp, ki)
        }
    }

    /// The estimated orientation (sensor → NWU).
    pub fn orientation(&self) -> Orientation {
        self.q
    }

    /// Replaces the orientation estimate; the bias estimate is kept.
    pub fn set_orientation(&mut self, q: Orientation) {
        self.q = q;
    }

    /// The estimated gyroscope bias b̂ (rad/s, sensor frame).
    pub fn gyro_bias(&self) -> Vector3<f64> {
        -self.integral
    }

    /// The correction ω_mes (rad/s before the gains), zero without a usable accelerometer.
    pub fn error(&self, accel: &Vector3<f64>, mag: Option<&Vector3<f64>>) -> Vector3<f64> {
        let Some(a) = direction(accel) else {
            return Vector3::zeros();
        };
        let mut e = a.cross(&self.q.inverse_transform_vector(&Vector3::z()));
        let north = mag.and_then(|m| (m - a * m.dot(&a)).try_normalize(1e-9 * m.norm()));
        if let Some(v_m) = north.filter(|v| v.iter().all(|c| c.is_finite())) {
            let v_hat = self.q.inverse_transform_vector(&Vector3::x());
            e += a * v_m.cross(&v_hat).dot(&a);
        }
        e
    }

    /// One step, with the same input rules as [`Madgwick::update`]. Allocates nothing.
    pub fn update(
        &mut self,
        gyro: &Vector3<f64>,
        accel: &Vector3<f64>,
        mag: Option<&Vector3<f64>>,
        dt: f64,
    ) {
        if !usable(gyro, dt) {
            return;
        }
        // Predict with the bias-corrected gyroscope, then correct at the predicted orientation
        // (the measurement's instant).
        let qdot = self.q.quaternion() * Quaternion::from_imag(gyro + self.integral) * 0.5;
        integrate(&mut self.q, &qdot, dt);
        let e = self.error(accel, mag);
        if self.ki > 0.0 {
            self.integral += e * (self.ki * dt);
        } else {
            self.integral = Vector3::zeros();
        }
        let qdot = self.q.quaternion() * Quaternion::from_imag(e * self.kp) * 0.5;
        integrate(&mut self.q, &qdot, dt);
    }
}

/// The orientation (sensor → NWU) seen by a sensor at rest: z from the accelerometer (up), x from
/// the horizontal part of the magnetometer (north) or, without one, from the horizontal part of
/// the sensor's x axis (else its y axis). `None` without a usable accelerometer.
pub fn initial_orientation(
    accel: &Vector3<f64>,
    mag: Option<&Vector3<f64>>,
) -> Option<Orientation> {
    let up = direction(accel)?;
    let horizontal = |v: Vector3<f64>| (v - up * v.dot(&up)).try_normalize(1e-6);
    let north = mag
        .and_then(direction)
        .and_then(horizontal)
        .or_else(|| horizontal(Vector3::x()))
        .or_else(|| horizontal(Vector3::y()))?;
    let west = up.cross(&north);
    // Rows: the navigation axes in sensor coordinates.
    let m = Matrix3::from_rows(&[north.transpose(), west.transpose(), up.transpose()]);
    Some(UnitQuaternion::from_rotation_matrix(
        &Rotation3::from_matrix_unchecked(m),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn madgwick_jacobian_matches_finite_differences() {
        // f(q) = q* ⊗ d ⊗ q − s, gradient Jᵀ f, against central differences of ½‖f‖².
        let q = rotation_from_euler(EulerSequence::XyzPaper, [0.3, -0.5, 1.1]);
        let (a, m) = (Vector3::new(0.1, 0.4, 0.9), Vector3::new(0.5, -0.2, -0.8));
        let f = |q: &Quaternion<f64>, bx: f64, bz: f64| {
            let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
            let a = a.normalize();
            let m = m.normalize();
            let fg = Vector3::new(
                2.0 * (q1 * q3 - q0 * q2) - a.x,
                2.0 * (q0 * q1 + q2 * q3) - a.y,
                2.0 * (0.5 - q1 * q1 - q2 * q2) - a.z,
            );
            let fb = Vector3::new(
                2.0 * bx * (0.5 - q2 * q2 - q3 * q3) + 2.0 * bz * (q1 * q3 - q0 * q2) - m.x,
                2.0 * bx * (q1 * q2 - q0 * q3) + 2.0 * bz * (q0 * q1 + q2 * q3) - m.y,
                2.0 * bx * (q0 * q2 + q1 * q3) + 2.0 * bz * (0.5 - q1 * q1 - q2 * q2) - m.z,
            );
            0.5 * (fg.norm_squared() + fb.norm_squared())
        };
        let filter = Madgwick::with_orientation(0.1, q);
        let (bx, bz) = field_reference(&q, &m.normalize());
        let grad = filter.gradient(&a, Some(&m)).unwrap();
        let h = 1e-6;
        for k in 0..4 {
            let mut dq = Vector4::zeros();
            dq[k] = h;
            // Component order (w, x, y, z).
            let shift = Quaternion::new(dq[0], dq[1], dq[2], dq[3]);
            let numeric = (f(&(q.quaternion() + shift), bx, bz)
                - f(&(q.quaternion() - shift), bx, bz))
                / (2.0 * h);
            assert!(
                (numeric - grad[k]).abs() < 1e-7,
                "component {k}: {numeric} vs {}",
                grad[k]
            );
        }
        // The gravity objective is the up direction seen in the sensor frame.
        let up = q.inverse_transform_vector(&Vector3::z());
        let (q0, q1, q2, q3) = (q.w, q.i, q.j, q.k);
        let row = Vector3::new(
            2.0 * (q1 * q3 - q0 * q2),
            2.0 * (q0 * q1 + q2 * q3),
            1.0 - 2.0 * (q1 * q1 + q2 * q2),
        );
        assert!((up - row).norm() < 1e-14);
    }

    #[test]
    fn initial_orientation_inverts_a_static_reading() {
        let q = rotation_from_euler(EulerSequence::ZyxYawPitchRoll, [0.4, -0.3, 2.0]);
        let field = Vector3::new(20.0, 0.0, -45.0);
        let a = q.inverse_transform_vector(&Vector3::new(0.0, 0.0, 9.81));
        let m = q.inverse_transform_vector(&field);
        let est = initial_orientation(&a, Some(&m)).unwrap();
        assert!(est.angle_to(&q) < 1e-12);
        assert!(initial_orientation(&Vector3::zeros(), Some(&m)).is_none());
    }
}
