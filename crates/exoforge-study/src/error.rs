//! Errors as values: what a front end shows and how it ends (the CLI's exit code 2 or 1).

use std::fmt;

/// A study's error: the user's input is wrong (the message names the file or field, the value
/// and what is allowed), or Exoforge failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StudyError {
    /// Bad input: the CLI exits 2, the web page shows it next to the field, Python raises
    /// `ValueError`.
    Input(String),
    /// Exoforge's own failure: the CLI exits 1.
    Internal(String),
}

impl StudyError {
    /// A bad-input error.
    pub fn input(message: impl Into<String>) -> Self {
        StudyError::Input(message.into())
    }

    /// An internal error.
    pub fn internal(message: impl Into<String>) -> Self {
        StudyError::Internal(message.into())
    }

    /// The message without its kind.
    pub fn message(&self) -> &str {
        match self {
            StudyError::Input(m) | StudyError::Internal(m) => m,
        }
    }

    /// The same error with `context: ` in front of its message.
    pub fn context(self, context: &str) -> Self {
        match self {
            StudyError::Input(m) => StudyError::Input(format!("{context}: {m}")),
            StudyError::Internal(m) => StudyError::Internal(format!("{context}: {m}")),
        }
    }
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for StudyError {}

/// Every error of the library crates that a user's input can cause is an input error.
macro_rules! input_errors {
    ($($t:ty),* $(,)?) => {
        $(impl From<$t> for StudyError {
            fn from(e: $t) -> Self {
                StudyError::Input(e.to_string())
            }
        })*
    };
}

input_errors!(
    exoforge_core::anthropometry::AnthropometryError,
    exoforge_core::exoskeleton::ExoskeletonError,
    exoforge_core::template::human::HumanChainError,
    exoforge_core::template::TemplateError,
    exoforge_core::gait::phases::LegDynamicsError,
    exoforge_core::gait::ground_estimate::GroundEstimateError,
    exoforge_core::sizing::SizingError,
    exoforge_core::hydraulics::HydraulicsError,
    exoforge_io::urdf::UrdfError,
    exoforge_io::states_csv::StatesError,
    exoforge_io::motion_csv::MotionCsvError,
    exoforge_io::motions::MotionLoadError,
    exoforge_io::exo_toml::ExoFileError,
    exoforge_io::bsp_table::BspTableError,
);

/// A catalog error is the user's (a bad field, value, file or filter) or the catalog's own
/// (the database failed): [`exoforge_catalog::CatalogError::is_input`] tells which.
impl From<exoforge_catalog::CatalogError> for StudyError {
    fn from(e: exoforge_catalog::CatalogError) -> Self {
        let message = e.to_string().trim_end().to_string();
        if e.is_input() {
            StudyError::Input(message)
        } else {
            StudyError::Internal(message)
        }
    }
}
