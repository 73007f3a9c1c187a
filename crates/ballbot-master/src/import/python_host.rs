//! FMU libraries that need the host's libpython (PythonFMU's, which leave the CPython API
//! undefined so that one binary serves every Python 3): in a Python process the symbols are
//! there; in the `ballbot` binary the shared libpython of the `python3` on PATH (or of
//! `$BALLBOT_LIBPYTHON`) is loaded with global symbols first (docs/INTEROP.md, "A PythonFMU
//! controller").

use std::path::Path;

/// The variable that names the shared libpython to load, instead of asking `python3`.
pub const LIBPYTHON_VAR: &str = "BALLBOT_LIBPYTHON";

/// Whether a loader error says that a library needs CPython's symbols.
fn needs_python(error: &str) -> bool {
    error
        .split("undefined symbol: ")
        .nth(1)
        .is_some_and(|sym| sym.starts_with("Py") || sym.starts_with("_Py"))
}

/// Makes the CPython symbols of a shared libpython available to the libraries loaded after this
/// call, once per process; the error says which libpython was tried and how to give another.
#[cfg(target_os = "linux")]
fn load_libpython() -> Result<(), String> {
    use std::sync::OnceLock;
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let path = libpython_path()?;
            // SAFETY: loading libpython runs its initializers, which only set up its own static
            // data (the interpreter is started later, by the FMU that needs it). The handle is
            // kept for the life of the process, so the symbols stay valid.
            let lib = unsafe {
                libloading::os::unix::Library::open(
                    Some(&path),
                    libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
                )
            }
            .map_err(|e| {
                format!(
                    "cannot load {}: {e}; set {LIBPYTHON_VAR} to a shared libpython3 library",
                    path.display()
                )
            })?;
            std::mem::forget(lib);
            Ok(())
        })
        .clone()
}

/// `$BALLBOT_LIBPYTHON`, else the shared library of the `python3` on PATH.
#[cfg(target_os = "linux")]
fn libpython_path() -> Result<std::path::PathBuf, String> {
    if let Some(p) = std::env::var_os(LIBPYTHON_VAR).filter(|p| !p.is_empty()) {
        return Ok(std::path::PathBuf::from(p));
    }
    let script = "import os, sysconfig as s\n\
                  v = s.get_config_var\n\
                  print(v('Py_ENABLE_SHARED') or 0)\n\
                  print(os.path.join(v('LIBDIR') or '', v('INSTSONAME') or v('LDLIBRARY') or ''))\n";
    let fix = format!(
        "set {LIBPYTHON_VAR}=/path/to/libpython3.X.so.1.0 (a Python built with --enable-shared)"
    );
    let out = std::process::Command::new("python3")
        .args(["-c", script])
        .output()
        .map_err(|e| format!("cannot run python3 to find libpython ({e}): {fix}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    let (shared, lib) = (lines.next().unwrap_or("0"), lines.next().unwrap_or(""));
    if !out.status.success() || shared.trim() != "1" {
        return Err(format!(
            "the python3 on PATH has no shared libpython: {fix}"
        ));
    }
    let lib = std::path::PathBuf::from(lib.trim());
    if !lib.is_file() {
        return Err(format!(
            "the python3 on PATH names {} as its libpython, which does not exist: {fix}",
            lib.display()
        ));
    }
    Ok(lib)
}

/// Before the master opens `library` (inside the FMU `fmu`): if it needs CPython's symbols and
/// the process has none, loads libpython with global symbols. Other load errors are left to the
/// load that follows, which reports them as before. The handle returned keeps the library
/// loaded until the caller's own load of it (no second run of its initializers).
#[cfg(target_os = "linux")]
pub fn prepare(
    fmu: &Path,
    library: &Path,
) -> Result<Option<libloading::os::unix::Library>, String> {
    // SAFETY: as the master's own load of the same file right after (symbols.rs, check_library): the
    // library comes from inside the FMU the user asked to run. Binding every symbol now (RTLD_NOW)
    // finds an undefined CPython symbol here rather than at the first call; a failed open leaves
    // nothing loaded.
    let probe = unsafe {
        libloading::os::unix::Library::open(
            Some(library),
            libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_LOCAL,
        )
    };
    match probe {
        Ok(lib) => Ok(Some(lib)),
        Err(e) if needs_python(&e.to_string()) => load_libpython().map(|()| None).map_err(|why| {
            format!(
                "{}: its library needs libpython (a PythonFMU FMU) and {why}",
                fmu.display()
            )
        }),
        Err(_) => Ok(None),
    }
}

/// Elsewhere the loader resolves a PythonFMU library's symbols in its own way; nothing to do.
#[cfg(not(target_os = "linux"))]
pub fn prepare(_fmu: &Path, _library: &Path) -> Result<Option<()>, String> {
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::needs_python;

    #[test]
    fn only_cpython_symbols_count() {
        assert!(needs_python(
            "/tmp/x/binaries/linux64/BallbotLqr.so: undefined symbol: _Py_NoneStruct"
        ));
        assert!(needs_python("a.so: undefined symbol: PyGILState_Ensure"));
        assert!(!needs_python("a.so: undefined symbol: cblas_dgemm"));
        assert!(!needs_python("a.so: cannot open shared object file"));
    }
}
