//! Discrete-time filters of the controller, each with its continuous prototype and both
//! frequency responses (for the tests and the docs).
//!
//! Discretisation is the bilinear (Tustin) transform s = (2/h)(1 − z⁻¹)/(1 + z⁻¹) with
//! sample period h (Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
//! §6.3.2). The Butterworth low-pass is prewarped so that its −3 dB point is exact
//! (Ω = tan(π f_c / f_s)); the lead-lag compensator is not prewarped (its corners, 2.3, 15.4
//! and 20 Hz in the paper, sit far below the sample rate). Measured agreement with the
//! continuous responses up to f_s/5 is in `docs/control.md` and asserted by
//! `tests/control_filters.rs`.
//!
//! Every filter is a small `Copy`-free struct with its state inside; `step` allocates nothing.

use nalgebra::Complex;
use std::f64::consts::{PI, SQRT_2};

type C64 = Complex<f64>;

/// z⁻¹ = e^{−jωh} at `frequency_hz` for sample rate `sample_rate_hz`.
fn z_inv(frequency_hz: f64, sample_rate_hz: f64) -> C64 {
    C64::from_polar(1.0, -2.0 * PI * frequency_hz / sample_rate_hz)
}

/// A parameter of a filter that must be a positive finite number.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{name} = {}; allowed: {allowed}", crate::number::compact(*value))]
pub struct FilterError {
    /// Name of the parameter.
    pub name: &'static str,
    /// The value given.
    pub value: f64,
    /// What is allowed.
    pub allowed: String,
}

fn positive(name: &'static str, value: f64) -> Result<f64, FilterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FilterError {
            name,
            value,
            allowed: "a positive finite number".into(),
        })
    }
}

/// First-order section y/x = (b0 + b1 z⁻¹)/(1 + a1 z⁻¹), transposed direct form II.
#[derive(Clone, Debug, PartialEq)]
pub struct FirstOrder {
    /// Numerator coefficient of z⁰.
    pub b0: f64,
    /// Numerator coefficient of z⁻¹.
    pub b1: f64,
    /// Denominator coefficient of z⁻¹ (that of z⁰ is 1).
    pub a1: f64,
    state: f64,
}

impl FirstOrder {
    /// Tustin discretisation of (n0 + n1 s)/(d0 + d1 s) at sample period `h`: with c = 2/h,
    /// numerator (n0 + c n1) + (n0 − c n1) z⁻¹, denominator (d0 + c d1) + (d0 − c d1) z⁻¹.
    pub fn tustin(n0: f64, n1: f64, d0: f64, d1: f64, h: f64) -> Self {
        let c = 2.0 / h;
        let den = d0 + c * d1;
        Self {
            b0: (n0 + c * n1) / den,
            b1: (n0 - c * n1) / den,
            a1: (d0 - c * d1) / den,
            state: 0.0,
        }
    }

    /// One sample: output for input `x`.
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b0 * x + self.state;
        self.state = self.b1 * x - self.a1 * y;
        y
    }

    /// Sets the state so that a constant input `x` gives the output `y` from now on (the
    /// caller makes sure `y` is the steady value, `y = x·(b0 + b1)/(1 + a1)`, or accepts the
    /// transient).
    pub fn set_steady(&mut self, x: f64, y: f64) {
        self.state = y - self.b0 * x;
    }

    /// DC gain (b0 + b1)/(1 + a1).
    pub fn dc_gain(&self) -> f64 {
        (self.b0 + self.b1) / (1.0 + self.a1)
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.state = 0.0;
    }

    /// H(e^{jωh}).
    pub fn response(&self, frequency_hz: f64, sample_rate_hz: f64) -> C64 {
        let z = z_inv(frequency_hz, sample_rate_hz);
        (C64::from(self.b0) + z * self.b1) / (C64::from(1.0) + z * self.a1)
    }
}

/// Second-order section y/x = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²), transposed direct
/// form II.
#[derive(Clone, Debug, PartialEq)]
pub struct Biquad {
    /// Numerator coefficients b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator coefficients a1, a2 (a0 = 1).
    pub a: [f64; 2],
    s1: f64,
    s2: f64,
    /// Cut-off of the continuous prototype (Hz), for [`Biquad::continuous_response`].
    cutoff_hz: f64,
}

impl Biquad {
    /// Second-order Butterworth low-pass with −3 dB at `cutoff_hz` (prewarped Tustin): the
    /// prototype is H(s) = 1/(1 + √2 s/ω_c + s²/ω_c²), i.e. the damping 2ζ = √2 (the "relative
    /// damping of √2" of Otten et al. §IV-B). With Ω = tan(π f_c/f_s) and
    /// n = 1 + √2 Ω + Ω²: b = Ω²/n · (1, 2, 1), a1 = 2(Ω² − 1)/n, a2 = (1 − √2 Ω + Ω²)/n.
    pub fn butterworth_low_pass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, FilterError> {
        positive("cutoff_hz", cutoff_hz)?;
        positive("sample_rate_hz", sample_rate_hz)?;
        if cutoff_hz >= 0.5 * sample_rate_hz {
            return Err(FilterError {
                name: "cutoff_hz",
                value: cutoff_hz,
                allowed: format!("below the Nyquist frequency {} Hz", 0.5 * sample_rate_hz),
            });
        }
        let w = (PI * cutoff_hz / sample_rate_hz).tan();
        let n = 1.0 + SQRT_2 * w + w * w;
        let b0 = w * w / n;
        Ok(Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (w * w - 1.0) / n, (1.0 - SQRT_2 * w + w * w) / n],
            s1: 0.0,
            s2: 0.0,
            cutoff_hz,
        })
    }

    /// One sample: output for input `x`.
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a[0] * y + self.s2;
        self.s2 = self.b[2] * x - self.a[1] * y;
        y
    }

    /// DC gain Σb / (1 + Σa) (1 for the low-pass).
    pub fn dc_gain(&self) -> f64 {
        (self.b[0] + self.b[1] + self.b[2]) / (1.0 + self.a[0] + self.a[1])
    }

    /// State of the steady response to the constant input `x` (output `dc_gain · x`).
    pub fn set_steady(&mut self, x: f64) {
        let y = self.dc_gain() * x;
        self.s2 = self.b[2] * x - self.a[1] * y;
        self.s1 = y - self.b[0] * x;
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.s1 = 0.0;
        self.s2 = 0.0;
    }

    /// Cut-off of the continuous prototype (Hz).
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// H(e^{jωh}).
    pub fn response(&self, frequency_hz: f64, sample_rate_hz: f64) -> C64 {
        let z = z_inv(frequency_hz, sample_rate_hz);
        let num = C64::from(self.b[0]) + z * self.b[1] + z * z * self.b[2];
        let den = C64::from(1.0) + z * self.a[0] + z * z * self.a[1];
        num / den
    }

    /// The continuous prototype H(jω) = 1/(1 + √2 jω/ω_c − ω²/ω_c²).
    pub fn continuous_response(&self, frequency_hz: f64) -> C64 {
        let s = C64::new(0.0, frequency_hz / self.cutoff_hz);
        C64::from(1.0) / (C64::from(1.0) + s * SQRT_2 + s * s)
    }
}

/// Parameters of the lead-lag torque controller, eq. (12) of Otten et al. (2015):
/// C_τ(s) = k_i (1 + sT_i)/(sT_i) · kα (1 + sT)/(1 + sαT).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeadLagParams {
    /// Combined gain k_i·k (command unit per N·m; the paper: 60 mV/N·m). Only the product
    /// matters; the lag gain k_i is taken as 1.
    pub gain: f64,
    /// Lag time constant T_i (s); the paper: 8 ms.
    pub lag_time_constant_s: f64,
    /// Lead time constant T (s); the paper: 69 ms.
    pub lead_time_constant_s: f64,
    /// Lead ratio α, 0 < α < 1; the paper: 0.15 (peak phase lead at 1/(2πT√α) = 6 Hz).
    pub alpha: f64,
}

impl LeadLagParams {
    /// Checks gain and time constants positive and 0 < α < 1.
    pub fn validate(&self) -> Result<(), FilterError> {
        positive("gain", self.gain)?;
        positive("lag_time_constant_s", self.lag_time_constant_s)?;
        positive("lead_time_constant_s", self.lead_time_constant_s)?;
        if !(self.alpha > 0.0 && self.alpha < 1.0) {
            return Err(FilterError {
                name: "lead_alpha",
                value: self.alpha,
                allowed: "0 < α < 1 (a lead compensator)".into(),
            });
        }
        Ok(())
    }

    /// The continuous C_τ(jω).
    pub fn continuous_response(&self, frequency_hz: f64) -> C64 {
        let s = C64::new(0.0, 2.0 * PI * frequency_hz);
        let (ti, t, a) = (
            self.lag_time_constant_s,
            self.lead_time_constant_s,
            self.alpha,
        );
        let lag = (C64::from(1.0) + s * ti) / (s * ti);
        let lead = (C64::from(1.0) + s * t) / (C64::from(1.0) + s * (a * t)) * a;
        lag * lead * self.gain
    }

    /// Frequency of the peak phase lead 1/(2πT√α) (Hz).
    pub fn peak_lead_hz(&self) -> f64 {
        1.0 / (2.0 * PI * self.lead_time_constant_s * self.alpha.sqrt())
    }
}

/// The discrete lead-lag controller. The lag is a PI, u_lag = e + I/T_i, with the Tustin
/// integrator I_k = I_{k−1} + h/2 (e_k + e_{k−1}) — exactly the Tustin image of
/// (1 + sT_i)/(sT_i) — followed by the Tustin lead section gain·α(1 + sT)/(1 + sαT).
/// Anti-windup by conditional integration: when the output is clamped and the error pushes
/// further into the limit, the integrator keeps its previous value.
#[derive(Clone, Debug, PartialEq)]
pub struct LeadLag {
    params: LeadLagParams,
    h: f64,
    integral: f64,
    previous_error: f64,
    lead: FirstOrder,
}

impl LeadLag {
    /// The discrete controller at `sample_rate_hz` (Hz), states zero; Err if `params` is invalid.
    pub fn new(params: LeadLagParams, sample_rate_hz: f64) -> Result<Self, FilterError> {
        params.validate()?;
        let h = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        let (t, a) = (params.lead_time_constant_s, params.alpha);
        let lead = FirstOrder::tustin(params.gain * a, params.gain * a * t, 1.0, a * t, h);
        Ok(Self {
            params,
            h,
            integral: 0.0,
            previous_error: 0.0,
            lead,
        })
    }

    /// The continuous parameters.
    pub fn params(&self) -> &LeadLagParams {
        &self.params
    }

    /// One sample without limits.
    #[inline]
    pub fn step(&mut self, error: f64) -> f64 {
        self.step_limited(error, f64::NEG_INFINITY, f64::INFINITY)
    }

    /// One sample, the output clamped to [lo, hi] with conditional integration.
    #[inline]
    pub fn step_limited(&mut self, error: f64, lo: f64, hi: f64) -> f64 {
        let previous_integral = self.integral;
        let previous_lead = self.lead.clone();
        self.integral += 0.5 * self.h * (error + self.previous_error);
        let lag = error + self.integral / self.params.lag_time_constant_s;
        let u = self.lead.step(lag);
        let clamped = u.clamp(lo, hi);
        if clamped != u && (u - clamped) * error > 0.0 {
            // Winding further into the limit: undo this sample's integration.
            self.integral = previous_integral;
            self.lead = previous_lead;
            let lag = error + self.integral / self.params.lag_time_constant_s;
            self.lead.step(lag);
        }
        self.previous_error = error;
        clamped
    }

    /// The state of a steady output `u` at zero error (for a start at equilibrium).
    pub fn set_steady_output(&mut self, u: f64) {
        let lead_dc = self.lead.dc_gain();
        let lag = if lead_dc != 0.0 { u / lead_dc } else { 0.0 };
        self.integral = lag * self.params.lag_time_constant_s;
        self.previous_error = 0.0;
        self.lead.set_steady(lag, u);
    }

    /// Zero integrator, previous error and lead state.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.previous_error = 0.0;
        self.lead.reset();
    }

    /// The discrete C(e^{jωh}) = (1 + (h/2T_i)(1 + z⁻¹)/(1 − z⁻¹)) · lead(z).
    pub fn response(&self, frequency_hz: f64, sample_rate_hz: f64) -> C64 {
        let z = z_inv(frequency_hz, sample_rate_hz);
        let one = C64::from(1.0);
        let integ = (one + z) / (one - z) * (0.5 * self.h / self.params.lag_time_constant_s);
        (one + integ) * self.lead.response(frequency_hz, sample_rate_hz)
    }
}

/// Velocity from position: the derivative low-passed at `cutoff_hz`,
/// H(s) = s/(1 + s/ω_c), Tustin (Otten et al. §IV-C: "differentiated and low pass filtered
/// (10 Hz)").
#[derive(Clone, Debug, PartialEq)]
pub struct FilteredDerivative {
    section: FirstOrder,
    cutoff_hz: f64,
}

impl FilteredDerivative {
    /// Cut-off `cutoff_hz` (Hz) at `sample_rate_hz` (Hz), state zero; Err unless both are positive.
    pub fn new(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, FilterError> {
        positive("velocity_filter_Hz", cutoff_hz)?;
        let h = 1.0 / positive("sample_rate_hz", sample_rate_hz)?;
        let wc = 2.0 * PI * cutoff_hz;
        Ok(Self {
            section: FirstOrder::tustin(0.0, 1.0, 1.0, 1.0 / wc, h),
            cutoff_hz,
        })
    }

    /// One sample: velocity estimate for `position`.
    #[inline]
    pub fn step(&mut self, position: f64) -> f64 {
        self.section.step(position)
    }

    /// Steady state at rest at `position` (output 0).
    pub fn set_rest(&mut self, position: f64) {
        self.section.set_steady(position, 0.0);
    }

    /// The discrete response at `frequency_hz` for sample rate `sample_rate_hz`.
    pub fn response(&self, frequency_hz: f64, sample_rate_hz: f64) -> C64 {
        self.section.response(frequency_hz, sample_rate_hz)
    }

    /// The continuous prototype's response s/(1 + s/ω_c) at `frequency_hz`.
    pub fn continuous_response(&self, frequency_hz: f64) -> C64 {
        let s = C64::new(0.0, 2.0 * PI * frequency_hz);
        s / (C64::from(1.0) + s / (2.0 * PI * self.cutoff_hz))
    }
}

/// A delay line of `capacity` past samples; [`DelayLine::delayed`] reads `d` samples back with
/// linear interpolation between samples for a fractional `d` (exact for an integer `d`).
#[derive(Clone, Debug, PartialEq)]
pub struct DelayLine {
    buffer: Vec<f64>,
    head: usize,
}

impl DelayLine {
    /// Longest look-back a line holds (samples); the configuration's delays (≤ 0.1 s) stay far
    /// below it.
    pub const MAX_DELAY_SAMPLES: f64 = 1_048_576.0;

    /// A line that can look back up to `max_delay_samples` samples, taken within
    /// 0–[`DelayLine::MAX_DELAY_SAMPLES`] (a non-finite request as the maximum, a negative or NaN
    /// one as 0).
    pub fn new(max_delay_samples: f64, initial: f64) -> Self {
        let d = if max_delay_samples.is_nan() {
            0.0
        } else {
            max_delay_samples.clamp(0.0, Self::MAX_DELAY_SAMPLES)
        };
        let len = (d.ceil() as usize) + 2;
        Self {
            buffer: vec![initial; len],
            head: 0,
        }
    }

    /// Fills the past with `value`.
    pub fn fill(&mut self, value: f64) {
        self.buffer.fill(value);
    }

    /// Pushes the newest sample `x`, dropping the oldest.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.head = if self.head + 1 == self.buffer.len() {
            0
        } else {
            self.head + 1
        };
        self.buffer[self.head] = x;
    }

    /// The sample pushed `d` pushes ago (d = 0: the latest), interpolated for fractional d;
    /// `d` is clamped to the capacity.
    #[inline]
    pub fn delayed(&self, d: f64) -> f64 {
        let n = self.buffer.len();
        let d = d.clamp(0.0, (n - 2) as f64);
        let whole = d.floor() as usize;
        let frac = d - whole as f64;
        // k ≤ n − 1: the index wraps at most once.
        let at = |k: usize| {
            let i = self.head + n - k;
            self.buffer[if i >= n { i - n } else { i }]
        };
        if frac == 0.0 {
            at(whole)
        } else {
            (1.0 - frac) * at(whole) + frac * at(whole + 1)
        }
    }

    /// Integer look-back.
    #[inline]
    pub fn delayed_by(&self, d: usize) -> f64 {
        let n = self.buffer.len();
        self.buffer[(self.head + n - d.min(n - 1)) % n]
    }
}
