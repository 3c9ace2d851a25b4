//! The hydraulic leg geometry file of `exoforge hydraulic --geometry` (TOML, units in key names;
//! example `data/examples/hydraulic_leg.toml`, meaning of the layout keys in
//! `docs/hydraulics.md`). This module is the schema and the reader; the values are checked
//! where they are used (`exoforge_core::hydraulics`), each error naming the key.

use serde::Deserialize;
use std::path::Path;

/// Errors reading a geometry file; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum GeometryFileError {
    /// The file could not be read ([`crate::input`]'s rules).
    #[error(transparent)]
    Io(#[from] crate::input::InputError),
    /// The text is not valid TOML for [`GeometryFile`] (syntax, type or unknown key).
    #[error("{file}: {message}")]
    Parse {
        /// The file's name as given.
        file: String,
        /// The TOML parser's message (names the key and line).
        message: String,
    },
}

/// The geometry file (every field optional; unknown keys are errors).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryFile {
    /// Supply pressure (MPa; default 8, `--pressure-MPa` overrides).
    #[serde(rename = "pressure_MPa")]
    pub pressure_mpa: Option<f64>,
    /// Fraction of the supply pressure lost between pump and chamber, 0 ≤ loss < 1 (default 0).
    pub pressure_loss_fraction: Option<f64>,
    /// Rod diameter ÷ bore for sized cylinders, 0 < ratio < 1 (default 0.5).
    pub rod_to_bore_ratio: Option<f64>,
    /// Smallest allowed moment arm of a cylinder about its joint (mm, ≥ 0; default 10).
    pub min_moment_arm_mm: Option<f64>,
    /// Safety factor on the rods' Euler buckling load (default 3.5).
    pub buckling_safety_factor: Option<f64>,
    /// The bundled layout's parameters (fractions of the segment lengths) to change.
    pub layout: Option<LayoutFile>,
    /// Joint ranges of motion (deg) for the full-range stroke, e.g. knee = [0, 120].
    #[serde(default, deserialize_with = "exoforge_core::exact_array::option_map")]
    pub range_of_motion_deg: Option<std::collections::BTreeMap<String, [f64; 2]>>,
    /// `[[cylinder]]` entries; a joint with neither a cylinder nor a rotary entry gets the
    /// layout's cylinder.
    #[serde(default)]
    pub cylinder: Vec<CylinderFile>,
    /// `[[rotary]]` entries: joints driven by a rotary vane motor instead of a cylinder.
    #[serde(default)]
    pub rotary: Vec<RotaryFile>,
}

/// `[layout]`: the bundled layout's parameters, fractions of the thigh (`…_t`) or shank
/// (`…_l`) length (Glowinski et al. 2020, fig. 2).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutFile {
    /// a*: pelvis pin of the hip cylinder above the hip, × thigh length.
    pub a_star_t: Option<f64>,
    /// c*: hip cylinder's anterior offset, × thigh length.
    pub c_star_t: Option<f64>,
    /// a_t: thigh pin of the hip cylinder above the knee, × thigh length.
    pub a_t_t: Option<f64>,
    /// b*_t: thigh pin of the knee cylinder below the hip, × thigh length.
    pub b_star_t_t: Option<f64>,
    /// b_t: knee cylinder's posterior offset, × thigh length.
    pub b_t_t: Option<f64>,
    /// a_l: shank pin of the knee cylinder below the knee, × shank length.
    pub a_l_l: Option<f64>,
    /// b*_l: shank pin of the ankle cylinder below the knee, × shank length.
    pub b_star_l_l: Option<f64>,
    /// b_l: ankle cylinder's anterior offset on the shank, × shank length.
    pub b_l_l: Option<f64>,
    /// b_f: foot pin anterior of the ankle, × shank length.
    pub b_f_l: Option<f64>,
    /// h_f: foot pin above the ankle, × shank length.
    pub h_f_l: Option<f64>,
}

/// `[[cylinder]]`: a cylinder given point by point (points in the segment's frame, m; sizes
/// in mm).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderFile {
    /// The joint it drives (hip, knee, ankle); also the default name.
    pub joint: String,
    /// Name in the outputs (default: the joint).
    pub name: Option<String>,
    /// Segment holding the barrel's pin (default: the layout's, for this joint).
    pub base_segment: Option<String>,
    /// Barrel pin (x, y) in `base_segment`'s frame (m); give with `base_segment`.
    #[serde(default, deserialize_with = "exoforge_core::exact_array::option")]
    pub base_point_m: Option<[f64; 2]>,
    /// Segment holding the rod's pin (default: the layout's, for this joint).
    pub rod_segment: Option<String>,
    /// Rod pin (x, y) in `rod_segment`'s frame (m); give with `rod_segment`.
    #[serde(default, deserialize_with = "exoforge_core::exact_array::option")]
    pub rod_point_m: Option<[f64; 2]>,
    /// Bore (mm); with `rod_mm` a given size, otherwise the cylinder is sized.
    pub bore_mm: Option<f64>,
    /// Rod diameter (mm); give with `bore_mm`.
    pub rod_mm: Option<f64>,
    /// Stroke (mm), for the stroke check.
    pub stroke_mm: Option<f64>,
    /// Pin-to-pin length when fully retracted (mm), for the stroke check.
    pub retracted_length_mm: Option<f64>,
    /// Retracted length minus stroke (end caps, piston, glands), for the fit check.
    pub dead_length_mm: Option<f64>,
    /// How its ends are held, for the rod's buckling check: "pinned-pinned" (default),
    /// "fixed-pinned", "fixed-fixed" or "fixed-free".
    pub end_condition: Option<String>,
}

/// `[[rotary]]`: a rotary vane motor on a joint.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotaryFile {
    /// The joint it drives (hip, knee, ankle).
    pub joint: String,
    /// Displaced volume per radian (cm³/rad); absent: the motor is sized.
    pub displacement_cm3_per_rad: Option<f64>,
}

/// Parses a geometry file's text; `file` names it in errors.
pub fn parse_geometry(file: &str, text: &str) -> Result<GeometryFile, GeometryFileError> {
    toml::from_str(text).map_err(|e| GeometryFileError::Parse {
        file: file.to_string(),
        message: e.to_string(),
    })
}

/// Reads a geometry file ([`crate::input::read_text`], then [`parse_geometry`]).
pub fn read_geometry(path: &Path) -> Result<GeometryFile, GeometryFileError> {
    let text = crate::input::read_text(path)?;
    parse_geometry(&path.display().to_string(), &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_example_file_parses_and_unknown_keys_are_named() {
        let text = include_str!("../../../data/examples/hydraulic_leg.toml");
        let g = parse_geometry("hydraulic_leg.toml", text).unwrap();
        assert_eq!(g.pressure_mpa, Some(8.0));
        assert_eq!(g.layout.as_ref().and_then(|l| l.a_star_t), Some(0.20));
        assert_eq!(g.cylinder[0].joint, "knee");
        assert_eq!(g.cylinder[0].bore_mm, Some(20.0));
        let e = parse_geometry("g.toml", "pressure_bar = 80\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("g.toml") && e.contains("pressure_bar"), "{e}");
    }
}
