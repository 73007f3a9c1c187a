//! The size of a run, estimated before it starts: base steps and the recording it keeps in memory.
//!
//! A run takes `stop / step` base steps and records one row of `1 + columns` values every
//! `record_every` steps (the columns are the components' Real, Integer and Boolean outputs and the
//! external signals).
//! [`check`] refuses a run of more than [`MAX_BASE_STEPS`] steps, or one whose recording would
//! take more than [`MAX_RECORDING_BYTES`] of memory, with a message naming the options that change
//! it (`--stop`, `--step`, `--output-interval`); [`record_every`] turns an interval in seconds
//! into base steps. It reads only the model descriptions, so it
//! answers in milliseconds, before any FMU is instantiated.

use super::system::SystemSpec;
use crate::import::read_description;
use crate::output::short_number;
use crate::MasterError;

/// Most base steps in one run: 10^8 (a day of simulated time at the default 1 ms step).
pub const MAX_BASE_STEPS: f64 = 1e8;
/// Most memory the recording of one run may take: 256 MiB.
pub const MAX_RECORDING_BYTES: u64 = 256 << 20;
/// Memory of one recorded row besides its values (the row's vector and its allocation).
const ROW_OVERHEAD_BYTES: u64 = 40;

/// The recording interval of the scenarios when none is given: the balance controller's sample
/// period, so a recording holds every controller sample and nothing in between repeats one.
pub const DEFAULT_OUTPUT_INTERVAL: f64 = 0.008;

/// Base steps per recorded row for a recording interval of `interval` seconds (FMPy's
/// `output_interval`) at base step `base_step`: the interval must be a positive whole multiple of
/// the base step.
pub fn record_every(interval: f64, base_step: f64) -> Result<usize, MasterError> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(MasterError::Input(format!(
            "--output-interval {}: must be a positive number of seconds",
            short_number(interval)
        )));
    }
    let k = (interval / base_step).round();
    if k < 1.0 || (k * base_step - interval).abs() > 1e-9 * interval.max(1.0) {
        return Err(MasterError::Input(format!(
            "--output-interval {} s is not a whole multiple of the base step (--step) {} s",
            short_number(interval),
            short_number(base_step)
        )));
    }
    if k > MAX_BASE_STEPS {
        return Err(MasterError::Input(format!(
            "--output-interval {} s: more than {MAX_BASE_STEPS:.0e} base steps",
            short_number(interval)
        )));
    }
    Ok(k as usize)
}

/// The estimate of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunSize {
    pub base_steps: u64,
    /// Recorded rows (the start, then every `record_every`-th step).
    pub rows: u64,
    /// Values per row (time and the columns).
    pub values_per_row: u64,
    /// Memory of the recording.
    pub bytes: u64,
}

/// Estimates the run of `spec` (stop time, base step, recording interval, the components' Real
/// outputs and the signals), or says what is wrong with the first three.
pub fn estimate(spec: &SystemSpec) -> Result<RunSize, MasterError> {
    let base_steps = base_steps(spec)?;
    let mut columns = spec.signals.len();
    for c in &spec.components {
        let (_, _, md) = read_description(&c.fmu)?;
        columns += md.recorded_output_count();
    }
    Ok(sized(spec, base_steps, columns))
}

/// The base steps of `spec`, or what is wrong with its stop time, base step or recording
/// interval.
pub fn base_steps(spec: &SystemSpec) -> Result<u64, MasterError> {
    let (h, stop) = (spec.base_step, spec.stop_time);
    if !(h.is_finite() && h > 0.0) {
        return Err(MasterError::Input(format!(
            "--step {}: must be a positive number of seconds",
            short_number(h)
        )));
    }
    if !(stop.is_finite() && stop > 0.0) {
        return Err(MasterError::Input(format!(
            "stop time {}: must be a positive number of seconds",
            short_number(stop)
        )));
    }
    if spec.record_every == 0 {
        return Err(MasterError::Input(
            "--output-interval: record at least every base step".into(),
        ));
    }
    let steps = (stop / h).round();
    if steps > MAX_BASE_STEPS {
        return Err(MasterError::Input(format!(
            "a run of {} s at a base step of {} s takes {steps:.3e} base steps, more than the \
             limit of {MAX_BASE_STEPS:.0e}: use a larger --step or a shorter --stop",
            short_number(stop),
            short_number(h)
        )));
    }
    Ok(steps as u64)
}

fn sized(spec: &SystemSpec, base_steps: u64, columns: usize) -> RunSize {
    let values_per_row = columns as u64 + 1;
    let rows = base_steps / spec.record_every as u64 + 1;
    let bytes = rows.saturating_mul(8 * values_per_row + ROW_OVERHEAD_BYTES);
    RunSize {
        base_steps,
        rows,
        values_per_row,
        bytes,
    }
}

/// [`estimate`], refusing a run beyond the limits of this module.
pub fn check(spec: &SystemSpec) -> Result<RunSize, MasterError> {
    refuse_beyond_limits(spec, estimate(spec)?)
}

/// [`check`] for a system already loaded, whose recording has `columns` columns besides time
/// (`System::columns`): no model description is read again.
pub fn check_columns(spec: &SystemSpec, columns: usize) -> Result<RunSize, MasterError> {
    refuse_beyond_limits(spec, sized(spec, base_steps(spec)?, columns))
}

fn refuse_beyond_limits(spec: &SystemSpec, size: RunSize) -> Result<RunSize, MasterError> {
    if size.bytes > MAX_RECORDING_BYTES {
        return Err(MasterError::Input(format!(
            "the recording would hold {} rows x {} values (about {} MiB), more than the limit of \
             {} MiB: record less often with --output-interval SECONDS (now {} s), or use a \
             shorter --stop or a larger --step",
            size.rows,
            size.values_per_row,
            size.bytes >> 20,
            MAX_RECORDING_BYTES >> 20,
            short_number(spec.record_every as f64 * spec.base_step)
        )));
    }
    Ok(size)
}
