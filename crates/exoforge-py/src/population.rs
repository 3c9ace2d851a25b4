//! `exoforge.population(…)` and `exoforge.population_merge(…)`: the study's `PopulationSetup`,
//! `run_population` (whole or one shard `I/N`) and `merge`, the calls `exoforge population
//! [--shard I/N --part FILE]` and `exoforge population merge PARTS…` make. Each returns the
//! mergeable part (the CLI's part-file JSON, so parts written by either merge with the other)
//! and the CLI's statistics (`metadata.statistics`: per group, per statistic, per metric),
//! percentile accuracy, coverage and shard, as JSON.

use crate::study_args::{dynamics_mode, exo_spec};
use crate::{detached, input_err, py_err, to_json};
use exoforge_present::tables::population::statistics;
use exoforge_study::core::anthropometry::{BspModel, Sex};
use exoforge_study::core::population::coverage::Capability;
use exoforge_study::core::population::sample::Sampling;
use exoforge_study::population::{
    capability, merge, run_population, PopulationPart, PopulationSetup, SexChoice, Shard,
    SubjectRequest,
};
use exoforge_study::{MotionSpec, Study, StudyError, StudyOptions};
use pyo3::prelude::*;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The CLI's statistics of a part (`exoforge_present::tables::population::statistics`): its
/// notes and metadata (per group, per statistic, per metric; percentile accuracy, coverage,
/// subjects, shard).
fn summary_json(part: &PopulationPart, target: f64) -> Value {
    let table = statistics(part, target);
    json!({"notes": table.notes, "metadata": table.metadata})
}

fn check_coverage(share: f64) -> PyResult<()> {
    if share > 0.0 && share < 1.0 {
        Ok(())
    } else {
        Err(input_err(format!(
            "coverage_share {share}; allowed: 0 < share < 1"
        )))
    }
}

/// An actuator set from `{joint: {check: limit}}`: the study's reader of the CLI's
/// `--actuators` file.
fn capability_from_limits(
    limits: &BTreeMap<String, BTreeMap<String, f64>>,
) -> PyResult<Capability> {
    let v = serde_json::to_value(limits).map_err(|e| input_err(format!("actuators: {e}")))?;
    exoforge_study::population::capability_from_json(&v)
        .map_err(|e| input_err(format!("actuators: {e}")))
}

/// A population run (`exoforge population`), whole or shard `(I, N)`: `part` (the part file's
/// JSON), notes and `metadata` (statistics, percentile accuracy, coverage, subjects, shard).
#[pyfunction]
#[pyo3(signature = (*, subjects=None, sample=None, seed=1, sex="both", male_share=0.5,
    source="nhanes", sampling="lognormal", group_by=None, skip_invalid=false,
    motion="winter-walking".to_string(), cycle_duration_s=None, toe_off_pct=None, mode="dynamic",
    exoskeleton=None, bsp="de-leva", actuators=None, actuators_for=None, coverage_share=0.95,
    shard=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn population(
    py: Python<'_>,
    subjects: Option<PathBuf>,
    sample: Option<u64>,
    seed: u64,
    sex: &str,
    male_share: f64,
    source: &str,
    sampling: &str,
    group_by: Option<String>,
    skip_invalid: bool,
    motion: String,
    cycle_duration_s: Option<f64>,
    toe_off_pct: Option<f64>,
    mode: &str,
    exoskeleton: Option<PathBuf>,
    bsp: &str,
    actuators: Option<BTreeMap<String, BTreeMap<String, f64>>>,
    actuators_for: Option<(String, f64, f64)>,
    coverage_share: f64,
    shard: Option<(u64, u64)>,
    threads: Option<usize>,
) -> PyResult<String> {
    check_coverage(coverage_share)?;
    let shard = shard
        .map(|(i, n)| Shard::new(i, n))
        .transpose()
        .map_err(py_err)?
        .unwrap_or(Shard::WHOLE);
    let study = Study {
        motion: MotionSpec {
            cycle_duration_s,
            toe_off_pct,
            ..MotionSpec::named(motion)
        },
        exoskeleton: exo_spec(exoskeleton),
        options: StudyOptions {
            mode: dynamics_mode(mode)?,
            ..Default::default()
        },
        ..Default::default()
    };
    let model: BspModel = bsp.parse().map_err(|e| input_err(format!("bsp: {e}")))?;
    let sexes = match sex {
        "both" => SexChoice::Both,
        "male" => SexChoice::Male,
        "female" => SexChoice::Female,
        other => {
            return Err(input_err(format!(
                "sex '{other}'; allowed: both, male, female"
            )))
        }
    };
    let ansur = match source {
        "nhanes" => false,
        "ansur" => true,
        other => {
            return Err(input_err(format!(
                "source '{other}'; allowed: nhanes, ansur"
            )))
        }
    };
    let sampling = match sampling {
        "lognormal" => Sampling::LogNormal,
        "empirical" => Sampling::Empirical,
        other => {
            return Err(input_err(format!(
                "sampling '{other}'; allowed: lognormal, empirical"
            )))
        }
    };
    let cap_given = actuators.map(|a| capability_from_limits(&a)).transpose()?;
    let for_person = actuators_for
        .map(|(s, h, m)| {
            s.parse::<Sex>()
                .map(|s| (s, h, m))
                .map_err(|e| input_err(format!("actuators_for: {e}")))
        })
        .transpose()?;
    let result = detached(py, || {
        let setup = PopulationSetup::new(&study, model)?;
        let mut notes = setup.notes.clone();
        let request = SubjectRequest {
            subjects: subjects.as_deref(),
            group_by: group_by.as_deref(),
            skip_invalid,
            sample,
            seed,
            sexes,
            ansur_women: ansur,
            male_share,
            sampling,
        };
        let source = request.source(&mut notes)?;
        let cap = capability(&setup, cap_given.map(|c| (c, "actuators")), for_person)?;
        let run = run_population(&setup, &source, cap, shard, threads, None, &mut |_, _| {})?;
        let mut part = run.part;
        part.notes = notes;
        Ok((part, run.threads, run.elapsed_s))
    })?;
    let (part, threads, elapsed_s) = result;
    let mut out = summary_json(&part, coverage_share);
    out["part"] = json!(part.to_json());
    out["threads"] = json!(threads);
    out["run_time_s"] = json!(elapsed_s);
    to_json(&out)
}

/// Merges the parts (part-file JSON texts) of every shard of one study, in any order: the
/// whole population's part and statistics, as [`population`] returns them.
#[pyfunction]
#[pyo3(signature = (parts, *, coverage_share=0.95))]
pub fn population_merge(
    py: Python<'_>,
    parts: Vec<String>,
    coverage_share: f64,
) -> PyResult<String> {
    check_coverage(coverage_share)?;
    let merged = detached(py, || {
        let parts = parts
            .iter()
            .enumerate()
            .map(|(k, text)| {
                PopulationPart::from_json(text)
                    .map_err(|e| StudyError::input(format!("part {k}: {e}")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        merge(&parts).map_err(|e| {
            let also = e
                .also
                .map_or(String::new(), |k| format!(" (also part {k})"));
            match e.part {
                Some(k) => StudyError::input(format!("part {k}: {}{also}", e.message)),
                None => StudyError::input(e.message),
            }
        })
    })?;
    let mut out = summary_json(&merged, coverage_share);
    out["part"] = json!(merged.to_json());
    to_json(&out)
}

/// Adds the population functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(population, m)?)?;
    m.add_function(wrap_pyfunction!(population_merge, m)?)
}
