//! Symmetries: turning the whole system about the vertical changes nothing but the frame; turning
//! the body frame by beta about its own z axis renumbers the wheels (1 -> 2 -> 3 -> 1).

use super::run;
use ballbot_model::model::Inputs;
use ballbot_model::model3d::rotation::{quaternion_product, rotation};
use ballbot_model::model3d::{idx, state_from_angles, Params3d, Plant3d, State3d};
use nalgebra::{Matrix3, Vector3};

fn quat(x: &State3d) -> [f64; 4] {
    [x[idx::Q_W], x[idx::Q_X], x[idx::Q_Y], x[idx::Q_Z]]
}

fn set_quat(x: &mut State3d, q: [f64; 4]) {
    for (k, v) in q.into_iter().enumerate() {
        x[idx::Q_W + k] = v;
    }
}

fn rot_z(b: f64) -> Matrix3<f64> {
    let (s, c) = b.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn matrix(r: [[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| r[i][j])
}

/// A tilted, moving, turning start with every input on (friction on too).
fn setup() -> (Plant3d, State3d, Inputs) {
    let plant = Plant3d::new(&Params3d {
        b_r: 0.05,
        d_k: 0.2,
        ..Params3d::default()
    });
    let x0 = state_from_angles([0.35, -0.2, 0.4], [0.5, 1.0, 2.0], [0.2, -0.1], [0.3, 0.4]);
    let u = Inputs {
        psi_ddot: Vector3::new(3.0, -1.0, 2.0),
        tau: Vector3::new(0.2, -0.1, 0.05),
        f_x: 1.5,
        f_y: -2.0,
        t_z: 0.3,
    };
    (plant, x0, u)
}

#[test]
fn turning_the_whole_system_about_the_vertical_turns_the_motion() {
    let (plant, x0, u) = setup();
    let beta = 0.9; // any angle
    let rz = rot_z(beta);
    let q_beta = [(beta / 2.0).cos(), 0.0, 0.0, (beta / 2.0).sin()];
    let turn = |x: &State3d| {
        let mut y = *x;
        set_quat(&mut y, quaternion_product(&q_beta, &quat(x)));
        let pos = rz * Vector3::new(x[idx::X_K], x[idx::Y_K], 0.0);
        let vel = rz * Vector3::new(x[idx::V_X], x[idx::V_Y], 0.0);
        y[idx::X_K] = pos[0];
        y[idx::Y_K] = pos[1];
        y[idx::V_X] = vel[0];
        y[idx::V_Y] = vel[1];
        y[idx::HEADING] += beta;
        y
    };
    let f = rz * Vector3::new(u.f_x, u.f_y, 0.0);
    let u_turned = Inputs {
        f_x: f[0],
        f_y: f[1],
        ..u
    };
    let a = run(&plant, &x0, &u, 1e-3, 1000, |_, _| {});
    let b = run(&plant, &turn(&x0), &u_turned, 1e-3, 1000, |_, _| {});
    let want = turn(&a);
    let d = (b - want).abs().max();
    println!("turned system after 1 s: max state difference {d:.2e}");
    assert!(d < 1e-10, "{b} vs {want}");
    assert!(
        (a.fixed_rows::<3>(idx::PSI_1) - b.fixed_rows::<3>(idx::PSI_1))
            .abs()
            .max()
            < 1e-10
    );
}

#[test]
fn turning_the_body_frame_by_beta_renumbers_the_wheels() {
    let (plant, x0, u) = setup();
    let beta = plant.p.beta;
    // The body frame turned by beta about its z axis: R' = R R_z(beta), w' = R_z(beta)^T w. Wheel
    // k of the new frame sits where wheel k-1 was (azimuths -(k-1) beta + beta).
    let q_beta = [(beta / 2.0).cos(), 0.0, 0.0, (beta / 2.0).sin()];
    let relabel = |x: &State3d| {
        let mut y = *x;
        set_quat(&mut y, quaternion_product(&quat(x), &q_beta));
        let w = rot_z(beta).transpose() * Vector3::new(x[idx::W_X], x[idx::W_Y], x[idx::W_Z]);
        for k in 0..3 {
            y[idx::W_X + k] = w[k];
            y[idx::PSI_1 + k] = x[idx::PSI_1 + (k + 2) % 3];
        }
        y
    };
    let perm = |v: Vector3<f64>| Vector3::new(v[2], v[0], v[1]);
    let u_relabelled = Inputs {
        psi_ddot: perm(u.psi_ddot),
        tau: perm(u.tau),
        ..u
    };
    let mut worst = 0.0f64;
    let mut a = x0;
    let mut b = relabel(&x0);
    for _ in 0..10 {
        a = run(&plant, &a, &u, 1e-3, 100, |_, _| {});
        b = run(&plant, &b, &u_relabelled, 1e-3, 100, |_, _| {});
        let want = relabel(&a);
        // heading: the body's x axis turned by beta; compare everything else
        for i in (0..15).filter(|&i| i != idx::HEADING) {
            worst = worst.max((b[i] - want[i]).abs());
        }
        // the same physical body
        let rb = matrix(rotation(&quat(&b)));
        let ra = matrix(rotation(&quat(&a))) * rot_z(beta);
        worst = worst.max((rb - ra).abs().max());
        worst = worst.max(
            (plant.wheel_speeds(&b) - perm(plant.wheel_speeds(&a)))
                .abs()
                .max(),
        );
    }
    println!("relabelled body frame over 1 s: max difference {worst:.2e}");
    assert!(worst < 1e-10, "{worst:e}");
}
