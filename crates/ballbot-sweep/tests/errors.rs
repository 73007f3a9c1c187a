//! SweepError's variants: a bad SWEEP.toml is a configuration error naming its key, an unreadable
//! file an input error, a master error a failed run with the master's error as its source.

use std::error::Error as _;
use std::path::Path;

use ballbot_master::MasterError;
use ballbot_sweep::{SweepError, SweepSpec};

const HEAD: &str = "scenario = \"step_x\"\n";

fn refused(text: &str) -> SweepError {
    SweepSpec::parse(text, Path::new(".")).expect_err("refused")
}

#[test]
fn an_unknown_key_is_a_configuration_error_naming_it() {
    let e = refused(&format!("{HEAD}speling = 3\n"));
    assert!(matches!(e, SweepError::Config { .. }), "{e:?}");
    assert_eq!(e.key(), Some("speling"), "{e}");
    assert!(e.to_string().contains("speling"), "{e}");
}

#[test]
fn a_bad_range_is_a_configuration_error_naming_its_key() {
    let e = refused(&format!(
        "{HEAD}[[grid]]\nname = \"B_vk\"\nfrom = 2.0\nto = 1.0\nsteps = 3\n"
    ));
    assert!(matches!(e, SweepError::Config { .. }), "{e:?}");
    assert_eq!(e.key(), Some("grid[0] (B_vk)"), "{e}");
    let e = refused(&format!(
        "{HEAD}[monte_carlo]\nruns = 0\n[[monte_carlo.parameter]]\nname = \"J_w\"\n\
         distribution = \"normal\"\nmean = 0.4\nstd = 0.01\n"
    ));
    assert_eq!(e.key(), Some("monte_carlo.runs"), "{e}");
}

#[test]
fn an_unreadable_file_is_an_input_error() {
    let e = SweepSpec::load(Path::new("/nonexistent/SWEEP.toml")).unwrap_err();
    assert!(
        matches!(&e, SweepError::Input(m) if m.starts_with("cannot read")),
        "{e:?}"
    );
}

#[test]
fn a_master_error_is_a_failed_run_with_it_as_source() {
    let inner = MasterError::call("fmi2DoStep", "Error", "fmi2DoStep failed: Error".into());
    let e = SweepError::from(inner.clone());
    assert!(matches!(e, SweepError::Run { .. }), "{e:?}");
    assert_eq!(e.to_string(), inner.to_string());
    let source = e.source().expect("the master's error");
    assert_eq!(
        source
            .downcast_ref::<MasterError>()
            .and_then(|m| m.function()),
        Some("fmi2DoStep")
    );
}
