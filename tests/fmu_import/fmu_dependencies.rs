//! The FMU libraries link only what they run: none of the crates of the command line, the
//! identification, the importer or the tests is in the normal-dependency closure of an FMU
//! package (docs/FMI.md, "fmu-build").

use crate::common;

use common::per_fmu;
use std::collections::BTreeSet;
use std::process::Command;

/// Crates an FMU must not link: plotting, fitting, CSV/zip I/O, progress bars, random numbers,
/// FMI import and test helpers.
const FORBIDDEN: [&str; 12] = [
    "clap",
    "plotters",
    "levenberg-marquardt",
    "csv",
    "zip",
    "indicatif",
    "rand",
    "rand_chacha",
    "rand_distr",
    "fmi",
    "libloading",
    "tempfile",
];

/// The crate names of `cargo tree -e normal -p <package> --prefix none`: lines
/// `name vX.Y.Z [(path)] [(*)]`.
fn closure(package: &str) -> Result<BTreeSet<String>, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(&cargo)
        .args(["tree", "-e", "normal", "-p", package, "--prefix", "none"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "cargo tree -p {package} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let names: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect();
    if !names.contains(package) {
        return Err(format!(
            "cargo tree -p {package} did not list {package} itself"
        ));
    }
    Ok(names)
}

per_fmu!(links_none_of_the_tool_crates, |f| {
    let names = closure(f.package)?;
    // An empty or misread list would pass the check below: every FMU is built on the export
    // layer, so it must be there.
    if !names.contains("fmu-export") {
        return Err(format!("fmu-export is not in the closure {names:?}"));
    }
    // The package itself is not a dependency.
    println!("{}: {} crates in its closure", f.package, names.len() - 1);
    let found: Vec<&str> = FORBIDDEN
        .iter()
        .copied()
        .filter(|c| names.contains(*c))
        .collect();
    if !found.is_empty() {
        return Err(format!(
            "depends on {} (not allowed in an FMU)",
            found.join(", ")
        ));
    }
    Ok(())
});

#[test]
fn the_check_sees_the_tool_crates_where_they_are() {
    // The `ballbot` command links the command line and identification crates: the same reading
    // of `cargo tree` must find them there, or the check above could never fail.
    let names = closure("ballbot-fmu").unwrap_or_else(|e| panic!("{e}"));
    for c in ["clap", "levenberg-marquardt", "zip", "fmi"] {
        assert!(names.contains(c), "{c} not found in {names:?}");
    }
}
