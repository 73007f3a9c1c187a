//! Checks on a command's outputs before its work: an output must not overwrite a file the user
//! passed in (a parameter file, a record, an FMU; `-o` pointing at an input by mistake must not
//! destroy it), and must be writable, so that a long run or fit is not lost at its end on a path
//! it cannot write ("cannot write <path>: <reason>").

use std::fmt::Display;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::MasterError;

/// The file's canonical path if it exists (symlinks and `..` resolved), else `None`.
fn existing(p: &Path) -> Option<PathBuf> {
    std::fs::canonicalize(p).ok()
}

/// Errors if writing `output` (`what` names the option) would overwrite one of `inputs`.
pub fn refuse_overwrite(what: &str, output: &Path, inputs: &[&Path]) -> Result<(), MasterError> {
    let Some(out) = existing(output) else {
        return Ok(());
    };
    match inputs.iter().find(|i| existing(i).as_ref() == Some(&out)) {
        Some(i) => Err(MasterError::Output(format!(
            "{what} {} is the input {}; refusing to overwrite it",
            output.display(),
            i.display()
        ))),
        None => Ok(()),
    }
}

/// Errors if the directory of `output` does not exist (checked before a long computation, so
/// that its result is not lost at the end).
pub fn parent_exists(what: &str, output: &Path) -> Result<(), MasterError> {
    match output.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) if !d.exists() => Err(MasterError::Output(format!(
            "{what} {}: directory {} does not exist",
            output.display(),
            d.display()
        ))),
        _ => Ok(()),
    }
}

/// Nothing at that path: not there, or a path through a regular file (which the walk up to the
/// nearest existing ancestor then names).
fn missing(e: &std::io::Error) -> bool {
    matches!(e.kind(), ErrorKind::NotFound | ErrorKind::NotADirectory)
}

fn cannot(path: &Path, why: impl Display) -> MasterError {
    MasterError::Output(format!("cannot write {}: {why}", path.display()))
}

/// The directory `dir` (`""` is the current one) or, where it does not exist yet (the command
/// creates it), its nearest existing ancestor: it must be a directory in which a file can be
/// created, which a file created and removed again shows (permission bits alone would not: root,
/// read-only mounts, ACLs).
fn can_create_in(dir: &Path) -> Result<(), String> {
    let mut d = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    loop {
        match std::fs::metadata(d) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => return Err(format!("{} is not a directory", d.display())),
            Err(e) if missing(&e) => match d.parent() {
                Some(p) if !p.as_os_str().is_empty() => d = p,
                _ => d = Path::new("."),
            },
            Err(e) => return Err(format!("{}: {e}", d.display())),
        }
    }
    static PROBES: AtomicU64 = AtomicU64::new(0);
    let probe = d.join(format!(
        ".ballbot-write-check.{}.{}",
        std::process::id(),
        PROBES.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| format!("{}: {e}", d.display()))?;
    std::fs::remove_file(&probe).map_err(|e| format!("{}: {e}", probe.display()))
}

/// Errors ("cannot write <output>: <reason>") unless a file can be written at `output`: it is not
/// a directory, an existing file there can be opened for writing (without changing it), and its
/// directory (or the nearest existing ancestor, for a directory the command creates) lets a file
/// be created.
pub fn check_writable(output: &Path) -> Result<(), MasterError> {
    match std::fs::metadata(output) {
        Ok(m) if m.is_dir() => return Err(cannot(output, "it is a directory")),
        Ok(_) => {
            std::fs::OpenOptions::new()
                .append(true)
                .open(output)
                .map_err(|e| cannot(output, e))?;
        }
        Err(e) if missing(&e) => {}
        Err(e) => return Err(cannot(output, e)),
    }
    can_create_in(output.parent().unwrap_or(Path::new(""))).map_err(|why| cannot(output, why))
}

/// Errors ("cannot write <dir>: <reason>") unless files can be written into the directory `dir`,
/// which the command creates if it does not exist.
pub fn check_writable_dir(dir: &Path) -> Result<(), MasterError> {
    can_create_in(dir).map_err(|why| cannot(dir, why))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_file_by_another_name_is_refused() {
        let dir = std::env::temp_dir().join(format!("ballbot-guard-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let input = dir.join("in.csv");
        std::fs::write(&input, "keep").unwrap();
        let alias = dir.join("sub").join("..").join("in.csv");
        let e = refuse_overwrite("-o", &alias, &[Path::new("/nonexistent"), &input])
            .unwrap_err()
            .to_string();
        assert!(e.contains("-o") && e.contains("in.csv"), "{e}");
        // A new file, or another existing one, is fine.
        refuse_overwrite("-o", &dir.join("new.toml"), &[&input]).unwrap();
        std::fs::write(dir.join("other.csv"), "x").unwrap();
        refuse_overwrite("-o", &dir.join("other.csv"), &[&input]).unwrap();
        assert!(parent_exists("-o", &dir.join("missing").join("p.toml"))
            .unwrap_err()
            .to_string()
            .contains("missing"));
        parent_exists("-o", Path::new("p.toml")).unwrap();
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "keep");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn writability_is_checked_without_leaving_anything() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("file"), "keep").unwrap();
        std::fs::create_dir(d.join("sub")).unwrap();
        check_writable(&d.join("new.csv")).unwrap();
        check_writable(&d.join("file")).unwrap();
        check_writable(&d.join("later/deeper/x.csv")).unwrap();
        check_writable_dir(&d.join("later/deeper")).unwrap();
        check_writable(Path::new("relative-name.csv")).unwrap();
        for (bad, why) in [
            (d.join("sub"), "it is a directory"),
            (d.join("file/x.csv"), "is not a directory"),
        ] {
            let e = check_writable(&bad).unwrap_err().to_string();
            assert!(
                e.starts_with(&format!("cannot write {}", bad.display())) && e.contains(why),
                "{e}"
            );
        }
        assert!(check_writable_dir(&d.join("file/out"))
            .unwrap_err()
            .to_string()
            .contains("is not a directory"));
        let mut left: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["file", "sub"]);
        assert_eq!(std::fs::read_to_string(d.join("file")).unwrap(), "keep");
    }
}
