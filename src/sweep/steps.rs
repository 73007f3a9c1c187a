//! [`run`]: `ballbot sweep` from the file to the table and summary, or the merge of chunk tables.

use std::path::{Path, PathBuf};
use std::time::Instant;

use ballbot_master::scenarios::FmuSet;
use ballbot_master::set_interrupt_note;
use ballbot_master::{check_writable, check_writable_dir};
use ballbot_sweep::compare::{write_comparison, COMPARISON_FIGURE, COMPARISON_FILE};
use ballbot_sweep::outputs::{HEAT_MAP_FILE, HISTOGRAMS_FILE, SCATTER_FILE, SUMMARY_FILE};
use ballbot_sweep::row::header;
use ballbot_sweep::table::{read_rows, TABLE_FILE};
use ballbot_sweep::{execute, merge, Plan, PlantChoice, SweepSpec};

use super::args::SweepArgs;
use super::progress::SweepBar;

/// `--fmu-dir`, else where fmu-build puts the FMUs (as the other subcommands look for them).
fn fmu_dir(args: &SweepArgs) -> PathBuf {
    args.fmu_dir
        .clone()
        .unwrap_or_else(crate::fmu_dir::default_dir)
}

/// Runs the command and returns what it prints: the summary and where the files are. A sweep
/// on both plants runs (or merges) once per plant into `<out>/planar` and `<out>/3d` and then
/// compares them in `<out>`.
pub fn run(args: &SweepArgs) -> Result<String, String> {
    run_spec(args, SweepSpec::load(&args.file)?)
}

/// [`run`] of a sweep already read (`args.file` names it in messages and gives the default
/// output directory): the Python package's `sweep()` of a dict.
pub fn run_spec(args: &SweepArgs, mut spec: SweepSpec) -> Result<String, String> {
    if let Some(c) = &args.controller {
        if !c.is_file() {
            return Err(format!("--controller {}: no such file", c.display()));
        }
        spec.controller = Some(c.clone());
    }
    let dir = fmu_dir(args);
    let plans = spec
        .plant
        .plants()
        .into_iter()
        .map(|p| {
            let fmus = FmuSet::in_dir_for(&dir, p);
            crate::fmu_dir::require(&fmus, "--fmu-dir", None)?;
            Plan::for_plant(&spec, &fmus, p).map_err(|e| format!("{}: {e}", args.file.display()))
        })
        .collect::<Result<Vec<Plan>, String>>()?;
    if args.check {
        let plan = &plans[0];
        let plants: Vec<&str> = plans.iter().map(|p| p.plant.name()).collect();
        return Ok(format!(
            "{}: {} runs of {} ({} over {}) on the {} plant",
            args.file.display(),
            plan.design.runs() * plans.len(),
            plan.scenario.name,
            plan.design.kind(),
            plan.design.names.join(", "),
            plants.join(" and the ")
        ));
    }
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_stem()
            .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out").join(stem)
    });
    if spec.plant != PlantChoice::Both {
        return run_one(args, &plans[0], &out, &args.merge);
    }
    // Everything a sweep on both plants writes, before the first run.
    for plan in &plans {
        check_outputs(&out.join(plan.plant.name()))?;
    }
    check_writable(&out.join(COMPARISON_FILE))?;
    check_writable(&out.join(COMPARISON_FIGURE))?;
    let mut reports = Vec::new();
    let mut rows = Vec::new();
    for plan in &plans {
        let name = plan.plant.name();
        let merge: Vec<PathBuf> = args.merge.iter().map(|d| d.join(name)).collect();
        reports.push(format!(
            "## {name} plant\n\n{}",
            run_one(args, plan, &out.join(name), &merge)?
        ));
        rows.push(read_rows(
            &out.join(name).join(TABLE_FILE),
            &header(&plan.design.names),
            false,
        )?);
    }
    let a = write_comparison([&plans[0], &plans[1]], [&rows[0], &rows[1]], &out)?;
    Ok(format!(
        "{}\n\nboth ok {}, neither ok {}, only planar ok {}, only 3d ok {}\nwritten: {} (and {} for a 2-D grid)",
        reports.join("\n\n"),
        a.both_ok,
        a.neither_ok,
        a.only_first.len(),
        a.only_second.len(),
        out.join(COMPARISON_FILE).display(),
        out.join(COMPARISON_FIGURE).display()
    ))
}

/// One plant's sweep (or chunk, or merge of `merge`) into `out`.
fn run_one(
    args: &SweepArgs,
    plan: &Plan,
    out: &Path,
    merge_from: &[PathBuf],
) -> Result<String, String> {
    check_outputs(out)?;
    let start = Instant::now();
    let result = if merge_from.is_empty() {
        let jobs = args.jobs.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |j| j as usize,
        );
        let mut bar = SweepBar::new(!args.quiet);
        let table = out.join(TABLE_FILE);
        execute(plan, out, args.chunk, jobs, args.resume, &mut |p| {
            set_interrupt_note(format!(
                "{} of {} runs are in {}; the same command with --resume runs the rest",
                p.done,
                p.total,
                table.display()
            ));
            bar.show(p)
        })?
    } else {
        merge(plan, merge_from, out)?
    };
    let seconds = start.elapsed().as_secs_f64();
    let summary = std::fs::read_to_string(out.join(SUMMARY_FILE)).unwrap_or_default();
    let what = if merge_from.is_empty() {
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
            merge_from.len()
        )
    };
    Ok(format!(
        "{summary}\n{what}\nwritten: {} and the summary and figures in {}",
        result.table.display(),
        out.display()
    ))
}

/// Everything one plant's sweep writes into `out`, checked before the first run.
fn check_outputs(out: &Path) -> Result<(), String> {
    check_writable_dir(out)?;
    for name in [
        TABLE_FILE,
        SUMMARY_FILE,
        HEAT_MAP_FILE,
        HISTOGRAMS_FILE,
        SCATTER_FILE,
    ] {
        check_writable(&out.join(name))?;
    }
    Ok(())
}
