//! A mergeable quantile sketch with a relative error bound: DDSketch (Masson, Rim, Lee,
//! "DDSketch: A fast and fully-mergeable quantile sketch with relative-error guarantees",
//! PVLDB 12(12), 2019).
//!
//! With γ = (1 + α)/(1 − α), a value x > 0 falls in bucket i = ⌈ln x / ln γ⌉, which covers
//! (γ^(i−1), γ^i]; the bucket's representative 2γ^i/(γ + 1) is within a relative α of every value
//! in it (|x̂ − x| ≤ α·x, the paper's Lemma 2). Negative values are counted by |x| in a second
//! store, values with |x| ≤ [`MIN_INDEXABLE`] in a zero bucket (represented by 0). Bucket
//! counts are integers, so merging two sketches (adding their counts) is exact, associative and
//! commutative: the sketch of shards merged equals the sketch of the whole, bit for bit.
//!
//! Percentiles: the order statistics x₍ₗₒ₎ and x₍ₕᵢ₎ around rank h = p·(n − 1) are each
//! estimated by their bucket's representative and interpolated like the exact "type 7"
//! percentile, x̂ = x̂₍ₗₒ₎ + (h − lo)(x̂₍ₕᵢ₎ − x̂₍ₗₒ₎), so
//! |x̂ − P| ≤ α·((1 − f)|x₍ₗₒ₎| + f|x₍ₕᵢ₎|) (f = h − lo): for values of one sign, |x̂ − P| ≤ α·|P|.

use serde::{Deserialize, Serialize};

/// Values with |x| at or below this are counted in the zero bucket (absolute error ≤ this).
pub const MIN_INDEXABLE: f64 = 1e-12;

/// Counts of consecutive buckets starting at `offset` (dense: the values of one metric span a
/// few hundred to a few thousand buckets).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Store {
    /// Index of the bucket `counts[0]` counts.
    pub offset: i32,
    /// Count of each bucket from `offset` on.
    pub counts: Vec<u64>,
}

impl Store {
    fn add(&mut self, index: i32, count: u64) {
        if self.counts.is_empty() {
            self.offset = index;
            self.counts.push(0);
        } else if index < self.offset {
            let grow = (self.offset - index) as usize;
            self.counts.splice(0..0, std::iter::repeat_n(0, grow));
            self.offset = index;
        } else if index >= self.offset + self.counts.len() as i32 {
            self.counts.resize((index - self.offset) as usize + 1, 0);
        }
        self.counts[(index - self.offset) as usize] += count;
    }

    fn merge(&mut self, other: &Store) {
        for (k, &c) in other.counts.iter().enumerate() {
            if c > 0 {
                self.add(other.offset + k as i32, c);
            }
        }
    }

    fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The bucket index holding rank `rank` (0-based) counting from the lowest index
    /// (`ascending`) or from the highest.
    fn index_at_rank(&self, rank: u64, ascending: bool) -> Option<i32> {
        let mut seen = 0;
        let mut visit = |k: usize| {
            seen += self.counts[k];
            (seen > rank).then_some(self.offset + k as i32)
        };
        if ascending {
            (0..self.counts.len()).find_map(&mut visit)
        } else {
            (0..self.counts.len()).rev().find_map(&mut visit)
        }
    }
}

/// Error of a sketch operation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SketchError {
    /// A relative accuracy outside 1e-6–0.5; holds it.
    #[error("relative accuracy {0}; allowed: 1e-6 ≤ α ≤ 0.5")]
    Accuracy(f64),
    /// Two sketches of different relative accuracy; holds both.
    #[error("sketches of different relative accuracy ({0} and {1}) cannot be merged")]
    Mismatch(f64, f64),
    /// Bucket counts that do not add up to the sketch's count (a corrupt file).
    #[error("sketch bucket counts ({buckets}) do not add up to its count ({count})")]
    Count {
        /// Sum of the bucket counts and the zero count (`u64::MAX` on overflow).
        buckets: u64,
        /// The sketch's count of values.
        count: u64,
    },
}

/// DDSketch of relative accuracy α (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SketchData")]
pub struct DdSketch {
    relative_accuracy: f64,
    #[serde(skip)]
    ln_gamma: f64,
    count: u64,
    zero_count: u64,
    positive: Store,
    negative: Store,
}

/// The serialized form, checked on reading.
#[derive(Deserialize)]
struct SketchData {
    relative_accuracy: f64,
    count: u64,
    zero_count: u64,
    positive: Store,
    negative: Store,
}

impl TryFrom<SketchData> for DdSketch {
    type Error = SketchError;

    fn try_from(d: SketchData) -> Result<Self, SketchError> {
        let mut s = DdSketch::new(d.relative_accuracy)?;
        let total = |st: &Store| {
            let fits = i32::try_from(st.counts.len())
                .ok()
                .and_then(|len| st.offset.checked_add(len))
                .is_some();
            st.counts
                .iter()
                .try_fold(0u64, |a, &c| a.checked_add(c))
                .filter(|_| fits)
        };
        let buckets = total(&d.positive)
            .zip(total(&d.negative))
            .and_then(|(p, n)| p.checked_add(n)?.checked_add(d.zero_count))
            .unwrap_or(u64::MAX);
        if buckets != d.count || d.count == u64::MAX {
            return Err(SketchError::Count {
                buckets,
                count: d.count,
            });
        }
        s.count = d.count;
        s.zero_count = d.zero_count;
        s.positive = d.positive;
        s.negative = d.negative;
        Ok(s)
    }
}

impl DdSketch {
    /// An empty sketch of relative accuracy `alpha` (1e-6 to 0.5).
    pub fn new(alpha: f64) -> Result<Self, SketchError> {
        if !(1e-6..=0.5).contains(&alpha) {
            return Err(SketchError::Accuracy(alpha));
        }
        let gamma = (1.0 + alpha) / (1.0 - alpha);
        Ok(DdSketch {
            relative_accuracy: alpha,
            ln_gamma: gamma.ln(),
            count: 0,
            zero_count: 0,
            positive: Store::default(),
            negative: Store::default(),
        })
    }

    /// α: every estimate is within a relative α of the value it stands for.
    pub fn relative_accuracy(&self) -> f64 {
        self.relative_accuracy
    }

    /// Values added.
    pub fn count(&self) -> u64 {
        self.count
    }

    fn index(&self, magnitude: f64) -> i32 {
        (magnitude.ln() / self.ln_gamma).ceil() as i32
    }

    /// The representative of bucket `i`: 2γ^i/(γ + 1) = γ^i (1 − α).
    fn value(&self, i: i32) -> f64 {
        (f64::from(i) * self.ln_gamma).exp() * (1.0 - self.relative_accuracy)
    }

    /// Add one finite value (non-finite values are ignored).
    pub fn add(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        self.count += 1;
        if x.abs() <= MIN_INDEXABLE {
            self.zero_count += 1;
        } else if x > 0.0 {
            let i = self.index(x);
            self.positive.add(i, 1);
        } else {
            let i = self.index(-x);
            self.negative.add(i, 1);
        }
    }

    /// Add the counts of `other` (same α): exact.
    pub fn merge(&mut self, other: &DdSketch) -> Result<(), SketchError> {
        if self.relative_accuracy != other.relative_accuracy {
            return Err(SketchError::Mismatch(
                self.relative_accuracy,
                other.relative_accuracy,
            ));
        }
        self.count += other.count;
        self.zero_count += other.zero_count;
        self.positive.merge(&other.positive);
        self.negative.merge(&other.negative);
        Ok(())
    }

    /// The estimate of the order statistic of rank `rank` (0-based, < count).
    fn at_rank(&self, rank: u64) -> f64 {
        let negatives = self.negative.total();
        if rank < negatives {
            // Most negative first: the highest |x| index.
            return self
                .negative
                .index_at_rank(rank, false)
                .map_or(f64::NAN, |i| -self.value(i));
        }
        let rank = rank - negatives;
        if rank < self.zero_count {
            return 0.0;
        }
        self.positive
            .index_at_rank(rank - self.zero_count, true)
            .map_or(f64::NAN, |i| self.value(i))
    }

    /// Percentile `p` (fraction 0–1) interpolated like type 7 (module docs); NaN when empty.
    pub fn percentile(&self, p: f64) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        let h = p.clamp(0.0, 1.0) * (self.count - 1) as f64;
        let lo = h.floor() as u64;
        let hi = (lo + 1).min(self.count - 1);
        let (a, b) = (self.at_rank(lo), self.at_rank(hi));
        a + (h - lo as f64) * (b - a)
    }
}
