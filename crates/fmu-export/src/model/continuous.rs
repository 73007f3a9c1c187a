//! Co-Simulation of a continuous model, written once on top of its Model Exchange equations (as
//! the Modelica Association's Reference FMUs do): classic fixed-step RK4 of the declared states,
//! inputs held over the communication step, at `n = ceil(h / max_step)` equal sub-steps so that
//! sub-step times are `t + k h / n` without accumulated drift (docs/FMI.md).

use crate::core::access::continuous_states;
use crate::{check_work, FmuModel, ModelResult, Values, MAX_WORK_PER_CALL};

/// The default [`FmuModel::do_step`]: RK4 from `t` to `t + h` at sub-steps of at most the
/// value of the model's [`FmuModel::CS_MAX_STEP`] parameter, derivatives from
/// [`FmuModel::derivatives`], each sub-step followed by [`FmuModel::after_sub_step`]; leaves the
/// states at `t + h`. Outputs are not computed here: the
/// instance computes them when they are read ([`FmuModel::outputs`], [`FmuModel::evaluate`]).
pub fn rk4_do_step<M: FmuModel>(m: &mut M, v: &mut Values, t: f64, h: f64) -> ModelResult {
    let vars = M::INFO.variables;
    let n = match M::CS_MAX_STEP {
        Some(p) => {
            let max_step = v[p];
            // One sub-step is the common case (h <= max_step); no rounding needed to see it.
            let n = if h <= max_step {
                1.0
            } else {
                (h / max_step).ceil().max(1.0)
            };
            check_work(n, || {
                let name = vars[p].name;
                (
                    format!("RK4 sub-steps of {name} = {max_step} s"),
                    format!(
                        "take communication steps of at most {} s, or raise {name}",
                        max_step * MAX_WORK_PER_CALL as f64
                    ),
                )
            })?;
            n as usize
        }
        None => 1,
    };
    let dt = h / n as f64;
    let (cached, count) = &StatePairs::<M>::PAIRS;
    if *count <= MAX_CACHED {
        // The common case: the stage vectors and the copy kept for a refusal live on the stack,
        // so a step allocates nothing.
        let mut scratch = [0.0; 3 * MAX_CACHED];
        let mut sums = [[0.0; 2]; MAX_CACHED];
        match StatePairs::<M>::CONTIGUOUS {
            Some((states, derivatives)) => {
                let block = Block {
                    states,
                    derivatives,
                    n: *count,
                };
                integrate(m, v, block, &mut scratch, &mut sums, t, dt, n)
            }
            None => integrate(m, v, &cached[..*count], &mut scratch, &mut sums, t, dt, n),
        }
    } else {
        let pairs = continuous_states(&M::INFO);
        let mut scratch = vec![0.0; 3 * pairs.len()];
        let mut sums = vec![[0.0; 2]; pairs.len()];
        integrate(m, v, &pairs[..], &mut scratch, &mut sums, t, dt, n)
    }
}

/// Where the `i`-th continuous state and its derivative sit among the values.
trait Slots: Copy {
    fn len(self) -> usize;
    fn state(self, i: usize) -> usize;
    fn derivative(self, i: usize) -> usize;

    /// One pass of an RK4 stage: for every state `i`, `state_i = f(x_i, sums_i, derivative_i)`.
    #[inline(always)]
    fn stage(
        self,
        v: &mut Values,
        x: &[f64],
        sums: &mut [[f64; 2]],
        mut f: impl FnMut(f64, &mut [f64; 2], f64) -> f64,
    ) {
        for (i, (&xi, si)) in x.iter().zip(sums).enumerate() {
            let d = v[self.derivative(i)];
            v[self.state(i)] = f(xi, si, d);
        }
    }
}

/// States and derivatives declared as two blocks of consecutive value references (the usual
/// declaration), so that their positions are arithmetic rather than a table lookup.
#[derive(Clone, Copy)]
struct Block {
    states: usize,
    derivatives: usize,
    n: usize,
}

impl Slots for Block {
    #[inline(always)]
    fn len(self) -> usize {
        self.n
    }
    #[inline(always)]
    fn state(self, i: usize) -> usize {
        self.states + i
    }
    #[inline(always)]
    fn derivative(self, i: usize) -> usize {
        self.derivatives + i
    }

    /// The two blocks as slices (one bounds check each, not one per element).
    #[inline(always)]
    fn stage(
        self,
        v: &mut Values,
        x: &[f64],
        sums: &mut [[f64; 2]],
        mut f: impl FnMut(f64, &mut [f64; 2], f64) -> f64,
    ) {
        let (n, s, d) = (self.n, self.states, self.derivatives);
        let (states, derivatives): (&mut [f64], &[f64]) = if s + n <= d {
            let (a, b) = v.split_at_mut(d);
            (&mut a[s..s + n], &b[..n])
        } else {
            let (a, b) = v.split_at_mut(s);
            (&mut b[..n], &a[d..d + n])
        };
        for (((st, &di), &xi), si) in states.iter_mut().zip(derivatives).zip(x).zip(sums) {
            *st = f(xi, si, di);
        }
    }
}

/// (state, derivative) value references, in any order.
impl Slots for &[(usize, usize)] {
    #[inline(always)]
    fn len(self) -> usize {
        <[_]>::len(self)
    }
    #[inline(always)]
    fn state(self, i: usize) -> usize {
        self[i].0
    }
    #[inline(always)]
    fn derivative(self, i: usize) -> usize {
        self[i].1
    }
}

/// `n` RK4 sub-steps of `dt` from `t`, each `x + (k1 + (k2 + k3) 2 + k4) dt/6` element by element
/// in exactly that order (the results are compared bit for bit with the model's own
/// integrator). Each stage is one pass over the states: read the stage's derivative, fold it into
/// the sums, write the next stage's point. A refused step leaves the values as they were: RK4
/// writes only the states and their derivatives, so those are what the scratch keeps.
#[allow(clippy::too_many_arguments)]
fn integrate<M: FmuModel, S: Slots>(
    m: &mut M,
    v: &mut Values,
    slots: S,
    scratch: &mut [f64],
    sums: &mut [[f64; 2]],
    t: f64,
    dt: f64,
    n: usize,
) -> ModelResult {
    let nx = slots.len();
    let (saved_x, rest) = scratch[..3 * nx].split_at_mut(nx);
    let (saved_dx, x) = rest.split_at_mut(nx);
    let sums = &mut sums[..nx];
    for i in 0..nx {
        saved_x[i] = v[slots.state(i)];
        saved_dx[i] = v[slots.derivative(i)];
    }
    let half = 0.5 * dt;
    let sixth = dt / 6.0;
    for k in 0..n {
        let tk = t + k as f64 * dt;
        for (i, xi) in x.iter_mut().enumerate() {
            *xi = v[slots.state(i)];
        }
        // sums[i] = [k1 + (k2 + k3) 2, k2] as the stages come in.
        m.derivatives(v, tk);
        slots.stage(v, x, sums, |xi, s, k1| {
            s[0] = k1;
            xi + k1 * half
        });
        m.derivatives(v, tk + half);
        slots.stage(v, x, sums, |xi, s, k2| {
            s[1] = k2;
            xi + k2 * half
        });
        m.derivatives(v, tk + half);
        slots.stage(v, x, sums, |xi, s, k3| {
            s[0] += (s[1] + k3) * 2.0;
            xi + k3 * dt
        });
        m.derivatives(v, tk + dt);
        slots.stage(v, x, sums, |xi, s, k4| xi + (s[0] + k4) * sixth);
        m.after_sub_step(v);
    }
    if let Some(i) = (0..nx).find(|&i| !v[slots.state(i)].is_finite()) {
        let name = M::INFO.variables[slots.state(i)].name;
        for i in 0..nx {
            v[slots.state(i)] = saved_x[i];
            v[slots.derivative(i)] = saved_dx[i];
        }
        return Err(format!(
            "state {name} became non-finite at t = {}",
            t + n as f64 * dt
        ));
    }
    Ok(())
}

/// The most continuous states the default integrator keeps on the stack (and finds without
/// scanning the declaration on every step); larger models use a vector per step. Small on
/// purpose: the stack buffer is zeroed on every step.
const MAX_CACHED: usize = 16;

/// (state, derivative) value references of `M`'s continuous states, computed at compile time.
struct StatePairs<M>(std::marker::PhantomData<M>);

impl<M: FmuModel> StatePairs<M> {
    const PAIRS: ([(usize, usize); MAX_CACHED], usize) = {
        let vars = M::INFO.variables;
        let mut out = [(0, 0); MAX_CACHED];
        let (mut n, mut d) = (0, 0);
        while d < vars.len() {
            if let Some(s) = vars[d].derivative_of {
                if n < MAX_CACHED {
                    out[n] = (s, d);
                }
                n += 1;
            }
            d += 1;
        }
        (out, n)
    };

    /// The first state and the first derivative, if the (cached) states are consecutive value
    /// references and so are their derivatives.
    const CONTIGUOUS: Option<(usize, usize)> = {
        let (pairs, n) = Self::PAIRS;
        let mut k = 1;
        let mut ok = n > 0 && n <= MAX_CACHED;
        while ok && k < n {
            ok = pairs[k].0 == pairs[0].0 + k && pairs[k].1 == pairs[0].1 + k;
            k += 1;
        }
        if ok {
            Some(pairs[0])
        } else {
            None
        }
    };
}

#[cfg(test)]
mod tests {
    use crate::{
        declare_variables, DefaultExperiment, FmuModel, ModelInfo, ModelResult, Values, Var,
    };

    declare_variables! {
        static VARS;
        H = Var::parameter("h_max", 0.1, "s", "").min(1e-6),
        X = Var::state_output("x", "", "").start(1.0),
        DER_X = Var::derivative("der(x)", X, "", "").depends(&[X]),
    }

    /// x' = -x.
    #[derive(Clone)]
    struct Decay;

    impl FmuModel for Decay {
        const INFO: ModelInfo = ModelInfo {
            name: "Decay",
            description: "",
            version: "1",
            model_exchange: true,
            co_simulation: true,
            event_indicators: 0,
            directional_derivatives: false,
            variable_step: true,
            default_experiment: DefaultExperiment {
                start: 0.0,
                stop: 1.0,
                tolerance: 1e-6,
                step: 0.1,
            },
            variables: VARS,
        };
        const CS_MAX_STEP: Option<usize> = Some(H);
        fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
            Decay.evaluate(v, t);
            Ok(Decay)
        }
        type Evolving = ();
        fn evolving(&self) {}
        fn restore(_: &Values, _: f64, (): ()) -> ModelResult<Self> {
            Ok(Decay)
        }
        fn evaluate(&mut self, v: &mut Values, _t: f64) {
            v[DER_X] = -v[X];
        }
    }

    /// x' = -x, and every Co-Simulation sub-step ends by halving x.
    #[derive(Clone)]
    struct Halved;

    impl FmuModel for Halved {
        const INFO: ModelInfo = ModelInfo {
            name: "Halved",
            ..Decay::INFO
        };
        const CS_MAX_STEP: Option<usize> = Some(H);
        fn initialize(v: &mut Values, t: f64) -> ModelResult<Self> {
            Halved.evaluate(v, t);
            Ok(Halved)
        }
        type Evolving = ();
        fn evolving(&self) {}
        fn restore(_: &Values, _: f64, (): ()) -> ModelResult<Self> {
            Ok(Halved)
        }
        fn evaluate(&mut self, v: &mut Values, _t: f64) {
            v[DER_X] = -v[X];
        }
        fn after_sub_step(&mut self, v: &mut Values) {
            v[X] *= 0.5;
        }
    }

    #[test]
    fn every_sub_step_ends_with_the_model_s_own_correction() {
        let mut v: Vec<f64> = VARS.iter().map(|x| x.start).collect();
        let mut m = Halved::initialize(&mut v, 0.0).unwrap();
        // Three sub-steps of 1/12 s, each an RK4 step of x' = -x and then x / 2.
        m.do_step(&mut v, 0.0, 0.25).unwrap();
        let dt: f64 = 0.25 / 3.0;
        let g = 1.0 - dt + dt * dt / 2.0 - dt.powi(3) / 6.0 + dt.powi(4) / 24.0;
        assert!((v[X] - (0.5 * g).powi(3)).abs() < 1e-15, "{}", v[X]);
    }

    #[test]
    fn classic_rk4_at_the_longest_sub_step() {
        let mut v: Vec<f64> = VARS.iter().map(|x| x.start).collect();
        let mut m = Decay::initialize(&mut v, 0.0).unwrap();
        // One communication step of 0.25 s at h_max = 0.1: three sub-steps of 1/12 s.
        m.do_step(&mut v, 0.0, 0.25).unwrap();
        let dt: f64 = 0.25 / 3.0;
        let g = 1.0 - dt + dt * dt / 2.0 - dt.powi(3) / 6.0 + dt.powi(4) / 24.0;
        assert!((v[X] - g.powi(3)).abs() < 1e-15, "{}", v[X]);
        // The step leaves outputs to the instance, which evaluates them when they are read.
        m.evaluate(&mut v, 0.25);
        assert_eq!(v[DER_X], -v[X]);
        v[H] = 1e-12;
        let e = m.do_step(&mut v, 0.25, 1.0).unwrap_err();
        assert!(e.contains("h_max") && e.contains("limit"), "{e}");
    }
}
