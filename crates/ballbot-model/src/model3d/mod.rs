//! The fully coupled 3-D ballbot (pure Rust, nalgebra, no FMI): a rigid body on a ball that rolls
//! without slipping and does not spin about the vertical, three omni-wheels on the ball, the body's
//! orientation as a unit quaternion; five degrees of freedom. Same inputs as the planar model
//! ([`crate::model::Inputs`]), outputs in the planar model's names and meanings.
//! Derivation and conventions: docs/MODEL3D.md.
//!
//! | file | job |
//! |---|---|
//! | `params.rs` | [`Params3d`], defaults and conversions from/to the planar [`crate::model::Params`] |
//! | `state.rs` | [`State3d`] (15), index constants [`idx`], initial states from angles or a planar state |
//! | `rotation.rs` | quaternion, rotation matrix, the interface's Tait-Bryan angles and rates |
//! | `dynamics.rs` | [`Plant3d`]: mass matrix, generalized forces, right-hand side, energy, power, outputs |
//! | `jacobian.rs` | exact directional derivatives and Jacobians (dual numbers) |
//! | `real.rs` | the scalar trait the equations are written in, and the dual number |

pub mod dynamics;
pub mod jacobian;
pub mod params;
pub mod real;
pub mod rotation;
pub mod state;

pub use dynamics::{Outputs3d, Plant3d, Power, N_OUTPUTS, QUAT_NORM_GAIN};
pub use params::{Params3d, J_BZ_DEFAULT};
pub use state::{idx, state_from_angles, state_from_planar, State3d, N_STATES};
