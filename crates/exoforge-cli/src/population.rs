//! `exoforge population`: requirements over many people (sampled or from a file), group
//! statistics in the layout of kavalieros2022 Tables 8–9, and the coverage of an actuator set.
//!
//! Torques: by default Winter's trial with its measured ground reaction scaled to each subject
//! (forces by body mass, positions by leg length); a motion without GRF uses the support/swing
//! model.
//!
//! `--shard I/N --part FILE` runs one contiguous share of the subjects and writes its mergeable
//! statistics; `exoforge population merge PARTS…` prints the statistics of the whole.

use crate::error::CliError;
use crate::report::{Report, Staged};
use clap::{Args, Subcommand, ValueEnum};
use exoforge_present::tables::population as tables;
use exoforge_study::core::anthropometry::{BspModel, Sex};
use exoforge_study::core::gait::phases::DynamicsMode;
use exoforge_study::core::population::coverage::Capability;
use exoforge_study::core::population::sample::Sampling;
use exoforge_study::core::population::stats::{Accumulator, GroupStats};
use exoforge_study::core::population::{metrics, SubjectResult, METRIC_NAMES};
use exoforge_study::population::{
    merge_files, run_population, PopulationPart, PopulationSetup, RowWriter, SexChoice, Shard,
    SubjectRequest, BATCH,
};
use exoforge_study::{ExoSpec, MotionSpec, Study, StudyError, StudyOptions};
use serde_json::{json, Value};
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SexArg {
    Both,
    Male,
    Female,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SourceArg {
    /// NHANES 2017–Mar 2020 adults (male and female).
    Nhanes,
    /// ANSUR II 2012 public female file (female only).
    Ansur,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SamplingArg {
    /// Correlated normal stature and log-normal mass fitted to the data.
    Lognormal,
    /// Data rows drawn with replacement.
    Empirical,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    Static,
    Dynamic,
}

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct PopulationArgs {
    #[command(subcommand)]
    pub command: Option<PopulationCommand>,
    /// Write a self-contained HTML report with histograms (SVG) of the joint requirements per group.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Subjects file (CSV: sex, stature_m, body_mass_kg; optional thigh_length_m,
    /// shank_length_m, foot_length_m, and any other columns for --group-by).
    #[arg(long, conflicts_with = "sample")]
    pub subjects: Option<PathBuf>,
    /// Sample N subjects from the population model.
    #[arg(long)]
    pub sample: Option<u64>,
    /// Seed of the sampling (subject i uses its own stream from (seed, i)).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, value_enum, default_value = "both")]
    pub sex: SexArg,
    /// Share of men when sampling both sexes.
    #[arg(long = "male-share", default_value_t = 0.5)]
    pub male_share: f64,
    /// Data the sampled population is fitted to (ANSUR II: women only; men then from NHANES).
    #[arg(long, value_enum, default_value = "nhanes")]
    pub source: SourceArg,
    #[arg(long, value_enum, default_value = "lognormal")]
    pub sampling: SamplingArg,
    /// Group statistics by this column of the subjects file (default: sex).
    #[arg(long = "group-by")]
    pub group_by: Option<String>,
    /// Skip invalid rows of the subjects file (and report how many) instead of refusing the file.
    #[arg(long = "skip-invalid")]
    pub skip_invalid: bool,
    /// A motion (bundled name or file; `exoforge motion list`). With measured ground reactions
    /// and a trial subject (winter-walking) they are scaled to each subject; otherwise the
    /// support/swing model.
    #[arg(long, default_value = "winter-walking")]
    pub motion: String,
    /// Cycle duration (s) for cycle-normalised motions.
    #[arg(long = "cycle-duration-s")]
    pub cycle_duration_s: Option<f64>,
    /// Toe off (% of the cycle) when the motion has no events (winter-walking-angles: its own).
    #[arg(long = "toe-off-pct")]
    pub toe_off_pct: Option<f64>,
    #[arg(long, value_enum, default_value = "dynamic")]
    pub mode: ModeArg,
    /// Exoskeleton description (TOML) worn by every subject.
    #[arg(long)]
    pub exo: Option<PathBuf>,
    /// Body-segment parameters: de-leva or dempster.
    #[arg(long, default_value = "de-leva")]
    pub bsp: String,
    /// Actuator set: JSON with, per joint (hip, knee, ankle), peak_torque_Nm, rms_torque_Nm,
    /// peak_speed_radps, peak_power_W (a missing key = not checked); or a `design --format json`
    /// result (its per-joint requirements ÷ assistance fraction are taken as the capability).
    #[arg(long)]
    pub actuators: Option<PathBuf>,
    /// Actuator set sized exactly for one person, SEX,STATURE_M,MASS_KG (e.g. male,1.738,85 —
    /// the NHANES 50th-percentile man), for coverage comparisons.
    #[arg(long = "actuators-for", value_name = "SEX,STATURE_M,MASS_KG")]
    pub actuators_for: Option<String>,
    /// Target share for the covering requirement (0 < share < 1).
    #[arg(long, default_value_t = 0.95)]
    pub coverage: f64,
    /// Stream one row per subject to this file (.csv, or .jsonl for JSON lines).
    #[arg(long)]
    pub stream: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar on stderr.
    #[arg(long = "no-progress")]
    pub no_progress: bool,
    /// Evaluate only shard I of N (contiguous subject indices, the same seeds as one run);
    /// write its statistics with --part and merge the parts with `population merge`.
    #[arg(long, value_name = "I/N", requires = "part")]
    pub shard: Option<String>,
    /// Write the run's mergeable statistics (JSON part file) here.
    #[arg(long, value_name = "FILE.json")]
    pub part: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum PopulationCommand {
    /// Merge the part files of every shard of one study (`--shard I/N --part FILE`) into the
    /// statistics of the whole population.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The part files, one per shard, in any order.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// Target share for the covering requirement (0 < share < 1).
    #[arg(long, default_value_t = 0.95)]
    pub coverage: f64,
    /// Write a self-contained HTML report with histograms of the joint requirements per group.
    #[arg(long)]
    pub report: Option<PathBuf>,
}

fn setup(args: &PopulationArgs) -> Result<PopulationSetup, CliError> {
    let study = Study {
        motion: MotionSpec {
            cycle_duration_s: args.cycle_duration_s,
            toe_off_pct: args.toe_off_pct,
            ..MotionSpec::named(args.motion.clone())
        },
        exoskeleton: args.exo.clone().map_or(ExoSpec::None, ExoSpec::File),
        options: StudyOptions {
            mode: match args.mode {
                ModeArg::Static => DynamicsMode::Static,
                ModeArg::Dynamic => DynamicsMode::Dynamic,
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let model: BspModel = args
        .bsp
        .parse()
        .map_err(|e| CliError::input(format!("--bsp: {e}")))?;
    Ok(PopulationSetup::new(&study, model)?)
}

/// The subjects the arguments name.
fn subjects(args: &PopulationArgs) -> SubjectRequest<'_> {
    SubjectRequest {
        subjects: args.subjects.as_deref(),
        group_by: args.group_by.as_deref(),
        skip_invalid: args.skip_invalid,
        sample: args.sample,
        seed: args.seed,
        sexes: match args.sex {
            SexArg::Both => SexChoice::Both,
            SexArg::Male => SexChoice::Male,
            SexArg::Female => SexChoice::Female,
        },
        ansur_women: args.source == SourceArg::Ansur,
        male_share: args.male_share,
        sampling: match args.sampling {
            SamplingArg::Lognormal => Sampling::LogNormal,
            SamplingArg::Empirical => Sampling::Empirical,
        },
    }
}

fn parse_sex(s: &str) -> Result<Sex, CliError> {
    match s.trim().to_ascii_lowercase().as_str() {
        "male" | "m" => Ok(Sex::Male),
        "female" | "f" => Ok(Sex::Female),
        other => Err(CliError::input(format!(
            "sex '{other}'; allowed: male, female"
        ))),
    }
}

/// The actuator set, if one is given: `--actuators FILE` (JSON) or `--actuators-for
/// SEX,STATURE_M,MASS_KG`.
fn capability(
    args: &PopulationArgs,
    setup: &PopulationSetup,
) -> Result<Option<Capability>, CliError> {
    let given = match &args.actuators {
        None => None,
        Some(path) => {
            let text = exoforge_study::io::input::read_text(path)
                .map_err(|e| CliError::input(format!("--actuators {e}")))?;
            let v: Value = serde_json::from_str(&text)
                .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
            Some(
                exoforge_study::population::capability_from_json(&v)
                    .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?,
            )
        }
    };
    let for_person = match &args.actuators_for {
        None => None,
        Some(text) => {
            let parts: Vec<&str> = text.split(',').collect();
            let [sex, h, m] = parts[..] else {
                return Err(CliError::input(format!(
                    "--actuators-for '{text}': expected SEX,STATURE_M,MASS_KG"
                )));
            };
            let num = |v: &str| {
                v.trim().parse::<f64>().map_err(|_| {
                    CliError::input(format!("--actuators-for '{text}': '{v}' is not a number"))
                })
            };
            Some((parse_sex(sex)?, num(h)?, num(m)?))
        }
    };
    let from = args
        .actuators
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    Ok(exoforge_study::population::capability(
        setup,
        given.map(|c| (c, from.as_str())),
        for_person,
    )?)
}

/// The per-subject rows, written to a staged file (renamed into place when the run succeeds):
/// CSV, or JSON lines for `.jsonl`/`.ndjson`. Rows are formatted on the worker threads.
struct Stream {
    jsonl: bool,
    file: std::io::BufWriter<std::fs::File>,
    staged: Staged,
}

fn stream_columns() -> Vec<String> {
    let mut c = vec!["subject".to_string(), "sex".into(), "group".into()];
    c.extend(METRIC_NAMES.iter().map(|s| s.to_string()));
    c
}

impl Stream {
    fn open(path: &Path) -> Result<Self, CliError> {
        let staged = Staged::new("--stream", path)?;
        let mut file = std::io::BufWriter::new(staged.file()?);
        let jsonl = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("jsonl") || e.eq_ignore_ascii_case("ndjson"));
        if !jsonl {
            let mut header = csv::Writer::from_writer(Vec::new());
            header.write_record(stream_columns()).map_err(io_err)?;
            file.write_all(&header.into_inner().map_err(io_err)?)
                .map_err(io_err)?;
        }
        Ok(Stream {
            jsonl,
            file,
            staged,
        })
    }

    /// Flushes the rows; the staged file is put in place with the command's other outputs.
    fn finish(mut self) -> Result<Staged, CliError> {
        self.file.flush().map_err(io_err)?;
        Ok(self.staged)
    }
}

impl RowWriter for Stream {
    fn format(&self, results: &[SubjectResult], out: &mut Vec<u8>) {
        // Writing into a Vec cannot fail.
        if self.jsonl {
            for r in results {
                let m = metrics(r);
                out.extend_from_slice(b"{\"subject\":");
                let _ = write!(out, "{}", r.subject.id);
                for (key, text) in [
                    ("sex", r.subject.sex.name()),
                    ("group", r.subject.group_name()),
                ] {
                    let _ = write!(out, ",\"{key}\":");
                    let _ = serde_json::to_writer(&mut *out, text);
                }
                for (k, x) in METRIC_NAMES.iter().zip(m) {
                    let _ = write!(out, ",\"{k}\":");
                    let _ = serde_json::to_writer(&mut *out, &x);
                }
                out.extend_from_slice(b"}\n");
            }
        } else {
            let mut w = csv::Writer::from_writer(out);
            let mut field = String::new();
            for r in results {
                let m = metrics(r);
                let mut cell = |w: &mut csv::Writer<&mut Vec<u8>>, v: &dyn std::fmt::Display| {
                    field.clear();
                    let _ = std::fmt::Write::write_fmt(&mut field, format_args!("{v}"));
                    let _ = w.write_field(&field);
                };
                cell(&mut w, &r.subject.id);
                cell(&mut w, &r.subject.sex.name());
                cell(&mut w, &r.subject.group_name());
                for x in m {
                    cell(&mut w, &x);
                }
                let _ = w.write_record(None::<&[u8]>);
            }
            let _ = w.flush();
        }
    }

    fn write(&mut self, rows: &[u8]) -> Result<(), StudyError> {
        self.file
            .write_all(rows)
            .map_err(|e| StudyError::input(format!("--stream: {e}")))
    }
}

fn io_err(e: impl std::fmt::Display) -> CliError {
    CliError::input(format!("--stream: {e}"))
}

pub fn run(args: &PopulationArgs) -> Result<Report, CliError> {
    if let Some(PopulationCommand::Merge(m)) = &args.command {
        return run_merge(m);
    }
    check_coverage(args.coverage)?;
    let shard = match &args.shard {
        Some(text) => text.parse::<Shard>()?,
        None => Shard::WHOLE,
    };
    let started = std::time::Instant::now();
    let setup = setup(args)?;
    let mut notes = setup.notes.clone();
    let source = subjects(args).source(&mut notes)?;
    let cap = capability(args, &setup)?;
    let mut stream = args.stream.as_deref().map(Stream::open).transpose()?;
    let in_shard = {
        let r = shard.range(source.len());
        r.end - r.start
    };
    let show = !args.no_progress && in_shard >= 2 * BATCH;
    let run = run_population(
        &setup,
        &source,
        cap,
        shard,
        args.threads,
        stream.as_mut().map(|s| s as &mut dyn RowWriter),
        &mut |end, total| {
            if show {
                let done = end as f64 / total as f64;
                let bar = (done * 40.0).round() as usize;
                eprint!(
                    "\rpopulation [{}{}] {end}/{total} ({:.0} %, {:.1} s)",
                    "#".repeat(bar),
                    " ".repeat(40 - bar),
                    100.0 * done,
                    started.elapsed().as_secs_f64()
                );
            }
        },
    )?;
    if show {
        eprintln!();
    }
    let mut part = run.part;
    part.notes = notes;
    let elapsed = started.elapsed().as_secs_f64();
    let mut report = Report::from(tables::statistics(&part, args.coverage));
    if let Some(s) = stream {
        report.files.push(s.finish()?);
    }
    let r = part.subjects;
    report.note(format!(
        "{} subjects in {elapsed:.2} s on {} thread(s)",
        r.end - r.start,
        run.threads,
    ));
    if shard != Shard::WHOLE {
        report.note(format!(
            "shard {shard}: subjects {}–{} of {} (0-based indices; the statistics above are this shard's only — merge every shard's --part with `exoforge population merge`)",
            r.start,
            r.end.saturating_sub(1),
            r.total
        ));
    }
    if let Some(path) = &args.stream {
        report.note(format!("per-subject rows streamed to {}", path.display()));
    }
    if let Some(path) = &args.part {
        report
            .files
            .push(Staged::text("--part", path, &part.to_json())?);
        report.note(format!(
            "mergeable statistics written to {}",
            path.display()
        ));
    }
    report.metadata.insert("run_time_s".into(), json!(elapsed));
    if let Some(path) = &args.report {
        let html = html_report(&part, &report);
        report.files.push(Staged::text("--report", path, &html)?);
    }
    Ok(report)
}

fn check_coverage(coverage: f64) -> Result<(), CliError> {
    if coverage > 0.0 && coverage < 1.0 {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "--coverage {coverage}; allowed: 0 < share < 1"
        )))
    }
}

/// `exoforge population merge PARTS…`.
fn run_merge(args: &MergeArgs) -> Result<Report, CliError> {
    check_coverage(args.coverage)?;
    let paths: Vec<&Path> = args.parts.iter().map(PathBuf::as_path).collect();
    let part = merge_files(&paths)?;
    let mut report = Report::from(tables::statistics(&part, args.coverage));
    report.note(format!(
        "merged {} part(s) of {} subjects (study fingerprint {})",
        paths.len(),
        part.subjects.total,
        part.fingerprint
    ));
    if let Some(path) = &args.report {
        let html = html_report(&part, &report);
        report.files.push(Staged::text("--report", path, &html)?);
    }
    Ok(report)
}

/// Metrics shown as histograms in the HTML report.
const HISTOGRAM_METRICS: [&str; 6] = [
    "hip_peak_torque_Nm",
    "knee_peak_torque_Nm",
    "ankle_peak_torque_Nm",
    "hip_peak_power_W",
    "knee_peak_power_W",
    "ankle_peak_power_W",
];

/// An equal-mass histogram of one metric as inline SVG: 20 bins between the 1st and 99th
/// percentiles, each of mass 4.9 %, drawn with height = density (mass / width), so the area of a
/// bar is its share of the group; the 5th, 50th and 95th percentiles are marked.
fn histogram_svg(acc: &Accumulator, title: &str) -> String {
    let ps: Vec<f64> = (0..=20).map(|k| 0.01 + 0.98 * k as f64 / 20.0).collect();
    let q = acc.percentiles(&ps);
    let quantiles: [f64; 21] = std::array::from_fn(|k| q[k]);
    let marks = [0.05, 0.5, 0.95].map(|p| acc.percentile(p));
    exoforge_present::plot::histogram(
        title,
        &quantiles,
        &[("P5", marks[0]), ("P50", marks[1]), ("P95", marks[2])],
    )
}

use exoforge_present::escape;

/// The population section: the statistics table and one row of histograms per group.
fn html_report(part: &PopulationPart, report: &Report) -> String {
    let (groups, all) = (&part.stats.groups, &part.stats.all);
    let mut body = format!("<h1>{}</h1><ul>", escape(&report.title));
    for n in &report.notes {
        body += &format!("<li>{}</li>", escape(n));
    }
    body += "</ul><h2>Histograms of the joint requirements</h2>";
    let named: Vec<(&str, &GroupStats)> = groups
        .iter()
        .map(|(k, g)| (k.as_str(), g))
        .chain([("all", all)])
        .collect();
    for (name, g) in named {
        if g.count() == 0 {
            continue;
        }
        body += &format!(
            "<h3>{} ({} subjects)</h3><div class=\"row\">",
            escape(name),
            g.count()
        );
        for metric in HISTOGRAM_METRICS {
            if let Some(k) = METRIC_NAMES.iter().position(|m| *m == metric) {
                body += &histogram_svg(&g.metrics[k], metric);
            }
        }
        body += "</div>";
    }
    body += "<h2>Statistics</h2>";
    body += &report.html_table(|_| true);
    exoforge_present::page("Exoforge population", &body)
}
