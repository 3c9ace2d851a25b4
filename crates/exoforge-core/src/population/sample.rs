//! A seeded population model: sex, stature and body mass with their correlation.
//!
//! Each subject `i` draws from its own SplitMix64 stream seeded from `(seed, i)`, so subject `i`
//! is the same whatever the number of threads or the order of evaluation.

use super::Subject;
use crate::anthropometry::Sex;
use serde::Serialize;

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny counter-based generator.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator with state `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The stream of subject `index` under `seed`.
    pub fn for_subject(seed: u64, index: u64) -> Self {
        let mut s = SplitMix64(seed ^ 0x5851_F42D_4C95_7F2D);
        let a = s.next_u64();
        SplitMix64(a ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17))
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal pair (Box–Muller).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.next_f64(); // (0, 1]
        let u2 = self.next_f64();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = std::f64::consts::TAU * u2;
        (r * a.cos(), r * a.sin())
    }
}

/// How stature and mass are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Sampling {
    /// Bivariate normal of (stature, ln mass) fitted to the data: log-normal mass, correlated.
    LogNormal,
    /// A data row drawn with replacement (bootstrap): the empirical joint distribution.
    Empirical,
}

/// Smallest body mass of a sampled (adult) subject (kg).
pub const MIN_SAMPLED_MASS_KG: f64 = 20.0;

/// Whether a stature (m) and mass (kg) may be a sampled subject's: the anthropometry's stature
/// range (0.5, 2.5] m and masses from [`MIN_SAMPLED_MASS_KG`] to 400 kg.
pub fn is_plausible(stature_m: f64, mass_kg: f64) -> bool {
    use crate::anthropometry::{MAX_BODY_MASS_KG, MAX_STATURE_M, MIN_STATURE_M};
    stature_m > MIN_STATURE_M
        && stature_m <= MAX_STATURE_M
        && (MIN_SAMPLED_MASS_KG..=MAX_BODY_MASS_KG).contains(&mass_kg)
}

/// Stature and mass data of one sex, and its log-normal fit.
#[derive(Clone, Debug, Serialize)]
pub struct SexModel {
    /// Where the data come from.
    pub source: String,
    /// The (stature m, mass kg) rows, for [`Sampling::Empirical`] (not serialised).
    #[serde(skip)]
    pub rows: Vec<(f64, f64)>,
    /// Number of rows.
    pub n: usize,
    /// Mean stature (m).
    pub stature_mean_m: f64,
    /// Sample standard deviation of stature (m).
    pub stature_sd_m: f64,
    /// Mean of ln(mass / kg).
    pub ln_mass_mean: f64,
    /// Sample standard deviation of ln(mass / kg).
    pub ln_mass_sd: f64,
    /// Correlation of stature and ln mass.
    pub correlation: f64,
}

impl SexModel {
    /// From (stature m, mass kg) rows; at least 3 rows, all positive and finite.
    pub fn fit(source: &str, rows: Vec<(f64, f64)>) -> Result<Self, String> {
        if rows.len() < 3 {
            return Err(format!(
                "{source}: needs at least 3 rows, has {}",
                rows.len()
            ));
        }
        if let Some(i) = rows.iter().position(|&(h, m)| !is_plausible(h, m)) {
            let (h, m) = rows[i];
            return Err(format!(
                "{source}: row {i} has stature {h} m, mass {m} kg; allowed: stature 0.5 to 2.5 m, mass 20 to 400 kg (statures in metres, masses in kilograms)"
            ));
        }
        let n = rows.len() as f64;
        let mh = rows.iter().map(|r| r.0).sum::<f64>() / n;
        let ml = rows.iter().map(|r| r.1.ln()).sum::<f64>() / n;
        let (mut shh, mut sll, mut shl) = (0.0, 0.0, 0.0);
        for (h, m) in &rows {
            let (dh, dl) = (h - mh, m.ln() - ml);
            shh += dh * dh;
            sll += dl * dl;
            shl += dh * dl;
        }
        let (sh, sl) = ((shh / (n - 1.0)).sqrt(), (sll / (n - 1.0)).sqrt());
        Ok(SexModel {
            source: source.to_string(),
            n: rows.len(),
            rows,
            stature_mean_m: mh,
            stature_sd_m: sh,
            ln_mass_mean: ml,
            ln_mass_sd: sl,
            // No spread in one of them (all rows equal): no correlation to speak of.
            correlation: if shh > 0.0 && sll > 0.0 {
                shl / (shh.sqrt() * sll.sqrt())
            } else {
                0.0
            },
        })
    }

    fn draw(&self, rng: &mut SplitMix64, sampling: Sampling) -> (f64, f64) {
        match sampling {
            Sampling::Empirical => {
                let i = (rng.next_f64() * self.rows.len() as f64) as usize;
                self.rows[i.min(self.rows.len() - 1)]
            }
            Sampling::LogNormal => loop {
                let (z1, z2) = rng.normal_pair();
                let r = self.correlation;
                let h = self.stature_mean_m + self.stature_sd_m * z1;
                let l = self.ln_mass_mean + self.ln_mass_sd * (r * z1 + (1.0 - r * r).sqrt() * z2);
                let m = l.exp();
                // Keep draws inside the anthropometry's valid range (a tail of ~1e-9; the fit's
                // rows lie inside it, so a draw is accepted with a fair probability).
                if is_plausible(h, m) {
                    return (h, m);
                }
            },
        }
    }
}

/// The population: one model per sex present and the share of men.
#[derive(Clone, Debug, Serialize)]
pub struct PopulationModel {
    /// Model of the men, if any.
    pub male: Option<SexModel>,
    /// Model of the women, if any.
    pub female: Option<SexModel>,
    /// Probability that a subject is male when both sexes are present.
    pub male_share: f64,
    /// Log-normal fit or bootstrap.
    pub sampling: Sampling,
}

impl PopulationModel {
    /// Checks that at least one sex is given and 0 ≤ `male_share` ≤ 1.
    pub fn new(
        male: Option<SexModel>,
        female: Option<SexModel>,
        male_share: f64,
        sampling: Sampling,
    ) -> Result<Self, String> {
        if male.is_none() && female.is_none() {
            return Err("the population model needs at least one sex".into());
        }
        if !(0.0..=1.0).contains(&male_share) {
            return Err(format!("male share {male_share}; allowed: 0 to 1"));
        }
        Ok(PopulationModel {
            male,
            female,
            male_share,
            sampling,
        })
    }

    /// Subject `index` under `seed`: the same for any thread count.
    pub fn sample(&self, seed: u64, index: u64) -> Subject {
        let mut rng = SplitMix64::for_subject(seed, index);
        let u = rng.next_f64();
        let (sex, model) = match (&self.male, &self.female) {
            (Some(m), Some(f)) => {
                if u < self.male_share {
                    (Sex::Male, m)
                } else {
                    (Sex::Female, f)
                }
            }
            (Some(m), None) => (Sex::Male, m),
            (None, Some(f)) => (Sex::Female, f),
            // Not constructible through `new`; a NaN subject is rejected by `evaluate_subject`.
            (None, None) => return Subject::new(index, Sex::Male, f64::NAN, f64::NAN),
        };
        let (h, m) = model.draw(&mut rng, self.sampling);
        Subject::new(index, sex, h, m)
    }
}
