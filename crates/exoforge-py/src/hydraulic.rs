//! `exoforge.hydraulic(…)`: `Prepared::hydraulic`, the call `exoforge hydraulic` makes, in the
//! CLI's JSON layout: `rows` (its per-joint summary), `series` (its `--series` rows) and
//! `metadata`.

use crate::study_args::StudyArgs;
use crate::{detached, input_err, to_json};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::hydraulic::{LegHydraulics, LegInputs};
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

fn finite(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// (supply − peak)/supply in %, round-off below 1e-9 % shown as 0 (as the CLI).
fn margin_pct(supply_pa: f64, peak_pa: f64) -> f64 {
    let m = 100.0 * (supply_pa - peak_pa) / supply_pa;
    if m.abs() < 1e-9 {
        0.0
    } else {
        m
    }
}

fn summary_rows(leg: &LegHydraulics) -> Vec<Value> {
    leg.joints
        .iter()
        .map(|j| {
            let s = j.summary.as_ref();
            json!({
                "joint": j.name,
                "actuator": j.kind,
                "stroke_motion_mm": s.map(|s| s.stroke_m * 1000.0),
                "stroke_rom_mm": j.rom.map(|x| (x.1 - x.0) * 1000.0),
                "min_length_mm": s.map(|s| s.min_length_m * 1000.0),
                "max_length_mm": s.map(|s| s.max_length_m * 1000.0),
                "peak_velocity_mps": s.map(|s| s.peak_rate_mps),
                "min_moment_arm_mm": s.map(|s| s.min_moment_arm_m.min(j.rom.map_or(f64::INFINITY, |x| x.2)) * 1000.0),
                "peak_torque_Nm": j.peak_torque_nm,
                "peak_push_N": s.map_or(Value::Null, |s| finite(s.peak_force_push_n)),
                "peak_pull_N": s.map_or(Value::Null, |s| finite(s.peak_force_pull_n)),
                "bore_mm": j.size.map(|z| z.bore_m * 1000.0),
                "rod_mm": j.size.map(|z| z.rod_m * 1000.0),
                "displacement_cm3_per_rad": j.displacement.map(|d| d * 1e6),
                "size_source": j.source,
                "peak_pressure_MPa": finite(j.peak_pressure_pa / 1e6),
                "pressure_margin_pct": finite(margin_pct(leg.supply_pa, j.peak_pressure_pa)),
                "peak_flow_Lpmin": finite(j.peak_flow_m3ps * 60_000.0),
                "peak_power_W": finite(j.peak_power_w),
                "checks": j.checks.join("; "),
            })
        })
        .collect()
}

fn series_rows(time_s: &[f64], leg: &LegHydraulics) -> Vec<Value> {
    time_s
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut row = Map::new();
            row.insert("time_s".into(), json!(t));
            for j in &leg.joints {
                let capacity = j.displacement.map(|d| d * j.supply_pa_eff);
                let values: [Value; 9] = match &j.samples[i] {
                    Some(s) => [
                        json!(s.state.length_m * 1000.0),
                        json!(s.state.rate_mps),
                        json!(s.state.moment_arm_m * 1000.0),
                        json!(s.torque_nm),
                        finite(s.pressure_pa / 1e6),
                        finite(s.supply_flow_m3ps * 60_000.0),
                        finite(s.power_w),
                        json!(s.capacity_positive_nm),
                        json!(s.capacity_negative_nm),
                    ],
                    None => [
                        Value::Null,
                        Value::Null,
                        Value::Null,
                        Value::Null,
                        finite(j.pressure_pa[i] / 1e6),
                        finite(j.flow_m3ps[i] * 60_000.0),
                        Value::Null,
                        json!(capacity),
                        json!(capacity),
                    ],
                };
                let names = [
                    "length_mm",
                    "velocity_mps",
                    "moment_arm_mm",
                    "torque_Nm",
                    "pressure_MPa",
                    "flow_Lpmin",
                    "power_W",
                    "max_flexion_torque_Nm",
                    "max_extension_torque_Nm",
                ];
                for (name, v) in names.iter().zip(values) {
                    row.insert(format!("{}_{name}", j.name), v);
                }
            }
            Value::Object(row)
        })
        .collect()
}

/// Hydraulic actuators on hip, knee and ankle (`exoforge hydraulic`): title, notes, `rows`,
/// `series` and `metadata`, as JSON.
#[pyfunction]
#[pyo3(signature = (study, *, geometry=None, pressure_mpa=None, catalog=None, bundled=false))]
pub fn hydraulic(
    py: Python<'_>,
    study: &StudyArgs,
    geometry: Option<PathBuf>,
    pressure_mpa: Option<f64>,
    catalog: Option<PathBuf>,
    bundled: bool,
) -> PyResult<String> {
    if study.study.motion.time_scaling.is_some() {
        return Err(input_err(
            "hydraulic: time_scale / walking_speed_mps are not supported (give a motion at the wanted speed)",
        ));
    }
    let (prepared, leg) = detached(py, || {
        let prepared = study.study.prepare()?;
        let catalog = CatalogChoice::from_args(catalog.clone(), bundled)?.open()?;
        let inputs = LegInputs {
            geometry: geometry.as_ref(),
            pressure_mpa,
            rotary_at_every_joint: false,
        };
        let (leg, _) = prepared.hydraulic(&inputs, &catalog)?;
        Ok((prepared, leg))
    })?;
    let mut notes = prepared.notes.clone();
    notes.extend(leg.notes.iter().cloned());
    let peak_velocity: Map<String, Value> = leg
        .joints
        .iter()
        .map(|j| {
            (
                j.name.clone(),
                json!(j.summary.as_ref().map(|s| s.peak_rate_mps)),
            )
        })
        .collect();
    to_json(&json!({
        "title": format!("Hydraulic actuation: {}", study.study.motion.name_or_path),
        "supply_MPa": leg.supply_pa / 1e6,
        "notes": notes,
        "rows": summary_rows(&leg),
        "series": series_rows(prepared.motion.stride_time_s(), &leg),
        "metadata": {
            "peak_velocity_mps": peak_velocity,
            "total_peak_flow_Lpmin": leg.total_peak_flow_m3ps() * 60_000.0,
        },
    }))
}
