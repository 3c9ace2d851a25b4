//! The actuator's demand at one joint over a cycle and the requirements derived from it.

use super::{check_range, SizingError};
use serde::Serialize;

/// What the actuator of one joint must deliver, sample by sample, over one cycle: the joint
/// torque × assistance fraction × safety factor, the joint speed and acceleration, each sample's
/// duration, and the torque needed to hold a static posture.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointProfile {
    /// The joint's name, as the model names it.
    pub joint: String,
    /// Sample times (s), increasing.
    pub time_s: Vec<f64>,
    /// Duration each sample stands for (s); their sum is the cycle duration.
    pub weight_s: Vec<f64>,
    /// Actuator torque at the joint (N·m), assistance and safety factor applied.
    pub torque_nm: Vec<f64>,
    /// Joint angular velocity q̇ (rad/s).
    pub velocity_radps: Vec<f64>,
    /// Joint angular acceleration q̈ (rad/s²).
    pub acceleration_radps2: Vec<f64>,
    /// Actuator torque holding the static posture (N·m, assistance and safety factor applied),
    /// held indefinitely.
    pub hold_torque_nm: f64,
    /// Assistance fraction applied, 0–1 (for the record).
    pub assistance_fraction: f64,
    /// Safety factor applied, 1–10 (for the record).
    pub safety_factor: f64,
    /// The limb's own moment of inertia about the joint (kg·m², everything distal, limb
    /// straight), the yardstick of the reflected-inertia check; `None`: not limited.
    pub limb_inertia_kgm2: Option<f64>,
    /// `false`: the transmission goes slack in swing (cable, clutch), so the wearer never
    /// back-drives the drive and its reflected inertia is reported, not limited.
    pub backdriven_in_swing: bool,
}

impl JointProfile {
    /// From the joint torque τ (N·m, the whole joint's), speed and acceleration per sample:
    /// demand = τ × `assistance_fraction` × `safety_factor` (speeds unscaled). Sample `i` stands
    /// for `t[i+1] − t[i]`; the last one for `period_s − (t[n−1] − t[0])` of a periodic cycle,
    /// else for the step before it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        joint: &str,
        time_s: Vec<f64>,
        joint_torque_nm: &[f64],
        velocity_radps: Vec<f64>,
        acceleration_radps2: Vec<f64>,
        period_s: Option<f64>,
        hold_joint_torque_nm: f64,
        assistance_fraction: f64,
        safety_factor: f64,
    ) -> Result<Self, SizingError> {
        let what = format!("joint '{joint}'");
        check_range(
            &what,
            "assistance_fraction",
            assistance_fraction,
            (0.0..=1.0).contains(&assistance_fraction),
            "0 to 1 (1 = the exoskeleton supplies the whole joint torque)",
        )?;
        check_range(
            &what,
            "safety_factor",
            safety_factor,
            (1.0..=10.0).contains(&safety_factor),
            "1 to 10",
        )?;
        let n = time_s.len();
        if n < 2
            || joint_torque_nm.len() != n
            || velocity_radps.len() != n
            || acceleration_radps2.len() != n
        {
            return Err(SizingError::Invalid {
                what,
                message: format!(
                    "needs at least 2 samples and equal lengths (time {n}, torque {}, velocity {}, acceleration {})",
                    joint_torque_nm.len(),
                    velocity_radps.len(),
                    acceleration_radps2.len()
                ),
            });
        }
        let all = time_s
            .iter()
            .chain(joint_torque_nm)
            .chain(&velocity_radps)
            .chain(&acceleration_radps2)
            .chain([&hold_joint_torque_nm]);
        if all.into_iter().any(|v| !v.is_finite()) {
            return Err(SizingError::Invalid {
                what,
                message: "a time, torque, velocity or acceleration is not finite".into(),
            });
        }
        let mut weight_s = Vec::with_capacity(n);
        for i in 0..n - 1 {
            let dt = time_s[i + 1] - time_s[i];
            if dt <= 0.0 {
                return Err(SizingError::Invalid {
                    what,
                    message: format!("times must increase (sample {i}: {} s)", time_s[i]),
                });
            }
            weight_s.push(dt);
        }
        let last = match period_s {
            Some(t) => t - (time_s[n - 1] - time_s[0]),
            None => weight_s[n - 2],
        };
        if !(last > 0.0 && last.is_finite()) {
            return Err(SizingError::Invalid {
                what,
                message: format!(
                    "period {period_s:?} s does not exceed the span of the samples ({} s)",
                    time_s[n - 1] - time_s[0]
                ),
            });
        }
        weight_s.push(last);
        let k = assistance_fraction * safety_factor;
        Ok(Self {
            joint: joint.to_string(),
            time_s,
            weight_s,
            torque_nm: joint_torque_nm.iter().map(|t| t * k).collect(),
            velocity_radps,
            acceleration_radps2,
            hold_torque_nm: hold_joint_torque_nm * k,
            assistance_fraction,
            safety_factor,
            limb_inertia_kgm2: None,
            backdriven_in_swing: true,
        })
    }

    /// The same demand with the limb's own inertia about the joint (kg·m²) for the
    /// reflected-inertia check (not applied to a drive slack in swing, [`Self::decoupled_in_swing`]).
    pub fn with_limb_inertia(mut self, limb_inertia_kgm2: f64) -> Self {
        self.limb_inertia_kgm2 = Some(limb_inertia_kgm2);
        self
    }

    /// The same demand for a drive whose transmission goes slack in swing (a cable, a clutch):
    /// the reflected-inertia check reports the value without a limit.
    pub fn decoupled_in_swing(mut self) -> Self {
        self.limb_inertia_kgm2 = None;
        self.backdriven_in_swing = false;
        self
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// No samples (never for a profile from [`JointProfile::new`], which needs two).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Cycle duration (s): the sum of the sample durations.
    pub fn duration_s(&self) -> f64 {
        self.weight_s.iter().sum()
    }

    /// The requirements of this demand.
    pub fn requirements(&self) -> Requirements {
        Requirements::of(self)
    }
}

/// Requirements at the joint (output side) over one cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Requirements {
    /// Cycle duration Σ wᵢ (s).
    pub cycle_duration_s: f64,
    /// max |τ| (N·m).
    pub peak_torque_nm: f64,
    /// √(Σ wᵢ τᵢ² / Σ wᵢ), time-weighted (N·m).
    pub rms_torque_nm: f64,
    /// Harmonic Drive's average load torque: (Σ |q̇ᵢ| wᵢ |τᵢ|³ / Σ |q̇ᵢ| wᵢ)^⅓ — a cube mean
    /// weighted by the angle turned; time-weighted where the joint never moves (N·m).
    pub cube_mean_torque_nm: f64,
    /// max |q̇| (rad/s).
    pub peak_speed_radps: f64,
    /// Time-weighted mean |q̇| (rad/s).
    pub mean_speed_radps: f64,
    /// max |τ·q̇| (W).
    pub peak_power_w: f64,
    /// Time-weighted mean |τ·q̇| (W).
    pub mean_abs_power_w: f64,
    /// Time-weighted mean τ·q̇ (W, net; > 0: the actuator delivers energy over the cycle).
    pub mean_power_w: f64,
    /// ∫ max(τ·q̇, 0) dt per cycle (J).
    pub positive_work_j: f64,
    /// ∫ min(τ·q̇, 0) dt per cycle (J, ≤ 0).
    pub negative_work_j: f64,
    /// Torque holding the static posture (N·m).
    pub hold_torque_nm: f64,
}

impl Requirements {
    /// The requirements of `p`: one pass over its samples, each weighted by its duration wᵢ.
    pub fn of(p: &JointProfile) -> Self {
        let mut r = Requirements {
            hold_torque_nm: p.hold_torque_nm,
            ..Default::default()
        };
        let (mut sum_w, mut sum_t2, mut sum_sw, mut sum_st3, mut sum_t3) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut sum_speed, mut sum_abs_p, mut sum_p) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            let (t, w, v) = (p.torque_nm[i], p.weight_s[i], p.velocity_radps[i]);
            let power = t * v;
            let at = t.abs();
            r.peak_torque_nm = r.peak_torque_nm.max(at);
            r.peak_speed_radps = r.peak_speed_radps.max(v.abs());
            r.peak_power_w = r.peak_power_w.max(power.abs());
            sum_w += w;
            sum_t2 += w * t * t;
            sum_t3 += w * at * at * at;
            sum_sw += w * v.abs();
            sum_st3 += w * v.abs() * at * at * at;
            sum_speed += w * v.abs();
            sum_abs_p += w * power.abs();
            sum_p += w * power;
            if power > 0.0 {
                r.positive_work_j += w * power;
            } else {
                r.negative_work_j += w * power;
            }
        }
        r.cycle_duration_s = sum_w;
        r.rms_torque_nm = (sum_t2 / sum_w).sqrt();
        r.cube_mean_torque_nm = if sum_sw > 0.0 {
            (sum_st3 / sum_sw).cbrt()
        } else {
            (sum_t3 / sum_w).cbrt()
        };
        r.mean_speed_radps = sum_speed / sum_w;
        r.mean_abs_power_w = sum_abs_p / sum_w;
        r.mean_power_w = sum_p / sum_w;
        r
    }
}
