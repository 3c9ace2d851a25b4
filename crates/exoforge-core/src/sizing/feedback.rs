//! The mass-feedback loop (Kavalieros et al. 2022, section 2.4: step A masses with the actuator
//! as a mass penalty, step B torques, repeat until the motor is sufficient), done with the
//! physics: iteration 0 computes the demand without actuators; each later iteration puts the
//! previous choice (mass at its mounting point) on the model, recomputes the demand and selects
//! again, until the choice no longer changes. A choice that comes back after two or more
//! iterations is an oscillation: the loop stops and takes the heaviest choice of the cycle,
//! checked against the demand computed with it on the model.

use super::checks::{GearboxSpec, MotorSpec, Settings};
use super::profile::JointProfile;
use super::select::{select_joint, Candidate, JointSelection, RankBy, SearchOrder};
use rayon::prelude::*;
use serde::Serialize;

/// The choice at one joint: motor and gearbox indices (`None` where nothing passes).
pub type Choice = Option<Candidate>;

/// One pass: the demand computed with `carried` on the model and what was selected from it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Iteration {
    /// The actuators on the model for this pass (per joint; all `None` in iteration 0).
    pub carried: Vec<Choice>,
    /// The demand per joint computed with `carried` on the model (the order `demand` returns).
    pub profiles: Vec<JointProfile>,
    /// Every combination evaluated and counted, per joint — kept for the iteration that verifies
    /// the design (`LoopOutcome::verified_in`) only; the others searched for their best alone.
    pub selections: Vec<JointSelection>,
    /// The best candidate per joint.
    pub chosen: Vec<Choice>,
}

/// How the loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum LoopStatus {
    /// The choice did not change: the chosen parts were selected from the demand computed with
    /// themselves on the model.
    Converged,
    /// The choice returned after `period` iterations.
    Oscillating {
        /// Length of the cycle: iterations from a choice to its return.
        period: usize,
    },
    /// `max_iterations` passes without a stable choice.
    MaxIterations,
}

/// The loop's result: every pass, how it ended, and the design it verifies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoopOutcome {
    /// Every pass, iteration 0 (no actuators on the model) first.
    pub iterations: Vec<Iteration>,
    /// How the loop ended.
    pub status: LoopStatus,
    /// The final design per joint (with `max_iterations` = 1, the first pass's choice, made
    /// without the actuators on the model).
    pub design: Vec<Choice>,
    /// The iteration whose demand carries `design` on the model (its checks are the final ones).
    pub verified_in: usize,
    /// Every joint of `design` passes every check against the demand computed with `design` on
    /// the model (joints without a passing candidate count as failed).
    pub verified: bool,
}

fn same(a: &[Choice], b: &[Choice]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| x.map(|c| (c.motor, c.gearbox)) == y.map(|c| (c.motor, c.gearbox)))
}

fn total_mass(c: &[Choice]) -> f64 {
    c.iter().flatten().filter_map(|c| c.mass_kg).sum()
}

/// Runs the loop. `demand(carried)` returns one [`JointProfile`] per joint (same order every
/// call) for the model carrying `carried`; an error there ends the loop.
pub fn mass_feedback<E>(
    mut demand: impl FnMut(&[Choice]) -> Result<Vec<JointProfile>, E>,
    motors: &[MotorSpec],
    gearboxes: &[GearboxSpec],
    settings: &Settings,
    rank_by: RankBy,
    max_iterations: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<LoopOutcome, E> {
    let max_iterations = max_iterations.max(1);
    let mut iterations: Vec<Iteration> = Vec::new();
    let mut carried: Vec<Choice> = Vec::new();
    let mut status = LoopStatus::MaxIterations;
    let order = SearchOrder::new(motors, gearboxes, settings, rank_by);
    for k in 0..max_iterations {
        progress(k, max_iterations);
        let profiles = demand(&carried)?;
        if carried.is_empty() {
            carried = vec![None; profiles.len()];
        }
        // The joints are independent: searched in parallel.
        let chosen: Vec<Choice> = profiles
            .par_iter()
            .map(|p| order.best(p, motors, gearboxes, settings))
            .collect();
        iterations.push(Iteration {
            carried: carried.clone(),
            profiles,
            selections: Vec::new(),
            chosen: chosen.clone(),
        });
        if k > 0 && same(&chosen, &carried) {
            status = LoopStatus::Converged;
            break;
        }
        // An earlier carried state equal to this choice: a cycle.
        if let Some(j) = (0..iterations.len().saturating_sub(1))
            .rev()
            .find(|&j| j > 0 && same(&iterations[j].carried, &chosen))
        {
            status = LoopStatus::Oscillating {
                period: iterations.len() - j,
            };
            break;
        }
        carried = chosen;
    }
    let last = iterations.len() - 1;
    let (design, verified_in) = match status {
        LoopStatus::Converged => (iterations[last].chosen.clone(), last),
        // A single pass carried nothing: its choice is the design, not verified with itself on.
        LoopStatus::MaxIterations if last == 0 => (iterations[0].chosen.clone(), 0),
        LoopStatus::MaxIterations => (iterations[last].carried.clone(), last),
        LoopStatus::Oscillating { period } => {
            // The states of the cycle are carried by iterations last − period + 1 ..= last.
            let heaviest = (last + 1 - period..=last)
                .max_by(|&a, &b| {
                    total_mass(&iterations[a].carried)
                        .total_cmp(&total_mass(&iterations[b].carried))
                })
                .unwrap_or(last);
            (iterations[heaviest].carried.clone(), heaviest)
        }
    };
    // Every combination evaluated against the demand that carries the design.
    iterations[verified_in].selections = iterations[verified_in]
        .profiles
        .par_iter()
        .map(|p| select_joint(p, motors, gearboxes, settings, rank_by))
        .collect();
    let it = &iterations[verified_in];
    let design: Vec<Choice> = design
        .iter()
        .zip(&it.selections)
        .map(|(c, sel)| {
            c.and_then(|c| {
                sel.candidates
                    .iter()
                    .find(|x| x.motor == c.motor && x.gearbox == c.gearbox)
                    .copied()
            })
        })
        .collect();
    // Verified only where the demand was computed with the design itself on the model.
    let verified = same(&design, &it.carried) && design.iter().all(|c| c.is_some_and(|c| c.passed));
    Ok(LoopOutcome {
        iterations,
        status,
        design,
        verified_in,
        verified,
    })
}
