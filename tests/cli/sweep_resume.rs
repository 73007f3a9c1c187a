//! `ballbot sweep` interrupted (Ctrl-C, then a killed process) and resumed: the table is valid
//! after each interruption, keeps its finished rows, and the resumed sweep ends with the table of
//! an uninterrupted run.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const SWEEP: &str = r#"
scenario = "balance"
mode = "lqr"
stop_time = 3.0

[[grid]]
name = "B_vk"
from = 1.0
to = 15.0
steps = 12

[[grid]]
name = "added_mass"
values = [0.0, 0.5, 1.0, 1.5, 2.0]
"#;
const RUNS: usize = 60;

fn temp_dir(name: &str) -> PathBuf {
    common::scratch_dir(&format!("sweep-resume-{name}"))
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Command {
    let fmu_dir = common::packaged("BallbotPlant")
        .parent()
        .unwrap()
        .to_path_buf();
    common::packaged("SpeedLoops");
    common::packaged("BalanceController");
    let mut c = Command::new(env!("CARGO_BIN_EXE_ballbot"));
    c.arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--fmu-dir")
        .arg(fmu_dir)
        .args(["--jobs", "1", "--quiet"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn rows_in(out: &Path) -> usize {
    std::fs::read_to_string(out.join("runs.csv"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

/// Waits until the table has at least `n` rows, then stops the process with `signal`.
fn interrupt_after(mut child: Child, out: &Path, n: usize, signal: i32) {
    let start = Instant::now();
    while rows_in(out) < n {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it was interrupted"
        );
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no rows after 300 s"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    // SAFETY: kill() with the pid of our own child process and a valid signal number.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, signal) };
    assert_eq!(rc, 0);
    let status = child.wait().unwrap();
    assert!(!status.success(), "the interrupted sweep reported success");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli sweep_resume::"
)]
fn an_interrupted_sweep_resumes_to_the_table_of_an_uninterrupted_one() {
    let dir = temp_dir("files");
    let file = dir.join("grid.toml");
    std::fs::write(&file, SWEEP).unwrap();

    let whole = temp_dir("whole");
    let o = sweep(&file, &whole, &[]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reference = std::fs::read_to_string(whole.join("runs.csv")).unwrap();
    assert_eq!(reference.lines().count(), RUNS + 1);

    let out = temp_dir("interrupted");
    // Ctrl-C after a few rows.
    interrupt_after(
        sweep(&file, &out, &[]).spawn().unwrap(),
        &out,
        3,
        libc::SIGINT,
    );
    let after_int = rows_in(&out);
    assert!((3..RUNS).contains(&after_int), "{after_int} rows");
    // Without --resume the table is not touched.
    let o = sweep(&file, &out, &[]).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
    assert_eq!(rows_in(&out), after_int);
    // Resumed, then killed outright.
    interrupt_after(
        sweep(&file, &out, &["--resume"]).spawn().unwrap(),
        &out,
        after_int + 3,
        libc::SIGKILL,
    );
    let after_kill = rows_in(&out);
    assert!(after_kill < RUNS, "{after_kill} rows");
    // Every line the interrupted runs left is one of the uninterrupted run's rows.
    // (A row cut by the kill, without its newline, is not a row: resume drops it.)
    let text = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let whole_lines = &text[..text.rfind('\n').map_or(0, |k| k + 1)];
    for line in whole_lines.lines() {
        assert!(
            reference.lines().any(|l| l == line),
            "not a finished row: {line:?}"
        );
    }
    // Resumed to the end: the same table, and the kept rows were not run again.
    let o = sweep(&file, &out, &["--resume"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(
        said.contains(&format!("{} ran", RUNS - after_kill))
            && said.contains(&format!("{after_kill} kept")),
        "{said}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("runs.csv")).unwrap(),
        reference
    );
    assert_eq!(
        std::fs::read_to_string(out.join("summary.md")).unwrap(),
        std::fs::read_to_string(whole.join("summary.md")).unwrap()
    );
}
