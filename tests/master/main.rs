//! The master with the packaged FMUs: the papers' scenarios, FMI 3.0 and mixed systems, the 3-D
//! plant in the loop, the FMU cache, identification through the FMUs and sweeps (docs/FMI.md,
//! "Tests").

#[path = "../common/mod.rs"]
mod common;

mod fmu_cache;
mod ident_fmus;
mod master_fmi3;
mod master_scenarios;
mod plant3d_loop;
mod sweep;
mod sweep_identification;
