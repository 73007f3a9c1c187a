//! The identification experiments of section IV-B, simulated in Rust: the ballbot balanced by the
//! PD controller of eq. 12-15 at 125 Hz while a multisine is added to the controller output, the
//! virtual wheel acceleration (Fig. 16, yz- or xz-plane), or drives the heading input (Fig. 17-18).
//!
//! Heading: the paper identifies the xy-plane "in open-loop while the ballbot is balanced in
//! closed-loop", so by default the multisine alone drives psi_ddot_z and the heading drifts freely
//! (the estimator fits each segment's initial state, so the drift costs nothing).
//! [`HeadingMode::Controlled`] instead adds it on top of the heading LQR (section V-D), as it would be
//! with the BalanceController FMU, whose heading loop always runs.
//!
//! The record is a [`Recording`] with the plant FMU's variable names: row k holds the time t_k, the
//! omni-wheel accelerations `psi_ddot_1..3` applied over [t_k, t_k+1) (the measured input), the
//! excitation `excitation_x/y/z` (virtual, for reference), and the measurements taken at t_k:
//! `theta_*`, `omega_*` (IMU) and `psi_1..3`, `psi_dot_1..3` (encoders), through the controller's
//! sensor model `control::sensors::SensorModel` (seeded Gaussian IMU noise, angles truncated to
//! whole encoder counts, speeds to one count per sample). The controller sees the same measurements.
//!
//! [`ExperimentSource`] is the seam where the FMU co-simulation master can replace this simulation.

use crate::IdentError;
use std::convert::Infallible;

use crate::multisine::{Multisine, Phases};
use crate::plane::PlaneModel;
use ballbot_model::control::estimator::Measurements;
use ballbot_model::control::heading::HeadingController;
use ballbot_model::control::pd::PdController;
use ballbot_model::control::sensors::{SensorConfig, SensorModel};
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::kinematics::{wheel_angles, wheel_jacobian_inv, wheel_speeds};
use ballbot_model::model::state::idx;
use ballbot_model::model::{Inputs, Params, StateVector, N_STATES};
use ballbot_model::sim::Rk4;
use ballbot_record::Recording;
use nalgebra::Vector3;

/// Sensor imperfections of a simulated experiment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorNoise {
    /// Standard deviation of the IMU angles [rad].
    pub angle_std: f64,
    /// Standard deviation of the IMU rates [rad/s].
    pub rate_std: f64,
    /// Encoder resolution [counts per wheel revolution]; `None` for exact angles and speeds.
    pub encoder_counts: Option<u32>,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl SensorNoise {
    /// No noise, exact encoders.
    pub fn none() -> Self {
        SensorNoise {
            angle_std: 0.0,
            rate_std: 0.0,
            encoder_counts: None,
            seed: 0,
        }
    }

    /// The test's "realistic" level: 0.05 deg on the IMU angles, 0.1 deg/s on the rates (an MPU6050
    /// gyro over a 125 Hz band), 2048-count quadrature encoders.
    pub fn realistic(seed: u64) -> Self {
        SensorNoise {
            angle_std: 0.05f64.to_radians(),
            rate_std: 0.1f64.to_radians(),
            encoder_counts: Some(2048),
            seed,
        }
    }

    fn check(&self) -> Result<(), IdentError> {
        for (name, v) in [("angle_std", self.angle_std), ("rate_std", self.rate_std)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(IdentError::Options(format!(
                    "sensor noise {name} = {v} must be finite and >= 0"
                )));
            }
        }
        if self.encoder_counts == Some(0) {
            return Err(IdentError::Options(
                "sensor noise encoder_counts must be > 0".into(),
            ));
        }
        Ok(())
    }
}

/// How the heading input is driven during the experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadingMode {
    /// Multisine only (the paper's Fig. 18).
    OpenLoop,
    /// Multisine on top of the heading LQR.
    Controlled,
}

/// One experiment: which plane the multisine excites and how everything else is set.
#[derive(Clone, Debug, PartialEq)]
pub struct ExperimentConfig {
    pub plane: PlaneModel,
    /// The excitation; its sampling frequency is the controller's (125 Hz in the paper).
    pub excitation: Multisine,
    /// Record length in whole excitation periods.
    pub periods: usize,
    pub noise: SensorNoise,
    /// PD gains Kp, Kd, N of eq. 13 (the paper's 23, 4, 300), used in both vertical planes.
    pub pd: [f64; 3],
    pub heading: HeadingMode,
    /// RK4 steps per sample of the plant integration.
    pub substeps: usize,
}

/// Default per-sine excitation amplitudes [rad/s2]: about +-1.5 deg of tilt in the vertical planes
/// (the paper's Fig. 14 stays within +-1.25 deg) and a heading swing of some 10 deg per component.
pub const VERTICAL_AMPLITUDE: f64 = 0.2;
pub const HEADING_AMPLITUDE: f64 = 1.0;

impl ExperimentConfig {
    /// Samples of the record: whole excitation periods, at least one and at most an hour of
    /// 2 s periods (beyond any identification record; more is a typo, and would overflow).
    pub fn samples(&self) -> Result<usize, IdentError> {
        const MAX_PERIODS: usize = 1800;
        if !(1..=MAX_PERIODS).contains(&self.periods) {
            return Err(IdentError::Options(format!(
                "experiment: periods = {} must be in 1..={MAX_PERIODS}",
                self.periods
            )));
        }
        Ok(self.excitation.period * self.periods)
    }

    /// The paper's experiment for `plane`: four random-phase sines over 0.5-2 Hz at 125 Hz (phases
    /// from `excitation_seed`), `periods` periods of 2 s, the paper's PD gains, open-loop heading.
    pub fn paper(
        plane: PlaneModel,
        periods: usize,
        excitation_seed: u64,
        noise: SensorNoise,
    ) -> Self {
        let amp = match plane {
            PlaneModel::Heading => HEADING_AMPLITUDE,
            _ => VERTICAL_AMPLITUDE,
        };
        ExperimentConfig {
            plane,
            excitation: Multisine::paper(amp, Phases::Random(excitation_seed)),
            periods,
            noise,
            pd: [23.0, 4.0, 300.0],
            heading: HeadingMode::OpenLoop,
            substeps: 8,
        }
    }

    /// Sample period of the controller and the record [s].
    pub fn ts(&self) -> f64 {
        1.0 / self.excitation.fs
    }
}

/// Anything that can run an identification experiment on a plant with parameters `truth`.
pub trait ExperimentSource {
    fn run(&self, truth: &Params, cfg: &ExperimentConfig) -> Result<Recording, IdentError>;
}

/// The Rust closed-loop simulation of this module.
#[derive(Clone, Copy, Debug, Default)]
pub struct RustClosedLoop;

impl ExperimentSource for RustClosedLoop {
    fn run(&self, truth: &Params, cfg: &ExperimentConfig) -> Result<Recording, IdentError> {
        closed_loop_experiment(truth, cfg)
    }
}

/// Column names of an experiment record, after "time".
pub fn record_columns() -> Vec<String> {
    [
        "psi_ddot_1",
        "psi_ddot_2",
        "psi_ddot_3",
        "excitation_x",
        "excitation_y",
        "excitation_z",
        "theta_x",
        "theta_y",
        "theta_z",
        "omega_x",
        "omega_y",
        "omega_z",
        "psi_1",
        "psi_2",
        "psi_3",
        "psi_dot_1",
        "psi_dot_2",
        "psi_dot_3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// Runs the closed loop from rest at the origin and records it (see the module doc).
pub fn closed_loop_experiment(
    truth: &Params,
    cfg: &ExperimentConfig,
) -> Result<Recording, IdentError> {
    truth
        .validate()
        .map_err(|e| IdentError::Options(e.to_string()))?;
    cfg.noise.check()?;
    let samples = cfg.samples()?;
    if cfg.substeps == 0 {
        return Err(IdentError::Options(
            "experiment: substeps must be at least 1".into(),
        ));
    }
    let ts = cfg.ts();
    let [kp, kd, n] = cfg.pd;
    let pd = PdController::new(kp, kd, n, ts).map_err(|e| IdentError::Options(e.to_string()))?;
    let mut pd_x = pd.clone();
    let mut pd_y = pd;
    let heading = HeadingController::default();
    let plant = Plant::new(truth);
    let j_inv = wheel_jacobian_inv(truth.alpha, truth.beta);
    let mut sensors = SensorModel::new(
        SensorConfig {
            theta_noise_std: cfg.noise.angle_std,
            omega_noise_std: cfg.noise.rate_std,
            seed: cfg.noise.seed,
            counts_per_rev: cfg.noise.encoder_counts.map_or(0.0, f64::from),
            complementary_n: 0.0,
            speed_average: false,
        },
        ts,
    )
    .map_err(|e| IdentError::Options(e.to_string()))?;

    let mut rec = Recording::new(record_columns());
    let x_start = StateVector::zeros();
    let mut x = StateVector::zeros();
    let h = ts / cfg.substeps as f64;
    for k in 0..samples {
        let t = k as f64 * ts;
        // Measurements at t_k.
        let arr = |v: Vector3<f64>| [v[0], v[1], v[2]];
        let truth_m = Measurements {
            theta: [x[idx::THETA_X], x[idx::THETA_Y], x[idx::THETA_Z]],
            omega: [x[idx::OMEGA_X], x[idx::OMEGA_Y], x[idx::OMEGA_Z]],
            psi: arr(wheel_angles(truth, &x, &x_start)),
            psi_dot: arr(wheel_speeds(truth, &x)),
        };
        let m = sensors.apply(&truth_m);
        let th = Vector3::from(m.theta);
        let om = Vector3::from(m.omega);
        let psi = Vector3::from(m.psi);
        let psi_dot = Vector3::from(m.psi_dot);
        // Controller output plus excitation = virtual wheel accelerations.
        let d = cfg.excitation.value(k);
        let mut exc = Vector3::zeros();
        exc[cfg.plane.virtual_index()] = d;
        let u_z = match cfg.heading {
            HeadingMode::OpenLoop => 0.0,
            HeadingMode::Controlled => heading.update(0.0, th[2], om[2]),
        };
        let u_v = Vector3::new(pd_x.update(0.0, th[0]), pd_y.update(0.0, th[1]), u_z) + exc;
        let psi_ddot = j_inv * u_v;
        let mut row = Vec::with_capacity(19);
        row.push(t);
        row.extend(psi_ddot.iter());
        row.extend(exc.iter());
        row.extend(th.iter());
        row.extend(om.iter());
        row.extend(psi.iter());
        row.extend(psi_dot.iter());
        rec.push(row);
        // Plant over [t_k, t_k+1) with the input held.
        let u = Inputs::wheel_accelerations(psi_ddot);
        for _ in 0..cfg.substeps {
            x = rk4_full(&plant, &x, &u, h);
        }
        if !x.iter().all(|v| v.is_finite())
            || x[idx::THETA_X].abs() > 0.5
            || x[idx::THETA_Y].abs() > 0.5
        {
            return Err(IdentError::Experiment(format!(
                "experiment on the {}-plane: the robot fell at t = {t:.3} s (tilt over 0.5 rad); \
                 lower the excitation amplitude or check the PD gains {:?}",
                cfg.plane.name(),
                cfg.pd
            )));
        }
    }
    Ok(rec)
}

/// One RK4 step of the full plant with the input held.
fn rk4_full(plant: &Plant, x: &StateVector, u: &Inputs, h: f64) -> StateVector {
    let mut next = *x;
    let f = |_: f64, x: &[f64], dx: &mut [f64]| {
        let d = plant.derivatives(&StateVector::from_column_slice(x), u);
        dx.copy_from_slice(d.as_slice());
        Ok::<(), Infallible>(())
    };
    let Ok(()) = Rk4::<[f64; N_STATES]>::on_stack().step(f, 0.0, next.as_mut_slice(), h);
    next
}

/// The six data sets of a synthetic identification: for each plane an identification record and a
/// validation record with independent excitation phases and noise.
#[derive(Clone, Debug)]
pub struct SyntheticData {
    /// Indexed like [`PlaneModel::ALL`]: yz, xz, heading.
    pub identification: Vec<(PlaneModel, Recording)>,
    pub validation: Vec<(PlaneModel, Recording)>,
    pub configs: Vec<ExperimentConfig>,
}

/// Runs all six experiments on `truth` with `source`. Seeds are derived from `seed` so every plane
/// and both data sets get distinct excitation phases and noise sequences.
pub fn synthetic_data(
    source: &dyn ExperimentSource,
    truth: &Params,
    seed: u64,
    periods: usize,
    noise: Option<SensorNoise>,
) -> Result<SyntheticData, IdentError> {
    let mut out = SyntheticData {
        identification: Vec::new(),
        validation: Vec::new(),
        configs: Vec::new(),
    };
    for (i, plane) in PlaneModel::ALL.into_iter().enumerate() {
        for set in 0..2u64 {
            let s = seed.wrapping_mul(1000).wrapping_add(10 * i as u64 + set);
            let noise = match noise {
                Some(n) => SensorNoise { seed: s, ..n },
                None => SensorNoise::none(),
            };
            let cfg = ExperimentConfig::paper(plane, periods, s, noise);
            let rec = source.run(truth, &cfg)?;
            if set == 0 {
                out.identification.push((plane, rec));
                out.configs.push(cfg);
            } else {
                out.validation.push((plane, rec));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_length_is_bounded() {
        let cfg =
            |periods| ExperimentConfig::paper(PlaneModel::Yz, periods, 1, SensorNoise::none());
        assert_eq!(cfg(3).samples().unwrap(), 750);
        for bad in [0, 1801, usize::MAX / 2 + 3] {
            let e = closed_loop_experiment(&Params::default(), &cfg(bad)).unwrap_err();
            assert!(matches!(e, IdentError::Options(_)), "{e:?}");
            assert!(e.to_string().contains(&format!("periods = {bad}")), "{e}");
        }
    }

    #[test]
    fn pd_balances_and_excitation_moves_only_its_plane() {
        let p = Params::default();
        let cfg = ExperimentConfig::paper(PlaneModel::Yz, 3, 1, SensorNoise::none());
        let rec = closed_loop_experiment(&p, &cfg).unwrap();
        assert_eq!(rec.rows.len(), 750);
        let thx = rec.column("theta_x").unwrap();
        let thy = rec.column("theta_y").unwrap();
        let peak = thx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            peak > 0.2f64.to_radians() && peak < 3f64.to_radians(),
            "{peak}"
        );
        assert!(thy.iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn noise_is_seeded_and_encoders_quantized() {
        let p = Params::default();
        let noise = SensorNoise::realistic(4);
        let cfg = ExperimentConfig::paper(PlaneModel::Xz, 1, 2, noise);
        let a = closed_loop_experiment(&p, &cfg).unwrap();
        let b = closed_loop_experiment(&p, &cfg).unwrap();
        assert_eq!(a.rows, b.rows);
        let q = std::f64::consts::TAU / 2048.0;
        for v in a.column("psi_2").unwrap() {
            assert!(((v / q) - (v / q).round()).abs() < 1e-6);
        }
        let other = ExperimentConfig::paper(PlaneModel::Xz, 1, 2, SensorNoise::realistic(5));
        assert_ne!(closed_loop_experiment(&p, &other).unwrap().rows, a.rows);
        // The unexcited yz-plane shows only noise of the requested size.
        let thx = a.column("theta_x").unwrap();
        let rms = (thx.iter().map(|v| v * v).sum::<f64>() / thx.len() as f64).sqrt();
        assert!(
            rms > 0.5 * noise.angle_std && rms < 3.0 * noise.angle_std,
            "{rms}"
        );
    }

    #[test]
    fn heading_drifts_open_loop_and_not_on_the_controller() {
        let p = Params::default();
        let mut cfg = ExperimentConfig::paper(PlaneModel::Heading, 5, 3, SensorNoise::none());
        // Heading change over the last excitation period: zero once the response is periodic.
        let drift = |cfg: &ExperimentConfig| {
            let th = closed_loop_experiment(&p, cfg)
                .unwrap()
                .column("theta_z")
                .unwrap();
            let n = cfg.excitation.period;
            (th[th.len() - 1] - th[th.len() - 1 - n]).abs()
        };
        let open = drift(&cfg);
        cfg.heading = HeadingMode::Controlled;
        let closed = drift(&cfg);
        assert!(
            open > 0.01 && closed < 1e-4,
            "open {open}, controlled {closed}"
        );
    }

    #[test]
    fn falling_robot_is_an_error() {
        let p = Params::default();
        let mut cfg = ExperimentConfig::paper(PlaneModel::Yz, 2, 1, SensorNoise::none());
        cfg.pd = [1.0, 0.0, 300.0];
        let e = closed_loop_experiment(&p, &cfg).unwrap_err();
        assert!(matches!(e, IdentError::Experiment(_)), "{e:?}");
        assert!(e.to_string().contains("fell"), "{e}");
        cfg.periods = 0;
        assert!(closed_loop_experiment(&p, &cfg)
            .unwrap_err()
            .to_string()
            .contains("periods"));
    }
}
