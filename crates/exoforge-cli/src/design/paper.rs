//! `exoforge design --method kavalieros2022`: the paper's method (eq. (1)–(4) as printed over
//! the motion's angles, peak + one SD, nominal torque × 160 ≥ it, the motor's mass as the
//! actuator mass, steps A → B repeated until the choice is stable) beside Exoforge's dynamic
//! result for the same person, exoskeleton and motion.

use super::DesignRun;
use crate::error::CliError;
use crate::report::{Cell, Report};
use exoforge_study::design::paper::paper_design;
use serde_json::json;

pub fn report(d: &DesignRun, ratio: f64) -> Result<Report, CliError> {
    let paper = paper_design(d, ratio)?;
    let m = &d.model;
    let person = &m.prepared.person;
    let specs = &d.parts.motor_specs;
    let gears = &d.parts.gearbox_specs;
    let (frame_kg, iterations, stable, paper_gear) = (
        paper.frame_kg,
        paper.iterations,
        paper.stable,
        paper.paper_gear,
    );
    let columns = [
        "joint",
        "paper_peak_NmN",
        "paper_sd_NmN",
        "paper_requirement_NmN",
        "paper_motor",
        "paper_nominal_x_ratio_Nm",
        "paper_motor_mass_kg",
        "dynamic_peak_torque_Nm",
        "dynamic_rms_torque_Nm",
        "dynamic_choice",
        "dynamic_mass_kg",
        "paper_choice_under_dynamic_checks",
    ]
    .map(String::from)
    .to_vec();
    let mut r = Report::new(
        format!(
            "kavalieros2022 replication beside Exoforge's dynamic design: {}",
            m.prepared.motion.motion().name
        ),
        columns,
    );
    r.notes = m.notes.clone();
    r.note(format!(
        "paper side: eq. (1)–(4) as printed (static, Table 5 as printed, θ read as segment angles), person {} {} m {} kg, exoskeleton frame {:.2} kg + the chosen motors' masses; requirement = peak + one SD of |T| over the cycle's samples (the paper's SD is over its subjects); a motor suffices if nominal torque × {ratio} ≥ it (no efficiency, speed, inertia, thermal or gearbox check); the lightest such motor is taken and steps A → B repeated: {} after {iterations} passes",
        person.sex.map_or("—", |s| s.name()), person.stature_m.unwrap_or(f64::NAN), person.body_mass_kg, frame_kg,
        if stable { "stable" } else { "NOT stable" }
    ));
    r.note("as printed, eq. (1) gives every segment the whole body mass plus a share of the frame (m = t_m + m_ex × Coef), so these requirements are far above the paper's own Figure 13 values (docs/kavalieros2022.md)");
    r.note("units: the paper's sums add N·m and N (its actuator terms m·g·sin θ have no lever arm): the paper_* columns are those sums, not torques");
    r.note(format!(
        "dynamic side: Exoforge's design of the same inputs (docs/design.md); the paper's choice is then checked with {} and the dynamic demand carrying the dynamic design",
        paper_gear.map_or("no gearbox of that ratio in the catalog".to_string(), |g| gears[g].key.clone())
    ));
    let out = &d.outcome;
    let finals = d.final_evaluations();
    let mut meta = Vec::new();
    for (k, (j, p)) in m.joints.iter().zip(&paper.picks).enumerate() {
        let req = &d.requirements[k].with_design;
        let dynamic = out.design[k];
        let under = match &p.failed_under_dynamic_checks {
            None => "—".to_string(),
            Some(f) if f.is_empty() => "passes every check".to_string(),
            Some(f) => format!("rejected by {}", f.join(", ")),
        };
        r.push(vec![
            j.name.clone().into(),
            p.requirement.peak_nm.into(),
            p.requirement.sd_nm.into(),
            p.requirement.requirement_nm.into(),
            p.motor.map_or(Cell::from("none suffices"), |i| {
                Cell::from(specs[i].key.clone())
            }),
            p.motor
                .and_then(|i| specs[i].continuous_torque_nm.map(|t| t * ratio))
                .into(),
            p.motor.and_then(|i| specs[i].mass_kg).into(),
            req.peak_torque_nm.into(),
            req.rms_torque_nm.into(),
            dynamic.map_or(Cell::from("none passes"), |c| {
                Cell::from(d.parts.candidate_name(&c))
            }),
            dynamic.and_then(|c| c.mass_kg).into(),
            under.clone().into(),
        ]);
        meta.push(json!({
            "joint": j.name,
            "paper": {"peak": p.requirement.peak_nm, "sd": p.requirement.sd_nm, "requirement": p.requirement.requirement_nm,
                      "motor": p.motor.map(|i| specs[i].key.clone())},
            "dynamic": {"peak_torque_Nm": req.peak_torque_nm, "rms_torque_Nm": req.rms_torque_nm,
                        "choice": dynamic.map(|c| d.parts.candidate_name(&c)),
                        "min_margin": finals[k].map(|e| e.min_margin()).filter(|x| x.is_finite())},
            "paper_choice_under_dynamic_checks": under,
        }));
    }
    r.metadata
        .insert("kavalieros2022".into(), serde_json::Value::Array(meta));
    r.metadata
        .insert("paper_iterations".into(), json!(iterations));
    r.metadata.insert("paper_stable".into(), json!(stable));
    Ok(r)
}
