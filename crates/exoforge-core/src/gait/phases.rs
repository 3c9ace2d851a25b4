//! Joint torques of a sagittal leg (with its exoskeleton) over a gait cycle, by two methods:
//!
//! - **with measured ground reactions** ([`LegDynamics::with_ground_reaction`]): the chain is
//!   rooted at the pelvis on a planar floating base driven by the measured hip-joint trajectory
//!   and trunk angle; the GRF acts on the foot at the centre of pressure. The RNEA then carries
//!   the GRF up the chain exactly as Winter's bottom-up method does (Winter 2009, ch. 5): the
//!   torque at a joint depends only on the segments distal to it and the GRF.
//! - **without a force plate** ([`LegDynamics::support_swing`]), after the support/transfer-phase
//!   model of the hydraulic-exoskeleton paper (Kinematic model of a hydraulic lower-limb
//!   exoskeleton, 2020, eq. 10–12): in *swing* the hip is the base (the pelvis is held at the
//!   origin, turning with the trunk angle) and the leg hangs from it; in *support* the foot is the
//!   base — the chain is reversed, the ankle fixed to the world, and the body above the hip (the
//!   chain's root segment: upper body, exoskeleton parts on the pelvis, payload) is a load carried
//!   at the hip. In double support that load is shared between the legs ([`support_share`]).
//!
//! Both run in [`DynamicsMode::Static`] (gravity only: q̇ = q̈ = 0, and no GRF inertia terms) or
//! [`DynamicsMode::Dynamic`]. Outputs are hip flexion, knee flexion and ankle dorsiflexion torques
//! (N·m), the generalised forces conjugate to those angles: the torque that the muscles (or the
//! exoskeleton) apply across the joint to the distal segment, positive in the flexion /
//! dorsiflexion direction.

use crate::dynamics::{rnea, ExternalForce};
use crate::model::{BodyId, Model};
use crate::motion::{Motion, Side};
use crate::spatial::Vec3;
use crate::template::{ChainRoot, SagittalChain, TemplateError};
use crate::Workspace;
use serde::Serialize;

/// Static (gravity only) or dynamic (full inverse dynamics) evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DynamicsMode {
    /// Gravity only: velocities and accelerations taken as zero.
    Static,
    /// Full inverse dynamics with the given velocities and accelerations.
    Dynamic,
}

/// Position, velocity and acceleration of one coordinate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coordinate {
    /// Position (rad or m).
    pub q: f64,
    /// Velocity (rad/s or m/s).
    pub qd: f64,
    /// Acceleration (rad/s² or m/s²).
    pub qdd: f64,
}

/// One sample of a sagittal leg motion. Angles in rad (hip flexion, knee flexion, ankle
/// dorsiflexion; `trunk` = rotation of the pelvis/trunk from upright about +z, counter-clockwise
/// seen from the right, so a forward lean is negative), hip-joint position in m (x anterior,
/// y up), all with their first and second time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegState {
    /// Hip flexion (rad).
    pub hip: Coordinate,
    /// Knee flexion (rad).
    pub knee: Coordinate,
    /// Ankle dorsiflexion (rad).
    pub ankle: Coordinate,
    /// Pelvis/trunk rotation from upright about +z (rad; forward lean negative).
    pub trunk: Coordinate,
    /// Hip-joint centre, anterior (m).
    pub hip_x: Coordinate,
    /// Hip-joint centre, up (m).
    pub hip_y: Coordinate,
}

/// Ground reaction on the foot: force (N), centre of pressure (m, world), free moment (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroundReaction {
    /// Force on the foot, (x anterior, y up) (N).
    pub force_n: [f64; 2],
    /// Centre of pressure, world (x, y) (m).
    pub cop_m: [f64; 2],
    /// Free moment about the z axis (N·m).
    pub free_moment_nm: f64,
}

/// Hip flexion, knee flexion and ankle dorsiflexion torques (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LegTorques {
    /// Hip torque (N·m), flexion positive.
    pub hip_nm: f64,
    /// Knee torque (N·m), flexion positive.
    pub knee_nm: f64,
    /// Ankle torque (N·m), dorsiflexion positive.
    pub ankle_nm: f64,
}

/// Gait events of the leg as fractions of the cycle in [0, 1): heel strike and toe off.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GaitEvents {
    /// Heel strike, fraction of the cycle.
    pub heel_strike: f64,
    /// Toe off, fraction of the cycle.
    pub toe_off: f64,
}

/// The leg of one side out of a [`Motion`] whose derivatives are filled
/// ([`crate::motion::fill_derivatives`]): `hip_flexion_*`, `knee_flexion_*`,
/// `ankle_dorsiflexion_*` are required. The root segment (pelvis with the upper body) is the one
/// the hip angle is measured from: `pelvis_tilt` (anterior tilt +) when the motion has it — as
/// OpenSim and Plug-in Gait hip angles are pelvis-relative — else `trunk_flexion` (forward lean
/// +; Winter's hip angle is relative to his HAT line); either turns the root by its negative
/// about +z. The hip-joint centre `hip_x_*`, `hip_y_*` defaults to the origin.
pub fn leg_states(motion: &Motion, side: Side) -> Result<Vec<LegState>, String> {
    let sided = |stem: &str| format!("{stem}{}", side.suffix());
    let channel = |name: &str, required: bool| -> Result<Option<String>, String> {
        match (
            motion.angles_rad.contains_key(name) || motion.positions_m.contains_key(name),
            required,
        ) {
            (true, _) => Ok(Some(name.to_string())),
            (false, false) => Ok(None),
            (false, true) => Err(format!(
                "motion '{}' has no channel '{name}' (it has: {})",
                motion.name,
                motion
                    .angles_rad
                    .keys()
                    .chain(motion.positions_m.keys())
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        }
    };
    let (hip, knee, ankle) = (
        channel(&sided("hip_flexion"), true)?,
        channel(&sided("knee_flexion"), true)?,
        channel(&sided("ankle_dorsiflexion"), true)?,
    );
    let trunk = match channel("pelvis_tilt", false)? {
        Some(pelvis) => Some(pelvis),
        None => channel("trunk_flexion", false)?,
    };
    let (hip_x, hip_y) = (
        channel(&sided("hip_x"), false)?,
        channel(&sided("hip_y"), false)?,
    );
    let at = |name: &Option<String>, i: usize, sign: f64| -> Result<Coordinate, String> {
        let Some(name) = name else {
            return Ok(Coordinate::default());
        };
        let [q, qd, qdd] = motion.coordinate(name, i).ok_or_else(|| {
            format!(
                "motion '{}': channel '{name}' has no derivatives",
                motion.name
            )
        })?;
        Ok(Coordinate {
            q: sign * q,
            qd: sign * qd,
            qdd: sign * qdd,
        })
    };
    (0..motion.len())
        .map(|i| {
            Ok(LegState {
                hip: at(&hip, i, 1.0)?,
                knee: at(&knee, i, 1.0)?,
                ankle: at(&ankle, i, 1.0)?,
                trunk: at(&trunk, i, -1.0)?,
                hip_x: at(&hip_x, i, 1.0)?,
                hip_y: at(&hip_y, i, 1.0)?,
            })
        })
        .collect()
}

/// The sagittal ground reaction on one foot per sample (`None` without contact: vertical force
/// ≤ 0), if the motion has that foot's track. The lab's x forward, y up are the model's x, y.
pub fn ground_reactions(motion: &Motion, side: Side) -> Option<Vec<Option<GroundReaction>>> {
    let g = motion.ground(side)?;
    Some(
        (0..motion.len())
            .map(|i| {
                (g.force_n[i][1] > 0.0).then(|| GroundReaction {
                    force_n: [g.force_n[i][0], g.force_n[i][1]],
                    cop_m: [g.cop_m[i][0], g.cop_m[i][1]],
                    // The free moment acts about the vertical: no sagittal-plane component.
                    free_moment_nm: 0.0,
                })
            })
            .collect(),
    )
}

/// Share of the body above the hip carried by this leg at `cycle` (fraction of the gait cycle
/// in [0, 1)), or `None` in swing.
///
/// Rule (symmetric gait; the other leg's events are this leg's shifted by half a cycle): stance
/// lasts from heel strike to toe off; the two double-support intervals each last
/// d = stance − ½ (fractions of the cycle). Right after heel strike the share rises linearly from
/// 0 to 1 over d (load acceptance, as the other leg unloads); in single support it is 1; from the
/// other leg's heel strike (heel strike + ½) it falls linearly to 0 at toe off. A stance of ½ or
/// less (running) has no double support: the share is 1 throughout stance.
pub fn support_share(cycle: f64, events: GaitEvents) -> Option<f64> {
    let wrap = |x: f64| x.rem_euclid(1.0);
    let stance = wrap(events.toe_off - events.heel_strike);
    let since_strike = wrap(cycle - events.heel_strike);
    if since_strike >= stance {
        return None;
    }
    let double = stance - 0.5;
    if double <= 0.0 {
        return Some(1.0);
    }
    let share = if since_strike < double {
        since_strike / double
    } else if since_strike > 0.5 {
        (stance - since_strike) / double
    } else {
        1.0
    };
    Some(share.clamp(0.0, 1.0))
}

/// Models and buffers for both methods, built once for one subject + exoskeleton.
#[derive(Clone, Debug)]
pub struct LegDynamics {
    /// Pelvis on a planar floating base: base_x, base_y, base_rz, hip, knee, ankle.
    floating: Model,
    floating_ws: Workspace,
    foot: BodyId,
    /// Reversed chain with the foot as base (base_rz, ankle, knee, hip), with and without the
    /// load above the hip.
    support_loaded: Model,
    support_unloaded: Model,
    support_ws: Workspace,
    q: [f64; 6],
    qd: [f64; 6],
    qdd: [f64; 6],
}

/// Names the three leg joints must have in the chain, proximal to distal.
pub const LEG_JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

/// Errors building [`LegDynamics`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LegDynamicsError {
    /// The chain's joints are not hip, knee, ankle or its last segment is not `foot`; holds the
    /// joints found.
    #[error("the leg chain must have joints named hip, knee, ankle (proximal to distal) and a segment named foot; found joints {0}")]
    NotALeg(String),
    /// The chain could not be built into a model.
    #[error(transparent)]
    Template(#[from] TemplateError),
}

impl LegDynamics {
    /// Builds the floating and support models of `chain` under `gravity_mps2` (world frame, m/s²).
    pub fn new(chain: &SagittalChain, gravity_mps2: Vec3) -> Result<Self, LegDynamicsError> {
        let names: Vec<&str> = chain.joints.iter().map(|j| j.name.as_str()).collect();
        let is_leg = names == LEG_JOINTS && chain.segments.last().is_some_and(|s| s.name == "foot");
        if !is_leg {
            return Err(LegDynamicsError::NotALeg(names.join(", ")));
        }
        let floating = chain.build(ChainRoot::PlanarFloating, gravity_mps2)?;
        let support_loaded = chain.build(ChainRoot::Distal, gravity_mps2)?;
        let mut unloaded_chain = chain.clone();
        unloaded_chain.segments[0].parts.clear();
        let support_unloaded = unloaded_chain.build(ChainRoot::Distal, gravity_mps2)?;
        let foot = floating.body_index("foot").expect("checked above");
        Ok(Self {
            floating_ws: Workspace::new(&floating),
            support_ws: Workspace::new(&support_loaded),
            floating,
            foot,
            support_loaded,
            support_unloaded,
            q: [0.0; 6],
            qd: [0.0; 6],
            qdd: [0.0; 6],
        })
    }

    fn load(&mut self, coords: &[Coordinate], mode: DynamicsMode) {
        for (k, c) in coords.iter().enumerate() {
            self.q[k] = c.q;
            let dynamic = mode == DynamicsMode::Dynamic;
            self.qd[k] = if dynamic { c.qd } else { 0.0 };
            self.qdd[k] = if dynamic { c.qdd } else { 0.0 };
        }
    }

    /// Method (a): pelvis driven by the hip trajectory and trunk angle, GRF (if any, i.e. in
    /// stance) on the foot at the CoP.
    pub fn with_ground_reaction(
        &mut self,
        state: &LegState,
        ground: Option<&GroundReaction>,
        mode: DynamicsMode,
    ) -> LegTorques {
        self.load(
            &[
                state.hip_x,
                state.hip_y,
                state.trunk,
                state.hip,
                state.knee,
                state.ankle,
            ],
            mode,
        );
        let external = ground.map(|g| ExternalForce {
            body: self.foot,
            point_m: Vec3::new(g.cop_m[0], g.cop_m[1], 0.0),
            force_n: Vec3::new(g.force_n[0], g.force_n[1], 0.0),
            moment_nm: Vec3::new(0.0, 0.0, g.free_moment_nm),
        });
        let tau = rnea(
            &self.floating,
            &mut self.floating_ws,
            &self.q,
            &self.qd,
            &self.qdd,
            external.as_slice(),
        );
        LegTorques {
            hip_nm: tau[3],
            knee_nm: tau[4],
            ankle_nm: tau[5],
        }
    }

    /// Method (b): `share` = `None` in swing (hip as base, fixed at the origin, turning with the
    /// trunk), or the share of the load above the hip carried in support (foot as base).
    pub fn support_swing(
        &mut self,
        state: &LegState,
        share: Option<f64>,
        mode: DynamicsMode,
    ) -> LegTorques {
        let Some(share) = share else {
            let fixed = Coordinate::default();
            return self.with_ground_reaction(
                &LegState {
                    hip_x: fixed,
                    hip_y: fixed,
                    ..*state
                },
                None,
                mode,
            );
        };
        // Foot pitch = trunk + hip − knee + ankle (every rotation about ±z adds up).
        let foot = Coordinate {
            q: state.trunk.q + state.hip.q - state.knee.q + state.ankle.q,
            qd: state.trunk.qd + state.hip.qd - state.knee.qd + state.ankle.qd,
            qdd: state.trunk.qdd + state.hip.qdd - state.knee.qdd + state.ankle.qdd,
        };
        self.load(&[foot, state.ankle, state.knee, state.hip], mode);
        let n = 4;
        let (q, qd, qdd) = (&self.q[..n], &self.qd[..n], &self.qdd[..n]);
        let mut unloaded = [0.0; 4];
        unloaded.copy_from_slice(rnea(
            &self.support_unloaded,
            &mut self.support_ws,
            q,
            qd,
            qdd,
            &[],
        ));
        let loaded = rnea(&self.support_loaded, &mut self.support_ws, q, qd, qdd, &[]);
        // RNEA is linear in the inertias: τ(share) = τ₀ + share·(τ₁ − τ₀).
        let tau = |k: usize| unloaded[k] + share * (loaded[k] - unloaded[k]);
        LegTorques {
            ankle_nm: tau(1),
            knee_nm: tau(2),
            hip_nm: tau(3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn support_share_ramps_in_double_support() {
        // Walking: heel strike 0, toe off 0.6 → double support 0.1 after strike and before toe off.
        let ev = GaitEvents {
            heel_strike: 0.0,
            toe_off: 0.6,
        };
        assert_eq!(support_share(0.0, ev), Some(0.0));
        assert!((support_share(0.05, ev).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(support_share(0.3, ev), Some(1.0));
        assert!((support_share(0.55, ev).unwrap() - 0.5).abs() < 1e-12);
        assert_eq!(support_share(0.7, ev), None);
        // Events that wrap around the end of the cycle (cycle starting at toe off).
        let ev = GaitEvents {
            heel_strike: 0.4,
            toe_off: 0.0,
        };
        assert_eq!(support_share(0.2, ev), None);
        assert_eq!(support_share(0.75, ev), Some(1.0));
        // Running: stance 0.35 < ½, no double support.
        let ev = GaitEvents {
            heel_strike: 0.0,
            toe_off: 0.35,
        };
        assert_eq!(support_share(0.01, ev), Some(1.0));
    }
}
