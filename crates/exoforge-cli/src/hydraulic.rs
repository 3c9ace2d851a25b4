//! `exoforge hydraulic`: hydraulic cylinders (or rotary vane motors) on the hip, knee and ankle
//! over a motion — length, piston velocity, moment arm, required pressure, flow, power, stroke,
//! checks and bore sizing. Geometry: the bundled leg layout after Glowinski et al. 2020
//! (`exoforge_study::core::hydraulics::template`) or a `--geometry` TOML (data/examples/hydraulic_leg.toml).
//! Torques: the same evaluation as `exoforge torques` (its flags apply).

use crate::commands::TorquesArgs;
use crate::error::CliError;
use crate::report::{Cell, Report};
use clap::Args;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::hydraulic::{JointResult, LegHydraulics, LegInputs};
use serde_json::json;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct HydraulicArgs {
    #[command(flatten)]
    pub torques: TorquesArgs,
    /// Cylinder geometry (TOML, units in key names; example: data/examples/hydraulic_leg.toml).
    /// Default: the bundled leg layout scaled from the subject's segment lengths.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Supply pressure (MPa); default: the geometry file's `pressure_MPa`, else 8 MPa.
    #[arg(long = "pressure-MPa")]
    pub pressure_mpa: Option<f64>,
    /// Print L, L̇, r, p, Q at every sample instead of the per-joint summary.
    #[arg(long)]
    pub series: bool,
    /// Actuator catalog (SQLite) for cylinders and rotary motors (default: $EXOFORGE_CATALOG,
    /// else the user's catalog).
    #[arg(long)]
    pub catalog: Option<PathBuf>,
    /// Use the pristine bundled catalog rows instead of the user's catalog.
    #[arg(long, conflicts_with = "catalog")]
    pub bundled: bool,
}

pub fn run(args: &HydraulicArgs) -> Result<Report, CliError> {
    if args.torques.time_scale.is_some() || args.torques.walking_speed_mps.is_some() {
        return Err(CliError::input(
            "hydraulic: --time-scale / --walking-speed-mps are not supported (give a motion at the wanted speed)",
        ));
    }
    let prepared = args.torques.study()?.prepare()?;
    let catalog = CatalogChoice::from_args(args.catalog.clone(), args.bundled)?.open()?;
    let inputs = LegInputs {
        geometry: args.geometry.as_ref(),
        pressure_mpa: args.pressure_mpa,
        rotary_at_every_joint: false,
    };
    let (leg, _) = prepared.hydraulic(&inputs, &catalog)?;
    let title = format!("Hydraulic actuation: {}", args.torques.motion);
    let mut r = if args.series {
        series_report(&title, prepared.motion.stride_time_s(), &leg)
    } else {
        summary_report(&title, &leg)
    };
    let mut notes = prepared.notes.clone();
    notes.extend(leg.notes.iter().cloned());
    r.notes = notes;
    Ok(r)
}

/// The peak-velocity and flow figures every hydraulic report carries.
pub fn metadata(r: &mut Report, leg: &LegHydraulics) {
    r.metadata.insert(
        "peak_velocity_mps".into(),
        json!(leg
            .joints
            .iter()
            .map(|j| (
                j.name.clone(),
                json!(j.summary.as_ref().map(|s| s.peak_rate_mps))
            ))
            .collect::<serde_json::Map<_, _>>()),
    );
    r.metadata.insert(
        "total_peak_flow_Lpmin".into(),
        json!(leg.total_peak_flow_m3ps() * 60_000.0),
    );
}

fn finite(v: f64) -> Cell {
    if v.is_finite() {
        Cell::Number(v)
    } else {
        Cell::Empty
    }
}

/// (supply − peak)/supply in %, round-off below 1e-9 % shown as 0.
fn margin_pct(supply_pa: f64, peak_pa: f64) -> f64 {
    let m = 100.0 * (supply_pa - peak_pa) / supply_pa;
    if m.abs() < 1e-9 {
        0.0
    } else {
        m
    }
}

/// One row per joint.
pub fn summary_report(title: &str, leg: &LegHydraulics) -> Report {
    let results: &[JointResult] = &leg.joints;
    let supply_pa = leg.supply_pa;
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
    let mut r = Report::new(
        format!("{title} at {} MPa supply", supply_pa / 1e6),
        columns.map(String::from).to_vec(),
    );
    for j in results {
        let s = j.summary.as_ref();
        r.push(vec![
            j.name.clone().into(),
            j.kind.into(),
            s.map(|s| s.stroke_m * 1000.0).into(),
            j.rom.map(|x| (x.1 - x.0) * 1000.0).into(),
            s.map(|s| s.min_length_m * 1000.0).into(),
            s.map(|s| s.max_length_m * 1000.0).into(),
            s.map(|s| s.peak_rate_mps).into(),
            s.map(|s| s.min_moment_arm_m.min(j.rom.map_or(f64::INFINITY, |x| x.2)) * 1000.0)
                .into(),
            j.peak_torque_nm.into(),
            s.map(|s| s.peak_force_push_n).map_or(Cell::Empty, finite),
            s.map(|s| s.peak_force_pull_n).map_or(Cell::Empty, finite),
            j.size.map(|z| z.bore_m * 1000.0).into(),
            j.size.map(|z| z.rod_m * 1000.0).into(),
            j.displacement.map(|d| d * 1e6).into(),
            j.source.clone().into(),
            finite(j.peak_pressure_pa / 1e6),
            finite(margin_pct(supply_pa, j.peak_pressure_pa)),
            finite(j.peak_flow_m3ps * 60_000.0),
            finite(j.peak_power_w),
            j.checks.join("; ").into(),
        ]);
    }
    metadata(&mut r, leg);
    r
}

/// One row per stride sample.
pub fn series_report(title: &str, time_s: &[f64], leg: &LegHydraulics) -> Report {
    let results: &[JointResult] = &leg.joints;
    let mut columns = vec!["time_s".to_string()];
    for j in results {
        for c in [
            "length_mm",
            "velocity_mps",
            "moment_arm_mm",
            "torque_Nm",
            "pressure_MPa",
            "flow_Lpmin",
            "power_W",
            "max_flexion_torque_Nm",
            "max_extension_torque_Nm",
        ] {
            columns.push(format!("{}_{c}", j.name));
        }
    }
    let mut r = Report::new(
        format!("{title} at {} MPa supply (series)", leg.supply_pa / 1e6),
        columns,
    );
    for (i, t) in time_s.iter().enumerate() {
        let mut row: Vec<Cell> = vec![(*t).into()];
        for j in results {
            match &j.samples[i] {
                Some(s) => row.extend([
                    (s.state.length_m * 1000.0).into(),
                    s.state.rate_mps.into(),
                    (s.state.moment_arm_m * 1000.0).into(),
                    s.torque_nm.into(),
                    finite(s.pressure_pa / 1e6),
                    finite(s.supply_flow_m3ps * 60_000.0),
                    finite(s.power_w),
                    s.capacity_positive_nm.into(),
                    s.capacity_negative_nm.into(),
                ]),
                None => row.extend([
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    Cell::Empty,
                    finite(j.pressure_pa[i] / 1e6),
                    finite(j.flow_m3ps[i] * 60_000.0),
                    Cell::Empty,
                    j.displacement.map(|d| d * j.supply_pa_eff).into(),
                    j.displacement.map(|d| d * j.supply_pa_eff).into(),
                ]),
            }
        }
        r.push(row);
    }
    metadata(&mut r, leg);
    r
}
