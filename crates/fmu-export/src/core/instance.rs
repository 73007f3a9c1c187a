//! One FMU instance and the safe, version-neutral implementation of the common functions of
//! both FMI versions. The backends' C entry points (fmi2/entry/, fmi3/entry/) only turn pointers
//! into slices and call these.

use super::access::{check_settable, check_value, continuous_states, ValueRules};
use super::logging::{Category, Logger};
use super::state::State;
use super::status::{error, FmiResult, Refusal, Status};
use super::version::{Operation, Version};
use crate::model::{Causality, FmuModel, VarType};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// How much of what [`FmuModel::evaluate`] computes is up to date with the states, inputs,
/// parameters and time. Derived values are computed when they are read, not when their inputs
/// change: a Co-Simulation step leaves them [`Freshness::Stale`], and a read of outputs only
/// computes [`FmuModel::outputs`]. (In an FMU state this field takes the byte the earlier `dirty`
/// flag took: `All` is false, `Stale` is true.)
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Freshness {
    /// Derivatives and outputs.
    All,
    /// Nothing: something they depend on changed.
    Stale,
    /// The outputs, not the derivatives.
    Outputs,
}

/// The data of an instance: the state machine, time, all values and the model `M`, which exists
/// from initialization on. An FMU state (fmi2GetFMUstate) holds the same with the model's
/// evolving part in place of the model (`InstanceData<M::Evolving>`, snapshot.rs).
#[derive(Clone, Serialize, Deserialize)]
pub struct InstanceData<M> {
    pub state: State,
    pub time: f64,
    pub values: Vec<f64>,
    pub model: Option<M>,
    /// Which derived values are up to date with the states, inputs, parameters and time.
    pub freshness: Freshness,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    /// Co-Simulation: the previous communication step size (for fixed-step models).
    pub last_step: Option<f64>,
    /// Model Exchange: the next time event the model announced.
    pub next_event: Option<f64>,
    /// Co-Simulation: fmi2LastSuccessfulTime.
    pub last_successful_time: f64,
}

impl<X> InstanceData<X> {
    /// The same data with `model` in place of the model.
    pub fn with_model<Y>(&self, model: Option<Y>) -> InstanceData<Y> {
        InstanceData {
            state: self.state,
            time: self.time,
            values: self.values.clone(),
            model,
            freshness: self.freshness,
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
            last_step: self.last_step,
            next_event: self.next_event,
            last_successful_time: self.last_successful_time,
        }
    }
}

impl<M: FmuModel> InstanceData<M> {
    /// The state right after fmi2Instantiate (and fmi2Reset).
    pub fn fresh(start_values: &[(usize, f64)]) -> InstanceData<M> {
        let mut values: Vec<f64> = M::INFO.variables.iter().map(|v| v.start).collect();
        for &(vr, x) in start_values {
            values[vr] = x;
        }
        InstanceData {
            state: State::Instantiated,
            time: 0.0,
            values,
            model: None,
            freshness: Freshness::Stale,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            last_step: None,
            next_event: None,
            last_successful_time: 0.0,
        }
    }
}

/// One instance. Owned by the importer through the `fmi2Component` or `fmi3Instance` pointer
/// (c_abi/handle.rs).
pub struct Instance<M: FmuModel> {
    pub(crate) logger: Logger,
    /// The FMI version the instance is called through: its words and rules (version.rs).
    pub(crate) version: &'static Version,
    pub(crate) guid: String,
    pub(crate) co_simulation: bool,
    /// (state vr, derivative vr) of the continuous states.
    pub(crate) states: Vec<(usize, usize)>,
    /// Per value reference, what getting and setting it checks.
    rules: Vec<ValueRules>,
    /// The outputs and locals: the values a step, an event or an evaluation can change
    /// (parameters and inputs change only through checked sets), as runs of consecutive value
    /// references, so that the scan after a step goes over slices.
    pub(crate) computed: Vec<Range<usize>>,
    /// Start values from the FMU's resources (start_values.rs), applied at instantiation and reset.
    start_values: Vec<(usize, f64)>,
    pub(crate) data: InstanceData<M>,
    /// Initialization Mode: the model and values fmi2ExitInitializationMode would produce from
    /// what has been set so far, computed on the first read and dropped by every set. Getters read
    /// these, so a value read in Initialization Mode is the value read right after it.
    pub(crate) preview: Option<(M, Vec<f64>)>,
    /// The value references of the last two reads that passed their checks.
    reads: ReadChecks,
}

/// Reads whose value references passed the checks of [`Instance::get`], most recent first: an
/// importer reads the same one or two lists at every step, and comparing a list with one that
/// passed is cheaper than checking each reference again. Only whether each reference exists and
/// has the type asked for is kept; these do not change during an instance's life.
#[derive(Default)]
struct ReadChecks([Option<CheckedRead>; 2]);

struct CheckedRead {
    ty: VarType,
    vrs: Vec<u32>,
    /// No derivative among `vrs`.
    outputs_only: bool,
}

impl ReadChecks {
    /// Lists longer than this (a reference may be read more than once) are checked every time.
    const MAX_LEN: usize = 4096;

    /// Whether the `n` references `vr_at(0..n)` of type `ty` passed before, and if so whether
    /// they hold no derivative.
    #[inline]
    fn outputs_only(
        &mut self,
        ty: VarType,
        n: usize,
        vr_at: &impl Fn(usize) -> u32,
    ) -> Option<bool> {
        let same = |r: &Option<CheckedRead>| {
            r.as_ref().is_some_and(|r| {
                r.ty == ty
                    && r.vrs.len() == n
                    && r.vrs.iter().enumerate().all(|(k, &v)| v == vr_at(k))
            })
        };
        if same(&self.0[0]) {
            return self.0[0].as_ref().map(|r| r.outputs_only);
        }
        if same(&self.0[1]) {
            self.0.swap(0, 1);
            return self.0[0].as_ref().map(|r| r.outputs_only);
        }
        None
    }

    /// Keeps a list that passed, in place of the least recent one.
    fn remember(
        &mut self,
        ty: VarType,
        n: usize,
        vr_at: &impl Fn(usize) -> u32,
        outputs_only: bool,
    ) {
        if n > Self::MAX_LEN {
            return;
        }
        let mut vrs = self.0[1].take().map(|r| r.vrs).unwrap_or_default();
        vrs.clear();
        vrs.extend((0..n).map(vr_at));
        self.0[1] = Some(CheckedRead {
            ty,
            vrs,
            outputs_only,
        });
        self.0.swap(0, 1);
    }
}

impl<M: FmuModel> Instance<M> {
    pub fn new(
        version: &'static Version,
        logger: Logger,
        guid: String,
        co_simulation: bool,
        start_values: Vec<(usize, f64)>,
    ) -> Instance<M> {
        let states = continuous_states(&M::INFO);
        let is_state = |vr: usize| states.iter().any(|&(s, _)| s == vr);
        let rules = (0..M::INFO.variables.len())
            .map(|vr| ValueRules::of(&M::INFO.variables[vr], is_state(vr), version))
            .collect();
        Instance {
            logger,
            version,
            guid,
            co_simulation,
            states,
            rules,
            computed: runs(
                M::INFO
                    .variables
                    .iter()
                    .map(|v| matches!(v.causality, Causality::Output | Causality::Local)),
            ),
            data: InstanceData::fresh(&start_values),
            start_values,
            preview: None,
            reads: ReadChecks::default(),
        }
    }

    /// The number of continuous states (Model Exchange).
    pub fn continuous_state_count(&self) -> usize {
        self.states.len()
    }

    pub fn is_co_simulation(&self) -> bool {
        self.co_simulation
    }

    /// The state machine's state.
    pub fn state(&self) -> State {
        self.data.state
    }

    /// The instance's time.
    pub fn time(&self) -> f64 {
        self.data.time
    }

    /// The model, or a refusal before initialization (the state machine lets no call that needs
    /// it through then).
    pub(crate) fn model_of<'m>(
        model: &'m mut Option<M>,
        version: &Version,
    ) -> FmiResult<&'m mut M> {
        model.as_mut().ok_or_else(|| {
            error(format!(
                "{} has no model before {}",
                M::INFO.name,
                (version.function)(Operation::ExitInitializationMode)
            ))
        })
    }

    /// Move the state machine as both standards say after a refused call: Error puts the
    /// instance into Error (unless it is in Fatal already), Fatal into Fatal.
    pub(crate) fn fail(&mut self, status: Status) {
        match status {
            Status::Error if self.data.state != State::Fatal => self.data.state = State::Error,
            Status::Fatal => self.data.state = State::Fatal,
            _ => {}
        }
    }

    pub fn log_event(&self, message: &str) {
        self.logger.log(Status::Ok, Category::Events, message);
    }

    fn is_me(&self) -> bool {
        !self.co_simulation
    }

    /// Recompute derivatives and outputs if anything they depend on changed: in Model Exchange
    /// in its live modes, in Co-Simulation between steps (so outputs with direct feedthrough see
    /// inputs set after the step). `outputs_only`: the caller reads no derivative, so a
    /// Co-Simulation instance computes only [`FmuModel::outputs`]. A non-finite result is
    /// refused, naming the variable.
    pub fn refresh(&mut self, outputs_only: bool) -> FmiResult {
        let live = match self.data.state {
            State::EventMode | State::ContinuousTimeMode => self.is_me(),
            State::StepComplete => self.co_simulation,
            _ => false,
        };
        let outputs_only = outputs_only && self.co_simulation;
        let c = &mut self.data;
        let wanted = if outputs_only {
            Freshness::Outputs
        } else {
            Freshness::All
        };
        if !live || c.freshness == Freshness::All || c.freshness == wanted {
            return Ok(());
        }
        if !M::EVALUATES {
            c.freshness = wanted;
            return Ok(());
        }
        let model = Self::model_of(&mut c.model, self.version)?;
        if outputs_only {
            model.outputs(&mut c.values, c.time);
        } else {
            model.evaluate(&mut c.values, c.time);
        }
        c.freshness = wanted;
        non_finite_of::<M>(&c.values, &self.computed).map_or(Ok(()), |(name, x)| {
            Err(error(format!(
                "\"{name}\" evaluated to {x} at t = {}; the parameters, states or inputs are \
                 outside the range the model can compute",
                c.time
            )))
        })
    }

    /// What fmi2ExitInitializationMode makes of the current values: the initialized model and
    /// values, all finite. Works on a copy, so it can also preview initialization.
    fn initialized(&self) -> FmiResult<(M, Vec<f64>)> {
        let c = &self.data;
        let mut values = c.values.clone();
        let model = M::initialize(&mut values, c.time).map_err(error)?;
        if let Some((name, x)) = non_finite_value::<M>(&values) {
            return Err(error(format!(
                "initialization gave the non-finite value {x} for \"{name}\""
            )));
        }
        Ok((model, values))
    }

    /// Bring the values getters read up to date (see `preview`; refreshed where the mode calls
    /// for it). Read them with [`Instance::readable`] afterwards.
    pub fn prepare_read(&mut self) -> FmiResult {
        self.prepare_read_of(false)
    }

    /// [`Instance::prepare_read`] for a read of values that holds no derivative when
    /// `outputs_only`.
    fn prepare_read_of(&mut self, outputs_only: bool) -> FmiResult {
        if self.data.state == State::InitializationMode {
            if self.preview.is_none() {
                self.preview = Some(self.initialized()?);
            }
            return Ok(());
        }
        self.refresh(outputs_only)
    }

    /// The values getters read: in Initialization Mode the preview of initialization.
    pub fn readable(&self) -> &[f64] {
        match &self.preview {
            Some((_, v)) if self.data.state == State::InitializationMode => v,
            _ => &self.data.values,
        }
    }

    /// The model that goes with [`Instance::readable`].
    pub fn readable_model(&mut self) -> FmiResult<(&mut M, &[f64])> {
        match &mut self.preview {
            Some((m, v)) if self.data.state == State::InitializationMode => Ok((m, &v[..])),
            _ => Ok((
                Self::model_of(&mut self.data.model, self.version)?,
                &self.data.values[..],
            )),
        }
    }

    fn var_of(&self, vr: u32, ty: VarType) -> FmiResult<usize> {
        let vars = M::INFO.variables;
        let i = vr as usize;
        let Some(v) = vars.get(i) else {
            return Err(error(format!(
                "unknown value reference {vr} ({} has value references 0..{})",
                M::INFO.name,
                vars.len().saturating_sub(1)
            )));
        };
        if v.ty != ty {
            let name = self.version.type_name;
            return Err(error(format!(
                "\"{}\" (value reference {vr}) is a {} variable, not {}",
                v.name,
                name(v.ty),
                name(ty)
            )));
        }
        Ok(i)
    }

    /// fmi2GetReal / GetInteger / GetBoolean: `vr_at(k)` is the k-th of `n` value references and
    /// `out(k, x)` writes the k-th value. Every reference is checked before anything is read or
    /// written, one at a time, so a wrong `n` meets a bad reference before it costs memory.
    pub fn get(
        &mut self,
        ty: VarType,
        n: usize,
        vr_at: impl Fn(usize) -> u32,
        mut out: impl FnMut(usize, f64),
    ) -> FmiResult {
        let outputs_only = match self.reads.outputs_only(ty, n, &vr_at) {
            Some(o) => o,
            None => {
                let mut outputs_only = true;
                for k in 0..n {
                    let vr = vr_at(k);
                    match self.rules.get(vr as usize) {
                        Some(r) if r.ty == ty => outputs_only &= !r.derivative,
                        _ => {
                            self.var_of(vr, ty)?;
                        }
                    }
                }
                self.reads.remember(ty, n, &vr_at, outputs_only);
                outputs_only
            }
        };
        self.prepare_read_of(outputs_only)?;
        let values = self.readable();
        for k in 0..n {
            let i = vr_at(k) as usize;
            let x = values[i];
            // After a refused call (Error state) values may have become non-finite: they are
            // refused, never handed out with fmi2OK.
            if !x.is_finite() {
                return Err(self.non_finite_read(i));
            }
            out(k, x);
        }
        Ok(())
    }

    /// Why the value at `i` is not handed out. Out of line, so that the loop over the values
    /// keeps its registers (the same for the set checks below).
    #[cold]
    #[inline(never)]
    fn non_finite_read(&self, i: usize) -> Refusal {
        error(format!(
            "\"{}\" is {} (left so by an earlier refused call; state {})",
            M::INFO.variables[i].name,
            self.readable()[i],
            (self.version.state_name)(self.data.state)
        ))
    }

    /// fmi2SetReal / SetInteger / SetBoolean: all-or-nothing; each value reference and value is
    /// checked (one at a time, before anything is stored) and then all are stored.
    pub fn set(
        &mut self,
        ty: VarType,
        n: usize,
        vr_at: impl Fn(usize) -> u32,
        value_at: impl Fn(usize) -> f64,
    ) -> FmiResult {
        let state = self.data.state;
        let after_init = matches!(state, State::EventMode | State::StepComplete);
        let mut tunable = false;
        let mut k = 0;
        while k < n {
            match self.rules.get(vr_at(k) as usize) {
                Some(r) if r.ty == ty && r.accepts(state, value_at(k)) => tunable |= r.tunable,
                _ => break,
            }
            k += 1;
        }
        if k < n {
            tunable |= self.check_sets(ty, k..n, &vr_at, &value_at)?;
        }
        let retune = tunable && after_init;
        let before = retune.then(|| self.data.values.clone());
        for k in 0..n {
            self.data.values[vr_at(k) as usize] = value_at(k);
        }
        if let Some(before) = before {
            // A tunable parameter changed after initialization: the model must accept it now.
            let c = &mut self.data;
            let mut model = Self::model_of(&mut c.model, self.version)?.clone();
            if let Err(e) = model.retune(&c.values) {
                c.values = before;
                return Err(error(e));
            }
            c.model = Some(model);
        }
        self.data.freshness = Freshness::Stale;
        self.preview = None;
        Ok(())
    }

    /// The full checks of the sets `ks`, from the first one the quick test refused: the
    /// message names the culprit (and a value the quick test is unsure of is settled here).
    /// Whether a tunable parameter is among them.
    #[cold]
    #[inline(never)]
    fn check_sets(
        &self,
        ty: VarType,
        ks: Range<usize>,
        vr_at: &impl Fn(usize) -> u32,
        value_at: &impl Fn(usize) -> f64,
    ) -> FmiResult<bool> {
        let state = self.data.state;
        let mut tunable = false;
        for k in ks {
            let (vr, x) = (vr_at(k), value_at(k));
            let i = self.var_of(vr, ty)?;
            let v = &M::INFO.variables[i];
            let is_state = self.states.iter().any(|&(s, _)| s == i);
            check_settable(v, is_state, state, self.version)
                .map_err(|why| error(format!("cannot set \"{}\": {why}", v.name)))?;
            check_value(v, x, self.version)
                .map_err(|why| error(format!("value {x} for \"{}\" {why}", v.name)))?;
            tunable |= self.rules[i].tunable;
        }
        Ok(tunable)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> FmiResult {
        if !start.is_finite() {
            return Err(error(format!("startTime {start} is not finite")));
        }
        if let Some(t1) = stop {
            if !t1.is_finite() {
                return Err(error(format!(
                    "stopTime {t1} is not finite (pass stopTimeDefined = {} for no stop time)",
                    self.version.false_literal
                )));
            }
            if t1 < start {
                return Err(error(format!("stopTime {t1} is before startTime {start}")));
            }
        }
        if tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
            return Err(error("tolerance must be finite and > 0"));
        }
        let c = &mut self.data;
        c.start_time = start;
        c.time = start;
        c.last_successful_time = start;
        c.stop_time = stop;
        c.tolerance = tolerance;
        c.freshness = Freshness::Stale;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> FmiResult {
        self.data.state = State::InitializationMode;
        self.preview = None;
        self.log_event(&format!(
            "enter initialization mode at t = {}",
            self.data.time
        ));
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> FmiResult {
        self.preview = None;
        let (model, values) = self.initialized()?;
        let c = &mut self.data;
        c.model = Some(model);
        c.values = values;
        c.freshness = Freshness::Stale;
        c.last_successful_time = c.time;
        c.state = if self.co_simulation {
            State::StepComplete
        } else {
            State::EventMode
        };
        self.log_event(&format!("initialized at t = {}", self.data.time));
        Ok(())
    }

    pub fn terminate(&mut self) -> FmiResult {
        self.data.state = State::Terminated;
        self.log_event(&format!("terminated at t = {}", self.data.time));
        Ok(())
    }

    pub fn reset(&mut self) -> FmiResult {
        self.data = InstanceData::fresh(&self.start_values);
        self.preview = None;
        self.log_event("reset");
        Ok(())
    }

    /// The variables of a derivative request, checked before anything is computed: the model
    /// provides derivatives (else the refusal cites `attribute`, the declaration that says it
    /// does not) and every value reference of both lists is a Real variable, also when the
    /// other list is empty.
    pub fn derivative_variables(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        attribute: &str,
    ) -> FmiResult<(Vec<usize>, Vec<usize>)> {
        if !M::INFO.directional_derivatives {
            return Err(error(format!(
                "not supported by {} ({attribute}=\"false\")",
                M::INFO.name
            )));
        }
        let checked = |vrs: &[u32]| -> FmiResult<Vec<usize>> {
            vrs.iter()
                .map(|&vr| self.var_of(vr, VarType::Real))
                .collect()
        };
        Ok((checked(unknowns)?, checked(knowns)?))
    }

    /// `dv_unknown = d unknowns / d knowns * dv_known` at the current point for the variables
    /// [`Instance::derivative_variables`] checked; a non-finite seed or result is refused,
    /// naming its variable.
    pub fn derivatives_of(
        &mut self,
        u: &[usize],
        k: &[usize],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> FmiResult {
        if let Some((j, x)) = dv_known.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(error(format!(
                "seed {x} for \"{}\" is not finite",
                M::INFO.variables[k[j]].name
            )));
        }
        self.prepare_read()?;
        // In Initialization Mode the derivative is taken at the point initialization would give.
        let (model, values) = self.readable_model()?;
        model
            .directional_derivative(values, u, k, dv_known, dv_unknown)
            .map_err(error)?;
        if let Some((j, x)) = dv_unknown.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(error(format!(
                "the derivative of \"{}\" is {x}",
                M::INFO.variables[u[j]].name
            )));
        }
        Ok(())
    }

    /// fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative.
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> FmiResult {
        let (u, k) =
            self.derivative_variables(unknowns, knowns, self.version.directional_attribute)?;
        self.derivatives_of(&u, &k, dv_known, dv_unknown)
    }
}

/// Whether any of `values` is NaN or infinite.
fn any_non_finite(values: &[f64]) -> bool {
    differences(values).is_nan()
}

/// The sum of x - x over `values`: +0 when every x is finite, NaN otherwise (x - x is +0 for a
/// finite x and NaN for an infinite or NaN one). Four partial sums let the compiler use vector
/// instructions without reordering a sum (there is nothing to round).
#[inline(always)]
#[allow(clippy::eq_op)] // x - x is the point: +0 or NaN.
fn differences(values: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let mut chunks = values.chunks_exact(4);
    for c in &mut chunks {
        for k in 0..4 {
            acc[k] += c[k] - c[k];
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|x| x - x).sum();
    acc[0] + acc[1] + acc[2] + acc[3] + rest
}

/// The first non-finite value among the value references in the runs `of`, if any, with its
/// variable's name.
pub fn non_finite_of<M: FmuModel>(
    values: &[f64],
    of: &[Range<usize>],
) -> Option<(&'static str, f64)> {
    // The common case (all finite): one sum over every run, no early exit.
    let all: f64 = of.iter().map(|r| differences(&values[r.clone()])).sum();
    if !all.is_nan() {
        return None;
    }
    of.iter()
        .flat_map(|r| r.clone())
        .find(|&i| !values[i].is_finite())
        .map(|i| (M::INFO.variables[i].name, values[i]))
}

/// The runs of consecutive indices at which `select` is true.
fn runs(select: impl Iterator<Item = bool>) -> Vec<Range<usize>> {
    let mut out: Vec<Range<usize>> = Vec::new();
    for (i, yes) in select.enumerate() {
        match out.last_mut() {
            Some(r) if yes && r.end == i => r.end = i + 1,
            _ if yes => out.push(i..i + 1),
            _ => {}
        }
    }
    out
}

/// The first Real value that is not finite, with its variable's name.
pub fn non_finite_value<M: FmuModel>(values: &[f64]) -> Option<(&'static str, f64)> {
    // Integer and Boolean values are stored as small whole numbers, so the common case (all
    // finite) is one pass over the values; the name is looked up only when one is not.
    if !any_non_finite(values) {
        return None;
    }
    values
        .iter()
        .zip(M::INFO.variables)
        .find(|(x, v)| v.ty == VarType::Real && !x.is_finite())
        .map(|(x, v)| (v.name, *x))
}

#[cfg(test)]
mod tests {
    use super::{any_non_finite, runs};

    #[test]
    fn a_non_finite_value_is_found_at_any_position() {
        for n in 0..10 {
            let finite = vec![f64::MAX; n];
            assert!(!any_non_finite(&finite));
            let mixed: Vec<f64> = (0..n).map(|k| [1e308, -0.0, 5e-324, -3.0][k % 4]).collect();
            assert!(!any_non_finite(&mixed), "{mixed:?}");
            for k in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut v = mixed.clone();
                    v[k] = bad;
                    assert!(any_non_finite(&v), "{bad} at {k} of {n}");
                }
            }
        }
    }

    #[test]
    fn runs_of_consecutive_indices() {
        let pick = |s: &str| runs(s.chars().map(|c| c == 'x'));
        assert_eq!(pick(""), vec![]);
        assert_eq!(pick("..."), vec![]);
        assert_eq!(pick("xxx"), vec![0..3]);
        assert_eq!(pick(".xx.x..xxx"), vec![1..3, 4..5, 7..10]);
    }
}
