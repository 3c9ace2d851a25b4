//! Continuous gear-ratio study of one motor: the band of ratios N for which every motor check
//! passes through an ideal gear of the default efficiency (no input inertia, no gearbox limits),
//! and the ratio minimising the RMS motor torque.
//!
//! With cᵢ = τᵢ/η (driving) or τᵢ·η (back-driven), τ_m,i = cᵢ/N + J·N·q̈ᵢ, so
//! RMS² = ⟨c²⟩/N² + 2J⟨c·q̈⟩ + J²N²⟨q̈²⟩, minimal at N* = (⟨c²⟩/⟨q̈²⟩)^¼ / √J — the
//! inertia-matched ratio (with J = 0 the RMS falls with N and N* is the top of the range).

use super::checks::{
    motor_checks, Check, CheckId, CheckSink, CheckStatus, MotorDemand, MotorSpec, Rejected,
    Settings,
};
use serde::Serialize;
use std::cmp::Ordering;

/// Range and resolution of the study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RatioStudyOptions {
    /// Lowest ratio studied (default 1; taken as at least 10⁻³).
    pub min_ratio: f64,
    /// Highest ratio studied (default 400; taken as at least `min_ratio`).
    pub max_ratio: f64,
    /// Log-spaced grid points (default 120, at least 2; band edges are then refined by
    /// bisection).
    pub points: usize,
}

impl Default for RatioStudyOptions {
    fn default() -> Self {
        Self {
            min_ratio: 1.0,
            max_ratio: 400.0,
            points: 120,
        }
    }
}

impl RatioStudyOptions {
    /// The range actually studied (ratios below 10⁻³ raised to it, the top at least the bottom)
    /// and the number of grid points (at least two).
    fn span(&self) -> (f64, f64, usize) {
        let lo = self.min_ratio.max(1e-3);
        (lo, self.max_ratio.max(lo), self.points.max(2))
    }

    /// The `k`-th ratio of the log-spaced grid, lo·(hi/lo)^(k/(points − 1)).
    pub fn grid_ratio(&self, k: usize) -> f64 {
        let (lo, hi, points) = self.span();
        lo * (hi / lo).powf(k as f64 / (points - 1) as f64)
    }

    /// The number of grid points.
    pub fn grid_points(&self) -> usize {
        self.span().2
    }
}

/// The study of one motor at one joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RatioStudy {
    /// The motor's key ([`MotorSpec::key`]).
    pub motor: String,
    /// Lowest and highest ratio passing every motor check (`None`: no point of the grid passes;
    /// a band narrower than the grid's spacing is not found); every ratio between them passes
    /// (each check passes on an interval of N).
    pub band: Option<(f64, f64)>,
    /// The ratio minimising the RMS motor torque, within the range: N* = (⟨c²⟩/⟨q̈²⟩)^¼ / √J
    /// clamped to it (the top of the range without rotor inertia or acceleration).
    pub optimum_ratio: f64,
    /// RMS motor torque at `optimum_ratio` (N·m).
    pub optimum_rms_torque_nm: f64,
    /// Every motor check passes at the optimum.
    pub optimum_passes: bool,
    /// Name of the motor check ([`CheckId::name`]) that rejects just below the band, or at the
    /// top of the range when there is no band (`None`: the band starts at the range's bottom).
    pub limiting_below: Option<&'static str>,
    /// Name of the motor check that rejects just above the band (`None`: the band reaches the
    /// range's top, or there is no band).
    pub limiting_above: Option<&'static str>,
}

impl RatioStudy {
    /// `ratio` lies inside the band.
    pub fn contains(&self, ratio: f64) -> bool {
        self.band
            .is_some_and(|(a, b)| ratio >= a * (1.0 - 1e-9) && ratio <= b * (1.0 + 1e-9))
    }
}

/// Of the checks put into it, the rejecting one with the smallest margin (of equal ones the
/// first in [`CheckId::ALL`] order; no margin counts as −∞).
#[derive(Default)]
struct WorstRejection(Option<(f64, CheckId)>);

impl CheckSink for WorstRejection {
    fn put(&mut self, c: Check) {
        if c.rejects() {
            let m = c.margin.unwrap_or(f64::NEG_INFINITY);
            if self
                .0
                .is_none_or(|(w, _)| m.total_cmp(&w) == Ordering::Less)
            {
                self.0 = Some((m, c.id));
            }
        }
    }
}

/// Every motor check at ratio `n`: all pass, the failing one with the smallest margin, the RMS
/// motor torque.
fn motor_pass(
    p: &MotorDemand,
    m: &MotorSpec,
    n: f64,
    s: &Settings,
) -> (bool, Option<&'static str>, f64) {
    let mut worst = WorstRejection::default();
    let (side, _) = motor_checks(p, m, n, s.default_gear_efficiency, Some(0.0), s, &mut worst);
    let failing = worst.0.map(|(_, id)| id.name());
    (failing.is_none(), failing, side.rms_torque_nm)
}

/// The checks at the ratio minimising the RMS motor torque: whether one of them rejects every
/// ratio — a required figure missing (independent of N), or the RMS torque or the winding
/// temperature (increasing in the RMS current) failing there, where they are smallest. Counted
/// only when the mean square there is well conditioned
/// ([`MotorDemand::mean_square_well_conditioned`]: rounding cannot let a neighbour pass) and the
/// value exceeds its limit by more than 10⁻⁹ of the limit; a thermal runaway does not count.
struct RejectsEveryRatio {
    well_conditioned: bool,
    rejects: bool,
}

impl CheckSink for RejectsEveryRatio {
    fn put(&mut self, c: Check) {
        use CheckId::*;
        let smallest_here = matches!(c.id, MotorRmsTorque | WindingTemperature);
        let clearly_over = c
            .value
            .zip(c.limit)
            .is_some_and(|(v, l)| v - l > 1e-9 * l.abs());
        self.rejects |= match c.status {
            CheckStatus::MissingData => true,
            CheckStatus::Fail => self.well_conditioned && smallest_here && clearly_over,
            _ => false,
        };
    }
}

/// Every motor check at ratio `n` passes (stopped at the first rejection).
fn motor_passes(p: &MotorDemand, m: &MotorSpec, n: f64, s: &Settings) -> bool {
    let mut rejected = Rejected::default();
    motor_checks(
        p,
        m,
        n,
        s.default_gear_efficiency,
        Some(0.0),
        s,
        &mut rejected,
    );
    !rejected.0
}

/// The ratio study of `motor` against the demand `p` ([`MotorDemand::of`] the joint's profile).
pub fn ratio_study(
    p: &MotorDemand,
    motor: &MotorSpec,
    s: &Settings,
    o: &RatioStudyOptions,
) -> RatioStudy {
    let (_, _, points) = o.span();
    // The log-spaced grid, each point computed when visited (the searches visit few).
    let grid = |k: usize| o.grid_ratio(k);
    let optimum = rms_optimal_ratio(p, motor, s, o);
    let j = motor.rotor_inertia_kgm2.unwrap_or(0.0);
    // The RMS torque is smallest at `optimum` only for a nonnegative inertia (J < 0, no
    // physical motor, would put it elsewhere): otherwise the shortcut below is not taken.
    let mut at_optimum = (
        WorstRejection::default(),
        RejectsEveryRatio {
            well_conditioned: j >= 0.0
                && p.mean_square_well_conditioned(optimum, s.default_gear_efficiency, j),
            rejects: false,
        },
    );
    let (side, _) = motor_checks(
        p,
        motor,
        optimum,
        s.default_gear_efficiency,
        Some(0.0),
        s,
        &mut at_optimum,
    );
    let (optimum_passes, optimum_rms) = (at_optimum.0 .0.is_none(), side.rms_torque_nm);
    // The band is one interval: each motor check passes on an interval of N — its value is
    // quasiconvex in N (the mean square α/N² + βN² + γ, the peak and the envelope maxima of
    // |α/N + βN|, the speeds N·max|q̇| and the hold torque τ_h/(Nη) monotone, the winding
    // temperatures increasing in the RMS and hold currents) — and so is their intersection.
    // So the passing grid points are consecutive, from the first to the last.
    let passes_at = |k: usize| motor_passes(p, motor, grid(k), s);
    let failing_at = |k: usize| motor_pass(p, motor, grid(k), s).1;
    let (first, last) = if at_optimum.1.rejects {
        (None, 0)
    } else if optimum_passes {
        // A passing ratio splits the grid: below it the points fail then pass, above it they
        // pass then fail, so each side's edge is found by bisection over the indices.
        let split = partition_point(0..points, |k| grid(k) <= optimum);
        let first_below = partition_point(0..split, |k| !passes_at(k));
        let end_above = partition_point(split..points, passes_at);
        let first = if first_below < split {
            Some(first_below)
        } else {
            (end_above > split).then_some(split)
        };
        (first, end_above.saturating_sub(1))
    } else {
        // Scanned from each end to the first passing point; the points between pass.
        let first = (0..points).find(|&k| passes_at(k));
        let last = first.and_then(|i| (i..points).rev().find(|&k| passes_at(k)));
        (first, last.unwrap_or(0))
    };
    let refine = |good: f64, bad: f64| refine_edge(p, motor, s, good, bad);
    let (band, below, above) = match first {
        Some(i) => {
            let j = last.max(i);
            let (a, below) = if i > 0 {
                (refine(grid(i), grid(i - 1)), failing_at(i - 1))
            } else {
                (grid(i), None)
            };
            let (b, above) = if j + 1 < points {
                (refine(grid(j), grid(j + 1)), failing_at(j + 1))
            } else {
                (grid(j), None)
            };
            (Some((a, b)), below, above)
        }
        // No band: the check failing at the top of the range.
        None => (None, failing_at(points - 1), None),
    };
    RatioStudy {
        motor: motor.key.clone(),
        band,
        optimum_ratio: optimum,
        optimum_rms_torque_nm: optimum_rms,
        optimum_passes,
        limiting_below: below,
        limiting_above: above,
    }
}

/// The ratio minimising the RMS motor torque within the range, in closed form: N* =
/// (⟨c²⟩/⟨q̈²⟩)^¼/√J (the top of the range without rotor inertia or acceleration).
fn rms_optimal_ratio(
    p: &MotorDemand,
    motor: &MotorSpec,
    s: &Settings,
    o: &RatioStudyOptions,
) -> f64 {
    let (lo, hi, _) = o.span();
    let (w, c2, a2) = p.ratio_moments(s.default_gear_efficiency);
    let j = motor.rotor_inertia_kgm2.unwrap_or(0.0);
    if j > 0.0 && a2 > 0.0 {
        ((c2 / w) / (a2 / w)).powf(0.25) / j.sqrt()
    } else {
        hi
    }
    .clamp(lo, hi)
}

/// A band edge between a passing ratio `good` and a failing neighbour `bad`, by bisection in
/// log N: 26 halvings leave ln(N_{k+1}/N_k)/2²⁶ ≈ 7.5·10⁻¹⁰ (relative) on the default grid.
fn refine_edge(
    p: &MotorDemand,
    motor: &MotorSpec,
    s: &Settings,
    mut good: f64,
    mut bad: f64,
) -> f64 {
    for _ in 0..26 {
        let mid = (good * bad).sqrt();
        if motor_passes(p, motor, mid, s) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    good
}

/// The first index of `range` at which `pred` is false, for a `pred` true on a prefix of it and
/// false after (the slice method `partition_point` over indices; `pred` called ⌈log₂ len⌉ + 1
/// times at most).
fn partition_point(range: std::ops::Range<usize>, mut pred: impl FnMut(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (range.start, range.end.max(range.start));
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if pred(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sizing::profile::JointProfile;

    /// The study as first written: the whole grid computed, scanned from each end to its first
    /// passing point, the edges refined by the same bisection. The oracle of the test below.
    fn by_scanning(
        p: &MotorDemand,
        motor: &MotorSpec,
        s: &Settings,
        o: &RatioStudyOptions,
    ) -> RatioStudy {
        let points = o.grid_points();
        let grid: Vec<f64> = (0..points).map(|k| o.grid_ratio(k)).collect();
        let passes_at = |k: usize| motor_passes(p, motor, grid[k], s);
        let failing_at = |k: usize| motor_pass(p, motor, grid[k], s).1;
        let refine = |good: f64, bad: f64| refine_edge(p, motor, s, good, bad);
        let (band, below, above) = match (0..points).find(|&k| passes_at(k)) {
            Some(i) => {
                let j = (i..points).rev().find(|&k| passes_at(k)).unwrap_or(i);
                let (a, below) = if i > 0 {
                    (refine(grid[i], grid[i - 1]), failing_at(i - 1))
                } else {
                    (grid[i], None)
                };
                let (b, above) = if j + 1 < points {
                    (refine(grid[j], grid[j + 1]), failing_at(j + 1))
                } else {
                    (grid[j], None)
                };
                (Some((a, b)), below, above)
            }
            None => (None, failing_at(points - 1), None),
        };
        let optimum = rms_optimal_ratio(p, motor, s, o);
        let (ok, _, rms) = motor_pass(p, motor, optimum, s);
        RatioStudy {
            motor: motor.key.clone(),
            band,
            optimum_ratio: optimum,
            optimum_rms_torque_nm: rms,
            optimum_passes: ok,
            limiting_below: below,
            limiting_above: above,
        }
    }

    /// The shortcuts (no band when the RMS torque or the winding temperature fails at the
    /// optimum, bisection from a passing optimum) return exactly what the scans return, over
    /// motors from hopeless to oversized (with and without thermal data, a negative inertia the
    /// shortcut must not trust) and grids down to two points, one ratio, and an optimum
    /// clamped at either end.
    #[test]
    fn the_shortcuts_return_what_the_scans_return() {
        let n = 61;
        let time: Vec<f64> = (0..n).map(|i| i as f64 * 0.016).collect();
        let torque: Vec<f64> = (0..n)
            .map(|i| 35.0 * (0.1 * i as f64).sin() + 4.0)
            .collect();
        let velocity: Vec<f64> = (0..n).map(|i| 2.5 * (0.1 * i as f64 + 0.3).cos()).collect();
        let acceleration: Vec<f64> = (0..n)
            .map(|i| 40.0 * (0.1 * i as f64 + 1.9).sin())
            .collect();
        let p = JointProfile::new(
            "knee",
            time,
            &torque,
            velocity,
            acceleration,
            Some(0.976),
            6.0,
            1.0,
            1.0,
        )
        .unwrap();
        let demand = MotorDemand::of(&p);
        let s = Settings::default();
        let (mut studies, mut bands, mut no_band_by_shortcut, mut by_bisection) = (0, 0, 0, 0);
        for continuous in [0.02, 0.08, 0.2, 0.5, 2.0] {
            for inertia in [Some(3e-6), Some(1e-4), Some(-1e-4), None] {
                for thermal in [false, true] {
                    let m = MotorSpec {
                        key: format!("M{continuous}/{inertia:?}/{thermal}"),
                        nominal_voltage_v: Some(24.0),
                        no_load_speed_radps: Some(500.0),
                        continuous_torque_nm: Some(continuous),
                        stall_torque_nm: Some(12.0 * continuous),
                        torque_constant_nm_per_a: Some(0.05),
                        terminal_resistance_ohm: Some(0.4),
                        rotor_inertia_kgm2: inertia,
                        thermal_resistance_winding_housing_k_per_w: thermal.then_some(2.0),
                        thermal_resistance_housing_ambient_k_per_w: thermal.then_some(5.0),
                        max_winding_temperature_k: thermal.then_some(398.15),
                        mass_kg: Some(0.4),
                        needs_gearbox: true,
                        ..Default::default()
                    };
                    for (min_ratio, max_ratio, points) in [
                        (1.0, 400.0, 120),
                        (1.0, 400.0, 2),
                        (30.0, 30.0, 5),
                        (1.0, 3.0, 7),
                        (150.0, 400.0, 9),
                    ] {
                        let o = RatioStudyOptions {
                            min_ratio,
                            max_ratio,
                            points,
                        };
                        let fast = ratio_study(&demand, &m, &s, &o);
                        assert_eq!(fast, by_scanning(&demand, &m, &s, &o), "{} {o:?}", m.key);
                        studies += 1;
                        bands += usize::from(fast.band.is_some());
                        by_bisection += usize::from(fast.optimum_passes);
                        let j = inertia.unwrap_or(0.0);
                        let mut at = RejectsEveryRatio {
                            well_conditioned: j >= 0.0
                                && demand.mean_square_well_conditioned(
                                    fast.optimum_ratio,
                                    s.default_gear_efficiency,
                                    j,
                                ),
                            rejects: false,
                        };
                        motor_checks(
                            &demand,
                            &m,
                            fast.optimum_ratio,
                            s.default_gear_efficiency,
                            Some(0.0),
                            &s,
                            &mut at,
                        );
                        no_band_by_shortcut += usize::from(at.rejects);
                    }
                }
            }
        }
        // Both shortcuts and the scans all ran (24 bands, 158 studies without a band found by
        // the shortcut, 6 bisected from a passing optimum).
        assert_eq!(studies, 200);
        assert!(
            bands >= 20 && no_band_by_shortcut >= 100 && by_bisection >= 5,
            "{bands} bands, {no_band_by_shortcut} by the shortcut, {by_bisection} bisected"
        );
    }
}
