//! The plain LQR of eq. 27 on the nonlinear plant: balance from 2 deg (Fig. 23), the paper's gain
//! and a gain designed for a changed parameter set.

use ballbot_model::control::state_feedback::{design, paper_q, StateFeedback, PAPER_K, PAPER_R};
use ballbot_model::control::Plane;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::Vector3;

fn run(
    p: &Params,
    c: &StateFeedback,
    x_ref: [f64; 4],
    x0: &StateVector,
    seconds: f64,
) -> Trajectory<10, Vector3<f64>> {
    let plant = Plant::new(p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    simulate_sampled(
        |_, x, a_v: &Vector3<f64>| plant.derivatives(x, &Inputs::wheel_accelerations(jinv * a_v)),
        |_, _, x| {
            let yz = [x[idx::THETA_X], x[idx::OMEGA_X], x[idx::Y_K], x[idx::V_Y]];
            let xz = [x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::X_K], x[idx::V_X]];
            Vector3::new(c.update(&yz, &x_ref), c.update(&xz, &[0.0; 4]), 0.0)
        },
        x0,
        &SampledConfig::for_duration(0.008, seconds, 8),
    )
    .expect("simulation runs")
}

fn tilted(deg: f64) -> StateVector {
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = deg.to_radians();
    x0[idx::THETA_Y] = -deg.to_radians();
    x0
}

#[test]
fn paper_lqr_balances_from_two_degrees() {
    let tr = run(
        &Params::default(),
        &StateFeedback::default(),
        [0.0; 4],
        &tilted(2.0),
        6.0,
    );
    for i in [idx::THETA_X, idx::THETA_Y] {
        assert!(tr.max_abs_after(i, 3.0).to_degrees() < 0.05);
    }
    for i in [idx::X_K, idx::Y_K] {
        assert!(tr.last()[i].abs() < 0.01);
    }
}

#[test]
fn lqr_transfer_reaches_the_target_in_our_model() {
    // Fig. 24 reports 0.15 m short of 0.5 m; in the stated model the position is a pure integrator
    // under u = -K(x - x_ref), so the steady state has no error (see docs/CONTROL.md).
    let tr = run(
        &Params::default(),
        &StateFeedback::default(),
        [0.0, 0.0, 0.5, 0.0],
        &StateVector::zeros(),
        15.0,
    );
    assert!(
        (tr.last()[idx::Y_K] - 0.5).abs() < 0.005,
        "{}",
        tr.last()[idx::Y_K]
    );
    // The non-minimum-phase undershoot of Fig. 24c: the ball first rolls backward.
    let y_min = tr.x.iter().map(|x| x[idx::Y_K]).fold(f64::MAX, f64::min);
    assert!(y_min < -0.005, "undershoot {y_min}");
}

#[test]
fn designed_gain_balances_a_heavier_robot() {
    // Section VI-C: 0.5 kg on top. Redesign with the paper's weights and check it balances.
    let p = Params {
        m_b: 2.66,
        l: 0.24,
        ..Params::default()
    };
    let k = design(&p, Plane::Yz, &paper_q(), PAPER_R).unwrap();
    let tr = run(
        &p,
        &StateFeedback::new(k).unwrap(),
        [0.0; 4],
        &tilted(2.0),
        6.0,
    );
    assert!(tr.max_abs_after(idx::THETA_X, 3.0).to_degrees() < 0.05);
    assert!(
        k[0] < PAPER_K[0],
        "a heavier, taller body needs more tilt gain: {k:?}"
    );
}
