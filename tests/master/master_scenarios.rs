//! The papers' scenarios through the FMU zips in our co-simulation master (the `fmi` crate loads
//! them), and the master's own checks: CS against ME, wiring errors.

use crate::common;

use std::collections::BTreeMap;
use std::sync::OnceLock;

use ballbot_fmu::master::scenarios::{self, FmuSet, RunOptions};
use ballbot_fmu::master::ssp;
use ballbot_fmu::master::LoadedFmu;
use ballbot_fmu::master::MasterError;
use ballbot_fmu::master::Recording;
use ballbot_fmu::master::Signal;
use ballbot_fmu::master::Summary;
use ballbot_fmu::master::{ComponentSpec, Connection, JacobiStart, Ordering, System, SystemSpec};

const DEG: f64 = std::f64::consts::PI / 180.0;

use common::packaged as fmu;

fn fmus() -> &'static FmuSet {
    static SET: OnceLock<FmuSet> = OnceLock::new();
    SET.get_or_init(common::packaged_set)
}

fn run_with(name: &str, opts: &RunOptions) -> (Recording, Summary) {
    let s = scenarios::by_name(name).unwrap();
    scenarios::run(&s, fmus(), opts).unwrap_or_else(|e| panic!("{e}"))
}

fn run(name: &str) -> (Recording, Summary) {
    run_with(name, &RunOptions::default())
}

/// Largest |value| of `col` for t >= t0.
fn max_after(rec: &Recording, col: &str, t0: f64) -> f64 {
    let t = rec.time();
    rec.column(col)
        .unwrap()
        .iter()
        .zip(&t)
        .filter(|(_, &t)| t >= t0)
        .fold(0.0, |m, (v, _)| m.max(v.abs()))
}

fn value_at(rec: &Recording, col: &str, t0: f64) -> f64 {
    let t = rec.time();
    let k = t
        .iter()
        .position(|&t| t >= t0 - 1e-9)
        .expect("time in range");
    rec.column(col).unwrap()[k]
}

#[test]
fn balance_from_two_degrees_fig23() {
    let (rec, s) = run("balance");
    assert!(
        max_after(&rec, "theta_x", 3.0) < 0.05 * DEG,
        "tilt after 3 s: {} deg",
        max_after(&rec, "theta_x", 3.0) / DEG
    );
    assert!(
        max_after(&rec, "y_k", 3.0) < 0.01,
        "ball after 3 s: {} m",
        max_after(&rec, "y_k", 3.0)
    );
    assert!(s.settling_time_s.is_some_and(|t| t < 3.0), "{s:?}");
}

#[test]
fn plain_lqr_transfer_reaches_the_target_in_this_model_fig24() {
    // The paper reports 0.15 m short; in eq. 5 the position is a pure integrator (docs/MODEL.md).
    let (rec, s) = run("lqr_transfer");
    assert!(
        value_at(&rec, "y_k", 0.3) < 0.0,
        "non-minimum phase: the ball first moves back"
    );
    assert!(s.final_position_error_m < 0.005, "{s:?}");
}

#[test]
fn two_loop_with_low_pass_fig28() {
    let (rec, s) = run("two_loop_lowpass");
    let y = rec.column("y_k").unwrap();
    let t = rec.time();
    for (y, t) in y.iter().zip(&t) {
        if *t >= 5.0 {
            assert!((y - 0.5).abs() < 0.02, "y = {y} at t = {t}");
        }
    }
    assert!(s.peak_tilt_deg < 6.0, "{s:?}");
    let (_, step) = run("two_loop");
    assert!(
        step.peak_tilt_deg > s.peak_tilt_deg + 0.5,
        "the low-pass reduces the tilt: {} vs {}",
        step.peak_tilt_deg,
        s.peak_tilt_deg
    );
}

#[test]
fn heading_regulation_and_tracking_figs29_30() {
    let (rec, _) = run("heading");
    assert!(max_after(&rec, "theta_z", 5.0) < 0.5 * DEG);
    let (rec, s) = run("heading_tracking");
    assert!(
        (value_at(&rec, "theta_z", 9.9) - 25.0 * DEG).abs() < 0.05 * DEG,
        "{s:?}"
    );
}

#[test]
fn push_and_parameter_variations_stay_balanced() {
    for name in ["push", "added_mass", "low_friction_floor", "different_ball"] {
        let (rec, s) = run(name);
        assert!(max_after(&rec, "theta_x", 8.0) < 0.1 * DEG, "{name}: {s:?}");
        assert!(s.final_position_error_m < 0.02, "{name}: {s:?}");
    }
}

/// A parameter file reaches the plant FMU: added_mass run from a file that holds its heavier body
/// is the added_mass scenario, and not the nominal plant.
#[test]
fn plant_parameter_file_sets_the_plant_fmu() {
    use ballbot_fmu::fmus::plant::start_values;
    use ballbot_fmu::model::Params;
    let added = scenarios::by_name("added_mass").unwrap();
    let nominal = Params::default();
    let is_param = |n: &str| start_values(&nominal).iter().any(|(p, _)| *p == n);
    // The scenario's parameter changes go into a file; its initial tilt stays in the scenario.
    let mut toml = String::new();
    for (n, v) in added.plant.iter().filter(|(n, _)| is_param(n)) {
        toml += &format!("{n} = {v:?}\n");
    }
    assert!(toml.contains("M_b = "), "{toml}");
    let dir = std::env::temp_dir().join(format!("ballbot-params-scn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("heavy.toml");
    std::fs::write(&file, &toml).unwrap();
    let heavy = Params::load(&file).unwrap();
    assert_ne!(heavy.m_b, nominal.m_b);
    let mut tilt_only = added.clone();
    tilt_only.plant.retain(|(n, _)| !is_param(n));
    let run = |s: &scenarios::Scenario| {
        scenarios::run(s, fmus(), &RunOptions::default())
            .unwrap_or_else(|e| panic!("{e}"))
            .0
    };
    let direct = run(&added);
    let from_file = run(&tilt_only.clone().with_plant_params(&heavy));
    let default_plant = run(&tilt_only);
    for col in ["theta_x", "y_k", "theta_y", "x_k"] {
        assert_eq!(max_diff(&direct, &from_file, col), 0.0, "{col}");
    }
    assert!(max_diff(&direct, &default_plant, "theta_x") > 1e-3 * DEG);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn pham_double_loop_scenarios() {
    let (rec, s) = run("pham_impulse");
    assert!(
        max_after(&rec, "theta_x", 15.0) > 0.5 * DEG,
        "the kick tilts the body: {s:?}"
    );
    assert!(max_after(&rec, "theta_x", 23.0) < 0.1 * DEG, "{s:?}");
    let (rec, s) = run("pham_transfer");
    assert!((value_at(&rec, "x_k", 44.0) + 0.13).abs() < 0.01, "{s:?}");
    assert!((value_at(&rec, "y_k", 44.0) - 0.37).abs() < 0.01, "{s:?}");
    assert!(
        s.peak_tilt_deg < 1.0,
        "a ramped reference needs little tilt: {s:?}"
    );
}

/// Largest difference of a column between two runs, from row `skip` on.
fn max_diff_from(a: &Recording, b: &Recording, col: &str, skip: usize) -> f64 {
    a.column(col)
        .unwrap()
        .iter()
        .zip(b.column(col).unwrap())
        .skip(skip)
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

fn max_diff(a: &Recording, b: &Recording, col: &str) -> f64 {
    max_diff_from(a, b, col, 0)
}

#[test]
fn model_exchange_runs_agree_with_co_simulation() {
    let (cs, _) = run("balance");
    // Plant as ME in the master's RK4 at the base step: the same method as the CS plant's 1 ms RK4
    // sub-steps, so only rounding differs.
    let (me, _) = run_with(
        "balance",
        &RunOptions {
            plant_me: true,
            ..RunOptions::default()
        },
    );
    for col in ["theta_x", "omega_x", "y_k", "v_y", "psi_1", "psi_dot_1"] {
        let d = max_diff(&cs, &me, col);
        assert!(d < 1e-9, "{col}: CS and ME plant differ by {d}");
    }
    // Controllers as ME: their samples become time events the master handles at communication points.
    let (all_me, _) = run_with(
        "balance",
        &RunOptions {
            plant_me: true,
            controllers_me: true,
            ..RunOptions::default()
        },
    );
    // Row 0 (t = 0) differs by design: an ME controller takes its first sample in the event
    // iteration that ends initialization, a CS controller in its first fmi2DoStep.
    for col in ["theta_x", "y_k", "psi_dot_ref_1", "psi_ddot_1"] {
        let d = max_diff_from(&me, &all_me, col, 1);
        assert!(d < 1e-9, "{col}: CS and ME controllers differ by {d}");
    }
}

#[test]
fn wiring_errors_name_the_culprit() {
    let base = |signals: BTreeMap<String, Signal>| SystemSpec {
        components: vec![
            ComponentSpec::new("controller", fmus().controller.clone()),
            ComponentSpec::new("speed_loops", fmus().speed_loops.clone()),
            ComponentSpec::new("plant", fmus().plant.clone()),
        ],
        connections: None,
        signals,
        base_step: 1e-3,
        stop_time: 0.1,
        record_every: 1,
        me_substeps: 1,
        ordering: Default::default(),
    };
    let mut sig = BTreeMap::new();
    sig.insert("no_such_input".to_string(), Signal::Constant(1.0));
    let e = System::new(base(sig))
        .err()
        .expect("unknown signal rejected")
        .to_string();
    assert!(e.contains("no_such_input"), "{e}");

    let mut spec = base(BTreeMap::new());
    spec.components[0] = spec.components[0].clone().with("sample_period", 0.0085);
    let e = System::new(spec)
        .err()
        .expect("sample period off the base grid rejected")
        .to_string();
    assert!(
        e.contains("sample_period") && e.contains("controller"),
        "{e}"
    );

    let mut spec = base(BTreeMap::new());
    spec.components
        .push(ComponentSpec::new("plant2", fmus().plant.clone()));
    let e = System::new(spec)
        .err()
        .expect("two sources for one input rejected")
        .to_string();
    assert!(e.contains("ambiguous"), "{e}");

    let mut spec = base(BTreeMap::new());
    spec.components[2] = spec.components[2].clone().with("r_k", -1.0);
    let e = System::new(spec).err().expect("bad parameter rejected");
    // A failed FMU call, and the FMU's own reason, from its log, comes with it.
    assert!(
        matches!(&e, MasterError::Call { function, .. } if function.starts_with("fmi2")),
        "{e:?}"
    );
    let e = e.to_string();
    assert!(e.contains("plant") && e.contains("r_k = -1"), "{e}");

    // An Integer start value must be an integer (an SSP file may say 2.5), not rounded silently.
    let mut spec = base(BTreeMap::new());
    spec.components[0] = spec.components[0].clone().with("mode", 2.5);
    let e = System::new(spec)
        .err()
        .expect("fractional Integer rejected")
        .to_string();
    assert!(e.contains("mode = 2.5") && e.contains("Integer"), "{e}");

    // A controller FMU that does not command the speed loops is refused, naming the input.
    let mut wrong = fmus().clone();
    wrong.controller = fmu("Oscillator");
    let mut s = scenarios::by_name("balance").unwrap();
    s.controller.clear(); // as `ballbot scenario --controller` does
    let e = scenarios::run(&s, &wrong, &RunOptions::default())
        .expect_err("a loop without a command path rejected")
        .to_string();
    assert!(
        e.contains("psi_dot_ref_1") && e.contains("Oscillator"),
        "{e}"
    );

    // Explicit connections (as from an SSP file) must end on an input, one each.
    let conn = |f: (&str, &str), t: (&str, &str)| Connection {
        from: (f.0.into(), f.1.into()),
        to: (t.0.into(), t.1.into()),
    };
    for (conns, culprit) in [
        (
            vec![conn(("plant", "theta_x"), ("controller", "omega_qq"))],
            "omega_qq",
        ),
        (
            vec![conn(("plant", "theta_x"), ("controller", "u_x"))],
            "is not an input",
        ),
        (
            vec![
                conn(("plant", "theta_x"), ("controller", "theta_x")),
                conn(("plant", "theta_y"), ("controller", "theta_x")),
            ],
            "already has a connection",
        ),
    ] {
        let mut spec = base(BTreeMap::new());
        spec.connections = Some(conns);
        let e = System::new(spec)
            .err()
            .expect("bad connection rejected")
            .to_string();
        assert!(e.contains(culprit) && e.contains("controller"), "{e}");
    }
}

#[test]
fn recording_round_trips_through_csv() {
    let (rec, _) = run("heading");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heading.csv");
    rec.write_csv(&path).unwrap();
    let back = Recording::read_csv(&path).unwrap();
    assert_eq!(back.columns, rec.columns);
    assert_eq!(
        back.rows, rec.rows,
        "CSV keeps every digit (shortest round-trip formatting)"
    );
}

#[test]
fn speed_loops_fmu_settles_a_step_in_about_20_ms_fig6() {
    let mut signals = BTreeMap::new();
    signals.insert(
        "psi_dot_ref_1".to_string(),
        Signal::Step {
            at: 0.01,
            before: 0.0,
            after: 10.0,
        },
    );
    let spec = SystemSpec {
        components: vec![ComponentSpec::new(
            "speed_loops",
            fmus().speed_loops.clone(),
        )],
        connections: None,
        signals,
        base_step: 1e-3,
        stop_time: 0.06,
        record_every: 1,
        me_substeps: 1,
        ordering: Default::default(),
    };
    let rec = System::new(spec).unwrap().run().unwrap();
    let t = rec.time();
    let cmd = rec.column("psi_dot_cmd_1").unwrap();
    // Last time the commanded speed is outside the 2 % band around 10 rad/s.
    let settle = t
        .iter()
        .zip(&cmd)
        .filter(|(_, c)| (*c - 10.0).abs() > 0.2)
        .map(|(t, _)| *t)
        .fold(0.0, f64::max)
        - 0.01;
    assert!(
        (0.015..=0.025).contains(&settle),
        "2 % settling after {settle} s"
    );
    let acc = rec.column("psi_ddot_1").unwrap();
    assert!(
        acc.iter().all(|a| a.abs() <= 2000.0 + 1e-9),
        "acceleration limit"
    );
}

/// The balance scenario's system with the given ordering, to `stop` seconds.
fn balance_with(ordering: Ordering, stop: f64) -> Recording {
    let mut s = scenarios::by_name("balance").unwrap();
    s.stop_time = stop;
    let mut spec = scenarios::system_spec(&s, fmus(), &RunOptions::default());
    spec.ordering = ordering;
    System::new(spec).unwrap().run().unwrap()
}

#[test]
fn jacobi_start_from_initial_outputs_or_from_zero() {
    let gs = balance_with(Ordering::GaussSeidel, 2.0);
    let init = balance_with(Ordering::Jacobi(JacobiStart::InitialOutputs), 2.0);
    let zero = balance_with(Ordering::Jacobi(JacobiStart::Zero), 2.0);
    // Row 1 (t = 8 ms) holds the command of the controller's first sample (t = 0): from the
    // initialized outputs it sees the 2 deg tilt, from zeros it sees an upright robot.
    let u1 = |r: &Recording| r.column("u_x").unwrap()[1];
    assert_eq!(
        u1(&zero),
        0.0,
        "zero start: the first sample must see theta = 0"
    );
    assert!(
        u1(&init) != 0.0,
        "initial outputs: the first sample must see the tilt"
    );
    assert_eq!(u1(&init), u1(&gs), "the same first sample as Gauss-Seidel");
    // Against Gauss-Seidel only the base step of delay per connection is left (measured 0.011
    // deg); the zero start adds the late first correction (measured 0.063 deg in all).
    let d_init = max_diff(&init, &gs, "theta_x");
    let d_zero = max_diff(&zero, &gs, "theta_x");
    assert!(d_init < 0.025 * DEG, "{} deg", d_init / DEG);
    assert!(
        d_zero > 2.0 * d_init && d_zero < 0.1 * DEG,
        "{} deg",
        d_zero / DEG
    );
}

/// The SystemStructure.ssd of an .ssp file.
fn ssd_text(path: &std::path::Path) -> String {
    use std::io::Read;
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut s = String::new();
    zip.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut s)
        .unwrap();
    s
}

#[test]
fn exported_ssp_binds_the_initial_state_and_names_every_connection() {
    let s = scenarios::by_name("balance").unwrap();
    let spec = scenarios::system_spec(&s, fmus(), &RunOptions::default());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("balance.ssp");
    ssp::write_ssp(&spec, &[], &path).unwrap();
    let xml = ssd_text(&path);
    let plant = LoadedFmu::load(&fmus().plant).unwrap();
    if plant.variables.contains_key("theta_x_0") {
        assert!(xml.contains(r#"<ssv:Parameter name="theta_x_0">"#), "{xml}");
        assert!(!xml.contains(r#"<ssv:Parameter name="theta_x">"#), "{xml}");
    }
    let parsed = ssp::parse_ssd(&xml).unwrap();
    assert_eq!(
        parsed.connections.len(),
        xml.matches("<ssd:Connection ").count(),
        "every connection names its start element (libcosim needs it)"
    );
    // Read back, the file is the scenario: it starts from the tilt.
    let mut back = ssp::read_ssp(&path).unwrap();
    back.spec.stop_time = 0.1;
    let rec = System::new(back.spec.clone()).unwrap().run().unwrap();
    let theta0 = rec.column("theta_x").unwrap()[0];
    assert!((theta0 - 2.0 * DEG).abs() < 1e-12, "theta_x(0) = {theta0}");

    // System inputs on request: connections without startElement, read back as open inputs.
    let with_inputs = dir.path().join("inputs.ssp");
    ssp::write_ssp(&spec, &["y_ref"], &with_inputs).unwrap();
    let xml = ssd_text(&with_inputs);
    assert!(
        xml.contains(r#"<ssd:Connection startConnector="y_ref" endElement="controller""#),
        "{xml}"
    );
    assert_eq!(
        ssp::parse_ssd(&xml).unwrap().connections,
        parsed.connections
    );
    let e = ssp::write_ssp(&spec, &["no_such_input"], &dir.path().join("x.ssp"))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("no_such_input"), "{e}");

    // A start value given on both routes must agree.
    let mut both = spec.clone();
    let plant_spec = both
        .components
        .iter_mut()
        .find(|c| c.name == "plant")
        .unwrap();
    if plant.variables.contains_key("theta_x_0") {
        plant_spec.start.insert("theta_x_0".into(), 1.0 * DEG);
        let e = ssp::write_ssp(&both, &[], &dir.path().join("both.ssp"))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("theta_x") && e.contains("theta_x_0"), "{e}");
    }
}

/// The bytes of entry `name` of the zip at `path`.
fn zip_entry(path: &std::path::Path, name: &str) -> Vec<u8> {
    use std::io::Read;
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut b = Vec::new();
    zip.by_name(name).unwrap().read_to_end(&mut b).unwrap();
    b
}

/// For importers that apply no parameter binding (FMPy's `simulate_ssp`), each component with
/// start values runs a copy of its FMU that carries them in `resources/start_values.ssv`: the file
/// read back with every start value dropped still starts from the tilt, and runs exactly as with
/// them. The archive is reproducible.
#[test]
fn exported_ssp_carries_fmu_copies_with_the_start_values() {
    let s = scenarios::by_name("balance").unwrap();
    let spec = scenarios::system_spec(&s, fmus(), &RunOptions::default());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("balance.ssp");
    ssp::write_ssp(&spec, &[], &path).unwrap();
    let again = dir.path().join("again.ssp");
    ssp::write_ssp(&spec, &[], &again).unwrap();
    assert!(
        std::fs::read(&path).unwrap() == std::fs::read(&again).unwrap(),
        "two exports of the same scenario differ"
    );

    let mut back = ssp::read_ssp(&path).unwrap();
    back.spec.stop_time = 0.5;
    let plant = back
        .spec
        .components
        .iter()
        .find(|c| c.name == "plant")
        .unwrap();
    // The copy: the start value in its resources and as `start` in its modelDescription.xml,
    // under the GUID of the FMU as built (the library checks it).
    let ssv = String::from_utf8(zip_entry(&plant.fmu, "resources/start_values.ssv")).unwrap();
    let tilt = *plant.start.values().next().unwrap();
    assert!(
        ssv.contains(&format!("<ssv:Real value=\"{tilt:?}\"/>")),
        "{ssv}"
    );
    let copied = LoadedFmu::load(&plant.fmu).unwrap();
    let built = LoadedFmu::load(&fmus().plant).unwrap();
    let name = plant.start.keys().next().unwrap();
    assert_eq!(copied.var(name).unwrap().start, Some(tilt));
    assert_eq!(copied.instantiation_token(), built.instantiation_token());
    // A component without start values runs the FMU as built.
    let sl = back
        .spec
        .components
        .iter()
        .find(|c| c.name == "speed_loops")
        .unwrap();
    assert!(sl.start.is_empty());
    assert!(std::fs::read(&sl.fmu).unwrap() == std::fs::read(&fmus().speed_loops).unwrap());

    let with = System::new(back.spec.clone()).unwrap().run().unwrap();
    let mut bare = back.spec.clone();
    for c in &mut bare.components {
        c.start.clear();
    }
    let without = System::new(bare).unwrap().run().unwrap();
    let theta0 = without.column("theta_x").unwrap()[0];
    assert!((theta0 - 2.0 * DEG).abs() < 1e-12, "theta_x(0) = {theta0}");
    for col in ["theta_x", "y_k", "u_x", "psi_dot_1"] {
        assert_eq!(
            with.column(col).unwrap(),
            without.column(col).unwrap(),
            "{col}"
        );
    }
}

/// Components of one model with different start values get a copy each; one without start values
/// keeps the FMU as built.
#[test]
fn components_of_one_model_get_a_copy_each() {
    let osc = fmu("Oscillator");
    let comp = |name: &str, x: Option<f64>| ComponentSpec {
        name: name.into(),
        fmu: osc.clone(),
        model_exchange: false,
        start: x
            .map(|x| BTreeMap::from([("x".to_string(), x)]))
            .unwrap_or_default(),
    };
    let spec = SystemSpec {
        components: vec![
            comp("a", Some(0.25)),
            comp("b", Some(-0.5)),
            comp("c", None),
        ],
        connections: None,
        signals: BTreeMap::new(),
        base_step: 1e-3,
        stop_time: 0.01,
        record_every: 1,
        me_substeps: 1,
        ordering: Default::default(),
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("osc.ssp");
    ssp::write_ssp(&spec, &[], &path).unwrap();
    let parsed = ssp::parse_ssd(&ssd_text(&path)).unwrap();
    let sources: Vec<&str> = parsed.components.iter().map(|c| c.1.as_str()).collect();
    assert_eq!(
        sources,
        [
            "resources/Oscillator_a.fmu",
            "resources/Oscillator_b.fmu",
            "resources/Oscillator.fmu"
        ]
    );
    let mut back = ssp::read_ssp(&path).unwrap();
    for c in &mut back.spec.components {
        c.start.clear();
    }
    let rec = System::new(back.spec).unwrap().run().unwrap();
    let x0 = |c: &str| rec.column(&format!("{c}.x")).unwrap()[0];
    // Each copy starts from its own value; the FMU as built from its default (1).
    assert_eq!((x0("a"), x0("b"), x0("c")), (0.25, -0.5, 1.0));
}

/// A signal on an input that a connection drives would change nothing (the connection sets the
/// input at every step): refused, naming the connection, by name wiring and by explicit
/// connections alike.
#[test]
fn a_signal_on_a_connected_input_is_refused() {
    let s = scenarios::by_name("balance").unwrap();
    let mut spec = scenarios::system_spec(&s, fmus(), &RunOptions::default());
    spec.signals.insert("theta_x".into(), Signal::Constant(0.1));
    let e = System::new(spec.clone())
        .err()
        .expect("refused")
        .to_string();
    assert!(
        e.contains("signal theta_x") && e.contains("plant.theta_x -> controller.theta_x"),
        "{e}"
    );
    spec.connections = Some(vec![Connection {
        from: ("plant".into(), "theta_x".into()),
        to: ("controller".into(), "theta_x".into()),
    }]);
    let e = System::new(spec).err().expect("refused").to_string();
    assert!(e.contains("plant.theta_x -> controller.theta_x"), "{e}");
}
