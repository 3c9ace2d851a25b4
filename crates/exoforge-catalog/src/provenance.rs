//! Where each figure of a part comes from. A row has one `source`; a figure taken from another
//! document is named in `field_sources` (column → source), a figure no source gives but a
//! physical rule does is named in `derived` (column → [`Derivation`]: the rule and what it was
//! applied to), and a row whose identity is not established has `identity_uncertain`.
//!
//! A design lists the derived figures it used ([`Provenance::derived_fields`]); a strict design
//! drops them ([`Provenance::without_derived`], [`DataPolicy::STRICT`]) and a default design
//! skips rows of uncertain identity ([`DataPolicy::DEFAULT`]).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;

macro_rules! rules {
    ($($(#[$m:meta])* $variant:ident => $id:literal, $equation:literal, $source:literal;)*) => {
        /// A rule that gives a figure no source prints.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        pub enum DerivationRule {
            $($(#[$m])* #[serde(rename = $id)] $variant,)*
        }
        impl DerivationRule {
            /// Every rule.
            pub const ALL: &'static [DerivationRule] = &[$(DerivationRule::$variant),*];
            /// The id stored in the `derived` column.
            pub fn id(self) -> &'static str {
                match self { $(DerivationRule::$variant => $id),* }
            }
            /// The rule as an equation or statement.
            pub fn equation(self) -> &'static str {
                match self { $(DerivationRule::$variant => $equation),* }
            }
            /// Where the rule itself comes from.
            pub fn rule_source(self) -> &'static str {
                match self { $(DerivationRule::$variant => $source),* }
            }
            /// From the stored id.
            pub fn parse(id: &str) -> Option<Self> {
                match id { $($id => Some(DerivationRule::$variant),)* _ => None }
            }
        }
    };
}

rules! {
    /// A figure maxon prints once for all windings of a frame (rotor inertia, mass, maximum
    /// winding temperature, pole pairs), taken from a sibling winding whose figure is sourced.
    SameFrame => "same-frame",
        "a frame's mechanical and thermal data are common to its windings: the figure of another \
         winding of the same frame (same family, assigned power, variant and mass); in a \
         brushless motor the winding sits in the stator, so the rotor does not change with it",
        "maxon catalogue pages print rotor inertia, mass and thermal data once for all windings \
         of a frame: EC-4pole 22 (catalogue p. 257, March 2021), EC 45 flat 43.5 mm 50 W and 70 W \
         (online.flippingbook.com/view/1042987/321 and /324), EC 90 flat 90 W (p. 197, April \
         2006); data/actuators/sources/maxon_rotor_inertia_found.csv";
    /// Rotor inertia from the mechanical time constant: J = τ_m·k_t²/R.
    MechanicalTimeConstant => "mechanical-time-constant",
        "J = τ_m·k_t²/R (τ_m mechanical time constant, k_t torque constant, R terminal resistance)",
        "definition of the mechanical time constant of a DC motor, τ_m = J·R/k_t² (maxon \
         'Formulae and units': τ_m = J_R·R/k_M²)";
    /// Maximum winding temperature from the insulation class the maker states for the family.
    InsulationClass => "insulation-class",
        "T_max = the hot-spot limit of the stated insulation class (IEC 60085: B 130 °C, F \
         155 °C, H 180 °C)",
        "IEC 60085 thermal classes, with the class the maker states for the family (cited in the \
         basis)";
    /// Torque constant as torque per current of the datasheet's own rating pair.
    TorquePerCurrent => "torque-per-current",
        "k_t = T / (I·N) for a rated or continuous-stall torque T and its current I (N: an \
         integrated gear's ratio, 1 without one)",
        "the motor torque equation T = k_t·I (linear region; both figures of one rating point)";
    /// Voltage at which the printed no-load speed is given, stored as the nominal voltage.
    SpeedConditionVoltage => "speed-condition-voltage",
        "nominal voltage = the supply voltage the source states for its no-load speed",
        "the no-load speed is proportional to the voltage (ω₀ = k_n·U): the speed and its \
         voltage belong together";
    /// Total ratio of a multi-stage gear: the product of the stage ratios.
    StageProduct => "stage-product",
        "N = Π N_i (ratio of stages in series)",
        "kinematics of gear trains in series";
    /// An equivalent rotor inertia whose J·N² equals the source's reflected inertia of a
    /// multi-stage gear.
    EquivalentRotorInertia => "equivalent-rotor-inertia",
        "J = J1 + J2/g2² + J3/(g2·g3)² for a two-stage planetary (J·N² = J1·N² + J2·g3² + J3)",
        "the source's own reflected-inertia formula (mjlab src/mjlab/utils/actuator.py, \
         reflected_inertia_from_two_stage_planetary)";
    /// Torque per ampere of a dq actuator model: 1.5·KT.
    DqTorqueConstant => "dq-torque-constant",
        "k_t = 1.5·KT (KT = flux linkage × pole pairs)",
        "the source's actuator model (Cheetah-Software ActuatorModel.h: i = τ_motor/(1.5·KT))";
    /// Output torque limit of an actuator from its motor torque limit and ratio.
    OutputTorqueLimit => "output-torque-limit",
        "T_out = T_motor,max·N",
        "the source's actuator model (Cheetah-Software ActuatorModel.h clamps the motor torque, \
         then multiplies by the gear ratio)";
    /// A rule the user states in the basis (user rows).
    Other => "other",
        "stated in the basis",
        "stated in the basis";
}

impl fmt::Display for DerivationRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// Rotor inertia from the mechanical time constant, J = τ_m·k_t²/R, in kg·m² (τ_m in s, k_t in
/// N·m/A, R in Ω). Source: the definition τ_m = J·R/k_t².
pub fn inertia_from_mechanical_time_constant(tau_m_s: f64, kt_nm_per_a: f64, r_ohm: f64) -> f64 {
    tau_m_s * kt_nm_per_a * kt_nm_per_a / r_ohm
}

/// How one figure was derived.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derivation {
    /// The rule applied.
    pub rule: DerivationRule,
    /// What the rule was applied to, in words ("estimated: same frame as 500267").
    pub basis: String,
    /// The part whose figure was used, where the rule takes one from another row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
}

/// The derived figures of a row: SI column name → derivation (the `derived` column, JSON).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Derived(pub BTreeMap<String, Derivation>);

/// Figures of a row from another document than its `source`: SI column name → source (the
/// `field_sources` column, JSON).
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct FieldSources(pub BTreeMap<String, String>);

fn parse_map<T: for<'de> Deserialize<'de>>(text: &str, what: &str) -> Result<T, String> {
    serde_json::from_str(text).map_err(|e| format!("must be a JSON object of {what} ({e})"))
}

impl Derived {
    /// From the stored JSON; the error says what is allowed.
    pub fn parse(text: &str) -> Result<Self, String> {
        let d: Derived = parse_map(
            text,
            "column → {\"rule\": one of the rule ids, \"basis\": text, \"from\": part (optional)}",
        )
        .map_err(|e| {
            format!(
                "{e}; rules: {}",
                DerivationRule::ALL
                    .iter()
                    .map(|r| r.id())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?;
        if let Some((c, _)) = d.0.iter().find(|(_, v)| v.basis.trim().is_empty()) {
            return Err(format!(
                "the derivation of {c} needs a basis (what the rule was applied to)"
            ));
        }
        Ok(d)
    }
    /// As stored: `None` when nothing is derived.
    pub fn to_json(&self) -> Option<String> {
        (!self.0.is_empty()).then(|| serde_json::to_string(&self.0).unwrap_or_default())
    }
    /// True when no figure is derived.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl FieldSources {
    /// From the stored JSON; the error says what is allowed.
    pub fn parse(text: &str) -> Result<Self, String> {
        let s: FieldSources = parse_map(text, "column → source text")?;
        if let Some((c, _)) = s.0.iter().find(|(_, v)| v.trim().is_empty()) {
            return Err(format!("the source of {c} must not be empty"));
        }
        Ok(s)
    }
    /// As stored: `None` when every figure is from the row's source.
    pub fn to_json(&self) -> Option<String> {
        (!self.0.is_empty()).then(|| serde_json::to_string(&self.0).unwrap_or_default())
    }
    /// True when every figure is from the row's source.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// One derived figure of a part.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DerivedField<'a> {
    /// SI column name (`rotor_inertia_kgm2`).
    pub column: &'a str,
    /// How it was derived.
    pub derivation: &'a Derivation,
}

impl fmt::Display for DerivedField<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} ({})",
            self.column, self.derivation.basis, self.derivation.rule
        )
    }
}

/// Provenance of a part's figures; implemented by every part type.
pub trait Provenance: Sized {
    /// The row's source.
    fn row_source(&self) -> &str;
    /// The derived figures (column → derivation).
    fn derived(&self) -> &Derived;
    /// Figures from another document than the row's source.
    fn field_sources(&self) -> &FieldSources;
    /// True when the row's identity is not established (its notes say why).
    fn identity_uncertain(&self) -> bool;
    /// The part with every derived figure removed (NULL) and its `derived` map empty; `None`
    /// if a required figure (a gearbox's ratio) is derived.
    fn without_derived(&self) -> Option<Self>;

    /// The derived figures, in column order of the map (alphabetical).
    fn derived_fields(&self) -> Vec<DerivedField<'_>> {
        self.derived()
            .0
            .iter()
            .map(|(column, derivation)| DerivedField { column, derivation })
            .collect()
    }
    /// True if the figure in `column` (SI column name) is derived.
    fn is_derived(&self, column: &str) -> bool {
        self.derived().0.contains_key(column)
    }
    /// Where the figure in `column` comes from: its derivation's basis, its own source, or the
    /// row's source.
    fn source_of(&self, column: &str) -> String {
        if let Some(d) = self.derived().0.get(column) {
            return format!("derived ({}): {}", d.rule, d.basis);
        }
        self.field_sources()
            .0
            .get(column)
            .cloned()
            .unwrap_or_else(|| self.row_source().to_string())
    }
}

/// Columns that define what a part is rather than how it performs: a row whose such column is
/// only derived is left out under a strict policy (not shown without it).
pub const STRUCTURAL_FIELDS: &[&str] = &["integrated_ratio"];

/// Which data a design may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DataPolicy {
    /// Use derived figures (false: `--strict-data`, derived figures are dropped).
    pub use_derived: bool,
    /// Consider rows whose identity is uncertain.
    pub allow_identity_uncertain: bool,
}

impl DataPolicy {
    /// Derived figures allowed (and listed), rows of uncertain identity skipped.
    pub const DEFAULT: DataPolicy = DataPolicy {
        use_derived: true,
        allow_identity_uncertain: false,
    };
    /// Sourced figures only, rows of uncertain identity skipped.
    pub const STRICT: DataPolicy = DataPolicy {
        use_derived: false,
        allow_identity_uncertain: false,
    };

    /// The part as the policy lets a design see it: `None` if the row is excluded (uncertain
    /// identity, or a required figure derived under a strict policy), else the part (without
    /// its derived figures under a strict policy).
    pub fn admit<P: Provenance + Clone>(&self, part: &P) -> Option<P> {
        if part.identity_uncertain() && !self.allow_identity_uncertain {
            return None;
        }
        // A derived figure that says what the part is (an integrated gear's ratio) cannot be
        // dropped: without it the row would become another part (a bare motor).
        if !self.use_derived
            && STRUCTURAL_FIELDS
                .iter()
                .any(|f| part.derived().0.contains_key(*f))
        {
            return None;
        }
        if self.use_derived {
            Some(part.clone())
        } else {
            part.without_derived()
        }
    }
}

impl Default for DataPolicy {
    fn default() -> Self {
        DataPolicy::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_json_round_trips_and_rejects_unknown_rules() {
        let text = r#"{"rotor_inertia_kgm2": {"basis": "estimated: same frame as 500267", "from": "500267", "rule": "same-frame"}}"#;
        let d = Derived::parse(text).unwrap();
        let e = &d.0["rotor_inertia_kgm2"];
        assert_eq!(e.rule, DerivationRule::SameFrame);
        assert_eq!(e.from.as_deref(), Some("500267"));
        assert_eq!(Derived::parse(&d.to_json().unwrap()).unwrap(), d);
        let bad = Derived::parse(r#"{"mass_kg": {"rule": "guess", "basis": "x"}}"#).unwrap_err();
        assert!(
            bad.contains("same-frame, mechanical-time-constant"),
            "{bad}"
        );
        assert!(Derived::parse(r#"{"mass_kg": {"rule": "other", "basis": " "}}"#).is_err());
        assert!(Derived::parse("[1]").is_err());
        assert!(FieldSources::parse(r#"{"mass_kg": ""}"#).is_err());
        assert_eq!(Derived::default().to_json(), None);
    }

    #[test]
    fn mechanical_time_constant_gives_the_printed_inertia() {
        // maxon EC 45 flat 339285 (vhsabino/MATLAB constants.m): τ_m 9.92 ms, k_t 25.1 mN·m/A,
        // R 0.464 Ω, J 135 g·cm² printed.
        let j = inertia_from_mechanical_time_constant(9.92e-3, 25.1e-3, 0.464);
        assert!((j - 135e-7).abs() / 135e-7 < 0.005, "{j}");
    }
}
