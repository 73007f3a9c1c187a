//! The calling-sequence state machines of FMI 3.0 (common states section 2.3, Model Exchange 3.2,
//! Co-Simulation 4.2, Scheduled Execution 5.2 of the standard): the states, the core's states
//! read as FMI 3.0 ones ([`fmi3_state`]), and the function enum with the states each function
//! may be called in, generated from the one table of functions.rs. The names differ from the
//! FMI 2.0 ones of fmi2/fsm.rs on purpose (`Fmi3State`, `Fmi3Func`, `Fmi3Interface`): both
//! backends live in one crate.

use crate::core::state::State;

/// An instance's state in the FMI 3.0 state machines (the three interfaces' states in one enum,
/// plus the bookkeeping states StartAndEnd, Error and Fatal).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fmi3State {
    StartAndEnd,
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    // Model Exchange
    ContinuousTimeMode,
    // Co-Simulation
    StepMode,
    IntermediateUpdateMode,
    // Scheduled Execution
    ClockActivationMode,
    ClockUpdateMode,
    // all three
    ReconfigurationMode,
    Terminated,
    Error,
    Fatal,
}

impl Fmi3State {
    const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// The name used in "illegal call sequence in state S" messages.
    pub fn name(self) -> &'static str {
        match self {
            Fmi3State::StartAndEnd => "StartAndEnd",
            Fmi3State::Instantiated => "Instantiated",
            Fmi3State::ConfigurationMode => "ConfigurationMode",
            Fmi3State::InitializationMode => "InitializationMode",
            Fmi3State::EventMode => "EventMode",
            Fmi3State::ContinuousTimeMode => "ContinuousTimeMode",
            Fmi3State::StepMode => "StepMode",
            Fmi3State::IntermediateUpdateMode => "IntermediateUpdateMode",
            Fmi3State::ClockActivationMode => "ClockActivationMode",
            Fmi3State::ClockUpdateMode => "ClockUpdateMode",
            Fmi3State::ReconfigurationMode => "ReconfigurationMode",
            Fmi3State::Terminated => "Terminated",
            Fmi3State::Error => "Error",
            Fmi3State::Fatal => "Fatal",
        }
    }

    /// Whether this state occurs in the state machine of the given interface (`Common` means
    /// every interface). Event Mode is absent from Scheduled Execution, whose partitions run in
    /// Clock Activation Mode instead.
    pub fn belongs_to(self, interface: Fmi3Interface) -> bool {
        use Fmi3Interface::*;
        match self {
            Fmi3State::EventMode => interface != ScheduledExecution,
            Fmi3State::ContinuousTimeMode => matches!(interface, Common | ModelExchange),
            Fmi3State::StepMode | Fmi3State::IntermediateUpdateMode => {
                matches!(interface, Common | CoSimulation)
            }
            Fmi3State::ClockActivationMode | Fmi3State::ClockUpdateMode => {
                matches!(interface, Common | ScheduledExecution)
            }
            _ => true,
        }
    }
}

/// The FMI 3.0 state a state of the core stands for. The core's step states other than Step
/// Complete never occur (steps are synchronous) and are read as Step Mode.
pub fn fmi3_state(s: State) -> Fmi3State {
    match s {
        State::StartAndEnd => Fmi3State::StartAndEnd,
        State::Instantiated => Fmi3State::Instantiated,
        State::InitializationMode => Fmi3State::InitializationMode,
        State::EventMode => Fmi3State::EventMode,
        State::ContinuousTimeMode => Fmi3State::ContinuousTimeMode,
        State::StepComplete | State::StepInProgress | State::StepFailed | State::StepCanceled => {
            Fmi3State::StepMode
        }
        State::Terminated => Fmi3State::Terminated,
        State::Error => Fmi3State::Error,
        State::Fatal => Fmi3State::Fatal,
    }
}

/// A set of FMI 3.0 states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fmi3Mask(u16);

impl Fmi3Mask {
    const fn of(states: &[Fmi3State]) -> Fmi3Mask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        Fmi3Mask(bits)
    }
    pub const fn contains(self, s: Fmi3State) -> bool {
        self.0 & s.bit() != 0
    }
}

use Fmi3State::*;

/// Every state, in declaration order.
pub const ALL_FMI3_STATES: [Fmi3State; 14] = [
    StartAndEnd,
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepMode,
    IntermediateUpdateMode,
    ClockActivationMode,
    ClockUpdateMode,
    ReconfigurationMode,
    Terminated,
    Error,
    Fatal,
];

/// The section of fmi3Functions.h a function is declared in: the common functions, then those
/// of Model Exchange, Co-Simulation and Scheduled Execution only.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Interface {
    Common,
    ModelExchange,
    CoSimulation,
    ScheduledExecution,
}

/// Generates [`Fmi3Func`] and its queries from the rows of `fmi3_function_table!` (functions.rs).
macro_rules! fmi3_function_enum {
    ({} $(
        $variant:ident = $cname:ident($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty,
        $interface:ident, [$($state:ident),* $(,)?] => $body:ident;
    )*) => {
        /// The FMI 3.0 functions.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Fmi3Func {
            $($variant,)*
        }

        /// Every function, in the order of the table.
        pub const ALL_FMI3_FUNCS: [Fmi3Func; [$(stringify!($variant)),*].len()] =
            [$(Fmi3Func::$variant),*];

        impl Fmi3Func {
            /// The C symbol name, e.g. "fmi3DoStep".
            pub const fn name(self) -> &'static str {
                match self {
                    $(Fmi3Func::$variant => stringify!($cname),)*
                }
            }

            /// The section of the header the function belongs to.
            pub const fn interface(self) -> Fmi3Interface {
                match self {
                    $(Fmi3Func::$variant => Fmi3Interface::$interface,)*
                }
            }

            /// The states this function may be called in.
            pub const fn allowed(self) -> Fmi3Mask {
                match self {
                    $(Fmi3Func::$variant => Fmi3Mask::of(&[$($state),*]),)*
                }
            }

            /// The name of the function's body in `fmi3::entry`.
            pub const fn body(self) -> &'static str {
                match self {
                    $(Fmi3Func::$variant => stringify!($body),)*
                }
            }
        }
    };
}

crate::fmi3_function_table!(fmi3_function_enum, {});

impl Fmi3Func {
    /// Whether the function may be called on an instance of the given interface (`Common`
    /// functions on every one).
    pub fn applies_to(self, instance: Fmi3Interface) -> bool {
        let own = self.interface();
        own == Fmi3Interface::Common || own == instance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_can_be_called_somewhere_but_not_everywhere_except_get_version() {
        for f in ALL_FMI3_FUNCS {
            let n = ALL_FMI3_STATES
                .iter()
                .filter(|s| f.allowed().contains(**s))
                .count();
            assert!(n > 0, "{f:?}");
            assert_eq!(
                n == ALL_FMI3_STATES.len(),
                f == Fmi3Func::GetVersion,
                "{f:?}"
            );
        }
    }

    #[test]
    fn interface_functions_are_only_allowed_in_states_of_their_interface() {
        for f in ALL_FMI3_FUNCS {
            for s in ALL_FMI3_STATES {
                if f.allowed().contains(s) {
                    assert!(s.belongs_to(f.interface()), "{f:?} in {s:?}");
                }
            }
        }
    }

    #[test]
    fn error_allows_what_terminated_allows() {
        for f in ALL_FMI3_FUNCS {
            assert_eq!(
                f.allowed().contains(Error),
                f.allowed().contains(Terminated),
                "{f:?}"
            );
        }
    }

    #[test]
    fn applies_to_separates_the_interfaces() {
        assert!(Fmi3Func::DoStep.applies_to(Fmi3Interface::CoSimulation));
        assert!(!Fmi3Func::DoStep.applies_to(Fmi3Interface::ModelExchange));
        assert!(Fmi3Func::GetFloat64.applies_to(Fmi3Interface::ScheduledExecution));
        assert!(!Fmi3Func::SetTime.applies_to(Fmi3Interface::CoSimulation));
    }
}
