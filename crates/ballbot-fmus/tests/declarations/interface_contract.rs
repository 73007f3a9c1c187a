//! The FMUs against the interface contract (docs/INTERFACE.md): names, causalities, units and
//! defaults that users rely on. The plant's parameter table is read from the document itself.

use ballbot_fmus::balance_controller::BalanceController;
use ballbot_fmus::plant::BallbotPlant;
use ballbot_fmus::plant3d::BallbotPlant3D;
use ballbot_fmus::speed_loops::SpeedLoops;
use ballbot_master::scenarios::Plant;
use fmu_export::{Causality, FmuModel, Var, VarType};

// Every FMU offers Model Exchange and Co-Simulation (checked when the test compiles).
const _: () = assert!(BallbotPlant::INFO.model_exchange && BallbotPlant::INFO.co_simulation);
const _: () = assert!(BallbotPlant3D::INFO.model_exchange && BallbotPlant3D::INFO.co_simulation);
const _: () = assert!(SpeedLoops::INFO.model_exchange && SpeedLoops::INFO.co_simulation);
const _: () =
    assert!(BalanceController::INFO.model_exchange && BalanceController::INFO.co_simulation);

fn var<M: FmuModel>(name: &str) -> &'static Var {
    M::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| {
            panic!(
                "{} has no variable {name} (interface contract)",
                M::INFO.name
            )
        })
}

fn check<M: FmuModel>(names: &[&str], causality: Causality, unit: &str) {
    for n in names {
        let v = var::<M>(n);
        assert_eq!(v.causality, causality, "{}.{n}", M::INFO.name);
        assert_eq!(v.unit, Some(unit), "{}.{n} unit", M::INFO.name);
        assert!(
            !v.description.is_empty(),
            "{}.{n} has a description",
            M::INFO.name
        );
        if unit == "rad" {
            assert_eq!(
                v.display_unit,
                Some("deg"),
                "{}.{n} shows in deg",
                M::INFO.name
            );
        }
    }
}

fn numbered(prefix: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{prefix}_{i}")).collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// The contract's plant parameter table: (name, unit, default) per row.
fn contract_plant_parameters() -> Vec<(String, String, f64)> {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/INTERFACE.md"
    ))
    .unwrap();
    let table = doc
        .split("## BallbotPlant")
        .nth(1)
        .unwrap()
        .split("Initial state")
        .next()
        .unwrap();
    let mut out = Vec::new();
    for line in table
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| name") && !l.starts_with("|---"))
    {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let (names, unit, defaults) = (cells[1], cells[2], cells[3]);
        let defaults: Vec<f64> = defaults
            .split(',')
            .map(|d| {
                d.split_whitespace()
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap_or_else(|e| panic!("{line}: {e}"))
            })
            .collect();
        for (name, default) in names.split(',').map(str::trim).zip(defaults.iter().cycle()) {
            out.push((name.to_string(), unit.to_string(), *default));
        }
    }
    assert_eq!(out.len(), 19, "the contract lists 19 plant parameters");
    out
}

fn check_plant_parameters<M: FmuModel>(lacks: &[&str]) {
    for (name, unit, default) in contract_plant_parameters() {
        if lacks.contains(&name.as_str()) {
            assert!(
                !M::INFO.variables.iter().any(|v| v.name == name),
                "{} has {name}, which it should not",
                M::INFO.name
            );
            continue;
        }
        let v = var::<M>(&name);
        assert_eq!(v.causality, Causality::Parameter, "{name}");
        assert_eq!(v.ty, VarType::Real, "{name}");
        assert_eq!(v.unit, Some(unit.as_str()), "{name} unit");
        assert_eq!(v.start, default, "{name} default");
    }
}

#[test]
fn plant_parameters_match_the_contract_table() {
    check_plant_parameters::<BallbotPlant>(&[]);
}

/// The 3-D plant has the contract's parameters with their units and defaults, except the planar
/// heading's G_z and Q_z, which have no counterpart (docs/MODEL3D.md, "Heading").
#[test]
fn the_3d_plant_has_the_contract_s_parameters_but_the_planar_heading_s() {
    check_plant_parameters::<BallbotPlant3D>(Plant::ThreeD.lacks());
    assert_eq!(Plant::ThreeD.lacks(), ["G_z", "Q_z"]);
}

fn check_plant_signals<M: FmuModel>() {
    check::<M>(&strs(&numbered("psi_ddot")), Causality::Input, "rad/s2");
    check::<M>(&strs(&numbered("tau")), Causality::Input, "N.m");
    check::<M>(&["F_x", "F_y"], Causality::Input, "N");
    check::<M>(&["T_z"], Causality::Input, "N.m");
    check::<M>(&["theta_x", "theta_y", "theta_z"], Causality::Output, "rad");
    check::<M>(
        &["omega_x", "omega_y", "omega_z"],
        Causality::Output,
        "rad/s",
    );
    check::<M>(&["x_k", "y_k"], Causality::Output, "m");
    check::<M>(&["v_x", "v_y"], Causality::Output, "m/s");
    check::<M>(&strs(&numbered("psi")), Causality::Output, "rad");
    check::<M>(&strs(&numbered("psi_dot")), Causality::Output, "rad/s");
    // The initial state's start values are settable before initialization (e.g. theta_x =
    // 0.0349): on BallbotPlant these are states, on BallbotPlant3D the angles and rates are
    // outputs the quaternion and body rates are calculated from.
    for n in [
        "theta_x", "theta_y", "theta_z", "omega_x", "omega_y", "omega_z", "x_k", "y_k", "v_x",
        "v_y",
    ] {
        let v = var::<M>(n);
        assert_eq!(
            v.initial,
            Some(fmu_export::Initial::Exact),
            "{}.{n}",
            M::INFO.name
        );
        assert_eq!(v.start, 0.0, "{n}");
        let p = var::<M>(&format!("{n}_0"));
        assert_eq!(p.causality, Causality::Parameter, "{n}_0");
        assert_eq!(p.unit, v.unit, "{n}_0");
    }
}

#[test]
fn plant_signals() {
    check_plant_signals::<BallbotPlant>();
}

#[test]
fn the_3d_plant_has_the_plant_s_signals() {
    check_plant_signals::<BallbotPlant3D>();
    check::<BallbotPlant3D>(&["q_w", "q_x", "q_y", "q_z"], Causality::Output, "1");
    check::<BallbotPlant3D>(&["w_x", "w_y", "w_z"], Causality::Output, "rad/s");
}

#[test]
fn speed_loops_signals() {
    check::<SpeedLoops>(&strs(&numbered("psi_dot_ref")), Causality::Input, "rad/s");
    check::<SpeedLoops>(&strs(&numbered("psi_dot")), Causality::Input, "rad/s");
    check::<SpeedLoops>(&strs(&numbered("psi_ddot")), Causality::Output, "rad/s2");
    check::<SpeedLoops>(&["sample_period"], Causality::Parameter, "s");
    assert_eq!(var::<SpeedLoops>("sample_period").start, 0.001);
}

#[test]
fn balance_controller_signals() {
    check::<BalanceController>(&["theta_x", "theta_y", "theta_z"], Causality::Input, "rad");
    check::<BalanceController>(
        &["omega_x", "omega_y", "omega_z"],
        Causality::Input,
        "rad/s",
    );
    check::<BalanceController>(&strs(&numbered("psi")), Causality::Input, "rad");
    check::<BalanceController>(&strs(&numbered("psi_dot")), Causality::Input, "rad/s");
    check::<BalanceController>(&["x_ref", "y_ref"], Causality::Input, "m");
    check::<BalanceController>(&["theta_z_ref"], Causality::Input, "rad");
    check::<BalanceController>(&strs(&numbered("psi_dot_ref")), Causality::Output, "rad/s");
    check::<BalanceController>(&["sample_period"], Causality::Parameter, "s");
    assert_eq!(var::<BalanceController>("sample_period").start, 0.008);
    let mode = var::<BalanceController>("mode");
    assert_eq!(
        (mode.causality, mode.ty),
        (Causality::Parameter, VarType::Integer)
    );
    // The paper's gains as defaults.
    for (n, v) in [
        ("pd_Kp", 23.0),
        ("pd_Kd", 4.0),
        ("pd_N", 300.0),
        ("tl_Kp", 0.159),
        ("tl_Kd", 0.0628),
        ("hd_K_theta", 1.2910),
        ("hd_K_omega", 1.4318),
    ] {
        assert_eq!(var::<BalanceController>(n).start, v, "{n}");
    }
    assert!((var::<BalanceController>("tl_tilt_max").start.to_degrees() - 6.0).abs() < 1e-12);
}
