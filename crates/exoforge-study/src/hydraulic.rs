//! Hydraulic actuation of the leg over the study's stride: cylinders (or rotary vane motors)
//! on the hip, knee and ankle — length, piston velocity, moment arm, required pressure, flow,
//! power, stroke, checks and bore sizing. Geometry: the bundled leg layout after Glowinski et
//! al. 2020 (`exoforge_core::hydraulics::template`) or a geometry file
//! (data/examples/hydraulic_leg.toml). docs/hydraulics.md.

use crate::error::StudyError;
use exoforge_catalog::Catalog;
use exoforge_core::hydraulics::cylinder::{
    admissible_buckling_load_n, check_body, minimum_bore_m, minimum_rod_for_buckling_m,
    range_of_motion, sample, stroke_margin_m, summarize, CylinderSample, CylinderSize,
    CylinderSummary, EndCondition, PressureOptions, DEFAULT_BUCKLING_SAFETY_FACTOR,
    STEEL_YOUNGS_MODULUS_PA,
};
use exoforge_core::hydraulics::geometry::{Attachment, CylinderMount, ResolvedMount};
use exoforge_core::hydraulics::rotary::RotaryActuator;
use exoforge_core::hydraulics::template::LegLayout;
use exoforge_core::hydraulics::HydraulicsError;
use exoforge_core::template::SagittalChain;
use exoforge_io::hydraulic_toml::{read_geometry, CylinderFile, GeometryFile, LayoutFile};
use std::path::PathBuf;

/// Default supply pressure: the LIMPACT motor's 8 MPa (Otten et al., sec. II-E).
const DEFAULT_PRESSURE_MPA: f64 = 8.0;
/// Default rod diameter as a fraction of the bore (for continuous sizing).
const DEFAULT_ROD_RATIO: f64 = 0.5;
/// Default minimum distance of the line of action from the joint axis (m).
const DEFAULT_MIN_ARM_M: f64 = 0.01;

fn hyd(e: HydraulicsError) -> StudyError {
    StudyError::input(e.to_string())
}

fn layout(file: Option<&LayoutFile>) -> LegLayout {
    let mut l = LegLayout::default();
    if let Some(f) = file {
        for (dst, src) in [
            (&mut l.a_star_t, f.a_star_t),
            (&mut l.c_star_t, f.c_star_t),
            (&mut l.a_t_t, f.a_t_t),
            (&mut l.b_star_t_t, f.b_star_t_t),
            (&mut l.b_t_t, f.b_t_t),
            (&mut l.a_l_l, f.a_l_l),
            (&mut l.b_star_l_l, f.b_star_l_l),
            (&mut l.b_l_l, f.b_l_l),
            (&mut l.b_f_l, f.b_f_l),
            (&mut l.h_f_l, f.h_f_l),
        ] {
            if let Some(v) = src {
                *dst = v;
            }
        }
    }
    l
}

/// One actuator as evaluated.
enum Actuator {
    Cylinder {
        mount: ResolvedMount,
        given: Option<CylinderSize>,
        stroke_m: Option<f64>,
        retracted_m: Option<f64>,
        dead_m: Option<f64>,
        end: EndCondition,
    },
    Rotary {
        joint: usize,
        name: String,
        given: Option<RotaryActuator>,
    },
}

fn mm(what: &str, v: Option<f64>) -> Result<Option<f64>, StudyError> {
    match v {
        None => Ok(None),
        Some(x) if x.is_finite() && x > 0.0 => Ok(Some(x / 1000.0)),
        Some(x) => Err(StudyError::input(format!(
            "{what} = {x}: must be finite and > 0 (mm)"
        ))),
    }
}

/// The actuators of the geometry file (its errors are named after the file by the caller).
fn actuators(chain: &SagittalChain, file: &GeometryFile) -> Result<Vec<Actuator>, StudyError> {
    let template = layout(file.layout.as_ref()).mounts(chain).map_err(hyd)?;
    let joint_index = |name: &str| {
        chain
            .joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| {
                StudyError::input(format!(
                    "joint '{name}' is not in the chain (joints: hip, knee, ankle)"
                ))
            })
    };
    let mut out = Vec::new();
    let rotary_joints: Vec<&str> = file.rotary.iter().map(|r| r.joint.as_str()).collect();
    let mut cyl_files: Vec<&CylinderFile> = file.cylinder.iter().collect();
    // Template cylinders for the joints the file does not describe.
    for m in &template {
        if rotary_joints.contains(&m.joint.as_str()) || cyl_files.iter().any(|c| c.joint == m.joint)
        {
            continue;
        }
        out.push(Actuator::Cylinder {
            mount: ResolvedMount::new(chain, m).map_err(hyd)?,
            given: None,
            stroke_m: None,
            retracted_m: None,
            dead_m: None,
            end: EndCondition::PinnedPinned,
        });
    }
    cyl_files.sort_by_key(|c| joint_index(&c.joint).unwrap_or(usize::MAX));
    for c in cyl_files {
        let fallback = template.iter().find(|m| m.joint == c.joint);
        let end = |seg: &Option<String>, point: &Option<[f64; 2]>, base: bool| {
            let t = fallback.map(|m| if base { &m.base } else { &m.rod });
            match (seg, point, t) {
                (Some(s), Some(p), _) => Ok(Attachment {
                    segment: s.clone(),
                    point_m: *p,
                }),
                (None, None, Some(t)) => Ok(t.clone()),
                (Some(s), None, Some(t)) if *s == t.segment => Ok(t.clone()),
                _ => Err(StudyError::input(format!(
                    "cylinder for joint '{}': give both {1}_segment and {1}_point_m",
                    c.joint,
                    if base { "base" } else { "rod" }
                ))),
            }
        };
        let mount = CylinderMount {
            name: c.name.clone().unwrap_or_else(|| c.joint.clone()),
            joint: c.joint.clone(),
            base: end(&c.base_segment, &c.base_point_m, true)?,
            rod: end(&c.rod_segment, &c.rod_point_m, false)?,
        };
        let given = match (mm("bore_mm", c.bore_mm)?, mm("rod_mm", c.rod_mm)?) {
            (Some(b), Some(r)) => Some(CylinderSize::new(b, r).map_err(|e| {
                StudyError::input(format!("cylinder '{}': {e} (bore_mm, rod_mm)", mount.name))
            })?),
            (None, None) => None,
            _ => {
                return Err(StudyError::input(format!(
                    "cylinder '{}': give both bore_mm and rod_mm, or neither (sizing)",
                    mount.name
                )))
            }
        };
        let end = match c.end_condition.as_deref().unwrap_or("pinned-pinned") {
            "pinned-pinned" => EndCondition::PinnedPinned,
            "fixed-pinned" => EndCondition::FixedPinned,
            "fixed-fixed" => EndCondition::FixedFixed,
            "fixed-free" => EndCondition::FixedFree,
            other => {
                return Err(StudyError::input(format!(
                    "cylinder '{}': end_condition = '{other}'; allowed: pinned-pinned, fixed-pinned, fixed-fixed, fixed-free",
                    mount.name
                )))
            }
        };
        out.push(Actuator::Cylinder {
            end,
            mount: ResolvedMount::new(chain, &mount).map_err(hyd)?,
            given,
            stroke_m: mm("stroke_mm", c.stroke_mm)?,
            retracted_m: mm("retracted_length_mm", c.retracted_length_mm)?,
            dead_m: match c.dead_length_mm {
                Some(x) if x.is_finite() && x >= 0.0 => Some(x / 1000.0),
                Some(x) => {
                    return Err(StudyError::input(format!(
                        "dead_length_mm = {x}: must be ≥ 0 (mm)"
                    )))
                }
                None => None,
            },
        });
    }
    for r in &file.rotary {
        let joint = joint_index(&r.joint)?;
        let given = match r.displacement_cm3_per_rad {
            Some(d) => Some(RotaryActuator::new(d * 1e-6).map_err(|e| {
                StudyError::input(format!(
                    "rotary '{}': {e} (displacement_cm3_per_rad)",
                    r.joint
                ))
            })?),
            None => None,
        };
        out.push(Actuator::Rotary {
            joint,
            name: r.joint.clone(),
            given,
        });
    }
    Ok(out)
}

fn default_range_deg(joint: &str) -> [f64; 2] {
    match joint {
        "hip" => [-20.0, 90.0],
        "knee" => [0.0, 110.0],
        "ankle" => [-30.0, 20.0],
        _ => [-90.0, 90.0],
    }
}

/// Catalog parts (cylinders with bore, rod and pressure; rotary motors with a displacement or
/// a torque rating).
struct CatalogParts {
    source: String,
    cylinders: Vec<exoforge_catalog::Cylinder>,
    rotaries: Vec<exoforge_catalog::RotaryHydraulic>,
}

fn catalog_parts(cat: &Catalog) -> Result<CatalogParts, StudyError> {
    Ok(CatalogParts {
        source: cat.path().display().to_string(),
        cylinders: cat.cylinders(None)?,
        rotaries: cat.rotary_hydraulics(None)?,
    })
}

fn rotary_displacement(r: &exoforge_catalog::RotaryHydraulic) -> Option<f64> {
    r.displacement.map(|d| d.si()).or_else(|| {
        let (t, p) = (r.max_torque?.si(), r.max_pressure?.si());
        (p > 0.0).then(|| t / p)
    })
}

/// One joint's hydraulic actuator over the stride.
#[derive(Clone, Debug)]
pub struct JointResult {
    /// The joint's name.
    pub name: String,
    /// "cylinder" or "rotary".
    pub kind: &'static str,
    /// Per stride sample (cylinders; `None` for a rotary motor).
    pub samples: Vec<Option<CylinderSample>>,
    /// Required supply pressure per sample (Pa).
    pub pressure_pa: Vec<f64>,
    /// Flow the supply delivers per sample (m³/s, ≥ 0): the filled chamber's, or D_r·|q̇|.
    pub flow_m3ps: Vec<f64>,
    /// The cylinder's extremes over the stride (lengths, stroke, forces, pressure, flow, power).
    pub summary: Option<CylinderSummary>,
    /// Over the joint's range of motion: (min length, max length, min moment arm) (m).
    pub rom: Option<(f64, f64, f64)>,
    /// The cylinder's bore and rod diameters (m); `None` for a rotary motor.
    pub size: Option<CylinderSize>,
    /// Rotary motor displacement (m³/rad).
    pub displacement: Option<f64>,
    /// Where the size came from: given, catalog part, or continuous sizing.
    pub source: String,
    /// The catalog part's mass (kg), where the size is a catalog part that has one.
    pub mass_kg: Option<f64>,
    /// max |τ| of the joint over the stride (N·m).
    pub peak_torque_nm: f64,
    /// Largest required supply pressure over the stride (Pa).
    pub peak_pressure_pa: f64,
    /// Largest supply flow over the stride (m³/s).
    pub peak_flow_m3ps: f64,
    /// Largest hydraulic power, τ·q̇/(1 − loss) or F·L̇/(1 − loss), signed (W).
    pub peak_power_w: f64,
    /// Effective supply pressure (Pa), supply × (1 − loss).
    pub supply_pa_eff: f64,
    /// Check verdicts as sentences ("FAIL …" when failed).
    pub checks: Vec<String>,
}

/// What [`evaluate_leg`] needs besides the motion: the geometry file, the supply pressure
/// override (MPa), and which technology (the geometry's actuators, or rotary motors).
pub struct LegInputs<'a> {
    /// The hydraulic geometry file; `None`: the bundled leg layout (Glowinski et al. 2020).
    pub geometry: Option<&'a PathBuf>,
    /// Supply pressure (MPa) over the geometry file's (default 8 MPa).
    pub pressure_mpa: Option<f64>,
    /// A rotary vane motor on every joint's axis instead of the geometry's actuators (the other
    /// hydraulic technology, as the LIMPACT's), sized from the catalog or continuously.
    pub rotary_at_every_joint: bool,
}

/// A hydraulic evaluation of a leg.
#[derive(Clone, Debug)]
pub struct LegHydraulics {
    /// One per actuated joint, hip to ankle.
    pub joints: Vec<JointResult>,
    /// Supply pressure p_s (Pa).
    pub supply_pa: f64,
    /// Geometry, cylinder model, catalog and checks, as sentences.
    pub notes: Vec<String>,
}

impl LegHydraulics {
    /// Sum of the joints' peak supply flows (m³/s).
    pub fn total_peak_flow_m3ps(&self) -> f64 {
        self.joints.iter().map(|j| j.peak_flow_m3ps).sum()
    }
}

impl JointResult {
    /// Pressure margin (supply − peak required)/supply (%), negative when the supply is too
    /// low; round-off below 10⁻⁹ % is 0 (a size chosen to reach the supply exactly).
    pub fn pressure_margin_pct(&self, supply_pa: f64) -> f64 {
        let margin = 100.0 * (supply_pa - self.peak_pressure_pa) / supply_pa;
        if margin.abs() < 1e-9 {
            0.0
        } else {
            margin
        }
    }

    /// Smallest moment arm of the cylinder (m): over the motion, and over the joint's range of
    /// motion where that is known; `None` for a rotary motor.
    pub fn min_moment_arm_m(&self) -> Option<f64> {
        let over_rom = self.rom.map_or(f64::INFINITY, |r| r.2);
        self.summary
            .as_ref()
            .map(|s| s.min_moment_arm_m.min(over_rom))
    }

    /// Torque capacity of a rotary motor at the effective supply, D·p_eff (N·m); `None` for a
    /// cylinder (its capacity depends on the moment arm: [`CylinderSample`]).
    pub fn rotary_capacity_nm(&self) -> Option<f64> {
        self.displacement.map(|d| d * self.supply_pa_eff)
    }
}

/// The hydraulic evaluation shared by `exoforge hydraulic` and `exoforge design --actuation
/// hydraulic`: angles `q` and velocities `qd` (rad, rad/s) and joint torques `tau` (N·m) per
/// sample, hip/knee/ankle; `joints` keeps only those joints (indices 0 hip, 1 knee, 2 ankle).
pub fn evaluate_leg(
    chain: &SagittalChain,
    q: &[[f64; 3]],
    qd: &[[f64; 3]],
    tau: &[[f64; 3]],
    inputs: &LegInputs,
    catalog: &Catalog,
    joints: &[usize],
) -> Result<LegHydraulics, StudyError> {
    let path = inputs.geometry.cloned();
    let file = match &path {
        Some(p) => read_geometry(p).map_err(|e| StudyError::input(e.to_string()))?,
        None => GeometryFile::default(),
    };
    let supply_mpa = inputs
        .pressure_mpa
        .or(file.pressure_mpa)
        .unwrap_or(DEFAULT_PRESSURE_MPA);
    let options =
        PressureOptions::new(supply_mpa * 1e6, file.pressure_loss_fraction.unwrap_or(0.0))
            .map_err(|e| {
                let file = path.as_ref().map_or(String::new(), |p| {
                    format!(" ({}: pressure_MPa, pressure_loss_fraction)", p.display())
                });
                StudyError::input(format!("supply pressure (--pressure-MPa){file}: {e}"))
            })?;
    let rod_ratio = file.rod_to_bore_ratio.unwrap_or(DEFAULT_ROD_RATIO);
    let min_arm_m = match file.min_moment_arm_mm {
        Some(x) if x.is_finite() && x >= 0.0 => x / 1000.0,
        Some(x) => {
            return Err(StudyError::input(format!(
                "{}min_moment_arm_mm = {x}: must be ≥ 0 (mm)",
                path.as_ref()
                    .map_or(String::new(), |p| format!("{}: ", p.display()))
            )))
        }
        None => DEFAULT_MIN_ARM_M,
    };
    if let Some(x) = file.buckling_safety_factor {
        if !(x.is_finite() && (1.0..=20.0).contains(&x)) {
            return Err(StudyError::input(format!(
                "{}buckling_safety_factor = {x}: allowed 1 to 20 (Hänchen recommends 3 … 5)",
                path.as_ref()
                    .map_or(String::new(), |p| format!("{}: ", p.display()))
            )));
        }
    }
    if tau.len() != q.len() || qd.len() != q.len() {
        return Err(StudyError::internal(
            "torque and kinematics sample counts differ",
        ));
    }
    let acts = if inputs.rotary_at_every_joint {
        joints
            .iter()
            .map(|&joint| Actuator::Rotary {
                joint,
                name: ["hip", "knee", "ankle"][joint.min(2)].to_string(),
                given: None,
            })
            .collect()
    } else {
        actuators(chain, &file).map_err(|e| match &path {
            Some(p) => e.context(&p.display().to_string()),
            None => e,
        })?
    };
    let catalog = catalog_parts(catalog)?;
    let mut results = Vec::new();
    for act in &acts {
        let j = match act {
            Actuator::Cylinder { mount, .. } => mount.joint,
            Actuator::Rotary { joint, .. } => *joint,
        };
        if !joints.contains(&j) {
            continue;
        }
        results.push(evaluate(
            act, chain, q, qd, tau, &options, rod_ratio, min_arm_m, &file, &catalog,
        )?);
    }
    let order = |name: &str| ["hip", "knee", "ankle"].iter().position(|j| *j == name);
    results.sort_by_key(|j| order(&j.name).unwrap_or(usize::MAX));
    let mut notes = vec![format!(
        "geometry: {}; leg chain '{}' (thigh {:.3} m, shank {:.3} m)",
        path.as_ref().map_or(
            "the bundled leg layout after Glowinski et al. 2020 (sec. 2.2, eq. 2, 5), scaled from the segment lengths (docs/hydraulics.md)".to_string(),
            |p| p.display().to_string()
        ),
        chain.name,
        chain.segments[1].distal_joint_m.norm(),
        chain.segments[2].distal_joint_m.norm()
    )];
    notes.push(format!(
        "cylinder: double-acting single rod, push p·πD²/4, pull p·π(D²−d²)/4; p(t) = |τ|/(A·|∂L/∂q|)/(1 − loss), loss {}; flow = the filled chamber's A·|L̇|; power = F·L̇/(1 − loss); sizing: rod = {rod_ratio} × bore unless given; catalog: {} ({} cylinders, {} rotary motors)",
        options.loss_fraction,
        catalog.source,
        catalog.cylinders.len(),
        catalog.rotaries.len()
    ));
    notes.push(format!(
        "checks: line of action ≥ {:.1} mm from the joint over the motion and the range of motion, stroke fits the motion and the range of motion, rod buckling (Euler, S = 3.5 unless buckling_safety_factor), pressure ≤ supply; stroke_rom over the joint's range (a cylinder spans one joint: the others do not change its length) (default ranges hip −20…90°, knee 0…110°, ankle −30…20°; range_of_motion_deg in the geometry file)",
        min_arm_m * 1000.0
    ));
    for j in &results {
        notes.push(format!("{}: {}", j.name, j.checks.join("; ")));
    }
    Ok(LegHydraulics {
        joints: results,
        supply_pa: options.supply_pa,
        notes,
    })
}

#[allow(clippy::too_many_arguments)]
fn evaluate(
    act: &Actuator,
    chain: &SagittalChain,
    q: &[[f64; 3]],
    qd: &[[f64; 3]],
    tau: &[[f64; 3]],
    options: &PressureOptions,
    rod_ratio: f64,
    min_arm_m: f64,
    file: &GeometryFile,
    catalog: &CatalogParts,
) -> Result<JointResult, StudyError> {
    let p_eff = options.effective_pa();
    let buckling_safety_factor = file
        .buckling_safety_factor
        .unwrap_or(DEFAULT_BUCKLING_SAFETY_FACTOR);
    match act {
        Actuator::Rotary { joint, name, given } => {
            let peak_torque_nm = tau.iter().map(|t| t[*joint].abs()).fold(0.0, f64::max);
            let need = RotaryActuator::minimum_displacement(peak_torque_nm, p_eff).map_err(hyd)?;
            let mut checks = Vec::new();
            let (motor, source, mass_kg) = match given {
                Some(g) => (*g, "given".to_string(), None),
                None => {
                    let best = catalog
                        .rotaries
                        .iter()
                        .filter_map(|r| rotary_displacement(r).map(|d| (r, d)))
                        .filter(|(_, d)| *d >= need)
                        .min_by(|a, b| a.1.total_cmp(&b.1));
                    match best {
                        Some((r, d)) => (
                            RotaryActuator {
                                displacement_m3_per_rad: d,
                            },
                            format!("catalog: {}", r.part),
                            r.mass.map(|m| m.si()),
                        ),
                        None => (
                            RotaryActuator {
                                displacement_m3_per_rad: need.max(1e-12),
                            },
                            "continuous".to_string(),
                            None,
                        ),
                    }
                }
            };
            let pressure_pa: Vec<f64> = tau
                .iter()
                .map(|t| motor.pressure_pa(t[*joint]) / (1.0 - options.loss_fraction))
                .collect();
            let flow_m3ps: Vec<f64> = qd.iter().map(|w| motor.flow_m3ps(w[*joint])).collect();
            let peak_pressure_pa = pressure_pa.iter().cloned().fold(0.0, f64::max);
            let peak_power_w = tau
                .iter()
                .zip(qd)
                .map(|(t, w)| t[*joint] * w[*joint] / (1.0 - options.loss_fraction))
                .fold(f64::NEG_INFINITY, f64::max);
            checks.push(if peak_pressure_pa <= options.supply_pa * (1.0 + 1e-9) {
                format!("pressure ok ({:.2} MPa)", peak_pressure_pa / 1e6)
            } else {
                format!(
                    "FAIL pressure {:.2} MPa > supply {:.2} MPa",
                    peak_pressure_pa / 1e6,
                    options.supply_pa / 1e6
                )
            });
            Ok(JointResult {
                name: name.clone(),
                kind: "rotary",
                samples: vec![None; q.len()],
                peak_flow_m3ps: flow_m3ps.iter().cloned().fold(0.0, f64::max),
                pressure_pa,
                flow_m3ps,
                summary: None,
                rom: None,
                size: None,
                displacement: Some(motor.displacement_m3_per_rad),
                source,
                mass_kg,
                peak_torque_nm,
                peak_pressure_pa,
                peak_power_w,
                supply_pa_eff: p_eff,
                checks,
            })
        }
        Actuator::Cylinder {
            mount,
            given,
            stroke_m,
            retracted_m,
            dead_m,
            end,
        } => {
            let j = mount.joint;
            let name = mount.mount.name.clone();
            let trial = given.unwrap_or(CylinderSize {
                bore_m: 0.02,
                rod_m: 0.02 * rod_ratio,
            });
            let mut raw = Vec::with_capacity(q.len());
            for (i, ((qi, wi), ti)) in q.iter().zip(qd).zip(tau).enumerate() {
                let s = mount.state(chain, qi, wi, i).map_err(hyd)?;
                raw.push(sample(&trial, options, s, ti[j]));
            }
            let summary = summarize(&raw);
            let range = file
                .range_of_motion_deg
                .as_ref()
                .and_then(|m| m.get(&chain.joints[j].name).copied())
                .unwrap_or_else(|| default_range_deg(&chain.joints[j].name));
            let rom = range_of_motion(
                mount,
                chain,
                &[0.0; 3],
                (range[0].to_radians(), range[1].to_radians()),
                240,
            )
            .map_err(hyd)?;
            let mut checks = Vec::new();
            let min_arm = summary.min_moment_arm_m.min(rom.2);
            if min_arm < min_arm_m {
                checks.push(format!(
                    "FAIL line of action {:.2} mm from the joint (< {:.1} mm): the cylinder loses its lever",
                    min_arm * 1000.0,
                    min_arm_m * 1000.0
                ));
            } else {
                checks.push(format!("moment arm ≥ {:.1} mm", min_arm * 1000.0));
            }
            // The cylinder must reach every length of the motion and of the joint's range.
            let (shortest_m, longest_m) = (
                summary.min_length_m.min(rom.0),
                summary.max_length_m.max(rom.1),
            );
            let span_m = longest_m - shortest_m;
            // Euler buckling at the longest pin-to-pin length the rod can reach.
            let extended_m = match (retracted_m, stroke_m) {
                (Some(r), Some(s)) => r + s,
                _ => longest_m,
            };
            let buckling_n = |sz: &CylinderSize| {
                admissible_buckling_load_n(
                    sz.rod_m,
                    extended_m,
                    *end,
                    buckling_safety_factor,
                    STEEL_YOUNGS_MODULUS_PA,
                )
            };
            let needed_bore = minimum_bore_m(&summary, options, rod_ratio)
                .map_err(hyd)?
                .max(
                    minimum_rod_for_buckling_m(
                        summary.peak_force_push_n,
                        extended_m,
                        *end,
                        buckling_safety_factor,
                        STEEL_YOUNGS_MODULUS_PA,
                    ) / rod_ratio,
                );
            let (size, source, mass_kg) = match given {
                Some(g) => (Some(*g), "given".to_string(), None),
                None if !needed_bore.is_finite() => (None, "none (moment arm 0)".to_string(), None),
                None => {
                    let stroke_need = span_m;
                    let best = catalog
                        .cylinders
                        .iter()
                        .filter_map(|c| {
                            let size = CylinderSize::new(c.bore?.si(), c.rod?.si()).ok()?;
                            let p_ok = c.max_pressure.is_none_or(|p| p.si() >= options.supply_pa);
                            let s_ok = c.stroke.is_none_or(|s| s.si() >= stroke_need);
                            let f_ok = size.extension_force_n(p_eff) >= summary.peak_force_push_n
                                && size.retraction_force_n(p_eff) >= summary.peak_force_pull_n
                                && buckling_n(&size) >= summary.peak_force_push_n;
                            (p_ok && s_ok && f_ok).then_some((c, size))
                        })
                        .min_by(|a, b| a.1.bore_m.total_cmp(&b.1.bore_m));
                    match best {
                        Some((c, size)) => (
                            Some(size),
                            format!("catalog: {}", c.part),
                            c.mass.map(|m| m.si()),
                        ),
                        None => (
                            Some(CylinderSize {
                                bore_m: needed_bore.max(1e-6),
                                rod_m: needed_bore.max(1e-6) * rod_ratio,
                            }),
                            if catalog.cylinders.is_empty() {
                                "continuous (no cylinders in the catalog)".to_string()
                            } else {
                                "continuous (no catalog cylinder fits)".to_string()
                            },
                            None,
                        ),
                    }
                }
            };
            let samples: Vec<CylinderSample> = match size {
                Some(sz) => raw
                    .iter()
                    .map(|s| sample(&sz, options, s.state.clone(), s.torque_nm))
                    .collect(),
                None => raw,
            };
            let summary = summarize(&samples);
            if let Some(stroke) = stroke_m {
                if let Some(dead) = dead_m {
                    if let Err(e) = check_body(&name, shortest_m, *stroke, *dead) {
                        checks.push(format!("FAIL {e}"));
                    }
                }
                match retracted_m {
                    Some(ret) => {
                        let margin = stroke_margin_m(*ret, *stroke, shortest_m, longest_m);
                        checks.push(if margin >= 0.0 {
                            format!("stroke fits (margin {:.1} mm)", margin * 1000.0)
                        } else {
                            format!(
                                "FAIL stroke does not fit ({:.1} mm short)",
                                -margin * 1000.0
                            )
                        });
                    }
                    None => checks.push(if *stroke >= span_m {
                        format!(
                            "stroke {:.1} mm ≥ needed {:.1} mm (motion and range of motion)",
                            stroke * 1000.0,
                            span_m * 1000.0
                        )
                    } else {
                        format!(
                            "FAIL stroke {:.1} mm < needed {:.1} mm (motion and range of motion)",
                            stroke * 1000.0,
                            span_m * 1000.0
                        )
                    }),
                }
            } else if let Some(dead) = dead_m {
                if let Err(e) = check_body(&name, shortest_m, span_m, *dead) {
                    checks.push(format!("FAIL {e}"));
                }
            }
            if let Some(sz) = size {
                let admissible_n = buckling_n(&sz);
                checks.push(if summary.peak_force_push_n <= admissible_n * (1.0 + 1e-9) {
                    format!(
                        "rod buckling ok (push {:.0} N ≤ {:.0} N: Euler, {:?}, {:.0} mm extended, S = {buckling_safety_factor})",
                        summary.peak_force_push_n, admissible_n, end, extended_m * 1000.0
                    )
                } else {
                    format!(
                        "FAIL rod buckling: push {:.0} N > admissible {:.0} N (Euler, {:?}, {:.0} mm extended, S = {buckling_safety_factor})",
                        summary.peak_force_push_n, admissible_n, end, extended_m * 1000.0
                    )
                });
            }
            if size.is_some() {
                checks.push(
                    if summary.peak_pressure_pa <= options.supply_pa * (1.0 + 1e-9) {
                        format!("pressure ok ({:.2} MPa)", summary.peak_pressure_pa / 1e6)
                    } else {
                        format!(
                            "FAIL pressure {:.2} MPa > supply {:.2} MPa",
                            summary.peak_pressure_pa / 1e6,
                            options.supply_pa / 1e6
                        )
                    },
                );
            }
            let pressure_pa = samples.iter().map(|s| s.pressure_pa).collect();
            let flow_m3ps = samples.iter().map(|s| s.supply_flow_m3ps).collect();
            Ok(JointResult {
                name,
                kind: "cylinder",
                peak_torque_nm: samples
                    .iter()
                    .map(|s| s.torque_nm.abs())
                    .fold(0.0, f64::max),
                peak_pressure_pa: summary.peak_pressure_pa,
                peak_flow_m3ps: summary.peak_supply_flow_m3ps,
                peak_power_w: summary.peak_power_w,
                supply_pa_eff: p_eff,
                samples: samples.into_iter().map(Some).collect(),
                pressure_pa,
                flow_m3ps,
                summary: Some(summary),
                rom: Some(rom),
                size,
                displacement: None,
                source,
                mass_kg,
                checks,
            })
        }
    }
}

impl crate::study::Prepared {
    /// Hydraulic actuators on hip, knee and ankle for the study's joint torques (its
    /// exoskeleton worn), and those torques (N·m per stride sample).
    pub fn hydraulic(
        &self,
        inputs: &LegInputs,
        catalog: &Catalog,
    ) -> Result<(LegHydraulics, Vec<[f64; 3]>), StudyError> {
        let exo = self.exoskeleton.as_ref().map(|e| &e.exoskeleton);
        let tau = self.joint_torques(exo)?;
        let chain = self.leg_with(exo)?;
        let [q, qd, _] = self.joint_kinematics();
        let leg = evaluate_leg(&chain, &q, &qd, &tau, inputs, catalog, &[0, 1, 2])?;
        Ok((leg, tau))
    }
}

/// The demand a hydraulic design sizes for, computed once: the design joints' profiles
/// (assistance fraction and safety factor applied, the exoskeleton's frame and payload on the
/// model, no actuator masses), their torques per sample (hip, knee, ankle) and the leg worn.
pub struct HydraulicDemand {
    /// One per design joint, in the design's order.
    pub profiles: Vec<exoforge_core::sizing::JointProfile>,
    tau: Vec<[f64; 3]>,
    chain: SagittalChain,
}

impl crate::design::DesignModel {
    /// The demand of [`HydraulicDemand`].
    pub fn hydraulic_demand(&self) -> Result<HydraulicDemand, StudyError> {
        let exo = self.exo_with(&vec![None; self.joints.len()]);
        let profiles = self.profiles(&self.torques(Some(&exo))?)?;
        let n = self.prepared.cycle.len();
        let mut tau = vec![[0.0; 3]; n];
        for (j, p) in self.joints.iter().zip(&profiles) {
            for (i, t) in p.torque_nm.iter().enumerate().take(n) {
                tau[i][j.index] = *t;
            }
        }
        let chain = self.prepared.leg_with(Some(&exo))?;
        Ok(HydraulicDemand {
            profiles,
            tau,
            chain,
        })
    }

    /// Hydraulic actuators for the design joints' `demand`.
    pub fn hydraulic(
        &self,
        demand: &HydraulicDemand,
        inputs: &LegInputs,
        catalog: &Catalog,
    ) -> Result<LegHydraulics, StudyError> {
        let [q, qd, _] = self.prepared.joint_kinematics();
        let joints: Vec<usize> = self.joints.iter().map(|j| j.index).collect();
        evaluate_leg(
            &demand.chain,
            &q,
            &qd,
            &demand.tau,
            inputs,
            catalog,
            &joints,
        )
    }
}
