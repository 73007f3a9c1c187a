//! Forward sensitivities of a planar sub-model: the derivatives of its outputs with respect to the
//! initial state and to the parameters, integrated alongside the state in the same steps, so one
//! simulation gives the outputs and their Jacobian (docs/IDENTIFICATION.md, "Speed").
//!
//! For a vertical plane every sensitivity column s = dx/dtheta obeys s' = A(x) s + f_theta(x), with
//! A = df/dx as in `Plant::plane_partials` and f_theta the parameter partials of eq. 5 derived below,
//! and is advanced by the same RK4 stages as the state. RK4 applied to the state and its
//! variational equation together is exactly the derivative of the RK4 map itself, so these are the
//! derivatives of what [`crate::plane_simulation::simulate`] computes (up to rounding), not of the
//! continuous model. The heading plane's exact double integration is linear in its initial state
//! and in Q_z G_z, and is differentiated the same way. The state itself follows the very operations
//! of `simulate`, so the outputs agree with it bit for bit.

use std::convert::Infallible;

use crate::param::Param;
use crate::plane::{PlaneModel, CHANNELS};
use crate::plane_simulation::{outputs, InputSteps};
use ballbot_model::model::dynamics::{coulomb, coulomb_slope, Plant};
use ballbot_model::sim::Rk4;
use nalgebra::Vector2;

/// What a sensitivity column differentiates by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Initial-state component i of the plane's state.
    State(usize),
    /// A model parameter (a column of zeros if the plane does not depend on it).
    Parameter(Param),
}

/// Output sensitivities of one simulation: for channel c and column j, d y_c[k] / d direction_j
/// for every sample k.
#[derive(Clone, Debug, Default)]
pub struct OutputSensitivities {
    samples: usize,
    columns: usize,
    /// Channel-major, then column, then sample.
    values: Vec<f64>,
}

impl OutputSensitivities {
    fn reset(&mut self, samples: usize, columns: usize) {
        self.samples = samples;
        self.columns = columns;
        self.values.clear();
        self.values.resize(CHANNELS * columns * samples, 0.0);
    }

    pub fn samples(&self) -> usize {
        self.samples
    }

    pub fn columns(&self) -> usize {
        self.columns
    }

    /// d y_c / d direction_j over the samples.
    pub fn series(&self, c: usize, j: usize) -> &[f64] {
        let start = (c * self.columns + j) * self.samples;
        &self.values[start..start + self.samples]
    }

    fn set(&mut self, c: usize, j: usize, k: usize, v: f64) {
        self.values[(c * self.columns + j) * self.samples + k] = v;
    }
}

/// The mass-matrix constants of eq. 2 that the parameter partials need (those of `Plant`, which
/// keeps them private) and the geometry ratios of dM/dq and dr/dq, computed once per simulation
/// (no division in the inner loop).
#[derive(Clone, Copy)]
struct MassConstants {
    m11: f64,
    m22: f64,
    m12_wheel: f64,
    mbl: f64,
    /// 1 / r_k^2, 1 / r_w^2, r_k / r_w^2, r_k^2 / r_w^2, 1 / r_w, r_k / r_w.
    inv_rk2: f64,
    inv_rw2: f64,
    rk_rw2: f64,
    rk2_rw2: f64,
    inv_rw: f64,
    rk_rw: f64,
}

impl MassConstants {
    fn new(plant: &Plant) -> Self {
        let p = &plant.p;
        let rw2 = p.r_w * p.r_w;
        MassConstants {
            m11: p.j_k / (p.r_k * p.r_k) + p.j_w / rw2 + p.m_k + p.m_b,
            m22: p.j_b + p.m_b * p.l * p.l + p.j_w * p.r_k * p.r_k / rw2,
            m12_wheel: p.j_w * p.r_k / rw2,
            mbl: p.m_b * p.l,
            inv_rk2: 1.0 / (p.r_k * p.r_k),
            inv_rw2: 1.0 / rw2,
            rk_rw2: p.r_k / rw2,
            rk2_rw2: p.r_k * p.r_k / rw2,
            inv_rw: 1.0 / p.r_w,
            rk_rw: p.r_k / p.r_w,
        }
    }
}

/// The state-dependent part of M(theta) at one RK4 stage, shared by all parameter columns.
#[derive(Clone, Copy)]
struct StageGeometry {
    sin: f64,
    cos: f64,
    m12: f64,
    inv_det: f64,
}

/// The accelerations of a vertical plane at one RK4 stage with their state partials (the
/// columns of A) and the geometry the parameter partials reuse: one sin_cos per stage.
struct StageDerivatives {
    /// [pos'', theta''], bit for bit `Plant::plane_accel`.
    qdd: Vector2<f64>,
    d_theta: Vector2<f64>,
    d_omega: Vector2<f64>,
    d_vel: Vector2<f64>,
    geo: StageGeometry,
}

/// `Plant::plane_accel` (no push force) with `Plant::plane_partials`' state derivatives. The
/// accelerations repeat `plane_accel`'s operations in its order so that the state stays that of
/// `plane_simulation::simulate` (checked by a test); the partials multiply by 1 / det instead of
/// dividing.
#[inline]
fn stage_derivatives(
    plant: &Plant,
    mc: &MassConstants,
    th: f64,
    om: f64,
    v: f64,
    tau: f64,
) -> StageDerivatives {
    let p = &plant.p;
    let force = 0.0;
    let (s, c) = th.sin_cos();
    let d_ball = p.b_vk * v + coulomb(p.d_k, v, p.coulomb_speed);
    let d_body = p.b_r * om + coulomb(p.d_r, om, p.coulomb_speed);
    let r0 = tau / p.r_w + mc.mbl * s * om * om - d_ball + force;
    let r1 = -p.r_k / p.r_w * tau + mc.mbl * p.g * s - d_body + force * p.l * c;
    let m12 = mc.mbl * c - mc.m12_wheel;
    let det = mc.m11 * mc.m22 - m12 * m12;
    let qdd = Vector2::new(
        (mc.m22 * r0 - m12 * r1) / det,
        (mc.m11 * r1 - m12 * r0) / det,
    );
    let inv_det = 1.0 / det;
    let minv = |w0: f64, w1: f64| {
        Vector2::new(
            (mc.m22 * w0 - m12 * w1) * inv_det,
            (mc.m11 * w1 - m12 * w0) * inv_det,
        )
    };
    // dM/dth qdd = [-mbl s qdd1, -mbl s qdd0]; dr/dth, dr/dom, dr/dv of eq. 5.
    let d_theta = minv(
        mc.mbl * c * om * om + mc.mbl * s * qdd[1],
        mc.mbl * p.g * c - force * p.l * s + mc.mbl * s * qdd[0],
    );
    let d_omega = minv(
        2.0 * mc.mbl * s * om,
        -(p.b_r + coulomb_slope(p.d_r, om, p.coulomb_speed)),
    );
    let d_vel = minv(-(p.b_vk + coulomb_slope(p.d_k, v, p.coulomb_speed)), 0.0);
    StageDerivatives {
        qdd,
        d_theta,
        d_omega,
        d_vel,
        geo: StageGeometry {
            sin: s,
            cos: c,
            m12,
            inv_det,
        },
    }
}

/// d [pos'', theta''] / d q at one state of a vertical plane, by d(M^-1 r)/dq = M^-1 (dr/dq -
/// dM/dq qdd) with M, r of eq. 2-5 (no push force in the identification experiments).
#[allow(clippy::too_many_arguments)]
#[inline]
fn parameter_partial(
    plant: &Plant,
    mc: &MassConstants,
    geo: &StageGeometry,
    q: Param,
    gain: Param,
    om: f64,
    v: f64,
    u: f64,
    qdd: &Vector2<f64>,
) -> Vector2<f64> {
    let p = &plant.p;
    let StageGeometry {
        sin,
        cos,
        m12,
        inv_det,
    } = *geo;
    // dM/dq qdd with dM = [[d11, d12], [d12, d22]].
    let dm =
        |d11: f64, d12: f64, d22: f64| (d11 * qdd[0] + d12 * qdd[1], d12 * qdd[0] + d22 * qdd[1]);
    let (r0, r1, (a0, a1)) = match q {
        Param::Jk => (0.0, 0.0, dm(mc.inv_rk2, 0.0, 0.0)),
        Param::Jb => (0.0, 0.0, dm(0.0, 0.0, 1.0)),
        Param::Jw => (0.0, 0.0, dm(mc.inv_rw2, -mc.rk_rw2, mc.rk2_rw2)),
        Param::Bvk => (-v, 0.0, (0.0, 0.0)),
        Param::L => (
            p.m_b * sin * om * om,
            p.m_b * p.g * sin,
            dm(0.0, p.m_b * cos, 2.0 * p.m_b * p.l),
        ),
        g if g == gain => (u * mc.inv_rw, -mc.rk_rw * u, (0.0, 0.0)),
        _ => return Vector2::zeros(),
    };
    let (w0, w1) = (r0 - a0, r1 - a1);
    Vector2::new(
        (mc.m22 * w0 - m12 * w1) * inv_det,
        (mc.m11 * w1 - m12 * w0) * inv_det,
    )
}

/// Sensitivity columns integrated together (the state plus all nine parameters fit in one pass);
/// more directions are done in several passes over the same state trajectory.
const MAX_COLUMNS: usize = 13;

/// Re-simulates one plane like [`crate::plane_simulation::simulate`] (same arguments, same
/// outputs into `out`) and writes the output sensitivities to `directions` into `sens`. Returns
/// false if the state became non-finite.
#[allow(clippy::too_many_arguments)]
pub fn simulate_with_sensitivities(
    plant: &Plant,
    plane: PlaneModel,
    x0: &[f64],
    input: InputSteps,
    substeps: usize,
    directions: &[Direction],
    out: &mut [Vec<f64>; CHANNELS],
    sens: &mut OutputSensitivities,
) -> bool {
    let samples = input.u.len() / input.steps.max(1);
    sens.reset(samples, directions.len());
    let mut ok = true;
    let mut first = 0;
    loop {
        let cols = (directions.len() - first).min(MAX_COLUMNS);
        let dirs = &directions[first..first + cols];
        // Fixed column counts let the compiler unroll the column loops: the inner fit's four
        // initial-state columns, those plus a vertical plane's six parameters, or all.
        ok &= match cols {
            0..=4 => {
                simulate_columns::<4, 20>(plant, plane, x0, input, substeps, dirs, first, out, sens)
            }
            5..=10 => simulate_columns::<10, 44>(
                plant, plane, x0, input, substeps, dirs, first, out, sens,
            ),
            _ => simulate_columns::<MAX_COLUMNS, { 4 * (MAX_COLUMNS + 1) }>(
                plant, plane, x0, input, substeps, dirs, first, out, sens,
            ),
        };
        first += cols;
        if first >= directions.len() {
            break ok;
        }
    }
}

/// [`simulate_with_sensitivities`] for at most N directions, written to the columns from `first`
/// on (the columns beyond the directions are integrated as zeros and not written). M is the length
/// of the state with its N sensitivity columns, 4 (N + 1).
#[allow(clippy::too_many_arguments)]
fn simulate_columns<const N: usize, const M: usize>(
    plant: &Plant,
    plane: PlaneModel,
    x0: &[f64],
    input: InputSteps,
    substeps: usize,
    directions: &[Direction],
    first: usize,
    out: &mut [Vec<f64>; CHANNELS],
    sens: &mut OutputSensitivities,
) -> bool {
    let InputSteps { u, steps, dt } = input;
    let steps = steps.max(1);
    let samples = u.len() / steps;
    let cols = directions.len().min(N);
    for o in out.iter_mut() {
        o.clear();
        o.reserve(samples);
    }
    let p = &plant.p;
    let mut x = [0.0; 4];
    for (xi, v) in x.iter_mut().zip(x0) {
        *xi = *v;
    }
    // Column j of the state sensitivity, initially the unit vector of its initial-state component.
    let mut s = [[0.0; 4]; N];
    let mut params = [None; N];
    for (j, d) in directions.iter().take(cols).enumerate() {
        match *d {
            Direction::State(i) if i < plane.n_states() => s[j][i] = 1.0,
            Direction::Parameter(q) if plane.depends_on(q) => params[j] = Some(q),
            _ => {}
        }
    }
    let mc = MassConstants::new(plant);
    let gain = plane.gain();
    let mut rk = Rk4::<[f64; M]>::on_stack();
    let h_in = dt / steps as f64;
    for (k, uk) in u.chunks_exact(steps).enumerate() {
        let y = outputs(p, plane, &x);
        for c in 0..CHANNELS {
            out[c].push(y[c]);
        }
        for (j, sj) in s[..cols].iter().enumerate() {
            let (d0, d1, d2) = match plane {
                PlaneModel::Heading => (sj[0], sj[1], mc.rk_rw * sj[0]),
                _ => (sj[0], sj[1], (sj[2] - p.r_k * sj[0]) * mc.inv_rw),
            };
            sens.set(0, first + j, k, d0);
            sens.set(1, first + j, k, d1);
            sens.set(2, first + j, k, d2);
        }
        match plane {
            PlaneModel::Yz | PlaneModel::Xz => {
                let g = gain.get(p);
                let n = substeps.max(1).div_ceil(steps);
                let h = h_in / n as f64;
                for &uj in uk {
                    let tau = g * uj;
                    for _ in 0..n {
                        rk4_with_sensitivities(
                            plant, &mc, gain, tau, uj, h, &params, &mut x, &mut s, &mut rk,
                        );
                    }
                }
            }
            PlaneModel::Heading => {
                for &uj in uk {
                    let acc = p.q_z * p.g_z * uj;
                    x[0] += x[1] * h_in + 0.5 * acc * h_in * h_in;
                    x[1] += acc * h_in;
                    for (sj, q) in s[..cols].iter_mut().zip(&params) {
                        let dacc = match q {
                            Some(Param::Gz) => p.q_z * uj,
                            Some(Param::Qz) => p.g_z * uj,
                            _ => 0.0,
                        };
                        sj[0] += sj[1] * h_in + 0.5 * dacc * h_in * h_in;
                        sj[1] += dacc * h_in;
                    }
                }
            }
        }
        if !x.iter().all(|v| v.is_finite()) {
            return false;
        }
    }
    true
}

/// One RK4 step of a vertical plane's state and N sensitivity columns: the state and the columns
/// as one state of M = 4 (N + 1) components through the model's RK4, so the state's arithmetic is
/// that of `plane_simulation::simulate`, operation for operation.
#[allow(clippy::too_many_arguments)]
#[inline]
fn rk4_with_sensitivities<const N: usize, const M: usize>(
    plant: &Plant,
    mc: &MassConstants,
    gain: Param,
    tau: f64,
    u: f64,
    h: f64,
    params: &[Option<Param>; N],
    x: &mut [f64; 4],
    s: &mut [[f64; 4]; N],
    rk: &mut Rk4<[f64; M]>,
) {
    const { assert!(M == 4 * (N + 1)) };
    let mut z = [0.0; M];
    z[..4].copy_from_slice(x);
    for (zj, sj) in z[4..].chunks_exact_mut(4).zip(s.iter()) {
        zj.copy_from_slice(sj);
    }
    let f = |_: f64, z: &[f64], dz: &mut [f64]| {
        let pp = stage_derivatives(plant, mc, z[0], z[1], z[3], tau);
        let a = pp.qdd;
        dz[..4].copy_from_slice(&[z[1], a[1], z[3], a[0]]);
        let columns = z[4..].chunks_exact(4).zip(dz[4..].chunks_exact_mut(4));
        for ((sj, dsj), q) in columns.zip(params) {
            let mut f = [
                sj[1],
                pp.d_theta[1] * sj[0] + pp.d_omega[1] * sj[1] + pp.d_vel[1] * sj[3],
                sj[3],
                pp.d_theta[0] * sj[0] + pp.d_omega[0] * sj[1] + pp.d_vel[0] * sj[3],
            ];
            if let Some(q) = *q {
                let d = parameter_partial(plant, mc, &pp.geo, q, gain, z[1], z[3], u, &a);
                f[1] += d[1];
                f[3] += d[0];
            }
            dsj.copy_from_slice(&f);
        }
        Ok::<(), Infallible>(())
    };
    let Ok(()) = rk.step(f, 0.0, &mut z, h);
    x.copy_from_slice(&z[..4]);
    for (sj, zj) in s.iter_mut().zip(z[4..].chunks_exact(4)) {
        sj.copy_from_slice(zj);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plane_simulation::simulate;
    use ballbot_model::model::Params;

    fn input(n: usize, steps: usize) -> Vec<f64> {
        // A few rad/s2 of a two-tone excitation, as the multisine drives the wheels.
        (0..n * steps)
            .map(|i| {
                let t = i as f64 * 0.008 / steps as f64;
                30.0 * (6.0 * t).sin() + 12.0 * (17.0 * t).cos()
            })
            .collect()
    }

    fn all_directions(plane: PlaneModel) -> Vec<Direction> {
        (0..plane.n_states())
            .map(Direction::State)
            .chain(Param::ALL.into_iter().map(Direction::Parameter))
            .collect()
    }

    /// Outputs of `simulate` from `x0` at `p`.
    fn outputs_at(
        p: &Params,
        plane: PlaneModel,
        x0: &[f64],
        u: &[f64],
        steps: usize,
    ) -> [Vec<f64>; 3] {
        let mut out: [Vec<f64>; 3] = Default::default();
        let input = InputSteps {
            u,
            steps,
            dt: 0.008,
        };
        assert!(simulate(&Plant::new(p), plane, x0, input, 2, &mut out));
        out
    }

    #[test]
    fn outputs_are_those_of_simulate_bit_for_bit() {
        // Also with Pham's Coulomb friction, which the defaults leave out.
        let coulomb = Params {
            d_k: 0.8,
            d_r: 0.05,
            ..Params::default()
        };
        for (p, plane, steps) in [
            (Params::default(), PlaneModel::Yz, 1),
            (Params::default(), PlaneModel::Xz, 8),
            (Params::default(), PlaneModel::Heading, 8),
            (coulomb, PlaneModel::Yz, 1),
        ] {
            let u = input(250, steps);
            let x0 = [0.01, -0.05, 0.02, 0.1];
            let expect = outputs_at(&p, plane, &x0[..plane.n_states()], &u, steps);
            let mut out: [Vec<f64>; 3] = Default::default();
            let mut sens = OutputSensitivities::default();
            let input = InputSteps {
                u: &u,
                steps,
                dt: 0.008,
            };
            let dirs = all_directions(plane);
            assert!(simulate_with_sensitivities(
                &Plant::new(&p),
                plane,
                &x0[..plane.n_states()],
                input,
                2,
                &dirs,
                &mut out,
                &mut sens
            ));
            assert_eq!(out, expect, "{plane:?}");
        }
    }

    /// More directions than one pass integrates: the same columns as one at a time.
    #[test]
    fn many_directions_in_several_passes() {
        let p = Params::default();
        let plant = Plant::new(&p);
        let u = input(100, 1);
        let input = InputSteps {
            u: &u,
            steps: 1,
            dt: 0.008,
        };
        let x0 = [0.01, -0.05, 0.02, 0.1];
        let mut dirs = all_directions(PlaneModel::Yz);
        dirs.extend(all_directions(PlaneModel::Yz).into_iter().rev());
        let mut out: [Vec<f64>; 3] = Default::default();
        let mut many = OutputSensitivities::default();
        assert!(simulate_with_sensitivities(
            &plant,
            PlaneModel::Yz,
            &x0,
            input,
            2,
            &dirs,
            &mut out,
            &mut many
        ));
        assert_eq!(many.columns(), 26);
        for (j, d) in dirs.iter().enumerate() {
            let mut one = OutputSensitivities::default();
            assert!(simulate_with_sensitivities(
                &plant,
                PlaneModel::Yz,
                &x0,
                input,
                2,
                &[*d],
                &mut out,
                &mut one
            ));
            for c in 0..CHANNELS {
                assert_eq!(many.series(c, j), one.series(c, 0), "{d:?}");
            }
        }
    }

    /// Every column against central differences of `simulate` (relative 1e-6 of the column's
    /// largest value), for both input models, and zero where the plane does not depend on it.
    #[test]
    fn sensitivities_match_central_differences() {
        let p = Params::default();
        for (plane, steps) in [
            (PlaneModel::Yz, 1),
            (PlaneModel::Xz, 8),
            (PlaneModel::Heading, 1),
        ] {
            let nx = plane.n_states();
            let u = input(250, steps);
            let x0 = [0.01, -0.05, 0.02, 0.1];
            let dirs = all_directions(plane);
            let mut out: [Vec<f64>; 3] = Default::default();
            let mut sens = OutputSensitivities::default();
            let input = InputSteps {
                u: &u,
                steps,
                dt: 0.008,
            };
            assert!(simulate_with_sensitivities(
                &Plant::new(&p),
                plane,
                &x0[..nx],
                input,
                2,
                &dirs,
                &mut out,
                &mut sens
            ));
            for (j, d) in dirs.iter().enumerate() {
                let (plus, minus, h) = match *d {
                    Direction::State(i) => {
                        let h = 1e-6;
                        let (mut a, mut b) = (x0, x0);
                        a[i] += h;
                        b[i] -= h;
                        (
                            outputs_at(&p, plane, &a[..nx], &u, steps),
                            outputs_at(&p, plane, &b[..nx], &u, steps),
                            h,
                        )
                    }
                    Direction::Parameter(q) => {
                        let v = q.get(&p);
                        let h = 1e-6 * v;
                        let (mut a, mut b) = (p, p);
                        q.set(&mut a, v + h);
                        q.set(&mut b, v - h);
                        (
                            outputs_at(&a, plane, &x0[..nx], &u, steps),
                            outputs_at(&b, plane, &x0[..nx], &u, steps),
                            h,
                        )
                    }
                };
                for c in 0..CHANNELS {
                    let an = sens.series(c, j);
                    let fd: Vec<f64> = (0..an.len())
                        .map(|k| (plus[c][k] - minus[c][k]) / (2.0 * h))
                        .collect();
                    let scale = fd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    if let Direction::Parameter(q) = *d {
                        if !plane.depends_on(q) {
                            assert!(an.iter().all(|v| *v == 0.0), "{plane:?} {q:?}");
                            assert_eq!(scale, 0.0, "{plane:?} {q:?}");
                            continue;
                        }
                    }
                    let err = an
                        .iter()
                        .zip(&fd)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                    // A column without response (the position does not move the tilt) must be
                    // exactly zero on both sides.
                    assert!(
                        err <= 1e-6 * scale,
                        "{plane:?} {d:?} channel {c}: error {err:e} of {scale:e}"
                    );
                }
            }
        }
    }
}
