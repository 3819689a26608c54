//! A thread count per call: each call that runs the solver gets a pool of its own (`threads=`, default one
//! thread per core), with the work on one of its workers ([`gearsph::threads::in_pool`]).

use gearsph::{AppError, AppResult};

/// Runs `f` on a pool of `threads` worker threads (one per core when `None`).
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> AppResult<T> + Send,
) -> AppResult<T> {
    if threads == Some(0) {
        return Err(AppError::bad_input(
            "threads = 0: the thread count must be at least 1",
        ));
    }
    gearsph::threads::in_pool(threads, f)
}
