//! A model's declaration: every variable once, as a [`Var`] in a `static` slice, whose index is
//! its value reference, and the [`ModelInfo`] that says which interfaces the model has. The
//! getters, setters, both versions' XML, the documentation page and FMU-state serialization all
//! derive from it.

use serde::Serialize;

/// A variable's causality (the same words in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// A variable's variability (the same words in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// A variable's `initial` attribute (the same in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// A variable's type: FMI 2.0's Real, Integer and Boolean, which FMI 3.0 writes as Float64,
/// Int32 and Boolean.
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
    /// For a state calculated at initialization: what it is calculated from (see [`Var::depends`]).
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
    /// ModelStructure dependencies: the value references of the states and inputs an output or
    /// derivative depends on; for a continuous state with `initial` other than exact, the inputs
    /// and `initial="exact"` variables it is calculated from at initialization (its
    /// InitialUnknowns entry; at run time a state depends on itself).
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
    /// The model implements [`FmuModel::directional_derivative`](crate::FmuModel::directional_derivative).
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
