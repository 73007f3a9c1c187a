//! The plant's step against its anchor, in one process: the packaged BallbotPlant.fmu's
//! `fmi2DoStep` over 1 ms (the zip unpacked and dlopen'ed by the `fmi` crate, every call through
//! the exported C symbols, as a master sees it) against a hand-written C RK4 step of the same
//! equations (crates/plant-c-reference, gcc -O2) and the Rust model's own RK4 step; and the fully
//! coupled BallbotPlant3D.fmu's `fmi2DoStep` from the same initial angles and inputs against the
//! planar FMU's (its model's RK4 step with the quaternion's projection, `Plant3d::step`).
//!
//! Method: rounds; in each round every contender runs the same 2000 steps (2 s of a tilted,
//! driven ballbot from the same initial state), one contender after the other, and the round's
//! time per step is taken. The table gives the median over the rounds and the median of the
//! per-round ratios. Each round also checks that all contenders end in the same state (1e-12):
//! the same classic RK4 at the same step, so the ratio compares equal work.
//!
//! `cargo run --release -q -p fmu-build && cargo bench --bench plant_step` (same CARGO_TARGET_DIR
//! or FMU_DIR). `ROUNDS=n` changes the number of rounds (default 31); `BEFORE_FMU_DIR=dir` adds
//! the BallbotPlant.fmu in `dir` (an earlier version, say) as one more contender in the same
//! rounds. Results: BENCHMARKS.md.

#[path = "support/rounds.rs"]
mod support;
use std::hint::black_box;
use std::time::Instant;
use support::{median, rounds};

use ballbot_fmu::fmus::plant::start_values;
use ballbot_fmu::model::{Inputs, Params, Plant, StateVector, N_INPUTS};
use ballbot_fmu::model3d::{state_from_planar, Params3d, Plant3d};
use ballbot_fmu::sim::rk4_step;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance};
use plant_c_reference::PlantC;

const H: f64 = 1e-3;
const STEPS: usize = 2000;
/// Initial state (model order) and the held inputs: tilted about both axes and turning, driven by
/// wheel accelerations and a torque, so every term of the equations is exercised.
const X0: [f64; 10] = [0.035, 0.0, 0.0, 0.0, -0.02, 0.1, 0.0, 0.0, 0.0, 0.3];
const U: [f64; 9] = [0.8, -0.3, 0.1, 0.02, 0.0, -0.01, 0.0, 0.0, 0.0];
const STATE_NAMES: [&str; 10] = [
    "theta_x", "omega_x", "y_k", "v_y", "theta_y", "omega_y", "x_k", "v_x", "theta_z", "omega_z",
];
const INPUT_NAMES: [&str; 9] = [
    "psi_ddot_1",
    "psi_ddot_2",
    "psi_ddot_3",
    "tau_1",
    "tau_2",
    "tau_3",
    "F_x",
    "F_y",
    "T_z",
];
/// The 3-D plant's states (model3d::idx order).
const STATE_NAMES_3D: [&str; 15] = [
    "x_k", "y_k", "quat_w", "quat_x", "quat_y", "quat_z", "psi_1", "psi_2", "psi_3", "heading",
    "v_x", "v_y", "w_x", "w_y", "w_z",
];
const OUTPUT_NAMES: [&str; 16] = [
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
];

fn vrs(import: &Fmi2Import, names: &[&str]) -> Vec<u32> {
    let md = import.model_description();
    let vars = &md.model_variables.variables;
    names
        .iter()
        .map(|n| {
            vars.iter()
                .find(|v| v.name == *n)
                .unwrap_or_else(|| panic!("{} has no variable {n}", md.model_name))
                .value_reference
        })
        .collect()
}

/// The FMU contender: one CS instance, reset to X0 before each round (outside the timing).
struct FmuPlant {
    inst: InstanceCS,
    states: Vec<u32>,
    inputs: Vec<u32>,
    outputs: Vec<u32>,
    initial: Vec<u32>,
}

impl FmuPlant {
    fn new(import: &Fmi2Import) -> FmuPlant {
        FmuPlant::with_states(import, &STATE_NAMES)
    }

    /// The plant whose state variables are `states` (the initial state is still set through
    /// the planar quantities' `_0` parameters, which both plants have).
    fn with_states(import: &Fmi2Import, states: &[&str]) -> FmuPlant {
        let inst = import
            .instantiate_cs("bench", false, false)
            .expect("fmi2Instantiate");
        let initial: Vec<String> = STATE_NAMES.iter().map(|n| format!("{n}_0")).collect();
        let initial: Vec<&str> = initial.iter().map(String::as_str).collect();
        FmuPlant {
            inst,
            states: vrs(import, states),
            inputs: vrs(import, &INPUT_NAMES),
            outputs: vrs(import, &OUTPUT_NAMES),
            initial: vrs(import, &initial),
        }
    }

    fn start(&mut self) {
        Common::reset(&mut self.inst).expect("fmi2Reset");
        self.inst
            .set_real(&self.initial, &X0)
            .expect("fmi2SetReal x0");
        FmiInstance::enter_initialization_mode(&mut self.inst, None, 0.0, None).expect("init");
        self.inst.set_real(&self.inputs, &U).expect("fmi2SetReal u");
        FmiInstance::exit_initialization_mode(&mut self.inst).expect("exit init");
    }

    /// Seconds per fmi2DoStep over the round's steps from the start state.
    fn time_steps(&mut self) -> f64 {
        self.start();
        let t0 = Instant::now();
        for k in 0..STEPS {
            self.inst
                .do_step(black_box(k as f64 * H), H, true)
                .expect("fmi2DoStep");
        }
        t0.elapsed().as_secs_f64() / STEPS as f64
    }

    fn state<const N: usize>(&mut self) -> [f64; N] {
        let mut x = [0.0; N];
        self.inst
            .get_real(&self.states, &mut x)
            .expect("fmi2GetReal");
        x
    }
}

fn max_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn main() {
    let Some(rounds) = rounds(31) else {
        return;
    };
    let path = fmu_build::fmu_dir().join("BallbotPlant.fmu");
    assert!(
        path.is_file(),
        "{} not found: run `cargo run --release -p fmu-build` first",
        path.display()
    );
    let import: Fmi2Import = fmi::import::from_path(&path).expect("load BallbotPlant.fmu");
    let mut fmu = FmuPlant::new(&import);
    let before_import: Option<Fmi2Import> = std::env::var_os("BEFORE_FMU_DIR").map(|d| {
        let p = std::path::Path::new(&d).join("BallbotPlant.fmu");
        fmi::import::from_path(&p).unwrap_or_else(|e| panic!("load {}: {e}", p.display()))
    });
    let mut before = before_import.as_ref().map(FmuPlant::new);
    let path_3d = fmu_build::fmu_dir().join("BallbotPlant3D.fmu");
    let import_3d: Fmi2Import = fmi::import::from_path(&path_3d).expect("load BallbotPlant3D.fmu");
    let mut fmu_3d = FmuPlant::with_states(&import_3d, &STATE_NAMES_3D);
    let plant_3d = Plant3d::new(&Params3d::default());
    let x0_3d = state_from_planar(&StateVector::from(X0));
    let params = Params::default();
    let named = start_values(&params);
    let c_model = PlantC::new(std::array::from_fn(|i| named[i].1));
    let plant = Plant::new(&params);
    let u = Inputs::from_vector(&nalgebra::SVector::<f64, { N_INPUTS }>::from(U));

    let names = [
        "C RK4 step (gcc -O2, crates/plant-c-reference)",
        "Rust model RK4 step (ballbot_model::sim::rk4_step + Plant::derivatives)",
        "fmi2DoStep 1 ms (BallbotPlant.fmu)",
        "fmi2SetReal 9 + fmi2DoStep + fmi2GetReal 16",
        "fmi2DoStep 1 ms, BEFORE_FMU_DIR's BallbotPlant.fmu",
        "Rust 3-D model RK4 step + projection (Plant3d::step)",
        "fmi2DoStep 1 ms (BallbotPlant3D.fmu)",
    ];
    let mut per_step: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut ratio_step = Vec::new();
    let mut ratio_comm = Vec::new();
    let mut ratio_3d = Vec::new();
    let mut worst_3d = 0.0f64;
    let mut worst = 0.0f64;
    let mut y = [0.0; 16];
    for _ in 0..rounds {
        let mut x_c = X0;
        let t0 = Instant::now();
        for _ in 0..STEPS {
            c_model.rk4_step(black_box(&mut x_c), &U, H);
        }
        let c = t0.elapsed().as_secs_f64() / STEPS as f64;

        let mut x_r = StateVector::from(X0);
        let t0 = Instant::now();
        for k in 0..STEPS {
            x_r = rk4_step(
                |_, x| plant.derivatives(x, &u),
                k as f64 * H,
                black_box(&x_r),
                H,
            );
        }
        let r = t0.elapsed().as_secs_f64() / STEPS as f64;

        let f = fmu.time_steps();
        let x_f: [f64; 10] = fmu.state();

        fmu.start();
        let t0 = Instant::now();
        for k in 0..STEPS {
            fmu.inst.set_real(&fmu.inputs, black_box(&U)).expect("set");
            fmu.inst.do_step(k as f64 * H, H, true).expect("fmi2DoStep");
            fmu.inst.get_real(&fmu.outputs, &mut y).expect("get");
            black_box(y[0]);
        }
        let s = t0.elapsed().as_secs_f64() / STEPS as f64;
        let x_s: [f64; 10] = fmu.state();

        if let Some(b) = &mut before {
            per_step[4].push(b.time_steps());
            let x_b: [f64; 10] = b.state();
            assert!(
                max_diff(&x_b, &fmu.state::<10>()) <= 1e-12,
                "the earlier FMU computes otherwise"
            );
        }

        let mut x_3 = x0_3d;
        let t0 = Instant::now();
        for _ in 0..STEPS {
            x_3 = plant_3d.step(black_box(&x_3), &u, H);
        }
        let r3 = t0.elapsed().as_secs_f64() / STEPS as f64;
        let f3 = fmu_3d.time_steps();
        let x_f3: [f64; 15] = fmu_3d.state();
        let d3 = max_diff(&x_f3, &x_3.into());
        assert!(d3 <= 1e-12, "the 3-D FMU and its model disagree by {d3:e}");
        worst_3d = worst_3d.max(d3);
        per_step[5].push(r3);
        per_step[6].push(f3);
        ratio_3d.push(f3 / f);

        let x_r: [f64; 10] = x_r.into();
        let d = max_diff(&x_c, &x_f)
            .max(max_diff(&x_r, &x_f))
            .max(max_diff(&x_s, &x_f));
        assert!(
            d <= 1e-12,
            "the contenders disagree by {d:e}: not the same integration"
        );
        worst = worst.max(d);
        for (v, t) in per_step.iter_mut().zip([c, r, f, s]) {
            v.push(t);
        }
        ratio_step.push(f / c);
        ratio_comm.push(s / c);
    }
    println!("plant step, {rounds} rounds of {STEPS} steps of {H} s, medians:");
    for (name, v) in names.iter().zip(&mut per_step) {
        if v.is_empty() {
            continue;
        }
        let m = median(v);
        let lo = v[v.len() / 10];
        let hi = v[v.len() - 1 - v.len() / 10];
        println!(
            "  {name:<74} {:>7.1} ns  (10-90 %: {:.1}-{:.1})",
            m * 1e9,
            lo * 1e9,
            hi * 1e9
        );
    }
    println!(
        "  ratio fmi2DoStep / C step: {:.2}   (set + step + get) / C step: {:.2}",
        median(&mut ratio_step),
        median(&mut ratio_comm)
    );
    println!(
        "  ratio fmi2DoStep BallbotPlant3D / BallbotPlant: {:.2}   (3-D FMU against its model: {worst_3d:.1e})",
        median(&mut ratio_3d)
    );
    if let Some(c) = before_ratio(&per_step) {
        println!("  ratio BEFORE_FMU_DIR's fmi2DoStep / this fmi2DoStep: {c:.2}");
    }
    println!("  largest state difference between contenders: {worst:.1e}");
}

/// Median of the per-round ratios of the earlier FMU's step to this one's, if it ran.
fn before_ratio(per_step: &[Vec<f64>]) -> Option<f64> {
    if per_step[4].is_empty() {
        return None;
    }
    let mut r: Vec<f64> = per_step[4]
        .iter()
        .zip(&per_step[2])
        .map(|(b, f)| b / f)
        .collect();
    Some(median(&mut r))
}
