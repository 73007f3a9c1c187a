//! Two-loop position control of Fig. 25/27: an outer PD on the position error gives a tilt
//! reference, saturated at +-6 deg; an inner LQR K = [-18.07, -2.5, 0, 0] balances around it:
//!
//! y_f        = optional low-pass of the position reference (Fig. 27): two first-order stages
//!              with time constant tau each (critically damped), so that the filtered reference
//!              and its rate both start smoothly,
//! e          = y_f - pos,  e_dot = y_f_dot - vel,
//! theta_ref  = sat(Kp e + Kd e_dot, +-tilt_limit),
//! u          = -K (x - [theta_ref, 0, 0, 0]).
//!
//! Sign: theta_ref = +(Kp e + Kd e_dot). A positive position error must lean the body forward
//! (positive theta), the same direction the plain LQR takes: its position gain -3.53 acts like a
//! tilt reference of +0.195 rad per metre of error. crates/ballbot-model/tests/planar/control_two_loop.rs checks that a
//! positive step moves the robot forward to the target.
//!
//! The derivative: e_dot uses the measured ball velocity (from the encoders, eq. 10-11) instead of
//! differencing the position, so no derivative filter is needed and no encoder quantization is
//! amplified; the reference's rate comes from the low-pass filter itself, y_f_dot = (y_1 - y_f)/tau,
//! which is the exact derivative of the filtered reference. A single first-order stage would not
//! do: its rate jumps to r/tau at a step, and Kd r/tau (4.5 deg for 0.5 m and tau = 0.4 s) is as
//! large a tilt reference as the unfiltered step gives, so the filter would not reduce the tilt. Without the filter (tau = 0) the
//! reference rate is the backward difference of the raw reference: a step gives one sample with a
//! large rate, which the saturation clips to 6 deg, as in Fig. 26a.
//!
//! Default tau = 0.4 s, chosen with the 0.5 m step of Fig. 28. On the ideal loop (nonlinear plant,
//! RK4 at 1 ms, this controller at 8 ms applied directly):
//!
//! | tau [s] | peak tilt reference [deg] | peak tilt [deg] | 5 % settling [s] |
//! |---|---|---|---|
//! | 0 (off) | 4.89 | 7.08 | 3.21 |
//! | 0.3 | 4.10 | 5.94 | 3.43 |
//! | 0.4 | 3.36 | 4.77 | 3.74 |
//! | 0.6 | 2.50 | 3.33 | 4.44 |
//! | 0.8 | 2.04 | 2.51 | 5.23 |
//!
//! Through the whole FMU chain (estimator with eq. 10-11, integration, J^-1, speed loops) the tilt
//! is a little larger: 6.18 deg at 0.3 s, 4.94 deg at 0.4 s, 4.06 deg at 0.5 s. 0.4 s is the
//! shortest round value that keeps the body inside the 6 deg of the saturation there, with the
//! settling (3.7 s to 5 %) nearest the 3 s of Fig. 28; longer tau trades tilt for time.

use super::{finite, non_negative, positive, saturate, ControlError};
use serde::{Deserialize, Serialize};

/// The paper's inner-loop gain (section V-C).
pub const PAPER_K_INNER: [f64; 4] = [-18.07, -2.5, 0.0, 0.0];

/// Outer PD and inner LQR for one vertical plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TwoLoop {
    /// Inner LQR gain on [theta - theta_ref, omega, pos, vel].
    pub k_inner: [f64; 4],
    /// Outer proportional gain [rad per m].
    pub kp: f64,
    /// Outer derivative gain [rad per m/s].
    pub kd: f64,
    /// Saturation of the tilt reference [rad].
    pub tilt_limit: f64,
    /// Time constant of the position-reference low-pass [s]; 0 switches the filter off.
    pub ref_tau: f64,
    /// Sample period [s].
    pub ts: f64,
    memory: TwoLoopMemory,
}

/// What the controller remembers between samples: all an FMU state carries of it (the settings
/// come from the FMU's parameters again when a state is restored).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TwoLoopMemory {
    y_f: f64,
    /// First stage of the reference filter.
    y_1: f64,
    r_prev: f64,
    tilt_ref: f64,
    primed: bool,
}

impl Default for TwoLoop {
    /// The paper's gains, +-6 deg, 8 ms, the reference low-pass on with tau = 0.4 s.
    fn default() -> Self {
        TwoLoop::new(
            PAPER_K_INNER,
            0.159,
            0.0628,
            std::f64::consts::PI / 30.0,
            0.4,
            0.008,
        )
        .expect("paper gains are valid")
    }
}

impl TwoLoop {
    /// A two-loop controller; `ref_tau = 0` disables the reference low-pass.
    pub fn new(
        k_inner: [f64; 4],
        kp: f64,
        kd: f64,
        tilt_limit: f64,
        ref_tau: f64,
        ts: f64,
    ) -> Result<Self, ControlError> {
        let c = TwoLoop {
            k_inner,
            kp,
            kd,
            tilt_limit,
            ref_tau,
            ts,
            memory: TwoLoopMemory::default(),
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the public fields.
    pub fn validate(&self) -> Result<(), ControlError> {
        for v in self.k_inner {
            finite("two_loop.k_inner", v)?;
        }
        finite("two_loop.kp", self.kp)?;
        finite("two_loop.kd", self.kd)?;
        positive("two_loop.tilt_limit", self.tilt_limit)?;
        non_negative("two_loop.ref_tau", self.ref_tau)?;
        positive("two_loop.ts", self.ts)
    }

    /// One sample: position reference `pos_ref` [m] and the plane's state
    /// [theta, omega, pos, vel]; returns the virtual wheel acceleration [rad/s2].
    ///
    /// The first sample after `reset` starts the filter at the current position (a robot switched
    /// on away from the origin does not jump) and with no reference rate.
    pub fn update(&mut self, pos_ref: f64, x: &[f64; 4]) -> f64 {
        if !self.memory.primed {
            self.memory.y_f = x[2];
            self.memory.y_1 = x[2];
            self.memory.r_prev = pos_ref;
            self.memory.primed = true;
        }
        let (y_f, y_f_dot) = if self.ref_tau > 0.0 {
            (
                self.memory.y_f,
                (self.memory.y_1 - self.memory.y_f) / self.ref_tau,
            )
        } else {
            (pos_ref, (pos_ref - self.memory.r_prev) / self.ts)
        };
        let e = y_f - x[2];
        let e_dot = y_f_dot - x[3];
        self.memory.tilt_ref = saturate(self.kp * e + self.kd * e_dot, self.tilt_limit);
        let dx = [x[0] - self.memory.tilt_ref, x[1], x[2], x[3]];
        let u = -(0..4).map(|i| self.k_inner[i] * dx[i]).sum::<f64>();

        // Two first-order stages tau y_1' = r - y_1, tau y_f' = y_1 - y_f, discretized exactly for
        // a reference held over the sample (the second stage sees y_1 as an exponential).
        if self.ref_tau > 0.0 {
            let a = (-self.ts / self.ref_tau).exp();
            let h = self.ts / self.ref_tau;
            let (d1, df) = (self.memory.y_1 - pos_ref, self.memory.y_f - pos_ref);
            self.memory.y_1 = pos_ref + d1 * a;
            self.memory.y_f = pos_ref + (df + h * d1) * a;
        }
        self.memory.r_prev = pos_ref;
        u
    }

    /// The tilt reference of the last sample [rad] (for logging).
    pub fn tilt_ref(&self) -> f64 {
        self.memory.tilt_ref
    }

    /// The filtered position reference that the next sample will use [m].
    pub fn filtered_ref(&self) -> f64 {
        self.memory.y_f
    }

    /// Forgets the filter state and the previous reference.
    pub fn reset(&mut self) {
        self.memory = TwoLoopMemory::default();
    }

    /// What the controller remembers of the past samples.
    pub fn memory(&self) -> TwoLoopMemory {
        self.memory
    }

    /// Continue from `memory` (of a controller with these settings).
    pub fn set_memory(&mut self, memory: TwoLoopMemory) {
        self.memory = memory;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilt_reference_sign_and_saturation() {
        let mut c = TwoLoop::default();
        c.update(0.0, &[0.0; 4]);
        // The two-stage filter starts with zero rate: the first sample after the step leans not
        // at all, then the reference grows and saturates.
        c.update(10.0, &[0.0; 4]);
        assert_eq!(c.tilt_ref(), 0.0);
        for _ in 0..50 {
            c.update(10.0, &[0.0; 4]);
        }
        assert!((c.tilt_ref() - c.tilt_limit).abs() < 1e-15);
        c.reset();
        c.update(0.0, &[0.0; 4]);
        for _ in 0..50 {
            c.update(-10.0, &[0.0; 4]);
        }
        assert!((c.tilt_ref() + c.tilt_limit).abs() < 1e-15);
    }

    #[test]
    fn filter_converges_to_the_reference() {
        let mut c = TwoLoop::default();
        c.update(0.0, &[0.0; 4]);
        for _ in 0..1000 {
            c.update(0.5, &[0.0; 4]);
        }
        assert!((c.filtered_ref() - 0.5).abs() < 1e-6);
    }

    #[test]
    fn unfiltered_step_kicks_once() {
        let mut c = TwoLoop::new(PAPER_K_INNER, 0.159, 0.0628, 0.1, 0.0, 0.008).unwrap();
        c.update(0.0, &[0.0; 4]);
        c.update(0.5, &[0.0; 4]);
        assert_eq!(c.tilt_ref(), 0.1);
        c.update(0.5, &[0.0; 4]);
        assert!((c.tilt_ref() - 0.159 * 0.5).abs() < 1e-12);
    }

    #[test]
    fn rejects_negative_tau() {
        let e = TwoLoop::new(PAPER_K_INNER, 0.1, 0.1, 0.1, -1.0, 0.008).unwrap_err();
        assert!(e.to_string().contains("ref_tau"));
    }
}
