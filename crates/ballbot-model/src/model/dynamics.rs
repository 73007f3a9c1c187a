//! Eq. 2-7: the nonlinear planar ballbot. This is the one place where the mass matrix M, the
//! Coriolis term C, friction D, gravity G and the input map live.
//!
//! Per vertical plane, q = [pos, theta]:
//! ```text
//! M(th) = [ J_k/r_k^2 + J_w/r_w^2 + M_k + M_b      M_b l cos th - J_w r_k/r_w^2 ]
//!         [ M_b l cos th - J_w r_k/r_w^2           J_b + M_b l^2 + J_w r_k^2/r_w^2 ]
//! C qdot = [-M_b l sin th thdot^2, 0]
//! D      = [B_vk v + d_k sgn(v), b_r thdot + d_r sgn(thdot)]      (Pham eq. 7)
//! G      = [0, -M_b g l sin th]
//! M qddot + C qdot + D + G = Q tau + [F, F l cos th],   Q = [1/r_w, -r_k/r_w]
//! ```
//! with tau the plane's virtual wheel torque: tau_x = G_x psi_ddot_x + (J^-T tau_r)_x in the yz-plane
//! (push force F_y), tau_y = G_y psi_ddot_y + (J^-T tau_r)_y in the xz-plane (push force F_x), and
//! psi_ddot_v = J psi_ddot_r. Heading: theta_z'' = Q_z (G_z psi_ddot_z + (J^-T tau_r)_z + T_z); T_z
//! enters through Q_z because J_z (and so the true yaw inertia) is not reported.
//!
//! sgn(s) is regularized as tanh(s / coulomb_speed) so the right-hand side stays smooth: adaptive
//! and Model Exchange integrators then need no switching events and the Jacobians exist everywhere.

use super::kinematics::{
    virtual_wheel_angles, virtual_wheel_speeds, wheel_jacobian, wheel_jacobian_inv,
};
use super::params::Params;
use super::state::{idx, Inputs, StateVector};
use nalgebra::{Matrix3, Vector2, Vector3};

/// Regularized sign: tanh(s / scale).
#[inline]
pub fn smooth_sign(s: f64, scale: f64) -> f64 {
    (s / scale).tanh()
}

/// Derivative of [`smooth_sign`] with respect to s.
#[inline]
pub fn smooth_sign_slope(s: f64, scale: f64) -> f64 {
    let t = (s / scale).tanh();
    (1.0 - t * t) / scale
}

/// Coulomb force d sgn(s), regularized; skips the tanh when the coefficient is zero (the default).
#[inline]
pub fn coulomb(d: f64, s: f64, scale: f64) -> f64 {
    if d == 0.0 {
        0.0
    } else {
        d * smooth_sign(s, scale)
    }
}

/// d/ds of [`coulomb`].
#[inline]
pub fn coulomb_slope(d: f64, s: f64, scale: f64) -> f64 {
    if d == 0.0 {
        0.0
    } else {
        d * smooth_sign_slope(s, scale)
    }
}

/// Parameters with the trigonometry and matrix inverses of the kinematics done once. Cheap to copy;
/// use it in loops instead of the free functions, which rebuild it on every call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    pub p: Params,
    /// J of eq. 8.
    pub j: Matrix3<f64>,
    /// J^-1: omni-wheel speeds from virtual wheel speeds.
    pub j_inv: Matrix3<f64>,
    /// J^-T: virtual torques from motor torques.
    pub j_inv_t: Matrix3<f64>,
    m11: f64,
    m22: f64,
    m12_wheel: f64,
    mbl: f64,
}

/// Accelerations of one vertical plane and their partial derivatives (q = [pos, theta]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanePartials {
    /// [pos'', theta''].
    pub qdd: Vector2<f64>,
    pub d_theta: Vector2<f64>,
    pub d_omega: Vector2<f64>,
    pub d_vel: Vector2<f64>,
    /// With respect to the plane's virtual wheel torque.
    pub d_tau: Vector2<f64>,
    /// With respect to the push force at the centre of mass.
    pub d_force: Vector2<f64>,
}

impl Plant {
    pub fn new(p: &Params) -> Self {
        let j_inv = wheel_jacobian_inv(p.alpha, p.beta);
        Plant {
            p: *p,
            j: wheel_jacobian(p.alpha, p.beta),
            j_inv,
            j_inv_t: j_inv.transpose(),
            m11: p.j_k / (p.r_k * p.r_k) + p.j_w / (p.r_w * p.r_w) + p.m_k + p.m_b,
            m22: p.j_b + p.m_b * p.l * p.l + p.j_w * p.r_k * p.r_k / (p.r_w * p.r_w),
            m12_wheel: p.j_w * p.r_k / (p.r_w * p.r_w),
            mbl: p.m_b * p.l,
        }
    }

    /// Mass matrix M(theta) of eq. 2.
    pub fn mass_matrix(&self, theta: f64) -> nalgebra::Matrix2<f64> {
        let m12 = self.mbl * theta.cos() - self.m12_wheel;
        nalgebra::Matrix2::new(self.m11, m12, m12, self.m22)
    }

    /// Virtual wheel torques of all three planes: [tau_x, tau_y, tau_z] = G psi_ddot_v + J^-T tau_r.
    #[inline]
    pub fn virtual_torques(&self, u: &Inputs) -> Vector3<f64> {
        // Written out rather than nalgebra's generic product: this runs four times per RK4 step.
        let mv = |m: &Matrix3<f64>, x: &Vector3<f64>| {
            Vector3::new(
                m[(0, 0)] * x[0] + m[(0, 1)] * x[1] + m[(0, 2)] * x[2],
                m[(1, 0)] * x[0] + m[(1, 1)] * x[1] + m[(1, 2)] * x[2],
                m[(2, 0)] * x[0] + m[(2, 1)] * x[1] + m[(2, 2)] * x[2],
            )
        };
        let a = mv(&self.j, &u.psi_ddot);
        let t = mv(&self.j_inv_t, &u.tau);
        Vector3::new(
            self.p.g_x * a[0] + t[0],
            self.p.g_y * a[1] + t[1],
            self.p.g_z * a[2] + t[2],
        )
    }

    /// Generalized forces r = Q tau + F-term - C qdot - D - G and the determinant of M.
    #[inline]
    fn plane_forces(&self, th: f64, om: f64, v: f64, tau: f64, force: f64) -> (Vector2<f64>, f64) {
        let trig = th.sin_cos();
        (
            self.forces_at(trig, self.friction(om, v), om, tau, force),
            trig.1,
        )
    }

    /// The friction of one plane: (ball-ground, ball-body) for its ball velocity `v` and body
    /// rate `om`.
    #[inline(always)]
    fn friction(&self, om: f64, v: f64) -> (f64, f64) {
        let p = &self.p;
        (
            p.b_vk * v + coulomb(p.d_k, v, p.coulomb_speed),
            p.b_r * om + coulomb(p.d_r, om, p.coulomb_speed),
        )
    }

    /// [`Plant::plane_forces`] from the tilt's (sin, cos) and the plane's [`Plant::friction`].
    #[inline(always)]
    fn forces_at(
        &self,
        (s, c): (f64, f64),
        (d_ball, d_body): (f64, f64),
        om: f64,
        tau: f64,
        force: f64,
    ) -> Vector2<f64> {
        let p = &self.p;
        Vector2::new(
            tau / p.r_w + self.mbl * s * om * om - d_ball + force,
            -p.r_k / p.r_w * tau + self.mbl * p.g * s - d_body + force * p.l * c,
        )
    }

    /// [pos'', theta''] of one vertical plane.
    #[inline]
    pub fn plane_accel(&self, th: f64, om: f64, v: f64, tau: f64, force: f64) -> Vector2<f64> {
        let (r, c) = self.plane_forces(th, om, v, tau, force);
        self.solve(r, c)
    }

    /// M(theta)^-1 r, with cos(theta) = `c`.
    #[inline(always)]
    fn solve(&self, r: Vector2<f64>, c: f64) -> Vector2<f64> {
        let m12 = self.mbl * c - self.m12_wheel;
        let det = self.m11 * self.m22 - m12 * m12;
        Vector2::new(
            (self.m22 * r[0] - m12 * r[1]) / det,
            (self.m11 * r[1] - m12 * r[0]) / det,
        )
    }

    /// Accelerations of one vertical plane with their analytic partial derivatives:
    /// d(M^-1 r)/ds = M^-1 (dr/ds - dM/ds qdd).
    pub fn plane_partials(&self, th: f64, om: f64, v: f64, tau: f64, force: f64) -> PlanePartials {
        let p = &self.p;
        let (r, c) = self.plane_forces(th, om, v, tau, force);
        let s = th.sin();
        let m12 = self.mbl * c - self.m12_wheel;
        let det = self.m11 * self.m22 - m12 * m12;
        let minv = |w: Vector2<f64>| {
            Vector2::new(
                (self.m22 * w[0] - m12 * w[1]) / det,
                (self.m11 * w[1] - m12 * w[0]) / det,
            )
        };
        let qdd = minv(r);
        // dM/dth = [[0, -mbl s], [-mbl s, 0]]
        let dm_qdd = Vector2::new(-self.mbl * s * qdd[1], -self.mbl * s * qdd[0]);
        let dr_dth = Vector2::new(self.mbl * c * om * om, self.mbl * p.g * c - force * p.l * s);
        let dr_dom = Vector2::new(
            2.0 * self.mbl * s * om,
            -(p.b_r + coulomb_slope(p.d_r, om, p.coulomb_speed)),
        );
        let dr_dv = Vector2::new(-(p.b_vk + coulomb_slope(p.d_k, v, p.coulomb_speed)), 0.0);
        PlanePartials {
            qdd,
            d_theta: minv(dr_dth - dm_qdd),
            d_omega: minv(dr_dom),
            d_vel: minv(dr_dv),
            d_tau: minv(Vector2::new(1.0 / p.r_w, -p.r_k / p.r_w)),
            d_force: minv(Vector2::new(1.0, p.l * c)),
        }
    }

    /// The right-hand side of the 10-state model.
    #[inline]
    pub fn derivatives(&self, x: &StateVector, u: &Inputs) -> StateVector {
        // The calls into libm first (sin_cos, and tanh when a Coulomb term is on): a call
        // clobbers every float register, so whatever is live across one is spilled to the stack.
        // The same operations as `plane_accel` per plane, so the same bits.
        let trig_yz = x[idx::THETA_X].sin_cos();
        let trig_xz = x[idx::THETA_Y].sin_cos();
        let friction_yz = self.friction(x[idx::OMEGA_X], x[idx::V_Y]);
        let friction_xz = self.friction(x[idx::OMEGA_Y], x[idx::V_X]);
        let tau = self.virtual_torques(u);
        let yz = self.solve(
            self.forces_at(trig_yz, friction_yz, x[idx::OMEGA_X], tau[0], u.f_y),
            trig_yz.1,
        );
        let xz = self.solve(
            self.forces_at(trig_xz, friction_xz, x[idx::OMEGA_Y], tau[1], u.f_x),
            trig_xz.1,
        );
        let mut d = StateVector::zeros();
        d[idx::THETA_X] = x[idx::OMEGA_X];
        d[idx::OMEGA_X] = yz[1];
        d[idx::Y_K] = x[idx::V_Y];
        d[idx::V_Y] = yz[0];
        d[idx::THETA_Y] = x[idx::OMEGA_Y];
        d[idx::OMEGA_Y] = xz[1];
        d[idx::X_K] = x[idx::V_X];
        d[idx::V_X] = xz[0];
        d[idx::THETA_Z] = x[idx::OMEGA_Z];
        d[idx::OMEGA_Z] = self.p.q_z * (tau[2] + u.t_z);
        d
    }

    /// Omni-wheel speeds psi_dot_1..3, as [`super::kinematics::wheel_speeds`] computes them (same
    /// operations, so the same bits) without rebuilding J^-1.
    pub fn wheel_speeds(&self, x: &StateVector) -> Vector3<f64> {
        self.j_inv * virtual_wheel_speeds(&self.p, x)
    }

    /// Omni-wheel angles psi_1..3, zero at `x0`, as [`super::kinematics::wheel_angles`] computes them.
    pub fn wheel_angles(&self, x: &StateVector, x0: &StateVector) -> Vector3<f64> {
        self.j_inv * virtual_wheel_angles(&self.p, x, x0)
    }

    /// Sum of the three planar mechanical energies: 0.5 qdot^T M qdot + M_b g l cos(theta) per
    /// vertical plane (the J_w terms of M are the virtual wheel's kinetic energy) and
    /// 0.5 omega_z^2 / Q_z for the heading.
    pub fn energy(&self, x: &StateVector) -> f64 {
        let plane = |th: f64, om: f64, v: f64| {
            let m = self.mass_matrix(th);
            let qd = Vector2::new(v, om);
            0.5 * qd.dot(&(m * qd)) + self.mbl * self.p.g * th.cos()
        };
        plane(x[idx::THETA_X], x[idx::OMEGA_X], x[idx::V_Y])
            + plane(x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::V_X])
            + 0.5 * x[idx::OMEGA_Z] * x[idx::OMEGA_Z] / self.p.q_z
    }

    /// Gradient of [`Plant::energy`] with respect to the state (zero for the positions and the
    /// heading, which the energy does not depend on).
    pub fn energy_gradient(&self, x: &StateVector) -> StateVector {
        let mut g = StateVector::zeros();
        let mut plane = |th: usize, om: usize, v: usize| {
            let (s, c) = x[th].sin_cos();
            let (w, u) = (x[om], x[v]);
            let m12 = self.mbl * c - self.m12_wheel;
            // E = 0.5 (m11 u^2 + 2 m12 u w + m22 w^2) + mbl g cos th, dm12/dth = -mbl sin th.
            g[th] = -self.mbl * s * u * w - self.mbl * self.p.g * s;
            g[om] = m12 * u + self.m22 * w;
            g[v] = self.m11 * u + m12 * w;
        };
        plane(idx::THETA_X, idx::OMEGA_X, idx::V_Y);
        plane(idx::THETA_Y, idx::OMEGA_Y, idx::V_X);
        g[idx::OMEGA_Z] = x[idx::OMEGA_Z] / self.p.q_z;
        g
    }
}

/// The right-hand side dx/dt = f(x, u) of the 10-state model (eq. 5-7 with torque, force and
/// friction terms). Builds a [`Plant`] each call; keep one for hot loops.
pub fn derivatives(p: &Params, x: &StateVector, u: &Inputs) -> StateVector {
    Plant::new(p).derivatives(x, u)
}

/// Total mechanical energy, see [`Plant::energy`].
pub fn energy(p: &Params, x: &StateVector) -> f64 {
    Plant::new(p).energy(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energy_gradient_matches_central_differences() {
        let plant = Plant::new(&Params::default());
        let x = StateVector::from_fn(|i, _| {
            0.1 + 0.07 * i as f64 * if i % 2 == 0 { 1.0 } else { -1.0 }
        });
        let g = plant.energy_gradient(&x);
        for i in 0..10 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x, x);
            xp[i] += h;
            xm[i] -= h;
            let fd = (plant.energy(&xp) - plant.energy(&xm)) / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                "state {i}: {} vs {fd}",
                g[i]
            );
        }
    }

    #[test]
    fn upright_rest_is_equilibrium() {
        let d = derivatives(
            &Params::default(),
            &StateVector::zeros(),
            &Inputs::default(),
        );
        assert_eq!(d, StateVector::zeros());
    }

    #[test]
    fn mass_matrix_is_positive_definite_at_all_tilts() {
        let plant = Plant::new(&Params::default());
        for k in 0..64 {
            let th = k as f64 * std::f64::consts::TAU / 64.0;
            let m = plant.mass_matrix(th);
            assert!(m[(0, 0)] > 0.0 && m.determinant() > 0.0, "theta {th}");
        }
    }

    #[test]
    fn body_falls_forward_when_tilted() {
        let mut x = StateVector::zeros();
        x[idx::THETA_X] = 0.1;
        let d = derivatives(&Params::default(), &x, &Inputs::default());
        assert!(d[idx::OMEGA_X] > 0.0);
    }
}
