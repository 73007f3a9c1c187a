//! ballbot-fmu: the ballbot of Abdelrahim et al. (IEEE Access 2025) and Pham et al. (IEEE CSM 2018)
//! as FMI 2.0 FMUs. See `docs/ARCHITECTURE.md` for the map of the crate.

pub mod control;
pub mod fmi;
pub mod fmus;
pub mod ident;
pub mod master;
pub mod model;
pub mod output_guard;
pub mod sim;
