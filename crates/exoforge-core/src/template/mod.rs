//! Sagittal chain templates: a leg (pelvis/trunk, thigh, shank, foot) or an arm (trunk, upper
//! arm, forearm, hand) for one subject, plus the exoskeleton strapped to it, assembled into a
//! [`Model`] with the root the algorithm needs.
//!
//! Geometry is described in the *zero pose*: every joint angle zero, the limb hanging straight
//! down (the foot pointing forward). Coordinates: x anterior, y up, z lateral (x × y), so a
//! counter-clockwise rotation seen from the subject's right is +z. With that frame
//! - hip flexion, shoulder flexion, elbow flexion, wrist flexion and ankle dorsiflexion rotate
//!   the distal segment about +z, knee flexion about −z (each joint's `axis_sign`);
//! - every segment is described relative to its proximal joint: its centre of mass and its distal
//!   joint as (x, y) offsets, its inertia about its CoM in these axes.
//!
//! Because every body frame is parallel to the world in the zero pose, a chain can be rooted at
//! either end (swing: the pelvis is the base; support: the foot is the base) without any
//! rotation: placements are translations and inertias are shifted by the parallel-axis theorem.

pub mod human;

use crate::model::{BodyId, Joint, Model, ModelBuilder, ModelError};
use crate::spatial::{Mat3, SpatialInertia, Transform, Vec3};
use serde::Serialize;

/// One rigid segment of a chain, in segment coordinates (origin at its proximal joint, zero-pose
/// axes: x anterior, y up, z lateral).
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentSpec {
    /// Segment name (`pelvis`, `thigh`, …).
    pub name: String,
    /// Human segment and everything strapped to it, each part in segment coordinates.
    pub parts: Vec<Part>,
    /// Position of the distal joint (m); unused for the root (whose origin is the first joint)
    /// and the last segment of a chain.
    pub distal_joint_m: Vec3,
}

/// A rigid part of a segment: the human segment itself, a frame tube, an actuator housing, a
/// payload.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Part {
    /// What the part is, for reports (e.g. `human foot`).
    pub label: String,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass in segment coordinates (m).
    pub com_m: [f64; 3],
    /// Principal moments about the CoM, about the x (anterior–posterior), y (vertical in the zero
    /// pose) and z (medio-lateral, the flexion axis) axes (kg·m²).
    pub inertia_com_kgm2: [f64; 3],
}

impl Part {
    fn spatial_inertia(&self) -> SpatialInertia {
        SpatialInertia::from_com(
            self.mass_kg,
            Vec3::from(self.com_m),
            Mat3::from_diagonal(&Vec3::from(self.inertia_com_kgm2)),
        )
    }
}

impl SegmentSpec {
    /// A segment without parts whose distal joint is at `distal_joint_m` (m).
    pub fn new(name: impl Into<String>, distal_joint_m: Vec3) -> Self {
        Self {
            name: name.into(),
            parts: Vec::new(),
            distal_joint_m,
        }
    }

    /// Adds `part`.
    pub fn with_part(mut self, part: Part) -> Self {
        self.parts.push(part);
        self
    }

    /// Total mass (kg) of the segment with everything attached.
    pub fn mass_kg(&self) -> f64 {
        self.parts.iter().map(|p| p.mass_kg).sum()
    }

    /// Combined spatial inertia about the proximal joint, in segment coordinates.
    pub fn inertia(&self) -> SpatialInertia {
        self.parts
            .iter()
            .fold(SpatialInertia::zero(), |acc, p| acc + p.spatial_inertia())
    }
}

/// A joint between consecutive segments of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// Joint name (`hip`, `knee`, …).
    pub name: String,
    /// +1 if a positive angle rotates the distal segment about +z, −1 about −z.
    pub axis_sign: f64,
    /// Rotor/reflected inertia of the actuator at this joint (kg·m²), as joint armature.
    pub armature_kgm2: f64,
}

/// A serial sagittal chain: `segments[0]` is the proximal root (pelvis + upper body, or trunk),
/// `joints[k]` connects `segments[k]` to `segments[k + 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct SagittalChain {
    /// Name of the chain (messages).
    pub name: String,
    /// Segments, proximal to distal.
    pub segments: Vec<SegmentSpec>,
    /// Joints, `joints[k]` between `segments[k]` and `segments[k + 1]`.
    pub joints: Vec<JointSpec>,
}

/// How the chain is attached to the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainRoot {
    /// The proximal root segment is fixed to the world (swing phase: the hip is the base; or an
    /// arm on a fixed trunk). World origin at the first joint in the zero pose.
    Proximal,
    /// The root segment moves in the plane through three base joints `base_x` (prismatic x),
    /// `base_y` (prismatic y) and `base_rz` (rotation about z), whose origin is the first joint:
    /// the chain is driven by a measured hip trajectory and trunk angle.
    PlanarFloating,
    /// The chain is reversed and rooted at its distal segment (support phase: the foot is the
    /// base on the ground), whose joint (the ankle) is fixed to the world at the origin; the
    /// distal segment's absolute angle is the base joint `base_rz`. Every joint keeps its angle
    /// and torque convention.
    Distal,
}

/// Names of the base joints of [`ChainRoot::PlanarFloating`], in model order.
pub const PLANAR_BASE_JOINTS: [&str; 3] = ["base_x", "base_y", "base_rz"];

/// Invalid chain.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TemplateError {
    /// The joint count is not the segment count − 1 (or there are fewer than two segments).
    #[error("chain '{name}': {segments} segments need {} joints, found {joints}", segments - 1)]
    JointCount {
        /// Name of the chain.
        name: String,
        /// Number of segments.
        segments: usize,
        /// Number of joints.
        joints: usize,
    },
    /// The multibody model could not be built.
    #[error(transparent)]
    Model(#[from] ModelError),
}

impl SagittalChain {
    fn check(&self) -> Result<(), TemplateError> {
        if self.segments.len() < 2 || self.joints.len() + 1 != self.segments.len() {
            return Err(TemplateError::JointCount {
                name: self.name.clone(),
                segments: self.segments.len(),
                joints: self.joints.len(),
            });
        }
        Ok(())
    }

    /// Zero-pose position of joint k (joint 0 at the origin).
    pub fn joint_position_m(&self, k: usize) -> Vec3 {
        self.segments[1..=k]
            .iter()
            .fold(Vec3::zeros(), |p, s| p + s.distal_joint_m)
    }

    /// The segment named `name`, if any.
    pub fn segment(&self, name: &str) -> Option<&SegmentSpec> {
        self.segments.iter().find(|s| s.name == name)
    }

    /// Total mass of the chain with all parts (kg).
    pub fn mass_kg(&self) -> f64 {
        self.segments.iter().map(SegmentSpec::mass_kg).sum()
    }

    /// Moment of inertia (kg·m²) about each joint's axis of everything distal to it, the chain
    /// straight (all joint angles 0), without armature: the composite-rigid-body diagonal
    /// H_kk(0) of the proximally rooted chain (Featherstone 2008, §6.2) less the armature. What
    /// the limb itself opposes to an acceleration of that joint — the yardstick for a drive's
    /// reflected inertia.
    pub fn distal_inertia_kgm2(&self) -> Result<Vec<f64>, TemplateError> {
        let mut bare = self.clone();
        for j in &mut bare.joints {
            j.armature_kgm2 = 0.0;
        }
        let model = bare.build(ChainRoot::Proximal, Vec3::zeros())?;
        let mut ws = crate::Workspace::new(&model);
        let q = vec![0.0; model.dof()];
        let h = crate::dynamics::crba(&model, &mut ws, &q);
        Ok((0..self.joints.len()).map(|k| h[(k, k)]).collect())
    }

    /// Assembles the [`Model`]. Joint order: base joints (if any), then the chain's joints in
    /// proximal-to-distal order for [`ChainRoot::Proximal`]/[`ChainRoot::PlanarFloating`], and
    /// `base_rz` followed by the joints distal-to-proximal for [`ChainRoot::Distal`]. Every
    /// segment is a body or frame named after it.
    pub fn build(&self, root: ChainRoot, gravity_mps2: Vec3) -> Result<Model, TemplateError> {
        self.check()?;
        let mut b = ModelBuilder::new(format!("{} ({root:?} root)", self.name), gravity_mps2);
        // Inertia of segment k about zero-pose frame at `origin`, axes parallel to the world.
        let inertia_at = |k: usize, origin: Vec3| {
            let proximal = if k == 0 {
                Vec3::zeros()
            } else {
                self.joint_position_m(k - 1)
            };
            // Segment coordinates → the frame at `origin`: the segment origin sits at
            // (proximal − origin) in that frame.
            self.segments[k]
                .inertia()
                .transformed_to_parent(&Transform::from_translation(proximal - origin))
        };
        let z = Vec3::z();
        match root {
            ChainRoot::Proximal | ChainRoot::PlanarFloating => {
                let mut parent: Option<BodyId> = None;
                if root == ChainRoot::PlanarFloating {
                    let joints = [
                        Joint::prismatic(PLANAR_BASE_JOINTS[0], Vec3::x()),
                        Joint::prismatic(PLANAR_BASE_JOINTS[1], Vec3::y()),
                    ];
                    for (k, joint) in joints.into_iter().enumerate() {
                        let name = format!("{}_base_{}", self.segments[0].name, ["x", "y"][k]);
                        parent = Some(b.add_body(
                            name,
                            parent,
                            joint,
                            Transform::identity(),
                            SpatialInertia::zero(),
                        )?);
                    }
                    let joint = Joint::revolute(PLANAR_BASE_JOINTS[2], z);
                    parent = Some(b.add_body(
                        &self.segments[0].name,
                        parent,
                        joint,
                        Transform::identity(),
                        inertia_at(0, Vec3::zeros()),
                    )?);
                } else {
                    b.add_fixed(
                        &self.segments[0].name,
                        None,
                        Transform::identity(),
                        inertia_at(0, Vec3::zeros()),
                    )?;
                }
                let mut previous = Vec3::zeros();
                for (k, joint) in self.joints.iter().enumerate() {
                    let at = self.joint_position_m(k);
                    let j = Joint::revolute(&joint.name, z * joint.axis_sign)
                        .with_armature(joint.armature_kgm2);
                    parent = Some(b.add_body(
                        &self.segments[k + 1].name,
                        parent,
                        j,
                        Transform::from_translation(at - previous),
                        inertia_at(k + 1, at),
                    )?);
                    previous = at;
                }
            }
            ChainRoot::Distal => {
                let last = self.segments.len() - 1;
                let origin = self.joint_position_m(last - 1);
                // The distal segment pivots about its joint, which is fixed to the world: q of
                // `base_rz` is its absolute angle (the foot's pitch).
                let joint = Joint::revolute(PLANAR_BASE_JOINTS[2], z);
                let mut parent = Some(b.add_body(
                    &self.segments[last].name,
                    None,
                    joint,
                    Transform::identity(),
                    inertia_at(last, origin),
                )?);
                let mut previous = origin;
                for k in (0..self.joints.len()).rev() {
                    let joint = &self.joints[k];
                    let at = self.joint_position_m(k);
                    // The proximal segment now rotates relative to the distal one: the same angle
                    // is a rotation about the opposite axis.
                    let j = Joint::revolute(&joint.name, -z * joint.axis_sign)
                        .with_armature(joint.armature_kgm2);
                    parent = Some(b.add_body(
                        &self.segments[k].name,
                        parent,
                        j,
                        Transform::from_translation(at - previous),
                        inertia_at(k, at),
                    )?);
                    previous = at;
                }
            }
        }
        Ok(b.build())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::gravity_torques;
    use crate::Workspace;

    const G: f64 = 9.81;

    fn point(label: &str, mass_kg: f64, x: f64, y: f64) -> Part {
        Part {
            label: label.into(),
            mass_kg,
            com_m: [x, y, 0.0],
            inertia_com_kgm2: [0.0; 3],
        }
    }

    /// Trunk 40 kg at 0.3 m above the hip, thigh 8 kg at 0.2 m below, shank 4 kg at 0.2 m below
    /// the knee, foot 1 kg 0.05 m ahead of and 0.04 m below the ankle.
    fn leg() -> SagittalChain {
        SagittalChain {
            name: "leg".into(),
            segments: vec![
                SegmentSpec::new("pelvis", Vec3::zeros()).with_part(point("hat", 40.0, 0.0, 0.3)),
                SegmentSpec::new("thigh", Vec3::new(0.0, -0.45, 0.0))
                    .with_part(point("thigh", 8.0, 0.0, -0.2)),
                SegmentSpec::new("shank", Vec3::new(0.0, -0.43, 0.0))
                    .with_part(point("shank", 4.0, 0.0, -0.2)),
                SegmentSpec::new("foot", Vec3::zeros()).with_part(point("foot", 1.0, 0.05, -0.04)),
            ],
            joints: ["hip", "knee", "ankle"]
                .iter()
                .zip([1.0, -1.0, 1.0])
                .map(|(n, s)| JointSpec {
                    name: n.to_string(),
                    axis_sign: s,
                    armature_kgm2: 0.0,
                })
                .collect(),
        }
    }

    #[test]
    fn static_torques_equal_moments_of_weights_for_every_root() {
        let chain = leg();
        let gravity = Vec3::new(0.0, -G, 0.0);
        // Hip flexed 30°, knee flexed 40°, ankle dorsiflexed 10°.
        let (h, k, a) = (30f64.to_radians(), 40f64.to_radians(), 10f64.to_radians());
        // Absolute angles of the segments from the vertical (CCW +): thigh h, shank h − k, foot h − k + a.
        let (th, sh, ft) = (h, h - k, h - k + a);
        // Horizontal positions relative to the hip (x = −y_local·sin…): a point at local (x, y)
        // on a segment rotated by φ sits at (x cos φ − y sin φ, x sin φ + y cos φ).
        let rot = |phi: f64, x: f64, y: f64| {
            (x * phi.cos() - y * phi.sin(), x * phi.sin() + y * phi.cos())
        };
        let knee = rot(th, 0.0, -0.45);
        let ankle = (
            knee.0 + rot(sh, 0.0, -0.43).0,
            knee.1 + rot(sh, 0.0, -0.43).1,
        );
        let thigh_c = rot(th, 0.0, -0.2).0;
        let shank_c = knee.0 + rot(sh, 0.0, -0.2).0;
        let foot_c = ankle.0 + rot(ft, 0.05, -0.04).0;
        // Swing (pelvis fixed): joint torque balances the weight moment of everything distal.
        // Flexion torque about +z needed at the hip: τ = Σ m g x (a mass ahead of the hip pulls
        // the thigh into clockwise rotation, so a CCW (+) torque holds it).
        let hip_swing = G * (8.0 * thigh_c + 4.0 * shank_c + 1.0 * foot_c);
        let knee_swing = -G * (4.0 * (shank_c - knee.0) + 1.0 * (foot_c - knee.0));
        let ankle_swing = G * 1.0 * (foot_c - ankle.0);
        let model = chain.build(ChainRoot::Proximal, gravity).unwrap();
        let mut ws = Workspace::new(&model);
        let tau = gravity_torques(&model, &mut ws, &[h, k, a]).to_vec();
        for (got, want) in tau.iter().zip([hip_swing, knee_swing, ankle_swing]) {
            assert!((got - want).abs() < 1e-12, "swing {got} vs {want}");
        }
        // Support (foot fixed and level, joint order ankle, knee, hip): each joint holds
        // everything proximal to it. With the foot level, every absolute angle is shifted by −ft.
        let model = chain.build(ChainRoot::Distal, gravity).unwrap();
        assert_eq!(
            model.joint_names().collect::<Vec<_>>(),
            ["base_rz", "ankle", "knee", "hip"]
        );
        let mut ws = Workspace::new(&model);
        let tau = gravity_torques(&model, &mut ws, &[0.0, a, k, h])[1..].to_vec();
        let level = |phi: f64, x: f64, y: f64| rot(phi - ft, x, y);
        let knee = level(th, 0.0, -0.45).0;
        let ankle = knee + level(sh, 0.0, -0.43).0;
        let thigh_c = level(th, 0.0, -0.2).0;
        let shank_c = knee + level(sh, 0.0, -0.2).0;
        let hat_c = level(0.0, 0.0, 0.3).0;
        let want = [
            -G * (40.0 * (hat_c - ankle) + 8.0 * (thigh_c - ankle) + 4.0 * (shank_c - ankle)),
            G * (40.0 * (hat_c - knee) + 8.0 * (thigh_c - knee)),
            -G * 40.0 * hat_c,
        ];
        for (got, want) in tau.iter().zip(want) {
            assert!((got - want).abs() < 1e-10, "stance {got} vs {want}");
        }
        assert!((chain.mass_kg() - 53.0).abs() < 1e-12);
    }
}
