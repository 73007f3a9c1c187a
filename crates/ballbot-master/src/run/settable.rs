//! Which variables a start value (a scenario's, an SSP parameter binding) may set: checked from the
//! model description before any FMU is instantiated, so that a name the FMU lacks or a value the
//! FMU computes itself is refused with its component, variable and reason instead of failing (or,
//! in an FMU that does not check, doing nothing) inside the run.
//!
//! FMI 2.0 (section 3.2.3, 4.2.4) and 3.0 let an importer set, before initialization, parameters,
//! inputs and variables declared with a start value (`initial="exact"` or `"approx"`); an output or
//! local the FMU calculates has no start, and calculated parameters and the independent variable are
//! never set.

use std::collections::BTreeMap;

use fmi::schema::fmi2::Causality;

use crate::import::{Kind, VarInfo};
use crate::MasterError;

/// Errors unless `name = value` may be set on component `component` (an instance of `model`,
/// whose variables are `vars`); `what` says where the value comes from ("parameter binding",
/// "start value").
pub fn check_start(
    what: &str,
    component: &str,
    model: &str,
    vars: &BTreeMap<String, VarInfo>,
    name: &str,
    value: f64,
) -> Result<(), MasterError> {
    let at = format!("{what} {name} = {value} of component {component}");
    let Some(v) = vars.get(name) else {
        return Err(MasterError::Input(format!(
            "{at}: {model} has no variable of that name"
        )));
    };
    let why = match (&v.causality, v.start) {
        (Causality::Parameter | Causality::Input, _) => None,
        (Causality::CalculatedParameter, _) => Some(format!(
            "{name} is a calculated parameter that {model} computes"
        )),
        (Causality::Independent, _) => Some(format!("{name} is the independent variable (time)")),
        (Causality::Output, None) => Some(format!(
            "{name} is an output that {model} computes (it has no start value)"
        )),
        (_, None) => Some(format!(
            "{name} is a variable that {model} computes (it has no start value)"
        )),
        (_, Some(_)) => None,
    };
    if let Some(why) = why {
        return Err(MasterError::Input(format!(
            "{at}: {why}; only parameters, inputs and variables declared with a start value can \
             be set"
        )));
    }
    match v.kind {
        Kind::Real | Kind::Boolean => Ok(()),
        Kind::Integer if value.fract() == 0.0 && value.abs() <= i32::MAX as f64 => Ok(()),
        Kind::Integer => Err(MasterError::Input(format!(
            "{at}: {value} is not a value of this Integer variable"
        ))),
        Kind::Other => Err(MasterError::Input(format!(
            "{at}: {name} has a type the master cannot set (it sets Real, Integer and Boolean)"
        ))),
    }
}

/// [`check_start`] for every start value of a component.
pub fn check_starts(
    what: &str,
    component: &str,
    model: &str,
    vars: &BTreeMap<String, VarInfo>,
    start: &BTreeMap<String, f64>,
) -> Result<(), MasterError> {
    start
        .iter()
        .try_for_each(|(name, &value)| check_start(what, component, model, vars, name, value))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, causality: Causality, kind: Kind, start: Option<f64>) -> (String, VarInfo) {
        (
            name.into(),
            VarInfo {
                name: name.into(),
                vr: 0,
                causality,
                kind,
                start,
            },
        )
    }

    #[test]
    fn parameters_inputs_and_started_variables_may_be_set_and_nothing_else() {
        let vars: BTreeMap<String, VarInfo> = [
            var("k", Causality::Parameter, Kind::Real, Some(1.0)),
            var("u", Causality::Input, Kind::Real, Some(0.0)),
            var("x", Causality::Output, Kind::Real, Some(0.0)),
            var("energy", Causality::Output, Kind::Real, None),
            var("aux", Causality::Local, Kind::Real, None),
            var("k2", Causality::CalculatedParameter, Kind::Real, None),
            var("time", Causality::Independent, Kind::Real, None),
            var("n", Causality::Parameter, Kind::Integer, Some(1.0)),
            var("f32", Causality::Parameter, Kind::Other, None),
        ]
        .into_iter()
        .collect();
        let check = |n: &str, v: f64| check_start("start value", "c", "M", &vars, n, v);
        for n in ["k", "u", "x", "n"] {
            check(n, 2.0).unwrap();
        }
        for (n, v, why) in [
            ("nope", 1.0, "M has no variable of that name"),
            ("energy", 1.0, "an output that M computes"),
            ("aux", 1.0, "a variable that M computes"),
            ("k2", 1.0, "a calculated parameter"),
            ("time", 1.0, "independent variable"),
            ("n", 1.5, "not a value of this Integer variable"),
            ("f32", 1.0, "a type the master cannot set"),
        ] {
            let e = check(n, v).unwrap_err();
            assert!(matches!(e, MasterError::Input(_)), "{e:?}");
            let e = e.to_string();
            assert!(
                e.contains(why) && e.contains(&format!("start value {n} = {v} of component c")),
                "{e}"
            );
        }
    }
}
