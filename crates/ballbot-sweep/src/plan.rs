//! A sweep ready to run: the checked file with its names matched to the FMUs, the scenario as
//! every run starts from, and one run through the three FMUs with its metrics.

use crate::SweepError;
use ballbot_master::MasterError;
use std::collections::BTreeMap;

use ballbot_master::scenarios::{self, FmuSet, Plant, RunOptions, Scenario};
use ballbot_master::summarize;
use ballbot_master::Recording;
use ballbot_master::System;
use ballbot_model::model::Params;

use crate::design::Design;
use crate::row::{RunMetrics, Status, SweepRow};
use crate::spec::{Criteria, DesignSpec, PlantChoice, SweepSpec};
use crate::target::{
    apply, signal_rate_target, signal_target, FmuParameters, Target, SIGNAL_PREFIX,
    SIGNAL_RATE_PREFIX,
};
use crate::uncertainty::ParamUncertainty;

/// Everything a worker needs to make run `i`.
#[derive(Clone, Debug)]
pub struct Plan {
    pub scenario: Scenario,
    /// The plant model `fmus.plant` is.
    pub plant: Plant,
    pub fmus: FmuSet,
    pub opts: RunOptions,
    pub design: Design,
    pub criteria: Criteria,
    /// The metric of a 2-D grid's heat map.
    pub heat_map_metric: &'static str,
    /// Set in every run, before the design's values.
    fixed: Vec<(Target, f64)>,
    /// The targets of the design's names.
    targets: Vec<Target>,
}

/// What stops a run that fell (it is not an error of the run).
const FELL: &str = "the body fell";

const RAD: f64 = std::f64::consts::PI / 180.0;

impl Plan {
    /// Matches `spec` to the FMUs of `fmus` (whose plant is the one `spec` names): every name
    /// must be a parameter of the plant or controller FMU (or `added_mass`), an identification's
    /// files must load and match the plant. Nothing runs before all of this holds. A sweep on
    /// both plants has a plan per plant ([`Plan::for_plant`]).
    pub fn new(spec: &SweepSpec, fmus: &FmuSet) -> Result<Plan, SweepError> {
        match spec.plant {
            PlantChoice::One(plant) => Plan::for_plant(spec, fmus, plant),
            PlantChoice::Both => Err(SweepError::config(
                "plant = \"both\" runs the sweep once per plant: one plan for each",
            )),
        }
    }

    /// [`Plan::new`] on `plant`, whose FMU is `fmus.plant`.
    pub fn for_plant(spec: &SweepSpec, fmus: &FmuSet, plant: Plant) -> Result<Plan, SweepError> {
        let mut scenario = scenarios::by_name(&spec.scenario)
            .map_err(|e| SweepError::config(format!("scenario: {e}")))?;
        let mut fmus = fmus.clone();
        let mut opts = RunOptions::default();
        if let Some(c) = &spec.controller {
            if !c.is_file() {
                return Err(SweepError::config(format!(
                    "controller {}: no such file",
                    c.display()
                )));
            }
            fmus.controller = c.clone();
            // The scenario's controller settings (mode, gains) are BalanceController's.
            scenario.controller.clear();
            opts.speed_loops = !scenarios::drives_plant_directly(c)?;
            opts.check_controller_inputs = true;
            opts.allow_unconnected = spec.allow_unconnected.clone();
        } else if !spec.allow_unconnected.is_empty() {
            return Err(SweepError::config(
                "allow_unconnected applies to the inputs of a controller = FMU",
            ));
        }
        let fmus = &fmus;
        let known = FmuParameters::read(fmus)?;
        let design = match &spec.design {
            DesignSpec::Grid(axes) => Design::grid(axes.clone()),
            DesignSpec::MonteCarlo { runs, draws } => {
                Design::monte_carlo(*runs, spec.seed, draws.clone())
            }
            DesignSpec::Identification {
                runs,
                params,
                uncertainty,
            } => {
                let p = Params::load(params).map_err(|e| {
                    SweepError::Input(format!("identification.params {}: {e}", params.display()))
                })?;
                let at = format!("identification.uncertainty {}", uncertainty.display());
                // The planar heading's G_z and Q_z have no counterpart on the 3-D plant: their
                // values and their share of the uncertainty (the marginal of the rest) drop out.
                let u = ParamUncertainty::load(uncertainty)
                    .map_err(|e| e.context(|m| format!("identification.uncertainty: {m}")))?
                    .without(plant.lacks());
                for name in &u.parameters {
                    if !known.plant.contains(name) {
                        return Err(SweepError::config(format!(
                            "{at}: {name:?} is not a parameter of the plant FMU"
                        )));
                    }
                }
                for (name, _) in p.fields() {
                    if !known.plant.contains(name) && !plant.lacks().contains(&name) {
                        return Err(SweepError::config(format!(
                            "identification.params {}: {name:?} is not a parameter of the plant FMU",
                            params.display()
                        )));
                    }
                }
                scenario = scenario.with_plant_params_for(&p, plant);
                Design::identification(*runs, spec.seed, &p, &u, &at).map_err(SweepError::config)?
            }
        };
        let what = match &spec.design {
            DesignSpec::Grid(_) => "grid",
            DesignSpec::MonteCarlo { .. } => "monte_carlo.parameter",
            DesignSpec::Identification { .. } => "identification",
        };
        let resolve = |at: &str, n: &str| {
            if let Some(input) = n.strip_prefix(SIGNAL_RATE_PREFIX) {
                signal_rate_target(at, input, &scenario.signals)
            } else if let Some(input) = n.strip_prefix(SIGNAL_PREFIX) {
                signal_target(at, input, &scenario.signals)
            } else {
                known.resolve(at, n)
            }
        };
        let targets = design
            .names
            .iter()
            .enumerate()
            .map(|(k, n)| resolve(&format!("{what}[{k}] ({n})"), n))
            .collect::<Result<Vec<_>, _>>()
            .map_err(SweepError::config)?;
        let mut fixed = Vec::new();
        for (k, v) in &spec.fixed {
            let t = resolve(&format!("fixed.{k}"), k).map_err(SweepError::config)?;
            if targets.contains(&t) {
                return Err(SweepError::config(format!(
                    "fixed.{k}: the design already varies it"
                )));
            }
            fixed.push((t, *v));
        }
        if let Some(m) = spec.mode {
            scenario.controller.retain(|(k, _)| *k != "mode");
            scenario.controller.push(("mode", m));
        }
        // Every controller setting must be a parameter of the controller FMU: a mode for a
        // controller without one would make every run an error.
        for (k, _) in &scenario.controller {
            if known.controller.contains(*k) {
                continue;
            }
            return Err(SweepError::config(if *k == "mode" && spec.mode.is_some() {
                format!(
                    "mode: the controller {} has no parameter \"mode\"; mode = sets \
                     BalanceController's controller law: leave it out for a controller of your own",
                    fmus.controller.display()
                )
            } else {
                format!(
                    "scenario {} sets the controller parameter {k:?}, which {} does not have: \
                     give your FMU as controller = \"FILE\" (or --controller FILE), so that \
                     the scenario's BalanceController settings are not set",
                    scenario.name,
                    fmus.controller.display()
                )
            }));
        }
        if let Some(t) = spec.stop_time {
            scenario.stop_time = t;
        }
        if spec.controller.is_some() {
            // The loop as every run builds it, once: a controller input that nothing sets, or a
            // start value the FMUs refuse, stops the sweep here rather than erring in every run.
            scenarios::prepare(&scenario, fmus, &opts)?;
        }
        Ok(Plan {
            scenario,
            plant,
            fmus: fmus.clone(),
            opts,
            design,
            criteria: spec.criteria.clone(),
            heat_map_metric: spec.heat_map_metric,
            fixed,
            targets,
        })
    }

    /// Makes run `i` through the FMUs. Nothing the run meets is an error of the sweep: it is the
    /// row's status and note.
    pub fn run(&self, i: usize) -> SweepRow {
        let values = match self.design.point(i) {
            Ok(v) => v,
            Err(e) => {
                return SweepRow {
                    run: i,
                    values: vec![f64::NAN; self.design.names.len()],
                    metrics: None,
                    status: Status::Error,
                    note: e,
                }
            }
        };
        let (metrics, status, note) = match self.simulate(&values) {
            Ok((m, note)) => {
                let status = self.judge(&m);
                let note = match status {
                    Status::Failed | Status::Fell if note.is_empty() => self.why(&m),
                    _ => note,
                };
                (Some(m), status, note)
            }
            Err(e) => (None, Status::Error, e),
        };
        SweepRow {
            run: i,
            values,
            metrics,
            status,
            note,
        }
    }

    fn simulate(&self, values: &[f64]) -> Result<(RunMetrics, String), String> {
        let mut spec = scenarios::system_spec(&self.scenario, &self.fmus, &self.opts);
        let mut plant = BTreeMap::new();
        let mut controller = BTreeMap::new();
        for c in &spec.components {
            match c.name.as_str() {
                "plant" => plant = c.start.clone(),
                "controller" => controller = c.start.clone(),
                _ => {}
            }
        }
        let all: Vec<(&Target, f64)> = self
            .fixed
            .iter()
            .map(|(t, v)| (t, *v))
            .chain(self.targets.iter().zip(values.iter().copied()))
            .collect();
        // Direct settings first: an added mass moves the body's values as they then are.
        for (t, v) in all.iter().filter(|(t, _)| **t != Target::AddedMass) {
            apply(t, *v, &mut plant, &mut controller, &mut spec.signals);
        }
        for (t, v) in all.iter().filter(|(t, _)| **t == Target::AddedMass) {
            apply(t, *v, &mut plant, &mut controller, &mut spec.signals);
        }
        for c in &mut spec.components {
            match c.name.as_str() {
                "plant" => c.start = plant.clone(),
                "controller" => c.start = controller.clone(),
                _ => {}
            }
        }
        let mut sys = System::new(spec)?;
        let cols = sys.columns();
        let index = |n: &str| {
            cols.iter()
                .position(|c| c == n)
                .map(|k| k + 1)
                .ok_or_else(|| format!("the loop has no output {n}"))
        };
        let (ix, iy) = (index("theta_x")?, index("theta_y")?);
        let limit = self.criteria.fall_tilt_deg * RAD;
        let mut rec = Recording::new(cols);
        let mut fall = None;
        let result = sys.run_with(|row| {
            let tilted = row[ix].abs().max(row[iy].abs()) > limit;
            let t = row[0];
            rec.push(row.to_vec());
            if tilted {
                fall = Some(t);
                Err(MasterError::Stopped(FELL.into()))
            } else {
                Ok(())
            }
        });
        match result {
            Err(_) if fall.is_some() => {}
            Err(e) => return Err(e.to_string()),
            Ok(()) => {}
        }
        let s = summarize(self.scenario.name, &rec)?;
        Ok((
            RunMetrics {
                peak_tilt_deg: s.peak_tilt_deg,
                settling_time_s: if fall.is_some() {
                    None
                } else {
                    s.settling_time_s
                },
                final_position_error_m: s.final_position_error_m,
                final_heading_error_deg: s.final_heading_error_deg,
                peak_wheel_speed: s.peak_wheel_speed,
                fall_time_s: fall,
            },
            String::new(),
        ))
    }

    fn judge(&self, m: &RunMetrics) -> Status {
        let c = &self.criteria;
        if m.fall_time_s.is_some() {
            Status::Fell
        } else if m.final_position_error_m > c.max_final_position_error_m
            || m.final_heading_error_deg > c.max_final_heading_error_deg
            || (c.require_settled && m.settling_time_s.is_none())
            || !(m.peak_tilt_deg.is_finite() && m.final_position_error_m.is_finite())
        {
            Status::Failed
        } else {
            Status::Ok
        }
    }

    /// The criteria a run missed, in words.
    fn why(&self, m: &RunMetrics) -> String {
        let c = &self.criteria;
        if let Some(t) = m.fall_time_s {
            return format!("tilt beyond {} deg at t = {t} s", c.fall_tilt_deg);
        }
        let mut w = Vec::new();
        if m.final_position_error_m > c.max_final_position_error_m {
            w.push(format!(
                "final position error above {} m",
                c.max_final_position_error_m
            ));
        }
        if m.final_heading_error_deg > c.max_final_heading_error_deg {
            w.push(format!(
                "final heading error above {} deg",
                c.max_final_heading_error_deg
            ));
        }
        if c.require_settled && m.settling_time_s.is_none() {
            w.push("not settled".into());
        }
        if w.is_empty() {
            w.push("a metric is not finite".into());
        }
        w.join("; ")
    }
}
