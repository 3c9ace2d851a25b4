//! Planar fast path of the RNEA for sagittal chains: every joint revolute about the frame z axis
//! (±z) or prismatic in the x–y plane, every placement a rotation about z plus a translation.
//! Spatial vectors then reduce to (ω_z, v_x, v_y) and forces to (n_z, f_x, f_y), and the same
//! recursion (RBDA Table 5.1) costs a fraction of the 3D one. Torques about z do not depend on
//! the out-of-plane inertia products, the z offsets or the z components of gravity and external
//! forces, so the numbers equal the 3D path's (tested).

use super::rnea::ExternalForce;
use crate::model::Model;
use crate::planar_model::{PlanarBody, PlanarBuffers};

/// The planar RNEA; same contract as [`super::rnea`]. `qd`/`qdd` of `None` mean zero.
#[allow(clippy::too_many_arguments)]
pub(crate) fn rnea_planar(
    model: &Model,
    bodies: &[PlanarBody],
    buf: &mut PlanarBuffers,
    tau: &mut [f64],
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    external: &[ExternalForce],
) {
    let g = model.gravity_mps2;
    let n = bodies.len();
    for i in 0..n {
        let b = &bodies[i];
        let angle = b.placement_angle_rad + b.revolute_sign * q[i];
        let (s, c) = angle.sin_cos();
        let trans = [
            b.placement_xy_m[0] + b.prismatic_axis_parent[0] * q[i],
            b.placement_xy_m[1] + b.prismatic_axis_parent[1] * q[i],
        ];
        buf.rot[i] = [c, s];
        buf.trans[i] = trans;
        let parent = b.parent;
        let (v_parent, a_parent) = match parent {
            Some(p) => (buf.vel[p], buf.acc[p]),
            None => ([0.0; 3], [0.0, -g.x, -g.y]),
        };
        if !external.is_empty() {
            let (wr, wo) = match parent {
                Some(p) => (buf.world_rot[p], buf.world_origin[p]),
                None => ([1.0, 0.0], [0.0, 0.0]),
            };
            // World angle adds; origin = parent origin + R_parent · r.
            buf.world_rot[i] = [wr[0] * c - wr[1] * s, wr[1] * c + wr[0] * s];
            buf.world_origin[i] = [
                wo[0] + wr[0] * trans[0] - wr[1] * trans[1],
                wo[1] + wr[1] * trans[0] + wr[0] * trans[1],
            ];
        }
        // Joint motion S q̇ in the child frame: (sign, 0, 0) or (0, axis).
        let s_vec = [
            b.revolute_sign,
            b.prismatic_axis_body[0],
            b.prismatic_axis_body[1],
        ];
        let mut a = transform_motion(c, s, trans, a_parent);
        let v = match qd {
            Some(qd) => {
                let mut v = transform_motion(c, s, trans, v_parent);
                let vj = [s_vec[0] * qd[i], s_vec[1] * qd[i], s_vec[2] * qd[i]];
                v = [v[0] + vj[0], v[1] + vj[1], v[2] + vj[2]];
                // a += v × vj (motion cross product, planar form).
                a[1] += -v[0] * vj[2] + v[2] * vj[0];
                a[2] += v[0] * vj[1] - v[1] * vj[0];
                v
            }
            None => [0.0; 3],
        };
        if let Some(qdd) = qdd {
            a = [
                a[0] + s_vec[0] * qdd[i],
                a[1] + s_vec[1] * qdd[i],
                a[2] + s_vec[2] * qdd[i],
            ];
        }
        let mut f = inertia_times(b, a);
        if qd.is_some() {
            let iv = inertia_times(b, v);
            // v ×* (I v): (v_lin × f)_z, ω × f.
            f[0] += v[1] * iv[2] - v[2] * iv[1];
            f[1] += -v[0] * iv[2];
            f[2] += v[0] * iv[1];
        }
        for ext in external.iter().filter(|e| e.body == i) {
            let wr = buf.world_rot[i];
            let wo = buf.world_origin[i];
            let (fx, fy) = (ext.force_n.x, ext.force_n.y);
            let (px, py) = (ext.point_m.x - wo[0], ext.point_m.y - wo[1]);
            let moment = px * fy - py * fx + ext.moment_nm.z;
            // Express the force in the body axes: Rᵀ F.
            f[0] -= moment;
            f[1] -= wr[0] * fx + wr[1] * fy;
            f[2] -= -wr[1] * fx + wr[0] * fy;
        }
        buf.vel[i] = v;
        buf.acc[i] = a;
        buf.force[i] = f;
    }
    for i in (0..n).rev() {
        let b = &bodies[i];
        let f = buf.force[i];
        let armature = qdd.map_or(0.0, |qdd| b.armature * qdd[i]);
        tau[i] = b.revolute_sign * f[0]
            + b.prismatic_axis_body[0] * f[1]
            + b.prismatic_axis_body[1] * f[2]
            + armature;
        if let Some(p) = b.parent {
            let [c, s] = buf.rot[i];
            let r = buf.trans[i];
            // Back to the parent: f_p = E ᵀ f, n_p = n + (r × f_p)_z.
            let fx = c * f[1] - s * f[2];
            let fy = s * f[1] + c * f[2];
            let fp = &mut buf.force[p];
            fp[0] += f[0] + r[0] * fy - r[1] * fx;
            fp[1] += fx;
            fp[2] += fy;
        }
    }
}

/// Planar ᶜX_p · m: ω' = ω, v' = E(v − r × ω), where r × ω = (r_y ω, −r_x ω) and E = R(θ)ᵀ.
#[inline]
fn transform_motion(c: f64, s: f64, r: [f64; 2], m: [f64; 3]) -> [f64; 3] {
    let vx = m[1] - r[1] * m[0];
    let vy = m[2] + r[0] * m[0];
    [m[0], c * vx + s * vy, -s * vx + c * vy]
}

/// Planar I·v: n = I_zz ω + (h × v)_z, f = m v − h × ω = (m v_x − h_y ω, m v_y + h_x ω).
#[inline]
fn inertia_times(b: &PlanarBody, v: [f64; 3]) -> [f64; 3] {
    let [hx, hy] = b.first_moment_kgm;
    [
        b.inertia_zz_origin_kgm2 * v[0] + hx * v[2] - hy * v[1],
        b.mass_kg * v[1] - hy * v[0],
        b.mass_kg * v[2] + hx * v[0],
    ]
}
