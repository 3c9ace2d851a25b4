//! Plant models of one actuated joint.
//!
//! **Series-elastic actuator** (Pratt & Williamson 1995; Otten et al. 2015 §II-E): a motor side
//! of inertia J_m and viscous damping b_m, joined to the joint by a torsion spring of stiffness
//! k (and optional damping c). The torque on the joint and the measured torque are
//!
//! τ_joint = k(θ − q) + c(θ̇ − q̇),  τ_meas = k · quantise(θ − q)
//!
//! where quantise rounds the spring deflection to the deflection encoder's resolution
//! 2π/counts (the LIMPACT's AEDA-3300: 80 000 counts per revolution, 2 mN·m per count at
//! 175 N·m/rad). The motor side is driven by
//!
//! - a **hydraulic rotary (vane) motor** through a servo valve (Merritt, *Hydraulic Control
//!   Systems*, 1967, §5.2; Jelali & Kroll, *Hydraulic Servo-systems*, 2003, §3): spool x_v
//!   (normalised to ±1) follows the command as a second-order system of bandwidth ω_v and
//!   damping ζ_v, ẍ_v = ω_v²(u/U_fs − x_v) − 2ζ_vω_v ẋ_v, saturating at the spool end stops
//!   (|u| ≤ U_fs, |x_v| ≤ 1); the load flow through a critically centred four-way valve is
//!   Q = Q_r x_v √((p_s − sgn(x_v) p)/p_s) (or, linearised, Q = Q_r x_v); the load pressure
//!   obeys the compressibility equation V/(4β) ṗ = Q − D θ̇ − C_L p, limited to |p| ≤ p_max by
//!   the relief valves; the motor torque is D p. J_m θ̈ = D p − b_m θ̇ − τ_f − τ_joint.
//! - an **electric motor through a gearbox**: the motor torque at the output τ_m follows the
//!   command through a first-order current loop, τ̇_m = ω_c(sat(u) − τ_m), saturated at
//!   k_t i_max N η (the current limit); the reflected inertia is J_m = J_rotor N²; friction
//!   b θ̇ + F_c tanh(θ̇/ω_s) (Coulomb friction smoothed over ω_s).
//!
//! **Stiff drive**: the same electric motor and gearbox without a spring. Its reflected inertia
//! becomes armature of the joint (added to M(q)ᵢᵢ), τ_joint = τ_m − bq̇ − F_c tanh(q̇/ω_s), and
//! the "measured" torque is the current-based estimate τ_m (there is no torque sensor).
//!
//! A **transport delay** t_d (the LIMPACT's 12 ms of hydraulic hoses, or a bus delay) is
//! lumped at the actuator input: the valve or current loop sees u(t − t_d), as in Fig. 9 of
//! Otten et al., where the delay is part of P_mot.
//!
//! State vector (5 entries, unused ones stay 0):
//! hydraulic [x_v, ẋ_v, p, θ, θ̇]; electric SEA [τ_m, 0, 0, θ, θ̇]; stiff [τ_m, 0, 0, 0, 0].

use super::lti::ContinuousSs;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Number of state entries of every actuator.
pub const STATE_LEN: usize = 5;
/// An actuator's state vector (module docs: which entries each drive uses).
pub type ActuatorState = [f64; STATE_LEN];

/// The torsion spring of a series-elastic actuator.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Spring stiffness k (N·m/rad).
    pub stiffness_nm_per_rad: f64,
    /// Spring damping c (N·m·s/rad).
    pub damping_nms_per_rad: f64,
    /// Deflection encoder counts per revolution; 0 = ideal (no quantisation).
    pub encoder_counts_per_rev: f64,
}

impl Spring {
    /// Rounds a deflection to the encoder resolution 2π/counts.
    #[inline]
    pub fn quantise(&self, deflection: f64) -> f64 {
        quantise(deflection, self.encoder_counts_per_rev)
    }
}

/// Rounds an angle to the resolution 2π/counts (counts = 0: unchanged).
#[inline]
pub fn quantise(angle: f64, counts_per_rev: f64) -> f64 {
    if counts_per_rev > 0.0 {
        let step = 2.0 * PI / counts_per_rev;
        (angle / step).round() * step
    } else {
        angle
    }
}

/// Flow characteristic of the servo valve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orifice {
    /// Q = Q_r x_v √((p_s − sgn(x_v) p)/p_s) (turbulent orifice flow).
    SquareRoot,
    /// Q = Q_r x_v (the linearisation about p = 0).
    Linear,
}

/// Load flow over the rated flow, Q/Q_r, of a valve at metering opening o (−1…1) feeding the
/// motor through lines with a turbulent pressure loss, p̄ = p/p_s the load pressure and
/// λ = Δp_r/p_s the lines' loss at rated flow over the supply pressure.
///
/// Square-root orifice (Merritt 1967 §5.2) with the loss in series: Q = Q_r o √((p_s −
/// sgn(o)(p + Δp_r Q²/Q_r²))/p_s), solved for Q:
/// Q/Q_r = o √((1 − sgn(o) p̄)/(1 + λ o²)) (0 when p̄ reaches the supply side).
/// Linear orifice: Q/Q_r = o/√(1 + λ o²), the same loss about p = 0. The loss leaves the
/// small-signal gain at null unchanged and limits the flow gradually: at full opening the flow
/// is Q_r/√(1 + λ) — the hoses' resistance, not the valve, sets the largest torque rates.
#[inline(always)]
pub fn flow_fraction(orifice: Orifice, opening: f64, p_over_supply: f64, line_loss: f64) -> f64 {
    // One square root: o √(drop/(1 + λo²)); without a loss (λ = 0) the divisor is exactly 1.
    let loss = 1.0 + line_loss * opening * opening;
    match orifice {
        Orifice::Linear => opening / loss.sqrt(),
        Orifice::SquareRoot => {
            let drop = (1.0 - opening.signum() * p_over_supply).max(0.0);
            opening * (drop / loss).sqrt()
        }
    }
}

/// Hydraulic rotary motor with servo valve.
#[derive(Clone, Debug, PartialEq)]
pub struct Hydraulic {
    /// Valve bandwidth ω_v/2π (Hz).
    pub valve_bandwidth_hz: f64,
    /// Valve damping ratio ζ_v.
    pub valve_damping_ratio: f64,
    /// Command at full spool opening U_fs (V).
    pub command_full_scale_v: f64,
    /// Load flow at full opening and zero load Q_r (m³/s).
    pub rated_flow_m3_per_s: f64,
    /// Spool overlap δ as a fraction of the stroke: no flow while |x_v| ≤ δ (a deadband).
    pub overlap: f64,
    /// Flow characteristic.
    pub orifice: Orifice,
    /// Supply pressure p_s (Pa).
    pub supply_pressure_pa: f64,
    /// Relief setting p_max ≤ p_s (Pa).
    pub max_pressure_pa: f64,
    /// Volumetric displacement D (m³/rad): torque = D·p.
    pub displacement_m3_per_rad: f64,
    /// Effective bulk modulus β (Pa), hoses included.
    pub bulk_modulus_pa: f64,
    /// Total volume of both chambers and lines V_t (m³).
    pub volume_m3: f64,
    /// Cross-port leakage coefficient C_L (m³/s/Pa).
    pub leakage_m3_per_s_per_pa: f64,
    /// Pressure lost in the lines between valve and motor at the rated flow, Δp_r (Pa): the
    /// hoses' turbulent resistance, Δp_line = Δp_r (Q/Q_r)² ([`flow_fraction`]).
    pub line_pressure_drop_pa: f64,
}

impl Hydraulic {
    /// Metering opening of an overlapped spool, sgn(x_v)·max(|x_v| − δ, 0)/(1 − δ): zero in
    /// the overlap, full at the end stop (Merritt 1967 §5.4, overlapped "closed-centre" valve).
    #[inline]
    pub fn opening(&self, xv: f64) -> f64 {
        if self.overlap > 0.0 {
            xv.signum() * (xv.abs() - self.overlap).max(0.0) / (1.0 - self.overlap)
        } else {
            xv
        }
    }

    /// The spool position of a metering opening (the inverse of [`Hydraulic::opening`] outside
    /// the overlap).
    pub fn spool_for_opening(&self, opening: f64) -> f64 {
        if opening == 0.0 {
            0.0
        } else {
            opening.signum() * (self.overlap + opening.abs() * (1.0 - self.overlap))
        }
    }

    /// Hydraulic stiffness of the blocked motor 4βD²/V (N·m/rad).
    pub fn hydraulic_stiffness_nm_per_rad(&self) -> f64 {
        4.0 * self.bulk_modulus_pa * self.displacement_m3_per_rad.powi(2) / self.volume_m3
    }

    /// Load flow over the rated flow, Q/Q_r, at metering opening `opening` and load pressure `p`
    /// ([`flow_fraction`] with this valve's constants).
    pub fn flow_fraction(&self, opening: f64, p: f64) -> f64 {
        flow_fraction(
            self.orifice,
            opening,
            p / self.supply_pressure_pa,
            self.line_pressure_drop_pa / self.supply_pressure_pa,
        )
    }

    /// Peak motor torque D·p_max (N·m).
    pub fn max_torque_nm(&self) -> f64 {
        self.displacement_m3_per_rad * self.max_pressure_pa
    }
}

/// Electric motor and gearbox, parameters referred to the output shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct Electric {
    /// J_rotor N² (+ gearbox input inertia N²) (kg·m²).
    pub reflected_inertia_kgm2: f64,
    /// Output torque limit k_t i_max N η (N·m).
    pub torque_limit_nm: f64,
    /// Current-loop bandwidth ω_c/2π (Hz).
    pub current_loop_bandwidth_hz: f64,
    /// Viscous friction b at the output (N·m·s/rad).
    pub viscous_friction_nms_per_rad: f64,
    /// Coulomb friction F_c at the output (N·m).
    pub coulomb_friction_nm: f64,
    /// ω_s of F_c tanh(ω/ω_s) (rad/s).
    pub friction_smoothing_rad_per_s: f64,
}

impl Electric {
    #[inline]
    fn friction(&self, velocity: f64) -> f64 {
        self.viscous_friction_nms_per_rad * velocity
            + self.coulomb_friction_nm * (velocity / self.friction_smoothing_rad_per_s).tanh()
    }

    /// Largest slope of the friction torque d τ_f / d ω (N·m·s/rad).
    pub fn friction_slope(&self) -> f64 {
        self.viscous_friction_nms_per_rad
            + self.coulomb_friction_nm / self.friction_smoothing_rad_per_s
    }
}

/// What drives the joint.
#[derive(Clone, Debug, PartialEq)]
pub enum Drive {
    /// Series-elastic actuator with a hydraulic motor side.
    SeaHydraulic {
        /// The spring to the joint.
        spring: Spring,
        /// Motor inertia J_m (kg·m²).
        motor_inertia_kgm2: f64,
        /// Motor viscous damping b_m (N·m·s/rad).
        motor_damping_nms_per_rad: f64,
        /// Servo valve and motor.
        hydraulic: Hydraulic,
    },
    /// Series-elastic actuator with an electric motor and gearbox on the motor side.
    SeaElectric {
        /// The spring to the joint.
        spring: Spring,
        /// Motor and gearbox.
        electric: Electric,
    },
    /// Electric motor and gearbox directly on the joint.
    Stiff {
        /// Motor and gearbox.
        electric: Electric,
    },
}

/// One actuator: its drive and its input dead time. Built by [`Actuator::new`], which
/// precomputes the constants of [`Actuator::derivative`].
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// The drive (the constants of [`Actuator::derivative`] are computed from it in
    /// [`Actuator::new`]).
    pub drive: Drive,
    /// Transport delay t_d of the command (s).
    pub delay_s: f64,
    c: Coefficients,
}

/// Constants of the state equations, computed once.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
struct Coefficients {
    /// ω_v² or ω_c (current loop).
    w2: f64,
    /// 2ζ_v ω_v.
    two_zeta_w: f64,
    /// 1/U_fs.
    inv_full_scale: f64,
    /// 4β/V.
    kp: f64,
    /// 1/p_s.
    inv_supply: f64,
    /// Δp_r/p_s (the lines' loss, [`flow_fraction`]).
    line_loss: f64,
    /// 1/J_m.
    inv_inertia: f64,
    /// 1/ω_s.
    inv_smoothing: f64,
    /// Hydraulic: 4βQ_r/V, 4βD/V, 4βC_L/V (ṗ = kq·Q/Q_r − kd θ̇ − kl p), 1/(1 − δ).
    kq: f64,
    kd: f64,
    kl: f64,
    inv_open_span: f64,
    /// Spring and motor side over J_m: k/J_m, c/J_m, D/J_m, (b_m + c)/J_m.
    k_j: f64,
    c_j: f64,
    d_j: f64,
    b_j: f64,
}

impl Actuator {
    /// Precomputes the constants of `drive`; the values are not checked here ([`super::config`]
    /// validates them).
    pub fn new(drive: Drive, delay_s: f64) -> Self {
        let mut c = Coefficients::default();
        match &drive {
            Drive::SeaHydraulic {
                spring,
                motor_inertia_kgm2,
                motor_damping_nms_per_rad,
                hydraulic: h,
            } => {
                let wv = 2.0 * PI * h.valve_bandwidth_hz;
                c.w2 = wv * wv;
                c.two_zeta_w = 2.0 * h.valve_damping_ratio * wv;
                c.inv_full_scale = 1.0 / h.command_full_scale_v;
                c.kp = 4.0 * h.bulk_modulus_pa / h.volume_m3;
                c.inv_supply = 1.0 / h.supply_pressure_pa;
                c.line_loss = h.line_pressure_drop_pa / h.supply_pressure_pa;
                c.inv_inertia = 1.0 / motor_inertia_kgm2;
                c.kq = c.kp * h.rated_flow_m3_per_s;
                c.kd = c.kp * h.displacement_m3_per_rad;
                c.kl = c.kp * h.leakage_m3_per_s_per_pa;
                c.inv_open_span = 1.0 / (1.0 - h.overlap);
                c.k_j = spring.stiffness_nm_per_rad * c.inv_inertia;
                c.c_j = spring.damping_nms_per_rad * c.inv_inertia;
                c.d_j = h.displacement_m3_per_rad * c.inv_inertia;
                c.b_j = (motor_damping_nms_per_rad + spring.damping_nms_per_rad) * c.inv_inertia;
            }
            Drive::SeaElectric { electric: e, .. } | Drive::Stiff { electric: e } => {
                c.w2 = 2.0 * PI * e.current_loop_bandwidth_hz;
                c.inv_inertia = 1.0 / e.reflected_inertia_kgm2;
                c.inv_smoothing = 1.0 / e.friction_smoothing_rad_per_s;
            }
        }
        Self { drive, delay_s, c }
    }

    /// The spring, if the drive is series-elastic.
    pub fn spring(&self) -> Option<&Spring> {
        match &self.drive {
            Drive::SeaHydraulic { spring, .. } | Drive::SeaElectric { spring, .. } => Some(spring),
            Drive::Stiff { .. } => None,
        }
    }

    /// Whether it has a torque sensor (a spring) and hence a closed torque loop.
    pub fn is_series_elastic(&self) -> bool {
        self.spring().is_some()
    }

    /// Inertia this actuator adds to the joint's diagonal of M (kg·m²): the reflected inertia
    /// of a stiff drive; nothing for a SEA (its motor side is behind the spring).
    pub fn joint_armature_kgm2(&self) -> f64 {
        match &self.drive {
            Drive::Stiff { electric } => electric.reflected_inertia_kgm2,
            _ => 0.0,
        }
    }

    /// Command limits (V for the valve, N·m for an electric motor).
    pub fn command_limit(&self) -> f64 {
        match &self.drive {
            Drive::SeaHydraulic { hydraulic, .. } => hydraulic.command_full_scale_v,
            Drive::SeaElectric { electric, .. } | Drive::Stiff { electric } => {
                electric.torque_limit_nm
            }
        }
    }

    /// Unit of the command, for reports.
    pub fn command_unit(&self) -> &'static str {
        match &self.drive {
            Drive::SeaHydraulic { .. } => "V",
            _ => "Nm",
        }
    }

    /// The torque the actuator applies to the joint at joint angle q and velocity q̇.
    #[inline]
    pub fn joint_torque(&self, x: &ActuatorState, q: f64, qd: f64) -> f64 {
        match &self.drive {
            Drive::SeaHydraulic { spring, .. } | Drive::SeaElectric { spring, .. } => {
                spring.stiffness_nm_per_rad * (x[3] - q) + spring.damping_nms_per_rad * (x[4] - qd)
            }
            Drive::Stiff { electric } => x[0] - electric.friction(qd),
        }
    }

    /// The torque sensor reading: k × quantised deflection, or the motor-torque estimate of a
    /// stiff drive.
    #[inline]
    pub fn measured_torque(&self, x: &ActuatorState, q: f64) -> f64 {
        match &self.drive {
            Drive::SeaHydraulic { spring, .. } | Drive::SeaElectric { spring, .. } => {
                spring.stiffness_nm_per_rad * spring.quantise(x[3] - q)
            }
            Drive::Stiff { .. } => x[0],
        }
    }

    /// ẋ at joint angle q, velocity q̇ and (delayed) command u. `seized` locks the motor side
    /// (a fault injected by the simulator).
    #[inline(always)]
    pub fn derivative(
        &self,
        x: &ActuatorState,
        u: f64,
        q: f64,
        qd: f64,
        seized: bool,
    ) -> ActuatorState {
        let c = &self.c;
        match &self.drive {
            Drive::SeaHydraulic { hydraulic: h, .. } => {
                self.hydraulic_derivative(h, x, u, q, qd, seized)
            }
            Drive::SeaElectric {
                spring,
                electric: e,
            } => {
                let cmd = u.clamp(-e.torque_limit_nm, e.torque_limit_nm);
                let (tm, theta, omega) = (x[0], x[3], x[4]);
                let spring_torque = spring.stiffness_nm_per_rad * (theta - q)
                    + spring.damping_nms_per_rad * (omega - qd);
                let friction = e.viscous_friction_nms_per_rad * omega
                    + e.coulomb_friction_nm * (omega * c.inv_smoothing).tanh();
                let accel = (tm - friction - spring_torque) * c.inv_inertia;
                if seized {
                    [c.w2 * (cmd - tm), 0.0, 0.0, 0.0, 0.0]
                } else {
                    [c.w2 * (cmd - tm), 0.0, 0.0, omega, accel]
                }
            }
            Drive::Stiff { electric: e } => {
                let cmd = if seized {
                    0.0
                } else {
                    u.clamp(-e.torque_limit_nm, e.torque_limit_nm)
                };
                [c.w2 * (cmd - x[0]), 0.0, 0.0, 0.0, 0.0]
            }
        }
    }

    /// [`Actuator::derivative`] of the hydraulic SEA.
    #[inline(always)]
    fn hydraulic_derivative(
        &self,
        h: &Hydraulic,
        x: &ActuatorState,
        u: f64,
        q: f64,
        qd: f64,
        seized: bool,
    ) -> ActuatorState {
        let c = &self.c;
        let un = (u * c.inv_full_scale).clamp(-1.0, 1.0);
        let (xv, vv, p, theta, omega) = (x[0], x[1], x[2], x[3], x[4]);
        let mut av = c.w2 * (un - xv) - c.two_zeta_w * vv;
        // Spool on its end stop: it cannot move further out.
        let mut vv_eff = vv;
        if (xv >= 1.0 && vv >= 0.0) || (xv <= -1.0 && vv <= 0.0) {
            vv_eff = 0.0;
            if (xv >= 1.0 && av > 0.0) || (xv <= -1.0 && av < 0.0) {
                av = 0.0;
            }
        }
        // Metering opening (Hydraulic::opening) and Q/Q_r.
        let open = if h.overlap > 0.0 {
            (xv.abs() - h.overlap).max(0.0) * c.inv_open_span
        } else {
            xv.abs()
        };
        let open = open.copysign(xv);
        let flow = flow_fraction(h.orifice, open, p * c.inv_supply, c.line_loss);
        let omega = if seized { 0.0 } else { omega };
        let mut pd = c.kq * flow - c.kd * omega - c.kl * p;
        if (p >= h.max_pressure_pa && pd > 0.0) || (p <= -h.max_pressure_pa && pd < 0.0) {
            pd = 0.0;
        }
        // (D p − b_m θ̇ − k(θ − q) − c(θ̇ − q̇))/J_m.
        let accel = c.d_j * p - c.b_j * omega - c.k_j * (theta - q) + c.c_j * qd;
        if seized {
            [vv_eff, av, pd, 0.0, 0.0]
        } else {
            [vv_eff, av, pd, omega, accel]
        }
    }

    /// Keeps the state inside its physical bounds after an integration step (spool end stops,
    /// relief pressure).
    #[inline]
    pub fn project(&self, x: &mut ActuatorState) {
        if let Drive::SeaHydraulic { hydraulic: h, .. } = &self.drive {
            if x[0] > 1.0 {
                x[0] = 1.0;
                x[1] = x[1].min(0.0);
            } else if x[0] < -1.0 {
                x[0] = -1.0;
                x[1] = x[1].max(0.0);
            }
            x[2] = x[2].clamp(-h.max_pressure_pa, h.max_pressure_pa);
        }
    }

    /// One RK4 step of length `h` with the command `u` held, the joint following
    /// q(s) = q0 + q̇0 s + ½ a s², q̇(s) = q̇0 + a s over the step (s from 0).
    #[inline]
    pub fn rk4_step(
        &self,
        x: &mut ActuatorState,
        u: f64,
        path: (f64, f64, f64),
        s0: f64,
        h: f64,
        seized: bool,
    ) {
        match &self.drive {
            Drive::SeaHydraulic { hydraulic, .. } => {
                self.rk4_with(x, path, s0, h, seized, |y, q, qd| {
                    self.hydraulic_derivative(hydraulic, y, u, q, qd, seized)
                })
            }
            _ => self.rk4_with(x, path, s0, h, seized, |y, q, qd| {
                self.derivative(y, u, q, qd, seized)
            }),
        }
    }

    /// [`Actuator::rk4_step`] with the derivative `f(x, q, q̇)` (the drive resolved once).
    #[inline(always)]
    fn rk4_with(
        &self,
        x: &mut ActuatorState,
        path: (f64, f64, f64),
        s0: f64,
        h: f64,
        seized: bool,
        f: impl Fn(&ActuatorState, f64, f64) -> ActuatorState,
    ) {
        let (q0, qd0, a) = path;
        let at = |s: f64| (q0 + qd0 * s + 0.5 * a * s * s, qd0 + a * s);
        let add = |x: &ActuatorState, k: &ActuatorState, f: f64| {
            let mut y = *x;
            for i in 0..STATE_LEN {
                y[i] += f * k[i];
            }
            y
        };
        let (q1, v1) = at(s0);
        let (qm, vm) = at(s0 + 0.5 * h);
        let (qe, ve) = at(s0 + h);
        let k1 = f(x, q1, v1);
        let k2 = f(&add(x, &k1, 0.5 * h), qm, vm);
        let k3 = f(&add(x, &k2, 0.5 * h), qm, vm);
        let k4 = f(&add(x, &k3, h), qe, ve);
        for i in 0..STATE_LEN {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if seized {
            x[4] = 0.0;
        }
        self.project(x);
    }

    /// The state at rest holding the joint torque `torque` at angle q, and the steady command
    /// that keeps it there. Err if the actuator cannot hold that torque.
    pub fn equilibrium(&self, q: f64, torque: f64) -> Result<(ActuatorState, f64), String> {
        match &self.drive {
            Drive::SeaHydraulic {
                spring,
                hydraulic: h,
                ..
            } => {
                let p = torque / h.displacement_m3_per_rad;
                if p.abs() > h.max_pressure_pa {
                    return Err(format!(
                        "holding {} N·m needs {p:.4e} Pa, above the relief pressure {:.4e} Pa",
                        crate::number::compact((torque * 1e3).round() / 1e3),
                        h.max_pressure_pa
                    ));
                }
                // Leakage flow C_L p must come through the valve.
                let need = h.leakage_m3_per_s_per_pa * p / h.rated_flow_m3_per_s;
                // flow_fraction(x, p) = x·g(x) = need, solved by the fixed-point iteration
                // x = need/g(x); no flow against the supply pressure: not holdable.
                let mut open = need;
                for _ in 0..50 {
                    if open == 0.0 {
                        break;
                    }
                    let flow = h.flow_fraction(open, p);
                    if flow == 0.0 {
                        open = f64::INFINITY;
                        break;
                    }
                    open = need * open / flow;
                }
                if open.abs() > 1.0 {
                    return Err(format!(
                        "holding {} N·m against the leakage needs more than the valve's rated flow",
                        crate::number::compact((torque * 1e3).round() / 1e3)
                    ));
                }
                let xv = h.spool_for_opening(open);
                let theta = q + torque / spring.stiffness_nm_per_rad;
                Ok(([xv, 0.0, p, theta, 0.0], xv * h.command_full_scale_v))
            }
            Drive::SeaElectric { spring, electric } => {
                if torque.abs() > electric.torque_limit_nm {
                    return Err(format!(
                        "holding {} N·m exceeds the torque limit {} N·m",
                        crate::number::compact((torque * 1e3).round() / 1e3),
                        electric.torque_limit_nm
                    ));
                }
                let theta = q + torque / spring.stiffness_nm_per_rad;
                Ok(([torque, 0.0, 0.0, theta, 0.0], torque))
            }
            Drive::Stiff { electric } => {
                if torque.abs() > electric.torque_limit_nm {
                    return Err(format!(
                        "holding {} N·m exceeds the torque limit {} N·m",
                        crate::number::compact((torque * 1e3).round() / 1e3),
                        electric.torque_limit_nm
                    ));
                }
                Ok(([torque, 0.0, 0.0, 0.0, 0.0], torque))
            }
        }
    }

    /// The linear model from command u to measured torque with the joint blocked (q = q̇ = 0),
    /// without the dead time: the linearised valve (Q = Q_r x_v/(1 − δ), the slope of the open
    /// valve beyond its overlap), no saturation, friction as its viscous part. This is the default estimated plant P̂_mot of the Smith predictor.
    pub fn blocked_linear_model(&self) -> ContinuousSs {
        match &self.drive {
            Drive::SeaHydraulic {
                spring,
                motor_inertia_kgm2: jm,
                motor_damping_nms_per_rad: bm,
                hydraulic: h,
            } => {
                let wv = 2.0 * PI * h.valve_bandwidth_hz;
                let kp = 4.0 * h.bulk_modulus_pa / h.volume_m3;
                let k = spring.stiffness_nm_per_rad;
                let d = h.displacement_m3_per_rad;
                #[rustfmt::skip]
                let a = DMatrix::from_row_slice(5, 5, &[
                    0.0, 1.0, 0.0, 0.0, 0.0,
                    -wv * wv, -2.0 * h.valve_damping_ratio * wv, 0.0, 0.0, 0.0,
                    kp * h.rated_flow_m3_per_s / (1.0 - h.overlap), 0.0, -kp * h.leakage_m3_per_s_per_pa, 0.0, -kp * d,
                    0.0, 0.0, 0.0, 0.0, 1.0,
                    0.0, 0.0, d / jm, -k / jm, -(bm + spring.damping_nms_per_rad) / jm,
                ]);
                let b =
                    DVector::from_vec(vec![0.0, wv * wv / h.command_full_scale_v, 0.0, 0.0, 0.0]);
                let c = DVector::from_vec(vec![0.0, 0.0, 0.0, k, spring.damping_nms_per_rad]);
                ContinuousSs { a, b, c }
            }
            Drive::SeaElectric {
                spring,
                electric: e,
            } => {
                let wc = 2.0 * PI * e.current_loop_bandwidth_hz;
                let j = e.reflected_inertia_kgm2;
                let k = spring.stiffness_nm_per_rad;
                let b = e.viscous_friction_nms_per_rad + spring.damping_nms_per_rad;
                #[rustfmt::skip]
                let a = DMatrix::from_row_slice(3, 3, &[
                    -wc, 0.0, 0.0,
                    0.0, 0.0, 1.0,
                    1.0 / j, -k / j, -b / j,
                ]);
                ContinuousSs {
                    a,
                    b: DVector::from_vec(vec![wc, 0.0, 0.0]),
                    c: DVector::from_vec(vec![0.0, k, spring.damping_nms_per_rad]),
                }
            }
            Drive::Stiff { electric: e } => {
                let wc = 2.0 * PI * e.current_loop_bandwidth_hz;
                ContinuousSs {
                    a: DMatrix::from_element(1, 1, -wc),
                    b: DVector::from_element(1, wc),
                    c: DVector::from_element(1, 1.0),
                }
            }
        }
    }

    /// Fastest mode of the actuator's own dynamics with the joint blocked (rad/s), including
    /// the smoothed Coulomb friction slope: sets the integration sub-step.
    pub fn fastest_mode_rad_per_s(&self) -> f64 {
        let linear = self.blocked_linear_model().fastest_mode_rad_per_s();
        let friction = match &self.drive {
            Drive::SeaElectric { electric, .. } => {
                electric.friction_slope() / electric.reflected_inertia_kgm2
            }
            _ => 0.0,
        };
        linear.max(friction)
    }
}
