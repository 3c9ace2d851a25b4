//! The bundled body-segment-parameter tables as Rust constants, each with its source.
//!
//! The mass / centre-of-mass / radius-of-gyration rows ([`DE_LEVA_1996_ROWS`],
//! [`DEMPSTER_WINTER_2009_ROWS`]) are kept apart from the length rules
//! ([`DE_LEVA_1996_MEAN_LENGTHS`], [`DRILLIS_CONTINI_LENGTH_FRACTIONS`]): the former are a
//! transcription of a published table (and of the bundled CSV `data/bsp/`, cross-checked by a
//! test in `exoforge-io`), the latter a separate choice of how to scale lengths with stature.

use super::{RowSex, Segment};

/// One row of a bundled table, in a form that can be a `const`. Converted into the owned
/// [`super::SegmentRow`] by [`super::bundled_table`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BundledRow {
    /// The segment name as printed by the source (e.g. `"Head 2"`, `"Leg"`).
    pub label: &'static str,
    /// The segment.
    pub segment: Segment,
    /// 1 = the primary endpoint definition; 2, 3, … = the alternative endpoints numbered as in
    /// the source file (`"Head 2"` = VERT–CERV).
    pub variant: u8,
    /// The endpoint from which the centre of mass is measured (de Leva: the cranial one for
    /// head and trunk parts, the proximal one for the limbs; Dempster/Winter: as listed).
    pub proximal_endpoint: &'static str,
    /// The endpoint at the other end of the segment length.
    pub distal_endpoint: &'static str,
    /// The sex the row applies to.
    pub sex: RowSex,
    /// Segment mass / body mass.
    pub mass_fraction_of_body: f64,
    /// Distance of the centre of mass from `proximal_endpoint` / segment length.
    pub com_fraction_from_proximal: f64,
    /// Radius of gyration about the centre of mass, about the antero-posterior axis
    /// (de Leva's "sagittal" r), / segment length.
    pub rg_ap_fraction: Option<f64>,
    /// … about the medio-lateral axis (de Leva's "transverse" r; the flexion/extension axis).
    pub rg_ml_fraction: Option<f64>,
    /// … about the longitudinal axis.
    pub rg_long_fraction: Option<f64>,
}

/// Shorthand for a de Leva row: the three radii are (sagittal, transverse, longitudinal).
#[allow(clippy::too_many_arguments)]
const fn dl(
    label: &'static str,
    segment: Segment,
    variant: u8,
    proximal_endpoint: &'static str,
    distal_endpoint: &'static str,
    sex: RowSex,
    mass: f64,
    com: f64,
    rg_sagittal: f64,
    rg_transverse: f64,
    rg_longitudinal: f64,
) -> BundledRow {
    BundledRow {
        label,
        segment,
        variant,
        proximal_endpoint,
        distal_endpoint,
        sex,
        mass_fraction_of_body: mass,
        com_fraction_from_proximal: com,
        rg_ap_fraction: Some(rg_sagittal),
        rg_ml_fraction: Some(rg_transverse),
        rg_long_fraction: Some(rg_longitudinal),
    }
}

use RowSex::{Female as F, Male as M};
use Segment::*;

/// de Leva (1996), "Adjustments to Zatsiorsky–Seluyanov's segment inertia parameters",
/// J Biomech 29(9):1223–1230, Table 4: Zatsiorsky–Seluyanov parameters adjusted to joint
/// centres, by sex. Columns: mass fraction of body mass, CoM from the first (proximal or
/// cranial) endpoint as a fraction of segment length, radii of gyration about the CoM as
/// fractions of segment length about the sagittal (antero-posterior), transverse
/// (medio-lateral) and longitudinal axes.
///
/// Transcribed row by row, in file order, from `data/bsp/deleva1996_adjusted_zatsiorsky.csv`
/// (derived from BMClab/BMC `data/BSP_ZdeLeva.txt`; every value agrees with two or three other
/// public tables within 0.0005). Endpoint codes: `data/bsp/README.md`. The numbered rows
/// (`"Head 2"`, …) are the alternative endpoint definitions. `Torso` (SUPR–MIDA) and `Pelvis`
/// (MIDA–MIDH) are rows of that file, not of de Leva's Table 4: "MIDA" is not one of de Leva's
/// landmarks, the pelvis radii are copied from LowerTrunk and the torso radii from "Trunk 2";
/// they are kept so the table equals the file, and no segmentation uses them.
#[rustfmt::skip]
#[allow(clippy::approx_constant)] // 0.3180, 0.3010 are data, not 1/π or log10(2)
pub const DE_LEVA_1996_ROWS: &[BundledRow] = &[
    dl("Head",         Head,        1, "VERT", "MIDG", F, 0.0668, 0.5894, 0.3300, 0.3590, 0.3180),
    dl("Head",         Head,        1, "VERT", "MIDG", M, 0.0694, 0.5976, 0.3620, 0.3760, 0.3120),
    dl("UpperArm",     UpperArm,    1, "SJC",  "EJC",  F, 0.0255, 0.5754, 0.2780, 0.2600, 0.1480),
    dl("UpperArm",     UpperArm,    1, "SJC",  "EJC",  M, 0.0271, 0.5772, 0.2850, 0.2690, 0.1580),
    dl("Forearm",      Forearm,     1, "EJC",  "WJC",  F, 0.0138, 0.4559, 0.2610, 0.2570, 0.0940),
    dl("Forearm",      Forearm,     1, "EJC",  "WJC",  M, 0.0162, 0.4574, 0.2760, 0.2650, 0.1210),
    dl("Hand",         Hand,        1, "WJC",  "MET3", F, 0.0056, 0.7474, 0.5310, 0.4540, 0.3350),
    dl("Hand",         Hand,        1, "WJC",  "MET3", M, 0.0061, 0.7900, 0.6280, 0.5130, 0.4010),
    dl("Torso",        Torso,       1, "SUPR", "MIDA", F, 0.3010, 0.3741, 0.3070, 0.2920, 0.1470),
    dl("Torso",        Torso,       1, "SUPR", "MIDA", M, 0.3229, 0.4166, 0.3280, 0.3060, 0.1690),
    dl("Pelvis",       Pelvis,      1, "MIDA", "MIDH", F, 0.1247, 0.5000, 0.4330, 0.4020, 0.4440),
    dl("Pelvis",       Pelvis,      1, "MIDA", "MIDH", M, 0.1117, 0.5000, 0.6150, 0.5510, 0.5870),
    dl("Thigh",        Thigh,       1, "HJC",  "KJC",  F, 0.1478, 0.3612, 0.3690, 0.3640, 0.1620),
    dl("Thigh",        Thigh,       1, "HJC",  "KJC",  M, 0.1416, 0.4095, 0.3290, 0.3290, 0.1490),
    dl("Shank",        Shank,       1, "KJC",  "AJC",  F, 0.0481, 0.4352, 0.2670, 0.2630, 0.0920),
    dl("Shank",        Shank,       1, "KJC",  "AJC",  M, 0.0433, 0.4395, 0.2510, 0.2460, 0.1020),
    dl("Foot",         Foot,        1, "HEEL", "TTIP", F, 0.0129, 0.4014, 0.2990, 0.2790, 0.1390),
    dl("Foot",         Foot,        1, "HEEL", "TTIP", M, 0.0137, 0.4415, 0.2570, 0.2450, 0.1240),
    dl("Head 2",       Head,        2, "VERT", "CERV", F, 0.0668, 0.4841, 0.2710, 0.2950, 0.2610),
    dl("Head 2",       Head,        2, "VERT", "CERV", M, 0.0694, 0.5002, 0.3030, 0.3150, 0.2610),
    dl("Trunk",        Trunk,       1, "SUPR", "MIDH", F, 0.4257, 0.4151, 0.3570, 0.3390, 0.1710),
    dl("Trunk",        Trunk,       1, "SUPR", "MIDH", M, 0.4346, 0.4486, 0.3720, 0.3470, 0.1910),
    dl("Trunk 2",      Trunk,       2, "CERV", "MIDH", F, 0.4257, 0.4964, 0.3070, 0.2920, 0.1470),
    dl("Trunk 2",      Trunk,       2, "CERV", "MIDH", M, 0.4346, 0.5138, 0.3280, 0.3060, 0.1690),
    dl("Trunk 3",      Trunk,       3, "MIDS", "MIDH", F, 0.4257, 0.3782, 0.3790, 0.3610, 0.1820),
    dl("Trunk 3",      Trunk,       3, "MIDS", "MIDH", M, 0.4346, 0.4310, 0.3840, 0.3580, 0.1970),
    dl("UpperTrunk",   UpperTrunk,  1, "SUPR", "XYPH", F, 0.1545, 0.2077, 0.7460, 0.5020, 0.7180),
    dl("UpperTrunk",   UpperTrunk,  1, "SUPR", "XYPH", M, 0.1596, 0.2999, 0.7160, 0.4540, 0.6590),
    dl("UpperTrunk 2", UpperTrunk,  2, "CERV", "XYPH", F, 0.1545, 0.5050, 0.4660, 0.3140, 0.4490),
    dl("UpperTrunk 2", UpperTrunk,  2, "CERV", "XYPH", M, 0.1596, 0.5066, 0.5050, 0.3200, 0.4650),
    dl("MiddleTrunk",  MiddleTrunk, 1, "XYPH", "OMPH", F, 0.1465, 0.4512, 0.4330, 0.3540, 0.4150),
    dl("MiddleTrunk",  MiddleTrunk, 1, "XYPH", "OMPH", M, 0.1633, 0.4502, 0.4820, 0.3830, 0.4680),
    dl("LowerTrunk",   LowerTrunk,  1, "OMPH", "MIDH", F, 0.1247, 0.4920, 0.4330, 0.4020, 0.4440),
    dl("LowerTrunk",   LowerTrunk,  1, "OMPH", "MIDH", M, 0.1117, 0.6115, 0.6150, 0.5510, 0.5870),
    dl("Forearm 2",    Forearm,     2, "EJC",  "STYL", F, 0.0138, 0.4592, 0.2630, 0.2590, 0.0950),
    dl("Forearm 2",    Forearm,     2, "EJC",  "STYL", M, 0.0162, 0.4608, 0.2780, 0.2670, 0.1220),
    dl("Hand 2",       Hand,        2, "WJC",  "DAC3", F, 0.0056, 0.3427, 0.2440, 0.2080, 0.1540),
    dl("Hand 2",       Hand,        2, "WJC",  "DAC3", M, 0.0061, 0.3624, 0.2880, 0.2350, 0.1840),
    dl("Hand 3",       Hand,        3, "STYL", "DAC3", F, 0.0056, 0.3502, 0.2410, 0.2060, 0.1520),
    dl("Hand 3",       Hand,        3, "STYL", "DAC3", M, 0.0061, 0.3691, 0.2850, 0.2330, 0.1820),
    dl("Hand 4",       Hand,        4, "STYL", "MET3", F, 0.0056, 0.7534, 0.5190, 0.4430, 0.3270),
    dl("Hand 4",       Hand,        4, "STYL", "MET3", M, 0.0061, 0.7948, 0.6140, 0.5020, 0.3920),
    dl("Shank 2",      Shank,       2, "KJC",  "LMAL", F, 0.0481, 0.4416, 0.2710, 0.2670, 0.0930),
    dl("Shank 2",      Shank,       2, "KJC",  "LMAL", M, 0.0433, 0.4459, 0.2550, 0.2490, 0.1030),
    dl("Shank 3",      Shank,       3, "KJC",  "SPHY", F, 0.0481, 0.4481, 0.2750, 0.2710, 0.0940),
    dl("Shank 3",      Shank,       3, "KJC",  "SPHY", M, 0.0433, 0.4524, 0.2580, 0.2530, 0.1050),
];

/// Mean stature (mm) of de Leva's (1996) female sample, the divisor of
/// [`DE_LEVA_1996_MEAN_LENGTHS`] for the female stature rule. (Not in the second-hand file.)
pub const DE_LEVA_1996_MEAN_STATURE_FEMALE_MM: f64 = 1735.0;
/// Mean stature (mm) of de Leva's (1996) male sample. Also in the
/// second-hand file (a third-party code file divides its lengths by 1.741 m).
pub const DE_LEVA_1996_MEAN_STATURE_MALE_MM: f64 = 1741.0;

/// A mean segment length of de Leva (1996) Table 4 (mm) for both samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeLevaMeanLength {
    /// The segment.
    pub segment: Segment,
    /// Endpoints of the length (the primary, variant-1, definition of the segment).
    pub proximal_endpoint: &'static str,
    /// Endpoint at the other end of the length.
    pub distal_endpoint: &'static str,
    /// Mean length of the female sample (mm).
    pub female_mm: f64,
    /// Mean length of the male sample (mm).
    pub male_mm: f64,
}

/// de Leva (1996) Table 4, mean segment lengths (mm) of the primary endpoint definitions, female
/// and male. Divided by the mean statures [`DE_LEVA_1996_MEAN_STATURE_FEMALE_MM`] /
/// [`DE_LEVA_1996_MEAN_STATURE_MALE_MM`] they give the lengths as fractions of stature.
///
/// Whether each value also appears in the reference data's second-hand file
/// `shared/data/bsp/deleva1996_mean_segment_lengths_secondhand.csv` (quotes from third-party
/// code; "2nd-hand: yes" = the same number is there) is marked per row.
/// The three trunk parts add up to the whole trunk (170.7 + 215.5 + 145.7 = 531.9 male,
/// 142.5 + 205.3 + 181.5 = 529.3 female), an internal check of the transcription.
pub const DE_LEVA_1996_MEAN_LENGTHS: &[DeLevaMeanLength] = &[
    // Head VERT–MIDG. 2nd-hand: yes, both (203.3 M, 200.2 F).
    len(Head, "VERT", "MIDG", 200.2, 203.3),
    // Trunk SUPR–MIDH. 2nd-hand: no (not listed).
    len(Trunk, "SUPR", "MIDH", 529.3, 531.9),
    // UpperTrunk SUPR–XYPH. 2nd-hand: no — it lists 242.1 M / 228.0 F under an ambiguous
    // "SUPR-XYPH?" label; 242.1 is its CERV–XYPH value, and only 170.7 / 142.5 make the trunk
    // parts add up to the trunk.
    len(UpperTrunk, "SUPR", "XYPH", 142.5, 170.7),
    // MiddleTrunk XYPH–OMPH. 2nd-hand: yes, both (215.5 M, 205.3 F).
    len(MiddleTrunk, "XYPH", "OMPH", 205.3, 215.5),
    // LowerTrunk OMPH–MIDH. 2nd-hand: male yes (145.7); female not listed.
    len(LowerTrunk, "OMPH", "MIDH", 181.5, 145.7),
    // UpperArm SJC–EJC. 2nd-hand: male yes (281.7); female not listed.
    len(UpperArm, "SJC", "EJC", 275.1, 281.7),
    // Forearm EJC–WJC. 2nd-hand: male yes (268.9); female not listed.
    len(Forearm, "EJC", "WJC", 264.3, 268.9),
    // Hand WJC–MET3. 2nd-hand: yes, both (86.2 M, 78.0 F).
    len(Hand, "WJC", "MET3", 78.0, 86.2),
    // Thigh HJC–KJC. 2nd-hand: male yes (422.2, and 0.4220/1.741 m elsewhere); female no.
    len(Thigh, "HJC", "KJC", 368.5, 422.2),
    // Shank KJC–AJC. de Leva's Table 4 shank is KJC–LMAL, 432.3 F / 434.0 M (2nd-hand: male
    // 434.0 yes, 0.4340/1.741 m; the kavalieros2022 paper prints 0.4323 / 0.434 with the LMAL
    // CoM fractions 0.4416 / 0.4459). The CoM is one point whatever the endpoints, so the
    // KJC–AJC length L_AJC = L_LMAL × f_LMAL / f_AJC: male 434.0 × 0.4459 / 0.4395 = 440.3 mm
    // (which a 2nd-hand file gives for KJC–AJC), female 432.3 × 0.4416 / 0.4352 = 438.7 mm
    // (derived here). Using the LMAL length with the AJC CoM fraction would put the CoM
    // 2.8 mm too close to the knee. See docs/anthropometry.md.
    len(Shank, "KJC", "AJC", 438.7, 440.3),
    // Foot HEEL–TTIP. 2nd-hand: male yes (258.1); female not listed.
    len(Foot, "HEEL", "TTIP", 228.3, 258.1),
];

const fn len(
    segment: Segment,
    proximal_endpoint: &'static str,
    distal_endpoint: &'static str,
    female_mm: f64,
    male_mm: f64,
) -> DeLevaMeanLength {
    DeLevaMeanLength {
        segment,
        proximal_endpoint,
        distal_endpoint,
        female_mm,
        male_mm,
    }
}

/// Shorthand for a Dempster row: one radius of gyration about the CoM, used for both the
/// antero-posterior and the medio-lateral axis; the longitudinal radius is not given.
#[allow(clippy::too_many_arguments)]
const fn dm(
    label: &'static str,
    segment: Segment,
    proximal_endpoint: &'static str,
    distal_endpoint: &'static str,
    mass: f64,
    com: f64,
    rg_about_com: Option<f64>,
) -> BundledRow {
    BundledRow {
        label,
        segment,
        variant: 1,
        proximal_endpoint,
        distal_endpoint,
        sex: RowSex::Any,
        mass_fraction_of_body: mass,
        com_fraction_from_proximal: com,
        rg_ap_fraction: rg_about_com,
        rg_ml_fraction: rg_about_com,
        rg_long_fraction: None,
    }
}

/// Dempster (1955) as tabulated by Winter (2009), *Biomechanics and Motor Control of Human
/// Movement*, 4th ed., Table 4.1: mass fraction, CoM from the proximal endpoint (fraction of
/// segment length), radius of gyration about the CoM (fraction of segment length). Sexless.
/// Transcribed from `/work/shared/data/bsp/dempster_winter2009_table4_1.csv` (copied to
/// `data/bsp/`), endpoints as in `BMC_BSPlandmarks_Dempster.txt`.
///
/// Only the eight segments of the whole-body set (arm and leg segments twice) are here; they sum
/// to 2 × 0.211 + 0.081 + 0.497 = 1.000. Winter's "Leg" is [`Segment::Shank`], "Head neck" is
/// [`Segment::Head`] (its mass includes the neck, as does de Leva's head). The table gives one
/// radius about the CoM (taken for both the AP and ML axes), none about the longitudinal axis,
/// and none at all for the trunk. The head-neck CoM is at the ear canal (1.000 from C7–T1).
pub const DEMPSTER_WINTER_2009_ROWS: &[BundledRow] = &[
    dm("Hand", Hand, "WJC", "KNU2", 0.006, 0.506, Some(0.297)),
    dm("Forearm", Forearm, "EJC", "STYL", 0.016, 0.430, Some(0.303)),
    dm(
        "Upper arm",
        UpperArm,
        "SJC",
        "EJC",
        0.028,
        0.436,
        Some(0.322),
    ),
    dm("Foot", Foot, "LMAL", "MT2", 0.0145, 0.500, Some(0.475)),
    dm("Leg", Shank, "KJC", "MMAL", 0.0465, 0.433, Some(0.302)),
    dm("Thigh", Thigh, "GTR", "KJC", 0.100, 0.433, Some(0.323)),
    dm("Head neck", Head, "C7T1", "EAR", 0.081, 1.000, Some(0.495)),
    dm("Trunk", Trunk, "GTR", "SJC", 0.497, 0.500, None),
];

/// A segment length as a fraction of stature H with its source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LengthFraction {
    /// The segment.
    pub segment: Segment,
    /// Segment length / stature.
    pub fraction_of_stature: f64,
    /// Where the fraction comes from.
    pub source: &'static str,
}

/// Shoulder (glenohumeral) height / stature, Winter (2009) Fig. 4.1 (Drillis & Contini 1966).
pub const WINTER_SHOULDER_HEIGHT_FRACTION: f64 = 0.818;
/// Hip (greater trochanter) height / stature, Winter (2009) Fig. 4.1 (Drillis & Contini 1966).
pub const WINTER_HIP_HEIGHT_FRACTION: f64 = 0.530;

/// Segment lengths as fractions of stature H from Winter (2009) Fig. 4.1, after Drillis &
/// Contini (1966), used with the Dempster table. Second-hand (quoted by third-party code, not
/// read from the book here; see `winter_fig4_1_segment_length_fractions_of_height_secondhand.csv`).
/// The endpoints of Fig. 4.1 are not exactly Dempster's: see each `source`.
pub const DRILLIS_CONTINI_LENGTH_FRACTIONS: &[LengthFraction] = &[
    LengthFraction {
        segment: Hand,
        fraction_of_stature: 0.108,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): hand 0.108 H (Dempster's hand \
                 ends at knuckle II of the middle finger; Fig. 4.1's endpoint not checked)",
    },
    LengthFraction {
        segment: Forearm,
        fraction_of_stature: 0.146,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): forearm 0.146 H",
    },
    LengthFraction {
        segment: UpperArm,
        fraction_of_stature: 0.186,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): upper arm 0.186 H",
    },
    LengthFraction {
        segment: Foot,
        fraction_of_stature: 0.152,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): foot length 0.152 H (heel to \
                 toe: longer than Dempster's LMAL-MT2 foot segment; give a measured length)",
    },
    LengthFraction {
        segment: Shank,
        fraction_of_stature: 0.246,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): leg 0.246 H (knee height 0.285 H \
                 - ankle height 0.039 H)",
    },
    LengthFraction {
        segment: Thigh,
        fraction_of_stature: 0.245,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): thigh 0.245 H (hip height \
                 0.530 H - knee height 0.285 H)",
    },
    LengthFraction {
        segment: Head,
        fraction_of_stature: 1.0 - WINTER_SHOULDER_HEIGHT_FRACTION,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): head-neck approximated as \
                 1.000 H - shoulder height 0.818 H = 0.182 H (vertex to shoulder, longer than \
                 Dempster's C7T1-ear canal: approximate)",
    },
    LengthFraction {
        segment: Trunk,
        fraction_of_stature: WINTER_SHOULDER_HEIGHT_FRACTION - WINTER_HIP_HEIGHT_FRACTION,
        source: "Winter 2009 Fig. 4.1 (Drillis & Contini 1966): trunk GTR-SJC = shoulder height \
                 0.818 H - hip height 0.530 H = 0.288 H",
    },
];
