//! The PD controller of eq. 12-15 on the nonlinear plant: RK4 at 1 ms, the
//! controller sampled at 8 ms with zero-order hold, exact states measured.

use ballbot_model::control::pd::PdController;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

/// Runs both vertical planes under the paper's PD controllers with error sign `sign`
/// (+1: e = theta - theta_ref as implemented; -1: the opposite convention).
fn run(x0: &StateVector, sign: f64, seconds: f64) -> Trajectory<10, Vector3<f64>> {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let mut pd_x = PdController::default();
    let mut pd_y = PdController::default();
    let cfg = SampledConfig::for_duration(0.008, seconds, 8);
    simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, _, x| {
            Vector3::new(
                pd_x.update(0.0, sign * x[idx::THETA_X]),
                pd_y.update(0.0, sign * x[idx::THETA_Y]),
                0.0,
            )
        },
        x0,
        &cfg,
    )
    .expect("simulation runs")
}

#[test]
fn pd_balances_from_two_degrees() {
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = 2f64.to_radians();
    x0[idx::THETA_Y] = -2f64.to_radians();
    let tr = run(&x0, 1.0, 10.0);
    for i in [idx::THETA_X, idx::THETA_Y] {
        let late = tr.max_abs_after(i, 3.0).to_degrees();
        assert!(late < 0.05, "tilt {i} still {late} deg after 3 s");
        let peak = tr.max_abs_after(i, 0.0).to_degrees();
        assert!(peak <= 2.0 + 1e-9, "tilt {i} overshoots to {peak} deg");
    }
    // The PD balances the tilt only: the ball rolls off to some new resting place and stays there
    // (no position feedback), it does not run away.
    let y_end = tr.last()[idx::Y_K];
    assert!(y_end.abs() > 1e-3 && y_end.abs() < 0.5, "y_k = {y_end}");
    assert!(tr.last()[idx::V_Y].abs() < 1e-3);
}

#[test]
fn the_opposite_error_sign_falls_over() {
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = 2f64.to_radians();
    let tr = run(&x0, -1.0, 2.0);
    let peak = tr.max_abs_after(idx::THETA_X, 0.0).to_degrees();
    assert!(peak > 45.0, "peak tilt {peak} deg");
}
