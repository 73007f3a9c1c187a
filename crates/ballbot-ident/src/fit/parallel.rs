//! The segments of a fit spread over the machine's cores. Each item is computed by one thread
//! from its inputs alone and the results come back in item order, so what the fit computes does
//! not depend on the number of threads or their timing (the stacked residuals and Jacobians are
//! bit-identical with one thread or many).

use std::sync::atomic::{AtomicUsize, Ordering};

/// Threads to use by default: the machine's available parallelism.
pub(crate) fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// `f` of every item, in item order, on up to `threads` scoped threads that take the next item
/// as they become free (segments differ in cost: the heading plane's are cheap).
pub(crate) fn map_in_order<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let threads = threads.clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(item) = items.get(i) else { break };
            done.push((i, f(item)));
        }
        done
    };
    let mut slots: Vec<Option<R>> = std::iter::repeat_with(|| None).take(items.len()).collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = (1..threads).map(|_| s.spawn(work)).collect();
        let mine = work();
        let theirs = handles.into_iter().flat_map(|h| match h.join() {
            Ok(done) => done,
            // A panic in a worker is a bug in the fit; hand it on unchanged.
            Err(e) => std::panic::resume_unwind(e),
        });
        for (i, r) in mine.into_iter().chain(theirs) {
            slots[i] = Some(r);
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every item was taken by exactly one thread"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_in_item_order_whatever_the_thread_count() {
        let items: Vec<u64> = (0..57).collect();
        let serial = map_in_order(&items, 1, |v| v * v + 1);
        for threads in [2, 3, 8, 100] {
            assert_eq!(map_in_order(&items, threads, |v| v * v + 1), serial);
        }
        assert!(map_in_order(&[] as &[u64], 4, |v| *v).is_empty());
    }
}
