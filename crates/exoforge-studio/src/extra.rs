//! The Population (`population::run_population` in the background, with progress), Hydraulics
//! (`DesignModel::hydraulic`) and Control panels, and the design's JSON/CSV export (fields of
//! the typed `DesignRun`, nothing computed).

use crate::{bad_request, blocking, read_multipart, Shared};
use axum::extract::{Multipart, State};
use axum::response::{Html, IntoResponse, Response};
use exoforge_present::escape as esc;
use exoforge_present::plot::{self, Series, COLORS};
use exoforge_study::core::anthropometry::{BspModel, Sex};
use exoforge_study::core::population::coverage::CoverageReport;
use exoforge_study::core::population::sample::Sampling;
use exoforge_study::core::population::stats::GroupStats;
use exoforge_study::core::population::METRIC_NAMES;
use exoforge_study::design::{study_from_file, DesignRun};
use exoforge_study::hydraulic::LegInputs;
use exoforge_study::population::{
    fitted_model, run_population, PopulationSetup, SexChoice, Shard, SubjectSource,
};
use serde_json::{json, Map, Value};
use std::fmt::Write;

/// The background population run.
#[derive(Default)]
pub struct PopulationJob {
    pub running: bool,
    pub done: u64,
    pub total: u64,
    pub result: Option<Result<PopulationOutcome, String>>,
}

/// What a finished run shows.
pub struct PopulationOutcome {
    pub all: GroupStats,
    pub coverage: Option<CoverageReport>,
    pub notes: Vec<String>,
    pub elapsed_s: f64,
}

/// The population form (its fields are the CLI's `--sample N --seed S --actuators-for`).
pub fn population_form() -> String {
    "<h2>Population</h2><form id=\"population-form\" class=\"inline\">\
<label>subjects N (–) <input name=\"n\" value=\"2000\" size=\"7\"></label>\
<label>seed (–) <input name=\"seed\" value=\"1\" size=\"5\"></label>\
<label>actuators sized for <select name=\"sex\"><option>male</option><option>female</option></select></label>\
<label>stature (m) <input name=\"stature_m\" value=\"1.75\" size=\"5\"></label>\
<label>mass (kg) <input name=\"mass_kg\" value=\"75\" size=\"5\"></label>\
<button>run in the background</button></form><div id=\"population-status\"></div>\
<p class=\"muted small\">NHANES 2017–2020 adults (both sexes, log-normal), the current study's motion and exoskeleton; coverage: share of subjects whose demand the actuators sized for the given person meet, with its 95 % Wilson interval (docs/population.md).</p>"
        .into()
}

/// Starts a population run of the current study in the background.
pub async fn population_start(State(s): State<Shared>, m: Multipart) -> Response {
    let posted = match read_multipart(m).await {
        Ok(p) => p,
        Err(r) => return r,
    };
    let field = |k: &str| {
        posted
            .fields
            .get(k)
            .map(|v| v.trim().to_string())
            .unwrap_or_default()
    };
    let parse = |k: &str, label: &str| -> Result<f64, Response> {
        field(k)
            .parse::<f64>()
            .map_err(|_| bad_request(format!("{label}: '{}' is not a number", field(k))))
    };
    let (n, seed, h, mass) = match (
        parse("n", "subjects N"),
        parse("seed", "seed"),
        parse("stature_m", "stature (m)"),
        parse("mass_kg", "mass (kg)"),
    ) {
        (Ok(a), Ok(b), Ok(c), Ok(d)) => (a, b, c, d),
        (Err(e), ..) | (_, Err(e), ..) | (_, _, Err(e), _) | (.., Err(e)) => return e,
    };
    if !((1.0..=1e6).contains(&n) && n.fract() == 0.0 && seed >= 0.0 && seed.fract() == 0.0) {
        return bad_request(format!("subjects N = {n}, seed = {seed}; allowed: N a whole number from 1 to 1000000 (the page's limit; the CLI takes more), seed a whole number ≥ 0"));
    }
    let sex = if field("sex") == "female" {
        Sex::Female
    } else {
        Sex::Male
    };
    let Some(cur) = s.current() else {
        return bad_request("no study evaluated yet".into());
    };
    let job = s.population.clone();
    {
        let Ok(mut j) = job.lock() else {
            return bad_request("population state unavailable".into());
        };
        if j.running {
            return bad_request("a population run is already going".into());
        }
        *j = PopulationJob {
            running: true,
            total: n as u64,
            ..Default::default()
        };
    }
    let dir = s.config.upload_dir.clone();
    std::thread::spawn(move || {
        let result = (|| -> Result<PopulationOutcome, String> {
            let cfg = cur.form.design_file(&dir).map_err(|e| e.message)?;
            let study = study_from_file(&cfg, None).map_err(|e| e.to_string())?;
            let setup =
                PopulationSetup::new(&study, BspModel::DeLeva1996).map_err(|e| e.to_string())?;
            let capability = setup
                .capability_for(sex, h, mass)
                .map_err(|e| format!("actuators sized for: {e}"))?;
            capability.validate()?;
            let (model, mut notes) = fitted_model(SexChoice::Both, false, 0.5, Sampling::LogNormal)
                .map_err(|e| e.to_string())?;
            let source = SubjectSource::Sampled {
                model,
                count: n as u64,
                seed: seed as u64,
            };
            notes.extend(setup.notes.iter().cloned());
            let run = run_population(
                &setup,
                &source,
                Some(capability),
                Shard::WHOLE,
                None,
                None,
                &mut |done, total| {
                    if let Ok(mut j) = job.lock() {
                        j.done = done;
                        j.total = total;
                    }
                },
            )
            .map_err(|e| e.to_string())?;
            Ok(PopulationOutcome {
                coverage: run.part.stats.coverage.map(|c| c.report(0.95)),
                all: run.part.stats.all,
                notes,
                elapsed_s: run.elapsed_s,
            })
        })();
        if let Ok(mut j) = job.lock() {
            j.running = false;
            j.result = Some(result);
        }
    });
    population_status(State(s)).await
}

/// The run's progress, or its result: coverage with its interval and the histograms.
pub async fn population_status(State(s): State<Shared>) -> Response {
    let Ok(j) = s.population.lock() else {
        return bad_request("population state unavailable".into());
    };
    if j.running {
        let pct = 100.0 * j.done as f64 / j.total.max(1) as f64;
        return Html(format!(
            "<div data-running=\"1\" id=\"population-progress\"><progress max=\"100\" value=\"{pct:.0}\"></progress> {} of {} subjects</div>",
            j.done, j.total
        ))
        .into_response();
    }
    let Some(result) = &j.result else {
        return Html(String::new()).into_response();
    };
    let o = match result {
        Ok(o) => o,
        Err(e) => {
            return Html(format!(
                "<div class=\"field-error\" role=\"alert\">{}</div>",
                esc(e)
            ))
            .into_response()
        }
    };
    let mut h = format!(
        "<div id=\"population-result\"><p>{} subjects in {:.2} s.</p>",
        o.all.count(),
        o.elapsed_s
    );
    if let Some(c) = &o.coverage {
        let _ = write!(
            h,
            "<table class=\"data\"><thead><tr><th>subjects (–)</th><th>covered (–)</th><th>coverage (%)</th><th>95 % interval (%)</th><th>binding check</th><th>scale for 95 % (–)</th></tr></thead><tbody><tr><td>{}</td><td>{}</td><td id=\"coverage\">{:.1}</td><td>{:.1}–{:.1}</td><td>{}</td><td>{:.3}</td></tr></tbody></table>",
            c.n,
            c.covered,
            100.0 * c.share,
            100.0 * c.ci95_low,
            100.0 * c.ci95_high,
            esc(c.binding_check.as_deref().unwrap_or("—")),
            c.scale_for_target
        );
    }
    h += "<div class=\"charts\">";
    let ps: Vec<f64> = (0..=20).map(|k| 0.01 + 0.98 * k as f64 / 20.0).collect();
    for (k, name) in METRIC_NAMES
        .iter()
        .enumerate()
        .filter(|(_, n)| n.ends_with("peak_torque_Nm") || n.ends_with("peak_power_W"))
    {
        let acc = &o.all.metrics[k];
        let q = acc.percentiles(&ps);
        let quantiles: [f64; 21] = std::array::from_fn(|i| q[i]);
        h += &plot::histogram(
            name,
            &quantiles,
            &[
                ("P5", acc.percentile(0.05)),
                ("P50", acc.percentile(0.5)),
                ("P95", acc.percentile(0.95)),
            ],
        );
    }
    h += "</div><details><summary>notes</summary><ul>";
    for n in &o.notes {
        let _ = write!(h, "<li>{}</li>", esc(n));
    }
    Html(h + "</ul></details></div>").into_response()
}

/// Cylinder sizing of the current study (`DesignModel::hydraulic`, the bundled leg layout):
/// the per-joint summary and length / velocity / pressure over the cycle.
pub async fn hydraulics(State(s): State<Shared>) -> Response {
    let Some(cur) = s.current() else {
        return bad_request("no study evaluated yet".into());
    };
    let catalog = s.config.catalog.clone();
    let r = blocking(move || -> Result<String, String> {
        let cat = catalog.open().map_err(|e| e.to_string())?;
        let model = &cur.design.model;
        let demand = model.hydraulic_demand().map_err(|e| e.to_string())?;
        let inputs = LegInputs {
            geometry: None,
            pressure_mpa: None,
            rotary_at_every_joint: false,
        };
        let leg = model
            .hydraulic(&demand, &inputs, &cat)
            .map_err(|e| e.to_string())?;
        let mut h = format!("<h2>Hydraulics</h2><p>supply {:.2} MPa; bundled leg layout (data/examples/hydraulic_leg.toml); demand: the design's actuator torque.</p>", leg.supply_pa / 1e6);
        h += "<table class=\"data\"><thead><tr><th>joint</th><th>kind</th><th>stroke (mm)</th><th>peak piston velocity (m/s)</th><th>peak pressure (MPa)</th><th>peak flow (L/min)</th><th>peak power (W)</th><th>source</th></tr></thead><tbody>";
        for j in &leg.joints {
            let sm = j.summary.as_ref();
            let f = |v: Option<f64>, k: f64, d: usize| v.map_or("—".into(), |x| format!("{:.d$}", x * k));
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(&j.name),
                esc(j.kind),
                f(sm.map(|s| s.stroke_m), 1e3, 1),
                f(sm.map(|s| s.peak_rate_mps), 1.0, 3),
                f(sm.map(|s| s.peak_pressure_pa), 1e-6, 2),
                f(sm.map(|s| s.peak_supply_flow_m3ps), 6e4, 2),
                f(sm.map(|s| s.peak_power_w), 1.0, 1),
                esc(&j.source)
            );
        }
        h += "</tbody></table><div class=\"charts\">";
        let pct: Vec<f64> = model.prepared.cycle_fractions().iter().map(|f| 100.0 * f).collect();
        let charts: [(&str, &str, f64, PerSample); 3] = [
            ("Cylinder length", "length (mm)", 1e3, |j| j.samples.iter().flatten().map(|s| s.state.length_m).collect()),
            ("Piston velocity", "velocity (m/s)", 1.0, |j| j.samples.iter().flatten().map(|s| s.state.rate_mps).collect()),
            ("Required supply pressure", "pressure (MPa)", 1e-6, |j| j.pressure_pa.clone()),
        ];
        for (title, y, k, f) in charts {
            let series: Vec<Series> = leg
                .joints
                .iter()
                .enumerate()
                .filter(|(_, j)| !f(j).is_empty())
                .map(|(i, j)| Series {
                    label: j.name.clone(),
                    points: pct.iter().zip(f(j)).filter(|(_, v)| v.is_finite()).map(|(x, v)| (*x, v * k)).collect(),
                    color: &COLORS[i % COLORS.len()],
                })
                .collect();
            h += &plot::lines(title, "% of the gait cycle", y, &series, false).unwrap_or_else(|e| esc(&e.to_string()));
        }
        Ok(h + "</div>")
    })
    .await;
    match r {
        Ok(Ok(h)) => Html(h).into_response(),
        Ok(Err(e)) => bad_request(e),
        Err(r) => r,
    }
}

/// One value per stride sample of a joint's cylinder.
type PerSample = fn(&exoforge_study::hydraulic::JointResult) -> Vec<f64>;

/// The Control panel: the bundled LIMPACT upper-limb scenario's slow cycloid experiment
/// through the study's control pipeline (`exoforge_study::control`), its Table V metrics per
/// joint and the tracked angles.
pub async fn control() -> Response {
    let r = blocking(move || -> Result<String, String> {
        let (source, text) = exoforge_study::control::LIMPACT_EXAMPLE;
        let scenario = exoforge_study::control::scenario_from_text(source, text, false)
            .map_err(|e| e.to_string())?;
        let run = exoforge_study::control::simulate_scenario(scenario, source, Some("slow"))
            .map_err(|e| e.to_string())?;
        let mut h = format!(
            "<h2>Control</h2><p>{} — {} (the slow cycloids; <code>exoforge control simulate --config {source}</code> runs both, <code>control bandwidth</code> the Bode plots).</p>",
            esc(&run.scenario.name),
            esc(source)
        );
        for (experiment, rms) in run.runs.iter().zip(&run.rms_joint_torque_nm) {
            h += &format!(
                "<h3>{}</h3><table class=\"data\"><thead><tr><th>joint</th><th>tracking error (rad)</th><th>overshoot (%)</th><th>static error (rad)</th><th>settling time (s)</th><th>coupling error (rad)</th><th>from</th><th>RMS joint torque (N·m)</th></tr></thead><tbody>",
                esc(&experiment.name)
            );
            for (m, t) in experiment.metrics.iter().zip(rms) {
                let f = |v: Option<f64>| v.filter(|x| x.is_finite()).map_or("—".to_string(), |x| format!("{x:.4}"));
                h += &format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{t:.2}</td></tr>",
                    esc(&m.joint),
                    f(Some(m.tracking_error_rad)),
                    f(Some(m.overshoot_pct)),
                    f(Some(m.static_error_rad)),
                    f(m.settling_time_s),
                    f(m.coupling_error_rad),
                    esc(m.coupling_from.as_deref().unwrap_or("—"))
                );
            }
            h += "</tbody></table>";
        }
        Ok(h)
    })
    .await;
    match r {
        Ok(Ok(h)) => Html(h).into_response(),
        Ok(Err(e)) => bad_request(e),
        Err(r) => r,
    }
}

/// The design's results as JSON: the study's one design layout
/// (`exoforge_study::design::json::metadata`, as `exoforge design --format json`), with the
/// exoskeleton and motion named.
pub fn design_json(d: &DesignRun) -> Value {
    let mut m = Map::new();
    m.insert("exoskeleton".into(), json!(d.model.exo_name));
    m.insert(
        "motion".into(),
        json!(d.model.prepared.motion.motion().name),
    );
    m.extend(exoforge_study::design::json::metadata(d));
    Value::Object(m)
}

/// The design's table as CSV: `exoforge design --format csv`'s rows
/// (`exoforge_present::tables::design::summary`, units in the column names).
pub fn design_csv(d: &DesignRun) -> String {
    exoforge_present::tables::design::summary(d).to_csv()
}
