//! FMUs loaded once per process while in use: every [`System`](super::system::System) that names
//! the same, unchanged FMU file shares its unpacked directory and its opened library, so that a
//! sweep of many runs, or `ballbot demo`'s scenarios, do not unpack and load the same archive again
//! for every run.
//!
//! The cache holds only weak references: a loaded FMU is freed (its temporary directory removed)
//! when the last system using it is dropped. Hold the [`Arc`] from [`shared`] to keep it loaded
//! between runs. An FMU is shared only while its file is unchanged (same length and modification
//! time) and only if it does not declare `canBeInstantiatedOnlyOncePerProcess`; such an FMU is
//! loaded afresh for every system, as before. Instances stay separate: sharing a library shares
//! only its code and the FMU's own process-wide data, which the standard lets an FMU have only
//! when it declares that flag.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock, Weak};
use std::time::SystemTime;

use fmi::schema::traits::FmiInterfaceType;
use fmi::traits::FmiImport;

use crate::import::{FmuImport, LoadedFmu};
use crate::MasterError;

/// What identifies a file's content for the cache: its canonical path, length and mtime.
type FileStamp = (PathBuf, u64, Option<SystemTime>);

fn stamp(path: &Path) -> Option<FileStamp> {
    let canonical = std::fs::canonicalize(path).ok()?;
    let meta = std::fs::metadata(&canonical).ok()?;
    Some((canonical, meta.len(), meta.modified().ok()))
}

/// One cache entry: locked while its FMU loads, so that two threads asking for the same file at
/// once load it once, while other files load at the same time.
type Slot = Arc<Mutex<Weak<LoadedFmu>>>;

fn cache() -> &'static Mutex<HashMap<FileStamp, Slot>> {
    static CACHE: OnceLock<Mutex<HashMap<FileStamp, Slot>>> = OnceLock::new();
    CACHE.get_or_init(Default::default)
}

/// Whether the FMU lets two instances share one loaded library: neither interface declares
/// `canBeInstantiatedOnlyOncePerProcess`.
fn shareable(fmu: &LoadedFmu) -> bool {
    fn once(i: Option<&impl FmiInterfaceType>) -> bool {
        i.and_then(|i| i.can_be_instantiated_only_once_per_process()) == Some(true)
    }
    let only_once = match &fmu.import {
        FmuImport::V2(i) => {
            let md = i.model_description();
            once(md.co_simulation.as_ref()) || once(md.model_exchange.as_ref())
        }
        FmuImport::V3(i) => {
            let md = i.model_description();
            once(md.co_simulation.as_ref()) || once(md.model_exchange.as_ref())
        }
    };
    !only_once
}

/// The FMU at `path`, loaded ([`LoadedFmu::load`]) or, if a live system already loaded this
/// unchanged file, shared with it.
pub fn shared(path: &Path) -> Result<Arc<LoadedFmu>, MasterError> {
    let Some(key) = stamp(path) else {
        // Unreadable: let the loader say why.
        return LoadedFmu::load(path).map(Arc::new);
    };
    let slot = {
        let mut map = cache().lock().unwrap_or_else(|e| e.into_inner());
        // An entry nobody else holds is idle, so locking it here cannot wait.
        map.retain(|_, s| {
            Arc::strong_count(s) > 1 || s.lock().is_ok_and(|fmu| Weak::strong_count(&fmu) > 0)
        });
        map.entry(key).or_default().clone()
    };
    let mut held = slot.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(fmu) = held.upgrade() {
        return Ok(fmu);
    }
    let fmu = Arc::new(LoadedFmu::load(path)?);
    if shareable(&fmu) {
        *held = Arc::downgrade(&fmu);
    }
    Ok(fmu)
}

/// [`shared`] for each of `paths`, on as many threads as there are cores (at most one per path):
/// unpacking an FMU and reading its description take a few milliseconds each, much of a short
/// run. The answers are in the order of `paths`.
pub fn shared_all(paths: &[&Path]) -> Vec<Result<Arc<LoadedFmu>, MasterError>> {
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(paths.len());
    if workers <= 1 {
        return paths.iter().map(|p| shared(p)).collect();
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            let Some(p) = paths.get(k) else { break done };
            done.push((k, shared(p)));
        }
    };
    let mut answers: Vec<Option<Result<Arc<LoadedFmu>, MasterError>>> =
        std::iter::repeat_with(|| None).take(paths.len()).collect();
    std::thread::scope(|scope| {
        let others: Vec<_> = (1..workers).map(|_| scope.spawn(work)).collect();
        let mine = work();
        for (k, r) in others
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_default())
            .chain(mine)
        {
            answers[k] = Some(r);
        }
    });
    answers
        .into_iter()
        .zip(paths)
        .map(|(a, p)| {
            a.unwrap_or_else(|| {
                Err(MasterError::Fmu(format!(
                    "loading {} stopped unexpectedly",
                    p.display()
                )))
            })
        })
        .collect()
}
