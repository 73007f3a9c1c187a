//! The SWEEP.toml format (docs/SWEEPS.md): what the file may say, read with serde, and the checks
//! that need no FMU (ranges, standard deviations, one design). Every refusal names its field.

use crate::SweepError;
use std::path::{Path, PathBuf};

use ballbot_master::scenarios::Plant;
use serde::Deserialize;

/// The file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// A scenario of `ballbot list`.
    pub scenario: String,
    /// The plant model: "planar" (default), "3d", or "both" (the sweep once per plant, and a
    /// figure of where they disagree).
    pub plant: Option<String>,
    /// A controller FMU of the user's in place of BalanceController (relative to the file); the
    /// scenario's controller settings are then not set, and its own parameters can be swept.
    pub controller: Option<PathBuf>,
    /// Inputs of that controller meant to stay at their start value (any other input that no
    /// output or signal sets is refused).
    #[serde(default)]
    pub allow_unconnected: Vec<String>,
    /// The controller's `mode`: "pd", "lqr", "two_loop" or "double_loop" (default: the scenario's).
    pub mode: Option<String>,
    /// Stop time [s] (default: the scenario's).
    pub stop_time: Option<f64>,
    /// Seed of the Monte Carlo designs (default 1).
    pub seed: Option<u64>,
    /// Start values set in every run, by parameter name (as the design's names).
    #[serde(default)]
    pub fixed: std::collections::BTreeMap<String, f64>,
    /// What counts as a success.
    #[serde(default)]
    pub criteria: Criteria,
    /// The metric a 2-D grid's heat map shows (default "peak_tilt_deg"; any metric column).
    pub heat_map_metric: Option<String>,
    /// A full-factorial grid, one axis per entry (the first axis varies fastest).
    #[serde(default)]
    pub grid: Vec<GridAxis>,
    pub monte_carlo: Option<MonteCarlo>,
    pub identification: Option<FromIdentification>,
}

/// When a run is a success.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Criteria {
    /// A tilt beyond this [deg] is a fall; the run stops there.
    pub fall_tilt_deg: f64,
    /// Largest final distance from the position target [m].
    pub max_final_position_error_m: f64,
    /// Largest final heading error [deg].
    pub max_final_heading_error_deg: f64,
    /// Require the run to settle (tilt, position and heading inside the summary's bands).
    pub require_settled: bool,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            fall_tilt_deg: ballbot_master::FALL_TILT_DEG,
            max_final_position_error_m: 0.05,
            max_final_heading_error_deg: 2.0,
            require_settled: false,
        }
    }
}

/// One grid axis: `from`/`to`/`steps`, or explicit `values`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxis {
    pub name: String,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub steps: Option<usize>,
    pub values: Option<Vec<f64>>,
}

/// Monte Carlo from distributions per parameter.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarlo {
    pub runs: usize,
    #[serde(rename = "parameter")]
    pub parameters: Vec<Draw>,
}

/// One parameter's distribution, as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Draw {
    pub name: String,
    /// "uniform", "normal" or "log-normal".
    pub distribution: String,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub mean: Option<f64>,
    pub std: Option<f64>,
    /// Log-normal: the median (exp of the log's mean) and `sigma`, the log's standard deviation.
    pub median: Option<f64>,
    pub sigma: Option<f64>,
    /// Bounds of a normal or log-normal draw (values outside are drawn again).
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// Monte Carlo from an identification result (`ballbot identify -o FILE` writes both files).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FromIdentification {
    pub runs: usize,
    /// The parameter file, relative to the SWEEP.toml.
    pub params: PathBuf,
    /// Standard errors and correlation (default: beside `params`, see
    /// [`crate::uncertainty::beside`]).
    pub uncertainty: Option<PathBuf>,
}

/// A checked distribution.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    Uniform {
        low: f64,
        high: f64,
    },
    Normal {
        mean: f64,
        std: f64,
        min: f64,
        max: f64,
    },
    LogNormal {
        median: f64,
        sigma: f64,
        min: f64,
        max: f64,
    },
}

/// A checked design, before the names are matched to the FMUs.
#[derive(Clone, Debug)]
pub enum DesignSpec {
    Grid(Vec<(String, Vec<f64>)>),
    MonteCarlo {
        runs: usize,
        draws: Vec<(String, Distribution)>,
    },
    Identification {
        runs: usize,
        params: PathBuf,
        uncertainty: PathBuf,
    },
}

/// Which plant models a sweep runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantChoice {
    One(Plant),
    /// Every run on each plant: two tables and a comparison (docs/SWEEPS.md).
    Both,
}

impl PlantChoice {
    /// The plants, in the order they run.
    pub fn plants(self) -> Vec<Plant> {
        match self {
            PlantChoice::One(p) => vec![p],
            PlantChoice::Both => Plant::ALL.to_vec(),
        }
    }
}

/// The file, checked.
#[derive(Clone, Debug)]
pub struct SweepSpec {
    pub scenario: String,
    pub plant: PlantChoice,
    /// The user's controller FMU (`controller =`, or `ballbot sweep --controller`).
    pub controller: Option<PathBuf>,
    pub allow_unconnected: Vec<String>,
    pub mode: Option<f64>,
    pub stop_time: Option<f64>,
    pub seed: u64,
    pub fixed: Vec<(String, f64)>,
    pub criteria: Criteria,
    pub heat_map_metric: &'static str,
    pub design: DesignSpec,
}

/// The controller's mode names (crates/ballbot-master/src/scenarios.rs `mode`).
pub const MODES: [(&str, f64); 4] = [
    ("pd", ballbot_master::scenarios::mode::PD),
    ("lqr", ballbot_master::scenarios::mode::LQR),
    ("two_loop", ballbot_master::scenarios::mode::TWO_LOOP),
    ("double_loop", ballbot_master::scenarios::mode::DOUBLE_LOOP),
];

/// Most runs one sweep may have (a grid's product included): the table must fit a disk.
pub const MAX_RUNS: usize = 100_000_000;

fn finite(field: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{field} = {v}: must be a finite number"))
    }
}

fn need(field: &str, v: Option<f64>) -> Result<f64, String> {
    finite(field, v.ok_or_else(|| format!("{field} is missing"))?)
}

fn no(field: &str, v: Option<f64>, kind: &str) -> Result<(), String> {
    match v {
        Some(_) => Err(format!("{field} does not apply to a {kind} distribution")),
        None => Ok(()),
    }
}

/// Probability that a standard normal value lies in (a, b).
fn normal_mass(a: f64, b: f64) -> f64 {
    let cdf = |x: f64| 0.5 * erfc(-x / std::f64::consts::SQRT_2);
    cdf(b) - cdf(a)
}

/// The complementary error function, to 1.2e-7 relative: the published Chebyshev fit of its
/// exponent (Press et al., Numerical Recipes, section 6.2). Only bounds are checked with it.
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// Bounds of a truncated draw: both optional, `min < max`, and keeping at least one in 10^4 of
/// the distribution, so that redrawing ends.
fn bounds(at: &str, d: &Draw, mass: impl Fn(f64, f64) -> f64) -> Result<(f64, f64), String> {
    let min = d
        .min
        .map_or(Ok(f64::NEG_INFINITY), |v| finite(&format!("{at}.min"), v))?;
    let max = d
        .max
        .map_or(Ok(f64::INFINITY), |v| finite(&format!("{at}.max"), v))?;
    if min >= max {
        return Err(format!("{at}: min = {min} must be below max = {max}"));
    }
    let kept = mass(min, max);
    if kept.is_nan() || kept < 1e-4 {
        return Err(format!(
            "{at}: the bounds [{min}, {max}] keep only {kept:.1e} of the distribution"
        ));
    }
    Ok((min, max))
}

/// Checks one distribution.
pub fn distribution(at: &str, d: &Draw) -> Result<Distribution, String> {
    let f = |k: &str| format!("{at}.{k}");
    match d.distribution.as_str() {
        "uniform" => {
            for (k, v) in [
                ("mean", d.mean),
                ("std", d.std),
                ("median", d.median),
                ("sigma", d.sigma),
            ] {
                no(&f(k), v, "uniform")?;
            }
            no(&f("min"), d.min, "uniform (low and high bound it)")?;
            no(&f("max"), d.max, "uniform (low and high bound it)")?;
            let low = need(&f("low"), d.low)?;
            let high = need(&f("high"), d.high)?;
            if low >= high {
                return Err(format!("{at}: low = {low} must be below high = {high}"));
            }
            Ok(Distribution::Uniform { low, high })
        }
        "normal" => {
            for (k, v) in [
                ("low", d.low),
                ("high", d.high),
                ("median", d.median),
                ("sigma", d.sigma),
            ] {
                no(&f(k), v, "normal")?;
            }
            let mean = need(&f("mean"), d.mean)?;
            let std = need(&f("std"), d.std)?;
            if std <= 0.0 {
                return Err(format!(
                    "{} = {std}: a standard deviation must be positive",
                    f("std")
                ));
            }
            let (min, max) = bounds(at, d, |a, b| {
                normal_mass((a - mean) / std, (b - mean) / std)
            })?;
            Ok(Distribution::Normal {
                mean,
                std,
                min,
                max,
            })
        }
        "log-normal" => {
            for (k, v) in [
                ("low", d.low),
                ("high", d.high),
                ("mean", d.mean),
                ("std", d.std),
            ] {
                no(&f(k), v, "log-normal (it takes median and sigma)")?;
            }
            let median = need(&f("median"), d.median)?;
            let sigma = need(&f("sigma"), d.sigma)?;
            if median <= 0.0 {
                return Err(format!("{} = {median}: must be positive", f("median")));
            }
            if sigma <= 0.0 {
                return Err(format!(
                    "{} = {sigma}: a standard deviation must be positive",
                    f("sigma")
                ));
            }
            let (min, max) = bounds(at, d, |a, b| {
                let z = |x: f64| {
                    if x <= 0.0 {
                        f64::NEG_INFINITY
                    } else {
                        (x / median).ln() / sigma
                    }
                };
                normal_mass(z(a), z(b))
            })?;
            Ok(Distribution::LogNormal {
                median,
                sigma,
                min,
                max,
            })
        }
        other => Err(format!(
            "{} = {other:?}: expected \"uniform\", \"normal\" or \"log-normal\"",
            f("distribution")
        )),
    }
}

fn grid_axis(at: &str, a: &GridAxis) -> Result<Vec<f64>, String> {
    let values = match (&a.values, a.from, a.to, a.steps) {
        (Some(v), None, None, None) => {
            if v.is_empty() {
                return Err(format!("{at}.values is empty"));
            }
            for (k, x) in v.iter().enumerate() {
                finite(&format!("{at}.values[{k}]"), *x)?;
            }
            v.clone()
        }
        (None, from, to, steps) => {
            let from = need(&format!("{at}.from"), from)?;
            let to = need(&format!("{at}.to"), to)?;
            let steps = steps.ok_or_else(|| format!("{at}.steps is missing"))?;
            if steps == 0 || steps > MAX_RUNS {
                return Err(format!("{at}.steps = {steps}: must be 1 to {MAX_RUNS}"));
            }
            if steps == 1 && from != to {
                return Err(format!(
                    "{at}: steps = 1 needs from = to (here {from} and {to})"
                ));
            }
            if steps > 1 && from >= to {
                return Err(format!("{at}: from = {from} must be below to = {to}"));
            }
            (0..steps)
                .map(|k| {
                    if steps == 1 {
                        from
                    } else {
                        from + (to - from) * k as f64 / (steps - 1) as f64
                    }
                })
                .collect()
        }
        _ => return Err(format!("{at}: give either values or from, to and steps")),
    };
    Ok(values)
}

fn unique<'a>(names: impl Iterator<Item = (String, &'a str)>) -> Result<(), String> {
    let mut seen = std::collections::BTreeMap::new();
    for (at, n) in names {
        if let Some(first) = seen.insert(n.to_string(), at.clone()) {
            return Err(format!("{at}: parameter {n:?} is already given in {first}"));
        }
    }
    Ok(())
}

impl SweepSpec {
    /// Reads and checks `path`; relative paths inside it are taken from its directory.
    pub fn load(path: &Path) -> Result<SweepSpec, SweepError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SweepError::Input(format!("cannot read {}: {e}", path.display())))?;
        let dir = path.parent().unwrap_or(Path::new(""));
        SweepSpec::parse(&text, dir).map_err(|e| e.context(|e| format!("{}: {e}", path.display())))
    }

    /// Checks the text of a SWEEP.toml; `dir` resolves its relative paths.
    pub fn parse(text: &str, dir: &Path) -> Result<SweepSpec, SweepError> {
        SweepSpec::parse_text(text, dir).map_err(SweepError::config)
    }

    /// [`SweepSpec::parse`] with its message as text.
    fn parse_text(text: &str, dir: &Path) -> Result<SweepSpec, String> {
        let f: SweepFile = toml::from_str(text).map_err(|e| e.to_string())?;
        let plant =
            match f.plant.as_deref() {
                None => PlantChoice::One(Plant::Planar),
                Some("both") => PlantChoice::Both,
                Some(p) => PlantChoice::One(p.parse().map_err(|_| {
                    format!("plant = {p:?}: expected \"planar\", \"3d\" or \"both\"")
                })?),
            };
        let mode = match &f.mode {
            None => None,
            Some(m) => Some(
                MODES
                    .iter()
                    .find(|(n, _)| n == m)
                    .map(|(_, v)| *v)
                    .ok_or_else(|| {
                        let names: Vec<&str> = MODES.iter().map(|(n, _)| *n).collect();
                        format!("mode = {m:?}: expected one of {}", names.join(", "))
                    })?,
            ),
        };
        if let Some(t) = f.stop_time {
            if !(t.is_finite() && t > 0.0) {
                return Err(format!(
                    "stop_time = {t}: must be a positive number of seconds"
                ));
            }
        }
        let c = &f.criteria;
        for (k, v) in [
            ("criteria.fall_tilt_deg", c.fall_tilt_deg),
            (
                "criteria.max_final_position_error_m",
                c.max_final_position_error_m,
            ),
            (
                "criteria.max_final_heading_error_deg",
                c.max_final_heading_error_deg,
            ),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{k} = {v}: must be a positive number"));
            }
        }
        let heat_map_metric = match &f.heat_map_metric {
            None => "peak_tilt_deg",
            Some(m) => crate::row::QUANTITIES
                .iter()
                .copied()
                .find(|q| q == m)
                .ok_or_else(|| {
                    format!(
                        "heat_map_metric = {m:?}: expected one of {}",
                        crate::row::QUANTITIES.join(", ")
                    )
                })?,
        };
        let mut fixed = Vec::new();
        for (k, v) in &f.fixed {
            fixed.push((k.clone(), finite(&format!("fixed.{k}"), *v)?));
        }
        let designs = [
            !f.grid.is_empty(),
            f.monte_carlo.is_some(),
            f.identification.is_some(),
        ];
        if designs.iter().filter(|d| **d).count() != 1 {
            return Err(
                "give exactly one design: [[grid]] axes, [monte_carlo] or [identification]".into(),
            );
        }
        let runs_ok = |at: &str, runs: usize| {
            if runs == 0 || runs > MAX_RUNS {
                Err(format!("{at}.runs = {runs}: must be 1 to {MAX_RUNS}"))
            } else {
                Ok(())
            }
        };
        let design = if let Some(mc) = &f.monte_carlo {
            runs_ok("monte_carlo", mc.runs)?;
            if mc.parameters.is_empty() {
                return Err("monte_carlo: no [[monte_carlo.parameter]] given".into());
            }
            let mut draws = Vec::new();
            for (k, d) in mc.parameters.iter().enumerate() {
                let at = format!("monte_carlo.parameter[{k}] ({})", d.name);
                draws.push((d.name.clone(), distribution(&at, d)?));
            }
            unique(
                mc.parameters
                    .iter()
                    .enumerate()
                    .map(|(k, d)| (format!("monte_carlo.parameter[{k}]"), d.name.as_str())),
            )?;
            DesignSpec::MonteCarlo {
                runs: mc.runs,
                draws,
            }
        } else if let Some(id) = &f.identification {
            runs_ok("identification", id.runs)?;
            let params = dir.join(&id.params);
            let uncertainty = id
                .uncertainty
                .as_ref()
                .map_or_else(|| crate::uncertainty::beside(&params), |u| dir.join(u));
            DesignSpec::Identification {
                runs: id.runs,
                params,
                uncertainty,
            }
        } else {
            let mut axes = Vec::new();
            let mut total: usize = 1;
            for (k, a) in f.grid.iter().enumerate() {
                let at = format!("grid[{k}] ({})", a.name);
                let v = grid_axis(&at, a)?;
                total = total
                    .checked_mul(v.len())
                    .filter(|t| *t <= MAX_RUNS)
                    .ok_or_else(|| format!("grid: more than {MAX_RUNS} runs"))?;
                axes.push((a.name.clone(), v));
            }
            unique(
                f.grid
                    .iter()
                    .enumerate()
                    .map(|(k, a)| (format!("grid[{k}]"), a.name.as_str())),
            )?;
            DesignSpec::Grid(axes)
        };
        Ok(SweepSpec {
            scenario: f.scenario,
            plant,
            controller: f.controller.map(|c| dir.join(c)),
            allow_unconnected: f.allow_unconnected,
            mode,
            stop_time: f.stop_time,
            seed: f.seed.unwrap_or(1),
            fixed,
            criteria: f.criteria,
            heat_map_metric,
            design,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        SweepSpec::parse(text, Path::new("."))
            .expect_err("refused")
            .to_string()
    }

    #[test]
    fn erfc_matches_known_values() {
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((erfc(1.0) - 0.157_299_207_050_285_1).abs() < 1e-7);
        assert!((erfc(-1.0) - 1.842_700_792_949_715).abs() < 1e-7);
        assert!((normal_mass(-1.96, 1.96) - 0.95).abs() < 1e-3);
    }

    #[test]
    fn a_grid_reads_with_its_values() {
        let s = SweepSpec::parse(
            "scenario = \"two_loop\"\nmode = \"two_loop\"\n[[grid]]\nname = \"added_mass\"\nfrom = 0.0\nto = 2.0\nsteps = 5\n[[grid]]\nname = \"B_vk\"\nvalues = [1.0, 15.0]\n",
            Path::new("."),
        )
        .unwrap();
        let DesignSpec::Grid(axes) = s.design else {
            panic!("a grid")
        };
        assert_eq!(axes[0].1, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert_eq!(axes[1].0, "B_vk");
        assert_eq!(s.mode, Some(3.0));
        assert_eq!(s.plant, PlantChoice::One(Plant::Planar));
        let text =
            "scenario = \"spin_5\"\nplant = \"3d\"\n[[grid]]\nname = \"B_vk\"\nvalues = [1.0]\n";
        let s = SweepSpec::parse(text, Path::new(".")).unwrap();
        assert_eq!(s.plant, PlantChoice::One(Plant::ThreeD));
        let s = SweepSpec::parse(&text.replace("\"3d\"", "\"both\""), Path::new(".")).unwrap();
        assert_eq!(s.plant.plants(), Plant::ALL);
        let e = SweepSpec::parse(&text.replace("\"3d\"", "\"3-d\""), Path::new(".")).unwrap_err();
        assert!(e.to_string().contains("plant = \"3-d\""), "{e}");
        assert_eq!(e.key(), Some("plant"), "{e:?}");
    }

    #[test]
    fn refusals_name_the_field() {
        let head = "scenario = \"balance\"\n";
        let e = err(&format!(
            "{head}[[grid]]\nname = \"B_vk\"\nfrom = 5.0\nto = 1.0\nsteps = 3\n"
        ));
        assert!(
            e.contains("grid[0] (B_vk)") && e.contains("from = 5"),
            "{e}"
        );
        let e = err(&format!("{head}[monte_carlo]\nruns = 10\n[[monte_carlo.parameter]]\nname = \"J_w\"\ndistribution = \"normal\"\nmean = 0.4\nstd = -0.1\n"));
        assert!(
            e.contains("monte_carlo.parameter[0] (J_w).std = -0.1"),
            "{e}"
        );
        let e = err(&format!("{head}[monte_carlo]\nruns = 10\n[[monte_carlo.parameter]]\nname = \"J_w\"\ndistribution = \"uniform\"\nlow = 2.0\nhigh = 1.0\n"));
        assert!(e.contains("low = 2 must be below high = 1"), "{e}");
        let e = err(&format!("{head}[monte_carlo]\nruns = 10\n[[monte_carlo.parameter]]\nname = \"J_w\"\ndistribution = \"normal\"\nmean = 0.4\nstd = 0.01\nmin = 1.0\n"));
        assert!(e.contains("keep only"), "{e}");
        let e = err(&format!(
            "{head}[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 2.0\nstepz = 3\n"
        ));
        assert!(e.contains("stepz"), "{e}");
        let e = err(&format!(
            "{head}mode = \"fast\"\n[[grid]]\nname = \"B_vk\"\nvalues = [1.0]\n"
        ));
        assert!(e.contains("mode = \"fast\""), "{e}");
        assert!(err(head).contains("exactly one design"));
        let e = err(&format!("{head}[[grid]]\nname = \"B_vk\"\nvalues = [1.0]\n[[grid]]\nname = \"B_vk\"\nvalues = [2.0]\n"));
        assert!(
            e.contains("grid[1]") && e.contains("already given in grid[0]"),
            "{e}"
        );
        let e = err(&format!(
            "{head}[criteria]\nfall_tilt_deg = -1.0\n[[grid]]\nname = \"B_vk\"\nvalues = [1.0]\n"
        ));
        assert!(e.contains("criteria.fall_tilt_deg"), "{e}");
    }
}
