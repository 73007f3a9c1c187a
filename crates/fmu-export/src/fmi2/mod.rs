#[cfg(test)]
mod abi_check;
pub mod entry;
pub mod export;
pub mod ffi;
pub mod fsm;
pub mod functions;
pub mod uri;
pub mod xml;

pub(crate) use crate::core::{access, logging, units};
pub(crate) use crate::model::fmu_model as model;
