//! The ballbot of Abdelrahim et al. (IEEE Access 2025) and Pham et al. (IEEE CSM 2018): the planar
//! dynamics and kinematics ([`model`]), the fully coupled 3-D model ([`model3d`]), the control laws
//! ([`control`]) and the integrators ([`sim`]). Nothing here knows of FMI; docs/MODEL.md,
//! docs/MODEL3D.md and docs/CONTROL.md describe the equations.

pub mod control;
pub mod model;
pub mod model3d;
pub mod sim;
