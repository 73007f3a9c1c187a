//! Fit measures of section IV-C: the best fit rate (eq. 18) and the root mean square error (eq. 19),
//! for one output and for several outputs at once.

use crate::IdentError;

/// Eq. 18: BFR = max(0, 1 - ||y - y_hat|| / ||y - mean(y)||) * 100 [%].
///
/// `None` when the lengths differ, the signals are empty, or y is constant (the ratio is undefined).
pub fn bfr(y: &[f64], y_hat: &[f64]) -> Option<f64> {
    if y.len() != y_hat.len() || y.is_empty() {
        return None;
    }
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let err: f64 = y.iter().zip(y_hat).map(|(a, b)| (a - b) * (a - b)).sum();
    let var: f64 = y.iter().map(|a| (a - mean) * (a - mean)).sum();
    (var > 0.0).then(|| (1.0 - (err / var).sqrt()).max(0.0) * 100.0)
}

/// Eq. 19: RMSE = sqrt(mean((y - y_hat)^2)), in the unit of y. `None` for mismatched or empty input.
pub fn rmse(y: &[f64], y_hat: &[f64]) -> Option<f64> {
    if y.len() != y_hat.len() || y.is_empty() {
        return None;
    }
    let err: f64 = y.iter().zip(y_hat).map(|(a, b)| (a - b) * (a - b)).sum();
    Some((err / y.len() as f64).sqrt())
}

/// BFR and RMSE of one named output.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelFit {
    pub name: String,
    /// [%], `None` for a constant measured signal.
    pub bfr: Option<f64>,
    pub rmse: f64,
}

/// Eq. 18 and 19 for each output channel (`y[c]` against `y_hat[c]`).
pub fn fits(
    names: &[&str],
    y: &[Vec<f64>],
    y_hat: &[Vec<f64>],
) -> Result<Vec<ChannelFit>, IdentError> {
    if names.len() != y.len() || y.len() != y_hat.len() {
        return Err(IdentError::Record(format!(
            "fit metrics: {} names, {} measured and {} simulated channels",
            names.len(),
            y.len(),
            y_hat.len()
        )));
    }
    names
        .iter()
        .zip(y.iter().zip(y_hat))
        .map(|(name, (a, b))| {
            let rmse = rmse(a, b).ok_or_else(|| {
                IdentError::record(format!(
                    "fit metrics: channel {name} has {} measured and {} simulated samples",
                    a.len(),
                    b.len()
                ))
            })?;
            Ok(ChannelFit {
                name: name.to_string(),
                bfr: bfr(a, b),
                rmse,
            })
        })
        .collect()
}

/// The multi-output BFR of one number: 1 - ||Y - Y_hat||_F / ||Y - mean(Y)||_F with each channel
/// first divided by its own standard deviation, so channels in different units weigh the same.
pub fn bfr_multi(y: &[Vec<f64>], y_hat: &[Vec<f64>]) -> Option<f64> {
    if y.len() != y_hat.len() || y.is_empty() {
        return None;
    }
    let mut err = 0.0;
    let mut var = 0.0;
    for (a, b) in y.iter().zip(y_hat) {
        if a.len() != b.len() || a.is_empty() {
            return None;
        }
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        let v: f64 = a.iter().map(|x| (x - mean) * (x - mean)).sum();
        if v <= 0.0 {
            continue;
        }
        err += a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum::<f64>() / v;
        var += 1.0;
    }
    (var > 0.0).then(|| (1.0 - (err / var).sqrt()).max(0.0) * 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn perfect_and_mean_predictions() {
        let y = [1.0, 2.0, 4.0, 3.0];
        assert_eq!(bfr(&y, &y), Some(100.0));
        assert_eq!(rmse(&y, &y), Some(0.0));
        let mean = [2.5; 4];
        assert!(bfr(&y, &mean).unwrap().abs() < 1e-12);
        // Worse than the mean clips at zero.
        assert_eq!(bfr(&y, &[10.0; 4]), Some(0.0));
    }

    #[test]
    fn known_values() {
        let y = [0.0, 2.0];
        let yh = [0.5, 1.5];
        // ||e|| = sqrt(0.5), ||y - mean|| = sqrt(2): BFR = 50 %.
        assert!((bfr(&y, &yh).unwrap() - 50.0).abs() < 1e-12);
        assert!((rmse(&y, &yh).unwrap() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn undefined_cases_are_none() {
        assert_eq!(bfr(&[1.0, 1.0], &[1.0, 2.0]), None);
        assert_eq!(bfr(&[1.0], &[1.0, 2.0]), None);
        assert_eq!(rmse(&[], &[]), None);
        assert!(fits(&["a"], &[vec![1.0]], &[vec![1.0, 2.0]])
            .unwrap_err()
            .to_string()
            .contains("channel a"));
        assert!(fits(&["a", "b"], &[vec![1.0]], &[vec![1.0]]).is_err());
    }

    #[test]
    fn multi_output_is_scale_free() {
        let y = vec![vec![0.0, 2.0], vec![0.0, 2000.0]];
        let yh = vec![vec![0.5, 1.5], vec![500.0, 1500.0]];
        assert!((bfr_multi(&y, &yh).unwrap() - 50.0).abs() < 1e-12);
        let f = fits(&["a", "b"], &y, &yh).unwrap();
        assert!((f[1].rmse - 500.0).abs() < 1e-9);
        assert!((f[0].bfr.unwrap() - f[1].bfr.unwrap()).abs() < 1e-12);
    }
}
