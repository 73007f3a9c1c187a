//! Cost of one BallbotPlant Co-Simulation step through the C ABI: the packaged FMU zip loaded with
//! the `fmi` crate (unpacked, dlopen'ed, called through its fmi2* symbols), as a master sees it.
//!
//! Order: build the FMUs first, `cargo run --release -p fmu-build`, then
//! `cargo bench --bench fmu_step` (same CARGO_TARGET_DIR / FMU_DIR for both). Results:
//! BENCHMARKS.md, section "FMUs and the co-simulation loop".

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};

const H: f64 = 1e-3;

fn plant_fmu() -> PathBuf {
    let p = fmu_build::fmu_dir().join("BallbotPlant.fmu");
    assert!(
        p.is_file(),
        "{} not found: run `cargo run --release -p fmu-build` first (same CARGO_TARGET_DIR or FMU_DIR)",
        p.display()
    );
    p
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("BallbotPlant has no variable {name}"))
        .value_reference
}

/// An initialized CS instance at the upright equilibrium (zero state, zero inputs): it stays there
/// however many steps criterion takes, and the step's cost does not depend on the values (fixed
/// RK4 sub-steps, no Coulomb terms with the default parameters).
fn instance(import: &Fmi2Import) -> InstanceCS {
    let mut i = import
        .instantiate_cs("bench", false, false)
        .expect("fmi2Instantiate");
    FmiInstance::enter_initialization_mode(&mut i, None, 0.0, None).expect("init");
    FmiInstance::exit_initialization_mode(&mut i).expect("exit init");
    i
}

fn bench_plant(c: &mut Criterion) {
    let import: Fmi2Import = fmi::import::from_path(plant_fmu()).expect("load BallbotPlant.fmu");
    let inputs: Vec<u32> = [
        "psi_ddot_1",
        "psi_ddot_2",
        "psi_ddot_3",
        "tau_1",
        "tau_2",
        "tau_3",
        "F_x",
        "F_y",
        "T_z",
    ]
    .iter()
    .map(|n| vr(&import, n))
    .collect();
    let outputs: Vec<u32> = [
        "theta_x",
        "theta_y",
        "theta_z",
        "omega_x",
        "omega_y",
        "omega_z",
        "x_k",
        "y_k",
        "v_x",
        "v_y",
        "psi_1",
        "psi_2",
        "psi_3",
        "psi_dot_1",
        "psi_dot_2",
        "psi_dot_3",
    ]
    .iter()
    .map(|n| vr(&import, n))
    .collect();

    let i = instance(&import);
    let mut n = 0u64;
    c.bench_function("BallbotPlant/fmi2DoStep 1 ms (one RK4 sub-step)", |b| {
        b.iter(|| {
            // Integer step counting, as our master does.
            let t = n as f64 * H;
            n += 1;
            i.do_step(black_box(t), H, true).expect("fmi2DoStep")
        })
    });

    let mut i = instance(&import);
    let mut n = 0u64;
    let zeros = vec![0.0; inputs.len()];
    let mut y = vec![0.0; outputs.len()];
    c.bench_function(
        "BallbotPlant/communication step: fmi2SetReal 9 + fmi2DoStep 1 ms + fmi2GetReal 16",
        |b| {
            b.iter(|| {
                let t = n as f64 * H;
                n += 1;
                i.set_real(&inputs, black_box(&zeros)).expect("fmi2SetReal");
                i.do_step(t, H, true).expect("fmi2DoStep");
                i.get_real(&outputs, &mut y).expect("fmi2GetReal");
                black_box(y[0])
            })
        },
    );
}

criterion_group!(benches, bench_plant);
criterion_main!(benches);
