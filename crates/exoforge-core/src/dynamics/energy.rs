//! Mechanical energy of the model, for integrator checks and reports.

use crate::kinematics::{body_com_world, forward_kinematics};
use crate::model::Model;
use crate::spatial::Motion;
use crate::workspace::Workspace;

/// T = Σ ½ vᵢᵀ Iᵢ vᵢ + Σ ½ armatureᵢ q̇ᵢ² (J), with vᵢ the body velocities.
///
/// # Panics
/// If q or q̇ does not have [`Model::dof`] entries or `ws` was not built for the model
/// ([`Workspace::fits`]).
pub fn kinetic_energy(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> f64 {
    let n = model.dof();
    assert_eq!(qd.len(), n, "q̇ has {} entries, model {n} dof", qd.len());
    forward_kinematics(model, ws, q);
    let mut energy = 0.0;
    for (i, body) in model.bodies.iter().enumerate() {
        let v_parent = body.parent.map_or(Motion::zero(), |p| ws.velocity[p]);
        let v = ws.x_parent[i].apply_motion(&v_parent) + body.joint.motion_subspace() * qd[i];
        ws.velocity[i] = v;
        energy +=
            0.5 * v.dot(&body.inertia.mul_motion(&v)) + 0.5 * body.joint.armature * qd[i] * qd[i];
    }
    energy
}

/// V = −Σ mᵢ g·cᵢ (J), zero at the world origin.
///
/// # Panics
/// As [`forward_kinematics`].
pub fn potential_energy(model: &Model, ws: &mut Workspace, q: &[f64]) -> f64 {
    forward_kinematics(model, ws, q);
    -(0..model.dof())
        .map(|i| {
            model.bodies[i].inertia.mass_kg * model.gravity_mps2.dot(&body_com_world(model, ws, i))
        })
        .sum::<f64>()
}
