//! What a model provides to the FMI layer: one declaration of its variables and a few equations.
//!
//! Every variable is declared once, as a [`Var`] in a `static` slice. Its value reference is its
//! index in that slice. The layer keeps every variable's value in one [`Values`] array (Integer and
//! Boolean values are stored as exact small integers in `f64`), so getters, setters, the XML, the
//! documentation page and FMU-state serialization all derive from the declaration.

use serde::{de::DeserializeOwned, Serialize};

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// FMI 2.0 scalar type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
}

/// One model variable, declared once. Build with the `const fn` constructors and modifiers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Var {
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` means: omit the attribute (the default the standard implies).
    pub initial: Option<Initial>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// Start value (Integer/Boolean as exact f64). Used as the value after instantiation/reset.
    /// Written to the XML unless `initial == Some(Calculated)` (and for independent time).
    pub start: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    /// For a continuous-state derivative: the index (value reference) of the state it is the
    /// derivative of. Its presence makes the pair a continuous state of Model Exchange.
    pub derivative_of: Option<usize>,
    /// For outputs, derivatives and initial unknowns: the value references this variable depends
    /// on (ModelStructure `dependencies`). `None` means "depends on all knowns" (attribute omitted).
    pub depends_on: Option<&'static [usize]>,
}

impl Var {
    const fn base(
        name: &'static str,
        ty: VarType,
        causality: Causality,
        variability: Variability,
    ) -> Var {
        Var {
            name,
            ty,
            causality,
            variability,
            initial: None,
            unit: None,
            display_unit: None,
            description: "",
            start: 0.0,
            min: None,
            max: None,
            nominal: None,
            derivative_of: None,
            depends_on: None,
        }
    }

    /// A fixed Real parameter (set before initialization only).
    pub const fn parameter(
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Parameter,
            Variability::Fixed,
        )
        .initial(Initial::Exact)
        .start(start)
        .unit(unit)
        .describe(description)
    }

    /// A fixed Integer parameter.
    pub const fn int_parameter(name: &'static str, start: i32, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Integer,
            Causality::Parameter,
            Variability::Fixed,
        )
        .initial(Initial::Exact)
        .start(start as f64)
        .describe(description)
    }

    /// A fixed Boolean parameter.
    pub const fn bool_parameter(name: &'static str, start: bool, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Boolean,
            Causality::Parameter,
            Variability::Fixed,
        )
        .initial(Initial::Exact)
        .start(if start { 1.0 } else { 0.0 })
        .describe(description)
    }

    /// A continuous Real input (start value 0 unless changed with `.start`).
    pub const fn input(name: &'static str, unit: &'static str, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
        )
        .unit(unit)
        .describe(description)
    }

    /// A Real output that is a continuous state: `initial="exact"`, start settable before init.
    pub const fn state_output(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
        )
        .initial(Initial::Exact)
        .unit(unit)
        .describe(description)
    }

    /// A continuous Real output computed from states and inputs (`initial="calculated"`).
    pub const fn output(name: &'static str, unit: &'static str, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
        )
        .initial(Initial::Calculated)
        .unit(unit)
        .describe(description)
    }

    /// A discrete Real output of a sampled controller (`initial="calculated"`).
    pub const fn discrete_output(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Output,
            Variability::Discrete,
        )
        .initial(Initial::Calculated)
        .unit(unit)
        .describe(description)
    }

    /// A discrete Integer output (e.g. a counter of a sampled model), `initial="calculated"`.
    pub const fn int_output(name: &'static str, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Integer,
            Causality::Output,
            Variability::Discrete,
        )
        .initial(Initial::Calculated)
        .describe(description)
    }

    /// A local continuous Real (e.g. the derivative of a state), `initial="calculated"`.
    pub const fn local(name: &'static str, unit: &'static str, description: &'static str) -> Var {
        Var::base(
            name,
            VarType::Real,
            Causality::Local,
            Variability::Continuous,
        )
        .initial(Initial::Calculated)
        .unit(unit)
        .describe(description)
    }

    /// The derivative of the state declared at index `state` (a local, continuous, calculated Real).
    pub const fn derivative(
        name: &'static str,
        state: usize,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        let mut v = Var::local(name, unit, description);
        v.derivative_of = Some(state);
        v
    }

    pub const fn start(mut self, start: f64) -> Var {
        self.start = start;
        self
    }
    pub const fn initial(mut self, initial: Initial) -> Var {
        self.initial = Some(initial);
        self
    }
    pub const fn unit(mut self, unit: &'static str) -> Var {
        self.unit = if unit.is_empty() { None } else { Some(unit) };
        self
    }
    /// Display unit; `"deg"` for a `"rad"` variable (the XML gets the matching UnitDefinition).
    pub const fn display(mut self, display_unit: &'static str) -> Var {
        self.display_unit = Some(display_unit);
        self
    }
    pub const fn describe(mut self, description: &'static str) -> Var {
        self.description = description;
        self
    }
    pub const fn min(mut self, min: f64) -> Var {
        self.min = Some(min);
        self
    }
    pub const fn max(mut self, max: f64) -> Var {
        self.max = Some(max);
        self
    }
    pub const fn nominal(mut self, nominal: f64) -> Var {
        self.nominal = Some(nominal);
        self
    }
    /// ModelStructure dependencies (value references of states/inputs this variable depends on).
    pub const fn depends(mut self, on: &'static [usize]) -> Var {
        self.depends_on = Some(on);
        self
    }
    pub const fn tunable(mut self) -> Var {
        self.variability = Variability::Tunable;
        self
    }
}

/// Which FMI interfaces a model supports and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    /// modelIdentifier and modelName.
    pub name: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub model_exchange: bool,
    pub co_simulation: bool,
    pub event_indicators: usize,
    /// The model implements [`FmuModel::directional_derivative`].
    pub directional_derivatives: bool,
    /// Co-Simulation: `canHandleVariableCommunicationStepSize`.
    pub variable_step: bool,
    /// The `<DefaultExperiment>` of the XML.
    pub default_experiment: DefaultExperiment,
    /// The one declaration. A variable's value reference is its index here.
    pub variables: &'static [Var],
}

impl ModelInfo {
    /// The value reference of the variable `name`, or an error naming the model.
    pub fn vr_of(&self, name: &str) -> Result<usize, String> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .ok_or_else(|| format!("{} has no variable \"{name}\"", self.name))
    }
}

/// The experiment a tool runs by default (`<DefaultExperiment>`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// startTime, s.
    pub start: f64,
    /// stopTime, s.
    pub stop: f64,
    /// Relative tolerance of an integrator.
    pub tolerance: f64,
    /// stepSize, s: the communication step of Co-Simulation.
    pub step: f64,
}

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
/// [`SampledModel`](crate::sampled::SampledModel) and exports [`Sampled<S>`](crate::sampled::Sampled);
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
        crate::continuous::rk4_do_step(self, v, t, h)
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

/// Declares a model's variables once: a value reference per variable (its index) and the
/// `static` table of [`Var`]s that everything else derives from.
///
/// A variable's constant is a `usize` value reference, or with `: Int` / `: Bool` a typed handle
/// ([`Int`](crate::typed::Int), [`Bool`](crate::typed::Bool)) whose `get` reads an `i32` / `bool`.
/// After a `;`, groups name runs of Real variables declared one after the other, read and written
/// as arrays ([`Group`](crate::typed::Group)). Handles and groups are checked against the
/// declaration at compile time.
///
/// ```ignore
/// declare_variables! {
///     pub static VARIABLES;
///     K = Var::parameter("k", 1.0, "N/m", "spring constant"),
///     N: Int = Var::int_parameter("n", 10, "sub-steps"),
///     X_1 = Var::state_output("x_1", "m", "position 1"),
///     X_2 = Var::state_output("x_2", "m", "position 2"),
///     DER_X_1 = Var::derivative("der(x_1)", X_1, "m/s", "velocity 1"),
///     DER_X_2 = Var::derivative("der(x_2)", X_2, "m/s", "velocity 2");
///     X = X_1..=X_2,
/// }
/// ```
#[macro_export]
macro_rules! declare_variables {
    ($vis:vis static $table:ident;
     $( $name:ident $(: $kind:ident)? = $decl:expr ),* $(,)?
     $(; $( $group:ident = $first:ident ..= $last:ident ),* $(,)? )?
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(usize)]
        enum __VarIndex { $($name),* }
        const __DECLARED: &[$crate::Var] = &[ $($decl),* ];
        $vis static $table: &[$crate::Var] = __DECLARED;
        $( $crate::declare_variables!(@handle $vis $name $($kind)?); )*
        $($(
            #[allow(dead_code)]
            $vis const $group: $crate::typed::Group<{ $last - $first + 1 }> =
                $crate::typed::Group::declared(__DECLARED, $first);
        )*)?
    };
    (@handle $vis:vis $name:ident) => {
        #[allow(dead_code)]
        $vis const $name: usize = __VarIndex::$name as usize;
    };
    (@handle $vis:vis $name:ident Int) => {
        #[allow(dead_code)]
        $vis const $name: $crate::typed::Int =
            $crate::typed::Int::declared(__DECLARED, __VarIndex::$name as usize);
    };
    (@handle $vis:vis $name:ident Bool) => {
        #[allow(dead_code)]
        $vis const $name: $crate::typed::Bool =
            $crate::typed::Bool::declared(__DECLARED, __VarIndex::$name as usize);
    };
}
