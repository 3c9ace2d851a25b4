//! Kavalieros et al. (2022), section 4: a joint's motor must offer the peak torque plus one
//! standard deviation ("T_knee = 34 + std. deviation 10 = 44 N·m"), compared with the motor's
//! nominal (max. continuous) torque × the gear ratio (160:1, no efficiency): "1560 mNm … a ratio
//! of 160:1 gives each combination a continuous net torque of …". The paper's SD is over its
//! subjects; for one subject the SD of |T| over the cycle's samples is used here (the reading is
//! stated in `docs/design.md`). Replication only: no speed, inertia, thermal or gearbox check.

use serde::Serialize;

/// Peak |T|, the population standard deviation of |T| over the samples, and their sum.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PeakPlusSd {
    /// Peak |T| over the samples (N·m).
    pub peak_nm: f64,
    /// Population standard deviation of |T| over the samples, √(Σ(|Tᵢ| − mean)²/n) (N·m).
    pub sd_nm: f64,
    /// The paper's requirement, peak + SD (N·m).
    pub requirement_nm: f64,
}

/// The paper's requirement from a torque series (N·m, or the printed N·m + N sums).
pub fn peak_plus_sd(torques: &[f64]) -> PeakPlusSd {
    if torques.is_empty() {
        return PeakPlusSd::default();
    }
    let n = torques.len() as f64;
    let abs = torques.iter().map(|t| t.abs());
    let peak = abs.clone().fold(0.0, f64::max);
    let mean = abs.clone().sum::<f64>() / n;
    let var = abs.map(|a| (a - mean) * (a - mean)).sum::<f64>() / n;
    let sd = var.sqrt();
    PeakPlusSd {
        peak_nm: peak,
        sd_nm: sd,
        requirement_nm: peak + sd,
    }
}

/// The paper's test: nominal torque × ratio ≥ requirement.
pub fn paper_sufficient(nominal_torque_nm: f64, ratio: f64, requirement_nm: f64) -> bool {
    nominal_torque_nm * ratio >= requirement_nm
}
