//! Small motions converge to the planar model: the papers' LQR (eq. 27 in both planes, the
//! heading LQR) balancing from a tilt in both planes, on both plants. The difference is of second
//! order in the tilt: it shrinks about 4x when the initial tilt halves.

use ballbot_model::control::heading::HeadingController;
use ballbot_model::control::state_feedback::StateFeedback;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::{idx, Inputs, Params, Plant, StateVector};
use ballbot_model::model3d::{state_from_planar, Params3d, Plant3d};
use ballbot_model::sim::{simulate_sampled, SampledConfig};
use nalgebra::Vector3;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The loop of docs/MODEL.md's paper simulations: 125 Hz, zero-order hold, virtual accelerations
/// through J^-1 to the wheels, the controller seeing the planar coordinates.
fn control(p: &Params) -> impl Fn(&StateVector) -> Inputs {
    let lqr = StateFeedback::default();
    let heading = HeadingController::default();
    let jinv = wheel_jacobian_inv(p.alpha, p.beta);
    move |x: &StateVector| {
        let plane = |o: usize| [x[o], x[o + 1], x[o + 2], x[o + 3]];
        let v = Vector3::new(
            lqr.update(&plane(idx::YZ), &[0.0; 4]),
            lqr.update(&plane(idx::XZ), &[0.0; 4]),
            heading.update(0.0, x[idx::THETA_Z], x[idx::OMEGA_Z]),
        );
        Inputs::wheel_accelerations(jinv * v)
    }
}

/// Largest differences over 3 s from tilts (tilt, 0.6 tilt): of the vertical-plane coordinates
/// [theta, omega, pos, vel] (both planes) and of the heading [theta_z, omega_z]; and the largest
/// tilt seen.
fn difference(tilt: f64) -> (f64, f64, f64) {
    let p = Params::default();
    let planar = Plant::new(&p);
    let plant3 = Plant3d::new(&Params3d::from_planar(&p));
    let law = control(&p);
    let mut x0 = StateVector::zeros();
    x0[idx::THETA_X] = tilt;
    x0[idx::THETA_Y] = 0.6 * tilt;
    let cfg = SampledConfig::for_duration(0.008, 3.0, 8);
    let a = simulate_sampled(
        |_, x, u| planar.derivatives(x, u),
        |_, _, x| law(x),
        &x0,
        &cfg,
    )
    .unwrap();
    let b = simulate_sampled(
        |_, x, u| plant3.derivatives(x, u),
        |_, _, x| law(&plant3.planar_view(x)),
        &state_from_planar(&x0),
        &cfg,
    )
    .unwrap();
    let (mut vertical, mut heading, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for (xa, xb) in a.x.iter().zip(&b.x) {
        let view = plant3.planar_view(xb);
        for i in 0..8 {
            vertical = vertical.max((view[i] - xa[i]).abs());
        }
        for i in [idx::THETA_Z, idx::OMEGA_Z] {
            heading = heading.max((view[i] - xa[i]).abs());
        }
        peak = peak.max(xa[idx::THETA_X].abs());
    }
    // both balance
    let end = plant3.planar_view(b.last());
    assert!(a.last()[idx::THETA_X].abs() < 0.05 * tilt && end[idx::THETA_X].abs() < 0.05 * tilt);
    (vertical, heading, peak)
}

/// The planes' own nonlinearity (sin, cos) is in both models; what the 3-D model adds is coupling.
/// At zero heading rate the vertical planes get no second-order coupling terms (every quadratic
/// term is vertical or needs omega_z, docs/MODEL3D.md, "Small motions"), so their difference is of
/// third order (8x per halving); the heading is driven at second order (4x), the planar heading
/// not at all.
#[test]
fn small_motions_converge_to_the_planar_model() {
    let tilts = [8.0 * DEG, 4.0 * DEG, 2.0 * DEG, 1.0 * DEG];
    let d: Vec<(f64, f64, f64)> = tilts.iter().map(|&t| difference(t)).collect();
    for (t, (v, h, _)) in tilts.iter().zip(&d) {
        println!(
            "tilt {:.0} deg: max difference vertical planes {v:.3e}, heading {h:.3e}",
            t / DEG
        );
    }
    for k in 1..tilts.len() {
        let (rv, rh) = (d[k - 1].0 / d[k].0, d[k - 1].1 / d[k].1);
        println!(
            "halving {:.0} -> {:.0} deg: vertical planes {rv:.3}x, heading {rh:.3}x",
            tilts[k - 1] / DEG,
            tilts[k] / DEG
        );
        assert!((7.0..9.0).contains(&rv), "vertical ratio {rv}");
        assert!((3.5..4.5).contains(&rh), "heading ratio {rh}");
    }
    // and small against the motion itself
    let (v2, h2, peak) = d[2];
    assert!(
        v2 < 0.001 * peak && h2 < 0.05 * peak,
        "{v2}, {h2} vs {peak}"
    );
}
