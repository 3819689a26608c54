//! A run watched from Python: its progress reported to a Python callable, and a Ctrl-C (or an exception raised
//! by the callable) turned into the run's stop flag, so that the run stops at a step boundary with its outputs
//! and checkpoint written.
//!
//! The run goes on in a thread of its own (on the call's thread pool) and holds no GIL. The calling thread, the
//! interpreter's main thread where signals are handled, waits for it, and every [`SIGNAL_POLL`] takes the GIL
//! back to let Python run its signal handlers (`PyErr_CheckSignals`: a SIGINT raises `KeyboardInterrupt` there;
//! Python runs them in the main thread only). Every [`gearsph::run::PROGRESS_EVERY_STEPS`] steps the run's
//! hook takes the GIL and calls the callable. The first exception is kept and raised once the run has stopped.

use gearsph::run::{ProgressHook, RunControl, RunProgress};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

/// How often the waiting thread lets Python handle signals.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The stop flag and the exception of a watched run.
pub struct Watch {
    stop: Arc<AtomicBool>,
    raised: Arc<Mutex<Option<PyErr>>>,
    /// The hook that calls the callable; none without one (the run then never takes the GIL).
    hook: Option<ProgressHook>,
}

impl Watch {
    /// A watch calling `callback(time_s, end_time_s, steps, particle_steps_per_second)` if given.
    pub fn new(callback: Option<Py<PyAny>>) -> Watch {
        let stop = Arc::new(AtomicBool::new(false));
        let raised: Arc<Mutex<Option<PyErr>>> = Arc::new(Mutex::new(None));
        let (flag, kept) = (stop.clone(), raised.clone());
        let hook = callback.map(|f| {
            ProgressHook(Arc::new(move |p: RunProgress| {
                Python::attach(|py| {
                    if kept.lock().unwrap_or_else(|e| e.into_inner()).is_some() {
                        return;
                    }
                    // Not holding the lock while the callable runs: it may release the GIL (a sleep, a write),
                    // and the waiting thread, handling a signal meanwhile, takes the lock with the GIL held.
                    let args = (p.time, p.end_time, p.steps, p.particle_steps_per_second);
                    if let Err(e) = f.call1(py, args) {
                        let mut kept = kept.lock().unwrap_or_else(|e| e.into_inner());
                        if kept.is_none() {
                            *kept = Some(e);
                        }
                        flag.store(true, Ordering::SeqCst);
                    }
                })
            }))
        });
        Watch { stop, raised, hook }
    }

    /// The run's control: this watch's stop flag and progress hook.
    pub fn control(&self) -> RunControl {
        RunControl {
            stop: Some(self.stop.clone()),
            progress: self.hook.clone(),
            ..RunControl::default()
        }
    }

    /// Runs `work` (a run with [`Watch::control`]) in a thread of its own while this thread, without the GIL,
    /// waits for it and lets Python handle signals: an exception raised by a signal handler stops the run.
    pub fn watch<T: Send>(
        &self,
        py: Python<'_>,
        work: impl FnOnce() -> gearsph::AppResult<T> + Send,
    ) -> gearsph::AppResult<T> {
        py.detach(|| {
            std::thread::scope(|scope| {
                let (done, finished) = mpsc::channel::<()>();
                let worker = scope.spawn(move || {
                    let outcome = work();
                    // The waiting side may have stopped listening only if it panicked; nothing to tell then.
                    let _ = done.send(());
                    outcome
                });
                while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(SIGNAL_POLL) {
                    Python::attach(|py| {
                        if let Err(e) = py.check_signals() {
                            self.stop_with(e);
                        }
                    });
                }
                worker.join().unwrap_or_else(|_| {
                    Err(gearsph::AppError::SimulationFailed(
                        "internal error (a bug in gearsph; please report it with the case): the run's thread \
                         panicked"
                            .into(),
                    ))
                })
            })
        })
    }

    /// Keeps `e` (unless an exception is kept already) and sets the stop flag.
    fn stop_with(&self, e: PyErr) {
        let mut kept = self.raised.lock().unwrap_or_else(|e| e.into_inner());
        if kept.is_none() {
            *kept = Some(e);
        }
        self.stop.store(true, Ordering::SeqCst);
    }

    /// The exception that stopped the run, if one did.
    pub fn take_raised(&self) -> Option<PyErr> {
        self.raised.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}
