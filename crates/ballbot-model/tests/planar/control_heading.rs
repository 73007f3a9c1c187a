//! The heading LQR of section V-D on the nonlinear plant (Fig. 29-30).

use ballbot_model::control::heading::HeadingController;
use ballbot_model::control::state_feedback::StateFeedback;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

fn run(theta_z0: f64, theta_z_ref: f64, seconds: f64) -> Trajectory<10, Vector3<f64>> {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let c = HeadingController::default();
    // The tilt planes are open-loop unstable: balance them (round-off of J J^-1 alone would grow).
    let lqr = StateFeedback::default();
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_Z] = theta_z0;
    simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, _, x| {
            let yz = [x[idx::THETA_X], x[idx::OMEGA_X], x[idx::Y_K], x[idx::V_Y]];
            let xz = [x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::X_K], x[idx::V_X]];
            Vector3::new(
                lqr.update(&yz, &[0.0; 4]),
                lqr.update(&xz, &[0.0; 4]),
                c.update(theta_z_ref, x[idx::THETA_Z], x[idx::OMEGA_Z]),
            )
        },
        &x0,
        &SampledConfig::for_duration(0.008, seconds, 8),
    )
    .expect("simulation runs")
}

#[test]
fn returns_from_thirty_degrees() {
    let tr = run(30f64.to_radians(), 0.0, 8.0);
    let at5 = tr.at(5.0)[idx::THETA_Z].to_degrees();
    assert!(at5.abs() < 0.5, "theta_z(5 s) = {at5} deg");
    assert!(tr.max_abs_after(idx::THETA_Z, 5.0).to_degrees() < 0.5);
    // Heading alone does not tilt the body or move the ball.
    assert!(tr.max_abs_after(idx::THETA_X, 0.0) < 1e-9);
    assert!(tr.max_abs_after(idx::Y_K, 0.0) < 1e-9);
}

#[test]
fn tracks_a_25_degree_step_without_steady_state_error() {
    let target = 25f64.to_radians();
    let tr = run(0.0, target, 15.0);
    let err = (tr.last()[idx::THETA_Z] - target).to_degrees();
    assert!(err.abs() < 0.01, "final error {err} deg");
    let peak =
        tr.x.iter()
            .map(|x| x[idx::THETA_Z])
            .fold(f64::MIN, f64::max);
    // "a slight overshoot" (Fig. 30): below 10 %.
    assert!(peak < 1.1 * target, "peak {} deg", peak.to_degrees());
}
