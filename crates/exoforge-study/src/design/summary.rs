//! The practitioner's summary of a design run: per joint the chosen parts with their sources,
//! the nearest alternatives (a lighter part and how it fails; the best of another technology),
//! the closest candidate where nothing passes; the electrical energy per stride
//! ([`exoforge_core::sizing::energy`]), the battery for a walking time at the trial's cadence,
//! the worn mass budget and the cost. docs/design.md.

use super::DesignRun;
use crate::error::StudyError;
use exoforge_catalog::Provenance;
use exoforge_core::exoskeleton::Exoskeleton;
use exoforge_core::sizing::checks::operating_points;
use exoforge_core::sizing::energy::{cycle_energy, CycleEnergy};
use exoforge_core::sizing::{Candidate, CheckStatus, Evaluation};
use exoforge_io::design_toml::DesignFile;
use serde::Serialize;

/// Cell-level energy density of the default battery (Wh/kg): Panasonic NCR18650B, 3.35 Ah ×
/// 3.6 V nominal, 45.6 g.
pub const DEFAULT_ENERGY_DENSITY_WH_PER_KG: f64 = 3.35 * 3.6 / 0.0456;
/// Where [`DEFAULT_ENERGY_DENSITY_WH_PER_KG`] comes from.
pub const ENERGY_DENSITY_SOURCE: &str = "Panasonic NCR18650B cell: 3.35 Ah nominal (Panasonic datasheet), 3.6 V nominal, 45.6 g measured (Batemo cell data, wattworks.bike/components/panasonic-ncr18650-b); cells only — housing, BMS and wiring not included";
/// Default walking time on one charge (h): a requirement of the user, not data.
pub const DEFAULT_WALKING_TIME_H: f64 = 1.0;

/// The battery and regeneration figures of the summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EnergyOptions {
    /// Walking time the battery is sized for (h; default [`DEFAULT_WALKING_TIME_H`]).
    pub walking_time_h: f64,
    /// Cell-level battery energy density (Wh/kg; default [`DEFAULT_ENERGY_DENSITY_WH_PER_KG`]).
    pub energy_density_wh_per_kg: f64,
    /// Fraction of generated electrical energy returned to the battery (0–1).
    pub regeneration_efficiency: f64,
}

impl Default for EnergyOptions {
    fn default() -> Self {
        EnergyOptions {
            walking_time_h: DEFAULT_WALKING_TIME_H,
            energy_density_wh_per_kg: DEFAULT_ENERGY_DENSITY_WH_PER_KG,
            regeneration_efficiency: 0.0,
        }
    }
}

impl EnergyOptions {
    /// From the design file's `[battery]`, range-checked.
    pub fn from_file(cfg: &DesignFile) -> Result<Self, StudyError> {
        let prefix = cfg.prefix();
        let b = &cfg.battery;
        let d = EnergyOptions::default();
        let o = EnergyOptions {
            walking_time_h: b.walking_time_h.unwrap_or(d.walking_time_h),
            energy_density_wh_per_kg: b
                .energy_density_wh_per_kg
                .unwrap_or(d.energy_density_wh_per_kg),
            regeneration_efficiency: b
                .regeneration_efficiency
                .unwrap_or(d.regeneration_efficiency),
        };
        for (key, value, ok, allowed) in [
            (
                "walking_time_h",
                o.walking_time_h,
                o.walking_time_h > 0.0 && o.walking_time_h <= 24.0,
                "> 0 to 24 h",
            ),
            (
                "energy_density_Wh_per_kg",
                o.energy_density_wh_per_kg,
                o.energy_density_wh_per_kg > 0.0 && o.energy_density_wh_per_kg <= 1000.0,
                "> 0 to 1000 Wh/kg",
            ),
            (
                "regeneration_efficiency",
                o.regeneration_efficiency,
                (0.0..=1.0).contains(&o.regeneration_efficiency),
                "0 to 1",
            ),
        ] {
            if !(value.is_finite() && ok) {
                return Err(StudyError::input(format!(
                    "{prefix}[battery] {key} = {value}; allowed: {allowed}"
                )));
            }
        }
        Ok(o)
    }
}

/// One failing (or unjudged) check of a candidate, with its figures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FailingCheck {
    /// The check's name.
    pub check: &'static str,
    /// The candidate's figure, in `unit`; `None` when data is missing.
    pub value: Option<f64>,
    /// The limit it is held to, in `unit`.
    pub limit: Option<f64>,
    /// The share of the limit left (< 0: fails).
    pub margin: Option<f64>,
    /// Unit of `value` and `limit`.
    pub unit: &'static str,
    /// "fail" or "missing data".
    pub status: &'static str,
}

/// A candidate other than the chosen one, and how it fares.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Alternative {
    /// "lighter", "other technology" or "closest" (nothing passes).
    pub role: &'static str,
    /// `MOTOR + GEARBOX` or `MOTOR` (integrated gear).
    pub candidate: String,
    /// The motor's kind + the gearbox's, or the motor's kind "(integrated gear)".
    pub technology: String,
    /// The candidate's mass, motor + gearbox + housing (kg), if known.
    pub mass_kg: Option<f64>,
    /// Its mass less the chosen one's (kg).
    pub mass_difference_kg: Option<f64>,
    /// Whether it passes every check against the final demand.
    pub passed: bool,
    /// Its smallest margin of the checks that ran.
    pub min_margin: f64,
    /// The checks it fails or cannot judge.
    pub failing: Vec<FailingCheck>,
}

/// What a joint's design is made of.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointSummary {
    /// The joint's name.
    pub joint: String,
    /// The chosen `MOTOR + GEARBOX`, `None` when nothing passes.
    pub chosen: Option<String>,
    /// The chosen drive's technology (motor kind + gearbox kind).
    pub technology: Option<String>,
    /// Each chosen part with its source (and the derived figures' rules).
    pub sources: Vec<String>,
    /// The chosen drive passes every check against the demand with itself on the model.
    pub verified: bool,
    /// The chosen drive's mass, motor + gearbox + housing (kg), if known.
    pub drive_mass_kg: Option<f64>,
    /// Motor + gearbox price where both are known (in one currency).
    pub price: Option<f64>,
    /// The motor's price currency, else the gearbox's.
    pub currency: Option<String>,
    /// ∫ max(τ·q̇, 0) dt at the joint per stride (J).
    pub joint_positive_work_j: f64,
    /// ∫ min(τ·q̇, 0) dt at the joint per stride (J, ≤ 0).
    pub joint_negative_work_j: f64,
    /// The drive's energy per stride; `None` without a chosen drive.
    pub energy: Option<CycleEnergy>,
    /// The energy leaves out copper losses (the catalog lacks k_t or R): a lower bound.
    pub energy_is_lower_bound: bool,
    /// Why the energy is a lower bound or missing, in words.
    pub energy_note: Option<String>,
    /// A lighter candidate and the best of another technology, or the closest when nothing passes.
    pub alternatives: Vec<Alternative>,
}

/// One line of the worn mass budget (both legs).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MassItem {
    /// What it is (`frame: thigh`, `drive: knee`, `payload (battery, electronics)`).
    pub item: String,
    /// Both legs' mass of it (kg).
    pub mass_kg: f64,
    /// Where the mass comes from, in words (the exoskeleton file, or the chosen part).
    pub basis: String,
}

/// The exoskeleton file's frame parts, both legs (the file describes one).
pub(crate) fn frame_items(exo: &Exoskeleton) -> Vec<MassItem> {
    exo.frames
        .iter()
        .map(|(segment, m)| MassItem {
            item: format!("frame: {segment}"),
            mass_kg: 2.0 * m.mass_kg,
            basis: format!("exoskeleton file, 2 × {} kg", m.mass_kg),
        })
        .collect()
}

/// The exoskeleton file's payload, both legs.
pub(crate) fn payload_item(exo: &Exoskeleton) -> Option<MassItem> {
    exo.payload.as_ref().map(|p| MassItem {
        item: "payload (battery, electronics)".into(),
        mass_kg: 2.0 * p.mass_kg,
        basis: format!("exoskeleton file, 2 × {} kg", p.mass_kg),
    })
}

/// The practitioner's summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PractitionerSummary {
    /// One per design joint.
    pub joints: Vec<JointSummary>,
    /// The walking time, energy density and regeneration the energy figures use.
    pub options: EnergyOptions,
    /// The stride's duration (s).
    pub stride_duration_s: f64,
    /// 3600 s / stride duration.
    pub strides_per_hour: f64,
    /// Both legs, every sized drive (J); `None` when a joint has no drive.
    pub energy_per_stride_j: Option<f64>,
    /// A drive's copper losses are unknown: the energy and battery figures are lower bounds.
    pub energy_is_lower_bound: bool,
    /// Energy per stride / stride duration (W).
    pub mean_electrical_power_w: Option<f64>,
    /// The energy for the walking time at the trial's cadence (Wh).
    pub battery_energy_wh: Option<f64>,
    /// Cells for the walking time at [`EnergyOptions::energy_density_wh_per_kg`].
    pub battery_cell_mass_kg: Option<f64>,
    /// Where the energy density comes from.
    pub energy_density_source: &'static str,
    /// The worn exoskeleton as the dynamics carried it (both legs): its items sum to
    /// `worn_mass_kg`.
    pub mass_budget: Vec<MassItem>,
    /// Twice the one-side exoskeleton with the chosen drives (kg).
    pub worn_mass_kg: f64,
    /// The file's payload (both legs), which should hold the battery cells.
    pub payload_kg: f64,
    /// Both legs' drives, where every price is known in one currency.
    pub drives_cost: Option<f64>,
    /// The first joint's price currency, the one of `drives_cost`.
    pub currency: Option<String>,
    /// The energy, battery and cost assumptions, in words.
    pub notes: Vec<String>,
}

/// The technology of a candidate: the gearbox's kind, or the integrated actuator's.
fn technology(run: &DesignRun, c: &Candidate) -> String {
    let motor = &run.parts.motors[c.motor];
    match c.gearbox {
        Some(g) => format!("{} + {}", motor.kind, run.parts.gearboxes[g].kind),
        None => format!("{} (integrated gear)", motor.kind),
    }
}

/// The checks `e` fails or cannot judge, with their figures.
pub fn failing(e: &Evaluation) -> Vec<FailingCheck> {
    e.checks
        .iter()
        .filter_map(|c| {
            let status = match c.status {
                CheckStatus::Fail => "fail",
                CheckStatus::MissingData => "missing data",
                _ => return None,
            };
            Some(FailingCheck {
                check: c.name,
                value: c.value,
                limit: c.limit,
                margin: c.margin,
                unit: c.unit,
                status,
            })
        })
        .collect()
}

impl DesignRun {
    /// The practitioner's summary of this run with `options`.
    pub fn summary(&self, options: &EnergyOptions) -> PractitionerSummary {
        let out = &self.outcome;
        let finals = self.final_evaluations();
        let stride_s = self.model.prepared.motion.stride.duration_s;
        let mut notes = vec![
            format!(
                "energy: motor operating points (gear losses and rotor inertia included) + copper losses I²R at the catalog's terminal resistance; regeneration returns {:.0} % of generated energy{}; iron, friction, driver and electronics losses not modelled; the other leg walks the same stride half a cycle later (both legs = 2 ×)",
                100.0 * options.regeneration_efficiency,
                if options.regeneration_efficiency == 0.0 { " (none: braking energy dissipated in the driver)" } else { "" }
            ),
            format!(
                "battery: {:.2} h of walking at {:.1} strides per minute, cells at {:.0} Wh/kg ({ENERGY_DENSITY_SOURCE})",
                options.walking_time_h,
                60.0 / stride_s,
                options.energy_density_wh_per_kg
            ),
        ];
        let joints: Vec<JointSummary> = self
            .model
            .joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                let profile = &self.with_design[k];
                let req = profile.requirements();
                let selection = &out.iterations[out.verified_in].selections[k];
                let chosen = out.design[k];
                let evaluation = finals[k];
                let verified = evaluation.is_some_and(|e| {
                    e.checks.iter().all(|c| {
                        !matches!(c.status, CheckStatus::Fail | CheckStatus::MissingData)
                    })
                });
                let alternative = |role, c: &Candidate| {
                    let e = self.parts.evaluation(profile, c, &self.settings);
                    Alternative {
                        role,
                        candidate: self.parts.candidate_name(c),
                        technology: technology(self, c),
                        mass_kg: c.mass_kg,
                        mass_difference_kg: c
                            .mass_kg
                            .zip(chosen.and_then(|x| x.mass_kg))
                            .map(|(a, b)| a - b),
                        passed: c.passed,
                        min_margin: c.min_margin,
                        failing: failing(&e),
                    }
                };
                let closest = |filter: &dyn Fn(&Candidate) -> bool| {
                    selection
                        .candidates
                        .iter()
                        .filter(|c| filter(c))
                        .max_by(|a, b| a.min_margin.total_cmp(&b.min_margin))
                };
                let mut alternatives = Vec::new();
                match chosen {
                    Some(c) => {
                        let mass = c.mass_kg.unwrap_or(f64::INFINITY);
                        if let Some(l) =
                            closest(&|x: &Candidate| x.mass_kg.is_some_and(|m| m < mass))
                        {
                            alternatives.push(alternative("lighter", l));
                        }
                        let tech = technology(self, &c);
                        let other = |x: &Candidate| technology(self, x) != tech;
                        let best_other = selection
                            .ranked
                            .iter()
                            .map(|&i| &selection.candidates[i])
                            .find(|x| other(x))
                            .or_else(|| closest(&other));
                        if let Some(o) = best_other {
                            alternatives.push(alternative("other technology", o));
                        }
                    }
                    None => {
                        // The best margin among the candidates judged on every check (a
                        // candidate the catalog lacks figures for is no nearer to passing).
                        let mut by_margin: Vec<&Candidate> = selection.candidates.iter().collect();
                        by_margin.sort_by(|a, b| b.min_margin.total_cmp(&a.min_margin));
                        let judged = by_margin.iter().map(|c| alternative("closest", c)).find(|a| {
                            a.failing.iter().all(|f| f.status == "fail")
                        });
                        if let Some(a) = judged.or_else(|| by_margin.first().map(|c| alternative("closest", c))) {
                            alternatives.push(a);
                        }
                    }
                }
                let (energy, energy_note) = match (chosen, evaluation) {
                    (Some(c), Some(e)) => {
                        let motor = &self.parts.motor_specs[c.motor];
                        let j_gear = c
                            .gearbox
                            .and_then(|g| self.parts.gearbox_specs[g].input_inertia_kgm2)
                            .unwrap_or(0.0);
                        let j = motor.rotor_inertia_kgm2.unwrap_or(0.0) + j_gear;
                        let points = operating_points(profile, e.ratio, e.efficiency, j);
                        match (motor.torque_constant_nm_per_a, motor.terminal_resistance_ohm) {
                            (Some(kt), Some(r)) => {
                                (
                                    Some(cycle_energy(
                                        &points,
                                        &profile.weight_s,
                                        kt,
                                        r,
                                        options.regeneration_efficiency,
                                    )),
                                    None,
                                )
                            }
                            _ => (
                                // Without k_t and R: the mechanical energy alone (R = 0), a
                                // lower bound.
                                Some(cycle_energy(
                                    &points,
                                    &profile.weight_s,
                                    1.0,
                                    0.0,
                                    options.regeneration_efficiency,
                                )),
                                Some(format!(
                                    "{}: no torque constant or terminal resistance in the catalog: copper losses unknown, the energy is a lower bound",
                                    motor.key
                                )),
                            ),
                        }
                    }
                    _ => (None, Some("no drive chosen".to_string())),
                };
                let mut sources = Vec::new();
                if let Some(c) = chosen {
                    let m = &self.parts.motors[c.motor];
                    sources.push(format!("{}: {}", m.part, m.row_source()));
                    if let Some(g) = c.gearbox {
                        let g = &self.parts.gearboxes[g];
                        sources.push(format!("{}: {}", g.part, g.row_source()));
                    }
                    sources.extend(
                        self.parts
                            .derived_figures(&c)
                            .into_iter()
                            .map(|d| format!("derived: {d}")),
                    );
                }
                let currency = chosen.and_then(|c| {
                    self.parts.motor_specs[c.motor]
                        .currency
                        .clone()
                        .or_else(|| c.gearbox.and_then(|g| self.parts.gearbox_specs[g].currency.clone()))
                });
                JointSummary {
                    joint: j.name.clone(),
                    chosen: chosen.map(|c| self.parts.candidate_name(&c)),
                    technology: chosen.map(|c| technology(self, &c)),
                    sources,
                    verified,
                    drive_mass_kg: evaluation.and_then(|e| e.mass_kg),
                    price: evaluation.and_then(|e| e.price),
                    currency,
                    joint_positive_work_j: req.positive_work_j,
                    joint_negative_work_j: req.negative_work_j,
                    energy_is_lower_bound: energy.is_some() && energy_note.is_some(),
                    energy,
                    energy_note,
                    alternatives,
                }
            })
            .collect();

        let energy_per_stride_j: Option<f64> = joints
            .iter()
            .map(|j| j.energy.map(|e| 2.0 * e.drawn_j))
            .sum();
        let strides_per_hour = 3600.0 / stride_s;
        let battery_energy_wh =
            energy_per_stride_j.map(|e| e * strides_per_hour * options.walking_time_h / 3600.0);
        let battery_cell_mass_kg =
            battery_energy_wh.map(|wh| wh / options.energy_density_wh_per_kg);

        // The worn exoskeleton as carried: the file's frame and payload, the chosen drives.
        let masses: Vec<Option<f64>> = finals.iter().map(|e| e.and_then(|e| e.mass_kg)).collect();
        let exo = self.model.exo_with(&masses);
        let mut mass_budget = frame_items(&exo);
        for a in &exo.actuators {
            let sized = self.model.joints.iter().position(|j| j.name == a.joint);
            mass_budget.push(MassItem {
                item: format!("drive: {}", a.joint),
                mass_kg: 2.0 * a.body.mass_kg,
                basis: match sized.and_then(|k| joints[k].chosen.clone()) {
                    Some(name) => format!("2 × {name} ({:.3} kg with housing)", a.body.mass_kg),
                    None => format!("exoskeleton file, 2 × {} kg", a.body.mass_kg),
                },
            });
        }
        for (j, summary) in self.model.joints.iter().zip(&joints) {
            if summary.chosen.is_none() {
                mass_budget.push(MassItem {
                    item: format!("drive: {}", j.name),
                    mass_kg: 0.0,
                    basis: "no candidate passes: no drive on the model".into(),
                });
            }
        }
        let payload_kg = exo.payload.as_ref().map_or(0.0, |p| 2.0 * p.mass_kg);
        mass_budget.extend(payload_item(&exo));
        let worn_mass_kg = exo.worn_mass_kg();
        if let Some(cells) = battery_cell_mass_kg {
            notes.push(format!(
                "battery cells for {:.2} h: {cells:.3} kg ({}the payload of {payload_kg:.3} kg)",
                options.walking_time_h,
                if cells <= payload_kg {
                    "within "
                } else {
                    "MORE than "
                }
            ));
        }
        let prices: Vec<(Option<f64>, Option<String>)> = joints
            .iter()
            .map(|j| (j.price, j.currency.clone()))
            .collect();
        let currency = prices.first().and_then(|p| p.1.clone());
        let drives_cost =
            if !prices.is_empty() && prices.iter().all(|(p, c)| p.is_some() && *c == currency) {
                Some(prices.iter().filter_map(|p| p.0).map(|p| 2.0 * p).sum())
            } else {
                notes.push("cost: not every chosen part has a price in one currency".into());
                None
            };
        PractitionerSummary {
            energy_is_lower_bound: joints.iter().any(|j| j.energy_is_lower_bound),
            joints,
            options: *options,
            stride_duration_s: stride_s,
            strides_per_hour,
            energy_per_stride_j,
            mean_electrical_power_w: energy_per_stride_j.map(|e| e / stride_s),
            battery_energy_wh,
            battery_cell_mass_kg,
            energy_density_source: ENERGY_DENSITY_SOURCE,
            mass_budget,
            worn_mass_kg,
            payload_kg,
            drives_cost,
            currency,
            notes,
        }
    }
}
