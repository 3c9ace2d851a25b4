//! Cylinder attachment geometry by planar forward kinematics.
//!
//! A [`CylinderMount`] joins a point on one segment (the *base*, the cylinder barrel's pin) to a
//! point on another (the *rod* end), each in its segment's frame (origin at the segment's
//! proximal joint, zero-pose axes x anterior, y up; see [`crate::template`]). The two segments
//! may be any two of the chain, adjacent or not; mounting rod-end either way is just swapping
//! the two attachments.
//!
//! With segment k's pose (origin oₖ, rotation angle φₖ = Σ_{j<k} sⱼ qⱼ, sⱼ the joint's axis sign)
//! a point p of segment k is at P = oₖ + R(φₖ)·p. For the cylinder with ends P_b, P_r:
//!
//! - length L = |P_r − P_b|, unit vector u = (P_r − P_b)/L;
//! - ∂P/∂qⱼ = sⱼ ẑ × (P − Jⱼ) for a point distal to joint j (Jⱼ its position), 0 otherwise;
//! - ∂L/∂qⱼ = u · (∂P_r/∂qⱼ − ∂P_b/∂qⱼ), the *signed moment arm* (m/rad);
//! - L̇ = Σⱼ (∂L/∂qⱼ) q̇ⱼ (piston velocity, + = extending);
//! - the perpendicular distance from joint j's axis to the line of action,
//!   r⊥ = |(Jⱼ − P_b) × u|, equals |∂L/∂qⱼ| for a joint between the two segments.
//!
//! By virtual work a cylinder force F (+ = pushing the ends apart) produces the generalised
//! force τⱼ = F·∂L/∂qⱼ at every joint it spans (Glowinski et al. 2020, eq. 9, writes the same
//! torque as force × distance r from the joint axis).

use super::HydraulicsError;
use crate::template::SagittalChain;

/// A point fixed on a segment, in that segment's frame (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Attachment {
    /// Name of the segment the point is fixed on.
    pub segment: String,
    /// (x anterior, y up) in the segment frame, zero pose (m).
    pub point_m: [f64; 2],
}

/// A cylinder between two segments, driving `joint`.
#[derive(Clone, Debug, PartialEq)]
pub struct CylinderMount {
    /// Name of the cylinder.
    pub name: String,
    /// The joint whose torque the cylinder is evaluated against.
    pub joint: String,
    /// The barrel (cap) end.
    pub base: Attachment,
    /// The rod end.
    pub rod: Attachment,
}

/// Planar poses of every segment for one set of joint angles.
#[derive(Clone, Debug, PartialEq)]
pub struct Poses {
    /// Segment origins in the root frame (m).
    pub origins_m: Vec<[f64; 2]>,
    /// Segment rotation angles relative to the root (rad).
    pub angles_rad: Vec<f64>,
}

impl Poses {
    /// Forward kinematics of the chain's segments (root fixed, origin at the first joint).
    /// `q` has one angle per joint (rad).
    pub fn new(chain: &SagittalChain, q: &[f64]) -> Result<Self, HydraulicsError> {
        if q.len() != chain.joints.len() || chain.segments.len() != chain.joints.len() + 1 {
            return Err(HydraulicsError::AngleCount {
                given: q.len(),
                joints: chain.joints.len(),
            });
        }
        let mut origins_m = vec![[0.0, 0.0]];
        let mut angles_rad = vec![0.0];
        for k in 1..chain.segments.len() {
            // Joint k−1 connects segment k−1 to k; it lies at the origin for the root and at
            // segment k−1's distal joint otherwise.
            let prev = k - 1;
            let offset = if prev == 0 {
                [0.0, 0.0]
            } else {
                let d = chain.segments[prev].distal_joint_m;
                [d.x, d.y]
            };
            let o = point_in(origins_m[prev], angles_rad[prev], offset);
            origins_m.push(o);
            angles_rad.push(angles_rad[prev] + chain.joints[prev].axis_sign * q[prev]);
        }
        Ok(Self {
            origins_m,
            angles_rad,
        })
    }

    /// Root-frame position of point `p` of segment `k`.
    pub fn point(&self, k: usize, p: [f64; 2]) -> [f64; 2] {
        point_in(self.origins_m[k], self.angles_rad[k], p)
    }

    /// Root-frame position of joint j (the origin of segment j + 1).
    pub fn joint(&self, j: usize) -> [f64; 2] {
        self.origins_m[j + 1]
    }
}

fn point_in(origin: [f64; 2], angle: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [
        origin[0] + c * p[0] - s * p[1],
        origin[1] + s * p[0] + c * p[1],
    ]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// A [`CylinderMount`] checked against a chain: segment and joint indices.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedMount {
    /// The mount as given.
    pub mount: CylinderMount,
    /// Index of the base end's segment in the chain.
    pub base_segment: usize,
    /// Index of the rod end's segment in the chain.
    pub rod_segment: usize,
    /// Index of the driven joint in the chain.
    pub joint: usize,
}

/// The cylinder's geometry at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct CylinderState {
    /// Pin-to-pin length L (m).
    pub length_m: f64,
    /// L̇ (m/s), + = extending.
    pub rate_mps: f64,
    /// ∂L/∂q of the driven joint (m/rad): the signed moment arm.
    pub moment_arm_m: f64,
    /// Perpendicular distance from the driven joint's axis to the line of action (m).
    pub perpendicular_m: f64,
    /// ∂L/∂qⱼ for every joint of the chain (m/rad).
    pub dl_dq_m: Vec<f64>,
    /// Base end in the root frame (m).
    pub base_m: [f64; 2],
    /// Rod end in the root frame (m).
    pub rod_m: [f64; 2],
}

impl CylinderState {
    /// Whether the line of action passes within `tolerance_m` of the driven joint's axis.
    pub fn through_joint(&self, tolerance_m: f64) -> bool {
        self.perpendicular_m <= tolerance_m
    }
}

impl ResolvedMount {
    /// Resolves segment and joint names; errors name what is missing.
    pub fn new(chain: &SagittalChain, mount: &CylinderMount) -> Result<Self, HydraulicsError> {
        let seg = |a: &Attachment| {
            chain
                .segments
                .iter()
                .position(|s| s.name == a.segment)
                .ok_or_else(|| HydraulicsError::UnknownSegment {
                    cylinder: mount.name.clone(),
                    segment: a.segment.clone(),
                    available: chain
                        .segments
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                })
        };
        for p in [&mount.base.point_m, &mount.rod.point_m] {
            if !p.iter().all(|v| v.is_finite()) {
                return Err(HydraulicsError::Input(format!(
                    "cylinder '{}': attachment point {p:?} is not finite",
                    mount.name
                )));
            }
        }
        let base_segment = seg(&mount.base)?;
        let rod_segment = seg(&mount.rod)?;
        if base_segment == rod_segment {
            return Err(HydraulicsError::SameSegment {
                cylinder: mount.name.clone(),
                segment: mount.base.segment.clone(),
            });
        }
        let joint = chain
            .joints
            .iter()
            .position(|j| j.name == mount.joint)
            .ok_or_else(|| HydraulicsError::UnknownJoint {
                cylinder: mount.name.clone(),
                joint: mount.joint.clone(),
                available: chain
                    .joints
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let (lo, hi) = (base_segment.min(rod_segment), base_segment.max(rod_segment));
        // Joint j connects segments j and j + 1: spanned iff lo ≤ j < hi.
        if !(lo <= joint && joint < hi) {
            return Err(HydraulicsError::JointNotSpanned {
                cylinder: mount.name.clone(),
                joint: mount.joint.clone(),
                base: mount.base.segment.clone(),
                rod: mount.rod.segment.clone(),
            });
        }
        Ok(Self {
            mount: mount.clone(),
            base_segment,
            rod_segment,
            joint,
        })
    }

    /// Length, rate and moment arms at angles `q` and angular velocities `qd` (rad, rad/s).
    /// Returns [`HydraulicsError::ZeroLength`] if the two ends coincide (`sample` names the
    /// instant in the message).
    pub fn state(
        &self,
        chain: &SagittalChain,
        q: &[f64],
        qd: &[f64],
        sample: usize,
    ) -> Result<CylinderState, HydraulicsError> {
        if qd.len() != q.len() {
            return Err(HydraulicsError::AngleCount {
                given: qd.len(),
                joints: chain.joints.len(),
            });
        }
        let poses = Poses::new(chain, q)?;
        let base = poses.point(self.base_segment, self.mount.base.point_m);
        let rod = poses.point(self.rod_segment, self.mount.rod.point_m);
        let d = sub(rod, base);
        let length_m = d[0].hypot(d[1]);
        if length_m.is_nan() || length_m <= 1e-9 {
            return Err(HydraulicsError::ZeroLength {
                cylinder: self.mount.name.clone(),
                length_m,
                sample,
            });
        }
        let u = [d[0] / length_m, d[1] / length_m];
        // ∂P/∂qⱼ · u = sⱼ (ẑ × (P − Jⱼ)) · u = sⱼ ((P − Jⱼ) × u)_z for a point distal to j.
        let dl_dq_m: Vec<f64> = (0..chain.joints.len())
            .map(|j| {
                let jpos = poses.joint(j);
                let s = chain.joints[j].axis_sign;
                let part = |k: usize, p: [f64; 2]| {
                    if k > j {
                        s * cross(sub(p, jpos), u)
                    } else {
                        0.0
                    }
                };
                part(self.rod_segment, rod) - part(self.base_segment, base)
            })
            .collect();
        let rate_mps = dl_dq_m.iter().zip(qd).map(|(a, w)| a * w).sum();
        let perpendicular_m = cross(sub(poses.joint(self.joint), base), u).abs();
        Ok(CylinderState {
            length_m,
            rate_mps,
            moment_arm_m: dl_dq_m[self.joint],
            perpendicular_m,
            dl_dq_m,
            base_m: base,
            rod_m: rod,
        })
    }

    /// Torque about the driven joint (conjugate to its angle) of a cylinder force `force_n`
    /// (+ = pushing the ends apart), computed as the moment (P − J) × F of the force on the
    /// end distal to the joint, times the joint's axis sign — the statics counterpart of
    /// τ = F·∂L/∂q, kept separate so that the two can be checked against each other.
    pub fn torque_from_force(
        &self,
        chain: &SagittalChain,
        q: &[f64],
        force_n: f64,
    ) -> Result<f64, HydraulicsError> {
        let poses = Poses::new(chain, q)?;
        let base = poses.point(self.base_segment, self.mount.base.point_m);
        let rod = poses.point(self.rod_segment, self.mount.rod.point_m);
        let d = sub(rod, base);
        let l = d[0].hypot(d[1]);
        let u = [d[0] / l, d[1] / l];
        let j = self.joint;
        let jpos = poses.joint(j);
        // The force on the rod end is +F u, on the base end −F u.
        let (p, f) = if self.rod_segment > j {
            (rod, [force_n * u[0], force_n * u[1]])
        } else {
            (base, [-force_n * u[0], -force_n * u[1]])
        };
        Ok(chain.joints[j].axis_sign * cross(sub(p, jpos), f))
    }
}
