//! The Study panel's inputs as the user typed them, and their translation into the design file
//! every front end shares (`exoforge_study::io::design_toml::DesignFile`). Only parsing here:
//! every range is checked by the study library, whose message is shown next to the field it
//! names ([`field_of_message`]).

use exoforge_study::core::sizing::RankBy;
use exoforge_study::io::design_toml::{DesignFile, JointFile, PersonFile};
use exoforge_study::ExoSpec;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The Study panel's fields, as typed (numbers as text; empty = not given). Saved with a study
/// as its inputs and restored when it is reopened.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct StudyForm {
    /// `trial`: the motion's own subject (Winter's: 56.7 kg, segments from the markers);
    /// `table`: sex, stature and mass through the body-segment table.
    pub person: String,
    /// `male` or `female` (with `table`).
    pub sex: String,
    /// Stature (m), with `table`.
    pub stature_m: String,
    /// Body mass (kg), with `table`.
    pub mass_kg: String,
    /// `de-leva` or `dempster`.
    pub bsp: String,
    /// A bundled motion's name, or the name of an uploaded file.
    pub motion: String,
    /// Where the server keeps an uploaded motion (set by the server, not the page).
    pub motion_path: Option<PathBuf>,
    /// Duration of a cycle-normalised motion (s).
    pub cycle_duration_s: String,
    /// `example` or `uploaded`.
    pub exoskeleton: String,
    /// The uploaded exoskeleton TOML's name and text.
    pub exoskeleton_name: String,
    /// The uploaded exoskeleton TOML's text.
    pub exoskeleton_toml: String,
    /// Share of the joint torque the drives supply (0–1), for every actuated joint.
    pub assistance_fraction: String,
    /// Factor on the joint torques, for every actuated joint.
    pub safety_factor: String,
    /// Supply voltage (V).
    pub supply_voltage_v: String,
    /// Motor driver's current limit (A).
    pub driver_current_limit_a: String,
    /// Required gear L10 life (h).
    pub required_life_l10_h: String,
    /// `mass`, `price` or `margin`.
    pub rank_by: String,
}

/// A bad input: the field it belongs to (a form field's name) and the message.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldError {
    /// The form field's name (`mass_kg`, …), or `study` when no field is named.
    pub field: &'static str,
    /// The library's or the parser's message.
    pub message: String,
}

impl StudyForm {
    /// The defaults: Winter's trial with its own subject, the bundled example exoskeleton,
    /// the design file's defaults (what `exoforge design` without arguments runs).
    pub fn defaults() -> Self {
        StudyForm {
            person: "trial".into(),
            sex: "male".into(),
            bsp: "de-leva".into(),
            motion: "winter-walking".into(),
            exoskeleton: "example".into(),
            rank_by: "mass".into(),
            ..Default::default()
        }
    }

    /// Writes an uploaded exoskeleton to `dir` (the study reads exoskeletons from files) and
    /// returns the design file the fields describe; assistance and safety factor apply to
    /// every joint the exoskeleton actuates.
    pub fn design_file(&self, dir: &std::path::Path) -> Result<DesignFile, FieldError> {
        let number =
            |field: &'static str, label: &str, text: &str| -> Result<Option<f64>, FieldError> {
                let t = text.trim();
                if t.is_empty() {
                    return Ok(None);
                }
                t.parse::<f64>().map(Some).map_err(|_| FieldError {
                    field,
                    message: format!("{label}: '{t}' is not a number"),
                })
            };
        let mut cfg = DesignFile {
            motion: Some(match &self.motion_path {
                Some(p) => p.display().to_string(),
                None => self.motion.clone(),
            }),
            ..Default::default()
        };
        cfg.cycle_duration_s = number(
            "cycle_duration_s",
            "cycle duration (s)",
            &self.cycle_duration_s,
        )?;
        if self.person == "table" {
            cfg.person = Some(PersonFile {
                sex: Some(self.sex.clone()).filter(|s| !s.is_empty()),
                stature_m: number("stature_m", "stature (m)", &self.stature_m)?,
                mass_kg: number("mass_kg", "body mass (kg)", &self.mass_kg)?,
                bsp: Some(self.bsp.clone()).filter(|s| !s.is_empty()),
            });
        }
        let exo = match self.exoskeleton.as_str() {
            "uploaded" => {
                let path = dir.join(upload_file_name("exoskeleton.toml", &self.exoskeleton_name));
                std::fs::write(&path, &self.exoskeleton_toml).map_err(|e| FieldError {
                    field: "exoskeleton",
                    message: format!("cannot keep the uploaded exoskeleton: {e}"),
                })?;
                cfg.exoskeleton = Some(path.clone());
                ExoSpec::File(path)
            }
            _ => ExoSpec::Example,
        };
        let assistance = number(
            "assistance_fraction",
            "assistance fraction",
            &self.assistance_fraction,
        )?;
        let safety = number("safety_factor", "safety factor", &self.safety_factor)?;
        if assistance.is_some() || safety.is_some() {
            let loaded = exo.load().map_err(|e| FieldError {
                field: "exoskeleton",
                message: e.to_string(),
            })?;
            for a in loaded.iter().flat_map(|e| &e.exoskeleton.actuators) {
                cfg.joints.insert(
                    a.joint.clone(),
                    JointFile {
                        assistance_fraction: assistance,
                        safety_factor: safety,
                    },
                );
            }
        }
        cfg.drive.supply_voltage_v = number(
            "supply_voltage_v",
            "supply voltage (V)",
            &self.supply_voltage_v,
        )?;
        cfg.drive.driver_current_limit_a = number(
            "driver_current_limit_a",
            "driver current limit (A)",
            &self.driver_current_limit_a,
        )?;
        cfg.drive.required_life_l10_h = number(
            "required_life_l10_h",
            "required life L10 (h)",
            &self.required_life_l10_h,
        )?;
        cfg.selection.rank_by = Some(match self.rank_by.as_str() {
            "" | "mass" => RankBy::Mass,
            "price" => RankBy::Price,
            "margin" => RankBy::Margin,
            other => {
                return Err(FieldError {
                    field: "rank_by",
                    message: format!("rank by '{other}'; allowed: mass, price, margin"),
                })
            }
        });
        Ok(cfg)
    }

    /// Sets a field by its form name (unknown names are ignored: the page has no others).
    pub fn set(&mut self, name: &str, value: String) {
        let slot = match name {
            "person" => &mut self.person,
            "sex" => &mut self.sex,
            "stature_m" => &mut self.stature_m,
            "mass_kg" => &mut self.mass_kg,
            "bsp" => &mut self.bsp,
            "motion" => &mut self.motion,
            "cycle_duration_s" => &mut self.cycle_duration_s,
            "exoskeleton" => &mut self.exoskeleton,
            "assistance_fraction" => &mut self.assistance_fraction,
            "safety_factor" => &mut self.safety_factor,
            "supply_voltage_v" => &mut self.supply_voltage_v,
            "driver_current_limit_a" => &mut self.driver_current_limit_a,
            "required_life_l10_h" => &mut self.required_life_l10_h,
            "rank_by" => &mut self.rank_by,
            _ => return,
        };
        *slot = value;
    }
}

/// A safe local file name for an upload: the user's name reduced to `[A-Za-z0-9._-]`, keeping
/// its extension (the study picks the reader by it); `fallback` when nothing is left.
pub fn upload_file_name(fallback: &str, given: &str) -> String {
    let base = given.rsplit(['/', '\\']).next().unwrap_or("");
    let clean: String = base
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let clean = clean.trim_start_matches('.').to_string();
    if clean.is_empty() {
        fallback.to_string()
    } else {
        clean
    }
}

/// The form field a study message is about, from the key or flag it names (`[person]
/// stature_m`, `supply_voltage_V`, …); `None` when it names none (shown above the form).
pub fn field_of_message(message: &str) -> Option<&'static str> {
    const KEYS: [(&str, &str); 11] = [
        ("cycle_duration", "cycle_duration_s"),
        ("stature_m", "stature_m"),
        ("mass_kg", "mass_kg"),
        ("[person] sex", "sex"),
        ("[person] bsp", "bsp"),
        ("assistance_fraction", "assistance_fraction"),
        ("safety_factor", "safety_factor"),
        ("supply_voltage", "supply_voltage_v"),
        ("driver_current_limit", "driver_current_limit_a"),
        ("required_life", "required_life_l10_h"),
        ("motion", "motion"),
    ];
    KEYS.iter()
        .find(|(k, _)| message.contains(k))
        .map(|(_, f)| *f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upload_names_cannot_leave_the_folder_or_carry_markup() {
        assert_eq!(upload_file_name("x.csv", "../../etc/passwd"), "passwd");
        assert_eq!(upload_file_name("x.csv", "<script>.mot"), "_script_.mot");
        assert_eq!(upload_file_name("x.csv", "..."), "x.csv");
    }

    #[test]
    fn a_typed_number_that_is_not_one_names_its_field() {
        let f = StudyForm {
            person: "table".into(),
            stature_m: "tall".into(),
            ..StudyForm::defaults()
        };
        let e = f.design_file(std::path::Path::new(".")).unwrap_err();
        assert_eq!(e.field, "stature_m");
        assert!(
            e.message.contains("'tall' is not a number"),
            "{}",
            e.message
        );
    }

    #[test]
    fn the_defaults_are_the_design_files_defaults() {
        let cfg = StudyForm::defaults()
            .design_file(std::path::Path::new("."))
            .unwrap();
        assert!(cfg.person.is_none() && cfg.joints.is_empty() && cfg.exoskeleton.is_none());
        assert_eq!(cfg.motion.as_deref(), Some("winter-walking"));
    }
}
