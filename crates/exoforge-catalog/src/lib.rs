//! # exoforge-catalog
//!
//! Exoforge's actuator catalog: an embedded SQLite database (bundled SQLite, versioned
//! migrations, `STRICT` tables with `CHECK` constraints, foreign keys, WAL, a busy timeout) of
//! motors, gearboxes, hydraulic cylinders, rotary hydraulic actuators and torsion springs, plus
//! saved design runs. It ships with sourced data (`data/actuators/`), accepts the user's own
//! parts, and never loses or corrupts them: every write is one transaction, an import is all or
//! nothing, and a file that is not an Exoforge catalog is never written to.
//!
//! ```no_run
//! use exoforge_catalog::{Catalog, Filter, MotorCheck};
//! let cat = Catalog::open_default()?;
//! let strong = Filter::parse("nominal_torque_Nm > 0.5 and mass_kg < 1")?;
//! for m in cat.motors(Some(&strong))? {
//!     let missing = m.missing_for(MotorCheck::Thermal);
//!     println!("{}: thermal check {}", m.part,
//!         if missing.is_empty() { "possible".to_string() }
//!         else { format!("needs {}", missing.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")) });
//! }
//! # Ok::<(), exoforge_catalog::CatalogError>(())
//! ```
//!
//! Units: SI inside and in every column name (`nominal_torque_Nm`, `no_load_speed_radps`,
//! `rotor_inertia_kgm2`); datasheet units are accepted at the boundary and converted
//! ([`fields`]). Schema, bundled sources and CLI: `docs/catalog.md`.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bundled;
mod db;
pub mod error;
pub mod fields;
pub mod filter;
mod import;
pub mod parts;
pub mod provenance;
pub mod schema;
pub mod units;

pub use db::{
    default_path, Catalog, DesignRun, Entry, Migrated, NewCatalog, OpenOptions, Origin, Query,
    ResetMode, Selection, Stats, TableStats, DEFAULT_BUSY_TIMEOUT, ENV_CATALOG,
};
pub use error::{CatalogError, CellProblem, ImportError, InvalidPart, RowError};
pub use fields::{Category, FieldSpec, Record, Value};
pub use filter::Filter;
pub use import::{fields_from_toml, ImportOptions, ImportSummary};
pub use parts::{
    CheckStatus, Cylinder, CylinderCheck, Gearbox, GearboxCheck, GearboxKind, LifeConvention,
    Missing, Motor, MotorCheck, MotorKind, Part, RotaryHydraulic, RotaryHydraulicCheck,
    SpringCheck, Stiffness, TorsionSpring,
};
pub use provenance::{
    DataPolicy, Derivation, DerivationRule, Derived, DerivedField, FieldSources, Provenance,
};
