//! A given design checked beside the chosen one (`design --compare 'MOTOR+GEARBOX'`): the same
//! motor and gearbox at every sized joint, on the model with its own mass (one pass is exact:
//! a fixed design's mass does not depend on the demand), every check against that demand.

use super::summary::{failing, FailingCheck};
use super::DesignRun;
use crate::error::StudyError;
use exoforge_core::sizing::{evaluate, Check, Evaluation};
use serde::Serialize;

/// One joint of a compared design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparedJoint {
    /// The joint's name.
    pub joint: String,
    /// The given design at this joint: passes every check (none fails or lacks data).
    pub passed: bool,
    /// Its total mass by the evaluation's rule, motor + gearbox + housing (kg), if known.
    pub mass_kg: Option<f64>,
    /// Motor + gearbox price where both are known (in one currency).
    pub price: Option<f64>,
    /// Smallest margin (share of the limit left) of the checks that ran (+∞ if none).
    pub min_margin: f64,
    /// Name of the check with that smallest margin.
    pub limiting_check: Option<&'static str>,
    /// The checks that fail or lack data, with their figures.
    pub failing: Vec<FailingCheck>,
    /// Every check, in `CheckId::ALL` order.
    pub checks: Vec<Check>,
    /// Peak joint torque of the demand on the model with this design's mass (N·m).
    pub peak_torque_nm: f64,
    /// RMS joint torque of that demand, time-weighted (N·m).
    pub rms_torque_nm: f64,
    /// The run's chosen design at this joint, for the side by side.
    pub chosen: Option<String>,
    /// The chosen design's mass (kg), if known.
    pub chosen_mass_kg: Option<f64>,
    /// The chosen design's smallest margin.
    pub chosen_min_margin: Option<f64>,
}

/// A given design at every sized joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// `MOTOR + GEARBOX` (or `MOTOR` for an integrated actuator) as found in the catalog.
    pub design: String,
    /// One per sized joint, in the model's joint order.
    pub joints: Vec<ComparedJoint>,
    /// Derived (not sourced) figures of its parts, each with its rule.
    pub derived_figures: Vec<String>,
}

impl DesignRun {
    /// Checks the design `spec` (`'MOTOR+GEARBOX'`, or `'MOTOR'` for an integrated actuator;
    /// catalog keys) at every sized joint beside the chosen one.
    pub fn compare(&self, spec: &str) -> Result<Comparison, StudyError> {
        let parts = &self.parts;
        let (motor_key, gearbox_key) = match spec.split_once('+') {
            Some((m, g)) => (m.trim(), Some(g.trim())),
            None => (spec.trim(), None),
        };
        for key in std::iter::once(motor_key).chain(gearbox_key) {
            if parts.excluded.iter().any(|x| x == key) {
                return Err(StudyError::input(format!(
                    "--compare '{spec}': '{key}' is left out of the design: its identity is uncertain (--allow-uncertain-identity to consider it) or, with --strict-data, a figure it needs is only derived"
                )));
            }
        }
        let motor = parts
            .motor_specs
            .iter()
            .position(|m| m.key == motor_key)
            .ok_or_else(|| {
                StudyError::input(format!(
                    "--compare '{spec}': no motor '{motor_key}' in {} (see `exoforge catalog list`; a design is 'MOTOR+GEARBOX', or 'MOTOR' for an integrated actuator)",
                    parts.source
                ))
            })?;
        let gearbox = match gearbox_key {
            Some(g) => Some(
                parts
                    .gearbox_specs
                    .iter()
                    .position(|x| x.key == g)
                    .ok_or_else(|| {
                        StudyError::input(format!(
                            "--compare '{spec}': no gearbox '{g}' in {}",
                            parts.source
                        ))
                    })?,
            ),
            None if parts.motor_specs[motor].needs_gearbox => {
                return Err(StudyError::input(format!(
                    "--compare '{spec}': motor '{motor_key}' has no integrated gear: name its gearbox, 'MOTOR+GEARBOX'"
                )))
            }
            None => None,
        };
        let motor_spec = &parts.motor_specs[motor];
        let gearbox_spec = gearbox.map(|g| &parts.gearbox_specs[g]);
        // Its mass at every joint (from the evaluation's rule: motor + gearbox + housing).
        let evaluate_on = |p: &exoforge_core::sizing::JointProfile| -> Evaluation {
            evaluate(
                p,
                &p.requirements(),
                motor_spec,
                gearbox_spec,
                &self.settings,
            )
        };
        let mass = evaluate_on(&self.with_design[0]).mass_kg;
        let masses = vec![mass; self.model.joints.len()];
        let exo = self.model.exo_with(&masses);
        let profiles = self.model.profiles(&self.model.torques(Some(&exo))?)?;
        let finals = self.final_evaluations();
        let joints = self
            .model
            .joints
            .iter()
            .zip(&profiles)
            .enumerate()
            .map(|(k, (j, p))| {
                let e = evaluate_on(p);
                let req = p.requirements();
                let failing = failing(&e);
                ComparedJoint {
                    joint: j.name.clone(),
                    passed: failing.is_empty(),
                    mass_kg: e.mass_kg,
                    price: e.price,
                    min_margin: e.min_margin(),
                    limiting_check: e.limiting().map(|c| c.name),
                    failing,
                    checks: e.checks.to_vec(),
                    peak_torque_nm: req.peak_torque_nm,
                    rms_torque_nm: req.rms_torque_nm,
                    chosen: self.outcome.design[k].map(|c| parts.candidate_name(&c)),
                    chosen_mass_kg: finals[k].and_then(|e| e.mass_kg),
                    chosen_min_margin: finals[k].map(|e| e.min_margin()),
                }
            })
            .collect();
        let derived = parts.derived_figures_of(motor, gearbox);
        Ok(Comparison {
            design: match gearbox_spec {
                Some(g) => format!("{} + {}", motor_spec.key, g.key),
                None => motor_spec.key.clone(),
            },
            joints,
            derived_figures: derived,
        })
    }
}
