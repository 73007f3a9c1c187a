//! An FMU instance, Co-Simulation or Model Exchange, FMI 2.0 or 3.0, with the calls the master
//! makes on any of them; a failed call's error names the call in the instance's version and what
//! the FMU logged.

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS, InstanceME};
use fmi::fmi3::instance::{InstanceCS as Instance3CS, InstanceME as Instance3ME};
use fmi::fmi3::{CoSimulation as _, GetSet as _};
use fmi::traits::FmiInstance;

use super::fmu_log;
use super::model_exchange::MeCalls;
use super::variables::Booleans;
use crate::MasterError;

/// A CS or ME instance, FMI 2.0 or 3.0, with the calls the master makes on any of them.
pub enum ImportedInstance {
    Cs(InstanceCS),
    Me(InstanceME),
    Cs3(Instance3CS),
    Me3(Instance3ME),
}

/// The status of a failed call as the `fmi` crate names it ("Error", "Discard", ...).
fn dbg<E: std::fmt::Debug>(e: E) -> String {
    format!("{e:?}")
}

/// `r`, or an error naming the call and what the FMU logged about it (its reason).
pub(super) fn check<T, E: std::fmt::Debug>(
    instance: &str,
    what: &str,
    r: Result<T, E>,
) -> Result<T, MasterError> {
    r.map_err(|e| {
        let message = match fmu_log::take(instance) {
            Some(said) => format!("{what} failed: {e:?}: {said}"),
            None => format!("{what} failed: {e:?}"),
        };
        MasterError::call(what, format!("{e:?}"), message)
    })
}

/// The name of call `fmi2X` in the FMU's version (`fmi3X` where `v3`).
fn call(v3: bool, fmi2: &'static str, fmi3: &'static str) -> &'static str {
    if v3 {
        fmi3
    } else {
        fmi2
    }
}

impl ImportedInstance {
    /// The instance name given at instantiation (the FMU's log messages carry it).
    fn name(&self) -> &str {
        match self {
            ImportedInstance::Cs(i) => FmiInstance::name(i),
            ImportedInstance::Me(i) => FmiInstance::name(i),
            ImportedInstance::Cs3(i) => FmiInstance::name(i),
            ImportedInstance::Me3(i) => FmiInstance::name(i),
        }
    }

    pub(crate) fn is_v3(&self) -> bool {
        matches!(self, ImportedInstance::Cs3(_) | ImportedInstance::Me3(_))
    }

    /// Runs `r`, the result of a call, through [`check`] with the call's name in this version.
    #[inline]
    fn checked<T>(
        &self,
        fmi2: &'static str,
        fmi3: &'static str,
        r: Result<T, String>,
    ) -> Result<(), MasterError> {
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.failed(fmi2, fmi3, e)),
        }
    }

    /// The message of a failed call: which call, and what the FMU logged about it.
    #[cold]
    #[inline(never)]
    fn failed(&self, fmi2: &'static str, fmi3: &'static str, e: String) -> MasterError {
        let what = call(self.is_v3(), fmi2, fmi3);
        let message = match fmu_log::take(self.name()) {
            Some(said) => format!("{what} failed: {e}: {said}"),
            None => format!("{what} failed: {e}"),
        };
        MasterError::call(what, e, message)
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => i.set_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_float64(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_float64(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetReal", "fmi3SetFloat64", r)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => i.set_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_int32(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_int32(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetInteger", "fmi3SetInt32", r)
    }

    /// Sets Boolean variables; `values` are C booleans (0 false, anything else true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), MasterError> {
        let bools: Vec<bool> = values.iter().map(|&v| v != 0).collect();
        let r = match self {
            ImportedInstance::Cs(i) => i.set_boolean(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_boolean(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_boolean(vrs, &bools).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_boolean(vrs, &bools).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetBoolean", "fmi3SetBoolean", r)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => i.get_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.get_integer(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.get_int32(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.get_int32(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2GetInteger", "fmi3GetInt32", r)
    }

    /// Reads Boolean variables into `values.values` (0 false, 1 true).
    pub fn get_booleans(&mut self, vrs: &[u32], values: &mut Booleans) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => i
                .get_boolean(vrs, &mut values.values)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me(i) => i
                .get_boolean(vrs, &mut values.values)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Cs3(i) => i
                .get_boolean(vrs, &mut values.flags)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me3(i) => i
                .get_boolean(vrs, &mut values.flags)
                .map(|_| ())
                .map_err(dbg),
        };
        let v3 = self.is_v3();
        for (c, f) in values.values.iter_mut().zip(&values.flags) {
            if v3 {
                *c = i32::from(*f);
            } else {
                *c = i32::from(*c != 0);
            }
        }
        self.checked("fmi2GetBoolean", "fmi3GetBoolean", r)
    }

    /// Sets Boolean variables from `values.values` (0 false, anything else true).
    pub fn set_booleans(&mut self, vrs: &[u32], values: &mut Booleans) -> Result<(), MasterError> {
        for (f, c) in values.flags.iter_mut().zip(&values.values) {
            *f = *c != 0;
        }
        let r = match self {
            ImportedInstance::Cs(i) => i.set_boolean(vrs, &values.values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.set_boolean(vrs, &values.values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.set_boolean(vrs, &values.flags).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.set_boolean(vrs, &values.flags).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2SetBoolean", "fmi3SetBoolean", r)
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => i.get_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => i.get_real(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => i.get_float64(vrs, values).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => i.get_float64(vrs, values).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2GetReal", "fmi3GetFloat64", r)
    }

    pub fn enter_initialization(&mut self, start: f64, stop: f64) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Me(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Cs3(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
            ImportedInstance::Me3(i) => {
                FmiInstance::enter_initialization_mode(i, None, start, Some(stop))
                    .map(|_| ())
                    .map_err(dbg)
            }
        };
        self.checked(
            "fmi2SetupExperiment/fmi2EnterInitializationMode",
            "fmi3EnterInitializationMode",
            r,
        )
    }

    pub fn exit_initialization(&mut self) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Cs3(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
            ImportedInstance::Me3(i) => FmiInstance::exit_initialization_mode(i)
                .map(|_| ())
                .map_err(dbg),
        };
        self.checked(
            "fmi2ExitInitializationMode",
            "fmi3ExitInitializationMode",
            r.map(|_| ()),
        )
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), MasterError> {
        match self {
            ImportedInstance::Cs(i) => {
                let r = i.do_step(t, h, true);
                check(FmiInstance::name(i), "fmi2DoStep", r).map(|_| ())
            }
            ImportedInstance::Cs3(i) => {
                let (mut event, mut terminate, mut early, mut reached) = (false, false, false, t);
                let r = i.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut reached,
                );
                check(FmiInstance::name(i), "fmi3DoStep", r)?;
                if terminate {
                    return Err(MasterError::call(
                        "fmi3DoStep",
                        "terminateSimulation",
                        format!("fmi3DoStep at t = {t}: the FMU requested termination"),
                    ));
                }
                // Early return was not allowed at instantiation; an FMU that still stops short
                // would desynchronize the loop, so it is an error, not a shorter step.
                if early {
                    return Err(MasterError::call(
                        "fmi3DoStep",
                        "earlyReturn",
                        format!(
                            "fmi3DoStep at t = {t}: the FMU returned early at t = {reached}, \
                             which the master did not allow"
                        ),
                    ));
                }
                Ok(())
            }
            ImportedInstance::Me(_) | ImportedInstance::Me3(_) => Err(MasterError::call(
                "DoStep",
                "wrong interface",
                "DoStep called on a Model Exchange instance".into(),
            )),
        }
    }

    /// The Model Exchange calls of an ME instance, whichever its FMI version.
    pub fn me(&mut self) -> Option<&mut dyn MeCalls> {
        match self {
            ImportedInstance::Me(i) => Some(i),
            ImportedInstance::Me3(i) => Some(i),
            ImportedInstance::Cs(_) | ImportedInstance::Cs3(_) => None,
        }
    }

    pub fn terminate(&mut self) -> Result<(), MasterError> {
        let r = match self {
            ImportedInstance::Cs(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Me(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Cs3(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
            ImportedInstance::Me3(i) => FmiInstance::terminate(i).map(|_| ()).map_err(dbg),
        };
        self.checked("fmi2Terminate", "fmi3Terminate", r)
    }
}
