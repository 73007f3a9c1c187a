//! A sweep (or one chunk of it) from start to table and summary: resume from the finished rows,
//! run the rest, sort the table; and the merge of chunk tables into the table of the whole sweep.

use crate::SweepError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::outputs::write_outputs;
use crate::plan::Plan;
use crate::row::{header, SweepRow};
use crate::runner::run_parallel;
use crate::table::{read_rows, write_sorted, TableAppender, TABLE_FILE};

/// Chunk `k` of `n` (1-based): a contiguous slice of the run list, the same for every machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chunk {
    pub k: usize,
    pub n: usize,
}

impl FromStr for Chunk {
    type Err = String;
    fn from_str(s: &str) -> Result<Chunk, String> {
        let bad = || format!("--chunk {s:?}: expected k/n with 1 <= k <= n, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Chunk { k, n })
    }
}

impl Chunk {
    /// The runs of this chunk out of `runs`.
    pub fn range(&self, runs: usize) -> std::ops::Range<usize> {
        let at = |j: usize| ((runs as u128 * j as u128) / self.n as u128) as usize;
        at(self.k - 1)..at(self.k)
    }
}

/// How far a sweep has come, for a progress bar.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    pub done: usize,
    pub total: usize,
    /// Rows kept from an earlier, interrupted run.
    pub kept: usize,
}

/// What one sweep command did.
#[derive(Clone, Debug)]
pub struct SweepResult {
    pub rows: Vec<SweepRow>,
    pub ran: usize,
    pub kept: usize,
    pub table: PathBuf,
}

/// Rows read from a table must be this design's: same run range and the same parameter values
/// (compared as the table writes them, so a different seed or file is caught).
fn check_rows(
    plan: &Plan,
    rows: &[SweepRow],
    range: &std::ops::Range<usize>,
    at: &Path,
) -> Result<(), String> {
    for r in rows {
        if !range.contains(&r.run) {
            return Err(format!(
                "{}: run {} is outside runs {}..{} of this sweep or chunk",
                at.display(),
                r.run,
                range.start,
                range.end
            ));
        }
        let mut want = r.clone();
        want.values = plan
            .design
            .point(r.run)
            .unwrap_or_else(|_| vec![f64::NAN; r.values.len()]);
        if want.line() != r.line() {
            return Err(format!(
                "{}: run {} has other parameter values than this sweep makes (another seed or SWEEP.toml?)",
                at.display(),
                r.run
            ));
        }
    }
    Ok(())
}

/// Runs the sweep (or `chunk` of it) into `out/runs.csv` on `jobs` threads, keeping the rows
/// of an interrupted earlier run with `resume`, and writes the summary and plots of the rows
/// in the table.
pub fn execute(
    plan: &Plan,
    out: &Path,
    chunk: Option<Chunk>,
    jobs: usize,
    resume: bool,
    progress: &mut dyn FnMut(Progress),
) -> Result<SweepResult, SweepError> {
    std::fs::create_dir_all(out)
        .map_err(|e| SweepError::output(format!("cannot create {}: {e}", out.display())))?;
    let range = chunk.map_or(0..plan.design.runs(), |c| c.range(plan.design.runs()));
    let head = header(&plan.design.names);
    let path = out.join(TABLE_FILE);
    let (mut table, old) = TableAppender::open(&path, &head, resume).map_err(SweepError::Input)?;
    check_rows(plan, &old, &range, &path).map_err(SweepError::Input)?;
    let mut by_run: BTreeMap<usize, SweepRow> = BTreeMap::new();
    for r in old {
        by_run.entry(r.run).or_insert(r);
    }
    let kept = by_run.len();
    let pending: Vec<usize> = range.clone().filter(|i| !by_run.contains_key(i)).collect();
    let total = range.len();
    progress(Progress {
        done: kept,
        total,
        kept,
    });
    let mut done = kept;
    run_parallel(plan, &pending, jobs, |row| {
        table.append(&row).map_err(SweepError::output)?;
        by_run.insert(row.run, row);
        done += 1;
        progress(Progress { done, total, kept });
        Ok(())
    })?;
    drop(table);
    let mut rows: Vec<SweepRow> = by_run.into_values().collect();
    write_sorted(&path, &head, &mut rows).map_err(SweepError::output)?;
    write_outputs(plan, &rows, out).map_err(SweepError::output)?;
    Ok(SweepResult {
        rows,
        ran: pending.len(),
        kept,
        table: path,
    })
}

/// Combines chunk tables (each a directory holding runs.csv, or the file itself) into the table
/// of the whole sweep in `out`, with its summary and plots. Every run must be there exactly once
/// (a run in two tables must be the same row).
pub fn merge(plan: &Plan, inputs: &[PathBuf], out: &Path) -> Result<SweepResult, SweepError> {
    if inputs.is_empty() {
        return Err(SweepError::Input(
            "--merge needs the chunk tables (directories or runs.csv files)".into(),
        ));
    }
    let head = header(&plan.design.names);
    let all = 0..plan.design.runs();
    let mut by_run: BTreeMap<usize, SweepRow> = BTreeMap::new();
    for input in inputs {
        let file = if input.is_dir() {
            input.join(TABLE_FILE)
        } else {
            input.clone()
        };
        let rows = read_rows(&file, &head, false)?;
        check_rows(plan, &rows, &all, &file).map_err(SweepError::Input)?;
        for r in rows {
            if let Some(prev) = by_run.get(&r.run) {
                if prev.line() != r.line() {
                    return Err(SweepError::Input(format!(
                        "{}: run {} differs from the same run in an earlier table",
                        file.display(),
                        r.run
                    )));
                }
            }
            by_run.insert(r.run, r);
        }
    }
    let missing: Vec<usize> = all.clone().filter(|i| !by_run.contains_key(i)).collect();
    if let Some(first) = missing.first() {
        return Err(SweepError::Input(format!(
            "the tables hold {} of {} runs: {} missing (the first is run {first}); finish those chunks (--resume) first",
            by_run.len(),
            all.len(),
            missing.len()
        )));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| SweepError::output(format!("cannot create {}: {e}", out.display())))?;
    let path = out.join(TABLE_FILE);
    let mut rows: Vec<SweepRow> = by_run.into_values().collect();
    write_sorted(&path, &head, &mut rows).map_err(SweepError::output)?;
    write_outputs(plan, &rows, out).map_err(SweepError::output)?;
    Ok(SweepResult {
        rows,
        ran: 0,
        kept: 0,
        table: path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_partition_the_runs() {
        for runs in [0, 1, 7, 100, 1001] {
            for n in 1..9 {
                let mut next = 0;
                for k in 1..=n {
                    let r = Chunk { k, n }.range(runs);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
        assert_eq!("2/8".parse::<Chunk>().unwrap(), Chunk { k: 2, n: 8 });
        for bad in ["0/3", "4/3", "x/2", "3", "1/0"] {
            assert!(
                bad.parse::<Chunk>().unwrap_err().contains("--chunk"),
                "{bad}"
            );
        }
    }
}
