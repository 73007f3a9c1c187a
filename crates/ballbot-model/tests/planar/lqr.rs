//! Riccati solvers and LQR design (eq. 29-30) against independent references and the paper.

use ballbot_model::control::lqr::{c2d, care, dare, dlqr, lqr, try_c2d, LqrError};
use ballbot_model::model::linear::vertical_plane;
use ballbot_model::model::Params;
use nalgebra::DMatrix;

fn paper_q() -> DMatrix<f64> {
    let mut q = DMatrix::from_element(4, 4, 1.0);
    q.set_diagonal(&nalgebra::DVector::from_row_slice(&[6.5, 1.0, 1.2, 1.0]));
    q
}

fn paper_ab() -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 1.0, 0.0, 0.0, 14.1, 0.0, 0.0, -2.54, 0.0, 0.0, 0.0, 1.0, 1.55, 0.0, 0.0,
                -0.32,
            ],
        ),
        DMatrix::from_row_slice(4, 1, &[0.0, -2.66, 0.0, 0.67]),
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

const PAPER_K: [f64; 4] = [-18.07, -5.20, -3.53, -2.39];

#[test]
fn heading_gain_matches_paper_and_closed_form() {
    let b = 2.122;
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let bm = DMatrix::from_row_slice(2, 1, &[0.0, b]);
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[2.0, 1.0]));
    let r = DMatrix::from_element(1, 1, 1.2);
    let k = lqr(&a, &bm, &q, &r).unwrap();
    // paper: K = [1.2910 1.4318] (4 digits)
    assert!((k[0] - 1.2910).abs() < 5e-5, "{k}");
    assert!((k[1] - 1.4318).abs() < 5e-5, "{k}");
    // Independent reference: the double integrator's Riccati equation solved by hand,
    // K1 = sqrt(q1/r), K2 = sqrt((q2 + 2 sqrt(q1 r)/b)/r).
    let (q1, q2, rr) = (2.0f64, 1.0f64, 1.2f64);
    let k1 = (q1 / rr).sqrt();
    let k2 = ((q2 + 2.0 * (q1 * rr).sqrt() / b) / rr).sqrt();
    assert!(
        rel(k[0], k1) < 1e-10 && rel(k[1], k2) < 1e-10,
        "{k} vs [{k1} {k2}]"
    );
}

#[test]
fn balance_gain_from_our_model_within_6_percent_of_paper() {
    let p = Params::default();
    let (a, b) = vertical_plane(&p, p.g_x);
    let a = DMatrix::from_column_slice(4, 4, a.as_slice());
    let b = DMatrix::from_column_slice(4, 1, b.as_slice());
    let k = lqr(&a, &b, &paper_q(), &DMatrix::from_element(1, 1, 0.1)).unwrap();
    for i in 0..4 {
        assert!(rel(k[i], PAPER_K[i]) < 0.06, "K = {k} vs paper {PAPER_K:?}");
    }
}

#[test]
fn balance_gain_from_the_printed_matrices_within_3_percent_and_matches_scipy() {
    let (a, b) = paper_ab();
    let r = DMatrix::from_element(1, 1, 0.1);
    let k = lqr(&a, &b, &paper_q(), &r).unwrap();
    for i in 0..4 {
        assert!(rel(k[i], PAPER_K[i]) < 0.03, "K = {k} vs paper {PAPER_K:?}");
    }
    // Reference P: scipy.linalg.solve_continuous_are(A, B, Q, R) with the printed eq. 25 A, B,
    // run once by the author of this test (SciPy in the system python3).
    let p_ref = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.2403309339385755,
            0.844482775039795,
            0.7963180843312556,
            0.6669088475156564,
            0.844482775039795,
            0.26121756216075015,
            0.29797131970588453,
            0.26311395608682786,
            0.7963180843312556,
            0.29797131970588453,
            0.783078499798718,
            0.6659605207520551,
            0.6669088475156564,
            0.26311395608682786,
            0.6659605207520551,
            0.694260370900259,
        ],
    );
    let p = care(&a, &b, &paper_q(), &r).unwrap();
    assert!((&p - &p_ref).amax() < 1e-9 * p_ref.amax(), "{p} vs {p_ref}");
}

fn paper_discrete() -> (DMatrix<f64>, DMatrix<f64>) {
    // Reference: scipy.linalg.expm of [[A, B], [0, 0]] * 0.008 with the printed eq. 25 A, B.
    (
        DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0004508981585307,
                0.008001202582678356,
                0.0,
                -8.121679201686869e-05,
                0.11269107038813865,
                1.0004508981585307,
                0.0,
                -0.020297065186557623,
                4.956142819927026e-05,
                1.3218802255723428e-07,
                1.0,
                0.007989768061296533,
                0.012386004346127683,
                4.956142819927025e-05,
                0.0,
                0.9974429384628078,
            ],
        ),
        DMatrix::from_row_slice(
            4,
            1,
            &[
                -8.527153227848225e-05,
                -0.021337614120575724,
                2.1421012197046836e-05,
                0.005352792980928675,
            ],
        ),
    )
}

#[test]
fn zero_order_hold_matches_scipy_expm() {
    let (a, b) = paper_ab();
    let (ad, bd) = c2d(&a, &b, 0.008);
    let (ad_ref, bd_ref) = paper_discrete();
    assert!((&ad - &ad_ref).amax() < 1e-12, "{ad}");
    assert!((&bd - &bd_ref).amax() < 1e-14, "{bd}");
    assert_eq!(
        try_c2d(&a, &b, -1.0).unwrap_err(),
        LqrError::BadSamplePeriod(-1.0)
    );
    assert!(c2d(&a, &b, f64::NAN).0[(0, 0)].is_nan());
}

#[test]
fn discrete_lqr_matches_scipy_dare() {
    let (ad, bd) = paper_discrete();
    let r = DMatrix::from_element(1, 1, 0.1);
    // Reference: scipy.linalg.solve_discrete_are(Ad, Bd, Q, R) and K = (R + B'PB)^-1 B'PA.
    let k_ref = [
        -17.435348076453632,
        -5.0083742805341345,
        -3.2988480936755815,
        -2.19451895127002,
    ];
    let p_00_ref = 533.4202914947608;
    let p = dare(&ad, &bd, &paper_q(), &r).unwrap();
    assert!(rel(p[(0, 0)], p_00_ref) < 1e-9, "{p}");
    let k = dlqr(&ad, &bd, &paper_q(), &r).unwrap();
    for i in 0..4 {
        assert!(rel(k[i], k_ref[i]) < 1e-9, "{k} vs {k_ref:?}");
    }
}

#[test]
fn discrete_design_tends_to_continuous_for_fast_sampling() {
    // With Q ts and R ts as stage weights, dlqr -> lqr as ts -> 0 (error O(ts)).
    let (a, b) = paper_ab();
    let r = DMatrix::from_element(1, 1, 0.1);
    let kc = lqr(&a, &b, &paper_q(), &r).unwrap();
    let mut prev = f64::INFINITY;
    for ts in [0.01, 0.001, 0.0001] {
        let (ad, bd) = c2d(&a, &b, ts);
        let kd = dlqr(&ad, &bd, &(paper_q() * ts), &(&r * ts)).unwrap();
        let e = (&kd - &kc).amax() / kc.amax();
        assert!(e < prev / 5.0, "ts {ts}: {e}");
        prev = e;
    }
    assert!(prev < 1e-3);
}

#[test]
fn multi_input_and_five_state_designs_are_stabilizing_with_small_residual() {
    // 5 states (Pham-style integral augmentation) and 2 inputs: check the equation itself.
    let a = DMatrix::from_row_slice(
        5,
        5,
        &[
            0.0, 1.0, 0.0, 0.0, 0.0, 14.2, -0.1, 0.0, -2.7, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.6, 0.0,
            0.0, -0.33, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
        ],
    );
    let b = DMatrix::from_row_slice(5, 2, &[0.0, 0.0, -2.7, 0.3, 0.0, 0.0, 0.66, 0.1, 0.0, 0.0]);
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[
        5.0, 1.0, 2.0, 1.0, 0.5,
    ]));
    let r = DMatrix::from_row_slice(2, 2, &[0.2, 0.05, 0.05, 0.3]);
    let p = care(&a, &b, &q, &r).unwrap();
    let g = &b * r.clone().try_inverse().unwrap() * b.transpose();
    let res = a.transpose() * &p + &p * &a - &p * &g * &p + &q;
    assert!(res.amax() < 1e-9 * p.amax(), "residual {res}");
    assert!(p.clone().cholesky().is_some(), "P positive definite");
    let k = lqr(&a, &b, &q, &r).unwrap();
    let cl = &a - &b * &k;
    assert!(cl.complex_eigenvalues().iter().all(|e| e.re < 0.0));
    let (ad, bd) = c2d(&a, &b, 0.008);
    let kd = dlqr(&ad, &bd, &q, &r).unwrap();
    let cld = &ad - &bd * &kd;
    assert!(cld.complex_eigenvalues().iter().all(|e| e.norm() < 1.0));
}

#[test]
fn bad_problems_are_rejected_with_errors() {
    let (a, b) = paper_ab();
    let r = DMatrix::from_element(1, 1, 0.1);
    let e = lqr(&a, &b, &DMatrix::identity(3, 3), &r).unwrap_err();
    assert!(
        e.to_string().contains("matrix Q is 3x3, expected 4x4"),
        "{e}"
    );
    let e = lqr(&a, &b, &paper_q(), &DMatrix::from_element(1, 1, -1.0)).unwrap_err();
    assert_eq!(e, LqrError::RNotPositiveDefinite);
    let mut an = a.clone();
    an[(1, 0)] = f64::NAN;
    assert_eq!(
        lqr(&an, &b, &paper_q(), &r).unwrap_err(),
        LqrError::NonFinite { what: "A" }
    );
    // unstable and uncontrollable: no stabilizing solution exists
    let a1 = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let b1 = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q1 = DMatrix::identity(2, 2);
    assert!(care(&a1, &b1, &q1, &r).is_err());
    let (ad, bd) = c2d(&a1, &b1, 0.1);
    assert!(dare(&ad, &bd, &q1, &r).is_err());
    // a double integrator with only velocity weighted is not detectable in position: the
    // Hamiltonian has eigenvalues at 0 and no stabilizing solution is returned
    let a2 = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let q2 = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&[0.0, 1.0]));
    assert!(care(&a2, &b1, &q2, &r).is_err());
}
