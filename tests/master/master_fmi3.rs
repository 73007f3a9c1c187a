//! The master runs FMI 3.0 FMUs, alone and mixed with FMI 2.0 ones, with the results of the FMI 2.0
//! zips: the same summary metrics and the same recorded plant outputs to 1e-12 in Co-Simulation
//! (the FMI 3.0 zips hold the same library, docs/INTEROP.md).

use crate::common;

use std::path::PathBuf;
use std::sync::OnceLock;

use ballbot_fmu::master::scenarios::{self, FmuSet, RunOptions};
use ballbot_fmu::master::LoadedFmu;
use ballbot_fmu::master::Recording;
use ballbot_fmu::master::Summary;

/// The FMI 3.0 zip of `name`, packaged from the library the tests built (out_dir/fmi3/).
fn fmi3(name: &str) -> PathBuf {
    static DONE: OnceLock<std::sync::Mutex<()>> = OnceLock::new();
    let _one_at_a_time = DONE.get_or_init(Default::default).lock();
    let f = common::named(name);
    let library = common::library(f).unwrap_or_else(|e| panic!("building {name}: {e}"));
    let target = fmu_build::BuildTarget::host().unwrap_or_else(|e| panic!("{e}"));
    fmu_build::package(
        f,
        &library,
        target.platform(),
        fmu_build::FmiVersion::Fmi3,
        &fmu_build::Options::default().out_dir,
    )
    .unwrap_or_else(|e| panic!("packaging {name} as FMI 3.0: {e}"))
}

fn fmi2_set() -> &'static FmuSet {
    static SET: OnceLock<FmuSet> = OnceLock::new();
    SET.get_or_init(|| FmuSet {
        plant: common::packaged("BallbotPlant"),
        speed_loops: common::packaged("SpeedLoops"),
        controller: common::packaged("BalanceController"),
    })
}

fn fmi3_set() -> &'static FmuSet {
    static SET: OnceLock<FmuSet> = OnceLock::new();
    SET.get_or_init(|| FmuSet {
        plant: fmi3("BallbotPlant"),
        speed_loops: fmi3("SpeedLoops"),
        controller: fmi3("BalanceController"),
    })
}

/// FMI 3.0 plant, FMI 2.0 SpeedLoops and BalanceController.
fn mixed_set() -> FmuSet {
    FmuSet {
        plant: fmi3_set().plant.clone(),
        speed_loops: fmi2_set().speed_loops.clone(),
        controller: fmi2_set().controller.clone(),
    }
}

fn run(name: &str, set: &FmuSet) -> (Recording, Summary) {
    let s = scenarios::by_name(name).unwrap();
    scenarios::run(&s, set, &RunOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The plant's outputs, the columns every set records alike.
fn plant_outputs() -> Vec<String> {
    let plant = LoadedFmu::load(&fmi2_set().plant).unwrap();
    plant.names_with(fmi::schema::fmi2::Causality::Output)
}

fn assert_same(scenario: &str, what: &str, a: &(Recording, Summary), b: &(Recording, Summary)) {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * (1.0 + x.abs().max(y.abs()));
    let (sa, sb) = (&a.1, &b.1);
    let metrics = [
        ("peak_tilt_deg", sa.peak_tilt_deg, sb.peak_tilt_deg),
        (
            "final_position_error_m",
            sa.final_position_error_m,
            sb.final_position_error_m,
        ),
        (
            "final_heading_error_deg",
            sa.final_heading_error_deg,
            sb.final_heading_error_deg,
        ),
        ("peak_wheel_speed", sa.peak_wheel_speed, sb.peak_wheel_speed),
    ];
    for (m, x, y) in metrics {
        assert!(close(x, y), "{scenario} {what}: {m} {x} vs {y} (FMI 2.0)");
    }
    match (sa.settling_time_s, sb.settling_time_s) {
        (None, None) => {}
        (Some(x), Some(y)) => assert!(close(x, y), "{scenario} {what}: settling {x} vs {y}"),
        (x, y) => panic!("{scenario} {what}: settling {x:?} vs {y:?} (FMI 2.0)"),
    }
    let (ra, rb) = (&a.0, &b.0);
    assert_eq!(ra.rows.len(), rb.rows.len(), "{scenario} {what}: rows");
    assert!(!ra.rows.is_empty(), "{scenario} {what}: nothing recorded");
    let outputs = plant_outputs();
    assert!(outputs.len() > 5, "the plant has outputs: {outputs:?}");
    for (k, (u, v)) in ra.time().iter().zip(&rb.time()).enumerate() {
        assert!(
            close(*u, *v),
            "{scenario} {what}: time at row {k}: {u} vs {v}"
        );
    }
    for col in outputs {
        let (x, y) = (ra.column(&col), rb.column(&col));
        let (x, y) = (
            x.unwrap_or_else(|e| panic!("{scenario} {what}: {e}")),
            y.unwrap_or_else(|e| panic!("{scenario} FMI 2.0: {e}")),
        );
        for (k, (u, v)) in x.iter().zip(&y).enumerate() {
            assert!(
                close(*u, *v),
                "{scenario} {what}: {col} at row {k}: {u} vs {v} (FMI 2.0)"
            );
        }
    }
}

fn same_as_fmi2(scenario: &str) {
    let reference = run(scenario, fmi2_set());
    assert_same(
        scenario,
        "all FMI 3.0",
        &run(scenario, fmi3_set()),
        &reference,
    );
    assert_same(
        scenario,
        "FMI 3.0 plant, FMI 2.0 controllers",
        &run(scenario, &mixed_set()),
        &reference,
    );
}

#[test]
fn balance_fmi3_equals_fmi2() {
    same_as_fmi2("balance");
}

#[test]
fn two_loop_lowpass_fmi3_equals_fmi2() {
    same_as_fmi2("two_loop_lowpass");
}

#[test]
fn heading_fmi3_equals_fmi2() {
    same_as_fmi2("heading");
}

#[test]
fn fmi3_zip_loads_as_fmi3_with_the_fmi2_variables() {
    let v3 = LoadedFmu::load(&fmi3_set().plant).unwrap();
    let v2 = LoadedFmu::load(&fmi2_set().plant).unwrap();
    assert_eq!(v3.fmi_version(), "3.0");
    assert_eq!(v2.fmi_version(), "2.0");
    assert_eq!(v3.n_states(), v2.n_states());
    assert!(v3.supports_cs() && v3.supports_me());
    for (name, a) in &v2.variables {
        let b = v3
            .var(name)
            .unwrap_or_else(|e| panic!("FMI 3.0 plant: {e}"));
        assert_eq!(
            (a.vr, a.kind, &a.causality),
            (b.vr, b.kind, &b.causality),
            "{name}"
        );
        assert_eq!(a.start, b.start, "{name}: start");
    }
}

#[test]
fn fmi3_plant_in_model_exchange_balances() {
    let s = scenarios::by_name("balance").unwrap();
    let opts = RunOptions {
        plant_me: true,
        ..RunOptions::default()
    };
    let (_, me3) = scenarios::run(&s, fmi3_set(), &opts).unwrap_or_else(|e| panic!("{e}"));
    let (_, me2) = scenarios::run(&s, fmi2_set(), &opts).unwrap_or_else(|e| panic!("{e}"));
    // Same library, same master integrator: the same numbers.
    assert!(
        (me3.peak_tilt_deg - me2.peak_tilt_deg).abs() <= 1e-12,
        "{} vs {}",
        me3.peak_tilt_deg,
        me2.peak_tilt_deg
    );
    assert!(me3.settling_time_s.is_some_and(|t| t < 3.0), "{me3:?}");
}

#[test]
fn all_model_exchange_fmi3_equals_fmi2() {
    // The controllers' samples are time events: the FMI 3.0 event iteration
    // (fmi3UpdateDiscreteStates) must settle them as FMI 2.0's does.
    let s = scenarios::by_name("heading").unwrap();
    let opts = RunOptions {
        plant_me: true,
        controllers_me: true,
        ..RunOptions::default()
    };
    let run_me = |set: &FmuSet| scenarios::run(&s, set, &opts).unwrap_or_else(|e| panic!("{e}"));
    assert_same(
        "heading",
        "all FMI 3.0, Model Exchange",
        &run_me(fmi3_set()),
        &run_me(fmi2_set()),
    );
}
