//! `exoforge control simulate | bandwidth`: closed-loop simulation of an actuated exoskeleton
//! from a control scenario file (TOML, every unit in the key name; examples in
//! `data/examples/control_*.toml`, equations in `docs/control.md`).
//!
//! - `simulate`: the scenario's cycloid experiments. The report table is the Table V metrics of
//!   Otten et al. (2015), or with `--series` the time series (so that `--series --format csv
//!   --out run.csv` writes it); `--report run.html` writes plots of reference vs response.
//! - `bandwidth`: the torque bandwidth on the fixed-output bench from a PRBS, in the layout of
//!   Table III, at the amplitudes of `--amplitudes-Nm`; `--report` writes Bode plots.

use crate::error::CliError;
use crate::report::{Cell, Report, Staged, Table};
use clap::{Args, Subcommand};
use exoforge_present::tables::control::{self as tables, fmt_list};
use exoforge_study::core::control::config::{ExperimentRun, Scenario};
use exoforge_study::core::control::fit::PARAMETERS;
use exoforge_study::core::control::ident::BandwidthResult;
use exoforge_study::core::control::metrics::GravityResidual;
use serde_json::{json, Value};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ControlArgs {
    #[command(subcommand)]
    command: ControlCommand,
}

#[derive(Subcommand, Debug)]
enum ControlCommand {
    /// Run the cycloid experiments of a scenario: time series, Table V metrics, gravity check.
    Simulate(SimulateArgs),
    /// Torque bandwidth of one actuator on the fixed-output bench from a PRBS (Table III).
    Bandwidth(BandwidthArgs),
    /// Identify the hydraulic plant (dead times, Smith model gain, valve flow gain, rated flow
    /// and overlap, the lines' pressure drop; those in [fit] fixed held) so that the bench
    /// reproduces the file's [fit] target bandwidths (Table III).
    Fit(FitArgs),
}

#[derive(Args, Debug)]
struct FitArgs {
    /// Control scenario (TOML) with [bandwidth] and [fit] tables (default: the bundled
    /// LIMPACT example, data/examples/control_limpact_upper_limb.toml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Most simulated experiments (each runs every target amplitude).
    #[arg(long = "max-evaluations", default_value_t = 150)]
    max_evaluations: usize,
    /// PRBS order during the search (the result is verified with the file's [bandwidth]).
    #[arg(long = "prbs-order", default_value_t = 12)]
    prbs_order: u32,
}

#[derive(Args, Debug)]
struct SimulateArgs {
    /// Control scenario (TOML) (default: the bundled LIMPACT example,
    /// data/examples/control_limpact_upper_limb.toml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Run only this experiment (default: all of the file's).
    #[arg(long)]
    experiment: Option<String>,
    /// Make the report table the time series (every channel of every joint) instead of the
    /// Table V metrics; write it with --format csv|json --out FILE.
    #[arg(long)]
    series: bool,
    /// Interval of the time-series rows (s); default: every controller sample.
    #[arg(long = "series-interval-s", requires = "series")]
    series_interval_s: Option<f64>,
    /// Also write an HTML report with plots of reference vs response to this file.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Simulate virtual stiffnesses at or above the spring stiffness (not passive).
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug)]
struct BandwidthArgs {
    /// Control scenario (TOML) with a [bandwidth] table (or give --joint) (default: the
    /// bundled LIMPACT example, data/examples/control_limpact_upper_limb.toml).
    #[arg(long)]
    config: Option<PathBuf>,
    /// PRBS amplitudes (N·m), comma-separated; default: the file's amplitudes_Nm.
    #[arg(long = "amplitudes-Nm", value_delimiter = ',')]
    amplitudes_nm: Option<Vec<f64>>,
    /// Actuated joint to test (default: the file's bandwidth.joint).
    #[arg(long)]
    joint: Option<String>,
    /// Make the report table the (log-smoothed) frequency responses instead of Table III.
    #[arg(long)]
    response: bool,
    /// Also write an HTML report with Bode and coherence plots to this file.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Accept virtual stiffnesses at or above the spring stiffness.
    #[arg(long)]
    force: bool,
}

pub fn run(args: &ControlArgs) -> Result<Report, CliError> {
    match &args.command {
        ControlCommand::Simulate(a) => simulate(a),
        ControlCommand::Bandwidth(a) => bandwidth(a),
        ControlCommand::Fit(a) => fit(a),
    }
}

fn fit(args: &FitArgs) -> Result<Report, CliError> {
    let fitted = exoforge_study::control::fit_plant(
        args.config.as_deref(),
        args.prbs_order,
        args.max_evaluations,
    )?;
    let (actuator, targets, verified) = (&fitted.actuator, &fitted.targets, &fitted.verified);
    let result = &fitted.result;
    let p = result.parameters;
    let mut report = Report::new(
        format!(
            "{}: plant of {actuator} identified against the target bandwidths",
            fitted.scenario_name
        ),
        [
            "amplitude_Nm",
            "target_3dB_Hz",
            "fitted_3dB_Hz",
            "error_3dB_pct",
            "target_90deg_Hz",
            "fitted_90deg_Hz",
            "error_90deg_pct",
        ]
        .map(String::from)
        .to_vec(),
    );
    let pct = |got: Option<f64>, want: f64| got.map(|g| 100.0 * (g / want - 1.0));
    for (t, r) in targets.iter().zip(verified) {
        report.push(vec![
            t.amplitude_nm.into(),
            t.bandwidth_3db_hz.into(),
            r.bandwidth_3db_hz.into(),
            pct(r.bandwidth_3db_hz, t.bandwidth_3db_hz).into(),
            t.bandwidth_90deg_hz.into(),
            r.bandwidth_90deg_hz.into(),
            pct(r.bandwidth_90deg_hz, t.bandwidth_90deg_hz).into(),
        ]);
    }
    report.note(format!(
        "targets: {}",
        if fitted.targets_source.is_empty() {
            "the file's [fit] table"
        } else {
            &fitted.targets_source
        }
    ));
    let names: Vec<&str> = PARAMETERS.iter().map(|(name, ..)| *name).collect();
    let held: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !result.free.contains(n))
        .collect();
    report.note(format!(
        "Nelder–Mead over ln({}){}: {} evaluations (PRBS order {}, 2 periods), cost {:.4}; verified with the file's PRBS (order {}, {} periods)",
        result.free.join(", "),
        if held.is_empty() {
            String::new()
        } else {
            format!(", {} held at the file's values", held.join(", "))
        },
        result.evaluations,
        fitted.search.order,
        result.cost,
        fitted.verification.order,
        fitted.verification.periods
    ));
    let fitted_values: Vec<String> = names
        .iter()
        .zip(p.values())
        .map(|(name, value)| format!("{name} = {value:.5e}"))
        .collect();
    report.note(format!(
        "fitted, for [actuator.{actuator}]: {}",
        fitted_values.join(", ")
    ));
    // Keyed as in the scenario file (and as free_parameters names them).
    let parameters: serde_json::Map<String, Value> = names
        .iter()
        .zip(p.values())
        .map(|(name, value)| (name.to_string(), json!(value)))
        .collect();
    report
        .metadata
        .insert("parameters".into(), Value::Object(parameters));
    report.metadata.insert("cost".into(), json!(result.cost));
    report
        .metadata
        .insert("free_parameters".into(), json!(result.free));
    Ok(report)
}

fn simulate(args: &SimulateArgs) -> Result<Report, CliError> {
    let run = exoforge_study::control::simulate(
        args.config.as_deref(),
        args.experiment.as_deref(),
        args.force,
    )?;
    let every = match args.series_interval_s {
        None => 1,
        Some(s) if s.is_finite() && s > 0.0 => {
            ((s * run.scenario.simulator.control_rate_hz()).round() as usize).max(1)
        }
        Some(s) => {
            return Err(CliError::input(format!(
                "--series-interval-s {s}; allowed: a positive interval (s)"
            )))
        }
    };
    let metrics = tables::metrics(&run);
    let (table, series_metrics) = if args.series {
        (tables::series(&run, every), Some(metrics))
    } else {
        (metrics, None)
    };
    let mut report = Report::from(table);
    report.notes = tables::simulate_notes(&run);
    report.metadata = tables::simulate_metadata(&run);
    if let Some(path) = &args.report {
        let table = series_metrics.as_ref().unwrap_or(&report.table);
        let html = simulate_html(
            &run.scenario,
            &run.runs,
            table,
            &report.notes,
            run.gravity.as_deref(),
        )?;
        report.files.push(Staged::text("--report", path, &html)?);
        report.note(format!("HTML report written to {}", path.display()));
    }
    Ok(report)
}

/// Table III's layout: per PRBS amplitude, the −3 dB and −90° bandwidths, the mean coherence
/// and the paper's values where it has the amplitude.
fn table_iii_report(scenario: &str, joint: &str, results: &[BandwidthResult]) -> Report {
    let mut r = Report::new(
        format!("{scenario}: torque bandwidth of {joint} (Table III layout)"),
        [
            "amplitude_Nm",
            "bandwidth_3dB_Hz",
            "bandwidth_90deg_Hz",
            "mean_coherence",
            "paper_bandwidth_3dB_Hz",
            "paper_bandwidth_90deg_Hz",
        ]
        .map(String::from)
        .to_vec(),
    );
    for b in results {
        let paper = PAPER_TABLE_III
            .iter()
            .find(|p| (p.0 - b.amplitude_nm).abs() < 1e-9);
        r.push(vec![
            b.amplitude_nm.into(),
            b.bandwidth_3db_hz.into(),
            b.bandwidth_90deg_hz.into(),
            b.mean_coherence.into(),
            paper.map(|p| p.1).into(),
            paper.map(|p| p.2).into(),
        ]);
    }
    r
}

/// Table III of Otten et al. (2015): amplitude (N·m), −3 dB (Hz), −90° (Hz).
const PAPER_TABLE_III: [(f64, f64, f64); 5] = [
    (1.0, 54.0, 37.0),
    (5.0, 138.0, 74.0),
    (10.0, 124.0, 56.0),
    (15.0, 92.0, 56.0),
    (20.0, 84.0, 54.0),
];

fn bandwidth(args: &BandwidthArgs) -> Result<Report, CliError> {
    let (source, scenario) =
        exoforge_study::control::load_scenario(args.config.as_deref(), args.force)?;
    let exoforge_study::control::BandwidthRun {
        scenario,
        joint,
        plan,
        results,
    } = exoforge_study::control::bandwidth(
        scenario,
        &source,
        args.joint.as_deref(),
        args.amplitudes_nm.clone(),
    )?;
    let sim = &scenario.simulator;
    let name = &sim.joints()[joint].name;
    let (mut report, response_table) = if args.response {
        let mut r = Report::new(
            format!(
                "{}: torque frequency response of {name} (fixed output, 1/20-decade bands)",
                scenario.name
            ),
            [
                "amplitude_Nm",
                "frequency_Hz",
                "gain_dB",
                "phase_deg",
                "coherence",
            ]
            .map(String::from)
            .to_vec(),
        );
        for b in &results {
            let s = b.response.log_smoothed(20);
            for k in 0..s.frequency_hz.len() {
                r.push(vec![
                    b.amplitude_nm.into(),
                    s.frequency_hz[k].into(),
                    (20.0 * s.gain[k].log10()).into(),
                    s.phase_deg[k].into(),
                    s.coherence[k].into(),
                ]);
            }
        }
        (r, Some(table_iii_report(&scenario.name, name, &results)))
    } else {
        (table_iii_report(&scenario.name, name, &results), None)
    };
    let s = &plan.settings;
    report.note(format!(
        "PRBS of order {} ({} samples = {:.3} s per period, {:.4}–{:.0} Hz), {} periods averaged after {} discarded, ±amplitude about 0 N·m, output fixed (q = 0), measured-torque noise σ = {} N·m",
        s.order,
        (1usize << s.order) - 1,
        ((1usize << s.order) - 1) as f64 / s.sample_rate_hz,
        s.sample_rate_hz / ((1usize << s.order) - 1) as f64,
        s.max_frequency_hz,
        s.periods,
        s.transient_periods,
        plan.noise_nm
    ));
    report.note("bandwidths: lowest frequency where the gain falls to −3 dB (re 0 dB) and where the phase reaches −90°; empty = not within the estimate");
    report.note("paper values: Otten et al. 2015 Table III (measured on the LIMPACT motor); comparison in docs/control.md");
    report.metadata.insert(
        "results".into(),
        json!(results
            .iter()
            .map(|b| json!({
                "amplitude_Nm": b.amplitude_nm,
                "bandwidth_3dB_Hz": b.bandwidth_3db_hz,
                "bandwidth_90deg_Hz": b.bandwidth_90deg_hz,
                "mean_coherence": b.mean_coherence,
            }))
            .collect::<Vec<_>>()),
    );
    if let Some(path) = &args.report {
        let table = response_table.as_ref().unwrap_or(&report);
        let html = bandwidth_html(&scenario, name, &results, table, &report.notes)?;
        report.files.push(Staged::text("--report", path, &html)?);
        report.note(format!("HTML report written to {}", path.display()));
    }
    Ok(report)
}

// ---- HTML reports with SVG plots (the exoforge-present kit).

mod plot {
    use crate::error::CliError;
    pub use exoforge_present::plot::{Series, COLORS};

    /// The presentation kit's line chart; `log_x` for Bode plots.
    pub fn lines(
        title: &str,
        x_label: &str,
        y_label: &str,
        series: &[Series],
        log_x: bool,
    ) -> Result<String, CliError> {
        exoforge_present::plot::lines(title, x_label, y_label, series, log_x)
            .map_err(|e| CliError::internal(e.to_string()))
    }
}

use exoforge_present::escape;

/// A report page: the title, the command's notes as a list, then `body`.
fn html_page(title: &str, notes: &[String], body: &str) -> String {
    let notes: String = notes
        .iter()
        .map(|n| format!("<li>{}</li>", escape(n)))
        .collect();
    exoforge_present::page(
        title,
        &format!(
            "<h1>{}</h1>\n<ul>{notes}</ul>\n{body}\n<p style=\"color:#777\">exoforge control — equations and definitions in docs/control.md</p>",
            escape(title)
        ),
    )
}

fn simulate_html(
    scenario: &Scenario,
    runs: &[ExperimentRun],
    metrics: &Table,
    notes: &[String],
    gravity: Option<&[GravityResidual]>,
) -> Result<String, CliError> {
    let sim = &scenario.simulator;
    let mut body = String::new();
    for run in runs {
        body += &format!("<h2>Experiment “{}”</h2>", escape(&run.name));
        body += &format!(
            "<p>{}</p>",
            escape(
                &run.outcome
                    .trip
                    .as_ref()
                    .map_or("No safety stop.".to_string(), |t| t.to_string())
            )
        );
        let name = Cell::Text(run.name.clone());
        body += &metrics.html_table(|row| row.first() == Some(&name));
        // At most ≈ 2000 points per line keeps the page small.
        let log = &run.log;
        let stride = (log.len() / 2000).max(1);
        let errors: Vec<plot::Series> = sim
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| plot::Series {
                label: joint.name.clone(),
                points: (0..log.len())
                    .step_by(stride)
                    .map(|k| (log.time_s[k], 1e3 * log.tracking_error_rad(j, k)))
                    .collect(),
                color: &plot::COLORS[j % plot::COLORS.len()],
            })
            .collect();
        body += "<figure>";
        body += &plot::lines(
            &format!("{}: tracking error q_ref − q (every joint)", run.name),
            "time (s)",
            "error (mrad)",
            &errors,
            false,
        )?;
        body += "</figure>";
        for (j, joint) in sim.joints().iter().enumerate() {
            let series = |ch: usize, label: &str, color: usize| plot::Series {
                label: label.to_string(),
                points: log
                    .time_s
                    .iter()
                    .zip(log.channel(j, ch))
                    .step_by(stride)
                    .map(|(t, v)| (*t, *v))
                    .collect(),
                color: &plot::COLORS[color],
            };
            body += "<figure>";
            body += &plot::lines(
                &format!("{}: {} — reference vs response", run.name, joint.name),
                "time (s)",
                "angle (rad)",
                &[series(1, "reference", 0), series(0, "response", 1)],
                false,
            )?;
            body += &plot::lines(
                &format!("{}: {} — torque", run.name, joint.name),
                "time (s)",
                "torque (N·m)",
                &[series(3, "reference", 0), series(4, "measured", 1)],
                false,
            )?;
            body += "</figure>";
        }
    }
    if let Some(g) = gravity {
        body += "<h2>Gravity compensation (zero-impedance mode)</h2><table><tr><th>pose (rad)</th><th>gravity load (N·m)</th><th>residual RMS (N·m)</th><th>drift (mrad)</th></tr>";
        for r in g {
            body += &format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                fmt_list(&r.pose_rad, 3),
                fmt_list(&r.gravity_torque_nm, 2),
                fmt_list(&r.residual_nm, 4),
                fmt_list(&r.drift_rad.iter().map(|d| 1e3 * d).collect::<Vec<_>>(), 2)
            );
        }
        body += "</table>";
    }
    Ok(html_page(
        &format!("{}: closed-loop simulation", scenario.name),
        notes,
        &body,
    ))
}

fn bandwidth_html(
    scenario: &Scenario,
    joint: &str,
    results: &[BandwidthResult],
    table: &Report,
    notes: &[String],
) -> Result<String, CliError> {
    let mut body = table.html_table(|_| true);
    let smoothed: Vec<_> = results
        .iter()
        .map(|b| b.response.log_smoothed(40))
        .collect();
    let series = |f: &dyn Fn(usize, usize) -> f64| -> Vec<plot::Series> {
        results
            .iter()
            .zip(&smoothed)
            .enumerate()
            .map(|(i, (b, s))| plot::Series {
                label: format!("{} N·m", b.amplitude_nm),
                points: (0..s.frequency_hz.len())
                    .map(|k| (s.frequency_hz[k], f(i, k)))
                    .collect(),
                color: &plot::COLORS[i % plot::COLORS.len()],
            })
            .collect()
    };
    body += "<figure>";
    body += &plot::lines(
        &format!("{joint}: gain τ_meas / r_τ"),
        "frequency (Hz)",
        "gain (dB)",
        &series(&|i, k| 20.0 * smoothed[i].gain[k].log10()),
        true,
    )?;
    body += &plot::lines(
        &format!("{joint}: phase"),
        "frequency (Hz)",
        "phase (deg)",
        &series(&|i, k| smoothed[i].phase_deg[k]),
        true,
    )?;
    body += &plot::lines(
        &format!("{joint}: coherence"),
        "frequency (Hz)",
        "coherence γ²",
        &series(&|i, k| smoothed[i].coherence[k]),
        true,
    )?;
    body += "</figure>";
    Ok(html_page(
        &format!("{}: torque bandwidth of {joint}", scenario.name),
        notes,
        &body,
    ))
}
