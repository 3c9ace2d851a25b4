//! Motions and their signal processing: the [`Motion`] container, derivatives on a (possibly
//! non-uniform) time base, periodic or not, and Fourier-series smoothing of periodic cycles.

pub mod cycle;
pub mod events;
pub mod filter;
pub mod imu;
pub mod references;
mod trajectory;

pub use trajectory::{GaitEvent, GaitEventKind, GroundReactionTrack, Motion, MotionError, Side};

use nalgebra::{DMatrix, DVector};

/// First derivative of `values` sampled at `times` by second-order finite differences: the
/// three-point non-uniform central formula inside (exact for quadratics), and at the ends either
/// the one-sided three-point formulas or, for a `periodic` signal whose last sample precedes the
/// first by one step `period − (t_last − t_first)`, the central formula across the wrap.
///
/// For three points with spacings h₁ = t₁ − t₀ and h₂ = t₂ − t₁ (Fornberg 1988):
/// f′(t₁) ≈ −h₂/(h₁(h₁+h₂)) f₀ + (h₂−h₁)/(h₁h₂) f₁ + h₁/(h₂(h₁+h₂)) f₂.
/// Needs at least three samples and strictly increasing times (checked by the readers).
pub fn derivative(times: &[f64], values: &[f64], period: Option<f64>, out: &mut [f64]) {
    let n = times.len();
    assert!(
        n >= 3 && values.len() == n && out.len() == n,
        "derivative needs ≥ 3 aligned samples"
    );
    let central = |t0: f64, t1: f64, t2: f64, f0: f64, f1: f64, f2: f64| {
        let (h1, h2) = (t1 - t0, t2 - t1);
        -h2 / (h1 * (h1 + h2)) * f0 + (h2 - h1) / (h1 * h2) * f1 + h1 / (h2 * (h1 + h2)) * f2
    };
    for i in 1..n - 1 {
        out[i] = central(
            times[i - 1],
            times[i],
            times[i + 1],
            values[i - 1],
            values[i],
            values[i + 1],
        );
    }
    match period {
        Some(p) => {
            out[0] = central(
                times[n - 1] - p,
                times[0],
                times[1],
                values[n - 1],
                values[0],
                values[1],
            );
            out[n - 1] = central(
                times[n - 2],
                times[n - 1],
                times[0] + p,
                values[n - 2],
                values[n - 1],
                values[0],
            );
        }
        None => {
            // One-sided: the derivative of the same quadratic at the first (last) point.
            let (h1, h2) = (times[1] - times[0], times[2] - times[1]);
            out[0] = -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * values[0]
                + (h1 + h2) / (h1 * h2) * values[1]
                - h1 / (h2 * (h1 + h2)) * values[2];
            let (h1, h2) = (times[n - 2] - times[n - 3], times[n - 1] - times[n - 2]);
            out[n - 1] = h2 / (h1 * (h1 + h2)) * values[n - 3]
                - (h1 + h2) / (h1 * h2) * values[n - 2]
                + (h1 + 2.0 * h2) / (h2 * (h1 + h2)) * values[n - 1];
        }
    }
}

/// A truncated Fourier series x(t) = a₀ + b·t + Σₖ (aₖ cos kωt + bₖ sin kωt), ω = 2π/T: the smooth
/// periodic fit of one gait cycle, with exact derivatives. Keeping the harmonics up to a cutoff
/// frequency f_c (k ≤ f_c·T) is the low-pass filter of periodic gait data (Winter 2009 §3.4 uses
/// 6 Hz for walking kinematics).
#[derive(Clone, Debug, PartialEq)]
pub struct FourierSeries {
    /// Period T of the cycle (s).
    pub period_s: f64,
    /// Mean a₀ (the channel's unit).
    pub mean: f64,
    /// Linear trend b (units per second) of a progressing coordinate; 0 for a periodic one.
    pub slope: f64,
    /// (aₖ, bₖ) for k = 1…K.
    pub harmonics: Vec<(f64, f64)>,
}

impl FourierSeries {
    /// Least-squares fit of `harmonics` harmonics to samples at `times` (any spacing within one
    /// period). Needs at least 2K + 1 samples (+1 with a trend); returns `None` otherwise.
    /// With `trend`, a linear term b·t is fitted too: a position that progresses by one stride
    /// per cycle (a hip moving forward) is a ramp plus a periodic part.
    pub fn fit(
        times: &[f64],
        values: &[f64],
        period_s: f64,
        harmonics: usize,
        trend: bool,
    ) -> Option<Self> {
        let periodic = 2 * harmonics + 1;
        let unknowns = periodic + usize::from(trend);
        if times.len() < unknowns || times.len() != values.len() {
            return None;
        }
        let w = 2.0 * std::f64::consts::PI / period_s;
        let design = DMatrix::from_fn(times.len(), unknowns, |i, j| match j {
            0 => 1.0,
            j if j == periodic => times[i],
            j if j % 2 == 1 => ((j / 2 + 1) as f64 * w * times[i]).cos(),
            j => ((j / 2) as f64 * w * times[i]).sin(),
        });
        let coefficients = design
            .svd(true, true)
            .solve(&DVector::from_column_slice(values), 1e-12)
            .ok()?;
        Some(Self {
            period_s,
            mean: coefficients[0],
            slope: if trend { coefficients[periodic] } else { 0.0 },
            harmonics: (0..harmonics)
                .map(|k| (coefficients[2 * k + 1], coefficients[2 * k + 2]))
                .collect(),
        })
    }

    /// The `order`-th time derivative (0, 1, 2, …) at `t`.
    pub fn eval(&self, t: f64, order: u32) -> f64 {
        let w = 2.0 * std::f64::consts::PI / self.period_s;
        let mut sum = match order {
            0 => self.mean + self.slope * t,
            1 => self.slope,
            _ => 0.0,
        };
        for (k, (a, b)) in self.harmonics.iter().enumerate() {
            let kw = (k + 1) as f64 * w;
            let (s, c) = (kw * t).sin_cos();
            // d/dt of (a cos + b sin) rotates the pair by 90° and scales by kω.
            let (mut p, mut q) = (*a, *b);
            for _ in 0..order {
                (p, q) = (q * kw, -p * kw);
            }
            sum += p * c + q * s;
        }
        sum
    }
}

/// How [`fill_derivatives`] differentiates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Differentiation {
    /// Second-order finite differences of the samples as they are (for data already filtered).
    FiniteDifferences,
    /// Low-pass at `cutoff_hz`, then differentiate: a periodic cycle by its Fourier series up to
    /// the cutoff (exact derivatives); a recorded trial by a zero-lag 2nd-order Butterworth
    /// filter (the two-pass cutoff corrected, Winter 2009) and central differences
    /// ([`filter::smooth_derivatives`]; needs a uniform time base). The channel values are
    /// replaced by the filtered ones.
    LowPass {
        /// Low-pass cutoff (Hz), > 0.
        cutoff_hz: f64,
    },
}

impl Differentiation {
    /// The method for a low-pass cutoff: 0 Hz means no low-pass (finite differences), a positive
    /// cutoff [`Differentiation::LowPass`]; a negative or non-finite one is `None`.
    pub fn from_cutoff_hz(cutoff_hz: f64) -> Option<Self> {
        match cutoff_hz {
            0.0 => Some(Differentiation::FiniteDifferences),
            f if f.is_finite() && f > 0.0 => Some(Differentiation::LowPass { cutoff_hz: f }),
            _ => None,
        }
    }
}

/// Fills `velocities` and `accelerations` for every angle and position channel that lacks them
/// (derivatives given by the source are kept). Periodic motions (`period_s`) are differentiated
/// across the wrap; positions, which progress, get a linear trend instead.
pub fn fill_derivatives(
    motion: &mut Motion,
    method: Differentiation,
) -> Result<(), filter::SignalError> {
    let n = motion.time_s.len();
    if n < 3 {
        return Err(filter::SignalError::TooShort {
            found: n,
            needed: 3,
            why: "derivatives",
        });
    }
    let period = motion.period_s;
    let cutoff = match method {
        Differentiation::LowPass { cutoff_hz } => {
            if !(cutoff_hz.is_finite() && cutoff_hz > 0.0) {
                return Err(filter::SignalError::Parameter {
                    name: "cutoff_hz",
                    value: cutoff_hz,
                    allowed: "> 0 Hz".into(),
                });
            }
            Some(cutoff_hz)
        }
        Differentiation::FiniteDifferences => None,
    };
    let harmonics = cutoff
        .zip(period)
        .map(|(f, p)| ((f * p).floor() as usize).clamp(1, (n - 1) / 2));
    // A recorded trial is low-passed by a Butterworth filter, unless the cutoff is at or above
    // its Nyquist frequency (nothing to remove).
    let butterworth = match (cutoff, period) {
        (Some(f), None) => {
            let rate = 1.0 / filter::uniform_step(&motion.time_s)?;
            (f < 0.5 * rate)
                .then(|| filter::Butterworth::low_pass(2, f, rate, true))
                .transpose()?
        }
        _ => None,
    };
    let time = motion.time_s.clone();
    let channels = motion
        .angles_rad
        .iter_mut()
        .map(|c| (c, false))
        .chain(motion.positions_m.iter_mut().map(|c| (c, true)));
    for ((name, values), progressing) in channels {
        if motion.velocities.contains_key(name) && motion.accelerations.contains_key(name) {
            continue;
        }
        let (qd, qdd) = if let Some(f) = &butterworth {
            let s = filter::smooth_derivatives(&time, values, f).map_err(|e| e.in_channel(name))?;
            *values = s.position;
            (s.velocity, s.acceleration)
        } else if let Some(series) = harmonics
            .zip(period)
            .and_then(|(k, p)| FourierSeries::fit(&time, values, p, k, progressing))
        {
            for (v, &t) in values.iter_mut().zip(&time) {
                *v = series.eval(t, 0);
            }
            (
                time.iter().map(|&t| series.eval(t, 1)).collect(),
                time.iter().map(|&t| series.eval(t, 2)).collect(),
            )
        } else {
            let mut qd = vec![0.0; n];
            let mut qdd = vec![0.0; n];
            let wrap = if progressing { None } else { period };
            derivative(&time, values, wrap, &mut qd);
            derivative(&time, &qd, wrap, &mut qdd);
            (qd, qdd)
        };
        motion.velocities.insert(name.clone(), qd);
        motion.accelerations.insert(name.clone(), qdd);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_is_exact_for_quadratics_on_non_uniform_times() {
        let t = [0.0, 0.1, 0.25, 0.3, 0.5, 0.9];
        let f: Vec<f64> = t.iter().map(|t| 3.0 * t * t - 2.0 * t + 1.0).collect();
        let mut d = [0.0; 6];
        derivative(&t, &f, None, &mut d);
        for (ti, di) in t.iter().zip(d) {
            assert!((di - (6.0 * ti - 2.0)).abs() < 1e-12, "{di} at {ti}");
        }
    }

    #[test]
    fn fourier_fit_recovers_a_band_limited_cycle_and_its_derivatives() {
        let period = 1.1;
        let w = 2.0 * std::f64::consts::PI / period;
        let x = |t: f64| 0.3 + 0.5 * (w * t).sin() - 0.2 * (3.0 * w * t).cos();
        let xd = |t: f64| 0.5 * w * (w * t).cos() + 0.6 * w * (3.0 * w * t).sin();
        let xdd = |t: f64| -0.5 * w * w * (w * t).sin() + 1.8 * w * w * (3.0 * w * t).cos();
        // Non-uniform samples of the band-limited cycle: recovered exactly.
        let t: Vec<f64> = (0..61)
            .map(|i| period * (i as f64 + 0.3 * (i as f64).sin()) / 61.0)
            .collect();
        let v: Vec<f64> = t.iter().map(|&t| x(t)).collect();
        let f = FourierSeries::fit(&t, &v, period, 6, false).unwrap();
        for &tt in &[0.0, 0.37, 0.9] {
            assert!((f.eval(tt, 0) - x(tt)).abs() < 1e-10);
            assert!((f.eval(tt, 1) - xd(tt)).abs() < 1e-9 * w, "ẋ");
            assert!((f.eval(tt, 2) - xdd(tt)).abs() < 1e-8 * w * w, "ẍ");
        }
        // Uniform samples with a 9th-harmonic ripple: the 6-harmonic fit removes it exactly.
        let t: Vec<f64> = (0..61).map(|i| period * i as f64 / 61.0).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| x(t) + 0.01 * (9.0 * w * t).sin())
            .collect();
        let f = FourierSeries::fit(&t, &v, period, 6, false).unwrap();
        for &tt in &[0.0, 0.37, 0.9] {
            assert!((f.eval(tt, 0) - x(tt)).abs() < 1e-10);
            assert!((f.eval(tt, 2) - xdd(tt)).abs() < 1e-8 * w * w, "ẍ");
        }
        assert!(FourierSeries::fit(&t[..10], &v[..10], period, 6, false).is_none());
        // A ramp (1.4 m/s progression) plus the cycle: the trend fit recovers both.
        let ramp: Vec<f64> = t.iter().map(|&t| 1.4 * t + x(t)).collect();
        let f = FourierSeries::fit(&t, &ramp, period, 6, true).unwrap();
        assert!((f.slope - 1.4).abs() < 1e-9);
        assert!((f.eval(0.37, 2) - xdd(0.37)).abs() < 1e-6 * w * w);
    }

    #[test]
    fn periodic_derivative_of_a_sine_is_second_order_accurate() {
        let n = 100;
        let period = 1.2;
        let w = 2.0 * std::f64::consts::PI / period;
        let t: Vec<f64> = (0..n).map(|i| period * i as f64 / n as f64).collect();
        let f: Vec<f64> = t.iter().map(|t| (w * t).sin()).collect();
        let mut d = vec![0.0; n];
        derivative(&t, &f, Some(period), &mut d);
        let h = period / n as f64;
        // Central-difference error ≈ (w h)²/6 · w.
        let bound = w * (w * h).powi(2) / 6.0 * 1.01;
        for (ti, di) in t.iter().zip(&d) {
            assert!((di - w * (w * ti).cos()).abs() < bound, "at {ti}");
        }
    }
}
