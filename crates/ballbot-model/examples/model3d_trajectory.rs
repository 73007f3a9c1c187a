//! Prints a trajectory of the 3-D model (crates/ballbot-model/src/model3d) as CSV, for checks
//! outside Rust (tests/python/test_model3d.py) and for plotting.
//!
//! ```sh
//! cargo run --release -p ballbot-model --example model3d_trajectory -- \
//!     theta_x=0.4363 theta_y=0.4363 omega_z=5 t_end=1 h=1e-4 every=10 [J_wheel=0 ...]
//! ```
//! Arguments are `name=value`: any `Params3d` parameter (interface names, `J_wheel`, `B_vk`, ...;
//! the rest keep their defaults), the initial state in the interface's terms (`theta_x`,
//! `theta_y`, `theta_z` [rad], `omega_x`, `omega_y`, `omega_z` [rad/s], `x_k`, `y_k` [m], `v_x`,
//! `v_y` [m/s]), constant inputs (`psi_ddot_1..3`, `tau_1..3`, `F_x`, `F_y`, `T_z`), and the run
//! (`t_end` [s], RK4 step `h` [s], a row every `every` steps). The first line is `# params ` and
//! the parameters as JSON; then a header and one row per sample: time, the 15 states (order of
//! `model3d::idx`), the outputs theta_*, omega_*, psi_dot_*, energy.

use ballbot_model::model::Inputs;
use ballbot_model::model3d::{state_from_angles, Params3d, Plant3d};
use std::process::ExitCode;

const STATES: [&str; 15] = [
    "x_k", "y_k", "q_w", "q_x", "q_y", "q_z", "psi_1", "psi_2", "psi_3", "heading", "v_x", "v_y",
    "w_x", "w_y", "w_z",
];
const OUTPUTS: [&str; 10] = [
    "theta_x",
    "theta_y",
    "theta_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "psi_dot_1",
    "psi_dot_2",
    "psi_dot_3",
    "energy",
];
const INITIAL: [&str; 10] = [
    "theta_x", "theta_y", "theta_z", "omega_x", "omega_y", "omega_z", "x_k", "y_k", "v_x", "v_y",
];
const INPUTS: [&str; 9] = [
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

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("model3d_trajectory: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut params = String::new();
    let mut initial = [0.0; 10];
    let mut inputs = [0.0; 9];
    let (mut t_end, mut h, mut every) = (1.0, 1e-4, 10.0);
    for arg in &args {
        let (name, text) = arg
            .split_once('=')
            .ok_or_else(|| format!("argument {arg:?} is not name=value"))?;
        let value: f64 = text
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| format!("{name} = {text:?} is not a finite number"))?;
        if let Some(i) = INITIAL.iter().position(|n| *n == name) {
            initial[i] = value;
        } else if let Some(i) = INPUTS.iter().position(|n| *n == name) {
            inputs[i] = value;
        } else if name == "t_end" {
            t_end = value;
        } else if name == "h" {
            h = value;
        } else if name == "every" {
            every = value;
        } else if Params3d::NAMES.contains(&name) {
            params.push_str(&format!("{name} = {value:e}\n"));
        } else {
            return Err(format!("unknown name {name:?} (a Params3d parameter, an initial state, an input, t_end, h or every)"));
        }
    }
    let p: Params3d = toml::from_str(&params).map_err(|e| e.to_string())?;
    p.validate().map_err(|e| e.to_string())?;
    if !(h > 0.0 && t_end >= 0.0 && every >= 1.0 && every.fract() == 0.0) {
        return Err(format!("need h > 0, t_end >= 0 and a whole every >= 1 (h = {h}, t_end = {t_end}, every = {every})"));
    }
    let steps = (t_end / h).round();
    if steps > 1e8 {
        return Err(format!("t_end / h = {steps} steps is more than 1e8"));
    }
    let (steps, every) = (steps as usize, every as usize);
    let plant = Plant3d::new(&p);
    let u = Inputs::from_vector(&inputs.into());
    let i = initial;
    let mut x = state_from_angles(
        [i[0], i[1], i[2]],
        [i[3], i[4], i[5]],
        [i[6], i[7]],
        [i[8], i[9]],
    );
    println!(
        "# params {}",
        serde_json::to_string(&p).map_err(|e| e.to_string())?
    );
    println!("time,{},{}", STATES.join(","), OUTPUTS.join(","));
    let row = |k: usize, x: &ballbot_model::model3d::State3d| {
        let o = plant.output_vector(x);
        // the outputs that are not states (the normalized quaternion is left out: q is a state)
        let outputs = o.iter().take(OUTPUTS.len());
        let cells: Vec<String> = x.iter().chain(outputs).map(|v| format!("{v:e}")).collect();
        println!("{:e},{}", k as f64 * h, cells.join(","));
    };
    row(0, &x);
    for k in 1..=steps {
        x = plant.step(&x, &u, h);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "the state became non-finite at t = {} s",
                k as f64 * h
            ));
        }
        if k % every == 0 || k == steps {
            row(k, &x);
        }
    }
    Ok(())
}
