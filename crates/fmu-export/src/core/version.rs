//! The FMI version an instance is called through, as the shared implementation (instance.rs,
//! me.rs, cs.rs, snapshot.rs, access.rs, start_values.rs) needs to know it: the words of its
//! messages and its rule of which variables may be set when. Each backend passes its own when it
//! creates an instance ([`crate::entry::FMI2`], [`crate::fmi3::entry::FMI3`]), so an FMI 3.0
//! message never names an FMI 2.0 function, type, status or state, nor the other way round.
//!
//! The shared bodies start no message with a function name: the backend's call wrapper puts the
//! name of the function that was called in front of every message it logs.

use crate::ffi::fmi2Status;
use crate::fsm::State;
use crate::model::VarType;

/// One FMI version's words and rules (see the module documentation).
#[derive(Debug)]
pub struct Version {
    /// "FMI 2.0" or "FMI 3.0".
    pub name: &'static str,
    /// The call that gives startTime, stopTime and tolerance.
    pub setup_call: &'static str,
    /// The call that ends Initialization Mode.
    pub exit_initialization_call: &'static str,
    /// The call that sets the time of a Model Exchange instance.
    pub set_time_call: &'static str,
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
    pub status_name: fn(fmi2Status) -> &'static str,
    /// Whether a continuous state may be set by value (fmi3SetFloat64) in Event Mode and
    /// Continuous-Time Mode: FMI 3.0.2 allows it (access.rs), FMI 2.0 does not.
    pub states_settable_after_initialization: bool,
}

#[cfg(test)]
mod tests {
    use crate::entry::FMI2;
    use crate::fmi3::entry::FMI3;
    use crate::fsm::ALL_STATES;
    use crate::model::VarType;

    #[test]
    fn each_version_speaks_its_own_words() {
        for (v, own, other) in [(&FMI2, "fmi2", "fmi3"), (&FMI3, "fmi3", "fmi2")] {
            let mut words = vec![
                v.setup_call.to_string(),
                v.exit_initialization_call.to_string(),
                v.set_time_call.to_string(),
                v.false_literal.to_string(),
                v.integer_type.to_string(),
            ];
            for s in [
                crate::ffi::fmi2Status::fmi2Warning,
                crate::ffi::fmi2Status::fmi2Discard,
                crate::ffi::fmi2Status::fmi2Error,
                crate::ffi::fmi2Status::fmi2Fatal,
            ] {
                words.push((v.status_name)(s).to_string());
            }
            for w in &words {
                assert!(w.starts_with(own) && !w.contains(other), "{}: {w}", v.name);
            }
            for s in ALL_STATES {
                assert!(!(v.state_name)(s).contains(other), "{}: {s:?}", v.name);
            }
            for t in [VarType::Real, VarType::Integer, VarType::Boolean] {
                assert!(!(v.type_name)(t).is_empty());
            }
        }
        assert_eq!(
            (FMI3.state_name)(crate::fsm::State::StepComplete),
            "StepMode"
        );
        assert_eq!((FMI3.type_name)(VarType::Real), "Float64");
    }
}
