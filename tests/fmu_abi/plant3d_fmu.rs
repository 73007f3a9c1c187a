//! BallbotPlant3D from its packaged archives (FMI 2.0 and FMI 3.0, the library unzipped from
//! each), called through its C functions, against the Rust model `ballbot_model::model3d`:
//! Co-Simulation steps, Model Exchange derivatives, the initial state from the angles' start
//! values, directional derivatives against central differences, and small motions against
//! BallbotPlant (docs/MODEL3D.md, docs/INTERFACE.md).

use crate::common;
use crate::common::fmi3 as common3;

use std::io::Read;

use ballbot_fmu::model::state::Inputs;
use ballbot_fmu::model3d::rotation::{body_rates_from_tait_bryan, quaternion_from_tait_bryan};
use ballbot_fmu::model3d::{idx, state_from_angles, Params3d, Plant3d, State3d};
use common::raw::{Api, Raw};
use common::{fmu_path, named};
use common3::{Api3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;
use fmu_export::tooling::fmi3::ffi::*;

const PLANT: &str = "BallbotPlant3D";
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The FMI 2.0 library unzipped from the archive (not the one cargo built), kept with its
/// directory.
struct Api2 {
    api: Api,
    _dir: tempfile::TempDir,
}

fn api2(f: &Fmu) -> Result<Api2, String> {
    let path = fmu_path(f)?;
    let platform = fmu_build::Options::default().build_target()?.platform();
    let entry = format!(
        "binaries/{}/{}.{}",
        platform.folder, f.info.name, platform.extension
    );
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    zip.by_name(&entry)
        .map_err(|e| format!("{}: {entry}: {e}", path.display()))?
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let so = dir
        .path()
        .join(format!("{}.{}", f.info.name, platform.extension));
    std::fs::write(&so, bytes).map_err(|e| e.to_string())?;
    Ok(Api2 {
        api: Api::load(&so)?,
        _dir: dir,
    })
}

/// One instance of either standard, with the calls these tests make.
enum Inst<'a> {
    Two(Raw<'a>),
    Three(Raw3<'a>),
}

impl Inst<'_> {
    fn standard(&self) -> &'static str {
        match self {
            Inst::Two(_) => "FMI 2.0",
            Inst::Three(_) => "FMI 3.0",
        }
    }

    fn vr(&self, name: &str) -> u32 {
        named(PLANT).info.vr_of(name).unwrap() as u32
    }

    fn check(&self, what: &str, ok: bool) -> Result<(), String> {
        if ok {
            return Ok(());
        }
        let log = match self {
            Inst::Two(r) => format!("{:?}", r.log()),
            Inst::Three(r) => format!("{:?}", r.log()),
        };
        Err(format!("{} {what} failed: {log}", self.standard()))
    }

    fn set(&self, names: &[(&str, f64)]) -> Result<(), String> {
        let vrs: Vec<u32> = names.iter().map(|(n, _)| self.vr(n)).collect();
        let vals: Vec<f64> = names.iter().map(|(_, x)| *x).collect();
        let ok = match self {
            Inst::Two(r) => r.set_real(&vrs, &vals) == fmi2Status::fmi2OK,
            Inst::Three(r) => r.set_f64(&vrs, &vals) == fmi3Status::fmi3OK,
        };
        self.check("set", ok)
    }

    fn get(&self, names: &[&str]) -> Result<Vec<f64>, String> {
        let vrs: Vec<u32> = names.iter().map(|n| self.vr(n)).collect();
        let (ok, x) = match self {
            Inst::Two(r) => {
                let (s, x) = r.get_real(&vrs);
                (s == fmi2Status::fmi2OK, x)
            }
            Inst::Three(r) => {
                let (s, x) = r.get_f64(&vrs);
                (s == fmi3Status::fmi3OK, x)
            }
        };
        self.check("get", ok).map(|()| x)
    }

    /// Initialization; a refusal is `Err` with the log.
    fn init(&self) -> Result<(), String> {
        let ok = match self {
            Inst::Two(r) => r.init(0.0) == fmi2Status::fmi2OK,
            Inst::Three(r) => r.init(0.0) == fmi3Status::fmi3OK,
        };
        self.check("initialization", ok)
    }

    fn step(&self, t: f64, h: f64) -> Result<(), String> {
        let ok = match self {
            Inst::Two(r) => r.do_step(t, h) == fmi2Status::fmi2OK,
            Inst::Three(r) => r.do_step(t, h) == fmi3Status::fmi3OK,
        };
        self.check("step", ok)
    }

    /// Model Exchange: from initialization to Continuous-Time Mode (no events to handle).
    fn enter_continuous_time(&self) -> Result<(), String> {
        let ok = match self {
            Inst::Two(r) => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: fmi2False,
                    terminateSimulation: fmi2False,
                    nominalsOfContinuousStatesChanged: fmi2False,
                    valuesOfContinuousStatesChanged: fmi2False,
                    nextEventTimeDefined: fmi2False,
                    nextEventTime: 0.0,
                };
                // SAFETY: a live instance and a pointer to a local.
                unsafe {
                    (r.api.fmi2NewDiscreteStates)(r.c, &mut info) == fmi2Status::fmi2OK
                        && (r.api.fmi2EnterContinuousTimeMode)(r.c) == fmi2Status::fmi2OK
                }
            }
            Inst::Three(r) => {
                let (mut a, mut b, mut c, mut d, mut e, mut t) =
                    (false, false, false, false, false, 0.0);
                // SAFETY: a live instance and pointers to locals.
                unsafe {
                    (r.api.fmi3UpdateDiscreteStates)(
                        r.inst, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t,
                    ) == fmi3Status::fmi3OK
                        && (r.api.fmi3EnterContinuousTimeMode)(r.inst) == fmi3Status::fmi3OK
                }
            }
        };
        self.check("entering Continuous-Time Mode", ok)
    }

    fn set_states(&self, x: &State3d) -> Result<(), String> {
        let ok = match self {
            // SAFETY: a live instance and an array of the length passed.
            Inst::Two(r) => unsafe {
                (r.api.fmi2SetContinuousStates)(r.c, x.as_ptr(), x.len()) == fmi2Status::fmi2OK
            },
            // SAFETY: as above.
            Inst::Three(r) => unsafe {
                (r.api.fmi3SetContinuousStates)(r.inst, x.as_ptr(), x.len()) == fmi3Status::fmi3OK
            },
        };
        self.check("setting the states", ok)
    }

    fn states(&self) -> Result<State3d, String> {
        let mut x = State3d::zeros();
        let ok = match self {
            // SAFETY: a live instance and an array of the length passed.
            Inst::Two(r) => unsafe {
                (r.api.fmi2GetContinuousStates)(r.c, x.as_mut_ptr(), x.len()) == fmi2Status::fmi2OK
            },
            // SAFETY: as above.
            Inst::Three(r) => unsafe {
                (r.api.fmi3GetContinuousStates)(r.inst, x.as_mut_ptr(), x.len())
                    == fmi3Status::fmi3OK
            },
        };
        self.check("getting the states", ok).map(|()| x)
    }

    fn derivatives(&self) -> Result<State3d, String> {
        let mut d = State3d::zeros();
        let ok = match self {
            // SAFETY: a live instance and an array of the length passed.
            Inst::Two(r) => unsafe {
                (r.api.fmi2GetDerivatives)(r.c, d.as_mut_ptr(), d.len()) == fmi2Status::fmi2OK
            },
            // SAFETY: as above.
            Inst::Three(r) => unsafe {
                (r.api.fmi3GetContinuousStateDerivatives)(r.inst, d.as_mut_ptr(), d.len())
                    == fmi3Status::fmi3OK
            },
        };
        self.check("getting the derivatives", ok).map(|()| d)
    }

    /// d unknowns / d knowns along `seed`.
    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> Result<Vec<f64>, String> {
        let mut out = vec![f64::NAN; unknowns.len()];
        let ok = match self {
            // SAFETY: a live instance and arrays of the lengths passed.
            Inst::Two(r) => unsafe {
                (r.api.fmi2GetDirectionalDerivative)(
                    r.c,
                    unknowns.as_ptr(),
                    unknowns.len(),
                    knowns.as_ptr(),
                    knowns.len(),
                    seed.as_ptr(),
                    out.as_mut_ptr(),
                ) == fmi2Status::fmi2OK
            },
            // SAFETY: as above.
            Inst::Three(r) => unsafe {
                (r.api.fmi3GetDirectionalDerivative)(
                    r.inst,
                    unknowns.as_ptr(),
                    unknowns.len(),
                    knowns.as_ptr(),
                    knowns.len(),
                    seed.as_ptr(),
                    seed.len(),
                    out.as_mut_ptr(),
                    out.len(),
                ) == fmi3Status::fmi3OK
            },
        };
        self.check("fmiGetDirectionalDerivative", ok).map(|()| out)
    }
}

/// Runs `check` on a new instance of each standard (Co-Simulation if `cs`, else Model
/// Exchange).
fn on_both(cs: bool, check: impl Fn(&dyn Fn() -> Inst<'static>) -> Result<(), String>) {
    let f = named(PLANT);
    let a2: &'static Api2 = Box::leak(Box::new(api2(f).unwrap()));
    let a3: &'static Api3 = Box::leak(Box::new(Api3::load(f).unwrap()));
    check(&|| Inst::Two(Raw::new(&a2.api, f, cs))).unwrap_or_else(|e| panic!("FMI 2.0: {e}"));
    check(&|| Inst::Three(Raw3::new(a3, f, cs).unwrap()))
        .unwrap_or_else(|e| panic!("FMI 3.0: {e}"));
}

/// The FMU's state variables in model3d::idx order.
const STATE_NAMES: [&str; 15] = [
    "x_k", "y_k", "quat_w", "quat_x", "quat_y", "quat_z", "psi_1", "psi_2", "psi_3", "heading",
    "v_x", "v_y", "w_x", "w_y", "w_z",
];
/// The outputs in the order of `Plant3d::output_vector`.
const OUTPUT_NAMES: [&str; 14] = [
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
    "q_w",
    "q_x",
    "q_y",
    "q_z",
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

/// A large coupled start: 17 and -11 deg of tilt, a 40 deg heading, spinning at 3 rad/s and
/// rolling, and inputs on every channel.
const START: [(&str, f64); 7] = [
    ("theta_x", 17.0 * DEG),
    ("theta_y", -11.0 * DEG),
    ("theta_z", 40.0 * DEG),
    ("omega_x", 0.4),
    ("omega_z", 3.0),
    ("v_x", 0.2),
    ("y_k", -0.1),
];

fn start_state() -> State3d {
    state_from_angles(
        [17.0 * DEG, -11.0 * DEG, 40.0 * DEG],
        [0.4, 0.0, 3.0],
        [0.0, -0.1],
        [0.2, 0.0],
    )
}

/// The inputs at time t: every channel moves.
fn inputs_at(t: f64) -> [f64; 9] {
    let s = (7.0 * t).sin();
    [
        0.8 * s,
        -0.3,
        0.5 * (3.0 * t).cos(),
        0.05,
        -0.02 * s,
        0.0,
        0.4 * s,
        -0.6,
        0.1,
    ]
}

fn named_inputs(u: &[f64; 9]) -> Vec<(&'static str, f64)> {
    INPUT_NAMES.iter().copied().zip(u.iter().copied()).collect()
}

/// `Inputs` of the model from the nine input values.
fn model_inputs(u: &[f64; 9]) -> Inputs {
    Inputs::from_vector(&nalgebra::SVector::<f64, 9>::from(*u))
}

/// Largest |a - b| / max(1, |b|) over two vectors.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

#[test]
fn co_simulation_steps_are_the_model_s_rk4_steps_with_projection() {
    let plant = Plant3d::new(&Params3d::default());
    on_both(true, |new| {
        // Steps of 1 ms (one sub-step each) and of 2.5 ms (three sub-steps of 1/1.2 ms).
        for (h, n) in [(1e-3_f64, 1usize), (2.5e-3, 3)] {
            let i = new();
            i.set(&START)?;
            i.init()?;
            let mut x = start_state();
            let mut worst: f64 = 0.0;
            let steps = (0.6 / h).round() as usize;
            for k in 0..steps {
                let t = k as f64 * h;
                let u = inputs_at(t);
                i.set(&named_inputs(&u))?;
                i.step(t, h)?;
                for _ in 0..n {
                    x = plant.step(&x, &model_inputs(&u), h / n as f64);
                }
                let got = i.get(&STATE_NAMES)?;
                worst = worst.max(rel(&got, x.as_slice()));
                let out = i.get(&OUTPUT_NAMES)?;
                worst = worst.max(rel(&out, plant.output_vector(&x).as_slice()));
            }
            // The same arithmetic in the same order: equal to rounding, and |q| = 1.
            eprintln!("{} CS, h = {h}: worst difference {worst:e}", i.standard());
            assert!(
                worst <= 1e-13,
                "{}: h = {h}: worst difference {worst:e}",
                i.standard()
            );
            let q = i.get(&["quat_w", "quat_x", "quat_y", "quat_z"])?;
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-15, "|q| = {norm}");
            // The motion is large and coupled: far from the planar regime.
            let o = plant.outputs(&x);
            assert!(
                o.theta[0].abs().max(o.theta[1].abs()) > 0.5,
                "{:?}",
                o.theta
            );
        }
        Ok(())
    });
}

#[test]
fn model_exchange_derivatives_are_the_model_s() {
    let plant = Plant3d::new(&Params3d::default());
    on_both(false, |new| {
        let i = new();
        i.set(&START)?;
        i.init()?;
        i.enter_continuous_time()?;
        let x0 = i.states()?;
        assert!(rel(x0.as_slice(), start_state().as_slice()) == 0.0, "{x0}");
        // Along a trajectory of the model (not projected: Model Exchange keeps |q| by the
        // stabilizing term), with inputs on: the FMU's derivatives and outputs at each point.
        let mut x = x0;
        let mut worst: f64 = 0.0;
        for k in 0..400 {
            let t = k as f64 * 1e-3;
            let u = inputs_at(t);
            i.set(&named_inputs(&u))?;
            i.set_states(&x)?;
            let d = i.derivatives()?;
            let want = plant.derivatives(&x, &model_inputs(&u));
            worst = worst.max(rel(d.as_slice(), want.as_slice()));
            worst = worst.max(rel(
                &i.get(&OUTPUT_NAMES)?,
                plant.output_vector(&x).as_slice(),
            ));
            x = ballbot_fmu::sim::rk4_step(
                |_, x| plant.derivatives(x, &model_inputs(&u)),
                t,
                &x,
                1e-3,
            );
        }
        eprintln!("{} ME: worst difference {worst:e}", i.standard());
        assert!(worst <= 1e-13, "worst difference {worst:e}");
        let n = Plant3d::quaternion_norm(&x);
        assert!((n - 1.0).abs() < 1e-9, "|q| = {n} without projection");
        Ok(())
    });
}

#[test]
fn the_angles_start_values_set_the_initial_state() {
    let (theta, omega) = ([17.0 * DEG, -11.0 * DEG, 40.0 * DEG], [0.4, 0.0, 3.0]);
    on_both(true, |new| {
        for by_parameters in [false, true] {
            let i = new();
            let start: Vec<(String, f64)> = START
                .iter()
                .map(|(n, x)| {
                    let name = if by_parameters {
                        format!("{n}_0")
                    } else {
                        n.to_string()
                    };
                    (name, *x)
                })
                .collect();
            let refs: Vec<(&str, f64)> = start.iter().map(|(n, x)| (n.as_str(), *x)).collect();
            i.set(&refs)?;
            i.init()?;
            // Read back as given, bit for bit (initial="exact").
            let got = i.get(&[
                "theta_x", "theta_y", "theta_z", "omega_x", "omega_y", "omega_z", "v_x", "y_k",
            ])?;
            let want = [
                theta[0], theta[1], theta[2], omega[0], omega[1], omega[2], 0.2, -0.1,
            ];
            assert_eq!(got, want, "parameters: {by_parameters}");
            // The states initialization calculated from them.
            let q = i.get(&["quat_w", "quat_x", "quat_y", "quat_z"])?;
            assert_eq!(q, quaternion_from_tait_bryan(theta));
            let w = i.get(&["w_x", "w_y", "w_z"])?;
            assert_eq!(w, body_rates_from_tait_bryan(theta, omega));
            assert_eq!(
                i.get(&["psi_1", "psi_2", "psi_3", "heading"])?,
                [0.0, 0.0, 0.0, theta[2]]
            );
            // After a step the angles are the quaternion's: moved by their rates.
            i.step(0.0, 1e-3)?;
            let moved = i.get(&["theta_x", "theta_z"])?;
            assert!(
                (moved[0] - theta[0] - 1e-3 * omega[0]).abs() < 2e-5,
                "{moved:?}"
            );
            assert!(
                (moved[1] - theta[2] - 1e-3 * omega[2]).abs() < 2e-5,
                "{moved:?}"
            );
        }
        // Two different initial values for one angle, and a pitch outside the angle's range.
        let i = new();
        i.set(&[("theta_x", 0.1), ("theta_x_0", 0.2)])?;
        let e = i.init().unwrap_err();
        assert!(
            e.contains("theta_x = 0.1") && e.contains("theta_x_0 = 0.2"),
            "{e}"
        );
        let i = new();
        let e = i.set(&[("theta_y", 2.0)]).unwrap_err();
        assert!(e.contains("theta_y"), "{e}");
        Ok(())
    });
}

#[test]
fn directional_derivatives_match_central_differences() {
    on_both(false, |new| {
        let i = new();
        i.set(&START)?;
        i.set(&[("d_k", 0.2), ("b_r", 0.05), ("d_r", 0.01)])?;
        i.init()?;
        i.enter_continuous_time()?;
        // A general point: wheels turned, heading past its branch, every input on.
        let mut x = i.states()?;
        x[idx::PSI_2] = 0.7;
        x[idx::HEADING] += 0.1;
        let u = inputs_at(0.3);
        i.set(&named_inputs(&u))?;
        i.set_states(&x)?;
        let vr = |n: &str| i.vr(n);
        let knowns: Vec<u32> = STATE_NAMES
            .iter()
            .chain(&INPUT_NAMES)
            .map(|n| vr(n))
            .collect();
        let derivative_names: Vec<String> =
            STATE_NAMES.iter().map(|n| format!("der({n})")).collect();
        let unknown_names: Vec<&str> = derivative_names
            .iter()
            .map(String::as_str)
            .chain(OUTPUT_NAMES)
            .collect();
        let unknowns: Vec<u32> = unknown_names.iter().map(|n| vr(n)).collect();
        let eps = 1e-6;
        let mut worst: f64 = 0.0;
        for (j, &k) in knowns.iter().enumerate() {
            let mut seed = vec![0.0; knowns.len()];
            seed[j] = 1.0;
            let dd = i.directional(&unknowns, &knowns, &seed)?;
            let at = |by: f64| -> Result<Vec<f64>, String> {
                if j < 15 {
                    let mut xs = x;
                    xs[j] += by;
                    i.set_states(&xs)?;
                } else {
                    let mut us = u;
                    us[j - 15] += by;
                    i.set(&named_inputs(&us))?;
                }
                i.get(&unknown_names)
            };
            let (plus, minus) = (at(eps)?, at(-eps)?);
            i.set_states(&x)?;
            i.set(&named_inputs(&u))?;
            for m in 0..unknowns.len() {
                let fd = (plus[m] - minus[m]) / (2.0 * eps);
                let d = (fd - dd[m]).abs() / fd.abs().max(1.0);
                assert!(
                    d < 1e-6,
                    "d {} / d {}: directional {} vs central difference {fd}",
                    unknown_names[m],
                    named(PLANT).info.variables[k as usize].name,
                    dd[m]
                );
                worst = worst.max(d);
            }
        }
        eprintln!(
            "{}: worst directional vs central difference {worst:e}",
            i.standard()
        );
        Ok(())
    });
}

#[test]
fn small_tilts_give_the_planar_plant_s_outputs() {
    // Both plants from a small tilt in both planes, pushed in both directions; the 3-D plant's
    // difference is of second order in the motion (docs/MODEL3D.md, "Linearization and small
    // motions"): halving the motion divides it by about 4 or more.
    let planar = named("BallbotPlant");
    let (a_planar, a_3d) = (api2(planar).unwrap(), api2(named(PLANT)).unwrap());
    let compared = [
        "theta_x",
        "theta_y",
        "omega_x",
        "omega_y",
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
    let run = |scale: f64| -> (f64, f64) {
        let p = Raw::new(&a_planar.api, planar, true);
        let q = Inst::Two(Raw::new(&a_3d.api, named(PLANT), true));
        let start = [
            ("theta_x", 1.0 * DEG * scale),
            ("theta_y", -0.6 * DEG * scale),
        ];
        let set = |r: &Raw, vals: &[(&str, f64)]| {
            let vrs: Vec<u32> = vals.iter().map(|(n, _)| r.vr(n)).collect();
            let xs: Vec<f64> = vals.iter().map(|(_, x)| *x).collect();
            assert_eq!(r.set_real(&vrs, &xs), fmi2Status::fmi2OK);
        };
        set(&p, &start);
        q.set(&start).unwrap();
        assert_eq!(p.init(0.0), fmi2Status::fmi2OK);
        q.init().unwrap();
        let (mut diff, mut size): (f64, f64) = (0.0, 0.0);
        for k in 0..300 {
            let t = k as f64 * 1e-3;
            let push = [
                ("F_x", 0.3 * scale * (5.0 * t).sin()),
                ("F_y", -0.2 * scale),
            ];
            set(&p, &push);
            q.set(&push).unwrap();
            assert_eq!(p.do_step(t, 1e-3), fmi2Status::fmi2OK);
            q.step(t, 1e-3).unwrap();
            let vrs: Vec<u32> = compared.iter().map(|n| p.vr(n)).collect();
            let (_, a) = p.get_real(&vrs);
            let b = q.get(&compared).unwrap();
            for (x, y) in a.iter().zip(&b) {
                diff = diff.max((x - y).abs());
                size = size.max(x.abs());
            }
        }
        (diff, size)
    };
    let (d1, s1) = run(1.0);
    let (d2, s2) = run(0.5);
    eprintln!(
        "small tilts: largest output {s1:.3e}, difference {d1:.3e}; half: {s2:.3e}, {d2:.3e}"
    );
    assert!(d1 < 1e-3 * s1, "difference {d1:e} of outputs up to {s1:e}");
    assert!(d2 < d1 / 3.5, "halving the motion: {d1:e} -> {d2:e}");
}
