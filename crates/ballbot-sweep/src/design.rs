//! The run list of a design: run `i`'s parameter values depend only on the design, the seed and
//! `i` (each run draws from its own stream), so any chunking and any number of workers give the
//! same rows.

use ballbot_model::control::noise::GaussianNoise;
use ballbot_model::model::Params;
use nalgebra::DMatrix;

use crate::spec::Distribution;
use crate::uncertainty::ParamUncertainty;

/// Draws a truncated distribution may take before the run is refused (the bounds are checked to
/// keep at least 1e-4 of the distribution, so this is not reached in practice).
const MAX_REDRAWS: usize = 100_000;

/// How run `i`'s values are made.
#[derive(Clone, Debug)]
enum Sampler {
    /// Full factorial; the first axis varies fastest.
    Grid(Vec<Vec<f64>>),
    MonteCarlo(Vec<Distribution>),
    /// Multivariate normal: `mean + factor * z`, `factor = diag(std errors) * cholesky(corr)`;
    /// draws with a value that is not positive are drawn again (every identified parameter is a
    /// positive physical quantity).
    Normal {
        mean: Vec<f64>,
        factor: DMatrix<f64>,
    },
}

/// A design with its parameter names (the table's columns) and its runs.
#[derive(Clone, Debug)]
pub struct Design {
    pub names: Vec<String>,
    runs: usize,
    seed: u64,
    sampler: Sampler,
}

/// The seed of run `i`'s stream: the sweep's seed and the index mixed by two SplitMix64 rounds,
/// so neighbouring runs and neighbouring seeds get unrelated streams.
fn run_seed(seed: u64, i: usize) -> u64 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    mix(mix(seed) ^ i as u64)
}

impl Distribution {
    fn draw(&self, g: &mut GaussianNoise) -> Option<f64> {
        let bounded = |mut f: Box<dyn FnMut() -> f64>, min: f64, max: f64| {
            (0..MAX_REDRAWS)
                .map(|_| f())
                .find(|v| *v >= min && *v <= max)
        };
        match *self {
            // uniform() is in (0, 1]: 1 - u is in [0, 1), the usual half-open interval.
            Distribution::Uniform { low, high } => Some(low + (high - low) * (1.0 - g.uniform())),
            Distribution::Normal {
                mean,
                std,
                min,
                max,
            } => bounded(Box::new(|| mean + std * g.standard_normal()), min, max),
            Distribution::LogNormal {
                median,
                sigma,
                min,
                max,
            } => bounded(
                Box::new(|| median * (sigma * g.standard_normal()).exp()),
                min,
                max,
            ),
        }
    }
}

impl Design {
    pub fn grid(axes: Vec<(String, Vec<f64>)>) -> Design {
        let runs = axes.iter().map(|(_, v)| v.len()).product();
        let (names, values) = axes.into_iter().unzip();
        Design {
            names,
            runs,
            seed: 0,
            sampler: Sampler::Grid(values),
        }
    }

    pub fn monte_carlo(runs: usize, seed: u64, draws: Vec<(String, Distribution)>) -> Design {
        let (names, d) = draws.into_iter().unzip();
        Design {
            names,
            runs,
            seed,
            sampler: Sampler::MonteCarlo(d),
        }
    }

    /// The multivariate normal of an identification: estimates from `params`, spread from `u`.
    /// `at` names the uncertainty file in messages.
    pub fn identification(
        runs: usize,
        seed: u64,
        params: &Params,
        u: &ParamUncertainty,
        at: &str,
    ) -> Result<Design, String> {
        let fields = params.fields();
        let mut mean = Vec::new();
        for name in &u.parameters {
            let v = fields.iter().find(|(k, _)| k == name).map(|(_, v)| *v).ok_or_else(|| {
                format!(
                    "{at}: parameters lists {name:?}, which is not a plant parameter (expected some of {})",
                    Params::NAMES.join(", ")
                )
            })?;
            mean.push(v);
        }
        let n = mean.len();
        // Symmetric to the last bit: a file's matrix may differ from its transpose by rounding.
        let corr = DMatrix::from_fn(n, n, |i, j| {
            0.5 * (u.correlation[i][j] + u.correlation[j][i])
        });
        let chol = corr.cholesky().ok_or_else(|| {
            format!(
                "{at}: the correlation matrix is not positive definite (a parameter combination \
                 is not identifiable; fix one of its parameters and identify again)"
            )
        })?;
        let se = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&u.std_errors));
        Ok(Design {
            names: u.parameters.clone(),
            runs,
            seed,
            sampler: Sampler::Normal {
                mean,
                factor: se * chol.l(),
            },
        })
    }

    /// What the design is, in words (for titles).
    pub fn kind(&self) -> &'static str {
        match self.sampler {
            Sampler::Grid(_) => "grid",
            Sampler::MonteCarlo(_) => "Monte Carlo",
            Sampler::Normal { .. } => "Monte Carlo from the identification",
        }
    }

    pub fn runs(&self) -> usize {
        self.runs
    }

    /// The axes' values of a grid, for the heat map.
    pub fn grid_axes(&self) -> Option<&[Vec<f64>]> {
        match &self.sampler {
            Sampler::Grid(v) => Some(v),
            _ => None,
        }
    }

    /// Run `i`'s values, in the order of [`Design::names`].
    pub fn point(&self, i: usize) -> Result<Vec<f64>, String> {
        assert!(i < self.runs, "run {i} of a design of {} runs", self.runs);
        let mut g = GaussianNoise::new(run_seed(self.seed, i));
        match &self.sampler {
            Sampler::Grid(axes) => {
                let mut rest = i;
                Ok(axes
                    .iter()
                    .map(|v| {
                        let x = v[rest % v.len()];
                        rest /= v.len();
                        x
                    })
                    .collect())
            }
            Sampler::MonteCarlo(ds) => ds
                .iter()
                .zip(&self.names)
                .map(|(d, n)| {
                    d.draw(&mut g).ok_or_else(|| {
                        format!("run {i}: no draw of {n} within its bounds in {MAX_REDRAWS} tries")
                    })
                })
                .collect(),
            Sampler::Normal { mean, factor } => {
                let n = mean.len();
                for _ in 0..MAX_REDRAWS {
                    let z = nalgebra::DVector::from_fn(n, |_, _| g.standard_normal());
                    let x: Vec<f64> = (factor * z).iter().zip(mean).map(|(d, m)| m + d).collect();
                    if x.iter().all(|v| *v > 0.0) {
                        return Ok(x);
                    }
                }
                Err(format!(
                    "run {i}: no draw with every parameter positive in {MAX_REDRAWS} tries"
                ))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_enumerates_first_axis_fastest() {
        let d = Design::grid(vec![
            ("a".into(), vec![1.0, 2.0]),
            ("b".into(), vec![10.0, 20.0, 30.0]),
        ]);
        assert_eq!(d.runs(), 6);
        let all: Vec<_> = (0..6).map(|i| d.point(i).unwrap()).collect();
        assert_eq!(all[1], vec![2.0, 10.0]);
        assert_eq!(all[2], vec![1.0, 20.0]);
        assert_eq!(all[5], vec![2.0, 30.0]);
    }

    #[test]
    fn monte_carlo_is_per_run_reproducible_and_bounded() {
        let d = Design::monte_carlo(
            1000,
            7,
            vec![
                (
                    "u".into(),
                    Distribution::Uniform {
                        low: 1.0,
                        high: 3.0,
                    },
                ),
                (
                    "n".into(),
                    Distribution::Normal {
                        mean: 0.0,
                        std: 1.0,
                        min: -0.5,
                        max: 2.0,
                    },
                ),
                (
                    "l".into(),
                    Distribution::LogNormal {
                        median: 2.0,
                        sigma: 0.3,
                        min: 0.0,
                        max: f64::INFINITY,
                    },
                ),
            ],
        );
        let a: Vec<_> = (0..1000).map(|i| d.point(i).unwrap()).collect();
        // Any order of evaluation gives the same values.
        assert_eq!(d.point(999).unwrap(), a[999]);
        assert!(a
            .iter()
            .all(|p| (1.0..3.0).contains(&p[0]) && (-0.5..=2.0).contains(&p[1]) && p[2] > 0.0));
        let mean_u = a.iter().map(|p| p[0]).sum::<f64>() / 1000.0;
        assert!((mean_u - 2.0).abs() < 0.06, "{mean_u}");
        let mut logs: Vec<f64> = a.iter().map(|p| p[2].ln()).collect();
        logs.sort_by(f64::total_cmp);
        assert!(
            (logs[500].exp() - 2.0).abs() < 0.1,
            "median {}",
            logs[500].exp()
        );
        let other = Design::monte_carlo(
            1000,
            8,
            vec![(
                "u".into(),
                Distribution::Uniform {
                    low: 1.0,
                    high: 3.0,
                },
            )],
        );
        assert_ne!(other.point(0).unwrap()[0], a[0][0]);
    }

    #[test]
    fn identification_draws_have_the_given_correlation() {
        let u = ParamUncertainty {
            parameters: vec!["J_w".into(), "B_vk".into()],
            std_errors: vec![0.01, 0.5],
            correlation: vec![vec![1.0, -0.8], vec![-0.8, 1.0]],
        };
        let d = Design::identification(4000, 3, &Params::default(), &u, "u").unwrap();
        let x: Vec<_> = (0..4000).map(|i| d.point(i).unwrap()).collect();
        let m = |k: usize| x.iter().map(|p| p[k]).sum::<f64>() / 4000.0;
        let (m0, m1) = (m(0), m(1));
        assert!(
            (m0 - 0.43).abs() < 1e-3 && (m1 - 6.85).abs() < 0.05,
            "{m0} {m1}"
        );
        let cov = x.iter().map(|p| (p[0] - m0) * (p[1] - m1)).sum::<f64>() / 4000.0;
        let s = |k: usize, mk: f64| {
            (x.iter().map(|p| (p[k] - mk).powi(2)).sum::<f64>() / 4000.0).sqrt()
        };
        let r = cov / (s(0, m0) * s(1, m1));
        assert!((r + 0.8).abs() < 0.03, "correlation {r}");
        assert!((s(1, m1) - 0.5).abs() < 0.03);
        let mut bad = u;
        bad.parameters[1] = "B_xx".into();
        assert!(Design::identification(1, 1, &Params::default(), &bad, "u")
            .unwrap_err()
            .contains("\"B_xx\""));
    }
}
