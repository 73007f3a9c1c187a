//! The exact derivatives (dual numbers) against central differences.

use super::Points;
use ballbot_model::model::Inputs;
use ballbot_model::model3d::jacobian::InputVector;
use ballbot_model::model3d::{idx, state_from_angles, Params3d, Plant3d, State3d};
use nalgebra::Vector3;

fn plant() -> Plant3d {
    // every term on, Coulomb included, so each has a derivative to get wrong
    Plant3d::new(&Params3d {
        b_r: 0.08,
        d_k: 0.4,
        d_r: 0.03,
        coulomb_speed: 0.2,
        ..Params3d::default()
    })
}

fn point(pts: &mut Points) -> (State3d, Inputs) {
    let mut x = state_from_angles(
        [pts.draw(), pts.draw(), 3.0 * pts.draw()],
        [2.0 * pts.draw(), 2.0 * pts.draw(), 4.0 * pts.draw()],
        [pts.draw(), pts.draw()],
        [pts.draw(), pts.draw()],
    );
    // off the unit sphere, so the normalization's derivatives count too
    for i in idx::Q_W..=idx::Q_Z {
        x[i] *= 1.0 + 0.01 * pts.draw();
    }
    let u = Inputs {
        psi_ddot: Vector3::new(10.0 * pts.draw(), 10.0 * pts.draw(), 10.0 * pts.draw()),
        tau: Vector3::new(pts.draw(), pts.draw(), pts.draw()),
        f_x: 3.0 * pts.draw(),
        f_y: 3.0 * pts.draw(),
        t_z: pts.draw(),
    };
    (x, u)
}

#[test]
fn jacobians_match_central_differences() {
    let plant = plant();
    let mut pts = Points::new(11);
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let (x, u) = point(&mut pts);
        let (a, b) = plant.jacobians(&x, &u);
        let h = 1e-6;
        for j in 0..15 {
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let fd = (plant.derivatives(&xp, &u) - plant.derivatives(&xm, &u)) / (2.0 * h);
            let err = (a.column(j) - fd).abs().max() / (1.0 + fd.abs().max());
            worst = worst.max(err);
        }
        let uv = u.to_vector();
        for j in 0..9 {
            let (mut up, mut um) = (uv, uv);
            up[j] += h;
            um[j] -= h;
            let fd = (plant.derivatives(&x, &Inputs::from_vector(&up))
                - plant.derivatives(&x, &Inputs::from_vector(&um)))
                / (2.0 * h);
            let err = (b.column(j) - fd).abs().max() / (1.0 + fd.abs().max());
            worst = worst.max(err);
        }
        // a directional derivative is the Jacobians applied to the direction
        let dx = State3d::from_fn(|i, _| (i as f64 * 0.37).sin());
        let du = InputVector::from_fn(|i, _| (i as f64 * 0.71).cos());
        let (f, df) = plant.directional_derivative(&x, &u, &dx, &du);
        assert_eq!(f, plant.derivatives(&x, &u));
        assert!((df - (a * dx + b * du)).abs().max() < 1e-12 * (1.0 + df.abs().max()));
    }
    println!("df/dx, df/du vs central differences: worst {worst:.2e} (relative)");
    assert!(worst < 1e-6, "{worst:e}");
}

#[test]
fn output_and_energy_derivatives_match_central_differences() {
    let plant = plant();
    let mut pts = Points::new(5);
    for _ in 0..20 {
        let (x, _) = point(&mut pts);
        let grad = plant.energy_gradient(&x);
        let dx = State3d::from_fn(|_, _| pts.draw());
        let (o, d_o) = plant.output_directional_derivative(&x, &dx);
        assert_eq!(o, plant.output_vector(&x));
        let h = 1e-6;
        let fd =
            (plant.output_vector(&(x + dx * h)) - plant.output_vector(&(x - dx * h))) / (2.0 * h);
        assert!(
            (d_o - fd).abs().max() < 1e-6 * (1.0 + fd.abs().max()),
            "outputs: {d_o} vs {fd}"
        );
        let fd_e = (plant.energy(&(x + dx * h)) - plant.energy(&(x - dx * h))) / (2.0 * h);
        assert!((grad.dot(&dx) - fd_e).abs() < 1e-6 * (1.0 + fd_e.abs()));
        assert!((d_o[9] - fd_e).abs() < 1e-6 * (1.0 + fd_e.abs()));
    }
}
