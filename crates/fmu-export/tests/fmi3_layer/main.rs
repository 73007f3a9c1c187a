//! In-process tests of the FMI 3.0 C bodies of `fmu_export::tooling::fmi3::entry` (no packaged
//! library): the Model Exchange and Co-Simulation lifecycles of the example Oscillator, equal to
//! the FMI 2.0 bodies' results, the refusals, and FMU states (docs/FMI.md).

mod harness;
mod lifecycle;
mod panics;
mod refusals;
mod states;
