//! The low-level speed loops in the full chain of Fig. 12: the balance LQR at 8 ms gives virtual
//! accelerations, integrated to virtual speeds, mapped with J^-1 to wheel speed references; three
//! speed loops at 1 ms turn them into wheel accelerations for the plant. Shows why the measured
//! speed must not be fed back hard in the identified model (docs/CONTROL.md, "Speed loops").

use ballbot_model::control::double_loop::DoubleLoop;
use ballbot_model::control::lqr::c2d;
use ballbot_model::control::pd::PdController;
use ballbot_model::control::speed_loop::SpeedLoop;
use ballbot_model::control::state_feedback::{StateFeedback, PAPER_K};
use ballbot_model::control::two_loop::TwoLoop;
use ballbot_model::control::Plane;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::{wheel_jacobian_inv, wheel_speeds};
use ballbot_model::model::linear::{eigenvalues, vertical_plane};
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector};
use ballbot_model::sim::{simulate_sampled, SampledConfig, Trajectory};
use nalgebra::{DMatrix, Vector3};

const TS_FAST: f64 = 0.001;
const RATIO: u64 = 8; // 125 Hz balance controller over the 1 kHz speed loops

/// The model's kinematic wheel acceleration per unit of commanded virtual acceleration:
/// c^T M^-1 Q G_x with c = [1/r_w, -r_k/r_w] on [y'', theta''].
#[test]
fn commanded_acceleration_moves_the_model_wheel_about_19_5_times_faster() {
    let p = Params::default();
    let (_, b) = vertical_plane(&p, p.g_x);
    let gain = (b[3] - p.r_k * b[1]) / p.r_w;
    assert!((gain - 19.5).abs() < 0.1, "c^T B = {gain}");
}

/// Spectral radius of one plane's closed loop over one 8 ms period (lifted): plant ZOH-discretized
/// at 1 ms, speed loop at 1 ms, LQR + speed integrator at 8 ms. State [x(4), s, r]: x the plane,
/// s the profile speed, r the integrated speed reference (virtual wheel units; the loops are linear
/// and identical per wheel, so they commute with J^-1).
fn lifted_radius(k_meas: f64, k: [f64; 4]) -> f64 {
    let p = Params::default();
    let (a, b) = vertical_plane(&p, p.g_x);
    let (ad, bd) = c2d(
        &DMatrix::from_fn(4, 4, |i, j| a[(i, j)]),
        &DMatrix::from_fn(4, 1, |i, _| b[i]),
        TS_FAST,
    );
    let sl = SpeedLoop::default();
    let alpha = -(-TS_FAST / sl.tau).exp_m1() / TS_FAST;
    // measured virtual wheel speed (v - r_k omega)/r_w
    let c = [0.0, -p.r_k / p.r_w, 0.0, 1.0 / p.r_w];
    let mut acc = [0.0; 6];
    for i in 0..4 {
        acc[i] = -k_meas * c[i];
    }
    acc[4] = -alpha + k_meas;
    acc[5] = alpha;
    let mut step = DMatrix::<f64>::zeros(6, 6);
    for i in 0..4 {
        for j in 0..4 {
            step[(i, j)] = ad[(i, j)];
        }
        for (j, aj) in acc.iter().enumerate() {
            step[(i, j)] += bd[(i, 0)] * aj;
        }
    }
    step[(4, 4)] = 1.0 - TS_FAST * alpha;
    step[(4, 5)] = TS_FAST * alpha;
    step[(5, 5)] = 1.0;
    let mut sample = DMatrix::<f64>::identity(6, 6);
    for j in 0..4 {
        sample[(5, j)] -= RATIO as f64 * TS_FAST * k[j];
    }
    let mut lifted = sample;
    for _ in 0..RATIO {
        lifted = &step * lifted;
    }
    eigenvalues(&lifted)
        .iter()
        .map(|e| e.norm())
        .fold(0.0, f64::max)
}

#[test]
fn measured_speed_feedback_destabilizes_the_balance_loop() {
    // k_meas = 0 leaves one eigenvalue at exactly 1: a common offset of s and r, which nothing
    // observes; every other mode decays.
    assert!(lifted_radius(0.0, PAPER_K) <= 1.0 + 1e-9);
    assert!(lifted_radius(0.1, PAPER_K) <= 1.0 + 1e-9);
    for k in [1.0, 5.0, 50.0] {
        let rho = lifted_radius(k, PAPER_K);
        assert!(rho > 1.001, "k_meas = {k}: rho = {rho}");
    }
    // Bisect the stability bound.
    let (mut lo, mut hi) = (0.1, 1.0);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if lifted_radius(mid, PAPER_K) > 1.0 + 1e-9 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // The default (0) is far from the bound (about 0.23 1/s, documented in docs/CONTROL.md).
    assert!(lo > 0.15 && lo < 0.35, "stability bound k_meas = {lo}");
    assert_eq!(SpeedLoop::default().k_meas, 0.0);
}

/// The whole chain from `x0` with correction gain `k_meas` and the balance law `law` (state ->
/// virtual accelerations, called every 8 ms).
fn chain(
    k_meas: f64,
    x0: &StateVector,
    seconds: f64,
    mut law: impl FnMut(&StateVector) -> Vector3<f64>,
) -> Trajectory<10, Vector3<f64>> {
    let p = Params::default();
    let plant = Plant::new(&p);
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let mut loops = [0; 3].map(|_| SpeedLoop::new(TS_FAST, 0.005, 2000.0, 100.0, k_meas).unwrap());
    let mut v_ref = Vector3::zeros(); // integrated virtual speeds (Fig. 12)
    simulate_sampled(
        |_, x, psi_ddot: &Vector3<f64>| {
            plant.derivatives(x, &Inputs::wheel_accelerations(*psi_ddot))
        },
        |k, _, x| {
            if k % RATIO == 0 {
                v_ref += law(x) * (RATIO as f64 * TS_FAST);
            }
            let refs = jinv * v_ref;
            let meas = wheel_speeds(&p, x);
            Vector3::from_fn(|i, _| loops[i].update(refs[i], meas[i]))
        },
        x0,
        &SampledConfig::for_duration(TS_FAST, seconds, 1),
    )
    .expect("simulation runs")
}

fn yz(x: &StateVector) -> [f64; 4] {
    [x[idx::THETA_X], x[idx::OMEGA_X], x[idx::Y_K], x[idx::V_Y]]
}

fn xz(x: &StateVector) -> [f64; 4] {
    [x[idx::THETA_Y], x[idx::OMEGA_Y], x[idx::X_K], x[idx::V_X]]
}

fn tilted() -> StateVector {
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = 2f64.to_radians();
    x0[idx::THETA_Y] = 2f64.to_radians();
    x0
}

fn lqr_chain(k_meas: f64, seconds: f64) -> Trajectory<10, Vector3<f64>> {
    let lqr = StateFeedback::default();
    chain(k_meas, &tilted(), seconds, |x| {
        Vector3::new(
            lqr.update(&yz(x), &[0.0; 4]),
            lqr.update(&xz(x), &[0.0; 4]),
            0.0,
        )
    })
}

#[test]
fn the_chain_balances_with_the_default_speed_loops() {
    let tr = lqr_chain(0.0, 6.0);
    for i in [idx::THETA_X, idx::THETA_Y] {
        let late = tr.max_abs_after(i, 3.0).to_degrees();
        assert!(late < 0.05, "tilt {i}: {late} deg after 3 s");
    }
    for i in [idx::X_K, idx::Y_K] {
        assert!(tr.last()[i].abs() < 0.01, "ball {i} at {}", tr.last()[i]);
    }
}

#[test]
fn a_tight_measured_speed_loop_makes_it_fall() {
    let tr = lqr_chain(5.0, 8.0);
    let peak = tr.max_abs_after(idx::THETA_X, 0.0).to_degrees();
    assert!(peak > 20.0, "peak tilt {peak} deg");
}

#[test]
fn pd_and_double_loop_also_balance_through_the_speed_loops() {
    let (mut px, mut py) = (PdController::default(), PdController::default());
    let tr = chain(0.0, &tilted(), 5.0, |x| {
        Vector3::new(
            px.update(0.0, x[idx::THETA_X]),
            py.update(0.0, x[idx::THETA_Y]),
            0.0,
        )
    });
    assert!(tr.max_abs_after(idx::THETA_X, 3.0).to_degrees() < 0.05);

    let p = Params::default();
    let mut dy = DoubleLoop::for_params(&p, Plane::Yz, 0.008).unwrap();
    let mut dx = DoubleLoop::for_params(&p, Plane::Xz, 0.008).unwrap();
    let tr = chain(0.0, &tilted(), 6.0, |x| {
        Vector3::new(dy.update(0.0, &yz(x)), dx.update(0.0, &xz(x)), 0.0)
    });
    assert!(tr.max_abs_after(idx::THETA_Y, 3.0).to_degrees() < 0.05);
    assert!(tr.last()[idx::X_K].abs() < 0.01);
}

#[test]
fn two_loop_transfer_through_the_speed_loops() {
    let (mut ty, mut tx) = (TwoLoop::default(), TwoLoop::default());
    let tr = chain(0.0, &StateVector::zeros(), 5.0, |x| {
        Vector3::new(ty.update(0.5, &yz(x)), tx.update(0.0, &xz(x)), 0.0)
    });
    let y5 = tr.last()[idx::Y_K];
    assert!((y5 - 0.5).abs() < 0.02, "y(5 s) = {y5}");
}
