//! One run's line of the table: its index, sampled values, metrics and outcome, and how it is
//! written to and read from CSV (numbers in Rust's shortest round-trip form, so a row read back
//! writes the same bytes).

/// The run's outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Balanced and met the criteria.
    Ok,
    /// Stayed up but missed a criterion (final position, heading, settling).
    Failed,
    /// Tilted beyond the fall limit.
    Fell,
    /// Could not run (an FMU refused a value, a draw failed).
    Error,
}

impl Status {
    pub const ALL: [Status; 4] = [Status::Ok, Status::Failed, Status::Fell, Status::Error];

    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Failed => "failed",
            Status::Fell => "fell",
            Status::Error => "error",
        }
    }

    fn parse(s: &str) -> Result<Status, String> {
        Status::ALL
            .into_iter()
            .find(|x| x.name() == s)
            .ok_or_else(|| format!("status {s:?}: expected ok, failed, fell or error"))
    }
}

/// The per-run numbers (ballbot_master::summarize's, plus the fall).
#[derive(Clone, Debug, PartialEq)]
pub struct RunMetrics {
    pub peak_tilt_deg: f64,
    pub settling_time_s: Option<f64>,
    pub final_position_error_m: f64,
    pub final_heading_error_deg: f64,
    pub peak_wheel_speed: f64,
    /// When the tilt first passed the fall limit.
    pub fall_time_s: Option<f64>,
}

/// The metric columns, in table order (after the parameters).
pub const METRIC_COLUMNS: [&str; 7] = [
    "peak_tilt_deg",
    "settling_time_s",
    "final_position_error_m",
    "final_heading_error_deg",
    "peak_wheel_speed_rad_s",
    "fell_over",
    "fall_time_s",
];

/// The numeric metrics the summary reports on (fell_over is the outcome, not a quantity).
pub const QUANTITIES: [&str; 6] = [
    "peak_tilt_deg",
    "settling_time_s",
    "final_position_error_m",
    "final_heading_error_deg",
    "peak_wheel_speed_rad_s",
    "fall_time_s",
];

impl RunMetrics {
    /// The value of one of [`QUANTITIES`], if the run has it.
    pub fn quantity(&self, name: &str) -> Option<f64> {
        match name {
            "peak_tilt_deg" => Some(self.peak_tilt_deg),
            "settling_time_s" => self.settling_time_s,
            "final_position_error_m" => Some(self.final_position_error_m),
            "final_heading_error_deg" => Some(self.final_heading_error_deg),
            "peak_wheel_speed_rad_s" => Some(self.peak_wheel_speed),
            "fall_time_s" => self.fall_time_s,
            _ => None,
        }
    }
}

/// One line of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    pub run: usize,
    pub values: Vec<f64>,
    pub metrics: Option<RunMetrics>,
    pub status: Status,
    /// Why the run failed or could not run (empty for ok).
    pub note: String,
}

/// The header: run, the parameters, the metrics, status, note.
pub fn header(names: &[String]) -> Vec<String> {
    let mut h = vec!["run".to_string()];
    h.extend(names.iter().cloned());
    h.extend(METRIC_COLUMNS.iter().map(|s| s.to_string()));
    h.push("status".into());
    h.push("note".into());
    h
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}

impl SweepRow {
    pub fn fields(&self) -> Vec<String> {
        let mut f = vec![self.run.to_string()];
        f.extend(self.values.iter().map(|v| num(*v)));
        match &self.metrics {
            Some(m) => f.extend([
                num(m.peak_tilt_deg),
                opt(m.settling_time_s),
                num(m.final_position_error_m),
                num(m.final_heading_error_deg),
                num(m.peak_wheel_speed),
                m.fall_time_s.is_some().to_string(),
                opt(m.fall_time_s),
            ]),
            None => f.extend(std::iter::repeat_n(String::new(), METRIC_COLUMNS.len())),
        }
        f.push(self.status.name().into());
        f.push(self.note.clone());
        f
    }

    /// The row as one CSV line with its newline.
    pub fn line(&self) -> String {
        csv_line(&self.fields())
    }

    /// Reads a row of a table of `n` parameters; `at` says where, for messages.
    pub fn parse(rec: &csv::StringRecord, n: usize, at: &str) -> Result<SweepRow, String> {
        let want = 1 + n + METRIC_COLUMNS.len() + 2;
        if rec.len() != want {
            return Err(format!("{at}: {} fields, expected {want}", rec.len()));
        }
        let field = |k: usize| &rec[k];
        let number = |k: usize| -> Result<f64, String> {
            field(k)
                .parse::<f64>()
                .map_err(|e| format!("{at}, field {k} {:?}: {e}", field(k)))
        };
        let maybe = |k: usize| -> Result<Option<f64>, String> {
            if field(k).is_empty() {
                Ok(None)
            } else {
                number(k).map(Some)
            }
        };
        let run = field(0)
            .parse::<usize>()
            .map_err(|e| format!("{at}: run {:?}: {e}", field(0)))?;
        let values = (1..=n).map(number).collect::<Result<Vec<_>, _>>()?;
        let m = 1 + n;
        let metrics = if field(m).is_empty() {
            None
        } else {
            Some(RunMetrics {
                peak_tilt_deg: number(m)?,
                settling_time_s: maybe(m + 1)?,
                final_position_error_m: number(m + 2)?,
                final_heading_error_deg: number(m + 3)?,
                peak_wheel_speed: number(m + 4)?,
                fall_time_s: maybe(m + 6)?,
            })
        };
        let status =
            Status::parse(field(m + METRIC_COLUMNS.len())).map_err(|e| format!("{at}: {e}"))?;
        Ok(SweepRow {
            run,
            values,
            metrics,
            status,
            note: field(m + METRIC_COLUMNS.len() + 1).to_string(),
        })
    }
}

/// Fields as one CSV line (quoted where needed) ending in a newline.
pub fn csv_line(fields: &[String]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Writing to memory cannot fail; an error here would be a bug of the csv crate.
    w.write_record(fields).expect("csv into memory");
    String::from_utf8(w.into_inner().expect("csv into memory")).expect("fields are UTF-8")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_reads_back_to_the_same_bytes() {
        let row = SweepRow {
            run: 12,
            values: vec![0.1, 1e-9, 15.0],
            metrics: Some(RunMetrics {
                peak_tilt_deg: 7.25,
                settling_time_s: None,
                final_position_error_m: 0.012345678901234567,
                final_heading_error_deg: 0.0,
                peak_wheel_speed: 31.5,
                fall_time_s: Some(2.5),
            }),
            status: Status::Fell,
            note: "tilt 20 deg, \"fell\", at 2.5 s".into(),
        };
        let line = row.line();
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line.as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        let back = SweepRow::parse(&rec, 3, "t").unwrap();
        assert_eq!(back, row);
        assert_eq!(back.line(), line);
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader("1,2\n".as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        assert!(SweepRow::parse(&rec, 3, "row 2")
            .unwrap_err()
            .contains("row 2: 2 fields"));
    }
}
