//! `exoforge hydraulic`: hydraulic cylinders (or rotary vane motors) on the hip, knee and ankle
//! over a motion — length, piston velocity, moment arm, required pressure, flow, power, stroke,
//! checks and bore sizing. Geometry: the bundled leg layout after Glowinski et al. 2020
//! (`exoforge_study::core::hydraulics::template`) or a `--geometry` TOML (data/examples/hydraulic_leg.toml).
//! Torques: the same evaluation as `exoforge torques` (its flags apply).

use crate::commands::TorquesArgs;
use crate::error::CliError;
use crate::report::Report;
use clap::Args;
use exoforge_present::tables::hydraulic as tables;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::hydraulic::LegInputs;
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
    let mut r: Report = if args.series {
        tables::series(&title, prepared.motion.stride_time_s(), &leg)
    } else {
        tables::summary(&title, &leg)
    }
    .into();
    let mut notes = prepared.notes.clone();
    notes.extend(leg.notes.iter().cloned());
    r.notes = notes;
    Ok(r)
}
