//! The design configuration file (TOML, units in the key names, unknown keys refused). Every key
//! is optional; `docs/design.md` lists them with their defaults and `data/examples/design.toml`
//! is a complete example.

use exoforge_core::sizing::{RankBy, RotorInertiaPolicy, Settings};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
    pub person: Option<PersonFile>,
    #[serde(default)]
    pub joints: BTreeMap<String, JointFile>,
    #[serde(default)]
    pub drive: DriveFile,
    #[serde(default)]
    pub hold: HoldFile,
    #[serde(default)]
    pub selection: SelectionFile,
    #[serde(default)]
    pub ratio_study: RatioFile,
    #[serde(default)]
    pub paper: PaperFile,
    #[serde(default)]
    pub battery: BatteryFile,
}

#[derive(Debug, Default, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct PersonFile {
    pub sex: Option<String>,
    pub stature_m: Option<f64>,
    pub mass_kg: Option<f64>,
    /// de-leva or dempster.
    pub bsp: Option<String>,
}

#[derive(Debug, Default, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct JointFile {
    pub assistance_fraction: Option<f64>,
    pub safety_factor: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveFile {
    #[serde(rename = "supply_voltage_V")]
    pub supply_voltage_v: Option<f64>,
    #[serde(rename = "driver_current_limit_A")]
    pub driver_current_limit_a: Option<f64>,
    pub peak_torque_fraction_of_stall: Option<f64>,
    #[serde(rename = "ambient_temperature_degC")]
    pub ambient_temperature_degc: Option<f64>,
    pub impact_factor: Option<f64>,
    #[serde(rename = "required_life_L10_h")]
    pub required_life_l10_h: Option<f64>,
    pub default_gear_efficiency: Option<f64>,
    /// Rated L10 life (h) assumed for a strain-wave gear whose catalog row has none.
    #[serde(rename = "assumed_strain_wave_rated_life_L10_h")]
    pub assumed_strain_wave_life_h: Option<f64>,
    pub missing_rotor_inertia: Option<RotorInertiaPolicy>,
    pub housing_mass_kg: Option<f64>,
    /// Reflected drive inertia limit as a multiple of the limb's own inertia about the joint.
    pub max_reflected_inertia_ratio: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoldFile {
    pub hip_flexion_deg: Option<f64>,
    pub knee_flexion_deg: Option<f64>,
    pub ankle_dorsiflexion_deg: Option<f64>,
    /// Share of the body above the hips this leg carries while holding (0.5: both feet).
    pub support_share: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelectionFile {
    pub rank_by: Option<RankBy>,
    pub top_k: Option<usize>,
    pub max_iterations: Option<usize>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioFile {
    pub min_ratio: Option<f64>,
    pub max_ratio: Option<f64>,
    pub points: Option<usize>,
}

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
    pub walking_time_h: Option<f64>,
    #[serde(rename = "energy_density_Wh_per_kg")]
    pub energy_density_wh_per_kg: Option<f64>,
    /// Fraction of generated electrical energy returned to the battery (0 = none).
    pub regeneration_efficiency: Option<f64>,
}

/// Default assistance fraction and safety factor of a joint.
pub const DEFAULT_ASSISTANCE: f64 = 1.0;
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
    pub fn read(path: &Path) -> Result<Self, DesignFileError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DesignFileError(format!("{}: cannot read: {e}", path.display())))?;
        Self::parse(&path.display().to_string(), &text)
    }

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

    pub fn assumed_strain_wave_life_h(&self) -> f64 {
        self.drive
            .assumed_strain_wave_life_h
            .unwrap_or(DEFAULT_STRAIN_WAVE_LIFE_L10_H)
    }
}
