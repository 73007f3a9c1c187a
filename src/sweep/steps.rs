//! [`run`]: `ballbot sweep` from the file to the table and summary, or the merge of chunk tables.

use std::path::PathBuf;
use std::time::Instant;

use ballbot_master::scenarios::FmuSet;
use ballbot_master::set_interrupt_note;
use ballbot_master::{check_writable, check_writable_dir};
use ballbot_sweep::outputs::{HEAT_MAP_FILE, HISTOGRAMS_FILE, SCATTER_FILE, SUMMARY_FILE};
use ballbot_sweep::table::TABLE_FILE;
use ballbot_sweep::{execute, merge, Plan, SweepSpec};

use super::args::SweepArgs;
use super::progress::SweepBar;

/// `--fmu-dir`, else where fmu-build puts the FMUs (as the other subcommands look for them).
fn fmu_dir(args: &SweepArgs) -> PathBuf {
    args.fmu_dir
        .clone()
        .unwrap_or_else(crate::fmu_dir::default_dir)
}

/// Runs the command and returns what it prints: the summary and where the files are.
pub fn run(args: &SweepArgs) -> Result<String, String> {
    let spec = SweepSpec::load(&args.file)?;
    let fmus = FmuSet::in_dir(&fmu_dir(args));
    crate::fmu_dir::require(&fmus, "--fmu-dir", None)?;
    let plan = Plan::new(&spec, &fmus).map_err(|e| format!("{}: {e}", args.file.display()))?;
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
        let table = out.join(TABLE_FILE);
        execute(&plan, &out, args.chunk, jobs, args.resume, &mut |p| {
            set_interrupt_note(format!(
                "{} of {} runs are in {}; the same command with --resume runs the rest",
                p.done,
                p.total,
                table.display()
            ));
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
