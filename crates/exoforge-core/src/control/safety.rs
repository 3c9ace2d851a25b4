//! The software safety layer (Otten et al. 2015 §II-F: "limiting power, limiting torque … jam
//! detection … a software controlled safety stop which limits the range", and a watchdog).
//!
//! Checked once per controller sample on what the controller sees (measured angles, measured
//! torque, filtered velocity). The first violation latches a [`SafetyTrip`]: from then on every
//! actuator command is zero (the servo valve centres and locks the vane motor with the trapped
//! oil; an electric motor's current is zero and the joint is free) and the simulation goes on,
//! so the report shows what the stop does.

use serde::Serialize;

/// Limits of one actuated joint; `None` disables a check.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct JointSafety {
    /// Trip when |τ_meas| exceeds this (N·m).
    pub max_torque_nm: Option<f64>,
    /// Trip when |τ_meas · q̇| exceeds this (W).
    pub max_power_w: Option<f64>,
    /// Trip when the measured angle leaves [lower, upper] (rad).
    pub range_rad: Option<(f64, f64)>,
    /// Jam: the torque error |τ_ref − τ_meas| stays above `jam_torque_error_nm` for longer than
    /// `jam_time_s` (the actuator cannot deliver what is asked: a seized motor, a blocked line).
    pub jam_torque_error_nm: Option<f64>,
    /// Duration of the torque error that counts as a jam (s).
    pub jam_time_s: f64,
}

/// Why the safety layer stopped the actuators.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "cause", rename_all = "snake_case")]
pub enum TripCause {
    /// |τ_meas| above [`JointSafety::max_torque_nm`].
    TorqueLimit {
        /// The measured torque (N·m).
        torque_nm: f64,
        /// The limit (N·m).
        limit_nm: f64,
    },
    /// |τ_meas · q̇| above [`JointSafety::max_power_w`].
    PowerLimit {
        /// The measured power (W).
        power_w: f64,
        /// The limit (W).
        limit_w: f64,
    },
    /// The measured angle outside [`JointSafety::range_rad`].
    RangeLimit {
        /// The measured angle (rad).
        angle_rad: f64,
        /// Lower end of the range (rad).
        lower_rad: f64,
        /// Upper end of the range (rad).
        upper_rad: f64,
    },
    /// The torque error stayed above its limit for longer than the jam time.
    Jam {
        /// The torque error τ_ref − τ_meas at the trip (N·m, signed).
        torque_error_nm: f64,
        /// How long it stayed above the limit (s).
        duration_s: f64,
    },
    /// The controller missed its heartbeat for longer than the timeout.
    Watchdog {
        /// Time without a heartbeat (s).
        silent_s: f64,
        /// The timeout (s).
        timeout_s: f64,
    },
    /// A measurement or the state became non-finite, or the dynamics failed.
    NumericalFailure {
        /// What failed.
        message: String,
    },
}

impl TripCause {
    /// One line for reports: the cause with its value and limit.
    pub fn describe(&self) -> String {
        match self {
            TripCause::TorqueLimit {
                torque_nm,
                limit_nm,
            } => {
                format!("torque limit: measured {torque_nm:.3} N·m, limit ±{limit_nm} N·m")
            }
            TripCause::PowerLimit { power_w, limit_w } => {
                format!("power limit: {power_w:.1} W, limit {limit_w} W")
            }
            TripCause::RangeLimit {
                angle_rad,
                lower_rad,
                upper_rad,
            } => format!(
                "range limit: angle {angle_rad:.4} rad outside [{lower_rad}, {upper_rad}] rad"
            ),
            TripCause::Jam {
                torque_error_nm,
                duration_s,
            } => format!("jam: torque error {torque_error_nm:.3} N·m for {duration_s:.3} s"),
            TripCause::Watchdog {
                silent_s,
                timeout_s,
            } => format!(
                "watchdog: no controller heartbeat for {silent_s:.4} s (timeout {timeout_s} s)"
            ),
            TripCause::NumericalFailure { message } => format!("numerical failure: {message}"),
        }
    }
}

/// A latched stop: when, which joint (None: the whole controller) and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SafetyTrip {
    /// Time of the trip (s).
    pub time_s: f64,
    /// Name of the joint that tripped; `None` for the whole controller (watchdog, numerical
    /// failure).
    pub joint: Option<String>,
    /// Why.
    #[serde(flatten)]
    pub cause: TripCause,
}

impl std::fmt::Display for SafetyTrip {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "safety stop at t = {:.3} s ({}): {}",
            self.time_s,
            self.joint.as_deref().unwrap_or("controller"),
            self.cause.describe()
        )
    }
}

impl JointSafety {
    /// Checks one sample; `jam_timer` is the joint's accumulated jam time (s).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn check(
        &self,
        q: f64,
        qd: f64,
        tau_meas: f64,
        tau_ref: f64,
        period_s: f64,
        jam_timer: &mut f64,
    ) -> Option<TripCause> {
        if let Some(limit) = self.max_torque_nm {
            if tau_meas.abs() > limit {
                return Some(TripCause::TorqueLimit {
                    torque_nm: tau_meas,
                    limit_nm: limit,
                });
            }
        }
        if let Some(limit) = self.max_power_w {
            let power = tau_meas * qd;
            if power.abs() > limit {
                return Some(TripCause::PowerLimit {
                    power_w: power,
                    limit_w: limit,
                });
            }
        }
        if let Some((lo, hi)) = self.range_rad {
            if q < lo || q > hi {
                return Some(TripCause::RangeLimit {
                    angle_rad: q,
                    lower_rad: lo,
                    upper_rad: hi,
                });
            }
        }
        if let Some(limit) = self.jam_torque_error_nm {
            let error = tau_ref - tau_meas;
            if error.abs() > limit {
                *jam_timer += period_s;
                if *jam_timer > self.jam_time_s {
                    return Some(TripCause::Jam {
                        torque_error_nm: error,
                        duration_s: *jam_timer,
                    });
                }
            } else {
                *jam_timer = 0.0;
            }
        }
        None
    }
}
