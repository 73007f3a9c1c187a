//! `fmi-fuzz`: fuzz every FMU in a directory through its FMI 2.0 or FMI 3.0 C ABI, whichever its
//! modelDescription.xml declares (see docs/FMI.md, "Fuzzing the C ABI").

use clap::Parser;
use fmi_fuzz::case::{self, Kind};
use fmi_fuzz::fmu::Fmu;
use fmi_fuzz::run;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(
    about = "Seeded fuzzer of the FMI 2.0 and FMI 3.0 C ABIs of the FMUs in a directory (the version of each from its modelDescription.xml)"
)]
struct FuzzArgs {
    /// Directory of the .fmu files (default: $FMU_DIR, else <target>/fmu; with --fmi3
    /// <that>/fmi3).
    #[arg(long)]
    dir: Option<PathBuf>,
    /// Fuzz the FMI 3.0 FMUs: the default directory's fmi3/ subdirectory.
    #[arg(long)]
    fmi3: bool,
    /// Only this FMU (file name without .fmu); repeatable. Default: every .fmu in the directory.
    #[arg(long = "fmu")]
    fmus: Vec<String>,
    /// Cases per FMU (case numbers 0 .. N-1).
    #[arg(long, default_value_t = 1000)]
    cases: u64,
    /// Seed of the run.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run only this case, printing its calls and what each returned.
    #[arg(long)]
    case: Option<u64>,
    /// Seconds one call may take before the case counts as a hang.
    #[arg(long, default_value_t = 5)]
    timeout: u32,
    /// Run the cases in this process (for valgrind); a crash or hang then ends the run.
    #[arg(long)]
    no_fork: bool,
    /// Failing cases printed per oracle (with their shrunk call list).
    #[arg(long, default_value_t = 2)]
    examples: usize,
    /// Seconds spent shrinking one failing case (0: no shrinking).
    #[arg(long, default_value_t = 20)]
    shrink: u64,
}

fn default_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("FMU_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    let manifest = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.parent().unwrap_or(manifest).to_path_buf();
    match std::env::var_os("CARGO_TARGET_DIR").filter(|d| !d.is_empty()) {
        Some(d) => {
            let d = PathBuf::from(d);
            if d.is_absolute() { d } else { root.join(d) }.join("fmu")
        }
        None => root.join("target").join("fmu"),
    }
}

struct Example {
    case: u64,
    kind: Kind,
    at: usize,
    call: String,
    detail: String,
    shrunk: Option<String>,
}

fn main() -> ExitCode {
    let args = FuzzArgs::parse();
    if args.timeout == 0 {
        eprintln!("fmi-fuzz: --timeout must be at least 1 second");
        return ExitCode::from(2);
    }
    let dir = args.dir.clone().unwrap_or_else(|| {
        let d = default_dir();
        if args.fmi3 {
            d.join("fmi3")
        } else {
            d
        }
    });
    let paths = match Fmu::list(&dir) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("fmi-fuzz: cannot list the FMUs: {e} (build them with `cargo run --release -p fmu-build`)");
            return ExitCode::from(2);
        }
    };
    let stem = |p: &PathBuf| {
        p.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    for n in &args.fmus {
        if !paths.iter().any(|p| &stem(p) == n) {
            let known: Vec<String> = paths.iter().map(stem).collect();
            eprintln!(
                "fmi-fuzz: no {n}.fmu in {} (there: {})",
                dir.display(),
                known.join(", ")
            );
            return ExitCode::from(2);
        }
    }
    let paths: Vec<PathBuf> = paths
        .into_iter()
        .filter(|p| args.fmus.is_empty() || args.fmus.contains(&stem(p)))
        .collect();
    if paths.is_empty() {
        eprintln!(
            "fmi-fuzz: no .fmu files in {} (build them with `cargo run --release -p fmu-build`)",
            dir.display()
        );
        return ExitCode::from(2);
    }
    let mut failed = false;
    for path in &paths {
        let fmu = match Fmu::open(path) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("fmi-fuzz: {e}");
                return ExitCode::from(2);
            }
        };
        let name = fmu.name();
        let version = if fmu.md.fmi3 { "FMI 3.0" } else { "FMI 2.0" };
        if let Some(k) = args.case {
            let (kind, calls) = case::generate(&fmu.md, args.seed, k);
            println!(
                "{name} --seed {} --case {k} ({}): {}",
                args.seed,
                kind.name(),
                case::show(&calls, &fmu.md)
            );
            let out = if args.no_fork {
                run::inline(&fmu, &calls, args.timeout, true)
            } else {
                run::forked(&fmu, &calls, args.timeout, true)
            };
            for l in &out.trace {
                println!("  {l}");
            }
            match out.failure {
                None => println!("{name} case {k}: no failure"),
                Some((i, f)) => {
                    failed = true;
                    let at = calls
                        .get(i)
                        .map_or("cleanup".to_string(), |c| c.show(&fmu.md));
                    println!(
                        "{name} case {k}: [{}] at call {i} {at}: {}",
                        f.oracle, f.detail
                    );
                }
            }
            continue;
        }
        let t0 = Instant::now();
        let mut kinds: BTreeMap<Kind, u64> = BTreeMap::new();
        let mut by_oracle: BTreeMap<String, (u64, Vec<Example>)> = BTreeMap::new();
        for k in 0..args.cases {
            let (kind, calls) = case::generate(&fmu.md, args.seed, k);
            *kinds.entry(kind).or_default() += 1;
            let out = if args.no_fork {
                run::inline(&fmu, &calls, args.timeout, false)
            } else {
                run::forked(&fmu, &calls, args.timeout, false)
            };
            let Some((at, f)) = out.failure else { continue };
            let e = by_oracle.entry(f.oracle.clone()).or_default();
            e.0 += 1;
            if e.1.len() < args.examples {
                let shrunk = (!args.no_fork && args.shrink > 0).then(|| {
                    let s = run::shrink(
                        &fmu,
                        &calls,
                        at,
                        &f.oracle,
                        args.timeout,
                        Duration::from_secs(args.shrink),
                    );
                    case::show(&s, &fmu.md)
                });
                e.1.push(Example {
                    case: k,
                    kind,
                    at,
                    call: calls
                        .get(at)
                        .map_or("cleanup".to_string(), |c| c.show(&fmu.md)),
                    detail: f.detail,
                    shrunk,
                });
            }
        }
        let secs = t0.elapsed().as_secs_f64();
        let count = |o: &str| by_oracle.get(o).map_or(0, |e| e.0);
        let crashes = count("crash");
        let hangs = count("hang");
        let oracle: u64 = by_oracle
            .iter()
            .filter(|(o, _)| o.as_str() != "crash" && o.as_str() != "hang")
            .map(|(_, e)| e.0)
            .sum();
        let mix: Vec<String> = kinds
            .iter()
            .map(|(k, n)| format!("{} {n}", k.name()))
            .collect();
        println!(
            "{name}: {} cases ({version}; {}) in {secs:.1} s: {crashes} crashes, {hangs} hangs, {oracle} oracle failures",
            args.cases,
            mix.join(", ")
        );
        let dir_arg = match &args.dir {
            Some(d) => format!(" --dir {}", d.display()),
            None if args.fmi3 => " --fmi3".to_string(),
            None => String::new(),
        };
        for (o, (n, ex)) in &by_oracle {
            failed = true;
            println!("  [{o}] {n} cases, e.g.");
            for e in ex {
                println!(
                    "    cargo run --release -p fmi-fuzz -- --fmu {name} --seed {} --case {}{dir_arg}",
                    args.seed, e.case
                );
                println!(
                    "      ({} case) at call {} {}: {}",
                    e.kind.name(),
                    e.at,
                    e.call,
                    e.detail
                );
                if let Some(s) = &e.shrunk {
                    println!("      shrunk: {s}");
                }
            }
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
