//! Where the command line finds the loop's three FMUs, and what it says when one is missing: how
//! to build them and how to point at another directory.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ballbot_master::scenarios::FmuSet;

/// The FMUs a package installed with this program carries (the Python wheel's), if any.
static INSTALLED: OnceLock<PathBuf> = OnceLock::new();

/// Makes `dir` the default FMU directory after `$FMU_DIR`: the Python package sets its own.
pub fn set_installed(dir: PathBuf) {
    let _ = INSTALLED.set(dir);
}

/// Where the FMUs are when no option names them: `$FMU_DIR`, else those of the installed
/// package (the Python wheel's), else where fmu-build puts them: `$CARGO_TARGET_DIR/fmu`, else
/// `target/fmu`.
pub fn default_dir() -> PathBuf {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("FMU_DIR")
        .or_else(|| INSTALLED.get().cloned())
        .unwrap_or_else(|| {
            var("CARGO_TARGET_DIR")
                .unwrap_or_else(|| PathBuf::from("target"))
                .join("fmu")
        })
}

/// Errors unless every FMU of `set` is a file. `option` is how the user names the directory
/// (`--fmu-dir`, `--through-fmus`); `controller` the `--controller` FMU, if one replaced
/// BalanceController.
pub fn require(set: &FmuSet, option: &str, controller: Option<&Path>) -> Result<(), String> {
    if let Some(c) = controller.filter(|c| !c.is_file()) {
        return Err(format!("--controller {}: no such file", c.display()));
    }
    for f in [&set.plant, &set.speed_loops, &set.controller] {
        if !f.is_file() {
            return Err(format!(
                "{} not found: build the FMUs with `cargo run --release -p fmu-build` (they go to \
                 $CARGO_TARGET_DIR/fmu, else target/fmu), or give the directory that holds them \
                 with {option} DIR",
                f.display()
            ));
        }
    }
    Ok(())
}
