//! The Model Exchange functions of an instance: continuous states, derivatives, event
//! indicators, time events.

use super::instance::{non_finite_of, Freshness, Instance};
use super::state::State;
use super::status::{error, FmiResult};
use crate::model::FmuModel;

/// What an event update reports (fmi2NewDiscreteStates' fmi2EventInfo, fmi3UpdateDiscreteStates'
/// outputs): this layer never asks for another update, never terminates and never changes
/// nominals, so only these two vary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventUpdate {
    /// The update changed a continuous state (valuesOfContinuousStatesChanged).
    pub states_changed: bool,
    /// The next time event the model announced (nextEventTimeDefined, nextEventTime).
    pub next_event: Option<f64>,
}

impl<M: FmuModel> Instance<M> {
    fn check_nx(&self, n: usize) -> FmiResult {
        if n != self.states.len() {
            return Err(error(format!(
                "nx = {n}, but {} has {} continuous states",
                M::INFO.name,
                self.states.len()
            )));
        }
        Ok(())
    }

    pub fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(error(format!("time {t} is not finite")));
        }
        // No stopTime check here, unlike fmi2DoStep: integrators (CVODE in FMPy, say) evaluate
        // the right-hand side past the end of their interval and interpolate back.
        self.data.time = t;
        self.data.freshness = Freshness::Stale;
        Ok(())
    }

    pub fn enter_event_mode(&mut self) -> FmiResult {
        self.data.state = State::EventMode;
        self.log_event(&format!("enter event mode at t = {}", self.data.time));
        Ok(())
    }

    pub fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.data.state = State::ContinuousTimeMode;
        Ok(())
    }

    /// fmi2NewDiscreteStates / fmi3UpdateDiscreteStates: one call of the model's event update.
    pub fn new_discrete_states(&mut self) -> FmiResult<EventUpdate> {
        let before: Vec<f64> = self
            .states
            .iter()
            .map(|&(s, _)| self.data.values[s])
            .collect();
        let c = &mut self.data;
        let t = c.time;
        let next = Self::model_of(&mut c.model, self.version)?
            .event_update(&mut c.values, t)
            .map_err(error)?;
        if let Some(te) = next {
            if te <= t || !te.is_finite() {
                return Err(error(format!(
                    "{} announced its next time event at {te}, which is not after the current time {t}",
                    M::INFO.name
                )));
            }
        }
        if let Some((name, x)) = non_finite_of::<M>(&c.values, &self.computed) {
            return Err(error(format!(
                "the event update at t = {t} gave the non-finite value {x} for \"{name}\"; the \
                 parameters or inputs are outside the range the model can compute"
            )));
        }
        c.next_event = next;
        c.freshness = Freshness::Stale;
        let changed = self
            .states
            .iter()
            .zip(&before)
            .any(|(&(s, _), &b)| c.values[s].to_bits() != b.to_bits());
        self.log_event(&format!(
            "event update at t = {t}; next time event {}",
            next.map_or("none".to_string(), |te| format!("at t = {te}"))
        ));
        Ok(EventUpdate {
            states_changed: changed,
            next_event: next,
        })
    }

    /// fmi2CompletedIntegratorStep / fmi3CompletedIntegratorStep: this layer has no step events, so never asks for event mode.
    pub fn completed_integrator_step(&mut self) -> FmiResult<(bool, bool)> {
        Ok((false, false))
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        self.check_nx(x.len())?;
        for (&(s, _), &xi) in self.states.iter().zip(x) {
            if !xi.is_finite() {
                return Err(error(format!(
                    "value {xi} for state \"{}\" is not finite",
                    M::INFO.variables[s].name
                )));
            }
        }
        for (&(s, _), &xi) in self.states.iter().zip(x) {
            self.data.values[s] = xi;
        }
        self.data.freshness = Freshness::Stale;
        Ok(())
    }

    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> FmiResult {
        self.check_nx(x.len())?;
        self.prepare_read()?;
        let values = self.readable();
        if let Some(&(s, _)) = self.states.iter().find(|&&(s, _)| !values[s].is_finite()) {
            return Err(error(format!(
                "state \"{}\" is {}",
                M::INFO.variables[s].name,
                values[s]
            )));
        }
        for (&(s, _), xi) in self.states.iter().zip(x) {
            *xi = values[s];
        }
        Ok(())
    }

    pub fn get_nominals(&mut self, x: &mut [f64]) -> FmiResult {
        self.check_nx(x.len())?;
        for (&(s, _), xi) in self.states.iter().zip(x) {
            *xi = M::INFO.variables[s].nominal.unwrap_or(1.0);
        }
        Ok(())
    }

    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> FmiResult {
        self.check_nx(dx.len())?;
        self.prepare_read()?;
        let values = self.readable();
        for (&(_, d), dxi) in self.states.iter().zip(dx) {
            let x = values[d];
            if !x.is_finite() {
                return Err(error(format!(
                    "derivative \"{}\" is {x} at t = {}",
                    M::INFO.variables[d].name,
                    self.data.time
                )));
            }
            *dxi = x;
        }
        Ok(())
    }

    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> FmiResult {
        let n = M::INFO.event_indicators;
        if z.len() != n {
            return Err(error(format!(
                "ni = {}, but {} has {n} event indicators",
                z.len(),
                M::INFO.name
            )));
        }
        self.prepare_read()?;
        let (model, values) = self.readable_model()?;
        model.event_indicators(values, z);
        if z.iter().any(|x| !x.is_finite()) {
            return Err(error(format!(
                "an event indicator is not finite at t = {}",
                self.data.time
            )));
        }
        Ok(())
    }
}
