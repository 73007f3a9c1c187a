//! Zip archives (`.fmu`, `.ssp`) opened with limits, and the temporary directories they are
//! unpacked into.
//!
//! [`Archive::open`] checks the whole listing before anything is read or written: at most
//! [`MAX_ENTRIES`] entries, each at most [`MAX_ENTRY_BYTES`] and all together at most
//! [`MAX_TOTAL_BYTES`] unpacked; every name a relative path inside the archive; no name twice
//! (two `SystemStructure.ssd` or two `modelDescription.xml` would leave it open which one counts);
//! no symbolic links. The sizes are enforced again while unpacking, so an entry whose header
//! understates its size is cut off with an error, not written in full.
//!
//! [`temp_dir_in`] creates the directories the master unpacks into and remembers them, so that
//! [`install_interrupt_cleanup`] can remove them when the program is stopped by SIGINT, SIGTERM or
//! SIGHUP (a normal exit removes them as their [`tempfile::TempDir`] values are dropped).

use std::collections::HashSet;
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// Largest unpacked size of one archive entry: 256 MiB.
pub const MAX_ENTRY_BYTES: u64 = 256 << 20;
/// Largest unpacked size of all entries of one archive together: 512 MiB.
pub const MAX_TOTAL_BYTES: u64 = 512 << 20;
/// Largest number of entries (files and directories) in one archive.
pub const MAX_ENTRIES: usize = 10_000;

/// A zip archive whose listing passed the checks above.
pub struct Archive {
    path: PathBuf,
    zip: zip::ZipArchive<File>,
    /// Per entry index: its path inside the archive (`None` for a directory).
    names: Vec<Option<PathBuf>>,
}

fn mib(bytes: u64) -> String {
    format!("{} MiB", bytes >> 20)
}

impl Archive {
    /// Opens `path` and checks its listing (see the module documentation).
    pub fn open(path: &Path) -> Result<Archive, String> {
        let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
        let file = File::open(path).map_err(|e| err(&e))?;
        let mut zip = zip::ZipArchive::new(file)
            .map_err(|e| err(&format!("not a readable zip archive: {e}")))?;
        if zip.has_duplicate_names() {
            // The zip reader keeps one entry per name; the central directory names the other.
            let name = duplicate_name(path, zip.central_directory_start())
                .map_or("a name".to_string(), |n| format!("entry {n:?}"));
            return Err(err(&format!(
                "{name} appears more than once; an archive must hold each file once"
            )));
        }
        if zip.len() > MAX_ENTRIES {
            return Err(err(&format!(
                "{} entries, more than the limit of {MAX_ENTRIES}",
                zip.len()
            )));
        }
        let mut names = Vec::with_capacity(zip.len());
        let mut seen = HashSet::new();
        let mut total: u64 = 0;
        for i in 0..zip.len() {
            let entry = zip.by_index_raw(i).map_err(|e| err(&e))?;
            let raw = entry
                .name()
                .map_err(|e| err(&format!("entry {i}: unreadable name: {e}")))?
                .into_owned();
            let rel = entry.enclosed_name().ok_or_else(|| {
                err(&format!(
                    "entry {raw:?} is not a relative path inside the archive"
                ))
            })?;
            if entry.is_symlink() {
                return Err(err(&format!(
                    "entry {raw:?} is a symbolic link (not supported)"
                )));
            }
            if !seen.insert(rel.clone()) {
                return Err(err(&format!(
                    "entry {raw:?} appears more than once; an archive must hold each file once"
                )));
            }
            if entry.is_dir() {
                names.push(None);
                continue;
            }
            let size = entry.size();
            if size > MAX_ENTRY_BYTES {
                return Err(err(&format!(
                    "entry {raw:?} unpacks to {size} bytes, more than the limit of {} per entry",
                    mib(MAX_ENTRY_BYTES)
                )));
            }
            total = total.saturating_add(size);
            if total > MAX_TOTAL_BYTES {
                return Err(err(&format!(
                    "the entries unpack to more than the limit of {} in total",
                    mib(MAX_TOTAL_BYTES)
                )));
            }
            names.push(Some(rel));
        }
        Ok(Archive {
            path: path.to_path_buf(),
            zip,
            names,
        })
    }

    /// The text of entry `name` (at most `limit` bytes), or an error naming the archive and entry.
    pub fn read_text(&mut self, name: &str, limit: u64) -> Result<String, String> {
        let i = self
            .names
            .iter()
            .position(|n| n.as_deref() == Some(Path::new(name)))
            .ok_or_else(|| format!("{}: no {name} in the archive", self.path.display()))?;
        let err = |e: &dyn std::fmt::Display| format!("{}: {name}: {e}", self.path.display());
        let entry = self.zip.by_index(i).map_err(|e| err(&e))?;
        let mut bytes = Vec::new();
        entry
            .take(limit + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| err(&e))?;
        if bytes.len() as u64 > limit {
            return Err(err(&format!("larger than {limit} bytes")));
        }
        String::from_utf8(bytes).map_err(|e| err(&format!("not UTF-8 text: {e}")))
    }

    /// Unpacks every entry into a new temporary directory (see [`temp_dir_in`]) whose name starts
    /// with `prefix`.
    pub fn extract(&mut self, prefix: &str) -> Result<tempfile::TempDir, String> {
        let ram = memory_dir();
        if let Some(root) = ram {
            // In memory if it fits; a full or refusing tmpfs falls back to the usual place.
            if let Ok(dir) = temp_dir_in(prefix, Some(root)) {
                if let Ok(dir) = self.extract_into(dir) {
                    return Ok(dir);
                }
            }
        }
        let dir = temp_dir_in(prefix, None).map_err(|e| {
            format!(
                "{}: cannot create a temporary directory: {e}",
                self.path.display()
            )
        })?;
        self.extract_into(dir)
    }

    fn extract_into(&mut self, dir: tempfile::TempDir) -> Result<tempfile::TempDir, String> {
        let mut total: u64 = 0;
        let mut buf = vec![0u8; COPY_BUFFER];
        for i in 0..self.names.len() {
            let Some(rel) = self.names[i].clone() else {
                continue;
            };
            let what = || format!("{}: entry {}", self.path.display(), rel.display());
            let target = dir.path().join(&rel);
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", what()))?;
            }
            let entry = self
                .zip
                .by_index(i)
                .map_err(|e| format!("{}: {e}", what()))?;
            let mut out = File::create(&target).map_err(|e| format!("{}: {e}", what()))?;
            let budget = MAX_ENTRY_BYTES.min(MAX_TOTAL_BYTES - total);
            let n = copy_with(&mut buf, &mut entry.take(budget + 1), &mut out)
                .map_err(|e| format!("{}: {e}", what()))?;
            if n > budget {
                return Err(format!(
                    "{}: unpacks to more than its header says, beyond the limit of {} per entry \
                     and {} in total",
                    what(),
                    mib(MAX_ENTRY_BYTES),
                    mib(MAX_TOTAL_BYTES)
                ));
            }
            total += n;
        }
        Ok(dir)
    }
}

/// Bytes moved per read and write when unpacking: a library of a megabyte in a few system calls
/// instead of over a hundred (std::io::copy's buffer is 8 KiB).
const COPY_BUFFER: usize = 256 << 10;

/// Copies all of `from` into `to` through `buf`; the number of bytes.
fn copy_with(buf: &mut [u8], from: &mut impl Read, to: &mut impl Write) -> std::io::Result<u64> {
    let mut n = 0;
    loop {
        let k = match from.read(buf) {
            Ok(0) => return Ok(n),
            Ok(k) => k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        to.write_all(&buf[..k])?;
        n += k as u64;
    }
}

/// The first name that the central directory of the zip file `path` (starting at byte `start`)
/// lists twice, if it can be read.
fn duplicate_name(path: &Path, start: u64) -> Option<String> {
    use std::io::{Seek, SeekFrom};
    let mut f = File::open(path).ok()?;
    f.seek(SeekFrom::Start(start)).ok()?;
    let mut cd = Vec::new();
    f.take(64 << 20).read_to_end(&mut cd).ok()?;
    let u16_at = |k: usize| {
        cd.get(k..k + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]) as usize)
    };
    let mut seen = HashSet::new();
    let mut k = 0;
    // Central directory file headers: signature PK\x01\x02, 46 fixed bytes, then the name, the
    // extra field and the comment, whose lengths are at offsets 28, 30 and 32.
    while cd.get(k..k + 4) == Some(b"PK\x01\x02".as_slice()) {
        let (n, x, c) = (u16_at(k + 28)?, u16_at(k + 30)?, u16_at(k + 32)?);
        let name = String::from_utf8_lossy(cd.get(k + 46..k + 46 + n)?).into_owned();
        if !seen.insert(name.clone()) {
            return Some(name);
        }
        k += 46 + n + x + c;
    }
    None
}

/// The temporary directories created by [`temp_dir_in`] (entries of removed ones are pruned on the
/// next call).
fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A new temporary directory in `root` (`None`: `$TMPDIR`), name starting with `prefix`, removed
/// when the value is dropped, and by the handler of [`install_interrupt_cleanup`] if the program
/// is stopped.
fn temp_dir_in(prefix: &str, root: Option<&Path>) -> std::io::Result<tempfile::TempDir> {
    // Created while the list is locked: the interrupt handler, which takes the same lock, sees
    // either no directory or a listed one.
    let mut live = live();
    live.retain(|p| p.exists());
    let mut builder = tempfile::Builder::new();
    builder.prefix(prefix);
    let dir = match root {
        Some(root) => builder.tempdir_in(root)?,
        None => builder.tempdir()?,
    };
    live.push(dir.path().to_path_buf());
    Ok(dir)
}

/// Where FMUs are unpacked when the user has not chosen (`TMPDIR` unset): `/dev/shm` if it is a
/// tmpfs that allows executables, so that unpacking, loading and removing an FMU's library
/// never wait for a disk (docs/INTEROP.md, "Where our master unpacks FMUs and writes results").
fn memory_dir() -> Option<&'static Path> {
    static DIR: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        if std::env::var_os("TMPDIR").is_some_and(|v| !v.is_empty()) {
            return None;
        }
        let mounts = std::fs::read_to_string("/proc/self/mounts").ok()?;
        mounts
            .lines()
            .any(|l| executable_tmpfs(l, "/dev/shm"))
            .then(|| PathBuf::from("/dev/shm"))
    })
    .as_deref()
}

/// Whether a line of /proc/self/mounts mounts a tmpfs at `at` without `noexec`.
fn executable_tmpfs(line: &str, at: &str) -> bool {
    let f: Vec<&str> = line.split_whitespace().collect();
    matches!(f.as_slice(), [_, mount, "tmpfs", options, ..]
        if *mount == at && !options.split(',').any(|o| o == "noexec"))
}

/// Removes the temporary directories still listed, and leaves the list locked so that no new one
/// is created afterwards.
fn remove_all_and_hold() -> MutexGuard<'static, Vec<PathBuf>> {
    let live = live();
    for p in live.iter() {
        let _ = std::fs::remove_dir_all(p);
    }
    live
}

/// What an interrupted run has kept, as the program's last line (see [`set_interrupt_note`]).
static INTERRUPT_NOTE: Mutex<Option<String>> = Mutex::new(None);

/// Sets the line printed when a signal ends the process: `<program>: interrupted by SIGINT:
/// <note>`, where the note says what the run kept (and how to go on, for a sweep: `--resume`).
/// Until a note is set, an interrupt prints nothing. Called again as the run goes on (a sweep's
/// count of finished runs), the newest note is printed.
pub fn set_interrupt_note(note: impl Into<String>) {
    *INTERRUPT_NOTE.lock().unwrap_or_else(|p| p.into_inner()) = Some(note.into());
}

/// The line [`set_interrupt_note`] describes, if a note was set.
#[cfg(unix)]
fn interrupt_line(signal: libc::c_int) -> Option<String> {
    let note = INTERRUPT_NOTE
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .clone()?;
    let name = match signal {
        libc::SIGINT => "SIGINT".to_string(),
        libc::SIGTERM => "SIGTERM".to_string(),
        libc::SIGHUP => "SIGHUP".to_string(),
        n => format!("signal {n}"),
    };
    let program = std::env::args()
        .next()
        .and_then(|a| {
            Path::new(&a)
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| "ballbot".into());
    Some(format!("{program}: interrupted by {name}: {note}"))
}

/// Makes SIGINT, SIGTERM and SIGHUP remove the temporary directories of [`temp_dir_in`], print the
/// note of [`set_interrupt_note`] and end the process with status 128 + the signal number (130 for
/// SIGINT, 143 for SIGTERM).
///
/// Call it first thing in `main`, before any thread is started: it blocks the three signals in the
/// calling thread (threads started later inherit that) and waits for them in a thread of its own.
#[cfg(unix)]
pub fn install_interrupt_cleanup() -> Result<(), crate::MasterError> {
    let signals = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];
    // SAFETY: sigset_t is plain data; sigemptyset initializes it before any other use.
    let mut set: libc::sigset_t = unsafe { std::mem::zeroed() };
    // SAFETY: `set` is a valid, initialized sigset_t owned by this frame; the signal numbers are
    // valid; pthread_sigmask only reads `set` and is given a null old-mask pointer.
    let rc = unsafe {
        libc::sigemptyset(&mut set);
        for s in signals {
            libc::sigaddset(&mut set, s);
        }
        libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut())
    };
    if rc != 0 {
        return Err(crate::MasterError::Host(format!(
            "cannot block the interrupt signals (error {rc})"
        )));
    }
    std::thread::Builder::new()
        .name("interrupt-cleanup".into())
        .spawn(move || {
            let mut sig: libc::c_int = 0;
            // SAFETY: `set` is an initialized sigset_t (copied into this thread) and `sig` a
            // valid out-pointer; sigwait only reads the one and writes the other.
            if unsafe { libc::sigwait(&set, &mut sig) } == 0 {
                let _held = remove_all_and_hold();
                if let Some(line) = interrupt_line(sig) {
                    // On a terminal, below a progress bar's line rather than on it.
                    let mut err = std::io::stderr();
                    let lead = if std::io::IsTerminal::is_terminal(&err) {
                        "\n"
                    } else {
                        ""
                    };
                    let _ = writeln!(err, "{lead}{line}");
                }
                // SAFETY: _exit ends the process at once, without running atexit handlers or
                // the destructors of FMU libraries that the main thread may still be inside.
                unsafe { libc::_exit(128 + sig) };
            }
        })
        .map(|_| ())
        .map_err(|e| {
            crate::MasterError::Host(format!("cannot start the interrupt handler thread: {e}"))
        })
}

/// Without Unix signals there is nothing to install.
#[cfg(not(unix))]
pub fn install_interrupt_cleanup() -> Result<(), crate::MasterError> {
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn only_an_executable_tmpfs_is_used_for_unpacking() {
        use super::executable_tmpfs;
        let at = "/dev/shm";
        assert!(executable_tmpfs(
            "tmpfs /dev/shm tmpfs rw,relatime,size=24683536k 0 0",
            at
        ));
        assert!(!executable_tmpfs(
            "shm /dev/shm tmpfs rw,nosuid,nodev,noexec,relatime,size=65536k 0 0",
            at
        ));
        assert!(!executable_tmpfs("/dev/vda /dev/shm ext4 rw 0 0", at));
        assert!(!executable_tmpfs("tmpfs /run tmpfs rw 0 0", at));
        assert!(!executable_tmpfs("garbage", at));
    }

    use super::*;
    use std::io::Write;

    fn zip_with(path: &Path, entries: &[(&str, &[u8])]) {
        let mut z = zip::ZipWriter::new(File::create(path).unwrap());
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        for (name, bytes) in entries {
            z.start_file(*name, opts).unwrap();
            z.write_all(bytes).unwrap();
        }
        z.finish().unwrap();
    }

    #[test]
    fn unpacks_a_plain_archive() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.zip");
        zip_with(&p, &[("a.txt", b"alpha"), ("sub/b.txt", b"beta")]);
        let mut a = Archive::open(&p).unwrap();
        assert_eq!(a.read_text("sub/b.txt", 100).unwrap(), "beta");
        assert!(a
            .read_text("sub/b.txt", 3)
            .unwrap_err()
            .contains("larger than 3 bytes"));
        let out = a.extract("archive-test").unwrap();
        assert_eq!(std::fs::read(out.path().join("a.txt")).unwrap(), b"alpha");
        assert_eq!(
            std::fs::read(out.path().join("sub/b.txt")).unwrap(),
            b"beta"
        );
        let kept = out.path().to_path_buf();
        drop(out);
        assert!(!kept.exists());
    }

    #[test]
    fn refuses_paths_outside_the_archive() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.zip");
        zip_with(&p, &[("../evil.txt", b"x")]);
        let e = Archive::open(&p).err().expect("refused");
        assert!(
            e.contains("\"../evil.txt\"") && e.contains("inside the archive"),
            "{e}"
        );
    }
}
