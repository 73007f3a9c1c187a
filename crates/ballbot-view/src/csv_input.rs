//! Reading a recording from a CSV file row by row: ours (`ballbot scenario`, `ballbot ssp`),
//! FMPy's `write_csv` (`"time","theta_x",...`), `numpy.savetxt` with a header (`# time,...`) or
//! a user's own. Only the columns the page uses are parsed, so extra columns may hold anything.

use std::path::Path;

use crate::columns::Selection;
use crate::trace::Trace;
use crate::ViewError;

/// The header's names: quotes (the csv reader) and spaces removed, and the `#` that
/// `numpy.savetxt` puts before a header.
fn names(header: &csv::StringRecord) -> Vec<String> {
    header
        .iter()
        .enumerate()
        .map(|(k, h)| {
            let h = h.trim();
            let h = if k == 0 {
                h.trim_start_matches('#').trim()
            } else {
                h
            };
            h.trim_matches('"').to_string()
        })
        .collect()
}

/// Reads `path` into a trace keeping at most `max_rows` rows (see [`Trace`]).
pub fn read(path: &Path, max_rows: usize, fall_limit: f64) -> Result<Trace, ViewError> {
    let at = |e: ViewError| e.in_file(path);
    let io = |e: csv::Error| ViewError::Io(format!("cannot read {}: {e}", path.display()));
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(false)
        .from_path(path)
        .map_err(io)?;
    let mut record = csv::StringRecord::new();
    if !r.read_record(&mut record).map_err(io)? {
        return Err(at(ViewError::BadValue("the file is empty".into())));
    }
    let header = names(&record);
    let refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let selection = Selection::from_header(&refs).map_err(at)?;
    let mut trace = Trace::new(selection, max_rows, fall_limit);
    let mut line = 1;
    loop {
        match r.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                return Err(ViewError::BadValue(format!("{}: {e}", path.display())));
            }
        }
        line += 1;
        let cells = &record;
        trace
            .push(line, |k| {
                let c = cells.get(k).unwrap_or("").trim();
                c.parse::<f64>().map_err(|_| {
                    ViewError::BadValue(format!(
                        "row {line}, column {}: {c:?} is not a number",
                        header[k]
                    ))
                })
            })
            .map_err(at)?;
    }
    trace.finish().map_err(at)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, text: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("ballbot-view-csv-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn fmpy_and_numpy_headers_are_read() {
        let fmpy = file(
            "fmpy.csv",
            "\"time\",\"theta_x\",\"theta_y\",\"theta_z\",\"x_k\",\"y_k\",\"flag\"\n\
             0,0.0349,0,0,0,0,True\n0.01,0.035,0,0,0,0.001,False\n",
        );
        let tr = read(&fmpy, 100, 1.0).unwrap();
        assert_eq!(tr.column("theta_x").unwrap(), [0.0349, 0.035]);
        assert_eq!(tr.column("y_k").unwrap(), [0.0, 0.001]);
        let numpy = file(
            "numpy.csv",
            "# time,theta_x,theta_y,theta_z,x_k,y_k\n0.0,1e-2,0,0,0,0\n",
        );
        assert_eq!(
            read(&numpy, 100, 1.0).unwrap().column("theta_x").unwrap(),
            [0.01]
        );
    }

    #[test]
    fn bad_files_get_one_line_naming_file_row_and_column() {
        let e = read(&file("short.csv", "time,theta_x\n0,0\n"), 10, 1.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("short.csv") && e.contains("missing columns theta_y"),
            "{e}"
        );
        let e = read(
            &file(
                "text.csv",
                "time,theta_x,theta_y,theta_z,x_k,y_k\n0,0,0,0,0,0\n0.1,0,0,0,abc,0\n",
            ),
            10,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("text.csv") && e.contains("row 3, column x_k: \"abc\""),
            "{e}"
        );
        let e = read(
            &file(
                "ragged.csv",
                "time,theta_x,theta_y,theta_z,x_k,y_k\n0,0,0\n",
            ),
            10,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("ragged.csv"), "{e}");
        let e = read(&file("empty.csv", ""), 10, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty.csv") && e.contains("empty"), "{e}");
        let e = read(Path::new("/nonexistent/run.csv"), 10, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot read /nonexistent/run.csv"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }
}
