//! `cargo run --release -p fmu-build [-- --check] [--validate] [--target TRIPLE]`: build, package
//! and check every FMU of the project (see docs/FMI.md).

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    about = "Builds target/fmu/<modelIdentifier>.fmu (FMI 2.0) and target/fmu/fmi3/<modelIdentifier>.fmu (FMI 3.0) for every FMU of ballbot-fmu"
)]
struct BuildArgs {
    /// Fail if a checked-in modelDescription/<id>.xml differs from the generated one.
    #[arg(long)]
    check: bool,
    /// Run FMPy's validate_fmu on the packaged FMUs.
    #[arg(long)]
    validate: bool,
    /// Package the libraries the last build of this target and profile wrote, without running
    /// cargo build (refused if there was none or its libraries changed since).
    #[arg(long)]
    no_compile: bool,
    /// Build for this target triple (cargo build --target), e.g. x86_64-pc-windows-gnu: its FMI
    /// platform folder is linux64, linux32, win64, win32 or darwin64. Default: the host.
    #[arg(long, value_name = "TRIPLE")]
    target: Option<String>,
    /// Build the libraries in the dev profile instead of fmu-release (the workspace Cargo.toml).
    #[arg(long)]
    debug: bool,
    /// Also write the FMUs in the FMI Cross-Check layout under DIR:
    /// DIR/fmus/{2.0,3.0}/{cs,me}/<platform>/ballbot-fmu/<version>/<Model>/ with the FMU, its
    /// reference result, inputs, options and ReadMe.txt (docs/FMI.md, "FMI Cross-Check").
    #[arg(long, value_name = "DIR")]
    cross_check: Option<PathBuf>,
    /// Output directory (default: $FMU_DIR, else <target>/fmu).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Only these FMUs (modelIdentifier); default all.
    names: Vec<String>,
}

fn main() -> ExitCode {
    let args = BuildArgs::parse();
    let all = fmu_build::fmus::all();
    let fmus: Vec<_> = if args.names.is_empty() {
        all.to_vec()
    } else {
        let mut picked = Vec::new();
        for n in &args.names {
            match all.iter().find(|f| f.info.name == n) {
                Some(f) => picked.push(*f),
                None => {
                    let known: Vec<_> = all.iter().map(|f| f.info.name).collect();
                    eprintln!("fmu-build: no FMU named {n} (known: {})", known.join(", "));
                    return ExitCode::FAILURE;
                }
            }
        }
        picked
    };
    let opts = fmu_build::Options {
        check: args.check,
        compile: !args.no_compile,
        release: !args.debug,
        target: args.target,
        out_dir: args.out.unwrap_or_else(fmu_build::fmu_dir),
    };
    let paths = match fmu_build::build_all(&fmus, &opts) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            return ExitCode::FAILURE;
        }
    };
    for p in &paths {
        println!("{}", p.display());
    }
    if let Some(dir) = &args.cross_check {
        let platform = match opts.build_target() {
            Ok(t) => t.platform(),
            Err(e) => {
                eprintln!("fmu-build: {e}");
                return ExitCode::FAILURE;
            }
        };
        match fmu_build::cross_check::write(&fmus, &opts.out_dir, platform.folder, dir) {
            Ok(models) => println!(
                "{} cross-check model directories in {}",
                models.len(),
                dir.join("fmus").display()
            ),
            Err(e) => {
                eprintln!("fmu-build: --cross-check {}: {e}", dir.display());
                return ExitCode::FAILURE;
            }
        }
    }
    if args.validate {
        if let Err(e) = fmu_build::validate(&paths) {
            eprintln!("fmu-build: {e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
