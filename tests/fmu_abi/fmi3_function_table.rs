//! The FMI 3.0 table of functions (fmu-export's fmi3/functions.rs): its size per section of the
//! standard's fmi3Functions.h, a few state masks of the standard's state machines, the names, and
//! the Markdown rendering docs/FMI.md will show.

use fmu_export::tooling::fmi3::fsm::{
    Fmi3Func, Fmi3Interface, Fmi3State, ALL_FMI3_FUNCS, ALL_FMI3_STATES,
};
use fmu_export::tooling::fmi3::functions::markdown_table;

fn states_of(f: Fmi3Func) -> Vec<Fmi3State> {
    ALL_FMI3_STATES
        .into_iter()
        .filter(|s| f.allowed().contains(*s))
        .collect()
}

#[test]
fn the_table_has_the_75_functions_of_the_header_by_section() {
    // fmi3Functions.h: 61 common functions, 10 Model Exchange, 3 Co-Simulation, 1 Scheduled
    // Execution (fmu-export's own test checks the total against the bindings of that header).
    assert_eq!(ALL_FMI3_FUNCS.len(), 75);
    let count = |i: Fmi3Interface| ALL_FMI3_FUNCS.iter().filter(|f| f.interface() == i).count();
    assert_eq!(count(Fmi3Interface::Common), 61);
    assert_eq!(count(Fmi3Interface::ModelExchange), 10);
    assert_eq!(count(Fmi3Interface::CoSimulation), 3);
    assert_eq!(count(Fmi3Interface::ScheduledExecution), 1);
    assert_eq!(
        Fmi3Func::ActivateModelPartition.interface(),
        Fmi3Interface::ScheduledExecution
    );
    assert_eq!(
        Fmi3Func::EnterStepMode.interface(),
        Fmi3Interface::CoSimulation
    );
    assert_eq!(
        Fmi3Func::GetContinuousStateDerivatives.interface(),
        Fmi3Interface::ModelExchange
    );
}

#[test]
fn names_are_unique_fmi3_prefixed_and_bodies_unique() {
    let mut names: Vec<_> = ALL_FMI3_FUNCS.iter().map(|f| f.name()).collect();
    assert!(names.iter().all(|n| n.starts_with("fmi3")), "{names:?}");
    names.sort();
    names.dedup();
    assert_eq!(names.len(), ALL_FMI3_FUNCS.len());
    let mut bodies: Vec<_> = ALL_FMI3_FUNCS.iter().map(|f| f.body()).collect();
    bodies.sort();
    bodies.dedup();
    assert_eq!(bodies.len(), ALL_FMI3_FUNCS.len());
    assert_eq!(Fmi3Func::GetFMUState.name(), "fmi3GetFMUState");
    assert_eq!(Fmi3Func::GetUInt64.body(), "get_uint64");
}

#[test]
fn masks_follow_the_state_machines_of_the_standard() {
    use Fmi3State::*;
    assert_eq!(states_of(Fmi3Func::DoStep), [StepMode]);
    assert_eq!(
        states_of(Fmi3Func::EnterEventMode),
        [ContinuousTimeMode, StepMode]
    );
    assert_eq!(states_of(Fmi3Func::EnterContinuousTimeMode), [EventMode]);
    assert_eq!(
        states_of(Fmi3Func::ActivateModelPartition),
        [ClockActivationMode]
    );
    assert_eq!(states_of(Fmi3Func::EnterInitializationMode), [Instantiated]);
    assert_eq!(
        states_of(Fmi3Func::ExitInitializationMode),
        [InitializationMode]
    );
    assert_eq!(
        states_of(Fmi3Func::ExitConfigurationMode),
        [ConfigurationMode, ReconfigurationMode]
    );
    for f in [
        Fmi3Func::InstantiateModelExchange,
        Fmi3Func::InstantiateCoSimulation,
        Fmi3Func::InstantiateScheduledExecution,
    ] {
        assert_eq!(states_of(f), [StartAndEnd], "{f:?}");
    }
    // FMI 3.0 moved fmi3SetTime out of Event Mode (section 3.2, Continuous-Time Mode).
    assert_eq!(states_of(Fmi3Func::SetTime), [ContinuousTimeMode]);
    assert_eq!(states_of(Fmi3Func::GetClock), [EventMode, ClockUpdateMode]);
    assert_eq!(states_of(Fmi3Func::SetShiftDecimal), [InitializationMode]);
    assert_eq!(
        states_of(Fmi3Func::GetNumberOfContinuousStates),
        [Instantiated, EventMode]
    );
    assert_eq!(
        states_of(Fmi3Func::GetOutputDerivatives),
        [StepMode, IntermediateUpdateMode, Terminated, Error]
    );
    // Inside the FMU's own callbacks the instance is neither reset nor freed.
    for s in [IntermediateUpdateMode, ClockUpdateMode] {
        assert!(!Fmi3Func::Reset.allowed().contains(s), "{s:?}");
        assert!(!Fmi3Func::FreeInstance.allowed().contains(s), "{s:?}");
    }
    // Values can be read in Terminated but no longer written; structural parameters are written
    // in (Re)ConfigurationMode.
    assert!(Fmi3Func::GetFloat64.allowed().contains(Terminated));
    assert!(!Fmi3Func::SetFloat64.allowed().contains(Terminated));
    assert!(Fmi3Func::SetUInt64.allowed().contains(ReconfigurationMode));
    assert!(!Fmi3Func::GetFloat64.allowed().contains(Instantiated));
    assert!(Fmi3Func::SetFloat64.allowed().contains(Instantiated));
    // After fmi3Error the standard allows restoring a state, resetting or freeing.
    for f in [
        Fmi3Func::SetFMUState,
        Fmi3Func::Reset,
        Fmi3Func::FreeInstance,
    ] {
        assert!(f.allowed().contains(Error), "{f:?}");
    }
    assert!(!Fmi3Func::DoStep.allowed().contains(Error));
}

#[test]
fn nothing_but_free_and_get_version_in_fatal() {
    for f in ALL_FMI3_FUNCS {
        let ok = matches!(f, Fmi3Func::FreeInstance | Fmi3Func::GetVersion);
        assert_eq!(f.allowed().contains(Fmi3State::Fatal), ok, "{f:?}");
    }
}

#[test]
fn markdown_table_has_one_row_per_function() {
    let table = markdown_table();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines[0], "| function | interface | may be called in |");
    assert_eq!(lines[1], "|---|---|---|");
    assert_eq!(lines.len(), 2 + ALL_FMI3_FUNCS.len());
    assert_eq!(lines[2], "| `fmi3GetVersion` | common | every state |");
    assert!(
        lines.contains(&"| `fmi3DoStep` | CS | StepMode |"),
        "{table}"
    );
    assert!(
        lines.contains(&"| `fmi3ActivateModelPartition` | SE | ClockActivationMode |"),
        "{table}"
    );
    assert!(
        lines.contains(&"| `fmi3EnterEventMode` | common | ContinuousTimeMode, StepMode |"),
        "{table}"
    );
}
