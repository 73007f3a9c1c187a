//! State estimate from the IMU (tilt angles and rates) and the encoders (omni-wheel angles and
//! speeds), section III-B: virtual wheel angles psi_v = J psi_r (eq. 8), then the ball position and
//! velocity either by eq. 10-11 (the paper's approximation, x_k = r_w psi_y, y_k = r_w psi_x, which
//! ignores the body tilt) or by the exact inverse of the no-slip kinematics
//! (y_k = r_w psi_x + r_k theta_x, v_y = r_w psi_dot_x + r_k omega_x). Positions are relative to
//! the encoder reading (and, exactly, the tilt) of the first sample after `reset`, so a robot
//! switched on tilted or away from the origin starts at position 0. The kinematics are the model
//! core's (`model::kinematics`), so the estimate and the plant cannot disagree on conventions.

use crate::model::kinematics::{
    ball_position_exact, ball_position_paper, ball_velocity_exact, ball_velocity_paper,
};
use crate::model::params::Params;
use crate::model::state::{idx, StateVector};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// One sample of the robot's sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// Body angles [theta_x, theta_y, theta_z] [rad] (IMU).
    pub theta: [f64; 3],
    /// Body rates [omega_x, omega_y, omega_z] [rad/s] (IMU).
    pub omega: [f64; 3],
    /// Omni-wheel angles psi_1..3 [rad] (encoders).
    pub psi: [f64; 3],
    /// Omni-wheel speeds psi_dot_1..3 [rad/s] (encoders).
    pub psi_dot: [f64; 3],
}

/// Turns measurements into the 10-state estimate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimator {
    /// Geometry (alpha, beta, r_k, r_w are used).
    pub params: Params,
    /// true: exact inverse kinematics; false: eq. 10-11 as printed (tilt ignored).
    pub exact: bool,
    memory: EstimatorMemory,
}

/// What the estimator remembers between samples (the reading positions count from): all an FMU
/// state carries of it (the geometry comes from the FMU's parameters again when a state is
/// restored).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EstimatorMemory {
    psi0: [f64; 3],
    theta0: [f64; 2],
    primed: bool,
}

impl Estimator {
    /// An estimator for the geometry in `params`.
    pub fn new(params: Params, exact: bool) -> Self {
        Estimator {
            params,
            exact,
            memory: EstimatorMemory::default(),
        }
    }

    /// One sample: the state estimate `[theta_x, omega_x, y_k, v_y | theta_y, omega_y, x_k, v_x |
    /// theta_z, omega_z]`.
    pub fn update(&mut self, m: &Measurements) -> StateVector {
        if !self.memory.primed {
            self.memory.psi0 = m.psi;
            self.memory.theta0 = [m.theta[0], m.theta[1]];
            self.memory.primed = true;
        }
        let p = &self.params;
        let dpsi = Vector3::new(
            m.psi[0] - self.memory.psi0[0],
            m.psi[1] - self.memory.psi0[1],
            m.psi[2] - self.memory.psi0[2],
        );
        let psi_dot = Vector3::from(m.psi_dot);
        let ((x_k, y_k), (v_x, v_y)) = if self.exact {
            (
                ball_position_exact(
                    p,
                    &dpsi,
                    m.theta[0] - self.memory.theta0[0],
                    m.theta[1] - self.memory.theta0[1],
                ),
                ball_velocity_exact(p, &psi_dot, m.omega[0], m.omega[1]),
            )
        } else {
            (
                ball_position_paper(p, &dpsi),
                ball_velocity_paper(p, &psi_dot),
            )
        };
        let mut x = StateVector::zeros();
        x[idx::THETA_X] = m.theta[0];
        x[idx::OMEGA_X] = m.omega[0];
        x[idx::Y_K] = y_k;
        x[idx::V_Y] = v_y;
        x[idx::THETA_Y] = m.theta[1];
        x[idx::OMEGA_Y] = m.omega[1];
        x[idx::X_K] = x_k;
        x[idx::V_X] = v_x;
        x[idx::THETA_Z] = m.theta[2];
        x[idx::OMEGA_Z] = m.omega[2];
        x
    }

    /// Forgets the initial encoder reading (the next sample becomes position 0).
    pub fn reset(&mut self) {
        self.memory = EstimatorMemory::default();
    }

    /// What the estimator remembers of the past samples.
    pub fn memory(&self) -> EstimatorMemory {
        self.memory
    }

    /// Continue from `memory` (of an estimator with this geometry).
    pub fn set_memory(&mut self, memory: EstimatorMemory) {
        self.memory = memory;
    }
}

/// One vertical plane's block `[theta, omega, pos, vel]` of a 10-state vector.
pub fn plane_state(x: &StateVector, plane: super::Plane) -> [f64; 4] {
    let o = plane.offset();
    [x[o], x[o + 1], x[o + 2], x[o + 3]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Plane;
    use crate::model::kinematics::{wheel_angles, wheel_speeds};

    fn measure(p: &Params, x: &StateVector, x0: &StateVector) -> Measurements {
        let psi = wheel_angles(p, x, x0);
        let psi_dot = wheel_speeds(p, x);
        Measurements {
            theta: [x[idx::THETA_X], x[idx::THETA_Y], x[idx::THETA_Z]],
            omega: [x[idx::OMEGA_X], x[idx::OMEGA_Y], x[idx::OMEGA_Z]],
            psi: psi.into(),
            psi_dot: psi_dot.into(),
        }
    }

    #[test]
    fn exact_estimate_recovers_the_state_relative_to_the_start() {
        let p = Params::default();
        let mut x0 = StateVector::zeros();
        x0[idx::THETA_X] = 0.03;
        x0[idx::X_K] = 0.4;
        let x = StateVector::from_column_slice(&[
            0.05, 0.2, 0.3, -0.1, -0.02, 0.1, 0.6, 0.25, 0.4, -0.3,
        ]);
        let mut est = Estimator::new(p, true);
        est.update(&measure(&p, &x0, &x0));
        let e = est.update(&measure(&p, &x, &x0));
        let mut want = x;
        want[idx::Y_K] -= x0[idx::Y_K];
        want[idx::X_K] -= x0[idx::X_K];
        // Exact positions are relative to the start's ball position.
        for i in 0..10 {
            assert!(
                (e[i] - want[i]).abs() < 1e-12,
                "state {i}: {} vs {}",
                e[i],
                want[i]
            );
        }
        let xz = plane_state(&e, Plane::Xz);
        for (got, want) in xz.iter().zip([x[4], x[5], 0.2, x[7]]) {
            assert!((got - want).abs() < 1e-12, "{xz:?}");
        }
    }

    #[test]
    fn paper_estimate_ignores_the_tilt() {
        let p = Params::default();
        let x0 = StateVector::zeros();
        let mut x = StateVector::zeros();
        x[idx::THETA_X] = 0.1;
        x[idx::Y_K] = 0.5;
        x[idx::V_Y] = 0.2;
        x[idx::OMEGA_X] = 1.0;
        let mut est = Estimator::new(p, false);
        est.update(&measure(&p, &x0, &x0));
        let e = est.update(&measure(&p, &x, &x0));
        assert!((e[idx::Y_K] - (0.5 - p.r_k * 0.1)).abs() < 1e-12);
        assert!((e[idx::V_Y] - (0.2 - p.r_k * 1.0)).abs() < 1e-12);
    }
}
