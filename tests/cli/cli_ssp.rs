//! `ballbot export-ssp` and `ballbot ssp` as a user meets them: every option of export-ssp either
//! lands in the file or is refused, `--input` on an input a connection drives is refused, parameter
//! bindings that name no settable variable are refused before the run, and FMI 3.0 components
//! get the note that FMPy's `simulate_ssp` cannot run them. Through the built binary
//! (tests/common/cli.rs).

use crate::common;
use crate::common::fmi3 as common3;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::cli::*;

const RUN: Duration = Duration::from_secs(60);

/// A directory with the FMI 3.0 zips of the loop's three FMUs.
fn fmi3_dir(work: &Work) -> PathBuf {
    let d = work.path("fmus3");
    std::fs::create_dir_all(&d).unwrap();
    for name in ["BallbotPlant", "SpeedLoops", "BalanceController"] {
        let src = common3::fmu3_path(common::named(name)).unwrap();
        std::fs::copy(&src, d.join(format!("{name}.fmu"))).unwrap();
    }
    d
}

/// `ballbot export-ssp balance <name>` from the FMUs in `fmus`, with `extra` options.
fn export(work: &Work, fmus: &Path, name: &str, extra: &[&str]) -> (PathBuf, String) {
    let ssp = work.path(name);
    let mut args = vec![
        "export-ssp",
        "balance",
        ssp.to_str().unwrap(),
        "--fmu-dir",
        fmus.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let stdout = succeeded(work, &args, RUN);
    (ssp, stdout)
}

/// The CSV `path` as (header, rows).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn input_on_an_input_a_connection_drives_is_refused_naming_the_connection() {
    let work = Work::new();
    let (ssp, _) = export(&work, &work.fmu_dir(None), "loop.ssp", &[]);
    let out = work.path("out");
    let (s, o) = (ssp.to_str().unwrap(), out.to_str().unwrap());
    work.refused(
        &[
            "ssp",
            s,
            "--out",
            o,
            "--stop",
            "0.1",
            "--input",
            "theta_x=0.1",
        ],
        &[
            "--input theta_x",
            "plant.theta_x -> controller.theta_x",
            "drives it",
        ],
        QUICK,
    );
    assert!(!out.exists(), "a refused run wrote output");
    // An input that nothing drives still takes a constant, and is recorded once.
    let (open, _) = export(&work, &work.fmu_dir(None), "open.ssp", &["--system-inputs"]);
    succeeded(
        &work,
        &[
            "ssp",
            open.to_str().unwrap(),
            "--out",
            o,
            "--stop",
            "0.1",
            "--input",
            "y_ref=0.5",
        ],
        RUN,
    );
    let (header, rows) = csv(&out.join("open.csv"));
    let k: Vec<usize> = (0..header.len())
        .filter(|&k| header[k] == "y_ref")
        .collect();
    assert_eq!(k.len(), 1, "{header:?}");
    assert!(rows.iter().all(|r| r[k[0]] == 0.5));
}

#[test]
fn export_ssp_writes_into_out_and_records_step_interval_and_interfaces() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let d = fmus.to_str().unwrap();
    // --out DIR takes a relative file name into DIR, not into the current directory.
    let foo = work.path("foo");
    let common = [
        "--fmu-dir",
        d,
        "--step",
        "0.0005",
        "--output-interval",
        "0.02",
        "--plant-me",
        "--stop",
        "1",
    ];
    let mut args = vec![
        "export-ssp",
        "balance",
        "x.ssp",
        "--out",
        foo.to_str().unwrap(),
    ];
    args.extend_from_slice(&common);
    let said = succeeded(&work, &args, RUN);
    let ssp = foo.join("x.ssp");
    assert!(ssp.is_file(), "{said}");
    assert!(
        !work.path("x.ssp").exists(),
        "written into the current directory"
    );
    assert!(said.contains(ssp.to_str().unwrap()), "{said}");

    // The step, the recording interval and the plant's interface are in the file.
    let ssd = ssd_of(&ssp);
    assert!(ssd.contains("stepSize=\"0.0005\""), "{ssd}");
    assert!(ssd.contains("outputInterval=\"0.02\""), "{ssd}");
    assert!(ssd.contains("stopTime=\"1.0\""), "{ssd}");
    let component = |name: &str| {
        let k = ssd
            .find(&format!("<ssd:Component name=\"{name}\""))
            .unwrap_or_else(|| panic!("no component {name}"));
        ssd[k..k + ssd[k..].find('>').unwrap()].to_string()
    };
    assert!(
        component("plant").contains("implementation=\"ModelExchange\""),
        "{}",
        component("plant")
    );
    for c in ["controller", "speed_loops"] {
        assert!(
            !component(c).contains("implementation="),
            "{}",
            component(c)
        );
    }

    // `ballbot ssp` runs the file as recorded: the same rows as the scenario with those options.
    let out = work.path("out");
    let o = out.to_str().unwrap();
    succeeded(&work, &["ssp", ssp.to_str().unwrap(), "--out", o], RUN);
    let mut scenario = vec!["scenario", "balance", "--out", o];
    scenario.extend_from_slice(&common);
    succeeded(&work, &scenario, RUN);
    let (h_ssp, r_ssp) = csv(&out.join("x.csv"));
    let (h_sc, r_sc) = csv(&out.join("balance.csv"));
    assert_eq!(r_ssp.len(), 51, "1 s at 0.02 s");
    assert!((r_ssp[1][0] - 0.02).abs() < 1e-12, "{:?}", r_ssp[1]);
    assert_eq!(r_ssp.len(), r_sc.len());
    for col in ["theta_x", "y_k", "psi_dot_ref_1"] {
        let (a, b) = (
            h_ssp.iter().position(|h| h == col).unwrap(),
            h_sc.iter().position(|h| h == col).unwrap(),
        );
        for (x, y) in r_ssp.iter().zip(&r_sc) {
            assert_eq!(x[a], y[b], "{col} at t = {}", x[0]);
        }
    }

    // --controllers-me marks the two controllers.
    let (both, _) = export(&work, &fmus, "both.ssp", &["--controllers-me"]);
    let ssd = ssd_of(&both);
    assert_eq!(
        ssd.matches("implementation=\"ModelExchange\"").count(),
        2,
        "{ssd}"
    );

    // What cannot be recorded is refused, naming the option.
    work.refused(
        &[
            "export-ssp",
            "balance",
            "y.ssp",
            "--fmu-dir",
            d,
            "--step",
            "0.002",
            "--output-interval",
            "0.003",
        ],
        &["--output-interval", "--step"],
        QUICK,
    );
    let abs = work.path("abs.ssp");
    work.refused(
        &[
            "export-ssp",
            "balance",
            abs.to_str().unwrap(),
            "--out",
            foo.to_str().unwrap(),
            "--fmu-dir",
            d,
        ],
        &["--out", "abs.ssp"],
        QUICK,
    );
    assert!(!abs.exists() && !work.path("y.ssp").exists());
}

#[test]
fn export_ssp_of_fmi3_components_says_fmpy_cannot_run_them() {
    let work = Work::new();
    let (_, said) = export(&work, &fmi3_dir(&work), "loop3.ssp", &[]);
    assert!(
        said.contains("simulate_ssp") && said.contains("FMI 2.0 only"),
        "{said}"
    );
    for c in ["plant", "speed_loops", "controller"] {
        assert!(said.contains(c), "{said}");
    }
    let (_, said) = export(&work, &work.fmu_dir(None), "loop2.ssp", &[]);
    assert!(!said.contains("simulate_ssp"), "{said}");
}

#[test]
fn parameter_bindings_on_unknown_variables_or_outputs_are_refused_before_the_run() {
    let work = Work::new();
    let out = work.path("out");
    let o = out.to_str().unwrap();
    for (fmus, version) in [(work.fmu_dir(None), "2"), (fmi3_dir(&work), "3")] {
        let (ssp, _) = export(&work, &fmus, &format!("loop{version}.ssp"), &[]);
        let at = "<ssv:Parameter name=\"theta_x_0\">";
        for (name, expect) in [
            ("no_such_var", "BallbotPlant has no variable of that name"),
            ("energy", "an output that BallbotPlant computes"),
        ] {
            let bad = work.path(&format!("bad_{name}_{version}.ssp"));
            edit_ssd(
                &ssp,
                &bad,
                at,
                &format!(
                    "<ssv:Parameter name=\"{name}\"><ssv:Real value=\"1.0\"/></ssv:Parameter>{at}"
                ),
            );
            let e = work.refused(
                &["ssp", bad.to_str().unwrap(), "--out", o, "--stop", "0.1"],
                &["parameter binding", "component plant", name, expect],
                QUICK,
            );
            // Refused from the description, before any FMU call.
            assert!(!e.contains("fmi2") && !e.contains("fmi3"), "{e}");
        }
    }
    assert!(!out.exists(), "a refused run wrote output");
}

#[test]
fn sweep_fixed_entries_name_only_parameters() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    for name in ["energy", "no_such_var"] {
        let file = work.path(&format!("{name}.toml"));
        std::fs::write(
            &file,
            format!(
                "scenario = \"balance\"\n[fixed]\n{name} = 1.0\n[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 2.0\nsteps = 2\n"
            ),
        )
        .unwrap();
        work.refused(
            &[
                "sweep",
                file.to_str().unwrap(),
                "--fmu-dir",
                fmus.to_str().unwrap(),
                "--check",
            ],
            &[&format!("fixed.{name}"), "unknown parameter"],
            QUICK,
        );
    }
}
