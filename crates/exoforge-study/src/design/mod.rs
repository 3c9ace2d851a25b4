//! The main job: for each actuated joint of a person wearing an exoskeleton over a stride, the
//! requirement, every motor × gearbox of the catalog checked at every sample, the continuous
//! gear-ratio study, and the mass-feedback loop (the chosen actuators on the model, torques
//! recomputed, until the choice is stable). docs/design.md.

pub mod compare;
pub mod hydraulic_summary;
pub mod json;
mod model;
pub mod paper;
mod parts;
pub mod sensitivity;
pub mod summary;

pub use model::{DesignJoint, DesignModel, Torques, DEFAULT_HOLD_DEG, DEFAULT_HOLD_SUPPORT_SHARE};
pub use parts::{gearbox_spec, load_parts, motor_spec, Parts};

use crate::catalog::CatalogChoice;
use crate::error::StudyError;
use crate::exoskeleton::ExoSpec;
use crate::motion::{MotionSpec, DEFAULT_CUTOFF_HZ};
use crate::person::{BspChoice, PersonFlags, PersonSpec};
use crate::study::{Study, StudyOptions, TorqueMethod};
use exoforge_catalog::DataPolicy;
use exoforge_core::anthropometry::{
    BspModel, Sex, MAX_BODY_MASS_KG, MAX_STATURE_M, MIN_BODY_MASS_KG, MIN_STATURE_M,
};
use exoforge_core::motion::Side;
use exoforge_core::number::compact;
use exoforge_core::sizing::checks::{envelope_at, operating_points};
use exoforge_core::sizing::{
    mass_feedback, ratio_study, Candidate, Evaluation, JointProfile, LoopOutcome, MotorDemand,
    RankBy, RatioStudy, RatioStudyOptions, Requirements, Settings,
};
use exoforge_io::design_toml::DesignFile;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// Default number of candidates listed per joint.
pub const DEFAULT_TOP_K: usize = 5;

/// `p` relative to the folder of the design file at `base`.
fn relative(base: Option<&Path>, p: &Path) -> std::path::PathBuf {
    match base.and_then(Path::parent) {
        Some(dir) if p.is_relative() => dir.join(p),
        _ => p.to_path_buf(),
    }
}

/// The study a design file describes (paths relative to the file): its motion (default
/// Winter's trial), person (default the trial's subject), exoskeleton (default the bundled
/// example).
pub fn study_from_file(cfg: &DesignFile, path: Option<&Path>) -> Result<Study, StudyError> {
    let prefix = cfg.prefix();
    let name = cfg
        .motion
        .clone()
        .unwrap_or_else(|| "winter-walking".into());
    let name_or_path = if Path::new(&name).extension().is_some() {
        relative(path, Path::new(&name)).display().to_string()
    } else {
        name
    };
    let side = match cfg.side.as_deref().unwrap_or("right") {
        "right" => Side::Right,
        "left" => Side::Left,
        other => {
            return Err(StudyError::input(format!(
                "{prefix}side = '{other}'; allowed: right, left"
            )))
        }
    };
    let method = match cfg.torque_method.as_deref().unwrap_or("exoforge") {
        "exoforge" => TorqueMethod::Exoforge,
        "support-swing" => TorqueMethod::SupportSwing,
        other => {
            return Err(StudyError::input(format!(
                "{prefix}torque_method = '{other}'; allowed: exoforge, support-swing"
            )))
        }
    };
    let motion = MotionSpec {
        cycle_duration_s: cfg.cycle_duration_s,
        side,
        cutoff_hz: cfg.cutoff_hz.unwrap_or(DEFAULT_CUTOFF_HZ),
        ..MotionSpec::named(name_or_path)
    };
    if let Some(p) = &cfg.person {
        // The ranges of what the file gives, named with the file and its keys (the study's own
        // check runs later, without them).
        for (key, value, min, max, unit) in [
            ("stature_m", p.stature_m, MIN_STATURE_M, MAX_STATURE_M, "m"),
            (
                "mass_kg",
                p.mass_kg,
                MIN_BODY_MASS_KG,
                MAX_BODY_MASS_KG,
                "kg",
            ),
        ] {
            if let Some(v) = value.filter(|v| !(v.is_finite() && *v > min && *v <= max)) {
                return Err(StudyError::input(format!(
                    "{prefix}[person] {key} = {} is out of range: allowed ({min}, {max}] {unit}, finite",
                    compact(v)
                )));
            }
        }
    }
    let person = match &cfg.person {
        None => PersonSpec::default(),
        Some(p) => PersonSpec {
            sex: p
                .sex
                .as_deref()
                .map(|s| s.parse::<Sex>())
                .transpose()
                .map_err(|e| StudyError::input(format!("{prefix}[person] sex: {e}")))?,
            stature_m: p.stature_m,
            body_mass_kg: p.mass_kg,
            bsp: match p.bsp.as_deref() {
                None => BspChoice::default(),
                Some(b) => BspChoice::Bundled(
                    b.parse::<BspModel>()
                        .map_err(|e| StudyError::input(format!("{prefix}[person] bsp: {e}")))?,
                ),
            },
            ..Default::default()
        },
    };
    let exoskeleton = match &cfg.exoskeleton {
        Some(p) => ExoSpec::File(relative(path, p)),
        None => ExoSpec::Example,
    };
    Ok(Study {
        person,
        exoskeleton,
        motion,
        person_flags: Some(PersonFlags::CONFIG),
        options: StudyOptions {
            method,
            ..Default::default()
        },
    })
}

/// The catalog a design file names (relative to the file), unless the front end chose one.
pub fn catalog_from_file(
    cfg: &DesignFile,
    path: Option<&Path>,
    chosen: CatalogChoice,
) -> CatalogChoice {
    match (chosen, &cfg.catalog) {
        (CatalogChoice::User, Some(p)) => CatalogChoice::Path(relative(path, p)),
        (c, _) => c,
    }
}

/// How a design run ranks and reports.
#[derive(Clone, Copy, Debug)]
pub struct DesignOptions {
    /// How passing candidates are ranked (`[selection] rank_by`; default lightest first).
    pub rank_by: RankBy,
    /// Battery and regeneration figures of the practitioner's summary.
    pub energy: summary::EnergyOptions,
    /// Candidates listed per joint (1–1000; default [`DEFAULT_TOP_K`]).
    pub top_k: usize,
    /// Most mass-feedback iterations (`[selection] max_iterations`, 1–100; default 10).
    pub max_iterations: usize,
    /// The continuous gear-ratio scan (`[ratio_study]`; default N = 1 to 400, 120 points).
    pub ratio_study: RatioStudyOptions,
}

impl DesignOptions {
    /// From the design file, with a front end's overrides.
    pub fn from_file(
        cfg: &DesignFile,
        rank_by: Option<RankBy>,
        top_k: Option<usize>,
    ) -> Result<Self, StudyError> {
        let prefix = cfg.prefix();
        let max_iterations = cfg.selection.max_iterations.unwrap_or(10);
        if !(1..=100).contains(&max_iterations) {
            return Err(StudyError::input(format!(
                "{prefix}[selection] max_iterations = {max_iterations}; allowed: 1 to 100"
            )));
        }
        let top_k = top_k.or(cfg.selection.top_k).unwrap_or(DEFAULT_TOP_K);
        if !(1..=1000).contains(&top_k) {
            return Err(StudyError::input(format!(
                "{prefix}top_k = {top_k}; allowed: 1 to 1000"
            )));
        }
        let ro = RatioStudyOptions {
            min_ratio: cfg.ratio_study.min_ratio.unwrap_or(1.0),
            max_ratio: cfg.ratio_study.max_ratio.unwrap_or(400.0),
            points: cfg.ratio_study.points.unwrap_or(120),
        };
        if !(ro.min_ratio >= 1.0
            && ro.max_ratio > ro.min_ratio
            && ro.max_ratio <= 1e4
            && (2..=10_000).contains(&ro.points))
        {
            return Err(StudyError::input(format!(
                "{prefix}[ratio_study] min_ratio = {}, max_ratio = {}, points = {}; allowed: 1 ≤ min < max ≤ 10000, 2 to 10000 points",
                ro.min_ratio, ro.max_ratio, ro.points
            )));
        }
        Ok(DesignOptions {
            rank_by: rank_by.or(cfg.selection.rank_by).unwrap_or_default(),
            energy: summary::EnergyOptions::from_file(cfg)?,
            top_k,
            max_iterations,
            ratio_study: ro,
        })
    }
}

/// One joint's requirements (peaks, RMS, work, …) of the three demands of a design run.
#[derive(Clone, Debug, PartialEq)]
pub struct DemandRequirements {
    /// With no exoskeleton ([`DesignRun::bare`]).
    pub bare: Requirements,
    /// With the exoskeleton, no actuators ([`DesignRun::without_actuators`]).
    pub without_actuators: Requirements,
    /// With the final design on the model ([`DesignRun::with_design`]).
    pub with_design: Requirements,
}

/// Everything a design run produced.
pub struct DesignRun {
    /// The design joints, holding posture and exoskeleton on the prepared study.
    pub model: DesignModel,
    /// The catalog's parts the design chose from.
    pub parts: Parts,
    /// The drive-wide settings of the checks (supply voltage, driver current limit, …).
    pub settings: Settings,
    /// The mass-feedback loop: its iterations, final design per joint and whether it verified.
    pub outcome: LoopOutcome,
    /// Demand per design joint with no exoskeleton.
    pub bare: Vec<JointProfile>,
    /// Demand with the exoskeleton but no actuators at the design joints (iteration 0).
    pub without_actuators: Vec<JointProfile>,
    /// Demand with the final design on the model (iteration `outcome.verified_in`).
    pub with_design: Vec<JointProfile>,
    /// Per joint, the requirements of the three demands, computed once for every front end.
    pub requirements: Vec<DemandRequirements>,
    /// Per joint, per motor that needs a gearbox.
    pub ratio_studies: Vec<Vec<RatioStudy>>,
    /// The options the run was made with.
    pub options: DesignOptions,
    /// Wall-clock time of the run (s).
    pub elapsed_s: f64,
}

impl DesignRun {
    /// The final checks of each joint's design against the demand that carries it.
    pub fn final_evaluations(&self) -> Vec<Option<Evaluation>> {
        self.outcome
            .design
            .iter()
            .zip(&self.with_design)
            .map(|(c, p)| c.map(|c| self.parts.evaluation(p, &c, &self.settings)))
            .collect()
    }

    /// The candidate's name.
    pub fn candidate_name(&self, c: &Candidate) -> String {
        self.parts.candidate_name(c)
    }

    /// Each stride sample's fraction of the gait cycle (0–1).
    pub fn cycle_fractions(&self) -> Vec<f64> {
        self.model.prepared.cycle_fractions()
    }

    /// The chosen drive's motor operating points (ω_m, τ_m) over the stride at design joint
    /// `k`, and the motor's torque–speed envelope at the supply voltage (stall torque, no-load
    /// speed); `None` when nothing was chosen there.
    pub fn operating_points(&self, k: usize) -> Option<OperatingPoints> {
        let c = self.outcome.design.get(k).copied().flatten()?;
        let e = self
            .parts
            .evaluation(&self.with_design[k], &c, &self.settings);
        let motor = &self.parts.motor_specs[c.motor];
        let j_gear = c
            .gearbox
            .and_then(|g| self.parts.gearbox_specs[g].input_inertia_kgm2)
            .unwrap_or(0.0);
        let j_total = motor.rotor_inertia_kgm2.unwrap_or(0.0) + j_gear;
        Some(OperatingPoints {
            candidate: self.parts.candidate_name(&c),
            points: operating_points(&self.with_design[k], e.ratio, e.efficiency, j_total),
            envelope: envelope_at(motor, self.settings.supply_voltage_v),
            continuous_torque_nm: motor.continuous_torque_nm,
        })
    }
}

/// Ranking by price compares prices: refused unless every priced part is in one currency.
fn check_price_ranking(rank_by: RankBy, parts: &Parts) -> Result<(), StudyError> {
    if rank_by != RankBy::Price {
        return Ok(());
    }
    let currencies =
        exoforge_core::sizing::price_currencies(&parts.motor_specs, &parts.gearbox_specs);
    if currencies.len() <= 1 {
        return Ok(());
    }
    let listed: Vec<String> = currencies
        .iter()
        .map(|(c, n)| {
            let parts = if *n == 1 { "part" } else { "parts" };
            format!("{} ({n} {parts})", c.as_deref().unwrap_or("no currency"))
        })
        .collect();
    let (last, rest) = listed.split_last().expect("two or more currencies");
    Err(StudyError::input(format!(
        "ranking by price (rank_by = \"price\"): {}: the catalog's prices are in {} and {last}, which cannot be compared; give every price in one currency (`catalog edit PART --set price=… --set currency=…`), or rank by mass or margin",
        parts.source,
        rest.join(", ")
    )))
}

/// A chosen motor's operating points for plots.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoints {
    /// The chosen design's name, `MOTOR + GEARBOX` or `MOTOR`.
    pub candidate: String,
    /// (ω_m rad/s, τ_m N·m) per sample.
    pub points: Vec<(f64, f64)>,
    /// (stall torque N·m, no-load speed rad/s) at the supply voltage.
    pub envelope: Option<(f64, f64)>,
    /// The motor's continuous torque (N·m), if the catalog gives it.
    pub continuous_torque_nm: Option<f64>,
}

/// Runs the design of `model` from `parts`; `progress(done, total, what)` is told how far it
/// got.
pub fn run_design(
    model: DesignModel,
    parts: Parts,
    settings: Settings,
    options: DesignOptions,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<DesignRun, StudyError> {
    let start = Instant::now();
    check_price_ranking(options.rank_by, &parts)?;
    // Progress in one scale: a step per possible mass-loop iteration, then the ratio study (a
    // loop that converges early jumps ahead).
    let steps = options.max_iterations.max(1) + 1;
    let bare = model.profiles(&model.torques(None)?)?;
    let outcome = mass_feedback(
        |carried: &[Option<Candidate>]| {
            let masses: Vec<Option<f64>> = if carried.is_empty() {
                vec![None; model.joints.len()]
            } else {
                carried.iter().map(|c| c.and_then(|c| c.mass_kg)).collect()
            };
            let exo = model.exo_with(&masses);
            model.profiles(&model.torques(Some(&exo))?)
        },
        &parts.motor_specs,
        &parts.gearbox_specs,
        &settings,
        options.rank_by,
        options.max_iterations,
        |k, _| progress(k, steps, &format!("mass-feedback iteration {}", k + 1)),
    )?;
    let without_actuators = outcome.iterations[0].profiles.clone();
    let with_design = outcome.iterations[outcome.verified_in].profiles.clone();
    progress(options.max_iterations, steps, "gear-ratio study");
    let ratio_studies = with_design
        .par_iter()
        .map(|p| {
            let demand = MotorDemand::of(p);
            parts
                .motor_specs
                .par_iter()
                .filter(|m| m.needs_gearbox)
                .map(|m| ratio_study(&demand, m, &settings, &options.ratio_study))
                .collect()
        })
        .collect();
    let requirements = (0..with_design.len())
        .map(|k| DemandRequirements {
            bare: bare[k].requirements(),
            without_actuators: without_actuators[k].requirements(),
            with_design: with_design[k].requirements(),
        })
        .collect();
    progress(steps, steps, "done");
    Ok(DesignRun {
        model,
        parts,
        settings,
        outcome,
        bare,
        without_actuators,
        with_design,
        requirements,
        ratio_studies,
        options,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// A whole design from a design file: study, catalog, settings, run.
pub fn design_from_file(
    cfg: &DesignFile,
    path: Option<&Path>,
    catalog: CatalogChoice,
    policy: DataPolicy,
    rank_by: Option<RankBy>,
    top_k: Option<usize>,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<DesignRun, StudyError> {
    let settings = cfg.settings().map_err(|e| StudyError::input(e.0))?;
    let options = DesignOptions::from_file(cfg, rank_by, top_k)?;
    let prepared = study_from_file(cfg, path)?.prepare()?;
    let model = DesignModel::new(prepared, cfg)?;
    let cat = catalog_from_file(cfg, path, catalog).open()?;
    let parts = load_parts(&cat, cfg.assumed_strain_wave_life_h(), policy)?;
    run_design(model, parts, settings, options, progress)
}
