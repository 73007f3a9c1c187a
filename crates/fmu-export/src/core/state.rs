//! The states of an instance, one enum for Model Exchange and Co-Simulation and for both FMI
//! versions: FMI 2.0's states, which FMI 3.0 reads under its own names (Step Complete is FMI
//! 3.0's Step Mode; fmi3/fsm.rs). An FMU state stores the variant's index, so the order of the
//! variants is part of the FMU-state format (docs/FMI.md, "FMU state format").

use serde::{Deserialize, Serialize};

/// An instance's state (ME and CS states in one enum).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    StartAndEnd,
    Instantiated,
    InitializationMode,
    // Model Exchange
    EventMode,
    ContinuousTimeMode,
    // Co-Simulation
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    // both
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// This state's bit in a set of states.
    pub(crate) const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// The state's name (FMI 2.0's; each version gives its own to messages, core/version.rs).
    pub fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "StartAndEnd",
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    /// Whether this state can occur in an instance of the given kind (used to reject an FMU state
    /// taken from a Model Exchange instance being set into a Co-Simulation instance).
    pub fn belongs_to(self, co_simulation: bool) -> bool {
        match self {
            State::EventMode | State::ContinuousTimeMode => !co_simulation,
            State::StepComplete
            | State::StepInProgress
            | State::StepFailed
            | State::StepCanceled => co_simulation,
            _ => true,
        }
    }
}

use State::*;

/// Every state an instance can be in after instantiation, except Error and Fatal.
#[cfg(test)]
pub const LIVE_STATES: &[State] = &[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
];

/// Every state, in declaration order.
pub const ALL_STATES: [State; 12] = [
    StartAndEnd,
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn me_and_cs_states_are_disjoint() {
        assert!(EventMode.belongs_to(false) && !EventMode.belongs_to(true));
        assert!(StepComplete.belongs_to(true) && !StepComplete.belongs_to(false));
        assert!(Terminated.belongs_to(true) && Terminated.belongs_to(false));
    }
}
