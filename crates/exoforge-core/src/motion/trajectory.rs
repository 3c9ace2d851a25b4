//! A recorded or generated motion: named coordinate channels on one time base, ground reactions
//! and gait events. Every importer (CSV, OpenSim, C3D, IMU) produces a [`Motion`]; the torque
//! code takes one side's leg out of it.
//!
//! Channel names are Exoforge coordinates with a side suffix where the body has two:
//! `hip_flexion_r`, `knee_flexion_l`, `ankle_dorsiflexion_r`, `shoulder_flexion_r`,
//! `elbow_flexion_l`, `wrist_flexion_r`; unsided: `trunk_flexion` (forward lean of the trunk,
//! positive forward), `pelvis_tilt`. Angles in rad, positive in flexion / dorsiflexion. Positions
//! in m in the lab frame (x forward, y up, z to the right): `hip_x_r`, `hip_y_r` (hip-joint
//! centre), `pelvis_tx`, `pelvis_ty`, `pelvis_tz`.

use serde::Serialize;
use std::collections::BTreeMap;
use thiserror::Error;

/// Body side of a sided channel, contact track or gait event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Right side (suffix `_r`).
    Right,
    /// Left side (suffix `_l`).
    Left,
}

impl Side {
    /// Channel-name suffix: `_r` or `_l`.
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Right => "_r",
            Side::Left => "_l",
        }
    }
}

/// Kind of gait event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GaitEventKind {
    /// Initial contact of the foot.
    HeelStrike,
    /// Last contact of the foot (start of swing).
    ToeOff,
}

/// A gait event of one foot at one time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GaitEvent {
    /// The foot's side.
    pub side: Side,
    /// Heel strike or toe off.
    pub kind: GaitEventKind,
    /// Time of the event (s), on the motion's time base.
    pub time_s: f64,
}

/// Ground reaction acting on one foot, per sample, lab frame: force (N), centre of pressure (m),
/// free moment about the vertical (N·m). A sample without contact has zero force.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroundReactionTrack {
    /// The foot's side.
    pub side: Side,
    /// Ground reaction force on the foot, lab frame (N), one per sample.
    pub force_n: Vec<[f64; 3]>,
    /// Centre of pressure, lab frame (m), one per sample.
    pub cop_m: Vec<[f64; 3]>,
    /// Free moment about the vertical (N·m), one per sample.
    pub free_moment_nm: Vec<f64>,
}

/// A motion: channels on a strictly increasing time base.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Motion {
    /// Name of the motion (used in messages).
    pub name: String,
    /// Provenance: where the data come from.
    pub source: String,
    /// Sample times (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Joint angles (rad) by channel name.
    pub angles_rad: BTreeMap<String, Vec<f64>>,
    /// Positions (m) by channel name.
    pub positions_m: BTreeMap<String, Vec<f64>>,
    /// First time derivatives (rad/s or m/s) of angle and position channels, by the same names,
    /// where known: given by the source or filled by [`super::fill_derivatives`].
    pub velocities: BTreeMap<String, Vec<f64>>,
    /// Second time derivatives (rad/s² or m/s²), likewise.
    pub accelerations: BTreeMap<String, Vec<f64>>,
    /// Ground reaction tracks, one per side that has one.
    pub ground: Vec<GroundReactionTrack>,
    /// Gait events (heel strikes, toe offs) of both sides.
    pub events: Vec<GaitEvent>,
    /// Cycle duration (s) when the motion is exactly one periodic cycle whose last sample
    /// precedes the first one by one step.
    pub period_s: Option<f64>,
}

/// Invalid motion data; each names the motion, the channel or sample and the rule.
#[derive(Debug, Error, PartialEq)]
pub enum MotionError {
    /// A time sample not finite or not after the previous one.
    #[error("motion '{motion}': time sample {index} ({} s) is not finite or not after the previous one ({} s): time must strictly increase", crate::number::compact(*value), crate::number::compact(*previous))]
    Time {
        /// Name of the motion.
        motion: String,
        /// Index of the sample.
        index: usize,
        /// The time found (s).
        value: f64,
        /// The previous time (s).
        previous: f64,
    },
    /// A channel whose length differs from the time base.
    #[error(
        "motion '{motion}': channel '{channel}' has {found} samples, the time base {expected}"
    )]
    Length {
        /// Name of the motion.
        motion: String,
        /// Name of the channel.
        channel: String,
        /// Samples in the channel.
        found: usize,
        /// Samples in the time base.
        expected: usize,
    },
    /// A non-finite value in a channel.
    #[error("motion '{motion}': channel '{channel}' sample {index} is {}: every value must be finite", crate::number::compact(*value))]
    NotFinite {
        /// Name of the motion.
        motion: String,
        /// Name of the channel.
        channel: String,
        /// Index of the sample.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// Fewer samples than needed.
    #[error("motion '{motion}': {found} samples; at least {needed} are needed")]
    TooShort {
        /// Name of the motion.
        motion: String,
        /// Samples given.
        found: usize,
        /// Samples needed.
        needed: usize,
    },
}

impl Motion {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Samples of angle channel `channel` (rad), if present.
    pub fn angle(&self, channel: &str) -> Option<&[f64]> {
        self.angles_rad.get(channel).map(Vec::as_slice)
    }

    /// Samples of position channel `channel` (m), if present.
    pub fn position(&self, channel: &str) -> Option<&[f64]> {
        self.positions_m.get(channel).map(Vec::as_slice)
    }

    /// Value, velocity and acceleration of an angle or position channel at sample `i`, if the
    /// channel and its derivatives are present and `i` is a sample.
    pub fn coordinate(&self, channel: &str, i: usize) -> Option<[f64; 3]> {
        let q = self
            .angles_rad
            .get(channel)
            .or_else(|| self.positions_m.get(channel))?;
        Some([
            *q.get(i)?,
            *self.velocities.get(channel)?.get(i)?,
            *self.accelerations.get(channel)?.get(i)?,
        ])
    }

    /// Ground reaction track of `side`, if present.
    pub fn ground(&self, side: Side) -> Option<&GroundReactionTrack> {
        self.ground.iter().find(|g| g.side == side)
    }

    /// Checks the invariants: strictly increasing finite time, every channel as long as the time
    /// base, every value finite, at least 3 samples.
    pub fn validate(&self) -> Result<(), MotionError> {
        let motion = || self.name.clone();
        if self.time_s.len() < 3 {
            return Err(MotionError::TooShort {
                motion: motion(),
                found: self.time_s.len(),
                needed: 3,
            });
        }
        for i in 0..self.time_s.len() {
            let (t, previous) = (
                self.time_s[i],
                if i == 0 {
                    f64::NEG_INFINITY
                } else {
                    self.time_s[i - 1]
                },
            );
            if !t.is_finite() || t <= previous {
                return Err(MotionError::Time {
                    motion: motion(),
                    index: i,
                    value: t,
                    previous,
                });
            }
        }
        let n = self.time_s.len();
        let scalar = self
            .angles_rad
            .iter()
            .chain(&self.positions_m)
            .map(|(k, v)| (k.clone(), v.clone()))
            .chain(
                self.velocities
                    .iter()
                    .map(|(k, v)| (format!("{k} velocity"), v.clone())),
            )
            .chain(
                self.accelerations
                    .iter()
                    .map(|(k, v)| (format!("{k} acceleration"), v.clone())),
            );
        let ground = self.ground.iter().flat_map(|g| {
            let side = g.side.suffix();
            let flat = |xs: &[[f64; 3]]| xs.iter().flatten().copied().collect::<Vec<_>>();
            [
                (format!("grf_force{side}"), flat(&g.force_n)),
                (format!("grf_cop{side}"), flat(&g.cop_m)),
                (format!("grf_free_moment{side}"), g.free_moment_nm.clone()),
            ]
        });
        for (channel, values) in scalar.chain(ground) {
            let per_sample = if channel.starts_with("grf_force") || channel.starts_with("grf_cop") {
                3
            } else {
                1
            };
            if values.len() != n * per_sample {
                return Err(MotionError::Length {
                    motion: motion(),
                    channel,
                    found: values.len() / per_sample,
                    expected: n,
                });
            }
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(MotionError::NotFinite {
                    motion: motion(),
                    channel,
                    index: index / per_sample,
                    value: values[index],
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion() -> Motion {
        let mut m = Motion {
            name: "m".into(),
            time_s: vec![0.0, 0.1, 0.2],
            ..Default::default()
        };
        m.angles_rad
            .insert("hip_flexion_r".into(), vec![0.1, 0.2, 0.3]);
        m
    }

    #[test]
    fn coordinate_outside_the_samples_is_none() {
        let mut m = motion();
        for map in [&mut m.velocities, &mut m.accelerations] {
            map.insert("hip_flexion_r".into(), vec![1.0, 2.0, 3.0]);
        }
        assert_eq!(m.coordinate("hip_flexion_r", 2), Some([0.3, 3.0, 3.0]));
        assert_eq!(m.coordinate("hip_flexion_r", 3), None);
        assert_eq!(m.coordinate("knee_flexion_r", 0), None);
        m.accelerations.get_mut("hip_flexion_r").unwrap().pop();
        assert_eq!(m.coordinate("hip_flexion_r", 2), None);
    }

    #[test]
    fn validation_names_channel_and_sample() {
        assert!(motion().validate().is_ok());
        let mut m = motion();
        m.time_s[2] = 0.1;
        assert!(matches!(
            m.validate(),
            Err(MotionError::Time { index: 2, .. })
        ));
        let mut m = motion();
        m.angles_rad.get_mut("hip_flexion_r").unwrap()[1] = f64::NAN;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("hip_flexion_r") && e.contains("sample 1"), "{e}");
        let mut m = motion();
        m.positions_m.insert("hip_x_r".into(), vec![0.0]);
        assert!(matches!(
            m.validate(),
            Err(MotionError::Length {
                found: 1,
                expected: 3,
                ..
            })
        ));
    }
}
