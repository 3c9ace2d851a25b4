//! Coverage of an actuator set: the share of subjects whose requirements it meets at every
//! joint, with a Wilson 95 % interval, how often each check binds, and the uniform scale of the
//! set that would cover a target share.

use super::stats::Accumulator;
use super::{JointDemand, SubjectResult, JOINTS};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The checks, per joint.
pub const CHECKS: [&str; 4] = [
    "peak_torque_Nm",
    "rms_torque_Nm",
    "peak_speed_radps",
    "peak_power_W",
];

/// What the actuator of each joint offers at the joint (output side): peak torque, continuous
/// (RMS) torque, speed, power. `f64::INFINITY` = not checked (`null` when serialized).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Capability {
    /// Hip, knee, ankle × [`CHECKS`].
    #[serde(serialize_with = "limits_out", deserialize_with = "limits_in")]
    pub limits: [[f64; 4]; 3],
}

fn limits_out<S: Serializer>(limits: &[[f64; 4]; 3], s: S) -> Result<S::Ok, S::Error> {
    limits
        .map(|l| l.map(|x| x.is_finite().then_some(x)))
        .serialize(s)
}

fn limits_in<'de, D: Deserializer<'de>>(d: D) -> Result<[[f64; 4]; 3], D::Error> {
    let l = <[[Option<f64>; 4]; 3]>::deserialize(d)?;
    Ok(l.map(|l| l.map(|x| x.unwrap_or(f64::INFINITY))))
}

impl Capability {
    /// Exactly the demands of one subject (e.g. a 50th-percentile man), times `factor`.
    pub fn from_demands(joints: &[JointDemand; 3], factor: f64) -> Self {
        let mut limits = [[0.0; 4]; 3];
        for (l, j) in limits.iter_mut().zip(joints) {
            *l = [
                j.peak_torque_nm,
                j.rms_torque_nm,
                j.peak_speed_radps,
                j.peak_power_w,
            ]
            .map(|x| x * factor);
        }
        Capability { limits }
    }

    /// Check that every limit is positive (or infinite).
    pub fn validate(&self) -> Result<(), String> {
        for (j, l) in self.limits.iter().enumerate() {
            for (c, v) in l.iter().enumerate() {
                if v.is_nan() || *v <= 0.0 {
                    return Err(format!(
                        "actuator limit {} {} = {v}; allowed: > 0",
                        JOINTS[j], CHECKS[c]
                    ));
                }
            }
        }
        Ok(())
    }

    /// The factor by which the whole set must be scaled to meet the subject's demands (≤ 1:
    /// met), and the binding (joint, check).
    pub fn needed_scale(&self, r: &SubjectResult) -> (f64, usize, usize) {
        let mut worst = (0.0, 0, 0);
        for (j, d) in r.joints.iter().enumerate() {
            let demand = [
                d.peak_torque_nm,
                d.rms_torque_nm,
                d.peak_speed_radps,
                d.peak_power_w,
            ];
            for (c, (x, limit)) in demand.iter().zip(self.limits[j]).enumerate() {
                let s = x / limit;
                if s > worst.0 {
                    worst = (s, j, c);
                }
            }
        }
        worst
    }
}

/// Running coverage count; counts merge exactly ([`CoverageCounter::merge`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoverageCounter {
    /// The actuator set checked.
    pub capability: Capability,
    /// Subjects counted.
    pub n: u64,
    /// Subjects whose needed scale is ≤ 1 (every check met at every joint).
    pub covered: u64,
    /// Subjects failing each (joint, check).
    pub failures: [[u64; 4]; 3],
    /// Subjects for which each (joint, check) is the binding one (largest demand/limit).
    pub binding: [[u64; 4]; 3],
    /// The scale each subject needs.
    pub scale: Accumulator,
}

impl CoverageCounter {
    /// An empty count for `capability`.
    pub fn new(capability: Capability) -> Self {
        CoverageCounter {
            capability,
            n: 0,
            covered: 0,
            failures: [[0; 4]; 3],
            binding: [[0; 4]; 3],
            scale: Accumulator::new(),
        }
    }

    /// Count one subject: its needed scale, binding check and failed checks.
    pub fn push(&mut self, r: &SubjectResult) {
        self.n += 1;
        let (s, j, c) = self.capability.needed_scale(r);
        self.scale.push(s);
        self.binding[j][c] += 1;
        if s <= 1.0 {
            self.covered += 1;
        }
        for (jj, d) in r.joints.iter().enumerate() {
            let demand = [
                d.peak_torque_nm,
                d.rms_torque_nm,
                d.peak_speed_radps,
                d.peak_power_w,
            ];
            for (cc, (x, limit)) in demand.iter().zip(self.capability.limits[jj]).enumerate() {
                if *x > limit {
                    self.failures[jj][cc] += 1;
                }
            }
        }
    }

    /// Add the counts of `other`, which must check the same actuator set.
    pub fn merge(&mut self, other: &CoverageCounter) -> Result<(), String> {
        let bits = |c: &Capability| c.limits.map(|l| l.map(f64::to_bits));
        if bits(&self.capability) != bits(&other.capability) {
            return Err("coverage counts of different actuator sets cannot be merged".into());
        }
        self.n += other.n;
        self.covered += other.covered;
        for j in 0..3 {
            for c in 0..4 {
                self.failures[j][c] += other.failures[j][c];
                self.binding[j][c] += other.binding[j][c];
            }
        }
        self.scale.merge(&other.scale).map_err(|e| e.to_string())
    }

    /// Coverage share, Wilson 95 % interval, most-failed check and the scale that covers `target`
    /// (a fraction 0–1) of the subjects.
    pub fn report(&self, target: f64) -> CoverageReport {
        let share = if self.n > 0 {
            self.covered as f64 / self.n as f64
        } else {
            f64::NAN
        };
        let (lo, hi) = wilson_interval(self.covered, self.n, 1.959_963_984_540_054);
        let mut best = (0, 0, 0u64);
        for j in 0..3 {
            for c in 0..4 {
                if self.failures[j][c] > best.2 {
                    best = (j, c, self.failures[j][c]);
                }
            }
        }
        let binding_check = (best.2 > 0).then(|| format!("{} {}", JOINTS[best.0], CHECKS[best.1]));
        CoverageReport {
            n: self.n,
            covered: self.covered,
            share,
            ci95_low: lo,
            ci95_high: hi,
            binding_check,
            failures: self.failures,
            target_share: target,
            scale_for_target: self.scale.percentile(target),
        }
    }
}

/// Coverage of an actuator set over the subjects counted.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoverageReport {
    /// Subjects counted.
    pub n: u64,
    /// Subjects covered.
    pub covered: u64,
    /// covered / n (NaN without subjects).
    pub share: f64,
    /// Lower end of the Wilson 95 % interval of the share.
    pub ci95_low: f64,
    /// Upper end of the Wilson 95 % interval of the share.
    pub ci95_high: f64,
    /// The (joint, check) failed by most subjects.
    pub binding_check: Option<String>,
    /// Subjects failing each (joint, check): hip, knee, ankle × [`CHECKS`].
    pub failures: [[u64; 4]; 3],
    /// The share asked for in [`CoverageCounter::report`].
    pub target_share: f64,
    /// The factor by which the whole set must be scaled to cover `target_share` of the subjects.
    pub scale_for_target: f64,
}

/// Wilson score interval of a binomial share `k / n` at normal quantile `z`.
pub fn wilson_interval(k: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}
