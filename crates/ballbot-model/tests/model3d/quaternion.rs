//! The quaternion's norm (docs/MODEL3D.md, "Normalization"): the equations see q / |q| only, a
//! stabilizing term in q' bounds the drift of |q| under any integrator, and fixed-step loops
//! project after each step.

use ballbot_model::model::Inputs;
use ballbot_model::model3d::{idx, state_from_angles, Params3d, Plant3d, State3d};
use ballbot_model::sim::rk4_step;
use nalgebra::Vector3;

/// 100 s of fast tumbling (the body falls, swings through every orientation and spins up under a
/// yaw torque) at the FMU's 1 ms step.
fn tumble(plant: &Plant3d, project: bool) -> (f64, f64) {
    let x0 = state_from_angles([0.6, -0.4, 0.0], [2.0, 1.0, 8.0], [0.0; 2], [0.0; 2]);
    let u = Inputs {
        t_z: 2.0,
        tau: Vector3::new(0.05, -0.02, 0.01),
        ..Inputs::default()
    };
    let (mut worst, mut max_rate) = (0.0f64, 0.0f64);
    let mut x = x0;
    for _ in 0..100_000 {
        x = if project {
            plant.step(&x, &u, 1e-3)
        } else {
            rk4_step(|_, x: &State3d| plant.derivatives(x, &u), 0.0, &x, 1e-3)
        };
        worst = worst.max((Plant3d::quaternion_norm(&x) - 1.0).abs());
        max_rate = max_rate.max(x.fixed_rows::<3>(idx::W_X).norm());
    }
    assert!(
        max_rate > 20.0,
        "the motion is meant to be fast: {max_rate}"
    );
    (worst, max_rate)
}

/// The fixed-step loop (RK4 and projection, as the FMU's Co-Simulation): |q| within 1e-12 of 1.
#[test]
fn norm_stays_one_over_a_long_run() {
    let plant = Plant3d::new(&Params3d::default());
    let (worst, max_rate) = tumble(&plant, true);
    println!("RK4 1 ms + projection, 100 s, body rates up to {max_rate:.1} rad/s: max ||q| - 1| = {worst:.3e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// Without projection (as under a Model Exchange importer's integrator) the stabilizing term
/// holds |q| at the integrator's own error in it: bounded, not growing, and harmless.
#[test]
fn the_stabilizing_term_bounds_the_drift_without_projection() {
    let plant = Plant3d::new(&Params3d::default());
    let (worst, _) = tumble(&plant, false);
    println!("RK4 1 ms, stabilizing term only, 100 s of tumbling: max ||q| - 1| = {worst:.3e}");
    assert!(worst < 1e-9, "{worst:e}");
}

/// A quaternion started off the unit sphere is pulled back at rate 2 k_q, and the motion is the
/// same as from the normalized start: the physics sees q / |q| only.
#[test]
fn an_unnormalized_start_decays_and_does_not_change_the_motion() {
    let plant = Plant3d::new(&Params3d::default());
    let x0 = state_from_angles([0.3, 0.2, 0.1], [1.0, -1.0, 3.0], [0.0; 2], [0.1, 0.0]);
    let mut x0_scaled = x0;
    for i in idx::Q_W..=idx::Q_Z {
        x0_scaled[i] *= 1.01;
    }
    let integrate = |x0: &State3d| {
        let mut x = *x0;
        for _ in 0..1000 {
            x = rk4_step(
                |_, x: &State3d| plant.derivatives(x, &Inputs::default()),
                0.0,
                &x,
                1e-3,
            );
        }
        x
    };
    let (a, b) = (integrate(&x0), integrate(&x0_scaled));
    // 1 % decays as exp(-2 k_q t) = exp(-20) after 1 s, to 2e-11
    let nb = Plant3d::quaternion_norm(&b) - 1.0;
    println!("1 s after a 1 % norm error: |q| - 1 = {nb:.3e}");
    assert!(nb.abs() < 1e-9, "{nb:e}");
    let (oa, ob) = (plant.output_vector(&a), plant.output_vector(&b));
    let d = (oa - ob).abs().max();
    println!("outputs differ by {d:.3e}");
    assert!(d < 1e-9, "{oa} vs {ob}");
    // and projecting changes nothing physical
    let mut c = b;
    Plant3d::normalize(&mut c);
    assert!((plant.output_vector(&c) - ob).abs().max() < 1e-13);
    assert!(
        (plant.derivatives(&c, &Inputs::default()) - plant.derivatives(&b, &Inputs::default()))
            .fixed_rows::<5>(idx::SPEEDS)
            .abs()
            .max()
            < 1e-12
    );
}
