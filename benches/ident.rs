//! Wall time of a full identification (the run of docs/IDENTIFICATION.md, "Targets"): both vertical
//! planes and the heading plane from 60 s synthetic records each, start 30 % off, realistic sensor
//! noise; the 1 s warm-up fit, the final 2 s fit, the covariance and the sensitivity SVDs. The
//! experiments are simulated once, outside the timing. Also one residual evaluation of the three
//! data sets, the unit everything else is built from. The same for records made by the three FMUs
//! in the co-simulation master, fitted with the speed-loop input model (eight 1 ms input steps per
//! sample instead of one). The Jacobian of the fit (forward sensitivities, seven free parameters)
//! in the same units, and the full identification of Rust data against the record length.
//! Run: build the FMUs first (`cargo run --release -p fmu-build`, same CARGO_TARGET_DIR or FMU_DIR),
//! then `cargo bench --bench ident`. Results: BENCHMARKS.md, section "Identification".

use ballbot_fmu::ident::experiment::{
    synthetic_data, ExperimentSource, RustClosedLoop, SensorNoise,
};
use ballbot_fmu::ident::fit::Evaluator;
use ballbot_fmu::ident::fmu_experiment::FmuClosedLoop;
use ballbot_fmu::ident::input::InputModel;
use ballbot_fmu::ident::param::Param;
use ballbot_fmu::ident::plane::PlaneData;
use ballbot_fmu::ident::procedure::perturbed;
use ballbot_fmu::ident::procedure::{identify, IdentifyConfig};
use ballbot_fmu::master::scenarios::FmuSet;
use ballbot_fmu::model::Params;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// The identification records of `source` (`periods` excitation periods of 2 s each), each with
/// the input model its columns call for.
fn data(source: &dyn ExperimentSource, periods: usize) -> Vec<PlaneData> {
    let truth = Params::default();
    let d = synthetic_data(source, &truth, 1, periods, Some(SensorNoise::realistic(0)))
        .expect("synthetic experiments");
    d.identification
        .iter()
        .map(|(plane, rec)| {
            PlaneData::from_recording(rec, *plane, &truth, &InputModel::detect(rec))
                .expect("plane data")
        })
        .collect()
}

fn fmu_source() -> FmuClosedLoop {
    let fmus = FmuSet::in_dir(&fmu_build::fmu_dir());
    assert!(
        fmus.plant.is_file(),
        "{} not found: run `cargo run --release -p fmu-build` first (same CARGO_TARGET_DIR or FMU_DIR)",
        fmus.plant.display()
    );
    FmuClosedLoop { fmus }
}

fn bench_identification(c: &mut Criterion) {
    let truth = Params::default();
    let cfg = IdentifyConfig {
        initial: perturbed(&truth, &[Param::L, Param::Qz], 0.3),
        ..IdentifyConfig::default()
    };
    let cases = [
        ("Rust data, held input", data(&RustClosedLoop, 30)),
        ("FMU data, speed-loop input", data(&fmu_source(), 30)),
    ];
    let free: Vec<Param> = Param::ALL
        .into_iter()
        .filter(|q| !cfg.fixed.contains(q))
        .collect();
    for (name, sets) in &cases {
        let ev = Evaluator::new(sets, &cfg.fit).expect("evaluator");
        c.bench_function(
            &format!("ident/residuals, three planes, 60 s each, {name}"),
            |b| b.iter(|| ev.residuals(black_box(&truth))),
        );
        c.bench_function(
            &format!(
                "ident/residuals and Jacobian, {} free parameters, three planes, 60 s each, {name}",
                free.len()
            ),
            |b| b.iter(|| ev.jacobian(black_box(&truth), &free)),
        );
    }
    let mut g = c.benchmark_group("ident");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    for (name, sets) in &cases {
        g.bench_function(
            format!("full identification, yz + xz + xy, 60 s each, {name}"),
            |b| b.iter(|| identify(black_box(sets), &cfg, &mut |_| {}).expect("identification")),
        );
    }
    g.finish();

    let mut g = c.benchmark_group("ident/record length");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(20));
    for periods in [8, 15, 30] {
        let sets = data(&RustClosedLoop, periods);
        g.bench_function(
            format!(
                "full identification, yz + xz + xy, {} s each, Rust data",
                2 * periods
            ),
            |b| b.iter(|| identify(black_box(&sets), &cfg, &mut |_| {}).expect("identification")),
        );
    }
    g.finish();
}

criterion_group!(benches, bench_identification);
criterion_main!(benches);
