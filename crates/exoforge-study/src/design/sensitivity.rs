//! How the chosen design holds across wearers and speeds (`design --sensitivity`): the chosen
//! drives, fixed, on the same exoskeleton worn by people at the 5th, 50th and 95th percentile of
//! stature and of body mass of the population of the design's sex (NHANES 2017–2020, the
//! corners short-heavy and tall-light included), and — where the motion has no measured ground
//! reaction, so that it may be replayed at another cadence — at 0.8 × and 1.25 × its stride
//! duration. Each variant is one pass with the drives' own mass on the model (exact for a fixed
//! design); its margins come from the same checks as the design's.

use super::model::DesignModel;
use super::summary::{failing, FailingCheck};
use super::{study_from_file, DesignRun};
use crate::error::StudyError;
use crate::motion::TimeScaling;
use crate::person::PersonSpec;
use crate::study::GroundSource;
use exoforge_core::anthropometry::Sex;
use exoforge_core::sizing::evaluate;
use exoforge_io::design_toml::DesignFile;
use exoforge_io::population_data::{stature_mass_rows, PopulationSource};
use serde::Serialize;
use std::path::Path;

/// The percentiles of the size variants.
pub const PERCENTILES: [f64; 3] = [5.0, 50.0, 95.0];
/// Stride-duration ratios of the cadence variants (motions without measured ground reactions).
pub const DURATION_RATIOS: [f64; 2] = [0.8, 1.25];

/// One joint of one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensitivityRow {
    /// The variant's name (`P50 stature and mass`, `P5 stature, P95 mass`, `P50, stride × 0.8`,
    /// …).
    pub variant: String,
    /// The wearer's stature (m).
    pub stature_m: f64,
    /// The wearer's body mass (kg).
    pub mass_kg: f64,
    /// Stride duration × this (1: the motion's own cadence).
    pub duration_ratio: f64,
    /// The joint's name.
    pub joint: String,
    /// Peak joint torque of the variant's demand with the drives on the model (N·m).
    pub peak_torque_nm: f64,
    /// Peak joint speed of that demand (rad/s).
    pub peak_speed_radps: f64,
    /// Whether the chosen drive fails no check (and lacks no data) there.
    pub passed: bool,
    /// Its smallest margin of the checks that ran (+∞ if none).
    pub min_margin: f64,
    /// The check with the smallest margin.
    pub binding_check: Option<&'static str>,
    /// The checks it fails or cannot judge.
    pub failing: Vec<FailingCheck>,
}

/// The chosen design across the variants.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The population's sex (the design's, male when the design gives none).
    pub sex: &'static str,
    /// The population the sizes come from (NHANES 2017–2020, described).
    pub population: String,
    /// One per variant and joint with a chosen drive.
    pub rows: Vec<SensitivityRow>,
    /// How the variants were made, in words.
    pub notes: Vec<String>,
}

/// The `p`-th percentile (0–100) of sorted `v`, linear between order statistics.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let x = p / 100.0 * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x.fract());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + f * (next - sorted[i])
}

impl DesignRun {
    /// The chosen design (fixed) across wearers and cadences; `cfg` and `path` are the design
    /// file the run came from.
    pub fn sensitivity(
        &self,
        cfg: &DesignFile,
        path: Option<&Path>,
    ) -> Result<Sensitivity, StudyError> {
        let chosen: Vec<Option<(usize, Option<usize>)>> = self
            .outcome
            .design
            .iter()
            .map(|c| c.map(|c| (c.motor, c.gearbox)))
            .collect();
        let base = study_from_file(cfg, path)?;
        let sex = base.person.sex.unwrap_or(Sex::Male);
        let source = PopulationSource::Nhanes;
        let rows = stature_mass_rows(source, sex).map_err(StudyError::internal)?;
        let mut statures: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let mut masses: Vec<f64> = rows.iter().map(|r| r.1).collect();
        statures.sort_by(f64::total_cmp);
        masses.sort_by(f64::total_cmp);
        let at = |p: f64| (percentile(&statures, p), percentile(&masses, p));
        let mut variants: Vec<(String, f64, f64, f64)> = PERCENTILES
            .iter()
            .map(|&p| {
                let (s, m) = at(p);
                (format!("P{p:.0} stature and mass"), s, m, 1.0)
            })
            .collect();
        let (short, light) = at(PERCENTILES[0]);
        let (tall, heavy) = at(PERCENTILES[2]);
        variants.push(("P5 stature, P95 mass".into(), short, heavy, 1.0));
        variants.push(("P95 stature, P5 mass".into(), tall, light, 1.0));
        let mut notes = vec![format!(
            "sizes: {} ({} rows), percentiles of stature and of mass taken separately",
            source.describe(sex),
            rows.len()
        )];
        let measured_ground = matches!(self.model.prepared.ground, GroundSource::Measured { .. });
        if measured_ground {
            notes.push("cadence: not varied — the motion's measured ground reaction belongs to its own cadence (a motion without one is replayed at 0.8 × and 1.25 × its stride duration)".into());
        } else {
            let (s, m) = at(50.0);
            for r in DURATION_RATIOS {
                variants.push((format!("P50, stride × {r}"), s, m, r));
            }
        }
        // The chosen drives' masses, the same in every variant.
        let masses: Vec<Option<f64>> = chosen
            .iter()
            .zip(&self.final_evaluations())
            .map(|(c, e)| c.and(e.and_then(|e| e.mass_kg)))
            .collect();
        let mut out = Vec::new();
        for (name, stature_m, mass_kg, ratio) in variants {
            let mut study = base.clone();
            study.person = PersonSpec {
                sex: Some(sex),
                stature_m: Some(stature_m),
                body_mass_kg: Some(mass_kg),
                ..base.person.clone()
            };
            if ratio != 1.0 {
                study.motion.time_scaling = Some(TimeScaling::Ratio(ratio));
            }
            let model = DesignModel::new(study.prepare()?, cfg)?;
            let exo = model.exo_with(&masses);
            let profiles = model.profiles(&model.torques(Some(&exo))?)?;
            for ((j, p), c) in model.joints.iter().zip(&profiles).zip(&chosen) {
                let req = p.requirements();
                let Some((motor, gearbox)) = c else {
                    continue;
                };
                let e = evaluate(
                    p,
                    &req,
                    &self.parts.motor_specs[*motor],
                    gearbox.map(|g| &self.parts.gearbox_specs[g]),
                    &self.settings,
                );
                let failing = failing(&e);
                out.push(SensitivityRow {
                    variant: name.clone(),
                    stature_m,
                    mass_kg,
                    duration_ratio: ratio,
                    joint: j.name.clone(),
                    peak_torque_nm: req.peak_torque_nm,
                    peak_speed_radps: req.peak_speed_radps,
                    passed: failing.is_empty(),
                    min_margin: e.min_margin(),
                    binding_check: e.limiting().map(|c| c.name),
                    failing,
                });
            }
        }
        Ok(Sensitivity {
            sex: sex.name(),
            population: source.describe(sex),
            rows: out,
            notes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::percentile;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.0), 1.0);
        assert_eq!(percentile(&v, 50.0), 3.0);
        assert_eq!(percentile(&v, 100.0), 5.0);
        assert!((percentile(&v, 5.0) - 1.2).abs() < 1e-12);
    }
}
