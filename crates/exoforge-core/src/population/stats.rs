//! Streaming, mergeable statistics with bounded memory.
//!
//! Per metric ([`Accumulator`]): the count and min/max (exact); the sum by Neumaier's
//! compensated summation (Neumaier 1974), so the mean of shards merged in any order equals the
//! single run's to about one ulp; mean and M2 = Σ(x − x̄)² by Welford's update (Welford 1962)
//! and merged by the parallel formula of Chan, Golub, LeVeque (1979),
//! M2 = M2ₐ + M2ᵦ + δ²·nₐnᵦ/n with δ = x̄ᵦ − x̄ₐ, for the SD; a [`DdSketch`] of relative
//! accuracy [`RELATIVE_ACCURACY`] for percentiles; and all values up to [`EXACT_CAP`] for exact
//! percentiles (linear interpolation between order statistics, "type 7" of R/NumPy). A file (a
//! shard's part) carries the exact values up to [`FILE_EXACT_CAP`] per accumulator, so merging
//! small shards keeps the percentiles exact as in one run; statistics read back without them
//! give percentiles from the sketch, within its bound.
//!
//! [`PopulationStats`] holds one [`GroupStats`] per group, one over everyone, and the coverage
//! count; every piece merges ([`PopulationStats::merge`]).

use super::coverage::CoverageCounter;
use super::sketch::{DdSketch, SketchError};
use super::{metrics, SubjectResult, METRIC_NAMES};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Values kept for exact percentiles (per accumulator, in a run).
pub const EXACT_CAP: usize = 200_000;
/// Values a part file carries for exact percentiles (per accumulator): merging shards of at most
/// this many values each (and together at most [`EXACT_CAP`]) keeps the percentiles exact, as
/// in one run; larger shards carry the sketch only.
pub const FILE_EXACT_CAP: usize = 10_000;
/// Relative accuracy α of the percentile sketch: a percentile from the sketch is within
/// α·|P| of the exact one (values of one sign; [`super::sketch`]).
pub const RELATIVE_ACCURACY: f64 = 1e-3;

/// Neumaier's compensated sum: `sum + compensation` carries about twice the precision of `f64`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompensatedSum {
    /// The running sum.
    pub sum: f64,
    /// The accumulated rounding error of the additions.
    pub compensation: f64,
}

impl CompensatedSum {
    /// Add `x` (Neumaier 1974: the rounding error of each addition is kept).
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    /// Add another compensated sum.
    pub fn merge(&mut self, other: &CompensatedSum) {
        self.add(other.sum);
        self.compensation += other.compensation;
    }

    /// The sum, rounded once.
    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// Accumulator of one metric (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "AccumulatorData", into = "AccumulatorData")]
pub struct Accumulator {
    n: u64,
    sum: CompensatedSum,
    welford_mean: f64,
    m2: f64,
    min: f64,
    max: f64,
    exact: Option<Vec<f64>>,
    sketch: DdSketch,
}

/// The serialized form of an [`Accumulator`]: min/max absent when empty; the exact values up to
/// [`FILE_EXACT_CAP`].
#[derive(Clone, Serialize, Deserialize)]
struct AccumulatorData {
    n: u64,
    sum: CompensatedSum,
    welford_mean: f64,
    m2: f64,
    min: Option<f64>,
    max: Option<f64>,
    sketch: DdSketch,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    values: Option<Vec<f64>>,
}

impl From<Accumulator> for AccumulatorData {
    fn from(a: Accumulator) -> Self {
        let some = |x: f64| (a.n > 0).then_some(x);
        AccumulatorData {
            n: a.n,
            sum: a.sum,
            welford_mean: a.welford_mean,
            m2: a.m2,
            min: some(a.min),
            max: some(a.max),
            sketch: a.sketch,
            values: a.exact.filter(|v| v.len() <= FILE_EXACT_CAP),
        }
    }
}

impl TryFrom<AccumulatorData> for Accumulator {
    type Error = String;

    fn try_from(d: AccumulatorData) -> Result<Self, String> {
        if d.sketch.count() != d.n {
            return Err(format!(
                "accumulator of {} values has a sketch of {}",
                d.n,
                d.sketch.count()
            ));
        }
        if d.sketch.relative_accuracy() != RELATIVE_ACCURACY {
            return Err(format!(
                "sketch relative accuracy {}; this version uses {RELATIVE_ACCURACY}",
                d.sketch.relative_accuracy()
            ));
        }
        let (min, max) = match (d.n, d.min, d.max) {
            (0, None, None) => (f64::INFINITY, f64::NEG_INFINITY),
            (n, Some(lo), Some(hi)) if n > 0 && lo <= hi => (lo, hi),
            _ => return Err(format!("accumulator of {} values: bad min/max", d.n)),
        };
        let finite = [d.sum.sum, d.sum.compensation, d.welford_mean, d.m2];
        if finite.iter().any(|x| !x.is_finite()) || d.m2 < 0.0 {
            return Err("accumulator: a sum, mean or M2 is not finite (or M2 < 0)".into());
        }
        if let Some(v) = &d.values {
            if v.len() as u64 != d.n || v.iter().any(|x| !(min..=max).contains(x)) {
                return Err(format!(
                    "accumulator of {} values carries {} exact values, or one outside its min/max",
                    d.n,
                    v.len()
                ));
            }
        }
        Ok(Accumulator {
            n: d.n,
            sum: d.sum,
            welford_mean: d.welford_mean,
            m2: d.m2,
            min,
            max,
            exact: d.values,
            sketch: d.sketch,
        })
    }
}

impl Default for Accumulator {
    fn default() -> Self {
        Self::new()
    }
}

impl Accumulator {
    /// An empty accumulator (exact values kept until [`EXACT_CAP`]).
    pub fn new() -> Self {
        Accumulator {
            n: 0,
            sum: CompensatedSum::default(),
            welford_mean: 0.0,
            m2: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            exact: Some(Vec::new()),
            sketch: DdSketch::new(RELATIVE_ACCURACY).expect("valid constant"),
        }
    }

    /// Add one value (non-finite values are ignored).
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        self.n += 1;
        self.sum.add(x);
        let d = x - self.welford_mean;
        self.welford_mean += d / self.n as f64;
        self.m2 += d * (x - self.welford_mean);
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sketch.add(x);
        if let Some(v) = &mut self.exact {
            if v.len() < EXACT_CAP {
                v.push(x);
            } else {
                self.exact = None;
            }
        }
    }

    /// Merge `other` into `self`: counts, sums, min/max and sketch exactly, M2 by Chan et al.;
    /// exact values kept while both have them and together at most [`EXACT_CAP`].
    pub fn merge(&mut self, other: &Accumulator) -> Result<(), SketchError> {
        self.sketch.merge(&other.sketch)?;
        if other.n == 0 {
            return Ok(());
        }
        let (na, nb) = (self.n as f64, other.n as f64);
        let n = na + nb;
        let delta = other.welford_mean - self.welford_mean;
        self.welford_mean += delta * (nb / n);
        self.m2 += other.m2 + delta * delta * (na * nb / n);
        self.n += other.n;
        self.sum.merge(&other.sum);
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
        self.exact = match (self.exact.take(), &other.exact) {
            (Some(mut a), Some(b)) if a.len() + b.len() <= EXACT_CAP => {
                a.extend_from_slice(b);
                Some(a)
            }
            _ => None,
        };
        Ok(())
    }

    /// Number of finite values added.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// Whether percentiles are exact (all values kept); else from the sketch.
    pub fn is_exact(&self) -> bool {
        self.exact.is_some()
    }

    /// The mean from the compensated sum (NaN without values).
    pub fn mean(&self) -> f64 {
        if self.n == 0 {
            return f64::NAN;
        }
        self.sum.value() / self.n as f64
    }

    /// The summary; percentiles at `ps` (fractions 0–1).
    pub fn summary(&self, ps: &[f64]) -> Summary {
        let n = self.n;
        let sd = if n > 1 {
            (self.m2 / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Summary {
            n,
            mean: self.mean(),
            sd,
            min: if n > 0 { self.min } else { f64::NAN },
            max: if n > 0 { self.max } else { f64::NAN },
            percentiles: self.percentiles(ps),
        }
    }

    /// Percentile `p` (fraction 0–1), NaN without values.
    pub fn percentile(&self, p: f64) -> f64 {
        self.percentiles(&[p])[0]
    }

    /// Percentiles at `ps` (fractions 0–1): exact (sorted once) while all values are kept, else
    /// from the sketch clamped to [min, max] (which only brings it closer).
    pub fn percentiles(&self, ps: &[f64]) -> Vec<f64> {
        if self.n == 0 {
            return vec![f64::NAN; ps.len()];
        }
        if let Some(v) = &self.exact {
            let mut s = v.clone();
            s.sort_unstable_by(f64::total_cmp);
            return ps.iter().map(|&p| percentile_sorted(&s, p)).collect();
        }
        ps.iter()
            .map(|&p| self.sketch.percentile(p).clamp(self.min, self.max))
            .collect()
    }
}

/// Linear interpolation between order statistics of sorted values (type 7).
pub fn percentile_sorted(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Summary of one metric: SD is the sample SD (n − 1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Number of values.
    pub n: u64,
    /// Mean (NaN without values).
    pub mean: f64,
    /// Sample standard deviation (0 for fewer than two values).
    pub sd: f64,
    /// Smallest value (NaN without values).
    pub min: f64,
    /// Largest value (NaN without values).
    pub max: f64,
    /// Percentiles at the fractions asked for, in their order.
    pub percentiles: Vec<f64>,
}

/// Accumulators of the metrics of [`METRIC_NAMES`] for one group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<Accumulator>", into = "Vec<Accumulator>")]
pub struct GroupStats {
    /// One accumulator per metric, in [`METRIC_NAMES`] order.
    pub metrics: Vec<Accumulator>,
}

impl From<GroupStats> for Vec<Accumulator> {
    fn from(g: GroupStats) -> Self {
        g.metrics
    }
}

impl TryFrom<Vec<Accumulator>> for GroupStats {
    type Error = String;

    fn try_from(metrics: Vec<Accumulator>) -> Result<Self, String> {
        if metrics.len() != METRIC_NAMES.len() {
            return Err(format!(
                "{} metrics; expected {}",
                metrics.len(),
                METRIC_NAMES.len()
            ));
        }
        let n = metrics[0].count();
        if metrics.iter().any(|m| m.count() > n) {
            return Err("metric counts exceed the group's".into());
        }
        Ok(GroupStats { metrics })
    }
}

impl Default for GroupStats {
    fn default() -> Self {
        Self::new()
    }
}

impl GroupStats {
    /// Empty accumulators for every metric.
    pub fn new() -> Self {
        GroupStats {
            metrics: vec![Accumulator::new(); METRIC_NAMES.len()],
        }
    }

    /// Add one subject's metric values, in [`METRIC_NAMES`] order (non-finite ones are ignored).
    pub fn push(&mut self, values: &[f64]) {
        for (a, &v) in self.metrics.iter_mut().zip(values) {
            a.push(v);
        }
    }

    /// Merge `other` metric by metric.
    pub fn merge(&mut self, other: &GroupStats) -> Result<(), SketchError> {
        for (a, b) in self.metrics.iter_mut().zip(&other.metrics) {
            a.merge(b)?;
        }
        Ok(())
    }

    /// Subjects counted (stature is always finite).
    pub fn count(&self) -> u64 {
        self.metrics.first().map_or(0, Accumulator::count)
    }
}

/// Everything a population run gathers, mergeable: statistics per group (the sex, or a
/// subjects-file column) and over everyone, and the coverage count of an actuator set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PopulationStats {
    /// Statistics per group name.
    pub groups: BTreeMap<String, GroupStats>,
    /// Statistics over every subject.
    pub all: GroupStats,
    /// Coverage count of the actuator set, if one was given.
    pub coverage: Option<CoverageCounter>,
    /// Subjects whose torques came from the similarity law rather than their own RNEA.
    pub by_similarity: u64,
}

impl PopulationStats {
    /// Empty statistics, with `coverage` as the coverage counter.
    pub fn new(coverage: Option<CoverageCounter>) -> Self {
        PopulationStats {
            groups: BTreeMap::new(),
            all: GroupStats::new(),
            coverage,
            by_similarity: 0,
        }
    }

    /// Count one subject's result.
    pub fn push(&mut self, r: &SubjectResult) {
        let m = metrics(r);
        self.all.push(&m);
        let name = r.subject.group_name();
        match self.groups.get_mut(name) {
            Some(g) => g.push(&m),
            None => {
                let mut g = GroupStats::new();
                g.push(&m);
                self.groups.insert(name.to_string(), g);
            }
        }
        if let Some(c) = &mut self.coverage {
            c.push(r);
        }
        self.by_similarity += u64::from(r.by_similarity);
    }

    /// Subjects counted.
    pub fn count(&self) -> u64 {
        self.all.count()
    }

    /// Merge `other` (statistics of other subjects of the same study) into `self`.
    pub fn merge(&mut self, other: &PopulationStats) -> Result<(), String> {
        let e = |e: SketchError| e.to_string();
        self.all.merge(&other.all).map_err(e)?;
        self.by_similarity += other.by_similarity;
        for (name, g) in &other.groups {
            match self.groups.get_mut(name) {
                Some(mine) => mine.merge(g).map_err(e)?,
                None => {
                    self.groups.insert(name.clone(), g.clone());
                }
            }
        }
        match (&mut self.coverage, &other.coverage) {
            (None, None) => Ok(()),
            (Some(a), Some(b)) => a.merge(b),
            _ => Err("one has a coverage count and the other not (different actuator sets)".into()),
        }
    }

    /// Whether every percentile is exact (all values kept).
    pub fn percentiles_exact(&self) -> bool {
        self.all.metrics.iter().all(Accumulator::is_exact)
    }
}
