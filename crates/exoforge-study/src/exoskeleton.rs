//! The exoskeleton of a study: none, the bundled example, a file, or one built in memory (the
//! web page's inline edits, Python).

use crate::error::StudyError;
use exoforge_core::exoskeleton::Exoskeleton;
use std::path::PathBuf;

/// The bundled example: one leg's frame, hip, knee and ankle drives and its half of the pelvis
/// parts and payload.
pub const EXAMPLE_EXOSKELETON_TOML: &str =
    include_str!("../../../data/examples/exo_lower_limb.toml");
/// How outputs name the bundled example.
pub const EXAMPLE_EXOSKELETON_NAME: &str = "data/examples/exo_lower_limb.toml (bundled)";

/// Which exoskeleton.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum ExoSpec {
    /// The person alone.
    #[default]
    None,
    /// The bundled example ([`EXAMPLE_EXOSKELETON_TOML`]).
    Example,
    /// An exoskeleton TOML file.
    File(PathBuf),
    /// An exoskeleton already built, with the name outputs give it.
    Given(Exoskeleton, String),
}

/// An exoskeleton and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedExoskeleton {
    /// The exoskeleton, validated.
    pub exoskeleton: Exoskeleton,
    /// Where it came from: the example's name, the file path, or the name given with it.
    pub source: String,
}

impl ExoSpec {
    /// The exoskeleton, read and validated.
    pub fn load(&self) -> Result<Option<NamedExoskeleton>, StudyError> {
        Ok(match self {
            ExoSpec::None => None,
            ExoSpec::Example => Some(NamedExoskeleton {
                exoskeleton: exoforge_io::exo_toml::parse_exoskeleton(
                    EXAMPLE_EXOSKELETON_NAME,
                    EXAMPLE_EXOSKELETON_TOML,
                )?,
                source: EXAMPLE_EXOSKELETON_NAME.into(),
            }),
            ExoSpec::File(path) => Some(NamedExoskeleton {
                exoskeleton: exoforge_io::exo_toml::read_exoskeleton(path)?,
                source: path.display().to_string(),
            }),
            ExoSpec::Given(e, name) => Some(NamedExoskeleton {
                exoskeleton: e.clone(),
                source: name.clone(),
            }),
        })
    }
}
