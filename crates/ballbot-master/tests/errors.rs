//! MasterError's variants as a caller sees them: a file that is not an FMU is the loader's
//! error, a bad option or an unknown name a bad input, an unwritable path an output error.

use ballbot_master::{check_writable, read_description, run_size, LoadedFmu, MasterError};

#[test]
fn a_file_that_is_not_a_zip_is_refused_by_the_loader() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plain.fmu");
    std::fs::write(&path, "not a zip archive").unwrap();
    let e = LoadedFmu::load(&path).err().expect("refused");
    assert!(
        matches!(&e, MasterError::Fmu(m) if m.contains("plain.fmu")),
        "{e:?}"
    );
    let e = read_description(&path).err().expect("refused");
    assert!(matches!(e, MasterError::Fmu(_)), "{e:?}");
    assert_eq!(e.function(), None);
}

#[test]
fn a_bad_option_is_a_bad_input_and_an_unwritable_path_an_output_error() {
    let e = run_size::record_every(0.003, 0.002).unwrap_err();
    assert!(
        matches!(&e, MasterError::Input(m) if m.starts_with("--output-interval")),
        "{e:?}"
    );
    let dir = tempfile::tempdir().unwrap();
    let e = check_writable(dir.path()).unwrap_err();
    assert!(
        matches!(&e, MasterError::Output(m) if m.starts_with("cannot write")),
        "{e:?}"
    );
}

#[test]
fn context_keeps_the_variant_and_the_failed_call() {
    let e = MasterError::call("fmi2DoStep", "Error", "fmi2DoStep failed: Error".into())
        .context(|m| format!("plant at t = 0.5: {m}"));
    assert_eq!(e.function(), Some("fmi2DoStep"));
    assert_eq!(e.to_string(), "plant at t = 0.5: fmi2DoStep failed: Error");
}
