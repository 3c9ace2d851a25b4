//! Rotary hydraulic actuators (vane motors): torque τ = p·D_r, flow Q = D_r·|ω|, with D_r the
//! displacement per radian (m³/rad). Otten et al., LIMPACT, sec. II-E: a rotary vane motor of
//! 50 N·m at 8 MPa, i.e. D_r = 50 / 8·10⁶ = 6.25·10⁻⁶ m³/rad.

use super::{positive, HydraulicsError};

/// LIMPACT vane motor: 50 N·m at 8 MPa (Otten et al., sec. II-E).
pub const LIMPACT_TORQUE_NM: f64 = 50.0;
/// The pressure of [`LIMPACT_TORQUE_NM`] (Pa).
pub const LIMPACT_PRESSURE_PA: f64 = 8.0e6;

/// A rotary hydraulic actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotaryActuator {
    /// Displacement per radian (m³/rad).
    pub displacement_m3_per_rad: f64,
}

impl RotaryActuator {
    /// Checks the displacement is positive and finite.
    pub fn new(displacement_m3_per_rad: f64) -> Result<Self, HydraulicsError> {
        positive("displacement_m3_per_rad", displacement_m3_per_rad)?;
        Ok(Self {
            displacement_m3_per_rad,
        })
    }
    /// From a rating: torque (N·m) at pressure (Pa), D_r = τ/p.
    pub fn from_rating(torque_nm: f64, pressure_pa: f64) -> Result<Self, HydraulicsError> {
        positive("torque_Nm", torque_nm)?;
        positive("pressure_Pa", pressure_pa)?;
        Self::new(torque_nm / pressure_pa)
    }
    /// The LIMPACT vane motor.
    pub fn limpact() -> Self {
        Self {
            displacement_m3_per_rad: LIMPACT_TORQUE_NM / LIMPACT_PRESSURE_PA,
        }
    }
    /// Torque at a pressure, τ = p·D_r (N·m).
    pub fn torque_nm(&self, pressure_pa: f64) -> f64 {
        pressure_pa * self.displacement_m3_per_rad
    }
    /// Pressure for a torque, p = |τ|/D_r (Pa).
    pub fn pressure_pa(&self, torque_nm: f64) -> f64 {
        torque_nm.abs() / self.displacement_m3_per_rad
    }
    /// Flow at a joint speed, Q = D_r·|ω| (m³/s).
    pub fn flow_m3ps(&self, angular_velocity_radps: f64) -> f64 {
        self.displacement_m3_per_rad * angular_velocity_radps.abs()
    }
    /// Smallest displacement delivering `peak_torque_nm` at `pressure_pa` (m³/rad).
    pub fn minimum_displacement(
        peak_torque_nm: f64,
        pressure_pa: f64,
    ) -> Result<f64, HydraulicsError> {
        positive("pressure_Pa", pressure_pa)?;
        Ok(peak_torque_nm.abs() / pressure_pa)
    }
}
