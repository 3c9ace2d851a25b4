//! Input checks of the dynamics entry points that return a `Result`, and their error: input
//! lengths against the model's dof, finiteness, external forces' bodies and components, and the
//! workspace against the model. Each is O(n + k) comparisons without allocation.

use super::rnea::ExternalForce;
use crate::model::Model;
use crate::workspace::Workspace;
use thiserror::Error;

/// Why a dynamics call ([`super::forward_dynamics`], the control reduction's) returned no
/// result.
#[derive(Debug, Error, PartialEq)]
pub enum DynamicsError {
    /// An input holds a NaN or infinite entry.
    #[error("forward dynamics: {what} has a non-finite entry ({value}) at index {index}")]
    NonFinite {
        /// Which input: "q", "q̇" or "τ" ([`super::forward_dynamics`]), or the control
        /// reduction's "reduced state or torque".
        what: &'static str,
        /// Index (dof) of its first non-finite entry.
        index: usize,
        /// That entry.
        value: f64,
    },
    /// An input vector's length is not the model's number of dof.
    #[error("forward dynamics: {what} has {given} entries; the model has {expected} dof")]
    WrongLength {
        /// Which input: "q", "q̇" or "τ".
        what: &'static str,
        /// The model's number of dof.
        expected: usize,
        /// The input's length.
        given: usize,
    },
    /// An external force acts on a body index the model does not have.
    #[error(
        "external force {force}: body index {body} does not exist; allowed: 0..{count} \
         (the model's bodies)"
    )]
    UnknownBody {
        /// Position of the force in the slice of external forces.
        force: usize,
        /// The body index given.
        body: usize,
        /// Number of bodies (valid indices are 0..count).
        count: usize,
    },
    /// An external force has a NaN or infinite component.
    #[error(
        "external force {force} (on body {body}): {field}[{component}] is non-finite ({value}); \
         allowed: finite"
    )]
    NonFiniteExternalForce {
        /// Position of the force in the slice of external forces.
        force: usize,
        /// The body it acts on.
        body: usize,
        /// Which field: "point_m", "force_n" or "moment_nm".
        field: &'static str,
        /// Component (0 = x, 1 = y, 2 = z).
        component: usize,
        /// That component.
        value: f64,
    },
    /// The workspace was built for another model ([`Workspace::fits`] is false).
    #[error(
        "the workspace was built for {workspace_dof} dof (planar buffers: {workspace_planar}), \
         the model has {model_dof} dof (planar fast path: {model_planar}): create the \
         workspace with Workspace::new(model)"
    )]
    WorkspaceMismatch {
        /// [`Workspace::dof`].
        workspace_dof: usize,
        /// [`Workspace::has_planar_buffers`].
        workspace_planar: bool,
        /// [`Model::dof`].
        model_dof: usize,
        /// [`Model::is_planar`].
        model_planar: bool,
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

/// Every named vector has the model's dof entries, all finite; checked in the order given.
pub(crate) fn check_state(
    model: &Model,
    named: &[(&'static str, &[f64])],
) -> Result<(), DynamicsError> {
    let n = model.dof();
    for &(what, values) in named {
        if values.len() != n {
            return Err(DynamicsError::WrongLength {
                what,
                expected: n,
                given: values.len(),
            });
        }
    }
    for &(what, values) in named {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what,
                index,
                value: values[index],
            });
        }
    }
    Ok(())
}

/// [`DynamicsError::WorkspaceMismatch`] unless `ws` [`Workspace::fits`] `model`.
pub(crate) fn check_workspace(model: &Model, ws: &Workspace) -> Result<(), DynamicsError> {
    if ws.fits(model) {
        return Ok(());
    }
    Err(DynamicsError::WorkspaceMismatch {
        workspace_dof: ws.dof(),
        workspace_planar: ws.has_planar_buffers(),
        model_dof: model.dof(),
        model_planar: model.is_planar(),
    })
}

/// Checks external forces before [`super::rnea`] or [`super::forward_dynamics`]: every body
/// index below the model's body count ([`DynamicsError::UnknownBody`]) and every component of
/// point, force and moment finite ([`DynamicsError::NonFiniteExternalForce`]). `rnea` itself
/// panics on an unknown body and passes non-finite values through; call this once on forces
/// read from user data.
pub fn check_external_forces(
    model: &Model,
    external: &[ExternalForce],
) -> Result<(), DynamicsError> {
    let count = model.dof();
    for (force, e) in external.iter().enumerate() {
        if e.body >= count {
            return Err(DynamicsError::UnknownBody {
                force,
                body: e.body,
                count,
            });
        }
        let fields = [
            ("point_m", &e.point_m),
            ("force_n", &e.force_n),
            ("moment_nm", &e.moment_nm),
        ];
        for (field, v) in fields {
            if let Some(component) = v.iter().position(|x| !x.is_finite()) {
                return Err(DynamicsError::NonFiniteExternalForce {
                    force,
                    body: e.body,
                    field,
                    component,
                    value: v[component],
                });
            }
        }
    }
    Ok(())
}
