//! The Levenberg-Marquardt adapter: the fit of eq. 17 as a `levenberg-marquardt` problem in the
//! reparametrized free parameters z (see [`super::bounds`]), and [`fit`], which checks its
//! arguments, runs LM and computes the statistics at the estimate.

use super::bounds::Bound;
use super::covariance::{correlation, covariance};
use super::options::FitOptions;
use super::progress::FitProgress;
use super::variable_projection::{Evaluator, SegmentStates};
use crate::param::Param;
use crate::IdentError;
use ballbot_model::model::Params;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use std::cell::{Cell, RefCell};

/// What the fit returns.
#[derive(Clone, Debug)]
pub struct FitResult {
    /// All parameters, the free ones at their estimates.
    pub params: Params,
    pub free: Vec<Param>,
    pub estimates: Vec<f64>,
    /// Standard errors of the estimates (physical units).
    pub std_errors: Vec<f64>,
    pub covariance: DMatrix<f64>,
    pub correlation: DMatrix<f64>,
    /// Residual variance sigma^2 of the unfiltered, weighted residuals.
    pub sigma2: f64,
    /// 0.5 * sum of squared (filtered, weighted) residuals at the start and at the end.
    pub cost_initial: f64,
    pub cost_final: f64,
    pub evaluations: usize,
    pub jacobians: usize,
    /// The LM termination reason.
    pub termination: String,
    pub converged: bool,
}

/// Residuals at the z they were computed for, with the segments' fitted initial states.
type Evaluation = (DVector<f64>, DVector<f64>, SegmentStates);

/// The fit as LM sees it: residuals as a function of z, the other parameters held at `base`.
struct BoundedProblem<'a> {
    ev: &'a Evaluator,
    base: Params,
    free: &'a [Param],
    bounds: &'a [Bound],
    z: DVector<f64>,
    /// Residuals at the z they were computed for, with the segments' fitted initial states (LM
    /// asks for the Jacobian where it has the residuals, so it needs no new inner fits).
    cache: RefCell<Option<Evaluation>>,
    jacobians: Cell<usize>,
    /// In a RefCell: LM calls the problem through `&self`.
    progress: RefCell<&'a mut dyn FnMut(FitProgress)>,
}

impl BoundedProblem<'_> {
    fn params_at(&self, z: &DVector<f64>) -> Params {
        let mut p = self.base;
        for (j, &q) in self.free.iter().enumerate() {
            q.set(&mut p, self.bounds[j].to_p(z[j]));
        }
        p
    }

    fn residuals_at(&self, z: &DVector<f64>) -> DVector<f64> {
        self.evaluate_at(z).0
    }

    /// Residuals and segment states at `z`, from the cache if they were computed there.
    fn evaluate_at(&self, z: &DVector<f64>) -> (DVector<f64>, SegmentStates) {
        if let Some((zc, rc, sc)) = &*self.cache.borrow() {
            if zc == z {
                return (rc.clone(), sc.clone());
            }
        }
        let (r, states) = self.ev.residuals_with_states(&self.params_at(z));
        let r = DVector::from_vec(r);
        *self.cache.borrow_mut() = Some((z.clone(), r.clone(), states.clone()));
        (r, states)
    }

    fn report(&self, event: FitProgress) {
        (self.progress.borrow_mut())(event);
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for BoundedProblem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.z.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.residuals_at(&self.z))
    }

    /// From the forward sensitivities in the physical parameters (see
    /// [`super::variable_projection`]), chained with dp/dz.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let (r0, states) = self.evaluate_at(&self.z);
        let p0 = self.params_at(&self.z);
        let mut jac = self.ev.jacobian_at_states(&p0, &states, self.free);
        for j in 0..self.free.len() {
            jac.column_mut(j).scale_mut(self.bounds[j].slope(self.z[j]));
        }
        let k = self.jacobians.get() + 1;
        self.jacobians.set(k);
        self.report(FitProgress::Iteration {
            jacobians: k,
            cost: 0.5 * r0.norm_squared(),
        });
        Some(jac)
    }
}

/// Refuses free parameters without bounds around their start or without data that depend on them.
fn check_arguments(
    ev: &Evaluator,
    start: &Params,
    free: &[Param],
    bounds: &[Bound],
) -> Result<(), IdentError> {
    if free.is_empty() {
        return Err(IdentError::Options(
            "identification: no free parameters".into(),
        ));
    }
    if free.len() != bounds.len() {
        return Err(IdentError::Options(format!(
            "identification: {} free parameters but {} bounds",
            free.len(),
            bounds.len()
        )));
    }
    for (&q, b) in free.iter().zip(bounds) {
        let v = q.get(start);
        if !(b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi) {
            return Err(IdentError::Options(format!(
                "identification: bounds [{}, {}] of {} are not an interval",
                b.lo,
                b.hi,
                q.name()
            )));
        }
        if !(v > b.lo && v < b.hi) {
            return Err(IdentError::Options(format!(
                "identification: initial {} = {v} is not inside its bounds [{}, {}]",
                q.name(),
                b.lo,
                b.hi
            )));
        }
        if !ev.depends_on(q) {
            return Err(IdentError::Options(format!(
                "identification: no data set depends on {} (planes: {:?})",
                q.name(),
                ev.planes()
            )));
        }
    }
    start
        .validate()
        .map_err(|e| IdentError::Options(e.to_string()))
}

/// Where LM ended, before the statistics.
struct Minimum {
    params: Params,
    cost_initial: f64,
    cost_final: f64,
    evaluations: usize,
    jacobians: usize,
    termination: String,
    converged: bool,
}

/// Runs LM on the `free` parameters (others held at `start`) within `bounds`.
fn minimize(
    ev: &Evaluator,
    start: &Params,
    free: &[Param],
    bounds: &[Bound],
    opts: &FitOptions,
    progress: &mut dyn FnMut(FitProgress),
) -> Result<Minimum, IdentError> {
    check_arguments(ev, start, free, bounds)?;
    progress(FitProgress::Started);
    let z0 = DVector::from_iterator(
        free.len(),
        free.iter().zip(bounds).map(|(&q, b)| b.to_z(q.get(start))),
    );
    let problem = BoundedProblem {
        ev,
        base: *start,
        free,
        bounds,
        z: z0.clone(),
        cache: RefCell::new(None),
        jacobians: Cell::new(0),
        progress: RefCell::new(progress),
    };
    let cost_initial = 0.5 * problem.residuals_at(&z0).norm_squared();
    let lm = LevenbergMarquardt::new()
        .with_ftol(opts.tolerance)
        .with_xtol(opts.tolerance)
        .with_gtol(0.0)
        .with_patience(opts.patience.max(1));
    let (problem, report) = lm.minimize(problem);
    problem.report(FitProgress::Finished);
    let z = problem.z.clone();
    Ok(Minimum {
        params: problem.params_at(&z),
        cost_initial,
        cost_final: 0.5 * problem.residuals_at(&z).norm_squared(),
        evaluations: report.number_of_evaluations,
        jacobians: problem.jacobians.get(),
        termination: format!("{:?}", report.termination),
        converged: report.termination.was_successful(),
    })
}

/// The estimate of [`fit`] without its statistics (same arguments, same progress events): for
/// the procedure's warm-up fits, whose standard errors nobody reads.
pub(crate) fn estimate(
    ev: &Evaluator,
    start: &Params,
    free: &[Param],
    bounds: &[Bound],
    opts: &FitOptions,
    progress: &mut dyn FnMut(FitProgress),
) -> Result<Params, IdentError> {
    Ok(minimize(ev, start, free, bounds, opts, progress)?.params)
}

/// Fits the `free` parameters (others held at `start`) to the data of `ev`, within `bounds`,
/// telling `progress` how it goes.
pub fn fit(
    ev: &Evaluator,
    start: &Params,
    free: &[Param],
    bounds: &[Bound],
    opts: &FitOptions,
    progress: &mut dyn FnMut(FitProgress),
) -> Result<FitResult, IdentError> {
    let m = minimize(ev, start, free, bounds, opts, progress)?;
    let params = m.params;
    let estimates: Vec<f64> = free.iter().map(|q| q.get(&params)).collect();
    let (covariance, sigma2) = covariance(ev, &params, free)?;
    let std_errors: Vec<f64> = (0..free.len())
        .map(|i| covariance[(i, i)].max(0.0).sqrt())
        .collect();
    let correlation = correlation(&covariance);
    Ok(FitResult {
        params,
        free: free.to_vec(),
        estimates,
        std_errors,
        covariance,
        correlation,
        sigma2,
        cost_initial: m.cost_initial,
        cost_final: m.cost_final,
        evaluations: m.evaluations,
        jacobians: m.jacobians,
        termination: m.termination,
        converged: m.converged,
    })
}
