//! What a sweep's parameter name sets: a plant or controller parameter of the FMUs (checked
//! against their model descriptions), or the derived `added_mass` of section VI-C.

use ballbot_master::MasterError;
use std::collections::{BTreeMap, BTreeSet};

use ballbot_master::scenarios::FmuSet;
use ballbot_master::LoadedFmu;
use ballbot_master::Signal;
use ballbot_model::model::Params;
use fmi::schema::fmi2::Causality;

/// Where one value goes.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Plant(String),
    Controller(String),
    /// A point mass [kg] on top of the body at [`ADDED_MASS_HEIGHT`]: sets M_b, l and J_b.
    AddedMass,
    /// The size of the scenario's signal on this input (a disturbance or a reference), see
    /// [`resize`].
    Signal(String),
    /// The rate of the scenario's ramp on this input, see [`set_rate`].
    SignalRate(String),
}

/// The prefix of a signal's size: `signal.F_y` is the push of the `push` scenario.
pub const SIGNAL_PREFIX: &str = "signal.";
/// The prefix of a ramp's rate: `signal_rate.theta_z_ref` is the yaw rate of a `spin_*` scenario.
pub const SIGNAL_RATE_PREFIX: &str = "signal_rate.";

/// The target of `signal_rate.INPUT` in a scenario with `signals`; `at` names the field.
pub fn signal_rate_target(
    at: &str,
    input: &str,
    signals: &[(&str, Signal)],
) -> Result<Target, String> {
    match signals.iter().find(|(k, _)| *k == input) {
        Some((_, Signal::Ramp { .. })) => Ok(Target::SignalRate(input.into())),
        Some(_) => Err(format!(
            "{at}: the scenario's signal on {input} is not a ramp, so it has no rate to vary"
        )),
        None => signal_target(at, input, signals),
    }
}

/// Sets a ramp's rate keeping its start, its start value and how long it runs (its end value
/// moves with the rate; a negative rate ramps the other way). False for a signal that is not a
/// ramp.
pub fn set_rate(s: &mut Signal, value: f64) -> bool {
    let Signal::Ramp { from, to, rate, .. } = s else {
        return false;
    };
    let duration = if *rate == 0.0 {
        0.0
    } else {
        (*to - *from).abs() / rate.abs()
    };
    *to = *from + value * duration;
    *rate = value;
    true
}

/// The target of `signal.INPUT` in a scenario with `signals`; `at` names the field.
pub fn signal_target(at: &str, input: &str, signals: &[(&str, Signal)]) -> Result<Target, String> {
    match signals.iter().find(|(k, _)| *k == input) {
        Some((_, s)) if resize(&mut s.clone(), 1.0) => Ok(Target::Signal(input.into())),
        Some(_) => Err(format!(
            "{at}: the scenario's signal on {input} has no single size to vary"
        )),
        None => {
            let names: Vec<&str> = signals.iter().map(|(k, _)| *k).collect();
            Err(format!(
                "{at}: the scenario has no signal on {input:?} (its signals: {})",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ))
        }
    }
}

/// Sets the size of a signal: a constant's value, a step's value after the step, a pulse's
/// amplitude, a ramp's end value. False for a signal without one size (sums, sample lists).
pub fn resize(s: &mut Signal, value: f64) -> bool {
    match s {
        Signal::Constant(c) => *c = value,
        Signal::Step { after, .. } => *after = value,
        Signal::Pulse { amplitude, .. } => *amplitude = value,
        Signal::Ramp { to, .. } => *to = value,
        Signal::Sum(_) | Signal::Samples { .. } => return false,
    }
    true
}

/// The derived parameter's name.
pub const ADDED_MASS: &str = "added_mass";
/// Height of the added mass above the ball centre [m], as the `added_mass` scenario assumes
/// (the top plate of the robot; the paper does not give it).
pub const ADDED_MASS_HEIGHT: f64 = 0.40;

/// The parameter names of the plant and the controller FMU.
#[derive(Clone, Debug)]
pub struct FmuParameters {
    pub plant: BTreeSet<String>,
    pub controller: BTreeSet<String>,
}

impl FmuParameters {
    /// Loads the two FMUs once to read their parameters (and so checks they load at all).
    pub fn read(fmus: &FmuSet) -> Result<FmuParameters, MasterError> {
        let names = |path| -> Result<BTreeSet<String>, MasterError> {
            let f = LoadedFmu::load(path)?;
            Ok(f.variables
                .values()
                .filter(|v| v.causality == Causality::Parameter)
                .map(|v| v.name.clone())
                .collect())
        };
        Ok(FmuParameters {
            plant: names(&fmus.plant)?,
            controller: names(&fmus.controller)?,
        })
    }

    /// The target of `name` (`plant.X`, `controller.X`, a bare name of one of them, or
    /// `added_mass`); `at` names the field in messages.
    pub fn resolve(&self, at: &str, name: &str) -> Result<Target, String> {
        if name == ADDED_MASS {
            return Ok(Target::AddedMass);
        }
        if let Some(n) = name.strip_prefix("plant.") {
            return if self.plant.contains(n) {
                Ok(Target::Plant(n.into()))
            } else {
                Err(format!("{at}: the plant FMU has no parameter {n:?}"))
            };
        }
        if let Some(n) = name.strip_prefix("controller.") {
            return if self.controller.contains(n) {
                Ok(Target::Controller(n.into()))
            } else {
                Err(format!("{at}: the controller FMU has no parameter {n:?}"))
            };
        }
        match (self.plant.contains(name), self.controller.contains(name)) {
            (true, false) => Ok(Target::Plant(name.into())),
            (false, true) => Ok(Target::Controller(name.into())),
            (true, true) => Err(format!(
                "{at}: {name:?} is a parameter of both the plant and the controller; write plant.{name} or controller.{name}"
            )),
            (false, false) => {
                let closest = ballbot_master::names::closest(
                    name,
                    self.plant.iter().chain(&self.controller).map(String::as_str),
                )
                .map_or(String::new(), |c| format!("; the closest is {c}"));
                Err(format!(
                    "{at}: unknown parameter {name:?}: neither the plant nor the controller FMU has it (nor is it {ADDED_MASS:?}){closest}"
                ))
            }
        }
    }
}

/// The unit of a plant parameter or of `added_mass`, for axis labels (docs/INTERFACE.md).
pub fn unit(name: &str) -> Option<&'static str> {
    let n = name.strip_prefix("plant.").unwrap_or(name);
    Some(match n {
        ADDED_MASS | "M_k" | "M_b" => "kg",
        "J_k" | "J_b" | "J_w" | "G_x" | "G_y" | "G_z" => "kg.m2",
        "Q_z" => "1/(kg.m2)",
        "B_vk" => "N.s/m",
        "b_r" => "N.m.s/rad",
        "d_k" => "N",
        "d_r" => "N.m",
        "r_k" | "r_w" | "l" | "x_k_0" | "y_k_0" => "m",
        "alpha" | "beta" | "theta_x_0" | "theta_y_0" | "theta_z_0" => "rad",
        "g" => "m/s2",
        "v_x_0" | "v_y_0" => "m/s",
        "omega_x_0" | "omega_y_0" | "omega_z_0" | "signal_rate.theta_z_ref" => "rad/s",
        "J_bx" | "J_by" | "J_bz" => "kg.m2",
        _ => return None,
    })
}

/// `name [unit]`, or the name alone when the unit is not known.
pub fn label(name: &str) -> String {
    unit(name).map_or(name.to_string(), |u| format!("{name} [{u}]"))
}

/// Puts `value` into the start values of the plant or the controller or into the signals (a
/// plant parameter `X_0`
/// replaces the scenario's start value of the state `X`); an added mass moves the
/// plant's body mass, centre-of-mass height and inertia (parallel-axis theorem) from the values
/// already there (else the defaults), so it applies after the direct settings.
pub fn apply(
    target: &Target,
    value: f64,
    plant: &mut BTreeMap<String, f64>,
    controller: &mut BTreeMap<String, f64>,
    signals: &mut BTreeMap<String, Signal>,
) {
    match target {
        Target::Signal(input) => {
            if let Some(s) = signals.get_mut(input) {
                resize(s, value);
            }
        }
        Target::SignalRate(input) => {
            if let Some(s) = signals.get_mut(input) {
                set_rate(s, value);
            }
        }
        Target::Plant(n) => {
            // An initial-state parameter (theta_x_0, ...) replaces the scenario's start value of
            // that state: the plant refuses two different initial values (docs/INTERFACE.md).
            if let Some(state) = n.strip_suffix("_0") {
                plant.remove(state);
            }
            plant.insert(n.clone(), value);
        }
        Target::Controller(n) => {
            controller.insert(n.clone(), value);
        }
        Target::AddedMass => {
            let d = Params::default();
            let get = |k: &str, default: f64| plant.get(k).copied().unwrap_or(default);
            let (m_b, l, j_b) = (get("M_b", d.m_b), get("l", d.l), get("J_b", d.j_b));
            let m = m_b + value;
            let l_new = (m_b * l + value * ADDED_MASS_HEIGHT) / m;
            let j_new =
                j_b + m_b * (l - l_new).powi(2) + value * (ADDED_MASS_HEIGHT - l_new).powi(2);
            plant.insert("M_b".into(), m);
            plant.insert("l".into(), l_new);
            plant.insert("J_b".into(), j_new);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signal_sizes() {
        let mut s = Signal::Pulse {
            at: 2.0,
            width: 0.1,
            amplitude: 10.0,
        };
        assert!(resize(&mut s, 25.0));
        assert_eq!(
            s,
            Signal::Pulse {
                at: 2.0,
                width: 0.1,
                amplitude: 25.0
            }
        );
        assert!(!resize(&mut Signal::Sum(vec![]), 1.0));
        let push = ballbot_master::scenarios::by_name("push").unwrap();
        assert_eq!(
            signal_target("f", "F_y", &push.signals).unwrap(),
            Target::Signal("F_y".into())
        );
        let e = signal_target("grid[0] (signal.F_x)", "F_x", &push.signals).unwrap_err();
        assert!(
            e.contains("grid[0] (signal.F_x)") && e.contains("its signals: F_y"),
            "{e}"
        );
    }

    #[test]
    fn a_ramp_s_rate_keeps_its_duration() {
        let mut s = Signal::Ramp {
            at: 1.0,
            from: 0.5,
            to: 20.5,
            rate: 2.0,
        };
        assert!(set_rate(&mut s, 5.0));
        // Ten seconds of ramp at 5 instead of 2, from t = 1 s.
        assert_eq!(s.at(3.0), 10.5);
        assert_eq!(s.at(11.0), 50.5);
        assert_eq!(s.at(30.0), 50.5);
        assert!(set_rate(&mut s, -1.0));
        assert_eq!(s.at(11.0), -9.5);
        assert!(!set_rate(&mut Signal::Constant(1.0), 3.0));
        let spin = ballbot_master::scenarios::by_name("spin_5").unwrap();
        assert_eq!(
            signal_rate_target("g", "theta_z_ref", &spin.signals).unwrap(),
            Target::SignalRate("theta_z_ref".into())
        );
        let push = ballbot_master::scenarios::by_name("push").unwrap();
        let e = signal_rate_target("g", "F_y", &push.signals).unwrap_err();
        assert!(e.contains("not a ramp"), "{e}");
    }

    #[test]
    fn added_mass_of_zero_changes_nothing_and_half_a_kilo_matches_the_scenario() {
        let (mut p, mut c, mut s) = (BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
        apply(&Target::AddedMass, 0.0, &mut p, &mut c, &mut s);
        assert_eq!(p["M_b"], 2.160);
        assert!((p["l"] - 0.19).abs() < 1e-15 && (p["J_b"] - 0.07).abs() < 1e-15);
        let s = ballbot_master::scenarios::by_name("added_mass").unwrap();
        let (mut p, mut c) = (BTreeMap::new(), BTreeMap::new());
        apply(
            &Target::AddedMass,
            0.5,
            &mut p,
            &mut c,
            &mut BTreeMap::new(),
        );
        for (k, v) in s
            .plant
            .iter()
            .filter(|(k, _)| ["M_b", "l", "J_b"].contains(k))
        {
            assert!((p[*k] - v).abs() < 1e-12, "{k}: {} vs {v}", p[*k]);
        }
    }
}
