//! The rows the page shows, gathered from a recording of any length in bounded memory: every row
//! is checked and looked at for the fall, but at most [`Trace::max_rows`] are kept, evenly spaced
//! (every `stride`-th row, the stride doubling whenever the kept rows would exceed the limit).
//! The push forces keep, in each kept row, the largest force of the rows it stands for, so a push
//! shorter than the spacing still shows.

use crate::columns::{Selection, IMPULSES};
use crate::ViewError;

/// Where and when the tilt first exceeded the fall limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fall {
    pub time: f64,
    pub x: f64,
    pub y: f64,
    /// The tilt at that row [rad].
    pub tilt: f64,
}

/// The kept rows (the selected columns, row-major) and what was seen in all rows.
#[derive(Clone, Debug)]
pub struct Trace {
    pub selection: Selection,
    /// Kept rows, `selection.names.len()` values each.
    pub values: Vec<f64>,
    /// Source rows per kept row.
    pub stride: usize,
    /// Rows read from the source.
    pub source_rows: usize,
    pub max_rows: usize,
    pub fall: Option<Fall>,
    /// The largest tilt in any row [rad].
    pub peak_tilt: f64,
    fall_limit: f64,
    impulse: Vec<bool>,
    /// Index of each kind of column among the selected ones.
    at: Slots,
    /// The last source row, kept so the trace always ends at the recording's end.
    last: Vec<f64>,
    last_time: f64,
    last_kept: bool,
}

#[derive(Clone, Copy, Debug)]
struct Slots {
    time: usize,
    theta_x: usize,
    theta_y: usize,
    x: usize,
    y: usize,
    /// q_x, q_y (the tilt of a quaternion is 2 asin(sqrt(q_x^2 + q_y^2))).
    quaternion: Option<(usize, usize)>,
}

/// The angle between the body's axis and the vertical: from the quaternion if there is one,
/// else the larger of the two planar tilts (the fall criterion of the robustness sweeps,
/// docs/SWEEPS.md).
fn tilt(at: &Slots, row: &[f64]) -> f64 {
    match at.quaternion {
        Some((qx, qy)) => {
            2.0 * (row[qx] * row[qx] + row[qy] * row[qy])
                .sqrt()
                .min(1.0)
                .asin()
        }
        None => row[at.theta_x].abs().max(row[at.theta_y].abs()),
    }
}

impl Trace {
    /// An empty trace of `selection`'s columns keeping at most `max_rows` (at least 2) rows,
    /// marking the first row whose tilt exceeds `fall_limit` [rad].
    pub fn new(selection: Selection, max_rows: usize, fall_limit: f64) -> Trace {
        let index = |n: &str| selection.index(n).expect("a required column");
        let at = Slots {
            time: index("time"),
            theta_x: index("theta_x"),
            theta_y: index("theta_y"),
            x: index("x_k"),
            y: index("y_k"),
            quaternion: selection
                .index("q_x")
                .and_then(|qx| Some((qx, selection.index("q_y")?))),
        };
        let impulse = selection
            .names
            .iter()
            .map(|n| IMPULSES.contains(n))
            .collect();
        Trace {
            selection,
            values: Vec::new(),
            stride: 1,
            source_rows: 0,
            max_rows: max_rows.max(2),
            fall: None,
            peak_tilt: 0.0,
            fall_limit,
            impulse,
            at,
            last: Vec::new(),
            last_time: f64::NEG_INFINITY,
            last_kept: false,
        }
    }

    fn width(&self) -> usize {
        self.selection.names.len()
    }

    /// Kept rows so far.
    pub fn rows(&self) -> usize {
        self.values.len() / self.width()
    }

    /// Adds the source row `cell(k)` = the value of source column k; `line` names the row in
    /// messages (a CSV line number, or a row index).
    pub fn push(
        &mut self,
        line: usize,
        mut cell: impl FnMut(usize) -> Result<f64, ViewError>,
    ) -> Result<(), ViewError> {
        let w = self.width();
        let mut row = std::mem::take(&mut self.last);
        row.clear();
        for (name, &k) in self.selection.names.iter().zip(&self.selection.source) {
            let v = cell(k)?;
            if !v.is_finite() {
                return Err(ViewError::BadValue(format!(
                    "row {line}, column {name}: {v} is not a finite number"
                )));
            }
            row.push(v);
        }
        let t = row[self.at.time];
        if t < self.last_time {
            return Err(ViewError::BadValue(format!(
                "row {line}: time {t} is before the previous row's {}",
                self.last_time
            )));
        }
        let tilt = tilt(&self.at, &row);
        self.peak_tilt = self.peak_tilt.max(tilt);
        if self.fall.is_none() && tilt > self.fall_limit {
            self.fall = Some(Fall {
                time: t,
                x: row[self.at.x],
                y: row[self.at.y],
                tilt,
            });
        }
        if self.source_rows % self.stride == 0 {
            if self.rows() == self.max_rows {
                self.halve();
            }
            // The stride may have doubled: this row then falls inside the last kept row's span.
            if self.source_rows % self.stride == 0 {
                self.values.extend_from_slice(&row);
                self.last_kept = true;
            } else {
                self.merge_impulses_into_last(&row);
                self.last_kept = false;
            }
        } else {
            self.merge_impulses_into_last(&row);
            self.last_kept = false;
        }
        debug_assert_eq!(row.len(), w);
        self.last_time = t;
        self.last = row;
        self.source_rows += 1;
        Ok(())
    }

    fn merge_impulses_into_last(&mut self, row: &[f64]) {
        let w = self.width();
        let start = self.values.len() - w;
        for (k, &v) in row.iter().enumerate() {
            if self.impulse[k] && v.abs() > self.values[start + k].abs() {
                self.values[start + k] = v;
            }
        }
    }

    /// Keeps every other row (the stride doubles), each taking the larger force of the pair.
    fn halve(&mut self) {
        let w = self.width();
        let n = self.rows();
        let mut kept = 0;
        for pair in (0..n).step_by(2) {
            let (a, b) = (pair * w, (pair + 1) * w);
            for k in 0..w {
                let mut v = self.values[a + k];
                if self.impulse[k] && pair + 1 < n && self.values[b + k].abs() > v.abs() {
                    v = self.values[b + k];
                }
                self.values[kept * w + k] = v;
            }
            kept += 1;
        }
        self.values.truncate(kept * w);
        self.stride *= 2;
    }

    /// The finished trace: the last source row is appended if it was not kept, so the page ends
    /// where the recording ends.
    pub fn finish(mut self) -> Result<Trace, ViewError> {
        if self.source_rows == 0 {
            return Err(ViewError::BadValue("the recording has no rows".into()));
        }
        if !self.last_kept {
            let last = std::mem::take(&mut self.last);
            self.values.extend_from_slice(&last);
        }
        Ok(self)
    }

    /// Column `name` of the kept rows.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.selection.index(name)?;
        Some(
            self.values
                .chunks_exact(self.width())
                .map(|r| r[k])
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn selection(extra: &[&str]) -> (Vec<&'static str>, Selection) {
        let mut h: Vec<&'static str> = crate::columns::REQUIRED.to_vec();
        for e in extra {
            h.push(Box::leak(e.to_string().into_boxed_str()));
        }
        let s = Selection::from_header(&h).unwrap();
        (h, s)
    }

    /// A trace of `n` rows at 10 ms of a run tilting linearly from 0 to `n` mrad about x, with
    /// a push of 5 N in row `push` only.
    fn run(n: usize, max_rows: usize, push: usize) -> Trace {
        let (h, s) = selection(&["F_x"]);
        let mut tr = Trace::new(s, max_rows, 0.5);
        for r in 0..n {
            let row: Vec<f64> = h
                .iter()
                .map(|c| match *c {
                    "time" => r as f64 * 0.01,
                    "theta_x" => r as f64 * 1e-3,
                    "x_k" => 2.0 * r as f64,
                    "F_x" if r == push => 5.0,
                    _ => 0.0,
                })
                .collect();
            tr.push(r + 2, |k| Ok(row[k])).unwrap();
        }
        tr.finish().unwrap()
    }

    #[test]
    fn a_short_run_is_kept_whole() {
        let tr = run(100, 128, 7);
        assert_eq!((tr.rows(), tr.stride, tr.source_rows), (100, 1, 100));
        assert_eq!(tr.column("F_x").unwrap()[7], 5.0);
        assert!(tr.fall.is_none());
        assert!((tr.peak_tilt - 0.099).abs() < 1e-12);
    }

    #[test]
    fn a_long_run_is_thinned_evenly_and_keeps_its_end_and_its_push() {
        let tr = run(10_001, 1000, 4_321);
        // 10 001 rows into at most 1000: stride 16, rows 0, 16, ..., 9984 and the last row.
        assert_eq!(tr.stride, 16);
        let t = tr.column("time").unwrap();
        assert_eq!(t.len(), 626);
        assert!(t
            .windows(2)
            .take(624)
            .all(|w| (w[1] - w[0] - 0.16).abs() < 1e-9));
        assert_eq!(*t.last().unwrap(), 100.0);
        // The push of one row (4321 = 16 * 270 + 1) is in the kept row 270.
        let f = tr.column("F_x").unwrap();
        assert_eq!(f[270], 5.0);
        assert_eq!(f.iter().filter(|&&v| v != 0.0).count(), 1);
        // The fall is found in the full-rate rows: the first tilt above 0.5 rad is row 501.
        let fall = tr.fall.unwrap();
        assert!(
            (fall.time - 5.01).abs() < 1e-9 && fall.x == 1002.0,
            "{fall:?}"
        );
    }

    #[test]
    fn bad_rows_are_named() {
        let (h, s) = selection(&[]);
        let h = &h;
        let mut tr = Trace::new(s.clone(), 10, 1.0);
        let cells = |t: f64, x: f64| {
            move |k: usize| {
                Ok(if h[k] == "time" {
                    t
                } else if h[k] == "x_k" {
                    x
                } else {
                    0.0
                })
            }
        };
        tr.push(2, cells(1.0, 0.0)).unwrap();
        let e = tr.push(3, cells(0.5, 0.0)).unwrap_err().to_string();
        assert!(e.contains("row 3") && e.contains("before"), "{e}");
        let mut tr = Trace::new(s.clone(), 10, 1.0);
        let e = tr.push(7, cells(0.0, f64::NAN)).unwrap_err().to_string();
        assert!(e.contains("row 7, column x_k: NaN"), "{e}");
        let e = Trace::new(s, 10, 1.0).finish().unwrap_err().to_string();
        assert!(e.contains("no rows"), "{e}");
    }
}
