//! Tracking metrics in the layout of Otten et al. (2015), Table V, and the gravity-compensation
//! residual (§V-D).
//!
//! For a move m of joint j (a cycloid from t₀ to t₁ = t₀ + ramp period, amplitude h), its
//! window W_m runs from t₀ to the start of the next move of any joint (or the end of the run);
//! e = r − q is the tracking error. Then (paper §V-B, made precise here):
//!
//! - **tracking error** = max over W_m of |e|;
//! - **overshoot** = 100 · max over W_m of sgn(h)(q − q_end)/|h| (%): positive when q passes
//!   the end value, negative when it never reaches it ("a negative overshoot indicates that
//!   the reference value is always higher than the measured value");
//! - **static error** = |mean e| over the last `tail_s` of W_m (the steady value);
//! - **settling time** = time from t₁ until |e − e_static| stays below the band (2 mrad): 0 if
//!   it never leaves the band after t₁ ("no oscillations"), `None` (N.A.) if it is still
//!   outside in the tail ("never less than 2 mrad"); the static error itself does not count;
//! - **coupling error** of joint j from a move of another joint i, in W_m of that move while
//!   j's reference stays constant: max |e_j(t) − e_j(t₀)|; "from joint" is the i that gives the
//!   largest.
//!
//! Per joint, Table V reports the worst over its moves: the largest tracking, static and
//! coupling error, the overshoot of largest magnitude (with its sign) and the longest settling
//! time (N.A. if any move does not settle).

use super::experiment::CycloidSchedule;
use super::sim::{Hold, Mode, SimulationLog, Simulator};
use super::ControlError;
use serde::Serialize;

/// Settings of the metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricSettings {
    /// Settling band (rad); the paper: 2 mrad.
    pub settling_band_rad: f64,
    /// Length of the window at the end of each move window that defines the steady state (s).
    pub tail_s: f64,
}

impl Default for MetricSettings {
    fn default() -> Self {
        Self {
            settling_band_rad: 2e-3,
            tail_s: 0.2,
        }
    }
}

/// Metrics of one move.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MoveMetrics {
    /// Index of the moving joint among the actuated joints.
    pub joint: usize,
    /// Start of the move (s).
    pub start_s: f64,
    /// max |e| over the move's window (rad).
    pub tracking_error_rad: f64,
    /// Overshoot past the end value, signed (% of |h|; negative: never reached).
    pub overshoot_pct: f64,
    /// |mean e| over the last `tail_s` of the window (rad).
    pub static_error_rad: f64,
    /// Time from the end of the ramp until |e − e_static| stays in the band (s); `None` if it never
    /// does.
    pub settling_time_s: Option<f64>,
}

/// Table V row set of one joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointMetrics {
    /// Name of the joint.
    pub joint: String,
    /// Largest tracking error of its moves (rad).
    pub tracking_error_rad: f64,
    /// Overshoot of largest magnitude of its moves, signed (%).
    pub overshoot_pct: f64,
    /// Largest static error of its moves (rad).
    pub static_error_rad: f64,
    /// Longest settling time of its moves (s); `None` if any move does not settle.
    pub settling_time_s: Option<f64>,
    /// Largest coupling error from other joints' moves while its reference is constant (rad);
    /// `None` if there was none.
    pub coupling_error_rad: Option<f64>,
    /// Name of the joint whose move caused the largest coupling error.
    pub coupling_from: Option<String>,
}

/// The per-move and per-joint metrics of a logged run of `schedule`.
pub fn tracking_metrics(
    log: &SimulationLog,
    schedule: &CycloidSchedule,
    settings: MetricSettings,
) -> (Vec<MoveMetrics>, Vec<JointMetrics>) {
    let t = &log.time_s;
    let n_joints = log.joint_names.len();
    let error = |j: usize, k: usize| log.tracking_error_rad(j, k);
    let index_at = |time: f64| t.partition_point(|&x| x < time - 1e-12);
    let moves = &schedule.moves;
    let mut per_move = Vec::with_capacity(moves.len());
    // (coupling error, from joint) per joint.
    let mut coupling: Vec<Option<(f64, usize)>> = vec![None; n_joints];
    for (idx, m) in moves.iter().enumerate() {
        let next = moves[idx + 1..]
            .iter()
            .map(|n| n.start_s)
            .find(|&s| s > m.start_s + 1e-12)
            .unwrap_or(f64::INFINITY);
        let (k0, k1) = (index_at(m.start_s), index_at(next).min(t.len()));
        if k0 >= k1 {
            continue;
        }
        let j = m.joint;
        let q_end = schedule.at(j, m.end_s())[0];
        let sign = m.amplitude_rad.signum();
        let mut tracking: f64 = 0.0;
        let mut overshoot = f64::NEG_INFINITY;
        for k in k0..k1 {
            tracking = tracking.max(error(j, k).abs());
            overshoot = overshoot.max(sign * (log.data[j][0][k] - q_end));
        }
        let overshoot_pct = 100.0 * overshoot / m.amplitude_rad.abs();
        let window_end = t[k1 - 1];
        let tail_start = index_at((window_end - settings.tail_s).max(m.end_s()));
        let tail = tail_start..k1;
        let e_static = if tail.is_empty() {
            error(j, k1 - 1)
        } else {
            tail.clone().map(|k| error(j, k)).sum::<f64>() / tail.len() as f64
        };
        let outside = |k: usize| (error(j, k) - e_static).abs() > settings.settling_band_rad;
        let k_end = index_at(m.end_s());
        let settling = if tail.clone().any(outside) {
            None
        } else {
            match (k_end..tail_start).rev().find(|&k| outside(k)) {
                None => Some(0.0),
                Some(k) => Some((t[(k + 1).min(t.len() - 1)] - m.end_s()).max(0.0)),
            }
        };
        per_move.push(MoveMetrics {
            joint: j,
            start_s: m.start_s,
            tracking_error_rad: tracking,
            overshoot_pct,
            static_error_rad: e_static.abs(),
            settling_time_s: settling,
        });
        // Coupling into every other joint whose reference is constant over the window.
        for other in (0..n_joints).filter(|&o| o != j) {
            let quiet = !moves
                .iter()
                .any(|n| n.joint == other && n.start_s < t[k1 - 1] && n.end_s() > m.start_s);
            if !quiet {
                continue;
            }
            let e0 = error(other, k0);
            let c = (k0..k1)
                .map(|k| (error(other, k) - e0).abs())
                .fold(0.0, f64::max);
            if coupling[other].is_none_or(|(best, _)| c > best) {
                coupling[other] = Some((c, j));
            }
        }
    }
    let joints = (0..n_joints)
        .map(|j| {
            let own: Vec<&MoveMetrics> = per_move.iter().filter(|m| m.joint == j).collect();
            let max = |f: fn(&MoveMetrics) -> f64| own.iter().map(|m| f(m)).fold(0.0, f64::max);
            let overshoot = own
                .iter()
                .map(|m| m.overshoot_pct)
                .max_by(|a, b| a.abs().total_cmp(&b.abs()))
                .unwrap_or(0.0);
            let settling = own
                .iter()
                .map(|m| m.settling_time_s)
                .try_fold(0.0f64, |acc, s| s.map(|s| acc.max(s)));
            JointMetrics {
                joint: log.joint_names[j].clone(),
                tracking_error_rad: max(|m| m.tracking_error_rad),
                overshoot_pct: overshoot,
                static_error_rad: max(|m| m.static_error_rad),
                settling_time_s: settling,
                coupling_error_rad: coupling[j].map(|c| c.0),
                coupling_from: coupling[j].map(|c| log.joint_names[c.1].clone()),
            }
        })
        .collect();
    (per_move, joints)
}

/// Gravity-compensation check at one pose: the load gravity puts on each actuated joint and
/// what is left of it with the compensation on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GravityResidual {
    /// Angle of each actuated joint at the pose (rad).
    pub pose_rad: Vec<f64>,
    /// G_r(q₀) per actuated joint: what the user would hold without compensation (N·m).
    pub gravity_torque_nm: Vec<f64>,
    /// RMS over the hold of G_r(q) − τ_joint: the torque left unbalanced (N·m).
    pub residual_nm: Vec<f64>,
    /// Largest |q − q₀| over the hold (rad).
    pub drift_rad: Vec<f64>,
}

/// The gravity-compensation check (Otten et al. §V-D, simulated): for each pose (independent
/// coordinates), start at rest there in zero-impedance mode (τ_ref = G_r(q), K = D = 0) and
/// hold for `hold_s`; report the gravity load, the torque left unbalanced and the drift.
pub fn gravity_residual(
    sim: &Simulator,
    poses: &[Vec<f64>],
    hold_s: f64,
) -> Result<Vec<GravityResidual>, ControlError> {
    let sim = sim.with_mode(Mode::ZeroImpedance);
    let joints = sim.joints();
    let mut out = Vec::with_capacity(poses.len());
    let mut q = vec![0.0; sim.reduction().reduced_dof()];
    for pose in poses {
        let mut st = sim.new_state();
        sim.reset(&mut st, pose)?;
        let g0 = sim.gravity_at(&mut st, pose);
        let mut hold = Hold(joints.iter().map(|j| pose[j.coordinate]).collect());
        let samples = (hold_s * sim.control_rate_hz()).round().max(1.0) as usize;
        let mut sum_sq = vec![0.0; joints.len()];
        let mut drift = vec![0.0f64; joints.len()];
        for _ in 0..samples {
            sim.step(&mut st, &mut hold);
            q.copy_from_slice(&st.q);
            let g = sim.actuator_gravity_at(&mut st, &q);
            for (j, joint) in joints.iter().enumerate() {
                let c = joint.coordinate;
                let tau = joint.actuator.joint_torque(&st.act[j], st.q[c], st.qd[c]);
                sum_sq[j] += (g[c] - tau).powi(2);
                drift[j] = drift[j].max((st.q[c] - pose[c]).abs());
            }
        }
        out.push(GravityResidual {
            pose_rad: joints.iter().map(|j| pose[j.coordinate]).collect(),
            gravity_torque_nm: joints.iter().map(|j| g0[j.coordinate]).collect(),
            residual_nm: sum_sq.iter().map(|s| (s / samples as f64).sqrt()).collect(),
            drift_rad: drift,
        });
    }
    Ok(out)
}
