//! Optional sensor realism for the balance controller's inputs (section II-C), all off by default:
//!
//! - IMU noise: Gaussian white noise on tilt angles and rates, from a seeded generator (`noise.rs`,
//!   platform-independent and fixed by the seed), so runs are reproducible and `reset` replays
//!   the same noise;
//! - encoder resolution: wheel angles truncated to whole counts (counts per revolution), and wheel
//!   speeds to the resolution of one count per sample period (what a count-difference speed
//!   measurement can resolve);
//! - the complementary filter of eq. 1,
//!   `theta_f[n] = gamma (theta_f[n-1] + Ts omega_g[n]) + (1 - gamma) theta_a[n]`,
//!   gamma = N / (Ts + N): when on, the tilt comes from fusing the noisy gyro rate with an
//!   accelerometer tilt (true tilt plus the tilt noise) instead of the DMP's filtered angle;
//! - the window-3 moving average on the measured wheel speeds (Fig. 8).

use super::estimator::Measurements;
use super::noise::GaussianNoise;
use super::{non_negative, positive, ControlError};
use serde::{Deserialize, Serialize};

/// Eq. 1 for one angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComplementaryFilter {
    /// Filter time constant N [s].
    pub n: f64,
    /// Sample period Ts [s].
    pub ts: f64,
    memory: FilterMemory,
}

/// What a complementary filter remembers between samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FilterMemory {
    theta_f: f64,
    primed: bool,
}

impl ComplementaryFilter {
    /// A filter with time constant `n` and sample period `ts` (both > 0).
    pub fn new(n: f64, ts: f64) -> Result<Self, ControlError> {
        positive("complementary_filter.n", n)?;
        positive("complementary_filter.ts", ts)?;
        Ok(ComplementaryFilter {
            n,
            ts,
            memory: FilterMemory::default(),
        })
    }

    /// gamma of eq. 1.
    pub fn gamma(&self) -> f64 {
        self.n / (self.ts + self.n)
    }

    /// One sample: gyro rate [rad/s] and accelerometer tilt [rad] in, filtered tilt out. The
    /// first sample after `reset` starts at the accelerometer tilt.
    pub fn update(&mut self, gyro_rate: f64, accel_angle: f64) -> f64 {
        if !self.memory.primed {
            self.memory.theta_f = accel_angle;
            self.memory.primed = true;
            return self.memory.theta_f;
        }
        let g = self.gamma();
        self.memory.theta_f =
            g * (self.memory.theta_f + self.ts * gyro_rate) + (1.0 - g) * accel_angle;
        self.memory.theta_f
    }

    /// Forgets the filtered angle.
    pub fn reset(&mut self) {
        self.memory = FilterMemory::default();
    }
}

/// The mean of the last three samples (fewer right after `reset`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MovingAverage3 {
    buf: [f64; 3],
    len: usize,
    next: usize,
}

impl MovingAverage3 {
    /// One sample in, the window's mean out.
    pub fn update(&mut self, x: f64) -> f64 {
        self.buf[self.next] = x;
        self.next = (self.next + 1) % 3;
        self.len = (self.len + 1).min(3);
        self.buf[..self.len].iter().sum::<f64>() / self.len as f64
    }

    /// Empties the window.
    pub fn reset(&mut self) {
        *self = MovingAverage3::default();
    }

    /// Whether the window's bookkeeping is one `update` can leave (a window restored from an FMU
    /// state must be).
    pub fn is_valid(&self) -> bool {
        self.len <= 3 && self.next < 3
    }
}

/// Encoder angle truncated to whole counts (`counts_per_rev` > 0).
pub fn quantize_angle(angle: f64, counts_per_rev: f64) -> f64 {
    let step = std::f64::consts::TAU / counts_per_rev;
    (angle / step).floor() * step
}

/// Wheel speed rounded to the resolution of one count per sample period `ts`.
pub fn quantize_speed(speed: f64, counts_per_rev: f64, ts: f64) -> f64 {
    let step = std::f64::consts::TAU / counts_per_rev / ts;
    (speed / step).round() * step
}

/// Which realism effects are on. Zero switches an effect off; the default is all off.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorConfig {
    /// Standard deviation of the IMU tilt-angle noise [rad] (the DMP angle, or with the
    /// complementary filter on, the accelerometer tilt).
    pub theta_noise_std: f64,
    /// Standard deviation of the gyro rate noise [rad/s].
    pub omega_noise_std: f64,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Encoder counts per wheel revolution; 0 = ideal encoders.
    pub counts_per_rev: f64,
    /// Time constant N of the complementary filter (eq. 1) [s]; 0 = off (DMP angle used).
    pub complementary_n: f64,
    /// Window-3 moving average on the measured wheel speeds.
    pub speed_average: bool,
}

impl SensorConfig {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), ControlError> {
        non_negative("sensors.theta_noise_std", self.theta_noise_std)?;
        non_negative("sensors.omega_noise_std", self.omega_noise_std)?;
        non_negative("sensors.counts_per_rev", self.counts_per_rev)?;
        non_negative("sensors.complementary_n", self.complementary_n)
    }

    /// Whether every effect is off (measurements pass through unchanged).
    pub fn is_ideal(&self) -> bool {
        self.theta_noise_std == 0.0
            && self.omega_noise_std == 0.0
            && self.counts_per_rev == 0.0
            && self.complementary_n == 0.0
            && !self.speed_average
    }
}

/// The sensor chain applied to true measurements once per controller sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorModel {
    /// The effects and their settings.
    pub config: SensorConfig,
    /// Sample period [s] (the controller's).
    pub ts: f64,
    rng: GaussianNoise,
    filters: [ComplementaryFilter; 3],
    averages: [MovingAverage3; 3],
}

/// What the sensor chain remembers between samples: the noise stream, the filters' and the
/// averages' memories. All an FMU state carries of it (the settings come from the FMU's
/// parameters again when a state is restored).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorMemory {
    rng: GaussianNoise,
    filters: [FilterMemory; 3],
    averages: [MovingAverage3; 3],
}

impl SensorModel {
    /// A sensor chain sampled every `ts`.
    pub fn new(config: SensorConfig, ts: f64) -> Result<Self, ControlError> {
        config.validate()?;
        positive("sensors.ts", ts)?;
        // The filters exist even when off; N = 1 s is a placeholder replaced when on.
        let n = if config.complementary_n > 0.0 {
            config.complementary_n
        } else {
            1.0
        };
        let f = ComplementaryFilter::new(n, ts)?;
        Ok(SensorModel {
            rng: GaussianNoise::new(config.seed),
            config,
            ts,
            filters: [f.clone(), f.clone(), f],
            averages: Default::default(),
        })
    }

    /// One sample: true measurements in, what the controller sees out.
    pub fn apply(&mut self, truth: &Measurements) -> Measurements {
        let SensorConfig {
            theta_noise_std,
            omega_noise_std,
            counts_per_rev,
            complementary_n,
            speed_average,
            ..
        } = self.config;
        let mut m = *truth;
        for i in 0..3 {
            let omega = truth.omega[i] + self.noise(omega_noise_std);
            let theta = truth.theta[i] + self.noise(theta_noise_std);
            m.omega[i] = omega;
            if complementary_n > 0.0 {
                self.filters[i].n = complementary_n;
                m.theta[i] = self.filters[i].update(omega, theta);
            } else {
                m.theta[i] = theta;
            }
            if counts_per_rev > 0.0 {
                m.psi[i] = quantize_angle(truth.psi[i], counts_per_rev);
                m.psi_dot[i] = quantize_speed(truth.psi_dot[i], counts_per_rev, self.ts);
            }
            if speed_average {
                m.psi_dot[i] = self.averages[i].update(m.psi_dot[i]);
            }
        }
        m
    }

    fn noise(&mut self, std: f64) -> f64 {
        if std > 0.0 {
            std * self.rng.standard_normal()
        } else {
            0.0
        }
    }

    /// Back to the first sample: filters and averages emptied, the noise stream restarted from the
    /// seed (a reset run repeats the same noise).
    pub fn reset(&mut self) {
        self.rng = GaussianNoise::new(self.config.seed);
        for f in &mut self.filters {
            f.reset();
        }
        for a in &mut self.averages {
            a.reset();
        }
    }

    /// What the chain remembers of the past samples.
    pub fn memory(&self) -> SensorMemory {
        SensorMemory {
            rng: self.rng.clone(),
            filters: [0, 1, 2].map(|i| self.filters[i].memory),
            averages: self.averages.clone(),
        }
    }

    /// Continue from `memory` (of a chain with these settings); a moving-average window whose
    /// bookkeeping no sample can leave is refused.
    pub fn set_memory(&mut self, memory: SensorMemory) -> Result<(), ControlError> {
        if let Some(i) = memory.averages.iter().position(|a| !a.is_valid()) {
            return Err(ControlError::Memory(format!(
                "the speed average of wheel {} has an impossible window position",
                i + 1
            )));
        }
        self.rng = memory.rng;
        for (f, m) in self.filters.iter_mut().zip(memory.filters) {
            f.memory = m;
        }
        self.averages = memory.averages;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_by_default() {
        assert!(SensorConfig::default().is_ideal());
        let mut s = SensorModel::new(SensorConfig::default(), 0.008).unwrap();
        let m = Measurements {
            theta: [0.1, -0.2, 0.3],
            omega: [1.0, 2.0, 3.0],
            psi: [0.4, 0.5, 0.6],
            psi_dot: [7.0, 8.0, 9.0],
        };
        assert_eq!(s.apply(&m), m);
    }

    #[test]
    fn complementary_filter_fuses_gyro_and_accelerometer() {
        let mut f = ComplementaryFilter::new(0.1, 0.008).unwrap();
        // A constant tilt seen by the accelerometer with a zero gyro rate stays put.
        f.update(0.0, 0.05);
        assert!((f.update(0.0, 0.05) - 0.05).abs() < 1e-15);
        // A gyro bias with the accelerometer at 0 settles at gamma Ts bias / (1 - gamma) = N bias.
        let mut f = ComplementaryFilter::new(0.1, 0.008).unwrap();
        let mut th = f.update(0.01, 0.0);
        for _ in 0..2000 {
            th = f.update(0.01, 0.0);
        }
        assert!((th - 0.1 * 0.01).abs() < 1e-9, "{th}");
    }

    #[test]
    fn moving_average_of_three() {
        let mut a = MovingAverage3::default();
        assert_eq!(a.update(3.0), 3.0);
        assert_eq!(a.update(6.0), 4.5);
        assert_eq!(a.update(9.0), 6.0);
        assert_eq!(a.update(0.0), 5.0);
    }

    #[test]
    fn quantization() {
        let q = quantize_angle(1.0, 4000.0);
        let step = std::f64::consts::TAU / 4000.0;
        assert!(q <= 1.0 && 1.0 - q < step);
        assert!((quantize_angle(-0.5 * step, 4000.0) + step).abs() < 1e-15);
        let v = quantize_speed(3.3, 4000.0, 0.008);
        assert!((v - 3.3).abs() <= 0.5 * step / 0.008);
    }

    #[test]
    fn noise_is_seeded_and_reset_replays_it() {
        let cfg = SensorConfig {
            theta_noise_std: 0.01,
            omega_noise_std: 0.02,
            seed: 7,
            ..SensorConfig::default()
        };
        let mut a = SensorModel::new(cfg.clone(), 0.008).unwrap();
        let mut b = SensorModel::new(cfg.clone(), 0.008).unwrap();
        let m = Measurements::default();
        let first: Vec<_> = (0..100).map(|_| a.apply(&m)).collect();
        let again: Vec<_> = (0..100).map(|_| b.apply(&m)).collect();
        assert_eq!(first, again);
        a.reset();
        assert_eq!(a.apply(&m), first[0]);
        let other = SensorModel::new(SensorConfig { seed: 8, ..cfg }, 0.008)
            .unwrap()
            .apply(&m);
        assert_ne!(other, first[0]);
        // Sample standard deviation near the setting.
        let mut s = SensorModel::new(
            SensorConfig {
                theta_noise_std: 0.01,
                seed: 1,
                ..SensorConfig::default()
            },
            0.008,
        )
        .unwrap();
        let n = 20000;
        let var = (0..n).map(|_| s.apply(&m).theta[0].powi(2)).sum::<f64>() / n as f64;
        assert!((var.sqrt() - 0.01).abs() < 0.0005, "std {}", var.sqrt());
    }

    #[test]
    fn state_round_trips_through_serde() {
        let cfg = SensorConfig {
            theta_noise_std: 0.01,
            seed: 3,
            speed_average: true,
            ..SensorConfig::default()
        };
        let mut s = SensorModel::new(cfg, 0.008).unwrap();
        let m = Measurements::default();
        s.apply(&m);
        let json = serde_json::to_string(&s).unwrap();
        let mut t: SensorModel = serde_json::from_str(&json).unwrap();
        assert_eq!(s.apply(&m), t.apply(&m));
        assert!(SensorModel::new(
            SensorConfig {
                counts_per_rev: -1.0,
                ..SensorConfig::default()
            },
            0.008
        )
        .is_err());
    }
}
