//! `ballbot`: the command line of src/cli.rs, with the interrupt handling of a command-line
//! program (an interrupted run removes the FMUs it unpacked).

use std::process::ExitCode;

use ballbot_fmu::master::install_interrupt_cleanup;

fn main() -> ExitCode {
    // First, before any thread starts.
    if let Err(e) = install_interrupt_cleanup() {
        eprintln!("ballbot: {e}");
        return ExitCode::FAILURE;
    }
    ExitCode::from(ballbot_fmu::cli::run(std::env::args_os()))
}
