//! BallbotPlant: the 10-state planar ballbot of eq. 2-7 as an FMU (Model Exchange and Co-Simulation).
//!
//! Only the variable declaration and the glue from FMI values to `model::*` live here; the equations
//! are in `model::dynamics`. Co-Simulation is the layer's (fmu-export's model/continuous.rs): classic RK4 of
//! these equations at sub-steps no longer than `cs_max_step` (default 1 ms) with the inputs held
//! over the communication step.

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::registry::{TestSignal, TestSpec};
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::jacobian::jacobians;
use ballbot_model::model::kinematics::wheel_jacobian_inv;
use ballbot_model::model::params::Params;
use ballbot_model::model::state::{idx, Inputs, StateVector, N_INPUTS, N_STATES};
use fmu_export::declare_variables;
use fmu_export::{DefaultExperiment, FmuModel, ModelInfo, ModelResult, Values, Var};

const RAD: &str = "rad";
const RATE: &str = "rad/s";
macro_rules! initial_note {
    () => {
        "for tools that set only parameters; 0 keeps the state's own start value, and both \
         non-zero must agree (docs/INTERFACE.md)"
    };
}

declare_variables! {
    pub static VARIABLES;
    // Parameters (Tables 3 and 4, Pham's friction terms), names fixed by the interface contract.
    ALPHA = physical(Var::parameter("alpha", Params::DEFAULT.alpha, RAD, "omni-wheel zenith angle").display("deg")),
    BETA = physical(Var::parameter("beta", Params::DEFAULT.beta, RAD, "spacing of the motors, wheel 1 on the x axis").display("deg")),
    G = physical(Var::parameter("g", Params::DEFAULT.g, "m/s2", "gravity")),
    R_K = physical(Var::parameter("r_k", Params::DEFAULT.r_k, "m", "ball radius")),
    R_W = physical(Var::parameter("r_w", Params::DEFAULT.r_w, "m", "omni-wheel radius")),
    M_K = physical(Var::parameter("M_k", Params::DEFAULT.m_k, "kg", "ball mass")),
    M_B = physical(Var::parameter("M_b", Params::DEFAULT.m_b, "kg", "body mass")),
    J_K = physical(Var::parameter("J_k", Params::DEFAULT.j_k, "kg.m2", "ball inertia")),
    J_B = physical(Var::parameter("J_b", Params::DEFAULT.j_b, "kg.m2", "body inertia about x and y")),
    J_W = physical(Var::parameter("J_w", Params::DEFAULT.j_w, "kg.m2", "(identified) virtual wheel inertia")),
    G_X = physical(Var::parameter("G_x", Params::DEFAULT.g_x, "kg.m2", "acceleration-to-torque constant of the yz-plane, eq. 4")),
    G_Y = physical(Var::parameter("G_y", Params::DEFAULT.g_y, "kg.m2", "acceleration-to-torque constant of the xz-plane, eq. 4")),
    G_Z = physical(Var::parameter("G_z", Params::DEFAULT.g_z, "kg.m2", "acceleration-to-torque constant of the xy-plane")),
    Q_Z = physical(Var::parameter("Q_z", Params::DEFAULT.q_z, "1/(kg.m2)", "xy-plane input factor of eq. 3 (Q_z*G_z = 2.122 as in the paper's state-space matrix)")),
    B_VK = physical(Var::parameter("B_vk", Params::DEFAULT.b_vk, "N.s/m", "viscous friction ball-ground")),
    L = physical(Var::parameter("l", Params::DEFAULT.l, "m", "centre of mass height above the ball centre")),
    B_R = physical(Var::parameter("b_r", Params::DEFAULT.b_r, "N.m.s/rad", "viscous friction ball-body (Pham)")),
    D_K = physical(Var::parameter("d_k", Params::DEFAULT.d_k, "N", "Coulomb friction ball-ground (Pham)")),
    D_R = physical(Var::parameter("d_r", Params::DEFAULT.d_r, "N.m", "Coulomb friction ball-body (Pham)")),
    COULOMB_SPEED = physical(Var::parameter("coulomb_speed", Params::DEFAULT.coulomb_speed, "m/s", "velocity scale of the tanh regularization of sign() in the Coulomb terms (the same number in rad/s for the ball-body term), docs/MODEL.md")),
    CS_MAX_STEP = Var::parameter("cs_max_step", 1e-3, "s", "Co-Simulation: longest internal RK4 sub-step (at most 1e6 sub-steps per fmi2DoStep, docs/FMI.md)").min(1e-6).max(1.0),
    // Inputs.
    PSI_DDOT_1 = Var::input("psi_ddot_1", "rad/s2", "omni-wheel 1 angular acceleration command"),
    PSI_DDOT_2 = Var::input("psi_ddot_2", "rad/s2", "omni-wheel 2 angular acceleration command"),
    PSI_DDOT_3 = Var::input("psi_ddot_3", "rad/s2", "omni-wheel 3 angular acceleration command"),
    TAU_1 = Var::input("tau_1", "N.m", "motor 1 torque"),
    TAU_2 = Var::input("tau_2", "N.m", "motor 2 torque"),
    TAU_3 = Var::input("tau_3", "N.m", "motor 3 torque"),
    F_X = Var::input("F_x", "N", "horizontal push force on the body's centre of mass, x direction"),
    F_Y = Var::input("F_y", "N", "horizontal push force on the body's centre of mass, y direction"),
    T_Z = Var::input("T_z", "N.m", "yaw disturbance torque"),
    // States, in the order of model::state::idx, so the FMI state vector is the model's state.
    THETA_X = Var::state_output("theta_x", RAD, "body tilt about the x axis (yz-plane)").display("deg").nominal(0.1),
    OMEGA_X = Var::state_output("omega_x", RATE, "body rate about the x axis").nominal(1.0),
    Y_K = Var::state_output("y_k", "m", "ball position along y").nominal(1.0),
    V_Y = Var::state_output("v_y", "m/s", "ball velocity along y").nominal(1.0),
    THETA_Y = Var::state_output("theta_y", RAD, "body tilt about the y axis (xz-plane)").display("deg").nominal(0.1),
    OMEGA_Y = Var::state_output("omega_y", RATE, "body rate about the y axis").nominal(1.0),
    X_K = Var::state_output("x_k", "m", "ball position along x").nominal(1.0),
    V_X = Var::state_output("v_x", "m/s", "ball velocity along x").nominal(1.0),
    THETA_Z = Var::state_output("theta_z", RAD, "body heading (xy-plane)").display("deg").nominal(1.0),
    OMEGA_Z = Var::state_output("omega_z", RATE, "body yaw rate").nominal(1.0),
    // Encoders: functions of the states (wheel angles integrate from 0 at the initial state).
    PSI_1 = Var::output("psi_1", RAD, "omni-wheel 1 angle (encoder)").display("deg").depends(&[THETA_X, Y_K, THETA_Y, X_K, THETA_Z]),
    PSI_2 = Var::output("psi_2", RAD, "omni-wheel 2 angle (encoder)").display("deg").depends(&[THETA_X, Y_K, THETA_Y, X_K, THETA_Z]),
    PSI_3 = Var::output("psi_3", RAD, "omni-wheel 3 angle (encoder)").display("deg").depends(&[THETA_X, Y_K, THETA_Y, X_K, THETA_Z]),
    PSI_DOT_1 = Var::output("psi_dot_1", RATE, "omni-wheel 1 speed").depends(&[OMEGA_X, V_Y, OMEGA_Y, V_X, OMEGA_Z]),
    PSI_DOT_2 = Var::output("psi_dot_2", RATE, "omni-wheel 2 speed").depends(&[OMEGA_X, V_Y, OMEGA_Y, V_X, OMEGA_Z]),
    PSI_DOT_3 = Var::output("psi_dot_3", RATE, "omni-wheel 3 speed").depends(&[OMEGA_X, V_Y, OMEGA_Y, V_X, OMEGA_Z]),
    ENERGY = Var::output("energy", "J", "total mechanical energy (kinetic + potential), a diagnostic").depends(&[THETA_X, OMEGA_X, V_Y, THETA_Y, OMEGA_Y, V_X, OMEGA_Z]),
    // Derivatives of the states (Model Exchange).
    DER_THETA_X = Var::derivative("der(theta_x)", THETA_X, RATE, "d theta_x / dt").depends(&[OMEGA_X]),
    DER_OMEGA_X = Var::derivative("der(omega_x)", OMEGA_X, "rad/s2", "d omega_x / dt").depends(YZ_PLANE),
    DER_Y_K = Var::derivative("der(y_k)", Y_K, "m/s", "d y_k / dt").depends(&[V_Y]),
    DER_V_Y = Var::derivative("der(v_y)", V_Y, "m/s2", "d v_y / dt").depends(YZ_PLANE),
    DER_THETA_Y = Var::derivative("der(theta_y)", THETA_Y, RATE, "d theta_y / dt").depends(&[OMEGA_Y]),
    DER_OMEGA_Y = Var::derivative("der(omega_y)", OMEGA_Y, "rad/s2", "d omega_y / dt").depends(XZ_PLANE),
    DER_X_K = Var::derivative("der(x_k)", X_K, "m/s", "d x_k / dt").depends(&[V_X]),
    DER_V_X = Var::derivative("der(v_x)", V_X, "m/s2", "d v_x / dt").depends(XZ_PLANE),
    DER_THETA_Z = Var::derivative("der(theta_z)", THETA_Z, RATE, "d theta_z / dt").depends(&[OMEGA_Z]),
    DER_OMEGA_Z = Var::derivative("der(omega_z)", OMEGA_Z, "rad/s2", "d omega_z / dt").depends(HEADING),
    // Initial state as parameters, for tools that set only parameters and inputs (SSP parameter
    // bindings, libcosim). Declared last so the value references above stay as they were.
    THETA_X_0 = initial("theta_x_0", RAD, concat!("initial theta_x, ", initial_note!())).display("deg"),
    OMEGA_X_0 = initial("omega_x_0", RATE, concat!("initial omega_x, ", initial_note!())),
    Y_K_0 = initial("y_k_0", "m", concat!("initial y_k, ", initial_note!())),
    V_Y_0 = initial("v_y_0", "m/s", concat!("initial v_y, ", initial_note!())),
    THETA_Y_0 = initial("theta_y_0", RAD, concat!("initial theta_y, ", initial_note!())).display("deg"),
    OMEGA_Y_0 = initial("omega_y_0", RATE, concat!("initial omega_y, ", initial_note!())),
    X_K_0 = initial("x_k_0", "m", concat!("initial x_k, ", initial_note!())),
    V_X_0 = initial("v_x_0", "m/s", concat!("initial v_x, ", initial_note!())),
    THETA_Z_0 = initial("theta_z_0", RAD, concat!("initial theta_z, ", initial_note!())).display("deg"),
    OMEGA_Z_0 = initial("omega_z_0", RATE, concat!("initial omega_z, ", initial_note!()));
    // The parameters carry `Params`' (serde) names: the group reads a `Params` by them.
    PHYSICAL = ALPHA..=COULOMB_SPEED,
    // In input-vector order.
    INPUTS = PSI_DDOT_1..=T_Z,
    // In model state order (model::state::idx), as are the derivatives and initial values.
    STATES = THETA_X..=OMEGA_Z,
    DERIVATIVES = DER_THETA_X..=DER_OMEGA_Z,
    INITIAL = THETA_X_0..=OMEGA_Z_0,
    PSI = PSI_1..=PSI_3,
    PSI_DOT = PSI_DOT_1..=PSI_DOT_3,
}

/// A model parameter with the range [`Params::range`] gives it.
const fn physical(v: Var) -> Var {
    let r = Params::range(v.name);
    v.min(r.min).max(r.max)
}

/// A parameter for the initial value of a state (see `initial_state`).
const fn initial(name: &'static str, unit: &'static str, description: &'static str) -> Var {
    Var::parameter(name, 0.0, unit, description)
}

/// Inputs of the yz-plane's accelerations: its states, every wheel command and the push force.
const YZ_PLANE: &[usize] = &[
    THETA_X, OMEGA_X, V_Y, PSI_DDOT_1, PSI_DDOT_2, PSI_DDOT_3, TAU_1, TAU_2, TAU_3, F_Y,
];
/// Inputs of the xz-plane's accelerations.
const XZ_PLANE: &[usize] = &[
    THETA_Y, OMEGA_Y, V_X, PSI_DDOT_1, PSI_DDOT_2, PSI_DDOT_3, TAU_1, TAU_2, TAU_3, F_X,
];
/// Inputs of the yaw acceleration.
const HEADING: &[usize] = &[PSI_DDOT_1, PSI_DDOT_2, PSI_DDOT_3, TAU_1, TAU_2, TAU_3, T_Z];

/// Reads the parameter set from the FMI values: the plant's parameters carry the names of
/// `Params`' fields, so no list of fields is kept here (an unknown name is an error naming it).
pub fn params_from_values(v: &Values) -> ModelResult<Params> {
    PHYSICAL.read(VARIABLES, v)
}

/// The plant FMU's start values for a parameter set (the inverse of [`params_from_values`]).
/// These are also the keys of a parameter file (`Params::save`), so a file's entries can be passed
/// to any FMI tool as the plant's start values.
pub fn start_values(p: &Params) -> [(&'static str, f64); 20] {
    // Params uses the interface's names, which are the names declared above (tested).
    p.fields()
}

/// The initial state: per state its own start value or its `_0` parameter, whichever is not 0
/// (either when they are equal); both non-zero and different is an error naming both.
fn initial_state(v: &Values) -> ModelResult<StateVector> {
    let (own, param) = (STATES.get(v), INITIAL.get(v));
    let mut x = StateVector::zeros();
    for i in 0..N_STATES {
        let (own, param) = (own[i], param[i]);
        x[i] = if param == 0.0 || own == param {
            own
        } else if own == 0.0 {
            param
        } else {
            return Err(format!(
                "{} = {own} and {} = {param} both set the initial state: set one of them (or both equal)",
                VARIABLES[STATES.vr(i)].name,
                VARIABLES[INITIAL.vr(i)].name
            ));
        };
    }
    Ok(x)
}

fn state_from_values(v: &Values) -> StateVector {
    StateVector::from(STATES.get(v))
}

fn inputs_from_values(v: &Values) -> Inputs {
    Inputs::from_vector(&SVector::<f64, N_INPUTS>::from(INPUTS.get(v)))
}

/// Internal state of the plant instance: the parameters fixed at initialization and the initial
/// state from which the encoder angles count.
#[derive(Clone, Debug)]
pub struct BallbotPlant {
    params: Params,
    x0: StateVector,
    /// The equations for `params` (J, J^-T and the mass-matrix terms), built once rather than per
    /// right-hand side.
    equations: Option<Plant>,
}

/// What of the plant an FMU state carries: the initial state the encoder angles count from,
/// fixed at initialization. The parameters and the equations come from the parameter values
/// again when a state is restored.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlantMemory {
    x0: StateVector,
}

impl BallbotPlant {
    fn equations(&mut self) -> &Plant {
        let params = &self.params;
        self.equations.get_or_insert_with(|| Plant::new(params))
    }

    /// Writes the outputs (encoders and energy) for the state in `v`: what an importer reads
    /// after a Co-Simulation step. The derivatives are left to [`FmuModel::derivatives`].
    fn write_outputs(&mut self, v: &mut Values) {
        let x = state_from_values(v);
        let x0 = self.x0;
        let plant = self.equations();
        let (psi, psi_dot, energy) = (
            plant.wheel_angles(&x, &x0),
            plant.wheel_speeds(&x),
            plant.energy(&x),
        );
        PSI.set(v, psi.into());
        PSI_DOT.set(v, psi_dot.into());
        v[ENERGY] = energy;
    }

    /// Linear functional of [x; u] (19 entries) that a value reference represents, if it is one the
    /// directional derivative supports: a state, an input, a derivative, an encoder output or the
    /// energy (linearized at the current point).
    fn row(
        &self,
        v: &Values,
        vr: usize,
        a: &nalgebra::SMatrix<f64, 10, 10>,
        b: &nalgebra::SMatrix<f64, 10, 9>,
    ) -> Option<SVector<f64, 19>> {
        let mut row = SVector::<f64, 19>::zeros();
        let encoder = PSI
            .position(vr)
            .map(|w| (w, false))
            .or_else(|| PSI_DOT.position(vr).map(|w| (w, true)));
        if let Some(i) = STATES.position(vr) {
            row[i] = 1.0;
        } else if let Some(i) = INPUTS.position(vr) {
            row[N_STATES + i] = 1.0;
        } else if let Some(i) = DERIVATIVES.position(vr) {
            for j in 0..N_STATES {
                row[j] = a[(i, j)];
            }
            for j in 0..N_INPUTS {
                row[N_STATES + j] = b[(i, j)];
            }
        } else if let Some((wheel, rates)) = encoder {
            // Encoder angles and speeds are linear in the states: psi_r = J^-1 psi_v with
            // psi_v = [(y - r_k th_x)/r_w, (x - r_k th_y)/r_w, r_k/r_w th_z] (and likewise for rates).
            let p = &self.params;
            let jinv = wheel_jacobian_inv(p.alpha, p.beta);
            let (th_x, pos_y, th_y, pos_x, th_z) = if rates {
                (idx::OMEGA_X, idx::V_Y, idx::OMEGA_Y, idx::V_X, idx::OMEGA_Z)
            } else {
                (idx::THETA_X, idx::Y_K, idx::THETA_Y, idx::X_K, idx::THETA_Z)
            };
            let k: Vector3<f64> = jinv.row(wheel).transpose();
            row[pos_y] += k[0] / p.r_w;
            row[th_x] -= k[0] * p.r_k / p.r_w;
            row[pos_x] += k[1] / p.r_w;
            row[th_y] -= k[1] * p.r_k / p.r_w;
            row[th_z] += k[2] * p.r_k / p.r_w;
        } else if vr == ENERGY {
            let x = state_from_values(v);
            let grad = Plant::new(&self.params).energy_gradient(&x);
            for j in 0..N_STATES {
                row[j] = grad[j];
            }
        } else {
            return None;
        }
        Some(row)
    }

    /// The parameters in `v`, checked.
    fn checked_params(v: &Values) -> ModelResult<Params> {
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

impl FmuModel for BallbotPlant {
    const INFO: ModelInfo = ModelInfo {
        name: "BallbotPlant",
        description: "Planar ballbot on three omni-wheels (Abdelrahim et al., IEEE Access 2025, eq. 2-7) with \
                      Pham et al.'s Coulomb friction and torque input",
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

    /// Co-Simulation is the layer's RK4 on the equations below at sub-steps of at most cs_max_step.
    const CS_MAX_STEP: Option<usize> = Some(CS_MAX_STEP);

    type Evolving = PlantMemory;

    fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
        let params = Self::checked_params(v)?;
        let x0 = initial_state(v)?;
        STATES.set(v, x0.into());
        let mut model = BallbotPlant {
            params,
            x0,
            equations: None,
        };
        model.evaluate(v, t);
        Ok(model)
    }

    fn evolving(&self) -> PlantMemory {
        PlantMemory { x0: self.x0 }
    }

    fn restore(v: &Values, _time: f64, memory: PlantMemory) -> ModelResult<Self> {
        Ok(BallbotPlant {
            params: Self::checked_params(v)?,
            x0: memory.x0,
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

    fn directional_derivative(
        &mut self,
        v: &Values,
        unknowns: &[usize],
        knowns: &[usize],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> ModelResult {
        let (x, u) = (state_from_values(v), inputs_from_values(v));
        let (a, b) = jacobians(&self.params, &x, &u);
        let mut dz = SVector::<f64, 19>::zeros();
        for (&k, &dk) in knowns.iter().zip(dv_known) {
            // Knowns are states or inputs: seed their entry of [x; u].
            let j = STATES
                .position(k)
                .or_else(|| INPUTS.position(k).map(|i| N_STATES + i))
                .ok_or_else(|| {
                    format!(
                        "{} is not a state or input of BallbotPlant",
                        VARIABLES[k].name
                    )
                })?;
            dz[j] += dk;
        }
        for (&un, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let row = self
                .row(v, un, &a, &b)
                .ok_or_else(|| format!("no directional derivative for {}", VARIABLES[un].name))?;
            *out = row.dot(&dz);
        }
        Ok(())
    }
}

/// The experiment fmu-build writes the Rust reference of and the validation tests run on this
/// FMU (docs/FMI.md, "Adding an FMU").
pub const TEST: TestSpec = TestSpec {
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
    ..TestSpec::default_for(&<BallbotPlant as FmuModel>::INFO)
};
