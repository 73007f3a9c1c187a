pub mod continuous;
pub mod example;
pub mod fmu_model;
pub mod sample_clock;
pub mod sampled;
pub mod typed;

pub use fmu_model::*;
