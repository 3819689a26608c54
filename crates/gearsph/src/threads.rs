//! The worker threads of a command: a rayon pool built for it, with the command's work run inside it.
//!
//! The driving loop (the run loop, the mesh analysis) runs on one of the pool's own workers, not on a thread
//! outside it. Each parallel loop of a step then starts where the work already is, instead of being injected
//! from outside and waking a worker to take it. With two threads, on the solver's many short parallel loops per
//! step, that is 20-25% of the wall time (docs/performance.md). The results do not depend on it: every parallel
//! loop writes per particle, whatever thread runs it.

use crate::{AppError, AppResult};

/// Runs `work` on a pool of `threads` worker threads (default: one per core), on one of its workers.
pub fn in_pool<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> AppResult<T> + Send,
) -> AppResult<T> {
    if threads == Some(0) {
        return Err(AppError::bad_input(
            "--threads 0: the thread count must be at least 1",
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| AppError::bad_input(format!("--threads: no thread pool: {e}")))?;
    pool.install(work)
}
