//! Robustness sweeps of the ballbot through its three FMUs (docs/SWEEPS.md): a SWEEP.toml names a
//! scenario, a controller mode and a design (a grid, Monte Carlo from distributions, or Monte
//! Carlo from an identification's covariance); every run goes through the FMUs on worker threads;
//! the results are a CSV table (one row per run), a summary and SVG figures.
//!
//! - [`spec`]: the file format and the checks that need no FMU.
//! - [`uncertainty`]: an identification's standard errors and correlation (the file
//!   `ballbot identify` writes beside its parameter file).
//! - [`target`]: parameter names matched to the FMUs' parameters, and the derived added mass.
//! - [`design`]: the run list: run i's values from the seed and i alone.
//! - [`plan`]: the sweep ready to run, and one run with its metrics.
//! - [`runner`]: the worker threads.
//! - [`row`], [`table`]: a row of the table and the table file (append, resume, sort).
//! - [`execute`]: a sweep or one chunk of it from start to table; the merge of chunk tables.
//! - [`statistics`], [`plots`], [`outputs`]: the summary and the figures.
//! - `error.rs`: [`SweepError`], a bad SWEEP.toml (naming the key) versus an unreadable input
//!   versus a failed run (the master's error as its source) versus an unwritable output.
//! - [`compare`]: a sweep on both plants, where they disagree about success.

pub mod compare;
pub mod design;
mod error;
pub mod execute;
pub mod outputs;
pub mod plan;
pub mod plots;
pub mod row;
pub mod runner;
pub mod spec;
pub mod statistics;
pub mod table;
pub mod target;
pub mod uncertainty;

pub use error::SweepError;
pub use execute::{execute, merge, Chunk, Progress, SweepResult};
pub use plan::Plan;
pub use spec::{PlantChoice, SweepSpec};
