//! `resources/start_values.ssv` that is not a regular file is refused at instantiation, at once
//! and with a message naming the file, in both FMI versions: a FIFO nobody writes to (which would
//! block the open), a link to /dev/zero (which never ends) and a directory. A link to a regular
//! file is read as the file. The file sits in the resources folder of the unpacked archive, as an
//! importer unpacks it (docs/FMI.md, "Start values in the resources").
//!
//! The process limits its address space (`limit_memory`) once the FMUs are built, so that an FMU
//! that reads a never-ending file fails this test instead of exhausting the machine's memory.

use crate::common;
use crate::common::fmi3 as common3;

use common::per_fmu;
use common::raw::{instantiate, Api, LogSink2};
use common3::{token, Api3, Raw3};
use fmu_build::registry::Fmu;
use fmu_export::tooling::fmi2::ffi::*;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// At most this much address space once the libraries are loaded: far more than an FMU needs,
/// far less than a read of /dev/zero to the end.
const ADDRESS_SPACE: u64 = 2 << 30;

fn limit_memory() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let lim = libc::rlimit {
            rlim_cur: ADDRESS_SPACE,
            rlim_max: libc::RLIM_INFINITY,
        };
        // SAFETY: setrlimit with a valid struct; it only lowers this process's soft limit.
        let rc = unsafe { libc::setrlimit(libc::RLIMIT_AS, &lim) };
        assert_eq!(rc, 0, "setrlimit failed");
    });
}

/// The FMU archive unpacked into a fresh directory, with an empty `resources/`.
fn unpack(archive: &Path) -> Result<tempfile::TempDir, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let file = std::fs::File::open(archive).map_err(|e| format!("{}: {e}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| e.to_string())?;
        let Some(rel) = entry.enclosed_name() else {
            return Err(format!("{}: bad entry name", archive.display()));
        };
        let to = dir.path().join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&to).map_err(|e| e.to_string())?;
            continue;
        }
        if let Some(p) = to.parent() {
            std::fs::create_dir_all(p).map_err(|e| e.to_string())?;
        }
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
        std::fs::write(&to, bytes).map_err(|e| e.to_string())?;
    }
    std::fs::create_dir_all(dir.path().join("resources")).map_err(|e| e.to_string())?;
    Ok(dir)
}

const EMPTY_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="start">
<ssv:Parameters></ssv:Parameters></ssv:ParameterSet>"#;

/// What `resources/start_values.ssv` is made to be.
#[derive(Clone, Copy, Debug)]
enum Special {
    Fifo,
    LinkToDevZero,
    Directory,
    LinkToRegularFile,
}

fn make(resources: &Path, what: Special) -> PathBuf {
    let path = resources.join("start_values.ssv");
    match what {
        Special::Fifo => {
            let c = std::ffi::CString::new(path.to_string_lossy().into_owned()).unwrap();
            // SAFETY: a NUL-terminated path; mkfifo has no other preconditions.
            assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo");
        }
        Special::LinkToDevZero => std::os::unix::fs::symlink("/dev/zero", &path).unwrap(),
        Special::Directory => std::fs::create_dir(&path).unwrap(),
        Special::LinkToRegularFile => {
            let real = resources.join("real.ssv");
            std::fs::write(&real, EMPTY_SSV).unwrap();
            std::os::unix::fs::symlink(&real, &path).unwrap();
        }
    }
    path
}

/// Runs `body` on its own thread; an error if it does not return within 10 s.
fn bounded<T: Send + 'static>(
    what: &str,
    body: impl FnOnce() -> T + Send + 'static,
) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(body());
    });
    rx.recv_timeout(Duration::from_secs(10))
        .map_err(|_| format!("{what}: instantiation did not return within 10 s"))
}

/// What instantiation in one version did: the version, whether it gave an instance, and the
/// messages it logged.
type Answer = (&'static str, bool, Vec<String>);

/// Instantiation in each version, with `resources/start_values.ssv` made `what`.
fn instantiate_both(f: &Fmu, what: Special) -> Result<Vec<Answer>, String> {
    let f: &'static Fmu = common::named(f.info.name);
    let mut out = Vec::new();
    // FMI 2.0: the library of the unpacked archive, the resources as a file URI.
    let dir2 = unpack(&common::fmu_path(f)?)?;
    make(&dir2.path().join("resources"), what);
    let so = dir2
        .path()
        .join(format!("binaries/linux64/{}.so", f.info.name));
    let api2: &'static Api = Box::leak(Box::new(Api::load(&so)?));
    // FMI 3.0: its archive's library, the resources as a path.
    let dir3 = unpack(&common3::fmu3_path(f)?)?;
    make(&dir3.path().join("resources"), what);
    let api3: &'static Api3 = Box::leak(Box::new(Api3::load(f)?));
    limit_memory();
    let uri = format!("file://{}/resources/", dir2.path().display());
    let guid = fmu_export::tooling::fmi2::xml::guid(f.info)?;
    let cs = f.info.co_simulation;
    let ty = if cs {
        fmi2CoSimulation
    } else {
        fmi2ModelExchange
    };
    let (made, log) = bounded(&format!("FMI 2.0 with {what:?}"), move || {
        let sink = LogSink2::default();
        let c = instantiate(api2, "sv", ty, &guid, Some(&uri), &sink);
        if !c.is_null() {
            // SAFETY: the instance just made, freed once.
            unsafe { (api2.fmi2FreeInstance)(c) };
        }
        let log: Vec<String> = sink.take().into_iter().map(|l| l.message).collect();
        (!c.is_null(), log)
    })?;
    out.push(("FMI 2.0", made, log));
    let res = dir3.path().join("resources");
    let tok = token(f);
    let (made, log) = bounded(&format!("FMI 3.0 with {what:?}"), move || {
        let r = Raw3::instantiate(api3, f, cs, &tok, Some(&res), false);
        let made = !r.inst.is_null();
        let log: Vec<String> = r.log().into_iter().map(|l| l.message).collect();
        (made, log)
    })?;
    out.push(("FMI 3.0", made, log));
    // The directories stay until both versions have answered (a hung thread keeps its own).
    drop((dir2, dir3));
    Ok(out)
}

per_fmu!(special_files_are_refused_at_once, |f| {
    // The link to /dev/zero last: an FMU that reads it to the end stops the test process.
    let mut failures = Vec::new();
    for what in [Special::Fifo, Special::Directory, Special::LinkToDevZero] {
        let answers = match instantiate_both(f, what) {
            Ok(a) => a,
            Err(e) => {
                failures.push(e);
                continue;
            }
        };
        for (version, made, log) in answers {
            if made {
                failures.push(format!("{version} with {what:?}: instantiated"));
            } else if !log
                .iter()
                .any(|m| m.contains("start_values.ssv") && m.contains("not a regular file"))
            {
                failures.push(format!(
                    "{version} with {what:?}: no message saying the file is not a regular file: {log:?}"
                ));
            }
        }
    }
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
});

per_fmu!(a_link_to_a_regular_file_is_read, |f| {
    for (version, made, log) in instantiate_both(f, Special::LinkToRegularFile)? {
        if !made {
            return Err(format!(
                "{version}: refused a link to a regular file: {log:?}"
            ));
        }
    }
    Ok(())
});
