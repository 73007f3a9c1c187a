//! The FMI version an instance is called through, as the core (instance.rs, me.rs, cs.rs,
//! snapshot.rs, access.rs, start_values.rs, instantiation.rs) needs to know it: the words of its
//! messages and its rule of which variables may be set when. Each backend passes its own when it
//! creates an instance (`fmi2::FMI2`, `fmi3::FMI3`), so an FMI 3.0 message never names an FMI 2.0
//! function, type, status or state, nor the other way round.
//!
//! The core starts no message with a function name: the backend's call guard (c_abi/call.rs)
//! puts the name of the function that was called in front of every message it logs. Where a
//! message must name another function, it names the core's [`Operation`] and the version gives
//! its function for it.

use super::state::State;
use super::status::Status;
use crate::model::VarType;

/// An operation of the core that a message may have to name: each version does it with its own
/// function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Operation {
    /// Giving startTime, stopTime and tolerance.
    SetupExperiment,
    /// Leaving Initialization Mode (where the model is built).
    ExitInitializationMode,
    /// Setting the time of a Model Exchange instance.
    SetTime,
}

#[cfg(test)]
impl Operation {
    /// Every operation.
    pub const ALL: [Operation; 3] = [
        Operation::SetupExperiment,
        Operation::ExitInitializationMode,
        Operation::SetTime,
    ];
}

/// One FMI version's words and rules (see the module documentation).
#[derive(Debug)]
pub struct Version {
    /// The function of this version that does an operation.
    pub function: fn(Operation) -> &'static str,
    /// The instantiation argument that carries the model's token, and the token's name
    /// (fmuGUID / GUID, instantiationToken / instantiationToken).
    pub token_argument: &'static str,
    pub token_name: &'static str,
    /// The C literal for false.
    pub false_literal: &'static str,
    /// The C type of Integer values.
    pub integer_type: &'static str,
    /// The modelDescription attribute that declares directional derivatives.
    pub directional_attribute: &'static str,
    /// A variable type's name in this version.
    pub type_name: fn(VarType) -> &'static str,
    /// A state's name in this version's state machine.
    pub state_name: fn(State) -> &'static str,
    /// A status's name.
    pub status_name: fn(Status) -> &'static str,
    /// Whether a continuous state may be set by value (fmi3SetFloat64) in Event Mode and
    /// Continuous-Time Mode: FMI 3.0.2 allows it (access.rs), FMI 2.0 does not.
    pub states_settable_after_initialization: bool,
}

#[cfg(test)]
mod tests {
    use super::Operation;
    use crate::core::state::{State, ALL_STATES};
    use crate::core::status::Status;
    use crate::fmi2::FMI2;
    use crate::fmi3::FMI3;
    use crate::model::VarType;

    #[test]
    fn each_version_speaks_its_own_words() {
        for (v, own, other) in [(&FMI2, "fmi2", "fmi3"), (&FMI3, "fmi3", "fmi2")] {
            let name = own;
            let mut words = vec![v.false_literal.to_string(), v.integer_type.to_string()];
            words.extend(Operation::ALL.map(|op| (v.function)(op).to_string()));
            for s in [
                Status::Ok,
                Status::Warning,
                Status::Discard,
                Status::Error,
                Status::Fatal,
            ] {
                words.push((v.status_name)(s).to_string());
            }
            for w in &words {
                assert!(w.starts_with(own) && !w.contains(other), "{name}: {w}");
            }
            for w in [v.token_argument, v.token_name, v.directional_attribute] {
                assert!(!w.contains(other), "{name}: {w}");
            }
            for s in ALL_STATES {
                assert!(!(v.state_name)(s).contains(other), "{name}: {s:?}");
            }
            for t in [VarType::Real, VarType::Integer, VarType::Boolean] {
                assert!(!(v.type_name)(t).is_empty());
            }
        }
        assert_eq!((FMI3.state_name)(State::StepComplete), "StepMode");
        assert_eq!((FMI3.type_name)(VarType::Real), "Float64");
        assert_eq!(
            (FMI2.function)(Operation::SetupExperiment),
            "fmi2SetupExperiment"
        );
        assert_eq!(
            (FMI3.function)(Operation::SetupExperiment),
            "fmi3EnterInitializationMode"
        );
    }
}
