//! docs/ARCHITECTURE.md names every module of the workspace: each source file (`name.rs`, apart
//! from the `lib.rs`, `main.rs` and `mod.rs` every crate has) and each module folder (`name/`)
//! under the crates' `src/` directories, the root package's `src/`, fmu-build's and the fuzzer's.
//! A new file that the map leaves out fails here, naming it.

use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `src/` directory of the workspace's Rust code.
fn source_dirs() -> Vec<PathBuf> {
    let root = root();
    let mut dirs: Vec<PathBuf> = fs::read_dir(root.join("crates"))
        .expect("crates/")
        .map(|e| e.expect("crates/ entry").path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    dirs.extend(["src", "fmu-build/src", "fuzz/src"].map(|d| root.join(d)));
    dirs.sort();
    dirs
}

/// The files and folders under `dir` the map must name, as paths relative to the workspace.
fn modules(dir: &Path, out: &mut Vec<(String, PathBuf)>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            // src/bin holds the binaries' thin mains, named by the crate's table.
            if name != "bin" {
                out.push((format!("{name}/"), path.clone()));
            }
            modules(&path, out);
        } else if name.ends_with(".rs") && !["lib.rs", "main.rs", "mod.rs"].contains(&name.as_str())
        {
            out.push((name, path));
        }
    }
}

#[test]
fn architecture_names_every_module() {
    let doc =
        fs::read_to_string(root().join("docs/ARCHITECTURE.md")).expect("docs/ARCHITECTURE.md");
    let mut all = Vec::new();
    for dir in source_dirs() {
        modules(&dir, &mut all);
    }
    // The walk itself must have found the tree (a wrong root would pass vacuously).
    assert!(all.len() > 150, "only {} modules found", all.len());
    let missing: Vec<String> = all
        .iter()
        .filter(|(name, _)| !doc.contains(name.as_str()))
        .map(|(_, path)| {
            path.strip_prefix(root())
                .unwrap_or(path)
                .display()
                .to_string()
        })
        .collect();
    assert!(
        missing.is_empty(),
        "docs/ARCHITECTURE.md does not name {} module(s): {}",
        missing.len(),
        missing.join(", ")
    );
}
