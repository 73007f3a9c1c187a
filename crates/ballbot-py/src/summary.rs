//! `ballbot_fmu.summary()`: the metrics of the README's scenario table (and the fall) of a
//! recording with our column names, computed by the master's own summary.

use std::collections::BTreeMap;

use pyo3::prelude::*;

use ballbot_fmu::master::summarize as master_summary;
use ballbot_fmu::master::Recording;

use crate::error;

/// The summary of `columns` (time first) over `values` (native-endian f64, row-major with `rows`
/// rows, as numpy's `tobytes()` of a C-ordered array): a dict of
/// peak_tilt_deg, settling_time_s (None: not settled), final_position_error_m,
/// final_heading_error_deg, peak_wheel_speed_rad_s and fell_at_s (None: it did not fall).
#[pyfunction]
pub fn summarize(
    name: String,
    columns: Vec<String>,
    values: &[u8],
    rows: usize,
) -> PyResult<BTreeMap<&'static str, Option<f64>>> {
    let width = columns.len();
    if width == 0 || columns[0] != "time" {
        return Err(error("summary: the first column must be time".into()));
    }
    if values.len() != width * rows * 8 {
        return Err(error(format!(
            "summary: {} bytes for {rows} rows of {width} columns of 8 bytes",
            values.len()
        )));
    }
    let numbers: Vec<f64> = values
        .chunks_exact(8)
        .map(|b| f64::from_ne_bytes(b.try_into().expect("8 bytes")))
        .collect();
    let mut rec = Recording::new(columns[1..].to_vec());
    for r in numbers.chunks(width) {
        rec.push(r.to_vec());
    }
    let s = master_summary(&name, &rec).map_err(|e| error(format!("summary: {e}")))?;
    Ok(BTreeMap::from([
        ("peak_tilt_deg", Some(s.peak_tilt_deg)),
        ("settling_time_s", s.settling_time_s),
        ("final_position_error_m", Some(s.final_position_error_m)),
        ("final_heading_error_deg", Some(s.final_heading_error_deg)),
        ("peak_wheel_speed_rad_s", Some(s.peak_wheel_speed)),
        ("fell_at_s", s.fell_at_s),
    ]))
}
