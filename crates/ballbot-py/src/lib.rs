//! `ballbot_fmu._native`: what the Python package (python/ballbot_fmu) calls in Rust. The
//! package's Python code turns the results into DataFrames or numpy arrays; every error is a
//! `ballbot_fmu.BallbotError` with the one-line message the `ballbot` command prints.
//!
//! - [`run`]: one scenario in-process, its recording and units.
//! - [`summary`]: the README's metrics of a recording.
//! - [`sweep`]: a sweep (file or dict), a chunk of one, or a merge.
//! - the command line (`python -m ballbot_fmu`) and the package's FMU directory, here.

mod run;
mod summary;
mod sweep;
mod units;

use std::path::PathBuf;

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    _native,
    BallbotError,
    PyException,
    "An error of the ballbot master, with the one-line message the `ballbot` command prints."
);

/// The error of a call as the Python exception.
fn error(message: String) -> PyErr {
    BallbotError::new_err(message)
}

/// Runs the `ballbot` command line with `argv` (the program name first) and returns its exit
/// status. The interpreter's lock is released while it runs, so a PythonFMU FMU can take it.
#[pyfunction]
fn cli(py: Python<'_>, argv: Vec<String>) -> u8 {
    py.detach(|| ballbot_fmu::cli::run(argv))
}

/// Makes SIGINT, SIGTERM and SIGHUP end the process the way they end `ballbot` (the unpacked
/// FMUs removed, one line saying what was kept): for `python -m ballbot_fmu`, a process that is
/// only the command line. Call it before any other thread starts.
#[pyfunction]
fn install_interrupt_cleanup() -> PyResult<()> {
    ballbot_fmu::master::install_interrupt_cleanup().map_err(|e| error(e.into()))
}

/// The directory of the package's FMUs, the default after `$FMU_DIR` for every call.
#[pyfunction]
fn set_fmu_dir(dir: PathBuf) {
    ballbot_fmu::fmu_dir::set_installed(dir);
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("BallbotError", m.py().get_type::<BallbotError>())?;
    m.add_function(wrap_pyfunction!(cli, m)?)?;
    m.add_function(wrap_pyfunction!(install_interrupt_cleanup, m)?)?;
    m.add_function(wrap_pyfunction!(set_fmu_dir, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(summary::summarize, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::toml_of_json, m)?)?;
    Ok(())
}
