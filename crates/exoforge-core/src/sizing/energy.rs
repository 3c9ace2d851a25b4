//! Electrical energy a drive draws from the battery over one cycle.
//!
//! At each sample the motor delivers mechanical power P_m = τ_m·ω_m (its operating point,
//! [`crate::sizing::checks::operating_points`]: gear losses and rotor inertia included) and its
//! winding dissipates the copper loss P_cu = I²R with I = τ_m / k_t (terminal resistance at its
//! catalog temperature; iron, friction and driver losses are not modelled). The electrical power
//! at the motor's terminals is P_e = P_m + P_cu. Where P_e < 0 the motor generates; the
//! regeneration rule returns the fraction η_r of it to the battery (η_r = 0: a driver that
//! dissipates braking energy in its shunt resistor, the conservative default; η_r = 1: an ideal
//! bidirectional supply). Energy drawn over the cycle: E = Σ wᵢ·(P_e,ᵢ if P_e,ᵢ ≥ 0 else η_r·P_e,ᵢ),
//! wᵢ the duration sample i stands for.

use serde::Serialize;

/// One drive's energy over one cycle (J) and its peak electrical power (W).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CycleEnergy {
    /// ∫ max(P_m, 0) dt: mechanical energy the motor delivers.
    pub motor_positive_work_j: f64,
    /// ∫ min(P_m, 0) dt (≤ 0): mechanical energy the joint returns to the motor.
    pub motor_negative_work_j: f64,
    /// ∫ I²R dt.
    pub copper_loss_j: f64,
    /// Returned to the battery by the regeneration rule (≥ 0).
    pub regenerated_j: f64,
    /// Drawn from the battery, net of what is regenerated.
    pub drawn_j: f64,
    /// Largest electrical power at the terminals P_e = P_m + P_cu over the samples (W; 0 if
    /// the motor generates at every sample).
    pub peak_electrical_power_w: f64,
}

/// The energy of one drive over a cycle from its motor operating points `(ω_m rad/s, τ_m N·m)`,
/// the durations `weight_s` they stand for, its torque constant (N·m/A), terminal resistance (Ω)
/// and the regeneration efficiency η_r (0–1).
pub fn cycle_energy(
    points: &[(f64, f64)],
    weight_s: &[f64],
    torque_constant_nm_per_a: f64,
    resistance_ohm: f64,
    regeneration_efficiency: f64,
) -> CycleEnergy {
    let mut e = CycleEnergy {
        motor_positive_work_j: 0.0,
        motor_negative_work_j: 0.0,
        copper_loss_j: 0.0,
        regenerated_j: 0.0,
        drawn_j: 0.0,
        peak_electrical_power_w: 0.0,
    };
    for (&(speed_radps, torque_nm), &w) in points.iter().zip(weight_s) {
        let mechanical_w = torque_nm * speed_radps;
        let current_a = torque_nm / torque_constant_nm_per_a;
        let copper_w = current_a * current_a * resistance_ohm;
        let electrical_w = mechanical_w + copper_w;
        if mechanical_w >= 0.0 {
            e.motor_positive_work_j += w * mechanical_w;
        } else {
            e.motor_negative_work_j += w * mechanical_w;
        }
        e.copper_loss_j += w * copper_w;
        if electrical_w >= 0.0 {
            e.drawn_j += w * electrical_w;
        } else {
            let back_j = -w * electrical_w * regeneration_efficiency;
            e.regenerated_j += back_j;
            e.drawn_j -= back_j;
        }
        e.peak_electrical_power_w = e.peak_electrical_power_w.max(electrical_w);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: a driving phase and a braking phase of constant torque and speed.
    #[test]
    fn two_phase_cycle_matches_the_hand_computation() {
        // Phase 1 (0.6 s): ω = 100 rad/s, τ = 0.5 N·m → P_m = 50 W, I = 0.5/0.05 = 10 A,
        // P_cu = 100·0.4 = 40 W, P_e = 90 W. Phase 2 (0.4 s): ω = −100 rad/s, τ = 0.5 N·m →
        // P_m = −50 W, P_cu = 40 W, P_e = −10 W (generating).
        let points: Vec<(f64, f64)> = (0..10)
            .map(|i| if i < 6 { (100.0, 0.5) } else { (-100.0, 0.5) })
            .collect();
        let w = vec![0.1; 10];
        let none = cycle_energy(&points, &w, 0.05, 0.4, 0.0);
        assert!((none.motor_positive_work_j - 30.0).abs() < 1e-12);
        assert!((none.motor_negative_work_j + 20.0).abs() < 1e-12);
        assert!((none.copper_loss_j - 40.0).abs() < 1e-12);
        assert!((none.drawn_j - 54.0).abs() < 1e-12, "{}", none.drawn_j);
        assert_eq!(none.regenerated_j, 0.0);
        assert!((none.peak_electrical_power_w - 90.0).abs() < 1e-12);
        // η_r = 0.5: half of the 4 J generated comes back.
        let half = cycle_energy(&points, &w, 0.05, 0.4, 0.5);
        assert!((half.regenerated_j - 2.0).abs() < 1e-12);
        assert!((half.drawn_j - 52.0).abs() < 1e-12);
        // Energy balance with ideal regeneration: drawn = mechanical net + copper.
        let ideal = cycle_energy(&points, &w, 0.05, 0.4, 1.0);
        let net = ideal.motor_positive_work_j + ideal.motor_negative_work_j + ideal.copper_loss_j;
        assert!((ideal.drawn_j - net).abs() < 1e-12);
    }
}
