//! The ballbot FMUs' declarations on the `fmu-export` layer: per FMU its variables, the glue
//! from FMI values to the model and control laws of `ballbot-model`, and its test experiment
//! (`TEST`). Each cdylib under `fmus/` exports one of them with `fmu_export::export_fmu!`;
//! [`every_fmu!`] is the one list of them that fmu-build and the tests derive theirs from.

pub mod balance_controller;
pub mod oscillator;
pub mod plant;
pub mod plant3d;
pub mod registry;
pub mod speed_loops;

/// Every FMU of the project, as `module::Model`: the model type is named after the FMU's
/// modelIdentifier, which is also its cdylib package's folder under `fmus/`, and the module holds
/// its `TEST` experiment. Adding an FMU is a module here, a line below and the folder
/// (docs/FMI.md, "Adding an FMU").
///
/// `every_fmu!(path::to::callback! [args])` expands to `path::to::callback! { [args] $crate;
/// module::Model, ... }`: the macros that need the list as tokens (the tests' `per_fmu!`)
/// take it from here, and [`ALL`] is built by it.
#[macro_export]
macro_rules! every_fmu {
    ($($callback:ident)::+ ! $args:tt) => {
        $($callback)::+! { $args $crate;
            oscillator::Oscillator,
            plant::BallbotPlant,
            plant3d::BallbotPlant3D,
            speed_loops::SpeedLoops,
            balance_controller::BalanceController
        }
    };
}

macro_rules! registry_of {
    ([] $krate:tt; $($module:ident :: $model:ident),*) => {
        /// Every FMU of the project with its test experiment, in the order of [`every_fmu!`].
        pub static ALL: &[registry::Fmu] = &[$(
            registry::Fmu::of::<$module::$model>(stringify!($model)).with_test($module::TEST)
        ),*];
    };
}
every_fmu!(registry_of![]);
