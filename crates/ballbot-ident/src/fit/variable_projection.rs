//! The residual function of the fit, with every segment's initial state eliminated inside it by
//! variable projection (Golub-Pereyra).
//!
//! A vertical plane is open-loop unstable (a pole at +3.6 rad/s), so one simulation of a whole
//! record from the measured inputs diverges from the data for any parameter error or noise. Every
//! segment therefore starts from its own initial state: for given parameters, up to three
//! Gauss-Newton steps (sensitivities by finite differences) fit the segment's initial state to its
//! data, starting from the filtered measurements; the outer problem sees only the physical
//! parameters. The inner fit must really converge: within 2 s the unstable mode grows 1300-fold,
//! so a small initial-state error drives the simulated body to large angles. With only two
//! Gauss-Newton steps on fixed sensitivities the inner fit stopped short of its optimum, and
//! parameters that make the model less unstable then fitted "better" than the true ones (a biased
//! local minimum in synthetic tests); re-linearizing fixed that.
//!
//! The Jacobian's sensitivities come from [`crate::plane_sensitivity`]: one simulation gives a
//! segment's residuals with their derivatives by the initial state and by the parameters. The
//! Jacobian of the projected residuals is Kaufman's, (I - P) dr/dp with P the
//! projection onto the initial-state directions at the fitted state: the derivative of the
//! residuals of a converged inner fit, without the terms of second order that the residuals
//! multiply. Segments are independent and computed on all cores (`parallel.rs`).

use super::options::FitOptions;
use super::parallel::{default_threads, map_in_order};
use super::segments::{Channels, Segment, SegmentedRecord};
use crate::filter::zero_phase_moving_average;
use crate::param::Param;
use crate::plane::{PlaneData, PlaneModel, CHANNELS};
use crate::plane_sensitivity::{simulate_with_sensitivities, Direction, OutputSensitivities};
use crate::plane_simulation::{simulate, simulate_shifted_position};
use crate::IdentError;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::Params;
use nalgebra::{DMatrix, DVector};

/// Computes the stacked, weighted residuals of all data sets for given parameters.
#[derive(Clone, Debug)]
pub struct Evaluator {
    sets: Vec<SegmentedRecord>,
    substeps: usize,
    filter_window: usize,
    /// Threads the segments are spread over (results do not depend on it).
    threads: usize,
}

/// Residual value that replaces a non-finite simulated sample (a simulation that blew up): large,
/// so LM rejects the step, yet finite, so it can carry on.
const BLOWN_UP: f64 = 1e4;

/// Scratch buffers of the segment simulation.
#[derive(Default)]
struct SimulationBuffers {
    sim: Channels,
    sens: OutputSensitivities,
    /// The wheel angle of the simulation with the initial position moved by the inner fit's
    /// step, and the errors that gives.
    psi_shifted: Vec<f64>,
    e_shifted: Vec<f64>,
}

/// The inner fit's finite-difference step in every initial-state component.
const STATE_STEP: f64 = 1e-6;

/// Index of the position in a vertical plane's state.
const POSITION: usize = 2;

/// The fitted initial state of every segment, data set after data set: where the residuals were
/// computed, so that their Jacobian there needs no new inner fit.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SegmentStates(Vec<[f64; 4]>);

impl Evaluator {
    /// Cuts every data set into segments of `opts.segment_seconds` (a remainder shorter than half a
    /// segment joins the last one) and filters the measurements.
    pub fn new(data: &[PlaneData], opts: &FitOptions) -> Result<Self, IdentError> {
        if data.is_empty() {
            return Err(IdentError::Options("identification: no data sets".into()));
        }
        if !(opts.segment_seconds.is_finite() && opts.segment_seconds > 0.0) {
            return Err(IdentError::Options(format!(
                "identification: segment length {} s must be positive",
                opts.segment_seconds
            )));
        }
        if opts.substeps == 0 {
            return Err(IdentError::Options(
                "identification: substeps must be at least 1".into(),
            ));
        }
        let sets = data
            .iter()
            .map(|d| SegmentedRecord::new(d, opts))
            .collect::<Result<_, _>>()?;
        Ok(Evaluator {
            sets,
            substeps: opts.substeps,
            filter_window: opts.filter_window,
            threads: default_threads(),
        })
    }

    /// The same evaluator on `threads` threads (at least one); the results are bit-identical
    /// whatever the number.
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads.max(1);
        self
    }

    /// The same data and segments without the smoothing filter.
    pub fn unfiltered(&self) -> Evaluator {
        Evaluator {
            filter_window: 1,
            sets: self.sets.iter().map(SegmentedRecord::unfiltered).collect(),
            substeps: self.substeps,
            threads: self.threads,
        }
    }

    /// Number of residuals.
    pub fn len(&self) -> usize {
        self.sets.iter().map(SegmentedRecord::residual_count).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of fitted initial-state values (segments times states).
    pub fn n_nuisance(&self) -> usize {
        self.sets
            .iter()
            .map(|s| s.segments.len() * s.data.plane.n_states())
            .sum()
    }

    pub fn planes(&self) -> Vec<PlaneModel> {
        self.sets.iter().map(|s| s.data.plane).collect()
    }

    /// Whether any data set depends on `q`.
    pub fn depends_on(&self, q: Param) -> bool {
        self.sets.iter().any(|s| s.data.plane.depends_on(q))
    }

    /// Every segment as (data set, segment) indices, in residual order.
    fn segment_index(&self) -> Vec<(usize, usize)> {
        self.sets
            .iter()
            .enumerate()
            .flat_map(|(i, set)| (0..set.segments.len()).map(move |g| (i, g)))
            .collect()
    }

    /// All residuals with the fitted initial state of every segment.
    pub(crate) fn residuals_with_states(&self, p: &Params) -> (Vec<f64>, SegmentStates) {
        let plant = Plant::new(p);
        let fits = map_in_order(&self.segment_index(), self.threads, |&(i, g)| {
            let set = &self.sets[i];
            let mut work = SimulationBuffers::default();
            self.fit_segment(set, &set.segments[g], &plant, &mut work)
        });
        let mut out = Vec::with_capacity(self.len());
        let mut states = Vec::with_capacity(fits.len());
        for (e, x) in fits {
            out.extend_from_slice(&e);
            states.push(x);
        }
        (out, SegmentStates(states))
    }

    /// All residuals, data set after data set, segment after segment, channel-major in a segment.
    pub fn residuals(&self, p: &Params) -> Vec<f64> {
        self.residuals_with_states(p).0
    }

    /// Simulated (filtered) outputs with fitted segment initial states, per data set and channel,
    /// for plots and fit measures.
    pub fn simulated(&self, p: &Params) -> Vec<(PlaneModel, Channels, Channels)> {
        let r = self.residuals(p);
        let mut res = Vec::new();
        let mut off = 0;
        for set in &self.sets {
            let mut sim: Channels = Default::default();
            let mut meas: Channels = Default::default();
            for seg in &set.segments {
                for c in 0..CHANNELS {
                    for k in 0..seg.len {
                        let m = seg.y[c][k];
                        meas[c].push(m);
                        sim[c].push(m + r[off + c * seg.len + k] * set.scale[c]);
                    }
                }
                off += CHANNELS * seg.len;
            }
            res.push((set.data.plane, meas, sim));
        }
        res
    }

    /// Initial-state guess of a segment from its filtered measurements.
    fn x0_guess(set: &SegmentedRecord, seg: &Segment, p: &Params) -> [f64; 4] {
        let y = &seg.start_values;
        match set.data.plane {
            PlaneModel::Heading => [y[0][0], y[1][0], 0.0, 0.0],
            _ => {
                let psi_dot = (y[2][1] - y[2][0]) / set.data.dt;
                [
                    y[0][0],
                    y[1][0],
                    p.r_w * y[2][0] + p.r_k * y[0][0],
                    p.r_w * psi_dot + p.r_k * y[1][0],
                ]
            }
        }
    }

    /// Weighted filtered residuals of one segment simulated from `x0`, into `e`.
    fn segment_error(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        plant: &Plant,
        x0: &[f64; 4],
        work: &mut SimulationBuffers,
        e: &mut Vec<f64>,
    ) {
        let d = &set.data;
        let u = d.inputs(seg.start, seg.len);
        let ok = simulate(plant, d.plane, x0, u, self.substeps, &mut work.sim);
        self.weigh(set, seg, ok, &work.sim, e);
    }

    /// [`Self::segment_error`] from `x0`, and for a vertical plane the errors from `x0` with its
    /// position moved by STATE_STEP into `work.e_shifted`, from the same simulation (the position
    /// enters no derivative: `plane_simulation::simulate_shifted_position`). Returns whether
    /// `work.e_shifted` holds them (not for the heading, or when a simulation failed: then the
    /// caller simulates the moved state itself).
    fn segment_error_and_shifted(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        plant: &Plant,
        x0: &[f64; 4],
        work: &mut SimulationBuffers,
        e: &mut Vec<f64>,
    ) -> bool {
        let d = &set.data;
        if d.plane == PlaneModel::Heading {
            self.segment_error(set, seg, plant, x0, work, e);
            return false;
        }
        let u = d.inputs(seg.start, seg.len);
        let (ok, shifted_ok) = simulate_shifted_position(
            plant,
            d.plane,
            x0,
            u,
            self.substeps,
            STATE_STEP,
            &mut work.sim,
            &mut work.psi_shifted,
        );
        self.weigh(set, seg, ok, &work.sim, e);
        if !(ok && shifted_ok) {
            return false;
        }
        // The moved simulation's tilt and rate are those of this one.
        std::mem::swap(&mut work.sim[2], &mut work.psi_shifted);
        let mut es = std::mem::take(&mut work.e_shifted);
        self.weigh(set, seg, true, &work.sim, &mut es);
        std::mem::swap(&mut work.sim[2], &mut work.psi_shifted);
        work.e_shifted = es;
        true
    }

    /// `e` = the weighted filtered errors of the simulated outputs `sim` (BLOWN_UP where the
    /// simulation failed or the error is not finite, clamped to +-BLOWN_UP).
    fn weigh(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        ok: bool,
        sim: &Channels,
        e: &mut Vec<f64>,
    ) {
        e.clear();
        for (c, sim_c) in sim.iter().enumerate() {
            if !ok || sim_c.len() != seg.len {
                e.extend(std::iter::repeat_n(BLOWN_UP, seg.len));
                continue;
            }
            let f = zero_phase_moving_average(sim_c, self.filter_window);
            e.extend(f.iter().zip(&seg.y[c]).map(|(s, m)| {
                let r = (s - m) / set.scale[c];
                if r.is_finite() {
                    r.clamp(-BLOWN_UP, BLOWN_UP)
                } else {
                    BLOWN_UP
                }
            }));
        }
    }

    /// Like [`Self::segment_error`], and `d` = the derivatives of `e` by `directions` (one column
    /// each; zero rows where `e` is clamped or the simulation failed, as a finite difference of
    /// the clamped residual would see them).
    #[allow(clippy::too_many_arguments)]
    fn segment_error_and_derivatives(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        plant: &Plant,
        x0: &[f64; 4],
        directions: &[Direction],
        work: &mut SimulationBuffers,
        e: &mut Vec<f64>,
        d: &mut DMatrix<f64>,
    ) {
        let data = &set.data;
        let u = data.inputs(seg.start, seg.len);
        let ok = simulate_with_sensitivities(
            plant,
            data.plane,
            x0,
            u,
            self.substeps,
            directions,
            &mut work.sim,
            &mut work.sens,
        );
        self.weigh(set, seg, ok, &work.sim, e);
        let m = e.len();
        *d = DMatrix::zeros(m, directions.len());
        if !ok || work.sens.samples() != seg.len {
            return;
        }
        for j in 0..directions.len() {
            let mut col = d.column_mut(j);
            for c in 0..CHANNELS {
                let f = zero_phase_moving_average(work.sens.series(c, j), self.filter_window);
                let rows = c * seg.len..(c + 1) * seg.len;
                for ((row, v), r) in rows.clone().zip(&f).zip(&e[rows]) {
                    let w = v / set.scale[c];
                    if r.abs() < BLOWN_UP && w.is_finite() {
                        col[row] = w;
                    }
                }
            }
        }
    }

    /// Variable projection for one segment: fit its initial state; its residuals and that state.
    ///
    /// Gauss-Newton from the measured guess: the sensitivities (finite differences with steps of
    /// 1e-6 in rad, rad/s, m, m/s) are computed at the first two iterates and reused for the third;
    /// a step that does not lower the segment's cost ends the iteration.
    ///
    /// The inner fit keeps its finite differences although [`crate::plane_sensitivity`] has the
    /// exact initial-state sensitivities: they define the residual function, whose value is the
    /// fit's result. On records at rounding level (a record of another plane, noise-free) the
    /// fixed absolute steps make the inner fit fail, so the outer fit runs to a bound and the run
    /// stops with what to check; exact sensitivities would fit the rounding noise instead.
    fn fit_segment(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        plant: &Plant,
        work: &mut SimulationBuffers,
    ) -> (Vec<f64>, [f64; 4]) {
        let nx = set.data.plane.n_states();
        let mut x = Self::x0_guess(set, seg, &plant.p);
        let mut e = Vec::new();
        // Whether work.e_shifted holds the errors at x with the position moved by STATE_STEP.
        let mut have_shifted = self.segment_error_and_shifted(set, seg, plant, &x, work, &mut e);
        let mut cost: f64 = e.iter().map(|v| v * v).sum();
        let m = e.len();
        let mut phi = DMatrix::zeros(m, nx);
        let mut ei = Vec::new();
        let mut trial = Vec::new();
        for it in 0..3 {
            if it < 2 {
                for i in 0..nx {
                    let h = STATE_STEP;
                    let pert = if i == POSITION && have_shifted {
                        &work.e_shifted
                    } else {
                        let mut xp = x;
                        xp[i] += h;
                        self.segment_error(set, seg, plant, &xp, work, &mut ei);
                        &ei
                    };
                    for r in 0..m {
                        phi[(r, i)] = (pert[r] - e[r]) / h;
                    }
                }
            }
            let g = phi.transpose() * DVector::from_column_slice(&e);
            let gram = phi.transpose() * &phi;
            let step = match gram.clone().cholesky() {
                Some(ch) => ch.solve(&g),
                None => match gram.pseudo_inverse(1e-12) {
                    Ok(pinv) => pinv * g,
                    Err(_) => break,
                },
            };
            if !step.iter().all(|v| v.is_finite()) {
                break;
            }
            let mut xn = x;
            for i in 0..nx {
                xn[i] -= step[i];
            }
            // The first trial, if accepted, is where the sensitivities are computed next.
            let shifted = if it == 0 {
                self.segment_error_and_shifted(set, seg, plant, &xn, work, &mut trial)
            } else {
                self.segment_error(set, seg, plant, &xn, work, &mut trial);
                false
            };
            let c: f64 = trial.iter().map(|v| v * v).sum();
            if c.is_nan() || c >= cost {
                break;
            }
            have_shifted = shifted;
            x = xn;
            cost = c;
            std::mem::swap(&mut e, &mut trial);
        }
        (e, x)
    }

    /// Jacobian of one segment's projected residuals by `params` (physical units) at its fitted
    /// initial state `x`: (I - P) dr/dp, P the projection onto the initial-state sensitivities.
    fn segment_jacobian(
        &self,
        set: &SegmentedRecord,
        seg: &Segment,
        plant: &Plant,
        x: &[f64; 4],
        params: &[Param],
        work: &mut SimulationBuffers,
    ) -> DMatrix<f64> {
        let plane = set.data.plane;
        let nx = plane.n_states();
        let used: Vec<usize> = (0..params.len())
            .filter(|&j| plane.depends_on(params[j]))
            .collect();
        let m = CHANNELS * seg.len;
        let mut jac = DMatrix::zeros(m, params.len());
        if used.is_empty() {
            return jac;
        }
        let directions: Vec<Direction> = (0..nx)
            .map(Direction::State)
            .chain(used.iter().map(|&j| Direction::Parameter(params[j])))
            .collect();
        let mut e = Vec::new();
        let mut d = DMatrix::zeros(0, 0);
        self.segment_error_and_derivatives(set, seg, plant, x, &directions, work, &mut e, &mut d);
        let phi = d.columns(0, nx);
        let dp = d.columns(nx, used.len());
        let gram = phi.transpose() * phi;
        let rhs = phi.transpose() * dp;
        let coef = match gram.clone().cholesky() {
            Some(ch) => ch.solve(&rhs),
            None => match gram.pseudo_inverse(1e-12) {
                Ok(pinv) => pinv * rhs,
                Err(_) => DMatrix::zeros(nx, used.len()),
            },
        };
        let projected = dp - phi * coef;
        for (k, &j) in used.iter().enumerate() {
            jac.set_column(j, &projected.column(k));
        }
        jac
    }

    /// Jacobian of the residuals by `params` (physical units) at the segment states `states`
    /// that [`Self::residuals_with_states`] returned for the same `p`.
    pub(crate) fn jacobian_at_states(
        &self,
        p: &Params,
        states: &SegmentStates,
        params: &[Param],
    ) -> DMatrix<f64> {
        let plant = Plant::new(p);
        let index = self.segment_index();
        assert_eq!(
            index.len(),
            states.0.len(),
            "segment states of another evaluator"
        );
        let items: Vec<((usize, usize), [f64; 4])> =
            index.into_iter().zip(states.0.iter().copied()).collect();
        let blocks = map_in_order(&items, self.threads, |&((i, g), x)| {
            let set = &self.sets[i];
            let mut work = SimulationBuffers::default();
            self.segment_jacobian(set, &set.segments[g], &plant, &x, params, &mut work)
        });
        let mut jac = DMatrix::zeros(self.len(), params.len());
        let mut row = 0;
        for b in blocks {
            jac.view_mut((row, 0), (b.nrows(), b.ncols())).copy_from(&b);
            row += b.nrows();
        }
        jac
    }

    /// Jacobian of the residuals with respect to p_j for each `q` in `params` (physical units),
    /// from the forward sensitivities (module doc).
    pub fn jacobian(&self, p: &Params, params: &[Param]) -> DMatrix<f64> {
        let (_, states) = self.residuals_with_states(p);
        self.jacobian_at_states(p, &states, params)
    }

    /// Jacobian of the residuals with respect to ln p_j for each `q` in `params`, i.e. the scaled
    /// sensitivity matrix.
    pub fn log_jacobian(&self, p: &Params, params: &[Param]) -> DMatrix<f64> {
        let mut jac = self.jacobian(p, params);
        for (j, &q) in params.iter().enumerate() {
            jac.column_mut(j).scale_mut(q.get(p));
        }
        jac
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{closed_loop_experiment, ExperimentConfig, SensorNoise};
    use crate::input::InputModel;

    /// Noise-free 10 s records of a vertical plane and the heading at the true parameters.
    fn data(truth: &Params, noise: SensorNoise) -> Vec<PlaneData> {
        [PlaneModel::Yz, PlaneModel::Heading]
            .into_iter()
            .map(|plane| {
                let cfg = ExperimentConfig::paper(plane, 5, 3, noise);
                let rec = closed_loop_experiment(truth, &cfg).unwrap();
                PlaneData::from_recording(&rec, plane, truth, &InputModel::Held).unwrap()
            })
            .collect()
    }

    /// Where the residuals vanish (noise-free data, true parameters) the projected Jacobian is the
    /// derivative of the residual function itself: it must match central differences of
    /// `residuals`, inner fits included, column by column. Seen: 2e-4 of the column at most, as
    /// far as the inner fit's three finite-difference Gauss-Newton steps stop from its optimum (with
    /// exact inner sensitivities it was 1e-6).
    #[test]
    fn jacobian_matches_central_differences_of_the_residuals() {
        let truth = Params::default();
        let ev =
            Evaluator::new(&data(&truth, SensorNoise::none()), &FitOptions::default()).unwrap();
        let params = [
            Param::Jk,
            Param::Jw,
            Param::Gx,
            Param::Bvk,
            Param::L,
            Param::Gz,
            Param::Gy,
        ];
        let jac = ev.jacobian(&truth, &params);
        for (j, &q) in params.iter().enumerate() {
            let v = q.get(&truth);
            let h = 1e-5 * v;
            let (mut pp, mut pm) = (truth, truth);
            q.set(&mut pp, v + h);
            q.set(&mut pm, v - h);
            let (a, b) = (ev.residuals(&pp), ev.residuals(&pm));
            let col = jac.column(j);
            let scale = col.amax();
            let err = (0..a.len())
                .map(|k| ((a[k] - b[k]) / (2.0 * h) - col[k]).abs())
                .fold(0.0, f64::max);
            if q == Param::Gy {
                // Neither plane depends on G_y.
                assert_eq!(scale, 0.0);
                assert!(a == b);
                continue;
            }
            assert!(scale > 0.0, "{q:?}");
            assert!(err < 1e-3 * scale, "{q:?}: error {err:e} of {scale:e}");
        }
    }

    /// Residuals, segment states and Jacobians are the same bits on one thread and on several.
    #[test]
    fn bit_identical_whatever_the_thread_count() {
        let truth = Params::default();
        let data = data(&truth, SensorNoise::realistic(2));
        let ev = Evaluator::new(&data, &FitOptions::default()).unwrap();
        let p = Params {
            j_w: 1.1 * truth.j_w,
            ..truth
        };
        let params = [Param::Jb, Param::Jw, Param::Gx, Param::Gz];
        let one = ev.clone().with_threads(1);
        let (r1, s1) = one.residuals_with_states(&p);
        let j1 = one.jacobian(&p, &params);
        for threads in [2, 5] {
            let many = ev.clone().with_threads(threads);
            let (r, s) = many.residuals_with_states(&p);
            assert!(r == r1 && s == s1, "{threads} threads");
            assert!(many.jacobian(&p, &params) == j1, "{threads} threads");
        }
    }
}
