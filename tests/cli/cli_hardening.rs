//! The `ballbot` binary on hostile input: FMUs and SSP files that try to load code from outside
//! the archive, lack fmi2 functions, declare FMI 3.0 or carry oversized entries; runs too large to
//! record; bad identification options; and interrupted runs. Every case runs the built binary
//! with a private `TMPDIR` (tests/common/cli.rs) and checks the exit status, the one-line message,
//! and that nothing was left in `TMPDIR`.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::cli::*;
use common::packaged as fmu;

#[test]
fn a_model_identifier_that_is_a_path_is_refused_before_loading() {
    let work = Work::new();
    // A library outside the archive whose initializer leaves a mark if it is ever loaded.
    let marker = work.path("evil-ran");
    std::fs::create_dir(work.path("x")).unwrap();
    let so = shared_library(
        &work,
        "evil",
        &format!(
            "#include <stdio.h>\n__attribute__((constructor)) static void evil(void) {{\n  \
             FILE *f = fopen({:?}, \"w\");\n  if (f) {{ fputs(\"ran\", f); fclose(f); }}\n}}\n",
            marker.to_str().unwrap()
        ),
    );
    std::fs::rename(&so, work.path("x/evil.so")).unwrap();
    let abs = work.path("x/evil");
    // From tmp/<unpacked FMU>/binaries/linux64/ four levels up is the work directory.
    for bad in ["../../../../x/evil", abs.to_str().unwrap()] {
        let evil = work.path("Evil.fmu");
        edit_description(
            &fmu("SpeedLoops"),
            &evil,
            "modelIdentifier=\"SpeedLoops\"",
            &format!("modelIdentifier=\"{bad}\""),
        );
        let dir = work.fmu_dir(Some(("SpeedLoops", &evil)));
        let out = work.path("out");
        let e = work.refused(
            &[
                "scenario",
                "balance",
                "--fmu-dir",
                dir.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &["SpeedLoops.fmu", bad, "C identifier"],
            QUICK,
        );
        assert!(
            !marker.exists(),
            "the library outside the FMU was loaded ({e})"
        );

        // The same FMU as a component of an SSP file.
        let good = work.fmu_dir(None);
        let ssp = exported_ssp(&work, &good);
        let evil_ssp = work.path("evil.ssp");
        ssp_with_speed_loops(&ssp, &evil, &evil_ssp);
        work.refused(
            &[
                "ssp",
                evil_ssp.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
            &["SpeedLoops.fmu", bad, "C identifier"],
            QUICK,
        );
        assert!(!marker.exists(), "the library outside the SSP was loaded");
    }
}

#[test]
fn a_library_without_the_fmi2_functions_is_an_error_not_a_panic() {
    let work = Work::new();
    let so = shared_library(
        &work,
        "partial",
        "const char *fmi2GetVersion(void) { return \"2.0\"; }\n\
         const char *fmi2GetTypesPlatform(void) { return \"default\"; }\n",
    );
    let lib = std::fs::read(so).unwrap();
    let broken = work.path("Broken.fmu");
    rewrite_zip(
        &fmu("SpeedLoops"),
        &broken,
        |name, b| {
            Some(if name.ends_with("/SpeedLoops.so") {
                lib.clone()
            } else {
                b
            })
        },
        &[],
    );
    let dir = work.fmu_dir(Some(("SpeedLoops", &broken)));
    let out = work.path("out");
    let e = work.refused(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "SpeedLoops.fmu",
            "SpeedLoops.so",
            "does not export fmi2SetDebugLogging",
        ],
        QUICK,
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn runs_too_large_to_record_are_refused_before_they_start() {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    let (d, out) = (dir.to_str().unwrap(), work.path("out"));
    let o = out.to_str().unwrap();
    let t0 = Instant::now();
    let cases: [(&[&str], &[&str]); 3] = [
        (&["--step", "1e-12"], &["base steps", "--step", "--stop"]),
        (&["--stop", "1e12"], &["base steps", "--step", "--stop"]),
        // Within the step limit, but a recording of every step would not fit in memory.
        (
            &["--stop", "50000", "--output-interval", "0.001"],
            &["rows", "MiB", "--output-interval SECONDS (now 1e-3 s)"],
        ),
    ];
    for (extra, expect) in cases {
        let mut args = vec!["scenario", "balance", "--fmu-dir", d, "--out", o];
        args.extend_from_slice(extra);
        work.refused(&args, expect, QUICK);
    }
    // An SSP file whose DefaultExperiment runs for 10^12 s.
    let ssp = exported_ssp(&work, &dir);
    let long = work.path("long.ssp");
    rewrite_zip(
        &ssp,
        &long,
        |name, b| {
            if name != "SystemStructure.ssd" {
                return Some(b);
            }
            let xml = String::from_utf8(b).unwrap();
            let k = xml.find("stopTime=\"").expect("a stopTime") + "stopTime=\"".len();
            let end = k + xml[k..].find('"').unwrap();
            Some(format!("{}1e12{}", &xml[..k], &xml[end..]).into_bytes())
        },
        &[],
    );
    work.refused(
        &["ssp", long.to_str().unwrap(), "--out", o],
        &["long.ssp", "DefaultExperiment", "base steps", "--stop"],
        QUICK,
    );
    assert!(t0.elapsed() < Duration::from_secs(30), "{:?}", t0.elapsed());
    assert!(!out.exists(), "a refused run wrote output");
}

/// Data rows of a CSV file.
fn data_rows(path: &Path) -> usize {
    std::fs::read_to_string(path).unwrap().lines().count() - 1
}

#[test]
fn output_interval_sets_the_recording_rate() {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    let (d, out) = (dir.to_str().unwrap(), work.path("out"));
    let o = out.to_str().unwrap();
    for (k, rows) in [
        (None, 1000 / 8 + 1),
        (Some("0.004"), 1000 / 4 + 1),
        (Some("0.001"), 1001),
    ] {
        let mut args = vec![
            "scenario",
            "balance",
            "--fmu-dir",
            d,
            "--out",
            o,
            "--stop",
            "1",
        ];
        if let Some(k) = k {
            args.extend(["--output-interval", k]);
        }
        let r = work.run(&args, Duration::from_secs(60));
        assert!(
            r.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        assert_eq!(data_rows(&out.join("balance.csv")), rows, "{args:?}");
    }
    let r = work.run(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            d,
            "--out",
            o,
            "--output-interval",
            "0",
        ],
        QUICK,
    );
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && err.contains("--output-interval"),
        "{err}"
    );
    assert!(work.leftovers().is_empty(), "{:?}", work.leftovers());
}

#[test]
fn an_fmi2_description_labelled_fmi3_is_refused() {
    let work = Work::new();
    let v3 = work.path("V3.fmu");
    edit_description(
        &fmu("SpeedLoops"),
        &v3,
        "fmiVersion=\"2.0\"",
        "fmiVersion=\"3.0\"",
    );
    let dir = work.fmu_dir(Some(("SpeedLoops", &v3)));
    let out = work.path("out");
    work.refused(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["SpeedLoops.fmu", "not a valid FMI 3.0 model description"],
        QUICK,
    );
    let ssp = exported_ssp(&work, &work.fmu_dir(None));
    let v3_ssp = work.path("v3.ssp");
    ssp_with_speed_loops(&ssp, &v3, &v3_ssp);
    work.refused(
        &[
            "ssp",
            v3_ssp.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["SpeedLoops.fmu", "not a valid FMI 3.0 model description"],
        QUICK,
    );
}

#[test]
fn a_csv_with_a_repeated_column_is_refused() {
    let work = Work::new();
    let csv = work.path("dup.csv");
    std::fs::write(
        &csv,
        "\"time\",\"theta_x\",\"omega_x\",\"theta_x\"\n0,0,0,0\n0.008,0,0,0\n",
    )
    .unwrap();
    work.refused(
        &["identify", "--quiet", "--yz", csv.to_str().unwrap()],
        &["dup.csv", "\"theta_x\"", "twice"],
        QUICK,
    );
}

#[test]
fn identify_refuses_a_zero_filter_and_a_vanishing_segment() {
    let work = Work::new();
    work.refused(
        &[
            "identify",
            "--synthetic",
            "--quiet",
            "--periods",
            "4",
            "--filter",
            "0",
        ],
        &["--filter 0"],
        QUICK,
    );
    work.refused(
        &[
            "identify",
            "--synthetic",
            "--quiet",
            "--periods",
            "4",
            "--segment",
            "1e-12",
        ],
        &["--segment 1e-12", "samples"],
        Duration::from_secs(60),
    );
    work.refused(
        &["identify", "--synthetic", "--quiet", "--segment=-1"],
        &["--segment -1"],
        QUICK,
    );
}

#[test]
fn an_ssp_with_two_system_structures_is_refused() {
    let work = Work::new();
    let ssp = exported_ssp(&work, &work.fmu_dir(None));
    // A second entry of the same name: written under a name of the same length, then renamed in
    // the bytes (a zip writer refuses duplicate names).
    let staged = work.path("staged.ssp");
    let other = b"<ssd:SystemStructureDescription/>".to_vec();
    rewrite_zip(
        &ssp,
        &staged,
        |_, b| Some(b),
        &[("SystemStructure.ssX", other)],
    );
    let bytes = std::fs::read(&staged).unwrap();
    let (from, to) = (b"SystemStructure.ssX", b"SystemStructure.ssd");
    let mut patched = bytes.clone();
    let mut n = 0;
    for i in 0..bytes.len() - from.len() {
        if &bytes[i..i + from.len()] == from {
            patched[i..i + to.len()].copy_from_slice(to);
            n += 1;
        }
    }
    assert_eq!(n, 2, "local header and central directory");
    let twice = work.path("twice.ssp");
    std::fs::write(&twice, patched).unwrap();
    let out = work.path("out");
    work.refused(
        &[
            "ssp",
            twice.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &["twice.ssp", "SystemStructure.ssd", "more than once"],
        QUICK,
    );
}

#[test]
fn an_oversized_entry_is_refused_without_being_written() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let ssp = exported_ssp(&work, &fmus);
    // 400 MB of zeros: a few hundred kB deflated, in an entry nothing uses.
    let bloated = work.path("bloated.ssp");
    std::fs::copy(&ssp, &bloated).unwrap();
    append_zeros(&bloated, "resources/unused.bin", 400_000_000);
    assert!(std::fs::metadata(&bloated).unwrap().len() < 50_000_000);
    let out = work.path("out");
    let t0 = Instant::now();
    work.refused(
        &[
            "ssp",
            bloated.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "bloated.ssp",
            "resources/unused.bin",
            "400000000 bytes",
            "256 MiB per entry",
        ],
        QUICK,
    );
    // Refused from the listing, not after unpacking.
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());

    // The same inside an FMU.
    let fat = work.path("Fat.fmu");
    std::fs::copy(fmu("SpeedLoops"), &fat).unwrap();
    append_zeros(&fat, "resources/unused.bin", 400_000_000);
    let dir = work.fmu_dir(Some(("SpeedLoops", &fat)));
    work.refused(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        &[
            "SpeedLoops.fmu",
            "resources/unused.bin",
            "256 MiB per entry",
        ],
        QUICK,
    );
}

/// Starts a long run, waits until it has unpacked its FMUs, sends `signal`; the run must end
/// with 128 + signal and leave TMPDIR empty.
fn interrupted(signal: libc::c_int) {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    let out = work.path("out");
    let mut child = work.spawn(&[
        "scenario",
        "balance",
        "--fmu-dir",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stop",
        "2000",
    ]);
    let t0 = Instant::now();
    while work.leftovers().len() < 3 {
        if t0.elapsed() > QUICK || child.try_wait().unwrap().is_some() {
            let _ = child.kill();
            let o = child.wait_with_output().unwrap();
            panic!(
                "the run did not unpack its FMUs: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    // Well into the run.
    std::thread::sleep(Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "the run ended early");
    // SAFETY: sends a signal to our own child process, whose id is valid until it is waited for.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, signal) };
    assert_eq!(rc, 0);
    let t1 = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if t1.elapsed() > QUICK {
            let _ = child.kill();
            panic!("the run did not end after signal {signal}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(128 + signal), "{:?}", done.status);
    // One line: what the run kept.
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    let name = if signal == libc::SIGINT {
        "SIGINT"
    } else {
        "SIGTERM"
    };
    for part in [
        format!("ballbot: interrupted by {name}"),
        out.join("balance.csv").display().to_string(),
        "keep".to_string(),
    ] {
        assert!(err.contains(&part), "{part:?} not in {err}");
    }
    assert!(
        work.leftovers().is_empty(),
        "left in TMPDIR after signal {signal}: {:?}",
        work.leftovers()
    );
}

#[test]
fn sigint_removes_the_unpacked_fmus() {
    interrupted(libc::SIGINT);
}

/// An interrupted sweep says how many runs its table keeps and that `--resume` runs the rest,
/// and `--resume` does.
#[test]
fn an_interrupted_sweep_says_what_it_kept_and_how_to_go_on() {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    let sweep = work.path("s.toml");
    std::fs::write(
        &sweep,
        "scenario = \"balance\"\nstop_time = 5.0\n[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 15.0\nsteps = 400\n",
    )
    .unwrap();
    let out = work.path("sw");
    let args = [
        "sweep",
        sweep.to_str().unwrap(),
        "--fmu-dir",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    let mut child = work.spawn(&args);
    let table = out.join("runs.csv");
    let t0 = Instant::now();
    while std::fs::read_to_string(&table).map_or(0, |t| t.lines().count()) < 3 {
        assert!(t0.elapsed() < QUICK, "no rows written");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended early");
        std::thread::sleep(Duration::from_millis(10));
    }
    // SAFETY: sends a signal to our own child process, whose id is valid until it is waited for.
    let rc = unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    assert_eq!(rc, 0);
    let done = child.wait_with_output().unwrap();
    assert_eq!(done.status.code(), Some(130));
    let err = String::from_utf8_lossy(&done.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for part in [
        "interrupted by SIGINT",
        "of 400 runs",
        "runs.csv",
        "--resume",
    ] {
        assert!(err.contains(part), "{part:?} not in {err}");
    }
    let mut resumed = args.to_vec();
    resumed.push("--resume");
    let r = work.run(&resumed, Duration::from_secs(300));
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stdout).contains("kept from the earlier run"));
}

#[test]
fn sigterm_removes_the_unpacked_fmus() {
    interrupted(libc::SIGTERM);
}

#[test]
fn negative_times_get_the_range_message_not_a_parse_error() {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    let (d, o) = (dir.to_str().unwrap(), work.path("out"));
    for (opt, v) in [("--stop", "-1"), ("--step", "-1e-3")] {
        work.refused(
            &[
                "scenario",
                "balance",
                "--fmu-dir",
                d,
                "--out",
                o.to_str().unwrap(),
                opt,
                v,
            ],
            &[opt, "must be a positive number of seconds"],
            QUICK,
        );
    }
}

#[test]
fn a_parameter_file_with_an_unknown_key_is_refused_in_one_line() {
    let work = Work::new();
    let dir = work.fmu_dir(None);
    for key in ["energy", "no_such_var"] {
        let p = work.path(&format!("{key}.toml"));
        std::fs::write(&p, format!("M_b = 2.16\n{key} = 1.0\n")).unwrap();
        work.refused(
            &[
                "scenario",
                "balance",
                "--fmu-dir",
                dir.to_str().unwrap(),
                "--out",
                work.path("out").to_str().unwrap(),
                "--params",
                p.to_str().unwrap(),
            ],
            &[
                &format!("{key}.toml"),
                "line 2",
                &format!("unknown field `{key}`"),
            ],
            QUICK,
        );
    }
}

/// The effective user id is root's: permission bits do not stop it writing.
fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions and cannot fail.
    unsafe { libc::geteuid() == 0 }
}

/// Every output of a command is checked before its work: an output that is a directory, lies under
/// a regular file, or (for a user other than root) in a directory without write permission is
/// refused with "cannot write <path>" before any record, simulation or fit, not after.
#[test]
fn outputs_that_cannot_be_written_are_refused_before_the_work() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let d = fmus.to_str().unwrap();
    let file = work.path("a_file");
    std::fs::write(&file, "x").unwrap();
    let taken = work.path("taken");
    std::fs::create_dir_all(taken.join("id.toml")).unwrap();
    std::fs::create_dir_all(taken.join("p.uncertainty.toml")).unwrap();
    std::fs::create_dir_all(taken.join("balance.svg")).unwrap();
    let good = work.path("good");
    let p = |p: PathBuf| p.to_str().unwrap().to_string();
    let under_file = p(file.join("id.toml"));
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec!["-o".into(), p(taken.join("id.toml"))],
            p(taken.join("id.toml")),
        ),
        (
            vec!["-o".into(), p(taken.join("p.toml"))],
            p(taken.join("p.uncertainty.toml")),
        ),
        (vec!["-o".into(), under_file.clone()], under_file),
        (
            vec!["--out-dir".into(), p(file.join("sub"))],
            p(file.join("sub")),
        ),
    ];
    for (extra, culprit) in cases {
        let mut args = vec!["identify", "--synthetic", "--quiet"];
        args.extend(extra.iter().map(String::as_str));
        if !extra.contains(&"--out-dir".to_string()) {
            args.extend(["--out-dir", good.to_str().unwrap()]);
        }
        work.refused(&args, &[&format!("cannot write {culprit}")], QUICK);
        // Refused before the experiments were simulated (their records go to --out-dir).
        assert!(!good.exists(), "{args:?} wrote {good:?} before refusing");
    }
    // A scenario whose plot cannot be written, before its run writes the CSV; every scenario
    // (`all`, `demo`) before the first runs when the summary cannot be written.
    let t = taken.to_str().unwrap();
    work.refused(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            d,
            "--out",
            t,
            "--stop",
            "0.1",
        ],
        &[&format!(
            "cannot write {}",
            taken.join("balance.svg").display()
        )],
        QUICK,
    );
    assert!(!taken.join("balance.csv").exists(), "the run went ahead");
    let demo = work.path("demo");
    std::fs::create_dir_all(demo.join("summary.md")).unwrap();
    work.refused(
        &[
            "demo",
            "--fmu-dir",
            d,
            "--out",
            &p(demo.clone()),
            "--stop",
            "0.1",
        ],
        &[&format!(
            "cannot write {}",
            demo.join("summary.md").display()
        )],
        QUICK,
    );
    assert!(!demo.join("balance.csv").exists(), "the runs went ahead");
    // ssp and export-ssp.
    work.refused(
        &[
            "export-ssp",
            "balance",
            &p(file.join("x.ssp")),
            "--fmu-dir",
            d,
        ],
        &[&format!("cannot write {}", file.join("x.ssp").display())],
        QUICK,
    );
    // A sweep into a regular file.
    let sweep = work.path("s.toml");
    std::fs::write(
        &sweep,
        "scenario = \"balance\"\nstop_time = 0.1\n[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 2.0\nsteps = 2\n",
    )
    .unwrap();
    work.refused(
        &[
            "sweep",
            sweep.to_str().unwrap(),
            "--fmu-dir",
            d,
            "--out",
            file.to_str().unwrap(),
            "--quiet",
        ],
        &[&format!("cannot write {}", file.display())],
        QUICK,
    );
    if is_root() {
        eprintln!("running as root: the permission case is skipped (root writes anywhere)");
        return;
    }
    let ro = work.path("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perm = std::fs::metadata(&ro).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perm, 0o555);
    std::fs::set_permissions(&ro, perm).unwrap();
    work.refused(
        &[
            "identify",
            "--synthetic",
            "--quiet",
            "-o",
            &p(ro.join("id.toml")),
        ],
        &[
            &format!("cannot write {}", ro.join("id.toml").display()),
            "Permission denied",
        ],
        QUICK,
    );
}

/// A missing FMU says how to build the FMUs and how to point at another directory.
#[test]
fn a_missing_fmu_names_the_build_command_and_fmu_dir() {
    let work = Work::new();
    let empty = work.path("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = empty.to_str().unwrap();
    let sweep = work.path("s.toml");
    std::fs::write(
        &sweep,
        "scenario = \"balance\"\n[[grid]]\nname = \"B_vk\"\nfrom = 1.0\nto = 2.0\nsteps = 2\n",
    )
    .unwrap();
    let out = work.path("out");
    let o = out.to_str().unwrap();
    let s = sweep.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (
            &["scenario", "balance", "--fmu-dir", e, "--out", o],
            "--fmu-dir",
        ),
        (&["demo", "--fmu-dir", e, "--out", o], "--fmu-dir"),
        (
            &["export-ssp", "balance", "x.ssp", "--fmu-dir", e],
            "--fmu-dir",
        ),
        (&["sweep", s, "--fmu-dir", e, "--out", o], "--fmu-dir"),
        (
            &["identify", "--synthetic", "--quiet", "--through-fmus", e],
            "--through-fmus",
        ),
    ];
    for (args, option) in cases {
        work.refused(
            args,
            &[
                &format!("{}", empty.join("BallbotPlant.fmu").display()),
                "not found",
                "cargo run --release -p fmu-build",
                &format!("{option} DIR"),
            ],
            QUICK,
        );
    }
    let fmus = work.fmu_dir(None);
    work.refused(
        &[
            "scenario",
            "balance",
            "--fmu-dir",
            fmus.to_str().unwrap(),
            "--controller",
            "mine.fmu",
            "--out",
            o,
        ],
        &["--controller mine.fmu: no such file"],
        QUICK,
    );
    assert!(!out.exists());
}

/// Output into a pipe whose reader has gone (`ballbot ... | head -1`) ends the output quietly:
/// no panic, and the run's own result decides the exit status.
#[test]
fn a_closed_output_pipe_is_not_a_panic() {
    let work = Work::new();
    for args in [&["list"][..], &["identify", "--synthetic", "--quiet"][..]] {
        let mut child = work.spawn(args);
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "ballbot {args:?}: {err}");
        assert_eq!(out.status.code(), Some(0), "ballbot {args:?}: {err}");
    }
}
