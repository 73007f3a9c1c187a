pub mod access;
pub mod cs;
pub mod finite;
pub mod guid;
pub mod instance;
pub mod logging;
pub mod me;
pub mod metadata;
pub mod snapshot;
pub mod start_values;
pub mod units;
pub mod version;

pub(crate) use crate::fmi2::{ffi, fsm};
pub(crate) use crate::model::fmu_model as model;
