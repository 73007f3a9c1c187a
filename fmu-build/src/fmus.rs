//! Every FMU of the project, with its test experiment: the list fmu-build packages and the
//! validation tests iterate.

use crate::registry::{Fmu, TestSignal, TestSpec};
use ballbot_fmus::{balance_controller, plant, plant3d, speed_loops};
use fmu_export::example as oscillator;
use fmu_export::FmuModel;

/// Every FMU the project builds. To add one: a module here, a cdylib crate under fmus/ and a line
/// below (see docs/FMI.md).
pub static ALL: &[Fmu] = &[
    Fmu::of::<oscillator::Oscillator>("Oscillator").with_test(TestSpec {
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
        ..TestSpec::default_for(&oscillator::INFO)
    }),
    Fmu::of::<plant::BallbotPlant>("BallbotPlant").with_test(TestSpec {
        inputs: &[
            (
                "psi_ddot_1",
                TestSignal::Sine {
                    offset: 0.0,
                    amplitude: 0.5,
                    freq_hz: 1.0,
                },
            ),
            (
                "F_y",
                TestSignal::Step {
                    time: 0.5,
                    before: 0.0,
                    after: 0.2,
                },
            ),
        ],
        start_values: &[("theta_x", 0.01), ("theta_z", 0.2)],
        stop_time: 1.0,
        ..TestSpec::default_for(&plant::BallbotPlant::INFO)
    }),
    // The experiment of BallbotPlant, and the ball rolling while the body turns: coupled motion.
    Fmu::of::<plant3d::BallbotPlant3D>("BallbotPlant3D").with_test(TestSpec {
        inputs: &[
            (
                "psi_ddot_1",
                TestSignal::Sine {
                    offset: 0.0,
                    amplitude: 0.5,
                    freq_hz: 1.0,
                },
            ),
            (
                "F_y",
                TestSignal::Step {
                    time: 0.5,
                    before: 0.0,
                    after: 0.2,
                },
            ),
        ],
        start_values: &[
            ("theta_x", 0.01),
            ("theta_y", -0.02),
            ("theta_z", 0.2),
            ("omega_z", 1.0),
            ("v_x", 0.1),
        ],
        stop_time: 1.0,
        ..TestSpec::default_for(&plant3d::BallbotPlant3D::INFO)
    }),
    Fmu::of::<speed_loops::SpeedLoops>("SpeedLoops").with_test(TestSpec {
        inputs: &[
            (
                "psi_dot_ref_1",
                TestSignal::Step {
                    time: 0.1,
                    before: 0.0,
                    after: 10.0,
                },
            ),
            (
                "psi_dot_ref_2",
                TestSignal::Sine {
                    offset: 0.0,
                    amplitude: 3.0,
                    freq_hz: 2.0,
                },
            ),
        ],
        stop_time: 0.5,
        ..TestSpec::default_for(&speed_loops::SpeedLoops::INFO)
    }),
    Fmu::of::<balance_controller::BalanceController>("BalanceController").with_test(TestSpec {
        inputs: &[
            (
                "theta_x",
                TestSignal::Sine {
                    offset: 0.0,
                    amplitude: 0.03,
                    freq_hz: 1.0,
                },
            ),
            (
                "y_ref",
                TestSignal::Step {
                    time: 0.2,
                    before: 0.0,
                    after: 0.5,
                },
            ),
        ],
        stop_time: 1.0,
        ..TestSpec::default_for(&balance_controller::BalanceController::INFO)
    }),
];

/// Every FMU the project builds.
pub fn all() -> &'static [Fmu] {
    ALL
}
