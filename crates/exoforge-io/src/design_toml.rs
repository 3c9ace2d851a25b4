//! The design configuration file (TOML, units in the key names, unknown keys refused). Every key
//! is optional; `docs/design.md` lists them with their defaults and `data/examples/design.toml`
//! is a complete example.

use exoforge_core::sizing::{RankBy, RotorInertiaPolicy, Settings};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The whole design file (`exoforge design --config`); every key optional, unknown keys refused.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Where the file came from (for messages); empty for the defaults.
    #[serde(skip)]
    pub file: String,
    /// A bundled motion (`exoforge motion list`) or a motion file.
    pub motion: Option<String>,
    /// Duration of a cycle-normalised motion (s).
    pub cycle_duration_s: Option<f64>,
    /// right or left.
    pub side: Option<String>,
    /// Low-pass cutoff (Hz) for the derivatives; 0 = finite differences.
    pub cutoff_hz: Option<f64>,
    /// How the joint torques are computed: "exoforge" (default: the measured ground reaction,
    /// else one estimated from the kinematics) or "support-swing" (the paper's model).
    pub torque_method: Option<String>,
    /// Exoskeleton TOML (relative to this file); default: the bundled
    /// data/examples/exo_lower_limb.toml.
    pub exoskeleton: Option<PathBuf>,
    /// Catalog database (relative to this file); `--catalog` wins.
    pub catalog: Option<PathBuf>,
    /// `[person]`: the person to study; absent: the motion's own subject.
    pub person: Option<PersonFile>,
    /// `[joints.NAME]`: per-joint assistance and safety factor; absent: every actuated joint.
    #[serde(default)]
    pub joints: BTreeMap<String, JointFile>,
    /// `[drive]`: electrical, thermal and life settings of the drives.
    #[serde(default)]
    pub drive: DriveFile,
    /// `[hold]`: the static posture held indefinitely.
    #[serde(default)]
    pub hold: HoldFile,
    /// `[selection]`: ranking and the mass-feedback loop.
    #[serde(default)]
    pub selection: SelectionFile,
    /// `[ratio_study]`: the gear-ratio grid.
    #[serde(default)]
    pub ratio_study: RatioFile,
    /// `[paper]`: settings of the paper's method (`--method kavalieros2022`).
    #[serde(default)]
    pub paper: PaperFile,
    /// `[battery]`: the practitioner's summary's battery.
    #[serde(default)]
    pub battery: BatteryFile,
}

/// `[person]`: built from a body-segment-parameter table; missing fields from the motion's
/// subject where the source gives them, else a 50th-percentile man (1.75 m, 78 kg).
#[derive(Debug, Default, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct PersonFile {
    /// "male"/"m" or "female"/"f", case-insensitive.
    pub sex: Option<String>,
    /// Standing height (m).
    pub stature_m: Option<f64>,
    /// Body mass (kg).
    pub mass_kg: Option<f64>,
    /// de-leva or dempster.
    pub bsp: Option<String>,
}

/// `[joints.NAME]`: one design joint's settings.
#[derive(Debug, Default, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct JointFile {
    /// Share of the joint torque the drive supplies (1.0: all of it; default: the
    /// exoskeleton file's, else [`DEFAULT_ASSISTANCE`]).
    pub assistance_fraction: Option<f64>,
    /// Factor on the joint torque, not the speeds (default [`DEFAULT_SAFETY_FACTOR`]).
    pub safety_factor: Option<f64>,
}

/// `[drive]`: the settings of [`Settings`] (defaults: `Settings::default()`, docs/design.md).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveFile {
    /// Supply voltage (V; default 48).
    #[serde(rename = "supply_voltage_V")]
    pub supply_voltage_v: Option<f64>,
    /// Motor driver's current limit (A; default 20).
    #[serde(rename = "driver_current_limit_A")]
    pub driver_current_limit_a: Option<f64>,
    /// Largest allowed peak motor torque as a fraction of the stall torque (default 0.7).
    pub peak_torque_fraction_of_stall: Option<f64>,
    /// Ambient temperature (°C; default 25), converted to K for the thermal check.
    #[serde(rename = "ambient_temperature_degC")]
    pub ambient_temperature_degc: Option<f64>,
    /// Impact torque = this × peak torque, checked against the gear's momentary limit (default 1.5).
    pub impact_factor: Option<f64>,
    /// Required gear L10 life (h; default 2500).
    #[serde(rename = "required_life_L10_h")]
    pub required_life_l10_h: Option<f64>,
    /// Gear efficiency used where the catalog row has none (default 0.7).
    pub default_gear_efficiency: Option<f64>,
    /// Rated L10 life (h) assumed for a strain-wave gear whose catalog row has none.
    #[serde(rename = "assumed_strain_wave_rated_life_L10_h")]
    pub assumed_strain_wave_life_h: Option<f64>,
    /// What to do with a motor whose rotor inertia is unknown: "reject" (default) or "ignore".
    pub missing_rotor_inertia: Option<RotorInertiaPolicy>,
    /// Housing mass added to motor + gearbox (kg; default 0).
    pub housing_mass_kg: Option<f64>,
    /// Reflected drive inertia limit as a multiple of the limb's own inertia about the joint.
    pub max_reflected_inertia_ratio: Option<f64>,
}

/// `[hold]`: the static posture held indefinitely (default: quiet standing).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoldFile {
    /// Hip flexion of the held posture (deg; default 5).
    pub hip_flexion_deg: Option<f64>,
    /// Knee flexion of the held posture (deg; default 5).
    pub knee_flexion_deg: Option<f64>,
    /// Ankle dorsiflexion of the held posture (deg; default 0).
    pub ankle_dorsiflexion_deg: Option<f64>,
    /// Share of the body above the hips this leg carries while holding (0.5: both feet).
    pub support_share: Option<f64>,
}

/// `[selection]`: how candidates are ranked and how long the mass feedback runs.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelectionFile {
    /// Ranking of passing candidates: "mass" (default), "price" or "margin".
    pub rank_by: Option<RankBy>,
    /// Candidates listed per joint (default 5).
    pub top_k: Option<usize>,
    /// Most iterations of the mass-feedback loop (default 10).
    pub max_iterations: Option<usize>,
}

/// `[ratio_study]`: the log grid of gear ratios of the gear-ratio study.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioFile {
    /// Smallest ratio (default 1).
    pub min_ratio: Option<f64>,
    /// Largest ratio (default 400).
    pub max_ratio: Option<f64>,
    /// Grid points (default 120).
    pub points: Option<usize>,
}

/// `[paper]`: settings of the paper's method (kavalieros2022).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperFile {
    /// The paper's fixed gear ratio (160:1).
    pub gear_ratio: Option<f64>,
}

/// The practitioner's summary: how long the wearer walks on one charge, the cells' energy
/// density, and the regeneration rule.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryFile {
    /// Walking time on one charge at the trial's cadence (h; default 1).
    pub walking_time_h: Option<f64>,
    /// The cells' specific energy (Wh/kg; default 264, Panasonic NCR18650B).
    #[serde(rename = "energy_density_Wh_per_kg")]
    pub energy_density_wh_per_kg: Option<f64>,
    /// Fraction of generated electrical energy returned to the battery (0 = none).
    pub regeneration_efficiency: Option<f64>,
}

/// Default assistance fraction of a joint: the drive supplies the whole joint torque.
pub const DEFAULT_ASSISTANCE: f64 = 1.0;
/// Default safety factor on a joint's torque (none).
pub const DEFAULT_SAFETY_FACTOR: f64 = 1.0;
/// Harmonic Drive's rated L10 life of CSF/HFUC-type units (CSG/SHG are rated 10 000 h): the
/// conservative figure, assumed where a strain-wave row has no life.
pub const DEFAULT_STRAIN_WAVE_LIFE_L10_H: f64 = 7000.0;

/// A design file that cannot be read or holds a bad value; the message names the file, the
/// key, the value and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct DesignFileError(pub String);

impl DesignFile {
    /// Reads and parses the file at `path`; the error names the path.
    pub fn read(path: &Path) -> Result<Self, DesignFileError> {
        // The one reader of input files: regular files only, size-limited, UTF-8 checked.
        let text = crate::input::read_text(path).map_err(|e| DesignFileError(e.to_string()))?;
        Self::parse(&path.display().to_string(), &text)
    }

    /// Parses TOML text; `name` names it in errors (syntax, types, unknown keys).
    pub fn parse(name: &str, text: &str) -> Result<Self, DesignFileError> {
        let mut file: DesignFile = toml::from_str(text)
            .map_err(|e| DesignFileError(format!("{name}: {}", e.to_string().trim_end())))?;
        file.file = name.to_string();
        Ok(file)
    }

    /// The drive settings, validated.
    pub fn settings(&self) -> Result<Settings, DesignFileError> {
        let d = &self.drive;
        let def = Settings::default();
        let s = Settings {
            supply_voltage_v: d.supply_voltage_v.unwrap_or(def.supply_voltage_v),
            driver_current_limit_a: d
                .driver_current_limit_a
                .unwrap_or(def.driver_current_limit_a),
            stall_torque_fraction: d
                .peak_torque_fraction_of_stall
                .unwrap_or(def.stall_torque_fraction),
            ambient_temperature_k: d
                .ambient_temperature_degc
                .map_or(def.ambient_temperature_k, |c| c + 273.15),
            impact_factor: d.impact_factor.unwrap_or(def.impact_factor),
            required_life_l10_h: d.required_life_l10_h.unwrap_or(def.required_life_l10_h),
            default_gear_efficiency: d
                .default_gear_efficiency
                .unwrap_or(def.default_gear_efficiency),
            rotor_inertia_policy: d.missing_rotor_inertia.unwrap_or(def.rotor_inertia_policy),
            housing_mass_kg: d.housing_mass_kg.unwrap_or(def.housing_mass_kg),
            max_reflected_inertia_ratio: d
                .max_reflected_inertia_ratio
                .unwrap_or(def.max_reflected_inertia_ratio),
        };
        s.validate()
            .map_err(|e| DesignFileError(format!("{}[drive] {e}", self.prefix())))?;
        if let Some(h) = d.assumed_strain_wave_life_h {
            if !(h.is_finite() && h > 0.0) {
                return Err(DesignFileError(format!(
                    "{}[drive] assumed_strain_wave_rated_life_L10_h = {h}; allowed: > 0 h",
                    self.prefix()
                )));
            }
        }
        Ok(s)
    }

    /// "FILE: " for messages about this file's keys (empty for the defaults).
    pub fn prefix(&self) -> String {
        if self.file.is_empty() {
            String::new()
        } else {
            format!("{}: ", self.file)
        }
    }

    /// Rated L10 life (h) assumed for strain-wave rows without one (default
    /// [`DEFAULT_STRAIN_WAVE_LIFE_L10_H`]).
    pub fn assumed_strain_wave_life_h(&self) -> f64 {
        self.drive
            .assumed_strain_wave_life_h
            .unwrap_or(DEFAULT_STRAIN_WAVE_LIFE_L10_H)
    }
}
