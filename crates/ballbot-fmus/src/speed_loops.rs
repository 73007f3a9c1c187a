//! SpeedLoops: the three low-level motor speed loops (section II-B, Fig. 6) as an FMU, sampled at
//! `sample_period` (Co-Simulation; Model Exchange with time events). The law is
//! `control::speed_loop` (see docs/CONTROL.md for why the measured speed is not fed back by default).

use serde::{Deserialize, Serialize};

use ballbot_model::control::speed_loop::{SpeedLoop, SpeedLoopMemory};
use fmu_export::declare_variables;
use fmu_export::{DefaultExperiment, ModelInfo, ModelResult, Values, Var};
use fmu_export::{Sampled, SampledModel};

declare_variables! {
    pub static VARIABLES;
    SAMPLE_PERIOD = Var::parameter("sample_period", 0.001, "s", "sample period of the speed loops").min(1e-6).max(1.0),
    TAU = Var::parameter("tau", 0.005, "s", "time constant of the speed profile's first-order response (about 20 ms to settle, Fig. 6)").min(0.0),
    ACCEL_LIMIT = Var::parameter("accel_limit", 2000.0, "rad/s2", "wheel acceleration limit").min(0.0),
    SPEED_LIMIT = Var::parameter("speed_limit", 100.0, "rad/s", "wheel speed limit").min(0.0),
    K_MEAS = Var::parameter("k_meas", 0.0, "1/s", "gain of the correction on the measured wheel speed (0: profile only, see docs/CONTROL.md)"),
    PSI_DOT_REF_1 = Var::input("psi_dot_ref_1", "rad/s", "wheel 1 speed reference"),
    PSI_DOT_REF_2 = Var::input("psi_dot_ref_2", "rad/s", "wheel 2 speed reference"),
    PSI_DOT_REF_3 = Var::input("psi_dot_ref_3", "rad/s", "wheel 3 speed reference"),
    PSI_DOT_1 = Var::input("psi_dot_1", "rad/s", "wheel 1 measured speed"),
    PSI_DOT_2 = Var::input("psi_dot_2", "rad/s", "wheel 2 measured speed"),
    PSI_DOT_3 = Var::input("psi_dot_3", "rad/s", "wheel 3 measured speed"),
    PSI_DDOT_1 = Var::discrete_output("psi_ddot_1", "rad/s2", "wheel 1 angular acceleration command").depends(&[PSI_DOT_REF_1, PSI_DOT_1]),
    PSI_DDOT_2 = Var::discrete_output("psi_ddot_2", "rad/s2", "wheel 2 angular acceleration command").depends(&[PSI_DOT_REF_2, PSI_DOT_2]),
    PSI_DDOT_3 = Var::discrete_output("psi_ddot_3", "rad/s2", "wheel 3 angular acceleration command").depends(&[PSI_DOT_REF_3, PSI_DOT_3]),
    PSI_DOT_CMD_1 = Var::discrete_output("psi_dot_cmd_1", "rad/s", "wheel 1 speed commanded by the profile").depends(&[PSI_DOT_REF_1]),
    PSI_DOT_CMD_2 = Var::discrete_output("psi_dot_cmd_2", "rad/s", "wheel 2 speed commanded by the profile").depends(&[PSI_DOT_REF_2]),
    PSI_DOT_CMD_3 = Var::discrete_output("psi_dot_cmd_3", "rad/s", "wheel 3 speed commanded by the profile").depends(&[PSI_DOT_REF_3]);
    PSI_DOT_REF = PSI_DOT_REF_1..=PSI_DOT_REF_3,
    PSI_DOT = PSI_DOT_1..=PSI_DOT_3,
    PSI_DDOT = PSI_DDOT_1..=PSI_DDOT_3,
    PSI_DOT_CMD = PSI_DOT_CMD_1..=PSI_DOT_CMD_3,
}

/// The three loops (the layer's `Sampled` adds the sample clock).
#[derive(Clone, Debug)]
pub struct SpeedLoopBank {
    loops: [SpeedLoop; 3],
}

/// What of the loops an FMU state carries: each loop's memory (the profile's speed). Their
/// settings come from the parameter values again when a state is restored.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SpeedLoopsMemory {
    loops: [SpeedLoopMemory; 3],
}

/// The SpeedLoops FMU.
pub type SpeedLoops = Sampled<SpeedLoopBank>;

fn build(v: &Values) -> ModelResult<SpeedLoop> {
    SpeedLoop::new(
        v[SAMPLE_PERIOD],
        v[TAU],
        v[ACCEL_LIMIT],
        v[SPEED_LIMIT],
        v[K_MEAS],
    )
    .map_err(|e| e.to_string())
}

impl SampledModel for SpeedLoopBank {
    const INFO: ModelInfo = ModelInfo {
        name: "SpeedLoops",
        description: "Three low-level omni-wheel speed loops (Abdelrahim et al. 2025, section II-B): speed-profile \
                      generators with acceleration and speed limits",
        version: env!("CARGO_PKG_VERSION"),
        model_exchange: true,
        co_simulation: true,
        event_indicators: 0,
        directional_derivatives: false,
        variable_step: true,
        default_experiment: DefaultExperiment {
            start: 0.0,
            stop: 1.0,
            tolerance: 1e-6,
            step: 1e-3,
        },
        variables: VARIABLES,
    };

    type Evolving = SpeedLoopsMemory;

    fn initialize(v: &mut Values) -> ModelResult<Self> {
        let l = build(v)?;
        PSI_DDOT.set(v, [0.0; 3]);
        PSI_DOT_CMD.set(v, [0.0; 3]);
        Ok(SpeedLoopBank {
            loops: [l.clone(), l.clone(), l],
        })
    }

    fn period(&self) -> f64 {
        self.loops[0].ts
    }

    fn sample(&mut self, v: &mut Values, _t: f64) {
        let (refs, measured) = (PSI_DOT_REF.get(v), PSI_DOT.get(v));
        let mut accel = [0.0; 3];
        let mut cmd = [0.0; 3];
        for (i, l) in self.loops.iter_mut().enumerate() {
            accel[i] = l.update(refs[i], measured[i]);
            cmd[i] = l.profile_speed();
        }
        PSI_DDOT.set(v, accel);
        PSI_DOT_CMD.set(v, cmd);
    }

    fn evolving(&self) -> SpeedLoopsMemory {
        SpeedLoopsMemory {
            loops: [0, 1, 2].map(|i| self.loops[i].memory()),
        }
    }

    fn restore(v: &Values, memory: SpeedLoopsMemory) -> ModelResult<Self> {
        let l = build(v)?;
        let mut loops = [l.clone(), l.clone(), l];
        for (l, m) in loops.iter_mut().zip(memory.loops) {
            l.set_memory(m);
        }
        Ok(SpeedLoopBank { loops })
    }
}
