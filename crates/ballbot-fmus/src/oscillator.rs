//! Oscillator: the export layer's test model (`fmu_export::example`, a damped oscillator with a
//! state event), declared here so that it is built, packaged and tested like the ballbot FMUs.

pub use fmu_export::example::*;

use crate::registry::{TestSignal, TestSpec};

/// The experiment fmu-build writes the Rust reference of and the validation tests run on this
/// FMU (docs/FMI.md, "Adding an FMU").
pub const TEST: TestSpec = TestSpec {
    inputs: &[(
        "u",
        TestSignal::Sine {
            offset: 0.5,
            amplitude: 1.0,
            freq_hz: 0.3,
        },
    )],
    start_values: &[("x", 0.8), ("k", 3.0)],
    me_skip: &["crossings"],
    ..TestSpec::default_for(&INFO)
};
