//! The plant's Co-Simulation is the layer's RK4 on its Model Exchange equations: the results must
//! be bit for bit those of `ballbot_model::sim::rk4_step` on the model's own derivatives at
//! `ceil(h / cs_max_step)` equal sub-steps with the inputs held (docs/FMI.md).

use ballbot_fmus::plant::{BallbotPlant, VARIABLES};
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{Inputs, StateVector, N_STATES};
use ballbot_model::sim::rk4_step;
use fmu_export::FmuModel;
use nalgebra::Vector3;

fn vr(name: &str) -> usize {
    BallbotPlant::INFO.vr_of(name).unwrap()
}

#[test]
fn plant_steps_are_bit_identical_to_classic_rk4_at_cs_max_step() {
    let mut v: Vec<f64> = VARIABLES.iter().map(|x| x.start).collect();
    for (name, x) in [
        ("theta_x", 0.03),
        ("omega_y", -0.2),
        ("theta_z", 0.4),
        ("d_k", 0.3),
    ] {
        v[vr(name)] = x;
    }
    v[vr("cs_max_step")] = 4e-4;
    let inputs = [("psi_ddot_1", 0.7), ("tau_3", -0.05), ("F_y", 0.2)];
    for (name, x) in inputs {
        v[vr(name)] = x;
    }
    let mut model = BallbotPlant::initialize(&mut v, 0.0).unwrap();
    let states: Vec<usize> = [
        "theta_x", "omega_x", "y_k", "v_y", "theta_y", "omega_y", "x_k", "v_x", "theta_z",
        "omega_z",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    let mut x = StateVector::from_fn(|i, _| v[states[i]]);
    let p = Params {
        d_k: 0.3,
        ..Params::default()
    };
    let u = Inputs {
        psi_ddot: Vector3::new(0.7, 0.0, 0.0),
        tau: Vector3::new(0.0, 0.0, -0.05),
        f_y: 0.2,
        ..Inputs::default()
    };
    let plant = Plant::new(&p);
    // Steps of 1 ms (3 sub-steps of 1/3 ms) and of 2.5 ms (7 sub-steps), 100 each.
    let mut t = 0.0;
    for h in [1e-3, 2.5e-3] {
        let n = (h / 4e-4_f64).ceil() as usize;
        let dt = h / n as f64;
        for _ in 0..100 {
            model.do_step(&mut v, t, h).unwrap();
            for k in 0..n {
                x = rk4_step(|_, x| plant.derivatives(x, &u), t + k as f64 * dt, &x, dt);
            }
            t += h;
            for i in 0..N_STATES {
                assert_eq!(
                    v[states[i]].to_bits(),
                    x[i].to_bits(),
                    "{} at t = {t}",
                    VARIABLES[states[i]].name
                );
            }
        }
    }
    // The step leaves derivatives and outputs to be computed when read (docs/FMI.md).
    model.evaluate(&mut v, t);
    let dx = plant.derivatives(&x, &u);
    assert_eq!(v[vr("der(omega_x)")].to_bits(), dx[1].to_bits());
}
