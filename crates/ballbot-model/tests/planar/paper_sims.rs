//! The simulations of Abdelrahim et al. section V (Figs. 23, 24, 26-30) and the PD balancing of
//! section IV-A, run on the Rust model alone with inline controllers sampled at 125 Hz (zero-order
//! hold, 1 ms RK4 substeps). Controllers output virtual wheel accelerations psi_ddot_v, which are
//! mapped to omni-wheel accelerations with J^-1 (the plant maps them back with J).

use ballbot_model::control::lqr::lqr;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::linear::{heading_plane, vertical_plane};
use ballbot_model::model::{idx, Inputs, Params, Plant, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::{DMatrix, Matrix3, Vector3};

const TS: f64 = 0.008;
const DEG: f64 = std::f64::consts::PI / 180.0;

fn paper_q() -> DMatrix<f64> {
    let mut q = DMatrix::from_element(4, 4, 1.0);
    q.set_diagonal(&nalgebra::DVector::from_row_slice(&[6.5, 1.0, 1.2, 1.0]));
    q
}

/// LQR gain of eq. 29-30 from our linearization (R = 0.1, the paper's Q).
fn balance_gain(p: &Params) -> [f64; 4] {
    let (a, b) = vertical_plane(p, p.g_x);
    let k = lqr(
        &DMatrix::from_column_slice(4, 4, a.as_slice()),
        &DMatrix::from_column_slice(4, 1, b.as_slice()),
        &paper_q(),
        &DMatrix::from_element(1, 1, 0.1),
    )
    .unwrap();
    [k[0], k[1], k[2], k[3]]
}

/// Heading gain from Q = diag(2, 1), R = 1.2 on our heading plane.
fn heading_gain(p: &Params) -> [f64; 2] {
    let (a, b) = heading_plane(p);
    let k = lqr(
        &DMatrix::from_column_slice(2, 2, a.as_slice()),
        &DMatrix::from_column_slice(2, 1, b.as_slice()),
        &DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[2.0, 1.0])),
        &DMatrix::from_element(1, 1, 1.2),
    )
    .unwrap();
    [k[0], k[1]]
}

/// One plane's state in the paper's order [theta, omega, pos, vel].
fn plane(x: &StateVector, offset: usize) -> [f64; 4] {
    [x[offset], x[offset + 1], x[offset + 2], x[offset + 3]]
}

/// u = -K (x - x_ref).
fn feedback(k: &[f64; 4], x: [f64; 4], x_ref: [f64; 4]) -> f64 {
    -(0..4).map(|i| k[i] * (x[i] - x_ref[i])).sum::<f64>()
}

fn run(
    p: &Params,
    x0: &StateVector,
    seconds: f64,
    mut virtual_law: impl FnMut(u64, f64, &StateVector) -> Vector3<f64>,
) -> Trajectory<10, Inputs> {
    let plant = Plant::new(p);
    let jinv: Matrix3<f64> = wheel_jacobian_inv(p.alpha, p.beta);
    simulate_sampled(
        |_, x, u: &Inputs| plant.derivatives(x, u),
        |k, t, x| Inputs::wheel_accelerations(jinv * virtual_law(k, t, x)),
        x0,
        &SampledConfig::for_duration(TS, seconds, 8),
    )
    .unwrap()
}

fn tilted(deg_x: f64, deg_y: f64) -> StateVector {
    let mut x = StateVector::zeros();
    x[idx::THETA_X] = deg_x * DEG;
    x[idx::THETA_Y] = deg_y * DEG;
    x
}

#[test]
fn fig23_lqr_balances_from_2_deg_and_keeps_station() {
    let p = Params::default();
    let k = balance_gain(&p);
    let tr = run(&p, &tilted(2.0, -2.0), 6.0, |_, _, x| {
        Vector3::new(
            feedback(&k, plane(x, idx::YZ), [0.0; 4]),
            feedback(&k, plane(x, idx::XZ), [0.0; 4]),
            0.0,
        )
    });
    for (th, pos) in [(idx::THETA_X, idx::Y_K), (idx::THETA_Y, idx::X_K)] {
        let tilt = tr.max_abs_after(th, 3.0);
        assert!(tilt < 0.05 * DEG, "tilt after 3 s: {} deg", tilt / DEG);
        let drift = tr.max_abs_after(pos, 3.0);
        assert!(drift < 0.01, "ball {drift} m from the start after 3 s");
    }
    // the ball first moves under the falling body (towards +y for +theta_x) and comes back
    let peak = tr.x.iter().map(|x| x[idx::Y_K]).fold(0.0, f64::max);
    assert!(peak > 0.005, "peak excursion {peak}");
}

#[test]
fn fig24_plain_lqr_transfer_has_no_steady_state_error_in_this_model() {
    // The paper reports a 0.15 m steady-state error; with x_ref = [0, 0, 0.5, 0] and a pure
    // integrator in position the linear and nonlinear models settle at the reference (see
    // docs/MODEL.md). What the model does reproduce is the non-minimum-phase undershoot.
    let p = Params::default();
    let k = balance_gain(&p);
    let tr = run(&p, &StateVector::zeros(), 12.0, |_, _, x| {
        Vector3::new(
            feedback(&k, plane(x, idx::YZ), [0.0, 0.0, 0.5, 0.0]),
            0.0,
            0.0,
        )
    });
    let undershoot = tr.x.iter().map(|x| x[idx::Y_K]).fold(0.0, f64::min);
    assert!(undershoot < -0.01, "undershoot {undershoot}");
    let y_end = tr.last()[idx::Y_K];
    assert!((y_end - 0.5).abs() < 0.01, "y(12 s) = {y_end}");
    assert!(tr.max_abs_after(idx::THETA_X, 10.0) < 0.1 * DEG);
}

/// Fig. 25/27 two-loop law: outer PD on the (optionally low-passed) position reference gives a
/// saturated tilt reference, inner K = [-18.07 -2.5 0 0] tracks it.
struct TwoLoop {
    kp: f64,
    kd: f64,
    limit: f64,
    /// Time constant of the reference low-pass [s]; 0 = none (Fig. 26).
    tau_ref: f64,
    y_f: f64,
    /// Previous error; the robot starts at rest on its zero reference.
    e_prev: f64,
}

impl TwoLoop {
    fn new(tau_ref: f64) -> Self {
        TwoLoop {
            kp: 0.159,
            kd: 0.0628,
            limit: 6.0 * DEG,
            tau_ref,
            y_f: 0.0,
            e_prev: 0.0,
        }
    }

    fn update(&mut self, y_target: f64, x: [f64; 4]) -> (f64, f64) {
        // exact discretization of the first-order low-pass
        self.y_f = if self.tau_ref > 0.0 {
            let a = (-TS / self.tau_ref).exp();
            a * self.y_f + (1.0 - a) * y_target
        } else {
            y_target
        };
        let e = self.y_f - x[2];
        let de = (e - self.e_prev) / TS;
        self.e_prev = e;
        let theta_ref = (self.kp * e + self.kd * de).clamp(-self.limit, self.limit);
        let inner = [-18.07, -2.5, 0.0, 0.0];
        (feedback(&inner, x, [theta_ref, 0.0, 0.0, 0.0]), theta_ref)
    }
}

#[test]
fn fig28_two_loop_with_reference_low_pass_reaches_0_5_m() {
    let p = Params::default();
    // The paper gives no filter constant; 0.5 s keeps the tilt reference below the 6 deg limit.
    let mut c = TwoLoop::new(0.5);
    let mut max_ref = 0.0f64;
    let tr = run(&p, &StateVector::zeros(), 8.0, |_, _, x| {
        let (u, th_ref) = c.update(0.5, plane(x, idx::YZ));
        max_ref = max_ref.max(th_ref.abs());
        Vector3::new(u, 0.0, 0.0)
    });
    let late_error =
        tr.t.iter()
            .zip(&tr.x)
            .filter(|(t, _)| **t >= 5.0)
            .map(|(_, x)| (x[idx::Y_K] - 0.5).abs())
            .fold(0.0, f64::max);
    assert!(late_error < 0.02, "|y - 0.5| after 5 s up to {late_error}");
    let y_end = tr.last()[idx::Y_K];
    assert!((y_end - 0.5).abs() < 0.005, "y(8 s) = {y_end}");
    assert!(
        max_ref < 6.0 * DEG,
        "the low-pass keeps the tilt reference unsaturated"
    );
    let tilt = tr.max_abs_after(idx::THETA_X, 0.0);
    assert!(tilt < 7.0 * DEG, "peak tilt {} deg", tilt / DEG);
}

#[test]
fn fig26_two_loop_without_low_pass_saturates_and_still_arrives() {
    let p = Params::default();
    let mut c = TwoLoop::new(0.0);
    let mut saturated = false;
    let tr = run(&p, &StateVector::zeros(), 10.0, |_, _, x| {
        let (u, th_ref) = c.update(0.5, plane(x, idx::YZ));
        saturated |= th_ref.abs() >= 6.0 * DEG - 1e-12;
        Vector3::new(u, 0.0, 0.0)
    });
    assert!(
        saturated,
        "the derivative kick of the step saturates the tilt reference"
    );
    let y_end = tr.last()[idx::Y_K];
    assert!((y_end - 0.5).abs() < 0.01, "y(10 s) = {y_end}");
}

#[test]
fn fig29_heading_returns_from_30_deg() {
    let p = Params::default();
    let k = heading_gain(&p);
    assert!(
        (k[0] - 1.2910).abs() < 5e-5 && (k[1] - 1.4318).abs() < 5e-5,
        "{k:?}"
    );
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_Z] = 30.0 * DEG;
    let kb = balance_gain(&p);
    let tr = run(&p, &x0, 6.0, |_, _, x| {
        let uz = -(k[0] * x[idx::THETA_Z] + k[1] * x[idx::OMEGA_Z]);
        Vector3::new(
            feedback(&kb, plane(x, idx::YZ), [0.0; 4]),
            feedback(&kb, plane(x, idx::XZ), [0.0; 4]),
            uz,
        )
    });
    let late = tr.max_abs_after(idx::THETA_Z, 5.0);
    assert!(late < 0.5 * DEG, "heading after 5 s: {} deg", late / DEG);
    // heading commands do not disturb the vertical planes (up to the round-off of J J^-1)
    assert!(tr.max_abs_after(idx::THETA_X, 0.0) < 1e-12);
    assert!(tr.max_abs_after(idx::X_K, 0.0) < 1e-12);
}

#[test]
fn fig30_heading_tracks_a_25_deg_step_without_steady_state_error() {
    let p = Params::default();
    let k = heading_gain(&p);
    let target = 25.0 * DEG;
    let kb = balance_gain(&p);
    let tr = run(&p, &StateVector::zeros(), 10.0, |_, _, x| {
        let uz = -(k[0] * (x[idx::THETA_Z] - target) + k[1] * x[idx::OMEGA_Z]);
        Vector3::new(
            feedback(&kb, plane(x, idx::YZ), [0.0; 4]),
            feedback(&kb, plane(x, idx::XZ), [0.0; 4]),
            uz,
        )
    });
    let peak = tr.x.iter().map(|x| x[idx::THETA_Z]).fold(0.0, f64::max);
    assert!(
        peak > target,
        "slight overshoot expected, peak {}",
        peak / DEG
    );
    assert!(peak < target * 1.1, "overshoot {} deg", peak / DEG);
    let err = (tr.last()[idx::THETA_Z] - target).abs();
    assert!(err < 0.01 * DEG, "steady-state error {} deg", err / DEG);
}

/// Eq. 14-15: backward-Euler PD with filtered derivative, e = theta (reference 0), output the
/// virtual wheel acceleration (positive theta needs positive psi_ddot, as K[0] < 0 shows).
struct Pd {
    b0: f64,
    b1: f64,
    a0: f64,
    u_prev: f64,
    e_prev: f64,
}

impl Pd {
    fn new(kp: f64, kd: f64, n: f64, ts: f64) -> Self {
        Pd {
            b0: kp * (1.0 + n * ts) + n * kd,
            b1: -(kp + n * kd),
            a0: 1.0 + n * ts,
            u_prev: 0.0,
            e_prev: 0.0,
        }
    }

    fn update(&mut self, e: f64) -> f64 {
        let u = self.u_prev / self.a0 + self.b0 / self.a0 * e + self.b1 / self.a0 * self.e_prev;
        self.u_prev = u;
        self.e_prev = e;
        u
    }
}

#[test]
fn eq14_pd_balances_from_2_deg() {
    let p = Params::default();
    let mut pd_x = Pd::new(23.0, 4.0, 300.0, TS);
    let mut pd_y = Pd::new(23.0, 4.0, 300.0, TS);
    let tr = run(&p, &tilted(2.0, 1.0), 10.0, |_, _, x| {
        Vector3::new(
            pd_x.update(x[idx::THETA_X]),
            pd_y.update(x[idx::THETA_Y]),
            0.0,
        )
    });
    // balanced: the tilt decays and stays small, the ball only rolls a bounded distance
    assert!(tr.max_abs_after(idx::THETA_X, 0.0) <= 2.0 * DEG + 1e-12);
    assert!(tr.max_abs_after(idx::THETA_X, 3.0) < 0.05 * DEG);
    assert!(tr.max_abs_after(idx::THETA_Y, 3.0) < 0.05 * DEG);
    assert!(
        tr.max_abs_after(idx::V_Y, 8.0) < 0.01,
        "ball coasts to rest"
    );
}
