//! The files a sweep writes beside its table: summary.md, and the figures (heat_map.svg for a
//! 2-D grid; histograms.svg, and scatter.svg when two or more parameters vary).

use std::path::Path;

use crate::plan::Plan;
use crate::plots::{heat_map, histograms, metric_label, scatter};
use crate::row::SweepRow;
use crate::statistics::SweepStatistics;
use crate::target::label;

pub const SUMMARY_FILE: &str = "summary.md";
pub const HEAT_MAP_FILE: &str = "heat_map.svg";
pub const HISTOGRAMS_FILE: &str = "histograms.svg";
pub const SCATTER_FILE: &str = "scatter.svg";

/// Writes the summary and the figures of `rows` into `out`.
pub fn write_outputs(plan: &Plan, rows: &[SweepRow], out: &Path) -> Result<(), String> {
    let names = &plan.design.names;
    let stats = SweepStatistics::new(names, rows);
    let title = format!(
        "{}: {} over {}",
        plan.scenario.name,
        plan.design.kind(),
        names.join(", ")
    );
    let path = out.join(SUMMARY_FILE);
    std::fs::write(&path, stats.markdown(&title))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    histograms(
        &out.join(HISTOGRAMS_FILE),
        rows,
        &format!("{title}: metrics (green ok, orange failed, red fell, grey error)"),
    )?;
    match plan.design.grid_axes() {
        Some([xs, ys]) => heat_map(
            &out.join(HEAT_MAP_FILE),
            (&label(&names[0]), &label(&names[1])),
            (xs, ys),
            rows,
            plan.heat_map_metric,
            &format!(
                "{}: {} over {} x {}",
                plan.scenario.name,
                metric_label(plan.heat_map_metric),
                names[0],
                names[1],
            ),
        )?,
        _ if names.len() >= 2 => {
            let top: Vec<usize> = stats
                .influence
                .iter()
                .filter_map(|(n, _)| names.iter().position(|m| m == n))
                .chain(0..names.len())
                .fold(Vec::new(), |mut v, k| {
                    if !v.contains(&k) {
                        v.push(k);
                    }
                    v
                });
            let (a, b) = (top[0], top[1]);
            scatter(
                &out.join(SCATTER_FILE),
                (&label(&names[a]), &label(&names[b])),
                (a, b),
                rows,
                &if stats.influence.is_empty() {
                    format!(
                        "{}: the first two parameters (every run has the same outcome)",
                        plan.scenario.name
                    )
                } else {
                    format!(
                        "{}: the two parameters most correlated with failure",
                        plan.scenario.name
                    )
                },
            )?
        }
        _ => {}
    }
    Ok(())
}
