//! One FMU loaded through the `fmi` crate: its variables by name and a CS or ME instance.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, InstanceME, ModelExchange};
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiInstance};

use super::fmu_log;

/// Scalar type of a variable as the master needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Other,
}

/// What the master knows of one model variable.
#[derive(Clone, Debug)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub causality: Causality,
    pub kind: Kind,
    pub start: Option<f64>,
}

/// An FMU archive, unpacked, with its variable table.
pub struct LoadedFmu {
    pub path: PathBuf,
    pub import: Fmi2Import,
    pub model_name: String,
    pub variables: BTreeMap<String, VarInfo>,
}

impl LoadedFmu {
    pub fn load(path: &Path) -> Result<LoadedFmu, String> {
        fmu_log::install();
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| format!("cannot load FMU {}: {e}", path.display()))?;
        let md = import.model_description();
        let mut variables = BTreeMap::new();
        for sv in &md.model_variables.variables {
            let (kind, start) = match &sv.elem {
                ScalarVariableElement::Real(r) => (Kind::Real, r.start),
                ScalarVariableElement::Integer(i) => (Kind::Integer, i.start.map(f64::from)),
                ScalarVariableElement::Boolean(b) => {
                    (Kind::Boolean, b.start.map(|b| if b { 1.0 } else { 0.0 }))
                }
                _ => (Kind::Other, None),
            };
            variables.insert(
                sv.name.clone(),
                VarInfo {
                    name: sv.name.clone(),
                    vr: sv.value_reference,
                    causality: sv.causality.clone(),
                    kind,
                    start,
                },
            );
        }
        Ok(LoadedFmu {
            path: path.to_path_buf(),
            model_name: md.model_name.clone(),
            import,
            variables,
        })
    }

    pub fn var(&self, name: &str) -> Result<&VarInfo, String> {
        self.variables
            .get(name)
            .ok_or_else(|| format!("{} has no variable named {name:?}", self.model_name))
    }

    pub fn names_with(&self, causality: Causality) -> Vec<String> {
        self.variables
            .values()
            .filter(|v| v.causality == causality)
            .map(|v| v.name.clone())
            .collect()
    }

    pub fn supports_me(&self) -> bool {
        self.import.model_description().model_exchange.is_some()
    }

    pub fn supports_cs(&self) -> bool {
        self.import.model_description().co_simulation.is_some()
    }

    /// Number of continuous states (derivative entries in ModelStructure).
    pub fn n_states(&self) -> usize {
        self.import
            .model_description()
            .model_structure
            .derivatives
            .unknowns
            .len()
    }

    pub fn instantiate(&self, name: &str, me: bool) -> Result<Instance, String> {
        let err = |e: fmi::Error| {
            let why = fmu_log::take(name).map_or(String::new(), |s| format!(" ({s})"));
            format!("cannot instantiate {}: {e}{why}", self.model_name)
        };
        Ok(if me {
            Instance::Me(self.import.instantiate_me(name, false, true).map_err(err)?)
        } else {
            Instance::Cs(self.import.instantiate_cs(name, false, true).map_err(err)?)
        })
    }
}

/// A CS or ME instance with the calls the master makes on either.
pub enum Instance {
    Cs(InstanceCS),
    Me(InstanceME),
}

/// `r`, or an error naming the call and what the FMU logged about it (its reason).
fn check<T>(instance: &str, what: &str, r: Result<T, fmi::fmi2::Fmi2Error>) -> Result<T, String> {
    r.map_err(|e| match fmu_log::take(instance) {
        Some(said) => format!("{what} failed: {e:?}: {said}"),
        None => format!("{what} failed: {e:?}"),
    })
}

impl Instance {
    /// The instance name given at instantiation (the FMU's log messages carry it).
    fn name(&self) -> &str {
        match self {
            Instance::Cs(i) => FmiInstance::name(i),
            Instance::Me(i) => FmiInstance::name(i),
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => i.set_real(vrs, values),
            Instance::Me(i) => i.set_real(vrs, values),
        };
        check(self.name(), "fmi2SetReal", r).map(|_| ())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => i.set_integer(vrs, values),
            Instance::Me(i) => i.set_integer(vrs, values),
        };
        check(self.name(), "fmi2SetInteger", r).map(|_| ())
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => i.set_boolean(vrs, values),
            Instance::Me(i) => i.set_boolean(vrs, values),
        };
        check(self.name(), "fmi2SetBoolean", r).map(|_| ())
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => i.get_real(vrs, values),
            Instance::Me(i) => i.get_real(vrs, values),
        };
        check(self.name(), "fmi2GetReal", r).map(|_| ())
    }

    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => FmiInstance::enter_initialization_mode(i, None, start, Some(stop)),
            Instance::Me(i) => FmiInstance::enter_initialization_mode(i, None, start, Some(stop)),
        };
        check(
            self.name(),
            "fmi2SetupExperiment/fmi2EnterInitializationMode",
            r,
        )
        .map(|_| ())
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => FmiInstance::exit_initialization_mode(i),
            Instance::Me(i) => FmiInstance::exit_initialization_mode(i),
        };
        check(self.name(), "fmi2ExitInitializationMode", r).map(|_| ())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        match self {
            Instance::Cs(i) => {
                let r = i.do_step(t, h, true);
                check(FmiInstance::name(i), "fmi2DoStep", r).map(|_| ())
            }
            Instance::Me(_) => Err("fmi2DoStep called on a Model Exchange instance".into()),
        }
    }

    pub fn me(&mut self) -> Option<&mut InstanceME> {
        match self {
            Instance::Me(i) => Some(i),
            Instance::Cs(_) => None,
        }
    }

    pub fn terminate(&mut self) -> Result<(), String> {
        let r = match self {
            Instance::Cs(i) => FmiInstance::terminate(i),
            Instance::Me(i) => FmiInstance::terminate(i),
        };
        check(self.name(), "fmi2Terminate", r).map(|_| ())
    }
}

/// Event iteration of an ME instance that is in Event Mode (after initialization, or after
/// [`me_enter_event_mode`]) until the discrete states settle; leaves it in Continuous-Time Mode and
/// returns its next time event.
pub fn me_settle_events(i: &mut InstanceME) -> Result<Option<f64>, String> {
    let mut flags = fmi::EventFlags::default();
    let next = loop {
        flags.reset();
        {
            let r = i.new_discrete_states(&mut flags);
            check(FmiInstance::name(i), "fmi2NewDiscreteStates", r)
        }?;
        if flags.terminate_simulation {
            return Err("the FMU requested termination".into());
        }
        if !flags.discrete_states_need_update {
            break flags.next_event_time;
        }
    };
    {
        let r = i.enter_continuous_time_mode();
        check(FmiInstance::name(i), "fmi2EnterContinuousTimeMode", r)
    }?;
    Ok(next)
}

pub fn me_enter_event_mode(i: &mut InstanceME) -> Result<(), String> {
    {
        let r = i.enter_event_mode();
        check(FmiInstance::name(i), "fmi2EnterEventMode", r)
    }
    .map(|_| ())
}

pub fn me_set_time(i: &mut InstanceME, t: f64) -> Result<(), String> {
    {
        let r = i.set_time(t);
        check(FmiInstance::name(i), "fmi2SetTime", r)
    }
    .map(|_| ())
}

pub fn me_set_states(i: &mut InstanceME, x: &[f64]) -> Result<(), String> {
    {
        let r = i.set_continuous_states(x);
        check(FmiInstance::name(i), "fmi2SetContinuousStates", r)
    }
    .map(|_| ())
}

pub fn me_get_states(i: &mut InstanceME, x: &mut [f64]) -> Result<(), String> {
    {
        let r = i.get_continuous_states(x);
        check(FmiInstance::name(i), "fmi2GetContinuousStates", r)
    }
    .map(|_| ())
}

pub fn me_derivatives(i: &mut InstanceME, dx: &mut [f64]) -> Result<(), String> {
    {
        let r = i.get_derivatives(dx);
        check(FmiInstance::name(i), "fmi2GetDerivatives", r)
    }
    .map(|_| ())
}

pub fn me_completed_step(i: &mut InstanceME) -> Result<bool, String> {
    let (mut enter, mut term) = (false, false);
    {
        let r = i.completed_integrator_step(true, &mut enter, &mut term);
        check(FmiInstance::name(i), "fmi2CompletedIntegratorStep", r)
    }?;
    if term {
        return Err("the FMU requested termination".into());
    }
    Ok(enter)
}
