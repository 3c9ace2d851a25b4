//! The motion of a study: loaded and differentiated once, and exactly one stride chosen.
//!
//! # The stride
//! 1. Two heel strikes of the studied side in the motion's events (from the source, or detected
//!    in its ground reaction): from the first to the second — Winter's trial: frames 28 → 97,
//!    0.987 s (not the 106 frames of the file, which hold about 1.5 strides).
//! 2. Else a motion that is one declared periodic cycle (0–100 % data, the bundled children's
//!    means): the whole cycle.
//! 3. Else the whole recording, said so in the notes.
//!
//! Every output names its stride: start, duration, and which rule chose it.

use crate::error::StudyError;
use exoforge_core::gait::phases::GaitEvents;
use exoforge_core::motion::cycle::TimeScale;
use exoforge_core::motion::{
    fill_derivatives, Differentiation, GaitEvent, GaitEventKind, Motion, Side,
};
use exoforge_io::motions::{load_motion, LoadOptions, LoadedMotion};
use serde::Serialize;
use std::path::PathBuf;

/// Default low-pass cutoff (Hz) of the derivatives: Winter (2009) §3.4 for walking kinematics.
pub const DEFAULT_CUTOFF_HZ: f64 = 6.0;
/// Toe off (% of the stride) assumed for a motion without events: the usual 60 % of walking
/// (Perry & Burnfield 2010, ch. 1).
pub const DEFAULT_TOE_OFF_PCT: f64 = 60.0;

/// Replaying a motion at another cadence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeScaling {
    /// Durations × r.
    Ratio(f64),
    /// From the walking speed it was recorded at to another (m/s).
    WalkingSpeed { from_mps: f64, to_mps: f64 },
}

/// What the user said about the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSpec {
    /// A bundled motion's name (`exoforge motion list`) or a motion file's path.
    pub name_or_path: String,
    /// OpenSim ground-reaction `.mot` and ExternalLoads XML for an OpenSim coordinates file.
    pub grf: Option<PathBuf>,
    pub external_loads: Option<PathBuf>,
    /// Duration of a cycle-normalised motion (s).
    pub cycle_duration_s: Option<f64>,
    pub side: Side,
    /// Low-pass cutoff of the derivatives (Hz); 0 = finite differences of the samples.
    pub cutoff_hz: f64,
    pub time_scaling: Option<TimeScaling>,
    /// Heel strike / toe off (% of the stride) for a motion without events.
    pub heel_strike_pct: Option<f64>,
    pub toe_off_pct: Option<f64>,
}

impl MotionSpec {
    /// A bundled motion or file with the defaults: right side, 6 Hz.
    pub fn named(name_or_path: impl Into<String>) -> Self {
        MotionSpec {
            name_or_path: name_or_path.into(),
            grf: None,
            external_loads: None,
            cycle_duration_s: None,
            side: Side::Right,
            cutoff_hz: DEFAULT_CUTOFF_HZ,
            time_scaling: None,
            heel_strike_pct: None,
            toe_off_pct: None,
        }
    }
}

impl Default for MotionSpec {
    fn default() -> Self {
        MotionSpec::named("winter-walking")
    }
}

/// Which rule chose the stride.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StrideSource {
    HeelStrikes,
    DeclaredCycle,
    WholeRecording,
}

/// Where the stride's toe off (and heel strike) came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventsSource {
    Motion,
    /// Detected from the foot kinematics (the motion had none; [`PreparedMotion::adopt_kinematic_events`]).
    FootKinematics,
    Given,
    Assumed,
}

/// The stride a study evaluates: samples `start_index .. end_index` of the motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stride {
    pub side: Side,
    pub start_index: usize,
    /// One past the last sample.
    pub end_index: usize,
    pub start_s: f64,
    pub duration_s: f64,
    pub source: StrideSource,
    /// Heel strike and toe off as fractions of the stride from its first sample.
    pub events: GaitEvents,
    pub events_source: EventsSource,
}

impl Stride {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.end_index - self.start_index
    }

    /// True for an empty stride (never produced by [`choose_stride`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A sentence for outputs.
    pub fn describe(&self) -> String {
        let rule = match self.source {
            StrideSource::HeelStrikes => "heel strike to heel strike",
            StrideSource::DeclaredCycle => "the motion's declared cycle",
            StrideSource::WholeRecording => {
                "the whole recording (no two heel strikes and no declared cycle)"
            }
        };
        let events = match self.events_source {
            EventsSource::Motion => "from the motion",
            EventsSource::FootKinematics => "from the foot kinematics: the motion has no events",
            EventsSource::Given => "as given",
            EventsSource::Assumed => "assumed: the motion has no events",
        };
        format!(
            "stride: {rule}, samples {}–{} ({} samples), {:.3}–{:.3} s ({:.3} s); heel strike {:.1} %, toe off {:.1} % ({events})",
            self.start_index + 1,
            self.end_index,
            self.len(),
            self.start_s,
            self.start_s + self.duration_s,
            self.duration_s,
            100.0 * self.events.heel_strike,
            100.0 * self.events.toe_off
        )
    }
}

/// The motion loaded, rescaled and differentiated, with its trial subject.
#[derive(Clone, Debug)]
pub struct PreparedMotion {
    pub loaded: LoadedMotion,
    pub stride: Stride,
    pub notes: Vec<String>,
}

impl PreparedMotion {
    /// The differentiated motion (all samples).
    pub fn motion(&self) -> &Motion {
        &self.loaded.motion
    }

    /// Times of the stride's samples (s).
    pub fn stride_time_s(&self) -> &[f64] {
        &self.loaded.motion.time_s[self.stride.start_index..self.stride.end_index]
    }

    /// Gives a motion without events of the studied side `events` detected from its foot
    /// kinematics, and chooses its stride again by the module's rule (a multi-stride recording
    /// is cut at its first two heel strikes). Returns whether they were adopted: a motion with
    /// events of its own keeps them.
    pub fn adopt_kinematic_events(
        &mut self,
        events: &[GaitEvent],
        spec: &MotionSpec,
    ) -> Result<bool, StudyError> {
        let side = self.stride.side;
        let motion = &mut self.loaded.motion;
        if motion.events.iter().any(|e| e.side == side) || !events.iter().any(|e| e.side == side) {
            return Ok(false);
        }
        motion.events = events.to_vec();
        let old = self.stride.describe();
        let mut stride = choose_stride(motion, spec)?;
        if stride.events_source == EventsSource::Motion {
            stride.events_source = EventsSource::FootKinematics;
        }
        let new = stride.describe();
        match self.notes.iter_mut().find(|n| **n == old) {
            Some(note) => *note = new,
            None => self.notes.push(new),
        }
        self.stride = stride;
        Ok(true)
    }
}

fn percent(what: &str, value: f64) -> Result<f64, StudyError> {
    if value.is_finite() && (0.0..100.0).contains(&value) {
        Ok(value / 100.0)
    } else {
        Err(StudyError::input(format!(
            "{what} {value}; allowed: 0 ≤ value < 100 (% of the gait cycle)"
        )))
    }
}

/// Loads, rescales and differentiates the motion and chooses its stride.
pub fn prepare_motion(spec: &MotionSpec) -> Result<PreparedMotion, StudyError> {
    let method = Differentiation::from_cutoff_hz(spec.cutoff_hz).ok_or_else(|| {
        StudyError::input(format!(
            "cutoff {} Hz; allowed: ≥ 0 Hz (0 = no low-pass)",
            spec.cutoff_hz
        ))
    })?;
    let options = LoadOptions {
        cycle_duration_s: spec.cycle_duration_s,
        grf: spec.grf.clone(),
        external_loads: spec.external_loads.clone(),
    };
    let mut loaded = load_motion(&spec.name_or_path, &options)?;
    let motion = &mut loaded.motion;
    if motion.period_s.is_some() && spec.cycle_duration_s.is_none() && !loaded.duration_known {
        return Err(StudyError::input(format!(
            "motion '{}' is cycle-normalised and its source gives no stride duration: give the cycle duration (s) (--cycle-duration-s, cycle_duration_s); velocities need a time base",
            motion.name
        )));
    }
    let mut notes = vec![format!("motion: {} — {}", motion.name, motion.source)];
    notes.extend(loaded.warnings.iter().map(|w| format!("warning: {w}")));
    if spec.cutoff_hz > 0.0 {
        let how = if motion.period_s.is_some() {
            "a periodic cycle: its Fourier series"
        } else {
            "a zero-lag 2nd-order Butterworth filter"
        };
        notes.push(format!(
            "channels without given derivatives low-passed at {} Hz by {how}",
            spec.cutoff_hz
        ));
    }
    fill_derivatives(motion, method)
        .map_err(|e| StudyError::input(format!("motion {}: {e}", motion.name)))?;
    if let Some(scaling) = spec.time_scaling {
        if !motion.ground.is_empty() {
            return Err(StudyError::input(format!(
                "motion '{}' has measured ground reactions: time scaling applies to motions without them (the recorded forces would not match the rescaled motion)",
                motion.name
            )));
        }
        let scale = match scaling {
            TimeScaling::Ratio(r) => TimeScale::new(r),
            TimeScaling::WalkingSpeed { from_mps, to_mps } => {
                TimeScale::from_walking_speed(from_mps, to_mps)
            }
        }
        .map_err(|e| StudyError::input(format!("time scaling: {e}")))?;
        notes.push(format!(
            "time scaled by {:.4}: velocities × {:.4}, accelerations × {:.4}",
            scale.ratio(),
            scale.velocity_factor(),
            scale.acceleration_factor()
        ));
        *motion = scale.apply(motion);
    }
    let stride = choose_stride(motion, spec)?;
    notes.push(stride.describe());
    Ok(PreparedMotion {
        loaded,
        stride,
        notes,
    })
}

/// The stride of the module's rule.
pub fn choose_stride(motion: &Motion, spec: &MotionSpec) -> Result<Stride, StudyError> {
    let n = motion.len();
    if n < 2 {
        return Err(StudyError::input(format!(
            "motion '{}' has {n} samples; at least 2 are needed",
            motion.name
        )));
    }
    let side = spec.side;
    let times_of = |kind: GaitEventKind| -> Vec<f64> {
        let mut t: Vec<f64> = motion
            .events
            .iter()
            .filter(|e| e.side == side && e.kind == kind)
            .map(|e| e.time_s)
            .collect();
        t.sort_by(f64::total_cmp);
        t
    };
    let strikes = times_of(GaitEventKind::HeelStrike);
    let toe_offs = times_of(GaitEventKind::ToeOff);
    let step = (motion.time_s[n - 1] - motion.time_s[0]) / (n - 1) as f64;
    let first_at = |t: f64| motion.time_s.iter().position(|x| *x >= t - 0.25 * step);
    let given = spec.heel_strike_pct.is_some() || spec.toe_off_pct.is_some();
    let given_events = || -> Result<GaitEvents, StudyError> {
        Ok(GaitEvents {
            heel_strike: percent("heel strike", spec.heel_strike_pct.unwrap_or(0.0))?,
            toe_off: percent("toe off", spec.toe_off_pct.unwrap_or(DEFAULT_TOE_OFF_PCT))?,
        })
    };
    let (start_index, end_index, start_s, duration_s, source) =
        match (&strikes[..], motion.period_s) {
            ([a, b, ..], _) if first_at(*a).is_some() => {
                // The stride starts and ends on samples: from the first at the first heel strike to
                // the one at the next (or, when the motion ends before it, the strikes' interval).
                let i0 = first_at(*a).unwrap_or(0);
                let (i1, duration) = match first_at(*b) {
                    Some(i1) => (i1, motion.time_s[i1] - motion.time_s[i0]),
                    None => (n, b - a),
                };
                (
                    i0,
                    i1,
                    motion.time_s[i0],
                    duration,
                    StrideSource::HeelStrikes,
                )
            }
            (_, Some(period)) => (0, n, motion.time_s[0], period, StrideSource::DeclaredCycle),
            _ => (
                0,
                n,
                motion.time_s[0],
                motion.time_s[n - 1] - motion.time_s[0]
                    + (motion.time_s[n - 1] - motion.time_s[n - 2]),
                StrideSource::WholeRecording,
            ),
        };
    if end_index < start_index + 2 {
        return Err(StudyError::input(format!(
            "motion '{}': the stride from {start_s} s holds fewer than 2 samples",
            motion.name
        )));
    }
    let fraction = |t: f64| ((t - start_s) / duration_s).rem_euclid(1.0);
    let in_stride = |t: &&f64| **t >= start_s - 0.25 * step && **t < start_s + duration_s;
    let (events, events_source) = match (
        given,
        strikes.iter().find(in_stride),
        toe_offs.iter().find(in_stride),
    ) {
        (true, _, _) => (given_events()?, EventsSource::Given),
        (false, Some(hs), Some(to)) => (
            GaitEvents {
                heel_strike: fraction(*hs),
                toe_off: fraction(*to),
            },
            EventsSource::Motion,
        ),
        (false, None, Some(to)) if source == StrideSource::DeclaredCycle => (
            GaitEvents {
                heel_strike: 0.0,
                toe_off: fraction(*to),
            },
            EventsSource::Motion,
        ),
        _ => (given_events()?, EventsSource::Assumed),
    };
    if (events.heel_strike - events.toe_off).abs() < 1e-9 {
        return Err(StudyError::input(
            "heel strike and toe off coincide: the stance phase would be empty",
        ));
    }
    Ok(Stride {
        side,
        start_index,
        end_index,
        start_s,
        duration_s,
        source,
        events,
        events_source,
    })
}
