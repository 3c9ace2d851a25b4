//! `exoforge`: body-segment parameters, inverse dynamics of URDF models, and joint torques of a
//! person with an exoskeleton over a motion. Every command takes `--format table|json|csv` and
//! `--out FILE`; exit code 0 on success, 2 on bad input, 1 on an internal error.

#![forbid(unsafe_code)]

mod catalog;
mod commands;
mod control;
mod design;
mod error;
mod hydraulic;
mod motion;
mod person;
mod population;
mod report;
mod serve;

use clap::{Parser, Subcommand};
use error::CliError;
use report::{commit_all, output_target, Format, Staged};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "exoforge",
    version,
    about = "Design the actuation of wearable exoskeletons"
)]
struct Cli {
    /// Output format.
    #[arg(long, value_enum, default_value = "table", global = true)]
    format: Format,
    /// Write the output to this file (atomically) instead of stdout.
    #[arg(long, global = true)]
    out: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The main job: motor and gearbox for each joint from a person, an exoskeleton and a motion.
    Design(design::DesignArgs),
    /// Body-segment parameters of a person (lengths, masses, centres of mass, inertias).
    Subject(commands::SubjectArgs),
    /// Inverse dynamics, gravity torques or mass matrix of a URDF model over a states CSV.
    InverseDynamics(commands::InverseDynamicsArgs),
    /// Hip, knee and ankle torques of a person (with an exoskeleton) over a motion.
    Torques(commands::TorquesArgs),
    /// Bundled and imported motions: list, show.
    Motion(motion::MotionArgs),
    /// The actuator catalog (SQLite): list, show, add, edit, remove, import, export, reset.
    Catalog(catalog::CatalogArgs),
    /// Control simulation of an actuated exoskeleton: simulate, bandwidth, fit.
    Control(control::ControlArgs),
    /// Hydraulic cylinders over the gait cycle: geometry, stroke, velocity, pressure, flow, sizing.
    Hydraulic(hydraulic::HydraulicArgs),
    /// Populations: requirements over many people, group statistics, coverage of an actuator set.
    Population(population::PopulationArgs),
    /// The local web studio over the study library (http://127.0.0.1:8750/).
    Serve(serve::ServeArgs),
}

fn run(cli: &Cli) -> Result<(), CliError> {
    // Checked before the command runs: a command that changes the catalog (or writes an
    // export) must not do so and then fail on an unwritable --out.
    if let Some(path) = &cli.out {
        output_target("--out", path)?;
    }
    let mut report = match &cli.command {
        Command::Design(a) => design::run(a)?,
        Command::Subject(a) => commands::subject(a)?,
        Command::InverseDynamics(a) => commands::inverse_dynamics(a)?,
        Command::Torques(a) => commands::torques(a)?,
        Command::Motion(a) => motion::run(a)?,
        Command::Catalog(a) => catalog::run(a)?,
        Command::Control(a) => control::run(a)?,
        Command::Hydraulic(a) => hydraulic::run(a)?,
        Command::Population(a) => population::run(a)?,
        Command::Serve(a) => serve::run(a)?,
    };
    let text = report.render(cli.format);
    if cli.format == Format::Csv {
        for note in &report.notes {
            eprintln!("# {note}");
        }
    }
    // Every file is written in full before any is put in place: a failure leaves none.
    let mut staged = std::mem::take(&mut report.files);
    if let Some(path) = &cli.out {
        let target = output_target("--out", path)?;
        if let Some(other) = staged.iter().find(|s| s.target == target) {
            return Err(CliError::input(format!(
                "--out {} and {} {} name the same file; allowed: a different file for each output",
                path.display(),
                other.flag,
                other.target.display()
            )));
        }
        staged.push(Staged::text("--out", path, &text)?);
    }
    commit_all(staged)?;
    if cli.out.is_some() {
        return Ok(());
    }
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    // A closed pipe (e.g. `| head`) is not an error of ours.
    match stdout.write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::internal(format!("writing to stdout: {e}")))
        }
        _ => Ok(()),
    }
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(&cli) {
        eprintln!("{e}");
        std::process::exit(e.exit_code());
    }
}
