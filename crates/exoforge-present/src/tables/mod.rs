//! The tables of each command's result, built once from the study's typed results and shared
//! by the CLI (which prints them) and the Python package (which returns their JSON).

pub mod control;
pub mod design;
pub mod hydraulic;
pub mod population;
