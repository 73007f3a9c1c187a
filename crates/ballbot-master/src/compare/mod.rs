//! The study "where the planar design breaks" (README, docs/MODEL3D.md): a scenario run on the
//! planar plant and on the fully coupled 3-D plant with the same controllers, its two summaries,
//! and the table of many such pairs (`ballbot compare`).

use std::path::Path;

use crate::output::{summarize, write_in_place, Recording, Summary};
use crate::scenarios::{self, FmuSet, Plant, RunOptions, Scenario};
use crate::MasterError;

mod plot;

pub use plot::plot_comparison;

/// A run whose tilt passes this [deg] has fallen over; it stops there.
pub const FALL_TILT_DEG: f64 = 60.0;

/// What stops a run that fell (it is an outcome, not an error).
const FELL: &str = "the body fell";

/// One scenario on one plant.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub plant: Plant,
    pub summary: Summary,
    /// When the tilt first passed [`FALL_TILT_DEG`] (the run stopped there).
    pub fell_at: Option<f64>,
    pub recording: Recording,
}

/// One scenario on both plants.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub scenario: Scenario,
    /// Planar, then 3-D.
    pub outcomes: [Outcome; 2],
}

/// Runs `s` on `plant` through `fmus` (whose plant FMU is that plant's), stopping at a fall.
pub fn run_on(
    s: &Scenario,
    plant: Plant,
    fmus: &FmuSet,
    opts: &RunOptions,
) -> Result<Outcome, MasterError> {
    let mut sys = scenarios::prepare(s, fmus, opts)?;
    let cols = sys.columns();
    let at = |n: &str| {
        cols.iter()
            .position(|c| c == n)
            .map(|k| k + 1)
            .ok_or_else(|| {
                MasterError::Input(format!("scenario {}: the loop has no output {n}", s.name))
            })
    };
    let (ix, iy) = (at("theta_x")?, at("theta_y")?);
    let limit = FALL_TILT_DEG.to_radians();
    let mut rec = Recording::new(cols);
    let mut fell_at = None;
    let result = sys.run_with(|row| {
        rec.push(row.to_vec());
        if row[ix].abs().max(row[iy].abs()) > limit {
            fell_at = Some(row[0]);
            return Err(MasterError::Stopped(FELL.into()));
        }
        Ok(())
    });
    match result {
        Err(_) if fell_at.is_some() => {}
        Err(e) => {
            return Err(e.context(|e| format!("scenario {} on the {plant} plant: {e}", s.name)))
        }
        Ok(()) => {}
    }
    let mut summary = summarize(s.name, &rec)?;
    if fell_at.is_some() {
        summary.settling_time_s = None;
    }
    Ok(Outcome {
        plant,
        summary,
        fell_at,
        recording: rec,
    })
}

/// Runs a scenario on both plants: `scenario(plant)` is the scenario as that plant takes it (a
/// parameter file's values applied, [`Scenario::with_plant_params_for`]), `fmus(plant)` the
/// loop with that plant's FMU.
pub fn compare(
    scenario: impl Fn(Plant) -> Result<Scenario, MasterError>,
    fmus: impl Fn(Plant) -> FmuSet,
    opts: &RunOptions,
) -> Result<Comparison, MasterError> {
    let [a, b] = Plant::ALL;
    Ok(Comparison {
        scenario: scenario(a)?,
        outcomes: [
            run_on(&scenario(a)?, a, &fmus(a), opts)?,
            run_on(&scenario(b)?, b, &fmus(b), opts)?,
        ],
    })
}

/// `planar / 3-D` of one quantity.
fn pair(c: &Comparison, f: impl Fn(&Outcome) -> String) -> String {
    format!("{} / {}", f(&c.outcomes[0]), f(&c.outcomes[1]))
}

/// The comparison table (Markdown): per scenario the planar and the 3-D plant's peak tilt,
/// settling time, final position and heading errors, and whether the body fell.
pub fn markdown_table(rows: &[Comparison]) -> String {
    let mut s = String::from(
        "| scenario | peak tilt [deg] | settling time [s] | final position error [m] | final heading error [deg] | fell |\n\
         |---|---|---|---|---|---|\n",
    );
    for c in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            c.scenario.name,
            pair(c, |o| format!("{:.3}", o.summary.peak_tilt_deg)),
            pair(c, |o| o
                .summary
                .settling_time_s
                .map_or("not settled".into(), |t| format!("{t:.2}"))),
            pair(c, |o| format!("{:.4}", o.summary.final_position_error_m)),
            pair(c, |o| format!("{:.3}", o.summary.final_heading_error_deg)),
            pair(c, |o| o
                .fell_at
                .map_or("no".into(), |t| format!("yes, {t:.2} s"))),
        ));
    }
    s
}

/// Writes the table to `path`.
pub fn write_table(rows: &[Comparison], path: &Path) -> Result<(), MasterError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| MasterError::Output(format!("cannot create {}: {e}", dir.display())))?;
    }
    Ok(write_in_place(path, markdown_table(rows).as_bytes())?)
}
