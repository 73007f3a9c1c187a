//! `ballbot identify` end to end through files: experiment CSVs in FMPy's layout, the parameter
//! file, the validation plots, and the errors a user can cause. The fits here use short noise-free
//! records; in a debug build they are ignored (`cargo test --release --test cli ident_cli::`).

use ballbot_fmu::ident::experiment::{record_columns, synthetic_data, RustClosedLoop};
use ballbot_fmu::ident::input::InputChoice;
use ballbot_fmu::ident::validation::ValidationKind;
use ballbot_fmu::identify::{run, IdentifyArgs};
use ballbot_fmu::master::Recording;
use ballbot_fmu::model::Params;
use std::path::PathBuf;

/// `rec` without column `name`.
fn without(rec: &Recording, name: &str) -> Recording {
    let k = rec.columns.iter().position(|c| c == name).unwrap();
    let mut cols = rec.columns.clone();
    cols.remove(k);
    let mut out = Recording::new(cols);
    for row in &rec.rows {
        let mut r = row.clone();
        r.remove(k + 1);
        out.push(r);
    }
    out
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ballbot-ident-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_cli::"
)]
fn csv_records_in_parameter_file_out() {
    let dir = temp_dir("csv");
    let truth = Params::default();
    let data = synthetic_data(&RustClosedLoop, &truth, 3, 10, None).unwrap();
    let mut args = IdentifyArgs {
        quiet: true,
        periods: 10,
        output: Some(dir.join("identified.toml")),
        out_dir: Some(dir.join("plots")),
        ..IdentifyArgs::default()
    };
    for ((plane, rec), (_, val)) in data.identification.iter().zip(&data.validation) {
        let p = dir.join(format!("{}.csv", plane.name()));
        let v = dir.join(format!("{}_val.csv", plane.name()));
        rec.write_csv(&p).unwrap();
        if plane.name() == "yz" {
            // A record without the excitation (as an FMU run might log it): no free run.
            without(val, "excitation_x").write_csv(&v).unwrap();
        } else {
            val.write_csv(&v).unwrap();
        }
        match plane.name() {
            "yz" => (args.yz, args.validate_yz) = (Some(p), Some(v)),
            "xz" => (args.xz, args.validate_xz) = (Some(p), Some(v)),
            _ => (args.xy, args.validate_xy) = (Some(p), Some(v)),
        }
    }
    // The header is FMPy's: quoted names, time first, the plant FMU's variable names.
    let text = std::fs::read_to_string(dir.join("yz.csv")).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("\"time\",\"psi_ddot_1\""), "{header}");
    assert_eq!(header.split(',').count(), record_columns().len() + 1);

    // CSV input starts from Tables 3 and 4 (the truth here): perturb the guess through a file.
    let mut cad = truth;
    cad.j_w *= 1.3;
    cad.g_x *= 0.7;
    cad.g_y *= 1.3;
    cad.b_vk *= 0.7;
    cad.save(dir.join("cad.toml")).unwrap();
    args.initial = Some(dir.join("cad.toml"));
    let r = run(&args).unwrap();
    // Noise-free data: the fit is exact up to the integrators (RK4 at 1 ms for the data, 4 ms in
    // the fit).
    for (name, est, t) in [
        ("j_w", r.params.j_w, truth.j_w),
        ("g_x", r.params.g_x, truth.g_x),
        ("g_y", r.params.g_y, truth.g_y),
        ("b_vk", r.params.b_vk, truth.b_vk),
        ("g_z", r.params.g_z, truth.g_z),
    ] {
        assert!((est / t - 1.0).abs() < 1e-3, "{name}: {est} vs {t}");
    }
    // Without noise the free run reproduces even the ball position (which with noise drifts with
    // controller actions the free run cannot see).
    let free: Vec<_> = r
        .validation
        .iter()
        .filter(|v| v.kind == ValidationKind::FreeRun)
        .collect();
    assert_eq!(free.len(), 2);
    for v in free {
        assert!(v.min_bfr() > 99.0, "{}: {:?}", v.plane.name(), v.fits);
    }
    assert!(r
        .to_string()
        .contains("no free-run validation of the yz-plane"));
    // The parameter file loads back into the model core.
    let loaded = Params::load(dir.join("identified.toml")).unwrap();
    assert_eq!(loaded, r.params);
    loaded.validate().unwrap();
    // Fig. 20/21-style plots and their data.
    for plane in ["yz", "xz", "xy"] {
        for kind in ["segments", "free_run"] {
            if (plane, kind) == ("yz", "free_run") {
                continue;
            }
            let stem = dir.join("plots").join(format!("validation_{plane}_{kind}"));
            let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
            assert!(
                svg.contains("<svg") && svg.contains("measured"),
                "{plane} {kind}"
            );
            let rec = Recording::read_csv(&stem.with_extension("csv")).unwrap();
            assert_eq!(rec.rows.len(), 10 * 250);
        }
    }
    // The report prints every table.
    let text = r.to_string();
    for part in [
        "Parameters",
        "Identifiable combinations",
        "Sensitivity SVD",
        "Correlation",
        "Linear models",
        "Validation",
    ] {
        assert!(text.contains(part), "{part} missing:\n{text}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_name_the_culprit() {
    let e = run(&IdentifyArgs::default()).unwrap_err();
    assert!(e.contains("--synthetic"), "{e}");
    let e = run(&IdentifyArgs {
        synthetic: true,
        yz: Some("a.csv".into()),
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("not both"), "{e}");
    let e = run(&IdentifyArgs {
        synthetic: true,
        fix: vec!["mass".into()],
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("--fix") && e.contains("mass"), "{e}");
    let e = run(&IdentifyArgs {
        synthetic: true,
        pd: vec![1.0],
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("--pd"), "{e}");
    let e = run(&IdentifyArgs {
        yz: Some("/nonexistent/yz.csv".into()),
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("/nonexistent/yz.csv"), "{e}");
    let dir = temp_dir("bad");
    let p = dir.join("short.csv");
    std::fs::write(&p, "\"time\",\"theta_x\"\n0,0\n0.008,0\n").unwrap();
    let e = run(&IdentifyArgs {
        yz: Some(p.clone()),
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("psi_ddot_1") && e.contains("short.csv"), "{e}");
    // The speed-loop input model needs the controller's speed references, and sane loop settings.
    let e = run(&IdentifyArgs {
        yz: Some(p.clone()),
        input: InputChoice::SpeedLoops,
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(
        e.contains("psi_dot_ref_1") && e.contains("short.csv"),
        "{e}"
    );
    let e = run(&IdentifyArgs {
        yz: Some(p.clone()),
        input: InputChoice::SpeedLoops,
        speed_loop_tau: -1.0,
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("tau") && e.contains("-1"), "{e}");
    // Outputs never overwrite an input, and are checked before the fit.
    let before = std::fs::read(&p).unwrap();
    let e = run(&IdentifyArgs {
        yz: Some(p.clone()),
        output: Some(dir.join(".").join("short.csv")),
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("-o") && e.contains("refusing"), "{e}");
    let e = run(&IdentifyArgs {
        synthetic: true,
        output: Some(dir.join("missing").join("p.toml")),
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("-o") && e.contains("does not exist"), "{e}");
    let e = run(&IdentifyArgs {
        synthetic: true,
        pd: vec![1.0, 1.0, 0.0],
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("--pd") && e.contains("pd.n"), "{e}");
    assert_eq!(std::fs::read(&p).unwrap(), before);
    std::fs::remove_dir_all(&dir).ok();
}

/// Without an anchor the vertical planes' scaling is undetermined: the procedure stops and says
/// which combination to fix, before fitting.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_cli::"
)]
fn no_anchor_is_refused_with_the_direction() {
    let e = run(&IdentifyArgs {
        synthetic: true,
        quiet: true,
        periods: 3,
        fix: vec!["q_z".into()],
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(
        e.contains("undetermined") && e.contains("ln l") && e.contains("ln J_w"),
        "{e}"
    );
    let e = run(&IdentifyArgs {
        synthetic: true,
        quiet: true,
        periods: 3,
        fix: vec!["l".into()],
        ..IdentifyArgs::default()
    })
    .unwrap_err();
    assert!(e.contains("ln G_z") && e.contains("ln Q_z"), "{e}");
}

/// A record of the wrong plane does not fit: the run stops with what to check, not with an
/// internal message about the initial guess.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in debug: cargo test --release --test cli ident_cli::"
)]
fn a_record_of_the_wrong_plane_is_reported_as_a_misfit() {
    let dir = temp_dir("wrongplane");
    let data = synthetic_data(&RustClosedLoop, &Params::default(), 1, 5, None).unwrap();
    let (_, xz) = data
        .identification
        .iter()
        .find(|(pl, _)| pl.name() == "xz")
        .unwrap();
    // The error of identifying from `rec`, written to `name`, as the yz-plane record.
    let refused = |rec: &Recording, name: &str| {
        let p = dir.join(name);
        rec.write_csv(&p).unwrap();
        run(&IdentifyArgs {
            yz: Some(p),
            quiet: true,
            ..IdentifyArgs::default()
        })
        .unwrap_err()
    };
    let e = refused(xz, "xz_as_yz.csv");
    assert!(
        e.contains("drove") && e.contains("bound") && e.contains("plane"),
        "{e}"
    );
    // A finite but absurd value (a unit or parsing slip) is refused, not fitted to inf.
    let (_, yz) = &data.identification[0];
    let mut bad = yz.clone();
    let c = 1 + bad.columns.iter().position(|n| n == "theta_x").unwrap();
    bad.rows[5][c] = 1e300;
    let e = refused(&bad, "absurd.csv");
    assert!(
        e.contains("theta_x = 1e300") && e.contains("plausible"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
