//! Re-simulation of a planar sub-model from recorded inputs: RK4 for a vertical plane (eq. 5),
//! exact double integration for the heading (eq. 7), and the measured outputs of a state.

use std::convert::Infallible;

use crate::plane::{PlaneModel, CHANNELS};
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::Params;
use ballbot_model::sim::Rk4;

/// Advances a plane's state `x` (first `plane.n_states()` entries used) over one sample interval
/// `dt` whose input steps are `u` (each held over dt / u.len()), by `substeps` RK4 steps per
/// interval, rounded up to a whole number per input step (the heading plane is integrated
/// exactly).
pub fn step(
    plant: &Plant,
    plane: PlaneModel,
    x: &mut [f64; 4],
    u: &[f64],
    dt: f64,
    substeps: usize,
) {
    step_with_shifted_position(plant, plane, x, None, u, dt, substeps);
}

/// [`step`], also advancing `shifted`, the position of a copy of the vertical plane's state that
/// differs from `x` only in its position. The position enters no derivative, so that copy's tilt,
/// rates and position increments are those of `x`: it takes the same increments, which gives bit
/// for bit what a separate simulation of the copy would.
fn step_with_shifted_position(
    plant: &Plant,
    plane: PlaneModel,
    x: &mut [f64; 4],
    mut shifted: Option<&mut f64>,
    u: &[f64],
    dt: f64,
    substeps: usize,
) {
    let p = &plant.p;
    let h_in = dt / u.len().max(1) as f64;
    let mut rk = Rk4::<[f64; 4]>::on_stack();
    match plane {
        PlaneModel::Yz | PlaneModel::Xz => {
            let g = if plane == PlaneModel::Yz {
                p.g_x
            } else {
                p.g_y
            };
            let n = substeps.max(1).div_ceil(u.len().max(1));
            let h = h_in / n as f64;
            for &uj in u {
                let tau = g * uj;
                // [theta, omega, pos, vel]' = [omega, theta'', vel, pos''].
                let f = |_: f64, x: &[f64], dx: &mut [f64]| {
                    let a = plant.plane_accel(x[0], x[1], x[3], tau, 0.0);
                    dx.copy_from_slice(&[x[1], a[1], x[3], a[0]]);
                    Ok::<(), Infallible>(())
                };
                for _ in 0..n {
                    let mut d = [0.0; 4];
                    let Ok(()) = rk.increment(f, 0.0, &x[..], h, &mut d);
                    for i in 0..4 {
                        x[i] += d[i];
                    }
                    if let Some(s) = shifted.as_deref_mut() {
                        *s += d[2];
                    }
                }
            }
        }
        PlaneModel::Heading => {
            // Eq. 7 with the input factor of `Plant::derivatives`: theta_z'' = Q_z G_z psi_ddot_z;
            // a constant acceleration over an input step integrates exactly.
            for &uj in u {
                let acc = p.q_z * p.g_z * uj;
                x[0] += x[1] * h_in + 0.5 * acc * h_in * h_in;
                x[1] += acc * h_in;
            }
        }
    }
}

/// The outputs [theta, omega, psi_v] of a plane's state.
pub fn outputs(p: &Params, plane: PlaneModel, x: &[f64; 4]) -> [f64; CHANNELS] {
    match plane {
        PlaneModel::Heading => [x[0], x[1], p.r_k / p.r_w * x[0]],
        _ => [x[0], x[1], (x[2] - p.r_k * x[0]) / p.r_w],
    }
}

/// Input steps of consecutive samples: `steps` values per sample interval of `dt` seconds.
#[derive(Clone, Copy, Debug)]
pub struct InputSteps<'a> {
    pub u: &'a [f64],
    pub steps: usize,
    pub dt: f64,
}

impl<'a> InputSteps<'a> {
    /// One value per sample.
    pub fn held(u: &'a [f64], dt: f64) -> Self {
        InputSteps { u, steps: 1, dt }
    }
}

/// Re-simulates one plane from `x0` (length `plane.n_states()`) over the samples of `input`,
/// writing the three outputs of each sample into `out[c][k]`; `substeps` RK4 steps per sample
/// interval (see [`step`]). Output k is taken at t_k, before the inputs of sample k act. Returns
/// false if the state became non-finite.
pub fn simulate(
    plant: &Plant,
    plane: PlaneModel,
    x0: &[f64],
    input: InputSteps,
    substeps: usize,
    out: &mut [Vec<f64>; CHANNELS],
) -> bool {
    let InputSteps { u, steps, dt } = input;
    let steps = steps.max(1);
    for o in out.iter_mut() {
        o.clear();
        o.reserve(u.len() / steps);
    }
    let mut x = [0.0; 4];
    for (xi, v) in x.iter_mut().zip(x0) {
        *xi = *v;
    }
    for uk in u.chunks_exact(steps) {
        let y = outputs(&plant.p, plane, &x);
        for c in 0..CHANNELS {
            out[c].push(y[c]);
        }
        step(plant, plane, &mut x, uk, dt, substeps);
        if !x.iter().all(|v| v.is_finite()) {
            return false;
        }
    }
    true
}

/// [`simulate`] of a vertical plane from `x0`, and the wheel angle psi_v of the same simulation
/// from `x0` with its position moved by `shift` (for a finite difference by the initial
/// position at the cost of one simulation), into `psi_shifted`. The first result is
/// [`simulate`]'s, the second whether the shifted simulation stayed finite; both outputs are those
/// of separate simulations bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn simulate_shifted_position(
    plant: &Plant,
    plane: PlaneModel,
    x0: &[f64],
    input: InputSteps,
    substeps: usize,
    shift: f64,
    out: &mut [Vec<f64>; CHANNELS],
    psi_shifted: &mut Vec<f64>,
) -> (bool, bool) {
    let InputSteps { u, steps, dt } = input;
    let steps = steps.max(1);
    for o in out.iter_mut().chain(std::iter::once(&mut *psi_shifted)) {
        o.clear();
        o.reserve(u.len() / steps);
    }
    let mut x = [0.0; 4];
    for (xi, v) in x.iter_mut().zip(x0) {
        *xi = *v;
    }
    let mut xs = x;
    xs[2] += shift;
    let mut pos = xs[2];
    let mut shifted_ok = true;
    for uk in u.chunks_exact(steps) {
        let y = outputs(&plant.p, plane, &x);
        for c in 0..CHANNELS {
            out[c].push(y[c]);
        }
        xs[2] = pos;
        if shifted_ok {
            psi_shifted.push(outputs(&plant.p, plane, &xs)[2]);
        }
        step_with_shifted_position(plant, plane, &mut x, Some(&mut pos), uk, dt, substeps);
        xs = x;
        shifted_ok &= pos.is_finite();
        if !x.iter().all(|v| v.is_finite()) {
            return (false, false);
        }
    }
    (true, shifted_ok)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballbot_model::model::linear::vertical_plane;

    #[test]
    fn small_motion_follows_the_linear_model() {
        // Against eq. 25's A, B: one RK4-integrated step from a small state.
        let p = Params::default();
        let plant = Plant::new(&p);
        let (a, b) = vertical_plane(&p, p.g_x);
        let x0 = [1e-5, -2e-5, 0.0, 3e-5];
        let u = [1e-4, 1e-4];
        let dt = 1e-3;
        let mut out: [Vec<f64>; 3] = Default::default();
        assert!(simulate(
            &plant,
            PlaneModel::Yz,
            &x0,
            InputSteps::held(&u, dt),
            4,
            &mut out
        ));
        let x = nalgebra::Vector4::from(x0);
        let x1 = x + dt * (a * x + b * u[0]);
        assert!((out[0][1] - x1[0]).abs() < 1e-9);
        assert!((out[1][1] - x1[1]).abs() < 1e-8, "{} {}", out[1][1], x1[1]);
    }

    #[test]
    fn shifted_position_is_a_separate_simulation_bit_for_bit() {
        let p = Params::default();
        let plant = Plant::new(&p);
        let u: Vec<f64> = (0..2000).map(|i| 40.0 * (0.013 * i as f64).sin()).collect();
        for steps in [1, 8] {
            let input = InputSteps {
                u: &u,
                steps,
                dt: 0.008,
            };
            let x0 = [0.01, -0.02, 0.3, 0.05];
            let shift = 1e-6;
            let (mut out, mut psi) = (<[Vec<f64>; 3]>::default(), Vec::new());
            let ok = simulate_shifted_position(
                &plant,
                PlaneModel::Yz,
                &x0,
                input,
                2,
                shift,
                &mut out,
                &mut psi,
            );
            assert_eq!(ok, (true, true));
            let mut base: [Vec<f64>; 3] = Default::default();
            assert!(simulate(&plant, PlaneModel::Yz, &x0, input, 2, &mut base));
            assert_eq!(out, base);
            let mut xs = x0;
            xs[2] += shift;
            let mut moved: [Vec<f64>; 3] = Default::default();
            assert!(simulate(&plant, PlaneModel::Yz, &xs, input, 2, &mut moved));
            assert_eq!(psi, moved[2]);
            assert!(psi != base[2]);
        }
    }

    #[test]
    fn heading_is_exact_double_integration() {
        let p = Params::default();
        let plant = Plant::new(&p);
        let mut out: [Vec<f64>; 3] = Default::default();
        let u = vec![1.0; 101];
        assert!(simulate(
            &plant,
            PlaneModel::Heading,
            &[0.0, 0.0],
            InputSteps::held(&u, 0.01),
            1,
            &mut out
        ));
        let b = p.q_z * p.g_z;
        assert!((out[0][100] - 0.5 * b).abs() < 1e-12);
        assert!((out[1][100] - b).abs() < 1e-12);
        assert!((out[2][100] - p.r_k / p.r_w * 0.5 * b).abs() < 1e-12);
    }
}
