//! The co-simulation master: loads FMU zips through the `fmi` crate, wires them by name or from
//! an SSP file, runs the papers' scenarios and writes CSV, plots and summaries.
//!
//! The parts that load FMUs need the `import` feature (on by default; off in the FMU binaries).

#[cfg(feature = "import")]
pub mod archive;
#[cfg(feature = "import")]
pub mod fmu;
#[cfg(feature = "import")]
pub mod fmu_log;
pub mod plot;
pub mod record;
#[cfg(feature = "import")]
pub mod run_size;
#[cfg(feature = "import")]
pub mod scenarios;
pub mod signal;
#[cfg(feature = "import")]
pub mod ssp;
pub mod summary;
#[cfg(feature = "import")]
pub mod system;
