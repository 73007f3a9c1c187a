//! The generic FMI 2.0 export layer. It knows nothing of ballbots.
//!
//! A model implements [`FmuModel`] (model.rs) and its cdylib crate says `export_fmu!(Type);`.
//! See docs/FMI.md.

#[cfg(test)]
mod abi_check;
pub mod access;
pub mod continuous;
pub mod cs;
pub mod entry;
pub mod example;
pub mod export;
pub mod ffi;
pub mod finite;
pub mod fmi3;
pub mod fsm;
pub mod functions;
pub mod guid;
pub mod instance;
pub mod logging;
pub mod me;
pub mod metadata;
pub mod model;
pub mod sample_clock;
pub mod sampled;
pub mod snapshot;
pub mod start_values;
pub mod typed;
pub mod units;
pub mod uri;
pub mod version;
pub mod xml;

pub use model::*;
