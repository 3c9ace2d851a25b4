//! The closed-loop simulation: the multibody exoskeleton (reduced by [`StateReduction`]), one
//! [`Actuator`] per actuated joint, the discrete controllers and the safety layer.
//!
//! [`Simulator`] is built once and never changes; [`SimState`] holds everything that does
//! (plant state, controller states, buffers) and is reused across runs. A controller sample
//! ([`Simulator::step`]) allocates nothing.
//!
//! ## Controller sample (period T_c = 1/f_s, 1 ms by default)
//!
//! 1. Sensors: joint angle quantised to the joint encoder, torque from the spring deflection
//!    ([`Actuator::measured_torque`]) plus optional white noise; velocity by the filtered
//!    derivative (10 Hz).
//! 2. Outer loop (Otten et al. eq. 13 and Fig. 10): τ_ref = K(r_q − q) + D(r_q̇ − q̇) + G_r(q)
//!    ([`Mode::Impedance`]); K = D = 0 in [`Mode::ZeroImpedance`]; τ_ref = the feed-forward
//!    torque in [`Mode::Torque`]. G_r is the model's reduced gravity vector at the measured
//!    angles, scaled by `gravity_compensation_scale` (1 = exact model).
//! 3. Safety layer ([`super::safety`]).
//! 4. Inner loop: u = [`TorqueLoop`] (SEA) or u = τ_ref (stiff drive, open-loop current).
//! 5. Plant over T_c with u held (zero-order hold), delayed by each actuator's dead time.
//!
//! ## Plant integration (multi-rate)
//!
//! The multibody part (slow: the limb's motion; the joint-side spring modes √(k/M_ii) of the
//! LIMPACT are 5–20 Hz) takes steps H of up to four controller samples, the largest span with
//! ω·H ≤ 0.5 ([`MULTIBODY_STEP_LIMIT`], [`MULTIBODY_SPANS`]), else T_c/n_mb. The actuators
//! (fast: valve 300 Hz, motor-side spring mode ≈ 300 Hz) take n_sub RK4 sub-steps h per H with
//! |λ|max h ≤ 1 ([`ACTUATOR_STEP_LIMIT`], [`Actuator::fastest_mode_rad_per_s`]).
//!
//! 1. At the step's start: q̈_n (forward dynamics with the actuators' torques τ_n), M_r⁻¹(q_n)
//!    and the base path q_b(s) = q_n + q̇_n s + ½q̈_n s² + ⅙ j s³, j the rate of the slow
//!    acceleration q̈ − M_r⁻¹τ over the last step.
//! 2. Sub-steps: RK4 on the actuator states together with the joints' deviation e from the
//!    base path, ë = M_r⁻¹(q_n)(τ(x, q_b + e, q̇_b + ė) − τ_n) (the actuators' and the passive
//!    damping's torque change): the joints answer the springs at the sub-step rate. The path
//!    p = q_b + e is what the sensors of the samples inside the step read.
//! 3. RK4 with step H on the residual r = q − p, r̈ = q̈(p + r, ṗ + ṙ) − p̈ (r(0) = ṙ(0) = 0;
//!    stage 1's r̈ is 0; stages 2–4 use the actuator states at H/2 and H), then q = p + r.
//!    r is small and smooth, so the fast spring torques are not sampled by the long step;
//!    without actuators this is RK4 on a smoothly transformed problem (fourth order).
//!
//! The dead time is resolved to a fraction of the actuator sub-step (the input averaged over
//! the sub-step).

use super::actuator::{quantise, Actuator, ActuatorState, Drive};
use super::filters::FilteredDerivative;
use super::reduction::{ReducedWorkspace, StateReduction};
use super::safety::{JointSafety, SafetyTrip, TripCause};
use super::torque_loop::TorqueLoop;
use super::ControlError;
use crate::model::Model;
use serde::Serialize;

/// Largest |λ|·h of the actuator sub-step: RK4 then damps the fastest (valve) mode by less
/// than 0.7 % per step and shifts its frequency by less than 0.6 % (|R(i)| = 0.9938,
/// arg R(i) = 0.9943 rad).
pub const ACTUATOR_STEP_LIMIT: f64 = 1.0;

/// What the outer loop does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// τ_ref = K(r − q) + D(ṙ − q̇) + G_r(q) + τ_ff.
    Impedance,
    /// τ_ref = G_r(q) + τ_ff: the exoskeleton should feel weightless and free.
    ZeroImpedance,
    /// τ_ref = τ_ff (+ G_r if gravity compensation is on).
    Torque,
}

/// One actuated joint: actuator, torque loop, impedance gains, sensors, limits.
#[derive(Clone, Debug)]
pub struct JointControl {
    /// The joint's name (an independent joint of the model).
    pub name: String,
    /// Index among the independent coordinates.
    pub coordinate: usize,
    /// The actuator driving it.
    pub actuator: Actuator,
    /// The torque loop as built (cloned into every state); `None` for a stiff drive.
    pub torque_loop: Option<TorqueLoop>,
    /// Unit steady state of the Smith predictor's model (−A⁻¹B), if A is invertible.
    pub model_unit_state: Option<Vec<f64>>,
    /// Impedance stiffness K (N·m/rad), eq. 13.
    pub stiffness_nm_per_rad: f64,
    /// Impedance damping D (N·m·s/rad), eq. 13.
    pub damping_nms_per_rad: f64,
    /// Joint encoder counts per revolution (0 = ideal).
    pub joint_encoder_counts_per_rev: f64,
    /// The safety layer's limits for this joint.
    pub safety: JointSafety,
}

/// An injected fault.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// The motor side of joint `joint` (index into the actuated joints) locks at `at_s`.
    MotorSeizure {
        /// Index into the actuated joints.
        joint: usize,
        /// Time of the seizure (s).
        at_s: f64,
    },
    /// The controller stops updating its outputs at `at_s` (a hung real-time task).
    ControllerStall {
        /// Time of the stall (s).
        at_s: f64,
    },
}

/// Everything the simulator needs, validated by [`Simulator::new`].
#[derive(Clone, Debug)]
pub struct SimulatorSpec {
    /// The exoskeleton's and limb's kinematic tree.
    pub model: Model,
    /// The map q = T q_r + q₀ of its closed chains (T = I without).
    pub reduction: StateReduction,
    /// The actuated joints.
    pub joints: Vec<JointControl>,
    /// Viscous damping of every independent coordinate (bearings, the human joint) (N·m·s/rad).
    pub passive_damping: Vec<f64>,
    /// Controller sample rate f_s (Hz).
    pub control_rate_hz: f64,
    /// What the outer loop does.
    pub mode: Mode,
    /// Cut-off of the filtered derivative s/(1 + s/ω_c) that estimates q̇ (Hz).
    pub velocity_filter_hz: f64,
    /// Whether the outer loop adds G_r(q) at the measured angles.
    pub gravity_compensation: bool,
    /// Factor on the compensated gravity (1 = exact model).
    pub gravity_compensation_scale: f64,
    /// Longest silence of the controller before the watchdog trips (s).
    pub watchdog_timeout_s: f64,
    /// Standard deviation of white noise on each measured torque (N·m).
    pub torque_noise_nm: f64,
    /// Seed of the torque noise (SplitMix64).
    pub noise_seed: u64,
    /// Injected faults.
    pub faults: Vec<Fault>,
    /// Multibody steps per controller sample (0 = choose).
    pub multibody_steps: usize,
    /// Actuator sub-steps per multibody step (0 = choose).
    pub actuator_substeps: usize,
    /// A constant upward force on a body (the weight-support linkage, [`super::weight_support`]),
    /// given as a model of the same tree whose only mass is F_g/|g| at the force's point: its
    /// gravity vector G_s(q) is the joint-torque relief, added to the actuators' torques (and
    /// known to the gravity compensation, which asks for G_r − G_s).
    pub support_model: Option<Model>,
}

/// The reference of one actuated joint at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoint {
    /// Reference angle r_q (rad).
    pub position_rad: f64,
    /// Reference velocity r_q̇ (rad/s).
    pub velocity_rad_per_s: f64,
    /// Feed-forward torque τ_ff (N·m).
    pub torque_ff_nm: f64,
}

/// Supplies setpoints; called once per joint per controller sample.
pub trait SetpointSource {
    /// The setpoint of actuated joint `joint` at `time_s` (s).
    fn setpoint(&mut self, joint: usize, time_s: f64) -> Setpoint;
}

/// Holds every joint at a fixed position (no feed-forward).
pub struct Hold(pub Vec<f64>);

impl SetpointSource for Hold {
    fn setpoint(&mut self, joint: usize, _time_s: f64) -> Setpoint {
        Setpoint {
            position_rad: self.0[joint],
            ..Default::default()
        }
    }
}

/// Logged channels per actuated joint.
pub const CHANNELS: [&str; 7] = [
    "q_rad",
    "ref_rad",
    "qd_rad_per_s",
    "tau_ref_Nm",
    "tau_meas_Nm",
    "tau_joint_Nm",
    "command",
];

/// A time series preallocated for `capacity` records; recording past it is silently dropped
/// (the capacity is sized by [`SimulationLog::for_run`]).
#[derive(Clone, Debug, Default)]
pub struct SimulationLog {
    /// Names of the actuated joints.
    pub joint_names: Vec<String>,
    /// Unit of each joint's command (V or Nm).
    pub command_units: Vec<&'static str>,
    /// Record every n-th controller sample.
    pub record_every: usize,
    /// Time of each record (s).
    pub time_s: Vec<f64>,
    /// data[joint][channel] (see [`CHANNELS`]).
    pub data: Vec<[Vec<f64>; 7]>,
    capacity: usize,
}

impl SimulationLog {
    /// A log for `duration_s` of simulation at the simulator's rate, every `record_every`-th
    /// sample.
    pub fn for_run(sim: &Simulator, duration_s: f64, record_every: usize) -> Self {
        let every = record_every.max(1);
        let samples = (duration_s.max(0.0) * sim.control_rate_hz())
            .ceil()
            .min(MAX_RUN_SAMPLES) as usize
            + 1;
        let capacity = samples / every + 2;
        let joints = sim.joints();
        Self {
            joint_names: joints.iter().map(|j| j.name.clone()).collect(),
            command_units: joints.iter().map(|j| j.actuator.command_unit()).collect(),
            record_every: every,
            time_s: Vec::with_capacity(capacity),
            data: joints
                .iter()
                .map(|_| std::array::from_fn(|_| Vec::with_capacity(capacity)))
                .collect(),
            capacity,
        }
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Drops the records, keeping the capacity.
    pub fn clear(&mut self) {
        self.time_s.clear();
        for d in &mut self.data {
            d.iter_mut().for_each(Vec::clear);
        }
    }

    /// Channel `channel` (index into [`CHANNELS`]) of joint `joint`.
    pub fn channel(&self, joint: usize, channel: usize) -> &[f64] {
        &self.data[joint][channel]
    }

    /// Tracking error of joint `joint` at record `k` (rad), e = q_ref − q: the sign of Otten et
    /// al. (2015) §V-B, positive while the joint lags a rising reference ([`super::metrics`]).
    pub fn tracking_error_rad(&self, joint: usize, k: usize) -> f64 {
        self.data[joint][1][k] - self.data[joint][0][k]
    }

    fn record(&mut self, st: &SimState, sim: &Simulator) {
        if self.time_s.len() >= self.capacity || !st.tick.is_multiple_of(self.record_every as u64) {
            return;
        }
        self.time_s.push(st.time_s);
        for (j, d) in self.data.iter_mut().enumerate() {
            let c = sim.joints[j].coordinate;
            let values = [
                st.q[c],
                st.reference[j],
                st.qd[c],
                st.tau_ref[j],
                st.tau_meas[j],
                sim.joints[j]
                    .actuator
                    .joint_torque(&st.act[j], st.q[c], st.qd[c]),
                st.command[j],
            ];
            for (v, x) in d.iter_mut().zip(values) {
                v.push(x);
            }
        }
    }
}

/// The built simulator.
#[derive(Clone, Debug)]
pub struct Simulator {
    model: Model,
    reduction: StateReduction,
    joints: Vec<JointControl>,
    passive_damping: Vec<f64>,
    rate_hz: f64,
    period_s: f64,
    mode: Mode,
    velocity_filter: FilteredDerivative,
    gravity_compensation: bool,
    gravity_scale: f64,
    watchdog_timeout_s: f64,
    torque_noise_nm: f64,
    noise_seed: u64,
    faults: Vec<Fault>,
    n_mb: usize,
    /// Controller samples per multibody step (1 or 2).
    span: usize,
    n_sub: usize,
    /// Dead time of each actuator in actuator sub-steps.
    delay_substeps: Vec<f64>,
    support_model: Option<Model>,
}

/// The mutable state of a run.
#[derive(Clone, Debug)]
pub struct SimState {
    /// Simulated time (s).
    pub time_s: f64,
    /// Controller samples since the reset.
    pub tick: u64,
    /// Independent coordinates and velocities.
    pub q: Vec<f64>,
    /// Independent velocities q̇_r (rad/s).
    pub qd: Vec<f64>,
    /// Actuator states (per actuated joint).
    pub act: Vec<ActuatorState>,
    /// Last controller outputs and signals (per actuated joint).
    pub command: Vec<f64>,
    /// Outer loop's torque reference τ_ref (N·m).
    pub tau_ref: Vec<f64>,
    /// Measured torque (N·m): [`Actuator::measured_torque`] plus the noise.
    pub tau_meas: Vec<f64>,
    /// Reference angle r_q (rad).
    pub reference: Vec<f64>,
    /// Filtered-derivative velocity estimate (rad/s).
    pub velocity_estimate: Vec<f64>,
    /// The first safety trip, latched.
    pub trip: Option<SafetyTrip>,
    loops: Vec<Option<TorqueLoop>>,
    velocity: Vec<FilteredDerivative>,
    command_delay: Vec<CommandDelay>,
    jam_timer: Vec<f64>,
    last_heartbeat_s: f64,
    seized: Vec<bool>,
    stalled: bool,
    frozen: bool,
    /// Index of the current sample within a multibody step that spans several (0 at a step's
    /// start).
    phase: u8,
    q_meas: Vec<f64>,
    gravity: Vec<f64>,
    rw: ReducedWorkspace,
    /// Workspace and G_s of the weight support's model (if any).
    support: Option<(ReducedWorkspace, Vec<f64>)>,
    rk: Rk4Buffers,
    rng: SplitMix64,
}

/// The actuator dead time: a ring buffer at the actuator sub-step rate.
#[derive(Clone, Debug)]
pub(crate) struct CommandDelay {
    buffer: Vec<f64>,
    head: usize,
    /// Fractional part f of the delay in pushes.
    fraction: f64,
}

impl CommandDelay {
    /// A delay of `delay` pushes (≥ 0, fractional allowed; bounded by the caller).
    pub(crate) fn new(delay: f64, initial: f64) -> Self {
        let whole = delay.floor();
        Self {
            buffer: vec![initial; whole as usize + 2],
            head: 0,
            fraction: delay - whole,
        }
    }
    /// Pushes u and returns the input delayed by d = d₀ + f pushes: (1 − f)·u[n − d₀] +
    /// f·u[n − d₀ − 1], the average over one sub-step of the piecewise-constant input shifted
    /// by d sub-steps (exact for an integer d).
    #[inline]
    pub(crate) fn push(&mut self, u: f64) -> f64 {
        let n = self.buffer.len();
        self.buffer[self.head] = u;
        self.head = if self.head + 1 == n { 0 } else { self.head + 1 };
        let older = self.buffer[self.head];
        let newer = self.buffer[if self.head + 1 == n { 0 } else { self.head + 1 }];
        if self.fraction > 0.0 {
            newer + self.fraction * (older - newer)
        } else {
            newer
        }
    }
    pub(crate) fn fill(&mut self, u: f64) {
        self.buffer.fill(u);
    }
}

/// Buffers of one multibody step (allocated once).
#[derive(Clone, Debug)]
struct Rk4Buffers {
    q0: Vec<f64>,
    qd0: Vec<f64>,
    tau: Vec<f64>,
    /// q̈_n (stage 1), then r̈ of stages 2–4.
    a: [Vec<f64>; 4],
    q: Vec<f64>,
    qd: Vec<f64>,
    /// M_r⁻¹(q_n), row-major m×m.
    minv: Vec<f64>,
    /// The actuators' torques on their joints at the step's start.
    tau0: Vec<f64>,
    /// The slow acceleration q̈_n − M_r⁻¹τ_n of the last step start (the base path's jerk is its
    /// rate), and whether it is set.
    a_slow: Vec<f64>,
    slow_valid: bool,
    jerk: Vec<f64>,
    /// The joints' deviation from the base path, e and ė.
    e: Vec<f64>,
    ed: Vec<f64>,
    /// Sub-step stage buffers: delayed commands, actuator and e, ė slopes, stage e, ė, Δτ.
    u: Vec<f64>,
    base: Vec<[(f64, f64); 3]>,
    kx: [Vec<ActuatorState>; 4],
    ke: [Vec<f64>; 4],
    ked: [Vec<f64>; 4],
    sub_e: Vec<f64>,
    sub_ed: Vec<f64>,
    dtau: Vec<f64>,
    /// Actuator states and the path [p, ṗ, p̈] at h/2 and h.
    mid: Vec<ActuatorState>,
    end: Vec<ActuatorState>,
    path_mid: [Vec<f64>; 3],
    path_end: [Vec<f64>; 3],
}

impl Rk4Buffers {
    /// The base path of coordinate c at s: q_n + q̇_n s + ½q̈_n s² + ⅙ j s³ and its first two
    /// derivatives.
    #[inline(always)]
    fn base_path(&self, c: usize, s: f64) -> (f64, f64, f64) {
        let (a, j) = (self.a[0][c], self.jerk[c]);
        (
            self.q0[c] + s * (self.qd0[c] + s * (0.5 * a + s * j / 6.0)),
            self.qd0[c] + s * (a + 0.5 * s * j),
            a + s * j,
        )
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014) and Box–Muller: reproducible sensor noise without a
/// dependency.
#[derive(Clone, Debug)]
pub(crate) struct SplitMix64(pub(crate) u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub(crate) fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// Largest ω·H of the multibody step, ω = √(k/M_ii) the stiffest joint-side mode (the joints'
/// fast response is integrated in the actuator sub-steps; RK4 sees that mode only in the
/// residual r = q − p). Measured on the bundled example (ω·H = 0.46 at 4 ms; ideal sensors,
/// against H = 1 ms, h = 0.25 ms): Table V's tracking errors move by ≤ 0.16 mrad and the
/// coupling errors by ≤ 6.4 mrad, almost all of it the 0.5 ms actuator sub-step
/// (`tests/control_integration.rs`); 8 ms (0.93) moves the coupling by 5.7 mrad at equal
/// sub-steps and the unactuated model's energy by 2.6·10⁻⁴ in 2 s.
pub const MULTIBODY_STEP_LIMIT: f64 = 0.5;
/// Controller samples one multibody step may span, longest first.
pub const MULTIBODY_SPANS: [usize; 3] = [4, 2, 1];
/// Most multibody steps per controller sample (a stiffer joint-side mode is refused).
pub const MAX_MULTIBODY_STEPS: usize = 1000;
/// Most actuator sub-steps per multibody step (a stiffer actuator is refused).
pub const MAX_ACTUATOR_SUBSTEPS: usize = 10_000;
/// Longest dead-time buffer (entries at the actuator sub-step).
pub const MAX_DELAY_SUBSTEPS: usize = 1_000_000;
/// Most controller samples of one run (the log holds every sample: 10⁶ × 29 channels of four
/// joints is 230 MB).
pub const MAX_RUN_SAMPLES: f64 = 1e6;
/// Most actuator RK4 sub-steps (summed over the joints) of one run or one PRBS bench over its
/// amplitudes: ≈ 10 s of computing (0.2–0.35 µs per sub-step with the multibody part, measured
/// on the examples).
pub const MAX_RUN_WORK: f64 = 3e7;
/// Most actuator sub-steps of a plant fit's search (evaluations × its PRBS bench): ≈ 1 min.
pub const MAX_FIT_WORK: f64 = 3e8;

/// ⌈x⌉ as a count ≥ 1 if it is finite and at most `max`.
pub(crate) fn bounded_count(x: f64, max: usize) -> Option<usize> {
    if x.is_finite() && x <= max as f64 {
        Some((x.ceil() as usize).max(1))
    } else {
        None
    }
}

/// Even number of RK4 sub-steps of a step `h` (s) so that |λ|max h_sub ≤ 1
/// ([`ACTUATOR_STEP_LIMIT`]), at least 2; a stiffer actuator is an error naming its inputs.
pub(crate) fn actuator_substeps_for(
    fastest_rad_per_s: f64,
    h: f64,
    joint: &str,
) -> Result<usize, ControlError> {
    let needed = fastest_rad_per_s * h / ACTUATOR_STEP_LIMIT;
    let n = bounded_count(needed, MAX_ACTUATOR_SUBSTEPS).ok_or_else(|| ControlError::Stiff {
        what: format!("actuator of joint '{joint}'"),
        mode_rad_per_s: fastest_rad_per_s,
        step_s: h,
        needed,
        allowed: MAX_ACTUATOR_SUBSTEPS,
        inputs: "valve_bandwidth_Hz and valve_damping_ratio, the hydraulic stiffness \
                 4·bulk_modulus_Pa·displacement²/volume_m3 and spring_stiffness_Nm_per_rad \
                 against motor_inertia_kgm2, current_loop_bandwidth_Hz, the friction slope \
                 against the reflected inertia"
            .into(),
    })?;
    Ok((n.max(2) + 1) & !1)
}

/// The dead time in actuator sub-steps (fractional), bounded by [`MAX_DELAY_SUBSTEPS`].
pub(crate) fn delay_substeps_for(
    delay_s: f64,
    h_sub: f64,
    joint: &str,
) -> Result<f64, ControlError> {
    let d = delay_s / h_sub;
    if d.is_finite() && d <= MAX_DELAY_SUBSTEPS as f64 {
        Ok(d)
    } else {
        Err(ControlError::invalid(
            format!("joint '{joint}': delay_s / actuator sub-step"),
            format!("{delay_s:e} s / {h_sub:e} s = {d:e} entries"),
            format!(
                "at most {MAX_DELAY_SUBSTEPS} entries in the dead-time buffer: shorten delay_s \
                 or lower control.rate_Hz / the actuator's fastest mode"
            ),
        ))
    }
}

/// The outcome of [`Simulator::run`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunOutcome {
    /// Controller samples run.
    pub samples: u64,
    /// The safety trip, if one happened (it may predate the run).
    pub trip: Option<SafetyTrip>,
}

impl Simulator {
    /// Validates `spec` and chooses the multibody step and the actuator sub-steps (module docs); a
    /// stiff or oversized configuration is an error naming its inputs.
    pub fn new(spec: SimulatorSpec) -> Result<Self, ControlError> {
        let SimulatorSpec {
            model,
            reduction,
            joints,
            passive_damping,
            control_rate_hz,
            mode,
            velocity_filter_hz,
            gravity_compensation,
            gravity_compensation_scale,
            watchdog_timeout_s,
            torque_noise_nm,
            noise_seed,
            faults,
            multibody_steps,
            actuator_substeps,
            support_model,
        } = spec;
        let m = reduction.reduced_dof();
        if passive_damping.len() != m {
            return Err(ControlError::invalid(
                "passive_damping",
                passive_damping.len() as f64,
                format!("one entry per independent joint ({m})"),
            ));
        }
        if !(control_rate_hz.is_finite() && control_rate_hz > 0.0) {
            return Err(ControlError::invalid(
                "control_rate_Hz",
                control_rate_hz,
                "a positive rate",
            ));
        }
        let period_s = 1.0 / control_rate_hz;
        let velocity_filter = FilteredDerivative::new(velocity_filter_hz, control_rate_hz)?;
        // Multibody step: resolve the joint-side spring modes sqrt(k / M_ii) with ω H ≤ 0.3.
        let mut rw = ReducedWorkspace::new(&model, &reduction);
        let mr = reduction.mass_matrix(&model, &mut rw, &vec![0.0; m]);
        let mut fastest_joint = 0.0f64;
        for j in &joints {
            if let Some(spring) = j.actuator.spring() {
                let mii = mr[(j.coordinate, j.coordinate)];
                fastest_joint = fastest_joint.max((spring.stiffness_nm_per_rad / mii).sqrt());
            }
            if let Drive::Stiff { electric } = &j.actuator.drive {
                let mii = mr[(j.coordinate, j.coordinate)];
                fastest_joint = fastest_joint.max(electric.friction_slope() / mii);
            }
        }
        // One multibody step over up to four controller samples when the joint-side modes allow
        // it (ω·H ≤ MULTIBODY_STEP_LIMIT), else n_mb steps per sample.
        let (n_mb, span) = if multibody_steps > 0 {
            (multibody_steps, 1)
        } else if let Some(span) = MULTIBODY_SPANS
            .into_iter()
            .find(|&s| fastest_joint * s as f64 * period_s <= MULTIBODY_STEP_LIMIT)
        {
            (1, span)
        } else {
            let needed = fastest_joint * period_s / MULTIBODY_STEP_LIMIT;
            let n =
                bounded_count(needed, MAX_MULTIBODY_STEPS).ok_or_else(|| ControlError::Stiff {
                    what: "multibody".into(),
                    mode_rad_per_s: fastest_joint,
                    step_s: period_s,
                    needed,
                    allowed: MAX_MULTIBODY_STEPS,
                    inputs: "the spring stiffness (or a stiff drive's friction slope) against the \
                             joint's inertia M_ii: ω = √(k/M_ii), and control.rate_Hz"
                        .into(),
                })?;
            (n, 1)
        };
        if n_mb > MAX_MULTIBODY_STEPS {
            return Err(ControlError::invalid(
                "control.multibody_steps",
                n_mb,
                format!("0 (automatic) to {MAX_MULTIBODY_STEPS}"),
            ));
        }
        let h_mb = period_s * span as f64 / n_mb as f64;
        let (fastest_actuator, fastest_name) = joints
            .iter()
            .map(|j| (j.actuator.fastest_mode_rad_per_s(), j.name.as_str()))
            .fold((0.0, ""), |a, b| if b.0 > a.0 { b } else { a });
        let mut n_sub = if actuator_substeps > 0 {
            if actuator_substeps > MAX_ACTUATOR_SUBSTEPS {
                return Err(ControlError::invalid(
                    "control.actuator_substeps",
                    actuator_substeps,
                    format!("0 (automatic) to {MAX_ACTUATOR_SUBSTEPS}"),
                ));
            }
            actuator_substeps
        } else {
            actuator_substeps_for(fastest_actuator, h_mb, fastest_name)?
        };
        // Even (the stage-2/3 state at H/2) and a whole number per spanned sample.
        let multiple = span.max(2);
        n_sub = n_sub.div_ceil(multiple) * multiple;
        let h_sub = h_mb / n_sub as f64;
        let delay_substeps = joints
            .iter()
            .map(|j| delay_substeps_for(j.actuator.delay_s, h_sub, &j.name))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            model,
            reduction,
            joints,
            passive_damping,
            rate_hz: control_rate_hz,
            period_s,
            mode,
            velocity_filter,
            gravity_compensation,
            gravity_scale: gravity_compensation_scale,
            watchdog_timeout_s,
            torque_noise_nm,
            noise_seed,
            faults,
            n_mb,
            span,
            n_sub,
            delay_substeps,
            support_model,
        })
    }

    /// The kinematic tree.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The closed-chain reduction.
    pub fn reduction(&self) -> &StateReduction {
        &self.reduction
    }
    /// The actuated joints.
    pub fn joints(&self) -> &[JointControl] {
        &self.joints
    }
    /// Controller sample rate (Hz).
    pub fn control_rate_hz(&self) -> f64 {
        self.rate_hz
    }
    /// The outer-loop mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The same simulator with another outer-loop mode.
    pub fn with_mode(&self, mode: Mode) -> Simulator {
        let mut s = self.clone();
        s.mode = mode;
        s
    }
    /// (multibody steps per controller sample, controller samples per multibody step,
    /// actuator sub-steps per multibody step).
    pub fn integration_steps(&self) -> (usize, usize, usize) {
        (self.n_mb, self.span, self.n_sub)
    }

    /// Length of one multibody step (s).
    pub fn multibody_step_s(&self) -> f64 {
        self.period_s * self.span as f64 / self.n_mb as f64
    }
    /// Index of an actuated joint by name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// A fresh state at rest at q = 0 (call [`Simulator::reset`] to choose the pose).
    pub fn new_state(&self) -> SimState {
        let m = self.reduction.reduced_dof();
        let na = self.joints.len();
        let zeros = || vec![0.0; na];
        let mut st = SimState {
            time_s: 0.0,
            tick: 0,
            q: vec![0.0; m],
            qd: vec![0.0; m],
            act: vec![[0.0; 5]; na],
            command: zeros(),
            tau_ref: zeros(),
            tau_meas: zeros(),
            reference: zeros(),
            velocity_estimate: zeros(),
            trip: None,
            loops: self.joints.iter().map(|j| j.torque_loop.clone()).collect(),
            velocity: vec![self.velocity_filter.clone(); na],
            command_delay: self
                .delay_substeps
                .iter()
                .map(|&d| CommandDelay::new(d, 0.0))
                .collect(),
            jam_timer: zeros(),
            last_heartbeat_s: 0.0,
            seized: vec![false; na],
            stalled: false,
            frozen: false,
            phase: 0,
            q_meas: vec![0.0; m],
            gravity: vec![0.0; m],
            rw: ReducedWorkspace::new(&self.model, &self.reduction),
            support: self
                .support_model
                .as_ref()
                .map(|s| (ReducedWorkspace::new(s, &self.reduction), vec![0.0; m])),
            rk: Rk4Buffers {
                q0: vec![0.0; m],
                qd0: vec![0.0; m],
                tau: vec![0.0; m],
                a: std::array::from_fn(|_| vec![0.0; m]),
                q: vec![0.0; m],
                qd: vec![0.0; m],
                minv: vec![0.0; m * m],
                tau0: zeros(),
                a_slow: vec![0.0; m],
                slow_valid: false,
                jerk: vec![0.0; m],
                e: vec![0.0; m],
                ed: vec![0.0; m],
                u: zeros(),
                base: vec![[(0.0, 0.0); 3]; na],
                kx: std::array::from_fn(|_| vec![[0.0; 5]; na]),
                ke: std::array::from_fn(|_| vec![0.0; m]),
                ked: std::array::from_fn(|_| vec![0.0; m]),
                sub_e: vec![0.0; m],
                sub_ed: vec![0.0; m],
                dtau: vec![0.0; m],
                mid: vec![[0.0; 5]; na],
                end: vec![[0.0; 5]; na],
                path_mid: std::array::from_fn(|_| vec![0.0; m]),
                path_end: std::array::from_fn(|_| vec![0.0; m]),
            },
            rng: SplitMix64(self.noise_seed),
        };
        // A zero pose is always valid for the equilibrium if the torques are in range; fall
        // back to an unloaded state otherwise.
        if self.reset(&mut st, &vec![0.0; m]).is_err() {
            st.act.iter_mut().for_each(|x| *x = [0.0; 5]);
        }
        st
    }

    /// Puts the exoskeleton at rest at `q0` (independent coordinates), every actuator holding
    /// the gravity torque G_r(q0) (SEA springs pre-deflected, pressures built up) and every
    /// controller in the matching steady state, so that a zero-impedance run with exact
    /// gravity compensation starts in equilibrium. Err if an actuator cannot hold its share.
    pub fn reset(&self, st: &mut SimState, q0: &[f64]) -> Result<(), ControlError> {
        let m = self.reduction.reduced_dof();
        if q0.len() != m || q0.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::invalid(
                "initial angles",
                q0.len() as f64,
                format!("{m} finite angles (one per independent joint)"),
            ));
        }
        st.time_s = 0.0;
        st.tick = 0;
        st.trip = None;
        st.stalled = false;
        st.frozen = false;
        st.phase = 0;
        st.rk.slow_valid = false;
        st.last_heartbeat_s = 0.0;
        st.q.copy_from_slice(q0);
        st.qd.fill(0.0);
        st.seized.fill(false);
        st.jam_timer.fill(0.0);
        st.rng = SplitMix64(self.noise_seed);
        {
            let SimState {
                rw,
                support,
                gravity,
                ..
            } = st;
            self.compensated_gravity(rw, support, q0, gravity);
        }
        for (j, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            let hold = st.gravity[c];
            let (x, u) = joint.actuator.equilibrium(q0[c], hold).map_err(|reason| {
                ControlError::Equilibrium {
                    joint: joint.name.clone(),
                    reason,
                }
            })?;
            st.act[j] = x;
            st.command[j] = u;
            st.command_delay[j].fill(u);
            let meas = joint.actuator.measured_torque(&x, q0[c]);
            st.tau_meas[j] = meas;
            st.tau_ref[j] = hold;
            st.reference[j] = q0[c];
            st.velocity_estimate[j] = 0.0;
            st.velocity[j] = self.velocity_filter.clone();
            st.velocity[j].set_rest(quantise(q0[c], joint.joint_encoder_counts_per_rev));
            st.loops[j] = joint.torque_loop.clone();
            if let Some(l) = &mut st.loops[j] {
                // The steady reference is what the outer loop will ask: G_r at the measured pose.
                l.set_steady(meas, u, joint.model_unit_state.as_deref());
            }
        }
        Ok(())
    }

    fn fault_active(&self, t: f64) -> impl Iterator<Item = &Fault> {
        self.faults.iter().filter(move |f| match f {
            Fault::MotorSeizure { at_s, .. } | Fault::ControllerStall { at_s } => t >= *at_s,
        })
    }

    /// One controller sample followed by one period of plant motion.
    pub fn step<S: SetpointSource + ?Sized>(&self, st: &mut SimState, source: &mut S) {
        self.step_logged(st, source, None);
    }

    /// [`Simulator::step`], recording the sample (signals at the sample instant, before the
    /// plant moves) into `log`.
    pub fn step_logged<S: SetpointSource + ?Sized>(
        &self,
        st: &mut SimState,
        source: &mut S,
        log: Option<&mut SimulationLog>,
    ) {
        let t = st.time_s;
        let period = self.period_s;
        for f in self.fault_active(t) {
            match *f {
                Fault::MotorSeizure { joint, .. } => st.seized[joint] = true,
                Fault::ControllerStall { .. } => st.stalled = true,
            }
        }
        // 1. Sensors.
        st.q_meas.copy_from_slice(&st.q);
        let mut finite = st.q.iter().chain(&st.qd).all(|v| v.is_finite());
        for (j, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            st.q_meas[c] = quantise(st.q[c], joint.joint_encoder_counts_per_rev);
            let mut tau = joint.actuator.measured_torque(&st.act[j], st.q[c]);
            if self.torque_noise_nm > 0.0 {
                tau += self.torque_noise_nm * st.rng.gaussian();
            }
            st.tau_meas[j] = tau;
            finite &= tau.is_finite();
        }
        if !st.stalled {
            st.last_heartbeat_s = t;
            for (j, joint) in self.joints.iter().enumerate() {
                st.velocity_estimate[j] = st.velocity[j].step(st.q_meas[joint.coordinate]);
            }
            // 2. Outer loop.
            let use_gravity = self.gravity_compensation && finite;
            if use_gravity {
                let SimState {
                    rw,
                    support,
                    q_meas,
                    gravity,
                    ..
                } = st;
                self.compensated_gravity(rw, support, q_meas, gravity);
            }
            for (j, joint) in self.joints.iter().enumerate() {
                let c = joint.coordinate;
                let sp = source.setpoint(j, t);
                st.reference[j] = sp.position_rad;
                let g = if use_gravity {
                    self.gravity_scale * st.gravity[c]
                } else {
                    0.0
                };
                let feedback = joint.stiffness_nm_per_rad * (sp.position_rad - st.q_meas[c])
                    + joint.damping_nms_per_rad * (sp.velocity_rad_per_s - st.velocity_estimate[j]);
                st.tau_ref[j] = sp.torque_ff_nm
                    + match self.mode {
                        Mode::Impedance => feedback + g,
                        Mode::ZeroImpedance | Mode::Torque => g,
                    };
            }
        }
        // 3. Safety.
        if st.trip.is_none() {
            st.trip = self.safety_check(st, t, finite);
        }
        // 4. Inner loop.
        for (j, joint) in self.joints.iter().enumerate() {
            if st.trip.is_some() {
                st.command[j] = 0.0;
            } else if !st.stalled {
                st.command[j] = match &mut st.loops[j] {
                    Some(l) => l.step(st.tau_ref[j], st.tau_meas[j]),
                    None => st.tau_ref[j].clamp(
                        -joint.actuator.command_limit(),
                        joint.actuator.command_limit(),
                    ),
                };
            }
        }
        if let Some(l) = log {
            l.record(st, self);
        }
        // 5. Plant.
        if !st.frozen {
            for _ in 0..self.n_mb {
                if let Err(e) = self.plant_advance(st) {
                    st.frozen = true;
                    if st.trip.is_none() {
                        st.trip = Some(SafetyTrip {
                            time_s: t,
                            joint: None,
                            cause: TripCause::NumericalFailure {
                                message: e.to_string(),
                            },
                        });
                    }
                    break;
                }
            }
        }
        st.tick += 1;
        st.time_s = st.tick as f64 * period;
    }

    fn safety_check(&self, st: &mut SimState, t: f64, finite: bool) -> Option<SafetyTrip> {
        if !finite {
            return Some(SafetyTrip {
                time_s: t,
                joint: None,
                cause: TripCause::NumericalFailure {
                    message: "a measurement is not finite (the simulation diverged)".into(),
                },
            });
        }
        let silent = t - st.last_heartbeat_s;
        if silent > self.watchdog_timeout_s {
            return Some(SafetyTrip {
                time_s: t,
                joint: None,
                cause: TripCause::Watchdog {
                    silent_s: silent,
                    timeout_s: self.watchdog_timeout_s,
                },
            });
        }
        for (j, joint) in self.joints.iter().enumerate() {
            let cause = joint.safety.check(
                st.q_meas[joint.coordinate],
                st.velocity_estimate[j],
                st.tau_meas[j],
                st.tau_ref[j],
                self.period_s,
                &mut st.jam_timer[j],
            );
            if let Some(cause) = cause {
                return Some(SafetyTrip {
                    time_s: t,
                    joint: Some(joint.name.clone()),
                    cause,
                });
            }
        }
        None
    }

    /// The torques the actuators must supply against gravity at q: G_r(q) − G_s(q) (the
    /// weight support's relief G_s, if any), into `g`.
    fn compensated_gravity(
        &self,
        rw: &mut ReducedWorkspace,
        support: &mut Option<(ReducedWorkspace, Vec<f64>)>,
        q: &[f64],
        g: &mut [f64],
    ) {
        self.reduction.gravity(&self.model, rw, q, g);
        if let (Some(model), Some((ws, gs))) = (&self.support_model, support) {
            self.reduction.gravity(model, ws, q, gs);
            for (a, b) in g.iter_mut().zip(gs.iter()) {
                *a -= b;
            }
        }
    }

    /// Generalised forces at a stage: actuators + passive damping + weight support, into `tau`.
    #[inline]
    fn stage_torques(
        &self,
        act: &[ActuatorState],
        q: &[f64],
        qd: &[f64],
        support: &mut Option<(ReducedWorkspace, Vec<f64>)>,
        tau: &mut [f64],
    ) {
        for (k, t) in tau.iter_mut().enumerate() {
            *t = -self.passive_damping[k] * qd[k];
        }
        if let (Some(model), Some((ws, gs))) = (&self.support_model, support) {
            self.reduction.gravity(model, ws, q, gs);
            for (t, g) in tau.iter_mut().zip(gs.iter()) {
                *t += g;
            }
        }
        for (j, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            tau[c] += joint.actuator.joint_torque(&act[j], q[c], qd[c]);
        }
    }

    /// Advances the plant by one controller sample: a whole multibody step (span 1), or the
    /// k-th of the `span` samples one step covers (before the last, the state holds the
    /// joints' path p at s = (k + 1)T_c, which the next sample's sensors read).
    fn plant_advance(&self, st: &mut SimState) -> Result<(), crate::dynamics::DynamicsError> {
        let h = self.multibody_step_s();
        let k = st.phase as usize;
        let per_sample = self.n_sub / self.span;
        if k == 0 {
            self.stage_one(st, h)?;
        }
        self.integrate_actuators(st, h, k * per_sample, (k + 1) * per_sample);
        if k + 1 == self.span {
            st.phase = 0;
            return self.finish_step(st, h);
        }
        let t = (k + 1) as f64 * self.period_s;
        let rk = &st.rk;
        for c in 0..st.q.len() {
            let (p, pd, _) = rk.base_path(c, t);
            st.q[c] = p + rk.e[c];
            st.qd[c] = pd + rk.ed[c];
        }
        st.phase += 1;
        Ok(())
    }

    /// The start of a multibody step: q̈_n with the actuator states at t_n (RK4 stage 1),
    /// M_r⁻¹(q_n), the actuators' torques τ_n and the path's jerk.
    fn stage_one(&self, st: &mut SimState, h: f64) -> Result<(), crate::dynamics::DynamicsError> {
        let SimState {
            q,
            qd,
            act,
            rw,
            rk,
            support,
            ..
        } = st;
        let m = q.len();
        rk.q0.copy_from_slice(q);
        rk.qd0.copy_from_slice(qd);
        self.stage_torques(act, q, qd, support, &mut rk.tau);
        self.reduction
            .forward_dynamics(&self.model, rw, q, qd, &rk.tau, &mut rk.a[0])?;
        for k in 0..m {
            rk.dtau.fill(0.0);
            rk.dtau[k] = 1.0;
            self.reduction.solve_mass(rw, &mut rk.dtau);
            for i in 0..m {
                rk.minv[i * m + k] = rk.dtau[i];
            }
        }
        rk.dtau.fill(0.0);
        for (j, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            rk.tau0[j] = joint.actuator.joint_torque(&act[j], q[c], qd[c]);
            rk.dtau[c] += rk.tau0[j];
        }
        // The slow acceleration (all but the actuators' share) and its rate from the last step.
        let Rk4Buffers {
            minv,
            dtau,
            a,
            a_slow,
            jerk,
            slow_valid,
            ..
        } = rk;
        for i in 0..m {
            let actuators: f64 = (0..m).map(|k| minv[i * m + k] * dtau[k]).sum();
            let slow = a[0][i] - actuators;
            jerk[i] = if *slow_valid {
                (slow - a_slow[i]) / h
            } else {
                0.0
            };
            a_slow[i] = slow;
        }
        *slow_valid = true;
        rk.e.fill(0.0);
        rk.ed.fill(0.0);
        rk.dtau.fill(0.0);
        Ok(())
    }

    /// Actuator sub-steps `from..to` of a multibody step of length `h`, by RK4 on the
    /// actuator states together with the joints' deviation e from the base path,
    /// ë = M_r⁻¹(q_n)·Δτ, Δτ the change of the actuators' and the passive damping's torques
    /// since the step's start. Records the states and the path p = base + e (p, ṗ, p̈) at
    /// h/2 and h.
    fn integrate_actuators(&self, st: &mut SimState, h: f64, from: usize, to: usize) {
        let SimState {
            act,
            command,
            command_delay,
            seized,
            rk,
            ..
        } = st;
        let m = rk.e.len();
        let hs = h / self.n_sub as f64;
        for s in from..to {
            let s0 = s as f64 * hs;
            let s1 = s0 + hs;
            for (j, joint) in self.joints.iter().enumerate() {
                rk.u[j] = command_delay[j].push(command[j]);
                let c = joint.coordinate;
                let at = |t: f64| {
                    let (q, qd, _) = rk.base_path(c, t);
                    (q, qd)
                };
                rk.base[j] = [at(s0), at(s0 + 0.5 * hs), at(s1)];
            }
            let Rk4Buffers {
                e,
                ed,
                minv,
                tau0,
                u,
                base,
                kx,
                ke,
                ked,
                sub_e,
                sub_ed,
                dtau,
                ..
            } = &mut *rk;
            for stage in 0..4usize {
                let (f, at) = match stage {
                    0 => (0.0, 0),
                    1 | 2 => (0.5 * hs, 1),
                    _ => (hs, 2),
                };
                let prev = stage.saturating_sub(1);
                for k in 0..m {
                    sub_e[k] = e[k] + f * ke[prev][k];
                    sub_ed[k] = ed[k] + f * ked[prev][k];
                    dtau[k] = -self.passive_damping[k] * sub_ed[k];
                }
                let (done, todo) = kx.split_at_mut(stage);
                let kout = &mut todo[0];
                for (j, joint) in self.joints.iter().enumerate() {
                    let c = joint.coordinate;
                    let mut y = act[j];
                    if let Some(kprev) = done.last() {
                        for (yi, ki) in y.iter_mut().zip(&kprev[j]) {
                            *yi += f * ki;
                        }
                    }
                    let (qb, qdb) = base[j][at];
                    let (qj, qdj) = (qb + sub_e[c], qdb + sub_ed[c]);
                    let actuator = &joint.actuator;
                    dtau[c] += actuator.joint_torque(&y, qj, qdj) - tau0[j];
                    kout[j] = actuator.derivative(&y, u[j], qj, qdj, seized[j]);
                }
                for (i, row) in minv.chunks_exact(m).enumerate() {
                    ked[stage][i] = row.iter().zip(dtau.iter()).map(|(a, b)| a * b).sum();
                    ke[stage][i] = sub_ed[i];
                }
            }
            for (j, joint) in self.joints.iter().enumerate() {
                let x = &mut act[j];
                for (i, xi) in x.iter_mut().enumerate() {
                    *xi +=
                        hs / 6.0 * (kx[0][j][i] + 2.0 * (kx[1][j][i] + kx[2][j][i]) + kx[3][j][i]);
                }
                if seized[j] {
                    x[4] = 0.0;
                }
                joint.actuator.project(x);
            }
            for k in 0..m {
                e[k] += hs / 6.0 * (ke[0][k] + 2.0 * (ke[1][k] + ke[2][k]) + ke[3][k]);
                ed[k] += hs / 6.0 * (ked[0][k] + 2.0 * (ked[1][k] + ked[2][k]) + ked[3][k]);
            }
            let end = s + 1 == self.n_sub;
            if end || 2 * (s + 1) == self.n_sub {
                self.record_path(act, rk, s1, end);
            }
        }
    }

    /// Stores the actuator states and the path p, ṗ, p̈ at time `t` of the step (h/2, or h if
    /// `end`).
    fn record_path(&self, act: &[ActuatorState], rk: &mut Rk4Buffers, t: f64, end: bool) {
        let m = rk.e.len();
        if end {
            rk.end.copy_from_slice(act);
        } else {
            rk.mid.copy_from_slice(act);
        }
        for k in 0..m {
            let (p, pd, pdd) = rk.base_path(k, t);
            let values = [p + rk.e[k], pd + rk.ed[k], pdd];
            let path = if end {
                &mut rk.path_end
            } else {
                &mut rk.path_mid
            };
            for (row, v) in path.iter_mut().zip(values) {
                row[k] = v;
            }
            rk.dtau[k] = -self.passive_damping[k] * rk.ed[k];
        }
        let path = if end {
            &mut rk.path_end
        } else {
            &mut rk.path_mid
        };
        for (j, joint) in self.joints.iter().enumerate() {
            let c = joint.coordinate;
            rk.dtau[c] += joint.actuator.joint_torque(&act[j], path[0][c], path[1][c]) - rk.tau0[j];
        }
        for (i, row) in rk.minv.chunks_exact(m).enumerate() {
            path[2][i] += row
                .iter()
                .zip(rk.dtau.iter())
                .map(|(a, b)| a * b)
                .sum::<f64>();
        }
    }

    /// RK4 stages 2–4 on the residual r = q − p (r̈ = q̈(p + r) − p̈, r(0) = ṙ(0) = 0; stage 1's
    /// r̈ is 0 since p̈(0) = q̈_n) and q, q̇ = p + r, ṗ + ṙ at the step's end.
    fn finish_step(&self, st: &mut SimState, h: f64) -> Result<(), crate::dynamics::DynamicsError> {
        let m = st.q.len();
        let SimState {
            q,
            qd,
            rw,
            rk,
            support,
            ..
        } = st;
        for stage in 1..4 {
            let (path, states) = if stage == 3 {
                (&rk.path_end, &rk.end)
            } else {
                (&rk.path_mid, &rk.mid)
            };
            for (k, (q, qd)) in rk.q.iter_mut().zip(rk.qd.iter_mut()).enumerate() {
                // r, ṙ of the stage: (0, 0), (0, h/2 r̈₂), (h²/2 r̈₂, h r̈₃).
                let (r, rd) = match stage {
                    1 => (0.0, 0.0),
                    2 => (0.0, 0.5 * h * rk.a[1][k]),
                    _ => (0.5 * h * h * rk.a[1][k], h * rk.a[2][k]),
                };
                *q = path[0][k] + r;
                *qd = path[1][k] + rd;
            }
            self.stage_torques(states, &rk.q, &rk.qd, support, &mut rk.tau);
            let (_, rest) = rk.a.split_at_mut(stage);
            // Stage 3 is at stage 2's angles (r = 0 in both): M_r and its factor are kept.
            let dynamics = if stage == 2 {
                StateReduction::forward_dynamics_at_last_q
            } else {
                StateReduction::forward_dynamics
            };
            dynamics(
                &self.reduction,
                &self.model,
                rw,
                &rk.q,
                &rk.qd,
                &rk.tau,
                &mut rest[0],
            )?;
            for k in 0..m {
                rest[0][k] -= path[2][k];
            }
        }
        for k in 0..m {
            q[k] = rk.path_end[0][k] + h * h / 6.0 * (rk.a[1][k] + rk.a[2][k]);
            qd[k] =
                rk.path_end[1][k] + h / 6.0 * (2.0 * rk.a[1][k] + 2.0 * rk.a[2][k] + rk.a[3][k]);
        }
        Ok(())
    }

    /// Actuator RK4 sub-steps per controller sample, summed over the joints.
    pub fn work_per_sample(&self) -> f64 {
        (self.n_mb * self.n_sub) as f64 / self.span as f64 * self.joints.len().max(1) as f64
    }

    /// Checks that a run of `duration_s` stays within [`MAX_RUN_SAMPLES`] and
    /// [`MAX_RUN_WORK`]; `what` names the input that set the duration.
    pub fn check_run(&self, duration_s: f64, what: &str) -> Result<(), ControlError> {
        let samples = duration_s * self.rate_hz;
        let work = samples * self.work_per_sample();
        if !(samples.is_finite() && samples <= MAX_RUN_SAMPLES && work <= MAX_RUN_WORK) {
            return Err(ControlError::invalid(
                what,
                format!(
                    "{duration_s:e} s at control.rate_Hz = {} Hz: {samples:e} samples × {:.0} actuator sub-steps",
                    self.rate_hz,
                    self.work_per_sample()
                ),
                format!(
                    "at most {MAX_RUN_SAMPLES:e} samples and {MAX_RUN_WORK:e} actuator sub-steps per run: shorten the run, lower the rate or soften the stiffest mode"
                ),
            ));
        }
        Ok(())
    }

    /// Runs `duration_s` from the current state, recording into `log` (if any).
    pub fn run<S: SetpointSource + ?Sized>(
        &self,
        st: &mut SimState,
        source: &mut S,
        duration_s: f64,
        mut log: Option<&mut SimulationLog>,
    ) -> RunOutcome {
        let samples = (duration_s.max(0.0) * self.rate_hz).round() as u64;
        let start = st.tick;
        for _ in 0..samples {
            self.step_logged(st, source, log.as_deref_mut());
        }
        RunOutcome {
            samples: st.tick - start,
            trip: st.trip.clone(),
        }
    }

    /// Kinetic and potential energy of the multibody part (J).
    pub fn multibody_energy(&self, st: &mut SimState) -> (f64, f64) {
        let SimState { q, qd, rw, .. } = st;
        self.reduction.energy(&self.model, rw, q, qd)
    }

    /// G_r at the pose q (N·m), per independent coordinate: the gravity load of the
    /// exoskeleton and limb, before the weight support's relief.
    pub fn gravity_at(&self, st: &mut SimState, q: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.reduction.reduced_dof()];
        self.reduction.gravity(&self.model, &mut st.rw, q, &mut g);
        g
    }

    /// G_r − G_s at the pose q (N·m): what the actuators hold with the weight support.
    pub fn actuator_gravity_at(&self, st: &mut SimState, q: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.reduction.reduced_dof()];
        let SimState { rw, support, .. } = st;
        self.compensated_gravity(rw, support, q, &mut g);
        g
    }

    /// The same simulator without its weight support (for the comparison of motor torques).
    pub fn without_support(&self) -> Simulator {
        let mut s = self.clone();
        s.support_model = None;
        s
    }

    /// Whether a weight support acts on a moving body.
    pub fn has_support(&self) -> bool {
        self.support_model.is_some()
    }
}
