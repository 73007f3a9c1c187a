//! Shared helpers of the FMI validation tests: the registry, and the FMUs built once per test
//! binary with the fmu-build library (release profile, same target dir as the tests).
#![allow(dead_code)]

pub mod cli;
pub mod fmi3;
pub mod ident;
pub mod md;
pub mod raw;
pub mod state_bytes;
pub mod svg;

use fmu_build::registry::Fmu;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

pub fn registry() -> &'static [Fmu] {
    fmu_build::fmus::all()
}

/// What the tests build of one FMU: the packaged .fmu and the library cargo wrote.
#[derive(Clone)]
struct Built {
    fmu: PathBuf,
    library: PathBuf,
}

/// The FMUs named in `$FMU_ONLY` (comma-separated), else all.
fn selected(f: &Fmu) -> bool {
    let only = std::env::var("FMU_ONLY").unwrap_or_default();
    only.is_empty() || only.split(',').any(|n| n == f.info.name)
}

/// Per FMU: what was built, or why it could not be.
fn built() -> &'static HashMap<&'static str, Result<Built, String>> {
    static BUILT: OnceLock<HashMap<&'static str, Result<Built, String>>> = OnceLock::new();
    BUILT.get_or_init(|| {
        let fmus: Vec<Fmu> = registry().iter().filter(|f| selected(f)).copied().collect();
        let opts = fmu_build::Options::default();
        let mut out = HashMap::new();
        // One cargo invocation for all; if that fails, one per FMU to find the broken one.
        let all = fmu_build::compile(&fmus, &opts);
        for f in &fmus {
            let libs = match &all {
                Ok(libs) => Ok(libs.clone()),
                Err(_) => fmu_build::compile(std::slice::from_ref(f), &opts),
            };
            let r = libs.and_then(|libs| {
                let library = libs.of(f)?.to_path_buf();
                let fmu = fmu_build::package(
                    f,
                    &library,
                    libs.target.platform(),
                    fmu_build::FmiVersion::Fmi2,
                    &opts.out_dir,
                )?;
                fmu_build::write_reference(f, &opts.out_dir)?;
                Ok(Built { fmu, library })
            });
            out.insert(f.info.name, r);
        }
        out
    })
}

fn built_of(f: &Fmu) -> Result<Built, String> {
    built()
        .get(f.info.name)
        .cloned()
        .unwrap_or_else(|| Err(format!("{} is not in the registry", f.info.name)))
}

/// The .fmu of `f` (built on first use).
pub fn fmu_path(f: &Fmu) -> Result<PathBuf, String> {
    built_of(f).map(|b| b.fmu)
}

/// The shared library of `f` as cargo built it (built on first use).
pub fn library(f: &Fmu) -> Result<PathBuf, String> {
    built_of(f).map(|b| b.library)
}

/// Run `check` on the FMU called `name` (one test case of [`per_fmu!`]); fails naming the FMU
/// and why. Skipped when `$FMU_ONLY` leaves it out. `covered` are the FMUs the macro has cases
/// for: every test fails while the registry has one it does not list.
pub fn check_fmu(name: &str, covered: &[&str], check: impl FnOnce(&Fmu) -> Result<(), String>) {
    let missing: Vec<&str> = registry()
        .iter()
        .map(|f| f.info.name)
        .filter(|n| !covered.contains(n))
        .collect();
    assert!(
        missing.is_empty(),
        "per_fmu! (tests/common/mod.rs) has no test case for {}: it takes its cases from ballbot_fmus::every_fmu!",
        missing.join(", ")
    );
    let f = named(name);
    if !selected(f) {
        eprintln!("{name}: skipped (not in $FMU_ONLY)");
        return;
    }
    if let Err(e) = check(f) {
        panic!("{name}: {e}");
    }
}

/// `per_fmu!(test_name, |f| -> Result<(), String>)`: one test case per FMU of the registry,
/// `test_name::<modelIdentifier>`, so a failure names its FMU. The cases come from the list the
/// registry is built from (`ballbot_fmus::every_fmu!`); [`check_fmu`] still fails if the two
/// ever differ.
// Allowed unused: not every test binary that shares this module has per-FMU tests.
#[allow(unused_macros)]
macro_rules! per_fmu {
    ($(#[$meta:meta])* $test:ident, $check:expr $(,)?) => {
        ballbot_fmu::fmus::every_fmu!(
            $crate::common::per_fmu! [@cases $(#[$meta])* $test, $check]
        );
    };
    ([@cases $(#[$meta:meta])* $test:ident, $check:expr] $krate:tt; $($module:ident :: $fmu:ident),*) => {
        $(#[$meta])*
        mod $test {
            #[allow(unused_imports)]
            use super::*;

            const COVERED: &[&str] = &[$(stringify!($fmu)),*];

            $(
                #[test]
                #[allow(non_snake_case)]
                fn $fmu() {
                    $crate::common::check_fmu(stringify!($fmu), COVERED, $check);
                }
            )*
        }
    };
}
#[allow(unused_imports)]
pub(crate) use per_fmu;

/// The registry entry of the FMU called `name`.
pub fn named(name: &str) -> &'static Fmu {
    registry()
        .iter()
        .find(|f| f.info.name == name)
        .unwrap_or_else(|| panic!("{name} is not in the registry"))
}

/// The packaged .fmu of the FMU called `name` (built on first use).
pub fn packaged(name: &str) -> PathBuf {
    fmu_path(named(name)).unwrap_or_else(|e| panic!("building {name}: {e}"))
}

/// The loop's three packaged FMUs (built on first use).
pub fn packaged_set() -> ballbot_fmu::master::scenarios::FmuSet {
    ballbot_fmu::master::scenarios::FmuSet {
        plant: packaged("BallbotPlant"),
        speed_loops: packaged("SpeedLoops"),
        controller: packaged("BalanceController"),
    }
}

/// An empty scratch directory `<temp>/ballbot-<what>-<pid>` for one test.
pub fn scratch_dir(what: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ballbot-{what}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn oscillator() -> &'static Fmu {
    named("Oscillator")
}
