//! The torque test bench of Otten et al. (2015, §V-A, Fig. 11): one actuator with its output
//! fixed (q = q̇ = 0), its torque loop closed, driven by a torque reference, the measured torque
//! as output — the system whose frequency response gives the torque bandwidth (Table III).

use super::actuator::{Actuator, ActuatorState};
use super::ident::SisoSystem;
use super::sim::{actuator_substeps_for, delay_substeps_for, CommandDelay, SplitMix64};
use super::torque_loop::TorqueLoop;
use super::ControlError;

/// A blocked-output actuator with its torque loop, sampled at the controller rate.
#[derive(Clone, Debug)]
pub struct TorqueBench {
    actuator: Actuator,
    torque_loop: Option<TorqueLoop>,
    x: ActuatorState,
    delay: CommandDelay,
    substeps: usize,
    substep_s: f64,
    noise_nm: f64,
    rng: SplitMix64,
}

impl TorqueBench {
    /// `torque_loop`: the controller (None: open loop, u = reference, for a stiff drive);
    /// sub-steps are chosen as in the simulator (|λ|max h ≤ 1, even count); `noise_nm` is
    /// the standard deviation of white noise on the measured torque. Err if the actuator is
    /// too stiff for the explicit sub-steps or its dead-time buffer too long.
    pub fn new(
        actuator: Actuator,
        torque_loop: Option<TorqueLoop>,
        sample_rate_hz: f64,
        noise_nm: f64,
        seed: u64,
    ) -> Result<Self, ControlError> {
        let period = 1.0 / sample_rate_hz;
        let substeps = actuator_substeps_for(actuator.fastest_mode_rad_per_s(), period, "bench")?;
        let substep_s = period / substeps as f64;
        let delay = CommandDelay::new(
            delay_substeps_for(actuator.delay_s, substep_s, "bench")?,
            0.0,
        );
        Ok(Self {
            actuator,
            torque_loop,
            x: [0.0; 5],
            delay,
            substeps,
            substep_s,
            noise_nm,
            rng: SplitMix64(seed),
        })
    }

    /// Actuator RK4 sub-steps per sample.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// The actuator on the bench.
    pub fn actuator(&self) -> &Actuator {
        &self.actuator
    }
}

impl SisoSystem for TorqueBench {
    fn sample(&mut self, reference: f64) -> f64 {
        let mut measured = self.actuator.measured_torque(&self.x, 0.0);
        if self.noise_nm > 0.0 {
            measured += self.noise_nm * self.rng.gaussian();
        }
        let limit = self.actuator.command_limit();
        let u = match &mut self.torque_loop {
            Some(l) => l.step(reference, measured),
            None => reference.clamp(-limit, limit),
        };
        for s in 0..self.substeps {
            let ud = self.delay.push(u);
            self.actuator.rk4_step(
                &mut self.x,
                ud,
                (0.0, 0.0, 0.0),
                s as f64 * self.substep_s,
                self.substep_s,
                false,
            );
        }
        measured
    }
}
