//! The identification's uncertainty as a sweep's input: `ballbot identify -o` writes the standard
//! errors and correlation beside the parameter file, and an `[identification]` sweep draws its
//! plants from them; files that do not match the plant are refused before any run.

use crate::common;

use std::path::PathBuf;

use ballbot_fmu::identify::{run as identify, IdentifyArgs};
use ballbot_fmu::master::scenarios::FmuSet;
use ballbot_sweep::row::Status;
use ballbot_sweep::uncertainty::{beside, ParamUncertainty};
use ballbot_sweep::{execute, Plan, SweepSpec};

fn fmus() -> FmuSet {
    common::packaged_set()
}

fn temp_dir(name: &str) -> PathBuf {
    common::scratch_dir(&format!("sweep-ident-{name}"))
}

const SWEEP: &str = "scenario = \"balance\"\nmode = \"lqr\"\nstop_time = 2.0\nseed = 5\n\
                     [identification]\nruns = 6\nparams = \"ident.toml\"\n";

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test master sweep_identification::"
)]
fn identify_writes_the_uncertainty_and_a_sweep_draws_from_it() {
    let dir = temp_dir("files");
    let params = dir.join("ident.toml");
    let report = identify(&IdentifyArgs {
        synthetic: true,
        quiet: true,
        periods: 10,
        output: Some(params.clone()),
        ..IdentifyArgs::default()
    })
    .unwrap();
    let u = ParamUncertainty::load(&beside(&params)).unwrap();
    let free: Vec<&str> = report.correlation_params.iter().map(|p| p.name()).collect();
    assert_eq!(u.parameters, free);
    for (name, se) in u.parameters.iter().zip(&u.std_errors) {
        let row = report.rows.iter().find(|r| r.param.name() == name).unwrap();
        assert_eq!(row.std_error, Some(*se), "{name}");
    }
    assert_eq!(u.correlation[0][1], report.correlation[(0, 1)]);

    let spec = SweepSpec::parse(SWEEP, &dir).unwrap();
    let plan = Plan::new(&spec, &fmus()).unwrap();
    assert_eq!(plan.design.names, u.parameters);
    let r = execute(&plan, &dir.join("out"), None, 2, false, &mut |_| {}).unwrap();
    assert_eq!(r.rows.len(), 6);
    assert!(
        r.rows.iter().all(|r| r.status == Status::Ok),
        "{:?}",
        r.rows
    );
    // The draws scatter around the estimates by about their standard errors.
    let est = report.params.fields();
    for (k, name) in u.parameters.iter().enumerate() {
        let e = est.iter().find(|(n, _)| n == name).unwrap().1;
        let values: Vec<f64> = r.rows.iter().map(|row| row.values[k]).collect();
        assert!(values.iter().any(|v| *v != e), "{name} never varies");
        assert!(
            values.iter().all(|v| (v - e).abs() < 6.0 * u.std_errors[k]),
            "{name}: {values:?} around {e}"
        );
    }

    // A file naming a parameter the plant does not have is refused, naming it and the file.
    let mut bad = u.clone();
    bad.parameters[0] = "J_q".into();
    bad.save(&beside(&params)).unwrap();
    let e = Plan::new(&SweepSpec::parse(SWEEP, &dir).unwrap(), &fmus())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("identification.uncertainty") && e.contains("\"J_q\""),
        "{e}"
    );
    // So is a negative standard error.
    let mut bad = u;
    bad.std_errors[1] = -1.0;
    std::fs::write(beside(&params), toml_of(&bad)).unwrap();
    let e = Plan::new(&SweepSpec::parse(SWEEP, &dir).unwrap(), &fmus())
        .unwrap_err()
        .to_string();
    assert!(e.contains("std_errors of") && e.contains("= -1"), "{e}");
    // And a parameter file with a key the plant does not have.
    std::fs::write(&params, "J_w = 0.4\nJ_x = 1.0\n").unwrap();
    let e = Plan::new(&SweepSpec::parse(SWEEP, &dir).unwrap(), &fmus())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("identification.params") && e.contains("J_x"),
        "{e}"
    );
}

/// The file as written by hand (save() refuses nothing, so this is the same format).
fn toml_of(u: &ParamUncertainty) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "parameters = [{}]\nstd_errors = [{}]\ncorrelation = [{}]\n",
        u.parameters
            .iter()
            .map(|p| format!("{p:?}"))
            .collect::<Vec<_>>()
            .join(", "),
        list(&u.std_errors),
        u.correlation
            .iter()
            .map(|r| format!("[{}]", list(r)))
            .collect::<Vec<_>>()
            .join(", ")
    )
}
