//! The fuzzer in CI: every FMU in the FMU directory and its FMI 3.0 twin in `fmi3/` gets a
//! bounded number of cases (each in a forked child) with no crash, hang or oracle failure; and a
//! shorter in-process run of every FMU under valgrind memcheck shows no memory error or leak
//! whose stack passes through the FMU.
//!
//! `FMI_FUZZ_CASES` (default 4000) and `FMI_FUZZ_SEED` (default 1) change the forked run,
//! `FMI_FUZZ_VALGRIND_CASES` (default 300) the valgrind run. The FMUs are the ones in `$FMU_DIR`
//! or `<target>/fmu`; when there are none, the test builds them with
//! `cargo run --release -p fmu-build -- --check`.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;

fn root() -> PathBuf {
    let m = Path::new(env!("CARGO_MANIFEST_DIR"));
    m.parent().unwrap_or(m).to_path_buf()
}

fn fmu_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("FMU_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(d);
    }
    match std::env::var_os("CARGO_TARGET_DIR").filter(|d| !d.is_empty()) {
        Some(d) => {
            let d = PathBuf::from(d);
            if d.is_absolute() { d } else { root().join(d) }.join("fmu")
        }
        None => root().join("target").join("fmu"),
    }
}

fn list(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "fmu"))
                .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The FMU directories (FMI 2.0, then FMI 3.0) and the FMUs' names in each, building the FMUs
/// first if a directory has none.
fn fmus() -> &'static Vec<(PathBuf, Vec<String>)> {
    static FMUS: OnceLock<Vec<(PathBuf, Vec<String>)>> = OnceLock::new();
    FMUS.get_or_init(|| {
        let dir = fmu_dir();
        let dir3 = dir.join("fmi3");
        if list(&dir).is_empty() || list(&dir3).is_empty() {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let st = Command::new(cargo)
                .current_dir(root())
                .args(["run", "--release", "-q", "-p", "fmu-build", "--", "--check"])
                .status()
                .expect("cannot run cargo to build the FMUs");
            assert!(st.success(), "building the FMUs with fmu-build failed");
        }
        [dir, dir3]
            .into_iter()
            .map(|d| {
                let names = list(&d);
                assert!(!names.is_empty(), "no .fmu files in {}", d.display());
                (d, names)
            })
            .collect()
    })
}

fn env_u64(name: &str, default: u64) -> u64 {
    match std::env::var(name) {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{name}={v:?} is not a whole number")),
        Err(_) => default,
    }
}

fn fuzzer() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fmi-fuzz"))
}

/// Run `make(dir, name)` for every FMU of both versions, two processes at a time (the CI machine
/// has 2 cores); the results are named `<name>` (FMI 2.0) and `fmi3/<name>`.
fn for_each(make: impl Fn(&Path, &str) -> Command) -> Vec<(String, Output)> {
    let mut out = Vec::new();
    let mut running: Vec<(String, Child)> = Vec::new();
    let wait_one = |running: &mut Vec<(String, Child)>, out: &mut Vec<(String, Output)>| {
        let (n, c) = running.remove(0);
        let o = c.wait_with_output().expect("cannot wait for the fuzzer");
        out.push((n, o));
    };
    for (version, (dir, names)) in fmus().iter().enumerate() {
        for n in names {
            if running.len() >= 2 {
                wait_one(&mut running, &mut out);
            }
            let child = make(dir, n)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("cannot start fmi-fuzz");
            let label = if version == 0 {
                n.clone()
            } else {
                format!("fmi3/{n}")
            };
            running.push((label, child));
        }
    }
    while !running.is_empty() {
        wait_one(&mut running, &mut out);
    }
    out
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// The FMU's name in a result label (`fmi3/<name>` for FMI 3.0).
fn stem(label: &str) -> &str {
    label.strip_prefix("fmi3/").unwrap_or(label)
}

#[test]
fn every_fmu_survives_the_fuzzer() {
    let cases = env_u64("FMI_FUZZ_CASES", 4000);
    let seed = env_u64("FMI_FUZZ_SEED", 1);
    let runs = for_each(|dir, name| {
        let mut c = fuzzer();
        c.arg("--dir").arg(dir).args([
            "--fmu",
            name,
            "--cases",
            &cases.to_string(),
            "--seed",
            &seed.to_string(),
        ]);
        c
    });
    let mut bad = Vec::new();
    for (label, o) in &runs {
        let name = stem(label);
        let t = text(o);
        println!("{}", t.trim_end());
        let clean = t.contains(&format!("{name}: {cases} cases"))
            && t.contains("0 crashes, 0 hangs, 0 oracle failures");
        if !o.status.success() || !clean {
            bad.push(format!("{label}:\n{t}"));
        }
    }
    assert!(
        bad.is_empty(),
        "the fuzzer found failures (re-run one with `cargo run --release -p fmi-fuzz -- --fmu NAME --seed N --case K`):\n{}",
        bad.join("\n")
    );
}

/// Memcheck errors (kind and first frames) whose stack passes through a library the fuzzer
/// unpacked from an FMU (`.../fmi-fuzz-*/<id>.so`).
fn fmu_errors(xml: &str) -> Vec<String> {
    let mut found = Vec::new();
    for chunk in xml.split("<error>").skip(1) {
        let body = chunk.split("</error>").next().unwrap_or("");
        let through_fmu = body.split("<obj>").skip(1).any(|o| {
            let obj = o.split("</obj>").next().unwrap_or("");
            obj.contains("/fmi-fuzz-") && obj.ends_with(".so")
        });
        if !through_fmu {
            continue;
        }
        let tag = |t: &str| {
            body.split(&format!("<{t}>"))
                .nth(1)
                .and_then(|s| s.split(&format!("</{t}>")).next())
                .unwrap_or("")
                .to_string()
        };
        let frames: Vec<String> = body
            .split("<fn>")
            .skip(1)
            .take(6)
            .map(|f| f.split("</fn>").next().unwrap_or("").to_string())
            .collect();
        let what = match tag("what") {
            w if !w.is_empty() => w,
            _ => tag("text"),
        };
        found.push(format!("{} {}: {}", tag("kind"), what, frames.join(" < ")));
    }
    found
}

#[test]
fn fuzzer_run_under_valgrind_is_clean() {
    let have = Command::new("valgrind")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !have {
        println!(
            "SKIPPED: valgrind is not installed, so the memcheck run of the fuzzer did not run"
        );
        return;
    }
    let cases = env_u64("FMI_FUZZ_VALGRIND_CASES", 300);
    let tmp = tempfile::tempdir().expect("temporary directory");
    let xml = |dir: &Path, name: &str| {
        let version = if dir.ends_with("fmi3") { "fmi3-" } else { "" };
        tmp.path().join(format!("{version}{name}.memcheck.xml"))
    };
    let runs = for_each(|dir, name| {
        let mut c = Command::new("valgrind");
        c.args([
            "--tool=memcheck",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=99",
            "--xml=yes",
        ])
        .arg(format!("--xml-file={}", xml(dir, name).display()))
        .arg(env!("CARGO_BIN_EXE_fmi-fuzz"))
        .arg("--no-fork")
        .arg("--dir")
        .arg(dir)
        .args([
            "--fmu",
            name,
            "--cases",
            &cases.to_string(),
            "--timeout",
            "120",
        ]);
        c
    });
    let mut bad = Vec::new();
    for (label, o) in &runs {
        let name = stem(label);
        let dir = if label.starts_with("fmi3/") {
            fmu_dir().join("fmi3")
        } else {
            fmu_dir()
        };
        let t = text(o);
        println!("valgrind: {}", t.trim_end());
        let report = std::fs::read_to_string(xml(&dir, name)).unwrap_or_default();
        let errors = fmu_errors(&report);
        // Exit 0: clean; 1: the fuzzer's oracles failed (the forked test reports those);
        // 99: memcheck errors, judged by their stacks below; anything else: the run died.
        let code = o.status.code();
        if !matches!(code, Some(0) | Some(1) | Some(99)) {
            bad.push(format!(
                "{label}: the run under valgrind ended with {:?}:\n{t}",
                o.status
            ));
        }
        if !t.contains(&format!("{name}: {cases} cases")) {
            bad.push(format!(
                "{label}: the run under valgrind did not finish:\n{t}"
            ));
        }
        if !errors.is_empty() {
            bad.push(format!(
                "{label}: memcheck errors in the FMU:\n  {}",
                errors.join("\n  ")
            ));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn memcheck_errors_are_attributed_by_their_stack() {
    let frame = |obj: &str, f: &str| format!("<frame><obj>{obj}</obj><fn>{f}</fn></frame>");
    let xml = format!(
        "<valgrindoutput><error><kind>InvalidRead</kind><what>Invalid read of size 8</what><stack>{}{}</stack></error>\
         <error><kind>Leak_PossiblyLost</kind><xwhat><text>48 bytes possibly lost</text></xwhat><stack>{}</stack></error>\
         <error><kind>Leak_DefinitelyLost</kind><xwhat><text>64 bytes definitely lost</text></xwhat><stack>{}{}</stack></error></valgrindoutput>",
        frame("/tmp/fmi-fuzz-abc/Oscillator.so", "fmi2GetReal"),
        frame("/work/target/release/fmi-fuzz", "main"),
        frame("/work/target/release/fmi-fuzz", "std::rt::lang_start"),
        frame("/usr/lib/libc.so.6", "malloc"),
        frame("/tmp/fmi-fuzz-abc/Oscillator.so", "fmi2GetFMUstate"),
    );
    let e = fmu_errors(&xml);
    assert_eq!(e.len(), 2, "{e:?}");
    assert!(
        e[0].starts_with("InvalidRead Invalid read of size 8: fmi2GetReal"),
        "{e:?}"
    );
    assert!(
        e[1].starts_with("Leak_DefinitelyLost 64 bytes definitely lost"),
        "{e:?}"
    );
}
