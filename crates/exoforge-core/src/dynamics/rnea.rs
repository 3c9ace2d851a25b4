//! Recursive Newton–Euler inverse dynamics (RBDA Table 5.1, with the fictitious base
//! acceleration a₀ = −g for gravity, §5.3).

use super::axis_transform::{apply_motion, inv_apply_force};
use super::planar::rnea_planar;
use crate::kinematics::forward_kinematics;
use crate::model::{BodyId, JointKind, Model};
use crate::spatial::{Force, Motion, Vec3};
use crate::workspace::Workspace;

/// An external force and moment acting on `body`, expressed in the world frame: force `force_n`
/// (N) applied at the world point `point_m` (m), plus a free moment `moment_nm` (N·m). A ground
/// reaction is `force_n` = GRF at `point_m` = centre of pressure, `moment_nm` = the free moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalForce {
    /// The body the force acts on.
    pub body: BodyId,
    /// Application point in world coordinates (m).
    pub point_m: Vec3,
    /// Force F in world coordinates (N).
    pub force_n: Vec3,
    /// Free moment M in world coordinates (N·m), added to p × F.
    pub moment_nm: Vec3,
}

impl ExternalForce {
    /// The same force as a spatial force in world coordinates: (p × F + M, F).
    fn world_spatial(&self) -> Force {
        Force::new(
            self.point_m.cross(&self.force_n) + self.moment_nm,
            self.force_n,
        )
    }
}

/// Inverse dynamics τ = ID(q, q̇, q̈, f_ext) (RBDA Table 5.1):
///
/// vᵢ = ⁱX_λ v_λ + Sᵢq̇ᵢ; aᵢ = ⁱX_λ a_λ + Sᵢq̈ᵢ + vᵢ × Sᵢq̇ᵢ (a₀ = −g);
/// fᵢ = Iᵢaᵢ + vᵢ ×* Iᵢvᵢ − ⁱX₀* f_extᵢ; τᵢ = Sᵢᵀfᵢ + armatureᵢ q̈ᵢ; f_λ += ⁱX_λᵀ fᵢ.
///
/// Returns τ (N·m for revolute, N for prismatic joints), in body order. Non-finite inputs give
/// non-finite torques ([`super::forward_dynamics`] checks them; check user forces once with
/// [`super::check_external_forces`]).
///
/// # Panics
/// If q, q̇ or q̈ does not have [`Model::dof`] entries, if an external force's `body` is not a
/// body index of the model, or if `ws` was not built for the model ([`Workspace::fits`]): a
/// hot-path function whose inputs the caller sizes once, so the contract is asserted, not
/// returned.
pub fn rnea<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    external: &[ExternalForce],
) -> &'w [f64] {
    rnea_impl(model, ws, q, Some(qd), Some(qdd), external)
}

/// Gravity torques G(q) = ID(q, 0, 0).
///
/// # Panics
/// As [`rnea`].
pub fn gravity_torques<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> &'w [f64] {
    rnea_impl(model, ws, q, None, None, &[])
}

/// Nonlinear effects C(q, q̇)q̇ + G(q) = ID(q, q̇, 0).
///
/// # Panics
/// As [`rnea`].
pub fn nonlinear_effects<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> &'w [f64] {
    rnea_impl(model, ws, q, Some(qd), None, &[])
}

#[cold]
#[inline(never)]
fn wrong_length(n: usize, q: usize, qd: usize, qdd: usize) -> ! {
    let (what, given) = [("q", q), ("q̇", qd), ("q̈", qdd)]
        .into_iter()
        .find(|&(_, len)| len != n)
        .unwrap_or(("q", q));
    panic!("{what} has {given} entries, model {n} dof")
}

#[cold]
#[inline(never)]
fn unknown_body(force: usize, body: usize, count: usize) -> ! {
    panic!("external force {force}: body index {body} does not exist; allowed: 0..{count}")
}

/// RNEA with q̇ = 0 and/or q̈ = 0 when `None`, which skips those terms.
pub(crate) fn rnea_impl<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    external: &[ExternalForce],
) -> &'w [f64] {
    let n = model.dof();
    let length = |v: Option<&[f64]>| v.map_or(n, <[f64]>::len);
    if q.len() != n || length(qd) != n || length(qdd) != n {
        wrong_length(n, q.len(), length(qd), length(qdd));
    }
    ws.assert_fits(model);
    if let Some(k) = external.iter().position(|e| e.body >= n) {
        unknown_body(k, external[k].body, n);
    }
    if let Some(planar) = &model.planar {
        rnea_planar(
            model,
            planar,
            &mut ws.planar,
            &mut ws.tau,
            q,
            qd,
            qdd,
            external,
        );
        return &ws.tau;
    }
    if !external.is_empty() {
        forward_kinematics(model, ws, q);
    }
    let gravity_accel = Motion::new(Vec3::zeros(), -model.gravity_mps2);
    for (i, body) in model.bodies.iter().enumerate() {
        let x = if external.is_empty() {
            let x = body.joint.transform(&body.placement, q[i]);
            ws.x_parent[i] = x;
            x
        } else {
            ws.x_parent[i]
        };
        let s = body.joint.motion_subspace();
        let a_parent = body.parent.map_or(gravity_accel, |p| ws.acceleration[p]);
        let axis = body.axis_rotation;
        let mut a = apply_motion(axis, &x, &a_parent);
        let inertia = &body.inertia;
        let mut f;
        if let Some(qd) = qd {
            let vj = s * qd[i];
            let v = match body.parent {
                Some(p) => apply_motion(axis, &x, &ws.velocity[p]) + vj,
                None => vj,
            };
            // v × vj for vj = S q̇: (ω × ωj, v × ωj) for revolute, (0, ω × vj) for prismatic.
            a += match body.joint.kind {
                JointKind::Revolute => {
                    Motion::new(v.angular.cross(&vj.angular), v.linear.cross(&vj.angular))
                }
                JointKind::Prismatic => Motion::new(Vec3::zeros(), v.angular.cross(&vj.linear)),
            };
            if let Some(qdd) = qdd {
                a += s * qdd[i];
            }
            f = inertia.mul_motion(&a) + v.cross_force(&inertia.mul_motion(&v));
            ws.velocity[i] = v;
        } else {
            if let Some(qdd) = qdd {
                a += s * qdd[i];
            }
            f = inertia.mul_motion(&a);
            ws.velocity[i] = Motion::zero();
        }
        ws.acceleration[i] = a;
        for ext in external.iter().filter(|e| e.body == i) {
            f -= ws.x_world[i].apply_force(&ext.world_spatial());
        }
        ws.force[i] = f;
    }
    for i in (0..n).rev() {
        let body = &model.bodies[i];
        let f = ws.force[i];
        let armature = qdd.map_or(0.0, |qdd| body.joint.armature * qdd[i]);
        ws.tau[i] = body.joint.project_force(&f) + armature;
        if let Some(p) = body.parent {
            let fp = inv_apply_force(body.axis_rotation, &ws.x_parent[i], &f);
            ws.force[p] += fp;
        }
    }
    &ws.tau
}
