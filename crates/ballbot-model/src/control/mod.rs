//! Controller laws of both papers as pure Rust (no FMI). Each controller is a small serializable
//! struct with a constructor from gains and sample period, an allocation-free `update` for one
//! sample and `reset`. Laws, sign conventions and defaults are documented in docs/CONTROL.md.
//!
//! Vertical-plane controllers work on one plane's state in the paper's order
//! `[theta, omega, pos, vel]` (eq. 20) and return that plane's virtual wheel acceleration
//! psi_ddot [rad/s2], the input of eq. 5/6. The xz-plane uses the same laws as the yz-plane.

pub mod double_loop;
pub mod estimator;
pub mod heading;
pub mod lqr;
pub mod noise;
pub mod pd;
pub mod sensors;
pub mod speed_loop;
pub mod state_feedback;
pub mod two_loop;

use crate::model::params::Params;
use crate::model::state::idx;
use std::fmt;

/// What is wrong with a controller's settings or design.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// A gain, period or limit has an unusable value.
    Invalid {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// A design step (Riccati solution, linearization) failed.
    Design(String),
    /// A controller's memory (restored from an FMU state) is one no sample can leave.
    Memory(String),
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::Invalid {
                name,
                value,
                reason,
            } => write!(f, "controller setting {name} = {value}: {reason}"),
            ControlError::Design(msg) => write!(f, "controller design failed: {msg}"),
            ControlError::Memory(msg) => write!(f, "controller memory: {msg}"),
        }
    }
}

impl std::error::Error for ControlError {}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), ControlError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ControlError::Invalid {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), ControlError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ControlError::Invalid {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<(), ControlError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ControlError::Invalid {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// One of the two vertical planes (their equations are the same, with G_x or G_y).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Plane {
    /// q = [y_k, theta_x], driven by the virtual wheel x (psi_x) with G_x.
    Yz,
    /// q = [x_k, theta_y], driven by the virtual wheel y (psi_y) with G_y.
    Xz,
}

impl Plane {
    /// The plane's acceleration-to-torque constant (eq. 4).
    pub fn gain(self, p: &Params) -> f64 {
        match self {
            Plane::Yz => p.g_x,
            Plane::Xz => p.g_y,
        }
    }

    /// Offset of the plane's `[theta, omega, pos, vel]` block in the 10-state vector.
    pub fn offset(self) -> usize {
        match self {
            Plane::Yz => idx::YZ,
            Plane::Xz => idx::XZ,
        }
    }

    /// Index of the plane's virtual wheel in psi_v = [psi_x, psi_y, psi_z].
    pub fn wheel(self) -> usize {
        match self {
            Plane::Yz => 0,
            Plane::Xz => 1,
        }
    }
}

/// `x` limited to [-limit, limit]. Unlike `f64::clamp` it never panics (a NaN limit set through an
/// FMU parameter passes `x` through instead).
#[inline]
pub(crate) fn saturate(x: f64, limit: f64) -> f64 {
    x.max(-limit).min(limit)
}
