//! Bundles the page's JavaScript (`web/src`, with three.js from `web/node_modules`) into one
//! minified script with esbuild, and tells the crate where it and three.js's license text are
//! (`include_str!` of `BALLBOT_VIEW_JS` and `BALLBOT_VIEW_THREE_LICENSE`). `web/node_modules` comes
//! from `npm ci` (`.ci/setup` runs it); without it the build stops with one line saying so.

use std::path::{Path, PathBuf};
use std::process::{exit, Command};

const INSTALL: &str =
    "run `npm ci --ignore-scripts --prefix crates/ballbot-view/web` (or `bash .ci/setup`)";

fn fail(msg: &str) -> ! {
    eprintln!("ballbot-view: {msg}");
    exit(1)
}

/// The `"version"` that follows `key` in a package.json or package-lock.json (enough for the
/// files npm writes; no JSON parser is needed for one string).
fn version_after(text: &str, key: &str) -> Option<String> {
    let rest = &text[text.find(key)? + key.len()..];
    let rest = &rest[rest.find("\"version\"")? + "\"version\"".len()..];
    let rest = &rest[rest.find('"')? + 1..];
    Some(rest[..rest.find('"')?].to_string())
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| fail(&format!("cannot read {}: {e}; {INSTALL}", path.display())))
}

fn main() {
    let dir = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("set by cargo"));
    let web = dir.join("web");
    for p in [
        "web/src",
        "web/package-lock.json",
        "web/node_modules/three/package.json",
    ] {
        println!("cargo:rerun-if-changed={p}");
    }
    let modules = web.join("node_modules");
    let three = modules.join("three");
    let esbuild = modules.join(".bin").join("esbuild");
    if !three.join("package.json").is_file() || !esbuild.is_file() {
        fail(&format!(
            "{} has no three.js or esbuild: {INSTALL}",
            modules.display()
        ));
    }
    // An install left from an earlier lock file would put another three.js into the page.
    let pinned = version_after(
        &read(&web.join("package-lock.json")),
        "\"node_modules/three\"",
    );
    let installed = version_after(&read(&three.join("package.json")), "{");
    if pinned.is_none() || pinned != installed {
        fail(&format!(
            "web/node_modules has three {}, web/package-lock.json pins {}: {INSTALL}",
            installed.as_deref().unwrap_or("?"),
            pinned.as_deref().unwrap_or("?")
        ));
    }
    let bundle = out.join("viewer.js");
    let status = Command::new(&esbuild)
        .current_dir(&web)
        .args([
            "src/main.js",
            "--bundle",
            "--minify",
            "--format=iife",
            "--target=es2020",
            "--legal-comments=none",
            "--log-level=warning",
        ])
        .arg(format!("--outfile={}", bundle.display()))
        .status()
        .unwrap_or_else(|e| fail(&format!("cannot run {}: {e}; {INSTALL}", esbuild.display())));
    if !status.success() {
        fail(&format!("esbuild failed on web/src ({status})"));
    }
    // The script goes inline into a <script> element, which the first "</script" would end.
    if read(&bundle).to_ascii_lowercase().contains("</script") {
        fail("the bundled script contains \"</script\" and cannot be inlined");
    }
    println!("cargo:rustc-env=BALLBOT_VIEW_JS={}", bundle.display());
    println!(
        "cargo:rustc-env=BALLBOT_VIEW_THREE_LICENSE={}",
        three.join("LICENSE").display()
    );
    println!(
        "cargo:rustc-env=BALLBOT_VIEW_THREE_VERSION={}",
        installed.unwrap_or_default()
    );
}
