//! Composite-rigid-body algorithm for the joint-space mass matrix H(q) (RBDA Table 6.2).

use super::axis_transform::{apply_motion, inertia_to_parent, inv_apply_force};
use crate::model::Model;
use crate::workspace::Workspace;
use nalgebra::DMatrix;

/// H(q) by the CRBA: composite inertias I^c_λ += ⁱX_λᵀ I^c_i ⁱX_λ from the leaves inward, then
/// Hᵢᵢ = Sᵢᵀ I^c_i Sᵢ + armatureᵢ and Hᵢⱼ = Sⱼᵀ (ʲXᵢᵀ I^c_i Sᵢ) for every ancestor j of i.
/// Entries between bodies on different branches are zero.
///
/// # Panics
/// If q does not have [`Model::dof`] entries or `ws` was not built for the model
/// ([`Workspace::fits`]); [`super::forward_dynamics`] returns these as errors.
pub fn crba<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> &'w DMatrix<f64> {
    let n = model.dof();
    assert_eq!(q.len(), n, "q has {} entries, model {n} dof", q.len());
    ws.assert_fits(model);
    for (i, body) in model.bodies.iter().enumerate() {
        ws.x_parent[i] = body.joint.transform(&body.placement, q[i]);
    }
    crba_on_transforms(model, ws)
}

/// [`crba`] on the joint transforms ⁱX_λ(q) already in the workspace — as the RNEA leaves them
/// at the same q (no external forces): one set of transforms and sin/cos per forward dynamics
/// instead of two (the control simulation's reduced dynamics).
///
/// One pass from the leaves inward (Pinocchio's order): at body j, I^c_j is complete, so its
/// column Fⱼ = I^c_j Sⱼ starts; every column then in frame j (j's and its descendants') gives
/// Hⱼc = Sⱼᵀ F_c, and all of them move to the parent together (F_c ← ʲX_λᵀ F_c, independent
/// transforms by the same matrix) with I^c_j. Into a root p the columns are not moved: with
/// u = ʲX_p S_p (S_p seen from j), H_pc = Sₚᵀ ʲX_pᵀ F_c = u·F_c and p's share of j's composite
/// is Sₚᵀ ʲX_pᵀ I^c_j ʲX_p Sₚ = u·(I^c_j u) — one motion transform instead of a force transform
/// per column and an inertia transform.
///
/// # Panics
/// If `ws` was not built for the model ([`Workspace::fits`]).
pub fn crba_on_transforms<'w>(model: &Model, ws: &'w mut Workspace) -> &'w DMatrix<f64> {
    let n = model.dof();
    ws.assert_fits(model);
    for (composite, body) in ws.composite.iter_mut().zip(&model.bodies) {
        *composite = body.inertia;
    }
    ws.root_diagonal.fill(0.0);
    // Column-major n×n: entry (i, j) at i + j·n.
    let h = ws.mass_matrix.as_mut_slice();
    h.fill(0.0);
    let (columns, frames) = (&mut ws.column_force, &mut ws.column_frame);
    for j in (0..n).rev() {
        let body = &model.bodies[j];
        let joint = &body.joint;
        let f = ws.composite[j].mul_motion(&joint.motion_subspace());
        let Some(p) = body.parent else {
            // A root: its descendants' columns and composites are in already.
            frames[j] = usize::MAX;
            h[j + j * n] = joint.project_force(&f) + ws.root_diagonal[j] + joint.armature;
            continue;
        };
        columns[j] = f;
        frames[j] = j;
        for c in j..n {
            if frames[c] == j {
                let hjc = joint.project_force(&columns[c]);
                h[j + c * n] = hjc;
                h[c + j * n] = hjc;
            }
        }
        h[j + j * n] += joint.armature;
        let (x, axis) = (&ws.x_parent[j], body.axis_rotation);
        if model.bodies[p].parent.is_none() {
            let u = apply_motion(axis, x, &model.bodies[p].joint.motion_subspace());
            for c in j..n {
                if frames[c] == j {
                    let hpc = u.dot(&columns[c]);
                    h[p + c * n] = hpc;
                    h[c + p * n] = hpc;
                    frames[c] = usize::MAX;
                }
            }
            ws.root_diagonal[p] += u.dot(&ws.composite[j].mul_motion(&u));
        } else {
            for c in j..n {
                if frames[c] == j {
                    columns[c] = inv_apply_force(axis, x, &columns[c]);
                    frames[c] = p;
                }
            }
            let c = inertia_to_parent(axis, x, &ws.composite[j]);
            ws.composite[p] += c;
        }
    }
    &ws.mass_matrix
}
