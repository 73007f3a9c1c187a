//! In-process tests of fmu-export's C layer: the generic bodies of
//! `fmu_export::tooling::fmi2::entry` driven directly (no packaged library), so a user of the crate
//! without this project's packaging gets them too (docs/FMI.md).

mod boom;
mod fmu_state;
mod harness;
mod lifecycle;
mod panics;
mod refusals;
mod sampled;
mod xml;
