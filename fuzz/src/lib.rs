//! A seeded fuzzer of the FMI 2.0 and FMI 3.0 C ABIs of packaged FMUs (the version comes from
//! each modelDescription.xml).
//!
//! Every case is a list of calls generated from `(seed, case number)` and the FMU's
//! modelDescription.xml (legal sequences, targeted misuse, out-of-order calls, non-finite and
//! huge times and steps, tampered serialized states, random sequences). Each case runs in a
//! forked child with an alarm per call and an address-space limit; the parent records a signal,
//! a hang or a broken rule (an *oracle*, see [`exec`]). A failing case prints as a call list and
//! re-runs with `--fmu NAME --seed N --case K`. The fuzzer does not link the code that built the
//! FMUs: it loads the libraries from the archives as any importer would.

pub mod abi;
pub mod api;
pub mod api3;
pub mod case;
pub mod exec;
pub mod fmu;
pub mod md;
pub mod run;
