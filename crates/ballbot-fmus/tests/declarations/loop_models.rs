//! The three FMU models wired by name and stepped in-process through the `FmuModel` trait (no C
//! ABI): the reference the FMU-zip runs are compared with, and a quick check of the loop itself.

use ballbot_fmus::balance_controller::BalanceController;
use ballbot_fmus::plant::BallbotPlant;
use ballbot_fmus::speed_loops::SpeedLoops;
use fmu_export::{Causality, FmuModel};

struct Inst<M: FmuModel> {
    m: M,
    v: Vec<f64>,
}

impl<M: FmuModel> Inst<M> {
    fn new(start: &[(&str, f64)]) -> Inst<M> {
        let mut v: Vec<f64> = M::INFO.variables.iter().map(|x| x.start).collect();
        for (name, value) in start {
            v[vr::<M>(name)] = *value;
        }
        // Initialized at t = 0, as the loop starts.
        let m = M::initialize(&mut v, 0.0).unwrap();
        Inst { m, v }
    }
    fn get(&self, name: &str) -> f64 {
        self.v[vr::<M>(name)]
    }
    /// A Co-Simulation step, then the outputs an importer would read after it (the FMU layer
    /// computes them when read, docs/FMI.md).
    fn step(&mut self, t: f64, h: f64) {
        self.m.do_step(&mut self.v, t, h).unwrap();
        self.m.outputs(&mut self.v, t + h);
    }
}

fn vr<M: FmuModel>(name: &str) -> usize {
    M::INFO.vr_of(name).unwrap_or_else(|e| panic!("{e}"))
}

/// Copies every output of `from` to the input of the same name of `to`.
fn wire<A: FmuModel, B: FmuModel>(from: &Inst<A>, to: &mut Inst<B>) {
    for (i, var) in B::INFO.variables.iter().enumerate() {
        if var.causality != Causality::Input {
            continue;
        }
        if let Some(j) = A::INFO
            .variables
            .iter()
            .position(|x| x.name == var.name && x.causality == Causality::Output)
        {
            to.v[i] = from.v[j];
        }
    }
}

struct Loop {
    c: Inst<BalanceController>,
    s: Inst<SpeedLoops>,
    p: Inst<BallbotPlant>,
}

impl Loop {
    fn new(plant: &[(&str, f64)], ctrl: &[(&str, f64)]) -> Loop {
        Loop {
            c: Inst::new(ctrl),
            s: Inst::new(&[]),
            p: Inst::new(plant),
        }
    }

    /// Gauss-Seidel at 1 ms: controller (8 ms), speed loops, plant.
    fn run(&mut self, t_end: f64, refs: &[(&str, f64)], mut each: impl FnMut(f64, &Loop)) {
        let h = 1e-3;
        let n = (t_end / h).round() as usize;
        for (name, value) in refs {
            let k = vr::<BalanceController>(name);
            self.c.v[k] = *value;
        }
        for k in 0..n {
            let t = k as f64 * h;
            if k % 8 == 0 {
                wire(&self.p, &mut self.c);
                self.c.step(t, 8.0 * h);
            }
            wire(&self.c, &mut self.s);
            wire(&self.p, &mut self.s);
            self.s.step(t, h);
            wire(&self.s, &mut self.p);
            self.p.step(t, h);
            each(t + h, self);
        }
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn lqr_loop_balances_from_two_degrees() {
    let mut l = Loop::new(
        &[("theta_x", 2.0 * DEG), ("theta_y", -DEG)],
        &[("mode", 2.0)],
    );
    let mut peak: f64 = 0.0;
    l.run(6.0, &[], |_, l| peak = peak.max(l.p.get("theta_x").abs()));
    let (th, y) = (l.p.get("theta_x"), l.p.get("y_k"));
    assert!(
        th.abs() < 0.05 * DEG,
        "theta_x = {} deg after 6 s",
        th / DEG
    );
    assert!(l.p.get("theta_y").abs() < 0.05 * DEG);
    assert!(y.abs() < 0.01, "y_k = {y} m after 6 s");
    assert!(peak < 2.5 * DEG);
}

#[test]
fn pd_loop_balances_tilt() {
    let mut l = Loop::new(&[("theta_x", 2.0 * DEG)], &[("mode", 1.0)]);
    l.run(4.0, &[], |_, _| {});
    assert!(
        l.p.get("theta_x").abs() < 0.2 * DEG,
        "theta_x = {} deg",
        l.p.get("theta_x") / DEG
    );
}

#[test]
fn two_loop_transfers_to_half_a_metre() {
    let mut l = Loop::new(&[], &[("mode", 3.0)]);
    l.run(6.0, &[("y_ref", 0.5)], |_, _| {});
    let y = l.p.get("y_k");
    assert!((y - 0.5).abs() < 0.02, "y_k = {y} m at 6 s");
}

#[test]
fn heading_returns_from_thirty_degrees() {
    let mut l = Loop::new(&[("theta_z", 30.0 * DEG)], &[("mode", 2.0)]);
    l.run(5.0, &[], |_, _| {});
    assert!(
        l.p.get("theta_z").abs() < 0.5 * DEG,
        "theta_z = {} deg",
        l.p.get("theta_z") / DEG
    );
}

#[test]
fn double_loop_balances_and_rejects_an_impulse() {
    let mut l = Loop::new(
        &[("theta_x", 2.0 * DEG), ("theta_y", 2.0 * DEG)],
        &[("mode", 4.0)],
    );
    l.run(8.0, &[], |_, _| {});
    assert!(
        l.p.get("theta_x").abs() < 0.1 * DEG,
        "theta_x = {} deg",
        l.p.get("theta_x") / DEG
    );
    assert!(l.p.get("theta_y").abs() < 0.1 * DEG);
}

#[test]
fn sensor_noise_is_seeded_and_the_loop_still_balances() {
    let run = |seed: f64| {
        let mut l = Loop::new(
            &[("theta_x", 1.0 * DEG)],
            &[
                ("mode", 2.0),
                ("imu_theta_noise", 0.05 * DEG),
                ("imu_omega_noise", 0.002),
                ("noise_seed", seed),
                ("encoder_counts", 4000.0),
            ],
        );
        let mut peak: f64 = 0.0;
        l.run(3.0, &[], |t, l| {
            if t > 1.5 {
                peak = peak.max(l.p.get("theta_x").abs())
            }
        });
        (l.p.get("theta_x"), peak)
    };
    let (a, peak) = run(7.0);
    let (b, _) = run(7.0);
    let (c, _) = run(8.0);
    assert_eq!(a, b, "same seed, same run");
    assert_ne!(a, c, "another seed, another noise");
    assert!(
        peak < 0.5 * DEG,
        "tilt with noise peaks at {} deg after 1.5 s",
        peak / DEG
    );
}

#[test]
fn plant_fmu_defaults_are_the_model_core_defaults() {
    let v: Vec<f64> = BallbotPlant::INFO
        .variables
        .iter()
        .map(|x| x.start)
        .collect();
    assert_eq!(
        ballbot_fmus::plant::params_from_values(&v).unwrap(),
        ballbot_model::model::params::Params::default()
    );
}

#[test]
fn controller_fmu_defaults_are_the_control_laws_defaults() {
    use ballbot_model::control::{
        double_loop::DoubleLoopParams, heading, pd::PdController, speed_loop::SpeedLoop,
        state_feedback, two_loop::TwoLoop,
    };
    let c = |name: &str| BalanceController::INFO.variables[vr::<BalanceController>(name)].start;
    let pd = PdController::default();
    assert_eq!(
        [c("pd_Kp"), c("pd_Kd"), c("pd_N"), c("sample_period")],
        [pd.kp, pd.kd, pd.n, pd.ts]
    );
    assert_eq!(
        [
            c("lqr_K_theta"),
            c("lqr_K_omega"),
            c("lqr_K_pos"),
            c("lqr_K_vel")
        ],
        state_feedback::PAPER_K
    );
    let tl = TwoLoop::default();
    assert_eq!(
        [
            c("tl_K_theta"),
            c("tl_K_omega"),
            c("tl_K_pos"),
            c("tl_K_vel")
        ],
        tl.k_inner
    );
    assert_eq!(
        [c("tl_Kp"), c("tl_Kd"), c("tl_tilt_max"), c("tl_lowpass_T")],
        [tl.kp, tl.kd, tl.tilt_limit, tl.ref_tau]
    );
    assert_eq!([c("hd_K_theta"), c("hd_K_omega")], heading::PAPER_K);
    let dl = DoubleLoopParams::default();
    assert_eq!(
        [c("dl_xi"), c("dl_omega_n"), c("dl_R")],
        [dl.xi, dl.omega_n, dl.r]
    );
    assert_eq!(
        [
            c("dl_Q_pos"),
            c("dl_Q_theta"),
            c("dl_Q_vel"),
            c("dl_Q_omega"),
            c("dl_Q_int")
        ],
        dl.q
    );
    let s = |name: &str| SpeedLoops::INFO.variables[vr::<SpeedLoops>(name)].start;
    let sl = SpeedLoop::default();
    assert_eq!(
        [
            s("sample_period"),
            s("tau"),
            s("accel_limit"),
            s("speed_limit"),
            s("k_meas")
        ],
        [sl.ts, sl.tau, sl.accel_limit, sl.speed_limit, sl.k_meas]
    );
}

#[test]
fn plant_start_values_invert_params_from_values() {
    use ballbot_fmus::plant::{params_from_values, start_values};
    let p = ballbot_model::model::params::Params {
        m_b: 2.66,
        l: 0.23,
        d_k: 0.4,
        ..Default::default()
    };
    let mut v: Vec<f64> = BallbotPlant::INFO
        .variables
        .iter()
        .map(|x| x.start)
        .collect();
    for (name, value) in start_values(&p) {
        let i = vr::<BallbotPlant>(name);
        assert_eq!(
            BallbotPlant::INFO.variables[i].causality,
            Causality::Parameter,
            "{name}"
        );
        v[i] = value;
    }
    assert_eq!(params_from_values(&v).unwrap(), p);
    // A parameter file's keys are the plant FMU's parameter names.
    let file: toml::Table = toml::from_str(&p.to_toml_string()).unwrap();
    let mut keys: Vec<&str> = file.keys().map(String::as_str).collect();
    let mut names: Vec<&str> = start_values(&p).iter().map(|(n, _)| *n).collect();
    keys.sort_unstable();
    names.sort_unstable();
    assert_eq!(keys, names);
}
