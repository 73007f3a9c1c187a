//! The Co-Simulation functions of an instance: the step. (FMI 2.0's status queries are FMI 2.0's
//! alone: fmi2/entry/co_simulation.rs.)

use super::instance::{non_finite_of, Freshness, Instance};
use super::status::{error, FmiResult};
use super::version::Operation;
use crate::model::FmuModel;

/// Relative tolerance for "currentCommunicationPoint equals the instance's time".
pub const TIME_RTOL: f64 = 1e-9;

/// Whether two times agree within [`TIME_RTOL`] (relative to max(1, |t|)).
pub fn same_time(a: f64, b: f64) -> bool {
    // Non-finite times never agree (inf - inf is NaN, but inf == inf must not pass either).
    a.is_finite() && b.is_finite() && (a - b).abs() <= TIME_RTOL * a.abs().max(b.abs()).max(1.0)
}

impl<M: FmuModel> Instance<M> {
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        if !(h > 0.0 && h.is_finite()) {
            return Err(error(format!(
                "communicationStepSize = {h} must be > 0 and finite"
            )));
        }
        if !t.is_finite() {
            return Err(error(format!(
                "currentCommunicationPoint = {t} is not finite"
            )));
        }
        if let Some(t1) = self.data.stop_time {
            if t + h > t1 && !same_time(t + h, t1) {
                return Err(error(format!(
                    "the step from t = {t} to {} passes the stopTime {t1} given in {}",
                    t + h,
                    (self.version.function)(Operation::SetupExperiment)
                )));
            }
        }
        if !same_time(t, self.data.time) {
            return Err(error(format!(
                "currentCommunicationPoint = {t} differs from the instance's time {}",
                self.data.time
            )));
        }
        if !M::INFO.variable_step {
            if let Some(h0) = self.data.last_step {
                if !same_time(h, h0) {
                    return Err(error(format!(
                        "communicationStepSize = {h} differs from the previous {h0}, and {} cannot \
                         handle a variable communication step size",
                        M::INFO.name
                    )));
                }
            }
        }
        let c = &mut self.data;
        Self::model_of(&mut c.model, self.version)?
            .do_step(&mut c.values, t, h)
            .map_err(error)?;
        if let Some((name, x)) = non_finite_of::<M>(&c.values, &self.computed) {
            return Err(error(format!(
                "\"{name}\" became {x} in the step from t = {t} to {}",
                t + h
            )));
        }
        // The step leaves outputs and derivatives to be computed when they are read.
        c.freshness = Freshness::Stale;
        c.time = t + h;
        c.last_successful_time = c.time;
        c.last_step = Some(h);
        Ok(())
    }

    /// Where the last step ended (fmi2LastSuccessfulTime, fmi3DoStep's lastSuccessfulTime).
    pub fn last_successful_time(&self) -> f64 {
        self.data.last_successful_time
    }
}

#[cfg(test)]
mod tests {
    use super::same_time;

    #[test]
    fn time_tolerance_is_relative() {
        assert!(same_time(1000.0, 1000.0 + 1e-7));
        assert!(!same_time(1000.0, 1000.0 + 1e-5));
        assert!(same_time(0.0, 1e-10));
        assert!(!same_time(0.0, 1e-8));
        assert!(!same_time(f64::INFINITY, f64::INFINITY));
        assert!(!same_time(f64::NAN, 0.0));
    }
}
