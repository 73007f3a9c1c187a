//! The version-neutral core: one instance ([`instance::Instance`]) and its safe implementation of
//! the common, Model Exchange and Co-Simulation functions of both FMI versions (instance.rs,
//! me.rs, cs.rs), with its own status ([`status::Status`]), states ([`state::State`]) and
//! operation names ([`version::Operation`]) that each backend turns into its own words
//! ([`version::Version`]). Around it: which variable may be set when and the declaration checks
//! (access.rs), instantiation's checks (instantiation.rs), FMU states and their bytes
//! (snapshot.rs, finite.rs), start values from the resources (start_values.rs), log categories
//! (logging.rs), the GUID and token (guid.rs, metadata.rs), what both XMLs share (description.rs,
//! units.rs) and the errors callers tell apart (errors.rs). No `unsafe` here: the C side is
//! c_abi/ and the backends.

pub(crate) mod access;
pub(crate) mod cs;
pub(crate) mod description;
pub(crate) mod errors;
pub(crate) mod finite;
pub(crate) mod guid;
pub(crate) mod instance;
pub(crate) mod instantiation;
pub(crate) mod logging;
pub(crate) mod me;
pub(crate) mod metadata;
pub(crate) mod snapshot;
pub(crate) mod start_values;
pub(crate) mod state;
pub(crate) mod status;
pub(crate) mod units;
pub(crate) mod version;
