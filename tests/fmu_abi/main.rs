//! The packaged FMUs' shared libraries called through their C symbols, FMI 2.0 and FMI 3.0:
//! what no safe importer would pass, refusals and their messages, states, derivatives, limits
//! (docs/FMI.md, "Tests").

#[path = "../common/mod.rs"]
mod common;

mod fmi3_bad_input;
mod fmi3_co_simulation_options;
mod fmi3_derivatives;
mod fmi3_function_table;
mod fmi3_set_state_values;
mod fmi_bad_input;
mod fmi_conformance;
mod fmi_function_table;
mod fmi_hardening;
mod fmi_messages;
mod fmu_state_forgery;
mod plant3d_fmu;
mod start_values_file;
