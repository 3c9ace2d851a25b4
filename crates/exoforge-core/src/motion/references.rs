//! Reference trajectories with exact analytic velocity and acceleration: the cycloidal ramp
//! (as used by the LIMPACT exoskeleton, Otten et al.), the minimum-jerk ramp (Flash & Hogan
//! 1985) and the sine. Each holds its end values outside its ramp.

use super::filter::{check_times, SignalError};
use super::Motion;
use std::f64::consts::PI;

/// A reference trajectory: position, velocity and acceleration at time `t` (s), exact.
pub trait Reference {
    /// [q, q̇, q̈] at `t`.
    fn at(&self, t: f64) -> [f64; 3];
}

/// A sum of references: e.g. a cycloid up and, later, one back down.
impl<R: Reference> Reference for [R] {
    fn at(&self, t: f64) -> [f64; 3] {
        self.iter().fold([0.0; 3], |acc, r| {
            let v = r.at(t);
            [acc[0] + v[0], acc[1] + v[1], acc[2] + v[2]]
        })
    }
}

fn positive(name: &'static str, v: f64, what: &str) -> Result<(), SignalError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SignalError::parameter(
            name,
            v,
            format!("a positive {what}"),
        ))
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), SignalError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SignalError::parameter(name, v, "a finite number"))
    }
}

/// Cycloidal ramp from `from` to `from + amplitude` in `ramp_period_s` starting at `start_s`
/// (τ = (t − start)/T, 0 ≤ τ ≤ 1):
/// q = q₀ + h(τ − sin(2πτ)/2π), q̇ = (h/T)(1 − cos 2πτ), q̈ = (2πh/T²) sin 2πτ.
/// Velocity and acceleration are zero at both ends (jerk is not); peak velocity 2h/T at τ = ½,
/// peak acceleration 2πh/T² at τ = ¼. The "ramp period" is, as in Otten et al. (LIMPACT,
/// Table IV), the time to reach the end value: their 1.3 rad cycloid with 6.5 rad/s peak
/// velocity has T = 2h/v = 0.4 s, the fast ramp of their joint 3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycloid {
    /// Start of the ramp (s).
    pub start_s: f64,
    /// Duration T of the ramp (s), > 0.
    pub ramp_period_s: f64,
    /// Value before the ramp (rad or m).
    pub from: f64,
    /// Change h over the ramp (rad or m); the end value is `from + amplitude`.
    pub amplitude: f64,
}

impl Cycloid {
    /// Checks that every value is finite and the ramp period positive.
    pub fn new(
        start_s: f64,
        ramp_period_s: f64,
        from: f64,
        amplitude: f64,
    ) -> Result<Self, SignalError> {
        finite("start_s", start_s)?;
        positive("ramp_period_s", ramp_period_s, "ramp period (s)")?;
        finite("from", from)?;
        finite("amplitude", amplitude)?;
        Ok(Self {
            start_s,
            ramp_period_s,
            from,
            amplitude,
        })
    }

    /// The cycloid of `amplitude` whose peak velocity is `peak_velocity` (same unit per s):
    /// T = 2|h|/|v|.
    pub fn with_peak_velocity(
        start_s: f64,
        from: f64,
        amplitude: f64,
        peak_velocity: f64,
    ) -> Result<Self, SignalError> {
        positive("peak_velocity", peak_velocity.abs(), "peak velocity")?;
        positive("amplitude", amplitude.abs(), "amplitude")?;
        Self::new(
            start_s,
            2.0 * amplitude.abs() / peak_velocity.abs(),
            from,
            amplitude,
        )
    }

    /// 2h/T.
    pub fn peak_velocity(&self) -> f64 {
        2.0 * self.amplitude / self.ramp_period_s
    }

    /// 2πh/T².
    pub fn peak_acceleration(&self) -> f64 {
        2.0 * PI * self.amplitude / (self.ramp_period_s * self.ramp_period_s)
    }
}

impl Reference for Cycloid {
    fn at(&self, t: f64) -> [f64; 3] {
        let (h, tp) = (self.amplitude, self.ramp_period_s);
        let tau = (t - self.start_s) / tp;
        if tau <= 0.0 {
            return [self.from, 0.0, 0.0];
        }
        if tau >= 1.0 {
            return [self.from + h, 0.0, 0.0];
        }
        let (s, c) = (2.0 * PI * tau).sin_cos();
        [
            self.from + h * (tau - s / (2.0 * PI)),
            h / tp * (1.0 - c),
            2.0 * PI * h / (tp * tp) * s,
        ]
    }
}

/// Minimum-jerk point-to-point motion (Flash & Hogan 1985, J Neurosci 5:1688) from `from` to
/// `to` in `duration_s` starting at `start_s`: with τ = (t − start)/T and h = to − from,
/// q = q₀ + h(10τ³ − 15τ⁴ + 6τ⁵), q̇ = (h/T)(30τ² − 60τ³ + 30τ⁴),
/// q̈ = (h/T²)(60τ − 180τ² + 120τ³). Peak velocity 1.875 h/T at τ = ½, peak acceleration
/// (10/√3) h/T² ≈ 5.77 h/T² at τ = ½ − √3/6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MinimumJerk {
    /// Start of the motion (s).
    pub start_s: f64,
    /// Duration T of the motion (s), > 0.
    pub duration_s: f64,
    /// Value before the motion (rad or m).
    pub from: f64,
    /// Value after the motion (rad or m).
    pub to: f64,
}

impl MinimumJerk {
    /// Checks that every value is finite and the duration positive.
    pub fn new(start_s: f64, duration_s: f64, from: f64, to: f64) -> Result<Self, SignalError> {
        finite("start_s", start_s)?;
        positive("duration_s", duration_s, "duration (s)")?;
        finite("from", from)?;
        finite("to", to)?;
        Ok(Self {
            start_s,
            duration_s,
            from,
            to,
        })
    }

    /// 1.875 (to − from)/T.
    pub fn peak_velocity(&self) -> f64 {
        1.875 * (self.to - self.from) / self.duration_s
    }
}

impl Reference for MinimumJerk {
    fn at(&self, t: f64) -> [f64; 3] {
        let (h, tp) = (self.to - self.from, self.duration_s);
        let tau = (t - self.start_s) / tp;
        if tau <= 0.0 {
            return [self.from, 0.0, 0.0];
        }
        if tau >= 1.0 {
            return [self.to, 0.0, 0.0];
        }
        let (t2, t3) = (tau * tau, tau * tau * tau);
        [
            self.from + h * t3 * (10.0 - 15.0 * tau + 6.0 * t2),
            h / tp * t2 * (30.0 - 60.0 * tau + 30.0 * t2),
            h / (tp * tp) * tau * (60.0 - 180.0 * tau + 120.0 * t2),
        ]
    }
}

/// q = offset + A sin(2πf t + φ), q̇ = 2πf A cos(·), q̈ = −(2πf)² A sin(·).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sine {
    /// Amplitude A (rad or m).
    pub amplitude: f64,
    /// Frequency f (Hz), > 0.
    pub frequency_hz: f64,
    /// Phase φ (rad).
    pub phase_rad: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

impl Sine {
    /// Checks that every value is finite and the frequency positive.
    pub fn new(
        amplitude: f64,
        frequency_hz: f64,
        phase_rad: f64,
        offset: f64,
    ) -> Result<Self, SignalError> {
        finite("amplitude", amplitude)?;
        positive("frequency_hz", frequency_hz, "frequency (Hz)")?;
        finite("phase_rad", phase_rad)?;
        finite("offset", offset)?;
        Ok(Self {
            amplitude,
            frequency_hz,
            phase_rad,
            offset,
        })
    }
}

impl Reference for Sine {
    fn at(&self, t: f64) -> [f64; 3] {
        let w = 2.0 * PI * self.frequency_hz;
        let (s, c) = (w * t + self.phase_rad).sin_cos();
        [
            self.offset + self.amplitude * s,
            w * self.amplitude * c,
            -w * w * self.amplitude * s,
        ]
    }
}

/// Positions, velocities and accelerations of `reference` at `times`.
pub fn sample<R: Reference + ?Sized>(reference: &R, times: &[f64]) -> [Vec<f64>; 3] {
    let mut out = [
        Vec::with_capacity(times.len()),
        Vec::with_capacity(times.len()),
        Vec::with_capacity(times.len()),
    ];
    for &t in times {
        let v = reference.at(t);
        for (o, x) in out.iter_mut().zip(v) {
            o.push(x);
        }
    }
    out
}

/// A [`Motion`] named `name` holding `reference` as the angle channel `channel` (rad) at `times`
/// (finite, strictly increasing, at least 3), with its exact velocity and acceleration.
pub fn reference_motion<R: Reference + ?Sized>(
    name: &str,
    channel: &str,
    reference: &R,
    times: &[f64],
) -> Result<Motion, SignalError> {
    check_times(times, 3)?;
    let [q, qd, qdd] = sample(reference, times);
    let mut motion = Motion {
        name: name.to_string(),
        source: "Exoforge reference generator".to_string(),
        time_s: times.to_vec(),
        ..Default::default()
    };
    motion.angles_rad.insert(channel.to_string(), q);
    motion.velocities.insert(channel.to_string(), qd);
    motion.accelerations.insert(channel.to_string(), qdd);
    Ok(motion)
}
