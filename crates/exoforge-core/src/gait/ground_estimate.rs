//! Ground reactions estimated from kinematics alone, for motions recorded without a force plate
//! (IMU files, joint-angle CSVs, normative cycles). Method and validation: `docs/ground_estimate.md`.
//!
//! 1. **Gait events** from foot kinematics, so a multi-stride recording is cut into strides and
//!    every stride gets its events: with a hip trajectory, from the speed of the foot's sole
//!    points in the lab ([`slow_foot_events`], after Ghoussayni et al. 2004); without one (or for
//!    one periodic cycle), Zeni, Richards & Higginson (2008, Gait Posture 27:710): heel strike at
//!    each maximum of the heel's forward position relative to the hip, toe off at each minimum of
//!    the toe's ([`foot_events`]).
//! 2. **Hip trajectory**, when the motion has none: the lowest sole point of the feet in contact
//!    rests on the floor (y = 0), and the pivot of a stance foot (its heel while the toes point
//!    up, its toe while the heel is up) does not slide; in double support the two feet are
//!    blended from trailing to leading; low-passed at 6 Hz (Winter 2009 §3.4).
//! 3. **Total external force and moment** from the whole body's segment accelerations (both
//!    legs, pelvis with trunk, head and arms; Ren, Jones & Howard 2008, J Biomech 41:2750):
//!    F = Σ mᵢ (aᵢ − g), M_O = Σ [rᵢ × mᵢ (aᵢ − g) + Iᵢ αᵢ] about the world origin. By default
//!    ([`HorizontalForce`]) the whole-body centre of mass moves at constant horizontal speed
//!    (the hip's horizontal acceleration follows from the limbs'), because the kinematics'
//!    horizontal accelerations are noisier than the forces they would give.
//! 4. **Split between the feet**: in single support all of it on the stance foot; in double
//!    support by Ren's smooth transition assumption: the trailing foot's component decays from
//!    its value at the leading foot's heel strike t_HS, F_T(t) = F(t_HS)·f(t − t_HS), with
//!    f_y = f_M = exp(−(2τ/T_ds)³) and f_x = k₁ exp(−(2(τ − T_ds/3)/T_ds)²) − 2k₂ τ/T_ds,
//!    k₁ = e^{4/9}, k₂ = k₁ e^{−16/9}/2 (T_ds = double-support duration); the leading foot takes
//!    the rest.
//! 5. **Centre of pressure and horizontal force** ([`HorizontalForce::Auto`]): in walking the CoP
//!    rolls from the heel to the toe point of the foot over its stance (at that instant's sole
//!    position, s(u) = u − (sin 2πu − sin 4πu / 8)/(3π/2), smooth at both ends) and the force
//!    points from it at the whole-body centre of mass (no change of angular momentum about the
//!    centre of mass: the virtual pivot at the CoM, Maus et al. 2010, J Exp Biol 213:1587);
//!    in a record with flight phases (running) the CoP is the zero-moment point of the foot's
//!    share, x = (M + y_floor F_x)/F_y (Dijkstra & Gutierrez-Farewik 2015, J Biomech 48:3776),
//!    limited to the sole.
//!
//! A motion with one leg only is completed by the same stride shifted by half a cycle for the
//! other leg (a symmetric gait): stated in the notes of the result.

use crate::anthropometry::SubjectParameters;
use crate::gait::phases::{leg_states, Coordinate, GroundReaction, LegState};
use crate::motion::filter::SignalError;
use crate::motion::{
    fill_derivatives, Differentiation, GaitEvent, GaitEventKind, GroundReactionTrack, Motion, Side,
};
use crate::template::human::{leg_chain, upper_body_parts, FootGeometry, HumanChainError};
use crate::template::{Part, SagittalChain};

/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY_MPS2: f64 = 9.81;

/// Low-pass cutoff (Hz) of a reconstructed hip trajectory: Winter's (2009, §3.4) cutoff for
/// walking kinematics.
pub const HIP_CUTOFF_HZ: f64 = 6.0;

/// Speed thresholds of [`slow_foot_events`]: chosen on Winter's walking trial and the OpenSim
/// running trial against their force-plate events (docs/ground_estimate.md).
pub const CONTACT_SPEEDS: ContactSpeeds = ContactSpeeds {
    heel_strike_mps: 0.5,
    toe_off_mps: 1.2,
};

/// Heel and toe contact points of the sole in foot coordinates (m; origin at the ankle joint,
/// zero pose: x forward along the sole, y up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sole {
    /// Heel contact point (m).
    pub heel_m: [f64; 2],
    /// Toe contact point (m).
    pub toe_m: [f64; 2],
}

impl Sole {
    /// The sole of a foot of `length_m` (heel to toe tip) from its [`FootGeometry`].
    pub fn from_foot(geometry: FootGeometry, length_m: f64) -> Self {
        let y = -geometry.ankle_height_m;
        Self {
            heel_m: [-geometry.heel_to_ankle_m, y],
            toe_m: [length_m - geometry.heel_to_ankle_m, y],
        }
    }
}

/// A rigid planar part: mass, CoM in segment coordinates, moment of inertia about the CoM about
/// the flexion axis (z).
#[derive(Clone, Copy, Debug, PartialEq)]
struct PlanarPart {
    mass_kg: f64,
    com_m: [f64; 2],
    inertia_kgm2: f64,
}

impl From<&Part> for PlanarPart {
    fn from(p: &Part) -> Self {
        Self {
            mass_kg: p.mass_kg,
            com_m: [p.com_m[0], p.com_m[1]],
            inertia_kgm2: p.inertia_com_kgm2[2],
        }
    }
}

/// The whole body of the estimate: the upper body (pelvis, trunk, head, arms, and whatever is
/// strapped to them) turning with the root angle about the hip-joint centre, and two identical
/// legs (thigh, shank, foot) with the sole of the foot.
#[derive(Clone, Debug, PartialEq)]
pub struct WholeBody {
    upper: Vec<PlanarPart>,
    /// Thigh, shank, foot: parts and the distal joint (knee, ankle; unused for the foot).
    leg: [(Vec<PlanarPart>, [f64; 2]); 3],
    sole: Sole,
    mass_kg: f64,
}

/// Errors of the ground-reaction estimate.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GroundEstimateError {
    /// The chain's segments are not pelvis, thigh, shank, foot (or the subject has no foot);
    /// holds the chain's name.
    #[error("the leg chain '{0}' must have the segments pelvis, thigh, shank, foot")]
    NotALeg(String),
    /// A body part with a negative or non-finite mass or inertia.
    #[error("body part '{label}': {quantity} = {} is not a finite non-negative number", crate::number::compact(*value))]
    BadPart {
        /// Label of the part.
        label: String,
        /// `mass_kg` or `inertia_zz_kgm2`.
        quantity: &'static str,
        /// The value found.
        value: f64,
    },
    /// The leg chain or upper body could not be built.
    #[error(transparent)]
    Template(#[from] HumanChainError),
    /// The motion cannot be analysed (too short, leg channels missing); holds the message.
    #[error("{0}")]
    Motion(String),
    /// The gait events could not be found or are inconsistent.
    #[error("motion '{motion}': {why}")]
    Events {
        /// Name of the motion.
        motion: String,
        /// What went wrong.
        why: String,
    },
    /// No foot in contact where the hip trajectory must be reconstructed from the floor.
    #[error("motion '{motion}': the hip trajectory cannot be reconstructed at {time_s} s: no foot is in contact (a flight phase); give the motion a hip or pelvis trajectory")]
    Flight {
        /// Name of the motion.
        motion: String,
        /// Time of the flight sample (s).
        time_s: f64,
    },
    /// Filtering or differentiating a channel failed.
    #[error(transparent)]
    Signal(#[from] SignalError),
    /// An option outside its allowed range.
    #[error("option {name} = {}: allowed {allowed}", crate::number::compact(*value))]
    Option {
        /// Name of the option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

impl WholeBody {
    /// From the parts of the upper body (segment coordinates of the pelvis: origin at the
    /// hip-joint centre) and a leg chain (pelvis, thigh, shank, foot, as
    /// [`crate::template::human::leg_chain`] builds; its root is ignored), both legs alike.
    pub fn new(
        upper: &[Part],
        leg: &SagittalChain,
        sole: Sole,
    ) -> Result<Self, GroundEstimateError> {
        let names: Vec<&str> = leg.segments.iter().map(|s| s.name.as_str()).collect();
        if names != ["pelvis", "thigh", "shank", "foot"] {
            return Err(GroundEstimateError::NotALeg(leg.name.clone()));
        }
        let parts = |ps: &[Part]| -> Result<Vec<PlanarPart>, GroundEstimateError> {
            ps.iter()
                .map(|p| {
                    for (quantity, value) in [
                        ("mass_kg", p.mass_kg),
                        ("inertia_zz_kgm2", p.inertia_com_kgm2[2]),
                    ] {
                        if !(value.is_finite() && value >= 0.0) {
                            return Err(GroundEstimateError::BadPart {
                                label: p.label.clone(),
                                quantity,
                                value,
                            });
                        }
                    }
                    Ok(PlanarPart::from(p))
                })
                .collect()
        };
        let segment = |k: usize| -> Result<(Vec<PlanarPart>, [f64; 2]), GroundEstimateError> {
            let s = &leg.segments[k];
            Ok((parts(&s.parts)?, [s.distal_joint_m.x, s.distal_joint_m.y]))
        };
        let upper = parts(upper)?;
        let leg = [segment(1)?, segment(2)?, segment(3)?];
        let mass_kg = upper.iter().map(|p| p.mass_kg).sum::<f64>()
            + 2.0
                * leg
                    .iter()
                    .flat_map(|s| &s.0)
                    .map(|p| p.mass_kg)
                    .sum::<f64>();
        Ok(Self {
            upper,
            leg,
            sole,
            mass_kg,
        })
    }

    /// The subject's body from its segment parameters: [`upper_body_parts`] and
    /// [`leg_chain`], the sole from the table's foot length and `foot` (default
    /// [`FootGeometry::from_stature`]).
    pub fn from_subject(
        subject: &SubjectParameters,
        foot: Option<FootGeometry>,
    ) -> Result<Self, GroundEstimateError> {
        let chain = leg_chain(subject, foot)?;
        let foot_p = subject
            .segment(crate::anthropometry::Segment::Foot)
            .ok_or_else(|| GroundEstimateError::NotALeg(chain.name.clone()))?;
        let geometry =
            foot.unwrap_or_else(|| FootGeometry::from_stature(subject.stature_m, foot_p.length_m));
        let upper = upper_body_parts(subject, "leg")?;
        Self::new(&upper, &chain, Sole::from_foot(geometry, foot_p.length_m))
    }

    /// Total mass (kg): upper body and both legs.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// The sole of both feet.
    pub fn sole(&self) -> Sole {
        self.sole
    }
}

/// Position, velocity, acceleration of a point and the angle, rate, acceleration of a planar
/// frame (world coordinates).
#[derive(Clone, Copy, Debug, Default)]
struct Frame {
    p: [f64; 2],
    v: [f64; 2],
    a: [f64; 2],
    angle: Coordinate,
}

impl Frame {
    /// The point at `local` (frame coordinates): r = R(θ)·local, p = o + r,
    /// v = v_o + ω × r, a = a_o + α × r − ω² r.
    fn point(&self, local: [f64; 2]) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (s, c) = self.angle.q.sin_cos();
        let r = [c * local[0] - s * local[1], s * local[0] + c * local[1]];
        let (w, al) = (self.angle.qd, self.angle.qdd);
        (
            [self.p[0] + r[0], self.p[1] + r[1]],
            [self.v[0] - w * r[1], self.v[1] + w * r[0]],
            [
                self.a[0] - al * r[1] - w * w * r[0],
                self.a[1] + al * r[0] - w * w * r[1],
            ],
        )
    }

    fn child(&self, local: [f64; 2], angle: Coordinate) -> Frame {
        let (p, v, a) = self.point(local);
        Frame { p, v, a, angle }
    }
}

fn add(a: Coordinate, b: Coordinate, sign: f64) -> Coordinate {
    Coordinate {
        q: a.q + sign * b.q,
        qd: a.qd + sign * b.qd,
        qdd: a.qdd + sign * b.qdd,
    }
}

impl WholeBody {
    /// Pelvis, thigh, shank and foot frames of one leg.
    fn frames(&self, s: &LegState) -> [Frame; 4] {
        let pelvis = Frame {
            p: [s.hip_x.q, s.hip_y.q],
            v: [s.hip_x.qd, s.hip_y.qd],
            a: [s.hip_x.qdd, s.hip_y.qdd],
            angle: s.trunk,
        };
        let thigh = Frame {
            angle: add(s.trunk, s.hip, 1.0),
            ..pelvis
        };
        let shank = thigh.child(self.leg[0].1, add(thigh.angle, s.knee, -1.0));
        let foot = shank.child(self.leg[1].1, add(shank.angle, s.ankle, 1.0));
        [pelvis, thigh, shank, foot]
    }

    /// Heel and toe positions (world) of the leg's foot.
    fn sole_points(&self, s: &LegState) -> [[f64; 2]; 2] {
        let foot = self.frames(s)[3];
        [
            foot.point(self.sole.heel_m).0,
            foot.point(self.sole.toe_m).0,
        ]
    }

    /// Whole-body centre of mass (m, world) for the two legs' states (sharing one pelvis).
    pub fn centre_of_mass(&self, right: &LegState, left: &LegState) -> [f64; 2] {
        let mut sum = [0.0; 2];
        let mut add = |frame: &Frame, parts: &[PlanarPart]| {
            for part in parts {
                let p = frame.point(part.com_m).0;
                sum[0] += part.mass_kg * p[0];
                sum[1] += part.mass_kg * p[1];
            }
        };
        let r = self.frames(right);
        add(&r[0], &self.upper);
        let l = self.frames(left);
        for (k, (parts, _)) in self.leg.iter().enumerate() {
            add(&r[k + 1], parts);
            add(&l[k + 1], parts);
        }
        [sum[0] / self.mass_kg, sum[1] / self.mass_kg]
    }

    /// Foot pitch (rad, toes up positive) of the leg.
    fn foot_pitch(&self, s: &LegState) -> f64 {
        s.trunk.q + s.hip.q - s.knee.q + s.ankle.q
    }

    /// External force (N) and moment about the world origin (N·m) that the motion of the whole
    /// body needs: F = Σ m (a − g), M = Σ [r × m (a − g) + I α], with g = (0, −`gravity`).
    fn external_wrench(&self, right: &LegState, left: &LegState, gravity: f64) -> ([f64; 2], f64) {
        let mut force = [0.0; 2];
        let mut moment = 0.0;
        let mut add_parts = |frame: &Frame, parts: &[PlanarPart]| {
            for part in parts {
                let (p, _, a) = frame.point(part.com_m);
                let f = [part.mass_kg * a[0], part.mass_kg * (a[1] + gravity)];
                force[0] += f[0];
                force[1] += f[1];
                moment += p[0] * f[1] - p[1] * f[0] + part.inertia_kgm2 * frame.angle.qdd;
            }
        };
        let r = self.frames(right);
        add_parts(&r[0], &self.upper);
        for (k, (parts, _)) in self.leg.iter().enumerate() {
            add_parts(&r[k + 1], parts);
        }
        let l = self.frames(left);
        for (k, (parts, _)) in self.leg.iter().enumerate() {
            add_parts(&l[k + 1], parts);
        }
        (force, moment)
    }
}

/// Options of [`estimate_ground_reactions`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateOptions {
    /// Magnitude of gravity (m/s²), acting along −y.
    pub gravity_mps2: f64,
    /// Low-pass cutoff (Hz) of a reconstructed hip trajectory.
    pub hip_cutoff_hz: f64,
    /// Foot-speed thresholds of the events when the motion has a hip trajectory
    /// ([`slow_foot_events`]).
    pub contact_speeds: ContactSpeeds,
    /// Where the horizontal motion of the body comes from.
    pub horizontal: HorizontalForce,
}

/// The horizontal acceleration of the body (the hip's; every limb's relative to it is kept) and
/// the horizontal ground force on each foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HorizontalForce {
    /// [`HorizontalForce::TowardCentreOfMass`] for walking, [`HorizontalForce::SteadyCentreOfMass`]
    /// for a record with flight phases (running: the heel-to-toe roll of the centre of pressure
    /// is a walking pattern). The default (validation: docs/ground_estimate.md).
    Auto,
    /// The whole-body centre of mass moves at constant horizontal speed (steady gait): the net
    /// horizontal ground force is zero, the hip's horizontal acceleration is
    /// a_hip = −Σ mᵢ aᵢ(relative to the hip) / M (on the bundled trials the horizontal
    /// accelerations of the kinematics are noisier than the braking and propulsion they would
    /// give); the split and the centre of pressure (zero-moment point) as for the other rules.
    SteadyCentreOfMass,
    /// The hip trajectory's own horizontal acceleration (measured, or from the rolling feet).
    Kinematic,
    /// Steady centre of mass for the body's motion, and each foot's force directed from its
    /// centre of pressure at the whole-body centre of mass (no change of angular momentum about
    /// it: the virtual pivot at the centre of mass, Maus et al. 2010, J Exp Biol 213:1587),
    /// the centre of pressure rolling from heel to toe over the stance.
    TowardCentreOfMass,
}

impl Default for EstimateOptions {
    fn default() -> Self {
        Self {
            gravity_mps2: STANDARD_GRAVITY_MPS2,
            hip_cutoff_hz: HIP_CUTOFF_HZ,
            contact_speeds: CONTACT_SPEEDS,
            horizontal: HorizontalForce::Auto,
        }
    }
}

/// Where the hip trajectory of the estimate comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HipSource {
    /// The motion's `hip_x_*`, `hip_y_*` channels.
    Measured,
    /// Reconstructed from the feet resting on the floor (the motion had none).
    FloorContact,
}

/// The estimate over a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundEstimate {
    /// The motion as analysed: the input with the reconstructed hip trajectory (if any) and
    /// every derivative filled. Torques must be computed from its states.
    pub motion: Motion,
    /// The leg states of both sides per sample (the left one shifted by half a cycle for a
    /// one-sided motion); feed them with the matching ground reactions to
    /// [`crate::gait::phases::LegDynamics::with_ground_reaction`].
    pub right_states: Vec<LegState>,
    /// The left leg's states per sample.
    pub left_states: Vec<LegState>,
    /// Ground reaction on each foot per sample; `None` in swing.
    pub right: Vec<Option<GroundReaction>>,
    /// Ground reaction on the left foot per sample; `None` in swing.
    pub left: Vec<Option<GroundReaction>>,
    /// Total external force (N) per sample.
    pub total_force_n: Vec<[f64; 2]>,
    /// Heel strikes and toe offs of both feet, in time order.
    pub events: Vec<GaitEvent>,
    /// Stride period (s) used for the half-cycle shift and the event wrap.
    pub stride_s: f64,
    /// Whether the hip trajectory was measured or reconstructed.
    pub hip_source: HipSource,
    /// What was assumed, in words, for the summary of every result computed from the estimate.
    pub notes: Vec<String>,
}

impl GroundEstimate {
    /// The ground reactions of `side`.
    pub fn side(&self, side: Side) -> &[Option<GroundReaction>] {
        match side {
            Side::Right => &self.right,
            Side::Left => &self.left,
        }
    }

    /// The leg states of `side`.
    pub fn states(&self, side: Side) -> &[LegState] {
        match side {
            Side::Right => &self.right_states,
            Side::Left => &self.left_states,
        }
    }

    /// The estimate as ground-reaction tracks (zero force in swing), e.g. to put into a motion.
    pub fn tracks(&self) -> Vec<GroundReactionTrack> {
        [Side::Right, Side::Left]
            .into_iter()
            .map(|side| {
                let g = self.side(side);
                GroundReactionTrack {
                    side,
                    force_n: g
                        .iter()
                        .map(|r| r.map_or([0.0; 3], |r| [r.force_n[0], r.force_n[1], 0.0]))
                        .collect(),
                    cop_m: g
                        .iter()
                        .map(|r| r.map_or([0.0; 3], |r| [r.cop_m[0], r.cop_m[1], 0.0]))
                        .collect(),
                    free_moment_nm: vec![0.0; g.len()],
                }
            })
            .collect()
    }
}

/// Ren's smooth transition functions of the trailing foot (τ = time since the leading foot's
/// heel strike, `double_s` = double-support duration): (f_x, f_y = f_M).
pub fn smooth_transition(tau_s: f64, double_s: f64) -> (f64, f64) {
    let u = (tau_s / double_s).clamp(0.0, 1.0);
    let k1 = (4.0f64 / 9.0).exp();
    let k2 = k1 * (-16.0f64 / 9.0).exp() / 2.0;
    let fx = k1 * (-(2.0 * (u - 1.0 / 3.0)).powi(2)).exp() - 2.0 * k2 * u;
    let fy = (-(2.0 * u).powi(3)).exp();
    (fx, fy)
}

/// Heel strikes and toe offs of one foot by Zeni et al. (2008): heel strike at each maximum of
/// `heel_forward_m` (the heel's forward position relative to the hip / pelvis), toe off at each
/// minimum of `toe_forward_m`. Each excursion beyond the signal's mean gives one event, at its
/// extreme refined by a parabola through the three samples around it. A `period_s` wraps the
/// signal (one periodic cycle); otherwise an extreme at the first or last sample is not an
/// observed event.
pub fn foot_events(
    times: &[f64],
    heel_forward_m: &[f64],
    toe_forward_m: &[f64],
    side: Side,
    period_s: Option<f64>,
) -> Vec<GaitEvent> {
    let mut events = Vec::new();
    for (signal, kind, sign) in [
        (heel_forward_m, GaitEventKind::HeelStrike, 1.0),
        (toe_forward_m, GaitEventKind::ToeOff, -1.0),
    ] {
        for time_s in extremes(times, signal, sign, period_s) {
            events.push(GaitEvent { side, kind, time_s });
        }
    }
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    events
}

/// Heel strikes and toe offs of one foot from its speed in the lab (a motion with a hip
/// trajectory), after the velocity rule of Ghoussayni et al. (2004, Gait Posture 20:266) applied
/// to the model's sole points with two thresholds: heel strike where the slower of the heel and
/// toe points falls below `speeds.heel_strike_mps`, toe off where it rises above
/// `speeds.toe_off_mps` (a Schmitt trigger: the foot rolls over its toe at push-off, so the toe
/// point speeds up before the foot leaves the ground). Times interpolated linearly; contacts and
/// swings shorter than 50 ms are rejected; only observed crossings become events.
pub fn slow_foot_events(
    body: &WholeBody,
    leg: &[LegState],
    times: &[f64],
    side: Side,
    speeds: ContactSpeeds,
) -> Result<Vec<GaitEvent>, GroundEstimateError> {
    let (on, off) = (speeds.heel_strike_mps, speeds.toe_off_mps);
    if !(on.is_finite() && on > 0.0 && off.is_finite() && off >= on) {
        return Err(GroundEstimateError::Option {
            name: "contact_speeds (heel strike, toe off)",
            value: if on.is_finite() && on > 0.0 { off } else { on },
            allowed: "0 < heel strike speed ≤ toe off speed (m/s)",
        });
    }
    let slowest: Vec<f64> = leg
        .iter()
        .map(|s| {
            let foot = body.frames(s)[3];
            let speed = |p| {
                let v: [f64; 2] = foot.point(p).1;
                v[0].hypot(v[1])
            };
            speed(body.sole.heel_m).min(speed(body.sole.toe_m))
        })
        .collect();
    let crossing = |i: usize, level: f64| {
        let (a, b) = (slowest[i - 1], slowest[i]);
        let w = if b != a {
            ((level - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        times[i - 1] + w * (times[i] - times[i - 1])
    };
    let mut events: Vec<GaitEvent> = Vec::new();
    let mut on_ground = slowest.first().is_some_and(|&v| v < on);
    for (i, &speed) in slowest.iter().enumerate().skip(1) {
        let (kind, time_s) = if !on_ground && speed < on {
            (GaitEventKind::HeelStrike, crossing(i, on))
        } else if on_ground && speed > off {
            (GaitEventKind::ToeOff, crossing(i, off))
        } else {
            continue;
        };
        on_ground = kind == GaitEventKind::HeelStrike;
        // A contact or swing shorter than 50 ms is noise: drop it with the event that began it.
        match events.last() {
            Some(last) if time_s - last.time_s < 0.05 => {
                events.pop();
            }
            _ => events.push(GaitEvent { side, kind, time_s }),
        }
    }
    Ok(events)
}

/// The speed thresholds of [`slow_foot_events`] (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpeeds {
    /// Heel strike when the slower sole point's speed falls below this (m/s).
    pub heel_strike_mps: f64,
    /// Toe off when the slower sole point's speed rises above this (m/s).
    pub toe_off_mps: f64,
}

/// Times of the maxima of `sign`·`x` over each run above its mean.
fn extremes(times: &[f64], x: &[f64], sign: f64, period_s: Option<f64>) -> Vec<f64> {
    let n = x.len();
    if n < 3 || times.len() != n {
        return Vec::new();
    }
    let y = |i: usize| sign * x[i];
    let mean = (0..n).map(y).sum::<f64>() / n as f64;
    // Periodic: start the scan at a sample below the mean so that no run wraps.
    let start = match period_s {
        Some(_) => (0..n).find(|&i| y(i) <= mean).unwrap_or(0) as isize,
        None => 0,
    };
    let n_i = n as isize;
    // Sample k of the scan (k may step one past either end of a periodic signal).
    let sample = |k: isize| -> (f64, f64) {
        let j = start + k;
        let i = j.rem_euclid(n_i) as usize;
        let wraps = j.div_euclid(n_i) as f64;
        (times[i] + wraps * period_s.unwrap_or(0.0), y(i))
    };
    let mut out = Vec::new();
    let mut k = 0;
    while k < n_i {
        // Not above the mean, or not comparable (a NaN is never part of a peak).
        if sample(k).1.partial_cmp(&mean) != Some(std::cmp::Ordering::Greater) {
            k += 1;
            continue;
        }
        let run_start = k;
        while k < n_i && sample(k).1 > mean {
            k += 1;
        }
        let best = (run_start..k)
            .max_by(|&a, &b| sample(a).1.total_cmp(&sample(b).1))
            .expect("non-empty run");
        if period_s.is_none() && (best == 0 || best == n_i - 1) {
            continue;
        }
        let ((tm, ym), (t0, y0), (tp, yp)) = (sample(best - 1), sample(best), sample(best + 1));
        // Vertex of the parabola through the three samples (uniform spacing assumed locally).
        let denom = ym - 2.0 * y0 + yp;
        let h = 0.5 * (tp - tm);
        let offset = if denom < 0.0 && h > 0.0 {
            (0.5 * (ym - yp) / denom).clamp(-1.0, 1.0) * h
        } else {
            0.0
        };
        let t = t0 + offset;
        out.push(match period_s {
            Some(p) => times[0] + (t - times[0]).rem_euclid(p),
            None => t,
        });
    }
    out.sort_by(f64::total_cmp);
    out
}

/// The events of one foot on the motion's time base (`period_s` for a periodic cycle).
struct Timeline<'a> {
    events: &'a [GaitEvent],
    period_s: Option<f64>,
}

impl Timeline<'_> {
    /// The latest event of `kind` at or before `t` (a periodic timeline wraps: it may lie one
    /// period earlier).
    fn previous(&self, kind: GaitEventKind, t: f64) -> Option<f64> {
        let mut of_kind = self
            .events
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| e.time_s);
        let before = of_kind
            .clone()
            .filter(|&e| e <= t)
            .fold(None, |_, e| Some(e));
        before.or_else(|| Some(of_kind.next_back()? - self.period_s?))
    }

    /// The earliest event of `kind` at or after `t` (wrapping likewise).
    fn next(&self, kind: GaitEventKind, t: f64) -> Option<f64> {
        let mut of_kind = self
            .events
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| e.time_s);
        of_kind
            .clone()
            .find(|&e| e >= t)
            .or_else(|| Some(of_kind.next()? + self.period_s?))
    }

    /// Whether the foot is on the ground at `t`: after a heel strike and before the next toe off.
    fn in_contact(&self, t: f64) -> bool {
        let last = self.events.iter().rev().find(|e| e.time_s <= t);
        match (last, self.period_s) {
            (Some(e), _) => e.kind == GaitEventKind::HeelStrike,
            (None, Some(_)) => self
                .events
                .last()
                .is_some_and(|e| e.kind == GaitEventKind::HeelStrike),
            (None, None) => self
                .events
                .first()
                .is_some_and(|e| e.kind == GaitEventKind::ToeOff),
        }
    }
}

/// Linear interpolation of a coordinate between two states.
fn lerp(a: Coordinate, b: Coordinate, w: f64) -> Coordinate {
    Coordinate {
        q: a.q + w * (b.q - a.q),
        qd: a.qd + w * (b.qd - a.qd),
        qdd: a.qdd + w * (b.qdd - a.qdd),
    }
}

/// The leg of `states` shifted by `shift_s` in time (thigh orientation, knee, ankle; the pelvis
/// stays the sample's own): the other leg of a symmetric gait. Returns the states and the number of
/// samples for which neither t + shift nor t − shift lies in a non-periodic record (clamped).
fn shifted_leg(
    states: &[LegState],
    times: &[f64],
    shift_s: f64,
    period_s: Option<f64>,
) -> (Vec<LegState>, usize) {
    let n = times.len();
    let (t0, t_end) = (times[0], times[n - 1]);
    let mut clamped = 0;
    let out = (0..n)
        .map(|i| {
            let t = times[i];
            let target = match period_s {
                Some(p) => t0 + (t + shift_s - t0).rem_euclid(p),
                None if t + shift_s <= t_end => t + shift_s,
                None if t - shift_s >= t0 => t - shift_s,
                None => {
                    clamped += 1;
                    (t + shift_s).min(t_end)
                }
            };
            // Segment [j, j + 1] holding the target; past the last sample of a periodic cycle
            // the next sample is the first one, a period later.
            let j = times.partition_point(|&x| x <= target).saturating_sub(1);
            let (a, b, ta, tb) = if j + 1 < n {
                (j, j + 1, times[j], times[j + 1])
            } else {
                (n - 1, 0, times[n - 1], t0 + period_s.unwrap_or(0.0))
            };
            let w = if tb > ta {
                ((target - ta) / (tb - ta)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (sa, sb) = (&states[a], &states[b]);
            // The thigh's absolute angle (root + hip) is shifted, then taken relative to this
            // sample's root: the other leg's segments keep the stride's orientations in space
            // even where the root angle does not repeat every half stride.
            let thigh = lerp(add(sa.trunk, sa.hip, 1.0), add(sb.trunk, sb.hip, 1.0), w);
            LegState {
                hip: add(thigh, states[i].trunk, -1.0),
                knee: lerp(sa.knee, sb.knee, w),
                ankle: lerp(sa.ankle, sb.ankle, w),
                ..states[i]
            }
        })
        .collect();
    (out, clamped)
}

/// The events of `events` shifted by half a stride onto the other side, within the record.
fn shifted_events(
    events: &[GaitEvent],
    shift_s: f64,
    times: &[f64],
    period_s: Option<f64>,
) -> Vec<GaitEvent> {
    let (t0, t_end) = (times[0], times[times.len() - 1]);
    let mut out: Vec<GaitEvent> = Vec::new();
    for e in events {
        let side = match e.side {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        };
        let candidates = match period_s {
            Some(p) => vec![t0 + (e.time_s + shift_s - t0).rem_euclid(p)],
            None => vec![e.time_s - shift_s, e.time_s + shift_s],
        };
        for time_s in candidates {
            let duplicate = out
                .iter()
                .any(|o| o.kind == e.kind && (o.time_s - time_s).abs() < 0.5 * shift_s);
            if (t0..=t_end).contains(&time_s) && !duplicate {
                out.push(GaitEvent {
                    side,
                    kind: e.kind,
                    time_s,
                });
            }
        }
    }
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// In double support at `t`, the leading foot (0 right, 1 left): the other one leaves first
/// (earlier next toe off); without toe offs, the one with the later heel strike.
fn leading_foot(feet: &[&Timeline; 2], t: f64) -> usize {
    let next = feet.map(|f| f.next(GaitEventKind::ToeOff, t).unwrap_or(f64::INFINITY));
    if next[0] != next[1] {
        return usize::from(next[0] < next[1]);
    }
    let hs = feet.map(|f| f.previous(GaitEventKind::HeelStrike, t).unwrap_or(f64::MIN));
    usize::from(hs[1] > hs[0])
}

fn has_channel(motion: &Motion, name: &str) -> bool {
    motion.angles_rad.contains_key(name) || motion.positions_m.contains_key(name)
}

/// The pelvis coordinates of `from` on `to` (both legs hang from one pelvis; the two hip-joint
/// centres coincide in the sagittal plane).
fn share_pelvis(to: &mut [LegState], from: &[LegState]) {
    for (t, f) in to.iter_mut().zip(from) {
        t.trunk = f.trunk;
        t.hip_x = f.hip_x;
        t.hip_y = f.hip_y;
    }
}

/// Forward positions of heel and toe relative to the hip (m) over the motion.
fn forward_relative(body: &WholeBody, states: &[LegState]) -> (Vec<f64>, Vec<f64>) {
    states
        .iter()
        .map(|s| {
            let [heel, toe] = body.sole_points(s);
            (heel[0] - s.hip_x.q, toe[0] - s.hip_x.q)
        })
        .unzip()
}

/// The hip trajectory of a motion without one (hip at the origin in `right`, `left`): the
/// lowest sole point of a foot in contact lies on the floor y = 0, and its pivot (heel while the
/// toes are up, toe while the heel is up) does not slide; in double support the two feet's
/// heights and pivot steps are blended linearly from the trailing to the leading foot.
fn floor_contact_hip(
    body: &WholeBody,
    motion: &Motion,
    right: &[LegState],
    left: &[LegState],
    feet: [&Timeline; 2],
) -> Result<(Vec<f64>, Vec<f64>), GroundEstimateError> {
    let n = motion.len();
    let legs = [right, left];
    let mut x = vec![0.0; n];
    let mut y = vec![0.0; n];
    for i in 0..n {
        let t = motion.time_s[i];
        let contact = feet.map(|f| f.in_contact(t));
        if !(contact[0] || contact[1]) {
            return Err(GroundEstimateError::Flight {
                motion: motion.name.clone(),
                time_s: t,
            });
        }
        // Weight of each foot: 1 in its single support, in double support rising linearly from
        // 0 at its heel strike (leading) or falling to 0 at its toe off (trailing).
        let both = contact[0] && contact[1];
        let weights: [f64; 2] = std::array::from_fn(|k| {
            if !contact[k] {
                return 0.0;
            }
            if !both {
                return 1.0;
            }
            let lead = leading_foot(&feet, t);
            let leading = lead == k;
            let (hs, to) = (
                feet[lead].previous(GaitEventKind::HeelStrike, t),
                feet[1 - lead].next(GaitEventKind::ToeOff, t),
            );
            let u = match (hs, to) {
                (Some(hs), Some(to)) if to > hs => ((t - hs) / (to - hs)).clamp(0.0, 1.0),
                _ => 0.5,
            };
            if leading {
                u
            } else {
                1.0 - u
            }
        });
        // Each foot's lowest sole point on the floor gives a hip height; blended by weight.
        y[i] = (0..2)
            .filter(|&k| weights[k] > 0.0)
            .map(|k| {
                let lowest = body.sole_points(&legs[k][i]).map(|p| p[1]);
                -weights[k] * lowest[0].min(lowest[1])
            })
            .sum();
        if i == 0 {
            continue;
        }
        let mut step = 0.0;
        for k in 0..2 {
            if weights[k] == 0.0 {
                continue;
            }
            let (before, now) = (&legs[k][i - 1], &legs[k][i]);
            let pivot = usize::from(body.foot_pitch(before) <= 0.0);
            let d = body.sole_points(now)[pivot][0] - body.sole_points(before)[pivot][0];
            step -= weights[k] * d;
        }
        x[i] = x[i - 1] + step;
    }
    Ok((x, y))
}

/// The ground reactions of `motion` estimated from its kinematics for `body`; see the module
/// documentation for the method. The motion needs the joint-angle channels of at least the
/// right leg with their derivatives ([`fill_derivatives`]); a hip trajectory (`hip_x_r`,
/// `hip_y_r` with derivatives) is used when present, else reconstructed; the left leg's
/// channels are used when present, else the right stride shifted by half a cycle.
pub fn estimate_ground_reactions(
    body: &WholeBody,
    motion: &Motion,
    options: &EstimateOptions,
) -> Result<GroundEstimate, GroundEstimateError> {
    let g = options.gravity_mps2;
    if !(g.is_finite() && g > 0.0) {
        return Err(GroundEstimateError::Option {
            name: "gravity_mps2",
            value: g,
            allowed: "> 0 m/s²",
        });
    }
    if !(options.hip_cutoff_hz.is_finite() && options.hip_cutoff_hz > 0.0) {
        return Err(GroundEstimateError::Option {
            name: "hip_cutoff_hz",
            value: options.hip_cutoff_hz,
            allowed: "> 0 Hz",
        });
    }
    let n = motion.len();
    if n < 3 {
        return Err(GroundEstimateError::Motion(format!(
            "motion '{}': {n} samples; at least 3 are needed",
            motion.name
        )));
    }
    let mut motion = motion.clone();
    let mut notes = vec![format!(
        "ground reactions estimated from kinematics (whole-body Newton–Euler, Ren et al. 2008 smooth transition in double support); body {:.1} kg",
        body.mass_kg()
    )];
    let events_error = |why: String| GroundEstimateError::Events {
        motion: motion.name.clone(),
        why,
    };
    let hip_measured = has_channel(&motion, "hip_x_r") && has_channel(&motion, "hip_y_r");
    let two_sided = ["hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l"]
        .iter()
        .all(|c| has_channel(&motion, c));
    let states = |m: &Motion, side| leg_states(m, side).map_err(GroundEstimateError::Motion);
    let mut right = states(&motion, Side::Right)?;

    // Events of the right foot (and of the left one if the motion has it), then the stride.
    // With a lab trajectory that progresses over the ground, the feet's speeds show contact;
    // without one, on a treadmill (the hip advances by less than 0.3 m/s) or for one periodic
    // cycle, Zeni's extremes relative to the hip.
    let duration = motion.time_s[n - 1] - motion.time_s[0];
    let progression_mps = (right[n - 1].hip_x.q - right[0].hip_x.q).abs() / duration;
    let by_speed = hip_measured && motion.period_s.is_none() && progression_mps >= 0.3;
    let foot_events_of =
        |leg: &[LegState], side: Side| -> Result<Vec<GaitEvent>, GroundEstimateError> {
            if by_speed {
                return slow_foot_events(body, leg, &motion.time_s, side, options.contact_speeds);
            }
            let (heel, toe) = forward_relative(body, leg);
            Ok(foot_events(
                &motion.time_s,
                &heel,
                &toe,
                side,
                motion.period_s,
            ))
        };
    let mut events = foot_events_of(&right, Side::Right)?;
    let own_left = if two_sided {
        let mut l = states(&motion, Side::Left)?;
        share_pelvis(&mut l, &right);
        events.extend(foot_events_of(&l, Side::Left)?);
        Some(l)
    } else {
        None
    };
    let times_of = |side: Option<Side>, kind| -> Vec<f64> {
        let mut t: Vec<f64> = events
            .iter()
            .filter(|e| e.kind == kind && side.is_none_or(|s| e.side == s))
            .map(|e| e.time_s)
            .collect();
        t.sort_by(f64::total_cmp);
        t
    };
    let mean_interval =
        |t: &[f64]| (t.len() >= 2).then(|| (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64);
    let (strikes, toe_offs) = (
        times_of(Some(Side::Right), GaitEventKind::HeelStrike),
        times_of(Some(Side::Right), GaitEventKind::ToeOff),
    );
    // With both feet's events, consecutive heel strikes (toe offs) of alternating feet are half
    // a stride apart.
    let steps = |kind| -> Option<f64> {
        two_sided
            .then(|| mean_interval(&times_of(None, kind)))
            .flatten()
            .map(|s| 2.0 * s)
    };
    let stride_s = motion
        .period_s
        .or_else(|| mean_interval(&strikes))
        .or_else(|| mean_interval(&toe_offs))
        .or_else(|| steps(GaitEventKind::HeelStrike))
        .or_else(|| steps(GaitEventKind::ToeOff))
        .ok_or_else(|| {
            events_error(format!(
                "the feet's kinematics give {} heel strike(s) and {} toe off(s) of the right foot: a stride needs two of either (Zeni et al. 2008: extremes of the heel and toe positions relative to the hip)",
                strikes.len(),
                toe_offs.len()
            ))
        })?;
    if strikes.is_empty() && toe_offs.is_empty() {
        return Err(events_error(
            "the right foot's kinematics give no heel strike and no toe off".into(),
        ));
    }

    // The left leg: its own channels, or the right stride shifted by half a cycle.
    let shift = 0.5 * stride_s;
    let mut left = match own_left {
        Some(l) => l,
        None => {
            let (l, clamped) = shifted_leg(&right, &motion.time_s, shift, motion.period_s);
            let shifted = shifted_events(&events, shift, &motion.time_s, motion.period_s);
            events.extend(shifted);
            notes.push(format!(
                "one-sided motion: the left leg is the right stride shifted by half a cycle ({shift:.3} s), a symmetric gait assumed{}",
                if clamped > 0 {
                    format!("; {clamped} samples lie less than half a stride from both ends of the record and use its nearest end")
                } else {
                    String::new()
                }
            ));
            l
        }
    };
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let of_side = |side| {
        events
            .iter()
            .filter(|e| e.side == side)
            .copied()
            .collect::<Vec<_>>()
    };
    let (right_events, left_events) = (of_side(Side::Right), of_side(Side::Left));
    if left_events.is_empty() {
        return Err(events_error("no event of the left foot".into()));
    }
    let timeline = |e| Timeline {
        events: e,
        period_s: motion.period_s,
    };
    let feet = [timeline(&right_events), timeline(&left_events)];
    let rule = if by_speed {
        format!(
            "foot speed in the lab below {} m/s at heel strike, above {} m/s at toe off (after Ghoussayni et al. 2004)",
            options.contact_speeds.heel_strike_mps, options.contact_speeds.toe_off_mps
        )
    } else {
        "heel and toe extremes relative to the hip (Zeni et al. 2008)".to_string()
    };
    notes.push(format!(
        "gait events from foot kinematics, {rule}: right heel strikes at {} s, toe offs at {} s; stride {stride_s:.3} s",
        join_times(&right_events, GaitEventKind::HeelStrike),
        join_times(&right_events, GaitEventKind::ToeOff)
    ));

    // The hip trajectory.
    let hip_source = if hip_measured {
        HipSource::Measured
    } else {
        let (x, y) = floor_contact_hip(body, &motion, &right, &left, [&feet[0], &feet[1]])?;
        for side in ["_r", "_l"] {
            for (axis, v) in [("hip_x", &x), ("hip_y", &y)] {
                let name = format!("{axis}{side}");
                motion.velocities.remove(&name);
                motion.accelerations.remove(&name);
                motion.positions_m.insert(name, v.clone());
            }
        }
        fill_derivatives(
            &mut motion,
            Differentiation::LowPass {
                cutoff_hz: options.hip_cutoff_hz,
            },
        )?;
        let hip_states = states(&motion, Side::Right)?;
        share_pelvis(&mut right, &hip_states);
        share_pelvis(&mut left, &hip_states);
        notes.push(format!(
            "no hip trajectory in the motion: reconstructed from the feet on the floor (lowest sole point at y = 0, the stance foot's heel or toe pivot fixed), low-passed at {} Hz",
            options.hip_cutoff_hz
        ));
        HipSource::FloorContact
    };

    if options.horizontal != HorizontalForce::Kinematic {
        // M a_hip,x = −Σ mᵢ aᵢ,x with every aᵢ,x taken relative to the hip.
        let ax: Vec<f64> = (0..n)
            .map(|i| {
                let (mut r, mut l) = (right[i], left[i]);
                r.hip_x.qdd = 0.0;
                l.hip_x.qdd = 0.0;
                -body.external_wrench(&r, &l, g).0[0] / body.mass_kg()
            })
            .collect();
        for (i, a) in ax.iter().enumerate() {
            right[i].hip_x.qdd = *a;
            left[i].hip_x.qdd = *a;
        }
        for side in ["_r", "_l"] {
            let name = format!("hip_x{side}");
            if motion.accelerations.contains_key(&name) {
                motion.accelerations.insert(name, ax.clone());
            }
        }
        notes.push(
            "horizontally the whole-body centre of mass moves at constant speed (steady gait, no net horizontal ground force): braking and propulsion of the body are not estimated; the feet's horizontal forces are those that the limbs' own accelerations need".into(),
        );
    }

    // Whole-body wrench per sample and the floor height.
    let wrench: Vec<([f64; 2], f64)> = (0..n)
        .map(|i| body.external_wrench(&right[i], &left[i], g))
        .collect();
    let contact: Vec<[bool; 2]> = motion
        .time_s
        .iter()
        .map(|&t| [feet[0].in_contact(t), feet[1].in_contact(t)])
        .collect();
    let legs = [&right, &left];
    let floor_y = match hip_source {
        HipSource::FloorContact => 0.0,
        HipSource::Measured => {
            let lows: Vec<f64> = (0..n)
                .filter_map(|i| {
                    (0..2)
                        .filter(|&k| contact[i][k])
                        .flat_map(|k| body.sole_points(&legs[k][i]).map(|p| p[1]))
                        .reduce(f64::min)
                })
                .collect();
            lows.iter().sum::<f64>() / lows.len().max(1) as f64
        }
    };
    let wrench_at = |t: f64| -> ([f64; 2], f64) {
        let times = &motion.time_s;
        let t = match motion.period_s {
            Some(p) => times[0] + (t - times[0]).rem_euclid(p),
            None => t.clamp(times[0], times[n - 1]),
        };
        let j = times
            .partition_point(|&x| x <= t)
            .saturating_sub(1)
            .min(n - 1);
        let (a, b, ta, tb) = if j + 1 < n {
            (j, j + 1, times[j], times[j + 1])
        } else {
            (
                n - 1,
                0,
                times[n - 1],
                times[0] + motion.period_s.unwrap_or(0.0),
            )
        };
        let w = if tb > ta {
            ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (fa, ma) = wrench[a];
        let (fb, mb) = wrench[b];
        (
            [fa[0] + w * (fb[0] - fa[0]), fa[1] + w * (fb[1] - fa[1])],
            ma + w * (mb - ma),
        )
    };
    // Mean observed double support, for one whose end lies outside the record.
    let double_supports: Vec<f64> = (0..2)
        .flat_map(|k| {
            let (lead, trail) = (&feet[k], &feet[1 - k]);
            lead.events
                .iter()
                .filter(|e| e.kind == GaitEventKind::HeelStrike)
                .filter_map(|e| Some(trail.next(GaitEventKind::ToeOff, e.time_s)? - e.time_s))
                .collect::<Vec<_>>()
        })
        .filter(|d| *d > 0.0 && *d < 0.5 * stride_s)
        .collect();
    let typical_double = if double_supports.is_empty() {
        None
    } else {
        Some(double_supports.iter().sum::<f64>() / double_supports.len() as f64)
    };

    let weight = body.mass_kg() * g;
    let has_flight = contact.contains(&[false, false]);
    let toward_com = match options.horizontal {
        HorizontalForce::TowardCentreOfMass => true,
        HorizontalForce::Auto => !has_flight,
        _ => false,
    };
    if toward_com {
        notes.push("each foot's force points from its centre of pressure (rolling heel → toe over the stance) to the whole-body centre of mass (virtual pivot at the centre of mass, Maus et al. 2010)".into());
    } else {
        notes.push(
            "centre of pressure at the zero-moment point of the whole body, limited to the sole"
                .into(),
        );
    }
    let mut out = [vec![None; n], vec![None; n]];
    let mut flight = 0;
    for i in 0..n {
        let t = motion.time_s[i];
        let (force, moment) = wrench[i];
        let shares: [Option<([f64; 2], f64)>; 2] = match contact[i] {
            [false, false] => {
                flight += 1;
                [None, None]
            }
            [true, false] => [Some((force, moment)), None],
            [false, true] => [None, Some((force, moment))],
            [true, true] => {
                let lead = leading_foot(&[&feet[0], &feet[1]], t);
                let trail = 1 - lead;
                let (hs, to) = (
                    feet[lead].previous(GaitEventKind::HeelStrike, t),
                    feet[trail].next(GaitEventKind::ToeOff, t),
                );
                // Before the record's first heel strike or after its last toe off, the double
                // support takes the typical duration (the observed mean, else 12 % of the
                // stride: Perry & Burnfield 2010, initial double support ≈ 10–12 %).
                let typical = typical_double.unwrap_or(0.12 * stride_s);
                let (t_hs, double) = match (hs, to) {
                    (Some(hs), Some(to)) if to > hs => (hs, to - hs),
                    (Some(hs), _) => (hs, typical),
                    (None, Some(to)) => (to - typical, typical),
                    (None, None) => (t, typical),
                };
                let (fx, fy) = smooth_transition(t - t_hs, double);
                let (f_hs, m_hs) = wrench_at(t_hs);
                let trailing = ([f_hs[0] * fx, f_hs[1] * fy], m_hs * fy);
                let leading = (
                    [force[0] - trailing.0[0], force[1] - trailing.0[1]],
                    moment - trailing.1,
                );
                let mut s = [None, None];
                s[lead] = Some(leading);
                s[trail] = Some(trailing);
                s
            }
        };
        for k in 0..2 {
            let Some((f, m)) = shares[k] else { continue };
            let state = &legs[k][i];
            let [heel, toe] = body.sole_points(state);
            let (lo, hi) = (heel[0].min(toe[0]), heel[0].max(toe[0]));
            let pivot = if body.foot_pitch(state) > 0.0 {
                heel[0]
            } else {
                toe[0]
            };
            let (x, f) = if toward_com {
                // CoP rolling heel → toe over the stance (smooth start and end), the force
                // along the line from it to the centre of mass.
                let u = match (
                    feet[k].previous(GaitEventKind::HeelStrike, t),
                    feet[k].next(GaitEventKind::ToeOff, t),
                ) {
                    (Some(hs), Some(to)) if to > hs => ((t - hs) / (to - hs)).clamp(0.0, 1.0),
                    _ => 0.5,
                };
                let tau = std::f64::consts::TAU;
                let s = u - ((tau * u).sin() - (2.0 * tau * u).sin() / 8.0) / (0.75 * tau);
                let x = heel[0] + s * (toe[0] - heel[0]);
                let com = body.centre_of_mass(&right[i], &left[i]);
                (x, [f[1] * (com[0] - x) / (com[1] - floor_y), f[1]])
            } else if f[1] > 1e-3 * weight {
                (((m + floor_y * f[0]) / f[1]).clamp(lo, hi), f)
            } else {
                (pivot, f)
            };
            out[k][i] = Some(GroundReaction {
                force_n: f,
                cop_m: [x, floor_y],
                free_moment_nm: 0.0,
            });
        }
    }
    if flight > 0 {
        let residual = (0..n)
            .filter(|&i| contact[i] == [false, false])
            .map(|i| wrench[i].0[1].abs())
            .fold(0.0, f64::max);
        notes.push(format!(
            "{flight} samples with no foot on the ground (flight): no ground reaction; the whole-body force the kinematics ask for there reaches {:.0} % of body weight",
            100.0 * residual / weight
        ));
    }
    let [right_grf, left_grf] = out;
    Ok(GroundEstimate {
        total_force_n: wrench.iter().map(|w| w.0).collect(),
        motion,
        right_states: right,
        left_states: left,
        right: right_grf,
        left: left_grf,
        events,
        stride_s,
        hip_source,
        notes,
    })
}

fn join_times(events: &[GaitEvent], kind: GaitEventKind) -> String {
    let times: Vec<String> = events
        .iter()
        .filter(|e| e.kind == kind)
        .map(|e| format!("{:.3}", e.time_s))
        .collect();
    if times.is_empty() {
        "none".into()
    } else {
        times.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anthropometry::{bundled_table, segment_parameters, BspModel, Sex, SubjectInput};

    fn body() -> WholeBody {
        let input = SubjectInput::new(Sex::Male, 1.80, 80.0);
        let s =
            segment_parameters(&bundled_table(BspModel::DeLeva1996, Sex::Male), &input).unwrap();
        WholeBody::from_subject(&s, None).unwrap()
    }

    #[test]
    fn smooth_transition_starts_at_one_and_ends_at_zero() {
        let (fx, fy) = smooth_transition(0.0, 0.12);
        assert!((fx - 1.0).abs() < 1e-12 && (fy - 1.0).abs() < 1e-12);
        let (fx, fy) = smooth_transition(0.12, 0.12);
        assert!(fx.abs() < 1e-12 && fy < 4e-4, "{fx} {fy}");
        // The trailing foot's propulsive force peaks a third into double support.
        let (peak, _) = smooth_transition(0.04, 0.12);
        assert!(
            (peak - (4.0f64 / 9.0).exp() + 2.0 * 0.5 * (4.0f64 / 9.0 - 16.0 / 9.0).exp() / 3.0)
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn zeni_events_on_a_synthetic_foot() {
        // Heel forward position ∝ cos(2πt/T) (maximum at t = 0.1 + kT), toe lagging by 0.6 T:
        // heel strikes at 0.1, 1.1, 2.1 s, toe offs at the toe's minima 0.1 + 0.6·T − T/2 + kT.
        let period = 1.0;
        let t: Vec<f64> = (0..300).map(|i| i as f64 * 0.01).collect();
        let w = std::f64::consts::TAU / period;
        let heel: Vec<f64> = t.iter().map(|&t| 0.3 * (w * (t - 0.1)).cos()).collect();
        let toe: Vec<f64> = t
            .iter()
            .map(|&t| 0.3 * (w * (t - 0.1 - 0.1)).cos())
            .collect();
        let e = foot_events(&t, &heel, &toe, Side::Right, None);
        let of = |k| {
            e.iter()
                .filter(|e| e.kind == k)
                .map(|e| e.time_s)
                .collect::<Vec<_>>()
        };
        let hs = of(GaitEventKind::HeelStrike);
        assert_eq!(hs.len(), 3, "{hs:?}");
        for (got, want) in hs.iter().zip([0.1, 1.1, 2.1]) {
            assert!((got - want).abs() < 1e-4, "{got} vs {want}");
        }
        let to = of(GaitEventKind::ToeOff);
        for (got, want) in to.iter().zip([0.7, 1.7, 2.7]) {
            assert!((got - want).abs() < 1e-4, "{got} vs {want}");
        }
        // One periodic cycle: the maximum at the wrap is found too.
        let c: Vec<f64> = (0..50).map(|i| i as f64 * 0.02).collect();
        let heel: Vec<f64> = c.iter().map(|&t| (w * (t - 0.99)).cos()).collect();
        let e = foot_events(&c, &heel, &heel, Side::Left, Some(period));
        let hs: Vec<f64> = e
            .iter()
            .filter(|e| e.kind == GaitEventKind::HeelStrike)
            .map(|e| e.time_s)
            .collect();
        assert_eq!(hs.len(), 1);
        assert!((hs[0] - 0.99).abs() < 1e-3, "{hs:?}");
    }

    /// A foot carried at the hip's speed v(t) = 1 − cos 2πt (m/s, joints still): on the ground
    /// from below 0.5 m/s (cos 2πt = 0.5) until above 1.2 m/s (cos 2πt = −0.2).
    #[test]
    fn slow_foot_events_use_two_speed_thresholds() {
        let b = body();
        let times: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.001).collect();
        let tau = std::f64::consts::TAU;
        let leg: Vec<LegState> = times
            .iter()
            .map(|&t| LegState {
                hip_x: Coordinate {
                    qd: 1.0 - (tau * t).cos(),
                    ..Default::default()
                },
                ..Default::default()
            })
            .collect();
        let e = slow_foot_events(&b, &leg, &times, Side::Right, CONTACT_SPEEDS).unwrap();
        let to = (-0.2f64).acos() / tau;
        let hs = 1.0 - (0.5f64).acos() / tau;
        let want = [
            (GaitEventKind::ToeOff, to),
            (GaitEventKind::HeelStrike, hs),
            (GaitEventKind::ToeOff, 1.0 + to),
            (GaitEventKind::HeelStrike, 1.0 + hs),
        ];
        assert_eq!(e.len(), 4, "{e:?}");
        for (got, (kind, t)) in e.iter().zip(want) {
            assert_eq!(got.kind, kind);
            assert!((got.time_s - t).abs() < 1e-5, "{} vs {t}", got.time_s);
        }
        let bad = ContactSpeeds {
            heel_strike_mps: 1.0,
            toe_off_mps: 0.5,
        };
        assert!(slow_foot_events(&b, &leg, &times, Side::Right, bad).is_err());
    }

    /// Bad input gives errors naming the motion, the channel or the option, never a panic.
    #[test]
    fn bad_input_is_an_error() {
        let b = body();
        let still = |n: usize| {
            let mut m = Motion {
                name: "still".into(),
                time_s: (0..n).map(|i| i as f64 * 0.01).collect(),
                ..Default::default()
            };
            for c in ["hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r"] {
                m.angles_rad.insert(c.into(), vec![0.0; n]);
                m.velocities.insert(c.into(), vec![0.0; n]);
                m.accelerations.insert(c.into(), vec![0.0; n]);
            }
            m
        };
        let e = estimate_ground_reactions(&b, &still(2), &EstimateOptions::default()).unwrap_err();
        assert!(e.to_string().contains("at least 3"), "{e}");
        // Standing still: no stride in the feet's kinematics.
        let e = estimate_ground_reactions(&b, &still(50), &EstimateOptions::default()).unwrap_err();
        assert!(matches!(e, GroundEstimateError::Events { .. }), "{e}");
        let mut m = still(50);
        m.angles_rad.remove("knee_flexion_r");
        let e = estimate_ground_reactions(&b, &m, &EstimateOptions::default()).unwrap_err();
        assert!(e.to_string().contains("knee_flexion_r"), "{e}");
        let bad = EstimateOptions {
            gravity_mps2: f64::NAN,
            ..Default::default()
        };
        let e = estimate_ground_reactions(&b, &still(50), &bad).unwrap_err();
        assert!(e.to_string().contains("gravity_mps2"), "{e}");
    }

    /// A body standing still on both feet needs its weight from the ground, with the centre of
    /// pressure under its centre of mass.
    #[test]
    fn standing_still_needs_the_weight_under_the_centre_of_mass() {
        let b = body();
        let still = LegState {
            hip_y: Coordinate {
                q: 0.9,
                ..Default::default()
            },
            ..Default::default()
        };
        let (force, moment) = b.external_wrench(&still, &still, 9.81);
        assert!(force[0].abs() < 1e-9);
        assert!((force[1] - 80.0 * 9.81).abs() < 1e-9, "{force:?}");
        // CoM x of the standing body (all parts at their zero-pose x).
        let com_x = moment / force[1];
        let parts: f64 = b.upper.iter().map(|p| p.mass_kg * p.com_m[0]).sum::<f64>()
            + 2.0
                * b.leg
                    .iter()
                    .enumerate()
                    .flat_map(|(k, (ps, _))| {
                        let offset: f64 = b.leg[..k].iter().map(|s| s.1[0]).sum();
                        ps.iter().map(move |p| p.mass_kg * (p.com_m[0] + offset))
                    })
                    .sum::<f64>();
        assert!(
            (com_x - parts / 80.0).abs() < 1e-9,
            "{com_x} vs {}",
            parts / 80.0
        );
        // A uniformly accelerating body: F = M (a − g).
        let pushed = LegState {
            hip_x: Coordinate {
                qdd: 1.5,
                ..Default::default()
            },
            ..still
        };
        let (force, _) = b.external_wrench(&pushed, &pushed, 9.81);
        assert!((force[0] - 80.0 * 1.5).abs() < 1e-9);
    }
}
