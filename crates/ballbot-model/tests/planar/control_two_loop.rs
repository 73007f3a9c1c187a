//! The two-loop position controller of Fig. 25/27 on the nonlinear plant: RK4 at
//! 1 ms, controller at 8 ms with zero-order hold, exact states measured.

use ballbot_model::control::two_loop::{TwoLoop, PAPER_K_INNER};
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

/// A run of the yz-plane with a position reference stepping from 0 to `y_ref` at `t_step` (the
/// xz-plane held at 0); also returns the largest tilt reference the outer loop asked for.
fn run(
    mut c: TwoLoop,
    y_ref: f64,
    t_step: f64,
    seconds: f64,
) -> (Trajectory<10, Vector3<f64>>, f64) {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let mut cx = c.clone();
    let mut peak_ref: f64 = 0.0;
    let cfg = SampledConfig::for_duration(0.008, seconds, 8);
    let tr = simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, t, x| {
            let r = if t >= t_step - 1e-12 { y_ref } else { 0.0 };
            let yz = [x[idx::THETA_X], x[idx::OMEGA_X], x[idx::Y_K], x[idx::V_Y]];
            let xz = [x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::X_K], x[idx::V_X]];
            let a_x = c.update(r, &yz);
            peak_ref = peak_ref.max(c.tilt_ref().abs());
            Vector3::new(a_x, cx.update(0.0, &xz), 0.0)
        },
        &StateVector::zeros(),
        &cfg,
    )
    .expect("simulation runs");
    (tr, peak_ref)
}

#[test]
fn filtered_step_reaches_half_a_metre_by_five_seconds() {
    let (tr, peak_ref) = run(TwoLoop::default(), 0.5, 0.0, 8.0);
    let y5 = tr.at(5.0)[idx::Y_K];
    assert!((y5 - 0.5).abs() < 0.02, "y(5 s) = {y5}");
    // It moved forward to the target (not backward, not past it by much) and stays there.
    assert!((tr.last()[idx::Y_K] - 0.5).abs() < 0.005);
    let y_max = tr.x.iter().map(|x| x[idx::Y_K]).fold(f64::MIN, f64::max);
    assert!(y_max < 0.52, "overshoot to {y_max}");
    // The low-pass keeps the tilt reference inside the saturation (its purpose in Fig. 27/28).
    assert!(
        peak_ref < 6f64.to_radians() * 0.9,
        "tilt reference peaked at {} deg",
        peak_ref.to_degrees()
    );
    assert!(tr.max_abs_after(idx::THETA_X, 6.0).to_degrees() < 0.1);
    // The other plane stays put.
    assert!(tr.max_abs_after(idx::X_K, 0.0) < 1e-9);
}

#[test]
fn unfiltered_step_saturates_the_tilt_reference_and_still_arrives() {
    let c = TwoLoop::new(PAPER_K_INNER, 0.159, 0.0628, 6f64.to_radians(), 0.0, 0.008).unwrap();
    // The step comes while the robot balances at rest (a reference present from the first sample
    // is taken as the starting reference, without a rate).
    let (tr, peak_ref) = run(c, 0.5, 0.5, 8.5);
    assert!(
        (peak_ref - 6f64.to_radians()).abs() < 1e-12,
        "Fig. 26a saturates at 6 deg"
    );
    let y5 = tr.at(5.5)[idx::Y_K];
    assert!((y5 - 0.5).abs() < 0.02, "y(5 s after the step) = {y5}");
}

#[test]
fn negative_step_moves_backward() {
    let (tr, _) = run(TwoLoop::default(), -0.3, 0.0, 8.0);
    assert!(
        (tr.last()[idx::Y_K] + 0.3).abs() < 0.005,
        "{}",
        tr.last()[idx::Y_K]
    );
}
