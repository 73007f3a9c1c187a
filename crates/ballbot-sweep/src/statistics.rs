//! The summary of a table: success rate with its Wilson interval, quantiles of every metric, and
//! the parameters most correlated with failure; as Markdown.

use crate::row::{Status, SweepRow, QUANTITIES};

/// z of a two-sided 95 % interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The quantiles the summary lists.
pub const LEVELS: [f64; 7] = [0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0];

/// The Wilson score interval of `k` successes in `n` trials at normal quantile `z`:
/// (estimate, low, high). It stays inside [0, 1] and is sound at 0 or n successes.
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64, f64) {
    if n == 0 {
        return (f64::NAN, 0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (p, (centre - half).max(0.0), (centre + half).min(1.0))
}

/// Quantile `q` of sorted values, linear between order statistics (the default of numpy and
/// pandas).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Pearson's correlation, `None` when either side is constant.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// One metric's quantiles over the runs that have it.
#[derive(Clone, Debug)]
pub struct MetricQuantiles {
    pub metric: &'static str,
    pub count: usize,
    pub values: [f64; LEVELS.len()],
}

/// The numbers of the summary.
#[derive(Clone, Debug)]
pub struct SweepStatistics {
    pub runs: usize,
    /// Runs per status, in [`Status::ALL`] order.
    pub counts: [usize; 4],
    /// Share of ok runs among all runs, with its 95 % Wilson interval.
    pub success: (f64, f64, f64),
    pub quantiles: Vec<MetricQuantiles>,
    /// (parameter, correlation of its value with failure) over the runs that ran, strongest first.
    pub influence: Vec<(String, f64)>,
}

impl SweepStatistics {
    pub fn new(names: &[String], rows: &[SweepRow]) -> SweepStatistics {
        let mut counts = [0; 4];
        for r in rows {
            counts[Status::ALL.iter().position(|s| *s == r.status).unwrap_or(3)] += 1;
        }
        let quantiles = QUANTITIES
            .iter()
            .map(|&metric| {
                let mut v: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.metrics.as_ref()?.quantity(metric))
                    .filter(|x| x.is_finite())
                    .collect();
                v.sort_by(f64::total_cmp);
                MetricQuantiles {
                    metric,
                    count: v.len(),
                    values: LEVELS.map(|q| quantile(&v, q)),
                }
            })
            .collect();
        let ran: Vec<&SweepRow> = rows.iter().filter(|r| r.status != Status::Error).collect();
        let failed: Vec<f64> = ran
            .iter()
            .map(|r| f64::from(u8::from(r.status != Status::Ok)))
            .collect();
        let mut influence: Vec<(String, f64)> = names
            .iter()
            .enumerate()
            .filter_map(|(k, n)| {
                let x: Vec<f64> = ran.iter().map(|r| r.values[k]).collect();
                pearson(&x, &failed).map(|c| (n.clone(), c))
            })
            .collect();
        influence.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(&b.0)));
        SweepStatistics {
            runs: rows.len(),
            counts,
            success: wilson(counts[0], rows.len(), Z95),
            quantiles,
            influence,
        }
    }

    /// The summary as Markdown under `title`.
    pub fn markdown(&self, title: &str) -> String {
        let (p, lo, hi) = self.success;
        let mut s = format!("# {title}\n\n{} runs: ", self.runs);
        let parts: Vec<String> = Status::ALL
            .iter()
            .zip(self.counts)
            .map(|(st, c)| format!("{c} {}", st.name()))
            .collect();
        s.push_str(&parts.join(", "));
        s.push_str(&format!(
            ".\n\nSuccess rate: {:.1} % (95 % Wilson interval {:.1} to {:.1} %).\n\n",
            100.0 * p,
            100.0 * lo,
            100.0 * hi
        ));
        s.push_str("| metric | runs | min | 5 % | 25 % | median | 75 % | 95 % | max |\n|---|---|---|---|---|---|---|---|---|\n");
        for q in &self.quantiles {
            s.push_str(&format!("| {} | {} |", q.metric, q.count));
            for v in q.values {
                s.push_str(&format!(
                    " {} |",
                    if v.is_nan() {
                        "-".into()
                    } else {
                        format!("{v:.4}")
                    }
                ));
            }
            s.push('\n');
        }
        s.push_str("\nParameters most correlated with failure (Pearson's r of the value with \"not ok\", over the runs that ran):\n\n| parameter | r |\n|---|---|\n");
        if self.influence.is_empty() {
            s.push_str("| (none: no parameter varies, or every run has the same outcome) | - |\n");
        }
        for (n, r) in &self.influence {
            s.push_str(&format!("| {n} | {r:+.3} |\n"));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_published_values() {
        // 8 of 10: the interval (0.490, 0.943) of Wilson's score method.
        let (p, lo, hi) = wilson(8, 10, Z95);
        assert_eq!(p, 0.8);
        assert!(
            (lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3,
            "{lo} {hi}"
        );
        let (_, lo, hi) = wilson(0, 20, Z95);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.1611).abs() < 1e-3, "{hi}");
    }

    #[test]
    fn quantiles_interpolate_and_correlation_sees_the_cause() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert!((quantile(&v, 0.25) - 1.75).abs() < 1e-12);
        assert_eq!(pearson(&[1.0, 1.0], &[0.0, 1.0]), None);
        let r = pearson(&[1.0, 2.0, 3.0, 4.0], &[0.0, 0.0, 1.0, 1.0]).unwrap();
        assert!(r > 0.8);
    }
}
