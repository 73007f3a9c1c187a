//! Cost of the 3-D model next to the planar one in the same run: one right-hand side, one RK4
//! step at 1 ms (with the quaternion's projection), one directional derivative, the full
//! Jacobians. Run: `cargo bench -p ballbot-model --bench model3d`. Results: BENCHMARKS.md,
//! section "Model core".

use ballbot_model::model::{Inputs, Params, Plant, StateVector};
use ballbot_model::model3d::jacobian::InputVector;
use ballbot_model::model3d::{state_from_planar, Params3d, Plant3d, State3d};
use ballbot_model::sim::rk4_step;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // the moving state and inputs of benches/model.rs
    let x = StateVector::from([0.03, -0.2, 0.1, 0.3, -0.02, 0.1, 0.2, -0.1, 0.4, 0.2]);
    let u = Inputs {
        psi_ddot: Vector3::new(1.0, -0.5, 0.2),
        tau: Vector3::new(0.1, 0.0, -0.1),
        f_x: 0.5,
        f_y: -0.3,
        t_z: 0.01,
    };
    let planar = Plant::new(&Params::default());
    let plant3 = Plant3d::new(&Params3d::default());
    let x3 = state_from_planar(&x);
    c.bench_function("rhs/planar", |b| {
        b.iter(|| planar.derivatives(black_box(&x), black_box(&u)))
    });
    c.bench_function("rhs/3d", |b| {
        b.iter(|| plant3.derivatives(black_box(&x3), black_box(&u)))
    });
    c.bench_function("rk4 step h=1ms/planar", |b| {
        b.iter(|| rk4_step(|_, x| planar.derivatives(x, &u), 0.0, black_box(&x), 1e-3))
    });
    c.bench_function("rk4 step h=1ms/3d (with projection)", |b| {
        b.iter(|| plant3.step(black_box(&x3), black_box(&u), 1e-3))
    });
    let dx = State3d::from_fn(|i, _| (i as f64).sin());
    let du = InputVector::from_fn(|i, _| (i as f64).cos());
    c.bench_function("directional derivative/3d", |b| {
        b.iter(|| plant3.directional_derivative(black_box(&x3), &u, black_box(&dx), &du))
    });
    c.bench_function("jacobians/planar", |b| {
        b.iter(|| planar.jacobians(black_box(&x), black_box(&u)))
    });
    c.bench_function("jacobians/3d", |b| {
        b.iter(|| plant3.jacobians(black_box(&x3), black_box(&u)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
