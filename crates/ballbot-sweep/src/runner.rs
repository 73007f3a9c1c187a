//! Runs a list of runs on worker threads. Each run has its own FMU instances (the FMUs are
//! per-instance thread-safe) of FMUs loaded once for the whole sweep; the rows come back to the
//! calling thread in the order they finish.

use crate::SweepError;
use ballbot_master::MasterError;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use ballbot_master::fmu_cache;

use crate::plan::Plan;
use crate::row::SweepRow;

/// Runs `pending` on `jobs` threads and hands every finished row to `on_row` on this thread.
/// An error of `on_row` (the table cannot be written) stops the workers after their current run
/// and is returned.
pub fn run_parallel(
    plan: &Plan,
    pending: &[usize],
    jobs: usize,
    mut on_row: impl FnMut(SweepRow) -> Result<(), SweepError>,
) -> Result<(), SweepError> {
    // Held for the whole sweep, so that the runs share one unpacked and loaded copy of each FMU
    // (ballbot_master::fmu_cache) instead of loading it again whenever no run happens to hold it.
    let _loaded = [
        &plan.fmus.plant,
        &plan.fmus.speed_loops,
        &plan.fmus.controller,
    ]
    .into_iter()
    .map(|path| fmu_cache::shared(path))
    .collect::<Result<Vec<_>, MasterError>>()?;
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<SweepRow>();
    std::thread::scope(|s| {
        for w in 0..jobs.clamp(1, pending.len().max(1)) {
            let (tx, next, stop) = (tx.clone(), &next, &stop);
            std::thread::Builder::new()
                .name(format!("sweep-worker-{w}"))
                .spawn_scoped(s, move || loop {
                    if stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&i) = pending.get(k) else { break };
                    if tx.send(plan.run(i)).is_err() {
                        break;
                    }
                })
                .map_err(|e| SweepError::output(format!("cannot start a sweep worker: {e}")))?;
        }
        drop(tx);
        let mut result = Ok(());
        for row in rx {
            if result.is_ok() {
                if let Err(e) = on_row(row) {
                    stop.store(true, Ordering::Relaxed);
                    result = Err(e);
                }
            }
        }
        result
    })
}
