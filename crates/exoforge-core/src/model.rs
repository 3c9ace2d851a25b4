//! The immutable multibody model: a kinematic tree of rigid bodies, each attached to its
//! parent (or to the fixed world) by a one-degree-of-freedom revolute or prismatic joint.
//!
//! Fixed joints are welded at build time ([`ModelBuilder::add_fixed`]): the child's inertia is
//! added to its parent body and the child survives as a named [`Frame`], so its position can be
//! queried and external forces can be applied to it. The model is never mutated by an
//! algorithm; every buffer lives in a [`crate::workspace::Workspace`].
//!
//! Body frames follow URDF and Featherstone: the frame of body i coincides with the joint frame
//! after the joint motion, so ⁱX_λ(q) = X_J(qᵢ) · X_tree,ᵢ.

use crate::planar_model::PlanarBody;
use crate::spatial::{axis_angle, Force, Mat3, Motion, SpatialInertia, Transform, Vec3};
use serde::Serialize;
use thiserror::Error;

/// Standard gravity (m/s²), used by the templates (the CLI lets the user choose another vector).
pub const STANDARD_GRAVITY_MPS2: f64 = 9.80665;

/// Kind of a movable joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about `axis` (q in rad, generalised force in N·m).
    Revolute,
    /// Translation along `axis` (q in m, generalised force in N).
    Prismatic,
}

/// Optional position/effort/velocity limits of a joint (SI units of the joint).
/// [`ModelBuilder::add_body`] requires no NaN, lower ≤ upper and effort, velocity ≥ 0
/// ([`ModelError::BadLimits`]).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize)]
pub struct JointLimits {
    /// Lower position limit of q (rad or m); `None` = unbounded.
    pub lower: Option<f64>,
    /// Upper position limit of q (rad or m); `None` = unbounded.
    pub upper: Option<f64>,
    /// Largest magnitude of the generalised force (N·m or N); `None` = unlimited.
    pub effort: Option<f64>,
    /// Largest magnitude of q̇ (rad/s or m/s); `None` = unlimited.
    pub velocity: Option<f64>,
}

/// A one-DoF joint between a body and its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name, unique among the model's joints.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis in the joint (= child body) frame.
    pub axis: Vec3,
    /// Position/effort/velocity limits; carried with the model, not enforced by the kinematics
    /// and dynamics algorithms.
    pub limits: JointLimits,
    /// Armature (kg·m² or kg): rotor/reflected inertia added to H(q)ᵢᵢ.
    pub armature: f64,
    /// (index, sign) when the axis is exactly ±x, ±y or ±z: the rotation then needs no
    /// Rodrigues formula and Sᵀf is one component. Set by [`ModelBuilder::add_body`].
    pub(crate) aligned_axis: Option<(usize, f64)>,
}

impl Joint {
    /// A revolute joint named `name` about `axis` (joint frame; normalised by
    /// [`ModelBuilder::add_body`]), without limits or armature.
    pub fn revolute(name: impl Into<String>, axis: Vec3) -> Self {
        Self::new(name, JointKind::Revolute, axis)
    }
    /// A prismatic joint named `name` along `axis` (joint frame; normalised by
    /// [`ModelBuilder::add_body`]), without limits or armature.
    pub fn prismatic(name: impl Into<String>, axis: Vec3) -> Self {
        Self::new(name, JointKind::Prismatic, axis)
    }
    fn new(name: impl Into<String>, kind: JointKind, axis: Vec3) -> Self {
        Self {
            name: name.into(),
            kind,
            axis,
            limits: JointLimits::default(),
            armature: 0.0,
            aligned_axis: None,
        }
    }
    /// Sets the armature (kg·m² for revolute, kg for prismatic joints), added to H(q)ᵢᵢ and,
    /// as armature·q̈ᵢ, to the inverse-dynamics τᵢ; [`ModelBuilder::add_body`] requires it
    /// finite and ≥ 0.
    pub fn with_armature(mut self, armature: f64) -> Self {
        self.armature = armature;
        self
    }
    /// Sets the joint limits (see [`Joint::limits`]).
    pub fn with_limits(mut self, limits: JointLimits) -> Self {
        self.limits = limits;
        self
    }

    /// Motion subspace S (a single column): (a, 0) for revolute, (0, a) for prismatic.
    #[inline]
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion::new(self.axis, Vec3::zeros()),
            JointKind::Prismatic => Motion::new(Vec3::zeros(), self.axis),
        }
    }

    /// Sᵀf: the generalised force of the spatial force `f` along this joint (N·m for revolute,
    /// N for prismatic joints): a·n or a·f, one component of f for an axis-aligned joint.
    #[inline]
    pub fn project_force(&self, f: &Force) -> f64 {
        match (self.kind, self.aligned_axis) {
            (JointKind::Revolute, Some((k, sign))) => sign * f.angular[k],
            (JointKind::Prismatic, Some((k, sign))) => sign * f.linear[k],
            (JointKind::Revolute, None) => self.axis.dot(&f.angular),
            (JointKind::Prismatic, None) => self.axis.dot(&f.linear),
        }
    }

    /// ⁱX_λ(q) = X_J(q) · X_tree. For a revolute joint X_J = (R(a, q)ᵀ, 0); for a prismatic
    /// joint X_J = (1, a q) (RBDA Table 4.1).
    #[inline]
    pub fn transform(&self, tree: &Transform, q: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => match self.aligned_axis {
                // Rotation about coordinate axis k: only rows i, j = k+1, k+2 (cyclic) of
                // Eⱼ·E_tree change: rowᵢ = c·rowᵢ + s·rowⱼ, rowⱼ = −s·rowᵢ + c·rowⱼ.
                Some((k, sign)) => {
                    let (s, c) = (sign * q).sin_cos();
                    let rot = match k {
                        0 => rotate_rows::<1, 2>(&tree.rot, c, s),
                        1 => rotate_rows::<2, 0>(&tree.rot, c, s),
                        _ => rotate_rows::<0, 1>(&tree.rot, c, s),
                    };
                    Transform {
                        rot,
                        trans: tree.trans,
                    }
                }
                None => Transform {
                    rot: axis_angle(&self.axis, q).transpose() * tree.rot,
                    trans: tree.trans,
                },
            },
            JointKind::Prismatic => Transform {
                rot: tree.rot,
                trans: tree.trans + tree.rot.tr_mul(&(self.axis * q)),
            },
        }
    }
}

/// E with rows I, J replaced by c·rowᵢ + s·rowⱼ and c·rowⱼ − s·rowᵢ: the rotation about the
/// third coordinate axis applied to E (constant indices, so the compiler unrolls it).
#[inline(always)]
fn rotate_rows<const I: usize, const J: usize>(e: &Mat3, c: f64, s: f64) -> Mat3 {
    let mut rot = *e;
    for col in 0..3 {
        let (ri, rj) = (e[(I, col)], e[(J, col)]);
        rot[(I, col)] = ri * c + rj * s;
        rot[(J, col)] = rj * c - ri * s;
    }
    rot
}

/// Index of a movable body; equal to the index of its joint and of its degree of freedom.
pub type BodyId = usize;

/// A named frame rigidly attached to a body (or to the world when `body` is `None`): a welded
/// URDF link, a marker, an attachment point.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Frame name, unique among the model's bodies and frames.
    pub name: String,
    /// The body the frame is attached to; `None` for the world.
    pub body: Option<BodyId>,
    /// ᶠX_body: transform from the body frame into this frame.
    pub placement: Transform,
}

/// Errors while building a model.
#[derive(Debug, Error, PartialEq)]
pub enum ModelError {
    /// The name (given) is already taken: a body or frame name by a body or frame, or a joint
    /// name by a joint (bodies and frames share one namespace, joints have their own, as links
    /// and joints do in URDF).
    #[error(
        "duplicate name '{0}': body and frame names must be unique among bodies and frames, \
         joint names among joints"
    )]
    DuplicateName(String),
    #[error("'{name}': parent index {parent} does not exist (only {count} bodies so far)")]
    /// The parent index of a body or frame does not name a body added before it.
    UnknownParent {
        /// Name of the body or frame being added.
        name: String,
        /// The parent index given.
        parent: usize,
        /// Number of bodies added so far (valid parent indices are 0..count).
        count: usize,
    },
    #[error(
        "joint '{joint}': axis ({}, {}, {}); allowed: finite with norm ≥ 1e-12",
        .axis[0], .axis[1], .axis[2]
    )]
    /// The joint has a non-finite axis or one of norm < 1e-12.
    BadAxis {
        /// Name of the joint.
        joint: String,
        /// The axis given.
        axis: [f64; 3],
    },
    #[error("'{name}': non-physical inertia: {reason}")]
    /// A body's or welded part's inertia fails [`validate_inertia`], or a joint's armature is
    /// non-finite or negative (the reason then starts with "joint armature").
    BadInertia {
        /// Name of the body or frame (of the joint, for an armature).
        name: String,
        /// The failed check, with the offending values.
        reason: String,
    },
    #[error("'{name}': bad placement: {reason}")]
    /// The placement transform of a body or frame has a non-finite entry, or its rotation E is
    /// not a proper rotation (|EᵀE − 1| ≤ 1e-9 entrywise and det E > 0 required).
    BadPlacement {
        /// Name of the body or frame.
        name: String,
        /// The failed check, with the offending values.
        reason: String,
    },
    #[error("joint '{joint}': bad limits: {reason}")]
    /// A joint's limits are NaN, lower > upper, or a negative effort or velocity limit.
    BadLimits {
        /// Name of the joint.
        joint: String,
        /// The failed check, with the offending values.
        reason: String,
    },
    #[error(
        "gravity ({}, {}, {}) m/s² has a non-finite component; allowed: finite",
        .gravity_mps2[0], .gravity_mps2[1], .gravity_mps2[2]
    )]
    /// The gravity vector given to [`ModelBuilder::new`] is not finite (reported by the first
    /// [`ModelBuilder::add_body`], as `new` cannot fail).
    BadGravity {
        /// The gravity vector given (m/s², world frame).
        gravity_mps2: [f64; 3],
    },
}

/// One movable body with its joint to the parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body (link) name, unique among the model's bodies and frames.
    pub name: String,
    /// Parent body (index smaller than this body's); `None` when the joint attaches it to the
    /// world.
    pub parent: Option<BodyId>,
    /// The joint that moves this body relative to its parent; its index is the body's.
    pub joint: Joint,
    /// X_tree: transform from the parent body frame to this joint's frame at q = 0.
    pub placement: Transform,
    /// Spatial inertia in this body's frame, including welded children.
    pub inertia: SpatialInertia,
    /// k when the joint is revolute about exactly ±e_k and the placement has no rotation: ⁱX_λ
    /// is then a rotation about e_k plus a translation, and the 3D algorithms use the sparse
    /// products of `dynamics::axis_transform`. Set by [`ModelBuilder::add_body`].
    pub(crate) axis_rotation: Option<usize>,
}

/// The immutable kinematic tree. Bodies are stored in topological order (parent < child).
/// Fields are read through accessors only: a model cannot change after [`ModelBuilder::build`],
/// so constants derived there (the planar fast path) cannot go stale.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) bodies: Vec<Body>,
    pub(crate) frames: Vec<Frame>,
    /// Gravitational acceleration in the world frame (m/s²), e.g. (0, 0, −9.81).
    pub(crate) gravity_mps2: Vec3,
    /// Inertia welded to the fixed world (does not move; kept for the whole-body mass).
    pub(crate) world_inertia: SpatialInertia,
    /// Constants of the planar RNEA fast path, when every body moves in the x–y plane.
    pub(crate) planar: Option<Vec<PlanarBody>>,
}

impl Model {
    /// The name given to [`ModelBuilder::new`].
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The movable bodies in topological order; body i is moved by joint i (dof i).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// Named frames rigidly attached to bodies or to the world (welded links, markers).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Gravitational acceleration in the world frame (m/s²).
    pub fn gravity_mps2(&self) -> Vec3 {
        self.gravity_mps2
    }

    /// Inertia welded to the fixed world.
    pub fn world_inertia(&self) -> &SpatialInertia {
        &self.world_inertia
    }

    /// Number of degrees of freedom (= bodies = joints).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Total moving mass plus what is welded to the world (kg).
    pub fn total_mass_kg(&self) -> f64 {
        self.world_inertia.mass_kg + self.bodies.iter().map(|b| b.inertia.mass_kg).sum::<f64>()
    }

    /// Index of the body named `name`, or `None`.
    pub fn body_index(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Index (= dof) of the joint named `name`, or `None`.
    pub fn joint_index(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.joint.name == name)
    }

    /// The frame named `name`, or `None`.
    pub fn frame(&self, name: &str) -> Option<&Frame> {
        self.frames.iter().find(|f| f.name == name)
    }

    /// Joint names in dof order.
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.joint.name.as_str())
    }

    /// The parent array λ(i), for algorithms that only need the topology.
    ///
    /// # Panics
    /// If `i` ≥ [`Self::dof`].
    #[inline]
    pub fn parent(&self, i: BodyId) -> Option<BodyId> {
        self.bodies[i].parent
    }

    /// Whether the planar RNEA fast path applies (every joint moves in the x–y plane).
    pub fn is_planar(&self) -> bool {
        self.planar.is_some()
    }
}

/// Checks that an inertia is physical: mass ≥ 0, rotational inertia about the CoM symmetric,
/// positive semi-definite, and satisfying the triangle inequality Iₐ + I_b ≥ I_c of its principal
/// moments (tolerance relative to the trace).
pub fn validate_inertia(inertia_com: &Mat3, mass_kg: f64) -> Result<(), String> {
    validate_inertia_scaled(inertia_com, mass_kg, inertia_com.abs().max())
}

/// [`validate_inertia`] with the round-off tolerance taken relative to `scale` (kg·m²), for a
/// CoM inertia that was computed by subtracting a parallel-axis term from a larger one.
fn validate_inertia_scaled(inertia_com: &Mat3, mass_kg: f64, scale: f64) -> Result<(), String> {
    if !mass_kg.is_finite() || mass_kg < 0.0 {
        return Err(format!("mass {mass_kg} kg; allowed: finite and ≥ 0"));
    }
    if inertia_com.iter().any(|v| !v.is_finite()) {
        return Err("inertia tensor has a non-finite entry".into());
    }
    let tol = 1e-9 * scale.max(inertia_com.abs().max()).max(f64::MIN_POSITIVE);
    if (inertia_com - inertia_com.transpose()).abs().max() > tol {
        return Err("inertia tensor is not symmetric".into());
    }
    let eig = inertia_com.symmetric_eigenvalues();
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a < -tol || b < -tol || c < -tol {
        return Err(format!(
            "principal moments {a:.6e}, {b:.6e}, {c:.6e} kg·m²: not positive semi-definite"
        ));
    }
    if a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return Err(format!(
            "principal moments {a:.6e}, {b:.6e}, {c:.6e} kg·m² break the triangle inequality"
        ));
    }
    Ok(())
}

/// Builds a [`Model`] body by body, validating every input.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    model: Model,
    planar_fast_path: bool,
}

impl ModelBuilder {
    /// An empty model named `name` with gravitational acceleration `gravity_mps2` in the
    /// world frame (m/s², e.g. (0, 0, −[`STANDARD_GRAVITY_MPS2`])); planar fast path enabled.
    pub fn new(name: impl Into<String>, gravity_mps2: Vec3) -> Self {
        Self {
            model: Model {
                name: name.into(),
                bodies: Vec::new(),
                frames: Vec::new(),
                gravity_mps2,
                world_inertia: SpatialInertia::zero(),
                planar: None,
            },
            planar_fast_path: true,
        }
    }

    /// Body and frame names share one namespace, joint names another (as in URDF).
    fn check_name(&self, name: &str) -> Result<(), ModelError> {
        let m = &self.model;
        let taken =
            m.bodies.iter().any(|b| b.name == name) || m.frames.iter().any(|f| f.name == name);
        if taken {
            Err(ModelError::DuplicateName(name.to_string()))
        } else {
            Ok(())
        }
    }

    fn check_parent(&self, name: &str, parent: Option<BodyId>) -> Result<(), ModelError> {
        match parent {
            Some(p) if p >= self.model.bodies.len() => Err(ModelError::UnknownParent {
                name: name.into(),
                parent: p,
                count: self.model.bodies.len(),
            }),
            _ => Ok(()),
        }
    }

    /// Finite entries, and E a proper rotation: |EᵀE − 1| ≤ 1e-9 entrywise (round-off of a
    /// composed rpy is ~1e-16) and det E > 0.
    fn check_placement(name: &str, x: &Transform) -> Result<(), ModelError> {
        let bad = |reason: String| ModelError::BadPlacement {
            name: name.into(),
            reason,
        };
        if let Some(v) = x.rot.iter().chain(x.trans.iter()).find(|v| !v.is_finite()) {
            return Err(bad(format!("non-finite entry {v}")));
        }
        let deviation = (x.rot.tr_mul(&x.rot) - Mat3::identity()).abs().max();
        if deviation > 1e-9 {
            return Err(bad(format!(
                "rotation is not orthonormal: max |EᵀE − 1| = {deviation:e}; allowed: ≤ 1e-9"
            )));
        }
        let det = x.rot.determinant();
        if det <= 0.0 {
            return Err(bad(format!(
                "rotation has determinant {det} (a reflection); allowed: +1"
            )));
        }
        Ok(())
    }

    /// Limits as [`JointLimits`] documents them: no NaN, lower ≤ upper, effort and velocity
    /// ≥ 0 (infinite values are accepted as "no limit").
    fn check_limits(joint: &Joint) -> Result<(), ModelError> {
        let l = &joint.limits;
        let bad = |reason: String| ModelError::BadLimits {
            joint: joint.name.clone(),
            reason,
        };
        let named = [
            ("lower", l.lower),
            ("upper", l.upper),
            ("effort", l.effort),
            ("velocity", l.velocity),
        ];
        if let Some((what, _)) = named.iter().find(|(_, v)| v.is_some_and(f64::is_nan)) {
            return Err(bad(format!("{what} limit is NaN")));
        }
        if let (Some(lo), Some(hi)) = (l.lower, l.upper) {
            if lo > hi {
                return Err(bad(format!(
                    "lower limit {lo} is above upper limit {hi}; allowed: lower ≤ upper"
                )));
            }
        }
        for (what, v) in &named[2..] {
            if let Some(v) = v.filter(|v| *v < 0.0) {
                return Err(bad(format!("{what} limit {v} is negative; allowed: ≥ 0")));
            }
        }
        Ok(())
    }

    /// [`validate_inertia`] of the CoM inertia, plus: a massless inertia has no first moment
    /// (h = m·c = 0; [`SpatialInertia::com`] would otherwise drop it silently).
    fn check_inertia(name: &str, inertia: &SpatialInertia) -> Result<(), ModelError> {
        let h = &inertia.first_moment_kgm;
        if inertia.mass_kg == 0.0 && h.iter().any(|v| *v != 0.0) {
            return Err(ModelError::BadInertia {
                name: name.into(),
                reason: format!(
                    "first moment ({}, {}, {}) kg·m with mass 0 kg; allowed: 0 when massless",
                    h.x, h.y, h.z
                ),
            });
        }
        let scale = inertia.inertia_origin_kgm2.abs().max();
        validate_inertia_scaled(&inertia.inertia_com(), inertia.mass_kg, scale).map_err(|reason| {
            ModelError::BadInertia {
                name: name.into(),
                reason,
            }
        })
    }

    /// Adds a movable body named `name` under `parent` (None = world) through `joint`, whose
    /// frame sits at `placement` (ʲX_parent at q = 0); `inertia` is in the body frame.
    ///
    /// # Errors
    /// [`ModelError::BadGravity`] (the builder's gravity), [`ModelError::DuplicateName`],
    /// [`ModelError::UnknownParent`], [`ModelError::BadPlacement`], [`ModelError::BadInertia`]
    /// (inertia or armature), [`ModelError::BadLimits`], [`ModelError::BadAxis`].
    pub fn add_body(
        &mut self,
        name: impl Into<String>,
        parent: Option<BodyId>,
        mut joint: Joint,
        placement: Transform,
        inertia: SpatialInertia,
    ) -> Result<BodyId, ModelError> {
        let name = name.into();
        let gravity = self.model.gravity_mps2;
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(ModelError::BadGravity {
                gravity_mps2: gravity.into(),
            });
        }
        self.check_name(&name)?;
        if self.model.bodies.iter().any(|b| b.joint.name == joint.name) {
            return Err(ModelError::DuplicateName(joint.name));
        }
        self.check_parent(&name, parent)?;
        Self::check_placement(&name, &placement)?;
        Self::check_inertia(&name, &inertia)?;
        Self::check_limits(&joint)?;
        // Scaled first, so that a large finite axis does not overflow the norm.
        let scale = joint.axis.amax();
        let n = scale * (joint.axis / scale).norm();
        if !n.is_finite() || n < 1e-12 {
            return Err(ModelError::BadAxis {
                joint: joint.name,
                axis: joint.axis.into(),
            });
        }
        joint.axis /= n;
        // Exactly aligned only (the other components zero), so that the shortcuts give the
        // general formulas' numbers.
        joint.aligned_axis = (0..3)
            .find(|&k| joint.axis[(k + 1) % 3] == 0.0 && joint.axis[(k + 2) % 3] == 0.0)
            .map(|k| (k, joint.axis[k].signum()));
        if !joint.armature.is_finite() || joint.armature < 0.0 {
            return Err(ModelError::BadInertia {
                name: joint.name,
                reason: format!(
                    "joint armature {} (kg·m² or kg); allowed: finite and ≥ 0",
                    joint.armature
                ),
            });
        }
        let axis_rotation = match (joint.kind, joint.aligned_axis) {
            (JointKind::Revolute, Some((k, _))) if placement.rot == Mat3::identity() => Some(k),
            _ => None,
        };
        self.model.bodies.push(Body {
            name,
            parent,
            joint,
            placement,
            inertia,
            axis_rotation,
        });
        Ok(self.model.bodies.len() - 1)
    }

    /// Welds a rigid part to `parent` (None = world) at `placement` (ᶠX_parent): its inertia
    /// (given in the part's own frame) is added to the parent and the part becomes a [`Frame`].
    ///
    /// # Errors
    /// [`ModelError::DuplicateName`], [`ModelError::UnknownParent`],
    /// [`ModelError::BadPlacement`], [`ModelError::BadInertia`].
    pub fn add_fixed(
        &mut self,
        name: impl Into<String>,
        parent: Option<BodyId>,
        placement: Transform,
        inertia: SpatialInertia,
    ) -> Result<(), ModelError> {
        let name = name.into();
        self.check_name(&name)?;
        self.check_parent(&name, parent)?;
        Self::check_placement(&name, &placement)?;
        Self::check_inertia(&name, &inertia)?;
        let in_parent = inertia.transformed_to_parent(&placement);
        match parent {
            Some(p) => self.model.bodies[p].inertia += in_parent,
            None => self.model.world_inertia += in_parent,
        }
        self.model.frames.push(Frame {
            name,
            body: parent,
            placement,
        });
        Ok(())
    }

    /// The model as built so far (without the planar fast-path constants, which
    /// [`Self::build`] derives).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Enables (default) or disables the planar RNEA fast path for models that move in the
    /// x–y plane; disabling it forces the 3D recursion (used to test that both agree).
    pub fn planar_fast_path(mut self, enabled: bool) -> Self {
        self.planar_fast_path = enabled;
        self
    }

    /// Finishes the model. With the planar fast path enabled, derives its constants when every
    /// body's placement rotates about z only and every joint is revolute about ±z or prismatic
    /// in the x–y plane (tolerance 1e-12); otherwise the 3D recursion is used.
    pub fn build(mut self) -> Model {
        if self.planar_fast_path {
            self.model.planar = self
                .model
                .bodies
                .iter()
                .map(|b| {
                    PlanarBody::new(
                        b.parent,
                        &b.placement,
                        b.joint.kind == JointKind::Revolute,
                        &b.joint.axis,
                        &b.inertia,
                        b.joint.armature,
                    )
                })
                .collect();
        }
        self.model
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_validation_rejects_non_physical_tensors() {
        assert!(validate_inertia(&Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 1.5)), 1.0).is_ok());
        let triangle = validate_inertia(&Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 2.5)), 1.0);
        assert!(triangle.unwrap_err().contains("triangle"));
        let negative = validate_inertia(&Mat3::from_diagonal(&Vec3::new(-1.0, 1.0, 1.0)), 1.0);
        assert!(negative.unwrap_err().contains("positive semi-definite"));
        assert!(validate_inertia(&Mat3::zeros(), -2.0)
            .unwrap_err()
            .contains("mass"));
    }

    #[test]
    fn welding_moves_inertia_to_parent_and_keeps_a_frame() {
        let mut b = ModelBuilder::new("t", Vec3::new(0.0, 0.0, -9.81));
        let link = b
            .add_body(
                "link",
                None,
                Joint::revolute("j", Vec3::z()),
                Transform::identity(),
                SpatialInertia::point_mass(1.0, Vec3::new(1.0, 0.0, 0.0)),
            )
            .unwrap();
        b.add_fixed(
            "tool",
            Some(link),
            Transform::from_translation(Vec3::new(2.0, 0.0, 0.0)),
            SpatialInertia::point_mass(0.5, Vec3::zeros()),
        )
        .unwrap();
        let m = b.build();
        assert_eq!(m.dof(), 1);
        assert!((m.bodies[0].inertia.mass_kg - 1.5).abs() < 1e-15);
        // CoM: (1·1 + 0.5·2)/1.5
        assert!((m.bodies[0].inertia.com().x - 2.0 / 1.5).abs() < 1e-15);
        assert_eq!(m.frame("tool").unwrap().body, Some(0));
    }

    #[test]
    fn duplicate_names_are_rejected() {
        let mut b = ModelBuilder::new("t", Vec3::zeros());
        let j = Joint::revolute("a", Vec3::z());
        b.add_body(
            "a",
            None,
            j.clone(),
            Transform::identity(),
            SpatialInertia::zero(),
        )
        .unwrap();
        let err = b
            .add_body("b", None, j, Transform::identity(), SpatialInertia::zero())
            .unwrap_err();
        assert_eq!(err, ModelError::DuplicateName("a".into()));
        let j2 = Joint::revolute("j2", Vec3::z());
        let err = b
            .add_body("a", None, j2, Transform::identity(), SpatialInertia::zero())
            .unwrap_err();
        assert_eq!(err, ModelError::DuplicateName("a".into()));
    }
}
