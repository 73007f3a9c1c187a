//! What packagers and tests need beyond the model author's API: the declaration checks and their
//! words, the GUID and instantiationToken, each version's modelDescription.xml writer, function
//! table (for documentation), state machine, C types and the generic bodies of its C functions
//! (to drive an instance in-process, without a packaged library), and the FMU-state format.
//! This project's fmu-build and tests use it; a model author needs none of it.

pub use crate::core::access::{
    causality_name, check_declaration, effective_initial, initial_name, type_name, variability_name,
};
pub use crate::core::errors::{DeclarationError, XmlError};
pub use crate::core::instance::{Freshness, InstanceData};
pub use crate::core::metadata::{guid, instantiation_token};
pub use crate::core::snapshot::{FORMAT_VERSION, MAGIC};
pub use crate::core::state::State;
pub use crate::fmi2::export::check_model;

/// FMI 2.0: the C types ([`ffi`](fmi2::ffi)), the generic bodies of the 44 functions
/// ([`entry`](fmi2::entry); each `entry::get_real::<M>(..)` is what `export_fmu!`'s
/// `fmi2GetReal` calls), the function table ([`functions`](fmi2::functions),
/// [`function_table!`](fmi2::function_table)) and state machine ([`fsm`](fmi2::fsm)), and the
/// modelDescription.xml ([`xml`](fmi2::xml)).
pub mod fmi2 {
    pub use crate::fmi2::{entry, ffi, fsm, functions, xml};
    /// Calls `$callback! { { $extra } rows... }` with every row of the FMI 2.0 function table:
    /// `Variant = cName(arg: Type, ...) -> Return, Interface, [State, ...] => entry_body;`.
    pub use crate::fmi2_function_table as function_table;
}

/// FMI 3.0, the mirror of [`fmi2`]: C types, the generic bodies of the 75
/// functions, the function table and state machine, and the modelDescription.xml with the value
/// references of the variables FMI 3.0 adds (`xml::TIME_VR`, `xml::EVENT_INDICATOR_VR`).
pub mod fmi3 {
    pub use crate::fmi3::{entry, ffi, fsm, functions, xml};
    /// Calls `$callback! { { $extra } rows... }` with every row of the FMI 3.0 function table.
    pub use crate::fmi3_function_table as function_table;
}
