//! Statistics at the estimate: the covariance sigma^2 (J^T J)^-1 with J the Jacobian in the
//! physical parameters from the forward sensitivities (the initial states projected out), sigma^2
//! = SSR / (m - n) with the initial states counted in n, and the correlations.
//!
//! They are computed without the smoothing filter: the filter correlates neighbouring residuals,
//! which sigma^2 (J^T J)^-1 assumes independent, and would make the errors about 2.7 times too
//! small.

use super::variable_projection::Evaluator;
use crate::param::Param;
use crate::IdentError;
use ballbot_model::model::Params;
use nalgebra::DMatrix;

/// sigma^2 (J^T J)^-1 in physical units at `p`, from unfiltered residuals, and sigma^2.
/// A singular J^T J (a direction the data do not determine) gives infinite variances for the
/// parameters in that direction, via the pseudo-inverse's missing part.
pub fn covariance(
    ev: &Evaluator,
    p: &Params,
    free: &[Param],
) -> Result<(DMatrix<f64>, f64), IdentError> {
    let raw = ev.unfiltered();
    let (r, states) = raw.residuals_with_states(p);
    let dof = r.len() as f64 - (free.len() + raw.n_nuisance()) as f64;
    if dof <= 0.0 {
        return Err(IdentError::Fit(
            "identification: fewer residuals than parameters".into(),
        ));
    }
    let sigma2 = r.iter().map(|v| v * v).sum::<f64>() / dof;
    let mut jl = raw.jacobian_at_states(p, &states, free);
    for (j, &q) in free.iter().enumerate() {
        jl.column_mut(j).scale_mut(q.get(p));
    }
    let info = jl.transpose() * &jl;
    let n = free.len();
    // Invert in log units, where the matrix is well scaled; directions whose eigenvalue is below
    // 1e-14 of the largest are undetermined and get an infinite variance.
    let eig = info.clone().symmetric_eigen();
    let lmax = eig.eigenvalues.max().max(0.0);
    let mut cov_log = DMatrix::zeros(n, n);
    let mut undetermined = vec![false; n];
    for k in 0..n {
        let l = eig.eigenvalues[k];
        let v = eig.eigenvectors.column(k);
        if l > 1e-14 * lmax && l > 0.0 {
            cov_log += (v * v.transpose()) / l;
        } else {
            for i in 0..n {
                if v[i].abs() > 1e-3 {
                    undetermined[i] = true;
                }
            }
        }
    }
    let mut cov = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            let (vi, vj) = (free[i].get(p), free[j].get(p));
            cov[(i, j)] = sigma2 * cov_log[(i, j)] * vi * vj;
        }
        if undetermined[i] {
            cov[(i, i)] = f64::INFINITY;
        }
    }
    Ok((cov, sigma2))
}

/// Correlation matrix of a covariance (NaN where a variance is zero or infinite).
pub fn correlation(cov: &DMatrix<f64>) -> DMatrix<f64> {
    let n = cov.nrows();
    DMatrix::from_fn(n, n, |i, j| {
        let d = (cov[(i, i)] * cov[(j, j)]).sqrt();
        if i == j && d.is_finite() && d > 0.0 {
            1.0
        } else if d.is_finite() && d > 0.0 {
            cov[(i, j)] / d
        } else {
            f64::NAN
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlation_of_a_known_covariance() {
        let c = DMatrix::from_row_slice(2, 2, &[4.0, 1.0, 1.0, 1.0]);
        let r = correlation(&c);
        assert!((r[(0, 1)] - 0.5).abs() < 1e-12 && r[(0, 0)] == 1.0);
    }
}
