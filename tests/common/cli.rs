//! Running the built `ballbot` binary in a scratch directory with a private `TMPDIR`, and the
//! archive edits the command-line tests make (FMUs and SSP files rewritten entry by entry).
#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use super::packaged as fmu;

/// A scratch directory for one test, with an empty `tmp/` to serve as the binary's TMPDIR.
pub struct Work {
    pub dir: tempfile::TempDir,
}

impl Work {
    pub fn new() -> Work {
        let dir = tempfile::Builder::new()
            .prefix("ballbot-cli-hardening")
            .tempdir()
            .unwrap();
        std::fs::create_dir(dir.path().join("tmp")).unwrap();
        Work { dir }
    }

    pub fn path(&self, rel: &str) -> PathBuf {
        self.dir.path().join(rel)
    }

    pub fn tmp(&self) -> PathBuf {
        self.path("tmp")
    }

    /// What the binary left in its TMPDIR.
    pub fn leftovers(&self) -> Vec<String> {
        std::fs::read_dir(self.tmp())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect()
    }

    /// A directory with the three FMUs of the loop, `replace` standing in for one of them.
    pub fn fmu_dir(&self, replace: Option<(&str, &Path)>) -> PathBuf {
        let d = self.path("fmus");
        std::fs::create_dir_all(&d).unwrap();
        for name in ["BallbotPlant", "SpeedLoops", "BalanceController"] {
            let src = match replace {
                Some((n, p)) if n == name => p.to_path_buf(),
                _ => fmu(name),
            };
            std::fs::copy(&src, d.join(format!("{name}.fmu"))).unwrap();
        }
        d
    }

    pub fn spawn(&self, args: &[&str]) -> Child {
        Command::new(env!("CARGO_BIN_EXE_ballbot"))
            .args(args)
            .current_dir(self.dir.path())
            .env("TMPDIR", self.tmp())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    }

    /// Runs the binary; a run still going after `limit` is killed and fails the test.
    pub fn run(&self, args: &[&str], limit: Duration) -> Output {
        let mut child = self.spawn(args);
        let t0 = Instant::now();
        while child.try_wait().unwrap().is_none() {
            if t0.elapsed() > limit {
                let _ = child.kill();
                let out = child.wait_with_output().unwrap();
                panic!(
                    "ballbot {args:?} still running after {limit:?} (killed); stderr: {}",
                    String::from_utf8_lossy(&out.stderr)
                );
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        child.wait_with_output().unwrap()
    }

    /// Runs the binary, expects a refusal (status 1, one line on stderr containing every string
    /// of `expect`) within `limit`, and nothing left in TMPDIR; returns the message.
    pub fn refused(&self, args: &[&str], expect: &[&str], limit: Duration) -> String {
        let out = self.run(args, limit);
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(1), "ballbot {args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "one line expected: {err}"
        );
        for e in expect {
            assert!(err.contains(e), "{e:?} not in: {err}");
        }
        assert!(
            self.leftovers().is_empty(),
            "left in TMPDIR: {:?}",
            self.leftovers()
        );
        err
    }
}

pub const QUICK: Duration = Duration::from_secs(20);

/// Copies the zip `src` to `dst`: each entry through `edit` (`None` drops it), then `extra`.
pub fn rewrite_zip(
    src: &Path,
    dst: &Path,
    edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>,
    extra: &[(&str, Vec<u8>)],
) {
    let mut zin = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        if e.is_dir() {
            continue;
        }
        let name = e.name().unwrap().into_owned();
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        if let Some(b) = edit(&name, bytes) {
            zout.start_file(name.as_str(), opts).unwrap();
            zout.write_all(&b).unwrap();
        }
    }
    for (name, bytes) in extra {
        zout.start_file(*name, opts).unwrap();
        zout.write_all(bytes).unwrap();
    }
    zout.finish().unwrap();
}

/// Adds an entry of `n` zero bytes to the zip `path`.
pub fn append_zeros(path: &Path, name: &str, n: usize) {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(path)
        .unwrap();
    let mut z = zip::ZipWriter::new_append(file).unwrap();
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(false);
    z.start_file(name, opts).unwrap();
    let chunk = vec![0u8; 1 << 20];
    let mut left = n;
    while left > 0 {
        let k = left.min(chunk.len());
        z.write_all(&chunk[..k]).unwrap();
        left -= k;
    }
    z.finish().unwrap();
}

/// `src` with every `from` in its modelDescription.xml replaced by `to`.
pub fn edit_description(src: &Path, dst: &Path, from: &str, to: &str) {
    rewrite_zip(
        src,
        dst,
        |name, bytes| {
            if name != "modelDescription.xml" {
                return Some(bytes);
            }
            let xml = String::from_utf8(bytes).unwrap();
            assert!(xml.contains(from), "{from} not in the model description");
            Some(xml.replace(from, to).into_bytes())
        },
        &[],
    );
}

/// Compiles C source to a shared library with the system C compiler.
pub fn shared_library(work: &Work, name: &str, source: &str) -> PathBuf {
    let c = work.path(&format!("{name}.c"));
    std::fs::write(&c, source).unwrap();
    let so = work.path(&format!("{name}.so"));
    let out = Command::new("cc")
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&c)
        .output()
        .expect("a C compiler `cc` on PATH");
    assert!(
        out.status.success(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    so
}

/// `ballbot export-ssp balance` into `work`.
pub fn exported_ssp(work: &Work, fmus: &Path) -> PathBuf {
    let ssp = work.path("loop.ssp");
    let out = work.run(
        &[
            "export-ssp",
            "balance",
            ssp.to_str().unwrap(),
            "--fmu-dir",
            fmus.to_str().unwrap(),
        ],
        QUICK,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    ssp
}

/// `ssp` with its resources/SpeedLoops.fmu replaced by `fmu`.
pub fn ssp_with_speed_loops(ssp: &Path, fmu: &Path, dst: &Path) {
    let bytes = std::fs::read(fmu).unwrap();
    rewrite_zip(
        ssp,
        dst,
        |name, b| {
            Some(if name == "resources/SpeedLoops.fmu" {
                bytes.clone()
            } else {
                b
            })
        },
        &[],
    );
}

/// The text of the SystemStructure.ssd in the .ssp `ssp`.
pub fn ssd_of(ssp: &Path) -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(ssp).unwrap()).unwrap();
    let mut s = String::new();
    z.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut s)
        .unwrap();
    s
}

/// `src` with the first `from` in its SystemStructure.ssd replaced by `to`.
pub fn edit_ssd(src: &Path, dst: &Path, from: &str, to: &str) {
    rewrite_zip(
        src,
        dst,
        |name, bytes| {
            if name != "SystemStructure.ssd" {
                return Some(bytes);
            }
            let xml = String::from_utf8(bytes).unwrap();
            assert!(xml.contains(from), "{from} not in the .ssd");
            Some(xml.replacen(from, to, 1).into_bytes())
        },
        &[],
    );
}

/// Runs the binary and expects success; returns its stdout.
pub fn succeeded(work: &Work, args: &[&str], limit: Duration) -> String {
    let out = work.run(args, limit);
    assert!(
        out.status.success(),
        "ballbot {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
