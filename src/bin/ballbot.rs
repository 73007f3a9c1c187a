//! `ballbot`: run the papers' scenarios through the FMUs, list them, or simulate an SSP file.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::builder::TypedValueParser;
use clap::{Parser, Subcommand};

use ballbot_fmu::master::archive;
use ballbot_fmu::master::compare;
use ballbot_fmu::master::compare_plot::plot_comparison;
use ballbot_fmu::master::csv_thread::CsvWriterThread;
use ballbot_fmu::master::output_guard::refuse_overwrite;
use ballbot_fmu::master::plot::plot_scenario;
use ballbot_fmu::master::record::CsvStream;
use ballbot_fmu::master::run_size;
use ballbot_fmu::master::scenarios::{self, FmuSet, Plant, RunOptions, Scenario};
use ballbot_fmu::master::signal::Signal;
use ballbot_fmu::master::ssp;
use ballbot_fmu::master::summary::{markdown_table, summarize, Summary};
use ballbot_fmu::master::system::{JacobiStart, Ordering, System};
use ballbot_fmu::model::Params;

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
    /// $FMU_DIR, else $CARGO_TARGET_DIR/fmu, else target/fmu: where fmu-build writes them).
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Override the stop time [s] (the scenario's, or the SSP file's DefaultExperiment, else 10 s).
    #[arg(long, allow_hyphen_values = true)]
    stop: Option<f64>,
    /// Use this controller FMU instead of BalanceController.fmu (wired by variable names; the
    /// scenario's controller parameters are then not set).
    #[arg(long)]
    controller: Option<PathBuf>,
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
    /// Base communication step [s]. A run may take at most 10^8 base steps.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    step: f64,
    /// Interval between recorded rows [s], as FMPy's output_interval: a whole multiple of
    /// --step (default 0.008 s, the balance controller's sample period; every base step where
    /// 0.008 s is not a multiple of --step). A scenario's recording is held in memory and may take at most
    /// 256 MiB; a longer run needs a longer interval (`ballbot ssp` streams its rows to the CSV
    /// file instead).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    output_interval: Option<f64>,
    /// Plant parameters from this file (TOML, or JSON for .json; as `ballbot identify -o` writes,
    /// keys as the plant FMU's parameters, missing keys keep the defaults). The scenario's own plant
    /// settings apply on top; the controller keeps its gains.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Output directory for CSV and SVG files.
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
    /// ...; the references x_ref, y_ref, theta_z_ref stay at 0 unless --system-inputs.
    ExportSsp {
        /// Scenario whose start values go into the parameter bindings.
        scenario: String,
        /// The .ssp file to write.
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
    Identify(Box<ballbot_fmu::identify::IdentifyArgs>),
    /// Run a robustness sweep (grid or Monte Carlo) of a scenario through the FMUs (docs/SWEEPS.md).
    Sweep(Box<ballbot_fmu::sweep::SweepArgs>),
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

/// Where fmu-build puts the FMUs.
fn default_fmu_dir() -> PathBuf {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("FMU_DIR").unwrap_or_else(|| {
        var("CARGO_TARGET_DIR")
            .unwrap_or_else(|| PathBuf::from("target"))
            .join("fmu")
    })
}

fn fmu_set(args: &LoopArgs) -> FmuSet {
    let dir = args.fmu_dir.clone().unwrap_or_else(default_fmu_dir);
    let mut set = FmuSet::in_dir_for(&dir, args.plant);
    if let Some(c) = &args.controller {
        set.controller = c.clone();
    }
    set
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

/// Base steps per recorded row: `--output-interval`, else the default interval where it is a
/// whole multiple of the base step, else every step.
fn recording_steps(args: &LoopArgs, base_step: f64) -> Result<usize, String> {
    match args.output_interval {
        Some(interval) => run_size::record_every(interval, base_step),
        None => {
            Ok(run_size::record_every(run_size::DEFAULT_OUTPUT_INTERVAL, base_step).unwrap_or(1))
        }
    }
}

fn run_one(s: &Scenario, args: &LoopArgs) -> Result<Summary, String> {
    let s = prepared(s, args)?;
    let opts = RunOptions {
        plant_me: args.plant_me,
        controllers_me: args.controllers_me,
        base_step: args.step,
        record_every: recording_steps(args, args.step)?,
    };
    let spec = scenarios::system_spec(&s, &fmu_set(args), &opts);
    run_size::base_steps(&spec).map_err(|e| format!("scenario {}: {e}", s.name))?;
    let csv = args.out.join(format!("{}.csv", s.name));
    let svg = args.out.join(format!("{}.svg", s.name));
    let mut inputs: Vec<&Path> = args.params.iter().map(PathBuf::as_path).collect();
    inputs.extend(args.controller.as_deref());
    refuse_overwrite("scenario result", &csv, &inputs)?;
    refuse_overwrite("scenario plot", &svg, &inputs)?;
    // The CSV is written on a second core while the run goes on; the plot needs the whole run.
    let mut sys = scenarios::prepare(&s, &fmu_set(args), &opts)?;
    // The recording's size from the loaded system, so the descriptions are not read again.
    run_size::check_columns(&spec, sys.columns().len())
        .map_err(|e| format!("scenario {}: {e}", s.name))?;
    let mut csv_out = CsvWriterThread::create(&csv, &sys.columns())?;
    let rec = sys
        .run_also(|r| csv_out.row(r))
        .map_err(|e| format!("scenario {}: {e}", s.name))?;
    let summary = summarize(s.name, &rec)?;
    let title = format!("{}: {} ({})", s.name, s.description, s.source);
    std::thread::scope(|scope| {
        let plotted = scope.spawn(|| plot_scenario(&rec, &title, &svg));
        let written = csv_out.finish();
        // The FMUs are done: free their instances and libraries and remove the unpacked files
        // while the plot is drawn.
        drop(sys);
        plotted
            .join()
            .unwrap_or_else(|_| Err(format!("plotting {} failed", svg.display())))
            .and(written)
    })?;
    println!(
        "{:<20} peak tilt {:7.3} deg  settling {:>11}  final position error {:.4} m  heading error {:.3} deg   -> {}",
        s.name,
        summary.peak_tilt_deg,
        summary.settling_time_s.map_or("not settled".into(), |t| format!("{t:.2} s")),
        summary.final_position_error_m,
        summary.final_heading_error_deg,
        csv.display()
    );
    Ok(summary)
}

fn run_many(list: &[Scenario], args: &LoopArgs) -> Result<Vec<Summary>, String> {
    list.iter().map(|s| run_one(s, args)).collect()
}

fn write_summary(rows: &[Summary], out: &Path) -> Result<(), String> {
    let table = markdown_table(rows);
    let path = out.join("summary.md");
    std::fs::write(&path, &table).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("\n{table}\nwritten: {}", path.display());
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
    let opts = RunOptions {
        plant_me: args.plant_me,
        controllers_me: args.controllers_me,
        base_step: args.step,
        record_every: recording_steps(args, args.step)?,
    };
    let mut rows = Vec::new();
    for s in &list {
        let fmus = |plant: Plant| {
            let mut a = args.clone();
            a.plant = plant;
            fmu_set(&a)
        };
        let c = compare::compare(|plant| prepared_for(s, args, plant), fmus, &opts)?;
        let svg = args.out.join("compare").join(format!("{}.svg", s.name));
        refuse_overwrite("comparison figure", &svg, &inputs)?;
        plot_comparison(&c, &svg)?;
        let [p, q] = &c.outcomes;
        println!(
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
    println!(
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

fn run_ssp(
    file: &Path,
    jacobi: Option<JacobiStart>,
    inputs: &[(String, f64)],
    args: &LoopArgs,
) -> Result<(), String> {
    if args.params.is_some() {
        return Err("--params applies to scenarios; an SSP file sets parameters in its own \
                    parameter bindings (write one with `ballbot export-ssp <scenario> --params FILE`)"
            .into());
    }
    if args.controller.is_some() || args.plant_me || args.controllers_me {
        return Err(
            "--controller, --plant-me and --controllers-me apply to scenarios; an SSP \
                    file names its own FMUs and is run as Co-Simulation"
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
    let mut sys = ssp::read_ssp(file, args.step)?;
    if let Some(t) = args.stop {
        sys.spec.stop_time = t;
    }
    for (name, v) in inputs {
        sys.spec.signals.insert(name.clone(), Signal::Constant(*v));
    }
    if let Some(start) = jacobi {
        sys.spec.ordering = Ordering::Jacobi(start);
    }
    sys.spec.record_every = recording_steps(args, sys.spec.base_step)?;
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
    refuse_overwrite("ssp result", &csv, &[file])?;
    let mut system =
        System::new(sys.spec.clone()).map_err(|e| format!("{}: {e}", file.display()))?;
    let mut out = CsvStream::create(&csv, &system.columns())?;
    system.run_with(|row| out.row(row))?;
    out.finish()?;
    println!("written: {}", csv.display());
    Ok(())
}

fn main() -> ExitCode {
    // First, before any thread starts: an interrupted run removes the FMUs it unpacked.
    if let Err(e) = archive::install_interrupt_cleanup() {
        eprintln!("ballbot: {e}");
        return ExitCode::FAILURE;
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List => {
            for s in scenarios::all().into_iter().chain(scenarios::coupled()) {
                println!("{:<20} {:<26} {}", s.name, s.source, s.description);
            }
            Ok(())
        }
        Command::Scenario { name, args } => {
            let list = if name == "all" {
                Ok(scenarios::all())
            } else {
                scenarios::by_name(&name).map(|s| vec![s])
            };
            list.and_then(|l| run_many(&l, &args)).and_then(|rows| {
                if rows.len() > 1 {
                    write_summary(&rows, &args.out)
                } else {
                    Ok(())
                }
            })
        }
        Command::Compare { names, args } => run_compare(&names, &args),
        Command::Demo { args } => {
            run_many(&scenarios::all(), &args).and_then(|rows| write_summary(&rows, &args.out))
        }
        Command::ExportSsp {
            scenario,
            output,
            system_inputs,
            args,
        } => scenarios::by_name(&scenario).and_then(|s| {
            let s = prepared(&s, &args)?;
            let fmus = fmu_set(&args);
            let mut inputs = vec![fmus.plant.as_path(), &fmus.speed_loops, &fmus.controller];
            inputs.extend(args.params.as_deref());
            refuse_overwrite("export-ssp output", &output, &inputs)?;
            let spec = scenarios::system_spec(&s, &fmus, &RunOptions::default());
            let sys_in: &[&str] = if system_inputs {
                &["x_ref", "y_ref", "theta_z_ref"]
            } else {
                &[]
            };
            ssp::write_ssp(&spec, sys_in, &output)?;
            println!("written: {}", output.display());
            Ok(())
        }),
        Command::Ssp {
            file,
            jacobi,
            inputs,
            args,
        } => run_ssp(&file, jacobi, &inputs, &args),
        Command::Identify(args) => {
            ballbot_fmu::identify::run(&args).map(|report| println!("{report}"))
        }
        Command::Sweep(args) => ballbot_fmu::sweep::run(&args).map(|report| println!("{report}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ballbot: {e}");
            ExitCode::FAILURE
        }
    }
}
