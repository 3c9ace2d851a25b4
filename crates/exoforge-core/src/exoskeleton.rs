//! The exoskeleton strapped to a [`SagittalChain`]: a frame part per segment, an actuator at each
//! driven joint (mass on the proximal or distal segment, rotor/reflected inertia as armature), and
//! a payload (backpack, battery) on the root segment.
//!
//! Positions are given per segment in its own sagittal axes: `along_m` from the proximal joint
//! along the segment's long axis toward its distal end (for the foot: from the ankle toward the
//! toes), and `normal_m` perpendicular to it in the sagittal plane, 90° counter-clockwise seen from
//! the right (anterior for the thigh, shank, upper arm and forearm hanging down; upward for the
//! foot). The root segment (pelvis/trunk) uses x anterior, y up from the first joint.

use crate::spatial::Vec3;
use crate::template::{Part, SagittalChain, SegmentSpec};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A rigid part on a segment: mass, centre of mass and moment of inertia about its own CoM for
/// sagittal rotation (about the medio-lateral axis).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MassElement {
    /// Mass (kg).
    pub mass_kg: f64,
    /// CoM position along the segment's long axis from its proximal joint (m; module docs).
    pub along_m: f64,
    /// CoM offset perpendicular to the long axis, 90° counter-clockwise seen from the right (m;
    /// module docs).
    pub normal_m: f64,
    /// Moment of inertia about the part's CoM and the medio-lateral axis (kg·m²); the other two
    /// principal moments are taken equal to it.
    pub inertia_kgm2: f64,
}

/// Which segment of a joint carries an actuator's housing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mount {
    /// The segment proximal to the joint (the parent).
    Proximal,
    /// The segment distal to the joint (the child).
    Distal,
}

/// An actuator at a driven joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Actuator {
    /// Name of the driven joint.
    pub joint: String,
    /// Housing (motor + gearbox) mass and placement, on `mount`'s segment, positions measured
    /// from the joint centre in that segment's axes.
    pub body: MassElement,
    /// Which segment of the joint carries the housing.
    pub mount: Mount,
    /// Inertia seen at the joint from the drivetrain's moving parts (kg·m²), added to H(q)ᵢᵢ as
    /// joint armature: (J_rotor + J_gear,input)·N² for a motor with a gear ratio N.
    pub reflected_inertia_kgm2: f64,
    /// What the drive is built to do at its joint (the design's defaults for it).
    pub role: DriveRole,
}

/// What a drive is built to do at its joint: the share of the joint torque it supplies and
/// whether the wearer back-drives it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DriveRole {
    /// Share of the joint torque the drive is meant to supply (0–1); `None`: the whole torque
    /// unless the design says otherwise.
    pub assistance_fraction: Option<f64>,
    /// `true` (the default): the transmission is rigid both ways, so the wearer accelerates the
    /// drive's reflected inertia in every swing and the design limits it (transparency).
    /// `false`: the transmission cannot push back in swing (a Bowden cable or strap that goes
    /// slack, a clutch), so that limit does not apply; the motor still accelerates its own rotor.
    pub backdriven_in_swing: bool,
}

impl Default for DriveRole {
    fn default() -> Self {
        DriveRole {
            assistance_fraction: None,
            backdriven_in_swing: true,
        }
    }
}

/// The exoskeleton: frame parts, actuators and a payload.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Exoskeleton {
    /// Name of the exoskeleton (reports).
    pub name: String,
    /// Frame (tubes, cuffs, straps) per segment, keyed by segment name.
    pub frames: Vec<(String, MassElement)>,
    /// The actuators, one per driven joint.
    pub actuators: Vec<Actuator>,
    /// Payload on the root segment (trunk / pelvis): `along_m` is height above the first joint,
    /// `normal_m` anterior offset.
    pub payload: Option<MassElement>,
}

/// Invalid exoskeleton description; each names the item, the value and what is allowed.
#[derive(Debug, Error, PartialEq)]
pub enum ExoskeletonError {
    /// A segment or joint name the chain does not have.
    #[error("{what}: unknown {kind} '{name}'; the chain has: {allowed}")]
    Unknown {
        /// The item with the name.
        what: String,
        /// `segment` or `joint`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The chain's names of that kind.
        allowed: String,
    },
    /// A mass, inertia or position outside its range or not finite.
    #[error("{what}: {field} = {}; allowed: {allowed}", crate::number::compact(*value))]
    OutOfRange {
        /// The item.
        what: String,
        /// Name of the field.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

/// Unit long axis u (proximal → distal) and its normal n = ẑ × u of a segment; the root and a
/// segment without a distal joint (the foot, the hand) point along +x with the normal up.
fn segment_axes(segment: &SegmentSpec, is_root: bool) -> (Vec3, Vec3) {
    let d = segment.distal_joint_m;
    let u = if is_root {
        Vec3::y()
    } else if d.norm() > 0.0 {
        d.normalize()
    } else {
        Vec3::x()
    };
    let n = if is_root {
        Vec3::x()
    } else {
        Vec3::z().cross(&u)
    };
    (u, n)
}

impl MassElement {
    fn check(&self, what: &str) -> Result<(), ExoskeletonError> {
        let range = |field, value: f64, ok: bool, allowed| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(ExoskeletonError::OutOfRange {
                    what: what.into(),
                    field,
                    value,
                    allowed,
                })
            }
        };
        range(
            "mass_kg",
            self.mass_kg,
            (0.0..=200.0).contains(&self.mass_kg),
            "0 to 200 kg",
        )?;
        range(
            "along_m",
            self.along_m,
            self.along_m.abs() <= 2.0,
            "−2 to 2 m",
        )?;
        range(
            "normal_m",
            self.normal_m,
            self.normal_m.abs() <= 2.0,
            "−2 to 2 m",
        )?;
        range(
            "inertia_kgm2",
            self.inertia_kgm2,
            (0.0..=50.0).contains(&self.inertia_kgm2),
            "0 to 50 kg·m²",
        )
    }

    /// The element as a [`Part`] of `segment`, offset from `origin` (segment coordinates).
    fn part(&self, label: String, segment: &SegmentSpec, is_root: bool, origin: Vec3) -> Part {
        let (u, n) = segment_axes(segment, is_root);
        let p = origin + u * self.along_m + n * self.normal_m;
        Part {
            label,
            mass_kg: self.mass_kg,
            com_m: [p.x, p.y, p.z],
            inertia_com_kgm2: [self.inertia_kgm2; 3],
        }
    }
}

impl Exoskeleton {
    /// Total exoskeleton mass (kg): frames, actuators and payload.
    /// Mass of the worn exoskeleton (kg): an exoskeleton file describes one side — one leg's
    /// (or arm's) frame parts and actuators and that side's half of the shared pelvis/trunk
    /// parts and payload — and is worn on both, so the whole is twice [`Self::mass_kg`]. This
    /// is the mass the feet carry besides the body.
    pub fn worn_mass_kg(&self) -> f64 {
        2.0 * self.mass_kg()
    }

    /// The same exoskeleton with every drive's reflected inertia removed: its structure and
    /// housings as masses only (for splitting a joint torque into structure and drive).
    pub fn without_reflected_inertia(&self) -> Exoskeleton {
        let mut e = self.clone();
        for a in &mut e.actuators {
            a.reflected_inertia_kgm2 = 0.0;
        }
        e
    }

    /// Total mass (kg): frames, actuator housings and payload.
    pub fn mass_kg(&self) -> f64 {
        self.frames.iter().map(|(_, f)| f.mass_kg).sum::<f64>()
            + self.actuators.iter().map(|a| a.body.mass_kg).sum::<f64>()
            + self.payload.as_ref().map_or(0.0, |p| p.mass_kg)
    }

    /// Straps the exoskeleton to `chain`: adds every part to its segment and every reflected
    /// inertia to its joint's armature. Parts naming a segment or joint the chain lacks are an
    /// error (an arm exoskeleton on a leg chain), except frames on segments of the other limb's
    /// type, which are not in this chain by construction.
    pub fn apply(&self, chain: &mut SagittalChain) -> Result<(), ExoskeletonError> {
        for (name, frame) in &self.frames {
            let what = format!("frame on '{name}'");
            frame.check(&what)?;
            let Some(k) = chain.segments.iter().position(|s| &s.name == name) else {
                return Err(ExoskeletonError::Unknown {
                    what,
                    kind: "segment",
                    name: name.clone(),
                    allowed: chain_names(chain.segments.iter().map(|s| s.name.as_str())),
                });
            };
            let part = frame.part(
                format!("exo frame {name}"),
                &chain.segments[k],
                k == 0,
                Vec3::zeros(),
            );
            chain.segments[k].parts.push(part);
        }
        for actuator in &self.actuators {
            let what = format!("actuator at '{}'", actuator.joint);
            actuator.body.check(&what)?;
            let j = actuator.reflected_inertia_kgm2;
            if !(j.is_finite() && (0.0..=100.0).contains(&j)) {
                return Err(ExoskeletonError::OutOfRange {
                    what,
                    field: "reflected_inertia_kgm2",
                    value: j,
                    allowed: "0 to 100 kg·m²",
                });
            }
            let Some(k) = chain.joints.iter().position(|jt| jt.name == actuator.joint) else {
                let allowed = chain_names(chain.joints.iter().map(|j| j.name.as_str()));
                return Err(ExoskeletonError::Unknown {
                    what,
                    kind: "joint",
                    name: actuator.joint.clone(),
                    allowed,
                });
            };
            chain.joints[k].armature_kgm2 += j;
            // Joint k sits at the distal end of segment k and the origin of segment k + 1.
            let (segment, origin) = match actuator.mount {
                // The root's origin is joint 0; any other segment ends at its distal joint.
                Mount::Proximal => (
                    k,
                    if k == 0 {
                        Vec3::zeros()
                    } else {
                        chain.segments[k].distal_joint_m
                    },
                ),
                Mount::Distal => (k + 1, Vec3::zeros()),
            };
            let part = actuator.body.part(
                format!("actuator {}", actuator.joint),
                &chain.segments[segment],
                segment == 0,
                origin,
            );
            chain.segments[segment].parts.push(part);
        }
        if let Some(payload) = &self.payload {
            payload.check("payload")?;
            let part = payload.part("payload".into(), &chain.segments[0], true, Vec3::zeros());
            chain.segments[0].parts.push(part);
        }
        Ok(())
    }
}

fn chain_names<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names.collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::gravity_torques;
    use crate::template::{ChainRoot, JointSpec};
    use crate::Workspace;

    fn two_segment_chain() -> SagittalChain {
        SagittalChain {
            name: "t".into(),
            segments: vec![
                SegmentSpec::new("pelvis", Vec3::zeros()),
                SegmentSpec::new("thigh", Vec3::new(0.0, -0.4, 0.0)),
                SegmentSpec::new("shank", Vec3::new(0.0, -0.4, 0.0)),
            ],
            joints: vec![
                JointSpec {
                    name: "hip".into(),
                    axis_sign: 1.0,
                    armature_kgm2: 0.0,
                },
                JointSpec {
                    name: "knee".into(),
                    axis_sign: -1.0,
                    armature_kgm2: 0.0,
                },
            ],
        }
    }

    fn element(mass_kg: f64, along_m: f64, normal_m: f64) -> MassElement {
        MassElement {
            mass_kg,
            along_m,
            normal_m,
            inertia_kgm2: 0.0,
        }
    }

    #[test]
    fn actuator_mass_placement_changes_torques_as_lever_arms_say() {
        let mut chain = two_segment_chain();
        let exo = Exoskeleton {
            name: "knee exo".into(),
            frames: vec![("shank".into(), element(1.0, 0.2, 0.05))],
            actuators: vec![Actuator {
                joint: "knee".into(),
                body: element(2.0, 0.0, 0.0),
                mount: Mount::Distal,
                reflected_inertia_kgm2: 0.5,
                role: DriveRole::default(),
            }],
            payload: Some(element(10.0, 0.3, -0.1)),
        };
        exo.apply(&mut chain).unwrap();
        assert!((chain.mass_kg() - 13.0).abs() < 1e-12);
        assert!((exo.mass_kg() - 13.0).abs() < 1e-12);
        assert_eq!(chain.joints[1].armature_kgm2, 0.5);
        let model = chain
            .build(ChainRoot::Proximal, Vec3::new(0.0, -9.81, 0.0))
            .unwrap();
        let mut ws = Workspace::new(&model);
        // Hip flexed 90°: thigh horizontal forward; knee straight. The shank frame's CoM is at
        // 0.4 + 0.2 = 0.6 m ahead of the hip and 0.05 m above the thigh line... normal of the
        // shank (pointing anterior when hanging) points up once the leg is horizontal.
        let tau = gravity_torques(&model, &mut ws, &[std::f64::consts::FRAC_PI_2, 0.0]).to_vec();
        // Hip: actuator 2 kg at the knee (0.4 m) and frame 1 kg at 0.6 m.
        let hip = 9.81 * (2.0 * 0.4 + 1.0 * 0.6);
        let knee = -9.81 * 1.0 * 0.2;
        assert!((tau[0] - hip).abs() < 1e-12, "{} vs {hip}", tau[0]);
        assert!((tau[1] - knee).abs() < 1e-12, "{} vs {knee}", tau[1]);
    }

    #[test]
    fn unknown_names_and_bad_values_are_rejected_with_the_allowed_set() {
        let mut chain = two_segment_chain();
        let exo = Exoskeleton {
            frames: vec![("forearm".into(), element(1.0, 0.0, 0.0))],
            ..Default::default()
        };
        let err = exo.apply(&mut chain).unwrap_err().to_string();
        assert!(
            err.contains("forearm") && err.contains("pelvis, thigh, shank"),
            "{err}"
        );
        let exo = Exoskeleton {
            payload: Some(element(-3.0, 0.0, 0.0)),
            ..Default::default()
        };
        let err = exo.apply(&mut chain).unwrap_err().to_string();
        assert!(
            err.contains("mass_kg = -3") && err.contains("0 to 200 kg"),
            "{err}"
        );
    }
}
