//! The database schema as versioned migrations (rusqlite_migration; the version is SQLite's
//! `user_version`). **Migrations are append-only**: a released migration is never edited, a
//! change is a new migration. Every table is `STRICT`, every rule of [`crate::fields`] is also a
//! `CHECK` constraint, and `parts` is the registry that keeps part keys unique over all tables
//! (foreign keys on).

use rusqlite_migration::{Migrations, M};

/// `PRAGMA application_id` of an Exoforge catalog: "EXOF".
pub const APPLICATION_ID: i32 = 0x4558_4F46;

/// Version 1: the part registry, the five part tables and `meta`.
pub const MIGRATION_1: &str = r#"
PRAGMA application_id = 1163415366;

CREATE TABLE meta (
    "key" TEXT NOT NULL PRIMARY KEY,
    "value" TEXT NOT NULL
) STRICT;

CREATE TABLE parts (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL CHECK ("category" IN ('motor', 'gearbox', 'cylinder', 'rotary-hydraulic', 'spring')),
    "origin" TEXT NOT NULL CHECK ("origin" IN ('bundled', 'user')),
    "added_at" TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
    "edited_at" TEXT,
    UNIQUE ("part", "category")
) STRICT;

CREATE TABLE motors (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL DEFAULT 'motor' CHECK ("category" = 'motor'),
    "part_number" TEXT,
    "kind" TEXT NOT NULL CHECK ("kind" IN ('brushless', 'brushed', 'frameless', 'quasi-direct-drive')),
    "manufacturer" TEXT,
    "family" TEXT,
    "variant" TEXT,
    "assigned_power_W" REAL CHECK ("assigned_power_W" > 0),
    "nominal_voltage_V" REAL CHECK ("nominal_voltage_V" > 0),
    "no_load_speed_radps" REAL CHECK ("no_load_speed_radps" > 0),
    "no_load_current_A" REAL CHECK ("no_load_current_A" > 0),
    "nominal_speed_radps" REAL CHECK ("nominal_speed_radps" > 0),
    "nominal_torque_Nm" REAL CHECK ("nominal_torque_Nm" > 0),
    "nominal_current_A" REAL CHECK ("nominal_current_A" > 0),
    "stall_torque_Nm" REAL CHECK ("stall_torque_Nm" > 0),
    "stall_current_A" REAL CHECK ("stall_current_A" > 0),
    "continuous_stall_torque_Nm" REAL CHECK ("continuous_stall_torque_Nm" > 0),
    "continuous_stall_current_A" REAL CHECK ("continuous_stall_current_A" > 0),
    "peak_torque_Nm" REAL CHECK ("peak_torque_Nm" > 0),
    "peak_current_A" REAL CHECK ("peak_current_A" > 0),
    "max_speed_radps" REAL CHECK ("max_speed_radps" > 0),
    "max_efficiency" REAL CHECK ("max_efficiency" > 0 AND "max_efficiency" <= 1),
    "torque_constant_Nm_per_A" REAL CHECK ("torque_constant_Nm_per_A" > 0),
    "speed_constant_radps_per_V" REAL CHECK ("speed_constant_radps_per_V" > 0),
    "terminal_resistance_ohm" REAL CHECK ("terminal_resistance_ohm" > 0),
    "terminal_inductance_H" REAL CHECK ("terminal_inductance_H" > 0),
    "rotor_inertia_kgm2" REAL CHECK ("rotor_inertia_kgm2" > 0),
    "thermal_resistance_winding_housing_K_per_W" REAL CHECK ("thermal_resistance_winding_housing_K_per_W" > 0),
    "thermal_resistance_housing_ambient_K_per_W" REAL CHECK ("thermal_resistance_housing_ambient_K_per_W" > 0),
    "thermal_time_constant_winding_s" REAL CHECK ("thermal_time_constant_winding_s" > 0),
    "thermal_time_constant_motor_s" REAL CHECK ("thermal_time_constant_motor_s" > 0),
    "max_winding_temperature_K" REAL CHECK ("max_winding_temperature_K" BETWEEN 273.15 AND 773.15),
    "pole_pairs" INTEGER CHECK ("pole_pairs" >= 1),
    "integrated_ratio" REAL CHECK ("integrated_ratio" >= 1),
    "backlash_rad" REAL CHECK ("backlash_rad" >= 0),
    "mass_kg" REAL CHECK ("mass_kg" > 0),
    "price" REAL CHECK ("price" >= 0),
    "currency" TEXT CHECK ("currency" GLOB '[A-Z][A-Z][A-Z]'),
    "source" TEXT NOT NULL CHECK (length(trim("source")) > 0),
    "notes" TEXT NOT NULL DEFAULT '',
    CHECK ("stall_torque_Nm" >= "nominal_torque_Nm"),
    CHECK ("peak_torque_Nm" >= "nominal_torque_Nm"),
    CHECK ("peak_torque_Nm" >= "continuous_stall_torque_Nm"),
    CHECK ("stall_current_A" >= "nominal_current_A"),
    CHECK ("peak_current_A" >= "nominal_current_A"),
    CHECK ("peak_current_A" >= "continuous_stall_current_A"),
    CHECK ("no_load_speed_radps" >= "nominal_speed_radps"),
    CHECK ("max_speed_radps" >= "nominal_speed_radps"),
    CHECK ("price" IS NULL OR "currency" IS NOT NULL),
    FOREIGN KEY ("part", "category") REFERENCES parts ("part", "category")
        ON UPDATE CASCADE ON DELETE CASCADE
) STRICT;

CREATE TABLE gearboxes (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL DEFAULT 'gearbox' CHECK ("category" = 'gearbox'),
    "part_number" TEXT,
    "kind" TEXT NOT NULL CHECK ("kind" IN ('strain-wave', 'planetary', 'cycloidal')),
    "manufacturer" TEXT,
    "series" TEXT,
    "size" TEXT,
    "ratio" REAL NOT NULL CHECK ("ratio" >= 1),
    "rated_torque_Nm" REAL CHECK ("rated_torque_Nm" > 0),
    "rated_input_speed_radps" REAL CHECK ("rated_input_speed_radps" > 0),
    "average_torque_limit_Nm" REAL CHECK ("average_torque_limit_Nm" > 0),
    "repeated_peak_torque_Nm" REAL CHECK ("repeated_peak_torque_Nm" > 0),
    "momentary_peak_torque_Nm" REAL CHECK ("momentary_peak_torque_Nm" > 0),
    "max_input_speed_radps" REAL CHECK ("max_input_speed_radps" > 0),
    "average_input_speed_radps" REAL CHECK ("average_input_speed_radps" > 0),
    "input_inertia_kgm2" REAL CHECK ("input_inertia_kgm2" > 0),
    "torsional_stiffness_Nm_per_rad" REAL CHECK ("torsional_stiffness_Nm_per_rad" > 0),
    "stiffness_t1_Nm" REAL CHECK ("stiffness_t1_Nm" > 0),
    "stiffness_t2_Nm" REAL CHECK ("stiffness_t2_Nm" > 0),
    "stiffness_k1_Nm_per_rad" REAL CHECK ("stiffness_k1_Nm_per_rad" > 0),
    "stiffness_k2_Nm_per_rad" REAL CHECK ("stiffness_k2_Nm_per_rad" > 0),
    "stiffness_k3_Nm_per_rad" REAL CHECK ("stiffness_k3_Nm_per_rad" > 0),
    "starting_torque_Nm" REAL CHECK ("starting_torque_Nm" > 0),
    "backdriving_torque_Nm" REAL CHECK ("backdriving_torque_Nm" > 0),
    "backlash_rad" REAL CHECK ("backlash_rad" >= 0),
    "efficiency" REAL CHECK ("efficiency" > 0 AND "efficiency" <= 1),
    "mass_kg" REAL CHECK ("mass_kg" > 0),
    "rated_life_s" REAL CHECK ("rated_life_s" > 0),
    "life_convention" TEXT CHECK ("life_convention" IN ('L10', 'L50')),
    "price" REAL CHECK ("price" >= 0),
    "currency" TEXT CHECK ("currency" GLOB '[A-Z][A-Z][A-Z]'),
    "source" TEXT NOT NULL CHECK (length(trim("source")) > 0),
    "notes" TEXT NOT NULL DEFAULT '',
    CHECK ("momentary_peak_torque_Nm" >= "repeated_peak_torque_Nm"),
    CHECK ("repeated_peak_torque_Nm" >= "average_torque_limit_Nm"),
    CHECK ("repeated_peak_torque_Nm" >= "rated_torque_Nm"),
    CHECK ("momentary_peak_torque_Nm" >= "rated_torque_Nm"),
    CHECK ("max_input_speed_radps" >= "average_input_speed_radps"),
    CHECK ("max_input_speed_radps" >= "rated_input_speed_radps"),
    CHECK ("stiffness_t2_Nm" >= "stiffness_t1_Nm"),
    CHECK ("stiffness_k2_Nm_per_rad" >= "stiffness_k1_Nm_per_rad"),
    CHECK ("stiffness_k3_Nm_per_rad" >= "stiffness_k2_Nm_per_rad"),
    CHECK ("rated_life_s" IS NULL OR "life_convention" IS NOT NULL),
    CHECK ("price" IS NULL OR "currency" IS NOT NULL),
    FOREIGN KEY ("part", "category") REFERENCES parts ("part", "category")
        ON UPDATE CASCADE ON DELETE CASCADE
) STRICT;

CREATE TABLE hydraulic_cylinders (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL DEFAULT 'cylinder' CHECK ("category" = 'cylinder'),
    "part_number" TEXT,
    "manufacturer" TEXT,
    "series" TEXT,
    "bore_m" REAL CHECK ("bore_m" > 0),
    "rod_m" REAL CHECK ("rod_m" > 0),
    "stroke_m" REAL CHECK ("stroke_m" > 0),
    "retracted_length_m" REAL CHECK ("retracted_length_m" > 0),
    "max_pressure_Pa" REAL CHECK ("max_pressure_Pa" > 0),
    "mass_kg" REAL CHECK ("mass_kg" > 0),
    "price" REAL CHECK ("price" >= 0),
    "currency" TEXT CHECK ("currency" GLOB '[A-Z][A-Z][A-Z]'),
    "source" TEXT NOT NULL CHECK (length(trim("source")) > 0),
    "notes" TEXT NOT NULL DEFAULT '',
    CHECK ("rod_m" < "bore_m"),
    CHECK ("price" IS NULL OR "currency" IS NOT NULL),
    FOREIGN KEY ("part", "category") REFERENCES parts ("part", "category")
        ON UPDATE CASCADE ON DELETE CASCADE
) STRICT;

CREATE TABLE rotary_hydraulic_actuators (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL DEFAULT 'rotary-hydraulic' CHECK ("category" = 'rotary-hydraulic'),
    "part_number" TEXT,
    "manufacturer" TEXT,
    "series" TEXT,
    "displacement_m3_per_rad" REAL CHECK ("displacement_m3_per_rad" > 0),
    "max_pressure_Pa" REAL CHECK ("max_pressure_Pa" > 0),
    "max_torque_Nm" REAL CHECK ("max_torque_Nm" > 0),
    "rotation_range_rad" REAL CHECK ("rotation_range_rad" > 0),
    "mass_kg" REAL CHECK ("mass_kg" > 0),
    "price" REAL CHECK ("price" >= 0),
    "currency" TEXT CHECK ("currency" GLOB '[A-Z][A-Z][A-Z]'),
    "source" TEXT NOT NULL CHECK (length(trim("source")) > 0),
    "notes" TEXT NOT NULL DEFAULT '',
    CHECK ("max_torque_Nm" <= "displacement_m3_per_rad" * "max_pressure_Pa" * (1 + 1e-9)),
    CHECK ("price" IS NULL OR "currency" IS NOT NULL),
    FOREIGN KEY ("part", "category") REFERENCES parts ("part", "category")
        ON UPDATE CASCADE ON DELETE CASCADE
) STRICT;

CREATE TABLE torsion_springs (
    "part" TEXT NOT NULL PRIMARY KEY CHECK (length("part") BETWEEN 1 AND 200 AND "part" = trim("part")),
    "category" TEXT NOT NULL DEFAULT 'spring' CHECK ("category" = 'spring'),
    "part_number" TEXT,
    "manufacturer" TEXT,
    "series" TEXT,
    "stiffness_Nm_per_rad" REAL CHECK ("stiffness_Nm_per_rad" > 0),
    "stiffness_min_Nm_per_rad" REAL CHECK ("stiffness_min_Nm_per_rad" > 0),
    "stiffness_max_Nm_per_rad" REAL CHECK ("stiffness_max_Nm_per_rad" > 0),
    "max_deflection_rad" REAL CHECK ("max_deflection_rad" > 0),
    "max_torque_Nm" REAL CHECK ("max_torque_Nm" > 0),
    "mass_kg" REAL CHECK ("mass_kg" > 0),
    "price" REAL CHECK ("price" >= 0),
    "currency" TEXT CHECK ("currency" GLOB '[A-Z][A-Z][A-Z]'),
    "source" TEXT NOT NULL CHECK (length(trim("source")) > 0),
    "notes" TEXT NOT NULL DEFAULT '',
    CHECK ("stiffness_max_Nm_per_rad" >= "stiffness_min_Nm_per_rad"),
    CHECK ("stiffness_Nm_per_rad" >= "stiffness_min_Nm_per_rad"),
    CHECK ("stiffness_max_Nm_per_rad" >= "stiffness_Nm_per_rad"),
    CHECK ("price" IS NULL OR "currency" IS NOT NULL),
    FOREIGN KEY ("part", "category") REFERENCES parts ("part", "category")
        ON UPDATE CASCADE ON DELETE CASCADE
) STRICT;
"#;

/// Version 2: saved design runs (inputs and results as JSON) and an index for listings.
pub const MIGRATION_2: &str = r#"
CREATE TABLE design_runs (
    "id" INTEGER PRIMARY KEY,
    "name" TEXT NOT NULL CHECK (length(trim("name")) > 0),
    "created_at" TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    "exoforge_version" TEXT NOT NULL,
    "inputs_json" TEXT NOT NULL CHECK (json_valid("inputs_json")),
    "results_json" TEXT NOT NULL CHECK (json_valid("results_json")),
    "notes" TEXT NOT NULL DEFAULT ''
) STRICT;

CREATE INDEX design_runs_by_name ON design_runs ("name", "created_at");
CREATE INDEX parts_by_category ON parts ("category", "origin");
"#;

/// Version 3: provenance per figure and per row in every part table — `identity_uncertain`
/// (0/1), `derived` (JSON: column → rule and basis) and `field_sources` (JSON: column →
/// source). Existing rows get NULL: identity as stated, nothing derived, every figure from the
/// row's `source`.
pub const MIGRATION_3: &str = r#"
ALTER TABLE motors ADD COLUMN "identity_uncertain" INTEGER CHECK ("identity_uncertain" IN (0, 1));
ALTER TABLE motors ADD COLUMN "derived" TEXT CHECK (json_valid("derived") AND json_type("derived") = 'object');
ALTER TABLE motors ADD COLUMN "field_sources" TEXT CHECK (json_valid("field_sources") AND json_type("field_sources") = 'object');
ALTER TABLE gearboxes ADD COLUMN "identity_uncertain" INTEGER CHECK ("identity_uncertain" IN (0, 1));
ALTER TABLE gearboxes ADD COLUMN "derived" TEXT CHECK (json_valid("derived") AND json_type("derived") = 'object');
ALTER TABLE gearboxes ADD COLUMN "field_sources" TEXT CHECK (json_valid("field_sources") AND json_type("field_sources") = 'object');
ALTER TABLE hydraulic_cylinders ADD COLUMN "identity_uncertain" INTEGER CHECK ("identity_uncertain" IN (0, 1));
ALTER TABLE hydraulic_cylinders ADD COLUMN "derived" TEXT CHECK (json_valid("derived") AND json_type("derived") = 'object');
ALTER TABLE hydraulic_cylinders ADD COLUMN "field_sources" TEXT CHECK (json_valid("field_sources") AND json_type("field_sources") = 'object');
ALTER TABLE rotary_hydraulic_actuators ADD COLUMN "identity_uncertain" INTEGER CHECK ("identity_uncertain" IN (0, 1));
ALTER TABLE rotary_hydraulic_actuators ADD COLUMN "derived" TEXT CHECK (json_valid("derived") AND json_type("derived") = 'object');
ALTER TABLE rotary_hydraulic_actuators ADD COLUMN "field_sources" TEXT CHECK (json_valid("field_sources") AND json_type("field_sources") = 'object');
ALTER TABLE torsion_springs ADD COLUMN "identity_uncertain" INTEGER CHECK ("identity_uncertain" IN (0, 1));
ALTER TABLE torsion_springs ADD COLUMN "derived" TEXT CHECK (json_valid("derived") AND json_type("derived") = 'object');
ALTER TABLE torsion_springs ADD COLUMN "field_sources" TEXT CHECK (json_valid("field_sources") AND json_type("field_sources") = 'object');
"#;

/// Every migration, oldest first.
pub const MIGRATION_SQL: &[&str] = &[MIGRATION_1, MIGRATION_2, MIGRATION_3];

/// The schema version this build writes.
pub const LATEST_VERSION: usize = MIGRATION_SQL.len();

/// The tables the migrations create, in order (from their `CREATE TABLE` statements).
pub fn table_names() -> impl Iterator<Item = &'static str> {
    MIGRATION_SQL.iter().flat_map(|sql| {
        sql.split("CREATE TABLE ")
            .skip(1)
            .filter_map(|rest| rest.split_whitespace().next())
    })
}

/// The migrations for rusqlite_migration.
pub fn migrations() -> Migrations<'static> {
    Migrations::new(MIGRATION_SQL.iter().map(|sql| M::up(sql)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fields::{Category, FieldType};

    #[test]
    fn migrations_are_valid_and_tables_match_the_fields() {
        migrations().validate().unwrap();
        let mut conn = rusqlite::Connection::open_in_memory().unwrap();
        migrations().to_latest(&mut conn).unwrap();
        let app: i32 = conn
            .pragma_query_value(None, "application_id", |r| r.get(0))
            .unwrap();
        assert_eq!(app, APPLICATION_ID);
        for c in Category::ALL {
            let mut stmt = conn
                .prepare(&format!(
                    "SELECT name, type, \"notnull\" FROM pragma_table_info('{}')",
                    c.table()
                ))
                .unwrap();
            let cols: Vec<(String, String, bool)> = stmt
                .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))
                .unwrap()
                .collect::<rusqlite::Result<_>>()
                .unwrap();
            let expect: Vec<(String, String, bool)> = c
                .fields()
                .iter()
                .flat_map(|f| {
                    let ty = match f.ty {
                        FieldType::Real(_) => "REAL",
                        FieldType::Integer => "INTEGER",
                        _ => "TEXT",
                    };
                    let mut v = vec![(
                        f.column.to_string(),
                        ty.to_string(),
                        f.required || f.name == "notes",
                    )];
                    if f.name == "part" {
                        v.push(("category".into(), "TEXT".into(), true));
                    }
                    v
                })
                .collect();
            assert_eq!(cols, expect, "{c}");
        }
    }
}
