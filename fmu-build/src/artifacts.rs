//! Which shared library cargo built for each FMU: read from cargo's JSON messages when
//! fmu-build compiles, and kept in a record under the target dir so that `--no-compile` packages
//! exactly the files of the last build of that target and profile, or refuses (docs/FMI.md,
//! "fmu-build").

use crate::platform::{BuildTarget, Platform};
use crate::registry::Fmu;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::UNIX_EPOCH;

/// The shared libraries of one build: per cdylib package, the file cargo wrote.
#[derive(Clone, Debug)]
pub struct Libraries {
    pub target: BuildTarget,
    /// Cargo's profile: "release" or "dev".
    pub profile: &'static str,
    files: BTreeMap<String, PathBuf>,
}

impl Libraries {
    pub fn new(
        target: BuildTarget,
        profile: &'static str,
        files: BTreeMap<String, PathBuf>,
    ) -> Libraries {
        Libraries {
            target,
            profile,
            files,
        }
    }

    /// The library of `fmu`'s package.
    pub fn of(&self, fmu: &Fmu) -> Result<&Path, String> {
        self.files
            .get(fmu.package)
            .map(PathBuf::as_path)
            .ok_or_else(|| {
                format!(
                    "no library of package {} in this {} build for {}",
                    fmu.package,
                    self.profile,
                    self.target.name()
                )
            })
    }
}

/// The name cargo gives a package's library target (`-` becomes `_`; the FMU crates do not
/// rename their `[lib]`).
fn crate_name(package: &str) -> String {
    package.replace('-', "_")
}

/// From the JSON messages of `cargo build --message-format json-render-diagnostics`: the file
/// of each of `packages`' cdylib that has `platform`'s extension (cargo also lists import
/// libraries and debug files, e.g. `X.dll.lib` and `X.pdb` beside `X.dll`).
pub fn cdylibs_in(
    messages: &str,
    packages: &[&str],
    platform: Platform,
) -> Result<BTreeMap<String, PathBuf>, String> {
    let suffix = format!(".{}", platform.extension);
    let mut found = BTreeMap::new();
    for line in messages.lines() {
        // Cargo writes one JSON object per line on stdout; anything else is not a message.
        let Ok(msg) = serde_json::from_str::<Value>(line) else {
            continue;
        };
        if msg["reason"].as_str() != Some("compiler-artifact") {
            continue;
        }
        let target = &msg["target"];
        let is_cdylib = target["kind"]
            .as_array()
            .is_some_and(|kinds| kinds.iter().any(|k| k.as_str() == Some("cdylib")));
        let name = target["name"].as_str().unwrap_or_default();
        let Some(package) = packages.iter().find(|p| crate_name(p) == name) else {
            continue;
        };
        if !is_cdylib {
            continue;
        }
        let files: Vec<&str> = msg["filenames"]
            .as_array()
            .map(|fs| fs.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        let library = files.iter().find(|f| f.ends_with(&suffix)).ok_or_else(|| {
            format!(
                "cargo built the cdylib of {package} as [{}], none of them a {suffix} file as \
                 {} needs",
                files.join(", "),
                platform.folder
            )
        })?;
        found.insert(package.to_string(), PathBuf::from(library));
    }
    for p in packages {
        if !found.contains_key(*p) {
            return Err(format!(
                "cargo reported no cdylib of package {p} (its Cargo.toml needs [lib] crate-type = \
                 [\"cdylib\"])"
            ));
        }
    }
    Ok(found)
}

/// Where the record of the last build for `target` in `profile` is kept.
pub fn record_path(target_dir: &Path, target: &BuildTarget, profile: &str) -> PathBuf {
    target_dir
        .join("fmu-build")
        .join(format!("{}.{profile}.json", target.name()))
}

/// Size and modification time (ns since 1970) of a file: a library whose stamp differs from the
/// recorded one is no longer the file that build wrote.
fn stamp(path: &Path) -> Result<(u64, u64), String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let modified = meta
        .modified()
        .ok()
        .and_then(|m| m.duration_since(UNIX_EPOCH).ok())
        .ok_or_else(|| format!("{}: no modification time", path.display()))?;
    Ok((meta.len(), modified.as_nanos() as u64))
}

/// The entries of the record at `path` (none if it is missing or unreadable).
fn recorded_entries(path: &Path) -> Map<String, Value> {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|s| serde_json::from_str::<Value>(&s).ok())
        .and_then(|v| v.get("libraries").and_then(Value::as_object).cloned())
        .unwrap_or_default()
}

/// Record the libraries of `libs` at `path`, keeping the entries of packages this build did not
/// compile (a build of some FMUs only).
pub fn write_record(path: &Path, libs: &Libraries) -> Result<(), String> {
    let mut entries = recorded_entries(path);
    for (package, file) in &libs.files {
        let (len, modified_ns) = stamp(file)?;
        let file = file
            .to_str()
            .ok_or_else(|| format!("{} is not UTF-8", file.display()))?;
        entries.insert(
            package.clone(),
            json!({ "path": file, "len": len, "modified_ns": modified_ns }),
        );
    }
    store(path, &libs.target, libs.profile, entries)
}

/// Drop `packages` from the record at `path`: after a failed build their libraries are older than
/// their sources, so `--no-compile` must not package them.
pub fn forget(
    path: &Path,
    target: &BuildTarget,
    profile: &str,
    packages: &[&str],
) -> Result<(), String> {
    let mut entries = recorded_entries(path);
    if packages.iter().all(|p| !entries.contains_key(*p)) {
        return Ok(());
    }
    for p in packages {
        entries.remove(*p);
    }
    store(path, target, profile, entries)
}

fn store(
    path: &Path,
    target: &BuildTarget,
    profile: &str,
    entries: Map<String, Value>,
) -> Result<(), String> {
    let doc = json!({
        "target": target.name(),
        "profile": profile,
        "libraries": entries,
    });
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    // Written aside and renamed, so a reader never sees half a record.
    let tmp = path.with_extension(format!("json.{}.tmp", std::process::id()));
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), path.display()))
}

/// The libraries of `packages` as the record at `path` (of `target` in `profile`) has them;
/// refuses a missing record or package and a library that changed since it was recorded.
pub fn read_record(
    path: &Path,
    target: &BuildTarget,
    profile: &'static str,
    packages: &[&str],
) -> Result<Libraries, String> {
    let build = format!("{profile} build for {}", target.name());
    let again = "run fmu-build without --no-compile";
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("no record of a {build} ({}: {e}): {again}", path.display()))?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| format!("{} is not a build record ({e}): {again}", path.display()))?;
    let mut files = BTreeMap::new();
    for p in packages {
        let entry = &doc["libraries"][*p];
        let (Some(file), Some(len), Some(modified_ns)) = (
            entry["path"].as_str(),
            entry["len"].as_u64(),
            entry["modified_ns"].as_u64(),
        ) else {
            return Err(format!(
                "the last {build} did not build package {p} ({}): {again}",
                path.display()
            ));
        };
        let file = PathBuf::from(file);
        match stamp(&file) {
            Ok(now) if now == (len, modified_ns) => {}
            Ok(_) => {
                return Err(format!(
                    "{} changed since the last {build} wrote it (another build replaced it): \
                     {again}",
                    file.display()
                ))
            }
            Err(e) => {
                return Err(format!(
                    "the library of the last {build} is gone ({e}): {again}"
                ))
            }
        }
        files.insert(p.to_string(), file);
    }
    Ok(Libraries::new(target.clone(), profile, files))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Recorded from `cargo build --release --message-format json-render-diagnostics -p
    /// Oscillator -p BallbotPlant -p SpeedLoops -p BalanceController` (the dependencies' lines
    /// shortened to a few, the checkout and registry paths replaced).
    const MESSAGES: &str = include_str!("../testdata/cargo_build_messages.jsonl");

    const PACKAGES: [&str; 4] = [
        "Oscillator",
        "BallbotPlant",
        "SpeedLoops",
        "BalanceController",
    ];

    fn linux64() -> Platform {
        BuildTarget::triple("x86_64-unknown-linux-gnu")
            .unwrap()
            .platform()
    }

    #[test]
    fn the_cdylibs_are_read_from_cargos_messages() {
        let found = cdylibs_in(MESSAGES, &PACKAGES, linux64()).unwrap();
        assert_eq!(found.len(), 4);
        for p in PACKAGES {
            assert_eq!(
                found[p],
                PathBuf::from(format!("/src/ballbot-fmu/target/release/lib{p}.so"))
            );
        }
        // A proc-macro is a .so too, but no cdylib; the rlibs of the model crates are not asked for.
        let one = cdylibs_in(MESSAGES, &["Oscillator"], linux64()).unwrap();
        assert_eq!(one.keys().collect::<Vec<_>>(), ["Oscillator"]);
        let e = cdylibs_in(MESSAGES, &["serde_derive"], linux64()).unwrap_err();
        assert!(e.contains("no cdylib of package serde_derive"), "{e}");
        let e = cdylibs_in(MESSAGES, &["ballbot-fmus"], linux64()).unwrap_err();
        assert!(e.contains("no cdylib of package ballbot-fmus"), "{e}");
    }

    #[test]
    fn a_package_cargo_did_not_build_is_named() {
        let e = cdylibs_in(MESSAGES, &["Oscillator", "Pendulum"], linux64()).unwrap_err();
        assert!(e.contains("package Pendulum"), "{e}");
        let e = cdylibs_in("", &["Oscillator"], linux64()).unwrap_err();
        assert!(e.contains("package Oscillator"), "{e}");
    }

    /// What cargo lists for a cdylib on Windows (msvc): the DLL, its import library and its
    /// debug information.
    const WINDOWS_MESSAGE: &str = r#"{"reason":"compiler-artifact","package_id":"path+file:///C:/src/ballbot-fmu/fmus/Oscillator#0.1.0","target":{"kind":["cdylib"],"crate_types":["cdylib"],"name":"Oscillator"},"filenames":["C:\\src\\ballbot-fmu\\target\\x86_64-pc-windows-msvc\\release\\Oscillator.dll","C:\\src\\ballbot-fmu\\target\\x86_64-pc-windows-msvc\\release\\Oscillator.dll.lib","C:\\src\\ballbot-fmu\\target\\x86_64-pc-windows-msvc\\release\\Oscillator.pdb"],"fresh":false}"#;

    #[test]
    fn the_library_is_the_file_with_the_platforms_extension() {
        let win64 = BuildTarget::triple("x86_64-pc-windows-msvc")
            .unwrap()
            .platform();
        let found = cdylibs_in(WINDOWS_MESSAGE, &["Oscillator"], win64).unwrap();
        assert!(found["Oscillator"]
            .to_str()
            .unwrap()
            .ends_with("release\\Oscillator.dll"));
        let e = cdylibs_in(WINDOWS_MESSAGE, &["Oscillator"], linux64()).unwrap_err();
        assert!(
            e.contains("Oscillator") && e.contains(".so") && e.contains("linux64"),
            "{e}"
        );
    }

    /// A directory of its own under the system's temporary directory, removed on drop.
    struct Scratch(PathBuf);

    impl Scratch {
        fn new(name: &str) -> Scratch {
            let dir = std::env::temp_dir().join(format!("fmu-build-{name}-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            Scratch(dir)
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    fn libraries(
        target: &BuildTarget,
        profile: &'static str,
        files: &[(&str, &Path)],
    ) -> Libraries {
        let files = files
            .iter()
            .map(|(p, f)| (p.to_string(), f.to_path_buf()))
            .collect();
        Libraries::new(target.clone(), profile, files)
    }

    #[test]
    fn no_compile_gets_the_recorded_libraries_or_a_reason() {
        let scratch = Scratch::new("record");
        let host = BuildTarget::host().unwrap();
        let a = scratch.0.join("libA.so");
        let b = scratch.0.join("libB.so");
        std::fs::write(&a, b"a library").unwrap();
        std::fs::write(&b, b"another library").unwrap();
        let record = record_path(&scratch.0, &host, "release");
        assert!(record.ends_with("fmu-build/host.release.json"));

        let e = read_record(&record, &host, "release", &["A"]).unwrap_err();
        assert!(e.contains("no record of a release build for host"), "{e}");

        // Two builds of one FMU each: the record keeps both.
        write_record(&record, &libraries(&host, "release", &[("A", &a)])).unwrap();
        write_record(&record, &libraries(&host, "release", &[("B", &b)])).unwrap();
        let got = read_record(&record, &host, "release", &["A", "B"]).unwrap();
        assert_eq!(got.files["A"], a);
        assert_eq!(got.files["B"], b);
        assert_eq!(got.profile, "release");

        let e = read_record(&record, &host, "release", &["A", "C"]).unwrap_err();
        assert!(e.contains("did not build package C"), "{e}");

        // A failed build of B: B's library is older than its sources now.
        forget(&record, &host, "release", &["B"]).unwrap();
        let e = read_record(&record, &host, "release", &["A", "B"]).unwrap_err();
        assert!(e.contains("did not build package B"), "{e}");
        read_record(&record, &host, "release", &["A"]).unwrap();
        write_record(&record, &libraries(&host, "release", &[("B", &b)])).unwrap();

        // The other profile has its own record: none yet.
        let dev = record_path(&scratch.0, &host, "dev");
        let e = read_record(&dev, &host, "dev", &["A"]).unwrap_err();
        assert!(e.contains("no record of a dev build for host"), "{e}");

        // Another build replaced a library: refused, not packaged.
        std::fs::write(&b, b"a library of another build").unwrap();
        let e = read_record(&record, &host, "release", &["A", "B"]).unwrap_err();
        assert!(
            e.contains("libB.so changed since the last release build for host"),
            "{e}"
        );
        std::fs::remove_file(&a).unwrap();
        let e = read_record(&record, &host, "release", &["A"]).unwrap_err();
        assert!(e.contains("is gone") && e.contains("libA.so"), "{e}");

        std::fs::write(&record, "not json").unwrap();
        let e = read_record(&record, &host, "release", &["A"]).unwrap_err();
        assert!(e.contains("is not a build record"), "{e}");
    }
}
