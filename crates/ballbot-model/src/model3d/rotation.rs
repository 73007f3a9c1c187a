//! The body's orientation: the unit quaternion, its rotation matrix, and the Tait-Bryan angles of
//! the interface (docs/MODEL3D.md, "Frames and angles").
//!
//! q = (q_w, q_x, q_y, q_z) (Hamilton, scalar first) rotates body axes into the inertial frame:
//! v_N = R(q) v_B. The interface's angles are the z-y-x sequence
//! `R = R_z(theta_z) R_y(theta_y) R_x(-theta_x)`: heading theta_z about +z, then theta_y about the
//! new y axis, then -theta_x about the newest x axis. The minus sign makes a positive theta_x move
//! the centre of mass towards +y, as the planar model's y_k + l sin(theta_x) does.

use super::real::Real;

/// R(q) / |q|^2 as rows: the rotation of the direction of q, for any q != 0 (no square root).
#[inline(always)]
pub fn rotation<T: Real>(q: &[T; 4]) -> [[T; 3]; 3] {
    let [w, x, y, z] = *q;
    let (ww, xx, yy, zz) = (w * w, x * x, y * y, z * z);
    let inv = T::cst(1.0) / (ww + xx + yy + zz);
    let two_inv = inv * 2.0;
    let (xy, xz, yz, wx, wy, wz) = (x * y, x * z, y * z, w * x, w * y, w * z);
    [
        [
            (ww + xx - yy - zz) * inv,
            (xy - wz) * two_inv,
            (xz + wy) * two_inv,
        ],
        [
            (xy + wz) * two_inv,
            (ww - xx + yy - zz) * inv,
            (yz - wx) * two_inv,
        ],
        [
            (xz - wy) * two_inv,
            (yz + wx) * two_inv,
            (ww - xx - yy + zz) * inv,
        ],
    ]
}

/// [theta_x, theta_y, theta_z] of the rotation `r`: theta_y = asin(-R_20) in [-pi/2, pi/2],
/// theta_x = -atan2(R_21, R_22) and theta_z = atan2(R_10, R_00), both in [-pi, pi].
#[inline]
pub fn tait_bryan<T: Real>(r: &[[T; 3]; 3]) -> [T; 3] {
    [
        -r[2][1].atan2(r[2][2]),
        (-r[2][0]).clamp_unit().asin(),
        r[1][0].atan2(r[0][0]),
    ]
}

/// The angle rates are singular at theta_y = +-90 deg (the gimbal lock of any Tait-Bryan
/// sequence); they divide by cos^2(theta_y) + GIMBAL_EPS2 instead of cos^2(theta_y), so they are
/// finite everywhere and within 1e-10 (relative) of the exact rates up to |theta_y| = 89.9994 deg.
pub const GIMBAL_EPS2: f64 = 1e-16;

/// The rates [theta_x', theta_y', theta_z'] of the angles of `r` for the body rates `w` (body
/// axes). With phi = -theta_x: phi' = w_x + (w_y sin phi + w_z cos phi) tan theta_y,
/// theta_y' = w_y cos phi - w_z sin phi, theta_z' = (w_y sin phi + w_z cos phi) / cos theta_y,
/// written with R_21 = cos theta_y sin phi, R_22 = cos theta_y cos phi, R_20 = -sin theta_y.
#[inline]
pub fn tait_bryan_rates<T: Real>(r: &[[T; 3]; 3], w: &[T; 3]) -> [T; 3] {
    let (r20, r21, r22) = (r[2][0], r[2][1], r[2][2]);
    let c2 = r21 * r21 + r22 * r22;
    let inv_c2 = T::cst(1.0) / (c2 + GIMBAL_EPS2);
    // cos theta_y (sin phi, cos phi) projections of the body rates
    let a = w[1] * r21 + w[2] * r22;
    let b = w[1] * r22 - w[2] * r21;
    let heading_rate = a * inv_c2;
    let phi_rate = w[0] - heading_rate * r20;
    let pitch_rate = b * (c2 * inv_c2 * inv_c2).sqrt();
    [-phi_rate, pitch_rate, heading_rate]
}

/// The unit quaternion of the angles [theta_x, theta_y, theta_z] (q_w >= 0 for |angles| < pi).
pub fn quaternion_from_tait_bryan(theta: [f64; 3]) -> [f64; 4] {
    let (sx, cx) = (-0.5 * theta[0]).sin_cos();
    let (sy, cy) = (0.5 * theta[1]).sin_cos();
    let (sz, cz) = (0.5 * theta[2]).sin_cos();
    // q_z(theta_z) q_y(theta_y) q_x(-theta_x)
    [
        cz * cy * cx + sz * sy * sx,
        cz * cy * sx - sz * sy * cx,
        cz * sy * cx + sz * cy * sx,
        sz * cy * cx - cz * sy * sx,
    ]
}

/// Body rates (body axes) of the angles `theta` changing at `theta_dot`: the inverse of
/// [`tait_bryan_rates`] (exact, no singularity in this direction).
pub fn body_rates_from_tait_bryan(theta: [f64; 3], theta_dot: [f64; 3]) -> [f64; 3] {
    let (sp, cp) = (-theta[0]).sin_cos();
    let (st, ct) = theta[1].sin_cos();
    let (phi_dot, th_dot, psi_dot) = (-theta_dot[0], theta_dot[1], theta_dot[2]);
    [
        phi_dot - psi_dot * st,
        th_dot * cp + psi_dot * ct * sp,
        -th_dot * sp + psi_dot * ct * cp,
    ]
}

/// Hamilton product q p.
pub fn quaternion_product(q: &[f64; 4], p: &[f64; 4]) -> [f64; 4] {
    [
        q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3],
        q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2],
        q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1],
        q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0],
    ]
}

/// The angle in `angle + 2 pi k` nearest `reference`: continues an angle given modulo 2 pi.
#[inline]
pub fn unwrap_near(angle: f64, reference: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let k = ((reference - angle) / tau).round();
    if k.is_finite() {
        angle + tau * k
    } else {
        angle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot_x(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    }
    fn rot_y(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    }
    fn rot_z(a: f64) -> [[f64; 3]; 3] {
        let (s, c) = a.sin_cos();
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    }
    fn mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
            }
        }
        m
    }

    const ANGLES: [[f64; 3]; 4] = [
        [0.3, -0.5, 2.0],
        [-1.2, 0.9, -2.9],
        [0.0, 0.0, 0.4],
        [2.5, -1.4, 0.1],
    ];

    #[test]
    fn quaternion_is_the_z_y_x_sequence_and_angles_invert_it() {
        for th in ANGLES {
            let q = quaternion_from_tait_bryan(th);
            let r = rotation(&q);
            let want = mul(&mul(&rot_z(th[2]), &rot_y(th[1])), &rot_x(-th[0]));
            for i in 0..3 {
                for j in 0..3 {
                    assert!((r[i][j] - want[i][j]).abs() < 1e-15, "{th:?} R[{i}][{j}]");
                }
            }
            let back = tait_bryan(&r);
            for k in 0..3 {
                assert!((back[k] - th[k]).abs() < 1e-14, "{th:?} -> {back:?}");
            }
            // Scaling q does not change the rotation.
            let r2 = rotation(&q.map(|v| 3.0 * v));
            assert!((r2[1][2] - r[1][2]).abs() < 1e-15);
        }
    }

    #[test]
    fn positive_theta_x_moves_the_centre_of_mass_to_plus_y() {
        let r = rotation(&quaternion_from_tait_bryan([0.2, 0.0, 0.0]));
        // body z axis in the inertial frame: the third column
        assert!((r[1][2] - 0.2f64.sin()).abs() < 1e-15);
        let r = rotation(&quaternion_from_tait_bryan([0.0, 0.2, 0.0]));
        assert!((r[0][2] - 0.2f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn rates_invert_body_rates_and_match_finite_differences() {
        for th in ANGLES {
            let th_dot = [0.7, -1.1, 3.0];
            let w = body_rates_from_tait_bryan(th, th_dot);
            let r = rotation(&quaternion_from_tait_bryan(th));
            let back = tait_bryan_rates(&r, &w);
            for k in 0..3 {
                assert!((back[k] - th_dot[k]).abs() < 1e-10, "{th:?}: {back:?}");
            }
            // The body rates rotate q as q' = q (0, w) / 2: the angles of q + h q' move by h th_dot.
            let q = quaternion_from_tait_bryan(th);
            let qd = quaternion_product(&q, &[0.0, w[0], w[1], w[2]]).map(|v| 0.5 * v);
            let h = 1e-6;
            let ang = |s: f64| {
                let qs = [0, 1, 2, 3].map(|i| q[i] + s * qd[i]);
                tait_bryan(&rotation(&qs))
            };
            let (p, m) = (ang(h), ang(-h));
            for k in 0..3 {
                let fd = (p[k] - m[k]) / (2.0 * h);
                assert!((fd - th_dot[k]).abs() < 1e-7, "{th:?} angle {k}: {fd}");
            }
        }
    }

    #[test]
    fn rates_stay_finite_at_the_gimbal_lock() {
        let r = rotation(&quaternion_from_tait_bryan([
            0.3,
            std::f64::consts::FRAC_PI_2,
            0.2,
        ]));
        let d = tait_bryan_rates(&r, &[1.0, 2.0, 3.0]);
        assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
    }

    #[test]
    fn unwrap_picks_the_nearest_branch() {
        let tau = std::f64::consts::TAU;
        assert!((unwrap_near(0.1, 2.0 * tau) - (0.1 + 2.0 * tau)).abs() < 1e-12);
        assert!((unwrap_near(3.1, -3.1) - (3.1 - tau)).abs() < 1e-12);
        assert_eq!(unwrap_near(0.5, f64::INFINITY), 0.5);
    }
}
