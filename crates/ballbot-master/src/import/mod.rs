//! Loading an FMU (docs/INTEROP.md): FMI 2.0 and FMI 3.0 archives load alike. The version is read
//! from modelDescription.xml, the same pre-load checks run on the functions of that version, and
//! the master sees one variable table (FMI 3.0 Float64/Int32/Boolean as Real/Integer/Boolean) and
//! one instance type with the same calls.
//!
//! - [`archive`]: zip archives opened with limits, the temporary directories they unpack into.
//! - `version.rs`: which FMI version a modelDescription.xml is; `fmi3_schema.rs`: the patch an
//!   FMI 3.0 description needs for the `fmi` crate's parser; `description.rs`: the description read
//!   and checked before anything is unpacked.
//! - `symbols.rs`: the functions each interface's library must export, checked before loading.
//! - `variables.rs`: the variable table; `loaded.rs`: the loaded FMU; `instance.rs` and
//!   `model_exchange.rs`: its instances and their calls; `fmu_log.rs`: what the FMUs logged, for
//!   the messages of failed calls.
//! - `python_host.rs`: the host's libpython, loaded before a PythonFMU library that needs it.
//! - [`names`]: the closest of known names to a misspelt one, for messages that give the fix.

pub(crate) mod archive;
mod description;
mod fmi3_schema;
mod fmu_log;
mod instance;
mod loaded;
mod model_exchange;
pub mod names;
mod python_host;
mod symbols;
mod variables;
mod version;

pub use description::{read_description, Description};
pub use instance::ImportedInstance;
pub use loaded::{FmuImport, LoadedFmu};
pub use model_exchange::MeCalls;
pub use variables::{Booleans, Kind, VarInfo};
