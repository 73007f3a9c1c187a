//! The identification experiments of Fig. 16 and 18 run through the three FMUs in the
//! co-simulation master: BalanceController in PD mode (eq. 12-15) with the multisine on its
//! `excitation_*` input, SpeedLoops, BallbotPlant, at the controller's 125 Hz.
//!
//! The record has the columns of [`record_columns`] at the controller's samples t_k:
//! - measurements: the plant's outputs at t_k passed through the same sensor model, with the same
//!   seed, as the controller applies to its inputs, so the record holds exactly what the
//!   controller measured;
//! - `psi_ddot_1..3`: the plant's actual input, the speed loops' 1 kHz output, averaged over
//!   [t_k, t_k+1). Held over the sample (what the estimator assumes) it gives the same change of
//!   the wheel speeds over the sample as the 1 kHz staircase; the residual difference is the
//!   speed profile's shape inside one sample, which the `held` input model ignores;
//! - `psi_dot_ref_1..3`: the controller's wheel speed references computed at t_k, from which the
//!   `speed-loops` input model (`ident::input`) re-runs the speed loops and recovers the 1 kHz
//!   plant input exactly (tests/master/ident_fmus.rs).

use crate::IdentError;
use std::collections::BTreeMap;

use nalgebra::Vector3;

use super::experiment::{record_columns, ExperimentConfig, ExperimentSource, HeadingMode};
use super::input::SPEED_REF_PREFIX;
use ballbot_master::scenarios::FmuSet;
use ballbot_master::Recording;
use ballbot_master::Signal;
use ballbot_master::{ComponentSpec, System, SystemSpec};
use ballbot_model::control::estimator::Measurements;
use ballbot_model::control::sensors::{SensorConfig, SensorModel};
use ballbot_model::model::Params;

/// Base step of the master [s]: the speed loops' period.
const BASE_STEP: f64 = 1e-3;

/// The experiments through the FMU zips of `fmus`.
#[derive(Clone, Debug)]
pub struct FmuClosedLoop {
    pub fmus: FmuSet,
}

impl ExperimentSource for FmuClosedLoop {
    fn run(&self, truth: &Params, cfg: &ExperimentConfig) -> Result<Recording, IdentError> {
        let ts = cfg.ts();
        let every = (ts / BASE_STEP).round() as usize;
        if every == 0 || ((every as f64) * BASE_STEP - ts).abs() > 1e-12 {
            return Err(IdentError::Options(format!(
                "experiment sample period {ts} s is not a multiple of {BASE_STEP} s"
            )));
        }
        let samples = cfg.samples()?;
        let values: Vec<f64> = (0..samples).map(|k| cfg.excitation.value(k)).collect();
        let excitation =
            ["excitation_x", "excitation_y", "excitation_z"][cfg.plane.virtual_index()];
        let sensors = SensorConfig {
            theta_noise_std: cfg.noise.angle_std,
            omega_noise_std: cfg.noise.rate_std,
            seed: cfg.noise.seed,
            counts_per_rev: cfg.noise.encoder_counts.map_or(0.0, f64::from),
            complementary_n: 0.0,
            speed_average: false,
        };
        let mut controller = ComponentSpec::new("controller", self.fmus.controller.clone())
            .with("mode", 1.0)
            .with("sample_period", ts)
            .with("pd_Kp", cfg.pd[0])
            .with("pd_Kd", cfg.pd[1])
            .with("pd_N", cfg.pd[2])
            .with("alpha", truth.alpha)
            .with("beta", truth.beta)
            .with("r_k", truth.r_k)
            .with("r_w", truth.r_w)
            .with("imu_theta_noise", sensors.theta_noise_std)
            .with("imu_omega_noise", sensors.omega_noise_std)
            .with("noise_seed", sensors.seed as f64)
            .with("encoder_counts", sensors.counts_per_rev);
        if cfg.heading == HeadingMode::OpenLoop {
            controller = controller.with("hd_K_theta", 0.0).with("hd_K_omega", 0.0);
        }
        let mut plant = ComponentSpec::new("plant", self.fmus.plant.clone());
        for (name, value) in truth.fields() {
            plant = plant.with(name, value);
        }
        let mut signals = BTreeMap::new();
        signals.insert(
            excitation.to_string(),
            Signal::Samples { period: ts, values },
        );
        let spec = SystemSpec {
            components: vec![
                controller,
                ComponentSpec::new("speed_loops", self.fmus.speed_loops.clone()),
                plant,
            ],
            connections: None,
            signals,
            base_step: BASE_STEP,
            stop_time: samples as f64 * ts,
            record_every: 1,
            me_substeps: 1,
            ordering: Default::default(),
        };
        let fine = System::new(spec)?.run()?;
        to_record(
            &fine,
            every,
            samples,
            SensorModel::new(sensors, ts).map_err(|e| IdentError::Options(e.to_string()))?,
        )
    }
}

/// The 125 Hz record from the 1 kHz one (row n holds the outputs at n*h, and the speed loops' and
/// the controller's outputs of the step [(n-1)h, nh)).
fn to_record(
    fine: &Recording,
    every: usize,
    samples: usize,
    mut sensors: SensorModel,
) -> Result<Recording, IdentError> {
    let col = |name: &str| fine.column(name);
    let t = fine.time();
    let ddot = [col("psi_ddot_1")?, col("psi_ddot_2")?, col("psi_ddot_3")?];
    let exc = [
        col("excitation_x").ok(),
        col("excitation_y").ok(),
        col("excitation_z").ok(),
    ];
    let meas = |names: [&str; 3]| -> Result<[Vec<f64>; 3], IdentError> {
        Ok([col(names[0])?, col(names[1])?, col(names[2])?])
    };
    let theta = meas(["theta_x", "theta_y", "theta_z"])?;
    let omega = meas(["omega_x", "omega_y", "omega_z"])?;
    let psi = meas(["psi_1", "psi_2", "psi_3"])?;
    let psi_dot = meas(["psi_dot_1", "psi_dot_2", "psi_dot_3"])?;
    let refs = meas(["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"])?;
    if fine.rows.len() < samples * every + 1 {
        return Err(IdentError::Experiment(format!(
            "the FMU run stopped early: {} rows for {samples} samples",
            fine.rows.len()
        )));
    }
    let mut columns = record_columns();
    columns.extend((1..=3).map(|w| format!("{SPEED_REF_PREFIX}_{w}")));
    let mut rec = Recording::new(columns);
    for k in 0..samples {
        let n = k * every;
        let at = |c: &[Vec<f64>; 3]| [c[0][n], c[1][n], c[2][n]];
        let m = sensors.apply(&Measurements {
            theta: at(&theta),
            omega: at(&omega),
            psi: at(&psi),
            psi_dot: at(&psi_dot),
        });
        let mean = |c: &Vec<f64>| c[n + 1..=n + every].iter().sum::<f64>() / every as f64;
        let u = Vector3::new(mean(&ddot[0]), mean(&ddot[1]), mean(&ddot[2]));
        let mut row = vec![t[n]];
        row.extend(u.iter());
        row.extend(exc.iter().map(|c| c.as_ref().map_or(0.0, |c| c[n])));
        row.extend(m.theta);
        row.extend(m.omega);
        row.extend(m.psi);
        row.extend(m.psi_dot);
        // The controller's output of sample k holds from t_k on; the master records it after the
        // step, at row n + 1.
        row.extend(refs.iter().map(|c| c[n + 1]));
        rec.push(row);
    }
    Ok(rec)
}
