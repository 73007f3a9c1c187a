//! `ballbot_sweep` through the packaged FMUs: the same seed gives the same table whatever the
//! chunking and the number of workers, many concurrent FMU instances give the rows of sequential
//! runs, and bad sweep files are refused naming the field before any run starts.

use crate::common;

use std::path::{Path, PathBuf};

use ballbot_fmu::master::scenarios::FmuSet;
use ballbot_sweep::row::Status;
use ballbot_sweep::table::TABLE_FILE;
use ballbot_sweep::{execute, merge, Chunk, Plan, SweepSpec};

fn fmus() -> FmuSet {
    common::packaged_set()
}

fn temp_dir(name: &str) -> PathBuf {
    common::scratch_dir(&format!("sweep-{name}"))
}

/// A Monte Carlo sweep of 12 short balancing runs over three parameters and a fixed one.
const MONTE_CARLO: &str = r#"
scenario = "balance"
mode = "lqr"
stop_time = 2.0
seed = 42

[fixed]
"plant.theta_x_0" = 0.05

[monte_carlo]
runs = 12

[[monte_carlo.parameter]]
name = "B_vk"
distribution = "uniform"
low = 1.0
high = 15.0

[[monte_carlo.parameter]]
name = "J_w"
distribution = "normal"
mean = 0.43
std = 0.05
min = 0.2

[[monte_carlo.parameter]]
name = "added_mass"
distribution = "log-normal"
median = 0.5
sigma = 0.8
max = 5.0
"#;

fn plan(text: &str) -> Result<Plan, String> {
    Ok(Plan::new(
        &SweepSpec::parse(text, Path::new("."))?,
        &fmus(),
    )?)
}

fn table(dir: &Path) -> String {
    std::fs::read_to_string(dir.join(TABLE_FILE)).unwrap()
}

#[test]
fn same_seed_same_table_for_any_chunking_and_any_jobs() {
    let p = plan(MONTE_CARLO).unwrap();
    let whole = temp_dir("whole");
    let r = execute(&p, &whole, None, 1, false, &mut |_| {}).unwrap();
    assert_eq!(r.rows.len(), 12);
    assert!(
        r.rows.iter().all(|r| r.status == Status::Ok),
        "{:?}",
        r.rows
    );
    let reference = table(&whole);
    assert_eq!(reference.lines().count(), 13);

    // Again on 3 workers: the same bytes.
    let again = temp_dir("jobs3");
    execute(&p, &again, None, 3, false, &mut |_| {}).unwrap();
    assert_eq!(table(&again), reference);

    // In 5 uneven chunks on 2 workers each, merged.
    let dirs: Vec<PathBuf> = (1..=5)
        .map(|k| {
            let d = temp_dir(&format!("chunk{k}"));
            execute(&p, &d, Some(Chunk { k, n: 5 }), 2, false, &mut |_| {}).unwrap();
            d
        })
        .collect();
    let merged = temp_dir("merged");
    merge(&p, &dirs, &merged).unwrap();
    assert_eq!(table(&merged), reference);
    assert_eq!(
        std::fs::read_to_string(merged.join("summary.md")).unwrap(),
        std::fs::read_to_string(whole.join("summary.md")).unwrap()
    );

    // Another seed: other parameter values.
    let other = plan(&MONTE_CARLO.replace("seed = 42", "seed = 43")).unwrap();
    let d = temp_dir("seed43");
    execute(&other, &d, None, 2, false, &mut |_| {}).unwrap();
    assert_ne!(table(&d), reference);
    // ... which a merge into the first sweep refuses.
    let e = merge(&p, &[d], &temp_dir("bad-merge"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("other parameter values"), "{e}");
    // An incomplete set of chunks is refused, saying how many runs are missing.
    let e = merge(&p, &dirs[..4], &temp_dir("short-merge"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing"), "{e}");
}

#[test]
fn many_concurrent_fmu_instances_give_the_rows_of_sequential_runs() {
    // 24 different plants (every run its own three instances), 12 at a time.
    let text = r#"
scenario = "push"
mode = "lqr"
stop_time = 2.5

[[grid]]
name = "B_vk"
from = 0.5
to = 20.0
steps = 6

[[grid]]
name = "added_mass"
values = [0.0, 0.7, 1.4, 2.0]
"#;
    let p = plan(text).unwrap();
    let seq = temp_dir("sequential");
    execute(&p, &seq, None, 1, false, &mut |_| {}).unwrap();
    let par = temp_dir("parallel");
    let mut seen = Vec::new();
    execute(&p, &par, None, 12, false, &mut |pr| seen.push(pr.done)).unwrap();
    assert_eq!(table(&par), table(&seq));
    // Progress is reported once at the start and after every run.
    assert_eq!(seen, (0..=24).collect::<Vec<_>>());
    // The runs differ from each other (so crossed instances would show).
    let rows = ballbot_sweep::table::read_rows(
        &seq.join(TABLE_FILE),
        &ballbot_sweep::row::header(&p.design.names),
        false,
    )
    .unwrap();
    let tilts: std::collections::BTreeSet<u64> = rows
        .iter()
        .map(|r| r.metrics.as_ref().unwrap().peak_tilt_deg.to_bits())
        .collect();
    assert_eq!(tilts.len(), 24);
    assert!(par.join("heat_map.svg").exists());
}

#[test]
fn bad_names_and_values_are_refused_naming_the_field() {
    let grid = |name: &str| {
        format!("scenario = \"balance\"\n[[grid]]\nname = \"{name}\"\nvalues = [1.0, 2.0]\n")
    };
    let e = plan(&grid("B_xx")).unwrap_err();
    assert!(
        e.contains("grid[0] (B_xx)") && e.contains("unknown parameter"),
        "{e}"
    );
    let e = plan(&grid("plant.Kp")).unwrap_err();
    assert!(e.contains("plant FMU has no parameter \"Kp\""), "{e}");
    let e = plan(&grid("controller.B_vk")).unwrap_err();
    assert!(
        e.contains("controller FMU has no parameter \"B_vk\""),
        "{e}"
    );
    // Names of either FMU resolve: a controller gain and a plant parameter.
    assert!(plan(&grid("controller.mode")).is_ok());
    let e = plan(&grid("B_vk").replace("balance", "no_such")).unwrap_err();
    assert!(e.contains("scenario") && e.contains("no_such"), "{e}");
    let e = plan(&format!("{}[fixed]\nB_vk = 2.0\n", grid("B_vk"))).unwrap_err();
    assert!(
        e.contains("fixed.B_vk") && e.contains("already varies"),
        "{e}"
    );
    let e = plan(&MONTE_CARLO.replace("std = 0.05", "std = -0.05")).unwrap_err();
    assert!(
        e.contains("monte_carlo.parameter[1] (J_w).std = -0.05"),
        "{e}"
    );
    let e = plan(&MONTE_CARLO.replace("high = 15.0", "high = 0.5")).unwrap_err();
    assert!(
        e.contains("monte_carlo.parameter[0] (B_vk)") && e.contains("below high"),
        "{e}"
    );

    // A value the plant refuses is the run's error, not the sweep's: the other runs go on.
    let p = plan(
        "scenario = \"balance\"\nstop_time = 0.5\n[[grid]]\nname = \"M_b\"\nvalues = [-1.0, 2.0]\n",
    )
    .unwrap();
    let d = temp_dir("refused-value");
    let r = execute(&p, &d, None, 2, false, &mut |_| {}).unwrap();
    assert_eq!(r.rows[0].status, Status::Error);
    assert!(r.rows[0].note.contains("M_b"), "{}", r.rows[0].note);
    assert_eq!(r.rows[1].status, Status::Ok);
    // The table exists: rerunning into it without --resume is refused.
    let e = execute(&p, &d, None, 1, false, &mut |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("--resume"), "{e}");
}

#[test]
fn a_disturbance_grid_grows_the_tilt_until_the_robot_falls() {
    let text = r#"
scenario = "push"
stop_time = 4.0

[criteria]
# 2 s after the push the ball is still on its way back: judge the fall only.
max_final_position_error_m = 1.0

[[grid]]
name = "signal.F_y"
values = [0.0, 10.0, 30.0, 300.0]
"#;
    let p = plan(text).unwrap();
    let d = temp_dir("push-force");
    let r = execute(&p, &d, None, 2, false, &mut |_| {}).unwrap();
    let tilt: Vec<f64> = r
        .rows
        .iter()
        .map(|r| r.metrics.as_ref().unwrap().peak_tilt_deg)
        .collect();
    assert!(
        tilt[0] < 1e-6 && tilt[0] < tilt[1] && tilt[1] < tilt[2],
        "{tilt:?}"
    );
    assert_eq!(
        r.rows.iter().map(|r| r.status).collect::<Vec<_>>(),
        [Status::Ok, Status::Ok, Status::Ok, Status::Fell]
    );
    // The push starts at t = 2 s: the fall comes after it, and stops the run there.
    let fall = r.rows[3].metrics.as_ref().unwrap().fall_time_s.unwrap();
    assert!(fall > 2.0 && fall < 4.0, "{fall}");
    assert!(
        r.rows[3].note.contains("tilt beyond 20 deg"),
        "{}",
        r.rows[3].note
    );
    let summary = std::fs::read_to_string(d.join("summary.md")).unwrap();
    assert!(
        summary.contains("3 ok, 0 failed, 1 fell, 0 error"),
        "{summary}"
    );
    // A signal the scenario does not have is refused, naming the field and the signals it has.
    let e = plan(&text.replace("signal.F_y", "signal.F_x")).unwrap_err();
    assert!(
        e.contains("grid[0] (signal.F_x)") && e.contains("its signals: F_y"),
        "{e}"
    );
}
