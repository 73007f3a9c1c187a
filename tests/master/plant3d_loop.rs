//! The 3-D plant in the loop, through the packaged FMUs: the papers' controllers on
//! BallbotPlant3D in our master (Co-Simulation and Model Exchange), a parameter file, the
//! recording's quaternion, SSP export, sweeps on one plant and on both, the `ballbot` command's
//! `--plant 3d` and `compare`, and the study's table in the README (README, "Where the planar
//! design breaks"; docs/MODEL3D.md).

use crate::common;

use std::path::Path;
use std::process::Command;

use ballbot_fmu::master::compare::{self, Comparison};
use ballbot_fmu::master::scenarios::{self, FmuSet, Plant, RunOptions};
use ballbot_fmu::master::ssp;
use ballbot_fmu::master::System;
use ballbot_fmu::model::Params;
use ballbot_sweep::compare::{write_comparison, COMPARISON_FIGURE, COMPARISON_FILE};
use ballbot_sweep::row::Status;
use ballbot_sweep::{execute, Plan, PlantChoice, SweepSpec};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The loop with `plant`'s packaged FMU.
fn fmus(plant: Plant) -> FmuSet {
    FmuSet {
        plant: common::packaged(plant.model_identifier()),
        ..common::packaged_set()
    }
}

fn largest(rec: &ballbot_fmu::master::Recording, col: &str, from: f64) -> f64 {
    let t = rec.time();
    rec.column(col)
        .unwrap()
        .iter()
        .zip(&t)
        .filter(|(_, &t)| t >= from)
        .fold(0.0, |m, (v, _)| m.max(v.abs()))
}

#[test]
fn the_papers_lqr_balances_the_3d_plant_from_a_tilt_in_both_planes() {
    let s = scenarios::by_name("tilt_10").unwrap();
    let mut runs = Vec::new();
    for plant_me in [false, true] {
        let opts = RunOptions {
            plant_me,
            ..RunOptions::default()
        };
        let (rec, summary) = scenarios::run(&s, &fmus(Plant::ThreeD), &opts).unwrap();
        assert_eq!(summary.peak_tilt_deg, 10.0, "the start, read back as set");
        // Upright after 5 s, heading back, ball within 3 cm (the estimator's r_k * tilt offset).
        for col in ["theta_x", "theta_y"] {
            let late = largest(&rec, col, 5.0) / DEG;
            assert!(
                late < 0.05,
                "{col} after 5 s: {late} deg (plant_me {plant_me})"
            );
        }
        assert!(largest(&rec, "theta_z", 8.0) / DEG < 0.05);
        assert!(summary.final_position_error_m < 0.03, "{summary:?}");
        // The 3-D plant's own outputs are recorded: the unit quaternion and the body rates.
        let q: Vec<Vec<f64>> = ["q_w", "q_x", "q_y", "q_z"]
            .iter()
            .map(|c| rec.column(c).unwrap())
            .collect();
        for k in 0..rec.rows.len() {
            let n: f64 = q.iter().map(|c| c[k] * c[k]).sum();
            assert!((n - 1.0).abs() < 1e-12, "|q|^2 = {n} at row {k}");
        }
        assert!(rec.column("w_z").is_ok());
        runs.push(rec);
    }
    // Model Exchange integrated by the master (RK4 at 1 ms, no projection) against the FMU's
    // own Co-Simulation (RK4 at 1 ms, projected): the same motion to the integrators' error.
    let (cs, me) = (&runs[0], &runs[1]);
    for col in ["theta_x", "theta_y", "x_k", "y_k", "theta_z"] {
        let (a, b) = (cs.column(col).unwrap(), me.column(col).unwrap());
        let d = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-9, "{col}: CS and ME differ by {d:e}");
    }
    // The planar plant's recording has no quaternion.
    let (planar, _) = scenarios::run(&s, &fmus(Plant::Planar), &RunOptions::default()).unwrap();
    assert!(planar.column("q_w").is_err());
}

#[test]
fn a_planar_parameter_file_runs_the_3d_plant() {
    // An identified-looking set: heavier, more friction, another heading (G_z, Q_z, which the
    // 3-D plant does not have).
    let p = Params {
        m_b: 2.5,
        b_vk: 9.0,
        j_w: 0.5,
        g_z: 3.0,
        q_z: 0.5,
        ..Params::default()
    };
    let s = scenarios::by_name("added_mass")
        .unwrap()
        .with_plant_params_for(&p, Plant::ThreeD);
    assert!(s.plant.iter().all(|(k, _)| *k != "G_z" && *k != "Q_z"));
    // The scenario's own settings still apply on top of the file.
    let m_b = s.plant.iter().rev().find(|(k, _)| *k == "M_b").unwrap().1;
    assert!((m_b - 2.66).abs() < 1e-12, "{m_b}");
    let (_, summary) = scenarios::run(&s, &fmus(Plant::ThreeD), &RunOptions::default()).unwrap();
    assert!(summary.settling_time_s.is_some(), "{summary:?}");
    // The planar file as it is would name parameters the 3-D plant lacks.
    let raw = scenarios::by_name("balance").unwrap().with_plant_params(&p);
    let e = scenarios::run(&raw, &fmus(Plant::ThreeD), &RunOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("G_z"), "{e}");
}

#[test]
fn an_exported_ssp_with_the_3d_plant_runs_as_the_scenario() {
    let s = scenarios::by_name("tilt_5").unwrap();
    let opts = RunOptions::default();
    let spec = scenarios::system_spec(&s, &fmus(Plant::ThreeD), &opts);
    let dir = common::scratch_dir("plant3d-ssp");
    let path = dir.join("loop3d.ssp");
    ssp::write_ssp(&spec, &[], &path).unwrap();
    let read = ssp::read_ssp(&path).unwrap();
    let plant = read
        .spec
        .components
        .iter()
        .find(|c| c.name == "plant")
        .unwrap();
    // The initial tilt is bound to the 3-D plant's initial-state parameters.
    assert_eq!(plant.start.get("theta_x_0"), Some(&(5.0 * DEG)));
    let mut sys = System::new(read.spec.clone()).unwrap();
    let from_ssp = sys.run().unwrap();
    let (direct, _) = scenarios::run(&s, &fmus(Plant::ThreeD), &opts).unwrap();
    for col in ["theta_x", "y_k", "q_w", "theta_z"] {
        assert_eq!(
            from_ssp.column(col).unwrap(),
            direct.column(col).unwrap(),
            "{col}"
        );
    }
}

fn sweep_spec(plant: &str) -> SweepSpec {
    let text = format!(
        "scenario = \"spin_5\"\nplant = \"{plant}\"\nstop_time = 6.0\n\
         [criteria]\nfall_tilt_deg = 60.0\nmax_final_heading_error_deg = 1e9\n\
         [[grid]]\nname = \"theta_x_0\"\nvalues = [0.0, 0.2]\n\
         [[grid]]\nname = \"signal_rate.theta_z_ref\"\nvalues = [0.0, 5.0]\n"
    );
    SweepSpec::parse(&text, Path::new(".")).unwrap()
}

#[test]
fn a_sweep_runs_on_the_3d_plant_and_on_both() {
    let spec = sweep_spec("3d");
    let plan = Plan::new(&spec, &fmus(Plant::ThreeD)).unwrap();
    assert_eq!(plan.plant, Plant::ThreeD);
    let dir = common::scratch_dir("plant3d-sweep");
    let r = execute(&plan, &dir.join("3d"), None, 2, false, &mut |_| {}).unwrap();
    assert_eq!(r.rows.len(), 4);
    assert!(
        r.rows.iter().all(|row| row.status != Status::Error),
        "{:?}",
        r.rows
    );
    // Both plants: one plan each, the comparison of their tables.
    let both = sweep_spec("both");
    assert_eq!(both.plant, PlantChoice::Both);
    assert!(Plan::new(&both, &fmus(Plant::Planar)).is_err());
    let planar = Plan::for_plant(&both, &fmus(Plant::Planar), Plant::Planar).unwrap();
    let three_d = Plan::for_plant(&both, &fmus(Plant::ThreeD), Plant::ThreeD).unwrap();
    let p = execute(&planar, &dir.join("planar"), None, 2, false, &mut |_| {}).unwrap();
    let a = write_comparison([&planar, &three_d], [&p.rows, &r.rows], &dir).unwrap();
    assert_eq!(
        a.both_ok + a.neither_ok + a.only_first.len() + a.only_second.len(),
        4
    );
    // The tilted, spinning start: the planar plant keeps its station, the 3-D plant drifts off.
    let tilted_spin = 3;
    assert_eq!(p.rows[tilted_spin].status, Status::Ok);
    assert_eq!(r.rows[tilted_spin].status, Status::Failed);
    assert!(a.only_first.contains(&tilted_spin), "{a:?}");
    let md = std::fs::read_to_string(dir.join(COMPARISON_FILE)).unwrap();
    assert!(md.contains("| only planar ok |"), "{md}");
    assert!(dir.join(COMPARISON_FIGURE).is_file());
}

/// The FMU directory the `ballbot` binary is pointed at: the packaged FMUs of this test build.
fn fmu_dir() -> std::path::PathBuf {
    common::packaged("BallbotPlant3D")
        .parent()
        .unwrap()
        .to_path_buf()
}

#[test]
fn the_command_runs_a_scenario_on_the_3d_plant_and_compares() {
    let dir = common::scratch_dir("plant3d-cli");
    let ballbot = env!("CARGO_BIN_EXE_ballbot");
    let run = |args: &[&str]| {
        let out = Command::new(ballbot)
            .args(args)
            .arg("--fmu-dir")
            .arg(fmu_dir())
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (ok, _, err) = run(&["scenario", "diagonal_turn", "--plant", "3d", "--stop", "2"]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(dir.join("diagonal_turn.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains("\"q_w\"") && header.contains("\"w_z\""),
        "{header}"
    );
    // A planar parameter file (with the heading's G_z, Q_z) applies to the 3-D plant.
    let params = dir.join("identified.toml");
    Params {
        b_vk: 9.0,
        g_z: 3.0,
        ..Params::default()
    }
    .save(&params)
    .unwrap();
    let p = params.to_str().unwrap();
    let (ok, _, err) = run(&[
        "scenario", "tilt_5", "--plant", "3d", "--params", p, "--stop", "1",
    ]);
    assert!(ok, "{err}");
    let (ok, _, err) = run(&["export-ssp", "tilt_5", "--plant", "3d", "--params", p]);
    assert!(!ok, "export-ssp needs its output file: {err}");
    let ssp = dir.join("tilt_5_3d.ssp");
    let out = Command::new(ballbot)
        .args(["export-ssp", "tilt_5"])
        .arg(&ssp)
        .args(["--plant", "3d", "--params", p, "--fmu-dir"])
        .arg(fmu_dir())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (ok, _, err) = run(&["scenario", "balance", "--plant", "3-d"]);
    assert!(
        !ok && err.contains("3-d") && err.contains("planar"),
        "{err}"
    );
    let (ok, out, err) = run(&["compare", "balance", "diagonal_turn", "--stop", "3"]);
    assert!(ok, "{err}");
    assert!(out.contains("| diagonal_turn |"), "{out}");
    assert!(dir.join("compare.md").is_file());
    assert!(dir.join("compare").join("diagonal_turn.svg").is_file());
    let (ok, _, err) = run(&["compare", "--plant", "3d"]);
    assert!(!ok && err.contains("--plant"), "{err}");
}

/// The study's scenarios on both plants, as `ballbot compare` runs them by default.
fn study() -> Vec<Comparison> {
    scenarios::all()
        .into_iter()
        .chain(scenarios::coupled())
        .map(|s| {
            compare::compare(|_| Ok(s.clone()), fmus, &RunOptions::default())
                .unwrap_or_else(|e| panic!("{e}"))
        })
        .collect()
}

#[test]
fn the_readme_s_comparison_table_is_what_compare_writes() {
    let table = compare::markdown_table(&study());
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let (begin, end) = ("<!-- compare:begin -->\n", "<!-- compare:end -->");
    let from = readme
        .find(begin)
        .expect("README has the compare:begin marker")
        + begin.len();
    let to = from
        + readme[from..]
            .find(end)
            .expect("and the compare:end marker");
    assert_eq!(
        readme[from..to],
        table,
        "README.md's comparison table is not what `ballbot compare` writes; it writes:\n{table}"
    );
}

#[test]
fn where_the_planar_design_breaks() {
    let rows = study();
    let get = |name: &str| rows.iter().find(|c| c.scenario.name == name).unwrap();
    // Nothing falls on either plant: the papers' balance holds on the 3-D plant wherever the
    // planar plant says it does, tilts of 25 deg in both planes and spins of 10 rad/s included.
    for c in &rows {
        for o in &c.outcomes {
            assert!(
                o.fell_at.is_none(),
                "{} fell on the {} plant",
                c.scenario.name,
                o.plant
            );
        }
    }
    // A motion in one vertical plane is the same on both plants.
    for name in ["balance", "lqr_transfer", "two_loop", "push"] {
        let [p, q] = &get(name).outcomes;
        assert!(
            (p.summary.peak_tilt_deg - q.summary.peak_tilt_deg).abs() < 1e-6,
            "{name}"
        );
    }
    // The transfer with a heading change ends far from its target on the 3-D plant: the
    // encoders' position estimate turns with the body.
    let [p, q] = &get("diagonal_turn").outcomes;
    assert!(p.summary.final_position_error_m < 0.01);
    assert!(q.summary.final_position_error_m > 0.5, "{:?}", q.summary);
    // So does a push while turning.
    let [p, q] = &get("push_turning").outcomes;
    assert!(q.summary.final_position_error_m > 100.0 * p.summary.final_position_error_m);
    // The heading loop, designed on Q_z G_z = 2.122, is slower on the 3-D plant's 8.5.
    let [p, q] = &get("heading").outcomes;
    assert!(q.summary.settling_time_s.unwrap() > p.summary.settling_time_s.unwrap() + 0.5);
}
