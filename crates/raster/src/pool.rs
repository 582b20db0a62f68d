//! A persistent worker pool owned by the [`Renderer`](crate::Renderer): `threads - 1` parked
//! threads (a rayon pool) plus the calling thread. [`Pool::broadcast`] runs one closure on `n` of them (thread
//! ids `0..n`, id 0 being the caller) and returns when all are done, so the closure may borrow
//! from the caller's stack. Threads are joined when the pool is dropped.
//!
//! The pool never decides *what* is computed, only *who* computes it: callers hand out work
//! items whose results do not depend on which thread ran them, which keeps output identical
//! whatever the thread count or the scheduling.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Mutex, PoisonError};
use std::thread::JoinHandle;

pub(crate) struct Pool {
    /// `threads - 1` rayon workers (rayon keeps the lifetime bookkeeping of borrowed jobs);
    /// `None` for a single thread.
    rayon: Option<rayon::ThreadPool>,
    /// The workers' handles, joined on drop once the rayon pool is shut down.
    handles: Mutex<Vec<JoinHandle<()>>>,
    threads: usize,
}

/// A worker panicked (the broadcast still waited for everyone).
#[derive(Debug)]
pub(crate) struct Panicked;

impl Pool {
    /// A pool of `threads` (at least 1) including the caller: starts `threads - 1` threads. If
    /// the system refuses threads, the pool runs everything on the caller.
    pub(crate) fn new(threads: usize) -> Self {
        let handles = std::sync::Arc::new(Mutex::new(Vec::new()));
        let workers = threads.max(1) - 1;
        let rayon = (workers > 0)
            .then(|| {
                let hs = handles.clone();
                rayon::ThreadPoolBuilder::new()
                    .num_threads(workers)
                    .thread_name(|i| format!("vitrail-raster-{}", i + 1))
                    .spawn_handler(move |t| {
                        let mut b = std::thread::Builder::new();
                        if let Some(name) = t.name() {
                            b = b.name(name.to_owned());
                        }
                        let h = b.spawn(|| t.run())?;
                        hs.lock().unwrap_or_else(PoisonError::into_inner).push(h);
                        Ok(())
                    })
                    .build()
                    .ok()
            })
            .flatten();
        let handles = std::mem::take(&mut *handles.lock().unwrap_or_else(PoisonError::into_inner));
        let threads = if rayon.is_some() { workers + 1 } else { 1 };
        Pool {
            rayon,
            handles: Mutex::new(handles),
            threads,
        }
    }

    pub(crate) fn threads(&self) -> usize {
        self.threads
    }

    /// Runs `f(id)` for `id in 0..n.min(threads)`, `f(0)` on the calling thread, and returns
    /// when every call has returned. `Err` if one of them panicked.
    pub(crate) fn broadcast<F: Fn(usize) + Sync>(&self, n: usize, f: F) -> Result<(), Panicked> {
        let n = n.clamp(1, self.threads);
        let call = |id: usize| catch_unwind(AssertUnwindSafe(|| f(id))).is_ok();
        let Some(pool) = self.rayon.as_ref().filter(|_| n > 1) else {
            return if call(0) { Ok(()) } else { Err(Panicked) };
        };
        let ok: Vec<std::sync::atomic::AtomicBool> = (0..n)
            .map(|_| std::sync::atomic::AtomicBool::new(false))
            .collect();
        pool.in_place_scope(|s| {
            for (id, ok) in ok.iter().enumerate().skip(1) {
                let call = &call;
                s.spawn(move |_| ok.store(call(id), std::sync::atomic::Ordering::Relaxed));
            }
            ok[0].store(call(0), std::sync::atomic::Ordering::Relaxed);
        });
        if ok
            .iter()
            .all(|o| o.load(std::sync::atomic::Ordering::Relaxed))
        {
            Ok(())
        } else {
            Err(Panicked)
        }
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        // Dropping the rayon pool tells its threads to exit; then wait for them.
        drop(self.rayon.take());
        let handles =
            std::mem::take(&mut *self.handles.lock().unwrap_or_else(PoisonError::into_inner));
        for h in handles {
            let _ = h.join();
        }
    }
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pool")
            .field("threads", &self.threads)
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn every_id_runs_once_and_borrows_work() {
        let pool = Pool::new(3);
        assert_eq!(pool.threads(), 3);
        for round in 0..50 {
            let hits: Vec<AtomicUsize> = (0..3).map(|_| AtomicUsize::new(0)).collect();
            let n = 1 + round % 3;
            pool.broadcast(n, |id| {
                hits[id].fetch_add(1, Ordering::Relaxed);
            })
            .unwrap();
            for (id, h) in hits.iter().enumerate() {
                assert_eq!(
                    h.load(Ordering::Relaxed),
                    usize::from(id < n),
                    "round {round}"
                );
            }
        }
    }

    #[test]
    fn a_panicking_worker_is_reported_and_the_pool_still_works() {
        let pool = Pool::new(2);
        assert!(pool.broadcast(2, |id| assert_ne!(id, 1)).is_err());
        assert!(pool.broadcast(2, |id| assert_ne!(id, 0)).is_err());
        let sum = AtomicUsize::new(0);
        pool.broadcast(2, |id| {
            sum.fetch_add(id + 1, Ordering::Relaxed);
        })
        .unwrap();
        assert_eq!(sum.load(Ordering::Relaxed), 3);
    }
}
