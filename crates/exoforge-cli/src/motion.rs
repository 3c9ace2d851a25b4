//! `exoforge motion list | show`: the bundled motions and what a motion holds.

use crate::error::CliError;
use crate::report::{Cell, Report};
use clap::{Args, Subcommand};
use exoforge_study::core::motion::Motion;
use exoforge_study::io::motions::bundled_motions;
use exoforge_study::motion::{prepare_motion, view_motion, MotionSpec, MotionView};
use serde_json::json;

#[derive(Args, Debug)]
pub struct MotionArgs {
    #[command(subcommand)]
    command: MotionCommand,
}

#[derive(Subcommand, Debug)]
enum MotionCommand {
    /// The bundled motions with their provenance.
    List,
    /// A motion's channels (angles in deg with velocities and accelerations, positions, GRF) and events.
    Show(ShowArgs),
}

#[derive(Args, Debug)]
struct ShowArgs {
    /// A bundled motion (see `motion list`) or a motion file.
    motion: String,
    /// Duration (s) of cycle-normalised data.
    #[arg(long = "cycle-duration-s")]
    cycle_duration_s: Option<f64>,
    /// OpenSim ground-reaction .mot for an OpenSim coordinates file.
    #[arg(long)]
    grf: Option<std::path::PathBuf>,
    /// OpenSim ExternalLoads XML for --grf (default: from the column names).
    #[arg(long = "external-loads")]
    external_loads: Option<std::path::PathBuf>,
    /// Low-pass cutoff (Hz): Fourier series for a periodic cycle, zero-lag Butterworth for a trial; 0 = off.
    #[arg(long = "cutoff-hz", default_value_t = 6.0)]
    cutoff_hz: f64,
    /// Normalise one gait cycle (the periodic cycle, or the first stride between two heel strikes
    /// of --side) to this many points from 0 to 100 % (e.g. 101).
    #[arg(long = "cycle-points")]
    cycle_points: Option<usize>,
    /// Resample onto a uniform time base at this rate (Hz), natural cubic splines.
    #[arg(long = "resample-hz", conflicts_with = "cycle_points")]
    resample_hz: Option<f64>,
    /// The foot whose heel strikes delimit the stride for --cycle-points.
    #[arg(long, value_enum, default_value = "right")]
    side: crate::commands::SideArg,
}

pub fn run(args: &MotionArgs) -> Result<Report, CliError> {
    match &args.command {
        MotionCommand::List => Ok(list()),
        MotionCommand::Show(a) => show(a),
    }
}

fn list() -> Report {
    let mut r = Report::new(
        "Bundled motions",
        ["name", "subject_mass_kg", "description", "source"]
            .map(String::from)
            .to_vec(),
    );
    for m in bundled_motions() {
        r.push(vec![
            m.name.into(),
            m.subject_mass_kg.into(),
            m.description.into(),
            m.source.into(),
        ]);
    }
    r.note("use a name with --motion (e.g. exoforge torques --motion winter-walking) or `exoforge motion show NAME`");
    r
}

/// Columns of a motion: every angle (deg) with its velocity (deg/s) and acceleration (deg/s²),
/// every position (m), and the ground reactions (N, m).
fn motion_table(motion: &Motion, cycle_s: Option<f64>) -> Report {
    let mut columns = vec!["time_s".to_string()];
    if cycle_s.is_some() {
        columns.push("gait_cycle_pct".into());
    }
    for name in motion.angles_rad.keys() {
        columns.extend([
            format!("{name}_deg"),
            format!("{name}_velocity_degps"),
            format!("{name}_acceleration_degps2"),
        ]);
    }
    for name in motion.positions_m.keys() {
        columns.push(format!("{name}_m"));
    }
    for g in &motion.ground {
        let s = g.side.suffix();
        columns.extend([
            format!("grf_x{s}_N"),
            format!("grf_y{s}_N"),
            format!("grf_z{s}_N"),
            format!("cop_x{s}_m"),
            format!("cop_y{s}_m"),
            format!("cop_z{s}_m"),
        ]);
    }
    let mut r = Report::new(format!("Motion {}", motion.name), columns);
    for i in 0..motion.len() {
        let mut row: Vec<Cell> = vec![motion.time_s[i].into()];
        if let Some(p) = cycle_s {
            row.push((100.0 * (motion.time_s[i] - motion.time_s[0]) / p).into());
        }
        for (name, q) in &motion.angles_rad {
            let d = |map: &std::collections::BTreeMap<String, Vec<f64>>| {
                map.get(name).map(|v| v[i].to_degrees())
            };
            row.extend([
                Cell::from(q[i].to_degrees()),
                d(&motion.velocities).into(),
                d(&motion.accelerations).into(),
            ]);
        }
        for q in motion.positions_m.values() {
            row.push(q[i].into());
        }
        for g in &motion.ground {
            row.extend(
                g.force_n[i]
                    .iter()
                    .chain(&g.cop_m[i])
                    .map(|&v| Cell::from(v)),
            );
        }
        r.push(row);
    }
    r
}

fn show(args: &ShowArgs) -> Result<Report, CliError> {
    // Loaded, checked and differentiated as every other command does (a cycle-normalised
    // motion without a duration is refused here as there).
    let spec = MotionSpec {
        grf: args.grf.clone(),
        external_loads: args.external_loads.clone(),
        cycle_duration_s: args.cycle_duration_s,
        side: args.side.into(),
        cutoff_hz: args.cutoff_hz,
        ..MotionSpec::named(args.motion.clone())
    };
    let prepared = prepare_motion(&spec)?;
    let stride = prepared.stride.describe();
    let loaded = prepared.loaded;
    let motion = loaded.motion.clone();
    let view = match (args.cycle_points, args.resample_hz) {
        (Some(points), _) => MotionView::OneCycle { points },
        (None, Some(rate_hz)) => MotionView::Resampled { rate_hz },
        (None, None) => MotionView::AsRecorded,
    };
    let (motion, cycle_s) = view_motion(&motion, view, args.side.into())?;
    let mut r = motion_table(&motion, cycle_s);
    r.note(format!("source: {}", motion.source));
    r.note(stride);
    for w in &loaded.warnings {
        r.note(format!("warning: {w}"));
    }
    for e in &motion.events {
        r.note(format!(
            "event: {:?} {:?} at {} s",
            e.side, e.kind, e.time_s
        ));
    }
    if let Some(m) = loaded.subject_mass_kg {
        r.note(format!("the trial carries its subject: {m} kg"));
    }
    r.metadata.insert(
        "events".into(),
        serde_json::to_value(&motion.events).map_err(|e| CliError::internal(e.to_string()))?,
    );
    r.metadata.insert("period_s".into(), json!(motion.period_s));
    Ok(r)
}
