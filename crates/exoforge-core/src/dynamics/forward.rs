//! Forward dynamics q̈ = H(q)⁻¹(τ − C(q,q̇)q̇ − G(q) + Σ Jᵀf_ext), by the CRBA and a sparse
//! LᵀL factorisation that follows the tree's branches (RBDA §6.5, Tables 6.3 and 6.4).

use super::checks::{check_external_forces, check_state, check_workspace, DynamicsError};
use super::crba::crba;
use super::rnea::{rnea_impl, ExternalForce};
use crate::model::Model;
use crate::workspace::Workspace;

/// Solves H(q) q̈ = τ − ID(q, q̇, 0, f_ext) and returns q̈.
///
/// Checks its inputs first (no panic on any of them): q, q̇ and τ must have the model's dof
/// entries ([`DynamicsError::WrongLength`]) and be finite ([`DynamicsError::NonFinite`]), the
/// workspace must fit the model ([`DynamicsError::WorkspaceMismatch`]), and the external forces
/// must pass [`super::check_external_forces`].
pub fn forward_dynamics<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    external: &[ExternalForce],
) -> Result<&'w [f64], DynamicsError> {
    check_state(model, &[("q", q), ("q̇", qd), ("τ", tau)])?;
    check_workspace(model, ws)?;
    check_external_forces(model, external)?;
    rnea_impl(model, ws, q, Some(qd), None, external);
    for ((qdd, applied), bias) in ws.qdd.iter_mut().zip(tau).zip(&ws.tau) {
        *qdd = applied - bias;
    }
    crba(model, ws, q);
    ws.factor.copy_from(&ws.mass_matrix);
    factor_ltl(model, &mut ws.factor)?;
    solve_ltl(model, &ws.factor, &mut ws.qdd);
    Ok(&ws.qdd)
}

/// In-place H = LᵀL (RBDA Table 6.3); L is left in the lower triangle.
fn factor_ltl(model: &Model, h: &mut nalgebra::DMatrix<f64>) -> Result<(), DynamicsError> {
    let scale = (0..h.nrows()).map(|i| h[(i, i)].abs()).fold(0.0, f64::max);
    for k in (0..h.nrows()).rev() {
        let pivot = h[(k, k)];
        // Also rejects a NaN pivot.
        let positive = pivot > 1e-14 * scale.max(f64::MIN_POSITIVE);
        if !positive {
            return Err(DynamicsError::SingularMassMatrix {
                joint: model.bodies[k].joint.name.clone(),
                pivot,
            });
        }
        let d = pivot.sqrt();
        h[(k, k)] = d;
        let mut i = model.parent(k);
        while let Some(ii) = i {
            h[(k, ii)] /= d;
            i = model.parent(ii);
        }
        let mut i = model.parent(k);
        while let Some(ii) = i {
            let mut j = Some(ii);
            while let Some(jj) = j {
                h[(ii, jj)] -= h[(k, ii)] * h[(k, jj)];
                j = model.parent(jj);
            }
            i = model.parent(ii);
        }
    }
    Ok(())
}

/// Solves LᵀL x = b in place (RBDA Table 6.4).
fn solve_ltl(model: &Model, l: &nalgebra::DMatrix<f64>, x: &mut [f64]) {
    for i in (0..x.len()).rev() {
        x[i] /= l[(i, i)];
        let mut j = model.parent(i);
        while let Some(jj) = j {
            x[jj] -= l[(i, jj)] * x[i];
            j = model.parent(jj);
        }
    }
    for i in 0..x.len() {
        let mut j = model.parent(i);
        while let Some(jj) = j {
            x[i] -= l[(i, jj)] * x[jj];
            j = model.parent(jj);
        }
        x[i] /= l[(i, i)];
    }
}
