//! BallbotPlant3D: the fully coupled 3-D ballbot (`ballbot_model::model3d`, docs/MODEL3D.md) as an
//! FMU (Model Exchange and Co-Simulation), a drop-in for BallbotPlant: the same inputs, the same
//! outputs in name, unit and meaning (docs/INTERFACE.md), the planar parameter names where their
//! meaning carries over, and the initial state set the same way.
//!
//! The angles theta_* and their rates omega_* are not states here (the body's orientation is a
//! quaternion): they are outputs with `initial="exact"`, so a start value set before
//! initialization (`start_values={'theta_x': 0.0349}` in FMPy) is the initial angle, from which
//! initialization calculates the quaternion and body-rate states. Co-Simulation is the layer's
//! RK4 at sub-steps of at most `cs_max_step`, each followed by the quaternion's projection onto
//! |q| = 1 (docs/MODEL3D.md, "Normalization").

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::registry::TestSpec;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{Inputs, N_INPUTS};
use ballbot_model::model3d::jacobian::InputVector;
use ballbot_model::model3d::{state_from_angles, Params3d, Plant3d, State3d, N_STATES};
use fmu_export::declare_variables;
use fmu_export::{DefaultExperiment, FmuModel, Initial, ModelInfo, ModelResult, Values, Var};

const RAD: &str = "rad";
const RATE: &str = "rad/s";
const PI: f64 = std::f64::consts::PI;
const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;
macro_rules! initial_note {
    () => {
        "for tools that set only parameters; 0 keeps the output's own start value, and both \
         non-zero must agree (docs/INTERFACE.md)"
    };
}

declare_variables! {
    pub static VARIABLES;
    // Parameters with BallbotPlant's names and meanings (a planar parameter file applies as it
    // is; docs/MODEL3D.md, "Parameters", converts them to the per-wheel values).
    ALPHA = physical(Var::parameter("alpha", Params::DEFAULT.alpha, RAD, "omni-wheel zenith angle").display("deg")),
    BETA = physical(Var::parameter("beta", Params::DEFAULT.beta, RAD, "spacing of the motors, wheel 1 on the x axis, wheel i at azimuth -(i-1) beta").display("deg")),
    G = physical(Var::parameter("g", Params::DEFAULT.g, "m/s2", "gravity")),
    R_K = physical(Var::parameter("r_k", Params::DEFAULT.r_k, "m", "ball radius")),
    R_W = physical(Var::parameter("r_w", Params::DEFAULT.r_w, "m", "omni-wheel radius")),
    M_K = physical(Var::parameter("M_k", Params::DEFAULT.m_k, "kg", "ball mass")),
    M_B = physical(Var::parameter("M_b", Params::DEFAULT.m_b, "kg", "body mass")),
    J_K = physical(Var::parameter("J_k", Params::DEFAULT.j_k, "kg.m2", "ball inertia")),
    J_B = physical(Var::parameter("J_b", Params::DEFAULT.j_b, "kg.m2", "body inertia about its x and y axes at the centre of mass (J_bx, J_by when those are 0)")),
    J_W = physical(Var::parameter("J_w", Params::DEFAULT.j_w, "kg.m2", "(identified) virtual wheel inertia of a tilt plane; one wheel's inertia is J_w / (1.5 cos^2 alpha)")),
    G_X = physical(Var::parameter("G_x", Params::DEFAULT.g_x, "kg.m2", "acceleration-to-torque constant of the yz-plane, eq. 4; one wheel's is (G_x + G_y)/2 / (1.5 cos^2 alpha)")),
    G_Y = physical(Var::parameter("G_y", Params::DEFAULT.g_y, "kg.m2", "acceleration-to-torque constant of the xz-plane, eq. 4 (see G_x)")),
    B_VK = physical(Var::parameter("B_vk", Params::DEFAULT.b_vk, "N.s/m", "viscous friction ball-ground")),
    L = physical(Var::parameter("l", Params::DEFAULT.l, "m", "centre of mass height above the ball centre, along the body's z axis")),
    B_R = physical(Var::parameter("b_r", Params::DEFAULT.b_r, "N.m.s/rad", "viscous friction on the body's tilt rates (Pham)")),
    D_K = physical(Var::parameter("d_k", Params::DEFAULT.d_k, "N", "Coulomb friction ball-ground, along the ball's velocity (Pham)")),
    D_R = physical(Var::parameter("d_r", Params::DEFAULT.d_r, "N.m", "Coulomb friction on the body's tilt rates (Pham)")),
    COULOMB_SPEED = physical(Var::parameter("coulomb_speed", Params::DEFAULT.coulomb_speed, "m/s", "velocity scale of the tanh regularization of sign() in the Coulomb terms (the same number in rad/s for the body term), docs/MODEL.md")),
    // The 3-D model's own parameters.
    J_BZ = physical(Var::parameter("J_bz", ballbot_model::model3d::J_BZ_DEFAULT, "kg.m2", "body inertia about its z axis (yaw) at the centre of mass; an estimate, docs/MODEL3D.md")),
    J_BX = Var::parameter("J_bx", 0.0, "kg.m2", "body inertia about its x axis at the centre of mass; 0: J_b").min(0.0).max(1e4),
    J_BY = Var::parameter("J_by", 0.0, "kg.m2", "body inertia about its y axis at the centre of mass; 0: J_b").min(0.0).max(1e4),
    CS_MAX_STEP = Var::parameter("cs_max_step", 1e-3, "s", "Co-Simulation: longest internal RK4 sub-step (at most 1e6 sub-steps per fmi2DoStep, docs/FMI.md)").min(1e-6).max(1.0),
    // Inputs, as BallbotPlant's.
    PSI_DDOT_1 = Var::input("psi_ddot_1", "rad/s2", "omni-wheel 1 angular acceleration command (torque G_wheel psi_ddot_1 on wheel 1)"),
    PSI_DDOT_2 = Var::input("psi_ddot_2", "rad/s2", "omni-wheel 2 angular acceleration command"),
    PSI_DDOT_3 = Var::input("psi_ddot_3", "rad/s2", "omni-wheel 3 angular acceleration command"),
    TAU_1 = Var::input("tau_1", "N.m", "motor 1 torque"),
    TAU_2 = Var::input("tau_2", "N.m", "motor 2 torque"),
    TAU_3 = Var::input("tau_3", "N.m", "motor 3 torque"),
    F_X = Var::input("F_x", "N", "horizontal push force on the body's centre of mass, x direction"),
    F_Y = Var::input("F_y", "N", "horizontal push force on the body's centre of mass, y direction"),
    T_Z = Var::input("T_z", "N.m", "yaw disturbance torque on the body about the vertical"),
    // The interface's angles and rates: computed from the quaternion, with initial="exact" so
    // that their start values set the initial state.
    THETA_X = angle("theta_x", "body tilt: Tait-Bryan angle of the yz-plane (docs/MODEL3D.md)", PI, Q),
    THETA_Y = angle("theta_y", "body tilt: Tait-Bryan angle of the xz-plane (docs/MODEL3D.md)", HALF_PI, Q),
    THETA_Z = angle("theta_z", "body heading, continuous over turns (docs/MODEL3D.md)", 0.0, Q_HEADING),
    OMEGA_X = rate("omega_x", "rate of theta_x"),
    OMEGA_Y = rate("omega_y", "rate of theta_y"),
    OMEGA_Z = rate("omega_z", "body yaw rate, the rate of theta_z"),
    // States, in the order of model3d::idx, so the FMI state vector is the model's state.
    X_K = Var::state_output("x_k", "m", "ball position along x").nominal(1.0),
    Y_K = Var::state_output("y_k", "m", "ball position along y").nominal(1.0),
    QUAT_W = Var::local("quat_w", "1", "orientation quaternion state, scalar part (q_w is it normalized)").depends(TILT_AND_HEADING),
    QUAT_X = Var::local("quat_x", "1", "orientation quaternion state, x part").depends(TILT_AND_HEADING),
    QUAT_Y = Var::local("quat_y", "1", "orientation quaternion state, y part").depends(TILT_AND_HEADING),
    QUAT_Z = Var::local("quat_z", "1", "orientation quaternion state, z part").depends(TILT_AND_HEADING),
    PSI_1 = Var::output("psi_1", RAD, "omni-wheel 1 angle (encoder), from 0 at the initial state").display("deg").depends(&[]),
    PSI_2 = Var::output("psi_2", RAD, "omni-wheel 2 angle (encoder)").display("deg").depends(&[]),
    PSI_3 = Var::output("psi_3", RAD, "omni-wheel 3 angle (encoder)").display("deg").depends(&[]),
    HEADING = Var::local("heading", RAD, "theta_z integrated from its rate: picks theta_z's branch (docs/MODEL3D.md, State)").depends(&[THETA_Z]),
    V_X = Var::state_output("v_x", "m/s", "ball velocity along x").nominal(1.0),
    V_Y = Var::state_output("v_y", "m/s", "ball velocity along y").nominal(1.0),
    W_X = body_rate("w_x", "body angular velocity about the body's own x axis"),
    W_Y = body_rate("w_y", "body angular velocity about the body's own y axis"),
    W_Z = body_rate("w_z", "body angular velocity about the body's own z axis"),
    // Outputs that are functions of the state.
    PSI_DOT_1 = Var::output("psi_dot_1", RATE, "omni-wheel 1 speed relative to the body").depends(Q_SPEEDS),
    PSI_DOT_2 = Var::output("psi_dot_2", RATE, "omni-wheel 2 speed relative to the body").depends(Q_SPEEDS),
    PSI_DOT_3 = Var::output("psi_dot_3", RATE, "omni-wheel 3 speed relative to the body").depends(Q_SPEEDS),
    ENERGY = Var::output("energy", "J", "total mechanical energy (kinetic + potential, the body's potential counted once), a diagnostic").depends(Q_SPEEDS),
    Q_W = Var::output("q_w", "1", "unit quaternion of the body's orientation (body to inertial axes, scalar first), scalar part").depends(Q),
    Q_X = Var::output("q_x", "1", "unit quaternion of the body's orientation, x part").depends(Q),
    Q_Y = Var::output("q_y", "1", "unit quaternion of the body's orientation, y part").depends(Q),
    Q_Z = Var::output("q_z", "1", "unit quaternion of the body's orientation, z part").depends(Q),
    // Derivatives of the states (Model Exchange).
    DER_X_K = Var::derivative("der(x_k)", X_K, "m/s", "d x_k / dt").depends(&[V_X]),
    DER_Y_K = Var::derivative("der(y_k)", Y_K, "m/s", "d y_k / dt").depends(&[V_Y]),
    DER_QUAT_W = Var::derivative("der(quat_w)", QUAT_W, "1/s", "d quat_w / dt").depends(Q_RATES),
    DER_QUAT_X = Var::derivative("der(quat_x)", QUAT_X, "1/s", "d quat_x / dt").depends(Q_RATES),
    DER_QUAT_Y = Var::derivative("der(quat_y)", QUAT_Y, "1/s", "d quat_y / dt").depends(Q_RATES),
    DER_QUAT_Z = Var::derivative("der(quat_z)", QUAT_Z, "1/s", "d quat_z / dt").depends(Q_RATES),
    DER_PSI_1 = Var::derivative("der(psi_1)", PSI_1, RATE, "d psi_1 / dt").depends(Q_SPEEDS),
    DER_PSI_2 = Var::derivative("der(psi_2)", PSI_2, RATE, "d psi_2 / dt").depends(Q_SPEEDS),
    DER_PSI_3 = Var::derivative("der(psi_3)", PSI_3, RATE, "d psi_3 / dt").depends(Q_SPEEDS),
    DER_HEADING = Var::derivative("der(heading)", HEADING, RATE, "d heading / dt").depends(Q_RATES),
    DER_V_X = Var::derivative("der(v_x)", V_X, "m/s2", "d v_x / dt").depends(DYNAMICS),
    DER_V_Y = Var::derivative("der(v_y)", V_Y, "m/s2", "d v_y / dt").depends(DYNAMICS),
    DER_W_X = Var::derivative("der(w_x)", W_X, "rad/s2", "d w_x / dt").depends(DYNAMICS),
    DER_W_Y = Var::derivative("der(w_y)", W_Y, "rad/s2", "d w_y / dt").depends(DYNAMICS),
    DER_W_Z = Var::derivative("der(w_z)", W_Z, "rad/s2", "d w_z / dt").depends(DYNAMICS),
    // Initial state as parameters, as BallbotPlant has them, in the planar state order.
    THETA_X_0 = initial("theta_x_0", RAD, concat!("initial theta_x, ", initial_note!())).display("deg").min(-PI).max(PI),
    OMEGA_X_0 = initial("omega_x_0", RATE, concat!("initial omega_x, ", initial_note!())),
    Y_K_0 = initial("y_k_0", "m", concat!("initial y_k, ", initial_note!())),
    V_Y_0 = initial("v_y_0", "m/s", concat!("initial v_y, ", initial_note!())),
    THETA_Y_0 = initial("theta_y_0", RAD, concat!("initial theta_y, ", initial_note!())).display("deg").min(-HALF_PI).max(HALF_PI),
    OMEGA_Y_0 = initial("omega_y_0", RATE, concat!("initial omega_y, ", initial_note!())),
    X_K_0 = initial("x_k_0", "m", concat!("initial x_k, ", initial_note!())),
    V_X_0 = initial("v_x_0", "m/s", concat!("initial v_x, ", initial_note!())),
    THETA_Z_0 = initial("theta_z_0", RAD, concat!("initial theta_z, ", initial_note!())).display("deg"),
    OMEGA_Z_0 = initial("omega_z_0", RATE, concat!("initial omega_z, ", initial_note!()));
    // The parameters with `Params`' (serde) names: the group reads a planar `Params` by them.
    PLANAR = ALPHA..=COULOMB_SPEED,
    INPUTS = PSI_DDOT_1..=T_Z,
    ANGLES = THETA_X..=THETA_Z,
    RATES = OMEGA_X..=OMEGA_Z,
    // In model3d::idx order, as are the derivatives.
    STATES = X_K..=W_Z,
    DERIVATIVES = DER_X_K..=DER_W_Z,
    PSI_DOT = PSI_DOT_1..=PSI_DOT_3,
    QUATERNION = Q_W..=Q_Z,
    // In the planar state order (model::state::idx), as `OWN_INITIAL`.
    INITIAL = THETA_X_0..=OMEGA_Z_0,
}

/// A planar-model parameter with the range [`Params::range`] gives it (the 3-D model's shared
/// names and body inertias have the same ranges, `Params3d::range`).
const fn physical(v: Var) -> Var {
    let r = Params3d::range(v.name);
    v.min(r.min).max(r.max)
}

/// A parameter for the initial value of an angle, rate, position or velocity.
const fn initial(name: &'static str, unit: &'static str, description: &'static str) -> Var {
    Var::parameter(name, 0.0, unit, description)
}

/// An interface angle: an output computed from `on`, its start value (within +-`limit` when
/// `limit` is not 0: the angles' range, so that an initial value reads back as given) the
/// initial angle.
const fn angle(
    name: &'static str,
    description: &'static str,
    limit: f64,
    on: &'static [usize],
) -> Var {
    let v = Var::output(name, RAD, description)
        .initial(Initial::Exact)
        .display("deg")
        .nominal(0.1)
        .depends(on);
    if limit > 0.0 {
        v.min(-limit).max(limit)
    } else {
        v.nominal(1.0)
    }
}

/// An interface angle rate: an output of the quaternion and the body rates, its start value the
/// initial rate.
const fn rate(name: &'static str, description: &'static str) -> Var {
    Var::output(name, RATE, description)
        .initial(Initial::Exact)
        .nominal(1.0)
        .depends(Q_RATES)
}

/// A body rate state, calculated at initialization from the angles and their rates.
const fn body_rate(name: &'static str, description: &'static str) -> Var {
    Var::output(name, RATE, description)
        .nominal(1.0)
        .depends(ANGLES_AND_RATES)
}

/// The quaternion states.
const Q: &[usize] = &[QUAT_W, QUAT_X, QUAT_Y, QUAT_Z];
const Q_HEADING: &[usize] = &[QUAT_W, QUAT_X, QUAT_Y, QUAT_Z, HEADING];
const Q_RATES: &[usize] = &[QUAT_W, QUAT_X, QUAT_Y, QUAT_Z, W_X, W_Y, W_Z];
const Q_SPEEDS: &[usize] = &[QUAT_W, QUAT_X, QUAT_Y, QUAT_Z, V_X, V_Y, W_X, W_Y, W_Z];
/// The accelerations: the orientation, the five speeds and every input.
const DYNAMICS: &[usize] = &[
    QUAT_W, QUAT_X, QUAT_Y, QUAT_Z, V_X, V_Y, W_X, W_Y, W_Z, PSI_DDOT_1, PSI_DDOT_2, PSI_DDOT_3,
    TAU_1, TAU_2, TAU_3, F_X, F_Y, T_Z,
];
/// What the orientation is calculated from at initialization.
const TILT_AND_HEADING: &[usize] = &[THETA_X, THETA_Y, THETA_Z];
/// What the body rates are calculated from at initialization.
const ANGLES_AND_RATES: &[usize] = &[THETA_X, THETA_Y, THETA_Z, OMEGA_X, OMEGA_Y, OMEGA_Z];
/// The initial state's own start values in the planar state order of [`INITIAL`].
const OWN_INITIAL: [usize; 10] = [
    THETA_X, OMEGA_X, Y_K, V_Y, THETA_Y, OMEGA_Y, X_K, V_X, THETA_Z, OMEGA_Z,
];

/// The 3-D parameter set from the FMI values: the planar names converted with
/// [`Params3d::from_planar`] (the planar model's G_z and Q_z have no counterpart here), then the
/// 3-D model's own J_bz, J_bx, J_by.
pub fn params_from_values(v: &Values) -> ModelResult<Params3d> {
    let planar: Params = PLANAR.read(VARIABLES, v)?;
    let mut p = Params3d::from_planar(&planar);
    p.j_bz = v[J_BZ];
    if v[J_BX] != 0.0 {
        p.j_bx = v[J_BX];
    }
    if v[J_BY] != 0.0 {
        p.j_by = v[J_BY];
    }
    Ok(p)
}

/// The interface's initial quantities, in the planar state order: per quantity its own start
/// value or its `_0` parameter, whichever is not 0 (either when they are equal); both non-zero
/// and different is an error naming both.
fn initial_quantities(v: &Values) -> ModelResult<[f64; 10]> {
    let param = INITIAL.get(v);
    let mut q = [0.0; 10];
    for i in 0..10 {
        let (own, param) = (v[OWN_INITIAL[i]], param[i]);
        q[i] = if param == 0.0 || own == param {
            own
        } else if own == 0.0 {
            param
        } else {
            return Err(format!(
                "{} = {own} and {} = {param} both set the initial state: set one of them (or both equal)",
                VARIABLES[OWN_INITIAL[i]].name,
                VARIABLES[INITIAL.vr(i)].name
            ));
        };
    }
    Ok(q)
}

fn state_from_values(v: &Values) -> State3d {
    State3d::from(STATES.get(v))
}

fn inputs_from_values(v: &Values) -> Inputs {
    Inputs::from_vector(&SVector::<f64, N_INPUTS>::from(INPUTS.get(v)))
}

/// What of the plant instance evolves, the part an FMU state carries: the initial state the
/// encoders count from, with the angles and rates it was made from. The parameters and the
/// equations are rebuilt from the parameter values on restore.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant3dMemory {
    x0: State3d,
    /// [theta_x, theta_y, theta_z, omega_x, omega_y, omega_z] as given at initialization. While
    /// the state is still `x0` these are the outputs, so that an angle set before initialization
    /// reads back exactly as set (FMI: an `initial="exact"` variable is its start value right
    /// after initialization), not as the quaternion's angle, which may differ in the last bit.
    start: [f64; 6],
}

/// Internal state of the plant instance: the parameters fixed at initialization, the initial
/// state with the angles and rates it was made from, and the equations for the parameters.
#[derive(Clone, Debug)]
pub struct BallbotPlant3D {
    params: Params3d,
    memory: Plant3dMemory,
    /// The equations for `params`, built once (and again after a restore).
    equations: Option<Plant3d>,
}

impl BallbotPlant3D {
    fn equations(&mut self) -> &Plant3d {
        let params = &self.params;
        self.equations.get_or_insert_with(|| Plant3d::new(params))
    }

    /// Writes the outputs that are not states for the state in `v`.
    fn write_outputs(&mut self, v: &mut Values) {
        let x = state_from_values(v);
        let o = self.equations().output_vector(&x);
        if x == self.memory.x0 {
            ANGLES.set(
                v,
                [
                    self.memory.start[0],
                    self.memory.start[1],
                    self.memory.start[2],
                ],
            );
            RATES.set(
                v,
                [
                    self.memory.start[3],
                    self.memory.start[4],
                    self.memory.start[5],
                ],
            );
        } else {
            ANGLES.set(v, [o[0], o[1], o[2]]);
            RATES.set(v, [o[3], o[4], o[5]]);
        }
        PSI_DOT.set(v, [o[6], o[7], o[8]]);
        v[ENERGY] = o[9];
        QUATERNION.set(v, [o[10], o[11], o[12], o[13]]);
    }

    /// The parameters in `v`, checked.
    fn checked_params(v: &Values) -> ModelResult<Params3d> {
        let params = params_from_values(v)?;
        params.validate().map_err(|e| e.to_string())?;
        if !(v[CS_MAX_STEP] > 0.0 && v[CS_MAX_STEP].is_finite()) {
            return Err(format!(
                "parameter cs_max_step = {}: must be positive and finite",
                v[CS_MAX_STEP]
            ));
        }
        Ok(params)
    }
}

/// Where an output of [`Plant3d::output_vector`] (and its directional derivative) sits, by value
/// reference.
fn output_index(vr: usize) -> Option<usize> {
    ANGLES
        .position(vr)
        .or_else(|| RATES.position(vr).map(|i| 3 + i))
        .or_else(|| PSI_DOT.position(vr).map(|i| 6 + i))
        .or_else(|| (vr == ENERGY).then_some(9))
        .or_else(|| QUATERNION.position(vr).map(|i| 10 + i))
}

impl FmuModel for BallbotPlant3D {
    const INFO: ModelInfo = ModelInfo {
        name: "BallbotPlant3D",
        description: "Fully coupled 3-D ballbot: a rigid body on a ball that rolls without slipping, three omni-wheels, \
                      quaternion orientation, Kane's equations (docs/MODEL3D.md); the inputs and outputs of BallbotPlant",
        version: env!("CARGO_PKG_VERSION"),
        model_exchange: true,
        co_simulation: true,
        event_indicators: 0,
        directional_derivatives: true,
        variable_step: true,
        default_experiment: DefaultExperiment {
            start: 0.0,
            stop: 10.0,
            tolerance: 1e-6,
            step: 1e-3,
        },
        variables: VARIABLES,
    };

    /// Co-Simulation is the layer's RK4 at sub-steps of at most cs_max_step, each projected.
    const CS_MAX_STEP: Option<usize> = Some(CS_MAX_STEP);

    type Evolving = Plant3dMemory;

    fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
        let params = Self::checked_params(v)?;
        let q = initial_quantities(v)?;
        // theta_x_0 and theta_y_0 are range-checked by their declaration; a start value of the
        // angle itself is too, so the merged values are inside the angles' range.
        let (theta, omega) = ([q[0], q[4], q[8]], [q[1], q[5], q[9]]);
        let x0 = state_from_angles(theta, omega, [q[6], q[2]], [q[7], q[3]]);
        STATES.set(v, x0.into());
        let mut model = BallbotPlant3D {
            params,
            memory: Plant3dMemory {
                x0,
                start: [theta[0], theta[1], theta[2], omega[0], omega[1], omega[2]],
            },
            equations: None,
        };
        model.evaluate(v, t);
        Ok(model)
    }

    fn evolving(&self) -> Plant3dMemory {
        self.memory.clone()
    }

    fn restore(v: &Values, _time: f64, memory: Plant3dMemory) -> ModelResult<Self> {
        let n = Plant3d::quaternion_norm(&state_from_values(v));
        if !(0.5..=2.0).contains(&n) {
            return Err(format!(
                "its quaternion state has norm {n}, not near 1 (docs/MODEL3D.md, Normalization)"
            ));
        }
        Ok(BallbotPlant3D {
            params: Self::checked_params(v)?,
            memory,
            equations: None,
        })
    }

    fn evaluate(&mut self, v: &mut Values, t: f64) {
        self.derivatives(v, t);
        self.write_outputs(v);
    }

    fn outputs(&mut self, v: &mut Values, _t: f64) {
        self.write_outputs(v);
    }

    fn derivatives(&mut self, v: &mut Values, _t: f64) {
        let (x, u) = (state_from_values(v), inputs_from_values(v));
        DERIVATIVES.set(v, self.equations().derivatives(&x, &u).into());
    }

    /// The quaternion back onto |q| = 1 after each Co-Simulation sub-step (`Plant3d::step`).
    fn after_sub_step(&mut self, v: &mut Values) {
        let mut x = state_from_values(v);
        Plant3d::normalize(&mut x);
        STATES.set(v, x.into());
    }

    fn directional_derivative(
        &mut self,
        v: &Values,
        unknowns: &[usize],
        knowns: &[usize],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> ModelResult {
        let (x, u) = (state_from_values(v), inputs_from_values(v));
        let (mut dx, mut du) = (State3d::zeros(), InputVector::zeros());
        for (&k, &dk) in knowns.iter().zip(dv_known) {
            if let Some(i) = STATES.position(k) {
                dx[i] += dk;
            } else if let Some(i) = INPUTS.position(k) {
                du[i] += dk;
            } else {
                return Err(format!(
                    "{} is not a state or input of BallbotPlant3D",
                    VARIABLES[k].name
                ));
            }
        }
        let plant = *self.equations();
        // Each of the two dual-number evaluations only if an unknown needs it.
        let mut derivative: Option<State3d> = None;
        let mut output: Option<SVector<f64, { ballbot_model::model3d::N_OUTPUTS }>> = None;
        for (&un, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            *out = if let Some(i) = STATES.position(un) {
                dx[i]
            } else if let Some(i) = INPUTS.position(un) {
                du[i]
            } else if let Some(i) = DERIVATIVES.position(un) {
                derivative.get_or_insert_with(|| plant.directional_derivative(&x, &u, &dx, &du).1)
                    [i]
            } else if let Some(i) = output_index(un) {
                output.get_or_insert_with(|| plant.output_directional_derivative(&x, &dx).1)[i]
            } else {
                return Err(format!(
                    "no directional derivative for {}",
                    VARIABLES[un].name
                ));
            };
        }
        Ok(())
    }
}

// The state vector of the declaration is the model's.
const _: () = assert!(W_Z - X_K + 1 == N_STATES && DER_W_Z - DER_X_K + 1 == N_STATES);

/// The experiment fmu-build writes the Rust reference of and the validation tests run on this
/// FMU (docs/FMI.md, "Adding an FMU"): BallbotPlant's inputs, and the ball rolling while the body
/// turns, a coupled motion.
pub const TEST: TestSpec = TestSpec {
    inputs: crate::plant::TEST.inputs,
    start_values: &[
        ("theta_x", 0.01),
        ("theta_y", -0.02),
        ("theta_z", 0.2),
        ("omega_z", 1.0),
        ("v_x", 0.1),
    ],
    stop_time: 1.0,
    ..TestSpec::default_for(&<BallbotPlant3D as FmuModel>::INFO)
};
