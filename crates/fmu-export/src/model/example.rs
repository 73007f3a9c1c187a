//! Test model of the FMI layer: a damped mass-spring oscillator driven by a force input, with a
//! sampled output (time events in Model Exchange) and a zero-crossing counter (an event
//! indicator). It exercises Real, Integer and Boolean variables, a tunable parameter, a rad
//! output with displayUnit deg, and directional derivatives.
//!
//! m x'' = u - k x - c x'   (c only if `damped`)

use crate::{check_work, declare_variables, DefaultExperiment, FmuModel, ModelInfo, ModelResult};
use crate::{Values, Var};
use serde::{Deserialize, Serialize};

const STATE_AND_INPUT: &[usize] = &[X, V, U];

declare_variables! {
    pub static VARS;
    M = Var::parameter("m", 1.0, "kg", "Mass").min(1e-9),
    K = Var::parameter("k", 4.0, "N/m", "Spring stiffness").min(0.0),
    C = Var::parameter("c", 0.4, "N.s/m", "Viscous damping coefficient (tunable)").min(0.0).tunable(),
    DAMPED: Bool = Var::bool_parameter("damped", true, "Whether the damper is connected"),
    SUBSTEPS: Int = Var::int_parameter("substeps", 10, "RK4 steps per communication step (Co-Simulation)").min(1.0).max(100000.0),
    SAMPLE_PERIOD = Var::parameter("sample_period", 0.1, "s", "Period of the sampled output x_sampled").min(1e-6),
    LEVER = Var::parameter("lever", 0.5, "m", "Length of the lever whose angle theta is reported"),
    U = Var::input("u", "N", "Force on the mass"),
    X = Var::state_output("x", "m", "Position of the mass").start(1.0).nominal(1.0),
    V = Var::state_output("v", "m/s", "Velocity of the mass"),
    DER_X = Var::derivative("der(x)", X, "m/s", "Derivative of x").depends(&[V]),
    DER_V = Var::derivative("der(v)", V, "m/s2", "Derivative of v").depends(STATE_AND_INPUT),
    A = Var::output("a", "m/s2", "Acceleration of the mass").depends(STATE_AND_INPUT),
    THETA = Var::output("theta", "rad", "Angle atan(x/lever) of the lever").display("deg").depends(&[X]),
    X_SAMPLED = Var::discrete_output("x_sampled", "m", "x sampled every sample_period (zero-order hold)").depends(&[X]),
    CROSSINGS: Int = Var::int_output("crossings", "Number of zero crossings of x so far").depends(&[X]),
}

pub const INFO: ModelInfo = ModelInfo {
    name: "Oscillator",
    description: "Damped mass-spring oscillator with a force input (test model of the FMI layer)",
    version: "1.0",
    model_exchange: true,
    co_simulation: true,
    event_indicators: 1,
    directional_derivatives: true,
    variable_step: true,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 10.0,
        tolerance: 1e-6,
        step: 0.01,
    },
    variables: VARS,
};

/// Internal discrete state: when sampling started, samples taken, the sign of x last seen. All
/// of it evolves (the model derives nothing from its parameters), so it is its own FMU state.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Oscillator {
    t0: f64,
    samples: u64,
    positive: bool,
}

fn check_parameters(v: &Values) -> ModelResult {
    for (i, rule, bad) in [
        (M, "> 0", v[M] <= 0.0),
        (SAMPLE_PERIOD, "> 0", v[SAMPLE_PERIOD] <= 0.0),
        (LEVER, "> 0", v[LEVER] <= 0.0),
        (K, ">= 0", v[K] < 0.0),
        (C, ">= 0", v[C] < 0.0),
    ] {
        if bad || v[i].is_nan() {
            return Err(format!(
                "parameter {} = {} must be {rule}",
                VARS[i].name, v[i]
            ));
        }
    }
    Ok(())
}

fn accel(v: &Values, x: f64, xd: f64) -> f64 {
    let c = if DAMPED.get(v) { v[C] } else { 0.0 };
    (v[U] - v[K] * x - c * xd) / v[M]
}

impl Oscillator {
    fn next_sample(&self, v: &Values) -> f64 {
        self.t0 + (self.samples as f64) * v[SAMPLE_PERIOD]
    }

    fn outputs(v: &mut Values) {
        let (x, xd) = (v[X], v[V]);
        let a = accel(v, x, xd);
        v[DER_X] = xd;
        v[DER_V] = a;
        v[A] = a;
        v[THETA] = (x / v[LEVER]).atan();
    }

    /// Counts a sign change of x.
    fn count_crossing(&mut self, v: &mut Values) {
        let positive = v[X] >= 0.0;
        if positive != self.positive {
            CROSSINGS.set(v, CROSSINGS.get(v).saturating_add(1));
            self.positive = positive;
        }
    }

    /// Discrete updates at time t: count a sign change of x, sample if a sample time is reached.
    fn discrete(&mut self, v: &mut Values, t: f64) -> f64 {
        self.count_crossing(v);
        let next = self.next_sample(v);
        if t >= next - 1e-9 * next.abs().max(1.0) {
            v[X_SAMPLED] = v[X];
            self.samples += 1;
        }
        self.next_sample(v)
    }

    fn rk4(v: &mut Values, h: f64) {
        let f = |x: f64, xd: f64| (xd, accel(v, x, xd));
        let (x, xd) = (v[X], v[V]);
        let k1 = f(x, xd);
        let k2 = f(x + 0.5 * h * k1.0, xd + 0.5 * h * k1.1);
        let k3 = f(x + 0.5 * h * k2.0, xd + 0.5 * h * k2.1);
        let k4 = f(x + h * k3.0, xd + h * k3.1);
        v[X] = x + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v[V] = xd + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
}

impl FmuModel for Oscillator {
    const INFO: ModelInfo = INFO;
    type Evolving = Oscillator;

    fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
        check_parameters(v)?;
        let mut model = Oscillator {
            t0: t,
            samples: 0,
            positive: v[X] >= 0.0,
        };
        CROSSINGS.set(v, 0);
        Self::outputs(v);
        model.discrete(v, t);
        Ok(model)
    }

    fn evolving(&self) -> Oscillator {
        self.clone()
    }

    fn restore(v: &Values, t: f64, e: Oscillator) -> ModelResult<Self> {
        check_parameters(v)?;
        let (period, lag) = (v[SAMPLE_PERIOD], e.next_sample(v) - t);
        if !(-1e-6 * period..=period * (1.0 + 1e-6)).contains(&lag) {
            return Err(format!(
                "next sample at {} s is not within one sample_period of t = {t}",
                e.next_sample(v)
            ));
        }
        Ok(e)
    }

    fn retune(&mut self, v: &Values) -> ModelResult {
        check_parameters(v)
    }

    fn evaluate(&mut self, v: &mut Values, _t: f64) {
        Self::outputs(v);
    }

    fn event_update(&mut self, v: &mut Values, t: f64) -> ModelResult<Option<f64>> {
        Self::outputs(v);
        Ok(Some(self.discrete(v, t)))
    }

    fn event_indicators(&self, v: &Values, z: &mut [f64]) {
        z[0] = v[X];
    }

    /// RK4 with `substeps` steps per communication step, split at sample times so that the
    /// sampled output sees x exactly at its sample instants.
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> ModelResult {
        let t_end = t + h;
        let n = f64::from(SUBSTEPS.get(v).max(1));
        // Each sample time inside the step splits one sub-step in two.
        check_work(n + (h / v[SAMPLE_PERIOD]).ceil(), || {
            (
                "RK4 sub-steps".into(),
                "take shorter communication steps or raise sample_period".into(),
            )
        })?;
        let dt_max = h / n;
        let mut tc = t;
        while tc < t_end - 1e-12 * t_end.abs().max(1.0) {
            let ts = self.next_sample(v);
            let stop = if ts > tc && ts < t_end { ts } else { t_end };
            let pieces = ((stop - tc) / dt_max).ceil().max(1.0);
            let dt = (stop - tc) / pieces;
            for _ in 0..pieces as u64 {
                Self::rk4(v, dt);
                self.count_crossing(v);
            }
            tc = stop;
            self.discrete(v, tc);
        }
        Self::outputs(v);
        Ok(())
    }

    fn directional_derivative(
        &mut self,
        v: &Values,
        unknowns: &[usize],
        knowns: &[usize],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> ModelResult {
        let c = if DAMPED.get(v) { v[C] } else { 0.0 };
        let (m, r) = (v[M], v[LEVER]);
        for (out, &u) in dv_unknown.iter_mut().zip(unknowns) {
            let mut sum = 0.0;
            for (&k, &dk) in knowns.iter().zip(dv_known) {
                let partial = match (u, k) {
                    (DER_X, V) => 1.0,
                    (DER_X, X | U) => 0.0,
                    (DER_V | A, X) => -v[K] / m,
                    (DER_V | A, V) => -c / m,
                    (DER_V | A, U) => 1.0 / m,
                    (THETA, X) => (1.0 / r) / (1.0 + (v[X] / r).powi(2)),
                    (THETA, V | U) => 0.0,
                    (X | V, _) if k == u => 1.0,
                    (X | V, X | V | U) => 0.0,
                    _ => {
                        return Err(format!(
                            "the derivative of {} with respect to {} is not provided",
                            VARS.get(u).map_or("?", |x| x.name),
                            VARS.get(k).map_or("?", |x| x.name)
                        ))
                    }
                };
                sum += partial * dk;
            }
            *out = sum;
        }
        Ok(())
    }
}
