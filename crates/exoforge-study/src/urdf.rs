//! Inverse dynamics, gravity torques or the mass matrix of a URDF model over a table of states.

use crate::error::StudyError;
use exoforge_core::dynamics::{crba, gravity_torques, rnea};
use exoforge_core::model::JointKind;
use exoforge_core::spatial::Vec3;
use exoforge_core::Workspace;
use exoforge_io::states_csv::Needed;
use serde::Serialize;
use std::path::Path;

/// What to compute per state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// τ = H(q)q̈ + C(q,q̇)q̇ + G(q) (RNEA).
    Torque,
    /// G(q).
    Gravity,
    /// H(q) (CRBA), row-major.
    MassMatrix,
}

/// Per-state results with their column names (units in the names).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UrdfDynamics {
    /// The model's name (from the URDF).
    pub model: String,
    /// The model's joint names, in its order (the order of `tau_` and `H` indices).
    pub joints: Vec<String>,
    /// One name per value of a row: `tau_<joint>_Nm`/`_N`, or `H[<i>,<j>]_kgm2`/`_kgm`/`_kg`
    /// (row-major).
    pub columns: Vec<String>,
    /// One row per state of the CSV, in `columns`' order (SI units).
    pub rows: Vec<Vec<f64>>,
    /// The URDF loader's warnings.
    pub warnings: Vec<String>,
}

/// Loads the URDF and the states CSV and evaluates `quantity` at every state.
pub fn urdf_dynamics(
    urdf: &Path,
    states: &Path,
    gravity_mps2: [f64; 3],
    quantity: Quantity,
) -> Result<UrdfDynamics, StudyError> {
    let gravity = Vec3::new(gravity_mps2[0], gravity_mps2[1], gravity_mps2[2]);
    let loaded = exoforge_io::urdf::load_urdf_file(urdf, gravity)?;
    let model = &loaded.model;
    let joints: Vec<&str> = loaded.joint_names();
    let needed = match quantity {
        Quantity::Torque => Needed::States,
        Quantity::Gravity | Quantity::MassMatrix => Needed::Positions,
    };
    let table = exoforge_io::states_csv::read_states(states, &joints, needed)?;
    let unit = |i: usize| match model.bodies()[i].joint.kind {
        JointKind::Revolute => "Nm",
        JointKind::Prismatic => "N",
    };
    let n = joints.len();
    let columns: Vec<String> = match quantity {
        Quantity::Torque | Quantity::Gravity => (0..n)
            .map(|i| format!("tau_{}_{}", joints[i], unit(i)))
            .collect(),
        Quantity::MassMatrix => {
            // H_ij units: kg·m² (rev–rev), kg·m (rev–prism), kg (prism–prism).
            let mass_unit = |i: usize, j: usize| match (unit(i), unit(j)) {
                ("Nm", "Nm") => "kgm2",
                ("N", "N") => "kg",
                _ => "kgm",
            };
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| format!("H[{},{}]_{}", joints[i], joints[j], mass_unit(i, j)))
                .collect()
        }
    };
    let mut ws = Workspace::new(model);
    let mut rows = Vec::with_capacity(table.len());
    for row in 0..table.len() {
        let q = &table.q[row];
        let values: Vec<f64> = match quantity {
            Quantity::Torque => {
                rnea(model, &mut ws, q, &table.qd[row], &table.qdd[row], &[]).to_vec()
            }
            Quantity::Gravity => gravity_torques(model, &mut ws, q).to_vec(),
            Quantity::MassMatrix => {
                let h = crba(model, &mut ws, q);
                (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| h[(i, j)])
                    .collect()
            }
        };
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(StudyError::input(format!(
                "{}: state row {} gives a non-finite {}: check the values",
                states.display(),
                row + 1,
                columns[k]
            )));
        }
        rows.push(values);
    }
    Ok(UrdfDynamics {
        model: model.name().to_string(),
        joints: joints.iter().map(|j| j.to_string()).collect(),
        columns,
        rows,
        warnings: loaded.warnings.clone(),
    })
}
