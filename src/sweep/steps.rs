//! [`run`]: `ballbot sweep` from the file to the table and summary, or the merge of chunk tables.

use std::path::PathBuf;
use std::time::Instant;

use ballbot_master::output_guard::{check_writable, check_writable_dir};
use ballbot_master::scenarios::FmuSet;
use ballbot_sweep::outputs::{HEAT_MAP_FILE, HISTOGRAMS_FILE, SCATTER_FILE, SUMMARY_FILE};
use ballbot_sweep::table::TABLE_FILE;
use ballbot_sweep::{execute, merge, Plan, SweepSpec};

use super::args::SweepArgs;
use super::progress::SweepBar;

/// Where fmu-build puts the FMUs (as the other subcommands look for them).
fn fmu_dir(args: &SweepArgs) -> PathBuf {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    args.fmu_dir
        .clone()
        .or_else(|| var("FMU_DIR"))
        .unwrap_or_else(|| {
            var("CARGO_TARGET_DIR")
                .unwrap_or_else(|| PathBuf::from("target"))
                .join("fmu")
        })
}

/// Runs the command and returns what it prints: the summary and where the files are.
pub fn run(args: &SweepArgs) -> Result<String, String> {
    let spec = SweepSpec::load(&args.file)?;
    let plan = Plan::new(&spec, &FmuSet::in_dir(&fmu_dir(args)))
        .map_err(|e| format!("{}: {e}", args.file.display()))?;
    if args.check {
        return Ok(format!(
            "{}: {} runs of {} ({} over {})",
            args.file.display(),
            plan.design.runs(),
            plan.scenario.name,
            plan.design.kind(),
            plan.design.names.join(", ")
        ));
    }
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_stem()
            .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out").join(stem)
    });
    // Everything the sweep writes, before the first run.
    check_writable_dir(&out)?;
    for name in [
        TABLE_FILE,
        SUMMARY_FILE,
        HEAT_MAP_FILE,
        HISTOGRAMS_FILE,
        SCATTER_FILE,
    ] {
        check_writable(&out.join(name))?;
    }
    let start = Instant::now();
    let result = if args.merge.is_empty() {
        let jobs = args.jobs.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |j| j as usize,
        );
        let mut bar = SweepBar::new(!args.quiet);
        execute(&plan, &out, args.chunk, jobs, args.resume, &mut |p| {
            bar.show(p)
        })?
    } else {
        merge(&plan, &args.merge, &out)?
    };
    let seconds = start.elapsed().as_secs_f64();
    let summary = std::fs::read_to_string(out.join(SUMMARY_FILE)).unwrap_or_default();
    let what = if args.merge.is_empty() {
        format!(
            "{} runs in the table: {} ran in {seconds:.1} s ({:.2} runs/s), {} kept from the earlier run",
            result.rows.len(),
            result.ran,
            result.ran as f64 / seconds.max(1e-9),
            result.kept
        )
    } else {
        format!(
            "{} runs merged from {} tables",
            result.rows.len(),
            args.merge.len()
        )
    };
    Ok(format!(
        "{summary}\n{what}\nwritten: {} and the summary and figures in {}",
        result.table.display(),
        out.display()
    ))
}
