//! Many people through the study's stride: requirements per subject (streamed in subject
//! order), group statistics, the coverage of an actuator set. Subjects come from a file or are
//! sampled from NHANES/ANSUR; each sampled subject has its own random stream, so the result does
//! not depend on the number of threads. docs/population.md.
//!
//! # Library API (the CLI and the Python package call these)
//! * [`PopulationSetup::new`]`(&Study, BspModel)`: the stride, tables and exoskeleton, once,
//!   and per table the reference person of the similarity law
//!   (`exoforge_core::population::similarity`); [`PopulationSetup::evaluate`] is one subject.
//! * [`fitted_model`] / [`SubjectSource`]: who is evaluated.
//! * [`run_shard`]`(&setup, &source, Option<Capability>, Shard, threads) -> PopulationPart`:
//!   the statistics of shard `I/N` (contiguous subject indices, [`Shard::range`]); [`Shard::WHOLE`]
//!   is a whole run. [`run_population`] is the same with per-subject rows ([`RowWriter`]) and a
//!   progress callback.
//! * [`PopulationPart`]: serde (JSON: [`PopulationPart::to_json`], [`PopulationPart::from_json`],
//!   [`PopulationPart::read`]), versioned, with the study's [`fingerprint`].
//! * [`merge`]`(&[PopulationPart]) -> Result<PopulationPart, MergeError>` (or [`merge_files`]):
//!   every shard of one study, once each, in any order → the whole population's part.
//! * [`PopulationPart::summary`]`(percentiles, coverage_target) -> PopulationSummary`: per group
//!   and over everyone, per metric n, mean, SD, min, max, percentiles, and the coverage; the
//!   summary says whether its percentiles are exact or from the sketch (relative accuracy α).
//!
//! Results are independent of the thread count: subjects are evaluated in fixed chunks of
//! [`CHUNK`] indices, each chunk's statistics gathered in index order and the chunks merged in
//! index order.

use crate::error::StudyError;
use crate::study::{GroundSource, Study};
use exoforge_core::anthropometry::{bundled_table, BspModel, BspTable, Sex};
use exoforge_core::exoskeleton::Exoskeleton;
use exoforge_core::gait::cycle::Cycle;
use exoforge_core::population::coverage::{Capability, CoverageCounter};
use exoforge_core::population::sample::{PopulationModel, Sampling, SexModel};
use exoforge_core::population::similarity::SimilarReference;
use exoforge_core::population::stats::PopulationStats;
use exoforge_core::population::{
    evaluate_subject, evaluate_subject_by_similarity, Scratch, Subject, SubjectResult, JOINTS,
};
use exoforge_io::population_data::{read_subjects, stature_mass_rows, PopulationSource};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::Path;

pub mod json;
mod part;
pub use part::{
    fingerprint, merge, merge_files, MergeError, PercentileAccuracy, PopulationPart,
    PopulationSummary, SubjectRange, PART_FORMAT, PART_VERSION,
};

/// Subjects whose statistics are gathered together, in index order, on one thread; chunks are
/// merged in index order (so the thread count does not change the result).
pub const CHUNK: u64 = 1024;
/// Subjects evaluated per batch (memory bound: one batch of rows at a time; progress after
/// each).
pub const BATCH: u64 = 16 * CHUNK;
/// Most worker threads a run may ask for.
pub const MAX_THREADS: usize = 256;
/// Most subjects one run may hold (≈ 50 min at 6 µs of CPU each on two cores; shard larger
/// studies).
pub const MAX_SUBJECTS: u64 = 1_000_000_000;

/// The stride every subject performs, their tables and exoskeleton.
#[derive(Clone, Debug)]
pub struct PopulationSetup {
    /// The stride every subject performs: leg states, support share and duration per sample.
    pub cycle: Cycle,
    /// Where the stride's ground reaction came from (measured or estimated).
    pub ground: GroundSource,
    /// Male and female tables.
    pub tables: [BspTable; 2],
    /// The exoskeleton every subject wears, if the study has one.
    pub exo: Option<Exoskeleton>,
    /// Per table, the reference person whose torques every proportional subject's follow from
    /// (exoforge_core::population::similarity); none with an exoskeleton.
    pub references: [Option<SimilarReference>; 2],
    /// The stride, ground and exoskeleton, in words.
    pub notes: Vec<String>,
}

impl PopulationSetup {
    /// The study's stride (its person is ignored: every subject is one), with table `bsp`.
    pub fn new(study: &Study, bsp: BspModel) -> Result<Self, StudyError> {
        let (_, cycle, ground, mut notes) = study.prepare_stride()?;
        let named = study.exoskeleton.load()?;
        if let Some(e) = &named {
            // Checked once on a reference leg, so that an error names the file.
            let reference = crate::person::subject_parameters(
                &crate::PersonSpec::default(),
                Sex::Male,
                1.75,
                75.0,
            )?;
            let mut leg = exoforge_core::template::human::leg_chain(&reference.0, None)?;
            e.exoskeleton
                .apply(&mut leg)
                .map_err(|err| StudyError::from(err).context(&e.source))?;
        }
        let exo = named.map(|e| e.exoskeleton);
        if let Some(e) = &exo {
            notes.push(format!(
                "exoskeleton '{}' worn by every subject ({:.3} kg one side, {:.3} kg worn)",
                e.name,
                e.mass_kg(),
                e.worn_mass_kg()
            ));
        }
        let tables = [
            bundled_table(bsp, Sex::Male),
            bundled_table(bsp, Sex::Female),
        ];
        let references = if exo.is_none() {
            let reference = |k: usize, sex| {
                SimilarReference::new(&tables[k], sex, &cycle).map_err(StudyError::internal)
            };
            [
                Some(reference(0, Sex::Male)?),
                Some(reference(1, Sex::Female)?),
            ]
        } else {
            [None, None]
        };
        Ok(PopulationSetup {
            cycle,
            ground,
            tables,
            exo,
            references,
            notes,
        })
    }

    /// The same setup evaluating every subject by its own RNEA (no similarity law): for
    /// comparisons and benchmarks.
    pub fn without_similarity(mut self) -> Self {
        self.references = [None, None];
        self
    }

    /// One subject's requirements: by the similarity law when the subject's chain is a scaled
    /// copy of its table's reference, else by its own RNEA.
    pub fn evaluate(
        &self,
        subject: &Subject,
        scratch: &mut Scratch,
    ) -> Result<SubjectResult, StudyError> {
        let k = usize::from(subject.sex == Sex::Female);
        let table = &self.tables[k];
        match &self.references[k] {
            Some(r) if self.exo.is_none() => {
                evaluate_subject_by_similarity(subject, table, r, &self.cycle, scratch)
            }
            _ => evaluate_subject(subject, table, self.exo.as_ref(), &self.cycle, scratch),
        }
        .map_err(StudyError::input)
    }

    /// The actuator set sized exactly for one person (`--actuators-for`): their own demands over
    /// the stride as every limit.
    pub fn capability_for(
        &self,
        sex: Sex,
        stature_m: f64,
        mass_kg: f64,
    ) -> Result<Capability, StudyError> {
        let r = self.evaluate(
            &Subject::new(0, sex, stature_m, mass_kg),
            &mut Scratch::default(),
        )?;
        Ok(Capability::from_demands(&r.joints, 1.0))
    }
}

/// Which sexes to sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SexChoice {
    /// Men and women (the model's male share).
    Both,
    /// Men only.
    Male,
    /// Women only.
    Female,
}

/// Where the subjects come from.
#[derive(Clone, Debug)]
pub enum SubjectSource {
    /// A subjects file's rows.
    Listed(Vec<Subject>),
    /// `count` subjects sampled from `model` with `seed`.
    Sampled {
        /// The stature–mass model of each sex, the male share and the sampling.
        model: PopulationModel,
        /// Number of subjects.
        count: u64,
        /// Seed of the random streams (subject `i` has its own, from `seed` and `i`).
        seed: u64,
    },
}

impl SubjectSource {
    /// Number of subjects.
    pub fn len(&self) -> u64 {
        match self {
            SubjectSource::Listed(s) => s.len() as u64,
            SubjectSource::Sampled { count, .. } => *count,
        }
    }

    /// True without subjects.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Subject `i`.
    pub fn subject(&self, i: u64) -> Subject {
        match self {
            SubjectSource::Listed(s) => s[i as usize].clone(),
            SubjectSource::Sampled { model, seed, .. } => model.sample(*seed, i),
        }
    }
}

/// Which subjects a population run takes: the rows of a subjects file, or `sample` subjects
/// drawn from the bundled stature–mass data. Exactly one of `subjects` and `sample` is given.
#[derive(Clone, Debug)]
pub struct SubjectRequest<'a> {
    /// A subjects CSV (sex, stature, mass; optional group column).
    pub subjects: Option<&'a Path>,
    /// The subjects file's column that groups the statistics (sampled subjects: by sex).
    pub group_by: Option<&'a str>,
    /// Skip a subjects file's invalid rows (listed in the notes) instead of refusing the file.
    pub skip_invalid: bool,
    /// Number of subjects to sample.
    pub sample: Option<u64>,
    /// Seed of the sampling.
    pub seed: u64,
    /// Which sexes to sample.
    pub sexes: SexChoice,
    /// Women from ANSUR II instead of NHANES.
    pub ansur_women: bool,
    /// Share of men in a sample of both sexes.
    pub male_share: f64,
    /// Log-normal model or resampling of the data.
    pub sampling: Sampling,
}

impl SubjectRequest<'_> {
    /// The subjects, with a note on where they come from (and the fitted models) in `notes`.
    pub fn source(&self, notes: &mut Vec<String>) -> Result<SubjectSource, StudyError> {
        match (self.subjects, self.sample) {
            (Some(path), None) => {
                let f = read_subjects(path, self.group_by, self.skip_invalid)
                    .map_err(|e| StudyError::input(e.to_string()))?;
                let skipped = if f.skipped.is_empty() {
                    String::new()
                } else {
                    let lines: Vec<String> = f.skipped.iter().map(|r| r.line.to_string()).collect();
                    format!(
                        "; {} invalid row(s) skipped (lines {})",
                        f.skipped.len(),
                        lines.join(", ")
                    )
                };
                notes.push(format!(
                    "subjects: {} from {}{skipped}",
                    f.subjects.len(),
                    path.display()
                ));
                Ok(SubjectSource::Listed(f.subjects))
            }
            (None, Some(count)) => {
                if self.group_by.is_some() {
                    return Err(StudyError::input(
                        "group by: applies to a subjects file; sampled subjects are grouped by sex",
                    ));
                }
                if count == 0 {
                    return Err(StudyError::input("sample 0: give at least one subject"));
                }
                let (model, mut fit_notes) =
                    fitted_model(self.sexes, self.ansur_women, self.male_share, self.sampling)?;
                notes.append(&mut fit_notes);
                notes.push(format!("sampled {count} subjects, seed {}", self.seed));
                Ok(SubjectSource::Sampled {
                    model,
                    count,
                    seed: self.seed,
                })
            }
            (None, None) => Err(StudyError::input(
                "subjects: give a subjects file (CSV) or a sample size",
            )),
            (Some(_), Some(_)) => Err(StudyError::input(
                "subjects: give a subjects file or a sample size, not both",
            )),
        }
    }
}

/// The actuator set whose coverage a run counts: one `given` (with the name of where it comes
/// from, a file or an argument, for its messages), or one sized exactly for the person
/// `for_person` (sex, stature m, mass kg), or none; validated.
pub fn capability(
    setup: &PopulationSetup,
    given: Option<(Capability, &str)>,
    for_person: Option<(Sex, f64, f64)>,
) -> Result<Option<Capability>, StudyError> {
    let (cap, from) = match (given, for_person) {
        (None, None) => return Ok(None),
        (Some(_), Some(_)) => {
            return Err(StudyError::input(
                "actuators: give an actuator set or a person to size it for, not both",
            ))
        }
        (Some((c, from)), None) => (c, from.to_string()),
        (None, Some((sex, stature_m, mass_kg))) => (
            setup
                .capability_for(sex, stature_m, mass_kg)
                .map_err(|e| e.context("actuators for"))?,
            "actuators for".to_string(),
        ),
    };
    cap.validate()
        .map_err(|e| StudyError::input(format!("{from}: {e}")))?;
    Ok(Some(cap))
}

/// A population model fitted to the bundled data (NHANES 2017–2020 adults; ANSUR II for women
/// if `ansur_women`), and the notes describing each sex's fit.
pub fn fitted_model(
    sexes: SexChoice,
    ansur_women: bool,
    male_share: f64,
    sampling: Sampling,
) -> Result<(PopulationModel, Vec<String>), StudyError> {
    let fit = |sex: Sex| -> Result<SexModel, StudyError> {
        let src = match (ansur_women, sex) {
            (true, Sex::Female) => PopulationSource::AnsurII,
            _ => PopulationSource::Nhanes,
        };
        let rows = stature_mass_rows(src, sex).map_err(StudyError::internal)?;
        SexModel::fit(&src.describe(sex), rows).map_err(StudyError::internal)
    };
    let male = matches!(sexes, SexChoice::Both | SexChoice::Male)
        .then(|| fit(Sex::Male))
        .transpose()?;
    let female = matches!(sexes, SexChoice::Both | SexChoice::Female)
        .then(|| fit(Sex::Female))
        .transpose()?;
    let notes = male
        .iter()
        .chain(&female)
        .map(|m| {
            format!(
                "model: {} — n {}, stature {:.4} ± {:.4} m, ln mass {:.4} ± {:.4} (median {:.1} kg), r(stature, ln mass) {:.3}; {:?}",
                m.source, m.n, m.stature_mean_m, m.stature_sd_m, m.ln_mass_mean, m.ln_mass_sd,
                m.ln_mass_mean.exp(), m.correlation, sampling
            )
        })
        .collect();
    let model =
        PopulationModel::new(male, female, male_share, sampling).map_err(StudyError::input)?;
    Ok((model, notes))
}

/// Shard `index` of `count` (1 ≤ index ≤ count): the contiguous subject indices
/// [⌊(index−1)·N/count⌋, ⌊index·N/count⌋) of N subjects. Written `I/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ShardData")]
pub struct Shard {
    /// The shard's number, 1-based (`I` of `I/N`).
    pub index: u64,
    /// The number of shards (`N`).
    pub count: u64,
}

#[derive(Deserialize)]
struct ShardData {
    index: u64,
    count: u64,
}

impl TryFrom<ShardData> for Shard {
    type Error = StudyError;

    fn try_from(d: ShardData) -> Result<Self, StudyError> {
        Shard::new(d.index, d.count)
    }
}

impl Shard {
    /// The whole population.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`; 1 ≤ index ≤ count ≤ [`MAX_SUBJECTS`].
    pub fn new(index: u64, count: u64) -> Result<Self, StudyError> {
        if !(1..=MAX_SUBJECTS).contains(&count) || !(1..=count).contains(&index) {
            return Err(StudyError::input(format!(
                "shard {index}/{count}; allowed: I/N with 1 ≤ I ≤ N ≤ {MAX_SUBJECTS}"
            )));
        }
        Ok(Shard { index, count })
    }

    /// The subject indices of this shard of `total` subjects.
    pub fn range(&self, total: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(k) * u128::from(total) / u128::from(self.count)) as u64;
        // Saturating: the fields are public, a hand-made shard 0 gives an empty range.
        at(self.index.saturating_sub(1))..at(self.index)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = StudyError;

    /// `I/N`, e.g. `2/8`.
    fn from_str(s: &str) -> Result<Self, StudyError> {
        let bad = || {
            StudyError::input(format!(
                "shard '{s}'; expected I/N with 1 ≤ I ≤ N (e.g. 2/8)"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(i, n)
    }
}

/// Per-subject rows of a run: each chunk's results are formatted on a worker thread
/// ([`RowWriter::format`], in parallel) and the chunks' bytes written in subject order
/// ([`RowWriter::write`], on the calling thread).
pub trait RowWriter: Sync {
    /// Append the rows of `results` (consecutive subjects, in order) to `out`.
    fn format(&self, results: &[SubjectResult], out: &mut Vec<u8>);
    /// Write formatted rows.
    fn write(&mut self, rows: &[u8]) -> Result<(), StudyError>;
}

/// What a population run gathered, and how.
#[derive(Clone, Debug)]
pub struct PopulationRun {
    /// The statistics of the shard run (the whole population for [`Shard::WHOLE`]).
    pub part: PopulationPart,
    /// Worker threads the run used.
    pub threads: usize,
    /// Wall-clock time of the run (s).
    pub elapsed_s: f64,
}

/// The statistics of shard `shard` of `source` through `setup` on `threads` worker threads (all
/// cores by default): [`run_population`] without rows or progress.
pub fn run_shard(
    setup: &PopulationSetup,
    source: &SubjectSource,
    capability: Option<Capability>,
    shard: Shard,
    threads: Option<usize>,
) -> Result<PopulationPart, StudyError> {
    run_population(
        setup,
        source,
        capability,
        shard,
        threads,
        None,
        &mut |_, _| {},
    )
    .map(|r| r.part)
}

/// Runs the subjects of shard `shard` of `source` through `setup` on `threads` worker threads
/// (all cores by default) in batches of [`BATCH`]; `rows` (if any) receives every result in
/// subject order, `progress(done, total)` is called after every batch (counts within the
/// shard). The part's notes are the setup's.
pub fn run_population(
    setup: &PopulationSetup,
    source: &SubjectSource,
    capability: Option<Capability>,
    shard: Shard,
    threads: Option<usize>,
    mut rows: Option<&mut dyn RowWriter>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<PopulationRun, StudyError> {
    let started = std::time::Instant::now();
    let total = source.len();
    if total > MAX_SUBJECTS {
        return Err(StudyError::input(format!(
            "{total} subjects; allowed: 1 to {MAX_SUBJECTS} in one run"
        )));
    }
    if shard.count > total {
        return Err(StudyError::input(format!(
            "shard {shard}: {} shards of {total} subjects; allowed: at most one shard per subject",
            shard.count
        )));
    }
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        if !(1..=MAX_THREADS).contains(&t) {
            return Err(StudyError::input(format!(
                "threads {t}; allowed: 1 to {MAX_THREADS}"
            )));
        }
        builder = builder.num_threads(t);
    }
    let pool = builder
        .build()
        .map_err(|e| StudyError::internal(format!("thread pool: {e}")))?;
    let fingerprint = fingerprint(setup, source, capability.as_ref());
    let range = shard.range(total);
    let mut stats = PopulationStats::new(capability.map(CoverageCounter::new));
    let want_rows = rows.is_some();
    let mut start = range.start;
    while start < range.end {
        let end = (start + BATCH).min(range.end);
        let chunks: Vec<u64> = (start..end).step_by(CHUNK as usize).collect();
        let formatter: Option<&dyn RowWriter> = rows.as_deref().map(|r| r as &dyn RowWriter);
        let batch: Vec<Result<(PopulationStats, Vec<u8>), StudyError>> = pool.install(|| {
            chunks
                .par_iter()
                .map_init(
                    || (Scratch::default(), Vec::new()),
                    |(scratch, results), &c0| {
                        let c1 = (c0 + CHUNK).min(end);
                        let mut chunk_stats = PopulationStats::new(
                            stats
                                .coverage
                                .as_ref()
                                .map(|c| CoverageCounter::new(c.capability)),
                        );
                        results.clear();
                        for i in c0..c1 {
                            let r = setup.evaluate(&source.subject(i), scratch)?;
                            chunk_stats.push(&r);
                            if want_rows {
                                results.push(r);
                            }
                        }
                        let mut bytes = Vec::new();
                        if let Some(f) = formatter {
                            f.format(results, &mut bytes);
                        }
                        Ok((chunk_stats, bytes))
                    },
                )
                .collect()
        });
        for chunk in batch {
            let (chunk_stats, bytes) = chunk?;
            stats.merge(&chunk_stats).map_err(StudyError::internal)?;
            if let Some(r) = rows.as_deref_mut() {
                r.write(&bytes)?;
            }
        }
        progress(end - range.start, range.end - range.start);
        start = end;
    }
    let part = PopulationPart::new(
        fingerprint,
        shard,
        SubjectRange {
            start: range.start,
            end: range.end,
            total,
        },
        setup.notes.clone(),
        stats,
    );
    Ok(PopulationRun {
        part,
        threads: pool.current_num_threads(),
        elapsed_s: started.elapsed().as_secs_f64(),
    })
}

/// Collects a design result's joints (objects with "joint" and "requirements") anywhere in `v`.
fn design_joints<'a>(v: &'a serde_json::Value, out: &mut Vec<&'a serde_json::Value>) {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            if m.contains_key("joint") && m.contains_key("requirements") {
                out.push(v);
            } else {
                m.values().for_each(|x| design_joints(x, out));
            }
        }
        Value::Array(a) => a.iter().for_each(|x| design_joints(x, out)),
        _ => {}
    }
}

/// An actuator set from JSON, for the CLI's `--actuators FILE` and Python's `actuators=`:
/// - a design result (`exoforge design --format json`, the study's one design JSON): each
///   joint's requirements ÷ its assistance fraction for torques and powers (speeds as they are)
///   — the whole-joint capability its drives were sized for;
/// - or limits per joint, `{"hip": {"peak_torque_Nm": …, "rms_torque_Nm": …,
///   "peak_speed_radps": …, "peak_power_W": …}, "knee": …, "ankle": …}`; an unknown joint or
///   check is refused, a missing one is not limited.
pub fn capability_from_json(v: &serde_json::Value) -> Result<Capability, String> {
    use exoforge_core::population::coverage::CHECKS;
    let mut limits = [[f64::INFINITY; 4]; 3];
    let number = |x: &serde_json::Value, what: &str| {
        x.as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("{what} = {x}: not a finite number"))
    };
    let mut joints = Vec::new();
    design_joints(v, &mut joints);
    if !joints.is_empty() {
        for j in joints {
            let name = j["joint"].as_str().unwrap_or("");
            let Some(k) = JOINTS.iter().position(|n| *n == name) else {
                continue;
            };
            let share = j
                .get("assistance_fraction")
                .and_then(serde_json::Value::as_f64)
                .filter(|a| *a > 0.0)
                .unwrap_or(1.0);
            for (c, key) in CHECKS.iter().enumerate() {
                if let Some(x) = j["requirements"].get(*key) {
                    let x = number(x, &format!("{name}.requirements.{key}"))?;
                    // Torques and powers scale with the assistance; speeds do not.
                    limits[k][c] = if *key == "peak_speed_radps" {
                        x
                    } else {
                        x / share
                    };
                }
            }
        }
    } else {
        let Some(map) = v.as_object() else {
            return Err("expected an object {\"hip\": {…}, \"knee\": {…}, \"ankle\": {…}} or a design result".into());
        };
        for (joint, checks) in map {
            let k = JOINTS
                .iter()
                .position(|n| n == joint)
                .ok_or_else(|| format!("joint '{joint}'; allowed: {}", JOINTS.join(", ")))?;
            let Some(checks) = checks.as_object() else {
                return Err(format!("'{joint}': expected an object of limits"));
            };
            for (check, x) in checks {
                let c = CHECKS
                    .iter()
                    .position(|n| n == check)
                    .ok_or_else(|| format!("{joint}.{check}; allowed: {}", CHECKS.join(", ")))?;
                limits[k][c] = number(x, &format!("{joint}.{check}"))?;
            }
        }
    }
    if limits.iter().flatten().all(|x| x.is_infinite()) {
        return Err("no actuator limits found: expected {\"hip\": {\"peak_torque_Nm\": …, \"rms_torque_Nm\": …, \"peak_speed_radps\": …, \"peak_power_W\": …}, \"knee\": …, \"ankle\": …} or a design result".into());
    }
    Ok(Capability { limits })
}

#[cfg(test)]
mod capability_tests {
    use super::capability_from_json;
    use serde_json::json;

    #[test]
    fn a_design_result_is_its_requirements_over_the_assistance_and_limits_are_checked() {
        // A design joint at 30 % assistance: 30 N·m peak and 12 W power were 30 % of the joint's,
        // the speed is the joint's own.
        let design = json!({"metadata": {"joints": [{"joint": "ankle", "assistance_fraction": 0.3,
            "requirements": {"peak_torque_Nm": 30.0, "rms_torque_Nm": 12.0,
                             "peak_speed_radps": 4.5, "peak_power_W": 90.0}}]}});
        let c = capability_from_json(&design).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b;
        assert!(close(c.limits[2][0], 100.0) && close(c.limits[2][1], 40.0));
        assert!(close(c.limits[2][2], 4.5) && close(c.limits[2][3], 300.0));
        assert!(
            c.limits[0].iter().all(|x| x.is_infinite()),
            "hip not given: not limited"
        );
        let plain = json!({"hip": {"peak_torque_Nm": 90.0}, "knee": {"peak_power_W": 150.0}});
        let c = capability_from_json(&plain).unwrap();
        assert_eq!((c.limits[0][0], c.limits[1][3]), (90.0, 150.0));
        let e = capability_from_json(&json!({"elbow": {}})).unwrap_err();
        assert!(e.contains("elbow") && e.contains("hip, knee, ankle"), "{e}");
        let e = capability_from_json(&json!({"hip": {"torque": 1.0}})).unwrap_err();
        assert!(
            e.contains("hip.torque") && e.contains("peak_torque_Nm"),
            "{e}"
        );
        let e = capability_from_json(&json!({"hip": {"peak_torque_Nm": "a lot"}})).unwrap_err();
        assert!(e.contains("hip.peak_torque_Nm"), "{e}");
    }
}
