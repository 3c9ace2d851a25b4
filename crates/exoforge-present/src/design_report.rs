//! The self-contained HTML report of a design run (`exoforge design --report FILE`, the
//! studio's report download): inline CSS and SVG plots, no external resources, and a tiny
//! inline script that counts the plots into `<body data-plots>` (checked by tools/report_check).
//!
//! Figures: `#plot-torque` torque vs % gait cycle without the exoskeleton, with it but without
//! actuators, and with the chosen actuators; `#plot-operating-points` each chosen motor's
//! (ω_m, τ_m) points over its torque–speed envelope; `#plot-mass-margin` every candidate's mass
//! vs smallest margin with the Pareto front.

use crate::escape as esc;
use crate::plot::{self, CandidateGroup, RGBColor, Series, COLORS};
use exoforge_study::core::sizing::{CheckStatus, JointProfile};
use exoforge_study::design::sensitivity::Sensitivity;
use exoforge_study::design::summary::PractitionerSummary;
use exoforge_study::design::DesignRun;

fn or_error(r: Result<String, plot::PlotError>) -> String {
    r.unwrap_or_else(|e| format!("<p class=\"err\">plot failed: {}</p>", esc(&e.to_string())))
}

/// One row per stride sample's torque (N·m) of `p` against % of the gait cycle.
fn torque_points(pct: &[f64], p: &JointProfile) -> Vec<(f64, f64)> {
    pct.iter()
        .copied()
        .zip(p.torque_nm.iter().copied())
        .collect()
}

/// Each design joint's candidates as mass-vs-margin groups (one marker per 10 g × 0.01 margin
/// cell keeps the SVG small), with the Pareto front of the passing ones.
pub fn candidate_groups(d: &DesignRun) -> Vec<CandidateGroup> {
    let it = &d.outcome.iterations[d.outcome.verified_in];
    d.model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let sel = &it.selections[k];
            let (mut passing, mut rejected) = (Vec::new(), Vec::new());
            let mut seen = std::collections::HashSet::new();
            for c in &sel.candidates {
                let cell = (
                    c.passed,
                    (c.mass_kg.unwrap_or(0.0) * 100.0).round() as i64,
                    (c.min_margin.clamp(-1.0, 1.0) * 100.0).round() as i64,
                );
                if !seen.insert(cell) {
                    continue;
                }
                if let Some(mass) = c.mass_kg {
                    let p = (mass, c.min_margin.clamp(-1.0, 1.0));
                    if c.passed {
                        passing.push(p);
                    } else if c.min_margin.is_finite() {
                        rejected.push(p);
                    }
                }
            }
            let mut pareto: Vec<(f64, f64)> = sel
                .pareto()
                .iter()
                .filter_map(|&i| {
                    let c = &sel.candidates[i];
                    c.mass_kg.map(|m| (m, c.min_margin.clamp(-1.0, 1.0)))
                })
                .collect();
            pareto.sort_by(|a, b| a.0.total_cmp(&b.0));
            CandidateGroup {
                name: j.name.clone(),
                color: COLORS[k % 3],
                passing,
                rejected,
                pareto,
            }
        })
        .collect()
}

/// Per design joint, the torque-demand chart (without the exoskeleton, without actuators, with
/// the chosen actuators) as SVG.
pub fn torque_charts(d: &DesignRun) -> Vec<String> {
    let fractions = d.cycle_fractions();
    d.model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let pct: Vec<f64> = fractions
                .iter()
                .map(|f| 100.0 * f)
                .take(d.bare[k].len())
                .collect();
            let grey = RGBColor(120, 120, 120);
            let series = [
                Series {
                    label: "without the exoskeleton".into(),
                    points: torque_points(&pct, &d.bare[k]),
                    color: &grey,
                },
                Series {
                    label: "exoskeleton without actuators".into(),
                    points: torque_points(&pct, &d.without_actuators[k]),
                    color: &COLORS[0],
                },
                Series {
                    label: "with the chosen actuators".into(),
                    points: torque_points(&pct, &d.with_design[k]),
                    color: &COLORS[1],
                },
            ];
            or_error(plot::lines(
                &format!("{}: actuator torque demand over the gait cycle", j.name),
                "% of the gait cycle",
                "torque (N·m)",
                &series,
                false,
            ))
        })
        .collect()
}

/// Per design joint, the chosen motor's operating points over its envelope as SVG (a message
/// where nothing passes).
pub fn operating_charts(d: &DesignRun) -> Vec<String> {
    d.model
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| match d.operating_points(k) {
            Some(op) => or_error(plot::operating_points(
                &format!("{}: {} operating points", j.name, op.candidate),
                &op.points,
                op.envelope,
                op.continuous_torque_nm,
            )),
            None => format!(
                "<p class=\"err\">{}: no candidate passes; nothing to plot</p>",
                esc(&j.name)
            ),
        })
        .collect()
}

/// The mass-vs-margin scatter of every joint's candidates with their Pareto fronts.
pub fn mass_margin_chart(d: &DesignRun) -> String {
    or_error(plot::mass_margin(
        "Candidates: actuator mass vs smallest margin",
        &candidate_groups(d),
    ))
}

/// The check status as the report prints it.
pub fn status_name(s: CheckStatus) -> &'static str {
    match s {
        CheckStatus::Pass => "pass",
        CheckStatus::Fail => "FAIL",
        CheckStatus::NotChecked => "not checked",
        CheckStatus::MissingData => "missing data",
        CheckStatus::NotApplicable => "n/a",
    }
}

/// The whole report.
pub fn render(d: &DesignRun) -> String {
    let m = &d.model;
    let torque_svgs = torque_charts(d).concat();
    let op_svgs = operating_charts(d).concat();
    let scatter = mass_margin_chart(d);
    let finals = d.final_evaluations();
    // Tables.
    let mut design_rows = String::new();
    let mut check_tables = String::new();
    for (k, j) in m.joints.iter().enumerate() {
        let r = d.with_design[k].requirements();
        let r0 = d.without_actuators[k].requirements();
        let name = d.outcome.design[k].map_or("none passes".into(), |c| d.parts.candidate_name(&c));
        let mass = d.outcome.design[k]
            .and_then(|c| c.mass_kg)
            .map_or("—".into(), |m| format!("{m:.3}"));
        design_rows += &format!(
            "<tr><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.2}</td><td>{:.1}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&j.name), r0.peak_torque_nm, r.peak_torque_nm, r.rms_torque_nm, r.cube_mean_torque_nm,
            r.peak_speed_radps, r.peak_power_w, esc(&name), mass
        );
        if let (Some(c), Some(_)) = (d.outcome.design[k], finals[k]) {
            let e = d.parts.evaluation(&d.with_design[k], &c, &d.settings);
            check_tables += &format!("<h3>{}: {}</h3>\n<table><tr><th>check</th><th>status</th><th>value</th><th>limit</th><th>margin</th><th>unit</th><th>note</th></tr>\n", esc(&j.name), esc(&name));
            for ch in &e.checks {
                let f = |v: Option<f64>| {
                    v.filter(|x| x.is_finite())
                        .map_or("—".into(), |x| format!("{x:.4}"))
                };
                let st = status_name(ch.status);
                let note = if ch.missing.is_empty() {
                    ch.note.to_string()
                } else {
                    format!("lacks {}. {}", ch.missing, ch.note)
                };
                check_tables += &format!(
                    "<tr><td>{}</td><td>{st}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    ch.name, f(ch.value), f(ch.limit), f(ch.margin), esc(ch.unit), esc(&note)
                );
            }
            check_tables += "</table>\n";
        }
    }
    let notes: String = m
        .notes
        .iter()
        .map(|n| format!("<li>{}</li>", esc(n)))
        .collect();
    let body = format!(
        r#"<h1>Exoforge drivetrain design</h1>
<p>{exo} on {motion}; catalog: {cat}; mass feedback: {status:?}, {iters} iterations, design {verified} every check with its own mass on the model.</p>
<ul>{notes}</ul>
<h2>Requirements and choice</h2>
<table><tr><th>joint</th><th>peak without actuators (N·m)</th><th>peak (N·m)</th><th>RMS (N·m)</th><th>cube mean (N·m)</th><th>peak speed (rad/s)</th><th>peak power (W)</th><th>motor + gearbox</th><th>mass (kg)</th></tr>
{design_rows}</table>
<h2>Torque over the gait cycle</h2>
<figure id="plot-torque" class="plot">{torque_svgs}<figcaption>Actuator torque demand (assistance and safety factor applied) without the exoskeleton, with the exoskeleton's frame and payload, and with the chosen actuators on the model.</figcaption></figure>
<h2>Motor operating points</h2>
<figure id="plot-operating-points" class="plot">{op_svgs}<figcaption>Every sample's (ω_m, τ_m) of the chosen motor; red: |τ/T_s + ω/ω₀| = 1 at the supply voltage; blue: ± max. continuous torque.</figcaption></figure>
<h2>Candidates</h2>
<figure id="plot-mass-margin" class="plot">{scatter}<figcaption>Every motor × gearbox with a known mass: mass vs smallest margin.</figcaption></figure>
<h2>Checks of the chosen parts</h2>
{check_tables}
<h2>Practitioner's summary</h2>
{practitioner}
"#,
        practitioner = practitioner_html(&d.summary(&d.options.energy)),
        exo = esc(&m.exo.name),
        motion = esc(&m.prepared.motion.motion().name),
        cat = esc(&d.parts.source),
        status = d.outcome.status,
        iters = d.outcome.iterations.len(),
        verified = if d.outcome.verified {
            "passes"
        } else {
            "does NOT pass"
        },
    );
    crate::page("Exoforge design report", &body)
}

/// The practitioner's summary as tables: parts and sources, alternatives, energy, mass budget.
pub fn practitioner_html(s: &PractitionerSummary) -> String {
    let f = |v: Option<f64>| {
        v.filter(|x| x.is_finite())
            .map_or("—".into(), |x| format!("{x:.3}"))
    };
    let mut parts = String::new();
    let mut alternatives = String::new();
    for j in &s.joints {
        let e = j.energy.as_ref();
        parts += &format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}{}</td><td>{}</td><td>{}</td><td style=\"text-align:left\">{}</td></tr>\n",
            esc(&j.joint),
            esc(j.chosen.as_deref().unwrap_or("none passes")),
            esc(j.technology.as_deref().unwrap_or("")),
            if j.verified { "yes" } else { "NO" },
            f(j.drive_mass_kg),
            if j.energy_is_lower_bound { "≥ " } else { "" },
            f(e.map(|e| e.drawn_j)),
            if j.energy_is_lower_bound { "unknown".into() } else { f(e.map(|e| e.copper_loss_j)) },
            f(e.map(|e| e.peak_electrical_power_w)),
            j.sources.iter().map(|x| esc(x)).collect::<Vec<_>>().join("<br>")
        );
        for a in &j.alternatives {
            let failing: Vec<String> = a
                .failing
                .iter()
                .map(|c| {
                    format!(
                        "{} ({})",
                        c.check,
                        c.margin.map_or(c.status.to_string(), |m| format!("{m:.3}"))
                    )
                })
                .collect();
            alternatives += &format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td style=\"text-align:left\">{}</td></tr>\n",
                esc(&j.joint), a.role, esc(&a.candidate), esc(&a.technology), f(a.mass_kg),
                f(a.mass_difference_kg), a.min_margin, esc(&failing.join(", "))
            );
        }
    }
    let budget: String = s
        .mass_budget
        .iter()
        .map(|m| {
            format!(
                "<tr><td>{}</td><td>{:.3}</td><td style=\"text-align:left\">{}</td></tr>",
                esc(&m.item),
                m.mass_kg,
                esc(&m.basis)
            )
        })
        .collect();
    let notes: String = s
        .notes
        .iter()
        .map(|n| format!("<li>{}</li>", esc(n)))
        .collect();
    format!(
        r#"<table><tr><th>joint</th><th>chosen</th><th>technology</th><th>verified</th><th>drive mass (kg)</th><th>energy per stride, one drive (J)</th><th>copper loss (J)</th><th>peak electrical power (W)</th><th>sources</th></tr>
{parts}</table>
<p>Both legs: {energy} J per stride{bound}, mean electrical power {power} W; {hours:.2} h of walking: {wh} Wh of cells = {cells} kg at {density:.0} Wh/kg. Drives (both legs): {cost}.</p>
<h3>Alternatives</h3>
<table><tr><th>joint</th><th>role</th><th>candidate</th><th>technology</th><th>mass (kg)</th><th>Δ mass (kg)</th><th>min margin</th><th>failing checks (margin)</th></tr>
{alternatives}</table>
<h3>Worn mass budget (both legs)</h3>
<table><tr><th>item</th><th>mass (kg)</th><th>basis</th></tr>
{budget}<tr><th>total</th><th>{total:.3}</th><th></th></tr></table>
<ul>{notes}</ul>"#,
        energy = f(s.energy_per_stride_j),
        bound = if s.energy_is_lower_bound {
            " (a lower bound: a drive's copper losses are unknown)"
        } else {
            ""
        },
        power = f(s.mean_electrical_power_w),
        hours = s.options.walking_time_h,
        wh = f(s.battery_energy_wh),
        cells = f(s.battery_cell_mass_kg),
        density = s.options.energy_density_wh_per_kg,
        cost = s
            .drives_cost
            .map_or("price not known for every part".into(), |c| format!(
                "{c:.0} {}",
                esc(s.currency.as_deref().unwrap_or(""))
            )),
        total = s.worn_mass_kg,
    )
}

/// The chosen design across wearers and cadences (`design --sensitivity --report`): the grid of
/// smallest margins (joints × variants, coloured, with the check that binds) and the table.
pub fn sensitivity_html(d: &DesignRun, s: &Sensitivity) -> String {
    let mut variants: Vec<String> = Vec::new();
    for r in &s.rows {
        if !variants.contains(&r.variant) {
            variants.push(r.variant.clone());
        }
    }
    let joints: Vec<String> = d.model.joints.iter().map(|j| j.name.clone()).collect();
    let cells: Vec<Vec<Option<plot::MarginCell>>> = joints
        .iter()
        .map(|j| {
            variants
                .iter()
                .map(|v| {
                    s.rows
                        .iter()
                        .find(|r| &r.joint == j && &r.variant == v)
                        .map(|r| plot::MarginCell {
                            margin: r.min_margin,
                            binding_check: r.binding_check.unwrap_or("—").to_string(),
                        })
                })
                .collect()
        })
        .collect();
    let grid = plot::margin_grid(
        &format!(
            "Smallest margin of the chosen design ({}), per joint and wearer",
            s.sex
        ),
        &variants,
        &joints,
        &cells,
    );
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.3}")
        } else {
            "—".into()
        }
    };
    let mut table = String::new();
    for r in &s.rows {
        let failing: Vec<String> = r.failing.iter().map(|c| c.check.to_string()).collect();
        table += &format!(
            "<tr><td>{}</td><td>{:.3}</td><td>{:.1}</td><td>{:.2}</td><td>{}</td><td>{:.2}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(&r.variant),
            r.stature_m,
            r.mass_kg,
            r.duration_ratio,
            esc(&r.joint),
            r.peak_torque_nm,
            if r.passed { "yes" } else { "no" },
            f(r.min_margin),
            esc(r.binding_check.unwrap_or("—")),
            esc(&failing.join(", ")),
        );
    }
    let notes: String = s
        .notes
        .iter()
        .map(|n| format!("<li>{}</li>", esc(n)))
        .collect();
    let chosen: Vec<String> = d
        .model
        .joints
        .iter()
        .zip(&d.outcome.design)
        .map(|(j, c)| {
            format!(
                "{}: {}",
                j.name,
                c.map_or("none passes".into(), |c| d.parts.candidate_name(&c))
            )
        })
        .collect();
    let body = format!(
        r#"<h1>Sensitivity of the chosen design</h1>
<p>{exo} on {motion}; the chosen drives ({chosen}) fixed, each wearer with their own body on the model and the drives' mass; the same checks as the design.</p>
<ul>{notes}</ul>
<figure id="plot-sensitivity" class="plot">{grid}<figcaption>Which check binds where: each cell the smallest margin of the joint's checks for that wearer (or cadence).</figcaption></figure>
<table><tr><th>variant</th><th>stature (m)</th><th>mass (kg)</th><th>stride duration ×</th><th>joint</th><th>peak torque (N·m)</th><th>passes</th><th>smallest margin</th><th>binding check</th><th>failing checks</th></tr>
{table}</table>
"#,
        exo = esc(&d.model.exo.name),
        motion = esc(&d.model.prepared.motion.motion().name),
        chosen = esc(&chosen.join("; ")),
    );
    crate::page("Exoforge design sensitivity", &body)
}
