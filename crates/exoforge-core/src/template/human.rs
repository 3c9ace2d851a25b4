//! The human limbs of one subject as [`SagittalChain`]s, from body-segment parameters.
//!
//! - Leg: `pelvis` (root: everything above the hip and the other leg, as parts), `thigh`
//!   (hip → knee), `shank` (knee → ankle), `foot`; joints `hip` (+z), `knee` (−z), `ankle` (+z).
//! - Arm: `trunk` (root), `upper_arm` (shoulder → elbow), `forearm` (elbow → wrist), `hand`;
//!   joints `shoulder`, `elbow`, `wrist`, all +z (flexion brings the distal segment forward).
//!
//! Segments hang along −y in the zero pose, each CoM on the segment line at the table's distance
//! from the proximal joint; principal moments about (x, y, z) = (antero-posterior, longitudinal,
//! medio-lateral). The foot lies along +x: its table segment runs from the heel (de Leva:
//! HEEL–TTIP) or from the ankle (Dempster: LMAL–MT2) forward along the sole, and is placed
//! with [`FootGeometry`].

use super::{JointSpec, Part, SagittalChain, SegmentSpec};
use crate::anthropometry::{Segment, SegmentParameters, SubjectParameters};
use crate::spatial::Vec3;

/// Where the foot sits relative to the ankle joint (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootGeometry {
    /// Height of the ankle joint above the sole.
    pub ankle_height_m: f64,
    /// Horizontal distance from the heel (pternion) forward to the ankle joint.
    pub heel_to_ankle_m: f64,
}

impl FootGeometry {
    /// Defaults from stature H and foot length: ankle height 0.039 H (Drillis & Contini 1966 via
    /// Winter 2009 Fig. 4.1, as quoted second-hand: `docs/anthropometry.md`), and the ankle
    /// 0.2 × foot length in front of the heel (an assumption of this project; give measured
    /// values where you have them).
    pub fn from_stature(stature_m: f64, foot_length_m: f64) -> Self {
        Self {
            ankle_height_m: 0.039 * stature_m,
            heel_to_ankle_m: 0.2 * foot_length_m,
        }
    }
}

/// Errors building a human chain.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum HumanChainError {
    /// The subject's table lacks a segment the chain needs.
    #[error(
        "the body-segment table '{table}' has no {segment} segment, which the {limb} chain needs"
    )]
    MissingSegment {
        /// Name of the table.
        table: String,
        /// The missing segment.
        segment: &'static str,
        /// The chain that needs it (`leg` or `arm`).
        limb: &'static str,
    },
}

fn get<'a>(
    subject: &'a SubjectParameters,
    segment: Segment,
    limb: &'static str,
) -> Result<&'a SegmentParameters, HumanChainError> {
    subject
        .segment(segment)
        .ok_or_else(|| HumanChainError::MissingSegment {
            table: subject.model.clone(),
            segment: segment.name(),
            limb,
        })
}

/// Principal moments (AP, longitudinal, ML) of a hanging segment; a missing transverse moment
/// takes the other one, a missing longitudinal one is 0.
fn hanging_moments(p: &SegmentParameters) -> [f64; 3] {
    // A table with one radius (Dempster) gives it for both transverse axes.
    let ml = p.inertia_ml_kgm2.or(p.inertia_ap_kgm2).unwrap_or(0.0);
    let ap = p.inertia_ap_kgm2.unwrap_or(ml);
    [ap, p.inertia_long_kgm2.unwrap_or(0.0), ml]
}

/// The human part of a segment hanging from its proximal joint at `top` (segment coordinates).
fn hanging_part(label: &str, p: &SegmentParameters, top: Vec3) -> Part {
    Part {
        label: label.into(),
        mass_kg: p.mass_kg,
        com_m: [top.x, top.y - p.com_from_proximal_m, 0.0],
        inertia_com_kgm2: hanging_moments(p),
    }
}

/// A segment of the chain hanging from its proximal joint.
fn hanging_segment(name: &str, p: &SegmentParameters) -> SegmentSpec {
    SegmentSpec::new(name, Vec3::new(0.0, -p.length_m, 0.0)).with_part(hanging_part(
        &format!("human {name}"),
        p,
        Vec3::zeros(),
    ))
}

/// The leg's joints hip (+z), knee (−z), ankle (+z), without armature.
pub fn leg_joints() -> Vec<JointSpec> {
    joints([("hip", 1.0), ("knee", -1.0), ("ankle", 1.0)])
}

fn joints(names: [(&str, f64); 3]) -> Vec<JointSpec> {
    names
        .iter()
        .map(|&(name, axis_sign)| JointSpec {
            name: name.into(),
            axis_sign,
            armature_kgm2: 0.0,
        })
        .collect()
}

/// Whether a table's segment runs upward from its first endpoint (Dempster's trunk GTR → SJC and
/// head C7T1 → ear; de Leva's VERT/SUPR-first segments run downward).
fn caudal_first(p: &SegmentParameters) -> bool {
    ["GTR", "MIDH", "C7T1", "CERV", "L4L5", "T12L1"]
        .iter()
        .any(|e| p.proximal_endpoint.eq_ignore_ascii_case(e))
}

/// A trunk or head part stacked on the hips from `bottom` (height of its lower end) upward.
fn stacked_part(label: &str, p: &SegmentParameters, bottom: f64) -> Part {
    let above_bottom = if caudal_first(p) {
        p.com_from_proximal_m
    } else {
        p.length_m - p.com_from_proximal_m
    };
    Part {
        label: label.into(),
        mass_kg: p.mass_kg,
        com_m: [0.0, bottom + above_bottom, 0.0],
        inertia_com_kgm2: hanging_moments(p),
    }
}

/// Upper body standing on the hips: the trunk (one segment, or de Leva's lower, middle and upper
/// trunk stacked) with the head on top, arms hanging from the top of the trunk (taken as shoulder
/// level). Positions relative to the hip joint centre.
pub fn upper_body_parts(
    subject: &SubjectParameters,
    limb: &'static str,
) -> Result<Vec<Part>, HumanChainError> {
    let trunk_parts: Vec<&SegmentParameters> = match subject.segment(Segment::Trunk) {
        Some(t) => vec![t],
        None => [
            Segment::LowerTrunk,
            Segment::MiddleTrunk,
            Segment::UpperTrunk,
        ]
        .iter()
        .map(|&s| get(subject, s, limb))
        .collect::<Result<_, _>>()?,
    };
    let mut parts = Vec::new();
    let mut top = 0.0;
    for p in trunk_parts {
        parts.push(stacked_part(&format!("human {}", p.segment.name()), p, top));
        top += p.length_m;
    }
    parts.push(stacked_part(
        "human head",
        get(subject, Segment::Head, limb)?,
        top,
    ));
    let mut shoulder = Vec3::new(0.0, top, 0.0);
    for (segment, label) in [
        (Segment::UpperArm, "upper arm"),
        (Segment::Forearm, "forearm"),
        (Segment::Hand, "hand"),
    ] {
        let p = get(subject, segment, limb)?;
        let mut part = hanging_part(&format!("human {label} ×2"), p, shoulder);
        part.mass_kg *= 2.0;
        part.inertia_com_kgm2 = part.inertia_com_kgm2.map(|i| 2.0 * i);
        parts.push(part);
        shoulder.y -= p.length_m;
    }
    Ok(parts)
}

/// The foot along +x from the ankle, for a table whose foot starts at the heel (de Leva) or at
/// the ankle (Dempster, LMAL–MT2: CoM on the line from the ankle to the forefoot at sole level).
fn foot_segment(foot: &SegmentParameters, geometry: FootGeometry) -> SegmentSpec {
    let from_heel = foot.proximal_endpoint.eq_ignore_ascii_case("HEEL");
    let (x, y) = if from_heel {
        (
            foot.com_from_proximal_m - geometry.heel_to_ankle_m,
            -geometry.ankle_height_m,
        )
    } else {
        // Along the ankle → forefoot line, which drops by the ankle height over the length.
        let forward = (foot.length_m.powi(2) - geometry.ankle_height_m.powi(2))
            .max(0.0)
            .sqrt();
        let f = foot.com_fraction_from_proximal;
        (f * forward, -f * geometry.ankle_height_m)
    };
    let [ap, long, ml] = hanging_moments(foot);
    // The foot's long axis is x: (long, AP/"sagittal", ML).
    SegmentSpec::new("foot", Vec3::zeros()).with_part(Part {
        label: "human foot".into(),
        mass_kg: foot.mass_kg,
        com_m: [x, y, 0.0],
        inertia_com_kgm2: [long, ap, ml],
    })
}

/// The leg of `subject` (one side), with the rest of the body as the pelvis's load.
pub fn leg_chain(
    subject: &SubjectParameters,
    foot: Option<FootGeometry>,
) -> Result<SagittalChain, HumanChainError> {
    const LIMB: &str = "leg";
    let thigh = get(subject, Segment::Thigh, LIMB)?;
    let shank = get(subject, Segment::Shank, LIMB)?;
    let foot_p = get(subject, Segment::Foot, LIMB)?;
    let geometry =
        foot.unwrap_or_else(|| FootGeometry::from_stature(subject.stature_m, foot_p.length_m));
    let mut pelvis = SegmentSpec::new("pelvis", Vec3::zeros());
    pelvis.parts = upper_body_parts(subject, LIMB)?;
    // The other leg hangs from its hip (taken at this hip's position in the sagittal plane).
    let mut top = Vec3::zeros();
    for (p, label) in [(thigh, "thigh"), (shank, "shank")] {
        pelvis
            .parts
            .push(hanging_part(&format!("human other {label}"), p, top));
        top.y -= p.length_m;
    }
    let mut other_foot = foot_segment(foot_p, geometry).parts.remove(0);
    other_foot.label = "human other foot".into();
    other_foot.com_m[1] += top.y;
    pelvis.parts.push(other_foot);
    Ok(SagittalChain {
        name: format!("{} {} leg", subject.model, subject.sex),
        segments: vec![
            pelvis,
            hanging_segment("thigh", thigh),
            hanging_segment("shank", shank),
            foot_segment(foot_p, geometry),
        ],
        joints: leg_joints(),
    })
}

/// The arm of `subject` (one side) on a trunk.
pub fn arm_chain(subject: &SubjectParameters) -> Result<SagittalChain, HumanChainError> {
    const LIMB: &str = "arm";
    let upper = get(subject, Segment::UpperArm, LIMB)?;
    let forearm = get(subject, Segment::Forearm, LIMB)?;
    let hand = get(subject, Segment::Hand, LIMB)?;
    let trunk = get(subject, Segment::Trunk, LIMB)?;
    let root = SegmentSpec::new("trunk", Vec3::zeros()).with_part(Part {
        label: "human trunk".into(),
        mass_kg: trunk.mass_kg,
        com_m: [0.0, -trunk.com_from_proximal_m, 0.0],
        inertia_com_kgm2: hanging_moments(trunk),
    });
    Ok(SagittalChain {
        name: format!("{} {} arm", subject.model, subject.sex),
        segments: vec![
            root,
            hanging_segment("upper_arm", upper),
            hanging_segment("forearm", forearm),
            hanging_segment("hand", hand),
        ],
        joints: joints([("shoulder", 1.0), ("elbow", 1.0), ("wrist", 1.0)]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anthropometry::{bundled_table, segment_parameters, BspModel, Sex, SubjectInput};
    use crate::dynamics::gravity_torques;
    use crate::template::ChainRoot;
    use crate::Workspace;

    fn subject(model: BspModel) -> SubjectParameters {
        let input = SubjectInput::new(Sex::Male, 1.80, 80.0);
        segment_parameters(&bundled_table(model, Sex::Male), &input).unwrap()
    }

    #[test]
    fn leg_chain_carries_the_whole_body_mass() {
        for model in [BspModel::DeLeva1996, BspModel::DempsterWinter2009] {
            let chain = leg_chain(&subject(model), None).unwrap();
            assert!(
                (chain.mass_kg() - 80.0).abs() < 1e-9,
                "{model:?}: {}",
                chain.mass_kg()
            );
        }
    }

    #[test]
    fn upper_body_centre_of_mass_height_agrees_between_segmentations_and_tables() {
        use crate::anthropometry::TrunkSegmentation;
        // The load above the hip: CoM height of the upper-body parts (trunk, head, arms).
        let height = |s: &SubjectParameters| {
            let parts = upper_body_parts(s, "leg").unwrap();
            let m: f64 = parts.iter().map(|p| p.mass_kg).sum();
            parts.iter().map(|p| p.mass_kg * p.com_m[1]).sum::<f64>() / m
        };
        let input = SubjectInput::new(Sex::Male, 1.80, 80.0);
        let single =
            segment_parameters(&bundled_table(BspModel::DeLeva1996, Sex::Male), &input).unwrap();
        let three = segment_parameters(
            &bundled_table(BspModel::DeLeva1996, Sex::Male),
            &input
                .clone()
                .with_trunk_segmentation(TrunkSegmentation::ThreePart),
        )
        .unwrap();
        let dempster = subject(BspModel::DempsterWinter2009);
        let (h1, h3, hd) = (height(&single), height(&three), height(&dempster));
        // Upper-body CoM ≈ 0.3 m above the hips for a 1.80 m man; the three readings agree within 3 cm.
        for h in [h1, h3, hd] {
            assert!((0.22..0.38).contains(&h), "{h1} {h3} {hd}");
        }
        assert!(
            (h1 - h3).abs() < 0.03 && (h1 - hd).abs() < 0.03,
            "{h1} {h3} {hd}"
        );
        // Dempster's head (C7T1 → ear, CoM at 1.0) sits above the trunk top, not at it.
        let head = upper_body_parts(&dempster, "leg")
            .unwrap()
            .into_iter()
            .find(|p| p.label == "human head")
            .unwrap();
        let trunk_top = dempster.segment(Segment::Trunk).unwrap().length_m;
        assert!(
            head.com_m[1] > trunk_top + 0.1,
            "{} vs {trunk_top}",
            head.com_m[1]
        );
        assert!(leg_chain(&three, None).is_ok());
    }

    #[test]
    fn horizontal_leg_gravity_torque_equals_moment_of_segment_weights() {
        let s = subject(BspModel::DeLeva1996);
        let chain = leg_chain(&s, None).unwrap();
        let model = chain
            .build(ChainRoot::Proximal, Vec3::new(0.0, -9.81, 0.0))
            .unwrap();
        let mut ws = Workspace::new(&model);
        // Hip flexed 90°, knee straight, ankle at 0 (foot pointing up).
        let tau =
            gravity_torques(&model, &mut ws, &[std::f64::consts::FRAC_PI_2, 0.0, 0.0]).to_vec();
        let thigh = s.segment(Segment::Thigh).unwrap();
        let shank = s.segment(Segment::Shank).unwrap();
        let foot = s.segment(Segment::Foot).unwrap();
        let geometry = FootGeometry::from_stature(1.80, foot.length_m);
        // With the leg horizontal the foot's "down" offset (−ankle height) becomes forward.
        let foot_x = thigh.length_m + shank.length_m + geometry.ankle_height_m;
        let hip = 9.81
            * (thigh.mass_kg * thigh.com_from_proximal_m
                + shank.mass_kg * (thigh.length_m + shank.com_from_proximal_m)
                + foot.mass_kg * foot_x);
        assert!((tau[0] - hip).abs() < 1e-9, "{} vs {hip}", tau[0]);
    }

    #[test]
    fn arm_chain_holds_forearm_and_hand_at_the_elbow() {
        let s = subject(BspModel::DempsterWinter2009);
        let chain = arm_chain(&s).unwrap();
        let model = chain
            .build(ChainRoot::Proximal, Vec3::new(0.0, -9.81, 0.0))
            .unwrap();
        let mut ws = Workspace::new(&model);
        // Upper arm hanging, elbow flexed 90°: forearm horizontal forward.
        let tau =
            gravity_torques(&model, &mut ws, &[0.0, std::f64::consts::FRAC_PI_2, 0.0]).to_vec();
        let forearm = s.segment(Segment::Forearm).unwrap();
        let hand = s.segment(Segment::Hand).unwrap();
        let elbow = 9.81
            * (forearm.mass_kg * forearm.com_from_proximal_m
                + hand.mass_kg * (forearm.length_m + hand.com_from_proximal_m));
        assert!((tau[1] - elbow).abs() < 1e-9, "{} vs {elbow}", tau[1]);
        // Shoulder carries the same moment (upper arm hangs vertically).
        assert!((tau[0] - elbow).abs() < 1e-9);
    }
}
