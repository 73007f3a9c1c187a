//! The co-simulation master: loads FMU zips through the `fmi` crate, wires them by name or from
//! an SSP file, runs the papers' scenarios and writes CSV, plots and summaries.

pub mod archive;
pub mod compare;
pub mod compare_plot;
pub mod csv_thread;
pub mod fmu;
pub mod fmu_cache;
pub mod fmu_log;
pub mod names;
pub mod output_guard;
pub mod plot;
pub mod plot_style;
pub mod python_host;
pub mod read_plan;
pub mod record;
pub mod replace;
pub mod run_size;
pub mod scenarios;
pub mod settable;
pub mod signal;
pub mod ssp;
pub mod summary;
pub mod system;
