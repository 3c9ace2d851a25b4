//! Exoforge's application layer: the one place where a question is answered.
//!
//! A [`Study`] — person, exoskeleton, motion, options — is prepared once ([`Study::prepare`]):
//! the motion loaded and differentiated once, exactly one stride chosen ([`motion`]), the person
//! resolved by one rule ([`person`]), the trial's ground reaction carried over by one rule
//! ([`exoforge_core::gait::cycle`]). Every front end (the CLI, the web page, Python) asks the
//! [`Prepared`] study for torques ([`torques`]), a drivetrain design ([`design`]), hydraulic
//! sizing ([`hydraulic`]) or a population ([`population`]) and presents the typed, serialisable
//! result; none computes physics of its own. Nothing here prints or exits: errors are values
//! ([`StudyError`]).

#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod catalog;
pub mod control;
pub mod design;
pub mod error;
pub mod exoskeleton;
pub mod ground;
pub mod hydraulic;
pub mod motion;
pub mod person;
pub mod population;
pub mod study;
pub mod torques;
pub mod urdf;

pub use error::StudyError;
pub use exoskeleton::ExoSpec;
pub use motion::MotionSpec;
pub use person::PersonSpec;
pub use study::{Prepared, Study, StudyOptions, TorqueMethod};

/// The physics core, formats and catalog the results are made of, for front ends that name
/// their types (they call no physics of their own).
pub use exoforge_catalog as catalog_db;
pub use exoforge_core as core;
pub use exoforge_io as io;
