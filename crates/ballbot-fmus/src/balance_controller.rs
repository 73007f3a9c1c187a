//! BalanceController: the high-level controller of Fig. 12 as an FMU, sampled at `sample_period`
//! (Co-Simulation; Model Exchange with time events).
//!
//! Each sample: estimate the state from IMU and encoders (eq. 10-11), compute the virtual wheel
//! accelerations with the law selected by `mode` (per vertical plane) and the heading LQR, add the
//! excitation inputs, integrate to virtual wheel speeds and map them to the wheel speed references
//! with J^-1. The laws are in `control::*`; this file only maps FMI values onto them.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use ballbot_model::control::double_loop::{design, DoubleLoop, DoubleLoopMemory, DoubleLoopParams};
use ballbot_model::control::estimator::{plane_state, Estimator, EstimatorMemory, Measurements};
use ballbot_model::control::heading::HeadingController;
use ballbot_model::control::pd::{PdController, PdMemory};
use ballbot_model::control::sensors::{SensorConfig, SensorMemory, SensorModel};
use ballbot_model::control::state_feedback::StateFeedback;
use ballbot_model::control::two_loop::{TwoLoop, TwoLoopMemory};
use ballbot_model::control::Plane;
use ballbot_model::model::kinematics::{wheel_jacobian, wheel_jacobian_inv};
use ballbot_model::model::params::{Params, ALPHA_MAX, ALPHA_MIN, BETA_MAX, BETA_MIN};
use fmu_export::declare_variables;
use fmu_export::{DefaultExperiment, ModelInfo, ModelResult, Values, Var};
use fmu_export::{Sampled, SampledModel};

const RAD: &str = "rad";
const ACC: &str = "rad/s2";
/// Inputs every output depends on (all measurements and references).
const ALL_INPUTS: &[usize] = &[
    THETA_X,
    THETA_Y,
    THETA_Z,
    OMEGA_X,
    OMEGA_Y,
    OMEGA_Z,
    PSI_1,
    PSI_2,
    PSI_3,
    PSI_DOT_1,
    PSI_DOT_2,
    PSI_DOT_3,
    X_REF,
    Y_REF,
    THETA_Z_REF,
    EXCITATION_X,
    EXCITATION_Y,
    EXCITATION_Z,
];

declare_variables! {
    pub static VARIABLES;
    SAMPLE_PERIOD = Var::parameter("sample_period", 0.008, "s", "sample period (125 Hz)").min(1e-6).max(1.0),
    MODE: Int = Var::int_parameter("mode", 2, "1 = PD balancing (eq. 12-15), 2 = LQR (eq. 27), 3 = two-loop LQR + outer PD (Fig. 25/27), 4 = double-loop LQR + PI (Pham)").min(1.0).max(4.0),
    // The controller's model of the robot's geometry (for J, eq. 8, and eq. 10-11).
    ALPHA = Var::parameter("alpha", std::f64::consts::FRAC_PI_4, RAD, "omni-wheel zenith angle (controller's model)").display("deg").min(ALPHA_MIN).max(ALPHA_MAX),
    BETA = Var::parameter("beta", 2.0943951023931953, RAD, "motor spacing, wheel 1 on the x axis (controller's model)").display("deg").min(BETA_MIN).max(BETA_MAX),
    R_K = Var::parameter("r_k", 0.115, "m", "ball radius (controller's model)").min(0.0),
    R_W = Var::parameter("r_w", 0.050, "m", "omni-wheel radius (controller's model)").min(0.0),
    EXACT_KINEMATICS: Bool = Var::bool_parameter("exact_kinematics", false, "ball position from the exact inverse kinematics instead of eq. 10-11 as printed (which ignores the tilt)"),
    // Mode 1: PD of eq. 12-15 on the tilt of each vertical plane.
    PD_KP = Var::parameter("pd_Kp", 23.0, "rad/s2/rad", "PD proportional gain").min(0.0),
    PD_KD = Var::parameter("pd_Kd", 4.0, "rad/s/rad", "PD derivative gain").min(0.0),
    PD_N = Var::parameter("pd_N", 300.0, "1/s", "PD derivative filter coefficient").min(0.0),
    // Mode 2: LQR u = -K (x - x_ref) on [theta, omega, pos, vel] (eq. 27, section V-B).
    LQR_K_THETA = Var::parameter("lqr_K_theta", -18.07, "rad/s2/rad", "LQR gain on the tilt"),
    LQR_K_OMEGA = Var::parameter("lqr_K_omega", -5.20, "rad/s", "LQR gain on the tilt rate (rad/s2 per rad/s)"),
    LQR_K_POS = Var::parameter("lqr_K_pos", -3.53, "rad/s2/m", "LQR gain on the ball position"),
    LQR_K_VEL = Var::parameter("lqr_K_vel", -2.39, "rad/m", "LQR gain on the ball velocity (rad/s2 per m/s)"),
    // Mode 3: two-loop control (section V-C).
    TL_K_THETA = Var::parameter("tl_K_theta", -18.07, "rad/s2/rad", "two-loop inner LQR gain on the tilt"),
    TL_K_OMEGA = Var::parameter("tl_K_omega", -2.5, "rad/s", "two-loop inner LQR gain on the tilt rate"),
    TL_K_POS = Var::parameter("tl_K_pos", 0.0, "rad/s2/m", "two-loop inner LQR gain on the position"),
    TL_K_VEL = Var::parameter("tl_K_vel", 0.0, "rad/m", "two-loop inner LQR gain on the velocity"),
    TL_KP = Var::parameter("tl_Kp", 0.159, "rad/m", "two-loop outer PD proportional gain"),
    TL_KD = Var::parameter("tl_Kd", 0.0628, "rad.s/m", "two-loop outer PD derivative gain"),
    TL_TILT_MAX = Var::parameter("tl_tilt_max", std::f64::consts::PI / 30.0, RAD, "saturation of the tilt reference (6 deg)").display("deg").min(0.0),
    TL_LOWPASS: Bool = Var::bool_parameter("tl_lowpass", true, "low-pass the position reference (Fig. 27)"),
    TL_LOWPASS_T = Var::parameter("tl_lowpass_T", 0.4, "s", "time constant of the position-reference low-pass").min(0.0),
    // Heading LQR (section V-D), every mode.
    HD_K_THETA = Var::parameter("hd_K_theta", 1.2910, "rad/s2/rad", "heading LQR gain on theta_z"),
    HD_K_OMEGA = Var::parameter("hd_K_omega", 1.4318, "rad/s", "heading LQR gain on omega_z"),
    // Mode 4: Pham's double loop, designed at initialization for the controller's model (the
    // paper's Table 3/4 values with the geometry above) by Pham eq. 34-48.
    DL_XI = Var::parameter("dl_xi", 0.2, "1", "double loop: damping ratio of the inner velocity loop (Pham eq. 34)").min(0.0),
    DL_OMEGA_N = Var::parameter("dl_omega_n", 2.5, "rad/s", "double loop: natural frequency of the inner velocity loop").min(0.0),
    DL_Q_POS = Var::parameter("dl_Q_pos", 10.0, "1", "double loop: outer LQR weight on the position").min(0.0),
    DL_Q_THETA = Var::parameter("dl_Q_theta", 2.0, "1", "double loop: outer LQR weight on the tilt").min(0.0),
    DL_Q_VEL = Var::parameter("dl_Q_vel", 10.0, "1", "double loop: outer LQR weight on the velocity").min(0.0),
    DL_Q_OMEGA = Var::parameter("dl_Q_omega", 2.0, "1", "double loop: outer LQR weight on the tilt rate").min(0.0),
    DL_Q_INT = Var::parameter("dl_Q_int", 4.0, "1", "double loop: outer LQR weight on the integral state x5").min(0.0),
    DL_R = Var::parameter("dl_R", 4.0, "1", "double loop: outer LQR input weight").min(0.0),
    DL_RAMP_SPEED = Var::parameter("dl_ramp_speed", 0.0, "m/s", "double loop: ramp the position reference at this speed (0: step)").min(0.0),
    // Optional sensor realism (all off by default), applied to the measurement inputs.
    IMU_THETA_NOISE = Var::parameter("imu_theta_noise", 0.0, RAD, "standard deviation of the IMU tilt noise").display("deg").min(0.0),
    IMU_OMEGA_NOISE = Var::parameter("imu_omega_noise", 0.0, "rad/s", "standard deviation of the gyro noise").min(0.0),
    NOISE_SEED: Int = Var::int_parameter("noise_seed", 1, "seed of the sensor noise generator").min(0.0),
    ENCODER_COUNTS = Var::parameter("encoder_counts", 0.0, "1", "encoder counts per wheel revolution (0: ideal)").min(0.0),
    COMPLEMENTARY_N = Var::parameter("complementary_N", 0.0, "s", "time constant of the complementary filter of eq. 1 (0: off, the IMU angle is used)").min(0.0),
    SPEED_AVERAGE: Bool = Var::bool_parameter("speed_average", false, "window-3 moving average on the measured wheel speeds"),
    U_MAX = Var::parameter("u_max", 1000.0, ACC, "saturation of each virtual wheel acceleration command").min(0.0),
    // Measurements (from the plant) and references.
    THETA_X = Var::input("theta_x", RAD, "measured tilt about x (IMU)").display("deg"),
    THETA_Y = Var::input("theta_y", RAD, "measured tilt about y (IMU)").display("deg"),
    THETA_Z = Var::input("theta_z", RAD, "measured heading (IMU)").display("deg"),
    OMEGA_X = Var::input("omega_x", "rad/s", "measured rate about x (IMU)"),
    OMEGA_Y = Var::input("omega_y", "rad/s", "measured rate about y (IMU)"),
    OMEGA_Z = Var::input("omega_z", "rad/s", "measured yaw rate (IMU)"),
    PSI_1 = Var::input("psi_1", RAD, "omni-wheel 1 angle (encoder)").display("deg"),
    PSI_2 = Var::input("psi_2", RAD, "omni-wheel 2 angle (encoder)").display("deg"),
    PSI_3 = Var::input("psi_3", RAD, "omni-wheel 3 angle (encoder)").display("deg"),
    PSI_DOT_1 = Var::input("psi_dot_1", "rad/s", "omni-wheel 1 speed (encoder)"),
    PSI_DOT_2 = Var::input("psi_dot_2", "rad/s", "omni-wheel 2 speed (encoder)"),
    PSI_DOT_3 = Var::input("psi_dot_3", "rad/s", "omni-wheel 3 speed (encoder)"),
    X_REF = Var::input("x_ref", "m", "ball position reference, x"),
    Y_REF = Var::input("y_ref", "m", "ball position reference, y"),
    THETA_Z_REF = Var::input("theta_z_ref", RAD, "heading reference").display("deg"),
    EXCITATION_X = Var::input("excitation_x", ACC, "excitation added to the yz-plane command u_x (identification, Fig. 16)"),
    EXCITATION_Y = Var::input("excitation_y", ACC, "excitation added to the xz-plane command u_y"),
    EXCITATION_Z = Var::input("excitation_z", ACC, "excitation added to the heading command u_z (Fig. 18)"),
    // Outputs.
    PSI_DOT_REF_1 = Var::discrete_output("psi_dot_ref_1", "rad/s", "wheel 1 speed reference").depends(ALL_INPUTS),
    PSI_DOT_REF_2 = Var::discrete_output("psi_dot_ref_2", "rad/s", "wheel 2 speed reference").depends(ALL_INPUTS),
    PSI_DOT_REF_3 = Var::discrete_output("psi_dot_ref_3", "rad/s", "wheel 3 speed reference").depends(ALL_INPUTS),
    U_X = Var::discrete_output("u_x", ACC, "virtual wheel acceleration command, yz-plane (incl. excitation)").depends(ALL_INPUTS),
    U_Y = Var::discrete_output("u_y", ACC, "virtual wheel acceleration command, xz-plane (incl. excitation)").depends(ALL_INPUTS),
    U_Z = Var::discrete_output("u_z", ACC, "virtual wheel acceleration command, heading (incl. excitation)").depends(ALL_INPUTS),
    X_EST = Var::discrete_output("x_est", "m", "estimated ball position x (encoders)").depends(ALL_INPUTS),
    Y_EST = Var::discrete_output("y_est", "m", "estimated ball position y (encoders)").depends(ALL_INPUTS),
    V_X_EST = Var::discrete_output("v_x_est", "m/s", "estimated ball velocity x").depends(ALL_INPUTS),
    V_Y_EST = Var::discrete_output("v_y_est", "m/s", "estimated ball velocity y").depends(ALL_INPUTS),
    THETA_X_REF = Var::discrete_output("theta_x_ref", RAD, "tilt reference of the two-loop outer PD, yz-plane").display("deg").depends(ALL_INPUTS),
    THETA_Y_REF = Var::discrete_output("theta_y_ref", RAD, "tilt reference of the two-loop outer PD, xz-plane").display("deg").depends(ALL_INPUTS);
    GEOMETRY = ALPHA..=R_W,
    PD_GAINS = PD_KP..=PD_N,
    LQR_K = LQR_K_THETA..=LQR_K_VEL,
    TL_K = TL_K_THETA..=TL_K_VEL,
    HD_K = HD_K_THETA..=HD_K_OMEGA,
    DL_Q = DL_Q_POS..=DL_Q_INT,
    THETA = THETA_X..=THETA_Z,
    OMEGA = OMEGA_X..=OMEGA_Z,
    PSI = PSI_1..=PSI_3,
    PSI_DOT = PSI_DOT_1..=PSI_DOT_3,
    EXCITATION = EXCITATION_X..=EXCITATION_Z,
    OUTPUTS = PSI_DOT_REF_1..=THETA_Y_REF,
    PSI_DOT_REF = PSI_DOT_REF_1..=PSI_DOT_REF_3,
    U = U_X..=U_Z,
    TILT_REF = THETA_X_REF..=THETA_Y_REF,
}

/// The control law for the vertical planes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Pd,
    Lqr,
    TwoLoop,
    DoubleLoop,
}

/// The BalanceController FMU.
pub type BalanceController = Sampled<BalanceLaw>;

/// Estimator, the controllers of both planes and the integrated virtual wheel speed commands
/// (the layer's `Sampled` adds the sample clock).
#[derive(Clone, Debug)]
pub struct BalanceLaw {
    ts: f64,
    mode: Mode,
    estimator: Estimator,
    pd: [PdController; 2],
    lqr: StateFeedback,
    two_loop: [TwoLoop; 2],
    heading: HeadingController,
    /// Designed only in mode 4.
    double_loop: Option<[DoubleLoop; 2]>,
    sensors: SensorModel,
    j: Matrix3<f64>,
    j_inv: Matrix3<f64>,
    u_max: f64,
    /// Virtual wheel speed commands [psi_dot_x, psi_dot_y, psi_dot_z] (integrated accelerations).
    v_cmd: Vector3<f64>,
    primed: bool,
}

/// What of the controller an FMU state carries: the memories of the estimator, the controllers
/// and the sensor chain, and the integrated commands. The settings (gains, geometry, J, J^-1,
/// the double loop's design, limits) come from the parameter values again when a state is
/// restored, so a state cannot carry gains other than its parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BalanceMemory {
    estimator: EstimatorMemory,
    pd: [PdMemory; 2],
    two_loop: [TwoLoopMemory; 2],
    /// Only in mode 4.
    double_loop: Option<[DoubleLoopMemory; 2]>,
    sensors: SensorMemory,
    v_cmd: Vector3<f64>,
    primed: bool,
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The controller's geometry as a parameter set (the rest at the paper's values; only the
/// kinematics use it): the geometry parameters carry `Params`' names.
fn geometry(v: &Values) -> ModelResult<Params> {
    GEOMETRY.read(VARIABLES, v)
}

const PLANES: [Plane; 2] = [Plane::Yz, Plane::Xz];

impl BalanceLaw {
    fn from_values(v: &Values) -> ModelResult<BalanceLaw> {
        let mode = match MODE.get(v) {
            1 => Mode::Pd,
            2 => Mode::Lqr,
            3 => Mode::TwoLoop,
            4 => Mode::DoubleLoop,
            m => {
                return Err(format!(
                "parameter mode = {m}: must be 1 (PD), 2 (LQR), 3 (two-loop) or 4 (double-loop)"
            ))
            }
        };
        let ts = v[SAMPLE_PERIOD];
        if !(ts > 0.0 && ts.is_finite()) {
            return Err(format!(
                "parameter sample_period = {ts}: must be positive and finite"
            ));
        }
        let p = geometry(v)?;
        p.validate().map_err(err)?;
        if v[U_MAX].is_nan() || v[U_MAX] <= 0.0 {
            return Err(format!("parameter u_max = {}: must be positive", v[U_MAX]));
        }
        let [kp, kd, n] = PD_GAINS.get(v);
        let pd = PdController::new(kp, kd, n, ts).map_err(err)?;
        let lqr = StateFeedback::new(LQR_K.get(v)).map_err(err)?;
        let tau = if TL_LOWPASS.get(v) {
            v[TL_LOWPASS_T]
        } else {
            0.0
        };
        let tl =
            TwoLoop::new(TL_K.get(v), v[TL_KP], v[TL_KD], v[TL_TILT_MAX], tau, ts).map_err(err)?;
        let heading = HeadingController::new(HD_K.get(v)).map_err(err)?;
        let double_loop = if mode == Mode::DoubleLoop {
            let settings = DoubleLoopParams {
                xi: v[DL_XI],
                omega_n: v[DL_OMEGA_N],
                q: DL_Q.get(v),
                r: v[DL_R],
            };
            let make = |plane| -> ModelResult<DoubleLoop> {
                DoubleLoop::new(
                    design(&p, plane, &settings).map_err(err)?,
                    ts,
                    v[DL_RAMP_SPEED],
                )
                .map_err(err)
            };
            Some([make(Plane::Yz)?, make(Plane::Xz)?])
        } else {
            None
        };
        let sensors = SensorModel::new(
            SensorConfig {
                theta_noise_std: v[IMU_THETA_NOISE],
                omega_noise_std: v[IMU_OMEGA_NOISE],
                seed: NOISE_SEED.get(v) as u64,
                counts_per_rev: v[ENCODER_COUNTS],
                complementary_n: v[COMPLEMENTARY_N],
                speed_average: SPEED_AVERAGE.get(v),
            },
            ts,
        )
        .map_err(err)?;
        Ok(BalanceLaw {
            ts,
            mode,
            estimator: Estimator::new(p, EXACT_KINEMATICS.get(v)),
            pd: [pd.clone(), pd],
            lqr,
            two_loop: [tl.clone(), tl],
            heading,
            double_loop,
            sensors,
            j: wheel_jacobian(p.alpha, p.beta),
            j_inv: wheel_jacobian_inv(p.alpha, p.beta),
            u_max: v[U_MAX],
            v_cmd: Vector3::zeros(),
            primed: false,
        })
    }

    /// One controller sample with the inputs in `v`.
    fn take_sample(&mut self, v: &mut Values) {
        let truth = Measurements {
            theta: THETA.get(v),
            omega: OMEGA.get(v),
            psi: PSI.get(v),
            psi_dot: PSI_DOT.get(v),
        };
        let m = self.sensors.apply(&truth);
        if !self.primed {
            // Start integrating from the wheels' actual virtual speeds (0 for a robot at rest).
            self.v_cmd = self.j * Vector3::from(m.psi_dot);
            self.primed = true;
        }
        let x = self.estimator.update(&m);
        let refs = [v[Y_REF], v[X_REF]];
        let mut u = Vector3::zeros();
        let mut tilt_ref = [0.0; 2];
        for (k, plane) in PLANES.iter().enumerate() {
            let xp = plane_state(&x, *plane);
            u[k] = match self.mode {
                Mode::Pd => self.pd[k].update(0.0, xp[0]),
                Mode::Lqr => self.lqr.update(&xp, &[0.0, 0.0, refs[k], 0.0]),
                Mode::TwoLoop => self.two_loop[k].update(refs[k], &xp),
                Mode::DoubleLoop => match &mut self.double_loop {
                    Some(dl) => dl[k].update(refs[k], &xp),
                    None => 0.0,
                },
            };
            tilt_ref[k] = if self.mode == Mode::TwoLoop {
                self.two_loop[k].tilt_ref()
            } else {
                0.0
            };
        }
        TILT_REF.set(v, tilt_ref);
        u[2] = self.heading.update(v[THETA_Z_REF], m.theta[2], m.omega[2]);
        let excitation = Vector3::from(EXCITATION.get(v));
        u = (u + excitation).map(|c| c.max(-self.u_max).min(self.u_max));
        // Fig. 12: accelerations integrate to virtual speeds, mapped to wheel speeds by J^-1.
        self.v_cmd += self.ts * u;
        let wheel = self.j_inv * self.v_cmd;
        PSI_DOT_REF.set(v, wheel.into());
        U.set(v, u.into());
        v[X_EST] = x[ballbot_model::model::state::idx::X_K];
        v[Y_EST] = x[ballbot_model::model::state::idx::Y_K];
        v[V_X_EST] = x[ballbot_model::model::state::idx::V_X];
        v[V_Y_EST] = x[ballbot_model::model::state::idx::V_Y];
    }
}

impl SampledModel for BalanceLaw {
    const INFO: ModelInfo = ModelInfo {
        name: "BalanceController",
        description: "High-level ballbot controller (Abdelrahim et al. 2025, Fig. 12): PD, LQR, two-loop and \
                      Pham et al.'s double-loop balance laws, heading LQR, wheel speed references via J^-1",
        version: env!("CARGO_PKG_VERSION"),
        model_exchange: true,
        co_simulation: true,
        event_indicators: 0,
        directional_derivatives: false,
        variable_step: true,
        default_experiment: DefaultExperiment {
            start: 0.0,
            stop: 10.0,
            tolerance: 1e-6,
            step: 0.008,
        },
        variables: VARIABLES,
    };

    type Evolving = BalanceMemory;

    fn initialize(v: &mut Values) -> ModelResult<Self> {
        let law = BalanceLaw::from_values(v)?;
        OUTPUTS.set(v, [0.0; 12]);
        Ok(law)
    }

    fn period(&self) -> f64 {
        self.ts
    }

    fn sample(&mut self, v: &mut Values, _t: f64) {
        self.take_sample(v);
    }

    fn evolving(&self) -> BalanceMemory {
        BalanceMemory {
            estimator: self.estimator.memory(),
            pd: [0, 1].map(|k| self.pd[k].memory()),
            two_loop: [0, 1].map(|k| self.two_loop[k].memory()),
            double_loop: self
                .double_loop
                .as_ref()
                .map(|dl| [0, 1].map(|k| dl[k].memory())),
            sensors: self.sensors.memory(),
            v_cmd: self.v_cmd,
            primed: self.primed,
        }
    }

    fn restore(v: &Values, memory: BalanceMemory) -> ModelResult<Self> {
        let mut law = BalanceLaw::from_values(v)?;
        match (&mut law.double_loop, memory.double_loop) {
            (Some(dl), Some(m)) => {
                for (c, m) in dl.iter_mut().zip(m) {
                    c.set_memory(m);
                }
            }
            (None, None) => {}
            (designed, _) => {
                return Err(format!(
                    "the double loop's memory {} mode = {}",
                    if designed.is_some() {
                        "is missing for"
                    } else {
                        "does not fit"
                    },
                    MODE.get(v)
                ))
            }
        }
        law.estimator.set_memory(memory.estimator);
        for (c, m) in law.pd.iter_mut().zip(memory.pd) {
            c.set_memory(m);
        }
        for (c, m) in law.two_loop.iter_mut().zip(memory.two_loop) {
            c.set_memory(m);
        }
        law.sensors.set_memory(memory.sensors).map_err(err)?;
        law.v_cmd = memory.v_cmd;
        law.primed = memory.primed;
        Ok(law)
    }
}
