//! `exoforge.population(…)`: the study's `PopulationSetup` and `run_population`, the calls
//! `exoforge population` makes, with the CLI's statistics (`metadata.statistics`: per group,
//! per statistic, per metric) and coverage (`metadata.coverage`) as JSON.

use crate::study_args::{dynamics_mode, exo_spec};
use crate::{detached, input_err, to_json};
use exoforge_study::core::anthropometry::{BspModel, Sex};
use exoforge_study::core::population::coverage::{Capability, CoverageCounter, CHECKS};
use exoforge_study::core::population::sample::Sampling;
use exoforge_study::core::population::stats::GroupStats;
use exoforge_study::core::population::{Scratch, Subject, JOINTS, METRIC_NAMES};
use exoforge_study::io::population_data::read_subjects;
use exoforge_study::population::{
    fitted_model, run_population, PopulationSetup, SexChoice, SubjectSource,
};
use exoforge_study::{MotionSpec, Study, StudyError, StudyOptions};
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The CLI's percentiles of every statistics block.
const PERCENTILES: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// The CLI's statistics: per group (and `all`), per statistic (N, mean, SD, min, max, P5…P95,
/// covering P…, paper rule max + SD), per metric.
fn statistics(groups: &BTreeMap<String, GroupStats>, all: &GroupStats, target: f64) -> Value {
    let mut out = Map::new();
    for (name, g) in groups
        .iter()
        .map(|(k, v)| (k.as_str(), v))
        .chain([("all", all)])
    {
        let mut ps = PERCENTILES.to_vec();
        ps.push(target);
        let sums: Vec<_> = g.metrics.iter().map(|a| a.summary(&ps)).collect();
        let mut rows: Vec<(String, Vec<Value>)> = vec![
            ("N".into(), sums.iter().map(|s| json!(s.n)).collect()),
            ("mean".into(), sums.iter().map(|s| json!(s.mean)).collect()),
            ("SD".into(), sums.iter().map(|s| json!(s.sd)).collect()),
            ("min".into(), sums.iter().map(|s| json!(s.min)).collect()),
            ("max".into(), sums.iter().map(|s| json!(s.max)).collect()),
        ];
        for (k, p) in PERCENTILES.iter().enumerate() {
            rows.push((
                format!("P{}", (p * 100.0).round()),
                sums.iter().map(|s| json!(s.percentiles[k])).collect(),
            ));
        }
        rows.push((
            format!("covering P{}", target * 100.0),
            sums.iter()
                .map(|s| json!(s.percentiles[PERCENTILES.len()]))
                .collect(),
        ));
        rows.push((
            "paper rule max + SD".into(),
            sums.iter().map(|s| json!(s.max + s.sd)).collect(),
        ));
        let block: Map<String, Value> = rows
            .into_iter()
            .map(|(stat, values)| {
                (
                    stat,
                    Value::Object(
                        METRIC_NAMES
                            .iter()
                            .map(|k| k.to_string())
                            .zip(values)
                            .collect(),
                    ),
                )
            })
            .collect();
        out.insert(name.to_string(), Value::Object(block));
    }
    Value::Object(out)
}

/// The CLI's coverage summary of an actuator set.
fn coverage(c: &CoverageCounter, target: f64) -> Value {
    let cr = c.report(target);
    let failures: Map<String, Value> = JOINTS
        .iter()
        .enumerate()
        .flat_map(|(j, name)| {
            CHECKS
                .iter()
                .enumerate()
                .map(move |(k, check)| (format!("{name}_{check}"), json!(cr.failures[j][k])))
        })
        .collect();
    json!({
        "n": cr.n,
        "covered": cr.covered,
        "share": cr.share,
        "ci95": [cr.ci95_low, cr.ci95_high],
        "binding_check": cr.binding_check,
        "failures": failures,
        "target_share": cr.target_share,
        "scale_for_target": cr.scale_for_target,
        "limits": c.capability.limits.iter().map(|l| l.map(|x| if x.is_finite() { json!(x) } else { Value::Null })).collect::<Vec<_>>(),
    })
}

/// An actuator set from a dict-like JSON text `{joint: {check: limit}}` (the CLI's
/// `--actuators` file without the design-result form).
fn capability_from_limits(
    limits: &BTreeMap<String, BTreeMap<String, f64>>,
) -> PyResult<Capability> {
    let mut out = [[f64::INFINITY; 4]; 3];
    for (joint, checks) in limits {
        let j = JOINTS.iter().position(|n| n == joint).ok_or_else(|| {
            input_err(format!(
                "actuators: joint '{joint}'; allowed: {}",
                JOINTS.join(", ")
            ))
        })?;
        for (check, x) in checks {
            let k = CHECKS.iter().position(|c| c == check).ok_or_else(|| {
                input_err(format!(
                    "actuators['{joint}']: '{check}'; allowed: {}",
                    CHECKS.join(", ")
                ))
            })?;
            out[j][k] = *x;
        }
    }
    Ok(Capability { limits: out })
}

/// A population run (`exoforge population`): notes and `metadata` (statistics, coverage,
/// subjects) as JSON.
#[pyfunction]
#[pyo3(signature = (*, subjects=None, sample=None, seed=1, sex="both", male_share=0.5,
    source="nhanes", sampling="lognormal", group_by=None, skip_invalid=false,
    motion="winter-walking".to_string(), cycle_duration_s=None, toe_off_pct=None, mode="dynamic",
    exoskeleton=None, bsp="de-leva", actuators=None, actuators_for=None, coverage_share=0.95,
    threads=None))]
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
    threads: Option<usize>,
) -> PyResult<String> {
    if !(coverage_share > 0.0 && coverage_share < 1.0) {
        return Err(input_err(format!(
            "coverage_share {coverage_share}; allowed: 0 < share < 1"
        )));
    }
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
        let source = match (&subjects, sample) {
            (Some(path), None) => {
                let f = read_subjects(path, group_by.as_deref(), skip_invalid)
                    .map_err(|e| StudyError::input(e.to_string()))?;
                notes.push(format!(
                    "subjects: {} from {}",
                    f.subjects.len(),
                    path.display()
                ));
                SubjectSource::Listed(f.subjects)
            }
            (None, Some(n)) => {
                if group_by.is_some() {
                    return Err(StudyError::input(
                        "--group-by applies to a --subjects file; sampled subjects are grouped by sex",
                    ));
                }
                if n == 0 {
                    return Err(StudyError::input("--sample 0: give at least one subject"));
                }
                let (model, mut fit_notes) = fitted_model(sexes, ansur, male_share, sampling)?;
                notes.append(&mut fit_notes);
                notes.push(format!("sampled {n} subjects, seed {seed}"));
                SubjectSource::Sampled {
                    model,
                    count: n,
                    seed,
                }
            }
            (None, None) => {
                return Err(StudyError::input("give --subjects FILE.csv or --sample N"))
            }
            (Some(_), Some(_)) => {
                return Err(StudyError::input("give --subjects or --sample, not both"))
            }
        };
        let cap = match (cap_given, for_person) {
            (None, None) => None,
            (Some(_), Some(_)) => {
                return Err(StudyError::input(
                    "give --actuators or --actuators-for, not both",
                ))
            }
            (Some(c), None) => Some(c),
            (None, Some((sex, h, m))) => {
                let r = setup
                    .evaluate(&Subject::new(0, sex, h, m), &mut Scratch::default())
                    .map_err(|e| e.context("--actuators-for"))?;
                Some(Capability::from_demands(&r.joints, 1.0))
            }
        };
        if let Some(c) = &cap {
            c.validate().map_err(StudyError::input)?;
        }
        let run = run_population(
            &setup,
            &source,
            cap,
            threads,
            &mut |_| Ok(()),
            &mut |_, _| {},
        )?;
        Ok((run, notes))
    })?;
    let (run, notes) = result;
    let mut metadata = Map::new();
    metadata.insert(
        "statistics".into(),
        statistics(&run.groups, &run.all, coverage_share),
    );
    if let Some(c) = &run.coverage {
        metadata.insert("coverage".into(), coverage(c, coverage_share));
    }
    metadata.insert("subjects".into(), json!(run.subjects));
    metadata.insert("run_time_s".into(), json!(run.elapsed_s));
    to_json(&json!({
        "notes": notes,
        "threads": run.threads,
        "metadata": metadata,
    }))
}

/// Adds the population functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(population, m)?)
}
