//! The numbers the documents quote from a command are what the command prints now.
//!
//! A block of README.md or docs/*.md between a line `<!-- ballbot ARGS -->` and a line
//! `<!-- end -->` is the output of `ballbot ARGS` (`target/fmu` in ARGS stands for the FMUs the
//! tests built); the README's scenario table (between `<!-- scenarios:begin -->` and
//! `<!-- scenarios:end -->`) is the `summary.md` of `ballbot demo`. Each is run with the built
//! binary and compared. `BALLBOT_UPDATE_DOCS=1 cargo test --release --test docs doc_numbers::` writes
//! the current output into the files instead (then review the diff).

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::cli::*;

/// One quoted block: the file, the command's arguments, and the lines (0-based) of its opening
/// and closing markers.
struct Block {
    file: PathBuf,
    args: Vec<String>,
    open: usize,
    close: usize,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every docs/*.md.
fn documents() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

const END: &str = "<!-- end -->";

/// The blocks of `file` that quote a `ballbot` command.
fn blocks(file: &Path) -> Vec<Block> {
    let text = std::fs::read_to_string(file).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        let line = lines[k].trim();
        if let Some(args) = line
            .strip_prefix("<!-- ballbot ")
            .and_then(|r| r.strip_suffix("-->"))
        {
            let close = (k + 1..lines.len())
                .find(|&j| lines[j].trim() == END)
                .unwrap_or_else(|| {
                    panic!("{}:{}: no {END} after this marker", file.display(), k + 1)
                });
            out.push(Block {
                file: file.to_path_buf(),
                args: args.split_whitespace().map(String::from).collect(),
                open: k,
                close,
            });
            k = close;
        }
        k += 1;
    }
    out
}

/// Replaces the lines strictly between `open` and `close` of `file` with `content`, indented as
/// the opening marker (a block inside a list item).
fn rewrite(file: &Path, open: usize, close: usize, content: &str) {
    let text = std::fs::read_to_string(file).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let indent = &lines[open][..lines[open].len() - lines[open].trim_start().len()];
    let mut out: Vec<String> = lines[..=open].iter().map(|l| l.to_string()).collect();
    out.extend(content.lines().map(|l| format!("{indent}{l}")));
    out.extend(lines[close..].iter().map(|l| l.to_string()));
    let mut joined = out.join("\n");
    joined.push('\n');
    std::fs::write(file, joined).unwrap();
}

/// `text` with every line trimmed and no blank lines at its ends: what a block is compared by.
fn normalized(text: &str) -> String {
    text.trim()
        .lines()
        .map(str::trim)
        .collect::<Vec<_>>()
        .join("\n")
}

fn updating() -> bool {
    std::env::var_os("BALLBOT_UPDATE_DOCS").is_some_and(|v| v == "1")
}

/// The lines between two markers.
fn quoted(file: &Path, open: usize, close: usize) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    lines[open + 1..close].join("\n")
}

/// Compares (or, when updating, writes) one block; returns a mismatch to report.
fn check(file: &Path, open: usize, close: usize, what: &str, now: &str) -> Option<String> {
    let was = quoted(file, open, close);
    if normalized(&was) == normalized(now) {
        return None;
    }
    if updating() {
        rewrite(file, open, close, now.trim());
        return None;
    }
    Some(format!(
        "{}:{}: the block of `{what}` differs from its output.\n--- quoted\n{}\n--- now\n{}\n\
         (BALLBOT_UPDATE_DOCS=1 cargo test --release --test docs doc_numbers:: writes it)",
        file.display(),
        open + 1,
        was.trim(),
        now.trim()
    ))
}

#[test]
fn quoted_command_output_is_current() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let mut found = Vec::new();
    // Bottom-up within a file, so that rewriting a block keeps the line numbers of those above.
    for file in documents() {
        let mut bs = blocks(&file);
        bs.reverse();
        found.extend(bs);
    }
    let per_file = |name: &str| found.iter().filter(|b| b.file.ends_with(name)).count();
    assert!(per_file("README.md") >= 1, "README.md quotes no command");
    assert!(
        per_file("IDENTIFICATION.md") >= 6,
        "docs/IDENTIFICATION.md quotes {} commands",
        per_file("IDENTIFICATION.md")
    );
    let mut wrong = Vec::new();
    for b in &found {
        let mut args: Vec<String> = b
            .args
            .iter()
            .map(|a| {
                if a == "target/fmu" {
                    fmus.display().to_string()
                } else {
                    a.clone()
                }
            })
            .collect();
        if args.first().is_some_and(|a| a == "identify") && !args.contains(&"--quiet".into()) {
            args.push("--quiet".into());
        }
        let argv: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = succeeded(&work, &argv, Duration::from_secs(300));
        let what = format!("ballbot {}", b.args.join(" "));
        wrong.extend(check(&b.file, b.open, b.close, &what, &out));
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}

#[test]
fn the_readme_scenario_table_is_the_demo_summary() {
    let work = Work::new();
    let fmus = work.fmu_dir(None);
    let out = work.path("out");
    succeeded(
        &work,
        &[
            "demo",
            "--fmu-dir",
            fmus.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        Duration::from_secs(300),
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let readme = root().join("README.md");
    let text = std::fs::read_to_string(&readme).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let at = |m: &str| {
        lines
            .iter()
            .position(|l| l.trim() == m)
            .unwrap_or_else(|| panic!("README.md has no {m}"))
    };
    let (open, close) = (at("<!-- scenarios:begin -->"), at("<!-- scenarios:end -->"));
    if let Some(e) = check(&readme, open, close, "ballbot demo (summary.md)", &summary) {
        panic!("{e}");
    }
}
