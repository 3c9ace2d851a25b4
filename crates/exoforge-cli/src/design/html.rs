//! The self-contained HTML report of a design run (`--report FILE`): inline CSS and SVG plots
//! (plotters), no external resources, and a tiny inline script that counts the plots into
//! `<body data-plots>` (checked by tools/report_check).
//!
//! Figures: `#plot-torque` torque vs % gait cycle without the exoskeleton, with it but without
//! actuators, and with the chosen actuators; `#plot-operating-points` each chosen motor's
//! (ω_m, τ_m) points over its torque–speed envelope; `#plot-mass-margin` every candidate's mass
//! vs smallest margin.

use super::DesignRun;
use exoforge_study::core::sizing::{CheckStatus, JointProfile};
use exoforge_study::design::summary::PractitionerSummary;
use plotters::prelude::*;

pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.08).max(1e-9);
    (lo - pad, hi + pad)
}

pub(super) type Series<'a> = (&'a str, RGBColor, Vec<(f64, f64)>);

pub(super) fn line_chart(
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 360)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = range(series.iter().flat_map(|s| s.2.iter().map(|p| p.0)));
        let (y0, y1) = range(series.iter().flat_map(|s| s.2.iter().map(|p| p.1)));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, color, pts) in series {
            let c = *color;
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

fn operating_chart(
    title: &str,
    points: &[(f64, f64)],
    envelope: Option<(f64, f64)>,
    continuous: Option<f64>,
) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 380)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (wmax, tmax) = points.iter().fold((0.0f64, 0.0f64), |(w, t), p| {
            (w.max(p.0.abs()), t.max(p.1.abs()))
        });
        let (w_lim, t_lim) = match envelope {
            Some((ts, w0)) => (w0.max(wmax) * 1.1, (ts.min(4.0 * tmax)).max(tmax) * 1.2),
            None => (wmax * 1.2 + 1e-9, tmax * 1.2 + 1e-9),
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-w_lim..w_lim, -t_lim..t_lim)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("motor speed ω_m (rad/s)")
            .y_desc("motor torque τ_m (N·m)")
            .draw()
            .map_err(|e| e.to_string())?;
        if let Some((ts, w0)) = envelope {
            // |τ/T_s + ω/ω₀| = 1: two parallel lines.
            for sign in [1.0, -1.0] {
                let line = [
                    (-w_lim, ts * (sign + w_lim / w0)),
                    (w_lim, ts * (sign - w_lim / w0)),
                ];
                let s = chart
                    .draw_series(LineSeries::new(line, RED.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
                if sign > 0.0 {
                    s.label("envelope at the supply voltage").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2))
                    });
                }
            }
        }
        if let Some(tc) = continuous {
            for sign in [1.0, -1.0] {
                let s = chart
                    .draw_series(LineSeries::new(
                        [(-w_lim, sign * tc), (w_lim, sign * tc)],
                        BLUE.stroke_width(1),
                    ))
                    .map_err(|e| e.to_string())?;
                if sign > 0.0 {
                    s.label("± max. continuous torque")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
                }
            }
        }
        chart
            .draw_series(
                points
                    .iter()
                    .map(|&(w, t)| Circle::new((w, t), 3, BLACK.filled())),
            )
            .map_err(|e| e.to_string())?
            .label("operating points over the cycle")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLACK.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

const COLORS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
];

/// Per joint: name, colour, passing and rejected (mass, margin) points.
type Group = (String, RGBColor, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn scatter_chart(groups: &[Group]) -> Result<String, String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 400)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let all = groups.iter().flat_map(|g| g.2.iter().chain(&g.3));
        let (x0, x1) = range(all.clone().map(|p| p.0));
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Candidates: actuator mass vs smallest margin",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0.max(0.0)..x1, -1.05f64..1.05f64)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("motor + gearbox mass (kg)")
            .y_desc("smallest margin (clipped to ±1)")
            .draw()
            .map_err(|e| e.to_string())?;
        for (name, color, pass, fail) in groups {
            let c = *color;
            chart
                .draw_series(
                    fail.iter()
                        .map(|&p| Circle::new(p, 2, c.mix(0.25).filled())),
                )
                .map_err(|e| e.to_string())?;
            chart
                .draw_series(pass.iter().map(|&p| TriangleMarker::new(p, 5, c.filled())))
                .map_err(|e| e.to_string())?
                .label(format!("{name}: ▲ passes every check, ● rejected"))
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, c.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}

fn or_error(r: Result<String, String>) -> String {
    r.unwrap_or_else(|e| format!("<p class=\"err\">plot failed: {}</p>", esc(&e)))
}

pub fn render(d: &DesignRun) -> String {
    let m = &d.model;
    let fractions = d.cycle_fractions();
    let pct = |k: usize| -> Vec<f64> {
        fractions
            .iter()
            .map(|f| 100.0 * f)
            .take(d.bare[k].len())
            .collect()
    };
    // Figure 1.
    let mut torque_svgs = String::new();
    for (k, j) in m.joints.iter().enumerate() {
        let x = pct(k);
        let pts = |p: &JointProfile| -> Vec<(f64, f64)> {
            x.iter().copied().zip(p.torque_nm.iter().copied()).collect()
        };
        let series = [
            (
                "without the exoskeleton",
                RGBColor(120, 120, 120),
                pts(&d.bare[k]),
            ),
            (
                "exoskeleton without actuators",
                RGBColor(31, 119, 180),
                pts(&d.without_actuators[k]),
            ),
            (
                "with the chosen actuators",
                RGBColor(214, 39, 40),
                pts(&d.with_design[k]),
            ),
        ];
        torque_svgs += &or_error(line_chart(
            &format!("{}: actuator torque demand over the gait cycle", j.name),
            "% of the gait cycle",
            "torque (N·m)",
            &series,
        ));
    }
    // Figure 2.
    let mut op_svgs = String::new();
    let finals = d.final_evaluations();
    for (k, j) in m.joints.iter().enumerate() {
        match d.operating_points(k) {
            Some(op) => {
                op_svgs += &or_error(operating_chart(
                    &format!("{}: {} operating points", j.name, op.candidate),
                    &op.points,
                    op.envelope,
                    op.continuous_torque_nm,
                ));
            }
            _ => {
                op_svgs += &format!(
                    "<p class=\"err\">{}: no candidate passes; nothing to plot</p>",
                    esc(&j.name)
                )
            }
        }
    }
    // Figure 3.
    let it = &d.outcome.iterations[d.outcome.verified_in];
    let groups: Vec<_> = m
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let sel = &it.selections[k];
            let (mut pass, mut fail) = (Vec::new(), Vec::new());
            // One marker per (10 g, 0.01 margin) cell keeps the SVG small.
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
                        pass.push(p);
                    } else if c.min_margin.is_finite() {
                        fail.push(p);
                    }
                }
            }
            (j.name.clone(), COLORS[k % 3], pass, fail)
        })
        .collect();
    let scatter = or_error(scatter_chart(&groups));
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
                let st = match ch.status {
                    CheckStatus::Pass => "pass",
                    CheckStatus::Fail => "FAIL",
                    CheckStatus::NotChecked => "not checked",
                    CheckStatus::MissingData => "missing data",
                    CheckStatus::NotApplicable => "n/a",
                };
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
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Exoforge design report</title>
<style>
body {{ font-family: sans-serif; margin: 2em; color: #222; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1.5em; }}
td, th {{ border: 1px solid #ccc; padding: 3px 8px; text-align: right; }}
th {{ background: #f0f0f0; }}
figure {{ margin: 1em 0; }}
.err {{ color: #b00; }}
</style></head>
<body data-plots="0">
<h1>Exoforge drivetrain design</h1>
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
<script>
document.body.setAttribute("data-plots", String(document.querySelectorAll("figure.plot svg").length));
</script>
</body></html>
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
    )
}

/// The practitioner's summary as tables: parts and sources, alternatives, energy, mass budget.
fn practitioner_html(s: &PractitionerSummary) -> String {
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
