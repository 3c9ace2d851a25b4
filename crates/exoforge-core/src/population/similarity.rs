//! Joint torques of many people over one stride by dynamic similarity: the RNEA runs once per
//! BSP table on a reference person, every person whose leg is an exact scaled copy of the
//! reference's follows by a scaling law.
//!
//! # The law
//! Let a person's leg chain be the reference's with every mass × μ, every length (segment
//! lengths, centres of mass, joint positions) × λ and every moment of inertia × μλ² (a
//! proportional BSP table — de Leva, Dempster — does exactly this with μ = mass ratio and
//! λ = stature ratio), over the same joint angles and timing. The trial's ground reaction is
//! carried over by [`crate::gait::cycle`]'s rule: forces × k (∝ carried mass, so × μ without an
//! exoskeleton), hip trajectory and centre of pressure × s (∝ leg length, so × λ). Then every
//! term of the Newton–Euler recursion scales in one of two ways:
//! - gravity and ground reaction (m·g·r, F·r): × μλ;
//! - inertial and velocity-product terms (m·a·r with a ∝ λ, I·α, m·(ω × v)·r): × μλ².
//!
//! The reference's torques in static mode (q̇ = q̈ = 0: gravity and ground reaction only), τₛ,
//! and the rest, τᵢ = τ_dynamic − τₛ, give any similar person's torques at every sample:
//! τ = μλ·(τₛ + λ·τᵢ). This is an identity of the equations of motion (dimensional analysis),
//! not an approximation: the result equals the person's own RNEA up to rounding (≈ 1e-15
//! relative; tested against it to 1e-12). A person whose chain is not a scaled copy (measured
//! segment lengths, an exoskeleton, armature, a table with non-proportional rules) is detected
//! by comparing every part of the chain and must be evaluated by the full RNEA.

use crate::anthropometry::{segment_parameters, BspTable, Sex, SubjectInput};
use crate::gait::cycle::Cycle;
use crate::gait::phases::{DynamicsMode, LegDynamics};
use crate::template::human::leg_chain;
use crate::template::SagittalChain;

/// Relative tolerance of the similarity check, per quantity (rounding of the chain's
/// construction is ~1e-16); a quantity that is zero in the reference must be below 1e-6 of the
/// reference's scale (stature, mass, mass × stature²) times this.
pub const SIMILARITY_TOLERANCE: f64 = 1e-12;

/// A reference person of one table over one cycle: their chain and torques split into the
/// parts that scale with μλ and μλ² (module docs).
#[derive(Clone, Debug)]
pub struct SimilarReference {
    stature_m: f64,
    mass_kg: f64,
    chain: SagittalChain,
    /// Static torques τₛ per sample: hip, knee, ankle (N·m).
    static_nm: Vec<[f64; 3]>,
    /// τ_dynamic − τₛ per sample (N·m).
    inertial_nm: Vec<[f64; 3]>,
}

/// Stature (m) and body mass (kg) of the reference person (any valid person would do).
pub const REFERENCE_PERSON: (f64, f64) = (1.75, 75.0);

impl SimilarReference {
    /// The reference person of `sex` from `table` over `cycle` (no exoskeleton).
    pub fn new(table: &BspTable, sex: Sex, cycle: &Cycle) -> Result<Self, String> {
        let (stature_m, mass_kg) = REFERENCE_PERSON;
        let params = segment_parameters(table, &SubjectInput::new(sex, stature_m, mass_kg))
            .map_err(|e| e.to_string())?;
        let chain = leg_chain(&params, None).map_err(|e| e.to_string())?;
        let gravity = crate::spatial::Vec3::new(0.0, -crate::model::STANDARD_GRAVITY_MPS2, 0.0);
        let mut leg = LegDynamics::new(&chain, gravity).map_err(|e| e.to_string())?;
        let scaling = cycle.ground_scaling(mass_kg, &chain);
        let mut dynamic = Vec::new();
        cycle.torques_into(&mut leg, scaling, &mut dynamic);
        let mut static_nm = Vec::new();
        let still = Cycle {
            mode: DynamicsMode::Static,
            ..cycle.clone()
        };
        still.torques_into(&mut leg, scaling, &mut static_nm);
        let inertial_nm = dynamic
            .iter()
            .zip(&static_nm)
            .map(|(d, s)| [d[0] - s[0], d[1] - s[1], d[2] - s[2]])
            .collect();
        Ok(SimilarReference {
            stature_m,
            mass_kg,
            chain,
            static_nm,
            inertial_nm,
        })
    }

    /// The ratios (μ, λ) if `chain`, of a person of `stature_m` and `mass_kg`, is this
    /// reference's chain with masses × μ, lengths × λ and inertias × μλ² (to
    /// [`SIMILARITY_TOLERANCE`] of the reference's scale); `None` otherwise.
    pub fn ratios(
        &self,
        chain: &SagittalChain,
        stature_m: f64,
        mass_kg: f64,
    ) -> Option<(f64, f64)> {
        let (mu, lambda) = (mass_kg / self.mass_kg, stature_m / self.stature_m);
        let r = &self.chain;
        let (length, mass) = (self.stature_m, self.mass_kg);
        let close = |x: f64, reference: f64, factor: f64, scale: f64| {
            (x - factor * reference).abs()
                <= SIMILARITY_TOLERANCE * factor * reference.abs().max(1e-6 * scale)
        };
        let joints_same = chain.joints.len() == r.joints.len()
            && chain.joints.iter().zip(&r.joints).all(|(a, b)| {
                a.name == b.name
                    && a.axis_sign == b.axis_sign
                    && a.armature_kgm2 == 0.0
                    && b.armature_kgm2 == 0.0
            });
        if !joints_same || chain.segments.len() != r.segments.len() {
            return None;
        }
        for (s, sr) in chain.segments.iter().zip(&r.segments) {
            if s.parts.len() != sr.parts.len()
                || !(0..3).all(|k| close(s.distal_joint_m[k], sr.distal_joint_m[k], lambda, length))
            {
                return None;
            }
            for (p, pr) in s.parts.iter().zip(&sr.parts) {
                let similar = close(p.mass_kg, pr.mass_kg, mu, mass)
                    && (0..3).all(|k| {
                        close(p.com_m[k], pr.com_m[k], lambda, length)
                            && close(
                                p.inertia_com_kgm2[k],
                                pr.inertia_com_kgm2[k],
                                mu * lambda * lambda,
                                mass * length * length,
                            )
                    });
                if !similar {
                    return None;
                }
            }
        }
        Some((mu, lambda))
    }

    /// The torques of a similar person (ratios from [`SimilarReference::ratios`]) at every
    /// sample into `out` (cleared first): τ = μλ·(τₛ + λ·τᵢ).
    pub fn torques_into(&self, mu: f64, lambda: f64, out: &mut Vec<[f64; 3]>) {
        out.clear();
        let f = mu * lambda;
        out.extend(
            self.static_nm
                .iter()
                .zip(&self.inertial_nm)
                .map(|(s, i)| [0, 1, 2].map(|k| f * (s[k] + lambda * i[k]))),
        );
    }
}
