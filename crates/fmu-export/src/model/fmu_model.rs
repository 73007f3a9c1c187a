//! What a model provides to the FMI layer besides its declaration (declaration.rs): the
//! [`FmuModel`] trait, its few equations. The layer keeps every variable's value in one
//! [`Values`] array (Integer and Boolean values are stored as exact small integers in `f64`).

use super::declaration::ModelInfo;
use serde::{de::DeserializeOwned, Serialize};

/// All variable values of one instance, indexed by value reference.
pub type Values = [f64];

/// Result of a model callback: `Err` carries a message that names the culprit variable.
pub type ModelResult<T = ()> = Result<T, String>;

/// The most sub-steps, samples or other units of work one FMI call may do (docs/FMI.md, "Limits").
/// A call that would need more is answered with fmi2Error and a message saying what to change,
/// so that every call returns in bounded time (about a second at most for these models).
pub const MAX_WORK_PER_CALL: u64 = 1_000_000;

/// `Ok` when `n` units of work fit into one call; otherwise the message `explain` gives: what the
/// work is and the remedy. The message is only built when needed, so the check costs nothing
/// on the step path.
#[inline]
pub fn check_work(n: f64, explain: impl FnOnce() -> (String, String)) -> ModelResult {
    if n.is_finite() && n <= MAX_WORK_PER_CALL as f64 {
        return Ok(());
    }
    too_much_work(n, explain())
}

#[cold]
#[inline(never)]
fn too_much_work(n: f64, (what, remedy): (String, String)) -> ModelResult {
    Err(format!(
        "this call would take {n:.3e} {what}, more than the limit of {MAX_WORK_PER_CALL} per call: {remedy}"
    ))
}

/// A model the layer can export. The struct holds what the model derives from its parameters
/// and its internal (discrete) state, and exists only from initialization on (an instance holds
/// none before). An FMU state (fmi2GetFMUstate, serialized with serde for fmi2SerializeFMUstate)
/// carries only [`FmuModel::Evolving`], the part that evolves in time; everything derived from
/// parameters is rebuilt from the values the state carries when it is restored
/// ([`FmuModel::restore`]), so no state can hold a copy of a parameter that disagrees with it.
///
/// Two execution patterns need less than this trait: a sampled controller implements
/// [`SampledModel`](crate::SampledModel) and exports [`Sampled<S>`](crate::Sampled);
/// a continuous model leaves out [`do_step`](FmuModel::do_step) and gets Co-Simulation from its
/// Model Exchange equations (continuous.rs).
pub trait FmuModel: Clone + Send + 'static {
    const INFO: ModelInfo;

    /// What of the model evolves in time (counters, integrator, filter and estimator states,
    /// the state a quantity counts from): all an FMU state carries of it, and nothing that
    /// follows from parameters.
    type Evolving: Clone + Send + Serialize + DeserializeOwned + 'static;

    /// The parameter of the default Co-Simulation integrator's longest sub-step (continuous.rs):
    /// `None` takes one sub-step per communication step.
    const CS_MAX_STEP: Option<usize> = None;

    /// Whether [`evaluate`](FmuModel::evaluate) and [`outputs`](FmuModel::outputs) compute
    /// anything. `false` for a model whose values change only in steps, events and sets (a
    /// sampled controller): the layer then skips the refresh before a read and its NaN scan, as
    /// every value was checked where it was written.
    const EVALUATES: bool = true;

    /// Leave initialization mode at time `t`: check the parameter and input values in `v` (the
    /// message names the culprit), build the model from them and compute every calculated
    /// variable.
    fn initialize(v: &mut Values, t: f64) -> ModelResult<Self>;

    /// The part of the model an FMU state carries.
    fn evolving(&self) -> Self::Evolving;

    /// The model of an FMU state that came from outside (fmi2SetFMUstate,
    /// fmi2DeSerializeFMUstate): built from the parameters in `v` as [`initialize`] builds it
    /// (refusing what it would refuse), continuing from `evolving`, which must be refused if no
    /// run with these parameters could reach it (a sample clock whose next sample is not within
    /// one period of `time`, an index out of its range). `v` is not to be changed: it holds the
    /// state's values. The layer has already checked that every number in `v` and `evolving` is
    /// finite and that every parameter and input passes its declaration.
    ///
    /// [`initialize`]: FmuModel::initialize
    fn restore(v: &Values, time: f64, evolving: Self::Evolving) -> ModelResult<Self>;

    /// A tunable parameter in `v` changed after initialization: accept it (updating what the
    /// model derived from it) or refuse it, naming the culprit; the layer then keeps the old
    /// values. The default accepts what the declaration's ranges accept.
    fn retune(&mut self, _v: &Values) -> ModelResult {
        Ok(())
    }

    /// Compute derivatives and continuous outputs from the current states and inputs in `v`.
    fn evaluate(&mut self, v: &mut Values, t: f64);

    /// The outputs (and other continuous values an importer may read) from the current states and
    /// inputs, without the derivatives: what a Co-Simulation importer reads after a step. The
    /// default is [`evaluate`](FmuModel::evaluate); a model whose derivatives cost more than its
    /// outputs computes only these, and the instance evaluates the derivatives when they are read.
    fn outputs(&mut self, v: &mut Values, t: f64) {
        self.evaluate(v, t);
    }

    /// The right-hand side for an integrator: the derivatives from the states and inputs in `v`.
    /// The default computes everything [`evaluate`](FmuModel::evaluate) does; a model whose
    /// outputs cost more than its derivatives computes only these.
    fn derivatives(&mut self, v: &mut Values, t: f64) {
        self.evaluate(v, t);
    }

    /// Co-Simulation by the layer's RK4 ([`do_step`](FmuModel::do_step)'s default): called after
    /// every sub-step, to put states that live on a manifold back on it (a quaternion onto
    /// |q| = 1, say). The default leaves the states alone.
    fn after_sub_step(&mut self, _v: &mut Values) {}

    /// Model Exchange event at time `t` (time event or step event): update discrete variables in
    /// `v` and return the next time event, if any.
    fn event_update(&mut self, _v: &mut Values, _t: f64) -> ModelResult<Option<f64>> {
        Ok(None)
    }

    /// Event indicators (length `INFO.event_indicators`).
    fn event_indicators(&self, _v: &Values, _z: &mut [f64]) {}

    /// Co-Simulation: advance from `t` to `t + h` with inputs held, leaving outputs in `v`. The
    /// default integrates the Model Exchange equations with classic RK4 at sub-steps of at most
    /// [`CS_MAX_STEP`](FmuModel::CS_MAX_STEP) (continuous.rs).
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> ModelResult {
        super::continuous::rk4_do_step(self, v, t, h)
    }

    /// Directional derivative `dv_unknown = sum_j d(unknown)/d(known_j) * dv_known_j` at the current
    /// point, for value references as FMI passes them. Only called when
    /// `INFO.directional_derivatives` is true.
    fn directional_derivative(
        &mut self,
        _v: &Values,
        _unknowns: &[usize],
        _knowns: &[usize],
        _dv_known: &[f64],
        _dv_unknown: &mut [f64],
    ) -> ModelResult {
        Err("directional derivatives are not provided by this model".into())
    }
}
