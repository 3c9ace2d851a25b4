//! The practitioner's summary of a hydraulic design (`design --actuation hydraulic`): per joint
//! the actuator and its energy per stride, the supply of both legs (mean and peak flow, the
//! accumulator that lets a pump deliver only the mean), the battery for a walking time, the
//! worn mass budget, and per joint the other hydraulic technology — a rotary vane motor on the
//! joint's axis, as the LIMPACT's — with its checks and energy. docs/hydraulics.md.
//!
//! Energy from a constant-pressure supply (a pump with a relief valve or an accumulator, servo
//! valves at the joints): the supply delivers every joint's flow at the supply pressure p_s
//! whatever the load needs, the rest is throttled in the valve (Merritt 1967, Hydraulic Control
//! Systems, §5.5: valve-controlled actuators), so E_supply = p_s ∮ΣQ dt. A supply that followed
//! the load's pressure (load sensing) would draw E_load = ∮Σ p_req Q dt, the lower bound of any
//! valve-controlled layout. The battery figure is E_supply at the walking time, pump and motor
//! losses excluded (a lower bound).

use super::summary::{frame_items, payload_item, EnergyOptions, MassItem, ENERGY_DENSITY_SOURCE};
use super::DesignModel;
use crate::hydraulic::{HydraulicDemand, JointResult, LegHydraulics};
use serde::Serialize;

/// One joint's actuator and its energy per stride (one leg).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HydraulicJointSummary {
    /// The joint's name.
    pub joint: String,
    /// "cylinder" or "rotary".
    pub kind: &'static str,
    /// The size and where it came from (bore × rod, displacement; given, catalog or sized).
    pub size: String,
    /// ∮ τ q̇⁺ dt of the demand (J).
    pub positive_work_j: f64,
    /// p_s ∮ Q dt (J): drawn from a constant-pressure supply.
    pub supply_energy_j: f64,
    /// ∮ p_req Q dt (J): what a load-following supply would draw.
    pub load_energy_j: f64,
    /// ∮ Q dt / stride duration (m³/s).
    pub mean_flow_m3ps: f64,
    /// Peak flow of the actuator (m³/s).
    pub peak_flow_m3ps: f64,
    /// The other technology at this joint (a rotary vane motor for a cylinder), if evaluated.
    pub alternative: Option<HydraulicAlternative>,
}

/// Another actuator for the same joint and demand, checked the same way.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HydraulicAlternative {
    /// "cylinder" or "rotary".
    pub kind: &'static str,
    /// The size and where it came from, as in [`HydraulicJointSummary::size`].
    pub size: String,
    /// The catalog part's sourced mass (kg), if it is one.
    pub mass_kg: Option<f64>,
    /// Whether it fails no check.
    pub passes: bool,
    /// The checks it fails, as sentences.
    pub failing: Vec<String>,
    /// p_s ∮ Q dt (J, one leg).
    pub supply_energy_j: f64,
}

/// The hydraulic practitioner's summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HydraulicSummary {
    /// One per hydraulic joint of the leg.
    pub joints: Vec<HydraulicJointSummary>,
    /// Supply pressure p_s (Pa).
    pub supply_pa: f64,
    /// The stride's duration (s).
    pub stride_duration_s: f64,
    /// 3600 s / stride duration.
    pub strides_per_hour: f64,
    /// Mean flow of both legs, the other one half a stride later (m³/s).
    pub mean_flow_m3ps: f64,
    /// Peak flow of both legs (m³/s).
    pub peak_flow_m3ps: f64,
    /// Swing of ∫(Q − Q̄) dt over the stride (m³): the accumulator volume that lets a pump
    /// deliver the mean flow only.
    pub accumulator_volume_m3: f64,
    /// p_s Q̄ (W): the pump's hydraulic power with the accumulator.
    pub pump_power_mean_w: f64,
    /// p_s Q_peak (W): the pump's hydraulic power without it.
    pub pump_power_peak_w: f64,
    /// p_s ∮ΣQ dt, both legs, per stride (J): drawn from the constant-pressure supply.
    pub supply_energy_per_stride_j: f64,
    /// ∮Σ p_req Q dt, both legs, per stride (J): what a load-following supply would draw.
    pub load_energy_per_stride_j: f64,
    /// ∮ τ q̇⁺ dt of the demand, both legs, per stride (J).
    pub positive_work_per_stride_j: f64,
    /// The walking time and battery energy density the battery figures use.
    pub options: EnergyOptions,
    /// E_supply for the walking time (Wh) and its cells: lower bounds (pump and motor losses
    /// excluded).
    pub battery_energy_wh: f64,
    /// Cell mass of that battery at `options.energy_density_wh_per_kg` (kg).
    pub battery_cell_mass_kg: f64,
    /// Where the energy density comes from.
    pub energy_density_source: &'static str,
    /// What is known of the worn mass (both legs): frames and payload; the actuators' masses
    /// are not (see `notes`).
    pub mass_budget: Vec<MassItem>,
    /// Sum of `mass_budget` (kg).
    pub known_worn_mass_kg: f64,
    /// The exoskeleton's payload, both legs (kg; 0 without one).
    pub payload_kg: f64,
    /// The energy, battery and mass assumptions, in words.
    pub notes: Vec<String>,
}

/// Linear interpolation of the periodic series `v` (samples at `t`, period `period_s`) at `x`.
fn periodic_at(t: &[f64], v: &[f64], period_s: f64, x: f64) -> f64 {
    let t0 = t[0];
    let x = t0 + (x - t0).rem_euclid(period_s);
    let k = t.partition_point(|&ti| ti <= x).saturating_sub(1);
    let (ta, va) = (t[k], v[k]);
    let (tb, vb) = match t.get(k + 1) {
        Some(&tb) => (tb, v[k + 1]),
        None => (t0 + period_s, v[0]),
    };
    if tb > ta {
        va + (vb - va) * (x - ta) / (tb - ta)
    } else {
        va
    }
}

/// Both legs' flow at each sample time: this leg's plus the other's half a stride later.
pub fn both_legs(t: &[f64], flow: &[f64], period_s: f64) -> Vec<f64> {
    t.iter()
        .zip(flow)
        .map(|(&ti, &q)| q + periodic_at(t, flow, period_s, ti + 0.5 * period_s))
        .collect()
}

/// Mean flow, peak flow and accumulator volume of a periodic flow demand `q` (m³/s), each sample
/// standing for `weight_s`: V = max − min of ∫₀ᵗ (q − q̄) dt.
pub fn supply_sizing(q: &[f64], weight_s: &[f64]) -> (f64, f64, f64) {
    let period: f64 = weight_s.iter().sum();
    let mean = q.iter().zip(weight_s).map(|(q, w)| q * w).sum::<f64>() / period;
    let peak = q.iter().cloned().fold(0.0, f64::max);
    let (mut v, mut lo, mut hi) = (0.0f64, 0.0f64, 0.0f64);
    for (q, w) in q.iter().zip(weight_s) {
        v += (q - mean) * w;
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (mean, peak, hi - lo)
}

/// How a joint's actuator is sized, in words.
fn size_text(j: &JointResult) -> String {
    match (&j.size, j.displacement) {
        (Some(s), _) => format!(
            "bore {:.1} mm, rod {:.1} mm ({})",
            1e3 * s.bore_m,
            1e3 * s.rod_m,
            j.source
        ),
        (None, Some(d)) => format!("displacement {:.2} cm³/rad ({})", 1e6 * d, j.source),
        (None, None) => j.source.clone(),
    }
}

impl DesignModel {
    /// The practitioner's summary of the hydraulic evaluation `leg` of this design's `demand`,
    /// with `alternative` the same demand on the other technology (evaluated with
    /// `LegInputs::rotary_at_every_joint`).
    pub fn hydraulic_summary(
        &self,
        demand: &HydraulicDemand,
        leg: &LegHydraulics,
        alternative: Option<&LegHydraulics>,
        options: &EnergyOptions,
    ) -> HydraulicSummary {
        let exo = self.exo_with(&vec![None; self.joints.len()]);
        let profiles = &demand.profiles;
        let weight = &self.prepared.cycle.weight_s;
        let period: f64 = weight.iter().sum();
        let time = self.prepared.motion.stride_time_s();
        let ps = leg.supply_pa;
        let n = weight.len();
        let mut total = vec![0.0; n];
        let joints: Vec<HydraulicJointSummary> = leg
            .joints
            .iter()
            .map(|j| {
                let positive = self
                    .joints
                    .iter()
                    .zip(profiles)
                    .find(|(d, _)| d.name == j.name)
                    .map_or(0.0, |(_, p)| p.requirements().positive_work_j);
                let (mut volume, mut load) = (0.0, 0.0);
                for i in 0..n {
                    let q = j.flow_m3ps.get(i).copied().unwrap_or(0.0);
                    total[i] += q;
                    volume += q * weight[i];
                    load += j.pressure_pa.get(i).copied().unwrap_or(0.0) * q * weight[i];
                }
                let alternative = alternative
                    .and_then(|a| a.joints.iter().find(|x| x.name == j.name))
                    .map(|a| {
                        let failing: Vec<String> = a
                            .checks
                            .iter()
                            .filter(|c| c.starts_with("FAIL"))
                            .cloned()
                            .collect();
                        let volume: f64 = a.flow_m3ps.iter().zip(weight).map(|(q, w)| q * w).sum();
                        HydraulicAlternative {
                            kind: a.kind,
                            size: size_text(a),
                            mass_kg: a.mass_kg,
                            passes: failing.is_empty(),
                            failing,
                            supply_energy_j: ps * volume,
                        }
                    });
                HydraulicJointSummary {
                    joint: j.name.clone(),
                    kind: j.kind,
                    size: size_text(j),
                    alternative,
                    positive_work_j: positive,
                    supply_energy_j: ps * volume,
                    load_energy_j: load,
                    mean_flow_m3ps: volume / period,
                    peak_flow_m3ps: j.peak_flow_m3ps,
                }
            })
            .collect();
        let both = both_legs(time, &total, period);
        let (mean, peak, accumulator) = supply_sizing(&both, weight);
        let both_sum =
            |f: fn(&HydraulicJointSummary) -> f64| 2.0 * joints.iter().map(f).sum::<f64>();
        let supply_energy = both_sum(|j| j.supply_energy_j);
        let load_energy = both_sum(|j| j.load_energy_j);
        let positive_work = both_sum(|j| j.positive_work_j);
        let strides_per_hour = 3600.0 / period;
        let battery_energy_wh = supply_energy * strides_per_hour * options.walking_time_h / 3600.0;
        let mut mass_budget = frame_items(&exo);
        mass_budget.extend(payload_item(&exo));
        let payload_kg = exo.payload.as_ref().map_or(0.0, |p| 2.0 * p.mass_kg);
        let known_worn_mass_kg = mass_budget.iter().map(|m| m.mass_kg).sum();
        let notes = vec![
            format!(
                "energy: a constant-pressure supply at {:.2} MPa delivers every joint's flow at that pressure, the valves throttle the rest (Merritt 1967 §5.5); a load-following supply would draw {:.2} J instead of {:.2} J per stride (both legs); regeneration: none (a throttling valve returns nothing)",
                ps / 1e6,
                load_energy,
                supply_energy
            ),
            "battery: the supply's hydraulic energy only — pump, motor and driver losses are not in the catalog: a lower bound".into(),
            "mass: no sourced cylinder, hose, valve or pump masses (the catalog has no cylinder rows): the actuators are not in the budget nor on the model (the demand carries the frame and payload only)".into(),
        ];
        HydraulicSummary {
            joints,
            supply_pa: ps,
            stride_duration_s: period,
            strides_per_hour,
            mean_flow_m3ps: mean,
            peak_flow_m3ps: peak,
            accumulator_volume_m3: accumulator,
            pump_power_mean_w: ps * mean,
            pump_power_peak_w: ps * peak,
            supply_energy_per_stride_j: supply_energy,
            load_energy_per_stride_j: load_energy,
            positive_work_per_stride_j: positive_work,
            options: *options,
            battery_energy_wh,
            battery_cell_mass_kg: battery_energy_wh / options.energy_density_wh_per_kg,
            energy_density_source: ENERGY_DENSITY_SOURCE,
            mass_budget,
            known_worn_mass_kg,
            payload_kg,
            notes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_wave_needs_the_closed_form_accumulator_and_two_legs_cancel_it() {
        // q = 2 for half the period, 0 for the other: mean 1, and ∫(q − q̄) rises by
        // (2 − 1) · 0.5 s = 0.5 m³ before it falls back.
        let t = [0.0, 0.25, 0.5, 0.75];
        let w = [0.25; 4];
        let q = [2.0, 2.0, 0.0, 0.0];
        let (mean, peak, volume) = supply_sizing(&q, &w);
        assert!((mean - 1.0).abs() < 1e-15 && (peak - 2.0).abs() < 1e-15);
        assert!((volume - 0.5).abs() < 1e-15, "{volume}");
        // The other leg half a stride later fills the gap: a constant 2, no accumulator.
        let both = both_legs(&t, &q, 1.0);
        assert_eq!(both, vec![2.0; 4]);
        let (mean, peak, volume) = supply_sizing(&both, &w);
        assert!((mean - 2.0).abs() < 1e-15 && (peak - 2.0).abs() < 1e-15 && volume.abs() < 1e-15);
    }

    #[test]
    fn periodic_interpolation_is_linear_between_samples_and_wraps() {
        // v = t on an uneven grid over a period of 1 s; past the last sample it runs to v[0].
        let t = [0.0, 0.1, 0.4, 0.7];
        let v = [0.0, 0.1, 0.4, 0.7];
        for x in [0.05f64, 0.25, 0.55, 1.3, -0.6] {
            let want = x.rem_euclid(1.0);
            assert!((periodic_at(&t, &v, 1.0, x) - want).abs() < 1e-12, "{x}");
        }
        // Between 0.7 and 1.0 the line runs from 0.7 back to v[0] = 0.
        assert!((periodic_at(&t, &v, 1.0, 0.85) - 0.35).abs() < 1e-12);
    }
}
