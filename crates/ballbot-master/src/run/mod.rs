//! Running a system of FMUs: its description, the loaded and wired system, the stepping loop and
//! what it needs (signals, the read plan, run sizes, the FMU cache).

pub mod fmu_cache;
pub mod read_plan;
pub mod run_size;
pub(crate) mod settable;
mod signal;
mod system;

pub use signal::Signal;
pub use system::*;
