//! The experiment records of a run, simulated (`--synthetic`, in Rust or through the FMUs) or read
//! from the CSV files given, and turned into the planes' data with their input models.

use super::args::IdentifyArgs;
use super::files::write_experiments;
use super::setup::input_model;
use ballbot_ident::experiment::{synthetic_data, ExperimentSource, RustClosedLoop, SensorNoise};
use ballbot_ident::fmu_experiment::FmuClosedLoop;
use ballbot_ident::plane::{PlaneData, PlaneModel};
use ballbot_master::scenarios::FmuSet;
use ballbot_master::{short_number, Recording};
use ballbot_model::model::Params;
use std::path::{Path, PathBuf};

/// Fewest samples in a fit segment (the fit solves for each segment's initial state).
pub const MIN_SEGMENT_SAMPLES: usize = 10;

/// The records of a run, each with its plane.
#[derive(Clone, Debug)]
pub struct ExperimentRecords {
    pub identification: Vec<(PlaneModel, Recording)>,
    pub validation: Vec<(PlaneModel, Recording)>,
}

/// The records as plane data, and which input model each record took.
#[derive(Clone, Debug)]
pub struct FitData {
    pub identification: Vec<PlaneData>,
    pub validation: Vec<PlaneData>,
    /// One line per input model: the records that took it.
    pub input_notes: Vec<String>,
}

/// The FMU experiment source for `dir`.
fn fmu_source(dir: &Path) -> Result<Box<dyn ExperimentSource>, String> {
    let fmus = FmuSet::in_dir(dir);
    crate::fmu_dir::require(&fmus, "--through-fmus", None)
        .map_err(|e| format!("--through-fmus: {e}"))?;
    Ok(Box::new(FmuClosedLoop { fmus }))
}

/// The synthetic experiments of `truth` (written to `--out-dir` if given), or the CSV records.
pub fn load_records(
    args: &IdentifyArgs,
    truth: Option<&Params>,
) -> Result<ExperimentRecords, String> {
    let Some(t) = truth else {
        return read_records(args);
    };
    let noise = SensorNoise {
        angle_std: args.imu_noise_deg.to_radians(),
        rate_std: args.gyro_noise_deg.to_radians(),
        encoder_counts: (args.encoder_counts > 0).then_some(args.encoder_counts),
        seed: 0,
    };
    let d = match &args.through_fmus {
        None => synthetic_data(&RustClosedLoop, t, args.seed, args.periods, Some(noise))?,
        Some(dir) => fmu_source(dir).and_then(|src| {
            synthetic_data(src.as_ref(), t, args.seed, args.periods, Some(noise))
                .map_err(String::from)
        })?,
    };
    if let Some(dir) = &args.out_dir {
        write_experiments(dir, &d)?;
    }
    Ok(ExperimentRecords {
        identification: d.identification,
        validation: d.validation,
    })
}

/// The CSV file of a plane's identification or validation record.
fn record_path(args: &IdentifyArgs, plane: PlaneModel, validation: bool) -> &Option<PathBuf> {
    match (plane, validation) {
        (PlaneModel::Yz, false) => &args.yz,
        (PlaneModel::Xz, false) => &args.xz,
        (PlaneModel::Heading, false) => &args.xy,
        (PlaneModel::Yz, true) => &args.validate_yz,
        (PlaneModel::Xz, true) => &args.validate_xz,
        (PlaneModel::Heading, true) => &args.validate_xy,
    }
}

/// The records of `--yz`, `--xz`, `--xy` and their `--validate-*`.
fn read_records(args: &IdentifyArgs) -> Result<ExperimentRecords, String> {
    let mut records = ExperimentRecords {
        identification: Vec::new(),
        validation: Vec::new(),
    };
    for plane in PlaneModel::ALL {
        if let Some(p) = record_path(args, plane, false) {
            records
                .identification
                .push((plane, Recording::read_csv(p)?));
        }
        if let Some(p) = record_path(args, plane, true) {
            records.validation.push((plane, Recording::read_csv(p)?));
        }
    }
    Ok(records)
}

/// Every record as the data of its plane, with the input model `--input` chooses for it; the
/// starting guess `initial` supplies the wheel geometry. Refuses a `--segment` shorter than
/// [`MIN_SEGMENT_SAMPLES`] of any record.
pub fn plane_data(
    args: &IdentifyArgs,
    records: &ExperimentRecords,
    initial: &Params,
) -> Result<FitData, String> {
    // Which records took which input model, grouped for the report.
    let mut inputs: Vec<(String, Vec<String>)> = Vec::new();
    let mut to_data = |set: &[(PlaneModel, Recording)], label: &str| {
        let validation = label == "validation";
        set.iter()
            .map(|(pl, r)| {
                // The CSV file the record came from, for error messages.
                let src = record_path(args, *pl, validation)
                    .as_ref()
                    .map_or(String::new(), |p| format!(" {}", p.display()));
                let input = input_model(args, r)
                    .map_err(|e| format!("{}-plane {label} record{src}: {e}", pl.name()))?;
                let what = format!("{} {label}", pl.name());
                match inputs.iter_mut().find(|(d, _)| *d == input.describe()) {
                    Some((_, records)) => records.push(what),
                    None => inputs.push((input.describe(), vec![what])),
                }
                PlaneData::from_recording(r, *pl, initial, &input)
                    .map_err(|e| format!("{}-plane {label} record{src}: {e}", pl.name()))
            })
            .collect::<Result<Vec<PlaneData>, String>>()
    };
    let identification = to_data(&records.identification, "identification")?;
    let validation = to_data(&records.validation, "validation")?;
    for d in identification.iter().chain(&validation) {
        let min = MIN_SEGMENT_SAMPLES as f64 * d.dt;
        if args.segment < min * (1.0 - 1e-9) {
            return Err(format!(
                "--segment {}: shorter than {MIN_SEGMENT_SAMPLES} samples of the {}-plane \
                 record (sample period {} s); use at least {min} s",
                short_number(args.segment),
                d.plane.name(),
                d.dt
            ));
        }
    }
    let input_notes = inputs
        .into_iter()
        .map(|(d, records)| format!("input of {}: {d}", records.join(", ")))
        .collect();
    Ok(FitData {
        identification,
        validation,
        input_notes,
    })
}
