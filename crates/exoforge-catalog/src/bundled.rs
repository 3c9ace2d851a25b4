//! The bundled data: CSV files of `data/actuators/` compiled into the binary and loaded into a
//! new catalog through the ordinary importer (so they pass the same validation as a user's
//! file). Provenance and doubts: `data/actuators/README.md` and every row's `source`/`notes`.

use crate::fields::Category;

/// One bundled CSV file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BundledFile {
    /// The table its rows go into.
    pub category: Category,
    /// Path in the repository.
    pub path: &'static str,
    /// The file's CSV text.
    pub text: &'static str,
}

macro_rules! bundled {
    ($cat:expr, $file:literal) => {
        BundledFile {
            category: $cat,
            path: concat!("data/actuators/", $file),
            text: include_str!(concat!("../../../data/actuators/", $file)),
        }
    };
}

/// Every bundled file, in load order.
pub const FILES: [BundledFile; 5] = [
    bundled!(Category::Motor, "motors.csv"),
    bundled!(Category::Gearbox, "gearboxes.csv"),
    bundled!(Category::Cylinder, "hydraulic_cylinders.csv"),
    bundled!(Category::RotaryHydraulic, "rotary_hydraulic_actuators.csv"),
    bundled!(Category::Spring, "torsion_springs.csv"),
];

/// Recorded in a catalog's `meta` table when the bundled data are loaded.
pub const BUNDLE_ID: &str = "bundled data v2 (data/actuators)";

/// Data rows of one bundled file.
pub fn rows_in(file: &BundledFile) -> usize {
    csv::Reader::from_reader(file.text.as_bytes())
        .records()
        .filter(|r| {
            r.as_ref()
                .is_ok_and(|r| r.iter().any(|c| !c.trim().is_empty()))
        })
        .count()
}

/// Data rows of every bundled file.
pub fn row_count() -> usize {
    FILES.iter().map(rows_in).sum()
}
