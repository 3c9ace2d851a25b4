//! The drivetrain design (`exoforge design`, `exoforge.design`): the per-joint table with its
//! notes, and the practitioner's summary as lines.

use crate::table::{Cell, Table};
use exoforge_study::core::sizing::{CheckId, CheckStatus, LoopStatus, RankBy, RotorInertiaPolicy};
use exoforge_study::design::json as design_json;
use exoforge_study::design::summary::{MassItem, PractitionerSummary};
use exoforge_study::design::DesignRun;

/// The design's table: one row per joint (requirement, chosen motor and gearbox, ratio, mass,
/// price, smallest margin, limiting check, candidates, passing ones), notes on the catalog, the
/// data policy, the drive, the mass-feedback loop, each joint's margins, rejections, top
/// candidates, torques with and without the actuators, derived figures and ratio study, and
/// the practitioner's summary; metadata: the study's design JSON.
pub fn summary(d: &DesignRun) -> Table {
    let columns = [
        "joint",
        "assistance_fraction",
        "safety_factor",
        "peak_torque_Nm",
        "rms_torque_Nm",
        "cube_mean_torque_Nm",
        "peak_speed_radps",
        "mean_speed_radps",
        "peak_power_W",
        "positive_work_J",
        "negative_work_J",
        "hold_torque_Nm",
        "motor",
        "gearbox",
        "ratio",
        "mass_kg",
        "price",
        "min_margin",
        "limiting_check",
        "candidates",
        "passed",
    ]
    .map(String::from)
    .to_vec();
    let mut r = Table::new(
        format!(
            "Drivetrain design: {} on {} ({})",
            d.model.exo.name,
            d.model.prepared.motion.motion().name,
            d.model.exo_name
        ),
        columns,
    );
    r.notes = d.model.notes.clone();
    r.note(format!(
        "catalog: {}: {} motors, {} gearboxes",
        d.parts.source,
        d.parts.motors.len(),
        d.parts.gearboxes.len()
    ));
    r.note(format!(
        "data: {}; rows of uncertain identity {}{}",
        if d.parts.policy.use_derived {
            "sourced and derived figures (each derived one flagged below with its rule; --strict-data for sourced only)"
        } else {
            "sourced figures only (--strict-data)"
        },
        if d.parts.policy.allow_identity_uncertain {
            "considered (--allow-uncertain-identity)"
        } else {
            "skipped"
        },
        if d.parts.excluded.is_empty() {
            String::new()
        } else {
            format!(" — left out: {}", d.parts.excluded.join(", "))
        }
    ));
    let s = &d.settings;
    r.note(format!(
        "drive: supply {} V, driver current limit {} A, peak ≤ {} × stall torque, ambient {:.1} °C, impact factor {}, required life L10 {} h, gear efficiency where the catalog has none {}, missing rotor inertia: {}, housing {} kg, reflected inertia ≤ {} × the limb's own about the joint",
        s.supply_voltage_v, s.driver_current_limit_a, s.stall_torque_fraction,
        s.ambient_temperature_k - 273.15, s.impact_factor, s.required_life_l10_h,
        s.default_gear_efficiency,
        match s.rotor_inertia_policy {
            RotorInertiaPolicy::Reject => "reject",
            RotorInertiaPolicy::Ignore => "ignore (taken as 0)",
        },
        s.housing_mass_kg, s.max_reflected_inertia_ratio
    ));
    let out = &d.outcome;
    let status = match out.status {
        LoopStatus::Converged => format!("converged after {} iterations", out.iterations.len()),
        LoopStatus::Oscillating { period } => format!(
            "OSCILLATING with period {period} after {} iterations: the heaviest choice of the cycle is taken",
            out.iterations.len()
        ),
        LoopStatus::MaxIterations => format!(
            "did NOT converge in {} iterations (the last choice is reported)",
            out.iterations.len()
        ),
    };
    r.note(format!(
        "mass feedback: {status}; the design {} every check with its own mass on the model",
        if out.verified {
            "passes"
        } else {
            "does NOT pass"
        }
    ));
    let finals = d.final_evaluations();
    for (k, j) in d.model.joints.iter().enumerate() {
        let req = &d.requirements[k].with_design;
        let sel = &out.iterations[out.verified_in].selections[k];
        let c = out.design[k];
        let e = finals[k];
        let (motor, gearbox) = match c {
            Some(c) => (
                Cell::from(d.parts.motor_specs[c.motor].key.clone()),
                c.gearbox.map_or(Cell::from("(integrated)"), |g| {
                    Cell::from(d.parts.gearbox_specs[g].key.clone())
                }),
            ),
            None => (Cell::from("NONE PASSES"), Cell::Empty),
        };
        r.push(vec![
            j.name.clone().into(),
            j.assistance_fraction.into(),
            j.safety_factor.into(),
            req.peak_torque_nm.into(),
            req.rms_torque_nm.into(),
            req.cube_mean_torque_nm.into(),
            req.peak_speed_radps.into(),
            req.mean_speed_radps.into(),
            req.peak_power_w.into(),
            req.positive_work_j.into(),
            req.negative_work_j.into(),
            req.hold_torque_nm.into(),
            motor,
            gearbox,
            c.map(|c| c.ratio).into(),
            c.and_then(|c| c.mass_kg).into(),
            c.and_then(|c| c.price).into(),
            e.map(|e| e.min_margin()).filter(|m| m.is_finite()).into(),
            e.and_then(|e| e.limiting().map(|l| l.name.to_string()))
                .map_or(Cell::Empty, Cell::from),
            sel.candidates.len().into(),
            sel.passed().into(),
        ]);
        if let Some(e) = e {
            let margins: Vec<String> = e
                .checks
                .iter()
                .filter(|c| matches!(c.status, CheckStatus::Pass | CheckStatus::Fail))
                .filter_map(|c| c.margin.map(|m| format!("{} {:.3}", c.name, m)))
                .collect();
            r.note(format!("{} margins: {}", j.name, margins.join(", ")));
            let unchecked: Vec<&str> = e
                .checks
                .iter()
                .filter(|c| c.status == CheckStatus::NotChecked)
                .map(|c| c.name)
                .collect();
            if !unchecked.is_empty() {
                r.note(format!(
                    "{}: not checked (the catalog lacks the figures): {}",
                    j.name,
                    unchecked.join(", ")
                ));
            }
        }
        let counts: Vec<String> = CheckId::ALL
            .iter()
            .zip(sel.rejected_counts)
            .filter(|(_, n)| *n > 0)
            .map(|(id, n)| format!("{} {n}", id.name()))
            .collect();
        r.note(format!(
            "{}: {} of {} candidates pass; rejected by (a candidate counts once per check it fails): {}",
            j.name,
            sel.passed(),
            sel.candidates.len(),
            counts.join(", ")
        ));
        let top: Vec<String> = sel
            .top(d.options.top_k)
            .map(|c| {
                format!(
                    "{} ({:.3} kg, margin {:.3})",
                    d.parts.candidate_name(c),
                    c.mass_kg.unwrap_or(f64::NAN),
                    c.min_margin
                )
            })
            .collect();
        let rank = match d.options.rank_by {
            RankBy::Mass => "mass",
            RankBy::Price => "price",
            RankBy::Margin => "margin",
        };
        r.note(if top.is_empty() {
            format!("{}: no candidate passes every check", j.name)
        } else {
            format!(
                "{} top {} by {rank}: {}",
                j.name,
                d.options.top_k,
                top.join("; ")
            )
        });
        let bare = &d.requirements[k].without_actuators;
        r.note(format!(
            "{}: peak torque {:.2} N·m without actuators → {:.2} N·m with the chosen ones (RMS {:.2} → {:.2} N·m); without any exoskeleton {:.2} N·m",
            j.name,
            bare.peak_torque_nm,
            req.peak_torque_nm,
            bare.rms_torque_nm,
            req.rms_torque_nm,
            d.requirements[k].bare.peak_torque_nm
        ));
        if let Some(c) = c {
            let derived = d.parts.derived_figures(&c);
            r.note(format!(
                "{}: figures of the chosen parts: {}",
                j.name,
                if derived.is_empty() {
                    "all sourced".to_string()
                } else {
                    format!("sourced, except (derived) {}", derived.join("; "))
                }
            ));
            if let Some(st) = d.ratio_studies[k]
                .iter()
                .find(|s| s.motor == d.parts.motor_specs[c.motor].key)
            {
                r.note(format!(
                    "{}: ratio study of {}: band {}, RMS-optimal ratio {:.1} ({:.3} N·m{}); chosen {:.0}",
                    j.name,
                    st.motor,
                    st.band.map_or("none".into(), |(a, b)| format!("{a:.1}–{b:.1}")),
                    st.optimum_ratio,
                    st.optimum_rms_torque_nm,
                    if st.optimum_passes { "" } else { ", fails a motor check" },
                    c.ratio
                ));
            }
        }
        let stranded: Vec<&str> = d.ratio_studies[k]
            .iter()
            .filter(|st| {
                st.band.is_some() && !d.parts.gearbox_specs.iter().any(|g| st.contains(g.ratio))
            })
            .map(|st| st.motor.as_str())
            .collect();
        if !stranded.is_empty() {
            r.note(format!(
                "{}: motors whose ratio band holds no catalog gearbox: {}",
                j.name,
                stranded.join(", ")
            ));
        }
    }
    let practitioner = d.summary(&d.options.energy);
    for n in practitioner_notes(&practitioner) {
        r.note(n);
    }
    r.note(format!("run time {:.3} s", d.elapsed_s));
    r.metadata = design_json::metadata(d);
    r
}

/// A mass budget as "item m kg + item m kg …".
pub fn mass_items_text(items: &[MassItem]) -> String {
    items
        .iter()
        .map(|m| format!("{} {:.3} kg", m.item, m.mass_kg))
        .collect::<Vec<_>>()
        .join(" + ")
}

/// The practitioner's summary in lines: chosen parts and sources, alternatives, energy, battery,
/// mass budget, cost.
pub fn practitioner_notes(s: &PractitionerSummary) -> Vec<String> {
    let mut out = Vec::new();
    let figure =
        |v: Option<f64>, unit: &str| v.map_or("—".to_string(), |v| format!("{v:.3} {unit}"));
    for j in &s.joints {
        out.push(match &j.chosen {
            Some(c) => format!(
                "summary {}: {c} ({}), {} per drive{}; sources: {}",
                j.joint,
                j.technology.as_deref().unwrap_or(""),
                figure(j.drive_mass_kg, "kg"),
                if j.verified { "" } else { " — FAILS its checks with its own mass on the model (the loop did not settle on a passing choice)" },
                j.sources.join("; ")
            ),
            None => format!("summary {}: no candidate passes every check", j.joint),
        });
        for a in &j.alternatives {
            let failing: Vec<String> = a
                .failing
                .iter()
                .map(|f| match f.margin {
                    Some(m) => format!("{} (margin {m:.3})", f.check),
                    None => format!("{} ({})", f.check, f.status),
                })
                .collect();
            out.push(format!(
                "summary {} {}: {} ({}), {}{}; {}",
                j.joint,
                a.role,
                a.candidate,
                a.technology,
                figure(a.mass_kg, "kg"),
                a.mass_difference_kg
                    .map_or(String::new(), |d| format!(" ({d:+.3} kg)")),
                if failing.is_empty() {
                    "passes every check".to_string()
                } else {
                    format!("fails {}", failing.join(", "))
                }
            ));
        }
        match (&j.energy, &j.energy_note) {
            (Some(e), note) => out.push(format!(
                "summary {} energy per stride (one drive): {}{:.2} J drawn = motor work {:.2} J − {:.2} J returned by the joint + copper losses {:.2} J − regenerated {:.2} J; joint work +{:.2} / {:.2} J; peak electrical power {:.1} W",
                j.joint, if note.is_some() { "≥ " } else { "" }, e.drawn_j, e.motor_positive_work_j, -e.motor_negative_work_j, e.copper_loss_j, e.regenerated_j,
                j.joint_positive_work_j, j.joint_negative_work_j, e.peak_electrical_power_w
            ) + &note.as_ref().map_or(String::new(), |n| format!(" ({n})"))),
            (None, Some(n)) => out.push(format!("summary {} energy: unknown ({n})", j.joint)),
            (None, None) => {}
        }
    }
    out.push(format!(
        "summary energy{}: {} per stride (both legs), mean electrical power {}; {:.2} h of walking = {} of cells ({:.0} Wh/kg) = {}",
        if s.energy_is_lower_bound { " (lower bounds: copper losses of a drive unknown)" } else { "" },
        figure(s.energy_per_stride_j, "J"),
        figure(s.mean_electrical_power_w, "W"),
        s.options.walking_time_h,
        figure(s.battery_energy_wh, "Wh"),
        s.options.energy_density_wh_per_kg,
        figure(s.battery_cell_mass_kg, "kg"),
    ));
    out.push(format!(
        "summary worn mass (both legs): {:.3} kg = {}",
        s.worn_mass_kg,
        mass_items_text(&s.mass_budget)
    ));
    if let Some(c) = s.drives_cost {
        out.push(format!(
            "summary cost of the drives (both legs): {c:.0} {}",
            s.currency.as_deref().unwrap_or("")
        ));
    }
    out.extend(s.notes.iter().map(|n| format!("summary {n}")));
    out
}
