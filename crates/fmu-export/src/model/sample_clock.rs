//! The sample clock of a sampled model ([`Sampled`](crate::Sampled)): sample k happens at exactly
//! `t0 + k * period` (integer counting, no accumulated drift), in Co-Simulation for every sample in
//! `[t, t + h)` of a communication step (inputs held at their values at `t`) and in Model
//! Exchange as a time event.

use crate::{check_work, ModelResult, MAX_WORK_PER_CALL};
use serde::{Deserialize, Serialize};

/// Integer sample counter of a periodic controller.
#[derive(Clone, Debug, PartialEq)]
pub struct SampleClock {
    t0: f64,
    period: f64,
    next: u64,
}

/// Where a clock stands: its first sample and the number of the next one. What an FMU state
/// carries of a clock; the period comes from the model's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClockPosition {
    t0: f64,
    next: u64,
}

impl SampleClock {
    /// A clock whose first sample is at `t0`.
    pub fn new(t0: f64, period: f64) -> SampleClock {
        SampleClock {
            t0,
            period,
            next: 0,
        }
    }

    /// Time of the next sample.
    pub fn next_time(&self) -> f64 {
        self.t0 + self.next as f64 * self.period
    }

    /// Half-open test `time < t` with a tolerance of 1e-9 periods, so that a communication point
    /// computed by the importer as a sum of steps still meets the sample at that time.
    fn before(&self, time: f64, t: f64) -> bool {
        time < t - 1e-9 * self.period
    }

    /// Calls `sample(k, t_k)` for every sample due in `[t, t + h)`, in order; refuses (before
    /// taking any) a step that holds more samples than one call may take.
    pub fn run_step(&mut self, t: f64, h: f64, mut sample: impl FnMut(u64, f64)) -> ModelResult {
        self.check_work(t + h, "take shorter communication steps")?;
        while self.before(self.next_time(), t + h) {
            sample(self.next, self.next_time());
            self.next += 1;
        }
        Ok(())
    }

    /// Model Exchange event at `t`: calls `sample` if the next sample is due (at or before `t`).
    /// Returns the time of the following sample (the FMU's next time event).
    pub fn run_event(&mut self, t: f64, mut sample: impl FnMut(u64, f64)) -> ModelResult<f64> {
        self.check_work(t, "stop at every time event the FMU announces")?;
        while !self.before(t, self.next_time()) {
            sample(self.next, self.next_time());
            self.next += 1;
        }
        Ok(self.next_time())
    }

    /// The samples due up to `t_end` must fit into one call ([`MAX_WORK_PER_CALL`]).
    #[inline]
    fn check_work(&self, t_end: f64, remedy: &str) -> ModelResult {
        let periods = (t_end - self.next_time()) / self.period;
        // ceil(p) <= MAX exactly when p <= MAX (a whole number): the usual case needs no ceil.
        if periods <= MAX_WORK_PER_CALL as f64 {
            return Ok(());
        }
        let due = periods.ceil().max(0.0);
        check_work(due, || {
            (
                format!("samples of period {} s", self.period),
                format!("{remedy} (at most {MAX_WORK_PER_CALL} samples each)"),
            )
        })
    }

    /// Where the clock stands.
    pub fn position(&self) -> ClockPosition {
        ClockPosition {
            t0: self.t0,
            next: self.next,
        }
    }

    /// The clock at `position` with `period`, restored from an FMU state at the instance's
    /// `time`: its next sample must lie within one period of `time`, as every step and event
    /// leaves it.
    pub fn restored(position: ClockPosition, period: f64, time: f64) -> ModelResult<SampleClock> {
        let clock = SampleClock {
            t0: position.t0,
            period,
            next: position.next,
        };
        let lag = clock.next_time() - time;
        let tol = 1e-6 * period;
        if !(-tol..=period + tol).contains(&lag) {
            return Err(format!(
                "sample clock (next sample at {} s) does not fit sample_period = {period} s at t = {time}",
                clock.next_time()
            ));
        }
        Ok(clock)
    }
}

#[cfg(test)]
mod tests {
    use super::SampleClock;

    #[test]
    fn samples_once_per_period_without_drift() {
        let mut c = SampleClock::new(0.0, 0.008);
        let mut times = Vec::new();
        // 1 ms communication steps accumulated the way many importers do (t += h).
        let mut t = 0.0;
        for _ in 0..8000 {
            c.run_step(t, 0.001, |_, tk| times.push(tk)).unwrap();
            t += 0.001;
        }
        assert_eq!(times.len(), 1000);
        assert_eq!(times[999], 999.0 * 0.008);
    }

    #[test]
    fn long_steps_take_every_sample_inside() {
        let mut c = SampleClock::new(0.0, 0.001);
        let mut n = 0;
        c.run_step(0.0, 0.008, |_, _| n += 1).unwrap();
        assert_eq!(n, 8);
        assert_eq!(c.next_time(), 0.008);
    }

    #[test]
    fn events_fire_at_sample_times() {
        let mut c = SampleClock::new(0.0, 0.008);
        let mut n = 0;
        assert_eq!(c.run_event(0.0, |_, _| n += 1).unwrap(), 0.008);
        assert_eq!(c.run_event(0.004, |_, _| n += 1).unwrap(), 0.008);
        assert_eq!(n, 1);
        assert!((c.run_event(0.008, |_, _| n += 1).unwrap() - 0.016).abs() < 1e-15);
        assert_eq!(n, 2);
    }

    #[test]
    fn too_many_samples_in_one_call_are_refused_before_any_is_taken() {
        let mut c = SampleClock::new(0.0, 1e-3);
        let mut n = 0;
        let e = c.run_step(0.0, 1e6, |_, _| n += 1).unwrap_err();
        assert!(e.contains("more than the limit"), "{e}");
        assert_eq!(n, 0);
        assert!(c.run_event(1e12, |_, _| n += 1).is_err());
        assert_eq!(n, 0);
        // Half the limit is fine.
        c.run_step(0.0, 500.0, |_, _| n += 1).unwrap();
        assert_eq!(n, 500_000);
    }
}
