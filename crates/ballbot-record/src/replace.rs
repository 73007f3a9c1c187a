//! Putting a finished output file where an earlier one may be.
//!
//! A new file is written under a hidden temporary name next to its target and renamed onto the
//! target only once complete: a reader never sees half a file, and a failed run leaves the
//! earlier file as it was. The earlier file is removed just before the rename instead of being
//! renamed over (or truncated): on ext4, whose default `auto_da_alloc` makes renaming over an
//! existing file or truncating one write the new file's data to disk at once, re-running a 60 s
//! scenario into the same directory took 20-70 ms longer than into an empty one (docs/INTEROP.md,
//! "Where our master unpacks FMUs and writes results"). What that costs: for an instant neither
//! file exists, and after a system crash the new file may be empty.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use crate::RecordError;

/// The temporary file for `path`: in the same directory (so the rename is atomic), hidden,
/// named after the target and this process.
pub fn partial_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    path.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

/// Removes the file at `path` if there is one, so that what is written there next is a new
/// file and not a truncated old one (see the module documentation).
pub fn remove_earlier(path: &Path) -> Result<(), RecordError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != ErrorKind::NotFound => Err(RecordError::Write(format!(
            "cannot replace {}: {e}",
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// Moves the finished `partial` onto `target`, removing an earlier `target` first.
pub fn put_in_place(partial: &Path, target: &Path) -> Result<(), RecordError> {
    remove_earlier(target)?;
    std::fs::rename(partial, target)
        .map_err(|e| RecordError::Write(format!("cannot write {}: {e}", target.display())))
}

/// Writes `bytes` to `target` through a temporary file (see the module documentation).
pub fn write_in_place(target: &Path, bytes: &[u8]) -> Result<(), RecordError> {
    let partial = partial_path(target);
    let written = std::fs::write(&partial, bytes)
        .map_err(|e| RecordError::Write(format!("cannot write {}: {e}", target.display())))
        .and_then(|()| put_in_place(&partial, target));
    if written.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(what: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("ballbot-replace-{what}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_new_file_replaces_an_earlier_one_and_leaves_no_temporary() {
        let d = scratch("replace");
        let target = d.join("plot.svg");
        write_in_place(&target, b"first").unwrap();
        // Another name for the earlier file shows it is removed, not written into.
        std::fs::hard_link(&target, d.join("earlier")).unwrap();
        write_in_place(&target, b"second").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"second");
        assert_eq!(std::fs::read(d.join("earlier")).unwrap(), b"first");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_failed_write_keeps_the_earlier_file() {
        let d = scratch("fail");
        let target = d.join("out.csv");
        std::fs::write(&target, "earlier").unwrap();
        // A directory where the temporary file would go makes the write fail.
        std::fs::create_dir(partial_path(&target)).unwrap();
        let e = write_in_place(&target, b"new").unwrap_err();
        assert!(
            matches!(&e, RecordError::Write(m) if m.contains("out.csv")),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "earlier");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn removing_what_is_not_there_is_no_error() {
        let d = scratch("absent");
        remove_earlier(&d.join("none.csv")).unwrap();
        let e = remove_earlier(&d).unwrap_err();
        assert!(
            matches!(&e, RecordError::Write(m) if m.contains("cannot replace")),
            "{e}"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }
}
