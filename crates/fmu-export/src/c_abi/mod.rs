//! What the C entry points of both FMI versions share: the instance behind a C handle
//! ([`handle`]), the one guard every call goes through ([`call`]), the one reader of the
//! importer's arrays and strings ([`arrays`]) and the FMU-state pointers ([`fmu_state`]). All
//! `unsafe` of the layer is here and in the backends' entry points (fmi2/entry/, fmi3/entry/).

pub(crate) mod arrays;
pub(crate) mod call;
mod export;
pub(crate) mod fmu_state;
pub(crate) mod handle;
