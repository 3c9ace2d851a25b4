//! The constants of the planar RNEA fast path (`dynamics::planar`), derived once per model
//! when every joint moves in the x–y plane, and its buffers. A module of its own, below the
//! model and the workspace that hold them and the dynamics that use them, so the imports run
//! one way: spatial ← planar_model ← model ← workspace ← dynamics.

use crate::spatial::{SpatialInertia, Transform, Vec3};

/// Per-body constants of the planar recursion, derived once from a model's body.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PlanarBody {
    pub(crate) parent: Option<usize>,
    /// Placement rotation angle about z (rad) and translation in the parent frame (m).
    pub(crate) placement_angle_rad: f64,
    pub(crate) placement_xy_m: [f64; 2],
    /// +1/−1 for a revolute joint about ±z, 0 for prismatic.
    pub(crate) revolute_sign: f64,
    /// Prismatic axis in the parent frame (after the placement rotation), or zero.
    pub(crate) prismatic_axis_parent: [f64; 2],
    /// Prismatic axis in the joint frame, for Sᵀf.
    pub(crate) prismatic_axis_body: [f64; 2],
    pub(crate) mass_kg: f64,
    pub(crate) first_moment_kgm: [f64; 2],
    pub(crate) inertia_zz_origin_kgm2: f64,
    pub(crate) armature: f64,
}

const TOL: f64 = 1e-12;

fn is_planar_rotation(x: &Transform) -> bool {
    let e = &x.rot;
    (e[(2, 2)] - 1.0).abs() < TOL && e[(0, 2)].abs() < TOL && e[(1, 2)].abs() < TOL
}

impl PlanarBody {
    /// The planar constants of a body under `parent`, placed at `placement`, moved by a
    /// revolute (`revolute`) or prismatic joint along the unit `axis`, or `None` if it does not
    /// move in the x–y plane.
    pub(crate) fn new(
        parent: Option<usize>,
        placement: &Transform,
        revolute: bool,
        axis: &Vec3,
        inertia: &SpatialInertia,
        armature: f64,
    ) -> Option<Self> {
        if !is_planar_rotation(placement) {
            return None;
        }
        let a = axis;
        let e = &placement.rot;
        let (revolute_sign, axis_body) = if revolute && a.x.abs() < TOL && a.y.abs() < TOL {
            (a.z.signum(), [0.0; 2])
        } else if !revolute && a.z.abs() < TOL {
            (0.0, [a.x, a.y])
        } else {
            return None;
        };
        let axis_parent = e.tr_mul(&Vec3::new(axis_body[0], axis_body[1], 0.0));
        Some(Self {
            parent,
            // E = Rz(φ)ᵀ, so E[(0,1)] = sin φ.
            placement_angle_rad: e[(0, 1)].atan2(e[(0, 0)]),
            placement_xy_m: [placement.trans.x, placement.trans.y],
            revolute_sign,
            prismatic_axis_parent: [axis_parent.x, axis_parent.y],
            prismatic_axis_body: axis_body,
            mass_kg: inertia.mass_kg,
            first_moment_kgm: [inertia.first_moment_kgm.x, inertia.first_moment_kgm.y],
            inertia_zz_origin_kgm2: inertia.inertia_origin_kgm2[(2, 2)],
            armature,
        })
    }
}

/// Buffers of the planar recursion, one entry per body: (cos, sin) of the frame angle relative to
/// the parent, the translation r, the world angle and origin (for external forces), and the
/// spatial force (n, fx, fy).
#[derive(Clone, Debug, Default)]
pub(crate) struct PlanarBuffers {
    pub(crate) rot: Vec<[f64; 2]>,
    pub(crate) trans: Vec<[f64; 2]>,
    pub(crate) world_rot: Vec<[f64; 2]>,
    pub(crate) world_origin: Vec<[f64; 2]>,
    pub(crate) vel: Vec<[f64; 3]>,
    pub(crate) acc: Vec<[f64; 3]>,
    pub(crate) force: Vec<[f64; 3]>,
}

impl PlanarBuffers {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            rot: vec![[1.0, 0.0]; n],
            trans: vec![[0.0; 2]; n],
            world_rot: vec![[1.0, 0.0]; n],
            world_origin: vec![[0.0; 2]; n],
            vel: vec![[0.0; 3]; n],
            acc: vec![[0.0; 3]; n],
            force: vec![[0.0; 3]; n],
        }
    }
}
