//! `ballbot sweep`: the command's arguments and terminal output around the sweep library
//! (`ballbot_sweep`). The binary mounts [`SweepArgs`] and calls [`run`]. docs/SWEEPS.md describes
//! the file format, the designs, the outputs and the Dask path.
//!
//! - [`args`]: the clap arguments.
//! - [`progress`]: the progress bar with its ETA.
//! - [`steps`]: [`run`]: a sweep, a chunk of one, or the merge of chunk tables.

pub mod args;
pub mod progress;
pub mod steps;

pub use args::SweepArgs;
pub use steps::{run, run_spec};
