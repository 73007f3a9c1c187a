//! The generic FMI 2.0 export layer. It knows nothing of ballbots.
//!
//! A model implements [`FmuModel`] (model.rs) and its cdylib crate says `export_fmu!(Type);`.
//! See docs/FMI.md.

mod c_abi;
pub mod core;
pub mod fmi2;
pub mod fmi3;
pub mod model;

pub use crate::core::errors::{DeclarationError, XmlError};
pub use crate::core::{
    access, cs, finite, guid, instance, logging, me, metadata, snapshot, start_values, units,
    version,
};
pub use crate::fmi2::{entry, export, ffi, fsm, functions, xml};
pub use crate::model::fmu_model::*;
pub use crate::model::{continuous, example, sample_clock, sampled, typed};
