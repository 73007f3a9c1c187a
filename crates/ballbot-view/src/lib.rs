//! A self-contained 3-D replay page of a ballbot recording (docs/VIEWER.md): one HTML file with
//! three.js, the page's script and the (thinned) data inline, that opens offline by a double
//! click. The input is a table of named columns over time; this crate knows nothing of FMI.
//!
//! ```no_run
//! let info = ballbot_view::PageInfo::titled("balance", "LQR from a 2 deg tilt");
//! let html = ballbot_view::page_from_csv(std::path::Path::new("out/balance.csv"), &info)?;
//! std::fs::write("out/balance.html", html).unwrap();
//! # Ok::<(), ballbot_view::ViewError>(())
//! ```

use std::fmt;
use std::path::Path;

pub mod columns;
pub mod csv_input;
pub mod encode;
pub mod page;
pub mod trace;

pub use columns::{Selection, OPTIONAL, QUATERNION, REQUIRED};
pub use trace::{Fall, Trace};

/// Rows a page shows at most: a 60 s run at 125 Hz (7501 rows) is shown whole, a longer one is
/// thinned evenly (the CSV keeps everything).
pub const DISPLAY_ROWS: usize = 8192;

/// The fall limit of the robustness sweeps' default criteria (docs/SWEEPS.md): a tilt beyond
/// it is a fall.
pub const FALL_TILT_DEG: f64 = 20.0;

/// The robot's dimensions as drawn (docs/INTERFACE.md's parameters of the same names).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Ball radius [m].
    pub r_k: f64,
    /// Height of the centre of mass above the ball centre [m].
    pub l: f64,
    /// Omni-wheel radius [m].
    pub r_w: f64,
    /// Omni-wheel zenith angle [rad].
    pub alpha: f64,
    /// Azimuth spacing of the wheels [rad] (wheel i at -(i-1) beta).
    pub beta: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            r_k: 0.115,
            l: 0.19,
            r_w: 0.050,
            alpha: std::f64::consts::FRAC_PI_4,
            beta: 2.0943951023931953,
        }
    }
}

impl Geometry {
    /// The defaults with every `(name, value)` of the plant's parameters (docs/INTERFACE.md's
    /// names; others are ignored) applied in order: a scenario's plant settings, a parameter
    /// file's fields.
    pub fn from_named<'a>(values: impl IntoIterator<Item = (&'a str, f64)>) -> Geometry {
        let mut g = Geometry::default();
        for (name, v) in values {
            match name {
                "r_k" => g.r_k = v,
                "l" => g.l = v,
                "r_w" => g.r_w = v,
                "alpha" => g.alpha = v,
                "beta" => g.beta = v,
                _ => {}
            }
        }
        g
    }

    fn check(&self) -> Result<(), ViewError> {
        let fields = [
            ("r_k", self.r_k, 1e-3, 10.0),
            ("l", self.l, 0.0, 10.0),
            ("r_w", self.r_w, 1e-3, 10.0),
            ("alpha", self.alpha, 1e-3, std::f64::consts::FRAC_PI_2),
            ("beta", self.beta, 1e-3, std::f64::consts::PI),
        ];
        for (name, v, lo, hi) in fields {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(ViewError::BadValue(format!(
                    "geometry {name} = {v}: must be between {lo} and {hi}"
                )));
            }
        }
        Ok(())
    }
}

/// What the page says about the run and how it draws the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct PageInfo {
    /// Shown as the page's title (a scenario's name, a file's name).
    pub title: String,
    /// One line under the title.
    pub description: String,
    pub geometry: Geometry,
    /// A tilt beyond this is marked as the fall [deg].
    pub fall_tilt_deg: f64,
    /// Rows shown at most ([`DISPLAY_ROWS`]).
    pub max_rows: usize,
}

impl PageInfo {
    pub fn titled(title: &str, description: &str) -> PageInfo {
        PageInfo {
            title: title.into(),
            description: description.into(),
            geometry: Geometry::default(),
            fall_tilt_deg: FALL_TILT_DEG,
            max_rows: DISPLAY_ROWS,
        }
    }

    fn check(&self) -> Result<(), ViewError> {
        self.geometry.check()?;
        if !(self.fall_tilt_deg.is_finite() && self.fall_tilt_deg > 0.0) {
            return Err(ViewError::BadValue(format!(
                "fall tilt {} deg: must be a positive number",
                self.fall_tilt_deg
            )));
        }
        Ok(())
    }
}

/// Why no page was made: one line naming the file, row, column or value at fault.
#[derive(Clone, Debug, PartialEq)]
pub enum ViewError {
    /// Required columns (or part of the quaternion) are not in the header.
    MissingColumns(String),
    /// A cell that is not a finite number, time going back, a row of the wrong length, no rows.
    BadValue(String),
    /// The file cannot be read.
    Io(String),
}

impl ViewError {
    fn message(&self) -> &str {
        match self {
            ViewError::MissingColumns(m) | ViewError::BadValue(m) | ViewError::Io(m) => m,
        }
    }

    /// The same error, its message starting with the file's name.
    pub fn in_file(self, path: &Path) -> ViewError {
        let m = format!("{}: {}", path.display(), self.message());
        match self {
            ViewError::MissingColumns(_) => ViewError::MissingColumns(m),
            ViewError::BadValue(_) => ViewError::BadValue(m),
            ViewError::Io(_) => ViewError::Io(m),
        }
    }
}

impl fmt::Display for ViewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.message())
    }
}

impl std::error::Error for ViewError {}

/// The page of a recording held in memory: `header` names the cells of each row (`time` among
/// them, anywhere), `rows` are the samples in time order.
pub fn page<'a>(
    header: &[&str],
    rows: impl IntoIterator<Item = &'a [f64]>,
    info: &PageInfo,
) -> Result<String, ViewError> {
    info.check()?;
    let selection = Selection::from_header(header)?;
    let mut trace = Trace::new(selection, info.max_rows, info.fall_tilt_deg.to_radians());
    for (k, row) in rows.into_iter().enumerate() {
        if row.len() != header.len() {
            return Err(ViewError::BadValue(format!(
                "row {k}: {} values for {} columns",
                row.len(),
                header.len()
            )));
        }
        trace.push(k, |c| Ok(row[c]))?;
    }
    Ok(page::html(&trace.finish()?, info))
}

/// The page of a CSV recording (ours, FMPy's, or any with a header of our column names); only
/// [`DISPLAY_ROWS`] rows are held in memory, however long the file.
pub fn page_from_csv(path: &Path, info: &PageInfo) -> Result<String, ViewError> {
    info.check()?;
    let trace = csv_input::read(path, info.max_rows, info.fall_tilt_deg.to_radians())?;
    Ok(page::html(&trace, info))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A recording of `n` rows at 8 ms with every column the page uses, moving in all of them.
    fn recording(n: usize) -> (Vec<&'static str>, Vec<Vec<f64>>) {
        let header: Vec<&str> = REQUIRED.iter().chain(&OPTIONAL).copied().collect();
        let rows = (0..n)
            .map(|k| {
                let t = k as f64 * 0.008;
                (0..header.len())
                    .map(|c| {
                        if c == 0 {
                            t
                        } else {
                            (t * (1.0 + c as f64)).sin() * 0.1
                        }
                    })
                    .collect()
            })
            .collect();
        (header, rows)
    }

    #[test]
    fn a_60_s_run_at_125_hz_is_shown_whole_in_at_most_2_mb() {
        let (header, rows) = recording(7501);
        let html = page(
            &header,
            rows.iter().map(Vec::as_slice),
            &PageInfo::titled("t", ""),
        )
        .unwrap();
        assert!(html.len() <= 2 * 1024 * 1024, "{} bytes", html.len());
        assert!(html.contains("\"rows\":7501,\"sourceRows\":7501,\"stride\":1"));
        // One file: nothing in it names another (three.js names the XHTML namespace, an
        // identifier that is never fetched).
        for word in ["src=", "href=", "@import", "url("] {
            assert!(!html.contains(word), "{word}");
        }
        for (k, _) in html.match_indices("://") {
            assert!(
                html[k..].starts_with("://www.w3.org/"),
                "{}",
                &html[k.saturating_sub(20)..k + 40]
            );
        }
    }

    #[test]
    fn bad_rows_and_settings_are_refused_with_one_line() {
        let (header, rows) = recording(3);
        let short = [rows[0].as_slice(), &rows[1][..4]];
        let e = page(&header, short, &PageInfo::titled("t", "")).unwrap_err();
        assert_eq!(e.to_string(), "row 1: 4 values for 17 columns");
        let mut info = PageInfo::titled("t", "");
        info.geometry.r_k = -1.0;
        let e = page(&header, rows.iter().map(Vec::as_slice), &info).unwrap_err();
        assert!(e.to_string().starts_with("geometry r_k = -1"), "{e}");
        let e = page(&header, std::iter::empty(), &PageInfo::titled("t", "")).unwrap_err();
        assert!(e.to_string().contains("no rows"), "{e}");
    }

    #[test]
    fn geometry_comes_from_named_plant_values() {
        let g = Geometry::from_named([("r_k", 0.12), ("M_k", 0.62), ("l", 0.3), ("r_k", 0.125)]);
        assert_eq!((g.r_k, g.l, g.r_w), (0.125, 0.3, 0.050));
    }
}
