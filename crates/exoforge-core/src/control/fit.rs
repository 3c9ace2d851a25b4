//! Identification of the hydraulic torque-loop plant against measured bandwidths (Otten et al.
//! 2015, Table III): the effective dead time t_d and the Smith predictor's t̂_d, the gain of the
//! predictor's model, the valve's flow gain Q_r/U_fs and its rated flow Q_r, the spool overlap
//! δ (small amplitudes) and the lines' turbulent loss Δp_r (large amplitudes) are chosen so that
//! the simulated fixed-output PRBS experiment reproduces, at every amplitude, the −3 dB and the
//! −90° bandwidths.
//!
//! Cost: Σ_amplitudes w [ln(f₋₃/f₋₃*)² + ln(f₋₉₀/f₋₉₀*)²] (relative errors, both definitions
//! weighted alike, w the row's weight; a bandwidth not reached costs ln(4)²). Minimised by Nelder–Mead (Nelder &
//! Mead 1965; the standard coefficients 1, 2, ½, ½; [`nelder_mead`]) in the logarithms of the
//! parameters, each clamped to its search range; those the file lists as `fixed` keep their
//! values. Deterministic (same start, same result).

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
    /// Weight of the row's two terms in the cost, 0–1000 (default 1): the inverse variance of
    /// the measured values, relative to the other rows. A frequency-response estimate from n_d
    /// averages has a relative random error √(1 − γ²)/(|γ|√(2n_d)) in gain and that many
    /// radians in phase (Bendat & Piersol 2010, eqs. 9.52–9.53), so a row measured at
    /// coherence γ² weighs γ²/(1 − γ²) against the others'.
    #[serde(default = "unit_weight")]
    pub weight: f64,
}

fn unit_weight() -> f64 {
    1.0
}

impl BandwidthTarget {
    /// Checks the row: a positive amplitude and bandwidths, a weight in 0–1000.
    pub fn validate(&self, row: usize) -> Result<(), ControlError> {
        let key = |name: &str| format!("fit.targets[{row}].{name}");
        for (name, value, hi) in [
            ("amplitude_Nm", self.amplitude_nm, 1e4),
            ("bandwidth_3dB_Hz", self.bandwidth_3db_hz, 1e5),
            ("bandwidth_90deg_Hz", self.bandwidth_90deg_hz, 1e5),
        ] {
            if !(value > 0.0 && value <= hi) {
                return Err(ControlError::invalid(
                    key(name),
                    crate::number::compact(value),
                    format!("> 0 and ≤ {}", crate::number::compact(hi)),
                ));
            }
        }
        if !(0.0..=1000.0).contains(&self.weight) {
            return Err(ControlError::invalid(
                key("weight"),
                crate::number::compact(self.weight),
                "0–1000",
            ));
        }
        Ok(())
    }
}

/// The fitted parameters: the plant's, and the two of its Smith predictor's model that the
/// paper does not print (t̂_d and the model's gain scale).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PlantParameters {
    /// Effective dead time of the command t_d (s).
    pub delay_s: f64,
    /// The Smith predictor's dead time t̂_d (s).
    pub estimated_delay_s: f64,
    /// Gain of the Smith predictor's model over the linearised plant's ("chosen such that the
    /// output error is underestimated", §IV-B; no value printed).
    pub estimated_plant_gain_scale: f64,
    /// U_fs (V): with Q_r it sets the flow gain Q_r/U_fs.
    pub valve_full_scale_v: f64,
    /// Q_r (m³/s): the flow at full opening without load or line loss.
    pub valve_rated_flow_m3_per_s: f64,
    /// δ (fraction of the spool stroke).
    pub valve_overlap: f64,
    /// Δp_r (Pa): the lines' turbulent pressure loss at Q_r.
    pub line_pressure_drop_pa: f64,
}

/// Number of fitted parameters.
const N: usize = 7;

/// The parameters' configuration keys and the bounds of the search (inside the configuration
/// ranges), in the order of [`PlantParameters::values`].
pub const PARAMETERS: [(&str, f64, f64); N] = [
    ("delay_s", 2e-4, 0.02),
    ("torque_controller.estimated_delay_s", 2e-4, 0.02),
    ("torque_controller.estimated_plant_gain_scale", 0.1, 10.0),
    ("valve_full_scale_V", 0.05, 20.0),
    ("valve_rated_flow_m3_per_s", 1e-5, 5e-3),
    ("valve_overlap", 1e-4, 0.3),
    ("line_pressure_drop_at_rated_flow_Pa", 1e4, 1e9),
];

impl PlantParameters {
    /// The values in the order of [`PARAMETERS`].
    pub fn values(&self) -> [f64; N] {
        [
            self.delay_s,
            self.estimated_delay_s,
            self.estimated_plant_gain_scale,
            self.valve_full_scale_v,
            self.valve_rated_flow_m3_per_s,
            self.valve_overlap,
            self.line_pressure_drop_pa,
        ]
    }

    fn from_values(v: [f64; N]) -> Self {
        Self {
            delay_s: v[0],
            estimated_delay_s: v[1],
            estimated_plant_gain_scale: v[2],
            valve_full_scale_v: v[3],
            valve_rated_flow_m3_per_s: v[4],
            valve_overlap: v[5],
            line_pressure_drop_pa: v[6],
        }
    }

    /// The logarithms of the values, each first clamped into its search bounds.
    fn to_log(self) -> [f64; N] {
        let v = self.values();
        std::array::from_fn(|i| v[i].clamp(PARAMETERS[i].1, PARAMETERS[i].2).ln())
    }

    /// The values `config` gives `actuator` (the configuration's defaults where it is silent;
    /// t̂_d defaults to t_d as in the controller). None if there is no such actuator.
    pub fn from_config(config: &ControlConfig, actuator: &str) -> Option<Self> {
        let a = config.actuators.get(actuator)?;
        let tc = a.torque_controller.as_ref();
        Some(Self {
            delay_s: a.delay_s,
            estimated_delay_s: tc.and_then(|t| t.estimated_delay_s).unwrap_or(a.delay_s),
            estimated_plant_gain_scale: tc.map_or(1.0, |t| t.estimated_plant_gain_scale),
            valve_full_scale_v: a.valve_full_scale_v.unwrap_or(10.0),
            valve_rated_flow_m3_per_s: a.valve_rated_flow_m3_per_s.unwrap_or(1e-4),
            valve_overlap: a.valve_overlap.unwrap_or(0.0),
            line_pressure_drop_pa: a.line_pressure_drop_pa.unwrap_or(0.0),
        })
    }

    /// The configuration with these parameters on `actuator` and its torque controller.
    pub fn apply(&self, config: &ControlConfig, actuator: &str) -> ControlConfig {
        let mut c = config.clone();
        if let Some(a) = c.actuators.get_mut(actuator) {
            a.delay_s = self.delay_s;
            a.valve_full_scale_v = Some(self.valve_full_scale_v);
            a.valve_rated_flow_m3_per_s = Some(self.valve_rated_flow_m3_per_s);
            a.valve_overlap = Some(self.valve_overlap);
            a.line_pressure_drop_pa = Some(self.line_pressure_drop_pa);
            if let Some(tc) = &mut a.torque_controller {
                tc.estimated_delay_s = Some(self.estimated_delay_s);
                tc.estimated_plant_gain_scale = self.estimated_plant_gain_scale;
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

/// The cost of a set of results against the targets, each row's terms times its weight.
pub fn cost(results: &[BandwidthResult], targets: &[BandwidthTarget]) -> f64 {
    let miss = 4f64.ln().powi(2);
    let term = |got: Option<f64>, want: f64| got.map_or(miss, |g| (g / want).ln().powi(2));
    results
        .iter()
        .zip(targets)
        .map(|(r, t)| {
            t.weight
                * (term(r.bandwidth_3db_hz, t.bandwidth_3db_hz)
                    + term(r.bandwidth_90deg_hz, t.bandwidth_90deg_hz))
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
    /// The names of the parameters searched (the others were held at their start values).
    pub free: Vec<&'static str>,
}

/// Fits the plant of `actuator` from `start`, at most `max_evaluations` simulated experiments
/// (each runs every target amplitude with `settings`). The parameters named in `fixed` (names
/// of [`PARAMETERS`]) keep their `start` values exactly (an overlap of 0 stays 0, which the
/// logarithmic search cannot represent); the search runs over the others.
pub fn fit(
    config: &ControlConfig,
    actuator: &str,
    targets: &[BandwidthTarget],
    start: PlantParameters,
    fixed: &[String],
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
    for (row, t) in targets.iter().enumerate() {
        t.validate(row)?;
    }
    let free = free_parameters(fixed)?;
    let start_values = start.values();
    let log_start = start.to_log();
    let parameters_at = |x: &[f64]| {
        let mut v = start_values;
        for (&i, &xi) in free.iter().zip(x) {
            v[i] = xi.exp().clamp(PARAMETERS[i].1, PARAMETERS[i].2);
        }
        PlantParameters::from_values(v)
    };
    let x0: Vec<f64> = free.iter().map(|&i| log_start[i]).collect();
    let search = nelder_mead(
        |x| {
            let c = parameters_at(x).apply(config, actuator);
            Ok::<_, ControlError>(cost(&bandwidths(&c, targets, settings)?, targets))
        },
        &x0,
        0.3,
        1e-6,
        max_evaluations,
    )?;
    let parameters = parameters_at(&search.x);
    let results = bandwidths(&parameters.apply(config, actuator), targets, settings)?;
    Ok(FitResult {
        parameters,
        cost: search.cost,
        results,
        evaluations: search.evaluations,
        free: free.iter().map(|&i| PARAMETERS[i].0).collect(),
    })
}

/// Indices into [`PARAMETERS`] of those not named in `fixed`; Err for an unknown name or if
/// none is left.
pub(crate) fn free_parameters(fixed: &[String]) -> Result<Vec<usize>, ControlError> {
    let names = || {
        PARAMETERS
            .iter()
            .map(|p| p.0)
            .collect::<Vec<_>>()
            .join(", ")
    };
    for name in fixed {
        if !PARAMETERS.iter().any(|p| p.0 == name) {
            return Err(ControlError::invalid(
                "fit.fixed",
                name,
                format!("names of the fitted parameters: {}", names()),
            ));
        }
    }
    let free: Vec<usize> = (0..N)
        .filter(|&i| !fixed.iter().any(|f| f == PARAMETERS[i].0))
        .collect();
    if free.is_empty() {
        return Err(ControlError::invalid(
            "fit.fixed",
            fixed.join(", "),
            "at least one parameter left free",
        ));
    }
    Ok(free)
}

/// The outcome of [`nelder_mead`].
#[derive(Clone, Debug, PartialEq)]
pub struct Minimum {
    /// The best point found.
    pub x: Vec<f64>,
    /// f there.
    pub cost: f64,
    /// Calls of f.
    pub evaluations: usize,
}

/// Minimises `f` over ℝⁿ by the Nelder–Mead simplex method (Nelder & Mead 1965; reflection 1,
/// expansion 2, contraction ½, shrink ½), from the simplex x₀, x₀ + `step`·e_i. Stops when the
/// simplex's costs agree within `tolerance` or after `max_evaluations` calls of `f` (the
/// simplex's n + 1 first, whatever the limit). Deterministic; the first error of `f` ends it.
pub fn nelder_mead<E>(
    mut f: impl FnMut(&[f64]) -> Result<f64, E>,
    x0: &[f64],
    step: f64,
    tolerance: f64,
    max_evaluations: usize,
) -> Result<Minimum, E> {
    let n = x0.len();
    let evaluations = std::cell::Cell::new(0usize);
    let mut eval = |x: &[f64]| {
        evaluations.set(evaluations.get() + 1);
        f(x)
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.to_vec(), eval(x0)?));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let fx = eval(&x)?;
        simplex.push((x, fx));
    }
    let mut centroid = vec![0.0; n];
    loop {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        if n == 0 || simplex[n].1 - simplex[0].1 < tolerance || evaluations.get() >= max_evaluations
        {
            break;
        }
        centroid.fill(0.0);
        for (x, _) in &simplex[..n] {
            for (c, xk) in centroid.iter_mut().zip(x) {
                *c += xk / n as f64;
            }
        }
        let worst = simplex[n].0.clone();
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&worst)
                .map(|(c, w)| c + t * (w - c))
                .collect()
        };
        let xr = along(-1.0);
        let fr = eval(&xr)?;
        if fr < simplex[0].1 {
            let xe = along(-2.0);
            let fe = eval(&xe)?;
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let xc = if fr < simplex[n].1 {
                along(-0.5)
            } else {
                along(0.5)
            };
            let fc = eval(&xc)?;
            if fc < fr.min(simplex[n].1) {
                simplex[n] = (xc, fc);
            } else {
                let best = simplex[0].0.clone();
                for s in simplex.iter_mut().skip(1) {
                    for (x, b) in s.0.iter_mut().zip(&best) {
                        *x = b + 0.5 * (*x - b);
                    }
                    s.1 = eval(&s.0)?;
                }
            }
        }
    }
    let (x, cost) = simplex.swap_remove(0);
    Ok(Minimum {
        x,
        cost,
        evaluations: evaluations.get(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's function, minimum 0 at (1, 1) (Rosenbrock 1960): the classic test of a
    /// simplex search along a curved valley.
    #[test]
    fn nelder_mead_finds_rosenbrocks_minimum() {
        let rosenbrock =
            |x: &[f64]| Ok::<_, ()>((1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2));
        let m = nelder_mead(rosenbrock, &[-1.2, 1.0], 0.5, 1e-14, 2000).unwrap();
        assert!(
            (m.x[0] - 1.0).abs() < 1e-4 && (m.x[1] - 1.0).abs() < 1e-4,
            "{m:?}"
        );
        assert!(m.cost < 1e-8, "{m:?}");
        assert!(m.evaluations < 2000, "{m:?}");
    }

    /// A separable quadratic in five dimensions: the minimiser (1, 2, 3, 4, 5) to 1e-4, and the
    /// evaluation limit is honoured.
    #[test]
    fn nelder_mead_minimises_a_quadratic_and_stops_at_the_limit() {
        let f = |x: &[f64]| {
            Ok::<_, ()>(
                x.iter()
                    .enumerate()
                    .map(|(i, v)| (i as f64 + 1.0) * (v - (i as f64 + 1.0)).powi(2))
                    .sum(),
            )
        };
        let m = nelder_mead(f, &[0.0; 5], 1.0, 1e-16, 5000).unwrap();
        for (i, v) in m.x.iter().enumerate() {
            assert!((v - (i as f64 + 1.0)).abs() < 1e-4, "{m:?}");
        }
        let short = nelder_mead(f, &[0.0; 5], 1.0, 1e-16, 20).unwrap();
        // The limit is checked between iterations: at most one iteration (≤ n + 2 calls) over.
        assert!(
            short.evaluations >= 20 && short.evaluations <= 20 + 7,
            "{short:?}"
        );
        assert!(short.cost < f(&[0.0; 5]).unwrap());
    }

    #[test]
    fn fixed_names_must_be_fitted_parameters_and_leave_one_free() {
        assert_eq!(free_parameters(&[]).unwrap(), (0..N).collect::<Vec<_>>());
        let free = free_parameters(&["valve_overlap".into()]).unwrap();
        assert_eq!(free, vec![0, 1, 2, 3, 4, 6]);
        let e = free_parameters(&["valve_gain".into()])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fit.fixed") && e.contains("valve_gain") && e.contains("valve_overlap"),
            "{e}"
        );
        let all: Vec<String> = PARAMETERS.iter().map(|p| p.0.to_string()).collect();
        assert!(free_parameters(&all)
            .unwrap_err()
            .to_string()
            .contains("at least one"));
    }
}
