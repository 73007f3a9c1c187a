//! The packaged FMU archives as importers see them: what the zip holds and links, and every FMU
//! loaded and run by the `fmi` crate in both FMI versions against the Rust model (docs/FMI.md,
//! "Tests").

#[path = "../common/mod.rs"]
mod common;

mod fmi3_import;
mod fmi_import;
mod fmi_package;
mod fmu_dependencies;
