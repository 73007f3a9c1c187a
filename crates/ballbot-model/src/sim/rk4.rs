//! The classical fixed-step fourth-order Runge-Kutta step, its four stages written once
//! ([`Rk4`]): for a state in an `SVector` ([`rk4_step`]), or in a slice with derivatives that may
//! fail, such as an FMU's ([`Rk4::step`], [`Rk4::increment`]).
//!
//! The two differ only in how the weights are summed, which decides the last bit: [`rk4_step`]
//! sums `k1 + 2 (k2 + k3) + k4`, as the plant FMUs' own step does (their Co-Simulation steps are
//! bit for bit the model's), and [`Rk4`] sums `k1 + 2 k2 + 2 k3 + k4` in order, as the master's
//! Model Exchange integration and the identification's simulations always have (their recorded
//! results stay bit for bit what they were).

use nalgebra::SVector;

/// One RK4 step of dx/dt = f(t, x) from (t, x) with step h. Stack only.
#[inline]
pub fn rk4_step<const N: usize>(
    mut f: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let mut rk = Rk4::<[f64; N]>::on_stack();
    let mut g = |t: f64, x: &[f64], dx: &mut [f64]| {
        dx.copy_from_slice(f(t, &SVector::from_column_slice(x)).as_slice());
        Ok::<(), std::convert::Infallible>(())
    };
    let Ok(()) = rk.stages(&mut g, t, x.as_slice(), h);
    let [k1, k2, k3, k4] = rk.k.map(SVector::from);
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// The stage derivatives and the stage state of one RK4 step, sized once for a state of fixed
/// length: no allocation per step.
#[derive(Clone, Debug)]
pub struct Rk4<S = Vec<f64>> {
    k: [S; 4],
    xs: S,
}

impl Rk4<Vec<f64>> {
    /// For a state of `n` components.
    pub fn new(n: usize) -> Self {
        Rk4 {
            k: std::array::from_fn(|_| vec![0.0; n]),
            xs: vec![0.0; n],
        }
    }
}

impl<const N: usize> Rk4<[f64; N]> {
    /// For a state of `N` components, on the stack.
    pub const fn on_stack() -> Self {
        Rk4 {
            k: [[0.0; N]; 4],
            xs: [0.0; N],
        }
    }
}

impl<S: AsMut<[f64]>> Rk4<S> {
    /// k1..k4 of the step from (t, x) over h; `f(t, x, dx)` writes dx/dt at (t, x) into `dx`.
    #[inline]
    fn stages<E>(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), E> {
        let half = 0.5 * h;
        let [k1, k2, k3, k4] = &mut self.k;
        let (k1, k2, k3, k4) = (k1.as_mut(), k2.as_mut(), k3.as_mut(), k4.as_mut());
        let xs = self.xs.as_mut();
        let n = x.len();
        assert!(
            k1.len() == n && xs.len() == n,
            "an RK4 of {} states used for {n}",
            xs.len()
        );
        f(t, x, k1)?;
        for j in 0..n {
            xs[j] = x[j] + half * k1[j];
        }
        f(t + half, xs, k2)?;
        for j in 0..n {
            xs[j] = x[j] + half * k2[j];
        }
        f(t + half, xs, k3)?;
        for j in 0..n {
            xs[j] = x[j] + h * k3[j];
        }
        f(t + h, xs, k4)
    }

    /// Writes into `d` the increment of one RK4 step of dx/dt = f(t, x) from (t, x) over h
    /// (x(t + h) is x + d). `f(t, x, dx)` writes dx/dt into `dx`; its error ends the step.
    #[inline]
    pub fn increment<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &[f64],
        h: f64,
        d: &mut [f64],
    ) -> Result<(), E> {
        self.stages(&mut f, t, x, h)?;
        let [k1, k2, k3, k4] = &mut self.k;
        let (k1, k2, k3, k4) = (k1.as_mut(), k2.as_mut(), k3.as_mut(), k4.as_mut());
        for j in 0..x.len() {
            d[j] = h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        Ok(())
    }

    /// One RK4 step of dx/dt = f(t, x) from (t, x) over h, in place: x becomes x(t + h).
    #[inline]
    pub fn step<E>(
        &mut self,
        mut f: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<(), E> {
        self.stages(&mut f, t, x, h)?;
        let [k1, k2, k3, k4] = &mut self.k;
        let (k1, k2, k3, k4) = (k1.as_mut(), k2.as_mut(), k3.as_mut(), k4.as_mut());
        for j in 0..x.len() {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn fourth_order_on_exponential_growth() {
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = Vector1::new(1.0);
            for k in 0..n {
                x = rk4_step(|_, x| *x, k as f64 * h, &x, h);
            }
            (x[0] - 1f64.exp()).abs()
        };
        let ratio = err(10) / err(20);
        assert!((ratio - 16.0).abs() < 1.5, "ratio {ratio}");
    }

    #[test]
    fn the_slice_step_is_fourth_order_and_its_increment() {
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut rk = Rk4::new(2);
            // x'' = -x from (1, 0): cos t.
            let f = |_: f64, x: &[f64], dx: &mut [f64]| {
                dx[0] = x[1];
                dx[1] = -x[0];
                Ok::<(), ()>(())
            };
            let mut x = [1.0, 0.0];
            for k in 0..n {
                let mut d = [0.0; 2];
                rk.increment(f, k as f64 * h, &x, h, &mut d).unwrap();
                let before = x;
                rk.step(f, k as f64 * h, &mut x, h).unwrap();
                assert_eq!(x, [before[0] + d[0], before[1] + d[1]]);
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = err(10) / err(20);
        assert!((ratio - 16.0).abs() < 1.5, "ratio {ratio}");
    }

    #[test]
    fn a_failed_derivative_ends_the_step() {
        let mut rk = Rk4::new(1);
        let mut calls = 0;
        let mut x = [1.0];
        let e = rk.step(
            |_, _, _| {
                calls += 1;
                if calls == 2 {
                    Err("stage 2")
                } else {
                    Ok(())
                }
            },
            0.0,
            &mut x,
            0.1,
        );
        assert_eq!(e, Err("stage 2"));
        assert_eq!((calls, x), (2, [1.0]));
    }
}
