//! Structural properties of the nonlinear model: equilibrium, symmetry, plane equivalence,
//! friction signs, force/torque paths.

use ballbot_model::model::{derivatives, idx, Inputs, Params, StateVector};
use nalgebra::Vector3;

fn sample_state() -> StateVector {
    StateVector::from([0.2, -0.4, 0.3, 0.1, -0.15, 0.25, -0.2, 0.05, 0.4, -0.6])
}

fn sample_inputs() -> Inputs {
    Inputs {
        psi_ddot: Vector3::new(2.0, -1.0, 0.5),
        tau: Vector3::new(0.2, 0.1, -0.3),
        f_x: 1.5,
        f_y: -2.5,
        t_z: 0.1,
    }
}

fn friction_params() -> Params {
    Params {
        b_r: 0.03,
        d_k: 0.3,
        d_r: 0.02,
        ..Params::default()
    }
}

#[test]
fn rest_upright_without_input_is_an_equilibrium() {
    for p in [Params::default(), friction_params()] {
        let d = derivatives(&p, &StateVector::zeros(), &Inputs::default());
        assert_eq!(d, StateVector::zeros());
        // position is cyclic: any ball position and heading is an equilibrium too
        let mut x = StateVector::zeros();
        x[idx::X_K] = 3.0;
        x[idx::Y_K] = -2.0;
        x[idx::THETA_Z] = 1.0;
        assert_eq!(
            derivatives(&p, &x, &Inputs::default()),
            StateVector::zeros()
        );
    }
}

#[test]
fn mirror_symmetry_f_of_minus_x_minus_u_is_minus_f() {
    let p = friction_params();
    let x = sample_state();
    let u = sample_inputs();
    let um = Inputs::from_vector(&(-u.to_vector()));
    let d = derivatives(&p, &x, &u);
    let dm = derivatives(&p, &(-x), &um);
    assert!((d + dm).amax() < 1e-12, "{d} vs {dm}");
}

#[test]
fn the_two_vertical_planes_obey_the_same_equations() {
    // Same state in both planes, same virtual acceleration and force: same accelerations.
    let p = friction_params();
    let j = ballbot_model::model::kinematics::wheel_jacobian(p.alpha, p.beta);
    let jinv = j.try_inverse().unwrap();
    let mut x = StateVector::zeros();
    x.fixed_rows_mut::<4>(idx::YZ)
        .copy_from_slice(&[0.3, -0.2, 0.5, 0.4]);
    x.fixed_rows_mut::<4>(idx::XZ)
        .copy_from_slice(&[0.3, -0.2, 0.5, 0.4]);
    let u = Inputs {
        psi_ddot: jinv * Vector3::new(1.7, 1.7, 0.0),
        f_x: 0.8,
        f_y: 0.8,
        ..Inputs::default()
    };
    let d = derivatives(&p, &x, &u);
    for k in 0..4 {
        assert!(
            (d[idx::YZ + k] - d[idx::XZ + k]).abs() < 1e-12,
            "component {k}: {d}"
        );
    }
    // and a psi_x-only command leaves the xz-plane and the heading untouched
    let u = Inputs::wheel_accelerations(jinv * Vector3::new(2.0, 0.0, 0.0));
    let d = derivatives(&p, &StateVector::zeros(), &u);
    assert!(d[idx::OMEGA_X] != 0.0 && d[idx::V_Y] != 0.0);
    for k in [idx::OMEGA_Y, idx::V_X, idx::OMEGA_Z] {
        assert!(d[k].abs() < 1e-12);
    }
}

#[test]
fn friction_opposes_motion() {
    let p = friction_params();
    let base = derivatives(
        &Params { b_vk: 0.0, ..p },
        &StateVector::zeros(),
        &Inputs::default(),
    );
    assert_eq!(base, StateVector::zeros());
    let mut x = StateVector::zeros();
    x[idx::V_Y] = 0.5;
    let no_friction = Params {
        b_vk: 0.0,
        d_k: 0.0,
        ..p
    };
    let with = derivatives(&p, &x, &Inputs::default());
    let without = derivatives(&no_friction, &x, &Inputs::default());
    assert!(without[idx::V_Y].abs() < 1e-15);
    assert!(with[idx::V_Y] < 0.0, "ball decelerates: {with}");
    // Coulomb term saturates: far above coulomb_speed it adds d_k regardless of the speed
    let ball_only = Params {
        b_vk: 0.0,
        b_r: 0.0,
        d_r: 0.0,
        ..p
    };
    let a1 = derivatives(&ball_only, &x, &Inputs::default())[idx::V_Y];
    x[idx::V_Y] = 1.0;
    let a2 = derivatives(&ball_only, &x, &Inputs::default())[idx::V_Y];
    assert!((a1 - a2).abs() < 1e-9 * a1.abs(), "{a1} vs {a2}");
}

#[test]
fn push_force_and_yaw_torque_act_in_their_planes() {
    let p = Params::default();
    let d = derivatives(
        &p,
        &StateVector::zeros(),
        &Inputs {
            f_y: 10.0,
            ..Inputs::default()
        },
    );
    assert!(d[idx::V_Y] > 0.0, "ball pushed along +y: {d}");
    assert_eq!(d[idx::V_X], 0.0);
    let d = derivatives(
        &p,
        &StateVector::zeros(),
        &Inputs {
            t_z: 1.0,
            ..Inputs::default()
        },
    );
    assert!((d[idx::OMEGA_Z] - p.q_z).abs() < 1e-15);
}

#[test]
fn motor_torques_equal_the_equivalent_wheel_accelerations() {
    // tau_r = J^T (G psi_ddot_v) must give the same motion as psi_ddot_r = J^-1 psi_ddot_v.
    let p = Params::default();
    let j = ballbot_model::model::kinematics::wheel_jacobian(p.alpha, p.beta);
    let acc_v = Vector3::new(1.2, -0.7, 0.4);
    let tau_v = Vector3::new(p.g_x * acc_v[0], p.g_y * acc_v[1], p.g_z * acc_v[2]);
    let x = sample_state();
    let by_acc = derivatives(
        &p,
        &x,
        &Inputs::wheel_accelerations(j.try_inverse().unwrap() * acc_v),
    );
    let by_tau = derivatives(
        &p,
        &x,
        &Inputs {
            tau: ballbot_model::model::kinematics::virtual_to_motor_torque(&p, &tau_v),
            ..Inputs::default()
        },
    );
    assert!((by_acc - by_tau).amax() < 1e-12);
}

#[test]
fn rhs_is_finite_at_extreme_tilts() {
    let p = friction_params();
    for th in [1.5, 3.1, -2.0, 10.0] {
        let mut x = sample_state();
        x[idx::THETA_X] = th;
        x[idx::THETA_Y] = -th;
        let d = derivatives(&p, &x, &sample_inputs());
        assert!(d.iter().all(|v| v.is_finite()), "{d}");
    }
}
