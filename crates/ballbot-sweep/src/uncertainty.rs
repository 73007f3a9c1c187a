//! The uncertainty of an identification: the free parameters' standard errors and their
//! correlation matrix, as `ballbot identify -o FILE` writes it beside the parameter file and a
//! sweep's `[identification]` design reads it (docs/SWEEPS.md).

use std::path::{Path, PathBuf};

use crate::SweepError;
use serde::{Deserialize, Serialize};

/// Standard errors and correlation of the identified parameters, by their plant names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamUncertainty {
    /// Plant parameter names, in the order of the vectors and the matrix.
    pub parameters: Vec<String>,
    pub std_errors: Vec<f64>,
    /// Row by row, symmetric, ones on the diagonal.
    pub correlation: Vec<Vec<f64>>,
}

/// The uncertainty file beside a parameter file: `ident.toml` -> `ident.uncertainty.toml`.
pub fn beside(params: &Path) -> PathBuf {
    let stem = params
        .file_stem()
        .map_or("params".into(), |s| s.to_string_lossy().into_owned());
    params.with_file_name(format!("{stem}.uncertainty.toml"))
}

impl ParamUncertainty {
    /// Checks shapes and values; `at` names the file in messages.
    pub fn check(&self, at: &str) -> Result<(), SweepError> {
        let n = self.parameters.len();
        if n == 0 {
            return Err(SweepError::Input(format!("{at}: parameters is empty")));
        }
        if self.std_errors.len() != n {
            return Err(SweepError::Input(format!(
                "{at}: std_errors has {} values for {n} parameters",
                self.std_errors.len()
            )));
        }
        for (name, s) in self.parameters.iter().zip(&self.std_errors) {
            if !(s.is_finite() && *s >= 0.0) {
                return Err(SweepError::Input(format!(
                    "{at}: std_errors of {name} = {s}: a standard error must be finite and not negative"
                )));
            }
        }
        if self.correlation.len() != n || self.correlation.iter().any(|r| r.len() != n) {
            return Err(SweepError::Input(format!(
                "{at}: correlation must be {n} x {n}"
            )));
        }
        for i in 0..n {
            for j in 0..n {
                let c = self.correlation[i][j];
                let (a, b) = (&self.parameters[i], &self.parameters[j]);
                if !(c.is_finite() && c.abs() <= 1.0 + 1e-9) {
                    return Err(SweepError::Input(format!(
                        "{at}: correlation of {a} and {b} = {c}: must be in [-1, 1]"
                    )));
                }
                if (c - self.correlation[j][i]).abs() > 1e-9 {
                    return Err(SweepError::Input(format!(
                        "{at}: correlation is not symmetric at {a}, {b}"
                    )));
                }
            }
            if (self.correlation[i][i] - 1.0).abs() > 1e-9 {
                return Err(SweepError::Input(format!(
                    "{at}: correlation of {} with itself must be 1",
                    self.parameters[i]
                )));
            }
        }
        let mut seen = std::collections::BTreeSet::new();
        for p in &self.parameters {
            if !seen.insert(p) {
                return Err(SweepError::Input(format!(
                    "{at}: parameter {p:?} is listed twice"
                )));
            }
        }
        Ok(())
    }

    /// The uncertainty of the other parameters when `names` are left out: their standard
    /// errors and correlations as they are (the marginal of a normal distribution).
    pub fn without(self, names: &[&str]) -> ParamUncertainty {
        let keep: Vec<usize> = (0..self.parameters.len())
            .filter(|&i| !names.contains(&self.parameters[i].as_str()))
            .collect();
        ParamUncertainty {
            parameters: keep.iter().map(|&i| self.parameters[i].clone()).collect(),
            std_errors: keep.iter().map(|&i| self.std_errors[i]).collect(),
            correlation: keep
                .iter()
                .map(|&i| keep.iter().map(|&j| self.correlation[i][j]).collect())
                .collect(),
        }
    }

    pub fn load(path: &Path) -> Result<ParamUncertainty, SweepError> {
        let at = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::Input(format!("cannot read {at}: {e}")))?;
        let u: ParamUncertainty =
            toml::from_str(&text).map_err(|e| SweepError::Input(format!("{at}: {e}")))?;
        u.check(&at)?;
        Ok(u)
    }

    pub fn save(&self, path: &Path) -> Result<(), SweepError> {
        let body = toml::to_string(self)
            .map_err(|e| SweepError::Output(format!("{}: {e}", path.display())))?;
        let text = format!(
            "# Standard errors and correlation of the identified parameters (ballbot identify);\n\
             # a sweep's [identification] design draws from them (docs/SWEEPS.md).\n{body}"
        );
        std::fs::write(path, text)
            .map_err(|e| SweepError::Output(format!("cannot write {}: {e}", path.display())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saves_loads_and_refuses_bad_values() {
        let d = tempfile::tempdir().unwrap();
        let u = ParamUncertainty {
            parameters: vec!["J_w".into(), "B_vk".into()],
            std_errors: vec![0.01, 0.2],
            correlation: vec![vec![1.0, 0.3], vec![0.3, 1.0]],
        };
        let p = d.path().join("x.uncertainty.toml");
        u.save(&p).unwrap();
        assert_eq!(ParamUncertainty::load(&p).unwrap(), u);
        assert_eq!(
            beside(Path::new("a/ident.toml")),
            Path::new("a/ident.uncertainty.toml")
        );
        let three = ParamUncertainty {
            parameters: vec!["J_w".into(), "G_z".into(), "B_vk".into()],
            std_errors: vec![0.01, 0.05, 0.2],
            correlation: vec![
                vec![1.0, 0.1, 0.3],
                vec![0.1, 1.0, -0.2],
                vec![0.3, -0.2, 1.0],
            ],
        };
        assert_eq!(three.without(&["G_z", "Q_z"]), u);
        let mut bad = u.clone();
        bad.std_errors[1] = -1.0;
        let e = bad.check("f").unwrap_err();
        assert!(matches!(e, SweepError::Input(_)), "{e:?}");
        assert!(e.to_string().contains("std_errors of B_vk = -1"), "{e}");
        let mut bad = u;
        bad.correlation[0][1] = 0.5;
        assert!(bad
            .check("f")
            .unwrap_err()
            .to_string()
            .contains("not symmetric"));
    }
}
