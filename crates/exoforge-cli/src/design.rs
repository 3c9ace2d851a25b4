//! `exoforge design`: the main job. For each actuated joint of a person wearing an exoskeleton
//! over a motion: the requirement, every motor × gearbox of the catalog checked at every sample,
//! the continuous gear-ratio study, the mass-feedback loop (chosen actuators on the model,
//! torques recomputed, until the choice is stable), ranking, Pareto front, `--explain PART`,
//! `--report report.html`, and `--method kavalieros2022` (the paper's rule beside the dynamic
//! result). Docs: docs/design.md.

mod html;
mod hydraulic;
mod paper;

use crate::error::CliError;
use crate::report::{Cell, Report, Staged};
use clap::{Args, ValueEnum};
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::core::sizing::{
    Candidate, CheckId, CheckStatus, LoopStatus, RankBy, RotorInertiaPolicy,
};
use exoforge_study::design::compare::Comparison;
use exoforge_study::design::json::{self as design_json, checks_json};
use exoforge_study::design::sensitivity::Sensitivity;
use exoforge_study::design::summary::{
    failing as summary_failing, FailingCheck, MassItem, PractitionerSummary,
};
use exoforge_study::design::{design_from_file, DesignRun};
use exoforge_study::io::design_toml::DesignFile;
use serde_json::{json, Value};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DesignMethod {
    /// Exoforge: dynamic torques, every motor and gearbox check, mass feedback.
    Exoforge,
    /// Exoforge's design with the support/swing model instead of a ground reaction (estimated
    /// from the kinematics when the motion has none measured).
    SupportSwing,
    /// Kavalieros et al. (2022): eq. (1)–(4) as printed, peak + one SD against nominal torque ×
    /// 160, side by side with Exoforge's result for the same inputs.
    Kavalieros2022,
}

#[derive(Args, Debug)]
pub struct DesignArgs {
    /// Design configuration (TOML, units in key names; example: data/examples/design.toml).
    /// Without it: the bundled defaults (docs/design.md).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The catalog database (default: the config's `catalog`, else $EXOFORGE_CATALOG, else the
    /// user's catalog, created from the bundled data on first use).
    #[arg(long, value_name = "PATH")]
    pub catalog: Option<PathBuf>,
    /// Use the pristine bundled catalog rows (in memory) instead of the user's catalog.
    #[arg(long, conflicts_with = "catalog")]
    pub bundled: bool,
    /// Sourced figures only: drop every derived catalog value (a part whose required figure is
    /// only derived is left out).
    #[arg(long = "strict-data")]
    pub strict_data: bool,
    /// Also consider catalog rows whose identity is uncertain (skipped by default).
    #[arg(long = "allow-uncertain-identity")]
    pub allow_uncertain_identity: bool,
    /// Write a self-contained HTML report with SVG plots to this file.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Print every check of one candidate at each joint: MOTOR, GEARBOX or 'MOTOR+GEARBOX'
    /// (catalog keys; a lone part is paired with its best partner).
    #[arg(long, value_name = "PART")]
    pub explain: Option<String>,
    /// Check a given design at every sized joint beside the chosen one: 'MOTOR+GEARBOX' (or
    /// 'MOTOR' for an integrated actuator; catalog keys). Repeatable.
    #[arg(long, value_name = "DESIGN")]
    pub compare: Vec<String>,
    /// The chosen design's margins across wearers (P5–P95 stature and mass of the sex) and,
    /// for motions without measured ground reactions, cadences: which check binds where.
    #[arg(long)]
    pub sensitivity: bool,
    #[arg(long, value_enum, default_value = "exoforge")]
    pub method: DesignMethod,
    /// Rank by mass (default), price or margin (overrides the config).
    #[arg(long = "rank-by", value_name = "mass|price|margin")]
    pub rank_by: Option<String>,
    /// How many candidates to list per joint (overrides the config; default 5).
    #[arg(long = "top-k")]
    pub top_k: Option<usize>,
    /// No progress bar on stderr (as `population --no-progress`).
    #[arg(long = "no-progress", alias = "quiet")]
    pub quiet: bool,
    /// Electric (motor + gearbox, the default) or hydraulic (cylinders on the bundled leg layout
    /// or --geometry; docs/hydraulics.md).
    #[arg(long, value_enum, default_value = "electric")]
    pub actuation: Actuation,
    /// With --actuation hydraulic: cylinder geometry TOML (data/examples/hydraulic_leg.toml).
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// With --actuation hydraulic: supply pressure (MPa; default the geometry's, else 8).
    #[arg(long = "pressure-MPa")]
    pub pressure_mpa: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Actuation {
    /// Motor + gearbox from the catalog.
    Electric,
    /// Hydraulic cylinders (exoforge hydraulic's evaluation).
    Hydraulic,
}

fn status_name(s: CheckStatus) -> &'static str {
    match s {
        CheckStatus::Pass => "pass",
        CheckStatus::Fail => "FAIL",
        CheckStatus::NotChecked => "not checked",
        CheckStatus::MissingData => "MISSING DATA",
        CheckStatus::NotApplicable => "n/a",
    }
}

/// A terminal progress bar on stderr (only when stderr is a terminal).
struct Progress {
    on: bool,
    start: Instant,
}

impl Progress {
    fn new(quiet: bool) -> Self {
        Self {
            on: !quiet && std::io::stderr().is_terminal(),
            start: Instant::now(),
        }
    }
    fn show(&self, done: usize, total: usize, what: &str) {
        if !self.on {
            return;
        }
        let width = 30;
        let filled = (width * done / total.max(1)).min(width);
        let _ = write!(
            std::io::stderr(),
            "\r[{}{}] {what} ({:.1} s)   ",
            "#".repeat(filled),
            "-".repeat(width - filled),
            self.start.elapsed().as_secs_f64()
        );
    }
    fn done(&self) {
        if self.on {
            let _ = writeln!(std::io::stderr());
        }
    }
}

fn rank_by(args: &DesignArgs) -> Result<Option<RankBy>, CliError> {
    match args.rank_by.as_deref() {
        None => Ok(None),
        Some("mass") => Ok(Some(RankBy::Mass)),
        Some("price") => Ok(Some(RankBy::Price)),
        Some("margin") => Ok(Some(RankBy::Margin)),
        Some(other) => Err(CliError::input(format!(
            "--rank-by '{other}'; allowed: mass, price, margin"
        ))),
    }
}

/// The design file of `--config` (the defaults without one).
pub fn config(args: &DesignArgs) -> Result<DesignFile, CliError> {
    let mut cfg = match &args.config {
        Some(p) => DesignFile::read(p).map_err(|e| CliError::input(e.0))?,
        None => DesignFile::default(),
    };
    if args.method == DesignMethod::SupportSwing {
        cfg.torque_method = Some("support-swing".into());
    }
    Ok(cfg)
}

/// The catalog of `--catalog` / `--bundled`.
pub fn catalog_choice(args: &DesignArgs) -> Result<CatalogChoice, CliError> {
    Ok(CatalogChoice::from_args(
        args.catalog.clone(),
        args.bundled,
    )?)
}

/// Runs the design the arguments describe.
pub fn execute(args: &DesignArgs) -> Result<DesignRun, CliError> {
    let cfg = config(args)?;
    let progress = Progress::new(args.quiet);
    let policy = DataPolicy {
        use_derived: !args.strict_data,
        allow_identity_uncertain: args.allow_uncertain_identity,
    };
    let run = design_from_file(
        &cfg,
        args.config.as_deref(),
        catalog_choice(args)?,
        policy,
        rank_by(args)?,
        args.top_k,
        &|k, n, what| progress.show(k, n, what),
    )?;
    progress.done();
    Ok(run)
}

pub fn run(args: &DesignArgs) -> Result<Report, CliError> {
    if args.actuation == Actuation::Hydraulic {
        if args.method == DesignMethod::Kavalieros2022 {
            return Err(CliError::input(
                "--actuation hydraulic goes with --method exoforge (the default) or support-swing",
            ));
        }
        return hydraulic::run(args);
    }
    if args.geometry.is_some() || args.pressure_mpa.is_some() {
        return Err(CliError::input(
            "--geometry and --pressure-MPa go with --actuation hydraulic",
        ));
    }
    if args.method == DesignMethod::Kavalieros2022 {
        if args.explain.is_some() || args.report.is_some() {
            return Err(CliError::input(
                "--explain and --report go with --method exoforge (the default)",
            ));
        }
        let d = execute(args)?;
        return paper::report(&d, config(args)?.paper.gear_ratio.unwrap_or(160.0));
    }
    if args.explain.is_some() && args.report.is_some() {
        return Err(CliError::input(
            "--explain prints one candidate's checks; --report writes the design's report: give one of them",
        ));
    }
    if [
        args.explain.is_some(),
        !args.compare.is_empty(),
        args.sensitivity,
    ]
    .iter()
    .filter(|x| **x)
    .count()
        > 1
    {
        return Err(CliError::input(
            "--explain, --compare and --sensitivity are separate views of a design: give one of them",
        ));
    }
    if !args.compare.is_empty() && args.report.is_some() {
        return Err(CliError::input(
            "--report writes the design's report (or, with --sensitivity, the sensitivity's); --compare prints a table: give one of them",
        ));
    }
    if args.explain.is_some() && !args.compare.is_empty() {
        return Err(CliError::input(
            "--explain prints one candidate's checks; --compare checks whole designs side by side: give one of them",
        ));
    }
    let d = execute(args)?;
    if let Some(part) = &args.explain {
        return explain(&d, part);
    }
    if args.sensitivity {
        let s = d.sensitivity(&config(args)?, args.config.as_deref())?;
        let mut report = sensitivity_report(&d, &s);
        if let Some(path) = &args.report {
            let html = html::sensitivity_html(&d, &s);
            report.files.push(Staged::text("--report", path, &html)?);
        }
        return Ok(report);
    }
    if !args.compare.is_empty() {
        let comparisons = args
            .compare
            .iter()
            .map(|spec| d.compare(spec))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(compare_report(&d, &comparisons));
    }
    let mut report = summary(&d);
    if let Some(path) = &args.report {
        let html = html::render(&d);
        report.files.push(Staged::text("--report", path, &html)?);
    }
    Ok(report)
}

fn summary(d: &DesignRun) -> Report {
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
    let mut r = Report::new(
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

/// Given designs beside the chosen one, per joint.
fn compare_report(d: &DesignRun, comparisons: &[Comparison]) -> Report {
    let columns = [
        "joint",
        "design",
        "passed",
        "mass_kg",
        "min_margin",
        "limiting_check",
        "peak_torque_Nm",
        "rms_torque_Nm",
        "failing_checks",
    ]
    .map(String::from)
    .to_vec();
    let mut r = Report::new(
        format!(
            "Designs compared with the chosen one: {} on {}",
            d.model.exo.name,
            d.model.prepared.motion.motion().name
        ),
        columns,
    );
    r.note("each compared design carries its own mass on the model (one pass: a fixed design's mass does not depend on the demand); every check against that demand");
    let finals = d.final_evaluations();
    for (k, j) in d.model.joints.iter().enumerate() {
        let req = &d.requirements[k].with_design;
        let chosen_failing = finals[k].map(|e| summary_failing(&e)).unwrap_or_default();
        r.push(vec![
            j.name.clone().into(),
            format!(
                "chosen: {}",
                d.outcome.design[k].map_or("none passes".into(), |c| d.parts.candidate_name(&c))
            )
            .into(),
            finals[k].map_or(Cell::Empty, |_| {
                Cell::from(yes_no(chosen_failing.is_empty()))
            }),
            finals[k].and_then(|e| e.mass_kg).into(),
            finals[k]
                .map(|e| e.min_margin())
                .filter(|m| m.is_finite())
                .into(),
            finals[k]
                .and_then(|e| e.limiting().map(|l| l.name.to_string()))
                .map_or(Cell::Empty, Cell::from),
            req.peak_torque_nm.into(),
            req.rms_torque_nm.into(),
            failing_text(&chosen_failing).into(),
        ]);
        for c in comparisons {
            let cj = &c.joints[k];
            r.push(vec![
                j.name.clone().into(),
                c.design.clone().into(),
                Cell::from(yes_no(cj.passed)),
                cj.mass_kg.into(),
                Some(cj.min_margin).filter(|m| m.is_finite()).into(),
                cj.limiting_check
                    .map_or(Cell::Empty, |l| Cell::from(l.to_string())),
                cj.peak_torque_nm.into(),
                cj.rms_torque_nm.into(),
                failing_text(&cj.failing).into(),
            ]);
        }
    }
    for c in comparisons {
        if !c.derived_figures.is_empty() {
            r.note(format!(
                "{}: derived figures: {}",
                c.design,
                c.derived_figures.join("; ")
            ));
        }
    }
    r.metadata.insert(
        "comparisons".into(),
        serde_json::to_value(comparisons).unwrap_or(Value::Null),
    );
    r
}

/// The chosen design across wearers and cadences.
fn sensitivity_report(d: &DesignRun, s: &Sensitivity) -> Report {
    let columns = [
        "variant",
        "stature_m",
        "mass_kg",
        "duration_ratio",
        "joint",
        "peak_torque_Nm",
        "peak_speed_radps",
        "passed",
        "min_margin",
        "binding_check",
        "failing_checks",
    ]
    .map(String::from)
    .to_vec();
    let mut r = Report::new(
        format!(
            "Sensitivity of the chosen design ({}): {} on {}",
            s.sex,
            d.model.exo.name,
            d.model.prepared.motion.motion().name
        ),
        columns,
    );
    for n in &s.notes {
        r.note(n.clone());
    }
    r.note("each variant: the chosen drives fixed, with their own mass on the model; the same checks as the design");
    for row in &s.rows {
        r.push(vec![
            row.variant.clone().into(),
            row.stature_m.into(),
            row.mass_kg.into(),
            row.duration_ratio.into(),
            row.joint.clone().into(),
            row.peak_torque_nm.into(),
            row.peak_speed_radps.into(),
            Cell::from(yes_no(row.passed)),
            Some(row.min_margin).filter(|m| m.is_finite()).into(),
            row.binding_check
                .map_or(Cell::Empty, |c| Cell::from(c.to_string())),
            failing_text(&row.failing).into(),
        ]);
    }
    r.metadata.insert(
        "sensitivity".into(),
        serde_json::to_value(s).unwrap_or(Value::Null),
    );
    r
}

/// A mass budget as "item m kg + item m kg …".
pub(crate) fn mass_items_text(items: &[MassItem]) -> String {
    items
        .iter()
        .map(|m| format!("{} {:.3} kg", m.item, m.mass_kg))
        .collect::<Vec<_>>()
        .join(" + ")
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn failing_text(f: &[FailingCheck]) -> String {
    f.iter()
        .map(|c| match (c.value, c.limit, c.margin) {
            (Some(v), Some(l), Some(m)) => {
                format!("{} {v:.4} vs {l:.4} {} (margin {m:.3})", c.check, c.unit)
            }
            _ => format!("{} ({})", c.check, c.status),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The practitioner's summary in lines: chosen parts and sources, alternatives, energy, battery,
/// mass budget, cost.
fn practitioner_notes(s: &PractitionerSummary) -> Vec<String> {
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

/// `--explain PART`.
fn explain(d: &DesignRun, part: &str) -> Result<Report, CliError> {
    let parts = &d.parts;
    let find_m = |k: &str| parts.motor_specs.iter().position(|m| m.key == k.trim());
    let find_g = |k: &str| parts.gearbox_specs.iter().position(|g| g.key == k.trim());
    enum Want {
        Pair(usize, Option<usize>),
        Motor(usize),
        Gearbox(usize),
    }
    let excluded = |k: &str| parts.excluded.iter().any(|x| x == k.trim());
    for k in part.split('+') {
        if excluded(k) {
            return Err(CliError::input(format!(
                "--explain: '{}' is left out of the design: its identity is uncertain (--allow-uncertain-identity to consider it) or, with --strict-data, a figure it needs is only derived",
                k.trim()
            )));
        }
    }
    let want = if let Some((a, b)) = part.split_once('+').filter(|_| find_m(part).is_none()) {
        let m = find_m(a).ok_or_else(|| {
            CliError::input(format!("--explain: no motor '{}' in the catalog", a.trim()))
        })?;
        let g = find_g(b).ok_or_else(|| {
            CliError::input(format!(
                "--explain: no gearbox '{}' in the catalog",
                b.trim()
            ))
        })?;
        Want::Pair(m, Some(g))
    } else if let Some(m) = find_m(part) {
        Want::Motor(m)
    } else if let Some(g) = find_g(part) {
        Want::Gearbox(g)
    } else {
        return Err(CliError::input(format!(
            "--explain '{part}': no such motor or gearbox in {} (see `exoforge catalog list`; a pair is 'MOTOR+GEARBOX')",
            parts.source
        )));
    };
    let columns = [
        "joint",
        "candidate",
        "check",
        "status",
        "value",
        "limit",
        "margin",
        "unit",
        "missing",
        "note",
    ]
    .map(String::from)
    .to_vec();
    let mut r = Report::new(format!("Every check of '{part}'"), columns);
    let it = &d.outcome.iterations[d.outcome.verified_in];
    let mut verdicts = Vec::new();
    for (k, j) in d.model.joints.iter().enumerate() {
        let sel = &it.selections[k];
        let p = &d.with_design[k];
        let pick = |pred: &dyn Fn(&Candidate) -> bool| -> Option<Candidate> {
            // Best ranked first, else the one with the largest margin.
            sel.ranked
                .iter()
                .map(|&i| sel.candidates[i])
                .find(|c| pred(c))
                .or_else(|| {
                    sel.candidates
                        .iter()
                        .filter(|c| pred(c))
                        .max_by(|a, b| a.min_margin.total_cmp(&b.min_margin))
                        .copied()
                })
        };
        let c = match want {
            Want::Pair(m, g) => sel
                .candidates
                .iter()
                .find(|c| c.motor == m && c.gearbox == g)
                .copied(),
            Want::Motor(m) => pick(&|c| c.motor == m),
            Want::Gearbox(g) => pick(&|c| c.gearbox == Some(g)),
        };
        let Some(c) = c else {
            return Err(CliError::input(format!(
                "--explain '{part}': this part is never a candidate (a geared actuator goes without a gearbox)"
            )));
        };
        let e = parts.evaluation(p, &c, &d.settings);
        let name = parts.candidate_name(&c);
        for ch in &e.checks {
            r.push(vec![
                j.name.clone().into(),
                name.clone().into(),
                ch.name.into(),
                status_name(ch.status).into(),
                ch.value.filter(|v| v.is_finite()).into(),
                ch.limit.into(),
                ch.margin.filter(|v| v.is_finite()).into(),
                ch.unit.into(),
                ch.missing.into(),
                ch.note.into(),
            ]);
        }
        let failed: Vec<&str> = e.failed().map(|c| c.name).collect();
        verdicts.push(json!({"joint": j.name, "candidate": name, "passed": e.passed(), "failed": failed, "checks": checks_json(&e)}));
        r.note(format!(
            "{}: {name}: {}",
            j.name,
            if failed.is_empty() {
                "passes every check".to_string()
            } else {
                format!("REJECTED by {}", failed.join(", "))
            }
        ));
    }
    r.note("the demand is the final design's (its actuators on the model); margins are fractions of the limit left (temperatures: of the allowed rise)");
    r.metadata.insert("explain".into(), Value::Array(verdicts));
    Ok(r)
}
