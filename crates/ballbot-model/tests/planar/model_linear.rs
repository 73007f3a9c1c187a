//! Linearization against eq. 25 and section V-A of Abdelrahim et al., and the analytic Jacobians
//! against finite differences.

use ballbot_model::model::linear::{
    ctrb_rank, eigenvalues, heading_plane, linearize, obsv_rank, vertical_plane,
};
use ballbot_model::model::{derivatives, idx, jacobians, Inputs, Params, StateVector, N_INPUTS};
use nalgebra::{DMatrix, SVector, Vector3};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Eq. 25 as printed.
fn paper_ab() -> ([[f64; 4]; 4], [f64; 4]) {
    (
        [
            [0.0, 1.0, 0.0, 0.0],
            [14.1, 0.0, 0.0, -2.54],
            [0.0, 0.0, 0.0, 1.0],
            [1.55, 0.0, 0.0, -0.32],
        ],
        [0.0, -2.66, 0.0, 0.67],
    )
}

#[test]
fn eq25_within_6_percent_of_every_nonzero_entry_and_zeros_exact() {
    let p = Params::default();
    let (pa, pb) = paper_ab();
    for g in [p.g_x, p.g_y] {
        let (a, b) = vertical_plane(&p, g);
        for i in 0..4 {
            for j in 0..4 {
                if pa[i][j] == 0.0 {
                    assert_eq!(a[(i, j)], 0.0, "A[{i},{j}]");
                } else {
                    assert!(
                        rel(a[(i, j)], pa[i][j]) < 0.06,
                        "A[{i},{j}] = {} vs paper {}",
                        a[(i, j)],
                        pa[i][j]
                    );
                }
            }
            if pb[i] == 0.0 {
                assert_eq!(b[i], 0.0);
            } else {
                assert!(rel(b[i], pb[i]) < 0.06, "B[{i}] = {} vs {}", b[i], pb[i]);
            }
        }
    }
}

#[test]
fn open_loop_eigenvalues_within_1_5_percent() {
    let p = Params::default();
    let (a, _) = vertical_plane(&p, p.g_x);
    let mut ev: Vec<f64> = eigenvalues(&DMatrix::from_column_slice(4, 4, a.as_slice()))
        .iter()
        .map(|e| {
            assert!(e.im.abs() < 1e-12, "complex eigenvalue {e}");
            e.re
        })
        .collect();
    ev.sort_by(f64::total_cmp);
    // paper, sorted: -3.8981, -0.0390, 0, 3.6197
    assert!(rel(ev[0], -3.8981) < 0.015, "{ev:?}");
    assert!(rel(ev[1], -0.0390) < 0.015, "{ev:?}");
    assert!(ev[2].abs() < 1e-12, "{ev:?}");
    assert!(rel(ev[3], 3.6197) < 0.015, "{ev:?}");
}

#[test]
fn controllable_and_observable_with_full_state_output() {
    let p = Params::default();
    let (a, b) = vertical_plane(&p, p.g_x);
    let a = DMatrix::from_column_slice(4, 4, a.as_slice());
    let b = DMatrix::from_column_slice(4, 1, b.as_slice());
    assert_eq!(ctrb_rank(&a, &b), 4);
    assert_eq!(obsv_rank(&a, &DMatrix::identity(4, 4)), 4);
    // Measuring the tilt alone cannot see the position (the zero eigenvalue is the position).
    let c_tilt = DMatrix::from_row_slice(1, 4, &[1.0, 0.0, 0.0, 0.0]);
    assert!(obsv_rank(&a, &c_tilt) < 4);
    let (ah, bh) = heading_plane(&p);
    assert!(rel(bh[1], 2.122) < 1e-12);
    let ah = DMatrix::from_column_slice(2, 2, ah.as_slice());
    let bh = DMatrix::from_column_slice(2, 1, bh.as_slice());
    assert_eq!(ctrb_rank(&ah, &bh), 2);
    assert_eq!(ctrb_rank(&ah, &DMatrix::zeros(2, 1)), 0);
}

#[test]
fn planar_model_is_the_block_of_the_full_jacobian() {
    let p = Params::default();
    let (a, b) = linearize(&p, &StateVector::zeros(), &Inputs::default());
    let (ap, bp) = vertical_plane(&p, p.g_x);
    let j = ballbot_model::model::kinematics::wheel_jacobian(p.alpha, p.beta);
    for i in 0..4 {
        for k in 0..4 {
            assert!((a[(idx::YZ + i, idx::YZ + k)] - ap[(i, k)]).abs() < 1e-12);
            assert!((a[(idx::XZ + i, idx::XZ + k)] - ap[(i, k)]).abs() < 1e-12);
        }
        // wheel accelerations act through J: B_full * J^-1 e_x = B_plane
        let jinv = j.try_inverse().unwrap();
        let bx = b.fixed_view::<10, 3>(0, 0) * jinv.column(0);
        assert!((bx[idx::YZ + i] - bp[i]).abs() < 1e-12);
        assert!(bx[idx::XZ + i].abs() < 1e-12);
    }
}

fn fd_jacobians(p: &Params, x: &StateVector, u: &Inputs) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(10, 10);
    let mut b = DMatrix::zeros(10, N_INPUTS);
    for k in 0..10 {
        let h = 1e-6 * (1.0 + x[k].abs());
        let mut xp = *x;
        let mut xm = *x;
        xp[k] += h;
        xm[k] -= h;
        let d = (derivatives(p, &xp, u) - derivatives(p, &xm, u)) / (2.0 * h);
        a.set_column(k, &d);
    }
    let uv = u.to_vector();
    for k in 0..N_INPUTS {
        let h = 1e-6 * (1.0 + uv[k].abs());
        let mut up: SVector<f64, N_INPUTS> = uv;
        let mut um = uv;
        up[k] += h;
        um[k] -= h;
        let d = (derivatives(p, x, &Inputs::from_vector(&up))
            - derivatives(p, x, &Inputs::from_vector(&um)))
            / (2.0 * h);
        b.set_column(k, &d);
    }
    (a, b)
}

#[test]
fn analytic_jacobians_match_central_differences_away_from_equilibrium() {
    // Every term switched on: Coulomb and body friction, torques, forces, tilt and rates.
    let p = Params {
        b_r: 0.05,
        d_k: 0.4,
        d_r: 0.02,
        coulomb_speed: 0.2,
        ..Params::default()
    };
    let x = StateVector::from([0.3, -0.7, 0.2, 0.15, -0.25, 0.9, -0.1, -0.12, 0.5, 0.3]);
    let u = Inputs {
        psi_ddot: Vector3::new(1.5, -2.0, 0.7),
        tau: Vector3::new(0.3, -0.2, 0.1),
        f_x: 2.0,
        f_y: -1.5,
        t_z: 0.05,
    };
    let (a, b) = jacobians(&p, &x, &u);
    let (fa, fb) = fd_jacobians(&p, &x, &u);
    for i in 0..10 {
        for k in 0..10 {
            let tol = 1e-6 * (1.0 + fa[(i, k)].abs());
            assert!(
                (a[(i, k)] - fa[(i, k)]).abs() < tol,
                "A[{i},{k}] = {} vs fd {}",
                a[(i, k)],
                fa[(i, k)]
            );
        }
        for k in 0..N_INPUTS {
            let tol = 1e-6 * (1.0 + fb[(i, k)].abs());
            assert!(
                (b[(i, k)] - fb[(i, k)]).abs() < tol,
                "B[{i},{k}] = {} vs fd {}",
                b[(i, k)],
                fb[(i, k)]
            );
        }
    }
}

#[test]
fn taylor_remainder_of_the_linear_model_shrinks_like_theta0_squared() {
    // f(x0) - A x0 is O(|x0|^3) because the model is odd; relative to |x0| that is O(theta0^2).
    let p = Params::default();
    let (a, _) = linearize(&p, &StateVector::zeros(), &Inputs::default());
    let shape = StateVector::from([1.0, 0.8, 0.3, -0.5, -1.0, 0.4, 0.2, 0.6, 0.7, -0.3]);
    let err = |th0: f64| {
        let x = shape * th0;
        (derivatives(&p, &x, &Inputs::default()) - a * x).norm() / th0
    };
    let mut prev = err(0.2);
    for k in 1..5 {
        let th0 = 0.2 / 2f64.powi(k);
        let e = err(th0);
        let ratio = prev / e;
        assert!((ratio - 4.0).abs() < 0.15, "theta0 {th0}: ratio {ratio}");
        prev = e;
    }
}
