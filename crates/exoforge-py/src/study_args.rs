//! The study a Python call describes (person, motion, exoskeleton, options), built with the
//! same parsing rules as the CLI's flags, and the calls asked of it: torques, motion loading.

use crate::{detached, input_err, to_json};
use exoforge_study::core::anthropometry::{BspModel, Segment, Sex, TrunkSegmentation};
use exoforge_study::core::gait::phases::DynamicsMode;
use exoforge_study::core::motion::Side;
use exoforge_study::io::motions::bundled_motions;
use exoforge_study::motion::{prepare_motion, MotionSpec, TimeScaling};
use exoforge_study::person::{BspChoice, PersonSpec};
use exoforge_study::{ExoSpec, Study, StudyOptions, TorqueMethod};
use pyo3::prelude::*;
use serde_json::json;
use std::path::PathBuf;

/// A study's inputs, checked as far as they can be without loading a file.
#[pyclass(frozen, module = "exoforge._native")]
pub struct StudyArgs {
    pub study: Study,
}

fn parse_sex(sex: Option<&str>) -> PyResult<Option<Sex>> {
    sex.map(|s| s.parse::<Sex>())
        .transpose()
        .map_err(|e| input_err(format!("sex: {e}")))
}

/// The person: the CLI's `PersonArgs::spec` rules with Python's keyword names.
fn person_spec(
    sex: Option<&str>,
    stature_m: Option<f64>,
    mass_kg: Option<f64>,
    bsp: &str,
    bsp_table: Option<PathBuf>,
    lengths_m: Vec<(String, f64)>,
    trunk: &str,
) -> PyResult<PersonSpec> {
    let trunk = match trunk {
        "single" => TrunkSegmentation::Single,
        "three-part" => TrunkSegmentation::ThreePart,
        other => {
            return Err(input_err(format!(
                "trunk '{other}'; allowed: single, three-part"
            )))
        }
    };
    let lengths_m = lengths_m
        .into_iter()
        .map(|(name, metres)| {
            let segment: Segment = name
                .parse()
                .map_err(|e| input_err(format!("lengths_m '{name}': {e}")))?;
            Ok((segment, metres))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let bsp = match bsp_table {
        Some(path) => BspChoice::File(path),
        None => BspChoice::Bundled(
            bsp.parse::<BspModel>()
                .map_err(|e| input_err(format!("bsp: {e}")))?,
        ),
    };
    Ok(PersonSpec {
        sex: parse_sex(sex)?,
        stature_m,
        body_mass_kg: mass_kg,
        bsp,
        lengths_m,
        trunk,
    })
}

/// The motion: the CLI's `TorquesArgs` rules with Python's keyword names.
#[allow(clippy::too_many_arguments)]
fn motion_spec(
    motion: String,
    side: &str,
    cycle_duration_s: Option<f64>,
    cutoff_hz: f64,
    grf: Option<PathBuf>,
    external_loads: Option<PathBuf>,
    time_scale: Option<f64>,
    walking_speed_mps: Option<(f64, f64)>,
    heel_strike_pct: Option<f64>,
    toe_off_pct: Option<f64>,
) -> PyResult<MotionSpec> {
    let side = match side {
        "right" => Side::Right,
        "left" => Side::Left,
        other => return Err(input_err(format!("side '{other}'; allowed: right, left"))),
    };
    let time_scaling = match (time_scale, walking_speed_mps) {
        (None, None) => None,
        (Some(_), Some(_)) => {
            return Err(input_err("give time_scale or walking_speed_mps, not both"))
        }
        (Some(r), None) => Some(TimeScaling::Ratio(r)),
        (None, Some((from_mps, to_mps))) => Some(TimeScaling::WalkingSpeed { from_mps, to_mps }),
    };
    Ok(MotionSpec {
        grf,
        external_loads,
        cycle_duration_s,
        side,
        cutoff_hz,
        time_scaling,
        heel_strike_pct,
        toe_off_pct,
        ..MotionSpec::named(motion)
    })
}

/// `None`, `"example"` (the bundled example file) or an exoskeleton TOML path.
pub fn exo_spec(exo: Option<PathBuf>) -> ExoSpec {
    match exo {
        None => ExoSpec::None,
        Some(p) if p.as_os_str() == "example" => ExoSpec::Example,
        Some(p) => ExoSpec::File(p),
    }
}

/// `"dynamic"` or `"static"`.
pub fn dynamics_mode(mode: &str) -> PyResult<DynamicsMode> {
    match mode {
        "dynamic" => Ok(DynamicsMode::Dynamic),
        "static" => Ok(DynamicsMode::Static),
        other => Err(input_err(format!(
            "mode '{other}'; allowed: dynamic, static"
        ))),
    }
}

#[pymethods]
impl StudyArgs {
    #[new]
    #[pyo3(signature = (*, sex=None, stature_m=None, mass_kg=None, bsp="de-leva", bsp_table=None,
        lengths_m=Vec::new(), trunk="single", motion="winter-walking".to_string(), side="right",
        cycle_duration_s=None, cutoff_hz=6.0, grf=None, external_loads=None, time_scale=None,
        walking_speed_mps=None, heel_strike_pct=None, toe_off_pct=None, exoskeleton=None,
        mode="dynamic", method="exoforge"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        sex: Option<&str>,
        stature_m: Option<f64>,
        mass_kg: Option<f64>,
        bsp: &str,
        bsp_table: Option<PathBuf>,
        lengths_m: Vec<(String, f64)>,
        trunk: &str,
        motion: String,
        side: &str,
        cycle_duration_s: Option<f64>,
        cutoff_hz: f64,
        grf: Option<PathBuf>,
        external_loads: Option<PathBuf>,
        time_scale: Option<f64>,
        walking_speed_mps: Option<(f64, f64)>,
        heel_strike_pct: Option<f64>,
        toe_off_pct: Option<f64>,
        exoskeleton: Option<PathBuf>,
        mode: &str,
        method: &str,
    ) -> PyResult<Self> {
        let method = match method {
            "exoforge" => TorqueMethod::Exoforge,
            "support-swing" => TorqueMethod::SupportSwing,
            "kavalieros2022" => TorqueMethod::Kavalieros2022,
            other => {
                return Err(input_err(format!(
                    "method '{other}'; allowed: exoforge, support-swing, kavalieros2022"
                )))
            }
        };
        // The paper's equations are static (as the CLI).
        let mode = match method {
            TorqueMethod::Kavalieros2022 => DynamicsMode::Static,
            TorqueMethod::Exoforge | TorqueMethod::SupportSwing => dynamics_mode(mode)?,
        };
        Ok(StudyArgs {
            study: Study {
                person: person_spec(sex, stature_m, mass_kg, bsp, bsp_table, lengths_m, trunk)?,
                exoskeleton: exo_spec(exoskeleton),
                motion: motion_spec(
                    motion,
                    side,
                    cycle_duration_s,
                    cutoff_hz,
                    grf,
                    external_loads,
                    time_scale,
                    walking_speed_mps,
                    heel_strike_pct,
                    toe_off_pct,
                )?,
                options: StudyOptions { mode, method },
                person_flags: None,
            },
        })
    }
}

/// Joint torques over the stride (`exoforge torques`): the study's `TorqueResult` as JSON.
#[pyfunction]
pub fn torques(py: Python<'_>, study: &StudyArgs) -> PyResult<String> {
    let result = detached(py, || study.study.prepare()?.torques())?;
    to_json(&result)
}

/// The motion loaded, differentiated and its stride chosen: name, stride, notes, the stride's
/// times (s) and joint angles (rad).
#[pyfunction]
pub fn motion_load(py: Python<'_>, study: &StudyArgs) -> PyResult<String> {
    let m = detached(py, || prepare_motion(&study.study.motion))?;
    let motion = m.motion();
    let (a, b) = (m.stride.start_index, m.stride.end_index);
    to_json(&json!({
        "name": motion.name,
        "samples": motion.time_s.len(),
        "time_s": motion.time_s,
        "stride": m.stride,
        "stride_time_s": m.stride_time_s(),
        "stride_range": [a, b],
        "notes": m.notes,
    }))
}

/// The bundled motions (`exoforge motion list`): name, subject mass (kg), description, source.
#[pyfunction]
pub fn motion_list() -> PyResult<String> {
    let rows: Vec<_> = bundled_motions()
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "subject_mass_kg": m.subject_mass_kg,
                "description": m.description,
                "source": m.source,
            })
        })
        .collect();
    to_json(&rows)
}
