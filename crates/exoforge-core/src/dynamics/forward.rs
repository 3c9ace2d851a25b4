//! Forward dynamics q̈ = H(q)⁻¹(τ − C(q,q̇)q̇ − G(q) + Σ Jᵀf_ext), by the CRBA and a sparse
//! LᵀL factorisation that follows the tree's branches (RBDA §6.5, Tables 6.3 and 6.4).

use super::crba::crba;
use super::rnea::{rnea_impl, ExternalForce};
use crate::model::Model;
use crate::workspace::Workspace;
use thiserror::Error;

/// Why [`forward_dynamics`] returned no q̈.
#[derive(Debug, Error, PartialEq)]
pub enum DynamicsError {
    /// An input holds a NaN or infinite entry.
    #[error("forward dynamics: {what} has a non-finite entry ({value}) at index {index}")]
    NonFinite {
        /// Which input: "q", "q̇" or "τ".
        what: &'static str,
        /// Index (dof) of its first non-finite entry.
        index: usize,
        /// That entry.
        value: f64,
    },
    #[error(
        "the mass matrix is singular at joint '{joint}' (pivot {pivot:e}): a massless body \
         moved by a joint without armature has no defined acceleration"
    )]
    /// A pivot of the LᵀL factorisation of H(q) is not above 1e-14 · maxᵢ |Hᵢᵢ| (or is NaN).
    SingularMassMatrix {
        /// Name of the joint (dof) whose pivot failed.
        joint: String,
        /// The pivot Hₖₖ after the elimination of its descendants (kg·m² or kg).
        pivot: f64,
    },
}

/// Solves H(q) q̈ = τ − ID(q, q̇, 0, f_ext) and returns q̈.
pub fn forward_dynamics<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    external: &[ExternalForce],
) -> Result<&'w [f64], DynamicsError> {
    let n = model.dof();
    assert_eq!(tau.len(), n, "τ has {} entries, model {n} dof", tau.len());
    for (what, values) in [("q", q), ("q̇", qd), ("τ", tau)] {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what,
                index,
                value: values[index],
            });
        }
    }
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
