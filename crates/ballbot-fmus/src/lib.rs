//! The ballbot FMUs' declarations on the `fmu-export` layer: per FMU its variables and the glue
//! from FMI values to the model and control laws of `ballbot-model`. Each cdylib under `fmus/`
//! exports one of them with `fmu_export::export_fmu!`.

pub mod balance_controller;
pub mod plant;
pub mod plant3d;
pub mod speed_loops;
