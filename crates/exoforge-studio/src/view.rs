//! The page and its fragments, rendered on the server from the library's typed results. Every
//! user-supplied string passes through the kit's one escape function ([`esc`]); plots are the
//! kit's SVG ([`exoforge_present::plot`], the same as the HTML report's).

use crate::compute::Evaluated;
use crate::form::StudyForm;
use exoforge_present::design_report;
use exoforge_present::escape as esc;
use exoforge_present::plot::{self, RGBColor, Series, COLORS};
use exoforge_study::catalog_db::DesignRun as SavedRun;
use exoforge_study::core::sizing::{Candidate, Check, CheckId, Evaluation, LoopStatus};
use exoforge_study::design::compare::Comparison;
use exoforge_study::design::DesignRun;
use exoforge_study::io::motions::bundled_motions;
use exoforge_study::study::GroundSource;
use exoforge_study::torques::{TorqueResult, JOINTS};
use std::fmt::Write;

/// At most this many passing and this many rejected candidates are listed per joint.
pub const LISTED_PASSING: usize = 200;
pub const LISTED_REJECTED: usize = 100;

fn num(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or("—".into(), |x| format!("{x:.digits$}"))
}

fn plot_or_message(r: Result<String, plot::PlotError>) -> String {
    r.unwrap_or_else(|e| format!("<p class=\"err\">{}</p>", esc(&e.to_string())))
}

/// The whole page: the Study panel beside the tabs.
pub fn page(
    form: &StudyForm,
    current: Option<&Evaluated>,
    error: Option<(&str, &str)>,
    catalog: &str,
    saved: &str,
    catalog_name: &str,
) -> String {
    let results = current.map_or_else(
        || "<p class=\"muted\">No study evaluated yet.</p>".to_string(),
        results,
    );
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Exoforge Studio</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="stylesheet" href="/static/studio.css">
<script src="/static/studio.js" defer></script>
</head>
<body data-generation="0">
<header><h1>Exoforge Studio</h1><span class="muted">local page over the study library · catalog <code>{catalog_name}</code></span></header>
<div class="layout">
<aside id="study-panel">{study}</aside>
<main>
<nav class="tabs">
<button data-tab="torques" class="active">Torques</button><button data-tab="design">Design</button><button data-tab="catalog">Catalog</button><button data-tab="saved">Saved studies</button><button data-tab="population">Population</button><button data-tab="hydraulics">Hydraulics</button><button data-tab="control">Control</button>
</nav>
<div id="results">{results}</div>
<section id="tab-catalog" class="tab" hidden><div id="catalog-panel">{catalog}</div></section>
<section id="tab-saved" class="tab" hidden><div id="saved-panel">{saved}</div></section>
<section id="tab-population" class="tab" hidden><div id="population-panel">{population}</div></section>
<section id="tab-hydraulics" class="tab" hidden><div id="hydraulics-panel"><p class="muted">Cylinder sizing of the current study: <button type="button" data-load="/hydraulics" data-into="hydraulics-panel">size the cylinders</button></p></div></section>
<section id="tab-control" class="tab" hidden><div id="control-panel"><p class="muted">The LIMPACT control example: <button type="button" data-load="/control" data-into="control-panel">run it</button></p></div></section>
</main></div>
</body></html>
"#,
        study = study_panel(form, error),
        catalog_name = esc(catalog_name),
        population = crate::extra::population_form(),
    )
}

fn select(name: &str, options: &[(&str, &str)], chosen: &str) -> String {
    let mut s = format!("<select name=\"{name}\" id=\"f-{name}\">");
    for (value, label) in options {
        let sel = if *value == chosen { " selected" } else { "" };
        let _ = write!(
            s,
            "<option value=\"{}\"{sel}>{}</option>",
            esc(value),
            esc(label)
        );
    }
    s + "</select>"
}

fn field(name: &str, label: &str, control: String, error: Option<(&str, &str)>) -> String {
    let err = match error {
        Some((f, m)) if f == name => format!(
            "<div class=\"field-error\" id=\"err-{name}\" role=\"alert\">{}</div>",
            esc(m)
        ),
        _ => String::new(),
    };
    format!("<label class=\"field\" for=\"f-{name}\"><span>{label}</span>{control}{err}</label>")
}

fn input(name: &str, value: &str, placeholder: &str, error: Option<(&str, &str)>) -> String {
    let invalid = if error.is_some_and(|(f, _)| f == name) {
        " aria-invalid=\"true\""
    } else {
        ""
    };
    format!(
        "<input name=\"{name}\" id=\"f-{name}\" value=\"{}\" placeholder=\"{}\" inputmode=\"decimal\"{invalid}>",
        esc(value),
        esc(placeholder)
    )
}

/// The Study panel (person, motion, exoskeleton, options), with an inline error if any.
pub fn study_panel(f: &StudyForm, error: Option<(&str, &str)>) -> String {
    let motions: Vec<(String, String)> = bundled_motions()
        .into_iter()
        .map(|m| (m.name.clone(), m.name))
        .collect();
    let mut motion_opts: Vec<(&str, &str)> = motions
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let uploaded_label = format!("uploaded: {}", f.motion);
    if f.motion_path.is_some() {
        motion_opts.push((f.motion.as_str(), uploaded_label.as_str()));
    }
    let exo_label = format!("uploaded: {}", f.exoskeleton_name);
    let mut exo_opts = vec![("example", "bundled example (exo_lower_limb.toml)")];
    if !f.exoskeleton_toml.is_empty() {
        exo_opts.push(("uploaded", exo_label.as_str()));
    }
    let general = match error {
        Some((f, m))
            if !matches!(
                f,
                "sex"
                    | "stature_m"
                    | "mass_kg"
                    | "bsp"
                    | "motion"
                    | "cycle_duration_s"
                    | "exoskeleton"
                    | "assistance_fraction"
                    | "safety_factor"
                    | "supply_voltage_v"
                    | "driver_current_limit_a"
                    | "required_life_l10_h"
                    | "rank_by"
            ) =>
        {
            format!(
                "<div class=\"field-error\" id=\"err-study\" role=\"alert\">{}</div>",
                esc(m)
            )
        }
        _ => String::new(),
    };
    format!(
        r#"<form id="study-form" enctype="multipart/form-data" autocomplete="off">
<h2>Study</h2>{general}
<fieldset><legend>Person</legend>
{person}
{sex}{stature}{mass}{bsp}
</fieldset>
<fieldset><legend>Motion</legend>
{motion}
<label class="field"><span>or upload (CSV, .mot/.sto, .c3d, IMU CSV)</span><input type="file" name="motion_file" id="f-motion_file" accept=".csv,.mot,.sto,.c3d"></label>
{cycle}
</fieldset>
<fieldset><legend>Exoskeleton</legend>
{exo}
<label class="field"><span>or upload a TOML</span><input type="file" name="exoskeleton_file" id="f-exoskeleton_file" accept=".toml"></label>
</fieldset>
<fieldset><legend>Options</legend>
{assist}{sf}{volt}{amp}{life}{rank}
</fieldset>
<p class="muted small">Every edit re-runs the study. Empty fields take the design file's defaults (docs/design.md).</p>
</form>"#,
        person = field(
            "person",
            "who",
            select(
                "person",
                &[
                    ("trial", "the motion's own subject"),
                    ("table", "sex, stature, mass (table)")
                ],
                &f.person
            ),
            error
        ),
        sex = field(
            "sex",
            "sex",
            select("sex", &[("male", "male"), ("female", "female")], &f.sex),
            error
        ),
        stature = field(
            "stature_m",
            "stature (m)",
            input(
                "stature_m",
                &f.stature_m,
                "needed for a table person",
                error
            ),
            error
        ),
        mass = field(
            "mass_kg",
            "body mass (kg)",
            input("mass_kg", &f.mass_kg, "the trial subject's", error),
            error
        ),
        bsp = field(
            "bsp",
            "segment table",
            select(
                "bsp",
                &[
                    ("de-leva", "de Leva 1996"),
                    ("dempster", "Dempster (Winter 2009)")
                ],
                &f.bsp
            ),
            error
        ),
        motion = field(
            "motion",
            "bundled motion",
            select("motion", &motion_opts, &f.motion),
            error
        ),
        cycle = field(
            "cycle_duration_s",
            "cycle duration (s)",
            input(
                "cycle_duration_s",
                &f.cycle_duration_s,
                "for 0–100 % data",
                error
            ),
            error
        ),
        exo = field(
            "exoskeleton",
            "exoskeleton",
            select("exoskeleton", &exo_opts, &f.exoskeleton),
            error
        ),
        assist = field(
            "assistance_fraction",
            "assistance (0–1)",
            input(
                "assistance_fraction",
                &f.assistance_fraction,
                "per drive (file)",
                error
            ),
            error
        ),
        sf = field(
            "safety_factor",
            "safety factor (–)",
            input("safety_factor", &f.safety_factor, "1", error),
            error
        ),
        volt = field(
            "supply_voltage_v",
            "supply voltage (V)",
            input("supply_voltage_v", &f.supply_voltage_v, "48", error),
            error
        ),
        amp = field(
            "driver_current_limit_a",
            "driver current (A)",
            input(
                "driver_current_limit_a",
                &f.driver_current_limit_a,
                "default",
                error
            ),
            error
        ),
        life = field(
            "required_life_l10_h",
            "life L10 (h)",
            input(
                "required_life_l10_h",
                &f.required_life_l10_h,
                "default",
                error
            ),
            error
        ),
        rank = field(
            "rank_by",
            "rank by",
            select(
                "rank_by",
                &[("mass", "mass"), ("price", "price"), ("margin", "margin")],
                &f.rank_by
            ),
            error
        ),
    )
}

/// The Torques and Design tabs of an evaluated study.
pub fn results(e: &Evaluated) -> String {
    format!(
        "<section id=\"tab-torques\" class=\"tab\">{}</section><section id=\"tab-design\" class=\"tab\" hidden>{}</section>",
        torques_panel(&e.torques, &e.torques_bare),
        design_panel(&e.design)
    )
}

/// Torques: per joint, torque and power over the stride with and without the exoskeleton and
/// the limb / structure / drive split (`Prepared::torques`).
pub fn torques_panel(t: &TorqueResult, bare: &TorqueResult) -> String {
    let ground = match &t.ground {
        GroundSource::Measured { supported_mass_kg, feet_measured, .. } => format!(
            "the trial's measured ground reaction ({feet_measured} foot measured; its stride mean carries {supported_mass_kg:.2} kg), scaled to body + worn exoskeleton"
        ),
        GroundSource::Estimated { hip_reconstructed, accuracy, .. } => format!(
            "no force plate: estimated from the motion's kinematics{} ({accuracy}), scaled to body + worn exoskeleton",
            if *hip_reconstructed { ", the hip trajectory rebuilt from the feet on the floor" } else { "" }
        ),
        GroundSource::SupportSwing => "no force plate: the support/swing model".into(),
    };
    let mut s = format!(
        "<h2>Torques</h2><dl class=\"facts\"><dt>motion</dt><dd id=\"torque-motion\">{}</dd><dt>stride</dt><dd id=\"stride\">{}</dd><dt>ground reaction</dt><dd id=\"ground\">{}</dd><dt>person</dt><dd id=\"person\">{}</dd><dt>exoskeleton</dt><dd>{}</dd><dt>masses</dt><dd>body {:.1} kg, exoskeleton {:.3} kg one side ({:.3} kg worn)</dd></dl>",
        esc(&t.motion),
        esc(&t.stride.describe()),
        esc(&ground),
        esc(&t.person),
        esc(t.exoskeleton.as_deref().unwrap_or("none")),
        t.masses.body_kg,
        t.masses.exoskeleton_one_side_kg,
        t.masses.exoskeleton_worn_kg,
    );
    s += "<table id=\"torque-table\" class=\"data\"><thead><tr><th>joint</th><th>peak |τ| without exoskeleton (N·m)</th><th>peak |τ| with exoskeleton (N·m)</th><th>limb (N·m)</th><th>structure (N·m)</th><th>drive (N·m)</th><th>RMS τ with (N·m)</th><th>peak |P| with (W)</th></tr></thead><tbody>";
    for (k, j) in t.joints.iter().enumerate() {
        let b = &bare.joints[k];
        let _ = write!(
            s,
            "<tr data-joint=\"{0}\"><td>{0}</td><td class=\"peak-bare\">{1:.2}</td><td class=\"peak\">{2:.2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6:.2}</td><td>{7}</td></tr>",
            j.joint,
            b.peak_abs_torque_nm,
            j.peak_abs_torque_nm,
            num(j.limb_peak_abs_torque_nm, 2),
            num(j.structure_peak_abs_torque_nm, 2),
            num(j.drive_peak_abs_torque_nm, 2),
            j.rms_torque_nm,
            num(j.peak_abs_power_w, 1),
        );
    }
    s += "</tbody></table><div class=\"charts\">";
    let x = &t.gait_cycle_pct;
    let grey = RGBColor(120, 120, 120);
    for (k, joint) in JOINTS.iter().enumerate() {
        let col = |v: &[[f64; 3]]| -> Vec<(f64, f64)> {
            x.iter().copied().zip(v.iter().map(|r| r[k])).collect()
        };
        let mut series = vec![
            Series {
                label: "without exoskeleton".into(),
                points: col(&bare.torque_nm),
                color: &grey,
            },
            Series {
                label: "with exoskeleton".into(),
                points: col(&t.torque_nm),
                color: &COLORS[1],
            },
        ];
        if let Some(sp) = &t.split {
            series.push(Series {
                label: "limb".into(),
                points: col(&sp.limb_nm),
                color: &COLORS[0],
            });
            series.push(Series {
                label: "structure".into(),
                points: col(&sp.structure_nm),
                color: &COLORS[2],
            });
            series.push(Series {
                label: "drive (reflected inertia)".into(),
                points: col(&sp.drive_nm),
                color: &COLORS[3],
            });
        }
        s += &plot_or_message(plot::lines(
            &format!("{joint}: torque over the stride"),
            "% of the gait cycle",
            "torque (N·m)",
            &series,
            false,
        ));
        if let (Some(p), Some(pb)) = (&t.power_w, &bare.power_w) {
            let series = [
                Series {
                    label: "without exoskeleton".into(),
                    points: col(pb),
                    color: &grey,
                },
                Series {
                    label: "with exoskeleton".into(),
                    points: col(p),
                    color: &COLORS[1],
                },
            ];
            s += &plot_or_message(plot::lines(
                &format!("{joint}: power over the stride"),
                "% of the gait cycle",
                "power (W)",
                &series,
                false,
            ));
        }
    }
    s += "</div><details><summary>notes</summary><ul>";
    for n in &t.notes {
        let _ = write!(s, "<li>{}</li>", esc(n));
    }
    s + "</ul></details>"
}

fn rejected_by(c: &Candidate) -> String {
    let names: Vec<&str> = CheckId::ALL
        .iter()
        .enumerate()
        .filter(|(k, _)| c.rejected_by & (1 << k) != 0)
        .map(|(_, id)| id.name())
        .collect();
    if names.is_empty() {
        "pass".into()
    } else {
        format!("rejected: {}", names.join(", "))
    }
}

/// The candidates listed per joint: the passing ones best first, then the rejected with the
/// largest smallest margin (indices into the selection's candidates).
pub fn listed(d: &DesignRun, joint: usize) -> Vec<usize> {
    let sel = &d.outcome.iterations[d.outcome.verified_in].selections[joint];
    let mut out: Vec<usize> = sel.ranked.iter().copied().take(LISTED_PASSING).collect();
    let mut rejected: Vec<usize> = (0..sel.candidates.len())
        .filter(|i| !sel.candidates[*i].passed)
        .collect();
    rejected.sort_by(|a, b| {
        sel.candidates[*b]
            .min_margin
            .total_cmp(&sel.candidates[*a].min_margin)
    });
    out.extend(rejected.into_iter().take(LISTED_REJECTED));
    out
}

/// Design: the chosen drive per joint, the candidate tables, operating points, Pareto plot.
pub fn design_panel(d: &DesignRun) -> String {
    let out = &d.outcome;
    let it = &out.iterations[out.verified_in];
    let finals = d.final_evaluations();
    let mut s = format!(
        "<h2>Design</h2><p>{} on {} · catalog {} ({} motors, {} gearboxes) · mass feedback {} after {} iterations; the design {} every check with its own mass on the model · design run {:.1} ms.</p>",
        esc(&d.model.exo.name),
        esc(&d.model.prepared.motion.motion().name),
        esc(&d.parts.source),
        d.parts.motors.len(),
        d.parts.gearboxes.len(),
        match out.status {
            LoopStatus::Converged => "converged".to_string(),
            LoopStatus::Oscillating { period } => format!("OSCILLATING (period {period}; the heaviest choice of the cycle taken)"),
            LoopStatus::MaxIterations => "did NOT converge (the last choice reported)".to_string(),
        },
        out.iterations.len(),
        if out.verified { "passes" } else { "does NOT pass" },
        d.elapsed_s * 1e3
    );
    s += "<table id=\"chosen\" class=\"data\"><thead><tr><th>joint</th><th>motor</th><th>gearbox</th><th>ratio (–)</th><th>mass (kg)</th><th>price (catalog currency)</th><th>smallest margin (–)</th><th>limiting check</th><th>peak torque (N·m)</th><th>RMS torque (N·m)</th><th>peak speed (rad/s)</th><th>candidates (–)</th><th>passing (–)</th></tr></thead><tbody>";
    for (k, j) in d.model.joints.iter().enumerate() {
        let req = &d.requirements[k].with_design;
        let sel = &it.selections[k];
        let (motor, gearbox) = match out.design[k] {
            Some(c) => (
                d.parts.motor_specs[c.motor].key.clone(),
                c.gearbox.map_or("(integrated)".into(), |g| {
                    d.parts.gearbox_specs[g].key.clone()
                }),
            ),
            None => ("NONE PASSES".into(), String::new()),
        };
        let e = finals[k];
        let _ = write!(
            s,
            "<tr data-joint=\"{}\"><td>{}</td><td class=\"motor\">{}</td><td class=\"gearbox\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{}</td><td>{}</td></tr>",
            esc(&j.name),
            esc(&j.name),
            esc(&motor),
            esc(&gearbox),
            num(out.design[k].map(|c| c.ratio), 1),
            num(out.design[k].and_then(|c| c.mass_kg), 3),
            num(out.design[k].and_then(|c| c.price), 0),
            num(e.map(|e| e.min_margin()), 3),
            esc(e.and_then(|e| e.limiting().map(|l| l.name)).unwrap_or("—")),
            req.peak_torque_nm,
            req.rms_torque_nm,
            req.peak_speed_radps,
            sel.candidates.len(),
            sel.passed()
        );
    }
    s += "</tbody></table>";
    let ops = design_report::operating_charts(d);
    let torque_charts = design_report::torque_charts(d);
    for (k, j) in d.model.joints.iter().enumerate() {
        let sel = &it.selections[k];
        let _ = write!(
            s,
            "<details class=\"joint\" {open}><summary>{name}: candidates ({n} listed of {total}; passing first)</summary>\
<div class=\"toolbar\"><input type=\"search\" class=\"filter\" data-table=\"cand-{k}\" placeholder=\"filter by name or technology\" aria-label=\"filter {name} candidates\">\
<label><input type=\"checkbox\" class=\"passing-only\" data-table=\"cand-{k}\"> passing only</label>\
<button type=\"button\" class=\"compare\" data-joint=\"{k}\">side by side (2–3 ticked)</button>\
<form class=\"pair\" data-joint=\"{k}\"><input name=\"pair\" placeholder=\"MOTOR+GEARBOX\" aria-label=\"check a combination\"><button>check my combination</button></form></div>\
<div id=\"compare-{k}\"></div>\
<table id=\"cand-{k}\" class=\"data sortable\"><thead><tr><th>compare</th><th data-sort=\"text\">candidate</th><th data-sort=\"text\">technology</th><th data-sort=\"num\">ratio (–)</th><th data-sort=\"num\">mass (kg)</th><th data-sort=\"num\">price (catalog currency)</th><th data-sort=\"num\">smallest margin (–)</th><th data-sort=\"num\">RMS motor torque (N·m)</th><th data-sort=\"text\">status</th><th>checks</th></tr></thead><tbody>",
            open = if k == 0 { "open" } else { "" },
            name = esc(&j.name),
            n = listed(d, k).len(),
            total = sel.candidates.len(),
        );
        for i in listed(d, k) {
            let c = &sel.candidates[i];
            let _ = write!(
                s,
                "<tr class=\"{cls}\" data-index=\"{i}\"><td><input type=\"checkbox\" class=\"pick\" value=\"{i}\" aria-label=\"compare\"></td><td class=\"name\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4}</td><td>{}</td><td><button type=\"button\" class=\"checks\" data-joint=\"{k}\" data-index=\"{i}\">every check</button></td></tr>",
                esc(&d.candidate_name(c)),
                esc(&d.parts.motor_specs[c.motor].kind),
                num(Some(c.ratio), 1),
                num(c.mass_kg, 3),
                num(c.price, 0),
                num(Some(c.min_margin), 3),
                c.rms_motor_torque_nm,
                esc(&rejected_by(c)),
                cls = if c.passed { "pass" } else { "fail" },
            );
        }
        s += "</tbody></table>";
        s += &ops[k];
        s += &torque_charts[k];
        s += "</details>";
    }
    s += "<h3>Practitioner's summary</h3>";
    s += &design_report::practitioner_html(&d.summary(&d.options.energy));
    s += "<h3>Pareto: mass against smallest margin</h3>";
    s += &design_report::mass_margin_chart(d);
    s += "<p><a href=\"/export/report.html\" id=\"download-report\" download>download the HTML report</a> · <a href=\"/export/study.json\" download>JSON</a> · <a href=\"/export/design.csv\" download>CSV</a></p>";
    s
}

/// Every check of one candidate: value, limit, margin, unit, status, note.
pub fn checks_table(name: &str, checks: &[Check]) -> String {
    let mut s = format!("<table class=\"data checks\"><caption>{}: every check</caption><thead><tr><th>check</th><th>status</th><th>value</th><th>limit</th><th>margin (–)</th><th>unit</th><th>note</th></tr></thead><tbody>", esc(name));
    for ch in checks {
        let note = if ch.missing.is_empty() {
            ch.note.to_string()
        } else {
            format!("lacks {}. {}", ch.missing, ch.note)
        };
        let _ = write!(
            s,
            "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"note\">{}</td></tr>",
            design_report::status_name(ch.status).replace(' ', "-").to_lowercase(),
            esc(ch.name),
            design_report::status_name(ch.status),
            num(ch.value, 4),
            num(ch.limit, 4),
            num(ch.margin, 3),
            esc(ch.unit),
            esc(&note)
        );
    }
    s + "</tbody></table>"
}

/// Two or three candidates side by side: per check value / limit / margin.
pub fn compare_table(names: &[String], evals: &[Evaluation]) -> String {
    let mut s =
        String::from("<table class=\"data compare\"><thead><tr><th>check</th><th>unit</th>");
    for n in names {
        let _ = write!(s, "<th>{} value / limit / margin (–)</th>", esc(n));
    }
    s += "</tr></thead><tbody>";
    let Some(first) = evals.first() else {
        return s + "</tbody></table>";
    };
    for (k, ch) in first.checks.iter().enumerate() {
        let _ = write!(s, "<tr><td>{}</td><td>{}</td>", esc(ch.name), esc(ch.unit));
        for e in evals {
            let c = &e.checks[k];
            let _ = write!(
                s,
                "<td class=\"{}\">{} / {} / {} ({})</td>",
                design_report::status_name(c.status)
                    .replace(' ', "-")
                    .to_lowercase(),
                num(c.value, 3),
                num(c.limit, 3),
                num(c.margin, 3),
                design_report::status_name(c.status)
            );
        }
        s += "</tr>";
    }
    s + "</tbody></table>"
}

/// A given design at every sized joint beside the chosen one (`DesignRun::compare`, as
/// `exoforge design --compare`), with every check.
pub fn comparison(c: &Comparison) -> String {
    let mut s = format!(
        "<table class=\"data comparison\"><caption>{} at every joint, with its own mass on the model</caption><thead><tr><th>joint</th><th>passes</th><th>mass (kg)</th><th>price (catalog currency)</th><th>smallest margin (–)</th><th>limiting check</th><th>failing checks (margin –)</th><th>peak torque (N·m)</th><th>RMS torque (N·m)</th><th>chosen</th><th>chosen mass (kg)</th><th>chosen margin (–)</th></tr></thead><tbody>",
        esc(&c.design)
    );
    for j in &c.joints {
        let failing: Vec<String> = j
            .failing
            .iter()
            .map(|f| {
                format!(
                    "{} ({})",
                    f.check,
                    f.margin.map_or(f.status.to_string(), |m| format!("{m:.3}"))
                )
            })
            .collect();
        let _ = write!(
            s,
            "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"note\">{}</td><td>{:.2}</td><td>{:.2}</td><td class=\"name\">{}</td><td>{}</td><td>{}</td></tr>",
            if j.passed { "pass" } else { "fail" },
            esc(&j.joint),
            if j.passed { "yes" } else { "NO" },
            num(j.mass_kg, 3),
            num(j.price, 0),
            num(Some(j.min_margin), 3),
            esc(j.limiting_check.unwrap_or("—")),
            esc(&failing.join(", ")),
            j.peak_torque_nm,
            j.rms_torque_nm,
            esc(j.chosen.as_deref().unwrap_or("none passes")),
            num(j.chosen_mass_kg, 3),
            num(j.chosen_min_margin, 3),
        );
    }
    s += "</tbody></table>";
    for j in &c.joints {
        s += &checks_table(&format!("{}: {}", j.joint, c.design), &j.checks);
    }
    if !c.derived_figures.is_empty() {
        let _ = write!(
            s,
            "<p class=\"muted small\">derived figures: {}</p>",
            esc(&c.derived_figures.join("; "))
        );
    }
    s
}

/// The Saved studies panel: save form, list with reopen and export links.
pub fn saved_panel(runs: &[SavedRun], message: Option<&str>) -> String {
    let mut s = String::from("<h2>Saved studies</h2><form id=\"save-form\" class=\"inline\"><input name=\"name\" id=\"save-name\" placeholder=\"name\" required aria-label=\"study name\"><input name=\"note\" id=\"save-note\" placeholder=\"note\" aria-label=\"note\"><button>save the current study</button></form>");
    if let Some(m) = message {
        let _ = write!(s, "<p class=\"message\" role=\"status\">{}</p>", esc(m));
    }
    s += "<table id=\"saved\" class=\"data\"><thead><tr><th>id</th><th>name</th><th>saved (UTC)</th><th>version</th><th>note</th><th></th></tr></thead><tbody>";
    for r in runs.iter().rev() {
        let _ = write!(
            s,
            "<tr data-id=\"{0}\"><td>{0}</td><td class=\"name\">{1}</td><td>{2}</td><td>{3}</td><td class=\"note\">{4}</td><td><a href=\"/?run={0}\" class=\"reopen\">reopen</a> · <a href=\"/runs/{0}/export.json\" download>JSON</a></td></tr>",
            r.id,
            esc(&r.name),
            esc(&r.created_at),
            esc(&r.exoforge_version),
            esc(&r.notes)
        );
    }
    s + "</tbody></table>"
}
