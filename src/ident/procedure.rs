//! The identification procedure: analyze identifiability at the initial (CAD) guess, fix what the
//! data cannot determine, fit, and fix-and-refit any parameter whose standard error comes out too
//! large.
//!
//! 1. The SVD of the scaled sensitivities over every candidate parameter at the initial guess finds
//!    the structural null directions (the vertical planes' scaling, the heading's Q_z G_z; see
//!    `identifiability`). The parameters in `fixed` (default l and Q_z: the centre-of-mass height
//!    from CAD, the heading factor of eq. 3) are held at their initial values, which removes both; the
//!    procedure refuses a free set that still contains a null direction.
//! 2. Output-error LM fit of the free parameters (`estimator`).
//! 3. A free parameter whose relative standard error exceeds `max_rel_se` (default 10 %) is not
//!    practically identifiable from these data (the ball inertia J_k is the usual one: it adds 0.4 %
//!    to the M11 entry of eq. 2); it is fixed at its initial value and the fit repeated, once.

use crate::ident::estimator::{fit, Bound, Evaluator, FitOptions, FitResult};
use crate::ident::identifiability::{analyze, Identifiability};
use crate::ident::plane::{Param, PlaneData};
use crate::model::Params;

/// Settings of the procedure.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyConfig {
    /// Initial guess (CAD); fixed parameters keep these values.
    pub initial: Params,
    /// Parameters held at `initial` from the start.
    pub fixed: Vec<Param>,
    /// Bounds of a free parameter: [initial / f, initial * f].
    pub bounds_factor: f64,
    /// Relative standard error above which a parameter is fixed at its initial value and the fit
    /// repeated.
    pub max_rel_se: f64,
    /// Relative standard error up to which a parameter counts as identified (else weakly).
    pub identified_rel_se: f64,
    /// Relative singular value below which a direction counts as structurally undetermined.
    pub null_tolerance: f64,
    pub fit: FitOptions,
}

impl Default for IdentifyConfig {
    fn default() -> Self {
        IdentifyConfig {
            initial: Params::default(),
            fixed: vec![Param::L, Param::Qz],
            bounds_factor: 4.0,
            max_rel_se: 0.10,
            identified_rel_se: 0.01,
            null_tolerance: 1e-6,
            fit: FitOptions::default(),
        }
    }
}

/// What became of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Estimated with a relative standard error up to `identified_rel_se`.
    Identified,
    /// Estimated, but with a larger standard error.
    Weak,
    /// Held at the initial value by the configuration (removes a null direction).
    Fixed,
    /// Held at the initial value after the first fit found it practically unidentifiable.
    Unidentifiable,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::Identified => "identified",
            Status::Weak => "weak",
            Status::Fixed => "fixed (anchor)",
            Status::Unidentifiable => "fixed (not identifiable)",
        }
    }
}

/// The outcome of [`identify`].
#[derive(Clone, Debug)]
pub struct Identification {
    pub initial: Params,
    pub fit: FitResult,
    /// Every candidate parameter (those the data depend on) with its status.
    pub status: Vec<(Param, Status)>,
    /// Bounds of the free parameters of the final fit, in `fit.free` order.
    pub bounds: Vec<Bound>,
    /// Sensitivity SVD over all candidates at the initial guess.
    pub analysis_initial: Identifiability,
    /// The same at the estimate.
    pub analysis_final: Identifiability,
    /// Null directions found at the initial guess, described.
    pub null_directions: Vec<String>,
    pub evaluator: Evaluator,
}

impl Identification {
    pub fn status_of(&self, q: Param) -> Option<Status> {
        self.status.iter().find(|(p, _)| *p == q).map(|(_, s)| *s)
    }

    /// Estimate and standard error of a free parameter.
    pub fn estimate(&self, q: Param) -> Option<(f64, f64)> {
        let i = self.fit.free.iter().position(|p| *p == q)?;
        Some((self.fit.estimates[i], self.fit.std_errors[i]))
    }
}

/// Runs the procedure of the module doc on the identification data sets.
pub fn identify(data: &[PlaneData], cfg: &IdentifyConfig) -> Result<Identification, String> {
    cfg.initial
        .validate()
        .map_err(|e| format!("initial guess: {e}"))?;
    if !(cfg.bounds_factor.is_finite() && cfg.bounds_factor > 1.0) {
        return Err(format!(
            "identification: bounds factor {} must be above 1",
            cfg.bounds_factor
        ));
    }
    let ev = Evaluator::new(data, &cfg.fit)?;
    let candidates: Vec<Param> = Param::ALL
        .into_iter()
        .filter(|&q| ev.depends_on(q))
        .collect();
    let r0 = ev.residuals(&cfg.initial);
    let sigma0 = (r0.iter().map(|v| v * v).sum::<f64>() / r0.len() as f64).sqrt();
    let analysis_initial = analyze(&ev, &cfg.initial, &candidates, sigma0);
    let nulls = analysis_initial.null_directions(cfg.null_tolerance);
    let null_directions: Vec<String> = nulls.iter().map(|v| analysis_initial.describe(v)).collect();

    let mut free: Vec<Param> = candidates
        .iter()
        .copied()
        .filter(|q| !cfg.fixed.contains(q))
        .collect();
    if free.is_empty() {
        return Err("identification: every parameter the data depend on is fixed".into());
    }
    // The free set must not contain a null direction: check the sub-SVD.
    let sub = analyze(&ev, &cfg.initial, &free, sigma0);
    let sub_nulls = sub.null_directions(cfg.null_tolerance);
    if let Some(v) = sub_nulls.first() {
        return Err(format!(
            "identification: with {} fixed the data still leave {} undetermined; fix one of its \
             parameters (--fix)",
            if cfg.fixed.is_empty() {
                "nothing".to_string()
            } else {
                cfg.fixed
                    .iter()
                    .map(|q| q.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            },
            sub.describe(v)
        ));
    }

    let bounds_for = |free: &[Param]| -> Vec<Bound> {
        free.iter()
            .map(|q| {
                let v = q.get(&cfg.initial);
                Bound {
                    lo: v / cfg.bounds_factor,
                    hi: v * cfg.bounds_factor,
                }
            })
            .collect()
    };
    let mut bounds = bounds_for(&free);
    let mut result = fit(&ev, &cfg.initial, &free, &bounds, &cfg.fit)?;
    let mut unidentifiable = Vec::new();
    for (i, &q) in result.free.iter().enumerate() {
        let rel = result.std_errors[i] / result.estimates[i].abs();
        if !(rel <= cfg.max_rel_se) {
            unidentifiable.push(q);
        }
    }
    if !unidentifiable.is_empty() && unidentifiable.len() < free.len() {
        free.retain(|q| !unidentifiable.contains(q));
        bounds = bounds_for(&free);
        // Restart from the first estimate with the unidentifiable ones back at the initial guess.
        let mut start = result.params;
        for &q in &unidentifiable {
            q.set(&mut start, q.get(&cfg.initial));
        }
        for (q, b) in free.iter().zip(&bounds) {
            let v = q.get(&start);
            if !(v > b.lo && v < b.hi) {
                q.set(&mut start, q.get(&cfg.initial));
            }
        }
        result = fit(&ev, &start, &free, &bounds, &cfg.fit)?;
    }

    let status = candidates
        .iter()
        .map(|&q| {
            let s = if cfg.fixed.contains(&q) {
                Status::Fixed
            } else if unidentifiable.contains(&q) && !result.free.contains(&q) {
                Status::Unidentifiable
            } else {
                let i = result.free.iter().position(|p| *p == q).unwrap_or(0);
                let rel = result.std_errors[i] / result.estimates[i].abs();
                if rel <= cfg.identified_rel_se {
                    Status::Identified
                } else {
                    Status::Weak
                }
            };
            (q, s)
        })
        .collect();
    let analysis_final = analyze(
        &ev.unfiltered(),
        &result.params,
        &candidates,
        result.sigma2.sqrt(),
    );
    Ok(Identification {
        initial: cfg.initial,
        fit: result,
        status,
        bounds,
        analysis_initial,
        analysis_final,
        null_directions,
        evaluator: ev,
    })
}
