//! The BallbotPlant3D FMU binary: the crate is named after the modelIdentifier, which names the library.
#![allow(non_snake_case)]

fmu_export::export_fmu!(ballbot_fmus::plant3d::BallbotPlant3D);
fmu_export::export_fmi3!(ballbot_fmus::plant3d::BallbotPlant3D);
