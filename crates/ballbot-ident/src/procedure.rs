//! The identification procedure: analyze identifiability at the initial (CAD) guess, fix what the
//! data cannot determine, fit, and fix-and-refit any parameter whose standard error comes out too
//! large.
//!
//! 1. The data leave structural null directions (the vertical planes' common scaling, the heading's
//!    Q_z G_z; see `identifiability`). The parameters in `fixed` (default l and Q_z: the
//!    centre-of-mass height from CAD, the heading factor of eq. 3) are held at their initial values,
//!    which removes both.
//!    A free set that still contains one of these directions is refused, naming the direction so
//!    the user can choose what to fix.
//! 2. Output-error LM fit of the free parameters (`fit`), by continuation: first with 1 s
//!    segments, then from that estimate with the final 2 s. Far from the optimum the inner fit of
//!    2 s segments can fail and lead LM into a biased local minimum (seen for one noise sequence from a
//!    start 30 % off: parameters 70 % off, sigma^2 = 155); 1 s segments converge robustly but give
//!    standard errors twice as large; the continuation gets both.
//! 3. While some free parameter has a relative standard error above `max_rel_se` (default 10 %), the
//!    worst one is not practically identifiable from these data: it is fixed at its initial value
//!    and the fit repeated. (The ball inertia J_k is the likeliest: it adds only 0.4 % to the M11
//!    entry of eq. 2; with the encoder angle in the fit it is still determined to about 1.5 %.)
//! 4. The SVD over all candidate parameters at the estimate is reported, with its null directions.

use crate::fit::{estimate, fit, Bound, Evaluator, FitOptions, FitProgress, FitResult};
use crate::identifiability::{
    analyze, heading_direction, vertical_scaling_direction, Identifiability,
};
use crate::param::Param;
use crate::plane::{PlaneData, PlaneModel};
use crate::IdentError;
use ballbot_model::model::Params;
use nalgebra::DVector;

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
    /// Segment lengths [s] of warm-up fits run before the final one, each starting from the last
    /// estimate (only those shorter than `fit.segment_seconds` are used).
    pub warm_up_segments: Vec<f64>,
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
            warm_up_segments: vec![1.0],
            fit: FitOptions::default(),
        }
    }
}

/// What became of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamStatus {
    /// Estimated with a relative standard error up to `identified_rel_se`.
    Identified,
    /// Estimated, but with a larger standard error.
    Weak,
    /// Held at the initial value by the configuration (removes a null direction).
    Fixed,
    /// Held at the initial value after the first fit found it practically unidentifiable.
    Unidentifiable,
}

impl ParamStatus {
    pub fn label(self) -> &'static str {
        match self {
            ParamStatus::Identified => "identified",
            ParamStatus::Weak => "weak",
            ParamStatus::Fixed => "fixed (anchor)",
            ParamStatus::Unidentifiable => "fixed (not identifiable)",
        }
    }
}

/// The outcome of [`identify`].
#[derive(Clone, Debug)]
pub struct Identification {
    pub initial: Params,
    pub fit: FitResult,
    /// Every candidate parameter (those the data depend on) with its status.
    pub status: Vec<(Param, ParamStatus)>,
    /// Bounds of the free parameters of the final fit, in `fit.free` order.
    pub bounds: Vec<Bound>,
    /// Sensitivity SVD over all candidates at the initial guess (unscaled: sigma = 1).
    pub analysis_initial: Identifiability,
    /// The same at the estimate, scaled by the residual noise level.
    pub analysis_final: Identifiability,
    /// Null directions at the estimate, described.
    pub null_directions: Vec<String>,
    pub evaluator: Evaluator,
}

impl Identification {
    pub fn status_of(&self, q: Param) -> Option<ParamStatus> {
        self.status.iter().find(|(p, _)| *p == q).map(|(_, s)| *s)
    }

    /// Estimate and standard error of a free parameter.
    pub fn estimate(&self, q: Param) -> Option<(f64, f64)> {
        let i = self.fit.free.iter().position(|p| *p == q)?;
        Some((self.fit.estimates[i], self.fit.std_errors[i]))
    }
}

/// The truth moved by `offset` in alternating directions on every parameter not in `fixed`: the
/// initial guess of a synthetic run.
pub fn perturbed(truth: &Params, fixed: &[Param], offset: f64) -> Params {
    let mut p = *truth;
    let mut sign = 1.0;
    for q in Param::ALL {
        if !fixed.contains(&q) {
            q.set(&mut p, q.get(truth) * (1.0 + sign * offset));
            sign = -sign;
        }
    }
    p
}

/// Runs the procedure of the module doc on the identification data sets; every fit it runs
/// reports to `progress` (`&mut |_| {}` to ignore).
pub fn identify(
    data: &[PlaneData],
    cfg: &IdentifyConfig,
    progress: &mut dyn FnMut(FitProgress),
) -> Result<Identification, IdentError> {
    cfg.initial
        .validate()
        .map_err(|e| IdentError::options(format!("initial guess: {e}")))?;
    if !(cfg.bounds_factor.is_finite() && cfg.bounds_factor > 1.0) {
        return Err(IdentError::Options(format!(
            "identification: bounds factor {} must be above 1",
            cfg.bounds_factor
        )));
    }
    let ev = Evaluator::new(data, &cfg.fit)?;
    let raw = ev.unfiltered();
    let candidates: Vec<Param> = Param::ALL
        .into_iter()
        .filter(|&q| ev.depends_on(q))
        .collect();
    let analysis_initial = analyze(&raw, &cfg.initial, &candidates, None);

    let mut free: Vec<Param> = candidates
        .iter()
        .copied()
        .filter(|q| !cfg.fixed.contains(q))
        .collect();
    if free.is_empty() {
        return Err(IdentError::Fit(
            "identification: every parameter the data depend on is fixed".into(),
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
    check_free_set(&ev, &cfg.initial, &free, cfg)?;
    let mut bounds = bounds_for(&free);
    // Continuation: short segments first (robust far from the optimum), then the final length.
    let mut start = cfg.initial;
    for &seg in cfg
        .warm_up_segments
        .iter()
        .filter(|s| **s < cfg.fit.segment_seconds)
    {
        let opts = FitOptions {
            segment_seconds: seg,
            ..cfg.fit.clone()
        };
        let ev_short = Evaluator::new(data, &opts)?;
        // Only the estimate: the warm-up's standard errors are not reported.
        start = estimate(&ev_short, &start, &free, &bounds, &opts, progress)?;
        // The bounds are reached only in the limit of the reparametrization: the fit ran away.
        for (q, b) in free.iter().zip(&bounds) {
            let v = q.get(&start);
            if !(v > b.lo && v < b.hi) {
                return Err(IdentError::Fit(format!(
                    "identification: the warm-up fit ({seg} s segments) drove {} to its bound \
                     {v} (bounds [{}, {}], initial {}): the records do not fit the model near \
                     the initial guess; check each record's plane and sample time, the initial \
                     parameters, or --segment",
                    q.name(),
                    b.lo,
                    b.hi,
                    q.get(&cfg.initial)
                )));
            }
        }
    }
    let mut result = fit(&ev, &start, &free, &bounds, &cfg.fit, progress)?;

    // Fix the worst-determined parameter and refit, until every free one is good enough.
    let mut unidentifiable = Vec::new();
    while free.len() > 1 {
        let worst = result
            .free
            .iter()
            .enumerate()
            .map(|(i, &q)| (q, result.std_errors[i] / result.estimates[i].abs()))
            .filter(|(_, rel)| rel.is_nan() || *rel > cfg.max_rel_se)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((q, _)) = worst else { break };
        unidentifiable.push(q);
        free.retain(|p| *p != q);
        bounds = bounds_for(&free);
        let mut start = result.params;
        q.set(&mut start, q.get(&cfg.initial));
        for (p, b) in free.iter().zip(&bounds) {
            let v = p.get(&start);
            if !(v > b.lo && v < b.hi) {
                p.set(&mut start, p.get(&cfg.initial));
            }
        }
        result = fit(&ev, &start, &free, &bounds, &cfg.fit, progress)?;
    }

    let status = candidates
        .iter()
        .map(|&q| {
            let s = if cfg.fixed.contains(&q) {
                ParamStatus::Fixed
            } else if unidentifiable.contains(&q) {
                ParamStatus::Unidentifiable
            } else {
                let i = result.free.iter().position(|p| *p == q).unwrap_or(0);
                let rel = result.std_errors[i] / result.estimates[i].abs();
                if rel <= cfg.identified_rel_se {
                    ParamStatus::Identified
                } else {
                    ParamStatus::Weak
                }
            };
            (q, s)
        })
        .collect();
    let analysis_final = analyze(
        &raw,
        &result.params,
        &candidates,
        Some(result.sigma2.sqrt()),
    );
    let null_directions = analysis_final
        .null_directions(cfg.null_tolerance)
        .iter()
        .map(|v| analysis_final.describe(v))
        .collect();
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

/// A structural null direction left in the free set cannot be cured by fixing parameters one by
/// one (every parameter in it has an infinite error): the user must choose the anchor. The
/// invariances are known analytically (`identifiability`), so this needs no numerics: a direction
/// is removed as soon as one parameter with a non-zero component in it is fixed.
fn check_free_set(
    ev: &Evaluator,
    p: &Params,
    free: &[Param],
    cfg: &IdentifyConfig,
) -> Result<(), IdentError> {
    let planes = ev.planes();
    let mut family: Vec<Param> = Vec::new();
    if planes.iter().any(|pl| *pl != PlaneModel::Heading) {
        family.extend([Param::Jk, Param::Jb, Param::Jw, Param::Bvk, Param::L]);
        family.extend(
            planes
                .iter()
                .filter(|pl| **pl != PlaneModel::Heading)
                .map(|pl| pl.gain()),
        );
    }
    let mut directions = Vec::new();
    if !family.is_empty() {
        let v = vertical_scaling_direction(p, &family);
        let removed = family
            .iter()
            .zip(v.iter())
            .any(|(q, c)| c.abs() > 1e-9 && !free.contains(q));
        if !removed {
            directions.push(describe_direction(&family, &v));
        }
    }
    if planes.contains(&PlaneModel::Heading)
        && free.contains(&Param::Gz)
        && free.contains(&Param::Qz)
    {
        let h = [Param::Gz, Param::Qz];
        directions.push(describe_direction(&h, &heading_direction(&h)));
    }
    match directions.first() {
        None => Ok(()),
        Some(d) => Err(IdentError::Fit(format!(
            "identification: with {} fixed the data leave {d} undetermined; fix one of its \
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
        ))),
    }
}

fn describe_direction(params: &[Param], v: &DVector<f64>) -> String {
    Identifiability {
        params: params.to_vec(),
        singular_values: vec![0.0],
        directions: vec![v.clone()],
        sigma: None,
    }
    .describe(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::{closed_loop_experiment, ExperimentConfig, SensorNoise};
    use crate::input::InputModel;

    fn heading_data(truth: &Params) -> Vec<PlaneData> {
        let cfg = ExperimentConfig::paper(PlaneModel::Heading, 5, 3, SensorNoise::none());
        let rec = closed_loop_experiment(truth, &cfg).unwrap();
        vec![
            PlaneData::from_recording(&rec, PlaneModel::Heading, truth, &InputModel::Held).unwrap(),
        ]
    }

    #[test]
    fn heading_gain_from_30_percent_off() {
        let truth = Params::default();
        let data = heading_data(&truth);
        let cfg = IdentifyConfig {
            initial: Params {
                g_z: 0.7 * truth.g_z,
                ..truth
            },
            ..IdentifyConfig::default()
        };
        let mut events = Vec::new();
        let id = identify(&data, &cfg, &mut |e| events.push(e)).unwrap();
        assert_eq!(id.fit.free, vec![Param::Gz]);
        // One warm-up fit and the final one, each Started, Iterations counting up, Finished.
        let fits: Vec<&[FitProgress]> = events.split(|e| *e == FitProgress::Finished).collect();
        assert_eq!(fits.len(), 3, "{events:?}");
        assert!(fits[2].is_empty());
        for f in &fits[..2] {
            assert_eq!(f[0], FitProgress::Started, "{events:?}");
            assert!(f.len() > 1, "{events:?}");
            for (k, e) in f[1..].iter().enumerate() {
                assert!(
                    matches!(e, FitProgress::Iteration { jacobians, cost }
                        if *jacobians == k + 1 && cost.is_finite()),
                    "{events:?}"
                );
            }
        }
        assert_eq!(fits[1].len() - 1, id.fit.jacobians);
        let (g, se) = id.estimate(Param::Gz).unwrap();
        assert!((g / truth.g_z - 1.0).abs() < 1e-6, "{g}");
        assert!(se < 1e-3 * g);
        assert_eq!(id.status_of(Param::Gz), Some(ParamStatus::Identified));
        assert_eq!(id.status_of(Param::Qz), Some(ParamStatus::Fixed));
        assert_eq!(id.status_of(Param::Jw), None);
    }

    #[test]
    fn heading_without_anchor_names_the_product() {
        let truth = Params::default();
        let cfg = IdentifyConfig {
            fixed: vec![],
            ..IdentifyConfig::default()
        };
        let e = identify(&heading_data(&truth), &cfg, &mut |_| {}).unwrap_err();
        assert!(matches!(e, IdentError::Fit(_)), "{e:?}");
        assert!(
            e.to_string().contains("ln G_z - 0.71 ln Q_z") && e.to_string().contains("nothing"),
            "{e}"
        );
        let cfg = IdentifyConfig {
            bounds_factor: 1.0,
            ..IdentifyConfig::default()
        };
        let e = identify(&heading_data(&truth), &cfg, &mut |_| {}).unwrap_err();
        assert!(matches!(e, IdentError::Options(_)), "{e:?}");
        assert!(e.to_string().contains("bounds factor"));
    }
}
