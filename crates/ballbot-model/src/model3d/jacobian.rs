//! Exact derivatives of the 3-D model by forward-mode automatic differentiation: the right-hand
//! side and the outputs evaluated in [`Dual`] numbers. One evaluation gives one directional
//! derivative (what an FMU's directional-derivative call asks for); the full Jacobians take one
//! per column.

use super::dynamics::{Plant3d, N_OUTPUTS};
use super::real::Dual;
use super::state::{State3d, N_STATES};
use crate::model::state::{Inputs, N_INPUTS};
use nalgebra::{SMatrix, SVector};

/// The input vector in the order of `Inputs::to_vector`.
pub type InputVector = SVector<f64, N_INPUTS>;

fn seed<const N: usize>(v: &SVector<f64, N>, dv: &SVector<f64, N>) -> [Dual; N] {
    std::array::from_fn(|i| Dual::new(v[i], dv[i]))
}

impl Plant3d {
    /// f(x, u) and df/dx dx + df/du du at (x, u).
    pub fn directional_derivative(
        &self,
        x: &State3d,
        u: &Inputs,
        dx: &State3d,
        du: &InputVector,
    ) -> (State3d, State3d) {
        let d = self.rhs(&seed(x, dx), &seed(&u.to_vector(), du));
        (
            State3d::from_fn(|i, _| d[i].re),
            State3d::from_fn(|i, _| d[i].eps),
        )
    }

    /// A = df/dx (15 x 15) and B = df/du (15 x 9) at (x, u).
    pub fn jacobians(
        &self,
        x: &State3d,
        u: &Inputs,
    ) -> (
        SMatrix<f64, N_STATES, N_STATES>,
        SMatrix<f64, N_STATES, N_INPUTS>,
    ) {
        let uv = u.to_vector();
        let mut a = SMatrix::<f64, N_STATES, N_STATES>::zeros();
        let mut b = SMatrix::<f64, N_STATES, N_INPUTS>::zeros();
        let x_re = seed(x, &State3d::zeros());
        let u_re = seed(&uv, &InputVector::zeros());
        for j in 0..N_STATES {
            let mut xd = x_re;
            xd[j].eps = 1.0;
            let d = self.rhs(&xd, &u_re);
            for i in 0..N_STATES {
                a[(i, j)] = d[i].eps;
            }
        }
        for j in 0..N_INPUTS {
            let mut ud = u_re;
            ud[j].eps = 1.0;
            let d = self.rhs(&x_re, &ud);
            for i in 0..N_STATES {
                b[(i, j)] = d[i].eps;
            }
        }
        (a, b)
    }

    /// The outputs of [`Plant3d::output_vector`] and their derivative along dx (the outputs
    /// depend on the state only).
    pub fn output_directional_derivative(
        &self,
        x: &State3d,
        dx: &State3d,
    ) -> (SVector<f64, N_OUTPUTS>, SVector<f64, N_OUTPUTS>) {
        let o = self.outputs_of(&seed(x, dx));
        (
            SVector::from_fn(|i, _| o[i].re),
            SVector::from_fn(|i, _| o[i].eps),
        )
    }

    /// The gradient of the energy with respect to the state.
    pub fn energy_gradient(&self, x: &State3d) -> State3d {
        let x_re = seed(x, &State3d::zeros());
        State3d::from_fn(|j, _| {
            let mut xd = x_re;
            xd[j].eps = 1.0;
            self.energy_of(&xd).eps
        })
    }

    /// dE/dt along the motion at (x, u): the energy's derivative in the direction f(x, u).
    pub fn energy_rate(&self, x: &State3d, u: &Inputs) -> f64 {
        let f = self.derivatives(x, u);
        self.energy_of(&seed(x, &f)).eps
    }
}
