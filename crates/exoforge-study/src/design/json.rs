//! A design run as JSON, in one layout for every front end (the CLI's `--format json`
//! metadata, Python's `design(…)`, the web page's exports): settings, catalog, the mass-feedback
//! history, per joint the requirements, the chosen parts with every check, the top candidates,
//! the Pareto front and the ratio study, and the practitioner's summary. Units in every key.

use super::DesignRun;
use exoforge_core::sizing::{Candidate, CheckId, Evaluation, Requirements};
use serde_json::{json, Map, Value};

/// A finite number, else `null`.
pub fn num(v: Option<f64>) -> Value {
    v.filter(|x| x.is_finite())
        .map_or(Value::Null, |x| json!(x))
}

/// Every check of an evaluation.
pub fn checks_json(e: &Evaluation) -> Value {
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

/// A joint's requirements, units in the keys.
pub fn requirements_json(r: &Requirements) -> Value {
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

/// The run's JSON (the CLI's `metadata`).
pub fn metadata(d: &DesignRun) -> Map<String, Value> {
    let finals = d.final_evaluations();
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
    let joints: Vec<Value> = d
        .model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let sel = &out.iterations[out.verified_in].selections[k];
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
            json!({
                "joint": j.name,
                "assistance_fraction": j.assistance_fraction,
                "safety_factor": j.safety_factor,
                "requirements": requirements_json(&d.requirements[k].with_design),
                "requirements_without_actuators": requirements_json(&d.requirements[k].without_actuators),
                "requirements_without_exoskeleton": requirements_json(&d.requirements[k].bare),
                "chosen": out.design[k].map(|c| {
                    let mut v = cand(&c);
                    if let Some(e) = finals[k] {
                        v["checks"] = checks_json(&e);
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
    m.insert(
        "practitioner_summary".into(),
        serde_json::to_value(d.summary(&d.options.energy)).unwrap_or(Value::Null),
    );
    m.insert("run_time_s".into(), json!(d.elapsed_s));
    m
}
