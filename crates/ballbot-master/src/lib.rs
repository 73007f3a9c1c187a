//! The co-simulation master: loads FMU zips through the `fmi` crate, wires them by name or from
//! an SSP file, runs the papers' scenarios and writes CSV, plots and summaries.
//!
//! - `import/`: an FMU archive checked and loaded ([`LoadedFmu`]), its variables and instances.
//! - `run/`: a system of FMUs ([`SystemSpec`], [`System`]) and what its loop needs: signals,
//!   the read plan, run sizes, the FMU cache.
//! - `output/`: the recording's CSV, plots, summaries and the checks on output paths.
//! - [`ssp`]: SSP 1.0 files of the loop, written and read.
//! - [`scenarios`]: the papers' experiments as named scenarios of the three-FMU loop.
//! - `error.rs`: [`MasterError`], a refused FMU file versus a failed FMU call versus a bad input
//!   versus an unwritable output.
//! - [`compare`]: a scenario on the planar and on the 3-D plant, their summaries, table and plot.

pub mod compare;
mod error;
mod import;
mod output;
mod run;
pub mod scenarios;
pub mod ssp;

pub use ballbot_record::{plot_style, RecordError};
pub use error::MasterError;
pub use import::archive::{install_interrupt_cleanup, set_interrupt_note};
pub use import::names;
pub use import::{
    read_description, Booleans, Description, FmuImport, ImportedInstance, Kind, LoadedFmu, MeCalls,
    VarInfo,
};
pub use output::{
    check_writable, check_writable_dir, markdown_table, parent_exists, plot_scenario,
    refuse_overwrite, short_number, summarize, write_in_place, CsvStream, CsvWriterThread,
    Recording, Summary, FALL_TILT_DEG,
};
pub use run::{fmu_cache, read_plan, run_size};
pub use run::{ComponentSpec, Connection, JacobiStart, Ordering, Signal, System, SystemSpec};
