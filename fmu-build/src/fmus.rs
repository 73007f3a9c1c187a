//! Every FMU of the project, with its test experiment: the list fmu-build packages and the
//! validation tests iterate. It is declared once, in ballbot-fmus (`every_fmu!`).

use crate::registry::Fmu;

/// Every FMU the project builds, in the order of `ballbot_fmus::every_fmu!` (see docs/FMI.md,
/// "Adding an FMU").
pub fn all() -> &'static [Fmu] {
    ballbot_fmus::ALL
}
