//! What the estimator takes as a plane's input: how the recorded controller output becomes the
//! wheel accelerations the plant received.
//!
//! - [`InputModel::Held`]: the record's `psi_ddot_1..3` acted on the plant unchanged over each
//!   sample (the Rust experiment applies the PD's command this way).
//! - [`InputModel::SpeedLoops`]: the record's `psi_dot_ref_1..3` (the BalanceController's wheel
//!   speed references, one per controller sample) went through the low-level speed loops of
//!   section II-B, whose output the plant received at the loops' own rate. The estimator re-runs
//!   the loop law of `control::speed_loop` on the references, so the plant input is known at
//!   1 kHz, not 125 Hz. This is the FMU chain (BalanceController -> SpeedLoops -> BallbotPlant),
//!   and the real robot's: the stepper profile is a known, fixed part of the drive, not one of the
//!   parameters to identify.
//!
//! Why it matters: the speed profile spreads each 8 ms step of the speed reference over some
//! 25 ms (tau = 5 ms), a delay of about one tau. Fitting the FMU data with the input held over the
//! sample instead moved J_w and G_x by about -30 % (they lie close to the vertical planes' scaling
//! null direction, so a small timing error in the input moves them far), while A and B moved 3 %.

use crate::IdentError;
use ballbot_model::control::speed_loop::SpeedLoop;
use ballbot_record::Recording;

/// The column prefix of the wheel speed references.
pub const SPEED_REF_PREFIX: &str = "psi_dot_ref";

/// Which input model to use for a record: one of the two, or the one its columns call for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputChoice {
    /// [`InputModel::detect`]: speed loops for records with `psi_dot_ref_1..3`, held otherwise.
    Auto,
    Held,
    SpeedLoops,
}

impl InputChoice {
    pub const ALL: [InputChoice; 3] = [
        InputChoice::Auto,
        InputChoice::Held,
        InputChoice::SpeedLoops,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            InputChoice::Auto => "auto",
            InputChoice::Held => "held",
            InputChoice::SpeedLoops => "speed-loops",
        }
    }

    pub fn parse(s: &str) -> Result<InputChoice, IdentError> {
        InputChoice::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                IdentError::Options(format!(
                    "unknown input model {s:?}; expected auto, held or speed-loops"
                ))
            })
    }

    /// The input model of `rec`; `speed_loop` is asked only when the speed loops are chosen, so
    /// that its settings are checked only then (its error is the caller's, passed through).
    pub fn model_for<E>(
        self,
        rec: &Recording,
        speed_loop: impl FnOnce() -> Result<SpeedLoop, E>,
    ) -> Result<InputModel, E> {
        let speed_loops = || speed_loop().map(InputModel::SpeedLoops);
        match self {
            InputChoice::Held => Ok(InputModel::Held),
            InputChoice::SpeedLoops => speed_loops(),
            InputChoice::Auto => match InputModel::detect(rec) {
                InputModel::Held => Ok(InputModel::Held),
                InputModel::SpeedLoops(_) => speed_loops(),
            },
        }
    }
}

/// How a record's input reached the plant.
#[derive(Clone, Debug, PartialEq)]
pub enum InputModel {
    /// `psi_ddot_1..3` held over each sample interval.
    Held,
    /// `psi_dot_ref_1..3` through this speed loop, one per wheel, at its own period `ts` (which
    /// must divide the record's sample period). The measured-speed correction is not modelled:
    /// `k_meas` must be 0, as in the SpeedLoops FMU's default.
    SpeedLoops(SpeedLoop),
}

impl InputModel {
    /// Speed loops (with the SpeedLoops FMU's defaults) if the record has the speed reference
    /// columns, held accelerations otherwise.
    pub fn detect(rec: &Recording) -> InputModel {
        if has_speed_refs(rec) {
            InputModel::SpeedLoops(SpeedLoop::default())
        } else {
            InputModel::Held
        }
    }

    /// One line for reports.
    pub fn describe(&self) -> String {
        match self {
            InputModel::Held => "psi_ddot_1..3 held over each sample".into(),
            InputModel::SpeedLoops(l) => format!(
                "psi_dot_ref_1..3 through the speed loops (Ts = {} ms, tau = {} ms, {} rad/s2, {} rad/s)",
                l.ts * 1e3,
                l.tau * 1e3,
                l.accel_limit,
                l.speed_limit
            ),
        }
    }

    /// Input steps per sample interval of period `dt`: 1 when held, dt / Ts through speed loops.
    pub fn steps_per_sample(&self, dt: f64) -> Result<usize, IdentError> {
        match self {
            InputModel::Held => Ok(1),
            InputModel::SpeedLoops(l) => {
                l.validate()
                    .map_err(|e| IdentError::Options(e.to_string()))?;
                if l.k_meas != 0.0 {
                    return Err(IdentError::Options(format!(
                        "speed-loop input model: k_meas = {} is not modelled (the record holds no \
                         1 kHz wheel speeds); it must be 0",
                        l.k_meas
                    )));
                }
                let n = (dt / l.ts).round();
                if n < 1.0 || (n * l.ts - dt).abs() > 1e-9 * dt {
                    return Err(IdentError::Options(format!(
                        "speed-loop input model: the record's sample period {dt} s is not a \
                         multiple of the speed loops' period {} s",
                        l.ts
                    )));
                }
                Ok(n as usize)
            }
        }
    }

    /// The wheel accelerations the plant received, per wheel, `steps_per_sample(dt)` values per
    /// record row; each value acts over dt / steps.
    pub fn wheel_accelerations(
        &self,
        rec: &Recording,
        dt: f64,
    ) -> Result<[Vec<f64>; 3], IdentError> {
        let steps = self.steps_per_sample(dt)?;
        match self {
            InputModel::Held => columns(rec, "psi_ddot"),
            InputModel::SpeedLoops(l) => {
                let refs = columns(rec, SPEED_REF_PREFIX)?;
                // The profile starts at the wheel speed measured in the first row (0 from rest);
                // an error there decays within a few tau.
                let start = columns(rec, "psi_dot").ok();
                Ok(std::array::from_fn(|w| {
                    let mut sl = l.clone();
                    sl.reset_to(start.as_ref().map_or(0.0, |s| s[w][0]));
                    let mut out = Vec::with_capacity(refs[w].len() * steps);
                    for &r in &refs[w] {
                        for _ in 0..steps {
                            out.push(sl.update(r, 0.0));
                        }
                    }
                    out
                }))
            }
        }
    }
}

/// A single-plane command path for closed-loop re-simulation: the controller's virtual
/// acceleration command of each sample in, the plant's input steps over the sample out. With
/// speed loops the command integrates to a virtual speed reference (Fig. 12), which one speed
/// loop follows; equal to the per-wheel loops through J while no limit is reached.
#[derive(Clone, Debug)]
pub struct CommandPath {
    dt: f64,
    steps: usize,
    speed: Option<(SpeedLoop, f64)>,
}

impl CommandPath {
    pub fn new(model: &InputModel, dt: f64) -> Result<Self, IdentError> {
        let steps = model.steps_per_sample(dt)?;
        let speed = match model {
            InputModel::Held => None,
            InputModel::SpeedLoops(l) => {
                let mut l = l.clone();
                l.reset_to(0.0);
                Some((l, 0.0))
            }
        };
        Ok(CommandPath { dt, steps, speed })
    }

    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The input steps of one sample for the command `u`, written to `out` (cleared first).
    pub fn apply(&mut self, u: f64, out: &mut Vec<f64>) {
        out.clear();
        match &mut self.speed {
            None => out.push(u),
            Some((l, v_ref)) => {
                *v_ref += self.dt * u;
                for _ in 0..self.steps {
                    out.push(l.update(*v_ref, 0.0));
                }
            }
        }
    }
}

fn has_speed_refs(rec: &Recording) -> bool {
    (1..=3).all(|w| {
        rec.columns
            .iter()
            .any(|c| *c == format!("{SPEED_REF_PREFIX}_{w}"))
    })
}

fn columns(rec: &Recording, prefix: &str) -> Result<[Vec<f64>; 3], IdentError> {
    Ok([
        rec.column(&format!("{prefix}_1"))?,
        rec.column(&format!("{prefix}_2"))?,
        rec.column(&format!("{prefix}_3"))?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(cols: &[&str], rows: &[Vec<f64>]) -> Recording {
        let mut r = Recording::new(cols.iter().map(|s| s.to_string()).collect());
        for row in rows {
            r.push(row.clone());
        }
        r
    }

    #[test]
    fn detects_the_speed_references() {
        let held = record(&["psi_ddot_1", "psi_ddot_2", "psi_ddot_3"], &[]);
        assert_eq!(InputModel::detect(&held), InputModel::Held);
        let refs = record(&["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"], &[]);
        assert!(matches!(
            InputModel::detect(&refs),
            InputModel::SpeedLoops(_)
        ));
    }

    #[test]
    fn input_choice_asks_for_the_speed_loop_only_when_it_uses_it() {
        for c in InputChoice::ALL {
            assert_eq!(InputChoice::parse(c.name()), Ok(c));
        }
        let e = InputChoice::parse("hold").unwrap_err();
        assert!(matches!(e, IdentError::Options(_)), "{e:?}");
        assert!(e.to_string().contains("\"hold\""));
        let held = record(&["psi_ddot_1", "psi_ddot_2", "psi_ddot_3"], &[]);
        let refs = record(&["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"], &[]);
        let refused = || Err::<SpeedLoop, _>("bad loop".to_string());
        assert_eq!(
            InputChoice::Held.model_for(&refs, refused),
            Ok(InputModel::Held)
        );
        assert_eq!(
            InputChoice::Auto.model_for(&held, refused),
            Ok(InputModel::Held)
        );
        for c in [InputChoice::Auto, InputChoice::SpeedLoops] {
            assert_eq!(c.model_for(&refs, refused), Err("bad loop".to_string()));
        }
        let model =
            InputChoice::SpeedLoops.model_for(&held, || Ok::<_, String>(SpeedLoop::default()));
        assert_eq!(model, Ok(InputModel::SpeedLoops(SpeedLoop::default())));
    }

    #[test]
    fn speed_loops_spread_a_reference_step_over_the_samples() {
        // A 1 rad/s step of wheel 1's reference at 125 Hz: the 1 kHz accelerations integrate to
        // the profile's first-order response (1 - e^-t/tau at the sample ends).
        let rows: Vec<Vec<f64>> = (0..10)
            .map(|k| vec![k as f64 * 0.008, f64::from(k > 0), 0.0, 0.0])
            .collect();
        let rec = record(&["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"], &rows);
        let m = InputModel::detect(&rec);
        assert_eq!(m.steps_per_sample(0.008).unwrap(), 8);
        let a = m.wheel_accelerations(&rec, 0.008).unwrap();
        assert_eq!(a[0].len(), 80);
        assert!(a[0][..8].iter().all(|v| *v == 0.0));
        let speed_after = |n: usize| a[0][..n].iter().sum::<f64>() * 0.001;
        let first_order = |t: f64| 1.0 - (-t / 0.005f64).exp();
        for n in [16, 24, 40] {
            let t = (n - 8) as f64 * 0.001;
            assert!((speed_after(n) - first_order(t)).abs() < 1e-12, "{n}");
        }
        assert!(a[1].iter().chain(&a[2]).all(|v| *v == 0.0));
    }

    #[test]
    fn bad_periods_and_k_meas_are_refused() {
        let m = InputModel::SpeedLoops(SpeedLoop::default());
        let e = m.steps_per_sample(0.0085).unwrap_err();
        assert!(e.to_string().contains("not a multiple"), "{e}");
        let m = InputModel::SpeedLoops(SpeedLoop::new(0.001, 0.005, 2000.0, 100.0, 1.0).unwrap());
        assert!(m
            .steps_per_sample(0.008)
            .unwrap_err()
            .to_string()
            .contains("k_meas"));
        let rec = record(&["psi_ddot_1"], &[vec![0.0, 1.0]]);
        let e = InputModel::detect(&rec)
            .wheel_accelerations(&rec, 0.008)
            .unwrap_err();
        assert!(e.to_string().contains("psi_ddot_2"), "{e}");
    }

    #[test]
    fn command_path_matches_the_wheel_loops_through_j() {
        // The virtual path (integrate, one loop) against the record path (per-wheel references
        // J^-1 v, three loops, back through J): equal while no limit is reached.
        let model = InputModel::SpeedLoops(SpeedLoop::default());
        let mut path = CommandPath::new(&model, 0.008).unwrap();
        let mut steps = Vec::new();
        let mut v = 0.0;
        let mut virt = Vec::new();
        let mut rows = Vec::new();
        for k in 0..50 {
            let u = (k as f64 * 0.3).sin();
            path.apply(u, &mut steps);
            virt.extend_from_slice(&steps);
            v += 0.008 * u;
            // Wheel 1 alone carries the virtual speed (J = I for this check).
            rows.push(vec![k as f64 * 0.008, v, 0.0, 0.0]);
        }
        let rec = record(&["psi_dot_ref_1", "psi_dot_ref_2", "psi_dot_ref_3"], &rows);
        let a = model.wheel_accelerations(&rec, 0.008).unwrap();
        for (x, y) in a[0].iter().zip(&virt) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
