//! The LQR of eq. 27 fed by the state estimate from IMU and encoders (eq. 8-11), with and without
//! the optional sensor realism, on the nonlinear plant (RK4 at 1 ms, controller at 8 ms).

use ballbot_model::control::estimator::{plane_state, Estimator, Measurements};
use ballbot_model::control::sensors::{SensorConfig, SensorModel};
use ballbot_model::control::state_feedback::StateFeedback;
use ballbot_model::control::Plane;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::{wheel_angles, wheel_jacobian_inv, wheel_speeds};
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

fn run(exact: bool, sensors: SensorConfig, seconds: f64) -> Trajectory<10, Vector3<f64>> {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let lqr = StateFeedback::default();
    let mut est = Estimator::new(p, exact);
    let mut chain = SensorModel::new(sensors, 0.008).unwrap();
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = 2f64.to_radians();
    x0[idx::THETA_Y] = -1f64.to_radians();
    let start = x0;
    simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, _, x| {
            let truth = Measurements {
                theta: [x[idx::THETA_X], x[idx::THETA_Y], x[idx::THETA_Z]],
                omega: [x[idx::OMEGA_X], x[idx::OMEGA_Y], x[idx::OMEGA_Z]],
                psi: wheel_angles(&p, x, &start).into(),
                psi_dot: wheel_speeds(&p, x).into(),
            };
            let xe = est.update(&chain.apply(&truth));
            let u = |plane| lqr.update(&plane_state(&xe, plane), &[0.0; 4]);
            Vector3::new(u(Plane::Yz), u(Plane::Xz), 0.0)
        },
        &x0,
        &SampledConfig::for_duration(0.008, seconds, 8),
    )
    .expect("simulation runs")
}

#[test]
fn balances_on_the_exact_estimate_as_on_the_true_state() {
    let tr = run(true, SensorConfig::default(), 6.0);
    for i in [idx::THETA_X, idx::THETA_Y] {
        assert!(tr.max_abs_after(i, 3.0).to_degrees() < 0.05);
    }
    // Positions are relative to the start, which is the origin here.
    for i in [idx::X_K, idx::Y_K] {
        assert!(tr.last()[i].abs() < 0.01, "ball {i} at {}", tr.last()[i]);
    }
}

#[test]
fn balances_on_the_paper_estimate_with_an_offset() {
    // Eq. 10-11 ignore the tilt: the position estimate is y - r_k (theta - theta_0). The loop
    // balances and brings the estimate to 0, so upright at rest the ball ends r_k theta_0 behind
    // its start (4 mm for 2 deg).
    let tr = run(false, SensorConfig::default(), 8.0);
    for i in [idx::THETA_X, idx::THETA_Y] {
        assert!(tr.max_abs_after(i, 4.0).to_degrees() < 0.05);
    }
    let r_k = Params::default().r_k;
    let y_end = tr.last()[idx::Y_K];
    assert!(
        (y_end + r_k * 2f64.to_radians()).abs() < 1e-3,
        "y_k = {y_end}"
    );
    let x_end = tr.last()[idx::X_K];
    assert!(
        (x_end - r_k * 1f64.to_radians()).abs() < 1e-3,
        "x_k = {x_end}"
    );
}

#[test]
fn balances_with_noise_quantization_filter_and_averaging() {
    let sensors = SensorConfig {
        theta_noise_std: 0.1f64.to_radians(),
        omega_noise_std: 0.5f64.to_radians(),
        seed: 42,
        counts_per_rev: 4000.0,
        complementary_n: 0.1,
        speed_average: true,
    };
    let tr = run(true, sensors, 10.0);
    let ideal = run(true, SensorConfig::default(), 10.0);
    // Section VI-A: the tilt stays within +-1 deg while station keeping; the noise is visible.
    for i in [idx::THETA_X, idx::THETA_Y] {
        let late = tr.max_abs_after(i, 3.0).to_degrees();
        assert!(late < 1.0, "tilt {i}: {late} deg");
        let noisy = tr.max_abs_after(i, 6.0).to_degrees();
        let late_ideal = ideal.max_abs_after(i, 6.0).to_degrees();
        assert!(
            noisy > 10.0 * late_ideal,
            "{noisy} vs ideal {late_ideal} deg"
        );
    }
    for i in [idx::X_K, idx::Y_K] {
        assert!(tr.max_abs_after(i, 3.0) < 0.05, "ball {i}");
    }
}
