//! Long runs (optimize, montecarlo) on the Rust threads, with a progress callback and Ctrl-C.
//!
//! The work runs on its own thread inside a rayon pool, without the GIL. The calling thread
//! waits in short slices without the GIL, and between slices takes it to call
//! `py.check_signals()` (where a Ctrl-C becomes KeyboardInterrupt: Python runs signal
//! handlers only on the main thread, never on the workers) and the progress callback. To
//! stop, it sets a flag that the library's per-evaluation `tick` reads: the next tick on
//! every worker unwinds (`resume_unwind`, which skips the panic hook, so nothing is printed),
//! the library's parallel loop passes the unwind up to the work thread, and it ends (an
//! exception of `progress` always stops a run so).
//!
//! A run given its [`Control`] token stops softly instead on the first Ctrl-C: the token is
//! set, a search ends after its current generation and reports the best design so far (the
//! caller sees `control.is_stopped()`), a Monte Carlo starts no further flight and ends with
//! `Error::Cancelled` (KeyboardInterrupt); a second Ctrl-C unwinds. When unwinding, rayon still runs every job of a parallel loop already split off (each
//! unwinds at its first tick, after its first item).

use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use glidersim::tools::Control;
use pyo3::prelude::*;

use crate::errors::to_py_err;

/// The unwind payload of a stopped run.
struct Stopped;

/// How often the caller looks at signals and calls `progress`.
const POLL: Duration = Duration::from_millis(100);

/// Run `work(tick)` (a command of `glidersim::app`, which runs on its own thread pool) on a
/// thread of its own, calling `progress(done, total)` about every [`POLL`] and at the end,
/// and stopping on Ctrl-C or an exception of `progress` (which is raised). With a `control`
/// token (the search's), the first Ctrl-C sets it and the work's result is returned.
pub fn run<T, F>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: u64,
    control: Option<&Control>,
    work: F,
) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&(dyn Fn() + Sync)) -> glidersim::Result<T> + Send,
{
    let done = AtomicU64::new(0);
    let stop = AtomicBool::new(false);
    let finished = AtomicBool::new(false);
    let tick = || {
        if stop.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Stopped));
        }
        done.fetch_add(1, Ordering::Relaxed);
    };
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| {
            let r = catch_unwind(AssertUnwindSafe(|| work(&tick)));
            finished.store(true, Ordering::Release);
            r
        });
        let mut failure: Option<PyErr> = None;
        let mut last_report = Instant::now();
        while !finished.load(Ordering::Acquire) {
            py.detach(|| {
                let until = Instant::now() + POLL;
                while !finished.load(Ordering::Acquire) && Instant::now() < until {
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
            if finished.load(Ordering::Acquire) {
                break;
            }
            let mut check = || -> PyResult<()> {
                py.check_signals()?;
                if let Some(cb) = progress {
                    if last_report.elapsed() >= POLL {
                        cb.call1((done.load(Ordering::Relaxed), total))?;
                        last_report = Instant::now();
                    }
                }
                Ok(())
            };
            if let Err(e) = check() {
                let ctrl_c = e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py);
                if let Some(c) = control.filter(|c| ctrl_c && !c.is_stopped()) {
                    c.stop();
                    continue;
                }
                stop.store(true, Ordering::Relaxed);
                failure = Some(e);
                break;
            }
        }
        // Wait for the workers to unwind (stopped) or finish, without the GIL.
        let outcome = py.detach(|| worker.join());
        let outcome = match outcome {
            Ok(r) => r,
            Err(panic) => Err(panic),
        };
        if let Some(e) = failure {
            return Err(e);
        }
        match outcome {
            Ok(Ok(value)) => {
                if let Some(cb) = progress {
                    cb.call1((done.load(Ordering::Relaxed), total))?;
                }
                Ok(value)
            }
            Ok(Err(e)) => Err(to_py_err(py, e)),
            // A real panic of the library: PyO3 turns it into PanicException.
            Err(panic) => resume_unwind(panic),
        }
    })
}
