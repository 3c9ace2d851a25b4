//! Torque bandwidth by system identification (Otten et al. 2015, §V-A, Fig. 12, Table III).
//!
//! The input is a pseudo-random binary sequence (PRBS): a maximum-length sequence of a Fibonacci
//! linear-feedback shift register of n bits (period N = 2ⁿ − 1 samples, values ±amplitude,
//! flat power spectrum from f_s/N to f_s/2; the paper's 61 mHz – 0.5 kHz is n = 14 at 1 kHz).
//! After `transient_periods` periods are discarded, P periods are recorded and the frequency
//! response is the averaged cross-spectral estimate (Bendat & Piersol, *Random Data*, 4th ed.,
//! §9.1; Pintelon & Schoukens, *System Identification*, 2nd ed., §2.4)
//!
//! Ĥ(f_k) = Σ_p Y_p(f_k) R_p*(f_k) / Σ_p |R_p(f_k)|²,
//! γ²(f_k) = |Σ_p Y_p R_p*|² / (Σ_p |R_p|² · Σ_p |Y_p|²),
//!
//! with R_p, Y_p the DFTs of the reference and the measured torque over period p (an integer
//! number of periods: no window, no leakage). The coherence γ² is 1 for a noise-free linear
//! system in periodic steady state and drops with noise and period-to-period variation.
//!
//! Bandwidths: the −3 dB bandwidth is the lowest frequency where |Ĥ| falls to 10^(−3/20)
//! (−3 dB re 0 dB, the ideal torque loop) and the −90° bandwidth the lowest frequency where the
//! unwrapped phase reaches −90°, both read on Ĥ averaged into 50 logarithmic bands per decade
//! and interpolated linearly (dB or degrees against log f) between bands.

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use serde::Serialize;

/// Feedback taps (1-based bit positions) of maximal-length Fibonacci LFSRs x^n + … + 1
/// (Xilinx XAPP052, Table 3), for n = 2 … 20.
const TAPS: [&[u32]; 19] = [
    &[2, 1],
    &[3, 2],
    &[4, 3],
    &[5, 3],
    &[6, 5],
    &[7, 6],
    &[8, 6, 5, 4],
    &[9, 5],
    &[10, 7],
    &[11, 9],
    &[12, 6, 4, 1],
    &[13, 4, 3, 1],
    &[14, 5, 3, 1],
    &[15, 14],
    &[16, 15, 13, 4],
    &[17, 14],
    &[18, 11],
    &[19, 6, 2, 1],
    &[20, 17],
];

/// Invalid identification settings or data.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum IdentError {
    /// A PRBS order outside 2–20 bits; holds it.
    #[error("prbs_order = {0}; allowed: 2 to 20 bits")]
    Order(u32),
    /// A parameter outside its allowed range.
    #[error("{name} = {}; allowed: {allowed}", crate::number::compact(*value))]
    Parameter {
        /// Name of the parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A highest analysed frequency at or below the PRBS's lowest (no line to analyse).
    #[error(
        "max_frequency_Hz = {}; allowed: above the PRBS's lowest frequency, \
         rate/(2^prbs_order − 1) = {lowest_hz:.4} Hz, up to half the rate",
        crate::number::compact(*max_frequency_hz)
    )]
    EmptyBand {
        /// The highest analysed frequency given (Hz).
        max_frequency_hz: f64,
        /// The PRBS's lowest frequency (Hz).
        lowest_hz: f64,
    },
    /// Input and output lengths differ or are not a whole number of periods.
    #[error("input and output lengths differ or are not a whole number of periods")]
    Length,
}

/// One period of the maximum-length sequence of order n (2 ≤ n ≤ 20) as ±1.
pub fn prbs(order: u32) -> Result<Vec<f64>, IdentError> {
    if !(2..=20).contains(&order) {
        return Err(IdentError::Order(order));
    }
    let taps = TAPS[(order - 2) as usize];
    let n = (1usize << order) - 1;
    let mut state: u32 = 1;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(if state & 1 == 1 { 1.0 } else { -1.0 });
        let bit = taps
            .iter()
            .fold(0u32, |acc, &t| acc ^ (state >> (order - t)) & 1);
        state = (state >> 1) | (bit << (order - 1));
    }
    Ok(out)
}

/// A sampled single-input single-output system driven one sample at a time.
pub trait SisoSystem {
    /// Returns the output measured at the current sample, then applies `input` until the next.
    fn sample(&mut self, input: f64) -> f64;
}

/// An estimated frequency response.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Frequencies of the estimate (Hz), ascending.
    pub frequency_hz: Vec<f64>,
    /// |Ĥ| at each frequency (output per input).
    pub gain: Vec<f64>,
    /// Unwrapped phase (deg).
    pub phase_deg: Vec<f64>,
    /// Coherence γ² at each frequency, 0–1.
    pub coherence: Vec<f64>,
}

impl FrequencyResponse {
    /// 20 log₁₀ |Ĥ| (dB) at each frequency.
    pub fn gain_db(&self) -> impl Iterator<Item = f64> + '_ {
        self.gain.iter().map(|g| 20.0 * g.log10())
    }

    /// Lowest frequency where the gain falls to `level_db` (e.g. −3), interpolated linearly in
    /// dB against log f. `None` if it never does within the estimate.
    pub fn gain_crossing_hz(&self, level_db: f64) -> Option<f64> {
        let db: Vec<f64> = self.gain_db().collect();
        crossing(&self.frequency_hz, &db, level_db)
    }

    /// Lowest frequency where the phase reaches `phase_deg` (e.g. −90).
    pub fn phase_crossing_hz(&self, phase_deg: f64) -> Option<f64> {
        crossing(&self.frequency_hz, &self.phase_deg, phase_deg)
    }

    /// Mean coherence over the bins below `frequency_hz`.
    pub fn mean_coherence_below(&self, frequency_hz: f64) -> f64 {
        let v: Vec<f64> = self
            .frequency_hz
            .iter()
            .zip(&self.coherence)
            .filter(|(f, _)| **f <= frequency_hz)
            .map(|(_, c)| *c)
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    }

    /// Averages bins into `per_decade` logarithmically spaced bands (for plots): a smoothed
    /// Bode diagram.
    pub fn log_smoothed(&self, per_decade: usize) -> FrequencyResponse {
        let mut out = FrequencyResponse {
            frequency_hz: vec![],
            gain: vec![],
            phase_deg: vec![],
            coherence: vec![],
        };
        if self.frequency_hz.is_empty() || per_decade == 0 {
            return out;
        }
        let f0 = self.frequency_hz[0];
        let step = 10f64.powf(1.0 / per_decade as f64);
        let mut lo = f0;
        let mut k = 0;
        while k < self.frequency_hz.len() {
            let hi = lo * step;
            let start = k;
            while k < self.frequency_hz.len() && self.frequency_hz[k] < hi {
                k += 1;
            }
            if k > start {
                let n = (k - start) as f64;
                let mean = |v: &[f64]| v[start..k].iter().sum::<f64>() / n;
                out.frequency_hz.push(
                    (self.frequency_hz[start..k]
                        .iter()
                        .map(|f| f.ln())
                        .sum::<f64>()
                        / n)
                        .exp(),
                );
                out.gain.push(mean(&self.gain));
                out.phase_deg.push(mean(&self.phase_deg));
                out.coherence.push(mean(&self.coherence));
            }
            lo = hi;
        }
        out
    }
}

fn crossing(f: &[f64], y: &[f64], level: f64) -> Option<f64> {
    if y.first().is_none_or(|&y0| y0 <= level) {
        return None;
    }
    for k in 1..y.len() {
        if y[k] <= level {
            let (y0, y1) = (y[k - 1], y[k]);
            let w = if y1 != y0 {
                (y0 - level) / (y0 - y1)
            } else {
                0.0
            };
            let (l0, l1) = (f[k - 1].ln(), f[k].ln());
            return Some((l0 + w * (l1 - l0)).exp());
        }
    }
    None
}

/// The averaged FFT estimate from `input` and `output` made of `periods` whole periods of
/// length `period` (after any transient has been cut off), at `sample_rate_hz`. Bins 1 …
/// ⌊N/2⌋ up to `max_frequency_hz`.
pub fn estimate_response(
    input: &[f64],
    output: &[f64],
    period: usize,
    sample_rate_hz: f64,
    max_frequency_hz: f64,
) -> Result<FrequencyResponse, IdentError> {
    if period == 0
        || input.len() != output.len()
        || !input.len().is_multiple_of(period)
        || input.is_empty()
    {
        return Err(IdentError::Length);
    }
    let periods = input.len() / period;
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(period);
    let bins = period / 2;
    let mut syr = vec![Complex64::new(0.0, 0.0); bins + 1];
    let mut srr = vec![0.0; bins + 1];
    let mut syy = vec![0.0; bins + 1];
    let mut r = vec![Complex64::new(0.0, 0.0); period];
    let mut y = vec![Complex64::new(0.0, 0.0); period];
    for p in 0..periods {
        for k in 0..period {
            r[k] = Complex64::new(input[p * period + k], 0.0);
            y[k] = Complex64::new(output[p * period + k], 0.0);
        }
        fft.process(&mut r);
        fft.process(&mut y);
        for k in 1..=bins {
            syr[k] += y[k] * r[k].conj();
            srr[k] += r[k].norm_sqr();
            syy[k] += y[k].norm_sqr();
        }
    }
    let df = sample_rate_hz / period as f64;
    let mut out = FrequencyResponse {
        frequency_hz: vec![],
        gain: vec![],
        phase_deg: vec![],
        coherence: vec![],
    };
    let mut previous_phase = 0.0;
    let mut unwrap = 0.0;
    for k in 1..=bins {
        let f = k as f64 * df;
        if f > max_frequency_hz {
            break;
        }
        if srr[k] <= 0.0 {
            continue;
        }
        let h = syr[k] / srr[k];
        let raw = h.arg().to_degrees();
        if !out.phase_deg.is_empty() {
            let d = raw + unwrap - previous_phase;
            if d > 180.0 {
                unwrap -= 360.0;
            } else if d < -180.0 {
                unwrap += 360.0;
            }
        }
        let phase = raw + unwrap;
        previous_phase = phase;
        out.frequency_hz.push(f);
        out.gain.push(h.norm());
        out.phase_deg.push(phase);
        out.coherence.push(if syy[k] > 0.0 {
            syr[k].norm_sqr() / (srr[k] * syy[k])
        } else {
            0.0
        });
    }
    Ok(out)
}

/// Settings of a PRBS experiment.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PrbsSettings {
    /// PRBS register order n (period 2ⁿ − 1 samples), 2–20.
    pub order: u32,
    /// Periods recorded and averaged (the paper: 5).
    pub periods: usize,
    /// Periods run first and discarded (the transient).
    pub transient_periods: usize,
    /// Sample rate of the sequence (Hz).
    pub sample_rate_hz: f64,
    /// Highest frequency kept in the estimate (Hz).
    pub max_frequency_hz: f64,
}

impl PrbsSettings {
    /// Checks the order (2–20), at least one recorded period, a positive sample rate and a
    /// positive highest frequency.
    pub fn validate(&self) -> Result<(), IdentError> {
        if !(2..=20).contains(&self.order) {
            return Err(IdentError::Order(self.order));
        }
        if self.periods == 0 {
            return Err(IdentError::Parameter {
                name: "periods",
                value: 0.0,
                allowed: "at least 1 (the paper: 5)",
            });
        }
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return Err(IdentError::Parameter {
                name: "sample_rate_Hz",
                value: self.sample_rate_hz,
                allowed: "a positive rate",
            });
        }
        if !(self.max_frequency_hz.is_finite() && self.max_frequency_hz > 0.0) {
            return Err(IdentError::Parameter {
                name: "max_frequency_Hz",
                value: self.max_frequency_hz,
                allowed: "a positive frequency",
            });
        }
        let lowest_hz = self.sample_rate_hz / ((1usize << self.order) - 1) as f64;
        if self.max_frequency_hz <= lowest_hz {
            return Err(IdentError::EmptyBand {
                max_frequency_hz: self.max_frequency_hz,
                lowest_hz,
            });
        }
        Ok(())
    }

    /// Length of the whole experiment, transient included (s).
    pub fn duration_s(&self) -> f64 {
        ((1usize << self.order) - 1) as f64 * (self.periods + self.transient_periods) as f64
            / self.sample_rate_hz
    }
}

/// Drives `system` with ±`amplitude` PRBS and estimates its frequency response.
pub fn prbs_experiment<S: SisoSystem + ?Sized>(
    system: &mut S,
    amplitude: f64,
    settings: &PrbsSettings,
) -> Result<FrequencyResponse, IdentError> {
    settings.validate()?;
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(IdentError::Parameter {
            name: "amplitude",
            value: amplitude,
            allowed: "a positive amplitude",
        });
    }
    let sequence = prbs(settings.order)?;
    let n = sequence.len();
    for _ in 0..settings.transient_periods {
        for &s in &sequence {
            system.sample(amplitude * s);
        }
    }
    let mut input = Vec::with_capacity(n * settings.periods);
    let mut output = Vec::with_capacity(n * settings.periods);
    for _ in 0..settings.periods {
        for &s in &sequence {
            let r = amplitude * s;
            output.push(system.sample(r));
            input.push(r);
        }
    }
    estimate_response(
        &input,
        &output,
        n,
        settings.sample_rate_hz,
        settings.max_frequency_hz,
    )
}

/// Bandwidths of one amplitude (Table III layout).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandwidthResult {
    /// PRBS amplitude (N·m).
    pub amplitude_nm: f64,
    /// Lowest frequency where the gain falls to −3 dB (Hz); `None` if it never does.
    pub bandwidth_3db_hz: Option<f64>,
    /// Lowest frequency where the phase reaches −90° (Hz); `None` if it never does.
    pub bandwidth_90deg_hz: Option<f64>,
    /// Mean coherence up to the −3 dB bandwidth (or the whole estimate).
    pub mean_coherence: f64,
    /// The estimated frequency response.
    pub response: FrequencyResponse,
}

/// Bands per decade of the smoothed response on which the bandwidths are read: single-bin
/// outliers (harmonics of a saturating valve land on a few bins) cannot fake a crossing, and a
/// ±2.3 % band changes a smooth response's crossing by far less than the 2 % tolerance.
pub const BANDWIDTH_BANDS_PER_DECADE: usize = 50;

impl BandwidthResult {
    /// Bandwidths read on the response smoothed into [`BANDWIDTH_BANDS_PER_DECADE`] bands.
    pub fn from_response(amplitude_nm: f64, response: FrequencyResponse) -> Self {
        let smooth = response.log_smoothed(BANDWIDTH_BANDS_PER_DECADE);
        let b3 = smooth.gain_crossing_hz(-3.0);
        let b90 = smooth.phase_crossing_hz(-90.0);
        let upto = b3.unwrap_or(f64::INFINITY);
        Self {
            amplitude_nm,
            bandwidth_3db_hz: b3,
            bandwidth_90deg_hz: b90,
            mean_coherence: response.mean_coherence_below(upto),
            response,
        }
    }
}
