//! The papers' experiments as named scenarios of the three-FMU loop (Fig. 12 wiring:
//! BalanceController -> SpeedLoops -> BallbotPlant, measurements fed back).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::output::Recording;
use crate::output::{summarize, Summary};
use crate::run::Signal;
use crate::run::{ComponentSpec, System, SystemSpec};
use ballbot_model::model::Params;

const DEG: f64 = std::f64::consts::PI / 180.0;

/// BalanceController `mode` values (interface contract).
pub mod mode {
    pub const PD: f64 = 1.0;
    pub const LQR: f64 = 2.0;
    pub const TWO_LOOP: f64 = 3.0;
    pub const DOUBLE_LOOP: f64 = 4.0;
}

/// One named experiment.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub name: &'static str,
    /// Where it comes from in the papers.
    pub source: &'static str,
    pub description: &'static str,
    pub stop_time: f64,
    /// Start values of the plant (initial states, parameter changes).
    pub plant: Vec<(&'static str, f64)>,
    /// Parameters of the balance controller.
    pub controller: Vec<(&'static str, f64)>,
    /// Signals on the loop's open inputs (references, disturbances).
    pub signals: Vec<(&'static str, Signal)>,
}

impl Scenario {
    /// The scenario on a plant with the parameter set `p` (a parameter file such as
    /// `ballbot identify -o` writes): every plant parameter starts at `p`'s value, and the
    /// scenario's own plant settings (initial tilt, added mass, ...) still apply on top.
    pub fn with_plant_params(mut self, p: &Params) -> Scenario {
        self.plant = p.fields().into_iter().chain(self.plant).collect();
        self
    }
}

/// The FMU files of the loop.
#[derive(Clone, Debug)]
pub struct FmuSet {
    pub plant: PathBuf,
    pub speed_loops: PathBuf,
    pub controller: PathBuf,
}

impl FmuSet {
    /// `dir/BallbotPlant.fmu`, `dir/SpeedLoops.fmu`, `dir/BalanceController.fmu`.
    pub fn in_dir(dir: &Path) -> FmuSet {
        FmuSet {
            plant: dir.join("BallbotPlant.fmu"),
            speed_loops: dir.join("SpeedLoops.fmu"),
            controller: dir.join("BalanceController.fmu"),
        }
    }
}

/// How to run a scenario.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Integrate the plant as Model Exchange in the master instead of its own CS solver.
    pub plant_me: bool,
    /// Run the controller and the speed loops as Model Exchange FMUs (their samples are then
    /// time events the master handles) instead of Co-Simulation.
    pub controllers_me: bool,
    pub base_step: f64,
    pub record_every: usize,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            plant_me: false,
            controllers_me: false,
            base_step: 1e-3,
            record_every: 8,
        }
    }
}

/// Mass added on top of the body in section VI-C, and where it sits (assumed: 0.40 m above the
/// ball centre, roughly the top plate of the robot; the paper does not give the height).
const ADDED_MASS: f64 = 0.5;
const ADDED_MASS_HEIGHT: f64 = 0.40;

/// Body mass, COM height and inertia with a point mass added on top (parallel-axis theorem).
fn with_added_mass() -> (f64, f64, f64) {
    let (m_b, l, j_b) = (2.160, 0.19, 0.07);
    let m = m_b + ADDED_MASS;
    let l_new = (m_b * l + ADDED_MASS * ADDED_MASS_HEIGHT) / m;
    let j_new = j_b + m_b * (l - l_new).powi(2) + ADDED_MASS * (ADDED_MASS_HEIGHT - l_new).powi(2);
    (m, l_new, j_new)
}

/// Every scenario of the papers (README, Scenarios), in the order of the papers.
pub fn all() -> Vec<Scenario> {
    let (m_b, l, j_b) = with_added_mass();
    let tilt2 = vec![("theta_x", 2.0 * DEG)];
    let tilt2_both = vec![("theta_x", 2.0 * DEG), ("theta_y", 2.0 * DEG)];
    let lqr = vec![("mode", mode::LQR)];
    let step = |at: f64, to: f64| Signal::Step {
        at,
        before: 0.0,
        after: to,
    };
    vec![
        Scenario {
            name: "balance",
            source: "Abdelrahim Fig. 23",
            description: "LQR balancing and station keeping from a 2 deg tilt",
            stop_time: 10.0,
            plant: tilt2.clone(),
            controller: lqr.clone(),
            signals: vec![],
        },
        Scenario {
            name: "lqr_transfer",
            source: "Abdelrahim Fig. 24",
            description: "plain LQR point-to-point transfer to y = 0.5 m",
            stop_time: 10.0,
            plant: vec![],
            controller: lqr.clone(),
            signals: vec![("y_ref", step(0.0, 0.5))],
        },
        Scenario {
            name: "two_loop",
            source: "Abdelrahim Fig. 26",
            description: "two-loop LQR + outer PD transfer to y = 0.5 m, step reference",
            stop_time: 10.0,
            plant: vec![],
            controller: vec![("mode", mode::TWO_LOOP), ("tl_lowpass", 0.0)],
            signals: vec![("y_ref", step(0.0, 0.5))],
        },
        Scenario {
            name: "two_loop_lowpass",
            source: "Abdelrahim Fig. 28",
            description: "two-loop transfer to y = 0.5 m with the reference low-pass",
            stop_time: 10.0,
            plant: vec![],
            controller: vec![("mode", mode::TWO_LOOP), ("tl_lowpass", 1.0)],
            signals: vec![("y_ref", step(0.0, 0.5))],
        },
        Scenario {
            name: "heading",
            source: "Abdelrahim Fig. 29",
            description: "heading LQR back to 0 from a 30 deg yaw",
            stop_time: 10.0,
            plant: vec![("theta_z", 30.0 * DEG)],
            controller: lqr.clone(),
            signals: vec![],
        },
        Scenario {
            name: "heading_tracking",
            source: "Abdelrahim Fig. 30",
            description: "heading LQR tracking a 25 deg step",
            stop_time: 10.0,
            plant: vec![],
            controller: lqr.clone(),
            signals: vec![("theta_z_ref", step(1.0, 25.0 * DEG))],
        },
        Scenario {
            name: "push",
            source: "Abdelrahim section VI-B",
            description: "LQR rejecting a 10 N, 0.1 s push on the body at t = 2 s (y direction)",
            stop_time: 10.0,
            plant: vec![],
            controller: lqr.clone(),
            signals: vec![("F_y", Signal::Pulse { at: 2.0, width: 0.1, amplitude: 10.0 })],
        },
        Scenario {
            name: "added_mass",
            source: "Abdelrahim section VI-C",
            description: "LQR (nominal gains) with 0.5 kg added on top of the body, 2 deg tilt in both planes",
            stop_time: 10.0,
            plant: [tilt2_both.clone(), vec![("M_b", m_b), ("l", l), ("J_b", j_b)]].concat(),
            controller: lqr.clone(),
            signals: vec![],
        },
        Scenario {
            name: "low_friction_floor",
            source: "Abdelrahim section VI-C",
            description: "LQR (nominal gains) on a smoother floor: B_vk = 2.0 N.s/m instead of 6.85",
            stop_time: 10.0,
            plant: [tilt2_both.clone(), vec![("B_vk", 2.0)]].concat(),
            controller: lqr.clone(),
            signals: vec![],
        },
        Scenario {
            name: "different_ball",
            source: "Abdelrahim section VI-C",
            description: "LQR (nominal gains) on a heavier, larger ball: r_k = 0.12 m, M_k = 0.62 kg, J_k = 2/3 M_k r_k^2",
            stop_time: 10.0,
            plant: [tilt2_both, vec![("r_k", 0.12), ("M_k", 0.62), ("J_k", 2.0 / 3.0 * 0.62 * 0.12 * 0.12)]].concat(),
            controller: lqr,
            signals: vec![],
        },
        Scenario {
            name: "pham_impulse",
            source: "Pham Fig. 9",
            description: "double-loop LQR + PI: 50 N, 10 ms impulse in x and y at t = 15 s",
            stop_time: 25.0,
            plant: vec![],
            controller: vec![("mode", mode::DOUBLE_LOOP)],
            signals: vec![
                ("F_x", Signal::Pulse { at: 15.0, width: 0.01, amplitude: 50.0 }),
                ("F_y", Signal::Pulse { at: 15.0, width: 0.01, amplitude: 50.0 }),
            ],
        },
        Scenario {
            name: "pham_transfer",
            source: "Pham Fig. 10",
            description: "double-loop ramped transfer to (x, y) = (-0.13 m, 0.37 m) at 0.01 m/s",
            stop_time: 45.0,
            plant: vec![],
            controller: vec![("mode", mode::DOUBLE_LOOP)],
            signals: vec![
                ("x_ref", Signal::Ramp { at: 0.0, from: 0.0, to: -0.13, rate: 0.01 }),
                ("y_ref", Signal::Ramp { at: 0.0, from: 0.0, to: 0.37, rate: 0.01 }),
            ],
        },
    ]
}

/// The FMU of the loop that must drive an input.
type Source = fn(&FmuSet) -> &PathBuf;

/// The inputs that carry the command from the controller to the plant, and the FMU that drives
/// each.
const LOOP_PATH: [(&str, &str, Source); 6] = [
    ("speed_loops", "psi_dot_ref_1", |f| &f.controller),
    ("speed_loops", "psi_dot_ref_2", |f| &f.controller),
    ("speed_loops", "psi_dot_ref_3", |f| &f.controller),
    ("plant", "psi_ddot_1", |f| &f.speed_loops),
    ("plant", "psi_ddot_2", |f| &f.speed_loops),
    ("plant", "psi_ddot_3", |f| &f.speed_loops),
];

/// Looks a scenario up by name.
pub fn by_name(name: &str) -> Result<Scenario, String> {
    all().into_iter().find(|s| s.name == name).ok_or_else(|| {
        let names: Vec<&str> = all().iter().map(|s| s.name).collect();
        format!("unknown scenario {name:?}; known: {}", names.join(", "))
    })
}

/// The three-FMU system of a scenario.
pub fn system_spec(s: &Scenario, fmus: &FmuSet, opts: &RunOptions) -> SystemSpec {
    let map = |v: &[(&str, f64)]| {
        v.iter()
            .map(|(k, x)| (k.to_string(), *x))
            .collect::<BTreeMap<_, _>>()
    };
    let mut plant = ComponentSpec::new("plant", fmus.plant.clone());
    plant.model_exchange = opts.plant_me;
    plant.start = map(&s.plant);
    let mut controller = ComponentSpec::new("controller", fmus.controller.clone());
    controller.start = map(&s.controller);
    controller.model_exchange = opts.controllers_me;
    let mut speed_loops = ComponentSpec::new("speed_loops", fmus.speed_loops.clone());
    speed_loops.model_exchange = opts.controllers_me;
    SystemSpec {
        // Controllers first: they sample the plant's outputs at t, then the plant steps.
        components: vec![controller, speed_loops, plant],
        connections: None,
        signals: s
            .signals
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
        base_step: opts.base_step,
        stop_time: s.stop_time,
        record_every: opts.record_every,
        me_substeps: 1,
        ordering: Default::default(),
    }
}

/// Runs a scenario through the FMUs and summarizes it.
pub fn run(s: &Scenario, fmus: &FmuSet, opts: &RunOptions) -> Result<(Recording, Summary), String> {
    let rec = prepare(s, fmus, opts)?
        .run()
        .map_err(|e| format!("scenario {}: {e}", s.name))?;
    let summary = summarize(s.name, &rec)?;
    Ok((rec, summary))
}

/// The loaded, wired and initialized system of a scenario, ready to run (what [`run`] runs; for
/// a caller that wants the rows as they are made, [`System::run_also`]).
pub fn prepare(s: &Scenario, fmus: &FmuSet, opts: &RunOptions) -> Result<System, String> {
    let sys =
        System::new(system_spec(s, fmus, opts)).map_err(|e| format!("scenario {}: {e}", s.name))?;
    // The loop's command path must be wired: a controller FMU of the user's that does not output
    // psi_dot_ref_1..3 would otherwise leave the speed loops at 0 and the robot falling, silently.
    for (comp, input, from) in LOOP_PATH {
        if sys.input_source(comp, input).is_none() {
            return Err(format!(
                "scenario {}: {comp}.{input} is not connected; it needs an output {input} of {}",
                s.name,
                from(fmus).display()
            ));
        }
    }
    Ok(sys)
}
