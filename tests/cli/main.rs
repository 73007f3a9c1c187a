//! The `ballbot` commands, run as a process and through their entry points: messages, SSP,
//! typed connections, identification, plots, an interrupted sweep (docs/FMI.md, "Tests").

#[path = "../common/mod.rs"]
mod common;

mod cli_hardening;
mod cli_ssp;
mod cli_typed_connections;
mod ident_cli;
mod ident_synthetic;
mod plots;
mod sweep_resume;
