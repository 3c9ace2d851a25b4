//! `exoforge design --actuation hydraulic`: the main job's person, exoskeleton and motion, with
//! hydraulic cylinders (the bundled leg layout, or `--geometry`) instead of motor + gearbox.
//! The demand is the design's actuator torque (assistance fraction and safety factor applied,
//! exoskeleton frame and payload on the model); the evaluation is `exoforge hydraulic`'s
//! ([`crate::hydraulic::evaluate_leg`]). The HTML report plots cylinder length, piston
//! velocity and required pressure over the gait cycle.

use super::html::{esc, line_chart, Series};
use super::DesignArgs;
use crate::error::CliError;
use crate::report::{Report, Staged};
use exoforge_present::tables::hydraulic::summary as summary_table;
use exoforge_study::core::hydraulics::cylinder::CylinderSample;
use exoforge_study::design::hydraulic_summary::HydraulicSummary;
use exoforge_study::design::summary::EnergyOptions;
use exoforge_study::design::{catalog_from_file, study_from_file, DesignModel};
use exoforge_study::hydraulic::{JointResult, LegHydraulics, LegInputs};
use plotters::style::{RGBColor, BLUE, GREEN, RED};

const COLORS: [RGBColor; 3] = [BLUE, RED, GREEN];

/// Runs the hydraulic design and writes the HTML report if asked.
pub fn run(args: &DesignArgs) -> Result<Report, CliError> {
    if args.explain.is_some() {
        return Err(CliError::input(
            "--explain applies to --actuation electric (motor + gearbox candidates)",
        ));
    }
    let cfg = super::config(args)?;
    let prepared = study_from_file(&cfg, args.config.as_deref())?.prepare()?;
    let model = DesignModel::new(prepared, &cfg)?;
    let catalog =
        catalog_from_file(&cfg, args.config.as_deref(), super::catalog_choice(args)?).open()?;
    let inputs = LegInputs {
        geometry: args.geometry.as_ref(),
        pressure_mpa: args.pressure_mpa,
        rotary_at_every_joint: false,
    };
    let demand = model.hydraulic_demand()?;
    let leg = model.hydraulic(&demand, &inputs, &catalog)?;
    let title = format!(
        "Hydraulic design: {} on {}",
        model.exo.name,
        model.prepared.motion.motion().name
    );
    // The other technology for the same demand: a rotary vane motor on every joint's axis.
    let rotary = model.hydraulic(
        &demand,
        &LegInputs {
            rotary_at_every_joint: true,
            ..inputs
        },
        &catalog,
    )?;
    let practitioner = model.hydraulic_summary(
        &demand,
        &leg,
        Some(&rotary),
        &EnergyOptions::from_file(&cfg)?,
    );
    let lines = summary_lines(&practitioner);
    let mut r: Report = summary_table(&title, &leg).into();
    if let Some(path) = &args.report {
        let html = render(&model, &leg, &r, &lines);
        r.files.push(Staged::text("--report", path, &html)?);
    }
    let mut notes: Vec<String> = model.notes.clone();
    notes.push("demand: the design's actuator torque per joint (assistance fraction × safety factor, exoskeleton without actuators on the model)".into());
    notes.extend(leg.notes.iter().cloned());
    notes.extend(lines.iter().map(|l| format!("summary {l}")));
    r.notes = notes;
    r.metadata.insert(
        "summary".into(),
        serde_json::to_value(&practitioner).unwrap_or(serde_json::Value::Null),
    );
    Ok(r)
}

/// The practitioner's summary as sentences (terminal notes and the HTML report).
fn summary_lines(s: &HydraulicSummary) -> Vec<String> {
    let mut out: Vec<String> = s
        .joints
        .iter()
        .map(|j| {
            format!(
                "{}: {} {}; per stride (one leg) positive work {:.2} J, drawn at the supply {:.2} J (a load-following supply: {:.2} J); flow mean {:.3} L/min, peak {:.3} L/min",
                j.joint,
                j.kind,
                j.size,
                j.positive_work_j,
                j.supply_energy_j,
                j.load_energy_j,
                6e4 * j.mean_flow_m3ps,
                6e4 * j.peak_flow_m3ps
            )
        })
        .collect();
    for j in &s.joints {
        if let Some(a) = &j.alternative {
            out.push(format!(
                "{} other technology: {} {}{}; {}; drawn at the supply {:.2} J per stride (one leg)",
                j.joint,
                a.kind,
                a.size,
                a.mass_kg
                    .map_or(String::new(), |m| format!(", {m:.3} kg (catalog)")),
                if a.passes {
                    "passes every check".to_string()
                } else {
                    a.failing.join("; ")
                },
                a.supply_energy_j
            ));
        }
    }
    out.push(format!(
        "supply (both legs, the other half a stride later): flow mean {:.3} L/min, peak {:.3} L/min; a pump of the mean flow needs an accumulator of {:.1} cm³ (the swing of ∫(Q − Q̄)dt); pump hydraulic power {:.1} W with it, {:.1} W without",
        6e4 * s.mean_flow_m3ps,
        6e4 * s.peak_flow_m3ps,
        1e6 * s.accumulator_volume_m3,
        s.pump_power_mean_w,
        s.pump_power_peak_w
    ));
    out.push(format!(
        "energy per stride (both legs): {:.2} J drawn at {:.2} MPa, {:.2} J at a load-following supply, {:.2} J positive work at the joints",
        s.supply_energy_per_stride_j,
        s.supply_pa / 1e6,
        s.load_energy_per_stride_j,
        s.positive_work_per_stride_j
    ));
    out.push(format!(
        "battery (lower bound): {:.2} h of walking at {:.1} strides per minute = {:.1} Wh of hydraulic energy = {:.3} kg of cells at {:.0} Wh/kg ({}), {} the payload of {:.3} kg",
        s.options.walking_time_h,
        s.strides_per_hour / 60.0,
        s.battery_energy_wh,
        s.battery_cell_mass_kg,
        s.options.energy_density_wh_per_kg,
        s.energy_density_source,
        if s.battery_cell_mass_kg <= s.payload_kg { "within" } else { "MORE than" },
        s.payload_kg
    ));
    out.push(format!(
        "worn mass known (both legs): {:.3} kg = {}; cylinders, hoses, valves and pump: not known",
        s.known_worn_mass_kg,
        super::mass_items_text(&s.mass_budget)
    ));
    out.extend(s.notes.iter().cloned());
    out
}

/// Per joint, one value per stride sample (cylinders only: empty for a rotary motor).
fn per_sample(j: &JointResult, f: &dyn Fn(&CylinderSample) -> f64) -> Vec<f64> {
    j.samples.iter().flatten().map(f).collect()
}

fn render(
    model: &DesignModel,
    leg: &LegHydraulics,
    summary: &Report,
    practitioner: &[String],
) -> String {
    let pct: Vec<f64> = model
        .prepared
        .cycle_fractions()
        .iter()
        .map(|f| 100.0 * f)
        .collect();
    let chart = |title: &str, y: &str, f: &dyn Fn(&JointResult) -> Vec<f64>, k: f64| {
        let series: Vec<Series> = leg
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| !f(j).is_empty())
            .map(|(i, j)| {
                (
                    j.name.as_str(),
                    COLORS[i % 3],
                    pct.iter()
                        .zip(f(j).iter())
                        .filter(|(_, v)| v.is_finite())
                        .map(|(x, v)| (*x, v * k))
                        .collect(),
                )
            })
            .collect();
        match line_chart(title, "gait cycle (%)", y, &series) {
            Ok(svg) => svg,
            Err(e) => format!("<p class=\"err\">plot failed: {}</p>", esc(&e)),
        }
    };
    let length = chart(
        "Cylinder length",
        "length (mm)",
        &|j| per_sample(j, &|s| s.state.length_m),
        1000.0,
    );
    let velocity = chart(
        "Piston velocity",
        "velocity (m/s)",
        &|j| per_sample(j, &|s| s.state.rate_mps),
        1.0,
    );
    let pressure = chart(
        "Required supply pressure",
        "pressure (MPa)",
        &|j| j.pressure_pa.clone(),
        1e-6,
    );
    let table = summary.render(crate::report::Format::Table);
    let practitioner: String = practitioner
        .iter()
        .map(|l| format!("<li>{}</li>", esc(l)))
        .collect();
    let body = format!(
        r#"<h1>Exoforge hydraulic design</h1>
<p>{exo} on {motion}; supply {supply:.2} MPa.</p>
<h2>Per joint</h2>
<pre>{table}</pre>
<h2>Practitioner's summary</h2>
<ul id="practitioner">{practitioner}</ul>
<h2>Cylinder length</h2>
<figure id="plot-length" class="plot">{length}<figcaption>Pin-to-pin length L(q) over the gait cycle.</figcaption></figure>
<h2>Piston velocity</h2>
<figure id="plot-velocity" class="plot">{velocity}<figcaption>L̇ = Σ ∂L/∂qⱼ q̇ⱼ (+ = extending).</figcaption></figure>
<h2>Pressure</h2>
<figure id="plot-pressure" class="plot">{pressure}<figcaption>p(t) = |τ|/(A·|∂L/∂q|)/(1 − loss), the chamber area matching the force direction, for the chosen bore.</figcaption></figure>
"#,
        exo = esc(&model.exo.name),
        motion = esc(&model.prepared.motion.motion().name),
        supply = leg.supply_pa / 1e6,
        table = esc(&table),
    );
    exoforge_present::page("Exoforge hydraulic design report", &body)
}
