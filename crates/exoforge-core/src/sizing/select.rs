//! Every motor × gearbox combination of one joint, evaluated, counted and ranked.

use super::checks::{
    combination_mass_kg, combination_price, gear_verdict, passes_with, summarise_with, CheckId,
    GearboxSpec, MotorDemand, MotorSpec, Settings, Summary, Verdict, CHECK_COUNT,
};
use super::profile::{JointProfile, Requirements};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use std::ops::ControlFlow;

/// Ranking of the passing candidates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RankBy {
    /// Lightest first (ties: larger smallest margin).
    #[default]
    Mass,
    /// Cheapest first; unknown prices last (ties: lighter).
    Price,
    /// Largest smallest margin first (ties: lighter).
    Margin,
}

/// One combination, summarised (the full checks are re-evaluated on demand).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Candidate {
    /// Index into the motors given.
    pub motor: usize,
    /// Index into the gearboxes given; `None` for a motor with an integrated gear.
    pub gearbox: Option<usize>,
    /// External gear ratio N (the gearbox's; 1 for a motor with an integrated gear).
    pub ratio: f64,
    /// No check rejected it (`rejected_by == 0`).
    pub passed: bool,
    /// Motor + gearbox + housing mass (kg); `None` if a part's mass is unknown.
    pub mass_kg: Option<f64>,
    /// Motor + gearbox price; `None` if one is unknown or they are in different currencies.
    pub price: Option<f64>,
    /// Smallest margin of the checks that ran.
    pub min_margin: f64,
    /// Bit k set: check `CheckId::ALL[k]` rejected it (failed or lacked required data).
    pub rejected_by: u32,
    /// RMS motor torque over the cycle, √(Σ wᵢ τ_m,i² / Σ wᵢ) (N·m).
    pub rms_motor_torque_nm: f64,
}

impl Candidate {
    fn of(motor: usize, gearbox: Option<usize>, e: &Summary) -> Self {
        Candidate {
            motor,
            gearbox,
            ratio: e.ratio,
            passed: e.verdict.rejected_by == 0,
            mass_kg: e.mass_kg,
            price: e.price,
            min_margin: e.verdict.min_margin,
            rejected_by: e.verdict.rejected_by,
            rms_motor_torque_nm: e.rms_motor_torque_nm,
        }
    }

    /// The checks that rejected it.
    pub fn rejected_checks(&self) -> impl Iterator<Item = CheckId> + '_ {
        CheckId::ALL
            .into_iter()
            .enumerate()
            .filter(|(k, _)| self.rejected_by & (1 << k) != 0)
            .map(|(_, id)| id)
    }
}

/// The selection at one joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointSelection {
    /// The joint's name ([`JointProfile::joint`]).
    pub joint: String,
    /// The requirements of the joint's demand the candidates were checked against.
    pub requirements: Requirements,
    /// Every combination evaluated.
    pub candidates: Vec<Candidate>,
    /// Indices into `candidates` of those that pass, best first.
    pub ranked: Vec<usize>,
    /// How many candidates each check rejected, in [`CheckId::ALL`] order.
    pub rejected_counts: [usize; CHECK_COUNT],
    /// The ranking `ranked` follows.
    pub rank_by: RankBy,
}

impl JointSelection {
    /// The best passing candidate (first of `ranked`); `None` if none passes.
    pub fn best(&self) -> Option<&Candidate> {
        self.ranked.first().map(|&i| &self.candidates[i])
    }
    /// The best `k` passing candidates.
    pub fn top(&self, k: usize) -> impl Iterator<Item = &Candidate> {
        self.ranked.iter().take(k).map(|&i| &self.candidates[i])
    }
    /// How many candidates pass every check.
    pub fn passed(&self) -> usize {
        self.ranked.len()
    }
    /// Indices into `candidates` of the Pareto front of the passing ones (mass ↓, price ↓,
    /// smallest margin ↑).
    pub fn pareto(&self) -> Vec<usize> {
        pareto_front(&self.candidates, &self.ranked)
    }
}

fn cmp_opt(a: Option<f64>, b: Option<f64>) -> Ordering {
    match (a, b) {
        (Some(a), Some(b)) => a.total_cmp(&b),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => Ordering::Equal,
    }
}

fn compare(a: &Candidate, b: &Candidate, by: RankBy) -> Ordering {
    let mass = cmp_opt(a.mass_kg, b.mass_kg);
    let margin = b.min_margin.total_cmp(&a.min_margin);
    match by {
        RankBy::Mass => mass.then(margin),
        RankBy::Price => cmp_opt(a.price, b.price).then(mass).then(margin),
        RankBy::Margin => margin.then(mass),
    }
    .then((a.motor, a.gearbox).cmp(&(b.motor, b.gearbox)))
}

/// One joint's demand prepared for evaluating many candidates: the motor demand once, and each
/// gearbox's own checks once ([`gear_verdict`]), not once per motor × gearbox.
struct PreparedJoint<'a> {
    demand: MotorDemand,
    gear: Vec<Verdict>,
    gearboxes: &'a [GearboxSpec],
    settings: &'a Settings,
}

impl<'a> PreparedJoint<'a> {
    fn new(
        p: &JointProfile,
        req: &Requirements,
        gearboxes: &'a [GearboxSpec],
        settings: &'a Settings,
    ) -> Self {
        PreparedJoint {
            demand: MotorDemand::of(p),
            gear: gearboxes
                .iter()
                .map(|g| gear_verdict(req, g, settings))
                .collect(),
            gearboxes,
            settings,
        }
    }

    /// Motor `m` through gearbox `k` (or alone) passes every check.
    fn passes(&self, m: &MotorSpec, k: Option<usize>) -> bool {
        let g = k.map(|k| (&self.gearboxes[k], self.gear[k]));
        passes_with(&self.demand, m, g, self.settings)
    }

    /// Motor `i` (`m`) through gearbox `k` (or alone), summarised.
    fn candidate(&self, i: usize, m: &MotorSpec, k: Option<usize>) -> Candidate {
        let g = k.map(|k| (&self.gearboxes[k], self.gear[k]));
        Candidate::of(i, k, &summarise_with(&self.demand, m, g, self.settings))
    }
}

/// Evaluates every combination: each motor that needs a gearbox with every gearbox, each motor
/// with an integrated gear alone.
pub fn select_joint(
    p: &JointProfile,
    motors: &[MotorSpec],
    gearboxes: &[GearboxSpec],
    s: &Settings,
    rank_by: RankBy,
) -> JointSelection {
    let req = p.requirements();
    let prepared = PreparedJoint::new(p, &req, gearboxes, s);
    // Candidates in catalog order, evaluated in parallel (on all cores) straight into their
    // place: combination `c` is motor i's (c − offsets[i])-th.
    let count = |m: &MotorSpec| if m.needs_gearbox { gearboxes.len() } else { 1 };
    let offsets: Vec<usize> = motors
        .iter()
        .scan(0, |next, m| {
            let first = *next;
            *next += count(m);
            Some(first)
        })
        .collect();
    let total = motors
        .last()
        .map_or(0, |m| offsets[motors.len() - 1] + count(m));
    // Rayon's jobs usually take runs of consecutive combinations in ascending order: the motor
    // index follows such a run from the previous one, and is found by bisection otherwise.
    let motor_of = |last: &mut Option<usize>, c: usize| {
        let i = match *last {
            Some(mut i) if offsets[i] <= c => {
                while offsets.get(i + 1).is_some_and(|&o| o <= c) {
                    i += 1;
                }
                i
            }
            _ => offsets.partition_point(|&o| o <= c) - 1,
        };
        *last = Some(i);
        i
    };
    let candidates: Vec<Candidate> = (0..total)
        .into_par_iter()
        .map_init(
            || None,
            |last, c| {
                let i = motor_of(last, c);
                let m = &motors[i];
                prepared.candidate(i, m, m.needs_gearbox.then_some(c - offsets[i]))
            },
        )
        .collect();
    let mut rejected_counts = [0usize; CHECK_COUNT];
    for c in &candidates {
        for (k, n) in rejected_counts.iter_mut().enumerate() {
            if c.rejected_by & (1 << k) != 0 {
                *n += 1;
            }
        }
    }
    let mut ranked: Vec<usize> = (0..candidates.len())
        .filter(|&i| candidates[i].passed)
        .collect();
    ranked.sort_by(|&a, &b| compare(&candidates[a], &candidates[b], rank_by));
    JointSelection {
        joint: p.joint.clone(),
        requirements: req,
        candidates,
        ranked,
        rejected_counts,
        rank_by,
    }
}

/// The order in which [`SearchOrder::best`] visits the combinations: ascending in the ranking's
/// leading key (mass; or price, then mass), which is known before any check runs. It depends on
/// the catalog and settings only, so the mass loop builds it once for all joints and passes.
/// Ranked by mass, nothing is sorted but the gearboxes: a combination's mass m_motor + m_gear +
/// m_housing rises with the gearbox's for a given motor, so every motor's combinations taken in
/// gearbox-mass order are merged across motors (a heap of one entry per motor) — as many steps
/// as the search visits. Ranked by price (a sum only within one currency) every combination is
/// sorted.
#[derive(Clone, Debug)]
pub struct SearchOrder {
    rank_by: RankBy,
    /// Gearbox indices by mass, unknown masses last (ranked by mass).
    gearboxes_by_mass: Vec<usize>,
    /// (key, motor index, gearbox index), sorted (ranked by price).
    sorted: Vec<(SearchKey, usize, Option<usize>)>,
}

/// A combination's place in the search: the ranking's leading keys as [`total_order`] integers
/// (an unknown value last).
type SearchKey = (i64, i64);

/// The mass key of `m` through `g` (or alone).
fn mass_key(m: &MotorSpec, g: Option<&GearboxSpec>, s: &Settings) -> i64 {
    total_order(combination_mass_kg(m, g, s).unwrap_or(f64::INFINITY))
}

impl SearchOrder {
    /// The order for `motors` × `gearboxes` ranked by `rank_by`: the gearboxes sorted by mass
    /// (by mass), every combination sorted by (price, mass) (by price), nothing (by margin).
    pub fn new(
        motors: &[MotorSpec],
        gearboxes: &[GearboxSpec],
        s: &Settings,
        rank_by: RankBy,
    ) -> Self {
        let (mut gearboxes_by_mass, mut sorted) = (Vec::new(), Vec::new());
        match rank_by {
            RankBy::Mass => {
                gearboxes_by_mass = (0..gearboxes.len()).collect();
                gearboxes_by_mass
                    .sort_by_key(|&k| total_order(gearboxes[k].mass_kg.unwrap_or(f64::INFINITY)));
            }
            RankBy::Price => {
                let key = |m: &MotorSpec, g: Option<&GearboxSpec>| {
                    let price = combination_price(m, g).unwrap_or(f64::INFINITY);
                    (total_order(price), mass_key(m, g, s))
                };
                for (i, m) in motors.iter().enumerate() {
                    if m.needs_gearbox {
                        for (k, g) in gearboxes.iter().enumerate() {
                            sorted.push((key(m, Some(g)), i, Some(k)));
                        }
                    } else {
                        sorted.push((key(m, None), i, None));
                    }
                }
                // Distinct keys (the indices end them): the unstable sort is deterministic.
                sorted.sort_unstable_by_key(|&(key, i, k)| (key, i, k.map_or(0, |k| k + 1)));
            }
            RankBy::Margin => {}
        }
        SearchOrder {
            rank_by,
            gearboxes_by_mass,
            sorted,
        }
    }

    /// Calls `visit(key, motor, gearbox)` for every combination in ascending key order until it
    /// breaks.
    fn visit(
        &self,
        motors: &[MotorSpec],
        gearboxes: &[GearboxSpec],
        s: &Settings,
        mut visit: impl FnMut(SearchKey, usize, Option<usize>) -> ControlFlow<()>,
    ) {
        if self.rank_by == RankBy::Price {
            for &(key, i, k) in &self.sorted {
                if visit(key, i, k).is_break() {
                    return;
                }
            }
            return;
        }
        // Each motor's next combination: (key, motor, position in gearboxes_by_mass; the motor
        // alone for one with an integrated gear).
        let gearbox_at =
            |m: &MotorSpec, at: usize| m.needs_gearbox.then(|| self.gearboxes_by_mass[at]);
        let entry = |i: usize, at: usize| {
            let m = &motors[i];
            let k = gearbox_at(m, at);
            Reverse((mass_key(m, k.map(|k| &gearboxes[k]), s), i, at))
        };
        let mut heap: BinaryHeap<_> = motors
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.needs_gearbox || !self.gearboxes_by_mass.is_empty())
            .map(|(i, _)| entry(i, 0))
            .collect();
        while let Some(Reverse((key, i, at))) = heap.pop() {
            let m = &motors[i];
            if visit((key, 0), i, gearbox_at(m, at)).is_break() {
                return;
            }
            if m.needs_gearbox && at + 1 < self.gearboxes_by_mass.len() {
                heap.push(entry(i, at + 1));
            }
        }
    }

    /// The best passing combination only — exactly [`select_joint`]'s `best()` — without
    /// evaluating every one: the combinations are visited in key order and the search stops at
    /// the first key above the best passing one's (equal keys are all visited, so the margin
    /// tie-break holds). Ranked by margin, every combination is evaluated.
    pub fn best(
        &self,
        p: &JointProfile,
        motors: &[MotorSpec],
        gearboxes: &[GearboxSpec],
        s: &Settings,
    ) -> Option<Candidate> {
        if self.rank_by == RankBy::Margin {
            return select_joint(p, motors, gearboxes, s, self.rank_by)
                .best()
                .copied();
        }
        let req = p.requirements();
        let prepared = PreparedJoint::new(p, &req, gearboxes, s);
        let mut best: Option<(Candidate, SearchKey)> = None;
        self.visit(motors, gearboxes, s, |key, i, g| {
            if best.is_some_and(|(_, bk)| key > bk) {
                return ControlFlow::Break(());
            }
            // Only a passing combination can be the best: the others are told apart cheaply.
            if prepared.passes(&motors[i], g) {
                let c = prepared.candidate(i, &motors[i], g);
                if best
                    .as_ref()
                    .is_none_or(|(b, _)| compare(&c, b, self.rank_by) == Ordering::Less)
                {
                    best = Some((c, key));
                }
            }
            ControlFlow::Continue(())
        });
        best.map(|(c, _)| c)
    }
}

/// An integer ordered as [`f64::total_cmp`] orders `x` (its bits, the negatives' magnitude
/// bits flipped): sorting by it is sorting by `total_cmp`, with cheaper comparisons.
fn total_order(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// `a` is at least as good as `b` in mass, price (unknown = worst) and margin, and better in one.
fn dominates(a: &Candidate, b: &Candidate) -> bool {
    let inf = f64::INFINITY;
    let (am, bm) = (a.mass_kg.unwrap_or(inf), b.mass_kg.unwrap_or(inf));
    let (ap, bp) = (a.price.unwrap_or(inf), b.price.unwrap_or(inf));
    let no_worse = am <= bm && ap <= bp && a.min_margin >= b.min_margin;
    let better = am < bm || ap < bp || a.min_margin > b.min_margin;
    no_worse && better
}

/// The non-dominated members of `among` (indices into `candidates`), in the order given.
pub fn pareto_front(candidates: &[Candidate], among: &[usize]) -> Vec<usize> {
    among
        .iter()
        .copied()
        .filter(|&i| {
            !among
                .iter()
                .any(|&j| j != i && dominates(&candidates[j], &candidates[i]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::total_order;

    /// The integer key orders every pair of values as `f64::total_cmp` does, signed zeros,
    /// infinities, subnormals and NaNs included.
    #[test]
    fn total_order_key_equals_total_cmp() {
        let values = [
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -f64::MIN_POSITIVE / 4.0,
            -0.0,
            0.0,
            f64::MIN_POSITIVE / 4.0,
            1e-300,
            1.0,
            1.0 + f64::EPSILON,
            3.06e-4,
            f64::MAX,
            f64::INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for a in values {
            for b in values {
                assert_eq!(
                    total_order(a).cmp(&total_order(b)),
                    a.total_cmp(&b),
                    "{a} vs {b}"
                );
            }
        }
    }
}
