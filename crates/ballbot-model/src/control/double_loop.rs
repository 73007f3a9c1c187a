//! Pham's double-loop controller (Pham et al. 2018, eq. 28-49) for one vertical plane of our
//! plant: a PI-plus-feedforward inner loop on the ball velocity and an LQR outer loop that gives
//! the inner loop its speed reference nu.
//!
//! Inner (eq. 28, 37-40), a torque:
//!   u = u_f + Kp (nu - vel) + Ki (x5 - pos),   x5' = nu,
//!   Kp = 2 xi omega_n / g3(0),  Ki = omega_n^2 / g3(0),  u_f = -f3(0) / g3(0),
//! with pos'' = f3(x) + g3(x) u the ball row of our plane written in Pham's form. Our plant's input
//! is the virtual wheel acceleration, tau = G psi_ddot (eq. 4), so the output is psi_ddot = u / G.
//!
//! Outer (eq. 44-49): the plane closed by the inner loop (without u_f, as eq. 44) is linearized
//! numerically (central differences of the model core's nonlinear right-hand side) on Pham's
//! augmented state x_ra = [pos, theta, vel, omega, x5], giving A_r, B_r; then
//! nu = -K_r (x_ra - x_ref) with K_r the LQR gain for Q_ra, R_ra (eq. 46-48) and
//! x_ref = [pos_d, 0, pos_d', 0, pos_d] (the family of equilibria of the augmented model).
//!
//! Point-to-point transfer (Pham Fig. 10): pos_d ramps toward the target at `ramp_speed`
//! (0 = step), which keeps the tilt small.
//!
//! Defaults: xi = 0.2, omega_n = 2.5 (Pham's), Q_ra = diag(10, 2, 10, 2, 4), R_ra = 4. On our plant
//! g3(0) = 0.0787 m/s2 per N m (Pham's robot: 0.17), so Kp = 12.7, Ki = 79.4 (Pham: 6, 36) and
//! K_r = [-7.37, -9.15, -2.32, -2.34, 5.50]; closed-loop poles -1, -2.3 +- 2.7j, -4.2 +- 1.2j.
//! Pham's weights work unchanged on our plant, so they were not re-tuned (docs/CONTROL.md).

use super::{finite, non_negative, positive, ControlError, Plane};
use crate::control::lqr;
use crate::model::dynamics::Plant;
use crate::model::kinematics::wheel_jacobian_inv;
use crate::model::linear::vertical_plane;
use crate::model::params::Params;
use crate::model::state::{Inputs, StateVector};
use nalgebra::{DMatrix, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Design settings: the inner loop's desired second-order error dynamics (eq. 34) and the outer
/// LQR weights (eq. 46).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DoubleLoopParams {
    /// Desired damping ratio of the velocity error.
    pub xi: f64,
    /// Desired natural frequency of the velocity error [rad/s].
    pub omega_n: f64,
    /// Diagonal of Q_ra on [pos, theta, vel, omega, x5].
    pub q: [f64; 5],
    /// R_ra.
    pub r: f64,
}

impl Default for DoubleLoopParams {
    /// Pham's values for the roll plane: xi = 0.2, omega_n = 2.5, Q_ra = diag(10,2,10,2,4), R = 4.
    fn default() -> Self {
        DoubleLoopParams {
            xi: 0.2,
            omega_n: 2.5,
            q: [10.0, 2.0, 10.0, 2.0, 4.0],
            r: 4.0,
        }
    }
}

impl DoubleLoopParams {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("double_loop.xi", self.xi)?;
        positive("double_loop.omega_n", self.omega_n)?;
        for v in self.q {
            non_negative("double_loop.q", v)?;
        }
        positive("double_loop.r", self.r)
    }
}

/// Gains of one plane's double loop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DoubleLoopGains {
    /// Inner proportional gain on the velocity error [N m per m/s] (eq. 38).
    pub kp: f64,
    /// Inner integral gain on x5 - pos [N m per m] (eq. 39).
    pub ki: f64,
    /// Feedforward torque [N m] (eq. 40).
    pub u_ff: f64,
    /// The plane's acceleration-to-torque constant G: psi_ddot = u / G.
    pub g: f64,
    /// Outer LQR gain on [pos, theta, vel, omega, x5] (eq. 47).
    pub k_outer: [f64; 5],
}

impl DoubleLoopGains {
    /// Checks the gains.
    pub fn validate(&self) -> Result<(), ControlError> {
        finite("double_loop.kp", self.kp)?;
        finite("double_loop.ki", self.ki)?;
        finite("double_loop.u_ff", self.u_ff)?;
        positive("double_loop.g", self.g)?;
        for v in self.k_outer {
            finite("double_loop.k_outer", v)?;
        }
        Ok(())
    }
}

/// Pham's state order [pos, theta, vel, omega] from the paper order [theta, omega, pos, vel].
fn to_pham(x: &[f64; 4]) -> [f64; 4] {
    [x[2], x[0], x[3], x[1]]
}

/// The plane's right-hand side in Pham's order [pos, theta, vel, omega] under a torque `u` on the
/// plane's virtual wheel (applied as wheel accelerations J^-1 psi_ddot_v, psi_ddot = u / G).
fn plane_rhs(
    plant: &Plant,
    jinv: &nalgebra::Matrix3<f64>,
    plane: Plane,
    g: f64,
    x: &[f64; 4],
    u: f64,
) -> [f64; 4] {
    let o = plane.offset();
    let mut s = StateVector::zeros();
    // paper order inside the 10-state block
    s[o] = x[1];
    s[o + 1] = x[3];
    s[o + 2] = x[0];
    s[o + 3] = x[2];
    let mut psi_v = Vector3::zeros();
    psi_v[plane.wheel()] = u / g;
    let d = plant.derivatives(&s, &Inputs::wheel_accelerations(jinv * psi_v));
    [d[o + 2], d[o], d[o + 3], d[o + 1]]
}

/// A_r, B_r of eq. 45: the augmented plane [pos, theta, vel, omega, x5] closed by the inner PI
/// (gains in torque units, no feedforward), linearized upright at rest by central differences of
/// the nonlinear model.
pub fn augmented_model(
    p: &Params,
    plane: Plane,
    kp: f64,
    ki: f64,
) -> (SMatrix<f64, 5, 5>, SVector<f64, 5>) {
    let plant = Plant::new(p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let g = plane.gain(p);
    let f = |z: &[f64; 5], nu: f64| -> [f64; 5] {
        let x = [z[0], z[1], z[2], z[3]];
        let u = kp * (nu - z[2]) + ki * (z[4] - z[0]);
        let d = plane_rhs(&plant, &jinv, plane, g, &x, u);
        [d[0], d[1], d[2], d[3], nu]
    };
    let h = 1e-6;
    let mut a = SMatrix::<f64, 5, 5>::zeros();
    for j in 0..5 {
        let mut zp = [0.0; 5];
        let mut zm = [0.0; 5];
        zp[j] = h;
        zm[j] = -h;
        let (fp, fm) = (f(&zp, 0.0), f(&zm, 0.0));
        for i in 0..5 {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let (fp, fm) = (f(&[0.0; 5], h), f(&[0.0; 5], -h));
    let b = SVector::<f64, 5>::from_fn(|i, _| (fp[i] - fm[i]) / (2.0 * h));
    (a, b)
}

/// The double-loop design of Pham eq. 34-48 for `plane` of the parameter set `p`.
pub fn design(
    p: &Params,
    plane: Plane,
    params: &DoubleLoopParams,
) -> Result<DoubleLoopGains, ControlError> {
    params.validate()?;
    let g = plane.gain(p);
    positive("G of the plane", g)?;
    // g3(0) = d pos'' / d tau upright at rest (analytic, from the model core's linearization).
    let (_, b) = vertical_plane(p, g);
    let g3 = b[3] / g;
    if !(g3.is_finite() && g3 > 0.0) {
        return Err(ControlError::Invalid {
            name: "g3(0) of the plane",
            value: g3,
            reason: "the ball must accelerate forward under a positive torque for eq. 38-40",
        });
    }
    // f3(0): the ball's acceleration upright at rest without input (0 unless friction is biased).
    let plant = Plant::new(p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let f3 = plane_rhs(&plant, &jinv, plane, g, &[0.0; 4], 0.0)[2];
    let kp = 2.0 * params.xi * params.omega_n / g3;
    let ki = params.omega_n * params.omega_n / g3;
    let u_ff = -f3 / g3;

    let (a, b) = augmented_model(p, plane, kp, ki);
    let a = DMatrix::from_fn(5, 5, |i, j| a[(i, j)]);
    let b = DMatrix::from_fn(5, 1, |i, _| b[i]);
    let q = DMatrix::from_fn(5, 5, |i, j| if i == j { params.q[i] } else { 0.0 });
    let r = DMatrix::from_element(1, 1, params.r);
    let k = lqr::lqr(&a, &b, &q, &r).map_err(|e| ControlError::Design(e.to_string()))?;
    let gains = DoubleLoopGains {
        kp,
        ki,
        u_ff,
        g,
        k_outer: [k[(0, 0)], k[(0, 1)], k[(0, 2)], k[(0, 3)], k[(0, 4)]],
    };
    gains.validate()?;
    Ok(gains)
}

/// The running controller of one plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DoubleLoop {
    /// Inner and outer gains.
    pub gains: DoubleLoopGains,
    /// Sample period [s].
    pub ts: f64,
    /// Speed at which the position reference ramps toward the target [m/s]; 0 = step.
    pub ramp_speed: f64,
    memory: DoubleLoopMemory,
}

/// What the controller remembers between samples: all an FMU state carries of it (the settings
/// come from the FMU's parameters again when a state is restored).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DoubleLoopMemory {
    x5: f64,
    pos_d: f64,
    nu: f64,
    primed: bool,
}

impl DoubleLoop {
    /// A controller with designed `gains`.
    pub fn new(gains: DoubleLoopGains, ts: f64, ramp_speed: f64) -> Result<Self, ControlError> {
        let c = DoubleLoop {
            gains,
            ts,
            ramp_speed,
            memory: DoubleLoopMemory::default(),
        };
        c.validate()?;
        Ok(c)
    }

    /// Designed for the default parameters and Pham's settings, 8 ms, step reference.
    pub fn for_params(p: &Params, plane: Plane, ts: f64) -> Result<Self, ControlError> {
        DoubleLoop::new(design(p, plane, &DoubleLoopParams::default())?, ts, 0.0)
    }

    /// Checks the public fields.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.gains.validate()?;
        positive("double_loop.ts", self.ts)?;
        non_negative("double_loop.ramp_speed", self.ramp_speed)
    }

    /// One sample: the target position [m] and the plane's state [theta, omega, pos, vel];
    /// returns the virtual wheel acceleration [rad/s2].
    ///
    /// The first sample after `reset` starts the ramped reference and the inner integrator x5 at
    /// the measured position, so switching on away from the target does not jump.
    pub fn update(&mut self, target: f64, x: &[f64; 4]) -> f64 {
        if !self.memory.primed {
            self.memory.pos_d = x[2];
            self.memory.x5 = x[2];
            self.memory.primed = true;
        }
        let (pos_d, vel_d) = if self.ramp_speed > 0.0 {
            let step = (target - self.memory.pos_d)
                .max(-self.ramp_speed * self.ts)
                .min(self.ramp_speed * self.ts);
            (self.memory.pos_d, step / self.ts)
        } else {
            (target, 0.0)
        };
        let z = to_pham(x);
        let k = &self.gains.k_outer;
        let e = [
            z[0] - pos_d,
            z[1],
            z[2] - vel_d,
            z[3],
            self.memory.x5 - pos_d,
        ];
        self.memory.nu = -(0..5).map(|i| k[i] * e[i]).sum::<f64>();
        let g = &self.gains;
        let u = g.u_ff + g.kp * (self.memory.nu - z[2]) + g.ki * (self.memory.x5 - z[0]);
        self.memory.x5 += self.ts * self.memory.nu;
        self.memory.pos_d = pos_d + vel_d * self.ts;
        u / g.g
    }

    /// The speed reference the outer loop gave at the last sample [m/s].
    pub fn speed_ref(&self) -> f64 {
        self.memory.nu
    }

    /// The (ramped) position reference the next sample will use [m].
    pub fn position_ref(&self) -> f64 {
        self.memory.pos_d
    }

    /// Forgets the integrator and the ramp.
    pub fn reset(&mut self) {
        self.memory = DoubleLoopMemory::default();
    }

    /// What the controller remembers of the past samples.
    pub fn memory(&self) -> DoubleLoopMemory {
        self.memory
    }

    /// Continue from `memory` (of a controller with these settings).
    pub fn set_memory(&mut self, memory: DoubleLoopMemory) {
        self.memory = memory;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn augmented_model_matches_the_analytic_linearization() {
        let p = Params::default();
        let (kp, ki) = (12.0, 80.0);
        let (ar, br) = augmented_model(&p, Plane::Yz, kp, ki);
        // Compose from the model core's analytic A, B (paper order) in Pham's order.
        let (a, b) = vertical_plane(&p, p.g_x);
        let perm = [2, 0, 3, 1];
        let g = p.g_x;
        for i in 0..4 {
            let bi = b[perm[i]] / g;
            let mut row = [0.0; 5];
            for j in 0..4 {
                row[j] = a[(perm[i], perm[j])];
            }
            row[0] -= bi * ki;
            row[2] -= bi * kp;
            row[4] += bi * ki;
            for j in 0..5 {
                assert!(
                    (ar[(i, j)] - row[j]).abs() < 1e-6,
                    "A_r[{i},{j}] = {} vs {}",
                    ar[(i, j)],
                    row[j]
                );
            }
            assert!((br[i] - bi * kp).abs() < 1e-6);
        }
        assert_eq!(ar.row(4).iter().map(|v| v.abs()).sum::<f64>(), 0.0);
        assert!((br[4] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn design_with_pham_settings_on_our_plant() {
        let p = Params::default();
        let g = design(&p, Plane::Yz, &DoubleLoopParams::default()).unwrap();
        let (_, b) = vertical_plane(&p, p.g_x);
        let g3 = b[3] / p.g_x;
        assert!((g.kp - 2.0 * 0.2 * 2.5 / g3).abs() < 1e-12);
        assert!((g.ki - 6.25 / g3).abs() < 1e-12);
        assert_eq!(g.u_ff, 0.0);
        // Closed outer loop is stable.
        let (ar, br) = augmented_model(&p, Plane::Yz, g.kp, g.ki);
        let k = SVector::<f64, 5>::from_column_slice(&g.k_outer);
        let acl = ar - br * k.transpose();
        let acl = DMatrix::from_fn(5, 5, |i, j| acl[(i, j)]);
        for e in acl.complex_eigenvalues().iter() {
            assert!(e.re < -0.1, "closed-loop eigenvalue {e}");
        }
        // Both planes get the same gains (same equations, G_x = G_y).
        let gy = design(&p, Plane::Xz, &DoubleLoopParams::default()).unwrap();
        for (a, b) in g.k_outer.iter().zip(gy.k_outer) {
            assert!((a - b).abs() < 1e-9);
        }
    }

    #[test]
    fn ramp_moves_the_reference_at_the_given_speed() {
        let p = Params::default();
        let mut c = DoubleLoop::for_params(&p, Plane::Yz, 0.008).unwrap();
        c.ramp_speed = 0.05;
        c.update(1.0, &[0.0; 4]);
        for _ in 0..99 {
            c.update(1.0, &[0.0; 4]);
        }
        assert!((c.position_ref() - 100.0 * 0.008 * 0.05).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_are_named() {
        let p = Params::default();
        let bad = DoubleLoopParams {
            omega_n: -1.0,
            ..DoubleLoopParams::default()
        };
        let e = design(&p, Plane::Yz, &bad).unwrap_err();
        assert!(e.to_string().contains("omega_n"), "{e}");
    }
}
