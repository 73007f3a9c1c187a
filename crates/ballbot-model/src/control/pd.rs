//! The balancing PD controller of eq. 12-15 (the identification controller of section IV-A):
//! parallel PD with a first-order filtered derivative, C(s) = Kp + N Kd / (1 + N/s), discretized
//! with backward Euler (s = (1 - z^-1)/Ts):
//!
//! u[k] = (1/a0) u[k-1] + (b0/a0) e[k] + (b1/a0) e[k-1],
//! b0 = Kp (1 + N Ts) + N Kd,  b1 = -(Kp + N Kd),  a0 = 1 + N Ts.
//!
//! Sign: the error is e = theta - theta_ref (not theta_ref - theta). In our plant a positive
//! virtual wheel acceleration gives a negative body acceleration (B[1] < 0 in eq. 25), so leaning
//! forward (theta > 0) must produce a positive command: u = Kp theta + Kd omega (continuous
//! limit) gives theta'' = (14.24 - 2.70 Kp) theta - 2.70 Kd omega + ..., stable for Kp = 23,
//! Kd = 4; the opposite sign falls over (crates/ballbot-model/tests/planar/control_pd.rs).

use super::{non_negative, positive, ControlError};
use serde::{Deserialize, Serialize};

/// Eq. 14-15 for one vertical plane. Gains are plain fields (FMU parameters); the difference
/// equation's coefficients are computed from them at every sample so they never go stale.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PdController {
    /// Proportional gain Kp [rad/s2 per rad].
    pub kp: f64,
    /// Derivative gain Kd [rad/s2 per rad/s].
    pub kd: f64,
    /// Derivative filter coefficient N [1/s].
    pub n: f64,
    /// Sample period Ts [s].
    pub ts: f64,
    memory: PdMemory,
}

/// What the controller remembers between samples: all an FMU state carries of it (the settings
/// come from the FMU's parameters again when a state is restored).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PdMemory {
    u_prev: f64,
    e_prev: f64,
    primed: bool,
}

impl Default for PdController {
    /// The paper's gains: Kp = 23, Kd = 4, N = 300, Ts = 8 ms.
    fn default() -> Self {
        PdController::new(23.0, 4.0, 300.0, 0.008).expect("paper gains are valid")
    }
}

impl PdController {
    /// A PD controller; rejects negative or non-finite gains and a non-positive N or Ts.
    pub fn new(kp: f64, kd: f64, n: f64, ts: f64) -> Result<Self, ControlError> {
        let c = PdController {
            kp,
            kd,
            n,
            ts,
            memory: PdMemory::default(),
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the public fields (after an FMU changed them).
    pub fn validate(&self) -> Result<(), ControlError> {
        non_negative("pd.kp", self.kp)?;
        non_negative("pd.kd", self.kd)?;
        positive("pd.n", self.n)?;
        positive("pd.ts", self.ts)
    }

    /// The coefficients (b0, b1, a0) of eq. 15.
    pub fn coefficients(&self) -> (f64, f64, f64) {
        let nts = self.n * self.ts;
        let b0 = self.kp * (1.0 + nts) + self.n * self.kd;
        let b1 = -(self.kp + self.n * self.kd);
        (b0, b1, 1.0 + nts)
    }

    /// One sample with tilt `theta` and its reference: e = theta - theta_ref (see the module doc).
    /// Returns the virtual wheel acceleration [rad/s2].
    pub fn update(&mut self, theta_ref: f64, theta: f64) -> f64 {
        self.update_error(theta - theta_ref)
    }

    /// One sample of eq. 14 on a given error. The first sample after `reset` starts the recursion
    /// as if `e` had been constant before (u[-1] = Kp e, e[-1] = e), so switching the controller on
    /// gives u = Kp e instead of a derivative kick of (b0/a0) e.
    pub fn update_error(&mut self, e: f64) -> f64 {
        if !self.memory.primed {
            self.memory.u_prev = self.kp * e;
            self.memory.e_prev = e;
            self.memory.primed = true;
        }
        let (b0, b1, a0) = self.coefficients();
        let u = (self.memory.u_prev + b0 * e + b1 * self.memory.e_prev) / a0;
        self.memory.u_prev = u;
        self.memory.e_prev = e;
        u
    }

    /// Forgets the past samples.
    pub fn reset(&mut self) {
        self.memory = PdMemory::default();
    }

    /// What the controller remembers of the past samples.
    pub fn memory(&self) -> PdMemory {
        self.memory
    }

    /// Continue from `memory` (of a controller with these settings).
    pub fn set_memory(&mut self, memory: PdMemory) {
        self.memory = memory;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_of_eq_15() {
        let c = PdController::default();
        let (b0, b1, a0) = c.coefficients();
        // N Ts = 2.4: a0 = 3.4, b0 = 23 * 3.4 + 1200, b1 = -(23 + 1200).
        assert!((a0 - 3.4).abs() < 1e-12);
        assert!((b0 - 1278.2).abs() < 1e-9);
        assert!((b1 + 1223.0).abs() < 1e-9);
    }

    #[test]
    fn constant_error_gives_kp_e_and_ramp_gives_kd_slope() {
        let mut c = PdController::default();
        for _ in 0..50 {
            let u = c.update_error(0.1);
            assert!((u - 2.3).abs() < 1e-9, "u = {u}");
        }
        // A ramp e[k] = s k Ts: the filtered backward difference settles at exactly Kd s
        // (d (1 + N Ts) - d = N Kd s Ts), so u - Kp e -> Kd s.
        let mut c = PdController::default();
        let s = 0.5;
        let mut u = 0.0;
        let mut e = 0.0;
        for k in 0..400 {
            e = s * k as f64 * c.ts;
            u = c.update_error(e);
        }
        let derivative = u - c.kp * e;
        assert!(
            (derivative - c.kd * s).abs() < 1e-9,
            "derivative part {derivative} vs Kd s = {}",
            c.kd * s
        );
    }

    #[test]
    fn rejects_bad_gains() {
        let e = PdController::new(23.0, 4.0, 300.0, 0.0).unwrap_err();
        assert!(e.to_string().contains("pd.ts"), "{e}");
        assert!(PdController::new(f64::NAN, 4.0, 300.0, 0.008).is_err());
    }

    #[test]
    fn reset_forgets() {
        let mut a = PdController::default();
        let mut b = PdController::default();
        a.update_error(0.3);
        a.update_error(-0.2);
        a.reset();
        assert_eq!(a.update_error(0.05), b.update_error(0.05));
    }
}
