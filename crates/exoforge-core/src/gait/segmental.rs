//! Winter's bottom-up, segment-by-segment planar Newton–Euler procedure ("inverse dynamics from
//! measured kinematics"): starting at the most distal segment (the foot, loaded by the ground
//! reaction at the centre of pressure), each segment's free-body diagram gives the reaction force
//! and moment at its proximal joint; their negatives load the next segment up (leg, thigh, …).
//!
//! Source: D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed. (Wiley, 2009),
//! ch. 5 "Kinetics: forces and moments of force", the basic link-segment equations of the
//! free-body diagram, applied in the book to its Appendix A walking trial (Table A.5).
//!
//! # Conventions
//!
//! Sagittal plane, x forward (direction of progression), y up, rotations and moments
//! counter-clockwise positive about +z (for progression in +x: viewed from the subject's right).
//! Every force and moment returned is the one **acting on** the segment at its proximal joint,
//! exerted by the next proximal segment: Winter's Table A.5 convention (e.g. the thigh's
//! `thigh_hip_moment_Nm` is the moment of the pelvis on the thigh at the hip). The same joint
//! seen from the proximal segment carries the opposite force and moment (Newton's third law).
//!
//! # Joint torques in Exoforge's convention
//!
//! Exoforge's joint angles are positive in flexion / dorsiflexion and a joint torque is the
//! generalised force conjugate to its angle (power = τ·q̇). For progression in +x with the right
//! side towards the viewer (CCW positive as above):
//!
//! - hip flexion moves the knee forward: the thigh turns CCW, so hip flexion torque =
//!   +(moment on the thigh at the hip);
//! - knee flexion moves the ankle backward relative to the thigh: the shank turns clockwise, so
//!   knee flexion torque = −(moment on the leg at the knee);
//! - dorsiflexion lifts the toes: the foot turns CCW, so ankle dorsiflexion torque =
//!   +(moment on the foot at the ankle).
//!
//! [`winter_to_exoforge_torques`] applies these signs. On Winter's data they give the expected
//! picture: a plantarflexor (negative dorsiflexion) torque of about −1.6 N·m/kg at push-off, a
//! knee extensor (negative flexion) torque in early stance, a hip extensor torque at heel contact
//! and a hip flexor torque in pre-swing; and τ·q̇ reproduces Winter's joint powers (Table A.7).

use nalgebra::Vector2;
use thiserror::Error;

/// Standard gravity (m/s²) that reproduces Winter's Table A.5 best. With the A.5 segment masses
/// (0.014 / 0.047 / 0.100 × 56.7 kg), g = 9.81 m/s² brings the RMS error of the hip's vertical
/// reaction force on the thigh to 0.04 N (the 0.1 N print rounding), against 0.09 N for
/// g = 9.8 m/s²; the moments are insensitive to the difference.
pub const WINTER_GRAVITY_MPS2: f64 = 9.81;

/// Inertial parameters of one planar segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarSegment {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Moment of inertia about the segment's centre of mass, about the z axis (kg·m²).
    pub inertia_com_kgm2: f64,
}

impl PlanarSegment {
    /// A segment of mass `mass_kg` and length `length_m` whose radius of gyration about its
    /// centre of mass is `radius_of_gyration_fraction` × length (Winter 2009 Table 4.1, after
    /// Dempster: foot 0.475, leg 0.302, thigh 0.323): I = m (ρ L)².
    pub fn from_radius_of_gyration(
        mass_kg: f64,
        length_m: f64,
        radius_of_gyration_fraction: f64,
    ) -> Self {
        let k = radius_of_gyration_fraction * length_m;
        Self {
            mass_kg,
            inertia_com_kgm2: mass_kg * k * k,
        }
    }
}

/// One segment's kinematics at one instant (world frame, SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentKinematics {
    /// Centre-of-mass position (m).
    pub com_m: Vector2<f64>,
    /// Centre-of-mass linear acceleration (m/s²).
    pub com_acc_mps2: Vector2<f64>,
    /// Angular acceleration, counter-clockwise positive (rad/s²).
    pub alpha_radps2: f64,
    /// Distal joint centre (m), where the next distal segment's reaction acts. Not used for the
    /// most distal segment, whose distal load is the [`ExternalLoad`] at its own point.
    pub distal_joint_m: Vector2<f64>,
    /// Proximal joint centre (m), where the computed reaction acts.
    pub proximal_joint_m: Vector2<f64>,
}

/// The external load on the most distal segment: a force at a point plus a free moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalLoad {
    /// Force acting on the segment (N), e.g. the ground reaction force.
    pub force_n: Vector2<f64>,
    /// Its point of application (m), e.g. the centre of pressure.
    pub point_m: Vector2<f64>,
    /// Free moment about z, counter-clockwise positive (N·m); zero in Winter's data.
    pub free_moment_nm: f64,
}

impl ExternalLoad {
    /// No external load (swing phase).
    pub const NONE: Self = Self {
        force_n: Vector2::new(0.0, 0.0),
        point_m: Vector2::new(0.0, 0.0),
        free_moment_nm: 0.0,
    };

    /// A ground reaction `force_n` at the centre of pressure (`cop_x_m`, `floor_y_m`), without
    /// free moment. Winter's CoP lies on the floor, y = 0.
    pub fn ground(force_n: Vector2<f64>, cop_x_m: f64, floor_y_m: f64) -> Self {
        Self {
            force_n,
            point_m: Vector2::new(cop_x_m, floor_y_m),
            free_moment_nm: 0.0,
        }
    }
}

/// The reaction at a segment's proximal joint, acting on the segment (Winter's Table A.5
/// convention): force (N) and moment about z, counter-clockwise positive (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointReaction {
    /// Force on the segment at the joint (N).
    pub force_n: Vector2<f64>,
    /// Moment about z on the segment, counter-clockwise positive (N·m).
    pub moment_nm: f64,
}

/// Errors of [`bottom_up_newton_euler`].
#[derive(Debug, Error, PartialEq)]
pub enum SegmentalError {
    /// An input slice whose length differs from the number of segments.
    #[error("{what} has {found} entries, expected one per segment ({expected})")]
    LengthMismatch {
        /// Name of the input.
        what: &'static str,
        /// Number of segments.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// A segment mass or inertia that is negative or not finite.
    #[error("segment {index}: {quantity} = {} is not a finite non-negative number", crate::number::compact(*value))]
    BadSegment {
        /// Index of the segment.
        index: usize,
        /// `mass_kg` or `inertia_com_kgm2`.
        quantity: &'static str,
        /// The value found.
        value: f64,
    },
    /// A non-finite gravity; holds it (m/s²).
    #[error("gravity = {0} m/s² is not finite")]
    BadGravity(f64),
}

/// 2-D cross product r × F = r_x F_y − r_y F_x (the z component).
fn cross(r: Vector2<f64>, f: Vector2<f64>) -> f64 {
    r.x * f.y - r.y * f.x
}

/// Winter's bottom-up procedure for one instant: writes into `out[i]` the reaction at the
/// proximal joint of segment `i`, acting on segment `i`.
///
/// `segments` and `kinematics` are ordered from distal (index 0, e.g. the foot) to proximal
/// (e.g. the thigh); `out` has one entry per segment. Segment 0 is loaded at its distal end by
/// `external` (the ground reaction at the CoP); segment i > 0 by the opposite of segment i − 1's
/// proximal reaction, applied at its own `distal_joint_m`. Gravity acts along −y with magnitude
/// `gravity_mps2` (Winter's A.5 is reproduced best by [`WINTER_GRAVITY_MPS2`]).
///
/// Per segment, with R_d, M_d the distal force and moment acting on it (Winter 2009, ch. 5,
/// link-segment equations of the free-body diagram):
///
/// - R_px = m a_x − R_dx
/// - R_py = m a_y + m g − R_dy
/// - M_p = I α − M_d − (r_p × R_p) − (r_d × R_d), where r_p, r_d run from the centre of mass to
///   the proximal and distal points of application and r × F = r_x F_y − r_y F_x.
///
/// Allocation-free; the cost is a few flops per segment. Non-finite kinematics propagate as NaN.
pub fn bottom_up_newton_euler(
    segments: &[PlanarSegment],
    kinematics: &[SegmentKinematics],
    external: &ExternalLoad,
    gravity_mps2: f64,
    out: &mut [JointReaction],
) -> Result<(), SegmentalError> {
    let n = segments.len();
    for (what, found) in [("kinematics", kinematics.len()), ("out", out.len())] {
        if found != n {
            return Err(SegmentalError::LengthMismatch {
                what,
                expected: n,
                found,
            });
        }
    }
    if !gravity_mps2.is_finite() {
        return Err(SegmentalError::BadGravity(gravity_mps2));
    }
    for (index, s) in segments.iter().enumerate() {
        for (quantity, value) in [
            ("mass_kg", s.mass_kg),
            ("inertia_com_kgm2", s.inertia_com_kgm2),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SegmentalError::BadSegment {
                    index,
                    quantity,
                    value,
                });
            }
        }
    }

    // Load at the distal end of the current segment, acting on it.
    let mut distal_force = external.force_n;
    let mut distal_moment = external.free_moment_nm;
    let mut distal_point = external.point_m;
    for (i, ((seg, kin), slot)) in segments.iter().zip(kinematics).zip(out).enumerate() {
        if i > 0 {
            distal_point = kin.distal_joint_m;
        }
        let m = seg.mass_kg;
        let force = Vector2::new(
            m * kin.com_acc_mps2.x - distal_force.x,
            m * kin.com_acc_mps2.y + m * gravity_mps2 - distal_force.y,
        );
        let r_p = kin.proximal_joint_m - kin.com_m;
        let r_d = distal_point - kin.com_m;
        let moment = seg.inertia_com_kgm2 * kin.alpha_radps2
            - distal_moment
            - cross(r_p, force)
            - cross(r_d, distal_force);
        *slot = JointReaction {
            force_n: force,
            moment_nm: moment,
        };
        distal_force = -force;
        distal_moment = -moment;
    }
    Ok(())
}

/// Sagittal joint torques in Exoforge's convention (conjugate to angles positive in flexion /
/// dorsiflexion), N·m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SagittalJointTorques {
    /// Ankle torque (N·m), dorsiflexion positive.
    pub ankle_dorsiflexion_nm: f64,
    /// Knee torque (N·m), flexion positive.
    pub knee_flexion_nm: f64,
    /// Hip torque (N·m), flexion positive.
    pub hip_flexion_nm: f64,
}

/// Converts Winter's moments (Table A.5: acting on the named segment at its proximal joint,
/// counter-clockwise positive, progression in +x viewed from the right) into Exoforge's joint
/// torques: dorsiflexion = +`foot_ankle_moment_nm`, knee flexion = −`leg_knee_moment_nm`, hip
/// flexion = +`thigh_hip_moment_nm` (see the module documentation for the reasoning). For
/// progression in −x (or a left limb viewed from its own side in a mirrored frame) every sign
/// flips.
pub fn winter_to_exoforge_torques(
    foot_ankle_moment_nm: f64,
    leg_knee_moment_nm: f64,
    thigh_hip_moment_nm: f64,
) -> SagittalJointTorques {
    SagittalJointTorques {
        ankle_dorsiflexion_nm: foot_ankle_moment_nm,
        knee_flexion_nm: -leg_knee_moment_nm,
        hip_flexion_nm: thigh_hip_moment_nm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vector2<f64> {
        Vector2::new(x, y)
    }

    /// A hanging, motionless two-segment chain: the proximal force carries the weight below,
    /// the moments vanish when every CoM lies under its joint.
    #[test]
    fn segmental_static_vertical_chain_carries_weight() {
        let segs = [
            PlanarSegment {
                mass_kg: 1.0,
                inertia_com_kgm2: 0.1,
            },
            PlanarSegment {
                mass_kg: 3.0,
                inertia_com_kgm2: 0.2,
            },
        ];
        let kin = [
            SegmentKinematics {
                com_m: v(0.0, 0.5),
                com_acc_mps2: v(0.0, 0.0),
                alpha_radps2: 0.0,
                distal_joint_m: v(0.0, 0.0),
                proximal_joint_m: v(0.0, 1.0),
            },
            SegmentKinematics {
                com_m: v(0.0, 1.5),
                com_acc_mps2: v(0.0, 0.0),
                alpha_radps2: 0.0,
                distal_joint_m: v(0.0, 1.0),
                proximal_joint_m: v(0.0, 2.0),
            },
        ];
        let mut out = [JointReaction::default(); 2];
        bottom_up_newton_euler(&segs, &kin, &ExternalLoad::NONE, 10.0, &mut out).unwrap();
        assert!((out[0].force_n - v(0.0, 10.0)).norm() < 1e-12);
        assert!((out[1].force_n - v(0.0, 40.0)).norm() < 1e-12);
        assert!(out[0].moment_nm.abs() < 1e-12 && out[1].moment_nm.abs() < 1e-12);
    }

    /// A horizontal massless lever loaded at its tip: M = F·L, CCW for an upward tip force.
    #[test]
    fn segmental_cantilever_moment() {
        let segs = [PlanarSegment {
            mass_kg: 0.0,
            inertia_com_kgm2: 0.0,
        }];
        let kin = [SegmentKinematics {
            com_m: v(0.3, 0.0),
            com_acc_mps2: v(0.0, 0.0),
            alpha_radps2: 0.0,
            distal_joint_m: v(0.5, 0.0),
            proximal_joint_m: v(0.0, 0.0),
        }];
        let load = ExternalLoad::ground(v(0.0, 100.0), 0.5, 0.0);
        let mut out = [JointReaction::default()];
        bottom_up_newton_euler(&segs, &kin, &load, 9.81, &mut out).unwrap();
        assert!((out[0].force_n - v(0.0, -100.0)).norm() < 1e-12);
        // The joint must supply a clockwise moment to balance the CCW moment of the tip force.
        assert!((out[0].moment_nm + 50.0).abs() < 1e-12);
    }

    /// Rigid body in free flight: Newton–Euler must be satisfied about any point, so an
    /// unloaded, unconstrained body with a = −g and α = 0 needs no joint reaction.
    #[test]
    fn segmental_free_fall_needs_no_reaction() {
        let segs = [PlanarSegment::from_radius_of_gyration(2.0, 0.4, 0.3)];
        let kin = [SegmentKinematics {
            com_m: v(0.1, 0.7),
            com_acc_mps2: v(0.0, -9.81),
            alpha_radps2: 0.0,
            distal_joint_m: v(0.0, 0.5),
            proximal_joint_m: v(0.2, 0.9),
        }];
        let mut out = [JointReaction::default()];
        bottom_up_newton_euler(&segs, &kin, &ExternalLoad::NONE, 9.81, &mut out).unwrap();
        assert!(out[0].force_n.norm() < 1e-12 && out[0].moment_nm.abs() < 1e-12);
    }

    #[test]
    fn segmental_rejects_bad_input() {
        let seg = PlanarSegment {
            mass_kg: -1.0,
            inertia_com_kgm2: 0.0,
        };
        let kin = SegmentKinematics {
            com_m: v(0.0, 0.0),
            com_acc_mps2: v(0.0, 0.0),
            alpha_radps2: 0.0,
            distal_joint_m: v(0.0, 0.0),
            proximal_joint_m: v(0.0, 0.0),
        };
        let mut out = [JointReaction::default(); 2];
        assert!(matches!(
            bottom_up_newton_euler(&[seg], &[kin], &ExternalLoad::NONE, 9.81, &mut out),
            Err(SegmentalError::LengthMismatch { what: "out", .. })
        ));
        assert!(matches!(
            bottom_up_newton_euler(&[seg], &[kin], &ExternalLoad::NONE, 9.81, &mut out[..1]),
            Err(SegmentalError::BadSegment { index: 0, .. })
        ));
    }

    #[test]
    fn segmental_winter_sign_conversion() {
        let t = winter_to_exoforge_torques(-80.0, 30.0, 20.0);
        assert_eq!(t.ankle_dorsiflexion_nm, -80.0);
        assert_eq!(t.knee_flexion_nm, -30.0);
        assert_eq!(t.hip_flexion_nm, 20.0);
    }
}
