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
use std::sync::{Arc, Mutex, OnceLock, Weak};
use std::time::SystemTime;

use fmi::schema::traits::FmiInterfaceType;
use fmi::traits::FmiImport;

use super::fmu::{FmuImport, LoadedFmu};

/// What identifies a file's content for the cache: its canonical path, length and mtime.
type FileStamp = (PathBuf, u64, Option<SystemTime>);

fn stamp(path: &Path) -> Option<FileStamp> {
    let canonical = std::fs::canonicalize(path).ok()?;
    let meta = std::fs::metadata(&canonical).ok()?;
    Some((canonical, meta.len(), meta.modified().ok()))
}

fn cache() -> &'static Mutex<HashMap<FileStamp, Weak<LoadedFmu>>> {
    static CACHE: OnceLock<Mutex<HashMap<FileStamp, Weak<LoadedFmu>>>> = OnceLock::new();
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
pub fn shared(path: &Path) -> Result<Arc<LoadedFmu>, String> {
    let Some(key) = stamp(path) else {
        // Unreadable: let the loader say why.
        return LoadedFmu::load(path).map(Arc::new);
    };
    let mut map = cache().lock().unwrap_or_else(|e| e.into_inner());
    map.retain(|_, w| w.strong_count() > 0);
    if let Some(fmu) = map.get(&key).and_then(Weak::upgrade) {
        return Ok(fmu);
    }
    // Loading under the lock: two threads asking for the same FMU at once load it once.
    let fmu = Arc::new(LoadedFmu::load(path)?);
    if shareable(&fmu) {
        map.insert(key, Arc::downgrade(&fmu));
    }
    Ok(fmu)
}
