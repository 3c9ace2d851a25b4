//! Reference experiments: cycloidal moves of the joints one after another (Otten et al. 2015,
//! §V-B and Table IV: a cycloid's "ramp period" is the time to reach its end value), built on
//! [`crate::motion::references::Cycloid`].

use super::sim::{Setpoint, SetpointSource};
use crate::motion::references::{Cycloid, Reference};
use serde::Serialize;

/// One cycloidal move of one actuated joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Move {
    /// Index among the actuated joints.
    pub joint: usize,
    /// Start of the ramp (s).
    pub start_s: f64,
    /// Duration of the ramp (s), > 0.
    pub ramp_period_s: f64,
    /// Change of the joint angle over the ramp (rad).
    pub amplitude_rad: f64,
}

impl Move {
    /// End of the ramp (s).
    pub fn end_s(&self) -> f64 {
        self.start_s + self.ramp_period_s
    }
}

/// Position references as sums of cycloidal ramps on top of each joint's start angle.
#[derive(Clone, Debug, PartialEq)]
pub struct CycloidSchedule {
    /// Start angle of each actuated joint (rad).
    pub initial_rad: Vec<f64>,
    /// The moves, sorted by start time.
    pub moves: Vec<Move>,
    per_joint: Vec<Vec<Cycloid>>,
    /// Length of the experiment (s).
    pub duration_s: f64,
}

/// An invalid move.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ExperimentError {
    /// A move of a joint index that does not exist.
    #[error("move {index}: joint index {joint} does not exist ({count} actuated joints)")]
    Joint {
        /// Index of the move (in start-time order).
        index: usize,
        /// The joint index given.
        joint: usize,
        /// Number of actuated joints.
        count: usize,
    },
    /// A move whose cycloid is invalid (start, ramp period or amplitude).
    #[error("move {index}: {message}")]
    Cycloid {
        /// Index of the move (in start-time order).
        index: usize,
        /// What is wrong.
        message: String,
    },
}

impl CycloidSchedule {
    /// The schedule of `moves` (sorted by start time here) on top of `initial_rad`, lasting
    /// `duration_s` (s).
    pub fn new(
        initial_rad: Vec<f64>,
        mut moves: Vec<Move>,
        duration_s: f64,
    ) -> Result<Self, ExperimentError> {
        moves.sort_by(|a, b| a.start_s.total_cmp(&b.start_s));
        let mut per_joint = vec![Vec::new(); initial_rad.len()];
        for (index, m) in moves.iter().enumerate() {
            let list = per_joint.get_mut(m.joint).ok_or(ExperimentError::Joint {
                index,
                joint: m.joint,
                count: initial_rad.len(),
            })?;
            let c =
                Cycloid::new(m.start_s, m.ramp_period_s, 0.0, m.amplitude_rad).map_err(|e| {
                    ExperimentError::Cycloid {
                        index,
                        message: e.to_string(),
                    }
                })?;
            list.push(c);
        }
        Ok(Self {
            initial_rad,
            moves,
            per_joint,
            duration_s,
        })
    }

    /// Each joint in turn moves by its amplitude and back, every ramp followed by `hold_s`,
    /// after an initial rest of `settle_s`. Joints with a zero amplitude are skipped.
    pub fn sequential(
        initial_rad: Vec<f64>,
        amplitudes_rad: &[f64],
        ramp_periods_s: &[f64],
        settle_s: f64,
        hold_s: f64,
    ) -> Result<Self, ExperimentError> {
        let mut t = settle_s;
        let mut moves = Vec::new();
        for (joint, (&a, &tp)) in amplitudes_rad.iter().zip(ramp_periods_s).enumerate() {
            if a == 0.0 {
                continue;
            }
            for sign in [1.0, -1.0] {
                moves.push(Move {
                    joint,
                    start_s: t,
                    ramp_period_s: tp,
                    amplitude_rad: sign * a,
                });
                t += tp + hold_s;
            }
        }
        Self::new(initial_rad, moves, t)
    }

    /// The reference [q, q̇, q̈] of joint j at t.
    pub fn at(&self, joint: usize, t: f64) -> [f64; 3] {
        let mut r = self.per_joint[joint].as_slice().at(t);
        r[0] += self.initial_rad[joint];
        r
    }
}

impl SetpointSource for CycloidSchedule {
    #[inline]
    fn setpoint(&mut self, joint: usize, time_s: f64) -> Setpoint {
        let [q, qd, _] = self.at(joint, time_s);
        Setpoint {
            position_rad: q,
            velocity_rad_per_s: qd,
            torque_ff_nm: 0.0,
        }
    }
}
