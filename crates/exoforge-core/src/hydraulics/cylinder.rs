//! Double-acting single-rod cylinder: forces, required pressure, flow, power, stroke, checks
//! and bore sizing over a motion.
//!
//! Bore D, rod d, cap (full) area A_c = πD²/4, annulus area A_a = π(D² − d²)/4
//! (Glowinski et al. 2020, eq. 4). At pressure p the cylinder pushes with F = p·A_c (extending)
//! and pulls with F = p·A_a (retracting). At joint angle q it gives the joint torque
//! τ = F·∂L/∂q (see [`super::geometry`]), so the pressure needed for a torque τ is
//!
//! p = |τ| / (A·|∂L/∂q|) / (1 − loss),
//!
//! with A = A_c when the required force F = τ/(∂L/∂q) is a push (F > 0) and A = A_a when it is a
//! pull, and `loss` the fraction of the supply pressure lost in valves and lines. The flow into
//! the chamber being filled is Q = A_c·L̇ (extending) or A_a·|L̇| (retracting), and the hydraulic
//! power of the loaded chamber is P = p·A·L̇ (+ = the pump delivers work).

use super::geometry::{CylinderState, ResolvedMount};
use super::{positive, HydraulicsError};
use crate::template::SagittalChain;
use std::f64::consts::PI;

/// Bore and rod of a double-acting single-rod cylinder (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderSize {
    /// Bore D (m).
    pub bore_m: f64,
    /// Rod diameter d (m), below the bore.
    pub rod_m: f64,
}

impl CylinderSize {
    /// Checks 0 < rod < bore (finite).
    pub fn new(bore_m: f64, rod_m: f64) -> Result<Self, HydraulicsError> {
        positive("bore_m", bore_m)?;
        positive("rod_m", rod_m)?;
        if rod_m >= bore_m {
            return Err(HydraulicsError::Invalid {
                what: "rod_m".into(),
                value: rod_m,
                allowed: format!("must be smaller than the bore ({bore_m} m)"),
            });
        }
        Ok(Self { bore_m, rod_m })
    }
    /// Cap-side area πD²/4 (m²).
    pub fn cap_area_m2(&self) -> f64 {
        PI * self.bore_m * self.bore_m / 4.0
    }
    /// Rod-side (annulus) area π(D² − d²)/4 (m²).
    pub fn annulus_area_m2(&self) -> f64 {
        PI * (self.bore_m * self.bore_m - self.rod_m * self.rod_m) / 4.0
    }
    /// Extending force p·πD²/4 (N).
    pub fn extension_force_n(&self, pressure_pa: f64) -> f64 {
        pressure_pa * self.cap_area_m2()
    }
    /// Retracting force p·π(D² − d²)/4 (N).
    pub fn retraction_force_n(&self, pressure_pa: f64) -> f64 {
        pressure_pa * self.annulus_area_m2()
    }
}

/// Pressure options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureOptions {
    /// Supply pressure (Pa).
    pub supply_pa: f64,
    /// Fraction of the supply lost between pump and chamber, 0 ≤ loss < 1.
    pub loss_fraction: f64,
}

impl PressureOptions {
    /// Checks supply > 0 (finite) and 0 ≤ loss < 1.
    pub fn new(supply_pa: f64, loss_fraction: f64) -> Result<Self, HydraulicsError> {
        positive("pressure_Pa", supply_pa)?;
        if !(loss_fraction.is_finite() && (0.0..1.0).contains(&loss_fraction)) {
            return Err(HydraulicsError::Invalid {
                what: "pressure_loss_fraction".into(),
                value: loss_fraction,
                allowed: "must be 0 ≤ loss < 1".into(),
            });
        }
        Ok(Self {
            supply_pa,
            loss_fraction,
        })
    }
    /// Pressure available at the chamber (Pa): supply × (1 − loss).
    pub fn effective_pa(&self) -> f64 {
        self.supply_pa * (1.0 - self.loss_fraction)
    }
}

/// One sample of a cylinder over a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct CylinderSample {
    /// Length, rate and moment arm of the cylinder at this sample.
    pub state: CylinderState,
    /// Joint torque to deliver (N·m, conjugate to the joint angle).
    pub torque_nm: f64,
    /// Cylinder force needed, τ / (∂L/∂q) (N; + = push). Infinite if the moment arm is 0 and
    /// the torque is not.
    pub force_n: f64,
    /// Supply pressure needed (Pa), including losses.
    pub pressure_pa: f64,
    /// Flow into the cap chamber, A_c·L̇ (m³/s; − = out).
    pub cap_flow_m3ps: f64,
    /// Flow into the rod chamber, −A_a·L̇ (m³/s).
    pub rod_flow_m3ps: f64,
    /// Flow the pump supplies to the chamber being filled, max(cap, rod flow) (m³/s).
    pub supply_flow_m3ps: f64,
    /// Hydraulic power p·Q of the loaded chamber, F·L̇/(1 − loss) (W).
    pub power_w: f64,
    /// Torque the cylinder can deliver at this angle at the supply pressure, in the
    /// direction of +q and of −q (N·m, both ≥ 0).
    pub capacity_positive_nm: f64,
    /// Torque the cylinder can deliver in the direction of −q (N·m, ≥ 0).
    pub capacity_negative_nm: f64,
}

/// Required pressure, flows and power of one sample.
pub fn sample(
    size: &CylinderSize,
    options: &PressureOptions,
    state: CylinderState,
    torque_nm: f64,
) -> CylinderSample {
    let r = state.moment_arm_m;
    let force_n = if torque_nm == 0.0 { 0.0 } else { torque_nm / r };
    let area = if force_n >= 0.0 {
        size.cap_area_m2()
    } else {
        size.annulus_area_m2()
    };
    let eff = 1.0 - options.loss_fraction;
    let pressure_pa = force_n.abs() / area / eff;
    let cap_flow_m3ps = size.cap_area_m2() * state.rate_mps;
    let rod_flow_m3ps = -size.annulus_area_m2() * state.rate_mps;
    let push = size.extension_force_n(options.effective_pa()) * r.abs();
    let pull = size.retraction_force_n(options.effective_pa()) * r.abs();
    // A push gives τ = F·r: in the direction of sign(r).
    let (capacity_positive_nm, capacity_negative_nm) =
        if r >= 0.0 { (push, pull) } else { (pull, push) };
    CylinderSample {
        torque_nm,
        force_n,
        pressure_pa,
        cap_flow_m3ps,
        rod_flow_m3ps,
        supply_flow_m3ps: cap_flow_m3ps.max(rod_flow_m3ps),
        power_w: if force_n.is_finite() {
            force_n * state.rate_mps / eff
        } else {
            f64::INFINITY
        },
        capacity_positive_nm,
        capacity_negative_nm,
        state,
    }
}

/// Extremes of a cylinder over a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct CylinderSummary {
    /// Shortest pin-to-pin length (m).
    pub min_length_m: f64,
    /// Longest pin-to-pin length (m).
    pub max_length_m: f64,
    /// max − min length over the motion (m).
    pub stroke_m: f64,
    /// Largest |L̇| (m/s).
    pub peak_rate_mps: f64,
    /// Smallest perpendicular distance from the joint axis to the line of action (m).
    pub min_moment_arm_m: f64,
    /// Largest push force (N, ≥ 0).
    pub peak_force_push_n: f64,
    /// Largest pull force (N, ≥ 0).
    pub peak_force_pull_n: f64,
    /// Largest supply pressure needed (Pa), losses included.
    pub peak_pressure_pa: f64,
    /// Largest supply flow (m³/s).
    pub peak_supply_flow_m3ps: f64,
    /// Largest hydraulic power (W; + = the pump delivers work).
    pub peak_power_w: f64,
    /// Mean of the positive hydraulic power over the samples (W).
    pub mean_positive_power_w: f64,
}

/// Summary of a sample series (non-empty).
pub fn summarize(samples: &[CylinderSample]) -> CylinderSummary {
    let fold = |f: &dyn Fn(&CylinderSample) -> f64, max: bool| {
        samples.iter().map(f).fold(
            if max {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
            |a, b| if max { a.max(b) } else { a.min(b) },
        )
    };
    let min_length_m = fold(&|s| s.state.length_m, false);
    let max_length_m = fold(&|s| s.state.length_m, true);
    CylinderSummary {
        min_length_m,
        max_length_m,
        stroke_m: max_length_m - min_length_m,
        peak_rate_mps: fold(&|s| s.state.rate_mps.abs(), true),
        min_moment_arm_m: fold(&|s| s.state.perpendicular_m, false),
        peak_force_push_n: fold(&|s| s.force_n.max(0.0), true),
        peak_force_pull_n: fold(&|s| (-s.force_n).max(0.0), true),
        peak_pressure_pa: fold(&|s| s.pressure_pa, true),
        peak_supply_flow_m3ps: fold(&|s| s.supply_flow_m3ps, true),
        peak_power_w: fold(&|s| s.power_w, true),
        mean_positive_power_w: samples.iter().map(|s| s.power_w.max(0.0)).sum::<f64>()
            / samples.len() as f64,
    }
}

/// Length range over a joint's range of motion: L at `steps` + 1 evenly spaced angles of the
/// driven joint from `range_rad.0` to `range_rad.1`, the other joints at `q_other`. Returns
/// (min length, max length, min perpendicular moment arm) in m.
pub fn range_of_motion(
    mount: &ResolvedMount,
    chain: &SagittalChain,
    q_other: &[f64],
    range_rad: (f64, f64),
    steps: usize,
) -> Result<(f64, f64, f64), HydraulicsError> {
    let mut q = q_other.to_vec();
    let zero = vec![0.0; q.len()];
    let (mut lo, mut hi, mut arm) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    let steps = steps.max(1);
    for i in 0..=steps {
        q[mount.joint] = range_rad.0 + (range_rad.1 - range_rad.0) * i as f64 / steps as f64;
        let s = mount.state(chain, &q, &zero, i)?;
        lo = lo.min(s.length_m);
        hi = hi.max(s.length_m);
        arm = arm.min(s.perpendicular_m);
    }
    Ok((lo, hi, arm))
}

/// Smallest bore (m) whose cylinder, with rod = `rod_ratio` × bore, delivers every sample's
/// force at the effective pressure: D = max(√(4F_push/(πp)), √(4F_pull/(πp(1 − φ²)))).
pub fn minimum_bore_m(
    summary: &CylinderSummary,
    options: &PressureOptions,
    rod_ratio: f64,
) -> Result<f64, HydraulicsError> {
    if !(rod_ratio.is_finite() && rod_ratio > 0.0 && rod_ratio < 1.0) {
        return Err(HydraulicsError::Invalid {
            what: "rod_to_bore_ratio".into(),
            value: rod_ratio,
            allowed: "must be 0 < ratio < 1".into(),
        });
    }
    let p = options.effective_pa();
    let push = (4.0 * summary.peak_force_push_n / (PI * p)).sqrt();
    let pull = (4.0 * summary.peak_force_pull_n / (PI * p * (1.0 - rod_ratio * rod_ratio))).sqrt();
    Ok(push.max(pull))
}

/// The stroke check: a cylinder of `stroke_m` and pin-to-pin retracted length
/// `retracted_length_m` covers lengths [retracted, retracted + stroke]; returns the smaller
/// margin (m) to the needed range [min, max] (negative = does not fit).
pub fn stroke_margin_m(retracted_length_m: f64, stroke_m: f64, min_m: f64, max_m: f64) -> f64 {
    (min_m - retracted_length_m).min(retracted_length_m + stroke_m - max_m)
}

/// Young's modulus of steel piston rods (Pa): 210 000 N/mm² (Hänchen Hydraulik, technical
/// information, "Buckling"; haenchen-hydraulic.com).
pub const STEEL_YOUNGS_MODULUS_PA: f64 = 210e9;
/// Safety factor on the Euler load: Hänchen gives S = 3 … 5; the middle of the range.
pub const DEFAULT_BUCKLING_SAFETY_FACTOR: f64 = 3.5;

/// How the cylinder's two ends are held: Euler's cases with the buckling-length factor K
/// (L_k = K·L): both pinned (clevis or trunnion at both ends: exoskeleton cylinders) 1, fixed
/// and pinned 0.7, both fixed 0.5, fixed and free 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndCondition {
    /// Both ends pinned (clevis or trunnion): K = 1.
    PinnedPinned,
    /// One end fixed, one pinned: K = 0.7.
    FixedPinned,
    /// Both ends fixed: K = 0.5.
    FixedFixed,
    /// One end fixed, one free: K = 2.
    FixedFree,
}

impl EndCondition {
    /// K of L_k = K·L.
    pub fn length_factor(self) -> f64 {
        match self {
            EndCondition::PinnedPinned => 1.0,
            EndCondition::FixedPinned => 0.7,
            EndCondition::FixedFixed => 0.5,
            EndCondition::FixedFree => 2.0,
        }
    }
}

/// Smallest piston rod (m) whose admissible buckling load
/// ([`admissible_buckling_load_n`]) carries `push_n`: d = (64·F·S·(K·L)² / (π³·E))^¼.
pub fn minimum_rod_for_buckling_m(
    push_n: f64,
    length_m: f64,
    end: EndCondition,
    safety_factor: f64,
    youngs_modulus_pa: f64,
) -> f64 {
    let buckling_length_m = end.length_factor() * length_m;
    (64.0 * push_n * safety_factor * buckling_length_m * buckling_length_m
        / (PI.powi(3) * youngs_modulus_pa))
        .powf(0.25)
}

/// Admissible push force (N) of a piston rod of diameter `rod_m` over pin-to-pin length
/// `length_m` (the cylinder fully extended, taken as a rod of the piston rod's section: the
/// conservative reading of Hänchen's method): F_k = π²·E·I / ((K·L)²·S), I = π·d⁴/64.
pub fn admissible_buckling_load_n(
    rod_m: f64,
    length_m: f64,
    end: EndCondition,
    safety_factor: f64,
    youngs_modulus_pa: f64,
) -> f64 {
    let second_moment_m4 = PI * rod_m.powi(4) / 64.0;
    let buckling_length_m = end.length_factor() * length_m;
    PI * PI * youngs_modulus_pa * second_moment_m4
        / (buckling_length_m * buckling_length_m * safety_factor)
}

/// Checks that a cylinder body fits: the shortest pin-to-pin length must hold the stroke and
/// the dead length (a single-rod cylinder retracted is at least stroke + dead length long).
pub fn check_body(
    cylinder: &str,
    min_length_m: f64,
    stroke_m: f64,
    dead_length_m: f64,
) -> Result<(), HydraulicsError> {
    let needed_m = stroke_m + dead_length_m;
    if needed_m > min_length_m {
        return Err(HydraulicsError::NegativeBody {
            cylinder: cylinder.into(),
            stroke_m,
            dead_length_m,
            needed_m,
            min_length_m,
            margin_m: min_length_m - needed_m,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: a 10 mm steel rod over 0.26 m, both ends pinned, S = 3.5:
    /// I = π·0.01⁴/64 = 4.9087e-10 m⁴; π²·210e9·I / 0.26² = 15 050 N; / 3.5 = 4 300 N.
    #[test]
    fn euler_buckling_load_matches_the_hand_computation() {
        let i = PI * 0.01f64.powi(4) / 64.0;
        assert!((i - 4.908_738_521e-10).abs() < 1e-18);
        let euler = PI * PI * 210e9 * i / (0.26 * 0.26);
        assert!((euler - 15_050.0).abs() < 10.0, "{euler}");
        let f = admissible_buckling_load_n(0.01, 0.26, EndCondition::PinnedPinned, 3.5, 210e9);
        assert!((f - euler / 3.5).abs() < 1e-9);
        // Fixed–free: twice the length, a quarter of the load; fixed–fixed: four times.
        let free = admissible_buckling_load_n(0.01, 0.26, EndCondition::FixedFree, 3.5, 210e9);
        let fixed = admissible_buckling_load_n(0.01, 0.26, EndCondition::FixedFixed, 3.5, 210e9);
        assert!((free - f / 4.0).abs() < 1e-9 && (fixed - 4.0 * f).abs() < 1e-9);
        // The minimum rod for a load is the inverse.
        let d = minimum_rod_for_buckling_m(f, 0.26, EndCondition::PinnedPinned, 3.5, 210e9);
        assert!((d - 0.01).abs() < 1e-12, "{d}");
        // d⁴: twice the rod, sixteen times the load.
        let thick = admissible_buckling_load_n(0.02, 0.26, EndCondition::PinnedPinned, 3.5, 210e9);
        assert!((thick / f - 16.0).abs() < 1e-12);
    }
}
