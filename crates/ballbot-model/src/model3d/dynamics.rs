//! The equations of motion of the 3-D ballbot (Kane's method with the independent speeds
//! u = [v_x, v_y, w_x, w_y, w_z]), its energy, power balance and outputs. Every term is derived
//! in docs/MODEL3D.md; the section names there are quoted in the comments.
//!
//! ```text
//! M(q) u' = f(q, u, inputs)                     (5 x 5, M symmetric positive definite)
//! x_k' = v_x, y_k' = v_y,  q' = q (0, w) / 2 - k_q (|q|^2 - 1) q,  psi' = W(q) u
//! ```
//! One generic code path ([`Real`]) gives the right-hand side in `f64` and its exact directional
//! derivatives in [`Dual`](super::real::Dual) numbers.

use super::params::Params3d;
use super::real::Real;
use super::rotation::{rotation, tait_bryan, tait_bryan_rates, unwrap_near};
use super::state::{idx, State3d, N_STATES};
use crate::model::state::{idx as planar, Inputs, StateVector, N_INPUTS};
use nalgebra::{Matrix3, Vector3};

/// Rate [1/s] at which q' pulls |q| back to 1: q' gets the radial term -k_q (|q|^2 - 1) q
/// ("Normalization" in docs/MODEL3D.md). The physics uses q / |q|, so the term changes no
/// motion; it only keeps integration error in |q| from accumulating under any integrator,
/// including a Model Exchange importer's, which cannot project the state after a step (fixed-step
/// loops do: [`Plant3d::step`]). 10/s leaves explicit integrators stable up to steps of 0.1 s.
pub const QUAT_NORM_GAIN: f64 = 10.0;

type V3<T> = [T; 3];

#[inline(always)]
fn dot<T: Real>(a: &V3<T>, b: &V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross<T: Real>(a: &V3<T>, b: &V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// m v for a constant matrix m.
#[inline(always)]
fn mat_vec<T: Real>(m: &[[f64; 3]; 3], v: &V3<T>) -> V3<T> {
    [0, 1, 2].map(|i| v[0] * m[i][0] + v[1] * m[i][1] + v[2] * m[i][2])
}

/// m^T v for a constant matrix m.
#[inline(always)]
fn mat_t_vec<T: Real>(m: &[[f64; 3]; 3], v: &V3<T>) -> V3<T> {
    [0, 1, 2].map(|j| v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j])
}

/// The isotropic Coulomb force d sgn(v) along a planar velocity (v_x, v_y), with sgn regularized
/// as in the planar model: d tanh(|v| / scale) v / |v|. tanh(r)/r is even in r, so the force is
/// smooth at rest (with slope d / scale, the planar model's) and its derivative exists.
#[inline(always)]
fn coulomb<T: Real>(d: f64, vx: T, vy: T, scale: f64) -> (T, T) {
    if d == 0.0 {
        return (T::cst(0.0), T::cst(0.0));
    }
    let r2 = (vx * vx + vy * vy) / (scale * scale);
    let tanh_r_over_r = if r2.re() < 1e-6 {
        // 1 - r^2/3 + 2 r^4/15 (next term 17 r^6 / 315 < 1e-19)
        T::cst(1.0) - r2 / 3.0 + r2 * r2 * (2.0 / 15.0)
    } else {
        let r = r2.sqrt();
        r.tanh() / r
    };
    let k = tanh_r_over_r * (d / scale);
    (vx * k, vy * k)
}

/// Everything the right-hand side needs at one state: the kinematic quantities and the mass
/// matrix blocks (docs/MODEL3D.md, "Mass matrix").
struct Terms<T> {
    /// R rows: R^T e_x, R^T e_y and g_b = R^T e_z, the inertial axes in body axes.
    r: [[T; 3]; 3],
    w: V3<T>,
    /// Ball angular velocity in body axes.
    wk: V3<T>,
    /// Wheel speeds psi_dot_1..3.
    psi_dot: V3<T>,
    /// M_vv (symmetric 2 x 2): m11, m12, m22.
    m_vv: [T; 3],
    /// M_vw rows (2 x 3).
    m_vw: [V3<T>; 2],
}

/// The input and dissipated power of a state and input, [`Plant3d::power`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Power {
    /// Power of the motor torques (with those of the acceleration commands), the push force and
    /// the yaw torque [W].
    pub input: f64,
    /// Power lost to viscous and Coulomb friction (>= 0) [W].
    pub dissipated: f64,
}

/// The interface's outputs of a state (docs/MODEL3D.md, "Outputs").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs3d {
    /// [theta_x, theta_y, theta_z]: Tait-Bryan angles, theta_z continuous (see `idx::HEADING`).
    pub theta: Vector3<f64>,
    /// [omega_x, omega_y, omega_z]: the rates of the angles.
    pub omega: Vector3<f64>,
    /// Wheel speeds psi_dot_1..3 relative to the body.
    pub psi_dot: Vector3<f64>,
    /// Kinetic plus potential energy [J].
    pub energy: f64,
    /// The unit quaternion q / |q| (q_w, q_x, q_y, q_z).
    pub quaternion: [f64; 4],
}

/// Number of entries of [`Plant3d::output_vector`].
pub const N_OUTPUTS: usize = 14;

/// The 3-D model for one parameter set, with the constant geometry and mass-matrix block done once.
/// Cheap to copy; build it once, not per right-hand side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant3d {
    pub p: Params3d,
    /// Rows n_i: psi_dot_i = n_i . (w_ball - w_body), body axes (docs/MODEL3D.md, "Wheels").
    pub n: [[f64; 3]; 3],
    /// J_wheel N^T N: the wheels' inertia seen by the relative rotation ball - body.
    k: [[f64; 3]; 3],
    /// The constant block M_ww = diag(J_bx + M_b l^2, J_by + M_b l^2, J_bz) + K and its inverse.
    m_ww: [[f64; 3]; 3],
    m_ww_inv: [[f64; 3]; 3],
    /// M_k + J_k / r_k^2 + M_b.
    m_t: f64,
    mbl: f64,
}

impl Plant3d {
    /// The model for `p`. The parameters are not validated here (see [`Params3d::validate`]); a
    /// set that `validate` accepts gives a positive definite mass matrix.
    pub fn new(p: &Params3d) -> Self {
        let (sa, ca) = p.alpha.sin_cos();
        let ratio = p.r_k / p.r_w;
        let mut n = [[0.0; 3]; 3];
        for (i, row) in n.iter_mut().enumerate() {
            // wheel i at azimuth phi_i = -(i-1) beta; contact point r_k (sa cos phi, sa sin phi,
            // ca), drive direction (-sin phi, cos phi, 0); n_i = p_i x d_i / r_w
            let (sp, cp) = (-(i as f64) * p.beta).sin_cos();
            *row = [-ratio * ca * cp, -ratio * ca * sp, ratio * sa];
        }
        let mut k = [[0.0; 3]; 3];
        for (a, row) in k.iter_mut().enumerate() {
            for (b, v) in row.iter_mut().enumerate() {
                *v = p.j_wheel * (0..3).map(|i| n[i][a] * n[i][b]).sum::<f64>();
            }
        }
        let mbl = p.m_b * p.l;
        let mut m_ww = k;
        m_ww[0][0] += p.j_bx + mbl * p.l;
        m_ww[1][1] += p.j_by + mbl * p.l;
        m_ww[2][2] += p.j_bz;
        let inv = Matrix3::from_fn(|i, j| m_ww[i][j])
            .try_inverse()
            .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        Plant3d {
            p: *p,
            n,
            k,
            m_ww,
            m_ww_inv: [0, 1, 2].map(|i| [0, 1, 2].map(|j| inv[(i, j)])),
            m_t: p.m_k + p.j_k / (p.r_k * p.r_k) + p.m_b,
            mbl,
        }
    }

    /// Kinematics and mass-matrix blocks at state `x`.
    #[inline(always)]
    fn terms<T: Real>(&self, x: &[T; N_STATES]) -> Terms<T> {
        let r = rotation(&[x[idx::Q_W], x[idx::Q_X], x[idx::Q_Y], x[idx::Q_Z]]);
        let (c1, c2) = (r[0], r[1]);
        let (vx, vy) = (x[idx::V_X], x[idx::V_Y]);
        let w = [x[idx::W_X], x[idx::W_Y], x[idx::W_Z]];
        let inv_rk = 1.0 / self.p.r_k;
        // w_ball = (-v_y, v_x, 0) / r_k (rolling, no spin), in body axes
        let wk = [0, 1, 2].map(|i| (c2[i] * vx - c1[i] * vy) * inv_rk);
        let rho = [0, 1, 2].map(|i| wk[i] - w[i]);
        let psi_dot = mat_vec(&self.n, &rho);
        let kc1 = mat_vec(&self.k, &c1);
        let kc2 = mat_vec(&self.k, &c2);
        let inv_rk2 = inv_rk * inv_rk;
        let m_vv = [
            dot(&c2, &kc2) * inv_rk2 + self.m_t,
            -dot(&c2, &kc1) * inv_rk2,
            dot(&c1, &kc1) * inv_rk2 + self.m_t,
        ];
        // M_b l (e_z x c_a) from the body's translation, -/+ K c / r_k from the wheels
        let mbl = self.mbl;
        let m_vw = [
            [
                c1[1] * (-mbl) - kc2[0] * inv_rk,
                c1[0] * mbl - kc2[1] * inv_rk,
                -kc2[2] * inv_rk,
            ],
            [
                c2[1] * (-mbl) + kc1[0] * inv_rk,
                c2[0] * mbl + kc1[1] * inv_rk,
                kc1[2] * inv_rk,
            ],
        ];
        Terms {
            r,
            w,
            wk,
            psi_dot,
            m_vv,
            m_vw,
        }
    }

    /// The generalized forces f of M u' = f (all but the inertia terms M u') in any [`Real`],
    /// with the terms they were computed from.
    #[inline(always)]
    fn generalized_forces<T: Real>(
        &self,
        x: &[T; N_STATES],
        u: &[T; N_INPUTS],
    ) -> (Terms<T>, [T; 5]) {
        let p = &self.p;
        let t = self.terms(x);
        let (c1, c2, gb) = (t.r[0], t.r[1], t.r[2]);
        let w = t.w;
        let (vx, vy) = (x[idx::V_X], x[idx::V_Y]);
        let inv_rk = 1.0 / p.r_k;

        // "Generalized forces": body translation's velocity terms, h = w x (w x l e_z)
        let h = [
            w[0] * w[2] * p.l,
            w[1] * w[2] * p.l,
            -(w[0] * w[0] + w[1] * w[1]) * p.l,
        ];
        let mut fvx = -dot(&h, &c1) * p.m_b;
        let mut fvy = -dot(&h, &c2) * p.m_b;
        // -M_b l e_z x h - w x J w: the body's gyroscopic terms about the ball centre
        let jw = [w[0] * p.j_bx, w[1] * p.j_by, w[2] * p.j_bz];
        let wjw = cross(&w, &jw);
        let mbl2 = self.mbl * p.l;
        let mut fw = [
            w[1] * w[2] * mbl2 - wjw[0],
            -(w[0] * w[2]) * mbl2 - wjw[1],
            -wjw[2],
        ];
        // Wheels: torques tau + G_wheel psi_ddot and the gyroscopic J_wheel W' u, through W^T
        let a = mat_vec(&self.n, &cross(&t.wk, &w));
        let drive = [0, 1, 2].map(|i| u[3 + i] + u[i] * p.g_wheel - a[i] * p.j_wheel);
        let s = mat_t_vec(&self.n, &drive);
        fvx += dot(&c2, &s) * inv_rk;
        fvy -= dot(&c1, &s) * inv_rk;
        for i in 0..3 {
            fw[i] -= s[i];
        }
        // Gravity -M_b g l (e_z x g_b); push force at the centre of mass; yaw torque about +z
        let (f_x, f_y, t_z) = (u[6], u[7], u[8]);
        let phi = [0, 1, 2].map(|i| c1[i] * f_x + c2[i] * f_y);
        let mbgl = self.mbl * p.g;
        fw[0] += gb[1] * mbgl - phi[1] * p.l + gb[0] * t_z;
        fw[1] += phi[0] * p.l - gb[0] * mbgl + gb[1] * t_z;
        fw[2] += gb[2] * t_z;
        fvx += f_x;
        fvy += f_y;
        // "Friction"
        let (ck_x, ck_y) = coulomb(p.d_k, vx, vy, p.coulomb_speed);
        fvx -= vx * p.b_vk + ck_x;
        fvy -= vy * p.b_vk + ck_y;
        let (cr_x, cr_y) = coulomb(p.d_r, w[0], w[1], p.coulomb_speed);
        fw[0] -= w[0] * p.b_r + cr_x;
        fw[1] -= w[1] * p.b_r + cr_y;

        (t, [fvx, fvy, fw[0], fw[1], fw[2]])
    }

    /// The right-hand side in any [`Real`]: dx/dt for state `x` and input vector `u` (order of
    /// `Inputs::to_vector`).
    #[inline(always)]
    pub(crate) fn rhs<T: Real>(&self, x: &[T; N_STATES], u: &[T; N_INPUTS]) -> [T; N_STATES] {
        let (t, [fvx, fvy, fw0, fw1, fw2]) = self.generalized_forces(x, u);
        let fw = [fw0, fw1, fw2];
        let w = t.w;
        let (vx, vy) = (x[idx::V_X], x[idx::V_Y]);

        // "Solving M u' = f": Schur complement on the constant M_ww block
        let zx = mat_vec(&self.m_ww_inv, &t.m_vw[0]);
        let zy = mat_vec(&self.m_ww_inv, &t.m_vw[1]);
        let s11 = t.m_vv[0] - dot(&t.m_vw[0], &zx);
        let s12 = t.m_vv[1] - dot(&t.m_vw[0], &zy);
        let s22 = t.m_vv[2] - dot(&t.m_vw[1], &zy);
        let g = mat_vec(&self.m_ww_inv, &fw);
        let bx = fvx - dot(&t.m_vw[0], &g);
        let by = fvy - dot(&t.m_vw[1], &g);
        let inv_det = T::cst(1.0) / (s11 * s22 - s12 * s12);
        let ax = (s22 * bx - s12 * by) * inv_det;
        let ay = (s11 * by - s12 * bx) * inv_det;
        let dw = [0, 1, 2].map(|i| g[i] - zx[i] * ax - zy[i] * ay);

        // "Kinematics"
        let [qw, qx, qy, qz] = [x[idx::Q_W], x[idx::Q_X], x[idx::Q_Y], x[idx::Q_Z]];
        let radial = (qw * qw + qx * qx + qy * qy + qz * qz - 1.0) * (-QUAT_NORM_GAIN);
        let mut d = [T::cst(0.0); N_STATES];
        d[idx::X_K] = vx;
        d[idx::Y_K] = vy;
        d[idx::Q_W] = (qx * w[0] + qy * w[1] + qz * w[2]) * (-0.5) + qw * radial;
        d[idx::Q_X] = (qw * w[0] + qy * w[2] - qz * w[1]) * 0.5 + qx * radial;
        d[idx::Q_Y] = (qw * w[1] + qz * w[0] - qx * w[2]) * 0.5 + qy * radial;
        d[idx::Q_Z] = (qw * w[2] + qx * w[1] - qy * w[0]) * 0.5 + qz * radial;
        d[idx::PSI_1] = t.psi_dot[0];
        d[idx::PSI_2] = t.psi_dot[1];
        d[idx::PSI_3] = t.psi_dot[2];
        d[idx::HEADING] = tait_bryan_rates(&t.r, &w)[2];
        d[idx::V_X] = ax;
        d[idx::V_Y] = ay;
        d[idx::W_X] = dw[0];
        d[idx::W_Y] = dw[1];
        d[idx::W_Z] = dw[2];
        d
    }

    /// dx/dt = f(x, u). The quaternion must not be zero (every state `state_from_angles` builds,
    /// and every state the model's own motion reaches from one, has |q| near 1).
    #[inline]
    pub fn derivatives(&self, x: &State3d, u: &Inputs) -> State3d {
        State3d::from(self.rhs(&x.data.0[0], &u.to_vector().data.0[0]))
    }

    /// Kinetic plus potential energy in any [`Real`]: 0.5 u^T M u + M_b g l (R e_z)_z.
    pub(crate) fn energy_of<T: Real>(&self, x: &[T; N_STATES]) -> T {
        let t = self.terms(x);
        let (vx, vy) = (x[idx::V_X], x[idx::V_Y]);
        let w = t.w;
        let mw = mat_vec(&self.m_ww, &w);
        let kinetic = (vx * vx * t.m_vv[0] + vx * vy * t.m_vv[1] * 2.0 + vy * vy * t.m_vv[2]) * 0.5
            + (vx * dot(&t.m_vw[0], &w) + vy * dot(&t.m_vw[1], &w))
            + dot(&w, &mw) * 0.5;
        kinetic + t.r[2][2] * (self.mbl * self.p.g)
    }

    /// Kinetic plus potential energy [J] (zero potential at the ball centre's height).
    pub fn energy(&self, x: &State3d) -> f64 {
        self.energy_of(&x.data.0[0])
    }

    /// The 5 x 5 mass matrix M(q) of u = [v_x, v_y, w_x, w_y, w_z].
    pub fn mass_matrix(&self, x: &State3d) -> nalgebra::SMatrix<f64, 5, 5> {
        let t = self.terms(&x.data.0[0]);
        let mut m = nalgebra::SMatrix::<f64, 5, 5>::zeros();
        m[(0, 0)] = t.m_vv[0];
        m[(0, 1)] = t.m_vv[1];
        m[(1, 0)] = t.m_vv[1];
        m[(1, 1)] = t.m_vv[2];
        for a in 0..2 {
            for j in 0..3 {
                m[(a, 2 + j)] = t.m_vw[a][j];
                m[(2 + j, a)] = t.m_vw[a][j];
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                m[(2 + i, 2 + j)] = self.m_ww[i][j];
            }
        }
        m
    }

    /// Wheel speeds psi_dot_1..3 relative to the body (no slip in the drive direction).
    pub fn wheel_speeds(&self, x: &State3d) -> Vector3<f64> {
        Vector3::from(self.terms(&x.data.0[0]).psi_dot)
    }

    /// The power the inputs put in and the power friction takes out at (x, u). Without friction
    /// and inputs the energy is conserved; in general dE/dt = input - dissipated
    /// (docs/MODEL3D.md, "Energy and power").
    pub fn power(&self, x: &State3d, u: &Inputs) -> Power {
        let p = &self.p;
        let t = self.terms(&x.data.0[0]);
        let (vx, vy) = (x[idx::V_X], x[idx::V_Y]);
        let w = t.w;
        let motors: f64 = (0..3)
            .map(|i| (u.tau[i] + p.g_wheel * u.psi_ddot[i]) * t.psi_dot[i])
            .sum();
        // the centre of mass moves at (v, 0) + R (w x l e_z): (R^T F) . (w x e_z) l = phi . (w_y, -w_x, 0) l
        let phi = [0, 1, 2].map(|i| t.r[0][i] * u.f_x + t.r[1][i] * u.f_y);
        let push = u.f_x * vx + u.f_y * vy + p.l * (phi[0] * w[1] - phi[1] * w[0]);
        let yaw = u.t_z * dot(&t.r[2], &w);
        let (ck_x, ck_y) = coulomb(p.d_k, vx, vy, p.coulomb_speed);
        let (cr_x, cr_y) = coulomb(p.d_r, w[0], w[1], p.coulomb_speed);
        Power {
            input: motors + push + yaw,
            dissipated: p.b_vk * (vx * vx + vy * vy)
                + ck_x * vx
                + ck_y * vy
                + p.b_r * (w[0] * w[0] + w[1] * w[1])
                + cr_x * w[0]
                + cr_y * w[1],
        }
    }

    /// The outputs in any [`Real`], in the order of [`Plant3d::output_vector`].
    pub(crate) fn outputs_of<T: Real>(&self, x: &[T; N_STATES]) -> [T; N_OUTPUTS] {
        let t = self.terms(x);
        let theta = tait_bryan(&t.r);
        let rates = tait_bryan_rates(&t.r, &t.w);
        let heading = unwrap_near(theta[2].re(), x[idx::HEADING].re());
        let shift = heading - theta[2].re();
        let q = [x[idx::Q_W], x[idx::Q_X], x[idx::Q_Y], x[idx::Q_Z]];
        let inv_norm = T::cst(1.0) / (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        [
            theta[0],
            theta[1],
            theta[2] + shift,
            rates[0],
            rates[1],
            rates[2],
            t.psi_dot[0],
            t.psi_dot[1],
            t.psi_dot[2],
            self.energy_of(x),
            q[0] * inv_norm,
            q[1] * inv_norm,
            q[2] * inv_norm,
            q[3] * inv_norm,
        ]
    }

    /// `[theta_x, theta_y, theta_z, omega_x, omega_y, omega_z, psi_dot_1..3, energy, q_w, q_x,
    /// q_y, q_z]` (the quaternion normalized).
    pub fn output_vector(&self, x: &State3d) -> nalgebra::SVector<f64, N_OUTPUTS> {
        nalgebra::SVector::from(self.outputs_of(&x.data.0[0]))
    }

    /// The interface's outputs that are not states (docs/MODEL3D.md, "Outputs").
    pub fn outputs(&self, x: &State3d) -> Outputs3d {
        let o = self.outputs_of(&x.data.0[0]);
        Outputs3d {
            theta: Vector3::new(o[0], o[1], o[2]),
            omega: Vector3::new(o[3], o[4], o[5]),
            psi_dot: Vector3::new(o[6], o[7], o[8]),
            energy: o[9],
            quaternion: [o[10], o[11], o[12], o[13]],
        }
    }

    /// The state in the planar model's coordinates (its 10-state order): the Tait-Bryan angles
    /// and their rates, ball position and velocity. What a planar controller measures.
    pub fn planar_view(&self, x: &State3d) -> StateVector {
        let o = self.outputs(x);
        let mut s = StateVector::zeros();
        s[planar::THETA_X] = o.theta[0];
        s[planar::OMEGA_X] = o.omega[0];
        s[planar::Y_K] = x[idx::Y_K];
        s[planar::V_Y] = x[idx::V_Y];
        s[planar::THETA_Y] = o.theta[1];
        s[planar::OMEGA_Y] = o.omega[1];
        s[planar::X_K] = x[idx::X_K];
        s[planar::V_X] = x[idx::V_X];
        s[planar::THETA_Z] = o.theta[2];
        s[planar::OMEGA_Z] = o.omega[2];
        s
    }

    /// |q|, which the model keeps at 1 (see [`QUAT_NORM_GAIN`]).
    pub fn quaternion_norm(x: &State3d) -> f64 {
        x.fixed_rows::<4>(idx::Q_W).norm()
    }

    /// Projects the state's quaternion onto |q| = 1 (a zero quaternion is left alone). Nothing
    /// physical changes (the equations see q / |q|); a fixed-step integrator that can touch the
    /// state between steps calls this after each step, so the stored q stays unit to rounding.
    pub fn normalize(x: &mut State3d) {
        let n = Self::quaternion_norm(x);
        if n > 0.0 && n.is_finite() {
            for i in idx::Q_W..=idx::Q_Z {
                x[i] /= n;
            }
        }
    }

    /// One classic RK4 step of `h` with the input held, then [`Plant3d::normalize`]: the step a
    /// Co-Simulation or a sampled loop takes.
    pub fn step(&self, x: &State3d, u: &Inputs, h: f64) -> State3d {
        let mut y = crate::sim::rk4_step(|_, x| self.derivatives(x, u), 0.0, x, h);
        Self::normalize(&mut y);
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model3d::state::state_from_angles;

    #[test]
    fn coulomb_series_and_tanh_branches_meet() {
        use crate::model3d::real::Dual;
        let (d, c) = (0.3, 0.01);
        // |v| / c = 1e-3 is the switch; the two branches on either side, value and slope
        let at = |s: f64| {
            coulomb(
                d,
                Dual::new(0.6 * s * c, 0.6),
                Dual::new(0.8 * s * c, 0.8),
                c,
            )
        };
        let (below, above) = (at(1e-3 * (1.0 - 1e-9)), at(1e-3 * (1.0 + 1e-9)));
        assert!((below.0.re - above.0.re).abs() < 1e-8 * above.0.re.abs());
        assert!((below.0.eps - above.0.eps).abs() < 1e-9 * above.0.eps.abs());
        // slope d / c at rest, as the planar model's d tanh(v / c)
        let rest = coulomb(d, Dual::new(0.0, 1.0), Dual::new(0.0, 0.0), c);
        assert_eq!(rest.0.re, 0.0);
        assert!((rest.0.eps - d / c).abs() < 1e-12);
        // and far out the force is d along the velocity
        let (fx, fy) = coulomb(d, 3.0, 4.0, c);
        assert!((fx - 0.6 * d).abs() < 1e-12 && (fy - 0.8 * d).abs() < 1e-12);
    }

    #[test]
    fn upright_rest_is_an_equilibrium() {
        let plant = Plant3d::new(&Params3d::default());
        let x = state_from_angles([0.0; 3], [0.0; 3], [0.3, -0.2], [0.0; 2]);
        let d = plant.derivatives(&x, &Inputs::default());
        assert_eq!(d, State3d::zeros());
    }

    #[test]
    fn mass_matrix_is_positive_definite_and_symmetric() {
        let plant = Plant3d::new(&Params3d::default());
        for k in 0..50 {
            let a = k as f64 * 0.37;
            let x = state_from_angles(
                [a.sin() * 2.0, (a * 1.3).cos() * 1.5, a],
                [0.0; 3],
                [0.0; 2],
                [0.0; 2],
            );
            let m = plant.mass_matrix(&x);
            assert_eq!(m, m.transpose());
            assert!(m.cholesky().is_some(), "angle {a}");
        }
    }

    #[test]
    fn solve_matches_a_dense_solve() {
        let plant = Plant3d::new(&Params3d {
            d_k: 0.2,
            d_r: 0.05,
            b_r: 0.1,
            ..Params3d::default()
        });
        let mut x = state_from_angles([0.4, -0.6, 1.0], [1.0, -2.0, 3.0], [0.1, 0.2], [0.5, -0.7]);
        x[idx::PSI_2] = 0.3;
        let u = Inputs {
            psi_ddot: Vector3::new(1.0, -2.0, 0.5),
            tau: Vector3::new(0.3, 0.1, -0.2),
            f_x: 2.0,
            f_y: -1.0,
            t_z: 0.4,
        };
        let d = plant.derivatives(&x, &u);
        let (_, f) = plant.generalized_forces(&x.data.0[0], &u.to_vector().data.0[0]);
        let dense = plant
            .mass_matrix(&x)
            .cholesky()
            .unwrap()
            .solve(&nalgebra::SVector::<f64, 5>::from(f));
        let ud = d.fixed_rows::<5>(idx::SPEEDS);
        assert!(
            (dense - ud).norm() < 1e-12 * (1.0 + ud.norm()),
            "{dense} vs {ud}"
        );
    }
}
