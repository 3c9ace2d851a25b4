//! The hydraulic evaluation of hip, knee and ankle (`exoforge hydraulic`, `exoforge design
//! --actuation hydraulic`, `exoforge.hydraulic`): one row per joint, or one row per stride
//! sample, with the peak-velocity and flow metadata every hydraulic table carries.

use crate::table::{Cell, Table};
use exoforge_study::hydraulic::LegHydraulics;
use serde_json::{json, Map, Value};

/// The per-sample quantities of [`series`], each prefixed by the joint's name.
const SERIES_COLUMNS: [&str; 9] = [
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

/// Litres per minute in a cubic metre per second.
const LPMIN_PER_M3PS: f64 = 60_000.0;

/// Each joint's peak piston velocity and the leg's total peak flow, into `t`'s metadata.
fn metadata(t: &mut Table, leg: &LegHydraulics) {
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
    t.metadata
        .insert("peak_velocity_mps".into(), Value::Object(peak_velocity));
    t.metadata.insert(
        "total_peak_flow_Lpmin".into(),
        json!(leg.total_peak_flow_m3ps() * LPMIN_PER_M3PS),
    );
}

/// One row per joint: stroke, lengths, velocity, moment arm, torque, forces, size, pressure
/// and its margin, flow, power and the checks.
pub fn summary(title: &str, leg: &LegHydraulics) -> Table {
    let columns = [
        "joint",
        "actuator",
        "stroke_motion_mm",
        "stroke_rom_mm",
        "min_length_mm",
        "max_length_mm",
        "peak_velocity_mps",
        "min_moment_arm_mm",
        "peak_torque_Nm",
        "peak_push_N",
        "peak_pull_N",
        "bore_mm",
        "rod_mm",
        "displacement_cm3_per_rad",
        "size_source",
        "peak_pressure_MPa",
        "pressure_margin_pct",
        "peak_flow_Lpmin",
        "peak_power_W",
        "checks",
    ];
    let mut t = Table::new(
        format!("{title} at {} MPa supply", leg.supply_pa / 1e6),
        columns.map(String::from).to_vec(),
    );
    for j in &leg.joints {
        let s = j.summary.as_ref();
        t.push(vec![
            j.name.clone().into(),
            j.kind.into(),
            s.map(|s| s.stroke_m * 1000.0).into(),
            j.rom.map(|x| (x.1 - x.0) * 1000.0).into(),
            s.map(|s| s.min_length_m * 1000.0).into(),
            s.map(|s| s.max_length_m * 1000.0).into(),
            s.map(|s| s.peak_rate_mps).into(),
            j.min_moment_arm_m().map(|r| r * 1000.0).into(),
            j.peak_torque_nm.into(),
            s.map_or(Cell::Empty, |s| Cell::finite(s.peak_force_push_n)),
            s.map_or(Cell::Empty, |s| Cell::finite(s.peak_force_pull_n)),
            j.size.map(|z| z.bore_m * 1000.0).into(),
            j.size.map(|z| z.rod_m * 1000.0).into(),
            j.displacement.map(|d| d * 1e6).into(),
            j.source.clone().into(),
            Cell::finite(j.peak_pressure_pa / 1e6),
            Cell::finite(j.pressure_margin_pct(leg.supply_pa)),
            Cell::finite(j.peak_flow_m3ps * LPMIN_PER_M3PS),
            Cell::finite(j.peak_power_w),
            j.checks.join("; ").into(),
        ]);
    }
    metadata(&mut t, leg);
    t
}

/// One row per stride sample `time_s`: each joint's length, velocity, moment arm, torque,
/// pressure, flow, power and torque capacities (a rotary motor has only pressure, flow and
/// capacity).
pub fn series(title: &str, time_s: &[f64], leg: &LegHydraulics) -> Table {
    let mut columns = vec!["time_s".to_string()];
    for j in &leg.joints {
        columns.extend(SERIES_COLUMNS.iter().map(|c| format!("{}_{c}", j.name)));
    }
    let mut t = Table::new(
        format!("{title} at {} MPa supply (series)", leg.supply_pa / 1e6),
        columns,
    );
    for (i, time) in time_s.iter().enumerate() {
        let mut row: Vec<Cell> = vec![(*time).into()];
        for j in &leg.joints {
            match &j.samples[i] {
                Some(s) => row.extend([
                    (s.state.length_m * 1000.0).into(),
                    s.state.rate_mps.into(),
                    (s.state.moment_arm_m * 1000.0).into(),
                    s.torque_nm.into(),
                    Cell::finite(s.pressure_pa / 1e6),
                    Cell::finite(s.supply_flow_m3ps * LPMIN_PER_M3PS),
                    Cell::finite(s.power_w),
                    s.capacity_positive_nm.into(),
                    s.capacity_negative_nm.into(),
                ]),
                None => row.extend([
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::finite(j.pressure_pa[i] / 1e6),
                    Cell::finite(j.flow_m3ps[i] * LPMIN_PER_M3PS),
                    Cell::Empty,
                    j.rotary_capacity_nm().into(),
                    j.rotary_capacity_nm().into(),
                ]),
            }
        }
        t.push(row);
    }
    metadata(&mut t, leg);
    t
}
