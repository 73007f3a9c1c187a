//! Which variable may be set in which state (the footnotes of the FMI 2.0.4 state tables, and
//! FMI 3.0.2's "Allowed Function Calls" for continuous states), the standard's default `initial`,
//! and the checks on the declaration itself.

use super::errors::DeclarationError;
use super::state::{State, ALL_STATES};
use super::version::Version;
use crate::model::{Causality, Initial, ModelInfo, Var, VarType, Variability};

/// The `initial` a variable effectively has: the declared one, or the standard's default for
/// its causality and variability (FMI 2.0.4 section 2.2.7). `None` for inputs and independent.
pub fn effective_initial(v: &Var) -> Option<Initial> {
    if v.initial.is_some() {
        return v.initial;
    }
    match (v.causality, v.variability) {
        (Causality::Input, _) | (Causality::Independent, _) => None,
        (_, Variability::Constant) => Some(Initial::Exact),
        (Causality::Parameter, _) => Some(Initial::Exact),
        (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
        (Causality::Output | Causality::Local, _) => Some(Initial::Calculated),
    }
}

pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

pub fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Real",
        VarType::Integer => "Integer",
        VarType::Boolean => "Boolean",
    }
}

/// `Err(reason)` if the standard of `version` forbids setting `v` in state `s`; `is_state`: `v`
/// is a continuous state (a derivative names it).
///
/// FMI 2.0.4 lets a Model Exchange instance set continuous states after initialization only
/// through fmi2SetContinuousStates. FMI 3.0.2 also lets fmi3SetFloat64 set them in Event Mode
/// ("State: Event Mode", Allowed Function Calls: continuous-time states with `reinit = false`,
/// the default, which these declarations never change) and in Continuous-Time Mode ("State:
/// Continuous-Time Mode": continuous inputs and continuous-time states).
pub fn check_settable(v: &Var, is_state: bool, s: State, version: &Version) -> Result<(), String> {
    if v.variability == Variability::Constant {
        return Err("it is a constant".into());
    }
    if v.causality == Causality::Independent {
        return Err(format!(
            "it is the independent variable (use {})",
            (version.function)(super::version::Operation::SetTime)
        ));
    }
    let input = v.causality == Causality::Input;
    let tunable_parameter =
        v.causality == Causality::Parameter && v.variability == Variability::Tunable;
    let state = is_state && version.states_settable_after_initialization;
    let init = effective_initial(v);
    let ok = match s {
        State::Instantiated => input || matches!(init, Some(Initial::Exact | Initial::Approx)),
        State::InitializationMode => input || init == Some(Initial::Exact),
        State::EventMode => input || tunable_parameter || state,
        State::StepComplete => input || tunable_parameter,
        State::ContinuousTimeMode => (input && v.variability == Variability::Continuous) || state,
        _ => false,
    };
    if ok {
        return Ok(());
    }
    let allowed = match s {
        State::Instantiated => "only inputs and variables with initial=\"exact\" or \"approx\"",
        State::InitializationMode => "only inputs and variables with initial=\"exact\"",
        State::EventMode if version.states_settable_after_initialization => {
            "only inputs, tunable parameters and continuous states"
        }
        State::EventMode | State::StepComplete => "only inputs and tunable parameters",
        State::ContinuousTimeMode if version.states_settable_after_initialization => {
            "only continuous inputs and continuous states"
        }
        State::ContinuousTimeMode => "only continuous inputs",
        _ => "nothing",
    };
    Err(format!(
        "it is a {} {} variable and in state {} {allowed} may be set",
        variability_name(v.variability),
        causality_name(v.causality),
        (version.state_name)(s)
    ))
}

/// `Err(reason)` if `x` cannot be a value of `v` at all: not finite, a fraction for an Integer,
/// other than 0 or 1 for a Boolean.
pub fn check_kind(v: &Var, x: f64, version: &Version) -> Result<(), String> {
    if !x.is_finite() {
        return Err("is not finite".into());
    }
    match v.ty {
        VarType::Integer if x.fract() != 0.0 => Err("is not an integer".into()),
        VarType::Integer if !(i32::MIN as f64..=i32::MAX as f64).contains(&x) => {
            Err(format!("is outside the range of {}", version.integer_type))
        }
        VarType::Boolean if x != 0.0 && x != 1.0 => Err("is not 0 or 1".into()),
        _ => Ok(()),
    }
}

/// `Err(reason)` if `x` lies outside the declared min/max of `v`.
pub fn check_range(v: &Var, x: f64) -> Result<(), String> {
    if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
        return Err(format!(
            "is outside its range [{}, {}]",
            v.min.unwrap_or(f64::NEG_INFINITY),
            v.max.unwrap_or(f64::INFINITY)
        ));
    }
    Ok(())
}

/// What a value set from outside (fmi2Set*, a restored state, a start-value file) must pass:
/// [`check_kind`] and [`check_range`].
pub fn check_value(v: &Var, x: f64, version: &Version) -> Result<(), String> {
    check_kind(v, x, version).and_then(|()| check_range(v, x))
}

/// What fmi2Get* and fmi2Set* check of one variable, worked out once per instance from its
/// declaration, so that a call with good arguments costs a few comparisons per value. A value
/// that fails them goes through [`check_settable`] and [`check_value`], which name the reason.
#[derive(Clone, Copy, Debug)]
pub struct ValueRules {
    pub ty: VarType,
    /// Bit `1 << state` is set for each [`State`] in which the variable may be set.
    settable_in: u32,
    /// A tunable parameter: setting it after initialization retunes the model.
    pub tunable: bool,
    /// A derivative of a continuous state.
    pub derivative: bool,
    min: f64,
    max: f64,
}

impl ValueRules {
    /// The rules of `v` (a continuous state if `is_state`) in `version`.
    pub fn of(v: &Var, is_state: bool, version: &Version) -> ValueRules {
        let settable_in = ALL_STATES
            .iter()
            .filter(|&&s| check_settable(v, is_state, s, version).is_ok())
            .fold(0, |bits, &s| bits | 1 << s as u32);
        ValueRules {
            ty: v.ty,
            settable_in,
            tunable: v.causality == Causality::Parameter && v.variability == Variability::Tunable,
            derivative: v.derivative_of.is_some(),
            min: v.min.unwrap_or(f64::NEG_INFINITY),
            max: v.max.unwrap_or(f64::INFINITY),
        }
    }

    /// Whether `x` may be set in state `s`: what [`check_settable`] and [`check_value`] accept.
    #[inline]
    pub fn accepts(&self, s: State, x: f64) -> bool {
        self.settable_in & (1 << s as u32) != 0
            && x.is_finite()
            && x >= self.min
            && x <= self.max
            && match self.ty {
                VarType::Real => true,
                VarType::Integer => x.fract() == 0.0 && x.abs() <= i32::MAX as f64,
                VarType::Boolean => x == 0.0 || x == 1.0,
            }
    }
}

/// The continuous states of Model Exchange: (state vr, derivative vr), in declaration order of
/// the derivatives.
pub fn continuous_states(info: &ModelInfo) -> Vec<(usize, usize)> {
    info.variables
        .iter()
        .enumerate()
        .filter_map(|(d, v)| v.derivative_of.map(|s| (s, d)))
        .collect()
}

/// Check a declaration for mistakes the XML schema or the layer would trip over. The message
/// names the model or the variable.
pub fn check_declaration(info: &ModelInfo) -> Result<(), DeclarationError> {
    let vars = info.variables;
    let model = DeclarationError::of_model;
    if info.name.is_empty()
        || !info
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return Err(model(format!(
            "model name \"{}\" must be a non-empty C identifier",
            info.name
        )));
    }
    if !info.model_exchange && !info.co_simulation {
        return Err(model(format!(
            "{} supports neither Model Exchange nor Co-Simulation",
            info.name
        )));
    }
    if vars.len() > u32::MAX as usize {
        return Err(model("too many variables".into()));
    }
    let mut names = std::collections::HashSet::new();
    for (vr, v) in vars.iter().enumerate() {
        if !names.insert(v.name) {
            return Err(DeclarationError::of_variable(
                vr,
                format!(
                    "variable \"{}\" (value reference {vr}): name declared twice",
                    v.name
                ),
            ));
        }
        check_variable(vars, vr, v).map_err(|m| DeclarationError::of_variable(vr, m))?;
    }
    let e = info.default_experiment;
    if !(e.start.is_finite()
        && e.stop.is_finite()
        && e.stop > e.start
        && e.tolerance > 0.0
        && e.step > 0.0)
    {
        return Err(model(format!(
            "{}: default experiment {:?} is not sensible",
            info.name, info.default_experiment
        )));
    }
    Ok(())
}

/// The checks of one variable of a declaration; the message names it.
fn check_variable(vars: &[Var], vr: usize, v: &Var) -> Result<(), String> {
    let who = format!("variable \"{}\" (value reference {vr})", v.name);
    if v.name.is_empty() || v.name.trim() != v.name {
        return Err(format!("{who}: empty name or surrounding blanks"));
    }
    if !v.start.is_finite() {
        return Err(format!("{who}: start value {} is not finite", v.start));
    }
    if v.ty != VarType::Real && v.start.fract() != 0.0 {
        return Err(format!(
            "{who}: {} start {} is not an integer",
            type_name(v.ty),
            v.start
        ));
    }
    if v.ty == VarType::Boolean && v.start != 0.0 && v.start != 1.0 {
        return Err(format!("{who}: Boolean start must be 0 or 1"));
    }
    if v.ty != VarType::Real
        && (v.unit.is_some() || v.display_unit.is_some() || v.nominal.is_some())
    {
        return Err(format!(
            "{who}: unit, displayUnit and nominal are for Real variables only"
        ));
    }
    if v.display_unit.is_some() && v.unit.is_none() {
        return Err(format!("{who}: a displayUnit needs a unit"));
    }
    if let (Some(lo), Some(hi)) = (v.min, v.max) {
        if lo > hi {
            return Err(format!("{who}: min {lo} > max {hi}"));
        }
    }
    let below = v.min.is_some_and(|m| v.start < m);
    let above = v.max.is_some_and(|m| v.start > m);
    if effective_initial(v) != Some(Initial::Calculated) && (below || above) {
        return Err(format!("{who}: start {} outside [min, max]", v.start));
    }
    if v.nominal.is_some_and(|n| !(n.is_finite() && n > 0.0)) {
        return Err(format!("{who}: nominal must be finite and > 0"));
    }
    check_combination(v).map_err(|e| format!("{who}: {e}"))?;
    if let Some(s) = v.derivative_of {
        let Some(state) = vars.get(s) else {
            return Err(format!(
                "{who}: derivative_of refers to unknown value reference {s}"
            ));
        };
        if v.ty != VarType::Real
            || state.ty != VarType::Real
            || state.variability != Variability::Continuous
        {
            return Err(format!(
                "{who}: a derivative and its state must be continuous Reals"
            ));
        }
        if vars.iter().filter(|w| w.derivative_of == Some(s)).count() > 1 {
            return Err(format!(
                "{who}: state \"{}\" has more than one derivative",
                state.name
            ));
        }
    }
    let is_state = vars.iter().any(|w| w.derivative_of == Some(vr));
    // A state the model calculates at initialization (from other start values) declares what it
    // is calculated from; at run time it depends on itself only.
    let calculated_state = is_state && effective_initial(v) != Some(Initial::Exact);
    let needs_dependencies = (v.causality == Causality::Output && !is_state)
        || v.derivative_of.is_some()
        || calculated_state;
    if is_state && !calculated_state && v.depends_on.is_some() {
        return Err(format!(
            "{who}: a continuous state depends on itself only; drop its .depends(..)"
        ));
    }
    if calculated_state && v.depends_on.is_none() {
        return Err(format!(
            "{who}: a continuous state calculated at initialization must declare with \
             .depends(&[..]) the inputs and initial=\"exact\" variables it is calculated \
             from (parameters count without being listed)"
        ));
    }
    if needs_dependencies && v.depends_on.is_none() {
        return Err(format!(
            "{who}: an output or derivative must declare its dependencies with .depends(&[..]) \
             (an empty list if it depends on no input or state), or importers assume it \
             depends on everything"
        ));
    }
    if let Some(deps) = v.depends_on {
        for &d in deps {
            let Some(dv) = vars.get(d) else {
                return Err(format!(
                    "{who}: depends_on refers to unknown value reference {d}"
                ));
            };
            let input = dv.causality == Causality::Input;
            if calculated_state {
                if !input && effective_initial(dv) != Some(Initial::Exact) {
                    return Err(format!(
                        "{who}: depends_on lists \"{}\", which is neither an input nor a \
                         variable with initial=\"exact\" (what a state is calculated from at \
                         initialization)",
                        dv.name
                    ));
                }
            } else if !input && !vars.iter().any(|w| w.derivative_of == Some(d)) {
                return Err(format!(
                    "{who}: depends_on lists \"{}\", which is neither an input nor a continuous state",
                    dv.name
                ));
            }
        }
    }
    Ok(())
}

/// The causality/variability/initial combinations FMI 2.0.4 section 2.2.7 allows.
fn check_combination(v: &Var) -> Result<(), String> {
    use Causality as C;
    use Variability as V;
    let bad = match (v.causality, v.variability) {
        (C::Parameter | C::CalculatedParameter, V::Constant | V::Discrete | V::Continuous) => true,
        (C::Input | C::Output, V::Fixed | V::Tunable) => true,
        (C::Input, V::Constant) => true,
        (C::Independent, v2) => v2 != V::Continuous,
        _ => false,
    };
    if bad {
        return Err(format!(
            "causality {} with variability {} is not allowed",
            causality_name(v.causality),
            variability_name(v.variability)
        ));
    }
    if v.ty != VarType::Real && v.variability == V::Continuous {
        return Err(format!(
            "a {} variable cannot be continuous",
            type_name(v.ty)
        ));
    }
    match (v.causality, v.initial) {
        (C::Input | C::Independent, Some(_)) => {
            Err("inputs and the independent variable have no initial".into())
        }
        (C::Parameter, Some(i)) if i != Initial::Exact => {
            Err("a parameter must have initial=\"exact\"".into())
        }
        (C::CalculatedParameter, Some(Initial::Exact)) => {
            Err("a calculated parameter cannot have initial=\"exact\"".into())
        }
        (_, Some(i)) if v.variability == V::Constant && i != Initial::Exact => {
            Err("a constant must have initial=\"exact\"".into())
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::FMI2;
    use crate::fmi3::FMI3;

    /// `check_settable` in FMI 2.0 for a variable that is no continuous state.
    fn settable(v: &Var, s: State) -> Result<(), String> {
        check_settable(v, false, s, &FMI2)
    }

    /// The quick test of fmi2Set* accepts exactly what the full checks accept, in every state,
    /// at the edges of ranges and kinds.
    #[test]
    fn value_rules_agree_with_the_full_checks() {
        let vars = [
            Var::parameter("k", 1.0, "N/m", "").min(0.0).max(10.0),
            Var::parameter("c", 1.0, "", "").tunable(),
            Var::input("u", "", ""),
            Var::state_output("x", "", ""),
            Var::int_parameter("n", 3, "").min(1.0).max(5.0),
            Var::bool_parameter("on", true, ""),
        ];
        let values = [
            0.0,
            1.0,
            -1.0,
            0.5,
            3.0,
            10.0,
            10.5,
            1e300,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            i32::MAX as f64,
            2.5e9,
        ];
        for version in [&FMI2, &FMI3] {
            for v in &vars {
                for is_state in [false, true] {
                    let rules = ValueRules::of(v, is_state, version);
                    for s in ALL_STATES {
                        for x in values {
                            let full = check_settable(v, is_state, s, version).is_ok()
                                && check_value(v, x, version).is_ok();
                            assert_eq!(rules.accepts(s, x), full, "{} = {x} in {s:?}", v.name);
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn parameter_set_only_before_init_unless_tunable() {
        let p = Var::parameter("k", 1.0, "N/m", "stiffness");
        assert!(settable(&p, State::Instantiated).is_ok());
        assert!(settable(&p, State::InitializationMode).is_ok());
        let e = settable(&p, State::StepComplete).unwrap_err();
        assert!(e.contains("fixed parameter"), "{e}");
        assert!(settable(&p.tunable(), State::EventMode).is_ok());
        assert!(settable(&p.tunable(), State::ContinuousTimeMode).is_err());
    }

    #[test]
    fn calculated_output_never_settable() {
        let y = Var::output("y", "m", "out");
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::StepComplete,
        ] {
            assert!(settable(&y, s).is_err(), "{s:?}");
        }
    }

    #[test]
    fn input_settable_everywhere_until_terminated() {
        let u = Var::input("u", "N", "force");
        for s in [
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::StepComplete,
        ] {
            assert!(settable(&u, s).is_ok(), "{s:?}");
        }
        assert!(settable(&u, State::Terminated).is_err());
    }

    #[test]
    fn fmi3_sets_continuous_states_in_event_and_continuous_time_mode() {
        let x = Var::state_output("x", "m", "position");
        for s in [State::EventMode, State::ContinuousTimeMode] {
            assert!(check_settable(&x, true, s, &FMI3).is_ok(), "{s:?}");
            let e = check_settable(&x, true, s, &FMI2).unwrap_err();
            assert!(e.contains(s.name()), "{e}");
        }
        // Not in Step Mode, and not an output that is no state.
        let e = check_settable(&x, true, State::StepComplete, &FMI3).unwrap_err();
        assert!(
            e.contains("in state StepMode only inputs and tunable parameters"),
            "{e}"
        );
        assert!(check_settable(&x, false, State::EventMode, &FMI3).is_err());
    }

    #[test]
    fn bad_combinations_are_named() {
        let mut p = Var::parameter("k", 1.0, "", "");
        p.variability = Variability::Continuous;
        assert!(check_combination(&p)
            .unwrap_err()
            .contains("parameter with variability continuous"));
        let i = Var::int_parameter("n", 1, "").initial(Initial::Approx);
        assert!(check_combination(&i).is_err());
    }
}
