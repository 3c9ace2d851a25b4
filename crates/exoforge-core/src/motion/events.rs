//! Gait events from the vertical ground reaction: heel strike where the force rises through a
//! threshold, toe off where it falls through it, with a Schmitt-trigger band and minimum
//! durations that reject noise.
//!
//! Rule ([`EventDetector::contacts`]):
//! 1. A contact begins once the force reaches `threshold_n + hysteresis_n` and ends once it
//!    falls below `threshold_n − hysteresis_n` (the band rejects chatter around the threshold).
//! 2. The event time is where the force crosses `threshold_n` itself — the last crossing before
//!    the band was left — by linear interpolation between the two samples around it, so an
//!    event lies within one sample of the first sample past the threshold.
//! 3. Gaps (swing or flight) shorter than `min_gap_s` are bridged (a force dropout during
//!    stance), then contacts shorter than `min_contact_s` are dropped (a spike in swing).
//! 4. A contact under way at the first sample has no heel strike, one under way at the last
//!    sample no toe off: only observed crossings become events.
//!
//! Defaults: 20 N threshold (a common choice for force-plate events; it reproduces the event
//! times listed for the OpenSim example trials), ±5 N band, 50 ms minimum contact and gap.

use super::filter::{check_finite, check_times, SignalError};
use super::{GaitEvent, GaitEventKind, Motion, Side};

/// Threshold event detection on a vertical ground-reaction force; see the module documentation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventDetector {
    /// Vertical force (N) whose crossing marks heel strike (rising) and toe off (falling).
    pub threshold_n: f64,
    /// Half-width (N) of the Schmitt-trigger band around the threshold; 0 ≤ band < threshold.
    pub hysteresis_n: f64,
    /// Contacts shorter than this (s) are rejected as noise.
    pub min_contact_s: f64,
    /// Gaps shorter than this (s) between two contacts are bridged.
    pub min_gap_s: f64,
}

impl Default for EventDetector {
    fn default() -> Self {
        Self {
            threshold_n: 20.0,
            hysteresis_n: 5.0,
            min_contact_s: 0.05,
            min_gap_s: 0.05,
        }
    }
}

/// One foot contact: `start_s` is the heel strike, `end_s` the toe off; `None` when the contact
/// was already under way at the first sample or still under way at the last.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Heel-strike time (s), if the contact starts within the data.
    pub start_s: Option<f64>,
    /// Toe-off time (s), if the contact ends within the data.
    pub end_s: Option<f64>,
}

impl EventDetector {
    fn check(&self) -> Result<(), SignalError> {
        if !(self.threshold_n.is_finite() && self.threshold_n > 0.0) {
            return Err(SignalError::parameter(
                "threshold_n",
                self.threshold_n,
                "a positive force",
            ));
        }
        if !(self.hysteresis_n.is_finite()
            && self.hysteresis_n >= 0.0
            && self.hysteresis_n < self.threshold_n)
        {
            return Err(SignalError::parameter(
                "hysteresis_n",
                self.hysteresis_n,
                format!("0 or more and below the threshold {} N", self.threshold_n),
            ));
        }
        for (name, v) in [
            ("min_contact_s", self.min_contact_s),
            ("min_gap_s", self.min_gap_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SignalError::parameter(name, v, "a duration of 0 s or more"));
            }
        }
        Ok(())
    }

    /// The contacts of one foot from its vertical force `vertical_force_n` (N, up positive) at
    /// `times` (finite, strictly increasing).
    pub fn contacts(
        &self,
        times: &[f64],
        vertical_force_n: &[f64],
    ) -> Result<Vec<Contact>, SignalError> {
        self.check()?;
        check_times(times, 2)?;
        if vertical_force_n.len() != times.len() {
            return Err(SignalError::Length {
                found: vertical_force_n.len(),
                expected: times.len(),
            });
        }
        check_finite(vertical_force_n)?;
        let (t, f, thr) = (times, vertical_force_n, self.threshold_n);
        let (on_level, off_level) = (thr + self.hysteresis_n, thr - self.hysteresis_n);
        let crossing =
            |j: usize| t[j - 1] + (thr - f[j - 1]) / (f[j] - f[j - 1]) * (t[j] - t[j - 1]);
        let mut contacts = Vec::new();
        let mut on = f[0] >= thr;
        let mut current = Contact {
            start_s: None,
            end_s: None,
        };
        let mut last_switch = 0;
        for i in 1..f.len() {
            if !on && f[i] >= on_level {
                // Last upward crossing of the threshold since the previous switch (f[last] < thr).
                let j = (last_switch + 1..=i)
                    .rev()
                    .find(|&j| f[j - 1] < thr && f[j] >= thr)
                    .unwrap_or(i);
                current = Contact {
                    start_s: Some(crossing(j)),
                    end_s: None,
                };
                (on, last_switch) = (true, i);
            } else if on && f[i] < off_level {
                let j = (last_switch + 1..=i)
                    .rev()
                    .find(|&j| f[j - 1] >= thr && f[j] < thr)
                    .unwrap_or(i);
                current.end_s = Some(crossing(j));
                contacts.push(current);
                (on, last_switch) = (false, i);
            }
        }
        if on {
            contacts.push(current);
        }
        // Bridge short gaps, then drop short contacts (both only where both ends were seen).
        let mut bridged: Vec<Contact> = Vec::with_capacity(contacts.len());
        for c in contacts {
            match (bridged.last_mut(), c.start_s) {
                (Some(prev), Some(start))
                    if prev.end_s.is_some_and(|end| start - end < self.min_gap_s) =>
                {
                    prev.end_s = c.end_s
                }
                _ => bridged.push(c),
            }
        }
        bridged.retain(
            |c| !matches!((c.start_s, c.end_s), (Some(s), Some(e)) if e - s < self.min_contact_s),
        );
        Ok(bridged)
    }

    /// Heel strikes and toe offs of `side` from its vertical force, in time order.
    pub fn detect(
        &self,
        times: &[f64],
        vertical_force_n: &[f64],
        side: Side,
    ) -> Result<Vec<GaitEvent>, SignalError> {
        let mut events = Vec::new();
        for c in self.contacts(times, vertical_force_n)? {
            if let Some(time_s) = c.start_s {
                events.push(GaitEvent {
                    side,
                    kind: GaitEventKind::HeelStrike,
                    time_s,
                });
            }
            if let Some(time_s) = c.end_s {
                events.push(GaitEvent {
                    side,
                    kind: GaitEventKind::ToeOff,
                    time_s,
                });
            }
        }
        Ok(events)
    }

    /// The events of every ground-reaction track of `motion` (vertical = y component), sorted
    /// by time. Errors name the track (`grf_force_r`, `grf_force_l`).
    pub fn detect_motion(&self, motion: &Motion) -> Result<Vec<GaitEvent>, SignalError> {
        let mut events = Vec::new();
        for track in &motion.ground {
            let vertical: Vec<f64> = track.force_n.iter().map(|f| f[1]).collect();
            let channel = format!("grf_force{}", track.side.suffix());
            events.extend(
                self.detect(&motion.time_s, &vertical, track.side)
                    .map_err(|e| e.in_channel(&channel))?,
            );
        }
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        Ok(events)
    }
}

/// The strides of `side`: consecutive heel strikes (start, end), in time order.
pub fn strides(events: &[GaitEvent], side: Side) -> Vec<(f64, f64)> {
    let mut strikes: Vec<f64> = events
        .iter()
        .filter(|e| e.side == side && e.kind == GaitEventKind::HeelStrike)
        .map(|e| e.time_s)
        .collect();
    strikes.sort_by(f64::total_cmp);
    strikes.windows(2).map(|w| (w[0], w[1])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chatter_inside_the_band_is_one_contact() {
        let t: Vec<f64> = (0..12).map(|i| i as f64 * 0.1).collect();
        let f = [
            0.0, 19.0, 21.0, 18.0, 22.0, 300.0, 300.0, 300.0, 21.0, 19.0, 16.0, 0.0,
        ];
        let c = EventDetector {
            min_contact_s: 0.0,
            min_gap_s: 0.0,
            ..Default::default()
        }
        .contacts(&t, &f)
        .unwrap();
        assert_eq!(c.len(), 1, "{c:?}");
        // Last upward crossing before 25 N: between samples 3 (18 N) and 4 (22 N).
        assert!((c[0].start_s.unwrap() - 0.35).abs() < 1e-12);
        // Last downward crossing before 15 N: between samples 8 (21 N) and 9 (19 N).
        assert!((c[0].end_s.unwrap() - 0.85).abs() < 1e-12);
    }
}
