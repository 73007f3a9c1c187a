//! The table file `runs.csv`: rows appended and written out as runs finish (so an interrupted
//! sweep keeps them), read back on resume and merge, and finally rewritten in run order.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;

use crate::row::{csv_line, SweepRow};
use crate::SweepError;

/// The table's file name in the output directory.
pub const TABLE_FILE: &str = "runs.csv";

/// The table open for appending.
#[derive(Debug)]
pub struct TableAppender {
    file: File,
    path: String,
}

/// Reads the complete lines of a table whose header must be `header`. A last line without its
/// newline (the process was killed while writing it) is not a row; `cut` removes it from the file.
pub fn read_rows(path: &Path, header: &[String], cut: bool) -> Result<Vec<SweepRow>, SweepError> {
    read_rows_text(path, header, cut).map_err(SweepError::Input)
}

pub(crate) fn read_rows_text(
    path: &Path,
    header: &[String],
    cut: bool,
) -> Result<Vec<SweepRow>, String> {
    let at = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {at}: {e}"))?;
    let complete = bytes.iter().rposition(|b| *b == b'\n').map_or(0, |k| k + 1);
    if cut && complete < bytes.len() {
        let f = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| format!("cannot open {at}: {e}"))?;
        f.set_len(complete as u64)
            .map_err(|e| format!("cannot cut {at}: {e}"))?;
    }
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(&bytes[..complete]);
    let mut records = r.records();
    let first = records
        .next()
        .ok_or_else(|| format!("{at} is empty: not a sweep table"))?
        .map_err(|e| format!("{at}: {e}"))?;
    let got: Vec<&str> = first.iter().collect();
    if got != header.iter().map(String::as_str).collect::<Vec<_>>() {
        return Err(format!(
            "{at} has the columns {}, but this sweep writes {}: a table of another sweep",
            got.join(","),
            header.join(",")
        ));
    }
    let n = header.len() - 1 - crate::row::METRIC_COLUMNS.len() - 2;
    let mut rows = Vec::new();
    for (k, rec) in records.enumerate() {
        let rec = rec.map_err(|e| format!("{at}: {e}"))?;
        rows.push(SweepRow::parse(&rec, n, &format!("{at} line {}", k + 2))?);
    }
    Ok(rows)
}

impl TableAppender {
    /// Opens `path` to append rows: a new file starts with the header; an existing one is
    /// refused unless `resume`, then read (its finished rows are returned) and appended to.
    pub fn open(
        path: &Path,
        header: &[String],
        resume: bool,
    ) -> Result<(TableAppender, Vec<SweepRow>), String> {
        let at = path.display().to_string();
        let exists = path.exists();
        if exists && !resume {
            return Err(format!(
                "{at} exists: pass --resume to continue that sweep, or choose another --out"
            ));
        }
        let rows = if exists {
            read_rows_text(path, header, true)?
        } else {
            Vec::new()
        };
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| format!("cannot open {at}: {e}"))?;
        if !exists {
            file.write_all(csv_line(header).as_bytes())
                .map_err(|e| format!("cannot write {at}: {e}"))?;
        }
        Ok((TableAppender { file, path: at }, rows))
    }

    /// Appends one row in a single write, so the file holds whole rows whenever the process stops.
    pub fn append(&mut self, row: &SweepRow) -> Result<(), String> {
        self.file
            .write_all(row.line().as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|e| format!("cannot write {}: {e}", self.path))
    }
}

/// Writes the whole table in run order, through a temporary file renamed over `path`, so the
/// table is complete at every moment.
pub fn write_sorted(path: &Path, header: &[String], rows: &mut [SweepRow]) -> Result<(), String> {
    rows.sort_by_key(|r| r.run);
    let mut text = csv_line(header);
    for r in rows.iter() {
        text.push_str(&r.line());
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::row::{header, Status};

    fn row(run: usize) -> SweepRow {
        SweepRow {
            run,
            values: vec![run as f64],
            metrics: None,
            status: Status::Error,
            note: "x".into(),
        }
    }

    #[test]
    fn appends_resumes_cuts_a_partial_line_and_sorts() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join(TABLE_FILE);
        let h = header(&["a".into()]);
        let (mut t, old) = TableAppender::open(&p, &h, false).unwrap();
        assert!(old.is_empty());
        t.append(&row(3)).unwrap();
        t.append(&row(1)).unwrap();
        drop(t);
        assert!(TableAppender::open(&p, &h, false)
            .unwrap_err()
            .contains("--resume"));
        let mut f = OpenOptions::new().append(true).open(&p).unwrap();
        f.write_all(b"2,2.0,,,").unwrap();
        drop(f);
        let (mut t, old) = TableAppender::open(&p, &h, true).unwrap();
        assert_eq!(old.iter().map(|r| r.run).collect::<Vec<_>>(), vec![3, 1]);
        t.append(&row(2)).unwrap();
        let mut rows = read_rows(&p, &h, false).unwrap();
        assert_eq!(rows.len(), 3);
        write_sorted(&p, &h, &mut rows).unwrap();
        let again = read_rows(&p, &h, false).unwrap();
        assert_eq!(
            again.iter().map(|r| r.run).collect::<Vec<_>>(),
            vec![1, 2, 3]
        );
        let other = header(&["b".into()]);
        let e = read_rows(&p, &other, false).unwrap_err();
        assert!(matches!(e, SweepError::Input(_)), "{e:?}");
        assert!(e.to_string().contains("another sweep"), "{e}");
    }
}
