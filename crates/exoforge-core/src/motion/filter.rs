//! Zero-lag Butterworth low-pass filtering and derivatives that do not amplify noise.
//!
//! * [`Butterworth::low_pass`] designs the digital filter exactly as SciPy's
//!   `scipy.signal.butter(N, fc, btype="low", fs=fs)` does (analog prototype poles
//!   −exp(iπm/2N), m = −N+1, −N+3, …, N−1; prewarping 4·tan(π·Wn/2) with Wn = fc/(fs/2);
//!   bilinear transform with fs = 2; expansion of zeros and poles into `b`, `a`).
//! * [`Butterworth::filtfilt`] is SciPy's `scipy.signal.filtfilt(b, a, x)` with its default
//!   arguments: odd extension of `padlen = 3·max(len(a), len(b)) = 3·(N+1)` samples at each end,
//!   forward pass started from `lfilter_zi(b, a)·ext[0]`, backward pass started from
//!   `lfilter_zi(b, a)·y[last]`, the padding cut off again.
//! * The cutoff of a two-pass filter is lower than the design cutoff: each pass is −3 dB there,
//!   so the pair is −6 dB. With `cutoff_correction` the design cutoff is raised so that the pair
//!   is −3 dB at the requested cutoff (Winter's correction, 0.802 for a 2nd-order filter).
//! * [`smooth_derivatives`]: filter, then second-order central differences.
//!
//! Why not the `butterworth` crate (0.1): its design is the same zpk construction as SciPy's and
//! its `bidirectional_with_padding(x, 3·(order+1))` reproduces `filtfilt` (the tests check it),
//! but it keeps `b` and `a` private (no way to read, check or document the coefficients), pads
//! by MATLAB's 3·order in `bidirectional`, takes `&Vec<f64>`, allocates several buffers per call
//! and panics on order 0. The design here is the same bilinear-transform recipe, written out in
//! ≈60 lines in NumPy's order of operations (bit-identical coefficients), with them public.

use super::Motion;
use std::f64::consts::PI;
use thiserror::Error;

/// Errors of the signal-processing functions. Indices are 0-based sample indices; functions
/// that work on a [`Motion`] wrap errors in [`SignalError::Channel`] to name the channel.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SignalError {
    /// A time sample not finite or not after the previous one.
    #[error("time sample {index} ({} s) is not finite or not after the previous one ({} s): time must strictly increase", crate::number::compact(*value), crate::number::compact(*previous))]
    Time {
        /// Index of the sample.
        index: usize,
        /// The time found (s).
        value: f64,
        /// The previous time (s).
        previous: f64,
    },
    /// A value that is NaN or infinite.
    #[error("sample {index} is {}: every value must be finite", crate::number::compact(*value))]
    NotFinite {
        /// Index of the sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A series whose length differs from the time base (or from the input).
    #[error("{found} values for {expected} time samples")]
    Length {
        /// Values given.
        found: usize,
        /// Samples expected.
        expected: usize,
    },
    /// Fewer samples than the operation needs.
    #[error("{found} samples, at least {needed} needed ({why})")]
    TooShort {
        /// Samples given.
        found: usize,
        /// Samples needed.
        needed: usize,
        /// What needs them.
        why: &'static str,
    },
    /// A parameter (order, rate, cutoff, step) outside its allowed range.
    #[error("{name} = {}: {allowed}", crate::number::compact(*value))]
    Parameter {
        /// Name of the parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// A time sample off the uniform grid by more than [`UNIFORM_TOLERANCE_STEPS`].
    #[error("time sample {index} ({value} s) is {offset_steps:.3} steps off the uniform grid {start} s + k·{step} s (allowed: {UNIFORM_TOLERANCE_STEPS} steps): resample onto a uniform time base first")]
    NotUniform {
        /// Index of the sample.
        index: usize,
        /// The time found (s).
        value: f64,
        /// First time of the grid (s).
        start: f64,
        /// Grid step (s).
        step: f64,
        /// Distance from the grid point, in steps.
        offset_steps: f64,
    },
    /// A time asked for outside the data (no extrapolation).
    #[error("time {time} s lies outside the data ({start} … {end} s): no extrapolation")]
    OutOfRange {
        /// The time asked for (s).
        time: f64,
        /// First time of the data (s).
        start: f64,
        /// Last time of the data (s).
        end: f64,
    },
    /// An error in a named channel of a [`Motion`].
    #[error("channel '{channel}': {source}")]
    Channel {
        /// Name of the channel.
        channel: String,
        /// The error in it.
        #[source]
        source: Box<SignalError>,
    },
}

impl SignalError {
    /// This error, naming `channel`.
    pub fn in_channel(self, channel: &str) -> Self {
        SignalError::Channel {
            channel: channel.to_string(),
            source: Box::new(self),
        }
    }

    pub(crate) fn parameter(name: &'static str, value: f64, allowed: impl Into<String>) -> Self {
        SignalError::Parameter {
            name,
            value,
            allowed: allowed.into(),
        }
    }
}

/// How far (in steps) a sample may lie from the uniform grid in [`uniform_step`]: time columns
/// rounded to a few decimals (OpenSim's 600 Hz `subject01_walk1_grf.mot` has 0.0017, 0.0033, …)
/// pass, a missing or duplicated sample does not.
pub const UNIFORM_TOLERANCE_STEPS: f64 = 0.1;

/// Highest filter order accepted: the transfer-function (b, a) form loses accuracy beyond it
/// (SciPy recommends second-order sections for high orders; biomechanics uses 2 or 4).
pub const MAX_ORDER: usize = 8;

/// Checks `times` (finite, strictly increasing, at least 2) and returns their step when they
/// lie on a uniform grid: step h = (t_last − t_first)/(n − 1), and every sample within
/// [`UNIFORM_TOLERANCE_STEPS`]·h of t_first + i·h.
pub fn uniform_step(times: &[f64]) -> Result<f64, SignalError> {
    check_times(times, 2)?;
    let n = times.len();
    let (start, step) = (times[0], (times[n - 1] - times[0]) / (n - 1) as f64);
    for (i, &t) in times.iter().enumerate() {
        let offset_steps = (t - (start + i as f64 * step)) / step;
        if offset_steps.abs() > UNIFORM_TOLERANCE_STEPS {
            return Err(SignalError::NotUniform {
                index: i,
                value: t,
                start,
                step,
                offset_steps,
            });
        }
    }
    Ok(step)
}

/// Checks that `times` are finite, strictly increasing and at least `needed`.
pub fn check_times(times: &[f64], needed: usize) -> Result<(), SignalError> {
    if times.len() < needed {
        return Err(SignalError::TooShort {
            found: times.len(),
            needed,
            why: "time base",
        });
    }
    let mut previous = f64::NEG_INFINITY;
    for (index, &value) in times.iter().enumerate() {
        if !value.is_finite() || value <= previous {
            return Err(SignalError::Time {
                index,
                value,
                previous,
            });
        }
        previous = value;
    }
    Ok(())
}

/// Checks that every value is finite.
pub fn check_finite(values: &[f64]) -> Result<(), SignalError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SignalError::NotFinite {
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// The factor C_N by which a two-pass (filtfilt) Butterworth filter of order N lowers the
/// −3 dB frequency of one pass, in the prewarped domain: |H|⁴ = ½ where
/// (Ω/Ω_c)^(2N) = √2 − 1, so C_N = (√2 − 1)^(1/(2N)). N = 2 gives 0.8022 (the "0.802" of
/// Winter 2009, ch. 3, for his dual-pass 2nd-order filter), N = 4 gives 0.8956.
pub fn dual_pass_correction(order: usize) -> f64 {
    (2f64.sqrt() - 1.0).powf(1.0 / (2.0 * order as f64))
}

/// A digital Butterworth low-pass filter in transfer-function form,
/// H(z) = (b₀ + b₁z⁻¹ + … + b_N z⁻ᴺ) / (1 + a₁z⁻¹ + … + a_N z⁻ᴺ).
#[derive(Clone, Debug, PartialEq)]
pub struct Butterworth {
    order: usize,
    sample_rate_hz: f64,
    cutoff_hz: f64,
    design_cutoff_hz: f64,
    b: Vec<f64>,
    a: Vec<f64>,
    zi: Vec<f64>,
    poles: Vec<(f64, f64)>,
    k: f64,
}

impl Butterworth {
    /// Designs an order-`order` low-pass filter (1 ≤ order ≤ [`MAX_ORDER`]) for data sampled at
    /// `sample_rate_hz`, with 0 < `cutoff_hz` < `sample_rate_hz`/2.
    ///
    /// `cutoff_correction = false`: the single-pass −3 dB frequency is `cutoff_hz` (SciPy's
    /// `butter(order, cutoff_hz, fs=sample_rate_hz)`); run twice by [`Self::filtfilt`] the
    /// gain at `cutoff_hz` is ½ (−6 dB) and the −3 dB frequency is lower (≈ 0.80·`cutoff_hz`
    /// for order 2).
    ///
    /// `cutoff_correction = true`: the filter is designed at the single-pass cutoff f_d with
    /// tan(π f_d / f_s) = tan(π f_c / f_s) / C_N ([`dual_pass_correction`]), so that the
    /// two-pass [`Self::filtfilt`] is −3 dB (gain 1/√2) exactly at `cutoff_hz`. For
    /// f_c ≪ f_s this is Winter's f_d ≈ f_c / 0.802 (order 2).
    pub fn low_pass(
        order: usize,
        cutoff_hz: f64,
        sample_rate_hz: f64,
        cutoff_correction: bool,
    ) -> Result<Self, SignalError> {
        if !(1..=MAX_ORDER).contains(&order) {
            return Err(SignalError::parameter(
                "order",
                order as f64,
                format!("1 to {MAX_ORDER}"),
            ));
        }
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(SignalError::parameter(
                "sample_rate_hz",
                sample_rate_hz,
                "a positive number of samples per second",
            ));
        }
        let nyquist = sample_rate_hz / 2.0;
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist) {
            return Err(SignalError::parameter(
                "cutoff_hz",
                cutoff_hz,
                format!("between 0 and the Nyquist frequency {nyquist} Hz, exclusive"),
            ));
        }
        let design_cutoff_hz = if cutoff_correction {
            sample_rate_hz / PI
                * ((PI * cutoff_hz / sample_rate_hz).tan() / dual_pass_correction(order)).atan()
        } else {
            cutoff_hz
        };
        let Design { b, a, poles, k } = butter_low_pass(order, design_cutoff_hz / nyquist);
        let zi = lfilter_zi(&b, &a);
        Ok(Self {
            order,
            sample_rate_hz,
            cutoff_hz,
            design_cutoff_hz,
            b,
            a,
            zi,
            poles,
            k,
        })
    }

    /// Filter order N (1–[`MAX_ORDER`]).
    pub fn order(&self) -> usize {
        self.order
    }

    /// Sample rate the filter was designed for (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// The cutoff asked for: the single-pass −3 dB frequency without correction, the two-pass
    /// one with it.
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// The single-pass cutoff the coefficients were designed for (= [`Self::cutoff_hz`] without
    /// correction).
    pub fn design_cutoff_hz(&self) -> f64 {
        self.design_cutoff_hz
    }

    /// Numerator b₀ … b_N.
    pub fn b(&self) -> &[f64] {
        &self.b
    }

    /// Denominator 1, a₁ … a_N.
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// Steady-state initial conditions of the transposed direct form II for a unit step input
    /// (SciPy's `lfilter_zi(b, a)`).
    pub fn zi(&self) -> &[f64] {
        &self.zi
    }

    /// SciPy's default `filtfilt` padding: 3·max(len(a), len(b)) = 3·(N + 1) samples per end.
    pub fn padlen(&self) -> usize {
        3 * (self.order + 1)
    }

    /// Single-pass magnitude |H(e^{iω})| at `frequency_hz` (ω = 2π f / f_s), from the zeros,
    /// poles and gain: |k|·|e^{iω} + 1|ᴺ / Π|e^{iω} − p_k| (accurate also where b and a
    /// cancel). The two-pass [`Self::filtfilt`] has magnitude |H|² and zero phase.
    pub fn gain(&self, frequency_hz: f64) -> f64 {
        let w = 2.0 * PI * frequency_hz / self.sample_rate_hz;
        let (s, c) = w.sin_cos();
        let zeros = (2.0 * (w / 2.0).cos()).abs().powi(self.order as i32);
        let poles: f64 = self
            .poles
            .iter()
            .map(|&(pr, pi)| (c - pr).hypot(s - pi))
            .product();
        self.k.abs() * zeros / poles
    }

    /// One causal pass from rest (SciPy's `lfilter(b, a, x)` without `zi`) into `out`.
    pub fn lfilter(&self, x: &[f64], out: &mut [f64]) -> Result<(), SignalError> {
        if out.len() != x.len() {
            return Err(SignalError::Length {
                found: out.len(),
                expected: x.len(),
            });
        }
        check_finite(x)?;
        let mut z = vec![0.0; self.order];
        for (o, &xi) in out.iter_mut().zip(x) {
            *o = self.step(&mut z, xi);
        }
        Ok(())
    }

    /// Zero-phase filtering, SciPy's `filtfilt(b, a, x)` with default arguments (see the module
    /// documentation): **odd extension** — the signal is extended at each end by
    /// `padlen = 3·(N+1)` samples mirrored through the end value (2·x₀ − x_k, k = padlen … 1
    /// before the start; 2·x_{n−1} − x_{n−1−k} after the end), the forward pass starts from the
    /// step-response steady state `zi·ext₀`, the backward pass from `zi·y_last`, and the padding
    /// is dropped. Needs more than `padlen` samples (as SciPy). Magnitude response |H|², zero
    /// phase; see [`Self::low_pass`] for the effective cutoff.
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, SignalError> {
        let mut out = vec![0.0; x.len()];
        self.filtfilt_into(x, &mut out)?;
        Ok(out)
    }

    /// [`Self::filtfilt`] into a caller's buffer (`out.len() == x.len()`); allocates only the
    /// filter state and the right-hand padding (O(N) numbers).
    pub fn filtfilt_into(&self, x: &[f64], out: &mut [f64]) -> Result<(), SignalError> {
        let (n, pad) = (x.len(), self.padlen());
        if out.len() != n {
            return Err(SignalError::Length {
                found: out.len(),
                expected: n,
            });
        }
        if n <= pad {
            return Err(SignalError::TooShort {
                found: n,
                needed: pad + 1,
                why: "filtfilt pads 3·(order+1) samples per end and needs more samples than that",
            });
        }
        check_finite(x)?;
        let mut z = vec![0.0; self.order];
        let mut tail = vec![0.0; pad];
        // Forward pass over [left padding, x, right padding]; the left padding's outputs are
        // not needed by the backward pass (it ends there), so they are not stored.
        let (first, last) = (x[0], x[n - 1]);
        let ext0 = 2.0 * first - x[pad];
        z.iter_mut()
            .zip(&self.zi)
            .for_each(|(zk, zik)| *zk = zik * ext0);
        for k in (1..=pad).rev() {
            self.step(&mut z, 2.0 * first - x[k]);
        }
        for (o, &xi) in out.iter_mut().zip(x) {
            *o = self.step(&mut z, xi);
        }
        for (i, t) in tail.iter_mut().enumerate() {
            *t = self.step(&mut z, 2.0 * last - x[n - 2 - i]);
        }
        // Backward pass from the end of the right padding, in place.
        let y_last = tail[pad - 1];
        z.iter_mut()
            .zip(&self.zi)
            .for_each(|(zk, zik)| *zk = zik * y_last);
        for &t in tail.iter().rev() {
            self.step(&mut z, t);
        }
        for o in out.iter_mut().rev() {
            *o = self.step(&mut z, *o);
        }
        Ok(())
    }

    /// One sample of the transposed direct form II, in SciPy's order of operations:
    /// y = z₀ + b₀x; z_k = z_{k+1} + b_{k+1}x − a_{k+1}y; z_{N−1} = b_N x − a_N y.
    #[inline]
    fn step(&self, z: &mut [f64], x: f64) -> f64 {
        let m = self.order;
        let y = z[0] + self.b[0] * x;
        for k in 0..m - 1 {
            z[k] = z[k + 1] + x * self.b[k + 1] - y * self.a[k + 1];
        }
        z[m - 1] = x * self.b[m] - y * self.a[m];
        y
    }
}

/// SciPy's `butter(order, wn, btype="low")` for a normalised cutoff 0 < wn < 1 (1 = Nyquist).
///
/// The operations follow NumPy/SciPy's order so that the coefficients come out bit-identical
/// (they do for every case of the SciPy 1.17 fixture): complex division by Smith's method (as
/// NumPy's `complex128` divide), the gain product left to right, and in the expansion of
/// poly(poles) the four real products of each complex multiply–add summed separately, as
/// NumPy's `convolve` does through BLAS `zdotu`. This matters for low cutoffs and high orders,
/// where one ulp in `a` moves the DC gain Σb/Σa by ~1e-12 and the filtered output of a 700 N
/// force by ~1e-9 N.
fn butter_low_pass(order: usize, wn: f64) -> Design {
    type C = (f64, f64);
    let mul = |(a, b): C, (c, d): C| -> C { (a * c - b * d, a * d + b * c) };
    let div = |(a, b): C, (c, d): C| -> C {
        if c.abs() >= d.abs() {
            let (rat, scl) = (d / c, 1.0 / (c + d * (d / c)));
            ((a + b * rat) * scl, (b - a * rat) * scl)
        } else {
            let (rat, scl) = (c / d, 1.0 / (d + c * (c / d)));
            ((a * rat + b) * scl, (b * rat - a) * scl)
        }
    };
    let n = order as f64;
    // buttap: poles −exp(iπm/2N), m = −N+1, −N+3, …, N−1 (unit circle, left half plane).
    // lp2lp_zpk: poles scaled by the prewarped cutoff ω = 2·fs·tan(π·wn/fs) with fs = 2, gain ωᴺ.
    let warped = 2.0 * 2.0 * (PI * wn / 2.0).tan();
    let analog: Vec<C> = (0..order)
        .map(|i| {
            let m = -n + 1.0 + 2.0 * i as f64;
            let (s, c) = (PI * m / (2.0 * n)).sin_cos();
            (-c * warped, -s * warped)
        })
        .collect();
    let gain = warped.powf(n);
    // bilinear_zpk with fs2 = 2·fs = 4: z = (4 + s)/(4 − s); the N zeros at infinity go to −1;
    // gain × real(1 / Π(4 − s)).
    let digital: Vec<C> = analog
        .iter()
        .map(|&(re, im)| div((4.0 + re, im), (4.0 - re, -im)))
        .collect();
    let product = analog
        .iter()
        .fold((1.0, 0.0), |acc, &(re, im)| mul(acc, (4.0 - re, -im)));
    let k = gain * div((1.0, 0.0), product).0;
    // zpk2tf: b = k·poly(−1, …, −1) = k·binomial(N, j) (exact integers); a = real(poly(poles)).
    let mut b = vec![1.0];
    for _ in 0..order {
        let mut next = vec![0.0; b.len() + 1];
        for (i, &c) in b.iter().enumerate() {
            next[i] += c;
            next[i + 1] += c;
        }
        b = next;
    }
    b.iter_mut().for_each(|c| *c *= k);
    let mut a: Vec<C> = vec![(1.0, 0.0)];
    for &(pr, pi) in &digital {
        let v = (-pr, -pi);
        let next = (0..=a.len())
            .map(|j| {
                // c_j = a_{j−1}·(−p) + a_j·1, as Σ re·re − Σ im·im, Σ re·im + Σ im·re.
                let terms = [
                    (j.checked_sub(1).map(|i| a[i]), v),
                    (a.get(j).copied(), (1.0, 0.0)),
                ];
                let (mut rr, mut ii, mut ri, mut ir) = (0.0, 0.0, 0.0, 0.0);
                for (x, y) in terms {
                    if let Some(x) = x {
                        rr += x.0 * y.0;
                        ii += x.1 * y.1;
                        ri += x.0 * y.1;
                        ir += x.1 * y.0;
                    }
                }
                (rr - ii, ri + ir)
            })
            .collect();
        a = next;
    }
    Design {
        b,
        a: a.iter().map(|c| c.0).collect(),
        poles: digital,
        k,
    }
}

/// A digital low-pass design: transfer-function coefficients, and the poles and gain (the N
/// zeros are at z = −1) for an accurate frequency response.
struct Design {
    b: Vec<f64>,
    a: Vec<f64>,
    poles: Vec<(f64, f64)>,
    k: f64,
}

/// SciPy's `lfilter_zi(b, a)` (a₀ = 1, equal lengths): the state of the transposed direct form
/// II after a unit step has settled, z_k = Σ_{j>k} (b_j − a_j·y) with y = Σb / Σa the DC gain.
/// (SciPy solves the equivalent linear system (I − Aᵀ) z = b₁… − a₁…·b₀ with LAPACK; the two
/// agree to rounding.)
fn lfilter_zi(b: &[f64], a: &[f64]) -> Vec<f64> {
    let m = b.len() - 1;
    let y = b.iter().sum::<f64>() / a.iter().sum::<f64>();
    let mut zi = vec![0.0; m];
    let mut acc = 0.0;
    for k in (0..m).rev() {
        acc += b[k + 1] - a[k + 1] * y;
        zi[k] = acc;
    }
    zi
}

/// Second-order central differences on a uniform step `step_s`: velocity
/// (x_{i+1} − x_{i−1})/2h, acceleration (x_{i+1} − 2x_i + x_{i−1})/h², and at the two ends the
/// one-sided second-order formulas (−3x₀ + 4x₁ − x₂)/2h and (2x₀ − 5x₁ + 4x₂ − x₃)/h² (mirrored
/// at the last sample). Exact for quadratics. Needs at least 4 samples.
///
/// On raw data these amplify noise (the velocity's gain is sin(ωh)/h, the acceleration's
/// 4 sin²(ωh/2)/h²): use [`smooth_derivatives`], which low-passes first.
pub fn central_differences(
    values: &[f64],
    step_s: f64,
    velocity: &mut [f64],
    acceleration: &mut [f64],
) -> Result<(), SignalError> {
    let n = values.len();
    if n < 4 {
        return Err(SignalError::TooShort {
            found: n,
            needed: 4,
            why: "second-order differences at the ends",
        });
    }
    if velocity.len() != n || acceleration.len() != n {
        return Err(SignalError::Length {
            found: velocity.len().min(acceleration.len()),
            expected: n,
        });
    }
    if !(step_s.is_finite() && step_s > 0.0) {
        return Err(SignalError::parameter(
            "step_s",
            step_s,
            "a positive time step",
        ));
    }
    let x = values;
    let (h, h2) = (step_s, step_s * step_s);
    for i in 1..n - 1 {
        velocity[i] = (x[i + 1] - x[i - 1]) / (2.0 * h);
        acceleration[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / h2;
    }
    velocity[0] = (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * h);
    velocity[n - 1] = (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * h);
    acceleration[0] = (2.0 * x[0] - 5.0 * x[1] + 4.0 * x[2] - x[3]) / h2;
    acceleration[n - 1] = (2.0 * x[n - 1] - 5.0 * x[n - 2] + 4.0 * x[n - 3] - x[n - 4]) / h2;
    Ok(())
}

/// A smoothed signal and its first two time derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothed {
    /// The low-passed samples (the input's unit).
    pub position: Vec<f64>,
    /// First time derivative (input unit/s).
    pub velocity: Vec<f64>,
    /// Second time derivative (input unit/s²).
    pub acceleration: Vec<f64>,
}

/// Derivatives that do not amplify noise: the samples are low-passed by `filter`
/// ([`Butterworth::filtfilt`], zero lag) and then differentiated by [`central_differences`].
/// Above the cutoff the filter's |H|² (falling as f^(−4N)) outweighs the differences' gain
/// (rising as f and f²), so the noise in the acceleration is bounded by the noise left near the
/// cutoff (Winter 2009, ch. 3). `times` must be uniform ([`uniform_step`]) at the filter's
/// sample rate (within 0.1 %).
pub fn smooth_derivatives(
    times: &[f64],
    values: &[f64],
    filter: &Butterworth,
) -> Result<Smoothed, SignalError> {
    if values.len() != times.len() {
        return Err(SignalError::Length {
            found: values.len(),
            expected: times.len(),
        });
    }
    let step = uniform_step(times)?;
    let rate = 1.0 / step;
    if ((rate - filter.sample_rate_hz()) / filter.sample_rate_hz()).abs() > 1e-3 {
        return Err(SignalError::parameter(
            "sample_rate_hz",
            filter.sample_rate_hz(),
            format!("the data are sampled at {rate} Hz: design the filter for that rate"),
        ));
    }
    let position = filter.filtfilt(values)?;
    let mut velocity = vec![0.0; values.len()];
    let mut acceleration = vec![0.0; values.len()];
    central_differences(&position, step, &mut velocity, &mut acceleration)?;
    Ok(Smoothed {
        position,
        velocity,
        acceleration,
    })
}

/// A copy of `motion` with every angle and position channel low-passed by `filter` and its
/// velocity and acceleration replaced by [`smooth_derivatives`]. Ground reactions and events are
/// kept as they are (filter forces separately if wanted). The time base must be uniform at the
/// filter's rate; errors name the channel.
pub fn smooth_motion(motion: &Motion, filter: &Butterworth) -> Result<Motion, SignalError> {
    let mut out = motion.clone();
    let channels = out.angles_rad.iter_mut().chain(out.positions_m.iter_mut());
    for (name, values) in channels {
        let s =
            smooth_derivatives(&motion.time_s, values, filter).map_err(|e| e.in_channel(name))?;
        *values = s.position;
        out.velocities.insert(name.clone(), s.velocity);
        out.accelerations.insert(name.clone(), s.acceleration);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correction_factor_is_winters_for_order_two() {
        assert!((dual_pass_correction(2) - 0.802).abs() < 5e-4);
    }

    #[test]
    fn filtfilt_keeps_constants_and_lines_away_from_the_ends() {
        let f = Butterworth::low_pass(4, 6.0, 100.0, false).unwrap();
        let y = f.filtfilt(&[2.5; 40]).unwrap();
        assert!(y.iter().all(|v| (v - 2.5).abs() < 1e-12), "{y:?}");
        // A ramp: the odd extension continues it, the start-up transient (zi assumes a constant
        // input) dies out inside the signal.
        let x: Vec<f64> = (0..300).map(|i| 2.0 + 0.1 * i as f64).collect();
        let y = f.filtfilt(&x).unwrap();
        for i in 100..200 {
            assert!((x[i] - y[i]).abs() < 1e-7, "{i}: {} {}", x[i], y[i]);
        }
    }
}
