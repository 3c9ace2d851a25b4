//! `exoforge.design(…)`: the study's `design_from_file`, the call `exoforge design` makes,
//! presented in the CLI's JSON layout (`rows` as its table, `metadata` as its metadata) so that
//! the two compare structurally.

use crate::{detached, input_err, to_json};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::core::sizing::{Candidate, CheckId, Evaluation, RankBy, Requirements};
use exoforge_study::design::{design_from_file, DesignRun};
use exoforge_study::io::design_toml::DesignFile;
use exoforge_study::StudyError;
use pyo3::prelude::*;
use serde_json::{json, Map, Value};
use std::path::PathBuf;

fn num(v: Option<f64>) -> Value {
    v.filter(|x| x.is_finite())
        .map_or(Value::Null, |x| json!(x))
}

/// Every check of an evaluation: name, value, limit, margin, unit, status, missing, note.
fn checks_json(e: &Evaluation) -> Value {
    Value::Array(
        e.checks
            .iter()
            .map(|c| {
                json!({
                    "name": c.name,
                    "value": num(c.value),
                    "limit": num(c.limit),
                    "margin": num(c.margin),
                    "unit": c.unit,
                    "status": serde_json::to_value(c.status).unwrap_or(Value::Null),
                    "missing": c.missing,
                    "note": c.note,
                })
            })
            .collect(),
    )
}

fn requirements_json(r: &Requirements) -> Value {
    json!({
        "peak_torque_Nm": r.peak_torque_nm,
        "rms_torque_Nm": r.rms_torque_nm,
        "cube_mean_torque_Nm": r.cube_mean_torque_nm,
        "peak_speed_radps": r.peak_speed_radps,
        "mean_speed_radps": r.mean_speed_radps,
        "peak_power_W": r.peak_power_w,
        "mean_abs_power_W": r.mean_abs_power_w,
        "mean_power_W": r.mean_power_w,
        "positive_work_J": r.positive_work_j,
        "negative_work_J": r.negative_work_j,
        "hold_torque_Nm": r.hold_torque_nm,
        "cycle_duration_s": r.cycle_duration_s,
    })
}

/// One row per design joint, the CLI's table columns.
fn rows(d: &DesignRun, finals: &[Option<Evaluation>]) -> Vec<Value> {
    let out = &d.outcome;
    d.model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let req = d.with_design[k].requirements();
            let sel = &out.iterations[out.verified_in].selections[k];
            let c = out.design[k];
            let e = finals[k].as_ref();
            let (motor, gearbox) = match c {
                Some(c) => (
                    json!(d.parts.motor_specs[c.motor].key),
                    json!(c
                        .gearbox
                        .map_or("(integrated)".to_string(), |g| d.parts.gearbox_specs[g]
                            .key
                            .clone())),
                ),
                None => (json!("NONE PASSES"), Value::Null),
            };
            json!({
                "joint": j.name,
                "assistance_fraction": j.assistance_fraction,
                "safety_factor": j.safety_factor,
                "peak_torque_Nm": req.peak_torque_nm,
                "rms_torque_Nm": req.rms_torque_nm,
                "cube_mean_torque_Nm": req.cube_mean_torque_nm,
                "peak_speed_radps": req.peak_speed_radps,
                "mean_speed_radps": req.mean_speed_radps,
                "peak_power_W": req.peak_power_w,
                "positive_work_J": req.positive_work_j,
                "negative_work_J": req.negative_work_j,
                "hold_torque_Nm": req.hold_torque_nm,
                "motor": motor,
                "gearbox": gearbox,
                "ratio": c.map(|c| c.ratio),
                "mass_kg": c.and_then(|c| c.mass_kg),
                "price": c.and_then(|c| c.price),
                "min_margin": e.map(|e| e.min_margin()).filter(|m| m.is_finite()),
                "limiting_check": e.and_then(|e| e.limiting().map(|l| l.name)),
                "candidates": sel.candidates.len(),
                "passed": sel.passed(),
            })
        })
        .collect()
}

/// The CLI's `design --format json` metadata (settings, catalog, mass feedback, joints).
fn metadata(d: &DesignRun, finals: &[Option<Evaluation>]) -> Map<String, Value> {
    let out = &d.outcome;
    let mut m = Map::new();
    m.insert(
        "settings".into(),
        serde_json::to_value(&d.settings).unwrap_or(Value::Null),
    );
    m.insert("catalog".into(), json!(d.parts.source));
    m.insert(
        "mass_feedback".into(),
        json!({
            "status": serde_json::to_value(out.status).unwrap_or(Value::Null),
            "iterations": out.iterations.len(),
            "verified": out.verified,
            "verified_in_iteration": out.verified_in,
            "history": out.iterations.iter().enumerate().map(|(i, it)| json!({
                "iteration": i,
                "carried": it.carried.iter().map(|c| c.map(|c| d.parts.candidate_name(&c))).collect::<Vec<_>>(),
                "chosen": it.chosen.iter().map(|c| c.map(|c| d.parts.candidate_name(&c))).collect::<Vec<_>>(),
                "peak_torque_Nm": it.profiles.iter().map(|p| p.requirements().peak_torque_nm).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        }),
    );
    let cand = |c: &Candidate| {
        json!({
            "name": d.parts.candidate_name(c),
            "motor": d.parts.motor_specs[c.motor].key,
            "gearbox": c.gearbox.map(|g| d.parts.gearbox_specs[g].key.clone()),
            "ratio": c.ratio,
            "mass_kg": num(c.mass_kg),
            "price": num(c.price),
            "min_margin": num(Some(c.min_margin)),
        })
    };
    let joints: Vec<Value> = d
        .model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let sel = &out.iterations[out.verified_in].selections[k];
            json!({
                "joint": j.name,
                "assistance_fraction": j.assistance_fraction,
                "safety_factor": j.safety_factor,
                "requirements": requirements_json(&d.with_design[k].requirements()),
                "requirements_without_actuators": requirements_json(&d.without_actuators[k].requirements()),
                "requirements_without_exoskeleton": requirements_json(&d.bare[k].requirements()),
                "chosen": out.design[k].map(|c| {
                    let mut v = cand(&c);
                    if let Some(e) = &finals[k] {
                        v["checks"] = checks_json(e);
                        v["reflected_inertia_kgm2"] = num(e.reflected_inertia_kgm2);
                        v["rms_motor_torque_Nm"] = json!(e.rms_motor_torque_nm);
                        v["peak_motor_torque_Nm"] = json!(e.peak_motor_torque_nm);
                        v["peak_motor_speed_radps"] = json!(e.peak_motor_speed_radps);
                    }
                    v
                }),
                "candidates": sel.candidates.len(),
                "passed": sel.passed(),
                "rejected_by": CheckId::ALL.iter().zip(sel.rejected_counts)
                    .map(|(id, n)| (id.name().to_string(), json!(n))).collect::<Map<_, _>>(),
                "top": sel.top(d.options.top_k).map(cand).collect::<Vec<_>>(),
                "pareto_front": sel.pareto().iter().map(|&i| cand(&sel.candidates[i])).collect::<Vec<_>>(),
                "ratio_study": d.ratio_studies[k].iter().map(|st| json!({
                    "motor": st.motor,
                    "band": st.band.map(|(a, b)| json!([a, b])),
                    "contiguous": st.contiguous,
                    "optimum_ratio": st.optimum_ratio,
                    "optimum_rms_torque_Nm": st.optimum_rms_torque_nm,
                    "optimum_passes": st.optimum_passes,
                    "limiting_below": st.limiting_below,
                    "limiting_above": st.limiting_above,
                    "catalog_gearboxes_in_band": d.parts.gearbox_specs.iter().filter(|g| st.contains(g.ratio)).count(),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    m.insert("joints".into(), Value::Array(joints));
    m.insert("run_time_s".into(), json!(d.elapsed_s));
    m
}

/// A drivetrain design (`exoforge design`): title, notes, `rows` (one per joint, the CLI's
/// columns) and `metadata` (the CLI's), as JSON.
#[pyfunction]
#[pyo3(signature = (*, config=None, catalog=None, bundled=false, strict_data=false,
    allow_uncertain_identity=false, rank_by=None, top_k=None))]
#[allow(clippy::too_many_arguments)]
pub fn design(
    py: Python<'_>,
    config: Option<PathBuf>,
    catalog: Option<PathBuf>,
    bundled: bool,
    strict_data: bool,
    allow_uncertain_identity: bool,
    rank_by: Option<&str>,
    top_k: Option<usize>,
) -> PyResult<String> {
    let rank_by = match rank_by {
        None => None,
        Some("mass") => Some(RankBy::Mass),
        Some("price") => Some(RankBy::Price),
        Some("margin") => Some(RankBy::Margin),
        Some(other) => {
            return Err(input_err(format!(
                "rank_by '{other}'; allowed: mass, price, margin"
            )))
        }
    };
    let policy = DataPolicy {
        use_derived: !strict_data,
        allow_identity_uncertain: allow_uncertain_identity,
    };
    let d = detached(py, || {
        let cfg = match &config {
            Some(p) => DesignFile::read(p).map_err(|e| StudyError::input(e.0))?,
            None => DesignFile::default(),
        };
        design_from_file(
            &cfg,
            config.as_deref(),
            CatalogChoice::from_args(catalog.clone(), bundled)?,
            policy,
            rank_by,
            top_k,
            &|_, _, _| {},
        )
    })?;
    let finals = d.final_evaluations();
    to_json(&json!({
        "title": format!(
            "Drivetrain design: {} on {} ({})",
            d.model.exo.name,
            d.model.prepared.motion.motion().name,
            d.model.exo_name
        ),
        "notes": d.model.notes,
        "rows": rows(&d, &finals),
        "metadata": metadata(&d, &finals),
    }))
}
