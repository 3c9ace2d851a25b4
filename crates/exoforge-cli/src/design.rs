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
use exoforge_present::tables::design as tables;
pub(crate) use exoforge_present::tables::design::mass_items_text;
use exoforge_study::catalog::CatalogChoice;
use exoforge_study::catalog_db::DataPolicy;
use exoforge_study::core::sizing::{Candidate, CheckStatus, RankBy};
use exoforge_study::design::compare::Comparison;
use exoforge_study::design::json::checks_json;
use exoforge_study::design::sensitivity::Sensitivity;
use exoforge_study::design::summary::{failing as summary_failing, FailingCheck};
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
    let mut report: Report = tables::summary(&d).into();
    if let Some(path) = &args.report {
        let html = html::render(&d);
        report.files.push(Staged::text("--report", path, &html)?);
    }
    Ok(report)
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
