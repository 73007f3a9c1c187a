//! Validation of identified parameters on separate data (section IV-C, Fig. 20-21): simulated
//! against measured outputs, with BFR (eq. 18) and RMSE (eq. 19) per channel.
//!
//! Two simulations:
//! - **Segments**: the fit's own criterion on the validation data, i.e. the planar model re-simulated
//!   from the measured inputs in segments whose initial states are fitted (see `fit`).
//! - **Free run**: one simulation over the whole record from rest, as the paper's Simulink
//!   validation does: a vertical plane in closed loop with the PD controller and the recorded
//!   excitation (the open-loop plant cannot be run for long), the heading plane open loop from the
//!   recorded input; the PD's command reaches the plane through the record's input model (held,
//!   or integrated to a speed reference and through the speed loop). The free run does not see the measurement noise that the real controller reacted
//!   to, so it scores a little lower than the segments.
//!
//! Measured and simulated outputs both go through the same zero-phase filter before comparison.

use crate::filter::zero_phase_moving_average;
use crate::fit::{Evaluator, FitOptions};
use crate::input::{CommandPath, InputModel};
use crate::metrics::{fits, ChannelFit};
use crate::plane::{PlaneData, PlaneModel, CHANNELS};
use crate::plane_simulation::{outputs, step};
use crate::IdentError;
use ballbot_model::control::pd::PdController;
use ballbot_model::model::dynamics::Plant;
use ballbot_model::model::Params;
use ballbot_record::Recording;

/// How a validation simulation was run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValidationKind {
    Segments,
    FreeRun,
}

impl ValidationKind {
    pub fn label(self) -> &'static str {
        match self {
            ValidationKind::Segments => "segments",
            ValidationKind::FreeRun => "free run",
        }
    }
}

/// Measured and simulated outputs of one plane with their fit measures.
#[derive(Clone, Debug)]
pub struct PlaneValidation {
    pub plane: PlaneModel,
    pub kind: ValidationKind,
    pub time: Vec<f64>,
    pub measured: [Vec<f64>; CHANNELS],
    pub simulated: [Vec<f64>; CHANNELS],
    /// One per channel, named as in `PlaneModel::channel_names`.
    pub fits: Vec<ChannelFit>,
}

impl PlaneValidation {
    /// The lowest BFR over the channels (0 where a channel's BFR is undefined).
    pub fn min_bfr(&self) -> f64 {
        self.fits
            .iter()
            .map(|f| f.bfr.unwrap_or(0.0))
            .fold(f64::INFINITY, f64::min)
    }
}

fn build(
    plane: PlaneModel,
    kind: ValidationKind,
    time: Vec<f64>,
    meas: [Vec<f64>; CHANNELS],
    sim: [Vec<f64>; CHANNELS],
) -> Result<PlaneValidation, IdentError> {
    let names = plane.channel_names();
    let f = fits(&names, &meas, &sim)?;
    Ok(PlaneValidation {
        plane,
        kind,
        time,
        measured: meas,
        simulated: sim,
        fits: f,
    })
}

/// The segment criterion of the fit, evaluated on `data` at `p`.
pub fn segment_validation(
    data: &[PlaneData],
    p: &Params,
    opts: &FitOptions,
) -> Result<Vec<PlaneValidation>, IdentError> {
    let ev = Evaluator::new(data, opts)?;
    ev.simulated(p)
        .into_iter()
        .zip(data)
        .map(|((plane, meas, sim), d)| {
            let time = (0..meas[0].len()).map(|k| d.t0 + k as f64 * d.dt).collect();
            build(plane, ValidationKind::Segments, time, meas, sim)
        })
        .collect()
}

/// Free-run simulation of `plane` over the recording `rec` at `p` (see the module doc); `pd` are
/// the controller's Kp, Kd, N, `input` how its command reached the plant. Needs the
/// `excitation_x`/`excitation_y` column for a vertical plane.
pub fn free_run_validation(
    rec: &Recording,
    plane: PlaneModel,
    p: &Params,
    pd: [f64; 3],
    input: &InputModel,
    filter_window: usize,
) -> Result<PlaneValidation, IdentError> {
    p.validate()
        .map_err(|e| IdentError::Record(e.to_string()))?;
    let data = PlaneData::from_recording(rec, plane, p, input)?;
    let n = data.len();
    let plant = Plant::new(p);
    let mut x = [0.0; 4];
    let mut sim: [Vec<f64>; CHANNELS] = Default::default();
    let substeps = 4;
    match plane {
        PlaneModel::Heading => {
            for k in 0..n {
                let y = outputs(p, plane, &x);
                for c in 0..CHANNELS {
                    sim[c].push(y[c]);
                }
                step(&plant, plane, &mut x, data.input(k), data.dt, substeps);
            }
        }
        _ => {
            let col = if plane == PlaneModel::Yz {
                "excitation_x"
            } else {
                "excitation_y"
            };
            let exc = rec.column(col).map_err(|e| {
                IdentError::record(format!(
                    "free-run validation of the {}-plane needs the excitation: {e}",
                    plane.name()
                ))
            })?;
            let mut pd = PdController::new(pd[0], pd[1], pd[2], data.dt)
                .map_err(|e| IdentError::Record(e.to_string()))?;
            let mut path = CommandPath::new(input, data.dt)?;
            let mut u = Vec::with_capacity(path.steps());
            for (k, e) in exc.iter().enumerate().take(n) {
                let y = outputs(p, plane, &x);
                for c in 0..CHANNELS {
                    sim[c].push(y[c]);
                }
                path.apply(pd.update(0.0, x[0]) + e, &mut u);
                step(&plant, plane, &mut x, &u, data.dt, substeps);
                if !x.iter().all(|v| v.is_finite()) || x[0].abs() > 1.5 {
                    return Err(IdentError::Record(format!(
                        "free-run validation of the {}-plane: the identified model falls over at t = {:.3} s",
                        plane.name(),
                        data.t0 + k as f64 * data.dt
                    )));
                }
            }
        }
    }
    let meas: [Vec<f64>; CHANNELS] =
        std::array::from_fn(|c| zero_phase_moving_average(&data.y[c], filter_window));
    let sim: [Vec<f64>; CHANNELS] =
        std::array::from_fn(|c| zero_phase_moving_average(&sim[c], filter_window));
    let time = (0..n).map(|k| data.t0 + k as f64 * data.dt).collect();
    build(plane, ValidationKind::FreeRun, time, meas, sim)
}

/// The validation data as CSV columns: time, then measured and simulated of each channel.
pub fn to_recording(v: &PlaneValidation) -> Recording {
    let names = v.plane.channel_names();
    let mut cols = Vec::new();
    for n in names {
        cols.push(format!("{n}_measured"));
        cols.push(format!("{n}_simulated"));
    }
    let mut rec = Recording::new(cols);
    for k in 0..v.time.len() {
        let mut row = vec![v.time[k]];
        for c in 0..CHANNELS {
            row.push(v.measured[c][k]);
            row.push(v.simulated[c][k]);
        }
        rec.push(row);
    }
    rec
}
