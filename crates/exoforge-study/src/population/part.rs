//! Shards of a population and their mergeable partial results.
//!
//! A run of `N` subjects can be split into shards `I/N'` (1 ≤ I ≤ N'): shard I evaluates the
//! contiguous subject indices [⌊(I−1)·N/N'⌋, ⌊I·N/N'⌋), so every subject keeps its index and
//! hence its random stream, and writes a [`PopulationPart`] (JSON, [`PART_FORMAT`] version
//! [`PART_VERSION`]) carrying the study's [`fingerprint`]. [`merge`] checks that the parts are
//! one study's shards, each once and none missing, and adds them up in shard order (so the
//! result does not depend on the order the parts are given in): counts, coverage counts,
//! min/max and the sketch's bucket counts exactly, sums compensated (mean to about one ulp of
//! the single run), M2 by Chan et al. (SD to ~1e-15 relative). Percentiles of a merged result
//! come from the sketch: within [`RELATIVE_ACCURACY`]·|P| of the exact ones.

use super::{Shard, SubjectSource};
use crate::error::StudyError;
use crate::population::PopulationSetup;
use exoforge_core::population::coverage::{Capability, CoverageReport};
use exoforge_core::population::stats::{PopulationStats, Summary, RELATIVE_ACCURACY};
use exoforge_core::population::METRIC_NAMES;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The `format` field of a part file.
pub const PART_FORMAT: &str = "exoforge-population-part";
/// The layout version of a part file; a file of another version is refused.
pub const PART_VERSION: u32 = 1;

/// Subject indices `start..end` of `total`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SubjectRange {
    /// First subject index of the range.
    pub start: u64,
    /// One past the last subject index.
    pub end: u64,
    /// Number of subjects of the whole run.
    pub total: u64,
}

/// The statistics of one shard (or, after [`merge`], of the whole population), with what is
/// needed to check that parts belong together.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PopulationPart {
    /// [`PART_FORMAT`].
    pub format: String,
    /// [`PART_VERSION`].
    pub version: u32,
    /// Version of Exoforge that wrote the part.
    pub exoforge_version: String,
    /// [`fingerprint`] of the study inputs: parts of different studies are not merged.
    pub fingerprint: String,
    /// Which shard of the run this is ([`Shard::WHOLE`] after a merge).
    pub shard: Shard,
    /// The subject indices it covers.
    pub subjects: SubjectRange,
    /// The metrics of every group, in order (units in the names).
    pub metric_names: Vec<String>,
    /// Relative accuracy α of the percentile sketches.
    pub relative_accuracy: f64,
    /// What the run was (model fits, motion, exoskeleton): the first part's, after a merge.
    pub notes: Vec<String>,
    /// Per group and over everyone: each metric's count, sums, extremes and sketch; the
    /// coverage count.
    pub stats: PopulationStats,
}

/// How exact a summary's percentiles are.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum PercentileAccuracy {
    /// From all values, sorted (type 7).
    Exact,
    /// From the DDSketch: |P̂ − P| ≤ relative_accuracy · |P| (values of one sign).
    Sketch {
        /// The sketch's relative accuracy α.
        relative_accuracy: f64,
    },
}

/// The statistics of a run or merged parts, ready to show: per group and over everyone, one
/// [`Summary`] per metric (in the order of `metric_names`), and the coverage.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PopulationSummary {
    /// Number of subjects summarised.
    pub subjects: u64,
    /// The metrics, in the order of every group's summaries (units in the names).
    pub metric_names: Vec<String>,
    /// The fractions (0–1) the summaries' `percentiles` are at.
    pub percentiles: Vec<f64>,
    /// Whether the percentiles are exact or from the sketch.
    pub percentile_accuracy: PercentileAccuracy,
    /// Per group (the sex, or a subjects-file column), one summary per metric.
    pub groups: BTreeMap<String, Vec<Summary>>,
    /// Over everyone, one summary per metric.
    pub all: Vec<Summary>,
    /// How many subjects the actuator set covers (share, 95 % interval, binding check), if given.
    pub coverage: Option<CoverageReport>,
}

/// Largest magnitude of any number in a part's statistics: far above any requirement (N·m, W,
/// J) or sum of squares of 10⁹ subjects' requirements, far below the f64 range (a mean of 1e308
/// gave an infinite SD).
const MAX_PART_NUMBER: f64 = 1e100;

/// The JSON path (below `v`) of the first number in `v` beyond ±[`MAX_PART_NUMBER`], if any.
fn implausible_number(v: &serde_json::Value) -> Option<String> {
    match v {
        serde_json::Value::Number(n) => n
            .as_f64()
            .is_none_or(|x| x.abs() > MAX_PART_NUMBER)
            .then(String::new),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| implausible_number(x).map(|p| format!("[{i}]{p}"))),
        serde_json::Value::Object(o) => o
            .iter()
            .find_map(|(k, x)| implausible_number(x).map(|p| format!(".{k}{p}"))),
        _ => None,
    }
}

impl PopulationPart {
    /// A part of `stats` over `range` of shard `shard` of the study with `fingerprint`.
    pub fn new(
        fingerprint: String,
        shard: Shard,
        range: SubjectRange,
        notes: Vec<String>,
        stats: PopulationStats,
    ) -> Self {
        PopulationPart {
            format: PART_FORMAT.into(),
            version: PART_VERSION,
            exoforge_version: env!("CARGO_PKG_VERSION").into(),
            fingerprint,
            shard,
            subjects: range,
            metric_names: METRIC_NAMES.iter().map(|s| s.to_string()).collect(),
            relative_accuracy: RELATIVE_ACCURACY,
            notes,
            stats,
        }
    }

    /// Whether this part covers every subject (a whole run or merged parts).
    pub fn is_complete(&self) -> bool {
        self.subjects.start == 0 && self.subjects.end == self.subjects.total
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a part serializes") + "\n"
    }

    /// From JSON; checks the format, version, metrics, sketch accuracy and that the counts are
    /// those of the part's subject range.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let head: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
        if head.get("format").and_then(|v| v.as_str()) != Some(PART_FORMAT) {
            return Err(format!(
                "not an Exoforge population part (expected \"format\": \"{PART_FORMAT}\"; write one with `exoforge population … --shard I/N --part FILE`)"
            ));
        }
        let version = head.get("version").and_then(|v| v.as_u64());
        if version != Some(u64::from(PART_VERSION)) {
            return Err(format!(
                "part version {}; this Exoforge reads version {PART_VERSION}",
                version.map_or("missing".to_string(), |v| v.to_string())
            ));
        }
        if let Some(path) = head.get("stats").and_then(implausible_number) {
            return Err(format!(
                "stats{path}: a number beyond ±{MAX_PART_NUMBER:e} (no requirement or sum of its \
                 squares is that large: a damaged or edited part)"
            ));
        }
        let part: PopulationPart =
            serde_json::from_value(head).map_err(|e| format!("bad part: {e}"))?;
        if part.metric_names != METRIC_NAMES {
            return Err("the part's metrics differ from this Exoforge's".into());
        }
        if part.relative_accuracy != RELATIVE_ACCURACY {
            return Err(format!(
                "sketch relative accuracy {}; this Exoforge uses {RELATIVE_ACCURACY}",
                part.relative_accuracy
            ));
        }
        let r = part.subjects;
        if r.total > super::MAX_SUBJECTS {
            return Err(format!(
                "{} subjects; allowed: at most {}",
                r.total,
                super::MAX_SUBJECTS
            ));
        }
        if part.shard.range(r.total) != (r.start..r.end) {
            return Err(format!(
                "subjects {}..{} are not shard {} of {} subjects",
                r.start, r.end, part.shard, r.total
            ));
        }
        let n = part.stats.count();
        if n != r.end - r.start {
            return Err(format!(
                "{n} subjects counted for the {} of range {}..{}",
                r.end - r.start,
                r.start,
                r.end
            ));
        }
        let in_groups = part
            .stats
            .groups
            .values()
            .try_fold(0u64, |a, g| a.checked_add(g.count()));
        let coverage_ok = part.stats.coverage.as_ref().is_none_or(|c| {
            let binding = c
                .binding
                .iter()
                .flatten()
                .try_fold(0u64, |a, &b| a.checked_add(b));
            c.n == n
                && c.covered <= n
                && c.scale.count() == n
                && binding == Some(n)
                && c.failures.iter().flatten().all(|&f| f <= n)
        });
        if in_groups != Some(n) || !coverage_ok || part.stats.by_similarity > n {
            return Err(format!(
                "group or coverage counts do not add up to the part's {n} subjects"
            ));
        }
        Ok(part)
    }

    /// Read a part file; errors name the file.
    pub fn read(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| StudyError::input(format!("{}: {e}", path.display())))?;
        Self::from_json(&text).map_err(|e| StudyError::input(format!("{}: {e}", path.display())))
    }

    /// The statistics at percentiles `ps` (fractions 0–1) and the coverage at `coverage_target`
    /// (0 < share < 1).
    pub fn summary(&self, ps: &[f64], coverage_target: f64) -> PopulationSummary {
        let s = &self.stats;
        let group = |g: &exoforge_core::population::stats::GroupStats| {
            g.metrics.iter().map(|a| a.summary(ps)).collect::<Vec<_>>()
        };
        PopulationSummary {
            subjects: s.count(),
            metric_names: self.metric_names.clone(),
            percentiles: ps.to_vec(),
            percentile_accuracy: if s.percentiles_exact() {
                PercentileAccuracy::Exact
            } else {
                PercentileAccuracy::Sketch {
                    relative_accuracy: self.relative_accuracy,
                }
            },
            groups: s
                .groups
                .iter()
                .map(|(k, g)| (k.clone(), group(g)))
                .collect(),
            all: group(&s.all),
            coverage: s.coverage.as_ref().map(|c| c.report(coverage_target)),
        }
    }
}

/// Why parts cannot be merged: `part` is the index (in the slice given) of the offending part,
/// `also` the index of the part it clashes with (a shard given twice).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct MergeError {
    /// Index of the offending part, if one part is.
    pub part: Option<usize>,
    /// Index of the part it clashes with (the same shard given twice).
    pub also: Option<usize>,
    /// What is wrong, in words.
    pub message: String,
}

fn refuse(part: Option<usize>, message: String) -> MergeError {
    MergeError {
        part,
        also: None,
        message,
    }
}

/// Merge every shard of one study into the whole population's statistics (module docs).
/// Refused: no parts, parts of different studies (fingerprints) or shard counts, a shard given
/// twice, a shard missing.
pub fn merge(parts: &[PopulationPart]) -> Result<PopulationPart, MergeError> {
    let Some(first) = parts.first() else {
        return Err(refuse(None, "no parts to merge".into()));
    };
    let count = first.shard.count;
    let total = first.subjects.total;
    // Shard index → part, sized by the parts given (not by the count a file claims).
    let mut by_index: std::collections::BTreeMap<u64, usize> = Default::default();
    for (k, p) in parts.iter().enumerate() {
        if p.fingerprint != first.fingerprint {
            return Err(refuse(
                Some(k),
                format!(
                    "a part of a different study (fingerprint {} vs {} of the first part): parts of one study only",
                    p.fingerprint, first.fingerprint
                ),
            ));
        }
        if p.shard.count != count || p.subjects.total != total {
            return Err(refuse(
                Some(k),
                format!(
                    "shard {} of {} subjects, but the first part is shard {} of {total}: give the parts of one split",
                    p.shard, p.subjects.total, first.shard
                ),
            ));
        }
        if let Some(&other) = by_index.get(&p.shard.index) {
            return Err(MergeError {
                part: Some(k),
                also: Some(other),
                message: format!("shard {} given twice", p.shard),
            });
        }
        by_index.insert(p.shard.index, k);
    }
    // The first few shard numbers without a part (at most parts + 10 steps).
    let mut given = by_index.keys().copied().peekable();
    let missing: Vec<String> = (1..=count)
        .filter(|i| {
            while given.next_if(|g| g < i).is_some() {}
            given.next_if_eq(i).is_none()
        })
        .take(10)
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        let more = count - by_index.len() as u64 - missing.len() as u64;
        return Err(refuse(
            None,
            format!(
                "shard(s) {}{} missing: merge needs all {count} shards",
                missing.join(", "),
                if more > 0 {
                    format!(" and {more} more")
                } else {
                    String::new()
                }
            ),
        ));
    }
    let mut order = by_index.into_values();
    let k0 = order.next().expect("at least one shard");
    let mut stats = parts[k0].stats.clone();
    for k in order {
        stats
            .merge(&parts[k].stats)
            .map_err(|e| refuse(Some(k), e))?;
    }
    Ok(PopulationPart::new(
        first.fingerprint.clone(),
        Shard::WHOLE,
        SubjectRange {
            start: 0,
            end: total,
            total,
        },
        parts[k0].notes.clone(),
        stats,
    ))
}

/// Read and merge part files; errors name the file.
pub fn merge_files(paths: &[&Path]) -> Result<PopulationPart, StudyError> {
    let parts = paths
        .iter()
        .map(|p| PopulationPart::read(p))
        .collect::<Result<Vec<_>, _>>()?;
    merge(&parts).map_err(|e| {
        let also = e
            .also
            .map_or(String::new(), |k| format!(" (also {})", paths[k].display()));
        match e.part {
            Some(k) => StudyError::input(format!("{}: {}{also}", paths[k].display(), e.message)),
            None => StudyError::input(e.message),
        }
    })
}

/// FNV-1a, 128 bits (Fowler, Noll, Vo): a stable hash of the study inputs (not cryptographic; it
/// guards against merging parts of different runs by mistake).
struct Fnv128(u128);

impl Fnv128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013B;

    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= u128::from(x);
            self.0 = self.0.wrapping_mul(Self::PRIME);
        }
    }

    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }

    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    fn opt(&mut self, x: Option<f64>) {
        match x {
            Some(x) => {
                self.u64(1);
                self.f64(x);
            }
            None => self.u64(0),
        }
    }

    fn str(&mut self, s: &str) {
        self.u64(s.len() as u64);
        self.bytes(s.as_bytes());
    }
}

/// The fingerprint of a population study: a hash of everything that determines its subjects'
/// results — the stride (every leg state, sample duration, support share, ground reaction), the
/// BSP tables, the exoskeleton, the subjects (file rows, or the fitted model with its data,
/// count and seed), the actuator set, the metrics and the sketch accuracy.
pub fn fingerprint(
    setup: &PopulationSetup,
    source: &SubjectSource,
    capability: Option<&Capability>,
) -> String {
    let mut h = Fnv128(Fnv128::OFFSET);
    h.str(PART_FORMAT);
    h.u64(u64::from(PART_VERSION));
    METRIC_NAMES.iter().for_each(|m| h.str(m));
    h.f64(RELATIVE_ACCURACY);
    let c = &setup.cycle;
    h.str(&c.name);
    h.str(&format!("{:?}", c.mode));
    for s in &c.states {
        for k in [s.hip, s.knee, s.ankle, s.trunk, s.hip_x, s.hip_y] {
            [k.q, k.qd, k.qdd].into_iter().for_each(|x| h.f64(x));
        }
    }
    c.shares.iter().for_each(|s| h.opt(*s));
    c.weight_s.iter().for_each(|w| h.f64(*w));
    match &c.ground {
        None => h.u64(0),
        Some(g) => {
            h.u64(1);
            h.f64(g.supported_mass_kg);
            h.f64(g.trial_leg_length_m);
            for r in &g.reactions {
                match r {
                    None => h.u64(0),
                    Some(r) => {
                        h.u64(1);
                        [r.force_n[0], r.force_n[1], r.cop_m[0], r.cop_m[1]]
                            .into_iter()
                            .chain([r.free_moment_nm])
                            .for_each(|x| h.f64(x));
                    }
                }
            }
        }
    }
    h.str(&serde_json::to_string(&setup.tables).expect("tables serialize"));
    h.str(&serde_json::to_string(&setup.exo).expect("exoskeleton serializes"));
    match source {
        SubjectSource::Listed(subjects) => {
            h.str("listed");
            for s in subjects {
                h.u64(s.id);
                h.str(s.sex.name());
                h.f64(s.stature_m);
                h.f64(s.body_mass_kg);
                [s.thigh_m, s.shank_m, s.foot_m]
                    .into_iter()
                    .for_each(|x| h.opt(x));
                h.str(s.group_name());
            }
        }
        SubjectSource::Sampled { model, count, seed } => {
            h.str("sampled");
            h.str(&serde_json::to_string(model).expect("model serializes"));
            for m in model.male.iter().chain(&model.female) {
                for (stature, mass) in &m.rows {
                    h.f64(*stature);
                    h.f64(*mass);
                }
            }
            h.u64(*count);
            h.u64(*seed);
        }
    }
    match capability {
        None => h.u64(0),
        Some(c) => {
            h.u64(1);
            c.limits.iter().flatten().for_each(|x| h.f64(*x));
        }
    }
    format!("{:032x}", h.0)
}
