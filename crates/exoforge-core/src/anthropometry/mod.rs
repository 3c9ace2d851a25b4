//! Body-segment parameters (BSP): length, mass, centre of mass and principal moments of inertia
//! of each body segment from sex, stature and body mass, after a published regression table.
//!
//! Two tables are bundled ([`BspModel`]): de Leva (1996, Zatsiorsky–Seluyanov adjusted to joint
//! centres; male and female) and Dempster as tabulated by Winter (2009) Table 4.1 (sexless).
//! Other tables (children, elderly, other populations) can be built as a [`BspTable`] — the
//! `exoforge-io` crate reads them from CSV. Full documentation of the data, the length ratios
//! and the choices made: `docs/anthropometry.md`.
//!
//! # Computation ([`segment_parameters`])
//!
//! For each segment of the whole-body set (head, trunk or its three parts, and upper arm,
//! forearm, hand, thigh, shank and foot counted twice):
//!
//! - length L: the explicit (measured) length if given, else `fraction_of_stature` × stature;
//! - mass m = mass fraction × body mass × k, where the renormalisation factor
//!   k = 1 / Σ (count × mass fraction) over the whole-body set makes the masses add up to the
//!   body mass exactly (de Leva female fractions sum to 0.9999, so k = 1.0001…); k is reported
//!   in [`SubjectParameters::mass_renormalisation_factor`];
//! - CoM at `com_fraction_from_proximal` × L from the proximal endpoint;
//! - principal moments of inertia about the CoM I = m (r L)², r = radius of gyration fraction.
//!
//! # Inertia axes
//!
//! de Leva gives radii about the sagittal axis (antero-posterior, AP), the transverse axis
//! (medio-lateral, ML) and the longitudinal axis. Flexion/extension — motion in the sagittal
//! plane — rotates about the ML (transverse) axis, so [`SegmentParameters::inertia_ml_kgm2`] is
//! the one for sagittal-plane models. The reading is consistent with the data: a rotation about
//! the AP axis moves the segment's medio-lateral extent, one about the ML axis its
//! antero-posterior extent. The trunk parts are wider than deep and have the larger radius about
//! the AP ("sagittal") axis (male trunk 0.372 vs 0.347, upper trunk 0.716 vs 0.454, lower trunk
//! 0.615 vs 0.551); the head, deeper than wide, has the larger radius about the ML
//! ("transverse") axis (male 0.362 vs 0.376). For the foot, whose longitudinal axis is the
//! heel–toe line, the "sagittal" axis is presumably the vertical one (foot wider than high:
//! 0.257 vs 0.245).
//! Dempster gives a single radius about the CoM:
//! it is used for both the AP and the ML axis, the longitudinal moment is `None` (unknown), and
//! the Dempster trunk, for which no radius is tabulated, has no moments at all (`None`).

mod tables;
#[cfg(test)]
mod tests;

pub use tables::*;

use serde::Serialize;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// Largest accepted stature (m).
pub const MAX_STATURE_M: f64 = 2.5;
/// Smallest accepted stature (m): above it; a small child (the population reader's bound too).
pub const MIN_STATURE_M: f64 = 0.5;
/// Smallest accepted body mass (kg): above it (the population reader's bound too).
pub const MIN_BODY_MASS_KG: f64 = 10.0;
/// Largest accepted body mass (kg).
pub const MAX_BODY_MASS_KG: f64 = 400.0;
/// Accepted range of Σ (count × mass fraction) before renormalisation: a table whose segment set
/// misses a segment or counts one twice is rejected instead of silently rescaled.
pub const MASS_FRACTION_SUM_RANGE: (f64, f64) = (0.98, 1.02);

/// Biological sex of the subject (selects the rows of a sex-specific table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sex {
    /// Male.
    Male,
    /// Female.
    Female,
}

impl Sex {
    /// Lower-case name: `male`, `female`.
    pub fn name(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

impl fmt::Display for Sex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Sex {
    type Err = AnthropometryError;
    /// `male` / `m`, `female` / `f`, case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "male" | "m" => Ok(Sex::Male),
            "female" | "f" => Ok(Sex::Female),
            _ => Err(AnthropometryError::UnknownSex {
                value: s.to_string(),
            }),
        }
    }
}

/// The sex a table row applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RowSex {
    /// Male rows only.
    Male,
    /// Female rows only.
    Female,
    /// Both sexes (a sexless table such as Dempster's).
    Any,
}

impl RowSex {
    /// True if a row of this sex applies to a subject of `sex`.
    pub fn matches(self, sex: Sex) -> bool {
        matches!(
            (self, sex),
            (RowSex::Any, _) | (RowSex::Male, Sex::Male) | (RowSex::Female, Sex::Female)
        )
    }
    /// The code used in CSV tables: `M`, `F`, `any`.
    pub fn code(self) -> &'static str {
        match self {
            RowSex::Male => "M",
            RowSex::Female => "F",
            RowSex::Any => "any",
        }
    }
}

impl fmt::Display for RowSex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for RowSex {
    type Err = AnthropometryError;
    /// `M` / `male`, `F` / `female`, `any`, case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("any") {
            return Ok(RowSex::Any);
        }
        match s.parse::<Sex>() {
            Ok(Sex::Male) => Ok(RowSex::Male),
            Ok(Sex::Female) => Ok(RowSex::Female),
            Err(_) => Err(AnthropometryError::UnknownRowSex {
                value: s.to_string(),
            }),
        }
    }
}

/// A bundled BSP model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BspModel {
    /// de Leva (1996), Zatsiorsky–Seluyanov parameters adjusted to joint centres, by sex.
    DeLeva1996,
    /// Dempster (1955) as tabulated by Winter (2009) Table 4.1, sexless.
    DempsterWinter2009,
}

impl BspModel {
    /// Both bundled models.
    pub const ALL: [BspModel; 2] = [BspModel::DeLeva1996, BspModel::DempsterWinter2009];

    /// Short name, as accepted by `FromStr`: `de-leva`, `dempster`.
    pub fn name(self) -> &'static str {
        match self {
            BspModel::DeLeva1996 => "de-leva",
            BspModel::DempsterWinter2009 => "dempster",
        }
    }

    /// Bibliographic source of the table.
    pub fn source(self) -> &'static str {
        match self {
            BspModel::DeLeva1996 => {
                "de Leva P (1996) Adjustments to Zatsiorsky-Seluyanov's segment inertia \
                 parameters. J Biomech 29(9):1223-1230, Table 4; segment lengths from its mean \
                 lengths / mean stature (male 1741 mm, female 1735 mm)"
            }
            BspModel::DempsterWinter2009 => {
                "Dempster WT (1955) as tabulated by Winter DA (2009) Biomechanics and Motor \
                 Control of Human Movement, 4th ed., Table 4.1; segment lengths from Fig. 4.1 \
                 (Drillis & Contini 1966)"
            }
        }
    }
}

impl fmt::Display for BspModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for BspModel {
    type Err = AnthropometryError;
    /// `de-leva` (also `deleva`, `de_leva`, `de-leva-1996`), `dempster` (also
    /// `dempster-winter-2009`), case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "de-leva" | "deleva" | "de-leva-1996" | "deleva1996" => Ok(BspModel::DeLeva1996),
            "dempster" | "dempster-winter-2009" | "dempster-winter2009" => {
                Ok(BspModel::DempsterWinter2009)
            }
            _ => Err(AnthropometryError::UnknownModel {
                value: s.to_string(),
            }),
        }
    }
}

/// A body segment. Displayed (and serialised) in snake_case: `upper_arm`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Segment {
    /// Head (de Leva VERT–MIDG; Dempster "head neck" C7T1–ear canal). Mass includes the neck.
    Head,
    /// Whole trunk (de Leva SUPR–MIDH; Dempster GTR–SJC).
    Trunk,
    /// de Leva upper trunk SUPR–XYPH (three-part trunk).
    UpperTrunk,
    /// de Leva middle trunk XYPH–OMPH (three-part trunk).
    MiddleTrunk,
    /// de Leva lower trunk OMPH–MIDH (three-part trunk).
    LowerTrunk,
    /// "Torso" SUPR–MIDA of the BMClab file (not in de Leva's Table 4; used by no segmentation).
    Torso,
    /// "Pelvis" MIDA–MIDH of the BMClab file (not in de Leva's Table 4; used by no segmentation).
    Pelvis,
    /// Upper arm (de Leva and Dempster SJC–EJC).
    UpperArm,
    /// Forearm (de Leva EJC–WJC; Dempster EJC–STYL).
    Forearm,
    /// Hand (de Leva WJC–MET3; Dempster WJC–KNU2).
    Hand,
    /// Thigh (de Leva HJC–KJC; Dempster GTR–KJC).
    Thigh,
    /// Shank (Dempster/Winter: "leg").
    Shank,
    /// Foot (de Leva HEEL–TTIP; Dempster LMAL–MT2).
    Foot,
}

impl Segment {
    /// Every segment, in declaration order.
    pub const ALL: [Segment; 13] = [
        Segment::Head,
        Segment::Trunk,
        Segment::UpperTrunk,
        Segment::MiddleTrunk,
        Segment::LowerTrunk,
        Segment::Torso,
        Segment::Pelvis,
        Segment::UpperArm,
        Segment::Forearm,
        Segment::Hand,
        Segment::Thigh,
        Segment::Shank,
        Segment::Foot,
    ];

    /// snake_case name: `upper_arm`.
    pub fn name(self) -> &'static str {
        match self {
            Segment::Head => "head",
            Segment::Trunk => "trunk",
            Segment::UpperTrunk => "upper_trunk",
            Segment::MiddleTrunk => "middle_trunk",
            Segment::LowerTrunk => "lower_trunk",
            Segment::Torso => "torso",
            Segment::Pelvis => "pelvis",
            Segment::UpperArm => "upper_arm",
            Segment::Forearm => "forearm",
            Segment::Hand => "hand",
            Segment::Thigh => "thigh",
            Segment::Shank => "shank",
            Segment::Foot => "foot",
        }
    }

    /// Number of such segments in the body: 2 for the limb segments, 1 otherwise.
    pub fn count_in_body(self) -> u8 {
        match self {
            Segment::UpperArm
            | Segment::Forearm
            | Segment::Hand
            | Segment::Thigh
            | Segment::Shank
            | Segment::Foot => 2,
            _ => 1,
        }
    }
}

impl fmt::Display for Segment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Segment {
    type Err = AnthropometryError;
    /// The snake_case name or the CamelCase / spaced spelling (`upper_arm`, `UpperArm`,
    /// `Upper arm`), case-insensitive.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let key: String = s
            .chars()
            .filter(|c| !matches!(c, ' ' | '_' | '-'))
            .map(|c| c.to_ascii_lowercase())
            .collect();
        Segment::ALL
            .into_iter()
            .find(|seg| seg.name().replace('_', "") == key)
            .ok_or_else(|| AnthropometryError::UnknownSegment {
                value: s.to_string(),
            })
    }
}

/// Parse a table label such as `"Thigh"` or `"Head 2"` into the segment and its endpoint
/// variant (1 when there is no number; a trailing number 1–255 selects an alternative).
pub fn parse_segment_label(label: &str) -> Result<(Segment, u8), AnthropometryError> {
    let trimmed = label.trim();
    if let Some((base, number)) = trimmed.rsplit_once(char::is_whitespace) {
        if !number.is_empty() && number.chars().all(|c| c.is_ascii_digit()) {
            let variant = number
                .parse::<u8>()
                .ok()
                .filter(|&v| v >= 1)
                .ok_or_else(|| AnthropometryError::UnknownSegment {
                    value: label.to_string(),
                })?;
            let segment =
                base.trim()
                    .parse::<Segment>()
                    .map_err(|_| AnthropometryError::UnknownSegment {
                        value: label.to_string(),
                    })?;
            return Ok((segment, variant));
        }
    }
    Ok((trimmed.parse::<Segment>()?, 1))
}

/// Which trunk segments make up the whole-body set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrunkSegmentation {
    /// One trunk segment ([`Segment::Trunk`]).
    #[default]
    Single,
    /// de Leva's upper, middle and lower trunk.
    ThreePart,
}

impl TrunkSegmentation {
    /// The trunk segments of this segmentation.
    pub fn trunk_segments(self) -> &'static [Segment] {
        match self {
            TrunkSegmentation::Single => &[Segment::Trunk],
            TrunkSegmentation::ThreePart => &[
                Segment::UpperTrunk,
                Segment::MiddleTrunk,
                Segment::LowerTrunk,
            ],
        }
    }

    /// The whole-body segment set: head, trunk part(s), then the limb segments (each counted
    /// twice, see [`Segment::count_in_body`]).
    pub fn whole_body_segments(self) -> Vec<Segment> {
        let mut v = vec![Segment::Head];
        v.extend_from_slice(self.trunk_segments());
        v.extend_from_slice(&[
            Segment::UpperArm,
            Segment::Forearm,
            Segment::Hand,
            Segment::Thigh,
            Segment::Shank,
            Segment::Foot,
        ]);
        v
    }
}

/// Segment length as a fraction of stature, with where the ratio comes from.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StatureLengthRule {
    /// Segment length / stature.
    pub fraction_of_stature: f64,
    /// Where the ratio comes from.
    pub source: String,
}

/// One row of a BSP table: one segment (one endpoint definition) for one sex.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentRow {
    /// The segment this row describes.
    pub segment: Segment,
    /// 1 = primary endpoint definition (used by [`segment_parameters`]); 2, 3, … = alternatives.
    pub variant: u8,
    /// Segment name as printed in the source (`"Head 2"`, `"Leg"`).
    pub label: String,
    /// Endpoint from which the CoM is measured (proximal or cranial).
    pub proximal_endpoint: String,
    /// Endpoint at the other end of the segment length (distal or caudal).
    pub distal_endpoint: String,
    /// The sex the row applies to.
    pub sex: RowSex,
    /// Segment mass / body mass, in (0, 1].
    pub mass_fraction_of_body: f64,
    /// CoM distance from `proximal_endpoint` / length, in [0, 1].
    pub com_fraction_from_proximal: f64,
    /// Radius of gyration about the CoM about the antero-posterior (sagittal) axis / length.
    pub rg_ap_fraction: Option<f64>,
    /// Radius of gyration about the CoM about the medio-lateral (transverse, flexion) axis /
    /// length.
    pub rg_ml_fraction: Option<f64>,
    /// Radius of gyration about the CoM about the longitudinal axis / length.
    pub rg_long_fraction: Option<f64>,
    /// Length from stature (used when no explicit length is given).
    pub stature_length: Option<StatureLengthRule>,
}

impl From<&BundledRow> for SegmentRow {
    fn from(r: &BundledRow) -> Self {
        SegmentRow {
            segment: r.segment,
            variant: r.variant,
            label: r.label.to_string(),
            proximal_endpoint: r.proximal_endpoint.to_string(),
            distal_endpoint: r.distal_endpoint.to_string(),
            sex: r.sex,
            mass_fraction_of_body: r.mass_fraction_of_body,
            com_fraction_from_proximal: r.com_fraction_from_proximal,
            rg_ap_fraction: r.rg_ap_fraction,
            rg_ml_fraction: r.rg_ml_fraction,
            rg_long_fraction: r.rg_long_fraction,
            stature_length: None,
        }
    }
}

/// A BSP table: rows for one sex, both sexes, or sexless (`RowSex::Any`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BspTable {
    /// Short name (`de-leva`, `dempster`, or a user table's file name).
    pub name: String,
    /// Bibliographic source or file path.
    pub source: String,
    /// The segment rows.
    pub rows: Vec<SegmentRow>,
}

impl BspTable {
    /// The primary (variant 1) row of `segment` for `sex`: `Ok(None)` if there is none, an error
    /// if more than one row matches.
    pub fn primary_row(
        &self,
        segment: Segment,
        sex: Sex,
    ) -> Result<Option<&SegmentRow>, AnthropometryError> {
        let mut found = self
            .rows
            .iter()
            .filter(|r| r.segment == segment && r.variant == 1 && r.sex.matches(sex));
        let first = found.next();
        let more = found.count();
        if more > 0 {
            return Err(AnthropometryError::AmbiguousSegment {
                table: self.name.clone(),
                segment,
                sex,
                count: more + 1,
            });
        }
        Ok(first)
    }

    /// Check every value of every row (ranges as documented on [`SegmentRow`]).
    pub fn validate(&self) -> Result<(), AnthropometryError> {
        for r in &self.rows {
            let bad = |field: &'static str, value: f64, allowed: &'static str| {
                AnthropometryError::InvalidTableValue {
                    table: self.name.clone(),
                    label: r.label.clone(),
                    sex: r.sex,
                    field,
                    value,
                    allowed,
                }
            };
            let m = r.mass_fraction_of_body;
            if !(m.is_finite() && m > 0.0 && m <= 1.0) {
                return Err(bad("mass_fraction_of_body", m, "(0, 1]"));
            }
            let c = r.com_fraction_from_proximal;
            if !(0.0..=1.0).contains(&c) {
                return Err(bad("com_fraction_from_proximal", c, "[0, 1]"));
            }
            for (field, v) in [
                ("rg_ap_fraction", r.rg_ap_fraction),
                ("rg_ml_fraction", r.rg_ml_fraction),
                ("rg_long_fraction", r.rg_long_fraction),
            ] {
                if let Some(v) = v {
                    if !(0.0..=1.0).contains(&v) {
                        return Err(bad(field, v, "[0, 1]"));
                    }
                }
            }
            if let Some(rule) = &r.stature_length {
                let f = rule.fraction_of_stature;
                if !(f.is_finite() && f > 0.0 && f <= 1.0) {
                    return Err(bad("length_fraction_of_stature", f, "(0, 1]"));
                }
            }
        }
        Ok(())
    }
}

/// The bundled table of `model` for `sex`: the rows of that sex (or sexless rows), with the
/// stature length rules of the model filled in for the primary rows.
pub fn bundled_table(model: BspModel, sex: Sex) -> BspTable {
    let mut table = bundled_table_both_sexes(model);
    table.rows.retain(|r| r.sex.matches(sex));
    table
}

/// The whole bundled table of `model` (both sexes for de Leva), with stature length rules.
pub fn bundled_table_both_sexes(model: BspModel) -> BspTable {
    let rows = match model {
        BspModel::DeLeva1996 => DE_LEVA_1996_ROWS
            .iter()
            .map(|r| {
                let mut row = SegmentRow::from(r);
                row.stature_length = de_leva_length_rule(r);
                row
            })
            .collect(),
        BspModel::DempsterWinter2009 => DEMPSTER_WINTER_2009_ROWS
            .iter()
            .map(|r| {
                let mut row = SegmentRow::from(r);
                row.stature_length = DRILLIS_CONTINI_LENGTH_FRACTIONS
                    .iter()
                    .find(|l| l.segment == r.segment)
                    .map(|l| StatureLengthRule {
                        fraction_of_stature: l.fraction_of_stature,
                        source: l.source.to_string(),
                    });
                row
            })
            .collect(),
    };
    BspTable {
        name: model.name().to_string(),
        source: model.source().to_string(),
        rows,
    }
}

fn de_leva_length_rule(r: &BundledRow) -> Option<StatureLengthRule> {
    if r.variant != 1 {
        return None;
    }
    let l = DE_LEVA_1996_MEAN_LENGTHS.iter().find(|l| {
        l.segment == r.segment
            && l.proximal_endpoint == r.proximal_endpoint
            && l.distal_endpoint == r.distal_endpoint
    })?;
    let (length_mm, stature_mm, sample) = match r.sex {
        RowSex::Male => (l.male_mm, DE_LEVA_1996_MEAN_STATURE_MALE_MM, "male"),
        RowSex::Female => (l.female_mm, DE_LEVA_1996_MEAN_STATURE_FEMALE_MM, "female"),
        RowSex::Any => return None,
    };
    Some(StatureLengthRule {
        fraction_of_stature: length_mm / stature_mm,
        source: format!(
            "de Leva 1996 mean {}-{} length {length_mm} mm (Table 4; docs/anthropometry.md) / \
             mean stature {stature_mm} mm ({sample} sample)",
            l.proximal_endpoint, l.distal_endpoint
        ),
    })
}

/// The subject: sex, stature, body mass, and optionally measured segment lengths.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubjectInput {
    /// Sex of the subject (selects the table rows).
    pub sex: Sex,
    /// Stature (m), in ([`MIN_STATURE_M`], [`MAX_STATURE_M`]].
    pub stature_m: f64,
    /// Body mass (kg), in ([`MIN_BODY_MASS_KG`], [`MAX_BODY_MASS_KG`]].
    pub body_mass_kg: f64,
    /// Measured segment lengths (m), each overriding the stature rule of its segment; each in
    /// (0, stature], at most one per segment.
    pub explicit_lengths_m: Vec<(Segment, f64)>,
    /// Single trunk or de Leva's three-part trunk; default single.
    pub trunk_segmentation: TrunkSegmentation,
}

impl SubjectInput {
    /// A subject with stature rules for every length and a single trunk.
    pub fn new(sex: Sex, stature_m: f64, body_mass_kg: f64) -> Self {
        SubjectInput {
            sex,
            stature_m,
            body_mass_kg,
            explicit_lengths_m: Vec::new(),
            trunk_segmentation: TrunkSegmentation::Single,
        }
    }

    /// Add a measured length (m) for `segment`.
    pub fn with_length_m(mut self, segment: Segment, length_m: f64) -> Self {
        self.explicit_lengths_m.push((segment, length_m));
        self
    }

    /// Use `trunk` for the whole-body segment set.
    pub fn with_trunk_segmentation(mut self, trunk: TrunkSegmentation) -> Self {
        self.trunk_segmentation = trunk;
        self
    }

    /// Check stature and body mass ranges.
    pub fn validate(&self) -> Result<(), AnthropometryError> {
        check_range(
            "stature_m",
            self.stature_m,
            MIN_STATURE_M,
            MAX_STATURE_M,
            "(0.5, 2.5] m",
        )?;
        check_range(
            "body_mass_kg",
            self.body_mass_kg,
            MIN_BODY_MASS_KG,
            MAX_BODY_MASS_KG,
            "(10, 400] kg",
        )?;
        for (i, &(segment, length)) in self.explicit_lengths_m.iter().enumerate() {
            if !(length.is_finite() && length > 0.0 && length <= self.stature_m) {
                return Err(AnthropometryError::OutOfRange {
                    field: format!("explicit_lengths_m[{segment}]"),
                    value: length,
                    allowed: format!("(0, stature_m = {}] m", self.stature_m),
                });
            }
            if self.explicit_lengths_m[..i]
                .iter()
                .any(|&(s, _)| s == segment)
            {
                return Err(AnthropometryError::DuplicateExplicitLength { segment });
            }
        }
        Ok(())
    }
}

/// min < value ≤ max.
fn check_range(
    field: &str,
    value: f64,
    min: f64,
    max: f64,
    allowed: &str,
) -> Result<(), AnthropometryError> {
    if value.is_finite() && value > min && value <= max {
        Ok(())
    } else {
        Err(AnthropometryError::OutOfRange {
            field: field.to_string(),
            value,
            allowed: format!("{allowed}, finite"),
        })
    }
}

/// Parameters of one segment of the subject. For a limb segment (count 2) the values are those
/// of one side.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentParameters {
    /// The segment.
    pub segment: Segment,
    /// Label of the table row used.
    pub label: String,
    /// Endpoint from which the CoM is measured.
    pub proximal_endpoint: String,
    /// Endpoint at the other end of the segment length.
    pub distal_endpoint: String,
    /// Number of such segments in the body (2 = left and right).
    pub count: u8,
    /// Segment length (m): measured, or fraction of stature × stature.
    pub length_m: f64,
    /// Where the length comes from (the stature rule's source, or "explicit").
    pub length_source: String,
    /// Mass fraction as tabulated (before renormalisation).
    pub mass_fraction_of_body: f64,
    /// Mass (kg) after renormalisation.
    pub mass_kg: f64,
    /// CoM distance from the proximal endpoint / length, as tabulated.
    pub com_fraction_from_proximal: f64,
    /// CoM distance from the proximal endpoint (m).
    pub com_from_proximal_m: f64,
    /// Moment of inertia about the CoM about the antero-posterior axis (kg·m²).
    pub inertia_ap_kgm2: Option<f64>,
    /// Moment of inertia about the CoM about the medio-lateral axis (kg·m²): the
    /// flexion/extension axis of sagittal-plane motion.
    pub inertia_ml_kgm2: Option<f64>,
    /// Moment of inertia about the CoM about the longitudinal axis (kg·m²).
    pub inertia_long_kgm2: Option<f64>,
}

/// Body-segment parameters of one subject.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubjectParameters {
    /// Name of the table used.
    pub model: String,
    /// Bibliographic source (or file path) of the table.
    pub model_source: String,
    /// Sex of the subject.
    pub sex: Sex,
    /// Stature (m).
    pub stature_m: f64,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// Trunk segmentation of the whole-body set.
    pub trunk_segmentation: TrunkSegmentation,
    /// Σ (count × mass fraction) of the table over the whole-body set.
    pub mass_fraction_sum: f64,
    /// 1 / `mass_fraction_sum`: the factor applied to every mass fraction.
    pub mass_renormalisation_factor: f64,
    /// Every segment of the whole-body set, one entry per segment kind (limb segments: one side).
    pub segments: Vec<SegmentParameters>,
}

impl SubjectParameters {
    /// The parameters of `segment`, if it is in the whole-body set.
    pub fn segment(&self, segment: Segment) -> Option<&SegmentParameters> {
        self.segments.iter().find(|s| s.segment == segment)
    }

    /// Σ count × mass (kg): equals the body mass up to rounding.
    pub fn total_mass_kg(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| f64::from(s.count) * s.mass_kg)
            .sum()
    }
}

/// Compute the parameters of every segment of the whole-body set of `input` from `table`.
pub fn segment_parameters(
    table: &BspTable,
    input: &SubjectInput,
) -> Result<SubjectParameters, AnthropometryError> {
    input.validate()?;
    table.validate()?;
    let segments = input.trunk_segmentation.whole_body_segments();
    for &(segment, _) in &input.explicit_lengths_m {
        if !segments.contains(&segment) {
            return Err(AnthropometryError::ExplicitLengthNotInSegmentSet {
                segment,
                trunk_segmentation: input.trunk_segmentation,
            });
        }
    }

    let mut rows = Vec::with_capacity(segments.len());
    for &segment in &segments {
        let row = table.primary_row(segment, input.sex)?.ok_or_else(|| {
            AnthropometryError::MissingSegment {
                table: table.name.clone(),
                segment,
                sex: input.sex,
            }
        })?;
        rows.push(row);
    }

    let mass_fraction_sum: f64 = rows
        .iter()
        .map(|r| f64::from(r.segment.count_in_body()) * r.mass_fraction_of_body)
        .sum();
    let (lo, hi) = MASS_FRACTION_SUM_RANGE;
    if !(lo..=hi).contains(&mass_fraction_sum) {
        return Err(AnthropometryError::MassFractionSum {
            table: table.name.clone(),
            sex: input.sex,
            sum: mass_fraction_sum,
        });
    }
    let k = 1.0 / mass_fraction_sum;

    let mut out = Vec::with_capacity(rows.len());
    for row in rows {
        let explicit = input
            .explicit_lengths_m
            .iter()
            .find(|(s, _)| *s == row.segment)
            .map(|&(_, l)| l);
        let (length_m, length_source) = match (explicit, &row.stature_length) {
            (Some(l), _) => (l, "explicit (measured)".to_string()),
            (None, Some(rule)) => (
                rule.fraction_of_stature * input.stature_m,
                rule.source.clone(),
            ),
            (None, None) => {
                return Err(AnthropometryError::MissingLength {
                    table: table.name.clone(),
                    segment: row.segment,
                })
            }
        };
        let mass_kg = row.mass_fraction_of_body * k * input.body_mass_kg;
        let inertia = |rg: Option<f64>| rg.map(|r| mass_kg * (r * length_m).powi(2));
        out.push(SegmentParameters {
            segment: row.segment,
            label: row.label.clone(),
            proximal_endpoint: row.proximal_endpoint.clone(),
            distal_endpoint: row.distal_endpoint.clone(),
            count: row.segment.count_in_body(),
            length_m,
            length_source,
            mass_fraction_of_body: row.mass_fraction_of_body,
            mass_kg,
            com_fraction_from_proximal: row.com_fraction_from_proximal,
            com_from_proximal_m: row.com_fraction_from_proximal * length_m,
            inertia_ap_kgm2: inertia(row.rg_ap_fraction),
            inertia_ml_kgm2: inertia(row.rg_ml_fraction),
            inertia_long_kgm2: inertia(row.rg_long_fraction),
        });
    }

    Ok(SubjectParameters {
        model: table.name.clone(),
        model_source: table.source.clone(),
        sex: input.sex,
        stature_m: input.stature_m,
        body_mass_kg: input.body_mass_kg,
        trunk_segmentation: input.trunk_segmentation,
        mass_fraction_sum,
        mass_renormalisation_factor: k,
        segments: out,
    })
}

/// Errors of the anthropometry module; each names the field or segment, the value and what is
/// allowed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AnthropometryError {
    /// A subject value (stature, body mass, explicit length) outside its range or not finite.
    #[error("{field} = {} is out of range: allowed {allowed}", crate::number::compact(*value))]
    OutOfRange {
        /// Name of the field.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// A sex name that is not `male`/`m` or `female`/`f`.
    #[error(
        "unknown sex '{value}': allowed values are \"male\" (or \"m\"), \"female\" (or \"f\")"
    )]
    UnknownSex {
        /// The text given.
        value: String,
    },
    /// A table sex code that is not `M`, `F` or `any`.
    #[error("unknown table sex '{value}': allowed values are \"M\", \"F\", \"any\"")]
    UnknownRowSex {
        /// The text given.
        value: String,
    },
    /// A model name that is not a bundled [`BspModel`].
    #[error("unknown BSP model '{value}': allowed values are \"de-leva\", \"dempster\"")]
    UnknownModel {
        /// The text given.
        value: String,
    },
    /// A segment name or label that is not a [`Segment`] (with an optional variant 1–255).
    #[error(
        "unknown segment '{value}': allowed values are head, trunk, upper_trunk, middle_trunk, \
         lower_trunk, torso, pelvis, upper_arm, forearm, hand, thigh, shank, foot (also \
         CamelCase or spaced, e.g. UpperArm, \"Upper arm\"), optionally followed by a variant \
         number 1-255 (\"Head 2\")"
    )]
    UnknownSegment {
        /// The text given.
        value: String,
    },
    /// The table has no primary row for a segment of the whole-body set.
    #[error("table '{table}': no primary row for segment {segment} (sex {sex})")]
    MissingSegment {
        /// Name of the table.
        table: String,
        /// The segment without a row.
        segment: Segment,
        /// The subject's sex.
        sex: Sex,
    },
    /// More than one primary row matches a segment and sex.
    #[error(
        "table '{table}': {count} primary rows match segment {segment} for sex {sex}, expected one"
    )]
    AmbiguousSegment {
        /// Name of the table.
        table: String,
        /// The segment.
        segment: Segment,
        /// The subject's sex.
        sex: Sex,
        /// Number of matching rows.
        count: usize,
    },
    /// A segment has neither a stature length rule nor an explicit length.
    #[error(
        "table '{table}': segment {segment} has no length rule (length_fraction_of_stature) and \
         no explicit length was given"
    )]
    MissingLength {
        /// Name of the table.
        table: String,
        /// The segment without a length.
        segment: Segment,
    },
    /// Two explicit lengths for the same segment.
    #[error("explicit length of segment {segment} given more than once")]
    DuplicateExplicitLength {
        /// The segment given twice.
        segment: Segment,
    },
    /// An explicit length for a segment outside the whole-body set (e.g. `trunk` with a
    /// three-part trunk).
    #[error(
        "explicit length given for segment {segment}, which is not in the whole-body set of \
         trunk segmentation {trunk_segmentation:?}"
    )]
    ExplicitLengthNotInSegmentSet {
        /// The segment given.
        segment: Segment,
        /// The subject's trunk segmentation.
        trunk_segmentation: TrunkSegmentation,
    },
    /// Σ (count × mass fraction) outside [`MASS_FRACTION_SUM_RANGE`].
    #[error(
        "table '{table}': the mass fractions of the whole-body set (bilateral segments twice) \
         for sex {sex} sum to {sum}: allowed [0.98, 1.02]"
    )]
    MassFractionSum {
        /// Name of the table.
        table: String,
        /// The subject's sex.
        sex: Sex,
        /// The sum found.
        sum: f64,
    },
    /// A table value outside its range ([`SegmentRow`] documents the ranges).
    #[error(
        "table '{table}', row '{label}' (sex {sex}): {field} = {value} is out of range: \
         allowed {allowed}"
    )]
    InvalidTableValue {
        /// Name of the table.
        table: String,
        /// Label of the row.
        label: String,
        /// Sex of the row.
        sex: RowSex,
        /// Name of the column.
        field: &'static str,
        /// The value found.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
}
