//! A sweep on both plants (`plant = "both"`, docs/SWEEPS.md): the two tables side by side, where
//! the planar and the 3-D plant disagree about success. Writes comparison.md and, for a 2-D grid,
//! comparison.svg beside the two sweeps' directories.

use std::collections::BTreeMap;
use std::path::Path;

use crate::plan::Plan;
use crate::plots::disagreement_map;
use crate::row::{Status, SweepRow};
use crate::target::label;
use crate::SweepError;

pub const COMPARISON_FILE: &str = "comparison.md";
pub const COMPARISON_FIGURE: &str = "comparison.svg";

/// How the two plants' outcomes pair up, over the runs both tables hold.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Agreement {
    pub both_ok: usize,
    pub neither_ok: usize,
    /// Runs ok on the first plant (planar) only.
    pub only_first: Vec<usize>,
    /// Runs ok on the second plant (3-D) only.
    pub only_second: Vec<usize>,
}

impl Agreement {
    pub fn of(first: &[SweepRow], second: &[SweepRow]) -> Agreement {
        let second: BTreeMap<usize, Status> = second.iter().map(|r| (r.run, r.status)).collect();
        let mut a = Agreement::default();
        for r in first {
            let Some(&other) = second.get(&r.run) else {
                continue;
            };
            match (r.status == Status::Ok, other == Status::Ok) {
                (true, true) => a.both_ok += 1,
                (false, false) => a.neither_ok += 1,
                (true, false) => a.only_first.push(r.run),
                (false, true) => a.only_second.push(r.run),
            }
        }
        a
    }
}

/// Writes comparison.md (and comparison.svg for a 2-D grid) of the plans' rows into `out`.
/// `plans` and `rows` are the planar plant's and the 3-D plant's, in that order.
pub fn write_comparison(
    plans: [&Plan; 2],
    rows: [&[SweepRow]; 2],
    out: &Path,
) -> Result<Agreement, SweepError> {
    let a = Agreement::of(rows[0], rows[1]);
    let (p0, p1) = (plans[0].plant.name(), plans[1].plant.name());
    let names = &plans[0].design.names;
    let by_run = |rows: &[SweepRow]| -> BTreeMap<usize, SweepRow> {
        rows.iter().map(|r| (r.run, r.clone())).collect()
    };
    let (r0, r1) = (by_run(rows[0]), by_run(rows[1]));
    let mut md = format!(
        "# {}: {} over {} on the {p0} and the {p1} plant\n\n\
         | outcome | runs |\n|---|---|\n| both ok | {} |\n| neither ok | {} |\n\
         | only {p0} ok | {} |\n| only {p1} ok | {} |\n",
        plans[0].scenario.name,
        plans[0].design.kind(),
        names.join(", "),
        a.both_ok,
        a.neither_ok,
        a.only_first.len(),
        a.only_second.len()
    );
    let disagreeing: Vec<usize> = a.only_first.iter().chain(&a.only_second).copied().collect();
    if !disagreeing.is_empty() {
        md.push_str(&format!(
            "\nRuns where the plants disagree:\n\n| run | {} | {p0} | {p1} | {p1}: why |\n|---|{}---|---|---|\n",
            names.join(" | "),
            "---|".repeat(names.len())
        ));
        let mut sorted = disagreeing;
        sorted.sort_unstable();
        for run in sorted {
            let (Some(x), Some(y)) = (r0.get(&run), r1.get(&run)) else {
                continue;
            };
            let values: Vec<String> = x.values.iter().map(|v| format!("{v:.4}")).collect();
            let why = if y.note.is_empty() { &x.note } else { &y.note };
            md.push_str(&format!(
                "| {run} | {} | {} | {} | {why} |\n",
                values.join(" | "),
                x.status.name(),
                y.status.name()
            ));
        }
    }
    let path = out.join(COMPARISON_FILE);
    std::fs::write(&path, md)
        .map_err(|e| SweepError::Output(format!("cannot write {}: {e}", path.display())))?;
    if let Some([xs, ys]) = plans[0].design.grid_axes() {
        disagreement_map(
            &out.join(COMPARISON_FIGURE),
            (&label(&names[0]), &label(&names[1])),
            (xs, ys),
            (p0, p1),
            (rows[0], rows[1]),
            &format!(
                "{}: where the {p0} and the {p1} plant disagree about success",
                plans[0].scenario.name
            ),
        )
        .map_err(SweepError::Output)?;
    }
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: usize, status: Status) -> SweepRow {
        SweepRow {
            run,
            values: vec![run as f64],
            metrics: None,
            status,
            note: String::new(),
        }
    }

    #[test]
    fn outcomes_pair_up_by_run() {
        let planar = [
            row(0, Status::Ok),
            row(1, Status::Ok),
            row(2, Status::Fell),
            row(3, Status::Failed),
            row(4, Status::Ok),
        ];
        let three_d = [
            row(4, Status::Ok),
            row(0, Status::Ok),
            row(1, Status::Fell),
            row(2, Status::Ok),
            row(3, Status::Error),
        ];
        let a = Agreement::of(&planar, &three_d);
        assert_eq!(
            a,
            Agreement {
                both_ok: 2,
                neither_ok: 1,
                only_first: vec![1],
                only_second: vec![2],
            }
        );
    }
}
