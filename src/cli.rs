//! The `ballbot` command line: run the papers' scenarios through the FMUs, list them, simulate an
//! SSP file, identify, sweep, view. [`run`] takes the arguments, so the `ballbot` binary
//! (src/bin/ballbot.rs) and the Python package's `python -m ballbot_fmu` are one command.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use clap::builder::TypedValueParser;
use clap::parser::ValueSource;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use crate::fmu_dir;
use crate::master::compare::{self, plot_comparison};
use crate::master::scenarios::{self, FmuSet, Plant, RunOptions, Scenario};
use crate::master::{
    check_writable, markdown_table, parent_exists, plot_scenario, read_description,
    refuse_overwrite, run_size, set_interrupt_note, ssp, summarize, write_in_place, CsvStream,
    CsvWriterThread, Description, JacobiStart, MasterError, Ordering, Signal, Summary, System,
};
use crate::model::Params;
use crate::view::{self, Geometry, PageInfo, ViewError};

#[derive(Parser)]
#[command(
    name = "ballbot",
    version,
    about = "Co-simulation master for the ballbot FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone)]
struct LoopArgs {
    /// Directory holding BallbotPlant.fmu, SpeedLoops.fmu and BalanceController.fmu (default:
    /// $FMU_DIR, else the Python package's FMUs under `python -m ballbot_fmu`, else
    /// $CARGO_TARGET_DIR/fmu, else target/fmu: where fmu-build writes them).
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Override the stop time [s] (the scenario's, or the SSP file's DefaultExperiment, else 10 s).
    #[arg(long, allow_hyphen_values = true)]
    stop: Option<f64>,
    /// Use this controller FMU instead of BalanceController.fmu (wired by variable names; the
    /// scenario's controller parameters are then not set).
    #[arg(long)]
    controller: Option<PathBuf>,
    /// Run the loop without SpeedLoops: the controller's outputs psi_ddot_1..3 drive the plant.
    /// The default for a --controller that outputs psi_ddot_1..3.
    #[arg(long)]
    no_speed_loops: bool,
    /// An input of the --controller FMU that is meant to stay at its start value (repeatable);
    /// any other input that no output or signal sets is refused before the run.
    #[arg(long, value_name = "NAME")]
    allow_unconnected: Vec<String>,
    /// The plant model: `planar` (BallbotPlant.fmu, the papers' model) or `3d`
    /// (BallbotPlant3D.fmu, the fully coupled 3-D model of docs/MODEL3D.md).
    #[arg(long, default_value = "planar", value_name = "PLANT",
          value_parser = clap::builder::PossibleValuesParser::new(Plant::ALL.map(Plant::name))
              .map(|s| s.parse::<Plant>().expect("one of Plant::ALL")))]
    plant: Plant,
    /// Integrate the plant as Model Exchange in the master (RK4 at the base step) instead of
    /// stepping its Co-Simulation interface.
    #[arg(long)]
    plant_me: bool,
    /// Run BalanceController and SpeedLoops as Model Exchange FMUs (samples as time events).
    #[arg(long)]
    controllers_me: bool,
    /// Base communication step [s] (ballbot ssp: default the file's, written by export-ssp). A
    /// run may take at most 10^8 base steps.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    step: f64,
    /// Interval between recorded rows [s], as FMPy's output_interval: a whole multiple of
    /// --step (default 0.008 s, the balance controller's sample period; every base step where
    /// 0.008 s is not a multiple of --step). A scenario's recording is held in memory and may take at most
    /// 256 MiB; a longer run needs a longer interval (`ballbot ssp` streams its rows to the CSV
    /// file instead, and defaults to the file's interval when export-ssp wrote one).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    output_interval: Option<f64>,
    /// Plant parameters from this file (TOML, or JSON for .json; as `ballbot identify -o` writes,
    /// keys as the plant FMU's parameters, missing keys keep the defaults). The scenario's own plant
    /// settings apply on top; the controller keeps its gains.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Output directory for CSV, SVG and HTML files (export-ssp: for the .ssp file, only when given).
    #[arg(long, default_value = "out")]
    out: PathBuf,
}

#[derive(Subcommand)]
enum Command {
    /// List the scenarios.
    List,
    /// Run one scenario (or `all`).
    Scenario {
        /// Scenario name, or `all`.
        name: String,
        #[command(flatten)]
        args: LoopArgs,
    },
    /// Run every scenario and write out/summary.md (the README's main job).
    Demo {
        #[command(flatten)]
        args: LoopArgs,
    },
    /// Run scenarios on the planar and on the 3-D plant with the same controllers (README, "Where
    /// the planar design breaks"): writes the table out/compare.md and a figure per scenario,
    /// out/compare/<scenario>.svg.
    Compare {
        /// Scenarios (default: those of the papers and of the coupled study, `ballbot list`).
        names: Vec<String>,
        #[command(flatten)]
        args: LoopArgs,
    },
    /// Write a scenario's three-FMU loop as an SSP 1.0 file (FMPy's simulate_ssp, libcosim,
    /// fmucontainer, OMSimulator). The initial state is bound to the plant's parameters theta_x_0,
    /// ...; the references x_ref, y_ref, theta_z_ref stay at 0 unless --system-inputs. --plant-me
    /// and --controllers-me are written as implementation="ModelExchange", --step and
    /// --output-interval as an annotation that `ballbot ssp` reads (docs/INTEROP.md).
    ExportSsp {
        /// Scenario whose start values go into the parameter bindings.
        scenario: String,
        /// The .ssp file to write (a name inside --out DIR when --out is given).
        output: PathBuf,
        /// Make x_ref, y_ref, theta_z_ref system input connectors (to drive them with FMPy's
        /// simulate_ssp `input=`, OMSimulator or `ballbot ssp --input`). libcosim cannot read
        /// such a file: it requires every connection to start at a component.
        #[arg(long)]
        system_inputs: bool,
        #[command(flatten)]
        args: LoopArgs,
    },
    /// Identify the plant parameters from multisine experiments (section IV): synthetic data, or
    /// experiment CSVs; prints the estimates table and writes a parameter file.
    Identify(Box<crate::identify::IdentifyArgs>),
    /// Run a robustness sweep (grid or Monte Carlo) of a scenario through the FMUs (docs/SWEEPS.md).
    Sweep(Box<crate::sweep::SweepArgs>),
    /// Write the 3-D replay page of a recording (docs/VIEWER.md): one HTML file that opens
    /// offline in a browser. Any CSV with our column names (ours, FMPy's write_csv, your own).
    View {
        /// The recording (CSV; required columns time, theta_x, theta_y, theta_z, x_k, y_k).
        file: PathBuf,
        /// The page to write (default: FILE with the extension .html).
        #[arg(short, long, value_name = "FILE.html")]
        output: Option<PathBuf>,
        /// Plant parameters (as for `ballbot scenario --params`) for the drawn dimensions r_k,
        /// l, r_w, alpha, beta (default: docs/INTERFACE.md's).
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
    },
    /// Simulate an SSP file in our master (components in file order, Gauss-Seidel or Jacobi).
    Ssp {
        /// The .ssp file.
        file: PathBuf,
        /// Jacobi ordering instead of Gauss-Seidel: every FMU steps at every base step on the
        /// outputs of the previous one. START says what the connections carry into the first step:
        /// `initial-outputs` (the default: the FMUs' outputs after initialization, and signals
        /// without delay, as libcosim, OMSimulator and fmucontainer do) or `zero` (0 on every
        /// connection and signals one step late: FMPy's simulate_ssp, bit for bit).
        #[arg(long, value_name = "START", num_args = 0..=1,
              value_parser = clap::builder::PossibleValuesParser::new(JacobiStart::NAMED.map(|(n, _)| n))
                  .map(|s| s.parse::<JacobiStart>().expect("one of NAMED")),
              require_equals = true, default_missing_value = "initial-outputs")]
        jacobi: Option<JacobiStart>,
        /// Drive a system input (e.g. y_ref=0.5) with a constant; repeatable. Inputs not given stay
        /// at 0.
        #[arg(long = "input", value_name = "NAME=VALUE", value_parser = parse_input)]
        inputs: Vec<(String, f64)>,
        #[command(flatten)]
        args: LoopArgs,
    },
}

/// `println!` that stops writing, without a panic, once stdout's reader has gone (`ballbot ... |
/// head`): what the command does does not depend on who reads its report.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// The loop's FMUs (`--fmu-dir`, else where fmu-build puts them; `--plant`; `--controller`), all present.
fn fmu_set(args: &LoopArgs) -> Result<FmuSet, String> {
    let dir = args.fmu_dir.clone().unwrap_or_else(fmu_dir::default_dir);
    let mut set = FmuSet::in_dir_for(&dir, args.plant);
    if let Some(c) = &args.controller {
        set.controller = c.clone();
    }
    fmu_dir::require(&set, "--fmu-dir", args.controller.as_deref())?;
    Ok(set)
}

/// The scenario as the options change it: the plant parameters of `--params`, no controller
/// parameters for a `--controller` of the user's, the `--stop` time.
fn prepared(s: &Scenario, args: &LoopArgs) -> Result<Scenario, String> {
    prepared_for(s, args, args.plant)
}

/// [`prepared`] for the loop with `plant`.
fn prepared_for(s: &Scenario, args: &LoopArgs, plant: Plant) -> Result<Scenario, String> {
    let mut s = match &args.params {
        Some(path) => s
            .clone()
            .with_plant_params_for(&Params::load(path).map_err(|e| e.to_string())?, plant),
        None => s.clone(),
    };
    if args.controller.is_some() {
        s.controller.clear();
    }
    if let Some(t) = args.stop {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("--stop {t}: must be a positive number of seconds"));
        }
        s.stop_time = t;
    }
    Ok(s)
}

/// How the options run a scenario's loop.
fn run_options(args: &LoopArgs) -> Result<RunOptions, String> {
    if !args.allow_unconnected.is_empty() && args.controller.is_none() {
        return Err("--allow-unconnected applies to the inputs of a --controller FMU".into());
    }
    let direct = match &args.controller {
        Some(c) => scenarios::drives_plant_directly(c)?,
        None => false,
    };
    Ok(RunOptions {
        plant_me: args.plant_me,
        controllers_me: args.controllers_me,
        base_step: args.step,
        record_every: recording_steps(args, args.step)?,
        speed_loops: !(args.no_speed_loops || direct),
        check_controller_inputs: args.controller.is_some(),
        allow_unconnected: args.allow_unconnected.clone(),
    })
}

/// Base steps per recorded row: `--output-interval`, else the default interval where it is a
/// whole multiple of the base step, else every step.
fn recording_steps(args: &LoopArgs, base_step: f64) -> Result<usize, String> {
    match args.output_interval {
        Some(interval) => Ok(run_size::record_every(interval, base_step)?),
        None => {
            Ok(run_size::record_every(run_size::DEFAULT_OUTPUT_INTERVAL, base_step).unwrap_or(1))
        }
    }
}

fn run_one(s: &Scenario, args: &LoopArgs) -> Result<Summary, String> {
    let s = prepared(s, args)?;
    let fmus = fmu_set(args)?;
    let opts = run_options(args)?;
    let spec = scenarios::system_spec(&s, &fmus, &opts);
    run_size::base_steps(&spec).map_err(|e| format!("scenario {}: {e}", s.name))?;
    let csv = args.out.join(format!("{}.csv", s.name));
    let svg = args.out.join(format!("{}.svg", s.name));
    let html = args.out.join(format!("{}.html", s.name));
    let mut inputs: Vec<&Path> = args.params.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.controller.as_deref());
    refuse_overwrite("scenario result", &csv, &inputs)?;
    refuse_overwrite("scenario plot", &svg, &inputs)?;
    refuse_overwrite("scenario replay page", &html, &inputs)?;
    // The CSV is written on a second core while the run goes on; the plot needs the whole run.
    let mut sys = scenarios::prepare(&s, &fmus, &opts)?;
    // The recording's size from the loaded system, so the descriptions are not read again.
    run_size::check_columns(&spec, sys.columns().len())
        .map_err(|e| format!("scenario {}: {e}", s.name))?;
    let mut csv_out = CsvWriterThread::create(&csv, &sys.columns())?;
    let rec = sys
        .run_also(|r| csv_out.row(r))
        .map_err(|e| format!("scenario {}: {e}", s.name))?;
    let summary = summarize(s.name, &rec)?;
    // The description names the scenario's controller, which --controller replaced.
    let title = match &args.controller {
        Some(c) => format!(
            "{}: controller {} in place of BalanceController ({})",
            s.name,
            c.file_name().map_or(c.display().to_string(), |n| n
                .to_string_lossy()
                .into_owned()),
            s.source
        ),
        None => format!("{}: {} ({})", s.name, s.description, s.source),
    };
    let header: Vec<&str> = std::iter::once("time")
        .chain(rec.columns.iter().map(String::as_str))
        .collect();
    let mut info = PageInfo::titled(s.name, &format!("{} ({})", s.description, s.source));
    info.geometry = Geometry::from_named(s.plant.iter().copied());
    std::thread::scope(|scope| {
        let plotted = scope.spawn(|| plot_scenario(&rec, &title, &svg));
        let written = csv_out.finish();
        // The FMUs are done: free their instances and libraries and remove the unpacked files
        // while the plot is drawn.
        drop(sys);
        // The replay page is made while the plot is drawn, too.
        let paged = write_page(
            &html,
            view::page(&header, rec.rows.iter().map(Vec::as_slice), &info),
        );
        plotted
            .join()
            .unwrap_or_else(|_| {
                Err(MasterError::Output(format!(
                    "plotting {} failed",
                    svg.display()
                )))
            })
            .map_err(String::from)
            .and(written.map_err(String::from))
            .and(paged)
    })?;
    say!(
        "{:<20} peak tilt {:7.3} deg  settling {:>11}  final position error {:.4} m  heading error {:.3} deg   -> {}",
        s.name,
        summary.peak_tilt_deg,
        summary.settling_text(true),
        summary.final_position_error_m,
        summary.final_heading_error_deg,
        csv.display()
    );
    Ok(summary)
}

/// Runs the scenarios of `list` one after the other; `summary` (the table of them all) is written
/// afterwards. Every output path is checked before the first run.
fn run_many(
    list: &[Scenario],
    args: &LoopArgs,
    summary: Option<&Path>,
) -> Result<Vec<Summary>, String> {
    fmu_set(args)?;
    for s in list {
        for ext in ["csv", "svg", "html"] {
            check_writable(&args.out.join(format!("{}.{ext}", s.name)))?;
        }
    }
    if let Some(path) = summary {
        check_writable(path)?;
    }
    list.iter()
        .enumerate()
        .map(|(k, s)| {
            let before = match k {
                0 => String::new(),
                1 => format!(
                    "; the scenario before it is written in {}",
                    args.out.display()
                ),
                k => format!(
                    "; the {k} scenarios before it are written in {}",
                    args.out.display()
                ),
            };
            set_interrupt_note(format!(
                "{} and {} keep what they held before (a scenario's files are put in place \
                 only when its run succeeds){before}",
                args.out.join(format!("{}.csv", s.name)).display(),
                args.out.join(format!("{}.svg", s.name)).display(),
            ));
            run_one(s, args)
        })
        .collect()
}

/// The table of a run of several scenarios, in the output directory.
const SUMMARY_FILE: &str = "summary.md";

fn write_summary(rows: &[Summary], out: &Path) -> Result<(), String> {
    let table = markdown_table(rows);
    let path = out.join(SUMMARY_FILE);
    std::fs::write(&path, &table).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    say!("\n{table}\nwritten: {}", path.display());
    Ok(())
}

/// `ballbot compare`: the scenarios on both plants, the table and the figures.
fn run_compare(names: &[String], args: &LoopArgs) -> Result<(), String> {
    if args.plant != Plant::Planar {
        return Err(
            "--plant does not apply to compare: it runs every scenario on both plants".into(),
        );
    }
    let list = if names.is_empty() {
        scenarios::all()
            .into_iter()
            .chain(scenarios::coupled())
            .collect()
    } else {
        names
            .iter()
            .map(|n| scenarios::by_name(n))
            .collect::<Result<Vec<_>, _>>()?
    };
    let table = args.out.join("compare.md");
    let mut inputs: Vec<&Path> = args.params.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.controller.as_deref());
    refuse_overwrite("comparison table", &table, &inputs)?;
    let opts = run_options(args)?;
    let fmus_for = |plant: Plant| {
        let mut a = args.clone();
        a.plant = plant;
        fmu_set(&a)
    };
    let (planar, coupled) = (fmus_for(Plant::Planar)?, fmus_for(Plant::ThreeD)?);
    let mut rows = Vec::new();
    for s in &list {
        let fmus = |plant: Plant| match plant {
            Plant::Planar => planar.clone(),
            Plant::ThreeD => coupled.clone(),
        };
        let c = compare::compare(
            |plant| prepared_for(s, args, plant).map_err(MasterError::Input),
            fmus,
            &opts,
        )?;
        let svg = args.out.join("compare").join(format!("{}.svg", s.name));
        refuse_overwrite("comparison figure", &svg, &inputs)?;
        plot_comparison(&c, &svg)?;
        let [p, q] = &c.outcomes;
        say!(
            "{:<20} peak tilt {:7.3} / {:7.3} deg  final position error {:.4} / {:.4} m  fell {} / {}   -> {}",
            s.name,
            p.summary.peak_tilt_deg,
            q.summary.peak_tilt_deg,
            p.summary.final_position_error_m,
            q.summary.final_position_error_m,
            if p.fell_at.is_some() { "yes" } else { "no" },
            if q.fell_at.is_some() { "yes" } else { "no" },
            svg.display()
        );
        rows.push(c);
    }
    compare::write_table(&rows, &table)?;
    say!(
        "\n{}\nwritten: {}",
        compare::markdown_table(&rows),
        table.display()
    );
    Ok(())
}

/// `NAME=VALUE` of `ballbot ssp --input`.
fn parse_input(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("{s:?}: expected NAME=VALUE, e.g. y_ref=0.5"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|e| format!("{s:?}: value {value:?}: {e}"))?;
    if !v.is_finite() {
        return Err(format!("{s:?}: the value must be finite"));
    }
    Ok((name.trim().to_string(), v))
}

/// `ballbot export-ssp`: the scenario's loop as an SSP file, written to `output` (inside `--out`
/// when that is given), with every option that SSP can record in it: the FMUs (`--fmu-dir`,
/// `--controller`), the start values (`--params`), the stop time, the components integrated as
/// Model Exchange, and the base step and recording interval.
fn export_ssp(
    scenario: &str,
    output: &Path,
    system_inputs: bool,
    args: &LoopArgs,
    out_given: bool,
) -> Result<(), String> {
    let output = if out_given {
        if output.is_absolute() {
            return Err(format!(
                "--out {} and the absolute path {}: give the file name only (it is written \
                 into --out), or leave --out out",
                args.out.display(),
                output.display()
            ));
        }
        args.out.join(output)
    } else {
        output.to_path_buf()
    };
    let s = prepared(&scenarios::by_name(scenario)?, args)?;
    let fmus = fmu_set(args)?;
    let mut inputs = vec![fmus.plant.as_path(), &fmus.speed_loops, &fmus.controller];
    inputs.extend(args.params.as_deref());
    refuse_overwrite("export-ssp output", &output, &inputs)?;
    check_writable(&output)?;
    let opts = run_options(args)?;
    let spec = scenarios::system_spec(&s, &fmus, &opts);
    run_size::base_steps(&spec).map_err(|e| format!("scenario {}: {e}", s.name))?;
    let sys_in: &[&str] = if system_inputs {
        &["x_ref", "y_ref", "theta_z_ref"]
    } else {
        &[]
    };
    ssp::write_ssp(&spec, sys_in, &output)?;
    say!("written: {}", output.display());
    let mut fmi3 = Vec::new();
    for c in &spec.components {
        if let (_, _, Description::V3(_)) = read_description(&c.fmu)? {
            fmi3.push(c.name.as_str());
        }
    }
    if !fmi3.is_empty() {
        say!(
            "note: {} {} FMI 3.0: FMPy's simulate_ssp runs FMI 2.0 only (`ballbot ssp` runs this \
             file; docs/INTEROP.md)",
            fmi3.join(", "),
            if fmi3.len() == 1 { "is" } else { "are" }
        );
    }
    Ok(())
}

fn run_ssp(
    file: &Path,
    jacobi: Option<JacobiStart>,
    inputs: &[(String, f64)],
    args: &LoopArgs,
    step_given: bool,
) -> Result<(), String> {
    if args.params.is_some() {
        return Err("--params applies to scenarios; an SSP file sets parameters in its own \
                    parameter bindings (write one with `ballbot export-ssp <scenario> --params FILE`)"
            .into());
    }
    if args.controller.is_some() || args.plant_me || args.controllers_me {
        return Err(
            "--controller, --plant-me and --controllers-me apply to scenarios; an SSP \
             file names its own FMUs and the interface of each (implementation=\"ModelExchange\", \
             which export-ssp --plant-me and --controllers-me write)"
                .into(),
        );
    }
    if args.no_speed_loops || !args.allow_unconnected.is_empty() {
        return Err(
            "--no-speed-loops and --allow-unconnected apply to scenarios; an SSP file names \
             its own components and connections"
                .into(),
        );
    }
    if args.plant != Plant::Planar {
        return Err(
            "--plant applies to scenarios; an SSP file names its own plant FMU (write one with \
             `ballbot export-ssp <scenario> --plant 3d`)"
                .into(),
        );
    }
    let mut sys = ssp::read_ssp(file)?;
    if let Some(t) = args.stop {
        sys.spec.stop_time = t;
    }
    if step_given {
        sys.spec.base_step = args.step;
    }
    for (name, v) in inputs {
        if let Some(k) = sys
            .spec
            .connections
            .iter()
            .flatten()
            .find(|k| k.to.1 == *name)
        {
            return Err(format!(
                "--input {name}={v}: the connection {}.{} -> {}.{} of {} drives it; --input \
                 sets only inputs that no connection drives (system inputs, open references)",
                k.from.0,
                k.from.1,
                k.to.0,
                k.to.1,
                file.display()
            ));
        }
        sys.spec.signals.insert(name.clone(), Signal::Constant(*v));
    }
    if let Some(start) = jacobi {
        sys.spec.ordering = Ordering::Jacobi(start);
    }
    // --output-interval, else the file's, else the default.
    sys.spec.record_every = match (args.output_interval, sys.recorded.output_interval) {
        (None, Some(interval)) => {
            run_size::record_every(interval, sys.spec.base_step).map_err(|e| {
                format!(
                    "{}: the file records every {interval} s, which --step {} does not divide \
                     ({e}): give --output-interval too",
                    file.display(),
                    sys.spec.base_step
                )
            })?
        }
        _ => recording_steps(args, sys.spec.base_step)?,
    };
    // The results stream to the CSV file, so only the number of steps is limited here.
    run_size::estimate(&sys.spec).map_err(|e| {
        let from = if args.stop.is_none() {
            " (stop time from its DefaultExperiment)"
        } else {
            ""
        };
        format!("{}{from}: {e}", file.display())
    })?;
    let stem = file
        .file_stem()
        .map_or("ssp".into(), |s| s.to_string_lossy().into_owned());
    let csv = args.out.join(format!("{stem}.csv"));
    let html = args.out.join(format!("{stem}.html"));
    refuse_overwrite("ssp result", &csv, &[file])?;
    refuse_overwrite("ssp replay page", &html, &[file])?;
    check_writable(&csv)?;
    check_writable(&html)?;
    let mut system =
        System::new(sys.spec.clone()).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut out = CsvStream::create(&csv, &system.columns())?;
    set_interrupt_note(format!(
        "{} holds the rows up to the interrupt (the last one may be cut off)",
        csv.display()
    ));
    system.run_with(|row| Ok(out.row(row)?))?;
    out.finish()?;
    say!("written: {}", csv.display());
    let mut info = PageInfo::titled(&stem, &format!("{} in our master", file.display()));
    let plant = sys.spec.components.iter().find(|c| c.name == "plant");
    info.geometry = Geometry::from_named(
        plant
            .iter()
            .flat_map(|c| c.start.iter().map(|(k, v)| (k.as_str(), *v))),
    );
    // A system that is not a ballbot (no tilt or ball columns) has nothing to replay.
    match view::page_from_csv(&csv, &info) {
        Err(ViewError::MissingColumns(why)) => say!("no replay page: {why}"),
        page => {
            write_page(&html, page)?;
            say!("written: {}", html.display());
        }
    }
    Ok(())
}

/// Puts the replay page at `path` (through a temporary file, as the CSV and SVG files).
fn write_page(path: &Path, page: Result<String, ViewError>) -> Result<(), String> {
    let html = page.map_err(|e| format!("replay page {}: {e}", path.display()))?;
    Ok(write_in_place(path, html.as_bytes())?)
}

/// `ballbot view`: the replay page of a CSV recording.
fn run_view(file: &Path, output: Option<&Path>, params: Option<&Path>) -> Result<(), String> {
    let out = output.map_or_else(|| file.with_extension("html"), Path::to_path_buf);
    let mut inputs = vec![file];
    inputs.extend(params);
    refuse_overwrite("view output", &out, &inputs)?;
    parent_exists("view output", &out)?;
    check_writable(&out)?;
    let name = file
        .file_stem()
        .map_or("recording".into(), |s| s.to_string_lossy().into_owned());
    let mut info = PageInfo::titled(&name, &file.display().to_string());
    if let Some(p) = params {
        let p = Params::load(p).map_err(|e| e.to_string())?;
        info.geometry = Geometry::from_named(p.fields());
    }
    write_page(&out, view::page_from_csv(file, &info))?;
    say!("written: {}", out.display());
    Ok(())
}

/// Runs the command line `args` (the program name first) and returns the exit status: 0, 1 with
/// the error on stderr as `ballbot: <message>`, or clap's status for a usage error, `--help` or
/// `--version`. The caller installs the interrupt handling it wants first (the binary:
/// [`crate::master::install_interrupt_cleanup`]; a Python host keeps its own).
pub fn run<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    set_interrupt_note("nothing was written");
    let matches = match Cli::command().try_get_matches_from(args) {
        Ok(m) => m,
        Err(e) => {
            let _ = e.print();
            return u8::try_from(e.exit_code()).unwrap_or(2);
        }
    };
    let cli = match Cli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return u8::try_from(e.exit_code()).unwrap_or(2);
        }
    };
    // Whether an option of a subcommand was given on the command line (not its default).
    let given = |command: &str, option: &str| {
        matches
            .subcommand_matches(command)
            .and_then(|m| m.value_source(option))
            == Some(ValueSource::CommandLine)
    };
    let result = match cli.command {
        Command::List => {
            for s in scenarios::all().into_iter().chain(scenarios::coupled()) {
                say!("{:<20} {:<26} {}", s.name, s.source, s.description);
            }
            Ok(())
        }
        Command::Scenario { name, args } => {
            let list = if name == "all" {
                Ok(scenarios::all())
            } else {
                scenarios::by_name(&name)
                    .map(|s| vec![s])
                    .map_err(String::from)
            };
            let summary = args.out.join(SUMMARY_FILE);
            list.and_then(|l| run_many(&l, &args, (l.len() > 1).then_some(summary.as_path())))
                .and_then(|rows| {
                    if rows.len() > 1 {
                        write_summary(&rows, &args.out)
                    } else {
                        Ok(())
                    }
                })
        }
        Command::Compare { names, args } => run_compare(&names, &args),
        Command::Demo { args } => {
            run_many(&scenarios::all(), &args, Some(&args.out.join(SUMMARY_FILE)))
                .and_then(|rows| write_summary(&rows, &args.out))
        }
        Command::ExportSsp {
            scenario,
            output,
            system_inputs,
            args,
        } => export_ssp(
            &scenario,
            &output,
            system_inputs,
            &args,
            given("export-ssp", "out"),
        ),
        Command::Ssp {
            file,
            jacobi,
            inputs,
            args,
        } => run_ssp(&file, jacobi, &inputs, &args, given("ssp", "step")),
        Command::View {
            file,
            output,
            params,
        } => run_view(&file, output.as_deref(), params.as_deref()),
        Command::Identify(args) => crate::identify::run(&args).map(|report| match args.markdown {
            Some(section) => say!("{}", report.markdown(section)),
            None => say!("{report}"),
        }),
        Command::Sweep(args) => crate::sweep::run(&args).map(|report| say!("{report}")),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("ballbot: {e}");
            1
        }
    }
}
