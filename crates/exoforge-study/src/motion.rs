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
use exoforge_core::motion::cycle::{normalize_motion, resample_motion, Interpolation, TimeScale};
use exoforge_core::motion::events::strides;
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
    WalkingSpeed {
        /// The walking speed the motion was recorded at (m/s).
        from_mps: f64,
        /// The walking speed to replay it at (m/s).
        to_mps: f64,
    },
}

/// What the user said about the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionSpec {
    /// A bundled motion's name (`exoforge motion list`) or a motion file's path.
    pub name_or_path: String,
    /// OpenSim ground-reaction `.mot` for an OpenSim coordinates file.
    pub grf: Option<PathBuf>,
    /// OpenSim ExternalLoads XML that assigns the `grf` columns to the feet.
    pub external_loads: Option<PathBuf>,
    /// Duration of a cycle-normalised motion (s).
    pub cycle_duration_s: Option<f64>,
    /// The side studied: its events choose the stride.
    pub side: Side,
    /// Low-pass cutoff of the derivatives (Hz); 0 = finite differences of the samples.
    pub cutoff_hz: f64,
    /// Replay at another cadence (motions without measured ground reactions only).
    pub time_scaling: Option<TimeScaling>,
    /// Heel strike (% of the stride, default 0) instead of the motion's events.
    pub heel_strike_pct: Option<f64>,
    /// Toe off (% of the stride, default [`DEFAULT_TOE_OFF_PCT`]) instead of the motion's events.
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
    /// From the studied side's first heel strike to its next.
    HeelStrikes,
    /// The motion is one declared periodic cycle: the whole of it.
    DeclaredCycle,
    /// Neither: the whole recording.
    WholeRecording,
}

/// Where the stride's toe off (and heel strike) came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventsSource {
    /// The motion's own events (from its source or detected in its ground reaction).
    Motion,
    /// Detected from the foot kinematics (the motion had none; [`PreparedMotion::adopt_kinematic_events`]).
    FootKinematics,
    /// Given by the user (heel strike / toe off %).
    Given,
    /// Assumed: heel strike at 0 %, toe off at [`DEFAULT_TOE_OFF_PCT`].
    Assumed,
}

/// The stride a study evaluates: samples `start_index .. end_index` of the motion.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Stride {
    /// The side whose stride it is.
    pub side: Side,
    /// Index of the stride's first sample in the motion.
    pub start_index: usize,
    /// One past the last sample.
    pub end_index: usize,
    /// Time of the first sample (s).
    pub start_s: f64,
    /// The stride's duration (s): heel strike to heel strike, the declared period, or the
    /// recording's span plus one sample interval.
    pub duration_s: f64,
    /// Which rule chose it.
    pub source: StrideSource,
    /// Heel strike and toe off as fractions of the stride from its first sample.
    pub events: GaitEvents,
    /// Where `events` came from.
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
    /// The motion as loaded (rescaled and with every derivative filled), its subject and source.
    pub loaded: LoadedMotion,
    /// The stride the study evaluates.
    pub stride: Stride,
    /// The motion's source, warnings, filter, scaling and stride, in words.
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

/// Shortest sample interval of a motion (s): 100 kHz, the fastest rate resampling accepts;
/// shorter steps make the differentiated velocities and accelerations overflow.
const MIN_TIME_STEP_S: f64 = 1e-5;

/// Largest ground-reaction force magnitude of a motion (N): 20 kN, ten times the weight of a
/// 200 kg person; a larger one is a unit error (a GRF of 1e300 N was scaled to × 0.0000).
const MAX_GROUND_FORCE_N: f64 = 2e4;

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
    if let Some((k, step)) = motion
        .time_s
        .windows(2)
        .map(|w| w[1] - w[0])
        .enumerate()
        .find(|(_, step)| *step < MIN_TIME_STEP_S)
    {
        return Err(StudyError::input(format!(
            "motion '{}': time step {step:e} s between samples {k} and {} (t = {} s); allowed: ≥ {MIN_TIME_STEP_S:e} s (at most 100 kHz, as --resample-hz)",
            motion.name,
            k + 1,
            exoforge_core::number::compact(motion.time_s[k])
        )));
    }
    if motion.period_s.is_some() && spec.cycle_duration_s.is_none() && !loaded.duration_known {
        return Err(StudyError::input(format!(
            "motion '{}' is cycle-normalised and its source gives no stride duration: give the cycle duration (s) (--cycle-duration-s, cycle_duration_s); velocities need a time base",
            motion.name
        )));
    }
    for track in &motion.ground {
        let peak = track.force_n.iter().enumerate().find(|(_, f)| {
            let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
            norm.is_nan() || norm > MAX_GROUND_FORCE_N
        });
        if let Some((k, f)) = peak {
            let side = match track.side {
                exoforge_core::motion::Side::Right => "right",
                exoforge_core::motion::Side::Left => "left",
            };
            return Err(StudyError::input(format!(
                "motion '{}': the {side} foot's ground reaction at t = {} s is [{}, {}, {}] N; allowed: a magnitude of at most {MAX_GROUND_FORCE_N:e} N (check the force unit)",
                motion.name,
                exoforge_core::number::compact(motion.time_s.get(k).copied().unwrap_or(f64::NAN)),
                exoforge_core::number::compact(f[0]),
                exoforge_core::number::compact(f[1]),
                exoforge_core::number::compact(f[2]),
            )));
        }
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

/// How a motion is shown (`motion show`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotionView {
    /// The samples as loaded and differentiated.
    AsRecorded,
    /// Natural cubic splines at a uniform rate (Hz) over the recording.
    Resampled {
        /// Sample rate of the resampled motion (Hz).
        rate_hz: f64,
    },
    /// One gait cycle normalised to `points` samples, 0–100 %.
    OneCycle {
        /// Number of samples over the cycle.
        points: usize,
    },
}

/// `motion` as `view` shows it, with the cycle duration (s) where it is one cycle.
pub fn view_motion(
    motion: &Motion,
    view: MotionView,
    side: Side,
) -> Result<(Motion, Option<f64>), StudyError> {
    match view {
        MotionView::AsRecorded => Ok((motion.clone(), motion.period_s)),
        MotionView::Resampled { rate_hz } => {
            if !(rate_hz.is_finite() && rate_hz > 0.0 && rate_hz <= 100_000.0) {
                return Err(StudyError::input(format!(
                    "--resample-hz {rate_hz}; allowed: 0 < rate ≤ 100000 Hz"
                )));
            }
            let (t0, t1) = (motion.time_s[0], motion.time_s[motion.len() - 1]);
            let points = ((t1 - t0) * rate_hz).floor() as usize + 1;
            let times: Vec<f64> = (0..points).map(|k| t0 + k as f64 / rate_hz).collect();
            let resampled = resample_motion(motion, &times, Interpolation::NaturalCubic)
                .map_err(|e| StudyError::input(format!("motion {}: {e}", motion.name)))?;
            Ok((resampled, motion.period_s))
        }
        MotionView::OneCycle { points } => {
            let (cycle, duration) = one_cycle(motion, points, side)?;
            Ok((cycle, Some(duration)))
        }
    }
}

/// One gait cycle normalised to `points` samples from 0 to 100 %: a periodic motion over its
/// period (the 100 % sample repeats 0 %; progressing positions advance by their mean
/// velocity × T), a trial between the first two heel strikes of `side`. Natural cubic splines.
fn one_cycle(motion: &Motion, points: usize, side: Side) -> Result<(Motion, f64), StudyError> {
    let signal = |e: exoforge_core::motion::filter::SignalError| {
        StudyError::input(format!("motion {}: {e}", motion.name))
    };
    let (start, end, source) = match motion.period_s {
        Some(period) => {
            let t0 = motion.time_s[0];
            let mut m = motion.clone();
            m.time_s.push(t0 + period);
            let wrap = |v: &mut Vec<f64>, advance: f64| v.push(v[0] + advance);
            for v in m.angles_rad.values_mut() {
                wrap(v, 0.0);
            }
            for (name, v) in m.positions_m.iter_mut() {
                let mean_velocity = motion
                    .velocities
                    .get(name)
                    .map_or(0.0, |d| d.iter().sum::<f64>() / d.len() as f64);
                wrap(v, mean_velocity * period);
            }
            for map in [&mut m.velocities, &mut m.accelerations] {
                for v in map.values_mut() {
                    wrap(v, 0.0);
                }
            }
            for g in m.ground.iter_mut() {
                g.force_n.push(g.force_n[0]);
                g.cop_m.push(g.cop_m[0]);
                g.free_moment_nm.push(g.free_moment_nm[0]);
            }
            m.period_s = None;
            (t0, t0 + period, m)
        }
        None => {
            let Some(&(start, end)) = strides(&motion.events, side).first() else {
                return Err(StudyError::input(format!(
                    "motion '{}' has no complete stride of the {side:?} foot (two heel strikes) to normalise; its events: {}",
                    motion.name,
                    motion.events.len()
                )));
            };
            (start, end, motion.clone())
        }
    };
    let cycle = normalize_motion(&source, start, end, points, Interpolation::NaturalCubic)
        .map_err(signal)?;
    Ok((cycle, end - start))
}
