//! Tests of the 3-D model (crates/ballbot-model/src/model3d, docs/MODEL3D.md): one test binary,
//! one module per property.

mod convergence;
mod energy;
mod jacobian;
mod linear;
mod quaternion;
mod symmetry;

use ballbot_model::model::Inputs;
use ballbot_model::model3d::{Plant3d, State3d};

/// Integrates `plant` with constant input `u` by `steps` fixed RK4 steps of `h` (each followed by
/// the quaternion's projection, `Plant3d::step`), calling `each` after every step with the step
/// count and the state.
pub fn run(
    plant: &Plant3d,
    x0: &State3d,
    u: &Inputs,
    h: f64,
    steps: usize,
    mut each: impl FnMut(usize, &State3d),
) -> State3d {
    let mut x = *x0;
    for k in 0..steps {
        x = plant.step(&x, u, h);
        each(k + 1, &x);
    }
    x
}

/// A small deterministic generator for test points (xorshift64*), uniform in [-1, 1).
pub struct Points(u64);

impl Points {
    pub fn new(seed: u64) -> Self {
        Points(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn draw(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}
