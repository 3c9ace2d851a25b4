//! The exoskeleton description file (TOML), every unit in the key name. Example (the shape of
//! `data/examples/exo_lower_limb.toml`, shortened):
//!
//! ```toml
//! name = "hip-knee-ankle exoskeleton"
//!
//! [frame.thigh]            # one table per segment: pelvis, thigh, shank, foot (leg) or
//! mass_kg = 1.2            # trunk, upper_arm, forearm, hand (arm)
//! along_m = 0.18           # from the proximal joint along the segment (foot: toward the toes)
//! normal_m = 0.06          # perpendicular, 90° CCW seen from the right (anterior when hanging)
//! inertia_kgm2 = 0.012     # about its own CoM, medio-lateral axis
//!
//! [actuator.knee]
//! mass_kg = 0.9
//! mount = "proximal"       # or "distal": the segment that carries the housing
//! along_m = 0.0            # offsets from the joint centre, in that segment's axes
//! normal_m = 0.07
//! rotor_inertia_kgm2 = 3.06e-4   # with gear_ratio: armature = J_rotor · N²
//! gear_ratio = 160
//! # or: reflected_inertia_kgm2 = 7.8
//!
//! [actuator.ankle]
//! # … mass, mount, offsets and inertia as above, and the drive's role:
//! assistance_fraction = 0.3      # the share of the joint torque it supplies (default 1;
//!                                # the design's [joints.ankle] overrides it)
//! backdriven_in_swing = false    # a cable/strap that goes slack in swing, a clutch (default
//!                                # true: rigid, the transparency limit applies)
//!
//! [payload]                # on the root segment (pelvis / trunk)
//! mass_kg = 8.0
//! along_m = 0.35           # height above the first joint (hip / shoulder)
//! normal_m = -0.15         # anterior offset (negative: behind, a backpack)
//! ```

use exoforge_core::exoskeleton::{Actuator, DriveRole, Exoskeleton, MassElement, Mount};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Errors reading an exoskeleton file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ExoFileError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The text is not valid TOML for the schema (syntax, type, missing or unknown key).
    #[error("{file}: {message}")]
    Parse {
        /// The file's name.
        file: String,
        /// The TOML parser's message.
        message: String,
    },
    /// A value out of range or an inconsistent set of inertia keys in one table.
    #[error("{file}: [{table}] {message}")]
    Value {
        /// The file's name.
        file: String,
        /// The table, e.g. `actuator.knee`.
        table: String,
        /// The key, its value and what is allowed.
        message: String,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExoFile {
    #[serde(default)]
    name: String,
    #[serde(default)]
    frame: BTreeMap<String, ElementFile>,
    #[serde(default)]
    actuator: BTreeMap<String, ActuatorFile>,
    payload: Option<ElementFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ElementFile {
    mass_kg: f64,
    #[serde(default)]
    along_m: f64,
    #[serde(default)]
    normal_m: f64,
    #[serde(default)]
    inertia_kgm2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActuatorFile {
    mass_kg: f64,
    mount: Mount,
    #[serde(default)]
    along_m: f64,
    #[serde(default)]
    normal_m: f64,
    #[serde(default)]
    inertia_kgm2: f64,
    reflected_inertia_kgm2: Option<f64>,
    rotor_inertia_kgm2: Option<f64>,
    gear_ratio: Option<f64>,
    assistance_fraction: Option<f64>,
    backdriven_in_swing: Option<bool>,
}

impl ElementFile {
    fn element(&self) -> MassElement {
        MassElement {
            mass_kg: self.mass_kg,
            along_m: self.along_m,
            normal_m: self.normal_m,
            inertia_kgm2: self.inertia_kgm2,
        }
    }
}

/// Parses an exoskeleton description. Value ranges are checked when it is applied to a chain
/// ([`Exoskeleton::apply`]); the drivetrain inertia rule is checked here.
pub fn parse_exoskeleton(file: &str, text: &str) -> Result<Exoskeleton, ExoFileError> {
    let parsed: ExoFile = toml::from_str(text).map_err(|e| ExoFileError::Parse {
        file: file.into(),
        message: e.to_string(),
    })?;
    let mut actuators = Vec::new();
    for (joint, a) in &parsed.actuator {
        let value_error = |message: String| ExoFileError::Value {
            file: file.into(),
            table: format!("actuator.{joint}"),
            message,
        };
        let reflected = match (a.reflected_inertia_kgm2, a.rotor_inertia_kgm2, a.gear_ratio) {
            (Some(j), None, None) => j,
            (None, Some(rotor), Some(ratio)) => {
                if !(ratio.is_finite() && (1.0..=10_000.0).contains(&ratio)) {
                    return Err(value_error(format!("gear_ratio = {ratio}; allowed: 1 to 10000")));
                }
                if !(rotor.is_finite() && (0.0..=1.0).contains(&rotor)) {
                    return Err(value_error(format!("rotor_inertia_kgm2 = {rotor}; allowed: 0 to 1 kg·m²")));
                }
                rotor * ratio * ratio
            }
            (None, None, None) => 0.0,
            _ => {
                return Err(value_error(
                    "give either reflected_inertia_kgm2, or rotor_inertia_kgm2 together with gear_ratio".into(),
                ))
            }
        };
        if let Some(a) = a.assistance_fraction {
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(value_error(format!(
                    "assistance_fraction = {a}; allowed: 0 to 1 (the share of the joint torque the drive supplies)"
                )));
            }
        }
        actuators.push(Actuator {
            joint: joint.clone(),
            body: MassElement {
                mass_kg: a.mass_kg,
                along_m: a.along_m,
                normal_m: a.normal_m,
                inertia_kgm2: a.inertia_kgm2,
            },
            mount: a.mount,
            reflected_inertia_kgm2: reflected,
            role: DriveRole {
                assistance_fraction: a.assistance_fraction,
                backdriven_in_swing: a.backdriven_in_swing.unwrap_or(true),
            },
        });
    }
    Ok(Exoskeleton {
        name: parsed.name,
        frames: parsed
            .frame
            .iter()
            .map(|(segment, e)| (segment.clone(), e.element()))
            .collect(),
        actuators,
        payload: parsed.payload.as_ref().map(ElementFile::element),
    })
}

/// Reads an exoskeleton description file ([`crate::input::read_text`], then
/// [`parse_exoskeleton`]).
pub fn read_exoskeleton(path: &Path) -> Result<Exoskeleton, ExoFileError> {
    let text = crate::input::read_text(path)?;
    parse_exoskeleton(&path.display().to_string(), &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = include_str!("../../../data/examples/exo_lower_limb.toml");

    #[test]
    fn example_file_parses_with_reflected_inertia_from_the_gear_ratio() {
        let exo = parse_exoskeleton("exo.toml", EXAMPLE).unwrap();
        let knee = exo.actuators.iter().find(|a| a.joint == "knee").unwrap();
        assert!((knee.reflected_inertia_kgm2 - 3.06e-4 * 160.0 * 160.0).abs() < 1e-9);
        assert_eq!(knee.mount, Mount::Proximal);
        assert!(exo.payload.is_some() && !exo.frames.is_empty());
        assert_eq!(knee.role, DriveRole::default());
        let ankle = exo.actuators.iter().find(|a| a.joint == "ankle").unwrap();
        assert_eq!(ankle.role.assistance_fraction, Some(0.3));
        assert!(!ankle.role.backdriven_in_swing);
    }

    #[test]
    fn unknown_keys_missing_units_and_ambiguous_inertia_are_rejected() {
        let e = parse_exoskeleton("e.toml", "[frame.thigh]\nmass = 1.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("e.toml") && e.contains("mass"), "{e}");
        let e = parse_exoskeleton(
            "e.toml",
            "[actuator.knee]\nmass_kg = 1\nmount = \"middle\"\n",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("middle") && e.contains("proximal") && e.contains("distal"),
            "{e}"
        );
        let text = "[actuator.knee]\nmass_kg = 1\nmount = \"distal\"\nreflected_inertia_kgm2 = 1\ngear_ratio = 100\n";
        let e = parse_exoskeleton("e.toml", text).unwrap_err().to_string();
        assert!(e.contains("actuator.knee") && e.contains("either"), "{e}");
        let text = "[actuator.knee]\nmass_kg = 1\nmount = \"distal\"\nrotor_inertia_kgm2 = 1e-4\ngear_ratio = 0.5\n";
        let e = parse_exoskeleton("e.toml", text).unwrap_err().to_string();
        assert!(
            e.contains("gear_ratio = 0.5") && e.contains("1 to 10000"),
            "{e}"
        );
        let text =
            "[actuator.ankle]\nmass_kg = 1\nmount = \"proximal\"\nassistance_fraction = 1.5\n";
        let e = parse_exoskeleton("e.toml", text).unwrap_err().to_string();
        assert!(
            e.contains("e.toml")
                && e.contains("actuator.ankle")
                && e.contains("assistance_fraction = 1.5")
                && e.contains("0 to 1"),
            "{e}"
        );
    }
}
