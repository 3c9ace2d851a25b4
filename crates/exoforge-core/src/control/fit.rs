//! Identification of the hydraulic torque-loop plant against measured bandwidths (Otten et al.
//! 2015, Table III): the effective dead time t_d (the Smith predictor's t̂_d follows it), the
//! valve's flow gain Q_r/U_fs and its saturation Q_r, and the spool overlap δ are chosen so that
//! the simulated fixed-output PRBS experiment reproduces, at every amplitude, the −3 dB and the
//! −90° bandwidths.
//!
//! Cost: Σ_amplitudes [ln(f₋₃/f₋₃*)² + ln(f₋₉₀/f₋₉₀*)²] (relative errors, both definitions
//! weighted alike; a bandwidth not reached costs ln(4)²). Minimised by Nelder–Mead (Nelder &
//! Mead 1965; the standard coefficients 1, 2, ½, ½) in the logarithms of the parameters, each
//! clamped to its configuration range; deterministic (same start, same result).

use super::config::ControlConfig;
use super::ident::{prbs_experiment, BandwidthResult, PrbsSettings};
use super::ControlError;

/// One row of the target table.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct BandwidthTarget {
    /// PRBS amplitude (N·m).
    #[serde(rename = "amplitude_Nm")]
    pub amplitude_nm: f64,
    /// Measured −3 dB bandwidth (Hz).
    #[serde(rename = "bandwidth_3dB_Hz")]
    pub bandwidth_3db_hz: f64,
    /// Measured −90° bandwidth (Hz).
    #[serde(rename = "bandwidth_90deg_Hz")]
    pub bandwidth_90deg_hz: f64,
}

/// The fitted plant parameters.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlantParameters {
    /// Effective dead time t_d = t̂_d (s).
    pub delay_s: f64,
    /// U_fs (V): with Q_r it sets the flow gain Q_r/U_fs.
    pub valve_full_scale_v: f64,
    /// Q_r (m³/s): the flow saturation.
    pub valve_rated_flow_m3_per_s: f64,
    /// δ (fraction of the spool stroke).
    pub valve_overlap: f64,
}

/// Lower and upper bounds of the search (inside the configuration ranges).
const BOUNDS: [(f64, f64); 4] = [(2e-4, 0.02), (0.05, 20.0), (1e-5, 5e-3), (1e-4, 0.3)];

impl PlantParameters {
    fn to_vec(self) -> [f64; 4] {
        [
            self.delay_s,
            self.valve_full_scale_v,
            self.valve_rated_flow_m3_per_s,
            self.valve_overlap.max(BOUNDS[3].0),
        ]
    }
    fn from_log(x: &[f64; 4]) -> Self {
        let v: Vec<f64> = x
            .iter()
            .zip(BOUNDS)
            .map(|(l, (lo, hi))| l.exp().clamp(lo, hi))
            .collect();
        Self {
            delay_s: v[0],
            valve_full_scale_v: v[1],
            valve_rated_flow_m3_per_s: v[2],
            valve_overlap: v[3],
        }
    }

    /// The configuration with these parameters on `actuator` (and its Smith predictor's t̂_d).
    pub fn apply(&self, config: &ControlConfig, actuator: &str) -> ControlConfig {
        let mut c = config.clone();
        if let Some(a) = c.actuators.get_mut(actuator) {
            a.delay_s = self.delay_s;
            a.valve_full_scale_v = Some(self.valve_full_scale_v);
            a.valve_rated_flow_m3_per_s = Some(self.valve_rated_flow_m3_per_s);
            a.valve_overlap = Some(self.valve_overlap);
            if let Some(tc) = &mut a.torque_controller {
                tc.estimated_delay_s = Some(self.delay_s);
            }
        }
        c
    }
}

/// The bandwidths of the configuration's `[bandwidth]` joint at the targets' amplitudes.
pub fn bandwidths(
    config: &ControlConfig,
    targets: &[BandwidthTarget],
    settings: &PrbsSettings,
) -> Result<Vec<BandwidthResult>, ControlError> {
    let scenario = config.build(true)?;
    let plan = scenario.bandwidth.as_ref().ok_or_else(|| {
        ControlError::invalid(
            "bandwidth",
            "missing",
            "a [bandwidth] table naming the joint",
        )
    })?;
    targets
        .iter()
        .map(|t| {
            let mut bench = scenario.torque_bench(plan.joint, plan.noise_nm)?;
            let r = prbs_experiment(&mut bench, t.amplitude_nm, settings)?;
            Ok(BandwidthResult::from_response(t.amplitude_nm, r))
        })
        .collect()
}

/// The cost of a set of results against the targets.
pub fn cost(results: &[BandwidthResult], targets: &[BandwidthTarget]) -> f64 {
    let miss = 4f64.ln().powi(2);
    let term = |got: Option<f64>, want: f64| got.map_or(miss, |g| (g / want).ln().powi(2));
    results
        .iter()
        .zip(targets)
        .map(|(r, t)| {
            term(r.bandwidth_3db_hz, t.bandwidth_3db_hz)
                + term(r.bandwidth_90deg_hz, t.bandwidth_90deg_hz)
        })
        .sum()
}

/// The outcome of [`fit`].
#[derive(Clone, Debug)]
pub struct FitResult {
    /// The best parameters found.
    pub parameters: PlantParameters,
    /// Their cost ([`cost`]).
    pub cost: f64,
    /// Simulated experiments run by the search.
    pub evaluations: usize,
    /// The bandwidths of the best parameters at every target amplitude.
    pub results: Vec<BandwidthResult>,
}

/// Fits the plant of `actuator` from `start`, at most `max_evaluations` simulated experiments
/// (each runs every target amplitude with `settings`).
pub fn fit(
    config: &ControlConfig,
    actuator: &str,
    targets: &[BandwidthTarget],
    start: PlantParameters,
    settings: &PrbsSettings,
    max_evaluations: usize,
) -> Result<FitResult, ControlError> {
    if !config.actuators.contains_key(actuator) {
        return Err(ControlError::invalid(
            "fit actuator",
            actuator,
            "an [actuator.NAME] of the file",
        ));
    }
    let evaluations = std::cell::Cell::new(0usize);
    let f = |x: &[f64; 4]| -> Result<f64, ControlError> {
        evaluations.set(evaluations.get() + 1);
        let c = PlantParameters::from_log(x).apply(config, actuator);
        Ok(cost(&bandwidths(&c, targets, settings)?, targets))
    };
    // Initial simplex: the start and a 30 % step in each log-parameter.
    let x0 = start.to_vec().map(f64::ln);
    let mut simplex: Vec<([f64; 4], f64)> = Vec::with_capacity(5);
    simplex.push((x0, f(&x0)?));
    for i in 0..4 {
        let mut x = x0;
        x[i] += 0.3;
        simplex.push((x, f(&x)?));
    }
    while evaluations.get() < max_evaluations {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if simplex[4].1 - simplex[0].1 < 1e-6 {
            break;
        }
        let mut centroid = [0.0; 4];
        for (x, _) in &simplex[..4] {
            for k in 0..4 {
                centroid[k] += x[k] / 4.0;
            }
        }
        let along = |t: f64| {
            let mut y = [0.0; 4];
            for k in 0..4 {
                y[k] = centroid[k] + t * (simplex[4].0[k] - centroid[k]);
            }
            y
        };
        let xr = along(-1.0);
        let fr = f(&xr)?;
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = f(&xe)?;
            simplex[4] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[3].1 {
            simplex[4] = (xr, fr);
        } else {
            let xc = if fr < simplex[4].1 {
                along(-0.5)
            } else {
                along(0.5)
            };
            let fc = f(&xc)?;
            if fc < fr.min(simplex[4].1) {
                simplex[4] = (xc, fc);
            } else {
                let best = simplex[0].0;
                for s in simplex.iter_mut().skip(1) {
                    for (x, b) in s.0.iter_mut().zip(best) {
                        *x = b + 0.5 * (*x - b);
                    }
                    s.1 = f(&s.0)?;
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let parameters = PlantParameters::from_log(&simplex[0].0);
    let results = bandwidths(&parameters.apply(config, actuator), targets, settings)?;
    Ok(FitResult {
        parameters,
        cost: simplex[0].1,
        results,
        evaluations: evaluations.get(),
    })
}
