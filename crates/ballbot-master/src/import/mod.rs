//! Loading an FMU: the archive, its model description, the checks before any of its code loads,
//! and the instances the master calls.

pub(crate) mod archive;
mod fmu_log;
mod instance;

pub use instance::*;
