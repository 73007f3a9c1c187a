//! Pham's double-loop controller designed for our plant, on the nonlinear model: RK4 at 1 ms,
//! controller at 8 ms with zero-order hold, exact states measured.

use ballbot_model::control::double_loop::{design, DoubleLoop, DoubleLoopParams};
use ballbot_model::control::Plane;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

/// Both planes to the target (x, y) with reference ramp speed `ramp` (0 = step).
fn run(
    x0: &StateVector,
    target: (f64, f64),
    ramp: f64,
    seconds: f64,
) -> Trajectory<10, Vector3<f64>> {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let settings = DoubleLoopParams::default();
    let mut cy = DoubleLoop::new(design(&p, Plane::Yz, &settings).unwrap(), 0.008, ramp).unwrap();
    let mut cx = DoubleLoop::new(design(&p, Plane::Xz, &settings).unwrap(), 0.008, ramp).unwrap();
    simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, _, x| {
            let yz = [x[idx::THETA_X], x[idx::OMEGA_X], x[idx::Y_K], x[idx::V_Y]];
            let xz = [x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::X_K], x[idx::V_X]];
            Vector3::new(cy.update(target.1, &yz), cx.update(target.0, &xz), 0.0)
        },
        x0,
        &SampledConfig::for_duration(0.008, seconds, 8),
    )
    .expect("simulation runs")
}

fn peak_tilt_deg(tr: &Trajectory<10, Vector3<f64>>) -> f64 {
    tr.max_abs_after(idx::THETA_X, 0.0)
        .max(tr.max_abs_after(idx::THETA_Y, 0.0))
        .to_degrees()
}

#[test]
fn balances_from_two_degrees_and_keeps_its_station() {
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = 2f64.to_radians();
    x0[idx::THETA_Y] = 2f64.to_radians();
    let tr = run(&x0, (0.0, 0.0), 0.0, 8.0);
    for i in [idx::THETA_X, idx::THETA_Y] {
        let late = tr.max_abs_after(i, 3.0).to_degrees();
        assert!(late < 0.05, "tilt {i}: {late} deg after 3 s");
    }
    // The inner integrator brings the ball back to where it started.
    for i in [idx::X_K, idx::Y_K] {
        assert!(tr.last()[i].abs() < 0.005, "ball {i} at {}", tr.last()[i]);
    }
}

#[test]
fn ramped_transfer_converges_with_less_tilt_than_a_step() {
    // Pham's transfer to (-0.13 m, 0.37 m); the reference ramps at 5 cm/s.
    let target = (-0.13, 0.37);
    let ramped = run(&StateVector::zeros(), target, 0.05, 15.0);
    let end = ramped.last();
    assert!(
        (end[idx::X_K] - target.0).abs() < 0.01,
        "x_k = {}",
        end[idx::X_K]
    );
    assert!(
        (end[idx::Y_K] - target.1).abs() < 0.01,
        "y_k = {}",
        end[idx::Y_K]
    );
    let step = run(&StateVector::zeros(), target, 0.0, 15.0);
    let (tilt_ramp, tilt_step) = (peak_tilt_deg(&ramped), peak_tilt_deg(&step));
    // Pham Fig. 10: the step tilts the body considerably more than the ramp.
    assert!(
        tilt_ramp < 0.5 * tilt_step,
        "peak tilt ramp {tilt_ramp} deg, step {tilt_step} deg"
    );
    assert!((step.last()[idx::Y_K] - target.1).abs() < 0.01);
}
