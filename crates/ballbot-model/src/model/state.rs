//! The 10-state vector, the 9 inputs, and their index constants.

use nalgebra::{SVector, Vector3};

/// Number of continuous states.
pub const N_STATES: usize = 10;
/// Number of inputs in the Jacobian order.
pub const N_INPUTS: usize = 9;

/// `[theta_x, omega_x, y_k, v_y | theta_y, omega_y, x_k, v_x | theta_z, omega_z]`.
pub type StateVector = SVector<f64, N_STATES>;

/// Positions in [`StateVector`].
pub mod idx {
    pub const THETA_X: usize = 0;
    pub const OMEGA_X: usize = 1;
    pub const Y_K: usize = 2;
    pub const V_Y: usize = 3;
    pub const THETA_Y: usize = 4;
    pub const OMEGA_Y: usize = 5;
    pub const X_K: usize = 6;
    pub const V_X: usize = 7;
    pub const THETA_Z: usize = 8;
    pub const OMEGA_Z: usize = 9;

    /// Offset of the yz-plane block `[theta_x, omega_x, y_k, v_y]` (paper order of eq. 20).
    pub const YZ: usize = 0;
    /// Offset of the xz-plane block `[theta_y, omega_y, x_k, v_x]`.
    pub const XZ: usize = 4;
    /// Offset of the heading block `[theta_z, omega_z]`.
    pub const XY: usize = 8;
}

/// Positions in the input vector of [`Inputs::to_vector`].
pub mod input_idx {
    pub const PSI_DDOT_1: usize = 0;
    pub const TAU_1: usize = 3;
    pub const F_X: usize = 6;
    pub const F_Y: usize = 7;
    pub const T_Z: usize = 8;
}

/// Plant inputs (all may be used together; their torques add).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Omni-wheel angular accelerations psi_ddot_1..3 [rad/s2].
    pub psi_ddot: Vector3<f64>,
    /// Motor torques tau_1..3 [N m].
    pub tau: Vector3<f64>,
    /// Horizontal push force on the body's centre of mass along x [N].
    pub f_x: f64,
    /// Horizontal push force on the body's centre of mass along y [N].
    pub f_y: f64,
    /// Yaw disturbance torque [N m].
    pub t_z: f64,
}

impl Inputs {
    /// `[psi_ddot_1, psi_ddot_2, psi_ddot_3, tau_1, tau_2, tau_3, F_x, F_y, T_z]`.
    #[inline]
    pub fn to_vector(&self) -> SVector<f64, N_INPUTS> {
        SVector::<f64, N_INPUTS>::from([
            self.psi_ddot[0],
            self.psi_ddot[1],
            self.psi_ddot[2],
            self.tau[0],
            self.tau[1],
            self.tau[2],
            self.f_x,
            self.f_y,
            self.t_z,
        ])
    }

    /// Inverse of [`Inputs::to_vector`].
    #[inline]
    pub fn from_vector(u: &SVector<f64, N_INPUTS>) -> Self {
        Inputs {
            psi_ddot: Vector3::new(u[0], u[1], u[2]),
            tau: Vector3::new(u[3], u[4], u[5]),
            f_x: u[6],
            f_y: u[7],
            t_z: u[8],
        }
    }

    /// Only wheel accelerations.
    pub fn wheel_accelerations(psi_ddot: Vector3<f64>) -> Self {
        Inputs {
            psi_ddot,
            ..Inputs::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn input_vector_round_trip() {
        let u = Inputs {
            psi_ddot: Vector3::new(1.0, 2.0, 3.0),
            tau: Vector3::new(4.0, 5.0, 6.0),
            f_x: 7.0,
            f_y: 8.0,
            t_z: 9.0,
        };
        let v = u.to_vector();
        assert_eq!(v[input_idx::F_Y], 8.0);
        assert_eq!(v[input_idx::TAU_1], 4.0);
        assert_eq!(Inputs::from_vector(&v), u);
    }
}
