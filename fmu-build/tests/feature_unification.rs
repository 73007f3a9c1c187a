//! The FMUs' dependency closure is compiled once: every third-party crate of it gets the same
//! features in `cargo run -p fmu-build`, in fmu-build's build of the FMU libraries and in
//! `cargo build --bin ballbot` (cargo compiles a crate once per set of features). When a
//! dependency update breaks this, the message names the crate and the features to add to
//! `crates/workspace-hack/Cargo.toml` (BENCHMARKS.md, "Build time"). fmu-build's own
//! dependencies are held to the same, so that the demo's two builds share them too.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// Per third-party crate (`name vX.Y.Z`) of `cargo tree -e <edges>` of `packages`, the feature
/// lists it is built with (with build and proc-macro edges, two when the build scripts' and
/// proc-macros' side differs from the libraries' side).
fn features(packages: &[&str], edges: &str) -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut cmd = Command::new(&cargo);
    cmd.args(["tree", "-e", edges, "--prefix", "none"])
        .args(["--format", "{p}|{f}"])
        .current_dir(&root);
    for p in packages {
        cmd.args(["-p", p]);
    }
    let out = cmd.output().expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree -p {packages:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut map: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Some((package, feats)) = line.split_once('|') else {
            continue;
        };
        // Workspace members carry their path; they are compiled per build anyway.
        if package.contains("(/") || package.contains("(\\") {
            continue;
        }
        let name = package
            .replace(" (proc-macro)", "")
            .replace(" (*)", "")
            .trim()
            .to_string();
        let feats = feats.replace(" (*)", "").trim().to_string();
        map.entry(name).or_default().insert(feats);
    }
    map
}

#[test]
fn the_fmu_closure_has_the_command_lines_features_in_every_build() {
    let packages: Vec<&str> = fmu_build::fmus::all().iter().map(|f| f.package).collect();
    // Both sides (the libraries' and the build scripts' and proc-macros'), where a crate may
    // appear twice, and the libraries' side alone, where each crate appears once.
    for edges in ["normal,build", "normal,no-proc-macro"] {
        check(&packages, edges);
    }
}

fn check(packages: &[&str], edges: &str) {
    let fmus = features(packages, edges);
    let cli = features(&["ballbot-fmu"], edges);
    let fmu_build = features(&["fmu-build"], edges);
    // A misread tree would pass everything below.
    for krate in ["nalgebra", "serde", "num-traits"] {
        assert!(
            fmus.keys().any(|k| k.starts_with(&format!("{krate} v"))),
            "{krate} is not in the FMUs' closure: {:?}",
            fmus.keys()
        );
    }
    let mut differ = Vec::new();
    for (who, closure) in [("the FMU libraries", &fmus), ("fmu-build", &fmu_build)] {
        for (krate, ours) in closure {
            let Some(theirs) = cli.get(krate) else {
                continue;
            };
            if !ours.is_subset(theirs) {
                differ.push(format!(
                    "{krate}: {ours:?} in {who}, {theirs:?} in the command line"
                ));
            }
        }
    }
    assert!(
        differ.is_empty(),
        "crates would be compiled twice (cargo tree -e {edges}); give them the command line's \
         features in crates/workspace-hack/Cargo.toml (the FMUs' closure) or \
         fmu-build/Cargo.toml (its own):\n{}",
        differ.join("\n")
    );
}
