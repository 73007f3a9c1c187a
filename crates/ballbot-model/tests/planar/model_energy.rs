//! Energy: conserved without friction and input, dissipated with friction, and the
//! linear-vs-nonlinear trajectory error scaling.

use ballbot_model::model::{energy, idx, Inputs, Params, Plant, StateVector};
use ballbot_model::sim::{rk4_step, Dopri5};

fn frictionless() -> Params {
    Params {
        b_vk: 0.0,
        b_r: 0.0,
        d_k: 0.0,
        d_r: 0.0,
        ..Params::default()
    }
}

#[test]
fn energy_is_conserved_to_1e_8_over_10_s_from_a_10_deg_tilt() {
    let p = frictionless();
    let plant = Plant::new(&p);
    let mut x = StateVector::zeros();
    x[idx::THETA_X] = 10f64.to_radians();
    x[idx::THETA_Y] = -10f64.to_radians();
    x[idx::OMEGA_Z] = 0.3;
    let e0 = energy(&p, &x);
    let mut ode = Dopri5::new(1e-12, 1e-14);
    let u = Inputs::default();
    let mut max_dev = 0.0f64;
    let mut max_tilt = 0.0f64;
    for k in 0..100 {
        let (t0, t1) = (k as f64 * 0.1, (k + 1) as f64 * 0.1);
        x = ode
            .integrate(|_, x| plant.derivatives(x, &u), t0, &x, t1)
            .unwrap();
        max_dev = max_dev.max(((energy(&p, &x) - e0) / e0).abs());
        max_tilt = max_tilt.max(x[idx::THETA_X].abs());
    }
    // the body falls over and swings through large angles: a real test of the nonlinear terms
    assert!(max_tilt > 1.0, "max tilt {max_tilt}");
    assert!(max_dev < 1e-8, "relative energy drift {max_dev:e}");
}

#[test]
fn friction_only_removes_energy() {
    let p = Params {
        b_r: 0.02,
        d_k: 0.2,
        d_r: 0.01,
        ..Params::default()
    };
    let plant = Plant::new(&p);
    let mut x = StateVector::zeros();
    x[idx::THETA_X] = 0.2;
    x[idx::V_X] = 0.5;
    let u = Inputs::default();
    let mut e_prev = plant.energy(&x);
    let h = 1e-3;
    for k in 0..3000 {
        x = rk4_step(|_, x| plant.derivatives(x, &u), k as f64 * h, &x, h);
        let e = plant.energy(&x);
        assert!(e <= e_prev + 1e-12, "step {k}: energy rose {e_prev} -> {e}");
        e_prev = e;
    }
}

#[test]
fn linear_model_error_shrinks_like_theta0_squared_along_closed_loop_trajectories() {
    // Same LQR law on the nonlinear model and on its linearization; the trajectory difference
    // relative to theta0 must scale like theta0^2 (the model is odd, so the first neglected term
    // is cubic).
    let p = Params::default();
    let plant = Plant::new(&p);
    let (a, b) =
        ballbot_model::model::linear::linearize(&p, &StateVector::zeros(), &Inputs::default());
    let k = [-17.78, -5.12, -3.46, -2.27];
    let jinv = ballbot_model::model::kinematics::wheel_jacobian_inv(p.alpha, p.beta);
    let law = |x: &StateVector| {
        let ux = -(k[0] * x[0] + k[1] * x[1] + k[2] * x[2] + k[3] * x[3]);
        Inputs::wheel_accelerations(jinv * nalgebra::Vector3::new(ux, 0.0, 0.0))
    };
    let run = |th0: f64| {
        let mut xn = StateVector::zeros();
        xn[idx::THETA_X] = th0;
        let mut xl = xn;
        let h = 1e-3;
        let mut worst = 0.0f64;
        for s in 0..3000 {
            let t = s as f64 * h;
            xn = rk4_step(|_, x| plant.derivatives(x, &law(x)), t, &xn, h);
            xl = rk4_step(|_, x| a * x + b * law(x).to_vector(), t, &xl, h);
            worst = worst.max((xn - xl).amax());
        }
        worst / th0
    };
    let e1 = run(8f64.to_radians());
    let e2 = run(4f64.to_radians());
    let e3 = run(2f64.to_radians());
    assert!((e1 / e2 - 4.0).abs() < 0.4, "{e1} {e2}");
    assert!((e2 / e3 - 4.0).abs() < 0.2, "{e2} {e3}");
}
