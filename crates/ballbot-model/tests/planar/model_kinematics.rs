//! Omni-wheel kinematics (eq. 8-11) and the torque map.

use ballbot_model::model::kinematics::*;
use ballbot_model::model::{derivatives, idx, Inputs, Params, StateVector};
use ballbot_model::sim::rk4_step;
use nalgebra::{Matrix3, Vector3};

#[test]
fn j_times_j_inverse_is_identity_for_alpha_5_to_85_deg() {
    for beta_deg in [90.0f64, 100.0, 120.0, 150.0] {
        for a_deg in (5..=85).step_by(5) {
            let a = (a_deg as f64).to_radians();
            let b = beta_deg.to_radians();
            let e = (wheel_jacobian(a, b) * wheel_jacobian_inv(a, b) - Matrix3::identity()).amax();
            let e2 = (wheel_jacobian_inv(a, b) * wheel_jacobian(a, b) - Matrix3::identity()).amax();
            assert!(
                e < 1e-12 && e2 < 1e-12,
                "alpha {a_deg} beta {beta_deg}: {e} {e2}"
            );
        }
    }
}

#[test]
fn power_balance_of_the_torque_map() {
    for a_deg in [10.0f64, 45.0, 70.0] {
        let p = Params {
            alpha: a_deg.to_radians(),
            beta: 110f64.to_radians(),
            ..Params::default()
        };
        let tau_r = Vector3::new(0.3, -1.1, 0.45);
        let psi_dot_r = Vector3::new(-2.0, 0.7, 3.3);
        let tau_v = motor_to_virtual_torque(&p, &tau_r);
        let psi_dot_v = wheel_jacobian(p.alpha, p.beta) * psi_dot_r;
        let pr = tau_r.dot(&psi_dot_r);
        let pv = tau_v.dot(&psi_dot_v);
        assert!((pr - pv).abs() < 1e-12 * pr.abs().max(1.0), "{pr} vs {pv}");
        let back = virtual_to_motor_torque(&p, &tau_v);
        assert!((back - tau_r).amax() < 1e-12);
    }
}

fn moving_state() -> StateVector {
    StateVector::from([0.05, 0.3, 0.4, -0.2, -0.03, -0.1, 0.25, 0.6, 0.2, 0.9])
}

#[test]
fn wheel_speeds_follow_the_interface_convention() {
    let p = Params::default();
    let x = moving_state();
    let v = virtual_wheel_speeds(&p, &x);
    assert!((v[0] - (x[idx::V_Y] - p.r_k * x[idx::OMEGA_X]) / p.r_w).abs() < 1e-15);
    assert!((v[1] - (x[idx::V_X] - p.r_k * x[idx::OMEGA_Y]) / p.r_w).abs() < 1e-15);
    assert!((v[2] - p.r_k / p.r_w * x[idx::OMEGA_Z]).abs() < 1e-15);
    let w = wheel_speeds(&p, &x);
    assert!((wheel_jacobian(p.alpha, p.beta) * w - v).amax() < 1e-12);
}

#[test]
fn wheel_angles_are_the_integral_of_wheel_speeds() {
    // Along a trajectory of the model the angle difference over a step equals the integrated speed.
    let p = Params::default();
    let x0 = moving_state();
    let u = Inputs::wheel_accelerations(Vector3::new(0.5, -0.3, 0.2));
    let (mut x, h, mut integral) = (x0, 1e-4, Vector3::zeros());
    for _ in 0..2000 {
        // trapezoidal rule on the speeds is exact for the linear speed map when x is integrated by RK4
        let s0 = wheel_speeds(&p, &x);
        x = rk4_step(|_, x| derivatives(&p, x, &u), 0.0, &x, h);
        integral += (s0 + wheel_speeds(&p, &x)) * (h / 2.0);
    }
    let angles = wheel_angles(&p, &x, &x0);
    assert!((angles - integral).amax() < 1e-6, "{angles} vs {integral}");
    assert_eq!(wheel_angles(&p, &x0, &x0), Vector3::zeros());
}

#[test]
fn exact_estimators_invert_the_kinematics() {
    let p = Params::default();
    let x = moving_state();
    let psi = wheel_angles(&p, &x, &StateVector::zeros());
    let (xk, yk) = ball_position_exact(&p, &psi, x[idx::THETA_X], x[idx::THETA_Y]);
    assert!((xk - x[idx::X_K]).abs() < 1e-12 && (yk - x[idx::Y_K]).abs() < 1e-12);
    let psi_dot = wheel_speeds(&p, &x);
    let (vx, vy) = ball_velocity_exact(&p, &psi_dot, x[idx::OMEGA_X], x[idx::OMEGA_Y]);
    assert!((vx - x[idx::V_X]).abs() < 1e-12 && (vy - x[idx::V_Y]).abs() < 1e-12);
}

#[test]
fn paper_estimators_err_by_the_tilt_term_only() {
    let p = Params::default();
    let x = moving_state();
    let psi = wheel_angles(&p, &x, &StateVector::zeros());
    let (xk, yk) = ball_position_paper(&p, &psi);
    assert!((xk - (x[idx::X_K] - p.r_k * x[idx::THETA_Y])).abs() < 1e-12);
    assert!((yk - (x[idx::Y_K] - p.r_k * x[idx::THETA_X])).abs() < 1e-12);
    let (vx, vy) = ball_velocity_paper(&p, &wheel_speeds(&p, &x));
    assert!((vx - (x[idx::V_X] - p.r_k * x[idx::OMEGA_Y])).abs() < 1e-12);
    assert!((vy - (x[idx::V_Y] - p.r_k * x[idx::OMEGA_X])).abs() < 1e-12);
    // upright, the paper's estimate is exact
    let mut up = x;
    up[idx::THETA_X] = 0.0;
    up[idx::THETA_Y] = 0.0;
    let (xk, yk) = ball_position_paper(&p, &wheel_angles(&p, &up, &StateVector::zeros()));
    assert!((xk - up[idx::X_K]).abs() < 1e-12 && (yk - up[idx::Y_K]).abs() < 1e-12);
}

#[test]
fn eq10_ball_rates_from_wheel_speeds() {
    // eq. 9-10: phi_dot = -(r_w/r_k) J psi_dot_r, upright rolling only
    let p = Params::default();
    let psi_dot_r = Vector3::new(1.0, -2.0, 0.5);
    let phi_dot = -(p.r_w / p.r_k) * (wheel_jacobian(p.alpha, p.beta) * psi_dot_r);
    let (c, s) = (p.alpha.cos(), p.alpha.sin());
    let r3 = 3f64.sqrt();
    let m = Matrix3::new(
        -2.0 / (3.0 * c),
        1.0 / (3.0 * c),
        1.0 / (3.0 * c),
        0.0,
        -1.0 / (r3 * c),
        1.0 / (r3 * c),
        1.0 / (3.0 * s),
        1.0 / (3.0 * s),
        1.0 / (3.0 * s),
    ) * (p.r_w / p.r_k);
    assert!((phi_dot - m * psi_dot_r).amax() < 1e-12);
}
