//! [`run`]: the whole `ballbot identify`, one named step after the other.

use super::args::IdentifyArgs;
use super::files::{check_outputs, write_outputs};
use super::records::{load_records, plane_data, ExperimentRecords, FitData};
use super::setup::{check_options, input_model, procedure_config, starting_point};
use super::spinner::FitSpinner;
use ballbot_ident::fit::FitOptions;
use ballbot_ident::plane::PlaneModel;
use ballbot_ident::procedure::{identify, Identification};
use ballbot_ident::report::Report;
use ballbot_ident::validation::{free_run_validation, segment_validation, PlaneValidation};
use ballbot_master::set_interrupt_note;
use std::time::Instant;

/// Checks the arguments, loads or simulates the records, fits, validates, writes the files and
/// returns the report. Every refusal names the option or file at fault; outputs are checked
/// before any work.
pub fn run(args: &IdentifyArgs) -> Result<Report, String> {
    let options = check_options(args)?;
    check_outputs(args)?;
    set_interrupt_note(
        "the fit did not finish: no parameter file and no validation plot was written",
    );
    let start = starting_point(args, &options.fixed)?;
    let records = load_records(args, start.truth.as_ref())?;
    let data = plane_data(args, &records, &start.initial)?;
    let cfg = procedure_config(args, options.fixed, start.initial);
    let t0 = Instant::now();
    let mut spinner = FitSpinner::new(!args.quiet);
    let id = identify(&data.identification, &cfg, &mut |e| spinner.show(e))?;
    let seconds = t0.elapsed().as_secs_f64();
    let checked = validate(args, &id, &records, &data, &cfg.fit, options.pd)?;
    let mut report = Report::new(
        &id,
        start.truth.as_ref(),
        checked.identification,
        checked.validation,
        seconds,
    );
    report.notes = data.input_notes;
    report.notes.extend(checked.notes);
    write_outputs(args, &report)?;
    Ok(report)
}

/// The fit measures of the estimate on the identification and validation data.
struct Validations {
    /// Segment fits on the identification data.
    identification: Vec<PlaneValidation>,
    /// Segment fits and free runs on the validation data.
    validation: Vec<PlaneValidation>,
    /// Why a free run was left out.
    notes: Vec<String>,
}

/// The segment fits (with the final fit's settings `opts`) on both data sets, and a free run (in closed loop with the PD gains `pd`) of
/// every validation record with its plane's excitation column.
fn validate(
    args: &IdentifyArgs,
    id: &Identification,
    records: &ExperimentRecords,
    data: &FitData,
    opts: &FitOptions,
    pd: [f64; 3],
) -> Result<Validations, String> {
    let p = id.fit.params;
    let identification = segment_validation(&data.identification, &p, opts)?;
    let mut validation = Vec::new();
    let mut notes = Vec::new();
    if !data.validation.is_empty() {
        validation.extend(segment_validation(&data.validation, &p, opts)?);
        for (plane, rec) in &records.validation {
            let exc = excitation_column(*plane);
            if rec.columns.iter().any(|c| c == exc) {
                validation.push(free_run_validation(
                    rec,
                    *plane,
                    &p,
                    pd,
                    &input_model(args, rec)?,
                    args.filter,
                )?);
            } else {
                notes.push(format!(
                    "no free-run validation of the {}-plane: its record has no {exc} column",
                    plane.name()
                ));
            }
        }
    }
    Ok(Validations {
        identification,
        validation,
        notes,
    })
}

/// The record column of a plane's excitation, which a free run replays.
fn excitation_column(plane: PlaneModel) -> &'static str {
    match plane {
        PlaneModel::Yz => "excitation_x",
        PlaneModel::Xz => "excitation_y",
        PlaneModel::Heading => "psi_ddot_1",
    }
}
