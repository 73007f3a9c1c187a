//! The 15-state vector of the 3-D model, its index constants, and initial states from the
//! interface's angles (so a planar initial state carries over).

use super::rotation::{body_rates_from_tait_bryan, quaternion_from_tait_bryan};
use crate::model::state::{idx as planar, StateVector};
use nalgebra::SVector;

/// Number of continuous states.
pub const N_STATES: usize = 15;

/// `[x_k, y_k, q_w, q_x, q_y, q_z, psi_1, psi_2, psi_3, heading | v_x, v_y, w_x, w_y, w_z]`:
/// the configuration (ball position, body quaternion, wheel angles, and the continuous heading
/// that only picks theta_z's branch) and then the five independent speeds u (ball velocity,
/// body rates in body axes). See docs/MODEL3D.md, "State".
pub type State3d = SVector<f64, N_STATES>;

/// Positions in [`State3d`].
pub mod idx {
    pub const X_K: usize = 0;
    pub const Y_K: usize = 1;
    pub const Q_W: usize = 2;
    pub const Q_X: usize = 3;
    pub const Q_Y: usize = 4;
    pub const Q_Z: usize = 5;
    pub const PSI_1: usize = 6;
    pub const PSI_2: usize = 7;
    pub const PSI_3: usize = 8;
    /// The Tait-Bryan heading integrated from its rate. theta_z is the quaternion's heading
    /// moved by the multiple of 2 pi that brings it nearest this value, so it is continuous
    /// over any number of turns (as the planar model's); drift here cannot change theta_z unless
    /// it reaches pi.
    pub const HEADING: usize = 9;
    pub const V_X: usize = 10;
    pub const V_Y: usize = 11;
    /// Body rates about the body's own x, y, z axes.
    pub const W_X: usize = 12;
    pub const W_Y: usize = 13;
    pub const W_Z: usize = 14;
    /// Offset of the five independent speeds u = [v_x, v_y, w_x, w_y, w_z].
    pub const SPEEDS: usize = 10;
}

/// A state from the interface's quantities: Tait-Bryan angles [theta_x, theta_y, theta_z], their
/// rates, ball position [x_k, y_k] and velocity [v_x, v_y]; wheel angles 0 (the encoders count
/// from the initial state, as in the planar model).
pub fn state_from_angles(
    theta: [f64; 3],
    theta_dot: [f64; 3],
    position: [f64; 2],
    velocity: [f64; 2],
) -> State3d {
    let q = quaternion_from_tait_bryan(theta);
    let w = body_rates_from_tait_bryan(theta, theta_dot);
    let mut x = State3d::zeros();
    x[idx::X_K] = position[0];
    x[idx::Y_K] = position[1];
    x.fixed_rows_mut::<4>(idx::Q_W).copy_from_slice(&q);
    x[idx::HEADING] = theta[2];
    x[idx::V_X] = velocity[0];
    x[idx::V_Y] = velocity[1];
    x.fixed_rows_mut::<3>(idx::W_X).copy_from_slice(&w);
    x
}

/// The state with the angles, rates, position and velocity of a planar state (10 states, order
/// of `model::state::idx`). At small angles the two models then start from the same motion.
pub fn state_from_planar(x: &StateVector) -> State3d {
    state_from_angles(
        [x[planar::THETA_X], x[planar::THETA_Y], x[planar::THETA_Z]],
        [x[planar::OMEGA_X], x[planar::OMEGA_Y], x[planar::OMEGA_Z]],
        [x[planar::X_K], x[planar::Y_K]],
        [x[planar::V_X], x[planar::V_Y]],
    )
}
