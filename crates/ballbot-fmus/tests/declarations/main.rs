//! Tests of the FMU declarations without the C layer (crates/ballbot-fmus): the interface
//! contract of docs/INTERFACE.md, the controller FMUs' equations against ballbot-model's
//! controllers, and the plant's Co-Simulation against the model's RK4 (docs/FMI.md, "Tests").

mod interface_contract;
mod loop_models;
mod plant_co_simulation;
