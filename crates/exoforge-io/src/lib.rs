//! Exoforge file formats: URDF models, body-segment-parameter tables, bundled reference data.
//! Every reader returns an error that names the file, the field or line, the value and what is
//! allowed; no reader panics on user input. Every reader opens its file through [`input`]
//! (regular files only, at most 256 MiB), every table follows [`csv_table`]'s rules, numbers
//! in messages go through [`number::compact`] (docs/robustness.md).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bsp_table;
pub mod bundled;
pub mod c3d;
pub mod csv_table;
pub mod design_toml;
pub mod exo_toml;
pub mod hydraulic_toml;
pub mod imu_csv;
pub mod input;
pub mod motion_csv;
pub mod motions;
pub use exoforge_core::number;
pub mod opensim;
pub mod population_data;
pub mod schwartz;
pub mod states_csv;
pub mod urdf;
pub mod winter_trial;
