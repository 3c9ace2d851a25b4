//! The inner torque loop of one series-elastic actuator (Otten et al. 2015, §IV-B, Fig. 9):
//! the lead-lag controller C_τ of eq. (12) with a Smith predictor (Smith 1957; the robust form
//! of Ingimundarson & Hägglund 2001) and a low-pass filtered disturbance estimate.
//!
//! At sample k, with the measured torque τ_k and the reference r_k:
//!
//! τ̂₀,k = Ĉ x̂_k                        (estimated plant P̂_mot without delay)
//! τ̂_k  = τ̂₀,k−d̂                         (the same, delayed by the estimated delay d̂ = t̂_d f_s)
//! τ̂_d,k = F(τ_k − τ̂_k)                   (disturbance and model error, F = 2nd-order Butterworth)
//! ē_k  = r_k − τ̂₀,k − τ̂_d,k
//! u_k  = C_τ(ē)_k, clamped to the actuator's command range
//! x̂_k+1 = Φ̂ x̂_k + Γ̂ u_k                 (P̂_mot discretised exactly for the held u)
//!
//! If P̂_mot and d̂ equal the plant and its delay and nothing disturbs it, τ_k = τ̂_k, the
//! disturbance estimate is zero, and the loop is the delay-free loop r → C_τ → P̂ with its
//! output shifted by the delay (the property asserted by `tests/control_smith.rs`). The
//! paper's text says the filtered disturbance is "added to the torque error"; with
//! ē = r − (τ̂₀ + τ̂_d) the measured torque enters with negative sign, which is the stable
//! arrangement of the Smith predictor — the sign in the paper refers to its block diagram.

use super::filters::{Biquad, DelayLine, FilterError, LeadLag, LeadLagParams};
use super::lti::DiscreteSs;

/// The Smith predictor's parts.
#[derive(Clone, Debug, PartialEq)]
pub struct SmithPredictor {
    /// The estimated plant P̂_mot without delay, discretised at the controller sample period.
    pub model: DiscreteSs,
    /// Estimated delay in samples d̂ (fractional: linear interpolation).
    pub delay_samples: f64,
    history: DelayLine,
    filter: Biquad,
}

impl SmithPredictor {
    /// `model` must be discretised at the controller's sample period; `filter_hz` is the
    /// cut-off of the disturbance-estimate low-pass (100 Hz in the paper).
    pub fn new(
        model: DiscreteSs,
        estimated_delay_s: f64,
        filter_hz: f64,
        sample_rate_hz: f64,
    ) -> Result<Self, FilterError> {
        if !(estimated_delay_s.is_finite() && estimated_delay_s >= 0.0) {
            return Err(FilterError {
                name: "estimated_delay_s",
                value: estimated_delay_s,
                allowed: "≥ 0 s".into(),
            });
        }
        let delay_samples = estimated_delay_s * sample_rate_hz;
        Ok(Self {
            model,
            delay_samples,
            history: DelayLine::new(delay_samples, 0.0),
            filter: Biquad::butterworth_low_pass(filter_hz, sample_rate_hz)?,
        })
    }
}

/// Lead-lag + optional Smith predictor, with command limits.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueLoop {
    controller: LeadLag,
    smith: Option<SmithPredictor>,
    command_limit: f64,
    /// The last predicted undelayed torque τ̂₀ and disturbance estimate τ̂_d (for logging).
    last_prediction: f64,
    last_disturbance: f64,
}

impl TorqueLoop {
    /// The controller with `params` at `sample_rate_hz` (Hz), an optional Smith predictor and the
    /// command saturation ±`command_limit` (V or N·m).
    pub fn new(
        params: LeadLagParams,
        sample_rate_hz: f64,
        smith: Option<SmithPredictor>,
        command_limit: f64,
    ) -> Result<Self, FilterError> {
        Ok(Self {
            controller: LeadLag::new(params, sample_rate_hz)?,
            smith,
            command_limit,
            last_prediction: 0.0,
            last_disturbance: 0.0,
        })
    }

    /// Whether the loop has a Smith predictor.
    pub fn has_smith_predictor(&self) -> bool {
        self.smith.is_some()
    }

    /// The lead-lag controller.
    pub fn controller(&self) -> &LeadLag {
        &self.controller
    }

    /// One controller sample: reference and measured torque (N·m) → command.
    #[inline]
    pub fn step(&mut self, reference: f64, measured: f64) -> f64 {
        let feedback = match &mut self.smith {
            Some(s) => {
                let predicted = s.model.output();
                s.history.push(predicted);
                let delayed = s.history.delayed(s.delay_samples);
                let disturbance = s.filter.step(measured - delayed);
                self.last_prediction = predicted;
                self.last_disturbance = disturbance;
                predicted + disturbance
            }
            None => measured,
        };
        let u = self.controller.step_limited(
            reference - feedback,
            -self.command_limit,
            self.command_limit,
        );
        if let Some(s) = &mut self.smith {
            s.model.update(u);
        }
        u
    }

    /// (τ̂₀, τ̂_d) of the last sample.
    pub fn prediction(&self) -> (f64, f64) {
        (self.last_prediction, self.last_disturbance)
    }

    /// Steady state holding `torque` with the steady command `u`: integrator at u, the model
    /// at its steady state for u (or at rest if it integrates), its history filled, the
    /// disturbance filter at the steady difference, so that the error is zero.
    pub fn set_steady(&mut self, torque: f64, u: f64, model_unit_state: Option<&[f64]>) {
        self.controller.set_steady_output(u);
        if let Some(s) = &mut self.smith {
            match model_unit_state {
                Some(x) if u != 0.0 => {
                    let scaled: Vec<f64> = x.iter().map(|v| v * u).collect();
                    s.model.set_state(&scaled);
                }
                _ => s.model.reset(),
            }
            let predicted = s.model.output();
            s.history.fill(predicted);
            s.filter.set_steady(torque - predicted);
            self.last_prediction = predicted;
            self.last_disturbance = torque - predicted;
        }
    }
}
