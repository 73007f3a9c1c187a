//! Integrators for the model (and any fixed-size ODE): fixed-step RK4, adaptive Dormand-Prince 5(4),
//! and a sampled-controller loop with zero-order hold. No allocation per step.

pub mod dopri5;
pub mod rk4;
pub mod sampled;

pub use dopri5::{Dopri5, Dopri5Stats};
pub use rk4::{rk4_step, Rk4};
pub use sampled::{simulate_sampled, SampledConfig, Trajectory};

use std::fmt;

/// Why an integration stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// The state or derivative became NaN or infinite at time t.
    NonFinite { t: f64 },
    /// The adaptive step fell below h_min at time t.
    StepTooSmall { t: f64, h: f64 },
    /// More than the allowed number of steps were needed.
    TooManySteps { t: f64, steps: u64 },
    /// A setting (tolerance, step, period, interval) is unusable.
    BadSetting { name: &'static str, value: f64 },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::NonFinite { t } => write!(f, "state became non-finite at t = {t} s"),
            SimError::StepTooSmall { t, h } => {
                write!(
                    f,
                    "step size {h:e} s below h_min at t = {t} s (stiff or singular?)"
                )
            }
            SimError::TooManySteps { t, steps } => {
                write!(f, "gave up after {steps} steps at t = {t} s")
            }
            SimError::BadSetting { name, value } => {
                write!(f, "integrator setting {name} = {value} is not usable")
            }
        }
    }
}

impl std::error::Error for SimError {}
