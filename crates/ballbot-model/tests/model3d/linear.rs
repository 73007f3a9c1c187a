//! At the upright equilibrium the 3-D model is the planar model: its linearization in the
//! planar coordinates equals the planar (A, B) of every vertical plane, its heading has the gain
//! `Params3d::heading_gain`, and its wheel speeds are the contract's J^-1 of the virtual ones.

use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::linear::{linearize, vertical_plane};
use ballbot_model::model::state::input_idx;
use ballbot_model::model::{idx as p_idx, Inputs, Params, Plant, StateVector};
use ballbot_model::model3d::{idx, state_from_angles, state_from_planar, Params3d, Plant3d};
use nalgebra::SMatrix;

/// D: a planar perturbation as a 3-D one at the upright (q = (1, -theta_x/2, theta_y/2,
/// theta_z/2), w = (-omega_x, omega_y, omega_z)); C: the planar coordinates of a 3-D perturbation.
fn maps() -> (SMatrix<f64, 15, 10>, SMatrix<f64, 10, 15>) {
    let mut d = SMatrix::<f64, 15, 10>::zeros();
    let mut c = SMatrix::<f64, 10, 15>::zeros();
    let pairs = [
        (p_idx::THETA_X, idx::Q_X, -0.5),
        (p_idx::THETA_Y, idx::Q_Y, 0.5),
        (p_idx::THETA_Z, idx::Q_Z, 0.5),
        (p_idx::OMEGA_X, idx::W_X, -1.0),
        (p_idx::OMEGA_Y, idx::W_Y, 1.0),
        (p_idx::OMEGA_Z, idx::W_Z, 1.0),
        (p_idx::X_K, idx::X_K, 1.0),
        (p_idx::Y_K, idx::Y_K, 1.0),
        (p_idx::V_X, idx::V_X, 1.0),
        (p_idx::V_Y, idx::V_Y, 1.0),
    ];
    for (pl, s, k) in pairs {
        d[(s, pl)] = k;
        c[(pl, s)] = 1.0 / k;
    }
    d[(idx::HEADING, p_idx::THETA_Z)] = 1.0;
    (d, c)
}

/// Linearizes both models at the upright and compares: A entirely, B except the heading row,
/// which is compared with the planar model of `Params3d::to_planar` (whose Q_z G_z is the 3-D
/// heading gain). The yaw torque is the exception: the 3-D model applies T_z to the body
/// (omega_z' = T_z / I_z), the planar model through Q_z like a virtual-wheel torque, r_k/r_w
/// times more (docs/MODEL3D.md, "Heading"). Returns the largest difference.
fn compare(p: &Params) -> f64 {
    let p3 = Params3d::from_planar(p);
    let plant3 = Plant3d::new(&p3);
    let x3 = state_from_angles([0.0; 3], [0.0; 3], [0.0; 2], [0.0; 2]);
    let (a3, b3) = plant3.jacobians(&x3, &Inputs::default());
    let (d, c) = maps();
    let a = c * a3 * d;
    let b = c * b3;
    let (ap, bp) = linearize(p, &StateVector::zeros(), &Inputs::default());
    let (_, bz) = linearize(&p3.to_planar(), &StateVector::zeros(), &Inputs::default());
    let mut worst = (a - ap).abs().max();
    for i in 0..10 {
        let mut want = if i == p_idx::OMEGA_Z {
            bz.row(i).into_owned()
        } else {
            bp.row(i).into_owned()
        };
        if i == p_idx::OMEGA_Z {
            want[input_idx::T_Z] = 1.0 / p3.yaw_inertia();
            let planar_tz = bz[(i, input_idx::T_Z)] * p.r_w / p.r_k;
            worst = worst.max((planar_tz - want[input_idx::T_Z]).abs());
        }
        worst = worst.max((b.row(i) - want).abs().max());
    }
    // The planar subspace is invariant: A D has no component the planar coordinates miss
    // (apart from the wheel angles, which integrate and feed nothing back).
    let mut leak = a3 * d - d * a;
    for r in [idx::PSI_1, idx::PSI_2, idx::PSI_3] {
        leak.row_mut(r).fill(0.0);
    }
    worst.max(leak.abs().max())
}

#[test]
fn linearization_equals_the_planar_model() {
    let cases = [
        ("paper parameters", Params::default()),
        (
            "friction on",
            Params {
                b_r: 0.1,
                d_k: 0.3,
                d_r: 0.02,
                ..Params::default()
            },
        ),
        (
            "other geometry and masses",
            Params {
                alpha: 0.6,
                l: 0.3,
                m_b: 3.1,
                j_w: 0.2,
                g_x: 5.0,
                g_y: 5.0,
                j_b: 0.11,
                ..Params::default()
            },
        ),
    ];
    for (name, p) in cases {
        let worst = compare(&p);
        println!("{name}: max |(A, B)_3d - (A, B)_planar| = {worst:.3e}");
        assert!(worst < 1e-9, "{name}: {worst:e}");
    }
    // and the 4-state plane of eq. 25 that the controllers are designed on, entry by entry
    let p = Params::default();
    let (a4, b4) = vertical_plane(&p, p.g_x);
    let (ap, bp) = linearize(&p, &StateVector::zeros(), &Inputs::default());
    let o = p_idx::YZ;
    assert!((ap.fixed_view::<4, 4>(o, o) - a4).abs().max() < 1e-12);
    let b_plane = bp.fixed_view::<4, 3>(o, 0)
        * ballbot_model::model::kinematics::wheel_jacobian_inv(p.alpha, p.beta);
    assert!((b_plane.column(0) - b4).abs().max() < 1e-12);
}

/// The 3-D heading's gain B_z = 3 sin^2(alpha) (r_k/r_w) G_wheel / I_z and what it is with the
/// paper's parameters (documented in docs/MODEL3D.md, "Heading").
#[test]
fn heading_gain_is_what_the_docs_say() {
    let p3 = Params3d::default();
    let plant3 = Plant3d::new(&p3);
    let x3 = state_from_angles([0.0; 3], [0.0; 3], [0.0; 2], [0.0; 2]);
    let (_, b3) = plant3.jacobians(&x3, &Inputs::default());
    // psi_ddot_v = (0, 0, 1) as wheel accelerations: J^-1 e_z = -sin(alpha) (1, 1, 1)
    let jinv = wheel_jacobian_inv(p3.alpha, p3.beta);
    let b_z: f64 = (0..3).map(|i| b3[(idx::W_Z, i)] * jinv[(i, 2)]).sum();
    println!(
        "3-D heading gain {b_z:.4} (planar Q_z G_z = {:.4}), yaw inertia {:.4} kg m2",
        Params::default().q_z * Params::default().g_z,
        p3.yaw_inertia()
    );
    assert!((b_z - p3.heading_gain()).abs() < 1e-12);
    assert!((b_z - 8.5021).abs() < 1e-4, "{b_z}");
}

/// At the upright the wheel speeds are exactly the contract's psi_dot_r = J^-1 psi_dot_v with
/// psi_dot_x = (v_y - r_k omega_x)/r_w, psi_dot_y = (v_x - r_k omega_y)/r_w,
/// psi_dot_z = (r_k/r_w) omega_z, for any rates; numbered counter-clockwise they would not be.
#[test]
fn wheel_kinematics_at_the_upright_are_the_contracts() {
    let p = Params::default();
    let planar = Plant::new(&p);
    let p3 = Params3d::from_planar(&p);
    let plant3 = Plant3d::new(&p3);
    let ccw = Plant3d::new(&Params3d {
        beta: -p3.beta,
        ..p3
    });
    let mut pts = super::Points::new(3);
    let mut worst = 0.0f64;
    let mut ccw_worst = 0.0f64;
    for _ in 0..200 {
        let mut x = StateVector::zeros();
        for i in [
            p_idx::OMEGA_X,
            p_idx::V_Y,
            p_idx::OMEGA_Y,
            p_idx::V_X,
            p_idx::OMEGA_Z,
        ] {
            x[i] = 3.0 * pts.draw();
        }
        let want = planar.wheel_speeds(&x);
        let x3 = state_from_planar(&x);
        worst = worst.max((plant3.wheel_speeds(&x3) - want).abs().max() / want.abs().max());
        ccw_worst = ccw_worst.max((ccw.wheel_speeds(&x3) - want).abs().max() / want.abs().max());
    }
    println!(
        "wheel speeds vs J^-1: {worst:.2e} relative; numbered counter-clockwise: {ccw_worst:.2}"
    );
    assert!(worst < 4.0 * f64::EPSILON, "{worst:e}");
    assert!(
        ccw_worst > 0.1,
        "counter-clockwise numbering should not match: {ccw_worst}"
    );
    // The same, entry by entry, on the linearization's wheel rows.
    let x3 = state_from_angles([0.0; 3], [0.0; 3], [0.0; 2], [0.0; 2]);
    let (a3, _) = plant3.jacobians(&x3, &Inputs::default());
    let (d, _) = maps();
    let w = a3 * d;
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    let ratio = p.r_k / p.r_w;
    for i in 0..3 {
        let want = [
            (p_idx::V_Y, jinv[(i, 0)] / p.r_w),
            (p_idx::OMEGA_X, -jinv[(i, 0)] * ratio),
            (p_idx::V_X, jinv[(i, 1)] / p.r_w),
            (p_idx::OMEGA_Y, -jinv[(i, 1)] * ratio),
            (p_idx::OMEGA_Z, jinv[(i, 2)] * ratio),
        ];
        for col in 0..10 {
            let v = want
                .iter()
                .find(|(c, _)| *c == col)
                .map_or(0.0, |(_, v)| *v);
            let got = w[(idx::PSI_1 + i, col)];
            assert!(
                (got - v).abs() <= 2.0 * f64::EPSILON * v.abs().max(1.0),
                "wheel {i} col {col}: {got} vs {v}"
            );
        }
    }
}
