//! Keeping the worker threads awake through a run of short parallel loops.
//!
//! A step of a 1D run of a few thousand particles holds about eight parallel loops of
//! a few tens of microseconds each, with serial work between them. Rayon's idle
//! workers go to sleep after a short spin, and waking one costs about 10–20 µs (on the
//! 2-core machine of the benchmarks: a 5 µs loop split over two threads took 13 µs
//! when 30 µs of serial work came before it, 4 µs when none did), so most of each
//! loop's gain went to waking the second thread. While a [`KeepAwake`] lives, every
//! other worker of the current pool runs a task that looks for work (`rayon::yield_now`)
//! instead of sleeping, and takes its share of each loop at once; the price is a busy
//! core between the loops. Results do not change: which thread runs which part of a
//! loop never changes a bit (`engine`).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// While alive, the current pool's other workers stay awake (see the module).
#[must_use = "the workers stay awake only while the guard lives"]
pub struct KeepAwake {
    stop: Option<Arc<AtomicBool>>,
}

impl KeepAwake {
    /// Keep the other workers of the current rayon pool awake until the guard drops.
    /// Does nothing in a pool of one thread, and outside a pool's worker (run the loop
    /// inside `ThreadPool::install`): a caller of its own would make one busy thread
    /// more than the pool has cores for, and its serial work would share a core.
    pub fn new() -> Self {
        let Some(caller) = rayon::current_thread_index() else {
            return KeepAwake { stop: None };
        };
        if rayon::current_num_threads() < 2 {
            return KeepAwake { stop: None };
        }
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        rayon::spawn_broadcast(move |ctx| {
            // The calling worker has the loops' own work to do: its copy returns.
            if ctx.index() == caller {
                return;
            }
            while !flag.load(Ordering::Acquire) {
                if rayon::yield_now() == Some(rayon::Yield::Idle) {
                    std::hint::spin_loop();
                }
            }
        });
        KeepAwake { stop: Some(stop) }
    }
}

impl Default for KeepAwake {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for KeepAwake {
    fn drop(&mut self) {
        if let Some(stop) = &self.stop {
            stop.store(true, Ordering::Release);
        }
    }
}
