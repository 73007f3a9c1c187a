//! A recorded simulation: named columns over time, written as an FMPy-compatible CSV.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::RecordError;

/// `x` as a person would write it: the shorter of `{x}` and `{x:e}` (`1e-12`, not
/// `0.000000000001`; `0.5`, not `5e-1`), for messages that quote a number.
pub fn short_number(x: f64) -> String {
    let (plain, exp) = (format!("{x}"), format!("{x:e}"));
    if exp.len() < plain.len() {
        exp
    } else {
        plain
    }
}

/// A CSV file written row by row as a run produces them, in the format of
/// [`Recording::write_csv`]: a run streamed this way holds no rows in memory.
pub struct CsvStream {
    path: PathBuf,
    w: std::io::BufWriter<std::fs::File>,
    cells: usize,
    /// The row being written, kept between rows so that writing allocates nothing.
    line: String,
}

/// A CSV cell for `v`: whole numbers without a fraction (`0`, `-3`), others in zmij's shortest
/// round-trip form (`0.035`, `1e-12`), non-finite values as `NaN`, `inf`, `-inf` (as Rust writes them;
/// Python and pandas read them).
fn number_cell(digits: &mut zmij::Buffer, v: f64) -> &str {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN"
        } else if v > 0.0 {
            "inf"
        } else {
            "-inf"
        };
    }
    let s = digits.format_finite(v);
    s.strip_suffix(".0").unwrap_or(s)
}

impl CsvStream {
    /// Creates `path` (and its directory) and writes the header `"time","a","b",...`.
    pub fn create(path: &Path, columns: &[String]) -> Result<CsvStream, RecordError> {
        let err =
            |e: std::io::Error| RecordError::Write(format!("cannot write {}: {e}", path.display()));
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(err)?;
        }
        crate::replace::remove_earlier(path)?;
        let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
        let header: Vec<String> = std::iter::once("time")
            .chain(columns.iter().map(String::as_str))
            .map(|c| format!("\"{c}\""))
            .collect();
        writeln!(w, "{}", header.join(",")).map_err(err)?;
        Ok(CsvStream {
            path: path.to_path_buf(),
            w,
            cells: columns.len() + 1,
            line: String::new(),
        })
    }

    /// Appends one row `[time, columns...]`.
    pub fn row(&mut self, r: &[f64]) -> Result<(), RecordError> {
        if r.len() != self.cells {
            return Err(RecordError::Write(format!(
                "{}: a row of {} values, expected {}",
                self.path.display(),
                r.len(),
                self.cells
            )));
        }
        // Shortest round-trip digits (zmij), so a value read back is the value recorded; the
        // standard formatter gives the same digits at several times the cost.
        let mut line = std::mem::take(&mut self.line);
        line.clear();
        let mut digits = zmij::Buffer::new();
        for (k, &v) in r.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            line.push_str(number_cell(&mut digits, v));
        }
        line.push('\n');
        let written = self.w.write_all(line.as_bytes());
        self.line = line;
        written
            .map_err(|e| RecordError::Write(format!("cannot write {}: {e}", self.path.display())))
    }

    /// Flushes the file.
    pub fn finish(mut self) -> Result<(), RecordError> {
        self.w
            .flush()
            .map_err(|e| RecordError::Write(format!("cannot write {}: {e}", self.path.display())))
    }
}

/// Rows of `[time, columns...]`.
#[derive(Clone, Debug, Default)]
pub struct Recording {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Recording {
    pub fn new(columns: Vec<String>) -> Recording {
        Recording {
            columns,
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.columns.len() + 1);
        self.rows.push(row);
    }

    pub fn time(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// The column of that name, or an error naming it and what there is.
    pub fn column(&self, name: &str) -> Result<Vec<f64>, RecordError> {
        let k = self.columns.iter().position(|c| c == name).ok_or_else(|| {
            RecordError::Column(format!(
                "no column {name:?} in the recording (have: {})",
                self.columns.join(", ")
            ))
        })?;
        Ok(self.rows.iter().map(|r| r[k + 1]).collect())
    }

    /// Value of a column at the last row.
    pub fn last(&self, name: &str) -> Result<f64, RecordError> {
        self.column(name)?
            .last()
            .copied()
            .ok_or_else(|| RecordError::Column("empty recording".to_string()))
    }

    /// Writes `"time","a","b",...` then one row per sample (the header FMPy writes and reads).
    pub fn write_csv(&self, path: &Path) -> Result<(), RecordError> {
        let mut w = CsvStream::create(path, &self.columns)?;
        for r in &self.rows {
            w.row(r)?;
        }
        w.finish()
    }

    /// Reads a CSV written by [`Recording::write_csv`] (or by FMPy).
    pub fn read_csv(path: &Path) -> Result<Recording, RecordError> {
        Self::read_csv_text(path).map_err(RecordError::Read)
    }

    /// [`Recording::read_csv`] with its message as text.
    fn read_csv_text(path: &Path) -> Result<Recording, String> {
        let mut r = csv::Reader::from_path(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let headers = r
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .clone();
        if headers.get(0) != Some("time") {
            return Err(format!(
                "{}: the first column must be \"time\"",
                path.display()
            ));
        }
        for (k, name) in headers.iter().enumerate() {
            if let Some(j) = headers.iter().take(k).position(|h| h == name) {
                return Err(format!(
                    "{}: column {name:?} appears twice (columns {} and {}); each column needs \
                     its own name",
                    path.display(),
                    j + 1,
                    k + 1
                ));
            }
        }
        let mut rec = Recording::new(headers.iter().skip(1).map(String::from).collect());
        for (line, row) in r.records().enumerate() {
            let row = row.map_err(|e| format!("{}: {e}", path.display()))?;
            let vals: Result<Vec<f64>, String> = row
                .iter()
                .map(|c| {
                    c.trim()
                        .parse::<f64>()
                        .map_err(|e| format!("{} row {}: {c:?}: {e}", path.display(), line + 2))
                })
                .collect();
            let vals = vals?;
            if vals.len() != rec.columns.len() + 1 {
                return Err(format!(
                    "{} row {}: {} cells, expected {}",
                    path.display(),
                    line + 2,
                    vals.len(),
                    rec.columns.len() + 1
                ));
            }
            rec.push(vals);
        }
        Ok(rec)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_column_and_a_bad_file_are_told_apart() {
        let mut rec = Recording::new(vec!["x".into()]);
        rec.push(vec![0.0, 1.5]);
        assert_eq!(rec.last("x"), Ok(1.5));
        let e = rec.column("y").unwrap_err();
        assert!(
            matches!(&e, RecordError::Column(m) if m.contains("\"y\"")),
            "{e:?}"
        );
        assert_eq!(e.to_string(), "no column \"y\" in the recording (have: x)");

        let dir = std::env::temp_dir().join(format!("ballbot-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.csv");
        std::fs::write(&bad, "\"time\",\"x\"\n0,one\n").unwrap();
        let e = Recording::read_csv(&bad).unwrap_err();
        assert!(
            matches!(&e, RecordError::Read(m) if m.contains("row 2")),
            "{e:?}"
        );
        let e = Recording::read_csv(&dir.join("absent.csv")).unwrap_err();
        assert!(
            matches!(&e, RecordError::Read(m) if m.starts_with("cannot read")),
            "{e:?}"
        );
        // A directory where the CSV should go cannot be written.
        let e = rec.write_csv(&dir).unwrap_err();
        assert!(matches!(e, RecordError::Write(_)), "{e:?}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
