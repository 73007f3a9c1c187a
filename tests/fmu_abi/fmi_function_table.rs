//! The table of FMI functions (fmu-export's fmi2/functions.rs) is what docs/FMI.md shows and what the
//! FMU binaries export.

use fmu_export::tooling::fmi2::fsm::{Func, Interface, State, ALL_FUNCS};
use fmu_export::tooling::fmi2::functions::markdown_table;

#[test]
fn docs_show_the_table_of_the_code() {
    let docs = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/FMI.md"))
        .expect("docs/FMI.md");
    let table = markdown_table();
    assert!(
        docs.contains(&table),
        "docs/FMI.md must contain the table of fmu-export's fmi2/functions.rs; paste:\n{table}"
    );
}

#[test]
fn table_has_the_44_functions_of_fmi_2_0_with_their_interfaces() {
    assert_eq!(ALL_FUNCS.len(), 44);
    let count = |i: Interface| ALL_FUNCS.iter().filter(|f| f.interface() == i).count();
    assert_eq!(count(Interface::ModelExchange), 10);
    assert_eq!(count(Interface::CoSimulation), 9);
    assert_eq!(count(Interface::Both), 25);
    assert!(Func::DoStep.allowed().contains(State::StepComplete));
    assert!(!Func::DoStep.allowed().contains(State::StepFailed));
    assert_eq!(
        Func::GetNominalsOfContinuousStates.name(),
        "fmi2GetNominalsOfContinuousStates"
    );
}
