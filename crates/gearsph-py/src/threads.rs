//! A thread count per call: the command line sets the process's pool once; a Python session runs many cases,
//! each with its own `threads=`.

use gearsph::{AppError, AppResult};

/// Runs `f` on a pool of `threads` worker threads (all cores when `None`).
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> AppResult<T> + Send,
) -> AppResult<T> {
    match threads {
        None => f(),
        Some(0) => Err(AppError::bad_input(
            "threads = 0: the thread count must be at least 1",
        )),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| AppError::bad_input(format!("threads = {n}: {e}")))?
            .install(f),
    }
}
