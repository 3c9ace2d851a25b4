//! Composite-rigid-body algorithm for the joint-space mass matrix H(q) (RBDA Table 6.2).

use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DMatrix;

/// H(q) by the CRBA: composite inertias I^c_λ += ⁱX_λᵀ I^c_i ⁱX_λ from the leaves inward, then
/// Hᵢᵢ = Sᵢᵀ I^c_i Sᵢ + armatureᵢ and Hᵢⱼ = Sⱼᵀ (ʲXᵢᵀ I^c_i Sᵢ) for every ancestor j of i.
/// Entries between bodies on different branches are zero.
pub fn crba<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> &'w DMatrix<f64> {
    let n = model.dof();
    assert_eq!(q.len(), n, "q has {} entries, model {n} dof", q.len());
    for (i, body) in model.bodies.iter().enumerate() {
        ws.x_parent[i] = body.joint.transform(&body.placement, q[i]);
    }
    crba_on_transforms(model, ws)
}

/// [`crba`] on the joint transforms ⁱX_λ(q) already in the workspace — as the RNEA leaves them
/// at the same q (no external forces): one set of transforms and sin/cos per forward dynamics
/// instead of two (the control simulation's reduced dynamics).
pub fn crba_on_transforms<'w>(model: &Model, ws: &'w mut Workspace) -> &'w DMatrix<f64> {
    let n = model.dof();
    for (i, body) in model.bodies.iter().enumerate() {
        ws.composite[i] = body.inertia;
    }
    for i in (0..n).rev() {
        if let Some(p) = model.bodies[i].parent {
            let c = ws.composite[i].transformed_to_parent(&ws.x_parent[i]);
            ws.composite[p] += c;
        }
    }
    ws.mass_matrix.fill(0.0);
    for i in 0..n {
        let body = &model.bodies[i];
        let mut f = ws.composite[i].mul_motion(&body.joint.motion_subspace());
        ws.mass_matrix[(i, i)] = body.joint.motion_subspace().dot(&f) + body.joint.armature;
        let mut j = i;
        while let Some(p) = model.bodies[j].parent {
            f = ws.x_parent[j].inv_apply_force(&f);
            j = p;
            let hij = model.bodies[j].joint.motion_subspace().dot(&f);
            ws.mass_matrix[(i, j)] = hij;
            ws.mass_matrix[(j, i)] = hij;
        }
    }
    &ws.mass_matrix
}
