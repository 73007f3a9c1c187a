//! The arguments of `ballbot sweep`.

use std::path::PathBuf;

use ballbot_sweep::Chunk;

/// Run a robustness sweep (grid or Monte Carlo) through the FMUs: SWEEP.toml names a scenario, a
/// controller mode and a design; writes runs.csv (one row per run), summary.md and SVG figures.
#[derive(clap::Args, Clone, Debug)]
pub struct SweepArgs {
    /// The sweep file (docs/SWEEPS.md).
    pub file: PathBuf,
    /// Worker threads (default: the machine's cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..4097))]
    pub jobs: Option<u64>,
    /// Run only chunk K of N of the run list (1 <= K <= N), for several machines; the chunks'
    /// tables combine with --merge.
    #[arg(long, value_name = "K/N")]
    pub chunk: Option<Chunk>,
    /// Output directory (default: out/<name of the sweep file>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Continue an interrupted sweep in --out: keep its finished rows, run the rest.
    #[arg(long, conflicts_with = "merge")]
    pub resume: bool,
    /// Instead of running: combine these chunk tables (directories or runs.csv files) into the
    /// table, summary and figures of the whole sweep in --out.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with = "chunk")]
    pub merge: Vec<PathBuf>,
    /// Directory holding BallbotPlant.fmu, SpeedLoops.fmu and BalanceController.fmu (default:
    /// $FMU_DIR, else the Python package's FMUs under `python -m ballbot_fmu`, else
    /// $CARGO_TARGET_DIR/fmu, else target/fmu).
    #[arg(long)]
    pub fmu_dir: Option<PathBuf>,
    /// A controller FMU of yours in place of BalanceController (instead of the file's
    /// `controller =`); its parameters can then be swept by name.
    #[arg(long, value_name = "FILE")]
    pub controller: Option<PathBuf>,
    /// Only check the file against the FMUs and print the number of runs; run nothing.
    #[arg(long, conflicts_with_all = ["merge", "resume", "chunk"])]
    pub check: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}
