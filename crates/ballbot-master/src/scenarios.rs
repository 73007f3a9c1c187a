//! The papers' experiments as named scenarios of the three-FMU loop (Fig. 12 wiring:
//! BalanceController -> SpeedLoops -> BallbotPlant, measurements fed back).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::output::Recording;
use crate::output::{summarize, Summary};
use crate::run::Signal;
use crate::run::{ComponentSpec, System, SystemSpec};
use crate::MasterError;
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
    pub fn with_plant_params(self, p: &Params) -> Scenario {
        self.with_plant_params_for(p, Plant::Planar)
    }
}

impl Scenario {
    /// [`Scenario::with_plant_params`] for a loop with `plant`: the parameter set's values for
    /// names the plant has no parameter for (the planar heading's G_z and Q_z on the 3-D plant,
    /// docs/MODEL3D.md, "Heading") do not apply.
    pub fn with_plant_params_for(mut self, p: &Params, plant: Plant) -> Scenario {
        let own = std::mem::take(&mut self.plant);
        self.plant = p
            .fields()
            .into_iter()
            .filter(|(k, _)| !plant.lacks().contains(k))
            .chain(own)
            .collect();
        self
    }
}

/// The plant model a loop runs: the papers' planar model (BallbotPlant) or the fully coupled
/// 3-D model (BallbotPlant3D, docs/MODEL3D.md). Both have the same inputs and outputs, so
/// every controller runs on either.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Plant {
    #[default]
    Planar,
    ThreeD,
}

impl Plant {
    /// Both, in the order tables and plots list them.
    pub const ALL: [Plant; 2] = [Plant::Planar, Plant::ThreeD];

    /// The name the command line and SWEEP.toml use: `planar` or `3d`.
    pub fn name(self) -> &'static str {
        match self {
            Plant::Planar => "planar",
            Plant::ThreeD => "3d",
        }
    }

    /// The plant FMU's modelIdentifier (its file is `<identifier>.fmu`).
    pub fn model_identifier(self) -> &'static str {
        match self {
            Plant::Planar => "BallbotPlant",
            Plant::ThreeD => "BallbotPlant3D",
        }
    }

    /// The planar parameter set's names (`Params`) this plant has no parameter for.
    pub fn lacks(self) -> &'static [&'static str] {
        match self {
            Plant::Planar => &[],
            Plant::ThreeD => &["G_z", "Q_z"],
        }
    }
}

impl std::str::FromStr for Plant {
    type Err = String;
    fn from_str(s: &str) -> Result<Plant, String> {
        Plant::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown plant {s:?}: expected \"planar\" or \"3d\""))
    }
}

impl std::fmt::Display for Plant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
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
        FmuSet::in_dir_for(dir, Plant::Planar)
    }

    /// The loop in `dir` with `plant`'s FMU (`BallbotPlant3D.fmu` for the 3-D plant).
    pub fn in_dir_for(dir: &Path, plant: Plant) -> FmuSet {
        FmuSet {
            plant: dir.join(format!("{}.fmu", plant.model_identifier())),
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
    /// Run SpeedLoops between the controller and the plant (false: the controller's outputs
    /// psi_ddot_1..3 drive the plant directly; [`drives_plant_directly`] tells which a
    /// controller needs).
    pub speed_loops: bool,
    /// Refuse a controller input that nothing sets (no output of that name, no signal, not a
    /// reference of [`REFERENCES`]), naming the closest name that exists: on for a controller FMU
    /// of the user's, whose input names may be misspelt.
    pub check_controller_inputs: bool,
    /// Controller inputs meant to stay at their start value (exempt from that check).
    pub allow_unconnected: Vec<String>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            plant_me: false,
            controllers_me: false,
            base_step: 1e-3,
            record_every: 8,
            speed_loops: true,
            check_controller_inputs: false,
            allow_unconnected: Vec::new(),
        }
    }
}

/// The references a scenario may drive; a scenario that does not leaves them at their start
/// value (0), so a controller input of one of these names is set even then.
pub const REFERENCES: [&str; 3] = ["x_ref", "y_ref", "theta_z_ref"];

/// BalanceController's identification excitations (docs/INTERFACE.md): inputs of the loop that
/// stay at 0 unless an identification drives them, so a controller of the user's that keeps them
/// (a copy of BalanceController, say) is not refused for leaving them open.
pub const EXCITATIONS: [&str; 3] = ["excitation_x", "excitation_y", "excitation_z"];

/// The plant's wheel acceleration inputs, which SpeedLoops drives, or a controller that outputs
/// them itself.
const WHEEL_ACCELERATIONS: [&str; 3] = ["psi_ddot_1", "psi_ddot_2", "psi_ddot_3"];

/// Whether the controller FMU at `path` outputs psi_ddot_1..3 itself, so that it drives the plant
/// without SpeedLoops (docs/INTEROP.md, "Your own controller"). Reads the model description only.
pub fn drives_plant_directly(path: &Path) -> Result<bool, MasterError> {
    let (_, _, md) = crate::import::read_description(path)?;
    let vars = md.variables();
    Ok(WHEEL_ACCELERATIONS.iter().all(|n| {
        vars.get(*n)
            .is_some_and(|v| v.causality == fmi::schema::fmi2::Causality::Output)
    }))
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

/// The `spin_*` scenarios: name, description, yaw rate [rad/s].
const SPINS: [(&str, &str, f64); 4] = [
    (
        "spin_1",
        "LQR balancing from 2 deg in both planes while the heading reference turns at 1 rad/s",
        1.0,
    ),
    (
        "spin_3",
        "LQR balancing from 2 deg in both planes while the heading reference turns at 3 rad/s",
        3.0,
    ),
    (
        "spin_5",
        "LQR balancing from 2 deg in both planes while the heading reference turns at 5 rad/s",
        5.0,
    ),
    (
        "spin_10",
        "LQR balancing from 2 deg in both planes while the heading reference turns at 10 rad/s",
        10.0,
    ),
];

/// The `tilt_*` scenarios: name, description, initial tilt in both planes at once [deg].
const TILTS: [(&str, &str, f64); 6] = [
    (
        "tilt_2",
        "LQR balancing from 2 deg of tilt in both planes at once",
        2.0,
    ),
    (
        "tilt_5",
        "LQR balancing from 5 deg of tilt in both planes at once",
        5.0,
    ),
    (
        "tilt_10",
        "LQR balancing from 10 deg of tilt in both planes at once",
        10.0,
    ),
    (
        "tilt_15",
        "LQR balancing from 15 deg of tilt in both planes at once",
        15.0,
    ),
    (
        "tilt_20",
        "LQR balancing from 20 deg of tilt in both planes at once",
        20.0,
    ),
    (
        "tilt_25",
        "LQR balancing from 25 deg of tilt in both planes at once",
        25.0,
    ),
];

/// A heading reference turning at `rate` [rad/s] from t = 0 on, for the whole run.
pub fn turning(rate: f64, stop_time: f64) -> Signal {
    Signal::Ramp {
        at: 0.0,
        from: 0.0,
        to: rate * stop_time * 2.0,
        rate,
    }
}

/// The coupled scenarios of the study "where the planar design breaks" (README, docs/MODEL3D.md):
/// the papers' controllers unchanged, in motions where the planes and the heading interact. On
/// the planar plant they are what the papers' decoupled design assumes; `ballbot compare` runs
/// them on both plants. A constant yaw rate comes from a heading reference that turns at that
/// rate (the controller holds the spin; an initial yaw rate alone would be braked to rest by the
/// heading LQR within seconds).
pub fn coupled() -> Vec<Scenario> {
    let lqr = vec![("mode", mode::LQR)];
    let tilt2_both = vec![("theta_x", 2.0 * DEG), ("theta_y", 2.0 * DEG)];
    let step = |to: f64| Signal::Step {
        at: 0.0,
        before: 0.0,
        after: to,
    };
    let mut list = vec![Scenario {
        name: "diagonal_turn",
        source: "coupled study",
        description: "two-loop transfer to (x, y) = (0.5, 0.5) m with the reference low-pass and a simultaneous 90 deg heading step",
        stop_time: 12.0,
        plant: vec![],
        controller: vec![("mode", mode::TWO_LOOP), ("tl_lowpass", 1.0)],
        signals: vec![
            ("x_ref", step(0.5)),
            ("y_ref", step(0.5)),
            ("theta_z_ref", step(90.0 * DEG)),
        ],
    }];
    for (name, description, rate) in SPINS {
        list.push(Scenario {
            name,
            source: "coupled study",
            description,
            stop_time: 10.0,
            plant: tilt2_both.clone(),
            controller: lqr.clone(),
            signals: vec![("theta_z_ref", turning(rate, 10.0))],
        });
    }
    for (name, description, tilt) in TILTS {
        list.push(Scenario {
            name,
            source: "coupled study",
            description,
            stop_time: 10.0,
            plant: vec![("theta_x", tilt * DEG), ("theta_y", tilt * DEG)],
            controller: lqr.clone(),
            signals: vec![],
        });
    }
    list.push(Scenario {
        name: "push_turning",
        source: "coupled study",
        description: "LQR rejecting the 10 N, 0.1 s push (y direction) at t = 3 s while the heading reference turns at 1 rad/s",
        stop_time: 10.0,
        plant: vec![],
        controller: lqr,
        signals: vec![
            ("F_y", Signal::Pulse { at: 3.0, width: 0.1, amplitude: 10.0 }),
            ("theta_z_ref", turning(1.0, 10.0)),
        ],
    });
    list
}

/// The FMU of the loop that must drive an input.
type Source = fn(&FmuSet) -> &PathBuf;

/// The inputs that carry the command from the controller to the plant through SpeedLoops, and
/// the FMU that drives each.
const LOOP_PATH: [(&str, &str, Source); 6] = [
    ("speed_loops", "psi_dot_ref_1", |f| &f.controller),
    ("speed_loops", "psi_dot_ref_2", |f| &f.controller),
    ("speed_loops", "psi_dot_ref_3", |f| &f.controller),
    ("plant", "psi_ddot_1", |f| &f.speed_loops),
    ("plant", "psi_ddot_2", |f| &f.speed_loops),
    ("plant", "psi_ddot_3", |f| &f.speed_loops),
];

/// The same without SpeedLoops: the controller drives the plant's wheel accelerations.
const DIRECT_PATH: [(&str, &str, Source); 3] = [
    ("plant", "psi_ddot_1", |f| &f.controller),
    ("plant", "psi_ddot_2", |f| &f.controller),
    ("plant", "psi_ddot_3", |f| &f.controller),
];

/// Looks a scenario up by name: the papers' ([`all`]) and the coupled study's ([`coupled`]).
pub fn by_name(name: &str) -> Result<Scenario, MasterError> {
    let every = || all().into_iter().chain(coupled());
    every().find(|s| s.name == name).ok_or_else(|| {
        let names: Vec<&str> = every().map(|s| s.name).collect();
        MasterError::Input(format!(
            "unknown scenario {name:?}; known: {}",
            names.join(", ")
        ))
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
    // Controllers first: they sample the plant's outputs at t, then the plant steps.
    let components = if opts.speed_loops {
        vec![controller, speed_loops, plant]
    } else {
        vec![controller, plant]
    };
    SystemSpec {
        components,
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
pub fn run(
    s: &Scenario,
    fmus: &FmuSet,
    opts: &RunOptions,
) -> Result<(Recording, Summary), MasterError> {
    let rec = prepare(s, fmus, opts)?
        .run()
        .map_err(|e| e.context(|e| format!("scenario {}: {e}", s.name)))?;
    let summary = summarize(s.name, &rec)?;
    Ok((rec, summary))
}

/// The loaded, wired and initialized system of a scenario, ready to run (what [`run`] runs; for
/// a caller that wants the rows as they are made, [`System::run_also`]).
pub fn prepare(s: &Scenario, fmus: &FmuSet, opts: &RunOptions) -> Result<System, MasterError> {
    prepare_spec(s, fmus, opts, system_spec(s, fmus, opts))
}

/// [`prepare`] of the scenario's system `spec` as [`system_spec`] made it and the caller then
/// changed (start values by name that a [`Scenario`]'s static names cannot hold).
pub fn prepare_spec(
    s: &Scenario,
    fmus: &FmuSet,
    opts: &RunOptions,
    spec: SystemSpec,
) -> Result<System, MasterError> {
    let sys = System::new(spec).map_err(|e| e.context(|e| format!("scenario {}: {e}", s.name)))?;
    // The loop's command path must be wired: a controller FMU of the user's that does not output
    // psi_dot_ref_1..3 would otherwise leave the speed loops at 0 and the robot falling, silently.
    let path: &[(&str, &str, Source)] = if opts.speed_loops {
        &LOOP_PATH
    } else {
        &DIRECT_PATH
    };
    for (comp, input, from) in path {
        if sys.input_source(comp, input).is_none() {
            let hint = if opts.speed_loops {
                " (or outputs psi_ddot_1..3, which drive the plant without SpeedLoops)"
            } else {
                ""
            };
            return Err(MasterError::Input(format!(
                "scenario {}: {comp}.{input} is not connected; it needs an output {input} of \
                 {}{hint}",
                s.name,
                from(fmus).display()
            )));
        }
    }
    if opts.check_controller_inputs {
        check_controller_inputs(s, fmus, opts, &sys)?;
    }
    Ok(sys)
}

/// Refuses an input of the controller that no output feeds, no signal of the scenario sets and
/// that is not a reference, unless `--allow-unconnected` names it: the message names the closest
/// existing name, since a misspelt input (`thetaX`) would otherwise stay at its start value and
/// the robot fall.
fn check_controller_inputs(
    s: &Scenario,
    fmus: &FmuSet,
    opts: &RunOptions,
    sys: &System,
) -> Result<(), MasterError> {
    for name in &opts.allow_unconnected {
        if !sys.inputs("controller").iter().any(|i| i == name) {
            return Err(MasterError::Input(format!(
                "--allow-unconnected {name}: {} has no input {name:?}",
                fmus.controller.display()
            )));
        }
    }
    let known: Vec<String> = sys
        .outputs_except("controller")
        .into_iter()
        .chain(s.signals.iter().map(|(k, _)| k.to_string()))
        .chain(REFERENCES.iter().map(|r| r.to_string()))
        .collect();
    let open = sys.unset_inputs("controller");
    let refused = open.iter().find(|i| {
        !REFERENCES.contains(&i.as_str())
            && !EXCITATIONS.contains(&i.as_str())
            && !opts.allow_unconnected.iter().any(|a| a == *i)
    });
    match refused {
        None => Ok(()),
        Some(input) => {
            let (closest, fix) =
                match crate::import::names::closest(input, known.iter().map(String::as_str)) {
                    Some(c) => (format!("; the closest is {c}"), format!("rename it {c}")),
                    None => (String::new(), "rename it after an output".to_string()),
                };
            Err(MasterError::Input(format!(
                "scenario {}: input {input} of {} is connected to nothing (no output or signal \
                 of that name{closest}) and would stay at its start value: {fix}, or give \
                 --allow-unconnected {input} if that is meant",
                s.name,
                fmus.controller.display()
            )))
        }
    }
}
