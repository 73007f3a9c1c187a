//! The Co-Simulation functions of an instance: fmi2DoStep and the status queries.
#![allow(non_upper_case_globals)]

use super::ffi::{
    fmi2DoStepStatus, fmi2LastSuccessfulTime, fmi2PendingStatus, fmi2Status, fmi2StatusKind,
    fmi2Terminated,
};
use super::instance::{discard, error, non_finite_of, FmiResult, Freshness, Instance};
use super::model::FmuModel;

/// Relative tolerance for "currentCommunicationPoint equals the instance's time".
pub const TIME_RTOL: f64 = 1e-9;

/// Whether two times agree within [`TIME_RTOL`] (relative to max(1, |t|)).
pub fn same_time(a: f64, b: f64) -> bool {
    // Non-finite times never agree (inf - inf is NaN, but inf == inf must not pass either).
    a.is_finite() && b.is_finite() && (a - b).abs() <= TIME_RTOL * a.abs().max(b.abs()).max(1.0)
}

fn kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        fmi2DoStepStatus => "fmi2DoStepStatus".into(),
        fmi2PendingStatus => "fmi2PendingStatus".into(),
        fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".into(),
        fmi2Terminated => "fmi2Terminated".into(),
        k => format!("unknown status kind {k}"),
    }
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
                    self.version.setup_call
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

    pub fn get_status(&self, kind: fmi2StatusKind) -> FmiResult<fmi2Status> {
        match kind {
            // Steps are synchronous: the last one, if it returned at all, returned fmi2OK.
            fmi2DoStepStatus => Ok(fmi2Status::fmi2OK),
            k => Err(discard(format!(
                "fmi2GetStatus: {} has no fmi2Status value",
                kind_name(k)
            ))),
        }
    }

    pub fn get_real_status(&self, kind: fmi2StatusKind) -> FmiResult<f64> {
        match kind {
            fmi2LastSuccessfulTime => Ok(self.data.last_successful_time),
            k => Err(discard(format!(
                "fmi2GetRealStatus: {} has no Real value",
                kind_name(k)
            ))),
        }
    }

    pub fn get_integer_status(&self, kind: fmi2StatusKind) -> FmiResult<i32> {
        Err(discard(format!(
            "fmi2GetIntegerStatus: {} has no Integer value",
            kind_name(kind)
        )))
    }

    pub fn get_boolean_status(&self, kind: fmi2StatusKind) -> FmiResult<bool> {
        match kind {
            // The model never asks to stop the simulation.
            fmi2Terminated => Ok(false),
            k => Err(discard(format!(
                "fmi2GetBooleanStatus: {} has no Boolean value",
                kind_name(k)
            ))),
        }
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
