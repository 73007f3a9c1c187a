//! The identification experiment through the FMU zips (co-simulation master) against the Rust
//! closed-loop simulation of the same experiment.

mod common;

use ballbot_fmu::ident::experiment::{
    ExperimentConfig, ExperimentSource, RustClosedLoop, SensorNoise,
};
use ballbot_fmu::ident::fmu_experiment::FmuClosedLoop;
use ballbot_fmu::ident::plane::Plane;
use ballbot_fmu::master::scenarios::FmuSet;
use ballbot_fmu::model::Params;

fn fmu(name: &str) -> std::path::PathBuf {
    let f = common::registry()
        .iter()
        .find(|f| f.info.name == name)
        .expect("in the registry");
    common::fmu_path(f).unwrap_or_else(|e| panic!("building {name}: {e}"))
}

#[test]
fn fmu_experiment_matches_the_rust_experiment_up_to_the_speed_loops() {
    let fmus = FmuSet {
        plant: fmu("BallbotPlant"),
        speed_loops: fmu("SpeedLoops"),
        controller: fmu("BalanceController"),
    };
    let p = Params::default();
    let cfg = ExperimentConfig::paper(Plane::Yz, 3, 4, SensorNoise::none());
    let a = FmuClosedLoop { fmus }.run(&p, &cfg).unwrap();
    let b = RustClosedLoop.run(&p, &cfg).unwrap();
    assert_eq!(a.columns, b.columns);
    assert_eq!(a.rows.len(), b.rows.len());
    let (ta, tb) = (a.column("theta_x").unwrap(), b.column("theta_x").unwrap());
    let peak = tb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = ta
        .iter()
        .zip(&tb)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    // The Rust experiment applies the command directly, the FMUs through the 5 ms speed profile:
    // the tilts agree to a fraction of their swing, and the excitation is the same sequence.
    assert!(
        peak > 0.5f64.to_radians(),
        "the multisine excites the tilt: {peak}"
    );
    assert!(
        diff < 0.1 * peak,
        "theta_x differs by {diff} rad (peak {peak})"
    );
    assert_eq!(
        a.column("excitation_x").unwrap(),
        b.column("excitation_x").unwrap()
    );
}
