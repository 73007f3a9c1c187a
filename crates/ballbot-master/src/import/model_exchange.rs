//! The Model Exchange calls the master makes to integrate an FMU itself, on an FMI 2.0 or 3.0
//! instance alike.

use fmi::fmi2::instance::{InstanceME, ModelExchange};
use fmi::fmi3::instance::InstanceME as Instance3ME;
use fmi::traits::FmiInstance;

use super::instance::check;
use crate::MasterError;

/// The Model Exchange calls the master makes, on an FMI 2.0 or FMI 3.0 instance; each error
/// names the call in the instance's version and what the FMU logged.
pub trait MeCalls {
    /// Event iteration step: fmi2NewDiscreteStates / fmi3UpdateDiscreteStates.
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), MasterError>;
    fn enter_continuous_time_mode(&mut self) -> Result<(), MasterError>;
    fn enter_event_mode(&mut self) -> Result<(), MasterError>;
    fn set_time(&mut self, t: f64) -> Result<(), MasterError>;
    fn set_states(&mut self, x: &[f64]) -> Result<(), MasterError>;
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), MasterError>;
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), MasterError>;
    /// fmi?CompletedIntegratorStep: (enter event mode, terminate simulation).
    fn completed_step(&mut self) -> Result<(bool, bool), MasterError>;

    /// Event iteration of an instance in Event Mode (after initialization, or after
    /// [`MeCalls::enter_event_mode`]) until the discrete states settle; leaves it in
    /// Continuous-Time Mode and returns its next time event.
    fn settle_events(&mut self) -> Result<Option<f64>, MasterError> {
        let mut flags = fmi::EventFlags::default();
        let next = loop {
            flags.reset();
            self.update_discrete_states(&mut flags)?;
            if flags.terminate_simulation {
                return Err(terminated("UpdateDiscreteStates"));
            }
            if !flags.discrete_states_need_update {
                break flags.next_event_time;
            }
        };
        self.enter_continuous_time_mode()?;
        Ok(next)
    }

    /// [`MeCalls::completed_step`], a requested termination as an error: whether to enter
    /// event mode.
    fn step_completed(&mut self) -> Result<bool, MasterError> {
        let (enter, term) = self.completed_step()?;
        if term {
            return Err(terminated("CompletedIntegratorStep"));
        }
        Ok(enter)
    }
}

/// The FMU asked, through `call`'s terminateSimulation flag, to stop.
fn terminated(call: &str) -> MasterError {
    MasterError::call(
        call,
        "terminateSimulation",
        "the FMU requested termination".into(),
    )
}

impl MeCalls for InstanceME {
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), MasterError> {
        let r = self.new_discrete_states(flags);
        check(FmiInstance::name(self), "fmi2NewDiscreteStates", r).map(|_| ())
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), MasterError> {
        let r = ModelExchange::enter_continuous_time_mode(self);
        check(FmiInstance::name(self), "fmi2EnterContinuousTimeMode", r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<(), MasterError> {
        let r = ModelExchange::enter_event_mode(self);
        check(FmiInstance::name(self), "fmi2EnterEventMode", r).map(|_| ())
    }
    fn set_time(&mut self, t: f64) -> Result<(), MasterError> {
        let r = ModelExchange::set_time(self, t);
        check(FmiInstance::name(self), "fmi2SetTime", r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<(), MasterError> {
        let r = self.set_continuous_states(x);
        check(FmiInstance::name(self), "fmi2SetContinuousStates", r).map(|_| ())
    }
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), MasterError> {
        let r = self.get_continuous_states(x);
        check(FmiInstance::name(self), "fmi2GetContinuousStates", r).map(|_| ())
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), MasterError> {
        let r = self.get_derivatives(dx);
        check(FmiInstance::name(self), "fmi2GetDerivatives", r).map(|_| ())
    }
    fn completed_step(&mut self) -> Result<(bool, bool), MasterError> {
        let (mut enter, mut term) = (false, false);
        let r = ModelExchange::completed_integrator_step(self, true, &mut enter, &mut term);
        check(FmiInstance::name(self), "fmi2CompletedIntegratorStep", r)?;
        Ok((enter, term))
    }
}

impl MeCalls for Instance3ME {
    fn update_discrete_states(&mut self, flags: &mut fmi::EventFlags) -> Result<(), MasterError> {
        let r = fmi::fmi3::Common::update_discrete_states(self, flags);
        check(FmiInstance::name(self), "fmi3UpdateDiscreteStates", r).map(|_| ())
    }
    fn enter_continuous_time_mode(&mut self) -> Result<(), MasterError> {
        let r = fmi::fmi3::ModelExchange::enter_continuous_time_mode(self);
        check(FmiInstance::name(self), "fmi3EnterContinuousTimeMode", r).map(|_| ())
    }
    fn enter_event_mode(&mut self) -> Result<(), MasterError> {
        let r = fmi::fmi3::Common::enter_event_mode(self);
        check(FmiInstance::name(self), "fmi3EnterEventMode", r).map(|_| ())
    }
    fn set_time(&mut self, t: f64) -> Result<(), MasterError> {
        let r = fmi::fmi3::ModelExchange::set_time(self, t);
        check(FmiInstance::name(self), "fmi3SetTime", r).map(|_| ())
    }
    fn set_states(&mut self, x: &[f64]) -> Result<(), MasterError> {
        let r = fmi::fmi3::ModelExchange::set_continuous_states(self, x);
        check(FmiInstance::name(self), "fmi3SetContinuousStates", r).map(|_| ())
    }
    fn get_states(&mut self, x: &mut [f64]) -> Result<(), MasterError> {
        let r = fmi::fmi3::ModelExchange::get_continuous_states(self, x);
        check(FmiInstance::name(self), "fmi3GetContinuousStates", r).map(|_| ())
    }
    fn derivatives(&mut self, dx: &mut [f64]) -> Result<(), MasterError> {
        let r = fmi::fmi3::ModelExchange::get_continuous_state_derivatives(self, dx);
        check(
            FmiInstance::name(self),
            "fmi3GetContinuousStateDerivatives",
            r,
        )
        .map(|_| ())
    }
    fn completed_step(&mut self) -> Result<(bool, bool), MasterError> {
        let (mut enter, mut term) = (false, false);
        let r =
            fmi::fmi3::ModelExchange::completed_integrator_step(self, true, &mut enter, &mut term);
        check(FmiInstance::name(self), "fmi3CompletedIntegratorStep", r)?;
        Ok((enter, term))
    }
}
