//! The reusable buffers of every algorithm (Pinocchio's `Data`, MuJoCo's `mjData`).
//!
//! A [`Workspace`] is created once per [`Model`] and passed by `&mut` to every call, so that
//! evaluating a gait cycle, or a million people, allocates nothing per sample.

use crate::model::Model;
use crate::planar_model::PlanarBuffers;
use crate::spatial::{Force, Motion, SpatialInertia, Transform};
use nalgebra::DMatrix;

/// The mutable buffers of the kinematics and dynamics algorithms for one [`Model`]: per-body
/// transforms, spatial velocities, accelerations, forces and composite inertias, τ, q̈, H(q) and
/// its LᵀL factor, and the planar fast path's buffers. Their sizes come from the model given to
/// [`Workspace::new`], so a workspace serves that model only.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// ⁱX_λ(q): transform from the parent body (or world) frame into body i.
    pub(crate) x_parent: Vec<Transform>,
    /// ⁱX_0(q): transform from the world frame into body i, set by
    /// [`crate::kinematics::forward_kinematics`] (and by the 3D RNEA only when it is given
    /// external forces).
    pub(crate) x_world: Vec<Transform>,
    pub(crate) velocity: Vec<Motion>,
    pub(crate) acceleration: Vec<Motion>,
    pub(crate) force: Vec<Force>,
    pub(crate) composite: Vec<SpatialInertia>,
    /// The CRBA's columns Fᵢ = I^c_i Sᵢ on their way to the root, and the body whose frame
    /// each is currently expressed in.
    pub(crate) column_force: Vec<Force>,
    pub(crate) column_frame: Vec<usize>,
    /// Per root body: Σ over its children c of Sᵀ ᶜXᵀ I^c_c ᶜX S (the CRBA's H_rr share).
    pub(crate) root_diagonal: Vec<f64>,
    pub(crate) tau: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) mass_matrix: DMatrix<f64>,
    pub(crate) factor: DMatrix<f64>,
    pub(crate) planar: PlanarBuffers,
}

impl Workspace {
    /// Allocates every buffer for `model` (n = dof entries, H and its factor n × n; the planar
    /// buffers only when the model takes the planar fast path).
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        Self {
            x_parent: vec![Transform::identity(); n],
            x_world: vec![Transform::identity(); n],
            velocity: vec![Motion::zero(); n],
            acceleration: vec![Motion::zero(); n],
            force: vec![Force::zero(); n],
            composite: vec![SpatialInertia::zero(); n],
            column_force: vec![Force::zero(); n],
            column_frame: vec![0; n],
            root_diagonal: vec![0.0; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass_matrix: DMatrix::zeros(n, n),
            factor: DMatrix::zeros(n, n),
            planar: PlanarBuffers::new(if model.is_planar() { n } else { 0 }),
        }
    }

    /// Number of degrees of freedom of the model the workspace was built for.
    pub fn dof(&self) -> usize {
        self.tau.len()
    }

    /// Whether the workspace was built with the planar fast path's buffers.
    pub fn has_planar_buffers(&self) -> bool {
        self.planar.rot.len() == self.tau.len()
    }

    /// Whether this workspace can serve `model`: built for the same number of dof, and with the
    /// planar buffers if `model` takes the planar fast path ([`Workspace::new`] of `model`, or
    /// of a model with the same dof and path, always fits).
    pub fn fits(&self, model: &Model) -> bool {
        self.dof() == model.dof() && (self.has_planar_buffers() || !model.is_planar())
    }

    /// Panics with the contract's message unless [`Self::fits`] `model` (two comparisons; for
    /// the algorithms that return no `Result`).
    #[inline]
    pub(crate) fn assert_fits(&self, model: &Model) {
        if !self.fits(model) {
            self.mismatch(model)
        }
    }

    #[cold]
    #[inline(never)]
    fn mismatch(&self, model: &Model) -> ! {
        panic!(
            "workspace built for {} dof (planar buffers: {}) used with model '{}' of {} dof \
             (planar fast path: {}): create it with Workspace::new(model)",
            self.dof(),
            self.has_planar_buffers(),
            model.name(),
            model.dof(),
            model.is_planar()
        )
    }

    /// ⁱX_0 of body i as left by the last [`crate::kinematics::forward_kinematics`] call.
    ///
    /// # Panics
    /// If `i` ≥ [`Self::dof`].
    pub fn body_transform(&self, i: usize) -> &Transform {
        &self.x_world[i]
    }

    /// The joint-space mass matrix H(q) left by the last [`crate::dynamics::crba`] call.
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }
}
