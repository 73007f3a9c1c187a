//! Energy: conserved without friction and inputs; with both, dE/dt = input power - dissipation.

use super::{run, Points};
use ballbot_model::model::Inputs;
use ballbot_model::model3d::{idx, state_from_angles, Params3d, Plant3d};
use nalgebra::Vector3;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A frictionless free motion: from 30 deg and -25 deg of tilt with tilt rates and a 5 rad/s yaw
/// spin the body falls over (through the horizontal) while turning. 2 s of RK4 at 0.1 ms.
#[test]
fn energy_is_conserved_in_free_motion() {
    let p = Params3d {
        b_vk: 0.0,
        ..Params3d::default()
    };
    let plant = Plant3d::new(&p);
    let x0 = state_from_angles(
        [30.0 * DEG, -25.0 * DEG, 0.3],
        [0.5, -1.0, 5.0],
        [0.0, 0.0],
        [0.2, -0.1],
    );
    let e0 = plant.energy(&x0);
    let (mut worst, mut max_tilt) = (0.0f64, 0.0f64);
    run(&plant, &x0, &Inputs::default(), 1e-4, 20_000, |_, x| {
        worst = worst.max((plant.energy(x) - e0).abs());
        let o = plant.outputs(x);
        max_tilt = max_tilt.max(o.theta[0].abs().max(o.theta[1].abs()));
    });
    let rel = worst / e0.abs();
    println!(
        "E0 = {e0:.6} J, max |E - E0| / |E0| = {rel:.3e}, max tilt {:.1} deg",
        max_tilt / DEG
    );
    assert!(
        max_tilt > 60.0 * DEG,
        "the motion is meant to be large: {max_tilt}"
    );
    assert!(rel < 1e-9, "relative energy error {rel:e}");
}

/// At many random states, with every input and every friction term on: dE/dt (exact, along f)
/// equals the input power minus the dissipated power, and a central difference of E along the
/// motion agrees.
#[test]
fn power_balance_holds_with_inputs_and_friction() {
    let p = Params3d {
        b_r: 0.08,
        d_k: 0.4,
        d_r: 0.03,
        coulomb_speed: 0.05,
        ..Params3d::default()
    };
    let plant = Plant3d::new(&p);
    let mut pts = Points::new(7);
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let mut x = state_from_angles(
            [1.2 * pts.draw(), 1.2 * pts.draw(), 3.0 * pts.draw()],
            [3.0 * pts.draw(), 3.0 * pts.draw(), 6.0 * pts.draw()],
            [pts.draw(), pts.draw()],
            // speeds down to the Coulomb terms' scale
            [2.0 * pts.draw().powi(3), 2.0 * pts.draw().powi(3)],
        );
        x[idx::PSI_1] = pts.draw();
        let u = Inputs {
            psi_ddot: Vector3::new(20.0 * pts.draw(), 20.0 * pts.draw(), 20.0 * pts.draw()),
            tau: Vector3::new(pts.draw(), pts.draw(), pts.draw()),
            f_x: 5.0 * pts.draw(),
            f_y: 5.0 * pts.draw(),
            t_z: pts.draw(),
        };
        let rate = plant.energy_rate(&x, &u);
        let pw = plant.power(&x, &u);
        assert!(pw.dissipated >= 0.0);
        let scale = pw.input.abs() + pw.dissipated + 1e-3;
        let residual = (rate - (pw.input - pw.dissipated)).abs() / scale;
        worst = worst.max(residual);
        // independent of the dual numbers: central difference along f
        let f = plant.derivatives(&x, &u);
        let h = 1e-6;
        let fd = (plant.energy(&(x + f * h)) - plant.energy(&(x - f * h))) / (2.0 * h);
        assert!(
            (fd - rate).abs() < 1e-6 * (1.0 + rate.abs()),
            "{fd} vs {rate}"
        );
    }
    println!("power balance: worst |dE/dt - (P_in - P_diss)| / scale = {worst:.3e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Gyroscopic terms do no work, so energy cannot see their sign. The limit that isolates the
/// body's: the centre of mass at the ball centre (l -> 0) and massless wheels, so no force or
/// torque reaches the body. It is then a free rigid body: its angular momentum R J w in the
/// inertial frame is conserved (Euler's equations), with unequal J_bx, J_by, J_bz.
#[test]
fn a_free_body_keeps_its_angular_momentum() {
    let plant = Plant3d::new(&Params3d {
        l: 1e-12,
        j_wheel: 0.0,
        b_vk: 0.0,
        j_bx: 0.07,
        j_by: 0.05,
        j_bz: 0.02,
        ..Params3d::default()
    });
    let momentum = |x: &ballbot_model::model3d::State3d| {
        let q = [x[idx::Q_W], x[idx::Q_X], x[idx::Q_Y], x[idx::Q_Z]];
        let r = ballbot_model::model3d::rotation::rotation(&q);
        let w = [x[idx::W_X], x[idx::W_Y], x[idx::W_Z]];
        let jw = [0.07 * w[0], 0.05 * w[1], 0.02 * w[2]];
        Vector3::<f64>::from_fn(|i, _| (0..3).map(|k| r[i][k] * jw[k]).sum())
    };
    // a tumbling start near the unstable middle axis
    let x0 = state_from_angles([0.4, -0.3, 0.2], [0.3, 6.0, 0.5], [0.0; 2], [0.0; 2]);
    let l0 = momentum(&x0);
    let mut worst = 0.0f64;
    super::run(&plant, &x0, &Inputs::default(), 1e-4, 20_000, |_, x| {
        worst = worst.max((momentum(x) - l0).norm() / l0.norm());
    });
    println!("free body: max |L - L0| / |L0| = {worst:.3e}");
    assert!(worst < 1e-9, "{worst:e}");
}
