//! `exoforge torques`: hip, knee and ankle torques of a person with an exoskeleton over a motion.

use crate::error::CliError;
use crate::person::PersonArgs;
use crate::report::{Cell, Report};
use clap::{Args, ValueEnum};
use exoforge_study::core::gait::phases::DynamicsMode;
use exoforge_study::core::motion::Side;
use exoforge_study::motion::{MotionSpec, TimeScaling};
use exoforge_study::study::{Study, StudyOptions, TorqueMethod};
use exoforge_study::torques::{TorqueResult, JOINTS};
use exoforge_study::ExoSpec;
use serde_json::json;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Method {
    /// Exoforge's multibody inverse dynamics (with the measured GRF if the motion has it,
    /// otherwise a GRF estimated from the kinematics).
    Exoforge,
    /// Multibody inverse dynamics with the support/swing model of the paper's method instead of
    /// a ground reaction.
    SupportSwing,
    /// The kavalieros2022 paper's equations (1)–(4) as printed (static; replication only).
    Kavalieros2022,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    Static,
    Dynamic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SideArg {
    Right,
    Left,
}

impl From<SideArg> for Side {
    fn from(s: SideArg) -> Side {
        match s {
            SideArg::Right => Side::Right,
            SideArg::Left => Side::Left,
        }
    }
}

#[derive(Args, Debug)]
pub struct TorquesArgs {
    #[command(flatten)]
    pub person: PersonArgs,
    /// A bundled motion (`exoforge motion list`) or a motion file (.csv: time_s or gait_cycle_pct,
    /// hip_flexion_deg, knee_flexion_deg, ankle_dorsiflexion_deg; optional trunk_flexion_deg, hip_x_m,
    /// hip_y_m, grf_x_N, grf_y_N, cop_x_m).
    #[arg(long, default_value = "winter-walking")]
    pub motion: String,
    /// OpenSim ground-reaction .mot for an OpenSim coordinates --motion file.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// OpenSim ExternalLoads XML mapping the --grf columns to the feet (default: from the column names).
    #[arg(long = "external-loads")]
    pub external_loads: Option<PathBuf>,
    /// Which leg of the motion.
    #[arg(long, value_enum, default_value = "right")]
    pub side: SideArg,
    /// Exoskeleton description (TOML, units in key names; example: data/examples/exo_lower_limb.toml),
    /// or `example` for that bundled file.
    #[arg(long)]
    pub exo: Option<PathBuf>,
    #[arg(long, value_enum, default_value = "dynamic")]
    pub mode: ModeArg,
    #[arg(long, value_enum, default_value = "exoforge")]
    pub method: Method,
    /// Duration of the cycle (s) of cycle-normalised data (gait_cycle_pct files, children-walking-*).
    #[arg(long = "cycle-duration-s")]
    pub cycle_duration_s: Option<f64>,
    /// Low-pass cutoff (Hz) for a periodic cycle: Fourier series up to this frequency; 0 = off
    /// (finite differences of the samples as given).
    #[arg(long = "cutoff-hz", default_value_t = 6.0)]
    pub cutoff_hz: f64,
    /// Play the motion slower (> 1) or faster (< 1): durations × R, velocities ÷ R, accelerations ÷ R².
    #[arg(long = "time-scale", allow_negative_numbers = true)]
    pub time_scale: Option<f64>,
    /// Rescale the motion from the walking speed it was recorded at to another, FROM,TO in m/s
    /// (0.4–1.6 m/s; cycle duration ∝ speed^−0.58 after Grieve's step-length relation).
    #[arg(long = "walking-speed-mps", value_name = "FROM,TO")]
    pub walking_speed_mps: Option<String>,
    /// Heel strike of this leg (% of the cycle) for the support/swing model, when the motion has no events. Default 0.
    #[arg(long = "heel-strike-pct")]
    pub heel_strike_pct: Option<f64>,
    /// Toe off of this leg (% of the cycle), when the motion has no events. Default 60.
    #[arg(long = "toe-off-pct")]
    pub toe_off_pct: Option<f64>,
}

impl TorquesArgs {
    /// The study these arguments describe.
    pub fn study(&self) -> Result<Study, CliError> {
        let time_scaling = match (self.time_scale, &self.walking_speed_mps) {
            (None, None) => None,
            (Some(_), Some(_)) => {
                return Err(CliError::input(
                    "give --time-scale or --walking-speed-mps, not both",
                ))
            }
            (Some(r), None) => Some(TimeScaling::Ratio(r)),
            (None, Some(text)) => {
                let v: Vec<f64> = text
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| {
                        CliError::input(format!(
                            "--walking-speed-mps '{text}': expected FROM,TO in m/s, e.g. 1.3,0.6"
                        ))
                    })?;
                let [from_mps, to_mps] = v[..] else {
                    return Err(CliError::input(format!(
                        "--walking-speed-mps '{text}': expected FROM,TO in m/s, e.g. 1.3,0.6"
                    )));
                };
                Some(TimeScaling::WalkingSpeed { from_mps, to_mps })
            }
        };
        let motion = MotionSpec {
            grf: self.grf.clone(),
            external_loads: self.external_loads.clone(),
            cycle_duration_s: self.cycle_duration_s,
            side: self.side.into(),
            cutoff_hz: self.cutoff_hz,
            time_scaling,
            heel_strike_pct: self.heel_strike_pct,
            toe_off_pct: self.toe_off_pct,
            ..MotionSpec::named(self.motion.clone())
        };
        let exoskeleton = match &self.exo {
            None => ExoSpec::None,
            Some(p) if p.as_os_str() == "example" => ExoSpec::Example,
            Some(p) => ExoSpec::File(p.clone()),
        };
        Ok(Study {
            person: self.person.spec()?,
            exoskeleton,
            motion,
            options: StudyOptions {
                // The paper's equations are static.
                mode: match (self.mode, self.method) {
                    (ModeArg::Static, _) | (_, Method::Kavalieros2022) => DynamicsMode::Static,
                    (ModeArg::Dynamic, _) => DynamicsMode::Dynamic,
                },
                method: match self.method {
                    Method::Exoforge => TorqueMethod::Exoforge,
                    Method::SupportSwing => TorqueMethod::SupportSwing,
                    Method::Kavalieros2022 => TorqueMethod::Kavalieros2022,
                },
            },
            person_flags: None,
        })
    }
}

pub fn torques(args: &TorquesArgs) -> Result<Report, CliError> {
    Ok(render(&args.study()?.prepare()?.torques()?))
}

/// The torque table: one row per stride sample, the split when an exoskeleton is worn.
pub fn render(t: &TorqueResult) -> Report {
    let mut columns: Vec<String> = [
        "time_s",
        "gait_cycle_pct",
        "phase",
        "support_share",
        "hip_flexion_deg",
        "knee_flexion_deg",
        "ankle_dorsiflexion_deg",
        "hip_torque_Nm",
        "knee_torque_Nm",
        "ankle_torque_Nm",
        "hip_power_W",
        "knee_power_W",
        "ankle_power_W",
    ]
    .map(String::from)
    .to_vec();
    if t.split.is_some() {
        for part in ["limb", "structure", "drive"] {
            columns.extend(JOINTS.iter().map(|j| format!("{j}_{part}_torque_Nm")));
        }
    }
    if t.published_nm.is_some() {
        columns.extend(JOINTS.iter().map(|j| format!("{j}_published_Nm")));
    }
    let mode = match t.mode {
        DynamicsMode::Static => "static",
        DynamicsMode::Dynamic => "dynamic",
    };
    let mut r = Report::new(
        format!(
            "Joint torques, {} leg, {mode}: {}",
            if t.stride.side == Side::Right {
                "right"
            } else {
                "left"
            },
            t.motion
        ),
        columns,
    );
    r.notes = t.notes.clone();
    r.note(format!(
        "masses: body {} kg, exoskeleton {:.3} kg one side ({:.3} kg worn){}; leg chain with exoskeleton {:.3} kg",
        t.masses.body_kg,
        t.masses.exoskeleton_one_side_kg,
        t.masses.exoskeleton_worn_kg,
        t.exoskeleton
            .as_ref()
            .map_or(String::new(), |e| format!(", {e}")),
        t.masses.leg_chain_kg
    ));
    for i in 0..t.time_s.len() {
        let q = t.angle_rad[i];
        let mut row: Vec<Cell> = vec![
            t.time_s[i].into(),
            t.gait_cycle_pct[i].into(),
            t.phase[i].into(),
            t.support_share[i].into(),
            q[0].to_degrees().into(),
            q[1].to_degrees().into(),
            q[2].to_degrees().into(),
        ];
        row.extend(t.torque_nm[i].iter().map(|&v| Cell::from(v)));
        match &t.power_w {
            Some(p) => row.extend(p[i].iter().map(|&v| Cell::from(v))),
            None => row.extend([Cell::Empty, Cell::Empty, Cell::Empty]),
        }
        if let Some(s) = &t.split {
            for part in [&s.limb_nm, &s.structure_nm, &s.drive_nm] {
                row.extend(part[i].iter().map(|&v| Cell::from(v)));
            }
        }
        if let Some(p) = &t.published_nm {
            row.extend(p[i].iter().map(|&v| Cell::from(v)));
        }
        r.push(row);
    }
    let peak = |k: usize| t.joints[k].peak_abs_torque_nm;
    r.note(format!(
        "peak |torque|: hip {:.2} N·m, knee {:.2} N·m, ankle {:.2} N·m",
        peak(0),
        peak(1),
        peak(2)
    ));
    r.metadata.insert(
        "peak_abs_torque_Nm".into(),
        json!({"hip": peak(0), "knee": peak(1), "ankle": peak(2)}),
    );
    r.metadata
        .insert("leg_chain_mass_kg".into(), json!(t.masses.leg_chain_kg));
    r.metadata.insert(
        "stride".into(),
        serde_json::to_value(&t.stride).unwrap_or_default(),
    );
    r.metadata.insert(
        "joints".into(),
        serde_json::to_value(&t.joints).unwrap_or_default(),
    );
    r.metadata.insert(
        "ground".into(),
        serde_json::to_value(&t.ground).unwrap_or_default(),
    );
    r.metadata.insert(
        "ground_scaling".into(),
        serde_json::to_value(t.ground_scaling).unwrap_or_default(),
    );
    r.metadata.insert(
        "masses".into(),
        serde_json::to_value(&t.masses).unwrap_or_default(),
    );
    r
}
