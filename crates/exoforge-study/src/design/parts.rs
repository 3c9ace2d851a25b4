//! The catalog's parts as the sizing sees them.

use crate::error::StudyError;
use exoforge_catalog::{Catalog, DataPolicy, Gearbox, GearboxKind, Motor, Provenance};
use exoforge_core::sizing::{
    evaluate, Candidate, Evaluation, GearboxSpec, JointProfile, LifeConvention, MotorSpec, Settings,
};

/// The catalog's motors and gearboxes with their sizing specs (same order).
#[derive(Clone, Debug)]
pub struct Parts {
    /// The catalog's motors the policy admits.
    pub motors: Vec<Motor>,
    /// The catalog's gearboxes the policy admits.
    pub gearboxes: Vec<Gearbox>,
    /// The sizing spec of each motor ([`motor_spec`]), same index as `motors`.
    pub motor_specs: Vec<MotorSpec>,
    /// The sizing spec of each gearbox, same index as `gearboxes`.
    pub gearbox_specs: Vec<GearboxSpec>,
    /// Where the parts came from (the catalog's path).
    pub source: String,
    /// What the design may use: derived figures (flagged), rows of uncertain identity.
    pub policy: DataPolicy,
    /// Rows the policy left out (uncertain identity, or a required figure only derived).
    pub excluded: Vec<String>,
}

/// A catalog motor for the sizing: a geared actuator (integrated ratio) with its ratings at the
/// output, k_t·N and J·N², evaluated without an external gearbox.
pub fn motor_spec(m: &Motor) -> MotorSpec {
    let n = m.integrated_ratio.unwrap_or(1.0);
    MotorSpec {
        key: m.part.clone(),
        kind: m.kind.to_string(),
        nominal_voltage_v: m.nominal_voltage.map(|v| v.si()),
        no_load_speed_radps: m.no_load_speed.map(|v| v.si()),
        continuous_torque_nm: m.continuous_torque().map(|v| v.si()),
        stall_torque_nm: m.stall_torque.map(|v| v.si()),
        peak_torque_nm: m.peak_torque.map(|v| v.si()),
        max_speed_radps: m.max_speed.map(|v| v.si()),
        torque_constant_nm_per_a: m.torque_constant.map(|v| v.si() * n),
        terminal_resistance_ohm: m.terminal_resistance.map(|v| v.si()),
        rotor_inertia_kgm2: m.rotor_inertia.map(|v| v.si() * n * n),
        thermal_resistance_winding_housing_k_per_w: m
            .thermal_resistance_winding_housing
            .map(|v| v.si()),
        thermal_resistance_housing_ambient_k_per_w: m
            .thermal_resistance_housing_ambient
            .map(|v| v.si()),
        max_winding_temperature_k: m.max_winding_temperature.map(|v| v.si()),
        mass_kg: m.mass.map(|v| v.si()),
        price: m.price,
        currency: m.currency.clone(),
        needs_gearbox: m.integrated_ratio.is_none(),
    }
}

/// A catalog gearbox for the sizing; a strain-wave row without a rated life gets
/// `assumed_life_h` (L10, flagged).
pub fn gearbox_spec(g: &Gearbox, assumed_life_h: f64) -> GearboxSpec {
    let life = g.rated_life.map(|t| t.si() / 3600.0);
    let conv = g.life_convention.map(|c| match c {
        exoforge_catalog::LifeConvention::L10 => LifeConvention::L10,
        exoforge_catalog::LifeConvention::L50 => LifeConvention::L50,
    });
    let assume = life.is_none() && g.kind == GearboxKind::StrainWave;
    GearboxSpec {
        key: g.part.clone(),
        kind: g.kind.to_string(),
        ratio: g.ratio,
        efficiency: g.efficiency,
        average_torque_limit_nm: g.average_torque_limit.map(|v| v.si()),
        repeated_peak_torque_nm: g.repeated_peak_torque.map(|v| v.si()),
        momentary_peak_torque_nm: g.momentary_peak_torque.map(|v| v.si()),
        max_input_speed_radps: g.max_input_speed.map(|v| v.si()),
        average_input_speed_radps: g.average_input_speed.map(|v| v.si()),
        input_inertia_kgm2: g.input_inertia.map(|v| v.si()),
        rated_torque_nm: g.rated_torque.map(|v| v.si()),
        rated_input_speed_radps: g.rated_input_speed.map(|v| v.si()),
        rated_life_h: if assume { Some(assumed_life_h) } else { life },
        life_convention: if assume {
            Some(LifeConvention::L10)
        } else {
            conv
        },
        life_assumed: assume,
        mass_kg: g.mass.map(|v| v.si()),
        price: g.price,
        currency: g.currency.clone(),
    }
}

/// Every motor and gearbox of the catalog that `policy` admits, as specs (a strict policy sees
/// the rows without their derived figures).
pub fn load_parts(
    cat: &Catalog,
    assumed_life_h: f64,
    policy: DataPolicy,
) -> Result<Parts, StudyError> {
    let source = cat.path().display().to_string();
    let mut excluded = Vec::new();
    let motors = admitted(
        cat.motors(None)?,
        &policy,
        |m| m.part.clone(),
        &mut excluded,
    );
    let gearboxes = admitted(
        cat.gearboxes(None)?,
        &policy,
        |g| g.part.clone(),
        &mut excluded,
    );
    if motors.is_empty() {
        return Err(StudyError::input(format!(
            "catalog {source}: it has no motors: nothing to select from (add parts with `exoforge catalog import`, or `exoforge catalog reset`)"
        )));
    }
    let motor_specs: Vec<MotorSpec> = motors.iter().map(motor_spec).collect();
    if gearboxes.is_empty() && motor_specs.iter().all(|m| m.needs_gearbox) {
        return Err(StudyError::input(format!(
            "catalog {source}: it has no gearboxes and no geared actuator: nothing to select from"
        )));
    }
    let gearbox_specs = gearboxes
        .iter()
        .map(|g| gearbox_spec(g, assumed_life_h))
        .collect();
    Ok(Parts {
        motors,
        gearboxes,
        motor_specs,
        gearbox_specs,
        source,
        policy,
        excluded,
    })
}

/// The rows `policy` admits; the keys of the others into `excluded`.
fn admitted<P: Provenance + Clone>(
    rows: Vec<P>,
    policy: &DataPolicy,
    key: impl Fn(&P) -> String,
    excluded: &mut Vec<String>,
) -> Vec<P> {
    rows.into_iter()
        .filter_map(|p| {
            let kept = policy.admit(&p);
            if kept.is_none() {
                excluded.push(key(&p));
            }
            kept
        })
        .collect()
}

impl Parts {
    /// The candidate's name: `MOTOR + GEARBOX` or `MOTOR` (integrated gear).
    pub fn candidate_name(&self, c: &Candidate) -> String {
        match c.gearbox {
            Some(g) => format!(
                "{} + {}",
                self.motor_specs[c.motor].key, self.gearbox_specs[g].key
            ),
            None => self.motor_specs[c.motor].key.clone(),
        }
    }

    /// The derived (not sourced) figures of candidate `c`'s parts, each with its rule.
    pub fn derived_figures(&self, c: &Candidate) -> Vec<String> {
        self.derived_figures_of(c.motor, c.gearbox)
    }

    /// The derived figures of motor `motor` and gearbox `gearbox` (indices), each with its rule.
    pub fn derived_figures_of(&self, motor: usize, gearbox: Option<usize>) -> Vec<String> {
        let mut out: Vec<String> = self.motors[motor]
            .derived_fields()
            .iter()
            .map(|d| format!("{} {d}", self.motors[motor].part))
            .collect();
        if let Some(g) = gearbox {
            out.extend(
                self.gearboxes[g]
                    .derived_fields()
                    .iter()
                    .map(|d| format!("{} {d}", self.gearboxes[g].part)),
            );
        }
        out
    }

    /// Every check of candidate `c` against the demand `p`.
    pub fn evaluation(&self, p: &JointProfile, c: &Candidate, s: &Settings) -> Evaluation {
        let req = p.requirements();
        evaluate(
            p,
            &req,
            &self.motor_specs[c.motor],
            c.gearbox.map(|g| &self.gearbox_specs[g]),
            s,
        )
    }
}
