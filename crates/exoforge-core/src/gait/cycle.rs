//! One stride of a leg, prepared once, and the joint torques of any person over it.
//!
//! A [`Cycle`] holds the leg states of the stride, the duration each sample stands for, the
//! support share of the support/swing model and, for a recorded trial, the measured ground
//! reaction on this leg's foot ([`TrialGround`]). [`Cycle::torques_into`] evaluates a leg chain
//! (any person, with or without an exoskeleton) over it; every command and the population batch
//! go through it, so the same inputs give the same torques everywhere.
//!
//! # Carrying a trial's ground reaction over to another person or a worn exoskeleton
//! Over a periodic stride the whole-body centre of mass returns to its vertical state, so the
//! stride-mean vertical ground reaction of both feet equals the weight carried:
//! (1/T)∫(F_y,right + F_y,left) dt = m_carried·g (Newton's second law integrated over T). The trial's
//! reaction supports `supported_mass_kg` = F̄_y/g (its subject's mass up to measurement error,
//! 0.958 × 56.7 kg for Winter's stride). For a person of body mass M wearing an exoskeleton of
//! worn mass m, forces and the free moment are scaled by k = (M + m)/supported_mass_kg so that
//! the identity holds for the person studied; positions (hip trajectory, centre of pressure) by
//! geometric similarity, s = leg length / trial leg length (thigh + shank); timing unchanged
//! (the trial's cadence). For the trial's own subject without an exoskeleton k corrects the
//! measured mean to the subject's weight.

use super::phases::{
    support_share, Coordinate, DynamicsMode, GaitEvents, GroundReaction, LegDynamics, LegState,
};
use crate::model::STANDARD_GRAVITY_MPS2;
use crate::template::SagittalChain;

/// Thigh + shank length of a leg chain (m): the distances to its knee and ankle.
pub fn leg_length_m(chain: &SagittalChain) -> f64 {
    chain
        .segments
        .iter()
        .skip(1)
        .take(2)
        .map(|s| s.distal_joint_m.norm())
        .sum()
}

/// The trial's measured ground reaction on this leg's foot over the stride, and what it
/// carries.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialGround {
    /// One per sample; `None` in swing.
    pub reactions: Vec<Option<GroundReaction>>,
    /// Mass whose weight the stride-mean vertical reaction of both feet carries (kg): F̄_y/g.
    pub supported_mass_kg: f64,
    /// Thigh + shank of the trial's subject (m).
    pub trial_leg_length_m: f64,
}

impl TrialGround {
    /// The mass the stride's vertical forces carry (kg): the time-weighted mean of the summed
    /// vertical force of every foot given, ÷ g. `vertical_n[f][i]` is foot `f`'s force at sample
    /// `i`, `weight_s[i]` the duration sample `i` stands for. With one foot the other is taken as
    /// the same force half a stride later, whose stride mean is the same: the sum is doubled.
    pub fn supported_mass_kg(vertical_n: &[&[f64]], weight_s: &[f64]) -> f64 {
        let total_s: f64 = weight_s.iter().sum();
        let feet_factor = if vertical_n.len() == 1 { 2.0 } else { 1.0 };
        let impulse: f64 = vertical_n
            .iter()
            .map(|f| f.iter().zip(weight_s).map(|(fy, w)| fy * w).sum::<f64>())
            .sum();
        feet_factor * impulse / total_s / STANDARD_GRAVITY_MPS2
    }

    /// The scaling to a person who, with the worn exoskeleton, weighs `carried_mass_kg` and has
    /// a leg of `leg_length_m` (thigh + shank).
    pub fn scaling(&self, carried_mass_kg: f64, leg_length_m: f64) -> GroundScaling {
        GroundScaling {
            force_factor: carried_mass_kg / self.supported_mass_kg,
            length_factor: leg_length_m / self.trial_leg_length_m,
        }
    }
}

/// Scale factors from the trial's ground reaction to the person studied (module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GroundScaling {
    /// k on forces (and, × s, on the free moment).
    pub force_factor: f64,
    /// s on lab positions: hip trajectory and centre of pressure.
    pub length_factor: f64,
}

impl GroundScaling {
    /// No scaling.
    pub const IDENTITY: GroundScaling = GroundScaling {
        force_factor: 1.0,
        length_factor: 1.0,
    };

    fn state(&self, state: &LegState) -> LegState {
        let s = self.length_factor;
        let scale = |c: Coordinate| Coordinate {
            q: c.q * s,
            qd: c.qd * s,
            qdd: c.qdd * s,
        };
        LegState {
            hip_x: scale(state.hip_x),
            hip_y: scale(state.hip_y),
            ..*state
        }
    }

    fn reaction(&self, r: &GroundReaction) -> GroundReaction {
        let (k, s) = (self.force_factor, self.length_factor);
        GroundReaction {
            force_n: r.force_n.map(|x| x * k),
            cop_m: r.cop_m.map(|x| x * s),
            free_moment_nm: r.free_moment_nm * k * s,
        }
    }
}

/// One stride every person performs: leg states, support share per sample (support/swing
/// model), the duration each sample stands for, and optionally the trial's measured ground
/// reactions.
#[derive(Clone, Debug)]
pub struct Cycle {
    /// Name of the motion the stride comes from.
    pub name: String,
    /// Leg states, one per sample.
    pub states: Vec<LegState>,
    /// Share of the load above the hip carried by this leg per sample, `None` in swing
    /// ([`support_share`]).
    pub shares: Vec<Option<f64>>,
    /// Duration each sample stands for (s).
    pub weight_s: Vec<f64>,
    /// Static or dynamic evaluation.
    pub mode: DynamicsMode,
    /// The trial's measured ground reaction on this leg's foot, if used.
    pub ground: Option<TrialGround>,
}

impl Cycle {
    /// From leg states at `time_s` (increasing), the stride duration `period_s` (the last sample
    /// stands for `period_s − (t_last − t_first)`; `None`: for the step before it) and gait events
    /// (fractions of the stride from its first sample).
    pub fn new(
        name: &str,
        states: Vec<LegState>,
        time_s: &[f64],
        period_s: Option<f64>,
        events: GaitEvents,
        mode: DynamicsMode,
    ) -> Result<Self, String> {
        let n = time_s.len();
        if n < 2 || states.len() != n {
            return Err(format!(
                "motion '{name}': needs ≥ 2 samples with a leg state each ({n} times, {} states)",
                states.len()
            ));
        }
        let t0 = time_s[0];
        let last_step = time_s[n - 1] - time_s[n - 2];
        let span = period_s.unwrap_or(time_s[n - 1] - t0 + last_step);
        let mut weight_s: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
        weight_s.push(match period_s {
            Some(p) => p - (time_s[n - 1] - t0),
            None => last_step,
        });
        if weight_s.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
            return Err(format!(
                "motion '{name}': times must increase (and the period exceed their span)"
            ));
        }
        let shares = time_s
            .iter()
            .map(|t| support_share(((t - t0) / span).rem_euclid(1.0), events))
            .collect();
        Ok(Cycle {
            name: name.to_string(),
            states,
            shares,
            weight_s,
            mode,
            ground: None,
        })
    }

    /// Use the trial's ground reactions (one per sample, `None` in swing) instead of the
    /// support/swing model.
    pub fn with_ground(mut self, ground: TrialGround) -> Result<Self, String> {
        if ground.reactions.len() != self.states.len() {
            return Err(format!(
                "motion '{}': {} ground reactions for {} samples",
                self.name,
                ground.reactions.len(),
                self.states.len()
            ));
        }
        if !(ground.supported_mass_kg > 0.0 && ground.trial_leg_length_m > 0.0) {
            return Err(format!(
                "motion '{}': the trial's supported mass ({} kg) and leg length ({} m) must be positive",
                self.name, ground.supported_mass_kg, ground.trial_leg_length_m
            ));
        }
        self.ground = Some(ground);
        Ok(self)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// Stride duration (s).
    pub fn duration_s(&self) -> f64 {
        self.weight_s.iter().sum()
    }

    /// The ground scaling for a person of `carried_mass_kg` (body + worn exoskeleton) whose leg
    /// chain is `chain`; identity without measured ground reactions.
    pub fn ground_scaling(&self, carried_mass_kg: f64, chain: &SagittalChain) -> GroundScaling {
        self.ground.as_ref().map_or(GroundScaling::IDENTITY, |g| {
            g.scaling(carried_mass_kg, leg_length_m(chain))
        })
    }

    /// Hip, knee and ankle torques (N·m) of `leg` at every sample into `out` (cleared first):
    /// with the trial's ground reaction scaled by `scaling`, or by the support/swing model.
    pub fn torques_into(
        &self,
        leg: &mut LegDynamics,
        scaling: GroundScaling,
        out: &mut Vec<[f64; 3]>,
    ) {
        out.clear();
        match &self.ground {
            None => out.extend(self.states.iter().zip(&self.shares).map(|(s, share)| {
                let t = leg.support_swing(s, *share, self.mode);
                [t.hip_nm, t.knee_nm, t.ankle_nm]
            })),
            Some(g) => out.extend(self.states.iter().zip(&g.reactions).map(|(s, r)| {
                let r = r.as_ref().map(|r| scaling.reaction(r));
                let t = leg.with_ground_reaction(&scaling.state(s), r.as_ref(), self.mode);
                [t.hip_nm, t.knee_nm, t.ankle_nm]
            })),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn supported_mass_is_the_stride_mean_weight() {
        // A foot carrying the whole weight m g for half of a 1 s stride (two samples of 0.5 s),
        // the other foot the same half a stride later: together m g at every instant.
        let m = 70.0;
        let f = [m * STANDARD_GRAVITY_MPS2, 0.0];
        let w = [0.5, 0.5];
        assert!((TrialGround::supported_mass_kg(&[&f], &w) - m).abs() < 1e-12);
        // Two feet given: summed, not doubled.
        let other = [0.0, m * STANDARD_GRAVITY_MPS2];
        assert!((TrialGround::supported_mass_kg(&[&f, &other], &w) - m).abs() < 1e-12);
    }

    #[test]
    fn scaling_carries_forces_by_mass_and_positions_by_length() {
        let g = TrialGround {
            reactions: vec![],
            supported_mass_kg: 50.0,
            trial_leg_length_m: 0.8,
        };
        let s = g.scaling(75.0, 1.0);
        assert_eq!(s.force_factor, 1.5);
        assert_eq!(s.length_factor, 1.25);
        let r = s.reaction(&GroundReaction {
            force_n: [10.0, 400.0],
            cop_m: [0.2, 0.0],
            free_moment_nm: 2.0,
        });
        assert_eq!(r.force_n, [15.0, 600.0]);
        assert_eq!(r.cop_m, [0.25, 0.0]);
        assert_eq!(r.free_moment_nm, 3.75);
    }
}
