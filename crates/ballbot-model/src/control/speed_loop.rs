//! One low-level motor speed loop (section II-B, Fig. 6), discrete at Ts = 1 ms, modelled as the
//! stepper drive it stands for: a speed-profile generator whose commanded speed s follows the
//! reference with a first-order response, limited in acceleration and speed, and whose output is
//! the profile's acceleration, the plant input psi_ddot:
//!
//! r_c    = sat(psi_dot_ref, speed_limit)
//! a_p    = sat((r_c - s) (1 - exp(-Ts/tau)) / Ts, accel_limit)
//! out    = sat(a_p + k_meas (s - psi_dot_meas), accel_limit)
//! s     <- s + Ts a_p
//!
//! With accelerations held over the sample (zero-order hold), s is exactly the wheel speed the
//! drive commands, and without the limits it is the sampled first-order step response
//! (tau = 5 ms: 2 % in 4 tau = 20 ms, Fig. 6).
//!
//! Why the measured speed is (by default) not fed back: in the identified model (eq. 4-5,
//! G_x = 8.44) psi_ddot is the balance controller's commanded acceleration, which G absorbed the
//! real stepper's speed loop into. In the model a commanded virtual acceleration a moves the
//! wheel kinematically at c^T M^-1 Q G_x a = 19.5 a (c = [1/r_w, -r_k/r_w] on [y'', theta'']).
//! A tight loop on the measured wheel speed would force the model's wheel to the commanded speed,
//! i.e. divide the effective balance gain by ~19.5, and the robot falls. The correction gain
//! k_meas is there for plants whose wheels do follow their commands; with the LQR of eq. 27 at
//! 125 Hz the loop is unstable for k_meas above about 0.23 1/s (crates/ballbot-model/tests/planar/control_speed_loop.rs finds
//! the bound by linear analysis and shows the fall in simulation), so the default is 0.
//!
//! Default limits (the paper gives none): 2000 rad/s2 lets a 10 rad/s step settle unlimited in
//! 20 ms; 100 rad/s (about 950 rpm) is a typical stepper's top speed.

use super::{finite, positive, saturate, ControlError};
use serde::{Deserialize, Serialize};

/// A speed-profile generator with optional measured-speed correction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedLoop {
    /// Sample period [s].
    pub ts: f64,
    /// Time constant of the speed profile's first-order response [s].
    pub tau: f64,
    /// Acceleration limit of the profile and of the output [rad/s2].
    pub accel_limit: f64,
    /// Speed limit of the profile [rad/s].
    pub speed_limit: f64,
    /// Gain of the correction on the measured speed [1/s]; 0 (default) disables it.
    pub k_meas: f64,
    memory: SpeedLoopMemory,
    #[serde(skip)]
    gain: ProfileGain,
}

/// What the loop remembers between samples (the profile's speed): all an FMU state carries of
/// it (the settings come from the FMU's parameters again when a state is restored).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SpeedLoopMemory {
    speed: f64,
}

/// The profile's gain (1 - exp(-Ts/tau)) / Ts for the (Ts, tau) it was worked out for: it is
/// the same at every sample, and the exponential cost as much as the rest of the loop. A cache,
/// so not part of the loop's value (equality, FMU states).
#[derive(Clone, Copy, Debug, Default)]
struct ProfileGain(Option<(f64, f64, f64)>);

impl PartialEq for ProfileGain {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl ProfileGain {
    fn of(&mut self, ts: f64, tau: f64) -> f64 {
        match self.0 {
            Some((t, u, g)) if t.to_bits() == ts.to_bits() && u.to_bits() == tau.to_bits() => g,
            _ => {
                let g = -(-ts / tau).exp_m1() / ts;
                self.0 = Some((ts, tau, g));
                g
            }
        }
    }
}

impl Default for SpeedLoop {
    /// Ts = 1 ms, tau = 5 ms, 2000 rad/s2, 100 rad/s, no measured-speed correction.
    fn default() -> Self {
        SpeedLoop::new(0.001, 0.005, 2000.0, 100.0, 0.0).expect("defaults are valid")
    }
}

impl SpeedLoop {
    /// A speed loop; the period, time constant and limits must be positive, k_meas finite.
    pub fn new(
        ts: f64,
        tau: f64,
        accel_limit: f64,
        speed_limit: f64,
        k_meas: f64,
    ) -> Result<Self, ControlError> {
        let c = SpeedLoop {
            ts,
            tau,
            accel_limit,
            speed_limit,
            k_meas,
            memory: SpeedLoopMemory::default(),
            gain: ProfileGain::default(),
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the public fields.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("speed_loop.ts", self.ts)?;
        positive("speed_loop.tau", self.tau)?;
        positive("speed_loop.accel_limit", self.accel_limit)?;
        positive("speed_loop.speed_limit", self.speed_limit)?;
        finite("speed_loop.k_meas", self.k_meas)
    }

    /// One sample: speed reference and measured wheel speed [rad/s] in, wheel angular
    /// acceleration command [rad/s2] out (to hold over the next `ts`).
    pub fn update(&mut self, psi_dot_ref: f64, psi_dot_meas: f64) -> f64 {
        let r = saturate(psi_dot_ref, self.speed_limit);
        let gain = self.gain.of(self.ts, self.tau);
        let a_profile = saturate((r - self.memory.speed) * gain, self.accel_limit);
        let out = saturate(
            a_profile + self.k_meas * (self.memory.speed - psi_dot_meas),
            self.accel_limit,
        );
        self.memory.speed += self.ts * a_profile;
        out
    }

    /// The profile's commanded speed after the last sample [rad/s].
    pub fn profile_speed(&self) -> f64 {
        self.memory.speed
    }

    /// Back to standstill (the drive's profile starts at zero speed).
    pub fn reset(&mut self) {
        self.memory.speed = 0.0;
    }

    /// Restarts the profile at `speed` [rad/s], for a drive already turning.
    pub fn reset_to(&mut self, speed: f64) {
        self.memory.speed = speed;
    }

    /// What the loop remembers of the past samples.
    pub fn memory(&self) -> SpeedLoopMemory {
        self.memory
    }

    /// Continue from `memory` (of a loop with these settings).
    pub fn set_memory(&mut self, memory: SpeedLoopMemory) {
        self.memory = memory;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples until the profile speed stays within 2 % of a step to `target`.
    fn settling_samples(c: &mut SpeedLoop, target: f64) -> usize {
        let mut last_out = 0;
        for k in 1..=1000 {
            c.update(target, 0.0);
            if (c.profile_speed() - target).abs() > 0.02 * target.abs() {
                last_out = k;
            }
        }
        last_out + 1
    }

    #[test]
    fn step_settles_in_about_20_ms() {
        let mut c = SpeedLoop::default();
        let n = settling_samples(&mut c, 10.0);
        // 4 tau = 20 ms for a first-order response; the sampled profile reaches 2 % at k = 20.
        assert!((18..=22).contains(&n), "settled after {n} ms");
    }

    #[test]
    fn large_steps_are_acceleration_and_speed_limited() {
        let mut c = SpeedLoop::default();
        let a = c.update(80.0, 0.0);
        assert_eq!(a, c.accel_limit);
        // A ramp at 2000 rad/s2 needs 40 ms to 80 rad/s: slower than 20 ms.
        let n = settling_samples(&mut SpeedLoop::default(), 80.0);
        assert!(n > 40, "settled after {n} ms");
        let mut c = SpeedLoop::default();
        for _ in 0..500 {
            c.update(500.0, 0.0);
        }
        assert!((c.profile_speed() - c.speed_limit).abs() < 1e-6);
    }

    #[test]
    fn output_is_the_profile_acceleration() {
        let mut c = SpeedLoop::default();
        let mut speed = 0.0;
        for k in 0..100 {
            let r = if k < 50 { 5.0 } else { -3.0 };
            speed += c.ts * c.update(r, 0.0);
            assert!((speed - c.profile_speed()).abs() < 1e-12);
        }
    }

    #[test]
    fn measured_speed_correction() {
        let mut c = SpeedLoop::new(0.001, 0.005, 2000.0, 100.0, 50.0).unwrap();
        // At rest with the wheel measured at 1 rad/s, the correction brakes it.
        assert!((c.update(0.0, 1.0) + 50.0).abs() < 1e-12);
        assert!(SpeedLoop::new(0.001, 0.0, 1.0, 1.0, 0.0).is_err());
    }
}
