//! `--method kavalieros2022`: the paper's method (eq. (1)–(4) as printed over the stride's
//! angles, peak + one SD, nominal torque × 160 ≥ it, the motor's mass as the actuator mass,
//! steps A → B repeated until the choice is stable), beside the dynamic design of the same
//! inputs. Replication only: docs/kavalieros2022.md.

use super::DesignRun;
use crate::error::StudyError;
use exoforge_core::paper::kavalieros2022::{
    paper_torques_as_printed, PaperAngles, PaperBspTable, PaperInputs,
};
use exoforge_core::sizing::paper::{paper_sufficient, peak_plus_sd, PeakPlusSd};
use exoforge_core::sizing::Candidate;

/// The paper's choice at one design joint.
#[derive(Clone, Debug)]
pub struct PaperPick {
    /// Peak + SD of the printed sums (N·m + N, as printed).
    pub requirement: PeakPlusSd,
    /// Index into the run's motor specs of the lightest motor with nominal × ratio ≥ it.
    pub motor: Option<usize>,
    /// The paper's choice checked by Exoforge against the dynamic demand: the failed checks
    /// (empty: passes), `None` when there is no choice or no gearbox of the ratio.
    pub failed_under_dynamic_checks: Option<Vec<&'static str>>,
}

/// The paper's design beside a dynamic run.
#[derive(Clone, Debug)]
pub struct PaperDesign {
    /// Gear ratio N of the check nominal torque × N ≥ peak + SD (the paper: 160).
    pub ratio: f64,
    /// The exoskeleton without actuators (kg, one side).
    pub frame_kg: f64,
    /// One per design joint, in the run's joint order.
    pub picks: Vec<PaperPick>,
    /// Passes of steps A → B made (at most 10).
    pub iterations: usize,
    /// Whether the motor choice repeated (the last pass chose as the one before it).
    pub stable: bool,
    /// Index of the gearbox standing in for the paper's CSD-20-160 (CSG-20-160, else the
    /// lightest of that ratio).
    pub paper_gear: Option<usize>,
}

/// The paper's design for the run's inputs with gear ratio `ratio`.
pub fn paper_design(d: &DesignRun, ratio: f64) -> Result<PaperDesign, StudyError> {
    if !(ratio.is_finite() && ratio >= 1.0) {
        return Err(StudyError::input(format!(
            "[paper] gear_ratio = {ratio}; allowed: ≥ 1"
        )));
    }
    let m = &d.model;
    let person = &m.prepared.person;
    let (Some(sex), Some(stature_m)) = (person.sex, person.stature_m) else {
        return Err(StudyError::input(
            "the kavalieros2022 equations scale their tables from sex, stature and mass, which the trial's subject lacks: give [person] sex, stature_m and mass_kg in the design file",
        ));
    };
    let frame_kg = m.exo_with(&vec![None; m.joints.len()]).mass_kg();
    let specs = &d.parts.motor_specs;
    // The paper picks among DC motors with a nominal torque and a mass (its database's columns).
    let mut order: Vec<usize> = (0..specs.len())
        .filter(|&i| {
            specs[i].needs_gearbox
                && specs[i].continuous_torque_nm.is_some()
                && specs[i].mass_kg.is_some()
                && d.parts.motors[i].nominal_torque.is_some()
        })
        .collect();
    order.sort_by(|&a, &b| {
        specs[a]
            .mass_kg
            .unwrap_or(f64::INFINITY)
            .total_cmp(&specs[b].mass_kg.unwrap_or(f64::INFINITY))
    });
    let mut masses = [0.0f64; 3];
    let mut picks: Vec<(PeakPlusSd, Option<usize>)> = Vec::new();
    let mut iterations = 0;
    let mut stable = false;
    while iterations < 10 {
        iterations += 1;
        let inputs = PaperInputs {
            sex,
            stature_m,
            body_mass_kg: person.body_mass_kg,
            exo_total_mass_kg: frame_kg + masses.iter().sum::<f64>(),
            actuator_hip_kg: masses[0],
            actuator_knee_kg: masses[1],
            actuator_ankle_kg: masses[2],
            table: PaperBspTable::Table5ZatsiorskyDeLeva,
            angles: PaperAngles::default(),
        };
        let mut series: [Vec<f64>; 3] = Default::default();
        for s in &m.prepared.cycle.states {
            let t = paper_torques_as_printed(&PaperInputs {
                angles: PaperAngles::from_joint_angles(s.hip.q, s.knee.q, s.ankle.q),
                ..inputs.clone()
            })
            .map_err(|e| StudyError::input(format!("kavalieros2022: {e}")))?;
            series[0].push(t.t1_hip.printed_sum_nm_plus_n);
            series[1].push(-t.t2_knee.printed_sum_nm_plus_n);
            series[2].push(t.t3_ankle.printed_sum_nm_plus_n);
        }
        let new: Vec<(PeakPlusSd, Option<usize>)> = m
            .joints
            .iter()
            .map(|j| {
                let requirement = peak_plus_sd(&series[j.index]);
                let motor = order.iter().copied().find(|&i| {
                    specs[i]
                        .continuous_torque_nm
                        .is_some_and(|t| paper_sufficient(t, ratio, requirement.requirement_nm))
                });
                (requirement, motor)
            })
            .collect();
        let same = !picks.is_empty() && picks.iter().zip(&new).all(|(a, b)| a.1 == b.1);
        picks = new;
        if same {
            stable = true;
            break;
        }
        for (j, p) in m.joints.iter().zip(&picks) {
            masses[j.index] = p.1.and_then(|i| specs[i].mass_kg).unwrap_or(0.0);
        }
    }
    let gears = &d.parts.gearbox_specs;
    let paper_gear = gears
        .iter()
        .position(|g| g.key == "CSG-20-160" && (g.ratio - ratio).abs() < 1e-9)
        .or_else(|| {
            (0..gears.len())
                .filter(|&k| (gears[k].ratio - ratio).abs() < 1e-9)
                .min_by(|&a, &b| {
                    gears[a]
                        .mass_kg
                        .unwrap_or(f64::INFINITY)
                        .total_cmp(&gears[b].mass_kg.unwrap_or(f64::INFINITY))
                })
        });
    let picks = picks
        .into_iter()
        .enumerate()
        .map(|(k, (requirement, motor))| {
            let failed_under_dynamic_checks = match (motor, paper_gear) {
                (Some(mi), Some(g)) => {
                    let c = Candidate {
                        motor: mi,
                        gearbox: Some(g),
                        ratio,
                        passed: false,
                        mass_kg: None,
                        price: None,
                        min_margin: 0.0,
                        rejected_by: 0,
                        rms_motor_torque_nm: 0.0,
                    };
                    let e = d.parts.evaluation(&d.with_design[k], &c, &d.settings);
                    Some(e.failed().map(|c| c.name).collect())
                }
                _ => None,
            };
            PaperPick {
                requirement,
                motor,
                failed_under_dynamic_checks,
            }
        })
        .collect();
    Ok(PaperDesign {
        ratio,
        frame_kg,
        picks,
        iterations,
        stable,
        paper_gear,
    })
}
