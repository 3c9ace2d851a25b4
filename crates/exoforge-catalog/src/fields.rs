//! The catalog's fields: one [`FieldSpec`] per column of every table, with its quantity, the
//! units accepted at the boundary (CSV, TOML, `--set`, `--where`), and its validation rule.
//!
//! Column names carry the SI unit (`nominal_torque_Nm`, `no_load_speed_radps`, `mass_kg`);
//! dimensionless columns have none (`ratio`, `max_efficiency` as a fraction). At the boundary a
//! column may instead carry a datasheet unit (`nominal_torque_mNm`, `no_load_speed_rpm`,
//! `mass_g`, `max_efficiency_pct`, …): the value is converted to SI when read. The tables in
//! `docs/catalog.md` list every accepted unit.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

/// The five part tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// Electric motors and integrated actuators (`motors`).
    Motor,
    /// Gearboxes (`gearboxes`).
    Gearbox,
    /// Hydraulic cylinders (`hydraulic_cylinders`).
    Cylinder,
    /// Rotary hydraulic actuators (`rotary_hydraulic_actuators`).
    RotaryHydraulic,
    /// Torsion springs (`torsion_springs`).
    Spring,
}

impl Category {
    /// Every table, in catalog order.
    pub const ALL: [Category; 5] = [
        Category::Motor,
        Category::Gearbox,
        Category::Cylinder,
        Category::RotaryHydraulic,
        Category::Spring,
    ];

    /// The name used on the command line and in the `category` column.
    pub fn name(self) -> &'static str {
        match self {
            Category::Motor => "motor",
            Category::Gearbox => "gearbox",
            Category::Cylinder => "cylinder",
            Category::RotaryHydraulic => "rotary-hydraulic",
            Category::Spring => "spring",
        }
    }

    /// The SQLite table.
    pub fn table(self) -> &'static str {
        match self {
            Category::Motor => "motors",
            Category::Gearbox => "gearboxes",
            Category::Cylinder => "hydraulic_cylinders",
            Category::RotaryHydraulic => "rotary_hydraulic_actuators",
            Category::Spring => "torsion_springs",
        }
    }

    /// The table's fields, in column order.
    pub fn fields(self) -> &'static [FieldSpec] {
        match self {
            Category::Motor => MOTOR_FIELDS,
            Category::Gearbox => GEARBOX_FIELDS,
            Category::Cylinder => CYLINDER_FIELDS,
            Category::RotaryHydraulic => ROTARY_FIELDS,
            Category::Spring => SPRING_FIELDS,
        }
    }

    /// The allowed values of the table's `kind` column (empty: the table has none).
    pub fn kinds(self) -> &'static [&'static str] {
        match self {
            Category::Motor => MOTOR_KINDS,
            Category::Gearbox => GEARBOX_KINDS,
            _ => &[],
        }
    }

    /// A category from its name or a common alias (`motors`, `rotary`, `torsion-spring`, …).
    pub fn parse(text: &str) -> Option<Category> {
        let t = normalise_word(text);
        Some(match t.as_str() {
            "motor" | "motors" => Category::Motor,
            "gearbox" | "gearboxes" | "gear" | "gears" | "reducer" | "reducers" => {
                Category::Gearbox
            }
            "cylinder" | "cylinders" | "hydraulic-cylinder" | "hydraulic-cylinders" => {
                Category::Cylinder
            }
            "rotary-hydraulic"
            | "rotary"
            | "rotary-hydraulic-actuator"
            | "rotary-hydraulic-actuators"
            | "hydraulic-motor" => Category::RotaryHydraulic,
            "spring" | "springs" | "torsion-spring" | "torsion-springs" => Category::Spring,
            _ => return None,
        })
    }

    /// Index of a field by base name or column name.
    pub fn field_index(self, name: &str) -> Option<usize> {
        use std::collections::HashMap;
        use std::sync::OnceLock;
        static INDEX: OnceLock<Vec<HashMap<&'static str, usize>>> = OnceLock::new();
        let index = INDEX.get_or_init(|| {
            Category::ALL
                .iter()
                .map(|c| {
                    let mut m = HashMap::new();
                    for (i, f) in c.fields().iter().enumerate() {
                        m.insert(f.name, i);
                        m.insert(f.column, i);
                    }
                    m
                })
                .collect()
        });
        index[self as usize].get(name).copied()
    }

    /// The columns `list` shows by default.
    pub fn summary_columns(self) -> &'static [&'static str] {
        match self {
            Category::Motor => &[
                "part",
                "kind",
                "manufacturer",
                "family",
                "nominal_voltage_V",
                "nominal_torque_Nm",
                "stall_torque_Nm",
                "no_load_speed_radps",
                "rotor_inertia_kgm2",
                "mass_kg",
            ],
            Category::Gearbox => &[
                "part",
                "kind",
                "manufacturer",
                "series",
                "ratio",
                "rated_torque_Nm",
                "repeated_peak_torque_Nm",
                "momentary_peak_torque_Nm",
                "max_input_speed_radps",
                "input_inertia_kgm2",
                "mass_kg",
            ],
            Category::Cylinder => &[
                "part",
                "manufacturer",
                "bore_m",
                "rod_m",
                "stroke_m",
                "max_pressure_Pa",
                "mass_kg",
            ],
            Category::RotaryHydraulic => &[
                "part",
                "manufacturer",
                "displacement_m3_per_rad",
                "max_pressure_Pa",
                "max_torque_Nm",
                "mass_kg",
            ],
            Category::Spring => &[
                "part",
                "manufacturer",
                "stiffness_Nm_per_rad",
                "stiffness_min_Nm_per_rad",
                "stiffness_max_Nm_per_rad",
                "max_deflection_rad",
                "mass_kg",
            ],
        }
    }
}

impl fmt::Display for Category {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Lower case, `_` and spaces as `-`, trimmed.
pub(crate) fn normalise_word(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .map(|c| if c == '_' || c == ' ' { '-' } else { c })
        .collect()
}

/// Motor kinds.
pub const MOTOR_KINDS: &[&str] = &["brushless", "brushed", "frameless", "quasi-direct-drive"];
/// Gearbox kinds.
pub const GEARBOX_KINDS: &[&str] = &["strain-wave", "planetary", "cycloidal"];
/// Rated-life conventions.
pub const LIFE_CONVENTIONS: &[&str] = &["L10", "L50"];

/// A kind from its name or a common alias; `None` if unknown.
pub(crate) fn canonical_choice(options: &[&'static str], text: &str) -> Option<&'static str> {
    let t = normalise_word(text);
    let alias = match t.as_str() {
        "bldc" | "ec" | "brushless-dc" => "brushless",
        "dc" | "brushed-dc" => "brushed",
        "qdd" | "quasi-direct" => "quasi-direct-drive",
        "harmonic" | "harmonic-drive" | "strainwave" => "strain-wave",
        "cycloid" | "rv" => "cycloidal",
        "l10" => "L10",
        "l50" => "L50",
        other => other,
    };
    options.iter().copied().find(|o| *o == alias)
}

/// Physical quantity of a numeric column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// N·m (also mN·m).
    Torque,
    /// rad/s (also rpm).
    AngularVelocity,
    /// A (also mA).
    Current,
    /// V.
    Voltage,
    /// W (also kW).
    Power,
    /// Ω (also mΩ).
    Resistance,
    /// H (also mH, µH).
    Inductance,
    /// Moment of inertia, kg·m² (also g·cm², kg·cm²).
    Inertia,
    /// N·m/A (also mN·m/A).
    TorqueConstant,
    /// rad/s/V (also rpm/V).
    SpeedConstant,
    /// K/W.
    ThermalResistance,
    /// s (also ms, h).
    Time,
    /// Absolute temperature, K (also °C).
    Temperature,
    /// kg (also g).
    Mass,
    /// m (also mm).
    Length,
    /// Pa (also MPa, bar).
    Pressure,
    /// Displaced volume per angle, m³/rad (also cm³/rad, cm³/rev).
    Displacement,
    /// N·m/rad (also N·m/deg, N·m/arcmin).
    RotationalStiffness,
    /// rad (also deg, arcmin).
    Angle,
    /// 0–1, or `_pct`.
    Fraction,
    /// Ratios, prices.
    Dimensionless,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Conv {
    Identity,
    /// × 10^k, done on the decimal text when reading a file, so `75.3` mA is stored as the
    /// double nearest to 0.0753 A.
    Pow10(i32),
    Mul(f64),
    Div(f64),
    Add(f64),
}

/// One accepted unit of a quantity: the column-name suffix, its symbol, and the conversion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// Column-name suffix (`mNm` in `nominal_torque_mNm`); empty for dimensionless columns.
    pub suffix: &'static str,
    /// Printed symbol.
    pub symbol: &'static str,
    conv: Conv,
}

impl UnitDef {
    const fn new(suffix: &'static str, symbol: &'static str, conv: Conv) -> Self {
        Self {
            suffix,
            symbol,
            conv,
        }
    }
    /// This unit's value in SI.
    pub fn to_si(&self, v: f64) -> f64 {
        match self.conv {
            Conv::Identity => v,
            Conv::Pow10(k) if k >= 0 => v * 10f64.powi(k),
            Conv::Pow10(k) => v / 10f64.powi(-k),
            Conv::Mul(k) => v * k,
            Conv::Div(k) => v / k,
            Conv::Add(k) => v + k,
        }
    }
    /// An SI value in this unit.
    pub fn from_si(&self, v: f64) -> f64 {
        match self.conv {
            Conv::Identity => v,
            Conv::Pow10(k) if k >= 0 => v / 10f64.powi(k),
            Conv::Pow10(k) => v * 10f64.powi(-k),
            Conv::Mul(k) => v / k,
            Conv::Div(k) => v * k,
            Conv::Add(k) => v - k,
        }
    }
    /// True for the SI unit.
    pub fn is_si(&self) -> bool {
        self.conv == Conv::Identity
    }

    /// A decimal number as written, in SI: a power-of-ten unit moves the exponent of the text
    /// (exact), any other unit converts the parsed number.
    pub fn text_to_si(&self, text: &str) -> Option<f64> {
        match self.conv {
            Conv::Pow10(k) => {
                let (mantissa, exp) = match text.find(['e', 'E']) {
                    Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
                    None => (text, 0),
                };
                let e = exp.checked_add(k)?;
                format!("{mantissa}e{e}").parse().ok()
            }
            _ => text.parse().ok().map(|v| self.to_si(v)),
        }
    }
}

use Conv::{Add as CAdd, Identity as CId, Mul as CMul, Pow10 as P10};

const U_TORQUE: &[UnitDef] = &[
    UnitDef::new("Nm", "N·m", CId),
    UnitDef::new("mNm", "mN·m", P10(-3)),
];
const U_SPEED: &[UnitDef] = &[
    UnitDef::new("radps", "rad/s", CId),
    UnitDef::new("rpm", "rpm", CMul(PI / 30.0)),
];
const U_CURRENT: &[UnitDef] = &[
    UnitDef::new("A", "A", CId),
    UnitDef::new("mA", "mA", P10(-3)),
];
const U_VOLTAGE: &[UnitDef] = &[UnitDef::new("V", "V", CId)];
const U_POWER: &[UnitDef] = &[
    UnitDef::new("W", "W", CId),
    UnitDef::new("kW", "kW", P10(3)),
];
const U_RESISTANCE: &[UnitDef] = &[
    UnitDef::new("ohm", "Ω", CId),
    UnitDef::new("mohm", "mΩ", P10(-3)),
];
const U_INDUCTANCE: &[UnitDef] = &[
    UnitDef::new("H", "H", CId),
    UnitDef::new("mH", "mH", P10(-3)),
    UnitDef::new("uH", "µH", P10(-6)),
];
const U_INERTIA: &[UnitDef] = &[
    UnitDef::new("kgm2", "kg·m²", CId),
    UnitDef::new("gcm2", "g·cm²", P10(-7)),
    UnitDef::new("kgcm2", "kg·cm²", P10(-4)),
];
const U_KT: &[UnitDef] = &[
    UnitDef::new("Nm_per_A", "N·m/A", CId),
    UnitDef::new("mNm_per_A", "mN·m/A", P10(-3)),
];
const U_KN: &[UnitDef] = &[
    UnitDef::new("radps_per_V", "rad/s/V", CId),
    UnitDef::new("rpm_per_V", "rpm/V", CMul(PI / 30.0)),
];
const U_RTH: &[UnitDef] = &[UnitDef::new("K_per_W", "K/W", CId)];
const U_TIME: &[UnitDef] = &[
    UnitDef::new("s", "s", CId),
    UnitDef::new("ms", "ms", P10(-3)),
    UnitDef::new("h", "h", CMul(3600.0)),
];
const U_TEMPERATURE: &[UnitDef] = &[
    UnitDef::new("K", "K", CId),
    UnitDef::new("degC", "°C", CAdd(273.15)),
];
const U_MASS: &[UnitDef] = &[
    UnitDef::new("kg", "kg", CId),
    UnitDef::new("g", "g", P10(-3)),
];
const U_LENGTH: &[UnitDef] = &[
    UnitDef::new("m", "m", CId),
    UnitDef::new("mm", "mm", P10(-3)),
];
const U_PRESSURE: &[UnitDef] = &[
    UnitDef::new("Pa", "Pa", CId),
    UnitDef::new("MPa", "MPa", P10(6)),
    UnitDef::new("bar", "bar", P10(5)),
];
const U_DISPLACEMENT: &[UnitDef] = &[
    UnitDef::new("m3_per_rad", "m³/rad", CId),
    UnitDef::new("cm3_per_rad", "cm³/rad", P10(-6)),
    UnitDef::new("cm3_per_rev", "cm³/rev", Conv::Div(2e6 * PI)),
];
const U_STIFFNESS: &[UnitDef] = &[
    UnitDef::new("Nm_per_rad", "N·m/rad", CId),
    UnitDef::new("Nm_per_deg", "N·m/deg", CMul(180.0 / PI)),
    UnitDef::new("Nm_per_arcmin", "N·m/arcmin", CMul(10800.0 / PI)),
];
const U_ANGLE: &[UnitDef] = &[
    UnitDef::new("rad", "rad", CId),
    UnitDef::new("deg", "deg", CMul(PI / 180.0)),
    UnitDef::new("arcmin", "arcmin", CMul(PI / 10800.0)),
];
const U_FRACTION: &[UnitDef] = &[UnitDef::new("", "", CId), UnitDef::new("pct", "%", P10(-2))];
const U_NONE: &[UnitDef] = &[UnitDef::new("", "", CId)];

impl Quantity {
    /// Accepted units; the first is SI (the stored one).
    pub fn units(self) -> &'static [UnitDef] {
        match self {
            Quantity::Torque => U_TORQUE,
            Quantity::AngularVelocity => U_SPEED,
            Quantity::Current => U_CURRENT,
            Quantity::Voltage => U_VOLTAGE,
            Quantity::Power => U_POWER,
            Quantity::Resistance => U_RESISTANCE,
            Quantity::Inductance => U_INDUCTANCE,
            Quantity::Inertia => U_INERTIA,
            Quantity::TorqueConstant => U_KT,
            Quantity::SpeedConstant => U_KN,
            Quantity::ThermalResistance => U_RTH,
            Quantity::Time => U_TIME,
            Quantity::Temperature => U_TEMPERATURE,
            Quantity::Mass => U_MASS,
            Quantity::Length => U_LENGTH,
            Quantity::Pressure => U_PRESSURE,
            Quantity::Displacement => U_DISPLACEMENT,
            Quantity::RotationalStiffness => U_STIFFNESS,
            Quantity::Angle => U_ANGLE,
            Quantity::Fraction => U_FRACTION,
            Quantity::Dimensionless => U_NONE,
        }
    }
    /// The SI unit.
    pub fn si(self) -> &'static UnitDef {
        &self.units()[0]
    }
    /// The usual datasheet unit for an SI value of this size, if different from SI (`show`
    /// prints both): mN·m below 10 N·m, g below 1 kg, arcmin below 0.01 rad, rpm, g·cm², mH,
    /// °C, %, mm, MPa, …
    pub fn datasheet(self, si: f64) -> Option<&'static UnitDef> {
        let u = self.units();
        match self {
            Quantity::Torque | Quantity::TorqueConstant if si.abs() < 10.0 => Some(&u[1]),
            Quantity::Mass | Quantity::Length if si.abs() < 1.0 => Some(&u[1]),
            Quantity::Angle if si.abs() < 0.01 => Some(&u[2]),
            Quantity::Angle => Some(&u[1]),
            Quantity::AngularVelocity
            | Quantity::Inertia
            | Quantity::Inductance
            | Quantity::SpeedConstant
            | Quantity::Temperature
            | Quantity::Pressure
            | Quantity::Displacement
            | Quantity::Fraction => u.get(1),
            _ => None,
        }
    }
}

/// The type of a column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FieldType {
    /// A number of this quantity, stored in SI.
    Real(Quantity),
    /// An integer.
    Integer,
    /// Free text.
    Text,
    /// Text restricted to these values.
    Choice(&'static [&'static str]),
}

/// A value's validation rule (the same rule is a `CHECK` constraint of the table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// No constraint.
    Any,
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
    /// ≥ 1 (ratios, pole pairs).
    AtLeastOne,
    /// 0 < x ≤ 1.
    Fraction,
    /// lo ≤ x ≤ hi; the text says what it means.
    Range(f64, f64, &'static str),
    /// The catalog key: 1–200 characters, no surrounding space, no control characters.
    PartKey,
    /// Not empty.
    NonEmpty,
    /// Three capital letters (ISO 4217).
    Currency,
    /// 0 or 1 (a flag; empty = 0).
    Flag,
    /// A JSON object column → derivation ([`crate::provenance::Derived`]).
    Derivations,
    /// A JSON object column → source text ([`crate::provenance::FieldSources`]).
    FieldSources,
}

/// One column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldSpec {
    /// Base name without unit (`nominal_torque`).
    pub name: &'static str,
    /// SQL column name, with the SI unit (`nominal_torque_Nm`).
    pub column: &'static str,
    /// The column's type (and quantity).
    pub ty: FieldType,
    /// The validation rule.
    pub rule: Rule,
    /// True if a row must have a value (NOT NULL).
    pub required: bool,
    /// One line for the docs and `show`.
    pub doc: &'static str,
}

impl FieldSpec {
    /// The quantity of a numeric column.
    pub fn quantity(&self) -> Option<Quantity> {
        match self.ty {
            FieldType::Real(q) => Some(q),
            _ => None,
        }
    }

    /// True for REAL and INTEGER columns.
    pub fn is_numeric(&self) -> bool {
        matches!(self.ty, FieldType::Real(_) | FieldType::Integer)
    }

    /// Every column name this field accepts at the boundary, with the unit each implies.
    pub fn accepted_columns(&self) -> Vec<(String, &'static UnitDef)> {
        match self.ty {
            FieldType::Real(q) => q
                .units()
                .iter()
                .map(|u| {
                    let name = if u.suffix.is_empty() {
                        self.name.to_string()
                    } else {
                        format!("{}_{}", self.name, u.suffix)
                    };
                    (name, u)
                })
                .collect(),
            _ => vec![(self.name.to_string(), &U_NONE[0])],
        }
    }

    /// The unit a boundary column name implies, if it names this field.
    pub fn unit_of_column(&self, column: &str) -> Option<&'static UnitDef> {
        if column == self.column {
            return Some(match self.ty {
                FieldType::Real(q) => q.si(),
                _ => &U_NONE[0],
            });
        }
        match self.ty {
            FieldType::Real(q) => {
                let rest = column.strip_prefix(self.name)?;
                if rest.is_empty() {
                    return q.units().iter().find(|u| u.suffix.is_empty());
                }
                let suffix = rest.strip_prefix('_')?;
                q.units().iter().find(|u| u.suffix == suffix)
            }
            _ => None,
        }
    }
}

const fn real(
    name: &'static str,
    column: &'static str,
    q: Quantity,
    rule: Rule,
    doc: &'static str,
) -> FieldSpec {
    FieldSpec {
        name,
        column,
        ty: FieldType::Real(q),
        rule,
        required: false,
        doc,
    }
}

const fn text(name: &'static str, doc: &'static str) -> FieldSpec {
    FieldSpec {
        name,
        column: name,
        ty: FieldType::Text,
        rule: Rule::Any,
        required: false,
        doc,
    }
}

const PART: FieldSpec = FieldSpec {
    name: "part",
    column: "part",
    ty: FieldType::Text,
    rule: Rule::PartKey,
    required: true,
    doc: "Exoforge's key of the row: unique over the whole catalog (defaults to part_number)",
};
const PART_NUMBER: FieldSpec = text(
    "part_number",
    "the maker's order number, as printed (not unique: editions of one part share it)",
);
const MANUFACTURER: FieldSpec = text("manufacturer", "maker");
const MASS: FieldSpec = real("mass", "mass_kg", Quantity::Mass, Rule::Positive, "mass");
const PRICE: FieldSpec = real(
    "price",
    "price",
    Quantity::Dimensionless,
    Rule::NonNegative,
    "price in `currency`, as printed",
);
const CURRENCY: FieldSpec = FieldSpec {
    name: "currency",
    column: "currency",
    ty: FieldType::Text,
    rule: Rule::Currency,
    required: false,
    doc: "ISO 4217 code of the price",
};
const SOURCE: FieldSpec = FieldSpec {
    name: "source",
    column: "source",
    ty: FieldType::Text,
    rule: Rule::NonEmpty,
    required: true,
    doc: "where the figures come from (document, edition, page, who transcribed them)",
};
const NOTES: FieldSpec = text("notes", "doubts, conventions, figures seen but not stored");
const IDENTITY_UNCERTAIN: FieldSpec = FieldSpec {
    name: "identity_uncertain",
    column: "identity_uncertain",
    ty: FieldType::Integer,
    rule: Rule::Flag,
    required: false,
    doc: "1 if the row's identity is not established (the notes say why); a design skips it unless allowed",
};
const DERIVED: FieldSpec = FieldSpec {
    name: "derived",
    column: "derived",
    ty: FieldType::Text,
    rule: Rule::Derivations,
    required: false,
    doc: "figures no source gives, derived by a rule: JSON {column: {rule, basis, from}}",
};
const FIELD_SOURCES: FieldSpec = FieldSpec {
    name: "field_sources",
    column: "field_sources",
    ty: FieldType::Text,
    rule: Rule::FieldSources,
    required: false,
    doc: "figures from another document than `source`: JSON {column: source}",
};

const fn kind(options: &'static [&'static str]) -> FieldSpec {
    FieldSpec {
        name: "kind",
        column: "kind",
        ty: FieldType::Choice(options),
        rule: Rule::Any,
        required: true,
        doc: "kind of part",
    }
}

use Quantity as Q;
use Rule::{AtLeastOne, NonNegative, Positive};

/// Columns of `motors`.
pub const MOTOR_FIELDS: &[FieldSpec] = &[
    PART,
    PART_NUMBER,
    kind(MOTOR_KINDS),
    MANUFACTURER,
    text("family", "product family (EC 90 flat, EC-i 40, AK80-9, …)"),
    text(
        "variant",
        "variant within the family (sensor, cover, winding, …)",
    ),
    real(
        "assigned_power",
        "assigned_power_W",
        Q::Power,
        Positive,
        "assigned power rating",
    ),
    real(
        "nominal_voltage",
        "nominal_voltage_V",
        Q::Voltage,
        Positive,
        "nominal voltage",
    ),
    real(
        "no_load_speed",
        "no_load_speed_radps",
        Q::AngularVelocity,
        Positive,
        "no-load speed at nominal voltage",
    ),
    real(
        "no_load_current",
        "no_load_current_A",
        Q::Current,
        Positive,
        "no-load current",
    ),
    real(
        "nominal_speed",
        "nominal_speed_radps",
        Q::AngularVelocity,
        Positive,
        "nominal speed",
    ),
    real(
        "nominal_torque",
        "nominal_torque_Nm",
        Q::Torque,
        Positive,
        "nominal torque (max. continuous torque)",
    ),
    real(
        "nominal_current",
        "nominal_current_A",
        Q::Current,
        Positive,
        "nominal current (max. continuous current)",
    ),
    real(
        "stall_torque",
        "stall_torque_Nm",
        Q::Torque,
        Positive,
        "stall torque at nominal voltage",
    ),
    real(
        "stall_current",
        "stall_current_A",
        Q::Current,
        Positive,
        "stall (starting) current",
    ),
    real(
        "continuous_stall_torque",
        "continuous_stall_torque_Nm",
        Q::Torque,
        Positive,
        "continuous torque at standstill (frameless/servo datasheets)",
    ),
    real(
        "continuous_stall_current",
        "continuous_stall_current_A",
        Q::Current,
        Positive,
        "continuous current at standstill",
    ),
    real(
        "peak_torque",
        "peak_torque_Nm",
        Q::Torque,
        Positive,
        "peak (momentary, current-limited) torque",
    ),
    real(
        "peak_current",
        "peak_current_A",
        Q::Current,
        Positive,
        "peak current",
    ),
    real(
        "max_speed",
        "max_speed_radps",
        Q::AngularVelocity,
        Positive,
        "maximum permissible speed",
    ),
    real(
        "max_efficiency",
        "max_efficiency",
        Q::Fraction,
        Rule::Fraction,
        "maximum efficiency (fraction)",
    ),
    real(
        "torque_constant",
        "torque_constant_Nm_per_A",
        Q::TorqueConstant,
        Positive,
        "torque constant of the motor itself",
    ),
    real(
        "speed_constant",
        "speed_constant_radps_per_V",
        Q::SpeedConstant,
        Positive,
        "speed constant",
    ),
    real(
        "terminal_resistance",
        "terminal_resistance_ohm",
        Q::Resistance,
        Positive,
        "terminal resistance (phase to phase)",
    ),
    real(
        "terminal_inductance",
        "terminal_inductance_H",
        Q::Inductance,
        Positive,
        "terminal inductance (phase to phase)",
    ),
    real(
        "rotor_inertia",
        "rotor_inertia_kgm2",
        Q::Inertia,
        Positive,
        "rotor inertia",
    ),
    real(
        "thermal_resistance_winding_housing",
        "thermal_resistance_winding_housing_K_per_W",
        Q::ThermalResistance,
        Positive,
        "thermal resistance winding–housing",
    ),
    real(
        "thermal_resistance_housing_ambient",
        "thermal_resistance_housing_ambient_K_per_W",
        Q::ThermalResistance,
        Positive,
        "thermal resistance housing–ambient",
    ),
    real(
        "thermal_time_constant_winding",
        "thermal_time_constant_winding_s",
        Q::Time,
        Positive,
        "thermal time constant of the winding",
    ),
    real(
        "thermal_time_constant_motor",
        "thermal_time_constant_motor_s",
        Q::Time,
        Positive,
        "thermal time constant of the motor",
    ),
    real(
        "max_winding_temperature",
        "max_winding_temperature_K",
        Q::Temperature,
        Rule::Range(
            273.15,
            773.15,
            "0–500 °C; a Celsius figure goes in max_winding_temperature_degC",
        ),
        "maximum permissible winding temperature",
    ),
    FieldSpec {
        name: "pole_pairs",
        column: "pole_pairs",
        ty: FieldType::Integer,
        rule: AtLeastOne,
        required: false,
        doc: "number of pole pairs",
    },
    real(
        "integrated_ratio",
        "integrated_ratio",
        Q::Dimensionless,
        AtLeastOne,
        "ratio of a gear built into the actuator; when set, torques and speeds are at its output",
    ),
    real(
        "backlash",
        "backlash_rad",
        Q::Angle,
        NonNegative,
        "backlash of the integrated gear",
    ),
    MASS,
    PRICE,
    CURRENCY,
    SOURCE,
    NOTES,
    IDENTITY_UNCERTAIN,
    DERIVED,
    FIELD_SOURCES,
];

/// Columns of `gearboxes`.
pub const GEARBOX_FIELDS: &[FieldSpec] = &[
    PART,
    PART_NUMBER,
    kind(GEARBOX_KINDS),
    MANUFACTURER,
    text("series", "series (CSG, SHG, CSF-2UH, AF, …)"),
    text("size", "size as printed (14, 20, 042, …)"),
    FieldSpec {
        name: "ratio",
        column: "ratio",
        ty: FieldType::Real(Q::Dimensionless),
        rule: AtLeastOne,
        required: true,
        doc: "reduction ratio (input speed / output speed)",
    },
    real(
        "rated_torque",
        "rated_torque_Nm",
        Q::Torque,
        Positive,
        "rated output torque",
    ),
    real(
        "rated_input_speed",
        "rated_input_speed_radps",
        Q::AngularVelocity,
        Positive,
        "input speed at which the rated torque is given",
    ),
    real(
        "average_torque_limit",
        "average_torque_limit_Nm",
        Q::Torque,
        Positive,
        "limit for the average load torque",
    ),
    real(
        "repeated_peak_torque",
        "repeated_peak_torque_Nm",
        Q::Torque,
        Positive,
        "limit for repeated peak torque (start/stop)",
    ),
    real(
        "momentary_peak_torque",
        "momentary_peak_torque_Nm",
        Q::Torque,
        Positive,
        "limit for momentary peak torque (collision, emergency stop)",
    ),
    real(
        "max_input_speed",
        "max_input_speed_radps",
        Q::AngularVelocity,
        Positive,
        "maximum input speed",
    ),
    real(
        "average_input_speed",
        "average_input_speed_radps",
        Q::AngularVelocity,
        Positive,
        "limit for the average input speed",
    ),
    real(
        "input_inertia",
        "input_inertia_kgm2",
        Q::Inertia,
        Positive,
        "moment of inertia at the input",
    ),
    real(
        "torsional_stiffness",
        "torsional_stiffness_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "torsional stiffness (single value)",
    ),
    real(
        "stiffness_t1",
        "stiffness_t1_Nm",
        Q::Torque,
        Positive,
        "strain-wave stiffness curve: end of the K1 region",
    ),
    real(
        "stiffness_t2",
        "stiffness_t2_Nm",
        Q::Torque,
        Positive,
        "strain-wave stiffness curve: end of the K2 region",
    ),
    real(
        "stiffness_k1",
        "stiffness_k1_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "stiffness from 0 to T1",
    ),
    real(
        "stiffness_k2",
        "stiffness_k2_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "stiffness from T1 to T2",
    ),
    real(
        "stiffness_k3",
        "stiffness_k3_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "stiffness above T2",
    ),
    real(
        "starting_torque",
        "starting_torque_Nm",
        Q::Torque,
        Positive,
        "no-load starting torque at the input",
    ),
    real(
        "backdriving_torque",
        "backdriving_torque_Nm",
        Q::Torque,
        Positive,
        "no-load back-driving torque at the output",
    ),
    real(
        "backlash",
        "backlash_rad",
        Q::Angle,
        NonNegative,
        "backlash",
    ),
    real(
        "efficiency",
        "efficiency",
        Q::Fraction,
        Rule::Fraction,
        "efficiency (fraction), if printed",
    ),
    MASS,
    real(
        "rated_life",
        "rated_life_s",
        Q::Time,
        Positive,
        "rated life at the rated torque and input speed",
    ),
    FieldSpec {
        name: "life_convention",
        column: "life_convention",
        ty: FieldType::Choice(LIFE_CONVENTIONS),
        rule: Rule::Any,
        required: false,
        doc: "what the rated life means: L10 (90 % survive) or L50 (average life)",
    },
    PRICE,
    CURRENCY,
    SOURCE,
    NOTES,
    IDENTITY_UNCERTAIN,
    DERIVED,
    FIELD_SOURCES,
];

/// Columns of `hydraulic_cylinders`.
pub const CYLINDER_FIELDS: &[FieldSpec] = &[
    PART,
    PART_NUMBER,
    MANUFACTURER,
    text("series", "series"),
    real(
        "bore",
        "bore_m",
        Q::Length,
        Positive,
        "piston (bore) diameter",
    ),
    real("rod", "rod_m", Q::Length, Positive, "rod diameter"),
    real("stroke", "stroke_m", Q::Length, Positive, "stroke"),
    real(
        "retracted_length",
        "retracted_length_m",
        Q::Length,
        Positive,
        "length between the mounting points, retracted",
    ),
    real(
        "max_pressure",
        "max_pressure_Pa",
        Q::Pressure,
        Positive,
        "maximum working pressure",
    ),
    MASS,
    PRICE,
    CURRENCY,
    SOURCE,
    NOTES,
    IDENTITY_UNCERTAIN,
    DERIVED,
    FIELD_SOURCES,
];

/// Columns of `rotary_hydraulic_actuators`.
pub const ROTARY_FIELDS: &[FieldSpec] = &[
    PART,
    PART_NUMBER,
    MANUFACTURER,
    text("series", "series"),
    real(
        "displacement",
        "displacement_m3_per_rad",
        Q::Displacement,
        Positive,
        "displaced volume per radian",
    ),
    real(
        "max_pressure",
        "max_pressure_Pa",
        Q::Pressure,
        Positive,
        "maximum working pressure",
    ),
    real(
        "max_torque",
        "max_torque_Nm",
        Q::Torque,
        Positive,
        "maximum output torque",
    ),
    real(
        "rotation_range",
        "rotation_range_rad",
        Q::Angle,
        Positive,
        "range of rotation (vane motors)",
    ),
    MASS,
    PRICE,
    CURRENCY,
    SOURCE,
    NOTES,
    IDENTITY_UNCERTAIN,
    DERIVED,
    FIELD_SOURCES,
];

/// Columns of `torsion_springs`.
pub const SPRING_FIELDS: &[FieldSpec] = &[
    PART,
    PART_NUMBER,
    MANUFACTURER,
    text("series", "series"),
    real(
        "stiffness",
        "stiffness_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "nominal torsional stiffness",
    ),
    real(
        "stiffness_min",
        "stiffness_min_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "lowest stiffness of a printed range",
    ),
    real(
        "stiffness_max",
        "stiffness_max_Nm_per_rad",
        Q::RotationalStiffness,
        Positive,
        "highest stiffness of a printed range",
    ),
    real(
        "max_deflection",
        "max_deflection_rad",
        Q::Angle,
        Positive,
        "maximum deflection",
    ),
    real(
        "max_torque",
        "max_torque_Nm",
        Q::Torque,
        Positive,
        "maximum torque",
    ),
    MASS,
    PRICE,
    CURRENCY,
    SOURCE,
    NOTES,
    IDENTITY_UNCERTAIN,
    DERIVED,
    FIELD_SOURCES,
];

/// One value of a row, in SI.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// No value.
    Null,
    /// A number in SI.
    Real(f64),
    /// An integer (pole pairs, flags).
    Integer(i64),
    /// Text (keys, kinds, sources, JSON columns).
    Text(String),
}

impl Value {
    /// True for [`Value::Null`].
    pub fn is_null(&self) -> bool {
        matches!(self, Value::Null)
    }
    /// A real or integer value as `f64`; `None` for NULL and text.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Real(v) => Some(*v),
            Value::Integer(v) => Some(*v as f64),
            _ => None,
        }
    }
    /// A text value; `None` otherwise.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::Text(s) => Some(s),
            _ => None,
        }
    }
    /// The value as text for CSV (`{}` of f64 is the shortest string that reads back to the
    /// same number).
    pub fn to_csv(&self) -> String {
        match self {
            Value::Null => String::new(),
            Value::Real(v) => format!("{v}"),
            Value::Integer(v) => v.to_string(),
            Value::Text(s) => s.clone(),
        }
    }
}

/// One row of a table: a value per field of its category, in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// The table.
    pub category: Category,
    /// One value per field of [`Category::fields`], in that order.
    pub values: Vec<Value>,
}

impl Record {
    /// All NULL.
    pub fn empty(category: Category) -> Self {
        Self {
            category,
            values: vec![Value::Null; category.fields().len()],
        }
    }
    /// The value of a field by base or column name.
    pub fn get(&self, name: &str) -> Option<&Value> {
        self.category.field_index(name).map(|i| &self.values[i])
    }
    /// Sets a field by base or column name; false if the table has no such field.
    pub fn set(&mut self, name: &str, value: Value) -> bool {
        match self.category.field_index(name) {
            Some(i) => {
                self.values[i] = value;
                true
            }
            None => false,
        }
    }
    /// A numeric field by base or column name (SI); `None` if absent, NULL or text.
    pub fn real(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(Value::as_f64)
    }
    /// A text field by base or column name; `None` if absent, NULL or not text.
    pub fn text(&self, name: &str) -> Option<&str> {
        self.get(name).and_then(Value::as_str)
    }
    /// The catalog key.
    pub fn part(&self) -> &str {
        self.text("part").unwrap_or("")
    }
}

/// Reads one boundary cell of `field` written in `unit` into an SI value. Empty → NULL.
/// The error says what is allowed.
pub fn parse_cell(
    field: &FieldSpec,
    unit: &UnitDef,
    raw: &str,
    decimal_comma: bool,
) -> Result<Value, String> {
    let t = raw.trim();
    if t.is_empty() {
        return Ok(Value::Null);
    }
    match field.ty {
        FieldType::Real(_) => {
            let text = number_text(t, decimal_comma)?;
            let si = unit
                .text_to_si(&text)
                .ok_or_else(|| "must be a number (like 0.444 or 4.44e-1)".to_string())?;
            if !si.is_finite() {
                return Err("is out of range".into());
            }
            Ok(Value::Real(si))
        }
        FieldType::Integer => {
            let v = parse_number(t, decimal_comma)?;
            if v.fract() != 0.0 || v.abs() > 9.0e15 {
                return Err("must be a whole number".into());
            }
            Ok(Value::Integer(v as i64))
        }
        FieldType::Text => {
            // Line breaks and tabs are fine in free text (notes); never in a part key.
            if let Some(c) = t
                .chars()
                .find(|c| c.is_control() && !matches!(c, '\n' | '\r' | '\t'))
            {
                return Err(format!(
                    "contains a control character (U+{:04X}); only printable text is allowed",
                    c as u32
                ));
            }
            if t.chars().count() > 20_000 {
                return Err("is longer than 20000 characters".into());
            }
            Ok(Value::Text(t.to_string()))
        }
        FieldType::Choice(options) => match canonical_choice(options, t) {
            Some(c) => Ok(Value::Text(c.to_string())),
            None => Err(format!("is not known: allowed {}", options.join(", "))),
        },
    }
}

/// A decimal number as written in a datasheet; `decimal_comma` reads `1,5` as 1.5.
pub fn parse_number(t: &str, decimal_comma: bool) -> Result<f64, String> {
    let s = number_text(t, decimal_comma)?;
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| "must be a finite number (like 0.444 or 4.44e-1)".to_string())
}

/// The text of a plain decimal number (digits, one point, an optional exponent), with a
/// decimal comma turned into a point.
fn number_text(t: &str, decimal_comma: bool) -> Result<String, String> {
    let s = if decimal_comma {
        if t.contains('.') {
            return Err(
                "has a '.' in a file read with --decimal-comma (thousands separators are not \
                 supported; write 1234,5)"
                    .into(),
            );
        }
        t.replace(',', ".")
    } else {
        if t.contains(',') {
            return Err(
                "has a ',' (a decimal comma? pass --decimal-comma with --delimiter ';'); \
                 numbers are written 1234.5"
                    .into(),
            );
        }
        t.to_string()
    };
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut digits = i - digits_start;
    if i < b.len() && b[i] == b'.' {
        i += 1;
        let f = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        digits += i - f;
    }
    if digits > 0 && i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        i += 1;
        if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
            i += 1;
        }
        let e = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == e || i - e > 6 {
            i = usize::MAX;
        }
    }
    if digits == 0 || i != b.len() {
        return Err("must be a number (like 0.444 or 4.44e-1)".into());
    }
    Ok(s)
}

/// Checks one value against its field's rule; the error says what is allowed.
pub fn check_rule(field: &FieldSpec, value: &Value) -> Result<(), String> {
    if value.is_null() {
        return if field.required {
            Err(match field.ty {
                FieldType::Choice(options) => {
                    format!("is required: allowed {}", options.join(", "))
                }
                _ => "is required".into(),
            })
        } else {
            Ok(())
        };
    }
    if let Some(v) = value.as_f64() {
        if !v.is_finite() {
            return Err("must be a finite number".into());
        }
        let what = match field.quantity() {
            Some(Quantity::Mass) => " (a mass is > 0)",
            Some(Quantity::Torque) => " (a torque rating is > 0)",
            Some(Quantity::Voltage) => " (a voltage rating is > 0)",
            Some(Quantity::Inertia) => " (an inertia is > 0)",
            _ => "",
        };
        return match field.rule {
            Rule::Positive if v <= 0.0 => Err(format!("must be > 0{what}")),
            Rule::NonNegative if v < 0.0 => Err("must be ≥ 0".into()),
            Rule::AtLeastOne if v < 1.0 => Err(if field.name.contains("ratio") {
                "must be ≥ 1 (input speed / output speed of a reduction; below 1 would be a \
                 speed-up)"
                    .into()
            } else {
                "must be ≥ 1".into()
            }),
            Rule::Fraction if !(v > 0.0 && v <= 1.0) => {
                Err("must be a fraction 0 < x ≤ 1 (or a percentage in a _pct column)".into())
            }
            Rule::Range(lo, hi, what) if !(lo..=hi).contains(&v) => {
                Err(format!("must be between {lo} and {hi} ({what})"))
            }
            Rule::Flag if v != 0.0 && v != 1.0 => Err("must be 1 (yes) or 0 (no)".into()),
            _ => Ok(()),
        };
    }
    let s = value.as_str().unwrap_or("");
    match field.rule {
        Rule::PartKey => {
            if s.trim() != s || s.is_empty() {
                Err("must not be empty or start/end with spaces".into())
            } else if s.chars().count() > 200 {
                Err("must be at most 200 characters".into())
            } else if s.chars().any(char::is_control) {
                Err("must not contain control characters".into())
            } else {
                Ok(())
            }
        }
        Rule::Derivations => crate::provenance::Derived::parse(s).map(|_| ()),
        Rule::FieldSources => crate::provenance::FieldSources::parse(s).map(|_| ()),
        Rule::NonEmpty if s.trim().is_empty() => Err("must not be empty".into()),
        Rule::Currency if !(s.len() == 3 && s.chars().all(|c| c.is_ascii_uppercase())) => {
            Err("must be an ISO 4217 code of three capital letters (EUR, USD, …)".into())
        }
        _ => Ok(()),
    }
}

/// A problem with one field of a row.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldProblem {
    /// Index into the category's fields.
    pub field: usize,
    /// What is wrong and what is allowed, e.g. "must be > 0".
    pub message: String,
}

/// Validates a whole row: every field's rule, then the rules between fields.
pub fn validate(record: &Record) -> Vec<FieldProblem> {
    let fields = record.category.fields();
    let mut problems: Vec<FieldProblem> = fields
        .iter()
        .zip(&record.values)
        .enumerate()
        .filter_map(|(i, (f, v))| {
            check_rule(f, v)
                .err()
                .map(|message| FieldProblem { field: i, message })
        })
        .collect();
    let bad: Vec<usize> = problems.iter().map(|p| p.field).collect();
    let r = |name: &str| -> Option<f64> {
        let i = record.category.field_index(name)?;
        if bad.contains(&i) {
            None
        } else {
            record.values[i].as_f64()
        }
    };
    let mut order = |low: &str, high: &str, what: &str| {
        if let (Some(a), Some(b)) = (r(low), r(high)) {
            if a > b {
                let field = record.category.field_index(high).unwrap_or(0);
                let low_spec = &fields[record.category.field_index(low).unwrap_or(0)];
                problems.push(FieldProblem {
                    field,
                    message: format!(
                        "must be ≥ {} ({} {}): {what}",
                        low_spec.column,
                        display_value(a),
                        low_spec.quantity().map_or("", |q| q.si().symbol)
                    ),
                });
            }
        }
    };
    match record.category {
        Category::Motor => {
            order(
                "nominal_torque",
                "stall_torque",
                "stall torque below nominal torque",
            );
            order(
                "nominal_torque",
                "peak_torque",
                "peak torque below nominal torque",
            );
            order(
                "continuous_stall_torque",
                "peak_torque",
                "peak torque below continuous stall torque",
            );
            order(
                "nominal_current",
                "stall_current",
                "stall current below nominal current",
            );
            order(
                "nominal_current",
                "peak_current",
                "peak current below nominal current",
            );
            order(
                "continuous_stall_current",
                "peak_current",
                "peak current below continuous stall current",
            );
            order(
                "nominal_speed",
                "no_load_speed",
                "no-load speed below nominal speed",
            );
            order(
                "nominal_speed",
                "max_speed",
                "maximum speed below nominal speed",
            );
        }
        Category::Gearbox => {
            order(
                "repeated_peak_torque",
                "momentary_peak_torque",
                "momentary peak limit below repeated peak limit",
            );
            order(
                "average_torque_limit",
                "repeated_peak_torque",
                "repeated peak limit below average torque limit",
            );
            order(
                "rated_torque",
                "repeated_peak_torque",
                "repeated peak limit below rated torque",
            );
            order(
                "rated_torque",
                "momentary_peak_torque",
                "momentary peak limit below rated torque",
            );
            order(
                "average_input_speed",
                "max_input_speed",
                "maximum input speed below average input speed limit",
            );
            order(
                "rated_input_speed",
                "max_input_speed",
                "maximum input speed below rated input speed",
            );
            order("stiffness_t1", "stiffness_t2", "T2 below T1");
            order("stiffness_k1", "stiffness_k2", "K2 below K1");
            order("stiffness_k2", "stiffness_k3", "K3 below K2");
        }
        Category::Cylinder => {
            if let (Some(rod), Some(bore)) = (r("rod"), r("bore")) {
                if rod >= bore {
                    problems.push(FieldProblem {
                        field: record.category.field_index("rod").unwrap_or(0),
                        message: format!("must be < bore_m ({} m)", display_value(bore)),
                    });
                }
            }
        }
        Category::RotaryHydraulic => {
            if let (Some(d), Some(p), Some(t)) =
                (r("displacement"), r("max_pressure"), r("max_torque"))
            {
                let ideal = d * p;
                if t > ideal * (1.0 + 1e-9) {
                    problems.push(FieldProblem {
                        field: record.category.field_index("max_torque").unwrap_or(0),
                        message: format!(
                            "must be ≤ displacement × max pressure = {} N·m (no actuator beats the \
                             lossless torque)",
                            display_value(ideal)
                        ),
                    });
                }
            }
        }
        Category::Spring => {
            order("stiffness_min", "stiffness_max", "range upside down");
            order(
                "stiffness_min",
                "stiffness",
                "nominal stiffness below the range",
            );
            order(
                "stiffness",
                "stiffness_max",
                "nominal stiffness above the range",
            );
        }
    }
    // Provenance maps name figures of this table that are present.
    for (name, keys) in [
        (
            "derived",
            record
                .text("derived")
                .and_then(|t| crate::provenance::Derived::parse(t).ok())
                .map(|d| d.0.into_keys().collect::<Vec<_>>()),
        ),
        (
            "field_sources",
            record
                .text("field_sources")
                .and_then(|t| crate::provenance::FieldSources::parse(t).ok())
                .map(|d| d.0.into_keys().collect::<Vec<_>>()),
        ),
    ] {
        let field = record.category.field_index(name).unwrap_or(0);
        for key in keys.unwrap_or_default() {
            let spec = fields.iter().find(|f| f.column == key);
            let message = match spec {
                Some(f) if !f.is_numeric() => {
                    format!("names {key}, which is not a figure (allowed: the numeric SI columns)")
                }
                Some(f) if record.get(f.name).is_none_or(Value::is_null) => {
                    format!("names {key}, which is empty in this row")
                }
                Some(_) => continue,
                None => format!(
                    "names {key:?}, not a column of {} (use the SI column name, e.g. rotor_inertia_kgm2)",
                    record.category.table()
                ),
            };
            problems.push(FieldProblem { field, message });
        }
    }
    // A price needs its currency.
    if let (Some(_), None) = (r("price"), record.text("currency")) {
        if let Some(i) = record.category.field_index("currency") {
            if !bad.contains(&i) {
                problems.push(FieldProblem {
                    field: i,
                    message: "is required when a price is given".into(),
                });
            }
        }
    }
    if record.category == Category::Gearbox {
        if let (Some(_), None) = (r("rated_life"), record.text("life_convention")) {
            problems.push(FieldProblem {
                field: record.category.field_index("life_convention").unwrap_or(0),
                message: "is required with rated_life: allowed L10, L50".into(),
            });
        }
    }
    problems
}

/// A number for a message: up to 6 significant digits.
pub fn display_value(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) {
        format!("{v:.5e}")
    } else {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_names_carry_the_si_unit() {
        for c in Category::ALL {
            for f in c.fields() {
                if let FieldType::Real(q) = f.ty {
                    let si = q.si();
                    let expect = if si.suffix.is_empty() {
                        f.name.to_string()
                    } else {
                        format!("{}_{}", f.name, si.suffix)
                    };
                    assert_eq!(f.column, expect, "{c}");
                } else {
                    assert_eq!(f.column, f.name);
                }
            }
            // Every boundary column resolves to exactly one field.
            for f in c.fields() {
                for (name, unit) in f.accepted_columns() {
                    let hits: Vec<_> = c
                        .fields()
                        .iter()
                        .filter(|g| g.unit_of_column(&name).is_some())
                        .collect();
                    assert_eq!(hits.len(), 1, "{name}");
                    assert_eq!(f.unit_of_column(&name), Some(unit));
                }
            }
        }
    }

    #[test]
    fn cells_convert_and_rules_name_what_is_allowed() {
        let f = &MOTOR_FIELDS[MOTOR_FIELDS
            .iter()
            .position(|f| f.name == "nominal_torque")
            .unwrap()];
        let mnm = f.unit_of_column("nominal_torque_mNm").unwrap();
        assert_eq!(parse_cell(f, mnm, "444", false), Ok(Value::Real(0.444)));
        assert_eq!(parse_cell(f, mnm, " 2,5 ", true), Ok(Value::Real(0.0025)));
        assert!(parse_cell(f, mnm, "2,5", false)
            .unwrap_err()
            .contains("--decimal-comma"));
        assert!(parse_cell(f, mnm, "1.234,5", true).is_err());
        assert!(parse_cell(f, mnm, "NaN", false).is_err());
        assert!(parse_cell(f, mnm, "inf", false).is_err());
        assert!(parse_cell(f, mnm, "0x10", false).is_err());
        assert_eq!(parse_cell(f, mnm, "", false), Ok(Value::Null));
        assert!(check_rule(f, &Value::Real(-1.0))
            .unwrap_err()
            .contains("> 0"));
        let k = &MOTOR_FIELDS[2];
        assert_eq!(
            parse_cell(k, &U_NONE[0], "BLDC", false),
            Ok(Value::Text("brushless".into()))
        );
        assert!(parse_cell(k, &U_NONE[0], "stepper", false)
            .unwrap_err()
            .contains("brushless, brushed, frameless, quasi-direct-drive"));
    }

    #[test]
    fn cross_field_rules() {
        let mut r = Record::empty(Category::Motor);
        r.set("part", Value::Text("x".into()));
        r.set("kind", Value::Text("brushless".into()));
        r.set("source", Value::Text("test".into()));
        assert!(validate(&r).is_empty());
        r.set("nominal_torque", Value::Real(0.5));
        r.set("stall_torque", Value::Real(0.4));
        let p = validate(&r);
        assert_eq!(p.len(), 1);
        assert_eq!(MOTOR_FIELDS[p[0].field].name, "stall_torque");
        assert!(
            p[0].message.contains("nominal_torque_Nm (0.5 N·m)"),
            "{}",
            p[0].message
        );
        r.set("stall_torque", Value::Real(5.0));
        r.set("price", Value::Real(10.0));
        assert_eq!(validate(&r)[0].message, "is required when a price is given");
    }
}
