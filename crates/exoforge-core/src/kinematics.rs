//! Forward kinematics: body poses, frame and point positions, segment and whole-body centre of
//! mass, all in the world frame.

use crate::model::{BodyId, Model};
use crate::spatial::{Transform, Vec3};
use crate::workspace::Workspace;

/// Computes ⁱX_λ(q) and ⁱX_0(q) = ⁱX_λ · ᵏX_0 for every body (RBDA eq. 4.6).
///
/// # Panics
/// If q does not have [`Model::dof`] entries or `ws` was not built for the model
/// ([`Workspace::fits`]).
pub fn forward_kinematics(model: &Model, ws: &mut Workspace, q: &[f64]) {
    assert_eq!(
        q.len(),
        model.dof(),
        "q has {} entries, model {} dof",
        q.len(),
        model.dof()
    );
    ws.assert_fits(model);
    for (i, body) in model.bodies.iter().enumerate() {
        let x = body.joint.transform(&body.placement, q[i]);
        ws.x_parent[i] = x;
        ws.x_world[i] = match body.parent {
            Some(p) => x.compose(&ws.x_world[p]),
            None => x,
        };
    }
}

/// World pose of a named body or frame: ᶠX_0. `None` if the name is unknown.
///
/// # Panics
/// If `ws` was not built for the model ([`Workspace::fits`]).
pub fn frame_transform(model: &Model, ws: &Workspace, name: &str) -> Option<Transform> {
    ws.assert_fits(model);
    if let Some(i) = model.body_index(name) {
        return Some(ws.x_world[i]);
    }
    let frame = model.frame(name)?;
    Some(match frame.body {
        Some(i) => frame.placement.compose(&ws.x_world[i]),
        None => frame.placement,
    })
}

/// World position of body i's centre of mass (m).
///
/// # Panics
/// If `i` ≥ [`Model::dof`] or `ws` was not built for the model ([`Workspace::fits`]).
pub fn body_com_world(model: &Model, ws: &Workspace, i: BodyId) -> Vec3 {
    ws.assert_fits(model);
    ws.x_world[i].point_to_parent(&model.bodies[i].inertia.com())
}

/// Whole-body centre of mass Σ mᵢ cᵢ / Σ mᵢ (m) and total mass (kg), including inertia welded
/// to the world.
///
/// # Panics
/// If `ws` was not built for the model ([`Workspace::fits`]).
pub fn center_of_mass(model: &Model, ws: &Workspace) -> (Vec3, f64) {
    ws.assert_fits(model);
    let mut moment = model.world_inertia.first_moment_kgm;
    let mut mass = model.world_inertia.mass_kg;
    for (i, body) in model.bodies.iter().enumerate() {
        moment += body_com_world(model, ws, i) * body.inertia.mass_kg;
        mass += body.inertia.mass_kg;
    }
    let com = if mass > 0.0 {
        moment / mass
    } else {
        Vec3::zeros()
    };
    (com, mass)
}
